#pragma once
// The simulator's ground truth (host_sim/scenario truth_csv.hpp) as time series, and the scalar truth
// the vehicle-level estimate is scored against.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eval/csv_table.hpp"

namespace mu::eval {

inline constexpr std::size_t kWheels = 4;
inline constexpr std::array<const char*, kWheels> kWheelNames = {"FL", "FR", "RL", "RR"};

using WheelSeries = std::array<std::vector<double>, kWheels>;

struct TruthSeries {
  std::string source;
  std::vector<double> time;  // [s], strictly increasing
  WheelSeries mu;            // road peak coefficient under each wheel [-]
  WheelSeries kappa;         // slip ratio [-]
  WheelSeries alpha;         // slip angle [rad]
  WheelSeries fz;            // [N]
  WheelSeries fx;            // [N]
  WheelSeries fy;            // [N]

  std::size_t size() const { return time.size(); }
};

// Reads the columns by name: time, then per wheel W in FL FR RL RR mu_peak_W, kappa_W, alpha_W, Fz_W,
// Fx_W, Fy_W. Other columns are ignored. A missing column is an EvalError naming it and the file; a row
// with a non-numeric value or a time that does not increase is reported to `warn` and skipped.
TruthSeries read_truth(const CsvTable& table, const WarningSink& warn);
TruthSeries read_truth_file(const std::string& path, const WarningSink& warn);

// Which value of the four wheels is "the" true mu_peak of the road. Identical on uniform roads; they
// differ only on split-mu and while the axles cross a mu step.
enum class TruthReference {
  kMean,       // mean of the four wheels (default): what a load-weighted fusion of four correct wheels gives
  kHighSide,   // the largest wheel value: the road's potential
  kLowSide,    // the smallest wheel value: the conservative limit
  kFrontLeft,  // the wheel the paper plots
};

const char* truth_reference_name(TruthReference reference);
std::optional<TruthReference> truth_reference_from_name(std::string_view name);

std::vector<double> reference_mu(const TruthSeries& truth, TruthReference reference);

// Largest tyre utilisation of the four wheels, |(Fx, Fy)| / (mu Fz): 1 at the friction limit. Only wheels
// with |kappa| >= min_slip_ratio or |alpha| >= min_slip_angle count (0 when none does), so that the small
// forces at almost no slip (rolling resistance, drag) can be told apart from an excited tyre.
std::vector<double> max_utilisation(const TruthSeries& truth, double min_slip_ratio = 0.0,
                                    double min_slip_angle = 0.0);

// Linear interpolation of y(t) at `at`, held constant beyond the ends. Requires t increasing, non-empty.
double interpolate(const std::vector<double>& t, const std::vector<double>& y, double at);

}  // namespace mu::eval
