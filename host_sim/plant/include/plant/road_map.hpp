#pragma once
// The road as the tyres see it: a friction map over the distance travelled along the vehicle's path and
// the side of the car. Patches, mu steps and split-mu are segments laid over a base surface; each wheel
// reads the surface at its own position (the CG distance plus its axle's offset, left or right side).

#include <cstddef>
#include <optional>
#include <vector>

#include "estimator/road_model.hpp"

namespace mu::sim {

enum class RoadSide { kBoth, kLeft, kRight };

struct RoadSurface {
  double mu;               // peak friction coefficient mu_road [-]
  est::RoadId road_class;  // the curve shape road mode (c) scales to mu
};

struct RoadSegment {
  double from_m;  // start distance, inclusive [m]
  double to_m;    // end distance, exclusive [m]
  RoadSide side;
  double mu;
  // Curve shape for road mode (c); without one, the typical road whose peak is nearest to mu.
  std::optional<est::RoadId> road_class;
};

// The typical road (docs/method.md 1.3, the paper's six) whose Burckhardt peak is nearest to mu.
est::RoadId nearest_typical_road(double mu);

class RoadMap {
 public:
  // Throws std::invalid_argument for a friction outside (0, kMaxMu].
  explicit RoadMap(double base_mu = 1.0, std::optional<est::RoadId> base_class = std::nullopt);

  // Later segments lie on top of earlier ones where they overlap. Throws std::invalid_argument for an
  // empty or NaN interval or a friction outside (0, kMaxMu].
  RoadMap& add(const RoadSegment& segment);

  // Index into the surfaces: 0 is the base, i > 0 the surface of the i-th segment added.
  std::size_t surface_index(double distance_m, bool left_side) const;
  const RoadSurface& surface(std::size_t index) const { return surfaces_.at(index); }
  std::size_t surface_count() const { return surfaces_.size(); }
  const RoadSurface& at(double distance_m, bool left_side) const {
    return surface(surface_index(distance_m, left_side));
  }

  static constexpr double kMaxMu = 2.0;

 private:
  struct Patch {
    double from_m;
    double to_m;
    RoadSide side;
  };

  static RoadSurface make_surface(double mu, std::optional<est::RoadId> road_class);

  std::vector<RoadSurface> surfaces_;
  std::vector<Patch> patches_;  // patches_[i] carries surfaces_[i + 1]
};

}  // namespace mu::sim
