#pragma once
// The command line of mu_ecu, parsed into Options without touching any file or device.

#include <cstdint>
#include <string>
#include <vector>

#include "output_file.hpp"

namespace mu::host {

enum class Mode : std::uint8_t { kLive, kReplay, kHelp };

struct Options {
  Mode mode = Mode::kHelp;
  std::string can_interface;          // --can
  std::string replay_path;            // --replay
  std::string out_path;               // --out
  std::string trace_path;             // --trace (replay): estimator internals per step; empty: none
  std::string calibration_path;       // --calib; empty: the compiled-in calibration
  std::string tx_interface = "can0";  // --tx-interface: interface name on the output log's lines
  bool quiet = false;                 // --quiet: no status line per second
  std::int64_t duration_us = 0;       // --duration (live): stop after this long; 0 = at SIGINT/SIGTERM
  int rt_priority = 0;              // --rt-priority (live): SCHED_FIFO priority 1..99; 0 = normal scheduling
  std::int64_t tick_jitter_us = 0;  // --tick-jitter (replay): each tick up to this late; 0 = on the grid
  std::uint32_t tick_loss_percent = 0;  // --tick-loss (replay): share of the ticks left out
  std::uint32_t seed = 1;  // --seed (replay, with --tick-jitter or --tick-loss): the disturbance sequences
  std::int64_t max_gap_us = 5000000;  // --max-gap (replay): longer log-time steps are discontinuities
  bool strict = false;                // --strict (replay): stop at a malformed line or a discontinuity
};

extern const char* const kUsage;

// False with `error` set for anything that is not exactly one valid mode with its options.
bool parse_command_line(int argc, const char* const* argv, Options& out, std::string& error);

// The files the options name, inputs and outputs, for the check that no output overwrites another.
std::vector<NamedFile> named_files(const Options& options);

}  // namespace mu::host
