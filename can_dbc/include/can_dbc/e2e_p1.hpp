#pragma once
// AUTOSAR E2E Profile 1 protection as docs/can_interface.md 3 fixes it for every frame of this ECU:
// DataIDMode BOTH, CRC in byte 0, 4-bit counter in the low nibble of byte 1, DataID = CAN identifier.
// Header-only and allocation-free so the same code runs on the target, in the host tools and in tests.

#include <cstddef>
#include <cstdint>

namespace mu::e2e {

// CRC-8, polynomial 0x1D, init 0x00, no reflection, final XOR 0x00 (the catalogue name is CRC-8/GSM-A;
// check value 0x37 over "123456789"). Profile 1 is specified with the SAE-J1850 routine seeded 0xFF and a
// final ^0xFF, which cancels to exactly these effective parameters (docs/background.md 4.2).
//
// Bitwise rather than table-driven: a frame covers at most 9 bytes, so the 8 shift/xor steps per byte cost
// well under a microsecond per frame on a Cortex-M4, while a table costs 256 bytes of flash and a
// flash-wait-state load per byte. The loop is also short enough to be checked by eye against the definition.
// Because init and final XOR are both 0, passing the previous result as `crc` continues a computation.
constexpr std::uint8_t crc8_0x1d(const std::uint8_t* data, std::size_t n, std::uint8_t crc = 0) {
  constexpr unsigned kPoly = 0x1Du;
  unsigned reg = crc;
  for (std::size_t i = 0; i < n; ++i) {
    reg ^= data[i];
    for (int bit = 0; bit < 8; ++bit) {
      reg = ((reg & 0x80u) != 0u) ? ((reg << 1u) ^ kPoly) : (reg << 1u);
      reg &= 0xFFu;
    }
  }
  return static_cast<std::uint8_t>(reg);
}

inline constexpr std::size_t kP1CrcByte = 0;
inline constexpr std::size_t kP1CounterByte = 1;
// Shortest payload that has room for the CRC and the counter.
inline constexpr std::size_t kP1MinLength = 2;
// Profile 1 is a classical-CAN profile: every frame of this matrix has DLC 8.
inline constexpr std::size_t kP1DefaultLength = 8;
inline constexpr std::uint8_t kP1CounterModulo = 15;  // counter runs 0..14
inline constexpr std::uint8_t kP1InvalidCounter = 15;
inline constexpr std::uint8_t kP1CounterMask = 0x0F;
inline constexpr std::uint8_t kP1SignalBitsMask = 0xF0;  // byte 1 bits 4..7 belong to the frame's signals

constexpr std::uint8_t p1_counter(const std::uint8_t* payload) {
  return static_cast<std::uint8_t>(payload[kP1CounterByte] & kP1CounterMask);
}

// CRC over [DataID low byte, DataID high byte, payload[1 .. length-1]] (DataIDMode BOTH): byte 0 is the CRC
// itself and is excluded.
constexpr std::uint8_t p1_crc(std::uint16_t data_id, const std::uint8_t* payload, std::size_t length) {
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(data_id & 0xFFu),
                                    static_cast<std::uint8_t>(data_id >> 8u)};
  const std::uint8_t crc = crc8_0x1d(id_bytes, 2);
  if (length <= kP1CounterByte) {
    return crc;
  }
  return crc8_0x1d(payload + kP1CounterByte, length - kP1CounterByte, crc);
}

// Writes the counter into byte 1 bits 0..3 (bits 4..7 carry signals and are kept), then the CRC into byte 0.
// A payload shorter than kP1MinLength has no room for the protection and is left untouched; the receiver
// reports it as kWrongLength.
constexpr void p1_protect(std::uint8_t* payload, std::size_t length, std::uint16_t data_id,
                          std::uint8_t counter) {
  if (length < kP1MinLength) {
    return;
  }
  payload[kP1CounterByte] =
      static_cast<std::uint8_t>((payload[kP1CounterByte] & kP1SignalBitsMask) | (counter & kP1CounterMask));
  payload[kP1CrcByte] = p1_crc(data_id, payload, length);
}

class P1Sender {
 public:
  constexpr explicit P1Sender(std::uint16_t data_id) : data_id_(data_id) {}

  constexpr void protect(std::uint8_t* payload, std::size_t length) {
    p1_protect(payload, length, data_id_, counter_);
    counter_ = static_cast<std::uint8_t>((counter_ + 1u) % kP1CounterModulo);
  }

 private:
  std::uint16_t data_id_;
  std::uint8_t counter_ = 0;
};

