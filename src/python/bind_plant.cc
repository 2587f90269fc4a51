// Plants from Python: built from a scene's plant section, run on numpy arrays, many tasks
// on C++ worker threads with the GIL released.
#include <pybind11/stl.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "src/experiments/run.h"
#include "src/experiments/scene.h"
#include "src/plants/arm_options.h"
#include "src/python/bindings.h"
#include "src/python/convert.h"
#include "src/python/plant_handle.h"

namespace taskff::python {

namespace {

// A plant section as the scene parser reads it (the same checks and messages as a scene's
// "plant"), built with its measurement noise seeded with `seed`.
std::shared_ptr<PlantHandle> MakePlantFromJson(const py::dict& section, std::uint64_t seed) {
  return std::make_shared<PlantHandle>(
      MakePlantFromSection(ToJson(section, "plant"), "make_plant", seed));
}

// One task, p and u checked, the physics without the GIL; a diverged motion raises.
Eigen::VectorXd RunChecked(PlantHandle& handle, const py::handle& p, const py::handle& u,
                           Trajectory* record) {
  const Eigen::VectorXd pv = ToVector(p, handle.plant->np(), "p");
  const Eigen::VectorXd uv = ToVector(u, handle.plant->nu(), "u");
  TaskResult r;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(handle.mutex);
    r = handle.plant->Run(pv, uv, record);
  }
  if (!r.ok()) throw DivergedTask("the motion diverged: " + r.message);
  return r.y;
}

py::object RunOne(PlantHandle& handle, const py::handle& p, const py::handle& u) {
  return VectorArray(RunChecked(handle, p, u, nullptr));
}

py::dict RunTrajectory(PlantHandle& handle, const py::handle& p, const py::handle& u) {
  Trajectory trajectory;
  RunChecked(handle, p, u, &trajectory);
  py::dict out;
  for (const std::string& column : trajectory.columns) {
    const std::vector<double> c = trajectory.Column(column);
    out[py::str(column)] = VectorArray(
        Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size())));
  }
  return out;
}

// ∂Y/∂U at (p, u) as Plant::Jacobian makes it, by `method` (forward, central or tangent) with
// difference step `step`; Y at u from a run of its own.
py::array_t<double> JacobianOf(PlantHandle& handle, const py::handle& p, const py::handle& u,
                               const std::string& method, double step) {
  const std::optional<Differences> differences = ValueOf(method, kDifferencesNames);
  if (!differences)
    throw std::invalid_argument("method: '" + method + "' (" + NamesOf(kDifferencesNames) + ")");
  const Eigen::VectorXd pv = ToVector(p, handle.plant->np(), "p");
  const Eigen::VectorXd uv = ToVector(u, handle.plant->nu(), "u");
  Eigen::MatrixXd g;
  std::string failed;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(handle.mutex);
    const TaskResult at_u = handle.plant->Run(pv, uv);
    if (!at_u.ok()) {
      failed = "the motion at u diverged: " + at_u.message;
    } else {
      try {
        handle.plant->Jacobian(pv, uv, at_u.y, step, *differences, &g);
      } catch (const std::runtime_error& e) {
        failed = e.what();
      }
    }
  }
  if (!failed.empty()) throw DivergedTask(failed);
  return MatrixArray(g);
}

// The rows of P and U, `threads` workers each with its own copy of the plant; task i's
// measurement noise (if any) from its own stream, DeriveSeed(seed, "run_many/i"), so that
// the result does not depend on the number of threads.
py::array_t<double> RunMany(PlantHandle& handle, const py::handle& p_rows, const py::handle& u_rows,
                            int threads, const std::string& diverged, std::uint64_t seed) {
  if (diverged != "raise" && diverged != "nan")
    throw std::invalid_argument("diverged: '" + diverged + "' (one of 'raise', 'nan')");
  if (threads < 0) throw std::invalid_argument("threads: " + std::to_string(threads) + " (≥ 0)");
  const Plant& plant = *handle.plant;
  const Eigen::MatrixXd p = ToMatrix(p_rows, -1, plant.np(), "P");
  const Eigen::MatrixXd u = ToMatrix(u_rows, p.rows(), plant.nu(), "U");
  Eigen::MatrixXd y(p.rows(), plant.ny());
  std::vector<std::string> failed(p.rows());
  std::vector<bool> bad_input(p.rows(), false);
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(handle.mutex);
    std::atomic<Eigen::Index> next{0};
    auto work = [&] {
      std::unique_ptr<Plant> mine = plant.Clone();
      for (Eigen::Index i; (i = next++) < p.rows();) {
        if (plant.noise_stddev() > 0)
          mine->SetMeasurementNoise(plant.noise_stddev(),
                                    DeriveSeed(seed, "run_many/" + std::to_string(i)));
        try {
          const TaskResult r = mine->Run(p.row(i).transpose(), u.row(i).transpose());
          y.row(i) = r.y.transpose();
          failed[i] = r.message;
          if (!r.ok() && failed[i].empty()) failed[i] = "diverged";
        } catch (const std::invalid_argument& e) {
          failed[i] = e.what();
          bad_input[i] = true;
        }
      }
    };
    std::vector<std::thread> pool;
    const int n =
        std::min<Eigen::Index>(WorkerThreads(threads), std::max<Eigen::Index>(1, p.rows()));
    for (int t = 1; t < n; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (bad_input[i]) throw std::invalid_argument("P[" + std::to_string(i) + "]: " + failed[i]);
    if (!failed[i].empty() && diverged == "raise")
      throw DivergedTask("task P[" + std::to_string(i) + "] diverged: " + failed[i] +
                         " (diverged='nan' gives NaN rows instead)");
  }
  return MatrixArray(y);
}

