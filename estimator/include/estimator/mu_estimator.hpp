#pragma once
// The estimator task's whole computation for one 10 ms step (docs/method.md 7.1):
//   plausibility -> motion pre-estimation (v_x, v_y) -> wheel kinematics and loads -> normalised tyre
//   forces -> friction filter (UKF over 8 peak coefficients) -> fusion (36) -> status.
// Pure computation: no I/O, no clock, no heap. The firmware conditions CAN signals into
// EstimatorInputs and encodes EstimatorOutput into the output frames.
//
// Status rules, evaluated in this order every step (README "Status"):
//   Fault      a numerical failure in the filter (Cholesky failure, covariance reset, non-finite
//              result) within the last fault_recovery_steps steps; the estimate is held.
//   Degraded   a required input (a_x, a_y, yaw rate, steering angle, two wheel speeds, a valid v_x)
//              is missing or implausible this step; the last estimate is held, nothing is learned, and
//              the next update's prediction grows the covariance by the random walk of that time.
//   Init       no step with all required inputs since power-up.
//   NotExcited no coefficient has been excited since power-up or the last reset: no estimate.
//   Converging an estimate exists but its 5..95 % band (the filter's, widened to the typical road
//              shapes that explain the same forces: shape_ambiguity.hpp) is wider than
//              valid_max_band_width, or it has
//              been excited for less than min_informed_time in total, or the recent innovations are
//              inconsistent with the model (mean NIS per dof above max_mean_nis), or a filter state (a
//              coefficient or a velocity error) sits on its box, or the filter's band reaches past the
//              coefficients' box (the box, not the data, bounds it), or the estimate has not settled: it
//              lies outside its own 90 % band (1.645 sigma) around its average over nis_window_time (a
//              filter still converging, or drifting along a direction the data do not fix, moves
//              faster than its bounds admit).
//   Valid      otherwise, and entered only on a step whose update used excited coefficients (fresh
//              evidence) or for an estimate that was Valid and has not been updated since (held through
//              standstill or a Degraded period): a Converging estimate that settles at standstill stays
//              Converging until data confirm it.

#include <cstdint>

#include "estimator/calibration.hpp"
#include "estimator/friction_filter.hpp"
#include "estimator/fusion.hpp"
#include "estimator/input_guard.hpp"
#include "estimator/motion_estimator.hpp"
#include "estimator/normalisation.hpp"
#include "estimator/profile.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/shape_ambiguity.hpp"
#include "estimator/tyre_model.hpp"
#include "estimator/vehicle_model.hpp"
#include "estimator/wheel_kinematics.hpp"

namespace mu::est {

// The codes of MUE_Status and MUE_Source (docs/can_interface.md 6.1).
enum class EstimatorStatus : std::uint8_t {
  kInit = 0,
  kNotExcited = 1,
  kConverging = 2,
  kValid = 3,
  kDegraded = 4,
  kFault = 5,
};
enum class EstimateSource : std::uint8_t { kPriorOrHeld = 0, kLongitudinal = 1, kLateral = 2, kCombined = 3 };

template <typename Scalar>
struct EstimatorOutput {
  EstimatorStatus status = EstimatorStatus::kInit;
  bool has_estimate = false;  // mu_peak and its bounds mean something (otherwise publish SNA)
  Scalar mu_peak = Scalar(0);
  Scalar mu_lower = Scalar(0);  // 5 % bound
  Scalar mu_upper = Scalar(0);  // 95 % bound
  std::uint8_t road_class = 0;  // MUE_RoadClass code, 0 unknown
  EstimateSource source = EstimateSource::kPriorOrHeld;
  Scalar excitation = Scalar(0);  // largest normalised tyre utilisation of the step, 0..1
  PerWheel<Scalar> mu_x{};
  PerWheel<Scalar> mu_y{};
  PerWheel<bool> wheel_informed{};
  PerWheel<Scalar> optimal_slip{};
  Scalar mu_x_opt = Scalar(0);
  Scalar mu_y_opt = Scalar(0);
  // Diagnostics, and the intermediate signals the evaluator plots.
  std::uint32_t filter_resets = 0;  // covariance resets + re-inflations since power-up
  std::uint16_t input_faults = 0;   // InputFault bits of this step
  Scalar nis = Scalar(0);
  Scalar long_velocity = Scalar(0);
  Scalar lat_velocity = Scalar(0);
  bool long_velocity_valid = false;
  PerWheel<Scalar> slip_ratio{};
  PerWheel<Scalar> slip_angle{};
  PerWheel<Scalar> normal_force{};
};

// Filter is the friction filter; the evaluator's baseline substitutes one with a different tyre force
// model (host_sim/baseline) and keeps everything else of this step.
template <typename Scalar, typename Filter = FrictionFilter<Scalar>>
class MuEstimator {
 public:
  // Precondition: validate(calibration) == CalibrationError::kNone (the firmware checks it).
  explicit MuEstimator(const Calibration<Scalar>& calibration)
      : calibration_(calibration),
        roads_(typical_roads(calibration)),
        tyre_(calibration),
        guard_(calibration.limits),
        motion_(calibration.vehicle, calibration.motion, rear_axle_cornering_stiffness(calibration, tyre_)),
        kinematics_(calibration.vehicle),
        friction_(calibration),
        adjacent_(roads_, calibration.adjacent_road_margin),
        cornering_weight_(cornering_weight(tyre_, calibration.tyre_nominal_load)) {}

