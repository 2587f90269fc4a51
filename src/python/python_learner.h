// Learners written in Python, run by the C++ experiment loop like any learner
// (learners/learner.h): a PythonLearner holds an instance of a subclass of
// taskff.Learner (src/python/taskff/learner.py) and forwards Propose, Predict,
// Observe, Explore, Refine, Clone and the state to its methods.
//
// The GIL: every call into Python takes it (py::gil_scoped_acquire), so the held-out
// snapshots' Predict, run on the pool's background threads (heldout_pool.h), take turns
// with the learning loop's Propose and Observe; the physics runs without it. A Python
// exception becomes a std::runtime_error whose message is the Python traceback: the run
// stops there, with its last checkpoint as it was written.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <type_traits>

#include "learners/learner.h"

namespace taskff::python {

namespace py = pybind11;

/// The Probes (or Refinement) a Python learner is handed in explore (or refine), as the
/// Python object taskff.Probes: valid only during that call (the loop closes it after).
struct ProbesHandle {
  Probes* probes = nullptr;
  Refinement* refinement = nullptr;  // set in refine: apply() is allowed
  bool open = true;
};

class PythonLearner final : public Learner {
 public:
  /// `instance`: the Python learner, built with (options, context).
  PythonLearner(std::string name, Json options, LearnerContext context, py::object instance);
  // One owner per Python object: a copy would release it twice. Clone() copies the Python
  // learner itself (its clone method).
  PythonLearner(const PythonLearner&) = delete;
  PythonLearner& operator=(const PythonLearner&) = delete;

  std::string name() const override { return name_; }
  std::unique_ptr<Learner> Clone() const override;

  /// The Python object (for make_learner's callers).
  py::object instance() const;

 protected:
  void DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) override;
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
  Outcome DoObserve(const TaskRecord& task) override;
  /// explore(p, u, y, probes); y is NaN where the task diverged.
  void DoExplore(const TaskRecord& task, Probes* probes) override;
  void DoRefine(const TaskRecord& first, Refinement* refinement) const override;
  Json DoReport() const override;
  Json DoSaveState() const override;
  void DoLoadState(const Json& state) override;

 private:
  // Calls instance.method(args...) with the GIL; a Python exception is rethrown as
  // std::runtime_error carrying the traceback.
  template <class... Args>
  py::object Call(const char* method, Args&&... args) const;
  // U from the value a propose or predict returned: NU finite entries.
  void ReadU(const py::object& value, const char* method, Eigen::Ref<Eigen::VectorXd> u) const;

  // Releases the Python object with the GIL held (and not at all once the interpreter is
  // gone: a learner may outlive it at exit).
  struct ReleaseWithGil {
    void operator()(py::object* object) const;
  };

  std::string name_;
  std::unique_ptr<py::object, ReleaseWithGil> instance_;
};

static_assert(!std::is_copy_constructible_v<PythonLearner> &&
                  !std::is_copy_assignable_v<PythonLearner>,
              "a PythonLearner owns its Python object alone");

/// Registers the Python class `cls` (a subclass of taskff.Learner) under `name`. Its
/// traits come from its class attributes: model ("none", "scene" or "plant") and seeded.
/// Throws std::invalid_argument for a bad class or trait, std::logic_error for a name taken.
void RegisterPythonLearner(const std::string& name, py::object cls);

/// Installs the registry's resolver: an unknown name "module.Class" imports the module and
/// registers the class (a scene's learner or compare list can name it).
void InstallPythonResolver();

/// A Python exception as the run takes it, naming `who` and what it was `during`: a
/// KeyboardInterrupt (a signal) is a stop (RunInterrupted), a ValueError a refusal
/// (std::invalid_argument), anything else std::runtime_error with its traceback.
[[noreturn]] void RethrowPythonError(py::error_already_set& e, const std::string& who,
                                     const std::string& during);

}  // namespace taskff::python
