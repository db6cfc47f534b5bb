#pragma once
// Static-allocation scaled Unscented Kalman Filter (docs/method.md 6.2; docs/architecture.md 6.4;
// docs/background.md 8.2 and 8.5). The structure and guards follow PX4 EKF2:
// every numerical failure has its own status bit and counter, and a bad step leaves the filter as it
// was instead of propagating NaN or an indefinite covariance.
//
// Sigma-point scaling. The default is alpha = 1, beta = 2, kappa = 0, so lambda = 0 and
//   W0(m) = 0, W0(c) = 2, Wi = 1 / (2n), spread sqrt(n + lambda) = sqrt(n).
// Every weight is non-negative, so the sampled covariances are sums of positive semi-definite terms
// and cannot lose definiteness by cancellation; float32 is safe. The widely copied alpha = 1e-3 gives
// W0(m) = 1 - 1/alpha^2 ~ -1e6: two sums of size 1e6 cancel to O(1), which leaves no significant digit
// in float32 (docs/background.md 8.2). kappa = 3 - n would match the Gaussian fourth moment, but for the
// friction filter's n = 10 it makes W0 = 1 - n/3 = -7/3 < 0; the friction measurement is linear in mu for
// fixed inputs, so higher moments buy nothing and the sign of the weights matters more.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "estimator/cholesky_guard.hpp"
#include "estimator/profile.hpp"
#include "estimator/scalar_math.hpp"

