#pragma once
// Controller state from SocketCAN error frames, shared by the SocketCAN port (live error frames) and the
// replay port (error frames recorded in a log by `candump -e`), so that a replayed log drives the same
// BusState sequence the live ECU saw.
//
// An error frame carries its class bits in the identifier (CanFrame::kError set, id = class mask) and
// details in the 8 data bytes. Values from linux/can/error.h (docs/background.md 3.3); socketcan_port.cpp
// checks them against the kernel header.

#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"

namespace mu::hal::can_error {

// Error classes (identifier bits).
inline constexpr std::uint32_t kTxTimeout = 0x001U;
inline constexpr std::uint32_t kLostArbitration = 0x002U;
inline constexpr std::uint32_t kController = 0x004U;  // details in data[kControllerByte]
inline constexpr std::uint32_t kProtocol = 0x008U;
inline constexpr std::uint32_t kTransceiver = 0x010U;
inline constexpr std::uint32_t kNoAck = 0x020U;
inline constexpr std::uint32_t kBusOff = 0x040U;
inline constexpr std::uint32_t kBusError = 0x080U;
inline constexpr std::uint32_t kRestarted = 0x100U;
inline constexpr std::uint32_t kCounters = 0x200U;

// The classes the SocketCAN port subscribes to: state changes, plus the two that explain a TX queue that
// does not drain (no ACK, TX timeout). Bus errors and arbitration losses are left out: they can arrive
// at the bit rate and would flood the receive queue.
inline constexpr std::uint32_t kSubscribedClasses = kTxTimeout | kController | kNoAck | kBusOff | kRestarted;

// Controller status bits in data[kControllerByte].
inline constexpr std::size_t kControllerByte = 1;
inline constexpr std::uint8_t kRxOverflow = 0x01U;
inline constexpr std::uint8_t kTxOverflow = 0x02U;
inline constexpr std::uint8_t kRxWarning = 0x04U;
inline constexpr std::uint8_t kTxWarning = 0x08U;
inline constexpr std::uint8_t kRxPassive = 0x10U;
inline constexpr std::uint8_t kTxPassive = 0x20U;
inline constexpr std::uint8_t kActive = 0x40U;  // back to error-active (kernel 4.x and later)

// The state a controller status byte reports, the worse of its RX and TX sides; `current` when the byte
// only reports overflows.
constexpr BusState state_from_controller_status(std::uint8_t status, BusState current) {
  if ((status & (kRxPassive | kTxPassive)) != 0U) {
    return BusState::kErrorPassive;
  }
  if ((status & (kRxWarning | kTxWarning)) != 0U) {
    return BusState::kErrorWarning;
  }
  if ((status & kActive) != 0U) {
    return BusState::kErrorActive;
  }
  return current;
}

// The bus state after `frame`. A restart clears the error counters (error-active), a controller status in
// the same frame refines that, and bus-off overrides everything. Classes that say nothing about the
// state (no ACK, protocol errors, ...) and frames that are not error frames leave it unchanged.
constexpr BusState next_bus_state(BusState current, const CanFrame& frame) {
  if (!frame.is_error()) {
    return current;
  }
  BusState state = current;
  if ((frame.id & kRestarted) != 0U) {
    state = BusState::kErrorActive;
  }
  if ((frame.id & kController) != 0U && frame.len > kControllerByte) {
    state = state_from_controller_status(frame.data[kControllerByte], state);
  }
  if ((frame.id & kBusOff) != 0U) {
    state = BusState::kBusOff;
  }
  return state;
}

}  // namespace mu::hal::can_error
