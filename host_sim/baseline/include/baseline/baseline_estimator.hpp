#pragma once
// The baseline estimator: the product's step (estimator/mu_estimator.hpp: input guard, v_x/v_y
// pre-estimation, slips and loads, friction filter, fusion (36), status rules) with BaselineFrictionFilter
// in place of FrictionFilter. Everything but the tyre force model is the product's own code or the same
// sequence of its parts, so a difference in the results table is the normalisation's.
//
// The sequence is restated here because MuEstimator has its filter built in; with a filter template
// parameter on MuEstimator this class reduces to MuEstimator<Scalar, BaselineFrictionFilter<Scalar>>.

#include <cstdint>

#include "baseline/baseline_filter.hpp"
#include "baseline/peak_scaled_tyre.hpp"
#include "estimator/calibration.hpp"
#include "estimator/fusion.hpp"
#include "estimator/input_guard.hpp"
#include "estimator/motion_estimator.hpp"
#include "estimator/mu_estimator.hpp"
#include "estimator/normalisation.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/vehicle_model.hpp"
#include "estimator/wheel_kinematics.hpp"

namespace mu::baseline {

template <typename Scalar>
class BaselineEstimator {
 public:
  // Precondition: est::validate(calibration) == CalibrationError::kNone. The tyre is always the
  // Magic Formula 2006 set: LMUX/LMUY scaling is defined only there.
  explicit BaselineEstimator(const est::Calibration<Scalar>& calibration)
      : calibration_(calibration),
        roads_(est::typical_roads(calibration)),
        guard_(calibration.limits),
        motion_(calibration.vehicle, calibration.motion),
        kinematics_(calibration.vehicle),
        friction_(calibration, tyre_),
        adjacent_(roads_, calibration.adjacent_road_margin) {}

  const est::EstimatorOutput<Scalar>& step(const est::EstimatorInputs<Scalar>& raw_inputs) {
    const est::EstimatorInputs<Scalar> in = guard_.check(raw_inputs, output_.long_velocity);
    output_.input_faults = guard_.faults();
    const Scalar dt = est::math::clamp(in.dt, calibration_.motion.dt_min, calibration_.motion.dt_max);
    const Scalar steer = est::road_wheel_angle(calibration_.vehicle, in.steering_wheel_angle.value);
    const est::MotionEstimate<Scalar>& motion = motion_.update(motion_inputs(in, steer, dt));
    output_.long_velocity = motion.long_velocity;
    output_.lat_velocity = motion.lat_velocity;
    output_.long_velocity_valid = motion.long_velocity_valid;
    if (!required_inputs_usable(in) || !motion.long_velocity_valid) {
      forget_derivatives();
      finish(est::EstimatorStatus::kDegraded);
      return output_;
    }
    had_usable_inputs_ = true;

    const est::BodyMotion<Scalar> body{motion.long_velocity, motion.lat_velocity, in.yaw_rate.value};
    const est::WheelSlips<Scalar> slips = kinematics_.update(body, steer, in.wheel_speed);
    const est::WheelLoads<Scalar> loads =
        est::wheel_loads(calibration_.vehicle, in.long_accel.value, in.lat_accel.value);
    const est::Measured<Scalar> yaw_accel =
        yaw_accel_.update(in.yaw_rate, dt, calibration_.filter.yaw_accel_cutoff);
    output_.slip_ratio = slips.slip_ratio;
    output_.slip_angle = slips.slip_angle;
    output_.normal_force = loads.normal_force;

    est::FrictionStepResult<Scalar> learned;
    const bool moving =
        !slips.low_speed && est::math::abs(motion.long_velocity) >= calibration_.excitation.min_speed;
    if (moving) {
      const BaselineMeasurement<Scalar> measurement =
          friction_measurement(in, steer, dt, slips, loads, yaw_accel);
      learned = friction_.step(measurement, dt);
      output_.excitation = excitation(measurement.common);
      output_.nis = learned.nis;
    } else {
      output_.excitation = Scalar(0);
      for (Derivative& wheel : wheel_accel_) {
        wheel.forget();
      }
    }
    note_filter_health(learned);
    output_.source = source(learned);
    publish_estimate(slips, loads);
    finish(est::EstimatorStatus::kValid);
    return output_;
  }

  const est::EstimatorOutput<Scalar>& output() const { return output_; }
  const BaselineFrictionFilter<Scalar>& friction_filter() const { return friction_; }

 private:
  // First-order low-pass derivative, as the product's.
  class Derivative {
   public:
    est::Measured<Scalar> update(const est::Measured<Scalar>& signal, Scalar dt, Scalar cutoff_hz) {
      if (!signal.valid) {
        forget();
        return {Scalar(0), false};
      }
      if (has_previous_) {
        const Scalar raw = (signal.value - previous_) / dt;
        const Scalar blend =
            Scalar(1) - est::math::exp(-Scalar(2) * est::math::pi<Scalar>() * cutoff_hz * dt);
        derivative_ += blend * (raw - derivative_);
        valid_ = true;
      }
      previous_ = signal.value;
      has_previous_ = true;
      return {derivative_, valid_};
    }
    void forget() {
      has_previous_ = false;
      valid_ = false;
      derivative_ = Scalar(0);
    }

