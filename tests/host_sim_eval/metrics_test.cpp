// Metrics on synthetic truth and estimate series whose answers follow in closed form.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eval/metrics.hpp"

namespace {

using mu::eval::compute_metrics;
using mu::eval::find_events;
using mu::eval::MetricOptions;
using mu::eval::RoadFrictionSample;
using mu::eval::TruthEvents;

constexpr std::uint8_t kValid = 3;
constexpr std::uint8_t kConverging = 2;
constexpr double kStep = 0.01;

std::vector<double> times(double duration) {
  std::vector<double> t;
  for (int k = 0; k * kStep <= duration + 1e-9; ++k) {
    t.push_back(k * kStep);
  }
  return t;
}

RoadFrictionSample sample(double time, std::uint8_t status, double mu, double lower, double upper) {
  RoadFrictionSample s;
  s.time = time;
  s.status = status;
  s.mu = mu;
  s.lower = lower;
  s.upper = upper;
  return s;
}

TEST(Metrics, ConstantBiasGivesRmseEqualToTheBias) {
  const std::vector<double> t = times(10.0);
  const std::vector<double> truth(t.size(), 0.8);
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    estimate.push_back(sample(time, kValid, 0.8 - 0.02, 0.7, 0.9));
  }
  const auto m = compute_metrics(t, truth, TruthEvents{}, estimate, MetricOptions{});
  EXPECT_NEAR(m.rmse, 0.02, 1e-12);
  EXPECT_NEAR(m.bias, -0.02, 1e-12);
  EXPECT_NEAR(m.max_error, 0.02, 1e-12);
  EXPECT_NEAR(m.availability, 1.0, 1e-12);
  EXPECT_NEAR(m.coverage, 1.0, 1e-12);
  EXPECT_NEAR(m.false_valid, 0.0, 1e-12);
}

TEST(Metrics, AvailabilityCountsOnlyValidTime) {
  // Valid in the second half only: 5 s of 10.
  const std::vector<double> t = times(10.0);
  const std::vector<double> truth(t.size(), 0.5);
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    estimate.push_back(sample(time, time < 5.0 - 1e-9 ? kConverging : kValid, 0.5, 0.4, 0.6));
  }
  const auto m = compute_metrics(t, truth, TruthEvents{}, estimate, MetricOptions{});
  EXPECT_NEAR(m.availability, 0.5, 1e-9);
  EXPECT_NEAR(m.valid_time, 5.0, 1e-9);
}

TEST(Metrics, SilenceIsNotValidTime) {
  // Frames only up to 4 s of a 10 s truth: after the last frame plus the 50 ms hold there is no output.
  const std::vector<double> t = times(10.0);
  const std::vector<double> truth(t.size(), 0.5);
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    if (time <= 4.0 + 1e-9) {
      estimate.push_back(sample(time, kValid, 0.5, 0.4, 0.6));
    }
  }
  const auto m = compute_metrics(t, truth, TruthEvents{}, estimate, MetricOptions{});
  EXPECT_NEAR(m.valid_time, 4.0 + 0.05, 1e-9);
}

TEST(Metrics, HalfTheTruthInsideTheBoundsIsFiftyPercentCoverage) {
  const std::vector<double> t = times(10.0);
  const std::vector<double> truth(t.size(), 0.6);
  std::vector<RoadFrictionSample> estimate;
  for (std::size_t k = 0; k < t.size(); ++k) {
    // Alternating frames: bounds around the truth, then bounds entirely above it.
    const bool around = k % 2 == 0;
    estimate.push_back(sample(t[k], kValid, 0.62, around ? 0.55 : 0.61, around ? 0.7 : 0.7));
  }
  const auto m = compute_metrics(t, truth, TruthEvents{}, estimate, MetricOptions{});
  EXPECT_NEAR(m.coverage, 0.5, 1e-9);
}

