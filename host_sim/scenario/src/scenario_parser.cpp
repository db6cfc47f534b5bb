#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "json_reader.hpp"
#include "scenario/scenario.hpp"

namespace mu::sim {

namespace {

using scenario_json::ArrayReader;
using scenario_json::Context;
using scenario_json::ObjectReader;
using scenario_json::Quantity;

constexpr double kRadToDeg = 57.295779513082320876798154814105;
constexpr double kFullTurnRad = 6.283185307179586476925286766559;
constexpr double kMpsToKmh = 3.6;
constexpr double kMaxDurationS = 3600.0;
constexpr double kMaxSpeedMps = 70.0;
constexpr double kMaxEventAcceleration = 15.0;
constexpr double kMaxJitterS = 0.1;
constexpr double kMaxFloodRateHz = 20000.0;

std::int64_t to_us(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e6)); }

std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Value checks with the range in the message; `what` is printed after the value.
double in_range(ObjectReader& reader, const char* key, double value, double low, double high, bool low_open,
                const char* unit_note) {
  const bool above = low_open ? value > low : value >= low;
  if (!std::isfinite(value) || !above || value > high) {
    reader.fail(key, number_text(value) + unit_note + " is outside " + (low_open ? "(" : "[") +
                         number_text(low) + ", " + number_text(high) + "]");
  }
  return value;
}

double positive_time(ObjectReader& reader, const char* key, double max_s = kMaxDurationS) {
  return in_range(reader, key, reader.quantity(key, Quantity::kTime), 0.0, max_s, true, " s");
}

double start_time(ObjectReader& reader, const char* key) {
  return in_range(reader, key, reader.quantity(key, Quantity::kTime), 0.0, kMaxDurationS, false, " s");
}

double friction(ObjectReader& reader, const char* key) {
  return in_range(reader, key, reader.number(key), 0.0, RoadMap::kMaxMu, true, "");
}

TurnDirection direction(ObjectReader& reader, const char* key) {
  return reader.choice(key, {"left", "right"}) == "left" ? TurnDirection::kLeft : TurnDirection::kRight;
}

est::RoadId surface(ObjectReader& reader, const char* key) {
  const std::string name = reader.choice(key, {"dry_asphalt", "dry_concrete", "wet_asphalt",
                                               "wet_cobblestone", "snow", "ice", "dry_cobblestone"});
  if (name == "dry_asphalt") {
    return est::RoadId::kDryAsphalt;
  }
  if (name == "dry_concrete") {
    return est::RoadId::kDryConcrete;
  }
  if (name == "wet_asphalt") {
    return est::RoadId::kWetAsphalt;
  }
  if (name == "wet_cobblestone") {
    return est::RoadId::kWetCobblestone;
  }
  if (name == "snow") {
    return est::RoadId::kSnow;
  }
  return name == "ice" ? est::RoadId::kIce : est::RoadId::kDryCobblestone;
}

std::optional<est::RoadId> optional_surface(ObjectReader& reader) {
  if (!reader.has("surface")) {
    return std::nullopt;
  }
  return surface(reader, "surface");
}

VehicleSpec parse_vehicle(ObjectReader reader) {
  VehicleSpec vehicle;
  if (reader.has("drive_layout")) {
    const std::string layout =
        reader.choice("drive_layout", {"front_wheel_drive", "rear_wheel_drive", "all_wheel_drive"});
    vehicle.drive_layout = layout == "front_wheel_drive"  ? DriveLayout::kFrontWheelDrive
                           : layout == "rear_wheel_drive" ? DriveLayout::kRearWheelDrive
                                                          : DriveLayout::kAllWheelDrive;
  }
  vehicle.abs = reader.boolean("abs");
  reader.finish();
  return vehicle;
}