  // Forget everything learned about the road (user-triggered re-learn, or after a fault).
  void reset() {
    static_cast<void>(friction_.reset());  // validate(calibration) guarantees a usable prior
    adjacent_.reset();
    shape_point_ = {};
    has_average_ = false;
    settled_ = false;
    band_inside_box_ = false;
    held_valid_ = false;
  }

  const EstimatorOutput<Scalar>& step(const EstimatorInputs<Scalar>& raw_inputs) {
    MU_PROFILE_SCOPE(kStep);
    const MotionEstimate<Scalar>& previous = motion_.estimate();  // of the previous step
    const EstimatorInputs<Scalar> in =
        guard_.check(raw_inputs, {previous.long_velocity, previous.long_velocity_valid},
                     {previous.lat_velocity, previous.lat_velocity_valid});
    output_.input_faults = guard_.faults();
    const Scalar dt = math::clamp(in.dt, calibration_.motion.dt_min, calibration_.motion.dt_max);
    const Scalar steer = road_wheel_angle(calibration_.vehicle, in.steering_wheel_angle.value);
    const MotionEstimate<Scalar>& motion = motion_.update(motion_inputs(in, steer, dt));
    output_.long_velocity = motion.long_velocity;
    output_.lat_velocity = motion.lat_velocity;
    output_.long_velocity_valid = motion.long_velocity_valid;

    if (!required_inputs_usable(in) || !motion.long_velocity_valid) {
      forget_derivatives();
      forget_stale_motion();
      friction_.note_unobserved(dt);
      finish(EstimatorStatus::kDegraded);
      return output_;
    }
    had_usable_inputs_ = true;
    unusable_steps_ = 0;
    informative_step_ = false;

    const BodyMotion<Scalar> body{motion.long_velocity, motion.lat_velocity, in.yaw_rate.value};
    const WheelSlips<Scalar> slips = kinematics_.update(body, steer, in.wheel_speed);
    const WheelLoads<Scalar> loads =
        wheel_loads(calibration_.vehicle, in.long_accel.value, in.lat_accel.value);
    const Measured<Scalar> yaw_accel =
        yaw_accel_.update(in.yaw_rate, dt, calibration_.filter.yaw_accel_cutoff);
    record_kinematics(slips, loads);

    FrictionStepResult<Scalar> learned;
    const bool moving =
        !slips.low_speed && math::abs(motion.long_velocity) >= calibration_.excitation.min_speed;
    if (moving) {
      const FrictionMeasurement<Scalar> measurement =
          friction_measurement(in, steer, dt, slips, loads, yaw_accel);
      learned = friction_.step(measurement, dt);
      const OperatingPoint most_used = most_used_wheel(measurement, slips);
      output_.excitation = math::clamp(most_used.utilisation, Scalar(0), Scalar(1));
      if (learned.updated) {
        shape_point_ = most_used;
      }
      output_.nis = learned.nis;
      note_consistency(learned, dt);
    } else {
      output_.excitation = Scalar(0);
      friction_.end_excitation();
      for (FilteredDerivative& wheel : wheel_accel_) {
        wheel.forget();  // a stale sample from before the stop would give one huge derivative
      }
    }
    note_filter_health(learned);
    output_.source = source(learned);
    informative_step_ = output_.source != EstimateSource::kPriorOrHeld;
    publish_estimate(slips, loads, dt);
    finish(EstimatorStatus::kValid);
    return output_;
  }

