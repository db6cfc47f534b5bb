// Whole runs of the simulator, checked from the outside: the candump log is read back with mu::canlog,
// decoded with the generated codec and checked with the E2E rules of docs/can_interface.md 3, against the
// fault CSV and the truth CSV. Determinism, every fault kind, quantisation, wheel speeds against the truth,
// the optional frames, the truth CSV format and the run time of the 10-minute cruise.

#include "scenario/run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "can_dbc/e2e_p1.hpp"
#include "mu_ecu_dbc.hpp"
#include "scenario/scenario.hpp"
#include "simio_test_support.hpp"

namespace mu::sim {
namespace {

using test::parse_csv;
using test::read_log;
using test::StringSink;

struct RunText {
  std::string log;
  std::string truth;
  std::string faults;
};

RunText run_text(const Scenario& scenario, const RunOptions& options = {}) {
  StringSink log;
  StringSink truth;
  StringSink faults;
  const RunSummary summary = run_scenario(scenario, options, {log, truth, faults});
  EXPECT_FALSE(summary.sink_failed);
  return {log.text, truth.text, faults.text};
}

// docs/can_interface.md 2.1 timing of the defaults in SensorConfig: send offset, fixed bus delay, jitter.
constexpr std::int64_t kJitterUs = 200;
std::int64_t send_offset_us(std::uint32_t id) {
  switch (id) {
    case 0x0C0:
      return 1000;
    case 0x0D0:
      return 3000;
    case 0x0E0:
      return 5000;
    case 0x0F0:
      return 7000;
    default:
      return 0;
  }
}
std::int64_t bus_delay_us(std::uint32_t id) { return id == 0x0B1U ? 400 : 150; }

std::int64_t nominal_of(std::uint32_t id, std::int64_t undelayed_stamp_us) {
  const std::int64_t offset = send_offset_us(id);
  return offset + (undelayed_stamp_us - offset) / 10000 * 10000;
}

struct FaultRow {
  std::int64_t time_us;
  std::uint32_t id;
  std::string kind;
  std::int64_t detail;
};

std::vector<FaultRow> fault_rows(const std::string& csv) {
  const auto rows = parse_csv(csv);
  EXPECT_FALSE(rows.empty());
  EXPECT_EQ(rows.front(), (std::vector<std::string>{"time_s", "frame_id", "kind", "detail"}));
  std::vector<FaultRow> result;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    EXPECT_EQ(row.size(), 4U);
    const std::int64_t time_us = std::llround(std::stod(row[0]) * 1e6);
    result.push_back(
        {time_us, static_cast<std::uint32_t>(std::stoul(row[1], nullptr, 16)), row[2], std::stoll(row[3])});
  }
  return result;
}

struct Truth {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;

  // Linear interpolation between the 10 ms rows.
  double at(const std::string& name, double time_s) const {
    const std::size_t c = column.at(name);
    const double position = std::clamp(time_s / 0.01, 0.0, static_cast<double>(rows.size() - 1U));
    const auto below = static_cast<std::size_t>(std::floor(position));
    const std::size_t above = std::min(below + 1U, rows.size() - 1U);
    const double fraction = position - static_cast<double>(below);
    return rows[below][c] + fraction * (rows[above][c] - rows[below][c]);
  }
};

Truth parse_truth(const std::string& csv) {
  const auto rows = parse_csv(csv);
  Truth truth;
  for (std::size_t i = 0; i < rows.front().size(); ++i) {
    const std::string& header = rows.front()[i];
    truth.column[header.substr(0, header.find(' '))] = i;
  }
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::vector<double> values;
    for (const std::string& field : rows[i]) {
      values.push_back(std::stod(field));
    }
    truth.rows.push_back(values);
  }
  return truth;
}

bool crc_ok(const canlog::LogRecord& record) {
  return record.frame.data[0] ==
         e2e::p1_crc(static_cast<std::uint16_t>(record.frame.id), record.frame.data.data(), 8);
}

unsigned counter_of(const canlog::LogRecord& record) { return record.frame.data[1] & 0x0FU; }

constexpr std::array<std::uint32_t, 6> kInputIds = {0x0B0, 0x0B1, 0x0C0, 0x0D0, 0x0E0, 0x0F0};

bool is_input(std::uint32_t id) {
  return std::find(kInputIds.begin(), kInputIds.end(), id) != kInputIds.end();
}

Scenario scenario_from(const std::string& json) { return parse_scenario_text(json, "test.json"); }

