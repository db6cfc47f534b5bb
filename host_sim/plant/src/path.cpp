#include "plant/path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mu::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

double turn_sign(TurnDirection direction) { return direction == TurnDirection::kLeft ? 1.0 : -1.0; }

// Smooth step from 0 to 1 over [0, 1] with zero slope at both ends: a half cosine.
double half_cosine(double u) { return 0.5 * (1.0 - std::cos(kPi * std::clamp(u, 0.0, 1.0))); }
double half_cosine_slope(double u) { return u <= 0.0 || u >= 1.0 ? 0.0 : 0.5 * kPi * std::sin(kPi * u); }

}  // namespace

double StraightPath::project(double x, double y, double /*hint*/) const {
  return (x - start_.x) * std::cos(start_.heading) + (y - start_.y) * std::sin(start_.heading);
}

Pose StraightPath::point(double station) const {
  return {start_.x + station * std::cos(start_.heading), start_.y + station * std::sin(start_.heading),
          start_.heading};
}

CirclePath::CirclePath(const Pose& start, double radius, TurnDirection direction)
    : radius_(radius), turn_(turn_sign(direction)) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument("CirclePath: radius must be finite and > 0");
  }
  centre_x_ = start.x - turn_ * radius * std::sin(start.heading);
  centre_y_ = start.y + turn_ * radius * std::cos(start.heading);
  start_angle_ = std::atan2(start.y - centre_y_, start.x - centre_x_);
}

double CirclePath::project(double x, double y, double hint) const {
  const double angle = std::atan2(y - centre_y_, x - centre_x_);
  const double lap = 2.0 * kPi * radius_;
  const double station = turn_ * (angle - start_angle_) * radius_;
  return station + lap * std::round((hint - station) / lap);
}

Pose CirclePath::point(double station) const {
  const double angle = start_angle_ + turn_ * station / radius_;
  return {centre_x_ + radius_ * std::cos(angle), centre_y_ + radius_ * std::sin(angle),
          angle + turn_ * 0.5 * kPi};
}

LaneChangeGeometry LaneChangeGeometry::iso3888_2(double vehicle_width) {
  const double entry_width = 1.1 * vehicle_width + 0.25;
  const double side_width = vehicle_width + 1.0;
  const double exit_width = std::max(1.3 * vehicle_width + 0.25, 3.0);
  const double lane_gap = 1.0;
  return {12.0,
          13.5,
          11.0,
          12.5,
          12.0,
          0.5 * entry_width + lane_gap + 0.5 * side_width,
          0.5 * (exit_width - entry_width)};
}

LaneChangePath::LaneChangePath(const Pose& start, const LaneChangeGeometry& geometry, TurnDirection direction)
    : start_(start), geometry_(geometry), turn_(turn_sign(direction)) {
  const LaneChangeGeometry& g = geometry;
  if (g.entry_length < 0.0 || g.side_length < 0.0 || g.exit_length < 0.0 || !(g.shift_length > 0.0) ||
      !(g.return_length > 0.0)) {
    throw std::invalid_argument("LaneChangePath: section lengths must be >= 0, transitions > 0");
  }
}

double LaneChangePath::offset(double station) const {
  const LaneChangeGeometry& g = geometry_;
  const double shift_start = g.entry_length;
  const double return_start = shift_start + g.shift_length + g.side_length;
  const double into_side = half_cosine((station - shift_start) / g.shift_length);
  const double back = half_cosine((station - return_start) / g.return_length);
  return g.side_offset * into_side + (g.exit_offset - g.side_offset) * back;
}

double LaneChangePath::slope(double station) const {
  const LaneChangeGeometry& g = geometry_;
  const double shift_start = g.entry_length;
  const double return_start = shift_start + g.shift_length + g.side_length;
  return g.side_offset * half_cosine_slope((station - shift_start) / g.shift_length) / g.shift_length +
         (g.exit_offset - g.side_offset) * half_cosine_slope((station - return_start) / g.return_length) /
             g.return_length;
}

// The lateral slope stays below about 0.45, so the point at the same station along the start heading is
// close enough to the nearest point for a pure-pursuit reference.
double LaneChangePath::project(double x, double y, double /*hint*/) const {
  return (x - start_.x) * std::cos(start_.heading) + (y - start_.y) * std::sin(start_.heading);
}

Pose LaneChangePath::point(double station) const {
  const double lateral = turn_ * offset(station);
  const double c = std::cos(start_.heading);
  const double s = std::sin(start_.heading);
  return {start_.x + station * c - lateral * s, start_.y + station * s + lateral * c,
          start_.heading + std::atan(turn_ * slope(station))};
}

}  // namespace mu::sim