namespace mu::est {

// ---------------------------------------------------------------------------------------------------
// Chi-square gate thresholds.

enum class ChiSquareLevel : std::uint8_t { k95 = 0, k99 = 1, k999 = 2 };
inline constexpr int kChiSquareMaxDof = 8;

// Upper-tail critical values c with P(chi2_dof > c) = 1 - level, dof = 1..8, rows 95 %, 99 %, 99.9 %.
// Source: NIST/SEMATECH e-Handbook of Statistical Methods, section 1.3.6.7.4, "Critical Values of the
// Chi-Square Distribution" (three decimals).
inline constexpr std::array<std::array<double, kChiSquareMaxDof>, 3> kChiSquareTable = {{
    {3.841, 5.991, 7.815, 9.488, 11.070, 12.592, 14.067, 15.507},
    {6.635, 9.210, 11.345, 13.277, 15.086, 16.812, 18.475, 20.090},
    {10.828, 13.816, 16.266, 18.467, 20.515, 22.458, 24.322, 26.124},
}};

template <typename Scalar, int MaxDof>
constexpr std::array<Scalar, static_cast<std::size_t>(MaxDof)> make_chi_square_thresholds(
    ChiSquareLevel level) {
  std::array<Scalar, static_cast<std::size_t>(MaxDof)> thresholds{};
  for (std::size_t dof = 1; dof <= thresholds.size(); ++dof) {
    thresholds[dof - 1u] = static_cast<Scalar>(kChiSquareTable[static_cast<std::size_t>(level)][dof - 1u]);
  }
  return thresholds;
}

// Thresholds for dof = 1 .. MaxDof (index dof - 1). A variable template, so the double-to-Scalar
// conversion happens at compile time (no soft double on the M4F).
template <typename Scalar, int MaxDof, ChiSquareLevel Level>
inline constexpr std::array<Scalar, static_cast<std::size_t>(MaxDof)> kChiSquareThresholds =
    make_chi_square_thresholds<Scalar, MaxDof>(Level);

// ---------------------------------------------------------------------------------------------------
// Sigma-point weights of the scaled unscented transform (Wan & van der Merwe 2000):
//   lambda = alpha^2 (n + kappa) - n, W0(m) = lambda / (n + lambda),
//   W0(c) = W0(m) + 1 - alpha^2 + beta, Wi(m) = Wi(c) = 1 / (2 (n + lambda)).

template <typename Scalar>
struct SigmaWeights {
  Scalar mean_centre = Scalar(0);        // W0(m)
  Scalar covariance_centre = Scalar(0);  // W0(c)
  Scalar other = Scalar(0);              // Wi(m) = Wi(c), i = 1 .. 2n
  Scalar spread = Scalar(0);             // sqrt(n + lambda): sigma offset per Cholesky column
};

template <typename Scalar>
bool sigma_weights_valid(int n, Scalar alpha, Scalar beta, Scalar kappa) {
  const Scalar dimension = static_cast<Scalar>(n);
  const Scalar scaled = alpha * alpha * (dimension + kappa);  // n + lambda
  return n > 0 && math::is_finite(alpha) && math::is_finite(beta) && math::is_finite(kappa) &&
         alpha > Scalar(0) && scaled > Scalar(0) && math::is_finite(scaled);
}

// Precondition: sigma_weights_valid(n, alpha, beta, kappa).
template <typename Scalar>
SigmaWeights<Scalar> make_sigma_weights(int n, Scalar alpha, Scalar beta, Scalar kappa) {
  const Scalar dimension = static_cast<Scalar>(n);
  const Scalar scaled = alpha * alpha * (dimension + kappa);  // n + lambda
  const Scalar lambda = scaled - dimension;
  SigmaWeights<Scalar> weights;
  weights.mean_centre = lambda / scaled;
  weights.covariance_centre = weights.mean_centre + Scalar(1) - alpha * alpha + beta;
  weights.other = Scalar(1) / (Scalar(2) * scaled);
  weights.spread = math::sqrt(scaled);
  return weights;
}

// ---------------------------------------------------------------------------------------------------
// Status, counters, results.

// Bits of UkfStatus. kVarianceClamped and kStateClamped are information; every other bit is a fault
// or a rejected measurement.
enum class UkfFlag : std::uint32_t {
  kCholeskyRepaired = 1u << 0,     // P factorised only after symmetrise + jitter
  kCholeskyFailed = 1u << 1,       // P not factorisable even after the repair
  kCovarianceReset = 1u << 2,      // P reset to its initial value after kCholeskyFailed
  kResetSuppressed = 1u << 3,      // a reset was due but rate-limited: the step was skipped
  kNonFiniteResult = 1u << 4,      // the step produced NaN/Inf: previous x and P restored
  kNonFiniteInput = 1u << 5,       // z, R or a measurement-model output not finite: update skipped
  kBadlyConditioned = 1u << 6,     // some S(i,i) < R(i,i) (PX4 check): update rejected
  kInnovationNotPd = 1u << 7,      // S = Pzz + R not positive definite: update rejected
  kGateRejected = 1u << 8,         // NIS above the gate threshold: update rejected
  kSustainedRejection = 1u << 9,   // consecutive gate rejections reached Config::sustained_rejections
  kVarianceClamped = 1u << 10,     // a diagonal of P clamped to [variance_min, variance_max]
  kStateClamped = 1u << 11,        // a state clamped to [state_min, state_max]
  kInvalidHoldRequest = 1u << 12,  // hold_state with a bad index or bound: nothing done
};

class UkfStatus {
 public:
  constexpr void set(UkfFlag flag) { bits_ |= static_cast<std::uint32_t>(flag); }
  constexpr void merge(UkfStatus other) { bits_ |= other.bits_; }
  constexpr bool has(UkfFlag flag) const { return (bits_ & static_cast<std::uint32_t>(flag)) != 0u; }
  constexpr bool any() const { return bits_ != 0u; }
  constexpr std::uint32_t bits() const { return bits_; }

 private:
  std::uint32_t bits_ = 0u;
};

// Diagnostic counters saturate instead of wrapping; `steps` wraps (only differences of it are used).
struct UkfCounters {
  std::uint32_t steps = 0;  // predict calls: the clock of the reset rate limit
  std::uint32_t updates_applied = 0;
  std::uint32_t gate_rejections = 0;
  std::uint32_t consecutive_rejections = 0;  // gate rejections since the last applied update
  std::uint32_t badly_conditioned = 0;       // kBadlyConditioned or kInnovationNotPd
  std::uint32_t cholesky_retries = 0;        // jittered factorisation attempts
  std::uint32_t cholesky_failures = 0;
  std::uint32_t covariance_resets = 0;
  std::uint32_t resets_suppressed = 0;
  std::uint32_t non_finite = 0;  // kNonFiniteResult or kNonFiniteInput
};

enum class Gate : std::uint8_t { kApply, kBypass };

template <typename Scalar>
struct UkfUpdateResult {
  bool applied = false;
  Scalar nis = std::numeric_limits<Scalar>::quiet_NaN();  // NaN when S could not be factorised
  UkfStatus status;
};

// ---------------------------------------------------------------------------------------------------

template <typename Scalar, int NX, int NZ>
class Ukf {
  static_assert(std::is_floating_point_v<Scalar>, "Ukf needs a floating-point Scalar");
  static_assert(NX >= 1 && NZ >= 1, "Ukf needs at least one state and one measurement");
  static_assert(NZ <= kChiSquareMaxDof, "extend kChiSquareTable for more measurement dimensions");

