#include "src/experiments/scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "src/experiments/scene_compare.h"
#include "src/experiments/scene_settings.h"
#include "src/io/files.h"
#include "src/io/text.h"
#include "src/numerics/random.h"
#include "src/plants/plant_registry.h"

namespace taskff {
namespace {

// Reads a plant object (the keys every plant has, then the type's own through the plant
// registry) and builds the plant; *spec receives what was read.
std::unique_ptr<Plant> ReadAndBuildPlant(const Json& j, const std::string& context,
                                         const std::string& prefix, PlantSpec* spec) {
  OptionReader r(j, context, "field", prefix);
  r.String("comment", "");
  spec->type = r.String("type", "arm");
  const PlantRegistration* registration = FindPlant(spec->type);
  if (registration == nullptr) {
    const std::string hint = Suggestion(spec->type, PlantTypes());
    r.Fail("type", spec->type,
           "must be " + OneOf(PlantTypes()) + (hint.rfind("did", 0) == 0 ? " (" + hint + ")" : ""));
  }
  spec->noise = r.Number("noise", 0.0, "≥ 0", NonNegative);
  spec->allow_extrapolation = r.Bool("allow_extrapolation", false);
  std::unique_ptr<Plant> plant = registration->build(&r, j);
  spec->options = j;
  spec->json = r.Finish();
  for (const std::string& key : registration->file_options) {
    if (!spec->json.contains(key) || !spec->json[key].is_string()) continue;
    const std::string path = spec->json[key].get<std::string>();
    // The plant's identity: every file it is built from, by content (an included file too).
    spec->json.erase(key);
    spec->json[key + "_fnv1a64"] =
        registration->hash_of ? registration->hash_of(path) : Fnv1a64Hex(ReadTextFile(path));
    const std::vector<std::string> files =
        registration->files_of ? registration->files_of(path) : std::vector<std::string>{path};
    for (const std::string& f : files) spec->files.push_back({f, Fnv1a64Hex(ReadTextFile(f))});
  }
  plant->set_allow_extrapolation(spec->allow_extrapolation);
  return plant;
}

std::uint64_t ReadSeed(OptionReader* r, const std::string& key, std::uint64_t fallback) {
  const double x = r->Number(key, static_cast<double>(fallback));
  if (!(x >= 0 && x <= static_cast<double>(kMaxSeed)) || x != std::floor(x)) {
    r->Fail(key, x, "must be an integer in [0, " + std::to_string(kMaxSeed) + "]");
  }
  return static_cast<std::uint64_t>(x);
}

}  // namespace

std::size_t Scene::EpochAt(int tasks) const {
  std::size_t e = 0;
  while (e < events.size() && events[e].at <= tasks) ++e;
  return e;
}

std::map<std::string, std::string> Scene::InputFiles() const {
  std::map<std::string, std::string> files(plant.files.begin(), plant.files.end());
  if (model) files.insert(model->files.begin(), model->files.end());
  for (const SceneEvent& e : events) files.insert(e.plant.files.begin(), e.plant.files.end());
  return files;
}

std::vector<int> Scene::HeldoutCheckpoints() const {
  std::vector<int> at = heldout_at;
  at.push_back(task_count);
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  return at;
}

namespace {

// A model file named in a scene file relative to it: the path from the working directory.
void ResolveBeside(const std::string& scene_file, Json* path) {
  if (path == nullptr || !path->is_string()) return;
  const std::filesystem::path p(path->get<std::string>());
  if (p.empty() || p.is_absolute()) return;
  std::error_code ec;
  const std::filesystem::path folder =
      std::filesystem::absolute(std::filesystem::path(scene_file).parent_path(), ec);
  if (!ec) *path = (folder / p).lexically_normal().string();
}

Json* Member(Json* object, const char* key) {
  return object->is_object() && object->contains(key) ? &(*object)[key] : nullptr;
}

}  // namespace

Json ReadSceneJson(const std::string& path) {
  const std::string what = "scene '" + path + "'";
  Json json =
      ParseJson(ReadTextFileAtMost(path, kSceneJsonLimits.max_bytes, what), what, kSceneJsonLimits);
  // Model files the file names relative to itself (a --set value is the working
  // directory's, as every path on the command line).
  for (const char* section : {"plant", "model"}) {
    if (Json* s = Member(&json, section)) ResolveBeside(path, Member(s, "model_path"));
  }
  if (Json* events = Member(&json, "events"); events != nullptr && events->is_array()) {
    for (Json& e : *events)
      if (Json* set = Member(&e, "set")) ResolveBeside(path, Member(set, "plant.model_path"));
  }
  return json;
}

Scene SceneWith(Json json, const std::vector<std::string>& settings, const std::string& file) {
  const Json file_count = TaskCountOf(json);  // the one field the rule needs of the file
  for (const std::string& s : settings) ApplySetting(&json, s);
  std::vector<std::string> notices = ShortenToTaskCount(&json, file_count, settings);
  Scene scene = ParseScene(json, file);
  scene.notices = std::move(notices);
  return scene;
}

Scene LoadScene(const std::string& path, const std::vector<std::string>& settings) {
  return SceneWith(ReadSceneJson(path), settings, path);
}

namespace {

// "tasks": the generator, the count and a listed sequence.
void ParseTasks(OptionReader* top, const std::string& context, Scene* s) {
  const Json* tasks = top->Object("tasks");
  OptionReader t(tasks ? *tasks : Json::object(), context, "field", "tasks.");
  t.String("comment", "");
  const std::string generator = t.String("generator", "chained");
  try {
    s->generator = ParseTaskGenerator(generator);
  } catch (const std::invalid_argument&) {
    const std::string hint = Suggestion(generator, {"chained", "uniform", "list"});
    t.Fail(
        "generator", generator,
        "must be chained, uniform or list" + (hint.rfind("did", 0) == 0 ? " (" + hint + ")" : ""));
  }
  s->task_count = t.Integer("count", 500, 1, kMaxTaskCount);
  if (const Json* list = t.Raw("list")) {
    if (!list->is_array() || list->empty())
      t.Fail("list", *list, "must be a non-empty array of tasks");
    for (const Json& p : *list) {
      if (!p.is_array() || p.empty()) t.Fail("list", p, "every task must be an array of numbers");
      Eigen::VectorXd v(static_cast<Eigen::Index>(p.size()));
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p[i].is_number()) t.Fail("list", p, "every task must be an array of numbers");
        v[static_cast<Eigen::Index>(i)] = p[i].get<double>();
      }
      s->task_list.push_back(v);
    }
  }
  if (s->generator == TaskGenerator::kList && s->task_list.empty()) {
    t.Fail("list", Json(), "is required by the list generator");
  }
  t.Finish();
}

