#pragma once
// Every vehicle, tyre and tuning parameter of the estimator in one struct, with units and defaults.
// The defaults describe the C-class car of docs/method.md section 5 on the Pacejka 2006 205/60R15 tyre; they
// are compiled into the target image, and the host can load a calibration file over them
// (hal/calibration_json.hpp). validate() is the single place that decides whether a calibration is
// usable, so the firmware can refuse a bad one before the estimator ever sees it.

#include <cstddef>
#include <cstdint>

#include "estimator/motion_estimator.hpp"
#include "estimator/normalisation.hpp"
#include "estimator/road_model.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/ukf.hpp"
#include "estimator/vehicle_model.hpp"

namespace mu::est {

enum class TyreSet : std::uint8_t {
  kPacejka2006 = 0,  // MF 5.2 / 2004, 205/60R15 91V, Pacejka (2006) Table A3.1 (docs/method.md 4.4), default
  kMf87 = 1,         // Bakker, Nyborg & Pacejka SAE 870421 a/b set (docs/method.md 4.2)
};

// Nominal load of both built-in sets [N]: FNOMIN of the 205/60R15 set; the SAE 870421 set is a
// passenger-car tyre of the same class, fitted around the same design load.
template <typename Scalar>
constexpr Scalar kTyreSetNominalLoad = static_cast<Scalar>(4000.0L);

// The values a physical parameter can take on a road vehicle, from a small city car or quadricycle to a
// heavy SUV or a 3.5 t van, with margin: a value outside is a unit mix-up or a typo (cg_height 540 for
// 540 mm), not a car, and the estimator's model would run on it without noticing. Closed, so a file
// can give a bound itself; NaN lies in none.
template <typename Scalar>
struct PlausibleRange {
  Scalar low;
  Scalar high;
  constexpr bool contains(Scalar value) const { return value >= low && value <= high; }
};

template <typename Scalar>
constexpr PlausibleRange<Scalar> plausible(long double low, long double high) {
  return PlausibleRange<Scalar>{math::lit<Scalar>(low), math::lit<Scalar>(high)};
}

// The ranges of VehicleParams (vehicle_model.hpp) and of the Calibration fields below; validate()
// checks each, first the fields one by one, then what they must satisfy together.
// vehicle.mass [kg]: a 400 kg quadricycle to a loaded 3.5 t van or a 4 t armoured SUV.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kMassRange = plausible<Scalar>(300.0L, 5000.0L);
// vehicle.yaw_inertia [kg m^2]: m k^2 with the radius of gyration k from 0.3 to 0.6 of the wheelbase,
// over the mass and wheelbase ranges.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kYawInertiaRange = plausible<Scalar>(50.0L, 40000.0L);
// vehicle.cg_to_front_axle + cg_to_rear_axle, the wheelbase [m]: a two-seat city car's 1.8 m to a
// long-wheelbase van's 4.3 m.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kWheelbaseRange = plausible<Scalar>(1.5L, 4.5L);
// vehicle.track_front, vehicle.track_rear [m]: a quadricycle's 1.1 m to a wide SUV's 1.8 m.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kTrackRange = plausible<Scalar>(0.9L, 2.2L);
// vehicle.cg_height [m]: a sports car's 0.4 m to a loaded high-roof van's 1.1 m.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kCgHeightRange = plausible<Scalar>(0.2L, 1.5L);
// vehicle.rolling_radius [m]: a 10-inch city-car wheel's 0.25 m to a 37-inch off-road tyre's 0.47 m.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kRollingRadiusRange = plausible<Scalar>(0.15L, 0.6L);
// vehicle.wheel_inertia [kg m^2]: one wheel with its share of the driveline, a city car's 13-inch steel
// wheel (about 0.4) to a van's twin rear wheels (about 5).
template <typename Scalar>
constexpr PlausibleRange<Scalar> kWheelInertiaRange = plausible<Scalar>(0.1L, 10.0L);
// vehicle.steering_ratio [-]: a sports car's quick rack (about 11) to a van's slow one (about 24).
template <typename Scalar>
constexpr PlausibleRange<Scalar> kSteeringRatioRange = plausible<Scalar>(8.0L, 30.0L);
// vehicle.rolling_resistance [-]: 0 leaves it out; road tyres take 0.006-0.015 on asphalt, up to about
// 0.03 on a rough road.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kRollingResistanceRange = plausible<Scalar>(0.0L, 0.05L);
// vehicle.aero_drag_area, C_d A [m^2]: a small efficient car's 0.45 to a high-roof van's 2.2.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kDragAreaRange = plausible<Scalar>(0.2L, 3.0L);
// vehicle.air_density [kg/m^3]: warm air on a 5000 m pass (0.74) to -40 degC at sea level (1.51).
template <typename Scalar>
constexpr PlausibleRange<Scalar> kAirDensityRange = plausible<Scalar>(0.7L, 1.6L);
// tyre.nominal_load [N]: a small city car's tyre (about 2 kN) to a heavy SUV's or van's (about 9 kN).
template <typename Scalar>
constexpr PlausibleRange<Scalar> kTyreNominalLoadRange = plausible<Scalar>(1000.0L, 15000.0L);
// tyre.slip_stiffness_scale, tyre.cornering_stiffness_scale [-]: road tyres' stiffness per unit peak
// force lies within a factor of two of the 205/60R15 set's (winter tyres softer, low-profile and SUV
// tyres stiffer; the plant's three cars: 0.93 to 1.43).
template <typename Scalar>
constexpr PlausibleRange<Scalar> kStiffnessScaleRange = plausible<Scalar>(0.5L, 2.0L);
// timing.nominal_dt [s]: the input frames (mu_ecu.dbc: ESC, SAS, PT, INS) come every 10 ms, so a
// shorter step sees one frame twice and the derivatives of the yaw rate and the wheel speeds alternate
// between 0 and twice their value; the per-wheel outputs (0x301-0x303) leave every 20 ms, so a longer
// step leaves them without a new estimate.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kNominalDtRange = plausible<Scalar>(0.01L, 0.02L);

// Together:
// cg_to_front_axle / wheelbase [-]: the CG lies between the axles, with 20 % to 80 % of the static load
// on the front axle (a rear-engined sports car about 40 %, a front-heavy saloon 62 %, a van loaded at
// the back 35 %).
template <typename Scalar>
constexpr PlausibleRange<Scalar> kCgPositionRange = plausible<Scalar>(0.2L, 0.8L);
// track_front / track_rear [-]: a road vehicle's axles differ by a few per cent, a van's with twin rear
// wheels by about 10 %.
template <typename Scalar>
constexpr PlausibleRange<Scalar> kTrackRatioRange = plausible<Scalar>(0.8L, 1.25L);
// 2 rolling_radius / wheelbase [-]: the front and the rear wheel of one side must not meet, with room
// for the body between them (a two-seat city car 0.3, an off-road SUV on 40-inch tyres 0.42), and no
// road vehicle rolls on wheels that small for its length (a long-wheelbase van on 15-inch ones 0.15).
template <typename Scalar>
constexpr PlausibleRange<Scalar> kWheelDiameterToWheelbaseRange = plausible<Scalar>(0.1L, 0.5L);
// And timing.nominal_dt within [motion.dt_min, motion.dt_max] (validate()).

// How equation (36) turns the per-wheel (mu_x, mu_y) into one mu_peak (docs/method.md section 3).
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
  Scalar initial_mu = math::lit<Scalar>(0.5L);        // x0 of all 8 states [-] (docs/method.md 6.2)
  Scalar initial_variance = math::lit<Scalar>(0.1L);  // P0 diagonal [-^2]
  // Random walk of the peak coefficients per 10 ms step [-^2]: about 0.1 / sqrt(s) of drift, so a step
  // in mu is followed within a second while noise does not move a converged estimate.
  Scalar process_noise = math::lit<Scalar>(1e-5L);
  Scalar state_min = math::lit<Scalar>(0.05L);  // box on every state [-] (docs/method.md 6.1)
  Scalar state_max = math::lit<Scalar>(1.5L);
  Scalar variance_min = math::lit<Scalar>(1e-6L);  // diag(P) floor [-^2] (docs/background.md 8.5)
  Scalar variance_max = math::lit<Scalar>(0.25L);  // diag(P) ceiling [-^2]
  // Variance bound for a state that is not excited, enforced by a zero-innovation pseudo-observation
  // (docs/background.md 8.1); only the baseline's independent coefficients need it (host_sim/baseline).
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
  // And the slip itself must be large enough (docs/method.md 6.1: |kappa| 0.005, |alpha| 0.3 deg): the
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

// Plausibility limits on the conditioned inputs (docs/background.md 8.3): a value outside them, a jump larger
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
  // The plausible ranges of these and of the vehicle's fields are the k...Range constants above.
  Scalar tyre_nominal_load = kTyreSetNominalLoad<Scalar>;
  // The car's tyre's slip and cornering stiffness per unit peak force at its nominal load, relative to
  // the set's (MF 2006 lambda_Kx, lambda_Ky; tyre_model.hpp) [-]. The 205/60R15 set: 17.8 and 11.6 per
  // unit slip and per radian.
  Scalar tyre_slip_stiffness_scale = Scalar(1);
  Scalar tyre_cornering_stiffness_scale = Scalar(1);
  Normaliser normaliser = Normaliser::kMfOwnPeak;
  // Typical roads for the adjacent-road selection and the road class: bit (1 << RoadId) per road.
  // Default: the six of the paper, without dry cobblestone (docs/method.md 1.3).
  std::uint8_t typical_roads = kDefaultTypicalRoads;
  Scalar adjacent_road_margin = math::lit<Scalar>(0.05L);  // hysteresis of the adjacent road [-]
  Scalar lateral_weight_ks = Scalar(1);                    // Kiencke k_S (docs/method.md 1.2) [-]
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
      static_cast<void>(set.add(burckhardt_road<Scalar>(road)));  // distinct ids, at most kCapacity
    }
  }
  return set;
}

