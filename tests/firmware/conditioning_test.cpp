// Raw integers to SI units, checked against hand-computed values from the scalings of
// docs/can_interface.md 5.

#include "app/conditioning.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mu::fw {
namespace {

constexpr double kPi = 3.14159265358979323846;

WheelSpeedSample wheel(std::uint16_t raw, std::uint8_t direction, bool usable = true) {
  return WheelSpeedSample{raw, direction, usable};
}

TEST(Conditioning, WheelSpeedKmhToMetresPerSecondSignedByDirection) {
  const est::Measured<float> forward = condition_wheel_speed(wheel(3600, 1));  // 36.00 km/h
  EXPECT_TRUE(forward.valid);
  EXPECT_FLOAT_EQ(forward.value, 10.0f);
  const est::Measured<float> reverse = condition_wheel_speed(wheel(1800, 2));
  EXPECT_TRUE(reverse.valid);
  EXPECT_FLOAT_EQ(reverse.value, -5.0f);
  const est::Measured<float> top = condition_wheel_speed(wheel(65534, 1));  // 655.34 km/h
  EXPECT_NEAR(top.value, 655.34 / 3.6, 1e-3);
}

TEST(Conditioning, StandstillIsZeroWhateverTheSpeedField) {
  const est::Measured<float> still = condition_wheel_speed(wheel(250, 0));
  EXPECT_TRUE(still.valid);
  EXPECT_EQ(still.value, 0.0f);
}

TEST(Conditioning, UnusableWheelIsInvalidAndNotScaled) {
  const est::Measured<float> unusable = condition_wheel_speed(wheel(3600, 1, false));
  EXPECT_FALSE(unusable.valid);
  EXPECT_EQ(unusable.value, 0.0f);
  EXPECT_FALSE(condition_wheel_speed(wheel(3600, 3)).valid);  // direction SNA, however it got here
}

TEST(Conditioning, YawRateDegreesToRadians) {
  const est::Measured<float> r = condition_yaw_rate(SignalSample{2000, true});  // 10 deg/s
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.value, 10.0 * kPi / 180.0, 1e-6);
  EXPECT_NEAR(condition_yaw_rate(SignalSample{-32768, true}).value, -163.84 * kPi / 180.0, 1e-4);
}

TEST(Conditioning, AccelerationsInMetresPerSecondSquared) {
  EXPECT_NEAR(condition_long_accel(SignalSample{-1234, true}).value, -1.234, 1e-6);
  EXPECT_NEAR(condition_lat_accel(SignalSample{9810, true}).value, 9.81, 1e-5);
}

TEST(Conditioning, SteeringWheelAngleDegreesToRadians) {
  EXPECT_NEAR(condition_steering_angle(SignalSample{900, true}).value, kPi / 2.0, 1e-6);  // 90.0 deg
  EXPECT_NEAR(condition_steering_angle(SignalSample{-4500, true}).value, -kPi * 2.5, 1e-5);
}

TEST(Conditioning, TorqueAndInsVelocity) {
  EXPECT_FLOAT_EQ(condition_wheel_torque(SignalSample{-100, true}).value, -200.0f);
  EXPECT_NEAR(condition_ins_lat_velocity(SignalSample{1500, true}).value, 1.5, 1e-6);
}

TEST(Conditioning, EveryUnusableSignalStaysInvalidWithValueZero) {
  const SignalSample bad{1234, false};
  for (const est::Measured<float>& m :
       {condition_yaw_rate(bad), condition_lat_accel(bad), condition_long_accel(bad),
        condition_steering_angle(bad), condition_wheel_torque(bad), condition_ins_lat_velocity(bad)}) {
    EXPECT_FALSE(m.valid);
    EXPECT_EQ(m.value, 0.0f);
  }
}

TEST(Conditioning, SnapshotMapsOntoTheEstimatorInputs) {
  InputSnapshot s;
  s.wheel_speed = {wheel(3600, 1), wheel(7200, 1), wheel(3600, 2), wheel(0, 1, false)};
  s.yaw_rate = {200, true};
  s.lat_accel = {500, true};
  s.long_accel = {-700, false};
  s.steering_angle = {-100, true};
  s.wheel_torque = {SignalSample{10, true}, SignalSample{20, true}, SignalSample{30, false},
                    SignalSample{40, true}};
  s.ins_lat_velocity = {-20, true};
  const est::EstimatorInputs<float> in = condition(s, 0.012f);
  EXPECT_FLOAT_EQ(in.wheel_speed[0].value, 10.0f);
  EXPECT_FLOAT_EQ(in.wheel_speed[1].value, 20.0f);
  EXPECT_FLOAT_EQ(in.wheel_speed[2].value, -10.0f);
  EXPECT_FALSE(in.wheel_speed[3].valid);
  EXPECT_NEAR(in.yaw_rate.value, 1.0 * kPi / 180.0, 1e-7);
  EXPECT_NEAR(in.lat_accel.value, 0.5, 1e-7);
  EXPECT_FALSE(in.long_accel.valid);
  EXPECT_NEAR(in.steering_wheel_angle.value, -10.0 * kPi / 180.0, 1e-6);
  EXPECT_FLOAT_EQ(in.wheel_torque[1].value, 40.0f);
  EXPECT_FALSE(in.wheel_torque[2].valid);
  EXPECT_FLOAT_EQ(in.wheel_torque[3].value, 80.0f);
  EXPECT_NEAR(in.ins_lat_velocity.value, -0.02, 1e-7);
  EXPECT_FLOAT_EQ(in.dt, 0.012f);
}

}  // namespace
}  // namespace mu::fw
