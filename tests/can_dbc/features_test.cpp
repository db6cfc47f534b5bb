// Grammar features of tests/can_dbc/dbc/features.dbc (CRLF, cp1252, attributes with defaults,
// value tables, SNA handling, CAN FD, extended IDs, float signals) as seen through the codec.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "features.hpp"

namespace {

namespace features = mu::dbc_test::features;
using Wheels = features::ESC_WheelSpeeds_F;
using Fd = features::ExtFdFrame;

static_assert(Wheels::kFrameId == 0x0B0u && !Wheels::kIsExtended && Wheels::kLength == 8u);
static_assert(Wheels::kCycleTimeMs == 10u && Wheels::kHasE2e && Wheels::kE2eDataId == 0x00B0u);
static_assert(Fd::kFrameId == 0x18FEF1FEu && Fd::kIsExtended && Fd::kLength == 64u);
static_assert(Fd::kCycleTimeMs == 100u, "BA_DEF_DEF_ default applies when BA_ is absent");
static_assert(!Fd::kHasE2e && Fd::kE2eDataId == 0u, "a default E2E_DataID does not make a frame protected");
static_assert(features::VFrameExtended::kIsExtended && features::VFrameExtended::kFrameId == 0x300u);
static_assert(features::NoSignals::kLength == 0u);

TEST(DbcFeatures, UnitsAreUtf8FromCp1252) {
  EXPECT_EQ(std::string(Wheels::YawRate::kUnit), "\xC2\xB0/s");
  EXPECT_EQ(std::string(Wheels::WhlSpd_FL::kUnit), "km/h");
  EXPECT_EQ(std::string(Wheels::WhlSpd_FL::kName), "WhlSpd_FL");
  EXPECT_EQ(std::string(Wheels::kName), "ESC_WheelSpeeds_F");
}

TEST(DbcFeatures, SnaIsExcludedFromTheEncodableRange) {
  using Speed = Wheels::WhlSpd_FL;
  static_assert(Speed::kHasSna && Speed::kSna == 65535u && Speed::kRawMin == 0u && Speed::kRawMax == 65534u);
  EXPECT_TRUE(Speed::is_sna(65535));
  EXPECT_FALSE(Speed::is_in_range(65535));
  EXPECT_TRUE(Speed::is_in_range(65534));
  EXPECT_EQ(Speed::encode(1000.0), 65534u) << "saturation never yields SNA";
  EXPECT_EQ(Speed::encode(std::numeric_limits<double>::quiet_NaN()), 0u);
  EXPECT_EQ(Speed::encode(100), 10000u) << "integer input";
  EXPECT_EQ(Speed::encode(12.34f), 1234u) << "float arithmetic";
  EXPECT_EQ(Speed::encode(-0.004), 0u);
  EXPECT_EQ(Speed::encode(0.005), 1u) << "halves round away from zero";
  EXPECT_FLOAT_EQ(Speed::decode<float>(1234), 12.34f);
}

TEST(DbcFeatures, ValueTableReferenceGivesChoices) {
  using Direction = Wheels::WhlDir_FL;
  EXPECT_EQ(static_cast<int>(Direction::Choice::kStandstill), 0);
  EXPECT_EQ(static_cast<int>(Direction::Choice::kForward), 1);
  EXPECT_EQ(static_cast<int>(Direction::Choice::kReverse), 2);
  EXPECT_EQ(static_cast<int>(Direction::Choice::kSna), 3);
  static_assert(Direction::kHasSna && Direction::kSna == 3u && Direction::kRawMax == 2u);
  EXPECT_EQ(Direction::encode(9.0), 2u);
}

TEST(DbcFeatures, ChoiceNamesAreSanitised) {
  using Level = Fd::Level;
  EXPECT_EQ(static_cast<int>(Level::Choice::k0Ok), 0);
  EXPECT_EQ(static_cast<int>(Level::Choice::kNoData), 1);
  EXPECT_EQ(static_cast<int>(Level::Choice::kDryAsphalt), 2);
  EXPECT_EQ(static_cast<int>(Level::Choice::kReserved), 3);
  EXPECT_EQ(static_cast<int>(Level::Choice::kReserved_4), 4);
  EXPECT_EQ(static_cast<int>(Level::Choice::kValue5), 5);
  EXPECT_EQ(static_cast<int>(Level::Choice::kExtendedCAN), 6);
}

TEST(DbcFeatures, NegativeFactor) {
  using Pressure = Fd::NegFactor;  // (-0.5,10) [-117.5|10]: raw 0 is 10 bar, raw 255 is -117.5 bar
  EXPECT_EQ(Pressure::encode(0.0), 20u);
  EXPECT_DOUBLE_EQ(Pressure::decode<double>(20), 0.0);
  EXPECT_EQ(Pressure::encode(-200.0), 255u);
  EXPECT_EQ(Pressure::encode(100.0), 0u);
  EXPECT_DOUBLE_EQ(Pressure::decode<double>(255), -117.5);
}

TEST(DbcFeatures, SignedSnaWrittenAsTwosComplement) {
  using Torque = Fd::TorqueSna;  // VAL_ 2048 "SNA" on a 12-bit signed signal is raw -2048
  static_assert(Torque::kSna == -2048 && Torque::kRawMin == -2047 && Torque::kRawMax == 2047);
  EXPECT_EQ(Torque::encode(-5000.0), -2047);
  EXPECT_EQ(Torque::encode(5000.0), 2047);
  EXPECT_EQ(Torque::encode(-3.0), -2) << "-1.5 rounds away from zero";
  EXPECT_TRUE(Torque::is_sna(-2048));
  EXPECT_EQ(static_cast<int>(Torque::Choice::kZero), 0);
}

TEST(DbcFeatures, SnaInsideTheRangeIsSteppedAround) {
  using Mid = Fd::MidSna;  // 8 bits, SNA 128 in the middle
  EXPECT_EQ(Mid::encode(128.0), 129u);
  EXPECT_EQ(Mid::encode(128.4), 129u);
  EXPECT_EQ(Mid::encode(127.9), 127u);
  EXPECT_EQ(Mid::encode(127.0), 127u);
  EXPECT_EQ(Mid::encode(300.0), 255u);
  EXPECT_FALSE(Mid::is_in_range(128));
  EXPECT_TRUE(Mid::is_in_range(129));
}

TEST(DbcFeatures, FloatSignalClampsItsPhysicalRange) {
  using F = Fd::FloatSig;
  float hundred = 100.0f;
  std::uint32_t bits = 0;
  std::memcpy(&bits, &hundred, sizeof bits);
  EXPECT_EQ(F::encode(1000.0f), bits);
  EXPECT_FLOAT_EQ(F::decode<float>(F::encode(-12.25)), -12.25f);
  EXPECT_FLOAT_EQ(F::decode<float>(F::encode(std::numeric_limits<float>::quiet_NaN())), -100.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::uint32_t nan_bits = 0;
  std::memcpy(&nan_bits, &nan, sizeof nan_bits);
  EXPECT_FALSE(F::is_in_range(nan_bits));
  EXPECT_TRUE(F::is_in_range(F::encode(3.0)));
}

TEST(DbcFeatures, InitUsesGenSigStartValue) {
  constexpr Fd::Raw raw = Fd::init();
  static_assert(raw.StartVal == 42u && raw.SignedStart == -3 && raw.TorqueSna == 0);
  EXPECT_EQ(Wheels::init().WhlSpd_FL, 0u);
}

TEST(DbcFeatures, CanFdPayloadReachesByte63) {
  Fd::Raw raw{};
  raw.Wide = -1;  // bits 500..511: high nibble of byte 62 and all of byte 63
  raw.BigMotorola = 0x0123456789ABCDEFu;
  std::array<std::uint8_t, 64> payload{};
  ASSERT_EQ(Fd::pack(payload.data(), payload.size(), raw), 64);
  EXPECT_EQ(payload[62], 0xF0);
  EXPECT_EQ(payload[63], 0xFF);
  const std::array<std::uint8_t, 8> big{0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF};
  for (std::size_t i = 0; i < big.size(); ++i) {
    EXPECT_EQ(payload[i], big[i]) << i;
  }
  Fd::Raw back{};
  ASSERT_EQ(Fd::unpack(back, payload.data(), payload.size()), 0);
  EXPECT_EQ(back.Wide, -1);
  EXPECT_EQ(back.BigMotorola, 0x0123456789ABCDEFu);
  EXPECT_EQ(Fd::pack(payload.data(), 63, raw), -1);
}

TEST(DbcFeatures, EmptyMessage) {
  features::NoSignals::Raw raw{};
  std::uint8_t byte = 0xAB;
  EXPECT_EQ(features::NoSignals::pack(&byte, 0, raw), 0);
  EXPECT_EQ(features::NoSignals::unpack(raw, &byte, 0), 0);
  EXPECT_EQ(byte, 0xAB);
}

TEST(DbcFeatures, ForEachMessageSkipsTheIndependentSignalsPseudoMessage) {
  std::string names;
  features::for_each_message([&](auto message) { names += std::string(decltype(message)::kName) + " "; });
  EXPECT_EQ(names, "ESC_WheelSpeeds_F ExtFdFrame VFrameExtended NoSignals ");
}

}  // namespace
