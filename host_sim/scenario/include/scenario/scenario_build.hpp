#pragma once
// From a parsed scenario to the plant's objects: vehicle parameters, road map, initial state and driver.

#include <memory>

#include "plant/cars.hpp"
#include "plant/driver.hpp"
#include "plant/road_map.hpp"
#include "plant/truth.hpp"
#include "plant/vehicle_params.hpp"
#include "scenario/scenario.hpp"

namespace mu::sim {

// The car's parameters with the scenario's vehicle overrides (drive layout, ABS) on top.
PlantVehicleParams vehicle_params(const Scenario& scenario, Car car);
RoadMap road_map(const Scenario& scenario);
// At the origin heading along x at the initial speed; on a path that starts with a curve, already at the
// curve's yaw rate, so the run does not begin with a yaw transient the scenario did not ask for.
PlantInitialState initial_state(const Scenario& scenario);
std::unique_ptr<SteeringProgram> make_steering(const Scenario& scenario, const PlantVehicleParams& params);
std::unique_ptr<Driver> make_driver(const Scenario& scenario, const PlantVehicleParams& params);

}  // namespace mu::sim