// 3 s at 50 km/h with every fault kind in its own window.
const char* const kFaultScenario = R"({
  "name": "all_faults", "description": "every fault kind once", "seed": 42,
  "duration": {"value": 3, "unit": "s"},
  "road": {"mu": 0.8},
  "driver": {"initial_speed": {"value": 50, "unit": "km/h"},
             "speed_profile": [{"time": {"value": 0, "unit": "s"}, "speed": {"value": 50, "unit": "km/h"}}],
             "steering": {"type": "straight"}},
  "frames": {"PT_WheelTorques": true, "INS_Velocity": true},
  "faults": [
    {"kind": "drop", "start": {"value": 500, "unit": "ms"}, "end": {"value": 550, "unit": "ms"}, "frames": ["ESC_WheelSpeeds_F"]},
    {"kind": "bad_crc", "start": {"value": 800, "unit": "ms"}, "end": {"value": 830, "unit": "ms"}, "frames": ["ESC_VehicleDynamics"]},
    {"kind": "repeated_counter", "start": {"value": 1000, "unit": "ms"}, "end": {"value": 1020, "unit": "ms"}, "frames": ["SAS_SteeringWheel"]},
    {"kind": "jumping_counter", "start": {"value": 1200, "unit": "ms"}, "end": {"value": 1210, "unit": "ms"}, "frames": ["ESC_WheelSpeeds_R"], "counter_delta": 5},
    {"kind": "sna", "start": {"value": 1400, "unit": "ms"}, "end": {"value": 1430, "unit": "ms"}, "frames": ["INS_Velocity"]},
    {"kind": "out_of_range", "start": {"value": 1600, "unit": "ms"}, "end": {"value": 1620, "unit": "ms"}, "frames": ["PT_WheelTorques"]},
    {"kind": "degraded_quality", "start": {"value": 1800, "unit": "ms"}, "end": {"value": 1820, "unit": "ms"}, "frames": ["ESC_WheelSpeeds_F"]},
    {"kind": "timestamp_jitter", "start": {"value": 2000, "unit": "ms"}, "end": {"value": 2200, "unit": "ms"}, "frames": ["ESC_VehicleDynamics"],
     "jitter": {"value": 3, "unit": "ms"}},
    {"kind": "backwards_timestamp", "time": {"value": 2400, "unit": "ms"}, "step": {"value": 5, "unit": "ms"}},
    {"kind": "flood", "start": {"value": 2600, "unit": "ms"}, "end": {"value": 2700, "unit": "ms"}, "rate": {"value": 2000, "unit": "Hz"},
     "first_id": "0x100", "last_id": "0x1FF"}
  ]
})";

TEST(SimRun, SameScenarioAndSeedGiveByteIdenticalOutputs) {
  const Scenario scenario = scenario_from(kFaultScenario);
  const RunText first = run_text(scenario);
  const RunText second = run_text(scenario);
  EXPECT_FALSE(first.log.empty());
  EXPECT_EQ(first.log, second.log);
  EXPECT_EQ(first.truth, second.truth);
  EXPECT_EQ(first.faults, second.faults);

  RunOptions other_seed;
  other_seed.seed = 43;
  const RunText third = run_text(scenario, other_seed);
  EXPECT_NE(first.log, third.log);
  // The seed moves sensor noise, timing and fault draws only, never the vehicle.
  EXPECT_EQ(first.truth, third.truth);
}

TEST(SimRun, LibraryScenarioIsDeterministic) {
  const Scenario scenario =
      parse_scenario_file(std::string(MU_SCENARIO_LIBRARY_DIR) + "/paper_straight_braking.json");
  RunOptions options;
  options.road_mode = RoadMode::kKiencke;
  const RunText first = run_text(scenario, options);
  const RunText second = run_text(scenario, options);
  EXPECT_EQ(first.log, second.log);
  EXPECT_EQ(first.faults, second.faults);
}

TEST(SimRun, LogLinesAreCandumpWithSixFractionalDigits) {
  const RunText text = run_text(scenario_from(kFaultScenario));
  const std::regex line(R"(\(\d{10}\.\d{6}\) can0 [0-9A-F]{3}#[0-9A-F]{16})");
  std::istringstream lines(text.log);
  std::string current;
  std::size_t count = 0;
  while (std::getline(lines, current)) {
    ASSERT_TRUE(std::regex_match(current, line)) << current;
    ++count;
  }
  const test::ReadLog read = read_log(text.log);
  EXPECT_EQ(read.records.size(), count);
  EXPECT_EQ(read.malformed_lines, 0U);
}

class FaultRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    text_ = new RunText(run_text(scenario_from(kFaultScenario)));
    read_ = new test::ReadLog(read_log(text_->log));
    rows_ = new std::vector<FaultRow>(fault_rows(text_->faults));
  }
  static void TearDownTestSuite() {
    delete text_;
    delete read_;
    delete rows_;
  }

  static std::vector<FaultRow> rows_of(const std::string& kind) {
    std::vector<FaultRow> result;
    std::copy_if(rows_->begin(), rows_->end(), std::back_inserter(result),
                 [&](const FaultRow& row) { return row.kind == kind; });
    return result;
  }
  static std::set<std::string> kinds_at(std::int64_t time_us, std::uint32_t id) {
    std::set<std::string> kinds;
    for (const FaultRow& row : *rows_) {
      if (row.time_us == time_us && row.id == id) {
        kinds.insert(row.kind);
      }
    }
    return kinds;
  }
  static const FaultRow* row_at(std::int64_t time_us, std::uint32_t id, const std::string& kind) {
    for (const FaultRow& row : *rows_) {
      if (row.time_us == time_us && row.id == id && row.kind == kind) {
        return &row;
      }
    }
    return nullptr;
  }
  static std::vector<canlog::LogRecord> records_of(std::uint32_t id) {
    std::vector<canlog::LogRecord> result;
    std::copy_if(read_->records.begin(), read_->records.end(), std::back_inserter(result),
                 [&](const canlog::LogRecord& record) { return record.frame.id == id; });
    return result;
  }

  static RunText* text_;
  static test::ReadLog* read_;
  static std::vector<FaultRow>* rows_;
};

