// SlcanPort over an in-memory serial line: the open/close handshake, every command's answer, frames
// delivered with the clock time at their CR however the byte stream is split, overlong lines, the closed
// and listen-only channel, transmit back-pressure, and the byte budget that bounds one drain round.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "hal/serial_link.hpp"
#include "hal/slcan.hpp"
#include "hal/slcan_port.hpp"
#include "hal_test_support.hpp"

namespace mu::hal {
namespace {

using test::make_frame;

// Received bytes are whatever the test fed and are served in reads whose sizes cycle through a pattern;
// written bytes collect in `output`, and the write space is whatever the test says.
class FakeSerialLink final : public SerialLink {
 public:
  void feed(const std::string& bytes) { input_ += bytes; }
  void set_read_pattern(std::vector<std::size_t> pattern) { pattern_ = std::move(pattern); }
  std::size_t unread() const { return input_.size() - position_; }
  std::size_t bytes_read() const { return position_; }

  std::size_t read(std::uint8_t* buffer, std::size_t capacity) override {
    const std::size_t wanted = pattern_.empty() ? capacity : pattern_[next_++ % pattern_.size()];
    const std::size_t count = std::min({capacity, wanted, unread()});
    std::copy_n(input_.begin() + static_cast<std::ptrdiff_t>(position_), count, buffer);
    position_ += count;
    ++reads;
    return count;
  }

  std::size_t write_space() const override { return space; }

  std::size_t write(const std::uint8_t* data, std::size_t length) override {
    std::size_t accepted = std::min(length, space);
    if (short_writes) {
      accepted = accepted > 0U ? accepted - 1U : 0U;
    }
    output.append(data, data + accepted);
    if (space != kUnlimited) {
      space -= accepted;
    }
    return accepted;
  }

  // Takes the written bytes, as the host would.
  std::string take_output() {
    std::string taken;
    taken.swap(output);
    return taken;
  }

  static constexpr std::size_t kUnlimited = std::numeric_limits<std::size_t>::max();
  std::string output;
  std::size_t space = kUnlimited;
  bool short_writes = false;  // a link that breaks its write_space() promise
  std::size_t reads = 0;

 private:
  std::string input_;
  std::size_t position_ = 0;
  std::vector<std::size_t> pattern_;
  std::size_t next_ = 0;
};

class FakeClock final : public Clock {
 public:
  std::int64_t now_us() const override { return now; }
  std::int64_t now = 0;
};

// One drain round, as the main loop does every tick.
std::vector<RxFrame> drain(SlcanPort& port) {
  std::vector<RxFrame> frames;
  RxFrame received{};
  while (port.receive(received)) {
    frames.push_back(received);
  }
  return frames;
}

// Drains round after round until one ends for lack of input rather than at the byte budget.
std::vector<RxFrame> drain_all(SlcanPort& port) {
  std::vector<RxFrame> frames;
  for (int round = 0; round < 1000000; ++round) {
    const std::size_t limited_before = port.counters().rounds_at_budget;
    const std::vector<RxFrame> more = drain(port);
    frames.insert(frames.end(), more.begin(), more.end());
    if (port.counters().rounds_at_budget == limited_before) {
      break;
    }
  }
  return frames;
}

struct Fixture {
  FakeSerialLink link;
  FakeClock clock;
  SlcanPort port{link, clock};

