// Truth-plant sanity against closed forms: steady cornering kinematics and roll statics, ABS braking at
// the friction limit of each typical road, free rolling, coast-down, split-mu, standstill and reverse,
// relaxation lag, pitch dynamics, determinism.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "plant/driver.hpp"
#include "plant/plant.hpp"
#include "plant_test_support.hpp"

namespace mu::sim {
namespace {

using test::FixedCommandDriver;
using test::rolling_straight;
using test::speed_of;
using test::step_until;

constexpr double kPi = 3.14159265358979323846;

double drag_deceleration(const PlantVehicleParams& p, double speed) {
  return 0.5 * p.air_density * p.drag_area * speed * speed / p.mass;
}

struct CircleAverages {
  double specific_force = 0.0;  // |(ax, ay)|
  double lateral = 0.0;         // ay
  double speed = 0.0;
  double cg_radius = 0.0;
  double roll = 0.0;
  double transfer_moment = 0.0;        // sum over axles of (Fz_right - Fz_left) * track / 2
  double front_transfer_moment = 0.0;  // the front axle's part
  double load_sum = 0.0;
};

// Speed-controlled pure-pursuit run on a circle through the origin, heading +x; averages over the last
// `window_s` after `settle_s`.
CircleAverages drive_circle(double radius, double speed, TurnDirection direction, double settle_s,
                            double window_s) {
  const PlantVehicleParams p;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, rolling_straight(speed));
  ManoeuvreDriver driver(
      p, SpeedProfile::constant(speed),
      std::make_unique<PathFollower>(p, std::make_unique<CirclePath>(Pose{}, radius, direction)));
  const double turn = direction == TurnDirection::kLeft ? 1.0 : -1.0;
  CircleAverages avg;
  int n = 0;
  run(plant, driver, settle_s + window_s, [&](const PlantTruth& t) {
    if (t.time_s <= settle_s) {
      return;
    }
    const auto& w = t.wheel;
    avg.specific_force += std::hypot(t.ax, t.ay);
    avg.lateral += t.ay;
    avg.speed += speed_of(t);
    avg.cg_radius += std::hypot(t.x, t.y - turn * radius);
    avg.roll += t.roll;
    const double front = 0.5 * (w[kFrontRight].fz - w[kFrontLeft].fz) * p.track_front;
    avg.front_transfer_moment += front;
    avg.transfer_moment += front + 0.5 * (w[kRearRight].fz - w[kRearLeft].fz) * p.track_rear;
    avg.load_sum += w[0].fz + w[1].fz + w[2].fz + w[3].fz;
    ++n;
  });
  for (double* v : {&avg.specific_force, &avg.lateral, &avg.speed, &avg.cg_radius, &avg.roll,
                    &avg.transfer_moment, &avg.front_transfer_moment, &avg.load_sum}) {
    *v /= n;
  }
  return avg;
}

// On a circle at constant speed the CG's acceleration is v^2/R towards the centre, so the specific force
// the plant reports (from its tyre forces) must equal v^2/R of the path it actually drives.
TEST(plant, SteadyCircleLateralAccelerationIsVSquaredOverR) {
  constexpr double kRadius = 40.0;
  constexpr double kSpeed = 12.0;  // 3.6 m/s^2, well inside the friction limit of mu = 1
  for (const TurnDirection direction : {TurnDirection::kLeft, TurnDirection::kRight}) {
    const CircleAverages avg = drive_circle(kRadius, kSpeed, direction, 15.0, 5.0);
    const double expected = avg.speed * avg.speed / kRadius;
    EXPECT_NEAR(avg.specific_force, expected, 0.02 * expected);
    EXPECT_GT(avg.lateral * (direction == TurnDirection::kLeft ? 1.0 : -1.0), 0.0);
    EXPECT_NEAR(avg.cg_radius, kRadius, 0.01 * kRadius);
    EXPECT_NEAR(avg.speed, kSpeed, 0.01 * kSpeed);
  }
}

// Statics of a body rolling about a ground-level axis: k phi = m h a_y + m g h phi, so
// phi = m h a_y / (k - m g h); the springs pass that moment to the ground as load transfer, shared by the
// front roll-stiffness share; the loads still sum to m g.
TEST(plant, SteadyCornerRollAndLoadTransferMatchStatics) {
  const PlantVehicleParams p;
  const CircleAverages avg = drive_circle(40.0, 14.0, TurnDirection::kLeft, 15.0, 3.0);
  const double m = p.mass;
  const double h = p.cg_height;
  const double expected_roll = m * h * avg.lateral / (p.roll_stiffness - m * kGravity * h);
  EXPECT_NEAR(avg.roll, expected_roll, 0.02 * expected_roll);
  const double expected_moment = m * h * (avg.lateral + kGravity * avg.roll);
  EXPECT_NEAR(avg.transfer_moment, expected_moment, 0.01 * expected_moment);
  EXPECT_NEAR(avg.front_transfer_moment / avg.transfer_moment, p.roll_stiffness_front_share, 0.01);
  EXPECT_NEAR(avg.load_sum, m * kGravity, 1e-9 * m * kGravity);
}

// "mu g" in mode (a): every tyre's peak force is mu_road Fz at any load (the MF's own peak is normalised
// away) and the loads sum to m g, so load transfer leaves the friction limit at mu m g as long as each
// wheel's ABS holds its own wheel near its peak. Rolling resistance is a torque at the wheel and is
// absorbed inside that limit (the brakes need correspondingly less torque), so it adds nothing. Drag
// acts on the body outside the tyre forces and is subtracted. The ABS holds 0.12 where the peaks lie at
// 0.13-0.16 on the flat top of the curve (about 1 % lower), hence 5 %.
TEST(plant, AbsBrakingDecelerationIsMuGOnEachTypicalRoad) {
  const PlantVehicleParams p;
  for (const double mu : {1.17, 1.09, 0.80, 0.38, 0.19, 0.05}) {
    SCOPED_TRACE(mu);
    Plant plant(p, RoadMap(mu), RoadMode::kConsistent, rolling_straight(20.0));
    ManoeuvreDriver driver(p, std::nullopt, nullptr,
                           {{0.2, INFINITY, LongitudinalAction::kDecelerate, 1.5 * mu * kGravity}});
    double t_start = -1.0;
    double v_start = 0.0;
    double drag_sum = 0.0;
    double slip_sum = 0.0;
    int samples = 0;
    int abs_samples = 0;
    const bool reached = step_until(
        plant, driver, 60.0, [](const PlantTruth& t) { return speed_of(t) < 5.0; },
        [&](const PlantTruth& t) {
          if (t_start < 0.0 && speed_of(t) < 18.0) {
            t_start = t.time_s;
            v_start = speed_of(t);
          }
          if (t_start < 0.0) {
            return;
          }
          drag_sum += drag_deceleration(p, speed_of(t));
          for (const WheelTruth& w : t.wheel) {
            slip_sum += -w.kappa;
            abs_samples += w.abs_active ? 1 : 0;
          }
          ++samples;
        });
    ASSERT_TRUE(reached);
    const double deceleration = (v_start - speed_of(plant.truth())) / (plant.truth().time_s - t_start);
    const double friction_deceleration = deceleration - drag_sum / samples;
    EXPECT_NEAR(friction_deceleration, mu * kGravity, 0.05 * mu * kGravity);
    EXPECT_NEAR(slip_sum / (4.0 * samples), p.abs.target_slip, 0.01);
    EXPECT_GT(abs_samples, static_cast<int>(0.95 * 4 * samples));
  }
}

// Published Pacejka (2006) Table A3.1 coefficients, typed in here from docs/method.md 4.4 so that the
// expected free-rolling slip does not come from the code under test.
struct Mf2006Longitudinal {
  double fnomin = 4000.0;
  double pdx1 = 1.210, pdx2 = -0.037;
  double pkx1 = 21.51, pkx2 = -0.163, pkx3 = 0.245;
  double phx1 = -0.002, phx2 = 0.002;
};

// A free-rolling wheel carries only the rolling-resistance force -f_r Fz. With the MF linear near zero
// slip, Fx = K_eff (kappa + S_Hx), so it rolls at kappa0 = -S_Hx - f_r Fz / K_eff, where S_Hx is the
// tyre's horizontal shift and K_eff = (mu / mu_MF) K_x in mode (a).
TEST(plant, FreeRollingWheelSpeedsMatchVehicleSpeed) {
  const PlantVehicleParams p;
  constexpr double kMu = 1.0;
  Plant plant(p, RoadMap(kMu), RoadMode::kConsistent, rolling_straight(20.0));
  ManoeuvreDriver coasting(p, std::nullopt, nullptr);
  run(plant, coasting, 1.0);
  const Mf2006Longitudinal c;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    SCOPED_TRACE(i);
    const WheelTruth& w = plant.truth().wheel[i];
    const double ratio = w.circumferential_speed / w.centre_speed_x;
    EXPECT_NEAR(ratio, 1.0, 0.003);  // the headline: wheel speed = vehicle speed within 0.3 %
    const double dfz = (w.fz - c.fnomin) / c.fnomin;
    const double k_x = w.fz * (c.pkx1 + c.pkx2 * dfz) * std::exp(c.pkx3 * dfz);
    const double k_eff = kMu / (c.pdx1 + c.pdx2 * dfz) * k_x;
    const double expected_slip = -(c.phx1 + c.phx2 * dfz) - p.rolling_resistance * w.fz / k_eff;
    EXPECT_NEAR(ratio - 1.0, expected_slip, 1e-4);
  }
}

