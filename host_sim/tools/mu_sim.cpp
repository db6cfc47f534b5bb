// mu_sim: runs one scenario file through the truth plant, the sensors and the bus, and writes
//   DIR/<stem>.log        candump -L log of the ECU's input frames (interface can0)
//   DIR/<stem>_truth.csv  ground truth every 10 ms
//   DIR/<stem>_faults.csv every injected bus fault
// with <stem> = <scenario>_<mode> for the default car (c_class) and <scenario>_<car>_<mode> for the others:
// the car joins the scenario part, so tools that split a stem into scenario and mode (mu_eval) keep working
// and label the row with the car. The scenario's "vehicle" overrides apply on top of the car.
// Exit codes: 0 done, 1 the run failed (a file could not be written), 2 bad command line or scenario.

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hal/stdio_stream.hpp"
#include "plant/cars.hpp"
#include "scenario/run.hpp"
#include "scenario/scenario.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

constexpr const char* kUsage =
    "usage: mu_sim SCENARIO.json --road-mode consistent|lmu_scaled|kiencke --out-dir DIR "
    "[--car c_class|rwd_saloon|suv] [--seed N] [--no-faults]\n";

// A command-line or input problem: reported with the usage hint, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::string scenario_path;
  mu::sim::Car car = mu::sim::Car::kCClass;
  mu::sim::RoadMode road_mode = mu::sim::RoadMode::kConsistent;
  std::string out_dir;
  std::optional<std::uint64_t> seed;
  bool faults = true;
};

std::uint64_t parse_seed(const std::string& text) {
  if (text.empty() || text.size() > 20U || text.find_first_not_of("0123456789") != std::string::npos) {
    throw UsageError("--seed: \"" + text + "\" is not a non-negative decimal integer");
  }
  try {
    return std::stoull(text);
  } catch (const std::out_of_range&) {
    throw UsageError("--seed: \"" + text + "\" does not fit in 64 bits");
  }
}

mu::sim::RoadMode parse_road_mode(const std::string& text) {
  mu::sim::RoadMode mode{};
  if (!mu::sim::road_mode_from_name(text, mode)) {
    throw UsageError("--road-mode: \"" + text + "\" is not one of consistent, lmu_scaled, kiencke");
  }
  return mode;
}

mu::sim::Car parse_car(const std::string& text) {
  mu::sim::Car car{};
  if (!mu::sim::car_from_name(text, car)) {
    throw UsageError("--car: \"" + text + "\" is not one of c_class, rwd_saloon, suv");
  }
  return car;
}

// The scenario and, unless it is the default C-class, the car, then the road mode.
std::string output_stem(const mu::sim::Scenario& scenario, const Arguments& arguments) {
  std::string stem = scenario.name + "_";
  if (arguments.car != mu::sim::Car::kCClass) {
    stem += std::string(mu::sim::car_name(arguments.car)) + "_";
  }
  return stem + mu::sim::road_mode_name(arguments.road_mode);
}

Arguments parse_arguments(int argc, char** argv) {
  Arguments arguments;
  bool have_mode = false;
  const std::vector<std::string> words(argv + 1, argv + argc);
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& word = words[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1U >= words.size()) {
        throw UsageError(word + " needs a value");
      }
      return words[++i];
    };
    if (word == "--road-mode") {
      arguments.road_mode = parse_road_mode(value());
      have_mode = true;
    } else if (word == "--car") {
      arguments.car = parse_car(value());
    } else if (word == "--out-dir") {
      arguments.out_dir = value();
    } else if (word == "--seed") {
      arguments.seed = parse_seed(value());
    } else if (word == "--no-faults") {
      arguments.faults = false;
    } else if (word.rfind("--", 0) == 0) {
      throw UsageError("unknown option " + word);
    } else if (arguments.scenario_path.empty()) {
      arguments.scenario_path = word;
    } else {
      throw UsageError("more than one scenario file given (" + arguments.scenario_path + ", " + word + ")");
    }
  }
  if (arguments.scenario_path.empty()) {
    throw UsageError("no scenario file given");
  }
  if (!have_mode) {
    throw UsageError("--road-mode is required");
  }
  if (arguments.out_dir.empty()) {
    throw UsageError("--out-dir is required");
  }
  return arguments;
}

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_output(const std::filesystem::path& path) {
  File file(std::fopen(path.c_str(), "wb"));
  if (!file) {
    throw UsageError("cannot write " + path.string() + ": " + std::strerror(errno));
  }
  // Large buffers: the log of a 10-minute run is about 30 MB of short lines.
  std::setvbuf(file.get(), nullptr, _IOFBF, std::size_t{1} << 20U);
  return file;
}

