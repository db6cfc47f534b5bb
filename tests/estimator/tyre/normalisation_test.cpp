// Equal-ratio normalisation, adjacent-road selection and the peak area at a slip angle (docs/method.md 1.5,
// 2 and 3 candidate A).

#include "estimator/normalisation.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "estimator/magic_formula.hpp"
#include "estimator/road_model.hpp"
#include "tyre_test_support.hpp"

namespace mu::est {
namespace {

using test::deg;
using test::to_deg;
using test::wide;

struct PeakAreaRow {
  double alpha_deg;
  double mu_res_max;
  double s_l_star;
  double theta_star_deg;
  double mu_l_star;
  double mu_s_star;
};

// docs/method.md 1.5: dry asphalt, braking definition, k_S = 1, c4 = 0. The table's theta* follows from s_L*
// printed to 0.001, and d theta / d s_L reaches 4.8 rad per unit slip at 8 deg (0.0005 in s_L is 0.14 deg),
// so theta* is checked to one unit of its printed digit, 0.1 deg.
constexpr std::array<PeakAreaRow, 6> kPeakAreaTable = {{
    {0.0, 1.170, 0.170, 0.0, 1.170, 0.0},
    {2.0, 1.170, 0.166, 11.9, 1.145, 0.240},
    {5.0, 1.170, 0.146, 30.8, 1.005, 0.600},
    {8.0, 1.170, 0.098, 55.0, 0.672, 0.958},
    {10.0, 1.170, 0.0, 90.0, 0.0, 1.170},
    {15.0, 1.143, 0.0, 90.0, 0.0, 1.143},
}};

TYRE_SCALAR_TEST(PeakAreaAtSlipAngleMatchesTable) {
  const BurckhardtRoad<Scalar> road = burckhardt_road<Scalar>(RoadId::kDryAsphalt);
  const double mu_max = wide(curve_peak(road).mu);
  for (const PeakAreaRow& row : kPeakAreaTable) {
    const PeakAreaAtSlipAngle<Scalar> area = peak_area(road, static_cast<Scalar>(deg(row.alpha_deg)));
    const double mu_res = mu_max * wide(area.mu_tilde);
    EXPECT_NEAR(mu_res, row.mu_res_max, 1e-3) << row.alpha_deg;
    EXPECT_NEAR(wide(area.s_l_star), row.s_l_star, 1e-3) << row.alpha_deg;
    EXPECT_NEAR(to_deg(wide(area.theta_star)), row.theta_star_deg, 0.1) << row.alpha_deg;
    EXPECT_NEAR(mu_res * std::cos(wide(area.theta_star)), row.mu_l_star, 1e-3) << row.alpha_deg;
    EXPECT_NEAR(mu_res * std::sin(wide(area.theta_star)), row.mu_s_star, 1e-3) << row.alpha_deg;
  }
}

// Candidate A's closed form equals the "equivalent" statement of docs/method.md 3: the maximum over
// s_L >= 0 of the Kiencke utilisation at fixed alpha, built here from wheel speeds through the braking
// slip definition.
TYRE_SCALAR_TEST(PeakAreaIsTheMaximumAlongTheSlipLine) {
  const Scalar v = Scalar(20);
  for (const RoadId id : {RoadId::kDryAsphalt, RoadId::kWetAsphalt, RoadId::kSnow}) {
    for (const double speed : {0.0, 25.0}) {
      const BurckhardtRoad<Scalar> road = burckhardt_road<Scalar>(id, Scalar(0.03));
      const Scalar road_speed = static_cast<Scalar>(speed);
      const double mu_max = wide(curve_peak(road, road_speed).mu);
      for (const double alpha_deg : {0.0, 2.0, 5.0, 8.0, 12.0, 15.0}) {
        const Scalar alpha = static_cast<Scalar>(deg(alpha_deg));
        const auto resultant_on_line = [&](Scalar s_l) {
          const Scalar r_omega = v * std::cos(alpha) - s_l * v;
          const KienckeUtilisation<Scalar> u =
              kiencke_utilisation(road, kiencke_slip(v, r_omega, alpha), road_speed);
          return std::sqrt(u.longitudinal * u.longitudinal + u.lateral * u.lateral);
        };
        const test::Maximum line = test::maximise<Scalar>(resultant_on_line, 0.0, 0.9);
        const PeakAreaAtSlipAngle<Scalar> area = peak_area(road, alpha, road_speed);
        EXPECT_NEAR(mu_max * wide(area.mu_tilde), line.value, 2e-5)
            << static_cast<int>(id) << " v=" << speed << " alpha=" << alpha_deg;
        EXPECT_NEAR(wide(area.s_l_star), line.x, 2e-3)
            << static_cast<int>(id) << " v=" << speed << " alpha=" << alpha_deg;
      }
    }
  }
}

TYRE_SCALAR_TEST(PeakAreaOfTypicalRoadUsesItsStaticPeak) {
  const TypicalRoadSet<Scalar> roads = TypicalRoadSet<Scalar>::standard();
  const TypicalRoad<Scalar>& wet = roads[roads.find(RoadId::kWetAsphalt)];
  const Scalar alpha = static_cast<Scalar>(deg(-4.0));
  const PeakAreaAtSlipAngle<Scalar> from_set = peak_area(wet, alpha);
  const PeakAreaAtSlipAngle<Scalar> from_curve = peak_area(wet.road, alpha);
  EXPECT_EQ(wide(from_set.s_l_star), wide(from_curve.s_l_star));
  EXPECT_EQ(wide(from_set.theta_star), wide(from_curve.theta_star));
  EXPECT_EQ(wide(from_set.mu_tilde), wide(from_curve.mu_tilde));
  EXPECT_LT(wide(from_set.theta_star), 0.0);  // the direction follows the sign of alpha
  EXPECT_NEAR(wide(from_set.mu_tilde), 1.0, 1e-6);
}

// Fbar * mu_ref reproduces the MF force, for both normalisers, and the normalised curve of the MF's own
// peak reaches exactly 1 (S_Vx = 0 in this set): the equal-ratio scaling F = mu_max * Fbar.
template <typename Tyre>
void expect_normalisation_scales_exactly(const Tyre& tyre) {
  using Scalar = typename Tyre::scalar_type;
  const Scalar fz = Scalar(3500);
  const Scalar road_peak = Scalar(1.17);
  for (const double kappa : {-0.2, -0.03, 0.0, 0.01, 0.12}) {
    for (const double alpha_deg : {-6.0, 0.0, 1.5, 9.0}) {
      const Scalar k = static_cast<Scalar>(kappa);
      const Scalar a = static_cast<Scalar>(deg(alpha_deg));
      const TyreForces<Scalar> f = tyre.forces(k, a, fz);
      const TyreForces<Scalar> own = normalised_forces(tyre, k, a, fz, Normaliser::kMfOwnPeak, road_peak);
      EXPECT_EQ(wide(own.fx), wide(f.fx / tyre.peak_mu_x(fz)));
      EXPECT_EQ(wide(own.fy), wide(f.fy / tyre.peak_mu_y(fz)));
      const TyreForces<Scalar> road =
          normalised_forces(tyre, k, a, fz, Normaliser::kAdjacentRoadPeak, road_peak);
      EXPECT_EQ(wide(road.fx), wide(f.fx / road_peak));
      EXPECT_EQ(wide(road.fy), wide(f.fy / road_peak));
      // A power-of-two change of the reference is exact in binary floating point.
      const TyreForces<Scalar> halved =
          normalised_forces(tyre, k, a, fz, Normaliser::kAdjacentRoadPeak, road_peak / Scalar(2));
      EXPECT_EQ(wide(halved.fx), 2.0 * wide(road.fx));
      EXPECT_EQ(wide(halved.fy), 2.0 * wide(road.fy));
    }
  }
}

TYRE_SCALAR_TEST(NormalisedForceScalesExactlyWithNormaliser) {
  expect_normalisation_scales_exactly(MagicFormula2006<Scalar>());
  expect_normalisation_scales_exactly(MagicFormula87<Scalar>());
}

TYRE_SCALAR_TEST(FrictionReferenceOfEachNormaliser) {
  const MagicFormula2006<Scalar> tyre;
  const Scalar fz = Scalar(6000);
  const FrictionReference<Scalar> own = friction_reference(tyre, fz, Normaliser::kMfOwnPeak, Scalar(0.8));
  EXPECT_NEAR(wide(own.mu_x), 1.1915, 1e-6);
  EXPECT_NEAR(wide(own.mu_y), 0.9175, 1e-6);
  const FrictionReference<Scalar> road =
      friction_reference(tyre, fz, Normaliser::kAdjacentRoadPeak, Scalar(0.8));
  EXPECT_EQ(wide(road.mu_x), wide(Scalar(0.8)));
  EXPECT_EQ(wide(road.mu_y), wide(Scalar(0.8)));
}

TYRE_SCALAR_TEST(NormalisedLongitudinalCurvePeaksAtOne) {
  const MagicFormula2006<Scalar> tyre;
  for (const double fz : {2000.0, 4000.0, 6000.0}) {
    const Scalar load_n = static_cast<Scalar>(fz);
    const test::Maximum peak = test::maximise<Scalar>(
        [&](Scalar kappa) {
          return normalised_forces(tyre, kappa, Scalar(0), load_n, Normaliser::kMfOwnPeak, Scalar(1)).fx /
                 load_n;
        },
        0.0, 0.5);
    EXPECT_NEAR(peak.value, 1.0, 1e-6) << fz;
  }
}

TYRE_SCALAR_TEST(AdjacentRoadStartsAtDryAsphalt) {
  AdjacentRoadSelector<Scalar> selector;
  EXPECT_EQ(selector.selected().road.id, RoadId::kDryAsphalt);
  EXPECT_NEAR(wide(selector.selected().peak.mu), 1.170, 1e-3);

  TypicalRoadSet<Scalar> low_roads;
  ASSERT_TRUE(low_roads.add(burckhardt_road<Scalar>(RoadId::kSnow)));
  ASSERT_TRUE(low_roads.add(burckhardt_road<Scalar>(RoadId::kWetAsphalt)));
  ASSERT_TRUE(low_roads.add(burckhardt_road<Scalar>(RoadId::kIce)));
  const AdjacentRoadSelector<Scalar> without_asphalt(low_roads);
  EXPECT_EQ(without_asphalt.selected().road.id, RoadId::kWetAsphalt);  // the highest peak of that set
}

// Switching needs the other road to be closer by more than the margin (0.05): between dry asphalt (1.170)
// and dry concrete (1.090) that is below 1.105 going down and above 1.155 coming back.
TYRE_SCALAR_TEST(AdjacentRoadSwitchesOnlyBeyondMargin) {
  AdjacentRoadSelector<Scalar> selector;
  EXPECT_EQ(selector.update(Scalar(1.11)).road.id, RoadId::kDryAsphalt);
  EXPECT_EQ(selector.update(Scalar(1.10)).road.id, RoadId::kDryConcrete);
  EXPECT_EQ(selector.update(Scalar(1.15)).road.id, RoadId::kDryConcrete);
  EXPECT_EQ(selector.update(Scalar(1.16)).road.id, RoadId::kDryAsphalt);
  EXPECT_EQ(selector.update(Scalar(0.30)).road.id,
            RoadId::kWetCobblestone);  // a far jump goes straight there
  EXPECT_EQ(selector.update(std::numeric_limits<Scalar>::quiet_NaN()).road.id, RoadId::kWetCobblestone);
  selector.reset();
  EXPECT_EQ(selector.selected().road.id, RoadId::kDryAsphalt);
}

// An estimate dithering around the midpoint between two adjacent peaks (+-0.02, below the margin) never
// switches; a slow sweep from 1.2 down to 0.0 and back with the same dither switches exactly once per
// midpoint crossed in each direction.
TYRE_SCALAR_TEST(AdjacentRoadDoesNotChatter) {
  const auto dither = [](int step) { return 0.02 * std::sin(0.7 * step) * std::cos(0.13 * step); };
  AdjacentRoadSelector<Scalar> selector;
  int switches = 0;
  RoadId previous = selector.selected().road.id;
  for (int step = 0; step < 20000; ++step) {
    const RoadId now = selector.update(static_cast<Scalar>(1.13 + dither(step))).road.id;
    switches += now != previous ? 1 : 0;
    previous = now;
  }
  EXPECT_EQ(switches, 0);

  const int steps = 40000;
  for (int step = 0; step <= 2 * steps; ++step) {
    const double ramp = step <= steps ? 1.2 - 1.2 * step / steps : 1.2 * (step - steps) / steps;
    const RoadId now = selector.update(static_cast<Scalar>(ramp + dither(step))).road.id;
    switches += now != previous ? 1 : 0;
    previous = now;
  }
  EXPECT_EQ(switches, 2 * 5);  // six roads, five midpoints, down and up
  EXPECT_EQ(previous, RoadId::kDryAsphalt);
}

}  // namespace
}  // namespace mu::est
