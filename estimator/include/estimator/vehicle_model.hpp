#pragma once
// Rigid-body plane model of the car (docs/method.md section 5): vehicle parameters, the 3-DOF force balance
// (1)-(3) that the UKF uses as its measurement function, the quasi-static wheel loads (4), and the
// linear single-track steady state that the lateral-velocity pre-estimate leaks toward.
//
// Everything here is a pure function of its arguments: no state, no validation of finiteness (the
// callers own input validation), no divisions by run-time quantities other than parameters.

#include <cstddef>

#include "estimator/scalar_math.hpp"
#include "estimator/types.hpp"

namespace mu::est {

// Defaults: the CarSim "C-class" numbers that public code around the paper uses (docs/method.md section 5),
// plus assumptions marked RECON. They are placeholders until the real car is measured.
template <typename Scalar>
struct VehicleParams {
  // Total mass [kg]. Public code quotes 1270 kg sprung; the rigid-body balance needs the total (~1412 kg).
  Scalar mass = math::lit<Scalar>(1412.0L);
  Scalar yaw_inertia = math::lit<Scalar>(1536.7L);      // I_z [kg m^2]
  Scalar cg_to_front_axle = math::lit<Scalar>(1.015L);  // a [m]
  Scalar cg_to_rear_axle = math::lit<Scalar>(1.895L);   // b [m]
  Scalar track_front = math::lit<Scalar>(1.55L);        // t_f [m], RECON
  Scalar track_rear = math::lit<Scalar>(1.55L);         // t_r [m], RECON
  Scalar cg_height = math::lit<Scalar>(0.54L);          // h [m]
  // Effective rolling radius R_e [m], RECON (docs/method.md gives 0.31-0.325). The ESC already sends
  // circumferential speeds (omega x its own nominal radius); conditioning rescales them by R_e / R_esc.
  Scalar rolling_radius = math::lit<Scalar>(0.31L);
  Scalar wheel_inertia = math::lit<Scalar>(0.9L);    // spin inertia of one wheel [kg m^2], RECON
  Scalar steering_ratio = math::lit<Scalar>(16.0L);  // steering-wheel angle / road-wheel angle [-], RECON
  // Rolling resistance coefficient f_r [-]: the force f_r Fz that each rolling tyre takes against the
  // direction of travel (0.008-0.015 for passenger car tyres on asphalt).
  Scalar rolling_resistance = math::lit<Scalar>(0.012L);
  // Floor for a computed wheel load [N]: a lifted wheel keeps a positive load, so nothing downstream
  // divides by zero or normalises by a negative load.
  Scalar min_wheel_load = math::lit<Scalar>(50.0L);
  // Lateral load transfer: false splits the roll moment between the axles by static load (b/L front),
  // which is exactly equation (4); true uses roll_stiffness_front_share = k_phi_f / (k_phi_f + k_phi_r).
  bool use_roll_stiffness_split = false;
  Scalar roll_stiffness_front_share = math::lit<Scalar>(0.5L);
  // Speed floor of slip denominators [m/s] (docs/method.md section 5: v_min ~ 1 m/s).
  Scalar slip_speed_floor = math::lit<Scalar>(1.0L);
  // Low-speed mode hysteresis on |v_x| [m/s]: slips are meaningless near standstill (docs/background.md 8.2).
  Scalar low_speed_enter_below = math::lit<Scalar>(1.5L);
  Scalar low_speed_exit_above = math::lit<Scalar>(2.5L);
};

template <typename Scalar>
struct PlaneVector {
  Scalar x = Scalar(0);
  Scalar y = Scalar(0);
};

template <typename Scalar>
Scalar wheelbase(const VehicleParams<Scalar>& params) {
  return params.cg_to_front_axle + params.cg_to_rear_axle;
}

template <typename Scalar>
Scalar road_wheel_angle(const VehicleParams<Scalar>& params, Scalar steering_wheel_angle) {
  return steering_wheel_angle / params.steering_ratio;
}

// Wheel contact point relative to the CG in body axes (x forward, y left).
template <typename Scalar>
PlaneVector<Scalar> wheel_position(const VehicleParams<Scalar>& params, std::size_t wheel) {
  const Scalar half = math::lit<Scalar>(0.5L);
  const Scalar half_track = is_front(wheel) ? half * params.track_front : half * params.track_rear;
  PlaneVector<Scalar> position;
  position.x = is_front(wheel) ? params.cg_to_front_axle : -params.cg_to_rear_axle;
  position.y = is_left(wheel) ? half_track : -half_track;
  return position;
}

// Only the front wheels steer, both by the same road-wheel angle (docs/method.md section 5).
template <typename Scalar>
Scalar wheel_steer_angle(Scalar front_steer_angle, std::size_t wheel) {
  return is_front(wheel) ? front_steer_angle : Scalar(0);
}

// Body specific force and yaw acceleration, the right-hand sides of (1)-(3) divided by m and I_z.
// Because the IMU measures a_x = dv_x/dt - v_y r and a_y = dv_y/dt + v_x r, these compare directly
// with the accelerometer readings.
template <typename Scalar>
struct BodyAcceleration {
  Scalar longitudinal = Scalar(0);  // a_x [m/s^2]
  Scalar lateral = Scalar(0);       // a_y [m/s^2]
  Scalar yaw = Scalar(0);           // dr/dt [rad/s^2]
};

// Tyre forces are in each wheel's own frame (Fx along the wheel heading, Fy to its left) [N].
// Summing M_z = x F_Y - y F_X over the four contact points reproduces (3) term by term.
//
// The map is linear in the forces and depends on the steering angle only through the wheel rotations. The
// UKF evaluates it at every sigma point of a step with the same angle, so the rotations (a sine and a
// cosine per wheel) are computed once, when the map is built, not at each of the 17 points.
template <typename Scalar>
class WheelForceMap {
 public:
  WheelForceMap(const VehicleParams<Scalar>& params, Scalar front_steer_angle)
      : mass_(params.mass), yaw_inertia_(params.yaw_inertia) {
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const Scalar steer = wheel_steer_angle(front_steer_angle, wheel);
      cos_steer_[wheel] = math::cos(steer);
      sin_steer_[wheel] = math::sin(steer);
      position_[wheel] = wheel_position(params, wheel);
    }
  }

