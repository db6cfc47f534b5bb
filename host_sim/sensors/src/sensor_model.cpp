#include "sensors/sensor_model.hpp"

#include <algorithm>
#include <cmath>

namespace mu::sim {

namespace {

constexpr double kRadToDeg = 57.295779513082320876798154814105;
constexpr double kMpsToKmh = 3.6;
// The SAS differentiates its angle over one of its own 10 ms cycles.
constexpr std::int64_t kSteeringSpeedWindowUs = 10000;

constexpr std::size_t kFrontLeft = 0;
constexpr std::size_t kFrontRight = 1;
constexpr std::size_t kRearLeft = 2;
constexpr std::size_t kRearRight = 3;

std::int64_t longest_latency_us(const SensorConfig& config) {
  std::int64_t longest = 0;
  for (const MessageTiming& timing : config.timing) {
    longest = std::max(longest, timing.latency_us);
  }
  return longest;
}

}  // namespace

TruthHistory::TruthHistory(std::size_t capacity) : samples_(std::max<std::size_t>(capacity, 1U)) {}

void TruthHistory::push(const SensorTruth& sample) {
  newest_ = count_ == 0U ? 0U : (newest_ + 1U) % samples_.size();
  samples_[newest_] = sample;
  count_ = std::min(count_ + 1U, samples_.size());
}

const SensorTruth& TruthHistory::back(std::size_t steps_back) const {
  const std::size_t available = std::min(steps_back, count_ - 1U);
  return samples_[(newest_ + samples_.size() - available) % samples_.size()];
}

SensorModel::SensorModel(const SensorConfig& config, std::int64_t plant_step_us, std::uint64_t run_seed)
    : config_(config),
      plant_step_us_(plant_step_us),
      history_(steps(longest_latency_us(config) + kSteeringSpeedWindowUs) + 1U),
      noise_(run_seed, RandomStream::kSensorNoise) {}

std::size_t SensorModel::steps(std::int64_t duration_us) const {
  return static_cast<std::size_t>(std::max<std::int64_t>(duration_us, 0) / plant_step_us_);
}

void SensorModel::record(const SensorTruth& truth) { history_.push(truth); }

const SensorTruth& SensorModel::delayed(InputMessage message) const {
  return history_.back(steps(config_.timing[index_of(message)].latency_us));
}

double SensorModel::measure(double true_value, const SignalError& error) {
  return true_value + error.bias + noise_.normal(0.0, error.noise_std);
}

WheelSpeedReading SensorModel::wheel_speed(const SensorTruth& truth, std::size_t wheel) {
  const double measured_mps =
      truth.wheel_circumferential_speed_mps[wheel] * (1.0 + config_.rolling_radius_error[wheel]);
  const double magnitude_kmh = std::fabs(measured_mps) * kMpsToKmh;
  if (magnitude_kmh < config_.standstill_speed_kmh) {
    return {0.0, WheelDirection::kStandstill};
  }
  const WheelDirection direction = measured_mps > 0.0 ? WheelDirection::kForward : WheelDirection::kReverse;
  return {std::max(0.0, measure(magnitude_kmh, config_.wheel_speed_kmh)), direction};
}

AxleWheelSpeeds SensorModel::front_wheel_speeds() {
  const SensorTruth& truth = delayed(InputMessage::kWheelSpeedsFront);
  const WheelSpeedReading left = wheel_speed(truth, kFrontLeft);
  return {left, wheel_speed(truth, kFrontRight)};
}

AxleWheelSpeeds SensorModel::rear_wheel_speeds() {
  const SensorTruth& truth = delayed(InputMessage::kWheelSpeedsRear);
  const WheelSpeedReading left = wheel_speed(truth, kRearLeft);
  return {left, wheel_speed(truth, kRearRight)};
}

VehicleDynamicsReading SensorModel::vehicle_dynamics() {
  const SensorTruth& truth = delayed(InputMessage::kVehicleDynamics);
  VehicleDynamicsReading reading{};
  reading.yaw_rate_deg_s = measure(truth.yaw_rate_rad_s * kRadToDeg, config_.yaw_rate_deg_s);
  reading.lat_accel_mps2 = measure(truth.lat_accel_mps2, config_.lat_accel_mps2);
  reading.long_accel_mps2 = measure(truth.long_accel_mps2, config_.long_accel_mps2);
  return reading;
}

SteeringReading SensorModel::steering() {
  const std::size_t latency = steps(config_.timing[index_of(InputMessage::kSteeringWheel)].latency_us);
  const SensorTruth& now = history_.back(latency);
  const SensorTruth& before = history_.back(latency + steps(kSteeringSpeedWindowUs));
  const double elapsed_s = now.time_s - before.time_s;
  const double rate_rad_s =
      elapsed_s > 0.0 ? (now.steering_wheel_angle_rad - before.steering_wheel_angle_rad) / elapsed_s : 0.0;
  SteeringReading reading{};
  reading.angle_deg = measure(now.steering_wheel_angle_rad * kRadToDeg, config_.steering_angle_deg);
  reading.speed_deg_s = measure(rate_rad_s * kRadToDeg, config_.steering_speed_deg_s);
  return reading;
}

WheelTorqueReading SensorModel::wheel_torques() {
  const SensorTruth& truth = delayed(InputMessage::kWheelTorques);
  WheelTorqueReading reading{};
  for (std::size_t wheel = 0; wheel < reading.torque_nm.size(); ++wheel) {
    reading.torque_nm[wheel] = measure(truth.wheel_net_torque_nm[wheel], config_.wheel_torque_nm);
  }
  return reading;
}

InsVelocityReading SensorModel::ins_velocity() {
  const SensorTruth& truth = delayed(InputMessage::kInsVelocity);
  InsVelocityReading reading{};
  reading.vx_mps = measure(truth.vx_mps, config_.ins_vx_mps);
  reading.vy_mps = measure(truth.vy_mps, config_.ins_vy_mps);
  return reading;
}

FrameSchedule::FrameSchedule(const SensorConfig& config, std::uint64_t run_seed)
    : timing_(config.timing), jitter_(run_seed, RandomStream::kFrameJitter) {}

bool FrameSchedule::is_due(InputMessage message, std::int64_t time_us) const {
  const std::int64_t cycle_us = static_cast<std::int64_t>(cycle_time_ms(message)) * 1000;
  const std::int64_t since_offset = time_us - timing_[index_of(message)].offset_us;
  return since_offset >= 0 && since_offset % cycle_us == 0;
}

std::int64_t FrameSchedule::stamp(InputMessage message, std::int64_t nominal_us) {
  const MessageTiming& timing = timing_[index_of(message)];
  const auto jitter =
      static_cast<std::int64_t>(jitter_.below(static_cast<std::uint64_t>(timing.jitter_us) + 1U));
  return nominal_us + timing.bus_delay_us + jitter;
}

}  // namespace mu::sim
