#include "eval/truth_series.hpp"

#include <algorithm>
#include <cmath>

namespace mu::eval {

namespace {

struct WheelColumns {
  std::array<std::size_t, kWheels> mu, kappa, alpha, fz, fx, fy;
};

std::array<std::size_t, kWheels> wheel_columns(const CsvTable& table, const std::string& stem) {
  std::array<std::size_t, kWheels> columns{};
  for (std::size_t wheel = 0; wheel < kWheels; ++wheel) {
    columns[wheel] = table.column(stem + "_" + kWheelNames[wheel]);
  }
  return columns;
}

// Collects one row's values, or names the first cell that is not a number.
class RowReader {
 public:
  RowReader(const CsvTable& table, std::size_t row) : table_(table), row_(row) {}

  double get(std::size_t column) {
    const std::optional<double> value = table_.number(row_, column);
    if (!value || !std::isfinite(*value)) {
      if (!bad_column_) {
        bad_column_ = column;
      }
      return 0.0;
    }
    return *value;
  }

  std::optional<std::size_t> bad_column() const { return bad_column_; }

 private:
  const CsvTable& table_;
  std::size_t row_;
  std::optional<std::size_t> bad_column_;
};

void append_wheels(WheelSeries& series, RowReader& reader, const std::array<std::size_t, kWheels>& columns) {
  for (std::size_t wheel = 0; wheel < kWheels; ++wheel) {
    series[wheel].push_back(reader.get(columns[wheel]));
  }
}

void drop_last(TruthSeries& truth) {
  truth.time.pop_back();
  for (WheelSeries* series : {&truth.mu, &truth.kappa, &truth.alpha, &truth.fz, &truth.fx, &truth.fy}) {
    for (std::vector<double>& wheel : *series) {
      wheel.pop_back();
    }
  }
}

}  // namespace

TruthSeries read_truth(const CsvTable& table, const WarningSink& warn) {
  const std::size_t time_column = table.column("time");
  const WheelColumns columns{wheel_columns(table, "mu_peak"), wheel_columns(table, "kappa"),
                             wheel_columns(table, "alpha"),   wheel_columns(table, "Fz"),
                             wheel_columns(table, "Fx"),      wheel_columns(table, "Fy")};
  TruthSeries truth;
  truth.source = table.source();
  for (std::size_t row = 0; row < table.rows(); ++row) {
    RowReader reader(table, row);
    truth.time.push_back(reader.get(time_column));
    append_wheels(truth.mu, reader, columns.mu);
    append_wheels(truth.kappa, reader, columns.kappa);
    append_wheels(truth.alpha, reader, columns.alpha);
    append_wheels(truth.fz, reader, columns.fz);
    append_wheels(truth.fx, reader, columns.fx);
    append_wheels(truth.fy, reader, columns.fy);
    const std::string where = table.source() + ":" + std::to_string(table.line_of(row)) + ": ";
    if (reader.bad_column()) {
      const std::size_t bad = *reader.bad_column();
      if (warn) {
        warn(where + "column '" + table.names()[bad] + "': '" + table.cell(row, bad) +
             "' is not a finite number (row skipped)");
      }
      drop_last(truth);
    } else if (truth.time.size() > 1 && !(truth.time.back() > truth.time[truth.time.size() - 2])) {
      if (warn) {
        warn(where + "time does not increase (row skipped)");
      }
      drop_last(truth);
    }
  }
  if (truth.time.size() < 2) {
    throw EvalError(table.source() + ": fewer than two usable truth rows");
  }
  return truth;
}

TruthSeries read_truth_file(const std::string& path, const WarningSink& warn) {
  return read_truth(CsvTable::read_file(path, warn), warn);
}

const char* truth_reference_name(TruthReference reference) {
  switch (reference) {
    case TruthReference::kMean:
      return "mean";
    case TruthReference::kHighSide:
      return "high";
    case TruthReference::kLowSide:
      return "low";
    case TruthReference::kFrontLeft:
      return "FL";
  }
  return "?";
}

std::optional<TruthReference> truth_reference_from_name(std::string_view name) {
  for (const TruthReference reference : {TruthReference::kMean, TruthReference::kHighSide,
                                         TruthReference::kLowSide, TruthReference::kFrontLeft}) {
    if (name == truth_reference_name(reference)) {
      return reference;
    }
  }
  return std::nullopt;
}

std::vector<double> reference_mu(const TruthSeries& truth, TruthReference reference) {
  std::vector<double> out(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::array<double, kWheels> wheels = {truth.mu[0][i], truth.mu[1][i], truth.mu[2][i],
                                                truth.mu[3][i]};
    switch (reference) {
      case TruthReference::kMean:
        out[i] = (wheels[0] + wheels[1] + wheels[2] + wheels[3]) / 4.0;
        break;
      case TruthReference::kHighSide:
        out[i] = *std::max_element(wheels.begin(), wheels.end());
        break;
      case TruthReference::kLowSide:
        out[i] = *std::min_element(wheels.begin(), wheels.end());
        break;
      case TruthReference::kFrontLeft:
        out[i] = wheels[0];
        break;
    }
  }
  return out;
}

std::vector<double> max_utilisation(const TruthSeries& truth, double min_slip_ratio, double min_slip_angle) {
  std::vector<double> out(truth.size(), 0.0);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    for (std::size_t wheel = 0; wheel < kWheels; ++wheel) {
      const double capacity = truth.mu[wheel][i] * truth.fz[wheel][i];
      const bool slipping = std::abs(truth.kappa[wheel][i]) >= min_slip_ratio ||
                            std::abs(truth.alpha[wheel][i]) >= min_slip_angle;
      if (capacity > 0.0 && slipping) {
        out[i] = std::max(out[i], std::hypot(truth.fx[wheel][i], truth.fy[wheel][i]) / capacity);
      }
    }
  }
  return out;
}

double interpolate(const std::vector<double>& t, const std::vector<double>& y, double at) {
  if (at <= t.front()) {
    return y.front();
  }
  if (at >= t.back()) {
    return y.back();
  }
  const auto upper = std::upper_bound(t.begin(), t.end(), at);
  const std::size_t i = static_cast<std::size_t>(upper - t.begin());
  const double share = (at - t[i - 1]) / (t[i] - t[i - 1]);
  return y[i - 1] + share * (y[i] - y[i - 1]);
}

}  // namespace mu::eval
