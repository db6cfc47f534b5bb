// Replay on virtual time: frames come out when the clock reaches their log time, outputs carry the
// virtual time, malformed lines are skipped and counted, the replay ends one second after the last
// frame, and the same log gives the same bytes however the input is split into reads.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/replay_port.hpp"
#include "hal_test_support.hpp"

namespace mu::hal {
namespace {

using test::make_frame;
using test::PatternedSource;
using test::RecordingDiagnostics;
using test::RecordingDiscontinuities;
using test::StringSink;

constexpr std::int64_t kTickUs = 1000;
constexpr std::int64_t kT0 = 1700000000000000;  // 1700000000.000000 s

struct Delivery {
  std::int64_t tick_time_us;
  RxFrame frame;
};

struct ReplayRun {
  std::vector<Delivery> deliveries;
  std::size_t ticks = 0;
};

// A stand-in for the ECU: each tick it drains the port, answers every frame with id + 0x200 and the same
// data, and sends a heartbeat 0x310 with a tick counter every 10 ticks. At most `max_ticks`, so that a
// replay that would not end fails its test instead of hanging it.
ReplayRun drive(ReplayPort& port, std::size_t max_ticks = 100000) {
  ReplayRun run;
  std::uint8_t heartbeat = 0;
  for (; !port.finished() && run.ticks < max_ticks; port.advance(kTickUs)) {
    RxFrame received{};
    while (port.receive(received)) {
      run.deliveries.push_back({port.clock().now_us(), received});
      CanFrame answer = received.frame;
      answer.id += 0x200U;
      EXPECT_EQ(port.transmit(answer), TxResult::kOk);
    }
    if (run.ticks % 10U == 0U) {
      EXPECT_EQ(port.transmit(make_frame(0x310, {heartbeat++})), TxResult::kOk);
    }
    ++run.ticks;
  }
  return run;
}

const std::string kShortLog =
    "(1700000000.000000) can0 0B0#0011223344556677\n"
    "(1700000000.002500) can0 0B1#01\n"
    "(1700000000.002500) can0 0C0#02\n"
    "(1700000000.010000) can0 0D0#03\n";

TEST(hal, ReplayDeliversEachFrameAtTheFirstTickAtOrAfterItsLogTime) {
  PatternedSource source(kShortLog, {4096});
  StringSink sink;
  ReplayPort port(source, sink, nullptr);
  EXPECT_EQ(port.start_us(), kT0);
  EXPECT_EQ(port.clock().now_us(), kT0);

  const ReplayRun run = drive(port);

  ASSERT_EQ(run.deliveries.size(), 4U);
  // Ticks fall on whole milliseconds after the first frame: 2.5 ms is seen at the 3 ms tick.
  const std::vector<std::int64_t> tick_times{kT0, kT0 + 3000, kT0 + 3000, kT0 + 10000};
  const std::vector<std::int64_t> stamps{kT0, kT0 + 2500, kT0 + 2500, kT0 + 10000};
  const std::vector<std::uint32_t> ids{0x0B0, 0x0B1, 0x0C0, 0x0D0};
  for (std::size_t i = 0; i < run.deliveries.size(); ++i) {
    EXPECT_EQ(run.deliveries[i].tick_time_us, tick_times[i]) << i;
    EXPECT_EQ(run.deliveries[i].frame.timestamp_us, stamps[i]) << i;
    EXPECT_EQ(run.deliveries[i].frame.frame.id, ids[i]) << i;
  }
  EXPECT_EQ(run.deliveries[0].frame.frame,
            make_frame(0x0B0, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77}));
  EXPECT_EQ(port.counters().frames_delivered, 4U);
}

TEST(hal, ReplayStampsOutputsWithVirtualTime) {
  PatternedSource source(kShortLog, {4096});
  StringSink sink;
  ReplayPort port(source, sink, nullptr);
  drive(port);

  // The first 12 ticks written out by hand: answers at the ticks that delivered, heartbeats every 10 ms.
  const std::string expected_head =
      "(1700000000.000000) can0 2B0#0011223344556677\n"
      "(1700000000.000000) can0 310#00\n"
      "(1700000000.003000) can0 2B1#01\n"
      "(1700000000.003000) can0 2C0#02\n"
      "(1700000000.010000) can0 2D0#03\n"
      "(1700000000.010000) can0 310#01\n"
      "(1700000000.020000) can0 310#02\n";
  ASSERT_GE(sink.text.size(), expected_head.size());
  EXPECT_EQ(sink.text.substr(0, expected_head.size()), expected_head);
}

TEST(hal, ReplayStartsOnTheMillisecondGridBelowTheFirstFrame) {
  const std::string log =
      "(0000000012.000287) can0 0B0#01\n"
      "(0000000012.001000) can0 0B1#02\n";
  PatternedSource source(log, {4096});
  StringSink sink;
  ReplayPort port(source, sink, nullptr);
  EXPECT_EQ(port.start_us(), 12000000);
  const ReplayRun run = drive(port);
  ASSERT_EQ(run.deliveries.size(), 2U);
  EXPECT_EQ(run.deliveries[0].tick_time_us, 12001000);  // 0.287 ms is seen at the 1 ms tick
  EXPECT_EQ(run.deliveries[0].frame.timestamp_us, 12000287);
  EXPECT_EQ(run.deliveries[1].tick_time_us, 12001000);
  EXPECT_EQ(sink.text.substr(0, 31), "(0000000012.000000) can0 310#00");

  PatternedSource source2(log, {4096});
  ReplayOptions options;
  options.grid_us = 0;  // no grid: start at the first frame
  ReplayPort unaligned(source2, sink, nullptr, options);
  EXPECT_EQ(unaligned.start_us(), 12000287);
}

TEST(hal, ReplayEndsOneSecondAfterTheLastFrame) {
  PatternedSource source(kShortLog, {4096});
  StringSink sink;
  ReplayPort port(source, sink, nullptr);
  const ReplayRun run = drive(port);
  // Ticks at kT0 + k ms while the clock is not past 10 ms + 1 s: k = 0 .. 1010.
  EXPECT_EQ(run.ticks, 1011U);
  EXPECT_EQ(port.clock().now_us(), kT0 + 1011000);
  EXPECT_EQ(port.latest_record_us(), kT0 + 10000);
  EXPECT_TRUE(port.input_exhausted());
  // The last heartbeat went out at tick 1010: 102 in all (ticks 0, 10, ..., 1010).
  EXPECT_NE(sink.text.find("(1700000001.010000) can0 310#65\n"), std::string::npos);
  EXPECT_EQ(sink.text.find("(1700000001.011000)"), std::string::npos);
}

TEST(hal, ReplayIsNotFinishedWhileDueFramesAreUnread) {
  PatternedSource source(kShortLog, {4096});
  StringSink sink;
  ReplayPort port(source, sink, nullptr);
  port.advance(2000000);  // far past the end, nothing read yet
  EXPECT_FALSE(port.finished());
  RxFrame frame{};
  std::size_t received = 0;
  while (port.receive(frame)) {
    ++received;
  }
  EXPECT_EQ(received, 4U);
  EXPECT_TRUE(port.finished());
}

TEST(hal, ReplayHonoursAShorterTail) {
  PatternedSource source(kShortLog, {4096});
  StringSink sink;
  ReplayOptions options;
  options.tail_us = 0;
  ReplayPort port(source, sink, nullptr, options);
  const ReplayRun run = drive(port);
  EXPECT_EQ(run.ticks, 11U);  // k = 0 .. 10
}

TEST(hal, ReplaySkipsAndCountsMalformedLines) {
  const std::string log =
      "(1700000000.000000) can0 0B0#00\n"
      "(1700000000.001000) can0 0B0#0\n"  // odd number of hex digits
      "# a comment is not malformed\n"
      "(1700000000.002000) can0 8B0#00\n"  // 3-digit identifier above 7FF
      "(1700000000.003000) can0 0B1#11\n"
      "not a log line\n";
  PatternedSource source(log, {4096});
  StringSink sink;
  RecordingDiagnostics diagnostics;
  ReplayPort port(source, sink, &diagnostics);
  const ReplayRun run = drive(port);

  ASSERT_EQ(run.deliveries.size(), 2U);
  EXPECT_EQ(run.deliveries[0].frame.frame.id, 0x0B0U);
  EXPECT_EQ(run.deliveries[1].frame.frame.id, 0x0B1U);
  EXPECT_EQ(port.reader().malformed_lines(), 3U);
  ASSERT_EQ(diagnostics.diagnostics.size(), 3U);
  EXPECT_EQ(diagnostics.diagnostics[0].line, 2U);
  EXPECT_EQ(diagnostics.diagnostics[0].error, canlog::LineError::kBadData);
  EXPECT_EQ(diagnostics.diagnostics[1].line, 4U);
  EXPECT_EQ(diagnostics.diagnostics[1].error, canlog::LineError::kBadIdentifier);
  EXPECT_EQ(diagnostics.diagnostics[2].line, 6U);
  EXPECT_EQ(diagnostics.diagnostics[2].error, canlog::LineError::kMissingTimestamp);
}

TEST(hal, ReplayOutputIsByteIdenticalHoweverTheInputIsRead) {
  // A log with a few hundred frames over 3 s, irregular spacing and one malformed line.
  std::string log;
  std::int64_t time_us = kT0 + 123456;
  for (int i = 0; i < 400; ++i) {
    time_us += 1000 + (i * 7919) % 13000;
    char line[96];
    const auto id = static_cast<unsigned>(0x0B0 + (i % 6) * 0x10);
    std::snprintf(line, sizeof(line), "(%lld.%06lld) can0 %03X#%02X%02X\n",
                  static_cast<long long>(time_us / 1000000), static_cast<long long>(time_us % 1000000), id,
                  static_cast<unsigned>(i & 0xFF), static_cast<unsigned>((i * 31) & 0xFF));
    log += line;
    if (i == 200) {
      log += "(garbage\n";
    }
  }
  const auto replay = [&](std::vector<std::size_t> pattern) {
    PatternedSource source(log, std::move(pattern));
    StringSink sink;
    ReplayPort port(source, sink, nullptr);
    drive(port);
    return sink.text;
  };
  const std::string first = replay({4096});
  const std::string second = replay({4096});
  EXPECT_EQ(first, second);
  EXPECT_EQ(replay({1}), first);
  EXPECT_EQ(replay({7, 1, 300, 33}), first);
  // 400 answers plus one heartbeat per 10 ms.
  EXPECT_GT(first.size(), 400U * 20U);
}

TEST(hal, ReplayHoldsBackwardsTimestampsAtThePreviousOneAndKeepsLogOrder) {
  const std::string log =
      "(1700000000.005000) can0 0B0#01\n"
      "(1700000000.003000) can0 0B1#02\n"  // 2 ms back in time
      "(1700000000.006000) can0 0C0#03\n";
  PatternedSource source(log, {4096});
  StringSink sink;
  ReplayPort port(source, sink, nullptr);
  const ReplayRun run = drive(port);
  ASSERT_EQ(run.deliveries.size(), 3U);
  EXPECT_EQ(run.deliveries[1].frame.frame.id, 0x0B1U);
  EXPECT_EQ(run.deliveries[1].tick_time_us, kT0 + 5000);  // due at once, right after its predecessor
  EXPECT_EQ(run.deliveries[1].frame.timestamp_us, kT0 + 5000);
  EXPECT_EQ(run.deliveries[2].frame.timestamp_us, kT0 + 6000);
  EXPECT_EQ(port.counters().timestamps_clamped, 1U);
}

// Runs the log on a port whose discontinuities go to `recorded`.
ReplayRun drive_log(const std::string& log, ReplayOptions options, RecordingDiscontinuities& recorded,
                    ReplayPort::Stop& stop) {
  PatternedSource source(log, {4096});
  StringSink sink;
  options.discontinuities = &recorded;
  ReplayPort port(source, sink, nullptr, options);
  const ReplayRun run = drive(port);
  EXPECT_TRUE(port.finished()) << "the replay did not end within " << run.ticks << " ticks";
  stop = port.stop();
  return run;
}

// An epoch-sized jump (a logger that started on 0 and then set its clock) used to be ticked through, 1.7e12
// ticks: the clock jumps to the frame after it on the tick grid, and the tail ends the run as usual.
TEST(hal, ReplayJumpsAForwardDiscontinuity) {
  const std::string log =
      "(0.000100) can0 0B0#01\n"
      "(1700000000.000500) can0 0B1#02\n"
      "(1700000000.002000) can0 0C0#03\n";
  RecordingDiscontinuities recorded;
  ReplayPort::Stop stop{};
  const ReplayRun run = drive_log(log, ReplayOptions{}, recorded, stop);
  ASSERT_EQ(run.deliveries.size(), 3U);
  EXPECT_EQ(run.deliveries[1].tick_time_us, kT0 + 1000);  // the first tick at or after its log time
  EXPECT_EQ(run.deliveries[1].frame.timestamp_us, kT0 + 500);
  EXPECT_EQ(run.deliveries[2].tick_time_us, kT0 + 2000);
  EXPECT_LT(run.ticks, 1010U);  // the frames, then the one-second tail
  EXPECT_EQ(stop, ReplayPort::Stop::kNone);
  ASSERT_EQ(recorded.discontinuities.size(), 1U);
  EXPECT_EQ(recorded.discontinuities[0].line, 2U);
  EXPECT_EQ(recorded.discontinuities[0].from_us, 100);
  EXPECT_EQ(recorded.discontinuities[0].to_us, kT0 + 500);
  EXPECT_FALSE(recorded.discontinuities[0].beyond_clock);
}

// Backwards beyond the limit (two recordings in one file): the clock cannot go back, so the rest of the
// log goes on from the latest time with its own spacing, instead of arriving all at once.
TEST(hal, ReplayShiftsTheLogAfterABackwardDiscontinuity) {
  const std::string log =
      "(1700000000.000000) can0 0B0#01\n"
      "(1700000000.010000) can0 0B1#02\n"
      "(1699999000.000000) can0 0C0#03\n"  // 1000 s back
      "(1699999000.005000) can0 0D0#04\n";
  RecordingDiscontinuities recorded;
  ReplayPort::Stop stop{};
  const ReplayRun run = drive_log(log, ReplayOptions{}, recorded, stop);
  ASSERT_EQ(run.deliveries.size(), 4U);
  EXPECT_EQ(run.deliveries[2].frame.timestamp_us, kT0 + 10000);
  EXPECT_EQ(run.deliveries[3].frame.timestamp_us, kT0 + 15000);
  EXPECT_EQ(run.deliveries[3].tick_time_us, kT0 + 15000);
  ASSERT_EQ(recorded.discontinuities.size(), 1U);
  EXPECT_EQ(recorded.discontinuities[0].line, 3U);
}

// A step up to the limit is ticked through as before; the limit is the caller's.
TEST(hal, ReplayGapLimitIsConfigurable) {
  const std::string log =
      "(1700000000.000000) can0 0B0#01\n"
      "(1700000004.000000) can0 0B1#02\n";
  RecordingDiscontinuities recorded;
  ReplayPort::Stop stop{};
  EXPECT_EQ(drive_log(log, ReplayOptions{}, recorded, stop).ticks, 5001U);
  EXPECT_TRUE(recorded.discontinuities.empty());
  ReplayOptions short_limit;
  short_limit.max_gap_us = 3000000;
  EXPECT_EQ(drive_log(log, short_limit, recorded, stop).ticks, 1002U);  // one tick before the gap
  EXPECT_EQ(recorded.discontinuities.size(), 1U);
}

// Strict mode ends the replay at the discontinuity, in bounded time, and says why.
TEST(hal, StrictReplayStopsAtADiscontinuity) {
  const std::string log =
      "(1700000000.000000) can0 0B0#01\n"
      "(1700001000.000000) can0 0B1#02\n";
  ReplayOptions strict;
  strict.strict = true;
  RecordingDiscontinuities recorded;
  ReplayPort::Stop stop{};
  const ReplayRun run = drive_log(log, strict, recorded, stop);
  EXPECT_EQ(run.deliveries.size(), 1U);
  EXPECT_EQ(stop, ReplayPort::Stop::kDiscontinuity);
  EXPECT_EQ(recorded.discontinuities.size(), 1U);
}

// A timestamp near INT64_MAX used to overflow the clock and loop for ever: such a record is skipped
// (strict mode: the replay ends there) and the replay ends one second after the last frame it replayed.
TEST(hal, ReplaySkipsRecordsBeyondTheClocksRange) {
  const std::string log =
      "(1700000000.000000) can0 0B0#01\n"
      "(9223372036854.775807) can0 0B1#02\n"
      "(1700000000.003000) can0 0C0#03\n";
  RecordingDiscontinuities recorded;
  ReplayPort::Stop stop{};
  const ReplayRun run = drive_log(log, ReplayOptions{}, recorded, stop);
  ASSERT_EQ(run.deliveries.size(), 2U);
  EXPECT_EQ(run.deliveries[1].frame.frame.id, 0x0C0U);
  EXPECT_EQ(run.ticks, 1004U);
  ASSERT_EQ(recorded.discontinuities.size(), 1U);
  EXPECT_TRUE(recorded.discontinuities[0].beyond_clock);
  EXPECT_EQ(recorded.discontinuities[0].line, 2U);

  ReplayOptions strict;
  strict.strict = true;
  EXPECT_EQ(drive_log(log, strict, recorded, stop).deliveries.size(), 1U);
  EXPECT_EQ(stop, ReplayPort::Stop::kBeyondClock);
}

TEST(hal, ReplayTurnsLoggedErrorFramesIntoBusState) {
  // As `candump -e` logs them: bus-off (class 0x40), then a restart (class 0x100).
  const std::string log =
      "(1700000000.000000) can0 0B0#00\n"
      "(1700000000.002000) can0 20000040#0000000000000000\n"
      "(1700000000.004000) can0 20000100#0000000000000000\n";
  PatternedSource source(log, {4096});
  StringSink sink;
  ReplayPort port(source, sink, nullptr);
  const CanFrame output = make_frame(0x300, {1});
  std::vector<TxResult> results;
  std::vector<BusState> states;
  std::size_t delivered = 0;
  for (int tick = 0; tick < 6; ++tick, port.advance(kTickUs)) {
    RxFrame frame{};
    while (port.receive(frame)) {
      ++delivered;
    }
    states.push_back(port.state());
    results.push_back(port.transmit(output));
  }
  EXPECT_EQ(delivered, 1U);
  EXPECT_EQ(port.counters().error_frames, 2U);
  EXPECT_EQ(states,
            (std::vector<BusState>{BusState::kErrorActive, BusState::kErrorActive, BusState::kBusOff,
                                   BusState::kBusOff, BusState::kErrorActive, BusState::kErrorActive}));
  EXPECT_EQ(results, (std::vector<TxResult>{TxResult::kOk, TxResult::kOk, TxResult::kBusOff,
                                            TxResult::kBusOff, TxResult::kOk, TxResult::kOk}));
  EXPECT_EQ(port.counters().tx_bus_off, 2U);
  EXPECT_EQ(sink.text.find("(1700000000.002000)"), std::string::npos);
  EXPECT_NE(sink.text.find("(1700000000.004000) can0 300#01\n"), std::string::npos);
}

TEST(hal, ReplayWritesTheConfiguredInterfaceName) {
  PatternedSource source(kShortLog, {4096});
  StringSink sink;
  ReplayOptions options;
  options.tx_interface = "vcan7";
  ReplayPort port(source, sink, nullptr, options);
  EXPECT_EQ(port.transmit(make_frame(0x300, {0xAB})), TxResult::kOk);
  EXPECT_EQ(sink.text, "(1700000000.000000) vcan7 300#AB\n");
}

TEST(hal, ReplayRefusesFramesItCannotLog) {
  PatternedSource source(kShortLog, {4096});
  StringSink sink;
  ReplayOptions options;
  options.tx_interface = "has blank";
  ReplayPort bad_name(source, sink, nullptr, options);
  EXPECT_EQ(bad_name.transmit(make_frame(0x300, {1})), TxResult::kError);

  PatternedSource source2(kShortLog, {4096});
  ReplayPort port(source2, sink, nullptr);
  CanFrame too_long = make_frame(0x300, {1, 2, 3, 4, 5, 6, 7, 8});
  too_long.len = 9;  // classical frames carry at most 8 bytes
  EXPECT_EQ(port.transmit(too_long), TxResult::kError);
  EXPECT_EQ(port.counters().tx_errors, 1U);
  EXPECT_TRUE(sink.text.empty());
}

TEST(hal, ReplayStopsWritingAfterTheOutputFails) {
  PatternedSource source(kShortLog, {4096});
  test::FailingSink sink(2);
  ReplayPort port(source, sink, nullptr);
  const CanFrame frame = make_frame(0x300, {1});
  EXPECT_EQ(port.transmit(frame), TxResult::kOk);
  EXPECT_EQ(port.transmit(frame), TxResult::kOk);
  EXPECT_FALSE(port.output_failed());
  EXPECT_EQ(port.transmit(frame), TxResult::kError);
  EXPECT_TRUE(port.output_failed());
  EXPECT_EQ(port.transmit(frame), TxResult::kError);
  EXPECT_EQ(sink.attempts, 3U);  // nothing more is attempted once the log has a hole
  EXPECT_EQ(port.counters().tx_errors, 2U);
  EXPECT_EQ(port.counters().frames_transmitted, 2U);
}

TEST(hal, ReplayOfALogWithoutRecords) {
  const std::string log = "# only a comment\n\n";
  PatternedSource source(log, {4096});
  StringSink sink;
  ReplayPort port(source, sink, nullptr);
  EXPECT_FALSE(port.has_records());
  EXPECT_TRUE(port.input_exhausted());
  RxFrame frame{};
  EXPECT_FALSE(port.receive(frame));
}

TEST(hal, VirtualClockOnlyMovesForward) {
  VirtualClock clock(500);
  clock.advance(250);
  EXPECT_EQ(clock.now_us(), 750);
  clock.advance(-100);
  EXPECT_EQ(clock.now_us(), 750);
}

TEST(hal, VirtualCycleCounterCountsVirtualMicroseconds) {
  VirtualClock clock((std::int64_t{1} << 32) - 10);  // just below the 32-bit wrap
  const VirtualCycleCounter counter(clock);
  EXPECT_EQ(counter.ticks_per_second(), 1000000U);
  const std::uint32_t before = counter.now();
  EXPECT_EQ(counter.now() - before, 0U);  // no virtual time passes inside a tick
  clock.advance(25);
  EXPECT_EQ(static_cast<std::uint32_t>(counter.now() - before), 25U);
}

}  // namespace
}  // namespace mu::hal
