// Input frame encoding: layouts and scalings checked bit by bit against docs/can_interface.md 5 (hand-derived
// byte positions, not the codec), the E2E protection against an own CRC-8 and the project's P1 receiver, and
// every content and protection fault the encoder can be asked for.

#include "sensors/input_frames.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "can_dbc/e2e_p1.hpp"
#include "mu_ecu_dbc.hpp"
#include "sensors/signal_faults.hpp"

namespace mu::sim {
namespace {

// CRC-8, polynomial 0x1D, init 0, no reflection, no final XOR, over [DataID lo, DataID hi, bytes 1..7]
// (docs/can_interface.md 3).
std::uint8_t reference_crc(std::uint16_t data_id, const hal::CanFrame& frame) {
  std::vector<std::uint8_t> bytes = {static_cast<std::uint8_t>(data_id & 0xFFU),
                                     static_cast<std::uint8_t>(data_id >> 8U)};
  bytes.insert(bytes.end(), frame.data.begin() + 1, frame.data.begin() + 8);
  unsigned crc = 0;
  for (const std::uint8_t byte : bytes) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80U) != 0U ? ((crc << 1U) ^ 0x1DU) & 0xFFU : (crc << 1U) & 0xFFU;
    }
  }
  return static_cast<std::uint8_t>(crc);
}

unsigned le16(const hal::CanFrame& frame, std::size_t first_byte) {
  return frame.data[first_byte] | (static_cast<unsigned>(frame.data[first_byte + 1U]) << 8U);
}

unsigned be16(const hal::CanFrame& frame, std::size_t first_byte) {
  return (static_cast<unsigned>(frame.data[first_byte]) << 8U) | frame.data[first_byte + 1U];
}

unsigned bits(unsigned value, unsigned first, unsigned count) {
  return (value >> first) & ((1U << count) - 1U);
}

unsigned counter_of(const hal::CanFrame& frame) { return bits(frame.data[1], 0, 4); }

AxleWheelSpeeds forward(double left_kmh, double right_kmh) {
  return {{left_kmh, WheelDirection::kForward}, {right_kmh, WheelDirection::kForward}};
}

TEST(InputFrames, IdentifiersNamesAndCyclesAreTheMatrixOnes) {
  EXPECT_EQ(frame_id(InputMessage::kWheelSpeedsFront), 0x0B0U);
  EXPECT_EQ(frame_id(InputMessage::kWheelSpeedsRear), 0x0B1U);
  EXPECT_EQ(frame_id(InputMessage::kVehicleDynamics), 0x0C0U);
  EXPECT_EQ(frame_id(InputMessage::kSteeringWheel), 0x0D0U);
  EXPECT_EQ(frame_id(InputMessage::kWheelTorques), 0x0E0U);
  EXPECT_EQ(frame_id(InputMessage::kInsVelocity), 0x0F0U);
  for (const InputMessage message : kInputMessages) {
    EXPECT_EQ(cycle_time_ms(message), 10U);
    InputMessage found{};
    ASSERT_TRUE(message_from_name(message_name(message), found));
    EXPECT_EQ(found, message);
  }
  InputMessage unused{};
  EXPECT_FALSE(message_from_name("ESC_WheelSpeeds", unused));
  EXPECT_STREQ(message_name(InputMessage::kVehicleDynamics), "ESC_VehicleDynamics");
}

TEST(InputFrames, FrontWheelSpeedsAreQuantisedByTheDbcScaling) {
  InputFrameEncoder encoder;
  const AxleWheelSpeeds reading{{100.004, WheelDirection::kForward}, {55.556, WheelDirection::kReverse}};
  const hal::CanFrame frame = encoder.front_wheel_speeds(reading, {});
  EXPECT_EQ(frame.id, 0x0B0U);
  EXPECT_EQ(frame.len, 8U);
  EXPECT_EQ(frame.flags, 0U);
  // WhlSpd_FL 16|16@1+ and WhlSpd_FR 32|16@1+, 0.01 km/h per bit, rounded to nearest.
  EXPECT_EQ(le16(frame, 2), 10000U);
  EXPECT_EQ(le16(frame, 4), 5556U);
  // WhlDir_FL 48|2, WhlDir_FR 50|2: 1 forward, 2 reverse. Qf 12|2 and 14|2: 3 OK.
  EXPECT_EQ(bits(frame.data[6], 0, 2), 1U);
  EXPECT_EQ(bits(frame.data[6], 2, 2), 2U);
  EXPECT_EQ(bits(frame.data[1], 4, 2), 3U);
  EXPECT_EQ(bits(frame.data[1], 6, 2), 3U);
  EXPECT_EQ(frame.data[0], reference_crc(0x00B0U, frame));
}

