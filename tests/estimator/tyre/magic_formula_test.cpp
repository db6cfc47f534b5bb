// Magic Formula tyres against the [CHECK] tables of docs/method.md 4.2 (MF87) and 4.4 (Pacejka 2006,
// 205/60R15), plus the structural properties the estimator relies on (friction scaling, combined slip,
// sign conventions).
//
// Peak locations: the tables print kappa* to 0.001 and alpha* to 0.1 deg (all six alpha* entries are even
// tenths, i.e. read off a 0.2 deg grid). The peaks are flat, so the locations are checked to one unit of
// the printed digit.

#include "estimator/magic_formula.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "tyre_test_support.hpp"

namespace mu::est {
namespace {

using test::deg;
using test::to_deg;
using test::wide;

constexpr double kKappaLocationTolerance = 1e-3;
constexpr double kAlphaLocationToleranceDeg = 0.1;
constexpr double kStiffnessRelTolerance = 1e-3;

struct TyreRow {
  double fz;
  double mu_x_peak;
  double kappa_at_peak;
  double mu_y_peak;
  double alpha_at_peak_deg;
  double k_x;
  double k_y;
};

// docs/method.md 4.4 [CHECK]; K_y in ISO signs.
constexpr std::array<TyreRow, 3> kMf2006Table = {{
    {2000.0, 1.228, 0.165, 1.005, 14.2, 38204.0, -26609.0},
    {4000.0, 1.210, 0.147, 0.945, 14.0, 86040.0, -46009.0},
    {6000.0, 1.191, 0.131, 0.884, 14.8, 145326.0, -56303.0},
}};

// docs/method.md 4.2 [CHECK]; C_kappa per unit slip, C_alpha per rad.
constexpr std::array<TyreRow, 3> kMf87Table = {{
    {2000.0, 1.101, 0.119, 0.967, 9.4, 56657.0, 40610.0},
    {4000.0, 1.059, 0.104, 0.923, 9.4, 128816.0, 58862.0},
    {6000.0, 1.016, 0.092, 0.878, 10.8, 207660.0, 61659.0},
}};

template <typename Scalar>
Scalar load(const TyreRow& row) {
  return static_cast<Scalar>(row.fz);
}

TYRE_SCALAR_TEST(Mf2006PurePeaksMatchTable) {
  const MagicFormula2006<Scalar> tyre;
  for (const TyreRow& row : kMf2006Table) {
    const Scalar fz = load<Scalar>(row);
    const test::Maximum x = test::maximise<Scalar>(
        [&](Scalar kappa) { return tyre.pure_forces_iso(kappa, Scalar(0), fz).fx / fz; }, 0.0, 0.5);
    EXPECT_NEAR(x.value, row.mu_x_peak, 1e-3) << row.fz;
    EXPECT_NEAR(x.x, row.kappa_at_peak, kKappaLocationTolerance) << row.fz;
    // ISO: alpha > 0 gives Fy < 0, so the positive-alpha peak is the maximum of -Fy.
    const test::Maximum y = test::maximise<Scalar>(
        [&](Scalar alpha) { return -tyre.pure_forces_iso(Scalar(0), alpha, fz).fy / fz; }, 0.0, deg(40.0));
    EXPECT_NEAR(y.value, row.mu_y_peak, 1e-3) << row.fz;
    EXPECT_NEAR(to_deg(y.x), row.alpha_at_peak_deg, kAlphaLocationToleranceDeg) << row.fz;
  }
}

// mu_x,MF = D_x / Fz = PDX1 + PDX2 dfz, mu_y,MF = |PDY1 + PDY2 dfz| (docs/method.md 2); 0.99 at 4 kN.
TYRE_SCALAR_TEST(Mf2006PeakFrictionIsDOverFz) {
  const MagicFormula2006<Scalar> tyre;
  for (const double fz : {2000.0, 4000.0, 6000.0}) {
    const double dfz = (fz - 4000.0) / 4000.0;
    EXPECT_NEAR(wide(tyre.peak_mu_x(static_cast<Scalar>(fz))), 1.210 - 0.037 * dfz, 1e-6);
    EXPECT_NEAR(wide(tyre.peak_mu_y(static_cast<Scalar>(fz))), std::fabs(-0.990 + 0.145 * dfz), 1e-6);
  }
  EXPECT_NEAR(wide(tyre.peak_mu_y(Scalar(4000))), 0.990, 1e-6);
}

// The slope at the zero of the curve is K: the finite difference checks that B = K / (C D) is wired up.
template <typename Tyre, typename Scalar>
double longitudinal_slope(const Tyre& tyre, Scalar kappa0, Scalar fz) {
  const Scalar h = Scalar(1e-4);
  return (wide(tyre.forces(kappa0 + h, Scalar(0), fz).fx) - wide(tyre.forces(kappa0 - h, Scalar(0), fz).fx)) /
         (2.0 * wide(h));
}

template <typename Tyre, typename Scalar>
double cornering_slope(const Tyre& tyre, Scalar alpha0, Scalar fz) {
  const Scalar h = Scalar(1e-4);
  return (wide(tyre.forces(Scalar(0), alpha0 + h, fz).fy) - wide(tyre.forces(Scalar(0), alpha0 - h, fz).fy)) /
         (2.0 * wide(h));
}

TYRE_SCALAR_TEST(Mf2006StiffnessMatchesTable) {
  const MagicFormula2006<Scalar> tyre;
  for (const TyreRow& row : kMf2006Table) {
    const Scalar fz = load<Scalar>(row);
    const SlipStiffness<Scalar> k = tyre.slip_stiffness(fz);
    EXPECT_NEAR(wide(k.longitudinal), row.k_x, kStiffnessRelTolerance * std::fabs(row.k_x)) << row.fz;
    // Estimator convention: dFy/dalpha = -K_yalpha(ISO).
    EXPECT_NEAR(-wide(k.cornering), row.k_y, kStiffnessRelTolerance * std::fabs(row.k_y)) << row.fz;

    const double dfz = (row.fz - 4000.0) / 4000.0;
    const Scalar kappa_zero = static_cast<Scalar>(-(-0.002 + 0.002 * dfz));  // -S_Hx, S_Vx = 0
    EXPECT_NEAR(longitudinal_slope(tyre, kappa_zero, fz), row.k_x,
                kStiffnessRelTolerance * std::fabs(row.k_x));
    const Scalar alpha_y_zero = static_cast<Scalar>(0.003 - 0.001 * dfz);  // alpha_iso = -S_Hy
    EXPECT_NEAR(cornering_slope(tyre, alpha_y_zero, fz), -row.k_y,
                kStiffnessRelTolerance * std::fabs(row.k_y));
  }
}

TYRE_SCALAR_TEST(Mf2006SignConventionAdapter) {
  const MagicFormula2006<Scalar> tyre;
  const Scalar fz = Scalar(4000);
  const Scalar alpha = static_cast<Scalar>(deg(3.0));
  EXPECT_LT(wide(tyre.forces_iso(Scalar(0), alpha, fz).fy), 0.0);
  EXPECT_GT(wide(tyre.forces(Scalar(0), alpha, fz).fy), 0.0);
  EXPECT_EQ(wide(tyre.forces(Scalar(0.03), alpha, fz).fy),
            wide(tyre.forces_iso(Scalar(0.03), -alpha, fz).fy));
  EXPECT_EQ(wide(tyre.forces(Scalar(0.03), alpha, fz).fx),
            wide(tyre.forces_iso(Scalar(0.03), -alpha, fz).fx));
  EXPECT_GT(wide(tyre.forces(Scalar(0.05), Scalar(0), fz).fx), 0.0);
  EXPECT_LT(wide(tyre.forces(Scalar(-0.05), Scalar(0), fz).fx), 0.0);
  EXPECT_GT(wide(tyre.slip_stiffness(fz).cornering), 0.0);
}

// LMUX / LMUY act on D only; B = K / (C D) compensates, so the slip stiffness does not move
// (docs/method.md 4.4).
TYRE_SCALAR_TEST(Mf2006FrictionScalingMovesPeakNotStiffness) {
  const MagicFormula2006<Scalar> nominal;
  Mf2006Coefficients<Scalar> scaled_coefficients = pacejka2006_205_60r15<Scalar>();
  scaled_coefficients.lmux = Scalar(0.5);
  scaled_coefficients.lmuy = Scalar(0.5);
  const MagicFormula2006<Scalar> scaled(scaled_coefficients);
  const Scalar fz = Scalar(4000);

  EXPECT_NEAR(wide(scaled.peak_mu_x(fz)), 0.5 * wide(nominal.peak_mu_x(fz)), 1e-6);
  EXPECT_NEAR(wide(scaled.peak_mu_y(fz)), 0.5 * wide(nominal.peak_mu_y(fz)), 1e-6);
  const test::Maximum peak_x = test::maximise<Scalar>(
      [&](Scalar kappa) { return scaled.pure_forces_iso(kappa, Scalar(0), fz).fx / fz; }, 0.0, 0.5);
  EXPECT_NEAR(peak_x.value, 0.5 * 1.210, 1e-3);

  EXPECT_EQ(wide(scaled.slip_stiffness(fz).longitudinal), wide(nominal.slip_stiffness(fz).longitudinal));
  EXPECT_EQ(wide(scaled.slip_stiffness(fz).cornering), wide(nominal.slip_stiffness(fz).cornering));
  const Scalar kappa_zero = Scalar(0.002);
  EXPECT_NEAR(longitudinal_slope(scaled, kappa_zero, fz), 86040.0, kStiffnessRelTolerance * 86040.0);
  const Scalar alpha_y_zero = Scalar(0.003);
  EXPECT_NEAR(cornering_slope(scaled, alpha_y_zero, fz), 46009.0, kStiffnessRelTolerance * 46009.0);
}

TYRE_SCALAR_TEST(Mf2006CombinedEqualsPureAtZeroOtherSlip) {
  const MagicFormula2006<Scalar> tyre;
  for (const double fz : {2000.0, 4000.0, 6000.0}) {
    const Scalar load_n = static_cast<Scalar>(fz);
    for (const double kappa : {-0.3, -0.1, -0.02, 0.0, 0.02, 0.1, 0.3}) {
      const Scalar k = static_cast<Scalar>(kappa);
      EXPECT_EQ(wide(tyre.forces_iso(k, Scalar(0), load_n).fx),
                wide(tyre.pure_forces_iso(k, Scalar(0), load_n).fx));
    }
    for (const double alpha_deg : {-12.0, -4.0, -1.0, 0.0, 1.0, 4.0, 12.0}) {
      const Scalar a = static_cast<Scalar>(deg(alpha_deg));
      EXPECT_EQ(wide(tyre.forces_iso(Scalar(0), a, load_n).fy),
                wide(tyre.pure_forces_iso(Scalar(0), a, load_n).fy));
    }
  }
}

// Fx falls with |alpha| at every kappa. Fy falls with |kappa| once |kappa| >= 0.1; below that the
// kappa-induced S_Vy,kappa of this set can raise |Fy| by a few per cent in braking.
TYRE_SCALAR_TEST(Mf2006CombinedSlipReducesForces) {
  const MagicFormula2006<Scalar> tyre;
  for (const double fz : {2000.0, 4000.0, 6000.0}) {
    const Scalar load_n = static_cast<Scalar>(fz);
    for (const double kappa : {-0.2, -0.1, -0.05, -0.02, 0.02, 0.05, 0.1, 0.2}) {
      const Scalar k = static_cast<Scalar>(kappa);
      double previous = std::fabs(wide(tyre.forces(k, Scalar(0), load_n).fx));
      for (const double alpha_deg : {1.0, 2.0, 5.0, 10.0}) {
        for (const double sign : {-1.0, 1.0}) {
          const double fx =
              std::fabs(wide(tyre.forces(k, static_cast<Scalar>(sign * deg(alpha_deg)), load_n).fx));
          EXPECT_LT(fx, previous) << fz << " kappa=" << kappa << " alpha=" << sign * alpha_deg;
        }
        previous = std::fabs(wide(tyre.forces(k, static_cast<Scalar>(deg(alpha_deg)), load_n).fx));
      }
    }
    for (const double alpha_deg : {-10.0, -5.0, -2.0, 2.0, 5.0, 10.0}) {
      const Scalar a = static_cast<Scalar>(deg(alpha_deg));
      const double pure = std::fabs(wide(tyre.forces(Scalar(0), a, load_n).fy));
      for (const double kappa : {-0.5, -0.2, -0.1, 0.1, 0.2, 0.5}) {
        const double fy = std::fabs(wide(tyre.forces(static_cast<Scalar>(kappa), a, load_n).fy));
        EXPECT_LT(fy, pure) << fz << " kappa=" << kappa << " alpha=" << alpha_deg;
      }
    }
  }
}

TYRE_SCALAR_TEST(Mf87PurePeaksMatchTable) {
  const MagicFormula87<Scalar> tyre;
  for (const TyreRow& row : kMf87Table) {
    const Scalar fz = load<Scalar>(row);
    const test::Maximum x = test::maximise<Scalar>(
        [&](Scalar kappa) { return tyre.pure_forces(kappa, Scalar(0), fz).fx / fz; }, 0.0, 0.5);
    EXPECT_NEAR(x.value, row.mu_x_peak, 1e-3) << row.fz;
    EXPECT_NEAR(x.x, row.kappa_at_peak, kKappaLocationTolerance) << row.fz;
    const test::Maximum y = test::maximise<Scalar>(
        [&](Scalar alpha) { return tyre.pure_forces(Scalar(0), alpha, fz).fy / fz; }, 0.0, deg(40.0));
    EXPECT_NEAR(y.value, row.mu_y_peak, 1e-3) << row.fz;
    EXPECT_NEAR(to_deg(y.x), row.alpha_at_peak_deg, kAlphaLocationToleranceDeg) << row.fz;
    // mu_x,MF = (b1 Fz + b2) / 1000, mu_y,MF = (a1 Fz + a2) / 1000 with Fz in kN (docs/method.md 2).
    const double fz_kn = row.fz / 1000.0;
    EXPECT_NEAR(wide(tyre.peak_mu_x(fz)), (-21.3 * fz_kn + 1144.0) / 1000.0, 1e-6);
    EXPECT_NEAR(wide(tyre.peak_mu_y(fz)), (-22.1 * fz_kn + 1011.0) / 1000.0, 1e-6);
  }
}

TYRE_SCALAR_TEST(Mf87StiffnessMatchesTable) {
  const MagicFormula87<Scalar> tyre;
  for (const TyreRow& row : kMf87Table) {
    const Scalar fz = load<Scalar>(row);
    const SlipStiffness<Scalar> k = tyre.slip_stiffness(fz);
    EXPECT_NEAR(wide(k.longitudinal), row.k_x, kStiffnessRelTolerance * row.k_x) << row.fz;
    EXPECT_NEAR(wide(k.cornering), row.k_y, kStiffnessRelTolerance * row.k_y) << row.fz;
    EXPECT_NEAR(longitudinal_slope(tyre, Scalar(0), fz), row.k_x, kStiffnessRelTolerance * row.k_x);
    EXPECT_NEAR(cornering_slope(tyre, Scalar(0), fz), row.k_y, kStiffnessRelTolerance * row.k_y);
  }
}

// Camber: S_Hy = a9 gamma shifts the curve and S_Vy = a11 Fz gamma lifts it, so at alpha = -a9 gamma
// the lateral force is exactly S_Vy (a10 = 0; units kN and degrees).
TYRE_SCALAR_TEST(Mf87CamberShiftsTheLateralCurve) {
  const MagicFormula87<Scalar> tyre;
  const double gamma_deg = 2.0;
  const Scalar fz = Scalar(4000);
  const Scalar alpha = static_cast<Scalar>(deg(-0.028 * gamma_deg));
  const Scalar gamma = static_cast<Scalar>(deg(gamma_deg));
  EXPECT_NEAR(wide(tyre.pure_forces(Scalar(0), alpha, fz, gamma).fy), 14.8 * 4.0 * gamma_deg, 1e-2);
  EXPECT_NEAR(wide(tyre.forces(Scalar(0), alpha, fz, gamma).fy), 14.8 * 4.0 * gamma_deg, 1e-2);
}

TYRE_SCALAR_TEST(Mf87CombinedEqualsPureAtZeroOtherSlip) {
  const MagicFormula87<Scalar> tyre;
  const Scalar fz = Scalar(4000);
  for (const double kappa : {-0.9, -0.3, -0.1, -0.02, 0.02, 0.1, 0.3, 0.9}) {
    const Scalar k = static_cast<Scalar>(kappa);
    const double pure = wide(tyre.pure_forces(k, Scalar(0), fz).fx);
    EXPECT_NEAR(wide(tyre.forces(k, Scalar(0), fz).fx), pure, 1e-5 * std::fabs(pure)) << kappa;
    EXPECT_EQ(wide(tyre.forces(k, Scalar(0), fz).fy), 0.0);
  }
  for (const double alpha_deg : {-12.0, -4.0, -1.0, 1.0, 4.0, 12.0}) {
    const Scalar a = static_cast<Scalar>(deg(alpha_deg));
    const double pure = wide(tyre.pure_forces(Scalar(0), a, fz).fy);
    EXPECT_NEAR(wide(tyre.forces(Scalar(0), a, fz).fy), pure, 1e-5 * std::fabs(pure)) << alpha_deg;
    EXPECT_EQ(wide(tyre.forces(Scalar(0), a, fz).fx), 0.0);
  }
  EXPECT_EQ(wide(tyre.forces(Scalar(0), Scalar(0), fz).fx), 0.0);
  EXPECT_EQ(wide(tyre.forces(Scalar(0), Scalar(0), fz).fy), 0.0);
}

// Fx falls with |alpha| everywhere. Fy falls with |kappa| except at small braking slip in the linear
// range: sigma_y = tan(alpha) / (1 + kappa) grows when kappa < 0, which outweighs the saturation at
// 6 kN for kappa = -0.02 and |alpha| <= 2 deg (|Fy| +1.3 %), so kappa = -0.02 is left out of the
// lateral check.
TYRE_SCALAR_TEST(Mf87CombinedSlipReducesForces) {
  const MagicFormula87<Scalar> tyre;
  for (const double fz : {2000.0, 4000.0, 6000.0}) {
    const Scalar load_n = static_cast<Scalar>(fz);
    for (const double kappa : {-0.2, -0.1, -0.05, -0.02, 0.02, 0.05, 0.1, 0.2}) {
      const Scalar k = static_cast<Scalar>(kappa);
      const double pure = std::fabs(wide(tyre.forces(k, Scalar(0), load_n).fx));
      for (const double alpha_deg : {-10.0, -5.0, -2.0, -1.0, 1.0, 2.0, 5.0, 10.0}) {
        const double fx = std::fabs(wide(tyre.forces(k, static_cast<Scalar>(deg(alpha_deg)), load_n).fx));
        EXPECT_LT(fx, pure) << fz << " kappa=" << kappa << " alpha=" << alpha_deg;
      }
    }
    for (const double alpha_deg : {-10.0, -5.0, -2.0, -1.0, 1.0, 2.0, 5.0, 10.0}) {
      const Scalar a = static_cast<Scalar>(deg(alpha_deg));
      const double pure = std::fabs(wide(tyre.forces(Scalar(0), a, load_n).fy));
      for (const double kappa : {-0.2, -0.1, -0.05, 0.02, 0.05, 0.1, 0.2}) {
        const double fy = std::fabs(wide(tyre.forces(static_cast<Scalar>(kappa), a, load_n).fy));
        EXPECT_LT(fy, pure) << fz << " kappa=" << kappa << " alpha=" << alpha_deg;
      }
    }
  }
}

// A locked wheel (kappa = -1) is a legal input: the force is finite and opposes the sliding velocity.
TYRE_SCALAR_TEST(Mf87LockedWheelIsFinite) {
  const MagicFormula87<Scalar> tyre;
  const TyreForces<Scalar> f = tyre.forces(Scalar(-1), static_cast<Scalar>(deg(5.0)), Scalar(4000));
  EXPECT_TRUE(std::isfinite(wide(f.fx)));
  EXPECT_TRUE(std::isfinite(wide(f.fy)));
  EXPECT_LT(wide(f.fx), 0.0);
  EXPECT_GT(wide(f.fy), 0.0);
}

template <typename Tyre>
void expect_no_force_without_load(const Tyre& tyre) {
  using Scalar = typename Tyre::scalar_type;
  for (const double fz : {0.0, -500.0}) {
    const TyreForces<Scalar> f = tyre.forces(Scalar(0.1), Scalar(0.05), static_cast<Scalar>(fz));
    EXPECT_EQ(wide(f.fx), 0.0);
    EXPECT_EQ(wide(f.fy), 0.0);
  }
}

TYRE_SCALAR_TEST(NoForceWithoutLoad) {
  expect_no_force_without_load(MagicFormula2006<Scalar>());
  expect_no_force_without_load(MagicFormula87<Scalar>());
}

// forces_with_slopes: the value is forces() and the slopes are the derivatives, checked against central
// differences of forces() in double (step 1e-6, truncation error ~1e-12 relative) over combined slip
// in both directions.
template <typename Tyre>
void expect_exact_slopes(const Tyre& tyre) {
  constexpr double kStep = 1e-6;
  constexpr double kRelTolerance = 1e-5;
  for (const double fz : {2500.0, 4000.0, 6500.0}) {
    for (const double kappa : {-0.3, -0.08, -0.01, 0.004, 0.02, 0.15}) {
      for (const double alpha_deg : {-9.0, -1.5, 0.3, 2.0, 12.0}) {
        const double alpha = deg(alpha_deg);
        const TyreForces<SlipJet<double>> jet = tyre.forces_with_slopes(kappa, alpha, fz);
        const TyreForces<double> f = tyre.forces(kappa, alpha, fz);
        EXPECT_NEAR(jet.fx.value, f.fx, 1e-9 * fz);
        EXPECT_NEAR(jet.fy.value, f.fy, 1e-9 * fz);
        const TyreForces<double> k_up = tyre.forces(kappa + kStep, alpha, fz);
        const TyreForces<double> k_down = tyre.forces(kappa - kStep, alpha, fz);
        const TyreForces<double> a_up = tyre.forces(kappa, alpha + kStep, fz);
        const TyreForces<double> a_down = tyre.forces(kappa, alpha - kStep, fz);
        const double scale = 10.0 * fz;  // slopes are of order the load per unit slip or more
        EXPECT_NEAR(jet.fx.d_kappa, (k_up.fx - k_down.fx) / (2 * kStep), kRelTolerance * scale);
        EXPECT_NEAR(jet.fy.d_kappa, (k_up.fy - k_down.fy) / (2 * kStep), kRelTolerance * scale);
        EXPECT_NEAR(jet.fx.d_alpha, (a_up.fx - a_down.fx) / (2 * kStep), kRelTolerance * scale);
        EXPECT_NEAR(jet.fy.d_alpha, (a_up.fy - a_down.fy) / (2 * kStep), kRelTolerance * scale);
      }
    }
  }
}

TEST(TyreSlopes, Mf2006SlopesAreTheDerivatives) { expect_exact_slopes(MagicFormula2006<double>()); }
TEST(TyreSlopes, Mf87SlopesAreTheDerivatives) { expect_exact_slopes(MagicFormula87<double>()); }

// MF87 without camber has no shifts, so its slopes at zero slip are the published BCD stiffnesses (the
// 2006 set's horizontal shifts move its BCD point off zero slip).
TEST(TyreSlopes, Mf87SlopesAtZeroSlipAreTheSlipStiffness) {
  const MagicFormula87<double> tyre;
  for (const double fz : {2500.0, 4000.0, 6500.0}) {
    const SlipStiffness<double> k = tyre.slip_stiffness(fz);
    const TyreForces<SlipJet<double>> at_zero = tyre.forces_with_slopes(0.0, 0.0, fz);
    EXPECT_NEAR(at_zero.fx.d_kappa, k.longitudinal, 1e-9 * k.longitudinal) << fz;
    EXPECT_NEAR(at_zero.fy.d_alpha, k.cornering, 1e-9 * k.cornering) << fz;
  }
}

}  // namespace
}  // namespace mu::est