// Coasting, the car decelerates by (f_r m g + drag) / (m + sum J / R^2): the wheels' spin inertia slows
// down with the car.
TEST(plant, CoastDownDeceleratesByDragAndRollingResistance) {
  const PlantVehicleParams p;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, rolling_straight(25.0));
  ManoeuvreDriver coasting(p, std::nullopt, nullptr);
  run(plant, coasting, 0.5);
  const double v0 = plant.truth().vx;
  const double t0 = plant.truth().time_s;
  double previous = v0;
  bool monotone = true;
  double v2_sum = 0.0;
  int n = 0;
  run(plant, coasting, 1.0, [&](const PlantTruth& t) {
    monotone = monotone && t.vx < previous;
    previous = t.vx;
    v2_sum += t.vx * t.vx;
    ++n;
  });
  EXPECT_TRUE(monotone);
  const double deceleration = (v0 - plant.truth().vx) / (plant.truth().time_s - t0);
  const double expected =
      (p.rolling_resistance * p.mass * kGravity + 0.5 * p.air_density * p.drag_area * v2_sum / n) /
      p.equivalent_mass();
  EXPECT_NEAR(deceleration, expected, 0.01 * expected);
}

double yaw_after_braking(const RoadMap& road) {
  const PlantVehicleParams p;
  Plant plant(p, road, RoadMode::kConsistent, rolling_straight(25.0));
  ManoeuvreDriver driver(p, std::nullopt, nullptr, {{0.2, INFINITY, LongitudinalAction::kDecelerate, 8.0}});
  run(plant, driver, 1.2);
  return plant.truth().yaw;
}

