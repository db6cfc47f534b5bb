#pragma once
// The ECU-level rules that turn the estimator's output into what the frames may claim (the README "Degraded
// modes" table). The estimator decides Degraded / Fault / NotExcited / Converging / Valid from the inputs it
// is given; this layer adds what only the ECU knows (a rejected calibration, the start-up window before every
// required frame has arrived) and decides which fields are SNA.

#include <cstdint>

#include "estimator/mu_estimator.hpp"

namespace mu::fw {

using Estimate = est::EstimatorOutput<float>;

// Everything the four estimate frames carry, with availability decided (false -> SNA on the bus; the
// publisher also sends SNA for any value that is not finite).
struct PublishedEstimate {
  est::EstimatorStatus status = est::EstimatorStatus::kInit;
  bool estimate_available = false;  // mu peak, bounds, road class, optimal utilisation
  float mu_peak = 0.0f;
  float mu_lower = 0.0f;
  float mu_upper = 0.0f;
  std::uint8_t road_class = 0;
  est::EstimateSource source = est::EstimateSource::kPriorOrHeld;
  bool excitation_available = false;
  float excitation = 0.0f;                // 0..1
  est::PerWheel<bool> wheel_available{};  // per-wheel mu_x, mu_y
  est::PerWheel<float> mu_x{};
  est::PerWheel<float> mu_y{};
  est::PerWheel<bool> optimal_slip_available{};
  est::PerWheel<float> optimal_slip{};
  float mu_x_opt = 0.0f;
  float mu_y_opt = 0.0f;
};

// Why the ECU publishes without stepping the estimator.
enum class NoEstimateReason : std::uint8_t {
  kCalibrationRejected,  // validate() refused the calibration: the estimator never runs
  kWaitingForInputs,     // start-up: a required frame is still inside its first-reception window
  // A required frame missed its first-reception window and has never come: a wiring or gateway fault,
  // not a dropout. The remaining wheel pair would let the estimator run (a wheel frame that times out
  // later does), but with half the wheels absent from the start there is nothing to cross-check them
  // against, so nothing is learned (README "Degraded modes", row 3).
  kRequiredFrameNeverReceived,
};

PublishedEstimate published_without_estimate(NoEstimateReason reason);

// The frames' view of an estimator step.
PublishedEstimate published_from(const Estimate& estimate);

}  // namespace mu::fw
