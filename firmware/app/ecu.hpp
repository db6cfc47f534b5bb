#pragma once
// The ECU application: a 1 ms cyclic executive that drains the CAN receive queue every tick, runs the
// estimator every 10 ms on the conditioned inputs, and publishes the five output frames at their cycles
// (docs/can_interface.md 2.2). All state is inside the object (no heap): one static object on the target.
//
//   port -> RxInputs (E2E, deadlines, SNA/qualifier/range) -> condition() -> MuEstimator<float>::step
//        -> published_from() (the README "Degraded modes" table) -> Publisher (codec, E2E) -> port

#include <cstdint>

#include "app/degraded_modes.hpp"
#include "app/diagnostics.hpp"
#include "app/publisher.hpp"
#include "app/rx_inputs.hpp"
#include "app/scheduler.hpp"
#include "estimator/calibration.hpp"
#include "estimator/mu_estimator.hpp"
#include "hal/can_port.hpp"

namespace mu::fw {

class Ecu final : private TaskRunner {
 public:
  // The period at which tick() must be called (the scheduler's time base).
  static constexpr std::int64_t kTickPeriodUs = 1000;
  // At most this many frames per drain: a flooded bus cannot starve the tick; the rest waits for the next.
  static constexpr std::size_t kMaxFramesPerDrain = 32;

  // A calibration that est::validate() refuses is not used: the ECU reports Fault with SNA estimates.
  Ecu(hal::CanPort& port, const hal::Clock& clock, const hal::CycleCounter& cycles,
      const est::Calibration<float>& calibration);

  // Call once per kTickPeriodUs of clock time. `release_us` is the grid point this call was meant for (a
  // real-time loop's release time); the tick runs on it even when the call comes up to a period late.
  // Without it the clock's time is the release.
  void tick(std::int64_t release_us);
  void tick() { tick(clock_.now_us()); }

  const EcuDiagnostics& diagnostics() const { return diagnostics_; }
  // The estimator and its internals, read-only, for host diagnosis (mu_ecu --trace).
  const est::MuEstimator<float>& estimator() const { return estimator_; }

 private:
  void run_task(std::size_t index, std::int64_t grid_us) override;
  void drain(std::int64_t grid_us);
  bool next_frame_due(std::int64_t grid_us, std::int64_t drain_start_us);
  void run_estimator(std::int64_t grid_us);
  std::int64_t sample_time(std::int64_t grid_us);
  float step_dt(std::int64_t sample_us);
  void send_diagnostics();
  void refresh_diagnostics();

  hal::CanPort& port_;
  const hal::Clock& clock_;
  const hal::CycleCounter& cycles_;
  est::CalibrationError calibration_error_;
  float nominal_dt_;
  est::MuEstimator<float> estimator_;
  Scheduler scheduler_;
  RxInputs rx_{};
  Publisher publisher_;
  PublishedEstimate published_{};
  EcuDiagnostics diagnostics_{};
  hal::RxFrame next_frame_{};  // taken from the port, stamped after the grid time of the tick that took it
  bool holding_frame_ = false;
  std::int64_t last_step_grid_us_ = 0;
  std::int64_t last_sample_us_ = 0;
  bool stepped_ = false;
  bool started_ = false;
};

}  // namespace mu::fw
