#pragma once
// SysTick as the firmware's 1 ms wake-up: its interrupt counts ticks, and the main loop sleeps (WFI)
// until the count moves. Time itself is read from the cycle timer (board/cycle_timer.hpp: TimerClock):
// a tick count is late or short whenever an interrupt is (QEMU, loaded by the host, coalesces them), and
// the scheduler must see such a gap as skipped ticks, not as slower time.

#include <cstdint>

#include "board/registers.hpp"

namespace mu::board {

class SysTickTimer final {
 public:
  static constexpr std::uint32_t kTickHz = 1000u;
  static constexpr std::uint32_t kCyclesPerTick = kSysclkHz / kTickHz;
  static_assert(kCyclesPerTick - 1u <= systick::kMaxReload, "the tick period must fit the 24-bit counter");

  // Starts the counter and its interrupt. Time 0 is the call.
  void start();
  // From SysTick_Handler only.
  void on_interrupt() { ticks_ = ticks_ + 1u; }

  std::uint32_t ticks() const { return ticks_; }

 private:
  volatile std::uint32_t ticks_ = 0;
};

// The board's one SysTick; its interrupt handler is defined with it.
SysTickTimer& system_timer();

}  // namespace mu::board