  // Sends the host's handshake and forgets its answers.
  void open() {
    link.feed("C\rS6\rO\r");
    EXPECT_TRUE(drain(port).empty());
    EXPECT_EQ(link.take_output(), "\r\r\r");
  }
};

// --- Handshake and commands -----------------------------------------------------------------------------

TEST(hal, SlcanPortStartsClosedAndOpensWithTheHostHandshake) {
  Fixture f;
  EXPECT_EQ(f.port.mode(), SlcanPort::Mode::kClosed);
  EXPECT_EQ(f.port.state(), BusState::kUnknown);
  EXPECT_EQ(f.port.bitrate_index(), SlcanPort::kNoBitrate);

  f.link.feed("C\rS6\rO\r");
  EXPECT_TRUE(drain(f.port).empty());
  EXPECT_EQ(f.link.take_output(), "\r\r\r");
  EXPECT_EQ(f.port.mode(), SlcanPort::Mode::kOpen);
  EXPECT_EQ(f.port.state(), BusState::kErrorActive);
  EXPECT_EQ(f.port.bitrate_index(), 6U);
  EXPECT_EQ(f.port.counters().commands_accepted, 3U);

  f.link.feed("C\r");
  drain(f.port);
  EXPECT_EQ(f.link.take_output(), "\r");
  EXPECT_EQ(f.port.mode(), SlcanPort::Mode::kClosed);
  EXPECT_EQ(f.port.state(), BusState::kUnknown);
}

struct Exchange {
  const char* sent;
  const char* answer;
};

TEST(hal, SlcanPortAnswersEveryCommandWhileClosed) {
  Fixture f;
  const std::vector<Exchange> exchanges{
      {"V\r", "V1013\r"},    {"v\r", "v1014\r"}, {"N\r", "N4242\r"}, {"F\r", "F00\r"},
      {"S0\r", "\r"},        {"S8\r", "\r"},     {"S9\r", "\a"},     {"s031C\r", "\r"},
      {"Z1\r", "\r"},        {"Z0\r", "\r"},     {"Z2\r", "\a"},     {"M00000000\r", "\r"},
      {"mFFFFFFFF\r", "\r"}, {"U1\r", "\r"},     {"X1\r", "\r"},     {"X0\r", "\a"},
      {"P\r", "\a"},         {"A\r", "\a"},      {"Q\r", "\a"},      {"Ox\r", "\a"},
      {"e1a\r", "\a"},       {"C\r", "\r"},      {"\r", ""},         {"\r\r\r", ""},
  };
  for (const Exchange& exchange : exchanges) {
    f.link.feed(exchange.sent);
    EXPECT_TRUE(drain(f.port).empty());
    EXPECT_EQ(f.link.take_output(), exchange.answer) << exchange.sent;
  }
  EXPECT_EQ(f.port.bit_timing(), 0x031CU);
  EXPECT_EQ(f.port.bitrate_index(), SlcanPort::kNoBitrate);  // sxxyy came after S8
  EXPECT_FALSE(f.port.timestamps_enabled());
  EXPECT_EQ(f.port.counters().commands_accepted, 14U);
  EXPECT_EQ(f.port.counters().commands_refused, 5U);  // X0, P, A, Q, e1a; S9, Z2 and Ox are malformed
  EXPECT_EQ(f.port.counters().malformed_lines, 3U);
}

TEST(hal, SlcanPortRefusesBitrateChangesAndModeSwitchesWhileOpen) {
  Fixture f;
  f.open();
  const std::vector<Exchange> exchanges{
      {"S5\r", "\a"}, {"s0014\r", "\a"}, {"O\r", "\r"}, {"L\r", "\a"}, {"Z1\r", "\r"}, {"V\r", "V1013\r"},
      {"C\r", "\r"},  {"L\r", "\r"},     {"L\r", "\r"}, {"O\r", "\a"}, {"C\r", "\r"},  {"S5\r", "\r"},
  };
  for (const Exchange& exchange : exchanges) {
    f.link.feed(exchange.sent);
    drain(f.port);
    EXPECT_EQ(f.link.take_output(), exchange.answer) << exchange.sent;
  }
  EXPECT_EQ(f.port.bitrate_index(), 5U);
  EXPECT_TRUE(f.port.timestamps_enabled());
}

// --- Reception ------------------------------------------------------------------------------------------

TEST(hal, SlcanPortDeliversFramesWithTheClockTimeAtTheirCarriageReturn) {
  Fixture f;
  f.open();
  f.clock.now = 5000;
  f.link.feed("t4563112233\rT12ABCDEF2AA55\rr1230\r");
  const std::vector<RxFrame> frames = drain(f.port);
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_EQ(frames[0].frame, make_frame(0x456, {0x11, 0x22, 0x33}));
  EXPECT_EQ(frames[1].frame, make_frame(0x12ABCDEF, {0xAA, 0x55}, CanFrame::kExtended));
  CanFrame remote = make_frame(0x123, {}, CanFrame::kRtr);
  EXPECT_EQ(frames[2].frame, remote);
  for (const RxFrame& frame : frames) {
    EXPECT_EQ(frame.timestamp_us, 5000);
  }
  EXPECT_EQ(f.link.take_output(), "\r\r\r");
  EXPECT_EQ(f.port.counters().frames_received, 3U);

  // The host's own timestamp (Z1 style) is not the reception time.
  f.clock.now = 7000;
  f.link.feed("t12300010\r");
  const std::vector<RxFrame> stamped = drain(f.port);
  ASSERT_EQ(stamped.size(), 1U);
  EXPECT_EQ(stamped[0].timestamp_us, 7000);
}

// The session in one string; every split of it into two reads, done at two clock times, must give the
// same frames and answers, and each frame the time of the read that brought its CR.
TEST(hal, SlcanPortGivesTheSameResultForEverySplitOfTheByteStream) {
  const std::string session = "C\rS6\rO\rt4563112233\rV\rT12ABCDEF2AA55\r" + std::string(40, 'x') +
                              "\rr1230\rt12\rT1111222281122334455667788EA5F\r";
  const std::string expected_output = "\r\r\r\rV1013\r\r\a\r\a\r";
  const std::vector<std::size_t> carriage_returns_of_frames{
      session.find("t4563112233\r") + 11U, session.find("T12ABCDEF2AA55\r") + 14U,
      session.find("r1230\r") + 5U, session.find("T1111222281122334455667788EA5F\r") + 30U};

  for (std::size_t split = 0; split <= session.size(); ++split) {
    FakeSerialLink link;
    FakeClock clock;
    SlcanPort port(link, clock);
    clock.now = 1000;
    link.feed(session.substr(0, split));
    std::vector<RxFrame> frames = drain(port);
    clock.now = 2000;
    link.feed(session.substr(split));
    const std::vector<RxFrame> rest = drain(port);
    frames.insert(frames.end(), rest.begin(), rest.end());

    ASSERT_EQ(frames.size(), 4U) << split;
    EXPECT_EQ(frames[0].frame, make_frame(0x456, {0x11, 0x22, 0x33})) << split;
    EXPECT_EQ(frames[3].frame.len, 8U) << split;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(frames[i].timestamp_us, carriage_returns_of_frames[i] < split ? 1000 : 2000)
          << split << " " << i;
    }
    EXPECT_EQ(link.output, expected_output) << split;
    EXPECT_EQ(port.counters().overlong_lines, 1U) << split;
    EXPECT_EQ(port.counters().malformed_lines, 1U) << split;
  }
}

TEST(hal, SlcanPortPropertyRandomFramesSurviveRandomReadSizes) {
  std::mt19937 rng(4242U);
  Fixture f;
  f.open();
  std::vector<std::size_t> pattern(97);
  for (std::size_t& size : pattern) {
    size = 1U + rng() % 40U;
  }
  f.link.set_read_pattern(pattern);

  std::vector<CanFrame> sent;
  std::string stream;
  for (int i = 0; i < 20000; ++i) {
    CanFrame frame{};
    const bool extended = (rng() & 1U) != 0U;
    frame.flags = static_cast<std::uint8_t>((extended ? CanFrame::kExtended : 0U) |
                                            (rng() % 8U == 0U ? CanFrame::kRtr : 0U));
    frame.id = static_cast<std::uint32_t>(
        rng() % ((extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId) + 1U));
    frame.len = static_cast<std::uint8_t>(rng() % 9U);
    for (std::size_t b = 0; b < frame.payload_size(); ++b) {
      frame.data[b] = static_cast<std::uint8_t>(rng());
    }
    slcan::LineBuffer line{};
    const std::size_t length = slcan::format_frame(frame, line);
    stream.append(line.data(), length);
    sent.push_back(frame);
  }
  f.link.feed(stream);
  const std::vector<RxFrame> received = drain_all(f.port);
  ASSERT_EQ(received.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    ASSERT_EQ(received[i].frame, sent[i]) << i;
  }
  EXPECT_EQ(f.link.take_output(), std::string(sent.size(), '\r'));
}

TEST(hal, SlcanPortDiscardsOverlongLinesUpToTheirCarriageReturn) {
  Fixture f;
  f.open();
  const std::string longest = "T1111222281122334455667788EA5F";
  // One character too many, a very long line split over reads, then a good frame.
  f.link.feed(longest + "0\r");
  f.link.feed(std::string(300, '7'));
  EXPECT_TRUE(drain_all(f.port).empty());
  f.link.feed(std::string(300, '7') + "\rt1230\r" + longest + "\r");
  const std::vector<RxFrame> frames = drain_all(f.port);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(frames[0].frame, make_frame(0x123, {}));
  EXPECT_EQ(frames[1].frame.id, 0x11112222U);
  EXPECT_EQ(f.link.take_output(), "\a\a\r\r");
  EXPECT_EQ(f.port.counters().overlong_lines, 2U);
}

TEST(hal, SlcanPortAnswersBellToMalformedFrameLines) {
  Fixture f;
  f.open();
  f.link.feed("t8000\rt123\rt1239\rt12321\rt12G0\rt1230EA60\rt1230\r");
  const std::vector<RxFrame> frames = drain(f.port);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(f.link.take_output(), "\a\a\a\a\a\a\r");
  EXPECT_EQ(f.port.counters().malformed_lines, 6U);
  EXPECT_EQ(f.port.counters().frames_received, 1U);
}

TEST(hal, SlcanPortDropsAndCountsFramesWhileClosedOrListenOnly) {
  Fixture f;
  f.link.feed("t1230\rT000000010\r");
  EXPECT_TRUE(drain(f.port).empty());
  EXPECT_EQ(f.link.take_output(), "\a\a");
  EXPECT_EQ(f.port.counters().rx_dropped_closed, 2U);

  f.link.feed("L\rt1230\r");
  EXPECT_TRUE(drain(f.port).empty());
  EXPECT_EQ(f.link.take_output(), "\r\a");
  EXPECT_EQ(f.port.counters().rx_dropped_closed, 3U);
  EXPECT_EQ(f.port.state(), BusState::kErrorActive);

  f.link.feed("C\rO\rt1230\rC\rt1230\r");
  EXPECT_EQ(drain(f.port).size(), 1U);
  EXPECT_EQ(f.link.take_output(), "\r\r\r\r\a");
  EXPECT_EQ(f.port.counters().rx_dropped_closed, 4U);
  EXPECT_EQ(f.port.counters().frames_received, 1U);
}

// --- Transmission ---------------------------------------------------------------------------------------

TEST(hal, SlcanPortTransmitsWholeLinesWithOptionalTimestamps) {
  Fixture f;
  f.open();
  EXPECT_EQ(f.port.transmit(make_frame(0x456, {0x11, 0x22, 0x33})), TxResult::kOk);
  EXPECT_EQ(f.port.transmit(make_frame(0x12ABCDEF, {0xAA, 0x55}, CanFrame::kExtended)), TxResult::kOk);
  EXPECT_EQ(f.link.take_output(), "t4563112233\rT12ABCDEF2AA55\r");

  f.link.feed("Z1\r");
  drain(f.port);
  EXPECT_EQ(f.link.take_output(), "\r");
  f.clock.now = 1700000000123456;  // 20.123 s into the minute: 20123 = 0x4E9B
  EXPECT_EQ(f.port.transmit(make_frame(0x456, {0x11})), TxResult::kOk);
  EXPECT_EQ(f.link.take_output(), "t4561114E9B\r");
  EXPECT_EQ(f.port.counters().frames_transmitted, 3U);
}

TEST(hal, SlcanPortListenOnlyStillTransmits) {
  Fixture f;
  f.link.feed("L\r");
  drain(f.port);
  f.link.take_output();
  EXPECT_EQ(f.port.transmit(make_frame(0x123, {})), TxResult::kOk);
  EXPECT_EQ(f.link.take_output(), "t1230\r");
}

TEST(hal, SlcanPortRefusesToTransmitOnAClosedChannel) {
  Fixture f;
  EXPECT_EQ(f.port.transmit(make_frame(0x123, {1})), TxResult::kError);
  EXPECT_TRUE(f.link.output.empty());
  EXPECT_EQ(f.port.counters().tx_closed, 1U);
}

TEST(hal, SlcanPortRefusesFramesSlcanCannotCarry) {
  Fixture f;
  f.open();
  EXPECT_EQ(f.port.transmit(make_frame(0x123, {1, 2}, CanFrame::kFd)), TxResult::kError);
  EXPECT_EQ(f.port.transmit(make_frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}, CanFrame::kError)), TxResult::kError);
  EXPECT_EQ(f.port.transmit(make_frame(0x800, {})), TxResult::kError);
  EXPECT_TRUE(f.link.output.empty());
  EXPECT_EQ(f.port.counters().tx_unrepresentable, 3U);
}

