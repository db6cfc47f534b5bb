#pragma once
// Magic Formula tyre models (docs/method.md section 4): the reference tyre F^MF(kappa, alpha, Fz) that the
// equal-ratio normalisation divides by its own peak friction.
//
// Two coefficient sets, one interface. Every tyre class provides
//   using scalar_type = Scalar;
//   TyreForces<Scalar>    forces(Scalar kappa, Scalar alpha, Scalar fz) const;  // combined slip
//   Scalar                peak_mu_x(Scalar fz) const;                            // D_x / Fz
//   Scalar                peak_mu_y(Scalar fz) const;                            // |D_y| / Fz
//   SlipStiffness<Scalar> slip_stiffness(Scalar fz) const;
// with inputs and outputs in the estimator's convention (types.hpp): SI units, kappa > 0 driving,
// alpha > 0 producing Fy > 0, Fx forward and Fy to the left in the wheel frame.
//
// Camber is not modelled for the 2006 set: docs/method.md gives its camber terms only in part, and a partial
// camber model would produce a misleading camber thrust. Hence the camber-only coefficients of Table A3.1
// (PDY3, PEY4, PKY3, PKY6, PKY7, PVY3, PVY4, RVY3) are not carried.

#include <array>

#include "estimator/scalar_math.hpp"
#include "estimator/slip_jet.hpp"

