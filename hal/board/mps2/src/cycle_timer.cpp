#include "board/cycle_timer.hpp"

namespace mu::board {
namespace {

// CMSDK APB timer (CMSDK TRM DDI0479C; QEMU hw/timer/cmsdk-apb-timer.c), timer 0 of the MPS2 board.
constexpr std::uintptr_t kTimer0Base = 0x40000000u;
constexpr std::uintptr_t kCtrl = kTimer0Base + 0x00u;
constexpr std::uintptr_t kValue = kTimer0Base + 0x04u;  // counts down from the reload value
constexpr std::uintptr_t kReload = kTimer0Base + 0x08u;
constexpr std::uint32_t kEnable = 1u << 0;
constexpr std::uint32_t kFullRange = 0xFFFFFFFFu;

CycleTimer g_cycle_timer;

}  // namespace

CycleTimer& cycle_timer() { return g_cycle_timer; }

void CycleTimer::start() {
  reg(kCtrl) = 0u;
  reg(kReload) = kFullRange;
  reg(kValue) = kFullRange;
  reg(kCtrl) = kEnable;  // no interrupt: nothing needs to know when it wraps
}

std::uint32_t CycleTimer::now() const { return kFullRange - reg(kValue); }

std::int64_t TimerClock::now_us() const {
  const std::uint32_t count = timer_.now();
  elapsed_counts_ += count - last_count_;  // modulo 2^32: right across one wrap
  last_count_ = count;
  return static_cast<std::int64_t>(elapsed_counts_ / (kSysclkHz / 1'000'000u));
}

}  // namespace mu::board
