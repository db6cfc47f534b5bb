// Motion pre-estimation against synthetic truth: free rolling, ABS braking with every wheel slipping,
// traction with a spinning axle, failed wheel sensors, grade, reverse, v_y with and without INS, dt
// limits and non-finite inputs. The truth is closed-form (constant deceleration, steady circle), the
// wheel speeds are produced by the textbook kinematics in vehicle_test_support.hpp and quantised to the
// CAN resolution, and a_x carries deterministic noise.

#include <algorithm>
#include <cmath>

#include "estimator/motion_estimator.hpp"
#include "vehicle_test_support.hpp"

template class mu::est::MotionEstimator<float>;
template class mu::est::MotionEstimator<double>;

namespace mu::est::test {
namespace {

constexpr double kDt = 0.01;
constexpr double kG = 9.80665;
constexpr double kAccelNoise = 0.1;  // uniform amplitude [m/s^2], sigma ~0.06

struct Truth {
  double vx = 0.0;
  double vy = 0.0;
  double yaw_rate = 0.0;
  double steer = 0.0;
  double ax = 0.0;  // measured specific force, before noise
  double ay = 0.0;
  double kappa[4] = {0.0, 0.0, 0.0, 0.0};  // MF slip of each wheel
};

template <typename Scalar>
Measured<Scalar> measured(double value) {
  Measured<Scalar> m;
  m.value = s<Scalar>(value);
  m.valid = true;
  return m;
}

// omega R = v_cx + kappa |v_cx|: the MF slip definition solved for the wheel, in both directions.
template <typename Scalar>
MotionInputs<Scalar> inputs_from_truth(const Truth& truth, Noise& noise, double accel_noise = kAccelNoise) {
  const ReferenceCar car;
  MotionInputs<Scalar> in;
  for (int w = 0; w < 4; ++w) {
    const double heading = wheel_heading_speed(car, w, truth.vx, truth.vy, truth.yaw_rate, truth.steer);
    const double wheel = heading + truth.kappa[w] * std::fabs(heading);
    in.wheel_speed[static_cast<std::size_t>(w)] = measured<Scalar>(quantise_wheel_speed(wheel));
  }
  in.long_accel = measured<Scalar>(truth.ax + noise.next(accel_noise));
  in.lat_accel = measured<Scalar>(truth.ay);
  in.yaw_rate = measured<Scalar>(truth.yaw_rate);
  in.steer_angle = measured<Scalar>(truth.steer);
  in.dt = s<Scalar>(kDt);
  return in;
}

template <typename Scalar>
MotionEstimator<Scalar> make_estimator() {
  return MotionEstimator<Scalar>(VehicleParams<Scalar>{}, MotionEstimatorParams<Scalar>{},
                                 s<Scalar>(ReferenceCar{}.cr));
}

// How a scenario damages one wheel sensor.
enum class SensorFault { kNone, kSnaFlagged, kFrozenFlagged, kFrozenUnflagged };

struct FaultSpec {
  SensorFault fault = SensorFault::kNone;
  std::size_t wheel = kFrontLeft;
};

template <typename Scalar>
class Run {
 public:
  explicit Run(FaultSpec fault = {}, double accel_noise = kAccelNoise)
      : estimator_(make_estimator<Scalar>()), fault_(fault), accel_noise_(accel_noise) {}

  const MotionEstimate<Scalar>& step(const Truth& truth) {
    MotionInputs<Scalar> in = inputs_from_truth<Scalar>(truth, noise_, accel_noise_);
    apply_fault(in);
    return estimator_.update(in);
  }
  const MotionEstimate<Scalar>& step(const MotionInputs<Scalar>& in) { return estimator_.update(in); }
  MotionEstimator<Scalar>& estimator() { return estimator_; }

 private:
  void apply_fault(MotionInputs<Scalar>& in) {
    Measured<Scalar>& wheel = in.wheel_speed[fault_.wheel];
    if (!frozen_captured_) {
      frozen_ = wheel.value;
      frozen_captured_ = true;
    }
    switch (fault_.fault) {
      case SensorFault::kNone:
        break;
      case SensorFault::kSnaFlagged:
        wheel.value = s<Scalar>(kNaN);
        wheel.valid = false;
        break;
      case SensorFault::kFrozenFlagged:
        wheel.value = frozen_;
        wheel.valid = false;
        break;
      case SensorFault::kFrozenUnflagged:
        wheel.value = frozen_;
        break;
    }
  }

