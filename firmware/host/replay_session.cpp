#include "replay_session.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "app/ecu.hpp"
#include "app/replay_driver.hpp"
#include "hal/stdio_stream.hpp"
#include "output_file.hpp"
#include "status_line.hpp"
#include "trace_writer.hpp"

namespace mu::host {
namespace {

// The name of a file in messages: "-" is a standard stream.
std::string shown(const std::string& path, bool output) {
  if (path != kStandardStream) {
    return path;
  }
  return output ? "<stdout>" : "<stdin>";
}

std::string log_seconds(std::int64_t time_us) {
  char text[32];
  std::snprintf(text, sizeof text, "%lld.%06lld", static_cast<long long>(time_us / 1000000),
                static_cast<long long>(time_us % 1000000));
  return text;
}

// Malformed lines and time discontinuities on stderr with their line numbers; after kMaxShown only the
// counts go on, so a log of garbage cannot bury the summary.
class LogProblemReporter final : public canlog::DiagnosticSink, public hal::DiscontinuitySink {
 public:
  static constexpr std::size_t kMaxShown = 20;

  explicit LogProblemReporter(const Options& options)
      : name_(shown(options.replay_path, false)), max_gap_us_(options.max_gap_us), strict_(options.strict) {}

  void report(const canlog::Diagnostic& diagnostic) override {
    if (!showing()) {
      return;
    }
    if (diagnostic.timestamp_backwards) {
      std::fprintf(stderr, "mu_ecu: %s:%zu: timestamp goes backwards; frame used at the previous time\n",
                   name_.c_str(), diagnostic.line);
    } else {
      std::fprintf(stderr, "mu_ecu: %s:%zu: malformed line %s (%s)\n", name_.c_str(), diagnostic.line,
                   strict_ ? "stops the replay (--strict)" : "skipped", canlog::to_string(diagnostic.error));
    }
    shown_one();
  }

  void report(const hal::Discontinuity& discontinuity) override {
    if (!showing()) {
      return;
    }
    if (discontinuity.beyond_clock) {
      std::fprintf(stderr,
                   "mu_ecu: %s:%zu: timestamp %s s is beyond the replay clock's range (up to %s s): %s\n",
                   name_.c_str(), discontinuity.line, log_seconds(discontinuity.to_us).c_str(),
                   log_seconds(hal::ReplayPort::kMaxTimeUs).c_str(),
                   strict_ ? "replay stopped (--strict)" : "frame skipped");
    } else {
      const bool ahead = discontinuity.to_us > discontinuity.from_us;
      std::fprintf(stderr,
                   "mu_ecu: %s:%zu: timestamp jumps %s from %s s to %s s, more than --max-gap %s s: a "
                   "discontinuity; %s\n",
                   name_.c_str(), discontinuity.line, ahead ? "ahead" : "back",
                   log_seconds(discontinuity.from_us).c_str(), log_seconds(discontinuity.to_us).c_str(),
                   log_seconds(max_gap_us_).c_str(), consequence(ahead));
    }
    shown_one();
  }

 private:
  const char* consequence(bool ahead) const {
    if (strict_) {
      return "replay stopped (--strict)";
    }
    return ahead ? "the clock jumps to it and the ECU's timing restarts there"
                 : "the rest of the log goes on from the latest time";
  }

  bool showing() { return ++reported_ <= kMaxShown; }

  void shown_one() const {
    if (reported_ == kMaxShown) {
      std::fprintf(stderr, "mu_ecu: %s: further line diagnostics not shown\n", name_.c_str());
    }
  }

