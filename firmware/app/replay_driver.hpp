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

// One tick's disturbance: how late it comes, or that it does not come at all.
struct TickDisturbance {
  std::int64_t late_us = 0;  // 0 <= late_us < Ecu::kTickPeriodUs
  bool skipped = false;
};

// The log's end is judged on each grid point; the tick then comes its lateness after it. Stepping from
// grid point to grid point, not to absolute times, keeps the grid with the port's clock when it jumps a
// discontinuity in the log (by whole ticks). The first tick is on time: it sets the grid.
template <typename TickFunction, typename DisturbanceFunction>
void replay_until_finished(hal::ReplayPort& port, TickFunction&& tick, DisturbanceFunction&& disturb) {
  for (bool first = true; port.has_records() && !port.finished() && !port.output_failed(); first = false) {
    const TickDisturbance disturbance = first ? TickDisturbance{} : disturb();
    port.advance(disturbance.late_us);
    if (!disturbance.skipped) {
      tick(port.clock().now_us() - disturbance.late_us);
    }
    port.advance(Ecu::kTickPeriodUs - disturbance.late_us);
  }
}

template <typename TickFunction>
void replay_until_finished(hal::ReplayPort& port, TickFunction&& tick) {
  replay_until_finished(port, tick, [] { return TickDisturbance{}; });
}

}  // namespace mu::fw
