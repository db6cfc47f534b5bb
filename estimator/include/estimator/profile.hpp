#pragma once
// Execution-time probes of the estimator step, in the manner of PX4's perf counters: a scope marks a
// section, and a profiling build reports where the step's time goes (tyre model, sigma points, Cholesky,
// fusion, ...). In every other build the probes compile to nothing, so the product code carries no cost.
//
// Defining MU_ESTIMATOR_PROFILE makes each scope call mu::est::profile::enter/leave, which the profiling
// harness defines (the target's mu_fw_profile image: firmware/target/profile_probes.cpp). Sections nest;
// each one's time includes its children.

#include <cstdint>

namespace mu::est::profile {

enum class Section : std::uint8_t {
  kStep,            // MuEstimator::step, all of it
  kTyreModel,       // the normalised Magic Formula forces of the four wheels
  kFrictionUpdate,  // the UKF measurement update, all of it
  kCholesky,        // the factorisations of P and of S
  kSigmaPoints,     // sigma points and the measurement model through them
  kCovariances,     // S and Pxz from the sigma points
  kGain,            // the gain solve and the state/covariance correction
  kFusion,          // the comprehensive mu_peak from the per-wheel coefficients
  kCount,
};

inline const char* to_string(Section section) {
  switch (section) {
    case Section::kStep:
      return "step";
    case Section::kTyreModel:
      return "tyre_model";
    case Section::kFrictionUpdate:
      return "ukf_update";
    case Section::kCholesky:
      return "cholesky";
    case Section::kSigmaPoints:
      return "sigma_points";
    case Section::kCovariances:
      return "covariances";
    case Section::kGain:
      return "gain";
    case Section::kFusion:
      return "fusion";
    case Section::kCount:
      break;
  }
  return "?";
}

#if defined(MU_ESTIMATOR_PROFILE)
void enter(Section section);
void leave(Section section);

class Scope {
 public:
  explicit Scope(Section section) : section_(section) { enter(section_); }
  ~Scope() { leave(section_); }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  Section section_;
};

// NOLINTNEXTLINE(cppcoreguidelines-macro-usage): a scope needs a name the caller does not write
#define MU_PROFILE_SCOPE(section) \
  const ::mu::est::profile::Scope mu_profile_scope_(::mu::est::profile::Section::section)
#else
// NOLINTNEXTLINE(cppcoreguidelines-macro-usage): compiles to nothing outside profiling builds
#define MU_PROFILE_SCOPE(section) static_cast<void>(0)
#endif

}  // namespace mu::est::profile
