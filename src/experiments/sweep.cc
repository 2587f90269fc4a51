#include "src/experiments/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "src/experiments/experiment.h"
#include "src/experiments/scene.h"
#include "src/io/files.h"
#include "src/io/plot.h"
#include "src/io/text.h"
#include "src/plants/plant_registry.h"

namespace taskff {

namespace {

namespace fs = std::filesystem;

// Splits at commas outside [] and {} (and outside "strings").
std::vector<std::string> SplitTopLevel(const std::string& text) {
  std::vector<std::string> parts(1);
  int depth = 0;
  bool quoted = false;
  for (char ch : text) {
    if (ch == '"') quoted = !quoted;
    if (!quoted && (ch == '[' || ch == '{')) ++depth;
    if (!quoted && (ch == ']' || ch == '}')) --depth;
    if (ch == ',' && depth == 0 && !quoted) {
      parts.emplace_back();
    } else {
      parts.back() += ch;
    }
  }
  return parts;
}

std::string ShortName(const std::string& field) {
  const std::size_t dot = field.rfind('.');
  return dot == std::string::npos ? field : field.substr(dot + 1);
}

// Names of the grid fields in cell names: the last path component, or the whole path
// where two fields would share it.
std::vector<std::string> FieldNames(const std::vector<GridField>& grid) {
  std::map<std::string, int> count;
  for (const GridField& g : grid) ++count[ShortName(g.field)];
  std::vector<std::string> names;
  for (const GridField& g : grid)
    names.push_back(count[ShortName(g.field)] > 1 ? g.field : ShortName(g.field));
  return names;
}

// The learners of a scene: (label, --set assignment), the compare section's or its own.
std::vector<std::pair<std::string, std::string>> SweptLearners(const Scene& scene) {
  std::vector<std::pair<std::string, std::string>> learners;
  for (const LearnerSpec& spec : scene.compare_learners)
    learners.emplace_back(spec.label, "learner=" + spec.section.dump());
  if (learners.empty()) learners.emplace_back(scene.learner.label, "");
  return learners;
}

SweepCell MakeCell(const std::vector<GridField>& grid, const std::vector<std::size_t>& index,
                   const std::vector<std::string>& field_names,
                   const std::pair<std::string, std::string>& learner, bool several_learners,
                   std::uint64_t seed) {
  SweepCell cell;
  std::string name;
  // The learner first, so that a grid value is applied on top of a compare learner's own
  // options (the grid wins; a field the learner does not take is refused by CheckCells).
  if (!learner.second.empty()) cell.settings.push_back(learner.second);
  for (std::size_t f = 0; f < grid.size(); ++f) {
    const std::string& v = grid[f].values[index[f]];
    cell.settings.push_back(grid[f].field + "=" + v);
    cell.values.push_back(v);
    name += SafeName(field_names[f] + "=" + v) + "_";
  }
  cell.settings.push_back("seed=" + std::to_string(seed));
  cell.learner = learner.first;
  cell.seed = seed;
  cell.name = name + (several_learners ? CompareRunName(learner.first, seed)
                                       : "seed=" + std::to_string(seed));
  return cell;
}

// The number of cells, bounded before one is made (a product that would pass the limit is
// refused as it grows, so it never overflows).
void CheckCellCount(const std::vector<GridField>& grid, std::size_t learners, std::size_t seeds) {
  std::uint64_t cells = static_cast<std::uint64_t>(learners) * seeds;
  std::string factors =
      std::to_string(learners) + " learner(s) × " + std::to_string(seeds) + " seed(s)";
  for (const GridField& g : grid) {
    factors += " × " + std::to_string(g.values.size()) + " values of " + g.field;
    cells = cells > kMaxSweepCells ? cells : cells * g.values.size();
  }
  if (cells > kMaxSweepCells) {
    throw std::invalid_argument("sweep: " + factors + " are more than " +
                                std::to_string(kMaxSweepCells) +
                                " cells, the limit of one sweep; split it into several");
  }
}

// Each cell has a folder of its own: a field swept twice, or values (or labels) whose
// folder names collide ("a/b" and "a b" are both "a-b"), are refused before any cell runs.
void CheckNames(const SweepPlan& plan) {
  std::set<std::string> fields;
  for (const GridField& g : plan.grid) {
    if (!fields.insert(g.field).second)
      throw std::invalid_argument("grid '" + g.field + "': the field is swept twice");
  }
  std::map<std::string, const SweepCell*> names;
  for (const SweepCell& cell : plan.cells) {
    const auto [it, fresh] = names.emplace(cell.name, &cell);
    if (fresh) continue;
    std::string a, b;
    for (std::size_t f = 0; f < plan.grid.size(); ++f) {
      a += " " + plan.grid[f].field + "=" + it->second->values[f];
      b += " " + plan.grid[f].field + "=" + cell.values[f];
    }
    throw std::invalid_argument("sweep: the cells" + a + " (" + it->second->learner + ") and" + b +
                                " (" + cell.learner + ") would share the folder cells/" +
                                cell.name +
                                ": values and labels must differ in letters, digits and . _ = + -");
  }
}

// Loads every distinct setting once: a bad grid value fails here, before any cell runs.
void CheckCells(const SweepPlan& plan) {
  std::set<std::vector<std::string>> checked;
  for (const SweepCell& cell : plan.cells) {
    std::vector<std::string> s(cell.settings.begin(), cell.settings.end() - 1);  // all but the seed
    if (!checked.insert(s).second) continue;
    try {
      CheckSceneRunnable(CellScene(plan, cell));
    } catch (const std::invalid_argument& e) {
      std::string grid;
      for (std::size_t f = 0; f < plan.grid.size(); ++f)
        grid += " --grid " + plan.grid[f].field + "=" + cell.values[f];
      throw std::invalid_argument("sweep cell" + grid + ": " + e.what());
    }
  }
}

}  // namespace

std::vector<std::string> SettingsOf(const SweepPlan& plan, const SweepCell& cell) {
  std::vector<std::string> s = plan.base_settings;
  s.insert(s.end(), cell.settings.begin(), cell.settings.end());
  return s;
}

std::string CellDir(const std::string& dir, const SweepCell& cell) {
  return dir + "/cells/" + cell.name;
}

// True if the last non-empty line of the log is taskff's error line.
bool LogEndsInError(const std::string& log) {
  std::ifstream in(log);
  std::string last;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) last = l;
  }
  return last.rfind("taskff: ", 0) == 0;
}