// The plant's runs: one, its trajectory, many on threads.
void BindRuns(py::class_<PlantHandle, std::shared_ptr<PlantHandle>>* plant) {
  plant->def("run", &RunOne, py::arg("p"), py::arg("u"), R"doc(
Runs task p with feedforward U; returns Y (ny,). Raises DivergedError if the motion diverged.)doc");
  plant->def("trajectory", &RunTrajectory, py::arg("p"), py::arg("u"), R"doc(
Runs task p with feedforward U; returns the recorded motion as a dict of 1-D arrays, one
per column (t first; for the arm q1, q2, the rotor angles, torques, ...).)doc");
  plant->def("jacobian", &JacobianOf, py::arg("p"), py::arg("u"), py::arg("method") = "forward",
             py::arg("step") = 1e-3, R"doc(
∂Y/∂U at task p and feedforward u, (ny, nu), as the program's plans make it: 'forward'
(NU runs by differences of `step`), 'central' (2·NU), or 'tangent' (the arm's linearized
dynamics along the run at u, about four runs' time; forward differences where the arm has a
delay). A perturbed run that diverges raises DivergedError.)doc");
  plant->def("run_many", &RunMany, py::arg("P"), py::arg("U"), py::arg("threads") = 0,
             py::arg("diverged") = "raise", py::arg("seed") = 0, R"doc(
Runs the tasks P (n, np) with feedforward U (n, nu) on `threads` C++ worker threads (0: all
cores) with the GIL released; returns Y (n, ny). diverged='raise' raises DivergedError
naming the first diverged row, 'nan' leaves NaN rows. With measurement noise, task i draws
its noise from a stream seeded by (seed, i): the result does not depend on threads.)doc");
}

}  // namespace

void BindPlant(py::module_& m) {
  py::class_<PlantHandle, std::shared_ptr<PlantHandle>> plant(m, "Plant", R"doc(
A plant: task parameters p (inside its task box) and a feedforward program U give the
measured motion error Y. Build one with taskff.make_plant. Arrays are float64; a wrong
shape, a non-finite entry or a task outside the box is ValueError naming the argument, a
diverged motion taskff.DivergedError.)doc");
  BindRuns(&plant);
  plant.def_property_readonly("name", [](const PlantHandle& h) { return h.plant->name(); })
      .def_property_readonly(
          "np", [](const PlantHandle& h) { return h.plant->np(); }, "Number of task parameters.")
      .def_property_readonly(
          "nu", [](const PlantHandle& h) { return h.plant->nu(); },
          "Number of feedforward weights U.")
      .def_property_readonly(
          "ny", [](const PlantHandle& h) { return h.plant->ny(); },
          "Number of entries of the motion error Y.")
      .def_property_readonly(
          "box",
          [](const PlantHandle& h) {
            return py::make_tuple(VectorArray(h.plant->task_box().lower()),
                                  VectorArray(h.plant->task_box().upper()));
          },
          "The task box as (lower, upper) arrays.")
      .def_property_readonly(
          "noise", [](const PlantHandle& h) { return h.plant->noise_stddev(); },
          "Standard deviation of the measurement noise on Y (0: none).")
      .def_property_readonly(
          "test_motion",
          [](const PlantHandle& h) -> py::object {
            const auto p = h.plant->test_motion();
            return p ? py::object(VectorArray(*p)) : py::none();
          },
          "The plant's test motion p (the arm's is the papers' Figs. 6-8), or None.")
      .def_property_readonly(
          "parameters", [](const PlantHandle& h) { return ToPython(h.plant->parameters()); },
          "The physical values the plant runs with (the arm's per joint, from its model file "
          "and the overrides), as a dict; None if it has none.")
      .def(
          "clone",
          [](const PlantHandle& h) { return std::make_shared<PlantHandle>(h.plant->Clone()); },
          "A deep copy (with the noise stream's state).")
      .def("__deepcopy__", [](const PlantHandle& h,
                              py::dict) { return std::make_shared<PlantHandle>(h.plant->Clone()); })
      .def("__repr__", [](const PlantHandle& h) {
        return "<taskff.Plant " + h.plant->name() + ": np=" + std::to_string(h.plant->np()) +
               " nu=" + std::to_string(h.plant->nu()) + " ny=" + std::to_string(h.plant->ny()) +
               ">";
      });
  m.def("_make_plant", &MakePlantFromJson, py::arg("section"), py::arg("seed") = 0);
  m.def("_set_default_model", &SetDefaultArmModelPath, py::arg("path"),
        "The arm's model file when a scene names none (the package's copy, at import).");
}

}  // namespace taskff::python
