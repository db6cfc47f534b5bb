// Fault decisions and the bus log: windows, targets and probabilities of the injector, flood timing and
// identifiers, log ordering, dropped frames, the single backwards timestamp and the fault CSV format.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sensors/bus_log.hpp"
#include "sensors/fault_plan.hpp"
#include "simio_test_support.hpp"

namespace mu::sim {
namespace {

FaultSpec window(FaultKind kind, std::int64_t start_us, std::int64_t end_us, std::uint32_t mask) {
  FaultSpec spec;
  spec.kind = kind;
  spec.start_us = start_us;
  spec.end_us = end_us;
  spec.message_mask = mask;
  return spec;
}

hal::CanFrame frame_with_id(std::uint32_t id, std::uint8_t first_byte = 0) {
  hal::CanFrame frame{};
  frame.id = id;
  frame.len = 8;
  frame.data[0] = first_byte;
  return frame;
}

TEST(FaultKindNames, RoundTrip) {
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    const auto kind = static_cast<FaultKind>(i);
    FaultKind parsed{};
    ASSERT_TRUE(fault_kind_from_name(fault_kind_name(kind), parsed));
    EXPECT_EQ(parsed, kind);
  }
  FaultKind unused{};
  EXPECT_FALSE(fault_kind_from_name("crc", unused));
  EXPECT_STREQ(fault_kind_name(FaultKind::kBadCrc), "bad_crc");
}

TEST(FaultInjector, AppliesOnlyInsideTheWindowAndToTheTargets) {
  FaultInjector injector(
      {window(FaultKind::kDrop, 100000, 200000, message_bit(InputMessage::kWheelSpeedsRear))}, 1U);
  for (std::int64_t t = 0; t < 300000; t += 10000) {
    const bool inside = t >= 100000 && t < 200000;
    EXPECT_EQ(injector.decide(InputMessage::kWheelSpeedsRear, t).drop, inside) << t;
    EXPECT_FALSE(injector.decide(InputMessage::kWheelSpeedsFront, t).drop) << t;
  }
}

TEST(FaultInjector, EachKindSetsItsCorruptionAndNote) {
  const std::uint32_t mask = message_bit(InputMessage::kVehicleDynamics);
  FaultSpec jump = window(FaultKind::kJumpingCounter, 0, 10, mask);
  jump.counter_delta = 7;
  FaultSpec jitter = window(FaultKind::kTimestampJitter, 0, 10, mask);
  jitter.jitter_us = 3000;
  FaultInjector injector(
      {window(FaultKind::kBadCrc, 0, 10, mask), jump, window(FaultKind::kSna, 0, 10, mask),
       window(FaultKind::kOutOfRange, 0, 10, mask), window(FaultKind::kDegradedQuality, 0, 10, mask), jitter},
      3U);
  const FrameFaults faults = injector.decide(InputMessage::kVehicleDynamics, 0);
  EXPECT_FALSE(faults.drop);
  EXPECT_NE(faults.corruption.crc_xor, 0U);
  EXPECT_EQ(faults.corruption.counter, CounterMode::kJump);
  EXPECT_EQ(faults.corruption.counter_delta, 7U);
  EXPECT_TRUE(faults.corruption.signals_sna);
  EXPECT_TRUE(faults.corruption.signals_out_of_range);
  EXPECT_TRUE(faults.corruption.quality_degraded);
  EXPECT_GE(faults.extra_delay_us, 0);
  EXPECT_LE(faults.extra_delay_us, 3000);
  ASSERT_EQ(faults.notes.size(), 6U);
  EXPECT_EQ(faults.notes[0].kind, FaultKind::kBadCrc);
  EXPECT_EQ(faults.notes[0].detail, faults.corruption.crc_xor);
  EXPECT_EQ(faults.notes[1].detail, 7);
  EXPECT_EQ(faults.notes[5].kind, FaultKind::kTimestampJitter);
  EXPECT_EQ(faults.notes[5].detail, faults.extra_delay_us);
}

TEST(FaultInjector, ProbabilityThinsTheWindow) {
  FaultSpec spec =
      window(FaultKind::kRepeatedCounter, 0, 1000000000, message_bit(InputMessage::kSteeringWheel));
  spec.probability = 0.3;
  FaultInjector injector({spec}, 8U);
  int hits = 0;
  constexpr int kFrames = 20000;
  for (int k = 0; k < kFrames; ++k) {
    hits += injector.decide(InputMessage::kSteeringWheel, k * 10000).corruption.counter ==
            CounterMode::kRepeatLast;
  }
  // Binomial standard error sqrt(0.21 / n) = 0.0032.
  EXPECT_NEAR(static_cast<double>(hits) / kFrames, 0.3, 0.016);
}

TEST(FaultInjector, FloodRunsThroughItsIdentifiersAtItsRate) {
  FaultSpec flood = window(FaultKind::kFlood, 1000000, 2000000, 0);
  flood.flood_rate_hz = 2000.0;
  flood.flood_first_id = 0x100;
  flood.flood_last_id = 0x1FF;
  FaultInjector injector({flood}, 4U);
  std::vector<FloodFrame> frames;
  for (std::int64_t t = 0; t < 3000000; t += 1000) {
    injector.flood_frames(t + 1000, frames);
  }
  ASSERT_EQ(frames.size(), 2000U);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].time_us, 1000000 + static_cast<std::int64_t>(i) * 500);
    EXPECT_EQ(frames[i].frame.id, 0x100U + i % 256U);
    EXPECT_EQ(frames[i].frame.len, 8U);
  }
  EXPECT_NE(frames[0].frame.data, frames[1].frame.data);
}

