# Scenario files (nlohmann-json, validated field by field), the driver parts they need beyond the plant's,
# the truth CSV writer, and the run loop that ties plant, sensors and bus together. Host only.
find_package(nlohmann_json 3.10 REQUIRED)

add_library(mu_sim_scenario STATIC
  src/json_reader.cpp
  src/scenario_parser.cpp
  src/driver_parts.cpp
  src/scenario_build.cpp
  src/truth_csv.cpp
  src/run.cpp)
target_include_directories(mu_sim_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_sim_scenario
  PUBLIC mu_plant mu_sim_sensors mu_canlog
  PRIVATE nlohmann_json::nlohmann_json mu_warnings)

# The library of scenario files, for the tests and the install tree.
set(MU_SCENARIO_LIBRARY_DIR ${CMAKE_CURRENT_SOURCE_DIR}/library CACHE INTERNAL "Scenario files")
install(DIRECTORY library/ DESTINATION share/mu_ecu/scenarios FILES_MATCHING PATTERN "*.json")
