#pragma once
// Powertrain and brakes between a driver's demand and the wheels: the drive torque split of the drive
// layout (open differentials, so each axle's torque is shared equally left and right), the front/rear
// brake balance, the ABS the plant applies to the requested brake torques and the traction control it
// applies to the requested drive torques.

#include <array>
#include <cstddef>

#include "plant/truth.hpp"
#include "plant/vehicle_params.hpp"

namespace mu::sim {

// Total drive torque at the wheels (signed, < 0 in reverse), limited by the maximum torque and by the
// maximum power at the given speed, and split over the driven wheels.
std::array<double, 4> split_drive_torque(const PlantVehicleParams& params, double total_torque, double speed);

// Total brake torque (>= 0) split by the brake balance, each wheel capped at its maximum.
std::array<double, 4> split_brake_torque(const PlantVehicleParams& params, double total_torque);

// Per-wheel slip control. Stateless: each plant step it computes, from the wheel's state at the start of
// the step, the brake torque that steers the braking slip to the target within the response time, and
// applies the smaller of that and the request. It acts on the true slip and force, i.e. it is an ideal
// ABS: it shows what holding the slip near the peak does, not how a production ABS estimates it.
class AntiLockBrakes {
 public:
  explicit AntiLockBrakes(const PlantVehicleParams& params);

  // requested: the driver's brake torque (>= 0); drive_torque: the drive torque this step;
  // longitudinal_acceleration: dvx/dt of the body, for the feed-forward of the wheel's own deceleration.
  double modulate(std::size_t wheel, double requested, double drive_torque, const WheelTruth& state,
                  double longitudinal_acceleration) const;

 private:
  AbsParams abs_;
  double radius_;
  double rolling_resistance_;
  std::array<double, 4> inertia_;
};

// Per-wheel drive-slip control, stateless and ideal like AntiLockBrakes: each plant step it computes the
// drive torque that steers the driving slip to the target within the response time and applies the
// smaller of that and the request.
class TractionControl {
 public:
  explicit TractionControl(const PlantVehicleParams& params);

  // requested: the driver's drive torque on this wheel (signed, < 0 in reverse); longitudinal_acceleration:
  // dvx/dt of the body, for the feed-forward of the wheel's own acceleration.
  double modulate(std::size_t wheel, double requested, const WheelTruth& state,
                  double longitudinal_acceleration) const;

 private:
  TractionControlParams tcs_;
  double radius_;
  double rolling_resistance_;
  std::array<double, 4> inertia_;
};

}  // namespace mu::sim
