// The whole ECU on a simulated clock, fed with frames encoded through the codec: output cycle timing and
// E2E, every degraded-mode row of the README "Degraded modes" table as seen on the bus, scheduler faults in
// MUE_Diagnostics, and a straight drive followed by braking.

#include "app/ecu.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "fakes.hpp"
#include "frames.hpp"

namespace mu::fw {
namespace {

using test::InputStream;
using test::VehicleSignals;

constexpr std::int64_t kStartUs = 5000000;  // the clock does not start at 0
constexpr std::uint16_t kMuSna = 2047;

struct Decoded {
  std::int64_t t_ms;  // since start
  can::MUE_RoadFriction::Raw road{};
  can::MUE_Diagnostics::Raw diag{};
};

// Deterministic noise of up to 2 LSB: a signal frozen bit-for-bit while driving is rejected by the
// estimator's plausibility guard, as it should be.
class Dither {
 public:
  double next(double lsb) {
    state_ = state_ * 1103515245u + 12345u;
    return (static_cast<double>((state_ >> 16) % 5u) - 2.0) * lsb;
  }

 private:
  std::uint32_t state_ = 1;
};

// Sensor values with a few LSB of noise, as real sensors have.
VehicleSignals with_noise(const VehicleSignals& clean, Dither& dither) {
  VehicleSignals s = clean;
  for (double& speed : s.wheel_speed_kmh) {
    speed += dither.next(0.01);
  }
  s.yaw_rate_deg_s += dither.next(0.005);
  s.lat_accel += dither.next(0.001);
  s.long_accel += dither.next(0.001);
  return s;
}

class EcuHarness {
 public:
  explicit EcuHarness(const est::Calibration<float>& calibration = est::Calibration<float>{})
      : ecu(std::make_unique<Ecu>(port, clock, cycles, calibration)) {
    clock.set(kStartUs);
  }

  // One millisecond: input frames arrive at 5 ms past each 10 ms (while `inputs_on`), then the tick.
  void step_ms() {
    const std::int64_t t_ms = now_ms();
    if (inputs_on && t_ms % 10 == 5) {
      for (const hal::CanFrame& frame : stream.frames(with_noise(signals, dither))) {
        if (frame.id != withheld_id) {
          port.push(frame);
        }
      }
    }
    ecu->tick();
    clock.advance(1000);
  }
  void run_ms(std::int64_t ms) {
    for (std::int64_t i = 0; i < ms; ++i) {
      step_ms();
    }
  }
  std::int64_t now_ms() const { return (clock.now_us() - kStartUs) / 1000; }

  std::vector<test::SentFrame> sent(std::uint32_t id) const {
    std::vector<test::SentFrame> frames;
    for (const test::SentFrame& f : port.sent()) {
      if (f.frame.id == id) {
        frames.push_back(f);
      }
    }
    return frames;
  }
  can::MUE_RoadFriction::Raw last_road() const {
    const auto frames = sent(can::MUE_RoadFriction::kFrameId);
    can::MUE_RoadFriction::Raw raw{};
    EXPECT_FALSE(frames.empty());
    if (!frames.empty()) {
      can::MUE_RoadFriction::unpack(raw, frames.back().frame.data.data(), 8);
    }
    return raw;
  }
  can::MUE_Diagnostics::Raw last_diag() const {
    const auto frames = sent(can::MUE_Diagnostics::kFrameId);
    can::MUE_Diagnostics::Raw raw{};
    EXPECT_FALSE(frames.empty());
    if (!frames.empty()) {
      can::MUE_Diagnostics::unpack(raw, frames.back().frame.data.data(), 8);
    }
    return raw;
  }
  // Runs to just after the next MUE_Diagnostics frame (sent at 9 ms past each 100 ms).
  can::MUE_Diagnostics::Raw next_diag() {
    const std::size_t before = sent(can::MUE_Diagnostics::kFrameId).size();
    while (sent(can::MUE_Diagnostics::kFrameId).size() == before) {
      step_ms();
    }
    return last_diag();
  }