  std::string name_;
  std::int64_t max_gap_us_;
  bool strict_;
  std::size_t reported_ = 0;
};

// The replay log, "-" for standard input; closed on every path out of the session.
class InputFile {
 public:
  explicit InputFile(const std::string& path)
      : file_(path == kStandardStream ? stdin : std::fopen(path.c_str(), "rb")) {}
  ~InputFile() {
    if (file_ != nullptr && file_ != stdin) {
      static_cast<void>(std::fclose(file_));
    }
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  std::FILE* get() const { return file_; }

 private:
  std::FILE* file_;
};

int fail(const char* what, const std::string& name, int error_number) {
  std::fprintf(stderr, "mu_ecu: %s '%s': %s\n", what, name.c_str(), std::strerror(error_number));
  return 1;
}

const char* stop_reason(hal::ReplayPort::Stop stop) {
  switch (stop) {
    case hal::ReplayPort::Stop::kMalformedLine:
      return "a malformed line";
    case hal::ReplayPort::Stop::kDiscontinuity:
      return "a timestamp discontinuity";
    case hal::ReplayPort::Stop::kBeyondClock:
      return "a timestamp beyond the replay clock's range";
    case hal::ReplayPort::Stop::kNone:
      break;
  }
  return "the end of the log";
}

void print_status(std::int64_t elapsed_us, const fw::EcuDiagnostics& diagnostics,
                  const hal::ReplayPort& port) {
  std::fprintf(stderr, "mu_ecu %s | log in %zu out %zu malformed %zu\n",
               format_status(elapsed_us, diagnostics).c_str(), port.counters().frames_delivered,
               port.counters().frames_transmitted, port.reader().malformed_lines());
}

void print_summary(const ReplaySummary& summary, double wall_seconds) {
  const double seconds = static_cast<double>(summary.end_us - summary.start_us) / 1.0e6;
  std::fprintf(stderr,
               "mu_ecu: replay done: %.3f s of log in %.3f s (%.0fx real time), %zu frames in, %zu out, "
               "%zu malformed lines skipped, %zu backwards timestamps, %zu timestamp discontinuities, %zu "
               "timestamps beyond the clock, %zu error frames, final status %s\n",
               seconds, wall_seconds, wall_seconds > 0.0 ? seconds / wall_seconds : 0.0,
               summary.port.frames_delivered, summary.port.frames_transmitted, summary.malformed_lines,
               summary.backwards_timestamps, summary.port.discontinuities, summary.port.beyond_clock,
               summary.port.error_frames, est::to_string(summary.diagnostics.status));
}

}  // namespace

ReplaySummary replay_log(hal::ByteSource& input, hal::ByteSink& output, canlog::DiagnosticSink* diagnostics,
                         const est::Calibration<float>& calibration, const hal::ReplayOptions& options,
                         const ReplayStatus& status, const TickDisturbances& disturbances,
                         const StepObserver& observer) {
  hal::ReplayPort port(input, output, diagnostics, options);
  const hal::VirtualCycleCounter cycles(port.clock());
  fw::Ecu ecu(port, port.clock(), cycles, calibration);
  ReplaySummary summary;
  summary.has_records = port.has_records();
  summary.start_us = port.start_us();
  std::int64_t next_status_us = port.start_us() + fw::kStatusPeriodUs;
  std::uint32_t steps_seen = 0;
  const auto tick = [&](std::int64_t release_us) {
    ecu.tick(release_us);
    ++summary.ticks;
    if (observer && ecu.diagnostics().estimator_steps != steps_seen) {
      steps_seen = ecu.diagnostics().estimator_steps;
      observer(port.clock().now_us(), ecu);
    }
    if (status && port.clock().now_us() >= next_status_us) {
      status(port.clock().now_us() - port.start_us(), ecu.diagnostics(), port);
      // Past a discontinuity the clock may have jumped many periods: the next status is one period on.
      next_status_us +=
          ((port.clock().now_us() - next_status_us) / fw::kStatusPeriodUs + 1) * fw::kStatusPeriodUs;
    }
  };
  if (disturbances.max_late_us > 0 || disturbances.loss_percent > 0) {
    std::mt19937 generator(disturbances.seed);
    std::uniform_int_distribution<std::int64_t> lateness(0, disturbances.max_late_us);
    std::uniform_int_distribution<std::uint32_t> percent(0, 99);
    fw::replay_until_finished(port, tick, [&] {
      fw::TickDisturbance disturbance;
      disturbance.late_us = lateness(generator);
      disturbance.skipped = percent(generator) < disturbances.loss_percent;
      return disturbance;
    });
  } else {
    fw::replay_until_finished(port, tick);
  }
  summary.output_failed = port.output_failed();
  summary.stop = port.stop();
  summary.end_us = port.clock().now_us();
  summary.port = port.counters();
  summary.malformed_lines = port.reader().malformed_lines();
  summary.backwards_timestamps = port.reader().backwards_timestamps();
  summary.diagnostics = ecu.diagnostics();
  return summary;
}

int run_replay_session(const Options& options, const est::Calibration<float>& calibration) {
  const std::string input_name = shown(options.replay_path, false);
  const std::string output_name = shown(options.out_path, true);
  const std::string trace_name = shown(options.trace_path, true);
  InputFile input(options.replay_path);
  if (input.get() == nullptr) {
    return fail("cannot read replay log", input_name, errno);
  }
  OutputFile output(options.out_path);
  if (!output.open()) {
    return fail("cannot write output log", output_name, errno);
  }
  const bool tracing = !options.trace_path.empty();
  OutputFile trace(options.trace_path);  // no file (nullptr) without --trace
  if (tracing && !trace.open()) {
    return fail("cannot write trace", trace_name, errno);
  }
  TraceWriter trace_writer(trace.get());
  bool trace_ok = !tracing || trace_writer.write_header();
  StepObserver observer;
  if (tracing) {
    observer = [&](std::int64_t now_us, const fw::Ecu& ecu) {
      trace_ok = trace_ok && trace_writer.write_step(now_us, ecu.estimator());
    };
  }
  hal::StdioByteSource source(input.get());
  hal::StdioByteSink sink(output.get());
  LogProblemReporter reporter(options);
  hal::ReplayOptions replay_options;
  replay_options.tx_interface = options.tx_interface.c_str();
  replay_options.max_gap_us = options.max_gap_us;
  replay_options.strict = options.strict;
  replay_options.discontinuities = &reporter;
  const ReplayStatus status = options.quiet ? ReplayStatus{} : ReplayStatus{print_status};

  const auto wall_start = std::chrono::steady_clock::now();
  const TickDisturbances disturbances{options.tick_jitter_us, options.tick_loss_percent, options.seed};
  const ReplaySummary summary =
      replay_log(source, sink, &reporter, calibration, replay_options, status, disturbances, observer);
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall_start;

  // Every return before the commits leaves the outputs' final names as they were.
  if (source.error() != 0) {
    return fail("error reading replay log", input_name, source.error());
  }
  if (summary.stop != hal::ReplayPort::Stop::kNone) {
    std::fprintf(stderr, "mu_ecu: --strict: replay of '%s' stopped at %s\n", input_name.c_str(),
                 stop_reason(summary.stop));
    return 1;
  }
  if (!summary.has_records) {
    std::fprintf(stderr, "mu_ecu: replay log '%s' holds no CAN frames (%zu malformed lines)\n",
                 input_name.c_str(), summary.malformed_lines);
    return 1;
  }
  if (summary.output_failed) {
    return fail("cannot write output log", output_name, sink.error());
  }
  if (tracing && !trace_ok) {
    return fail("cannot write trace", trace_name, trace_writer.error());
  }
  errno = 0;
  if (!output.commit()) {
    return fail("cannot write output log", output_name, errno != 0 ? errno : EIO);
  }
  errno = 0;
  if (tracing && !trace.commit()) {
    return fail("cannot write trace", trace_name, errno != 0 ? errno : EIO);
  }
  print_summary(summary, wall.count());
  return 0;
}

}  // namespace mu::host
