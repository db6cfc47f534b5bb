#include "app/conditioning.hpp"

#include "mu_ecu_dbc.hpp"

namespace mu::fw {
namespace {

constexpr float kKmhPerMps = 3.6f;
constexpr float kRadPerDeg = 3.14159265358979f / 180.0f;

enum class WheelDirection : std::uint8_t { kStandstill = 0, kForward = 1, kReverse = 2 };

template <typename Signal>
est::Measured<float> scaled(const SignalSample& sample, float unit_factor) {
  if (!sample.usable) {
    return {};
  }
  return {Signal::template decode<float>(sample.raw) * unit_factor, true};
}

}  // namespace

// The four wheel-speed signals share one scaling, so the front-left codec serves all.
static_assert(can::ESC_WheelSpeeds_F::WhlSpd_FL::kFactor == can::ESC_WheelSpeeds_F::WhlSpd_FR::kFactor &&
              can::ESC_WheelSpeeds_F::WhlSpd_FL::kFactor == can::ESC_WheelSpeeds_R::WhlSpd_RL::kFactor &&
              can::ESC_WheelSpeeds_F::WhlSpd_FL::kFactor == can::ESC_WheelSpeeds_R::WhlSpd_RR::kFactor);
est::Measured<float> condition_wheel_speed(const WheelSpeedSample& sample) {
  if (!sample.usable) {
    return {};
  }
  const float speed = can::ESC_WheelSpeeds_F::WhlSpd_FL::decode<float>(sample.speed_raw) / kKmhPerMps;
  switch (static_cast<WheelDirection>(sample.direction_raw)) {
    case WheelDirection::kStandstill:
      return {0.0f, true};
    case WheelDirection::kForward:
      return {speed, true};
    case WheelDirection::kReverse:
      return {-speed, true};
  }
  return {};
}

est::Measured<float> condition_yaw_rate(const SignalSample& sample) {
  return scaled<can::ESC_VehicleDynamics::VDY_YawRate>(sample, kRadPerDeg);
}

est::Measured<float> condition_lat_accel(const SignalSample& sample) {
  return scaled<can::ESC_VehicleDynamics::VDY_LatAccel>(sample, 1.0f);
}

est::Measured<float> condition_long_accel(const SignalSample& sample) {
  return scaled<can::ESC_VehicleDynamics::VDY_LongAccel>(sample, 1.0f);
}

est::Measured<float> condition_steering_angle(const SignalSample& sample) {
  return scaled<can::SAS_SteeringWheel::SAS_Angle>(sample, kRadPerDeg);
}

// The four torque signals share one scaling.
static_assert(can::PT_WheelTorques::WhlTq_FL::kFactor == can::PT_WheelTorques::WhlTq_FR::kFactor &&
              can::PT_WheelTorques::WhlTq_FL::kFactor == can::PT_WheelTorques::WhlTq_RL::kFactor &&
              can::PT_WheelTorques::WhlTq_FL::kFactor == can::PT_WheelTorques::WhlTq_RR::kFactor);
est::Measured<float> condition_wheel_torque(const SignalSample& sample) {
  return scaled<can::PT_WheelTorques::WhlTq_FL>(sample, 1.0f);
}

est::Measured<float> condition_ins_lat_velocity(const SignalSample& sample) {
  return scaled<can::INS_Velocity::INS_Vy>(sample, 1.0f);
}

est::EstimatorInputs<float> condition(const InputSnapshot& snapshot, float dt_s) {
  est::EstimatorInputs<float> in;
  for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
    in.wheel_speed[wheel] = condition_wheel_speed(snapshot.wheel_speed[wheel]);
    in.wheel_torque[wheel] = condition_wheel_torque(snapshot.wheel_torque[wheel]);
  }
  in.yaw_rate = condition_yaw_rate(snapshot.yaw_rate);
  in.lat_accel = condition_lat_accel(snapshot.lat_accel);
  in.long_accel = condition_long_accel(snapshot.long_accel);
  in.steering_wheel_angle = condition_steering_angle(snapshot.steering_angle);
  in.ins_lat_velocity = condition_ins_lat_velocity(snapshot.ins_lat_velocity);
  in.dt = dt_s;
  return in;
}

}  // namespace mu::fw
