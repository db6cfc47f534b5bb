// Numerical guards of the UKF: Cholesky repair and rate-limited reset, non-finite handling, the
// badly-conditioned check, innovation gating and its chi-square constants, variance and state clamps.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "estimator/ukf.hpp"
#include "ukf_test_support.hpp"

namespace mu::est::test {
namespace {

using Filter = Ukf<double, kNx, kNz>;

const double kJitter = std::sqrt(std::numeric_limits<double>::epsilon());

VecX identity_process(const VecX& x) { return x; }

MatZX fixed_measurement_matrix() {
  MatZX H;
  H << 1.0, 0.5, -0.3, 0.2, 0.0, 0.7, -1.1, 0.4,  //
      0.3, -0.8, 1.2, 0.0, 0.6, -0.2, 0.5, 0.9,   //
      -0.4, 0.1, 0.0, 1.3, -0.7, 0.8, 0.2, -0.5;
  return H;
}

MatZ measurement_noise() { return MatZ(VecZ(0.01, 0.02, 0.005).asDiagonal()); }

struct LinearMeasurement {
  MatZX H;
  VecZ operator()(const VecX& x) const { return H * x; }
};

Filter make_filter(const Filter::Config& config = Filter::Config{}) {
  Filter ukf;
  EXPECT_TRUE(ukf.configure(config));
  EXPECT_TRUE(ukf.initialise(VecX::Constant(0.5), 0.1 * MatX::Identity()));
  return ukf;
}

// ---- Cholesky repair ----------------------------------------------------------------------------

TEST(ukf, CholeskySymmetrisesAndRetriesWhenLowerTriangleIsIndefinite) {
  Filter ukf = make_filter();
  MatX P = MatX::Identity();
  P(1, 0) = 1.5;   // LLT reads the lower triangle: [[1, 1.5], [1.5, 1]] is indefinite,
  P(0, 1) = -1.5;  // the symmetrised matrix is I
  ukf.set_covariance(P);
  const UkfStatus status = ukf.predict(identity_process, MatX::Zero());
  EXPECT_TRUE(status.has(UkfFlag::kCholeskyRepaired));
  EXPECT_FALSE(status.has(UkfFlag::kCholeskyFailed));
  EXPECT_FALSE(status.has(UkfFlag::kCovarianceReset));
  EXPECT_EQ(ukf.counters().cholesky_retries, 1u);
  EXPECT_EQ(ukf.counters().cholesky_failures, 0u);
  // The identity process returns the covariance the sigma points were drawn from: sym(P) + jitter I.
  EXPECT_LT(max_abs_difference(ukf.covariance(), MatX((1.0 + kJitter) * MatX::Identity())), 1e-14);
}

TEST(ukf, CholeskyJitterRepairsSlightlyIndefiniteCovariance) {
  Filter ukf = make_filter();
  MatX P = MatX::Identity();
  P(7, 7) = -1e-10;
  ukf.set_covariance(P);
  const UkfStatus status = ukf.predict(identity_process, MatX::Zero());
  EXPECT_TRUE(status.has(UkfFlag::kCholeskyRepaired));
  EXPECT_FALSE(status.has(UkfFlag::kCovarianceReset));
  EXPECT_NEAR(ukf.covariance()(7, 7), -1e-10 + kJitter, 1e-15);
  EXPECT_NEAR(ukf.covariance()(0, 0), 1.0 + kJitter, 1e-14);
}

// Retry k adds jitter * 10^(k-1): after three retries the diagonal has grown by 111 jitter.
TEST(ukf, CholeskyRetriesGrowTheJitterTenfold) {
  Filter::Config config;
  config.cholesky_retries = 3;
  Filter ukf = make_filter(config);
  MatX P = MatX::Identity();
  P(7, 7) = -1e-6;  // needs more than 11 jitter (1.6e-7), less than 111 jitter (1.65e-6)
  ukf.set_covariance(P);
  const UkfStatus status = ukf.predict(identity_process, MatX::Zero());
  EXPECT_TRUE(status.has(UkfFlag::kCholeskyRepaired));
  EXPECT_EQ(ukf.counters().cholesky_retries, 3u);
  EXPECT_NEAR(ukf.covariance()(7, 7), -1e-6 + 111.0 * kJitter, 1e-14);

  config.cholesky_retries = 2;
  Filter two_retries = make_filter(config);
  two_retries.set_covariance(P);
  const UkfStatus failed = two_retries.predict(identity_process, MatX::Zero());
  EXPECT_TRUE(failed.has(UkfFlag::kCholeskyFailed));
  EXPECT_TRUE(failed.has(UkfFlag::kCovarianceReset));
  EXPECT_EQ(two_retries.counters().cholesky_retries, 2u);
}

TEST(ukf, CholeskyFailureResetsCovarianceRateLimited) {
  constexpr std::uint32_t kInterval = 10;
  Filter::Config config;
  config.reset_min_interval_steps = kInterval;
  Filter ukf = make_filter(config);
  // Indefinite through its off-diagonals (eigenvalues 3 and -1), so the variance floor cannot lift it.
  MatX bad = MatX::Identity();
  bad(6, 7) = bad(7, 6) = 2.0;

  ukf.set_covariance(bad);
  const UkfStatus first = ukf.predict(identity_process, MatX::Zero());
  EXPECT_TRUE(first.has(UkfFlag::kCholeskyFailed));
  EXPECT_TRUE(first.has(UkfFlag::kCovarianceReset));
  EXPECT_LT(max_abs_difference(ukf.covariance(), MatX(0.1 * MatX::Identity())), 1e-15);
  EXPECT_EQ(ukf.counters().covariance_resets, 1u);
  EXPECT_EQ(ukf.counters().cholesky_failures, 1u);
  EXPECT_EQ(ukf.counters().cholesky_retries, 1u);
  const std::uint32_t reset_step = ukf.counters().steps;

  // A second failure within the interval: no reset, the step is skipped and P left as it is (the
  // jitter of the failed repair removed again).
  ukf.set_covariance(bad);
  const VecX x_before = ukf.state();
  const UkfStatus suppressed = ukf.predict(identity_process, MatX::Zero());
  EXPECT_TRUE(suppressed.has(UkfFlag::kCholeskyFailed));
  EXPECT_TRUE(suppressed.has(UkfFlag::kResetSuppressed));
  EXPECT_FALSE(suppressed.has(UkfFlag::kCovarianceReset));
  EXPECT_EQ(ukf.covariance(), bad);
  EXPECT_EQ(ukf.state(), x_before);
  EXPECT_EQ(ukf.counters().resets_suppressed, 1u);

  // An update in the same state is skipped too.
  const UkfUpdateResult<double> update =
      ukf.update(VecZ::Zero(), LinearMeasurement{fixed_measurement_matrix()}, measurement_noise());
  EXPECT_FALSE(update.applied);
  EXPECT_TRUE(update.status.has(UkfFlag::kResetSuppressed));
  EXPECT_EQ(ukf.counters().resets_suppressed, 2u);

  // Random-walk predicts advance the step clock without factorising.
  while (ukf.counters().steps < reset_step + kInterval - 2u) {
    ukf.predict_random_walk(MatX::Zero());
  }
  EXPECT_TRUE(ukf.predict(identity_process, MatX::Zero()).has(UkfFlag::kResetSuppressed));  // interval - 1
  const UkfStatus allowed = ukf.predict(identity_process, MatX::Zero());                    // interval
  EXPECT_EQ(ukf.counters().steps, reset_step + kInterval);
  EXPECT_TRUE(allowed.has(UkfFlag::kCovarianceReset));
  EXPECT_FALSE(allowed.has(UkfFlag::kResetSuppressed));
  EXPECT_EQ(ukf.counters().covariance_resets, 2u);
  EXPECT_EQ(ukf.counters().resets_suppressed, 3u);
  EXPECT_LT(max_abs_difference(ukf.covariance(), MatX(0.1 * MatX::Identity())), 1e-15);

  EXPECT_TRUE(ukf.latched_status().has(UkfFlag::kCovarianceReset));
  EXPECT_TRUE(ukf.latched_status().has(UkfFlag::kResetSuppressed));
  ukf.clear_latched_status();
  EXPECT_FALSE(ukf.latched_status().any());
}

TEST(ukf, NonFiniteCovarianceIsResetWithoutJitter) {
  Filter ukf = make_filter();
  MatX P = MatX::Identity();
  P(2, 5) = std::numeric_limits<double>::quiet_NaN();
  ukf.set_covariance(P);
  const UkfUpdateResult<double> result =
      ukf.update(VecZ(1.0, 0.5, -0.2), LinearMeasurement{fixed_measurement_matrix()}, measurement_noise(),
                 Gate::kBypass);
  EXPECT_TRUE(result.status.has(UkfFlag::kCholeskyFailed));
  EXPECT_TRUE(result.status.has(UkfFlag::kCovarianceReset));
  EXPECT_EQ(ukf.counters().cholesky_retries, 0u);
  EXPECT_TRUE(result.applied);  // the update proceeds from the reset covariance
  EXPECT_TRUE(ukf.state().allFinite());
  EXPECT_TRUE(ukf.covariance().allFinite());
}

// ---- Non-finite results and inputs ----------------------------------------------------------------

TEST(ukf, NonFiniteProcessNoiseRestoresThePreviousEstimate) {
  Filter ukf = make_filter();
  const VecX x_before = ukf.state();
  const MatX P_before = ukf.covariance();
  MatX Q = 1e-5 * MatX::Identity();
  Q(3, 3) = std::numeric_limits<double>::infinity();
  const UkfStatus status = ukf.predict_random_walk(Q);
  EXPECT_TRUE(status.has(UkfFlag::kNonFiniteResult));
  EXPECT_EQ(ukf.state(), x_before);
  EXPECT_EQ(ukf.covariance(), P_before);
  EXPECT_EQ(ukf.counters().non_finite, 1u);
}

TEST(ukf, NonFiniteProcessModelRestoresThePreviousEstimate) {
  Filter ukf = make_filter();
  const VecX x_before = ukf.state();
  const MatX P_before = ukf.covariance();
  const auto diverging = [](const VecX& x) -> VecX {
    VecX y = x;
    y(4) = x(0) > 0.6 ? std::numeric_limits<double>::quiet_NaN() : x(4);
    return y;
  };
  const UkfStatus status = ukf.predict(diverging, 1e-5 * MatX::Identity());
  EXPECT_TRUE(status.has(UkfFlag::kNonFiniteResult));
  EXPECT_EQ(ukf.state(), x_before);
  EXPECT_EQ(ukf.covariance(), P_before);
}

TEST(ukf, NonFiniteMeasurementOrModelOutputSkipsTheUpdate) {
  Filter ukf = make_filter();
  const VecX x_before = ukf.state();
  const MatX P_before = ukf.covariance();
  const auto nan_model = [](const VecX& x) -> VecZ {
    return VecZ(x(0), x(1) > 0.7 ? std::numeric_limits<double>::quiet_NaN() : x(1), x(2));
  };
  const UkfUpdateResult<double> from_model =
      ukf.update(VecZ(0.5, 0.5, 0.5), nan_model, measurement_noise(), Gate::kBypass);
  EXPECT_FALSE(from_model.applied);
  EXPECT_TRUE(from_model.status.has(UkfFlag::kNonFiniteInput));

  const UkfUpdateResult<double> from_z =
      ukf.update(VecZ(0.5, std::numeric_limits<double>::quiet_NaN(), 0.5),
                 LinearMeasurement{fixed_measurement_matrix()}, measurement_noise(), Gate::kBypass);
  EXPECT_FALSE(from_z.applied);
  EXPECT_TRUE(from_z.status.has(UkfFlag::kNonFiniteInput));
  EXPECT_EQ(ukf.state(), x_before);
  EXPECT_EQ(ukf.covariance(), P_before);
  EXPECT_EQ(ukf.counters().non_finite, 2u);
}

// ---- PX4 "badly conditioned" check ----------------------------------------------------------------

// beta = -3 makes W0(c) = -3 (a deliberately bad configuration); a measurement model that is 1 at the
// centre point and ~0 at all others then gives a sampled variance Pzz(0,0) = -3 (1 - W0(m))^2 = -3.
TEST(ukf, NegativeSampledVarianceIsRejectedAsBadlyConditioned) {
  Filter::Config config;
  config.beta = -3.0;
  Filter ukf = make_filter(config);
  const VecX centre = ukf.state();
  const auto spike = [&centre](const VecX& x) -> VecZ {
    return VecZ(std::exp(-100.0 * (x - centre).squaredNorm()), x(1), x(2));
  };
  const VecX x_before = ukf.state();
  const UkfUpdateResult<double> result = ukf.update(VecZ(1.0, 0.5, 0.5), spike, measurement_noise());
  EXPECT_FALSE(result.applied);
  EXPECT_TRUE(result.status.has(UkfFlag::kBadlyConditioned));
  EXPECT_NEAR(ukf.innovation_covariance()(0, 0), -3.0 + measurement_noise()(0, 0), 1e-9);
  EXPECT_TRUE(std::isnan(result.nis));
  EXPECT_EQ(ukf.state(), x_before);
  EXPECT_EQ(ukf.counters().badly_conditioned, 1u);
}

// With W0(c) = -3, P = I, x = 0 and h = [x0 + c s, x0 - c s] (s = 1 at the centre only),
// Pzz = [[1 - 3c^2, 1 + 3c^2], [1 + 3c^2, 1 - 3c^2]]: c^2 = 0.3 keeps the diagonal positive, but
// S = Pzz + 0.01 I has the eigenvalue 0.11 - 1.9 < 0.
TEST(ukf, IndefiniteInnovationCovarianceIsRejected) {
  using Filter2 = Ukf<double, kNx, 2>;
  using VecZ2 = Filter2::MeasurementVector;
  Filter2::Config config;
  config.beta = -3.0;
  Filter2 ukf;
  ASSERT_TRUE(ukf.configure(config));
  ASSERT_TRUE(ukf.initialise(VecX::Zero(), MatX::Identity()));
  const double c = std::sqrt(0.3);
  const auto model = [c](const VecX& x) -> VecZ2 {
    const double spike = std::exp(-100.0 * x.squaredNorm());
    return VecZ2(x(0) + c * spike, x(0) - c * spike);
  };
  const UkfUpdateResult<double> result = ukf.update(
      VecZ2::Zero(), model, Filter2::MeasurementMatrix(0.01 * Filter2::MeasurementMatrix::Identity()));
  EXPECT_NEAR(ukf.innovation_covariance()(0, 0), 0.11, 1e-9);
  EXPECT_NEAR(ukf.innovation_covariance()(0, 1), 1.9, 1e-9);
  EXPECT_FALSE(result.applied);
  EXPECT_TRUE(result.status.has(UkfFlag::kInnovationNotPd));
  EXPECT_FALSE(result.status.has(UkfFlag::kBadlyConditioned));
  EXPECT_EQ(ukf.state(), VecX::Zero());
}

// ---- Gating ---------------------------------------------------------------------------------------

// A measurement z = H x + L u with S = H P H^T + R = L L^T (closed form) has NIS = |u|^2.
VecZ measurement_with_whitened_innovation(const VecX& x, const MatX& P, const VecZ& u) {
  const MatZX H = fixed_measurement_matrix();
  const MatZ S = H * P * H.transpose() + measurement_noise();
  const Eigen::LLT<MatZ> factor(S);
  return H * x + factor.matrixL() * u;
}

TEST(ukf, GateRejectsOutlierAndAcceptsNormalMeasurement) {
  Filter::Config config;
  config.sustained_rejections = 3;
  Filter ukf = make_filter(config);
  const LinearMeasurement h{fixed_measurement_matrix()};
  const VecX x0 = ukf.state();
  const MatX P0 = ukf.covariance();
  const VecZ outlier = measurement_with_whitened_innovation(x0, P0, VecZ(6.0, 0.0, 0.0));
  for (std::uint32_t k = 1; k <= 3u; ++k) {
    const UkfUpdateResult<double> rejected = ukf.update(outlier, h, measurement_noise());
    EXPECT_FALSE(rejected.applied);
    EXPECT_TRUE(rejected.status.has(UkfFlag::kGateRejected));
    EXPECT_EQ(rejected.status.has(UkfFlag::kSustainedRejection), k == 3u);
    EXPECT_NEAR(rejected.nis, 36.0, 1e-9);
    EXPECT_GT(rejected.nis, (kChiSquareThresholds<double, kNz, ChiSquareLevel::k99>[kNz - 1]));
    EXPECT_EQ(ukf.counters().consecutive_rejections, k);
  }
  EXPECT_EQ(ukf.state(), x0);
  EXPECT_EQ(ukf.covariance(), P0);
  EXPECT_EQ(ukf.counters().gate_rejections, 3u);

  const VecZ normal = measurement_with_whitened_innovation(x0, P0, VecZ(1.0, -1.0, 0.5));
  const UkfUpdateResult<double> accepted = ukf.update(normal, h, measurement_noise());
  EXPECT_TRUE(accepted.applied);
  EXPECT_FALSE(accepted.status.any());
  EXPECT_NEAR(accepted.nis, 2.25, 1e-9);
  EXPECT_NEAR(ukf.nis(), 2.25, 1e-9);
  EXPECT_LT(max_abs_difference(ukf.innovation(), VecZ(normal - h(x0))), 1e-12);
  EXPECT_EQ(ukf.counters().consecutive_rejections, 0u);
  EXPECT_EQ(ukf.counters().updates_applied, 1u);
}

TEST(ukf, GateThresholdIsTheChiSquareQuantile) {
  const double threshold = kChiSquareThresholds<double, kNz, ChiSquareLevel::k99>[kNz - 1];
  Filter ukf = make_filter();
  const LinearMeasurement h{fixed_measurement_matrix()};
  const VecZ above = measurement_with_whitened_innovation(
      ukf.state(), ukf.covariance(), VecZ(std::sqrt(threshold) * (1.0 + 1e-6), 0.0, 0.0));
  EXPECT_FALSE(ukf.update(above, h, measurement_noise()).applied);
  const VecZ below = measurement_with_whitened_innovation(
      ukf.state(), ukf.covariance(), VecZ(std::sqrt(threshold) * (1.0 - 1e-6), 0.0, 0.0));
  EXPECT_TRUE(ukf.update(below, h, measurement_noise()).applied);
}

TEST(ukf, GateBypassAppliesAnOutlier) {
  Filter ukf = make_filter();
  const VecZ outlier =
      measurement_with_whitened_innovation(ukf.state(), ukf.covariance(), VecZ(6.0, 0.0, 0.0));
  const UkfUpdateResult<double> result =
      ukf.update(outlier, LinearMeasurement{fixed_measurement_matrix()}, measurement_noise(), Gate::kBypass);
  EXPECT_TRUE(result.applied);
  EXPECT_NEAR(result.nis, 36.0, 1e-9);
}

// The table (NIST, three decimals) must bracket the true quantile to +/- 0.0005, judged by the
// closed-form survival function.
TEST(ukf, ChiSquareTableMatchesTheSurvivalFunction) {
  const double tails[3] = {0.05, 0.01, 0.001};
  for (std::size_t level = 0; level < 3; ++level) {
    for (int dof = 1; dof <= kChiSquareMaxDof; ++dof) {
      const double critical = kChiSquareTable[level][static_cast<std::size_t>(dof - 1)];
      EXPECT_GT(chi_square_survival(dof, critical - 0.0005), tails[level]) << "dof " << dof;
      EXPECT_LT(chi_square_survival(dof, critical + 0.0005), tails[level]) << "dof " << dof;
    }
  }
}

// The closed form against a numerical integral of the chi-square density (Simpson, tail to x + 200).
TEST(ukf, ChiSquareSurvivalMatchesIntegratedDensity) {
  for (int dof = 2; dof <= kChiSquareMaxDof; ++dof) {
    const double half = 0.5 * static_cast<double>(dof);
    const auto density = [half](double t) {
      return std::exp((half - 1.0) * std::log(t) - 0.5 * t - half * std::log(2.0) - std::lgamma(half));
    };
    const double from = 7.0;
    const int intervals = 20000;
    const double step = 200.0 / intervals;
    double sum = density(from) + density(from + 200.0);
    for (int i = 1; i < intervals; ++i) {
      sum += (i % 2 == 1 ? 4.0 : 2.0) * density(from + step * i);
    }
    EXPECT_NEAR(chi_square_survival(dof, from), sum * step / 3.0, 1e-10) << "dof " << dof;
  }
  EXPECT_NEAR(chi_square_survival(1, 4.0), std::erfc(std::sqrt(2.0)), 1e-15);
}

TEST(ukf, ChiSquareConstantsAreAvailableAtCompileTime) {
  static_assert(kChiSquareThresholds<float, 8, ChiSquareLevel::k99>[2] == 11.345f);
  static_assert(kChiSquareThresholds<double, 1, ChiSquareLevel::k95>[0] == 3.841);
  static_assert(kChiSquareThresholds<double, 8, ChiSquareLevel::k999>[7] == 26.124);
  const Filter::Config config;
  ASSERT_EQ(config.nis_thresholds.size(), 3u);
  EXPECT_EQ(config.nis_thresholds[0], 6.635);
  EXPECT_EQ(config.nis_thresholds[1], 9.210);
  EXPECT_EQ(config.nis_thresholds[2], 11.345);
}

// ---- Clamps --------------------------------------------------------------------------------------

TEST(ukf, VarianceCeilingScalesRowAndColumnKeepingTheCorrelation) {
  Filter::Config config;
  config.variance_max(0) = 0.05;
  Filter ukf;
  ASSERT_TRUE(ukf.configure(config));
  MatX P0 = 0.1 * MatX::Identity();
  P0(0, 1) = P0(1, 0) = 0.05;  // correlation 0.5
  ASSERT_TRUE(ukf.initialise(VecX::Constant(0.5), P0));
  const UkfStatus status = ukf.predict_random_walk(MatX::Zero());
  EXPECT_TRUE(status.has(UkfFlag::kVarianceClamped));
  const MatX& P = ukf.covariance();
  EXPECT_DOUBLE_EQ(P(0, 0), 0.05);
  EXPECT_DOUBLE_EQ(P(1, 1), 0.1);
  EXPECT_NEAR(P(0, 1) / std::sqrt(P(0, 0) * P(1, 1)), 0.5, 1e-15);
  EXPECT_EQ(P(0, 1), P(1, 0));
}

TEST(ukf, VarianceFloorRaisesOnlyTheDiagonal) {
  Filter::Config config;
  config.variance_min(7) = 0.2;
  Filter ukf = make_filter(config);
  const UkfStatus status = ukf.predict_random_walk(MatX::Zero());
  EXPECT_TRUE(status.has(UkfFlag::kVarianceClamped));
  MatX expected = 0.1 * MatX::Identity();
  expected(7, 7) = 0.2;
  EXPECT_EQ(ukf.covariance(), expected);
}

TEST(ukf, StateIsClampedToItsBoxAfterAnUpdate) {
  Filter::Config config;
  config.state_min = VecX::Constant(0.05);
  config.state_max = VecX::Constant(1.5);
  Filter ukf = make_filter(config);
  MatZX H = MatZX::Zero();
  H(0, 0) = H(1, 1) = H(2, 2) = 1.0;
  const UkfUpdateResult<double> result =
      ukf.update(VecZ(10.0, -10.0, 0.7), LinearMeasurement{H}, measurement_noise(), Gate::kBypass);
  EXPECT_TRUE(result.applied);
  EXPECT_TRUE(result.status.has(UkfFlag::kStateClamped));
  EXPECT_EQ(ukf.state()(0), 1.5);
  EXPECT_EQ(ukf.state()(1), 0.05);
  // x2 = 0.5 + 0.1 / (0.1 + 0.005) * 0.2, inside the box.
  EXPECT_NEAR(ukf.state()(2), 0.5 + 0.2 * 0.1 / 0.105, 1e-12);
  EXPECT_TRUE(ukf.set_state(VecX::Constant(3.0)));
  EXPECT_EQ(ukf.state(), VecX::Constant(1.5));
}

}  // namespace
}  // namespace mu::est::test
