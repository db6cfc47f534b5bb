// mu_eval as a program: a truth CSV and an output log written here (frames encoded through the codec and
// E2E) go in; results.csv and results.md come out with the values the closed forms give; --append adds
// rows; a missing truth column is an error naming the column and the file.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "can_dbc/e2e_p1.hpp"
#include "eval/csv_table.hpp"
#include "eval/results.hpp"
#include "hal/candump_log.hpp"
#include "mu_ecu_dbc.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mu::eval;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// 10 s of truth: mu 0.8 on every wheel, excitation (utilisation 0.2) from 2 s on.
void write_truth(const fs::path& path, const std::string& drop_column = "") {
  std::ofstream out(path);
  std::string header = "time [s]";
  for (const char* stem : {"mu_peak", "kappa", "alpha", "Fz", "Fx", "Fy"}) {
    for (const char* wheel : {"FL", "FR", "RL", "RR"}) {
      const std::string name = std::string(stem) + "_" + wheel;
      header += "," + (name == drop_column ? std::string("other") : name) + " [u]";
    }
  }
  out << header << "\n";
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    const double fx = t >= 2.0 - 1e-9 ? -0.2 * 0.8 * 4000.0 : 0.0;
    out << t;
    for (double value : {0.8, -0.01, 0.0, 4000.0, fx, 0.0}) {
      for (int w = 0; w < 4; ++w) {
        out << "," << value;
      }
    }
    out << "\n";
  }
}

// NotExcited until 2.5 s, then Valid at 0.78 with bounds [0.7, 0.9] (RMSE 0.02, coverage 1).
void write_log(const fs::path& path, double mu) {
  using M = mu::can::MUE_RoadFriction;
  std::ofstream out(path);
  for (int k = 0; k <= 1000; ++k) {
    M::Raw raw = M::init();
    const bool valid = k >= 250;
    raw.MUE_Status = valid ? 3 : 1;
    if (valid) {
      raw.MUE_MuPeak = M::MUE_MuPeak::encode(mu);
      raw.MUE_MuLower = M::MUE_MuLower::encode(0.7);
      raw.MUE_MuUpper = M::MUE_MuUpper::encode(0.9);
    }
    mu::canlog::LogRecord record{};
    record.time_us = 10000LL * k;
    record.interface = {'c', 'a', 'n', '0'};
    record.frame.id = M::kFrameId;
    record.frame.len = 8;
    M::pack(record.frame.data.data(), record.frame.data.size(), raw);
    mu::e2e::p1_protect(record.frame.data.data(), 8, M::kE2eDataId, static_cast<std::uint8_t>(k % 15));
    char line[mu::canlog::kMaxFormattedLength];
    out.write(line, static_cast<std::streamsize>(mu::canlog::format_line(record, line, sizeof(line))));
  }
  out << "garbage line\n";
}

class MuEvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test: ctest runs the tests of this fixture in parallel processes.
    dir_ = fs::path(::testing::TempDir()) / "mu_eval_cli_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  int run(const std::string& arguments, const char* program = MU_EVAL_EXE) {
    const std::string command = std::string(program) + " " + arguments + " > " + (dir_ / "stdout").string() +
                                " 2> " + (dir_ / "stderr").string();
    const int status = std::system(command.c_str());
    return WEXITSTATUS(status);
  }

  fs::path dir_;
};

TEST_F(MuEvalCli, ScoresALogEncodedThroughTheCodec) {
  write_truth(dir_ / "demo_consistent_truth.csv");
  write_log(dir_ / "demo_consistent.log", 0.78);
  ASSERT_EQ(run("--out-dir " + (dir_ / "out").string() + " --no-plots --truth " +
                (dir_ / "demo_consistent_truth.csv").string() + " --log " +
                (dir_ / "demo_consistent.log").string()),
            0)
      << read(dir_ / "stderr");
  const std::vector<ResultRow> rows =
      read_results(CsvTable::read_file((dir_ / "out" / "results.csv").string(), nullptr));
  ASSERT_EQ(rows.size(), 1u);
  const ResultRow& r = rows[0];
  EXPECT_EQ(r.scenario, "demo");
  EXPECT_EQ(r.road_mode, "consistent");
  EXPECT_EQ(r.estimator, "ecu");
  EXPECT_EQ(r.frames_road_friction, 1001u);
  EXPECT_EQ(r.malformed_lines, 1u);
  EXPECT_EQ(r.e2e_errors, 0u);
  EXPECT_NEAR(r.availability, 0.75, 1e-3);
  EXPECT_NEAR(r.rmse, 0.02, 1e-4);
  EXPECT_NEAR(r.bias, -0.02, 1e-4);
  EXPECT_NEAR(r.coverage, 1.0, 1e-4);
  EXPECT_NEAR(r.false_valid, 0.0, 1e-4);
  ASSERT_EQ(r.excitation_start.kind, EventTime::Kind::kTime);
  EXPECT_NEAR(r.excitation_start.seconds, 2.0, 1e-3);
  ASSERT_EQ(r.fine_after_excitation.kind, EventTime::Kind::kTime);
  EXPECT_NEAR(r.fine_after_excitation.seconds, 0.5, 1e-3);
  EXPECT_NE(read(dir_ / "stderr").find("demo_consistent.log:1002:"), std::string::npos)
      << read(dir_ / "stderr");
  const std::string table = read(dir_ / "out" / "results.md");
  EXPECT_NE(table.find("| demo | consistent | ecu | 75.0 | 0.020 |"), std::string::npos) << table;
  EXPECT_EQ(read(dir_ / "stdout"), table);
}

