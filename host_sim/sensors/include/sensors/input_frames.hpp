#pragma once
// The ECU's input frames (docs/can_interface.md 5) as the simulated ESC, SAS, PT and INS send them: physical
// readings in, encoded and E2E-protected CAN frames out, with the content and protection faults the fault
// injector asks for.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/can_frame.hpp"

namespace mu::sim {

enum class InputMessage : std::uint8_t {
  kWheelSpeedsFront,
  kWheelSpeedsRear,
  kVehicleDynamics,
  kSteeringWheel,
  kWheelTorques,
  kInsVelocity,
};

inline constexpr std::size_t kInputMessageCount = 6;
inline constexpr std::array<InputMessage, kInputMessageCount> kInputMessages = {
    InputMessage::kWheelSpeedsFront, InputMessage::kWheelSpeedsRear, InputMessage::kVehicleDynamics,
    InputMessage::kSteeringWheel,    InputMessage::kWheelTorques,    InputMessage::kInsVelocity,
};

constexpr std::size_t index_of(InputMessage message) { return static_cast<std::size_t>(message); }

std::uint32_t frame_id(InputMessage message);
std::uint32_t cycle_time_ms(InputMessage message);
// The DBC message name, e.g. "ESC_WheelSpeeds_F".
const char* message_name(InputMessage message);
// False when `name` is not the DBC name of an input message.
bool message_from_name(std::string_view name, InputMessage& out);

enum class WheelDirection : std::uint8_t { kStandstill = 0, kForward = 1, kReverse = 2 };

struct WheelSpeedReading {
  double speed_kmh;  // magnitude; the sign is in `direction`
  WheelDirection direction;
};

struct AxleWheelSpeeds {
  WheelSpeedReading left;
  WheelSpeedReading right;
};

struct VehicleDynamicsReading {
  double yaw_rate_deg_s;
  double lat_accel_mps2;
  double long_accel_mps2;
};

struct SteeringReading {
  double angle_deg;
  double speed_deg_s;
};

struct WheelTorqueReading {
  std::array<double, 4> torque_nm;  // FL, FR, RL, RR
};

struct InsVelocityReading {
  double vx_mps;
  double vy_mps;
};

enum class CounterMode : std::uint8_t {
  kNext,        // the normal sequence
  kRepeatLast,  // the counter of the previous frame again
  kJump,        // `counter_delta` ahead of the previous frame instead of 1
};

// What one frame should look like when a fault applies to it. The default is a healthy frame.
struct FrameCorruption {
  bool signals_sna = false;           // every signal that has an SNA code carries it
  bool signals_out_of_range = false;  // every signal with a raw code outside [min|max] (not SNA) carries it
  bool quality_degraded = false;      // qualifiers say "degraded" (Qf 2) / "not valid" (QBit 0)
  std::uint8_t crc_xor = 0;           // non-zero: the correct CRC is XORed with this
  CounterMode counter = CounterMode::kNext;
  std::uint8_t counter_delta = 1;  // for kJump, 2..14
};

// Remembers the alive counter of each message. The counter is chosen here rather than by e2e::P1Sender
// because faults need to pick it (repeat, jump, an invalid code); the CRC is then e2e::p1_protect's.
class AliveCounter {
 public:
  std::uint8_t take(CounterMode mode, std::uint8_t counter_delta);

 private:
  std::uint8_t last_ = 0;
  bool has_last_ = false;
};

class InputFrameEncoder {
 public:
  hal::CanFrame front_wheel_speeds(const AxleWheelSpeeds& reading, const FrameCorruption& corruption);
  hal::CanFrame rear_wheel_speeds(const AxleWheelSpeeds& reading, const FrameCorruption& corruption);
  hal::CanFrame vehicle_dynamics(const VehicleDynamicsReading& reading, const FrameCorruption& corruption);
  hal::CanFrame steering_wheel(const SteeringReading& reading, const FrameCorruption& corruption);
  hal::CanFrame wheel_torques(const WheelTorqueReading& reading, const FrameCorruption& corruption);
  hal::CanFrame ins_velocity(const InsVelocityReading& reading, const FrameCorruption& corruption);

 private:
  template <typename Message>
  hal::CanFrame finish(typename Message::Raw raw, InputMessage message, const FrameCorruption& corruption);

  std::array<AliveCounter, kInputMessageCount> counters_{};
};

}  // namespace mu::sim