RunText* FaultRun::text_ = nullptr;
test::ReadLog* FaultRun::read_ = nullptr;
std::vector<FaultRow>* FaultRun::rows_ = nullptr;

TEST_F(FaultRun, EveryKindIsListedAsOftenAsItsWindowHoldsFrames) {
  EXPECT_EQ(rows_of("drop").size(), 5U);
  EXPECT_EQ(rows_of("bad_crc").size(), 3U);
  EXPECT_EQ(rows_of("repeated_counter").size(), 2U);
  EXPECT_EQ(rows_of("jumping_counter").size(), 1U);
  EXPECT_EQ(rows_of("sna").size(), 3U);
  EXPECT_EQ(rows_of("out_of_range").size(), 2U);
  EXPECT_EQ(rows_of("degraded_quality").size(), 2U);
  EXPECT_EQ(rows_of("timestamp_jitter").size(), 20U);
  EXPECT_EQ(rows_of("backwards_timestamp").size(), 1U);
  EXPECT_EQ(rows_of("flood").size(), 200U);
  EXPECT_EQ(rows_->size(), 239U);
}

TEST_F(FaultRun, DropWindowLeavesAGapAndUsesUpCounters) {
  const auto drops = rows_of("drop");
  for (const FaultRow& row : drops) {
    EXPECT_EQ(row.id, 0x0B0U);
    EXPECT_GE(row.time_us, 500000);
    EXPECT_LT(row.time_us, 550000 + 150 + kJitterUs);
  }
  const auto front = records_of(0x0B0);
  for (std::size_t i = 1; i < front.size(); ++i) {
    EXPECT_FALSE(front[i].time_us >= 500000 && front[i].time_us < 550000) << front[i].time_us;
    if (front[i].time_us > 550000 && front[i - 1].time_us < 500000) {
      EXPECT_GT(front[i].time_us - front[i - 1].time_us, 59000);
      // Five frames lost: the counter moves by 6, which the receiver rejects as a wrong sequence.
      EXPECT_EQ((counter_of(front[i]) + 15U - counter_of(front[i - 1])) % 15U, 6U);
    }
  }
  EXPECT_EQ(front.size(), 301U - 5U);
}

TEST_F(FaultRun, BadCrcFramesFailTheP1CheckAndNoOtherFrameDoes) {
  std::size_t bad = 0;
  for (const canlog::LogRecord& record : read_->records) {
    if (!is_input(record.frame.id)) {
      continue;
    }
    const FaultRow* row = row_at(record.time_us, record.frame.id, "bad_crc");
    if (row != nullptr) {
      EXPECT_FALSE(crc_ok(record));
      const auto correct =
          e2e::p1_crc(static_cast<std::uint16_t>(record.frame.id), record.frame.data.data(), 8);
      EXPECT_EQ(record.frame.data[0] ^ correct, row->detail);
      e2e::P1Receiver receiver(static_cast<std::uint16_t>(record.frame.id));
      EXPECT_EQ(receiver.check(record.frame.data.data(), record.frame.len), e2e::P1Status::kWrongCrc);
      ++bad;
    } else {
      EXPECT_TRUE(crc_ok(record)) << std::hex << record.frame.id << " at " << std::dec << record.time_us;
    }
  }
  EXPECT_EQ(bad, 3U);
}