TEST(InputFrames, WheelSpeedSaturatesBelowTheSnaCode) {
  InputFrameEncoder encoder;
  const hal::CanFrame frame = encoder.rear_wheel_speeds(forward(700.0, 655.345), {});
  EXPECT_EQ(frame.id, 0x0B1U);
  EXPECT_EQ(le16(frame, 2), 65534U);
  EXPECT_EQ(le16(frame, 4), 65534U);
  EXPECT_EQ(frame.data[0], reference_crc(0x00B1U, frame));
}

TEST(InputFrames, VehicleDynamicsIsMotorola) {
  InputFrameEncoder encoder;
  const hal::CanFrame frame = encoder.vehicle_dynamics({10.0, -1.5, 0.001}, {});
  // VDY_YawRate 23|16@0- (0.005): 10 deg/s = 2000 = 0x07D0, MSB first in byte 2.
  EXPECT_EQ(be16(frame, 2), 0x07D0U);
  // VDY_LatAccel 39|16@0- (0.001): -1.5 = -1500 = 0xFA24; VDY_LongAccel 55|16@0-: 1.
  EXPECT_EQ(be16(frame, 4), 0xFA24U);
  EXPECT_EQ(be16(frame, 6), 0x0001U);
  // QBits 12, 13, 14 (byte 1 bits 4..6) valid; counter 11|4@0 is byte 1 bits 0..3.
  EXPECT_EQ(bits(frame.data[1], 4, 3), 0x7U);
  EXPECT_EQ(counter_of(frame), 0U);
  EXPECT_EQ(frame.data[0], reference_crc(0x00C0U, frame));
}

TEST(InputFrames, SteeringWheelCarriesAngleSpeedAndCalibration) {
  InputFrameEncoder encoder;
  const hal::CanFrame frame = encoder.steering_wheel({-45.26, 120.0}, {});
  // SAS_Angle 16|16@1- (0.1 deg): -452.6 rounds to -453 = 0xFE3B; SAS_Speed 32|16@1- (0.1 deg/s): 1200.
  EXPECT_EQ(le16(frame, 2), 0xFE3BU);
  EXPECT_EQ(le16(frame, 4), 1200U);
  EXPECT_EQ(bits(frame.data[1], 4, 2), 3U);  // SAS_Qf
  EXPECT_EQ(bits(frame.data[1], 6, 1), 1U);  // SAS_Calibrated
  EXPECT_EQ(frame.data[0], reference_crc(0x00D0U, frame));
}

TEST(InputFrames, WheelTorquesArePacked12BitSigned) {
  InputFrameEncoder encoder;
  const hal::CanFrame frame = encoder.wheel_torques({{{100.0, -100.0, 5000.0, -5000.0}}}, {});
  std::uint64_t payload = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    payload |= static_cast<std::uint64_t>(frame.data[i]) << (8U * i);
  }
  // WhlTq_* 16/28/40/52 |12@1- (2 Nm): 50, -50 (0xFCE), saturated 2047 and -2047 (never the SNA -2048).
  EXPECT_EQ((payload >> 16U) & 0xFFFU, 50U);
  EXPECT_EQ((payload >> 28U) & 0xFFFU, 0xFCEU);
  EXPECT_EQ((payload >> 40U) & 0xFFFU, 0x7FFU);
  EXPECT_EQ((payload >> 52U) & 0xFFFU, 0x801U);
  EXPECT_EQ(frame.data[0], reference_crc(0x00E0U, frame));
}

TEST(InputFrames, InsVelocityUsesItsTwoScalings) {
  InputFrameEncoder encoder;
  const hal::CanFrame frame = encoder.ins_velocity({27.78, -0.123}, {});
  EXPECT_EQ(le16(frame, 2), 2778U);            // INS_Vx 0.01 m/s
  EXPECT_EQ(le16(frame, 4), 0x10000U - 123U);  // INS_Vy 0.001 m/s
  EXPECT_EQ(frame.data[0], reference_crc(0x00F0U, frame));
}

TEST(InputFrames, CountersRunZeroToFourteenPerMessage) {
  InputFrameEncoder encoder;
  e2e::P1Receiver receiver(0x00B0U);
  for (unsigned i = 0; i < 32; ++i) {
    const hal::CanFrame front = encoder.front_wheel_speeds(forward(50.0, 50.0), {});
    EXPECT_EQ(counter_of(front), i % 15U);
    EXPECT_TRUE(e2e::p1_accepted(receiver.check(front.data.data(), front.len)));
    if (i % 2U == 0U) {
      // Another message's counter does not move this one.
      EXPECT_EQ(counter_of(encoder.rear_wheel_speeds(forward(50.0, 50.0), {})), (i / 2U) % 15U);
    }
  }
  EXPECT_EQ(receiver.lost_frames(), 0U);
}

