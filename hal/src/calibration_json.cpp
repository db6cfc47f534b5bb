// Calibration file <-> est::Calibration. visit_calibration is the one schema: every field once, with its
// key, unit and range. The reader and the writer both walk it, so parse and dump cannot disagree.

#include "hal/calibration_json.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

namespace mu::hal {
namespace {

using Json = nlohmann::ordered_json;  // keeps the schema's order in the written file

// The loader must know every field. The sizes (LP64 layout) trip when Calibration gains or loses one:
// then add it to or remove it from visit_calibration, and update the size here.
static_assert(sizeof(est::Calibration<double>) == 720,
              "est::Calibration<double> changed: update visit_calibration in calibration_json.cpp");
static_assert(sizeof(est::Calibration<float>) == 360,
              "est::Calibration<float> changed: update visit_calibration in calibration_json.cpp");

// ---------------------------------------------------------------------------------------------- units

struct Unit {
  const char* name;         // the struct's unit: written by dump, always accepted
  const char* alternative;  // also accepted on input, or nullptr
  long double alternative_to_canonical;
};

constexpr long double kPi = 3.141592653589793238462643383279502884L;
constexpr long double kStandardGravity = 9.80665L;  // [m/s^2], 3rd CGPM (1901), ISO 80000-3
constexpr long double kPerDegree = kPi / 180.0L;

constexpr Unit kKilogram{"kg", nullptr, 0.0L};
constexpr Unit kKilogramSquareMetre{"kg m^2", nullptr, 0.0L};
constexpr Unit kMetre{"m", "mm", 1.0e-3L};
constexpr Unit kSquareMetre{"m^2", nullptr, 0.0L};
constexpr Unit kKilogramPerCubicMetre{"kg/m^3", nullptr, 0.0L};
constexpr Unit kNewton{"N", "kN", 1.0e3L};
constexpr Unit kMetrePerSecond{"m/s", "km/h", 1000.0L / 3600.0L};
constexpr Unit kMetrePerSecondSquared{"m/s^2", "g", kStandardGravity};
constexpr Unit kMetrePerSecondPerRootSecond{"m/s/sqrt(s)", nullptr, 0.0L};
constexpr Unit kMetrePerSecondSquaredPerRootSecond{"m/s^2/sqrt(s)", nullptr, 0.0L};
constexpr Unit kRadian{"rad", "deg", kPerDegree};
constexpr Unit kRadianPerSecond{"rad/s", "deg/s", kPerDegree};
constexpr Unit kRadianPerSecondSquared{"rad/s^2", "deg/s^2", kPerDegree};
constexpr Unit kSecond{"s", "ms", 1.0e-3L};
constexpr Unit kHertz{"Hz", nullptr, 0.0L};

// Factor from `written` to the canonical unit; false when `written` is not accepted for `unit`.
bool conversion_factor(const Unit& unit, const std::string& written, long double& factor) {
  if (written == unit.name) {
    factor = 1.0L;
    return true;
  }
  if (unit.alternative != nullptr && written == unit.alternative) {
    factor = unit.alternative_to_canonical;
    return true;
  }
  return false;
}

std::string accepted_units(const Unit& unit) {
  std::string text = "\"" + std::string(unit.name) + "\"";
  if (unit.alternative != nullptr) {
    text += " or \"" + std::string(unit.alternative) + "\"";
  }
  return text;
}

// --------------------------------------------------------------------------------------------- ranges

constexpr long double kInfinity = std::numeric_limits<long double>::infinity();

struct Range {
  long double low;
  bool low_included;
  long double high;
  bool high_included;

