#pragma once
// Encodes an estimator step into the ECU's output frames (docs/can_interface.md 2.2: MUE_RoadFriction every
// step, MUE_WheelMuLong and MUE_WheelMuLat every second step), through the generated codec and E2E Profile 1,
// so that mu_eval scores a replayed estimator exactly as it scores the ECU.

#include <array>
#include <cstdint>

#include "can_dbc/e2e_p1.hpp"
#include "estimator/mu_estimator.hpp"
#include "hal/can_frame.hpp"

namespace mu::baseline {

class OutputFrameEncoder {
 public:
  OutputFrameEncoder();

  hal::CanFrame road_friction(const est::EstimatorOutput<double>& out);
  hal::CanFrame wheel_mu_long(const est::EstimatorOutput<double>& out);
  hal::CanFrame wheel_mu_lat(const est::EstimatorOutput<double>& out);

 private:
  e2e::P1Sender road_friction_sender_;
  e2e::P1Sender wheel_mu_long_sender_;
  e2e::P1Sender wheel_mu_lat_sender_;
};

}  // namespace mu::baseline