TEST_F(MuEvalCli, AppendAddsRowsForAnotherEstimator) {
  write_truth(dir_ / "demo_kiencke_truth.csv");
  write_log(dir_ / "ecu.log", 0.78);
  write_log(dir_ / "baseline.log", 0.5);
  const std::string out = " --out-dir " + (dir_ / "out").string() + " --no-plots";
  const std::string truth = " --truth " + (dir_ / "demo_kiencke_truth.csv").string();
  ASSERT_EQ(run(out + truth + " --log " + (dir_ / "ecu.log").string()), 0) << read(dir_ / "stderr");
  ASSERT_EQ(
      run(out + " --append" + truth + " --log " + (dir_ / "baseline.log").string() + " --estimator baseline"),
      0)
      << read(dir_ / "stderr");
  const std::vector<ResultRow> rows =
      read_results(CsvTable::read_file((dir_ / "out" / "results.csv").string(), nullptr));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].estimator, "baseline");
  EXPECT_EQ(rows[0].road_mode, "kiencke");
  EXPECT_NEAR(rows[0].rmse, 0.3, 1e-4);
  EXPECT_NEAR(rows[0].false_valid, 1.0, 1e-4);
  EXPECT_EQ(rows[1].estimator, "ecu");
  EXPECT_NE(read(dir_ / "out" / "results.md").find("false Valid > 2 %"), std::string::npos);
}

TEST_F(MuEvalCli, MissingTruthColumnNamesTheColumnAndTheFile) {
  write_truth(dir_ / "demo_consistent_truth.csv", "Fz_RL");
  write_log(dir_ / "demo_consistent.log", 0.78);
  EXPECT_EQ(run("--out-dir " + (dir_ / "out").string() + " --no-plots --truth " +
                (dir_ / "demo_consistent_truth.csv").string() + " --log " +
                (dir_ / "demo_consistent.log").string()),
            1);
  const std::string errors = read(dir_ / "stderr");
  EXPECT_NE(errors.find("demo_consistent_truth.csv: missing column 'Fz_RL'"), std::string::npos) << errors;
}

TEST_F(MuEvalCli, BadCommandLinesExitWithTwo) {
  EXPECT_EQ(run("--no-plots"), 2);
  EXPECT_EQ(run("--out-dir x --log a.log"), 2);
  EXPECT_EQ(run("--out-dir x --truth a.csv"), 2);
  EXPECT_EQ(run("--out-dir x --truth-reference median --truth a.csv --log a.log"), 2);
  EXPECT_NE(read(dir_ / "stderr").find("usage: mu_eval"), std::string::npos);
}

// mu_baseline replays an input log into output frames that mu_eval reads: 100 ms of front wheel speeds
// give steps at 10..90 ms, each a MUE_RoadFriction frame (Degraded: the other inputs are missing).
TEST_F(MuEvalCli, BaselineRunnerWritesOutputFramesForTheEvaluator) {
  using M = mu::can::ESC_WheelSpeeds_F;
  {
    std::ofstream input(dir_ / "input.log");
    for (int k = 0; k < 10; ++k) {
      M::Raw raw = M::init();
      raw.WhlSpd_FL = M::WhlSpd_FL::encode(50.0);
      raw.WhlSpd_FR = M::WhlSpd_FR::encode(50.0);
      raw.WhlDir_FL = 1;
      raw.WhlDir_FR = 1;
      raw.WhlSpd_FL_Qf = 3;
      raw.WhlSpd_FR_Qf = 3;
      mu::canlog::LogRecord record{};
      record.time_us = 3000 + 10000LL * k;
      record.interface = {'c', 'a', 'n', '0'};
      record.frame.id = M::kFrameId;
      record.frame.len = 8;
      M::pack(record.frame.data.data(), record.frame.data.size(), raw);
      mu::e2e::p1_protect(record.frame.data.data(), 8, M::kE2eDataId, static_cast<std::uint8_t>(k));
      char line[mu::canlog::kMaxFormattedLength];
      input.write(line, static_cast<std::streamsize>(mu::canlog::format_line(record, line, sizeof(line))));
    }
  }
  ASSERT_EQ(run((dir_ / "input.log").string() + " --out " + (dir_ / "output.log").string(), MU_BASELINE_EXE),
            0)
      << read(dir_ / "stderr");
  const std::string output = read(dir_ / "output.log");
  std::size_t frames = 0;
  for (std::size_t at = output.find(" can0 300#"); at != std::string::npos;
       at = output.find(" can0 300#", at + 1)) {
    ++frames;
  }
  EXPECT_EQ(frames, 9u) << output;
  EXPECT_NE(output.find("(0000000000.010000) can0 300#"), std::string::npos) << output;
  EXPECT_EQ(run("--estimator magic", MU_BASELINE_EXE), 2);
  EXPECT_EQ(run((dir_ / "missing.log").string() + " --out " + (dir_ / "x.log").string(), MU_BASELINE_EXE), 2);
}

}  // namespace
