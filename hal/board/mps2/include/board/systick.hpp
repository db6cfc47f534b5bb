#pragma once
// The firmware's time base: SysTick interrupts every millisecond and counts ticks; the clock reads the
// count. Millisecond resolution is what the scheduler and the reception deadlines work in. The 32-bit tick
// count wraps after 49.7 days of uptime, far beyond an ignition cycle.
//
// The clock does not interpolate with the down-counter: on QEMU the counter reloads before its interrupt
// is taken, so counter and tick count can disagree by a whole period, and a clock must never step back.
// Execution time is measured by the free-running timer (board/cycle_timer.hpp) instead.

#include <cstdint>

#include "board/registers.hpp"
#include "hal/can_port.hpp"

namespace mu::board {

class SysTickTimer final : public hal::Clock {
 public:
  static constexpr std::uint32_t kTickHz = 1000u;
  static constexpr std::uint32_t kCyclesPerTick = kSysclkHz / kTickHz;
  static_assert(kCyclesPerTick - 1u <= systick::kMaxReload, "the tick period must fit the 24-bit counter");

  // Starts the counter and its interrupt. Time 0 is the call.
  void start();
  // From SysTick_Handler only.
  void on_interrupt() { ticks_ = ticks_ + 1u; }

  std::uint32_t ticks() const { return ticks_; }
  std::int64_t now_us() const override { return static_cast<std::int64_t>(ticks_) * (1'000'000 / kTickHz); }

 private:
  volatile std::uint32_t ticks_ = 0;
};

// The board's one SysTick; its interrupt handler is defined with it.
SysTickTimer& system_timer();

}  // namespace mu::board
