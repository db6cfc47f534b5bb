# The truth plant of the host simulator: vehicle, tyres, road map, powertrain with ABS, drivers.
# Host code (double precision, std containers, exceptions for configuration errors), deterministic.
add_library(mu_plant STATIC
  src/cars.cpp
  src/driver.cpp
  src/path.cpp
  src/plant.cpp
  src/powertrain.cpp
  src/road_map.cpp
  src/speed_control.cpp
  src/steering.cpp
  src/tyre.cpp
  src/tyre_sets.cpp
  src/vehicle_params.cpp)
target_include_directories(mu_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_plant PUBLIC mu_estimator PRIVATE mu_warnings)
