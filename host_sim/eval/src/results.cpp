#include "eval/results.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

#include "mu_ecu_dbc.hpp"

namespace mu::eval {

namespace {

constexpr double kTargetConvergenceTime = 1.0;  // [s]
constexpr double kTargetRmse = 0.03;
constexpr double kTargetFalseValid = 0.02;
constexpr double kTargetCoverage = 0.85;

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) {
    return "nan";
  }
  char text[48];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string event_text(const EventTime& time) {
  switch (time.kind) {
    case EventTime::Kind::kNotApplicable:
      return "n/a";
    case EventTime::Kind::kNever:
      return "never";
    case EventTime::Kind::kTime:
      break;
  }
  return fixed(time.seconds, 3);
}

std::string event_list_text(const std::vector<EventTime>& times) {
  std::string text;
  for (const EventTime& time : times) {
    text += (text.empty() ? "" : ";") + event_text(time);
  }
  return text;
}

std::string count_text(std::size_t count) { return std::to_string(count); }

// Column names and how each row field is written; reading uses the same names.
struct Column {
  const char* name;
  std::string (*write)(const ResultRow&);
};

const std::array<Column, 29>& columns() {
  static const std::array<Column, 29> kColumns = {{
      {"scenario", [](const ResultRow& r) { return r.scenario; }},
      {"road_mode", [](const ResultRow& r) { return r.road_mode; }},
      {"estimator", [](const ResultRow& r) { return r.estimator; }},
      {"truth_reference", [](const ResultRow& r) { return r.truth_reference; }},
      {"duration_s", [](const ResultRow& r) { return fixed(r.duration, 3); }},
      {"frames_0x300", [](const ResultRow& r) { return count_text(r.frames_road_friction); }},
      {"frames_0x301", [](const ResultRow& r) { return count_text(r.frames_wheel_mu_long); }},
      {"frames_0x302", [](const ResultRow& r) { return count_text(r.frames_wheel_mu_lat); }},
      {"frames_0x303", [](const ResultRow& r) { return count_text(r.frames_optimal); }},
      {"frames_0x310", [](const ResultRow& r) { return count_text(r.frames_diagnostics); }},
      {"frames_other", [](const ResultRow& r) { return count_text(r.frames_other); }},
      {"e2e_errors", [](const ResultRow& r) { return count_text(r.e2e_errors); }},
      {"malformed_lines", [](const ResultRow& r) { return count_text(r.malformed_lines); }},
      {"faults", [](const ResultRow& r) { return count_text(r.faults); }},
      {"availability", [](const ResultRow& r) { return fixed(r.availability, 4); }},
      {"rmse", [](const ResultRow& r) { return fixed(r.rmse, 4); }},
      {"bias", [](const ResultRow& r) { return fixed(r.bias, 4); }},
      {"max_error", [](const ResultRow& r) { return fixed(r.max_error, 4); }},
      {"coverage", [](const ResultRow& r) { return fixed(r.coverage, 4); }},
      {"false_valid", [](const ResultRow& r) { return fixed(r.false_valid, 4); }},
      {"wheel_rmse_x", [](const ResultRow& r) { return fixed(r.wheel_rmse_x, 4); }},
      {"wheel_rmse_y", [](const ResultRow& r) { return fixed(r.wheel_rmse_y, 4); }},
      {"excitation_start_s", [](const ResultRow& r) { return event_text(r.excitation_start); }},
      {"t05_excitation_s", [](const ResultRow& r) { return event_text(r.fine_after_excitation); }},
      {"t10_excitation_s", [](const ResultRow& r) { return event_text(r.coarse_after_excitation); }},
      {"mu_steps", [](const ResultRow& r) { return count_text(r.fine_after_steps.size()); }},
      {"t05_steps_s", [](const ResultRow& r) { return event_list_text(r.fine_after_steps); }},
      {"t10_steps_s", [](const ResultRow& r) { return event_list_text(r.coarse_after_steps); }},
      {"targets",
       [](const ResultRow& r) {
         const std::vector<std::string> misses = target_misses(r);
         std::string text;
         for (const std::string& miss : misses) {
           text += (text.empty() ? "" : "; ") + miss;
         }
         return misses.empty() ? std::string("met") : text;
       }},
  }};
  return kColumns;
}

// Reads one results-CSV row, naming the cell that does not parse.
class RowParser {
 public:
  RowParser(const CsvTable& table, std::size_t row) : table_(table), row_(row) {}

  std::string text(const char* name) const { return table_.cell(row_, table_.column(name)); }

  double number(const char* name) const {
    const std::optional<double> value = parse_number(text(name));
    if (!value) {
      fail(name);
    }
    return *value;
  }

  std::size_t count(const char* name) const {
    const double value = number(name);
    if (!(value >= 0.0) || value != std::floor(value)) {
      fail(name);
    }
    return static_cast<std::size_t>(value);
  }

