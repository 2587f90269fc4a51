#include "src/plants/channel_map_plant.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace taskff {

ChannelMapPlant::ChannelMapPlant(std::unique_ptr<Plant> inner, std::vector<std::string> channels,
                                 int samples)
    : WrappedPlant(std::move(inner)), channels_(std::move(channels)), samples_(samples) {
  const std::vector<std::string> own = WrappedPlant::inner().y_channels();
  if (own.empty())
    throw std::invalid_argument("the model (plant '" + WrappedPlant::inner().name() +
                                "') names no output channels to measure it as the plant does");
  const int per = static_cast<int>(own.size());
  if (WrappedPlant::inner().ny() != per * samples_)
    throw std::invalid_argument("the model's output has " +
                                std::to_string(WrappedPlant::inner().ny() / per) +
                                " samples, the plant's " + std::to_string(samples_));
  for (const std::string& c : own) {
    if (std::find(channels_.begin(), channels_.end(), c) == channels_.end())
      throw std::invalid_argument("the model measures '" + c + "', which the plant does not");
  }
  for (int s = 0; s < samples_; ++s) {
    for (const std::string& c : channels_) {
      const auto it = std::find(own.begin(), own.end(), c);
      from_.push_back(it == own.end() ? -1 : s * per + static_cast<int>(it - own.begin()));
    }
  }
}

std::unique_ptr<Plant> ChannelMapPlant::MeasuredAs(std::unique_ptr<Plant> inner,
                                                   const Plant& plant) {
  const std::vector<std::string> channels = plant.y_channels();
  if (inner->ny() == plant.ny() && inner->y_channels() == channels) return inner;
  if (channels.empty() || plant.ny() % static_cast<int>(channels.size()) != 0)
    throw std::invalid_argument("the model's Y has " + std::to_string(inner->ny()) +
                                " entries, the plant's " + std::to_string(plant.ny()) +
                                ", and the plant names no channels to match them by");
  const int samples = plant.ny() / static_cast<int>(channels.size());
  return std::make_unique<ChannelMapPlant>(std::move(inner), channels, samples);
}

std::unique_ptr<Plant> ChannelMapPlant::Clone() const {
  auto clone = std::make_unique<ChannelMapPlant>(inner().Clone(), channels_, samples_);
  clone->set_allow_extrapolation(allow_extrapolation());
  return clone;
}

std::unique_ptr<Plant> ChannelMapPlant::WithParameters(const Json& values) const {
  auto variant =
      std::make_unique<ChannelMapPlant>(inner().WithParameters(values), channels_, samples_);
  variant->set_allow_extrapolation(allow_extrapolation());
  return variant;
}

void ChannelMapPlant::Map(const Eigen::Ref<const Eigen::MatrixXd>& in, Eigen::MatrixXd* out) const {
  out->setZero(static_cast<Eigen::Index>(from_.size()), in.cols());
  for (std::size_t i = 0; i < from_.size(); ++i)
    if (from_[i] >= 0) out->row(static_cast<Eigen::Index>(i)) = in.row(from_[i]);
}

void ChannelMapPlant::Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                               const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                               TaskResult* result) {
  const TaskResult own = inner().RunWithoutNoise(p, u, record);
  result->status = own.status;
  result->message = own.message;
  result->saturated = own.saturated;
  if (!own.ok()) return;
  Eigen::MatrixXd y;
  Map(own.y, &y);
  result->y = y.col(0);
}

double ChannelMapPlant::DoJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                                   const Eigen::Ref<const Eigen::VectorXd>& u,
                                   const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                                   Differences differences, Eigen::MatrixXd* jacobian) {
  Eigen::VectorXd inner_y;  // this layout's y back in inner's (only forward differences use it)
  if (y.size() > 0) {
    inner_y.setZero(inner().ny());
    for (std::size_t i = 0; i < from_.size(); ++i)
      if (from_[i] >= 0) inner_y[from_[i]] = y[static_cast<Eigen::Index>(i)];
  }
  Eigen::MatrixXd g;
  const double runs = inner().Jacobian(p, u, inner_y, step, differences, &g);
  Map(g, jacobian);
  return runs;
}

}  // namespace taskff
