// hold_state: the zero-innovation pseudo-observation that bounds the variance of an unexcited state.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>

#include "estimator/ukf.hpp"
#include "ukf_test_support.hpp"

namespace mu::est::test {
namespace {

using Filter = Ukf<double, kNx, kNz>;

MatX random_covariance(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  MatX A;
  for (Eigen::Index i = 0; i < A.size(); ++i) {
    A(i) = uniform(rng);
  }
  return 0.05 * A * A.transpose() + 0.01 * MatX::Identity();
}

// One call against the scalar Kalman update written with r explicitly: H = e_i, innovation 0,
// r = b P_ii / (P_ii - b), P+ = P - P e_i e_i^T P / (P_ii + r).
TEST(ukf, HoldStateIsAZeroInnovationUpdateThatMeetsTheBound) {
  constexpr Eigen::Index kHeld = 5;
  Filter ukf;
  const MatX P = random_covariance(7u);
  const VecX x = VecX::LinSpaced(0.1, 0.9);
  ASSERT_TRUE(ukf.initialise(x, P));
  const double bound = 0.25 * P(kHeld, kHeld);
  const double r = bound * P(kHeld, kHeld) / (P(kHeld, kHeld) - bound);
  const MatX expected = P - P.col(kHeld) * P.row(kHeld) / (P(kHeld, kHeld) + r);

  EXPECT_TRUE(ukf.hold_state(kHeld, bound));
  EXPECT_EQ(ukf.state(), x);  // bit for bit
  EXPECT_NEAR(ukf.covariance()(kHeld, kHeld), bound, 1e-15);
  EXPECT_LT(max_abs_difference(ukf.covariance(), expected), 1e-15);
  EXPECT_EQ(ukf.covariance(), ukf.covariance().transpose());
  EXPECT_GT(min_eigenvalue(ukf.covariance()), 0.0);

  // Already below the bound: nothing to do.
  const MatX after = ukf.covariance();
  EXPECT_FALSE(ukf.hold_state(kHeld, 2.0 * bound));
  EXPECT_EQ(ukf.covariance(), after);
  EXPECT_FALSE(ukf.status().any());
}

// hold_states on a set: the same sequence of scalar updates as hold_state on each member in index order
// (only the symmetrisation between them is skipped), with x untouched and every held variance at the bound.
TEST(ukf, HoldStatesEqualsSuccessiveHoldStateCalls) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const MatX P = random_covariance(seed);
    const VecX x = VecX::LinSpaced(0.1, 0.9);
    Filter together;
    Filter one_by_one;
    ASSERT_TRUE(together.initialise(x, P));
    ASSERT_TRUE(one_by_one.initialise(x, P));
    Filter::StateMask hold = Filter::StateMask::Constant(false);
    std::mt19937 rng(seed);
    for (Eigen::Index i = 0; i < kNx; ++i) {
      hold(i) = (rng() & 1u) != 0u;
    }
    const double bound = 0.5 * P.diagonal().minCoeff();
    bool any_changed = false;
    for (Eigen::Index i = 0; i < kNx; ++i) {
      if (hold(i)) {
        any_changed = one_by_one.hold_state(i, bound) || any_changed;
      }
    }
    EXPECT_EQ(together.hold_states(hold, bound), any_changed) << "seed " << seed;
    EXPECT_EQ(together.state(), x);
    EXPECT_LT(max_abs_difference(together.covariance(), one_by_one.covariance()), 1e-14) << "seed " << seed;
    for (Eigen::Index i = 0; i < kNx; ++i) {
      if (hold(i)) {
        EXPECT_LE(together.covariance()(i, i), bound * (1.0 + 1e-12)) << "seed " << seed << " state " << i;
      }
    }
    EXPECT_GT(min_eigenvalue(together.covariance()), 0.0);
  }
}

