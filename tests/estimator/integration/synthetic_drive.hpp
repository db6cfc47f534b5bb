#pragma once
// Consistent synthetic driving data for the estimator tests: a 3-DOF car whose tyre forces follow the
// equal-ratio assumption exactly, F = mu_true * Fbar_MF(kappa, alpha, Fz) (less rolling resistance on
// F_x, as in the estimator's force model), built from the estimator's
// own tyre and vehicle equations (that is the point: the filter should then recover mu_true). The
// longitudinal slip of every wheel is commanded directly (the wheel speed follows from it), the steer
// angle is an input, and v_x, v_y, r are integrated with 1 ms Euler sub-steps in double.

#include <cmath>

#include "estimator/calibration.hpp"
#include "estimator/input_guard.hpp"
#include "estimator/normalisation.hpp"
#include "estimator/tyre_model.hpp"
#include "estimator/vehicle_model.hpp"
#include "estimator/wheel_kinematics.hpp"

namespace mu::est::testing {

struct DriveCommand {
  double kappa = 0.0;        // longitudinal slip of the front wheels [-]
  double front_steer = 0.0;  // road-wheel angle [rad]
  double rear_share = 1.0;   // rear slip = rear_share * kappa (brake or drive distribution)

  double wheel_kappa(std::size_t wheel) const { return is_front(wheel) ? kappa : rear_share * kappa; }
};

class SyntheticDrive {
 public:
  SyntheticDrive(const Calibration<double>& calibration, double mu_true, double initial_speed)
      : calibration_(calibration), tyre_(calibration), mu_true_(mu_true), vx_(initial_speed) {}

  void set_mu(double mu_true) { mu_true_ = mu_true; }
  // Report PT_WheelTorques too: the torque that gives each wheel its force and spin acceleration.
  void report_wheel_torques(bool on) { report_torques_ = on; }

  // Advances 10 ms and returns what the sensors would report (exact, no noise).
  template <typename Scalar>
  EstimatorInputs<Scalar> step(const DriveCommand& command) {
    for (int i = 0; i < kSubSteps; ++i) {
      sub_step(command, kDt / kSubSteps);
    }
    return inputs<Scalar>(command);
  }

  double vx() const { return vx_; }
  double vy() const { return vy_; }

 private:
  static constexpr double kDt = 0.01;
  static constexpr int kSubSteps = 10;

  void sub_step(const DriveCommand& command, double dt) {
    const VehicleParams<double>& p = calibration_.vehicle;
    const BodyMotion<double> motion{vx_, vy_, r_};
    PerWheel<double> fx{};
    PerWheel<double> fy{};
    // Loads from the previous specific force (quasi-static, as the estimator assumes).
    const WheelLoads<double> loads = wheel_loads(p, ax_, ay_);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const PlaneVector<double> v = rotate_body_to_wheel(wheel_centre_velocity(p, motion, wheel),
                                                         wheel_steer_angle(command.front_steer, wheel));
      const double alpha = slip_angle(v);
      const TyreForces<double> fbar = normalised_forces(
          tyre_, command.wheel_kappa(wheel), alpha, loads.normal_force[wheel], Normaliser::kMfOwnPeak, 1.0);
      fx[wheel] = mu_true_ * fbar.fx;
      wheel_force_x_[wheel] = fx[wheel];
      wheel_load_[wheel] = loads.normal_force[wheel];
      fy[wheel] = mu_true_ * fbar.fy;
    }
    const BodyAcceleration<double> tyres = body_acceleration(p, fx, fy, command.front_steer);
    const double drag = 0.5 * calibration_.air_density * calibration_.aero_drag_area * vx_ * std::fabs(vx_);
    ax_ = tyres.longitudinal - drag / p.mass;
    ay_ = tyres.lateral;
    yaw_accel_ = tyres.yaw;
    vx_ += (ax_ + vy_ * r_) * dt;
    vy_ += (ay_ - vx_ * r_) * dt;
    r_ += yaw_accel_ * dt;
  }

  template <typename Scalar>
  EstimatorInputs<Scalar> inputs(const DriveCommand& command) {
    const VehicleParams<double>& p = calibration_.vehicle;
    const BodyMotion<double> motion{vx_, vy_, r_};
    EstimatorInputs<Scalar> in;
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const PlaneVector<double> v = rotate_body_to_wheel(wheel_centre_velocity(p, motion, wheel),
                                                         wheel_steer_angle(command.front_steer, wheel));
      const double speed = v.x * (1.0 + command.wheel_kappa(wheel));
      in.wheel_speed[wheel] = {static_cast<Scalar>(speed), true};
      // T = F_x R + M_r + J omega' (spin equation, rolling resistance moment M_r = f_r Fz R), omega'
      // from this and the previous sample.
      const double spin_accel =
          has_previous_speed_ ? (speed - previous_speed_[wheel]) / (kDt * p.rolling_radius) : 0.0;
      previous_speed_[wheel] = speed;
      if (report_torques_) {
        in.wheel_torque[wheel] = {
            static_cast<Scalar>((wheel_force_x_[wheel] + p.rolling_resistance * wheel_load_[wheel]) *
                                    p.rolling_radius +
                                p.wheel_inertia * spin_accel),
            true};
      }
    }
    has_previous_speed_ = true;
    in.long_accel = {static_cast<Scalar>(ax_), true};
    in.lat_accel = {static_cast<Scalar>(ay_), true};
    in.yaw_rate = {static_cast<Scalar>(r_), true};
    in.steering_wheel_angle = {static_cast<Scalar>(command.front_steer * p.steering_ratio), true};
    in.dt = static_cast<Scalar>(kDt);
    return in;
  }

  Calibration<double> calibration_;
  SelectedTyre<double> tyre_;
  double mu_true_;
  double vx_;
  double vy_ = 0.0;
  double r_ = 0.0;
  double ax_ = 0.0;
  double ay_ = 0.0;
  double yaw_accel_ = 0.0;
  PerWheel<double> wheel_force_x_{};
  PerWheel<double> wheel_load_{};
  PerWheel<double> previous_speed_{};
  bool has_previous_speed_ = false;
  bool report_torques_ = false;
};

}  // namespace mu::est::testing