  test::FakeClock clock;
  test::FakeCycleCounter cycles;
  test::FakeCanPort port{clock};
  std::unique_ptr<Ecu> ecu;
  InputStream stream;
  VehicleSignals signals;
  Dither dither;
  bool inputs_on = true;
  std::uint32_t withheld_id = 0;  // an input frame that never goes on the bus (0: none)
};

std::uint8_t status_of(const can::MUE_RoadFriction::Raw& raw) { return raw.MUE_Status; }
constexpr std::uint8_t kInit = 0, kNotExcited = 1, kConverging = 2, kValid = 3, kDegraded = 4, kFault = 5;

// ---- output timing and protection ----

TEST(EcuOutputs, EveryFrameAtItsCycleWithValidE2eAndIncrementingCounters) {
  EcuHarness h;
  h.run_ms(1000);
  struct Expected {
    std::uint32_t id;
    std::int64_t cycle_ms;
    std::int64_t first_ms;
  };
  for (const Expected& e : {Expected{0x300, 10, 1}, Expected{0x301, 20, 3}, Expected{0x302, 20, 5},
                            Expected{0x303, 20, 7}, Expected{0x310, 100, 9}}) {
    const auto frames = h.sent(e.id);
    ASSERT_EQ(static_cast<std::int64_t>(frames.size()), 1000 / e.cycle_ms) << std::hex << e.id;
    e2e::P1Receiver receiver{static_cast<std::uint16_t>(e.id)};
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(frames[i].time_us - kStartUs,
                (e.first_ms + static_cast<std::int64_t>(i) * e.cycle_ms) * 1000);
      EXPECT_EQ(frames[i].frame.len, 8u);
      EXPECT_EQ(e2e::p1_counter(frames[i].frame.data.data()), i % 15u);
      const e2e::P1Status status = receiver.check(frames[i].frame.data.data(), 8);
      EXPECT_TRUE(status == (i == 0 ? e2e::P1Status::kOkInitial : e2e::P1Status::kOk))
          << e2e::to_string(status);
    }
  }
}

TEST(EcuOutputs, TransmitOverrunIsCountedAndTheNextCycleSendsAgain) {
  EcuHarness h;
  h.run_ms(100);
  h.port.set_tx_result(hal::TxResult::kOverrun);
  h.run_ms(10);
  h.port.set_tx_result(hal::TxResult::kOk);
  h.run_ms(10);
  EXPECT_GE(h.ecu->diagnostics().tx.overruns, 1u);
  const auto frames = h.sent(0x300);
  ASSERT_GE(frames.size(), 11u);
  e2e::P1Receiver receiver{0x300};
  static_cast<void>(receiver.check(frames[9].frame.data.data(), 8));
  EXPECT_EQ(receiver.check(frames[10].frame.data.data(), 8), e2e::P1Status::kOkLost);
  EXPECT_EQ(frames[10].time_us - frames[9].time_us, 20000);
}

TEST(EcuInputs, ADrainTakesAtMost32FramesAndCountsForeignOnes) {
  EcuHarness h;
  h.inputs_on = false;
  hal::CanFrame foreign{};
  foreign.id = 0x555;
  foreign.len = 8;
  for (int i = 0; i < 100; ++i) {
    h.port.push(foreign);
  }
  h.step_ms();  // tick 0: the drain, then the estimator task refreshes the diagnostics
  EXPECT_EQ(h.port.pending(), 100u - Ecu::kMaxFramesPerDrain);
  EXPECT_EQ(h.ecu->diagnostics().drain_limit_hits, 1u);
  EXPECT_EQ(h.ecu->diagnostics().ignored_frames, static_cast<std::uint32_t>(Ecu::kMaxFramesPerDrain));
  h.run_ms(10);
  EXPECT_EQ(h.port.pending(), 0u);
  EXPECT_EQ(h.ecu->diagnostics().ignored_frames, 100u);
}

// ---- start-up ----

TEST(EcuStartup, InitWithSnaEstimateBeforeTheInputsArrive) {
  EcuHarness h;
  h.inputs_on = false;
  h.run_ms(150);
  const can::MUE_RoadFriction::Raw road = h.last_road();
  EXPECT_EQ(status_of(road), kInit);
  EXPECT_EQ(road.MUE_MuPeak, kMuSna);
  EXPECT_EQ(road.MUE_Excitation, 127u);
  const can::MUE_Diagnostics::Raw diag = h.last_diag();  // sent at 109 ms: first-reception window open
  EXPECT_EQ(diag.MUE_Rx_WhlF, 0u);
  EXPECT_EQ(diag.MUE_Rx_SAS, 0u);
}

TEST(EcuStartup, RequiredFramesMissingAfter200MsIsDegradedWithTimeoutCodes) {
  EcuHarness h;
  h.inputs_on = false;
  h.run_ms(220);
  const can::MUE_RoadFriction::Raw road = h.last_road();
  EXPECT_EQ(status_of(road), kDegraded);
  EXPECT_EQ(road.MUE_MuPeak, kMuSna);
  const can::MUE_Diagnostics::Raw diag = h.last_diag();  // sent at 209 ms
  EXPECT_EQ(diag.MUE_Rx_WhlF, 1u);
  EXPECT_EQ(diag.MUE_Rx_WhlR, 1u);
  EXPECT_EQ(diag.MUE_Rx_VDY, 1u);
  EXPECT_EQ(diag.MUE_Rx_SAS, 1u);
  EXPECT_EQ(diag.MUE_Rx_PT, 1u);
  EXPECT_EQ(diag.MUE_Rx_INS, 1u);
  EXPECT_EQ(h.ecu->diagnostics().rx[0].counters.timeouts, 1u);
}

// Row 3 for one frame: the front wheel pair alone would let the estimator run, but a frame absent from
// the start is a configuration fault, not a dropout (a log without 0x0B1 used to reach Valid).
TEST(EcuStartup, OneRequiredFrameNeverReceivedIsDegradedUntilItComes) {
  EcuHarness h;
  h.withheld_id = can::ESC_WheelSpeeds_R::kFrameId;
  h.run_ms(1000);
  const can::MUE_RoadFriction::Raw road = h.last_road();
  EXPECT_EQ(status_of(road), kDegraded);
  EXPECT_EQ(road.MUE_MuPeak, kMuSna);
  EXPECT_EQ(h.ecu->diagnostics().estimator_steps, 0u);
  const can::MUE_Diagnostics::Raw diag = h.next_diag();
  EXPECT_EQ(diag.MUE_Rx_WhlR, 1u);
  EXPECT_EQ(diag.MUE_Rx_WhlF, 0u);
  EXPECT_EQ(diag.MUE_Rx_VDY, 0u);

  h.withheld_id = 0;
  h.run_ms(200);
  EXPECT_NE(status_of(h.last_road()), kDegraded);
  EXPECT_GT(h.ecu->diagnostics().estimator_steps, 0u);
}

TEST(EcuStartup, RejectedCalibrationIsFaultWhileAllFramesAreStillSent) {
  est::Calibration<float> bad;
  bad.vehicle.mass = -1.0f;
  EcuHarness h{bad};
  h.run_ms(500);
  EXPECT_EQ(h.ecu->diagnostics().calibration_error, est::CalibrationError::kVehicleMass);
  for (const test::SentFrame& f : h.sent(0x300)) {
    can::MUE_RoadFriction::Raw raw{};
    can::MUE_RoadFriction::unpack(raw, f.frame.data.data(), 8);
    EXPECT_EQ(raw.MUE_Status, kFault);
    EXPECT_EQ(raw.MUE_MuPeak, kMuSna);
    EXPECT_EQ(raw.MUE_Excitation, 127u);
  }
  EXPECT_EQ(h.sent(0x301).size(), 25u);
  EXPECT_EQ(h.sent(0x310).size(), 5u);
  EXPECT_EQ(h.last_diag().MUE_Rx_VDY, 0u);  // reception is monitored all the same
  EXPECT_EQ(h.ecu->diagnostics().estimator_steps, 0u);
}

// ---- degraded modes while driving ----

class EcuDriving : public ::testing::Test {
 protected:
  void SetUp() override {
    h.signals.ins_vx = 20.0;
    h.run_ms(600);
    ASSERT_EQ(h.ecu->diagnostics().status, est::EstimatorStatus::kNotExcited);
    h.next_diag();  // start each test with a fresh diagnostics window
  }
  EcuHarness h;
};

TEST_F(EcuDriving, SteadyStraightDriveIsNotExcitedWithSnaEstimate) {
  const can::MUE_RoadFriction::Raw road = h.last_road();
  EXPECT_EQ(status_of(road), kNotExcited);
  EXPECT_EQ(road.MUE_MuPeak, kMuSna);
  EXPECT_EQ(road.MUE_RoadClass, 7u);
  EXPECT_LE(road.MUE_Excitation, 5u);
  const can::MUE_Diagnostics::Raw diag = h.last_diag();
  EXPECT_EQ(diag.MUE_Rx_WhlF + diag.MUE_Rx_WhlR + diag.MUE_Rx_VDY + diag.MUE_Rx_SAS + diag.MUE_Rx_PT +
                diag.MUE_Rx_INS,
            0);
}

TEST_F(EcuDriving, VehicleDynamicsTimeoutIsDegradedAndRecovers) {
  h.stream.enabled[InputStream::kDynamics] = false;
  h.run_ms(40);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);  // 40 ms without the frame: last values still held
  h.run_ms(30);
  EXPECT_EQ(status_of(h.last_road()), kDegraded);
  EXPECT_EQ(h.next_diag().MUE_Rx_VDY, 1u);
  h.stream.enabled[InputStream::kDynamics] = true;
  h.run_ms(30);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
  h.next_diag();  // the window that saw the recovery still reports the timeout
  EXPECT_EQ(h.next_diag().MUE_Rx_VDY, 0u);
}

