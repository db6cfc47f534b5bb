// Scenario files: every file of the library parses into the numbers its text states (unit conversions
// checked against hand-computed SI values), and malformed files are rejected with the file name and the
// JSON path of the problem in the message.

#include "scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "scenario/scenario_build.hpp"

namespace mu::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

Scenario library_scenario(const std::string& name) {
  return parse_scenario_file(std::string(MU_SCENARIO_LIBRARY_DIR) + "/" + name + ".json");
}

// A small valid scenario that the rejection tests break one field at a time.
nlohmann::json minimal() {
  return nlohmann::json::parse(R"({
    "name": "minimal",
    "description": "test",
    "seed": 7,
    "duration": {"value": 2, "unit": "s"},
    "road": {"mu": 0.8},
    "driver": {
      "initial_speed": {"value": 50, "unit": "km/h"},
      "speed_profile": [{"time": {"value": 0, "unit": "s"}, "speed": {"value": 50, "unit": "km/h"}}],
      "steering": {"type": "straight"}
    },
    "frames": {"PT_WheelTorques": true, "INS_Velocity": false},
    "faults": [
      {"kind": "drop", "start": {"value": 1, "unit": "s"}, "end": {"value": 1.1, "unit": "s"},
       "frames": ["ESC_WheelSpeeds_F"]}
    ]
  })");
}

// The message of the ScenarioError the document raises, or "" when it parses.
std::string rejection(const nlohmann::json& document, const std::string& file_name = "bad.json") {
  try {
    parse_scenario_text(document.dump(), file_name);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "";
}

bool starts_with(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

TEST(ScenarioLibrary, EveryFileParsesAndIsNamedAfterItsFile) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(MU_SCENARIO_LIBRARY_DIR)) {
    if (entry.path().extension() != ".json") {
      continue;
    }
    SCOPED_TRACE(entry.path().string());
    const Scenario scenario = parse_scenario_file(entry.path().string());
    EXPECT_EQ(scenario.name, entry.path().stem().string());
    EXPECT_GT(scenario.duration_s, 0.0);
    EXPECT_FALSE(scenario.description.empty());
    names.insert(scenario.name);
  }
  // The paper's four, the seven standard manoeuvres, mu steps, highway cruise, low-speed manoeuvring.
  const std::set<std::string> expected = {
      "paper_straight_braking",       "paper_circle_braking",     "paper_straight_35kph",
      "paper_half_circle_33m",        "iso4138_steady_circle",    "iso7401_step_steer",
      "iso3888_2_double_lane_change", "iso21994_abs_braking",     "iso14512_split_mu_braking",
      "iso7975_braking_in_turn",      "mu_step_dry_wet_snow_ice", "highway_cruise_10min",
      "low_speed_manoeuvring"};
  EXPECT_EQ(names, expected);
}

TEST(ScenarioLibrary, PaperScenariosCarryThePaperNumbers) {
  const Scenario braking = library_scenario("paper_straight_braking");
  EXPECT_DOUBLE_EQ(braking.road.mu, 0.85);
  EXPECT_NEAR(braking.driver.initial_speed_mps, 100.0 / 3.6, 1e-12);
  ASSERT_EQ(braking.driver.speed_profile.size(), 3U);
  // Mild: (100 - 28) km/h over 10 s is 2 m/s^2.
  const double deceleration =
      (braking.driver.speed_profile[1].speed_mps - braking.driver.speed_profile[2].speed_mps) /
      (braking.driver.speed_profile[2].time_s - braking.driver.speed_profile[1].time_s);
  EXPECT_NEAR(deceleration, 2.0, 1e-12);

  const Scenario circle = library_scenario("paper_circle_braking");
  EXPECT_DOUBLE_EQ(circle.road.mu, 0.9);
  EXPECT_NEAR(circle.driver.initial_speed_mps, 60.0 / 3.6, 1e-12);
  ASSERT_EQ(circle.driver.steering.kind, SteeringKind::kPath);
  EXPECT_EQ(circle.driver.steering.path.kind, PathKind::kCircle);
  EXPECT_DOUBLE_EQ(circle.driver.steering.path.radius_m, 30.0);

  const Scenario straight = library_scenario("paper_straight_35kph");
  EXPECT_DOUBLE_EQ(straight.road.mu, 0.8);
  EXPECT_NEAR(straight.driver.initial_speed_mps, 35.0 / 3.6, 1e-12);

  const Scenario half = library_scenario("paper_half_circle_33m");
  ASSERT_EQ(half.driver.steering.path.pieces.size(), 3U);
  EXPECT_DOUBLE_EQ(half.driver.steering.path.pieces[1].radius_m, 33.0);
  EXPECT_NEAR(half.driver.steering.path.pieces[1].angle_rad, kPi, 1e-12);
  EXPECT_NEAR(half.driver.initial_speed_mps, 40.0 / 3.6, 1e-12);
}

