#pragma once
// The equal-ratio normalisation (docs/method.md section 2, equations (23)-(31)): if the friction curves of
// adjacent roads are one shape scaled by their peak, a tyre force on the unknown road is
// F = mu_max * Fbar with Fbar = F_h / mu_max,h, so the whole curve (even at 1-5 % slip) carries
// information about mu_max. Fbar comes from the Magic Formula tyre; this file divides it by the chosen
// reference peak, keeps track of the adjacent typical road h, and gives the fusion step (36) the peak
// area of h at the current slip angle.

#include <cstddef>
#include <cstdint>

#include "estimator/magic_formula.hpp"
#include "estimator/road_model.hpp"
#include "estimator/scalar_math.hpp"

namespace mu::est {

enum class Normaliser : std::uint8_t {
  kMfOwnPeak,         // mu_ref = the MF's own peak friction at this load, D / Fz (default)
  kAdjacentRoadPeak,  // mu_ref = Burckhardt peak of the selected adjacent road (closer to the paper's text)
};

template <typename Scalar>
struct FrictionReference {
  Scalar mu_x;
  Scalar mu_y;
};

template <typename Tyre>
FrictionReference<typename Tyre::scalar_type> friction_reference(
    const Tyre& tyre, typename Tyre::scalar_type fz, Normaliser normaliser,
    typename Tyre::scalar_type adjacent_road_peak) {
  if (normaliser == Normaliser::kAdjacentRoadPeak) {
    return {adjacent_road_peak, adjacent_road_peak};
  }
  return {tyre.peak_mu_x(fz), tyre.peak_mu_y(fz)};
}

// (30)-(31): Fbar = F / mu_ref, per direction. The references are positive by construction (MF peaks
// at a physical load, Burckhardt peaks of the typical roads).
// T: Scalar, or SlipJet<Scalar> for forces that carry their slopes.
template <typename T, typename Scalar>
TyreForces<T> normalise(const TyreForces<T>& forces, const FrictionReference<Scalar>& reference) {
  return {forces.fx / reference.mu_x, forces.fy / reference.mu_y};
}

// The normalised MF forces Fbar^MF(kappa, alpha, Fz) that enter the UKF measurement model as inputs.
// adjacent_road_peak is read only by Normaliser::kAdjacentRoadPeak.
template <typename Tyre>
TyreForces<typename Tyre::scalar_type> normalised_forces(const Tyre& tyre, typename Tyre::scalar_type kappa,
                                                         typename Tyre::scalar_type alpha,
                                                         typename Tyre::scalar_type fz, Normaliser normaliser,
                                                         typename Tyre::scalar_type adjacent_road_peak) {
  return normalise(tyre.forces(kappa, alpha, fz),
                   friction_reference(tyre, fz, normaliser, adjacent_road_peak));
}

// Fbar with its exact slopes in kappa and alpha, for the linearisation in the velocity errors.
template <typename Tyre>
TyreForces<SlipJet<typename Tyre::scalar_type>> normalised_forces_with_slopes(
    const Tyre& tyre, typename Tyre::scalar_type kappa, typename Tyre::scalar_type alpha,
    typename Tyre::scalar_type fz, Normaliser normaliser, typename Tyre::scalar_type adjacent_road_peak) {
  return normalise(tyre.forces_with_slopes(kappa, alpha, fz),
                   friction_reference(tyre, fz, normaliser, adjacent_road_peak));
}

// "Selection of adjacent road" (docs/method.md 2 [RECON]): the typical road whose peak is closest to the
// current estimate. The estimate is noisy near a midpoint between two peaks, so the selection moves
// only when another road is closer by more than the hysteresis margin.
template <typename Scalar>
class AdjacentRoadSelector {
 public:
  static constexpr Scalar kDefaultMargin = Scalar(0.05);

  explicit AdjacentRoadSelector(const TypicalRoadSet<Scalar>& roads = TypicalRoadSet<Scalar>::standard(),
                                Scalar margin = kDefaultMargin)
      : roads_(roads), margin_(margin), selected_(start_index(roads)) {}

  // Requires a non-empty road set.
  const TypicalRoad<Scalar>& update(Scalar mu_estimate) {
    if (math::is_finite(mu_estimate)) {
      const std::size_t candidate = roads_.nearest(mu_estimate);
      if (distance(selected_, mu_estimate) - distance(candidate, mu_estimate) > margin_) {
        selected_ = candidate;
      }
    }
    return selected();
  }

  const TypicalRoad<Scalar>& selected() const { return roads_[selected_]; }
  void reset() { selected_ = start_index(roads_); }

 private:
  // Dry asphalt is the start (the paper's reference surface); a set without it starts at its highest peak.
  static std::size_t start_index(const TypicalRoadSet<Scalar>& roads) {
    const std::size_t dry_asphalt = roads.find(RoadId::kDryAsphalt);
    return dry_asphalt < roads.size() ? dry_asphalt : 0;
  }

  Scalar distance(std::size_t index, Scalar mu_estimate) const {
    return math::abs(roads_[index].peak.mu - mu_estimate);
  }

  TypicalRoadSet<Scalar> roads_;
  Scalar margin_;
  std::size_t selected_;
};

// Where the Kiencke peak of reference road h lies when only s_L can change at the current slip angle
// (docs/method.md 3, candidate A; the Figure-9 argument). Braking form, s_S = sin(alpha).
template <typename Scalar>
struct PeakAreaAtSlipAngle {
  Scalar s_l_star;    // longitudinal slip that reaches the peak area, >= 0
  Scalar theta_star;  // direction of the resultant friction there, atan2(s_S, s_L*) [rad]
  Scalar mu_tilde;    // mu_res,h(s*_res) / mu_max,h: 1 while the peak is reachable, less beyond
};

// With the peak of h already known (e.g. TypicalRoad::peak, or curve_peak at this speed).
template <typename Scalar>
PeakAreaAtSlipAngle<Scalar> peak_area(const BurckhardtRoad<Scalar>& road, const CurvePeak<Scalar>& peak,
                                      Scalar alpha, Scalar speed) {
  const Scalar s_s = math::sin(alpha);
  const Scalar s_l_star = math::sqrt(math::max(peak.slip * peak.slip - s_s * s_s, Scalar(0)));
  const Scalar s_res_star = math::max(peak.slip, math::abs(s_s));
  return {s_l_star, math::atan2(s_s, s_l_star), resultant_mu(road, s_res_star, speed) / peak.mu};
}

template <typename Scalar>
PeakAreaAtSlipAngle<Scalar> peak_area(const BurckhardtRoad<Scalar>& road, Scalar alpha,
                                      Scalar speed = Scalar(0)) {
  return peak_area(road, curve_peak(road, speed), alpha, speed);
}

// A typical road carries its static-curve peak, i.e. the peak at zero speed.
template <typename Scalar>
PeakAreaAtSlipAngle<Scalar> peak_area(const TypicalRoad<Scalar>& road, Scalar alpha) {
  return peak_area(road.road, road.peak, alpha, Scalar(0));
}

}  // namespace mu::est
