// Road map lookups and the three road modes' force laws, against published numbers: the Pacejka (2006)
// Table A3.1 properties of docs/method.md 4.4 and the Burckhardt table of docs/method.md 1.3, typed in here.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plant/road_map.hpp"
#include "plant/tyre.hpp"
#include "plant/vehicle_params.hpp"

namespace mu::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(plant, RoadMapLaysLaterSegmentsOverEarlierOnes) {
  RoadMap road(1.0);
  road.add({50.0, 100.0, RoadSide::kBoth, 0.5, std::nullopt})
      .add({80.0, 120.0, RoadSide::kLeft, 0.2, std::nullopt})
      .add({90.0, INFINITY, RoadSide::kRight, 0.1, std::nullopt});
  EXPECT_EQ(road.at(49.99, true).mu, 1.0);
  EXPECT_EQ(road.at(50.0, true).mu, 0.5);  // from is inclusive
  EXPECT_EQ(road.at(50.0, false).mu, 0.5);
  EXPECT_EQ(road.at(80.0, true).mu, 0.2);  // split-mu: left patch only
  EXPECT_EQ(road.at(80.0, false).mu, 0.5);
  EXPECT_EQ(road.at(95.0, false).mu, 0.1);  // the later segment lies on top
  EXPECT_EQ(road.at(100.0, true).mu, 0.2);  // to is exclusive: the 0.5 patch has ended
  EXPECT_EQ(road.at(120.0, true).mu, 1.0);
  EXPECT_EQ(road.at(1e6, false).mu, 0.1);
  EXPECT_EQ(road.at(-10.0, false).mu, 1.0);
  EXPECT_EQ(road.surface_count(), 4U);
}

