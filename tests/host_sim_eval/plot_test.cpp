// The plot files: data and gnuplot script are written; gnuplot draws the PNG when it is installed.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "eval/plot.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mu::eval;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool gnuplot_installed() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

class PlotFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test: ctest runs the tests of this fixture in parallel processes.
    dir_ = fs::path(::testing::TempDir()) / "mu_eval_plot_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    for (int k = 0; k <= 200; ++k) {
      const double t = 0.01 * k;
      truth_.time.push_back(t);
      for (std::size_t w = 0; w < kWheels; ++w) {
        truth_.mu[w].push_back(w % 2 == 0 ? 0.3 : 0.8);  // split mu: the per-wheel truth is drawn
        truth_.kappa[w].push_back(-0.01 * t);
        truth_.alpha[w].push_back(0.0);
        truth_.fz[w].push_back(4000.0);
        truth_.fx[w].push_back(-100.0 * t);
        truth_.fy[w].push_back(0.0);
      }
      RoadFrictionSample s;
      s.time = t;
      s.status = k < 100 ? 1 : 3;
      s.mu = k < 100 ? std::nan("") : 0.55;
      s.lower = k < 100 ? std::nan("") : 0.5;
      s.upper = k < 100 ? std::nan("") : 0.6;
      s.excitation = 5.0;
      estimate_.push_back(s);
    }
    reference_ = reference_mu(truth_, TruthReference::kMean);
    utilisation_ = max_utilisation(truth_);
    faults_.push_back({1.5, "0x0B0", "drop"});
  }

  PlotInput input() {
    PlotInput in;
    in.stem = "split_consistent_ecu";
    in.title = "split / consistent / ecu";
    in.reference_name = "mean";
    in.truth = &truth_;
    in.reference = &reference_;
    in.utilisation = &utilisation_;
    in.estimate = &estimate_;
    in.faults = &faults_;
    return in;
  }

  fs::path dir_;
  TruthSeries truth_;
  std::vector<double> reference_;
  std::vector<double> utilisation_;
  std::vector<RoadFrictionSample> estimate_;
  std::vector<InjectedFault> faults_;
};

TEST_F(PlotFilesTest, ScriptAndDataFilesAreWritten) {
  const PlotFiles files = write_plot_files(dir_.string(), input());
  ASSERT_TRUE(fs::exists(files.script));
  const std::string script = read(files.script);
  for (const char* expected :
       {"split_consistent_ecu_estimate.dat", "split_consistent_ecu_truth.dat",
        "split_consistent_ecu_faults.dat", "set output 'split_consistent_ecu.png'", "pngcairo",
        "multiplot layout 5,1", "with filledcurves", "with steps", "slip ratio", "slip angle",
        "MUE_Excitation", "title 'truth '.word('FL FR RL RR', w+1)"}) {
    EXPECT_NE(script.find(expected), std::string::npos) << expected;
  }
  const std::string estimate = read(dir_ / "split_consistent_ecu_estimate.dat");
  EXPECT_NE(estimate.find("\n0 1 NaN NaN NaN 5\n"), std::string::npos);
  EXPECT_NE(estimate.find("\n2 3 0.55 0.5 0.6 5\n"), std::string::npos);
  const std::string truth = read(dir_ / "split_consistent_ecu_truth.dat");
  // time, mean 0.55, mu FL..RR, kappa FL..RR, alpha [deg], utilisation |Fx| / (mu Fz) = 200 / (0.3 * 4000)
  EXPECT_NE(truth.find("\n2 0.55 0.3 0.8 0.3 0.8 -0.02 -0.02 -0.02 -0.02 0 0 0 0 0.166667\n"),
            std::string::npos)
      << truth.substr(truth.size() - 200);
}

TEST_F(PlotFilesTest, GnuplotDrawsThePngWhenInstalled) {
  if (!gnuplot_installed()) {
    GTEST_SKIP() << "gnuplot is not installed";
  }
  const PlotFiles files = write_plot_files(dir_.string(), input());
  ASSERT_EQ(run_gnuplot(files.script), GnuplotOutcome::kDrawn);
  ASSERT_TRUE(fs::exists(files.image));
  const std::string png = read(files.image);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST_F(PlotFilesTest, ABrokenScriptIsReportedAsFailed) {
  if (!gnuplot_installed()) {
    GTEST_SKIP() << "gnuplot is not installed";
  }
  fs::create_directories(dir_);
  const fs::path script = dir_ / "broken.gp";
  std::ofstream(script) << "plot 'does_not_exist.dat'\n";
  EXPECT_EQ(run_gnuplot(script.string()), GnuplotOutcome::kFailed);
  EXPECT_NE(read(dir_ / "broken.gp.log").find("does_not_exist.dat"), std::string::npos);
}

}  // namespace
