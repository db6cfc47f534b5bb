#pragma once
// Driver building blocks the scenario files need beyond the plant's own (plant/path.hpp,
// plant/steering.hpp): a path made of straights and arcs (the paper's half circle, a straight lane to
// keep), a steering-wheel angle table over time (low-speed manoeuvring, reversing), and a wrapper that
// holds the steering wheel from a given time on (ISO 7975 braking in a turn).

#include <memory>
#include <vector>

#include "plant/path.hpp"
#include "plant/steering.hpp"
#include "scenario/scenario.hpp"

namespace mu::sim {

// Pieces laid end to end from `start`; before the first piece and after the last one the path runs on
// straight along the end headings, so a lookahead beyond either end stays defined.
class PiecewisePath final : public Path {
 public:
  // Throws std::invalid_argument for no pieces, or a piece with a non-positive length, radius or angle.
  PiecewisePath(const Pose& start, const std::vector<PathPieceSpec>& pieces);

  double project(double x, double y, double hint) const override;
  Pose point(double station) const override;

  double length() const { return length_; }

 private:
  struct Piece {
    PathPieceSpec spec;
    Pose start;
    double station;  // at the piece's start
    double length;
  };

  static Pose advance(const Piece& piece, double along);
  double project_on(const Piece& piece, double x, double y, bool open_before, bool open_after) const;

  std::vector<Piece> pieces_;
  double length_ = 0.0;
};

// Piecewise linear steering-wheel angle over time, held before the first and after the last point.
class SteeringTable final : public SteeringProgram {
 public:
  // Throws std::invalid_argument for no points or times that do not increase.
  explicit SteeringTable(std::vector<SteeringPoint> points);
  double steering_wheel_angle(const PlantTruth& truth) override;

 private:
  std::vector<SteeringPoint> points_;
};

// The inner program until hold_after_s, then its last angle for good.
class HeldSteering final : public SteeringProgram {
 public:
  HeldSteering(std::unique_ptr<SteeringProgram> inner, double hold_after_s);
  double steering_wheel_angle(const PlantTruth& truth) override;

 private:
  std::unique_ptr<SteeringProgram> inner_;
  double hold_after_s_;
  double last_angle_ = 0.0;
};

}  // namespace mu::sim