// At most two progress lines per second of wall time, and none for runs that finish within a second.
class ProgressReporter {
 public:
  explicit ProgressReporter(std::string label)
      : label_(std::move(label)), started_(Clock::now()), last_(started_) {}

  void operator()(double simulated_s, double total_s) {
    const Clock::time_point now = Clock::now();
    if (now - started_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(500)) {
      return;
    }
    last_ = now;
    std::fprintf(stderr, "mu_sim: %s: %3.0f %% (%.1f of %.1f s simulated)\n", label_.c_str(),
                 100.0 * simulated_s / total_s, simulated_s, total_s);
  }

  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  Clock::time_point started_;
  Clock::time_point last_;
};

int run(const Arguments& arguments) {
  const mu::sim::Scenario scenario = mu::sim::parse_scenario_file(arguments.scenario_path);
  const std::filesystem::path out_dir(arguments.out_dir);
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) {
    throw UsageError("cannot create " + out_dir.string() + ": " + error.message());
  }
  const std::string stem = output_stem(scenario, arguments);
  const std::filesystem::path log_path = out_dir / (stem + ".log");
  const std::filesystem::path truth_path = out_dir / (stem + "_truth.csv");
  const std::filesystem::path faults_path = out_dir / (stem + "_faults.csv");
  const File log_file = open_output(log_path);
  const File truth_file = open_output(truth_path);
  const File faults_file = open_output(faults_path);
  mu::hal::StdioByteSink log_sink(log_file.get());
  mu::hal::StdioByteSink truth_sink(truth_file.get());
  mu::hal::StdioByteSink faults_sink(faults_file.get());

  ProgressReporter progress(stem);
  mu::sim::RunOptions options;
  options.car = arguments.car;
  options.road_mode = arguments.road_mode;
  options.seed = arguments.seed;
  options.faults = arguments.faults;
  options.progress = [&progress](double simulated_s, double total_s) { progress(simulated_s, total_s); };
  mu::sim::RunSummary summary;
  try {
    summary = mu::sim::run_scenario(scenario, options, {log_sink, truth_sink, faults_sink});
  } catch (const std::invalid_argument& rejected) {
    throw UsageError(scenario.file_name + ": rejected by the plant: " + rejected.what());
  }
  const bool flushed = log_sink.flush() && truth_sink.flush() && faults_sink.flush();
  if (summary.sink_failed || !flushed) {
    std::fprintf(stderr, "mu_sim: writing the outputs in %s failed\n", out_dir.c_str());
    return kExitRunFailed;
  }
  std::fprintf(
      stderr,
      "mu_sim: %s: %.1f s simulated in %.2f s; %zu frames -> %s, %zu truth rows -> %s, faults -> %s\n",
      stem.c_str(), scenario.duration_s, progress.elapsed_s(), summary.frames_logged, log_path.c_str(),
      summary.truth_rows, truth_path.c_str(), faults_path.c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_arguments(argc, argv));
  } catch (const UsageError& error) {
    std::fprintf(stderr, "mu_sim: %s\n%s", error.what(), kUsage);
    return kExitBadInput;
  } catch (const mu::sim::ScenarioError& error) {
    std::fprintf(stderr, "mu_sim: %s\n", error.what());
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "mu_sim: the run failed: %s\n", error.what());
    return kExitRunFailed;
  }
}
