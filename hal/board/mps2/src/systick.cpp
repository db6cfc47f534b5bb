#include "board/systick.hpp"

namespace mu::board {

void start_systick_wakeup() {
  reg(systick::kCsr) = 0u;
  reg(systick::kRvr) = kCyclesPerSysTick - 1u;
  reg(systick::kCvr) = 0u;  // any write clears the counter: the first period is a whole one
  reg(systick::kCsr) = systick::kEnable | systick::kTickInterrupt | systick::kProcessorClock;
}

}  // namespace mu::board
