// The scenario's own driver parts against closed-form geometry: the piecewise path (points and
// projections on straights, arcs and the straight continuations), the steering table and the held steering.

#include "scenario/driver_parts.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace mu::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

PathPieceSpec straight(double length) {
  PathPieceSpec piece;
  piece.length_m = length;
  return piece;
}

PathPieceSpec arc(double radius, double angle, TurnDirection direction) {
  PathPieceSpec piece;
  piece.is_arc = true;
  piece.radius_m = radius;
  piece.angle_rad = angle;
  piece.direction = direction;
  return piece;
}

// The paper's half circle: 25 m straight, 180 deg left on 33 m, 40 m straight.
PiecewisePath half_circle() {
  return PiecewisePath(Pose{}, {straight(25.0), arc(33.0, kPi, TurnDirection::kLeft), straight(40.0)});
}

void expect_pose(const Pose& pose, double x, double y, double heading) {
  EXPECT_NEAR(pose.x, x, 1e-9);
  EXPECT_NEAR(pose.y, y, 1e-9);
  EXPECT_NEAR(pose.heading, heading, 1e-12);
}

TEST(PiecewisePath, PointsLieOnTheStraightsAndTheArc) {
  const PiecewisePath path = half_circle();
  const double arc_length = 33.0 * kPi;
  EXPECT_NEAR(path.length(), 65.0 + arc_length, 1e-12);
  expect_pose(path.point(0.0), 0.0, 0.0, 0.0);
  expect_pose(path.point(25.0), 25.0, 0.0, 0.0);
  expect_pose(path.point(25.0 + arc_length / 2.0), 58.0, 33.0, kPi / 2.0);
  expect_pose(path.point(25.0 + arc_length), 25.0, 66.0, kPi);
  expect_pose(path.point(65.0 + arc_length), -15.0, 66.0, kPi);
  // Beyond both ends the path runs on straight.
  expect_pose(path.point(75.0 + arc_length), -25.0, 66.0, kPi);
  expect_pose(path.point(-10.0), -10.0, 0.0, 0.0);
}

TEST(PiecewisePath, RightArcsTurnClockwise) {
  const PiecewisePath path(Pose{1.0, 2.0, 0.0}, {arc(10.0, kPi / 2.0, TurnDirection::kRight)});
  expect_pose(path.point(10.0 * kPi / 2.0), 11.0, -8.0, -kPi / 2.0);
  expect_pose(path.point(10.0 * kPi / 2.0 + 5.0), 11.0, -13.0, -kPi / 2.0);
}

TEST(PiecewisePath, ProjectionFindsTheNearestStation) {
  const PiecewisePath path = half_circle();
  const double arc_length = 33.0 * kPi;
  EXPECT_NEAR(path.project(10.0, 1.0, 0.0), 10.0, 1e-9);
  EXPECT_NEAR(path.project(-5.0, -1.0, 0.0), -5.0, 1e-9);
  // Outside and inside the arc at its apex.
  EXPECT_NEAR(path.project(60.0, 33.0, 60.0), 25.0 + arc_length / 2.0, 1e-9);
  EXPECT_NEAR(path.project(50.0, 33.0, 60.0), 25.0 + arc_length / 2.0, 1e-9);
  // 45 deg into the arc, 2 m outside it.
  const double c = std::cos(kPi / 4.0);
  EXPECT_NEAR(path.project(25.0 + 35.0 * c, 33.0 - 35.0 * c, 30.0), 25.0 + 33.0 * kPi / 4.0, 1e-9);
  EXPECT_NEAR(path.project(0.0, 66.5, 100.0), 50.0 + arc_length, 1e-9);
  EXPECT_NEAR(path.project(-100.0, 66.0, 150.0), 150.0 + arc_length, 1e-9);
}

TEST(PiecewisePath, RejectsEmptyAndDegeneratePieces) {
  EXPECT_THROW(PiecewisePath(Pose{}, {}), std::invalid_argument);
  EXPECT_THROW(PiecewisePath(Pose{}, {straight(0.0)}), std::invalid_argument);
  EXPECT_THROW(PiecewisePath(Pose{}, {arc(10.0, 0.0, TurnDirection::kLeft)}), std::invalid_argument);
}

PlantTruth at_time(double time_s) {
  PlantTruth truth;
  truth.time_s = time_s;
  return truth;
}

TEST(SteeringTable, InterpolatesAndHoldsOutside) {
  SteeringTable table({{1.0, 0.0}, {2.0, 1.0}, {4.0, -1.0}});
  EXPECT_DOUBLE_EQ(table.steering_wheel_angle(at_time(0.0)), 0.0);
  EXPECT_DOUBLE_EQ(table.steering_wheel_angle(at_time(1.5)), 0.5);
  EXPECT_DOUBLE_EQ(table.steering_wheel_angle(at_time(3.0)), 0.0);
  EXPECT_DOUBLE_EQ(table.steering_wheel_angle(at_time(3.5)), -0.5);
  EXPECT_DOUBLE_EQ(table.steering_wheel_angle(at_time(9.0)), -1.0);
  EXPECT_THROW(SteeringTable({}), std::invalid_argument);
  EXPECT_THROW(SteeringTable({{1.0, 0.0}, {1.0, 1.0}}), std::invalid_argument);
}

TEST(HeldSteering, FreezesTheLastAngle) {
  HeldSteering held(std::make_unique<SteeringTable>(std::vector<SteeringPoint>{{0.0, 0.0}, {10.0, 10.0}}),
                    2.0);
  EXPECT_DOUBLE_EQ(held.steering_wheel_angle(at_time(1.0)), 1.0);
  EXPECT_DOUBLE_EQ(held.steering_wheel_angle(at_time(1.999)), 1.999);
  EXPECT_DOUBLE_EQ(held.steering_wheel_angle(at_time(2.0)), 1.999);
  EXPECT_DOUBLE_EQ(held.steering_wheel_angle(at_time(8.0)), 1.999);
}

}  // namespace
}  // namespace mu::sim