RoadSegment parse_road_segment(ObjectReader reader) {
  RoadSegment segment{};
  segment.from_m = reader.quantity("from", Quantity::kDistance);
  segment.to_m = reader.quantity("to", Quantity::kDistance);
  if (!(segment.to_m > segment.from_m)) {
    reader.fail("to", "must lie beyond \"from\"");
  }
  const std::string side = reader.choice("side", {"both", "left", "right"});
  segment.side = side == "both" ? RoadSide::kBoth : side == "left" ? RoadSide::kLeft : RoadSide::kRight;
  segment.mu = friction(reader, "mu");
  segment.road_class = optional_surface(reader);
  reader.finish();
  return segment;
}

RoadSpec parse_road(ObjectReader reader) {
  RoadSpec road;
  road.mu = friction(reader, "mu");
  road.surface = optional_surface(reader);
  if (reader.has("segments")) {
    const ArrayReader segments = reader.array("segments");
    for (std::size_t i = 0; i < segments.size(); ++i) {
      road.segments.push_back(parse_road_segment(segments.object(i)));
    }
  }
  reader.finish();
  return road;
}

PathPieceSpec parse_path_piece(ObjectReader reader) {
  PathPieceSpec piece;
  const std::string type = reader.choice("type", {"straight", "arc"});
  if (type == "straight") {
    piece.length_m =
        in_range(reader, "length", reader.quantity("length", Quantity::kDistance), 0.0, 1e5, true, " m");
  } else {
    piece.is_arc = true;
    piece.radius_m =
        in_range(reader, "radius", reader.quantity("radius", Quantity::kDistance), 0.0, 1e5, true, " m");
    piece.angle_rad = in_range(reader, "angle", reader.quantity("angle", Quantity::kAngle), 0.0, kFullTurnRad,
                               true, " rad");
    piece.direction = direction(reader, "direction");
  }
  reader.finish();
  return piece;
}

PathSpec parse_path(ObjectReader reader) {
  PathSpec path;
  const std::string type = reader.choice("type", {"circle", "iso3888_2", "pieces"});
  if (type == "circle") {
    path.kind = PathKind::kCircle;
    path.radius_m =
        in_range(reader, "radius", reader.quantity("radius", Quantity::kDistance), 0.0, 1e5, true, " m");
    path.direction = direction(reader, "direction");
  } else if (type == "iso3888_2") {
    path.kind = PathKind::kLaneChange;
    path.vehicle_width_m =
        in_range(reader, "vehicle_width", reader.quantity("vehicle_width", Quantity::kDistance), 1.0, 3.0,
                 false, " m");
    path.direction = direction(reader, "direction");
  } else {
    path.kind = PathKind::kPieces;
    const ArrayReader pieces = reader.array("pieces");
    if (pieces.size() == 0U) {
      reader.fail("pieces", "needs at least one piece");
    }
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      path.pieces.push_back(parse_path_piece(pieces.object(i)));
    }
  }
  reader.finish();
  return path;
}

std::vector<SteeringPoint> parse_steering_points(ObjectReader& parent) {
  const ArrayReader points = parent.array("points");
  if (points.size() == 0U) {
    parent.fail("points", "needs at least one point");
  }
  std::vector<SteeringPoint> result;
  for (std::size_t i = 0; i < points.size(); ++i) {
    ObjectReader point = points.object(i);
    const SteeringPoint parsed{start_time(point, "time"), point.quantity("angle", Quantity::kAngle)};
    point.finish();
    if (!result.empty() && !(parsed.time_s > result.back().time_s)) {
      points.fail(i, "times must increase from point to point");
    }
    result.push_back(parsed);
  }
  return result;
}