// The high-mu side brakes harder, so the car turns towards it (ISO 14512 without steering correction).
// Measured against the same stop on a uniform road, which drifts too (the unmirrored tyre set pulls
// under braking), so that only the split-mu part counts.
TEST(plant, SplitMuBrakingYawsTowardTheHighMuSide) {
  constexpr double kLow = 0.2;
  constexpr double kHigh = 0.9;
  RoadMap left_high(kLow);
  left_high.add({-INFINITY, INFINITY, RoadSide::kLeft, kHigh, std::nullopt});
  RoadMap right_high(kLow);
  right_high.add({-INFINITY, INFINITY, RoadSide::kRight, kHigh, std::nullopt});
  const double ten_degrees = 10.0 * kPi / 180.0;
  const double uniform = yaw_after_braking(RoadMap(kHigh));
  EXPECT_GT(yaw_after_braking(left_high) - uniform, ten_degrees);
  EXPECT_LT(yaw_after_braking(right_high) - uniform, -ten_degrees);
}

std::vector<std::uint64_t> bits_of(const PlantTruth& t) {
  std::vector<double> values = {t.time_s,
                                t.x,
                                t.y,
                                t.yaw,
                                t.vx,
                                t.vy,
                                t.yaw_rate,
                                t.yaw_acceleration,
                                t.ax,
                                t.ay,
                                t.steering_wheel_angle,
                                t.road_wheel_angle,
                                t.roll,
                                t.pitch,
                                t.distance};
  for (const WheelTruth& w : t.wheel) {
    values.insert(values.end(), {w.mu_peak, w.kappa, w.alpha, w.fz, w.fx, w.fy, w.omega,
                                 w.circumferential_speed, w.net_torque, w.kappa_transient, w.alpha_transient,
                                 w.centre_speed_x, w.drive_torque, w.brake_torque, w.abs_active ? 1.0 : 0.0});
  }
  std::vector<std::uint64_t> bits(values.size());
  std::memcpy(bits.data(), values.data(), values.size() * sizeof(double));
  return bits;
}