TEST(ukf, HoldStateRejectsInvalidRequests) {
  Filter ukf;
  EXPECT_FALSE(ukf.hold_state(-1, 0.1));
  EXPECT_TRUE(ukf.status().has(UkfFlag::kInvalidHoldRequest));
  EXPECT_FALSE(ukf.hold_state(kNx, 0.1));
  EXPECT_FALSE(ukf.hold_state(0, 0.0));
  EXPECT_FALSE(ukf.hold_state(0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(ukf.status().has(UkfFlag::kInvalidHoldRequest));
  EXPECT_EQ(ukf.covariance(), MatX::Identity());
}

// 100 000 steps of random walk; the measurement never sees state 7 (like a mu component whose tyre
// force stays near zero). Without the hold P(7,7) grows to P0 + N q = 0.2; with it, it stays at the
// bound, and P stays symmetric positive definite. With a diagonal P0 state 7 is decoupled, so its
// value must never change; with a correlated P0 the updates move it through the correlation, and only
// hold_state itself must leave x untouched.
struct LongRun {
  bool hold = true;
  bool correlated_start = false;
  double bound_slack = 0.0;  // relative rounding allowance on P(7,7) <= bound
};

template <typename Scalar>
void run_long_hold(const LongRun& run) {
  using F = Ukf<Scalar, kNx, kNz>;
  using StateVector = typename F::StateVector;
  using StateMatrix = typename F::StateMatrix;
  using MeasurementVector = typename F::MeasurementVector;
  using Row = Eigen::Matrix<Scalar, kNz, kNx>;
  constexpr Eigen::Index kUnobserved = 7;
  constexpr std::size_t kSteps = 100000;
  constexpr double kQ = 1e-6;
  const Scalar bound = Scalar(0.01);

  typename F::Config config;
  config.state_min = StateVector::Constant(Scalar(0.05));
  config.state_max = StateVector::Constant(Scalar(1.5));
  F ukf;
  ASSERT_TRUE(ukf.configure(config));
  StateVector x0 = StateVector::Constant(Scalar(0.8));
  x0(kUnobserved) = Scalar(0.37);
  const MatX P0 = run.correlated_start ? MatX(random_covariance(3u)) : MatX(0.1 * MatX::Identity());
  ASSERT_TRUE(ukf.initialise(x0, P0.cast<Scalar>()));
  const StateMatrix Q = Scalar(kQ) * StateMatrix::Identity();
  const typename F::MeasurementMatrix R =
      MeasurementVector(Scalar(0.01), Scalar(0.02), Scalar(0.005)).asDiagonal();

  std::mt19937_64 rng(99u);
  std::uniform_real_distribution<double> uniform_h(-2.0, 2.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  VecX truth = x0.template cast<double>();
  std::size_t not_applied = 0;
  for (std::size_t k = 0; k < kSteps; ++k) {
    for (Eigen::Index i = 0; i < kNx; ++i) {
      truth(i) = std::clamp(truth(i) + std::sqrt(kQ) * normal(rng), 0.05, 1.5);
    }
    Row H;
    for (Eigen::Index i = 0; i < H.size(); ++i) {
      H(i) = static_cast<Scalar>(uniform_h(rng));
    }
    H.col(kUnobserved).setZero();
    const VecZ noise(0.1 * normal(rng), std::sqrt(0.02) * normal(rng), std::sqrt(0.005) * normal(rng));
    const MeasurementVector z = (H.template cast<double>() * truth + noise).template cast<Scalar>();

    ukf.predict_random_walk(Q);
    const UkfUpdateResult<Scalar> result = ukf.update(
        z, [&H](const StateVector& x) -> MeasurementVector { return H * x; }, R);
    not_applied += result.applied ? 0u : 1u;
    if (run.hold) {
      const StateVector before = ukf.state();
      ukf.hold_state(kUnobserved, bound);
      ASSERT_EQ(ukf.state(), before) << "step " << k;
      ASSERT_LE(static_cast<double>(ukf.covariance()(kUnobserved, kUnobserved)),
                static_cast<double>(bound) * (1.0 + run.bound_slack))
          << "step " << k;
    }
    if (!run.correlated_start) {
      ASSERT_EQ(ukf.state()(kUnobserved), x0(kUnobserved)) << "step " << k;
    }
    if (k % 1000u == 0u || k + 1u == kSteps) {
      const MatX P = ukf.covariance().template cast<double>();
      ASSERT_EQ(P, P.transpose()) << "step " << k;
      ASSERT_EQ(Eigen::LLT<MatX>(P).info(), Eigen::Success) << "step " << k;
      ASSERT_GT(min_eigenvalue(P), 0.0) << "step " << k;
    }
  }
  if (!run.hold && !run.correlated_start) {
    EXPECT_NEAR(static_cast<double>(ukf.covariance()(kUnobserved, kUnobserved)), 0.1 + kSteps * kQ,
                1e-6 * (0.1 + kSteps * kQ));
  }
  // No guard may fire in a healthy run; the 99 % gate rejects about 1 %.
  const UkfStatus faults = ukf.latched_status();
  EXPECT_FALSE(faults.has(UkfFlag::kCholeskyRepaired));
  EXPECT_FALSE(faults.has(UkfFlag::kCholeskyFailed));
  EXPECT_FALSE(faults.has(UkfFlag::kNonFiniteResult));
  EXPECT_FALSE(faults.has(UkfFlag::kBadlyConditioned));
  EXPECT_LT(not_applied, kSteps / 50u);
  // The observed states still track the truth, within 5 sigma of their own covariance.
  for (Eigen::Index i = 0; i < kUnobserved; ++i) {
    const double sigma = std::sqrt(static_cast<double>(ukf.covariance()(i, i)));
    EXPECT_NEAR(static_cast<double>(ukf.state()(i)), truth(i), 5.0 * sigma) << "state " << i;
  }
}

TEST(ukf, HoldStateBoundsUnobservedVarianceOverLongRunDouble) {
  run_long_hold<double>(LongRun{true, false, 1e-12});
}

TEST(ukf, HoldStateBoundsUnobservedVarianceOverLongRunFloat) {
  run_long_hold<float>(LongRun{true, false, 1e-5});
}

TEST(ukf, HoldStateKeepsCorrelatedCovariancePositiveDefiniteOverLongRun) {
  run_long_hold<double>(LongRun{true, true, 1e-12});
  run_long_hold<float>(LongRun{true, true, 1e-5});
}

// The control: the same run without the hold, where P(7,7) grows as P0 + N q (closed form).
TEST(ukf, UnobservedVarianceGrowsWithoutTheHold) { run_long_hold<double>(LongRun{false, false, 0.0}); }

}  // namespace
}  // namespace mu::est::test
