#pragma once
// The baseline friction filter: the product's UKF over the eight peak coefficients (estimator/
// friction_filter.hpp: same states, random walk, measurements a_x, a_y, yaw acceleration and wheel
// forces, same noise, gate, excitation gate, hold of unexcited states and re-inflation), with one
// difference: the measurement model h(x) computes the tyre forces with PeakScaledTyre, i.e. without the
// equal-ratio normalisation. The interface is FrictionFilter's, so the two can be swapped.

#include <Eigen/Core>
#include <cstdint>

#include "baseline/peak_scaled_tyre.hpp"
#include "estimator/calibration.hpp"
#include "estimator/friction_filter.hpp"
#include "estimator/fusion.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/types.hpp"
#include "estimator/ukf.hpp"
#include "estimator/vehicle_model.hpp"
#include "estimator/wheel_kinematics.hpp"

namespace mu::baseline {

// FrictionMeasurement plus which wheels' slips the tyre model may use: the product folds that into Fbar
// (zero for a wheel without valid slips), the baseline's force model needs it said.
template <typename Scalar>
class BaselineFrictionFilter {
 public:
  using Filter = est::Ukf<Scalar, est::kFrictionStates, est::kFrictionMeasurements>;
  using MeasurementVector = typename Filter::MeasurementVector;
  using MeasurementMatrix = typename Filter::MeasurementMatrix;
  using Mask = typename Filter::MeasurementMask;

  explicit BaselineFrictionFilter(const est::Calibration<Scalar>& calibration,
                                  const PeakScaledTyre<Scalar>& tyre = PeakScaledTyre<Scalar>())
      : vehicle_(calibration.vehicle),
        tuning_(calibration.filter),
        excitation_(calibration.excitation),
        nominal_dt_(calibration.nominal_dt),
        tyre_(tyre) {
    // validate(calibration) guarantees a valid configuration and a positive definite prior.
    static_cast<void>(filter_.configure(filter_config()) && reset());
  }

  [[nodiscard]] bool reset() {
    informed_x_.fill(false);
    informed_y_.fill(false);
    excitation_.end();
    informed_time_ = Scalar(0);
    unobserved_steps_ = Scalar(0);
    return filter_.initialise(est::FrictionState<Scalar>::Constant(tuning_.initial_mu),
                              est::FrictionCovariance<Scalar>::Identity() * tuning_.initial_variance);
  }

  void end_excitation() { excitation_.end(); }
  // As est::FrictionFilter::note_unobserved: the next prediction adds the random walk of the time.
  void note_unobserved(Scalar elapsed) { unobserved_steps_ += elapsed / nominal_dt_; }

  est::FrictionStepResult<Scalar> step(const est::FrictionMeasurement<Scalar>& m, Scalar dt) {
    est::FrictionStepResult<Scalar> result;
    filter_.predict_random_walk(process_noise(dt) + est::FrictionCovariance<Scalar>::Identity() *
                                                        (tuning_.process_noise * unobserved_steps_));
    unobserved_steps_ = Scalar(0);
    result.status.merge(filter_.status());
    excitation_.mark(m, result);
    if (any_excited(result)) {
      update(m, result);
      informed_time_ += dt;
    }
    hold_unexcited(result);
    return result;
  }

  const est::FrictionState<Scalar>& state() const { return filter_.state(); }
  const est::FrictionCovariance<Scalar>& covariance() const { return filter_.covariance(); }
  const est::UkfCounters& counters() const { return filter_.counters(); }
  std::uint32_t reinflations() const { return reinflations_; }
  bool informed(std::size_t wheel) const { return informed_x_[wheel] || informed_y_[wheel]; }
  bool informed_x(std::size_t wheel) const { return informed_x_[wheel]; }
  bool informed_y(std::size_t wheel) const { return informed_y_[wheel]; }
  bool any_informed() const {
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      if (informed(wheel)) {
        return true;
      }
    }
    return false;
  }
  Scalar informed_time() const { return informed_time_; }
  // The same status rule as the friction filter's: a coefficient on the box is not described by P.
  bool on_state_box() const {
    const est::FrictionState<Scalar>& x = filter_.state();
    return x.minCoeff() <= tuning_.state_min || x.maxCoeff() >= tuning_.state_max;
  }

  // h(x): the 3-DOF balance with the peak-scaled tyre forces, plus each wheel's F_x.
  static MeasurementVector predict(const est::VehicleParams<Scalar>& vehicle,
                                   const PeakScaledTyre<Scalar>& tyre, const est::FrictionState<Scalar>& x,
                                   const est::FrictionMeasurement<Scalar>& m) {
    est::PerWheel<Scalar> force_x{};
    est::PerWheel<Scalar> force_y{};
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      if (!m.slips_usable[wheel]) {
        continue;
      }
      const est::TyreForces<Scalar> f =
          tyre.forces(x(est::mu_x_index(wheel)), x(est::mu_y_index(wheel)), m.slip_ratio[wheel],
                      m.slip_angle[wheel], m.normal_force[wheel]);
      force_x[wheel] = f.fx;
      force_y[wheel] = f.fy;
    }
    const est::BodyAcceleration<Scalar> body =
        est::body_acceleration(vehicle, force_x, force_y, m.front_steer_angle);
    MeasurementVector z;
    z(est::kRowLongAccel) = body.longitudinal;
    z(est::kRowLatAccel) = body.lateral;
    z(est::kRowYawAccel) = body.yaw;
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      z(est::kRowWheelForce + static_cast<int>(wheel)) = force_x[wheel];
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