std::vector<std::uint64_t> record_sine_with_dwell_on_patches() {
  const PlantVehicleParams p;
  RoadMap road(1.0);
  road.add({20.0, 40.0, RoadSide::kBoth, 0.4, std::nullopt});
  road.add({30.0, 60.0, RoadSide::kRight, 0.15, est::RoadId::kSnow});
  Plant plant(p, road, RoadMode::kKiencke, rolling_straight(22.0));
  ManoeuvreDriver driver(p, SpeedProfile::constant(22.0), std::make_unique<SineWithDwell>(0.3, 1.5),
                         {{2.0, 2.5, LongitudinalAction::kDecelerate, 3.0}});
  std::vector<std::uint64_t> record;
  run(plant, driver, 3.0, [&record](const PlantTruth& t) {
    const std::vector<std::uint64_t> bits = bits_of(t);
    record.insert(record.end(), bits.begin(), bits.end());
  });
  return record;
}

TEST(plant, RunsAreBitIdentical) {
  const std::vector<std::uint64_t> first = record_sine_with_dwell_on_patches();
  const std::vector<std::uint64_t> second = record_sine_with_dwell_on_patches();
  ASSERT_EQ(first.size(), second.size());
  EXPECT_TRUE(first == second);
}

bool all_finite(const PlantTruth& t) {
  for (const std::uint64_t b : bits_of(t)) {
    double v = 0.0;
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) {
      return false;
    }
  }
  return true;
}

// Low-speed manoeuvring: from rest to 3 m/s, stop, reverse at -2 m/s, stop and stay held by the brakes.
TEST(plant, ReverseAndStandstillStayFiniteAndStop) {
  const PlantVehicleParams p;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, PlantInitialState{});
  ManoeuvreDriver driver(p,
                         SpeedProfile::table({{1.0, 0.0},
                                              {3.0, 3.0},
                                              {6.0, 3.0},
                                              {8.0, 0.0},
                                              {10.0, 0.0},
                                              {12.0, -2.0},
                                              {15.0, -2.0},
                                              {17.0, 0.0}}),
                         nullptr);
  bool finite = true;
  double max_speed = 0.0;
  double min_speed = 0.0;
  double x_at_20s = 0.0;
  double max_speed_at_rest = 0.0;
  run(plant, driver, 22.0, [&](const PlantTruth& t) {
    finite = finite && all_finite(t);
    max_speed = std::max(max_speed, t.vx);
    min_speed = std::min(min_speed, t.vx);
    if (std::abs(t.time_s - 20.0) < 0.5 * kPlantStepS) {
      x_at_20s = t.x;
    }
    if (t.time_s > 20.0 || (t.time_s > 9.5 && t.time_s < 10.0)) {
      max_speed_at_rest = std::max(max_speed_at_rest, std::abs(t.vx));
    }
  });
  EXPECT_TRUE(finite);
  EXPECT_NEAR(max_speed, 3.0, 0.2);
  EXPECT_NEAR(min_speed, -2.0, 0.2);
  EXPECT_LT(max_speed_at_rest, 1e-3);
  EXPECT_LT(std::abs(plant.truth().x - x_at_20s), 1e-3);
  for (const WheelTruth& w : plant.truth().wheel) {
    EXPECT_GT(w.brake_torque, 0.0);
    EXPECT_LT(std::abs(w.omega), 1e-3);
  }
}

