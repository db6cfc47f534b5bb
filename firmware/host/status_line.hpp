#pragma once
// The one-line status mu_ecu prints on stderr once per second (of real time live, of log time in replay).

#include <cstdint>
#include <string>

#include "app/diagnostics.hpp"
#include "hal/can_port.hpp"

namespace mu::host {

const char* to_string(hal::BusState state);
const char* to_string(fw::RxCode code);

// "t 12.000 s | Valid mu 0.812 [0.750 0.860] exc 34 % | rx WhlF ok ... | tx 2300 ovr 0 ... | steps 1200 ..."
// `elapsed_us` is the time since the start of the run; the caller appends its port's own counters.
std::string format_status(std::int64_t elapsed_us, const fw::EcuDiagnostics& diagnostics);

}  // namespace mu::host
