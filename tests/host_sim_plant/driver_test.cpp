// Driver models: the open-loop steering programs against their defining formulas, speed profiles and
// the speed controller, events and pulses, and the path follower on the ISO 3888-2 lane change.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "plant/driver.hpp"
#include "plant/path.hpp"
#include "plant/steering.hpp"
#include "plant_test_support.hpp"

namespace mu::sim {
namespace {

using test::rolling_straight;

constexpr double kPi = 3.14159265358979323846;

PlantTruth at_time(double t) {
  PlantTruth truth;
  truth.time_s = t;
  return truth;
}

// FMVSS 126 at 0.7 Hz: first peak at T/4 = 0.357 s, second (negative) peak at 3T/4 = 1.071 s, dwell to
// 1.571 s, back to zero at T + 0.5 = 1.929 s.
TEST(plant, SineWithDwellFollowsTheFmvss126Timing) {
  constexpr double kAmplitude = 2.0;
  const SineWithDwell program(0.0, kAmplitude);
  const double period = 1.0 / 0.7;
  EXPECT_EQ(program.at(-0.1), 0.0);
  EXPECT_NEAR(program.at(0.25 * period), kAmplitude, 1e-12);
  EXPECT_NEAR(program.at(0.5), kAmplitude * std::sin(2.0 * kPi * 0.7 * 0.5), 1e-12);
  EXPECT_NEAR(program.at(0.75 * period + 1e-9), -kAmplitude, 1e-6);
  EXPECT_EQ(program.at(1.3), -kAmplitude);
  EXPECT_NEAR(program.at(1.75), kAmplitude * std::sin(2.0 * kPi * 0.7 * (1.75 - 0.5)), 1e-12);
  EXPECT_NEAR(program.at(period + 0.5 - 1e-9), 0.0, 1e-6);
  EXPECT_EQ(program.at(2.5), 0.0);
  SineWithDwell mirrored(1.0, -kAmplitude);
  EXPECT_NEAR(mirrored.steering_wheel_angle(at_time(1.0 + 0.25 * period)), -kAmplitude, 1e-12);
}

TEST(plant, StepAndSineSteerFollowTheirDefinitions) {
  StepSteer step(1.0, -0.5, 2.0);  // -0.5 rad reached at 2 rad/s, i.e. 0.25 s after the start
  EXPECT_EQ(step.steering_wheel_angle(at_time(0.5)), 0.0);
  EXPECT_NEAR(step.steering_wheel_angle(at_time(1.1)), -0.2, 1e-12);
  EXPECT_EQ(step.steering_wheel_angle(at_time(1.3)), -0.5);
  EXPECT_EQ(step.steering_wheel_angle(at_time(9.0)), -0.5);
  SineSteer sine(2.0, 0.3, 0.5, 1.0);  // one 2 s period
  EXPECT_EQ(sine.steering_wheel_angle(at_time(1.9)), 0.0);
  EXPECT_NEAR(sine.steering_wheel_angle(at_time(2.5)), 0.3, 1e-12);
  EXPECT_NEAR(sine.steering_wheel_angle(at_time(3.5)), -0.3, 1e-12);
  EXPECT_EQ(sine.steering_wheel_angle(at_time(4.1)), 0.0);
  EXPECT_THROW(StepSteer(0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(SineSteer(0.0, 1.0, 0.0, 1.0), std::invalid_argument);
}

TEST(plant, SpeedProfileInterpolatesAndHoldsItsEnds) {
  const SpeedProfile profile = SpeedProfile::table({{1.0, 0.0}, {3.0, 4.0}, {5.0, -2.0}});
  EXPECT_EQ(profile.at(0.0), 0.0);
  EXPECT_DOUBLE_EQ(profile.at(2.0), 2.0);
  EXPECT_DOUBLE_EQ(profile.at(4.0), 1.0);
  EXPECT_EQ(profile.at(9.0), -2.0);
  EXPECT_DOUBLE_EQ(profile.slope(2.0), 2.0);
  EXPECT_DOUBLE_EQ(profile.slope(4.5), -3.0);
  EXPECT_EQ(profile.slope(6.0), 0.0);
  EXPECT_EQ(SpeedProfile::constant(7.0).at(123.0), 7.0);
  EXPECT_DOUBLE_EQ(SpeedProfile::ramp(0.0, 10.0, 10.0, 20.0).at(2.5), 12.5);
  EXPECT_THROW(SpeedProfile::table({}), std::invalid_argument);
  EXPECT_THROW(SpeedProfile::table({{1.0, 0.0}, {1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(SpeedProfile::table({{1.0, NAN}}), std::invalid_argument);
}

TEST(plant, SpeedControllerTracksARampAndHoldsSpeedAfterIt) {
  const PlantVehicleParams p;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, rolling_straight(10.0));
  ManoeuvreDriver driver(p, SpeedProfile::ramp(1.0, 10.0, 6.0, 20.0), nullptr);
  double worst_on_ramp = 0.0;
  run(plant, driver, 12.0, [&](const PlantTruth& t) {
    if (t.time_s > 2.5 && t.time_s < 6.0) {
      worst_on_ramp = std::max(worst_on_ramp, std::abs(t.vx - (10.0 + 2.0 * (t.time_s - 1.0))));
    }
  });
  EXPECT_LT(worst_on_ramp, 0.15);
  EXPECT_NEAR(plant.truth().vx, 20.0, 0.02);
}

TEST(plant, EventsOverrideTheSpeedControllerWhileTheyLast) {
  const PlantVehicleParams p;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, rolling_straight(20.0));
  ManoeuvreDriver driver(
      p, SpeedProfile::constant(20.0), nullptr,
      {{1.0, 2.0, LongitudinalAction::kDecelerate, 3.0}, {3.0, 4.0, LongitudinalAction::kCoast, 0.0}});
  run(plant, driver, 1.0);
  const double before = plant.truth().vx;
  run(plant, driver, 1.0);
  EXPECT_NEAR(before - plant.truth().vx, 3.0, 0.15);  // the requested 3 m/s^2 for 1 s
  const DriverCommand braking = driver.command(plant.truth());
  EXPECT_EQ(braking.drive_torque[kFrontLeft], 0.0);  // the event ended at 2 s: speed control drives again
  run(plant, driver, 1.5);
  const DriverCommand coasting = driver.command(plant.truth());
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    EXPECT_EQ(coasting.drive_torque[i], 0.0);
    EXPECT_EQ(coasting.brake_torque[i], 0.0);
  }
  run(plant, driver, 8.0);
  EXPECT_NEAR(plant.truth().vx, 20.0, 0.05);
}

TEST(plant, ThrottleBrakePulsesAlternateAndEventsMustNotOverlap) {
  const auto pulses = throttle_brake_pulses(10.0, 4.0, 1.0, 2, 1.5);
  ASSERT_EQ(pulses.size(), 4U);
  EXPECT_EQ(pulses[0].action, LongitudinalAction::kAccelerate);
  EXPECT_EQ(pulses[0].start_s, 10.0);
  EXPECT_EQ(pulses[0].end_s, 11.0);
  EXPECT_EQ(pulses[1].action, LongitudinalAction::kDecelerate);
  EXPECT_EQ(pulses[1].start_s, 12.0);
  EXPECT_EQ(pulses[3].start_s, 16.0);
  EXPECT_EQ(pulses[3].acceleration, 1.5);
  EXPECT_THROW(throttle_brake_pulses(0.0, 2.0, 1.5, 1, 1.0), std::invalid_argument);
  const PlantVehicleParams p;
  EXPECT_THROW(ManoeuvreDriver(p, std::nullopt, nullptr,
                               {{0.0, 2.0, LongitudinalAction::kCoast, 0.0},
                                {1.0, 3.0, LongitudinalAction::kCoast, 0.0}}),
               std::invalid_argument);
  EXPECT_THROW(ManoeuvreDriver(p, std::nullopt, nullptr, {{2.0, 1.0, LongitudinalAction::kCoast, 0.0}}),
               std::invalid_argument);
  EXPECT_THROW(ManoeuvreDriver(p, std::nullopt, nullptr, {{0.0, 1.0, LongitudinalAction::kDecelerate, -1.0}}),
               std::invalid_argument);
}

// ISO 3888-2 for a 1.75 m wide car (geometry from memory, see path.hpp): entry lane 2.175 m, side lane
// 2.75 m starting 1 m beside it, so the side lane's centre is 1.0875 + 1 + 1.375 = 3.4625 m over; exit
// lane 3 m wide sharing the entry lane's outer boundary, centre 0.4125 m over.
TEST(plant, LaneChangePathHasTheIso3888Geometry) {
  const LaneChangeGeometry g = LaneChangeGeometry::iso3888_2(1.75);
  EXPECT_DOUBLE_EQ(g.entry_length + g.shift_length + g.side_length + g.return_length + g.exit_length, 61.0);
  EXPECT_NEAR(g.side_offset, 3.4625, 1e-12);
  EXPECT_NEAR(g.exit_offset, 0.4125, 1e-12);
  const LaneChangePath path(Pose{5.0, 2.0, 0.5 * kPi}, g, TurnDirection::kLeft);
  EXPECT_EQ(path.offset(6.0), 0.0);
  EXPECT_NEAR(path.offset(12.0 + 6.75), 0.5 * 3.4625, 1e-12);
  EXPECT_DOUBLE_EQ(path.offset(30.0), g.side_offset);
  EXPECT_NEAR(path.offset(55.0), 0.4125, 1e-12);
  const Pose side = path.point(30.0);  // heading +y, a left lane change moves to -x
  EXPECT_NEAR(side.x, 5.0 - 3.4625, 1e-12);
  EXPECT_NEAR(side.y, 32.0, 1e-12);
  EXPECT_NEAR(path.project(side.x, side.y, 0.0), 30.0, 1e-12);
}

// A closed-loop lane change at 60 km/h on a dry road stays near the lane centres.
TEST(plant, PathFollowerDrivesTheLaneChange) {
  const PlantVehicleParams p;
  constexpr double kSpeed = 60.0 / 3.6;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, rolling_straight(kSpeed));
  const Pose start{20.0 - p.cg_to_rear_axle, 0.0, 0.0};  // the entry lane starts 20 m ahead of the rear axle
  const LaneChangeGeometry g = LaneChangeGeometry::iso3888_2(1.75);
  ManoeuvreDriver driver(
      p, SpeedProfile::constant(kSpeed),
      std::make_unique<PathFollower>(p, std::make_unique<LaneChangePath>(start, g, TurnDirection::kLeft)));
  double side_lane_min = INFINITY;
  double side_lane_max = -INFINITY;
  run(plant, driver, 7.0, [&](const PlantTruth& t) {
    const double station = t.x - start.x;
    if (station > 12.0 + 13.5 + 2.0 && station < 12.0 + 13.5 + 11.0 - 2.0) {
      side_lane_min = std::min(side_lane_min, t.y);
      side_lane_max = std::max(side_lane_max, t.y);
    }
  });
  const double half_margin = 0.5 * (1.75 + 1.0 - 1.75);  // the side lane leaves 0.5 m each side of the car
  EXPECT_GT(side_lane_min, g.side_offset - half_margin);
  EXPECT_LT(side_lane_max, g.side_offset + half_margin);
  EXPECT_NEAR(plant.truth().y, g.exit_offset, 0.25);
  EXPECT_NEAR(plant.truth().yaw, 0.0, 0.02);
}

// Lane keeping on a straight: the drift of the unmirrored tyre set is steered out.
TEST(plant, PathFollowerKeepsAStraightLane) {
  const PlantVehicleParams p;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, rolling_straight(25.0));
  ManoeuvreDriver driver(
      p, SpeedProfile::constant(25.0),
      std::make_unique<PathFollower>(p, std::make_unique<StraightPath>(Pose{-p.cg_to_rear_axle, 0.0, 0.0})));
  double worst = 0.0;
  run(plant, driver, 20.0, [&](const PlantTruth& t) { worst = std::max(worst, std::abs(t.y)); });
  EXPECT_LT(worst, 0.1);
}

}  // namespace
}  // namespace mu::sim