// The brake is stiction at rest: it holds against any smaller drive torque without creeping, and lets go
// when the drive torque is larger.
TEST(plant, BrakeHoldsAtStandstillAgainstSmallerDriveTorque) {
  const PlantVehicleParams p;
  DriverCommand held;
  held.drive_torque = {300.0, 300.0, 0.0, 0.0};
  held.brake_torque = {600.0, 600.0, 600.0, 600.0};
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, PlantInitialState{});
  FixedCommandDriver holding(held);
  run(plant, holding, 3.0);
  EXPECT_LT(std::abs(plant.truth().x), 1e-3);
  EXPECT_LT(std::abs(plant.truth().vx), 1e-4);

  DriverCommand overpowered;
  overpowered.drive_torque = {900.0, 900.0, 0.0, 0.0};
  overpowered.brake_torque = {600.0, 600.0, 0.0, 0.0};
  FixedCommandDriver pulling(overpowered);
  run(plant, pulling, 3.0);
  EXPECT_GT(plant.truth().vx, 0.5);
}

// Level crossing of a sampled signal, interpolated linearly between steps.
double crossing_time(const std::vector<std::pair<double, double>>& samples, double level) {
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const auto [t0, f0] = samples[i - 1];
    const auto [t1, f1] = samples[i];
    if ((f0 - level) * (f1 - level) <= 0.0 && f1 != f0) {
      return t0 + (level - f0) / (f1 - f0) * (t1 - t0);
    }
  }
  return -1.0;
}

// A first-order lag sigma dk/dt + v k = v k_kinematic reaches 1 - 1/e = 63.2 % of a step at t = sigma / v.
// The slip step is small so that the force stays proportional to the lagged slip. The front-left wheel
// gets a huge spin inertia so that its kinematic slip stays a step while the force builds.
TEST(plant, RelaxationLengthDelaysLongitudinalForce) {
  PlantVehicleParams p;
  p.wheel_inertia_front = 1e4;
  constexpr double kSpeed = 20.0;
  constexpr double kSlip = 0.005;
  PlantInitialState initial = rolling_straight(kSpeed);
  initial.contact_relaxed = false;
  const double rolling = kSpeed / p.rolling_radius;
  initial.wheel_omega = std::array<double, 4>{rolling * (1.0 + kSlip), rolling, rolling, rolling};
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, initial);
  const WheelTruth& start = plant.truth().wheel[kFrontLeft];
  const SurfaceTyre tyre(p.tyre, plant.road().surface(0), RoadMode::kConsistent);
  const double f0 = start.fx;
  const double f_steady = tyre.forces(start.kappa, 0.0, start.fz, 1.0).fx;
  std::vector<std::pair<double, double>> samples = {{0.0, f0}};
  ManoeuvreDriver coasting(p, std::nullopt, nullptr);
  run(plant, coasting, 0.05,
      [&](const PlantTruth& t) { samples.emplace_back(t.time_s, t.wheel[kFrontLeft].fx); });
  const double tau = p.relaxation_length_x / kSpeed;
  EXPECT_NEAR(crossing_time(samples, f0 + (1.0 - std::exp(-1.0)) * (f_steady - f0)), tau, 0.05 * tau);
}