  EventTime event(const std::string& cell, const char* name) const {
    if (cell == "n/a") {
      return {};
    }
    if (cell == "never") {
      return {EventTime::Kind::kNever, 0.0};
    }
    const std::optional<double> value = parse_number(cell);
    if (!value) {
      fail(name);
    }
    return {EventTime::Kind::kTime, *value};
  }

  EventTime event(const char* name) const { return event(text(name), name); }

  std::vector<EventTime> events(const char* name) const {
    std::vector<EventTime> out;
    std::istringstream list(text(name));
    std::string item;
    while (std::getline(list, item, ';')) {
      out.push_back(event(item, name));
    }
    return out;
  }

 private:
  [[noreturn]] void fail(const char* name) const {
    throw EvalError(table_.source() + ":" + std::to_string(table_.line_of(row_)) + ": column '" + name +
                    "': '" + text(name) + "' cannot be read");
  }

  const CsvTable& table_;
  std::size_t row_;
};

std::size_t frames_of(const OutputLog& log, std::uint32_t id) {
  const auto found = log.frames_per_id.find(id);
  return found == log.frames_per_id.end() ? 0 : found->second;
}

std::string percent(double share) { return std::isnan(share) ? "–" : fixed(100.0 * share, 1); }
std::string value_or_dash(double value, int decimals) {
  return std::isnan(value) ? "–" : fixed(value, decimals);
}

std::string markdown_event(const EventTime& time) {
  switch (time.kind) {
    case EventTime::Kind::kNotApplicable:
      return "–";
    case EventTime::Kind::kNever:
      return "never";
    case EventTime::Kind::kTime:
      break;
  }
  return fixed(time.seconds, 2);
}

}  // namespace

EventTime worst(const std::vector<EventTime>& times) {
  EventTime result;
  for (const EventTime& time : times) {
    if (time.kind == EventTime::Kind::kNever) {
      return time;
    }
    if (time.kind == EventTime::Kind::kTime &&
        (result.kind != EventTime::Kind::kTime || time.seconds > result.seconds)) {
      result = time;
    }
  }
  return result;
}

ResultRow make_row(const std::string& scenario, const std::string& road_mode, const std::string& estimator,
                   TruthReference reference, const ScenarioMetrics& metrics, const OutputLog& log,
                   double wheel_rmse_x, double wheel_rmse_y, std::size_t faults) {
  ResultRow row;
  row.scenario = scenario;
  row.road_mode = road_mode;
  row.estimator = estimator;
  row.truth_reference = truth_reference_name(reference);
  row.duration = metrics.scored_time;
  row.frames_road_friction = frames_of(log, can::MUE_RoadFriction::kFrameId);
  row.frames_wheel_mu_long = frames_of(log, can::MUE_WheelMuLong::kFrameId);
  row.frames_wheel_mu_lat = frames_of(log, can::MUE_WheelMuLat::kFrameId);
  row.frames_optimal = frames_of(log, can::MUE_OptimalUtilization::kFrameId);
  row.frames_diagnostics = frames_of(log, can::MUE_Diagnostics::kFrameId);
  std::size_t total = 0;
  for (const auto& entry : log.frames_per_id) {
    total += entry.second;
  }
  row.frames_other = total - row.frames_road_friction - row.frames_wheel_mu_long - row.frames_wheel_mu_lat -
                     row.frames_optimal - row.frames_diagnostics;
  row.e2e_errors = log.e2e_errors;
  row.malformed_lines = log.malformed_lines;
  row.faults = faults;
  row.availability = metrics.availability;
  row.rmse = metrics.rmse;
  row.bias = metrics.bias;
  row.max_error = metrics.max_error;
  row.coverage = metrics.coverage;
  row.false_valid = metrics.false_valid;
  row.wheel_rmse_x = wheel_rmse_x;
  row.wheel_rmse_y = wheel_rmse_y;
  if (metrics.events.excitation_start) {
    row.excitation_start = {EventTime::Kind::kTime, *metrics.events.excitation_start};
    row.fine_after_excitation = EventTime::from(metrics.after_excitation.fine);
    row.coarse_after_excitation = EventTime::from(metrics.after_excitation.coarse);
  }
  for (const TimeToBand& step : metrics.after_steps) {
    row.fine_after_steps.push_back(EventTime::from(step.fine));
    row.coarse_after_steps.push_back(EventTime::from(step.coarse));
  }
  return row;
}

