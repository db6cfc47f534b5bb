// Sensor model: unit conversions, rolling-radius error, latency and steering speed against closed forms,
// the noise against its configured statistics, and the frame schedule's timing.

#include "sensors/sensor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace mu::sim {
namespace {

constexpr std::int64_t kPlantStepUs = 1000;

SensorConfig noiseless() {
  SensorConfig config;
  for (SignalError* error :
       {&config.wheel_speed_kmh, &config.yaw_rate_deg_s, &config.lat_accel_mps2, &config.long_accel_mps2,
        &config.steering_angle_deg, &config.steering_speed_deg_s, &config.wheel_torque_nm, &config.ins_vx_mps,
        &config.ins_vy_mps}) {
    *error = SignalError{0.0, 0.0};
  }
  return config;
}

SensorTruth truth_at(double time_s) {
  SensorTruth truth;
  truth.time_s = time_s;
  truth.wheel_circumferential_speed_mps = {10.0, 10.0, -2.0, 0.01};
  truth.wheel_net_torque_nm = {100.0, 110.0, -50.0, 0.0};
  truth.yaw_rate_rad_s = 0.1;
  truth.long_accel_mps2 = -3.0;
  truth.lat_accel_mps2 = 2.0;
  truth.steering_wheel_angle_rad = 0.5;
  truth.vx_mps = 10.0;
  truth.vy_mps = -0.2;
  return truth;
}

TEST(SensorModel, ConvertsTruthToTheCanUnits) {
  SensorModel model(noiseless(), kPlantStepUs, 1U);
  model.record(truth_at(0.0));
  const AxleWheelSpeeds front = model.front_wheel_speeds();
  EXPECT_DOUBLE_EQ(front.left.speed_kmh, 36.0);
  EXPECT_EQ(front.left.direction, WheelDirection::kForward);
  const AxleWheelSpeeds rear = model.rear_wheel_speeds();
  EXPECT_DOUBLE_EQ(rear.left.speed_kmh, 7.2);
  EXPECT_EQ(rear.left.direction, WheelDirection::kReverse);
  // 0.036 km/h is below the standstill threshold.
  EXPECT_EQ(rear.right.speed_kmh, 0.0);
  EXPECT_EQ(rear.right.direction, WheelDirection::kStandstill);
  const VehicleDynamicsReading dynamics = model.vehicle_dynamics();
  EXPECT_NEAR(dynamics.yaw_rate_deg_s, 5.729577951308232, 1e-12);
  EXPECT_DOUBLE_EQ(dynamics.long_accel_mps2, -3.0);
  EXPECT_DOUBLE_EQ(dynamics.lat_accel_mps2, 2.0);
  EXPECT_NEAR(model.steering().angle_deg, 28.64788975654116, 1e-12);
  EXPECT_DOUBLE_EQ(model.wheel_torques().torque_nm[2], -50.0);
  EXPECT_DOUBLE_EQ(model.ins_velocity().vy_mps, -0.2);
}

TEST(SensorModel, RollingRadiusErrorScalesEachWheel) {
  SensorConfig config = noiseless();
  config.rolling_radius_error = {0.01, -0.02, 0.0, 0.0};
  SensorModel model(config, kPlantStepUs, 1U);
  model.record(truth_at(0.0));
  const AxleWheelSpeeds front = model.front_wheel_speeds();
  EXPECT_NEAR(front.left.speed_kmh, 36.0 * 1.01, 1e-12);
  EXPECT_NEAR(front.right.speed_kmh, 36.0 * 0.98, 1e-12);
}

TEST(SensorModel, BiasIsAddedInTheCanUnit) {
  SensorConfig config = noiseless();
  config.yaw_rate_deg_s.bias = 0.5;
  config.lat_accel_mps2.bias = -0.1;
  SensorModel model(config, kPlantStepUs, 1U);
  model.record(truth_at(0.0));
  const VehicleDynamicsReading dynamics = model.vehicle_dynamics();
  EXPECT_NEAR(dynamics.yaw_rate_deg_s, 5.729577951308232 + 0.5, 1e-12);
  EXPECT_NEAR(dynamics.lat_accel_mps2, 1.9, 1e-12);
}

TEST(SensorModel, LatencyDelaysTheMeasuredTruth) {
  SensorConfig config = noiseless();
  config.timing[index_of(InputMessage::kVehicleDynamics)].latency_us = 7000;
  SensorModel model(config, kPlantStepUs, 1U);
  for (int step = 0; step <= 30; ++step) {
    SensorTruth truth = truth_at(step * 1e-3);
    truth.lat_accel_mps2 = static_cast<double>(step);  // the step number, to see which sample is used
    model.record(truth);
    if (step >= 7) {
      EXPECT_DOUBLE_EQ(model.vehicle_dynamics().lat_accel_mps2, step - 7.0);
    } else {
      EXPECT_DOUBLE_EQ(model.vehicle_dynamics().lat_accel_mps2,
                       0.0);  // the oldest sample until enough history
    }
  }
}

TEST(SensorModel, SteeringSpeedIsTheAngleRateOverTenMilliseconds) {
  SensorModel model(noiseless(), kPlantStepUs, 1U);
  // A ramp of 2 rad/s = 114.59 deg/s.
  for (int step = 0; step <= 50; ++step) {
    SensorTruth truth = truth_at(step * 1e-3);
    truth.steering_wheel_angle_rad = 2.0 * step * 1e-3;
    model.record(truth);
  }
  const SteeringReading reading = model.steering();
  EXPECT_NEAR(reading.speed_deg_s, 2.0 * 57.29577951308232, 1e-9);
  // Default SAS latency 2 ms: angle of step 48.
  EXPECT_NEAR(reading.angle_deg, 2.0 * 0.048 * 57.29577951308232, 1e-9);
}

TEST(SensorModel, NoiseHasTheConfiguredStandardDeviation) {
  SensorConfig config = noiseless();
  config.wheel_speed_kmh.noise_std = 0.05;
  SensorModel model(config, kPlantStepUs, 77U);
  model.record(truth_at(0.0));
  constexpr int kSamples = 40000;
  double sum = 0.0;
  double sum_squares = 0.0;
  for (int i = 0; i < kSamples / 2; ++i) {
    const AxleWheelSpeeds front = model.front_wheel_speeds();
    for (const double value : {front.left.speed_kmh, front.right.speed_kmh}) {
      sum += value - 36.0;
      sum_squares += (value - 36.0) * (value - 36.0);
    }
  }
  const double mean = sum / kSamples;
  const double deviation = std::sqrt(sum_squares / kSamples - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5.0 * 0.05 / std::sqrt(kSamples));
  // Standard error of a standard deviation: sigma / sqrt(2n).
  EXPECT_NEAR(deviation, 0.05, 5.0 * 0.05 / std::sqrt(2.0 * kSamples));
}

TEST(SensorModel, SameSeedSameReadingsOtherSeedOtherReadings) {
  SensorConfig config;  // the default noise
  SensorModel a(config, kPlantStepUs, 5U);
  SensorModel b(config, kPlantStepUs, 5U);
  SensorModel c(config, kPlantStepUs, 6U);
  for (SensorModel* model : {&a, &b, &c}) {
    model->record(truth_at(0.0));
  }
  const double first = a.vehicle_dynamics().yaw_rate_deg_s;
  EXPECT_EQ(first, b.vehicle_dynamics().yaw_rate_deg_s);
  EXPECT_NE(first, c.vehicle_dynamics().yaw_rate_deg_s);
}

TEST(FrameSchedule, FramesAreDueEveryCycleFromTheirOffset) {
  SensorConfig config;
  config.timing[index_of(InputMessage::kSteeringWheel)].offset_us = 3000;
  FrameSchedule schedule(config, 1U);
  int due = 0;
  for (std::int64_t time_us = 0; time_us < 100000; time_us += kPlantStepUs) {
    if (schedule.is_due(InputMessage::kSteeringWheel, time_us)) {
      EXPECT_EQ(time_us % 10000, 3000);
      ++due;
    }
  }
  EXPECT_EQ(due, 10);
  EXPECT_FALSE(schedule.is_due(InputMessage::kSteeringWheel, 0));
}

TEST(FrameSchedule, StampsLieWithinBusDelayPlusJitter) {
  SensorConfig config;
  MessageTiming& timing = config.timing[index_of(InputMessage::kWheelSpeedsFront)];
  timing.bus_delay_us = 150;
  timing.jitter_us = 200;
  FrameSchedule schedule(config, 9U);
  std::int64_t lowest = 1000000;
  std::int64_t highest = -1;
  for (int k = 0; k < 2000; ++k) {
    const std::int64_t nominal = k * 10000;
    const std::int64_t offset = schedule.stamp(InputMessage::kWheelSpeedsFront, nominal) - nominal;
    lowest = std::min(lowest, offset);
    highest = std::max(highest, offset);
  }
  EXPECT_GE(lowest, 150);
  EXPECT_LE(highest, 350);
  // With 2000 draws over 201 values the extremes are reached within a few microseconds.
  EXPECT_LE(lowest, 155);
  EXPECT_GE(highest, 345);
}

TEST(TruthHistory, KeepsTheLastSamples) {
  TruthHistory history(3);
  for (int i = 0; i < 5; ++i) {
    history.push(truth_at(i));
  }
  EXPECT_EQ(history.back(0).time_s, 4.0);
  EXPECT_EQ(history.back(2).time_s, 2.0);
  EXPECT_EQ(history.back(10).time_s, 2.0);
}

}  // namespace
}  // namespace mu::sim
