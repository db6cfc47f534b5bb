// Every receiver rule of docs/can_interface.md 3 and 7 on one monitor: timeout after 5 cycles, first
// reception within 200 ms, CRC, repeated / jumping / invalid counters, length, content, recovery, and the
// code that MUE_Diagnostics reports.

#include "app/rx_monitor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "can_dbc/e2e_p1.hpp"

namespace mu::fw {
namespace {

constexpr std::uint16_t kDataId = 0x0C0;
constexpr std::int64_t kMs = 1000;

std::array<std::uint8_t, 8> payload(std::uint8_t counter, std::uint8_t content = 0x42) {
  std::array<std::uint8_t, 8> p{0, 0, content, 1, 2, 3, 4, 5};
  e2e::p1_protect(p.data(), p.size(), kDataId, counter);
  return p;
}

class RxMonitorTest : public ::testing::Test {
 protected:
  void SetUp() override { monitor.start(0); }
  bool send(std::uint8_t counter, std::int64_t t_ms) {
    const auto p = payload(counter);
    return monitor.check_frame(p.data(), p.size(), t_ms * kMs);
  }
  bool send_bad_crc(std::uint8_t counter, std::int64_t t_ms) {
    auto p = payload(counter);
    p[0] = static_cast<std::uint8_t>(p[0] ^ 0x01u);
    return monitor.check_frame(p.data(), p.size(), t_ms * kMs);
  }
  void at(std::int64_t t_us) { monitor.update(t_us); }