TEST(plant, RoadMapRejectsInvalidSegments) {
  EXPECT_THROW(RoadMap(0.0), std::invalid_argument);
  EXPECT_THROW(RoadMap(NAN), std::invalid_argument);
  RoadMap road(1.0);
  EXPECT_THROW(road.add({0.0, 10.0, RoadSide::kBoth, 0.0, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(road.add({0.0, 10.0, RoadSide::kBoth, 2.5, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(road.add({0.0, 10.0, RoadSide::kBoth, NAN, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(road.add({10.0, 10.0, RoadSide::kBoth, 0.5, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(road.add({10.0, 5.0, RoadSide::kBoth, 0.5, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(road.add({NAN, 5.0, RoadSide::kBoth, 0.5, std::nullopt}), std::invalid_argument);
  EXPECT_EQ(road.surface_count(), 1U);
}

// Peaks of the paper's six roads: 1.17, 1.09, 0.80, 0.38, 0.19, 0.05 (docs/method.md 1.3).
TEST(plant, SegmentsWithoutAClassTakeTheNearestTypicalRoad) {
  EXPECT_EQ(nearest_typical_road(1.5), est::RoadId::kDryAsphalt);
  EXPECT_EQ(nearest_typical_road(1.12), est::RoadId::kDryConcrete);
  EXPECT_EQ(nearest_typical_road(0.9), est::RoadId::kWetAsphalt);
  EXPECT_EQ(nearest_typical_road(0.3), est::RoadId::kWetCobblestone);
  EXPECT_EQ(nearest_typical_road(0.15), est::RoadId::kSnow);
  EXPECT_EQ(nearest_typical_road(0.1), est::RoadId::kIce);
  RoadMap road(0.85);
  road.add({0.0, 1.0, RoadSide::kBoth, 0.85, est::RoadId::kDryAsphalt});
  EXPECT_EQ(road.surface(0).road_class, est::RoadId::kWetAsphalt);
  EXPECT_EQ(road.surface(1).road_class, est::RoadId::kDryAsphalt);
}

struct Extremes {
  double max;
  double min;
};

template <typename Force>
Extremes sweep(double from, double to, double step, Force force) {
  Extremes e{-INFINITY, INFINITY};
  for (double x = from; x <= to; x += step) {
    const double f = force(x);
    e.max = std::max(e.max, f);
    e.min = std::min(e.min, f);
  }
  return e;
}

SurfaceTyre tyre_on(double mu, RoadMode mode, est::RoadId road_class = est::RoadId::kDryAsphalt) {
  return SurfaceTyre(PlantVehicleParams{}.tyre, RoadSurface{mu, road_class}, mode);
}

// Table A3.1 (docs/method.md 4.4): lateral friction |PDY1 + PDY2 dfz| and, for ISO alpha > 0 (our alpha < 0),
// the positive-alpha peak |Fy|/Fz the [CHECK] table lists.
struct LateralRow {
  double fz;
  double table_peak;
};

// Mode (a) divides by the MF's own peak, so the longitudinal peak is mu_road at every load, and the
// lateral curve is the MF's divided by its D_y: its alpha > 0 (ISO) peak is table_peak / mu_y(Fz).
TEST(plant, ConsistentModeIsTheReferenceTyreScaledToTheRoadPeak) {
  constexpr double kPdy1 = -0.990;
  constexpr double kPdy2 = 0.145;
  for (const double mu : {1.0, 0.3}) {
    const SurfaceTyre tyre = tyre_on(mu, RoadMode::kConsistent);
    for (const LateralRow row :
         {LateralRow{2000.0, 1.005}, LateralRow{4000.0, 0.945}, LateralRow{6000.0, 0.884}}) {
      SCOPED_TRACE(row.fz);
      const Extremes fx =
          sweep(-0.5, 0.5, 2e-4, [&](double k) { return tyre.forces(k, 0.0, row.fz, 1.0).fx; });
      EXPECT_NEAR(fx.max / row.fz, mu, 1e-3 * mu);
      EXPECT_NEAR(fx.min / row.fz, -mu, 1e-3 * mu);
      const double mu_y = std::abs(kPdy1 + kPdy2 * (row.fz - 4000.0) / 4000.0);
      const Extremes fy =
          sweep(-0.5, 0.0, 2e-4, [&](double a) { return tyre.forces(0.0, a, row.fz, 1.0).fy; });
      EXPECT_NEAR(-fy.min / row.fz, mu * row.table_peak / mu_y, 5e-3 * mu);
    }
  }
}

// Mode (b): LMUX / LMUY move the peak at the nominal load to mu_road; the slip stiffnesses stay the
// tyre's, K_x = 86 040 N and K_y = 46 009 N/rad at 4 kN (docs/method.md 4.4 [CHECK]). The slopes are taken
// where the MF's horizontal shifts put zero slip (kappa = 0.002, alpha = +0.003 rad in our sign).
TEST(plant, LmuScaledModeMovesThePeakButNotTheSlipStiffness) {
  constexpr double kFz = 4000.0;
  constexpr double kDelta = 1e-4;
  for (const double mu : {1.0, 0.4, 0.1}) {
    SCOPED_TRACE(mu);
    const SurfaceTyre tyre = tyre_on(mu, RoadMode::kLmuScaled);
    const double k_x =
        (tyre.forces(0.002 + kDelta, 0.0, kFz, 1.0).fx - tyre.forces(0.002 - kDelta, 0.0, kFz, 1.0).fx) /
        (2.0 * kDelta);
    const double k_y =
        (tyre.forces(0.0, 0.003 + kDelta, kFz, 1.0).fy - tyre.forces(0.0, 0.003 - kDelta, kFz, 1.0).fy) /
        (2.0 * kDelta);
    EXPECT_NEAR(k_x, 86040.0, 0.005 * 86040.0);
    EXPECT_NEAR(k_y, 46009.0, 0.005 * 46009.0);
    const Extremes fx = sweep(-0.5, 0.5, 5e-5, [&](double k) { return tyre.forces(k, 0.0, kFz, 1.0).fx; });
    EXPECT_NEAR(fx.max / kFz, mu, 1e-3 * mu);
  }
}

// Burckhardt (docs/method.md 1.1, 1.3): mu(s) = c1 (1 - exp(-c2 s)) - c3 s, dry asphalt c = 1.2801, 23.99,
// 0.52, peak at s* = ln(c1 c2 / c3) / c2.
double dry_asphalt(double s) { return 1.2801 * (1.0 - std::exp(-23.99 * s)) - 0.52 * s; }
double dry_asphalt_peak() { return dry_asphalt(std::log(1.2801 * 23.99 / 0.52) / 23.99); }

// Mode (c), the example of docs/method.md 7.2: dry asphalt scaled to 0.85. Kiencke's braking slip is
// s_L = -kappa cos(alpha), the driving slip kappa / (1 + kappa).
TEST(plant, KienckeModeFollowsTheScaledBurckhardtCurve) {
  constexpr double kMu = 0.85;
  constexpr double kFz = 4000.0;
  const SurfaceTyre tyre = tyre_on(kMu, RoadMode::kKiencke, est::RoadId::kDryAsphalt);
  const double scale = kMu / dry_asphalt_peak();
  for (const double s : {0.01, 0.05, 0.17, 0.5, 1.0}) {
    SCOPED_TRACE(s);
    EXPECT_NEAR(tyre.forces(-s, 0.0, kFz, 1.0).fx / kFz, -scale * dry_asphalt(s), 1e-9);
  }
  EXPECT_NEAR(tyre.forces(0.1, 0.0, kFz, 1.0).fx / kFz, scale * dry_asphalt(0.1 / 1.1), 1e-9);
  const Extremes fx = sweep(-1.0, 0.0, 1e-4, [&](double k) { return tyre.forces(k, 0.0, kFz, 1.0).fx; });
  EXPECT_NEAR(-fx.min / kFz, kMu, 1e-4);
  // Reversing: braking is kappa > 0, the force points forward.
  EXPECT_DOUBLE_EQ(tyre.forces(0.1, 0.0, kFz, -1.0).fx, -tyre.forces(-0.1, 0.0, kFz, 1.0).fx);
  EXPECT_GT(tyre.forces(0.1, 0.0, kFz, -1.0).fx, 0.0);
}

// The lateral slip is weighted so that the Kiencke tyre starts with the plant tyre's stiffness ratio,
// K_y / K_x = 46 009 / 86 040 at 4 kN (docs/method.md 4.4), instead of the isotropic curve's 1; the resultant
// friction still peaks at mu_road, so the pure lateral peak is mu_road too.
TEST(plant, KienckeModeRisesWithTheTyreStiffnessRatioAndPeaksAtMu) {
  constexpr double kMu = 0.6;
  constexpr double kFz = 4000.0;
  constexpr double kSmall = 1e-5;
  const SurfaceTyre tyre = tyre_on(kMu, RoadMode::kKiencke, est::RoadId::kWetAsphalt);
  const double ratio =
      (tyre.forces(0.0, kSmall, kFz, 1.0).fy / kSmall) / (tyre.forces(kSmall, 0.0, kFz, 1.0).fx / kSmall);
  EXPECT_NEAR(ratio, 46009.0 / 86040.0, 0.01 * 46009.0 / 86040.0);
  const Extremes fy =
      sweep(0.0, 60.0 * kPi / 180.0, 1e-4, [&](double a) { return tyre.forces(0.0, a, kFz, 1.0).fy; });
  EXPECT_NEAR(fy.max / kFz, kMu, 1e-3);
  // Combined slip stays inside the friction circle.
  for (const double a : {0.02, 0.05, 0.1}) {
    for (const double k : {-0.05, -0.1, -0.3}) {
      const TyreForce f = tyre.forces(k, a, kFz, 1.0);
      EXPECT_LE(std::hypot(f.fx, f.fy), kMu * kFz * (1.0 + 1e-12));
    }
  }
}

}  // namespace
}  // namespace mu::sim