SteeringSpec parse_steering(ObjectReader reader) {
  SteeringSpec steering;
  const std::string type =
      reader.choice("type", {"straight", "step", "sine", "sine_with_dwell", "table", "path"});
  if (type == "straight") {
    steering.kind = SteeringKind::kStraight;
  } else if (type == "step") {
    steering.kind = SteeringKind::kStep;
    steering.start_s = start_time(reader, "start");
    steering.amplitude_rad = reader.quantity("amplitude", Quantity::kAngle);
    steering.rate_rad_s =
        in_range(reader, "rate", reader.quantity("rate", Quantity::kAngularRate), 0.0, 100.0, true, " rad/s");
  } else if (type == "sine" || type == "sine_with_dwell") {
    steering.kind = type == "sine" ? SteeringKind::kSine : SteeringKind::kSineWithDwell;
    steering.start_s = start_time(reader, "start");
    steering.amplitude_rad = reader.quantity("amplitude", Quantity::kAngle);
    steering.frequency_hz = in_range(reader, "frequency", reader.quantity("frequency", Quantity::kFrequency),
                                     0.0, 10.0, true, " Hz");
    if (steering.kind == SteeringKind::kSine) {
      steering.cycles = in_range(reader, "cycles", reader.number("cycles"), 0.0, 1000.0, true, "");
    } else {
      steering.dwell_s =
          in_range(reader, "dwell", reader.quantity("dwell", Quantity::kTime), 0.0, 10.0, false, " s");
    }
  } else if (type == "table") {
    steering.kind = SteeringKind::kTable;
    steering.points = parse_steering_points(reader);
  } else {
    steering.kind = SteeringKind::kPath;
    steering.path = parse_path(reader.object("path"));
    if (reader.has("hold_after")) {
      steering.hold_after_s = start_time(reader, "hold_after");
    }
  }
  reader.finish();
  return steering;
}

std::vector<SpeedPoint> parse_speed_profile(ObjectReader& driver) {
  const ArrayReader points = driver.array("speed_profile");
  if (points.size() == 0U) {
    driver.fail("speed_profile", "needs at least one point (leave the field out to coast)");
  }
  std::vector<SpeedPoint> profile;
  for (std::size_t i = 0; i < points.size(); ++i) {
    ObjectReader point = points.object(i);
    const double time_s = start_time(point, "time");
    const double speed = in_range(point, "speed", point.quantity("speed", Quantity::kSpeed), -kMaxSpeedMps,
                                  kMaxSpeedMps, false, " m/s");
    point.finish();
    if (!profile.empty() && !(time_s > profile.back().time_s)) {
      points.fail(i, "times must increase from point to point");
    }
    profile.push_back({time_s, speed});
  }
  return profile;
}

double event_acceleration(ObjectReader& reader) {
  return in_range(reader, "acceleration", reader.quantity("acceleration", Quantity::kAcceleration), 0.0,
                  kMaxEventAcceleration, false, " m/s^2");
}

void parse_event(ObjectReader reader, std::vector<LongitudinalEvent>& events) {
  const std::string type = reader.choice("type", {"accelerate", "decelerate", "coast", "pulses"});
  const double start_s = start_time(reader, "start");
  if (type == "pulses") {
    const double period_s = positive_time(reader, "period");
    const double pulse_s = in_range(reader, "pulse", reader.quantity("pulse", Quantity::kTime), 0.0,
                                    0.5 * period_s, true, " s (at most half the period)");
    const std::int64_t count = reader.integer("count");
    if (count < 1 || count > 10000) {
      reader.fail("count", std::to_string(count) + " is outside [1, 10000]");
    }
    const double acceleration = event_acceleration(reader);
    reader.finish();
    const auto pulses =
        throttle_brake_pulses(start_s, period_s, pulse_s, static_cast<int>(count), acceleration);
    events.insert(events.end(), pulses.begin(), pulses.end());
    return;
  }
  LongitudinalEvent event{};
  event.start_s = start_s;
  event.end_s = std::numeric_limits<double>::infinity();
  if (reader.has("end")) {
    event.end_s = reader.quantity("end", Quantity::kTime);
    if (!(event.end_s > start_s)) {
      reader.fail("end", "must come after \"start\"");
    }
  }
  if (type == "coast") {
    event.action = LongitudinalAction::kCoast;
  } else {
    event.action = type == "accelerate" ? LongitudinalAction::kAccelerate : LongitudinalAction::kDecelerate;
    event.acceleration = event_acceleration(reader);
  }
  reader.finish();
  events.push_back(event);
}

