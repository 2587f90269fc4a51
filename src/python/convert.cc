#include "src/python/convert.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace taskff::python {

namespace {

std::string ShapeText(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

py::array_t<double, py::array::c_style> AsFloatArray(const py::handle& object,
                                                     const std::string& what) {
  try {
    return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  } catch (py::error_already_set&) {
  }
  throw std::invalid_argument(what + ": expected an array of numbers, got a " +
                              std::string(py::str(py::type::handle_of(object).attr("__name__"))));
}

void CheckEntries(const double* data, py::ssize_t n, const std::string& what, bool allow_nan) {
  if (allow_nan) return;
  for (py::ssize_t i = 0; i < n; ++i) {
    if (!std::isfinite(data[i])) {
      std::ostringstream s;
      s << what << ": entry " << i << " is " << data[i] << " (every entry must be finite)";
      throw std::invalid_argument(s.str());
    }
  }
}

}  // namespace

Eigen::VectorXd ToVector(const py::handle& object, Eigen::Index size, const std::string& what,
                         bool allow_nan) {
  py::array_t<double, py::array::c_style> a = AsFloatArray(object, what);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size)) {
    throw std::invalid_argument(what + ": expected shape (" +
                                (size >= 0 ? std::to_string(size) : std::string("n")) + ",), got " +
                                ShapeText(a));
  }
  CheckEntries(a.data(), a.size(), what, allow_nan);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

Eigen::MatrixXd ToMatrix(const py::handle& object, Eigen::Index rows, Eigen::Index cols,
                         const std::string& what) {
  py::array_t<double, py::array::c_style> a = AsFloatArray(object, what);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    const auto dim = [](Eigen::Index n, const char* name) {
      return n >= 0 ? std::to_string(n) : std::string(name);
    };
    throw std::invalid_argument(what + ": expected shape (" + dim(rows, "n") + ", " +
                                dim(cols, "m") + "), got " + ShapeText(a));
  }
  CheckEntries(a.data(), a.size(), what, false);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(a.data(), a.shape(0), a.shape(1));
}

py::array_t<double> VectorArray(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> MatrixArray(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto out = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = m(i, j);
  return a;
}

py::object ToPython(const Json& json) {
  switch (json.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(json.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(json.get<long long>());
    case Json::value_t::number_unsigned:
      return py::int_(json.get<unsigned long long>());
    case Json::value_t::number_float:
      return py::float_(json.get<double>());
    case Json::value_t::string:
      return py::str(json.get<std::string>());
    case Json::value_t::array: {
      py::list list;
      for (const Json& item : json) list.append(ToPython(item));
      return std::move(list);
    }
    case Json::value_t::object: {
      py::dict dict;
      for (auto it = json.begin(); it != json.end(); ++it) dict[py::str(it.key())] = ToPython(*it);
      return std::move(dict);
    }
    default:
      throw std::invalid_argument("a JSON value of an unsupported type");
  }
}

Json ToJson(const py::handle& object, const std::string& what, int depth) {
  if (depth > JsonLimits{}.max_depth) {  // as deep as a file may be; a list holding itself
    throw std::invalid_argument(what + ": nests lists and dicts deeper than " +
                                std::to_string(JsonLimits{}.max_depth));
  }
  if (object.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(object)) return object.cast<bool>();
  if (py::isinstance<py::int_>(object)) {
    const int overflow = [&] {
      int o = 0;
      PyLong_AsLongLongAndOverflow(object.ptr(), &o);
      return o;
    }();
    if (overflow == 0) return object.cast<long long>();
    if (overflow > 0) {
      const unsigned long long v = PyLong_AsUnsignedLongLong(object.ptr());
      if (!PyErr_Occurred()) return v;
      PyErr_Clear();
    }
    throw std::invalid_argument(what + ": the integer " + std::string(py::str(object)) +
                                " does not fit 64 bits (JSON numbers here are 64-bit)");
  }
  if (py::isinstance<py::float_>(object)) {
    const double x = object.cast<double>();
    if (!std::isfinite(x))
      throw std::invalid_argument(what + ": " + std::string(py::str(object)) +
                                  " is not finite (JSON has no NaN or infinity)");
    return x;
  }
  if (py::isinstance<py::str>(object)) return object.cast<std::string>();
  if (py::isinstance<py::dict>(object)) {
    Json out = Json::object();
    for (const auto& item : py::reinterpret_borrow<py::dict>(object)) {
      if (!py::isinstance<py::str>(item.first))
        throw std::invalid_argument(what + ": a key that is not a string");
      const std::string key = item.first.cast<std::string>();
      out[key] = ToJson(item.second, what + "." + key, depth + 1);
    }
    return out;
  }
  if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) {
    Json out = Json::array();
    std::size_t i = 0;
    for (const py::handle item : object)
      out.push_back(ToJson(item, what + "[" + std::to_string(i++) + "]", depth + 1));
    return out;
  }
  if (py::isinstance<py::array>(object) || py::hasattr(object, "tolist")) {  // numpy
    return ToJson(object.attr("tolist")(), what, depth);
  }
  throw std::invalid_argument(what + ": a " +
                              std::string(py::str(py::type::handle_of(object).attr("__name__"))) +
                              " cannot be written as JSON");
}

std::string DescribePythonError(py::error_already_set& error) {
  std::string text;
  try {
    py::object format = py::module_::import("traceback").attr("format_exception");
    for (const py::handle line : format(error.type(), error.value(), error.trace()))
      text += line.cast<std::string>();
  } catch (...) {
    text = error.what();
  }
  error.restore();
  PyErr_Clear();
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace taskff::python
