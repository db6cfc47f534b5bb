#pragma once
// Steering programs for the drivers: open-loop (constant, step, sine, sine with dwell) and closed-loop path
// following (pure pursuit with an integral term on the cross-track error). All return a steering-wheel
// angle; the plant divides it by the steering ratio.

#include <memory>

#include "plant/path.hpp"
#include "plant/truth.hpp"
#include "plant/vehicle_params.hpp"

namespace mu::sim {

class SteeringProgram {
 public:
  SteeringProgram() = default;
  SteeringProgram(const SteeringProgram&) = delete;
  SteeringProgram& operator=(const SteeringProgram&) = delete;
  virtual ~SteeringProgram() = default;

  // Called once per plant step, in time order.
  virtual double steering_wheel_angle(const PlantTruth& truth) = 0;
};

class ConstantSteer final : public SteeringProgram {
 public:
  explicit ConstantSteer(double angle) : angle_(angle) {}
  double steering_wheel_angle(const PlantTruth& truth) override;

 private:
  double angle_;
};

// ISO 7401 step input: from 0 at start_s, a ramp at `rate` [rad/s] to `amplitude`, then held. A slow rate
// and a large amplitude give the slowly increasing steer of FMVSS 126.
class StepSteer final : public SteeringProgram {
 public:
  // Throws std::invalid_argument unless rate > 0.
  StepSteer(double start_s, double amplitude, double rate);
  double steering_wheel_angle(const PlantTruth& truth) override;

 private:
  double start_s_;
  double amplitude_;
  double rate_;
};

// amplitude * sin(2 pi f (t - start_s)) for `cycles` periods, 0 before and after (ISO 7401 single-period
// sine with cycles = 1, continuous sine with more).
class SineSteer final : public SteeringProgram {
 public:
  // Throws std::invalid_argument unless frequency_hz > 0 and cycles > 0.
  SineSteer(double start_s, double amplitude, double frequency_hz, double cycles);
  double steering_wheel_angle(const PlantTruth& truth) override;

 private:
  double start_s_;
  double amplitude_;
  double frequency_hz_;
  double cycles_;
};

// FMVSS 126 sine with dwell (49 CFR 571.126 S7.9; values from memory, docs/background.md 9.1 marks them
// [memory, verify]): a 0.7 Hz sine that, at its second peak (three quarters of a period), holds -amplitude
// for 500 ms, then completes the last quarter back to zero. The sign of amplitude sets the first direction.
class SineWithDwell final : public SteeringProgram {
 public:
  // Throws std::invalid_argument unless frequency_hz > 0 and dwell_s >= 0.
  SineWithDwell(double start_s, double amplitude, double frequency_hz = 0.7, double dwell_s = 0.5);
  double steering_wheel_angle(const PlantTruth& truth) override;

  // The program as a function of time since its start.
  double at(double elapsed_s) const;

 private:
  double start_s_;
  double amplitude_;
  double frequency_hz_;
  double dwell_s_;
};

struct PathFollowerParams {
  double min_lookahead = 4.0;   // [m]
  double lookahead_time = 0.7;  // lookahead distance per speed [s]
  // Road-wheel angle added per radian of yaw the car lags behind the curvature it was asked for.
  double yaw_integral_gain = 0.5;  // [1/s] on the yaw-rate error, i.e. [rad/s per rad/s]
  double integral_limit = 0.02;    // [rad], about twice the understeer at 0.8 g
};

// Pure pursuit from the rear axle: the arc that leaves the rear axle along its direction of travel and
// passes through the point one lookahead ahead on the path gives the curvature k, and the kinematic
// (Ackermann) steer angle atan(L k) the road-wheel angle. A real car understeers, so it would drive a
// wider arc than asked and settle beside a curved path; an integral on the error between the yaw rate
// asked for (v k) and the one it has adds the missing steer. Forward driving only.
class PathFollower final : public SteeringProgram {
 public:
  PathFollower(const PlantVehicleParams& params, std::unique_ptr<Path> path,
               const PathFollowerParams& gains = {});
  double steering_wheel_angle(const PlantTruth& truth) override;

 private:
  double wheelbase_;
  double rear_axle_offset_;
  double steering_ratio_;
  std::unique_ptr<Path> path_;
  PathFollowerParams gains_;
  double station_ = 0.0;
  double integral_ = 0.0;
  double last_time_s_ = 0.0;
  bool started_ = false;
};

}  // namespace mu::sim
