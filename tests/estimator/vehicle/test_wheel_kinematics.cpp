// Wheel kinematics: slip angles on a steady circle, free rolling, Kiencke identities, low-speed mode
// and reverse driving.

#include <cmath>

#include "estimator/wheel_kinematics.hpp"
#include "vehicle_test_support.hpp"

// Every member compiled in both precisions, also those no test calls, so -Wconversion and
// -Wdouble-promotion see all of them.
template class mu::est::WheelKinematics<float>;
template class mu::est::WheelKinematics<double>;
template class mu::est::LowSpeedMode<float>;
template class mu::est::LowSpeedMode<double>;

namespace mu::est::test {
namespace {

template <typename Scalar>
PerWheel<Measured<Scalar>> measured_speeds(double fl, double fr, double rl, double rr) {
  PerWheel<Measured<Scalar>> speeds{};
  const double values[4] = {fl, fr, rl, rr};
  for (std::size_t w = 0; w < kNumWheels; ++w) {
    speeds[w].value = s<Scalar>(values[w]);
    speeds[w].valid = true;
  }
  return speeds;
}

template <typename Scalar>
BodyMotion<Scalar> motion(double vx, double vy, double r) {
  BodyMotion<Scalar> m;
  m.long_velocity = s<Scalar>(vx);
  m.lat_velocity = s<Scalar>(vy);
  m.yaw_rate = s<Scalar>(r);
  return m;
}

template <typename Scalar>
void expect_all_finite(const WheelSlips<Scalar>& slips) {
  for (std::size_t w = 0; w < kNumWheels; ++w) {
    EXPECT_TRUE(std::isfinite(slips.wheel_velocity[w].x));
    EXPECT_TRUE(std::isfinite(slips.wheel_velocity[w].y));
    EXPECT_TRUE(std::isfinite(slips.slip_angle[w]));
    EXPECT_TRUE(std::isfinite(slips.slip_ratio[w]));
    EXPECT_TRUE(std::isfinite(slips.kiencke_long[w]));
    EXPECT_TRUE(std::isfinite(slips.kiencke_lat[w]));
  }
}

// Steady circle R = 60 m at 15 m/s: r = v/R, a_y = v^2/R. The linear single-track model gives the axle
// slip angles from the force balance, alpha_f = m a_y b / (L C_f), alpha_r = m a_y a / (L C_r), the
// lateral velocity from the rear axle, v_y = b r - v_x alpha_r, and the steer angle
// delta = alpha_f + (v_y + a r) / v_x.
template <typename Scalar>
void steady_circle_gives_single_track_slip_angles() {
  const ReferenceCar car;
  const double vx = 15.0;
  const double radius = 60.0;
  const double r = vx / radius;
  const double ay = vx * vx / radius;
  const double alpha_f = car.m * ay * car.b / (car.length() * car.cf);
  const double alpha_r = car.m * ay * car.a / (car.length() * car.cr);
  const double vy = car.b * r - vx * alpha_r;
  const double steer = alpha_f + (vy + car.a * r) / vx;

  const VehicleParams<Scalar> params;
  const BodyMotion<Scalar> m = motion<Scalar>(vx, vy, r);
  const WheelSlips<Scalar> slips =
      compute_wheel_slips(params, m, s<Scalar>(steer), measured_speeds<Scalar>(vx, vx, vx, vx), false);

  // Axle mean against the linear model: the only differences are atan(x) - x ~ x^3/3 ~ 8e-6 and the
  // second-order track effect; 5e-5 rad is ~0.2 % of alpha.
  const double front_mean =
      0.5 * static_cast<double>(slips.slip_angle[kFrontLeft] + slips.slip_angle[kFrontRight]);
  const double rear_mean =
      0.5 * static_cast<double>(slips.slip_angle[kRearLeft] + slips.slip_angle[kRearRight]);
  EXPECT_NEAR(front_mean, alpha_f, 5e-5);
  EXPECT_NEAR(rear_mean, alpha_r, 5e-5);

  // Per wheel against the exact geometric closed form of docs/method.md section 5.
  const double tol = tolerance<Scalar>(1e-12, 2e-6);
  EXPECT_NEAR(static_cast<double>(slips.slip_angle[kFrontLeft]),
              steer - std::atan((vy + car.a * r) / (vx - 0.5 * car.tf * r)), tol);
  EXPECT_NEAR(static_cast<double>(slips.slip_angle[kFrontRight]),
              steer - std::atan((vy + car.a * r) / (vx + 0.5 * car.tf * r)), tol);
  EXPECT_NEAR(static_cast<double>(slips.slip_angle[kRearLeft]),
              -std::atan((vy - car.b * r) / (vx - 0.5 * car.tr * r)), tol);
  EXPECT_NEAR(static_cast<double>(slips.slip_angle[kRearRight]),
              -std::atan((vy - car.b * r) / (vx + 0.5 * car.tr * r)), tol);
  for (std::size_t w = 0; w < kNumWheels; ++w) {
    EXPECT_TRUE(slips.slip_angle_valid[w]);
    EXPECT_GT(slips.slip_angle[w], Scalar(0)) << "left turn: every tyre pushes left";
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(steady_circle_gives_single_track_slip_angles)

template <typename Scalar>
void free_rolling_straight_gives_zero_slip() {
  const VehicleParams<Scalar> params;
  for (double vx : {3.0, 13.9, 40.0, -3.0, -8.0}) {
    const WheelSlips<Scalar> slips = compute_wheel_slips(params, motion<Scalar>(vx, 0.0, 0.0), Scalar(0),
                                                         measured_speeds<Scalar>(vx, vx, vx, vx), false);
    for (std::size_t w = 0; w < kNumWheels; ++w) {
      EXPECT_TRUE(slips.slip_ratio_valid[w]);
      EXPECT_EQ(slips.slip_ratio[w], Scalar(0)) << vx;
      EXPECT_EQ(slips.kiencke_long[w], Scalar(0)) << vx;
      EXPECT_EQ(slips.kiencke_lat[w], Scalar(0)) << vx;
      EXPECT_EQ(slips.slip_angle[w], Scalar(0)) << vx;
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(free_rolling_straight_gives_zero_slip)

// In a turn the outer wheels turn faster than the inner ones; rolling freely, none of that is slip.
template <typename Scalar>
void free_rolling_in_a_turn_gives_zero_slip_ratio() {
  const ReferenceCar car;
  const VehicleParams<Scalar> params;
  const double vx = 8.0;
  const double vy = 0.2;
  const double r = 0.6;
  const double steer = 0.25;
  double speed[4];
  for (int w = 0; w < 4; ++w) {
    speed[w] = wheel_heading_speed(car, w, vx, vy, r, steer);
  }
  ASSERT_GT(speed[kFrontRight] - speed[kFrontLeft], 0.5);
  const WheelSlips<Scalar> slips =
      compute_wheel_slips(params, motion<Scalar>(vx, vy, r), s<Scalar>(steer),
                          measured_speeds<Scalar>(speed[0], speed[1], speed[2], speed[3]), false);
  for (std::size_t w = 0; w < kNumWheels; ++w) {
    EXPECT_NEAR(static_cast<double>(slips.slip_ratio[w]), 0.0, tolerance<Scalar>(1e-12, 1e-6)) << w;
    EXPECT_NEAR(static_cast<double>(slips.kiencke_long[w]), 0.0, tolerance<Scalar>(1e-12, 1e-6)) << w;
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(free_rolling_in_a_turn_gives_zero_slip_ratio)

// Pure rotation about a point on the rear axle line (v_y = b r): the rear wheels roll without any
// slip angle, and the wheel-frame velocities are the rigid-body ones.
template <typename Scalar>
void rotation_about_rear_axle_line_gives_no_rear_slip_angle() {
  const ReferenceCar car;
  const VehicleParams<Scalar> params;
  const double r = 0.5;
  const double vy = car.b * r;
  const WheelSlips<Scalar> slips = compute_wheel_slips(params, motion<Scalar>(10.0, vy, r), Scalar(0),
                                                       measured_speeds<Scalar>(10, 10, 10, 10), false);
  const double tol = tolerance<Scalar>(1e-14, 1e-6);
  EXPECT_NEAR(static_cast<double>(slips.slip_angle[kRearLeft]), 0.0, tol);
  EXPECT_NEAR(static_cast<double>(slips.slip_angle[kRearRight]), 0.0, tol);
  EXPECT_NEAR(static_cast<double>(slips.wheel_velocity[kRearLeft].x), 10.0 - 0.775 * r, tol * 10);
  EXPECT_NEAR(static_cast<double>(slips.wheel_velocity[kRearRight].x), 10.0 + 0.775 * r, tol * 10);
  EXPECT_NEAR(static_cast<double>(slips.wheel_velocity[kFrontLeft].y), vy + car.a * r, tol * 10);
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(rotation_about_rear_axle_line_gives_no_rear_slip_angle)

// MF kappa and Kiencke s_L, s_S against their definitions, braking and driving, with a slip angle.
// Kiencke's own identities: braking s_S = sin(alpha), driving s_S = (1 - s_L) tan(alpha).
template <typename Scalar>
void slip_ratios_follow_definitions() {
  const Scalar floor = Scalar(1);
  PlaneVector<Scalar> v;
  v.x = s<Scalar>(20.0);
  v.y = s<Scalar>(-1.0);
  const double alpha = std::atan(1.0 / 20.0);
  const double tol = tolerance<Scalar>(1e-12, 1e-6);
  EXPECT_NEAR(static_cast<double>(slip_angle(v)), alpha, tol);

  EXPECT_NEAR(static_cast<double>(slip_ratio(s<Scalar>(18.0), v.x, floor)), -0.1, tol);
  const KienckeSlip<Scalar> braking = kiencke_slip(s<Scalar>(18.0), v, floor);
  EXPECT_NEAR(static_cast<double>(braking.longitudinal), -0.1, tol);
  EXPECT_NEAR(static_cast<double>(braking.lateral), std::sin(alpha), tol);

  EXPECT_NEAR(static_cast<double>(slip_ratio(s<Scalar>(22.0), v.x, floor)), 0.1, tol);
  const KienckeSlip<Scalar> driving = kiencke_slip(s<Scalar>(22.0), v, floor);
  EXPECT_NEAR(static_cast<double>(driving.longitudinal), 2.0 / 22.0, tol);
  EXPECT_NEAR(static_cast<double>(driving.lateral), (1.0 - 2.0 / 22.0) * std::tan(alpha), tol);

  // A locked wheel is full slip; a wheel spinning backwards while the car moves forward stays at -1.
  EXPECT_NEAR(static_cast<double>(kiencke_slip(Scalar(0), v, floor).longitudinal), -1.0, tol);
  EXPECT_EQ(kiencke_slip(s<Scalar>(-5.0), v, floor).longitudinal, Scalar(-1));
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(slip_ratios_follow_definitions)

// Reverse at 5 m/s: a wheel turning faster backwards pushes the car backwards (kappa < 0), a slower one
// brakes it (kappa > 0, the force points forward). Sliding to the left while reversing gives a tyre
// force to the right (alpha < 0), as in forward driving.
template <typename Scalar>
void reverse_driving_keeps_force_signs() {
  const VehicleParams<Scalar> params;
  const WheelSlips<Scalar> slips = compute_wheel_slips(params, motion<Scalar>(-5.0, 0.3, 0.0), Scalar(0),
                                                       measured_speeds<Scalar>(-5.5, -4.5, -5.0, 0.0), false);
  expect_all_finite(slips);
  const double tol = tolerance<Scalar>(1e-12, 1e-6);
  EXPECT_NEAR(static_cast<double>(slips.slip_ratio[kFrontLeft]), -0.1, tol);
  EXPECT_NEAR(static_cast<double>(slips.kiencke_long[kFrontLeft]), -0.5 / 5.5, tol);
  EXPECT_NEAR(static_cast<double>(slips.slip_ratio[kFrontRight]), 0.1, tol);
  EXPECT_NEAR(static_cast<double>(slips.kiencke_long[kFrontRight]), 0.1, tol);
  EXPECT_NEAR(static_cast<double>(slips.slip_ratio[kRearLeft]), 0.0, tol);
  EXPECT_NEAR(static_cast<double>(slips.slip_ratio[kRearRight]), 1.0, tol) << "locked wheel in reverse";
  EXPECT_NEAR(static_cast<double>(slips.kiencke_long[kRearRight]), 1.0, tol);
  for (std::size_t w = 0; w < kNumWheels; ++w) {
    EXPECT_NEAR(static_cast<double>(slips.slip_angle[w]), -std::atan(0.3 / 5.0), tol);
    EXPECT_LT(slips.kiencke_lat[w], Scalar(0));
    EXPECT_TRUE(slips.slip_angle_valid[w]);
    EXPECT_TRUE(slips.slip_ratio_valid[w]);
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(reverse_driving_keeps_force_signs)

// Reversing on a steady circle: the rear axle's slip angle from the kinematics, times C_r, gives the
// rear axle force of the steady-state balance, m a_y a / L, with the v_y of the single-track model.
template <typename Scalar>
void reverse_circle_is_consistent_with_single_track() {
  const ReferenceCar car;
  const VehicleParams<Scalar> params;
  const double vx = -4.0;
  const double r = -0.2;  // reversing while turning right at the front: the car rotates clockwise
  const double ay = vx * r;
  const Scalar vy =
      steady_state_lateral_velocity(params, s<Scalar>(vx), s<Scalar>(r), s<Scalar>(ay), s<Scalar>(car.cr));
  const WheelSlips<Scalar> slips =
      compute_wheel_slips(params, motion<Scalar>(vx, static_cast<double>(vy), r), Scalar(0),
                          measured_speeds<Scalar>(vx, vx, vx, vx), false);
  const double rear_mean =
      0.5 * static_cast<double>(slips.slip_angle[kRearLeft] + slips.slip_angle[kRearRight]);
  EXPECT_NEAR(car.cr * rear_mean, car.m * ay * car.a / car.length(), 2.0);  // N, of ~390 N
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(reverse_circle_is_consistent_with_single_track)

template <typename Scalar>
void low_speed_values_never_blow_up() {
  const VehicleParams<Scalar> params;
  for (double vx : {0.0, 1e-6, -1e-6, -5.0}) {
    WheelKinematics<Scalar> kinematics(params);
    const WheelSlips<Scalar> slips = kinematics.update(motion<Scalar>(vx, 1e-7, 1e-3), s<Scalar>(0.3),
                                                       measured_speeds<Scalar>(0.5, 0, -0.5, 1e-6));
    expect_all_finite(slips);
    const bool expect_low = std::fabs(vx) < 1.5;
    EXPECT_EQ(slips.low_speed, expect_low) << vx;
    for (std::size_t w = 0; w < kNumWheels; ++w) {
      EXPECT_EQ(slips.slip_angle_valid[w], !expect_low) << vx;
      EXPECT_EQ(slips.slip_ratio_valid[w], !expect_low) << vx;
      if (expect_low) {
        EXPECT_EQ(slips.slip_ratio[w], Scalar(0));
        EXPECT_EQ(slips.slip_angle[w], Scalar(0));
        EXPECT_EQ(slips.kiencke_long[w], Scalar(0));
        EXPECT_EQ(slips.kiencke_lat[w], Scalar(0));
      }
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(low_speed_values_never_blow_up)

// Even without the low-speed flag, the floors keep every slip finite at v_x = 0.
template <typename Scalar>
void slip_functions_are_finite_at_standstill() {
  PlaneVector<Scalar> still;
  EXPECT_EQ(slip_angle(still), Scalar(0));
  EXPECT_TRUE(std::isfinite(slip_ratio(s<Scalar>(3.0), Scalar(0), Scalar(1))));
  const KienckeSlip<Scalar> k = kiencke_slip(s<Scalar>(3.0), still, Scalar(1));
  EXPECT_TRUE(std::isfinite(k.longitudinal));
  EXPECT_TRUE(std::isfinite(k.lateral));
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(slip_functions_are_finite_at_standstill)

template <typename Scalar>
void low_speed_mode_has_hysteresis() {
  const VehicleParams<Scalar> params;  // enter below 1.5 m/s, leave above 2.5 m/s
  LowSpeedMode<Scalar> mode;
  EXPECT_TRUE(mode.active()) << "speed unknown at start";
  const struct {
    double speed;
    bool low;
  } steps[] = {{0.0, true},   {2.0, true},  {2.4, true},  {2.6, false}, {2.0, false},
               {1.6, false},  {1.4, true},  {2.0, true},  {-2.0, true}, {-2.6, false},
               {-1.6, false}, {-1.0, true}, {kNaN, true}, {3.0, false}, {kInf, true}};
  for (const auto& step : steps) {
    EXPECT_EQ(mode.update(params, s<Scalar>(step.speed)), step.low) << step.speed;
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(low_speed_mode_has_hysteresis)

template <typename Scalar>
void invalid_inputs_give_invalid_zero_slips() {
  const VehicleParams<Scalar> params;
  PerWheel<Measured<Scalar>> speeds = measured_speeds<Scalar>(10, 10, 10, 10);
  speeds[kRearLeft].valid = false;
  speeds[kRearLeft].value = s<Scalar>(kNaN);
  speeds[kRearRight].value = s<Scalar>(kInf);
  const WheelSlips<Scalar> slips =
      compute_wheel_slips(params, motion<Scalar>(10.0, 0.0, 0.0), Scalar(0), speeds, false);
  expect_all_finite(slips);
  EXPECT_TRUE(slips.slip_ratio_valid[kFrontLeft]);
  EXPECT_FALSE(slips.slip_ratio_valid[kRearLeft]);
  EXPECT_FALSE(slips.slip_ratio_valid[kRearRight]);
  EXPECT_TRUE(slips.slip_angle_valid[kRearLeft]) << "the slip angle does not need the wheel speed";

  const WheelSlips<Scalar> nan_motion =
      compute_wheel_slips(params, motion<Scalar>(kNaN, 0.0, 0.0), Scalar(0), speeds, false);
  expect_all_finite(nan_motion);
  for (std::size_t w = 0; w < kNumWheels; ++w) {
    EXPECT_FALSE(nan_motion.slip_angle_valid[w]);
    EXPECT_FALSE(nan_motion.slip_ratio_valid[w]);
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(invalid_inputs_give_invalid_zero_slips)

// The free-rolling v_x inverts the wheel kinematics for every wheel, also steered and in a turn.
template <typename Scalar>
void free_rolling_velocity_inverts_kinematics() {
  const ReferenceCar car;
  const VehicleParams<Scalar> params;
  const double vx = 12.0;
  const double vy = -0.3;
  const double r = 0.4;
  const double steer = 0.2;
  for (std::size_t w = 0; w < kNumWheels; ++w) {
    const double speed = wheel_heading_speed(car, static_cast<int>(w), vx, vy, r, steer);
    const Scalar back = free_rolling_long_velocity(params, w, s<Scalar>(speed), s<Scalar>(vy), s<Scalar>(r),
                                                   s<Scalar>(steer));
    EXPECT_NEAR(static_cast<double>(back), vx, tolerance<Scalar>(1e-12, 1e-5)) << w;
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(free_rolling_velocity_inverts_kinematics)

}  // namespace
}  // namespace mu::est::test
