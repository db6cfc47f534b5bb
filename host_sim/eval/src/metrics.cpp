#include "eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mu::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Changes of the scalar truth below this are numerical noise, not a road change.
constexpr double kChangeEpsilon = 1e-9;

// One scored frame: its interval weight, its error against the truth, and whether it counts as Valid.
struct ScoredSample {
  double time;
  double weight;
  bool valid;
  double error;
  bool covered;
};

std::vector<ScoredSample> score_samples(const std::vector<double>& truth_time,
                                        const std::vector<double>& truth_reference,
                                        const std::vector<RoadFrictionSample>& estimate, double max_gap) {
  const double start = truth_time.front();
  const double end = truth_time.back();
  std::vector<ScoredSample> scored;
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    const RoadFrictionSample& sample = estimate[k];
    if (sample.time < start || sample.time > end) {
      continue;
    }
    const double next = k + 1 < estimate.size() ? std::min(estimate[k + 1].time, end) : end;
    const double truth = interpolate(truth_time, truth_reference, sample.time);
    ScoredSample s;
    s.time = sample.time;
    s.weight = std::clamp(next - sample.time, 0.0, max_gap);
    s.valid = sample.valid() && std::isfinite(sample.mu);
    s.error = sample.mu - truth;
    s.covered = sample.lower <= truth && truth <= sample.upper;  // false when a bound is SNA (NaN)
    scored.push_back(s);
  }
  return scored;
}

void accumulate(const std::vector<ScoredSample>& scored, const MetricOptions& options, ScenarioMetrics& m) {
  double squared = 0.0;
  double sum = 0.0;
  double covered = 0.0;
  double false_valid = 0.0;
  double largest = 0.0;
  for (const ScoredSample& s : scored) {
    if (!s.valid) {
      continue;
    }
    m.valid_time += s.weight;
    squared += s.weight * s.error * s.error;
    sum += s.weight * s.error;
    covered += s.covered ? s.weight : 0.0;
    false_valid += std::abs(s.error) > options.false_valid_error ? s.weight : 0.0;
    largest = std::max(largest, std::abs(s.error));
  }
  m.availability = m.scored_time > 0.0 ? m.valid_time / m.scored_time : 0.0;
  if (!(m.valid_time > 0.0)) {
    m.rmse = m.bias = m.max_error = m.coverage = m.false_valid = kNaN;
    return;
  }
  m.rmse = std::sqrt(squared / m.valid_time);
  m.bias = sum / m.valid_time;
  m.max_error = largest;
  m.coverage = covered / m.valid_time;
  m.false_valid = false_valid / m.valid_time;
}

// See the header: the first good run that lasts hold_time, or reaches the window end when that is sooner.
std::optional<double> time_to_band(const std::vector<ScoredSample>& scored, double event, double window_end,
                                   double band, const MetricOptions& options) {
  std::optional<double> run_start;
  double previous = event;
  for (const ScoredSample& s : scored) {
    if (s.time < event) {
      continue;
    }
    if (s.time >= window_end) {
      break;
    }
    if (run_start && s.time - previous > options.max_sample_gap) {
      run_start.reset();
    }
    previous = s.time;
    if (!(s.valid && std::abs(s.error) <= band)) {
      run_start.reset();
      continue;
    }
    if (!run_start) {
      run_start = s.time;
    }
    if (s.time - *run_start >= options.hold_time) {
      return *run_start - event;
    }
  }
  const bool window_too_short = run_start && window_end - *run_start < options.hold_time;
  const bool reached_end = window_end - previous <= options.max_sample_gap;
  if (window_too_short && reached_end) {
    return *run_start - event;
  }
  return std::nullopt;
}

TimeToBand times_to_bands(const std::vector<ScoredSample>& scored, double event, double window_end,
                          const MetricOptions& options) {
  return {time_to_band(scored, event, window_end, options.fine_band, options),
          time_to_band(scored, event, window_end, options.coarse_band, options)};
}

// The next step after `time`, or the end of the truth.
double next_event_after(const TruthEvents& events, double time, double end) {
  for (const MuStep& step : events.steps) {
    if (step.time > time) {
      return step.time;
    }
  }
  return end;
}

}  // namespace

TruthEvents find_events(const std::vector<double>& time, const std::vector<double>& reference,
                        const std::vector<double>& utilisation, const EventOptions& options) {
  TruthEvents events;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (utilisation[i] >= options.excitation_threshold) {
      events.excitation_start = time[i];
      break;
    }
  }
  std::optional<MuStep> open;
  double last_change = 0.0;
  const auto close = [&]() {
    if (open && std::abs(open->to - open->from) >= options.min_step) {
      events.steps.push_back(*open);
    }
    open.reset();
  };
  for (std::size_t i = 1; i < time.size(); ++i) {
    if (open && time[i] - last_change > options.merge_window) {
      close();
    }
    if (std::abs(reference[i] - reference[i - 1]) <= kChangeEpsilon) {
      continue;
    }
    if (!open) {
      open = MuStep{time[i], reference[i - 1], reference[i]};
    }
    open->to = reference[i];
    last_change = time[i];
  }
  close();
  return events;
}

ScenarioMetrics compute_metrics(const std::vector<double>& truth_time,
                                const std::vector<double>& truth_reference, const TruthEvents& events,
                                std::vector<RoadFrictionSample> estimate, const MetricOptions& options) {
  std::stable_sort(estimate.begin(), estimate.end(),
                   [](const RoadFrictionSample& a, const RoadFrictionSample& b) { return a.time < b.time; });
  ScenarioMetrics m;
  m.events = events;
  const double end = truth_time.back();
  m.scored_time = end - truth_time.front();
  const std::vector<ScoredSample> scored =
      score_samples(truth_time, truth_reference, estimate, options.max_sample_gap);
  accumulate(scored, options, m);
  if (events.excitation_start) {
    const double start = *events.excitation_start;
    m.after_excitation = times_to_bands(scored, start, next_event_after(events, start, end), options);
  }
  for (const MuStep& step : events.steps) {
    m.after_steps.push_back(
        times_to_bands(scored, step.time, next_event_after(events, step.time, end), options));
  }
  return m;
}

double wheel_rmse(const TruthSeries& truth, const std::vector<RoadFrictionSample>& road_friction,
                  const std::vector<WheelMuSample>& wheel_mu, bool lateral, double max_sample_gap) {
  std::vector<RoadFrictionSample> status = road_friction;
  std::stable_sort(status.begin(), status.end(),
                   [](const RoadFrictionSample& a, const RoadFrictionSample& b) { return a.time < b.time; });
  double squared = 0.0;
  std::size_t count = 0;
  for (const WheelMuSample& sample : wheel_mu) {
    if (sample.lateral != lateral || sample.time < truth.time.front() || sample.time > truth.time.back()) {
      continue;
    }
    const auto after = std::upper_bound(status.begin(), status.end(), sample.time,
                                        [](double t, const RoadFrictionSample& s) { return t < s.time; });
    if (after == status.begin()) {
      continue;
    }
    const RoadFrictionSample& latest = *(after - 1);
    if (!latest.valid() || sample.time - latest.time > max_sample_gap) {
      continue;
    }
    for (std::size_t wheel = 0; wheel < kWheels; ++wheel) {
      if (std::isfinite(sample.mu[wheel])) {
        const double error = sample.mu[wheel] - interpolate(truth.time, truth.mu[wheel], sample.time);
        squared += error * error;
        ++count;
      }
    }
  }
  return count > 0 ? std::sqrt(squared / static_cast<double>(count)) : kNaN;
}

}  // namespace mu::eval
