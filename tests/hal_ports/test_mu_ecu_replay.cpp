// The offline pipeline (candump log -> ReplayPort -> Ecu -> output log) on a simulator scenario log
// (MU_SCENARIO_LOG): deterministic, every input delivered, outputs stamped on the millisecond grid of
// virtual time at the cycles of docs/can_interface.md 2.2, a status once per second of log time.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hal/byte_stream.hpp"
#include "hal/candump_log.hpp"
#include "hal_test_support.hpp"
#include "replay_session.hpp"
#include "trace_writer.hpp"

namespace mu::host {
namespace {

std::string scenario_log() {
  const char* path = std::getenv("MU_SCENARIO_LOG");
  if (path == nullptr) {
    return "";
  }
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::vector<canlog::LogRecord> read_records(const std::string& text) {
  hal::MemoryByteSource source(text.data(), text.size());
  canlog::LogReader reader(source, canlog::Strictness::kStopAtMalformed);
  std::vector<canlog::LogRecord> records;
  canlog::LogRecord record{};
  while (reader.next(record) == canlog::LogReader::Status::kRecord) {
    records.push_back(record);
  }
  EXPECT_EQ(reader.malformed_lines(), 0U);
  return records;
}

// The records as candump lines, each `shift_us` later.
std::string shifted_log(const std::vector<canlog::LogRecord>& records, std::int64_t shift_us) {
  std::string log;
  char line[canlog::kMaxFormattedLength];
  for (canlog::LogRecord record : records) {
    record.time_us += shift_us;
    log.append(line, canlog::format_line(record, line, sizeof line));
  }
  return log;
}

class ReplayPipeline : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    log_ = new std::string(scenario_log());
    output_ = new std::string();
    status_times_ = new std::vector<std::int64_t>();
    if (log_->empty()) {
      return;
    }
    hal::MemoryByteSource source(log_->data(), log_->size());
    hal::test::StringSink sink;
    summary_ = replay_log(source, sink, nullptr, est::Calibration<float>{}, hal::ReplayOptions{},
                          [](std::int64_t elapsed_us, const fw::EcuDiagnostics&, const hal::ReplayPort&) {
                            status_times_->push_back(elapsed_us);
                          });
    *output_ = sink.text;
  }
  static void TearDownTestSuite() {
    delete log_;
    delete output_;
    delete status_times_;
  }
  void SetUp() override {
    ASSERT_FALSE(log_->empty()) << "MU_SCENARIO_LOG must name a readable, non-empty log";
  }

