// Plausibility of the conditioned inputs (input_guard.hpp): a signal that jumps further in one step than
// the car can, and then stays at its new level, is not trusted until it agrees with what the car's motion
// says it should read; without such an expectation it is trusted again from the next sample. The
// expected readings are closed forms of the motion: a free-rolling wheel reads v_x, r = a_y / v_x in a
// steady turn, INS_Vy reads the v_y estimate.

#include "estimator/calibration.hpp"
#include "estimator/input_guard.hpp"
#include "vehicle_test_support.hpp"

namespace mu::est::test {
namespace {

constexpr double kSpeed = 35.0 / 3.6;  // [m/s]
constexpr double kDt = 0.01;           // [s]

template <typename Scalar>
Measured<Scalar> valid(double value) {
  return {s<Scalar>(value), true};
}

// Straight driving at kSpeed with every required input valid and INS_Vy at 0. The wheels, accelerometers
// and yaw rate alternate by a few LSB, as sensor noise does: bit-identical values at speed count as frozen.
template <typename Scalar>
EstimatorInputs<Scalar> cruise_inputs(int step = 0) {
  const double noise = (step % 2 == 0) ? 1e-3 : -1e-3;
  EstimatorInputs<Scalar> in;
  for (Measured<Scalar>& wheel : in.wheel_speed) {
    wheel = valid<Scalar>(kSpeed + 10.0 * noise);
  }
  in.long_accel = valid<Scalar>(noise);
  in.lat_accel = valid<Scalar>(noise);
  in.yaw_rate = valid<Scalar>(0.1 * noise);
  in.steering_wheel_angle = valid<Scalar>(0.0);
  in.ins_lat_velocity = valid<Scalar>(0.0);
  in.dt = s<Scalar>(kDt);
  return in;
}

template <typename Scalar>
std::uint16_t bit(InputFault fault) {
  return static_cast<std::uint16_t>(fault);
}

// An InputGuard whose previous motion estimate is straight driving at kSpeed.
template <typename Scalar>
class CruiseGuard {
 public:
  EstimatorInputs<Scalar> check(const EstimatorInputs<Scalar>& in) {
    return guard_.check(in, valid<Scalar>(kSpeed), valid<Scalar>(0.0));
  }
  std::uint16_t faults() const { return guard_.faults(); }