// "heldout": the set's size, seed and checkpoints.
void ParseHeldout(OptionReader* top, const std::string& context, Scene* s) {
  const Json* heldout = top->Object("heldout");
  OptionReader h(heldout ? *heldout : Json::object(), context, "field", "heldout.");
  h.String("comment", "");
  s->heldout_count = h.Integer("count", 200, 1, kMaxHeldoutCount);
  s->heldout_seed = ReadSeed(&h, "seed", 777);
  s->heldout_at = h.IntVector("at", {}, 0, /*allow_empty=*/true, kMaxTaskCount);
  s->heldout_refine = h.Integer("refine", 1, 1, kMaxRefine);
  for (int at : s->heldout_at) {
    if (at > s->task_count)
      h.Fail("at", s->heldout_at,
             "every entry must be ≤ tasks.count = " + std::to_string(s->task_count));
  }
  h.Finish();
}

// "output": plots and checkpoints.
void ParseOutput(OptionReader* top, const std::string& context, Scene* s) {
  const Json* output = top->Object("output");
  OptionReader o(output ? *output : Json::object(), context, "field", "output.");
  o.String("comment", "");
  s->plots = o.Bool("plots", true);
  s->checkpoint_every = o.Integer("checkpoint_every", 50, 0);
  o.Finish();
}

// One event: its task and its settings, applied to *plant (the plant object so far).
SceneEvent ParseEvent(const Json& j, const std::string& context, const std::string& prefix,
                      Json* plant) {
  OptionReader e(j, context, "field", prefix);
  e.String("comment", "");
  SceneEvent event;
  if (!j.is_object() || !j.contains("at")) e.Fail("at", Json(), "is required");
  event.at = e.Integer("at", 1, 1);
  const Json* set = e.Object("set");
  if (set == nullptr || set->empty())
    e.Fail("set", set ? *set : Json(), "must be a non-empty object of plant options");
  event.set = *set;
  e.Finish();
  for (const auto& [key, value] : set->items()) {
    const std::string option = key.rfind("plant.", 0) == 0 ? key.substr(6) : "";
    if (option.empty() || option.find('.') != std::string::npos || option == "type") {
      throw std::invalid_argument(
          context + ": field '" + prefix + "set." + key +
          "': an event sets a plant option, as plant.<option> (not the type)");
    }
    (*plant)[option] = value;
  }
  return event;
}

// What a scene's checks need of a plant: its sizes and task box.
struct PlantShape {
  int nu, ny;
  TaskBox box;
  int np() const { return box.dim(); }
};

// The shape of the plant a plant object builds, the plant built once per distinct object
// in a process (a sweep's planning loads one scene per cell, the fuzzer thousands): the
// arm's build compiles constants of its MuJoCo model. Only successes are kept, so every
// error is raised as before. (The run builds its plant afresh, MakePlant, so a model file
// changed during the process is seen there.)
PlantShape ReadPlantShape(const Json& j, const std::string& context, const std::string& prefix,
                          PlantSpec* spec) {
  static std::mutex mutex;
  static std::map<std::string, std::pair<PlantShape, PlantSpec>> memo;
  const std::string key = j.dump();
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = memo.find(key);
    if (it != memo.end()) {
      *spec = it->second.second;
      return it->second.first;
    }
  }
  const std::unique_ptr<Plant> plant = ReadAndBuildPlant(j, context, prefix, spec);
  PlantShape shape{plant->nu(), plant->ny(), plant->task_box()};
  const std::lock_guard<std::mutex> lock(mutex);
  if (memo.size() >= 64) memo.clear();  // bounded: a fuzzer's objects are mostly distinct
  memo.emplace(key, std::make_pair(shape, *spec));
  return shape;
}

