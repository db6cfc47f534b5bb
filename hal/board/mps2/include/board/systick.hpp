#pragma once
// SysTick as the firmware's 1 ms wake-up: the main loop sleeps (WFI) and its interrupt wakes the core.
// It does not keep time: time is read from the cycle timer (board/cycle_timer.hpp: TimerClock). A tick
// interrupt is late or lost whenever interrupts are (QEMU, loaded by the host, coalesces them), and the
// scheduler must see such a gap as skipped ticks, not as slower time. The handler is start-up's empty
// default: waking the core is all it has to do.

#include <cstdint>

#include "board/registers.hpp"

namespace mu::board {

inline constexpr std::uint32_t kSysTickHz = 1000u;
inline constexpr std::uint32_t kCyclesPerSysTick = kSysclkHz / kSysTickHz;
static_assert(kCyclesPerSysTick - 1u <= systick::kMaxReload, "the tick period must fit the 24-bit counter");

// Starts the counter and its interrupt at kSysTickHz.
void start_systick_wakeup();

}  // namespace mu::board
