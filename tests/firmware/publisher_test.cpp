// The output frames: field encoding (scaling, SNA where unavailable or not finite, saturation), the E2E
// protection of what reaches the port, and latest-value-wins on a full TX queue.

#include "app/publisher.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "fakes.hpp"

namespace mu::fw {
namespace {

PublishedEstimate valid_estimate() {
  PublishedEstimate e;
  e.status = est::EstimatorStatus::kValid;
  e.estimate_available = true;
  e.mu_peak = 0.8f;
  e.mu_lower = 0.72f;
  e.mu_upper = 0.875f;
  e.road_class = 3;
  e.source = est::EstimateSource::kLongitudinal;
  e.excitation_available = true;
  e.excitation = 0.374f;
  e.wheel_available = {true, true, false, true};
  e.mu_x = {0.81f, 0.79f, 0.5f, 1.2f};
  e.mu_y = {0.6f, 0.61f, 0.5f, 0.62f};
  e.optimal_slip_available = {true, true, false, true};
  e.optimal_slip = {0.17f, 0.16f, 0.1f, 0.15f};
  e.mu_x_opt = 0.79f;
  e.mu_y_opt = 0.12f;
  return e;
}

TEST(PublisherEncoding, RoadFrictionFieldsScaleAsTheMatrixSays) {
  const can::MUE_RoadFriction::Raw raw = encode_road_friction(valid_estimate());
  EXPECT_EQ(raw.MUE_Status, 3u);
  EXPECT_EQ(raw.MUE_MuPeak, 800u);
  EXPECT_EQ(raw.MUE_MuLower, 720u);
  EXPECT_EQ(raw.MUE_MuUpper, 875u);
  EXPECT_EQ(raw.MUE_RoadClass, 3u);
  EXPECT_EQ(raw.MUE_Source, 1u);
  EXPECT_EQ(raw.MUE_Excitation, 37u);  // 37.4 % rounds to 37
}

TEST(PublisherEncoding, UnavailableEstimateIsSnaButStatusAndSourceAreSent) {
  PublishedEstimate e = valid_estimate();
  e.status = est::EstimatorStatus::kNotExcited;
  e.estimate_available = false;
  const can::MUE_RoadFriction::Raw raw = encode_road_friction(e);
  EXPECT_EQ(raw.MUE_Status, 1u);
  EXPECT_EQ(raw.MUE_MuPeak, 2047u);
  EXPECT_EQ(raw.MUE_MuLower, 2047u);
  EXPECT_EQ(raw.MUE_MuUpper, 2047u);
  EXPECT_EQ(raw.MUE_RoadClass, 7u);
  EXPECT_EQ(raw.MUE_Excitation, 37u);
  e.excitation_available = false;
  EXPECT_EQ(encode_road_friction(e).MUE_Excitation, 127u);
}

TEST(PublisherEncoding, NonFiniteValueIsSnaNeverZero) {
  PublishedEstimate e = valid_estimate();
  e.mu_peak = std::numeric_limits<float>::quiet_NaN();
  e.mu_upper = std::numeric_limits<float>::infinity();
  e.mu_x[0] = std::numeric_limits<float>::quiet_NaN();
  e.excitation = std::numeric_limits<float>::quiet_NaN();
  const can::MUE_RoadFriction::Raw raw = encode_road_friction(e);
  EXPECT_EQ(raw.MUE_MuPeak, 2047u);
  EXPECT_EQ(raw.MUE_MuUpper, 2047u);
  EXPECT_EQ(raw.MUE_MuLower, 720u);
  EXPECT_EQ(raw.MUE_Excitation, 127u);
  EXPECT_EQ(encode_wheel_mu_long(e).MUE_MuX_FL, 4095u);
}

TEST(PublisherEncoding, OutOfRangeValuesSaturateBelowTheSnaCode) {
  PublishedEstimate e = valid_estimate();
  e.mu_peak = 3.0f;
  e.mu_lower = -0.2f;
  e.excitation = 1.5f;
  e.mu_x[0] = 9.0f;
  e.optimal_slip[0] = 0.4f;
  e.road_class = 9;  // not a code of the matrix
  const can::MUE_RoadFriction::Raw raw = encode_road_friction(e);
  EXPECT_EQ(raw.MUE_MuPeak, 2046u);
  EXPECT_EQ(raw.MUE_MuLower, 0u);
  EXPECT_EQ(raw.MUE_Excitation, 126u);
  EXPECT_EQ(raw.MUE_RoadClass, 7u);
  EXPECT_EQ(encode_wheel_mu_long(e).MUE_MuX_FL, 4094u);
  EXPECT_EQ(encode_optimal_utilization(e).MUE_OptSlip_FL, 254u);
}

TEST(PublisherEncoding, PerWheelFramesAreSnaForWheelsNotInformed) {
  const PublishedEstimate e = valid_estimate();
  const can::MUE_WheelMuLong::Raw x = encode_wheel_mu_long(e);
  EXPECT_EQ(x.MUE_MuX_FL, 810u);
  EXPECT_EQ(x.MUE_MuX_FR, 790u);
  EXPECT_EQ(x.MUE_MuX_RL, 4095u);
  EXPECT_EQ(x.MUE_MuX_RR, 1200u);
  const can::MUE_WheelMuLat::Raw y = encode_wheel_mu_lat(e);
  EXPECT_EQ(y.MUE_MuY_FL, 600u);
  EXPECT_EQ(y.MUE_MuY_RL, 4095u);
  EXPECT_EQ(y.MUE_MuY_RR, 620u);
  const can::MUE_OptimalUtilization::Raw o = encode_optimal_utilization(e);
  EXPECT_EQ(o.MUE_OptSlip_FL, 170u);
  EXPECT_EQ(o.MUE_OptSlip_RL, 255u);
  EXPECT_EQ(o.MUE_OptSlip_RR, 150u);
  EXPECT_EQ(o.MUE_MuXOpt, 79u);
  EXPECT_EQ(o.MUE_MuYOpt, 12u);
  PublishedEstimate none = e;
  none.estimate_available = false;
  EXPECT_EQ(encode_optimal_utilization(none).MUE_MuXOpt, 255u);
  EXPECT_EQ(encode_optimal_utilization(none).MUE_MuYOpt, 255u);
}

TEST(PublisherEncoding, DiagnosticsCodesCountsAndTimes) {
  DiagnosticsContent c;
  c.rx = {RxCode::kOk,      RxCode::kTimeout, RxCode::kE2eError, RxCode::kInvalidContent,
          RxCode::kTimeout, RxCode::kOk};
  c.filter_resets = 7;
  c.task_overruns = 300;          // saturates at 255
  c.cpu_load_max_permille = 123;  // 12.3 % -> 24.6 half-percent steps -> 25
  c.step_time_max_us = 5000;      // saturates at 4095
  const can::MUE_Diagnostics::Raw raw = encode_diagnostics(c);
  EXPECT_EQ(raw.MUE_Rx_WhlF, 0u);
  EXPECT_EQ(raw.MUE_Rx_WhlR, 1u);
  EXPECT_EQ(raw.MUE_Rx_VDY, 2u);
  EXPECT_EQ(raw.MUE_Rx_SAS, 3u);
  EXPECT_EQ(raw.MUE_Rx_PT, 1u);
  EXPECT_EQ(raw.MUE_Rx_INS, 0u);
  EXPECT_EQ(raw.MUE_FilterResets, 7u);
  EXPECT_EQ(raw.MUE_TaskOverruns, 255u);
  EXPECT_EQ(raw.MUE_CpuLoadMax, 25u);
  EXPECT_EQ(raw.MUE_StepTimeMax, 4095u);
  c.cpu_load_max_permille = 2000;  // 200 % saturates at 127.5 %
  EXPECT_EQ(encode_diagnostics(c).MUE_CpuLoadMax, 255u);
}

class PublisherTest : public ::testing::Test {
 protected:
  test::FakeClock clock;
  test::FakeCanPort port{clock};
  Publisher publisher{port};
};

TEST_F(PublisherTest, FramesCarryIdLengthAndValidE2eWithAnIncrementingCounter) {
  e2e::P1Receiver receiver{can::MUE_RoadFriction::kE2eDataId};
  for (int i = 0; i < 20; ++i) {
    publisher.send(encode_road_friction(valid_estimate()));
  }
  ASSERT_EQ(port.sent().size(), 20u);
  for (std::size_t i = 0; i < port.sent().size(); ++i) {
    const hal::CanFrame& f = port.sent()[i].frame;
    EXPECT_EQ(f.id, 0x300u);
    EXPECT_EQ(f.len, 8u);
    EXPECT_EQ(f.flags, 0u);
    EXPECT_EQ(e2e::p1_counter(f.data.data()), i % 15u);
    const e2e::P1Status status = receiver.check(f.data.data(), f.len);
    EXPECT_EQ(status, i == 0 ? e2e::P1Status::kOkInitial : e2e::P1Status::kOk) << "frame " << i;
    can::MUE_RoadFriction::Raw decoded{};
    ASSERT_EQ(can::MUE_RoadFriction::unpack(decoded, f.data.data(), f.len), 0);
    EXPECT_EQ(decoded.MUE_MuPeak, 800u);
  }
  EXPECT_EQ(publisher.counters().sent, 20u);
}

TEST_F(PublisherTest, EachFrameHasItsOwnDataIdAndCounter) {
  publisher.send(encode_wheel_mu_long(valid_estimate()));
  publisher.send(encode_wheel_mu_lat(valid_estimate()));
  publisher.send(encode_optimal_utilization(valid_estimate()));
  publisher.send(encode_diagnostics(DiagnosticsContent{}));
  publisher.send(encode_wheel_mu_long(valid_estimate()));
  const auto& sent = port.sent();
  ASSERT_EQ(sent.size(), 5u);
  EXPECT_EQ(sent[0].frame.id, 0x301u);
  EXPECT_EQ(sent[1].frame.id, 0x302u);
  EXPECT_EQ(sent[2].frame.id, 0x303u);
  EXPECT_EQ(sent[3].frame.id, 0x310u);
  const std::uint16_t ids[] = {0x301, 0x302, 0x303, 0x310};
  for (std::size_t i = 0; i < 4; ++i) {
    e2e::P1Receiver receiver{ids[i]};
    EXPECT_EQ(receiver.check(sent[i].frame.data.data(), 8), e2e::P1Status::kOkInitial);
    EXPECT_EQ(e2e::p1_counter(sent[i].frame.data.data()), 0u);
  }
  EXPECT_EQ(e2e::p1_counter(sent[4].frame.data.data()), 1u);
}

TEST_F(PublisherTest, FullQueueDropsTheFrameWithoutRetryAndTheReceiverSeesALostFrame) {
  e2e::P1Receiver receiver{can::MUE_RoadFriction::kE2eDataId};
  PublishedEstimate e = valid_estimate();
  publisher.send(encode_road_friction(e));
  port.set_tx_result(hal::TxResult::kOverrun);
  e.mu_peak = 0.5f;
  publisher.send(encode_road_friction(e));
  EXPECT_EQ(publisher.counters().overruns, 1u);
  EXPECT_EQ(port.sent().size(), 1u);  // one transmit call per cycle, nothing queued
  port.set_tx_result(hal::TxResult::kOk);
  e.mu_peak = 0.3f;
  publisher.send(encode_road_friction(e));
  ASSERT_EQ(port.sent().size(), 2u);
  EXPECT_EQ(receiver.check(port.sent()[0].frame.data.data(), 8), e2e::P1Status::kOkInitial);
  EXPECT_EQ(receiver.check(port.sent()[1].frame.data.data(), 8), e2e::P1Status::kOkLost);
  can::MUE_RoadFriction::Raw decoded{};
  can::MUE_RoadFriction::unpack(decoded, port.sent()[1].frame.data.data(), 8);
  EXPECT_EQ(decoded.MUE_MuPeak, 300u);  // the newest value, not the dropped one
}

TEST_F(PublisherTest, BusOffAndErrorsAreCountedApart) {
  port.set_tx_result(hal::TxResult::kBusOff);
  publisher.send(encode_diagnostics(DiagnosticsContent{}));
  port.set_tx_result(hal::TxResult::kError);
  publisher.send(encode_diagnostics(DiagnosticsContent{}));
  EXPECT_EQ(publisher.counters().bus_off, 1u);
  EXPECT_EQ(publisher.counters().errors, 1u);
  EXPECT_EQ(publisher.counters().sent, 0u);
}

}  // namespace
}  // namespace mu::fw
