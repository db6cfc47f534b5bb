// 3-DOF force balance, wheel loads and single-track steady state against closed forms.

#include <cmath>

#include "estimator/vehicle_model.hpp"
#include "vehicle_test_support.hpp"

namespace mu::est::test {
namespace {

template <typename Scalar>
void defaults_match_reference_car() {
  const VehicleParams<Scalar> params;
  const ReferenceCar car;
  EXPECT_EQ(params.mass, s<Scalar>(car.m));
  EXPECT_EQ(params.yaw_inertia, s<Scalar>(car.iz));
  EXPECT_EQ(params.cg_to_front_axle, s<Scalar>(car.a));
  EXPECT_EQ(params.cg_to_rear_axle, s<Scalar>(car.b));
  EXPECT_EQ(params.track_front, s<Scalar>(car.tf));
  EXPECT_EQ(params.track_rear, s<Scalar>(car.tr));
  EXPECT_EQ(params.cg_height, s<Scalar>(car.h));
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(defaults_match_reference_car)

// Closed-form values of (4), evaluated by hand for m = 1412 kg, a = 1.015 m, b = 1.895 m, h = 0.54 m,
// t_f = t_r = 1.55 m, g = 9.80665 m/s^2: static m g b / 2L = 4508.5989 N, m g a / 2L = 2414.8960 N;
// at a_x = -5, a_y = 3 the pitch transfer is m a_x h / 2L = -655.0515 N per wheel and the front roll
// transfer m a_y h b / (t_f L) = 961.0240 N.
struct LoadCase {
  double ax;
  double ay;
  double fz[4];
};
constexpr LoadCase kLoadCases[] = {
    {0.0, 0.0, {4508.5989, 4508.5989, 2414.8960, 2414.8960}},
    {-5.0, 3.0, {4202.6264, 6124.6745, 1245.1007, 2274.5882}},
    {2.0, -4.0, {5527.9436, 2965.2129, 3363.2416, 1990.5916}},
};

template <typename Scalar>
void loads_match_closed_form() {
  const VehicleParams<Scalar> params;
  for (const LoadCase& c : kLoadCases) {
    const WheelLoads<Scalar> loads = wheel_loads(params, s<Scalar>(c.ax), s<Scalar>(c.ay));
    EXPECT_FALSE(loads.wheel_lifted);
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      EXPECT_NEAR(static_cast<double>(loads.normal_force[wheel]), c.fz[wheel], tolerance<Scalar>(1e-3, 5e-3))
          << "ax " << c.ax << " ay " << c.ay << " wheel " << wheel;
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(loads_match_closed_form)

template <typename Scalar>
void loads_sum_to_weight() {
  const VehicleParams<Scalar> params;
  const double weight = 1412.0 * 9.80665;
  for (double ax = -8.0; ax <= 8.0; ax += 2.0) {
    for (double ay = -6.0; ay <= 6.0; ay += 1.5) {
      const WheelLoads<Scalar> loads = wheel_loads(params, s<Scalar>(ax), s<Scalar>(ay));
      double sum = 0.0;
      for (Scalar fz : loads.normal_force) {
        sum += static_cast<double>(fz);
      }
      EXPECT_FALSE(loads.wheel_lifted) << ax << " " << ay;
      EXPECT_NEAR(sum, weight, tolerance<Scalar>(1e-6, 1e-2)) << ax << " " << ay;
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(loads_sum_to_weight)

// Front share of the roll moment 0.6: front transfer 0.6 m a_y h / t_f = 1180.6142 N at a_y = 4,
// rear 0.4 m a_y h / t_r = 787.0761 N (hand-evaluated).
template <typename Scalar>
void roll_stiffness_split_moves_lateral_transfer() {
  VehicleParams<Scalar> params;
  params.use_roll_stiffness_split = true;
  params.roll_stiffness_front_share = s<Scalar>(0.6);
  const WheelLoads<Scalar> loads = wheel_loads(params, Scalar(0), s<Scalar>(4.0));
  const double tol = tolerance<Scalar>(1e-3, 5e-3);
  EXPECT_NEAR(static_cast<double>(loads.normal_force[kFrontLeft]), 4508.5989 - 1180.6142, tol);
  EXPECT_NEAR(static_cast<double>(loads.normal_force[kFrontRight]), 4508.5989 + 1180.6142, tol);
  EXPECT_NEAR(static_cast<double>(loads.normal_force[kRearLeft]), 2414.8960 - 787.0761, tol);
  EXPECT_NEAR(static_cast<double>(loads.normal_force[kRearRight]), 2414.8960 + 787.0761, tol);

  // The static-load share b / L reproduces (4).
  params.roll_stiffness_front_share = s<Scalar>(1.895 / 2.91);
  const WheelLoads<Scalar> split = wheel_loads(params, s<Scalar>(-5.0), s<Scalar>(3.0));
  for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
    EXPECT_NEAR(static_cast<double>(split.normal_force[wheel]), kLoadCases[1].fz[wheel], tol);
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(roll_stiffness_split_moves_lateral_transfer)

// At a_y = 15 m/s^2 the inner front wheel would carry 4508.6 - 4805.1 < 0 N.
template <typename Scalar>
void lifted_wheel_is_clamped_and_flagged() {
  const VehicleParams<Scalar> params;
  const WheelLoads<Scalar> loads = wheel_loads(params, Scalar(0), s<Scalar>(15.0));
  EXPECT_TRUE(loads.wheel_lifted);
  EXPECT_EQ(loads.normal_force[kFrontLeft], params.min_wheel_load);
  EXPECT_EQ(loads.normal_force[kRearLeft], params.min_wheel_load);
  EXPECT_GT(loads.normal_force[kFrontRight], s<Scalar>(9000.0));
  for (Scalar fz : loads.normal_force) {
    EXPECT_TRUE(std::isfinite(fz));
    EXPECT_GT(fz, Scalar(0));
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(lifted_wheel_is_clamped_and_flagged)

template <typename Scalar>
void symmetric_traction_gives_no_yaw() {
  const VehicleParams<Scalar> params;
  const PerWheel<Scalar> fx = {s<Scalar>(1200.0), s<Scalar>(1200.0), s<Scalar>(800.0), s<Scalar>(800.0)};
  const PerWheel<Scalar> fy = {};
  const BodyAcceleration<Scalar> acc = body_acceleration(params, fx, fy, Scalar(0));
  EXPECT_NEAR(static_cast<double>(acc.longitudinal), 4000.0 / 1412.0, tolerance<Scalar>(1e-12, 1e-6));
  EXPECT_NEAR(static_cast<double>(acc.lateral), 0.0, 1e-12);
  EXPECT_NEAR(static_cast<double>(acc.yaw), 0.0, tolerance<Scalar>(1e-12, 1e-6));
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(symmetric_traction_gives_no_yaw)

// Axle lateral forces in the steady-state ratio a F_yf = b F_yr have no yaw moment.
template <typename Scalar>
void balanced_lateral_forces_give_no_yaw() {
  const VehicleParams<Scalar> params;
  const double rear_per_wheel = 1500.0;
  const double front_per_wheel = rear_per_wheel * 1.895 / 1.015;
  const PerWheel<Scalar> fx = {};
  const PerWheel<Scalar> fy = {s<Scalar>(front_per_wheel), s<Scalar>(front_per_wheel),
                               s<Scalar>(rear_per_wheel), s<Scalar>(rear_per_wheel)};
  const BodyAcceleration<Scalar> acc = body_acceleration(params, fx, fy, Scalar(0));
  EXPECT_NEAR(static_cast<double>(acc.lateral), 2.0 * (front_per_wheel + rear_per_wheel) / 1412.0,
              tolerance<Scalar>(1e-12, 1e-5));
  EXPECT_NEAR(static_cast<double>(acc.longitudinal), 0.0, 1e-12);
  EXPECT_NEAR(static_cast<double>(acc.yaw), 0.0, tolerance<Scalar>(1e-9, 2e-3));
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(balanced_lateral_forces_give_no_yaw)

// A left/right difference of the rear drive force turns the car by t_r/2 (F_rr - F_rl) / I_z.
template <typename Scalar>
void differential_drive_force_gives_yaw() {
  const VehicleParams<Scalar> params;
  const PerWheel<Scalar> fx = {Scalar(0), Scalar(0), s<Scalar>(500.0), s<Scalar>(1500.0)};
  const PerWheel<Scalar> fy = {};
  const BodyAcceleration<Scalar> acc = body_acceleration(params, fx, fy, Scalar(0));
  EXPECT_NEAR(static_cast<double>(acc.yaw), 0.775 * 1000.0 / 1536.7, tolerance<Scalar>(1e-12, 1e-6));
  EXPECT_NEAR(static_cast<double>(acc.longitudinal), 2000.0 / 1412.0, tolerance<Scalar>(1e-12, 1e-6));
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(differential_drive_force_gives_yaw)

// (1)-(3) of docs/method.md section 5, written out literally, for arbitrary forces and steer angles.
template <typename Scalar>
void matches_written_out_equations() {
  const VehicleParams<Scalar> params;
  const ReferenceCar car;
  Noise noise(12345u);
  for (int trial = 0; trial < 50; ++trial) {
    double fx[4];
    double fy[4];
    PerWheel<Scalar> fx_s{};
    PerWheel<Scalar> fy_s{};
    for (std::size_t w = 0; w < 4; ++w) {
      fx[w] = static_cast<double>(s<Scalar>(noise.next(4000.0)));
      fy[w] = static_cast<double>(s<Scalar>(noise.next(4000.0)));
      fx_s[w] = s<Scalar>(fx[w]);
      fy_s[w] = s<Scalar>(fy[w]);
    }
    const double d = static_cast<double>(s<Scalar>(noise.next(0.5)));
    const double c = std::cos(d);
    const double sn = std::sin(d);
    const double ax = ((fx[0] + fx[1]) * c - (fy[0] + fy[1]) * sn + fx[2] + fx[3]) / car.m;
    const double ay = ((fx[0] + fx[1]) * sn + (fy[0] + fy[1]) * c + fy[2] + fy[3]) / car.m;
    const double mz = car.a * ((fx[0] + fx[1]) * sn + (fy[0] + fy[1]) * c) - car.b * (fy[2] + fy[3]) +
                      0.5 * car.tf * ((fx[1] - fx[0]) * c + (fy[0] - fy[1]) * sn) +
                      0.5 * car.tr * (fx[3] - fx[2]);
    const BodyAcceleration<Scalar> acc = body_acceleration(params, fx_s, fy_s, s<Scalar>(d));
    EXPECT_NEAR(static_cast<double>(acc.longitudinal), ax, tolerance<Scalar>(1e-9, 2e-5));
    EXPECT_NEAR(static_cast<double>(acc.lateral), ay, tolerance<Scalar>(1e-9, 2e-5));
    EXPECT_NEAR(static_cast<double>(acc.yaw), mz / car.iz, tolerance<Scalar>(1e-9, 5e-5));
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(matches_written_out_equations)

// The rear-axle steady state agrees with the full single-track solution from the steer angle.
template <typename Scalar>
void steady_state_lateral_velocity_matches_single_track() {
  const VehicleParams<Scalar> params;
  const ReferenceCar car;
  for (double vx : {5.0, 15.0, 30.0}) {
    for (double steer : {-0.04, 0.01, 0.03}) {
      const SingleTrackSteadyState st = single_track_steady_state(car, vx, steer);
      const Scalar vy = steady_state_lateral_velocity(params, s<Scalar>(vx), s<Scalar>(st.yaw_rate),
                                                      s<Scalar>(st.lat_accel), s<Scalar>(car.cr));
      EXPECT_NEAR(static_cast<double>(vy), st.vy, tolerance<Scalar>(1e-9, 1e-5)) << vx << " " << steer;
    }
  }
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(steady_state_lateral_velocity_matches_single_track)

template <typename Scalar>
void road_wheel_angle_divides_by_ratio() {
  const VehicleParams<Scalar> params;
  EXPECT_NEAR(static_cast<double>(road_wheel_angle(params, s<Scalar>(1.6))), 0.1,
              tolerance<Scalar>(1e-15, 1e-7));
}
VEHICLE_TEST_FLOAT_AND_DOUBLE(road_wheel_angle_divides_by_ratio)

}  // namespace
}  // namespace mu::est::test
