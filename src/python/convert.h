// The Python module's conversions (src/python, above every layer it binds): numpy
// arrays to Eigen with their shapes and entries checked, JSON to Python objects and
// back, and a Python exception as C++ text with its traceback.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>

#include "src/io/json_util.h"

namespace taskff::python {

namespace py = pybind11;

/// A float64 vector of `size` entries (size < 0: any) from an array-like. Throws
/// std::invalid_argument naming `what` for another shape or a non-finite entry
/// (allow_nan: NaN and ±inf pass, as in a diverged task's Y).
Eigen::VectorXd ToVector(const py::handle& object, Eigen::Index size, const std::string& what,
                         bool allow_nan = false);
/// A float64 matrix of rows × cols (< 0: any), checked as ToVector checks.
Eigen::MatrixXd ToMatrix(const py::handle& object, Eigen::Index rows, Eigen::Index cols,
                         const std::string& what);
/// A new float64 numpy array, 1-D or 2-D.
py::array_t<double> VectorArray(const Eigen::Ref<const Eigen::VectorXd>& v);
py::array_t<double> MatrixArray(const Eigen::Ref<const Eigen::MatrixXd>& m);

/// JSON to Python (dict, list, str, int, float, bool, None) and back. Python to JSON
/// accepts numpy arrays and numpy scalars; anything else is std::invalid_argument
/// naming `what` and the type, and so are non-finite floats and nesting deeper than a JSON
/// file may be (JsonLimits; a list that holds itself).
py::object ToPython(const Json& json);
Json ToJson(const py::handle& object, const std::string& what, int depth = 0);

/// The current Python exception (the GIL held) as "Type: message" and its traceback,
/// for a C++ error that crosses the run; clears it.
std::string DescribePythonError(py::error_already_set& error);

}  // namespace taskff::python
