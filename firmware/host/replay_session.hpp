#pragma once
// Offline runs of the ECU on a candump log (virtual time, as fast as the CPU allows).

#include <cstdint>
#include <functional>

#include "app/diagnostics.hpp"
#include "app/ecu.hpp"
#include "app/tick_schedule.hpp"
#include "command_line.hpp"
#include "estimator/calibration.hpp"
#include "hal/byte_stream.hpp"
#include "hal/candump_log.hpp"
#include "hal/replay_port.hpp"

namespace mu::host {

struct ReplaySummary {
  bool has_records = false;
  bool output_failed = false;
  hal::ReplayPort::Stop stop = hal::ReplayPort::Stop::kNone;  // --strict ended the replay early
  std::uint64_t ticks = 0;
  std::int64_t start_us = 0;
  std::int64_t end_us = 0;  // virtual time after the last tick
  hal::ReplayPort::Counters port{};
  std::size_t malformed_lines = 0;
  std::size_t backwards_timestamps = 0;
  fw::EcuDiagnostics diagnostics{};
};

// Called once per second of log time, with the time since the start of the replay.
using ReplayStatus =
    std::function<void(std::int64_t elapsed_us, const fw::EcuDiagnostics&, const hal::ReplayPort&)>;

// The whole replay over streams: one Ecu::tick per millisecond of log time until the port is finished
// (or the output fails). The execution-time counter is virtual, so the output depends on the log only.
// Disturbed ticks (mu_ecu --tick-jitter, --tick-loss): each tick up to max_late_us late, uniformly, and
// loss_percent of them left out, from `seed`.
struct TickDisturbances {
  std::int64_t max_late_us = 0;
  std::uint32_t loss_percent = 0;
  std::uint32_t seed = 1;
};

// Called after every tick in which the estimator ran, with the virtual time (mu_ecu --trace).
using StepObserver = std::function<void(std::int64_t now_us, const fw::Ecu&)>;

ReplaySummary replay_log(hal::ByteSource& input, hal::ByteSink& output, canlog::DiagnosticSink* diagnostics,
                         const est::Calibration<float>& calibration, const hal::ReplayOptions& options,
                         const ReplayStatus& status,
                         const TickDisturbances& disturbances = TickDisturbances{},
                         const StepObserver& observer = StepObserver{});

// `mu_ecu --replay`: files, messages on stderr, exit status (0, or 1 for an unusable file).
int run_replay_session(const Options& options, const est::Calibration<float>& calibration);

}  // namespace mu::host
