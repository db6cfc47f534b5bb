#pragma once
// The friction filter (method.md 6.1): a UKF over the eight peak coefficients
// x = [mu_x FL FR RL RR, mu_y FL FR RL RR] with random-walk dynamics. The 3-DOF equations (1)-(3) are
// "deformed" with F_x,ij = mu_x,ij Fbar_x,ij and F_y,ij = mu_y,ij Fbar_y,ij, where the normalised forces
// Fbar come from the tyre model at the measured slips and loads. Measurements are a_x, a_y and the yaw
// acceleration, plus, when PT_WheelTorques is present, each wheel's longitudinal force from its spin
// dynamics, F_x = (T - J omega') / R_e, which observes mu_x of that wheel directly.
//
// Observability: a coefficient is informative only while its tyre is used (|Fbar| / Fz large enough).
// The update runs only when at least one state is excited; every state that is not excited is held by
// a zero-innovation pseudo-observation so its variance stays bounded without clipping
// (lessons.md 2.1 #2). A run of gate rejections means the road changed: the covariance is inflated
// back to its initial size (counted, rate-limited by the UKF), so the filter re-converges.

#include <Eigen/Core>
#include <cstdint>

#include "estimator/calibration.hpp"
#include "estimator/fusion.hpp"
#include "estimator/magic_formula.hpp"
#include "estimator/profile.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/types.hpp"
#include "estimator/ukf.hpp"
#include "estimator/vehicle_model.hpp"
#include "estimator/wheel_kinematics.hpp"

namespace mu::est {

// Row layout of the measurement vector.
enum MeasurementRow : int { kRowLongAccel = 0, kRowLatAccel = 1, kRowYawAccel = 2, kRowWheelForce = 3 };
inline constexpr int kFrictionMeasurements = 7;

template <typename Scalar>
struct FrictionMeasurement {
  BodyAcceleration<Scalar> measured{};  // a_x (aerodynamic drag removed), a_y, dr/dt
  bool yaw_accel_valid = false;
  Scalar front_steer_angle = Scalar(0);             // road-wheel angle [rad]
  PerWheel<TyreForces<Scalar>> normalised_force{};  // Fbar per wheel [N]
  PerWheel<Scalar> normal_force{};                  // Fz [N]
  PerWheel<Measured<Scalar>> wheel_long_force{};    // from wheel dynamics, optional [N]
  PerWheel<Scalar> slip_ratio{};                    // kappa, for the excitation test [-]
  PerWheel<Scalar> slip_angle{};                    // alpha, for the excitation test [rad]
  PerWheel<bool> slips_usable{};                    // slip ratio and slip angle both valid
};

template <typename Scalar>
struct FrictionStepResult {
  bool updated = false;     // the measurement update was applied
  bool gated = false;       // it was rejected by the innovation gate
  bool reinflated = false;  // sustained rejection: covariance inflated to re-converge
  Scalar nis = Scalar(0);
  PerWheel<bool> excited_x{};
  PerWheel<bool> excited_y{};
  UkfStatus status;
};

template <typename Scalar>
class FrictionFilter {
 public:
  using Filter = Ukf<Scalar, kFrictionStates, kFrictionMeasurements>;
  using MeasurementVector = typename Filter::MeasurementVector;
  using MeasurementMatrix = typename Filter::MeasurementMatrix;
  using Mask = typename Filter::MeasurementMask;

  explicit FrictionFilter(const Calibration<Scalar>& calibration)
      : vehicle_(calibration.vehicle),
        tuning_(calibration.filter),
        excitation_(calibration.excitation),
        nominal_dt_(calibration.nominal_dt) {
    filter_.configure(filter_config());
    reset();
  }

  // Back to the prior: every coefficient at initial_mu, nothing informed.
  void reset() {
    filter_.initialise(FrictionState<Scalar>::Constant(tuning_.initial_mu),
                       FrictionCovariance<Scalar>::Identity() * tuning_.initial_variance);
    informed_x_.fill(false);
    informed_y_.fill(false);
    informed_time_ = Scalar(0);
  }

  FrictionStepResult<Scalar> step(const FrictionMeasurement<Scalar>& m, Scalar dt) {
    FrictionStepResult<Scalar> result;
    filter_.predict_random_walk(process_noise(dt));
    result.status.merge(filter_.status());
    mark_excitation(m, result);
    if (any_excited(result)) {
      update(m, result);
      informed_time_ += dt;
    }
    hold_unexcited(result);
    return result;
  }

