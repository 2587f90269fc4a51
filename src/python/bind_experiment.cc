// Scenes and runs from Python: the same loader and checks as the CLI, the same files.
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "learners/registry.h"
#include "src/experiments/bench.h"
#include "src/experiments/experiment.h"
#include "src/experiments/scene_learner.h"
#ifdef TASKFF_WITH_RENDER
#include "src/rendering/render_motion.h"
#endif
#include "src/python/bindings.h"
#include "src/python/convert.h"

namespace taskff::python {

namespace {

using ScenePtr = std::shared_ptr<Scene>;

// {"a.b": value} as the CLI's --set a.b=<value as JSON>.
std::vector<std::string> Settings(const py::dict& set) {
  std::vector<std::string> settings;
  for (const auto& item : set) {
    const std::string key = py::str(item.first).cast<std::string>();
    settings.push_back(key + "=" + ToJson(item.second, "set['" + key + "']").dump());
  }
  return settings;
}

// What loading does not check, a scene's learner options against its plant, checked at
// once where the learner is one the registry knows (a Python learner registered later is
// checked when it runs).
void CheckKnownLearner(const Scene& scene) {
  const std::vector<std::string> names = LearnerNames();
  if (std::find(names.begin(), names.end(), scene.learner.name) != names.end())
    CheckSceneRunnable(scene);
}

ScenePtr LoadSceneFromPython(const std::string& path, const py::dict& set) {
  auto scene = std::make_shared<Scene>(LoadScene(path, Settings(set)));
  CheckKnownLearner(*scene);
  for (const std::string& notice : scene->notices) {
    if (PyErr_WarnEx(PyExc_UserWarning, ("taskff: note: " + notice).c_str(), 1) < 0)
      throw py::error_already_set();  // warnings turned into errors
  }
  return scene;
}

ScenePtr SceneFromDict(const py::dict& json, const std::string& file) {
  auto scene = std::make_shared<Scene>(ParseScene(ToJson(json, "scene"), file));
  CheckKnownLearner(*scene);
  return scene;
}

py::dict ResultToPython(const RunResult& r) {
  py::list checkpoints;
  for (const Checkpoint& c : r.checkpoints) {
    py::dict d;
    d["tasks"] = c.tasks;
    d["mean_y0"] = c.mean_y0;
    d["mean_y"] = c.mean_y;
    d["reduction"] = c.reduction;
    d["diverged"] = c.diverged;
    d["learning_runs"] = ToPython(c.runs.ToJson());
    checkpoints.append(d);
  }
  py::dict out;
  out["checkpoints"] = checkpoints;
  out["online_norm_y"] = VectorArray(Eigen::Map<const Eigen::VectorXd>(
      r.online_norm_y.data(), static_cast<Eigen::Index>(r.online_norm_y.size())));
  out["summary"] = ToPython(r.summary);
  out["timing"] = ToPython(r.timing);
  return out;
}

// motion_strip.png, as the program draws it after a run: a picture, not a result (a
// one-line notice if it cannot be drawn).
void WriteStrip(const Scene& scene, const std::string& dir) {
#ifdef TASKFF_WITH_RENDER
  TryWriteRunStrip(*MakePlant(scene.plant, 0), dir, "taskff.run");
#else
  (void)scene;
  (void)dir;
#endif
}

py::dict Run(const ScenePtr& scene, const std::string& out, bool resume, int threads, bool progress,
             bool plots, const std::string& cache_dir) {
  if (threads < 0) throw std::invalid_argument("threads: " + std::to_string(threads) + " (≥ 0)");
  RunOptions options;
  options.out_dir = out;
  options.cache_dir = cache_dir;
  options.threads = threads;
  options.progress = progress;
  options.plots = plots;
  options.resume = resume;
  if (plots && scene->plots)
    options.extra_files = [scene](OutputFolder& folder) { WriteStrip(*scene, folder.dir()); };
  options.interrupted = [] {  // Ctrl-C: Python's handler runs here, between two tasks
    py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  };
  RunResult r;
  {
    // SIGINT and SIGTERM stop the run at its next step (a task, a plan's, an identification's),
    // wherever it is: Python's own handler would raise inside a learner's code instead.
    ClearStopRequest();  // a session goes on after a stopped run: this one starts afresh
    const StopOnSignals stop_on_signals;
    py::gil_scoped_release release;  // a Python learner takes the GIL when it is called
    CheckSceneRunnable(*scene);
    r = RunScene(*scene, options);
  }
  return ResultToPython(r);
}

py::object Compare(const ScenePtr& scene, const std::string& out, int jobs,
                   const std::string& cache_dir) {
  if (scene->compare_learners.empty())
    throw std::invalid_argument("scene '" + scene->file +
                                "': field 'compare.learners' is required by taskff.compare");
  if (jobs < 1) throw std::invalid_argument("jobs: " + std::to_string(jobs) + " (≥ 1)");
  Json table;
  {
    ClearStopRequest();
    const StopOnSignals stop_on_signals;
    py::gil_scoped_release release;
    table = RunComparison(*scene, out, jobs, cache_dir);  // the program's sweep, in-process
  }
  return ToPython(table);
}

// The bench of one learner (a learner object as JSON text, or a scene file) in this process,
// into `out` (empty: the program's default); returns the folder and the scorecard.
std::pair<std::string, std::string> Bench(const std::string& protocol, const std::string& learner,
                                          const std::string& out, int jobs,
                                          const std::string& cache_dir,
                                          const std::string& bench_dir) {
  if (jobs < 1) throw std::invalid_argument("jobs: " + std::to_string(jobs) + " (≥ 1)");
  const BenchFolder f{ReadBenchProtocol(protocol, bench_dir), Json::array({BenchLearner(learner)}),
                      false, ""};
  const std::string dir = out.empty() ? DefaultBenchOut(f) : out;
  ClearStopRequest();
  const StopOnSignals stop_on_signals;
  py::gil_scoped_release release;
  return {dir, RunBench(f, dir, jobs, cache_dir)};
}

}  // namespace

void BindExperiment(py::module_& m) {
  py::class_<Scene, std::shared_ptr<Scene>>(m, "Scene", R"doc(
A scene: one experiment (plant, tasks, learner, held-out set, outputs), loaded and checked
as the taskff program loads it. Read-only; its JSON (after the settings) is scene.json.)doc")
      .def_readonly("file", &Scene::file)
      .def_readonly("name", &Scene::name)
      .def_readonly("description", &Scene::description)
      .def_readonly("seed", &Scene::seed)
      .def_readonly("task_count", &Scene::task_count)
      .def_readonly("heldout_count", &Scene::heldout_count)
      .def_property_readonly("learner", [](const Scene& s) { return s.learner.name; })
      .def_property_readonly(
          "json", [](const Scene& s) { return ToPython(s.json); },
          "The scene as loaded (after the settings), a dict.")
      .def("__repr__", [](const Scene& s) {
        return "<taskff.Scene '" + s.name + "' from " + s.file + ": " +
               std::to_string(s.task_count) + " tasks, learner " + s.learner.name + ">";
      });
  m.def("load_scene", &LoadSceneFromPython, py::arg("path"), py::arg("set") = py::dict(), R"doc(
Reads and checks a scene file. set: {"field.path": value} applied as the CLI's --set. A bad
scene is ValueError naming the file, the field and the value (the CLI's message).)doc");
  m.def("scene_from_dict", &SceneFromDict, py::arg("scene"), py::arg("file") = "<python>",
        "A scene from a dict, checked as a file is; `file` names it in messages.");
  m.def("_run", &Run, py::arg("scene"), py::arg("out"), py::arg("resume"), py::arg("threads"),
        py::arg("progress"), py::arg("plots"), py::arg("cache_dir"));
  m.def("_compare", &Compare, py::arg("scene"), py::arg("out"), py::arg("jobs"),
        py::arg("cache_dir"));
  m.def("_bench", &Bench, py::arg("protocol"), py::arg("learner"), py::arg("out"), py::arg("jobs"),
        py::arg("cache_dir"), py::arg("bench_dir"));
  m.attr("_bench_dir") = TASKFF_BENCH_DIR;  // the protocols, as the program finds them
  m.def("default_cache_dir", &DefaultCacheDir,
        "The offline cache the taskff program uses: $TASKFF_CACHE, else ~/.cache/taskff.");
  m.def("worker_threads", &WorkerThreads, py::arg("requested"),
        "The worker threads of a run asking for `requested` (0: all cores).");
}

}  // namespace taskff::python
