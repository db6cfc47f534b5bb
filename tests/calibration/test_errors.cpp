// Every class of bad file is refused with the file name, the JSON path of the field and the reason.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "calibration_compare.hpp"
#include "hal/calibration_json.hpp"

namespace {

using mu::est::Calibration;
using mu::hal::CalibrationLoadError;

constexpr const char* kSource = "bad.json";

std::string with_format(const std::string& members) {
  return std::string(R"({"format": "mu_ecu-calibration-1", )") + members + "}";
}

// Refused, with `field` as the error's field and in the message after the file name; out untouched.
template <typename Scalar = double>
std::string expect_refused(const std::string& text, const std::string& field) {
  const Calibration<Scalar> before = mu::test::every_field_changed<Scalar>();
  Calibration<Scalar> out = before;
  CalibrationLoadError error;
  EXPECT_FALSE(mu::hal::parse_calibration(text, kSource, out, error)) << text;
  EXPECT_EQ(error.field, field) << error.message;
  const std::string prefix = std::string(kSource) + ": " + (field.empty() ? "" : field + ": ");
  EXPECT_EQ(error.message.rfind(prefix, 0), 0u) << error.message;
  EXPECT_TRUE(mu::test::compare_calibrations(out, before).differing.empty()) << "out changed on failure";
  return error.message;
}

// Refused; for a check of the message alone.
CalibrationLoadError refusal(const std::string& text) {
  Calibration<double> out;
  CalibrationLoadError error;
  EXPECT_FALSE(mu::hal::parse_calibration(text, kSource, out, error)) << text.substr(0, 200);
  return error;
}

void expect_contains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "\"" << part << "\" not in: " << message;
}

TEST(calibration, SyntaxErrorGivesLineColumnAndField) {
  // Line 4 is `    "mass": }`: 4 spaces, "mass" in columns 5-10, ':' 11, ' ' 12, '}' 13.
  const std::string text =
      "{\n"
      "  \"format\": \"mu_ecu-calibration-1\",\n"
      "  \"vehicle\": {\n"
      "    \"mass\": }\n"
      "}\n";
  const std::string message = expect_refused(text, "vehicle.mass");
  expect_contains(message, "syntax error");
  expect_contains(message, "line 4, column 13");
}

TEST(calibration, SyntaxErrorInsideListNamesTheElement) {
  const std::string message =
      expect_refused(with_format(R"("roads": {"typical": ["snow", "ice", ]})"), "roads.typical[2]");
  expect_contains(message, "syntax error");
  expect_contains(message, "line 1");
}

TEST(calibration, TruncatedFileIsASyntaxError) {
  expect_contains(expect_refused(R"({"format": "mu_ecu-calibration-1", "vehicle": {)", "vehicle"),
                  "syntax error");
  expect_contains(expect_refused("", ""), "syntax error");
}

// What the file puts into a message is cut to its first and last 200 bytes.
TEST(calibration, EchoedTextIsCapped) {
  // A million unclosed arrays: the path alone, "vehicle" and "[0]" a million times, would be 3 MB.
  const CalibrationLoadError nested = refusal(with_format(R"("vehicle": )" + std::string(1000000, '[')));
  EXPECT_LT(nested.message.size(), 600u) << nested.message.substr(0, 1000);
  EXPECT_EQ(nested.message.rfind("bad.json: vehicle[0][0][0]", 0), 0u) << nested.message;
  expect_contains(nested.message, "[0][ ... (2999607 bytes left out) ... 0][0]");
  expect_contains(nested.message, "syntax error");
  expect_contains(nested.message, "unexpected '}'");
  EXPECT_EQ(nested.message.rfind("bad.json: " + nested.field + ": ", 0), 0u);

  // A long unknown key, cut between its two-byte characters, not inside one.
  std::string key;
  for (int i = 0; i < 5000; ++i) {
    key += "\xc3\xa9";  // e acute
  }
  const std::string message = refusal(with_format("\"" + key + "\": 1")).message;
  expect_contains(message, ": unknown field");
  EXPECT_LT(message.size(), 600u);
  const std::size_t cut = message.find(" ... (");
  ASSERT_NE(cut, std::string::npos) << message.substr(0, 1000);
  const std::string head = message.substr(std::strlen("bad.json: "), cut - std::strlen("bad.json: "));
  EXPECT_EQ(head.size() % 2u, 0u) << head;
  EXPECT_EQ(head.substr(head.size() - 2u), "\xc3\xa9");
  // Text up to the cap is shown whole.
  const std::string short_key(400, 'k');
  EXPECT_EQ(expect_refused(with_format("\"" + short_key + "\": 1"), short_key),
            "bad.json: " + short_key + ": unknown field");
}

