#pragma once
// Shared helpers of the truth-plant tests: start states, stepping until a condition, and a driver that
// holds one command.

#include <cmath>
#include <functional>

#include "plant/driver.hpp"
#include "plant/plant.hpp"

namespace mu::sim::test {

inline PlantInitialState rolling_straight(double speed) {
  PlantInitialState initial;
  initial.vx = speed;
  return initial;
}

inline double speed_of(const PlantTruth& truth) { return std::hypot(truth.vx, truth.vy); }

// Steps until done(truth) or max_s has passed; true when done was reached.
inline bool step_until(Plant& plant, Driver& driver, double max_s,
                       const std::function<bool(const PlantTruth&)>& done,
                       const std::function<void(const PlantTruth&)>& observer = {}) {
  while (plant.truth().time_s < max_s) {
    plant.step(driver.command(plant.truth()));
    if (observer) {
      observer(plant.truth());
    }
    if (done(plant.truth())) {
      return true;
    }
  }
  return false;
}

class FixedCommandDriver final : public Driver {
 public:
  explicit FixedCommandDriver(const DriverCommand& command) : command_(command) {}
  DriverCommand command(const PlantTruth& /*truth*/) override { return command_; }

 private:
  DriverCommand command_;
};

}  // namespace mu::sim::test
