#include "scenario/run.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "plant/plant.hpp"
#include "scenario/scenario_build.hpp"
#include "scenario/truth_csv.hpp"
#include "sensors/bus_log.hpp"
#include "sensors/fault_plan.hpp"
#include "sensors/input_frames.hpp"

namespace mu::sim {

namespace {

constexpr std::int64_t kProgressPeriodUs = 100000;

// The sensors and the bus of one run, fed once per plant step.
class Bus {
 public:
  Bus(const Scenario& scenario, std::uint64_t seed, bool faults, const RunSinks& sinks)
      : scenario_(scenario),
        sensors_(scenario.sensors, kPlantStepUs, seed),
        schedule_(scenario.sensors, seed),
        injector_(faults ? scenario.faults : std::vector<FaultSpec>{}, seed),
        log_(sinks.log, sinks.fault_csv, injector_.backwards_timestamps()) {}

  void observe(const PlantTruth& truth, std::int64_t time_us) {
    sensors_.record(sensor_truth(truth));
    for (const InputMessage message : kInputMessages) {
      if (scenario_.frames_enabled[index_of(message)] && schedule_.is_due(message, time_us)) {
        send(message, time_us);
      }
    }
    const std::int64_t next_step_us = time_us + kPlantStepUs;
    flood_.clear();
    injector_.flood_frames(next_step_us, flood_);
    for (const FloodFrame& frame : flood_) {
      log_.submit_flood(frame);
    }
    log_.flush_before(next_step_us);
  }

  void finish() { log_.flush_all(); }
  const BusLog& log() const { return log_; }

 private:
  // The reading and the stamp are drawn for dropped frames too, so that a drop window does not shift the
  // noise and jitter of every later frame.
  void send(InputMessage message, std::int64_t nominal_us) {
    const FrameFaults faults = injector_.decide(message, nominal_us);
    const hal::CanFrame frame = encode(message, faults.corruption);
    const std::int64_t stamp_us = schedule_.stamp(message, nominal_us) + faults.extra_delay_us;
    log_.submit(stamp_us, frame, faults);
  }

  hal::CanFrame encode(InputMessage message, const FrameCorruption& corruption) {
    switch (message) {
      case InputMessage::kWheelSpeedsFront:
        return encoder_.front_wheel_speeds(sensors_.front_wheel_speeds(), corruption);
      case InputMessage::kWheelSpeedsRear:
        return encoder_.rear_wheel_speeds(sensors_.rear_wheel_speeds(), corruption);
      case InputMessage::kVehicleDynamics:
        return encoder_.vehicle_dynamics(sensors_.vehicle_dynamics(), corruption);
      case InputMessage::kSteeringWheel:
        return encoder_.steering_wheel(sensors_.steering(), corruption);
      case InputMessage::kWheelTorques:
        return encoder_.wheel_torques(sensors_.wheel_torques(), corruption);
      case InputMessage::kInsVelocity:
        break;
    }
    return encoder_.ins_velocity(sensors_.ins_velocity(), corruption);
  }

  const Scenario& scenario_;
  SensorModel sensors_;
  FrameSchedule schedule_;
  FaultInjector injector_;
  BusLog log_;
  InputFrameEncoder encoder_;
  std::vector<FloodFrame> flood_;
};

}  // namespace

SensorTruth sensor_truth(const PlantTruth& truth) {
  SensorTruth sensed;
  sensed.time_s = truth.time_s;
  for (std::size_t i = 0; i < truth.wheel.size(); ++i) {
    sensed.wheel_circumferential_speed_mps[i] = truth.wheel[i].circumferential_speed;
    sensed.wheel_net_torque_nm[i] = truth.wheel[i].net_torque;
  }
  sensed.yaw_rate_rad_s = truth.yaw_rate;
  sensed.long_accel_mps2 = truth.ax;
  sensed.lat_accel_mps2 = truth.ay;
  sensed.steering_wheel_angle_rad = truth.steering_wheel_angle;
  sensed.vx_mps = truth.vx;
  sensed.vy_mps = truth.vy;
  return sensed;
}

RunSummary run_scenario(const Scenario& scenario, const RunOptions& options, const RunSinks& sinks) {
  const PlantVehicleParams params = vehicle_params(scenario, options.car);
  Plant plant(params, road_map(scenario), options.road_mode, initial_state(scenario));
  const std::unique_ptr<Driver> driver = make_driver(scenario, params);
  Bus bus(scenario, options.seed.value_or(scenario.seed), options.faults, sinks);
  TruthCsvWriter truth_csv(sinks.truth_csv);

  RunSummary summary;
  bool sinks_ok = truth_csv.write_header();
  const auto steps = static_cast<std::int64_t>(std::llround(scenario.duration_s / kPlantStepS));
  for (std::int64_t step = 0;; ++step) {
    const PlantTruth& truth = plant.truth();
    const std::int64_t time_us = step * kPlantStepUs;
    bus.observe(truth, time_us);
    if (time_us % kTruthPeriodUs == 0) {
      sinks_ok = truth_csv.write(truth) && sinks_ok;
      ++summary.truth_rows;
    }
    if (options.progress && time_us % kProgressPeriodUs == 0) {
      options.progress(static_cast<double>(time_us) * 1e-6, scenario.duration_s);
    }
    if (step == steps) {
      break;
    }
    plant.step(driver->command(truth));
    ++summary.plant_steps;
  }
  bus.finish();
  summary.frames_logged = bus.log().frames_logged();
  summary.sink_failed = !sinks_ok || bus.log().failed();
  return summary;
}

}  // namespace mu::sim
