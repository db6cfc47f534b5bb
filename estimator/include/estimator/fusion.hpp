#pragma once
// Equation (36): from the per-wheel longitudinal and lateral peak estimates to one comprehensive
// mu_peak with its uncertainty (docs/method.md section 3). The fused value is a smooth function of the eight
// filter states, so its variance is g^T P g with g the gradient; the 5 %/95 % bounds follow from it.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstddef>

#include "estimator/calibration.hpp"
#include "estimator/normalisation.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/types.hpp"

namespace mu::est {

constexpr int mu_x_index(std::size_t wheel) { return static_cast<int>(wheel); }
constexpr int mu_y_index(std::size_t wheel) { return static_cast<int>(wheel + kNumWheels); }

template <typename Scalar>
using FrictionState = Eigen::Matrix<Scalar, kFrictionStates, 1>;
template <typename Scalar>
using FrictionCovariance = Eigen::Matrix<Scalar, kFrictionStates, kFrictionStates>;

// What the fusion needs to know about one wheel this step.
template <typename Scalar>
struct WheelFusionInput {
  Scalar slip_angle = Scalar(0);    // alpha [rad]
  Scalar kiencke_long = Scalar(0);  // s_L [-]
  Scalar kiencke_lat = Scalar(0);   // s_S [-]
  Scalar normal_force = Scalar(0);  // Fz [N]
  bool informed_x = false;          // its mu_x has been excited since the last reset
  bool informed_y = false;          // its mu_y has been excited since the last reset
  bool informed() const { return informed_x || informed_y; }
};

template <typename Scalar>
struct WheelFusion {
  Scalar mu_peak = Scalar(0);       // comprehensive peak coefficient of this wheel [-]
  Scalar mu_x_opt = Scalar(0);      // optimal longitudinal utilisation at the current alpha [-]
  Scalar mu_y_opt = Scalar(0);      // optimal lateral utilisation [-]
  Scalar optimal_slip = Scalar(0);  // longitudinal slip at which the reachable peak lies [-]
  Scalar d_mu_x = Scalar(0);        // d mu_peak / d mu_x
  Scalar d_mu_y = Scalar(0);        // d mu_peak / d mu_y
};

template <typename Scalar>
struct FusedEstimate {
  bool available = false;  // no informed wheel: nothing to fuse
  Scalar mu_peak = Scalar(0);
  Scalar sigma = Scalar(0);     // standard deviation of mu_peak [-]
  Scalar mu_lower = Scalar(0);  // 5 % bound
  Scalar mu_upper = Scalar(0);  // 95 % bound
  Scalar mu_x_opt = Scalar(0);
  Scalar mu_y_opt = Scalar(0);
  PerWheel<WheelFusion<Scalar>> wheel{};
};

// Candidate A: the peak area of the adjacent road h reachable by changing s_L at the current alpha.
template <typename Scalar>
WheelFusion<Scalar> fuse_peak_area(const TypicalRoad<Scalar>& adjacent, Scalar mu_x, Scalar mu_y,
                                   const WheelFusionInput<Scalar>& in) {
  const PeakAreaAtSlipAngle<Scalar> area = peak_area(adjacent, math::abs(in.slip_angle));
  const Scalar along = area.mu_tilde * math::cos(area.theta_star);
  const Scalar across = area.mu_tilde * math::sin(area.theta_star);
  WheelFusion<Scalar> out;
  out.mu_x_opt = mu_x * along;
  out.mu_y_opt = mu_y * across;
  out.mu_peak = math::sqrt(out.mu_x_opt * out.mu_x_opt + out.mu_y_opt * out.mu_y_opt);
  out.optimal_slip = area.s_l_star;
  if (out.mu_peak > Scalar(0)) {
    out.d_mu_x = along * out.mu_x_opt / out.mu_peak;
    out.d_mu_y = across * out.mu_y_opt / out.mu_peak;
  }
  return out;
}

// Candidate B: weights by the direction of the resultant slip; longitudinal when there is no slip.
template <typename Scalar>
WheelFusion<Scalar> fuse_slip_weighted(const TypicalRoad<Scalar>& adjacent, Scalar mu_x, Scalar mu_y,
                                       const WheelFusionInput<Scalar>& in) {
  const Scalar sl2 = in.kiencke_long * in.kiencke_long;
  const Scalar ss2 = in.kiencke_lat * in.kiencke_lat;
  const Scalar total = sl2 + ss2;
  const Scalar w_x = total > math::lit<Scalar>(1e-8L) ? sl2 / total : Scalar(1);
  WheelFusion<Scalar> out;
  out.d_mu_x = w_x;
  out.d_mu_y = Scalar(1) - w_x;
  out.mu_peak = w_x * mu_x + (Scalar(1) - w_x) * mu_y;
  const PeakAreaAtSlipAngle<Scalar> area = peak_area(adjacent, math::abs(in.slip_angle));
  out.mu_x_opt = mu_x * area.mu_tilde * math::cos(area.theta_star);
  out.mu_y_opt = mu_y * area.mu_tilde * math::sin(area.theta_star);
  out.optimal_slip = area.s_l_star;
  return out;
}

// Candidate C: inverse-variance weighting of the wheel's two posterior estimates.
template <typename Scalar>
WheelFusion<Scalar> fuse_inverse_variance(const TypicalRoad<Scalar>& adjacent, Scalar mu_x, Scalar mu_y,
                                          Scalar var_x, Scalar var_y, const WheelFusionInput<Scalar>& in) {
  WheelFusion<Scalar> out;
  out.d_mu_x = var_y / (var_x + var_y);
  out.d_mu_y = var_x / (var_x + var_y);
  out.mu_peak = out.d_mu_x * mu_x + out.d_mu_y * mu_y;
  const PeakAreaAtSlipAngle<Scalar> area = peak_area(adjacent, math::abs(in.slip_angle));
  out.mu_x_opt = mu_x * area.mu_tilde * math::cos(area.theta_star);
  out.mu_y_opt = mu_y * area.mu_tilde * math::sin(area.theta_star);
  out.optimal_slip = area.s_l_star;
  return out;
}

// z value of the standard normal at 95 %: the bounds are mu -/+ 1.645 sigma.
template <typename Scalar>
constexpr Scalar kNormalQuantile95 = static_cast<Scalar>(1.6448536269514722L);

template <typename Scalar>
void set_bounds(FusedEstimate<Scalar>& fused) {
  fused.mu_lower = math::max(fused.mu_peak - kNormalQuantile95<Scalar> * fused.sigma, Scalar(0));
  fused.mu_upper = fused.mu_peak + kNormalQuantile95<Scalar> * fused.sigma;
}

// The information-weighted road peak. With the normaliser dividing each direction by its own peak, every
// coefficient estimates the same road peak, so the best linear unbiased estimate from the informed
// ones is the generalised least-squares mean mu = 1^T P^-1 x / 1^T P^-1 1 with variance 1 / 1^T P^-1 1.
// It weights each coefficient by what the data told the filter about it, correlations included (left
// and right coefficients of an axle are individually poor but their sum is well known). When the
// informed coefficients disagree more than P allows (split mu, a model error), the variance is
// scaled by the Birge ratio chi^2 / (k - 1), so the bounds cover the spread instead of ignoring it.
// Returns false (nothing informed, or P not positive definite on the informed set).
template <typename Scalar>
bool information_weighted_peak(const FrictionState<Scalar>& x, const FrictionCovariance<Scalar>& P,
                               const Eigen::Matrix<bool, kFrictionStates, 1>& informed, Scalar& mu,
                               Scalar& sigma) {
  FrictionCovariance<Scalar> P_informed = FrictionCovariance<Scalar>::Identity();
  FrictionState<Scalar> ones = FrictionState<Scalar>::Zero();
  for (int i = 0; i < kFrictionStates; ++i) {
    if (!informed(i)) {
      continue;
    }
    ones(i) = Scalar(1);
    for (int j = 0; j < kFrictionStates; ++j) {
      if (informed(j)) {
        P_informed(i, j) = P(i, j);
      }
    }
  }
  const int count = static_cast<int>(informed.count());
  const Eigen::LLT<FrictionCovariance<Scalar>> factor(P_informed);
  if (count == 0 || factor.info() != Eigen::Success) {
    return false;
  }
  FrictionState<Scalar> weights = ones;
  factor.solveInPlace(weights);
  const Scalar information = weights.sum();
  if (!(information > Scalar(0))) {
    return false;
  }
  mu = weights.dot(x) / information;
  FrictionState<Scalar> residual = (x - FrictionState<Scalar>::Constant(mu)).cwiseProduct(ones);
  FrictionState<Scalar> whitened = residual;
  factor.solveInPlace(whitened);
  const Scalar chi_square = residual.dot(whitened);
  const Scalar birge =
      count > 1 ? math::max(chi_square / static_cast<Scalar>(count - 1), Scalar(1)) : Scalar(1);
  sigma = math::sqrt(birge / information);
  return math::is_finite(mu) && math::is_finite(sigma);
}

template <typename Scalar>
FusedEstimate<Scalar> fuse(FusionMode mode, WheelCombination combination, const TypicalRoad<Scalar>& adjacent,
                           const FrictionState<Scalar>& x, const FrictionCovariance<Scalar>& P,
                           const PerWheel<WheelFusionInput<Scalar>>& wheels) {
  FusedEstimate<Scalar> fused;
  FrictionState<Scalar> gradient = FrictionState<Scalar>::Zero();
  Scalar weight_sum = Scalar(0);
  for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
    const WheelFusionInput<Scalar>& in = wheels[wheel];
    const Scalar mu_x = x(mu_x_index(wheel));
    const Scalar mu_y = x(mu_y_index(wheel));
    WheelFusion<Scalar>& out = fused.wheel[wheel];
    switch (mode) {
      case FusionMode::kSlipWeighted:
        out = fuse_slip_weighted(adjacent, mu_x, mu_y, in);
        break;
      case FusionMode::kInverseVariance:
        out = fuse_inverse_variance(adjacent, mu_x, mu_y, P(mu_x_index(wheel), mu_x_index(wheel)),
                                    P(mu_y_index(wheel), mu_y_index(wheel)), in);
        break;
      case FusionMode::kPeakAreaAtSlipAngle:
      case FusionMode::kInformationWeighted:  // the per-wheel reference signals are candidate A's
        out = fuse_peak_area(adjacent, mu_x, mu_y, in);
        break;
    }
    if (!in.informed()) {
      continue;
    }
    const Scalar weight = combination == WheelCombination::kLoadWeighted ? in.normal_force : Scalar(1);
    weight_sum += weight;
    fused.mu_peak += weight * out.mu_peak;
    fused.mu_x_opt += weight * out.mu_x_opt;
    fused.mu_y_opt += weight * math::abs(out.mu_y_opt);
    gradient(mu_x_index(wheel)) = weight * out.d_mu_x;
    gradient(mu_y_index(wheel)) = weight * out.d_mu_y;
  }
  if (!(weight_sum > Scalar(0))) {
    return fused;
  }
  fused.available = true;
  fused.mu_peak /= weight_sum;
  fused.mu_x_opt /= weight_sum;
  fused.mu_y_opt /= weight_sum;
  gradient /= weight_sum;
  if (mode == FusionMode::kInformationWeighted) {
    Eigen::Matrix<bool, kFrictionStates, 1> informed;
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      informed(mu_x_index(wheel)) = wheels[wheel].informed_x;
      informed(mu_y_index(wheel)) = wheels[wheel].informed_y;
    }
    fused.available = information_weighted_peak(x, P, informed, fused.mu_peak, fused.sigma);
    set_bounds(fused);
    return fused;
  }
  const Scalar variance = (gradient.transpose() * P * gradient)(0, 0);
  fused.sigma = math::sqrt(math::max(variance, Scalar(0)));
  set_bounds(fused);
  return fused;
}

}  // namespace mu::est
