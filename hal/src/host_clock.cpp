#include "hal/host_clock.hpp"

#include <time.h>

namespace mu::hal {
namespace {

std::int64_t read_ns(clockid_t clock) {
  timespec now{};
  // Cannot fail for these clocks on Linux; a zeroed time would only ever be seen as a frozen clock.
  static_cast<void>(clock_gettime(clock, &now));
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + static_cast<std::int64_t>(now.tv_nsec);
}

}  // namespace

std::int64_t HostClock::now_us() const { return read_ns(CLOCK_MONOTONIC) / 1000; }

std::uint32_t HostCycleCounter::now() const {
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(read_ns(CLOCK_MONOTONIC_RAW)) & 0xFFFFFFFFU);
}

}  // namespace mu::hal
