#include "app/degraded_modes.hpp"

namespace mu::fw {
namespace {

bool status_denies_estimate(est::EstimatorStatus status) {
  return status == est::EstimatorStatus::kInit || status == est::EstimatorStatus::kNotExcited;
}

// Init and Degraded steps return before the tyres are evaluated: the excitation is not of this step.
bool status_denies_excitation(est::EstimatorStatus status) {
  return status == est::EstimatorStatus::kInit || status == est::EstimatorStatus::kDegraded;
}

}  // namespace

PublishedEstimate published_without_estimate(NoEstimateReason reason) {
  PublishedEstimate published;
  switch (reason) {
    case NoEstimateReason::kCalibrationRejected:
      published.status = est::EstimatorStatus::kFault;
      break;
    case NoEstimateReason::kWaitingForInputs:
      published.status = est::EstimatorStatus::kInit;
      break;
    case NoEstimateReason::kRequiredFrameNeverReceived:
      published.status = est::EstimatorStatus::kDegraded;
      break;
  }
  return published;
}

PublishedEstimate published_from(const Estimate& estimate) {
  PublishedEstimate p;
  p.status = estimate.status;
  p.source = estimate.source;
  const bool denied = status_denies_estimate(estimate.status);
  p.estimate_available = estimate.has_estimate && !denied;
  p.mu_peak = estimate.mu_peak;
  p.mu_lower = estimate.mu_lower;
  p.mu_upper = estimate.mu_upper;
  p.road_class = estimate.road_class;
  p.mu_x_opt = estimate.mu_x_opt;
  p.mu_y_opt = estimate.mu_y_opt;
  p.excitation_available = !status_denies_excitation(estimate.status);
  p.excitation = estimate.excitation;
  for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
    const bool informed = estimate.wheel_informed[wheel] && !denied;
    p.wheel_available[wheel] = informed;
    p.mu_x[wheel] = estimate.mu_x[wheel];
    p.mu_y[wheel] = estimate.mu_y[wheel];
    p.optimal_slip_available[wheel] = informed && p.estimate_available;
    p.optimal_slip[wheel] = estimate.optimal_slip[wheel];
  }
  return p;
}

}  // namespace mu::fw