  est::FrictionCovariance<Scalar> process_noise(Scalar dt) const {
    const Scalar steps = est::math::clamp(dt / nominal_dt_, Scalar(0), Scalar(10));
    return est::FrictionCovariance<Scalar>::Identity() * (tuning_.process_noise * steps);
  }

  static bool any_excited(const est::FrictionStepResult<Scalar>& result) {
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      if (result.excited_x[wheel] || result.excited_y[wheel]) {
        return true;
      }
    }
    return false;
  }

  void update(const est::FrictionMeasurement<Scalar>& m, est::FrictionStepResult<Scalar>& result) {
    MeasurementVector z = MeasurementVector::Zero();
    Mask active = Mask::Zero();
    z(est::kRowLongAccel) = m.measured.longitudinal;
    z(est::kRowLatAccel) = m.measured.lateral;
    z(est::kRowYawAccel) = m.yaw_accel_valid ? m.measured.yaw : Scalar(0);
    active(est::kRowLongAccel) = true;
    active(est::kRowLatAccel) = true;
    active(est::kRowYawAccel) = m.yaw_accel_valid;
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      const int row = est::kRowWheelForce + static_cast<int>(wheel);
      active(row) = m.wheel_long_force[wheel].valid;
      z(row) = active(row) ? m.wheel_long_force[wheel].value : Scalar(0);
    }
    const est::VehicleParams<Scalar>& vehicle = vehicle_;
    const PeakScaledTyre<Scalar>& tyre = tyre_;
    const auto h = [&vehicle, &tyre, &m](const est::FrictionState<Scalar>& x) {
      return predict(vehicle, tyre, x, m);
    };
    const est::UkfUpdateResult<Scalar> outcome =
        filter_.update(z, h, measurement_noise(), est::Gate::kApply, active);
    result.status.merge(outcome.status);
    result.updated = outcome.applied;
    result.nis = outcome.nis;
    result.gated = outcome.status.has(est::UkfFlag::kGateRejected);
    if (outcome.status.has(est::UkfFlag::kSustainedRejection)) {
      reinflate();
      result.reinflated = true;
    }
    if (result.updated) {
      for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
        informed_x_[wheel] = informed_x_[wheel] || result.excited_x[wheel];
        informed_y_[wheel] = informed_y_[wheel] || result.excited_y[wheel];
      }
    }
  }

  MeasurementMatrix measurement_noise() const {
    MeasurementMatrix R = MeasurementMatrix::Zero();
    const Scalar accel = tuning_.accel_noise * tuning_.accel_noise;
    R(est::kRowLongAccel, est::kRowLongAccel) = accel;
    R(est::kRowLatAccel, est::kRowLatAccel) = accel;
    R(est::kRowYawAccel, est::kRowYawAccel) = tuning_.yaw_accel_noise * tuning_.yaw_accel_noise;
    for (int wheel = 0; wheel < static_cast<int>(est::kNumWheels); ++wheel) {
      R(est::kRowWheelForce + wheel, est::kRowWheelForce + wheel) =
          tuning_.wheel_force_noise * tuning_.wheel_force_noise;
    }
    return R;
  }

  void reinflate() {
    est::FrictionCovariance<Scalar> P = filter_.covariance();
    P.diagonal().array() += tuning_.initial_variance;
    filter_.set_covariance(P);
    ++reinflations_;
  }

  void hold_unexcited(const est::FrictionStepResult<Scalar>& result) {
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      if (!result.excited_x[wheel]) {
        filter_.hold_state(est::mu_x_index(wheel), tuning_.unexcited_variance_bound);
      }
      if (!result.excited_y[wheel]) {
        filter_.hold_state(est::mu_y_index(wheel), tuning_.unexcited_variance_bound);
      }
    }
  }

  est::VehicleParams<Scalar> vehicle_;
  est::FilterTuning<Scalar> tuning_;
  est::ExcitationGate<Scalar> excitation_;
  Scalar nominal_dt_;
  PeakScaledTyre<Scalar> tyre_;
  Filter filter_;
  est::PerWheel<bool> informed_x_{};
  est::PerWheel<bool> informed_y_{};
  Scalar informed_time_ = Scalar(0);
  Scalar unobserved_steps_ = Scalar(0);
  std::uint32_t reinflations_ = 0;
};

}  // namespace mu::baseline
