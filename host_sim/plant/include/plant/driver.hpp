#pragma once
// Drivers close the loop around the plant: once per plant step they read the truth and return the
// command. ManoeuvreDriver composes the standard manoeuvres (docs/background.md 9.1) from a speed profile, a
// steering program (open loop or a path) and timed longitudinal events (braking, throttle and brake
// pulses, coasting) that override the speed controller while they last.

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "plant/plant.hpp"
#include "plant/speed_control.hpp"
#include "plant/steering.hpp"
#include "plant/truth.hpp"
#include "plant/vehicle_params.hpp"

namespace mu::sim {

class Driver {
 public:
  Driver() = default;
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;
  virtual ~Driver() = default;

  // Called once per plant step, in time order, with the truth at the start of the step.
  virtual DriverCommand command(const PlantTruth& truth) = 0;
};

enum class LongitudinalAction {
  kAccelerate,  // drive torque for `acceleration` in the direction of travel
  kDecelerate,  // brake torque for `acceleration` as a deceleration; at rest the brakes stay applied
  kCoast,       // no torque: throttle released, no brake
};

struct LongitudinalEvent {
  double start_s;
  double end_s;  // exclusive; +infinity for "until the end"
  LongitudinalAction action;
  double acceleration = 0.0;  // magnitude [m/s^2]
};

// Mild excitation for mu-step runs: from start_s, every period_s a throttle pulse of pulse_s, and half a
// period later a brake pulse of pulse_s, both at `acceleration`. Throws std::invalid_argument unless
// 0 < pulse_s <= period_s / 2.
std::vector<LongitudinalEvent> throttle_brake_pulses(double start_s, double period_s, double pulse_s,
                                                     int count, double acceleration);

class ManoeuvreDriver final : public Driver {
 public:
  // Without a speed profile the car coasts outside the events; without a steering program it steers
  // straight ahead. Throws std::invalid_argument for events with end <= start, a negative or non-finite
  // acceleration, or overlapping events.
  ManoeuvreDriver(const PlantVehicleParams& params, std::optional<SpeedProfile> speed,
                  std::unique_ptr<SteeringProgram> steering, std::vector<LongitudinalEvent> events = {});

  DriverCommand command(const PlantTruth& truth) override;

 private:
  const LongitudinalEvent* active_event(double time_s) const;
  WheelTorques event_torques(const LongitudinalEvent& event, const PlantTruth& truth) const;

  LongitudinalActuator actuator_;
  std::optional<SpeedController> speed_;
  std::unique_ptr<SteeringProgram> steering_;
  std::vector<LongitudinalEvent> events_;  // sorted by start
};

// Steps the plant for duration_s (rounded to whole steps) under the driver; observer, if given, sees the
// truth after every step.
void run(Plant& plant, Driver& driver, double duration_s,
         const std::function<void(const PlantTruth&)>& observer = {});

}  // namespace mu::sim