TEST_F(EcuDriving, UncalibratedSteeringIsDegradedWithInvalidContent) {
  h.signals.sas_calibrated = 0;
  h.run_ms(20);
  EXPECT_EQ(status_of(h.last_road()), kDegraded);
  EXPECT_EQ(h.next_diag().MUE_Rx_SAS, 3u);
  h.signals.sas_calibrated = 1;
  h.run_ms(20);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
}

TEST_F(EcuDriving, YawRateQualifierZeroIsDegraded) {
  h.signals.yaw_rate_qbit = 0;
  h.run_ms(20);
  EXPECT_EQ(status_of(h.last_road()), kDegraded);
  EXPECT_EQ(h.next_diag().MUE_Rx_VDY, 3u);
}

TEST_F(EcuDriving, LongitudinalAccelerationSnaIsDegraded) {
  // SNA is a raw code the codec never produces from a physical value: these frames are written raw, in
  // place of the genuine ones, until the next MUE_Diagnostics.
  h.stream.enabled[InputStream::kDynamics] = false;
  std::uint8_t counter = h.stream.last_counter(InputStream::kDynamics);
  for (int i = 0; i < 10; ++i) {
    auto raw = test::dynamics_raw(h.signals);
    raw.VDY_LongAccel = can::ESC_VehicleDynamics::VDY_LongAccel::kSna;
    counter = static_cast<std::uint8_t>((counter + 1u) % 15u);
    h.port.push(test::make_frame<can::ESC_VehicleDynamics>(raw, counter));
    h.run_ms(10);
  }
  EXPECT_EQ(status_of(h.last_road()), kDegraded);
  EXPECT_EQ(h.last_diag().MUE_Rx_VDY, 3u);
}

