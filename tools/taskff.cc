// taskff: the project's one program. Subcommands:
//   simulate   run one task of the arm and print Y and ‖Y‖
//
// Exit codes (scripts rely on them):
//   0  success
//   1  internal error (a bug in taskff)
//   2  bad input: usage, options, model file, task outside the box
//   3  the task failed: the simulation diverged
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "src/arm_plant.h"
#include "src/csv.h"
#include "src/trajectory.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitTaskFailed = 3;

Eigen::VectorXd ToVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

struct SimulateArgs {
  std::vector<double> task;
  std::vector<double> u;
  std::optional<double> payload;
  std::string trajectory;
  std::string model = taskff::DefaultArmModelPath();
  bool allow_extrapolation = false;
  int degree = 1;
  double noise = 0;
  unsigned long long seed = 0;
  std::vector<double> stiffness;
  std::optional<double> max_timestep;
  std::string integrator = "RK4";
};

void AddSimulate(CLI::App& app, SimulateArgs* a) {
  CLI::App* sim = app.add_subcommand(
      "simulate", "Run one task of the flexible arm; print Y (full precision) and ‖Y‖.");
  sim->add_option("--task", a->task,
                  "Task parameters p1,p2,p3[,mu] in radians: elbow start, elbow goal, shoulder "
                  "increment (default: the papers' test motion)")
      ->delimiter(',');
  sim->add_option("--u", a->u, "Feedforward weights U (default: zeros)")->delimiter(',');
  sim->add_option("--payload", a->payload, "Tip payload mass mu (default 0)");
  sim->add_option("--trajectory", a->trajectory,
                  "Write the trajectory (t, q, gamma, q_d, u, tau) to this CSV file");
  sim->add_option("--model", a->model, "MJCF model file")->capture_default_str();
  sim->add_flag("--allow-extrapolation", a->allow_extrapolation,
                "Run tasks outside the task box");
  sim->add_option("--degree", a->degree, "B-spline degree of the feedforward: 0, 1 or 3")
      ->capture_default_str();
  sim->add_option("--noise", a->noise, "Measurement noise stddev on Y")->capture_default_str();
  sim->add_option("--seed", a->seed, "Seed of the measurement noise")->capture_default_str();
  sim->add_option("--stiffness", a->stiffness, "Joint stiffness K (one value, or K1,K2)")
      ->delimiter(',');
  sim->add_option("--max-timestep", a->max_timestep, "Largest integrator step");
  sim->add_option("--integrator", a->integrator, "RK4, Euler or implicit")
      ->capture_default_str();
}

int RunSimulate(const SimulateArgs& a) {
  taskff::ArmOptions options;
  options.model_path = a.model;
  options.spline_degree = a.degree;
  options.integrator = a.integrator;
  if (a.payload) options.payload = *a.payload;
  if (a.max_timestep) options.max_timestep = *a.max_timestep;
  if (a.stiffness.size() == 1) options.stiffness.setConstant(a.stiffness[0]);
  else if (a.stiffness.size() == 2) options.stiffness << a.stiffness[0], a.stiffness[1];
  else if (!a.stiffness.empty())
    throw std::invalid_argument("--stiffness: expected 1 or 2 values, got " +
                                std::to_string(a.stiffness.size()));
  if (a.task.size() == 4) options.payload_is_task_parameter = true;
  taskff::ArmPlant plant(options);
  plant.set_allow_extrapolation(a.allow_extrapolation);
  plant.SetMeasurementNoise(a.noise, a.seed);
  const Eigen::VectorXd p = a.task.empty() ? plant.TestMotion() : ToVector(a.task);
  const Eigen::VectorXd u = a.u.empty() ? Eigen::VectorXd::Zero(plant.nu()) : ToVector(a.u);
  taskff::Trajectory trajectory;
  const taskff::TaskResult result =
      plant.Run(p, u, a.trajectory.empty() ? nullptr : &trajectory);
  if (!result.ok()) {
    std::cerr << "taskff simulate: task failed: " << result.message << "\n";
    return kExitTaskFailed;
  }
  std::cout << "Y:";
  for (Eigen::Index i = 0; i < result.y.size(); ++i) {
    std::cout << ' ' << taskff::FormatDouble(result.y[i]);
  }
  std::cout << "\nnorm_Y: " << taskff::FormatDouble(result.y.norm()) << "\n";
  if (!a.trajectory.empty()) taskff::WriteTrajectoryCsv(trajectory, a.trajectory);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"taskff: task-level learning of feedforward control on a MuJoCo flexible arm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("taskff ") + TASKFF_VERSION);
  SimulateArgs simulate;
  AddSimulate(app, &simulate);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (app.got_subcommand("simulate")) return RunSimulate(simulate);
  } catch (const std::invalid_argument& e) {
    std::cerr << "taskff: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::runtime_error& e) {  // model files, output files
    std::cerr << "taskff: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "taskff: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