  RxMonitor monitor{kDataId, 10};
};

TEST_F(RxMonitorTest, NoTimeoutInsideTheFirstReceptionWindow) {
  at(200 * kMs);
  EXPECT_TRUE(monitor.waiting_first());
  EXPECT_FALSE(monitor.has_data());
  EXPECT_EQ(monitor.code(), RxCode::kOk);
  EXPECT_EQ(monitor.counters().timeouts, 0u);
}

TEST_F(RxMonitorTest, NeverReceivedTimesOutAfter200Ms) {
  at(200 * kMs + 1);
  EXPECT_FALSE(monitor.waiting_first());
  EXPECT_EQ(monitor.code(), RxCode::kTimeout);
  EXPECT_EQ(monitor.counters().timeouts, 1u);
  at(300 * kMs);
  EXPECT_EQ(monitor.counters().timeouts, 1u);  // one entry, not one per update
}

TEST_F(RxMonitorTest, FirstReceptionWindowCountsFromStart) {
  RxMonitor late{kDataId, 10};
  late.start(5000 * kMs);
  late.update(5200 * kMs);
  EXPECT_EQ(late.code(), RxCode::kOk);
  late.update(5200 * kMs + 1);
  EXPECT_EQ(late.code(), RxCode::kTimeout);
}

TEST_F(RxMonitorTest, FrameInsideTheWindowIsOk) {
  EXPECT_TRUE(send(0, 160));
  at(160 * kMs);
  EXPECT_TRUE(monitor.has_data());
  EXPECT_FALSE(monitor.waiting_first());
  EXPECT_EQ(monitor.code(), RxCode::kOk);
  at(200 * kMs + 1);  // the first-reception timeout does not apply any more; 50 ms have not passed either
  EXPECT_EQ(monitor.code(), RxCode::kOk);
}

TEST_F(RxMonitorTest, TimeoutAfterFiveMissingCycles) {
  ASSERT_TRUE(send(0, 100));
  at(150 * kMs);  // frames of 110..150 missing, the one due at 150 may still arrive
  EXPECT_EQ(monitor.code(), RxCode::kOk);
  at(150 * kMs + 1);
  EXPECT_EQ(monitor.code(), RxCode::kTimeout);
  EXPECT_FALSE(monitor.has_data());
  EXPECT_EQ(monitor.counters().timeouts, 1u);
}

TEST_F(RxMonitorTest, TimeoutScalesWithTheCycle) {
  RxMonitor slow{0x0F0, 20};
  slow.start(0);
  const auto p = [] {
    std::array<std::uint8_t, 8> f{};
    e2e::p1_protect(f.data(), f.size(), 0x0F0, 0);
    return f;
  }();
  ASSERT_TRUE(slow.check_frame(p.data(), p.size(), 0));
  slow.update(100 * kMs);
  EXPECT_EQ(slow.code(), RxCode::kOk);
  slow.update(100 * kMs + 1);
  EXPECT_EQ(slow.code(), RxCode::kTimeout);
}

TEST_F(RxMonitorTest, RejectedFramesDoNotRefreshTheDeadline) {
  ASSERT_TRUE(send(0, 0));
  for (std::int64_t t = 10; t <= 50; t += 10) {
    EXPECT_FALSE(send_bad_crc(static_cast<std::uint8_t>(t / 10), t));
  }
  at(50 * kMs);
  EXPECT_EQ(monitor.code(), RxCode::kE2eError);
  at(50 * kMs + 1);
  EXPECT_EQ(monitor.code(), RxCode::kTimeout);
  EXPECT_EQ(monitor.counters().wrong_crc, 5u);
}

TEST_F(RxMonitorTest, WrongCrcIsHeldUntilTheNextGoodFrame) {
  ASSERT_TRUE(send(0, 0));
  EXPECT_FALSE(send_bad_crc(1, 10));
  at(15 * kMs);
  EXPECT_EQ(monitor.code(), RxCode::kE2eError);
  EXPECT_TRUE(monitor.has_data());  // the last accepted values stay usable until the timeout
  EXPECT_TRUE(send(1, 20));         // the rejected frame did not move the counter reference
  EXPECT_EQ(monitor.code(), RxCode::kOk);
  EXPECT_EQ(monitor.counters().wrong_crc, 1u);
  EXPECT_EQ(monitor.counters().accepted, 2u);
}

TEST_F(RxMonitorTest, RepeatedCounterIsRejected) {
  ASSERT_TRUE(send(4, 0));
  EXPECT_FALSE(send(4, 10));
  EXPECT_EQ(monitor.code(), RxCode::kE2eError);
  EXPECT_EQ(monitor.counters().repeated, 1u);
  EXPECT_TRUE(send(5, 20));
}

TEST_F(RxMonitorTest, CounterJumpsOfTwoAndThreeAreAcceptedAndCounted) {
  ASSERT_TRUE(send(13, 0));
  EXPECT_TRUE(send(0, 30));  // 13 -> 0 across the wrap at 14 is a jump of 2: one lost
  EXPECT_TRUE(send(3, 60));  // jump of 3: two lost
  EXPECT_EQ(monitor.counters().lost, 3u);
  EXPECT_EQ(monitor.code(), RxCode::kOk);
}

TEST_F(RxMonitorTest, CounterJumpAboveThreeIsAWrongSequenceThenResynchronises) {
  ASSERT_TRUE(send(0, 0));
  EXPECT_FALSE(send(4, 10));
  EXPECT_EQ(monitor.code(), RxCode::kE2eError);
  EXPECT_EQ(monitor.counters().wrong_sequence, 1u);
  EXPECT_TRUE(send(5, 20));
  EXPECT_EQ(monitor.code(), RxCode::kOk);
}

TEST_F(RxMonitorTest, CounterValue15IsInvalid) {
  ASSERT_TRUE(send(14, 0));
  EXPECT_FALSE(send(15, 10));  // correct CRC, counter 15
  EXPECT_EQ(monitor.counters().invalid_counter, 1u);
  EXPECT_EQ(monitor.code(), RxCode::kE2eError);
}

TEST_F(RxMonitorTest, WrongLengthIsAnE2eError) {
  const auto p = payload(0);
  EXPECT_FALSE(monitor.check_frame(p.data(), 7, 0));
  EXPECT_EQ(monitor.counters().wrong_length, 1u);
  EXPECT_EQ(monitor.code(), RxCode::kE2eError);
  EXPECT_FALSE(monitor.has_data());
}

TEST_F(RxMonitorTest, InvalidContentUntilAFrameWithUsableContent) {
  ASSERT_TRUE(send(0, 0));
  monitor.note_content(false);
  EXPECT_EQ(monitor.code(), RxCode::kInvalidContent);
  EXPECT_EQ(monitor.counters().invalid_content, 1u);
  ASSERT_TRUE(send(1, 10));
  monitor.note_content(true);
  EXPECT_EQ(monitor.code(), RxCode::kOk);
}

// After a timeout the first frame only re-synchronises the counter, whatever it is (the sender may have
// restarted); the next frame in sequence shows the sender alive and is accepted.
TEST_F(RxMonitorTest, AfterATimeoutTheSenderMustProveItIsAliveWithAFrameInSequence) {
  ASSERT_TRUE(send(0, 0));
  at(60 * kMs);
  ASSERT_EQ(monitor.code(), RxCode::kTimeout);
  EXPECT_FALSE(send(9, 70));  // the sender restarted its counter: synchronised, not yet used
  EXPECT_EQ(monitor.code(), RxCode::kTimeout);
  EXPECT_FALSE(monitor.has_data());
  EXPECT_TRUE(send(10, 80));
  EXPECT_EQ(monitor.code(), RxCode::kOk);
  EXPECT_TRUE(monitor.has_data());
  at(120 * kMs);
  EXPECT_EQ(monitor.code(), RxCode::kOk);
  EXPECT_TRUE(send(11, 120));
}

// A sender stuck on one frame (the same counter again and again) times out and is never accepted again:
// before this rule every timeout reset the receiver, the stuck frame was taken as a fresh start, and the
// data came back for 50 ms after every timeout.
TEST_F(RxMonitorTest, AStuckSenderStaysTimedOut) {
  ASSERT_TRUE(send(0, 0));
  ASSERT_TRUE(send(1, 10));
  std::int64_t t = 20;
  for (; t < 1000; t += 10) {
    EXPECT_FALSE(send(1, t)) << t << " ms";
    at(t * kMs);
    if (t > 70) {
      EXPECT_FALSE(monitor.has_data()) << t << " ms";
      EXPECT_EQ(monitor.code(), RxCode::kTimeout) << t << " ms";
    }
  }
  EXPECT_TRUE(send(2, t));  // alive again: the stuck frame was the synchronisation, this its successor
  EXPECT_TRUE(monitor.has_data());
}

TEST_F(RxMonitorTest, ReportedCodeKeepsAnEventShorterThanTheDiagnosticsCycle) {
  ASSERT_TRUE(send(0, 0));
  EXPECT_FALSE(send_bad_crc(1, 10));
  ASSERT_TRUE(send(1, 20));
  ASSERT_EQ(monitor.code(), RxCode::kOk);
  EXPECT_EQ(monitor.take_reported_code(), RxCode::kE2eError);
  EXPECT_EQ(monitor.take_reported_code(), RxCode::kOk);  // reported once
}

TEST_F(RxMonitorTest, ReportedCodeIncludesTheCurrentState) {
  at(201 * kMs);
  EXPECT_EQ(monitor.take_reported_code(), RxCode::kTimeout);
  EXPECT_EQ(monitor.take_reported_code(), RxCode::kTimeout);
}

TEST_F(RxMonitorTest, ReportedCodeRanksTimeoutThenContentThenE2e) {
  // An SNA frame injected with the next counter makes the genuine frame after it a repeat.
  ASSERT_TRUE(send(0, 0));
  ASSERT_TRUE(send(1, 5));
  monitor.note_content(false);
  EXPECT_FALSE(send(1, 10));
  ASSERT_TRUE(send(2, 20));
  monitor.note_content(true);
  EXPECT_EQ(monitor.take_reported_code(), RxCode::kInvalidContent);
  EXPECT_FALSE(send_bad_crc(3, 30));
  at(100 * kMs);
  EXPECT_EQ(monitor.take_reported_code(), RxCode::kTimeout);
  EXPECT_EQ(more_severe(RxCode::kE2eError, RxCode::kInvalidContent), RxCode::kInvalidContent);
  EXPECT_EQ(more_severe(RxCode::kTimeout, RxCode::kInvalidContent), RxCode::kTimeout);
  EXPECT_EQ(more_severe(RxCode::kOk, RxCode::kE2eError), RxCode::kE2eError);
}

}  // namespace
}  // namespace mu::fw
