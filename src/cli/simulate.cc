// taskff simulate: one task of an elastic-joint arm (the papers', or the model file's), its Y
// printed in full precision, and the physical values the plant ran with. The plant is built
// from the flags through the plant registry, as a scene's "plant" object.
#include <iostream>
#include <optional>
#include <stdexcept>

#include "src/cli/cli.h"
#include "src/experiments/scene.h"
#include "src/io/text.h"
#include "src/plants/arm_options.h"
#include "src/plants/arm_plant.h"
#include "src/plants/trajectory.h"

namespace taskff::cli {

namespace {

class Simulate final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* s = app.add_subcommand(
        "simulate",
        "Run one task of an arm; print Y (full precision), ‖Y‖ and the arm's parameters.");
    s->add_option("--task", task_,
                  "Task parameters in radians (the papers' arm: p1,p2,p3 = elbow start, elbow "
                  "goal, shoulder increment; any arm: docs/plant.md), the payload mu last when "
                  "it is one (default: the arm's test motion)")
        ->delimiter(',');
    s->add_option("--u", u_, "Feedforward weights U (default: zeros)")->delimiter(',');
    s->add_option("--payload", payload_, "Tip payload mass mu (default 0)");
    s->add_option("--trajectory", trajectory_,
                  "Write the trajectory (t, q, gamma, q_d, u, tau) to this CSV file");
    s->add_option("--model", model_, "MJCF model file")->capture_default_str();
    s->add_flag("--allow-extrapolation", allow_extrapolation_, "Run tasks outside the task box");
    s->add_option("--degree", degree_, "B-spline degree of the feedforward: 0, 1, 2 or 3")
        ->capture_default_str();
    s->add_option("--noise", noise_, "Measurement noise stddev on Y")->capture_default_str();
    s->add_option("--seed", seed_, "Seed of the measurement noise")->capture_default_str();
    s->add_option("--stiffness", stiffness_,
                  "Joint stiffness K, overriding the model file's (one value, or one per joint)")
        ->delimiter(',');
    s->add_option("--max-timestep", max_timestep_, "Largest integrator step");
    s->add_option("--integrator", integrator_, "RK4, Euler or implicit")->capture_default_str();
    s->add_option("--set", settings_,
                  "Any option of the arm as KEY=JSON, as in a scene's plant object, e.g. "
                  "--set link_friction=0.3 --set 'torque_limit=[40,20]' --set delay=0.0075 "
                  "(docs/plant.md)");
    return s;
  }

  int Run() override {
    std::unique_ptr<Plant> plant = MakePlantFromSection(Section(false), "taskff simulate", seed_);
    if (task_.size() == static_cast<std::size_t>(plant->np()) + 1)  // the payload, last
      plant = MakePlantFromSection(Section(true), "taskff simulate", seed_);
    const std::optional<Eigen::VectorXd> test = plant->test_motion();
    const Eigen::VectorXd p = task_.empty() && test ? *test : ToVector(task_);
    const Eigen::VectorXd u = u_.empty() ? Eigen::VectorXd::Zero(plant->nu()) : ToVector(u_);
    Trajectory trajectory;
    const TaskResult result = plant->Run(p, u, trajectory_.empty() ? nullptr : &trajectory);
    if (!result.ok()) {
      std::cerr << "taskff simulate: task failed: " << result.message << "\n";
      return kExitTaskFailed;
    }
    std::cout << "Y:";
    for (Eigen::Index i = 0; i < result.y.size(); ++i)
      std::cout << ' ' << FormatDouble(result.y[i]);
    std::cout << "\nnorm_Y: " << FormatDouble(result.y.norm()) << "\n";
    std::cout << "task:";  // what it ran: p (the test motion's unless --task) and U's norm
    for (Eigen::Index i = 0; i < p.size(); ++i) std::cout << ' ' << FormatDouble(p[i]);
    std::cout << (task_.empty() && test ? " (the test motion)" : " (--task)") << "; U of "
              << u.size() << " weights, norm " << FormatDouble(u.norm()) << "\n";
    if (const Json parameters = plant->parameters(); !parameters.is_null())
      std::cout << "parameters: " << parameters.dump() << "\n";
    if (const auto* arm = dynamic_cast<const ArmPlant*>(plant.get()))
      std::cout << "values (the model file's, set by an option, or the plant's own):\n"
                << ArmValuesText(arm->physical(), arm->options().physical);
    if (!trajectory_.empty()) WriteTrajectoryCsv(trajectory, trajectory_);
    return kExitOk;
  }

 private:
  // The scene "plant" object of the flags (payload: the task's last parameter).
  Json Section(bool payload_task) const {
    Json s{{"type", "arm"},
           {"model_path", model_},
           {"spline_degree", degree_},
           {"integrator", integrator_},
           {"noise", noise_},
           {"allow_extrapolation", allow_extrapolation_}};
    if (payload_) s["payload"] = *payload_;
    if (max_timestep_) s["max_timestep"] = *max_timestep_;
    if (stiffness_.size() == 1) s["stiffness"] = stiffness_[0];
    if (stiffness_.size() > 1) s["stiffness"] = stiffness_;
    if (payload_task) s["payload_is_task_parameter"] = true;
    for (const std::string& setting : settings_) {
      const std::size_t eq = setting.find('=');
      const std::string key = setting.substr(0, eq);
      const bool name_ok =
          eq != std::string::npos && !key.empty() && key.size() <= 40 &&
          key.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
      if (!name_ok) {
        throw std::invalid_argument(
            "--set '" + setting.substr(0, 80) +
            "': must be KEY=JSON, KEY an option of the arm (docs/plant.md)");
      }
      try {
        s[key] = Json::parse(setting.substr(eq + 1));
      } catch (const Json::parse_error&) {
        throw std::invalid_argument("--set '" + setting.substr(0, 80) + "': the value of '" + key +
                                    "' is not JSON (a number, [list] or \"string\")");
      }
    }
    return s;
  }

  std::vector<double> task_, u_, stiffness_;
  std::vector<std::string> settings_;
  std::optional<double> payload_, max_timestep_;
  std::string trajectory_, model_ = DefaultArmModelPath(), integrator_ = "RK4";
  bool allow_extrapolation_ = false;
  int degree_ = 1;
  double noise_ = 0;
  unsigned long long seed_ = 0;
};

}  // namespace

std::unique_ptr<Command> SimulateCommand() { return std::make_unique<Simulate>(); }

Eigen::VectorXd ToVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace taskff::cli
