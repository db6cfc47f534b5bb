#pragma once
// Live runs of the ECU on SocketCAN, ticking every millisecond of CLOCK_MONOTONIC.

#include "command_line.hpp"
#include "estimator/calibration.hpp"

namespace mu::host {

// `mu_ecu --can IFACE`: until SIGINT/SIGTERM or --duration; exit status 0, or 1 when the interface
// cannot be opened (no AF_CAN in the kernel, no such interface, ...).
int run_live_session(const Options& options, const est::Calibration<float>& calibration);

}  // namespace mu::host