// DIR/sweep.json, refused by name if it is missing, truncated or of another shape.
SweepPlan ReadSweepPlan(const std::string& dir) {
  const std::string file = dir + "/sweep.json";
  if (!fs::exists(file))
    throw std::invalid_argument("'" + dir + "' is not a sweep folder: no sweep.json");
  const std::string what = "sweep plan '" + file + "'";
  const std::string text = ReadTextFileAtMost(file, kMaxSweepPlanBytes, what);
  Json j;
  try {
    j = ParseJson(text, what);
  } catch (const JsonStructureError&) {
    throw;
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(what + " is damaged: it does not parse (truncated?)");
  }
  return SweepPlan::FromJson(j, what);
}

GridField ParseGrid(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument("grid '" + text +
                                "': expected FIELD=v1,v2,..., e.g. learner.options.rho=1e-7,1e-6");
  }
  GridField g{text.substr(0, eq), SplitTopLevel(text.substr(eq + 1))};
  if (g.field == "seed")
    throw std::invalid_argument("grid '" + text +
                                "': the seeds are swept by the seed list, not as a grid field");
  if (text.size() == eq + 1)
    throw std::invalid_argument("grid '" + text + "': empty list of values");
  std::set<std::string> seen;
  for (const std::string& v : g.values) {
    if (v.empty()) throw std::invalid_argument("grid '" + text + "': an empty value");
    if (!seen.insert(v).second)
      throw std::invalid_argument("grid '" + text + "': the value '" + v + "' is given twice");
  }
  return g;
}

