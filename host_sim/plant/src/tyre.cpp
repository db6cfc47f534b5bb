#include "plant/tyre.hpp"

#include <algorithm>
#include <cmath>

namespace mu::sim {

namespace {

// Below this load the contact carries no force (the Magic Formula applies the same limit).
constexpr double kMinLoad = 1.0;  // [N]

}  // namespace

est::Mf2006Coefficients<double> scale_friction(const est::Mf2006Coefficients<double>& tyre, double mu) {
  const est::MagicFormula2006<double> unscaled(tyre);
  const double nominal_load = tyre.lfzo * tyre.fnomin;
  est::Mf2006Coefficients<double> scaled = tyre;
  scaled.lmux = tyre.lmux * mu / unscaled.peak_mu_x(nominal_load);
  scaled.lmuy = tyre.lmuy * mu / unscaled.peak_mu_y(nominal_load);
  return scaled;
}

SurfaceTyre::SurfaceTyre(const est::Mf2006Coefficients<double>& tyre, const RoadSurface& surface,
                         RoadMode mode)
    : surface_(surface),
      mode_(mode),
      reference_(tyre),
      lmu_scaled_(scale_friction(tyre, surface.mu)),
      curve_(est::burckhardt_road<double>(surface.road_class)),
      curve_scale_(surface.mu / est::curve_peak(curve_).mu) {}

TyreForce SurfaceTyre::forces(double kappa, double alpha, double fz, double travel_direction) const {
  switch (mode_) {
    case RoadMode::kConsistent:
      return consistent(kappa, alpha, fz);
    case RoadMode::kLmuScaled: {
      const est::TyreForces<double> f = lmu_scaled_.forces(kappa, alpha, fz);
      return {f.fx, f.fy};
    }
    case RoadMode::kKiencke:
      break;
  }
  return kiencke(kappa, alpha, fz, travel_direction);
}

// The similarity the estimator assumes: every road is the reference tyre scaled by its peak ratio, per
// direction, at every load.
TyreForce SurfaceTyre::consistent(double kappa, double alpha, double fz) const {
  const est::TyreForces<double> f = reference_.forces(kappa, alpha, fz);
  return {surface_.mu / reference_.peak_mu_x(fz) * f.fx, surface_.mu / reference_.peak_mu_y(fz) * f.fy};
}

// Kiencke (17)-(22) on the typical road's curve, scaled to mu_road. The Burckhardt curve is isotropic in
// (s_L, s_S), which alone would give a cornering stiffness equal to the longitudinal slip stiffness (about
// twice a passenger tyre's). The lateral slip is therefore weighted by the plant tyre's stiffness ratio
// K_y / K_x at this load: the force rises from zero slip with the tyre's own stiffness ratio and turns
// from longitudinal to lateral along the weighted slip, while the resultant friction, and so the peak
// mu_road, stays the curve's.
TyreForce SurfaceTyre::kiencke(double kappa, double alpha, double fz, double travel_direction) const {
  if (!(fz > kMinLoad)) {
    return {0.0, 0.0};
  }
  // Slip in the direction of travel; beyond -1 the wheel turns backwards while sliding forwards, which
  // the curve (defined on 0 <= s <= 1) treats as full sliding.
  const double slip_along_travel = std::max(kappa * travel_direction, -1.0);
  const est::KienckeSlip<double> slip =
      est::kiencke_slip(1.0, (1.0 + slip_along_travel) * std::cos(alpha), alpha);
  const est::SlipStiffness<double> stiffness = reference_.slip_stiffness(fz);
  const double lateral_weight = stiffness.cornering / stiffness.longitudinal;
  const est::KienckeSlip<double> weighted{slip.longitudinal, lateral_weight * slip.lateral};
  const est::KienckeUtilisation<double> utilisation = est::kiencke_utilisation(curve_, weighted, 0.0);
  return {travel_direction * curve_scale_ * utilisation.longitudinal * fz,
          curve_scale_ * utilisation.lateral * fz};
}

}  // namespace mu::sim