// Replays each input frame's counter sequence: the counter follows the previous frame's by one, except
// where the fault CSV says otherwise (repeat, jump, invalid code, lost frames).
TEST_F(FaultRun, CountersFollowTheSequenceExceptWhereFaultsSayOtherwise) {
  for (const std::uint32_t id : kInputIds) {
    SCOPED_TRACE(id);
    const auto records = records_of(id);
    ASSERT_FALSE(records.empty());
    unsigned sender = counter_of(records.front());  // the counter the sender used last
    EXPECT_EQ(sender, 0U);
    for (std::size_t i = 1; i < records.size(); ++i) {
      const canlog::LogRecord& record = records[i];
      const std::size_t lost =
          static_cast<std::size_t>(std::count_if(rows_->begin(), rows_->end(), [&](const FaultRow& row) {
            return row.kind == "drop" && row.id == id && row.time_us > records[i - 1].time_us &&
                   row.time_us < record.time_us;
          }));
      const std::set<std::string> kinds = kinds_at(record.time_us, id);
      unsigned expected = (sender + 1U + static_cast<unsigned>(lost)) % 15U;
      if (kinds.count("repeated_counter") != 0U) {
        expected = sender;
      } else if (const FaultRow* jump = row_at(record.time_us, id, "jumping_counter")) {
        expected = (sender + static_cast<unsigned>(jump->detail)) % 15U;
      }
      sender = expected;
      if (kinds.count("out_of_range") != 0U) {
        EXPECT_EQ(counter_of(record), 15U) << record.time_us;
        EXPECT_TRUE(crc_ok(record));
        e2e::P1Receiver receiver(static_cast<std::uint16_t>(id));
        EXPECT_EQ(receiver.check(record.frame.data.data(), 8), e2e::P1Status::kInvalidCounter);
      } else {
        EXPECT_EQ(counter_of(record), expected) << record.time_us;
      }
    }
  }
}

TEST_F(FaultRun, RepeatedAndJumpingCountersAreWhatTheReceiverSees) {
  for (const std::uint32_t id : {0x0D0U, 0x0B1U}) {
    const auto records = records_of(id);
    e2e::P1Receiver receiver(static_cast<std::uint16_t>(id));
    for (const canlog::LogRecord& record : records) {
      const e2e::P1Status status = receiver.check(record.frame.data.data(), record.frame.len);
      const std::set<std::string> kinds = kinds_at(record.time_us, id);
      if (kinds.count("repeated_counter") != 0U) {
        EXPECT_EQ(status, e2e::P1Status::kRepeated);
      } else if (kinds.count("jumping_counter") != 0U) {
        EXPECT_EQ(status, e2e::P1Status::kWrongSequence);  // delta 5 > 3
      } else {
        EXPECT_TRUE(e2e::p1_accepted(status)) << e2e::to_string(status) << " at " << record.time_us;
      }
    }
  }
}

TEST_F(FaultRun, SnaFramesCarryTheSnaCodes) {
  std::size_t sna_frames = 0;
  for (const canlog::LogRecord& record : records_of(0x0F0)) {
    can::INS_Velocity::Raw raw{};
    ASSERT_EQ(can::INS_Velocity::unpack(raw, record.frame.data.data(), record.frame.len), 0);
    const bool sna = kinds_at(record.time_us, 0x0F0).count("sna") != 0U;
    EXPECT_EQ(can::INS_Velocity::INS_Vx::is_sna(raw.INS_Vx), sna) << record.time_us;
    EXPECT_EQ(can::INS_Velocity::INS_Vy::is_sna(raw.INS_Vy), sna) << record.time_us;
    EXPECT_EQ(raw.INS_Qf, 3U);
    sna_frames += sna ? 1U : 0U;
  }
  EXPECT_EQ(sna_frames, 3U);
  // No other frame carries an SNA code.
  for (const canlog::LogRecord& record : records_of(0x0C0)) {
    can::ESC_VehicleDynamics::Raw raw{};
    can::ESC_VehicleDynamics::unpack(raw, record.frame.data.data(), record.frame.len);
    EXPECT_FALSE(can::ESC_VehicleDynamics::VDY_YawRate::is_sna(raw.VDY_YawRate));
    EXPECT_FALSE(can::ESC_VehicleDynamics::VDY_LatAccel::is_sna(raw.VDY_LatAccel));
  }
}

TEST_F(FaultRun, OutOfRangeFramesCarryCodesOutsideTheDbcRangeThatAreNotSna) {
  std::size_t flagged = 0;
  for (const canlog::LogRecord& record : records_of(0x0E0)) {
    can::PT_WheelTorques::Raw raw{};
    can::PT_WheelTorques::unpack(raw, record.frame.data.data(), record.frame.len);
    const bool out_of_range = kinds_at(record.time_us, 0x0E0).count("out_of_range") != 0U;
    using Counter = can::PT_WheelTorques::PT_WheelTorques_Counter;
    EXPECT_EQ(!Counter::is_in_range(raw.PT_WheelTorques_Counter), out_of_range);
    EXPECT_FALSE(Counter::is_sna(raw.PT_WheelTorques_Counter));
    // The torques have no free code (raw -2047..2047 plus SNA -2048) and stay in range.
    EXPECT_TRUE(can::PT_WheelTorques::WhlTq_FL::is_in_range(raw.WhlTq_FL));
    flagged += out_of_range ? 1U : 0U;
  }
  EXPECT_EQ(flagged, 2U);
}

