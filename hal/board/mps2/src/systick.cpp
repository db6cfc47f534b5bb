#include "board/systick.hpp"

namespace mu::board {
namespace {
SysTickTimer g_system_timer;
}  // namespace

SysTickTimer& system_timer() { return g_system_timer; }

void SysTickTimer::start() {
  reg(systick::kCsr) = 0u;
  ticks_ = 0u;
  reg(systick::kRvr) = kCyclesPerTick - 1u;
  reg(systick::kCvr) = 0u;  // any write clears the counter: the first period is a whole one
  reg(systick::kCsr) = systick::kEnable | systick::kTickInterrupt | systick::kProcessorClock;
}

}  // namespace mu::board

extern "C" void SysTick_Handler() { mu::board::system_timer().on_interrupt(); }
