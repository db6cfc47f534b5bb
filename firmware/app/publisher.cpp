#include "app/publisher.hpp"

#include <cmath>

#include "app/saturating.hpp"

namespace mu::fw {
namespace {

template <typename Signal>
typename Signal::raw_type encode_or_sna(float physical, bool available) {
  return available && std::isfinite(physical) ? Signal::template encode<float>(physical) : Signal::kSna;
}

// Counts with factor 1: the codec's saturation, done in integers.
template <typename Signal>
typename Signal::raw_type saturated(std::uint32_t count) {
  return count > Signal::kRawMax ? Signal::kRawMax : static_cast<typename Signal::raw_type>(count);
}

constexpr float kPercent = 100.0f;
constexpr float kPermillePerPercent = 10.0f;

}  // namespace

can::MUE_RoadFriction::Raw encode_road_friction(const PublishedEstimate& e) {
  using M = can::MUE_RoadFriction;
  M::Raw raw = M::init();
  raw.MUE_Status = static_cast<std::uint8_t>(e.status);
  raw.MUE_MuPeak = encode_or_sna<M::MUE_MuPeak>(e.mu_peak, e.estimate_available);
  raw.MUE_MuLower = encode_or_sna<M::MUE_MuLower>(e.mu_lower, e.estimate_available);
  raw.MUE_MuUpper = encode_or_sna<M::MUE_MuUpper>(e.mu_upper, e.estimate_available);
  const bool road_class_known = e.estimate_available && M::MUE_RoadClass::is_in_range(e.road_class);
  raw.MUE_RoadClass = road_class_known ? e.road_class : M::MUE_RoadClass::kSna;
  raw.MUE_Source = static_cast<std::uint8_t>(e.source);
  raw.MUE_Excitation = encode_or_sna<M::MUE_Excitation>(e.excitation * kPercent, e.excitation_available);
  return raw;
}

can::MUE_WheelMuLong::Raw encode_wheel_mu_long(const PublishedEstimate& e) {
  using M = can::MUE_WheelMuLong;
  M::Raw raw = M::init();
  raw.MUE_MuX_FL = encode_or_sna<M::MUE_MuX_FL>(e.mu_x[est::kFrontLeft], e.wheel_available[est::kFrontLeft]);
  raw.MUE_MuX_FR =
      encode_or_sna<M::MUE_MuX_FR>(e.mu_x[est::kFrontRight], e.wheel_available[est::kFrontRight]);
  raw.MUE_MuX_RL = encode_or_sna<M::MUE_MuX_RL>(e.mu_x[est::kRearLeft], e.wheel_available[est::kRearLeft]);
  raw.MUE_MuX_RR = encode_or_sna<M::MUE_MuX_RR>(e.mu_x[est::kRearRight], e.wheel_available[est::kRearRight]);
  return raw;
}

can::MUE_WheelMuLat::Raw encode_wheel_mu_lat(const PublishedEstimate& e) {
  using M = can::MUE_WheelMuLat;
  M::Raw raw = M::init();
  raw.MUE_MuY_FL = encode_or_sna<M::MUE_MuY_FL>(e.mu_y[est::kFrontLeft], e.wheel_available[est::kFrontLeft]);
  raw.MUE_MuY_FR =
      encode_or_sna<M::MUE_MuY_FR>(e.mu_y[est::kFrontRight], e.wheel_available[est::kFrontRight]);
  raw.MUE_MuY_RL = encode_or_sna<M::MUE_MuY_RL>(e.mu_y[est::kRearLeft], e.wheel_available[est::kRearLeft]);
  raw.MUE_MuY_RR = encode_or_sna<M::MUE_MuY_RR>(e.mu_y[est::kRearRight], e.wheel_available[est::kRearRight]);
  return raw;
}

can::MUE_OptimalUtilization::Raw encode_optimal_utilization(const PublishedEstimate& e) {
  using M = can::MUE_OptimalUtilization;
  M::Raw raw = M::init();
  const auto& slip = e.optimal_slip;
  const auto& ok = e.optimal_slip_available;
  raw.MUE_OptSlip_FL = encode_or_sna<M::MUE_OptSlip_FL>(slip[est::kFrontLeft], ok[est::kFrontLeft]);
  raw.MUE_OptSlip_FR = encode_or_sna<M::MUE_OptSlip_FR>(slip[est::kFrontRight], ok[est::kFrontRight]);
  raw.MUE_OptSlip_RL = encode_or_sna<M::MUE_OptSlip_RL>(slip[est::kRearLeft], ok[est::kRearLeft]);
  raw.MUE_OptSlip_RR = encode_or_sna<M::MUE_OptSlip_RR>(slip[est::kRearRight], ok[est::kRearRight]);
  raw.MUE_MuXOpt = encode_or_sna<M::MUE_MuXOpt>(e.mu_x_opt, e.estimate_available);
  raw.MUE_MuYOpt = encode_or_sna<M::MUE_MuYOpt>(e.mu_y_opt, e.estimate_available);
  return raw;
}

can::MUE_Diagnostics::Raw encode_diagnostics(const DiagnosticsContent& c) {
  using M = can::MUE_Diagnostics;
  const auto code = [&c](InputFrame frame) { return static_cast<std::uint8_t>(c.rx[index_of(frame)]); };
  M::Raw raw = M::init();
  raw.MUE_Rx_WhlF = code(InputFrame::kWheelsFront);
  raw.MUE_Rx_WhlR = code(InputFrame::kWheelsRear);
  raw.MUE_Rx_VDY = code(InputFrame::kVehicleDynamics);
  raw.MUE_Rx_SAS = code(InputFrame::kSteering);
  raw.MUE_Rx_PT = code(InputFrame::kWheelTorques);
  raw.MUE_Rx_INS = code(InputFrame::kInsVelocity);
  raw.MUE_FilterResets = saturated<M::MUE_FilterResets>(c.filter_resets);
  raw.MUE_TaskOverruns = saturated<M::MUE_TaskOverruns>(c.task_overruns);
  raw.MUE_CpuLoadMax =
      M::MUE_CpuLoadMax::encode<float>(static_cast<float>(c.cpu_load_max_permille) / kPermillePerPercent);
  raw.MUE_StepTimeMax = saturated<M::MUE_StepTimeMax>(c.step_time_max_us);
  return raw;
}

Publisher::Publisher(hal::CanPort& port) : port_(port) {}

void Publisher::send(const can::MUE_RoadFriction::Raw& raw) {
  transmit<can::MUE_RoadFriction>(raw, road_friction_);
}
void Publisher::send(const can::MUE_WheelMuLong::Raw& raw) {
  transmit<can::MUE_WheelMuLong>(raw, wheel_mu_long_);
}
void Publisher::send(const can::MUE_WheelMuLat::Raw& raw) {
  transmit<can::MUE_WheelMuLat>(raw, wheel_mu_lat_);
}
void Publisher::send(const can::MUE_OptimalUtilization::Raw& raw) {
  transmit<can::MUE_OptimalUtilization>(raw, optimal_utilization_);
}
void Publisher::send(const can::MUE_Diagnostics::Raw& raw) {
  transmit<can::MUE_Diagnostics>(raw, diagnostics_);
}

template <typename Message>
void Publisher::transmit(const typename Message::Raw& raw, e2e::P1Sender& sender) {
  hal::CanFrame frame{};
  frame.id = Message::kFrameId;
  frame.len = static_cast<std::uint8_t>(Message::kLength);
  static_cast<void>(Message::pack(frame.data.data(), frame.data.size(), raw));  // data[] is 64 bytes
  sender.protect(frame.data.data(), Message::kLength);
  switch (port_.transmit(frame)) {
    case hal::TxResult::kOk:
      saturating_increment(counters_.sent);
      break;
    case hal::TxResult::kOverrun:
      saturating_increment(counters_.overruns);
      break;
    case hal::TxResult::kBusOff:
      saturating_increment(counters_.bus_off);
      break;
    case hal::TxResult::kError:
      saturating_increment(counters_.errors);
      break;
  }
}

}  // namespace mu::fw