TEST(hal, SlcanPortAnswersOverrunWhenTheLineDoesNotFitWhole) {
  Fixture f;
  f.open();
  const CanFrame frame = make_frame(0x456, {0x11, 0x22, 0x33});  // "t4563112233\r": 12 bytes
  f.link.space = 11;
  EXPECT_EQ(f.port.transmit(frame), TxResult::kOverrun);
  EXPECT_TRUE(f.link.output.empty());
  EXPECT_EQ(f.port.counters().tx_overruns, 1U);

  f.link.space = 12;
  EXPECT_EQ(f.port.transmit(frame), TxResult::kOk);
  EXPECT_EQ(f.link.take_output(), "t4563112233\r");
  EXPECT_EQ(f.link.space, 0U);
  EXPECT_EQ(f.port.transmit(make_frame(0x1, {})), TxResult::kOverrun);
  EXPECT_EQ(f.port.counters().tx_overruns, 2U);
  EXPECT_EQ(f.port.counters().frames_transmitted, 1U);
}

TEST(hal, SlcanPortCountsALinkThatBreaksItsWriteSpacePromise) {
  Fixture f;
  f.open();
  f.link.short_writes = true;
  EXPECT_EQ(f.port.transmit(make_frame(0x123, {})), TxResult::kError);
  EXPECT_EQ(f.port.counters().tx_link_errors, 1U);
  f.link.feed("V\r");
  drain(f.port);
  EXPECT_EQ(f.port.counters().answers_dropped, 1U);
}

