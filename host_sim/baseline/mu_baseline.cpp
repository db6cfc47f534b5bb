// mu_baseline: replays an input log (candump -L, as mu_sim writes it) through the baseline estimator (the
// product's filter without the equal-ratio normalisation, host_sim/baseline) or, for a like-for-like
// reference, through the product's estimator, and writes the output frames (MUE_RoadFriction,
// MUE_WheelMuLong, MUE_WheelMuLat) as a candump log for mu_eval.
//
//   mu_baseline INPUT.log --out OUTPUT.log [--estimator baseline|normalised] [--calibration FILE.json]
//
// Exit codes: 0 done, 1 the run failed (a file could not be read or written), 2 bad command line.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "baseline/baseline_estimator.hpp"
#include "baseline/replay.hpp"
#include "estimator/mu_estimator.hpp"
#include "eval/progress.hpp"
#include "hal/calibration_json.hpp"
#include "hal/stdio_stream.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitUsage = 2;

constexpr const char* kUsage =
    "usage: mu_baseline INPUT.log --out OUTPUT.log [--estimator baseline|normalised] [--calibration "
    "FILE.json]\n";

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::string input;
  std::string output;
  std::string estimator = "baseline";
  std::string calibration;
};

Arguments parse_arguments(int argc, char** argv) {
  Arguments a;
  const std::vector<std::string> words(argv + 1, argv + argc);
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& word = words[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= words.size()) {
        throw UsageError(word + " needs a value");
      }
      return words[++i];
    };
    if (word == "--out") {
      a.output = value();
    } else if (word == "--estimator") {
      a.estimator = value();
      if (a.estimator != "baseline" && a.estimator != "normalised") {
        throw UsageError("--estimator: '" + a.estimator + "' is not baseline or normalised");
      }
    } else if (word == "--calibration") {
      a.calibration = value();
    } else if (word.rfind("--", 0) == 0) {
      throw UsageError("unknown option " + word);
    } else if (a.input.empty()) {
      a.input = word;
    } else {
      throw UsageError("more than one input log given");
    }
  }
  if (a.input.empty() || a.output.empty()) {
    throw UsageError("an input log and --out are required");
  }
  return a;
}

mu::est::Calibration<double> calibration_of(const Arguments& a) {
  mu::est::Calibration<double> calibration;
  if (a.calibration.empty()) {
    return calibration;
  }
  mu::hal::CalibrationLoadError error;
  if (!mu::hal::load_calibration(a.calibration, calibration, error)) {
    throw UsageError(error.message);
  }
  return calibration;
}

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_file(const std::string& path, const char* mode) {
  File file(std::fopen(path.c_str(), mode));
  if (!file) {
    throw UsageError("cannot open " + path + ": " + std::strerror(errno));
  }
  return file;
}

int run(const Arguments& a) {
  const mu::est::Calibration<double> calibration = calibration_of(a);
  const File input_file = open_file(a.input, "rb");
  const File output_file = open_file(a.output, "wb");
  mu::hal::StdioByteSource input(input_file.get());
  mu::hal::StdioByteSink output(output_file.get());

  mu::baseline::EstimatorStep step;
  std::unique_ptr<mu::baseline::BaselineEstimator<double>> baseline;
  std::unique_ptr<mu::est::MuEstimator<double>> normalised;
  if (a.estimator == "baseline") {
    baseline = std::make_unique<mu::baseline::BaselineEstimator<double>>(calibration);
    step =
        [&baseline](const mu::est::EstimatorInputs<double>& in) -> const mu::est::EstimatorOutput<double>& {
      return baseline->step(in);
    };
  } else {
    normalised = std::make_unique<mu::est::MuEstimator<double>>(calibration);
    step =
        [&normalised](const mu::est::EstimatorInputs<double>& in) -> const mu::est::EstimatorOutput<double>& {
      return normalised->step(in);
    };
  }

  mu::eval::ProgressReporter progress("mu_baseline", a.input);
  std::error_code size_error;
  const auto size = std::filesystem::file_size(a.input, size_error);
  mu::baseline::ReplayOptions options;
  options.source_name = a.input;
  options.warn = [](const std::string& message) {
    std::fprintf(stderr, "mu_baseline: warning: %s\n", message.c_str());
  };
  options.progress = [&](std::size_t bytes) {
    if (!size_error && size > 0) {
      progress.update(static_cast<double>(bytes) / static_cast<double>(size), "replaying");
    }
  };
  const mu::baseline::ReplaySummary summary = mu::baseline::replay(input, output, step, options);
  const bool flushed = output.flush();
  if (input.failed() || summary.write_failed || !flushed) {
    std::fprintf(stderr, "mu_baseline: reading %s or writing %s failed\n", a.input.c_str(), a.output.c_str());
    return kExitRunFailed;
  }
  std::fprintf(
      stderr,
      "mu_baseline: %s estimator: %zu input frames (%zu malformed lines, %zu E2E rejections), %zu steps "
      "(%zu Valid), %zu frames -> %s\n",
      a.estimator.c_str(), summary.input_frames, summary.malformed_lines, summary.e2e_rejections,
      summary.steps, summary.valid_steps, summary.output_frames, a.output.c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_arguments(argc, argv));
  } catch (const UsageError& error) {
    std::fprintf(stderr, "mu_baseline: %s\n%s", error.what(), kUsage);
    return kExitUsage;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "mu_baseline: the run failed: %s\n", error.what());
    return kExitRunFailed;
  }
}
