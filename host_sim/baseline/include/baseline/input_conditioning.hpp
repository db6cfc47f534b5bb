#pragma once
// A plain receive path for replaying an input log into an estimator on the host: E2E Profile 1 receiver
// rules per input frame (docs/can_interface.md 3), qualifier and SNA checks per signal, the 50 ms timeout,
// and the conversion to SI. It stands in for the firmware's RX monitors and conditioning, which are the
// product's; the same path feeds the baseline and the reference run of the product's estimator, so their
// comparison does not depend on it. Wheel speeds are taken as sent (the ESC's radius is assumed to be R_e).

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>

#include "can_dbc/e2e_p1.hpp"
#include "estimator/input_guard.hpp"
#include "hal/candump_log.hpp"

namespace mu::baseline {

class InputConditioner {
 public:
  static constexpr std::int64_t kTimeoutUs = 50000;  // 5 cycles of 10 ms

  // Takes one logged frame; frames of other IDs are ignored.
  void receive(const canlog::LogRecord& record);

  // The inputs as they stand at `time_us`: a signal whose frame is older than kTimeoutUs is invalid.
  est::EstimatorInputs<double> inputs_at(std::int64_t time_us, double dt) const;

  std::size_t e2e_rejections() const { return e2e_rejections_; }

 private:
  struct Signal {
    double value = 0.0;
    bool valid = false;
    std::int64_t time_us = 0;
    bool received = false;
  };

  static void set(Signal& signal, double value, bool valid, std::int64_t time_us);
  static est::Measured<double> fresh(const Signal& signal, std::int64_t time_us);

  bool accepted(const hal::CanFrame& frame, std::uint16_t data_id);
  void wheel_speeds_front(const hal::CanFrame& frame, std::int64_t time_us);
  void wheel_speeds_rear(const hal::CanFrame& frame, std::int64_t time_us);
  void vehicle_dynamics(const hal::CanFrame& frame, std::int64_t time_us);
  void steering(const hal::CanFrame& frame, std::int64_t time_us);
  void wheel_torques(const hal::CanFrame& frame, std::int64_t time_us);
  void ins_velocity(const hal::CanFrame& frame, std::int64_t time_us);

  std::map<std::uint32_t, e2e::P1Receiver> receivers_;
  std::array<Signal, 4> wheel_speed_{};
  std::array<Signal, 4> wheel_torque_{};
  Signal long_accel_{};
  Signal lat_accel_{};
  Signal yaw_rate_{};
  Signal steering_angle_{};
  Signal ins_lat_velocity_{};
  std::size_t e2e_rejections_ = 0;
};

}  // namespace mu::baseline