TEST(hal, SlcanPortDropsAnswersThatDoNotFitWholeButStillActs) {
  Fixture f;
  f.link.space = 0;
  f.link.feed("O\r");
  drain(f.port);
  EXPECT_EQ(f.port.mode(), SlcanPort::Mode::kOpen);
  EXPECT_EQ(f.port.counters().answers_dropped, 1U);

  f.link.space = 5;  // "V1013\r" needs 6
  f.link.feed("V\rt1230\r");
  EXPECT_EQ(drain(f.port).size(), 1U);
  EXPECT_EQ(f.link.take_output(), "\r");  // the frame's CR fitted, the version reply did not
  EXPECT_EQ(f.port.counters().answers_dropped, 2U);
}

// --- Flood bound ----------------------------------------------------------------------------------------

TEST(hal, SlcanPortBoundsTheBytesOfOneDrainRound) {
  FakeSerialLink link;
  FakeClock clock;
  SlcanPortOptions options;
  options.max_bytes_per_round = 60;
  SlcanPort port(link, clock, options);
  link.feed("O\r");
  drain(port);
  link.take_output();

  // 1000 six-byte lines: a round ends after 60 bytes, i.e. 10 frames, with the rest left in the link.
  std::string flood;
  for (int i = 0; i < 1000; ++i) {
    flood += "t1230\r";
  }
  link.feed(flood);
  const std::vector<RxFrame> first = drain(port);
  EXPECT_EQ(first.size(), 10U);
  EXPECT_LE(link.bytes_read(), 2U + 60U + 64U);  // the handshake, the budget, one read chunk ahead
  EXPECT_EQ(port.counters().rounds_at_budget, 1U);

  std::size_t total = first.size();
  int rounds = 1;
  while (total < 1000U) {
    const std::vector<RxFrame> more = drain(port);
    ASSERT_LE(more.size(), 10U);
    ASSERT_FALSE(more.empty());
    total += more.size();
    ++rounds;
  }
  EXPECT_EQ(rounds, 100);
  EXPECT_EQ(link.take_output(), std::string(1000, '\r'));
  EXPECT_TRUE(drain(port).empty());
}

TEST(hal, SlcanPortDefaultBudgetStopsAFloodOfGarbage) {
  Fixture f;
  f.open();
  f.link.feed(std::string(100000, 'x'));
  EXPECT_TRUE(drain(f.port).empty());
  EXPECT_LE(f.link.bytes_read(), 7U + 256U + 64U);
  EXPECT_EQ(f.port.counters().rounds_at_budget, 1U);
}

TEST(hal, SlcanPortAZeroBudgetStillMakesProgress) {
  FakeSerialLink link;
  FakeClock clock;
  SlcanPortOptions options;
  options.max_bytes_per_round = 0;
  SlcanPort port(link, clock, options);
  link.feed("O\rt1230\r");
  const std::vector<RxFrame> frames = drain_all(port);
  EXPECT_EQ(frames.size(), 1U);
  EXPECT_EQ(link.take_output(), "\r\r");
}

}  // namespace
}  // namespace mu::hal
