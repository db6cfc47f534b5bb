# Calibration file loader tests. GoogleTest names are calibration.<Test>, so `ctest -R '^calibration\.'`
# selects this area.

# The tests read the written JSON with nlohmann directly, independently of the loader.
find_package(nlohmann_json 3 REQUIRED)

# Writes the default calibration file; the default-file test names it when the file has drifted.
add_executable(calibration_write_default write_default_calibration.cpp)
target_link_libraries(calibration_write_default PRIVATE mu_calibration_json mu_warnings)

mu_add_gtest(calibration_test
  SOURCES test_round_trip.cpp test_errors.cpp test_units.cpp test_default_file.cpp test_plausibility.cpp
  LIBS mu_calibration_json nlohmann_json::nlohmann_json)
target_compile_definitions(calibration_test PRIVATE
  MU_CALIBRATION_DIR="${PROJECT_SOURCE_DIR}/firmware/calibration"
  MU_DEFAULT_CALIBRATION_FILE="${PROJECT_SOURCE_DIR}/firmware/calibration/c_class_default.json"
  MU_WRITE_DEFAULT_CALIBRATION="$<TARGET_FILE:calibration_write_default>")

# The calibration files of the plant's other cars, checked against the plant's parameters.
mu_add_gtest(calibration_car_files_test
  SOURCES test_car_files.cpp
  LIBS mu_calibration_json mu_plant)
target_compile_definitions(calibration_car_files_test PRIVATE
  MU_CALIBRATION_DIR="${PROJECT_SOURCE_DIR}/firmware/calibration")