// nlohmann stops at a NUL byte as at the end of the input; the loader refuses the file instead of
// ignoring what follows.
TEST(calibration, NulByteIsRefused) {
  const std::string valid = with_format(R"("vehicle": {"mass": {"value": 1500, "unit": "kg"}})");
  const std::string after_end = valid + std::string(1, '\0') + R"({"vehicle": "ignored"})";
  EXPECT_EQ(expect_refused(after_end, ""),
            "bad.json: NUL byte at line 1, column 87 (byte 86 of 109): a calibration file is JSON text, "
            "and a parser would ignore what follows it");
  // Inside a string, on the second line.
  const std::string in_string =
      std::string("{\"format\": \"mu_ecu-calibration-1\",\n \"tyre\": {\"set\": \"mf") + '\0' + "87\"}}";
  expect_contains(expect_refused(in_string, ""), "NUL byte at line 2, column 21 ");
  // What comes before the NUL is a valid file.
  Calibration<double> out;
  CalibrationLoadError error;
  EXPECT_TRUE(mu::hal::parse_calibration(valid, kSource, out, error)) << error.message;
}

// A string may carry a NUL or another control character as an escape; the message shows it escaped, so
// a reader of the message as a C string gets all of it.
TEST(calibration, ControlCharactersInStringsAreShownEscaped) {
  const std::string set = expect_refused(with_format(R"("tyre": {"set": "mf\u000087"})"), "tyre.set");
  EXPECT_EQ(set.find('\0'), std::string::npos);
  EXPECT_EQ(set,
            "bad.json: tyre.set: unknown value \"mf\\u000087\"; expected one of \"pacejka2006\", \"mf87\"");
  const std::string key =
      expect_refused(with_format(R"("vehicle": {"mass\u0000\n": 1})"), "vehicle.mass\\u0000\\u000a");
  EXPECT_EQ(key, "bad.json: vehicle.mass\\u0000\\u000a: unknown field");
}

TEST(calibration, NumberTooLargeForJsonIsRefused) {
  const std::string message = expect_refused(
      with_format(R"("vehicle": {"mass": {"value": 1e999, "unit": "kg"}})"), "vehicle.mass.value");
  expect_contains(message, "overflow");
}

TEST(calibration, KeyGivenTwiceIsRefused) {
  const std::string text = with_format(
      R"("vehicle": {"mass": {"value": 1400, "unit": "kg"}, "mass": {"value": 1500, "unit": "kg"}})");
  expect_contains(expect_refused(text, "vehicle.mass"), "more than once");
  expect_refused(R"({"format": "mu_ecu-calibration-1", "format": "mu_ecu-calibration-1"})", "format");
}

TEST(calibration, FormatIsRequiredAndChecked) {
  expect_contains(expect_refused("{}", "format"), "missing");
  const std::string other = expect_refused(R"({"format": "mu_ecu-calibration-2"})", "format");
  expect_contains(other, "\"mu_ecu-calibration-2\" is not supported");
  expect_contains(other, "expected \"mu_ecu-calibration-1\"");
  expect_contains(expect_refused(R"({"format": 1})", "format"), "expected a string, got number");
  // Checked before anything else, so a file of another kind is named as such.
  expect_refused(R"({"vehicle": 3})", "format");
}

TEST(calibration, FileMustBeAnObject) {
  expect_contains(expect_refused("[1, 2]", ""), "expected a JSON object, got array");
  expect_contains(expect_refused("\"mu_ecu-calibration-1\"", ""), "got string");
}

TEST(calibration, UnknownFieldsAreRefused) {
  expect_contains(expect_refused(with_format(R"("vehicles": {})"), "vehicles"), "unknown field");
  expect_contains(
      expect_refused(with_format(R"("vehicle": {"masss": {"value": 1, "unit": "kg"}})"), "vehicle.masss"),
      "unknown field");
  expect_contains(
      expect_refused(with_format(R"("vehicle": {"mass": {"value": 1400, "unit": "kg", "tolerance": 5}})"),
                     "vehicle.mass.tolerance"),
      "unknown field");
  // A field of another section is unknown where it does not belong.
  expect_refused(with_format(R"("motion": {"mass": {"value": 1400, "unit": "kg"}})"), "motion.mass");
}

