#include "plant/cars.hpp"

#include "plant/tyre_sets.hpp"

namespace mu::sim {

namespace {

constexpr Car kCars[] = {Car::kCClass, Car::kRwdSaloon, Car::kSuv};

// Each car's ECU calibration (firmware/calibration/<name>.json) takes, as c_class_default.json does for the
// C-class (vehicle_params.hpp), the weighed and measured values equal to the plant (mass, axle positions,
// rolling radius, steering ratio, drag area, rolling resistance) and the uncertain ones a plausible bit off,
// as noted per car below ("ECU ..."); the tyre set and every tuning value stay the C-class's.

// A light rear-wheel-drive saloon: a compact front-engined saloon of 1980s layout (2.57 m wheelbase,
// 1.42 m tracks, 14-inch wheels), 1250 kg with the driver, 51 % of it on the front axle.
//   * yaw_inertia 1800 kg m^2: 0.87 m a b, a dynamic index typical of a saloon with its engine behind the
//     front axle; the ECU calibration takes 1700 (the sprung body only, as the C-class does).
//   * cg_height 0.52 m (ECU 0.50): a saloon body over a low-set drivetrain.
//   * track_front 1.42 m / track_rear 1.43 m (ECU 1.41 / 1.42, the brochure's).
//   * roll gradient 5.0 deg/g and pitch gradient 1.6 deg/g, softer than the C-class as older saloons are;
//     modes at 1.5 and 1.7 Hz with damping ratios 0.4 and 0.5 (same formulas as vehicle_params.hpp).
//   * roll_stiffness_front_share 0.68 (ECU 0.5): with equal tyres on a near-50/50 car the static balance
//     is about neutral, so the limit understeer comes from a stiff front bar, as production RWD saloons
//     are set up (at 0.55 the saloon spun out of the ISO 3888-2 lane change at 70 km/h).
//   * rolling radius 0.32 m: a 185/80R14 is 0.326 m unloaded (0.1778 m rim + 0.148 m sidewall); a radial
//     tyre rolls about 2 % below it.
//   * wheel inertias 0.8 front / 1.0 rear kg m^2 (ECU 0.8): a 14-inch steel wheel with its tyre; a driven
//     rear wheel also turns its half-shaft and its share of the differential.
//   * relaxation lengths 0.15 / 0.40 m: the C-class values, sigma_y longer for the 80-series sidewall.
//   * brakes 66 % front: the front axle's load share at 0.8 g (0.51 + 0.8 h / L = 0.67), slightly under it
//     so that the rear axle still brakes its part on a low-mu road.
//   * Cd 0.38 on 1.9 m^2; steering ratio 18; 85 kW and 2500 Nm at the wheels in first gear.
//   * traction control (vehicle_params.hpp): the rear axle carries only 49 % of the car, so without it
//     the 0.5 m/s^2 throttle pulses on ice spin the rear wheels and then the car.
PlantVehicleParams rwd_saloon() {
  PlantVehicleParams p;
  p.mass = 1250.0;
  p.yaw_inertia = 1800.0;
  p.cg_to_front_axle = 1.26;
  p.cg_to_rear_axle = 1.31;
  p.track_front = 1.42;
  p.track_rear = 1.43;
  p.cg_height = 0.52;
  p.roll_inertia = 800.0;
  p.roll_stiffness = 80000.0;
  p.roll_damping = 6100.0;
  p.roll_stiffness_front_share = 0.68;
  p.pitch_inertia = 2000.0;
  p.pitch_stiffness = 235000.0;
  p.pitch_damping = 21400.0;
  p.rolling_radius = 0.32;
  p.wheel_inertia_front = 0.8;
  p.wheel_inertia_rear = 1.0;
  p.relaxation_length_x = 0.15;
  p.relaxation_length_y = 0.40;
  p.rolling_resistance = 0.012;
  p.low_speed_damping = 6000.0;  // slip stiffnesses close to the 205/60R15's at the static load
  p.tyre = pac2002_185_80r14();
  p.drag_area = 0.72;
  p.steering_ratio = 18.0;
  p.drive_layout = DriveLayout::kRearWheelDrive;
  p.max_drive_torque = 2500.0;
  p.max_drive_power = 85000.0;
  p.brake_front_share = 0.66;
  p.max_brake_torque = 2500.0;
  p.traction_control.enabled = true;
  return p;
}

// A heavy all-wheel-drive SUV: a large body-on-frame class SUV (2.90 m wheelbase, 1.63 m tracks,
// 18-inch wheels, the class the 265/70R18 set was published for), 2350 kg with the driver, 53 % front.
//   * yaw_inertia 4400 kg m^2: 0.89 m a b (ECU 4100, the sprung body only).
//   * cg_height 0.70 m (ECU 0.66): a tall body on a frame; roof load and passengers move it most of all
//     the cars, so the ECU's value is the furthest off.
//   * track_front 1.63 m / track_rear 1.64 m (ECU 1.62 / 1.62).
//   * roll gradient 6.5 deg/g and pitch gradient 2.0 deg/g; modes at 1.3 and 1.5 Hz with damping ratios
//     0.4 and 0.5.
//   * roll_stiffness_front_share 0.60 (ECU 0.5): a stiff front bar keeps a high-CG car understeering.
//   * rolling radius 0.405 m: a 265/70R18 is 0.414 m unloaded (0.2286 m rim + 0.1855 m sidewall).
//   * wheel inertias 2.6 kg m^2 (ECU 2.3): an 18-inch wheel with its 30 kg tyre; every wheel is driven and
//     also turns its half-shaft and its share of a differential.
//   * relaxation lengths 0.20 / 0.50 m: the C-class values grown with the larger, taller tyre; low-speed
//     damping doubled with the slip stiffnesses at the static load (about twice the 205/60R15's).
//   * permanent all-wheel drive, 40 % front; brakes 72 % front, the front axle's load share at 0.8 g
//     (0.53 + 0.8 h / L = 0.72), as the high CG moves more load forward.
//   * Cd 0.38 on 2.9 m^2; steering ratio 17; 200 kW and 5000 Nm at the wheels in first gear; traction
//     control, as the open differentials otherwise spin an unloaded inside wheel at the cornering limit.
PlantVehicleParams suv() {
  PlantVehicleParams p;
  p.mass = 2350.0;
  p.yaw_inertia = 4400.0;
  p.cg_to_front_axle = 1.36;
  p.cg_to_rear_axle = 1.54;
  p.track_front = 1.63;
  p.track_rear = 1.64;
  p.cg_height = 0.70;
  p.roll_inertia = 2050.0;
  p.roll_stiffness = 158000.0;
  p.roll_damping = 13600.0;
  p.roll_stiffness_front_share = 0.60;
  p.pitch_inertia = 5400.0;
  p.pitch_stiffness = 478000.0;
  p.pitch_damping = 50000.0;
  p.rolling_radius = 0.405;
  p.wheel_inertia_front = 2.6;
  p.wheel_inertia_rear = 2.6;
  p.relaxation_length_x = 0.20;
  p.relaxation_length_y = 0.50;
  p.rolling_resistance = 0.013;
  p.low_speed_damping = 12000.0;
  p.tyre = pac2002_265_70r18();
  p.drag_area = 1.10;
  p.steering_ratio = 17.0;
  p.drive_layout = DriveLayout::kAllWheelDrive;
  p.awd_front_share = 0.4;
  p.max_drive_torque = 5000.0;
  p.max_drive_power = 200000.0;
  p.brake_front_share = 0.72;
  p.max_brake_torque = 5000.0;
  p.traction_control.enabled = true;
  return p;
}

}  // namespace

bool car_from_name(const std::string& name, Car& out) {
  for (const Car car : kCars) {
    if (name == car_name(car)) {
      out = car;
      return true;
    }
  }
  return false;
}

const char* car_name(Car car) {
  switch (car) {
    case Car::kCClass:
      return "c_class";
    case Car::kRwdSaloon:
      return "rwd_saloon";
    case Car::kSuv:
      break;
  }
  return "suv";
}

PlantVehicleParams car_params(Car car) {
  switch (car) {
    case Car::kCClass:
      return PlantVehicleParams{};
    case Car::kRwdSaloon:
      return rwd_saloon();
    case Car::kSuv:
      break;
  }
  return suv();
}

}  // namespace mu::sim
