#pragma once
// Replays an input log (candump -L) through an estimator on the log's own clock and writes its output
// frames as a candump log: one estimator step every 10 ms from the first frame on, each step seeing the
// frames stamped up to its time, its frames stamped with that time (interface can0).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "estimator/mu_estimator.hpp"
#include "eval/csv_table.hpp"
#include "hal/byte_stream.hpp"

namespace mu::baseline {

inline constexpr std::int64_t kStepUs = 10000;

using EstimatorStep = std::function<const est::EstimatorOutput<double>&(const est::EstimatorInputs<double>&)>;

struct ReplayOptions {
  std::string source_name;                    // for messages
  eval::WarningSink warn;                     // malformed lines (with their number), backwards timestamps
  std::function<void(std::size_t)> progress;  // bytes read so far
};

struct ReplaySummary {
  std::size_t input_frames = 0;
  std::size_t malformed_lines = 0;
  std::size_t e2e_rejections = 0;
  std::size_t steps = 0;
  std::size_t valid_steps = 0;
  std::size_t output_frames = 0;
  bool write_failed = false;
};

ReplaySummary replay(hal::ByteSource& input, hal::ByteSink& output, const EstimatorStep& step,
                     const ReplayOptions& options);

}  // namespace mu::baseline