namespace mu::est {

template <typename Scalar>
struct TyreForces {
  Scalar fx;  // [N]
  Scalar fy;  // [N]
};

// Slopes at zero slip, in the estimator's convention (both positive for a normal tyre).
template <typename Scalar>
struct SlipStiffness {
  Scalar longitudinal;  // dFx / dkappa [N per unit slip]
  Scalar cornering;     // dFy / dalpha [N/rad]
};

namespace detail {

// Below this load the contact produces no force; it also keeps B = K / (C D) away from 0 / 0.
template <typename Scalar>
inline constexpr Scalar kMinTyreLoad = Scalar(1);  // [N]

// The formulas below are written once for a plain Scalar and for a SlipJet (slip_jet.hpp), which carries
// the slopes in kappa and alpha along: T is the type of anything that depends on the slips, Scalar of
// what depends only on the load and the coefficients.

// scalar_math.hpp has no tan; sin/cos keep to its specialisation points.
template <typename T>
T tangent(T x) {
  return math::sin(x) / math::cos(x);
}

// cos(atan x) = 1 / sqrt(1 + x^2) exactly (atan lies in (-pi/2, pi/2)): one root instead of two
// transcendental calls.
template <typename T>
T cos_atan(T x) {
  return T(1) / math::sqrt(x * x + T(1));
}

// B may depend on the slips (the combined-slip weights) or not (the pure curves); x always may.
template <typename B, typename X, typename Scalar>
auto magic_argument(B b, Scalar c, Scalar e, X x) {
  const auto bx = b * x;
  return c * math::atan(bx - e * (bx - math::atan(bx)));
}

// y = sin(C atan(Bx - E (Bx - atan Bx))), the Magic Formula without D and shifts (docs/method.md 4.1).
template <typename B, typename X, typename Scalar>
auto magic_sine(B b, Scalar c, Scalar e, X x) {
  return math::sin(magic_argument(b, c, e, x));
}

// G(B, C, E, x) = cos(C atan(Bx - E (Bx - atan Bx))), the combined-slip weighting shape (docs/method.md 4.4).
template <typename B, typename X, typename Scalar>
auto magic_cosine(B b, Scalar c, Scalar e, X x) {
  return math::cos(magic_argument(b, c, e, x));
}

template <typename Scalar>
Scalar degrees(Scalar radians) {
  return radians * (Scalar(180) / math::pi<Scalar>());
}
template <typename Scalar>
SlipJet<Scalar> degrees(const SlipJet<Scalar>& radians) {
  return radians * (Scalar(180) / math::pi<Scalar>());
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------------
// MF 5.2 / Pacejka 2006 ("MF-Tyre 2002/2004"), ISO signs, turn slip off. Equations as in Pacejka,
// "Tyre and Vehicle Dynamics", 2nd ed. 2006, section 4.3.2, transcribed in docs/method.md 4.4.

template <typename Scalar>
struct Mf2006Coefficients {
  Scalar fnomin = Scalar(0);           // nominal load F_z0 [N]
  Scalar unloaded_radius = Scalar(0);  // R0 [m]

  Scalar pcx1 = Scalar(0), pdx1 = Scalar(0), pdx2 = Scalar(0);
  Scalar pex1 = Scalar(0), pex2 = Scalar(0), pex3 = Scalar(0), pex4 = Scalar(0);
  Scalar pkx1 = Scalar(0), pkx2 = Scalar(0), pkx3 = Scalar(0);
  Scalar phx1 = Scalar(0), phx2 = Scalar(0), pvx1 = Scalar(0), pvx2 = Scalar(0);

  Scalar pcy1 = Scalar(0), pdy1 = Scalar(0), pdy2 = Scalar(0);
  Scalar pey1 = Scalar(0), pey2 = Scalar(0), pey3 = Scalar(0);
  Scalar pky1 = Scalar(0), pky2 = Scalar(0), pky4 = Scalar(0);
  Scalar phy1 = Scalar(0), phy2 = Scalar(0), pvy1 = Scalar(0), pvy2 = Scalar(0);

  Scalar rbx1 = Scalar(0), rbx2 = Scalar(0), rcx1 = Scalar(0), rex1 = Scalar(0), rex2 = Scalar(0);
  Scalar rhx1 = Scalar(0);
  Scalar rby1 = Scalar(0), rby2 = Scalar(0), rby3 = Scalar(0), rcy1 = Scalar(0), rey1 = Scalar(0);
  Scalar rey2 = Scalar(0), rhy1 = Scalar(0), rhy2 = Scalar(0);
  Scalar rvy1 = Scalar(0), rvy2 = Scalar(0), rvy4 = Scalar(0), rvy5 = Scalar(0), rvy6 = Scalar(0);

  // User scaling factors (lambda). LMUX / LMUY scale the friction only: the slip stiffness does not move.
  Scalar lfzo = Scalar(1);
  Scalar lcx = Scalar(1), lmux = Scalar(1), lex = Scalar(1), lkx = Scalar(1), lhx = Scalar(1);
  Scalar lvx = Scalar(1);
  Scalar lcy = Scalar(1), lmuy = Scalar(1), ley = Scalar(1), lky = Scalar(1), lhy = Scalar(1);
  Scalar lvy = Scalar(1);
  Scalar lxal = Scalar(1), lyka = Scalar(1), lvyka = Scalar(1);
};

// Pacejka, "Tyre and Vehicle Dynamics", 2nd ed. 2006, Table A3.1: 205/60R15 91V at 2.2 bar, ISO signs
// (as transcribed in docs/method.md 4.4). Coefficients not listed there are 0.
template <typename Scalar>
constexpr Mf2006Coefficients<Scalar> pacejka2006_205_60r15() {
  using math::lit;
  Mf2006Coefficients<Scalar> c;
  c.fnomin = lit<Scalar>(4000.0L);
  c.unloaded_radius = lit<Scalar>(0.313L);

  c.pcx1 = lit<Scalar>(1.685L);
  c.pdx1 = lit<Scalar>(1.210L);
  c.pdx2 = lit<Scalar>(-0.037L);
  c.pex1 = lit<Scalar>(0.344L);
  c.pex2 = lit<Scalar>(0.095L);
  c.pex3 = lit<Scalar>(-0.020L);
  c.pex4 = lit<Scalar>(0.0L);
  c.pkx1 = lit<Scalar>(21.51L);
  c.pkx2 = lit<Scalar>(-0.163L);
  c.pkx3 = lit<Scalar>(0.245L);
  c.phx1 = lit<Scalar>(-0.002L);
  c.phx2 = lit<Scalar>(0.002L);
  c.pvx1 = lit<Scalar>(0.0L);
  c.pvx2 = lit<Scalar>(0.0L);

  c.pcy1 = lit<Scalar>(1.193L);
  c.pdy1 = lit<Scalar>(-0.990L);
  c.pdy2 = lit<Scalar>(0.145L);
  c.pey1 = lit<Scalar>(-1.003L);
  c.pey2 = lit<Scalar>(-0.537L);
  c.pey3 = lit<Scalar>(-0.083L);
  c.pky1 = lit<Scalar>(-14.95L);
  c.pky2 = lit<Scalar>(2.130L);
  c.pky4 = lit<Scalar>(2.0L);
  c.phy1 = lit<Scalar>(0.003L);
  c.phy2 = lit<Scalar>(-0.001L);
  c.pvy1 = lit<Scalar>(0.045L);
  c.pvy2 = lit<Scalar>(-0.024L);

  c.rbx1 = lit<Scalar>(12.35L);
  c.rbx2 = lit<Scalar>(-10.77L);
  c.rcx1 = lit<Scalar>(1.092L);
  c.rhx1 = lit<Scalar>(0.007L);
  c.rby1 = lit<Scalar>(6.461L);
  c.rby2 = lit<Scalar>(4.196L);
  c.rby3 = lit<Scalar>(-0.015L);
  c.rcy1 = lit<Scalar>(1.081L);
  c.rhy1 = lit<Scalar>(0.009L);
  c.rvy1 = lit<Scalar>(0.053L);
  c.rvy2 = lit<Scalar>(-0.073L);
  c.rvy4 = lit<Scalar>(35.44L);
  c.rvy5 = lit<Scalar>(1.9L);
  c.rvy6 = lit<Scalar>(-10.71L);
  return c;
}

template <typename Scalar>
class MagicFormula2006 {
 public:
  using scalar_type = Scalar;

  explicit MagicFormula2006(const Mf2006Coefficients<Scalar>& coefficients = pacejka2006_205_60r15<Scalar>())
      : c_(coefficients) {}

  const Mf2006Coefficients<Scalar>& coefficients() const { return c_; }

  // ISO: alpha_iso = atan(V_cy / |V_cx|) = -alpha. Fy points along +y in both, so it is passed through.
  TyreForces<Scalar> forces(Scalar kappa, Scalar alpha, Scalar fz) const {
    return forces_iso(kappa, -alpha, fz);
  }

  // The same forces with their exact slopes in kappa and alpha (estimator convention).
  TyreForces<SlipJet<Scalar>> forces_with_slopes(Scalar kappa, Scalar alpha, Scalar fz) const {
    return forces_iso(SlipJet<Scalar>::kappa(kappa), -SlipJet<Scalar>::alpha(alpha), fz);
  }

  // Combined slip with the cosine weighting functions G (docs/method.md 4.4). T: Scalar or SlipJet<Scalar>.
  template <typename T>
  TyreForces<T> forces_iso(T kappa, T alpha_iso, Scalar fz) const {
    if (!(fz > detail::kMinTyreLoad<Scalar>)) {
      return {T(0), T(0)};
    }
    const Scalar dfz = load_increment(fz);
    const T alpha_star = detail::tangent(alpha_iso);
    const T fx = longitudinal_weight(kappa, alpha_star, dfz) * pure_fx(kappa, fz, dfz);
    const T fy = lateral_weight(kappa, alpha_star, dfz) * pure_fy(alpha_star, fz, dfz) +
                 slip_induced_fy(kappa, alpha_star, fz, dfz);
    return {fx, fy};
  }

  // Pure-slip forces Fx0(kappa), Fy0(alpha), ISO signs.
  TyreForces<Scalar> pure_forces_iso(Scalar kappa, Scalar alpha_iso, Scalar fz) const {
    if (!(fz > detail::kMinTyreLoad<Scalar>)) {
      return {Scalar(0), Scalar(0)};
    }
    const Scalar dfz = load_increment(fz);
    return {pure_fx(kappa, fz, dfz), pure_fy(detail::tangent(alpha_iso), fz, dfz)};
  }

  Scalar peak_mu_x(Scalar fz) const { return friction_x(load_increment(fz)); }
  Scalar peak_mu_y(Scalar fz) const { return math::abs(friction_y(load_increment(fz))); }

  SlipStiffness<Scalar> slip_stiffness(Scalar fz) const {
    const Scalar dfz = load_increment(fz);
    return {stiffness_x(fz, dfz), -stiffness_y_iso(fz)};
  }

 private:
  // Degressive friction scaling lambda'_mu of the vertical shifts (Pacejka 2006, A_mu = 10).
  static Scalar degressive(Scalar lambda_mu) {
    const Scalar a_mu = Scalar(10);
    return a_mu * lambda_mu / (Scalar(1) + (a_mu - Scalar(1)) * lambda_mu);
  }

  Scalar nominal_load() const { return c_.lfzo * c_.fnomin; }
  Scalar load_increment(Scalar fz) const { return (fz - nominal_load()) / nominal_load(); }

  Scalar friction_x(Scalar dfz) const { return (c_.pdx1 + c_.pdx2 * dfz) * c_.lmux; }
  Scalar friction_y(Scalar dfz) const { return (c_.pdy1 + c_.pdy2 * dfz) * c_.lmuy; }

  Scalar stiffness_x(Scalar fz, Scalar dfz) const {
    return fz * (c_.pkx1 + c_.pkx2 * dfz) * math::exp(c_.pkx3 * dfz) * c_.lkx;
  }
  Scalar stiffness_y_iso(Scalar fz) const {
    const Scalar fz0 = nominal_load();
    return c_.pky1 * fz0 * math::sin(c_.pky4 * math::atan(fz / (c_.pky2 * fz0))) * c_.lky;
  }

  template <typename T>
  T pure_fx(T kappa, Scalar fz, Scalar dfz) const {
    const T kappa_x = kappa + (c_.phx1 + c_.phx2 * dfz) * c_.lhx;
    const Scalar shape = c_.pcx1 * c_.lcx;
    const Scalar peak = friction_x(dfz) * fz;
    const Scalar curvature = math::min((c_.pex1 + c_.pex2 * dfz + c_.pex3 * dfz * dfz) *
                                           (Scalar(1) - c_.pex4 * math::sign(value_of(kappa_x))) * c_.lex,
                                       Scalar(1));
    const Scalar stiffness_factor = stiffness_x(fz, dfz) / (shape * peak);
    const Scalar shift_v = fz * (c_.pvx1 + c_.pvx2 * dfz) * c_.lvx * degressive(c_.lmux);
    return peak * detail::magic_sine(stiffness_factor, shape, curvature, kappa_x) + shift_v;
  }

  template <typename T>
  T pure_fy(T alpha_star, Scalar fz, Scalar dfz) const {
    const T alpha_y = alpha_star + (c_.phy1 + c_.phy2 * dfz) * c_.lhy;
    const Scalar shape = c_.pcy1 * c_.lcy;
    const Scalar peak = friction_y(dfz) * fz;
    const Scalar curvature =
        math::min((c_.pey1 + c_.pey2 * dfz) * (Scalar(1) - c_.pey3 * math::sign(value_of(alpha_y))) * c_.ley,
                  Scalar(1));
    const Scalar stiffness_factor = stiffness_y_iso(fz) / (shape * peak);
    const Scalar shift_v = fz * (c_.pvy1 + c_.pvy2 * dfz) * c_.lvy * degressive(c_.lmuy);
    return peak * detail::magic_sine(stiffness_factor, shape, curvature, alpha_y) + shift_v;
  }

  // G_x,alpha, normalised to 1 at alpha = 0; it is positive by definition, the clamp only guards slip
  // angles far beyond the fitted range where the cosine would turn over.
  template <typename T>
  T longitudinal_weight(T kappa, T alpha_star, Scalar dfz) const {
    const T b = c_.rbx1 * detail::cos_atan(c_.rbx2 * kappa) * c_.lxal;
    const Scalar e = math::min(c_.rex1 + c_.rex2 * dfz, Scalar(1));
    const Scalar shift = c_.rhx1;
    return math::max(detail::magic_cosine(b, c_.rcx1, e, alpha_star + shift), T(0)) /
           detail::magic_cosine(b, c_.rcx1, e, shift);
  }

  template <typename T>
  T lateral_weight(T kappa, T alpha_star, Scalar dfz) const {
    const T b = c_.rby1 * detail::cos_atan(c_.rby2 * (alpha_star - c_.rby3)) * c_.lyka;
    const Scalar e = math::min(c_.rey1 + c_.rey2 * dfz, Scalar(1));
    const Scalar shift = c_.rhy1 + c_.rhy2 * dfz;
    return math::max(detail::magic_cosine(b, c_.rcy1, e, kappa + shift), T(0)) /
           detail::magic_cosine(b, c_.rcy1, e, shift);
  }

  // S_Vy,kappa: the lateral force that longitudinal slip itself induces (zero at kappa = 0).
  template <typename T>
  T slip_induced_fy(T kappa, T alpha_star, Scalar fz, Scalar dfz) const {
    const T amplitude =
        friction_y(dfz) * fz * (c_.rvy1 + c_.rvy2 * dfz) * detail::cos_atan(c_.rvy4 * alpha_star);
    return amplitude * math::sin(c_.rvy5 * math::atan(c_.rvy6 * kappa)) * c_.lvyka;
  }

  Mf2006Coefficients<Scalar> c_;
};

// ---------------------------------------------------------------------------------------------------
// MF87: Bakker, Nyborg & Pacejka, SAE 870421 (1987). Internal units F_z [kN], kappa [%], alpha and
// gamma [deg], forces [N]. The published signs make Fx follow kappa and Fy follow alpha, which is the
// estimator's convention, so no adapter is needed.

template <typename Scalar>
struct Mf87Coefficients {
  std::array<Scalar, 13> a;  // lateral a0..a12
  std::array<Scalar, 9> b;   // longitudinal b0..b8
};

// The set of docs/method.md 4.2 (as in Wong, "Theory of Ground Vehicles").
template <typename Scalar>
constexpr Mf87Coefficients<Scalar> bakker_nyborg_pacejka_1987() {
  using math::lit;
  return {
      {lit<Scalar>(1.30L), lit<Scalar>(-22.1L), lit<Scalar>(1011.0L), lit<Scalar>(1078.0L),
       lit<Scalar>(1.82L), lit<Scalar>(0.208L), lit<Scalar>(0.000L), lit<Scalar>(-0.354L),
       lit<Scalar>(0.707L), lit<Scalar>(0.028L), lit<Scalar>(0.000L), lit<Scalar>(14.8L),
       lit<Scalar>(0.022L)},
      {lit<Scalar>(1.65L), lit<Scalar>(-21.3L), lit<Scalar>(1144.0L), lit<Scalar>(49.6L), lit<Scalar>(226.0L),
       lit<Scalar>(0.069L), lit<Scalar>(-0.006L), lit<Scalar>(0.056L), lit<Scalar>(0.486L)}};
}

template <typename Scalar>
class MagicFormula87 {
 public:
  using scalar_type = Scalar;

  explicit MagicFormula87(const Mf87Coefficients<Scalar>& coefficients = bakker_nyborg_pacejka_1987<Scalar>())
      : c_(coefficients) {}

  TyreForces<Scalar> forces(Scalar kappa, Scalar alpha, Scalar fz) const {
    return forces(kappa, alpha, fz, Scalar(0));
  }

  // Combined slip by the similarity method (Bakker, Pacejka & Lidner 1989; docs/method.md 4.5), with
  // sigma_x = kappa / (1 + kappa), sigma_y = tan(alpha) / (1 + kappa). Both pure curves are read at the
  // combined theoretical slip sigma through the exact inverse of that map, kappa = sigma / (1 -+ sigma)
  // and alpha = atan(sigma), so the result is the pure force whenever the other slip is zero. Written
  // with r = |(kappa, tan alpha)| and q = |1 + kappa| (sigma = r / q) so a locked wheel (q = 0) stays finite.
  // T: Scalar or SlipJet<Scalar> (the forces with their slopes in kappa and alpha).
  template <typename T>
  TyreForces<T> forces(T kappa, T alpha, Scalar fz, Scalar gamma) const {
    const T tan_alpha = detail::tangent(alpha);
    const Scalar r_value = math::sqrt(value_of(kappa * kappa + tan_alpha * tan_alpha));
    if (!(r_value > Scalar(0))) {
      return pure_forces(kappa, alpha, fz, gamma);
    }
    const T r = math::sqrt(kappa * kappa + tan_alpha * tan_alpha);
    const T q = math::abs(Scalar(1) + kappa);
    const T kappa_equivalent =
        value_of(kappa) < Scalar(0) ? -r / (q + r) : r / math::max(q - r, kMinSlipDenominator * q);
    const T alpha_equivalent = math::sign(value_of(tan_alpha)) * math::atan2(r, q);
    const TyreForces<T> at_sigma = pure_forces(kappa_equivalent, alpha_equivalent, fz, gamma);
    return {math::abs(kappa) / r * at_sigma.fx, math::abs(tan_alpha) / r * at_sigma.fy};
  }

  TyreForces<SlipJet<Scalar>> forces_with_slopes(Scalar kappa, Scalar alpha, Scalar fz) const {
    return forces(SlipJet<Scalar>::kappa(kappa), SlipJet<Scalar>::alpha(alpha), fz, Scalar(0));
  }

  template <typename T>
  TyreForces<T> pure_forces(T kappa, T alpha, Scalar fz, Scalar gamma = Scalar(0)) const {
    if (!(fz > detail::kMinTyreLoad<Scalar>)) {
      return {T(0), T(0)};
    }
    const Scalar fz_kn = fz / Scalar(1000);
    return {pure_fx(Scalar(100) * kappa, fz_kn),
            pure_fy(detail::degrees(alpha), fz_kn, detail::degrees(gamma))};
  }

  // D / Fz = (b1 Fz + b2) / 1000 with Fz in kN: no division by the load.
  Scalar peak_mu_x(Scalar fz) const { return friction_x(fz / Scalar(1000)); }
  Scalar peak_mu_y(Scalar fz) const { return math::abs(friction_y(fz / Scalar(1000))); }

  SlipStiffness<Scalar> slip_stiffness(Scalar fz) const {
    const Scalar fz_kn = fz / Scalar(1000);
    return {Scalar(100) * stiffness_x(fz_kn), detail::degrees(stiffness_y(fz_kn, Scalar(0)))};
  }

 private:
  // Keeps the driving inverse slip map finite as sigma -> 1 (1 - sigma >= 1/8), which only slip angles
  // beyond about 40 deg reach.
  static constexpr Scalar kMinSlipDenominator = Scalar(0.125);

  const std::array<Scalar, 13>& a() const { return c_.a; }
  const std::array<Scalar, 9>& b() const { return c_.b; }

  Scalar friction_x(Scalar fz_kn) const { return (b()[1] * fz_kn + b()[2]) / Scalar(1000); }
  Scalar friction_y(Scalar fz_kn) const { return (a()[1] * fz_kn + a()[2]) / Scalar(1000); }
  Scalar peak_x(Scalar fz_kn) const { return (b()[1] * fz_kn + b()[2]) * fz_kn; }
  Scalar peak_y(Scalar fz_kn) const { return (a()[1] * fz_kn + a()[2]) * fz_kn; }

  // BCD: [N/%] and [N/deg].
  Scalar stiffness_x(Scalar fz_kn) const {
    return (b()[3] * fz_kn * fz_kn + b()[4] * fz_kn) * math::exp(-b()[5] * fz_kn);
  }
  Scalar stiffness_y(Scalar fz_kn, Scalar gamma_deg) const {
    return a()[3] * math::sin(a()[4] * math::atan(a()[5] * fz_kn)) *
           (Scalar(1) - a()[12] * math::abs(gamma_deg));
  }

  template <typename T>
  T pure_fx(T kappa_percent, Scalar fz_kn) const {
    const Scalar shape = b()[0];
    const Scalar peak = peak_x(fz_kn);
    const Scalar curvature = (b()[6] * fz_kn + b()[7]) * fz_kn + b()[8];
    return peak * detail::magic_sine(stiffness_x(fz_kn) / (shape * peak), shape, curvature, kappa_percent);
  }

  template <typename T>
  T pure_fy(T alpha_deg, Scalar fz_kn, Scalar gamma_deg) const {
    const Scalar shape = a()[0];
    const Scalar peak = peak_y(fz_kn);
    const Scalar curvature = (a()[6] * fz_kn + a()[7]) * fz_kn + a()[8];
    const Scalar shift_h = a()[9] * gamma_deg;
    const Scalar shift_v = (a()[10] * fz_kn + a()[11]) * fz_kn * gamma_deg;
    const Scalar stiffness_factor = stiffness_y(fz_kn, gamma_deg) / (shape * peak);
    return peak * detail::magic_sine(stiffness_factor, shape, curvature, alpha_deg + shift_h) + shift_v;
  }

  Mf87Coefficients<Scalar> c_;
};

}  // namespace mu::est
