#pragma once
// Bit-by-bit reference for DBC signal placement, independent of mu::dbc::insert_bits/extract_bits:
// it walks the signal one bit at a time, Motorola by the sawtooth rule of dbcppp's easy_decode
// (docs/background.md 2.2: from bit 0 of a byte jump to bit 7 of the next, else go one bit down).

#include <array>
#include <cstdint>

namespace mu::dbc_test {

struct SignalPlacement {
  unsigned start_bit;
  unsigned bit_length;  // 1..64
  bool motorola;
};

// DBC bit numbers of the signal's bits, most significant first.
inline std::array<unsigned, 64> bits_msb_first(const SignalPlacement& signal) {
  std::array<unsigned, 64> bits{};
  unsigned position = signal.start_bit;
  for (unsigned i = 0; i < signal.bit_length; ++i) {
    if (signal.motorola) {
      bits[i] = position;
      position = (position % 8u == 0u) ? position + 15u : position - 1u;
    } else {
      bits[i] = signal.start_bit + (signal.bit_length - 1u - i);
    }
  }
  return bits;
}

inline unsigned highest_byte(const SignalPlacement& signal) {
  const auto bits = bits_msb_first(signal);
  unsigned highest = 0;
  for (unsigned i = 0; i < signal.bit_length; ++i) {
    highest = bits[i] / 8u > highest ? bits[i] / 8u : highest;
  }
  return highest;
}

inline bool read_bit(const std::uint8_t* data, unsigned bit) {
  return ((static_cast<unsigned>(data[bit / 8u]) >> (bit % 8u)) & 1u) != 0u;
}

inline void write_bit(std::uint8_t* data, unsigned bit, bool value) {
  const auto mask = static_cast<std::uint8_t>(1u << (bit % 8u));
  data[bit / 8u] = static_cast<std::uint8_t>(value ? (data[bit / 8u] | mask) : (data[bit / 8u] & ~mask));
}

inline void oracle_insert(std::uint8_t* data, const SignalPlacement& signal, std::uint64_t raw) {
  const auto bits = bits_msb_first(signal);
  for (unsigned i = 0; i < signal.bit_length; ++i) {
    const unsigned significance = signal.bit_length - 1u - i;
    write_bit(data, bits[i], ((raw >> significance) & 1u) != 0u);
  }
}

inline std::uint64_t oracle_extract(const std::uint8_t* data, const SignalPlacement& signal) {
  const auto bits = bits_msb_first(signal);
  std::uint64_t value = 0;
  for (unsigned i = 0; i < signal.bit_length; ++i) {
    value = (value << 1u) | (read_bit(data, bits[i]) ? 1u : 0u);
  }
  return value;
}

inline std::uint64_t low_bits(std::uint64_t raw, unsigned bit_length) {
  return bit_length >= 64u ? raw : raw & ((std::uint64_t{1} << bit_length) - 1u);
}

// Two's complement by definition: value = sum of bits * 2^i, with the top bit weighing -2^(n-1).
inline std::int64_t oracle_sign_extend(std::uint64_t raw, unsigned bit_length) {
  std::int64_t value = 0;
  for (unsigned i = 0; i + 1u < bit_length; ++i) {
    if (((raw >> i) & 1u) != 0u) {
      value += static_cast<std::int64_t>(std::uint64_t{1} << i);
    }
  }
  if (((raw >> (bit_length - 1u)) & 1u) != 0u) {
    value +=
        bit_length == 64u ? INT64_MIN : -static_cast<std::int64_t>(std::uint64_t{1} << (bit_length - 1u));
  }
  return value;
}

}  // namespace mu::dbc_test
