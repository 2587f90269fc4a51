// A model measured as another plant measures (SPEC §11): its Y re-laid in the plant's named
// channels, a channel the model does not have being 0 — a model without a flexible link
// predicts no deflection of it. So that a learner's model of a plant with passive joints may
// be the nominal arm without them (outside its class by construction), and be compared with
// the plant's runs entry by entry.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "src/plants/wrapped_plant.h"

namespace taskff {

class ChannelMapPlant final : public WrappedPlant {
 public:
  /// Y of `inner` in the layout of `channels` (one sample's names; the samples as inner's).
  /// Throws std::invalid_argument if inner has no named channels or one that `channels`
  /// lacks (naming it), or another number of samples.
  ChannelMapPlant(std::unique_ptr<Plant> inner, std::vector<std::string> channels, int samples);

  /// inner as measured in the layout of `plant`; inner itself where the layouts are one.
  static std::unique_ptr<Plant> MeasuredAs(std::unique_ptr<Plant> inner, const Plant& plant);

  int ny() const override { return static_cast<int>(channels_.size()) * samples_; }
  std::unique_ptr<Plant> Clone() const override;
  std::unique_ptr<Plant> WithParameters(const Json& values) const override;
  std::vector<std::string> y_channels() const override { return channels_; }

 protected:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                TaskResult* result) override;
  double DoJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                    const Eigen::Ref<const Eigen::VectorXd>& u,
                    const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                    Differences differences, Eigen::MatrixXd* jacobian) override;

 private:
  // inner's Y (or a row of its Jacobian) in this layout: out[i] = in[from_[i]], 0 where −1.
  void Map(const Eigen::Ref<const Eigen::MatrixXd>& in, Eigen::MatrixXd* out) const;

  std::vector<std::string> channels_;
  int samples_ = 0;
  std::vector<int> from_;  // per entry of this Y, inner's entry or −1
};

}  // namespace taskff