  bool contains(long double value) const {
    const bool above_low = low_included ? value >= low : value > low;
    const bool below_high = high_included ? value <= high : value < high;
    return above_low && below_high;
  }
};

constexpr Range kAnyFinite{-kInfinity, false, kInfinity, false};
constexpr Range kPositive{0.0L, false, kInfinity, false};
constexpr Range kNonNegative{0.0L, true, kInfinity, false};
constexpr Range kFraction{0.0L, true, 1.0L, true};
// The front-wheel speed conversion divides by cos(delta).
constexpr Range kBelowRightAngle{0.0L, false, kPi / 2.0L, false};

std::string number_text(long double value) {
  char text[48];
  std::snprintf(text, sizeof text, "%.10Lg", value);
  return text;
}

std::string range_text(const Range& range) {
  return (range.low_included ? "[" : "(") + number_text(range.low) + ", " + number_text(range.high) +
         (range.high_included ? "]" : ")");
}

// " <unit>" after a number, nothing for a unitless one.
std::string unit_suffix(const std::string& unit) { return unit.empty() ? std::string() : " " + unit; }

double json_number(double value) { return value; }

// The shortest decimal that reads back to the same float, so a float file or message shows 0.1, not
// 0.10000000149.
double json_number(float value) {
  char text[32];
  for (int digits = 1; digits <= std::numeric_limits<float>::max_digits10; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, static_cast<double>(value));
    const double candidate = std::strtod(text, nullptr);
    if (static_cast<float>(candidate) == value) {
      return candidate;
    }
  }
  return static_cast<double>(value);  // NaN: written as null, which the reader refuses
}

// --------------------------------------------------------------------------------------- enumerations

template <typename Enum>
struct Named {
  const char* name;
  Enum value;
};

constexpr std::array<Named<est::TyreSet>, 2> kTyreSets{{
    {"pacejka2006", est::TyreSet::kPacejka2006},
    {"mf87", est::TyreSet::kMf87},
}};
constexpr std::array<Named<est::Normaliser>, 2> kNormalisers{{
    {"mf_own_peak", est::Normaliser::kMfOwnPeak},
    {"adjacent_road_peak", est::Normaliser::kAdjacentRoadPeak},
}};
constexpr std::array<Named<est::FusionMode>, 4> kFusionModes{{
    {"information_weighted", est::FusionMode::kInformationWeighted},
    {"peak_area_at_slip_angle", est::FusionMode::kPeakAreaAtSlipAngle},
    {"slip_weighted", est::FusionMode::kSlipWeighted},
    {"inverse_variance", est::FusionMode::kInverseVariance},
}};
constexpr std::array<Named<est::WheelCombination>, 2> kWheelCombinations{{
    {"load_weighted", est::WheelCombination::kLoadWeighted},
    {"mean", est::WheelCombination::kMean},
}};
// In RoadId order, which is the order the typical road list is written in.
constexpr std::array<Named<est::RoadId>, 7> kRoads{{
    {"dry_asphalt", est::RoadId::kDryAsphalt},
    {"dry_concrete", est::RoadId::kDryConcrete},
    {"wet_asphalt", est::RoadId::kWetAsphalt},
    {"wet_cobblestone", est::RoadId::kWetCobblestone},
    {"snow", est::RoadId::kSnow},
    {"ice", est::RoadId::kIce},
    {"dry_cobblestone", est::RoadId::kDryCobblestone},
}};

template <typename Enum, std::size_t N>
const Named<Enum>* find_by_name(const std::array<Named<Enum>, N>& names, const std::string& name) {
  for (const Named<Enum>& entry : names) {
    if (name == entry.name) {
      return &entry;
    }
  }
  return nullptr;
}

template <typename Enum, std::size_t N>
const char* name_of(const std::array<Named<Enum>, N>& names, Enum value) {
  for (const Named<Enum>& entry : names) {
    if (entry.value == value) {
      return entry.name;
    }
  }
  return nullptr;
}

template <typename Enum, std::size_t N>
std::string name_list(const std::array<Named<Enum>, N>& names) {
  std::string text;
  for (const Named<Enum>& entry : names) {
    text += (text.empty() ? "\"" : ", \"") + std::string(entry.name) + "\"";
  }
  return text;
}

template <typename Scalar>
std::uint8_t road_bit(est::RoadId road) {
  return est::Calibration<Scalar>::road_bit(road);
}

// ----------------------------------------------------------------------------------------- the schema

// Every field of the file, in file order. Visitor is SectionReader (non-const Cal) or SectionWriter.
template <typename Visitor, typename Cal>
void visit_calibration(Visitor& root, Cal& c) {
  root.format_tag("format", kCalibrationFormat);
  root.section("vehicle", [&c](auto& s) {
    auto& v = c.vehicle;
    s.physical("mass", v.mass, kKilogram, kPositive);
    s.physical("yaw_inertia", v.yaw_inertia, kKilogramSquareMetre, kPositive);
    s.physical("cg_to_front_axle", v.cg_to_front_axle, kMetre, kPositive);
    s.physical("cg_to_rear_axle", v.cg_to_rear_axle, kMetre, kPositive);
    s.physical("track_front", v.track_front, kMetre, kPositive);
    s.physical("track_rear", v.track_rear, kMetre, kPositive);
    s.physical("cg_height", v.cg_height, kMetre, kPositive);
    s.physical("rolling_radius", v.rolling_radius, kMetre, kPositive);
    s.physical("wheel_inertia", v.wheel_inertia, kKilogramSquareMetre, kPositive);
    s.plain("steering_ratio", v.steering_ratio, kPositive);
    s.plain("rolling_resistance", v.rolling_resistance, kNonNegative);
    s.physical("min_wheel_load", v.min_wheel_load, kNewton, kPositive);
    s.flag("use_roll_stiffness_split", v.use_roll_stiffness_split);
    s.plain("roll_stiffness_front_share", v.roll_stiffness_front_share, kFraction);
    s.physical("slip_speed_floor", v.slip_speed_floor, kMetrePerSecond, kPositive);
    s.physical("low_speed_enter_below", v.low_speed_enter_below, kMetrePerSecond, kPositive);
    s.physical("low_speed_exit_above", v.low_speed_exit_above, kMetrePerSecond, kPositive);
    s.physical("aero_drag_area", c.aero_drag_area, kSquareMetre, kNonNegative);
    s.physical("air_density", c.air_density, kKilogramPerCubicMetre, kNonNegative);
  });
  root.section("motion", [&c](auto& s) {
    auto& m = c.motion;
    s.physical("dt_min", m.dt_min, kSecond, kPositive);
    s.physical("dt_max", m.dt_max, kSecond, kPositive);
    s.physical("accel_noise_density", m.accel_noise_density, kMetrePerSecondPerRootSecond, kPositive);
    s.physical("accel_offset_drift", m.accel_offset_drift, kMetrePerSecondSquaredPerRootSecond, kNonNegative);
    s.physical("reference_noise", m.reference_noise, kMetrePerSecond, kPositive);
    s.physical("initial_accel_offset_sd", m.initial_accel_offset_sd, kMetrePerSecondSquared, kPositive);
    s.physical("accel_offset_limit", m.accel_offset_limit, kMetrePerSecondSquared, kNonNegative);
    s.physical("max_correction_rate", m.max_correction_rate, kMetrePerSecondSquared, kPositive);
    s.physical("slip_bridge_rate", m.slip_bridge_rate, kMetrePerSecondSquared, kNonNegative);
    s.physical("accel_mode_threshold", m.accel_mode_threshold, kMetrePerSecondSquared, kNonNegative);
    s.physical("slip_band_abs", m.slip_band_abs, kMetrePerSecond, kNonNegative);
    s.plain("slip_band_rel", m.slip_band_rel, kNonNegative);
    s.physical("max_wheel_only_rate", m.max_wheel_only_rate, kMetrePerSecondSquared, kPositive);
    s.physical("max_front_steer_angle", m.max_front_steer_angle, kRadian, kBelowRightAngle);
    s.physical("dead_reckoning_max_time", m.dead_reckoning_max_time, kSecond, kNonNegative);
    s.physical("lateral_leak_time", m.lateral_leak_time, kSecond, kPositive);
    s.physical("ins_lat_velocity_sd", m.ins_lat_velocity_sd, kMetrePerSecond, kPositive);
  });
  root.section("tyre", [&c](auto& s) {
    s.choice("set", c.tyre, kTyreSets);
    s.physical("nominal_load", c.tyre_nominal_load, kNewton, kPositive);
    s.plain("slip_stiffness_scale", c.tyre_slip_stiffness_scale, kPositive);
    s.plain("cornering_stiffness_scale", c.tyre_cornering_stiffness_scale, kPositive);
    s.choice("normaliser", c.normaliser, kNormalisers);
  });
  root.section("roads", [&c](auto& s) {
    s.road_set("typical", c.typical_roads);
    s.plain("adjacent_road_margin", c.adjacent_road_margin, kNonNegative);
    s.plain("lateral_weight_ks", c.lateral_weight_ks, kPositive);
  });
  root.section("fusion", [&c](auto& s) {
    s.choice("mode", c.fusion, kFusionModes);
    s.choice("wheel_combination", c.wheel_combination, kWheelCombinations);
  });
  root.section("filter", [&c](auto& s) {
    auto& f = c.filter;
    s.plain("initial_mu", f.initial_mu, kPositive);
    s.plain("initial_variance", f.initial_variance, kPositive);
    s.plain("process_noise", f.process_noise, kPositive);
    s.plain("state_min", f.state_min, kPositive);
    s.plain("state_max", f.state_max, kPositive);
    s.plain("variance_min", f.variance_min, kPositive);
    s.plain("variance_max", f.variance_max, kPositive);
    s.plain("unexcited_variance_bound", f.unexcited_variance_bound, kPositive);
    s.plain("coefficient_deviation_sd", f.coefficient_deviation_sd, kPositive);
    s.plain("coefficient_deviation_noise", f.coefficient_deviation_noise, kPositive);
    s.physical("long_velocity_error_sd", f.long_velocity_error_sd, kMetrePerSecond, kPositive);
    s.physical("lat_velocity_error_sd", f.lat_velocity_error_sd, kMetrePerSecond, kPositive);
    s.physical("long_velocity_drift", f.long_velocity_drift, kMetrePerSecondPerRootSecond, kPositive);
    s.physical("lat_velocity_drift", f.lat_velocity_drift, kMetrePerSecondPerRootSecond, kPositive);
    s.physical("velocity_error_floor", f.velocity_error_floor, kMetrePerSecond, kPositive);
    s.plain("long_velocity_error_rel", f.long_velocity_error_rel, kNonNegative);
    s.plain("lat_velocity_error_rel", f.lat_velocity_error_rel, kNonNegative);
    s.physical("accel_noise", f.accel_noise, kMetrePerSecondSquared, kPositive);
    s.physical("yaw_accel_noise", f.yaw_accel_noise, kRadianPerSecondSquared, kPositive);
    s.physical("wheel_force_noise", f.wheel_force_noise, kNewton, kPositive);
    s.physical("yaw_accel_cutoff", f.yaw_accel_cutoff, kHertz, kPositive);
    s.physical("wheel_accel_cutoff", f.wheel_accel_cutoff, kHertz, kPositive);
    s.plain("ukf_alpha", f.ukf_alpha, kPositive);
    s.plain("ukf_beta", f.ukf_beta, kNonNegative);
    s.plain("ukf_kappa", f.ukf_kappa, kAnyFinite);
    s.count("reset_min_interval_steps", f.reset_min_interval_steps, 0u);
  });
  root.section("excitation", [&c](auto& s) {
    s.plain("min_utilisation", c.excitation.min_utilisation, kPositive);
    s.plain("min_slip_ratio", c.excitation.min_slip_ratio, kNonNegative);
    s.physical("min_slip_angle", c.excitation.min_slip_angle, kRadian, kNonNegative);
    s.physical("min_speed", c.excitation.min_speed, kMetrePerSecond, kPositive);
    s.plain("release_fraction", c.excitation.release_fraction, kPositive);
  });
  root.section("status", [&c](auto& s) {
    s.plain("valid_max_band_width", c.status.valid_max_band_width, kPositive);
    s.physical("min_informed_time", c.status.min_informed_time, kSecond, kNonNegative);
    s.count("fault_recovery_steps", c.status.fault_recovery_steps, 0u);
    s.plain("max_mean_nis", c.status.max_mean_nis, kPositive);
    s.physical("nis_window_time", c.status.nis_window_time, kSecond, kPositive);
  });
  root.section("limits", [&c](auto& s) {
    auto& l = c.limits;
    s.physical("max_abs_accel", l.max_abs_accel, kMetrePerSecondSquared, kPositive);
    s.physical("max_abs_yaw_rate", l.max_abs_yaw_rate, kRadianPerSecond, kPositive);
    s.physical("max_abs_steer", l.max_abs_steer, kRadian, kPositive);
    s.physical("max_wheel_speed", l.max_wheel_speed, kMetrePerSecond, kPositive);
    s.physical("max_accel_step", l.max_accel_step, kMetrePerSecondSquared, kPositive);
    s.physical("max_yaw_rate_step", l.max_yaw_rate_step, kRadianPerSecond, kPositive);
    s.physical("max_wheel_speed_step", l.max_wheel_speed_step, kMetrePerSecond, kPositive);
    // 0 would flag every input as frozen at the first step above frozen_min_speed.
    s.count("frozen_steps", l.frozen_steps, 1u);
    s.physical("frozen_min_speed", l.frozen_min_speed, kMetrePerSecond, kNonNegative);
  });
  root.section("timing", [&c](auto& s) { s.physical("nominal_dt", c.nominal_dt, kSecond, kPositive); });
}

// The file field (or section) that a validate() result concerns, and the unit in which a range check's
// value and range are shown ("" for a ratio or a unitless field).
struct ValidationSubject {
  const char* field;
  const char* unit;
};

ValidationSubject validation_subject(est::CalibrationError error) {
  switch (error) {
    case est::CalibrationError::kNone:
      return {"", ""};
    case est::CalibrationError::kVehicleMass:
      return {"vehicle.mass", kKilogram.name};
    case est::CalibrationError::kYawInertia:
      return {"vehicle.yaw_inertia", kKilogramSquareMetre.name};
    case est::CalibrationError::kWheelbase:
      return {"vehicle", kMetre.name};
    case est::CalibrationError::kTrackFront:
      return {"vehicle.track_front", kMetre.name};
    case est::CalibrationError::kTrackRear:
      return {"vehicle.track_rear", kMetre.name};
    case est::CalibrationError::kCgHeight:
      return {"vehicle.cg_height", kMetre.name};
    case est::CalibrationError::kRollingRadius:
      return {"vehicle.rolling_radius", kMetre.name};
    case est::CalibrationError::kWheelInertia:
      return {"vehicle.wheel_inertia", kKilogramSquareMetre.name};
    case est::CalibrationError::kSteeringRatio:
      return {"vehicle.steering_ratio", ""};
    case est::CalibrationError::kRollingResistance:
      return {"vehicle.rolling_resistance", ""};
    case est::CalibrationError::kDragArea:
      return {"vehicle.aero_drag_area", kSquareMetre.name};
    case est::CalibrationError::kAirDensity:
      return {"vehicle.air_density", kKilogramPerCubicMetre.name};
    case est::CalibrationError::kCgPosition:
    case est::CalibrationError::kTrackRatio:
    case est::CalibrationError::kWheelSize:
      return {"vehicle", ""};
    case est::CalibrationError::kLowSpeedMode:
      // The per-field ranges already require positive values; what is left is enter < exit.
      return {"vehicle.low_speed_enter_below", ""};
    case est::CalibrationError::kLoadTransfer:
      return {"vehicle", ""};
    case est::CalibrationError::kMotion:
      return {"motion", ""};
    case est::CalibrationError::kTypicalRoads:
      return {"roads.typical", ""};
    case est::CalibrationError::kFilterNoise:
    case est::CalibrationError::kFilterBounds:
    case est::CalibrationError::kSigmaPoints:
      return {"filter", ""};
    case est::CalibrationError::kInputLimits:
      return {"limits", ""};
    case est::CalibrationError::kExcitation:
      return {"excitation", ""};
    case est::CalibrationError::kStatus:
      return {"status", ""};
    case est::CalibrationError::kTimeStep:
    case est::CalibrationError::kTimeStepClamped:
      return {"timing.nominal_dt", kSecond.name};
    case est::CalibrationError::kTyreNominalLoad:
      return {"tyre.nominal_load", kNewton.name};
    case est::CalibrationError::kSlipStiffnessScale:
      return {"tyre.slip_stiffness_scale", ""};
    case est::CalibrationError::kCorneringStiffnessScale:
      return {"tyre.cornering_stiffness_scale", ""};
  }
  return {"", ""};
}

// ------------------------------------------------------------------------------------------- reading

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string element_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// The field and the reason of a message carry what the file said (keys, values, the JSON path, the
// parser's last token), so each is cut to its first and last kMaxEchoed / 2 bytes: an unclosed nesting a
// million deep would otherwise make a 3 MB path. The loader's own texts are all shorter than that. The
// cut falls between UTF-8 characters.
constexpr std::size_t kMaxEchoed = 400;

bool is_utf8_continuation(char byte) { return (static_cast<unsigned char>(byte) & 0xC0u) == 0x80u; }

std::string capped(const std::string& text) {
  if (text.size() <= kMaxEchoed) {
    return text;
  }
  std::size_t head = kMaxEchoed / 2;
  std::size_t tail = text.size() - kMaxEchoed / 2;
  while (head > 0u && is_utf8_continuation(text[head])) {
    --head;
  }
  while (tail < text.size() && is_utf8_continuation(text[tail])) {
    ++tail;
  }
  return text.substr(0, head) + " ... (" + std::to_string(tail - head) + " bytes left out) ... " +
         text.substr(tail);
}

// Control characters as \u00XX: a string may carry a NUL ("\u0000"), which would end the message for
// whatever reads it as a C string, and a newline or escape sequence would garble a log line.
std::string printable(const std::string& text) {
  std::string shown;
  for (const char c : text) {
    const unsigned byte = static_cast<unsigned char>(c);
    if (byte < 0x20u || byte == 0x7Fu) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", byte);
      shown += escaped;
    } else {
      shown += c;
    }
  }
  return shown;
}

