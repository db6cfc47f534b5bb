#pragma once
// Host time sources for the live ECU on SocketCAN (Linux, POSIX clocks).

#include <cstdint>

#include "hal/can_port.hpp"

namespace mu::hal {

// CLOCK_MONOTONIC in microseconds: the clock the live scheduler ticks on and the SocketCAN port stamps
// received frames on. It does not jump with NTP or settimeofday.
class HostClock final : public Clock {
 public:
  std::int64_t now_us() const override;
};

// CLOCK_MONOTONIC_RAW in nanoseconds, truncated to 32 bits: differences are exact for intervals up to
// 4.29 s, far above any task's execution time. RAW is not slewed by NTP, so it measures CPU time spans.
class HostCycleCounter final : public CycleCounter {
 public:
  std::uint32_t now() const override;
  std::uint32_t ticks_per_second() const override { return 1000000000U; }
};

}  // namespace mu::hal
