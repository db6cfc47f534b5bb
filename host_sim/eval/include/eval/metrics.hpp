#pragma once
// Scoring of one run: the published vehicle-level estimate against the scalar truth (docs/background.md 9.2,
// issue 4 item 7). Pure functions over time series, so each metric can be checked on synthetic data.
//
// Time base. Every accepted MUE_RoadFriction frame stands for the interval up to the next frame, at most
// max_sample_gap (5 cycles, the matrix's timeout) long: a silent ECU is "no output", never "still Valid".
// Only the truth's time span [first row, last row] is scored. All shares, RMSE and bias are weighted by
// these intervals; with regular 10 ms frames that is the plain per-frame average.
//
// The truth is one scalar per truth row, chosen by TruthReference (truth_series.hpp): by default the mean
// of the four wheels' mu, which on a uniform road is the road's mu and on split-mu is what a load-weighted
// fusion of four correct wheels gives (about the mean of the two sides); --truth-reference high scores
// against the high-mu side instead. The per-wheel frames (wheel_rmse) are scored against each wheel's
// own truth, which is where split-mu is resolved.
//
// Definitions (while Valid = MUE_Status 3 with a non-SNA MuPeak):
//   error          = MuPeak - truth at the frame's time (linear interpolation of the truth rows)
//   RMSE, bias     = root mean square and mean of the error over the Valid time
//   max error      = largest |error| of a Valid frame
//   availability   = Valid time / scored time
//   coverage       = share of the Valid time with MuLower <= truth <= MuUpper
//   false Valid    = share of the Valid time with |error| > false_valid_error (0.1)
//   time to band   = from an event to the first Valid frame with |error| <= band from which the estimate
//                    stays Valid and inside the band for hold_time (or, when the next event or the end
//                    of the data comes sooner, until then); empty when that never happens.
// Events: excitation start, the first truth row where a wheel with |kappa| >= min_slip_ratio or
// |alpha| >= min_slip_angle has a tyre utilisation |F| / (mu Fz) of at least excitation_threshold (the
// ECU's own excitation gate, estimator/calibration.hpp ExcitationTuning, so that cruising against drag
// does not count); and every step of the scalar truth of at least min_step (changes closer than
// merge_window belong to one step, e.g. the front and then the rear axle crossing a mu boundary).

#include <cstddef>
#include <optional>
#include <vector>

#include "eval/output_log.hpp"
#include "eval/truth_series.hpp"

namespace mu::eval {

struct MuStep {
  double time = 0.0;  // first truth row with the changed value [s]
  double from = 0.0;
  double to = 0.0;
};

struct TruthEvents {
  std::optional<double> excitation_start;  // [s]
  std::vector<MuStep> steps;
};

struct EventOptions {
  double excitation_threshold = 0.05;  // utilisation [-]
  double min_slip_ratio = 0.005;       // [-]
  double min_slip_angle = 0.00524;     // [rad] (0.3 deg)
  double min_step = 0.05;              // [-]
  double merge_window = 1.0;           // [s]
};

// `utilisation`: max_utilisation(truth, options.min_slip_ratio, options.min_slip_angle) at each row.
TruthEvents find_events(const std::vector<double>& time, const std::vector<double>& reference,
                        const std::vector<double>& utilisation, const EventOptions& options);

struct MetricOptions {
  double fine_band = 0.05;
  double coarse_band = 0.1;
  double false_valid_error = 0.1;
  double hold_time = 0.5;        // [s]
  double max_sample_gap = 0.05;  // [s]
};

struct TimeToBand {
  std::optional<double> fine;    // to within +-fine_band [s after the event]
  std::optional<double> coarse;  // to within +-coarse_band
};

struct ScenarioMetrics {
  double scored_time = 0.0;  // [s]
  double valid_time = 0.0;   // [s]
  // NaN when there is no Valid time (availability is then 0).
  double availability = 0.0;
  double rmse = 0.0;
  double bias = 0.0;
  double max_error = 0.0;
  double coverage = 0.0;
  double false_valid = 0.0;
  TruthEvents events;
  TimeToBand after_excitation;          // empty when the truth is never excited
  std::vector<TimeToBand> after_steps;  // one per events.steps
};

// `estimate` in any order (it is sorted by time here); `truth_reference` sampled at `truth_time`.
ScenarioMetrics compute_metrics(const std::vector<double>& truth_time,
                                const std::vector<double>& truth_reference, const TruthEvents& events,
                                std::vector<RoadFrictionSample> estimate, const MetricOptions& options);

// RMSE of the per-wheel MuX (lateral = false) or MuY values against each wheel's own true mu, over the
// non-SNA values of frames sent while the latest MUE_RoadFriction (at most max_sample_gap old) was Valid.
// NaN when there is no such value.
double wheel_rmse(const TruthSeries& truth, const std::vector<RoadFrictionSample>& road_friction,
                  const std::vector<WheelMuSample>& wheel_mu, bool lateral, double max_sample_gap);

}  // namespace mu::eval