  const EstimatorOutput<Scalar>& output() const { return output_; }
  const Filter& friction_filter() const { return friction_; }
  const MotionEstimator<Scalar>& motion() const { return motion_; }

 private:
  // A first-order low-pass derivative, valid from the second valid sample on.
  class FilteredDerivative {
   public:
    Measured<Scalar> update(const Measured<Scalar>& signal, Scalar dt, Scalar cutoff_hz) {
      if (!signal.valid) {
        forget();
        return {Scalar(0), false};
      }
      if (has_previous_) {
        const Scalar raw = (signal.value - previous_) / dt;
        const Scalar blend = Scalar(1) - math::exp(-Scalar(2) * math::pi<Scalar>() * cutoff_hz * dt);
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

  static bool required_inputs_usable(const EstimatorInputs<Scalar>& in) {
    std::size_t wheels = 0;
    for (const Measured<Scalar>& speed : in.wheel_speed) {
      wheels += speed.valid ? 1u : 0u;
    }
    return in.long_accel.valid && in.lat_accel.valid && in.yaw_rate.valid && in.steering_wheel_angle.valid &&
           wheels >= 2u && math::is_finite(in.dt) && in.dt > Scalar(0);
  }

  MotionInputs<Scalar> motion_inputs(const EstimatorInputs<Scalar>& in, Scalar steer, Scalar dt) const {
    MotionInputs<Scalar> motion;
    motion.wheel_speed = in.wheel_speed;
    motion.long_accel = in.long_accel;
    motion.lat_accel = in.lat_accel;
    motion.yaw_rate = in.yaw_rate;
    motion.steer_angle = {steer, in.steering_wheel_angle.valid};
    motion.ins_lat_velocity = in.ins_lat_velocity;
    motion.dt = dt;
    return motion;
  }

  // The rear axle's cornering stiffness [N/rad] of the calibrated tyre set at the static rear loads, on
  // the tyre's own reference surface. Scaling it by the current mu estimate, as equal ratio would
  // suggest, closes a loop (lower mu -> lower stiffness -> larger rear slip angle -> lower mu) with no
  // information in it; the lateral velocity error state of the friction filter absorbs the difference
  // on another road where the axles' balance observes it.
  static Scalar rear_axle_cornering_stiffness(const Calibration<Scalar>& calibration,
                                              const SelectedTyre<Scalar>& tyre) {
    const WheelLoads<Scalar> loads = wheel_loads(calibration.vehicle, Scalar(0), Scalar(0));
    const Scalar fz = loads.normal_force[kRearLeft];
    const Scalar slope = tyre.forces_with_slopes(Scalar(0), Scalar(0), fz).fy.d_alpha;
    return math::max(Scalar(2) * slope, kMinCorneringStiffness<Scalar>);
  }

  // Kiencke's lateral weighting k_S for the shape comparison: the tyre's cornering stiffness over its
  // slip stiffness, so that a Burckhardt curve over the weighted resultant slip rises from zero slip
  // in both directions as this tyre does (the isotropic curve alone would give the tyre a cornering
  // stiffness equal to its slip stiffness, about twice a passenger tyre's).
  static Scalar cornering_weight(const SelectedTyre<Scalar>& tyre, Scalar nominal_load) {
    const TyreForces<SlipJet<Scalar>> slopes = tyre.forces_with_slopes(Scalar(0), Scalar(0), nominal_load);
    const Scalar slip_stiffness = math::abs(slopes.fx.d_kappa);
    return slip_stiffness > Scalar(0) ? math::abs(slopes.fy.d_alpha) / slip_stiffness : Scalar(1);
  }

  // A floor for the rear axle cornering stiffness [N/rad] (ice, few hundred N/deg), so the steady
  // state never divides by zero.
  template <typename S>
  static constexpr S kMinCorneringStiffness = static_cast<S>(1000.0L);

  void forget_derivatives() {
    yaw_accel_.forget();
    for (FilteredDerivative& wheel : wheel_accel_) {
      wheel.forget();
    }
  }

  // After a gap longer than a_x integration can bridge, the held v_x is stale (the car kept braking or
  // accelerating meanwhile) and, with every wheel slipping, the wheels cannot pull it back. Start the
  // pre-estimation afresh from the wheels instead; the friction estimate itself is kept.
  void forget_stale_motion() {
    const Scalar gap = static_cast<Scalar>(++unusable_steps_) * calibration_.nominal_dt;
    if (gap > calibration_.motion.dead_reckoning_max_time) {
      motion_.reset();
    }
  }

  void record_kinematics(const WheelSlips<Scalar>& slips, const WheelLoads<Scalar>& loads) {
    output_.slip_ratio = slips.slip_ratio;
    output_.slip_angle = slips.slip_angle;
    output_.normal_force = loads.normal_force;
  }

  FrictionMeasurement<Scalar> friction_measurement(const EstimatorInputs<Scalar>& in, Scalar steer, Scalar dt,
                                                   const WheelSlips<Scalar>& slips,
                                                   const WheelLoads<Scalar>& loads,
                                                   const Measured<Scalar>& yaw_accel) {
    const VehicleParams<Scalar>& vehicle = calibration_.vehicle;
    const Scalar speed = output_.long_velocity;
    const Scalar drag = math::lit<Scalar>(0.5L) * calibration_.air_density * calibration_.aero_drag_area *
                        speed * math::abs(speed);
    FrictionMeasurement<Scalar> m;
    m.measured.longitudinal = in.long_accel.value + drag / vehicle.mass;
    m.measured.lateral = in.lat_accel.value;
    m.measured.yaw = yaw_accel.value;
    m.yaw_accel_valid = yaw_accel.valid;
    m.front_steer_angle = steer;
    m.normal_force = loads.normal_force;
    m.slip_ratio = slips.slip_ratio;
    m.slip_angle = slips.slip_angle;
    m.lat_velocity_sd = lat_velocity_sd(in.yaw_rate.value);
    m.long_velocity_sd = long_velocity_sd(speed);
    m.long_velocity_variance_growth = motion_.estimate().long_velocity_variance_growth;
    const Scalar reference_peak = adjacent_.selected().peak.mu;
    MU_PROFILE_SCOPE(kTyreModel);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const bool usable = slips.slip_ratio_valid[wheel] && slips.slip_angle_valid[wheel];
      m.slips_usable[wheel] = usable;
      m.wheel_long_force[wheel] = wheel_force(in, wheel, dt, usable, loads.normal_force[wheel]);
      if (usable) {
        linearise_tyre(slips, loads, reference_peak, wheel, m);
      }
    }
    return m;
  }

  // How large the pre-estimate's errors can be this step (FilterTuning::velocity_error_floor); 0: no bound.
  Scalar long_velocity_sd(Scalar speed) const {
    const FilterTuning<Scalar>& f = calibration_.filter;
    if (motion_.estimate().long_velocity_status != VxStatus::kTracking) {
      return Scalar(0);
    }
    return math::min(f.long_velocity_error_sd,
                     f.velocity_error_floor + f.long_velocity_error_rel * math::abs(speed));
  }
  Scalar lat_velocity_sd(Scalar yaw_rate) const {
    const FilterTuning<Scalar>& f = calibration_.filter;
    const MotionEstimate<Scalar>& motion = motion_.estimate();
    if (motion.lat_velocity_status == VyStatus::kIns) {
      return calibration_.motion.ins_lat_velocity_sd;
    }
    const Scalar rear_slip_velocity = motion.lat_velocity - calibration_.vehicle.cg_to_rear_axle * yaw_rate;
    return math::min(f.lat_velocity_error_sd,
                     f.velocity_error_floor + f.lat_velocity_error_rel * math::abs(rear_slip_velocity));
  }

  // Fbar at the measured slips, and its first-order change with the errors of v_x and v_y: the tyre's
  // exact slopes in kappa and alpha times the slips' sensitivities to the velocities.
  void linearise_tyre(const WheelSlips<Scalar>& slips, const WheelLoads<Scalar>& loads, Scalar reference_peak,
                      std::size_t wheel, FrictionMeasurement<Scalar>& m) const {
    const TyreForces<SlipJet<Scalar>> fbar =
        normalised_forces_with_slopes(tyre_, slips.slip_ratio[wheel], slips.slip_angle[wheel],
                                      loads.normal_force[wheel], calibration_.normaliser, reference_peak);
    const SlipSensitivity<Scalar>& d = slips.sensitivity[wheel];
    const auto per_velocity = [](const SlipJet<Scalar>& force, Scalar kappa_per_v, Scalar alpha_per_v) {
      return force.d_kappa * kappa_per_v + force.d_alpha * alpha_per_v;
    };
    m.normalised_force[wheel] = {fbar.fx.value, fbar.fy.value};
    m.force_per_long_velocity[wheel] = {
        per_velocity(fbar.fx, d.kappa_per_long_velocity, d.alpha_per_long_velocity),
        per_velocity(fbar.fy, d.kappa_per_long_velocity, d.alpha_per_long_velocity)};
    m.force_per_lat_velocity[wheel] = {
        per_velocity(fbar.fx, d.kappa_per_lat_velocity, d.alpha_per_lat_velocity),
        per_velocity(fbar.fy, d.kappa_per_lat_velocity, d.alpha_per_lat_velocity)};
  }

  // The contact force from the wheel's spin equation J omega' = T - R_e F_x - M_r, when PT_WheelTorques
  // is present. The rolling resistance moment M_r = f_r Fz R_e acts on the wheel, not on the body: the
  // body feels it only as the slip at which the tyre produces F_x = -f_r Fz on a free-rolling wheel, so
  // the tyre model at the measured slip already carries it and the body force is mu Fbar alone.
  Measured<Scalar> wheel_force(const EstimatorInputs<Scalar>& in, std::size_t wheel, Scalar dt, bool usable,
                               Scalar normal_force) {
    const VehicleParams<Scalar>& vehicle = calibration_.vehicle;
    const Measured<Scalar> spin{in.wheel_speed[wheel].value / vehicle.rolling_radius,
                                in.wheel_speed[wheel].valid};
    const Measured<Scalar> spin_accel =
        wheel_accel_[wheel].update(spin, dt, calibration_.filter.wheel_accel_cutoff);
    const Measured<Scalar>& torque = in.wheel_torque[wheel];
    if (!usable || !torque.valid || !spin_accel.valid) {
      return {Scalar(0), false};
    }
    const Scalar rolling_resistance = math::sign(spin.value) * vehicle.rolling_resistance * normal_force;
    return {(torque.value - vehicle.wheel_inertia * spin_accel.value) / vehicle.rolling_radius -
                rolling_resistance,
            true};
  }

  static bool any(const PerWheel<bool>& flags) { return flags[0] || flags[1] || flags[2] || flags[3]; }

  // Where the tyres are used most this step: the model's utilisation |Fbar| / Fz of the most used
  // wheel (the step's excitation) and its weighted Kiencke resultant slip (shape_ambiguity.hpp). A wheel
  // without usable slips has no normalised force.
  struct OperatingPoint {
    Scalar utilisation = Scalar(0);
    Scalar resultant_slip = Scalar(0);
  };
  OperatingPoint most_used_wheel(const FrictionMeasurement<Scalar>& m,
                                 const WheelSlips<Scalar>& slips) const {
    OperatingPoint point;
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      const TyreForces<Scalar>& f = m.normalised_force[wheel];
      const Scalar load = m.normal_force[wheel];
      if (!m.slips_usable[wheel] || !(load > Scalar(0))) {
        continue;
      }
      const Scalar utilisation = math::sqrt(f.fx * f.fx + f.fy * f.fy) / load;
      if (utilisation > point.utilisation) {
        const KienckeSlip<Scalar> weighted{slips.kiencke_long[wheel],
                                           cornering_weight_ * slips.kiencke_lat[wheel]};
        point = {utilisation, resultant_slip(weighted)};
      }
    }
    return point;
  }