std::string echoed(const std::string& text) { return printable(capped(text)); }

// Keeps the first problem only: later checks run on a state that is already known to be wrong.
class Diagnostics {
 public:
  explicit Diagnostics(const std::string& source) : source_(source) {}

  void fail(const std::string& field, const std::string& reason) {
    if (failed_) {
      return;
    }
    failed_ = true;
    error_.field = echoed(field);
    error_.message = source_ + ": " + (field.empty() ? std::string() : error_.field + ": ") + echoed(reason);
  }
  bool failed() const { return failed_; }
  const CalibrationLoadError& error() const { return error_; }

 private:
  const std::string& source_;
  bool failed_ = false;
  CalibrationLoadError error_;
};

const char* scalar_name(float) { return "float"; }
const char* scalar_name(double) { return "double"; }

template <typename Scalar>
class SectionReader {
 public:
  SectionReader(const Json& object, std::string path, Diagnostics& diagnostics)
      : object_(object), path_(std::move(path)), diagnostics_(diagnostics) {}

  void format_tag(const char* key, const char* expected) {
    known_.emplace_back(key);
    const auto found = object_.find(key);
    if (found == object_.end()) {
      fail(key, std::string("missing; a calibration file needs \"") + key + "\": \"" + expected + "\"");
    } else if (!found->is_string()) {
      wrong_type(key, "a string", *found);
    } else if (found->get_ref<const std::string&>() != expected) {
      fail(key, "\"" + found->get_ref<const std::string&>() + "\" is not supported; expected \"" + expected +
                    "\"");
    }
  }

