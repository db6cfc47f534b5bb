#pragma once
// Field-by-field comparison of two calibrations, written out here independently of the loader's schema,
// and a calibration with every field moved off its default (used to prove each field is written and read).

#include <string>
#include <vector>

#include "estimator/calibration.hpp"

namespace mu::test {

// The comparison must name every field; the size (LP64 layout) trips when Calibration gains or loses one.
static_assert(sizeof(est::Calibration<double>) == 720, "Calibration changed: update compare_calibrations");

struct FieldComparison {
  std::size_t compared = 0;
  std::vector<std::string> differing;
};

#define MU_COMPARE_FIELD(name)           \
  do {                                   \
    ++result.compared;                   \
    if (!(a.name == b.name)) {           \
      result.differing.push_back(#name); \
    }                                    \
  } while (false)

template <typename Scalar>
FieldComparison compare_calibrations(const est::Calibration<Scalar>& a, const est::Calibration<Scalar>& b) {
  FieldComparison result;
  MU_COMPARE_FIELD(vehicle.mass);
  MU_COMPARE_FIELD(vehicle.yaw_inertia);
  MU_COMPARE_FIELD(vehicle.cg_to_front_axle);
  MU_COMPARE_FIELD(vehicle.cg_to_rear_axle);
  MU_COMPARE_FIELD(vehicle.track_front);
  MU_COMPARE_FIELD(vehicle.track_rear);
  MU_COMPARE_FIELD(vehicle.cg_height);
  MU_COMPARE_FIELD(vehicle.rolling_radius);
  MU_COMPARE_FIELD(vehicle.wheel_inertia);
  MU_COMPARE_FIELD(vehicle.steering_ratio);
  MU_COMPARE_FIELD(vehicle.rolling_resistance);
  MU_COMPARE_FIELD(vehicle.min_wheel_load);
  MU_COMPARE_FIELD(vehicle.use_roll_stiffness_split);
  MU_COMPARE_FIELD(vehicle.roll_stiffness_front_share);
  MU_COMPARE_FIELD(vehicle.slip_speed_floor);
  MU_COMPARE_FIELD(vehicle.low_speed_enter_below);
  MU_COMPARE_FIELD(vehicle.low_speed_exit_above);
  MU_COMPARE_FIELD(motion.dt_min);
  MU_COMPARE_FIELD(motion.dt_max);
  MU_COMPARE_FIELD(motion.accel_noise_density);
  MU_COMPARE_FIELD(motion.accel_offset_drift);
  MU_COMPARE_FIELD(motion.reference_noise);
  MU_COMPARE_FIELD(motion.initial_accel_offset_sd);
  MU_COMPARE_FIELD(motion.accel_offset_limit);
  MU_COMPARE_FIELD(motion.max_correction_rate);
  MU_COMPARE_FIELD(motion.slip_bridge_rate);
  MU_COMPARE_FIELD(motion.accel_mode_threshold);
  MU_COMPARE_FIELD(motion.slip_band_abs);
  MU_COMPARE_FIELD(motion.slip_band_rel);
  MU_COMPARE_FIELD(motion.max_wheel_only_rate);
  MU_COMPARE_FIELD(motion.max_front_steer_angle);
  MU_COMPARE_FIELD(motion.dead_reckoning_max_time);
  MU_COMPARE_FIELD(motion.lateral_leak_time);
  MU_COMPARE_FIELD(motion.ins_lat_velocity_sd);
  MU_COMPARE_FIELD(tyre);
  MU_COMPARE_FIELD(tyre_nominal_load);
  MU_COMPARE_FIELD(tyre_slip_stiffness_scale);
  MU_COMPARE_FIELD(tyre_cornering_stiffness_scale);
  MU_COMPARE_FIELD(normaliser);
  MU_COMPARE_FIELD(typical_roads);
  MU_COMPARE_FIELD(adjacent_road_margin);
  MU_COMPARE_FIELD(lateral_weight_ks);
  MU_COMPARE_FIELD(aero_drag_area);
  MU_COMPARE_FIELD(air_density);
  MU_COMPARE_FIELD(fusion);
  MU_COMPARE_FIELD(wheel_combination);
  MU_COMPARE_FIELD(filter.initial_mu);
  MU_COMPARE_FIELD(filter.initial_variance);
  MU_COMPARE_FIELD(filter.process_noise);
  MU_COMPARE_FIELD(filter.state_min);
  MU_COMPARE_FIELD(filter.state_max);
  MU_COMPARE_FIELD(filter.variance_min);
  MU_COMPARE_FIELD(filter.variance_max);
  MU_COMPARE_FIELD(filter.unexcited_variance_bound);
  MU_COMPARE_FIELD(filter.coefficient_deviation_sd);
  MU_COMPARE_FIELD(filter.coefficient_deviation_noise);
  MU_COMPARE_FIELD(filter.long_velocity_error_sd);
  MU_COMPARE_FIELD(filter.lat_velocity_error_sd);
  MU_COMPARE_FIELD(filter.long_velocity_drift);
  MU_COMPARE_FIELD(filter.lat_velocity_drift);
  MU_COMPARE_FIELD(filter.velocity_error_floor);
  MU_COMPARE_FIELD(filter.long_velocity_error_rel);
  MU_COMPARE_FIELD(filter.lat_velocity_error_rel);
  MU_COMPARE_FIELD(status.max_mean_nis);
  MU_COMPARE_FIELD(status.nis_window_time);
  MU_COMPARE_FIELD(filter.accel_noise);
  MU_COMPARE_FIELD(filter.yaw_accel_noise);
  MU_COMPARE_FIELD(filter.wheel_force_noise);
  MU_COMPARE_FIELD(filter.yaw_accel_cutoff);
  MU_COMPARE_FIELD(filter.wheel_accel_cutoff);
  MU_COMPARE_FIELD(filter.ukf_alpha);
  MU_COMPARE_FIELD(filter.ukf_beta);
  MU_COMPARE_FIELD(filter.ukf_kappa);
  MU_COMPARE_FIELD(filter.reset_min_interval_steps);
  MU_COMPARE_FIELD(excitation.min_utilisation);
  MU_COMPARE_FIELD(excitation.min_slip_ratio);
  MU_COMPARE_FIELD(excitation.min_slip_angle);
  MU_COMPARE_FIELD(excitation.min_speed);
  MU_COMPARE_FIELD(excitation.release_fraction);
  MU_COMPARE_FIELD(status.valid_max_band_width);
  MU_COMPARE_FIELD(status.min_informed_time);
  MU_COMPARE_FIELD(status.fault_recovery_steps);
  MU_COMPARE_FIELD(limits.max_abs_accel);
  MU_COMPARE_FIELD(limits.max_abs_yaw_rate);
  MU_COMPARE_FIELD(limits.max_abs_steer);
  MU_COMPARE_FIELD(limits.max_wheel_speed);
  MU_COMPARE_FIELD(limits.max_accel_step);
  MU_COMPARE_FIELD(limits.max_yaw_rate_step);
  MU_COMPARE_FIELD(limits.max_wheel_speed_step);
  MU_COMPARE_FIELD(limits.frozen_steps);
  MU_COMPARE_FIELD(limits.frozen_min_speed);
  MU_COMPARE_FIELD(nominal_dt);
  return result;
}

#undef MU_COMPARE_FIELD

inline std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) {
    text += (text.empty() ? "" : ", ") + name;
  }
  return text;
}