 public:
  using StateVector = Eigen::Matrix<Scalar, NX, 1>;
  using StateMatrix = Eigen::Matrix<Scalar, NX, NX>;
  using MeasurementVector = Eigen::Matrix<Scalar, NZ, 1>;
  using MeasurementMatrix = Eigen::Matrix<Scalar, NZ, NZ>;
  using CrossMatrix = Eigen::Matrix<Scalar, NX, NZ>;
  using MeasurementMask = Eigen::Matrix<bool, NZ, 1>;  // true: the row takes part in the update
  using StateMask = Eigen::Matrix<bool, NX, 1>;        // true: the state is held (hold_states)
  static constexpr std::size_t kNumSigmaPoints = 2u * static_cast<std::size_t>(NX) + 1u;

  struct Config {
    Scalar alpha = Scalar(1);
    Scalar beta = Scalar(2);
    Scalar kappa = Scalar(0);
    // Box constraint on the state, applied after every step (friction filter: [0.05, 1.5]).
    StateVector state_min = StateVector::Constant(-std::numeric_limits<Scalar>::max());
    StateVector state_max = StateVector::Constant(std::numeric_limits<Scalar>::max());
    // Clamp of diag(P) after every step. A floor keeps a long-unexcited state from collapsing
    // (docs/background.md 8.5); the ceiling scales row and column together, which keeps the
    // correlations instead of raising them as plain clipping would (row 3).
    StateVector variance_min = StateVector::Zero();
    StateVector variance_max = StateVector::Constant(std::numeric_limits<Scalar>::max());
    // First jitter, relative to max|diag(P)|; each further retry adds ten times more.
    Scalar jitter_relative = math::sqrt(std::numeric_limits<Scalar>::epsilon());
    std::uint8_t cholesky_retries = 1;
    // At most one covariance reset per this many predict calls (docs/background.md 8.5); at the
    // 10 ms filter step, 100 is one second. The first reset is always allowed.
    std::uint32_t reset_min_interval_steps = 100;
    // Gate::kApply rejects an update whose NIS exceeds nis_thresholds[k - 1], k = number of active
    // measurement rows (default: chi-square 99 %).
    std::array<Scalar, static_cast<std::size_t>(NZ)> nis_thresholds =
        kChiSquareThresholds<Scalar, NZ, ChiSquareLevel::k99>;
    // Consecutive gate rejections that raise kSustainedRejection: the model, not the measurement, is
    // then probably wrong (e.g. a step in mu), and the caller should inflate Q or reset the state.
    std::uint32_t sustained_rejections = 20;
  };

  // Default configuration, x = 0, P = P0 = I.
  Ukf() { configure_unchecked(Config{}); }

  // Rejects (returns false, keeps the old configuration) a config with invalid sigma-point parameters,
  // inverted boxes, negative variance floors, negative jitter or a non-positive gate threshold.
  [[nodiscard]] bool configure(const Config& config) {
    if (!config_valid(config)) {
      return false;
    }
    configure_unchecked(config);
    return true;
  }

  // Sets x = x0 (clamped to the box) and P = P0; P0 is also the value of every later reset. Rejects
  // non-finite input or a P0 that is not positive definite.
  [[nodiscard]] bool initialise(const StateVector& x0, const StateMatrix& P0) {
    if (!x0.allFinite() || !P0.allFinite()) {
      return false;
    }
    covariance_backup_ = P0;
    symmetrise(covariance_backup_);
    sigma_llt_.compute(covariance_backup_);
    if (!factor_is_usable(sigma_llt_)) {
      return false;
    }
    initial_covariance_ = covariance_backup_;
    covariance_ = covariance_backup_;
    state_ = x0;
    clamp_state();
    counters_.consecutive_rejections = 0u;
    nis_ = std::numeric_limits<Scalar>::quiet_NaN();
    innovation_.setZero();
    return true;
  }

