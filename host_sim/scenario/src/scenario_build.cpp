#include "scenario/scenario_build.hpp"

#include <utility>

#include "plant/path.hpp"
#include "plant/steering.hpp"
#include "scenario/driver_parts.hpp"

namespace mu::sim {

namespace {

double turn_sign(TurnDirection direction) { return direction == TurnDirection::kLeft ? 1.0 : -1.0; }

std::unique_ptr<Path> path(const PathSpec& spec) {
  const Pose start{};
  switch (spec.kind) {
    case PathKind::kCircle:
      return std::make_unique<CirclePath>(start, spec.radius_m, spec.direction);
    case PathKind::kLaneChange:
      return std::make_unique<LaneChangePath>(start, LaneChangeGeometry::iso3888_2(spec.vehicle_width_m),
                                              spec.direction);
    case PathKind::kPieces:
      break;
  }
  return std::make_unique<PiecewisePath>(start, spec.pieces);
}

// Curvature (signed, > 0 to the left) of the path where it starts.
double initial_curvature(const PathSpec& spec) {
  if (spec.kind == PathKind::kCircle) {
    return turn_sign(spec.direction) / spec.radius_m;
  }
  if (spec.kind == PathKind::kPieces && spec.pieces.front().is_arc) {
    return turn_sign(spec.pieces.front().direction) / spec.pieces.front().radius_m;
  }
  return 0.0;
}

}  // namespace

PlantVehicleParams vehicle_params(const Scenario& scenario, Car car) {
  PlantVehicleParams params = car_params(car);
  params.drive_layout = scenario.vehicle.drive_layout.value_or(params.drive_layout);
  params.abs.enabled = scenario.vehicle.abs;
  return params;
}

RoadMap road_map(const Scenario& scenario) {
  RoadMap map(scenario.road.mu, scenario.road.surface);
  for (const RoadSegment& segment : scenario.road.segments) {
    map.add(segment);
  }
  return map;
}

PlantInitialState initial_state(const Scenario& scenario) {
  PlantInitialState state;
  state.vx = scenario.driver.initial_speed_mps;
  if (scenario.driver.steering.kind == SteeringKind::kPath) {
    state.yaw_rate = state.vx * initial_curvature(scenario.driver.steering.path);
  }
  return state;
}

std::unique_ptr<SteeringProgram> make_steering(const Scenario& scenario, const PlantVehicleParams& params) {
  const SteeringSpec& spec = scenario.driver.steering;
  switch (spec.kind) {
    case SteeringKind::kStraight:
      return std::make_unique<ConstantSteer>(0.0);
    case SteeringKind::kStep:
      return std::make_unique<StepSteer>(spec.start_s, spec.amplitude_rad, spec.rate_rad_s);
    case SteeringKind::kSine:
      return std::make_unique<SineSteer>(spec.start_s, spec.amplitude_rad, spec.frequency_hz, spec.cycles);
    case SteeringKind::kSineWithDwell:
      return std::make_unique<SineWithDwell>(spec.start_s, spec.amplitude_rad, spec.frequency_hz,
                                             spec.dwell_s);
    case SteeringKind::kTable:
      return std::make_unique<SteeringTable>(spec.points);
    case SteeringKind::kPath:
      break;
  }
  std::unique_ptr<SteeringProgram> follower = std::make_unique<PathFollower>(params, path(spec.path));
  if (spec.hold_after_s) {
    return std::make_unique<HeldSteering>(std::move(follower), *spec.hold_after_s);
  }
  return follower;
}

std::unique_ptr<Driver> make_driver(const Scenario& scenario, const PlantVehicleParams& params) {
  std::optional<SpeedProfile> speed;
  if (!scenario.driver.speed_profile.empty()) {
    std::vector<SpeedProfile::Point> points;
    for (const SpeedPoint& point : scenario.driver.speed_profile) {
      points.push_back({point.time_s, point.speed_mps});
    }
    speed = SpeedProfile::table(std::move(points));
  }
  return std::make_unique<ManoeuvreDriver>(params, std::move(speed), make_steering(scenario, params),
                                           scenario.driver.events);
}

}  // namespace mu::sim
