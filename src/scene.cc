#include "src/scene.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "src/analytic_plant.h"
#include "src/random.h"

namespace taskff {
namespace {

// Reads a pair option: a number (both joints) or [joint1, joint2].
Eigen::Vector2d Pair(OptionReader* r, const Json& obj, const std::string& key, const Eigen::Vector2d& fallback) {
  if (!obj.contains(key)) {
    r->NumberVector(key, {fallback[0], fallback[1]});
    return fallback;
  }
  const Json& v = obj.at(key);
  if (v.is_number()) {
    const double x = r->Number(key, 0.0);
    return Eigen::Vector2d(x, x);
  }
  const std::vector<double> x = r->NumberVector(key, {});
  if (x.size() != 2) r->Fail(key, v, "must be a number or [joint1, joint2]");
  return Eigen::Vector2d(x[0], x[1]);
}

PlantSpec ParsePlant(const Json& j, const std::string& context, const std::string& prefix) {
  OptionReader r(j, context, "field", prefix);
  r.String("comment", "");
  PlantSpec spec;
  spec.type = r.String("type", "arm");
  if (spec.type != "arm" && spec.type != "analytic") r.Fail("type", spec.type, "must be arm or analytic");
  spec.noise = r.Number("noise", 0.0, "≥ 0", NonNegative);
  spec.allow_extrapolation = r.Bool("allow_extrapolation", false);
  if (spec.type == "arm") {
    ArmOptions& a = spec.arm;
    a.model_path = r.String("model_path", a.model_path);
    a.stiffness = Pair(&r, j, "stiffness", a.stiffness);
    a.rotor_inertia = Pair(&r, j, "rotor_inertia", a.rotor_inertia);
    a.drive_damping = Pair(&r, j, "drive_damping", a.drive_damping);
    a.kp = Pair(&r, j, "kp", a.kp);
    a.kd = Pair(&r, j, "kd", a.kd);
    a.payload = r.Number("payload", a.payload, "≥ 0", NonNegative);
    a.payload_is_task_parameter = r.Bool("payload_is_task_parameter", a.payload_is_task_parameter);
    a.payload_max = r.Number("payload_max", a.payload_max, "positive", Positive);
    a.spline_degree = r.Integer("spline_degree", a.spline_degree, 0);
    a.max_timestep = r.Number("max_timestep", a.max_timestep, "positive", Positive);
    a.integrator = r.String("integrator", a.integrator);
    std::string why;
    if (!a.IsValid(&why)) {
      throw std::invalid_argument(context + ": field '" + prefix.substr(0, prefix.size() - 1) + "': " + why);
    }
  }
  spec.json = r.Finish();
  if (spec.type == "arm") spec.json.erase("model_path");  // a path is not the model's identity
  return spec;
}

std::uint64_t ReadSeed(OptionReader* r, const std::string& key, std::uint64_t fallback) {
  const double x = r->Number(key, static_cast<double>(fallback));
  if (x < 0 || x != static_cast<double>(static_cast<std::uint64_t>(x)) || x > 9.0e15) {
    r->Fail(key, x, "must be an integer ≥ 0");
  }
  return static_cast<std::uint64_t>(x);
}

LearnerSpec ParseLearner(const Json& j, const std::string& context, const std::string& prefix) {
  OptionReader r(j, context, "field", prefix);
  r.String("comment", "");
  LearnerSpec spec;
  spec.name = r.String("name", "");
  if (spec.name.empty()) r.Fail("name", j.value("name", Json()), "is required");
  spec.label = r.String("label", spec.name);
  const Json* options = r.Object("options");
  spec.options = options != nullptr ? *options : Json::object();
  const std::string model = r.String("model", "scene");
  if (model != "scene" && model != "plant") r.Fail("model", model, "must be scene or plant");
  spec.true_model = model == "plant";
  r.Finish();
  return spec;
}

}  // namespace

void ApplySetting(Json* scene, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument("--set '" + assignment + "': expected key=value, e.g. learner.options.rho=1e-6");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  Json value;
  try {
    value = Json::parse(text);
  } catch (const Json::exception&) {  // parse errors, and numbers out of range (1e777)
    value = text;  // a bare word is a string
  }
  Json* node = scene;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw std::invalid_argument("--set '" + assignment + "': empty key in the path");
    if (!node->is_object()) {
      throw std::invalid_argument("--set '" + assignment + "': '" + path.substr(0, start - 1) +
                                  "' is not an object");
    }
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    node = &(*node)[key];
    if (node->is_null()) *node = Json::object();
    start = dot + 1;
  }
}

Scene LoadScene(const std::string& path, const std::vector<std::string>& settings) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("scene '" + path + "' cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  Json json;
  try {
    json = Json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const Json::exception& e) {  // parse errors, and numbers out of range (1e777)
    throw std::invalid_argument("scene '" + path + "' is not valid JSON: " + e.what());
  }
  for (const std::string& s : settings) ApplySetting(&json, s);
  return ParseScene(json, path);
}

