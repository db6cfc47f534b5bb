// The ECU-level rows of the README "Degraded modes" table on the decision function: which status and
// which fields the frames may carry for each estimator status and ECU condition.

#include "app/degraded_modes.hpp"

#include <gtest/gtest.h>

namespace mu::fw {
namespace {

using est::EstimatorStatus;

Estimate estimate_with(EstimatorStatus status, bool has_estimate) {
  Estimate e;
  e.status = status;
  e.has_estimate = has_estimate;
  e.mu_peak = 0.7f;
  e.mu_lower = 0.6f;
  e.mu_upper = 0.8f;
  e.road_class = 1;
  e.excitation = 0.2f;
  e.wheel_informed = {true, false, true, false};
  e.mu_x = {0.7f, 0.5f, 0.72f, 0.5f};
  return e;
}

TEST(DegradedModes, RejectedCalibrationIsFaultWithNothingAvailable) {
  const PublishedEstimate p = published_without_estimate(NoEstimateReason::kCalibrationRejected);
  EXPECT_EQ(p.status, EstimatorStatus::kFault);
  EXPECT_FALSE(p.estimate_available);
  EXPECT_FALSE(p.excitation_available);
  for (std::size_t w = 0; w < est::kNumWheels; ++w) {
    EXPECT_FALSE(p.wheel_available[w]);
    EXPECT_FALSE(p.optimal_slip_available[w]);
  }
}

TEST(DegradedModes, WaitingForTheFirstFramesIsInit) {
  const PublishedEstimate p = published_without_estimate(NoEstimateReason::kWaitingForInputs);
  EXPECT_EQ(p.status, EstimatorStatus::kInit);
  EXPECT_FALSE(p.estimate_available);
  EXPECT_FALSE(p.excitation_available);
}

TEST(DegradedModes, RequiredFrameNeverReceivedIsDegradedWithNothingAvailable) {
  const PublishedEstimate p = published_without_estimate(NoEstimateReason::kRequiredFrameNeverReceived);
  EXPECT_EQ(p.status, EstimatorStatus::kDegraded);
  EXPECT_FALSE(p.estimate_available);
  EXPECT_FALSE(p.excitation_available);
}

TEST(DegradedModes, InitAndNotExcitedNeverCarryAnEstimate) {
  for (EstimatorStatus status : {EstimatorStatus::kInit, EstimatorStatus::kNotExcited}) {
    const PublishedEstimate p = published_from(estimate_with(status, true));
    EXPECT_EQ(p.status, status);
    EXPECT_FALSE(p.estimate_available);
    EXPECT_FALSE(p.wheel_available[0]);
    EXPECT_FALSE(p.optimal_slip_available[0]);
  }
  EXPECT_FALSE(published_from(estimate_with(EstimatorStatus::kInit, true)).excitation_available);
  EXPECT_TRUE(published_from(estimate_with(EstimatorStatus::kNotExcited, false)).excitation_available);
}

TEST(DegradedModes, ConvergingAndValidCarryTheEstimate) {
  for (EstimatorStatus status : {EstimatorStatus::kConverging, EstimatorStatus::kValid}) {
    const PublishedEstimate p = published_from(estimate_with(status, true));
    EXPECT_TRUE(p.estimate_available);
    EXPECT_TRUE(p.excitation_available);
    EXPECT_FLOAT_EQ(p.mu_peak, 0.7f);
    EXPECT_EQ(p.wheel_available, (est::PerWheel<bool>{true, false, true, false}));
    EXPECT_EQ(p.optimal_slip_available, (est::PerWheel<bool>{true, false, true, false}));
  }
}

TEST(DegradedModes, DegradedHoldsTheLastEstimateButNotTheExcitation) {
  const PublishedEstimate held = published_from(estimate_with(EstimatorStatus::kDegraded, true));
  EXPECT_EQ(held.status, EstimatorStatus::kDegraded);
  EXPECT_TRUE(held.estimate_available);
  EXPECT_FLOAT_EQ(held.mu_peak, 0.7f);
  EXPECT_FALSE(held.excitation_available);
  const PublishedEstimate none = published_from(estimate_with(EstimatorStatus::kDegraded, false));
  EXPECT_FALSE(none.estimate_available);
  EXPECT_FALSE(none.optimal_slip_available[0]);
}

TEST(DegradedModes, EstimatorFaultHoldsTheEstimateUnderStatusFault) {
  const PublishedEstimate p = published_from(estimate_with(EstimatorStatus::kFault, true));
  EXPECT_EQ(p.status, EstimatorStatus::kFault);
  EXPECT_TRUE(p.estimate_available);
  EXPECT_TRUE(p.excitation_available);
}

}  // namespace
}  // namespace mu::fw
