#pragma once
// Signal-level checks of the accepted input frames (docs/can_interface.md 4, the decode rule of
// docs/background.md 4.1): SNA first, then the quality bits, then the range, and only then may a value be
// scaled. The result keeps the raw integers; conditioning scales the usable ones.
//
// Only the signals the ECU uses are checked, so MUE_Rx_* = 3 means "something this ECU needs is
// unusable" (SAS_Speed and INS_Vx are not used).

#include <array>
#include <cstdint>

#include "mu_ecu_dbc.hpp"

namespace mu::fw {

struct WheelSpeedSample {
  std::uint16_t speed_raw = 0;
  std::uint8_t direction_raw = 0;
  bool usable = false;
};

struct SignalSample {
  std::int16_t raw = 0;
  bool usable = false;
};

struct WheelPairContent {
  std::array<WheelSpeedSample, 2> wheel{};  // left, right
};
struct DynamicsContent {
  SignalSample yaw_rate{};
  SignalSample lat_accel{};
  SignalSample long_accel{};
};
struct SteeringContent {
  SignalSample angle{};  // usable only with the zero point calibrated
};
struct TorqueContent {
  std::array<SignalSample, 4> torque{};  // FL, FR, RL, RR
};
struct InsContent {
  SignalSample lat_velocity{};
};

inline constexpr std::uint8_t kQfOk = 3;

WheelPairContent check_content(const can::ESC_WheelSpeeds_F::Raw& raw);
WheelPairContent check_content(const can::ESC_WheelSpeeds_R::Raw& raw);
DynamicsContent check_content(const can::ESC_VehicleDynamics::Raw& raw);
SteeringContent check_content(const can::SAS_SteeringWheel::Raw& raw);
TorqueContent check_content(const can::PT_WheelTorques::Raw& raw);
InsContent check_content(const can::INS_Velocity::Raw& raw);

bool all_usable(const WheelPairContent& content);
bool all_usable(const DynamicsContent& content);
bool all_usable(const SteeringContent& content);
bool all_usable(const TorqueContent& content);
bool all_usable(const InsContent& content);

}  // namespace mu::fw