TEST(ScenarioLibrary, UnitsFaultsAndOptionalFramesAreRead) {
  const Scenario cruise = library_scenario("highway_cruise_10min");
  EXPECT_DOUBLE_EQ(cruise.duration_s, 600.0);
  EXPECT_FALSE(cruise.frames_enabled[index_of(InputMessage::kWheelTorques)]);
  EXPECT_FALSE(cruise.frames_enabled[index_of(InputMessage::kInsVelocity)]);
  EXPECT_TRUE(cruise.frames_enabled[index_of(InputMessage::kWheelSpeedsFront)]);
  EXPECT_NEAR(cruise.sensors.rolling_radius_error[0], 0.003, 1e-15);
  EXPECT_NEAR(cruise.sensors.rolling_radius_error[3], -0.002, 1e-15);
  std::set<FaultKind> kinds;
  for (const FaultSpec& fault : cruise.faults) {
    kinds.insert(fault.kind);
  }
  EXPECT_EQ(kinds.size(), kFaultKindCount);  // every kind once in the cruise
  const FaultSpec& jitter = cruise.faults[8];
  EXPECT_EQ(jitter.kind, FaultKind::kTimestampJitter);
  EXPECT_EQ(jitter.jitter_us, 3000);
  EXPECT_EQ(jitter.start_us, 420000000);
  const FaultSpec& flood = cruise.faults[10];
  EXPECT_EQ(flood.flood_first_id, 0x100U);
  EXPECT_EQ(flood.flood_last_id, 0x1FFU);
  EXPECT_DOUBLE_EQ(flood.flood_rate_hz, 3000.0);

  const Scenario pulses = library_scenario("mu_step_dry_wet_snow_ice");
  EXPECT_EQ(pulses.driver.events.size(), 38U);  // 19 throttle and 19 brake pulses
  EXPECT_EQ(pulses.road.segments.size(), 3U);
  EXPECT_DOUBLE_EQ(pulses.road.segments[2].to_m, 5000.0);  // "5 km"
}

TEST(ScenarioFile, MinimalScenarioParses) {
  const Scenario scenario = parse_scenario_text(minimal().dump(), "minimal.json");
  EXPECT_EQ(scenario.name, "minimal");
  EXPECT_EQ(scenario.seed, 7U);
  ASSERT_EQ(scenario.faults.size(), 1U);
  EXPECT_EQ(scenario.faults[0].start_us, 1000000);
  EXPECT_EQ(scenario.faults[0].end_us, 1100000);
  EXPECT_EQ(scenario.faults[0].message_mask, message_bit(InputMessage::kWheelSpeedsFront));
  EXPECT_DOUBLE_EQ(scenario.faults[0].probability, 1.0);
}

TEST(ScenarioFile, WrongUnitNamesFileAndPath) {
  nlohmann::json document = minimal();
  document["driver"]["initial_speed"]["unit"] = "kph";
  EXPECT_EQ(rejection(document, "straight_braking.json"),
            "straight_braking.json: driver.initial_speed: unit \"kph\" is not one of km/h, m/s");
  document = minimal();
  document["faults"][0]["start"]["unit"] = "sec";
  EXPECT_EQ(rejection(document), "bad.json: faults[0].start: unit \"sec\" is not one of s, ms, min");
  document = minimal();
  document["duration"]["unit"] = "m";  // a distance unit for a time
  EXPECT_EQ(rejection(document), "bad.json: duration: unit \"m\" is not one of s, ms, min");
}

TEST(ScenarioFile, UnknownFieldNamesFileAndPath) {
  nlohmann::json document = minimal();
  document["colour"] = "red";
  EXPECT_TRUE(starts_with(rejection(document), "bad.json: colour: unknown field")) << rejection(document);
  document = minimal();
  document["driver"]["steering"]["gain"] = 2;
  EXPECT_TRUE(starts_with(rejection(document), "bad.json: driver.steering.gain: unknown field"));
  document = minimal();
  document["driver"]["initial_speed"]["tolerance"] = 1;
  EXPECT_TRUE(starts_with(rejection(document), "bad.json: driver.initial_speed.tolerance: unknown field"));
  document = minimal();
  document["faults"][0]["jitter"] = {{"value", 1}, {"unit", "ms"}};  // not a field of a drop
  EXPECT_TRUE(starts_with(rejection(document), "bad.json: faults[0].jitter: unknown field"));
}

