// E2E Profile 1 (docs/can_interface.md 3) against published check values and an independent
// long-division CRC, and the receiver rules of the matrix, one status at a time.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "can_dbc/e2e_p1.hpp"

namespace {

using mu::e2e::P1Receiver;
using mu::e2e::P1Sender;
using mu::e2e::P1Status;
using Frame = std::array<std::uint8_t, 8>;

constexpr std::uint16_t kDataId = 0x00B0;

// Remainder of M(x) * x^8 modulo G(x) = x^8 + x^4 + x^3 + x^2 + 1 (0x11D), one message bit at a time on the
// augmented message: the definition of a CRC with init 0 and no reflection, not the shift-register shortcut
// the library uses.
std::uint8_t crc_by_long_division(const std::vector<std::uint8_t>& message) {
  std::vector<unsigned> bits;
  for (const std::uint8_t byte : message) {
    for (int i = 7; i >= 0; --i) {
      bits.push_back((byte >> static_cast<unsigned>(i)) & 1u);
    }
  }
  bits.insert(bits.end(), 8, 0u);
  unsigned remainder = 0;
  for (const unsigned bit : bits) {
    remainder = (remainder << 1u) | bit;
    if ((remainder & 0x100u) != 0u) {
      remainder ^= 0x11Du;
    }
  }
  return static_cast<std::uint8_t>(remainder);
}

std::vector<std::uint8_t> bytes_of(const char* text) {
  return std::vector<std::uint8_t>(text, text + std::strlen(text));
}

Frame frame_with_counter(std::uint8_t counter, std::uint16_t data_id = kDataId, Frame payload = {}) {
  mu::e2e::p1_protect(payload.data(), payload.size(), data_id, counter);
  return payload;
}

P1Status check(P1Receiver& rx, const Frame& frame) { return rx.check(frame.data(), frame.size()); }

// A receiver whose reference counter is `reference` (accepted as the first frame).
P1Receiver receiver_at(std::uint8_t reference, std::uint8_t max_delta = 3) {
  P1Receiver rx(kDataId, max_delta);
  EXPECT_EQ(check(rx, frame_with_counter(reference)), P1Status::kOkInitial);
  return rx;
}

constexpr std::uint8_t next(std::uint8_t counter, unsigned steps = 1) {
  return static_cast<std::uint8_t>((counter + steps) % 15u);
}

// ---- CRC ----

constexpr std::array<std::uint8_t, 9> kCheckInput = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
static_assert(mu::e2e::crc8_0x1d(kCheckInput.data(), kCheckInput.size()) == 0x37,
              "CRC-8 0x1D/init 0/xorout 0 check value (can_matrix.md; CRC-8/GSM-A in the CRC catalogue)");

TEST(E2eCrc, CheckValueOver123456789) {
  const auto input = bytes_of("123456789");
  EXPECT_EQ(mu::e2e::crc8_0x1d(input.data(), input.size()), 0x37);
  EXPECT_EQ(crc_by_long_division(input), 0x37) << "the oracle itself";
}

TEST(E2eCrc, EmptyInputReturnsTheSeed) {
  EXPECT_EQ(mu::e2e::crc8_0x1d(nullptr, 0), 0x00);
  EXPECT_EQ(mu::e2e::crc8_0x1d(nullptr, 0, 0x5A), 0x5A);
}

TEST(E2eCrc, MatchesLongDivisionOnRandomData) {
  std::mt19937 rng(20240601u);
  std::uniform_int_distribution<unsigned> byte(0, 255);
  for (std::size_t length = 0; length <= 64; ++length) {
    for (int repeat = 0; repeat < 20; ++repeat) {
      std::vector<std::uint8_t> data(length);
      for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
      ASSERT_EQ(mu::e2e::crc8_0x1d(data.data(), data.size()), crc_by_long_division(data))
          << "length " << length;
    }
  }
}

TEST(E2eCrc, ContinuesAcrossChunks) {
  const auto input = bytes_of("123456789");
  const std::uint8_t head = mu::e2e::crc8_0x1d(input.data(), 4);
  EXPECT_EQ(mu::e2e::crc8_0x1d(input.data() + 4, 5, head), 0x37);
}

TEST(E2eCrc, P1CrcCoversDataIdLowHighThenBytesOneToEnd) {
  std::mt19937 rng(7u);
  std::uniform_int_distribution<unsigned> byte(0, 255);
  for (int repeat = 0; repeat < 200; ++repeat) {
    Frame payload{};
    for (auto& b : payload) b = static_cast<std::uint8_t>(byte(rng));
    const auto data_id = static_cast<std::uint16_t>(byte(rng) << 8u | byte(rng));
    std::vector<std::uint8_t> covered = {static_cast<std::uint8_t>(data_id & 0xFFu),
                                         static_cast<std::uint8_t>(data_id >> 8u)};
    covered.insert(covered.end(), payload.begin() + 1, payload.end());
    ASSERT_EQ(mu::e2e::p1_crc(data_id, payload.data(), payload.size()), crc_by_long_division(covered));
  }
}

// ---- Published Profile 1 vectors (DataID 0x0123, 8 zero bytes; e2e package tests/test_p01.py,
// docs/background.md 4.2) ----

constexpr Frame protected_zero_frame(std::uint8_t counter) {
  Frame payload{};
  mu::e2e::p1_protect(payload.data(), payload.size(), 0x0123, counter);
  return payload;
}
static_assert(protected_zero_frame(0)[0] == 0xCC && protected_zero_frame(1)[0] == 0x91,
              "p1_protect is usable at compile time and gives the published vectors");

constexpr P1Status second_status_after(std::uint8_t first, std::uint8_t second) {
  P1Receiver rx(0x0123);
  const Frame a = protected_zero_frame(first);
  const Frame b = protected_zero_frame(second);
  static_cast<void>(rx.check(a.data(), a.size()));
  return rx.check(b.data(), b.size());
}
static_assert(second_status_after(14, 0) == P1Status::kOk && second_status_after(3, 3) == P1Status::kRepeated,
              "the receiver is usable at compile time");

TEST(E2eP1, PublishedVectorCounter0) {
  Frame payload{};
  mu::e2e::p1_protect(payload.data(), payload.size(), 0x0123, 0);
  EXPECT_EQ(payload[0], 0xCC);
  EXPECT_EQ(payload[1], 0x00);
}

TEST(E2eP1, PublishedVectorCounter1) {
  Frame payload{};
  mu::e2e::p1_protect(payload.data(), payload.size(), 0x0123, 1);
  EXPECT_EQ(payload[0], 0x91);
  EXPECT_EQ(payload[1], 0x01);
}

TEST(E2eP1, SenderReproducesThePublishedSequence) {
  P1Sender sender(0x0123);
  Frame first{};
  Frame second{};
  sender.protect(first.data(), first.size());
  sender.protect(second.data(), second.size());
  EXPECT_EQ(first[0], 0xCC);
  EXPECT_EQ(second[0], 0x91);
  EXPECT_EQ(second[1], 0x01);
}

TEST(E2eP1, ProtectKeepsTheSignalBitsOfByteOne) {
  Frame payload{};
  payload[1] = 0xA0;
  mu::e2e::p1_protect(payload.data(), payload.size(), kDataId, 0x1F);  // only the low nibble may be written
  EXPECT_EQ(payload[1], 0xAF);
  EXPECT_EQ(payload[0], mu::e2e::p1_crc(kDataId, payload.data(), payload.size()));
}

TEST(E2eP1, ProtectLeavesATooShortPayloadUntouched) {
  std::array<std::uint8_t, 1> payload = {0x42};
  mu::e2e::p1_protect(payload.data(), payload.size(), kDataId, 3);
  EXPECT_EQ(payload[0], 0x42);
}

TEST(E2eP1, SenderCounterRunsZeroToFourteenAndWraps) {
  P1Sender sender(kDataId);
  for (unsigned i = 0; i < 40; ++i) {
    Frame payload{};
    sender.protect(payload.data(), payload.size());
    ASSERT_EQ(payload[1] & 0x0Fu, i % 15u) << "frame " << i;
  }
}

// ---- Receiver rules ----

TEST(E2eReceiver, FirstFrameIsInitialThenInSequenceIsOk) {
  P1Receiver rx(kDataId);
  EXPECT_EQ(check(rx, frame_with_counter(4)), P1Status::kOkInitial);
  EXPECT_EQ(check(rx, frame_with_counter(5)), P1Status::kOk);
  EXPECT_EQ(check(rx, frame_with_counter(6)), P1Status::kOk);
  EXPECT_EQ(rx.lost_frames(), 0u);
}

TEST(E2eReceiver, CounterWrapsFromFourteenToZero) {
  P1Receiver rx = receiver_at(13);
  EXPECT_EQ(check(rx, frame_with_counter(14)), P1Status::kOk);
  EXPECT_EQ(check(rx, frame_with_counter(0)), P1Status::kOk);
  EXPECT_EQ(check(rx, frame_with_counter(1)), P1Status::kOk);
}

TEST(E2eReceiver, JumpOfTwoOrThreeIsAcceptedAndCountsLostFrames) {
  P1Receiver rx = receiver_at(2);
  EXPECT_EQ(check(rx, frame_with_counter(4)), P1Status::kOkLost);  // 3 missing
  EXPECT_EQ(rx.lost_frames(), 1u);
  EXPECT_EQ(check(rx, frame_with_counter(7)), P1Status::kOkLost);  // 5 and 6 missing
  EXPECT_EQ(rx.lost_frames(), 3u);
  EXPECT_EQ(check(rx, frame_with_counter(8)), P1Status::kOk);
}

TEST(E2eReceiver, DeltaIsModuloFifteenAcrossTheWrap) {
  P1Receiver rx = receiver_at(13);
  EXPECT_EQ(check(rx, frame_with_counter(0)), P1Status::kOkLost);  // 13 -> 0 skips 14: delta 2, not -13
  EXPECT_EQ(rx.lost_frames(), 1u);
  P1Receiver rx2 = receiver_at(14);
  EXPECT_EQ(check(rx2, frame_with_counter(2)), P1Status::kOkLost);  // 14 -> 2 skips 0, 1: delta 3 (15 unused)
  EXPECT_EQ(rx2.lost_frames(), 2u);
  P1Receiver rx3 = receiver_at(12);
  EXPECT_EQ(check(rx3, frame_with_counter(1)), P1Status::kWrongSequence);  // 12 -> 1 is delta 4
}

TEST(E2eReceiver, JumpAboveMaxDeltaIsWrongSequenceAndTheNextGoodFrameResynchronises) {
  P1Receiver rx = receiver_at(5);
  EXPECT_EQ(check(rx, frame_with_counter(9)), P1Status::kWrongSequence);  // delta 4
  EXPECT_EQ(rx.lost_frames(), 0u) << "a discarded frame does not count lost frames";
  EXPECT_EQ(check(rx, frame_with_counter(10)), P1Status::kOkInitial);
  EXPECT_EQ(check(rx, frame_with_counter(11)), P1Status::kOk);
}

TEST(E2eReceiver, WrongSequenceDoesNotMoveTheReference) {
  P1Receiver rx = receiver_at(5);
  EXPECT_EQ(check(rx, frame_with_counter(12)), P1Status::kWrongSequence);
  // Still referenced to 5: a copy of frame 5 is a repeat, not the re-synchronising frame.
  EXPECT_EQ(check(rx, frame_with_counter(5)), P1Status::kRepeated);
  EXPECT_EQ(check(rx, frame_with_counter(6)), P1Status::kOkInitial);
}

TEST(E2eReceiver, RepeatedCounterIsDiscardedAndDoesNotRefresh) {
  P1Receiver rx = receiver_at(7);
  EXPECT_EQ(check(rx, frame_with_counter(7)), P1Status::kRepeated);
  EXPECT_EQ(check(rx, frame_with_counter(7)), P1Status::kRepeated);
  EXPECT_FALSE(mu::e2e::p1_accepted(P1Status::kRepeated));
  EXPECT_EQ(check(rx, frame_with_counter(8)), P1Status::kOk) << "the reference is still 7";
  EXPECT_EQ(rx.lost_frames(), 0u);
}

TEST(E2eReceiver, CounterFifteenIsInvalidEvenWithAGoodCrc) {
  P1Receiver rx = receiver_at(14);
  const Frame invalid = frame_with_counter(15);
  ASSERT_EQ(invalid[0], mu::e2e::p1_crc(kDataId, invalid.data(), invalid.size()));
  EXPECT_EQ(check(rx, invalid), P1Status::kInvalidCounter);
  EXPECT_EQ(check(rx, frame_with_counter(0)), P1Status::kOk) << "15 never becomes the reference";
  P1Receiver fresh(kDataId);
  EXPECT_EQ(check(fresh, invalid), P1Status::kInvalidCounter) << "not even as the first frame";
}

TEST(E2eReceiver, WrongCrcIsCheckedBeforeTheCounter) {
  P1Receiver rx = receiver_at(3);
  Frame corrupted = frame_with_counter(15);
  corrupted[0] ^= 0x01u;
  EXPECT_EQ(check(rx, corrupted), P1Status::kWrongCrc);
  Frame jump = frame_with_counter(10);
  jump[0] ^= 0x80u;
  EXPECT_EQ(check(rx, jump), P1Status::kWrongCrc) << "a corrupt frame cannot start a re-synchronisation";
  EXPECT_EQ(check(rx, frame_with_counter(4)), P1Status::kOk);
}

TEST(E2eReceiver, FrameOfAnotherDataIdFailsTheCrc) {
  P1Receiver rx(kDataId);
  EXPECT_EQ(check(rx, frame_with_counter(0, 0x00B1)), P1Status::kWrongCrc);
  // DataIDMode BOTH: the high byte is covered too.
  EXPECT_EQ(check(rx, frame_with_counter(0, static_cast<std::uint16_t>(kDataId | 0x0100u))),
            P1Status::kWrongCrc);
  EXPECT_EQ(check(rx, frame_with_counter(0)), P1Status::kOkInitial);
}

TEST(E2eReceiver, WrongLengthIsRejectedBeforeAnythingElse) {
  P1Receiver rx = receiver_at(0);
  const Frame good = frame_with_counter(1);
  EXPECT_EQ(rx.check(good.data(), 7), P1Status::kWrongLength);
  EXPECT_EQ(rx.check(good.data(), 1), P1Status::kWrongLength);
  EXPECT_EQ(rx.check(nullptr, 0), P1Status::kWrongLength);
  std::array<std::uint8_t, 9> longer{};
  mu::e2e::p1_protect(longer.data(), longer.size(), kDataId, 1);
  EXPECT_EQ(rx.check(longer.data(), longer.size()), P1Status::kWrongLength);
  EXPECT_EQ(check(rx, good), P1Status::kOk) << "rejected lengths leave the reference at 0";
}

TEST(E2eReceiver, ConfiguredLengthIsHonoured) {
  P1Receiver rx(kDataId, 3, 4);
  std::array<std::uint8_t, 4> short_frame{};
  mu::e2e::p1_protect(short_frame.data(), short_frame.size(), kDataId, 0);
  EXPECT_EQ(rx.check(short_frame.data(), short_frame.size()), P1Status::kOkInitial);
  const Frame eight = frame_with_counter(1);
  EXPECT_EQ(check(rx, eight), P1Status::kWrongLength);
}

TEST(E2eReceiver, MaxDeltaOneTurnsEveryGapIntoWrongSequence) {
  P1Receiver rx = receiver_at(0, 1);
  EXPECT_EQ(check(rx, frame_with_counter(2)), P1Status::kWrongSequence);
}

TEST(E2eReceiver, ResetStartsOverWithoutLostFrames) {
  P1Receiver rx = receiver_at(0);
  EXPECT_EQ(check(rx, frame_with_counter(3)), P1Status::kOkLost);
  ASSERT_EQ(rx.lost_frames(), 2u);
  rx.reset();
  EXPECT_EQ(rx.lost_frames(), 0u);
  EXPECT_EQ(check(rx, frame_with_counter(3)), P1Status::kOkInitial) << "no reference after reset";
}

TEST(E2eReceiver, EveryRejectionLeavesTheReferenceUnchanged) {
  for (std::uint8_t reference = 0; reference < 15; ++reference) {
    P1Receiver rx = receiver_at(reference);
    Frame bad_crc = frame_with_counter(next(reference));
    bad_crc[3] ^= 0x10u;
    EXPECT_EQ(check(rx, bad_crc), P1Status::kWrongCrc);
    EXPECT_EQ(check(rx, frame_with_counter(15)), P1Status::kInvalidCounter);
    EXPECT_EQ(check(rx, frame_with_counter(reference)), P1Status::kRepeated);
    EXPECT_EQ(rx.check(bad_crc.data(), 5), P1Status::kWrongLength);
    EXPECT_EQ(check(rx, frame_with_counter(next(reference))), P1Status::kOk) << "reference " << +reference;
  }
}

TEST(E2eReceiver, AcceptedStatusesAndNames) {
  const std::array<P1Status, 8> all = {
      P1Status::kOk,       P1Status::kOkInitial,     P1Status::kOkLost,
      P1Status::kRepeated, P1Status::kWrongSequence, P1Status::kInvalidCounter,
      P1Status::kWrongCrc, P1Status::kWrongLength};
  std::set<std::string> names;
  for (const P1Status status : all) {
    const bool accepted =
        status == P1Status::kOk || status == P1Status::kOkInitial || status == P1Status::kOkLost;
    EXPECT_EQ(mu::e2e::p1_accepted(status), accepted) << mu::e2e::to_string(status);
    ASSERT_NE(mu::e2e::to_string(status), nullptr);
    names.insert(mu::e2e::to_string(status));
  }
  EXPECT_EQ(names.size(), all.size()) << "every status has its own name";
  EXPECT_STREQ(mu::e2e::to_string(P1Status::kWrongCrc), "WrongCrc");
}

// ---- Property: a sender/receiver pair over random payloads, and every single-bit error is detected ----

TEST(E2eProperty, RandomPayloadsInSequenceAreOkAndEverySingleBitFlipIsWrongCrc) {
  std::mt19937 rng(0xE2E1u);
  std::uniform_int_distribution<unsigned> byte(0, 255);
  for (const std::uint16_t data_id : {std::uint16_t{0x00B0}, std::uint16_t{0x00C0}, std::uint16_t{0x0310}}) {
    P1Sender sender(data_id);
    P1Receiver rx(data_id);
    for (int i = 0; i < 100; ++i) {  // crosses the counter wrap several times
      Frame payload{};
      for (auto& b : payload) b = static_cast<std::uint8_t>(byte(rng));
      sender.protect(payload.data(), payload.size());
      for (std::size_t bit = 0; bit < 64; ++bit) {
        Frame flipped = payload;
        flipped[bit / 8] = static_cast<std::uint8_t>(flipped[bit / 8] ^ (1u << (bit % 8)));
        ASSERT_EQ(check(rx, flipped), P1Status::kWrongCrc) << "frame " << i << " bit " << bit;
      }
      // The 64 rejected copies must not have disturbed the sequence.
      ASSERT_EQ(check(rx, payload), i == 0 ? P1Status::kOkInitial : P1Status::kOk) << "frame " << i;
    }
    EXPECT_EQ(rx.lost_frames(), 0u);
  }
}

}  // namespace
