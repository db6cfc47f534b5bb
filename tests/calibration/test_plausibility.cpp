// validate() refuses what no road vehicle has (each physical field outside its plausible range, and the
// dimensions out of proportion), each with its own error, and accepts both ends of every range; the car
// files stay within them. How the loader reports these: test_errors.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "estimator/calibration.hpp"
#include "hal/calibration_json.hpp"

namespace {

using mu::est::Calibration;
using mu::est::CalibrationError;
using mu::est::PlausibleRange;

template <typename S>
struct Case {
  const char* name;
  CalibrationError error;
  // Puts `value` where the check looks: into the field, or for a check between fields into the ratio,
  // with every field in its own range (and the ratio exact at the range's bounds).
  void (*set)(Calibration<S>&, S value);
  PlausibleRange<S> range;
  std::vector<S> refused;  // the values and others clearly outside
};

template <typename S>
std::vector<Case<S>> cases() {
  using C = Calibration<S>;
  using E = CalibrationError;
  return {
      {"mass",
       E::kVehicleMass,
       [](C& c, S v) { c.vehicle.mass = v; },
       mu::est::kMassRange<S>,
       {S(1e6), S(0), S(-1412), S(NAN), S(INFINITY)}},  // 1 000 t
      {"yaw_inertia",
       E::kYawInertia,
       [](C& c, S v) { c.vehicle.yaw_inertia = v; },
       mu::est::kYawInertiaRange<S>,
       {S(1.5367e9), S(1.5367)}},
      // Split evenly, so the CG stays between the axles.
      {"wheelbase",
       E::kWheelbase,
       [](C& c, S v) {
         c.vehicle.cg_to_front_axle = v / S(2);
         c.vehicle.cg_to_rear_axle = v / S(2);
       },
       mu::est::kWheelbaseRange<S>,
       {S(2e-6), S(2910), S(0)}},  // 2 um
      // The other track follows into its range, so their ratio stays plausible at the boundaries.
      {"track_front",
       E::kTrackFront,
       [](C& c, S v) {
         c.vehicle.track_front = v;
         c.vehicle.track_rear = mu::est::math::clamp(v, S(0.9), S(2.2));
       },
       mu::est::kTrackRange<S>,
       {S(1550), S(0)}},
      {"track_rear",
       E::kTrackRear,
       [](C& c, S v) {
         c.vehicle.track_rear = v;
         c.vehicle.track_front = mu::est::math::clamp(v, S(0.9), S(2.2));
       },
       mu::est::kTrackRange<S>,
       {S(1550), S(-1.55)}},
      {"cg_height",
       E::kCgHeight,
       [](C& c, S v) { c.vehicle.cg_height = v; },
       mu::est::kCgHeightRange<S>,
       {S(540), S(0.054), S(0)}},  // 540 m: a mm/m mix-up
      {"rolling_radius",
       E::kRollingRadius,
       [](C& c, S v) { c.vehicle.rolling_radius = v; },
       mu::est::kRollingRadiusRange<S>,
       {S(1e-9), S(310), S(0)}},  // 1 nm
      {"wheel_inertia",
       E::kWheelInertia,
       [](C& c, S v) { c.vehicle.wheel_inertia = v; },
       mu::est::kWheelInertiaRange<S>,
       {S(900), S(0)}},
      {"steering_ratio",
       E::kSteeringRatio,
       [](C& c, S v) { c.vehicle.steering_ratio = v; },
       mu::est::kSteeringRatioRange<S>,
       {S(1), S(160), S(0)}},
      {"rolling_resistance",
       E::kRollingResistance,
       [](C& c, S v) { c.vehicle.rolling_resistance = v; },
       mu::est::kRollingResistanceRange<S>,
       {S(1.2), S(-0.012)}},  // 1.2: a per-cent mix-up
      {"aero_drag_area",
       E::kDragArea,
       [](C& c, S v) { c.aero_drag_area = v; },
       mu::est::kDragAreaRange<S>,
       {S(6600), S(0)}},
      {"air_density",
       E::kAirDensity,
       [](C& c, S v) { c.air_density = v; },
       mu::est::kAirDensityRange<S>,
       {S(1200), S(0)}},
      {"nominal_dt",
       E::kTimeStep,
       [](C& c, S v) { c.nominal_dt = v; },
       mu::est::kNominalDtRange<S>,
       {S(1), S(0.001), S(0.1), S(0)}},  // a 1 s step
      {"tyre.nominal_load",
       E::kTyreNominalLoad,
       [](C& c, S v) { c.tyre_nominal_load = v; },
       mu::est::kTyreNominalLoadRange<S>,
       {S(4), S(4e6)}},
      {"tyre.slip_stiffness_scale",
       E::kSlipStiffnessScale,
       [](C& c, S v) { c.tyre_slip_stiffness_scale = v; },
       mu::est::kStiffnessScaleRange<S>,
       {S(17.8), S(0.01), S(0)}},
      {"tyre.cornering_stiffness_scale",
       E::kCorneringStiffnessScale,
       [](C& c, S v) { c.tyre_cornering_stiffness_scale = v; },
       mu::est::kStiffnessScaleRange<S>,
       {S(11.6), S(0.01), S(0)}},
      // a / wheelbase on a 2.5 m wheelbase (a and b both exact at 0.2 and 0.8).
      {"cg_position",
       E::kCgPosition,
       [](C& c, S v) {
         c.vehicle.cg_to_front_axle = v * S(2.5);
         c.vehicle.cg_to_rear_axle = S(2.5) - v * S(2.5);
       },
       mu::est::kCgPositionRange<S>,
       {S(-0.1), S(0), S(1), S(1.2), S(0.1), S(0.9)}},
      // Rear track 2 m below a ratio of 1, 1 m above, so the front one v times it is in range.
      {"track_ratio",
       E::kTrackRatio,
       [](C& c, S v) {
         c.vehicle.track_rear = v < S(1) ? S(2) : S(1);
         c.vehicle.track_front = v * c.vehicle.track_rear;
       },
       mu::est::kTrackRatioRange<S>,
       {S(0.5), S(0.75), S(1.3), S(2)}},
      // 2 R / wheelbase on a 4 m wheelbase below 0.3, a 2 m one above, so R is in range.
      {"wheel_size",
       E::kWheelSize,
       [](C& c, S v) {
         const S length = v < S(0.3) ? S(4) : S(2);
         c.vehicle.cg_to_front_axle = length / S(2);
         c.vehicle.cg_to_rear_axle = length / S(2);
         c.vehicle.rolling_radius = v * length / S(2);
       },
       mu::est::kWheelDiameterToWheelbaseRange<S>,
       {S(0.09), S(0.55), S(0.6)}},
      // A clamp of [12, 18] ms around the step.
      {"nominal_dt within dt_min, dt_max",
       E::kTimeStepClamped,
       [](C& c, S v) {
         c.motion.dt_min = S(0.012);
         c.motion.dt_max = S(0.018);
         c.nominal_dt = v;
       },
       PlausibleRange<S>{S(0.012), S(0.018)},
       {S(0.01), S(0.0119), S(0.0181), S(0.02)}},
  };
}

template <typename S>
CalibrationError with(const Case<S>& c, S value) {
  Calibration<S> calibration{};
  c.set(calibration, value);
  return mu::est::validate(calibration);
}

template <typename S>
void expect_ranges_enforced() {
  for (const Case<S>& c : cases<S>()) {
    SCOPED_TRACE(c.name);
    for (const S value : c.refused) {
      EXPECT_EQ(with(c, value), c.error) << value;
    }
    EXPECT_EQ(with(c, c.range.low), CalibrationError::kNone) << c.range.low;
    EXPECT_EQ(with(c, c.range.high), CalibrationError::kNone) << c.range.high;
    // One step outside is refused: the ranges are closed at exactly their bounds.
    const S infinity = std::numeric_limits<S>::infinity();
    const S below = std::nextafter(c.range.low, -infinity);
    const S above = std::nextafter(c.range.high, infinity);
    EXPECT_EQ(with(c, below), c.error) << below;
    EXPECT_EQ(with(c, above), c.error) << above;
  }
}

TEST(calibration, ImplausibleValuesAreRefusedAndBoundariesAccepted) {
  expect_ranges_enforced<double>();
  expect_ranges_enforced<float>();
}

TEST(calibration, DefaultIsPlausible) {
  EXPECT_EQ(mu::est::validate(Calibration<double>{}), CalibrationError::kNone);
  EXPECT_EQ(mu::est::validate(Calibration<float>{}), CalibrationError::kNone);
}

TEST(calibration, CarFilesArePlausible) {
  for (const char* file : {"c_class_default.json", "rwd_saloon.json", "suv.json"}) {
    SCOPED_TRACE(file);
    const std::string path = std::string(MU_CALIBRATION_DIR) + "/" + file;
    Calibration<float> as_float;
    Calibration<double> as_double;
    mu::hal::CalibrationLoadError error;
    EXPECT_TRUE(mu::hal::load_calibration(path, as_float, error)) << error.message;
    EXPECT_TRUE(mu::hal::load_calibration(path, as_double, error)) << error.message;
  }
}

}  // namespace
