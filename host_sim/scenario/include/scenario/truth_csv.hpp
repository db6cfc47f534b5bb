#pragma once
// Ground truth of a run as CSV, one row per 10 ms, for the evaluator and the tests.

#include <cstdint>
#include <string>

#include "hal/byte_stream.hpp"
#include "plant/truth.hpp"

namespace mu::sim {

// Row period of the truth CSV: the estimator's cycle.
inline constexpr std::int64_t kTruthPeriodUs = 10000;

// One header row "name [unit],...", then one row per call. Columns: time; per wheel (FL, FR, RL, RR)
// mu_peak, kappa, alpha, Fz, Fx, Fy and the circumferential wheel speed (omega R, what the ESC measures);
// then vx, vy, yaw rate, ax, ay (specific force), steering wheel angle, x, y.
class TruthCsvWriter {
 public:
  explicit TruthCsvWriter(hal::ByteSink& sink) : sink_(sink) {}

  bool write_header();
  bool write(const PlantTruth& truth);

  static std::string header();

 private:
  hal::ByteSink& sink_;
};

}  // namespace mu::sim
