// The accepted alternative units are converted to the struct's units, checked against closed forms.

#include <gtest/gtest.h>

#include <string>

#include "hal/calibration_json.hpp"

namespace {

using mu::est::Calibration;
using mu::hal::CalibrationLoadError;

constexpr double kPi = 3.14159265358979323846;
constexpr double kStandardGravity = 9.80665;  // [m/s^2], 3rd CGPM (1901)

template <typename Scalar>
Calibration<Scalar> parse_members(const std::string& members) {
  Calibration<Scalar> out;
  CalibrationLoadError error;
  const std::string text = R"({"format": "mu_ecu-calibration-1", )" + members + "}";
  EXPECT_TRUE(mu::hal::parse_calibration(text, "units.json", out, error)) << error.message;
  return out;
}

const char* const kAlternativeUnits = R"(
  "vehicle": {
    "track_front": {"value": 1550, "unit": "mm"},
    "cg_height": {"value": 540, "unit": "mm"},
    "min_wheel_load": {"value": 0.05, "unit": "kN"},
    "slip_speed_floor": {"value": 3.6, "unit": "km/h"}
  },
  "motion": {
    "max_front_steer_angle": {"value": 30, "unit": "deg"},
    "dt_max": {"value": 100, "unit": "ms"},
    "accel_offset_limit": {"value": 0.1, "unit": "g"}
  },
  "filter": {
    "accel_noise": {"value": 0.01, "unit": "g"},
    "yaw_accel_noise": {"value": 45, "unit": "deg/s^2"},
    "wheel_force_noise": {"value": 0.15, "unit": "kN"}
  },
  "limits": {
    "max_abs_accel": {"value": 2, "unit": "g"},
    "max_abs_yaw_rate": {"value": 90, "unit": "deg/s"},
    "max_abs_steer": {"value": 720, "unit": "deg"},
    "max_wheel_speed": {"value": 324, "unit": "km/h"}
  },
  "timing": {"nominal_dt": {"value": 10, "unit": "ms"}}
)";

TEST(calibration, AlternativeUnitsConvertToClosedFormsDouble) {
  const Calibration<double> c = parse_members<double>(kAlternativeUnits);
  EXPECT_DOUBLE_EQ(c.vehicle.track_front, 1.55);
  EXPECT_DOUBLE_EQ(c.vehicle.cg_height, 0.54);
  EXPECT_DOUBLE_EQ(c.vehicle.min_wheel_load, 50.0);
  EXPECT_DOUBLE_EQ(c.vehicle.slip_speed_floor, 1.0);
  EXPECT_DOUBLE_EQ(c.motion.max_front_steer_angle, kPi / 6.0);
  EXPECT_DOUBLE_EQ(c.motion.dt_max, 0.1);
  EXPECT_DOUBLE_EQ(c.motion.accel_offset_limit, 0.980665);
  EXPECT_DOUBLE_EQ(c.filter.accel_noise, 0.01 * kStandardGravity);
  EXPECT_DOUBLE_EQ(c.filter.yaw_accel_noise, kPi / 4.0);
  EXPECT_DOUBLE_EQ(c.filter.wheel_force_noise, 150.0);
  EXPECT_DOUBLE_EQ(c.limits.max_abs_accel, 19.6133);
  EXPECT_DOUBLE_EQ(c.limits.max_abs_yaw_rate, kPi / 2.0);
  EXPECT_DOUBLE_EQ(c.limits.max_abs_steer, 4.0 * kPi);
  EXPECT_DOUBLE_EQ(c.limits.max_wheel_speed, 90.0);
  EXPECT_DOUBLE_EQ(c.nominal_dt, 0.01);
}

TEST(calibration, AlternativeUnitsConvertToClosedFormsFloat) {
  const Calibration<float> c = parse_members<float>(kAlternativeUnits);
  EXPECT_FLOAT_EQ(c.vehicle.track_front, 1.55f);
  EXPECT_FLOAT_EQ(c.vehicle.slip_speed_floor, 1.0f);
  EXPECT_FLOAT_EQ(c.motion.max_front_steer_angle, static_cast<float>(kPi / 6.0));
  EXPECT_FLOAT_EQ(c.limits.max_abs_accel, 19.6133f);
  EXPECT_FLOAT_EQ(c.limits.max_abs_steer, static_cast<float>(4.0 * kPi));
  EXPECT_FLOAT_EQ(c.limits.max_wheel_speed, 90.0f);
  EXPECT_FLOAT_EQ(c.nominal_dt, 0.01f);
}

// The canonical unit is taken as written, to the last bit.
TEST(calibration, CanonicalUnitsAreTakenUnchanged) {
  const Calibration<double> c = parse_members<double>(R"(
    "vehicle": {"mass": {"value": 1500, "unit": "kg"}, "track_rear": {"value": 1.57, "unit": "m"}},
    "limits": {"max_abs_steer": {"value": 12.6, "unit": "rad"}, "max_wheel_speed": {"value": 88.5, "unit": "m/s"}}
  )");
  EXPECT_EQ(c.vehicle.mass, 1500.0);
  EXPECT_EQ(c.vehicle.track_rear, 1.57);
  EXPECT_EQ(c.limits.max_abs_steer, 12.6);
  EXPECT_EQ(c.limits.max_wheel_speed, 88.5);
}

}  // namespace