// What is wrong with a calibration; kNone when it is usable. The names match the calibration file's
// field paths so that a loader can report them.
enum class CalibrationError : std::uint8_t {
  kNone,
  kVehicleMass,
  kYawInertia,
  kWheelbase,
  kTrackFront,
  kTrackRear,
  kCgHeight,
  kRollingRadius,
  kWheelInertia,
  kSteeringRatio,
  kRollingResistance,
  kDragArea,
  kAirDensity,
  kCgPosition,
  kTrackRatio,
  kWheelSize,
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
  kTimeStepClamped,
  kTyreNominalLoad,
  kSlipStiffnessScale,
  kCorneringStiffnessScale,
};

// The first problem of a calibration. For a range check it also carries the value checked (in the
// field's unit, or the ratio of a check between fields) and the range it left, so that a loader can
// show both.
template <typename Scalar>
struct CalibrationFinding {
  CalibrationError error = CalibrationError::kNone;
  bool ranged = false;
  Scalar value = Scalar(0);
  PlausibleRange<Scalar> range{Scalar(0), Scalar(0)};
};

template <typename Scalar>
struct RangeCheck {
  CalibrationError error;
  Scalar value;
  PlausibleRange<Scalar> range;
};

// The first of `checks` whose value is outside its range; kNone when there is none.
template <typename Scalar, std::size_t N>
CalibrationFinding<Scalar> first_out_of_range(const RangeCheck<Scalar> (&checks)[N]) {
  for (const RangeCheck<Scalar>& check : checks) {
    if (!check.range.contains(check.value)) {
      return CalibrationFinding<Scalar>{check.error, true, check.value, check.range};
    }
  }
  return CalibrationFinding<Scalar>{};
}