TEST_F(EcuDriving, OneWheelUnusableKeepsTheEstimatorRunning) {
  h.signals.wheel_qf[1] = 2;
  h.run_ms(50);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
  EXPECT_EQ(h.next_diag().MUE_Rx_WhlF, 3u);
}

TEST_F(EcuDriving, WheelDirectionSnaMakesOnlyThatWheelUnusable) {
  h.signals.wheel_direction[3] = 3;
  h.run_ms(50);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
  EXPECT_EQ(h.next_diag().MUE_Rx_WhlR, 3u);
}

TEST_F(EcuDriving, ThreeWheelsUnusableIsDegraded) {
  h.stream.enabled[InputStream::kFront] = false;
  h.signals.wheel_qf[2] = 0;
  h.run_ms(40);
  EXPECT_NE(status_of(h.last_road()), kDegraded);  // RR, and the front values held until the timeout
  h.run_ms(30);
  EXPECT_EQ(status_of(h.last_road()), kDegraded);  // RR alone
  const can::MUE_Diagnostics::Raw diag = h.next_diag();
  EXPECT_EQ(diag.MUE_Rx_WhlF, 1u);
  EXPECT_EQ(diag.MUE_Rx_WhlR, 3u);
}

TEST_F(EcuDriving, OptionalFramesMissingDoNotDegrade) {
  h.stream.enabled[InputStream::kTorques] = false;
  h.stream.enabled[InputStream::kIns] = false;
  h.run_ms(200);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
  const can::MUE_Diagnostics::Raw diag = h.next_diag();
  EXPECT_EQ(diag.MUE_Rx_PT, 1u);
  EXPECT_EQ(diag.MUE_Rx_INS, 1u);
  EXPECT_EQ(diag.MUE_Rx_VDY, 0u);
}

