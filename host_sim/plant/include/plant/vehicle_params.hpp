#pragma once
// Parameters of the truth plant: a C-class car as in docs/method.md section 5 (CarSim C-class numbers), with
// the degrees of freedom the estimator does not have (roll and pitch modes, wheel spin, contact-patch
// relaxation, low-speed tyre damping, rolling resistance, drag).
//
// Where a value is uncertain for the estimator too, the plant deliberately takes a different plausible
// value, so that the estimator meets a model error of the size it would meet on a real car rather than its
// own model played back:
//   * cg_height 0.56 m (estimator 0.54): the CG height is the hardest parameter to know on a road car and
//     moves with payload; +2 cm is a driver-and-luggage shift.
//   * yaw_inertia 1650 kg m^2 (estimator 1536.7, CarSim's sprung-mass value): the plant's body also
//     carries the four unsprung corners. A full point-mass allowance (about 35 kg per corner at the wheel
//     positions) would add about 400 kg m^2; the plant takes a moderate +7 %, since the sprung value's own
//     uncertainty is unknown.
//   * track_front 1.56 m / track_rear 1.54 m (estimator 1.55 / 1.55, both RECON).
//   * wheel inertias 1.1 front / 0.9 rear kg m^2 (estimator 0.9): a driven front wheel also turns its
//     half-shaft, joints and its share of the differential.
//   * roll_stiffness_front_share 0.58 (estimator 0.5): a front-heavy front-wheel-drive car usually carries
//     the larger anti-roll bar at the front.
// Values the ECU is calibrated with on a real car stay equal: mass and axle positions (weighed), rolling
// radius (the sensor layer injects rolling-radius errors on purpose), steering ratio.

#include <array>
#include <cstddef>

#include "estimator/magic_formula.hpp"

namespace mu::sim {

inline constexpr double kGravity = 9.80665;  // [m/s^2], standard gravity

enum class DriveLayout { kFrontWheelDrive, kRearWheelDrive, kAllWheelDrive };

// A slip controller per wheel: it limits the brake torque the driver requests so that the braking slip
// stays near the target, as a production ABS holds the wheel near the peak of its friction curve.
struct AbsParams {
  bool enabled = true;
  double target_slip = 0.12;    // braking slip held, (v - omega R) / v [-]
  double min_speed = 1.5;       // [m/s] below it the wheels may lock, as in production systems
  double response_time = 0.02;  // [s] time constant of the slip loop
};

// A drive-slip controller per driven wheel, the mirror of the ABS: it limits the drive torque the driver
// requests so that the driving slip stays near the target, as a production traction control does. Off by
// default: the C-class as first modelled has none, and its front drive on a front-heavy car keeps the drive
// slip low in the library's scenarios; the other cars (cars.hpp) carry one.
struct TractionControlParams {
  bool enabled = false;
  double target_slip = 0.10;    // driving slip held, (omega R - v) / v [-]
  double min_speed = 1.0;       // [m/s] below it the slip is not defined well enough to control
  double response_time = 0.02;  // [s] time constant of the slip loop
};

struct PlantVehicleParams {
  // Body (ISO 8855 axes at the CG).
  double mass = 1412.0;             // [kg] total
  double yaw_inertia = 1650.0;      // [kg m^2]
  double cg_to_front_axle = 1.015;  // a [m]
  double cg_to_rear_axle = 1.895;   // b [m]
  double track_front = 1.56;        // [m]
  double track_rear = 1.54;         // [m]
  double cg_height = 0.56;          // [m]

  // Roll and pitch modes of the body about axes at ground level, so that the whole load transfer passes
  // through the suspension springs and dampers and the wheel loads are a function of the state alone.
  // Roll gradient m g h / (k - m g h) = 4.6 deg/g, pitch gradient 1.5 deg/g; modes at 1.6 and 1.7 Hz.
  double roll_inertia = 1000.0;              // about the ground-level roll axis [kg m^2]
  double roll_stiffness = 105000.0;          // [Nm/rad], both axles
  double roll_damping = 7900.0;              // [Nms/rad], damping ratio about 0.4
  double roll_stiffness_front_share = 0.58;  // share of the roll moment carried by the front axle [-]
  double pitch_inertia = 2500.0;             // about the ground-level pitch axis [kg m^2]
  double pitch_stiffness = 306000.0;         // [Nm/rad]
  double pitch_damping = 27000.0;            // [Nms/rad], damping ratio about 0.5

  // Wheels and tyres.
  double rolling_radius = 0.31;       // effective rolling radius R, also the nominal radius of the truth [m]
  double wheel_inertia_front = 1.1;   // [kg m^2]
  double wheel_inertia_rear = 0.9;    // [kg m^2]
  double relaxation_length_x = 0.15;  // sigma_x [m]
  double relaxation_length_y = 0.35;  // sigma_y [m]
  double rolling_resistance = 0.012;  // coefficient f_r [-]
  // The relaxation model has no damping at standstill (the contact patch is a pure spring there), so a
  // damping force on the slip velocity is faded in below low_speed_fade (as MF-Tyre does at low speed).
  double low_speed_damping = 6000.0;  // [Ns/m], referred to the unscaled Magic Formula tyre
  double low_speed_fade = 2.5;        // [m/s]
  est::Mf2006Coefficients<double> tyre = est::pacejka2006_205_60r15<double>();

  // Aerodynamics: Cd 0.30 on 2.2 m^2 frontal area.
  double air_density = 1.2;  // [kg/m^3]
  double drag_area = 0.66;   // Cd A [m^2]

  // Steering: parallel steer, the same road-wheel angle on both front wheels.
  double steering_ratio = 16.0;       // steering-wheel angle / road-wheel angle [-]
  double max_road_wheel_angle = 0.6;  // [rad]

  // Powertrain and brakes.
  DriveLayout drive_layout = DriveLayout::kFrontWheelDrive;
  double awd_front_share = 0.4;       // front share of the drive torque with all-wheel drive [-]
  double max_drive_torque = 3000.0;   // at the wheels, all driven wheels together [Nm]
  double max_drive_power = 100000.0;  // [W]
  double brake_front_share = 0.7;     // front share of the brake torque [-]
  double max_brake_torque = 3500.0;   // per wheel [Nm]
  AbsParams abs;
  TractionControlParams traction_control;

  double wheelbase() const { return cg_to_front_axle + cg_to_rear_axle; }
  // Translational mass plus the wheels' spin inertia referred to the ground, for acceleration feed-forward.
  double equivalent_mass() const;

  // Throws std::invalid_argument naming the first implausible parameter.
  void validate() const;
};

enum WheelPosition : std::size_t { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };
inline constexpr std::size_t kWheelCount = 4;

constexpr bool is_front(std::size_t wheel) { return wheel == kFrontLeft || wheel == kFrontRight; }
constexpr bool is_left(std::size_t wheel) { return wheel == kFrontLeft || wheel == kRearLeft; }

// Wheel-centre position in body axes: x forward of the CG, y to the left.
double wheel_x(const PlantVehicleParams& params, std::size_t wheel);
double wheel_y(const PlantVehicleParams& params, std::size_t wheel);
double wheel_inertia(const PlantVehicleParams& params, std::size_t wheel);

}  // namespace mu::sim