  template <typename Body>
  void section(const char* key, const Body& body) {
    const Json* value = take(key);
    if (value == nullptr) {
      return;
    }
    if (!value->is_object()) {
      wrong_type(key, "an object", *value);
      return;
    }
    SectionReader nested(*value, child_path(path_, key), diagnostics_);
    body(nested);
    nested.reject_unknown_fields();
  }

  void physical(const char* key, Scalar& field, const Unit& unit, const Range& range) {
    const Json* value = take(key);
    if (value == nullptr) {
      return;
    }
    const std::string path = child_path(path_, key);
    if (!has_physical_shape(path, *value, unit)) {
      return;
    }
    const std::string& written_unit = value->at("unit").get_ref<const std::string&>();
    long double factor = 1.0L;
    if (!conversion_factor(unit, written_unit, factor)) {
      fail(path, "unit \"" + written_unit + "\" not accepted; expected " + accepted_units(unit));
      return;
    }
    const long double written = static_cast<long double>(value->at("value").get<double>());
    std::string shown = number_text(written) + " " + written_unit;
    if (written_unit != unit.name) {
      shown += " = " + number_text(written * factor) + " " + unit.name;
    }
    store(path, written * factor, shown, unit.name, range, field);
  }

  void plain(const char* key, Scalar& field, const Range& range) {
    const Json* value = take(key);
    if (value == nullptr) {
      return;
    }
    if (!value->is_number()) {
      wrong_type(key, "a number (this field has no unit)", *value);
      return;
    }
    const long double written = static_cast<long double>(value->get<double>());
    store(child_path(path_, key), written, number_text(written), std::string(), range, field);
  }