   private:
    Scalar previous_ = Scalar(0);
    Scalar derivative_ = Scalar(0);
    bool has_previous_ = false;
    bool valid_ = false;
  };

  static bool required_inputs_usable(const est::EstimatorInputs<Scalar>& in) {
    std::size_t wheels = 0;
    for (const est::Measured<Scalar>& speed : in.wheel_speed) {
      wheels += speed.valid ? 1u : 0u;
    }
    return in.long_accel.valid && in.lat_accel.valid && in.yaw_rate.valid && in.steering_wheel_angle.valid &&
           wheels >= 2u && est::math::is_finite(in.dt) && in.dt > Scalar(0);
  }

  est::MotionInputs<Scalar> motion_inputs(const est::EstimatorInputs<Scalar>& in, Scalar steer,
                                          Scalar dt) const {
    est::MotionInputs<Scalar> motion;
    motion.wheel_speed = in.wheel_speed;
    motion.long_accel = in.long_accel;
    motion.lat_accel = in.lat_accel;
    motion.yaw_rate = in.yaw_rate;
    motion.steer_angle = {steer, in.steering_wheel_angle.valid};
    motion.ins_lat_velocity = in.ins_lat_velocity;
    motion.dt = dt;
    return motion;
  }

  void forget_derivatives() {
    yaw_accel_.forget();
    for (Derivative& wheel : wheel_accel_) {
      wheel.forget();
    }
  }

  BaselineMeasurement<Scalar> friction_measurement(const est::EstimatorInputs<Scalar>& in, Scalar steer,
                                                   Scalar dt, const est::WheelSlips<Scalar>& slips,
                                                   const est::WheelLoads<Scalar>& loads,
                                                   const est::Measured<Scalar>& yaw_accel) {
    const est::VehicleParams<Scalar>& vehicle = calibration_.vehicle;
    const Scalar speed = output_.long_velocity;
    const Scalar drag = est::math::lit<Scalar>(0.5L) * calibration_.air_density *
                        calibration_.aero_drag_area * speed * est::math::abs(speed);
    BaselineMeasurement<Scalar> bm;
    est::FrictionMeasurement<Scalar>& m = bm.common;
    m.measured.longitudinal = in.long_accel.value + drag / vehicle.mass;
    m.measured.lateral = in.lat_accel.value;
    m.measured.yaw = yaw_accel.value;
    m.yaw_accel_valid = yaw_accel.valid;
    m.front_steer_angle = steer;
    m.normal_force = loads.normal_force;
    m.slip_ratio = slips.slip_ratio;
    m.slip_angle = slips.slip_angle;
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      const bool usable = slips.slip_ratio_valid[wheel] && slips.slip_angle_valid[wheel];
      bm.slips_usable[wheel] = usable;
      m.normalised_force[wheel] =
          usable ? tyre_.normalised_forces(slips.slip_ratio[wheel], slips.slip_angle[wheel],
                                           loads.normal_force[wheel])
                 : est::TyreForces<Scalar>{Scalar(0), Scalar(0)};
      m.wheel_long_force[wheel] = wheel_force(in, wheel, dt, usable);
    }
    return bm;
  }

  est::Measured<Scalar> wheel_force(const est::EstimatorInputs<Scalar>& in, std::size_t wheel, Scalar dt,
                                    bool usable) {
    const est::VehicleParams<Scalar>& vehicle = calibration_.vehicle;
    const est::Measured<Scalar> spin{in.wheel_speed[wheel].value / vehicle.rolling_radius,
                                     in.wheel_speed[wheel].valid};
    const est::Measured<Scalar> spin_accel =
        wheel_accel_[wheel].update(spin, dt, calibration_.filter.wheel_accel_cutoff);
    const est::Measured<Scalar>& torque = in.wheel_torque[wheel];
    if (!usable || !torque.valid || !spin_accel.valid) {
      return {Scalar(0), false};
    }
    return {(torque.value - vehicle.wheel_inertia * spin_accel.value) / vehicle.rolling_radius, true};
  }