  const FrictionState<Scalar>& state() const { return filter_.state(); }
  const FrictionCovariance<Scalar>& covariance() const { return filter_.covariance(); }
  const UkfCounters& counters() const { return filter_.counters(); }
  const Filter& ukf() const { return filter_; }  // innovation, S and NIS of the last update
  std::uint32_t reinflations() const { return reinflations_; }
  bool informed(std::size_t wheel) const { return informed_x_[wheel] || informed_y_[wheel]; }
  bool any_informed() const {
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      if (informed(wheel)) {
        return true;
      }
    }
    return false;
  }
  Scalar informed_time() const { return informed_time_; }

  // The measurement model h(x) for one sigma point, public so tests can build consistent data with it.
  static MeasurementVector predict(const VehicleParams<Scalar>& vehicle, const FrictionState<Scalar>& x,
                                   const FrictionMeasurement<Scalar>& m) {
    return predict(WheelForceMap<Scalar>(vehicle, m.front_steer_angle), x, m);
  }

  // The same with the step's force-to-body map built once (it holds the steering rotations).
  static MeasurementVector predict(const WheelForceMap<Scalar>& forces_to_body,
                                   const FrictionState<Scalar>& x, const FrictionMeasurement<Scalar>& m) {
    PerWheel<Scalar> force_x{};
    PerWheel<Scalar> force_y{};
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      force_x[wheel] = x(mu_x_index(wheel)) * m.normalised_force[wheel].fx;
      force_y[wheel] = x(mu_y_index(wheel)) * m.normalised_force[wheel].fy;
    }
    const BodyAcceleration<Scalar> body = forces_to_body.apply(force_x, force_y);
    MeasurementVector z;
    z(kRowLongAccel) = body.longitudinal;
    z(kRowLatAccel) = body.lateral;
    z(kRowYawAccel) = body.yaw;
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      z(kRowWheelForce + static_cast<int>(wheel)) = force_x[wheel];
    }
    return z;
  }

 private:
  typename Filter::Config filter_config() const {
    typename Filter::Config config;
    config.alpha = tuning_.ukf_alpha;
    config.beta = tuning_.ukf_beta;
    config.kappa = tuning_.ukf_kappa;
    config.state_min.setConstant(tuning_.state_min);
    config.state_max.setConstant(tuning_.state_max);
    config.variance_min.setConstant(tuning_.variance_min);
    config.variance_max.setConstant(tuning_.variance_max);
    config.reset_min_interval_steps = tuning_.reset_min_interval_steps;
    return config;
  }

  FrictionCovariance<Scalar> process_noise(Scalar dt) const {
    // Q is specified per nominal step; a longer step accumulates proportionally more drift.
    const Scalar steps = math::clamp(dt / nominal_dt_, Scalar(0), Scalar(10));
    return FrictionCovariance<Scalar>::Identity() * (tuning_.process_noise * steps);
  }

  void mark_excitation(const FrictionMeasurement<Scalar>& m, FrictionStepResult<Scalar>& result) const {
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const Scalar load = m.normal_force[wheel];
      const Scalar threshold = excitation_.min_utilisation * load;
      result.excited_x[wheel] = load > Scalar(0) && math::abs(m.normalised_force[wheel].fx) >= threshold &&
                                math::abs(m.slip_ratio[wheel]) >= excitation_.min_slip_ratio;
      result.excited_y[wheel] = load > Scalar(0) && math::abs(m.normalised_force[wheel].fy) >= threshold &&
                                math::abs(m.slip_angle[wheel]) >= excitation_.min_slip_angle;
    }
  }

  static bool any(const PerWheel<bool>& flags) { return flags[0] || flags[1] || flags[2] || flags[3]; }

  static bool any_excited(const FrictionStepResult<Scalar>& result) {
    return any(result.excited_x) || any(result.excited_y);
  }

  void update(const FrictionMeasurement<Scalar>& m, FrictionStepResult<Scalar>& result) {
    MU_PROFILE_SCOPE(kFrictionUpdate);
    MeasurementVector z = MeasurementVector::Zero();
    Mask active = Mask::Zero();
    z(kRowLongAccel) = m.measured.longitudinal;
    z(kRowLatAccel) = m.measured.lateral;
    z(kRowYawAccel) = m.yaw_accel_valid ? m.measured.yaw : Scalar(0);
    // A row takes part only when an excited state drives it: with every longitudinal coefficient held,
    // the a_x residual is model error (a v_x bias, drag, grade), not information, and would only trip
    // the gate. The yaw row is informed by either direction.
    const bool any_x = any(result.excited_x);
    const bool any_y = any(result.excited_y);
    active(kRowLongAccel) = any_x;
    active(kRowLatAccel) = any_y;
    active(kRowYawAccel) = m.yaw_accel_valid && (any_x || any_y);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const int row = kRowWheelForce + static_cast<int>(wheel);
      active(row) = m.wheel_long_force[wheel].valid;
      z(row) = active(row) ? m.wheel_long_force[wheel].value : Scalar(0);
    }
    // A state that is not excited enters h as the constant it is now, so h does not depend on it: its
    // rows of Pxz and of the gain are exactly zero and the update cannot move it through correlations
    // (a Schmidt "consider" update, PX4-ECL #259: inhibited states keep their rows untouched).
    const FrictionState<Scalar> held = filter_.state();
    PerWheel<bool> frozen_x{};
    PerWheel<bool> frozen_y{};
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      frozen_x[wheel] = !result.excited_x[wheel];
      frozen_y[wheel] = !result.excited_y[wheel];
    }
    const WheelForceMap<Scalar> forces_to_body(vehicle_, m.front_steer_angle);
    const auto h = [&](const FrictionState<Scalar>& sigma_point) {
      FrictionState<Scalar> x = sigma_point;
      for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
        if (frozen_x[wheel]) {
          x(mu_x_index(wheel)) = held(mu_x_index(wheel));
        }
        if (frozen_y[wheel]) {
          x(mu_y_index(wheel)) = held(mu_y_index(wheel));
        }
      }
      return predict(forces_to_body, x, m);
    };
    const UkfUpdateResult<Scalar> outcome = filter_.update(z, h, measurement_noise(), Gate::kApply, active);
    result.status.merge(outcome.status);
    result.updated = outcome.applied;
    result.nis = outcome.nis;
    result.gated = outcome.status.has(UkfFlag::kGateRejected);
    if (outcome.status.has(UkfFlag::kSustainedRejection)) {
      reinflate();
      result.reinflated = true;
    }
    if (result.updated) {
      for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
        informed_x_[wheel] = informed_x_[wheel] || result.excited_x[wheel];
        informed_y_[wheel] = informed_y_[wheel] || result.excited_y[wheel];
      }
    }
  }

  MeasurementMatrix measurement_noise() const {
    MeasurementMatrix R = MeasurementMatrix::Zero();
    const Scalar accel = tuning_.accel_noise * tuning_.accel_noise;
    R(kRowLongAccel, kRowLongAccel) = accel;
    R(kRowLatAccel, kRowLatAccel) = accel;
    R(kRowYawAccel, kRowYawAccel) = tuning_.yaw_accel_noise * tuning_.yaw_accel_noise;
    for (int wheel = 0; wheel < static_cast<int>(kNumWheels); ++wheel) {
      R(kRowWheelForce + wheel, kRowWheelForce + wheel) =
          tuning_.wheel_force_noise * tuning_.wheel_force_noise;
    }
    return R;
  }

  // The road changed under a converged filter: give the coefficients their prior uncertainty back
  // (keeping their values) so the next measurements can move them.
  void reinflate() {
    // Adding a non-negative diagonal keeps P positive definite; it stops at the variance ceiling.
    FrictionCovariance<Scalar> P = filter_.covariance();
    for (int i = 0; i < kFrictionStates; ++i) {
      P(i, i) += math::clamp(tuning_.variance_max - P(i, i), Scalar(0), tuning_.initial_variance);
    }
    filter_.set_covariance(P);
    ++reinflations_;
  }

  void hold_unexcited(const FrictionStepResult<Scalar>& result) {
    MU_PROFILE_SCOPE(kHold);
    typename Filter::StateMask hold = Filter::StateMask::Constant(false);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      hold(mu_x_index(wheel)) = !result.excited_x[wheel];
      hold(mu_y_index(wheel)) = !result.excited_y[wheel];
    }
    filter_.hold_states(hold, tuning_.unexcited_variance_bound);
  }

  VehicleParams<Scalar> vehicle_;
  FilterTuning<Scalar> tuning_;
  ExcitationTuning<Scalar> excitation_;
  Scalar nominal_dt_;
  Filter filter_;
  PerWheel<bool> informed_x_{};
  PerWheel<bool> informed_y_{};
  Scalar informed_time_ = Scalar(0);
  std::uint32_t reinflations_ = 0;
};

}  // namespace mu::est