  static EstimateSource source(const FrictionStepResult<Scalar>& learned) {
    if (!learned.updated) {
      return EstimateSource::kPriorOrHeld;
    }
    const bool longitudinal = any(learned.excited_x);
    const bool lateral = any(learned.excited_y);
    if (longitudinal && lateral) {
      return EstimateSource::kCombined;
    }
    return longitudinal ? EstimateSource::kLongitudinal : EstimateSource::kLateral;
  }

  // Exponential average of NIS / dof over the steps with an update attempt (gate rejections included:
  // they are the strongest evidence of an inconsistent model).
  void note_consistency(const FrictionStepResult<Scalar>& learned, Scalar dt) {
    if (!(learned.nis_dof > Scalar(0)) || !math::is_finite(learned.nis)) {
      return;
    }
    const Scalar blend = math::min(dt / calibration_.status.nis_window_time, Scalar(1));
    mean_nis_ += blend * (learned.nis / learned.nis_dof - mean_nis_);
  }

  void note_filter_health(const FrictionStepResult<Scalar>& learned) {
    const UkfStatus& s = learned.status;
    const bool fault = s.has(UkfFlag::kCholeskyFailed) || s.has(UkfFlag::kCovarianceReset) ||
                       s.has(UkfFlag::kNonFiniteResult) || s.has(UkfFlag::kResetSuppressed);
    if (fault) {
      fault_steps_left_ = calibration_.status.fault_recovery_steps;
    } else if (fault_steps_left_ > 0u) {
      --fault_steps_left_;
    }
    output_.filter_resets = friction_.counters().covariance_resets + friction_.reinflations();
  }

