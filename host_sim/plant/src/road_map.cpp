#include "plant/road_map.hpp"

#include <stdexcept>
#include <string>

namespace mu::sim {

namespace {

void require_friction(double mu, const char* what) {
  if (!(mu > 0.0 && mu <= RoadMap::kMaxMu)) {
    throw std::invalid_argument(std::string(what) + ": friction coefficient " + std::to_string(mu) +
                                " outside (0, " + std::to_string(RoadMap::kMaxMu) + "]");
  }
}

bool covers_side(RoadSide side, bool left_side) {
  return side == RoadSide::kBoth || (side == RoadSide::kLeft) == left_side;
}

}  // namespace

est::RoadId nearest_typical_road(double mu) {
  const auto roads = est::TypicalRoadSet<double>::standard();
  return roads[roads.nearest(mu)].road.id;
}

RoadSurface RoadMap::make_surface(double mu, std::optional<est::RoadId> road_class) {
  return {mu, road_class.value_or(nearest_typical_road(mu))};
}

RoadMap::RoadMap(double base_mu, std::optional<est::RoadId> base_class) {
  require_friction(base_mu, "road map base surface");
  surfaces_.push_back(make_surface(base_mu, base_class));
}

RoadMap& RoadMap::add(const RoadSegment& segment) {
  const std::string what = "road segment " + std::to_string(patches_.size());
  if (!(segment.from_m < segment.to_m)) {  // also false for NaN
    throw std::invalid_argument(what + ": needs from_m < to_m (either may be infinite), got [" +
                                std::to_string(segment.from_m) + ", " + std::to_string(segment.to_m) + ")");
  }
  require_friction(segment.mu, what.c_str());
  patches_.push_back({segment.from_m, segment.to_m, segment.side});
  surfaces_.push_back(make_surface(segment.mu, segment.road_class));
  return *this;
}

std::size_t RoadMap::surface_index(double distance_m, bool left_side) const {
  for (std::size_t i = patches_.size(); i > 0; --i) {
    const Patch& patch = patches_[i - 1];
    if (covers_side(patch.side, left_side) && distance_m >= patch.from_m && distance_m < patch.to_m) {
      return i;
    }
  }
  return 0;
}

}  // namespace mu::sim
