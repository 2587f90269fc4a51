// Task sequences ([T VI-B], SPEC §1, §6).
//
// - chained: each task starts where the previous one ended — the box's chain (TaskBox::
//   chain: for the papers' arm component 0 of task k+1, the elbow's start, is component 1
//   of task k, its goal; for an arm of N links every joint's); every other component is
//   uniform in the box. The first task is uniform.
// - uniform: every component uniform in the box, independently per task.
// - list: the given tasks, in order, repeated to the count.
// All from a seeded portable stream (src/numerics/random.h): the same seed gives the same
// sequence on every machine.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "src/io/enum_names.h"
#include "src/numerics/task_box.h"

namespace taskff {

enum class TaskGenerator { kChained, kUniform, kList };
inline constexpr EnumName<TaskGenerator> kTaskGeneratorNames[] = {
    {TaskGenerator::kChained, "chained"},
    {TaskGenerator::kUniform, "uniform"},
    {TaskGenerator::kList, "list"}};
const char* ToString(TaskGenerator generator);
/// Throws std::invalid_argument naming the value.
TaskGenerator ParseTaskGenerator(const std::string& name);

/// `count` tasks. `list` is used by kList (and must not be empty then).
std::vector<Eigen::VectorXd> MakeTasks(TaskGenerator generator, const TaskBox& box, int count,
                                       std::uint64_t seed,
                                       const std::vector<Eigen::VectorXd>& list = {});

}  // namespace taskff