  // Overwrites x (clamped to the box); rejects non-finite input.
  [[nodiscard]] bool set_state(const StateVector& x) {
    if (!x.allFinite()) {
      return false;
    }
    state_ = x;
    clamp_state();
    return true;
  }

  // Overwrites P without any check, for external covariance management and fault injection; the next
  // predict(f) or update factorises and so guards it (predict_random_walk does not factorise).
  void set_covariance(const StateMatrix& P) { covariance_ = P; }

  // Random-walk process model x_k = x_{k-1} + w: x unchanged, P += Q, no sigma points.
  UkfStatus predict_random_walk(const StateMatrix& Q) {
    begin_step();
    save_backup();
    covariance_ += Q;
    settle_estimate();
    return publish_status();
  }

  // Process model through sigma points: `f(const StateVector&)` returns the propagated state.
  template <typename ProcessModel>
  UkfStatus predict(ProcessModel&& f, const StateMatrix& Q) {
    begin_step();
    if (prepare_sigma_points()) {
      save_backup();
      for (std::size_t k = 0; k < kNumSigmaPoints; ++k) {
        propagated_[k] = StateVector(f(sigma_point(k)));
      }
      state_ = weighted_mean(propagated_);
      covariance_ = Q;
      for (std::size_t k = 0; k < kNumSigmaPoints; ++k) {
        state_deviation_ = propagated_[k] - state_;
        covariance_.noalias() += covariance_weight(k) * state_deviation_ * state_deviation_.transpose();
      }
      settle_estimate();
    }
    return publish_status();
  }

  // Measurement update: `h(const StateVector&)` returns the predicted measurement. Only the rows set
  // in `active` take part: it is exactly the update with the active rows of z, h and R (inactive rows
  // of z, R and h may hold anything, NaN included), gated with the threshold for that many degrees of
  // freedom. No active row: nothing is done. The NIS, the innovation (0 in inactive rows) and S (unit
  // block in inactive rows) are kept when the gate or the S checks reject the update; when the update
  // stops earlier (non-finite input, covariance not factorisable) the NIS is NaN and the innovation
  // and S are those of the previous update.
  //
  // A state with consider(i) set is a Schmidt "consider" parameter: its uncertainty enters S through h
  // like any other state's, but its gain row is zero, so the update moves neither its value nor its
  // variance, only its correlations with the states that are estimated (Schmidt-Kalman filter).
  template <typename MeasurementModel>
  UkfUpdateResult<Scalar> update(const MeasurementVector& z, MeasurementModel&& h, const MeasurementMatrix& R,
                                 Gate gate = Gate::kApply,
                                 const MeasurementMask& active = MeasurementMask::Constant(true),
                                 const StateMask& consider = StateMask::Constant(false)) {
    status_ = UkfStatus{};
    nis_ = std::numeric_limits<Scalar>::quiet_NaN();
    const bool applied = update_unpublished(z, h, R, gate, active, consider);
    UkfUpdateResult<Scalar> result;
    result.applied = applied;
    result.nis = nis_;
    result.status = publish_status();
    return result;
  }

  // Zero-innovation pseudo-observation of state i (PX4-Autopilot #24214; docs/background.md 8.1): if
  // P(i,i) > variance_bound, a scalar update of x(i) with an innovation of zero and the noise variance
  // r = b P(i,i) / (P(i,i) - b) that brings P(i,i) exactly to b. x is not changed; the rest of P is
  // updated consistently (a Kalman update with r > 0 keeps P positive definite), which clipping would
  // not. Config::variance_min(i) wins over a smaller bound. Returns whether P was changed.
  bool hold_state(Eigen::Index i, Scalar variance_bound) {
    if (i < 0 || i >= NX) {
      status_ = UkfStatus{};
      status_.set(UkfFlag::kInvalidHoldRequest);
      publish_status();
      return false;
    }
    StateMask hold = StateMask::Constant(false);
    hold(i) = true;
    return hold_states(hold, variance_bound);
  }

  // hold_state for every state i with hold(i) set, in index order (each pseudo-observation sees the
  // covariance the previous one left, as successive hold_state calls would), with one backup and one
  // settle for the set: the finite check, symmetrisation and clamps run once, not once per state. The
  // variance_min clamp is then applied after the set, not between its members.
  bool hold_states(const StateMask& hold, Scalar variance_bound) {
    status_ = UkfStatus{};
    const bool applied = hold_states_unpublished(hold, variance_bound);
    publish_status();
    return applied;
  }

