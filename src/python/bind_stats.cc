// taskff.stats's core: the comparisons' bootstrap (src/numerics/bootstrap.h) on numpy
// arrays, and the held-out cells of a finished run read back through its seal.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <tuple>

#include "src/experiments/run_result.h"
#include "src/numerics/bootstrap.h"
#include "src/python/bindings.h"
#include "src/python/convert.h"

namespace taskff::python {

namespace {

// A 2-D float64 array (seeds × tasks) as a matrix; ±inf (a diverged task) and NaN (a
// missing cell) pass, as the statistics treat them.
Eigen::MatrixXd Cells2D(const py::handle& object, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!a || a.ndim() != 2) {
    throw std::invalid_argument(what + ": expected a 2-D array of seeds × held-out tasks");
  }
  Eigen::MatrixXd m(a.shape(0), a.shape(1));
  const auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j) m(i, j) = r(i, j);
  return m;
}

HeldoutCells CellsOf(const py::handle& y0, const py::handle& y, const std::string& which) {
  HeldoutCells c{Cells2D(y0, which + " y0"), Cells2D(y, which + " y")};
  if (c.y0.rows() != c.y.rows() || c.y0.cols() != c.y.cols())
    throw std::invalid_argument(which + ": y0 and y differ in shape");
  return c;
}

using Interval = std::tuple<double, double, double, std::string>;

Interval AsTuple(const Estimate& e) { return {e.value, e.lo, e.hi, e.note}; }

PairedBootstrap BootstrapFor(const HeldoutCells& c, int resamples, std::uint64_t seed) {
  return PairedBootstrap(static_cast<int>(c.y.rows()), static_cast<int>(c.y.cols()), resamples,
                         seed);
}

// A finished run's held-out norms per checkpoint (and refinement run), its runs by purpose,
// learner, seed and seconds: what taskff.frames makes its DataFrame rows of.
py::dict RunFrame(const std::string& dir) {
  const RunResult r = LoadRunResult(dir);  // every file checked against the run's seal
  const auto list = [](const std::vector<double>& v) {
    py::list l;
    for (const double x : v) l.append(x);
    return l;
  };
  py::list checkpoints;
  for (const Checkpoint& cp : r.checkpoints) {
    py::dict c;
    c["tasks"] = cp.tasks;
    c["online"] = cp.runs.online;
    c["probe"] = cp.runs.probe;
    c["offline"] = cp.runs.offline;
    c["model"] = cp.runs.model;
    c["norm_y0"] = list(cp.norm_y0);
    c["norm_y"] = list(cp.norm_y);
    py::list refined;
    for (const std::vector<double>& v : cp.refined_norm_y) refined.append(list(v));
    c["refined_norm_y"] = refined;
    checkpoints.append(c);
  }
  py::dict out;
  out["learner"] = r.summary.value("learner", "");
  out["seed"] = r.summary.value("seed", Json(0)).get<long long>();
  out["seconds"] = r.timing.value("total_s", 0.0);
  out["checkpoints"] = checkpoints;
  return out;
}

}  // namespace

void BindStats(py::module_& m) {
  m.def(
      "_bootstrap",
      [](const std::string& statistic, const py::handle& a0, const py::handle& a,
         const py::handle& b0, const py::handle& b, int resamples, std::uint64_t seed) {
        const HeldoutCells ca = CellsOf(a0, a, "a");
        const PairedBootstrap boot = BootstrapFor(ca, resamples, seed);
        if (statistic == "reduction") return AsTuple(boot.Reduction(ca));
        const HeldoutCells cb = CellsOf(b0, b, "b");
        if (statistic == "ratio") return AsTuple(boot.Ratio(ca, cb));
        if (statistic == "p_improvement") return AsTuple(boot.ProbabilityOfImprovement(ca, cb));
        throw std::invalid_argument("statistic '" + statistic +
                                    "': one of reduction, ratio, p_improvement");
      },
      py::arg("statistic"), py::arg("a0"), py::arg("a"), py::arg("b0") = py::none(),
      py::arg("b") = py::none(), py::arg("resamples"), py::arg("seed"));
  m.def(
      "_bootstrap_distribution",
      [](const py::handle& a0, const py::handle& a, int resamples, std::uint64_t seed) {
        const HeldoutCells ca = CellsOf(a0, a, "a");
        const std::vector<double> d = BootstrapFor(ca, resamples, seed).ReductionDistribution(ca);
        return VectorArray(
            Eigen::Map<const Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size())));
      },
      py::arg("a0"), py::arg("a"), py::arg("resamples"), py::arg("seed"));
  m.def(
      "_bootstrap_draws",
      [](int seeds, int tasks, int resamples, std::uint64_t seed, int r) {
        if (r < 0 || r >= resamples)
          throw std::invalid_argument("resample " + std::to_string(r) + " is not in [0, " +
                                      std::to_string(resamples) + ")");
        return PairedBootstrap(seeds, tasks, resamples, seed).Draws(r);
      },
      py::arg("seeds"), py::arg("tasks"), py::arg("resamples"), py::arg("seed"), py::arg("r"));
  m.def(
      "_profile",
      [](const py::handle& a0, const py::handle& a, const std::vector<double>& taus) {
        return PerformanceProfile(CellsOf(a0, a, "a"), taus);
      },
      py::arg("a0"), py::arg("a"), py::arg("taus"));
  m.def("_run_frame", &RunFrame, py::arg("run_dir"));
}

}  // namespace taskff::python
