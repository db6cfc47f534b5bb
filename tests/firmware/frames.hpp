#pragma once
// Input frames for the tests, encoded through the generated codec and protected with E2E Profile 1 the way
// a sending ECU does it, from physical values with every qualifier OK unless a test spoils one.

#include <array>
#include <cstdint>
#include <vector>

#include "can_dbc/e2e_p1.hpp"
#include "hal/can_frame.hpp"
#include "mu_ecu_dbc.hpp"

namespace mu::fw::test {

template <typename Message>
hal::CanFrame make_frame(const typename Message::Raw& raw, std::uint8_t counter) {
  hal::CanFrame frame{};
  frame.id = Message::kFrameId;
  frame.len = static_cast<std::uint8_t>(Message::kLength);
  Message::pack(frame.data.data(), frame.data.size(), raw);
  e2e::p1_protect(frame.data.data(), Message::kLength, Message::kE2eDataId, counter);
  return frame;
}

// Physical inputs, in the units of docs/can_interface.md 5.
struct VehicleSignals {
  std::array<double, 4> wheel_speed_kmh{72.0, 72.0, 72.0, 72.0};  // FL, FR, RL, RR
  std::array<std::uint8_t, 4> wheel_direction{1, 1, 1, 1};        // 1 forward
  std::array<std::uint8_t, 4> wheel_qf{3, 3, 3, 3};
  double yaw_rate_deg_s = 0.0;
  double lat_accel = 0.0;
  double long_accel = 0.0;
  std::uint8_t yaw_rate_qbit = 1;
  std::uint8_t lat_accel_qbit = 1;
  std::uint8_t long_accel_qbit = 1;
  double steering_deg = 0.0;
  std::uint8_t sas_qf = 3;
  std::uint8_t sas_calibrated = 1;
  std::array<double, 4> wheel_torque_nm{0.0, 0.0, 0.0, 0.0};
  std::uint8_t pt_qf = 3;
  double ins_vx = 20.0;
  double ins_vy = 0.0;
  std::uint8_t ins_qf = 3;
};

inline can::ESC_WheelSpeeds_F::Raw front_raw(const VehicleSignals& s) {
  using M = can::ESC_WheelSpeeds_F;
  M::Raw raw = M::init();
  raw.WhlSpd_FL = M::WhlSpd_FL::encode(s.wheel_speed_kmh[0]);
  raw.WhlSpd_FR = M::WhlSpd_FR::encode(s.wheel_speed_kmh[1]);
  raw.WhlDir_FL = s.wheel_direction[0];
  raw.WhlDir_FR = s.wheel_direction[1];
  raw.WhlSpd_FL_Qf = s.wheel_qf[0];
  raw.WhlSpd_FR_Qf = s.wheel_qf[1];
  return raw;
}

inline can::ESC_WheelSpeeds_R::Raw rear_raw(const VehicleSignals& s) {
  using M = can::ESC_WheelSpeeds_R;
  M::Raw raw = M::init();
  raw.WhlSpd_RL = M::WhlSpd_RL::encode(s.wheel_speed_kmh[2]);
  raw.WhlSpd_RR = M::WhlSpd_RR::encode(s.wheel_speed_kmh[3]);
  raw.WhlDir_RL = s.wheel_direction[2];
  raw.WhlDir_RR = s.wheel_direction[3];
  raw.WhlSpd_RL_Qf = s.wheel_qf[2];
  raw.WhlSpd_RR_Qf = s.wheel_qf[3];
  return raw;
}

inline can::ESC_VehicleDynamics::Raw dynamics_raw(const VehicleSignals& s) {
  using M = can::ESC_VehicleDynamics;
  M::Raw raw = M::init();
  raw.VDY_YawRate = M::VDY_YawRate::encode(s.yaw_rate_deg_s);
  raw.VDY_LatAccel = M::VDY_LatAccel::encode(s.lat_accel);
  raw.VDY_LongAccel = M::VDY_LongAccel::encode(s.long_accel);
  raw.VDY_YawRate_QBit = s.yaw_rate_qbit;
  raw.VDY_LatAccel_QBit = s.lat_accel_qbit;
  raw.VDY_LongAccel_QBit = s.long_accel_qbit;
  return raw;
}

inline can::SAS_SteeringWheel::Raw steering_raw(const VehicleSignals& s) {
  using M = can::SAS_SteeringWheel;
  M::Raw raw = M::init();
  raw.SAS_Angle = M::SAS_Angle::encode(s.steering_deg);
  raw.SAS_Speed = 0;
  raw.SAS_Qf = s.sas_qf;
  raw.SAS_Calibrated = s.sas_calibrated;
  return raw;
}

inline can::PT_WheelTorques::Raw torques_raw(const VehicleSignals& s) {
  using M = can::PT_WheelTorques;
  M::Raw raw = M::init();
  raw.WhlTq_FL = M::WhlTq_FL::encode(s.wheel_torque_nm[0]);
  raw.WhlTq_FR = M::WhlTq_FR::encode(s.wheel_torque_nm[1]);
  raw.WhlTq_RL = M::WhlTq_RL::encode(s.wheel_torque_nm[2]);
  raw.WhlTq_RR = M::WhlTq_RR::encode(s.wheel_torque_nm[3]);
  raw.PT_Qf = s.pt_qf;
  return raw;
}

inline can::INS_Velocity::Raw ins_raw(const VehicleSignals& s) {
  using M = can::INS_Velocity;
  M::Raw raw = M::init();
  raw.INS_Vx = M::INS_Vx::encode(s.ins_vx);
  raw.INS_Vy = M::INS_Vy::encode(s.ins_vy);
  raw.INS_Qf = s.ins_qf;
  return raw;
}

// One frame of each input per call, each with its own alive counter.
class InputStream {
 public:
  enum Frame : std::size_t { kFront, kRear, kDynamics, kSteering, kTorques, kIns, kCount };

  std::vector<hal::CanFrame> frames(const VehicleSignals& s) {
    std::vector<hal::CanFrame> out;
    add<can::ESC_WheelSpeeds_F>(out, kFront, front_raw(s));
    add<can::ESC_WheelSpeeds_R>(out, kRear, rear_raw(s));
    add<can::ESC_VehicleDynamics>(out, kDynamics, dynamics_raw(s));
    add<can::SAS_SteeringWheel>(out, kSteering, steering_raw(s));
    add<can::PT_WheelTorques>(out, kTorques, torques_raw(s));
    add<can::INS_Velocity>(out, kIns, ins_raw(s));
    return out;
  }

  // The counter of the latest frame of `frame` (valid after at least one call of frames()).
  std::uint8_t last_counter(Frame frame) const {
    return static_cast<std::uint8_t>((counters_[frame] + 14u) % 15u);
  }

  std::array<bool, kCount> enabled{true, true, true, true, true, true};

 private:
  template <typename Message>
  void add(std::vector<hal::CanFrame>& out, Frame frame, const typename Message::Raw& raw) {
    if (!enabled[frame]) {
      return;
    }
    out.push_back(make_frame<Message>(raw, counters_[frame]));
    counters_[frame] = static_cast<std::uint8_t>((counters_[frame] + 1u) % 15u);
  }

  std::array<std::uint8_t, kCount> counters_{};
};

}  // namespace mu::fw::test
