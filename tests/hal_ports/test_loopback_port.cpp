// The loopback port: FIFO in both directions, fixed capacity with the driver-like answers when full,
// bus-off, scripted failures, and transmit times from the clock it is given.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/loopback_port.hpp"
#include "hal/replay_port.hpp"
#include "hal_test_support.hpp"

namespace mu::hal {
namespace {

using test::make_frame;

TEST(hal, RingBufferIsFifoAcrossManyWrapArounds) {
  RingBuffer<int, 3> ring;
  int next_in = 0;
  int next_out = 0;
  // Fill levels 0..3 in a pattern that wraps the head many times.
  for (int round = 0; round < 50; ++round) {
    const int pushes = 1 + round % 3;
    for (int i = 0; i < pushes; ++i) {
      ASSERT_TRUE(ring.push(next_in++));
    }
    int value = -1;
    for (int i = 0; i < pushes; ++i) {
      ASSERT_TRUE(ring.pop(value));
      EXPECT_EQ(value, next_out++);
    }
    EXPECT_TRUE(ring.empty());
  }
  int value = -1;
  EXPECT_FALSE(ring.pop(value));
  EXPECT_EQ(value, -1);
}

TEST(hal, RingBufferRefusesPushWhenFullAndKeepsContents) {
  RingBuffer<int, 2> ring;
  EXPECT_TRUE(ring.push(1));
  EXPECT_TRUE(ring.push(2));
  EXPECT_TRUE(ring.full());
  EXPECT_FALSE(ring.push(3));
  EXPECT_EQ(ring.size(), 2U);
  int value = 0;
  ASSERT_TRUE(ring.pop(value));
  EXPECT_EQ(value, 1);
  ASSERT_TRUE(ring.pop(value));
  EXPECT_EQ(value, 2);
  ASSERT_TRUE(ring.push(4));
  ring.clear();
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ((RingBuffer<int, 2>::capacity()), 2U);
}

TEST(hal, LoopbackDeliversInjectedFramesInOrderWithTheirTimestamps) {
  LoopbackPort<4, 4> port;
  EXPECT_TRUE(port.inject(make_frame(0x0B0, {1}), 100));
  EXPECT_TRUE(port.inject(make_frame(0x0B1, {2, 3}), 250));
  EXPECT_EQ(port.pending_rx(), 2U);
  RxFrame frame{};
  ASSERT_TRUE(port.receive(frame));
  EXPECT_EQ(frame.frame, make_frame(0x0B0, {1}));
  EXPECT_EQ(frame.timestamp_us, 100);
  ASSERT_TRUE(port.receive(frame));
  EXPECT_EQ(frame.frame, make_frame(0x0B1, {2, 3}));
  EXPECT_EQ(frame.timestamp_us, 250);
  EXPECT_FALSE(port.receive(frame));
}

TEST(hal, LoopbackDropsAndCountsFramesInjectedIntoAFullQueue) {
  LoopbackPort<2, 1> port;
  EXPECT_TRUE(port.inject(make_frame(0x1, {}), 1));
  EXPECT_TRUE(port.inject(make_frame(0x2, {}), 2));
  EXPECT_FALSE(port.inject(make_frame(0x3, {}), 3));
  EXPECT_EQ(port.counters().rx_dropped, 1U);
  RxFrame frame{};
  ASSERT_TRUE(port.receive(frame));
  EXPECT_EQ(frame.frame.id, 0x1U);
  ASSERT_TRUE(port.receive(frame));
  EXPECT_EQ(frame.frame.id, 0x2U);  // the newest was dropped, not the oldest: a driver FIFO
}

TEST(hal, LoopbackCapturesTransmittedFramesWithTheClockTime) {
  VirtualClock clock(1000);
  LoopbackPort<1, 4> port(&clock);
  EXPECT_EQ(port.transmit(make_frame(0x300, {9})), TxResult::kOk);
  clock.advance(10000);
  EXPECT_EQ(port.transmit(make_frame(0x301, {8})), TxResult::kOk);
  TxRecord record{};
  ASSERT_TRUE(port.take_transmitted(record));
  EXPECT_EQ(record.frame, make_frame(0x300, {9}));
  EXPECT_EQ(record.timestamp_us, 1000);
  ASSERT_TRUE(port.take_transmitted(record));
  EXPECT_EQ(record.frame.id, 0x301U);
  EXPECT_EQ(record.timestamp_us, 11000);
  EXPECT_FALSE(port.take_transmitted(record));
  EXPECT_EQ(port.counters().tx_accepted, 2U);
}

TEST(hal, LoopbackAnswersOverrunWhenTheTransmitQueueIsFull) {
  LoopbackPort<1, 2> port;
  EXPECT_EQ(port.transmit(make_frame(0x300, {})), TxResult::kOk);
  EXPECT_EQ(port.transmit(make_frame(0x301, {})), TxResult::kOk);
  EXPECT_EQ(port.transmit(make_frame(0x302, {})), TxResult::kOverrun);
  EXPECT_EQ(port.counters().tx_overruns, 1U);
  TxRecord record{};
  ASSERT_TRUE(port.take_transmitted(record));
  EXPECT_EQ(port.transmit(make_frame(0x303, {})), TxResult::kOk);  // room again
  EXPECT_EQ(port.pending_tx(), 2U);
}

TEST(hal, LoopbackRefusesToSendWhileBusOff) {
  LoopbackPort<1, 2> port;
  EXPECT_EQ(port.state(), BusState::kErrorActive);
  port.set_state(BusState::kBusOff);
  EXPECT_EQ(port.state(), BusState::kBusOff);
  EXPECT_EQ(port.transmit(make_frame(0x300, {})), TxResult::kBusOff);
  EXPECT_EQ(port.pending_tx(), 0U);
  EXPECT_EQ(port.counters().tx_refused, 1U);
  port.set_state(BusState::kErrorPassive);
  EXPECT_EQ(port.transmit(make_frame(0x300, {})), TxResult::kOk);
}

TEST(hal, LoopbackScriptedFailuresApplyToTheNextTransmitsOnly) {
  LoopbackPort<1, 8> port;
  port.fail_next_transmits(2, TxResult::kOverrun);
  std::vector<TxResult> results;
  for (int i = 0; i < 4; ++i) {
    results.push_back(port.transmit(make_frame(0x300, {static_cast<std::uint8_t>(i)})));
  }
  EXPECT_EQ(results,
            (std::vector<TxResult>{TxResult::kOverrun, TxResult::kOverrun, TxResult::kOk, TxResult::kOk}));
  EXPECT_EQ(port.counters().tx_overruns, 2U);
  TxRecord record{};
  ASSERT_TRUE(port.take_transmitted(record));
  EXPECT_EQ(record.frame.data[0], 2U);  // the failed ones were not captured

  port.fail_next_transmits(1, TxResult::kError);
  EXPECT_EQ(port.transmit(make_frame(0x300, {})), TxResult::kError);
  EXPECT_EQ(port.counters().tx_refused, 1U);
  port.fail_next_transmits(5, TxResult::kOk);  // not a failure: scripts nothing
  EXPECT_EQ(port.transmit(make_frame(0x300, {})), TxResult::kOk);
}

}  // namespace
}  // namespace mu::hal