Scene ParseScene(const Json& json, const std::string& file) {
  const std::string context = "scene '" + file + "'";
  OptionReader r(json, context, "field");
  Scene s;
  s.file = file;
  s.json = json;
  r.String("comment", "");
  std::string stem = file.substr(file.find_last_of('/') + 1);
  stem = stem.substr(0, stem.find('.'));
  s.name = r.String("name", stem);
  s.description = r.String("description", "");
  s.seed = ReadSeed(&r, "seed", 1);

  const Json* plant = r.Object("plant");
  s.plant = ParsePlant(plant ? *plant : Json::object(), context, "plant.");
  if (const Json* model = r.Object("model")) s.model = ParsePlant(*model, context, "model.");

  {
    const Json* tasks = r.Object("tasks");
    OptionReader t(tasks ? *tasks : Json::object(), context, "field", "tasks.");
    t.String("comment", "");
    const std::string generator = t.String("generator", "chained");
    try {
      s.generator = ParseTaskGenerator(generator);
    } catch (const std::invalid_argument&) {
      t.Fail("generator", generator, "must be chained, uniform or list");
    }
    s.task_count = t.Integer("count", 500, 1);
    if (const Json* list = t.Raw("list")) {
      if (!list->is_array() || list->empty()) t.Fail("list", *list, "must be a non-empty array of tasks");
      for (const Json& p : *list) {
        if (!p.is_array() || p.empty()) t.Fail("list", p, "every task must be an array of numbers");
        Eigen::VectorXd v(static_cast<Eigen::Index>(p.size()));
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (!p[i].is_number()) t.Fail("list", p, "every task must be an array of numbers");
          v[static_cast<Eigen::Index>(i)] = p[i].get<double>();
        }
        s.task_list.push_back(v);
      }
    }
    if (s.generator == TaskGenerator::kList && s.task_list.empty()) {
      t.Fail("list", Json(), "is required by the list generator");
    }
    t.Finish();
  }

  if (const Json* learner = r.Object("learner")) {
    s.learner = ParseLearner(*learner, context, "learner.");
  } else {
    s.learner.name = s.learner.label = "zero";
  }

  {
    const Json* heldout = r.Object("heldout");
    OptionReader h(heldout ? *heldout : Json::object(), context, "field", "heldout.");
    h.String("comment", "");
    s.heldout_count = h.Integer("count", 200, 1);
    s.heldout_seed = ReadSeed(&h, "seed", 777);
    s.heldout_at = h.IntVector("at", {}, 0, /*allow_empty=*/true);
    for (int at : s.heldout_at) {
      if (at > s.task_count) h.Fail("at", s.heldout_at, "every entry must be ≤ tasks.count = " + std::to_string(s.task_count));
    }
    h.Finish();
  }
  {
    const Json* output = r.Object("output");
    OptionReader o(output ? *output : Json::object(), context, "field", "output.");
    o.String("comment", "");
    s.plots = o.Bool("plots", true);
    s.checkpoint_every = o.Integer("checkpoint_every", 50, 0);
    o.Finish();
  }
  if (const Json* compare = r.Object("compare")) {
    OptionReader c(*compare, context, "field", "compare.");
    c.String("comment", "");
    if (const Json* list = c.Raw("learners")) {
      if (!list->is_array() || list->empty()) c.Fail("learners", *list, "must be a non-empty array");
      for (std::size_t i = 0; i < list->size(); ++i) {
        s.compare_learners.push_back(
            ParseLearner(list->at(i), context, "compare.learners[" + std::to_string(i) + "]."));
      }
    }
    for (double seed : c.NumberVector("seeds", {1, 2, 3, 4, 5})) {
      if (seed < 0 || seed != static_cast<double>(static_cast<std::uint64_t>(seed))) {
        c.Fail("seeds", compare->at("seeds"), "every entry must be an integer ≥ 0");
      }
      s.compare_seeds.push_back(static_cast<std::uint64_t>(seed));
    }
    s.compare_table_at = c.IntVector("table_at", {}, 0, /*allow_empty=*/true);
    for (int at : s.compare_table_at) {
      if (at != s.task_count && std::find(s.heldout_at.begin(), s.heldout_at.end(), at) == s.heldout_at.end()) {
        c.Fail("table_at", s.compare_table_at, "every entry must be a held-out checkpoint (heldout.at or tasks.count)");
      }
    }
    c.Finish();
  }
  r.Finish();
  // The plants must build (their model files load); the task box decides whether
  // listed tasks fit.
  auto build = [&](const PlantSpec& spec, const std::string& field) {
    try {
      return MakePlant(spec, 0);
    } catch (const std::exception& e) {
      throw std::invalid_argument(context + ": field '" + field + "' = \"" + spec.arm.model_path + "\": " + e.what());
    }
  };
  const std::unique_ptr<Plant> plant_for_box = build(s.plant, "plant.model_path");
  if (s.model) build(*s.model, "model.model_path");
  for (std::size_t i = 0; i < s.task_list.size(); ++i) {
    const std::string why = plant_for_box->task_box().Violation(s.task_list[i]);
    if (!why.empty() && !s.plant.allow_extrapolation) {
      throw std::invalid_argument(context + ": field 'tasks.list[" + std::to_string(i) + "]': " + why);
    }
  }
  return s;
}

std::unique_ptr<Plant> MakePlant(const PlantSpec& spec, std::uint64_t noise_seed) {
  std::unique_ptr<Plant> plant;
  if (spec.type == "analytic") plant = std::make_unique<AnalyticPlant>();
  else plant = std::make_unique<ArmPlant>(spec.arm);
  plant->set_allow_extrapolation(spec.allow_extrapolation);
  plant->SetMeasurementNoise(spec.noise, noise_seed);
  return plant;
}

std::vector<Eigen::VectorXd> SceneTasks(const Scene& scene, const TaskBox& box) {
  return MakeTasks(scene.generator, box, scene.task_count, DeriveSeed(scene.seed, "tasks"), scene.task_list);
}

std::vector<Eigen::VectorXd> HeldoutTasks(const Scene& scene, const TaskBox& box) {
  return MakeTasks(TaskGenerator::kUniform, box, scene.heldout_count, DeriveSeed(scene.heldout_seed, "heldout"));
}

}  // namespace taskff
