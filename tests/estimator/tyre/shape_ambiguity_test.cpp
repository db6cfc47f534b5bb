// The model-form range of the equal-ratio assumption (shape_ambiguity.hpp), against the normalised
// Burckhardt curves printed in docs/method.md 1.4 (three decimals, so ratios agree to about 1e-3).

#include "estimator/shape_ambiguity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

#include "estimator/road_model.hpp"

namespace mu::est {
namespace {

// docs/method.md 1.4 at s = 0.05: wet cobblestone mu / mu_peak = 0.843.
constexpr double kWetCobbleAtFivePercent = 0.843;
// docs/method.md 1.4 at s = 0.15: dry asphalt 0.997.
constexpr double kDryAsphaltAtFifteenPercent = 0.997;
constexpr double kTableTolerance = 1e-3;

// Half the model's peak used at 5 % slip, estimate 0.6: every shape gives a lower mu, and only the
// wet-cobblestone curve (peak 0.38) puts it nearest its own peak; dry asphalt's answer (0.40) and snow's
// (0.30) lie nearer another road's peak, so those shapes do not describe such a road.
TEST(ShapeAmbiguity, BelowThePeakOnlyTheSelfConsistentRoadShapesWidenTheRange) {
  const TypicalRoadSet<double> roads = TypicalRoadSet<double>::standard();
  const ShapeRatioRange<double> range = shape_ratio_range(roads, 0.5, 0.05, 0.6);
  EXPECT_NEAR(range.low, 0.5 / kWetCobbleAtFivePercent, kTableTolerance);
  EXPECT_EQ(range.high, 1.0);
}

// At the peak of both curves the shapes agree: the range stays within the table's rounding of 1.
TEST(ShapeAmbiguity, AtThePeakTheShapesAgree) {
  const TypicalRoadSet<double> roads = TypicalRoadSet<double>::standard();
  const ShapeRatioRange<double> range = shape_ratio_range(roads, 1.0, 0.15, 1.17);
  EXPECT_EQ(range.low, 1.0);
  EXPECT_NEAR(range.high, 1.0 / kDryAsphaltAtFifteenPercent, kTableTolerance);
}

TEST(ShapeAmbiguity, WithoutAnOperatingPointTheModelStandsAlone) {
  const TypicalRoadSet<double> roads = TypicalRoadSet<double>::standard();
  for (const auto& [utilisation, slip, estimate] :
       {std::tuple{0.0, 0.05, 0.6}, std::tuple{0.5, 0.0, 0.6}, std::tuple{0.5, 0.05, 0.0}}) {
    const ShapeRatioRange<double> range = shape_ratio_range(roads, utilisation, slip, estimate);
    EXPECT_EQ(range.low, 1.0);
    EXPECT_EQ(range.high, 1.0);
  }
}

// Property: for any operating point the range is finite and holds the model's own shape (ratio 1).
TEST(ShapeAmbiguity, TheRangeAlwaysHoldsTheModelAndIsFinite) {
  const TypicalRoadSet<float> roads = TypicalRoadSet<float>::standard();
  std::mt19937 random(20261220u);
  std::uniform_real_distribution<float> utilisation(0.0f, 1.2f);
  std::uniform_real_distribution<float> slip(0.0f, 1.5f);
  std::uniform_real_distribution<float> estimate(0.0f, 1.5f);
  for (int draw = 0; draw < 10000; ++draw) {
    const ShapeRatioRange<float> range =
        shape_ratio_range(roads, utilisation(random), slip(random), estimate(random));
    ASSERT_TRUE(std::isfinite(range.low) && std::isfinite(range.high)) << "draw " << draw;
    ASSERT_LE(range.low, 1.0f) << "draw " << draw;
    ASSERT_GE(range.high, 1.0f) << "draw " << draw;
    ASSERT_GT(range.low, 0.0f) << "draw " << draw;
  }
}

}  // namespace
}  // namespace mu::est
