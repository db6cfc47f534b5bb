// The cars of cars.hpp and their published tyre sets (tyre_sets.hpp). The tyre checks compare the
// Magic Formula as evaluated with the closed-form properties of the published coefficients at the
// nominal load, computed by hand from the .tir values: the peak D / Fz = PDX1 (|PDY1| for Fy), the slope
// at zero slip BCD = Fz0 PKX1 and |PKY1| Fz0 sin(2 atan(1 / PKY2)).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "estimator/magic_formula.hpp"
#include "plant/cars.hpp"
#include "plant/driver.hpp"
#include "plant/plant.hpp"
#include "plant/tyre_sets.hpp"
#include "plant/vehicle_params.hpp"
#include "plant_test_support.hpp"

namespace mu::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct PublishedProperties {
  double nominal_load;         // FNOMIN LFZO [N]
  double peak_mu_x;            // PDX1
  double peak_mu_y;            // |PDY1|
  double slip_stiffness;       // FNOMIN LFZO PKX1 [N]
  double cornering_stiffness;  // |PKY1| FNOMIN LFZO sin(2 atan(1 / PKY2)) [N/rad]
};

// 3800 * 19.733 = 74985.4; 12.536 * 3800 * sin(2 atan(1 / 1.3856)) = 45211.
constexpr PublishedProperties k185_80r14{3800.0, 1.09, 0.94002, 74985.4, 45211.0};
// 4000 * 1.760869565 = 7043.48; 7043.48 * 18.886 = 133023; 19.797 * 7043.48 * sin(2 atan(1 / 1.7999))
// = 118396.
constexpr PublishedProperties k265_70r18{7043.48, 1.1387, 1.0141, 133023.0, 118396.0};

// Largest |F| / Fz of the pure curve over slips of one sign, sampled finely enough for 1e-4.
double pure_peak(const est::MagicFormula2006<double>& tyre, double fz, bool lateral, double sign) {
  double peak = 0.0;
  for (int i = 1; i <= 20000; ++i) {
    const double slip = sign * 1e-4 * i;
    const est::TyreForces<double> f =
        lateral ? tyre.pure_forces_iso(0.0, slip, fz) : tyre.pure_forces_iso(slip, 0.0, fz);
    peak = std::max(peak, std::abs(lateral ? f.fy : f.fx) / fz);
  }
  return peak;
}

// Central difference of the combined forces at zero slip, estimator convention.
est::SlipStiffness<double> measured_stiffness(const est::MagicFormula2006<double>& tyre, double fz) {
  const double h = 1e-6;
  const double kx = (tyre.forces(h, 0.0, fz).fx - tyre.forces(-h, 0.0, fz).fx) / (2.0 * h);
  const double ky = (tyre.forces(0.0, h, fz).fy - tyre.forces(0.0, -h, fz).fy) / (2.0 * h);
  return {kx, ky};
}

void expect_published(const est::Mf2006Coefficients<double>& coefficients, const PublishedProperties& p) {
  const est::MagicFormula2006<double> tyre(coefficients);
  const double fz = p.nominal_load;
  EXPECT_NEAR(tyre.peak_mu_x(fz), p.peak_mu_x, 1e-4);
  EXPECT_NEAR(tyre.peak_mu_y(fz), p.peak_mu_y, 1e-4);
  // The sampled curves reach D; the vertical shift S_V lifts one side and lowers the other by as much.
  const double peak_x = 0.5 * (pure_peak(tyre, fz, false, 1.0) + pure_peak(tyre, fz, false, -1.0));
  const double peak_y = 0.5 * (pure_peak(tyre, fz, true, 1.0) + pure_peak(tyre, fz, true, -1.0));
  EXPECT_NEAR(peak_x, p.peak_mu_x, 1e-3);
  EXPECT_NEAR(peak_y, p.peak_mu_y, 1e-3);
  // The horizontal shifts (a few 1e-3) move zero slip off the curve's centre; its slope changes there by
  // less than 1 %.
  const est::SlipStiffness<double> slope = measured_stiffness(tyre, fz);
  EXPECT_NEAR(slope.longitudinal, p.slip_stiffness, 0.01 * p.slip_stiffness);
  EXPECT_NEAR(slope.cornering, p.cornering_stiffness, 0.01 * p.cornering_stiffness);
  EXPECT_NEAR(tyre.slip_stiffness(fz).longitudinal, p.slip_stiffness, 1.0);
  EXPECT_NEAR(tyre.slip_stiffness(fz).cornering, p.cornering_stiffness, 1.0);
}

TEST(plant, Published185_80R14SetHasItsPeaksAndSlopesAtNominalLoad) {
  expect_published(pac2002_185_80r14(), k185_80r14);
}

TEST(plant, Published265_70R18SetHasItsPeaksAndSlopesAtNominalLoad) {
  expect_published(pac2002_265_70r18(), k265_70r18);
}

double static_front_wheel_load(const PlantVehicleParams& p) {
  return 0.5 * p.mass * kGravity * p.cg_to_rear_axle / p.wheelbase();
}

