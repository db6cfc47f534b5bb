#pragma once
// The truth plant: a two-track vehicle with more degrees of freedom than the estimator's 3-DOF model
// (docs/architecture.md 6.6; docs/method.md 7.2):
//   * planar body motion x, y, yaw, vx, vy, yaw rate, with aerodynamic drag;
//   * roll and pitch modes of the body (second order, stiffness and damping) that carry the load transfer;
//   * four wheel-spin equations J dw/dt = T_drive - T_brake - R Fx - T_rr, with the brake torque
//     opposing rotation and holding the wheel at standstill without chatter (it never exceeds the torque
//     that stops the wheel within a few milliseconds);
//   * a first-order contact-patch lag of kappa and alpha per wheel over the relaxation lengths, in the
//     deflection form that stays defined at standstill (Pacejka 2006, transient slip), plus a low-speed
//     damping force that fades out above a walking pace;
//   * tyre forces from the road mode and the road map under each wheel; an ideal ABS on the brake torque.
// Fixed-step RK4 at 1 ms. Deterministic: no clock, no randomness, ordered containers only.

#include <array>
#include <cstdint>
#include <vector>

#include "estimator/magic_formula.hpp"
#include "plant/powertrain.hpp"
#include "plant/road_map.hpp"
#include "plant/truth.hpp"
#include "plant/tyre.hpp"
#include "plant/vehicle_params.hpp"

namespace mu::sim {

inline constexpr double kPlantStepS = 1e-3;
inline constexpr std::int64_t kPlantStepUs = 1000;

class Plant {
 public:
  // Throws std::invalid_argument for implausible parameters or a non-finite initial state.
  Plant(const PlantVehicleParams& params, RoadMap road, RoadMode mode, const PlantInitialState& initial);

  // Advances by kPlantStepS with the command held over the step. Throws std::invalid_argument for a
  // non-finite command or a negative brake torque.
  void step(const DriverCommand& command);

  const PlantTruth& truth() const { return truth_; }
  const PlantVehicleParams& params() const { return params_; }
  const RoadMap& road() const { return road_; }
  RoadMode road_mode() const { return mode_; }

 private:
  struct WheelState {
    double omega;      // [rad/s]
    double kappa;      // contact-patch (transient) slip ratio
    double tan_alpha;  // tangent of the contact-patch (transient) slip angle
  };
  struct State {
    double x, y, yaw, vx, vy, yaw_rate;
    double roll, roll_rate, pitch, pitch_rate;
    double distance;
    std::array<WheelState, 4> wheel;
  };
  // What the wheels receive during one step: steer angle, drive torque and brake torque after the ABS.
  struct Inputs {
    double road_wheel_angle;
    std::array<double, 4> drive_torque;
    std::array<double, 4> brake_torque;
  };
  struct WheelVelocity;
  struct WheelForces;
  struct Evaluation;

  static State add_scaled(const State& state, const State& rate, double h);
  State initial_state(const PlantInitialState& initial) const;
  Inputs inputs_for(const DriverCommand& command) const;
  std::array<double, 4> wheel_loads(const State& state) const;
  static WheelVelocity centre_velocity(const State& state, double x, double y, double steer);
  WheelForces wheel_forces(const State& state, const Inputs& inputs, std::size_t wheel, double fz) const;
  TyreForce tyre_force(const WheelState& wheel, const WheelVelocity& centre, double fz,
                       std::size_t surface) const;
  Evaluation evaluate(const State& state, const Inputs& inputs) const;
  void publish(const DriverCommand& command, const Inputs& inputs);

  PlantVehicleParams params_;
  RoadMap road_;
  RoadMode mode_;
  est::MagicFormula2006<double> reference_tyre_;
  std::vector<SurfaceTyre> surface_tyres_;  // one per road surface, same order as the road map's
  AntiLockBrakes abs_;
  TractionControl tcs_;
  State state_;
  PlantTruth truth_;
};

}  // namespace mu::sim