  static Scalar excitation(const est::FrictionMeasurement<Scalar>& m) {
    Scalar largest = Scalar(0);
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      const est::TyreForces<Scalar>& f = m.normalised_force[wheel];
      const Scalar load = m.normal_force[wheel];
      if (load > Scalar(0)) {
        largest = est::math::max(largest, est::math::sqrt(f.fx * f.fx + f.fy * f.fy) / load);
      }
    }
    return est::math::clamp(largest, Scalar(0), Scalar(1));
  }

  static bool any(const est::PerWheel<bool>& flags) { return flags[0] || flags[1] || flags[2] || flags[3]; }

  static est::EstimateSource source(const est::FrictionStepResult<Scalar>& learned) {
    if (!learned.updated) {
      return est::EstimateSource::kPriorOrHeld;
    }
    const bool longitudinal = any(learned.excited_x);
    const bool lateral = any(learned.excited_y);
    if (longitudinal && lateral) {
      return est::EstimateSource::kCombined;
    }
    return longitudinal ? est::EstimateSource::kLongitudinal : est::EstimateSource::kLateral;
  }

  void note_filter_health(const est::FrictionStepResult<Scalar>& learned) {
    const est::UkfStatus& s = learned.status;
    const bool fault = s.has(est::UkfFlag::kCholeskyFailed) || s.has(est::UkfFlag::kCovarianceReset) ||
                       s.has(est::UkfFlag::kNonFiniteResult) || s.has(est::UkfFlag::kResetSuppressed);
    if (fault) {
      fault_steps_left_ = calibration_.status.fault_recovery_steps;
    } else if (fault_steps_left_ > 0u) {
      --fault_steps_left_;
    }
    output_.filter_resets = friction_.counters().covariance_resets + friction_.reinflations();
  }

  void publish_estimate(const est::WheelSlips<Scalar>& slips, const est::WheelLoads<Scalar>& loads) {
    est::PerWheel<est::WheelFusionInput<Scalar>> wheels{};
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      wheels[wheel].slip_angle = slips.slip_angle[wheel];
      wheels[wheel].kiencke_long = slips.kiencke_long[wheel];
      wheels[wheel].kiencke_lat = slips.kiencke_lat[wheel];
      wheels[wheel].normal_force = loads.normal_force[wheel];
      wheels[wheel].informed = friction_.informed(wheel);
    }
    const est::FrictionState<Scalar>& x = friction_.state();
    const est::FusedEstimate<Scalar> fused =
        est::fuse(calibration_.fusion, calibration_.wheel_combination, adjacent_.selected(), x,
                  friction_.covariance(), wheels);
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      output_.mu_x[wheel] = x(est::mu_x_index(wheel));
      output_.mu_y[wheel] = x(est::mu_y_index(wheel));
      output_.wheel_informed[wheel] = wheels[wheel].informed;
      output_.optimal_slip[wheel] = fused.wheel[wheel].optimal_slip;
    }
    output_.has_estimate =
        fused.available && est::math::is_finite(fused.mu_peak) && est::math::is_finite(fused.sigma);
    if (!output_.has_estimate) {
      return;
    }
    output_.mu_peak = fused.mu_peak;
    output_.mu_lower = fused.mu_lower;
    output_.mu_upper = fused.mu_upper;
    output_.mu_x_opt = fused.mu_x_opt;
    output_.mu_y_opt = fused.mu_y_opt;
    output_.road_class = est::can_road_class(roads_[roads_.nearest(fused.mu_peak)].road.id);
    adjacent_.update(fused.mu_peak);
  }

  // The product's status rules (estimator/mu_estimator.hpp header comment).
  void finish(est::EstimatorStatus candidate) {
    const Scalar band = output_.mu_upper - output_.mu_lower;
    if (fault_steps_left_ > 0u) {
      output_.status = est::EstimatorStatus::kFault;
    } else if (candidate == est::EstimatorStatus::kDegraded) {
      output_.status = est::EstimatorStatus::kDegraded;
      output_.source = est::EstimateSource::kPriorOrHeld;
    } else if (!had_usable_inputs_) {
      output_.status = est::EstimatorStatus::kInit;
    } else if (!friction_.any_informed() || !output_.has_estimate) {
      output_.status = est::EstimatorStatus::kNotExcited;
      output_.has_estimate = false;
    } else if (!(band <= calibration_.status.valid_max_band_width) ||
               friction_.informed_time() < calibration_.status.min_informed_time) {
      output_.status = est::EstimatorStatus::kConverging;
    } else {
      output_.status = est::EstimatorStatus::kValid;
    }
  }

  est::Calibration<Scalar> calibration_;
  est::TypicalRoadSet<Scalar> roads_;
  PeakScaledTyre<Scalar> tyre_{};
  est::InputGuard<Scalar> guard_;
  est::MotionEstimator<Scalar> motion_;
  est::WheelKinematics<Scalar> kinematics_;
  BaselineFrictionFilter<Scalar> friction_;
  est::AdjacentRoadSelector<Scalar> adjacent_;
  Derivative yaw_accel_{};
  est::PerWheel<Derivative> wheel_accel_{};
  est::EstimatorOutput<Scalar> output_{};
  std::uint32_t fault_steps_left_ = 0;
  bool had_usable_inputs_ = false;
};

}  // namespace mu::baseline
