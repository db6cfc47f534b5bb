#pragma once
// Longitudinal driver parts: the speed profile to follow, the conversion of an acceleration demand into
// wheel torques (feed-forward over the car's equivalent mass and resistances, then the powertrain split or
// the brake balance), and the PI speed controller, which also holds the car at standstill with the brakes.

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "plant/truth.hpp"
#include "plant/vehicle_params.hpp"

namespace mu::sim {

// Target speed over time, piecewise linear between the points and held before the first and after the
// last. Negative speeds reverse.
class SpeedProfile {
 public:
  struct Point {
    double time_s;
    double speed;  // [m/s]
  };

  static SpeedProfile constant(double speed);
  static SpeedProfile ramp(double start_s, double start_speed, double end_s, double end_speed);
  // Throws std::invalid_argument for no points, non-finite values or times not strictly increasing.
  static SpeedProfile table(std::vector<Point> points);

  double at(double time_s) const;
  double slope(double time_s) const;  // d(speed)/dt, 0 outside the points [m/s^2]

 private:
  explicit SpeedProfile(std::vector<Point> points) : points_(std::move(points)) {}
  std::size_t segment(double time_s) const;  // index of the segment's first point

  std::vector<Point> points_;
};

struct WheelTorques {
  std::array<double, 4> drive{};  // signed [Nm]
  std::array<double, 4> brake{};  // >= 0 [Nm]
};

class LongitudinalActuator {
 public:
  explicit LongitudinalActuator(const PlantVehicleParams& params) : params_(params) {}

  // Drive torque for an acceleration along the body x axis (signed; < 0 with vx <= 0 reverses).
  WheelTorques accelerate(double acceleration, const PlantTruth& truth) const;
  // Brake torque for a deceleration magnitude (>= 0), whichever way the car rolls; the resistances help.
  WheelTorques decelerate(double deceleration, const PlantTruth& truth) const;
  // The same torque on every wheel, as a driver holding the car at rest.
  WheelTorques hold(double brake_torque_per_wheel) const;

 private:
  double resistance(double vx) const;  // drag plus rolling resistance, signed like vx [N]

  PlantVehicleParams params_;
};

struct SpeedControllerGains {
  double kp = 1.0;  // [1/s]
  double ki = 0.2;  // [1/s^2]
  // The feed-forward carries the resistances, so the integral only trims a small residual: it runs only
  // near the target, and a large speed error (after a braking event) does not wind it up.
  double integral_band = 0.5;        // [m/s]
  double integral_limit = 1.0;       // [m/s^2]
  double standstill_speed = 0.1;     // below it, with a zero target, the car is held [m/s]
  double hold_brake_torque = 800.0;  // per wheel [Nm]
};

class SpeedController {
 public:
  SpeedController(const PlantVehicleParams& params, SpeedProfile profile,
                  const SpeedControllerGains& gains = {});

  // Called once per plant step, in time order.
  WheelTorques command(const PlantTruth& truth);
  // While another command drives the car: the next call starts without integrating the time in between.
  void suspend() { started_ = false; }

 private:
  LongitudinalActuator actuator_;
  SpeedProfile profile_;
  SpeedControllerGains gains_;
  double integral_ = 0.0;
  double last_time_s_ = 0.0;
  bool started_ = false;
};

}  // namespace mu::sim
