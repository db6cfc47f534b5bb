#pragma once
// The baseline's tyre (docs/method.md 3 and 7.2; the paper's comparison): the Magic Formula 2006 tyre whose
// road friction enters only through its friction scaling factors, LMUX = mu_x / mu_MF,x(Fz0) and
// LMUY = mu_y / mu_MF,y(Fz0). LMUX and LMUY act on the peak D only and B = K / (C D) compensates, so the
// slip stiffness does not move with mu: at small slip every mu predicts the same force, and mu becomes
// observable only as the tyre nears saturation. This is the model a filter WITHOUT the equal-ratio
// normalisation has to use, and exactly the plant's road mode (b) (host_sim/plant tyre.hpp scale_friction).

#include "estimator/magic_formula.hpp"
#include "estimator/scalar_math.hpp"

namespace mu::baseline {

template <typename Scalar>
class PeakScaledTyre {
 public:
  using scalar_type = Scalar;

  explicit PeakScaledTyre(
      const est::Mf2006Coefficients<Scalar>& coefficients = est::pacejka2006_205_60r15<Scalar>())
      : coefficients_(coefficients), unscaled_(coefficients) {
    const Scalar nominal_load = coefficients.lfzo * coefficients.fnomin;
    nominal_peak_x_ = unscaled_.peak_mu_x(nominal_load);
    nominal_peak_y_ = unscaled_.peak_mu_y(nominal_load);
  }

  // Forces on a road whose peak coefficients are (mu_x, mu_y), estimator convention (estimator/types.hpp).
  // The unscented transform spreads its sigma points beyond the state box, and a negative friction factor
  // would flip the Magic Formula's shape, so the coefficients are floored at kMinMu here.
  est::TyreForces<Scalar> forces(Scalar mu_x, Scalar mu_y, Scalar kappa, Scalar alpha, Scalar fz) const {
    est::Mf2006Coefficients<Scalar> scaled = coefficients_;
    scaled.lmux = coefficients_.lmux * est::math::max(mu_x, kMinMu) / nominal_peak_x_;
    scaled.lmuy = coefficients_.lmuy * est::math::max(mu_y, kMinMu) / nominal_peak_y_;
    return est::MagicFormula2006<Scalar>(scaled).forces(kappa, alpha, fz);
  }

  // The unscaled tyre divided by its own peak friction: |Fbar| / Fz is the tyre's utilisation, the same
  // excitation measure as the product's (so both filters learn at the same moments).
  est::TyreForces<Scalar> normalised_forces(Scalar kappa, Scalar alpha, Scalar fz) const {
    const est::TyreForces<Scalar> f = unscaled_.forces(kappa, alpha, fz);
    return {f.fx / unscaled_.peak_mu_x(fz), f.fy / unscaled_.peak_mu_y(fz)};
  }

  Scalar nominal_peak_x() const { return nominal_peak_x_; }
  Scalar nominal_peak_y() const { return nominal_peak_y_; }

 private:
  static constexpr Scalar kMinMu = Scalar(0.01);

  est::Mf2006Coefficients<Scalar> coefficients_;
  est::MagicFormula2006<Scalar> unscaled_;
  Scalar nominal_peak_x_ = Scalar(1);
  Scalar nominal_peak_y_ = Scalar(1);
};

}  // namespace mu::baseline
