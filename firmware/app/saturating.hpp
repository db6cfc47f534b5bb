#pragma once
// Counters that stop at their maximum instead of wrapping: a wrapped fault counter would report a healthy
// ECU after 2^32 faults.

#include <cstdint>
#include <limits>

namespace mu::fw {

template <typename Counter>
constexpr void saturating_add(Counter& counter, std::uint64_t amount) {
  constexpr std::uint64_t kMax = std::numeric_limits<Counter>::max();
  const std::uint64_t sum = static_cast<std::uint64_t>(counter) + amount;
  counter = static_cast<Counter>(sum > kMax || sum < amount ? kMax : sum);
}

template <typename Counter>
constexpr void saturating_increment(Counter& counter) {
  saturating_add(counter, 1u);
}

}  // namespace mu::fw
