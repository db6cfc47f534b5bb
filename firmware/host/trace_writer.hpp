#pragma once
// mu_ecu --trace: one CSV row per estimator step with the signals between the CAN inputs and the
// published estimate (pre-estimated velocities, slips, loads, the friction filter's states and standard
// deviations, the innovation statistics). A calibration or test engineer lines it up with the plant's
// truth (host_sim's *_truth.csv, same time base) to find which input or model term is wrong.

#include <cstdint>
#include <cstdio>

#include "estimator/mu_estimator.hpp"

namespace mu::host {

class TraceWriter {
 public:
  // `file` stays owned by the caller. The writes return false once one failed; error() keeps the errno
  // of that first failure (the ECU's own work in between may overwrite errno).
  explicit TraceWriter(std::FILE* file) : file_(file) {}

  bool write_header();
  bool write_step(std::int64_t time_us, const est::MuEstimator<float>& estimator);
  int error() const { return error_; }

 private:
  bool noted(bool ok);

  std::FILE* file_;
  int error_ = 0;
};

}  // namespace mu::host
