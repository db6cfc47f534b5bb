// The UKF against a closed-form linear Kalman filter, float against double, and the sigma-point weights.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <iomanip>
#include <sstream>
#include <vector>

#include "estimator/ukf.hpp"
#include "ukf_test_support.hpp"

namespace mu::est::test {
namespace {

constexpr std::size_t kNumSteps = 200;
constexpr unsigned kSeed = 20240611u;

struct Trace {
  std::vector<VecX> x;
  std::vector<MatX> P;
};

Trace run_kalman_filter(const LinearScenario& scenario) {
  LinearKalmanFilter kf{scenario.x0, scenario.P0};
  Trace trace;
  for (const LinearStep& step : scenario.steps) {
    kf.predict(scenario.F, scenario.b, scenario.Q);
    kf.update(step.z, step.H, scenario.R);
    trace.x.push_back(kf.x);
    trace.P.push_back(kf.P);
  }
  return trace;
}

struct RunOptions {
  bool linear_process = false;
  double alpha = 1.0;
  bool expect_clean = true;  // every step applied without any status bit
};

// Gating off, default configuration otherwise.
template <typename Scalar>
Trace run_ukf(const LinearScenario& scenario, const RunOptions& options) {
  using Filter = Ukf<Scalar, kNx, kNz>;
  using StateVector = typename Filter::StateVector;
  using MeasurementVector = typename Filter::MeasurementVector;
  typename Filter::Config config;
  config.alpha = static_cast<Scalar>(options.alpha);
  Filter ukf;
  EXPECT_TRUE(ukf.configure(config));
  EXPECT_TRUE(ukf.initialise(scenario.x0.cast<Scalar>(), scenario.P0.cast<Scalar>()));
  const typename Filter::StateMatrix Q = scenario.Q.cast<Scalar>();
  const typename Filter::MeasurementMatrix R = scenario.R.cast<Scalar>();
  const typename Filter::StateMatrix F = scenario.F.cast<Scalar>();
  const StateVector b = scenario.b.cast<Scalar>();
  Trace trace;
  for (const LinearStep& step : scenario.steps) {
    const UkfStatus predicted =
        options.linear_process
            ? ukf.predict([&](const StateVector& x) -> StateVector { return F * x + b; }, Q)
            : ukf.predict_random_walk(Q);
    EXPECT_TRUE(!options.expect_clean || !predicted.any()) << predicted.bits();
    const Eigen::Matrix<Scalar, kNz, kNx> H = step.H.cast<Scalar>();
    const UkfUpdateResult<Scalar> result = ukf.update(
        step.z.cast<Scalar>(), [&](const StateVector& x) -> MeasurementVector { return H * x; }, R,
        Gate::kBypass);
    EXPECT_TRUE(!options.expect_clean || (result.applied && !result.status.any())) << result.status.bits();
    trace.x.push_back(ukf.state().template cast<double>());
    trace.P.push_back(ukf.covariance().template cast<double>());
  }
  return trace;
}

void expect_traces_equal(const Trace& expected, const Trace& actual, double tolerance) {
  ASSERT_EQ(expected.x.size(), actual.x.size());
  for (std::size_t k = 0; k < expected.x.size(); ++k) {
    ASSERT_LT(max_abs_difference(expected.x[k], actual.x[k]), tolerance) << "state, step " << k;
    ASSERT_LT(max_abs_difference(expected.P[k], actual.P[k]), tolerance) << "covariance, step " << k;
  }
}

// The comparison means something only if the filter actually learnt: P shrinks a lot.
void expect_filter_converged(const LinearScenario& scenario, const Trace& kf) {
  EXPECT_LT(kf.P.back().trace(), 0.1 * scenario.P0.trace());
  EXPECT_GT(max_abs_difference(kf.x.back(), scenario.x0), 0.05);
}

TEST(ukf, MatchesLinearKalmanFilterRandomWalk) {
  const LinearScenario scenario = make_linear_scenario(kNumSteps, false, kSeed);
  const Trace kf = run_kalman_filter(scenario);
  expect_filter_converged(scenario, kf);
  expect_traces_equal(kf, run_ukf<double>(scenario, RunOptions{false}), 1e-9);
}

TEST(ukf, MatchesLinearKalmanFilterLinearProcessThroughSigmaPoints) {
  const LinearScenario scenario = make_linear_scenario(kNumSteps, true, kSeed + 1u);
  const Trace kf = run_kalman_filter(scenario);
  expect_filter_converged(scenario, kf);
  expect_traces_equal(kf, run_ukf<double>(scenario, RunOptions{true}), 1e-9);
}

// Float against double, relative to the largest magnitude of each quantity.
struct FloatGap {
  double state = 0.0;
  double covariance = 0.0;
};

FloatGap measure_float_gap(const LinearScenario& scenario, const RunOptions& options) {
  const Trace reference = run_ukf<double>(scenario, options);
  const Trace single = run_ukf<float>(scenario, options);
  FloatGap gap;
  for (std::size_t k = 0; k < reference.x.size(); ++k) {
    gap.state = std::max(
        gap.state, max_abs_difference(reference.x[k], single.x[k]) / reference.x[k].cwiseAbs().maxCoeff());
    gap.covariance = std::max(gap.covariance, max_abs_difference(reference.P[k], single.P[k]) /
                                                  reference.P[k].cwiseAbs().maxCoeff());
  }
  return gap;
}

// Measured on x86-64, GCC 12 -O2 (float epsilon 1.2e-7), maximum over the 200 steps: state 1.1e-6
// (random walk) and 2.3e-7 (linear f), covariance 5.8e-6 and 8.2e-7. The tolerances leave a margin
// of about nine for other compilers, FMA contraction and the Cortex-M4F.
constexpr double kFloatStateTolerance = 1e-5;
constexpr double kFloatCovarianceTolerance = 5e-5;

void record_gap(const FloatGap& gap) {
  std::ostringstream text;
  text << std::scientific << std::setprecision(2) << "state " << gap.state << ", covariance "
       << gap.covariance;
  ::testing::Test::RecordProperty("float_gap", text.str());
}

TEST(ukf, FloatAgreesWithDoubleRandomWalk) {
  const FloatGap gap = measure_float_gap(make_linear_scenario(kNumSteps, false, kSeed), RunOptions{false});
  record_gap(gap);
  EXPECT_LT(gap.state, kFloatStateTolerance);
  EXPECT_LT(gap.covariance, kFloatCovarianceTolerance);
}

TEST(ukf, FloatAgreesWithDoubleLinearProcess) {
  const FloatGap gap = measure_float_gap(make_linear_scenario(kNumSteps, true, kSeed + 1u), RunOptions{true});
  record_gap(gap);
  EXPECT_LT(gap.state, kFloatStateTolerance);
  EXPECT_LT(gap.covariance, kFloatCovarianceTolerance);
}

// The reason for the default: with alpha = 1e-3 (W0 ~ -1e6) the same float run departs from double by
// up to 66 % in the state and 1.4e3 times the covariance scale, with Cholesky failures and resets,
// where alpha = 1 stays near 1e-6 (measured as above).
TEST(ukf, TinyAlphaIsUnsafeInFloat) {
  const FloatGap gap =
      measure_float_gap(make_linear_scenario(kNumSteps, true, kSeed + 1u), RunOptions{true, 1e-3, false});
  record_gap(gap);
  EXPECT_GT(gap.state, 1e3 * kFloatStateTolerance);
  EXPECT_GT(gap.covariance, 1e3 * kFloatCovarianceTolerance);
}

// Closed forms for n = 8, alpha = 1, beta = 2, kappa = 0: lambda = 0, W0(m) = 0, W0(c) = 2,
// Wi = 1/16, spread = sqrt(8).
TEST(ukf, DefaultWeightsSumToOneAndCentreWeightIsSmall) {
  const Ukf<float, kNx, kNz> ukf;
  const SigmaWeights<float>& w = ukf.weights();
  const float mean_sum = w.mean_centre + 16.0f * w.other;
  const float covariance_sum = w.covariance_centre + 16.0f * w.other;
  EXPECT_FLOAT_EQ(mean_sum, 1.0f);
  EXPECT_FLOAT_EQ(covariance_sum, 3.0f);  // 1 + (1 - alpha^2 + beta)
  EXPECT_FLOAT_EQ(w.mean_centre, 0.0f);
  EXPECT_FLOAT_EQ(w.covariance_centre, 2.0f);
  EXPECT_FLOAT_EQ(w.other, 0.0625f);
  EXPECT_FLOAT_EQ(w.spread, 2.8284271f);
  EXPECT_LE(std::abs(w.mean_centre), 1.0f);
  EXPECT_LE(std::abs(w.covariance_centre), 3.0f);
}

TEST(ukf, WeightsSumToOneForOtherParameters) {
  const SigmaWeights<double> w = make_sigma_weights(kNx, 0.5, 2.0, 3.0 - kNx);
  EXPECT_NEAR(w.mean_centre + 16.0 * w.other, 1.0, 1e-15);
  // lambda = 0.25 * 3 - 8 = -7.25, n + lambda = 0.75.
  EXPECT_NEAR(w.mean_centre, -7.25 / 0.75, 1e-12);
  EXPECT_NEAR(w.spread, std::sqrt(0.75), 1e-15);
}

// Why the default is not alpha = 1e-3: W0(m) = 1 - 1/alpha^2 = -999999 for kappa = 0.
TEST(ukf, TinyAlphaGivesHugeNegativeCentreWeight) {
  const SigmaWeights<double> w = make_sigma_weights(kNx, 1e-3, 2.0, 0.0);
  EXPECT_NEAR(w.mean_centre, -999999.0, 1e-3);
  EXPECT_NEAR(w.mean_centre + 16.0 * w.other, 1.0, 1e-9);
}

TEST(ukf, ConfigureRejectsInvalidParameters) {
  using Filter = Ukf<double, kNx, kNz>;
  Filter ukf;
  Filter::Config config;
  config.alpha = 0.0;
  EXPECT_FALSE(ukf.configure(config));
  config = Filter::Config{};
  config.kappa = -kNx;  // n + lambda = 0
  EXPECT_FALSE(ukf.configure(config));
  config = Filter::Config{};
  config.state_min(3) = 2.0;
  config.state_max(3) = 1.0;
  EXPECT_FALSE(ukf.configure(config));
  config = Filter::Config{};
  config.variance_min(0) = -1e-9;
  EXPECT_FALSE(ukf.configure(config));
  config = Filter::Config{};
  config.nis_thresholds[1] = 0.0;
  EXPECT_FALSE(ukf.configure(config));
  EXPECT_EQ(ukf.config().alpha, 1.0);
  config = Filter::Config{};
  config.alpha = 0.5;
  EXPECT_TRUE(ukf.configure(config));
  EXPECT_EQ(ukf.config().alpha, 0.5);
}

TEST(ukf, InitialiseRejectsNonFiniteOrIndefiniteInput) {
  Ukf<double, kNx, kNz> ukf;
  MatX indefinite = MatX::Identity();
  indefinite(2, 2) = -1.0;
  EXPECT_FALSE(ukf.initialise(VecX::Zero(), indefinite));
  VecX bad_state = VecX::Zero();
  bad_state(1) = std::nan("");
  EXPECT_FALSE(ukf.initialise(bad_state, MatX::Identity()));
  EXPECT_TRUE(ukf.initialise(VecX::Constant(0.5), 0.1 * MatX::Identity()));
  EXPECT_EQ(ukf.state(), VecX::Constant(0.5));
  EXPECT_EQ(ukf.initial_covariance(), 0.1 * MatX::Identity());
}

}  // namespace
}  // namespace mu::est::test
