// The host replay path: input frames to SI (E2E, qualifiers, SNA, timeout), output frames through the
// codec and E2E back into mu_eval's reader, and the baseline on a simulated ABS stop.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "baseline/baseline_estimator.hpp"
#include "baseline/input_conditioning.hpp"
#include "baseline/replay.hpp"
#include "can_dbc/e2e_p1.hpp"
#include "eval/metrics.hpp"
#include "eval/output_log.hpp"
#include "eval/truth_series.hpp"
#include "hal/byte_stream.hpp"
#include "hal/candump_log.hpp"
#include "mu_ecu_dbc.hpp"
#include "scenario/run.hpp"
#include "scenario/scenario.hpp"

namespace {

namespace can = mu::can;
namespace est = mu::est;
using mu::baseline::InputConditioner;

constexpr double kPi = 3.14159265358979323846;

class StringSink final : public mu::hal::ByteSink {
 public:
  bool write(const char* data, std::size_t length) override {
    text.append(data, length);
    return true;
  }
  std::string text;
};

template <typename Message>
mu::canlog::LogRecord record_of(std::int64_t time_us, const typename Message::Raw& raw, std::uint8_t counter,
                                std::uint8_t crc_xor = 0) {
  mu::canlog::LogRecord record{};
  record.time_us = time_us;
  record.interface = {'c', 'a', 'n', '0'};
  record.frame.id = Message::kFrameId;
  record.frame.len = static_cast<std::uint8_t>(Message::kLength);
  Message::pack(record.frame.data.data(), record.frame.data.size(), raw);
  mu::e2e::p1_protect(record.frame.data.data(), Message::kLength, Message::kE2eDataId, counter);
  record.frame.data[0] = static_cast<std::uint8_t>(record.frame.data[0] ^ crc_xor);
  return record;
}

can::ESC_WheelSpeeds_F::Raw front_wheels(double fl_kmh, std::uint8_t fl_dir, double fr_kmh,
                                         std::uint8_t fr_dir) {
  using M = can::ESC_WheelSpeeds_F;
  M::Raw raw = M::init();
  raw.WhlSpd_FL = M::WhlSpd_FL::encode(fl_kmh);
  raw.WhlSpd_FR = M::WhlSpd_FR::encode(fr_kmh);
  raw.WhlDir_FL = fl_dir;
  raw.WhlDir_FR = fr_dir;
  raw.WhlSpd_FL_Qf = 3;
  raw.WhlSpd_FR_Qf = 3;
  return raw;
}

TEST(InputConditioner, WheelSpeedsAreSignedByDirectionInMetresPerSecond) {
  InputConditioner in;
  in.receive(record_of<can::ESC_WheelSpeeds_F>(0, front_wheels(36.0, 1, 18.0, 2), 0));
  const est::EstimatorInputs<double> now = in.inputs_at(5000, 0.01);
  ASSERT_TRUE(now.wheel_speed[0].valid && now.wheel_speed[1].valid);
  EXPECT_NEAR(now.wheel_speed[0].value, 10.0, 1e-12);
  EXPECT_NEAR(now.wheel_speed[1].value, -5.0, 1e-12);
  EXPECT_FALSE(now.wheel_speed[2].valid);  // never received
  EXPECT_TRUE(in.inputs_at(50000, 0.01).wheel_speed[0].valid);
  EXPECT_FALSE(in.inputs_at(50001, 0.01).wheel_speed[0].valid);  // older than 5 cycles
}

TEST(InputConditioner, RejectedFramesAndUnusableSignalsAreInvalid) {
  InputConditioner in;
  in.receive(record_of<can::ESC_WheelSpeeds_F>(0, front_wheels(36.0, 1, 18.0, 1), 0));
  in.receive(record_of<can::ESC_WheelSpeeds_F>(10000, front_wheels(72.0, 1, 72.0, 1), 1, 0x01));  // bad CRC
  EXPECT_EQ(in.e2e_rejections(), 1u);
  EXPECT_NEAR(in.inputs_at(10000, 0.01).wheel_speed[0].value, 10.0, 1e-12);
  can::ESC_WheelSpeeds_F::Raw degraded = front_wheels(36.0, 1, 36.0, 3);  // FR direction SNA
  degraded.WhlSpd_FL_Qf = 2;
  in.receive(record_of<can::ESC_WheelSpeeds_F>(20000, degraded, 2));
  EXPECT_FALSE(in.inputs_at(20000, 0.01).wheel_speed[0].valid);
  EXPECT_FALSE(in.inputs_at(20000, 0.01).wheel_speed[1].valid);
}

TEST(InputConditioner, VehicleDynamicsAndSteeringInSi) {
  using V = can::ESC_VehicleDynamics;
  V::Raw vdy = V::init();
  vdy.VDY_YawRate = V::VDY_YawRate::encode(18.0);
  vdy.VDY_LatAccel = V::VDY_LatAccel::encode(-2.5);
  vdy.VDY_LongAccel = V::VDY_LongAccel::encode(1.25);
  vdy.VDY_YawRate_QBit = 1;
  vdy.VDY_LatAccel_QBit = 1;
  vdy.VDY_LongAccel_QBit = 0;
  using S = can::SAS_SteeringWheel;
  S::Raw sas = S::init();
  sas.SAS_Angle = S::SAS_Angle::encode(-90.0);
  sas.SAS_Qf = 3;
  sas.SAS_Calibrated = 1;
  InputConditioner in;
  in.receive(record_of<V>(0, vdy, 0));
  in.receive(record_of<S>(0, sas, 0));
  const est::EstimatorInputs<double> now = in.inputs_at(0, 0.01);
  EXPECT_NEAR(now.yaw_rate.value, 18.0 * kPi / 180.0, 1e-12);
  EXPECT_TRUE(now.yaw_rate.valid);
  EXPECT_NEAR(now.lat_accel.value, -2.5, 1e-12);
  EXPECT_FALSE(now.long_accel.valid);  // QBit 0
  EXPECT_NEAR(now.steering_wheel_angle.value, -kPi / 2.0, 1e-12);
  EXPECT_TRUE(now.steering_wheel_angle.valid);
  EXPECT_NEAR(now.dt, 0.01, 0.0);
}

TEST(Replay, OutputFramesReadBackThroughTheEvaluatorWithTheirValues) {
  // Input frames at 3..95 ms; an estimator stub that publishes a known estimate. Steps run at 10..90 ms
  // (after the first frame, on the 10 ms grid, up to the last frame).
  std::string input;
  for (int k = 0; k < 10; ++k) {
    const auto record = record_of<can::ESC_WheelSpeeds_F>(3000 + 10000 * k, front_wheels(36.0, 1, 36.0, 1),
                                                          static_cast<std::uint8_t>(k));
    char line[mu::canlog::kMaxFormattedLength];
    input.append(line, mu::canlog::format_line(record, line, sizeof(line)));
  }
  est::EstimatorOutput<double> out;
  out.status = est::EstimatorStatus::kValid;
  out.has_estimate = true;
  out.mu_peak = 0.712;
  out.mu_lower = 0.650;
  out.mu_upper = 0.777;
  out.excitation = 0.25;
  out.source = est::EstimateSource::kLongitudinal;
  out.mu_x = {0.71, 0.72, 0.73, 0.74};
  out.wheel_informed = {true, true, false, true};
  std::size_t steps = 0;
  double last_speed = 0.0;
  const mu::baseline::EstimatorStep step =
      [&](const est::EstimatorInputs<double>& in) -> const est::EstimatorOutput<double>& {
    ++steps;
    last_speed = in.wheel_speed[0].value;
    return out;
  };
  mu::hal::MemoryByteSource source(input.data(), input.size());
  StringSink sink;
  const mu::baseline::ReplaySummary summary = mu::baseline::replay(source, sink, step, {});
  EXPECT_EQ(summary.input_frames, 10u);
  EXPECT_EQ(steps, 9u);
  EXPECT_NEAR(last_speed, 10.0, 1e-12);

  mu::hal::MemoryByteSource output(sink.text.data(), sink.text.size());
  const mu::eval::OutputLog log = mu::eval::read_output_log(output, "replay", {});
  EXPECT_EQ(log.e2e_errors, 0u);
  ASSERT_EQ(log.road_friction.size(), 9u);
  for (std::size_t k = 0; k < log.road_friction.size(); ++k) {
    const mu::eval::RoadFrictionSample& s = log.road_friction[k];
    EXPECT_NEAR(s.time, 0.01 * static_cast<double>(k + 1), 1e-9);
    EXPECT_TRUE(s.valid());
    EXPECT_NEAR(s.mu, 0.712, 1e-12);
    EXPECT_NEAR(s.lower, 0.650, 1e-12);
    EXPECT_NEAR(s.upper, 0.777, 1e-12);
    EXPECT_NEAR(s.excitation, 25.0, 1e-12);
    EXPECT_EQ(s.source, 1u);
  }
  ASSERT_EQ(log.wheel_mu.size(), 8u);  // long and lat every second step: steps 2, 4, 6, 8
  EXPECT_NEAR(log.wheel_mu[0].mu[3], 0.74, 1e-12);
  EXPECT_TRUE(std::isnan(log.wheel_mu[0].mu[2]));  // a wheel not informed is SNA
}

// The scenario library's ISO 21994 ABS stop on road mode (b), simulated here, replayed through the
// baseline, scored by the evaluator. Cruising before the brake application uses about 5 % of the
// friction: the baseline does not claim Valid. Under the ABS (from 2 s) the tyres saturate, and within
// the 1 s it is Valid and within +-0.05 (Valid waits until the estimate has settled inside its
// own band, so the fast convergence itself is not published as Valid).
TEST(Replay, BaselineLearnsMuOnlyOnceTheAbsSaturatesTheTyres) {
  const mu::sim::Scenario scenario =
      mu::sim::parse_scenario_file(std::string(MU_SCENARIO_LIBRARY_DIR) + "/iso21994_abs_braking.json");
  StringSink log;
  StringSink truth_csv;
  StringSink faults;
  mu::sim::RunOptions options;
  options.road_mode = mu::sim::RoadMode::kLmuScaled;
  mu::sim::run_scenario(scenario, options, {log, truth_csv, faults});

  est::Calibration<double> calibration;
  mu::baseline::BaselineEstimator<double> baseline(calibration);
  const mu::baseline::EstimatorStep step =
      [&](const est::EstimatorInputs<double>& in) -> const est::EstimatorOutput<double>& {
    return baseline.step(in);
  };
  mu::hal::MemoryByteSource input(log.text.data(), log.text.size());
  StringSink output;
  mu::baseline::replay(input, output, step, {});

  const mu::eval::TruthSeries truth =
      mu::eval::read_truth(mu::eval::CsvTable::parse(truth_csv.text, "truth", nullptr), nullptr);
  mu::hal::MemoryByteSource replayed(output.text.data(), output.text.size());
  const mu::eval::OutputLog out = mu::eval::read_output_log(replayed, "baseline", {});
  const std::vector<double> reference = mu::eval::reference_mu(truth, mu::eval::TruthReference::kMean);
  mu::eval::EventOptions near_saturation;
  near_saturation.excitation_threshold = 0.5;
  const mu::eval::TruthEvents events = mu::eval::find_events(
      truth.time, reference,
      mu::eval::max_utilisation(truth, near_saturation.min_slip_ratio, near_saturation.min_slip_angle),
      near_saturation);
  const mu::eval::ScenarioMetrics m =
      mu::eval::compute_metrics(truth.time, reference, events, out.road_friction, {});
  ASSERT_TRUE(events.excitation_start.has_value());
  EXPECT_NEAR(*events.excitation_start, 2.0, 0.1);
  for (const mu::eval::RoadFrictionSample& s : out.road_friction) {
    if (s.time < *events.excitation_start) {
      EXPECT_FALSE(s.valid()) << s.time;
    }
  }
  ASSERT_TRUE(m.after_excitation.fine.has_value());
  EXPECT_LE(*m.after_excitation.fine, 1.0);
  EXPECT_LT(m.rmse, 0.03);
}

}  // namespace
