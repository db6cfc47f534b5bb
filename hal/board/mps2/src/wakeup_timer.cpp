#include "board/wakeup_timer.hpp"

#include "board/registers.hpp"

namespace mu::board {
namespace {

// CMSDK APB timer (CMSDK TRM DDI0479C; QEMU hw/timer/cmsdk-apb-timer.c), timer 1 of the MPS2 board: it
// counts down at SYSCLK, the same clock as timer 0 (TimerClock), and interrupts when it reaches zero.
constexpr std::uintptr_t kTimer1Base = 0x40001000u;
constexpr std::uintptr_t kCtrl = kTimer1Base + 0x00u;
constexpr std::uintptr_t kValue = kTimer1Base + 0x04u;
constexpr std::uintptr_t kReload = kTimer1Base + 0x08u;
constexpr std::uintptr_t kIntClear = kTimer1Base + 0x0Cu;
constexpr std::uint32_t kEnable = 1u << 0;
constexpr std::uint32_t kInterruptEnable = 1u << 3;
constexpr unsigned kTimer1Irq = 9u;

constexpr std::uint32_t kCountsPerUs = kSysclkHz / 1'000'000u;

void stop() { reg(kCtrl) = 0u; }
bool running() { return (reg(kCtrl) & kEnable) != 0u; }

// One interrupt `counts` SYSCLK periods from now (>= 1: a zero count would never fire). The timer would
// reload and fire again on its period; the interrupt handler stops it first, which makes it one-shot.
void arm(std::uint32_t counts) {
  stop();
  reg(kReload) = counts;
  reg(kValue) = counts;
  reg(kCtrl) = kEnable | kInterruptEnable;
}

// The counts to wait for a deadline `remaining_us` ahead (> 0). TimerClock truncates counts to whole
// microseconds, so a whole number of microseconds' counts from any reading lands on the deadline's
// microsecond, never before it.
std::uint32_t counts_for(std::int64_t remaining_us) {
  constexpr std::int64_t kMaxCounts = 0xFFFFFFFF;  // 171 s: a later deadline is slept towards in steps
  const std::int64_t counts = remaining_us * kCountsPerUs;
  return static_cast<std::uint32_t>(counts < kMaxCounts ? counts : kMaxCounts);
}

// The deadline is reached: stop the timer (one-shot) and clear its interrupt. Waking the core was the point.
void on_expiry() {
  stop();
  reg(kIntClear) = 1u;
}

void disable_interrupts() { __asm volatile("cpsid i" ::: "memory"); }
// The ISB makes the interrupts that became pending while masked be taken here, not some instructions later.
void enable_interrupts() { __asm volatile("cpsie i\n\tisb" ::: "memory"); }
void wait_for_interrupt() { __asm volatile("wfi" ::: "memory"); }

}  // namespace

void start_wakeup_timer() {
  on_expiry();  // nothing pending from before
  nvic::enable(kTimer1Irq);
}

void sleep_until(const TimerClock& clock, std::int64_t deadline_us) {
  // The clock is checked and WFI entered with interrupts masked: an interrupt that becomes pending in
  // between still ends WFI (a pending interrupt wakes the core whatever PRIMASK says), where an unmasked
  // one would have its handler run in the gap and leave WFI to sleep through the deadline. Its handler
  // runs when the loop unmasks.
  //
  // The timer is armed once per deadline, not after every wake-up: the UART wakes the core once per byte,
  // and under QEMU every register access takes the emulator's global lock, which its I/O thread holds
  // while it hands over those bytes. It is armed again only when it expired short of the deadline (a
  // deadline beyond the counter's range).
  disable_interrupts();
  std::int64_t now_us = clock.now_us();
  if (now_us < deadline_us) {
    arm(counts_for(deadline_us - now_us));
  }
  while (now_us < deadline_us) {
    wait_for_interrupt();
    enable_interrupts();
    disable_interrupts();
    now_us = clock.now_us();
    if (now_us < deadline_us && !running()) {
      arm(counts_for(deadline_us - now_us));
    }
  }
  stop();  // woken by another interrupt right at the deadline: no stray wake-up in the next sleep
  enable_interrupts();
}

}  // namespace mu::board

extern "C" void TIMER1_Handler() { mu::board::on_expiry(); }