  void count(const char* key, std::uint32_t& field, std::uint32_t minimum) {
    const Json* value = take(key);
    if (value == nullptr) {
      return;
    }
    constexpr std::uint64_t kMaximum = std::numeric_limits<std::uint32_t>::max();
    const std::string allowed = "[" + std::to_string(minimum) + ", " + std::to_string(kMaximum) + "]";
    if (value->is_number_unsigned()) {
      const std::uint64_t number = value->get<std::uint64_t>();
      if (number < minimum || number > kMaximum) {
        fail(child_path(path_, key), "value " + std::to_string(number) + " is outside " + allowed);
      } else {
        field = static_cast<std::uint32_t>(number);
      }
    } else if (value->is_number_integer()) {
      fail(child_path(path_, key),
           "value " + std::to_string(value->get<std::int64_t>()) + " is outside " + allowed);
    } else {
      wrong_type(key, "a whole number", *value);
    }
  }

  void flag(const char* key, bool& field) {
    const Json* value = take(key);
    if (value == nullptr) {
      return;
    }
    if (!value->is_boolean()) {
      wrong_type(key, "true or false", *value);
      return;
    }
    field = value->get<bool>();
  }

  template <typename Enum, std::size_t N>
  void choice(const char* key, Enum& field, const std::array<Named<Enum>, N>& names) {
    const Json* value = take(key);
    if (value == nullptr) {
      return;
    }
    if (!value->is_string()) {
      wrong_type(key, "a string", *value);
      return;
    }
    const Named<Enum>* entry = find_by_name(names, value->get_ref<const std::string&>());
    if (entry == nullptr) {
      fail(child_path(path_, key), "unknown value \"" + value->get_ref<const std::string&>() +
                                       "\"; expected one of " + name_list(names));
      return;
    }
    field = entry->value;
  }

