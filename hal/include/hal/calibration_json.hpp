#pragma once
// Host-side calibration file: loads est::Calibration<Scalar> from JSON and writes it back out.
// Host only (heap, exceptions inside nlohmann are fine here); the target keeps the compiled-in defaults.
//
// File format "mu_ecu-calibration-1": one JSON object
//   "format":     "mu_ecu-calibration-1" (required: a file without it, or of another version, is refused)
//   "vehicle":    VehicleParams, plus aero_drag_area and air_density
//   "motion":     MotionEstimatorParams
//   "tyre":       "set" ("pacejka2006" | "mf87"), "normaliser" ("mf_own_peak" | "adjacent_road_peak")
//   "roads":      "typical" (list of road names: "dry_asphalt", "dry_concrete", "dry_cobblestone",
//                 "wet_asphalt", "wet_cobblestone", "snow", "ice"), adjacent_road_margin, lateral_weight_ks
//   "fusion":     "mode" ("peak_area_at_slip_angle" | "slip_weighted" | "inverse_variance"),
//                 "wheel_combination" ("load_weighted" | "mean")
//   "filter", "excitation", "status", "limits": FilterTuning, ExcitationTuning, StatusTuning, InputLimits
//   "timing":     "nominal_dt"
// Field names are the struct member names. A physical value is {"value": <number>, "unit": "<unit>"};
// a unitless value is a plain number, a step count a plain non-negative integer, a switch true/false.
//
// A field or section that the file leaves out keeps its compiled-in default (Calibration<Scalar>{}), so a
// file may hold only the values that differ. Everything present is checked; the first problem is reported.
//
// Units: each field has one canonical unit (the struct's), which dump_calibration writes. On input that
// unit is accepted, and at most one natural alternative, converted on load:
//   m <- mm (/1000)              N <- kN (*1000)              N/rad <- N/deg (*180/pi)
//   m/s <- km/h (/3.6)           m/s^2 <- g (*9.80665)        s <- ms (/1000)
//   rad <- deg (*pi/180)         rad/s <- deg/s (*pi/180)     rad/s^2 <- deg/s^2 (*pi/180)
//   kg, kg m^2, m^2, kg/m^3, Hz, 1/s, 1/s^2: no alternative.
//
// Errors (CalibrationLoadError::field is the JSON path, "" for the whole file; message is
// "<file>: <field>: <reason>"): file not readable, a NUL byte (the parser would stop there and ignore
// the rest), JSON syntax (with nlohmann's line and column), a key given twice, missing or wrong "format",
// unknown field, wrong type, missing "value"/"unit" or a unit not accepted, value not finite (also after
// rounding to Scalar) or outside the field's range, unknown enum or road name, a road listed twice, and
// last est::validate() (its message, mapped to the field or section it concerns, and for a value outside
// its plausible range that value and the range). What a message echoes of the file is cut to its first
// and last 200 bytes, and control characters in it are written \u00XX.

#include <string>
#include <string_view>
#include <utility>

#include "estimator/calibration.hpp"
#include "hal/calibration_store.hpp"

namespace mu::hal {

inline constexpr const char* kCalibrationFormat = "mu_ecu-calibration-1";

struct CalibrationLoadError {
  std::string field;
  std::string message;
};

// Reads the file at `path` and parses it (see parse_calibration); a file that cannot be read is an error.
template <typename Scalar>
bool load_calibration(const std::string& path, est::Calibration<Scalar>& out, CalibrationLoadError& error);

// Starts from Calibration<Scalar>{} and overrides every field present in `json_text`. On success `out` is
// the result and true is returned; on failure `out` is left unchanged, `error` describes the first problem
// (naming `source_name` as the file) and false is returned.
template <typename Scalar>
bool parse_calibration(std::string_view json_text, const std::string& source_name,
                       est::Calibration<Scalar>& out, CalibrationLoadError& error);

// The complete file for `calibration`: every field, physical ones in their canonical unit, with a trailing
// newline. A float calibration is written with the shortest decimals that read back to the same floats.
template <typename Scalar>
std::string dump_calibration(const est::Calibration<Scalar>& calibration);

// A calibration file as the host ECU's calibration store; error() says why the last load failed.
class JsonCalibrationFile final : public CalibrationStore {
 public:
  explicit JsonCalibrationFile(std::string path) : path_(std::move(path)) {}
  bool load(est::Calibration<float>& out) override { return load_calibration<float>(path_, out, error_); }
  const CalibrationLoadError& error() const { return error_; }

 private:
  std::string path_;
  CalibrationLoadError error_;
};

}  // namespace mu::hal