std::vector<std::string> target_misses(const ResultRow& row) {
  std::vector<std::string> misses;
  const bool paper_scenario = row.scenario.rfind("paper_", 0) == 0;
  if (paper_scenario && row.road_mode == "consistent") {
    const EventTime& t = row.fine_after_excitation;
    if (t.kind != EventTime::Kind::kTime || t.seconds > kTargetConvergenceTime) {
      misses.push_back("t05 after excitation > 1.0 s");
    }
    if (!(row.rmse <= kTargetRmse)) {
      misses.push_back("RMSE > 0.03");
    }
  }
  if (row.false_valid > kTargetFalseValid) {
    misses.push_back("false Valid > 2 %");
  }
  if (row.coverage < kTargetCoverage) {
    misses.push_back("coverage < 85 %");
  }
  return misses;
}

std::string csv_header() {
  std::string text;
  for (const Column& column : columns()) {
    text += (text.empty() ? "" : ",") + std::string(column.name);
  }
  return text + "\n";
}

std::string to_csv(const ResultRow& row) {
  std::string text;
  bool first = true;
  for (const Column& column : columns()) {
    std::string cell = column.write(row);
    std::replace(cell.begin(), cell.end(), ',', ';');  // the format has no quoting
    text += (first ? "" : ",") + cell;
    first = false;
  }
  return text + "\n";
}

std::vector<ResultRow> read_results(const CsvTable& table) {
  for (const Column& column : columns()) {
    table.column(column.name);
  }
  std::vector<ResultRow> rows;
  for (std::size_t i = 0; i < table.rows(); ++i) {
    const RowParser p(table, i);
    ResultRow r;
    r.scenario = p.text("scenario");
    r.road_mode = p.text("road_mode");
    r.estimator = p.text("estimator");
    r.truth_reference = p.text("truth_reference");
    r.duration = p.number("duration_s");
    r.frames_road_friction = p.count("frames_0x300");
    r.frames_wheel_mu_long = p.count("frames_0x301");
    r.frames_wheel_mu_lat = p.count("frames_0x302");
    r.frames_optimal = p.count("frames_0x303");
    r.frames_diagnostics = p.count("frames_0x310");
    r.frames_other = p.count("frames_other");
    r.e2e_errors = p.count("e2e_errors");
    r.malformed_lines = p.count("malformed_lines");
    r.faults = p.count("faults");
    r.availability = p.number("availability");
    r.rmse = p.number("rmse");
    r.bias = p.number("bias");
    r.max_error = p.number("max_error");
    r.coverage = p.number("coverage");
    r.false_valid = p.number("false_valid");
    r.wheel_rmse_x = p.number("wheel_rmse_x");
    r.wheel_rmse_y = p.number("wheel_rmse_y");
    r.excitation_start = p.event("excitation_start_s");
    r.fine_after_excitation = p.event("t05_excitation_s");
    r.coarse_after_excitation = p.event("t10_excitation_s");
    r.fine_after_steps = p.events("t05_steps_s");
    r.coarse_after_steps = p.events("t10_steps_s");
    rows.push_back(std::move(r));
  }
  return rows;
}

void merge_row(std::vector<ResultRow>& rows, const ResultRow& row) {
  for (ResultRow& existing : rows) {
    if (existing.same_run(row)) {
      existing = row;
      return;
    }
  }
  rows.push_back(row);
}

void sort_rows(std::vector<ResultRow>& rows) {
  std::stable_sort(rows.begin(), rows.end(), [](const ResultRow& a, const ResultRow& b) {
    return std::tie(a.scenario, a.road_mode, a.estimator) < std::tie(b.scenario, b.road_mode, b.estimator);
  });
}

std::string markdown_table(const std::vector<ResultRow>& rows) {
  std::string text =
      "| scenario | road mode | estimator | Valid % | RMSE | bias | max err | coverage % | false Valid % | "
      "t±0.05 exc [s] | t±0.1 exc [s] | mu steps | t±0.05 steps [s] | t±0.1 steps [s] | E2E err | targets |\n"
      "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const ResultRow& r : rows) {
    const std::vector<std::string> misses = target_misses(r);
    std::string targets;
    for (const std::string& miss : misses) {
      targets += (targets.empty() ? "" : "; ") + miss;
    }
    text += "| " + r.scenario + " | " + r.road_mode + " | " + r.estimator + " | " + percent(r.availability) +
            " | " + value_or_dash(r.rmse, 3) + " | " + value_or_dash(r.bias, 3) + " | " +
            value_or_dash(r.max_error, 3) + " | " + percent(r.coverage) + " | " + percent(r.false_valid) +
            " | " + markdown_event(r.fine_after_excitation) + " | " +
            markdown_event(r.coarse_after_excitation) + " | " + std::to_string(r.fine_after_steps.size()) +
            " | " + markdown_event(worst(r.fine_after_steps)) + " | " +
            markdown_event(worst(r.coarse_after_steps)) + " | " + std::to_string(r.e2e_errors) + " | " +
            (misses.empty() ? "met" : "**" + targets + "**") + " |\n";
  }
  return text;
}

}  // namespace mu::eval