  const StateVector& state() const { return state_; }
  const StateMatrix& covariance() const { return covariance_; }
  const StateMatrix& initial_covariance() const { return initial_covariance_; }
  Scalar nis() const { return nis_; }
  const MeasurementVector& innovation() const { return innovation_; }
  const MeasurementMatrix& innovation_covariance() const { return innovation_covariance_; }
  const UkfCounters& counters() const { return counters_; }
  UkfStatus status() const { return status_; }  // of the most recent predict, update or hold_state
  UkfStatus latched_status() const { return latched_status_; }  // OR of all since the last clear
  void clear_latched_status() { latched_status_ = UkfStatus{}; }
  const Config& config() const { return config_; }
  const SigmaWeights<Scalar>& weights() const { return weights_; }

 private:
  static bool config_valid(const Config& config) {
    return sigma_weights_valid(NX, config.alpha, config.beta, config.kappa) &&
           (config.state_min.array() <= config.state_max.array()).all() &&
           (config.variance_min.array() >= Scalar(0)).all() &&
           (config.variance_min.array() <= config.variance_max.array()).all() &&
           config.jitter_relative >= Scalar(0) && math::is_finite(config.jitter_relative) &&
           thresholds_positive(config.nis_thresholds);
  }

  static bool thresholds_positive(const std::array<Scalar, static_cast<std::size_t>(NZ)>& thresholds) {
    for (const Scalar threshold : thresholds) {
      if (!(threshold > Scalar(0))) {
        return false;
      }
    }
    return true;
  }

  void configure_unchecked(const Config& config) {
    config_ = config;
    weights_ = make_sigma_weights(NX, config.alpha, config.beta, config.kappa);
  }

  static void increment(std::uint32_t& counter) {
    if (counter < std::numeric_limits<std::uint32_t>::max()) {
      ++counter;
    }
  }

  void begin_step() {
    status_ = UkfStatus{};
    ++counters_.steps;
  }

  UkfStatus publish_status() {
    latched_status_.merge(status_);
    return status_;
  }

  void save_backup() {
    state_backup_ = state_;
    covariance_backup_ = covariance_;
  }

  // Factorises P (repairing or resetting it if needed) and derives the sigma offsets; false if the
  // step has to be skipped.
  bool prepare_sigma_points() {
    if (!factorise_covariance()) {
      return false;
    }
    sigma_offsets_ = sigma_llt_.matrixL();
    sigma_offsets_ *= weights_.spread;
    return true;
  }

  bool factorise_covariance() {
    MU_PROFILE_SCOPE(kCholesky);
    const CholeskyOutcome outcome =
        factorise_with_repair(covariance_, sigma_llt_, config_.jitter_relative, config_.cholesky_retries);
    counters_.cholesky_retries += outcome.retries;
    if (outcome.factorised) {
      if (outcome.retries > 0u) {
        status_.set(UkfFlag::kCholeskyRepaired);
      }
      return true;
    }
    status_.set(UkfFlag::kCholeskyFailed);
    increment(counters_.cholesky_failures);
    return reset_covariance_rate_limited();
  }

  bool reset_covariance_rate_limited() {
    const bool allowed =
        !reset_done_ || counters_.steps - last_reset_step_ >= config_.reset_min_interval_steps;
    if (!allowed) {
      status_.set(UkfFlag::kResetSuppressed);
      increment(counters_.resets_suppressed);
      return false;
    }
    reset_done_ = true;
    last_reset_step_ = counters_.steps;
    covariance_ = initial_covariance_;
    status_.set(UkfFlag::kCovarianceReset);
    increment(counters_.covariance_resets);
    sigma_llt_.compute(covariance_);  // P0 was checked positive definite by initialise()
    return true;
  }

  // Sigma point k into a member, so the callables get a plain StateVector and nothing is on the stack.
  const StateVector& sigma_point(std::size_t k) {
    const std::size_t n = static_cast<std::size_t>(NX);
    if (k == 0u) {
      sigma_point_ = state_;
    } else if (k <= n) {
      sigma_point_ = state_ + sigma_offsets_.col(static_cast<Eigen::Index>(k - 1u));
    } else {
      sigma_point_ = state_ - sigma_offsets_.col(static_cast<Eigen::Index>(k - 1u - n));
    }
    return sigma_point_;
  }

