#pragma once
// What the ECU tells its host about itself: the published estimate, the reception state and counters of
// every input frame, the transmit counters and the scheduler's timing. A snapshot, refreshed by the
// estimator task (every 10 ms) and the diagnostics task (every 100 ms).

#include <array>
#include <cstdint>

#include "app/publisher.hpp"
#include "app/rx_inputs.hpp"
#include "app/rx_monitor.hpp"
#include "app/scheduler.hpp"
#include "estimator/calibration.hpp"
#include "hal/can_port.hpp"

namespace mu::fw {

// The rows of the ECU's task table (ecu.cpp).
enum class EcuTask : std::uint8_t {
  kRxDrain = 0,
  kEstimator = 1,
  kTxRoadFriction = 2,
  kTxWheelMuLong = 3,
  kTxWheelMuLat = 4,
  kTxOptimalUtilization = 5,
  kDiagnostics = 6,
};
inline constexpr std::size_t kEcuTaskCount = 7;

struct RxDiagnostics {
  RxCode code = RxCode::kOk;      // now
  RxCode reported = RxCode::kOk;  // in the latest MUE_Diagnostics frame
  RxCounters counters{};
};

struct EcuDiagnostics {
  est::EstimatorStatus status = est::EstimatorStatus::kInit;
  bool estimate_available = false;
  float mu_peak = 0.0f;
  float mu_lower = 0.0f;
  float mu_upper = 0.0f;
  bool excitation_available = false;
  float excitation = 0.0f;

  est::CalibrationError calibration_error = est::CalibrationError::kNone;
  std::array<RxDiagnostics, kInputFrameCount> rx{};
  std::uint32_t ignored_frames = 0;  // unknown IDs, extended, RTR and FD frames
  std::uint32_t error_frames = 0;
  std::uint32_t drain_limit_hits = 0;  // drains stopped at Ecu::kMaxFramesPerDrain (the rest waits a tick)
  TxCounters tx{};
  hal::BusState bus_state = hal::BusState::kUnknown;

  SchedulerStats scheduler{};
  std::array<TaskStats, kEcuTaskCount> tasks{};
  std::uint32_t estimator_steps = 0;
  std::uint32_t step_cycles_last =
      0;  // the latest step in CycleCounter ticks, for profiling at full resolution
  std::uint32_t step_time_last_us = 0;
  std::uint32_t step_time_max_us = 0;
  std::uint32_t filter_resets = 0;
  std::uint16_t input_faults = 0;  // est::InputFault bits of the latest step
};

}  // namespace mu::fw
