// dump -> parse reproduces the calibration exactly, for float and double; a file may leave fields out.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calibration_compare.hpp"
#include "hal/calibration_json.hpp"

namespace {

using mu::est::Calibration;
using mu::hal::CalibrationLoadError;

template <typename Scalar>
void expect_round_trip(const Calibration<Scalar>& original) {
  const std::string text = mu::hal::dump_calibration(original);
  Calibration<Scalar> parsed = mu::test::every_field_changed<Scalar>();
  if (parsed.vehicle.mass == original.vehicle.mass) {
    parsed = Calibration<Scalar>{};  // start from something other than the original
  }
  CalibrationLoadError error;
  ASSERT_TRUE(mu::hal::parse_calibration(text, "round_trip.json", parsed, error)) << error.message << "\n"
                                                                                  << text;
  const mu::test::FieldComparison comparison = mu::test::compare_calibrations(parsed, original);
  EXPECT_TRUE(comparison.differing.empty())
      << "changed by dump -> parse: " << mu::test::joined(comparison.differing);
}

// The fixture really moves every compared field, so the round trip below covers every field.
template <typename Scalar>
void expect_every_field_changed() {
  const Calibration<Scalar> changed = mu::test::every_field_changed<Scalar>();
  ASSERT_EQ(mu::est::validate(changed), mu::est::CalibrationError::kNone);
  const mu::test::FieldComparison comparison = mu::test::compare_calibrations(changed, Calibration<Scalar>{});
  EXPECT_EQ(comparison.differing.size(), comparison.compared);
  EXPECT_EQ(comparison.compared, 92u);
}

TEST(calibration, RoundTripOfDefaultsIsExactDouble) { expect_round_trip(Calibration<double>{}); }

TEST(calibration, RoundTripOfDefaultsIsExactFloat) { expect_round_trip(Calibration<float>{}); }

TEST(calibration, ChangedFixtureMovesEveryField) {
  expect_every_field_changed<double>();
  expect_every_field_changed<float>();
}

TEST(calibration, RoundTripOfEveryFieldChangedDouble) {
  expect_round_trip(mu::test::every_field_changed<double>());
}

TEST(calibration, RoundTripOfEveryFieldChangedFloat) {
  expect_round_trip(mu::test::every_field_changed<float>());
}

// Neighbours of short decimals and the extremes of the float range must survive the shortest-digit output.
TEST(calibration, RoundTripOfAwkwardFloatsIsBitExact) {
  Calibration<float> c{};
  c.vehicle.mass = std::nextafter(1412.0f, 2000.0f);
  c.vehicle.steering_ratio = std::nextafter(16.0f, 0.0f);
  c.filter.process_noise = 1.17549435e-38f;      // FLT_MIN
  c.filter.wheel_force_noise = 3.40282347e+38f;  // FLT_MAX
  c.filter.ukf_kappa = -1.0f / 3.0f;
  expect_round_trip(c);
}

TEST(calibration, FloatDumpUsesShortestDecimals) {
  const std::string text = mu::hal::dump_calibration(Calibration<float>{});
  EXPECT_NE(text.find("\"initial_variance\": 0.1,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"process_noise\": 1e-05,"), std::string::npos) << text;
}

TEST(calibration, FileWithOnlyTheFormatGivesTheDefaults) {
  Calibration<double> parsed = mu::test::every_field_changed<double>();
  CalibrationLoadError error;
  ASSERT_TRUE(
      mu::hal::parse_calibration(R"({"format": "mu_ecu-calibration-1"})", "minimal.json", parsed, error))
      << error.message;
  const mu::test::FieldComparison comparison = mu::test::compare_calibrations(parsed, Calibration<double>{});
  EXPECT_TRUE(comparison.differing.empty()) << mu::test::joined(comparison.differing);
}

TEST(calibration, MissingFieldsKeepTheirDefaults) {
  const char* text = R"({
    "format": "mu_ecu-calibration-1",
    "vehicle": {"mass": {"value": 1500, "unit": "kg"}},
    "filter": {"reset_min_interval_steps": 7},
    "fusion": {}
  })";
  Calibration<double> parsed;
  CalibrationLoadError error;
  ASSERT_TRUE(mu::hal::parse_calibration(text, "partial.json", parsed, error)) << error.message;
  EXPECT_EQ(parsed.vehicle.mass, 1500.0);
  EXPECT_EQ(parsed.filter.reset_min_interval_steps, 7u);
  const mu::test::FieldComparison comparison = mu::test::compare_calibrations(parsed, Calibration<double>{});
  EXPECT_EQ(mu::test::joined(comparison.differing), "vehicle.mass, filter.reset_min_interval_steps");
}

}  // namespace