TEST(calibration, WrongTypesAreRefused) {
  struct Case {
    const char* members;
    const char* field;
    const char* reason;
  };
  const Case cases[] = {
      {R"("vehicle": 3)", "vehicle", "expected an object, got number"},
      {R"("vehicle": {"mass": 1412})", "vehicle.mass",
       R"(expected {"value": <number>, "unit": "kg"}, got number)"},
      {R"("vehicle": {"mass": {"value": "1412", "unit": "kg"}})", "vehicle.mass",
       "must be a number, got string"},
      {R"("vehicle": {"mass": {"value": 1412, "unit": 1}})", "vehicle.mass", "must be a string, got number"},
      {R"("vehicle": {"steering_ratio": "16"})", "vehicle.steering_ratio", "expected a number"},
      {R"("vehicle": {"steering_ratio": {"value": 16, "unit": "-"}})", "vehicle.steering_ratio",
       "got object"},
      {R"("vehicle": {"use_roll_stiffness_split": 1})", "vehicle.use_roll_stiffness_split",
       "expected true or false, got number"},
      {R"("filter": {"reset_min_interval_steps": 1.5})", "filter.reset_min_interval_steps",
       "expected a whole number, got number"},
      {R"("filter": {"reset_min_interval_steps": 100.0})", "filter.reset_min_interval_steps",
       "a whole number"},
      {R"("status": {"fault_recovery_steps": "100"})", "status.fault_recovery_steps", "got string"},
      {R"("tyre": {"set": 0})", "tyre.set", "expected a string, got number"},
      {R"("roads": {"typical": "snow"})", "roads.typical", "expected a list of road names, got string"},
      {R"("roads": {"typical": ["snow", 6]})", "roads.typical[1]", "expected a road name, got number"},
      {R"("timing": {"nominal_dt": null})", "timing.nominal_dt", "got null"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.members);
    expect_contains(expect_refused(with_format(c.members), c.field), c.reason);
  }
}

TEST(calibration, WrongUnitsAreRefused) {
  const std::string pound =
      expect_refused(with_format(R"("vehicle": {"mass": {"value": 3113, "unit": "lb"}})"), "vehicle.mass");
  expect_contains(pound, "unit \"lb\" not accepted; expected \"kg\"");
  // An alternative belongs to its own unit only: "g" is an acceleration, "deg" an angle.
  expect_refused(with_format(R"("vehicle": {"mass": {"value": 1412, "unit": "g"}})"), "vehicle.mass");
  expect_contains(expect_refused(with_format(R"("vehicle": {"track_front": {"value": 1.5, "unit": "deg"}})"),
                                 "vehicle.track_front"),
                  "expected \"m\" or \"mm\"");
  expect_refused(with_format(R"("vehicle": {"mass": {"value": 1412, "unit": "KG"}})"), "vehicle.mass");
  expect_contains(expect_refused(with_format(R"("vehicle": {"mass": {"value": 1412}})"), "vehicle.mass"),
                  "missing \"unit\"");
  expect_contains(expect_refused(with_format(R"("vehicle": {"mass": {"unit": "kg"}})"), "vehicle.mass"),
                  "missing \"value\"");
}

