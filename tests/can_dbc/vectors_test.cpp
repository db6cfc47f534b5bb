// The byte vectors of docs/background.md 2.4 (from cantools' own test suite, re-verified there with a
// bit-loop implementation) through codecs generated at build time from tests/can_dbc/dbc/*.dbc.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "floating_point.hpp"
#include "motohawk.hpp"
#include "multiplex.hpp"
#include "padding_bit_order.hpp"
#include "signed.hpp"

namespace {

using Payload = std::array<std::uint8_t, 8>;

template <typename Message>
constexpr Payload pack_payload(const typename Message::Raw& raw) {
  Payload payload{};
  Message::pack(payload.data(), payload.size(), raw);
  return payload;
}

// std::array's operator== is not constexpr before C++20.
constexpr bool same_bytes(const Payload& a, const Payload& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) {
      return false;
    }
  }
  return true;
}

template <typename Message>
typename Message::Raw unpack_payload(const Payload& payload) {
  typename Message::Raw raw{};
  EXPECT_EQ(Message::unpack(raw, payload.data(), payload.size()), 0);
  return raw;
}

// --------------------------------------------------------------------------- motohawk.dbc
namespace motohawk = mu::dbc_test::motohawk;
using Example = motohawk::ExampleMessage;

constexpr Example::Raw example(std::uint8_t enable, std::uint8_t radius, std::int16_t temperature) {
  Example::Raw raw{};
  raw.Enable = enable;
  raw.AverageRadius = radius;
  raw.Temperature = temperature;
  return raw;
}

// Packing, encoding and decoding all work at compile time.
static_assert(same_bytes(pack_payload<Example>(example(1, 32, 55)),
                         Payload{0xC0, 0x06, 0xE0, 0, 0, 0, 0, 0}));
static_assert(Example::Temperature::encode(251.0) == 100);
static_assert(Example::Temperature::encode(234.56) == -1544);
static_assert(Example::Temperature::decode<double>(100) == 251.0);
static_assert(Example::AverageRadius::encode(3.2f) == 32);
static_assert(Example::kFrameId == 0x1F0u && !Example::kIsExtended && Example::kLength == 8u);