std::vector<std::uint64_t> ParseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  const std::string what = "seeds '" + text + "'";
  auto number = [&](const std::string& s) {
    // Digits only (at most 16: no overflow), so "01" is 1 and nothing reaches a parser
    // that could throw anything but this message.
    const bool digits = !s.empty() && s.size() <= 16 && std::all_of(s.begin(), s.end(), [](char c) {
      return c >= '0' && c <= '9';
    });
    const unsigned long long x = digits ? std::stoull(s) : 0;
    if (!digits || x > static_cast<unsigned long long>(kMaxSeed)) {
      throw std::invalid_argument(what + ": '" + s + "' is not a seed (an integer in [0, " +
                                  std::to_string(kMaxSeed) + "]); expected e.g. 1-5 or 1,2,7");
    }
    return static_cast<std::uint64_t>(x);
  };
  for (const std::string& part : SplitTopLevel(text)) {
    const std::size_t dash = part.find('-');
    const std::uint64_t a = number(part.substr(0, dash));
    const std::uint64_t b = dash == std::string::npos ? a : number(part.substr(dash + 1));
    if (b < a) throw std::invalid_argument(what + ": the range '" + part + "' runs backwards");
    if (b - a >= kMaxSeeds || seeds.size() + (b - a) >= kMaxSeeds)
      throw std::invalid_argument(what + ": more than " + std::to_string(kMaxSeeds) + " seeds");
    for (std::uint64_t s = a; s <= b; ++s) {
      if (!seen.insert(s).second)
        throw std::invalid_argument(what + ": the seed " + std::to_string(s) + " is given twice");
      seeds.push_back(s);
    }
  }
  return seeds;
}

Json SweepPlan::ToJson() const {
  Json grid_json = Json::array(), cells_json = Json::array();
  for (const GridField& g : grid) grid_json.push_back({{"field", g.field}, {"values", g.values}});
  for (const SweepCell& c : cells) {
    cells_json.push_back({{"name", c.name},
                          {"settings", c.settings},
                          {"values", c.values},
                          {"learner", c.learner},
                          {"seed", c.seed}});
  }
  return Json{{"scene_file", scene_file}, {"scene", scene},       {"base_settings", base_settings},
              {"grid", grid_json},        {"learners", learners}, {"seeds", seeds},
              {"cells", cells_json}};
}

SweepPlan SweepPlan::FromJson(const Json& j, const std::string& what) {
  try {
    SweepPlan p;
    p.scene_file = j.at("scene_file").get<std::string>();
    p.scene = j.at("scene");
    p.base_settings = j.at("base_settings").get<std::vector<std::string>>();
    for (const Json& g : j.at("grid")) p.grid.push_back({g.at("field"), g.at("values")});
    p.learners = j.at("learners").get<std::vector<std::string>>();
    p.seeds = j.at("seeds").get<std::vector<std::uint64_t>>();
    if (j.at("cells").size() > kMaxSweepCells)
      throw std::invalid_argument(what + ": more than " + std::to_string(kMaxSweepCells) +
                                  " cells");
    for (const Json& c : j.at("cells")) {
      p.cells.push_back(
          {c.at("name"), c.at("settings"), c.at("values"), c.at("learner"), c.at("seed")});
    }
    return p;
  } catch (const Json::exception& e) {
    throw std::invalid_argument(what + ": not a sweep plan (" + e.what() + ")");
  }
}

