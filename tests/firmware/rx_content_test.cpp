// The signal rules of docs/can_interface.md 4 and 5 on decoded frames: SNA codes, Qf < 3, QBit 0,
// SAS_Calibrated 0 and a direction SNA each make exactly their signal unusable, and never the
// neighbouring one.

#include "app/rx_content.hpp"

#include <gtest/gtest.h>

#include "frames.hpp"

namespace mu::fw {
namespace {

using test::VehicleSignals;

TEST(RxContent, GoodWheelFrameIsUsableAndKeepsTheRawValues) {
  VehicleSignals s;
  s.wheel_speed_kmh = {36.0, 36.5, 0.0, 655.34};
  const WheelPairContent front = check_content(test::front_raw(s));
  EXPECT_TRUE(all_usable(front));
  EXPECT_EQ(front.wheel[0].speed_raw, 3600u);
  EXPECT_EQ(front.wheel[1].speed_raw, 3650u);
  EXPECT_EQ(front.wheel[0].direction_raw, 1u);
  const WheelPairContent rear = check_content(test::rear_raw(s));
  EXPECT_EQ(rear.wheel[0].speed_raw, 0u);
  EXPECT_EQ(rear.wheel[1].speed_raw, 65534u);  // largest value, not SNA
  EXPECT_TRUE(all_usable(rear));
}

TEST(RxContent, WheelQualityBelowOkMakesOnlyThatWheelUnusable) {
  for (const std::uint8_t qf : {std::uint8_t{0}, std::uint8_t{1}, std::uint8_t{2}}) {
    VehicleSignals s;
    s.wheel_qf[1] = qf;
    const WheelPairContent front = check_content(test::front_raw(s));
    EXPECT_TRUE(front.wheel[0].usable);
    EXPECT_FALSE(front.wheel[1].usable) << "Qf " << int{qf};
    EXPECT_FALSE(all_usable(front));
  }
}

TEST(RxContent, WheelSpeedSnaIsUnusable) {
  auto raw = test::rear_raw(VehicleSignals{});
  raw.WhlSpd_RL = 65535u;
  const WheelPairContent rear = check_content(raw);
  EXPECT_FALSE(rear.wheel[0].usable);
  EXPECT_TRUE(rear.wheel[1].usable);
}

TEST(RxContent, WheelDirectionSnaIsUnusableAndStandstillOrReverseAreNot) {
  VehicleSignals s;
  s.wheel_direction = {3, 2, 0, 1};
  EXPECT_FALSE(check_content(test::front_raw(s)).wheel[0].usable);
  EXPECT_TRUE(check_content(test::front_raw(s)).wheel[1].usable);
  EXPECT_TRUE(check_content(test::rear_raw(s)).wheel[0].usable);
}

TEST(RxContent, DynamicsQBitZeroMakesOnlyItsSignalUnusable) {
  VehicleSignals s;
  s.yaw_rate_deg_s = 5.0;
  s.lat_accel_qbit = 0;
  const DynamicsContent c = check_content(test::dynamics_raw(s));
  EXPECT_TRUE(c.yaw_rate.usable);
  EXPECT_EQ(c.yaw_rate.raw, 1000);
  EXPECT_FALSE(c.lat_accel.usable);
  EXPECT_TRUE(c.long_accel.usable);
  EXPECT_FALSE(all_usable(c));
}

TEST(RxContent, DynamicsSnaIsUnusableAndTheMostNegativeRawIsAValue) {
  auto raw = test::dynamics_raw(VehicleSignals{});
  raw.VDY_YawRate = 32767;
  raw.VDY_LongAccel = -32768;
  const DynamicsContent c = check_content(raw);
  EXPECT_FALSE(c.yaw_rate.usable);
  EXPECT_TRUE(c.long_accel.usable);
}

TEST(RxContent, SteeringNeedsQualityCalibrationAndNoSna) {
  VehicleSignals s;
  s.steering_deg = -45.0;
  EXPECT_TRUE(all_usable(check_content(test::steering_raw(s))));
  EXPECT_EQ(check_content(test::steering_raw(s)).angle.raw, -450);
  VehicleSignals uncalibrated = s;
  uncalibrated.sas_calibrated = 0;
  EXPECT_FALSE(check_content(test::steering_raw(uncalibrated)).angle.usable);
  VehicleSignals degraded = s;
  degraded.sas_qf = 2;
  EXPECT_FALSE(check_content(test::steering_raw(degraded)).angle.usable);
  auto sna = test::steering_raw(s);
  sna.SAS_Angle = 32767;
  EXPECT_FALSE(check_content(sna).angle.usable);
}

TEST(RxContent, SteeringSpeedIsNotUsedAndNotJudged) {
  auto raw = test::steering_raw(VehicleSignals{});
  raw.SAS_Speed = 32767;
  EXPECT_TRUE(all_usable(check_content(raw)));
}

TEST(RxContent, TorqueQualityAppliesToAllFourAndSnaToOne) {
  VehicleSignals s;
  s.wheel_torque_nm = {100.0, -200.0, 4094.0, -4094.0};
  const TorqueContent good = check_content(test::torques_raw(s));
  EXPECT_TRUE(all_usable(good));
  EXPECT_EQ(good.torque[1].raw, -100);
  EXPECT_EQ(good.torque[3].raw, -2047);  // the lowest value; -2048 is SNA
  auto sna = test::torques_raw(s);
  sna.WhlTq_RL = -2048;
  const TorqueContent one = check_content(sna);
  EXPECT_TRUE(one.torque[0].usable);
  EXPECT_FALSE(one.torque[2].usable);
  VehicleSignals bad_qf = s;
  bad_qf.pt_qf = 2;
  const TorqueContent none = check_content(test::torques_raw(bad_qf));
  for (const SignalSample& t : none.torque) {
    EXPECT_FALSE(t.usable);
  }
}

TEST(RxContent, InsNeedsQualityAndNoSna) {
  VehicleSignals s;
  s.ins_vy = -0.25;
  EXPECT_TRUE(all_usable(check_content(test::ins_raw(s))));
  EXPECT_EQ(check_content(test::ins_raw(s)).lat_velocity.raw, -250);
  VehicleSignals bad = s;
  bad.ins_qf = 1;
  EXPECT_FALSE(all_usable(check_content(test::ins_raw(bad))));
  auto sna = test::ins_raw(s);
  sna.INS_Vy = 32767;
  EXPECT_FALSE(all_usable(check_content(sna)));
}

TEST(RxContent, InsLongitudinalVelocityIsNotUsedAndNotJudged) {
  auto raw = test::ins_raw(VehicleSignals{});
  raw.INS_Vx = 32767;
  EXPECT_TRUE(all_usable(check_content(raw)));
}

}  // namespace
}  // namespace mu::fw
