#pragma once
// The friction filter (docs/method.md 6.1): a UKF over the eight peak coefficients
// x = [mu_x FL FR RL RR, mu_y FL FR RL RR] with random-walk dynamics, augmented with the errors
// dv_x, dv_y of the pre-estimated body velocities. The 3-DOF equations (1)-(3) are "deformed" with
// F_x,ij = mu_x,ij Fbar_x,ij and F_y,ij = mu_y,ij Fbar_y,ij, where the normalised forces Fbar come from
// the tyre model at the measured slips and loads. Measurements are a_x, a_y and the yaw acceleration,
// plus, when PT_WheelTorques is present, each wheel's longitudinal force from its spin dynamics,
// F_x = (T - J omega') / R_e, which observes mu_x of that wheel directly.
//
// Why the velocity errors are states. In the linear tyre range F ~ mu C kappa, so a v_x error dv moves
// every slip by about -dv / v and the inferred mu by dv / (kappa v): at 1 % slip and 28 m/s, 0.03 m/s
// of v_x error is 10 % of mu. The pre-estimate cannot be that good (a driven wheel, rolling resistance,
// an unlearned a_x offset), so the filter carries dv_x and dv_y, with Fbar linearised in them through
// the slips (FrictionMeasurement::force_per_long_velocity, ...). Where the data separate them (front
// and rear axles at different slip per unit force, or different slip angles per unit force) the filter
// learns both; where they do not (equal slip on every wheel), the coefficient variance stays large and
// the status says so. The errors stay in the filter as nuisance states; they are not fed back into the
// pre-estimate, because along an unobservable direction such a feedback loop drifts without bound.
//
// Observability: a coefficient is informative only while its tyre is used (|Fbar| / Fz large enough).
// The update runs only when at least one coefficient is excited; every coefficient that is not
// excited is a Schmidt consider parameter of that update (its uncertainty enters S, its value and
// variance do not move, only its correlations). The coefficients are tied as one road's peak (see
// tied_coefficients), so an unexcited one follows what the excited ones say about the road, with
// its own deviation on top; the variance ceiling bounds what a long drive without excitation
// accumulates. A run of gate rejections means the road changed: the covariance is inflated back to its
// initial size (counted, rate-limited by the UKF), so the filter re-converges.

#include <Eigen/Core>
#include <cstdint>

#include "estimator/calibration.hpp"
#include "estimator/cholesky_guard.hpp"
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
  // dFbar / dv_x and dFbar / dv_y per wheel [N s/m]: how Fbar moves with an error of the pre-estimated
  // body velocities, through the wheel's slip ratio and slip angle.
  PerWheel<TyreForces<Scalar>> force_per_long_velocity{};
  PerWheel<TyreForces<Scalar>> force_per_lat_velocity{};
  PerWheel<Scalar> normal_force{};  // Fz [N]
  // Standard deviation of the pre-estimated v_y this step [m/s]: INS_Vy is far better than the
  // single-track model, and the lateral velocity error can be no larger than its source's error.
  Scalar lat_velocity_sd = Scalar(0);
  // The same for v_x [m/s]; 0 while the pre-estimate does not track the wheels (no bound then).
  Scalar long_velocity_sd = Scalar(0);
  // While a_x alone carries v_x (the wheels slip), the growth of its variance this step [m^2/s^2]: the
  // drift of the v_x error, from what the pre-estimate knows of its a_x offset and noise.
  Scalar long_velocity_variance_growth = Scalar(0);
  // The contact force F_x from the wheel's spin equation, optional [N] (see MuEstimator::wheel_force).
  PerWheel<Measured<Scalar>> wheel_long_force{};
  PerWheel<Scalar> slip_ratio{};  // kappa, for the excitation test [-]
  PerWheel<Scalar> slip_angle{};  // alpha, for the excitation test [rad]
  PerWheel<bool> slips_usable{};  // slip ratio and slip angle both valid
};

template <typename Scalar>
struct FrictionStepResult {
  bool updated = false;     // the measurement update was applied
  bool gated = false;       // it was rejected by the innovation gate
  bool reinflated = false;  // sustained rejection: covariance inflated to re-converge
  Scalar nis = Scalar(0);
  Scalar nis_dof = Scalar(0);  // active measurement rows of the update (its chi-square degrees of freedom)
  PerWheel<bool> excited_x{};
  PerWheel<bool> excited_y{};
  UkfStatus status;
};

// Which coefficients the data of this step can inform: utilisation |Fbar| / Fz and slip above their
// thresholds, or, for a coefficient excited in the previous step, above release_fraction of them
// (hysteresis).
template <typename Scalar>
class ExcitationGate {
 public:
  explicit ExcitationGate(const ExcitationTuning<Scalar>& tuning) : tuning_(tuning) {}