  Scalar covariance_weight(std::size_t k) const {
    return k == 0u ? weights_.covariance_centre : weights_.other;
  }

  template <typename Vector>
  Vector weighted_mean(const std::array<Vector, kNumSigmaPoints>& points) const {
    Vector others = Vector::Zero();
    for (std::size_t k = 1; k < kNumSigmaPoints; ++k) {
      others += points[k];
    }
    return weights_.mean_centre * points[0] + weights_.other * others;
  }

  template <typename MeasurementModel>
  bool update_unpublished(const MeasurementVector& z, MeasurementModel& h, const MeasurementMatrix& R,
                          Gate gate, const MeasurementMask& active, const StateMask& consider) {
    const Eigen::Index active_rows = active.count();
    if (active_rows == 0) {
      return false;
    }
    if (!active_rows_finite(z, active) || !active_block_finite(R, active)) {
      flag_non_finite_input();
      return false;
    }
    if (!prepare_sigma_points() || !predict_measurements(h, active)) {
      return false;
    }
    innovation_ = z - measurement_mean_;
    sample_innovation_covariance(R);
    remove_inactive_rows(active);
    if (!factorise_innovation_covariance(R, active)) {
      return false;
    }
    // In place into a member: the expression form trips GCC 12's -Wmaybe-uninitialized inside Eigen.
    whitened_innovation_ = innovation_;
    innovation_llt_.matrixL().solveInPlace(whitened_innovation_);
    nis_ = whitened_innovation_.squaredNorm();
    const Scalar threshold = config_.nis_thresholds[static_cast<std::size_t>(active_rows - 1)];
    if (gate == Gate::kApply && !(nis_ <= threshold)) {
      reject_by_gate();
      return false;
    }
    apply_gain(consider);
    if (!settle_estimate()) {
      return false;
    }
    increment(counters_.updates_applied);
    counters_.consecutive_rejections = 0u;
    return true;
  }

  static bool active_rows_finite(const MeasurementVector& v, const MeasurementMask& active) {
    for (Eigen::Index i = 0; i < NZ; ++i) {
      if (active(i) && !math::is_finite(v(i))) {
        return false;
      }
    }
    return true;
  }

  static bool active_block_finite(const MeasurementMatrix& m, const MeasurementMask& active) {
    for (Eigen::Index col = 0; col < NZ; ++col) {
      for (Eigen::Index row = 0; row < NZ; ++row) {
        if (active(row) && active(col) && !math::is_finite(m(row, col))) {
          return false;
        }
      }
    }
    return true;
  }

  template <typename MeasurementModel>
  bool predict_measurements(MeasurementModel& h, const MeasurementMask& active) {
    MU_PROFILE_SCOPE(kSigmaPoints);
    for (std::size_t k = 0; k < kNumSigmaPoints; ++k) {
      predicted_measurements_[k] = MeasurementVector(h(sigma_point(k)));
      if (!active_rows_finite(predicted_measurements_[k], active)) {
        flag_non_finite_input();
        return false;
      }
    }
    measurement_mean_ = weighted_mean(predicted_measurements_);
    return true;
  }

  // S = Pzz + R and Pxz. The centre point has no state offset, and the offsets of points i and i + n
  // are +/- the same column, so Pxz = Wi sum_i offset_i (Z_i - Z_{i+n})^T with no cancellation.
  void sample_innovation_covariance(const MeasurementMatrix& R) {
    MU_PROFILE_SCOPE(kCovariances);
    const std::size_t n = static_cast<std::size_t>(NX);
    innovation_covariance_ = R;
    cross_covariance_.setZero();
    // S is symmetric: only its lower triangle is accumulated (coefficient-wise, half the products),
    // then mirrored.
    for (std::size_t k = 0; k < kNumSigmaPoints; ++k) {
      measurement_deviation_ = predicted_measurements_[k] - measurement_mean_;
      innovation_covariance_.template triangularView<Eigen::Lower>() +=
          (covariance_weight(k) * measurement_deviation_).lazyProduct(measurement_deviation_.transpose());
    }
    mirror_lower(innovation_covariance_);
    for (std::size_t j = 0; j < n; ++j) {
      measurement_deviation_ = predicted_measurements_[1u + j] - predicted_measurements_[1u + n + j];
      cross_covariance_.noalias() += weights_.other * sigma_offsets_.col(static_cast<Eigen::Index>(j)) *
                                     measurement_deviation_.transpose();
    }
  }

