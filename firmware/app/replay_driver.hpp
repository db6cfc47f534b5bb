#pragma once
// The offline run of the ECU on a candump-log replay port: one tick per Ecu::kTickPeriodUs of log time
// until the log is finished (or the output failed). The host's `mu_ecu --replay` and the target replay
// image both run this loop, so they tick at the same virtual times.
//
//   replay_until_finished(port, [&] { ecu.tick(); });
//
// The tick times can be disturbed on purpose (host `mu_ecu --tick-jitter`): each tick then runs on its
// grid point plus the lateness that `late_us()` returns (0 to under half a tick), as on a loaded
// real-time target, so the estimator's sensitivity to the timing of its steps can be measured offline.

#include "app/ecu.hpp"
#include "hal/replay_port.hpp"

namespace mu::fw {

template <typename TickFunction>
void replay_until_finished(hal::ReplayPort& port, TickFunction&& tick) {
  for (; port.has_records() && !port.finished() && !port.output_failed(); port.advance(Ecu::kTickPeriodUs)) {
    tick();
  }
}

// Steps from one tick's lateness to the next one's, not to absolute grid points: the port may jump its
// clock over a discontinuity in the log (by whole ticks), and the grid moves with it.
template <typename TickFunction, typename LatenessFunction>
void replay_until_finished(hal::ReplayPort& port, TickFunction&& tick, LatenessFunction&& late_us) {
  std::int64_t period_us = 0;  // none before the first tick
  std::int64_t previous_lateness_us = 0;
  while (port.has_records() && !port.finished() && !port.output_failed()) {
    const std::int64_t lateness_us = late_us();
    port.advance(period_us + lateness_us - previous_lateness_us);
    previous_lateness_us = lateness_us;
    period_us = Ecu::kTickPeriodUs;
    tick();
  }
}

}  // namespace mu::fw