TEST(calibration, ValuesOutOfRangeAreRefused) {
  struct Case {
    const char* members;
    const char* field;
    const char* reason;
  };
  const Case cases[] = {
      {R"("vehicle": {"mass": {"value": 0, "unit": "kg"}})", "vehicle.mass",
       "value 0 kg is outside (0, inf) kg"},
      {R"("vehicle": {"mass": {"value": -1412, "unit": "kg"}})", "vehicle.mass",
       "value -1412 kg is outside (0, inf) kg"},
      {R"("vehicle": {"roll_stiffness_front_share": 1.5})", "vehicle.roll_stiffness_front_share",
       "value 1.5 is outside [0, 1]"},
      {R"("vehicle": {"roll_stiffness_front_share": -0.1})", "vehicle.roll_stiffness_front_share",
       "outside [0, 1]"},
      {R"("vehicle": {"aero_drag_area": {"value": -0.1, "unit": "m^2"}})", "vehicle.aero_drag_area",
       "outside [0, inf)"},
      {R"("motion": {"max_front_steer_angle": {"value": 100, "unit": "deg"}})",
       "motion.max_front_steer_angle", "value 100 deg = 1.745329252 rad is outside (0, 1.570796327) rad"},
      {R"("filter": {"process_noise": 0})", "filter.process_noise", "outside (0, inf)"},
      {R"("limits": {"frozen_steps": 0})", "limits.frozen_steps", "value 0 is outside [1, 4294967295]"},
      {R"("filter": {"reset_min_interval_steps": -1})", "filter.reset_min_interval_steps",
       "value -1 is outside [0, 4294967295]"},
      {R"("status": {"fault_recovery_steps": 4294967296})", "status.fault_recovery_steps",
       "value 4294967296 is outside [0, 4294967295]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.members);
    expect_contains(expect_refused(with_format(c.members), c.field), c.reason);
  }
}

TEST(calibration, ValuesThatDoNotFitTheScalarAreRefused) {
  expect_contains(expect_refused<float>(with_format(R"("vehicle": {"mass": {"value": 1e300, "unit": "kg"}})"),
                                        "vehicle.mass"),
                  "not finite as float");
  // 1e-50 is a positive double but rounds to 0 in float.
  expect_contains(
      expect_refused<float>(with_format(R"("filter": {"process_noise": 1e-50})"), "filter.process_noise"),
      "(0 as float) is outside (0, inf)");
  Calibration<double> out;
  CalibrationLoadError error;
  EXPECT_TRUE(
      mu::hal::parse_calibration(with_format(R"("filter": {"process_noise": 1e-50})"), kSource, out, error))
      << error.message;
}

TEST(calibration, UnknownEnumNamesAreRefused) {
  expect_contains(expect_refused(with_format(R"("tyre": {"set": "mf96"})"), "tyre.set"),
                  R"(unknown value "mf96"; expected one of "pacejka2006", "mf87")");
  expect_contains(expect_refused(with_format(R"("tyre": {"normaliser": "own_peak"})"), "tyre.normaliser"),
                  R"("mf_own_peak", "adjacent_road_peak")");
  expect_contains(
      expect_refused(with_format(R"("fusion": {"mode": "A"})"), "fusion.mode"),
      R"("information_weighted", "peak_area_at_slip_angle", "slip_weighted", "inverse_variance")");
  expect_contains(expect_refused(with_format(R"("fusion": {"wheel_combination": "Load_Weighted"})"),
                                 "fusion.wheel_combination"),
                  R"("load_weighted", "mean")");
  expect_contains(
      expect_refused(with_format(R"("roads": {"typical": ["gravel", "snow"]})"), "roads.typical[0]"),
      R"(unknown road "gravel")");
  expect_contains(
      expect_refused(with_format(R"("roads": {"typical": ["snow", "ice", "snow"]})"), "roads.typical[2]"),
      "listed twice");
}

TEST(calibration, ValidateErrorsSurfaceWithAField) {
  struct Case {
    const char* members;
    const char* field;
    mu::est::CalibrationError error;
  };
  const Case cases[] = {
      // enter 3 m/s above the default exit threshold of 2.5 m/s
      {R"("vehicle": {"low_speed_enter_below": {"value": 3, "unit": "m/s"}})",
       "vehicle.low_speed_enter_below", mu::est::CalibrationError::kLowSpeedMode},
      {R"("roads": {"typical": ["snow"]})", "roads.typical", mu::est::CalibrationError::kTypicalRoads},
      {R"("roads": {"typical": []})", "roads.typical", mu::est::CalibrationError::kTypicalRoads},
      // above the default state_max of 1.5
      {R"("filter": {"state_min": 1.6})", "filter", mu::est::CalibrationError::kFilterBounds},
      {R"("filter": {"initial_mu": 1.6})", "filter", mu::est::CalibrationError::kFilterBounds},
      // above the default variance_max of 0.25
      {R"("filter": {"unexcited_variance_bound": 0.5})", "filter", mu::est::CalibrationError::kFilterBounds},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.members);
    expect_contains(expect_refused(with_format(c.members), c.field), mu::est::to_string(c.error));
  }
}

