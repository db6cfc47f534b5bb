#include "app/rx_content.hpp"

namespace mu::fw {
namespace {

template <typename Signal>
constexpr bool carries_value(typename Signal::raw_type raw) {
  return !Signal::is_sna(raw) && Signal::is_in_range(raw);
}

template <typename Speed, typename Direction>
WheelSpeedSample wheel_sample(std::uint16_t speed, std::uint8_t direction, std::uint8_t qf) {
  WheelSpeedSample sample;
  sample.speed_raw = speed;
  sample.direction_raw = direction;
  sample.usable = carries_value<Speed>(speed) && carries_value<Direction>(direction) && qf == kQfOk;
  return sample;
}

template <typename Signal>
SignalSample signal_sample(std::int16_t raw, bool qualified) {
  return SignalSample{raw, qualified && carries_value<Signal>(raw)};
}

}  // namespace

WheelPairContent check_content(const can::ESC_WheelSpeeds_F::Raw& raw) {
  using M = can::ESC_WheelSpeeds_F;
  WheelPairContent content;
  content.wheel[0] = wheel_sample<M::WhlSpd_FL, M::WhlDir_FL>(raw.WhlSpd_FL, raw.WhlDir_FL, raw.WhlSpd_FL_Qf);
  content.wheel[1] = wheel_sample<M::WhlSpd_FR, M::WhlDir_FR>(raw.WhlSpd_FR, raw.WhlDir_FR, raw.WhlSpd_FR_Qf);
  return content;
}

WheelPairContent check_content(const can::ESC_WheelSpeeds_R::Raw& raw) {
  using M = can::ESC_WheelSpeeds_R;
  WheelPairContent content;
  content.wheel[0] = wheel_sample<M::WhlSpd_RL, M::WhlDir_RL>(raw.WhlSpd_RL, raw.WhlDir_RL, raw.WhlSpd_RL_Qf);
  content.wheel[1] = wheel_sample<M::WhlSpd_RR, M::WhlDir_RR>(raw.WhlSpd_RR, raw.WhlDir_RR, raw.WhlSpd_RR_Qf);
  return content;
}

DynamicsContent check_content(const can::ESC_VehicleDynamics::Raw& raw) {
  using M = can::ESC_VehicleDynamics;
  DynamicsContent content;
  content.yaw_rate = signal_sample<M::VDY_YawRate>(raw.VDY_YawRate, raw.VDY_YawRate_QBit == 1u);
  content.lat_accel = signal_sample<M::VDY_LatAccel>(raw.VDY_LatAccel, raw.VDY_LatAccel_QBit == 1u);
  content.long_accel = signal_sample<M::VDY_LongAccel>(raw.VDY_LongAccel, raw.VDY_LongAccel_QBit == 1u);
  return content;
}

SteeringContent check_content(const can::SAS_SteeringWheel::Raw& raw) {
  using M = can::SAS_SteeringWheel;
  const bool qualified = raw.SAS_Qf == kQfOk && raw.SAS_Calibrated == 1u;
  return SteeringContent{signal_sample<M::SAS_Angle>(raw.SAS_Angle, qualified)};
}

TorqueContent check_content(const can::PT_WheelTorques::Raw& raw) {
  using M = can::PT_WheelTorques;
  const bool qualified = raw.PT_Qf == kQfOk;
  TorqueContent content;
  content.torque[0] = signal_sample<M::WhlTq_FL>(raw.WhlTq_FL, qualified);
  content.torque[1] = signal_sample<M::WhlTq_FR>(raw.WhlTq_FR, qualified);
  content.torque[2] = signal_sample<M::WhlTq_RL>(raw.WhlTq_RL, qualified);
  content.torque[3] = signal_sample<M::WhlTq_RR>(raw.WhlTq_RR, qualified);
  return content;
}

InsContent check_content(const can::INS_Velocity::Raw& raw) {
  using M = can::INS_Velocity;
  return InsContent{signal_sample<M::INS_Vy>(raw.INS_Vy, raw.INS_Qf == kQfOk)};
}

bool all_usable(const WheelPairContent& content) {
  return content.wheel[0].usable && content.wheel[1].usable;
}

bool all_usable(const DynamicsContent& content) {
  return content.yaw_rate.usable && content.lat_accel.usable && content.long_accel.usable;
}

bool all_usable(const SteeringContent& content) { return content.angle.usable; }

bool all_usable(const TorqueContent& content) {
  for (const SignalSample& sample : content.torque) {
    if (!sample.usable) {
      return false;
    }
  }
  return true;
}

bool all_usable(const InsContent& content) { return content.lat_velocity.usable; }

}  // namespace mu::fw