TEST(EcuOptionalFrames, NeverPresentOptionalFramesDoNotDelayTheStart) {
  EcuHarness h;
  h.stream.enabled[InputStream::kTorques] = false;
  h.stream.enabled[InputStream::kIns] = false;
  h.run_ms(100);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
  EXPECT_GT(h.ecu->diagnostics().estimator_steps, 0u);
}

// The three faults the HIL test injects with cansend, each visible in the next MUE_Diagnostics.
TEST_F(EcuDriving, InjectedBadCrcFrameIsReportedOnceAndChangesNothingElse) {
  h.run_ms(2);
  hal::CanFrame bad = test::make_frame<can::ESC_VehicleDynamics>(test::dynamics_raw(h.signals), 7);
  bad.data[0] = static_cast<std::uint8_t>(bad.data[0] ^ 0x5Au);
  h.port.push(bad);
  const can::MUE_Diagnostics::Raw diag = h.next_diag();
  EXPECT_EQ(diag.MUE_Rx_VDY, 2u);
  EXPECT_EQ(diag.MUE_Rx_WhlF, 0u);
  EXPECT_EQ(h.ecu->diagnostics().rx[index_of(InputFrame::kVehicleDynamics)].counters.wrong_crc, 1u);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
  EXPECT_EQ(h.next_diag().MUE_Rx_VDY, 0u);
}

TEST_F(EcuDriving, InjectedStaleCounterFrameIsReported) {
  // The genuine steering frame came 5 ms ago; a copy of it with its counter is a repeat.
  const std::uint8_t stale = h.stream.last_counter(InputStream::kSteering);
  h.port.push(test::make_frame<can::SAS_SteeringWheel>(test::steering_raw(h.signals), stale));
  const can::MUE_Diagnostics::Raw diag = h.next_diag();
  EXPECT_EQ(diag.MUE_Rx_SAS, 2u);
  EXPECT_EQ(diag.MUE_Rx_VDY, 0u);
  EXPECT_EQ(h.ecu->diagnostics().rx[index_of(InputFrame::kSteering)].counters.repeated, 1u);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
}

// A steering sensor stuck on one frame (same counter, same content) for 1 s: every copy is a repeat, the
// frame times out after 5 cycles and stays timed out until the sender counts again. Before, each timeout
// reset the receiver, the next copy was taken as a restart, and the status flapped Valid/Degraded.
TEST_F(EcuDriving, AStuckSteeringSenderIsDegradedUntilItCountsAgain) {
  h.stream.enabled[InputStream::kSteering] = false;
  const std::uint8_t stuck = h.stream.last_counter(InputStream::kSteering);
  const hal::CanFrame copy = test::make_frame<can::SAS_SteeringWheel>(test::steering_raw(h.signals), stuck);
  int degraded = 0;
  int checked = 0;
  for (int ms = 0; ms < 1000; ++ms) {
    if (ms % 20 == 0) {
      h.port.push(copy);
    }
    h.step_ms();
    if (ms >= 120 && ms % 10 == 5) {
      ++checked;
      degraded += status_of(h.last_road()) == kDegraded ? 1 : 0;
    }
  }
  EXPECT_EQ(degraded, checked);
  EXPECT_EQ(h.next_diag().MUE_Rx_SAS, 1u);
  h.stream.enabled[InputStream::kSteering] = true;
  h.run_ms(60);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);
}

// Values that pass the frame's content check but not the estimator's plausibility guard make the step
// Degraded, and the frame that carried them reports invalid content (MUE_Rx_* = 3), as the degraded-mode
// table says.
TEST_F(EcuDriving, ImplausibleValuesAreDegradedWithInvalidContentOfTheirFrame) {
  h.signals.yaw_rate_deg_s = 163.0;  // beyond max_abs_yaw_rate, 143 deg/s
  h.run_ms(30);
  EXPECT_EQ(status_of(h.last_road()), kDegraded);
  can::MUE_Diagnostics::Raw diag = h.next_diag();
  EXPECT_EQ(diag.MUE_Rx_VDY, 3u);
  EXPECT_EQ(diag.MUE_Rx_SAS, 0u);
  h.signals.yaw_rate_deg_s = 0.0;
  h.signals.steering_deg = 3000.0;  // beyond max_abs_steer, 720 deg
  h.run_ms(30);
  EXPECT_EQ(status_of(h.last_road()), kDegraded);
  h.next_diag();  // the window that saw the yaw rate's return
  diag = h.next_diag();
  EXPECT_EQ(diag.MUE_Rx_SAS, 3u);
  EXPECT_EQ(diag.MUE_Rx_VDY, 0u);
}