// The message names the field, what is implausible, the value and the range, in the field's unit.
TEST(calibration, LoaderNamesTheImplausibleValueAndItsRange) {
  struct Message {
    const char* members;
    const char* field;
    const char* message;
  };
  const Message messages[] = {
      {R"("vehicle": {"cg_height": {"value": 540, "unit": "m"}})", "vehicle.cg_height",
       "bad.json: vehicle.cg_height: CG height implausible for a road vehicle: 540 m is outside [0.2, 1.5] "
       "m"},
      {R"("vehicle": {"mass": {"value": 1000000, "unit": "kg"}})", "vehicle.mass",
       "bad.json: vehicle.mass: vehicle mass implausible for a road vehicle: 1000000 kg is outside "
       "[300, 5000] kg"},
      {R"("vehicle": {"rolling_radius": {"value": 1e-6, "unit": "mm"}})", "vehicle.rolling_radius",
       "bad.json: vehicle.rolling_radius: rolling radius implausible for a road vehicle's wheel: 1e-09 m is "
       "outside [0.15, 0.6] m"},
      {R"("vehicle": {"cg_to_front_axle": {"value": 1, "unit": "mm"},)"
       R"( "cg_to_rear_axle": {"value": 1, "unit": "mm"}})",
       "vehicle",
       "bad.json: vehicle: wheelbase (cg_to_front_axle + cg_to_rear_axle) implausible for a road vehicle: "
       "0.002 m is outside [1.5, 4.5] m"},
      {R"("timing": {"nominal_dt": {"value": 1, "unit": "s"}})", "timing.nominal_dt",
       "bad.json: timing.nominal_dt: nominal time step must lie between the 10 ms input and the 20 ms "
       "output frame cycles: 1 s is outside [0.01, 0.02] s"},
      {R"("tyre": {"slip_stiffness_scale": 17.8})", "tyre.slip_stiffness_scale",
       "bad.json: tyre.slip_stiffness_scale: tyre slip stiffness scale implausible for road tyres: 17.8 is "
       "outside [0.5, 2]"},
      {R"("tyre": {"cornering_stiffness_scale": 0.1})", "tyre.cornering_stiffness_scale",
       "bad.json: tyre.cornering_stiffness_scale: tyre cornering stiffness scale implausible for road "
       "tyres: 0.1 is outside [0.5, 2]"},
      {R"("vehicle": {"cg_to_front_axle": {"value": 0.25, "unit": "m"},)"
       R"( "cg_to_rear_axle": {"value": 2.25, "unit": "m"}})",
       "vehicle",
       "bad.json: vehicle: the CG must lie between the axles (cg_to_front_axle / wheelbase): 0.1 is "
       "outside [0.2, 0.8]"},
      {R"("motion": {"dt_max": {"value": 5, "unit": "ms"}})", "timing.nominal_dt",
       "bad.json: timing.nominal_dt: nominal time step must lie within the motion dt clamp [dt_min, dt_max]: "
       "0.01 s is outside [0.001, 0.005] s"},
  };
  for (const Message& m : messages) {
    SCOPED_TRACE(m.members);
    EXPECT_EQ(expect_refused(with_format(m.members), m.field), m.message);
  }
  // A float calibration shows its bounds as written, not as their nearest floats (0.200000003).
  expect_contains(
      expect_refused<float>(with_format(R"("vehicle": {"cg_height": {"value": 540, "unit": "m"}})"),
                            "vehicle.cg_height"),
      "540 m is outside [0.2, 1.5] m");
}

TEST(calibration, LoadNamesAFileThatCannotBeRead) {
  const std::string path = "/nonexistent-mu-calibration-dir/missing.json";
  Calibration<double> out;
  CalibrationLoadError error;
  EXPECT_FALSE(mu::hal::load_calibration(path, out, error));
  EXPECT_EQ(error.field, "");
  EXPECT_EQ(error.message.rfind(path + ": cannot read the file", 0), 0u) << error.message;
  expect_contains(error.message, "No such file");

  // A directory opens but cannot be read; it must not pass for an empty file.
  const std::string directory = ::testing::TempDir();
  EXPECT_FALSE(mu::hal::load_calibration(directory, out, error));
  EXPECT_EQ(error.message.rfind(directory + ": cannot read the file", 0), 0u) << error.message;
}

TEST(calibration, LoadReadsTheFileAndNamesItInErrors) {
  const std::string path = ::testing::TempDir() + "calibration_load_test.json";
  const auto write = [&path](const std::string& text) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    ASSERT_NE(file, nullptr);
    ASSERT_EQ(std::fwrite(text.data(), 1, text.size(), file), text.size());
    ASSERT_EQ(std::fclose(file), 0);
  };
  Calibration<float> out;
  CalibrationLoadError error;
  write(with_format(R"("vehicle": {"mass": {"value": 1500, "unit": "kg"}})"));
  ASSERT_TRUE(mu::hal::load_calibration(path, out, error)) << error.message;
  EXPECT_EQ(out.vehicle.mass, 1500.0f);

  write(with_format(R"("vehicle": {"mass": {"value": 1500, "unit": "lb"}})"));
  EXPECT_FALSE(mu::hal::load_calibration(path, out, error));
  EXPECT_EQ(error.field, "vehicle.mass");
  EXPECT_EQ(error.message.rfind(path + ": vehicle.mass: ", 0), 0u) << error.message;
  std::remove(path.c_str());
}

}  // namespace
