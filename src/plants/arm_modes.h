// The arm's modes (SPEC §7): the periods of its undamped linearization at rest, from
// MuJoCo's mass matrix and finite differences of its forces — a check of the model (the
// papers' arm: the lowest mode 1.112 s at elbow 3π/4, 1.460 s at π/4) and a guide to T.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "src/plants/arm_plant.h"

namespace taskff {

/// Periods of the undamped linearization at rest at the link angles q (drives held by K*
/// at their reference), sorted from the longest (the lowest mode).
std::vector<double> ModalPeriods(const ArmPlant& plant, const Eigen::Ref<const Eigen::VectorXd>& q);
/// A two-link arm's, shoulder at 0 and every other joint at `elbow`.
std::vector<double> ModalPeriods(const ArmPlant& plant, double elbow);

}  // namespace taskff
