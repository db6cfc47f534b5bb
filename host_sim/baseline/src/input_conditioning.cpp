#include "baseline/input_conditioning.hpp"

#include "mu_ecu_dbc.hpp"

namespace mu::baseline {

namespace {

constexpr double kKmhToMps = 1.0 / 3.6;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr std::uint8_t kQualityOk = 3;

template <typename Signal>
bool usable(typename Signal::raw_type raw) {
  return !(Signal::kHasSna && Signal::is_sna(raw)) && Signal::is_in_range(raw);
}

template <typename Signal>
double physical(typename Signal::raw_type raw) {
  return Signal::template decode<double>(raw);
}

// WhlDir: 0 standstill, 1 forward, 2 reverse, 3 SNA. The speed is a magnitude; the direction signs it.
template <typename Speed, typename Direction>
void wheel(double& value, bool& valid, typename Speed::raw_type speed, typename Direction::raw_type direction,
           std::uint8_t quality) {
  valid = quality == kQualityOk && usable<Speed>(speed) && direction <= 2u;
  const double magnitude = physical<Speed>(speed) * kKmhToMps;
  value = direction == 2u ? -magnitude : (direction == 0u ? 0.0 : magnitude);
}

}  // namespace

void InputConditioner::set(Signal& signal, double value, bool valid, std::int64_t time_us) {
  signal.value = value;
  signal.valid = valid;
  signal.time_us = time_us;
  signal.received = true;
}

est::Measured<double> InputConditioner::fresh(const Signal& signal, std::int64_t time_us) {
  const bool in_time = signal.received && time_us - signal.time_us <= kTimeoutUs;
  return {signal.value, in_time && signal.valid};
}

bool InputConditioner::accepted(const hal::CanFrame& frame, std::uint16_t data_id) {
  auto receiver = receivers_.try_emplace(frame.id, data_id).first;
  if (frame.is_rtr() || !e2e::p1_accepted(receiver->second.check(frame.data.data(), frame.len))) {
    ++e2e_rejections_;
    return false;
  }
  return true;
}

void InputConditioner::receive(const canlog::LogRecord& record) {
  const hal::CanFrame& frame = record.frame;
  if (frame.is_extended() || frame.is_error()) {
    return;
  }
  switch (frame.id) {
    case can::ESC_WheelSpeeds_F::kFrameId:
      wheel_speeds_front(frame, record.time_us);
      break;
    case can::ESC_WheelSpeeds_R::kFrameId:
      wheel_speeds_rear(frame, record.time_us);
      break;
    case can::ESC_VehicleDynamics::kFrameId:
      vehicle_dynamics(frame, record.time_us);
      break;
    case can::SAS_SteeringWheel::kFrameId:
      steering(frame, record.time_us);
      break;
    case can::PT_WheelTorques::kFrameId:
      wheel_torques(frame, record.time_us);
      break;
    case can::INS_Velocity::kFrameId:
      ins_velocity(frame, record.time_us);
      break;
    default:
      break;
  }
}

void InputConditioner::wheel_speeds_front(const hal::CanFrame& frame, std::int64_t time_us) {
  using M = can::ESC_WheelSpeeds_F;
  if (!accepted(frame, M::kE2eDataId)) {
    return;
  }
  M::Raw raw = M::init();
  M::unpack(raw, frame.data.data(), frame.len);
  double value = 0.0;
  bool valid = false;
  wheel<M::WhlSpd_FL, M::WhlDir_FL>(value, valid, raw.WhlSpd_FL, raw.WhlDir_FL, raw.WhlSpd_FL_Qf);
  set(wheel_speed_[0], value, valid, time_us);
  wheel<M::WhlSpd_FR, M::WhlDir_FR>(value, valid, raw.WhlSpd_FR, raw.WhlDir_FR, raw.WhlSpd_FR_Qf);
  set(wheel_speed_[1], value, valid, time_us);
}

void InputConditioner::wheel_speeds_rear(const hal::CanFrame& frame, std::int64_t time_us) {
  using M = can::ESC_WheelSpeeds_R;
  if (!accepted(frame, M::kE2eDataId)) {
    return;
  }
  M::Raw raw = M::init();
  M::unpack(raw, frame.data.data(), frame.len);
  double value = 0.0;
  bool valid = false;
  wheel<M::WhlSpd_RL, M::WhlDir_RL>(value, valid, raw.WhlSpd_RL, raw.WhlDir_RL, raw.WhlSpd_RL_Qf);
  set(wheel_speed_[2], value, valid, time_us);
  wheel<M::WhlSpd_RR, M::WhlDir_RR>(value, valid, raw.WhlSpd_RR, raw.WhlDir_RR, raw.WhlSpd_RR_Qf);
  set(wheel_speed_[3], value, valid, time_us);
}

void InputConditioner::vehicle_dynamics(const hal::CanFrame& frame, std::int64_t time_us) {
  using M = can::ESC_VehicleDynamics;
  if (!accepted(frame, M::kE2eDataId)) {
    return;
  }
  M::Raw raw = M::init();
  M::unpack(raw, frame.data.data(), frame.len);
  set(yaw_rate_, physical<M::VDY_YawRate>(raw.VDY_YawRate) * kDegToRad,
      raw.VDY_YawRate_QBit == 1u && usable<M::VDY_YawRate>(raw.VDY_YawRate), time_us);
  set(lat_accel_, physical<M::VDY_LatAccel>(raw.VDY_LatAccel),
      raw.VDY_LatAccel_QBit == 1u && usable<M::VDY_LatAccel>(raw.VDY_LatAccel), time_us);
  set(long_accel_, physical<M::VDY_LongAccel>(raw.VDY_LongAccel),
      raw.VDY_LongAccel_QBit == 1u && usable<M::VDY_LongAccel>(raw.VDY_LongAccel), time_us);
}

void InputConditioner::steering(const hal::CanFrame& frame, std::int64_t time_us) {
  using M = can::SAS_SteeringWheel;
  if (!accepted(frame, M::kE2eDataId)) {
    return;
  }
  M::Raw raw = M::init();
  M::unpack(raw, frame.data.data(), frame.len);
  set(steering_angle_, physical<M::SAS_Angle>(raw.SAS_Angle) * kDegToRad,
      raw.SAS_Qf == kQualityOk && raw.SAS_Calibrated == 1u && usable<M::SAS_Angle>(raw.SAS_Angle), time_us);
}

void InputConditioner::wheel_torques(const hal::CanFrame& frame, std::int64_t time_us) {
  using M = can::PT_WheelTorques;
  if (!accepted(frame, M::kE2eDataId)) {
    return;
  }
  M::Raw raw = M::init();
  M::unpack(raw, frame.data.data(), frame.len);
  const bool ok = raw.PT_Qf == kQualityOk;
  set(wheel_torque_[0], physical<M::WhlTq_FL>(raw.WhlTq_FL), ok && usable<M::WhlTq_FL>(raw.WhlTq_FL),
      time_us);
  set(wheel_torque_[1], physical<M::WhlTq_FR>(raw.WhlTq_FR), ok && usable<M::WhlTq_FR>(raw.WhlTq_FR),
      time_us);
  set(wheel_torque_[2], physical<M::WhlTq_RL>(raw.WhlTq_RL), ok && usable<M::WhlTq_RL>(raw.WhlTq_RL),
      time_us);
  set(wheel_torque_[3], physical<M::WhlTq_RR>(raw.WhlTq_RR), ok && usable<M::WhlTq_RR>(raw.WhlTq_RR),
      time_us);
}

void InputConditioner::ins_velocity(const hal::CanFrame& frame, std::int64_t time_us) {
  using M = can::INS_Velocity;
  if (!accepted(frame, M::kE2eDataId)) {
    return;
  }
  M::Raw raw = M::init();
  M::unpack(raw, frame.data.data(), frame.len);
  set(ins_lat_velocity_, physical<M::INS_Vy>(raw.INS_Vy),
      raw.INS_Qf == kQualityOk && usable<M::INS_Vy>(raw.INS_Vy), time_us);
}

est::EstimatorInputs<double> InputConditioner::inputs_at(std::int64_t time_us, double dt) const {
  est::EstimatorInputs<double> in;
  for (std::size_t wheel = 0; wheel < 4; ++wheel) {
    in.wheel_speed[wheel] = fresh(wheel_speed_[wheel], time_us);
    in.wheel_torque[wheel] = fresh(wheel_torque_[wheel], time_us);
  }
  in.long_accel = fresh(long_accel_, time_us);
  in.lat_accel = fresh(lat_accel_, time_us);
  in.yaw_rate = fresh(yaw_rate_, time_us);
  in.steering_wheel_angle = fresh(steering_angle_, time_us);
  in.ins_lat_velocity = fresh(ins_lat_velocity_, time_us);
  in.dt = dt;
  return in;
}

}  // namespace mu::baseline