  void publish_estimate(const WheelSlips<Scalar>& slips, const WheelLoads<Scalar>& loads, Scalar dt) {
    PerWheel<WheelFusionInput<Scalar>> wheels{};
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      wheels[wheel].slip_angle = slips.slip_angle[wheel];
      wheels[wheel].kiencke_long = slips.kiencke_long[wheel];
      wheels[wheel].kiencke_lat = slips.kiencke_lat[wheel];
      wheels[wheel].normal_force = loads.normal_force[wheel];
      wheels[wheel].informed_x = friction_.informed_x(wheel);
      wheels[wheel].informed_y = friction_.informed_y(wheel);
    }
    MU_PROFILE_SCOPE(kFusion);
    const FrictionState<Scalar>& x = friction_.state();
    const FusedEstimate<Scalar> fused = fuse(calibration_.fusion, calibration_.wheel_combination,
                                             adjacent_.selected(), x, friction_.covariance(), wheels);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      output_.mu_x[wheel] = x(mu_x_index(wheel));
      output_.mu_y[wheel] = x(mu_y_index(wheel));
      output_.wheel_informed[wheel] = wheels[wheel].informed();
      output_.optimal_slip[wheel] = fused.wheel[wheel].optimal_slip;
    }
    output_.has_estimate = fused.available && math::is_finite(fused.mu_peak) && math::is_finite(fused.sigma);
    if (!output_.has_estimate) {
      return;
    }
    output_.mu_peak = fused.mu_peak;
    const ShapeRatioRange<Scalar> shapes =
        shape_ratio_range(roads_, shape_point_.utilisation, shape_point_.resultant_slip, fused.mu_peak);
    output_.mu_lower = fused.mu_lower * shapes.low;
    // No road beyond the coefficients' box: a shape that needs one does not widen the bound past it.
    output_.mu_upper =
        math::min(fused.mu_upper * shapes.high, math::max(fused.mu_upper, calibration_.filter.state_max));
    output_.mu_x_opt = fused.mu_x_opt;
    output_.mu_y_opt = fused.mu_y_opt;
    output_.road_class = can_road_class(roads_[roads_.nearest(fused.mu_peak)].road.id);
    adjacent_.update(fused.mu_peak);
    band_inside_box_ =
        fused.mu_lower > calibration_.filter.state_min && fused.mu_upper < calibration_.filter.state_max;
    note_settling(fused, dt);
  }

