#include "src/python/python_learner.h"

#include <cmath>
#include <stdexcept>

#include "src/experiments/run.h"
#include "src/python/convert.h"

namespace taskff::python {

namespace {

Outcome OutcomeFrom(const py::object& value, const std::string& learner) {
  if (value.is_none()) return Outcome::kUpdated;
  if (py::isinstance<Outcome>(value)) return value.cast<Outcome>();  // taskff.Outcome
  if (py::isinstance<py::str>(value)) {
    if (const auto o = ValueOf(value.cast<std::string>(), kOutcomeNames)) return *o;
  }
  throw std::invalid_argument(
      "learner '" + learner + "': observe returned " + std::string(py::repr(value)) +
      " (None, a taskff.Outcome or one of its names: " + NamesOf(kOutcomeNames) + ")");
}

LearnerTraits::Model ModelTrait(const py::object& cls, const std::string& name) {
  const std::string model =
      py::hasattr(cls, "model") ? py::str(cls.attr("model")).cast<std::string>() : "none";
  if (model == "none") return LearnerTraits::Model::kNone;
  if (model == "scene") return LearnerTraits::Model::kScene;
  if (model == "plant") return LearnerTraits::Model::kPlant;
  throw std::invalid_argument("learner '" + name + "': class attribute model = '" + model +
                              "' (one of 'none', 'scene', 'plant')");
}

}  // namespace

void RethrowPythonError(py::error_already_set& e, const std::string& who,
                        const std::string& during) {
  if (e.matches(PyExc_KeyboardInterrupt)) {  // Ctrl-C (or SIGINT) inside Python: the run stops
    e.restore();
    PyErr_Clear();
    throw RunInterrupted("the run was interrupted (a signal in " + who + "'s " + during +
                         "); resume it from its checkpoint");
  }
  const bool value_error = e.matches(PyExc_ValueError);  // a refusal (ValueError from Python)
  const std::string text = who + ": " + during + " raised\n" + DescribePythonError(e);
  if (value_error) throw std::invalid_argument(text);  // bad options, as a C++ learner's
  throw std::runtime_error(text);
}

PythonLearner::PythonLearner(std::string name, Json options, LearnerContext context,
                             py::object instance)
    : Learner(std::move(context), std::move(options)),
      name_(std::move(name)),
      instance_(new py::object(std::move(instance))) {}

void PythonLearner::ReleaseWithGil::operator()(py::object* object) const {
  if (!Py_IsInitialized()) return;  // the interpreter is gone: nothing to release
  py::gil_scoped_acquire gil;
  delete object;
}

py::object PythonLearner::instance() const {
  py::gil_scoped_acquire gil;
  return *instance_;
}

template <class... Args>
py::object PythonLearner::Call(const char* method, Args&&... args) const {
  py::gil_scoped_acquire gil;
  try {
    return instance_->attr(method)(std::forward<Args>(args)...);
  } catch (py::error_already_set& e) {
    RethrowPythonError(e, "learner '" + name_ + "'", method);
  }
}

void PythonLearner::ReadU(const py::object& value, const char* method,
                          Eigen::Ref<Eigen::VectorXd> u) const {
  py::gil_scoped_acquire gil;
  u = ToVector(value, nu(), "learner '" + name_ + "': " + method + "(p)");
}

std::unique_ptr<Learner> PythonLearner::Clone() const {
  py::object copy = Call("clone");
  py::gil_scoped_acquire gil;
  const py::object base = py::module_::import("taskff").attr("Learner");
  if (!py::isinstance(copy, base)) {
    throw std::runtime_error("learner '" + name_ + "': clone() returned a " +
                             std::string(py::str(py::type::handle_of(copy).attr("__name__"))) +
                             ", not a taskff.Learner");
  }
  return std::make_unique<PythonLearner>(name_, options(), context(), std::move(copy));
}

void PythonLearner::DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                              Eigen::Ref<Eigen::VectorXd> u) {
  py::gil_scoped_acquire gil;
  ReadU(Call("propose", VectorArray(p)), "propose", u);
}

void PythonLearner::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                              Eigen::Ref<Eigen::VectorXd> u) const {
  py::gil_scoped_acquire gil;
  ReadU(Call("predict", VectorArray(p)), "predict", u);
}