// At each car's own static front-wheel load: peaks of a dry-road passenger tyre, stiffnesses per unit
// load in the range of passenger and SUV tyres, and combined slip staying close to the friction ellipse.
TEST(plant, EveryCarsTyreIsSaneAtItsStaticLoad) {
  for (const Car car : {Car::kCClass, Car::kRwdSaloon, Car::kSuv}) {
    SCOPED_TRACE(car_name(car));
    const PlantVehicleParams p = car_params(car);
    const est::MagicFormula2006<double> tyre(p.tyre);
    const double fz = static_front_wheel_load(p);
    EXPECT_GT(tyre.peak_mu_x(fz), 0.9);
    EXPECT_LT(tyre.peak_mu_x(fz), 1.3);
    EXPECT_GT(tyre.peak_mu_y(fz), 0.9);
    EXPECT_LT(tyre.peak_mu_y(fz), 1.3);
    const est::SlipStiffness<double> k = tyre.slip_stiffness(fz);
    EXPECT_GT(k.longitudinal / fz, 12.0);
    EXPECT_LT(k.longitudinal / fz, 30.0);
    EXPECT_GT(k.cornering / fz, 10.0);
    EXPECT_LT(k.cornering / fz, 25.0);
    // ABS braking in a bend: the combined forces stay near the ellipse of the pure peaks. The 265/70R18
    // set's weak combined-slip reduction (RBX1 6.0, RBY1 6.2) overshoots it by 18 % here; the others by 4 %.
    const est::TyreForces<double> combined = tyre.forces(-0.12, 4.0 * kPi / 180.0, fz);
    EXPECT_LT(std::hypot(combined.fx / tyre.peak_mu_x(fz), combined.fy / tyre.peak_mu_y(fz)), 1.2 * fz);
    EXPECT_LT(combined.fx, 0.0);
    EXPECT_GT(combined.fy, 0.0);
  }
}

TEST(plant, EveryCarPassesValidationAndKnowsItsName) {
  for (const Car car : {Car::kCClass, Car::kRwdSaloon, Car::kSuv}) {
    SCOPED_TRACE(car_name(car));
    EXPECT_NO_THROW(car_params(car).validate());
    Car parsed = Car::kCClass;
    ASSERT_TRUE(car_from_name(car_name(car), parsed));
    EXPECT_EQ(parsed, car);
  }
  Car parsed = Car::kSuv;
  EXPECT_FALSE(car_from_name("truck", parsed));
  EXPECT_EQ(parsed, Car::kSuv);
}

TEST(plant, CarsHaveTheirLayoutsAndTheCClassIsTheDefault) {
  const PlantVehicleParams c_class = car_params(Car::kCClass);
  const PlantVehicleParams defaults;
  EXPECT_EQ(c_class.mass, defaults.mass);
  EXPECT_EQ(c_class.tyre.pdx1, est::pacejka2006_205_60r15<double>().pdx1);
  EXPECT_EQ(car_params(Car::kRwdSaloon).drive_layout, DriveLayout::kRearWheelDrive);
  const PlantVehicleParams suv = car_params(Car::kSuv);
  EXPECT_EQ(suv.drive_layout, DriveLayout::kAllWheelDrive);
  EXPECT_GE(suv.mass, 2100.0);
  EXPECT_GE(suv.cg_height, 0.65);
}

// Full ABS braking from 20 m/s on mu 0.8: each car decelerates at mu g (its drag adds under 1 %) with every
// wheel held at the target slip, the SUV's high CG and front-biased brakes included.
TEST(plant, EveryCarBrakesAtMuGUnderAbs) {
  constexpr double kMu = 0.8;
  for (const Car car : {Car::kRwdSaloon, Car::kSuv}) {
    SCOPED_TRACE(car_name(car));
    const PlantVehicleParams p = car_params(car);
    Plant plant(p, RoadMap(kMu), RoadMode::kConsistent, test::rolling_straight(20.0));
    ManoeuvreDriver driver(p, std::nullopt, nullptr,
                           {{0.2, INFINITY, LongitudinalAction::kDecelerate, 1.5 * kMu * kGravity}});
    double t_start = -1.0;
    double slip_sum = 0.0;
    int samples = 0;
    const bool reached = test::step_until(
        plant, driver, 30.0, [](const PlantTruth& t) { return test::speed_of(t) < 5.0; },
        [&](const PlantTruth& t) {
          if (t_start < 0.0 && test::speed_of(t) < 18.0) {
            t_start = t.time_s;
          }
          if (t_start >= 0.0) {
            for (const WheelTruth& w : t.wheel) {
              slip_sum -= w.kappa;
            }
            ++samples;
          }
        });
    ASSERT_TRUE(reached);
    const double deceleration = (18.0 - test::speed_of(plant.truth())) / (plant.truth().time_s - t_start);
    EXPECT_NEAR(deceleration, kMu * kGravity, 0.05 * kMu * kGravity);
    EXPECT_NEAR(slip_sum / (4.0 * samples), p.abs.target_slip, 0.01);
  }
}

// Full throttle on ice: the saloon's traction control holds the rear wheels at its target slip and the car
// straight; without it the rear wheels spin up.
TEST(plant, TractionControlHoldsTheDriveSlipOnIce) {
  for (const bool enabled : {true, false}) {
    SCOPED_TRACE(enabled);
    PlantVehicleParams p = car_params(Car::kRwdSaloon);
    p.traction_control.enabled = enabled;
    Plant plant(p, RoadMap(0.1), RoadMode::kConsistent, test::rolling_straight(10.0));
    ManoeuvreDriver driver(p, std::nullopt, nullptr, {{0.2, INFINITY, LongitudinalAction::kAccelerate, 3.0}});
    test::step_until(plant, driver, 3.0, [](const PlantTruth&) { return false; });
    const PlantTruth& t = plant.truth();
    const double rear_slip = 0.5 * (t.wheel[kRearLeft].kappa + t.wheel[kRearRight].kappa);
    if (enabled) {
      EXPECT_NEAR(rear_slip, p.traction_control.target_slip, 0.02);
      EXPECT_LT(std::abs(t.yaw_rate), 0.01);
      EXPECT_NEAR(t.ax, 0.1 * kGravity * p.cg_to_front_axle / p.wheelbase(), 0.3);
    } else {
      EXPECT_GT(rear_slip, 0.5);
    }
  }
}

}  // namespace
}  // namespace mu::sim
