#pragma once
// Every vehicle, tyre and tuning parameter of the estimator in one struct, with units and defaults.
// The defaults describe the C-class car of method.md section 5 on the Pacejka 2006 205/60R15 tyre; they
// are compiled into the target image, and the host can load a calibration file over them
// (hal/calibration_json.hpp). validate() is the single place that decides whether a calibration is
// usable, so the firmware can refuse a bad one before the estimator ever sees it.

#include <cstdint>

#include "estimator/motion_estimator.hpp"
#include "estimator/normalisation.hpp"
#include "estimator/road_model.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/ukf.hpp"
#include "estimator/vehicle_model.hpp"

namespace mu::est {

enum class TyreSet : std::uint8_t {
  kPacejka2006 = 0,  // MF 5.2 / 2004, 205/60R15 91V, Pacejka (2006) Table A3.1 (method.md 4.4), default
  kMf87 = 1,         // Bakker, Nyborg & Pacejka SAE 870421 a/b set (method.md 4.2)
};

// Nominal load of both built-in sets [N]: FNOMIN of the 205/60R15 set; the SAE 870421 set is a
// passenger-car tyre of the same class, fitted around the same design load.
template <typename Scalar>
constexpr Scalar kTyreSetNominalLoad = static_cast<Scalar>(4000.0L);
// A road vehicle's tyre: from a small city car's (about 2 kN) to a heavy SUV's or van's (about 9 kN),
// with margin [N].
template <typename Scalar>
constexpr Scalar kMinTyreNominalLoad = static_cast<Scalar>(1000.0L);
template <typename Scalar>
constexpr Scalar kMaxTyreNominalLoad = static_cast<Scalar>(15000.0L);

// How equation (36) turns the per-wheel (mu_x, mu_y) into one mu_peak (method.md section 3).
enum class FusionMode : std::uint8_t {
  kPeakAreaAtSlipAngle = 0,  // candidate A: reachable peak of the adjacent road at the current alpha
  kSlipWeighted = 1,         // candidate B: weights s_L^2 / s_res^2 and s_S^2 / s_res^2
  kInverseVariance = 2,      // candidate C: weighting by the filter's posterior variances
  // Every informed coefficient (both directions, every wheel) is an estimate of the road's peak: their
  // generalised least-squares mean under the filter's covariance (default, fusion.hpp).
  kInformationWeighted = 3,
};

// How the four per-wheel values are combined into the vehicle-level value.
enum class WheelCombination : std::uint8_t {
  kLoadWeighted = 0,  // sum Fz_ij mu_ij / sum Fz_ij over the informed wheels (default)
  kMean = 1,          // plain mean over the informed wheels
};

template <typename Scalar>
struct FilterTuning {
  Scalar initial_mu = math::lit<Scalar>(0.5L);        // x0 of all 8 states [-] (method.md 6.2)
  Scalar initial_variance = math::lit<Scalar>(0.1L);  // P0 diagonal [-^2]
  // Random walk of the peak coefficients per 10 ms step [-^2]: about 0.1 / sqrt(s) of drift, so a step
  // in mu is followed within a second while noise does not move a converged estimate.
  Scalar process_noise = math::lit<Scalar>(1e-5L);
  Scalar state_min = math::lit<Scalar>(0.05L);  // box on every state [-] (method.md 6.1)
  Scalar state_max = math::lit<Scalar>(1.5L);
  Scalar variance_min = math::lit<Scalar>(1e-6L);  // diag(P) floor [-^2] (lessons.md section 3 row 4)
  Scalar variance_max = math::lit<Scalar>(0.25L);  // diag(P) ceiling [-^2]
  // Variance bound for a state that is not excited, enforced by a zero-innovation pseudo-observation
  // (lessons.md 2.1 #2); only the baseline's independent coefficients need it (host_sim/baseline).
  Scalar unexcited_variance_bound = math::lit<Scalar>(0.05L);
  // Spread of one coefficient about the road's peak [-] (prior), and its random walk per 10 ms step
  // [-^2] (friction_filter.hpp, tied_coefficients): initial_variance and process_noise are the road's.
  Scalar coefficient_deviation_sd = math::lit<Scalar>(0.05L);
  Scalar coefficient_deviation_noise = math::lit<Scalar>(1e-7L);
  // The errors of the pre-estimated body velocities (friction_filter.hpp): their spread when nothing
  // observes them (prior and bound) [m/s], and their random walk [m/s per sqrt(s)], which stands for
  // the integrated a_x and a_y offsets that the pre-estimate has not learned.
  Scalar long_velocity_error_sd = math::lit<Scalar>(0.15L);
  Scalar lat_velocity_error_sd = math::lit<Scalar>(0.15L);
  Scalar long_velocity_drift = math::lit<Scalar>(0.05L);
  Scalar lat_velocity_drift = math::lit<Scalar>(0.05L);
  // How large the pre-estimate's errors can be, so the filter's velocity errors are held within them
  // (friction_filter.hpp, bound_velocity_error): a floor for quantisation and noise [m/s] plus
  //   v_x while it tracks the wheels: the slip of its reference wheels (a driven wheel, the free-rolling
  //       slip of the tyre's offsets and rolling resistance), a fraction of |v_x|; while the wheels
  //       slip, a_x integration carries v_x and only the drift above bounds its growth;
  //   v_y from the single-track model: a fraction of the rear axle's slip velocity v_y - b r, the part
  //       of v_y that the model's cornering stiffness decides (b r is kinematics); from INS_Vy the
  //       INS's own accuracy (motion.ins_lat_velocity_sd).
  Scalar velocity_error_floor = math::lit<Scalar>(0.02L);
  Scalar long_velocity_error_rel = math::lit<Scalar>(0.005L);
  Scalar lat_velocity_error_rel = math::lit<Scalar>(0.3L);
  Scalar accel_noise = math::lit<Scalar>(0.15L);         // sigma of a_x and a_y, incl. model error [m/s^2]
  Scalar yaw_accel_noise = math::lit<Scalar>(0.5L);      // sigma of the differentiated yaw rate [rad/s^2]
  Scalar wheel_force_noise = math::lit<Scalar>(150.0L);  // sigma of Fx from wheel dynamics [N]
  Scalar yaw_accel_cutoff = math::lit<Scalar>(10.0L);    // low-pass of the yaw-rate derivative [Hz]
  Scalar wheel_accel_cutoff = math::lit<Scalar>(10.0L);  // low-pass of the wheel-speed derivative [Hz]
  Scalar ukf_alpha = Scalar(1);  // sigma-point scaling safe in float32 (estimator/ukf.hpp)
  Scalar ukf_beta = Scalar(2);
  Scalar ukf_kappa = Scalar(0);
  std::uint32_t reset_min_interval_steps = 100;  // at most one covariance reset per second
};

template <typename Scalar>
struct ExcitationTuning {
  // A coefficient is observable only while its normalised force |Fbar| / Fz (1 at the tyre's own peak)
  // exceeds this; below it, the state is held. 0.05 is about kappa = 0.003 or alpha = 0.2 deg.
  Scalar min_utilisation = math::lit<Scalar>(0.05L);
  // And the slip itself must be large enough (method.md 6.1: |kappa| 0.005, |alpha| 0.3 deg): the
  // offsets of the tyre model (ply steer, slip-induced side force) produce small forces at zero slip
  // that say nothing about the road, and a slip angle of a few hundredths of a degree is below what
  // the v_y pre-estimate can resolve.
  Scalar min_slip_ratio = math::lit<Scalar>(0.005L);    // [-]
  Scalar min_slip_angle = math::lit<Scalar>(0.00524L);  // [rad] (0.3 deg)
  Scalar min_speed = math::lit<Scalar>(3.0L);           // no update below this |v_x| [m/s]
  // Hysteresis: an excited coefficient stays excited until its utilisation or slip falls below this
  // fraction of the thresholds above, so slip noise around a threshold does not toggle the update (and
  // pick the noise-inflated samples), and builds whose last bits differ do not decide differently.
  Scalar release_fraction = math::lit<Scalar>(0.8L);  // (0, 1]
};

template <typename Scalar>
struct StatusTuning {
  // Valid needs the 5 %..95 % band to be at most this wide [-] and at least min_informed_time of
  // excitation since the last reset [s].
  Scalar valid_max_band_width = math::lit<Scalar>(0.12L);
  Scalar min_informed_time = math::lit<Scalar>(0.3L);
  std::uint32_t fault_recovery_steps = 100;  // good steps after a numerical fault before leaving Fault
  // Consistency: the filter's NIS per degree of freedom, averaged over the recent updates (time
  // constant nis_window_time), must stay at most max_mean_nis for Valid. A consistent filter averages
  // 1; a model that does not describe the data (a slip error, another tyre) shows as a larger mean.
  Scalar max_mean_nis = math::lit<Scalar>(2.0L);
  Scalar nis_window_time = math::lit<Scalar>(1.0L);  // [s]
};

// Plausibility limits on the conditioned inputs (lessons.md 2.3): a value outside them, a jump larger
// than the rate limit in one step, or a value frozen bit-for-bit while driving makes the input unusable.
template <typename Scalar>
struct InputLimits {
  Scalar max_abs_accel = math::lit<Scalar>(20.0L);        // |a_x|, |a_y| [m/s^2]
  Scalar max_abs_yaw_rate = math::lit<Scalar>(2.5L);      // [rad/s]
  Scalar max_abs_steer = math::lit<Scalar>(12.6L);        // steering-wheel angle [rad] (720 deg)
  Scalar max_wheel_speed = math::lit<Scalar>(90.0L);      // [m/s]
  Scalar max_accel_step = math::lit<Scalar>(8.0L);        // change of a_x or a_y per step [m/s^2]
  Scalar max_yaw_rate_step = math::lit<Scalar>(0.5L);     // change of r per step [rad/s]
  Scalar max_wheel_speed_step = math::lit<Scalar>(3.0L);  // change of a wheel speed per step [m/s]
  std::uint32_t frozen_steps = 100;                       // identical values this long at speed = frozen
  Scalar frozen_min_speed = math::lit<Scalar>(5.0L);      // frozen check only above this speed [m/s]
};

template <typename Scalar>
struct Calibration {
  VehicleParams<Scalar> vehicle{};
  MotionEstimatorParams<Scalar> motion{};
  TyreSet tyre = TyreSet::kPacejka2006;
  // Nominal load F_z0 of the car's tyres [N] (tyre_model.hpp): the set is scaled to it by load similarity.
  Scalar tyre_nominal_load = kTyreSetNominalLoad<Scalar>;
  // The car's tyre's slip and cornering stiffness per unit peak force at its nominal load, relative to
  // the set's (MF 2006 lambda_Kx, lambda_Ky; tyre_model.hpp) [-]. The 205/60R15 set: 17.8 and 11.6 per
  // unit slip and per radian.
  Scalar tyre_slip_stiffness_scale = Scalar(1);
  Scalar tyre_cornering_stiffness_scale = Scalar(1);
  Normaliser normaliser = Normaliser::kMfOwnPeak;
  // Typical roads for the adjacent-road selection and the road class: bit (1 << RoadId) per road.
  // Default: the six of the paper, without dry cobblestone (method.md 1.3).
  std::uint8_t typical_roads = kDefaultTypicalRoads;
  Scalar adjacent_road_margin = math::lit<Scalar>(0.05L);  // hysteresis of the adjacent road [-]
  Scalar lateral_weight_ks = Scalar(1);                    // Kiencke k_S (method.md 1.2) [-]
  Scalar aero_drag_area = math::lit<Scalar>(0.66L);        // C_d A [m^2], removed from a_x before the update
  Scalar air_density = math::lit<Scalar>(1.2L);            // [kg/m^3]
  FusionMode fusion = FusionMode::kInformationWeighted;
  WheelCombination wheel_combination = WheelCombination::kLoadWeighted;
  FilterTuning<Scalar> filter{};
  ExcitationTuning<Scalar> excitation{};
  StatusTuning<Scalar> status{};
  InputLimits<Scalar> limits{};
  Scalar nominal_dt = math::lit<Scalar>(0.01L);  // estimator period [s]

