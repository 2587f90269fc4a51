#include "learners/fixed_interpolation.h"

#include <stdexcept>

namespace taskff {

struct FixedInterpolation::Config {
  Json options;
  RbfNetwork net;
  LmOptions lm;

  static Config Parse(const Json& options, const LearnerContext& c) {
    OptionReader r(options, LearnerWho(FixedInterpolation::kName));
    RbfNetwork net = ReadRbfOptions(&r, c);
    const LmOptions lm = LmOptions::FromReader(&r);
    return Config{r.Finish(), std::move(net), lm};
  }
};

NodeOptima OfflineNodeOptima(const LearnerContext& c, const RbfNetwork& net, const LmOptions& lm,
                             const std::string& learner) {
  if (!c.model) {
    throw std::invalid_argument("learner '" + learner + "' needs an offline model plant");
  }
  NodeOptima nodes = ComputeNodeOptima(*c.model, c.model_id, net.centers(), lm, c.threads, c.cache);
  if (nodes.cached) c.CreditModelRuns(nodes.runs);
  return nodes;
}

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
