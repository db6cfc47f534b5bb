#include "baseline/replay.hpp"

#include <cstring>

#include "baseline/input_conditioning.hpp"
#include "baseline/output_frames.hpp"
#include "hal/candump_log.hpp"

namespace mu::baseline {

namespace {

constexpr const char* kInterface = "can0";
constexpr double kStepS = static_cast<double>(kStepUs) * 1e-6;

class WarningDiagnostics final : public canlog::DiagnosticSink {
 public:
  explicit WarningDiagnostics(const ReplayOptions& options) : options_(options) {}

  void report(const canlog::Diagnostic& diagnostic) override {
    if (!options_.warn) {
      return;
    }
    const std::string where = options_.source_name + ":" + std::to_string(diagnostic.line) + ": ";
    options_.warn(where + (diagnostic.timestamp_backwards
                               ? std::string("timestamp goes backwards")
                               : std::string(canlog::to_string(diagnostic.error)) + " (line skipped)"));
  }

 private:
  const ReplayOptions& options_;
};

class CountingSource final : public hal::ByteSource {
 public:
  CountingSource(hal::ByteSource& inner, const std::function<void(std::size_t)>& progress)
      : inner_(inner), progress_(progress) {}

  std::size_t read(char* buffer, std::size_t capacity) override {
    const std::size_t count = inner_.read(buffer, capacity);
    consumed_ += count;
    if (progress_) {
      progress_(consumed_);
    }
    return count;
  }

 private:
  hal::ByteSource& inner_;
  const std::function<void(std::size_t)>& progress_;
  std::size_t consumed_ = 0;
};

// Runs the estimator steps and writes their frames.
class Stepper {
 public:
  Stepper(hal::ByteSink& output, const EstimatorStep& step, ReplaySummary& summary)
      : writer_(output), step_(step), summary_(summary) {}

  void run_at(std::int64_t time_us, const InputConditioner& inputs) {
    const est::EstimatorOutput<double>& out = step_(inputs.inputs_at(time_us, kStepS));
    ++summary_.steps;
    summary_.valid_steps += out.status == est::EstimatorStatus::kValid ? 1u : 0u;
    write(time_us, encoder_.road_friction(out));
    if (summary_.steps % 2u == 0u) {
      write(time_us, encoder_.wheel_mu_long(out));
      write(time_us, encoder_.wheel_mu_lat(out));
    }
  }

 private:
  void write(std::int64_t time_us, const hal::CanFrame& frame) {
    canlog::LogRecord record{};
    record.time_us = time_us;
    std::strncpy(record.interface.data(), kInterface, record.interface.size() - 1);
    record.frame = frame;
    record.direction = '\0';
    if (!writer_.write(record)) {
      summary_.write_failed = true;
    }
    ++summary_.output_frames;
  }

  canlog::LogWriter writer_;
  const EstimatorStep& step_;
  ReplaySummary& summary_;
  OutputFrameEncoder encoder_;
};

// The first step at or after `time_us` on the 10 ms grid.
std::int64_t first_step_at_or_after(std::int64_t time_us) {
  return (time_us + kStepUs - 1) / kStepUs * kStepUs;
}

}  // namespace

ReplaySummary replay(hal::ByteSource& input, hal::ByteSink& output, const EstimatorStep& step,
                     const ReplayOptions& options) {
  ReplaySummary summary;
  CountingSource counted(input, options.progress);
  WarningDiagnostics diagnostics(options);
  canlog::LogReader reader(counted, canlog::Strictness::kSkipMalformed, &diagnostics);
  InputConditioner inputs;
  Stepper stepper(output, step, summary);
  canlog::LogRecord record;
  bool started = false;
  std::int64_t next_step_us = 0;
  std::int64_t last_time_us = 0;
  while (reader.next(record) == canlog::LogReader::Status::kRecord) {
    if (!started) {
      next_step_us = first_step_at_or_after(record.time_us);
      started = true;
    }
    // A backwards stamp does not move the clock back: the frame counts as received now.
    while (record.time_us > next_step_us) {
      stepper.run_at(next_step_us, inputs);
      next_step_us += kStepUs;
    }
    inputs.receive(record);
    last_time_us = record.time_us > last_time_us ? record.time_us : last_time_us;
    ++summary.input_frames;
  }
  while (started && next_step_us <= last_time_us) {
    stepper.run_at(next_step_us, inputs);
    next_step_us += kStepUs;
  }
  summary.malformed_lines = reader.malformed_lines();
  summary.e2e_rejections = inputs.e2e_rejections();
  return summary;
}

}  // namespace mu::baseline