  // The estimate's exponential average over nis_window_time, from its first value on. Settled: the
  // estimate lies within its own 90 % band around that average.
  void note_settling(const FusedEstimate<Scalar>& fused, Scalar dt) {
    if (!has_average_) {
      average_mu_ = fused.mu_peak;
      has_average_ = true;
    }
    average_mu_ +=
        math::min(dt / calibration_.status.nis_window_time, Scalar(1)) * (fused.mu_peak - average_mu_);
    settled_ = math::abs(fused.mu_peak - average_mu_) <= kNormalQuantile95<Scalar> * fused.sigma;
  }

  // `candidate` is what the inputs allow (Degraded, or Valid when they were fine); the rules in the
  // header comment refine it.
  void finish(EstimatorStatus candidate) {
    const Scalar band = output_.mu_upper - output_.mu_lower;
    // Valid is entered only on fresh evidence, a step whose update used excited coefficients, or kept for
    // an estimate that was Valid and has not been updated since (held through standstill or a Degraded
    // period). Time alone never makes an estimate Valid: a Converging estimate held at standstill
    // settles inside its band only because nothing moves it any more.
    const bool fresh_or_kept = informative_step_ || held_valid_;
    if (fault_steps_left_ > 0u) {
      output_.status = EstimatorStatus::kFault;
    } else if (candidate == EstimatorStatus::kDegraded) {
      output_.status = EstimatorStatus::kDegraded;
      output_.source = EstimateSource::kPriorOrHeld;
    } else if (!had_usable_inputs_) {
      output_.status = EstimatorStatus::kInit;
    } else if (!friction_.any_informed() || !output_.has_estimate) {
      output_.status = EstimatorStatus::kNotExcited;
      output_.has_estimate = false;
    } else if (!(band <= calibration_.status.valid_max_band_width) ||
               friction_.informed_time() < calibration_.status.min_informed_time ||
               !(mean_nis_ <= calibration_.status.max_mean_nis) || friction_.on_state_box() ||
               !band_inside_box_ || !settled_ || !fresh_or_kept) {
      output_.status = EstimatorStatus::kConverging;
    } else {
      output_.status = EstimatorStatus::kValid;
    }
    if (output_.status == EstimatorStatus::kValid) {
      held_valid_ = true;
    } else if (informative_step_ || output_.status == EstimatorStatus::kFault) {
      held_valid_ = false;  // updated (or faulted) since it was last Valid
    }
  }

