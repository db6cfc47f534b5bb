#pragma once
// What goes into the truth plant (the driver's command, the initial state) and what comes out of it
// (the ground truth of one instant). SI units, ISO 8855 axes: x forward, y left, z up, yaw and steer
// positive counter-clockwise. Wheel arrays are FL, FR, RL, RR.

#include <array>
#include <optional>

namespace mu::sim {

// How the tyre forces on a road of friction mu_road are produced (docs/architecture.md 6.6).
enum class RoadMode {
  kConsistent,  // (a) F = (mu_road / mu_MF(Fz)) F_MF: the estimator's equal-ratio assumption holds exactly
  kLmuScaled,   // (b) Magic Formula with LMUX / LMUY scaled: the peak moves, the slip stiffness does not
  kKiencke,     // (c) Burckhardt/Kiencke curve of the nearest typical road, scaled to mu_road
};

struct WheelTruth {
  double mu_peak = 0.0;                // peak friction coefficient of the road under this wheel [-]
  double kappa = 0.0;                  // kinematic slip ratio (omega R - v_cx) / |v_cx|, > 0 driving [-]
  double alpha = 0.0;                  // kinematic slip angle, > 0 produces Fy > 0 [rad]
  double fz = 0.0;                     // [N]
  double fx = 0.0;                     // wheel frame, forward [N]
  double fy = 0.0;                     // wheel frame, to the left [N]
  double omega = 0.0;                  // spin speed, > 0 rolling forward [rad/s]
  double circumferential_speed = 0.0;  // omega * R_nominal, m/s signed
  // Drive torque minus the brake torque acting (signed against the rotation; at rest, the part of the
  // brake's capacity that holds the wheel), positive forward [Nm].
  double net_torque = 0.0;
  // Beyond the interface the sensor layer needs: the slips the contact patch actually carries (they lag
  // the kinematic ones by the relaxation length), the wheel-centre speed along the wheel heading, and the
  // torques the wheel receives after the ABS.
  double kappa_transient = 0.0;  // [-]
  double alpha_transient = 0.0;  // [rad]
  double centre_speed_x = 0.0;   // v_cx [m/s]
  double drive_torque = 0.0;     // [Nm], signed
  double brake_torque = 0.0;     // applied magnitude, after the ABS [Nm]
  bool abs_active = false;       // the ABS is holding this wheel's brake torque below the request
};

struct PlantTruth {
  double time_s = 0.0;
  double x = 0.0, y = 0.0, yaw = 0.0;  // CG position in the ground frame [m], heading [rad]
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0, yaw_acceleration = 0.0;
  // Specific force at the CG in the body's yaw frame, m/s^2. The frame stays level: an IMU that rolls and
  // pitches with the body would also read -g sin(pitch) and g sin(roll).
  double ax = 0.0, ay = 0.0;
  double steering_wheel_angle = 0.0;  // [rad]
  double road_wheel_angle = 0.0;
  std::array<WheelTruth, 4> wheel{};  // FL, FR, RL, RR
  double roll = 0.0;                  // [rad], > 0 right side down
  double pitch = 0.0;                 // [rad], > 0 nose down
  double distance = 0.0;              // travelled along the body x axis (backwards when reversing) [m]
};

struct DriverCommand {
  double steering_wheel_angle = 0.0;     // [rad]
  std::array<double, 4> drive_torque{};  // signed, > 0 drives forward [Nm]
  std::array<double, 4> brake_torque{};  // requested magnitude >= 0, opposes the rotation [Nm]
};

struct PlantInitialState {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  double yaw_rate = 0.0;
  double distance = 0.0;  // start position on the road map [m]
  // Default: each wheel rolls freely at its own wheel-centre speed.
  std::optional<std::array<double, 4>> wheel_omega;
  // true: the contact patches start deflected to the kinematic slips (steady state, no force transient);
  // false: they start undeflected, so the forces build up over the relaxation length.
  bool contact_relaxed = true;
};

}  // namespace mu::sim