 private:
  InputGuard<Scalar> guard_{InputLimits<Scalar>{}};
};

// A level jump that a step-to-step check would accept from the second sample on.
template <typename Scalar>
void a_signal_that_jumped_waits_for_its_expectation() {
  SignalGuard<Scalar> guard;
  const Expectation<Scalar> expected{s<Scalar>(10.0), s<Scalar>(1.0), true};
  const auto check = [&](double value) {
    return guard.check(valid<Scalar>(value), s<Scalar>(100.0), s<Scalar>(3.0), 100u, false, expected).valid;
  };
  EXPECT_TRUE(check(10.0));
  for (int step = 0; step < 100; ++step) {
    EXPECT_FALSE(check(83.0)) << step;
  }
  EXPECT_FALSE(check(10.5));  // the jump back is a jump too
  EXPECT_TRUE(check(10.5));   // and then it agrees
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(a_signal_that_jumped_waits_for_its_expectation)

template <typename Scalar>
void without_an_expectation_a_jump_costs_one_sample() {
  SignalGuard<Scalar> guard;
  const auto check = [&](double value) {
    return guard.check(valid<Scalar>(value), s<Scalar>(100.0), s<Scalar>(3.0), 100u, false, {}).valid;
  };
  EXPECT_TRUE(check(10.0));
  EXPECT_FALSE(check(83.0));
  EXPECT_TRUE(check(83.0));
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(without_an_expectation_a_jump_costs_one_sample)

// Two wheels at 300 km/h and two at 0 while the car cruises at 35 km/h (issue 11 item 2): every wheel is
// flagged for as long as the fault lasts, and trusted again once back at the car's speed.
template <typename Scalar>
void wheels_at_300_and_0_kmh_stay_flagged_until_they_read_the_car_speed() {
  CruiseGuard<Scalar> guard;
  const std::uint16_t all_wheels =
      bit<Scalar>(InputFault::kWheelSpeedFL) | bit<Scalar>(InputFault::kWheelSpeedFR) |
      bit<Scalar>(InputFault::kWheelSpeedRL) | bit<Scalar>(InputFault::kWheelSpeedRR);
  guard.check(cruise_inputs<Scalar>());
  EXPECT_EQ(guard.faults(), 0u);
  for (int step = 0; step < 100; ++step) {
    EstimatorInputs<Scalar> faulty = cruise_inputs<Scalar>(step);
    faulty.wheel_speed[kFrontLeft].value = faulty.wheel_speed[kFrontRight].value = s<Scalar>(300.0 / 3.6);
    faulty.wheel_speed[kRearLeft].value = faulty.wheel_speed[kRearRight].value = Scalar(0);
    const EstimatorInputs<Scalar> out = guard.check(faulty);
    for (const Measured<Scalar>& wheel : out.wheel_speed) {
      ASSERT_FALSE(wheel.valid) << step;
    }
    ASSERT_EQ(guard.faults() & all_wheels, all_wheels) << step;
  }
  guard.check(cruise_inputs<Scalar>());  // the step back
  const EstimatorInputs<Scalar> out = guard.check(cruise_inputs<Scalar>());
  for (const Measured<Scalar>& wheel : out.wheel_speed) {
    EXPECT_TRUE(wheel.valid);
  }
  EXPECT_EQ(guard.faults(), 0u);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(wheels_at_300_and_0_kmh_stay_flagged_until_they_read_the_car_speed)

// INS_Vy jumping to 2 m/s on a straight road (issue 11 item 2) disagrees with v_y = 0.
template <typename Scalar>
void ins_lateral_velocity_jumping_to_2_mps_while_straight_is_flagged() {
  CruiseGuard<Scalar> guard;
  guard.check(cruise_inputs<Scalar>());
  for (int step = 0; step < 100; ++step) {
    EstimatorInputs<Scalar> faulty = cruise_inputs<Scalar>(step);
    faulty.ins_lat_velocity.value = s<Scalar>(2.0);
    EXPECT_FALSE(guard.check(faulty).ins_lat_velocity.valid) << step;
    EXPECT_EQ(guard.faults(), bit<Scalar>(InputFault::kInsVelocity)) << step;
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(ins_lateral_velocity_jumping_to_2_mps_while_straight_is_flagged)

// A yaw rate that jumps by 0.6 rad/s while a_y says the car drives straight stays flagged; in a steady
// turn (a_y = r v_x) the same level is plausible and is trusted again after the jump's sample.
template <typename Scalar>
void a_yaw_rate_jump_is_judged_by_the_lateral_acceleration() {
  for (const bool turning : {false, true}) {
    CruiseGuard<Scalar> guard;
    EstimatorInputs<Scalar> in = cruise_inputs<Scalar>();
    guard.check(in);
    in.yaw_rate.value = s<Scalar>(0.6);
    in.lat_accel.value = turning ? s<Scalar>(0.6 * kSpeed) : Scalar(0);
    in.lat_accel.valid = true;
    guard.check(in);  // the jump's own sample
    for (int step = 0; step < 50; ++step) {
      const EstimatorInputs<Scalar> out = guard.check(in);
      EXPECT_EQ(out.yaw_rate.valid, turning) << step;
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(a_yaw_rate_jump_is_judged_by_the_lateral_acceleration)

// A gyro offset that never jumps (issue 11 item 2, yaw rate against a_y / v): 0.1 rad/s on a straight
// road is flagged within 1.5 s, with a_y (both ride on ESC_VehicleDynamics); a turn is not judged, even
// where r and a_y / v_x part (a slide: r 0.3 rad/s with a_y for 0.2 rad/s).
template <typename Scalar>
void a_yaw_rate_offset_is_found_against_the_lateral_acceleration() {
  const std::uint16_t both = bit<Scalar>(InputFault::kYawRate) | bit<Scalar>(InputFault::kLatAccel);
  CruiseGuard<Scalar> offset;
  int flagged_at = -1;
  for (int step = 0; step < 300 && flagged_at < 0; ++step) {
    EstimatorInputs<Scalar> in = cruise_inputs<Scalar>(step);
    in.yaw_rate.value += s<Scalar>(0.1);
    offset.check(in);
    flagged_at = (offset.faults() & both) == both ? step : -1;
  }
  EXPECT_GE(flagged_at, 0);
  EXPECT_LE(flagged_at * kDt, 1.5);
  CruiseGuard<Scalar> turn;
  for (int step = 0; step < 500; ++step) {
    EstimatorInputs<Scalar> in = cruise_inputs<Scalar>(step);
    in.yaw_rate.value += s<Scalar>(0.3);
    in.lat_accel.value += s<Scalar>(0.2 * kSpeed);
    in.steering_wheel_angle.value = s<Scalar>(1.0);
    turn.check(in);
    ASSERT_EQ(turn.faults(), 0u) << step;
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(a_yaw_rate_offset_is_found_against_the_lateral_acceleration)

// An INS that reads 0.5 m/s on a straight road from its first sample (a mounting error: no jump to see)
// is flagged within 1 s; 0.1 m/s (crosswind, weaving) is not.
template <typename Scalar>
void an_ins_lateral_velocity_offset_is_found_on_a_straight_road() {
  for (const double offset : {0.5, 0.1}) {
    CruiseGuard<Scalar> guard;
    bool flagged = false;
    for (int step = 0; step < 100; ++step) {
      EstimatorInputs<Scalar> in = cruise_inputs<Scalar>(step);
      in.ins_lat_velocity.value = s<Scalar>(offset);
      flagged = !guard.check(in).ins_lat_velocity.valid;
    }
    EXPECT_EQ(flagged, offset > 0.4) << offset;
    EXPECT_EQ(guard.faults(), flagged ? bit<Scalar>(InputFault::kInsVelocity) : 0u) << offset;
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(an_ins_lateral_velocity_offset_is_found_on_a_straight_road)

}  // namespace
}  // namespace mu::est::test