TEST(ScenarioFile, WrongTypeNamesFileAndPath) {
  nlohmann::json document = minimal();
  document["seed"] = "7";
  EXPECT_EQ(rejection(document), "bad.json: seed: expected an integer, got a string");
  document = minimal();
  document["seed"] = 7.5;
  EXPECT_EQ(rejection(document), "bad.json: seed: expected an integer, got a fraction");
  document = minimal();
  document["road"]["mu"] = "high";
  EXPECT_EQ(rejection(document), "bad.json: road.mu: expected a number, got a string");
  document = minimal();
  document["driver"]["initial_speed"] = 50;
  EXPECT_EQ(rejection(document), "bad.json: driver.initial_speed: expected an object, got a number");
  document = minimal();
  document["frames"]["INS_Velocity"] = 1;
  EXPECT_EQ(rejection(document), "bad.json: frames.INS_Velocity: expected true or false, got a number");
  document = minimal();
  document["faults"][0]["frames"] = "ESC_WheelSpeeds_F";
  EXPECT_EQ(rejection(document), "bad.json: faults[0].frames: expected an array, got a string");
  document = minimal();
  document["driver"]["speed_profile"][0]["speed"]["value"] = true;
  EXPECT_EQ(rejection(document),
            "bad.json: driver.speed_profile[0].speed.value: expected a number, got a boolean");
  EXPECT_EQ(rejection(nlohmann::json::array()), "bad.json: (top level): expected an object, got an array");
}

TEST(ScenarioFile, MissingFieldNamesFileAndPath) {
  nlohmann::json document = minimal();
  document.erase("duration");
  EXPECT_EQ(rejection(document), "bad.json: duration: missing field");
  document = minimal();
  document["driver"]["initial_speed"].erase("unit");
  EXPECT_EQ(rejection(document), "bad.json: driver.initial_speed.unit: missing field");
  document = minimal();
  document["frames"].erase("PT_WheelTorques");
  EXPECT_EQ(rejection(document), "bad.json: frames.PT_WheelTorques: missing field");
  document = minimal();
  document["faults"][0].erase("frames");
  EXPECT_EQ(rejection(document), "bad.json: faults[0].frames: missing field");
  document = minimal();
  document["driver"]["steering"] = {{"type", "step"}, {"start", {{"value", 1}, {"unit", "s"}}}};
  EXPECT_EQ(rejection(document), "bad.json: driver.steering.amplitude: missing field");
}

TEST(ScenarioFile, ImplausibleValuesAreRejected) {
  nlohmann::json document = minimal();
  document["road"]["mu"] = 2.5;
  EXPECT_EQ(rejection(document), "bad.json: road.mu: 2.5 is outside (0, 2]");
  document = minimal();
  document["road"]["surface"] = "gravel";
  EXPECT_TRUE(
      starts_with(rejection(document), "bad.json: road.surface: \"gravel\" is not one of dry_asphalt"));
  document = minimal();
  document["name"] = "Straight Braking";
  EXPECT_TRUE(starts_with(rejection(document), "bad.json: name: \"Straight Braking\" must be made of"));
  document = minimal();
  document["faults"][0]["kind"] = "crc";
  EXPECT_TRUE(
      starts_with(rejection(document), "bad.json: faults[0].kind: \"crc\" is not one of drop, bad_crc"));
  document = minimal();
  document["faults"][0]["end"]["value"] = 0.5;
  EXPECT_EQ(rejection(document), "bad.json: faults[0].end: must come after \"start\"");
  document = minimal();
  document["faults"][0]["frames"] = {"ESC_WheelSpeeds"};
  EXPECT_EQ(rejection(document),
            "bad.json: faults[0].frames[0]: \"ESC_WheelSpeeds\" is not an input frame of can_matrix.md");
  document = minimal();
  document["faults"][0]["frames"] = {"INS_Velocity"};
  EXPECT_EQ(rejection(document), "bad.json: faults[0].frames[0]: INS_Velocity is switched off in \"frames\"");
  document = minimal();
  document["frames"]["ESC_VehicleDynamics"] = false;
  EXPECT_EQ(rejection(document),
            "bad.json: frames.ESC_VehicleDynamics: is always sent; only PT_WheelTorques and INS_Velocity can "
            "be switched");
  document = minimal();
  document["faults"][0] = {{"kind", "flood"},
                           {"start", {{"value", 1}, {"unit", "s"}}},
                           {"end", {{"value", 1.5}, {"unit", "s"}}},
                           {"rate", {{"value", 1000}, {"unit", "Hz"}}},
                           {"first_id", "0x080"},
                           {"last_id", "0x0C0"}};
  EXPECT_TRUE(starts_with(rejection(document),
                          "bad.json: faults[0].first_id: the flood range includes ESC_WheelSpeeds_F"));
  document["faults"][0]["first_id"] = "256";
  EXPECT_TRUE(
      starts_with(rejection(document), "bad.json: faults[0].first_id: \"256\" is not an 11-bit identifier"));
  document = minimal();
  document["driver"]["events"] = nlohmann::json::parse(R"([
    {"type": "coast", "start": {"value": 0.5, "unit": "s"}, "end": {"value": 1.5, "unit": "s"}},
    {"type": "decelerate", "start": {"value": 1, "unit": "s"}, "acceleration": {"value": 3, "unit": "m/s^2"}}])");
  EXPECT_EQ(rejection(document), "bad.json: driver.events: two events overlap at 1 s");
}

