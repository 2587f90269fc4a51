// The Python module _taskff (imported by the package taskff, src/python/taskff/): plants,
// learners, scenes and runs of the C++ library, and learners written in Python run by its
// experiment loop. Above every layer it binds; nothing in the library includes it.
#include <pybind11/pybind11.h>

#include "src/experiments/run.h"
#include "src/python/bindings.h"
#include "src/python/python_learner.h"

namespace py = pybind11;

PYBIND11_MODULE(_taskff, m) {
  m.doc() = "taskff's C++ core (use the package taskff, which wraps it)";
  static py::exception<std::runtime_error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<taskff::python::DivergedTask> diverged(m, "DivergedError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const taskff::python::DivergedTask& e) {
      diverged(e.what());
    } catch (const taskff::RunInterrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::runtime_error& e) {
      error(e.what());
    }
  });
  taskff::python::BindPlant(m);
  taskff::python::BindLearner(m);
  taskff::python::BindExperiment(m);
  taskff::python::BindProbes(m);
  taskff::python::BindStats(m);
  taskff::python::InstallPythonResolver();
}