  static std::string* log_;
  static std::string* output_;
  static std::vector<std::int64_t>* status_times_;
  static ReplaySummary summary_;
};

std::string* ReplayPipeline::log_ = nullptr;
std::string* ReplayPipeline::output_ = nullptr;
std::vector<std::int64_t>* ReplayPipeline::status_times_ = nullptr;
ReplaySummary ReplayPipeline::summary_{};

TEST_F(ReplayPipeline, SecondReplayIsByteIdentical) {
  hal::MemoryByteSource source(log_->data(), log_->size());
  hal::test::StringSink sink;
  replay_log(source, sink, nullptr, est::Calibration<float>{}, hal::ReplayOptions{}, {});
  EXPECT_EQ(sink.text, *output_);
}

TEST_F(ReplayPipeline, EveryInputFrameIsDeliveredAndTheRunEndsOneSecondAfterTheLast) {
  const std::vector<canlog::LogRecord> inputs = read_records(*log_);
  ASSERT_FALSE(inputs.empty());
  std::size_t data_frames = 0;
  std::int64_t latest = inputs.front().time_us;
  for (const canlog::LogRecord& record : inputs) {
    data_frames += record.frame.is_error() ? 0U : 1U;
    latest = std::max(latest, record.time_us);
  }
  EXPECT_EQ(summary_.port.frames_delivered, data_frames);
  EXPECT_EQ(summary_.start_us, inputs.front().time_us - inputs.front().time_us % 1000);
  // The first tick after latest + 1 s ends the run; ticks are whole milliseconds from the start.
  const std::int64_t end = latest + 1000000;
  EXPECT_GT(summary_.end_us, end);
  EXPECT_LE(summary_.end_us, end + 1000);
  EXPECT_EQ(summary_.ticks, static_cast<std::uint64_t>((summary_.end_us - summary_.start_us) / 1000));
}

TEST_F(ReplayPipeline, OutputsAreStampedOnTheVirtualMillisecondGridAtTheirCycles) {
  const std::vector<canlog::LogRecord> outputs = read_records(*output_);
  ASSERT_FALSE(outputs.empty());
  std::map<std::uint32_t, std::vector<std::int64_t>> times;
  for (const canlog::LogRecord& record : outputs) {
    EXPECT_EQ((record.time_us - summary_.start_us) % 1000, 0) << record.time_us;
    EXPECT_STREQ(record.interface.data(), "can0");
    times[record.frame.id].push_back(record.time_us);
  }
  // Cycle times of docs/can_interface.md 2.2.
  const std::map<std::uint32_t, std::int64_t> cycle_us = {
      {0x300, 10000}, {0x301, 20000}, {0x302, 20000}, {0x303, 20000}, {0x310, 100000}};
  ASSERT_EQ(times.size(), cycle_us.size());
  const std::int64_t span = summary_.end_us - summary_.start_us;
  for (const auto& [id, cycle] : cycle_us) {
    const std::vector<std::int64_t>& t = times[id];
    ASSERT_GE(t.size(), 2U) << id;
    for (std::size_t i = 1; i < t.size(); ++i) {
      ASSERT_EQ(t[i] - t[i - 1], cycle) << std::hex << id << std::dec << " at " << i;
    }
    // One frame per cycle over the whole run, none missing at either end.
    EXPECT_LE(static_cast<std::int64_t>(t.size()), span / cycle + 1) << id;
    EXPECT_GE(static_cast<std::int64_t>(t.size()), span / cycle - 1) << id;
  }
}

TEST_F(ReplayPipeline, StatusIsReportedOncePerSecondOfLogTime) {
  const std::int64_t span = summary_.end_us - summary_.start_us;
  ASSERT_EQ(static_cast<std::int64_t>(status_times_->size()), (span - 1000) / 1000000);
  for (std::size_t i = 0; i < status_times_->size(); ++i) {
    EXPECT_EQ((*status_times_)[i], static_cast<std::int64_t>(i + 1) * 1000000);
  }
}

// The output frames of a log, without their times.
std::vector<canlog::LogRecord> frames_of(const std::string& log) {
  std::vector<canlog::LogRecord> records = read_records(log);
  for (canlog::LogRecord& record : records) {
    record.time_us = 0;
  }
  return records;
}

// The status and mu_peak of every estimator step of one replay.
std::vector<std::pair<int, float>> step_estimates(const std::string& log,
                                                  const TickDisturbances& disturbances = TickDisturbances{}) {
  hal::MemoryByteSource source(log.data(), log.size());
  hal::test::StringSink sink;
  std::vector<std::pair<int, float>> steps;
  static_cast<void>(replay_log(source, sink, nullptr, est::Calibration<float>{}, hal::ReplayOptions{}, {},
                               disturbances, [&](std::int64_t, const fw::Ecu& ecu) {
                                 const est::EstimatorOutput<float>& out = ecu.estimator().output();
                                 steps.emplace_back(static_cast<int>(out.status), out.mu_peak);
                               }));
  return steps;
}

struct EstimateSummary {
  float final = 0.0F;
  float mean = 0.0F;
};

// The estimator's mu_peak at the end of one replay and on average over its steps.
EstimateSummary replay_estimate(const std::string& log, const TickDisturbances& disturbances) {
  const std::vector<std::pair<int, float>> steps = step_estimates(log, disturbances);
  if (steps.empty()) {
    return {};
  }
  double sum = 0.0;
  for (const auto& step : steps) {
    sum += static_cast<double>(step.second);
  }
  return {steps.back().second, static_cast<float>(sum / static_cast<double>(steps.size()))};
}

// Ticks up to the largest lateness mu_ecu --tick-jitter accepts, 999 us: each tick runs on its own grid
// point and takes the frames stamped up to it, so the ECU sends the same frames with the same content as
// on time (with the nearest grid point and the clock's time, 900 us moved this log's estimate by 0.04
// and ran some ticks twice).
TEST_F(ReplayPipeline, LateTicksSendTheFramesOfOnTimeTicks) {
  for (const std::uint32_t seed : {7U, 8U}) {
    hal::MemoryByteSource source(log_->data(), log_->size());
    hal::test::StringSink sink;
    const ReplaySummary late = replay_log(source, sink, nullptr, est::Calibration<float>{},
                                          hal::ReplayOptions{}, {}, TickDisturbances{999, 0, seed});
    EXPECT_EQ(late.diagnostics.scheduler.repeated_calls, 0U);
    EXPECT_EQ(late.diagnostics.scheduler.skipped_ticks, 0U);
    EXPECT_TRUE(frames_of(sink.text) == frames_of(*output_)) << "seed " << seed;
  }
}

// The log behind a foreign frame (an ID the ECU ignores) `lead_us` before its first record: the ECU's
// tick grid starts there, so the inputs arrive at another phase against the ticks.
std::string with_ticks_starting_earlier(const std::string& log, std::int64_t lead_us) {
  std::vector<canlog::LogRecord> records = read_records(log);
  canlog::LogRecord lead = records.front();
  lead.time_us -= lead_us;
  lead.frame.id = 0x7FF;
  records.insert(records.begin(), lead);
  return shifted_log(records, 1000000);  // keeps the leading frame's time positive
}

// The steps follow the inputs' cycle, not the tick grid: whatever the phase of the frames against the
// ticks, every step reads one complete cycle of samples and the estimator computes the same (a step on
// the 10 ms grid that fell between a cycle's frames mixed two cycles: at these phases the mean estimate
// of paper_straight_35kph moved between 0.641 and 0.717).
TEST_F(ReplayPipeline, StepsDoNotDependOnTheInputsPhaseAgainstTheTicks) {
  const std::vector<std::pair<int, float>> reference = step_estimates(with_ticks_starting_earlier(*log_, 0));
  ASSERT_GT(reference.size(), 100U);
  for (const std::int64_t lead_us : {500, 1000, 2300, 4500, 7700, 9900}) {
    // The log's tail after its last frame is stepped on the ticks' grid: compare while the inputs come.
    std::vector<std::pair<int, float>> shifted = step_estimates(with_ticks_starting_earlier(*log_, lead_us));
    shifted.resize(std::min(shifted.size(), reference.size() - 80));
    std::vector<std::pair<int, float>> head = reference;
    head.resize(shifted.size());
    EXPECT_TRUE(shifted == head) << "ticks starting " << lead_us << " us earlier";
  }
}

// One tick in a hundred lost (a missed wake-up: its frames wait for the next tick, and an estimator step
// due in it comes a tick later), with and without late ticks: the estimate stays within 0.01 of the
// undisturbed replay, at the end and on average over the log.
TEST_F(ReplayPipeline, LostTicksMoveTheEstimateByLessThanOneHundredth) {
  const EstimateSummary plain = replay_estimate(*log_, TickDisturbances{});
  ASSERT_GT(plain.mean, 0.1F);
  for (const TickDisturbances& disturbances : {TickDisturbances{0, 1, 7}, TickDisturbances{900, 1, 8}}) {
    const EstimateSummary disturbed = replay_estimate(*log_, disturbances);
    EXPECT_NEAR(disturbed.final, plain.final, 0.01F) << disturbances.max_late_us;
    EXPECT_NEAR(disturbed.mean, plain.mean, 0.01F) << disturbances.max_late_us;
  }
}

// The scenario twice in one file, the second copy 1.7e9 s later (a logger that set its clock between two
// recordings): one discontinuity, which the clock jumps, plain or with jittered ticks, so the run takes
// about twice the scenario's ticks (ticking through the gap would take 1.7e12), and the status goes on
// once per second of log time on either side of it instead of once per tick after it.
TEST_F(ReplayPipeline, ALogWithAnEpochSizedGapIsReplayedInBoundedTime) {
  constexpr std::int64_t kShiftUs = 1700000000000000;
  const std::string log = *log_ + shifted_log(read_records(*log_), kShiftUs);
  for (const std::int64_t jitter_us : {0, 400}) {
    hal::MemoryByteSource source(log.data(), log.size());
    hal::test::StringSink sink;
    std::size_t statuses = 0;
    const ReplaySummary summary = replay_log(
        source, sink, nullptr, est::Calibration<float>{}, hal::ReplayOptions{},
        [&](std::int64_t, const fw::EcuDiagnostics&, const hal::ReplayPort&) { ++statuses; },
        TickDisturbances{jitter_us, 0, 3});
    EXPECT_EQ(summary.port.discontinuities, 1U) << jitter_us;
    EXPECT_EQ(summary.port.frames_delivered, 2U * summary_.port.frames_delivered) << jitter_us;
    EXPECT_LE(summary.ticks, 2U * summary_.ticks + 2U) << jitter_us;
    EXPECT_LE(statuses, 2U * status_times_->size() + 2U) << jitter_us;
    EXPECT_GT(summary.end_us, summary_.end_us + kShiftUs - 1000) << jitter_us;
  }
}

// mu_ecu --trace: one row per estimator step, at the inputs' 10 ms cycle, every row as wide as the
// header, and the pre-estimated speed of a car driving forward in it.
TEST_F(ReplayPipeline, TraceHasOneRowPerEstimatorStepOnItsCycle) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  TraceWriter trace(file);
  ASSERT_TRUE(trace.write_header());
  std::vector<std::int64_t> times;
  bool written = true;
  hal::MemoryByteSource source(log_->data(), log_->size());
  hal::test::StringSink sink;
  const ReplaySummary summary =
      replay_log(source, sink, nullptr, est::Calibration<float>{}, hal::ReplayOptions{}, {},
                 TickDisturbances{}, [&](std::int64_t now_us, const fw::Ecu& ecu) {
                   times.push_back(now_us);
                   written = written && trace.write_step(now_us, ecu.estimator());
                 });
  ASSERT_TRUE(written);
  EXPECT_EQ(sink.text, *output_);  // observing changes nothing
  ASSERT_EQ(times.size(), summary.diagnostics.estimator_steps);
  // While the inputs come, a step per input cycle; after the log's last frame, an incomplete cycle is
  // stepped 15 ms after the previous step.
  const std::int64_t last_input_us = read_records(*log_).back().time_us;
  for (std::size_t i = 1; i < times.size(); ++i) {
    ASSERT_EQ(times[i] - times[i - 1], times[i] <= last_input_us ? 10000 : 15000) << "step " << i;
  }

  std::rewind(file);
  std::string text;
  char buffer[4096];
  for (std::size_t n = 0; (n = std::fread(buffer, 1, sizeof buffer, file)) > 0;) {
    text.append(buffer, n);
  }
  std::fclose(file);
  std::istringstream lines(text);
  std::string header;
  ASSERT_TRUE(std::getline(lines, header));
  const auto columns = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  const auto vx_column = [&] {
    std::istringstream fields(header);
    std::string name;
    for (int i = 0; std::getline(fields, name, ','); ++i) {
      if (name == "vx") {
        return i;
      }
    }
    return -1;
  }();
  ASSERT_GE(vx_column, 0);
  std::size_t rows = 0;
  double fastest = 0.0;
  for (std::string line; std::getline(lines, line); ++rows) {
    ASSERT_EQ(columns(line), columns(header)) << line;
    std::istringstream fields(line);
    std::string field;
    for (int i = 0; i <= vx_column; ++i) {
      std::getline(fields, field, ',');
    }
    fastest = std::max(fastest, std::stod(field));
  }
  EXPECT_EQ(rows, times.size());
  EXPECT_GT(fastest, 5.0);  // the braking-in-turn scenario starts well above 5 m/s
}

}  // namespace
}  // namespace mu::host