std::vector<LongitudinalEvent> parse_events(ObjectReader& driver) {
  const ArrayReader list = driver.array("events");
  std::vector<LongitudinalEvent> events;
  for (std::size_t i = 0; i < list.size(); ++i) {
    parse_event(list.object(i), events);
  }
  std::stable_sort(events.begin(), events.end(), [](const LongitudinalEvent& a, const LongitudinalEvent& b) {
    return a.start_s < b.start_s;
  });
  for (std::size_t i = 1; i < events.size(); ++i) {
    if (events[i].start_s < events[i - 1].end_s) {
      driver.fail("events", "two events overlap at " + number_text(events[i].start_s) + " s");
    }
  }
  return events;
}

DriverSpec parse_driver(ObjectReader reader) {
  DriverSpec driver;
  driver.initial_speed_mps =
      in_range(reader, "initial_speed", reader.quantity("initial_speed", Quantity::kSpeed), -kMaxSpeedMps,
               kMaxSpeedMps, false, " m/s");
  if (reader.has("speed_profile")) {
    driver.speed_profile = parse_speed_profile(reader);
  }
  driver.steering = parse_steering(reader.object("steering"));
  if (reader.has("events")) {
    driver.events = parse_events(reader);
  }
  reader.finish();
  return driver;
}

std::array<bool, kInputMessageCount> parse_frames(ObjectReader reader) {
  std::array<bool, kInputMessageCount> enabled{};
  for (const InputMessage message : kInputMessages) {
    const bool optional = message == InputMessage::kWheelTorques || message == InputMessage::kInsVelocity;
    if (optional) {
      enabled[index_of(message)] = reader.boolean(message_name(message));
    } else if (reader.has(message_name(message))) {
      reader.fail(message_name(message),
                  "is always sent; only PT_WheelTorques and INS_Velocity can be switched");
    } else {
      enabled[index_of(message)] = true;
    }
  }
  reader.finish();
  return enabled;
}

// Each signal's error is given in any unit of its quantity and kept in the unit of its CAN encoding.
void parse_signal_error(ObjectReader& sensors, const char* key, Quantity quantity, double si_to_can,
                        SignalError& error) {
  if (!sensors.has(key)) {
    return;
  }
  ObjectReader reader = sensors.object(key);
  if (reader.has("noise_std")) {
    error.noise_std = in_range(reader, "noise_std", reader.quantity("noise_std", quantity) * si_to_can, 0.0,
                               1e3, false, " (CAN unit)");
  }
  if (reader.has("bias")) {
    error.bias = reader.quantity("bias", quantity) * si_to_can;
  }
  reader.finish();
}

SensorConfig parse_sensors(ObjectReader reader) {
  SensorConfig config;
  if (reader.has("rolling_radius_error")) {
    const std::vector<double> errors = reader.quantity_list("rolling_radius_error", Quantity::kFraction);
    if (errors.size() != config.rolling_radius_error.size()) {
      reader.fail("rolling_radius_error", "needs 4 values (FL, FR, RL, RR)");
    }
    for (std::size_t i = 0; i < errors.size(); ++i) {
      if (std::fabs(errors[i]) > 0.1) {
        reader.fail("rolling_radius_error", "values must lie within +-10 %");
      }
      config.rolling_radius_error[i] = errors[i];
    }
  }
  parse_signal_error(reader, "wheel_speed", Quantity::kSpeed, kMpsToKmh, config.wheel_speed_kmh);
  parse_signal_error(reader, "yaw_rate", Quantity::kAngularRate, kRadToDeg, config.yaw_rate_deg_s);
  parse_signal_error(reader, "lat_accel", Quantity::kAcceleration, 1.0, config.lat_accel_mps2);
  parse_signal_error(reader, "long_accel", Quantity::kAcceleration, 1.0, config.long_accel_mps2);
  parse_signal_error(reader, "steering_angle", Quantity::kAngle, kRadToDeg, config.steering_angle_deg);
  parse_signal_error(reader, "steering_speed", Quantity::kAngularRate, kRadToDeg,
                     config.steering_speed_deg_s);
  parse_signal_error(reader, "wheel_torque", Quantity::kTorque, 1.0, config.wheel_torque_nm);
  parse_signal_error(reader, "ins_vx", Quantity::kSpeed, 1.0, config.ins_vx_mps);
  parse_signal_error(reader, "ins_vy", Quantity::kSpeed, 1.0, config.ins_vy_mps);
  reader.finish();
  return config;
}

