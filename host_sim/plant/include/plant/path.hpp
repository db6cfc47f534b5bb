#pragma once
// Reference paths for the path-following driver: a circle of radius R to the left or right, and the
// ISO 3888-2 obstacle-avoidance lane change. Each path is parametrised by a station coordinate that grows
// along it (arc length on the circle, distance along the start heading on the lane change).

namespace mu::sim {

struct Pose {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;  // [rad]
};

enum class TurnDirection { kLeft, kRight };

class Path {
 public:
  Path() = default;
  Path(const Path&) = default;
  Path& operator=(const Path&) = default;
  virtual ~Path() = default;

  // Station of the path point nearest to (x, y). Where the path passes near several times (laps of a
  // circle), the candidate nearest to `hint` (the previous station).
  virtual double project(double x, double y, double hint) const = 0;
  virtual Pose point(double station) const = 0;
};

// A straight line along the start heading: lane keeping, which the plant needs because the 205/60R15 set
// (one measured tyre, used unmirrored on all four wheels to stay consistent with the estimator) has
// ply-steer and conicity offsets that make a car with a fixed straight steering wheel drift.
class StraightPath final : public Path {
 public:
  explicit StraightPath(const Pose& start) : start_(start) {}

  double project(double x, double y, double hint) const override;
  Pose point(double station) const override;

 private:
  Pose start_;
};

// Tangent to the start pose at station 0.
class CirclePath final : public Path {
 public:
  // Throws std::invalid_argument unless radius > 0.
  CirclePath(const Pose& start, double radius, TurnDirection direction);

  double project(double x, double y, double hint) const override;
  Pose point(double station) const override;

 private:
  double centre_x_;
  double centre_y_;
  double radius_;
  double turn_;         // +1 left (counter-clockwise), -1 right
  double start_angle_;  // of the start point, seen from the centre
};

// Lane centre line: straight entry, a half-cosine shift to the side lane, straight side lane, a
// half-cosine return to the exit lane's centre, then straight on.
struct LaneChangeGeometry {
  double entry_length;
  double shift_length;
  double side_length;
  double return_length;
  double exit_length;
  double side_offset;  // side-lane centre from the entry-lane centre [m]
  double exit_offset;  // exit-lane centre from the entry-lane centre [m]

  // ISO 3888-2:2011 obstacle-avoidance track for a vehicle of this width, from memory (docs/background.md 9.1
  // marks it [memory, verify]; the only verified fact is the 61 m total): sections 12 / 13.5 / 11 /
  // 12.5 / 12 m; lane widths 1.1 W + 0.25 (entry), W + 1 (side), 1.3 W + 0.25 m (exit, at least 3 m);
  // the side lane starts 1 m beside the entry lane; entry and exit lanes share their outer boundary.
  static LaneChangeGeometry iso3888_2(double vehicle_width);
};

class LaneChangePath final : public Path {
 public:
  // Throws std::invalid_argument for negative section lengths or zero transition lengths.
  LaneChangePath(const Pose& start, const LaneChangeGeometry& geometry, TurnDirection direction);

  double project(double x, double y, double hint) const override;
  Pose point(double station) const override;

  // Lateral offset of the centre line from the entry lane's, positive towards the turn direction.
  double offset(double station) const;

 private:
  double slope(double station) const;

  Pose start_;
  LaneChangeGeometry geometry_;
  double turn_;
};

}  // namespace mu::sim
