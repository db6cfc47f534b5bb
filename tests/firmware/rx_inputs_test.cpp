// The receive side as a whole: frames reach the monitor of their ID, other frames are counted and ignored,
// a rejected frame leaves the last accepted values in use until the timeout, and the start-up window.

#include "app/rx_inputs.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "frames.hpp"

namespace mu::fw {
namespace {

using test::InputStream;
using test::VehicleSignals;

constexpr std::int64_t kMs = 1000;

class RxInputsTest : public ::testing::Test {
 protected:
  void SetUp() override { rx.start(0); }
  void feed(const VehicleSignals& s, std::int64_t t_ms) {
    for (const hal::CanFrame& frame : stream.frames(s)) {
      rx.receive(frame, t_ms * kMs);
    }
    rx.update(t_ms * kMs);
  }

  RxInputs rx;
  InputStream stream;
};

TEST_F(RxInputsTest, EachFrameReachesItsMonitor) {
  feed(VehicleSignals{}, 0);
  for (std::size_t i = 0; i < kInputFrameCount; ++i) {
    const RxMonitor& monitor = rx.monitor(static_cast<InputFrame>(i));
    EXPECT_EQ(monitor.counters().accepted, 1u) << "frame " << i;
    EXPECT_EQ(monitor.code(), RxCode::kOk);
  }
  const InputSnapshot s = rx.snapshot();
  for (const WheelSpeedSample& wheel : s.wheel_speed) {
    EXPECT_TRUE(wheel.usable);
    EXPECT_EQ(wheel.speed_raw, 7200u);
  }
  EXPECT_TRUE(s.yaw_rate.usable && s.lat_accel.usable && s.long_accel.usable && s.steering_angle.usable);
  EXPECT_TRUE(s.wheel_torque[3].usable);
  EXPECT_TRUE(s.ins_lat_velocity.usable);
  EXPECT_EQ(rx.ignored_frames(), 0u);
}

TEST_F(RxInputsTest, WheelOrderIsFlFrRlRr) {
  VehicleSignals s;
  s.wheel_speed_kmh = {10.0, 20.0, 30.0, 40.0};
  feed(s, 0);
  const InputSnapshot snap = rx.snapshot();
  EXPECT_EQ(snap.wheel_speed[0].speed_raw, 1000u);
  EXPECT_EQ(snap.wheel_speed[1].speed_raw, 2000u);
  EXPECT_EQ(snap.wheel_speed[2].speed_raw, 3000u);
  EXPECT_EQ(snap.wheel_speed[3].speed_raw, 4000u);
}

TEST_F(RxInputsTest, UnknownAndForeignFramesAreIgnoredAndCounted) {
  hal::CanFrame other = test::make_frame<can::ESC_WheelSpeeds_F>(test::front_raw(VehicleSignals{}), 0);
  other.id = 0x123;
  rx.receive(other, 0);
  hal::CanFrame extended = test::make_frame<can::ESC_WheelSpeeds_F>(test::front_raw(VehicleSignals{}), 0);
  extended.flags = hal::CanFrame::kExtended;
  rx.receive(extended, 0);
  hal::CanFrame rtr{};
  rtr.id = can::ESC_VehicleDynamics::kFrameId;
  rtr.flags = hal::CanFrame::kRtr;
  rtr.len = 8;
  rx.receive(rtr, 0);
  hal::CanFrame fd = test::make_frame<can::SAS_SteeringWheel>(test::steering_raw(VehicleSignals{}), 0);
  fd.flags = hal::CanFrame::kFd;
  rx.receive(fd, 0);
  hal::CanFrame error{};
  error.id = 0x40;  // CAN_ERR_BUSOFF
  error.flags = hal::CanFrame::kError;
  error.len = 8;
  rx.receive(error, 0);
  EXPECT_EQ(rx.ignored_frames(), 4u);
  EXPECT_EQ(rx.error_frames(), 1u);
  for (std::size_t i = 0; i < kInputFrameCount; ++i) {
    EXPECT_EQ(rx.monitor(static_cast<InputFrame>(i)).counters().accepted, 0u);
    EXPECT_EQ(rx.monitor(static_cast<InputFrame>(i)).counters().wrong_crc, 0u);
  }
}

TEST_F(RxInputsTest, RejectedFrameKeepsTheLastAcceptedValues) {
  VehicleSignals s;
  s.yaw_rate_deg_s = 10.0;
  feed(s, 0);
  VehicleSignals changed = s;
  changed.yaw_rate_deg_s = -10.0;
  hal::CanFrame bad = test::make_frame<can::ESC_VehicleDynamics>(test::dynamics_raw(changed), 1);
  bad.data[0] = static_cast<std::uint8_t>(bad.data[0] ^ 0xFFu);
  rx.receive(bad, 10 * kMs);
  rx.update(10 * kMs);
  const InputSnapshot snap = rx.snapshot();
  EXPECT_TRUE(snap.yaw_rate.usable);
  EXPECT_EQ(snap.yaw_rate.raw, 2000);
  EXPECT_EQ(rx.monitor(InputFrame::kVehicleDynamics).code(), RxCode::kE2eError);
  stream.enabled[InputStream::kDynamics] = false;
  for (std::int64_t t = 10; t <= 50; t += 10) {
    feed(s, t);
  }
  rx.update(50 * kMs + 1);
  EXPECT_FALSE(rx.snapshot().yaw_rate.usable);
  EXPECT_FALSE(rx.snapshot().long_accel.usable);
  EXPECT_TRUE(rx.snapshot().wheel_speed[0].usable);  // the other frames kept arriving
}

// The inputs' sampling cycle: complete once every alive required frame has been accepted since the last
// take_cycle() (the optional ones do not gate it), with the latest stamp of the cycle's frames.
TEST_F(RxInputsTest, ACycleIsCompleteWhenEveryAliveRequiredFrameIsIn) {
  feed(VehicleSignals{}, 0);  // every input alive
  static_cast<void>(rx.take_cycle(0));
  stream.enabled[InputStream::kTorques] = false;
  stream.enabled[InputStream::kIns] = false;
  const std::vector<hal::CanFrame> frames = stream.frames(VehicleSignals{});
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_FALSE(rx.cycle_complete()) << "before frame " << i;
    rx.receive(frames[i], 10 * kMs, static_cast<std::int64_t>(10000 + 100 * i));
  }
  EXPECT_TRUE(rx.cycle_complete());
  EXPECT_EQ(rx.take_cycle(-1), 10000 + 100 * static_cast<std::int64_t>(frames.size() - 1));
  EXPECT_FALSE(rx.cycle_complete());
  EXPECT_EQ(rx.take_cycle(-1), -1);  // no frame in the new cycle
}

// A frame the E2E check rejects brings no sample; a required frame that has timed out no longer gates the
// cycle, so the others keep the estimator stepping (Degraded) instead of stopping it.
TEST_F(RxInputsTest, RejectedFramesDoNotCountAndTimedOutOnesDoNotGate) {
  feed(VehicleSignals{}, 0);
  static_cast<void>(rx.take_cycle(0));
  stream.enabled[InputStream::kSteering] = false;
  hal::CanFrame bad = test::make_frame<can::SAS_SteeringWheel>(test::steering_raw(VehicleSignals{}), 1);
  bad.data[0] = static_cast<std::uint8_t>(bad.data[0] ^ 0xFFu);
  feed(VehicleSignals{}, 10);
  rx.receive(bad, 10 * kMs);
  EXPECT_FALSE(rx.cycle_complete());
  for (std::int64_t t = 20; t <= 60; t += 10) {
    feed(VehicleSignals{}, t);
  }
  ASSERT_FALSE(rx.monitor(InputFrame::kSteering).has_data());
  EXPECT_TRUE(rx.cycle_complete());
}

TEST_F(RxInputsTest, InvalidContentReachesTheSnapshotAndTheCode) {
  VehicleSignals s;
  s.wheel_qf[3] = 1;
  feed(s, 0);
  EXPECT_EQ(rx.monitor(InputFrame::kWheelsRear).code(), RxCode::kInvalidContent);
  EXPECT_EQ(rx.monitor(InputFrame::kWheelsFront).code(), RxCode::kOk);
  EXPECT_TRUE(rx.snapshot().wheel_speed[2].usable);
  EXPECT_FALSE(rx.snapshot().wheel_speed[3].usable);
}

TEST_F(RxInputsTest, WaitingForRequiredFramesUntilAllArriveOrTheWindowCloses) {
  EXPECT_TRUE(rx.waiting_for_required());
  stream.enabled[InputStream::kTorques] = false;
  stream.enabled[InputStream::kIns] = false;
  stream.enabled[InputStream::kSteering] = false;
  feed(VehicleSignals{}, 50);
  EXPECT_TRUE(rx.waiting_for_required());  // SAS still inside its window
  stream.enabled[InputStream::kSteering] = true;
  feed(VehicleSignals{}, 60);
  EXPECT_FALSE(rx.waiting_for_required());  // the optional frames are not waited for
}

TEST_F(RxInputsTest, WaitingEndsWhenARequiredFrameMissesItsFirstReception) {
  stream.enabled[InputStream::kSteering] = false;
  for (std::int64_t t = 0; t <= 200; t += 10) {
    feed(VehicleSignals{}, t);
  }
  EXPECT_TRUE(rx.waiting_for_required());
  rx.update(200 * kMs + 1);
  EXPECT_FALSE(rx.waiting_for_required());
  EXPECT_EQ(rx.monitor(InputFrame::kSteering).code(), RxCode::kTimeout);
  EXPECT_FALSE(rx.snapshot().steering_angle.usable);
}

}  // namespace
}  // namespace mu::fw