TEST_F(EcuDriving, InjectedSnaFrameIsReportedAsInvalidContent) {
  auto raw = test::front_raw(h.signals);
  raw.WhlSpd_FL = can::ESC_WheelSpeeds_F::WhlSpd_FL::kSna;
  // The injector continues the genuine counter; the genuine frame after it becomes a repeat.
  const std::uint8_t next =
      static_cast<std::uint8_t>((h.stream.last_counter(InputStream::kFront) + 1u) % 15u);
  h.port.push(test::make_frame<can::ESC_WheelSpeeds_F>(raw, next));
  const can::MUE_Diagnostics::Raw diag = h.next_diag();
  EXPECT_EQ(diag.MUE_Rx_WhlF, 3u);
  const RxCounters& c = h.ecu->diagnostics().rx[index_of(InputFrame::kWheelsFront)].counters;
  EXPECT_EQ(c.invalid_content, 1u);
  EXPECT_EQ(c.repeated, 1u);
  EXPECT_EQ(status_of(h.last_road()), kNotExcited);  // three wheels are enough
}

TEST_F(EcuDriving, PersistentCrcErrorsTimeOutLikeSilence) {
  h.stream.enabled[InputStream::kDynamics] = false;
  for (int i = 0; i < 8; ++i) {
    hal::CanFrame bad = test::make_frame<can::ESC_VehicleDynamics>(test::dynamics_raw(h.signals),
                                                                   static_cast<std::uint8_t>(i));
    bad.data[3] = static_cast<std::uint8_t>(bad.data[3] ^ 0x01u);
    h.port.push(bad);
    h.run_ms(10);
  }
  EXPECT_EQ(status_of(h.last_road()), kDegraded);
  EXPECT_EQ(h.next_diag().MUE_Rx_VDY, 1u);
}

// ---- scheduler faults on the bus ----

TEST(EcuTiming, StallIsCountedInTaskOverrunsWithoutACatchUpBurst) {
  EcuHarness h;
  h.run_ms(300);
  EXPECT_EQ(h.last_diag().MUE_TaskOverruns, 0u);
  const std::size_t before = h.port.sent().size();
  h.clock.advance(35000);  // the host did not call tick() for 35 ms
  h.step_ms();
  EXPECT_LE(h.port.sent().size() - before, 1u);  // at most the one frame due at this tick
  EXPECT_EQ(h.next_diag().MUE_TaskOverruns, 1u);
  EXPECT_EQ(h.ecu->diagnostics().scheduler.stalls, 1u);
  EXPECT_EQ(h.ecu->diagnostics().scheduler.skipped_ticks, 35u);
}

// A tick that runs late takes the frames stamped up to its grid point; one that arrived while it was late
// waits for the next tick, so the estimator step of a late tick reads what an on-time step would have.
TEST(EcuTiming, AFrameArrivingWhileATickIsLateWaitsForTheNextTick) {
  EcuHarness h;
  h.inputs_on = false;
  h.run_ms(10);  // ticks 0..9; the clock is on tick 10's grid point, an estimator tick
  const std::int64_t grid_us = h.clock.now_us();
  hal::CanFrame foreign{};
  foreign.id = 0x555;
  foreign.len = 8;
  h.port.push(foreign);  // stamped on the grid point
  h.clock.advance(600);
  h.port.push(foreign);  // stamped while the tick is 600 us late
  h.ecu->tick(grid_us);
  EXPECT_EQ(h.ecu->diagnostics().ignored_frames, 1u);
  h.clock.set(grid_us + 1000);
  h.run_ms(10);  // ticks 11..20
  EXPECT_EQ(h.ecu->diagnostics().ignored_frames, 2u);
  EXPECT_EQ(h.ecu->diagnostics().scheduler.repeated_calls, 0u);
  EXPECT_EQ(h.ecu->diagnostics().scheduler.skipped_ticks, 0u);
}

// A port that stamps a frame when it hands it over (the slcan port parses its UART in receive()) gives
// stamps after the drain began: such a frame was waiting before the tick and is taken at once, so a late
// tick does not hold back a polled port's frames one by one.
TEST(EcuTiming, AFrameStampedAfterTheDrainBeganIsTakenAtOnce) {
  EcuHarness h;
  h.inputs_on = false;
  h.run_ms(10);
  const std::int64_t grid_us = h.clock.now_us();
  hal::CanFrame foreign{};
  foreign.id = 0x555;
  foreign.len = 8;
  h.clock.set(grid_us + 800);
  h.port.push(foreign);
  h.port.push(foreign);
  h.clock.set(grid_us + 600);  // the drain begins before the port stamped them
  h.ecu->tick(grid_us);
  EXPECT_EQ(h.ecu->diagnostics().ignored_frames, 2u);
}

