// The Python module _taskff (src/python): what each binding file adds to it, and the
// errors it raises. Bad input is ValueError (std::invalid_argument) naming the argument
// and the value; a diverged motion taskff.DivergedError; a run that cannot go on
// (files, a learner's Python exception) taskff.Error. Both derive from RuntimeError.
#pragma once

#include <pybind11/pybind11.h>

#include <stdexcept>

namespace taskff::python {

namespace py = pybind11;

/// A task whose simulation diverged (taskff.DivergedError).
struct DivergedTask : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void BindPlant(py::module_& m);       // Plant, make_plant
void BindLearner(py::module_& m);     // LearnerContext, CppLearner, make_learner, register_learner
void BindExperiment(py::module_& m);  // Scene, load_scene, run, compare
void BindProbes(py::module_& m);      // Probes (a Python learner's explore and refine)
void BindStats(py::module_& m);       // the bootstrap of taskff.stats, a run's held-out cells

}  // namespace taskff::python
