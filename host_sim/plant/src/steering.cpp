#include "plant/steering.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace mu::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Below this speed the direction of travel is ill-defined and the heading stands in for it.
constexpr double kCourseMinSpeed = 1.0;  // [m/s]

}  // namespace

double ConstantSteer::steering_wheel_angle(const PlantTruth& /*truth*/) { return angle_; }

StepSteer::StepSteer(double start_s, double amplitude, double rate)
    : start_s_(start_s), amplitude_(amplitude), rate_(rate) {
  if (!(rate > 0.0)) {
    throw std::invalid_argument("StepSteer: rate must be > 0");
  }
}

double StepSteer::steering_wheel_angle(const PlantTruth& truth) {
  const double ramp = std::max(truth.time_s - start_s_, 0.0) * rate_;
  return std::copysign(std::min(ramp, std::abs(amplitude_)), amplitude_);
}

SineSteer::SineSteer(double start_s, double amplitude, double frequency_hz, double cycles)
    : start_s_(start_s), amplitude_(amplitude), frequency_hz_(frequency_hz), cycles_(cycles) {
  if (!(frequency_hz > 0.0) || !(cycles > 0.0)) {
    throw std::invalid_argument("SineSteer: frequency and cycles must be > 0");
  }
}

double SineSteer::steering_wheel_angle(const PlantTruth& truth) {
  const double elapsed = truth.time_s - start_s_;
  if (elapsed < 0.0 || elapsed * frequency_hz_ > cycles_) {
    return 0.0;
  }
  return amplitude_ * std::sin(2.0 * kPi * frequency_hz_ * elapsed);
}

SineWithDwell::SineWithDwell(double start_s, double amplitude, double frequency_hz, double dwell_s)
    : start_s_(start_s), amplitude_(amplitude), frequency_hz_(frequency_hz), dwell_s_(dwell_s) {
  if (!(frequency_hz > 0.0) || !(dwell_s >= 0.0)) {
    throw std::invalid_argument("SineWithDwell: frequency must be > 0 and dwell >= 0");
  }
}

double SineWithDwell::at(double elapsed_s) const {
  const double period = 1.0 / frequency_hz_;
  const double dwell_start = 0.75 * period;
  if (elapsed_s < 0.0 || elapsed_s > period + dwell_s_) {
    return 0.0;
  }
  if (elapsed_s < dwell_start) {
    return amplitude_ * std::sin(2.0 * kPi * frequency_hz_ * elapsed_s);
  }
  if (elapsed_s < dwell_start + dwell_s_) {
    return -amplitude_;
  }
  return amplitude_ * std::sin(2.0 * kPi * frequency_hz_ * (elapsed_s - dwell_s_));
}

double SineWithDwell::steering_wheel_angle(const PlantTruth& truth) { return at(truth.time_s - start_s_); }

PathFollower::PathFollower(const PlantVehicleParams& params, std::unique_ptr<Path> path,
                           const PathFollowerParams& gains)
    : wheelbase_(params.wheelbase()),
      rear_axle_offset_(params.cg_to_rear_axle),
      steering_ratio_(params.steering_ratio),
      path_(std::move(path)),
      gains_(gains) {
  if (!path_) {
    throw std::invalid_argument("PathFollower: no path");
  }
}

double PathFollower::steering_wheel_angle(const PlantTruth& truth) {
  const double rear_x = truth.x - rear_axle_offset_ * std::cos(truth.yaw);
  const double rear_y = truth.y - rear_axle_offset_ * std::sin(truth.yaw);
  const double rear_lateral_speed = truth.vy - rear_axle_offset_ * truth.yaw_rate;
  const double course =
      truth.vx > kCourseMinSpeed ? truth.yaw + std::atan2(rear_lateral_speed, truth.vx) : truth.yaw;
  station_ = path_->project(rear_x, rear_y, station_);

  const double lookahead = std::max(gains_.min_lookahead, gains_.lookahead_time * std::abs(truth.vx));
  const Pose goal = path_->point(station_ + lookahead);
  const double c = std::cos(course);
  const double s = std::sin(course);
  const double ahead = (goal.x - rear_x) * c + (goal.y - rear_y) * s;
  const double aside = -(goal.x - rear_x) * s + (goal.y - rear_y) * c;
  const double curvature = 2.0 * aside / (ahead * ahead + aside * aside);

  const double dt = started_ ? truth.time_s - last_time_s_ : 0.0;
  started_ = true;
  last_time_s_ = truth.time_s;
  const double yaw_rate_error = curvature * truth.vx - truth.yaw_rate;
  integral_ = std::clamp(integral_ + gains_.yaw_integral_gain * yaw_rate_error * dt, -gains_.integral_limit,
                         gains_.integral_limit);

  return (std::atan(wheelbase_ * curvature) + integral_) * steering_ratio_;
}

}  // namespace mu::sim