  // An inactive row gets innovation 0, no cross-covariance and a unit, uncoupled S block: S^-1 is then
  // block diagonal, so its gain column is 0 and the active rows are updated exactly as on their own.
  void remove_inactive_rows(const MeasurementMask& active) {
    for (Eigen::Index i = 0; i < NZ; ++i) {
      if (!active(i)) {
        innovation_(i) = Scalar(0);
        cross_covariance_.col(i).setZero();
        innovation_covariance_.row(i).setZero();
        innovation_covariance_.col(i).setZero();
        innovation_covariance_(i, i) = Scalar(1);
      }
    }
  }

  // PX4 "badly conditioned" check first: S(i,i) < R(i,i) means a negative sampled variance.
  static bool well_conditioned(const MeasurementMatrix& S, const MeasurementMatrix& R,
                               const MeasurementMask& active) {
    for (Eigen::Index i = 0; i < NZ; ++i) {
      if (active(i) && !(S(i, i) >= R(i, i))) {
        return false;
      }
    }
    return true;
  }

  bool factorise_innovation_covariance(const MeasurementMatrix& R, const MeasurementMask& active) {
    MU_PROFILE_SCOPE(kCholesky);
    if (well_conditioned(innovation_covariance_, R, active)) {
      innovation_llt_.compute(innovation_covariance_);
      if (factor_is_usable(innovation_llt_)) {
        return true;
      }
      status_.set(UkfFlag::kInnovationNotPd);
    } else {
      status_.set(UkfFlag::kBadlyConditioned);
    }
    increment(counters_.badly_conditioned);
    return false;
  }

  void reject_by_gate() {
    status_.set(UkfFlag::kGateRejected);
    increment(counters_.gate_rejections);
    increment(counters_.consecutive_rejections);
    if (counters_.consecutive_rejections >= config_.sustained_rejections) {
      status_.set(UkfFlag::kSustainedRejection);
    }
  }

  // K = Pxz S^-1 by a solve (S is symmetric, so K^T = S^-1 Pxz^T); P -= K S K^T = K Pxz^T.
  // One column at a time: Eigen's matrix right-hand-side solve goes through its level-3 blocking,
  // which references malloc and static cache sizes; the vector solve does not.
  //
  // With consider states c (zero gain rows) and estimated states a, the exact covariance of the
  // suboptimal gain is P_aa -= K_a Pxz_a^T, P_ac -= K_a Pxz_c^T (and its transpose), P_cc unchanged.
  void apply_gain(const StateMask& consider) {
    MU_PROFILE_SCOPE(kGain);
    for (Eigen::Index j = 0; j < NX; ++j) {
      if (consider(j)) {
        gain_transposed_.col(j).setZero();
        continue;
      }
      gain_column_ = cross_covariance_.row(j).transpose();
      innovation_llt_.solveInPlace(gain_column_);
      gain_transposed_.col(j) = gain_column_;
    }
    save_backup();
    state_.noalias() += gain_transposed_.transpose() * innovation_;
    // M is symmetric where both terms exist (K_i Pxz_j^T = Pxz_i S^-1 Pxz_j^T), so the lower triangle
    // is formed, one 1 x NZ dot product per entry from whichever side has an estimated row, and mirrored.
    for (Eigen::Index j = 0; j < NX; ++j) {
      for (Eigen::Index i = j; i < NX; ++i) {
        if (!consider(i)) {
          covariance_(i, j) -= gain_transposed_.col(i).dot(cross_covariance_.row(j).transpose());
        } else if (!consider(j)) {
          covariance_(i, j) -= gain_transposed_.col(j).dot(cross_covariance_.row(i).transpose());
        }
      }
    }
    mirror_lower(covariance_);
  }