// The same for the slip angle after a steer step, from a settled straight run so that only the slip angle
// steps. At 40 m/s the car's own lateral and yaw response changes the front slip angle by under 2 %
// within sigma_y / v.
TEST(plant, RelaxationLengthDelaysLateralForce) {
  const PlantVehicleParams p;
  constexpr double kSpeed = 40.0;
  constexpr double kSteer = 0.003;  // road-wheel angle [rad]
  constexpr double kStepTime = 1.0;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, rolling_straight(kSpeed));
  // Starting half a step early puts the whole step into the command read at kStepTime.
  ManoeuvreDriver steering(
      p, std::nullopt,
      std::make_unique<StepSteer>(kStepTime - 0.5 * kPlantStepS, kSteer * p.steering_ratio, 1e9));
  run(plant, steering, kStepTime);
  const WheelTruth before = plant.truth().wheel[kFrontLeft];
  const SurfaceTyre tyre(p.tyre, plant.road().surface(0), RoadMode::kConsistent);
  const double f0 = before.fy;
  const double f_steady = tyre.forces(before.kappa_transient, before.alpha + kSteer, before.fz, 1.0).fy;
  std::vector<std::pair<double, double>> samples = {{0.0, f0}};
  run(plant, steering, 0.05,
      [&](const PlantTruth& t) { samples.emplace_back(t.time_s - kStepTime, t.wheel[kFrontLeft].fy); });
  const double tau = p.relaxation_length_y / plant.truth().vx;
  EXPECT_NEAR(crossing_time(samples, f0 + (1.0 - std::exp(-1.0)) * (f_steady - f0)), tau, 0.05 * tau);
}

// Load transfer is carried by the pitch mode, not applied instantly: 30 ms after the brakes go on (a tenth
// of the time the 1.7 Hz mode takes to its first peak) the front axle has less than half of its final extra
// load; settled, the pitch angle is the static -h sum(Fx) / (k - m g h) and the front axle carries k theta /
// L.
TEST(plant, PitchModeCarriesTheLongitudinalLoadTransfer) {
  const PlantVehicleParams p;
  Plant plant(p, RoadMap(1.0), RoadMode::kConsistent, rolling_straight(20.0));
  const double static_front = plant.truth().wheel[kFrontLeft].fz + plant.truth().wheel[kFrontRight].fz;
  ManoeuvreDriver driver(p, std::nullopt, nullptr, {{0.5, INFINITY, LongitudinalAction::kDecelerate, 4.0}});
  run(plant, driver, 0.53);
  const double early_front = plant.truth().wheel[kFrontLeft].fz + plant.truth().wheel[kFrontRight].fz;
  run(plant, driver, 1.5);
  const PlantTruth& t = plant.truth();
  const double settled_front = t.wheel[kFrontLeft].fz + t.wheel[kFrontRight].fz;
  double tyre_force_x = 0.0;
  for (const WheelTruth& w : t.wheel) {
    tyre_force_x += w.fx;
  }
  const double tipping = p.mass * kGravity * p.cg_height;
  const double expected_pitch = -p.cg_height * tyre_force_x / (p.pitch_stiffness - tipping);
  EXPECT_NEAR(t.pitch, expected_pitch, 0.01 * expected_pitch);
  EXPECT_NEAR(settled_front - static_front, p.pitch_stiffness * t.pitch / p.wheelbase(),
              0.01 * (settled_front - static_front));
  EXPECT_LT(early_front - static_front, 0.5 * (settled_front - static_front));
  EXPECT_GT(early_front - static_front, 0.0);
}

TEST(plant, RejectsInvalidConfigurationAndCommands) {
  PlantVehicleParams heavy_top;
  heavy_top.roll_stiffness = 1000.0;  // below m g h: the body would topple
  EXPECT_THROW(Plant(heavy_top, RoadMap(1.0), RoadMode::kConsistent, {}), std::invalid_argument);
  PlantVehicleParams massless;
  massless.mass = 0.0;
  EXPECT_THROW(Plant(massless, RoadMap(1.0), RoadMode::kConsistent, {}), std::invalid_argument);
  PlantInitialState nan_speed;
  nan_speed.vx = NAN;
  EXPECT_THROW(Plant(PlantVehicleParams{}, RoadMap(1.0), RoadMode::kConsistent, nan_speed),
               std::invalid_argument);

  Plant plant(PlantVehicleParams{}, RoadMap(1.0), RoadMode::kConsistent, {});
  DriverCommand negative_brake;
  negative_brake.brake_torque[kRearLeft] = -1.0;
  EXPECT_THROW(plant.step(negative_brake), std::invalid_argument);
  DriverCommand nan_steer;
  nan_steer.steering_wheel_angle = NAN;
  EXPECT_THROW(plant.step(nan_steer), std::invalid_argument);
}

}  // namespace
}  // namespace mu::sim