namespace {

// The plan's cells for its scene (plan->scene, scene_file and base_settings set).
SweepPlan PlanCells(SweepPlan plan, const std::vector<GridField>& grid,
                    std::vector<std::uint64_t> seeds) {
  plan.grid = grid;
  const Scene scene = SceneWith(plan.scene, plan.base_settings, plan.scene_file);
  if (seeds.empty()) seeds = scene.compare_seeds;
  if (seeds.empty()) seeds = {scene.seed};
  plan.seeds = seeds;
  const auto learners = SweptLearners(scene);
  for (const auto& l : learners) plan.learners.push_back(l.first);
  CheckCellCount(grid, learners.size(), seeds.size());
  const std::vector<std::string> names = FieldNames(grid);
  std::vector<std::size_t> index(grid.size(), 0);
  for (bool more = true; more;) {
    for (const auto& learner : learners) {
      for (std::uint64_t seed : seeds)
        plan.cells.push_back(MakeCell(grid, index, names, learner, learners.size() > 1, seed));
    }
    more = false;  // the odometer, last field fastest
    for (std::size_t f = grid.size(); f-- > 0 && !more;) {
      if (++index[f] < grid[f].values.size())
        more = true;
      else
        index[f] = 0;
    }
  }
  CheckNames(plan);
  CheckCells(plan);
  return plan;
}

// Whether a setting's last key is a file option of some plant type (model_path).
bool IsFileKey(const std::string& key) {
  const std::string last = key.substr(key.find_last_of('.') + 1);
  for (const std::string& type : PlantTypes()) {
    const PlantRegistration* r = FindPlant(type);
    if (r != nullptr &&
        std::find(r->file_options.begin(), r->file_options.end(), last) != r->file_options.end())
      return true;
  }
  return false;
}

// A file named on the command line is named from the working directory; a job line runs from
// any folder (a scheduler's), so the plan holds it absolute. `text` is a bare path or a JSON
// string; anything else is left as it is (the scene's check names it).
std::string AbsoluteFileValue(const std::string& text) {
  std::string path = text;
  const bool quoted = text.size() >= 2 && text.front() == '"' && text.back() == '"';
  if (quoted) {
    try {
      path = Json::parse(text).get<std::string>();
    } catch (const Json::exception&) {
      return text;
    }
  }
  if (path.empty() || fs::path(path).is_absolute()) return text;
  const std::string absolute = fs::absolute(path).lexically_normal().string();
  return quoted ? Json(absolute).dump() : absolute;
}

std::vector<std::string> WithAbsoluteFiles(std::vector<std::string> settings) {
  for (std::string& s : settings) {
    const std::size_t eq = s.find('=');
    if (eq == std::string::npos || !IsFileKey(s.substr(0, eq))) continue;
    s = s.substr(0, eq + 1) + AbsoluteFileValue(s.substr(eq + 1));
  }
  return settings;
}

}  // namespace

SweepPlan MakeSweepPlan(const std::string& scene_file,
                        const std::vector<std::string>& base_settings,
                        const std::vector<GridField>& grid, std::vector<std::uint64_t> seeds) {
  SweepPlan plan;
  plan.scene_file = fs::absolute(scene_file).lexically_normal().string();
  plan.scene = ReadSceneJson(plan.scene_file);
  plan.base_settings = WithAbsoluteFiles(base_settings);
  std::vector<GridField> absolute_grid = grid;
  for (GridField& g : absolute_grid)
    if (IsFileKey(g.field))
      for (std::string& v : g.values) v = AbsoluteFileValue(v);
  return PlanCells(std::move(plan), absolute_grid, std::move(seeds));
}

SweepPlan MakeSweepPlanOf(const Scene& scene, const std::vector<GridField>& grid,
                          std::vector<std::uint64_t> seeds) {
  SweepPlan plan;
  plan.scene_file = scene.file;
  plan.scene = scene.json;
  return PlanCells(std::move(plan), grid, std::move(seeds));
}

Scene CellScene(const SweepPlan& plan, const SweepCell& cell) {
  return SceneWith(plan.scene, SettingsOf(plan, cell), plan.scene_file);
}

std::vector<std::string> ValidationSettings() { return {"heldout.seed=9001", "heldout.count=100"}; }

void WriteSweepPlan(const SweepPlan& plan, const SweepFolder& folder) {
  EnsureWritableDir(folder.dir + "/cells");
  Json j = plan.ToJson();
  j["cache"] = folder.cache;
  j["plots"] = folder.plots;
  WriteFileDurably(folder.dir + "/sweep.json", j.dump(2) + "\n");
}

SweepFolder ReadSweepFolder(const std::string& dir) {
  const std::string what = "sweep plan '" + dir + "/sweep.json'";
  const Json j = ParseJson(ReadTextFileAtMost(dir + "/sweep.json", kMaxSweepPlanBytes, what), what);
  if (!j.is_object() || !j.contains("cache") || !j["cache"].is_string())
    throw std::invalid_argument("sweep plan '" + dir + "/sweep.json' names no cache folder");
  return {dir, j["cache"].get<std::string>(), j.value("plots", false)};
}

const char* ToString(CellStatus status) { return NameOf(status, kCellStatusNames); }

}  // namespace taskff