  BodyAcceleration<Scalar> apply(const PerWheel<Scalar>& wheel_force_x,
                                 const PerWheel<Scalar>& wheel_force_y) const {
    Scalar force_x = Scalar(0);
    Scalar force_y = Scalar(0);
    Scalar yaw_moment = Scalar(0);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      // The wheel frame rotated by the wheel's steering angle into body axes.
      const Scalar c = cos_steer_[wheel];
      const Scalar s = sin_steer_[wheel];
      const Scalar body_x = wheel_force_x[wheel] * c - wheel_force_y[wheel] * s;
      const Scalar body_y = wheel_force_x[wheel] * s + wheel_force_y[wheel] * c;
      force_x += body_x;
      force_y += body_y;
      yaw_moment += position_[wheel].x * body_y - position_[wheel].y * body_x;
    }
    BodyAcceleration<Scalar> acceleration;
    acceleration.longitudinal = force_x / mass_;
    acceleration.lateral = force_y / mass_;
    acceleration.yaw = yaw_moment / yaw_inertia_;
    return acceleration;
  }

 private:
  Scalar mass_;
  Scalar yaw_inertia_;
  PerWheel<Scalar> cos_steer_{};
  PerWheel<Scalar> sin_steer_{};
  PerWheel<PlaneVector<Scalar>> position_{};
};

