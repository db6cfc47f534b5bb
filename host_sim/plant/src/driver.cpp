#include "plant/driver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace mu::sim {

namespace {

void validate_events(const std::vector<LongitudinalEvent>& events) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    const LongitudinalEvent& e = events[i];
    const std::string what = "LongitudinalEvent " + std::to_string(i);
    if (!std::isfinite(e.start_s) || !(e.end_s > e.start_s)) {
      throw std::invalid_argument(what + ": needs a finite start and end > start");
    }
    if (!std::isfinite(e.acceleration) || e.acceleration < 0.0) {
      throw std::invalid_argument(what + ": acceleration must be a finite magnitude >= 0");
    }
    if (i > 0 && e.start_s < events[i - 1].end_s) {
      throw std::invalid_argument(what + ": overlaps the event before it");
    }
  }
}

std::vector<LongitudinalEvent> sorted_by_start(std::vector<LongitudinalEvent> events) {
  std::stable_sort(events.begin(), events.end(), [](const LongitudinalEvent& a, const LongitudinalEvent& b) {
    return a.start_s < b.start_s;
  });
  return events;
}

}  // namespace

std::vector<LongitudinalEvent> throttle_brake_pulses(double start_s, double period_s, double pulse_s,
                                                     int count, double acceleration) {
  if (!(pulse_s > 0.0) || !(pulse_s <= 0.5 * period_s)) {
    throw std::invalid_argument("throttle_brake_pulses: needs 0 < pulse_s <= period_s / 2");
  }
  std::vector<LongitudinalEvent> events;
  for (int k = 0; k < count; ++k) {
    const double throttle = start_s + k * period_s;
    const double brake = throttle + 0.5 * period_s;
    events.push_back({throttle, throttle + pulse_s, LongitudinalAction::kAccelerate, acceleration});
    events.push_back({brake, brake + pulse_s, LongitudinalAction::kDecelerate, acceleration});
  }
  return events;
}

ManoeuvreDriver::ManoeuvreDriver(const PlantVehicleParams& params, std::optional<SpeedProfile> speed,
                                 std::unique_ptr<SteeringProgram> steering,
                                 std::vector<LongitudinalEvent> events)
    : actuator_(params), steering_(std::move(steering)), events_(sorted_by_start(std::move(events))) {
  validate_events(events_);
  if (speed) {
    speed_.emplace(params, std::move(*speed));
  }
}

const LongitudinalEvent* ManoeuvreDriver::active_event(double time_s) const {
  for (const LongitudinalEvent& e : events_) {
    if (time_s >= e.start_s && time_s < e.end_s) {
      return &e;
    }
  }
  return nullptr;
}

WheelTorques ManoeuvreDriver::event_torques(const LongitudinalEvent& event, const PlantTruth& truth) const {
  switch (event.action) {
    case LongitudinalAction::kAccelerate:
      return actuator_.accelerate(truth.vx < 0.0 ? -event.acceleration : event.acceleration, truth);
    case LongitudinalAction::kDecelerate:
      return actuator_.decelerate(event.acceleration, truth);
    case LongitudinalAction::kCoast:
      break;
  }
  return {};
}

DriverCommand ManoeuvreDriver::command(const PlantTruth& truth) {
  WheelTorques torques;
  if (const LongitudinalEvent* event = active_event(truth.time_s)) {
    torques = event_torques(*event, truth);
    if (speed_) {
      speed_->suspend();
    }
  } else if (speed_) {
    torques = speed_->command(truth);
  }
  DriverCommand command;
  command.steering_wheel_angle = steering_ ? steering_->steering_wheel_angle(truth) : 0.0;
  command.drive_torque = torques.drive;
  command.brake_torque = torques.brake;
  return command;
}

void run(Plant& plant, Driver& driver, double duration_s,
         const std::function<void(const PlantTruth&)>& observer) {
  const auto steps = static_cast<std::int64_t>(std::llround(duration_s / kPlantStepS));
  for (std::int64_t k = 0; k < steps; ++k) {
    plant.step(driver.command(plant.truth()));
    if (observer) {
      observer(plant.truth());
    }
  }
}

}  // namespace mu::sim