  void road_set(const char* key, std::uint8_t& bits) {
    const Json* value = take(key);
    if (value == nullptr) {
      return;
    }
    if (!value->is_array()) {
      wrong_type(key, "a list of road names", *value);
      return;
    }
    std::uint8_t set = 0u;
    for (std::size_t index = 0; index < value->size(); ++index) {
      const Json& element = (*value)[index];
      const std::string path = element_path(child_path(path_, key), index);
      if (!element.is_string()) {
        fail(path, std::string("expected a road name, got ") + element.type_name());
        return;
      }
      const Named<est::RoadId>* road = find_by_name(kRoads, element.get_ref<const std::string&>());
      if (road == nullptr) {
        fail(path, "unknown road \"" + element.get_ref<const std::string&>() + "\"; expected one of " +
                       name_list(kRoads));
        return;
      }
      const std::uint8_t bit = road_bit<Scalar>(road->value);
      if ((set & bit) != 0u) {
        fail(path, "road \"" + element.get_ref<const std::string&>() + "\" is listed twice");
        return;
      }
      set = static_cast<std::uint8_t>(set | bit);
    }
    bits = set;
  }

  void reject_unknown_fields() {
    for (const auto& member : object_.items()) {
      if (!is_known(member.key())) {
        fail(child_path(path_, member.key()), "unknown field");
        return;
      }
    }
  }

 private:
  // Marks `key` as part of the schema; nullptr when it is absent (the default stays) or a problem was
  // already found.
  const Json* take(const char* key) {
    known_.emplace_back(key);
    if (diagnostics_.failed()) {
      return nullptr;
    }
    const auto found = object_.find(key);
    return found == object_.end() ? nullptr : &*found;
  }

  bool is_known(const std::string& key) const {
    for (const std::string& known : known_) {
      if (key == known) {
        return true;
      }
    }
    return false;
  }

  // {"value": <number>, "unit": <string>} and nothing else.
  bool has_physical_shape(const std::string& path, const Json& value, const Unit& unit) {
    if (!value.is_object()) {
      fail(path, std::string("expected {\"value\": <number>, \"unit\": \"") + unit.name + "\"}, got " +
                     value.type_name());
      return false;
    }
    for (const auto& member : value.items()) {
      if (member.key() != "value" && member.key() != "unit") {
        fail(child_path(path, member.key()),
             "unknown field (a physical value has only \"value\" and \"unit\")");
        return false;
      }
    }
    const auto number = value.find("value");
    const auto written_unit = value.find("unit");
    if (number == value.end()) {
      fail(path, "missing \"value\"");
    } else if (!number->is_number()) {
      fail(path, std::string("\"value\" must be a number, got ") + number->type_name());
    } else if (written_unit == value.end()) {
      fail(path, "missing \"unit\" (expected " + accepted_units(unit) + ")");
    } else if (!written_unit->is_string()) {
      fail(path, std::string("\"unit\" must be a string, got ") + written_unit->type_name());
    } else {
      return true;
    }
    return false;
  }

