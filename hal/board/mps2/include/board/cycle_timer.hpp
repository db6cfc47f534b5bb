#pragma once
// Execution-time measurement on the MPS2 board: CMSDK APB timer 0 free-running from its full 32-bit reload
// at SYSCLK, read as an up-counter. A 32-bit counter needs no interrupt to extend it, so a reading is one
// register load and differences are right modulo 2^32 (171 s at 25 MHz).
//
// The core's DWT cycle counter would be the usual choice, but QEMU does not model it
// (docs/background.md 7.3). Under QEMU -icount shift=0 one instruction takes 1 ns of virtual time, so one
// count of this 25 MHz timer is 40 instructions.

#include <cstdint>

#include "board/registers.hpp"
#include "hal/can_port.hpp"

namespace mu::board {

class CycleTimer final : public hal::CycleCounter {
 public:
  void start();
  std::uint32_t now() const override;
  std::uint32_t ticks_per_second() const override { return kSysclkHz; }
};

// Timer 0 of the board.
CycleTimer& cycle_timer();

// Monotonic microseconds since the timer's start, extended past the 32-bit wrap in software. It keeps the
// previous reading, so it must be read from one context only (the main loop) and at least once per wrap
// (171 s); the 1 ms tick loop does both.
class TimerClock final : public hal::Clock {
 public:
  explicit TimerClock(const CycleTimer& timer) : timer_(timer), last_count_(timer.now()) {}
  std::int64_t now_us() const override;

 private:
  const CycleTimer& timer_;
  mutable std::uint32_t last_count_;
  mutable std::uint64_t elapsed_counts_ = 0;
};

}  // namespace mu::board
