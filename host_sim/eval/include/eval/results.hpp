#pragma once
// The results table: one row per (scenario, road mode, estimator), written as CSV (for tools, and so that
// later mu_eval calls can add rows) and as Markdown (for the README), with the targets checked.

#include <cstddef>
#include <string>
#include <vector>

#include "eval/csv_table.hpp"
#include "eval/metrics.hpp"
#include "eval/output_log.hpp"

namespace mu::eval {

// A time-to-band entry: not applicable (no such event), never reached, or a time.
struct EventTime {
  enum class Kind { kNotApplicable, kNever, kTime };
  Kind kind = Kind::kNotApplicable;
  double seconds = 0.0;

  static EventTime from(const std::optional<double>& value) {
    return value ? EventTime{Kind::kTime, *value} : EventTime{Kind::kNever, 0.0};
  }
};

// The worst of several: never beats any time, any time beats not applicable.
EventTime worst(const std::vector<EventTime>& times);

struct ResultRow {
  std::string scenario;
  std::string road_mode;
  std::string estimator;
  std::string truth_reference;
  double duration = 0.0;                 // scored truth span [s]
  std::size_t frames_road_friction = 0;  // 0x300
  std::size_t frames_wheel_mu_long = 0;  // 0x301
  std::size_t frames_wheel_mu_lat = 0;   // 0x302
  std::size_t frames_optimal = 0;        // 0x303
  std::size_t frames_diagnostics = 0;    // 0x310
  std::size_t frames_other = 0;
  std::size_t e2e_errors = 0;
  std::size_t malformed_lines = 0;
  std::size_t faults = 0;  // rows of the fault CSV; 0 when none was given
  double availability = 0.0;
  double rmse = 0.0;  // NaN = no Valid time
  double bias = 0.0;
  double max_error = 0.0;
  double coverage = 0.0;
  double false_valid = 0.0;
  double wheel_rmse_x = 0.0;
  double wheel_rmse_y = 0.0;
  EventTime excitation_start;
  EventTime fine_after_excitation;
  EventTime coarse_after_excitation;
  std::vector<EventTime> fine_after_steps;
  std::vector<EventTime> coarse_after_steps;

  bool same_run(const ResultRow& other) const {
    return scenario == other.scenario && road_mode == other.road_mode && estimator == other.estimator;
  }
};

ResultRow make_row(const std::string& scenario, const std::string& road_mode, const std::string& estimator,
                   TruthReference reference, const ScenarioMetrics& metrics, const OutputLog& log,
                   double wheel_rmse_x, double wheel_rmse_y, std::size_t faults);

// The targets (README results table): on road mode "consistent", for the paper's four scenarios
// (names starting with "paper_"), time to +-0.05 after excitation at most 1.0 s and RMSE at most 0.03; on
// every row, false-Valid share at most 2 % and bound coverage at least 85 %. A row that is never Valid has
// no coverage or false-Valid share to miss. Returns the misses, empty when every target is met.
std::vector<std::string> target_misses(const ResultRow& row);

std::string csv_header();
std::string to_csv(const ResultRow& row);
// Rows of a results CSV written by to_csv; EvalError on a missing column or an unreadable value.
std::vector<ResultRow> read_results(const CsvTable& table);

// Adds `row`, replacing an earlier row of the same run.
void merge_row(std::vector<ResultRow>& rows, const ResultRow& row);
void sort_rows(std::vector<ResultRow>& rows);

std::string markdown_table(const std::vector<ResultRow>& rows);

}  // namespace mu::eval
