// mu_eval: scores ECU output logs against the simulator's ground truth and writes the results table and
// plots (metrics and their definitions: host_sim/eval/include/eval/metrics.hpp).
//
//   mu_eval --out-dir DIR [options] RUN [RUN ...]
//   RUN:    --truth TRUTH.csv --log OUTPUT.log [--faults FAULTS.csv] [--estimator NAME]
//           [--scenario NAME] [--road-mode NAME] [--log-time-offset SECONDS]
//
// Each --truth starts a run; the run options after it apply to that run. Scenario and road mode default to
// what mu_sim's file name says (<scenario>_<mode>_truth.csv; for a car other than the C-class the scenario
// part is <scenario>_<car>, so the rows carry the car), and <scenario>_<mode>_faults.csv next to
// the truth is used when --faults is not given. Writes DIR/results.csv and DIR/results.md (all rows of
// the CSV, so that several calls can build one table with --append) and DIR/plots/*.png, and prints the
// Markdown table. Exit codes: 0 done, 1 a run could not be scored (the others are still written), 2 bad
// command line.

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/csv_table.hpp"
#include "eval/fault_list.hpp"
#include "eval/metrics.hpp"
#include "eval/output_log.hpp"
#include "eval/plot.hpp"
#include "eval/progress.hpp"
#include "eval/results.hpp"
#include "eval/truth_series.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mu::eval;

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitUsage = 2;

constexpr const char* kUsage =
    "usage: mu_eval --out-dir DIR [--append] [--no-plots] [--truth-reference mean|high|low|FL]\n"
    "               [--excitation-threshold U] [--hold-time S]\n"
    "               --truth TRUTH.csv --log OUTPUT.log [--faults FAULTS.csv] [--estimator NAME]\n"
    "               [--scenario NAME] [--road-mode NAME] [--log-time-offset S]  [--truth ... more runs]\n";

// mu_sim's road-mode names (host_sim/scenario), the last part of its file stems.
constexpr const char* kRoadModes[] = {"consistent", "lmu_scaled", "kiencke"};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Run {
  std::string truth;
  std::string log;
  std::optional<std::string> faults;
  std::string estimator = "ecu";
  std::optional<std::string> scenario;
  std::optional<std::string> road_mode;
  double log_time_offset = 0.0;
};

struct Arguments {
  std::string out_dir;
  bool append = false;
  bool plots = true;
  TruthReference reference = TruthReference::kMean;
  EventOptions events;
  MetricOptions metrics;
  std::vector<Run> runs;
};

double parse_value(const std::string& option, const std::string& text) {
  const std::optional<double> value = parse_number(text);
  if (!value) {
    throw UsageError(option + ": '" + text + "' is not a number");
  }
  return *value;
}

Run& current_run(Arguments& arguments, const std::string& option) {
  if (arguments.runs.empty()) {
    throw UsageError(option + " belongs to a run: give --truth first");
  }
  return arguments.runs.back();
}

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
    if (word == "--out-dir") {
      a.out_dir = value();
    } else if (word == "--append") {
      a.append = true;
    } else if (word == "--no-plots") {
      a.plots = false;
    } else if (word == "--truth-reference") {
      const std::string& name = value();
      const std::optional<TruthReference> reference = truth_reference_from_name(name);
      if (!reference) {
        throw UsageError("--truth-reference: '" + name + "' is not one of mean, high, low, FL");
      }
      a.reference = *reference;
    } else if (word == "--excitation-threshold") {
      a.events.excitation_threshold = parse_value(word, value());
    } else if (word == "--hold-time") {
      a.metrics.hold_time = parse_value(word, value());
    } else if (word == "--truth") {
      a.runs.push_back(Run{});
      a.runs.back().truth = value();
    } else if (word == "--log") {
      current_run(a, word).log = value();
    } else if (word == "--faults") {
      current_run(a, word).faults = value();
    } else if (word == "--estimator") {
      current_run(a, word).estimator = value();
    } else if (word == "--scenario") {
      current_run(a, word).scenario = value();
    } else if (word == "--road-mode") {
      current_run(a, word).road_mode = value();
    } else if (word == "--log-time-offset") {
      current_run(a, word).log_time_offset = parse_value(word, value());
    } else {
      throw UsageError("unexpected argument '" + word + "'");
    }
  }
  if (a.out_dir.empty()) {
    throw UsageError("--out-dir is required");
  }
  if (a.runs.empty()) {
    throw UsageError("no run given (--truth FILE --log FILE)");
  }
  for (const Run& run : a.runs) {
    if (run.log.empty()) {
      throw UsageError("the run of " + run.truth + " has no --log");
    }
  }
  return a;
}

// "<scenario>_<mode>_truth.csv" -> scenario, mode; otherwise the file stem and "unknown".
void name_run(Run& run) {
  std::string stem = fs::path(run.truth).stem().string();
  const std::string suffix = "_truth";
  if (stem.size() > suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0) {
    stem.resize(stem.size() - suffix.size());
  }
  std::string scenario = stem;
  std::string mode = "unknown";
  for (const char* candidate : kRoadModes) {
    const std::string tail = std::string("_") + candidate;
    if (stem.size() > tail.size() && stem.compare(stem.size() - tail.size(), tail.size(), tail) == 0) {
      scenario = stem.substr(0, stem.size() - tail.size());
      mode = candidate;
    }
  }
  if (!run.scenario) {
    run.scenario = scenario;
  }
  if (!run.road_mode) {
    run.road_mode = mode;
  }
  if (!run.faults) {
    const fs::path guess = fs::path(run.truth).parent_path() / (stem + "_faults.csv");
    if (fs::exists(guess)) {
      run.faults = guess.string();
    }
  }
}

