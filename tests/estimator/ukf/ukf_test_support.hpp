#pragma once
// Independent references for the UKF tests: a textbook linear Kalman filter (explicit inverse, Joseph
// form, so it shares no numerics with the UKF), a reproducible linear scenario, and the chi-square
// survival function in closed form.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace mu::est::test {

inline constexpr int kNx = 8;
inline constexpr int kNz = 3;
using VecX = Eigen::Matrix<double, kNx, 1>;
using MatX = Eigen::Matrix<double, kNx, kNx>;
using VecZ = Eigen::Matrix<double, kNz, 1>;
using MatZ = Eigen::Matrix<double, kNz, kNz>;
using MatZX = Eigen::Matrix<double, kNz, kNx>;

struct LinearKalmanFilter {
  VecX x;
  MatX P;

  void predict(const MatX& F, const VecX& b, const MatX& Q) {
    x = F * x + b;
    P = F * P * F.transpose() + Q;
  }
  void update(const VecZ& z, const MatZX& H, const MatZ& R) {
    const MatZ S = H * P * H.transpose() + R;
    const Eigen::Matrix<double, kNx, kNz> K = P * H.transpose() * S.inverse();
    x = x + K * (z - H * x);
    const MatX A = MatX::Identity() - K * H;
    P = A * P * A.transpose() + K * R * K.transpose();
  }
};

// One step of the scenario: a new H (like the friction measurement, linear in mu for fixed inputs
// that change every step) and a measurement of the random-walk truth.
struct LinearStep {
  MatZX H;
  VecZ z;
};

struct LinearScenario {
  VecX x0 = VecX::Constant(0.5);
  MatX P0 = 0.1 * MatX::Identity();
  MatX Q = MatX::Zero();
  MatZ R = MatZ::Zero();
  MatX F = MatX::Identity();  // the process model f(x) = F x + b
  VecX b = VecX::Zero();
  std::vector<LinearStep> steps;
};

// A random matrix scaled to spectral norm 0.9, so x = F x + b is stable.
inline MatX random_stable_matrix(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  MatX A;
  for (Eigen::Index i = 0; i < A.size(); ++i) {
    A(i) = uniform(rng);
  }
  const Eigen::JacobiSVD<MatX> svd(A);
  return (0.9 / svd.singularValues()(0)) * A;
}

inline LinearScenario make_linear_scenario(std::size_t num_steps, bool linear_process, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform_h(-2.0, 2.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  LinearScenario scenario;
  for (Eigen::Index i = 0; i < kNx; ++i) {
    scenario.Q(i, i) = 1e-5 * (1.0 + 0.1 * static_cast<double>(i));
  }
  scenario.R.diagonal() << 0.01, 0.02, 0.005;
  scenario.R(0, 1) = scenario.R(1, 0) = 0.002;
  if (linear_process) {
    scenario.F = random_stable_matrix(rng);
    scenario.b = 0.05 * VecX::Ones();
  }
  VecX truth = scenario.x0 + VecX::Constant(0.2);
  const Eigen::LLT<MatX> q_factor(scenario.Q);
  const Eigen::LLT<MatZ> r_factor(scenario.R);
  for (std::size_t k = 0; k < num_steps; ++k) {
    VecX w;
    for (Eigen::Index i = 0; i < kNx; ++i) {
      w(i) = normal(rng);
    }
    truth = scenario.F * truth + scenario.b + q_factor.matrixL() * w;
    LinearStep step;
    for (Eigen::Index i = 0; i < step.H.size(); ++i) {
      step.H(i) = uniform_h(rng);
    }
    VecZ v;
    for (Eigen::Index i = 0; i < kNz; ++i) {
      v(i) = normal(rng);
    }
    step.z = step.H * truth + r_factor.matrixL() * v;
    scenario.steps.push_back(step);
  }
  return scenario;
}

// P(chi2_dof > x) = Q(dof/2, x/2), the regularised upper incomplete gamma function, in closed form
// (Abramowitz & Stegun 26.4.4 and 26.4.5):
//   even dof: exp(-x/2) sum_{j<dof/2} (x/2)^j / j!
//   odd dof:  erfc(sqrt(x/2)) + sqrt(2x/pi) exp(-x/2) sum_{j=1}^{(dof-1)/2} x^(j-1) / (1*3*...*(2j-1))
inline double chi_square_survival(int dof, double x) {
  constexpr double kPi = 3.14159265358979323846;
  if (dof % 2 == 0) {
    double term = 1.0;
    double sum = 1.0;
    for (int j = 1; j < dof / 2; ++j) {
      term *= 0.5 * x / static_cast<double>(j);
      sum += term;
    }
    return std::exp(-0.5 * x) * sum;
  }
  double term = std::sqrt(2.0 * x / kPi) * std::exp(-0.5 * x);
  double sum = 0.0;
  for (int j = 1; j <= (dof - 1) / 2; ++j) {
    if (j > 1) {
      term *= x / static_cast<double>(2 * j - 1);
    }
    sum += term;
  }
  return std::erfc(std::sqrt(0.5 * x)) + sum;
}

template <int N>
double min_eigenvalue(const Eigen::Matrix<double, N, N>& matrix) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> solver(matrix);
  return solver.eigenvalues().minCoeff();
}

template <typename Matrix>
double max_abs_difference(const Matrix& a, const Matrix& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace mu::est::test
