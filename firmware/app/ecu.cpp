#include "app/ecu.hpp"

#include <array>

#include "app/conditioning.hpp"
#include "app/saturating.hpp"
#include "mu_ecu_dbc.hpp"

namespace mu::fw {
namespace {

// The inputs' sampling cycle (all six input frames share it, docs/can_interface.md).
constexpr std::uint32_t kInputCycleMs = can::ESC_WheelSpeeds_F::kCycleTimeMs;
constexpr std::uint32_t kDiagnosticsPeriodMs = can::MUE_Diagnostics::kCycleTimeMs;
// A cycle that has not completed this long after the previous step (a frame lost or late) is stepped
// with the samples that are there; the missing frame's last value stays in use until it times out.
constexpr std::int64_t kIncompleteCycleStepUs = 3 * kInputCycleMs * 1000 / 2;

// A task must complete before its next release.
constexpr TaskConfig task(std::uint32_t period_ms, std::uint32_t offset_ms) {
  return TaskConfig{period_ms, offset_ms, period_ms * 1000u};
}

// The estimator is released every tick, after the drain, and steps when the inputs' cycle is complete,
// so its steps follow the senders' phase instead of the ECU's: a step on a fixed grid that fell between
// the frames of one cycle read some signals of that cycle and some of the one before (at paper_straight_
// 35kph's frame phases the mean estimate moved between 0.641 and 0.717). It must finish within the
// cycle. Each output frame keeps a tick of its own.
constexpr std::array<TaskConfig, kEcuTaskCount> kTaskTable = {
    task(1, 0),                                          // kRxDrain
    TaskConfig{1, 0, kInputCycleMs * 1000u},             // kEstimator
    task(can::MUE_RoadFriction::kCycleTimeMs, 1),        // kTxRoadFriction
    task(can::MUE_WheelMuLong::kCycleTimeMs, 3),         // kTxWheelMuLong
    task(can::MUE_WheelMuLat::kCycleTimeMs, 5),          // kTxWheelMuLat
    task(can::MUE_OptimalUtilization::kCycleTimeMs, 7),  // kTxOptimalUtilization
    task(kDiagnosticsPeriodMs, 9),                       // kDiagnostics
};

constexpr bool table_is_consistent() {
  for (const TaskConfig& row : kTaskTable) {
    if (row.period_ticks == 0u || row.offset_ticks >= row.period_ticks) {
      return false;
    }
  }
  return true;
}
static_assert(table_is_consistent(), "every task needs a period and an offset inside it");
static_assert(kTaskTable.size() <= Scheduler::kMaxTasks);

// Longest dt handed to the estimator; it clamps dt itself, this only keeps the conversion in range.
constexpr std::int64_t kMaxStepGapUs = 10000000;

}  // namespace

Ecu::Ecu(hal::CanPort& port, const hal::Clock& clock, const hal::CycleCounter& cycles,
         const est::Calibration<float>& calibration)
    : port_(port),
      clock_(clock),
      cycles_(cycles),
      calibration_error_(est::validate(calibration)),
      nominal_dt_(calibration.nominal_dt),
      estimator_(calibration_error_ == est::CalibrationError::kNone ? calibration
                                                                    : est::Calibration<float>{}),
      scheduler_(kTaskTable.data(), kTaskTable.size(), cycles),
      publisher_(port) {
  if (calibration_error_ != est::CalibrationError::kNone) {
    published_ = published_without_estimate(NoEstimateReason::kCalibrationRejected);
  }
  diagnostics_.calibration_error = calibration_error_;
  refresh_diagnostics();
}

void Ecu::tick(std::int64_t release_us) {
  if (!started_) {
    rx_.start(release_us);
    last_step_grid_us_ = release_us;
    started_ = true;
  }
  scheduler_.tick(release_us, clock_.now_us(), *this);
}

void Ecu::run_task(std::size_t index, std::int64_t grid_us) {
  switch (static_cast<EcuTask>(index)) {
    case EcuTask::kRxDrain:
      drain(grid_us);
      break;
    case EcuTask::kEstimator:
      run_estimator(grid_us);
      break;
    case EcuTask::kTxRoadFriction:
      publisher_.send(encode_road_friction(published_));
      break;
    case EcuTask::kTxWheelMuLong:
      publisher_.send(encode_wheel_mu_long(published_));
      break;
    case EcuTask::kTxWheelMuLat:
      publisher_.send(encode_wheel_mu_lat(published_));
      break;
    case EcuTask::kTxOptimalUtilization:
      publisher_.send(encode_optimal_utilization(published_));
      break;
    case EcuTask::kDiagnostics:
      send_diagnostics();
      break;
  }
}

// Frames are taken by their own reception stamps, up to the tick's grid time: a frame that arrived while
// this tick was late waits for the next one. So a late tick reads the inputs an on-time tick would have
// read, and the estimate does not depend on how late the ticks come.
void Ecu::drain(std::int64_t grid_us) {
  const std::int64_t drain_start_us = clock_.now_us();
  std::size_t taken = 0;
  while (taken < kMaxFramesPerDrain && next_frame_due(grid_us, drain_start_us)) {
    rx_.receive(next_frame_.frame, grid_us, next_frame_.timestamp_us);
    holding_frame_ = false;
    ++taken;
  }
  if (taken == kMaxFramesPerDrain) {
    saturating_increment(diagnostics_.drain_limit_hits);
  }
  rx_.update(grid_us);
}

// A port stamps a frame when it arrived (SocketCAN's kernel stamps, a log's times) or when it hands it
// over (the slcan port parses the UART's bytes in receive()). A stamp after the drain began is of the
// second kind, or from a clock that runs ahead: the frame was waiting before this tick, so it is due now.
bool Ecu::next_frame_due(std::int64_t grid_us, std::int64_t drain_start_us) {
  if (!holding_frame_) {
    if (!port_.receive(next_frame_)) {
      return false;
    }
    holding_frame_ = true;
  }
  return next_frame_.timestamp_us <= grid_us || next_frame_.timestamp_us > drain_start_us;
}

void Ecu::run_estimator(std::int64_t grid_us) {
  if (calibration_error_ != est::CalibrationError::kNone) {
    refresh_diagnostics();
    return;
  }
  const bool waiting = rx_.waiting_for_required();
  if (waiting || rx_.required_never_received()) {
    published_ = published_without_estimate(waiting ? NoEstimateReason::kWaitingForInputs
                                                    : NoEstimateReason::kRequiredFrameNeverReceived);
    refresh_diagnostics();
    return;
  }
  if (!rx_.cycle_complete() && grid_us - last_step_grid_us_ < kIncompleteCycleStepUs) {
    return;
  }
  last_step_grid_us_ = grid_us;
  const est::EstimatorInputs<float> inputs = condition(rx_.snapshot(), step_dt(sample_time(grid_us)));
  const std::uint32_t start = cycles_.now();
  const Estimate& estimate = estimator_.step(inputs);
  const std::uint32_t step_cycles = cycles_.now() - start;
  const std::uint32_t step_us = cycles_to_us(step_cycles, cycles_.ticks_per_second());
  diagnostics_.step_cycles_last = step_cycles;
  diagnostics_.step_time_last_us = step_us;
  diagnostics_.step_time_max_us =
      step_us > diagnostics_.step_time_max_us ? step_us : diagnostics_.step_time_max_us;
  saturating_increment(diagnostics_.estimator_steps);
  rx_.note_implausible(estimate.input_faults);
  published_ = published_from(estimate);
  refresh_diagnostics();
}

// When the step's inputs were sampled: the latest stamp of the cycle's frames, neither before the previous
// step's sample nor after this step (a port on a clock that runs ahead); the grid time without frames.
std::int64_t Ecu::sample_time(std::int64_t grid_us) {
  const std::int64_t latest_us = rx_.take_cycle(grid_us);
  if (stepped_ && latest_us < last_sample_us_) {
    return last_sample_us_;
  }
  return latest_us > grid_us ? grid_us : latest_us;
}

// dt between the steps' samples; the first step has no predecessor and takes the nominal period.
float Ecu::step_dt(std::int64_t sample_us) {
  const std::int64_t gap_us = sample_us - last_sample_us_;
  const bool measured = stepped_;
  last_sample_us_ = sample_us;
  stepped_ = true;
  if (!measured) {
    return nominal_dt_;
  }
  const std::int64_t bounded = gap_us < 0 ? 0 : (gap_us > kMaxStepGapUs ? kMaxStepGapUs : gap_us);
  return static_cast<float>(static_cast<std::int32_t>(bounded)) * 1e-6f;
}

void Ecu::send_diagnostics() {
  DiagnosticsContent content;
  for (std::size_t i = 0; i < kInputFrameCount; ++i) {
    content.rx[i] = rx_.take_reported_code(static_cast<InputFrame>(i));
    diagnostics_.rx[i].reported = content.rx[i];
  }
  content.filter_resets = estimator_.output().filter_resets;
  content.task_overruns = scheduler_.stats().timing_fault_ticks;
  content.cpu_load_max_permille = scheduler_.stats().cpu_load_max_permille;
  content.step_time_max_us = diagnostics_.step_time_max_us;
  publisher_.send(encode_diagnostics(content));
  refresh_diagnostics();
}

void Ecu::refresh_diagnostics() {
  EcuDiagnostics& d = diagnostics_;
  d.status = published_.status;
  d.estimate_available = published_.estimate_available;
  d.mu_peak = published_.mu_peak;
  d.mu_lower = published_.mu_lower;
  d.mu_upper = published_.mu_upper;
  d.excitation_available = published_.excitation_available;
  d.excitation = published_.excitation;
  for (std::size_t i = 0; i < kInputFrameCount; ++i) {
    const RxMonitor& monitor = rx_.monitor(static_cast<InputFrame>(i));
    d.rx[i].code = monitor.code();
    d.rx[i].counters = monitor.counters();
  }
  d.ignored_frames = rx_.ignored_frames();
  d.error_frames = rx_.error_frames();
  d.tx = publisher_.counters();
  d.bus_state = port_.state();
  d.scheduler = scheduler_.stats();
  for (std::size_t i = 0; i < kEcuTaskCount; ++i) {
    d.tasks[i] = scheduler_.task(i);
  }
  d.filter_resets = estimator_.output().filter_resets;
  d.input_faults = estimator_.output().input_faults;
}

}  // namespace mu::fw
