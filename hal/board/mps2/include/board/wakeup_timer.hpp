#pragma once
// The main loop's absolute sleep on the MPS2 board, the target's clock_nanosleep(TIMER_ABSTIME):
// sleep_until() sleeps (WFI) until the timer clock reaches a deadline and is woken at that deadline by a
// one-shot interrupt of CMSDK APB timer 1 (0x40001000, IRQ 9). Other interrupts (the UART's) are taken
// while it sleeps; they only make it look at the clock and go back to sleep.
//
// Why not a periodic SysTick as the wake-up: its interrupts keep the phase they had when it was started,
// which has nothing to do with the release grid. A loop woken by it runs each tick that phase (anything up
// to a whole period) after its release, except when a UART byte happens to wake it earlier; the ticks'
// times then flip between about 0 and that phase, and once the phase is past half a tick the scheduler's
// nearest-grid-point rounding reads the SysTick-woken ticks as the next tick: one tick is skipped, the next
// repeated, and the output frames released on the skipped ticks never go out. Waking at the deadline
// itself makes a tick's lateness the interrupt latency, the same on every tick.

#include <cstdint>

#include "board/cycle_timer.hpp"

namespace mu::board {

// Stops timer 1 and enables its interrupt in the NVIC. Once, before the first sleep_until().
void start_wakeup_timer();

// Returns once `clock` reads `deadline_us` or later; at once if it already does. From the main loop only
// (TimerClock is read from one context), with interrupts enabled.
void sleep_until(const TimerClock& clock, std::int64_t deadline_us);

}  // namespace mu::board