TEST(InputFrames, BadCrcIsTheCorrectCrcXoredWithTheMask) {
  InputFrameEncoder healthy;
  InputFrameEncoder faulty;
  FrameCorruption corruption;
  corruption.crc_xor = 0x5A;
  const hal::CanFrame good = healthy.vehicle_dynamics({1.0, 2.0, 3.0}, {});
  const hal::CanFrame bad = faulty.vehicle_dynamics({1.0, 2.0, 3.0}, corruption);
  EXPECT_EQ(bad.data[0], good.data[0] ^ 0x5AU);
  for (std::size_t i = 1; i < 8; ++i) {
    EXPECT_EQ(bad.data[i], good.data[i]);
  }
  e2e::P1Receiver receiver(0x00C0U);
  EXPECT_EQ(receiver.check(bad.data.data(), bad.len), e2e::P1Status::kWrongCrc);
}

TEST(InputFrames, RepeatedAndJumpingCounters) {
  InputFrameEncoder encoder;
  e2e::P1Receiver receiver(0x00D0U);
  FrameCorruption repeat;
  repeat.counter = CounterMode::kRepeatLast;
  FrameCorruption jump_lost;
  jump_lost.counter = CounterMode::kJump;
  jump_lost.counter_delta = 3;
  FrameCorruption jump_far;
  jump_far.counter = CounterMode::kJump;
  jump_far.counter_delta = 5;

  hal::CanFrame frame = encoder.steering_wheel({0.0, 0.0}, {});
  EXPECT_EQ(receiver.check(frame.data.data(), frame.len), e2e::P1Status::kOkInitial);
  frame = encoder.steering_wheel({0.0, 0.0}, repeat);
  EXPECT_EQ(counter_of(frame), 0U);
  EXPECT_EQ(receiver.check(frame.data.data(), frame.len), e2e::P1Status::kRepeated);
  frame = encoder.steering_wheel({0.0, 0.0}, jump_lost);
  EXPECT_EQ(counter_of(frame), 3U);
  EXPECT_EQ(receiver.check(frame.data.data(), frame.len), e2e::P1Status::kOkLost);
  frame = encoder.steering_wheel({0.0, 0.0}, jump_far);
  EXPECT_EQ(counter_of(frame), 8U);
  EXPECT_EQ(receiver.check(frame.data.data(), frame.len), e2e::P1Status::kWrongSequence);
  frame = encoder.steering_wheel({0.0, 0.0}, jump_far);
  EXPECT_EQ(counter_of(frame), 13U);
  frame = encoder.steering_wheel({0.0, 0.0}, jump_far);
  EXPECT_EQ(counter_of(frame), 3U);  // (13 + 5) mod 15
  frame = encoder.steering_wheel({0.0, 0.0}, {});
  EXPECT_EQ(counter_of(frame), 4U);
}

TEST(InputFrames, SnaPutsTheSnaCodeIntoEverySignalThatHasOne) {
  InputFrameEncoder encoder;
  FrameCorruption sna;
  sna.signals_sna = true;
  const hal::CanFrame wheels = encoder.front_wheel_speeds(forward(30.0, 30.0), sna);
  EXPECT_EQ(le16(wheels, 2), 65535U);
  EXPECT_EQ(le16(wheels, 4), 65535U);
  EXPECT_EQ(bits(wheels.data[6], 0, 4), 0xFU);  // both directions 3
  EXPECT_EQ(bits(wheels.data[1], 4, 4), 0xFU);  // qualifiers have no SNA and stay OK
  const hal::CanFrame dynamics = encoder.vehicle_dynamics({1.0, 1.0, 1.0}, sna);
  EXPECT_EQ(be16(dynamics, 2), 0x7FFFU);
  EXPECT_EQ(be16(dynamics, 4), 0x7FFFU);
  EXPECT_EQ(be16(dynamics, 6), 0x7FFFU);
  const hal::CanFrame steering = encoder.steering_wheel({1.0, 1.0}, sna);
  EXPECT_EQ(le16(steering, 2), 0x7FFFU);
  EXPECT_EQ(le16(steering, 4), 0x7FFFU);
  const hal::CanFrame torques = encoder.wheel_torques({{{1.0, 1.0, 1.0, 1.0}}}, sna);
  EXPECT_EQ(bits(le16(torques, 2), 0, 12), 0x800U);
  const hal::CanFrame ins = encoder.ins_velocity({1.0, 1.0}, sna);
  EXPECT_EQ(le16(ins, 2), 0x7FFFU);
  EXPECT_EQ(le16(ins, 4), 0x7FFFU);
  e2e::P1Receiver receiver(0x00B0U);
  EXPECT_TRUE(e2e::p1_accepted(receiver.check(wheels.data.data(), wheels.len)));
}

