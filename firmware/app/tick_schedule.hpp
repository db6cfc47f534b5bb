#pragma once
// The tick period, and the release times of a real-time 1 ms tick (host CLOCK_MONOTONIC, target timer).
//
// Ticks are released on a fixed grid (start + k * period) with absolute sleeps, so the period does not
// drift with the loop's own execution time. A loop that wakes late runs one tick at once, on the latest
// grid point already passed, and drops the grid points before it: the ECU's scheduler sees the gap (and
// counts it as skipped ticks) instead of a burst of back-to-back ticks that would all read the same
// inputs and flood the bus with catch-up frames.

#include <cstdint>

#include "app/ecu.hpp"

namespace mu::fw {

// The ECU's tick (fw::Ecu::tick once per millisecond) and the status line's period, live and in replay.
inline constexpr std::int64_t kTickUs = Ecu::kTickPeriodUs;
inline constexpr std::int64_t kStatusPeriodUs = 1000000;

struct Release {
  std::int64_t at_us;     // when the next tick runs
  std::uint32_t dropped;  // grid points passed over since `previous_us`
};

// The release after the one at `previous_us`, seen at `now_us`.
constexpr Release next_release(std::int64_t previous_us, std::int64_t now_us, std::int64_t period_us) {
  const std::int64_t next_us = previous_us + period_us;
  if (now_us < next_us + period_us) {
    return Release{next_us, 0U};
  }
  const std::int64_t passed = (now_us - next_us) / period_us;
  return Release{next_us + passed * period_us, static_cast<std::uint32_t>(passed)};
}

}  // namespace mu::fw
