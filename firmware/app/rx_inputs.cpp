#include "app/rx_inputs.hpp"

#include <algorithm>

#include "app/saturating.hpp"
#include "estimator/input_guard.hpp"

namespace mu::fw {
namespace {

template <typename Message>
RxMonitor monitor_for() {
  static_assert(Message::kHasE2e && !Message::kIsExtended, "every input frame is a protected 11-bit frame");
  return RxMonitor(Message::kE2eDataId, Message::kCycleTimeMs);
}

SignalSample gated(const SignalSample& sample, bool has_data) {
  return SignalSample{sample.raw, sample.usable && has_data};
}

WheelSpeedSample gated(const WheelSpeedSample& sample, bool has_data) {
  WheelSpeedSample out = sample;
  out.usable = sample.usable && has_data;
  return out;
}

}  // namespace

RxInputs::RxInputs()
    : monitors_{monitor_for<can::ESC_WheelSpeeds_F>(),   monitor_for<can::ESC_WheelSpeeds_R>(),
                monitor_for<can::ESC_VehicleDynamics>(), monitor_for<can::SAS_SteeringWheel>(),
                monitor_for<can::PT_WheelTorques>(),     monitor_for<can::INS_Velocity>()} {}

void RxInputs::start(std::int64_t now_us) {
  for (RxMonitor& monitor : monitors_) {
    monitor.start(now_us);
  }
}

void RxInputs::receive(const hal::CanFrame& frame, std::int64_t now_us, std::int64_t stamp_us) {
  if (frame.is_error()) {
    saturating_increment(error_frames_);
    return;
  }
  if (!hal::is_classical_data_frame(frame)) {
    saturating_increment(ignored_frames_);
    return;
  }
  switch (frame.id) {
    case can::ESC_WheelSpeeds_F::kFrameId:
      take<can::ESC_WheelSpeeds_F>(InputFrame::kWheelsFront, front_, frame, now_us, stamp_us);
      break;
    case can::ESC_WheelSpeeds_R::kFrameId:
      take<can::ESC_WheelSpeeds_R>(InputFrame::kWheelsRear, rear_, frame, now_us, stamp_us);
      break;
    case can::ESC_VehicleDynamics::kFrameId:
      take<can::ESC_VehicleDynamics>(InputFrame::kVehicleDynamics, dynamics_, frame, now_us, stamp_us);
      break;
    case can::SAS_SteeringWheel::kFrameId:
      take<can::SAS_SteeringWheel>(InputFrame::kSteering, steering_, frame, now_us, stamp_us);
      break;
    case can::PT_WheelTorques::kFrameId:
      take<can::PT_WheelTorques>(InputFrame::kWheelTorques, torques_, frame, now_us, stamp_us);
      break;
    case can::INS_Velocity::kFrameId:
      take<can::INS_Velocity>(InputFrame::kInsVelocity, ins_, frame, now_us, stamp_us);
      break;
    default:
      saturating_increment(ignored_frames_);
      break;
  }
}

template <typename Message, typename Content>
void RxInputs::take(InputFrame frame, Content& content, const hal::CanFrame& can_frame, std::int64_t now_us,
                    std::int64_t stamp_us) {
  RxMonitor& monitor = monitors_[index_of(frame)];
  if (!monitor.check_frame(can_frame.data.data(), can_frame.len, now_us)) {
    return;
  }
  if (!cycle_has_frame() || stamp_us > cycle_latest_stamp_us_) {
    cycle_latest_stamp_us_ = stamp_us;
  }
  in_cycle_[index_of(frame)] = true;
  // The E2E check has confirmed the length, so the unpack cannot fail.
  typename Message::Raw raw{};
  static_cast<void>(Message::unpack(raw, can_frame.data.data(), can_frame.len));
  content = check_content(raw);
  monitor.note_content(all_usable(content));
}

void RxInputs::update(std::int64_t now_us) {
  for (RxMonitor& monitor : monitors_) {
    monitor.update(now_us);
  }
}

InputSnapshot RxInputs::snapshot() const {
  const bool front = monitor(InputFrame::kWheelsFront).has_data();
  const bool rear = monitor(InputFrame::kWheelsRear).has_data();
  const bool dynamics = monitor(InputFrame::kVehicleDynamics).has_data();
  const bool torques = monitor(InputFrame::kWheelTorques).has_data();
  InputSnapshot s;
  s.wheel_speed = {gated(front_.wheel[0], front), gated(front_.wheel[1], front), gated(rear_.wheel[0], rear),
                   gated(rear_.wheel[1], rear)};
  s.yaw_rate = gated(dynamics_.yaw_rate, dynamics);
  s.lat_accel = gated(dynamics_.lat_accel, dynamics);
  s.long_accel = gated(dynamics_.long_accel, dynamics);
  s.steering_angle = gated(steering_.angle, monitor(InputFrame::kSteering).has_data());
  for (std::size_t wheel = 0; wheel < s.wheel_torque.size(); ++wheel) {
    s.wheel_torque[wheel] = gated(torques_.torque[wheel], torques);
  }
  s.ins_lat_velocity = gated(ins_.lat_velocity, monitor(InputFrame::kInsVelocity).has_data());
  return s;
}

void RxInputs::note_implausible(std::uint16_t input_faults) {
  using est::InputFault;
  struct Carrier {
    InputFault fault;
    InputFrame frame;
  };
  static constexpr std::array<Carrier, 10> kCarriers = {{
      {InputFault::kWheelSpeedFL, InputFrame::kWheelsFront},
      {InputFault::kWheelSpeedFR, InputFrame::kWheelsFront},
      {InputFault::kWheelSpeedRL, InputFrame::kWheelsRear},
      {InputFault::kWheelSpeedRR, InputFrame::kWheelsRear},
      {InputFault::kLongAccel, InputFrame::kVehicleDynamics},
      {InputFault::kLatAccel, InputFrame::kVehicleDynamics},
      {InputFault::kYawRate, InputFrame::kVehicleDynamics},
      {InputFault::kSteering, InputFrame::kSteering},
      {InputFault::kWheelTorque, InputFrame::kWheelTorques},
      {InputFault::kInsVelocity, InputFrame::kInsVelocity},
  }};
  for (const Carrier& carrier : kCarriers) {
    if ((input_faults & static_cast<std::uint16_t>(carrier.fault)) != 0u) {
      monitors_[index_of(carrier.frame)].note_implausible();
    }
  }
}

bool RxInputs::cycle_complete() const {
  bool any_alive = false;
  for (std::size_t i = 0; i < kInputFrameCount; ++i) {
    if (!is_required(static_cast<InputFrame>(i)) || !monitors_[i].has_data()) {
      continue;
    }
    if (!in_cycle_[i]) {
      return false;
    }
    any_alive = true;
  }
  return any_alive;
}

bool RxInputs::cycle_has_frame() const {
  return std::any_of(in_cycle_.begin(), in_cycle_.end(), [](bool in) { return in; });
}

std::int64_t RxInputs::take_cycle(std::int64_t no_frame_us) {
  const std::int64_t latest_us = cycle_has_frame() ? cycle_latest_stamp_us_ : no_frame_us;
  in_cycle_.fill(false);
  return latest_us;
}

bool RxInputs::waiting_for_required() const {
  return any_required([](const RxMonitor& monitor) { return monitor.waiting_first(); });
}

bool RxInputs::required_never_received() const {
  return any_required([](const RxMonitor& monitor) { return monitor.never_received(); });
}

}  // namespace mu::fw