template <typename Scalar>
inline constexpr std::uint8_t kDefaultTypicalRoadsPlusCobblestone = static_cast<std::uint8_t>(
    Calibration<Scalar>::kDefaultTypicalRoads | Calibration<Scalar>::road_bit(RoadId::kDryCobblestone));

template <typename Scalar>
bool positive(Scalar value) {
  return math::is_finite(value) && value > Scalar(0);
}

// The physical parameters one by one; a range excludes NaN and the infinities.
template <typename Scalar>
CalibrationFinding<Scalar> check_physical_ranges(const Calibration<Scalar>& c) {
  const VehicleParams<Scalar>& v = c.vehicle;
  const RangeCheck<Scalar> checks[] = {
      {CalibrationError::kVehicleMass, v.mass, kMassRange<Scalar>},
      {CalibrationError::kYawInertia, v.yaw_inertia, kYawInertiaRange<Scalar>},
      {CalibrationError::kWheelbase, wheelbase(v), kWheelbaseRange<Scalar>},
      {CalibrationError::kTrackFront, v.track_front, kTrackRange<Scalar>},
      {CalibrationError::kTrackRear, v.track_rear, kTrackRange<Scalar>},
      {CalibrationError::kCgHeight, v.cg_height, kCgHeightRange<Scalar>},
      {CalibrationError::kRollingRadius, v.rolling_radius, kRollingRadiusRange<Scalar>},
      {CalibrationError::kWheelInertia, v.wheel_inertia, kWheelInertiaRange<Scalar>},
      {CalibrationError::kSteeringRatio, v.steering_ratio, kSteeringRatioRange<Scalar>},
      {CalibrationError::kRollingResistance, v.rolling_resistance, kRollingResistanceRange<Scalar>},
      {CalibrationError::kDragArea, c.aero_drag_area, kDragAreaRange<Scalar>},
      {CalibrationError::kAirDensity, c.air_density, kAirDensityRange<Scalar>},
      {CalibrationError::kTimeStep, c.nominal_dt, kNominalDtRange<Scalar>},
      {CalibrationError::kTyreNominalLoad, c.tyre_nominal_load, kTyreNominalLoadRange<Scalar>},
      {CalibrationError::kSlipStiffnessScale, c.tyre_slip_stiffness_scale, kStiffnessScaleRange<Scalar>},
      {CalibrationError::kCorneringStiffnessScale, c.tyre_cornering_stiffness_scale,
       kStiffnessScaleRange<Scalar>},
  };
  return first_out_of_range(checks);
}

