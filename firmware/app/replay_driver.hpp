#pragma once
// The offline run of the ECU on a candump-log replay port: one tick per Ecu::kTickPeriodUs of log time
// until the log is finished (or the output failed). The host's `mu_ecu --replay` and the target replay
// image both run this loop, so they tick at the same virtual times.
//
//   replay_until_finished(port, [&](std::int64_t release_us) { ecu.tick(release_us); });
//
// The tick times can be disturbed on purpose (host `mu_ecu --tick-jitter`, `--tick-loss`): each tick then
// runs on its grid point plus the lateness that `disturb()` returns (0 to under one period), or not at all,
// as on a loaded real-time target, so the estimator's sensitivity to the timing of its steps can be
// measured offline.

#include <cstdint>

#include "app/ecu.hpp"
#include "hal/replay_port.hpp"

namespace mu::fw {

template <typename TickFunction>
void replay_until_finished(hal::ReplayPort& port, TickFunction&& tick) {
  for (; port.has_records() && !port.finished() && !port.output_failed(); port.advance(Ecu::kTickPeriodUs)) {
    tick(port.clock().now_us());
  }
}

// One tick's disturbance: how late it comes, or that it does not come at all.
struct TickDisturbance {
  std::int64_t late_us = 0;  // 0 <= late_us < Ecu::kTickPeriodUs
  bool skipped = false;
};

// Steps to each grid point first, where the log's end is judged as in the loop above, then on by the
// tick's lateness: the port may jump its clock over a discontinuity in the log (by whole ticks), and the
// grid moves with it. The first tick is on time: it sets the grid.
template <typename TickFunction, typename DisturbanceFunction>
void replay_until_finished(hal::ReplayPort& port, TickFunction&& tick, DisturbanceFunction&& disturb) {
  std::int64_t period_us = 0;  // none before the first tick
  std::int64_t previous_lateness_us = 0;
  while (port.has_records() && !port.output_failed()) {
    port.advance(period_us - previous_lateness_us);
    if (port.finished()) {
      break;
    }
    const TickDisturbance disturbance = period_us == 0 ? TickDisturbance{} : disturb();
    port.advance(disturbance.late_us);
    previous_lateness_us = disturbance.late_us;
    period_us = Ecu::kTickPeriodUs;
    if (!disturbance.skipped) {
      tick(port.clock().now_us() - disturbance.late_us);
    }
  }
}

}  // namespace mu::fw
