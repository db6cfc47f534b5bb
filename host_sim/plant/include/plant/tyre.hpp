#pragma once
// The tyre force law of one road surface in one road mode. Inputs and outputs follow the estimator's
// convention (estimator/types.hpp): kappa > 0 driving, alpha > 0 producing Fy > 0, forces in the wheel
// frame. The plant feeds the slips its contact patch carries, i.e. after the relaxation lag.
//
// Reuse of the estimator's models is deliberate and limited to what the road modes define: mode (a) is
// the equal-ratio assumption itself, mode (b) the same Magic Formula with only its friction factors
// moved, mode (c) the Burckhardt/Kiencke curves the paper builds on. The vehicle around the tyre is the
// plant's own.

#include "estimator/magic_formula.hpp"
#include "estimator/road_model.hpp"
#include "plant/road_map.hpp"
#include "plant/truth.hpp"

namespace mu::sim {

struct TyreForce {
  double fx;  // [N]
  double fy;  // [N]
};

class SurfaceTyre {
 public:
  SurfaceTyre(const est::Mf2006Coefficients<double>& tyre, const RoadSurface& surface, RoadMode mode);

  // travel_direction: +1 when the wheel centre moves forward, -1 backward; only mode (c) needs it,
  // because Kiencke's slip definitions are written for the direction of travel.
  TyreForce forces(double kappa, double alpha, double fz, double travel_direction) const;

 private:
  TyreForce consistent(double kappa, double alpha, double fz) const;
  TyreForce kiencke(double kappa, double alpha, double fz, double travel_direction) const;

  RoadSurface surface_;
  RoadMode mode_;
  est::MagicFormula2006<double> reference_;  // the unscaled tyre
  est::MagicFormula2006<double> lmu_scaled_;
  est::BurckhardtRoad<double> curve_;
  double curve_scale_;  // mu_road / peak of the curve
};

// LMUX and LMUY that move the tyre's peak friction at its nominal load to mu, per direction. A single
// common factor would leave the lateral peak 18 % below the longitudinal one for the 205/60R15 set
// (0.99 against 1.21), so "the road's mu" would not be the peak in both directions.
est::Mf2006Coefficients<double> scale_friction(const est::Mf2006Coefficients<double>& tyre, double mu);

}  // namespace mu::sim