  void mark(const FrictionMeasurement<Scalar>& m, FrictionStepResult<Scalar>& result) {
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const Scalar load = m.normal_force[wheel];
      excited_x_[wheel] =
          load > Scalar(0) && above(excited_x_[wheel], math::abs(m.normalised_force[wheel].fx),
                                    math::abs(m.slip_ratio[wheel]), load, tuning_.min_slip_ratio);
      excited_y_[wheel] =
          load > Scalar(0) && above(excited_y_[wheel], math::abs(m.normalised_force[wheel].fy),
                                    math::abs(m.slip_angle[wheel]), load, tuning_.min_slip_angle);
    }
    result.excited_x = excited_x_;
    result.excited_y = excited_y_;
  }

  // No step ran (standstill, low speed, a reset): nothing stays excited.
  void end() {
    excited_x_.fill(false);
    excited_y_.fill(false);
  }

 private:
  bool above(bool was_excited, Scalar force, Scalar slip, Scalar load, Scalar min_slip) const {
    const Scalar scale = was_excited ? tuning_.release_fraction : Scalar(1);
    return force >= scale * tuning_.min_utilisation * load && slip >= scale * min_slip;
  }

  ExcitationTuning<Scalar> tuning_;
  PerWheel<bool> excited_x_{};
  PerWheel<bool> excited_y_{};
};

template <typename Scalar>
class FrictionFilter {
 public:
  using Filter = Ukf<Scalar, kFilterStates, kFrictionMeasurements>;
  using FilterState = typename Filter::StateVector;
  using MeasurementVector = typename Filter::MeasurementVector;
  using MeasurementMatrix = typename Filter::MeasurementMatrix;
  using Mask = typename Filter::MeasurementMask;

  explicit FrictionFilter(const Calibration<Scalar>& calibration)
      : vehicle_(calibration.vehicle),
        tuning_(calibration.filter),
        excitation_(calibration.excitation),
        nominal_dt_(calibration.nominal_dt) {
    // validate(calibration) guarantees a valid configuration and a positive definite prior.
    static_cast<void>(filter_.configure(filter_config()) && reset());
  }

  // Back to the prior: every coefficient at initial_mu, no velocity error, nothing informed.
  [[nodiscard]] bool reset() {
    FilterState x0 = FilterState::Constant(tuning_.initial_mu);
    x0(kLongVelocityErrorIndex) = Scalar(0);
    x0(kLatVelocityErrorIndex) = Scalar(0);
    informed_x_.fill(false);
    informed_y_.fill(false);
    excitation_.end();
    informed_time_ = Scalar(0);
    unobserved_steps_ = Scalar(0);
    return filter_.initialise(x0, prior_covariance());
  }

  FrictionStepResult<Scalar> step(const FrictionMeasurement<Scalar>& m, Scalar dt) {
    FrictionStepResult<Scalar> result;
    bound_velocity_error(kLongVelocityErrorIndex, m.long_velocity_sd);
    bound_velocity_error(kLatVelocityErrorIndex, m.lat_velocity_sd);
    filter_.predict_random_walk(process_noise(dt, m.long_velocity_variance_growth, unobserved_steps_));
    unobserved_steps_ = Scalar(0);
    result.status.merge(filter_.status());
    excitation_.mark(m, result);
    update(m, result);
    if (any_excited(result)) {
      informed_time_ += dt;
    }
    return result;
  }

  // The caller skips step() (standstill, low speed): whatever was excited is no longer.
  void end_excitation() { excitation_.end(); }

  // `elapsed` seconds passed without usable inputs (a Degraded step: the car moves on a road nobody
  // sees). The next step's prediction adds the coefficients' random walk of that time; the velocity
  // errors are bounded again by that step's pre-estimate.
  void note_unobserved(Scalar elapsed) { unobserved_steps_ += elapsed / nominal_dt_; }

  // The eight peak coefficients and their covariance (the velocity errors are internal).
  FrictionState<Scalar> state() const { return filter_.state().template head<kFrictionStates>(); }
  FrictionCovariance<Scalar> covariance() const {
    return filter_.covariance().template topLeftCorner<kFrictionStates, kFrictionStates>();
  }
  bool informed_x(std::size_t wheel) const { return informed_x_[wheel]; }
  bool informed_y(std::size_t wheel) const { return informed_y_[wheel]; }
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

  // Whether any state, coefficient or velocity error, sits on its box: there the covariance no longer
  // describes the error (the clamp moved the state, not the data).
  bool on_state_box() const {
    const FilterState& x = filter_.state();
    const typename Filter::Config& box = filter_.config();
    return (x.array() <= box.state_min.array()).any() || (x.array() >= box.state_max.array()).any();
  }

