#include "baseline/output_frames.hpp"

#include <cmath>

#include "mu_ecu_dbc.hpp"

namespace mu::baseline {

namespace {

constexpr double kPercent = 100.0;

template <typename Message>
hal::CanFrame frame_of(const typename Message::Raw& raw, e2e::P1Sender& sender) {
  hal::CanFrame frame{};
  frame.id = Message::kFrameId;
  frame.len = static_cast<std::uint8_t>(Message::kLength);
  Message::pack(frame.data.data(), frame.data.size(), raw);
  sender.protect(frame.data.data(), Message::kLength);
  return frame;
}

// The value when it means something, else the signal's SNA code.
template <typename Signal>
typename Signal::raw_type raw_or_sna(bool available, double value) {
  return available && std::isfinite(value) ? Signal::encode(value) : Signal::kSna;
}

bool wheel_available(const est::EstimatorOutput<double>& out, std::size_t wheel) {
  return out.has_estimate && out.wheel_informed[wheel];
}

}  // namespace

OutputFrameEncoder::OutputFrameEncoder()
    : road_friction_sender_(can::MUE_RoadFriction::kE2eDataId),
      wheel_mu_long_sender_(can::MUE_WheelMuLong::kE2eDataId),
      wheel_mu_lat_sender_(can::MUE_WheelMuLat::kE2eDataId) {}

hal::CanFrame OutputFrameEncoder::road_friction(const est::EstimatorOutput<double>& out) {
  using M = can::MUE_RoadFriction;
  M::Raw raw = M::init();
  raw.MUE_Status = static_cast<std::uint8_t>(out.status);
  raw.MUE_MuPeak = raw_or_sna<M::MUE_MuPeak>(out.has_estimate, out.mu_peak);
  raw.MUE_MuLower = raw_or_sna<M::MUE_MuLower>(out.has_estimate, out.mu_lower);
  raw.MUE_MuUpper = raw_or_sna<M::MUE_MuUpper>(out.has_estimate, out.mu_upper);
  raw.MUE_RoadClass = out.has_estimate ? out.road_class : M::MUE_RoadClass::kSna;
  raw.MUE_Source = static_cast<std::uint8_t>(out.source);
  raw.MUE_Excitation = M::MUE_Excitation::encode(kPercent * out.excitation);
  return frame_of<M>(raw, road_friction_sender_);
}

hal::CanFrame OutputFrameEncoder::wheel_mu_long(const est::EstimatorOutput<double>& out) {
  using M = can::MUE_WheelMuLong;
  M::Raw raw = M::init();
  raw.MUE_MuX_FL = raw_or_sna<M::MUE_MuX_FL>(wheel_available(out, 0), out.mu_x[0]);
  raw.MUE_MuX_FR = raw_or_sna<M::MUE_MuX_FR>(wheel_available(out, 1), out.mu_x[1]);
  raw.MUE_MuX_RL = raw_or_sna<M::MUE_MuX_RL>(wheel_available(out, 2), out.mu_x[2]);
  raw.MUE_MuX_RR = raw_or_sna<M::MUE_MuX_RR>(wheel_available(out, 3), out.mu_x[3]);
  return frame_of<M>(raw, wheel_mu_long_sender_);
}

hal::CanFrame OutputFrameEncoder::wheel_mu_lat(const est::EstimatorOutput<double>& out) {
  using M = can::MUE_WheelMuLat;
  M::Raw raw = M::init();
  raw.MUE_MuY_FL = raw_or_sna<M::MUE_MuY_FL>(wheel_available(out, 0), out.mu_y[0]);
  raw.MUE_MuY_FR = raw_or_sna<M::MUE_MuY_FR>(wheel_available(out, 1), out.mu_y[1]);
  raw.MUE_MuY_RL = raw_or_sna<M::MUE_MuY_RL>(wheel_available(out, 2), out.mu_y[2]);
  raw.MUE_MuY_RR = raw_or_sna<M::MUE_MuY_RR>(wheel_available(out, 3), out.mu_y[3]);
  return frame_of<M>(raw, wheel_mu_lat_sender_);
}

}  // namespace mu::baseline
