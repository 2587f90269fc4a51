// taskff.Probes: the runs a Python learner may ask the loop for (SPEC §9), handed to its
// explore(p, probes) while learning and its refine(p, u, y, refinement) in the held-out
// refinement; valid during that call only. The physics runs with the GIL released.
#include <pybind11/pybind11.h>

#include "src/python/bindings.h"
#include "src/python/convert.h"
#include "src/python/python_learner.h"

namespace taskff::python {

namespace {

Probes& Open(const ProbesHandle& h) {
  if (!h.open || h.probes == nullptr) {
    throw std::logic_error(
        "taskff.Probes used after the call it was handed to returned (a learner may run the "
        "plant only inside explore or refine)");
  }
  return *h.probes;
}

py::array_t<double> Measured(const TaskResult& r, const std::string& what) {
  if (!r.ok()) throw DivergedTask(what + " diverged: " + r.message);
  return VectorArray(r.y);
}

py::array_t<double> RunProbe(const ProbesHandle& h, const py::handle& p, const py::handle& u,
                             const std::string& purpose) {
  Probes& probes = Open(h);
  const Eigen::VectorXd pv = ToVector(p, -1, "p");
  const Eigen::VectorXd uv = ToVector(u, -1, "u");
  TaskResult r;
  {
    py::gil_scoped_release release;
    r = probes.Run(pv, uv, purpose);
  }
  return Measured(r, "the probe");
}

py::array_t<double> RunProbes(const ProbesHandle& h, const py::handle& p, const py::handle& u,
                              const std::string& purpose) {
  Probes& probes = Open(h);
  const Eigen::MatrixXd pm = ToMatrix(p, -1, -1, "P").transpose();  // a column per probe
  const Eigen::MatrixXd um = ToMatrix(u, pm.cols(), -1, "U").transpose();
  std::vector<TaskResult> results;
  {
    py::gil_scoped_release release;
    results = probes.RunMany(pm, um, purpose);
  }
  const Eigen::Index ny = results.empty() ? 0 : results.front().y.size();
  Eigen::MatrixXd y(static_cast<Eigen::Index>(results.size()), ny);
  for (std::size_t i = 0; i < results.size(); ++i)
    y.row(static_cast<Eigen::Index>(i)) = results[i].y;
  return MatrixArray(y);
}

py::array_t<double> Apply(const ProbesHandle& h, const py::handle& u) {
  Open(h);
  if (h.refinement == nullptr)
    throw std::logic_error("apply() is the refinement's (refine); explore has probes only");
  const Eigen::VectorXd uv = ToVector(u, -1, "u");
  TaskResult r;
  {
    py::gil_scoped_release release;
    r = h.refinement->Apply(uv);
  }
  return Measured(r, "the refined task");
}

}  // namespace

void BindProbes(py::module_& m) {
  py::class_<ProbesHandle, std::shared_ptr<ProbesHandle>>(m, "Probes", R"doc(
Extra plant runs a learner asks the experiment loop for (probes, SPEC §9): counted,
written to probes.csv and checkpointed by the loop. Handed to Learner.explore(p, probes)
after every task, and as `refinement` to Learner.refine in the held-out refinement; valid
during that call only (using it later is an error). Arrays are float64.)doc")
      .def("run", &RunProbe, py::arg("p"), py::arg("u"), py::arg("purpose") = "probe", R"doc(
Runs task p with input u; returns Y (ny,), measured as the online runs are (with the
plant's noise). purpose names the run in probes.csv (1 to 40 letters, digits or _).
Raises DivergedError if the motion diverged.)doc")
      .def("run_many", &RunProbes, py::arg("P"), py::arg("U"), py::arg("purpose") = "probe",
           R"doc(
Runs the tasks P (n, np) with inputs U (n, nu) on the loop's worker threads; returns Y
(n, ny), the results of n calls of run in that order, NaN rows for diverged motions.)doc")
      .def("apply", &Apply, py::arg("u"), R"doc(
In refine only: runs the held-out task with input u as the learner's correction (R_j is
measured on the last applied run among the first j). Raises DivergedError if it diverged.)doc")
      .def_property_readonly(
          "remaining",
          [](const ProbesHandle& h) -> py::object {
            const long left = Open(h).remaining();
            return left == Probes::kUnlimited ? py::object(py::none()) : py::int_(left);
          },
          "Runs left here (a refinement's budget), or None while learning (no limit).")
      // A learner's default clone deep-copies it: the copy is the same (closed) handle.
      .def("__copy__", [](const std::shared_ptr<ProbesHandle>& h) { return h; })
      .def("__deepcopy__", [](const std::shared_ptr<ProbesHandle>& h, py::dict) { return h; });
}

}  // namespace taskff::python