TEST_F(FaultRun, DegradedQualityLowersTheQualifiers) {
  std::size_t degraded = 0;
  for (const canlog::LogRecord& record : records_of(0x0B0)) {
    can::ESC_WheelSpeeds_F::Raw raw{};
    can::ESC_WheelSpeeds_F::unpack(raw, record.frame.data.data(), record.frame.len);
    const bool flagged = kinds_at(record.time_us, 0x0B0).count("degraded_quality") != 0U;
    EXPECT_EQ(raw.WhlSpd_FL_Qf, flagged ? 2U : 3U);
    EXPECT_EQ(raw.WhlSpd_FR_Qf, flagged ? 2U : 3U);
    degraded += flagged ? 1U : 0U;
  }
  EXPECT_EQ(degraded, 2U);
}

TEST_F(FaultRun, JitteredFramesArriveLateByTheListedDelay) {
  std::int64_t largest = 0;
  for (const canlog::LogRecord& record : records_of(0x0C0)) {
    const FaultRow* row = row_at(record.time_us, 0x0C0, "timestamp_jitter");
    const std::int64_t extra = row != nullptr ? row->detail : 0;
    EXPECT_GE(extra, 0);
    EXPECT_LE(extra, 3000);
    const std::int64_t base = record.time_us - extra;
    const std::int64_t delay = base - nominal_of(0x0C0, base);
    EXPECT_GE(delay, bus_delay_us(0x0C0));
    EXPECT_LE(delay, bus_delay_us(0x0C0) + kJitterUs);
    if (row != nullptr) {
      EXPECT_GE(nominal_of(0x0C0, base), 2000000);
      EXPECT_LT(nominal_of(0x0C0, base), 2200000);
    }
    largest = std::max(largest, extra);
  }
  EXPECT_GT(largest, 1000);  // 20 draws from [0, 3000] us
}

TEST_F(FaultRun, ExactlyOneTimestampGoesBackwards) {
  EXPECT_EQ(read_->backwards_timestamps, 1U);
  const auto backwards = rows_of("backwards_timestamp");
  ASSERT_EQ(backwards.size(), 1U);
  const auto& records = read_->records;
  for (std::size_t i = 1; i < records.size(); ++i) {
    if (records[i].time_us < records[i - 1].time_us) {
      EXPECT_EQ(records[i].time_us, backwards[0].time_us);
      EXPECT_EQ(records[i].frame.id, backwards[0].id);
      EXPECT_EQ(records[i - 1].time_us - records[i].time_us, backwards[0].detail);
      EXPECT_EQ(backwards[0].detail, 5000);
      // The line before is the last one before 2.4 s; the input frames leave at most 10 ms apart.
      EXPECT_GE(records[i - 1].time_us, 2400000 - 10000);
      EXPECT_LT(records[i - 1].time_us, 2400000);
    }
  }
}

TEST_F(FaultRun, FloodFramesUseOnlyTheUnrelatedIdentifiers) {
  std::size_t flood = 0;
  std::set<std::uint32_t> ids;
  for (const canlog::LogRecord& record : read_->records) {
    if (is_input(record.frame.id)) {
      continue;
    }
    EXPECT_GE(record.frame.id, 0x100U);
    EXPECT_LE(record.frame.id, 0x1FFU);
    EXPECT_GE(record.time_us, 2600000);
    EXPECT_LT(record.time_us, 2700000);
    ids.insert(record.frame.id);
    ++flood;
  }
  EXPECT_EQ(flood, 200U);
  EXPECT_EQ(ids.size(), 200U);  // 0x100 .. 0x1C7 once each
}

TEST_F(FaultRun, FramesAreClassicalAndEveryCycleIsSent) {
  for (const canlog::LogRecord& record : read_->records) {
    EXPECT_EQ(record.frame.len, 8U);
    EXPECT_EQ(record.frame.flags, 0U);
  }
  // 0 .. 3 s inclusive: 301 cycles from offset 0, 300 from a later offset.
  EXPECT_EQ(records_of(0x0B1).size(), 301U);
  EXPECT_EQ(records_of(0x0C0).size(), 300U);
  EXPECT_EQ(records_of(0x0D0).size(), 300U);
  EXPECT_EQ(records_of(0x0E0).size(), 300U);
  EXPECT_EQ(records_of(0x0F0).size(), 300U);
}

TEST(SimRun, NoFaultsGivesAHealthyBus) {
  RunOptions options;
  options.faults = false;
  const RunText text = run_text(scenario_from(kFaultScenario), options);
  EXPECT_EQ(text.faults, "time_s,frame_id,kind,detail\n");
  const test::ReadLog read = read_log(text.log);
  EXPECT_EQ(read.backwards_timestamps, 0U);
  std::map<std::uint32_t, e2e::P1Receiver> receivers;
  for (const std::uint32_t id : kInputIds) {
    receivers.emplace(id, e2e::P1Receiver(static_cast<std::uint16_t>(id)));
  }
  for (const canlog::LogRecord& record : read.records) {
    ASSERT_TRUE(is_input(record.frame.id));
    const e2e::P1Status status =
        receivers.at(record.frame.id).check(record.frame.data.data(), record.frame.len);
    EXPECT_TRUE(status == e2e::P1Status::kOk || status == e2e::P1Status::kOkInitial)
        << e2e::to_string(status);
  }
}