// "events": each builds the plant it leaves (named by its own field in errors), which must
// have the sizes and the task box of the scene's plant.
void ParseEvents(OptionReader* top, const std::string& context, const PlantShape& first, Scene* s) {
  const Json* list = top->Raw("events");
  if (list == nullptr) return;
  if (!list->is_array())
    top->Fail("events", *list, "must be an array of {\"at\": task, \"set\": {…}}");
  Json plant = s->plant.options;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string prefix = "events[" + std::to_string(i) + "].";
    if (!list->at(i).is_object()) {
      top->Fail(prefix.substr(0, prefix.size() - 1), list->at(i),
                "must be an object {\"at\": task, \"set\": {…}}");
    }
    SceneEvent event = ParseEvent(list->at(i), context, prefix, &plant);
    if (event.at > s->task_count) {
      top->Fail(prefix + "at", event.at,
                "must be ≤ tasks.count = " + std::to_string(s->task_count));
    }
    if (!s->events.empty() && event.at <= s->events.back().at) {
      top->Fail(prefix + "at", event.at,
                "events must be in task order, one per task (the previous is at " +
                    std::to_string(s->events.back().at) + ")");
    }
    const PlantShape changed = ReadPlantShape(plant, context, prefix + "set.plant.", &event.plant);
    if (changed.np() != first.np() || changed.nu != first.nu || changed.ny != first.ny ||
        changed.box.lower() != first.box.lower() || changed.box.upper() != first.box.upper()) {
      throw std::invalid_argument(context + ": field '" + prefix +
                                  "set': the changed plant must keep the sizes of U "
                                  "and Y and the task box (" +
                                  std::to_string(first.nu) + ", " + std::to_string(first.ny) +
                                  ", " + std::to_string(first.np()) + " parameters)");
    }
    s->events.push_back(std::move(event));
  }
}

}  // namespace

bool SameRun(const Json& a, const Json& b) {
  if (!a.is_object() || !b.is_object()) return a == b;
  Json x = a, y = b;
  x.erase("compare");
  y.erase("compare");
  return x == y;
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
  const PlantShape plant_for_box =
      ReadPlantShape(plant ? *plant : Json::object(), context, "plant.", &s.plant);
  if (const Json* model = r.Object("model"))
    ReadPlantShape(*model, context, "model.", &s.model.emplace());
  const PlantRegistration* registration = FindPlant(s.plant.type);
  ReadPlantShape(registration->nominal ? registration->nominal(s.plant.options) : s.plant.options,
                 context, "plant.", &s.nominal);

  ParseTasks(&r, context, &s);
  ParseEvents(&r, context, plant_for_box, &s);
  if (const Json* learner = r.Object("learner")) {
    s.learner = ParseLearner(*learner, context, "learner.");
  } else {
    s.learner.name = s.learner.label = "zero";
  }

  ParseHeldout(&r, context, &s);
  ParseOutput(&r, context, &s);
  ParseCompare(&r, context, &s);
  r.Finish();
  // The task box decides whether listed tasks fit.
  for (std::size_t i = 0; i < s.task_list.size(); ++i) {
    const std::string why = plant_for_box.box.Violation(s.task_list[i]);
    if (!why.empty() && !s.plant.allow_extrapolation) {
      throw std::invalid_argument(context + ": field 'tasks.list[" + std::to_string(i) +
                                  "]': " + why);
    }
  }
  return s;
}

std::unique_ptr<Plant> MakePlant(const PlantSpec& spec, std::uint64_t noise_seed) {
  PlantSpec read;
  std::unique_ptr<Plant> plant = ReadAndBuildPlant(spec.options, "plant", "", &read);
  plant->SetMeasurementNoise(spec.noise, noise_seed);
  return plant;
}

std::unique_ptr<Plant> MakePlantFromSection(const Json& section, const std::string& what,
                                            std::uint64_t noise_seed) {
  return MakePlant(ParseScene(Json{{"plant", section}}, what).plant, noise_seed);
}

std::vector<Eigen::VectorXd> SceneTasks(const Scene& scene, const TaskBox& box) {
  return MakeTasks(scene.generator, box, scene.task_count, DeriveSeed(scene.seed, "tasks"),
                   scene.task_list);
}

std::vector<Eigen::VectorXd> HeldoutTasks(const Scene& scene, const TaskBox& box) {
  return MakeTasks(TaskGenerator::kUniform, box, scene.heldout_count,
                   DeriveSeed(scene.heldout_seed, "heldout"));
}

}  // namespace taskff
