#include <string>

#include "src/plants/arm_plant.h"
#include "src/plants/arm_servo.h"

// The arm's record (the trajectory's channels and rows) and Y's samples (SPEC §11).

namespace taskff {

// The trajectory's channels, and its row at time t: the state and the servo's q_d, u, τ.
void ArmPlant::StartRecord(Servo* servo, Trajectory* record) const {
  record->columns = {"t"};
  for (const char* channel : {"q", "gamma", "qd", "u", "tau"})
    for (int i = 0; i < links(); ++i) record->columns.push_back(channel + std::to_string(i + 1));
  for (int i = 0; i < links(); ++i)  // the passive joints, where the arm has them
    if (arm_.gearadr[i] >= 0) record->columns.push_back("gear" + std::to_string(i + 1));
  for (int i = 0; i < links(); ++i)
    if (arm_.fadr[i] >= 0) record->columns.push_back("flex" + std::to_string(i + 1));
  record->values.clear();
  record->values.reserve(static_cast<std::size_t>(steps_ + 1) * record->columns.size());
  servo->t_mid = 0.5 * timestep_;
  AppendRow(*servo, 0.0, record);
}

void ArmPlant::AppendRow(const Servo& servo, double t, Trajectory* record) const {
  const int n = links();
  double tau[kMaxArmLinks], uff[kMaxArmLinks], qd[kMaxArmLinks];
  servo.Applied(data_.get(), t, tau, uff, qd);
  record->values.push_back(t);
  for (int i = 0; i < n; ++i) record->values.push_back(data_->qpos[arm_.qadr[i]]);
  for (int i = 0; i < n; ++i) record->values.push_back(data_->qpos[arm_.gadr[i]]);
  record->values.insert(record->values.end(), qd, qd + n);
  record->values.insert(record->values.end(), uff, uff + n);
  record->values.insert(record->values.end(), tau, tau + n);
  for (int i = 0; i < n; ++i)
    if (arm_.gearadr[i] >= 0) record->values.push_back(data_->qpos[arm_.gearadr[i]]);
  for (int i = 0; i < n; ++i)
    if (arm_.fadr[i] >= 0) record->values.push_back(data_->qpos[arm_.fadr[i]]);
}

// Y's sample at the state now [T 89], SPEC §11: [θ − ν; (q − γ) − δ_ν], θ_i = q_i + the
// deflection of link i's own hinge; with passive joints the springs of the gears (gear − γ)
// and of the flexible links (flex) follow, in link order, and spring<i> is q − gear.
void ArmPlant::Sample(const Servo& servo, const double* deflection, double* y) const {
  const int n = links();
  const double* x = data_->qpos;
  for (int i = 0; i < n; ++i) {
    const double q = x[arm_.qadr[i]];
    const double flex = arm_.fadr[i] >= 0 ? x[arm_.fadr[i]] : 0.0;
    const double drive_side = arm_.gearadr[i] >= 0 ? x[arm_.gearadr[i]] : x[arm_.gadr[i]];
    y[i] = q + flex - servo.nu[i];
    y[n + i] = q - drive_side - deflection[i];
  }
  double* extra = y + 2 * n;
  for (int i = 0; i < n; ++i)
    if (arm_.gearadr[i] >= 0) *extra++ = x[arm_.gearadr[i]] - x[arm_.gadr[i]];
  for (int i = 0; i < n; ++i)
    if (arm_.fadr[i] >= 0) *extra++ = x[arm_.fadr[i]];
}

}  // namespace taskff
