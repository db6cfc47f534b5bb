// Masked measurement rows (the friction filter drops yaw acceleration and wheel forces when they are
// not available): the update must equal the Kalman update with only the active rows, ignore anything
// (NaN included) in the inactive ones, and gate with the degrees of freedom actually used.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstddef>
#include <limits>
#include <random>

#include "estimator/ukf.hpp"
#include "ukf_test_support.hpp"

namespace mu::est::test {
namespace {

using Filter = Ukf<double, kNx, kNz>;
using Mask = Filter::MeasurementMask;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The textbook update on the selected rows only (dynamic sizes, explicit inverse, Joseph form).
void kalman_update_on_rows(VecX& x, MatX& P, const VecZ& z, const MatZX& H, const MatZ& R,
                           const Mask& active) {
  const Eigen::Index rows = active.count();
  Eigen::MatrixXd Ha(rows, kNx);
  Eigen::MatrixXd Ra(rows, rows);
  Eigen::VectorXd za(rows);
  Eigen::Index r = 0;
  for (Eigen::Index i = 0; i < kNz; ++i) {
    if (!active(i)) {
      continue;
    }
    Ha.row(r) = H.row(i);
    za(r) = z(i);
    Eigen::Index c = 0;
    for (Eigen::Index j = 0; j < kNz; ++j) {
      if (active(j)) {
        Ra(r, c++) = R(i, j);
      }
    }
    ++r;
  }
  const Eigen::MatrixXd S = Ha * P * Ha.transpose() + Ra;
  const Eigen::MatrixXd K = P * Ha.transpose() * S.inverse();
  x = x + K * (za - Ha * x);
  const MatX A = MatX::Identity() - K * Ha;
  P = A * P * A.transpose() + K * Ra * K.transpose();
}

Mask random_nonempty_mask(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pattern(1, (1 << kNz) - 1);
  const int bits = pattern(rng);
  Mask active;
  for (Eigen::Index i = 0; i < kNz; ++i) {
    active(i) = ((bits >> i) & 1) != 0;
  }
  return active;
}

TEST(ukf, MaskedUpdateMatchesKalmanFilterOnActiveRows) {
  const LinearScenario scenario = make_linear_scenario(200, false, 4242u);
  std::mt19937_64 rng(17u);
  VecX kf_x = scenario.x0;
  MatX kf_P = scenario.P0;
  Filter ukf;
  ASSERT_TRUE(ukf.initialise(scenario.x0, scenario.P0));
  std::size_t partial_steps = 0;
  for (const LinearStep& step : scenario.steps) {
    const Mask active = random_nonempty_mask(rng);
    partial_steps += active.all() ? 0u : 1u;
    // Poison every inactive input: none of it may reach the result.
    VecZ z = step.z;
    MatZ R = scenario.R;
    for (Eigen::Index i = 0; i < kNz; ++i) {
      if (!active(i)) {
        z(i) = kNan;
        R.row(i).setConstant(kNan);
        R.col(i).setConstant(kNan);
      }
    }
    const MatZX H = step.H;
    const auto h = [&H, &active](const VecX& x) -> VecZ {
      VecZ y = H * x;
      for (Eigen::Index i = 0; i < kNz; ++i) {
        y(i) = active(i) ? y(i) : kNan;
      }
      return y;
    };

    kf_P += scenario.Q;
    kalman_update_on_rows(kf_x, kf_P, step.z, step.H, scenario.R, active);
    ukf.predict_random_walk(scenario.Q);
    const UkfUpdateResult<double> result = ukf.update(z, h, R, Gate::kBypass, active);

    ASSERT_TRUE(result.applied) << result.status.bits();
    ASSERT_FALSE(result.status.any()) << result.status.bits();
    ASSERT_LT(max_abs_difference(ukf.state(), kf_x), 1e-9);
    ASSERT_LT(max_abs_difference(ukf.covariance(), kf_P), 1e-9);
  }
  EXPECT_GT(partial_steps, 150u);  // 6 of the 7 patterns are partial
}

// z = H x + sqrt(S00) u in row 0 only, with S00 = H0 P H0^T + R00: NIS = u^2.
TEST(ukf, GateUsesTheDegreesOfFreedomOfTheActiveRows) {
  Filter ukf;
  ASSERT_TRUE(ukf.initialise(VecX::Constant(0.5), 0.1 * MatX::Identity()));
  // Row 0 orthogonal to rows 1 and 2, so that S = 0.1 H H^T + R is diagonal.
  MatZX H = MatZX::Zero();
  H.row(0) << 1.0, 0.0, 0.0, 0.5, 0.0, -0.7, 0.0, 0.3;
  H(1, 1) = H(2, 2) = 1.0;
  const MatZ R = MatZ(VecZ(0.01, 0.01, 0.01).asDiagonal());
  const double s00 = (H.row(0) * (0.1 * MatX::Identity()) * H.row(0).transpose())(0, 0) + R(0, 0);
  const VecX x0 = ukf.state();
  const auto h = [&H](const VecX& x) -> VecZ { return H * x; };
  Mask row0 = Mask::Constant(false);
  row0(0) = true;

  // NIS 9: above chi2_99(1) = 6.635, below chi2_99(3) = 11.345.
  const VecZ z(H.row(0).dot(x0) + 3.0 * std::sqrt(s00), H.row(1).dot(x0), H.row(2).dot(x0));
  const UkfUpdateResult<double> one_row = ukf.update(z, h, R, Gate::kApply, row0);
  EXPECT_NEAR(one_row.nis, 9.0, 1e-9);
  EXPECT_FALSE(one_row.applied);
  EXPECT_TRUE(one_row.status.has(UkfFlag::kGateRejected));

  // Rows 1 and 2 agree exactly with the prediction, so all three rows give the same NIS of 9 — but
  // with three degrees of freedom that passes the gate.
  const UkfUpdateResult<double> three_rows = ukf.update(z, h, R);
  EXPECT_NEAR(three_rows.nis, 9.0, 1e-9);
  EXPECT_TRUE(three_rows.applied);
}

// The friction filter's shape (7 rows: a_x, a_y, yaw acceleration, 4 wheel forces) with the four
// wheel rows off must equal a 3-row filter on the first three, in float and in double.
template <typename Scalar>
void expect_seven_row_filter_equals_three_row_filter(double tolerance) {
  using Seven = Ukf<Scalar, kNx, 7>;
  using Three = Ukf<Scalar, kNx, kNz>;
  using StateVector = typename Seven::StateVector;
  const LinearScenario scenario = make_linear_scenario(100, false, 77u);
  Seven seven;
  Three three;
  ASSERT_TRUE(seven.initialise(scenario.x0.cast<Scalar>(), scenario.P0.cast<Scalar>()));
  ASSERT_TRUE(three.initialise(scenario.x0.cast<Scalar>(), scenario.P0.cast<Scalar>()));
  typename Seven::MeasurementMask active = Seven::MeasurementMask::Constant(false);
  active.template head<kNz>().setConstant(true);
  typename Seven::MeasurementMatrix R7 = Seven::MeasurementMatrix::Identity();
  R7.template topLeftCorner<kNz, kNz>() = scenario.R.cast<Scalar>();
  const typename Three::MeasurementMatrix R3 = scenario.R.cast<Scalar>();
  const typename Seven::StateMatrix Q = scenario.Q.cast<Scalar>();
  for (const LinearStep& step : scenario.steps) {
    const Eigen::Matrix<Scalar, kNz, kNx> H = step.H.cast<Scalar>();
    const auto h7 = [&H](const StateVector& x) -> typename Seven::MeasurementVector {
      typename Seven::MeasurementVector y;
      y << H * x, x.template head<4>();
      return y;
    };
    const auto h3 = [&H](const StateVector& x) -> typename Three::MeasurementVector { return H * x; };
    typename Seven::MeasurementVector z7 = Seven::MeasurementVector::Zero();
    z7.template head<kNz>() = step.z.cast<Scalar>();
    seven.predict_random_walk(Q);
    three.predict_random_walk(Q);
    const UkfUpdateResult<Scalar> r7 = seven.update(z7, h7, R7, Gate::kApply, active);
    const UkfUpdateResult<Scalar> r3 = three.update(step.z.cast<Scalar>(), h3, R3);
    ASSERT_EQ(r7.applied, r3.applied);
    ASSERT_NEAR(static_cast<double>(r7.nis), static_cast<double>(r3.nis), tolerance * 100.0);
    ASSERT_LT(max_abs_difference(seven.state(), three.state()), static_cast<Scalar>(tolerance));
    ASSERT_LT(max_abs_difference(seven.covariance(), three.covariance()), static_cast<Scalar>(tolerance));
  }
}

TEST(ukf, SevenRowFilterWithWheelRowsOffEqualsThreeRowFilterDouble) {
  expect_seven_row_filter_equals_three_row_filter<double>(1e-12);
}

TEST(ukf, SevenRowFilterWithWheelRowsOffEqualsThreeRowFilterFloat) {
  expect_seven_row_filter_equals_three_row_filter<float>(1e-6);
}

TEST(ukf, UpdateWithNoActiveRowDoesNothing) {
  Filter ukf;
  ASSERT_TRUE(ukf.initialise(VecX::Constant(0.5), 0.1 * MatX::Identity()));
  const MatX P_before = ukf.covariance();
  const UkfUpdateResult<double> result = ukf.update(
      VecZ::Constant(kNan), [](const VecX& x) -> VecZ { return x.head<kNz>(); }, MatZ::Constant(kNan),
      Gate::kApply, Mask::Constant(false));
  EXPECT_FALSE(result.applied);
  EXPECT_FALSE(result.status.any());
  EXPECT_TRUE(std::isnan(result.nis));
  EXPECT_EQ(ukf.state(), VecX::Constant(0.5));
  EXPECT_EQ(ukf.covariance(), P_before);
}

}  // namespace
}  // namespace mu::est::test