  // The measurement model h(x) for one sigma point, public so tests can build consistent data with it.
  static MeasurementVector predict(const VehicleParams<Scalar>& vehicle, const FilterState& x,
                                   const FrictionMeasurement<Scalar>& m) {
    return predict(WheelForceMap<Scalar>(vehicle, m.front_steer_angle), x, m);
  }

  // The same with the step's force-to-body map built once (it holds the steering rotations).
  static MeasurementVector predict(const WheelForceMap<Scalar>& forces_to_body, const FilterState& x,
                                   const FrictionMeasurement<Scalar>& m) {
    const Scalar dv_x = x(kLongVelocityErrorIndex);
    const Scalar dv_y = x(kLatVelocityErrorIndex);
    PerWheel<Scalar> force_x{};
    PerWheel<Scalar> force_y{};
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const TyreForces<Scalar>& per_dv_x = m.force_per_long_velocity[wheel];
      const TyreForces<Scalar>& per_dv_y = m.force_per_lat_velocity[wheel];
      const Scalar fbar_x = m.normalised_force[wheel].fx + per_dv_x.fx * dv_x + per_dv_y.fx * dv_y;
      const Scalar fbar_y = m.normalised_force[wheel].fy + per_dv_x.fy * dv_x + per_dv_y.fy * dv_y;
      force_x[wheel] = x(mu_x_index(wheel)) * fbar_x;
      force_y[wheel] = x(mu_y_index(wheel)) * fbar_y;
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
    // A velocity error is signed, and never allowed beyond what its prior says is plausible.
    config.state_min(kLongVelocityErrorIndex) = -kVelocityErrorBox * tuning_.long_velocity_error_sd;
    config.state_max(kLongVelocityErrorIndex) = kVelocityErrorBox * tuning_.long_velocity_error_sd;
    config.state_min(kLatVelocityErrorIndex) = -kVelocityErrorBox * tuning_.lat_velocity_error_sd;
    config.state_max(kLatVelocityErrorIndex) = kVelocityErrorBox * tuning_.lat_velocity_error_sd;
    config.variance_min(kLongVelocityErrorIndex) = Scalar(0);
    config.variance_min(kLatVelocityErrorIndex) = Scalar(0);
    // The pre-estimate is never worse than the velocity errors' prior says.
    config.variance_max(kLongVelocityErrorIndex) = velocity_error_variance(kLongVelocityErrorIndex);
    config.variance_max(kLatVelocityErrorIndex) = velocity_error_variance(kLatVelocityErrorIndex);
    config.reset_min_interval_steps = tuning_.reset_min_interval_steps;
    return config;
  }

  // A velocity error of more than this many prior standard deviations is not an error of the
  // pre-estimate but a fault elsewhere (the box keeps one bad update from corrupting the slips).
  static constexpr Scalar kVelocityErrorBox = Scalar(4);

  // The eight coefficients are the one road's peak seen through eight tyres: each is the road's peak
  // plus a small deviation of its own (split mu, a tyre that differs). Their prior and their drift are
  // built that way, road variance v_r and deviation variance v_d: P = v_r 1 1^T + v_d I. Independent
  // coefficients would let every wheel absorb a slip error into its own mu, so the velocity errors
  // would not be observable; tied ones make the axles' different slip per unit force carry it.
  typename Filter::StateMatrix tied_coefficients(Scalar road_variance, Scalar deviation_variance) const {
    typename Filter::StateMatrix P = Filter::StateMatrix::Zero();
    P.template topLeftCorner<kFrictionStates, kFrictionStates>().setConstant(road_variance);
    P.template topLeftCorner<kFrictionStates, kFrictionStates>().diagonal().array() += deviation_variance;
    return P;
  }

  Scalar velocity_error_variance(int index) const {
    const Scalar sd =
        index == kLongVelocityErrorIndex ? tuning_.long_velocity_error_sd : tuning_.lat_velocity_error_sd;
    return sd * sd;
  }

  typename Filter::StateMatrix prior_covariance() const {
    typename Filter::StateMatrix P = tied_coefficients(
        tuning_.initial_variance, tuning_.coefficient_deviation_sd * tuning_.coefficient_deviation_sd);
    P(kLongVelocityErrorIndex, kLongVelocityErrorIndex) = velocity_error_variance(kLongVelocityErrorIndex);
    P(kLatVelocityErrorIndex, kLatVelocityErrorIndex) = velocity_error_variance(kLatVelocityErrorIndex);
    return P;
  }