TEST(SimRun, OptionalFramesAreSentOnlyWhenSwitchedOn) {
  Scenario scenario = scenario_from(kFaultScenario);
  scenario.faults.clear();
  scenario.frames_enabled[index_of(InputMessage::kWheelTorques)] = false;
  scenario.frames_enabled[index_of(InputMessage::kInsVelocity)] = false;
  std::set<std::uint32_t> ids;
  for (const canlog::LogRecord& record : read_log(run_text(scenario).log).records) {
    ids.insert(record.frame.id);
  }
  EXPECT_EQ(ids, (std::set<std::uint32_t>{0x0B0, 0x0B1, 0x0C0, 0x0D0}));
}

TEST(SimRun, TruthCsvHasUnitsAndOneRowPerTenMilliseconds) {
  const RunText text = run_text(scenario_from(kFaultScenario));
  const std::string header = text.truth.substr(0, text.truth.find('\n'));
  EXPECT_EQ(
      header,
      "time [s],mu_peak_FL [-],mu_peak_FR [-],mu_peak_RL [-],mu_peak_RR [-],kappa_FL [-],kappa_FR [-],"
      "kappa_RL [-],kappa_RR [-],alpha_FL [rad],alpha_FR [rad],alpha_RL [rad],alpha_RR [rad],Fz_FL [N],"
      "Fz_FR [N],Fz_RL [N],Fz_RR [N],Fx_FL [N],Fx_FR [N],Fx_RL [N],Fx_RR [N],Fy_FL [N],Fy_FR [N],Fy_RL [N],"
      "Fy_RR [N],wheel_speed_FL [m/s],wheel_speed_FR [m/s],wheel_speed_RL [m/s],wheel_speed_RR [m/s],vx "
      "[m/s],"
      "vy [m/s],yaw_rate [rad/s],ax [m/s^2],ay [m/s^2],steering_wheel_angle [rad],x [m],y [m]");
  const Truth truth = parse_truth(text.truth);
  ASSERT_EQ(truth.rows.size(), 301U);
  for (std::size_t i = 0; i < truth.rows.size(); ++i) {
    EXPECT_NEAR(truth.rows[i][0], 0.01 * static_cast<double>(i), 1e-9);
    EXPECT_EQ(truth.rows[i][truth.column.at("mu_peak_RR")], 0.8);
    EXPECT_EQ(truth.rows[i].size(), 37U);
  }
  // Sum of the wheel loads is the weight (flat road, no aerodynamic lift): 1412 kg.
  const auto& last = truth.rows.back();
  const double load = last[truth.column.at("Fz_FL")] + last[truth.column.at("Fz_FR")] +
                      last[truth.column.at("Fz_RL")] + last[truth.column.at("Fz_RR")];
  EXPECT_NEAR(load, 1412.0 * 9.80665, 1.0);
}

// Straight braking 100 -> 60 km/h, sensors without noise and bias unless a test sets them.
std::string braking_scenario(const std::string& sensors) {
  return std::string(R"({
    "name": "quantisation", "description": "braking", "seed": 5,
    "duration": {"value": 6, "unit": "s"},
    "road": {"mu": 0.9},
    "driver": {"initial_speed": {"value": 100, "unit": "km/h"},
               "speed_profile": [{"time": {"value": 0, "unit": "s"}, "speed": {"value": 100, "unit": "km/h"}},
                                 {"time": {"value": 1, "unit": "s"}, "speed": {"value": 100, "unit": "km/h"}},
                                 {"time": {"value": 5, "unit": "s"}, "speed": {"value": 60, "unit": "km/h"}}],
               "steering": {"type": "path", "path": {"type": "pieces", "pieces": [
                 {"type": "straight", "length": {"value": 200, "unit": "m"}}]}}},
    "frames": {"PT_WheelTorques": false, "INS_Velocity": false},
    "sensors": )") +
         sensors + "}";
}

const char* const kNoiselessSensors = R"({
  "wheel_speed": {"noise_std": {"value": 0, "unit": "km/h"}, "bias": {"value": 0, "unit": "km/h"}},
  "yaw_rate": {"noise_std": {"value": 0, "unit": "deg/s"}, "bias": {"value": 0, "unit": "deg/s"}},
  "lat_accel": {"noise_std": {"value": 0, "unit": "m/s^2"}, "bias": {"value": 0, "unit": "m/s^2"}},
  "long_accel": {"noise_std": {"value": 0, "unit": "m/s^2"}, "bias": {"value": 0, "unit": "m/s^2"}},
  "steering_angle": {"noise_std": {"value": 0, "unit": "deg"}, "bias": {"value": 0, "unit": "deg"}}
})";

