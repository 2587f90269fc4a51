// A plant as Python holds it: the plant and a lock, so that two Python threads running
// the same Plant object take turns (Plant::Run changes the noise stream's state).
#pragma once

#include <memory>
#include <mutex>

#include "src/plants/plant.h"

namespace taskff::python {

struct PlantHandle {
  explicit PlantHandle(std::unique_ptr<Plant> p) : plant(std::move(p)) {}
  std::shared_ptr<Plant> plant;
  std::mutex mutex;
};

}  // namespace taskff::python