Outcome PythonLearner::DoObserve(const TaskRecord& task) {
  py::gil_scoped_acquire gil;
  return OutcomeFrom(
      Call("observe", VectorArray(task.p), VectorArray(task.u), VectorArray(task.result.y)), name_);
}

namespace {

// Hands `handle` to fn and closes it when fn returns or throws: the Python object may
// outlive the call, its runs may not.
template <class F>
void WithHandle(const std::shared_ptr<ProbesHandle>& handle, F&& fn) {
  try {
    fn();
  } catch (...) {
    handle->open = false;
    throw;
  }
  handle->open = false;
}

}  // namespace

void PythonLearner::DoExplore(const TaskRecord& task, Probes* probes) {
  auto handle = std::make_shared<ProbesHandle>(ProbesHandle{probes, nullptr, true});
  const Eigen::VectorXd y =
      task.result.ok() ? task.result.y : Eigen::VectorXd::Constant(ny(), std::nan(""));
  py::gil_scoped_acquire gil;
  WithHandle(handle, [&] {
    Call("explore", VectorArray(task.p), VectorArray(task.u), VectorArray(y), handle);
  });
}

void PythonLearner::DoRefine(const TaskRecord& first, Refinement* refinement) const {
  auto handle = std::make_shared<ProbesHandle>(ProbesHandle{refinement, refinement, true});
  py::gil_scoped_acquire gil;
  WithHandle(handle, [&] {
    Call("refine", VectorArray(first.p), VectorArray(first.u), VectorArray(first.result.y), handle);
  });
}

Json PythonLearner::DoReport() const {
  py::gil_scoped_acquire gil;
  return ToJson(Call("report"), "learner '" + name_ + "': report()");
}

Json PythonLearner::DoSaveState() const {
  py::gil_scoped_acquire gil;
  return ToJson(Call("state"), "learner '" + name_ + "': state()");
}

void PythonLearner::DoLoadState(const Json& state) {
  py::gil_scoped_acquire gil;
  Call("set_state", ToPython(state));
}

void RegisterPythonLearner(const std::string& name, py::object cls) {
  py::object base = py::module_::import("taskff").attr("Learner");
  if (!py::isinstance<py::type>(cls) || !PyObject_IsSubclass(cls.ptr(), base.ptr())) {
    throw std::invalid_argument("register_learner('" + name + "'): " + std::string(py::repr(cls)) +
                                " is not a subclass of taskff.Learner");
  }
  LearnerRegistration r;
  r.traits.model = ModelTrait(cls, name);
  r.traits.seeded = py::hasattr(cls, "seeded") && cls.attr("seeded").cast<bool>();
  auto shared_cls = std::make_shared<py::object>(cls);  // kept for the process's life
  r.make = [name, shared_cls](const Json& options, const LearnerContext& context) {
    py::gil_scoped_acquire gil;
    try {
      py::object instance = (*shared_cls)(ToPython(options), py::cast(context));
      return std::unique_ptr<Learner>(
          std::make_unique<PythonLearner>(name, options, context, std::move(instance)));
    } catch (py::error_already_set& e) {
      RethrowPythonError(e, "learner '" + name + "'", "__init__");
    }
  };
  RegisterLearner(name, std::move(r));
}

void InstallPythonResolver() {
  SetLearnerResolver([](const std::string& name) {
    // "module:Class" or "module.Class" (the last dot).
    const std::size_t colon = name.find(':');
    const std::size_t dot = colon != std::string::npos ? colon : name.rfind('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == name.size()) return false;
    py::gil_scoped_acquire gil;
    py::object cls;
    try {
      cls = py::module_::import(name.substr(0, dot).c_str()).attr(name.substr(dot + 1).c_str());
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt))
        RethrowPythonError(e, "learner '" + name + "'", "import");
      throw std::invalid_argument("learner '" + name +
                                  "': cannot import it from Python: " + DescribePythonError(e));
    }
    try {
      RegisterPythonLearner(name, cls);
    } catch (const std::logic_error&) {  // another thread registered it while this one waited
    }
    return true;
  });
}

}  // namespace taskff::python