template <typename Scalar>
BodyAcceleration<Scalar> body_acceleration(const VehicleParams<Scalar>& params,
                                           const PerWheel<Scalar>& wheel_force_x,
                                           const PerWheel<Scalar>& wheel_force_y, Scalar front_steer_angle) {
  return WheelForceMap<Scalar>(params, front_steer_angle).apply(wheel_force_x, wheel_force_y);
}

template <typename Scalar>
Scalar lateral_transfer_front_share(const VehicleParams<Scalar>& params) {
  return params.use_roll_stiffness_split ? params.roll_stiffness_front_share
                                         : params.cg_to_rear_axle / wheelbase(params);
}

template <typename Scalar>
struct WheelLoads {
  PerWheel<Scalar> normal_force{};  // F_z [N]
  // At least one wheel hit min_wheel_load: that wheel is (nearly) lifted, the loads then sum to more
  // than m g and the rigid-body transfer no longer describes the car.
  bool wheel_lifted = false;
};

// Quasi-static loads (4) from the measured specific force [m/s^2]. The roll moment m a_y h is shared
// between the axles by lateral_transfer_front_share; with the default b/L share this is (4) exactly.
template <typename Scalar>
WheelLoads<Scalar> wheel_loads(const VehicleParams<Scalar>& params, Scalar long_accel, Scalar lat_accel) {
  const Scalar length = wheelbase(params);
  const Scalar weight = params.mass * math::gravity<Scalar>();
  const Scalar half = math::lit<Scalar>(0.5L);
  const Scalar static_front = half * weight * params.cg_to_rear_axle / length;
  const Scalar static_rear = half * weight * params.cg_to_front_axle / length;
  const Scalar pitch_transfer = half * params.mass * long_accel * params.cg_height / length;
  const Scalar roll_moment = params.mass * lat_accel * params.cg_height;
  const Scalar front_share = lateral_transfer_front_share(params);
  const Scalar roll_transfer_front = front_share * roll_moment / params.track_front;
  const Scalar roll_transfer_rear = (Scalar(1) - front_share) * roll_moment / params.track_rear;

  PerWheel<Scalar> unclamped{};
  unclamped[kFrontLeft] = static_front - pitch_transfer - roll_transfer_front;
  unclamped[kFrontRight] = static_front - pitch_transfer + roll_transfer_front;
  unclamped[kRearLeft] = static_rear + pitch_transfer - roll_transfer_rear;
  unclamped[kRearRight] = static_rear + pitch_transfer + roll_transfer_rear;

  WheelLoads<Scalar> loads;
  for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
    loads.wheel_lifted = loads.wheel_lifted || unclamped[wheel] < params.min_wheel_load;
    loads.normal_force[wheel] = math::max(unclamped[wheel], params.min_wheel_load);
  }
  return loads;
}

// Lateral velocity of the CG [m/s] that the linear single-track model predicts in steady cornering,
// from measured yaw rate [rad/s], lateral specific force [m/s^2] and the rear axle's cornering
// stiffness [N/rad] (the estimator takes it from the calibrated tyre set at the static rear loads).
// Steady state (dr/dt = 0) puts the
// rear axle force at m a_y a / L; the rear slip angle -(v_y - b r)/|v_x| then gives v_y. It needs only
// the rear axle in its linear range and no steer angle, so it stays usable when the front axle
// saturates on a low-mu road; |v_x| keeps it right in reverse, where the tyre force still opposes the
// lateral sliding.
template <typename Scalar>
Scalar steady_state_lateral_velocity(const VehicleParams<Scalar>& params, Scalar long_velocity,
                                     Scalar yaw_rate, Scalar lat_accel, Scalar rear_cornering_stiffness) {
  const Scalar rear_axle_force = params.mass * lat_accel * params.cg_to_front_axle / wheelbase(params);
  const Scalar rear_slip_angle = rear_axle_force / rear_cornering_stiffness;
  return params.cg_to_rear_axle * yaw_rate - math::abs(long_velocity) * rear_slip_angle;
}

}  // namespace mu::est