// What the vehicle's dimensions must satisfy together. Only called once each lies in its range, so no
// ratio divides by zero.
template <typename Scalar>
CalibrationFinding<Scalar> check_proportions(const Calibration<Scalar>& c) {
  const VehicleParams<Scalar>& v = c.vehicle;
  const Scalar length = wheelbase(v);
  const RangeCheck<Scalar> checks[] = {
      {CalibrationError::kCgPosition, v.cg_to_front_axle / length, kCgPositionRange<Scalar>},
      {CalibrationError::kTrackRatio, v.track_front / v.track_rear, kTrackRatioRange<Scalar>},
      {CalibrationError::kWheelSize, Scalar(2) * v.rolling_radius / length,
       kWheelDiameterToWheelbaseRange<Scalar>},
  };
  return first_out_of_range(checks);
}

// The first problem of `c`, with what a loader needs to describe it; validate() is its error alone.
template <typename Scalar>
CalibrationFinding<Scalar> diagnose(const Calibration<Scalar>& c) {
  using Finding = CalibrationFinding<Scalar>;
  const Finding ranges = check_physical_ranges(c);
  if (ranges.error != CalibrationError::kNone) {
    return ranges;
  }
  const Finding proportions = check_proportions(c);
  if (proportions.error != CalibrationError::kNone) {
    return proportions;
  }
  const VehicleParams<Scalar>& v = c.vehicle;
  if (!positive(v.slip_speed_floor) || !positive(v.low_speed_enter_below) ||
      !(v.low_speed_enter_below < v.low_speed_exit_above)) {
    return Finding{CalibrationError::kLowSpeedMode};
  }
  if (!positive(v.min_wheel_load) || !(v.roll_stiffness_front_share >= Scalar(0)) ||
      !(v.roll_stiffness_front_share <= Scalar(1))) {
    return Finding{CalibrationError::kLoadTransfer};
  }
  const MotionEstimatorParams<Scalar>& motion = c.motion;
  if (!positive(motion.dt_min) || !(motion.dt_min < motion.dt_max) ||
      !positive(motion.max_front_steer_angle) || !positive(motion.ins_lat_velocity_sd) ||
      !(motion.max_front_steer_angle < math::lit<Scalar>(1.5707963267948966L))) {
    return Finding{CalibrationError::kMotion};
  }
  // The nominal step is what the estimator takes every cycle; a clamp that excludes it would integrate
  // every regular step with another dt than the one it took.
  const PlausibleRange<Scalar> clamp{motion.dt_min, motion.dt_max};
  if (!clamp.contains(c.nominal_dt)) {
    return Finding{CalibrationError::kTimeStepClamped, true, c.nominal_dt, clamp};
  }
  constexpr std::uint8_t kAllRoads = static_cast<std::uint8_t>(kDefaultTypicalRoadsPlusCobblestone<Scalar>);
  if ((c.typical_roads & static_cast<std::uint8_t>(~kAllRoads)) != 0u || typical_roads(c).size() < 2u) {
    return Finding{CalibrationError::kTypicalRoads};
  }
  const FilterTuning<Scalar>& f = c.filter;
  if (!positive(f.process_noise) || !positive(f.accel_noise) || !positive(f.yaw_accel_noise) ||
      !positive(f.long_velocity_error_sd) || !positive(f.lat_velocity_error_sd) ||
      !positive(f.long_velocity_drift) || !positive(f.lat_velocity_drift) ||
      !positive(f.velocity_error_floor) || !(f.long_velocity_error_rel >= Scalar(0)) ||
      !(f.lat_velocity_error_rel >= Scalar(0)) || !positive(f.coefficient_deviation_sd) ||
      !positive(f.coefficient_deviation_noise) || !positive(f.wheel_force_noise) ||
      !positive(f.initial_variance) || !positive(f.yaw_accel_cutoff) || !positive(f.wheel_accel_cutoff)) {
    return Finding{CalibrationError::kFilterNoise};
  }
  if (!positive(f.state_min) || !(f.state_min < f.state_max) || !(f.initial_mu >= f.state_min) ||
      !(f.initial_mu <= f.state_max) || !positive(f.variance_min) || !(f.variance_min < f.variance_max) ||
      !(f.unexcited_variance_bound > f.variance_min) || !(f.unexcited_variance_bound <= f.variance_max)) {
    return Finding{CalibrationError::kFilterBounds};
  }
  if (!sigma_weights_valid(kFrictionStates, f.ukf_alpha, f.ukf_beta, f.ukf_kappa)) {
    return Finding{CalibrationError::kSigmaPoints};
  }
  if (!positive(c.excitation.min_utilisation) || !positive(c.excitation.min_speed) ||
      !positive(c.excitation.release_fraction) || !(c.excitation.release_fraction <= Scalar(1)) ||
      !(c.excitation.min_slip_ratio >= Scalar(0)) || !(c.excitation.min_slip_angle >= Scalar(0))) {
    return Finding{CalibrationError::kExcitation};
  }
  if (!positive(c.status.valid_max_band_width) || !(c.status.min_informed_time >= Scalar(0)) ||
      !positive(c.status.max_mean_nis) || !positive(c.status.nis_window_time)) {
    return Finding{CalibrationError::kStatus};
  }
  if (c.limits.frozen_steps < 1u || !positive(c.limits.max_abs_accel) ||
      !positive(c.limits.max_abs_yaw_rate) || !positive(c.limits.max_abs_steer) ||
      !positive(c.limits.max_wheel_speed)) {
    return Finding{CalibrationError::kInputLimits};
  }
  return Finding{};
}