TEST(DbcVectors, MotohawkPacksTheCantoolsVectors) {
  EXPECT_EQ(pack_payload<Example>(example(1, 32, 55)),
            (Payload{0xC0, 0x06, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(pack_payload<Example>(example(0, 0, -2047)),
            (Payload{0x01, 0x00, 0x20, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(pack_payload<Example>(example(0, 0, -2048)),
            (Payload{0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

TEST(DbcVectors, MotohawkUnpacksTheCantoolsVectors) {
  const auto first = unpack_payload<Example>(Payload{0xC0, 0x06, 0xE0, 0, 0, 0, 0, 0});
  EXPECT_EQ(first.Enable, 1);
  EXPECT_EQ(first.AverageRadius, 32);
  EXPECT_EQ(first.Temperature, 55);
  EXPECT_EQ(unpack_payload<Example>(Payload{0x01, 0x00, 0x20, 0, 0, 0, 0, 0}).Temperature, -2047);
  EXPECT_EQ(unpack_payload<Example>(Payload{0x01, 0x00, 0x00, 0, 0, 0, 0, 0}).Temperature, -2048);
}

TEST(DbcVectors, MotohawkScalingRoundsToNearest) {
  EXPECT_EQ(Example::Temperature::encode(251.0), 100);
  EXPECT_DOUBLE_EQ(Example::Temperature::decode<double>(100), 251.0);
  EXPECT_EQ(Example::Temperature::encode(234.56), -1544);  // cantools truncates to -1543; we round
  EXPECT_DOUBLE_EQ(Example::AverageRadius::decode<double>(32), 3.2);
  EXPECT_EQ(Example::AverageRadius::encode(1.999999), 20);  // cantools --use-round gives 20 too
  EXPECT_DOUBLE_EQ(Example::Temperature::decode<double>(55), 250.55);
}

TEST(DbcVectors, MotohawkRangeChecks) {
  EXPECT_TRUE(Example::AverageRadius::is_in_range(50));
  EXPECT_FALSE(Example::AverageRadius::is_in_range(51));
  EXPECT_FALSE(Example::Temperature::is_in_range(-2049));
  EXPECT_TRUE(Example::Temperature::is_in_range(-2048));
  EXPECT_TRUE(Example::Temperature::is_in_range(2047));
  EXPECT_FALSE(Example::Temperature::is_in_range(2048));
  EXPECT_FALSE(Example::Enable::is_in_range(2));
  EXPECT_TRUE(Example::Enable::is_in_range(1));
}

TEST(DbcVectors, MotohawkEncodeSaturatesIntoThePhysicalRange) {
  EXPECT_EQ(Example::Temperature::encode(1000.0), 2047);
  EXPECT_EQ(Example::Temperature::encode(-1000.0), -2048);
  EXPECT_EQ(Example::AverageRadius::encode(6.3), 50);  // 63 fits the 6 bits but [0|5] stops at 50
  EXPECT_EQ(Example::AverageRadius::encode(-1.0), 0);
  EXPECT_EQ(static_cast<unsigned>(Example::Enable::Choice::kEnabled), 1u);
}

// --------------------------------------------------------------------------- padding_bit_order.dbc
namespace padding = mu::dbc_test::padding;

TEST(DbcVectors, PaddingBitOrderMotorola) {
  padding::MSG0::Raw raw{};
  raw.A = 0x2C9;
  raw.B = 1;
  raw.C = 0x2C9;
  raw.D = 0;
  const Payload expected{0x82, 0xC9, 0x00, 0x00, 0x02, 0xC9, 0x00, 0x00};
  EXPECT_EQ(pack_payload<padding::MSG0>(raw), expected);
  const auto back = unpack_payload<padding::MSG0>(expected);
  EXPECT_EQ(back.A, 0x2C9);
  EXPECT_EQ(back.B, 1);
  EXPECT_EQ(back.C, 0x2C9);
  EXPECT_EQ(back.D, 0);
}

TEST(DbcVectors, PaddingBitOrderIntel) {
  padding::MSG1::Raw raw{};
  raw.E = 1;
  raw.F = 0x2C9;
  raw.G = 0;
  raw.H = 0x2C9;
  const Payload expected{0x93, 0x05, 0x00, 0x00, 0x92, 0x05, 0x00, 0x00};
  EXPECT_EQ(pack_payload<padding::MSG1>(raw), expected);
  const auto back = unpack_payload<padding::MSG1>(expected);
  EXPECT_EQ(back.E, 1);
  EXPECT_EQ(back.F, 0x2C9);
  EXPECT_EQ(back.G, 0);
  EXPECT_EQ(back.H, 0x2C9);
}

TEST(DbcVectors, PaddingBitOrderNibbles) {
  padding::MSG2::Raw raw{};
  raw.I = 1;
  raw.J = 2;
  raw.K = 3;
  const Payload expected{0x21, 0x03, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(pack_payload<padding::MSG2>(raw), expected);
  const auto back = unpack_payload<padding::MSG2>(expected);
  EXPECT_EQ(back.I, 1);
  EXPECT_EQ(back.J, 2);
  EXPECT_EQ(back.K, 3);
}

constexpr padding::MSG3::Raw msg3(std::uint64_t value) {
  padding::MSG3::Raw raw{};
  raw.L = value;
  return raw;
}
static_assert(same_bytes(pack_payload<padding::MSG3>(msg3(0x0123456789ABCDEFu)),
                         Payload{0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF}));

TEST(DbcVectors, PaddingBitOrder64BitSignals) {
  const Payload motorola{0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF};
  const Payload intel{0xEF, 0xCD, 0xAB, 0x89, 0x67, 0x45, 0x23, 0x01};
  EXPECT_EQ(pack_payload<padding::MSG3>(msg3(0x0123456789ABCDEFu)), motorola);
  padding::MSG4::Raw raw4{};
  raw4.M = 0x0123456789ABCDEFu;
  EXPECT_EQ(pack_payload<padding::MSG4>(raw4), intel);
  EXPECT_EQ(unpack_payload<padding::MSG3>(motorola).L, 0x0123456789ABCDEFu);
  EXPECT_EQ(unpack_payload<padding::MSG4>(intel).M, 0x0123456789ABCDEFu);
}

// --------------------------------------------------------------------------- signed.dbc
namespace sv = mu::dbc_test::signed_vectors;

constexpr sv::Message378910::Raw mixed_signed() {
  sv::Message378910::Raw raw{};
  raw.s7 = -40;
  raw.s8big = 0x5A;
  raw.s9 = 0xA5;
  raw.s8 = -43;
  raw.s3big = -4;
  raw.s3 = 1;
  raw.s10big = -253;
  raw.s7big = -9;
  return raw;
}
static_assert(same_bytes(pack_payload<sv::Message378910>(mixed_signed()),
                         Payload{0xB0, 0xB4, 0x4A, 0x55, 0x87, 0x01, 0x81, 0xF7}));

TEST(DbcVectors, SignedMixedByteOrders) {
  const Payload expected{0xB0, 0xB4, 0x4A, 0x55, 0x87, 0x01, 0x81, 0xF7};
  EXPECT_EQ(pack_payload<sv::Message378910>(mixed_signed()), expected);
  const auto back = unpack_payload<sv::Message378910>(expected);
  EXPECT_EQ(back.s7, -40);
  EXPECT_EQ(back.s8big, 0x5A);
  EXPECT_EQ(back.s9, 0xA5);
  EXPECT_EQ(back.s8, -43);
  EXPECT_EQ(back.s3big, -4);
  EXPECT_EQ(back.s3, 1);
  EXPECT_EQ(back.s10big, -253);
  EXPECT_EQ(back.s7big, -9);
}

template <typename Message, typename Field>
void expect_minus_five(Field Message::Raw::*field, const Payload& expected) {
  typename Message::Raw raw{};
  raw.*field = -5;
  EXPECT_EQ(pack_payload<Message>(raw), expected) << Message::kName;
  EXPECT_EQ(unpack_payload<Message>(expected).*field, -5) << Message::kName;
}

TEST(DbcVectors, SignedWideIntel) {
  expect_minus_five<sv::Message32>(&sv::Message32::Raw::s32, Payload{0xFB, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0});
  expect_minus_five<sv::Message33>(&sv::Message33::Raw::s33, Payload{0xFB, 0xFF, 0xFF, 0xFF, 0x01, 0, 0, 0});
  expect_minus_five<sv::Message64>(&sv::Message64::Raw::s64,
                                   Payload{0xFB, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF});
}

TEST(DbcVectors, SignedWideMotorola) {
  expect_minus_five<sv::Message32big>(&sv::Message32big::Raw::s32big,
                                      Payload{0xFF, 0xFF, 0xFF, 0xFB, 0, 0, 0, 0});
  expect_minus_five<sv::Message33big>(&sv::Message33big::Raw::s33big,
                                      Payload{0xFF, 0xFF, 0xFF, 0xFD, 0x80, 0, 0, 0});
  expect_minus_five<sv::Message64big>(&sv::Message64big::Raw::s64big,
                                      Payload{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFB});
}

// --------------------------------------------------------------------------- multiplex.dbc
using Mux = mu::dbc_test::multiplex::Message1;
static_assert(Mux::kFrameId == 0x123456u && Mux::kIsExtended);
static_assert(Mux::Multiplexor::kMuxValue == -2 && Mux::BIT_L::kMuxValue == 8 && Mux::BIT_A::kMuxValue == 24);

Mux::Raw all_mux_bits_set(std::uint8_t selector) {
  Mux::Raw raw{};
  Mux::for_each_signal(raw, [](auto, auto& field) { field = 1; });
  raw.Multiplexor = selector;
  return raw;
}

TEST(DbcVectors, MultiplexPacksOnlySelectedSignals) {
  EXPECT_EQ(pack_payload<Mux>(all_mux_bits_set(8)),
            (Payload{0x20, 0x00, 0x8C, 0x01, 0x00, 0x00, 0x00, 0x00}));
  // SG_MUL_VAL_ adds switch value 24 to BIT_J, BIT_C, BIT_G and BIT_L: all 11 bits are sent.
  EXPECT_EQ(pack_payload<Mux>(all_mux_bits_set(24)),
            (Payload{0x60, 0x00, 0x8C, 0x35, 0xC3, 0x00, 0x00, 0x00}));
  EXPECT_EQ(pack_payload<Mux>(all_mux_bits_set(16)),
            (Payload{0x40, 0x00, 0x8C, 0x01, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(pack_payload<Mux>(all_mux_bits_set(5)),
            (Payload{0x14, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

TEST(DbcVectors, MultiplexUnpackLeavesUnselectedSignalsUntouched) {
  Mux::Raw raw{};
  Mux::for_each_signal(raw, [](auto, auto& field) { field = 7; });  // no real bit holds 7
  ASSERT_EQ(Mux::unpack(raw, Payload{0x20, 0x00, 0x8C, 0x01, 0, 0, 0, 0}.data(), 8), 0);
  EXPECT_EQ(raw.Multiplexor, 8);
  EXPECT_EQ(raw.BIT_C, 1);
  EXPECT_EQ(raw.BIT_G, 1);
  EXPECT_EQ(raw.BIT_J, 1);
  EXPECT_EQ(raw.BIT_L, 1);
  EXPECT_EQ(raw.BIT_A, 7);
  EXPECT_EQ(raw.BIT_F, 7);
  const auto all = unpack_payload<Mux>(Payload{0x60, 0x00, 0x8C, 0x35, 0xC3, 0, 0, 0});
  Mux::for_each_signal(all, [](auto signal, const auto& field) {
    if (decltype(signal)::kMuxValue != -2) {
      EXPECT_EQ(field, 1) << decltype(signal)::kName;
    }
  });
}

// --------------------------------------------------------------------------- floating_point.dbc
namespace floating = mu::dbc_test::floating;
static_assert(floating::Message1::Signal1::kIsFloat && floating::Message1::Signal1::kBitLength == 64u);
#if defined(MU_DBC_HAS_BUILTIN_BIT_CAST)
static_assert(floating::Message2::Signal1::decode<float>(floating::Message2::Signal1::encode(129.5f)) ==
              129.5f);
#endif

TEST(DbcVectors, FloatingPointDouble) {
  floating::Message1::Raw raw{};
  raw.Signal1 = floating::Message1::Signal1::encode(-129.448);
  const Payload expected{0x75, 0x93, 0x18, 0x04, 0x56, 0x2E, 0x60, 0xC0};
  EXPECT_EQ(pack_payload<floating::Message1>(raw), expected);
  EXPECT_EQ(floating::Message1::Signal1::decode<double>(unpack_payload<floating::Message1>(expected).Signal1),
            -129.448);
}

TEST(DbcVectors, FloatingPointSingle) {
  floating::Message2::Raw raw{};
  raw.Signal1 = floating::Message2::Signal1::encode(129.5f);
  raw.Signal2 = floating::Message2::Signal2::encode(1234500.5f);
  const Payload expected{0x00, 0x80, 0x01, 0x43, 0x24, 0xB2, 0x96, 0x49};
  EXPECT_EQ(pack_payload<floating::Message2>(raw), expected);
  const auto back = unpack_payload<floating::Message2>(expected);
  EXPECT_EQ(floating::Message2::Signal1::decode<float>(back.Signal1), 129.5f);
  EXPECT_EQ(floating::Message2::Signal2::decode<float>(back.Signal2), 1234500.5f);
}

// --------------------------------------------------------------------------- size contract
TEST(DbcVectors, PackAndUnpackRefuseShortBuffers) {
  std::array<std::uint8_t, 8> buffer{};
  Example::Raw raw{};
  EXPECT_EQ(Example::pack(buffer.data(), 7, raw), -1);
  EXPECT_EQ(Example::unpack(raw, buffer.data(), 7), -1);
  EXPECT_EQ(Example::pack(buffer.data(), 8, raw), 8);
  std::array<std::uint8_t, 12> longer{};
  longer.fill(0xEE);
  EXPECT_EQ(Example::pack(longer.data(), longer.size(), example(1, 32, 55)), 8);
  EXPECT_EQ(longer[8], 0xEE) << "pack writes exactly kLength bytes";
}

}  // namespace
