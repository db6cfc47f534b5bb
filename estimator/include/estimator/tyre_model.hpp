#pragma once
// The tyre the calibration selects, behind one interface (forces, own peak friction), so the rest of
// the estimator does not depend on which coefficient set is in use.
//
// A coefficient set describes one tyre at its own loads; the car's tyres are usually larger or smaller.
// The calibration gives their nominal load F_z0 (the "FNOMIN" of the car's tyre data, or its design
// load), and the set is used by load similarity: F(kappa, alpha, Fz) = s F_set(kappa, alpha, Fz / s) with
// s = F_z0 / F_z0,set, so that the car's tyre at its nominal load has the set's curves at the set's
// nominal load, friction coefficients unchanged. For MF 2006 this is the nominal-load scaling lambda_Fz0
// (every load term of the formula is relative to F_z0); an SUV's tyres at 6 kN would otherwise be read
// off a 205/60R15 far beyond its design load, where its slip stiffness per unit load has fallen away.
//
// Under equal ratio what a tyre's curve says about mu at low utilisation is its slip and cornering
// stiffness per unit peak force. Tyres differ there (a 265/70R18 SUV tyre corners with 16.6 /rad of its
// peak per radian, the 205/60R15 set with 11.6), so the calibration scales the set's stiffnesses to the
// car's tyre: MF 2006's lambda_Kx and lambda_Ky, from the car's tyre data (1: the set's own); for the
// MF87 set the same factors on its stiffness coefficients (b3, b4 and a3).

#include "estimator/calibration.hpp"
#include "estimator/magic_formula.hpp"

namespace mu::est {

template <typename Scalar>
class SelectedTyre {
 public:
  using scalar_type = Scalar;

  // nominal_load: F_z0 of the car's tyres [N], > 0.
  explicit SelectedTyre(TyreSet set = TyreSet::kPacejka2006,
                        Scalar nominal_load = kTyreSetNominalLoad<Scalar>,
                        Scalar slip_stiffness_scale = Scalar(1), Scalar cornering_stiffness_scale = Scalar(1))
      : set_(set),
        load_scale_(nominal_load / kTyreSetNominalLoad<Scalar>),
        mf2006_(scaled_mf2006(slip_stiffness_scale, cornering_stiffness_scale)),
        mf87_(scaled_mf87(slip_stiffness_scale, cornering_stiffness_scale)) {}

  explicit SelectedTyre(const Calibration<Scalar>& c)
      : SelectedTyre(c.tyre, c.tyre_nominal_load, c.tyre_slip_stiffness_scale,
                     c.tyre_cornering_stiffness_scale) {}

  // Wheel-frame forces in the estimator convention (types.hpp) [N].
  TyreForces<Scalar> forces(Scalar kappa, Scalar alpha, Scalar fz) const {
    const Scalar fz_set = fz / load_scale_;
    const TyreForces<Scalar> f =
        set_ == TyreSet::kMf87 ? mf87_.forces(kappa, alpha, fz_set) : mf2006_.forces(kappa, alpha, fz_set);
    return {load_scale_ * f.fx, load_scale_ * f.fy};
  }
  // The same with their exact slopes in kappa and alpha [N per unit slip], [N/rad].
  TyreForces<SlipJet<Scalar>> forces_with_slopes(Scalar kappa, Scalar alpha, Scalar fz) const {
    const Scalar fz_set = fz / load_scale_;
    const TyreForces<SlipJet<Scalar>> f = set_ == TyreSet::kMf87
                                              ? mf87_.forces_with_slopes(kappa, alpha, fz_set)
                                              : mf2006_.forces_with_slopes(kappa, alpha, fz_set);
    return {load_scale_ * f.fx, load_scale_ * f.fy};
  }
  Scalar peak_mu_x(Scalar fz) const {
    const Scalar fz_set = fz / load_scale_;
    return set_ == TyreSet::kMf87 ? mf87_.peak_mu_x(fz_set) : mf2006_.peak_mu_x(fz_set);
  }
  Scalar peak_mu_y(Scalar fz) const {
    const Scalar fz_set = fz / load_scale_;
    return set_ == TyreSet::kMf87 ? mf87_.peak_mu_y(fz_set) : mf2006_.peak_mu_y(fz_set);
  }

 private:
  TyreSet set_;
  Scalar load_scale_;  // s = F_z0 / F_z0,set
  static Mf2006Coefficients<Scalar> scaled_mf2006(Scalar slip_stiffness_scale,
                                                  Scalar cornering_stiffness_scale) {
    Mf2006Coefficients<Scalar> c = pacejka2006_205_60r15<Scalar>();
    c.lkx = slip_stiffness_scale;
    c.lky = cornering_stiffness_scale;
    return c;
  }
  // BCD_x = (b3 Fz^2 + b4 Fz) e^(-b5 Fz), BCD_y = a3 sin(a4 atan(a5 Fz)).
  static Mf87Coefficients<Scalar> scaled_mf87(Scalar slip_stiffness_scale, Scalar cornering_stiffness_scale) {
    Mf87Coefficients<Scalar> c = bakker_nyborg_pacejka_1987<Scalar>();
    c.b[3] *= slip_stiffness_scale;
    c.b[4] *= slip_stiffness_scale;
    c.a[3] *= cornering_stiffness_scale;
    return c;
  }

  MagicFormula2006<Scalar> mf2006_;
  MagicFormula87<Scalar> mf87_;
};

}  // namespace mu::est
