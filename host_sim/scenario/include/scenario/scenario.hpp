#pragma once
// A scenario of the simulator as read from its file (host_sim/scenario/library/*.json): vehicle, road,
// driver, sensors, optional frames and faults. The file format is documented in
// host_sim/scenario/library/README.md; parse_scenario_file() validates every field.

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/road_model.hpp"
#include "plant/driver.hpp"
#include "plant/path.hpp"
#include "plant/road_map.hpp"
#include "plant/vehicle_params.hpp"
#include "sensors/fault_plan.hpp"
#include "sensors/input_frames.hpp"
#include "sensors/sensor_model.hpp"

namespace mu::sim {

// Any problem with a scenario file; what() is "<file>: <JSON path>: <problem>".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Overrides on top of the car mu_sim simulates (plant/cars.hpp).
struct VehicleSpec {
  std::optional<DriveLayout> drive_layout;  // absent: the car's own
  bool abs = true;
};

struct RoadSpec {
  double mu = 1.0;
  std::optional<est::RoadId> surface;  // curve shape for road mode (c); nearest typical road when absent
  std::vector<RoadSegment> segments;   // later ones lie on top
};

// A reference path for the path follower, starting at the origin heading along x.
struct PathPieceSpec {
  bool is_arc = false;
  double length_m = 0.0;   // straight pieces
  double radius_m = 0.0;   // arcs
  double angle_rad = 0.0;  // arcs: turned angle, > 0
  TurnDirection direction = TurnDirection::kLeft;
};

enum class PathKind { kCircle, kLaneChange, kPieces };

struct PathSpec {
  PathKind kind = PathKind::kPieces;
  double radius_m = 0.0;                           // kCircle
  TurnDirection direction = TurnDirection::kLeft;  // kCircle, kLaneChange
  double vehicle_width_m = 0.0;       // kLaneChange: the ISO 3888-2 track is laid out for this width
  std::vector<PathPieceSpec> pieces;  // kPieces
};

enum class SteeringKind { kStraight, kStep, kSine, kSineWithDwell, kTable, kPath };

struct SteeringPoint {
  double time_s;
  double angle_rad;
};

struct SteeringSpec {
  SteeringKind kind = SteeringKind::kStraight;
  double start_s = 0.0;                // kStep, kSine, kSineWithDwell
  double amplitude_rad = 0.0;          // steering-wheel angle; kStep, kSine, kSineWithDwell
  double rate_rad_s = 0.0;             // kStep
  double frequency_hz = 0.0;           // kSine, kSineWithDwell
  double cycles = 0.0;                 // kSine
  double dwell_s = 0.0;                // kSineWithDwell
  std::vector<SteeringPoint> points;   // kTable: piecewise linear, held outside
  PathSpec path;                       // kPath
  std::optional<double> hold_after_s;  // kPath: from then on the steering wheel is held where it is
};

struct SpeedPoint {
  double time_s;
  double speed_mps;  // < 0 reverses
};

struct DriverSpec {
  double initial_speed_mps = 0.0;
  std::vector<SpeedPoint> speed_profile;  // empty: the car coasts outside the events
  SteeringSpec steering;
  std::vector<LongitudinalEvent> events;  // pulse trains already expanded
};

struct Scenario {
  std::string file_name;  // as given to the parser, for messages
  std::string name;       // [a-z0-9_]+, names the output files
  std::string description;
  std::uint64_t seed = 0;  // seeds sensor noise, frame jitter and fault decisions (sensors/random_source.hpp)
  double duration_s = 0.0;
  VehicleSpec vehicle;
  RoadSpec road;
  DriverSpec driver;
  SensorConfig sensors;
  std::array<bool, kInputMessageCount> frames_enabled{};  // indexed by InputMessage
  std::vector<FaultSpec> faults;
};

// Throws ScenarioError for unreadable files, invalid JSON and every schema violation.
Scenario parse_scenario_file(const std::string& path);
// `file_name` only labels the messages.
Scenario parse_scenario_text(const std::string& text, const std::string& file_name);

bool road_mode_from_name(const std::string& name, RoadMode& out);
const char* road_mode_name(RoadMode mode);  // "consistent", "lmu_scaled", "kiencke"

}  // namespace mu::sim
