#include "plant/speed_control.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "plant/powertrain.hpp"

namespace mu::sim {

namespace {

// Rolling resistance fades in over this speed in the feed-forward, as it does in the plant's wheels.
constexpr double kResistanceFadeSpeed = 0.5;  // [m/s]

double sign_of(double value) { return value < 0.0 ? -1.0 : 1.0; }

}  // namespace

SpeedProfile SpeedProfile::constant(double speed) { return table({{0.0, speed}}); }

SpeedProfile SpeedProfile::ramp(double start_s, double start_speed, double end_s, double end_speed) {
  return table({{start_s, start_speed}, {end_s, end_speed}});
}

SpeedProfile SpeedProfile::table(std::vector<Point> points) {
  if (points.empty()) {
    throw std::invalid_argument("SpeedProfile: needs at least one point");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].time_s) || !std::isfinite(points[i].speed)) {
      throw std::invalid_argument("SpeedProfile: point " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(points[i].time_s > points[i - 1].time_s)) {
      throw std::invalid_argument("SpeedProfile: times must increase strictly, point " + std::to_string(i));
    }
  }
  return SpeedProfile(std::move(points));
}

std::size_t SpeedProfile::segment(double time_s) const {
  const auto later = std::upper_bound(points_.begin(), points_.end(), time_s,
                                      [](double t, const Point& p) { return t < p.time_s; });
  return static_cast<std::size_t>(std::max<std::ptrdiff_t>(later - points_.begin() - 1, 0));
}

double SpeedProfile::at(double time_s) const {
  if (time_s <= points_.front().time_s) {
    return points_.front().speed;
  }
  if (time_s >= points_.back().time_s) {
    return points_.back().speed;
  }
  const Point& a = points_[segment(time_s)];
  const Point& b = points_[segment(time_s) + 1];
  return a.speed + (b.speed - a.speed) * (time_s - a.time_s) / (b.time_s - a.time_s);
}

double SpeedProfile::slope(double time_s) const {
  if (time_s < points_.front().time_s || time_s >= points_.back().time_s) {
    return 0.0;
  }
  const Point& a = points_[segment(time_s)];
  const Point& b = points_[segment(time_s) + 1];
  return (b.speed - a.speed) / (b.time_s - a.time_s);
}

double LongitudinalActuator::resistance(double vx) const {
  const double drag = 0.5 * params_.air_density * params_.drag_area * vx * std::abs(vx);
  const double rolling =
      params_.rolling_resistance * params_.mass * kGravity * std::clamp(vx / kResistanceFadeSpeed, -1.0, 1.0);
  return drag + rolling;
}

WheelTorques LongitudinalActuator::accelerate(double acceleration, const PlantTruth& truth) const {
  const double force = params_.equivalent_mass() * acceleration + resistance(truth.vx);
  return {split_drive_torque(params_, force * params_.rolling_radius, truth.vx), {}};
}

WheelTorques LongitudinalActuator::decelerate(double deceleration, const PlantTruth& truth) const {
  const double force = params_.equivalent_mass() * deceleration - std::abs(resistance(truth.vx));
  return {{}, split_brake_torque(params_, force * params_.rolling_radius)};
}

WheelTorques LongitudinalActuator::hold(double brake_torque_per_wheel) const {
  WheelTorques torques;
  torques.brake.fill(std::min(brake_torque_per_wheel, params_.max_brake_torque));
  return torques;
}

SpeedController::SpeedController(const PlantVehicleParams& params, SpeedProfile profile,
                                 const SpeedControllerGains& gains)
    : actuator_(params), profile_(std::move(profile)), gains_(gains) {}

WheelTorques SpeedController::command(const PlantTruth& truth) {
  const double t = truth.time_s;
  const double dt = started_ ? t - last_time_s_ : 0.0;
  started_ = true;
  last_time_s_ = t;

  const double target = profile_.at(t);
  const bool at_rest = std::abs(truth.vx) < gains_.standstill_speed;
  if (target == 0.0 && at_rest) {
    integral_ = 0.0;
    return actuator_.hold(gains_.hold_brake_torque);
  }
  const double error = target - truth.vx;
  if (std::abs(error) < gains_.integral_band) {
    integral_ = std::clamp(integral_ + gains_.ki * error * dt, -gains_.integral_limit, gains_.integral_limit);
  }
  const double acceleration = profile_.slope(t) + gains_.kp * error + integral_;
  // Drive while the demand points the way the car rolls (or wants to roll, from rest); brake otherwise.
  const double direction = at_rest ? sign_of(target) : sign_of(truth.vx);
  if (acceleration * direction >= 0.0) {
    return actuator_.accelerate(acceleration, truth);
  }
  return actuator_.decelerate(std::abs(acceleration), truth);
}

}  // namespace mu::sim