  // `shown` is the value as the file wrote it; `unit` the canonical unit, "" for a unitless field.
  void store(const std::string& path, long double value, const std::string& shown, const std::string& unit,
             const Range& range, Scalar& field) {
    const Scalar rounded = static_cast<Scalar>(value);
    const long double stored = static_cast<long double>(rounded);
    // Only worth saying when rounding is what moved the value out of range (1e-50 is 0 in float).
    const std::string rounding = range.contains(value)
                                     ? " (" + number_text(stored) + " as " + scalar_name(rounded) + ")"
                                     : std::string();
    if (!std::isfinite(rounded)) {
      fail(path, "value " + shown + " is not finite as " + scalar_name(rounded));
    } else if (!range.contains(stored)) {
      fail(path, "value " + shown + rounding + " is outside " + range_text(range) + unit_suffix(unit));
    } else {
      field = rounded;
    }
  }

  void wrong_type(const char* key, const char* expected, const Json& value) {
    fail(child_path(path_, key), std::string("expected ") + expected + ", got " + value.type_name());
  }

  void fail(const std::string& path, const std::string& reason) { diagnostics_.fail(path, reason); }

  const Json& object_;
  std::string path_;
  Diagnostics& diagnostics_;
  std::vector<std::string> known_;
};

// Follows the parser as a JSON path (for syntax errors) and spots a key given twice in one object, which
// nlohmann would otherwise resolve silently by keeping the last.
class ParsePosition {
 public:
  bool on_event(Json::parse_event_t event, const Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        levels_.push_back(Level{false, 0u, std::string(), {}});
        break;
      case Json::parse_event_t::array_start:
        levels_.push_back(Level{true, 0u, "[0]", {}});
        break;
      case Json::parse_event_t::key:
        enter_key(parsed.get_ref<const std::string&>());
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        levels_.pop_back();
        element_done();
        break;
      case Json::parse_event_t::value:
        element_done();
        break;
    }
    return true;
  }

  std::string path() const {
    std::string path;
    for (const Level& level : levels_) {
      if (level.child.empty()) {
        continue;
      }
      path += (path.empty() || level.child.front() == '[') ? level.child : "." + level.child;
    }
    return path;
  }

  const std::string& first_duplicate() const { return first_duplicate_; }

 private:
  struct Level {
    bool is_array;
    std::size_t index;
    std::string child;  // the key or [index] being parsed
    std::vector<std::string> keys;
  };

  void enter_key(const std::string& key) {
    Level& level = levels_.back();
    level.child = key;
    for (const std::string& seen : level.keys) {
      if (seen == key && first_duplicate_.empty()) {
        first_duplicate_ = path();
      }
    }
    level.keys.push_back(key);
  }

  void element_done() {
    if (!levels_.empty() && levels_.back().is_array) {
      Level& level = levels_.back();
      ++level.index;
      level.child = "[" + std::to_string(level.index) + "]";
    }
  }

  std::vector<Level> levels_;
  std::string first_duplicate_;
};

// nlohmann's what() starts with "[json.exception.<kind>.<id>] ".
std::string without_exception_id(const char* what) {
  const char* text = std::strstr(what, "] ");
  return text == nullptr ? std::string(what) : std::string(text + 2);
}

// nlohmann takes a NUL byte for the end of the input (as in a C string), so whatever follows one would be
// ignored without a word. A JSON text has none (inside a string it is written \u0000).
bool has_no_nul(std::string_view text, Diagnostics& diagnostics) {
  const std::size_t at = text.find('\0');
  if (at == std::string_view::npos) {
    return true;
  }
  const std::string_view before = text.substr(0, at);
  const std::size_t line_start = before.rfind('\n');
  const std::size_t column = line_start == std::string_view::npos ? at + 1u : at - line_start;
  const std::size_t line = 1u + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  diagnostics.fail("", "NUL byte at line " + std::to_string(line) + ", column " + std::to_string(column) +
                           " (byte " + std::to_string(at) + " of " + std::to_string(text.size()) +
                           "): a calibration file is JSON text, and a parser would ignore what follows it");
  return false;
}

bool parse_json(std::string_view text, Json& root, Diagnostics& diagnostics) {
  if (!has_no_nul(text, diagnostics)) {
    return false;
  }
  ParsePosition position;
  const Json::parser_callback_t follow = [&position](int, Json::parse_event_t event, Json& parsed) {
    return position.on_event(event, parsed);
  };
  try {
    root = Json::parse(text.data(), text.data() + text.size(), follow);
  } catch (const Json::parse_error& error) {
    diagnostics.fail(position.path(), "syntax error: " + without_exception_id(error.what()));
    return false;
  } catch (const Json::exception& error) {
    diagnostics.fail(position.path(), without_exception_id(error.what()));
    return false;
  }
  if (!position.first_duplicate().empty()) {
    diagnostics.fail(position.first_duplicate(), "given more than once");
    return false;
  }
  return true;
}

