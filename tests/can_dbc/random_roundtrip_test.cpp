// Round trips through the codec generated from a random DBC (gen_random_dbc.py, fixed seed):
// random raw values packed by the codec must equal the bit-by-bit oracle placed by the script's
// own layout table, unpack must return them, and multiplexed signals must follow the switch.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <iterator>
#include <random>
#include <type_traits>

#include "bit_oracle.hpp"
#include "random_dbc.hpp"

namespace {

struct RandomSignalLayout {
  const char* name;
  unsigned start_bit;
  unsigned bit_length;
  bool motorola;
  bool is_signed;
  bool is_float;
  int mux;  // -1 plain, -2 switch, k when selected by switch value k
};

struct RandomMessageLayout {
  const char* name;
  std::uint32_t frame_id;
  bool extended;
  std::size_t length;
  std::size_t signal_count;
  const RandomSignalLayout* signals;
};

#include "random_layout.inc"

constexpr std::uint64_t kSeed = 0x726F756E64747269u;
constexpr int kTrialsPerMessage = 300;
constexpr std::size_t kGuard = 8;
constexpr std::uint8_t kGuardByte = 0xA5;

const RandomMessageLayout* find_layout(const char* name) {
  for (const auto& layout : kRandomMessages) {
    if (std::strcmp(layout.name, name) == 0) {
      return &layout;
    }
  }
  return nullptr;
}

mu::dbc_test::SignalPlacement placement_of(const RandomSignalLayout& signal) {
  return {signal.start_bit, signal.bit_length, signal.motorola};
}

bool is_sent(const RandomSignalLayout& signal, std::uint64_t switch_value) {
  return signal.mux < 0 || static_cast<std::uint64_t>(signal.mux) == switch_value;
}

// Picks the switch value: mostly one the layout uses, sometimes any value of its width.
std::uint64_t choose_switch_value(const RandomMessageLayout& layout, std::mt19937_64& rng) {
  std::uint64_t width_mask = 0;
  std::uint64_t used[16]{};
  std::size_t used_count = 0;
  for (std::size_t i = 0; i < layout.signal_count; ++i) {
    const auto& signal = layout.signals[i];
    if (signal.mux == -2) {
      width_mask = mu::dbc_test::low_bits(~0ull, signal.bit_length);
    } else if (signal.mux >= 0 && used_count < 16) {
      used[used_count++] = static_cast<std::uint64_t>(signal.mux);
    }
  }
  if (used_count > 0 && rng() % 4u != 0u) {
    return used[rng() % used_count];
  }
  return rng() & width_mask;
}

template <typename Message>
void check_metadata(const RandomMessageLayout& layout) {
  EXPECT_EQ(Message::kFrameId, layout.frame_id) << layout.name;
  EXPECT_EQ(Message::kIsExtended, layout.extended) << layout.name;
  EXPECT_EQ(Message::kLength, layout.length) << layout.name;
  std::size_t index = 0;
  typename Message::Raw raw{};
  Message::for_each_signal(raw, [&](auto signal, auto&) {
    using Signal = decltype(signal);
    ASSERT_LT(index, layout.signal_count) << layout.name;
    const auto& expected = layout.signals[index++];
    EXPECT_STREQ(Signal::kName, expected.name);
    EXPECT_EQ(Signal::kStartBit, expected.start_bit) << expected.name;
    EXPECT_EQ(Signal::kBitLength, expected.bit_length) << expected.name;
    EXPECT_EQ(Signal::kByteOrder == mu::dbc::ByteOrder::kMotorola, expected.motorola) << expected.name;
    EXPECT_EQ(Signal::kIsSigned && !Signal::kIsFloat, expected.is_signed) << expected.name;
    EXPECT_EQ(Signal::kIsFloat, expected.is_float) << expected.name;
    EXPECT_EQ(Signal::kMuxValue, expected.mux) << expected.name;
  });
  EXPECT_EQ(index, layout.signal_count) << layout.name;
}

template <typename Field>
Field to_field(std::uint64_t bits, unsigned bit_length) {
  if constexpr (std::is_signed_v<Field>) {
    return static_cast<Field>(mu::dbc_test::oracle_sign_extend(bits, bit_length));
  } else {
    return static_cast<Field>(bits);
  }
}

template <typename Message>
void check_round_trips(const RandomMessageLayout& layout, std::mt19937_64& rng) {
  for (int trial = 0; trial < kTrialsPerMessage; ++trial) {
    const std::uint64_t switch_value = choose_switch_value(layout, rng);
    std::array<std::uint64_t, 64> values{};
    typename Message::Raw raw{};
    std::size_t index = 0;
    Message::for_each_signal(raw, [&](auto, auto& field) {
      const auto& signal = layout.signals[index];
      const std::uint64_t bits =
          signal.mux == -2 ? switch_value : mu::dbc_test::low_bits(rng(), signal.bit_length);
      values[index++] = bits;
      field = to_field<std::remove_reference_t<decltype(field)>>(bits, signal.bit_length);
    });

    std::array<std::uint8_t, 64 + kGuard> expected{};
    expected.fill(kGuardByte);
    std::fill(expected.begin(), expected.begin() + static_cast<std::ptrdiff_t>(layout.length),
              std::uint8_t{0});
    for (std::size_t i = 0; i < layout.signal_count; ++i) {
      if (is_sent(layout.signals[i], switch_value)) {
        mu::dbc_test::oracle_insert(expected.data(), placement_of(layout.signals[i]), values[i]);
      }
    }
    std::array<std::uint8_t, 64 + kGuard> packed{};
    packed.fill(kGuardByte);
    ASSERT_EQ(Message::pack(packed.data(), layout.length, raw), static_cast<int>(layout.length));
    ASSERT_EQ(packed, expected) << layout.name << " trial " << trial;

    typename Message::Raw back{};
    Message::for_each_signal(
        back, [](auto, auto& field) { field = static_cast<std::remove_reference_t<decltype(field)>>(0x5A); });
    ASSERT_EQ(Message::unpack(back, expected.data(), layout.length), 0);
    index = 0;
    Message::for_each_signal(back, [&](auto signal, const auto& field) {
      using Field = std::remove_cv_t<std::remove_reference_t<decltype(field)>>;
      const auto& expected_signal = layout.signals[index];
      const Field want = is_sent(expected_signal, switch_value)
                             ? to_field<Field>(values[index], expected_signal.bit_length)
                             : static_cast<Field>(0x5A);  // untouched by unpack
      EXPECT_EQ(field, want) << decltype(signal)::kName << " trial " << trial;
      ++index;
    });
    if (layout.length > 0) {
      EXPECT_EQ(Message::pack(packed.data(), layout.length - 1, raw), -1);
      EXPECT_EQ(Message::unpack(back, expected.data(), layout.length - 1), -1);
    }
  }
}

TEST(DbcRandomDbc, GeneratedCodecMatchesTheOracle) {
  std::cout << "[ seed     ] 0x" << std::hex << kSeed << std::dec << ", " << kTrialsPerMessage
            << " round trips per message\n";
  std::mt19937_64 rng(kSeed);
  std::size_t messages = 0;
  std::size_t signals = 0;
  mu::dbc_test::random::for_each_message([&](auto message) {
    using Message = decltype(message);
    const RandomMessageLayout* layout = find_layout(Message::kName);
    ASSERT_NE(layout, nullptr) << Message::kName;
    ++messages;
    signals += layout->signal_count;
    check_metadata<Message>(*layout);
    check_round_trips<Message>(*layout, rng);
  });
  EXPECT_EQ(messages, std::size(kRandomMessages));
  EXPECT_GT(signals, 300u);
}

}  // namespace
