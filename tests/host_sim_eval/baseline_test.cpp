// The baseline: its tyre (peak scaled, slip stiffness unchanged), and its filter against data made with
// the plant's tyre (host_sim/plant, an independent use of the same road modes): it learns mu near
// saturation, and at weak excitation it is slow (road mode b, its own assumption) or biased (road mode a,
// where the slip stiffness scales with mu), while the product's normalised filter converges on mode a.

#include <gtest/gtest.h>

#include <cmath>

#include "baseline/baseline_filter.hpp"
#include "baseline/peak_scaled_tyre.hpp"
#include "estimator/friction_filter.hpp"
#include "estimator/magic_formula.hpp"
#include "plant/tyre.hpp"

namespace {

using mu::baseline::BaselineFrictionFilter;
using mu::baseline::PeakScaledTyre;
namespace est = mu::est;
namespace sim = mu::sim;

constexpr double kNominalLoad = 4000.0;  // FNOMIN of the Pacejka (2006) set

TEST(PeakScaledTyre, PeakAtTheNominalLoadIsMu) {
  const PeakScaledTyre<double> tyre;
  for (const double mu : {0.2, 0.5, 0.85}) {
    double largest = 0.0;
    for (int i = 1; i <= 4000; ++i) {
      largest = std::max(largest, tyre.forces(mu, mu, 1e-4 * i, 0.0, kNominalLoad).fx);
    }
    EXPECT_NEAR(largest / kNominalLoad, mu, 1e-4) << mu;
  }
}

TEST(PeakScaledTyre, SlipStiffnessDoesNotMoveWithMu) {
  // The defining property of LMUX/LMUY scaling (docs/method.md 4.4): B = K / (C D) keeps the slope K at the
  // curve's origin, which the horizontal shift S_Hx = PHX1 (at the nominal load) puts at kappa = -PHX1.
  const PeakScaledTyre<double> tyre;
  const double origin = -est::pacejka2006_205_60r15<double>().phx1;
  const double h = 1e-7;
  const auto stiffness_x = [&](double mu) {
    return (tyre.forces(mu, mu, origin + h, 0.0, kNominalLoad).fx -
            tyre.forces(mu, mu, origin - h, 0.0, kNominalLoad).fx) /
           (2 * h);
  };
  const est::SlipStiffness<double> reference = est::MagicFormula2006<double>().slip_stiffness(kNominalLoad);
  EXPECT_NEAR(stiffness_x(0.2) / reference.longitudinal, 1.0, 1e-3);
  EXPECT_NEAR(stiffness_x(0.9) / reference.longitudinal, 1.0, 1e-3);
  // ... while the force at 10 % slip, near the peak, does scale with it.
  EXPECT_LT(tyre.forces(0.2, 0.2, 0.1, 0.0, kNominalLoad).fx,
            0.3 * tyre.forces(0.9, 0.9, 0.1, 0.0, kNominalLoad).fx);
}

TEST(PeakScaledTyre, EqualsThePlantRoadModeB) {
  const PeakScaledTyre<double> tyre;
  const sim::SurfaceTyre plant(est::pacejka2006_205_60r15<double>(), {0.45, est::RoadId::kWetAsphalt},
                               sim::RoadMode::kLmuScaled);
  for (const double kappa : {-0.3, -0.05, 0.0, 0.02, 0.15}) {
    for (const double alpha : {-0.1, 0.0, 0.03}) {
      for (const double fz : {2500.0, 4500.0}) {
        const est::TyreForces<double> f = tyre.forces(0.45, 0.45, kappa, alpha, fz);
        const sim::TyreForce p = plant.forces(kappa, alpha, fz, 1.0);
        EXPECT_NEAR(f.fx, p.fx, 1e-9 * fz) << kappa << " " << alpha;
        EXPECT_NEAR(f.fy, p.fy, 1e-9 * fz) << kappa << " " << alpha;
      }
    }
  }
}

// Straight braking at a fixed slip on all four wheels, measured a_x and wheel forces from the plant tyre.
class StraightBraking {
 public:
  StraightBraking(double kappa, double mu, sim::RoadMode mode) {
    const est::WheelLoads<double> loads = est::wheel_loads(calibration.vehicle, -3.0, 0.0);
    const sim::SurfaceTyre road(est::pacejka2006_205_60r15<double>(), {mu, est::RoadId::kDryAsphalt}, mode);
    est::PerWheel<double> fx{};
    est::PerWheel<double> fy{};
    const PeakScaledTyre<double> tyre;
    for (std::size_t w = 0; w < est::kNumWheels; ++w) {
      measurement.slip_ratio[w] = kappa;
      measurement.slip_angle[w] = 0.0;
      measurement.slips_usable[w] = true;
      measurement.normal_force[w] = loads.normal_force[w];
      measurement.normalised_force[w] = tyre.normalised_forces(kappa, 0.0, loads.normal_force[w]);
      const sim::TyreForce f = road.forces(kappa, 0.0, loads.normal_force[w], 1.0);
      fx[w] = f.fx;
      fy[w] = f.fy;
      measurement.wheel_long_force[w] = {f.fx, true};
    }
    const est::BodyAcceleration<double> body = est::body_acceleration(calibration.vehicle, fx, fy, 0.0);
    measurement.measured = body;
    measurement.yaw_accel_valid = true;
  }

