// mu_fw_replay: the ECU on the target, fed from a candump log on the debug host (semihosting), writing its
// transmitted frames to an output log. The same Ecu, replay port and tick loop as the host's
// `mu_ecu --replay`, so the two output logs can be compared frame by frame (tests/target).
//
//   qemu-system-arm -M mps2-an386 ... -semihosting-config
//   enable=on,target=native,arg=mu_fw_replay,arg=IN.log,arg=OUT.log[,arg=COST.txt]
//
// Execution time comes from the board's cycle timer, as on a vehicle controller. With COST.txt, one line
// per tick is written after the tick: "<tick> <cycles of the tick> <cycles of the estimator step or 0>";
// under QEMU -icount shift=0 one cycle there is 40 instructions (tests/target/cost_report.py).
// Exit status: 0 done, 1 an unusable file, 2 a bad command line.
//
// Built twice: mu_fw_replay (the product code) and mu_fw_profile, with the estimator's probes compiled in
// (MU_ESTIMATOR_PROFILE), which also prints where the step's instructions go.

#include <cstdint>

#include "app/ecu.hpp"
#include "app/replay_driver.hpp"
#include "board/cycle_timer.hpp"
#include "board/semihosting_file.hpp"
#include "hal/calibration_store.hpp"
#include "hal/replay_port.hpp"
#include "target/console.hpp"
#if defined(MU_ESTIMATOR_PROFILE)
#include "target/profile_probes.hpp"
#endif
#include "target/static_object.hpp"

namespace {

using mu::target::ConsoleLine;

// Malformed lines on the console with their line numbers; after kMaxShown only the count goes on.
class MalformedLineReporter final : public mu::canlog::DiagnosticSink {
 public:
  static constexpr std::size_t kMaxShown = 20;

  explicit MalformedLineReporter(const char* path) : path_(path) {}

  void report(const mu::canlog::Diagnostic& diagnostic) override {
    if (++reported_ > kMaxShown) {
      return;
    }
    ConsoleLine line;
    line << "mu_fw_replay: " << path_ << ":" << static_cast<std::uint64_t>(diagnostic.line) << ": ";
    if (diagnostic.timestamp_backwards) {
      line << "timestamp goes backwards; frame used at the previous time";
    } else {
      line << "malformed line skipped (" << mu::canlog::to_string(diagnostic.error) << ")";
    }
    line.print();
  }

 private:
  const char* path_;
  std::size_t reported_ = 0;
};

// One line per tick into the cost file.
class CostLog {
 public:
  explicit CostLog(mu::board::SemihostingFileSink* sink) : sink_(sink) {}

  void record(std::uint64_t tick, std::uint32_t tick_cycles, std::uint32_t step_cycles) {
    if (sink_ == nullptr) {
      return;
    }
    ConsoleLine line;
    line << tick << " " << static_cast<std::uint64_t>(tick_cycles) << " "
         << static_cast<std::uint64_t>(step_cycles) << "\n";
    const char* text = line.c_str();
    std::size_t length = 0;
    while (text[length] != '\0') {
      ++length;
    }
    ok_ = sink_->write(text, length) && ok_;
  }
  bool ok() const { return ok_; }

 private:
  mu::board::SemihostingFileSink* sink_;
  bool ok_ = true;
};

int refuse(const char* what, const char* path) {
  ConsoleLine line;
  line << "mu_fw_replay: " << what << " '" << path << "'";
  line.print();
  return 1;
}

mu::target::StaticObject<mu::board::SemihostingFileSource> g_input;
mu::target::StaticObject<mu::board::SemihostingFileSink> g_output;
mu::target::StaticObject<mu::board::SemihostingFileSink> g_cost_file;
mu::target::StaticObject<MalformedLineReporter> g_reporter;
mu::target::StaticObject<mu::hal::ReplayPort> g_port;
mu::target::StaticObject<mu::fw::Ecu> g_ecu;
mu::est::Calibration<float> g_calibration;

}  // namespace

extern "C" int firmware_main() {
  const mu::board::CommandLine command_line;
  if (command_line.count() < 3 || command_line.count() > 4) {
    ConsoleLine line;
    line << "usage: mu_fw_replay IN.log OUT.log [COST.txt]   (semihosting arguments, at most "
         << static_cast<std::uint64_t>(mu::board::CommandLine::kMaxLength) << " characters in all)";
    line.print();
    return 2;
  }
  const char* input_path = command_line.argument(1);
  const char* output_path = command_line.argument(2);
  const char* cost_path = command_line.argument(3);

  auto& input = g_input.construct(input_path);
  if (!input.is_open()) {
    return refuse("cannot read replay log", input_path);
  }
  auto& output = g_output.construct(output_path);
  if (!output.is_open()) {
    return refuse("cannot write output log", output_path);
  }
  mu::board::SemihostingFileSink* cost_file = nullptr;
  if (cost_path != nullptr) {
    cost_file = &g_cost_file.construct(cost_path);
    if (!cost_file->is_open()) {
      return refuse("cannot write cost log", cost_path);
    }
  }

  mu::hal::CompiledInCalibration store;
  static_cast<void>(store.load(g_calibration));
  mu::board::CycleTimer& timer = mu::board::cycle_timer();
  timer.start();

  auto& reporter = g_reporter.construct(input_path);
  auto& port = g_port.construct(input, output, &reporter, mu::hal::ReplayOptions{});
  auto& ecu = g_ecu.construct(port, port.clock(), timer, g_calibration);
  CostLog cost(cost_file);
  std::uint64_t ticks = 0;
  mu::fw::replay_until_finished(port, [&](std::int64_t release_us) {
    const std::uint32_t steps_before = ecu.diagnostics().estimator_steps;
    const std::uint32_t start = timer.now();
    ecu.tick(release_us);
    const std::uint32_t tick_cycles = timer.now() - start;
    const bool stepped = ecu.diagnostics().estimator_steps != steps_before;
    cost.record(ticks++, tick_cycles, stepped ? ecu.diagnostics().step_cycles_last : 0U);
  });

  if (input.failed()) {
    return refuse("error reading replay log", input_path);
  }
  if (!port.has_records()) {
    return refuse("replay log holds no CAN frames", input_path);
  }
  if (port.output_failed() || !output.close()) {
    return refuse("cannot write output log", output_path);
  }
  if (cost_file != nullptr && (!cost.ok() || !cost_file->close())) {
    return refuse("cannot write cost log", cost_path);
  }
  ConsoleLine summary;
  summary << "mu_fw_replay: replay done: " << ticks << " ticks, "
          << static_cast<std::uint64_t>(port.counters().frames_delivered) << " frames in, "
          << static_cast<std::uint64_t>(port.counters().frames_transmitted) << " out, "
          << static_cast<std::uint64_t>(port.reader().malformed_lines())
          << " malformed lines skipped, final status " << mu::est::to_string(ecu.diagnostics().status);
  summary.print();
#if defined(MU_ESTIMATOR_PROFILE)
  mu::target::print_profile(ecu.diagnostics().estimator_steps);
#endif
  return 0;
}