enum class P1Status : std::uint8_t {
  kOk,
  kOkInitial,  // first frame after start or reset(), or re-synchronisation after kWrongSequence
  kOkLost,     // counter jumped by 2..max_delta: accepted, the missing frames are counted
  kRepeated,
  kWrongSequence,   // counter jumped by more than max_delta
  kInvalidCounter,  // counter value 15
  kWrongCrc,
  kWrongLength,
};

// Only accepted frames may be used and may refresh the frame's timeout.
constexpr bool p1_accepted(P1Status status) {
  return status == P1Status::kOk || status == P1Status::kOkInitial || status == P1Status::kOkLost;
}

constexpr const char* to_string(P1Status status) {
  switch (status) {
    case P1Status::kOk:
      return "Ok";
    case P1Status::kOkInitial:
      return "OkInitial";
    case P1Status::kOkLost:
      return "OkLost";
    case P1Status::kRepeated:
      return "Repeated";
    case P1Status::kWrongSequence:
      return "WrongSequence";
    case P1Status::kInvalidCounter:
      return "InvalidCounter";
    case P1Status::kWrongCrc:
      return "WrongCrc";
    case P1Status::kWrongLength:
      return "WrongLength";
  }
  return "Unknown";
}

// Receiver rules of docs/can_interface.md 3: length, then CRC, then counter. Rejected frames never move the
// reference counter, so a burst of garbage cannot drag the sequence along with it.
class P1Receiver {
 public:
  constexpr explicit P1Receiver(std::uint16_t data_id, std::uint8_t max_delta = 3,
                                std::size_t expected_length = kP1DefaultLength)
      : data_id_(data_id), max_delta_(clamp_max_delta(max_delta)), expected_length_(expected_length) {}

  [[nodiscard]] constexpr P1Status check(const std::uint8_t* payload, std::size_t length) {
    if (length != expected_length_ || length < kP1MinLength) {
      return P1Status::kWrongLength;
    }
    if (payload[kP1CrcByte] != p1_crc(data_id_, payload, length)) {
      return P1Status::kWrongCrc;
    }
    const std::uint8_t counter = p1_counter(payload);
    if (counter == kP1InvalidCounter) {
      return P1Status::kInvalidCounter;
    }
    return check_sequence(counter);
  }

  constexpr std::uint32_t lost_frames() const { return lost_frames_; }

  constexpr void reset() {
    state_ = State::kNoReference;
    lost_frames_ = 0;
  }

 private:
  enum class State : std::uint8_t { kNoReference, kTracking, kResync };

  // Delta 1 must always be in sequence, and a delta of 15 would alias 0 (a repeat).
  static constexpr std::uint8_t clamp_max_delta(std::uint8_t max_delta) {
    if (max_delta < 1u) {
      return 1;
    }
    return max_delta > kP1CounterModulo - 1u ? static_cast<std::uint8_t>(kP1CounterModulo - 1u) : max_delta;
  }

  constexpr std::uint8_t delta_to(std::uint8_t counter) const {
    return static_cast<std::uint8_t>((counter + kP1CounterModulo - reference_) % kP1CounterModulo);
  }

  constexpr P1Status accept(std::uint8_t counter, P1Status status) {
    reference_ = counter;
    state_ = State::kTracking;
    return status;
  }

  constexpr void count_lost(std::uint8_t delta) {
    const std::uint32_t lost = delta - 1u;
    lost_frames_ = (lost_frames_ > UINT32_MAX - lost) ? UINT32_MAX : lost_frames_ + lost;
  }

  constexpr P1Status check_sequence(std::uint8_t counter) {
    if (state_ == State::kNoReference) {
      return accept(counter, P1Status::kOkInitial);
    }
    const std::uint8_t delta = delta_to(counter);
    // A copy of the last accepted frame stays a repeat even while re-synchronising: its data was used
    // already.
    if (delta == 0u) {
      return P1Status::kRepeated;
    }
    if (state_ == State::kResync) {
      return accept(counter, P1Status::kOkInitial);
    }
    if (delta == 1u) {
      return accept(counter, P1Status::kOk);
    }
    if (delta <= max_delta_) {
      count_lost(delta);
      return accept(counter, P1Status::kOkLost);
    }
    state_ = State::kResync;
    return P1Status::kWrongSequence;
  }

  std::uint16_t data_id_;
  std::uint8_t max_delta_;
  std::size_t expected_length_;
  State state_ = State::kNoReference;
  std::uint8_t reference_ = 0;
  std::uint32_t lost_frames_ = 0;
};

}  // namespace mu::e2e
