#pragma once
// The offline run of the ECU on a candump-log replay port: one tick per Ecu::kTickPeriodUs of log time
// until the log is finished (or the output failed). The host's `mu_ecu --replay` and the target replay
// image both run this loop, so they tick at the same virtual times.
//
//   replay_until_finished(port, [&] { ecu.tick(); });

#include "app/ecu.hpp"
#include "hal/replay_port.hpp"

namespace mu::fw {

template <typename TickFunction>
void replay_until_finished(hal::ReplayPort& port, TickFunction&& tick) {
  for (; port.has_records() && !port.finished() && !port.output_failed(); port.advance(Ecu::kTickPeriodUs)) {
    tick();
  }
}

}  // namespace mu::fw
