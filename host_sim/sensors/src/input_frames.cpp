#include "sensors/input_frames.hpp"

#include "can_dbc/e2e_p1.hpp"
#include "mu_ecu_dbc.hpp"
#include "sensors/signal_faults.hpp"

namespace mu::sim {

namespace {

using can::ESC_VehicleDynamics;
using can::ESC_WheelSpeeds_F;
using can::ESC_WheelSpeeds_R;
using can::INS_Velocity;
using can::PT_WheelTorques;
using can::SAS_SteeringWheel;

// docs/can_interface.md 4.
constexpr std::uint8_t kQfOk = 3;
constexpr std::uint8_t kQfDegraded = 2;
constexpr std::uint8_t kQBitValid = 1;
constexpr std::uint8_t kQBitInvalid = 0;

std::uint8_t quality_factor(const FrameCorruption& corruption) {
  return corruption.quality_degraded ? kQfDegraded : kQfOk;
}

std::uint8_t quality_bit(const FrameCorruption& corruption) {
  return corruption.quality_degraded ? kQBitInvalid : kQBitValid;
}

// The counter signal of each message; the generated Raw structs name it after the message.
template <typename Message>
struct CounterField;

template <>
struct CounterField<ESC_WheelSpeeds_F> {
  static std::uint8_t& of(ESC_WheelSpeeds_F::Raw& raw) { return raw.ESC_WheelSpeeds_F_Counter; }
};
template <>
struct CounterField<ESC_WheelSpeeds_R> {
  static std::uint8_t& of(ESC_WheelSpeeds_R::Raw& raw) { return raw.ESC_WheelSpeeds_R_Counter; }
};
template <>
struct CounterField<ESC_VehicleDynamics> {
  static std::uint8_t& of(ESC_VehicleDynamics::Raw& raw) { return raw.VDY_Counter; }
};
template <>
struct CounterField<SAS_SteeringWheel> {
  static std::uint8_t& of(SAS_SteeringWheel::Raw& raw) { return raw.SAS_SteeringWheel_Counter; }
};
template <>
struct CounterField<PT_WheelTorques> {
  static std::uint8_t& of(PT_WheelTorques::Raw& raw) { return raw.PT_WheelTorques_Counter; }
};
template <>
struct CounterField<INS_Velocity> {
  static std::uint8_t& of(INS_Velocity::Raw& raw) { return raw.INS_Velocity_Counter; }
};

std::uint8_t direction_code(WheelDirection direction) { return static_cast<std::uint8_t>(direction); }

struct MessageInfo {
  InputMessage message;
  std::uint32_t id;
  std::uint32_t cycle_ms;
  const char* name;
};

template <typename Message>
constexpr MessageInfo info_of(InputMessage message) {
  return {message, Message::kFrameId, Message::kCycleTimeMs, Message::kName};
}

constexpr std::array<MessageInfo, kInputMessageCount> kMessageInfo = {
    info_of<ESC_WheelSpeeds_F>(InputMessage::kWheelSpeedsFront),
    info_of<ESC_WheelSpeeds_R>(InputMessage::kWheelSpeedsRear),
    info_of<ESC_VehicleDynamics>(InputMessage::kVehicleDynamics),
    info_of<SAS_SteeringWheel>(InputMessage::kSteeringWheel),
    info_of<PT_WheelTorques>(InputMessage::kWheelTorques),
    info_of<INS_Velocity>(InputMessage::kInsVelocity),
};

}  // namespace

std::uint32_t frame_id(InputMessage message) { return kMessageInfo[index_of(message)].id; }

std::uint32_t cycle_time_ms(InputMessage message) { return kMessageInfo[index_of(message)].cycle_ms; }

const char* message_name(InputMessage message) { return kMessageInfo[index_of(message)].name; }

bool message_from_name(std::string_view name, InputMessage& out) {
  for (const MessageInfo& info : kMessageInfo) {
    if (name == info.name) {
      out = info.message;
      return true;
    }
  }
  return false;
}

std::uint8_t AliveCounter::take(CounterMode mode, std::uint8_t counter_delta) {
  // The first frame starts the sequence at 0 whatever the mode: there is nothing to repeat or jump from.
  std::uint8_t counter = 0;
  if (has_last_ && mode == CounterMode::kRepeatLast) {
    counter = last_;
  } else if (has_last_) {
    const unsigned delta = mode == CounterMode::kJump ? counter_delta : 1U;
    counter = static_cast<std::uint8_t>((last_ + delta) % e2e::kP1CounterModulo);
  }
  last_ = counter;
  has_last_ = true;
  return counter;
}

template <typename Message>
hal::CanFrame InputFrameEncoder::finish(typename Message::Raw raw, InputMessage message,
                                        const FrameCorruption& corruption) {
  std::uint8_t& counter = CounterField<Message>::of(raw);
  counter = counters_[index_of(message)].take(corruption.counter, corruption.counter_delta);
  if (corruption.signals_sna) {
    set_signals_sna<Message>(raw);
  }
  if (corruption.signals_out_of_range) {
    // In this matrix the E2E counter (range 0..14, code 15 free) is the only input signal whose bits can
    // hold a code outside its range that is not SNA, so this also sends counter 15 with a correct CRC.
    set_signals_out_of_range<Message>(raw);
  }
  hal::CanFrame frame{};
  frame.id = Message::kFrameId;
  frame.flags = 0;
  frame.len = static_cast<std::uint8_t>(Message::kLength);
  Message::pack(frame.data.data(), frame.data.size(), raw);
  e2e::p1_protect(frame.data.data(), Message::kLength, Message::kE2eDataId, counter);
  frame.data[e2e::kP1CrcByte] = static_cast<std::uint8_t>(frame.data[e2e::kP1CrcByte] ^ corruption.crc_xor);
  return frame;
}

hal::CanFrame InputFrameEncoder::front_wheel_speeds(const AxleWheelSpeeds& reading,
                                                    const FrameCorruption& corruption) {
  using M = ESC_WheelSpeeds_F;
  M::Raw raw = M::init();
  raw.WhlSpd_FL_Qf = quality_factor(corruption);
  raw.WhlSpd_FR_Qf = quality_factor(corruption);
  raw.WhlSpd_FL = M::WhlSpd_FL::encode(reading.left.speed_kmh);
  raw.WhlSpd_FR = M::WhlSpd_FR::encode(reading.right.speed_kmh);
  raw.WhlDir_FL = direction_code(reading.left.direction);
  raw.WhlDir_FR = direction_code(reading.right.direction);
  return finish<M>(raw, InputMessage::kWheelSpeedsFront, corruption);
}

hal::CanFrame InputFrameEncoder::rear_wheel_speeds(const AxleWheelSpeeds& reading,
                                                   const FrameCorruption& corruption) {
  using M = ESC_WheelSpeeds_R;
  M::Raw raw = M::init();
  raw.WhlSpd_RL_Qf = quality_factor(corruption);
  raw.WhlSpd_RR_Qf = quality_factor(corruption);
  raw.WhlSpd_RL = M::WhlSpd_RL::encode(reading.left.speed_kmh);
  raw.WhlSpd_RR = M::WhlSpd_RR::encode(reading.right.speed_kmh);
  raw.WhlDir_RL = direction_code(reading.left.direction);
  raw.WhlDir_RR = direction_code(reading.right.direction);
  return finish<M>(raw, InputMessage::kWheelSpeedsRear, corruption);
}

hal::CanFrame InputFrameEncoder::vehicle_dynamics(const VehicleDynamicsReading& reading,
                                                  const FrameCorruption& corruption) {
  using M = ESC_VehicleDynamics;
  M::Raw raw = M::init();
  raw.VDY_YawRate_QBit = quality_bit(corruption);
  raw.VDY_LatAccel_QBit = quality_bit(corruption);
  raw.VDY_LongAccel_QBit = quality_bit(corruption);
  raw.VDY_YawRate = M::VDY_YawRate::encode(reading.yaw_rate_deg_s);
  raw.VDY_LatAccel = M::VDY_LatAccel::encode(reading.lat_accel_mps2);
  raw.VDY_LongAccel = M::VDY_LongAccel::encode(reading.long_accel_mps2);
  return finish<M>(raw, InputMessage::kVehicleDynamics, corruption);
}

hal::CanFrame InputFrameEncoder::steering_wheel(const SteeringReading& reading,
                                                const FrameCorruption& corruption) {
  using M = SAS_SteeringWheel;
  M::Raw raw = M::init();
  raw.SAS_Qf = quality_factor(corruption);
  raw.SAS_Calibrated = 1;
  raw.SAS_Angle = M::SAS_Angle::encode(reading.angle_deg);
  raw.SAS_Speed = M::SAS_Speed::encode(reading.speed_deg_s);
  return finish<M>(raw, InputMessage::kSteeringWheel, corruption);
}

hal::CanFrame InputFrameEncoder::wheel_torques(const WheelTorqueReading& reading,
                                               const FrameCorruption& corruption) {
  using M = PT_WheelTorques;
  M::Raw raw = M::init();
  raw.PT_Qf = quality_factor(corruption);
  raw.WhlTq_FL = M::WhlTq_FL::encode(reading.torque_nm[0]);
  raw.WhlTq_FR = M::WhlTq_FR::encode(reading.torque_nm[1]);
  raw.WhlTq_RL = M::WhlTq_RL::encode(reading.torque_nm[2]);
  raw.WhlTq_RR = M::WhlTq_RR::encode(reading.torque_nm[3]);
  return finish<M>(raw, InputMessage::kWheelTorques, corruption);
}

hal::CanFrame InputFrameEncoder::ins_velocity(const InsVelocityReading& reading,
                                              const FrameCorruption& corruption) {
  using M = INS_Velocity;
  M::Raw raw = M::init();
  raw.INS_Qf = quality_factor(corruption);
  raw.INS_Vx = M::INS_Vx::encode(reading.vx_mps);
  raw.INS_Vy = M::INS_Vy::encode(reading.vy_mps);
  return finish<M>(raw, InputMessage::kInsVelocity, corruption);
}

}  // namespace mu::sim