std::uint32_t parse_frame_targets(ObjectReader& reader, const std::array<bool, kInputMessageCount>& enabled) {
  std::uint32_t mask = 0;
  const ArrayReader names = reader.array("frames");
  if (names.size() == 0U) {
    reader.fail("frames", "needs at least one frame name");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string name = names.string(i);
    InputMessage message{};
    if (!message_from_name(name, message)) {
      names.fail(i, "\"" + name + "\" is not an input frame of can_matrix.md");
    }
    if (!enabled[index_of(message)]) {
      names.fail(i, name + " is switched off in \"frames\"");
    }
    mask |= message_bit(message);
  }
  return mask;
}

std::uint32_t parse_identifier(ObjectReader& reader, const char* key) {
  const std::string text = reader.string(key);
  const bool hex = text.size() > 2U && text[0] == '0' && (text[1] == 'x' || text[1] == 'X') &&
                   text.find_first_not_of("0123456789abcdefABCDEF", 2) == std::string::npos &&
                   text.size() <= 5U;
  if (!hex || std::stoul(text, nullptr, 16) > hal::CanFrame::kMaxStandardId) {
    reader.fail(key, "\"" + text + "\" is not an 11-bit identifier written as 0x...");
  }
  return static_cast<std::uint32_t>(std::stoul(text, nullptr, 16));
}

void parse_flood(ObjectReader& reader, FaultSpec& spec) {
  spec.flood_rate_hz = in_range(reader, "rate", reader.quantity("rate", Quantity::kFrequency), 0.0,
                                kMaxFloodRateHz, true, " Hz");
  spec.flood_first_id = parse_identifier(reader, "first_id");
  spec.flood_last_id = parse_identifier(reader, "last_id");
  if (spec.flood_last_id < spec.flood_first_id) {
    reader.fail("last_id", "must not lie below first_id");
  }
  for (const InputMessage message : kInputMessages) {
    if (frame_id(message) >= spec.flood_first_id && frame_id(message) <= spec.flood_last_id) {
      reader.fail("first_id", std::string("the flood range includes ") + message_name(message) +
                                  "; flood identifiers must be unrelated to the ECU's inputs");
    }
  }
}

void parse_window(ObjectReader& reader, FaultSpec& spec, double duration_s) {
  const double start_s = start_time(reader, "start");
  if (!(start_s < duration_s)) {
    reader.fail("start", "lies at or after the end of the scenario");
  }
  const double end_s = reader.quantity("end", Quantity::kTime);
  if (!(end_s > start_s)) {
    reader.fail("end", "must come after \"start\"");
  }
  spec.start_us = to_us(start_s);
  spec.end_us = to_us(end_s);
}