TEST(FaultInjector, BackwardsTimestampsAreListedInTimeOrder) {
  FaultSpec late = window(FaultKind::kBackwardsTimestamp, 5000000, 0, 0);
  late.backwards_step_us = 3000;
  FaultSpec early = window(FaultKind::kBackwardsTimestamp, 2000000, 0, 0);
  FaultInjector injector({late, early, window(FaultKind::kDrop, 0, 1, 1)}, 1U);
  const auto backwards = injector.backwards_timestamps();
  ASSERT_EQ(backwards.size(), 2U);
  EXPECT_EQ(backwards[0].time_us, 2000000);
  EXPECT_EQ(backwards[1].time_us, 5000000);
  EXPECT_EQ(backwards[1].step_us, 3000);
}

TEST(BusLog, WritesFramesInTimestampOrderAsCandumpLines) {
  test::StringSink log;
  test::StringSink csv;
  BusLog bus(log, csv, {});
  bus.submit(2500, frame_with_id(0x0C0, 2), {});
  bus.submit(1200, frame_with_id(0x0B0, 1), {});
  bus.submit(2500, frame_with_id(0x0B1, 3), {});  // same stamp: submission order
  bus.flush_before(2000);
  EXPECT_EQ(log.text, "(0000000000.001200) can0 0B0#0100000000000000\n");
  bus.submit(1999999, frame_with_id(0x0D0, 4), {});
  bus.flush_all();
  EXPECT_EQ(log.text,
            "(0000000000.001200) can0 0B0#0100000000000000\n"
            "(0000000000.002500) can0 0C0#0200000000000000\n"
            "(0000000000.002500) can0 0B1#0300000000000000\n"
            "(0000000001.999999) can0 0D0#0400000000000000\n");
  EXPECT_EQ(csv.text, "time_s,frame_id,kind,detail\n");
  EXPECT_EQ(bus.frames_logged(), 4U);
  EXPECT_FALSE(bus.failed());
}

TEST(BusLog, DroppedFramesReachOnlyTheFaultCsv) {
  test::StringSink log;
  test::StringSink csv;
  BusLog bus(log, csv, {});
  FrameFaults drop{};
  drop.drop = true;
  drop.note(FaultKind::kDrop, 0);
  bus.submit(1234567, frame_with_id(0x0B0), drop);
  FrameFaults crc{};
  crc.note(FaultKind::kBadCrc, 0x5A);
  bus.submit(1240000, frame_with_id(0x0C0), crc);
  bus.flush_all();
  EXPECT_EQ(log.text, "(0000000001.240000) can0 0C0#0000000000000000\n");
  EXPECT_EQ(csv.text,
            "time_s,frame_id,kind,detail\n"
            "1.234567,0x0B0,drop,0\n"
            "1.240000,0x0C0,bad_crc,90\n");
}

TEST(BusLog, OneFrameIsStampedBeforeThePreviousLine) {
  test::StringSink log;
  test::StringSink csv;
  BusLog bus(log, csv, {{50000, 5000}});
  for (std::int64_t t = 0; t < 100000; t += 10000) {
    bus.submit(t + 100, frame_with_id(0x0B0), {});
  }
  FloodFrame flood{60050, frame_with_id(0x155)};
  bus.submit_flood(flood);
  bus.flush_all();
  const test::ReadLog read = test::read_log(log.text);
  ASSERT_EQ(read.records.size(), 11U);
  EXPECT_EQ(read.backwards_timestamps, 1U);
  EXPECT_EQ(read.records[5].time_us, 40100 - 5000);  // the first frame at or after 50 ms
  EXPECT_EQ(read.records[6].time_us, 60050);
  EXPECT_EQ(read.records[7].time_us, 60100);
  EXPECT_EQ(csv.text,
            "time_s,frame_id,kind,detail\n"
            "0.035100,0x0B0,backwards_timestamp,5000\n"
            "0.060050,0x155,flood,0\n");
}

}  // namespace
}  // namespace mu::sim
