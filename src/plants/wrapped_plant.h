// A plant around another (the counting model, a model measured in a plant's channels): what
// it does not change it asks the inner plant, in one place. The inner plant checks no box of
// its own (the wrapper's Run checks it, once) and adds no noise (the wrapper's own, off by
// default).
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "src/plants/plant.h"

namespace taskff {

class WrappedPlant : public Plant {
 public:
  /// Throws std::logic_error if inner is null.
  explicit WrappedPlant(std::unique_ptr<Plant> inner) : inner_(std::move(inner)) {
    if (!inner_) throw std::logic_error("a wrapped plant needs a plant");
    set_allow_extrapolation(inner_->allow_extrapolation());
    inner_->set_allow_extrapolation(true);
  }

  std::string name() const override { return inner_->name(); }
  int nu() const override { return inner_->nu(); }
  int ny() const override { return inner_->ny(); }
  const TaskBox& task_box() const override { return inner_->task_box(); }
  Json parameters() const override { return inner_->parameters(); }
  std::vector<IdentifiableValue> identifiable() const override { return inner_->identifiable(); }
  std::vector<std::string> y_channels() const override { return inner_->y_channels(); }
  std::optional<Eigen::VectorXd> test_motion() const override { return inner_->test_motion(); }
  std::optional<double> motion_time() const override { return inner_->motion_time(); }
  std::optional<double> TimeBareSteppingTask() const override {
    return inner_->TimeBareSteppingTask();
  }

 protected:
  const Plant& inner() const { return *inner_; }
  Plant& inner() { return *inner_; }

 private:
  std::unique_ptr<Plant> inner_;
};

}  // namespace taskff
