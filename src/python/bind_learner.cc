// Learners from Python: every registered learner (C++ or Python) built by name, its
// propose / observe / predict on numpy arrays, its state as a dict; and the registration
// of learners written in Python (python_learner.h).
#include <pybind11/stl.h>

#include <cctype>
#include <cmath>

#include "learners/adaptive_affine.h"
#include "learners/registry.h"
#include "src/numerics/rbf.h"
#include "src/plants/channel_map_plant.h"
#include "src/python/bindings.h"
#include "src/python/convert.h"
#include "src/python/plant_handle.h"
#include "src/python/python_learner.h"

namespace taskff::python {

namespace {

LearnerContext MakeContext(const std::shared_ptr<PlantHandle>& plant,
                           const std::shared_ptr<PlantHandle>& model, const std::string& cache_dir,
                           int threads) {
  if (!plant) throw std::invalid_argument("plant: a taskff.Plant is needed, got None");
  if (threads < 1) throw std::invalid_argument("threads: " + std::to_string(threads) + " (≥ 1)");
  LearnerContext c = LearnerContext::ForPlant(*plant->plant);
  if (model) {
    std::lock_guard<std::mutex> lock(model->mutex);
    c.SetModel(*ChannelMapPlant::MeasuredAs(model->plant->Clone(), *plant->plant),
               "python:" + model->plant->name());
  }
  c.cache = OfflineCache(cache_dir);
  c.threads = threads;
  return c;
}

// The context for make_learner: a LearnerContext as given, or one for a Plant (the plant
// itself as the offline model of the learners that use one).
LearnerContext ContextFrom(const py::handle& object, const std::string& name) {
  if (py::isinstance<LearnerContext>(object)) return object.cast<LearnerContext>();
  if (py::isinstance<PlantHandle>(object)) {
    const auto plant = object.cast<std::shared_ptr<PlantHandle>>();
    const bool wants_model = TraitsOfLearner(name).model != LearnerTraits::Model::kNone;
    return MakeContext(plant, wants_model ? plant : nullptr, "", 1);
  }
  throw std::invalid_argument("context: a taskff.LearnerContext or a taskff.Plant, got a " +
                              std::string(py::str(py::type::handle_of(object).attr("__name__"))));
}

py::object MakeLearnerFromPython(const std::string& name, const py::object& options,
                                 const py::handle& context) {
  const Json opts = options.is_none() ? Json::object() : ToJson(options, "options");
  LearnerContext c = ContextFrom(context, name);
  std::unique_ptr<Learner> learner;
  {
    py::gil_scoped_release release;  // offline work (best_fit's fit) runs without the GIL
    learner = MakeLearner(name, opts, c);
  }
  if (auto* in_python = dynamic_cast<PythonLearner*>(learner.get())) return in_python->instance();
  return py::cast(std::shared_ptr<Learner>(std::move(learner)));
}

TaskResult ResultFrom(const py::handle& y, int ny) {
  TaskResult r;
  r.y = ToVector(y, ny, "y", /*allow_nan=*/true);
  if (!r.y.allFinite()) {
    r.status = TaskStatus::kDiverged;
    r.message = "Y not finite";
  }
  return r;
}

// An RBF network on the box [lower, upper]: width one number or one per axis.
RbfNetwork MakeRbfNetwork(const py::handle& lower, const py::handle& upper, std::vector<int> nodes,
                          const py::handle& width, const std::string& kernel) {
  const Eigen::VectorXd lo = ToVector(lower, -1, "lower");
  const Eigen::VectorXd hi = ToVector(upper, lo.size(), "upper");
  const TaskBox box = TaskBox::Numbered(lo, hi);
  std::vector<double> widths;
  try {
    if (py::isinstance<py::float_>(width) || py::isinstance<py::int_>(width))
      widths.assign(lo.size(), width.cast<double>());
    else
      widths = width.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw std::invalid_argument("width: " + std::string(py::repr(width)) +
                                " is not a number or a list of numbers");
  }
  return RbfNetwork(box, std::move(nodes), std::move(widths), ParseRbfKernel(kernel));
}

void BindOutcome(py::module_& m) {
  py::enum_<Outcome> outcome(m, "Outcome", R"doc(
What a learner's observe did with a task; str(o) is the name curve.csv writes. A Python
learner's observe may return one, its name ('updated', …) or None (updated).)doc");
  for (const EnumName<Outcome>& e : kOutcomeNames) {
    std::string upper = e.name;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    outcome.value(upper.c_str(), e.value);
  }
  outcome.attr("__str__") =
      py::cpp_function([](Outcome o) { return std::string(ToString(o)); }, py::is_method(outcome));
}

void BindRbfNetwork(py::module_& m) {
  py::class_<RbfNetwork>(m, "RbfNetwork", R"doc(
An RBF network on a uniform grid over a box (the learners' networks; docs/learners.md):
RbfNetwork(lower, upper, nodes, width, kernel="gaussian"), width one number or one per
axis. regressor(p) is Φ(p), one entry per node.)doc")
      .def(py::init(&MakeRbfNetwork), py::arg("lower"), py::arg("upper"), py::arg("nodes"),
           py::arg("width"), py::arg("kernel") = "gaussian")
      .def_property_readonly("size", &RbfNetwork::size)
      .def_property_readonly("centers",
                             [](const RbfNetwork& n) { return MatrixArray(n.centers()); })
      .def(
          "regressor",
          [](const RbfNetwork& n, const py::handle& p) {
            return VectorArray(n.Regressor(ToVector(p, n.dim(), "p")));
          },
          py::arg("p"), "Φ(p) (size,).");
}

void BindLearnerContext(py::module_& m) {
  py::class_<LearnerContext>(m, "LearnerContext", R"doc(
What a learner may know of the set-up: sizes, the task box and, for the model-based
learners, an offline model plant (possibly with wrong parameters).)doc")
      .def(py::init(&MakeContext), py::arg("plant"), py::arg("model") = nullptr,
           py::arg("cache_dir") = "", py::arg("threads") = 1)
      .def_readonly("np", &LearnerContext::np)
      .def_readonly("nu", &LearnerContext::nu)
      .def_readonly("ny", &LearnerContext::ny)
      .def_property_readonly("box_lower",
                             [](const LearnerContext& c) { return VectorArray(c.box_lower); })
      .def_property_readonly("box_upper",
                             [](const LearnerContext& c) { return VectorArray(c.box_upper); })
      .def_property_readonly(
          "model",
          [](const LearnerContext& c) -> py::object {
            if (!c.model) return py::none();
            return py::cast(std::make_shared<PlantHandle>(c.model->Clone()));
          },
          "A copy of the offline model plant, or None.")
      .def_property_readonly("cache_dir", [](const LearnerContext& c) { return c.cache.dir(); })
      .def_readonly("threads", &LearnerContext::threads)
      .def("__deepcopy__", [](const LearnerContext& c, py::dict) { return c; })
      .def("__repr__", [](const LearnerContext& c) {
        return "<taskff.LearnerContext np=" + std::to_string(c.np) + " nu=" + std::to_string(c.nu) +
               " ny=" + std::to_string(c.ny) + (c.model ? " with a model>" : ">");
      });
}

// propose, predict and observe, each releasing the GIL while the learner works.
void BindLearnerCalls(py::class_<Learner, std::shared_ptr<Learner>>* learner) {
  learner->def(
      "propose",
      [](Learner& l, const py::handle& p) {
        const Eigen::VectorXd pv = ToVector(p, l.np(), "p");
        Eigen::VectorXd u(l.nu());
        {
          py::gil_scoped_release release;
          l.Propose(pv, u);
        }
        return VectorArray(u);
      },
      py::arg("p"),
      "The input to apply for task p (with self-excitation where the learner uses it).");
  learner->def(
      "predict",
      [](const Learner& l, const py::handle& p) {
        const Eigen::VectorXd pv = ToVector(p, l.np(), "p");
        Eigen::VectorXd u(l.nu());
        {
          py::gil_scoped_release release;
          l.Predict(pv, u);
        }
        return VectorArray(u);
      },
      py::arg("p"), "The learned feedforward for p, without excitation. Changes nothing.");
  learner->def(
      "observe",
      [](Learner& l, const py::handle& p, const py::handle& u, const py::handle& y) {
        const Eigen::VectorXd pv = ToVector(p, l.np(), "p");
        const Eigen::VectorXd uv = ToVector(u, l.nu(), "u");
        const TaskResult r = ResultFrom(y, l.ny());
        Outcome o;
        {
          py::gil_scoped_release release;
          o = l.Observe(pv, uv, r);
        }
        return o;
      },
      py::arg("p"), py::arg("u"), py::arg("y"),
      "Learns from task p run with U and measured Y (a Y with NaN: a diverged task). Returns "
      "the outcome (a taskff.Outcome).");
}

void BindCppLearner(py::module_& m) {
  py::class_<Learner, std::shared_ptr<Learner>> learner(m, "CppLearner", R"doc(
A learner of the C++ registry (taskff.make_learner builds one): propose(p) -> U,
observe(p, U, Y) -> outcome, predict(p) -> U, its state as a dict.)doc");
  BindLearnerCalls(&learner);
  learner.def_property_readonly("name", &Learner::name)
      .def_property_readonly("options", [](const Learner& l) { return ToPython(l.options()); })
      .def(
          "save_state", [](const Learner& l) { return ToPython(l.SaveState()); },
          "The complete state as a dict, as learner_state.json holds it.")
      .def(
          "load_state", [](Learner& l, const py::object& s) { l.LoadState(ToJson(s, "state")); },
          py::arg("state"), "Restores a state saved by a learner of the same name and options.")
      .def(
          "affine_model",
          [](const Learner& l, const py::handle& p) {
            const auto* affine = dynamic_cast<const AdaptiveAffine*>(&l);
            if (affine == nullptr) {
              throw std::invalid_argument("affine_model: learner '" + l.name() +
                                          "' has no affine model (adaptive_affine has)");
            }
            const Eigen::VectorXd pv = ToVector(p, l.np(), "p");
            Eigen::MatrixXd g;
            Eigen::VectorXd z;
            affine->ModelAt(pv, &g, &z);
            return py::make_tuple(MatrixArray(g), VectorArray(z));
          },
          py::arg("p"),
          "The learner's model of the plant at p, (G, Z) with Y ≈ G U + Z [T 40]: "
          "adaptive_affine only (ValueError otherwise).")
      .def("report", [](const Learner& l) { return ToPython(l.Report()); })
      .def("clone", [](const Learner& l) { return std::shared_ptr<Learner>(l.Clone()); })
      .def("__deepcopy__",
           [](const Learner& l, py::dict) { return std::shared_ptr<Learner>(l.Clone()); })
      .def("__repr__", [](const Learner& l) { return "<taskff.CppLearner " + l.name() + ">"; });
}

void BindRegistry(py::module_& m) {
  m.def("make_learner", &MakeLearnerFromPython, py::arg("name"), py::arg("options") = py::none(),
        py::arg("context"), R"doc(
Builds a registered learner (a C++ one, or one written in Python and registered, or named
"module.Class"). context: a taskff.LearnerContext, or a taskff.Plant (whose copy is then
the offline model of the learners that use one). Bad options are ValueError naming them.)doc");
  m.def("register_learner", &RegisterPythonLearner, py::arg("name"), py::arg("cls"), R"doc(
Registers a subclass of taskff.Learner under `name`, so that scenes, taskff.run and
taskff.compare can name it. Traits from class attributes: model ('none', 'scene' or
'plant': the offline model it is given) and seeded (it takes a 'seed' option).)doc");
  m.def("learner_names", &LearnerNames, "The registered learners' names, sorted.");
}

}  // namespace

void BindLearner(py::module_& m) {
  BindOutcome(m);
  BindRbfNetwork(m);
  BindLearnerContext(m);
  BindCppLearner(m);
  BindRegistry(m);
}

}  // namespace taskff::python
