#include "learners/fixed_interpolation.h"

#include <stdexcept>

namespace taskff {

struct FixedInterpolation::Config {
  Json options;
  RbfNetwork net;
  TaskPlanOptions lm;

  static Config Parse(const Json& options, const LearnerContext& c) {
    OptionReader r(options, LearnerWho(FixedInterpolation::kName));
    RbfNetwork net = ReadRbfOptions(&r, c);
    const TaskPlanOptions lm = TaskPlanOptions::FromReader(&r);
    return Config{r.Finish(), std::move(net), lm};
  }
};

void FixedInterpolation::CheckOptions(const Json& options, const LearnerContext& context) {
  Config::Parse(options, context);
}

FixedInterpolation::FixedInterpolation(const Json& options, const LearnerContext& context)
    : FixedInterpolation(Config::Parse(options, context), context, std::in_place) {}

FixedInterpolation::FixedInterpolation(Config config, const LearnerContext& context,
                                       std::in_place_t)
    : LearnerBase(context, std::move(config.net), std::move(config.options)) {
  nodes_ = OfflineNodeOptima(context, net_, config.lm, name());
  SolveReport report;
  k_ = InterpolateAtNodes(net_, nodes_.u, &report);
  condition_ = report.condition_number;
}

}  // namespace taskff
