// firmware/calibration/<car>.json for the plant's other cars (host_sim/plant/include/plant/cars.hpp): the
// loader accepts them; what an integrator weighs or measures on the car (mass, axle positions, rolling
// radius, steering ratio, drag area, rolling resistance, and from the tyres' data their nominal load and
// their stiffness per unit peak force against the estimator's set) equals the plant; the values that are hard
// to know (yaw inertia, CG height, tracks, wheel inertia) are a plausible bit off, as for the C-class; and
// nothing the estimator is tuned with, including its tyre set, differs from c_class_default.json.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "calibration_compare.hpp"
#include "estimator/magic_formula.hpp"
#include "hal/calibration_json.hpp"
#include "plant/cars.hpp"

namespace {

using mu::est::Calibration;
using mu::sim::Car;

// Slip and cornering stiffness per unit peak force at the nominal load [1, 1/rad].
struct NormalisedStiffness {
  double slip;
  double cornering;
};
NormalisedStiffness normalised_stiffness(const mu::est::Mf2006Coefficients<double>& coefficients) {
  const mu::est::MagicFormula2006<double> tyre(coefficients);
  const double fz = coefficients.fnomin * coefficients.lfzo;
  const mu::est::SlipStiffness<double> k = tyre.slip_stiffness(fz);
  return {k.longitudinal / (tyre.peak_mu_x(fz) * fz), k.cornering / (tyre.peak_mu_y(fz) * fz)};
}

Calibration<double> load(const std::string& file) {
  Calibration<double> loaded;
  mu::hal::CalibrationLoadError error;
  EXPECT_TRUE(mu::hal::load_calibration(std::string(MU_CALIBRATION_DIR) + "/" + file, loaded, error))
      << file << ": " << error.message;
  return loaded;
}

// Fractional difference of the ECU's value from the plant's.
double offset(double ecu, double plant) { return (ecu - plant) / plant; }

void expect_car_file(const std::string& file, Car car) {
  SCOPED_TRACE(file);
  const Calibration<double> ecu = load(file);
  const mu::sim::PlantVehicleParams plant = mu::sim::car_params(car);
  const auto& v = ecu.vehicle;
  // One value for all four wheels in the ECU; the plant's driven wheels also turn their drivelines.
  const double mean_wheel_inertia = 0.5 * (plant.wheel_inertia_front + plant.wheel_inertia_rear);
  EXPECT_EQ(v.mass, plant.mass);
  EXPECT_EQ(v.cg_to_front_axle, plant.cg_to_front_axle);
  EXPECT_EQ(v.cg_to_rear_axle, plant.cg_to_rear_axle);
  EXPECT_EQ(v.rolling_radius, plant.rolling_radius);
  EXPECT_EQ(v.steering_ratio, plant.steering_ratio);
  EXPECT_EQ(v.rolling_resistance, plant.rolling_resistance);
  EXPECT_EQ(ecu.aero_drag_area, plant.drag_area);
  EXPECT_EQ(ecu.air_density, plant.air_density);
  EXPECT_NEAR(ecu.tyre_nominal_load, plant.tyre.fnomin * plant.tyre.lfzo, 1.0);  // to the newton
  const NormalisedStiffness car_tyre = normalised_stiffness(plant.tyre);
  const NormalisedStiffness set = normalised_stiffness(mu::est::pacejka2006_205_60r15<double>());
  EXPECT_NEAR(ecu.tyre_slip_stiffness_scale, car_tyre.slip / set.slip, 0.001);
  EXPECT_NEAR(ecu.tyre_cornering_stiffness_scale, car_tyre.cornering / set.cornering, 0.001);

  for (const double off : {offset(v.yaw_inertia, plant.yaw_inertia), offset(v.cg_height, plant.cg_height),
                           offset(v.track_front, plant.track_front), offset(v.track_rear, plant.track_rear),
                           offset(v.wheel_inertia, mean_wheel_inertia)}) {
    EXPECT_NE(off, 0.0);
    EXPECT_LT(std::abs(off), 0.15);
  }

  const std::set<std::string> car_fields = {"vehicle.mass",
                                            "vehicle.yaw_inertia",
                                            "vehicle.cg_to_front_axle",
                                            "vehicle.cg_to_rear_axle",
                                            "vehicle.track_front",
                                            "vehicle.track_rear",
                                            "vehicle.cg_height",
                                            "vehicle.rolling_radius",
                                            "vehicle.wheel_inertia",
                                            "vehicle.steering_ratio",
                                            "vehicle.rolling_resistance",
                                            "aero_drag_area",
                                            "tyre_nominal_load",
                                            "tyre_slip_stiffness_scale",
                                            "tyre_cornering_stiffness_scale"};
  const mu::test::FieldComparison comparison = mu::test::compare_calibrations(ecu, Calibration<double>{});
  for (const std::string& field : comparison.differing) {
    EXPECT_TRUE(car_fields.count(field) == 1) << field << " is tuning, not the car: keep the C-class's";
  }
}

TEST(calibration, RwdSaloonFileIsTheSaloonWithTheCClassTuning) {
  expect_car_file("rwd_saloon.json", Car::kRwdSaloon);
}

TEST(calibration, SuvFileIsTheSuvWithTheCClassTuning) { expect_car_file("suv.json", Car::kSuv); }

}  // namespace
