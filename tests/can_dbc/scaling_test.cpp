// The scaling helpers behind generated encode/decode (mu::dbc::round_saturate and friends), at
// their edges: halves, NaN and infinities, and the limits of 64-bit raw types where double
// cannot represent the bound exactly.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "can_dbc/bits.hpp"

namespace {

using mu::dbc::round_saturate;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kU64Max = std::numeric_limits<std::uint64_t>::max();
constexpr std::int64_t kI64Min = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();

static_assert(round_saturate<std::uint8_t>(2.5, std::uint8_t{0}, std::uint8_t{255}) == 3);
static_assert(round_saturate<std::int16_t>(-2.5, std::int16_t{-2048}, std::int16_t{2047}) == -3);
static_assert(round_saturate<std::uint8_t>(kNan, std::uint8_t{4}, std::uint8_t{9}) == 4);

TEST(DbcScaling, RoundsHalvesAwayFromZero) {
  EXPECT_EQ(round_saturate<std::uint8_t>(2.5, std::uint8_t{0}, std::uint8_t{255}), 3);
  EXPECT_EQ(round_saturate<std::uint8_t>(2.4999999, std::uint8_t{0}, std::uint8_t{255}), 2);
  EXPECT_EQ(round_saturate<std::int16_t>(-2.5, std::int16_t{-100}, std::int16_t{100}), -3);
  EXPECT_EQ(round_saturate<std::int16_t>(-2.4999999, std::int16_t{-100}, std::int16_t{100}), -2);
  EXPECT_EQ(round_saturate<std::int16_t>(-0.4, std::int16_t{-100}, std::int16_t{100}), 0);
  EXPECT_EQ(round_saturate<std::uint8_t>(0.49999999999999994, std::uint8_t{0}, std::uint8_t{255}), 0)
      << "the largest double below 0.5 must not round up (the x + 0.5 trap)";
  EXPECT_EQ(round_saturate<std::uint16_t>(1234.5f, std::uint16_t{0}, std::uint16_t{65535}), 1235);
}

TEST(DbcScaling, SaturatesAndMapsNanToTheMinimum) {
  EXPECT_EQ(round_saturate<std::uint8_t>(254.6, std::uint8_t{0}, std::uint8_t{254}), 254);
  EXPECT_EQ(round_saturate<std::uint8_t>(300.0, std::uint8_t{0}, std::uint8_t{254}), 254);
  EXPECT_EQ(round_saturate<std::uint8_t>(-3.0, std::uint8_t{1}, std::uint8_t{254}), 1);
  EXPECT_EQ(round_saturate<std::uint8_t>(kInf, std::uint8_t{0}, std::uint8_t{200}), 200);
  EXPECT_EQ(round_saturate<std::uint8_t>(-kInf, std::uint8_t{7}, std::uint8_t{200}), 7);
  EXPECT_EQ(round_saturate<std::uint8_t>(kNan, std::uint8_t{7}, std::uint8_t{200}), 7);
  EXPECT_EQ(round_saturate<std::int16_t>(-40000.0, std::int16_t{-2048}, std::int16_t{2047}), -2048);
}

TEST(DbcScaling, SixtyFourBitLimitsNeverOverflowTheConversion) {
  // 2^64 - 1 is not a double: the bound rounds up to 2^64, and the conversion must not see it.
  EXPECT_EQ(round_saturate<std::uint64_t>(1e30, std::uint64_t{0}, kU64Max), kU64Max);
  EXPECT_EQ(round_saturate<std::uint64_t>(18446744073709551616.0, std::uint64_t{0}, kU64Max), kU64Max);
  EXPECT_EQ(round_saturate<std::uint64_t>(18446744073709549568.0, std::uint64_t{0}, kU64Max),
            18446744073709549568u);  // the largest double below 2^64 is exact
  EXPECT_EQ(round_saturate<std::uint64_t>(1e30f, std::uint64_t{0}, kU64Max), kU64Max);
  EXPECT_EQ(round_saturate<std::int64_t>(-1e30, kI64Min, kI64Max), kI64Min);
  EXPECT_EQ(round_saturate<std::int64_t>(9.3e18, kI64Min, kI64Max), kI64Max);
  EXPECT_EQ(round_saturate<std::int64_t>(-9223372036854775808.0, kI64Min, kI64Max), kI64Min);
}

TEST(DbcScaling, StepsOffAReservedCodeTowardsTheValue) {
  using mu::dbc::step_off_code;
  EXPECT_EQ(step_off_code<std::uint8_t>(128, 128, 128.0, 0, 255), 129);
  EXPECT_EQ(step_off_code<std::uint8_t>(128, 128, 127.9, 0, 255), 127);
  EXPECT_EQ(step_off_code<std::uint8_t>(127, 128, 127.0, 0, 255), 127);
  EXPECT_EQ(step_off_code<std::int8_t>(-5, -5, -5.2, -10, 10), -6);
}

TEST(DbcScaling, UnscaleAndScaleUseTheCallersType) {
  EXPECT_DOUBLE_EQ(mu::dbc::unscale(251.0, 0.01, 250.0), 100.0);
  EXPECT_FLOAT_EQ(mu::dbc::unscale(251.0f, 0.01, 250.0), 100.0f);
  EXPECT_DOUBLE_EQ(mu::dbc::unscale(7, 0.5, 1.0), 12.0) << "integer input is scaled in double";
  EXPECT_DOUBLE_EQ(mu::dbc::scale<double>(std::int16_t{-2048}, 0.01, 250.0), 229.52);
  EXPECT_FLOAT_EQ(mu::dbc::scale<float>(std::uint16_t{1234}, 0.01, 0.0), 12.34f);
}

TEST(DbcScaling, FloatSignalHelpers) {
  EXPECT_FLOAT_EQ(mu::dbc::clamp_physical(1e30f, -100.0, 100.0), 100.0f);
  EXPECT_FLOAT_EQ(mu::dbc::clamp_physical(std::numeric_limits<float>::quiet_NaN(), -100.0, 100.0), -100.0f);
  EXPECT_DOUBLE_EQ(mu::dbc::clamp_physical(3.0, -100.0, 100.0), 3.0);
  EXPECT_TRUE(mu::dbc::is_finite_within(3.0, true, -100.0, 100.0));
  EXPECT_FALSE(mu::dbc::is_finite_within(300.0, true, -100.0, 100.0));
  EXPECT_TRUE(mu::dbc::is_finite_within(300.0, false, 0.0, 0.0));
  EXPECT_FALSE(mu::dbc::is_finite_within(kInf, false, 0.0, 0.0));
  EXPECT_FALSE(mu::dbc::is_finite_within(kNan, false, 0.0, 0.0));
  // The floating_point vector of docs/background.md 2.4.
  EXPECT_EQ(mu::dbc::bit_cast<std::uint32_t>(129.5f), 0x43018000u);
  EXPECT_EQ(mu::dbc::bit_cast<std::uint64_t>(-129.448), 0xC0602E5604189375u);
}

}  // namespace
