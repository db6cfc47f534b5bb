#pragma once
// One simulator run: the plant under the scenario's driver at 1 ms, the sensors and the bus with the
// scenario's faults, writing the candump log, the truth CSV and the fault CSV. Deterministic: the same
// scenario, car, road mode and seed give byte-identical outputs.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>

#include "hal/byte_stream.hpp"
#include "plant/cars.hpp"
#include "plant/truth.hpp"
#include "scenario/scenario.hpp"
#include "sensors/sensor_model.hpp"

namespace mu::sim {

struct RunOptions {
  Car car = Car::kCClass;
  RoadMode road_mode = RoadMode::kConsistent;
  std::optional<std::uint64_t> seed;  // replaces the scenario's seed
  bool faults = true;                 // false: the scenario's fault list is ignored
  // Called every 100 ms of simulated time with the simulated and the total time [s].
  std::function<void(double, double)> progress;
};

struct RunSinks {
  hal::ByteSink& log;
  hal::ByteSink& truth_csv;
  hal::ByteSink& fault_csv;
};

struct RunSummary {
  std::size_t plant_steps = 0;
  std::size_t frames_logged = 0;
  std::size_t truth_rows = 0;
  bool sink_failed = false;
};

SensorTruth sensor_truth(const PlantTruth& truth);

// Throws std::invalid_argument when the plant rejects the scenario's vehicle, road or driver.
RunSummary run_scenario(const Scenario& scenario, const RunOptions& options, const RunSinks& sinks);

}  // namespace mu::sim
