#pragma once
// The transmit side: the five output frames of docs/can_interface.md 6, encoded with the generated
// codec (rounding and saturation are the codec's), protected with one E2E P1 sender per frame,
// handed to the CAN port.
//
// A full TX queue (TxResult::kOverrun) drops the frame and is counted; nothing is queued or retried, so
// the next cycle sends the newest value (latest value wins). The E2E counter has advanced for the dropped
// frame, so a receiver sees the gap as a lost frame rather than a repeat.

#include <array>
#include <cstdint>

#include "app/degraded_modes.hpp"
#include "app/rx_inputs.hpp"
#include "app/rx_monitor.hpp"
#include "can_dbc/e2e_p1.hpp"
#include "hal/can_port.hpp"
#include "mu_ecu_dbc.hpp"

namespace mu::fw {

// A value marked unavailable, or not finite, is sent as the signal's SNA code: the codec would turn NaN
// into its minimum raw value, which decodes as a plausible number.
can::MUE_RoadFriction::Raw encode_road_friction(const PublishedEstimate& estimate);
can::MUE_WheelMuLong::Raw encode_wheel_mu_long(const PublishedEstimate& estimate);
can::MUE_WheelMuLat::Raw encode_wheel_mu_lat(const PublishedEstimate& estimate);
can::MUE_OptimalUtilization::Raw encode_optimal_utilization(const PublishedEstimate& estimate);

struct DiagnosticsContent {
  std::array<RxCode, kInputFrameCount> rx{};
  std::uint32_t filter_resets = 0;
  std::uint32_t task_overruns = 0;
  std::uint16_t cpu_load_max_permille = 0;
  std::uint32_t step_time_max_us = 0;
};
can::MUE_Diagnostics::Raw encode_diagnostics(const DiagnosticsContent& content);

struct TxCounters {
  std::uint32_t sent = 0;
  std::uint32_t overruns = 0;  // dropped because the driver queue was full
  std::uint32_t bus_off = 0;
  std::uint32_t errors = 0;
};

class Publisher {
 public:
  explicit Publisher(hal::CanPort& port);

  void send(const can::MUE_RoadFriction::Raw& raw);
  void send(const can::MUE_WheelMuLong::Raw& raw);
  void send(const can::MUE_WheelMuLat::Raw& raw);
  void send(const can::MUE_OptimalUtilization::Raw& raw);
  void send(const can::MUE_Diagnostics::Raw& raw);

  const TxCounters& counters() const { return counters_; }

 private:
  template <typename Message>
  void transmit(const typename Message::Raw& raw, e2e::P1Sender& sender);

  hal::CanPort& port_;
  e2e::P1Sender road_friction_{can::MUE_RoadFriction::kE2eDataId};
  e2e::P1Sender wheel_mu_long_{can::MUE_WheelMuLong::kE2eDataId};
  e2e::P1Sender wheel_mu_lat_{can::MUE_WheelMuLat::kE2eDataId};
  e2e::P1Sender optimal_utilization_{can::MUE_OptimalUtilization::kE2eDataId};
  e2e::P1Sender diagnostics_{can::MUE_Diagnostics::kE2eDataId};
  TxCounters counters_{};
};

}  // namespace mu::fw
