#pragma once
// Cholesky factorisation of a covariance with a repair path (docs/background.md 8.2 and 8.5).
//
// UKF users of filterpy, mherb/kalman and Stone-Soup all report "matrix not positive definite" in the
// sigma-point step. Rounding makes a covariance slightly asymmetric or slightly indefinite long before
// it is wrong, so the first repair is cheap and small: symmetrise, add a jitter scaled to the diagonal,
// retry. A matrix that is still not positive definite after that is wrong, and the caller decides what
// to do (the UKF resets it, rate-limited).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>

#include "estimator/scalar_math.hpp"

namespace mu::est {

struct CholeskyOutcome {
  bool factorised = false;   // llt holds a valid factor of (the possibly repaired) matrix
  bool non_finite = false;   // the matrix held NaN/Inf: no jitter can repair that
  std::uint8_t retries = 0;  // jittered attempts made
};

template <typename Scalar, int N>
void symmetrise(Eigen::Matrix<Scalar, N, N>& matrix) {
  for (Eigen::Index col = 0; col < N; ++col) {
    for (Eigen::Index row = col + 1; row < N; ++row) {
      const Scalar mean = math::lit<Scalar>(0.5) * (matrix(row, col) + matrix(col, row));
      matrix(row, col) = mean;
      matrix(col, row) = mean;
    }
  }
}

// Copies the lower triangle onto the upper one, for a symmetric matrix whose lower triangle alone was
// computed (it reads only below the diagonal and writes only above it, so it is alias-free).
template <typename Scalar, int N>
void mirror_lower(Eigen::Matrix<Scalar, N, N>& matrix) {
  matrix.template triangularView<Eigen::StrictlyUpper>() = matrix.transpose();
}

template <typename Scalar, int N>
Scalar max_abs_diagonal(const Eigen::Matrix<Scalar, N, N>& matrix) {
  Scalar largest = Scalar(0);
  for (Eigen::Index i = 0; i < N; ++i) {
    largest = math::max(largest, math::abs(matrix(i, i)));
  }
  return largest;
}

// Eigen's LLT reports success on NaN input (its pivot test `x <= 0` is false for NaN), so finiteness
// is checked explicitly, before and after.
template <typename Scalar, int N>
bool factor_is_usable(const Eigen::LLT<Eigen::Matrix<Scalar, N, N>>& llt) {
  return llt.info() == Eigen::Success && llt.matrixLLT().allFinite();
}

// Factorises `matrix` into `llt`. On failure, symmetrises `matrix` in place and adds
// jitter_relative * 10^k * max|diag| to its diagonal on retry k = 0 .. max_retries-1. A repaired
// matrix is left in `matrix`, so the caller's covariance and its factor agree; after a failed repair
// `matrix` is left symmetrised but without the jitter, so repeated failures do not accumulate it.
template <typename Scalar, int N>
CholeskyOutcome factorise_with_repair(Eigen::Matrix<Scalar, N, N>& matrix,
                                      Eigen::LLT<Eigen::Matrix<Scalar, N, N>>& llt, Scalar jitter_relative,
                                      std::uint8_t max_retries) {
  CholeskyOutcome outcome;
  if (!matrix.allFinite()) {
    outcome.non_finite = true;
    return outcome;
  }
  llt.compute(matrix);
  if (factor_is_usable(llt)) {
    outcome.factorised = true;
    return outcome;
  }
  symmetrise(matrix);
  const Eigen::Matrix<Scalar, N, 1> unjittered_diagonal = matrix.diagonal();
  Scalar jitter = jitter_relative * max_abs_diagonal(matrix);
  while (outcome.retries < max_retries) {
    ++outcome.retries;
    matrix.diagonal().array() += jitter;
    llt.compute(matrix);
    if (factor_is_usable(llt)) {
      outcome.factorised = true;
      return outcome;
    }
    jitter *= math::lit<Scalar>(10.0);
  }
  matrix.diagonal() = unjittered_diagonal;
  return outcome;
}

}  // namespace mu::est