  est::Calibration<double> calibration{};
  est::FrictionMeasurement<double> measurement{};
};

template <typename Filter, typename Measurement>
void run(Filter& filter, const Measurement& m, double seconds) {
  for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.01)); ++k) {
    filter.step(m, 0.01);
  }
}

TEST(BaselineFilter, ConvergesNearSaturationOnItsOwnRoadModel) {
  const StraightBraking data(-0.1, 0.6, sim::RoadMode::kLmuScaled);
  BaselineFrictionFilter<double> filter(data.calibration);
  run(filter, data.measurement, 1.0);
  for (std::size_t w = 0; w < est::kNumWheels; ++w) {
    EXPECT_NEAR(filter.state()(est::mu_x_index(w)), 0.6, 0.01) << w;
    EXPECT_LT(std::sqrt(filter.covariance()(est::mu_x_index(w), est::mu_x_index(w))), 0.02) << w;
  }
}

// Width of the 5..95 % band of one coefficient.
double band(const est::FrictionCovariance<double>& P, int index) {
  return 2.0 * est::kNormalQuantile95<double> * std::sqrt(P(index, index));
}

TEST(BaselineFilter, IsSlowAtWeakExcitation) {
  // 0.6 % slip on mu 0.8: about 14 % utilisation. The baseline's own model is exact here (road mode b),
  // yet after 5 s every coefficient's band is still wider than a Valid estimate may be.
  const StraightBraking data(-0.006, 0.8, sim::RoadMode::kLmuScaled);
  BaselineFrictionFilter<double> filter(data.calibration);
  run(filter, data.measurement, 5.0);
  for (std::size_t w = 0; w < est::kNumWheels; ++w) {
    EXPECT_GT(band(filter.covariance(), est::mu_x_index(w)), data.calibration.status.valid_max_band_width)
        << w;
  }
}

TEST(BaselineFilter, IsBiasedAtWeakExcitationWhereTheStiffnessScalesWithMu) {
  // Road mode a: the force at small slip is (mu / mu_MF) K kappa. The baseline can only explain the
  // smaller force by a tyre that saturates below it, i.e. a far too low mu; the normalised filter of the
  // product recovers mu from the same data within a second.
  const StraightBraking data(-0.006, 0.8, sim::RoadMode::kConsistent);
  BaselineFrictionFilter<double> baseline(data.calibration);
  est::FrictionFilter<double> product(data.calibration);
  run(baseline, data.measurement, 5.0);
  run(product, data.measurement, 1.0);
  for (std::size_t w = 0; w < est::kNumWheels; ++w) {
    EXPECT_LT(baseline.state()(est::mu_x_index(w)), 0.8 - 0.5) << w;
    EXPECT_NEAR(product.state()(est::mu_x_index(w)), 0.8, 0.01) << w;
  }
}

}  // namespace