TEST(Metrics, FalseValidIsTheShareOfValidTimeWithErrorAboveOneTenth) {
  // 10 % of the Valid frames are 0.2 off, the rest exact; plus Converging frames far off, which do not count.
  const std::vector<double> t = times(10.0);
  const std::vector<double> truth(t.size(), 0.9);
  std::vector<RoadFrictionSample> estimate;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 9.0 - 1e-9) {
      estimate.push_back(sample(t[k], kConverging, 0.1, 0.0, 0.2));
    } else {
      estimate.push_back(sample(t[k], kValid, k % 10 == 3 ? 0.7 : 0.9, 0.8, 1.0));
    }
  }
  const auto m = compute_metrics(t, truth, TruthEvents{}, estimate, MetricOptions{});
  EXPECT_NEAR(m.false_valid, 0.1, 1e-9);
  EXPECT_NEAR(m.max_error, 0.2, 1e-12);
  EXPECT_NEAR(m.rmse, std::sqrt(0.1 * 0.2 * 0.2), 1e-9);
  EXPECT_NEAR(m.availability, 0.9, 1e-9);
}

TEST(Metrics, NoValidTimeLeavesTheErrorMetricsUndefined) {
  const std::vector<double> t = times(2.0);
  const std::vector<double> truth(t.size(), 0.9);
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    estimate.push_back(sample(time, kConverging, 0.5, 0.1, 0.9));
  }
  const auto m = compute_metrics(t, truth, TruthEvents{}, estimate, MetricOptions{});
  EXPECT_EQ(m.availability, 0.0);
  EXPECT_TRUE(std::isnan(m.rmse));
  EXPECT_TRUE(std::isnan(m.coverage));
}

TEST(Metrics, ExponentialConvergenceReachesTheBandsAtTauLnRatio) {
  // mu(t) = 0.8 - 0.3 exp(-t / tau) from the excitation start at 2 s: |error| <= b first at
  // tau ln(0.3 / b), i.e. 1.7918 s for b = 0.05 and 1.0986 s for b = 0.1; the 10 ms grid rounds up.
  const double tau = 1.0;
  const double start = 2.0;
  const std::vector<double> t = times(12.0);
  const std::vector<double> truth(t.size(), 0.8);
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    const double since = std::max(time - start, 0.0);
    estimate.push_back(sample(time, kValid, 0.8 - 0.3 * std::exp(-since / tau), 0.0, 2.0));
  }
  TruthEvents events;
  events.excitation_start = start;
  const auto m = compute_metrics(t, truth, events, estimate, MetricOptions{});
  ASSERT_TRUE(m.after_excitation.fine && m.after_excitation.coarse);
  EXPECT_NEAR(*m.after_excitation.fine, std::ceil(tau * std::log(0.3 / 0.05) / kStep) * kStep, 1e-9);
  EXPECT_NEAR(*m.after_excitation.coarse, std::ceil(tau * std::log(0.3 / 0.1) / kStep) * kStep, 1e-9);
}

TEST(Metrics, KnownStepGivesKnownTimeToBand) {
  // The truth steps 0.8 -> 0.3 at 5 s; the estimate holds 0.8 until 6.205 s, then ramps down at 0.5 per
  // second to 0.3: within 0.1 from 6.205 + 0.4 / 0.5 = 7.005 s, within 0.05 from 7.105 s; the first
  // frames there are at 7.01 s and 7.11 s.
  const std::vector<double> t = times(12.0);
  std::vector<double> truth;
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    truth.push_back(time < 5.0 - 1e-9 ? 0.8 : 0.3);
    const double mu = time < 6.205 ? 0.8 : std::max(0.3, 0.8 - 0.5 * (time - 6.205));
    estimate.push_back(sample(time, kValid, mu, mu - 0.1, mu + 0.1));
  }
  const TruthEvents events = find_events(t, truth, std::vector<double>(t.size(), 0.0), {});
  ASSERT_EQ(events.steps.size(), 1u);
  EXPECT_NEAR(events.steps[0].time, 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(events.steps[0].from, 0.8);
  EXPECT_DOUBLE_EQ(events.steps[0].to, 0.3);
  const auto m = compute_metrics(t, truth, events, estimate, MetricOptions{});
  ASSERT_EQ(m.after_steps.size(), 1u);
  ASSERT_TRUE(m.after_steps[0].fine && m.after_steps[0].coarse);
  EXPECT_NEAR(*m.after_steps[0].coarse, 7.01 - 5.0, 1e-9);
  EXPECT_NEAR(*m.after_steps[0].fine, 7.11 - 5.0, 1e-9);
}

