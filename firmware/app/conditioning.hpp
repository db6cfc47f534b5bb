#pragma once
// Raw integers to SI units in the estimator's body axes (docs/architecture.md 2): the only place where the
// ECU scales input signals. A signal that is not usable stays invalid with value 0; it is never scaled.

#include "app/rx_inputs.hpp"
#include "estimator/input_guard.hpp"

namespace mu::fw {

// Circumferential speed [m/s] signed by WhlDir: forward positive, reverse negative, standstill 0 whatever
// the speed field says.
est::Measured<float> condition_wheel_speed(const WheelSpeedSample& sample);
est::Measured<float> condition_yaw_rate(const SignalSample& sample);          // deg/s -> rad/s
est::Measured<float> condition_lat_accel(const SignalSample& sample);         // m/s^2
est::Measured<float> condition_long_accel(const SignalSample& sample);        // m/s^2
est::Measured<float> condition_steering_angle(const SignalSample& sample);    // deg -> rad
est::Measured<float> condition_wheel_torque(const SignalSample& sample);      // Nm
est::Measured<float> condition_ins_lat_velocity(const SignalSample& sample);  // m/s

est::EstimatorInputs<float> condition(const InputSnapshot& snapshot, float dt_s);

}  // namespace mu::fw