TEST(ScenarioFile, SyntaxErrorsAndMissingFilesAreRejected) {
  try {
    parse_scenario_text("{\"name\": ", "broken.json");
    FAIL() << "no error";
  } catch (const ScenarioError& error) {
    EXPECT_TRUE(starts_with(error.what(), "broken.json: invalid JSON: ")) << error.what();
  }
  try {
    parse_scenario_file("/nonexistent/dir/none.json");
    FAIL() << "no error";
  } catch (const ScenarioError& error) {
    EXPECT_EQ(std::string(error.what()), "/nonexistent/dir/none.json: cannot open the file");
  }
}

TEST(ScenarioFile, SensorErrorsAreConvertedToTheCanUnits) {
  nlohmann::json document = minimal();
  document["sensors"] = nlohmann::json::parse(R"({
    "wheel_speed": {"noise_std": {"value": 0.01, "unit": "m/s"}},
    "yaw_rate": {"bias": {"value": 0.01, "unit": "rad/s"}},
    "steering_angle": {"noise_std": {"value": 0.5, "unit": "deg"}, "bias": {"value": 0, "unit": "deg"}},
    "rolling_radius_error": {"value": [1, 0, 0, -2], "unit": "%"}
  })");
  const Scenario scenario = parse_scenario_text(document.dump(), "sensors.json");
  EXPECT_NEAR(scenario.sensors.wheel_speed_kmh.noise_std, 0.036, 1e-15);
  EXPECT_NEAR(scenario.sensors.yaw_rate_deg_s.bias, 0.5729577951308232, 1e-14);
  EXPECT_DOUBLE_EQ(scenario.sensors.steering_angle_deg.noise_std, 0.5);
  EXPECT_DOUBLE_EQ(scenario.sensors.rolling_radius_error[0], 0.01);
  EXPECT_DOUBLE_EQ(scenario.sensors.rolling_radius_error[3], -0.02);
  // Fields left out keep the defaults.
  EXPECT_DOUBLE_EQ(scenario.sensors.lat_accel_mps2.noise_std, SensorConfig{}.lat_accel_mps2.noise_std);
  document["sensors"]["rolling_radius_error"]["value"] = {1, 2};
  EXPECT_EQ(rejection(document), "bad.json: sensors.rolling_radius_error: needs 4 values (FL, FR, RL, RR)");
}

// "vehicle" overrides the chosen car: a drive layout only when it is given, ABS always.
TEST(ScenarioFile, VehicleOverridesApplyOnTopOfTheCar) {
  nlohmann::json document = minimal();
  const Scenario plain = parse_scenario_text(document.dump(), "minimal.json");
  EXPECT_EQ(vehicle_params(plain, Car::kSuv).drive_layout, DriveLayout::kAllWheelDrive);
  EXPECT_TRUE(vehicle_params(plain, Car::kSuv).abs.enabled);
  document["vehicle"] = {{"abs", false}};
  const Scenario no_abs = parse_scenario_text(document.dump(), "minimal.json");
  EXPECT_FALSE(no_abs.vehicle.drive_layout.has_value());
  EXPECT_EQ(vehicle_params(no_abs, Car::kRwdSaloon).drive_layout, DriveLayout::kRearWheelDrive);
  EXPECT_FALSE(vehicle_params(no_abs, Car::kRwdSaloon).abs.enabled);
  document["vehicle"]["drive_layout"] = "front_wheel_drive";
  const Scenario fwd = parse_scenario_text(document.dump(), "minimal.json");
  const PlantVehicleParams suv = vehicle_params(fwd, Car::kSuv);
  EXPECT_EQ(suv.drive_layout, DriveLayout::kFrontWheelDrive);
  EXPECT_EQ(suv.mass, car_params(Car::kSuv).mass);
}

TEST(RoadModeNames, RoundTrip) {
  for (const RoadMode mode : {RoadMode::kConsistent, RoadMode::kLmuScaled, RoadMode::kKiencke}) {
    RoadMode parsed{};
    ASSERT_TRUE(road_mode_from_name(road_mode_name(mode), parsed));
    EXPECT_EQ(parsed, mode);
  }
  RoadMode unused{};
  EXPECT_FALSE(road_mode_from_name("lmu", unused));
}

}  // namespace
}  // namespace mu::sim