  static constexpr std::uint8_t road_bit(RoadId id) {
    return static_cast<std::uint8_t>(1u << static_cast<unsigned>(id));
  }
  static constexpr std::uint8_t kDefaultTypicalRoads = static_cast<std::uint8_t>(
      road_bit(RoadId::kDryAsphalt) | road_bit(RoadId::kDryConcrete) | road_bit(RoadId::kWetAsphalt) |
      road_bit(RoadId::kWetCobblestone) | road_bit(RoadId::kSnow) | road_bit(RoadId::kIce));
};

// The typical road set a calibration selects.
template <typename Scalar>
TypicalRoadSet<Scalar> typical_roads(const Calibration<Scalar>& calibration) {
  TypicalRoadSet<Scalar> set;
  for (std::uint8_t id = 1; id <= static_cast<std::uint8_t>(RoadId::kDryCobblestone); ++id) {
    const RoadId road = static_cast<RoadId>(id);
    if ((calibration.typical_roads & Calibration<Scalar>::road_bit(road)) != 0u) {
      set.add(burckhardt_road<Scalar>(road));
    }
  }
  return set;
}

// What is wrong with a calibration; kNone when it is usable. The names match the calibration file's
// field paths so that a loader can report them.
enum class CalibrationError : std::uint8_t {
  kNone,
  kVehicleGeometry,
  kVehicleMass,
  kRollingRadius,
  kSteeringRatio,
  kLowSpeedMode,
  kLoadTransfer,
  kMotion,
  kTypicalRoads,
  kFilterNoise,
  kFilterBounds,
  kSigmaPoints,
  kExcitation,
  kStatus,
  kInputLimits,
  kTimeStep,
  kTyreNominalLoad,
};

template <typename Scalar>
inline constexpr std::uint8_t kDefaultTypicalRoadsPlusCobblestone = static_cast<std::uint8_t>(
    Calibration<Scalar>::kDefaultTypicalRoads | Calibration<Scalar>::road_bit(RoadId::kDryCobblestone));

template <typename Scalar>
bool positive(Scalar value) {
  return math::is_finite(value) && value > Scalar(0);
}

template <typename Scalar>
CalibrationError validate(const Calibration<Scalar>& c) {
  const VehicleParams<Scalar>& v = c.vehicle;
  if (!positive(v.cg_to_front_axle) || !positive(v.cg_to_rear_axle) || !positive(v.track_front) ||
      !positive(v.track_rear) || !positive(v.cg_height)) {
    return CalibrationError::kVehicleGeometry;
  }
  if (!positive(v.mass) || !positive(v.yaw_inertia) || !positive(v.wheel_inertia)) {
    return CalibrationError::kVehicleMass;
  }
  if (!positive(v.rolling_radius)) {
    return CalibrationError::kRollingRadius;
  }
  if (!positive(v.steering_ratio)) {
    return CalibrationError::kSteeringRatio;
  }
  if (!positive(v.slip_speed_floor) || !positive(v.low_speed_enter_below) ||
      !(v.low_speed_enter_below < v.low_speed_exit_above)) {
    return CalibrationError::kLowSpeedMode;
  }
  if (!positive(v.min_wheel_load) || !(v.roll_stiffness_front_share >= Scalar(0)) ||
      !(v.roll_stiffness_front_share <= Scalar(1))) {
    return CalibrationError::kLoadTransfer;
  }
  const MotionEstimatorParams<Scalar>& motion = c.motion;
  if (!positive(motion.dt_min) || !(motion.dt_min < motion.dt_max) ||
      !positive(motion.max_front_steer_angle) || !positive(motion.ins_lat_velocity_sd) ||
      !(motion.max_front_steer_angle < math::lit<Scalar>(1.5707963267948966L))) {
    return CalibrationError::kMotion;
  }
  constexpr std::uint8_t kAllRoads = static_cast<std::uint8_t>(kDefaultTypicalRoadsPlusCobblestone<Scalar>);
  if ((c.typical_roads & static_cast<std::uint8_t>(~kAllRoads)) != 0u || typical_roads(c).size() < 2u) {
    return CalibrationError::kTypicalRoads;
  }
  const FilterTuning<Scalar>& f = c.filter;
  if (!positive(f.process_noise) || !positive(f.accel_noise) || !positive(f.yaw_accel_noise) ||
      !positive(f.long_velocity_error_sd) || !positive(f.lat_velocity_error_sd) ||
      !positive(f.long_velocity_drift) || !positive(f.lat_velocity_drift) ||
      !positive(f.velocity_error_floor) || !(f.long_velocity_error_rel >= Scalar(0)) ||
      !(f.lat_velocity_error_rel >= Scalar(0)) || !positive(f.coefficient_deviation_sd) ||
      !positive(f.coefficient_deviation_noise) || !positive(f.wheel_force_noise) ||
      !positive(f.initial_variance) || !positive(f.yaw_accel_cutoff) || !positive(f.wheel_accel_cutoff)) {
    return CalibrationError::kFilterNoise;
  }
  if (!positive(f.state_min) || !(f.state_min < f.state_max) || !(f.initial_mu >= f.state_min) ||
      !(f.initial_mu <= f.state_max) || !positive(f.variance_min) || !(f.variance_min < f.variance_max) ||
      !(f.unexcited_variance_bound > f.variance_min) || !(f.unexcited_variance_bound <= f.variance_max)) {
    return CalibrationError::kFilterBounds;
  }
  if (!sigma_weights_valid(kFrictionStates, f.ukf_alpha, f.ukf_beta, f.ukf_kappa)) {
    return CalibrationError::kSigmaPoints;
  }
  if (!positive(c.excitation.min_utilisation) || !positive(c.excitation.min_speed) ||
      !positive(c.excitation.release_fraction) || !(c.excitation.release_fraction <= Scalar(1)) ||
      !(c.excitation.min_slip_ratio >= Scalar(0)) || !(c.excitation.min_slip_angle >= Scalar(0))) {
    return CalibrationError::kExcitation;
  }
  if (!positive(c.status.valid_max_band_width) || !(c.status.min_informed_time >= Scalar(0)) ||
      !positive(c.status.max_mean_nis) || !positive(c.status.nis_window_time)) {
    return CalibrationError::kStatus;
  }
  if (c.limits.frozen_steps < 1u || !positive(c.limits.max_abs_accel) ||
      !positive(c.limits.max_abs_yaw_rate) || !positive(c.limits.max_abs_steer) ||
      !positive(c.limits.max_wheel_speed)) {
    return CalibrationError::kInputLimits;
  }
  if (!positive(c.nominal_dt)) {
    return CalibrationError::kTimeStep;
  }
  if (!(c.tyre_nominal_load >= kMinTyreNominalLoad<Scalar>) ||
      !(c.tyre_nominal_load <= kMaxTyreNominalLoad<Scalar>)) {
    return CalibrationError::kTyreNominalLoad;
  }
  return CalibrationError::kNone;
}

inline const char* to_string(CalibrationError error) {
  switch (error) {
    case CalibrationError::kNone:
      return "ok";
    case CalibrationError::kVehicleGeometry:
      return "vehicle geometry (axle distances, tracks, CG height) must be positive";
    case CalibrationError::kVehicleMass:
      return "vehicle mass and inertias must be positive";
    case CalibrationError::kRollingRadius:
      return "rolling radius must be positive";
    case CalibrationError::kSteeringRatio:
      return "steering ratio must be positive";
    case CalibrationError::kLowSpeedMode:
      return "low-speed mode: slip speed floor must be positive and enter threshold below exit threshold";
    case CalibrationError::kLoadTransfer:
      return "load transfer: minimum wheel load must be positive, roll stiffness front share in [0, 1]";
    case CalibrationError::kMotion:
      return "motion pre-estimation: 0 < dt_min < dt_max and 0 < max front steer angle < 90 deg";
    case CalibrationError::kTypicalRoads:
      return "the typical road set needs at least two known roads";
    case CalibrationError::kFilterNoise:
      return "filter noise, initial variance and cut-off frequencies must be positive";
    case CalibrationError::kFilterBounds:
      return "filter bounds inconsistent (state box, initial mu, variance limits)";
    case CalibrationError::kSigmaPoints:
      return "UKF sigma-point parameters invalid: need alpha > 0 and alpha^2 (8 + kappa) > 0";
    case CalibrationError::kExcitation:
      return "excitation thresholds: utilisation and speed positive, slip thresholds not negative, "
             "release fraction in (0, 1]";
    case CalibrationError::kStatus:
      return "status: valid band width, mean NIS limit and NIS window must be positive, "
             "min informed time not negative";
    case CalibrationError::kInputLimits:
      return "input limits must be positive and frozen_steps at least 1";
    case CalibrationError::kTimeStep:
      return "nominal time step must be positive";
    case CalibrationError::kTyreNominalLoad:
      return "tyre nominal load must lie within 1 kN to 15 kN (a road vehicle's tyre)";
  }
  return "unknown calibration error";
}

}  // namespace mu::est