struct Residuals {
  std::vector<double> values;
  double mean() const {
    double sum = 0.0;
    for (const double v : values) {
      sum += v;
    }
    return sum / static_cast<double>(values.size());
  }
  double deviation() const {
    const double m = mean();
    double sum = 0.0;
    for (const double v : values) {
      sum += (v - m) * (v - m);
    }
    return std::sqrt(sum / static_cast<double>(values.size()));
  }
  double largest() const {
    double largest = 0.0;
    for (const double v : values) {
      largest = std::max(largest, std::fabs(v));
    }
    return largest;
  }
};

// Linear interpolation between the 10 ms truth rows is exact to (1/8) |second difference| at the
// midpoint; where the wheel speed changes fast (the first milliseconds, brake onset) it is not, so
// residuals are only taken where the second differences around the sample (in the CAN unit, `to_can`
// times the SI value) stay below `limit`; the interpolation error is then below limit / 8.
bool smooth_at(const Truth& truth, const std::string& column, double sample_s, double to_can, double limit) {
  const std::size_t c = truth.column.at(column);
  const auto row = static_cast<std::size_t>(std::floor(sample_s / 0.01));
  if (row < 1U || row + 2U >= truth.rows.size()) {
    return false;
  }
  for (std::size_t k = row; k <= row + 1U; ++k) {
    const double second = truth.rows[k + 1U][c] - 2.0 * truth.rows[k][c] + truth.rows[k - 1U][c];
    if (std::fabs(second) * to_can > limit) {
      return false;
    }
  }
  return true;
}

// Decoded wheel speed [km/h] minus the truth at the sample time (nominal send time - 5 ms latency), scaled
// by 1 + radius_error, per wheel FL, FR, RL, RR, where the truth is smooth.
std::array<Residuals, 4> wheel_speed_residuals(const RunText& text,
                                               const std::array<double, 4>& radius_error) {
  const Truth truth = parse_truth(text.truth);
  const char* const names[4] = {"wheel_speed_FL", "wheel_speed_FR", "wheel_speed_RL", "wheel_speed_RR"};
  std::array<Residuals, 4> residuals;
  for (const canlog::LogRecord& record : read_log(text.log).records) {
    if (record.frame.id != 0x0B0U && record.frame.id != 0x0B1U) {
      continue;
    }
    const bool front = record.frame.id == 0x0B0U;
    // Same layout front and rear: speeds at 16|16 and 32|16 (0.01 km/h), directions at 48|2 and 50|2.
    can::ESC_WheelSpeeds_F::Raw raw{};
    can::ESC_WheelSpeeds_F::unpack(raw, record.frame.data.data(), record.frame.len);
    const double sample_s = static_cast<double>(nominal_of(record.frame.id, record.time_us) - 5000) * 1e-6;
    const std::size_t left = front ? 0U : 2U;
    const double decoded[2] = {raw.WhlSpd_FL * 0.01, raw.WhlSpd_FR * 0.01};
    const unsigned directions[2] = {raw.WhlDir_FL, raw.WhlDir_FR};
    for (std::size_t side = 0; side < 2; ++side) {
      const std::size_t wheel = left + side;
      EXPECT_EQ(directions[side], 1U);
      if (smooth_at(truth, names[wheel], sample_s, 3.6, 0.002)) {
        const double true_kmh = truth.at(names[wheel], sample_s) * 3.6 * (1.0 + radius_error[wheel]);
        residuals[wheel].values.push_back(decoded[side] - true_kmh);
      }
    }
  }
  return residuals;
}

TEST(SimRun, QuantisationEqualsTheDbcScaling) {
  const RunText text = run_text(scenario_from(braking_scenario(kNoiselessSensors)));
  for (const Residuals& wheel : wheel_speed_residuals(text, {})) {
    // Most of the run is smooth enough to compare (600 frames per wheel).
    ASSERT_GT(wheel.values.size(), 450U);
    // Round to nearest at 0.01 km/h: within half a step (plus 0.00025 for the interpolation of the truth),
    // spread like a uniform error of one step, std 0.01 / sqrt(12).
    EXPECT_LE(wheel.largest(), 0.005 + 0.00025);
    EXPECT_GT(wheel.largest(), 0.004);
    EXPECT_NEAR(wheel.deviation(), 0.01 / std::sqrt(12.0), 0.0004);
    EXPECT_NEAR(wheel.mean(), 0.0, 0.0005);
  }
  // The yaw rate (0.005 deg/s) and lateral acceleration (0.001 m/s^2) of ESC_VehicleDynamics: 1 ms send
  // offset, 5 ms latency.
  const Truth truth = parse_truth(text.truth);
  Residuals yaw;
  Residuals lateral;
  for (const canlog::LogRecord& record : read_log(text.log).records) {
    if (record.frame.id != 0x0C0U) {
      continue;
    }
    can::ESC_VehicleDynamics::Raw raw{};
    can::ESC_VehicleDynamics::unpack(raw, record.frame.data.data(), record.frame.len);
    const double sample_s = static_cast<double>(nominal_of(0x0C0, record.time_us) - 5000) * 1e-6;
    if (smooth_at(truth, "yaw_rate", sample_s, 57.29577951308232, 0.002)) {
      yaw.values.push_back(raw.VDY_YawRate * 0.005 - truth.at("yaw_rate", sample_s) * 57.29577951308232);
    }
    if (smooth_at(truth, "ay", sample_s, 1.0, 0.0004)) {
      lateral.values.push_back(raw.VDY_LatAccel * 0.001 - truth.at("ay", sample_s));
    }
  }
  ASSERT_GT(yaw.values.size(), 300U);
  ASSERT_GT(lateral.values.size(), 300U);
  EXPECT_LE(yaw.largest(), 0.0025 + 0.00025);
  EXPECT_LE(lateral.largest(), 0.0005 + 0.00005);
}

