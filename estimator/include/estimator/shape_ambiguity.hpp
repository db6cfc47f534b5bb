#pragma once
// The model-form uncertainty of the equal-ratio assumption (docs/method.md 1.4, 2).
//
// The filter infers mu_peak from a force at a slip through one curve shape, the calibrated Magic
// Formula tyre scaled by its peak: F = mu Fbar_MF(s) Fz. Below the peak the same force and slip fit
// another shape with another peak, and the typical roads' own Burckhardt curves are such shapes: on a
// road whose curve is Burckhardt road r scaled to its peak, F = mu_r Bbar_r(s) Fz with
// Bbar_r = mu_B,r(s) / mu_B,r,peak, so mu_r = mu Fbar_MF(s) / Bbar_r(s). Near the peak every shape
// gives the same mu; at a few percent of slip the Burckhardt curves of snow and ice rise three to six
// times faster than the tyre's (docs/method.md 1.4: the equal ratio holds within ~5 % only between dry
// asphalt and dry concrete and between wet asphalt and wet cobblestone; dry concrete against wet asphalt
// is 21 % off at 1 % slip). No data at one operating
// point can tell the shapes apart, so the published bounds cover every shape that is consistent with
// itself: road r's alternative counts only when mu_r is closer to r's own peak than to any other
// typical road's (a dry-asphalt shape does not describe a road of peak 0.3). The estimate itself stays
// the model's; only its bounds, and so its status, carry the ambiguity.

#include <cstddef>

#include "estimator/road_model.hpp"
#include "estimator/scalar_math.hpp"

namespace mu::est {

// A curve below this fraction of its peak [-] is compared no further: the ratio would only measure how
// close to zero both curves start (and overflow in float at denormal values).
template <typename Scalar>
inline constexpr Scalar kMinComparedShape = static_cast<Scalar>(1e-6L);

// mu_true / mu_estimate over the consistent shapes: [low, high], 1 for the model's own shape.
template <typename Scalar>
struct ShapeRatioRange {
  Scalar low = Scalar(1);
  Scalar high = Scalar(1);
};

// model_utilisation: |Fbar_MF| / Fz at the operating point that informs the estimate (the peak of
// the model's normalised curve is 1); resultant_slip: Kiencke's resultant slip there, with the lateral
// slip weighted so that a Burckhardt curve rises in both directions with the tyre's own stiffness
// ratio (MuEstimator::cornering_weight); estimate: the model's mu_peak.
template <typename Scalar>
ShapeRatioRange<Scalar> shape_ratio_range(const TypicalRoadSet<Scalar>& roads, Scalar model_utilisation,
                                          Scalar resultant_slip, Scalar estimate) {
  ShapeRatioRange<Scalar> range;
  if (!(model_utilisation > Scalar(0)) || !(resultant_slip > Scalar(0)) || !(estimate > Scalar(0))) {
    return range;
  }
  const Scalar slip = math::min(resultant_slip, Scalar(1));  // the curves are defined on 0 <= s <= 1
  for (std::size_t index = 0; index < roads.size(); ++index) {
    const TypicalRoad<Scalar>& road = roads[index];
    const Scalar shape = burckhardt_mu(road.road, slip) / road.peak.mu;
    if (!(shape >= kMinComparedShape<Scalar>)) {
      continue;
    }
    const Scalar ratio = model_utilisation / shape;
    if (roads.nearest(estimate * ratio) != index) {
      continue;  // that shape belongs to a road with another peak
    }
    range.low = math::min(range.low, ratio);
    range.high = math::max(range.high, ratio);
  }
  return range;
}

}  // namespace mu::est
