#include "scenario/driver_parts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace mu::sim {

namespace {

constexpr double kPi = 3.14159265358979323846264338327950;

double turn_sign(TurnDirection direction) { return direction == TurnDirection::kLeft ? 1.0 : -1.0; }

double wrap_to_two_pi(double angle) {
  const double wrapped = std::fmod(angle, 2.0 * kPi);
  return wrapped < 0.0 ? wrapped + 2.0 * kPi : wrapped;
}

double piece_length(const PathPieceSpec& spec) {
  return spec.is_arc ? spec.radius_m * spec.angle_rad : spec.length_m;
}

void check_piece(const PathPieceSpec& spec) {
  const bool valid = spec.is_arc ? spec.radius_m > 0.0 && spec.angle_rad > 0.0 : spec.length_m > 0.0;
  if (!valid) {
    throw std::invalid_argument("PiecewisePath: every piece needs a positive length, radius and angle");
  }
}

}  // namespace

PiecewisePath::PiecewisePath(const Pose& start, const std::vector<PathPieceSpec>& pieces) {
  if (pieces.empty()) {
    throw std::invalid_argument("PiecewisePath: needs at least one piece");
  }
  Pose pose = start;
  for (const PathPieceSpec& spec : pieces) {
    check_piece(spec);
    const Piece piece{spec, pose, length_, piece_length(spec)};
    pieces_.push_back(piece);
    pose = advance(piece, piece.length);
    length_ += piece.length;
  }
}

// Pose `along` metres into the piece; negative or beyond its end continues along the end tangents.
Pose PiecewisePath::advance(const Piece& piece, double along) {
  const Pose& start = piece.start;
  const double before = std::min(along, 0.0);
  const double after = std::max(along - piece.length, 0.0);
  const double inside = std::clamp(along, 0.0, piece.length);
  Pose pose = start;
  if (piece.spec.is_arc) {
    const double turn = turn_sign(piece.spec.direction);
    const double radius = piece.spec.radius_m;
    const double centre_x = start.x - turn * radius * std::sin(start.heading);
    const double centre_y = start.y + turn * radius * std::cos(start.heading);
    pose.heading = start.heading + turn * inside / radius;
    pose.x = centre_x + turn * radius * std::sin(pose.heading);
    pose.y = centre_y - turn * radius * std::cos(pose.heading);
  } else {
    pose.x += inside * std::cos(start.heading);
    pose.y += inside * std::sin(start.heading);
  }
  // Straight continuation: `before` along the start heading, `after` along the end heading.
  pose.x += before * std::cos(start.heading) + after * std::cos(pose.heading);
  pose.y += before * std::sin(start.heading) + after * std::sin(pose.heading);
  return pose;
}

Pose PiecewisePath::point(double station) const {
  auto piece = std::upper_bound(pieces_.begin(), pieces_.end(), station,
                                [](double s, const Piece& p) { return s < p.station; });
  const Piece& owner = piece == pieces_.begin() ? pieces_.front() : *std::prev(piece);
  return advance(owner, station - owner.station);
}

// Station of the point of `piece` nearest to (x, y); open ends extend the piece as a straight.
double PiecewisePath::project_on(const Piece& piece, double x, double y, bool open_before,
                                 bool open_after) const {
  const Pose& start = piece.start;
  double along = 0.0;
  if (piece.spec.is_arc) {
    const double turn = turn_sign(piece.spec.direction);
    const double radius = piece.spec.radius_m;
    const double centre_x = start.x - turn * radius * std::sin(start.heading);
    const double centre_y = start.y + turn * radius * std::cos(start.heading);
    // The heading at which the arc passes the point's direction from the centre.
    const double heading = std::atan2(turn * (x - centre_x), -turn * (y - centre_y));
    const double swept = wrap_to_two_pi(turn * (heading - start.heading));
    const double arc_angle = piece.spec.angle_rad;
    // Beyond the arc: the nearer end, judged by the swept angle's distance to either end.
    along =
        swept <= arc_angle ? swept * radius : (swept - arc_angle < 2.0 * kPi - swept ? piece.length : 0.0);
    const Pose end = advance(piece, piece.length);
    if (open_after && along >= piece.length) {
      along = piece.length +
              std::max(0.0, (x - end.x) * std::cos(end.heading) + (y - end.y) * std::sin(end.heading));
    }
    if (open_before && along <= 0.0) {
      along =
          std::min(0.0, (x - start.x) * std::cos(start.heading) + (y - start.y) * std::sin(start.heading));
    }
  } else {
    along = (x - start.x) * std::cos(start.heading) + (y - start.y) * std::sin(start.heading);
    along = std::clamp(along, open_before ? -std::numeric_limits<double>::infinity() : 0.0,
                       open_after ? std::numeric_limits<double>::infinity() : piece.length);
  }
  return piece.station + along;
}

double PiecewisePath::project(double x, double y, double hint) const {
  double best_station = 0.0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const double station = project_on(pieces_[i], x, y, i == 0U, i + 1U == pieces_.size());
    const Pose pose = point(station);
    const double distance = std::hypot(pose.x - x, pose.y - y);
    // Equally near candidates (a path that passes the same place twice): the one nearest the hint.
    const bool tie = std::fabs(distance - best_distance) < 1e-9;
    if (distance < best_distance - 1e-9 ||
        (tie && std::fabs(station - hint) < std::fabs(best_station - hint))) {
      best_distance = distance;
      best_station = station;
    }
  }
  return best_station;
}

SteeringTable::SteeringTable(std::vector<SteeringPoint> points) : points_(std::move(points)) {
  if (points_.empty()) {
    throw std::invalid_argument("SteeringTable: needs at least one point");
  }
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (!(points_[i].time_s > points_[i - 1].time_s)) {
      throw std::invalid_argument("SteeringTable: times must increase");
    }
  }
}

double SteeringTable::steering_wheel_angle(const PlantTruth& truth) {
  const double t = truth.time_s;
  if (t <= points_.front().time_s) {
    return points_.front().angle_rad;
  }
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (t < points_[i].time_s) {
      const SteeringPoint& a = points_[i - 1];
      const SteeringPoint& b = points_[i];
      return a.angle_rad + (b.angle_rad - a.angle_rad) * (t - a.time_s) / (b.time_s - a.time_s);
    }
  }
  return points_.back().angle_rad;
}

HeldSteering::HeldSteering(std::unique_ptr<SteeringProgram> inner, double hold_after_s)
    : inner_(std::move(inner)), hold_after_s_(hold_after_s) {}

double HeldSteering::steering_wheel_angle(const PlantTruth& truth) {
  if (truth.time_s < hold_after_s_) {
    last_angle_ = inner_->steering_wheel_angle(truth);
  }
  return last_angle_;
}

}  // namespace mu::sim
