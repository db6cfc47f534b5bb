#include "plant/powertrain.hpp"

#include <algorithm>
#include <cmath>

namespace mu::sim {

namespace {

// Power limits the torque only above the speed where it would exceed the maximum torque; below 1 m/s
// the limit is not evaluated, so a start from rest gets the full torque.
constexpr double kPowerLimitMinSpeed = 1.0;  // [m/s]

double front_drive_share(const PlantVehicleParams& params) {
  switch (params.drive_layout) {
    case DriveLayout::kFrontWheelDrive:
      return 1.0;
    case DriveLayout::kRearWheelDrive:
      return 0.0;
    case DriveLayout::kAllWheelDrive:
      break;
  }
  return params.awd_front_share;
}

std::array<double, 4> split_by_axle(double total, double front_share) {
  const double front = 0.5 * front_share * total;
  const double rear = 0.5 * (1.0 - front_share) * total;
  return {front, front, rear, rear};
}

}  // namespace

std::array<double, 4> split_drive_torque(const PlantVehicleParams& params, double total_torque,
                                         double speed) {
  double limit = params.max_drive_torque;
  if (std::abs(speed) > kPowerLimitMinSpeed) {
    limit = std::min(limit, params.max_drive_power * params.rolling_radius / std::abs(speed));
  }
  return split_by_axle(std::clamp(total_torque, -limit, limit), front_drive_share(params));
}

std::array<double, 4> split_brake_torque(const PlantVehicleParams& params, double total_torque) {
  std::array<double, 4> torque = split_by_axle(std::max(total_torque, 0.0), params.brake_front_share);
  for (double& t : torque) {
    t = std::min(t, params.max_brake_torque);
  }
  return torque;
}

AntiLockBrakes::AntiLockBrakes(const PlantVehicleParams& params)
    : abs_(params.abs),
      radius_(params.rolling_radius),
      rolling_resistance_(params.rolling_resistance),
      inertia_{wheel_inertia(params, kFrontLeft), wheel_inertia(params, kFrontRight),
               wheel_inertia(params, kRearLeft), wheel_inertia(params, kRearRight)} {}

// Wheel spin along the direction of travel d: J d(d omega)/dt = d T_drive - T_brake - R d Fx - T_rr.
// The brake torque that keeps omega = v (1 - s*) / R on a decelerating car balances the tyre force, the
// drive and rolling-resistance torques and the wheel's own deceleration (feed-forward); the slip error
// is removed with the time constant response_time (the gain follows from ds/dt = -R/v d(omega)/dt).
double AntiLockBrakes::modulate(std::size_t wheel, double requested, double drive_torque,
                                const WheelTruth& state, double longitudinal_acceleration) const {
  const double speed = state.centre_speed_x;
  if (!abs_.enabled || !(requested > 0.0) || std::abs(speed) < abs_.min_speed) {
    return requested;
  }
  const double travel = speed < 0.0 ? -1.0 : 1.0;
  const double inertia = inertia_[wheel];
  const double braking_slip = -state.kappa * travel;
  const double wheel_deceleration_torque =
      inertia * longitudinal_acceleration * (1.0 - abs_.target_slip) / radius_;
  const double hold = travel * (drive_torque - radius_ * state.fx - wheel_deceleration_torque) -
                      rolling_resistance_ * state.fz * radius_;
  const double gain = inertia * std::abs(speed) / (radius_ * abs_.response_time);
  const double slip_limited = hold + gain * (abs_.target_slip - braking_slip);
  return std::clamp(slip_limited, 0.0, requested);
}

TractionControl::TractionControl(const PlantVehicleParams& params)
    : tcs_(params.traction_control),
      radius_(params.rolling_radius),
      rolling_resistance_(params.rolling_resistance),
      inertia_{wheel_inertia(params, kFrontLeft), wheel_inertia(params, kFrontRight),
               wheel_inertia(params, kRearLeft), wheel_inertia(params, kRearRight)} {}

// The same wheel-spin balance as AntiLockBrakes::modulate, solved for the drive torque that keeps
// omega = v (1 + s*) / R on an accelerating car (no brake torque while driving).
double TractionControl::modulate(std::size_t wheel, double requested, const WheelTruth& state,
                                 double longitudinal_acceleration) const {
  const double speed = state.centre_speed_x;
  const double travel = speed < 0.0 ? -1.0 : 1.0;
  const double along_travel = travel * requested;
  if (!tcs_.enabled || !(along_travel > 0.0) || std::abs(speed) < tcs_.min_speed) {
    return requested;
  }
  const double inertia = inertia_[wheel];
  const double driving_slip = state.kappa * travel;
  const double wheel_acceleration_torque =
      inertia * longitudinal_acceleration * (1.0 + tcs_.target_slip) / radius_;
  const double hold =
      travel * (radius_ * state.fx + wheel_acceleration_torque) + rolling_resistance_ * state.fz * radius_;
  const double gain = inertia * std::abs(speed) / (radius_ * tcs_.response_time);
  const double slip_limited = hold + gain * (tcs_.target_slip - driving_slip);
  return travel * std::clamp(slip_limited, 0.0, along_travel);
}

}  // namespace mu::sim
