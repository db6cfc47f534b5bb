// Burckhardt / Kiencke road model against the [CHECK] tables of docs/method.md 1.3 and 1.4 and the slip
// definitions of 1.2.

#include "estimator/road_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>

#include "tyre_test_support.hpp"

namespace mu::est {
namespace {

using test::deg;
using test::wide;

constexpr std::array<RoadId, 7> kTableOrder = {
    RoadId::kDryAsphalt, RoadId::kDryConcrete,    RoadId::kDryCobblestone,
    RoadId::kWetAsphalt, RoadId::kWetCobblestone, RoadId::kSnow,
    RoadId::kIce};

struct PeakRow {
  RoadId id;
  double mu_peak;
  double slip_at_peak;
  double mu_at_full_slip;
};

// docs/method.md 1.3, columns mu_peak (c4 = 0), s* and mu(s = 1).
constexpr std::array<PeakRow, 6> kPeakTable = {{
    {RoadId::kDryAsphalt, 1.170, 0.170, 0.760},
    {RoadId::kDryConcrete, 1.090, 0.160, 0.660},
    {RoadId::kDryCobblestone, 1.000, 0.400, 0.700},
    {RoadId::kWetAsphalt, 0.801, 0.131, 0.510},
    {RoadId::kWetCobblestone, 0.380, 0.140, 0.280},
    {RoadId::kSnow, 0.190, 0.060, 0.130},
}};

TYRE_SCALAR_TEST(BurckhardtPeaksMatchTable) {
  for (const PeakRow& row : kPeakTable) {
    const BurckhardtRoad<Scalar> road = burckhardt_road<Scalar>(row.id);
    const CurvePeak<Scalar> peak = curve_peak(road);
    EXPECT_NEAR(wide(peak.mu), row.mu_peak, 1e-3) << static_cast<int>(row.id);
    EXPECT_NEAR(wide(peak.slip), row.slip_at_peak, 1e-3) << static_cast<int>(row.id);
    EXPECT_NEAR(wide(burckhardt_mu(road, Scalar(1))), row.mu_at_full_slip, 1e-3) << static_cast<int>(row.id);
  }
}

// Ice has no falling branch: the maximum on the slip domain is its end, and 95 % is reached by s = 0.01.
TYRE_SCALAR_TEST(IceCurveRisesMonotonically) {
  const BurckhardtRoad<Scalar> ice = burckhardt_road<Scalar>(RoadId::kIce);
  const CurvePeak<Scalar> peak = curve_peak(ice);
  EXPECT_NEAR(wide(peak.mu), 0.050, 1e-3);
  EXPECT_EQ(wide(peak.slip), 1.0);
  EXPECT_GE(wide(burckhardt_mu(ice, Scalar(0.01))), 0.95 * wide(peak.mu));
}

// The closed-form peak is the maximum of the curve: no slip on a fine grid exceeds it.
TYRE_SCALAR_TEST(BurckhardtPeakDominatesTheCurve) {
  for (const RoadId id : kTableOrder) {
    const BurckhardtRoad<Scalar> road = burckhardt_road<Scalar>(id);
    const double peak = wide(curve_peak(road).mu);
    for (int i = 0; i <= 10000; ++i) {
      const Scalar s = static_cast<Scalar>(i) / Scalar(10000);
      EXPECT_LE(wide(burckhardt_mu(road, s)), peak * (1.0 + 1e-6))
          << static_cast<int>(id) << " s=" << wide(s);
    }
  }
}

struct SpeedPeakRow {
  double c4;
  double speed;
  std::array<double, 5> mu;
  std::array<double, 5> slip;
};

// docs/method.md 1.3, "With c4 != 0": dry asphalt, dry concrete, wet asphalt, wet cobble, snow.
constexpr std::array<RoadId, 5> kSpeedTableRoads = {
    RoadId::kDryAsphalt, RoadId::kDryConcrete, RoadId::kWetAsphalt, RoadId::kWetCobblestone, RoadId::kSnow};
constexpr std::array<SpeedPeakRow, 3> kSpeedPeakTable = {{
    {0.02, 16.67, {1.110, 1.037, 0.769, 0.364, 0.187}, {0.147, 0.140, 0.114, 0.119, 0.053}},
    {0.03, 27.78, {1.037, 0.972, 0.730, 0.345, 0.182}, {0.126, 0.121, 0.099, 0.102, 0.047}},
    {0.04, 27.78, {1.003, 0.941, 0.710, 0.335, 0.180}, {0.118, 0.114, 0.094, 0.096, 0.045}},
}};

TYRE_SCALAR_TEST(KienckeSpeedPeaksMatchTable) {
  for (const SpeedPeakRow& row : kSpeedPeakTable) {
    for (std::size_t i = 0; i < kSpeedTableRoads.size(); ++i) {
      const BurckhardtRoad<Scalar> road =
          burckhardt_road<Scalar>(kSpeedTableRoads[i], static_cast<Scalar>(row.c4));
      const CurvePeak<Scalar> peak = curve_peak(road, static_cast<Scalar>(row.speed));
      EXPECT_NEAR(wide(peak.mu), row.mu[i], 1e-3) << "c4=" << row.c4 << " road " << i;
      EXPECT_NEAR(wide(peak.slip), row.slip[i], 1e-3) << "c4=" << row.c4 << " road " << i;
    }
  }
}

// The 1-D maximisation with the speed term agrees with an independent scan-and-refine maximiser on every
// surface, including ice (no interior peak without the speed term) and dry cobblestone.
TYRE_SCALAR_TEST(KienckeSpeedPeakIsTheCurveMaximum) {
  for (const double speed : {5.0, 16.67, 27.78, 50.0}) {
    for (const RoadId id : kTableOrder) {
      const BurckhardtRoad<Scalar> road = burckhardt_road<Scalar>(id, Scalar(0.03));
      const Scalar v = static_cast<Scalar>(speed);
      const CurvePeak<Scalar> peak = curve_peak(road, v);
      const test::Maximum reference =
          test::maximise<Scalar>([&](Scalar s) { return resultant_mu(road, s, v); }, 0.0, 1.0);
      EXPECT_NEAR(wide(peak.mu), reference.value, 2e-6) << static_cast<int>(id) << " v=" << speed;
      EXPECT_NEAR(wide(peak.slip), reference.x, 2e-3) << static_cast<int>(id) << " v=" << speed;
    }
  }
}

constexpr std::array<double, 9> kNormalisedSlips = {0.01, 0.02, 0.05, 0.10, 0.15, 0.20, 0.30, 0.50, 1.0};

// docs/method.md 1.4, normalised curves mu(s) / mu_peak, in the order of kTableOrder.
constexpr std::array<std::array<double, 9>, 7> kNormalisedTable = {{
    {0.229, 0.408, 0.742, 0.950, 0.997, 0.996, 0.960, 0.872, 0.650},  // dry asphalt
    {0.239, 0.425, 0.762, 0.960, 0.999, 0.993, 0.950, 0.852, 0.606},  // dry concrete
    {0.079, 0.153, 0.345, 0.585, 0.750, 0.860, 0.973, 0.982, 0.700},  // dry cobble
    {0.303, 0.517, 0.851, 0.990, 0.998, 0.982, 0.940, 0.853, 0.636},  // wet asphalt
    {0.298, 0.510, 0.843, 0.986, 1.000, 0.989, 0.959, 0.895, 0.737},  // wet cobble
    {0.621, 0.861, 0.998, 0.990, 0.973, 0.956, 0.922, 0.854, 0.684},  // snow
    {0.953, 0.998, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0},                // ice
}};

TYRE_SCALAR_TEST(NormalisedCurvesMatchTable) {
  for (std::size_t r = 0; r < kTableOrder.size(); ++r) {
    const BurckhardtRoad<Scalar> road = burckhardt_road<Scalar>(kTableOrder[r]);
    const Scalar peak = curve_peak(road).mu;
    for (std::size_t j = 0; j < kNormalisedSlips.size(); ++j) {
      const Scalar s = static_cast<Scalar>(kNormalisedSlips[j]);
      EXPECT_NEAR(wide(burckhardt_mu(road, s) / peak), kNormalisedTable[r][j], 1e-3)
          << static_cast<int>(kTableOrder[r]) << " s=" << kNormalisedSlips[j];
    }
  }
}

struct PairRow {
  RoadId first;
  RoadId second;
  double peak_ratio;
  std::array<double, 5> ratio;
};

// docs/method.md 1.4, ratio mu1(s) / mu2(s) at s = 0.01 / 0.05 / 0.10 / 0.20 / 0.50.
constexpr std::array<double, 5> kPairSlips = {0.01, 0.05, 0.10, 0.20, 0.50};
constexpr std::array<PairRow, 4> kPairTable = {{
    {RoadId::kDryAsphalt, RoadId::kDryConcrete, 1.073, {1.026, 1.046, 1.062, 1.077, 1.099}},
    {RoadId::kWetAsphalt, RoadId::kWetCobblestone, 2.109, {2.139, 2.129, 2.117, 2.093, 2.009}},
    {RoadId::kWetCobblestone, RoadId::kSnow, 1.999, {0.961, 1.689, 1.991, 2.069, 2.096}},
    {RoadId::kDryConcrete, RoadId::kWetAsphalt, 1.360, {1.077, 1.218, 1.320, 1.376, 1.359}},
}};

TYRE_SCALAR_TEST(AdjacentPairRatiosMatchTable) {
  for (const PairRow& row : kPairTable) {
    const BurckhardtRoad<Scalar> first = burckhardt_road<Scalar>(row.first);
    const BurckhardtRoad<Scalar> second = burckhardt_road<Scalar>(row.second);
    EXPECT_NEAR(wide(curve_peak(first).mu / curve_peak(second).mu), row.peak_ratio, 1e-3);
    for (std::size_t j = 0; j < kPairSlips.size(); ++j) {
      const Scalar s = static_cast<Scalar>(kPairSlips[j]);
      EXPECT_NEAR(wide(burckhardt_mu(first, s) / burckhardt_mu(second, s)), row.ratio[j], 1e-3)
          << static_cast<int>(row.first) << "/" << static_cast<int>(row.second) << " s=" << kPairSlips[j];
    }
  }
}

// Braking (r omega <= v cos alpha): s_L = (v cos alpha - r omega) / v, s_S = sin alpha; negative s_L.
TYRE_SCALAR_TEST(BrakingSlipDefinition) {
  const double v = 20.0;
  const double r_omega = 15.0;
  const double alpha = deg(5.0);
  const KienckeSlip<Scalar> slip =
      kiencke_slip(static_cast<Scalar>(v), static_cast<Scalar>(r_omega), static_cast<Scalar>(alpha));
  EXPECT_NEAR(wide(slip.longitudinal), -(v * std::cos(alpha) - r_omega) / v, 1e-6);
  EXPECT_NEAR(wide(slip.lateral), std::sin(alpha), 1e-6);
}

// Driving (r omega > v cos alpha): s_L = (r omega - v cos alpha) / (r omega), s_S = v sin alpha / (r omega),
// which equals (1 - s_L) tan alpha.
TYRE_SCALAR_TEST(DrivingSlipDefinition) {
  const double v = 20.0;
  const double r_omega = 25.0;
  const double alpha = deg(-5.0);
  const KienckeSlip<Scalar> slip =
      kiencke_slip(static_cast<Scalar>(v), static_cast<Scalar>(r_omega), static_cast<Scalar>(alpha));
  EXPECT_NEAR(wide(slip.longitudinal), (r_omega - v * std::cos(alpha)) / r_omega, 1e-6);
  EXPECT_NEAR(wide(slip.lateral), v * std::sin(alpha) / r_omega, 1e-6);
  EXPECT_NEAR(wide(slip.lateral), (1.0 - wide(slip.longitudinal)) * std::tan(alpha), 1e-6);
}

TYRE_SCALAR_TEST(SlipBranchesMeetAtFreeRolling) {
  const Scalar v = Scalar(20);
  const Scalar alpha = static_cast<Scalar>(deg(4.0));
  const Scalar free_rolling = v * std::cos(alpha);
  const Scalar delta = Scalar(1e-3);
  EXPECT_NEAR(wide(kiencke_slip(v, free_rolling - delta, alpha).longitudinal), 0.0, 1e-4);
  EXPECT_NEAR(wide(kiencke_slip(v, free_rolling + delta, alpha).longitudinal), 0.0, 1e-4);
  EXPECT_LT(wide(kiencke_slip(v, free_rolling - delta, alpha).longitudinal), 0.0);
  EXPECT_GT(wide(kiencke_slip(v, free_rolling + delta, alpha).longitudinal), 0.0);
}

TYRE_SCALAR_TEST(LockedWheelAndStandstill) {
  const KienckeSlip<Scalar> locked = kiencke_slip(Scalar(15), Scalar(0), Scalar(0));
  EXPECT_EQ(wide(locked.longitudinal), -1.0);
  EXPECT_EQ(wide(locked.lateral), 0.0);
  const KienckeSlip<Scalar> still = kiencke_slip(Scalar(0), Scalar(0), static_cast<Scalar>(deg(3.0)));
  EXPECT_EQ(wide(still.longitudinal), 0.0);
  EXPECT_EQ(wide(still.lateral), 0.0);
}

// (21)-(22): with k_S = 1 the utilisation vector has length mu_res and points along the slip vector;
// k_S scales the lateral part only.
TYRE_SCALAR_TEST(UtilisationFollowsSlipDirection) {
  const BurckhardtRoad<Scalar> road = burckhardt_road<Scalar>(RoadId::kWetAsphalt);
  const KienckeSlip<Scalar> slip{Scalar(-0.06), Scalar(0.08)};
  const double s_res = 0.1;
  const double mu_res = 0.857 * (1.0 - std::exp(-33.822 * s_res)) - 0.347 * s_res;
  const KienckeUtilisation<Scalar> u = kiencke_utilisation(road, slip, Scalar(0));
  EXPECT_NEAR(wide(u.longitudinal), mu_res * -0.6, 1e-6);
  EXPECT_NEAR(wide(u.lateral), mu_res * 0.8, 1e-6);
  const KienckeUtilisation<Scalar> weighted = kiencke_utilisation(road, slip, Scalar(0), Scalar(0.9));
  EXPECT_NEAR(wide(weighted.longitudinal), mu_res * -0.6, 1e-6);
  EXPECT_NEAR(wide(weighted.lateral), 0.9 * mu_res * 0.8, 1e-6);
  const KienckeUtilisation<Scalar> none =
      kiencke_utilisation(road, KienckeSlip<Scalar>{Scalar(0), Scalar(0)}, Scalar(0));
  EXPECT_EQ(wide(none.longitudinal), 0.0);
  EXPECT_EQ(wide(none.lateral), 0.0);
}

// (17): the velocity term multiplies the static curve by exp(-c4 s_res v).
TYRE_SCALAR_TEST(VelocityTermOfResultantCurve) {
  const BurckhardtRoad<Scalar> road = burckhardt_road<Scalar>(RoadId::kDryAsphalt, Scalar(0.03));
  const double s = 0.12;
  const double v = 25.0;
  const double expected = (1.2801 * (1.0 - std::exp(-23.99 * s)) - 0.52 * s) * std::exp(-0.03 * s * v);
  EXPECT_NEAR(wide(resultant_mu(road, static_cast<Scalar>(s), static_cast<Scalar>(v))), expected, 1e-6);
  const KienckeUtilisation<Scalar> u = kiencke_utilisation(
      road, KienckeSlip<Scalar>{static_cast<Scalar>(s), Scalar(0)}, static_cast<Scalar>(v));
  EXPECT_NEAR(wide(u.longitudinal), expected, 1e-6);
}

TYRE_SCALAR_TEST(StandardSetIsSixRoadsByPeak) {
  const TypicalRoadSet<Scalar> set = TypicalRoadSet<Scalar>::standard();
  ASSERT_EQ(set.size(), 6u);
  const std::array<RoadId, 6> expected = {RoadId::kDryAsphalt,     RoadId::kDryConcrete, RoadId::kWetAsphalt,
                                          RoadId::kWetCobblestone, RoadId::kSnow,        RoadId::kIce};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(set[i].road.id, expected[i]);
    EXPECT_EQ(wide(set[i].peak.mu), wide(curve_peak(set[i].road).mu));
  }
  EXPECT_EQ(set.find(RoadId::kDryCobblestone), set.size());
  EXPECT_NEAR(wide(set[0].peak.mu), 1.170, 1e-3);
  EXPECT_NEAR(wide(set[5].peak.mu), 0.050, 1e-3);
}

TYRE_SCALAR_TEST(TypicalSetInsertsByPeakAndRefusesBeyondCapacity) {
  TypicalRoadSet<Scalar> set = TypicalRoadSet<Scalar>::standard();
  EXPECT_FALSE(set.add(burckhardt_road<Scalar>(RoadId::kSnow)));
  ASSERT_TRUE(set.add(burckhardt_road<Scalar>(RoadId::kDryCobblestone)));
  ASSERT_EQ(set.size(), TypicalRoadSet<Scalar>::kCapacity);
  EXPECT_EQ(set.find(RoadId::kDryCobblestone), 2u);  // peak 1.00, between dry concrete and wet asphalt
  for (std::size_t i = 1; i < set.size(); ++i) {
    EXPECT_GT(wide(set[i - 1].peak.mu), wide(set[i].peak.mu));
  }
  const BurckhardtRoad<Scalar> custom{RoadId::kSnow, Scalar(0.3), Scalar(50), Scalar(0.1), Scalar(0)};
  EXPECT_FALSE(set.add(custom));

  TypicalRoadSet<Scalar> reversed;
  EXPECT_TRUE(reversed.empty());
  EXPECT_TRUE(reversed.add(burckhardt_road<Scalar>(RoadId::kIce)));
  EXPECT_TRUE(reversed.add(burckhardt_road<Scalar>(RoadId::kDryAsphalt)));
  EXPECT_TRUE(reversed.add(burckhardt_road<Scalar>(RoadId::kSnow)));
  EXPECT_EQ(reversed[0].road.id, RoadId::kDryAsphalt);
  EXPECT_EQ(reversed[1].road.id, RoadId::kSnow);
  EXPECT_EQ(reversed[2].road.id, RoadId::kIce);
}

TYRE_SCALAR_TEST(NearestRoadByPeak) {
  const TypicalRoadSet<Scalar> set = TypicalRoadSet<Scalar>::standard();
  EXPECT_EQ(set[set.nearest(Scalar(2.0))].road.id, RoadId::kDryAsphalt);
  EXPECT_EQ(set[set.nearest(Scalar(1.14))].road.id, RoadId::kDryAsphalt);
  EXPECT_EQ(set[set.nearest(Scalar(1.12))].road.id, RoadId::kDryConcrete);
  EXPECT_EQ(set[set.nearest(Scalar(0.85))].road.id, RoadId::kWetAsphalt);
  EXPECT_EQ(set[set.nearest(Scalar(0.30))].road.id, RoadId::kWetCobblestone);
  EXPECT_EQ(set[set.nearest(Scalar(0.25))].road.id, RoadId::kSnow);
  EXPECT_EQ(set[set.nearest(Scalar(0.0))].road.id, RoadId::kIce);
}

TEST(tyre, RoadIdsAreTheCanRoadClassCodes) {
  EXPECT_EQ(can_road_class(RoadId::kDryAsphalt), 1);
  EXPECT_EQ(can_road_class(RoadId::kDryConcrete), 2);
  EXPECT_EQ(can_road_class(RoadId::kWetAsphalt), 3);
  EXPECT_EQ(can_road_class(RoadId::kWetCobblestone), 4);
  EXPECT_EQ(can_road_class(RoadId::kSnow), 5);
  EXPECT_EQ(can_road_class(RoadId::kIce), 6);
  EXPECT_EQ(can_road_class(RoadId::kDryCobblestone), kCanRoadClassUnknown);
  EXPECT_EQ(kCanRoadClassUnknown, 0);
}

}  // namespace
}  // namespace mu::est