FaultSpec parse_fault(ObjectReader reader, const Scenario& scenario) {
  FaultSpec spec;
  const std::string kind_name =
      reader.choice("kind", {"drop", "bad_crc", "repeated_counter", "jumping_counter", "sna", "out_of_range",
                             "degraded_quality", "timestamp_jitter", "backwards_timestamp", "flood"});
  fault_kind_from_name(kind_name, spec.kind);
  if (spec.kind == FaultKind::kBackwardsTimestamp) {
    const double time_s = positive_time(reader, "time");
    if (!(time_s < scenario.duration_s)) {
      reader.fail("time", "lies at or after the end of the scenario");
    }
    spec.start_us = to_us(time_s);
    spec.backwards_step_us = to_us(positive_time(reader, "step", 10.0));
  } else if (spec.kind == FaultKind::kFlood) {
    parse_window(reader, spec, scenario.duration_s);
    parse_flood(reader, spec);
  } else {
    parse_window(reader, spec, scenario.duration_s);
    spec.message_mask = parse_frame_targets(reader, scenario.frames_enabled);
    if (reader.has("probability")) {
      spec.probability = in_range(reader, "probability", reader.number("probability"), 0.0, 1.0, true, "");
    }
    if (spec.kind == FaultKind::kJumpingCounter) {
      const std::int64_t delta = reader.integer("counter_delta");
      if (delta < 2 || delta > 14) {
        reader.fail("counter_delta", std::to_string(delta) + " is outside [2, 14]");
      }
      spec.counter_delta = static_cast<std::uint8_t>(delta);
    }
    if (spec.kind == FaultKind::kTimestampJitter) {
      spec.jitter_us = to_us(positive_time(reader, "jitter", kMaxJitterS));
    }
  }
  reader.finish();
  return spec;
}

std::string parse_name(ObjectReader& reader) {
  const std::string name = reader.string("name");
  if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
    reader.fail("name", "\"" + name + "\" must be made of a-z, 0-9 and _ (it names the output files)");
  }
  return name;
}

Scenario parse_document(const nlohmann::json& document, const std::string& file_name) {
  const Context context(file_name);
  ObjectReader top(context, document, "");
  Scenario scenario;
  scenario.file_name = file_name;
  scenario.name = parse_name(top);
  scenario.description = top.string("description");
  const std::int64_t seed = top.integer("seed");
  if (seed < 0) {
    top.fail("seed", "must not be negative");
  }
  scenario.seed = static_cast<std::uint64_t>(seed);
  scenario.duration_s = positive_time(top, "duration");
  if (top.has("vehicle")) {
    scenario.vehicle = parse_vehicle(top.object("vehicle"));
  }
  scenario.road = parse_road(top.object("road"));
  scenario.driver = parse_driver(top.object("driver"));
  scenario.frames_enabled = parse_frames(top.object("frames"));
  if (top.has("sensors")) {
    scenario.sensors = parse_sensors(top.object("sensors"));
  }
  if (top.has("faults")) {
    const ArrayReader faults = top.array("faults");
    for (std::size_t i = 0; i < faults.size(); ++i) {
      scenario.faults.push_back(parse_fault(faults.object(i), scenario));
    }
  }
  top.finish();
  return scenario;
}

std::string base_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1U);
}

}  // namespace

Scenario parse_scenario_text(const std::string& text, const std::string& file_name) {
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    throw ScenarioError(file_name + ": invalid JSON: " + error.what());
  }
  return parse_document(document, file_name);
}

Scenario parse_scenario_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw ScenarioError(path + ": cannot open the file");
  }
  std::ostringstream text;
  text << file.rdbuf();
  return parse_scenario_text(text.str(), base_name(path));
}

bool road_mode_from_name(const std::string& name, RoadMode& out) {
  for (const RoadMode mode : {RoadMode::kConsistent, RoadMode::kLmuScaled, RoadMode::kKiencke}) {
    if (name == road_mode_name(mode)) {
      out = mode;
      return true;
    }
  }
  return false;
}

const char* road_mode_name(RoadMode mode) {
  switch (mode) {
    case RoadMode::kConsistent:
      return "consistent";
    case RoadMode::kLmuScaled:
      return "lmu_scaled";
    case RoadMode::kKiencke:
      break;
  }
  return "kiencke";
}

}  // namespace mu::sim
