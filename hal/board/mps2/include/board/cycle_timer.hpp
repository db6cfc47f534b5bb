#pragma once
// Execution-time measurement on the MPS2 board: CMSDK APB timer 0 free-running from its full 32-bit reload
// at SYSCLK, read as an up-counter. A 32-bit counter needs no interrupt to extend it, so a reading is one
// register load and differences are right modulo 2^32 (171 s at 25 MHz).
//
// The core's DWT cycle counter would be the usual choice, but QEMU does not model it (ecosystem.md 7.5).
// Under QEMU -icount shift=0 one instruction takes 1 ns of virtual time, so one count of this 25 MHz
// timer is 40 instructions.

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

}  // namespace mu::board