template <typename Scalar>
void read_calibration(const Json& root, est::Calibration<Scalar>& calibration, Diagnostics& diagnostics) {
  if (!root.is_object()) {
    diagnostics.fail("", std::string("expected a JSON object, got ") + root.type_name());
    return;
  }
  SectionReader<Scalar> reader(root, std::string(), diagnostics);
  visit_calibration(reader, calibration);
  reader.reject_unknown_fields();
}

template <typename Scalar>
void check_validity(const est::Calibration<Scalar>& calibration, Diagnostics& diagnostics) {
  const est::CalibrationFinding<Scalar> finding = est::diagnose(calibration);
  if (finding.error == est::CalibrationError::kNone) {
    return;
  }
  const ValidationSubject subject = validation_subject(finding.error);
  std::string reason = est::to_string(finding.error);
  if (finding.ranged) {
    const std::string unit = unit_suffix(subject.unit);
    const Range range{json_number(finding.range.low), true, json_number(finding.range.high), true};
    reason +=
        ": " + number_text(json_number(finding.value)) + unit + " is outside " + range_text(range) + unit;
  }
  diagnostics.fail(subject.field, reason);
}

bool read_file(const std::string& path, std::string& text) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (file == nullptr) {
    return false;
  }
  char buffer[4096];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0u) {
    text.append(buffer, got);
  }
  return std::ferror(file.get()) == 0;
}

// ------------------------------------------------------------------------------------------- writing

template <typename Scalar>
class SectionWriter {
 public:
  explicit SectionWriter(Json& object) : object_(object) {}

  void format_tag(const char* key, const char* tag) { object_[key] = tag; }

  template <typename Body>
  void section(const char* key, const Body& body) {
    Json nested = Json::object();
    SectionWriter writer(nested);
    body(writer);
    object_[key] = std::move(nested);
  }

  void physical(const char* key, const Scalar& field, const Unit& unit, const Range&) {
    object_[key] = Json::object({{"value", json_number(field)}, {"unit", unit.name}});
  }

  void plain(const char* key, const Scalar& field, const Range&) { object_[key] = json_number(field); }

  void count(const char* key, const std::uint32_t& field, std::uint32_t) { object_[key] = field; }

  void flag(const char* key, const bool& field) { object_[key] = field; }

  template <typename Enum, std::size_t N>
  void choice(const char* key, const Enum& field, const std::array<Named<Enum>, N>& names) {
    const char* name = name_of(names, field);
    object_[key] = name == nullptr ? Json(nullptr) : Json(name);  // null: not a value of the enum
  }

  void road_set(const char* key, const std::uint8_t& bits) {
    Json list = Json::array();
    for (const Named<est::RoadId>& road : kRoads) {
      if ((bits & road_bit<Scalar>(road.value)) != 0u) {
        list.push_back(road.name);
      }
    }
    object_[key] = std::move(list);
  }

 private:
  Json& object_;
};

}  // namespace

template <typename Scalar>
bool parse_calibration(std::string_view json_text, const std::string& source_name,
                       est::Calibration<Scalar>& out, CalibrationLoadError& error) {
  Diagnostics diagnostics(source_name);
  Json root;
  est::Calibration<Scalar> calibration{};
  if (parse_json(json_text, root, diagnostics)) {
    read_calibration(root, calibration, diagnostics);
  }
  if (!diagnostics.failed()) {
    check_validity(calibration, diagnostics);
  }
  if (diagnostics.failed()) {
    error = diagnostics.error();
    return false;
  }
  out = calibration;
  return true;
}

template <typename Scalar>
bool load_calibration(const std::string& path, est::Calibration<Scalar>& out, CalibrationLoadError& error) {
  std::string text;
  errno = 0;
  if (!read_file(path, text)) {
    error.field.clear();
    error.message = path + ": cannot read the file: " + std::strerror(errno);
    return false;
  }
  return parse_calibration(text, path, out, error);
}

template <typename Scalar>
std::string dump_calibration(const est::Calibration<Scalar>& calibration) {
  Json root = Json::object();
  SectionWriter<Scalar> writer(root);
  visit_calibration(writer, calibration);
  return root.dump(2) + "\n";
}

template bool load_calibration<float>(const std::string&, est::Calibration<float>&, CalibrationLoadError&);
template bool load_calibration<double>(const std::string&, est::Calibration<double>&, CalibrationLoadError&);
template bool parse_calibration<float>(std::string_view, const std::string&, est::Calibration<float>&,
                                       CalibrationLoadError&);
template bool parse_calibration<double>(std::string_view, const std::string&, est::Calibration<double>&,
                                        CalibrationLoadError&);
template std::string dump_calibration<float>(const est::Calibration<float>&);
template std::string dump_calibration<double>(const est::Calibration<double>&);

}  // namespace mu::hal
