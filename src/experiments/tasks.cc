#include "src/experiments/tasks.h"

#include <stdexcept>

#include "src/numerics/random.h"

namespace taskff {

const char* ToString(TaskGenerator generator) { return NameOf(generator, kTaskGeneratorNames); }

TaskGenerator ParseTaskGenerator(const std::string& name) {
  if (const auto g = ValueOf(name, kTaskGeneratorNames)) return *g;
  throw std::invalid_argument("task generator must be " + NamesOf(kTaskGeneratorNames) + ", got '" +
                              name + "'");
}

std::vector<Eigen::VectorXd> MakeTasks(TaskGenerator generator, const TaskBox& box, int count,
                                       std::uint64_t seed,
                                       const std::vector<Eigen::VectorXd>& list) {
  std::vector<Eigen::VectorXd> tasks;
  tasks.reserve(count);
  if (generator == TaskGenerator::kList) {
    if (list.empty()) throw std::invalid_argument("task list is empty");
    for (int k = 0; k < count; ++k) tasks.push_back(list[k % list.size()]);
    return tasks;
  }
  Rng rng(seed);
  Eigen::VectorXd p(box.dim());
  for (int k = 0; k < count; ++k) {
    for (int i = 0; i < box.dim(); ++i) p[i] = rng.Uniform(box.lower()[i], box.upper()[i]);
    if (generator == TaskGenerator::kChained && k > 0) {
      for (const auto& [a, b] : box.chain()) p[a] = tasks.back()[b];  // start where it ended
    }
    tasks.push_back(p);
  }
  return tasks;
}

}  // namespace taskff
