// Whole-estimator tests on consistent synthetic data (synthetic_drive.hpp): convergence, float/double
// agreement, robustness to bad inputs, and long-run covariance health.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "estimator/mu_estimator.hpp"
#include "synthetic_drive.hpp"

namespace mu::est {
namespace {

using testing::DriveCommand;
using testing::SyntheticDrive;

constexpr double kMuTrue = 0.85;
constexpr double kHighwaySpeed = 100.0 / 3.6;

template <typename Scalar>
class EstimatorTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(EstimatorTest, Scalars);

template <typename Scalar>
Calibration<Scalar> default_calibration() {
  return Calibration<Scalar>{};
}

// Weak straight braking (2 % slip, far below the peak at about 15 %) on all four wheels alike: a
// common slip offset (an error of the reference speed) and mu are not separable from these signals,
// with or without wheel torques, so the estimator must never call it Valid, and its bounds must still
// hold the truth.
TYPED_TEST(EstimatorTest, EqualSlipStraightBrakingIsNotIdentifiedAndItsBoundsHoldTheTruth) {
  using Scalar = TypeParam;
  for (const bool torques : {false, true}) {
    SyntheticDrive drive(default_calibration<double>(), kMuTrue, kHighwaySpeed);
    drive.report_wheel_torques(torques);
    MuEstimator<Scalar> estimator(default_calibration<Scalar>());
    for (int step = 0; step < 100; ++step) {  // 1 s free rolling: nothing to learn
      estimator.step(drive.step<Scalar>(DriveCommand{}));
      EXPECT_FALSE(estimator.output().has_estimate) << "step " << step;
    }
    EXPECT_EQ(estimator.output().status, EstimatorStatus::kNotExcited);
    const DriveCommand braking{-0.02, 0.0, 1.0};
    int covered = 0;
    int estimated = 0;
    for (int step = 0; step < 200; ++step) {  // 2 s of braking
      const EstimatorOutput<Scalar>& out = estimator.step(drive.step<Scalar>(braking));
      EXPECT_NE(out.status, EstimatorStatus::kValid) << "torques " << torques << " step " << step;
      if (step >= 25) {
        ASSERT_TRUE(out.has_estimate) << "step " << step;
        ++estimated;
        covered += double(out.mu_lower) <= kMuTrue && kMuTrue <= double(out.mu_upper) ? 1 : 0;
      }
    }
    // 5 %..95 % bounds: the truth inside at least 90 % of the time.
    const double coverage = static_cast<double>(covered) / estimated;
    std::printf("equal slip, torques %d: bounds hold the truth %.1f %% of the time\n", torques,
                100.0 * coverage);
    EXPECT_GE(coverage, 0.9) << "torques " << torques;
  }
}

// Front-biased braking (rear slip 0.6 of the front) with PT_WheelTorques: each axle's force is measured
// at its own slip, which separates mu from the common slip offset. Identified: Valid within 3 s, near
// the truth, bounds holding it.
constexpr double kFrontBiasedRearShare = 0.6;
// 6 % front slip, half the tyre's peak slip: there the typical roads' Burckhardt shapes that could
// describe a road of this peak give the same mu to within the band (shape_ambiguity.hpp). At 3 % they
// do not (see WeakUnequalSlipBrakingLeavesTheCurveShapeOpen); above 6 % the lateral coefficients are
// excited as well and the source becomes combined.
constexpr double kIdentifyingSlip = -0.06;
constexpr double kWeakSlip = -0.03;

template <typename Scalar>
void drive_identifying_braking(SyntheticDrive& drive, MuEstimator<Scalar>& estimator, int steps,
                               double slip = kIdentifyingSlip) {
  const DriveCommand braking{slip, 0.0, kFrontBiasedRearShare};
  for (int step = 0; step < steps; ++step) {
    estimator.step(drive.step<Scalar>(braking));
  }
}

TYPED_TEST(EstimatorTest, UnequalSlipBrakingWithWheelTorquesIsIdentified) {
  using Scalar = TypeParam;
  SyntheticDrive drive(default_calibration<double>(), kMuTrue, kHighwaySpeed);
  drive.report_wheel_torques(true);
  MuEstimator<Scalar> estimator(default_calibration<Scalar>());
  for (int step = 0; step < 100; ++step) {
    estimator.step(drive.step<Scalar>(DriveCommand{}));
  }
  drive_identifying_braking(drive, estimator, 300);
  const EstimatorOutput<Scalar>& out = estimator.output();
  std::printf("front-biased braking, 3 s: mu %.4f [%.4f, %.4f] (truth %.2f)\n", double(out.mu_peak),
              double(out.mu_lower), double(out.mu_upper), kMuTrue);
  EXPECT_EQ(out.status, EstimatorStatus::kValid);
  EXPECT_EQ(out.source, EstimateSource::kLongitudinal);
  EXPECT_NEAR(double(out.mu_peak), kMuTrue, 0.02);
  EXPECT_LE(double(out.mu_lower), kMuTrue);
  EXPECT_GE(double(out.mu_upper), kMuTrue);
}

// The same braking at 3 % slip: the filter pins mu as before, but a wet-asphalt road with its own
// Burckhardt curve and a peak 0.1 lower would give the same forces at these slips. The data cannot tell
// the shapes apart, so the bounds hold both and the estimate stays Converging.
TYPED_TEST(EstimatorTest, WeakUnequalSlipBrakingLeavesTheCurveShapeOpen) {
  using Scalar = TypeParam;
  SyntheticDrive drive(default_calibration<double>(), kMuTrue, kHighwaySpeed);
  drive.report_wheel_torques(true);
  const Calibration<Scalar> calibration = default_calibration<Scalar>();
  MuEstimator<Scalar> estimator(calibration);
  for (int step = 0; step < 100; ++step) {
    estimator.step(drive.step<Scalar>(DriveCommand{}));
  }
  drive_identifying_braking(drive, estimator, 300, kWeakSlip);
  const EstimatorOutput<Scalar>& out = estimator.output();
  std::printf("front-biased braking at 3 %% slip: mu %.4f [%.4f, %.4f] (truth %.2f)\n", double(out.mu_peak),
              double(out.mu_lower), double(out.mu_upper), kMuTrue);
  EXPECT_EQ(out.status, EstimatorStatus::kConverging);
  EXPECT_NEAR(double(out.mu_peak), kMuTrue, 0.02);
  EXPECT_GT(double(out.mu_upper - out.mu_lower), double(calibration.status.valid_max_band_width));
  EXPECT_LE(double(out.mu_lower), kMuTrue - 0.1);
  EXPECT_GE(double(out.mu_upper), kMuTrue);
}

// A manoeuvre with steering and brake and drive pulses, each followed by free rolling (as real
// driving always has, so the reference speed stays anchored to the wheels), with INS_Vy present as
// on the paper's test vehicle: 1 s free, then a 4 s cycle of brake, roll, drive, roll.
DriveCommand mixed_manoeuvre(int step) {
  const double t = 0.01 * step;
  const int phase = step < 100 ? 1 : static_cast<int>((t - 1.0) / 1.0) % 4;
  DriveCommand command;
  command.kappa = phase == 0 ? -0.03 : (phase == 2 ? 0.03 : 0.0);
  command.front_steer = 0.03 * std::sin(2.0 * 3.14159265358979 * 0.3 * t);
  return command;
}

TEST(EstimatorPrecision, FloatAndDoubleAgreeOverSixtySeconds) {
  SyntheticDrive drive(default_calibration<double>(), kMuTrue, 25.0);
  MuEstimator<float> single(default_calibration<float>());
  MuEstimator<double> reference(default_calibration<double>());
  double worst = 0.0;
  int compared = 0;
  for (int step = 0; step < 6000; ++step) {
    const DriveCommand command = mixed_manoeuvre(step);
    EstimatorInputs<double> in = drive.step<double>(command);
    in.ins_lat_velocity = {drive.vy(), true};
    EstimatorInputs<float> in_float;
    for (std::size_t w = 0; w < kNumWheels; ++w) {
      in_float.wheel_speed[w] = {static_cast<float>(in.wheel_speed[w].value), in.wheel_speed[w].valid};
    }
    in_float.long_accel = {static_cast<float>(in.long_accel.value), true};
    in_float.lat_accel = {static_cast<float>(in.lat_accel.value), true};
    in_float.yaw_rate = {static_cast<float>(in.yaw_rate.value), true};
    in_float.steering_wheel_angle = {static_cast<float>(in.steering_wheel_angle.value), true};
    in_float.ins_lat_velocity = {static_cast<float>(in.ins_lat_velocity.value), true};
    in_float.dt = 0.01f;
    const EstimatorOutput<float>& a = single.step(in_float);
    const EstimatorOutput<double>& b = reference.step(in);
    ASSERT_EQ(a.has_estimate, b.has_estimate) << "step " << step;
    if (a.has_estimate) {
      worst = std::max(worst, std::fabs(double(a.mu_peak) - b.mu_peak));
      ++compared;
    }
  }
  std::printf(
      "float vs double over 60 s: max |delta mu_peak| = %.2e over %d steps; final mu %.4f (truth %.2f)\n",
      worst, compared, double(reference.output().mu_peak), kMuTrue);
  EXPECT_GT(compared, 5000);
  EXPECT_LT(worst, 1e-3);
}

// Identifying braking until Valid (2.5 s), then `bad` for 1 s, then 2 s good again; checks no NaN and
// no Valid while bad, and no wrong Valid after. Regaining Valid after a gap in mid-braking needs the
// velocity pre-estimate re-anchored without the slipping wheels (issue 11); until then the estimator
// must stay below Valid rather than publish what the gap corrupted.
constexpr double kFalseValidError = 0.05;  // mu_eval's definition of a false Valid

// Free rolling first (v_x is learnt from the wheels), then identifying braking for 2.5 s.
template <typename Scalar>
void drive_until_identified(SyntheticDrive& drive, MuEstimator<Scalar>& estimator) {
  for (int step = 0; step < 50; ++step) {
    estimator.step(drive.step<Scalar>(DriveCommand{}));
  }
  drive_identifying_braking(drive, estimator, 250);
}

template <typename Scalar, typename Corrupt>
void expect_survives(Corrupt corrupt, const char* what) {
  SyntheticDrive drive(default_calibration<double>(), kMuTrue, kHighwaySpeed);
  drive.report_wheel_torques(true);
  MuEstimator<Scalar> estimator(default_calibration<Scalar>());
  drive_until_identified(drive, estimator);
  ASSERT_EQ(estimator.output().status, EstimatorStatus::kValid) << what;
  const DriveCommand braking{kIdentifyingSlip, 0.0, kFrontBiasedRearShare};
  for (int step = 0; step < 100; ++step) {
    EstimatorInputs<Scalar> in = drive.step<Scalar>(braking);
    corrupt(in, step);
    const EstimatorOutput<Scalar>& out = estimator.step(in);
    EXPECT_TRUE(std::isfinite(double(out.mu_peak)) && std::isfinite(double(out.mu_lower)) &&
                std::isfinite(double(out.mu_upper)))
        << what << " step " << step;
    EXPECT_NE(out.status, EstimatorStatus::kValid) << what << " step " << step;
  }
  for (int step = 0; step < 200; ++step) {
    drive_identifying_braking(drive, estimator, 1);
    const EstimatorOutput<Scalar>& out = estimator.output();
    if (out.status == EstimatorStatus::kValid) {
      EXPECT_NEAR(double(out.mu_peak), kMuTrue, kFalseValidError) << what << " step " << step;
    }
  }
}

TYPED_TEST(EstimatorTest, BadInputsNeverGiveNanOrValidAndTheFilterRecovers) {
  using Scalar = TypeParam;
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  expect_survives<Scalar>([nan](EstimatorInputs<Scalar>& in, int) { in.long_accel.value = nan; }, "NaN a_x");
  expect_survives<Scalar>([inf](EstimatorInputs<Scalar>& in, int) { in.yaw_rate.value = inf; },
                          "Inf yaw rate");
  expect_survives<Scalar>(
      [nan](EstimatorInputs<Scalar>& in, int) {
        for (auto& w : in.wheel_speed) w.value = nan;
      },
      "NaN wheel speeds");
  expect_survives<Scalar>(
      [](EstimatorInputs<Scalar>& in, int) {
        for (auto& w : in.wheel_speed) w.valid = false;
      },
      "wheel speeds missing");
  expect_survives<Scalar>([](EstimatorInputs<Scalar>& in, int) { in.steering_wheel_angle.valid = false; },
                          "steering missing");
  expect_survives<Scalar>(
      [](EstimatorInputs<Scalar>& in, int step) {
        in.lat_accel.value = (step % 2 == 0) ? Scalar(15) : Scalar(-15);  // jumping by 30 m/s^2 per step
      },
      "jumping a_y");
  expect_survives<Scalar>([nan](EstimatorInputs<Scalar>& in, int) { in.dt = nan; }, "NaN dt");
}

// Issue 11 item 1: after an input gap the covariance has grown by the time that passed. The friction
// filter's coefficient variance after 1 s of missing yaw rate (Degraded) and one good step exceeds the
// variance before by the random walk of the 1 s gap: 100 nominal steps of process_noise, to within the
// one step of noise of the good step and the update it makes.
TYPED_TEST(EstimatorTest, AnInputGapGrowsTheCovarianceByItsRandomWalk) {
  using Scalar = TypeParam;
  SyntheticDrive drive(default_calibration<double>(), kMuTrue, kHighwaySpeed);
  drive.report_wheel_torques(true);
  MuEstimator<Scalar> estimator(default_calibration<Scalar>());
  drive_until_identified(drive, estimator);
  const DriveCommand cruise{};
  const double before = double(estimator.friction_filter().covariance()(0, 0));
  for (int step = 0; step < 100; ++step) {
    EstimatorInputs<Scalar> in = drive.step<Scalar>(cruise);
    in.yaw_rate.valid = false;
    ASSERT_EQ(estimator.step(in).status, EstimatorStatus::kDegraded) << step;
  }
  estimator.step(drive.step<Scalar>(cruise));  // free rolling: nothing excited, the update holds mu
  const double after = double(estimator.friction_filter().covariance()(0, 0));
  const Calibration<Scalar> calibration = default_calibration<Scalar>();
  const double per_step =
      double(calibration.filter.process_noise + calibration.filter.coefficient_deviation_noise);
  EXPECT_GT(after - before, 99.0 * per_step) << before << " -> " << after;
  EXPECT_LT(after - before, 102.0 * per_step) << before << " -> " << after;
}

TYPED_TEST(EstimatorTest, FrozenInputsAtSpeedAreNotTrusted) {
  using Scalar = TypeParam;
  SyntheticDrive drive(default_calibration<double>(), kMuTrue, kHighwaySpeed);
  MuEstimator<Scalar> estimator(default_calibration<Scalar>());
  const DriveCommand braking{-0.02, 0.0};
  const EstimatorInputs<Scalar> frozen = drive.step<Scalar>(braking);
  int valid_steps = 0;
  for (int step = 0; step < 300; ++step) {  // the same bits for 3 s at 100 km/h
    valid_steps += estimator.step(frozen).status == EstimatorStatus::kValid ? 1 : 0;
  }
  EXPECT_EQ(estimator.output().status, EstimatorStatus::kDegraded);
  // Until the freeze is recognised (frozen_steps) the estimate may converge on the frozen data; after
  // that it must never be Valid.
  EXPECT_LE(valid_steps, static_cast<int>(default_calibration<Scalar>().limits.frozen_steps));
}

TYPED_TEST(EstimatorTest, StandstillZeroAndNegativeSpeedGiveNoEstimate) {
  using Scalar = TypeParam;
  for (const double speed : {0.0, 1e-6, -1e-6, -3.0}) {
    SyntheticDrive drive(default_calibration<double>(), kMuTrue, speed);
    MuEstimator<Scalar> estimator(default_calibration<Scalar>());
    for (int step = 0; step < 200; ++step) {
      const EstimatorOutput<Scalar>& out = estimator.step(drive.step<Scalar>(DriveCommand{}));
      ASSERT_TRUE(std::isfinite(double(out.mu_peak))) << speed;
      ASSERT_NE(out.status, EstimatorStatus::kValid) << speed;
      ASSERT_FALSE(out.has_estimate) << speed;
    }
  }
}

// One simulated hour of random excitation, with the road changing every few minutes: P stays symmetric,
// positive definite and inside its bounds, and the state inside its box, at every check. The sanitizer
// build drives the same six roads in ten minutes (an hour takes it ~25 min; the host build runs the hour).
TEST(EstimatorLongRun, OneHourOfRandomExcitationKeepsCovarianceHealthy) {
#ifdef MU_SANITIZED_BUILD
  constexpr int kSteps = 60000;
#else
  constexpr int kSteps = 360000;
#endif
  constexpr int kStepsPerRoad = kSteps / 12;
  const Calibration<float> calibration = default_calibration<float>();
  SyntheticDrive drive(default_calibration<double>(), kMuTrue, 25.0);
  MuEstimator<float> estimator(calibration);
  std::mt19937 random(20261214u);
  std::uniform_real_distribution<double> slip(-0.06, 0.06);
  std::uniform_real_distribution<double> steer(-0.05, 0.05);
  const double roads[] = {1.17, 0.8, 0.38, 0.85, 0.19, 1.0};
  DriveCommand command;
  double worst_asymmetry = 0.0;
  double smallest_eigenvalue = 1.0;
  double largest_eigenvalue = 0.0;
  for (int step = 0; step < kSteps; ++step) {
    if (step % kStepsPerRoad == 0) {
      drive.set_mu(roads[(step / kStepsPerRoad) % 6]);
    }
    if (step % 50 == 0) {
      command.kappa = slip(random);
      command.front_steer = steer(random);
    }
    if (drive.vx() < 12.0) command.kappa = 0.04;
    if (drive.vx() > 35.0) command.kappa = -0.04;
    estimator.step(drive.step<float>(command));
    if (step % 100 == 0) {
      const FrictionCovariance<float>& P = estimator.friction_filter().covariance();
      const FrictionState<float>& x = estimator.friction_filter().state();
      worst_asymmetry = std::max(worst_asymmetry, double((P - P.transpose()).cwiseAbs().maxCoeff()));
      const Eigen::SelfAdjointEigenSolver<FrictionCovariance<float>> eigen(P);
      smallest_eigenvalue = std::min(smallest_eigenvalue, double(eigen.eigenvalues().minCoeff()));
      largest_eigenvalue = std::max(largest_eigenvalue, double(eigen.eigenvalues().maxCoeff()));
      ASSERT_TRUE(P.allFinite() && x.allFinite()) << "step " << step;
      ASSERT_EQ(Eigen::LLT<FrictionCovariance<float>>(P).info(), Eigen::Success) << "step " << step;
      ASSERT_TRUE((x.array() >= calibration.filter.state_min).all() &&
                  (x.array() <= calibration.filter.state_max).all())
          << "step " << step;
      ASSERT_LE(P.diagonal().maxCoeff(), calibration.filter.variance_max) << "step " << step;
      ASSERT_GE(P.diagonal().minCoeff(), calibration.filter.variance_min) << "step " << step;
    }
  }
  std::printf("%d s: max |P - P^T| = %.2e, eigenvalues in [%.2e, %.2e], filter resets %u\n", kSteps / 100,
              worst_asymmetry, smallest_eigenvalue, largest_eigenvalue, estimator.output().filter_resets);
  EXPECT_EQ(worst_asymmetry, 0.0);
  EXPECT_GT(smallest_eigenvalue, 0.0);
}

}  // namespace
}  // namespace mu::est