  MotionEstimator<Scalar> estimator_;
  FaultSpec fault_;
  double accel_noise_;
  Noise noise_{0xC0FFEEu};
  Scalar frozen_ = Scalar(0);
  bool frozen_captured_ = false;
};

double error(double estimate, double truth) { return std::fabs(estimate - truth); }

template <typename Scalar>
double vx_of(const MotionEstimate<Scalar>& e) {
  return static_cast<double>(e.long_velocity);
}

template <typename Scalar>
void cruise(Run<Scalar>& run, double vx, double seconds, double ax_offset = 0.0) {
  Truth truth;
  truth.vx = vx;
  truth.ax = ax_offset;
  for (double t = 0.0; t < seconds; t += kDt) {
    run.step(truth);
  }
}

// (a) Free rolling: the estimate equals the wheel speed (to the CAN quantisation and a_x noise).
template <typename Scalar>
void vx_free_rolling_equals_wheel_speed() {
  for (double v : {0.0, 0.3, 5.0, 27.8, 50.0}) {
    Run<Scalar> run;
    cruise(run, v, 3.0);
    const MotionEstimate<Scalar>& e = run.estimator().estimate();
    EXPECT_TRUE(e.long_velocity_valid);
    EXPECT_EQ(e.long_velocity_status, VxStatus::kTracking);
    EXPECT_NEAR(vx_of(e), v, 0.02) << v;
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_free_rolling_equals_wheel_speed)

struct StopResult {
  double max_error = 0.0;
  double bridging_fraction = 0.0;
  bool always_valid = true;
};

// Straight stop from v0 at constant deceleration (truth v0 - a t), every wheel held at 10-15 % brake
// slip with ABS-like 4 Hz cycling out of phase, then 1 s at standstill. Slip is applied as
// kappa = -(0.125 + 0.025 sin(...)) on every wheel. The grade adds g sin(theta) to the measured a_x.
template <typename Scalar>
StopResult abs_stop(Run<Scalar>& run, double v0, double decel, double ax_offset) {
  StopResult result;
  int braking_steps = 0;
  int bridging_steps = 0;
  const double stop_time = v0 / decel;
  for (double t = 0.0; t < stop_time + 1.0; t += kDt) {
    Truth truth;
    truth.vx = std::max(v0 - decel * t, 0.0);
    const bool moving = truth.vx > 0.0;
    truth.ax = (moving ? -decel : 0.0) + ax_offset;
    for (int w = 0; w < 4; ++w) {
      truth.kappa[w] = moving ? -(0.125 + 0.025 * std::sin(2.0 * 3.14159265 * 4.0 * t + 1.3 * w)) : 0.0;
    }
    const MotionEstimate<Scalar>& e = run.step(truth);
    result.max_error = std::max(result.max_error, error(vx_of(e), truth.vx));
    result.always_valid = result.always_valid && e.long_velocity_valid;
    if (moving) {
      ++braking_steps;
      bridging_steps += e.long_velocity_status == VxStatus::kSlipBridging ? 1 : 0;
    }
  }
  result.bridging_fraction = static_cast<double>(bridging_steps) / static_cast<double>(braking_steps);
  return result;
}

// (b) ABS at 0.8 g from 30 m/s: no wheel ever shows the car's speed; |error| < 0.5 m/s over the stop.
template <typename Scalar>
void vx_abs_braking_all_wheels_slipping() {
  Run<Scalar> run;
  cruise(run, 30.0, 2.0);
  const StopResult result = abs_stop(run, 30.0, 0.8 * kG, 0.0);
  EXPECT_LT(result.max_error, 0.5);
  EXPECT_TRUE(result.always_valid);
  EXPECT_GT(result.bridging_fraction, 0.5) << "the slip must be recognised, not tracked";
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_abs_braking_all_wheels_slipping)

// (d) The same stop with one wheel sensor failed.
template <typename Scalar>
void vx_abs_braking_with_failed_wheel_sensor() {
  for (SensorFault fault :
       {SensorFault::kSnaFlagged, SensorFault::kFrozenFlagged, SensorFault::kFrozenUnflagged}) {
    for (std::size_t wheel : {std::size_t{kFrontLeft}, std::size_t{kRearRight}}) {
      Run<Scalar> run(FaultSpec{fault, wheel});
      cruise(run, 30.0, 2.0);
      const StopResult result = abs_stop(run, 30.0, 0.8 * kG, 0.0);
      EXPECT_LT(result.max_error, 0.5) << static_cast<int>(fault) << " wheel " << wheel;
      EXPECT_TRUE(result.always_valid);
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_abs_braking_with_failed_wheel_sensor)

// Braking on the front axle only at 0.4 g from 20 m/s: the front wheels run at 12 % slip, the rear
// wheels roll freely and show the true speed. The second-highest wheel is a rear wheel, so v_x tracks
// the truth instead of bridging (a middle pick would drift toward the slipping wheels by 0.1 m/s^2).
template <typename Scalar>
void vx_braking_front_axle_slipping_tracks_rear_wheels() {
  Run<Scalar> run;
  cruise(run, 20.0, 2.0);
  const double decel = 0.4 * kG;
  double max_error = 0.0;
  for (double t = 0.0; t < 20.0 / decel - 0.1; t += kDt) {
    Truth truth;
    truth.vx = 20.0 - decel * t;
    truth.ax = -decel;
    truth.kappa[kFrontLeft] = -0.12;
    truth.kappa[kFrontRight] = -0.12;
    const MotionEstimate<Scalar>& e = run.step(truth);
    EXPECT_EQ(e.long_velocity_status, VxStatus::kTracking);
    max_error = std::max(max_error, error(vx_of(e), truth.vx));
  }
  EXPECT_LT(max_error, 0.1);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_braking_front_axle_slipping_tracks_rear_wheels)

// Acceleration from 5 m/s at a [m/s^2] for the given time, with the listed wheels at a constant
// drive slip kappa. Returns the largest |error|.
template <typename Scalar>
double traction_run(Run<Scalar>& run, double accel, double seconds, const bool spinning[4], double kappa) {
  cruise(run, 5.0, 2.0);
  double max_error = 0.0;
  for (double t = 0.0; t < seconds; t += kDt) {
    Truth truth;
    truth.vx = 5.0 + accel * t;
    truth.ax = accel;
    for (int w = 0; w < 4; ++w) {
      truth.kappa[w] = spinning[w] ? kappa : 0.0;
    }
    const MotionEstimate<Scalar>& e = run.step(truth);
    EXPECT_TRUE(e.long_velocity_valid);
    max_error = std::max(max_error, error(vx_of(e), truth.vx));
  }
  return max_error;
}

constexpr bool kFrontAxle[4] = {true, true, false, false};
constexpr bool kRearAxle[4] = {false, false, true, true};
constexpr bool kAllWheels[4] = {true, true, true, true};

// (c) The driven axle spinning at 20 %: |error| < 0.3 m/s, front- and rear-wheel drive.
template <typename Scalar>
void vx_traction_driven_axle_spinning() {
  for (const bool* axle : {kFrontAxle, kRearAxle}) {
    Run<Scalar> run;
    EXPECT_LT(traction_run(run, 3.0, 5.0, axle, 0.2), 0.3);
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_traction_driven_axle_spinning)

// (d) Traction with one failed wheel sensor, on the driven and on the free-rolling axle.
template <typename Scalar>
void vx_traction_with_failed_wheel_sensor() {
  for (SensorFault fault :
       {SensorFault::kSnaFlagged, SensorFault::kFrozenFlagged, SensorFault::kFrozenUnflagged}) {
    for (std::size_t wheel : {std::size_t{kFrontLeft}, std::size_t{kRearRight}}) {
      Run<Scalar> run(FaultSpec{fault, wheel});
      EXPECT_LT(traction_run(run, 3.0, 5.0, kFrontAxle, 0.2), 0.3) << static_cast<int>(fault) << " " << wheel;
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_traction_with_failed_wheel_sensor)

// All four wheels spinning at 10 % (AWD on a slippery road) for 3 s: no wheel shows the speed, a_x
// carries it, and the wheel pull is limited to slip_bridge_rate (0.1 m/s^2): the error stays within
// 0.1 * 3 s plus noise and quantisation.
template <typename Scalar>
void vx_traction_all_wheels_spinning() {
  Run<Scalar> run;
  EXPECT_LT(traction_run(run, 2.0, 3.0, kAllWheels, 0.1), 0.1 * 3.0 + 0.05);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_traction_all_wheels_spinning)

// A 2.9 % uphill grade reads as +0.284 m/s^2 on the accelerometer at constant speed. Cruising learns it
// (time constant ~7.5 s); the following 0.6 g ABS stop then integrates the corrected a_x. Without the
// learned offset the estimate would drift by (0.284 - 0.1) m/s^2 * 3.4 s = 0.63 m/s.
template <typename Scalar>
void vx_grade_offset_learned_before_braking() {
  const double grade_accel = kG * std::sin(std::atan(0.029));
  Run<Scalar> run;
  cruise(run, 20.0, 30.0, grade_accel);
  EXPECT_NEAR(static_cast<double>(run.estimator().accel_offset()), grade_accel, 0.03);
  EXPECT_NEAR(vx_of(run.estimator().estimate()), 20.0, 0.05);
  const StopResult result = abs_stop(run, 20.0, 0.6 * kG, grade_accel);
  EXPECT_LT(result.max_error, 0.5);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_grade_offset_learned_before_braking)

// A reset after an input gap forgets the motion, not the accelerometer: the grade offset learnt while
// cruising is kept, so a stop right after the gap integrates the corrected a_x (relearning it takes
// seconds of cruising that the manoeuvre does not leave).
template <typename Scalar>
void vx_reset_keeps_the_learnt_offset() {
  const double grade_accel = kG * std::sin(std::atan(0.029));
  Run<Scalar> run;
  cruise(run, 20.0, 30.0, grade_accel);
  const Scalar learnt = run.estimator().accel_offset();
  ASSERT_NEAR(static_cast<double>(learnt), grade_accel, 0.03);
  run.estimator().reset();
  EXPECT_EQ(run.estimator().accel_offset(), learnt);
  EXPECT_FALSE(run.estimator().estimate().long_velocity_valid);
  cruise(run, 20.0, 0.1, grade_accel);  // the wheels restart v_x
  const StopResult result = abs_stop(run, 20.0, 0.6 * kG, grade_accel);
  EXPECT_LT(result.max_error, 0.5);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_reset_keeps_the_learnt_offset)

// v_x restarts only from wheels that tell one speed. Two wheels at 300 km/h and two at 0 while the car
// cruises at 20 m/s tell none: v_x stays invalid instead of starting at 41.7 m/s between them, and it
// starts at the truth once the wheels agree again.
template <typename Scalar>
void vx_does_not_restart_from_wheels_that_disagree() {
  Run<Scalar> run;
  cruise(run, 20.0, 1.0);
  run.estimator().reset();
  Noise noise{7u};
  Truth truth;
  truth.vx = 20.0;
  for (int step = 0; step < 100; ++step) {
    MotionInputs<Scalar> in = inputs_from_truth<Scalar>(truth, noise);
    in.wheel_speed[kFrontLeft].value = in.wheel_speed[kFrontRight].value = s<Scalar>(300.0 / 3.6);
    in.wheel_speed[kRearLeft].value = in.wheel_speed[kRearRight].value = Scalar(0);
    const MotionEstimate<Scalar>& e = run.step(in);
    ASSERT_FALSE(e.long_velocity_valid) << step;
    ASSERT_EQ(e.long_velocity_status, VxStatus::kNotInitialised) << step;
  }
  const MotionEstimate<Scalar>& e = run.step(truth);
  EXPECT_TRUE(e.long_velocity_valid);
  EXPECT_NEAR(vx_of(e), 20.0, 0.02);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_does_not_restart_from_wheels_that_disagree)

// Issue 10, cause 1: the friction filter needs v_x to about 0.01 m/s at weak braking slip. With an
// accelerometer of the plant's quality (bias -0.03 m/s^2, noise sigma 0.02 m/s^2), 20 s of cruise
// teach the offset, and over a following 10 s stop at 2 m/s^2 with every wheel at 2 % slip (the wheels
// only bound v_x from below) v_x stays within 0.01 m/s of the truth. What is left is physics: the
// learnt offset is off by the mean of the a_x noise over the cruise (sigma / sqrt(N), 0.0006 m/s^2 after
// 10 s, hence 20 s here), and the stop integrates the noise itself (0.006 m/s over 10 s). The old
// complementary filter had learnt -0.017 of the -0.031 m/s^2 after 3 s and drifted by 0.14 m/s.
template <typename Scalar>
void vx_within_a_centimetre_per_second_over_a_weak_stop() {
  constexpr double kBias = -0.03;
  constexpr double kPlantAccelNoise = 0.035;  // uniform amplitude: sigma 0.02 m/s^2
  Run<Scalar> run({}, kPlantAccelNoise);
  cruise(run, 20.0, 20.0, kBias);
  double max_error = 0.0;
  for (double t = kDt; t < 10.0 + 0.5 * kDt; t += kDt) {  // the speed at the end of each step
    Truth truth;
    truth.vx = 20.0 - 2.0 * t;
    truth.ax = -2.0 + kBias;
    for (double& k : truth.kappa) {
      k = -0.02;
    }
    const MotionEstimate<Scalar>& e = run.step(truth);
    max_error = std::max(max_error, error(vx_of(e), truth.vx));
  }
  std::printf("weak stop: offset learnt %.4f m/s^2, max |v_x error| %.4f m/s\n",
              static_cast<double>(run.estimator().accel_offset()), max_error);
  EXPECT_LT(max_error, 0.01);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_within_a_centimetre_per_second_over_a_weak_stop)

// Reverse: steady at -3 m/s, speeding up to -8 m/s, then a braked stop from -8 m/s at 4 m/s^2 (a_x > 0) with
// 10 % brake slip on every wheel (the wheels turn slower backwards than the car moves).
template <typename Scalar>
void vx_reverse_driving_and_braking() {
  Run<Scalar> run;
  cruise(run, -3.0, 2.0);
  EXPECT_NEAR(vx_of(run.estimator().estimate()), -3.0, 0.02);
  double max_error = 0.0;
  for (double t = 0.0; t < 2.5; t += kDt) {  // speeding up backwards to -8 m/s
    Truth truth;
    truth.vx = -3.0 - 2.0 * t;
    truth.ax = -2.0;
    max_error = std::max(max_error, error(vx_of(run.step(truth)), truth.vx));
  }
  cruise(run, -8.0, 1.0);
  for (double t = 0.0; t < 2.0; t += kDt) {
    Truth truth;
    truth.vx = -8.0 + 4.0 * t;
    truth.ax = 4.0;
    for (double& k : truth.kappa) {
      k = 0.1;
    }
    const MotionEstimate<Scalar>& e = run.step(truth);
    EXPECT_TRUE(e.long_velocity_valid);
    EXPECT_TRUE(std::isfinite(e.long_velocity));
    max_error = std::max(max_error, error(vx_of(e), truth.vx));
  }
  EXPECT_LT(max_error, 0.5);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_reverse_driving_and_braking)

// A speed step that a_x does not explain (wheels reacquired after a long gap, a test rig) is a
// transient, not an a_x offset: v_x moves at max_correction_rate (3 m/s^2), then settles with the
// Kalman filter's gain, and nothing is learned (the offset learns only after the wheels and the
// prediction agreed for a while). 5 m/s needs 1.7 s + settling, 16 m/s 5.3 s.
template <typename Scalar>
void vx_recovers_from_unexplained_speed_step() {
  Run<Scalar> run;
  cruise(run, 3.0, 2.0);
  cruise(run, 8.0, 4.0);
  EXPECT_NEAR(vx_of(run.estimator().estimate()), 8.0, 0.02);
  EXPECT_LT(std::fabs(static_cast<double>(run.estimator().accel_offset())), 0.05);
  cruise(run, -8.0, 8.0);
  EXPECT_NEAR(vx_of(run.estimator().estimate()), -8.0, 0.02);
  EXPECT_LT(std::fabs(static_cast<double>(run.estimator().accel_offset())), 0.05);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_recovers_from_unexplained_speed_step)

template <typename Scalar>
void vx_not_valid_before_first_wheel_speed() {
  Run<Scalar> run;
  MotionInputs<Scalar> in;
  in.long_accel = measured<Scalar>(0.0);
  in.dt = s<Scalar>(kDt);
  const MotionEstimate<Scalar>& e = run.step(in);
  EXPECT_FALSE(e.long_velocity_valid);
  EXPECT_EQ(e.long_velocity_status, VxStatus::kNotInitialised);
  EXPECT_FALSE(e.lat_velocity_valid);
  EXPECT_EQ(e.lat_velocity_status, VyStatus::kNotInitialised);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_not_valid_before_first_wheel_speed)

// No wheel for 0.3 s: a_x carries v_x (valid). Beyond dead_reckoning_max_time (0.5 s) v_x is invalid;
// the first wheel speed afterwards is taken as it is.
template <typename Scalar>
void vx_dead_reckoning_is_bounded_in_time() {
  Run<Scalar> run;
  cruise(run, 20.0, 2.0);
  Noise noise(7u);
  Truth truth;
  truth.vx = 20.0;
  truth.ax = -2.0;
  MotionInputs<Scalar> in = inputs_from_truth<Scalar>(truth, noise);
  in.long_accel = measured<Scalar>(-2.0);
  for (Measured<Scalar>& w : in.wheel_speed) {
    w.valid = false;
  }
  for (int k = 0; k < 30; ++k) {
    run.step(in);
  }
  const MotionEstimate<Scalar>& e = run.estimator().estimate();
  EXPECT_TRUE(e.long_velocity_valid);
  EXPECT_EQ(e.long_velocity_status, VxStatus::kDeadReckoning);
  EXPECT_NEAR(vx_of(e), 20.0 - 2.0 * 0.3, 0.05);
  for (int k = 0; k < 30; ++k) {
    run.step(in);
  }
  EXPECT_FALSE(run.estimator().estimate().long_velocity_valid);
  EXPECT_EQ(run.estimator().estimate().long_velocity_status, VxStatus::kNoSource);
  truth.vx = 12.0;
  const MotionEstimate<Scalar>& back = run.step(truth);
  EXPECT_TRUE(back.long_velocity_valid);
  EXPECT_NEAR(vx_of(back), 12.0, 0.05);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_dead_reckoning_is_bounded_in_time)

template <typename Scalar>
void vx_follows_wheels_without_accelerometer() {
  Run<Scalar> run;
  Noise noise(3u);
  for (double t = 0.0; t < 2.0; t += kDt) {
    Truth truth;
    truth.vx = 10.0 + 2.0 * t;
    MotionInputs<Scalar> in = inputs_from_truth<Scalar>(truth, noise);
    in.long_accel.valid = false;
    const MotionEstimate<Scalar>& e = run.step(in);
    EXPECT_TRUE(e.long_velocity_valid);
    EXPECT_EQ(e.long_velocity_status, VxStatus::kWheelsOnly);
    EXPECT_NEAR(vx_of(e), truth.vx, 0.02);
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_follows_wheels_without_accelerometer)

// Without a usable steer angle the front wheels cannot be converted to v_x and are left out; a finite
// but implausible angle (here 1.5 rad, where 1/cos would multiply the front readings by 14) likewise.
// The rear wheels alone still give the speed in a turn.
template <typename Scalar>
void vx_without_plausible_steer_uses_rear_wheels() {
  const ReferenceCar car;
  const SingleTrackSteadyState st = single_track_steady_state(car, 15.0, 0.05);
  for (double bad_steer : {0.0, 1.5}) {
    Run<Scalar> run;
    Noise noise(23u);
    for (double t = 0.0; t < 3.0; t += kDt) {
      Truth truth;
      truth.vx = 15.0;
      truth.vy = st.vy;
      truth.yaw_rate = st.yaw_rate;
      truth.steer = 0.05;
      truth.ay = st.lat_accel;
      truth.ax = -st.vy * st.yaw_rate;
      MotionInputs<Scalar> in = inputs_from_truth<Scalar>(truth, noise);
      in.steer_angle = measured<Scalar>(bad_steer);
      in.steer_angle.valid = bad_steer != 0.0;
      const MotionEstimate<Scalar>& e = run.step(in);
      EXPECT_TRUE(e.long_velocity_valid);
      EXPECT_NEAR(vx_of(e), 15.0, 0.02) << bad_steer;
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vx_without_plausible_steer_uses_rear_wheels)

// dt outside [1 ms, 100 ms] is clamped: a 5 s gap integrates 0.1 s of a_x, a zero or negative dt 1 ms.
template <typename Scalar>
void dt_is_clamped() {
  for (double dt : {5.0, 0.0, -1.0}) {
    Run<Scalar> run;
    cruise(run, 10.0, 2.0);
    const double before = vx_of(run.estimator().estimate());
    Noise noise(5u);
    Truth truth;
    truth.vx = 10.0;
    MotionInputs<Scalar> in = inputs_from_truth<Scalar>(truth, noise);
    for (Measured<Scalar>& w : in.wheel_speed) {
      w.valid = false;  // pure a_x integration isolates the step length
    }
    in.long_accel = measured<Scalar>(4.0);
    in.dt = s<Scalar>(dt);
    // a_x less the offset learned while cruising (noise-level), over the clamped step.
    const double offset = static_cast<double>(run.estimator().accel_offset());
    const double expected_step = (4.0 - offset) * (dt > 0.1 ? 0.1 : 0.001);
    EXPECT_NEAR(vx_of(run.step(in)) - before, expected_step, 1e-4) << dt;
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(dt_is_clamped)

template <typename Scalar>
void expect_outputs_finite(const MotionEstimate<Scalar>& e) {
  EXPECT_TRUE(std::isfinite(e.long_velocity));
  EXPECT_TRUE(std::isfinite(e.lat_velocity));
}

// A non-finite input flagged valid rejects the cycle (both outputs invalid, values held); the next
// clean cycle recovers. Non-finite values in inputs flagged invalid are never read.
template <typename Scalar>
void non_finite_inputs_are_rejected_and_recovered() {
  const ReferenceCar car;
  const SingleTrackSteadyState st = single_track_steady_state(car, 15.0, 0.03);
  Truth circle;
  circle.vx = 15.0;
  circle.vy = st.vy;
  circle.yaw_rate = st.yaw_rate;
  circle.steer = 0.03;
  circle.ay = st.lat_accel;
  circle.ax = -st.vy * st.yaw_rate;  // a_x = dv_x/dt - v_y r with dv_x/dt = 0

  enum class Corrupt { kAx, kAy, kYaw, kSteer, kWheel, kTimeStep, kIns };
  for (Corrupt corrupt : {Corrupt::kAx, Corrupt::kAy, Corrupt::kYaw, Corrupt::kSteer, Corrupt::kWheel,
                          Corrupt::kTimeStep, Corrupt::kIns}) {
    for (double bad : {kNaN, kInf, -kInf}) {
      Run<Scalar> run;
      for (int k = 0; k < 300; ++k) {
        run.step(circle);
      }
      const MotionEstimate<Scalar> held = run.estimator().estimate();
      ASSERT_TRUE(held.long_velocity_valid);
      ASSERT_TRUE(held.lat_velocity_valid);

      Noise noise(11u);
      MotionInputs<Scalar> in = inputs_from_truth<Scalar>(circle, noise);
      const Scalar b = s<Scalar>(bad);
      switch (corrupt) {
        case Corrupt::kAx:
          in.long_accel.value = b;
          break;
        case Corrupt::kAy:
          in.lat_accel.value = b;
          break;
        case Corrupt::kYaw:
          in.yaw_rate.value = b;
          break;
        case Corrupt::kSteer:
          in.steer_angle.value = b;
          break;
        case Corrupt::kWheel:
          in.wheel_speed[kRearLeft].value = b;
          break;
        case Corrupt::kTimeStep:
          in.dt = b;
          break;
        case Corrupt::kIns:
          in.ins_lat_velocity = measured<Scalar>(bad);
          break;
      }
      const MotionEstimate<Scalar>& e = run.step(in);
      expect_outputs_finite(e);
      EXPECT_FALSE(e.long_velocity_valid);
      EXPECT_FALSE(e.lat_velocity_valid);
      EXPECT_EQ(e.long_velocity_status, VxStatus::kRejectedInput);
      EXPECT_EQ(e.lat_velocity_status, VyStatus::kRejectedInput);
      EXPECT_EQ(e.long_velocity, held.long_velocity);
      EXPECT_EQ(e.lat_velocity, held.lat_velocity);

      const MotionEstimate<Scalar>& recovered = run.step(circle);
      expect_outputs_finite(recovered);
      EXPECT_TRUE(recovered.long_velocity_valid);
      EXPECT_TRUE(recovered.lat_velocity_valid);
      EXPECT_NEAR(vx_of(recovered), 15.0, 0.05);
      EXPECT_NEAR(static_cast<double>(recovered.lat_velocity), st.vy, 0.02);
    }
  }

  // A NaN behind a cleared valid flag is not an input.
  Run<Scalar> run;
  for (int k = 0; k < 100; ++k) {
    run.step(circle);
  }
  Noise noise(13u);
  MotionInputs<Scalar> in = inputs_from_truth<Scalar>(circle, noise);
  in.wheel_speed[kFrontLeft] = Measured<Scalar>{s<Scalar>(kNaN), false};
  in.ins_lat_velocity = Measured<Scalar>{s<Scalar>(kNaN), false};
  in.long_accel = Measured<Scalar>{s<Scalar>(kInf), false};
  const MotionEstimate<Scalar>& e = run.step(in);
  EXPECT_TRUE(e.long_velocity_valid);
  EXPECT_TRUE(e.lat_velocity_valid);
  expect_outputs_finite(e);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(non_finite_inputs_are_rejected_and_recovered)

template <typename Scalar>
void standstill_is_zero_and_valid() {
  Run<Scalar> run;
  cruise(run, 0.0, 2.0);
  const MotionEstimate<Scalar>& e = run.estimator().estimate();
  EXPECT_TRUE(e.long_velocity_valid);
  EXPECT_TRUE(e.lat_velocity_valid);
  EXPECT_NEAR(vx_of(e), 0.0, 0.02);
  EXPECT_NEAR(static_cast<double>(e.lat_velocity), 0.0, 1e-6);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(standstill_is_zero_and_valid)

template <typename Scalar>
void vy_equals_ins_when_present() {
  Run<Scalar> run;
  Noise noise(17u);
  Truth truth;
  truth.vx = 20.0;
  truth.yaw_rate = 0.2;
  truth.ay = 4.0;
  for (int k = 0; k < 200; ++k) {
    MotionInputs<Scalar> in = inputs_from_truth<Scalar>(truth, noise);
    const double ins = 0.35 + 0.1 * std::sin(0.05 * k);
    in.ins_lat_velocity = measured<Scalar>(ins);
    const MotionEstimate<Scalar>& e = run.step(in);
    EXPECT_TRUE(e.lat_velocity_valid);
    EXPECT_EQ(e.lat_velocity_status, VyStatus::kIns);
    EXPECT_EQ(e.lat_velocity, s<Scalar>(ins));
  }
  // When the INS drops out, the model continues from the last INS value instead of jumping.
  const Scalar last = run.estimator().estimate().lat_velocity;
  const MotionEstimate<Scalar>& e = run.step(truth);
  EXPECT_EQ(e.lat_velocity_status, VyStatus::kModel);
  EXPECT_NEAR(static_cast<double>(e.lat_velocity), static_cast<double>(last), 0.02);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vy_equals_ins_when_present)

// Without INS, on steady circles, v_y converges to the single-track solution computed from the steer
// angle (Cramer's rule in vehicle_test_support.hpp, an independent route from the estimator's
// rear-axle relation). Stated tolerance: 0.01 m/s after 10 s; v_x stays within 0.02 m/s.
template <typename Scalar>
void vy_model_matches_single_track_on_steady_circle() {
  const ReferenceCar car;
  for (double vx : {8.0, 15.0, 25.0}) {
    for (double steer : {0.05, -0.03}) {
      const SingleTrackSteadyState st = single_track_steady_state(car, vx, steer);
      Truth truth;
      truth.vx = vx;
      truth.vy = st.vy;
      truth.yaw_rate = st.yaw_rate;
      truth.steer = steer;
      truth.ay = st.lat_accel;
      truth.ax = -st.vy * st.yaw_rate;  // a_x = dv_x/dt - v_y r with dv_x/dt = 0
      Run<Scalar> run;
      for (double t = 0.0; t < 10.0; t += kDt) {
        run.step(truth);
      }
      const MotionEstimate<Scalar>& e = run.estimator().estimate();
      EXPECT_TRUE(e.lat_velocity_valid);
      EXPECT_EQ(e.lat_velocity_status, VyStatus::kModel);
      EXPECT_NEAR(static_cast<double>(e.lat_velocity), st.vy, 0.01) << vx << " " << steer;
      EXPECT_NEAR(vx_of(e), vx, 0.02) << vx << " " << steer;
      EXPECT_GT(std::fabs(st.vy), 0.05) << "the case must have a lateral velocity to find";
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vy_model_matches_single_track_on_steady_circle)

template <typename Scalar>
void vy_invalid_without_yaw_rate() {
  Run<Scalar> run;
  cruise(run, 15.0, 1.0);
  Noise noise(19u);
  Truth truth;
  truth.vx = 15.0;
  MotionInputs<Scalar> in = inputs_from_truth<Scalar>(truth, noise);
  in.yaw_rate.valid = false;
  const MotionEstimate<Scalar>& e = run.step(in);
  EXPECT_TRUE(e.long_velocity_valid);
  EXPECT_FALSE(e.lat_velocity_valid);
  EXPECT_EQ(e.lat_velocity_status, VyStatus::kMissingInput);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(vy_invalid_without_yaw_rate)

}  // namespace
}  // namespace mu::est::test