  Calibration<Scalar> calibration_;
  TypicalRoadSet<Scalar> roads_;
  SelectedTyre<Scalar> tyre_;
  InputGuard<Scalar> guard_;
  MotionEstimator<Scalar> motion_;
  WheelKinematics<Scalar> kinematics_;
  Filter friction_;
  AdjacentRoadSelector<Scalar> adjacent_;
  Scalar cornering_weight_;
  OperatingPoint shape_point_{};  // of the last update: where the current information comes from
  FilteredDerivative yaw_accel_{};
  PerWheel<FilteredDerivative> wheel_accel_{};
  EstimatorOutput<Scalar> output_{};
  Scalar mean_nis_ = Scalar(1);  // starts at the consistent value: no evidence either way
  Scalar average_mu_ = Scalar(0);
  bool has_average_ = false;
  bool settled_ = false;
  bool band_inside_box_ = false;  // the fused 5..95 % band lies inside the coefficients' box
  std::uint32_t fault_steps_left_ = 0;
  std::uint32_t unusable_steps_ = 0;
  bool had_usable_inputs_ = false;
  bool informative_step_ = false;  // this step's update used excited coefficients
  bool held_valid_ = false;        // the estimate was Valid and nothing has updated it since
};

inline const char* to_string(EstimatorStatus status) {
  switch (status) {
    case EstimatorStatus::kInit:
      return "Init";
    case EstimatorStatus::kNotExcited:
      return "NotExcited";
    case EstimatorStatus::kConverging:
      return "Converging";
    case EstimatorStatus::kValid:
      return "Valid";
    case EstimatorStatus::kDegraded:
      return "Degraded";
    case EstimatorStatus::kFault:
      return "Fault";
  }
  return "?";
}

}  // namespace mu::est