void warn(const std::string& message) { std::fprintf(stderr, "mu_eval: warning: %s\n", message.c_str()); }

void check_overlap(const TruthSeries& truth, const OutputLog& log, const Run& run) {
  if (log.road_friction.empty()) {
    warn(run.log + ": no accepted MUE_RoadFriction (0x300) frame");
    return;
  }
  const double first = log.road_friction.front().time;
  if (first > truth.time.back() || log.road_friction.back().time < truth.time.front()) {
    warn(run.log + ": output frames (" + std::to_string(first) + " s on) do not overlap the truth (" +
         std::to_string(truth.time.front()) + ".." + std::to_string(truth.time.back()) +
         " s): check --log-time-offset");
  }
}

OutputLog read_log(const Run& run, const std::string& label) {
  ProgressReporter progress("mu_eval", label);
  std::error_code error;
  const auto size = fs::file_size(run.log, error);
  OutputLogOptions options;
  options.time_offset = run.log_time_offset;
  options.warn = warn;
  options.progress = [&](std::size_t bytes) {
    if (!error && size > 0) {
      progress.update(static_cast<double>(bytes) / static_cast<double>(size), "reading the output log");
    }
  };
  return read_output_log_file(run.log, options);
}

void plot_run(const Arguments& a, const Run& run, const std::string& stem, const TruthSeries& truth,
              const std::vector<double>& reference, const std::vector<double>& utilisation,
              const OutputLog& log, const std::vector<InjectedFault>& faults) {
  PlotInput input;
  input.stem = stem;
  input.title = *run.scenario + " / " + *run.road_mode + " / " + run.estimator;
  input.reference_name = truth_reference_name(a.reference);
  input.truth = &truth;
  input.reference = &reference;
  input.utilisation = &utilisation;
  input.estimate = &log.road_friction;
  input.faults = &faults;
  const PlotFiles files = write_plot_files((fs::path(a.out_dir) / "plots").string(), input);
  switch (run_gnuplot(files.script)) {
    case GnuplotOutcome::kDrawn:
      std::fprintf(stderr, "mu_eval: %s: plot %s\n", stem.c_str(), files.image.c_str());
      break;
    case GnuplotOutcome::kNotInstalled:
      warn("gnuplot is not installed: " + files.script + " written, no plot drawn");
      break;
    case GnuplotOutcome::kFailed:
      warn("gnuplot failed on " + files.script + " (its messages: " + files.script + ".log)");
      break;
  }
}

ResultRow evaluate(const Arguments& a, Run run, std::size_t index) {
  name_run(run);
  const std::string stem = *run.scenario + "_" + *run.road_mode + "_" + run.estimator;
  const std::string label =
      "[" + std::to_string(index + 1) + "/" + std::to_string(a.runs.size()) + "] " + stem;
  std::fprintf(stderr, "mu_eval: %s: %s vs %s\n", label.c_str(), run.truth.c_str(), run.log.c_str());
  const TruthSeries truth = read_truth_file(run.truth, warn);
  const OutputLog log = read_log(run, label);
  check_overlap(truth, log, run);
  const std::vector<InjectedFault> faults =
      run.faults ? read_faults_file(*run.faults, warn) : std::vector<InjectedFault>{};
  const std::vector<double> reference = reference_mu(truth, a.reference);
  const std::vector<double> utilisation = max_utilisation(truth);
  const TruthEvents events =
      find_events(truth.time, reference,
                  max_utilisation(truth, a.events.min_slip_ratio, a.events.min_slip_angle), a.events);
  const ScenarioMetrics metrics =
      compute_metrics(truth.time, reference, events, log.road_friction, a.metrics);
  const double rmse_x = wheel_rmse(truth, log.road_friction, log.wheel_mu, false, a.metrics.max_sample_gap);
  const double rmse_y = wheel_rmse(truth, log.road_friction, log.wheel_mu, true, a.metrics.max_sample_gap);
  if (a.plots) {
    plot_run(a, run, stem, truth, reference, utilisation, log, faults);
  }
  return make_row(*run.scenario, *run.road_mode, run.estimator, a.reference, metrics, log, rmse_x, rmse_y,
                  faults.size());
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    throw EvalError(path.string() + ": cannot be written");
  }
}

int run(const Arguments& a) {
  std::error_code error;
  fs::create_directories(a.out_dir, error);
  if (error) {
    throw UsageError("cannot create " + a.out_dir + ": " + error.message());
  }
  const fs::path csv_path = fs::path(a.out_dir) / "results.csv";
  std::vector<ResultRow> rows;
  if (a.append && fs::exists(csv_path)) {
    rows = read_results(CsvTable::read_file(csv_path.string(), warn));
  }
  int exit_code = kExitOk;
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    try {
      merge_row(rows, evaluate(a, a.runs[i], i));
    } catch (const EvalError& failure) {
      std::fprintf(stderr, "mu_eval: error: %s (run skipped)\n", failure.what());
      exit_code = kExitRunFailed;
    }
  }
  sort_rows(rows);
  std::string csv = csv_header();
  for (const ResultRow& row : rows) {
    csv += to_csv(row);
  }
  write_text(csv_path, csv);
  const std::string table = markdown_table(rows);
  write_text(fs::path(a.out_dir) / "results.md", table);
  std::fputs(table.c_str(), stdout);
  std::fprintf(stderr, "mu_eval: %zu rows -> %s, %s\n", rows.size(), csv_path.c_str(),
               (fs::path(a.out_dir) / "results.md").c_str());
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_arguments(argc, argv));
  } catch (const UsageError& error) {
    std::fprintf(stderr, "mu_eval: %s\n%s", error.what(), kUsage);
    return kExitUsage;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "mu_eval: error: %s\n", error.what());
    return kExitRunFailed;
  }
}
