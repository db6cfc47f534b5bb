#pragma once
// One CAN frame (classical, FD or error frame) as the HAL and the log tools exchange it.
//
// The layout is the project's own, not the kernel's struct can_frame: flags live in their own byte so that
// the identifier is always a plain number (no CAN_EFF_FLAG/CAN_RTR_FLAG/CAN_ERR_FLAG bits mixed in), and one
// type covers classical and FD payloads. Constants follow linux/can.h (docs/background.md section 3.4).

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace mu::hal {

struct CanFrame {
  static constexpr std::size_t kMaxData = 64;
  static constexpr std::size_t kMaxClassicalData = 8;
  static constexpr std::uint32_t kMaxStandardId = 0x7FFU;       // CAN_SFF_MASK
  static constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFFU;  // CAN_EFF_MASK, also CAN_ERR_MASK

  static constexpr std::uint8_t kExtended = 0x01U;
  static constexpr std::uint8_t kRtr = 0x02U;
  static constexpr std::uint8_t kError = 0x04U;  // id holds the error class bits (CAN_ERR_TX_TIMEOUT ...)
  static constexpr std::uint8_t kFd = 0x08U;
  static constexpr std::uint8_t kBrs = 0x10U;  // FD only
  static constexpr std::uint8_t kEsi = 0x20U;  // FD only
  static constexpr std::uint8_t kKnownFlags = kExtended | kRtr | kError | kFd | kBrs | kEsi;

  std::uint32_t id;
  std::uint8_t flags;
  std::uint8_t len;  // payload bytes; for RTR the requested length
  std::array<std::uint8_t, kMaxData> data;

  constexpr bool has(std::uint8_t flag) const { return (flags & flag) != 0; }
  constexpr bool is_extended() const { return has(kExtended); }
  constexpr bool is_rtr() const { return has(kRtr); }
  constexpr bool is_error() const { return has(kError); }
  constexpr bool is_fd() const { return has(kFd); }
  constexpr bool has_brs() const { return has(kBrs); }
  constexpr bool has_esi() const { return has(kEsi); }

  // Bytes of data[] that carry meaning: an RTR frame's len is a request, not payload.
  constexpr std::size_t payload_size() const { return is_rtr() ? 0U : len; }
};

static_assert(std::is_trivially_copyable_v<CanFrame>,
              "frames are copied into mailboxes and queues with memcpy");
static_assert(std::is_standard_layout_v<CanFrame>, "frames cross the C boundary of target drivers");

// CAN FD payload lengths reachable with a 4-bit DLC (ISO 11898-1:2015).
constexpr bool is_valid_fd_length(std::size_t length) {
  return length <= 8U || length == 12U || length == 16U || length == 20U || length == 24U || length == 32U ||
         length == 48U || length == 64U;
}

constexpr bool has_valid_identifier(const CanFrame& frame) {
  const bool wide = frame.is_extended() || frame.is_error();
  return frame.id <= (wide ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId);
}

// The kernel marks an error frame only with CAN_ERR_FLAG, never with EFF, RTR or FD, and BRS/ESI exist only
// in the FD frame format.
constexpr bool has_consistent_flags(const CanFrame& frame) {
  if ((frame.flags | CanFrame::kKnownFlags) != CanFrame::kKnownFlags) {
    return false;
  }
  if (frame.is_error() && (frame.is_extended() || frame.is_rtr() || frame.is_fd())) {
    return false;
  }
  if (frame.is_fd()) {
    return !frame.is_rtr();
  }
  return !frame.has_brs() && !frame.has_esi();
}

constexpr bool has_valid_length(const CanFrame& frame) {
  return frame.is_fd() ? is_valid_fd_length(frame.len) : frame.len <= CanFrame::kMaxClassicalData;
}

// True when the frame could exist on a bus: the only frames the log writer emits and the log reader delivers.
constexpr bool is_well_formed(const CanFrame& frame) {
  return has_consistent_flags(frame) && has_valid_identifier(frame) && has_valid_length(frame);
}

// The frame format of the ECU's inputs (docs/can_interface.md 2.1): the ECU ignores every other frame with
// their IDs, and mu_decode says so instead of decoding them.
constexpr bool is_classical_data_frame(const CanFrame& frame) {
  return !frame.is_extended() && !frame.is_rtr() && !frame.is_fd() && !frame.is_error();
}

// Equal as bus frames: bytes of data[] beyond the payload are ignored.
constexpr bool operator==(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.flags != b.flags || a.len != b.len) {
    return false;
  }
  for (std::size_t i = 0; i < a.payload_size(); ++i) {
    if (a.data[i] != b.data[i]) {
      return false;
    }
  }
  return true;
}

constexpr bool operator!=(const CanFrame& a, const CanFrame& b) { return !(a == b); }

}  // namespace mu::hal
