#pragma once
// The receive side of the ECU: one RX monitor per input frame, the latest accepted content of each, and
// the snapshot the conditioning reads. A rejected frame changes no content: the last accepted values stay
// in use until the frame times out (at most 5 cycles old), as AUTOSAR COM keeps the last value until its
// deadline monitoring fires, so one lost or corrupted frame does not make a signal disappear.

#include <array>
#include <cstddef>
#include <cstdint>

#include "app/rx_content.hpp"
#include "app/rx_monitor.hpp"
#include "hal/can_frame.hpp"

namespace mu::fw {

enum class InputFrame : std::uint8_t {
  kWheelsFront = 0,      // ESC_WheelSpeeds_F 0x0B0
  kWheelsRear = 1,       // ESC_WheelSpeeds_R 0x0B1
  kVehicleDynamics = 2,  // ESC_VehicleDynamics 0x0C0
  kSteering = 3,         // SAS_SteeringWheel 0x0D0
  kWheelTorques = 4,     // PT_WheelTorques 0x0E0, optional
  kInsVelocity = 5,      // INS_Velocity 0x0F0, optional
};
inline constexpr std::size_t kInputFrameCount = 6;

constexpr std::size_t index_of(InputFrame frame) { return static_cast<std::size_t>(frame); }
constexpr bool is_required(InputFrame frame) {
  return frame != InputFrame::kWheelTorques && frame != InputFrame::kInsVelocity;
}

// Every input signal as raw integers; `usable` already includes the frame's reception state.
struct InputSnapshot {
  std::array<WheelSpeedSample, 4> wheel_speed{};  // FL, FR, RL, RR
  SignalSample yaw_rate{};
  SignalSample lat_accel{};
  SignalSample long_accel{};
  SignalSample steering_angle{};
  std::array<SignalSample, 4> wheel_torque{};
  SignalSample ins_lat_velocity{};
};

class RxInputs {
 public:
  RxInputs();

  void start(std::int64_t now_us);
  // One frame from the port, taken at `now_us`, stamped `stamp_us` by the port (its reception time, or
  // its hand-over time for a port that cannot tell). Frames that are not one of the six inputs (other IDs,
  // extended, RTR, FD) are ignored and counted; error frames are counted apart.
  void receive(const hal::CanFrame& frame, std::int64_t now_us, std::int64_t stamp_us);
  void receive(const hal::CanFrame& frame, std::int64_t now_us) { receive(frame, now_us, now_us); }
  // Deadline monitoring of every input; after each drain.
  void update(std::int64_t now_us);

  InputSnapshot snapshot() const;

  // The sampling cycle of the inputs: every required frame that is still alive has delivered an accepted
  // frame since the last take_cycle(), so one step can read one sample of each and none twice.
  bool cycle_complete() const;
  // Starts the next cycle; returns the latest stamp among the frames accepted in this one, or
  // `no_frame_us` when none was.
  std::int64_t take_cycle(std::int64_t no_frame_us);

  // A required frame has not been received yet and its first-reception window is still open.
  bool waiting_for_required() const;
  // A required frame missed its first-reception window and has not been received since.
  bool required_never_received() const;

  // The estimator's input guard found these signals implausible (est::InputFault bits): their frames'
  // content is reported invalid (MUE_Rx_* = 3), as the content check's own findings are.
  void note_implausible(std::uint16_t input_faults);

  const RxMonitor& monitor(InputFrame frame) const { return monitors_[index_of(frame)]; }
  RxCode take_reported_code(InputFrame frame) { return monitors_[index_of(frame)].take_reported_code(); }
  std::uint32_t ignored_frames() const { return ignored_frames_; }
  std::uint32_t error_frames() const { return error_frames_; }

 private:
  template <typename Predicate>
  bool any_required(Predicate predicate) const {
    for (std::size_t i = 0; i < kInputFrameCount; ++i) {
      if (is_required(static_cast<InputFrame>(i)) && predicate(monitors_[i])) {
        return true;
      }
    }
    return false;
  }

  bool cycle_has_frame() const;

  template <typename Message, typename Content>
  void take(InputFrame frame, Content& content, const hal::CanFrame& can_frame, std::int64_t now_us,
            std::int64_t stamp_us);

  std::array<RxMonitor, kInputFrameCount> monitors_;
  WheelPairContent front_{};
  WheelPairContent rear_{};
  DynamicsContent dynamics_{};
  SteeringContent steering_{};
  TorqueContent torques_{};
  InsContent ins_{};
  std::array<bool, kInputFrameCount> in_cycle_{};  // accepted since the last take_cycle()
  std::int64_t cycle_latest_stamp_us_ = 0;         // of the frames in_cycle_ marks
  std::uint32_t ignored_frames_ = 0;
  std::uint32_t error_frames_ = 0;
};

}  // namespace mu::fw