TEST(EcuTiming, SlowTicksShowAsOverrunsStepTimeAndLoad) {
  EcuHarness h;
  h.cycles.set_per_read(400);  // every cycle-counter read is 400 us after the previous one
  h.run_ms(300);
  const can::MUE_Diagnostics::Raw diag = h.last_diag();
  EXPECT_EQ(diag.MUE_StepTimeMax, 400u);  // one read between the start and the end of the step
  EXPECT_GT(diag.MUE_TaskOverruns, 0u);
  EXPECT_GT(diag.MUE_CpuLoadMax, 0u);
  EXPECT_EQ(h.ecu->diagnostics().step_time_max_us, 400u);
  EXPECT_GT(h.ecu->diagnostics().scheduler.tick_overruns, 0u);
}

// ---- a drive: straight at 72 km/h, then braking ----

TEST(EcuDrive, StraightDriveThenBrakingGivesSnaFirstThenAPlausibleEstimate) {
  EcuHarness h;
  // Without PT_WheelTorques (optional): a brake torque consistent with the slips below would need the
  // tyre model, and a zero torque while braking would contradict the accelerations.
  h.stream.enabled[InputStream::kTorques] = false;
  constexpr double kBrakeStartS = 3.0;
  constexpr double kBrakeDecel = 6.0;
  constexpr double kEndS = 5.0;
  while (h.now_ms() < static_cast<std::int64_t>(kEndS * 1000)) {
    const double t = static_cast<double>(h.now_ms()) / 1000.0;
    const bool braking = t >= kBrakeStartS;
    const double v = braking ? 20.0 - kBrakeDecel * (t - kBrakeStartS) : 20.0;
    VehicleSignals& s = h.signals;
    for (std::size_t w = 0; w < 4; ++w) {
      const double slip = braking ? (w < 2 ? -0.04 : -0.02) : 0.0;
      s.wheel_speed_kmh[w] = v * (1.0 + slip) * 3.6;
    }
    s.long_accel = braking ? -kBrakeDecel : 0.0;
    s.ins_vx = v;
    h.step_ms();
  }

  int estimates_after_braking = 0;
  for (const test::SentFrame& f : h.sent(0x300)) {
    can::MUE_RoadFriction::Raw raw{};
    ASSERT_EQ(can::MUE_RoadFriction::unpack(raw, f.frame.data.data(), 8), 0);
    const double t = static_cast<double>(f.time_us - kStartUs) / 1e6;
    EXPECT_NE(raw.MUE_Status, kDegraded) << "t = " << t;
    EXPECT_NE(raw.MUE_Status, kFault) << "t = " << t;
    if (t < kBrakeStartS) {
      EXPECT_TRUE(raw.MUE_Status == kInit || raw.MUE_Status == kNotExcited) << "t = " << t;
      EXPECT_EQ(raw.MUE_MuPeak, kMuSna) << "t = " << t;
      continue;
    }
    if (t < kBrakeStartS + 0.5 || raw.MUE_MuPeak == kMuSna) {
      continue;
    }
    ++estimates_after_braking;
    EXPECT_TRUE(raw.MUE_Status == kConverging || raw.MUE_Status == kValid) << "t = " << t;
    EXPECT_LE(raw.MUE_MuLower, raw.MUE_MuPeak);
    EXPECT_LE(raw.MUE_MuPeak, raw.MUE_MuUpper);
    EXPECT_GE(raw.MUE_MuPeak, 200u) << "t = " << t;   // 0.2: no typical road below snow's ~0.3 peak
    EXPECT_LE(raw.MUE_MuPeak, 1500u) << "t = " << t;  // 1.5: the state box of the filter
    EXPECT_GT(raw.MUE_Excitation, 5u) << "t = " << t;
    EXPECT_NE(raw.MUE_RoadClass, 7u);
  }
  // From 0.5 s after the brake onset to the end, most of the 150 frames must carry an estimate.
  EXPECT_GE(estimates_after_braking, 100);
}

}  // namespace
}  // namespace mu::fw
