// Reading the evaluator's inputs: CSV columns by name (and the errors when one is missing), the truth,
// an output log encoded here through the generated codec and E2E, the fault CSV; and the results table.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "can_dbc/e2e_p1.hpp"
#include "eval/csv_table.hpp"
#include "eval/fault_list.hpp"
#include "eval/output_log.hpp"
#include "eval/results.hpp"
#include "eval/truth_series.hpp"
#include "hal/byte_stream.hpp"
#include "hal/candump_log.hpp"
#include "mu_ecu_dbc.hpp"

namespace {

using namespace mu::eval;

std::vector<std::string> collect;
const WarningSink kCollect = [](const std::string& message) { collect.push_back(message); };

// A truth header in a column order of its own, with units, plus a column the evaluator does not know.
std::string truth_header() {
  std::string header = "extra [x],time [s]";
  for (const char* stem : {"Fy", "Fx", "Fz", "alpha", "kappa", "mu_peak"}) {
    for (const char* wheel : {"RR", "RL", "FR", "FL"}) {
      header += std::string(",") + stem + "_" + wheel + " [u]";
    }
  }
  return header + "\n";
}

// Values by column: Fy_W = 10 + w, Fx_W = 20 + w, Fz_W = 4000, alpha_W = 0.01 w, kappa_W = -0.1,
// mu_peak_W = mu (w = 0 for FL .. 3 for RR).
std::string truth_row(double time, double mu) {
  std::string row = "7," + std::to_string(time);
  const char* wheels[] = {"RR", "RL", "FR", "FL"};
  for (int stem = 0; stem < 6; ++stem) {
    for (const char* wheel : wheels) {
      const int w = wheel[0] == 'F' ? (wheel[1] == 'L' ? 0 : 1) : (wheel[1] == 'L' ? 2 : 3);
      const double values[] = {10.0 + w, 20.0 + w, 4000.0, 0.01 * w, -0.1, mu};
      row += "," + std::to_string(values[stem]);
    }
  }
  return row + "\n";
}

TEST(Csv, ColumnsAreFoundByNameWithoutUnits) {
  const CsvTable table = CsvTable::parse("b [m],a\n1,2\n3,4\n", "t.csv", nullptr);
  EXPECT_EQ(table.column("a"), 1u);
  EXPECT_EQ(table.column("b"), 0u);
  ASSERT_EQ(table.rows(), 2u);
  EXPECT_EQ(*table.number(1, table.column("a")), 4.0);
  EXPECT_EQ(table.line_of(1), 3u);
}

TEST(Csv, MissingColumnErrorNamesTheColumnAndTheFile) {
  const CsvTable table = CsvTable::parse("time [s],kappa_FL\n0,0\n", "run_truth.csv", nullptr);
  try {
    table.column("mu_peak_FL");
    FAIL() << "no error";
  } catch (const EvalError& error) {
    EXPECT_EQ(std::string(error.what()), "run_truth.csv: missing column 'mu_peak_FL'");
  }
}

TEST(Csv, RowsWithTheWrongFieldCountAreReportedWithTheirLineAndSkipped) {
  collect.clear();
  const CsvTable table = CsvTable::parse("a,b\n1,2\n3\n\n5,6\n", "x.csv", kCollect);
  EXPECT_EQ(table.rows(), 2u);
  ASSERT_EQ(collect.size(), 1u);
  EXPECT_NE(collect[0].find("x.csv:3:"), std::string::npos) << collect[0];
}

TEST(Truth, ColumnsAreReadByNameInAnyOrder) {
  const std::string text =
      truth_header() + truth_row(0.0, 0.85) + truth_row(0.01, 0.85) + truth_row(0.02, 0.3);
  const TruthSeries truth = read_truth(CsvTable::parse(text, "t.csv", nullptr), nullptr);
  ASSERT_EQ(truth.size(), 3u);
  EXPECT_DOUBLE_EQ(truth.time[1], 0.01);
  for (std::size_t w = 0; w < kWheels; ++w) {
    EXPECT_DOUBLE_EQ(truth.fy[w][0], 10.0 + static_cast<double>(w));
    EXPECT_DOUBLE_EQ(truth.fx[w][0], 20.0 + static_cast<double>(w));
    EXPECT_DOUBLE_EQ(truth.alpha[w][0], 0.01 * static_cast<double>(w));
    EXPECT_DOUBLE_EQ(truth.kappa[w][0], -0.1);
    EXPECT_DOUBLE_EQ(truth.mu[w][2], 0.3);
  }
  // Utilisation of FL at row 0: hypot(20, 10) / (0.85 * 4000); RR has the largest forces.
  EXPECT_NEAR(max_utilisation(truth)[0], std::hypot(23.0, 13.0) / (0.85 * 4000.0), 1e-12);
}

TEST(Truth, UtilisationCountsOnlyWheelsWithSlipAboveTheFloors) {
  // Every kappa is -0.1, alpha is 0, 0.01, 0.02, 0.03 rad for FL..RR; RR carries the largest force.
  const std::string text = truth_header() + truth_row(0.0, 0.85) + truth_row(0.01, 0.85);
  const TruthSeries truth = read_truth(CsvTable::parse(text, "t.csv", nullptr), nullptr);
  EXPECT_NEAR(max_utilisation(truth, 0.5, 0.025)[0], std::hypot(23.0, 13.0) / (0.85 * 4000.0), 1e-12);
  EXPECT_NEAR(max_utilisation(truth, 0.5, 0.015)[0], std::hypot(23.0, 13.0) / (0.85 * 4000.0), 1e-12);
  EXPECT_EQ(max_utilisation(truth, 0.5, 0.035)[0], 0.0);
  EXPECT_NEAR(max_utilisation(truth, 0.05, 1.0)[0], std::hypot(23.0, 13.0) / (0.85 * 4000.0), 1e-12);
}

TEST(Truth, MissingWheelColumnIsAnError) {
  std::string text = truth_header();
  const std::size_t at = text.find("Fz_RL [u]");
  text.replace(at, 2, "FZ");
  try {
    read_truth(CsvTable::parse(text + truth_row(0.0, 0.5) + truth_row(0.01, 0.5), "t.csv", nullptr), nullptr);
    FAIL() << "no error";
  } catch (const EvalError& error) {
    EXPECT_EQ(std::string(error.what()), "t.csv: missing column 'Fz_RL'");
  }
}

TEST(Truth, BadValuesAndNonIncreasingTimesAreSkippedWithALineNumber) {
  collect.clear();
  std::string worse = truth_row(0.03, 0.5);
  worse.replace(worse.rfind(','), std::string::npos, ",abc\n");
  const std::string text = truth_header() + truth_row(0.0, 0.5) + truth_row(0.01, 0.5) + worse +
                           truth_row(0.01, 0.5) + truth_row(0.04, 0.5);
  const TruthSeries truth = read_truth(CsvTable::parse(text, "t.csv", kCollect), kCollect);
  EXPECT_EQ(truth.size(), 3u);
  ASSERT_EQ(collect.size(), 2u);
  EXPECT_NE(collect[0].find("t.csv:4: column 'mu_peak_FL'"), std::string::npos) << collect[0];
  EXPECT_NE(collect[1].find("t.csv:5: time does not increase"), std::string::npos) << collect[1];
}

TEST(Truth, ReferenceChoices) {
  TruthSeries truth;
  truth.time = {0.0};
  truth.mu = {{{0.3}, {0.8}, {0.3}, {0.8}}};
  EXPECT_DOUBLE_EQ(reference_mu(truth, TruthReference::kMean)[0], 0.55);
  EXPECT_DOUBLE_EQ(reference_mu(truth, TruthReference::kHighSide)[0], 0.8);
  EXPECT_DOUBLE_EQ(reference_mu(truth, TruthReference::kLowSide)[0], 0.3);
  EXPECT_DOUBLE_EQ(reference_mu(truth, TruthReference::kFrontLeft)[0], 0.3);
}

TEST(Truth, InterpolationIsLinearAndHeldAtTheEnds) {
  const std::vector<double> t = {0.0, 1.0, 2.0};
  const std::vector<double> y = {0.0, 10.0, 30.0};
  EXPECT_DOUBLE_EQ(interpolate(t, y, 0.25), 2.5);
  EXPECT_DOUBLE_EQ(interpolate(t, y, 1.5), 20.0);
  EXPECT_DOUBLE_EQ(interpolate(t, y, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(interpolate(t, y, 5.0), 30.0);
}

// --- output log ------------------------------------------------------------------------------------

class LogBuilder {
 public:
  template <typename Message>
  void add(std::int64_t time_us, const typename Message::Raw& raw, std::uint8_t counter,
           std::uint8_t crc_xor = 0) {
    mu::canlog::LogRecord record{};
    record.time_us = time_us;
    record.interface = {'c', 'a', 'n', '0'};
    record.frame.id = Message::kFrameId;
    record.frame.len = static_cast<std::uint8_t>(Message::kLength);
    Message::pack(record.frame.data.data(), record.frame.data.size(), raw);
    mu::e2e::p1_protect(record.frame.data.data(), Message::kLength, Message::kE2eDataId, counter);
    record.frame.data[0] = static_cast<std::uint8_t>(record.frame.data[0] ^ crc_xor);
    char line[mu::canlog::kMaxFormattedLength];
    const std::size_t length = mu::canlog::format_line(record, line, sizeof(line));
    text_.append(line, length);
  }
  void add_line(const std::string& line) { text_ += line + "\n"; }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

mu::can::MUE_RoadFriction::Raw road_friction(std::uint8_t status, double mu, double lower, double upper,
                                             double excitation) {
  using M = mu::can::MUE_RoadFriction;
  M::Raw raw = M::init();
  raw.MUE_Status = status;
  raw.MUE_MuPeak = M::MUE_MuPeak::encode(mu);
  raw.MUE_MuLower = M::MUE_MuLower::encode(lower);
  raw.MUE_MuUpper = M::MUE_MuUpper::encode(upper);
  raw.MUE_Excitation = M::MUE_Excitation::encode(excitation);
  raw.MUE_Source = 1;
  raw.MUE_RoadClass = 1;
  return raw;
}

OutputLog read_text(const std::string& text, const WarningSink& warn = nullptr, double offset = 0.0) {
  mu::hal::MemoryByteSource source(text.data(), text.size());
  OutputLogOptions options;
  options.warn = warn;
  options.time_offset = offset;
  return read_output_log(source, "out.log", options);
}

TEST(OutputLog, RoadFrictionFramesDecodeToTheirPhysicalValues) {
  LogBuilder log;
  log.add<mu::can::MUE_RoadFriction>(1000000, road_friction(3, 0.853, 0.801, 0.904, 42.0), 0);
  mu::can::MUE_RoadFriction::Raw sna = mu::can::MUE_RoadFriction::init();
  sna.MUE_Status = 1;
  log.add<mu::can::MUE_RoadFriction>(1010000, sna, 1);
  const OutputLog out = read_text(log.text());
  ASSERT_EQ(out.road_friction.size(), 2u);
  const RoadFrictionSample& s = out.road_friction[0];
  EXPECT_DOUBLE_EQ(s.time, 1.0);
  EXPECT_EQ(s.status, 3u);
  EXPECT_TRUE(s.valid());
  EXPECT_NEAR(s.mu, 0.853, 1e-12);
  EXPECT_NEAR(s.lower, 0.801, 1e-12);
  EXPECT_NEAR(s.upper, 0.904, 1e-12);
  EXPECT_NEAR(s.excitation, 42.0, 1e-12);
  EXPECT_EQ(s.source, 1u);
  const RoadFrictionSample& n = out.road_friction[1];
  EXPECT_EQ(n.status, 1u);
  EXPECT_TRUE(std::isnan(n.mu) && std::isnan(n.lower) && std::isnan(n.upper) && std::isnan(n.excitation));
  EXPECT_EQ(out.e2e_errors, 0u);
}

TEST(OutputLog, WheelFramesDecodePerWheelWithSna) {
  using L = mu::can::MUE_WheelMuLong;
  L::Raw raw = L::init();
  raw.MUE_MuX_FL = L::MUE_MuX_FL::encode(0.31);
  raw.MUE_MuX_FR = L::MUE_MuX_FR::encode(0.32);
  raw.MUE_MuX_RL = L::MUE_MuX_RL::kSna;
  raw.MUE_MuX_RR = L::MUE_MuX_RR::encode(0.34);
  LogBuilder log;
  log.add<L>(20000, raw, 0);
  const OutputLog out = read_text(log.text());
  ASSERT_EQ(out.wheel_mu.size(), 1u);
  EXPECT_FALSE(out.wheel_mu[0].lateral);
  EXPECT_NEAR(out.wheel_mu[0].mu[0], 0.31, 1e-12);
  EXPECT_NEAR(out.wheel_mu[0].mu[1], 0.32, 1e-12);
  EXPECT_TRUE(std::isnan(out.wheel_mu[0].mu[2]));
  EXPECT_NEAR(out.wheel_mu[0].mu[3], 0.34, 1e-12);
}

TEST(OutputLog, E2eRejectionsAreCountedAndNotUsed) {
  LogBuilder log;
  const auto raw = road_friction(3, 0.5, 0.4, 0.6, 10.0);
  log.add<mu::can::MUE_RoadFriction>(0, raw, 0);
  log.add<mu::can::MUE_RoadFriction>(10000, raw, 1, 0x40);  // wrong CRC
  log.add<mu::can::MUE_RoadFriction>(20000, raw, 1);        // the lost counter value again: accepted
  log.add<mu::can::MUE_RoadFriction>(30000, raw, 1);        // repeated counter
  log.add<mu::can::MUE_RoadFriction>(40000, raw, 9);        // jump of 8: wrong sequence
  const OutputLog out = read_text(log.text());
  EXPECT_EQ(out.e2e_errors, 3u);
  ASSERT_EQ(out.road_friction.size(), 2u);
  EXPECT_DOUBLE_EQ(out.road_friction[1].time, 0.02);
  EXPECT_EQ(out.frames_per_id.at(0x300), 5u);
}

TEST(OutputLog, MalformedLinesAreReportedWithTheirNumberAndOtherIdsCounted) {
  collect.clear();
  LogBuilder log;
  log.add<mu::can::MUE_RoadFriction>(0, road_friction(3, 0.5, 0.4, 0.6, 10.0), 0);
  log.add_line("(0000000000.010000) can0 0B0#zz");
  log.add_line("(0000000000.020000) can0 0B0#0011223344556677");
  const OutputLog out = read_text(log.text(), kCollect, 0.0);
  EXPECT_EQ(out.malformed_lines, 1u);
  ASSERT_EQ(collect.size(), 1u);
  EXPECT_NE(collect[0].find("out.log:2:"), std::string::npos) << collect[0];
  EXPECT_EQ(out.frames_per_id.at(0x0B0), 1u);
  EXPECT_EQ(out.road_friction.size(), 1u);
}

TEST(OutputLog, TimeOffsetIsSubtracted) {
  LogBuilder log;
  log.add<mu::can::MUE_RoadFriction>(1700000005000000, road_friction(3, 0.5, 0.4, 0.6, 10.0), 0);
  const OutputLog out = read_text(log.text(), nullptr, 1700000000.0);
  ASSERT_EQ(out.road_friction.size(), 1u);
  EXPECT_NEAR(out.road_friction[0].time, 5.0, 1e-6);
}

TEST(Faults, ReadByName) {
  const CsvTable table = CsvTable::parse(
      "time_s,frame_id,kind,detail\n15.000000,0x0B0,drop,0\n16.001000,0x0C0,bad_crc,64\n", "f.csv", nullptr);
  const std::vector<InjectedFault> faults = read_faults(table, nullptr);
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_DOUBLE_EQ(faults[1].time, 16.001);
  EXPECT_EQ(faults[1].kind, "bad_crc");
  EXPECT_EQ(faults[0].frame_id, "0x0B0");
}

// --- results -----------------------------------------------------------------------------------------

ResultRow example_row() {
  ResultRow r;
  r.scenario = "paper_straight_braking";
  r.road_mode = "consistent";
  r.estimator = "ecu";
  r.truth_reference = "mean";
  r.duration = 18.0;
  r.frames_road_friction = 1800;
  r.e2e_errors = 2;
  r.availability = 0.75;
  r.rmse = 0.012;
  r.bias = -0.004;
  r.max_error = 0.05;
  r.coverage = 0.9;
  r.false_valid = 0.0;
  r.wheel_rmse_x = 0.02;
  r.wheel_rmse_y = std::nan("");
  r.excitation_start = {EventTime::Kind::kTime, 3.01};
  r.fine_after_excitation = {EventTime::Kind::kTime, 0.8};
  r.coarse_after_excitation = {EventTime::Kind::kTime, 0.5};
  r.fine_after_steps = {{EventTime::Kind::kTime, 1.25}, {EventTime::Kind::kNever, 0.0}};
  r.coarse_after_steps = {{EventTime::Kind::kTime, 0.5}, {EventTime::Kind::kTime, 2.0}};
  return r;
}

TEST(Results, CsvRoundTrip) {
  const ResultRow row = example_row();
  const std::string text = csv_header() + to_csv(row);
  const std::vector<ResultRow> back = read_results(CsvTable::parse(text, "results.csv", nullptr));
  ASSERT_EQ(back.size(), 1u);
  const ResultRow& r = back[0];
  EXPECT_EQ(r.scenario, row.scenario);
  EXPECT_EQ(r.frames_road_friction, 1800u);
  EXPECT_EQ(r.e2e_errors, 2u);
  EXPECT_DOUBLE_EQ(r.rmse, 0.012);
  EXPECT_TRUE(std::isnan(r.wheel_rmse_y));
  EXPECT_EQ(r.fine_after_excitation.kind, EventTime::Kind::kTime);
  EXPECT_DOUBLE_EQ(r.fine_after_excitation.seconds, 0.8);
  ASSERT_EQ(r.fine_after_steps.size(), 2u);
  EXPECT_EQ(r.fine_after_steps[1].kind, EventTime::Kind::kNever);
  EXPECT_EQ(to_csv(r), to_csv(row));
}

TEST(Results, TargetsOfThePaperScenariosOnTheConsistentRoad) {
  ResultRow row = example_row();
  EXPECT_TRUE(target_misses(row).empty());
  row.fine_after_excitation = {EventTime::Kind::kTime, 1.2};
  row.rmse = 0.031;
  EXPECT_EQ(target_misses(row).size(), 2u);
  row.road_mode = "kiencke";  // the paper targets apply to mode (a) only
  EXPECT_TRUE(target_misses(row).empty());
  row.false_valid = 0.021;
  row.coverage = 0.84;
  EXPECT_EQ(target_misses(row).size(), 2u);
  row.coverage = std::nan("");  // never Valid: nothing to miss
  row.false_valid = std::nan("");
  EXPECT_TRUE(target_misses(row).empty());
}

TEST(Results, MergeReplacesTheSameRunAndSortGroupsScenarios) {
  std::vector<ResultRow> rows;
  ResultRow a = example_row();
  ResultRow b = example_row();
  b.estimator = "baseline";
  ResultRow c = example_row();
  c.scenario = "iso7401_step_steer";
  merge_row(rows, a);
  merge_row(rows, b);
  merge_row(rows, c);
  a.rmse = 0.5;
  merge_row(rows, a);
  ASSERT_EQ(rows.size(), 3u);
  sort_rows(rows);
  EXPECT_EQ(rows[0].scenario, "iso7401_step_steer");
  EXPECT_EQ(rows[1].estimator, "baseline");
  EXPECT_DOUBLE_EQ(rows[2].rmse, 0.5);
  const std::string table = markdown_table(rows);
  EXPECT_NE(table.find("| paper_straight_braking | consistent | ecu | 75.0 | 0.500 |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("**RMSE > 0.03**"), std::string::npos) << table;
}

TEST(Results, WorstOfStepTimes) {
  EXPECT_EQ(worst({}).kind, EventTime::Kind::kNotApplicable);
  EXPECT_DOUBLE_EQ(worst({{EventTime::Kind::kTime, 0.3}, {EventTime::Kind::kTime, 0.9}}).seconds, 0.9);
  EXPECT_EQ(worst({{EventTime::Kind::kTime, 0.3}, {EventTime::Kind::kNever, 0.0}}).kind,
            EventTime::Kind::kNever);
}

}  // namespace