TEST(Metrics, BandMustHoldForTheHoldTime) {
  // A 0.3 s visit to the band at 1 s does not count; the stay from 3 s on does.
  const std::vector<double> t = times(8.0);
  const std::vector<double> truth(t.size(), 0.5);
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    const bool inside = (time >= 1.0 - 1e-9 && time < 1.3 - 1e-9) || time >= 3.0 - 1e-9;
    estimate.push_back(sample(time, kValid, inside ? 0.5 : 0.9, 0.0, 2.0));
  }
  TruthEvents events;
  events.excitation_start = 0.0;
  const auto m = compute_metrics(t, truth, events, estimate, MetricOptions{});
  ASSERT_TRUE(m.after_excitation.fine);
  EXPECT_NEAR(*m.after_excitation.fine, 3.0, 1e-9);
}

TEST(Metrics, NeverReachingTheBandIsReportedAsNever) {
  const std::vector<double> t = times(5.0);
  const std::vector<double> truth(t.size(), 0.5);
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    estimate.push_back(sample(time, kValid, 0.58, 0.0, 2.0));  // inside +-0.1, never inside +-0.05
  }
  TruthEvents events;
  events.excitation_start = 1.0;
  const auto m = compute_metrics(t, truth, events, estimate, MetricOptions{});
  EXPECT_FALSE(m.after_excitation.fine.has_value());
  ASSERT_TRUE(m.after_excitation.coarse.has_value());
  EXPECT_NEAR(*m.after_excitation.coarse, 0.0, 1e-12);
}

TEST(Metrics, ConvergingEstimatesDoNotCountAsReachingTheBand) {
  const std::vector<double> t = times(5.0);
  const std::vector<double> truth(t.size(), 0.5);
  std::vector<RoadFrictionSample> estimate;
  for (double time : t) {
    estimate.push_back(sample(time, time < 2.0 - 1e-9 ? kConverging : kValid, 0.5, 0.0, 2.0));
  }
  TruthEvents events;
  events.excitation_start = 0.5;
  const auto m = compute_metrics(t, truth, events, estimate, MetricOptions{});
  ASSERT_TRUE(m.after_excitation.fine);
  EXPECT_NEAR(*m.after_excitation.fine, 1.5, 1e-9);
}

TEST(Events, ExcitationStartsAtTheFirstRowAboveTheThreshold) {
  const std::vector<double> t = times(3.0);
  std::vector<double> utilisation;
  for (double time : t) {
    utilisation.push_back(0.1 * time);  // crosses 0.05 at 0.5 s
  }
  const TruthEvents events = find_events(t, std::vector<double>(t.size(), 0.7), utilisation, {});
  ASSERT_TRUE(events.excitation_start);
  EXPECT_NEAR(*events.excitation_start, 0.5, 1e-9);
  EXPECT_TRUE(events.steps.empty());
}

TEST(Events, AxlesCrossingOneBoundaryMakeOneStep) {
  // Front wheels reach the new road at 2.00 s, rear wheels 0.17 s later: the mean moves in two halves.
  const std::vector<double> t = times(6.0);
  std::vector<double> mean;
  for (double time : t) {
    const double front = time < 2.0 - 1e-9 ? 1.0 : 0.3;
    const double rear = time < 2.17 - 1e-9 ? 1.0 : 0.3;
    mean.push_back((front + rear) / 2.0);
  }
  const TruthEvents events = find_events(t, mean, std::vector<double>(t.size(), 0.0), {});
  ASSERT_EQ(events.steps.size(), 1u);
  EXPECT_NEAR(events.steps[0].time, 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(events.steps[0].from, 1.0);
  EXPECT_DOUBLE_EQ(events.steps[0].to, 0.3);
}

TEST(Events, StepsSmallerThanTheMinimumAreIgnored) {
  const std::vector<double> t = times(4.0);
  std::vector<double> truth;
  for (double time : t) {
    truth.push_back(time < 1.0 ? 0.80 : (time < 3.0 ? 0.77 : 0.5));
  }
  const TruthEvents events = find_events(t, truth, std::vector<double>(t.size(), 0.0), {});
  ASSERT_EQ(events.steps.size(), 1u);
  EXPECT_NEAR(events.steps[0].time, 3.0, 1e-9);
}

}  // namespace