  // bridged_growth > 0: the pre-estimate's own v_x variance growth replaces the calibrated drift.
  // unobserved_steps: nominal steps without usable inputs since the last step (note_unobserved), whose
  // coefficient random walk no step predicted.
  typename Filter::StateMatrix process_noise(Scalar dt, Scalar bridged_growth,
                                             Scalar unobserved_steps) const {
    // Q of the coefficients is specified per nominal step, that of the velocity errors per second; a
    // longer step accumulates proportionally more drift.
    const Scalar steps = math::clamp(dt / nominal_dt_, Scalar(0), Scalar(10));
    const Scalar seconds = steps * nominal_dt_;
    const Scalar coefficient_steps = steps + unobserved_steps;
    typename Filter::StateMatrix Q = tied_coefficients(
        tuning_.process_noise * coefficient_steps, tuning_.coefficient_deviation_noise * coefficient_steps);
    Q(kLongVelocityErrorIndex, kLongVelocityErrorIndex) =
        bridged_growth > Scalar(0) ? bridged_growth
                                   : tuning_.long_velocity_drift * tuning_.long_velocity_drift * seconds;
    Q(kLatVelocityErrorIndex, kLatVelocityErrorIndex) =
        tuning_.lat_velocity_drift * tuning_.lat_velocity_drift * seconds;
    return Q;
  }

  static bool any(const PerWheel<bool>& flags) { return flags[0] || flags[1] || flags[2] || flags[3]; }

  // A velocity error is the error of this step's pre-estimate, which can be no larger than its source
  // allows (sd): where the filter's belief is wider, the bound is applied as what it is, a measurement
  // "error = 0 +- s" of that one state whose noise s^2 = sd^2 P / (P - sd^2) leaves exactly sd^2. As a
  // Kalman update it also moves the coefficients correlated with the error, so a velocity error that
  // drifted along an unobservable direction takes its coefficients back with it.
  void bound_velocity_error(int index, Scalar sd) {
    const typename Filter::StateMatrix& P = filter_.covariance();
    const Scalar variance = P(index, index);
    const Scalar bound = sd * sd;
    if (!(sd > Scalar(0)) || !(variance > bound)) {
      return;
    }
    const Scalar noise = bound * variance / (variance - bound);
    const FilterState gain = P.col(index) / (variance + noise);
    const FilterState x = filter_.state() - gain * filter_.state()(index);
    typename Filter::StateMatrix updated = P - gain * P.row(index);
    symmetrise(updated);
    filter_.set_covariance(updated);
    static_cast<void>(filter_.set_state(x));  // finite: a finite state minus a finite correction
  }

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
    active(kRowLongAccel) = true;
    active(kRowLatAccel) = any_y;
    active(kRowYawAccel) = m.yaw_accel_valid && (any_x || any_y);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const int row = kRowWheelForce + static_cast<int>(wheel);
      active(row) = m.wheel_long_force[wheel].valid;
      z(row) = active(row) ? m.wheel_long_force[wheel].value : Scalar(0);
    }
    // A coefficient that is not excited is a consider parameter of this update (see the header); the
    // velocity errors are always estimated.
    typename Filter::StateMask consider = Filter::StateMask::Constant(false);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      consider(mu_x_index(wheel)) = !result.excited_x[wheel];
      consider(mu_y_index(wheel)) = !result.excited_y[wheel];
    }
    const WheelForceMap<Scalar> forces_to_body(vehicle_, m.front_steer_angle);
    const auto h = [&](const FilterState& x) { return predict(forces_to_body, x, m); };
    const UkfUpdateResult<Scalar> outcome =
        filter_.update(z, h, measurement_noise(), Gate::kApply, active, consider);
    result.status.merge(outcome.status);
    result.updated = outcome.applied;
    result.nis = outcome.nis;
    result.nis_dof = static_cast<Scalar>(active.count());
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
    typename Filter::StateMatrix P = filter_.covariance();
    for (int i = 0; i < kFrictionStates; ++i) {
      P(i, i) += math::clamp(tuning_.variance_max - P(i, i), Scalar(0), tuning_.initial_variance);
    }
    filter_.set_covariance(P);
    ++reinflations_;
  }

  VehicleParams<Scalar> vehicle_;
  FilterTuning<Scalar> tuning_;
  ExcitationGate<Scalar> excitation_;
  Scalar nominal_dt_;
  Filter filter_;
  PerWheel<bool> informed_x_{};
  PerWheel<bool> informed_y_{};
  Scalar informed_time_ = Scalar(0);
  Scalar unobserved_steps_ = Scalar(0);  // nominal steps without usable inputs since the last step
  std::uint32_t reinflations_ = 0;
};

}  // namespace mu::est