// Every field off its default and still valid. Thirds and sevenths give decimals that do not terminate,
// so a float or double written with too few digits would not read back to the same value.
template <typename Scalar>
est::Calibration<Scalar> every_field_changed() {
  using S = Scalar;
  est::Calibration<Scalar> c{};
  c.vehicle.mass = S(4600) / S(3);
  c.vehicle.yaw_inertia = S(1700.25);
  c.vehicle.cg_to_front_axle = S(1.1);
  c.vehicle.cg_to_rear_axle = S(12) / S(7);
  c.vehicle.track_front = S(1.6);
  c.vehicle.track_rear = S(1.58);
  c.vehicle.cg_height = S(0.5);
  c.vehicle.rolling_radius = S(0.3175);
  c.vehicle.wheel_inertia = S(1.2);
  c.vehicle.steering_ratio = S(15.5);
  c.vehicle.rolling_resistance = S(0.1) / S(7);
  c.vehicle.min_wheel_load = S(75);
  c.vehicle.use_roll_stiffness_split = true;
  c.vehicle.roll_stiffness_front_share = S(0.55);
  c.vehicle.slip_speed_floor = S(0.8);
  c.vehicle.low_speed_enter_below = S(1.2);
  c.vehicle.low_speed_exit_above = S(2) / S(0.9);
  c.motion.dt_min = S(0.002);
  c.motion.dt_max = S(0.05);
  c.motion.accel_noise_density = S(0.03);
  c.motion.accel_offset_drift = S(0.004);
  c.motion.reference_noise = S(0.04);
  c.motion.initial_accel_offset_sd = S(0.2);
  c.motion.accel_offset_limit = S(0.8);
  c.motion.max_correction_rate = S(2.5);
  c.motion.slip_bridge_rate = S(0.15);
  c.motion.accel_mode_threshold = S(0.25);
  c.motion.slip_band_abs = S(0.25);
  c.motion.slip_band_rel = S(0.04);
  c.motion.max_wheel_only_rate = S(12);
  c.motion.max_front_steer_angle = S(0.6);
  c.motion.dead_reckoning_max_time = S(0.4);
  c.motion.lateral_leak_time = S(0.8);
  c.motion.ins_lat_velocity_sd = S(0.03);
  c.tyre = est::TyreSet::kMf87;
  c.tyre_nominal_load = S(5200);
  c.tyre_slip_stiffness_scale = S(1.1);
  c.tyre_cornering_stiffness_scale = S(1.3);
  c.normaliser = est::Normaliser::kAdjacentRoadPeak;
  c.typical_roads =
      static_cast<std::uint8_t>(est::Calibration<Scalar>::road_bit(est::RoadId::kDryCobblestone) |
                                est::Calibration<Scalar>::road_bit(est::RoadId::kSnow) |
                                est::Calibration<Scalar>::road_bit(est::RoadId::kIce));
  c.adjacent_road_margin = S(0.04);
  c.lateral_weight_ks = S(0.9);
  c.aero_drag_area = S(0.7);
  c.air_density = S(1.225);
  c.fusion = est::FusionMode::kInverseVariance;
  c.wheel_combination = est::WheelCombination::kMean;
  c.filter.initial_mu = S(0.6);
  c.filter.initial_variance = S(0.2);
  c.filter.process_noise = S(2e-5) / S(3);
  c.filter.state_min = S(0.04);
  c.filter.state_max = S(1.4);
  c.filter.variance_min = S(2e-6);
  c.filter.variance_max = S(0.3);
  c.filter.unexcited_variance_bound = S(0.06);
  c.filter.coefficient_deviation_sd = S(0.2) / S(3);
  c.filter.coefficient_deviation_noise = S(2e-7) / S(3);
  c.filter.long_velocity_error_sd = S(0.5) / S(3);
  c.filter.lat_velocity_error_sd = S(0.4) / S(3);
  c.filter.long_velocity_drift = S(0.1) / S(3);
  c.filter.lat_velocity_drift = S(0.2) / S(3);
  c.filter.velocity_error_floor = S(0.1) / S(3);
  c.filter.long_velocity_error_rel = S(0.01) / S(3);
  c.filter.lat_velocity_error_rel = S(0.4) / S(3);
  c.status.max_mean_nis = S(7) / S(3);
  c.status.nis_window_time = S(2) / S(3);
  c.filter.accel_noise = S(0.2);
  c.filter.yaw_accel_noise = S(0.6);
  c.filter.wheel_force_noise = S(200);
  c.filter.yaw_accel_cutoff = S(8);
  c.filter.wheel_accel_cutoff = S(12);
  c.filter.ukf_alpha = S(0.9);
  c.filter.ukf_beta = S(1.5);
  c.filter.ukf_kappa = S(-1.5);
  c.filter.reset_min_interval_steps = 50;
  c.excitation.min_utilisation = S(0.06);
  c.excitation.min_slip_ratio = S(0.004);
  c.excitation.min_slip_angle = S(0.006);
  c.excitation.min_speed = S(2.5);
  c.excitation.release_fraction = S(0.7);
  c.status.valid_max_band_width = S(0.1);
  c.status.min_informed_time = S(0.4);
  c.status.fault_recovery_steps = 4000000000u;
  c.limits.max_abs_accel = S(18);
  c.limits.max_abs_yaw_rate = S(2.2);
  c.limits.max_abs_steer = S(12);
  c.limits.max_wheel_speed = S(80);
  c.limits.max_accel_step = S(7);
  c.limits.max_yaw_rate_step = S(0.4);
  c.limits.max_wheel_speed_step = S(2.5);
  c.limits.frozen_steps = 1;
  c.limits.frozen_min_speed = S(4);
  c.nominal_dt = S(0.04) / S(3);
  return c;
}

}  // namespace mu::test