template <typename Scalar>
CalibrationError validate(const Calibration<Scalar>& c) {
  return diagnose(c).error;
}

// What a CalibrationError concerns; for a range check the loader adds the value and the range.
inline const char* to_string(CalibrationError error) {
  switch (error) {
    case CalibrationError::kNone:
      return "ok";
    case CalibrationError::kVehicleMass:
      return "vehicle mass implausible for a road vehicle";
    case CalibrationError::kYawInertia:
      return "yaw inertia implausible for a road vehicle";
    case CalibrationError::kWheelbase:
      return "wheelbase (cg_to_front_axle + cg_to_rear_axle) implausible for a road vehicle";
    case CalibrationError::kTrackFront:
      return "front track implausible for a road vehicle";
    case CalibrationError::kTrackRear:
      return "rear track implausible for a road vehicle";
    case CalibrationError::kCgHeight:
      return "CG height implausible for a road vehicle";
    case CalibrationError::kRollingRadius:
      return "rolling radius implausible for a road vehicle's wheel";
    case CalibrationError::kWheelInertia:
      return "wheel inertia implausible for a road vehicle's wheel";
    case CalibrationError::kSteeringRatio:
      return "steering ratio implausible for a road vehicle";
    case CalibrationError::kRollingResistance:
      return "rolling resistance coefficient implausible for a road tyre";
    case CalibrationError::kDragArea:
      return "drag area C_d A implausible for a road vehicle";
    case CalibrationError::kAirDensity:
      return "air density implausible on a road";
    case CalibrationError::kCgPosition:
      return "the CG must lie between the axles (cg_to_front_axle / wheelbase)";
    case CalibrationError::kTrackRatio:
      return "front and rear track out of proportion (track_front / track_rear)";
    case CalibrationError::kWheelSize:
      return "wheels too large for the wheelbase (2 rolling_radius / wheelbase)";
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
      return "nominal time step must lie between the 10 ms input and the 20 ms output frame cycles";
    case CalibrationError::kTimeStepClamped:
      return "nominal time step must lie within the motion dt clamp [dt_min, dt_max]";
    case CalibrationError::kTyreNominalLoad:
      return "tyre nominal load implausible for a road vehicle's tyre";
    case CalibrationError::kSlipStiffnessScale:
      return "tyre slip stiffness scale implausible for road tyres";
    case CalibrationError::kCorneringStiffnessScale:
      return "tyre cornering stiffness scale implausible for road tyres";
  }
  return "unknown calibration error";
}

}  // namespace mu::est
