#pragma once
// The vehicle's sensors between the truth plant and the bus: per-signal bias and Gaussian noise, wheel
// rolling-radius errors, latency (a delay line over the plant steps) and the frame schedule with its
// timing jitter. Quantisation is the codec's: readings stay physical until InputFrameEncoder encodes them.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sensors/input_frames.hpp"
#include "sensors/random_source.hpp"

namespace mu::sim {

// The part of the plant's truth that the sensors measure, in SI units and ISO 8855 axes.
struct SensorTruth {
  double time_s = 0.0;
  std::array<double, 4> wheel_circumferential_speed_mps{};  // FL, FR, RL, RR; signed, positive rolls forward
  std::array<double, 4> wheel_net_torque_nm{};              // drive minus brake
  double yaw_rate_rad_s = 0.0;
  double long_accel_mps2 = 0.0;  // body-frame specific force at the CG
  double lat_accel_mps2 = 0.0;
  double steering_wheel_angle_rad = 0.0;
  double vx_mps = 0.0;  // body-frame CG velocity
  double vy_mps = 0.0;
};

// In the unit of the signal's CAN encoding (km/h, deg/s, m/s^2, deg, Nm, m/s).
struct SignalError {
  double bias = 0.0;
  double noise_std = 0.0;
};

struct MessageTiming {
  std::int64_t offset_us = 0;     // nominal send times: offset + k * cycle
  std::int64_t latency_us = 0;    // age of the measured truth at the nominal send time
  std::int64_t bus_delay_us = 0;  // fixed delay from the nominal time to the logged reception
  std::int64_t jitter_us = 0;     // plus a uniform random delay in [0, jitter_us]
};

struct SensorConfig {
  // Typical production values: wheel speeds from active sensors (~0.03 km/h noise), an automotive MEMS
  // inertial cluster (bias a few 0.1 deg/s and a few 0.01 m/s^2), a 0.1 deg steering angle sensor.
  SignalError wheel_speed_kmh{0.0, 0.03};
  // Relative error of the ESC's nominal rolling radius against the true one, per wheel: +0.01 reads 1 % fast.
  std::array<double, 4> rolling_radius_error{};
  // Below this the ESC reports 0 km/h and "standstill", as active wheel speed sensors do at crawl speed.
  double standstill_speed_kmh = 0.1;
  SignalError yaw_rate_deg_s{0.1, 0.1};
  SignalError lat_accel_mps2{0.03, 0.02};
  SignalError long_accel_mps2{-0.03, 0.02};
  SignalError steering_angle_deg{0.0, 0.1};
  SignalError steering_speed_deg_s{0.0, 1.0};
  SignalError wheel_torque_nm{0.0, 5.0};
  SignalError ins_vx_mps{0.0, 0.02};
  SignalError ins_vy_mps{0.0, 0.01};
  // Indexed by InputMessage. ESC frames leave back to back, the others later in the 10 ms cycle.
  std::array<MessageTiming, kInputMessageCount> timing{{
      {0, 5000, 150, 200},
      {0, 5000, 400, 200},
      {1000, 5000, 150, 200},
      {3000, 2000, 150, 200},
      {5000, 10000, 150, 200},
      {7000, 5000, 150, 200},
  }};
};

// The last samples of the truth, one per plant step, for latency.
class TruthHistory {
 public:
  explicit TruthHistory(std::size_t capacity);

  void push(const SensorTruth& sample);
  // The sample `steps_back` plant steps before the newest one; the oldest one while the history is shorter.
  const SensorTruth& back(std::size_t steps_back) const;

 private:
  std::vector<SensorTruth> samples_;
  std::size_t newest_ = 0;
  std::size_t count_ = 0;
};

class SensorModel {
 public:
  SensorModel(const SensorConfig& config, std::int64_t plant_step_us, std::uint64_t run_seed);

  // Once per plant step, in time order; the readings below use the samples recorded so far.
  void record(const SensorTruth& truth);

  AxleWheelSpeeds front_wheel_speeds();
  AxleWheelSpeeds rear_wheel_speeds();
  VehicleDynamicsReading vehicle_dynamics();
  SteeringReading steering();
  WheelTorqueReading wheel_torques();
  InsVelocityReading ins_velocity();

 private:
  const SensorTruth& delayed(InputMessage message) const;
  std::size_t steps(std::int64_t duration_us) const;
  WheelSpeedReading wheel_speed(const SensorTruth& truth, std::size_t wheel);
  double measure(double true_value, const SignalError& error);

  SensorConfig config_;
  std::int64_t plant_step_us_;
  TruthHistory history_;
  RandomSource noise_;
};

// Nominal send times and logged timestamps of the input frames.
class FrameSchedule {
 public:
  FrameSchedule(const SensorConfig& config, std::uint64_t run_seed);

  // True when `message` has a nominal send time at exactly `time_us`.
  bool is_due(InputMessage message, std::int64_t time_us) const;
  // Reception timestamp of the frame sent at `nominal_us`: bus delay plus jitter, never earlier.
  std::int64_t stamp(InputMessage message, std::int64_t nominal_us);

 private:
  std::array<MessageTiming, kInputMessageCount> timing_;
  RandomSource jitter_;
};

}  // namespace mu::sim
