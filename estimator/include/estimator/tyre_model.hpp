#pragma once
// The tyre the calibration selects, behind one interface (forces, own peak friction), so the rest of
// the estimator does not depend on which coefficient set is in use.

#include "estimator/calibration.hpp"
#include "estimator/magic_formula.hpp"

namespace mu::est {

template <typename Scalar>
class SelectedTyre {
 public:
  using scalar_type = Scalar;

  explicit SelectedTyre(TyreSet set = TyreSet::kPacejka2006) : set_(set) {}

  // Wheel-frame forces in the estimator convention (types.hpp) [N].
  TyreForces<Scalar> forces(Scalar kappa, Scalar alpha, Scalar fz) const {
    return set_ == TyreSet::kMf87 ? mf87_.forces(kappa, alpha, fz) : mf2006_.forces(kappa, alpha, fz);
  }
  // The same with their exact slopes in kappa and alpha [N per unit slip], [N/rad].
  TyreForces<SlipJet<Scalar>> forces_with_slopes(Scalar kappa, Scalar alpha, Scalar fz) const {
    return set_ == TyreSet::kMf87 ? mf87_.forces_with_slopes(kappa, alpha, fz)
                                  : mf2006_.forces_with_slopes(kappa, alpha, fz);
  }
  Scalar peak_mu_x(Scalar fz) const {
    return set_ == TyreSet::kMf87 ? mf87_.peak_mu_x(fz) : mf2006_.peak_mu_x(fz);
  }
  Scalar peak_mu_y(Scalar fz) const {
    return set_ == TyreSet::kMf87 ? mf87_.peak_mu_y(fz) : mf2006_.peak_mu_y(fz);
  }

 private:
  TyreSet set_;
  MagicFormula2006<Scalar> mf2006_{};
  MagicFormula87<Scalar> mf87_{};
};

}  // namespace mu::est