TEST(InputFrames, DegradedQualityLowersEveryQualifier) {
  InputFrameEncoder encoder;
  FrameCorruption degraded;
  degraded.quality_degraded = true;
  EXPECT_EQ(bits(encoder.front_wheel_speeds(forward(30.0, 30.0), degraded).data[1], 4, 4), 0xAU);  // 2, 2
  EXPECT_EQ(bits(encoder.vehicle_dynamics({1.0, 1.0, 1.0}, degraded).data[1], 4, 3), 0U);
  EXPECT_EQ(bits(encoder.steering_wheel({1.0, 1.0}, degraded).data[1], 4, 2), 2U);
  EXPECT_EQ(bits(encoder.wheel_torques({{{1.0, 1.0, 1.0, 1.0}}}, degraded).data[1], 4, 2), 2U);
  EXPECT_EQ(bits(encoder.ins_velocity({1.0, 1.0}, degraded).data[1], 4, 2), 2U);
}

// Test signals for out_of_range_code: only the attributes it reads.
template <typename R, unsigned Bits, bool Signed, long long Min, long long Max, bool HasSna, long long Sna>
struct FakeSignal {
  using raw_type = R;
  static constexpr unsigned kBitLength = Bits;
  static constexpr bool kIsSigned = Signed;
  static constexpr bool kIsFloat = false;
  static constexpr R kRawMin = static_cast<R>(Min);
  static constexpr R kRawMax = static_cast<R>(Max);
  static constexpr bool kHasSna = HasSna;
  static constexpr R kSna = static_cast<R>(Sna);
};

TEST(InputFrames, OutOfRangeCodeIsTheNearestFreeCode) {
  using Gap = FakeSignal<std::uint8_t, 8, false, 0, 100, true, 255>;
  using GapAtSna = FakeSignal<std::uint8_t, 8, false, 0, 100, true, 101>;
  using SignedGap = FakeSignal<std::int8_t, 8, true, -100, 100, true, 127>;
  using LowGap = FakeSignal<std::uint8_t, 8, false, 10, 254, true, 255>;
  using Full = FakeSignal<std::uint8_t, 8, false, 0, 254, true, 255>;
  using FullNoSna = FakeSignal<std::uint8_t, 4, false, 0, 15, false, 0>;
  EXPECT_EQ(out_of_range_code<Gap>(), std::optional<std::uint8_t>(101));
  EXPECT_EQ(out_of_range_code<GapAtSna>(), std::optional<std::uint8_t>(102));
  EXPECT_EQ(out_of_range_code<SignedGap>(), std::optional<std::int8_t>(101));
  EXPECT_EQ(out_of_range_code<LowGap>(), std::optional<std::uint8_t>(9));
  EXPECT_EQ(out_of_range_code<Full>(), std::nullopt);
  EXPECT_EQ(out_of_range_code<FullNoSna>(), std::nullopt);
  // In the ECU matrix: the E2E counter has one (15), the wheel speed does not (0..65534 plus SNA 65535).
  EXPECT_EQ(out_of_range_code<can::ESC_WheelSpeeds_F::ESC_WheelSpeeds_F_Counter>(),
            std::optional<std::uint8_t>(15));
  EXPECT_EQ(out_of_range_code<can::ESC_WheelSpeeds_F::WhlSpd_FL>(), std::nullopt);
}

TEST(InputFrames, OutOfRangeSendsTheInvalidCounterWithACorrectCrc) {
  InputFrameEncoder healthy;
  InputFrameEncoder faulty;
  FrameCorruption out_of_range;
  out_of_range.signals_out_of_range = true;
  const hal::CanFrame good = healthy.front_wheel_speeds(forward(42.0, 43.0), {});
  const hal::CanFrame bad = faulty.front_wheel_speeds(forward(42.0, 43.0), out_of_range);
  EXPECT_EQ(counter_of(bad), 15U);
  EXPECT_EQ(bad.data[0], reference_crc(0x00B0U, bad));
  for (std::size_t i = 2; i < 8; ++i) {
    EXPECT_EQ(bad.data[i], good.data[i]) << "byte " << i;
  }
  e2e::P1Receiver receiver(0x00B0U);
  EXPECT_EQ(receiver.check(bad.data.data(), bad.len), e2e::P1Status::kInvalidCounter);
}

}  // namespace
}  // namespace mu::sim