  bool hold_states_unpublished(const StateMask& hold, Scalar variance_bound) {
    if (!(variance_bound > Scalar(0)) || !math::is_finite(variance_bound)) {
      status_.set(UkfFlag::kInvalidHoldRequest);
      return false;
    }
    bool changed = false;
    for (Eigen::Index i = 0; i < NX; ++i) {
      const Scalar variance = covariance_(i, i);
      if (!hold(i) || !(variance > variance_bound) || !math::is_finite(variance)) {
        continue;
      }
      if (!changed) {
        save_backup();
        changed = true;
      }
      held_column_ = covariance_.col(i);
      // 1 / (P(i,i) + r) with r = b P(i,i) / (P(i,i) - b), written without forming r.
      const Scalar inverse_innovation_variance = (variance - variance_bound) / (variance * variance);
      covariance_.noalias() -= inverse_innovation_variance * held_column_ * held_column_.transpose();
    }
    return changed && settle_estimate();
  }

  void flag_non_finite_input() {
    status_.set(UkfFlag::kNonFiniteInput);
    increment(counters_.non_finite);
  }

  // After every step: finite check (restoring the backup), symmetrise, variance clamp, state box.
  bool settle_estimate() {
    if (!state_.allFinite() || !covariance_.allFinite()) {
      state_ = state_backup_;
      covariance_ = covariance_backup_;
      status_.set(UkfFlag::kNonFiniteResult);
      increment(counters_.non_finite);
      return false;
    }
    symmetrise(covariance_);
    clamp_variances();
    clamp_state();
    return true;
  }

  void clamp_variances() {
    for (Eigen::Index i = 0; i < NX; ++i) {
      const Scalar variance = covariance_(i, i);
      if (variance < config_.variance_min(i)) {
        covariance_(i, i) = config_.variance_min(i);  // adds a PSD term: stays positive definite
        status_.set(UkfFlag::kVarianceClamped);
      } else if (variance > config_.variance_max(i)) {
        // D P D with D = diag(1, .., s, .., 1): keeps the correlations and definiteness.
        const Scalar scale = math::sqrt(config_.variance_max(i) / variance);
        covariance_.row(i) *= scale;
        covariance_.col(i) *= scale;
        covariance_(i, i) = config_.variance_max(i);
        status_.set(UkfFlag::kVarianceClamped);
      }
    }
  }

  void clamp_state() {
    for (Eigen::Index i = 0; i < NX; ++i) {
      const Scalar clamped = math::clamp(state_(i), config_.state_min(i), config_.state_max(i));
      if (clamped != state_(i)) {
        state_(i) = clamped;
        status_.set(UkfFlag::kStateClamped);
      }
    }
  }

  Config config_;
  SigmaWeights<Scalar> weights_;

  StateVector state_ = StateVector::Zero();
  StateMatrix covariance_ = StateMatrix::Identity();
  StateMatrix initial_covariance_ = StateMatrix::Identity();
  StateVector state_backup_ = StateVector::Zero();
  StateMatrix covariance_backup_ = StateMatrix::Identity();

  // Work space of one step, kept as members so that the stack stays small.
  Eigen::LLT<StateMatrix> sigma_llt_;
  StateMatrix sigma_offsets_ = StateMatrix::Zero();  // spread * chol(P): column j = offset of point j
  StateVector sigma_point_ = StateVector::Zero();
  StateVector state_deviation_ = StateVector::Zero();
  StateVector held_column_ = StateVector::Zero();
  std::array<StateVector, kNumSigmaPoints> propagated_{};
  std::array<MeasurementVector, kNumSigmaPoints> predicted_measurements_{};
  MeasurementVector measurement_mean_ = MeasurementVector::Zero();
  MeasurementVector measurement_deviation_ = MeasurementVector::Zero();
  CrossMatrix cross_covariance_ = CrossMatrix::Zero();
  Eigen::Matrix<Scalar, NZ, NX> gain_transposed_ = Eigen::Matrix<Scalar, NZ, NX>::Zero();
  MeasurementVector gain_column_ = MeasurementVector::Zero();
  Eigen::LLT<MeasurementMatrix> innovation_llt_;

  MeasurementVector innovation_ = MeasurementVector::Zero();
  MeasurementVector whitened_innovation_ = MeasurementVector::Zero();
  MeasurementMatrix innovation_covariance_ = MeasurementMatrix::Identity();
  Scalar nis_ = std::numeric_limits<Scalar>::quiet_NaN();

  UkfCounters counters_;
  UkfStatus status_;
  UkfStatus latched_status_;
  bool reset_done_ = false;
  std::uint32_t last_reset_step_ = 0u;
};

}  // namespace mu::est
