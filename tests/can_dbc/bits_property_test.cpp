// Property test of mu::dbc::insert_bits / extract_bits / sign_extend against the bit-by-bit
// oracle in bit_oracle.hpp (the strategy of dbcppp's DecodingTest, docs/background.md 2.3): random
// placements in payloads of 1..64 bytes, both byte orders, every length 1..64.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <iostream>
#include <random>

#include "bit_oracle.hpp"
#include "can_dbc/bits.hpp"

namespace {

using mu::dbc::ByteOrder;
using mu::dbc_test::SignalPlacement;

constexpr std::uint64_t kSeed = 0x6D755F6462635F31u;  // fixed: failures reproduce
constexpr int kSignals = 200000;
constexpr std::size_t kGuardBytes = 8;  // beyond the payload; must never change

struct Case {
  SignalPlacement placement;
  std::size_t payload_size;
};

// Draws start bits until the oracle's own walk stays inside the payload, so the test never relies
// on the closed-form network numbering that the implementation uses.
Case random_case(std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> size_dist(1, 64);
  std::uniform_int_distribution<unsigned> order_dist(0, 1);
  while (true) {
    const std::size_t size = size_dist(rng);
    const unsigned max_length = static_cast<unsigned>(size * 8u < 64u ? size * 8u : 64u);
    const unsigned length = std::uniform_int_distribution<unsigned>(1, max_length)(rng);
    const unsigned start =
        std::uniform_int_distribution<unsigned>(0, static_cast<unsigned>(size * 8u - 1u))(rng);
    const SignalPlacement placement{start, length, order_dist(rng) == 1u};
    const auto bits = mu::dbc_test::bits_msb_first(placement);
    bool inside = true;
    for (unsigned i = 0; i < length; ++i) {
      inside = inside && bits[i] < size * 8u;
    }
    if (!inside) {
      continue;
    }
    return Case{placement, size};
  }
}

ByteOrder order_of(const SignalPlacement& placement) {
  return placement.motorola ? ByteOrder::kMotorola : ByteOrder::kIntel;
}

void fill_random(std::array<std::uint8_t, 64 + kGuardBytes>& bytes, std::mt19937_64& rng) {
  for (auto& byte : bytes) {
    byte = static_cast<std::uint8_t>(rng());
  }
}

TEST(DbcBits, InsertAndExtractAgreeWithBitByBitOracle) {
  std::cout << "[ seed     ] 0x" << std::hex << kSeed << std::dec << ", " << kSignals << " signals\n";
  std::mt19937_64 rng(kSeed);
  std::array<unsigned, 65> lengths_seen{};
  int motorola_seen = 0;
  for (int n = 0; n < kSignals; ++n) {
    const Case test_case = random_case(rng);
    const SignalPlacement& p = test_case.placement;
    ++lengths_seen[p.bit_length];
    motorola_seen += p.motorola ? 1 : 0;
    std::array<std::uint8_t, 64 + kGuardBytes> actual{};
    fill_random(actual, rng);
    auto expected = actual;
    const std::uint64_t raw = rng();  // all 64 bits random: insert must ignore those above the length

    mu::dbc::insert_bits(actual.data(), p.start_bit, p.bit_length, order_of(p), raw);
    mu::dbc_test::oracle_insert(expected.data(), p, mu::dbc_test::low_bits(raw, p.bit_length));
    ASSERT_EQ(actual, expected) << "insert #" << n << " start " << p.start_bit << " length " << p.bit_length
                                << (p.motorola ? " Motorola" : " Intel") << " payload "
                                << test_case.payload_size;

    fill_random(actual, rng);
    const std::uint64_t extracted =
        mu::dbc::extract_bits(actual.data(), p.start_bit, p.bit_length, order_of(p));
    ASSERT_EQ(extracted, mu::dbc_test::oracle_extract(actual.data(), p))
        << "extract #" << n << " start " << p.start_bit << " length " << p.bit_length
        << (p.motorola ? " Motorola" : " Intel");
    ASSERT_EQ(mu::dbc::sign_extend(extracted, p.bit_length),
              mu::dbc_test::oracle_sign_extend(extracted, p.bit_length))
        << "sign_extend length " << p.bit_length;
  }
  for (unsigned length = 1; length <= 64; ++length) {
    EXPECT_GT(lengths_seen[length], 100u) << "length " << length << " hardly drawn";
  }
  EXPECT_GT(motorola_seen, kSignals / 3);
}

TEST(DbcBits, SignExtendEdges) {
  EXPECT_EQ(mu::dbc::sign_extend(0x1u, 1), -1);
  EXPECT_EQ(mu::dbc::sign_extend(0x0u, 1), 0);
  EXPECT_EQ(mu::dbc::sign_extend(0x800u, 12), -2048);
  EXPECT_EQ(mu::dbc::sign_extend(0x7FFu, 12), 2047);
  EXPECT_EQ(mu::dbc::sign_extend(0xFFFFF800u, 12), -2048) << "bits above the length are ignored";
  EXPECT_EQ(mu::dbc::sign_extend(0x8000000000000000u, 64), INT64_MIN);
  EXPECT_EQ(mu::dbc::sign_extend(0xFFFFFFFFFFFFFFFFu, 64), -1);
  EXPECT_EQ(mu::dbc::sign_extend(0x7FFFFFFFFFFFFFFFu, 64), INT64_MAX);
}

TEST(DbcBits, OutOfContractLengthsDoNothing) {
  std::array<std::uint8_t, 16> bytes{};
  bytes.fill(0x5A);
  mu::dbc::insert_bits(bytes.data(), 0, 0, ByteOrder::kIntel, ~0ull);
  mu::dbc::insert_bits(bytes.data(), 0, 65, ByteOrder::kMotorola, ~0ull);
  for (auto byte : bytes) {
    EXPECT_EQ(byte, 0x5A);
  }
  EXPECT_EQ(mu::dbc::extract_bits(bytes.data(), 0, 0, ByteOrder::kIntel), 0u);
  EXPECT_EQ(mu::dbc::extract_bits(bytes.data(), 0, 65, ByteOrder::kIntel), 0u);
  EXPECT_EQ(mu::dbc::sign_extend(1u, 0), 0);
}

// The primitive works at compile time (motohawk vector of docs/background.md 2.4: Temperature 0|12@0- = 55).
constexpr std::array<std::uint8_t, 8> motohawk_temperature() {
  std::array<std::uint8_t, 8> bytes{};
  mu::dbc::insert_bits(bytes.data(), 0, 12, ByteOrder::kMotorola, 55u);
  mu::dbc::insert_bits(bytes.data(), 6, 6, ByteOrder::kMotorola, 32u);
  mu::dbc::insert_bits(bytes.data(), 7, 1, ByteOrder::kMotorola, 1u);
  return bytes;
}
static_assert(motohawk_temperature()[0] == 0xC0 && motohawk_temperature()[1] == 0x06 &&
              motohawk_temperature()[2] == 0xE0);
static_assert(mu::dbc::extract_bits(motohawk_temperature().data(), 0, 12, ByteOrder::kMotorola) == 55u);
static_assert(mu::dbc::sign_extend(0xFFBu, 12) == -5);

}  // namespace