TEST(SimRun, WheelSpeedFramesCarryTheTruthWithTheConfiguredNoise) {
  // Default sensors: 0.03 km/h noise, no bias; rolling-radius errors of +1 % FL and -2 % RR.
  const RunText text = run_text(
      scenario_from(braking_scenario(R"({"rolling_radius_error": {"value": [1, 0, 0, -2], "unit": "%"}})")));
  const std::array<Residuals, 4> residuals = wheel_speed_residuals(text, {0.01, 0.0, 0.0, -0.02});
  for (const Residuals& wheel : residuals) {
    // Noise and quantisation add: sqrt(0.03^2 + 0.01^2 / 12) = 0.03014; the > 450 samples per wheel give a
    // standard error of at most 0.001 on the deviation and 0.0014 on the mean.
    EXPECT_NEAR(wheel.deviation(), 0.03014, 0.005);  // five standard errors
    EXPECT_NEAR(wheel.mean(), 0.0, 0.007);
    EXPECT_LE(wheel.largest(), 5.0 * 0.03 + 0.007);
  }
  // Without the radius errors in the comparison, FL reads 1 % fast and RR 2 % slow: at 60..100 km/h that
  // is 0.6..1 km/h and 1.2..2 km/h.
  const std::array<Residuals, 4> naive = wheel_speed_residuals(text, {});
  EXPECT_GT(naive[0].mean(), 0.6);
  EXPECT_LT(naive[0].mean(), 1.0);
  EXPECT_LT(naive[3].mean(), -1.2);
  EXPECT_GT(naive[3].mean(), -2.0);
}

TEST(SimRun, WheelDirectionFollowsTheTruthWhenReversing) {
  const Scenario scenario =
      parse_scenario_file(std::string(MU_SCENARIO_LIBRARY_DIR) + "/low_speed_manoeuvring.json");
  const RunText text = run_text(scenario);
  const Truth truth = parse_truth(text.truth);
  std::map<unsigned, std::size_t> seen;
  for (const canlog::LogRecord& record : read_log(text.log).records) {
    if (record.frame.id != 0x0B1U) {
      continue;
    }
    can::ESC_WheelSpeeds_R::Raw raw{};
    can::ESC_WheelSpeeds_R::unpack(raw, record.frame.data.data(), record.frame.len);
    const double sample_s = static_cast<double>(nominal_of(0x0B1, record.time_us) - 5000) * 1e-6;
    const double speed = truth.at("wheel_speed_RL", sample_s);
    // 0.1 km/h standstill threshold; stay clear of it where the interpolated truth is ambiguous.
    if (std::fabs(speed) < 0.02) {
      EXPECT_EQ(raw.WhlDir_RL, 0U) << sample_s;
      EXPECT_EQ(raw.WhlSpd_RL, 0U);
    } else if (std::fabs(speed) > 0.05) {
      EXPECT_EQ(raw.WhlDir_RL, speed > 0.0 ? 1U : 2U) << sample_s;
    }
    ++seen[raw.WhlDir_RL];
  }
  EXPECT_GT(seen[0], 100U);  // standing at the start, in the middle and at the end
  EXPECT_GT(seen[1], 100U);
  EXPECT_GT(seen[2], 100U);
  EXPECT_EQ(seen.count(3), 0U);
}

TEST(SimRun, TenMinuteCruiseRunsAtLeastFiftyTimesRealTime) {
#if !defined(__OPTIMIZE__) || defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "timing is only meaningful in an optimised build without sanitizers";
#else
  const Scenario scenario =
      parse_scenario_file(std::string(MU_SCENARIO_LIBRARY_DIR) + "/highway_cruise_10min.json");
  const std::clock_t start = std::clock();
  const RunText text = run_text(scenario);
  const double cpu_s = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  // CPU time rather than wall time: the check must not depend on what else the machine is running.
  EXPECT_LE(cpu_s, scenario.duration_s / 50.0);
  EXPECT_GT(text.log.size(), 10000000U);
  RecordProperty("cpu_seconds", std::to_string(cpu_s));
#endif
}

}  // namespace
}  // namespace mu::sim
