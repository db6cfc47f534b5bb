#pragma once
// SocketCAN port (Linux CAN_RAW) for the live host ECU. Host only.
//
// One non-blocking raw socket bound to one interface, with exact-ID receive filters for the frames the
// ECU consumes, error frames subscribed and turned into BusState, and SO_TIMESTAMPNS reception times
// converted to CLOCK_MONOTONIC (the clock hal::HostClock reads). Neither receive() nor transmit() ever
// waits: receive() drains the socket until EAGAIN, a full TX queue (ENOBUFS/EAGAIN) is a counted
// kOverrun, and the caller keeps the latest value of the frame for its next cycle.
//
// The pieces that need no CAN-capable kernel are free functions (filters, frame conversion, cmsg parsing,
// clock conversion, errno classification), so they are unit-tested on any Linux machine.

#include <linux/can.h>
#include <sys/socket.h>

#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"

namespace mu::hal {

namespace socketcan {

// An identifier the port receives: 11-bit unless `extended`.
struct RxId {
  std::uint32_t id;
  bool extended;
};

inline constexpr std::size_t kMaxRxIds = 32;

bool is_valid_rx_id(RxId id);

// The kernel filter that passes exactly this identifier as a data frame: the mask includes the EFF and
// RTR flag bits, so neither the 29-bit ID ...123 nor a remote request 0x123 matches 0x123
// (kernel can.rst, "exact-ID fast path").
can_filter exact_filter(RxId id);

// Kernel frame (CAN_MTU or CANFD_MTU bytes, as read) to the project's frame; false for any other size
// or a frame that could not exist on a bus.
bool decode_kernel_frame(const canfd_frame& raw, std::size_t size, CanFrame& out);

// The project's frame to the kernel's; returns the number of bytes to write (CAN_MTU or CANFD_MTU), or 0
// for a frame that is not well formed.
std::size_t encode_kernel_frame(const CanFrame& frame, canfd_frame& out);

// What the ancillary data of one recvmsg carried.
struct Ancillary {
  bool has_timestamp = false;
  std::int64_t timestamp_ns = 0;  // SCM_TIMESTAMPNS: CLOCK_REALTIME of the kernel's reception
  bool has_drop_count = false;
  std::uint32_t drop_count = 0;  // SO_RXQ_OVFL: frames this socket lost to a full queue, since it opened
};

// Walks the control messages of `message`; unknown ones and ones too short for their type are ignored.
Ancillary parse_ancillary(const msghdr& message);

// The kernel stamps frames on CLOCK_REALTIME, the scheduler runs on CLOCK_MONOTONIC: carry the frame's
// age over, sampled from both clocks just after reading it. A stamp in the future (the wall clock was
// stepped back meanwhile) counts as age 0.
std::int64_t monotonic_reception_us(std::int64_t stamp_realtime_ns, std::int64_t realtime_now_ns,
                                    std::int64_t monotonic_now_ns);

// A failed send: a full queue is an overrun, unless the controller is bus-off (it will not drain).
TxResult classify_send_error(int error_number, BusState state);

}  // namespace socketcan

enum class OpenStatus : std::uint8_t {
  kOk,
  kNoCanSupport,      // socket(AF_CAN) failed with EAFNOSUPPORT/EPROTONOSUPPORT
  kNoSuchInterface,   // ENODEV when resolving the name
  kNotCanInterface,   // the interface exists, but bind() says it is no CAN device
  kInterfaceDown,     // exists and is CAN, but not up
  kBadInterfaceName,  // empty or longer than IFNAMSIZ - 1
  kBadReceiveIds,     // more than kMaxRxIds, or an identifier out of range
  kSystemError,       // any other failure of `operation`
};

struct OpenResult {
  OpenStatus status = OpenStatus::kOk;
  int error_number = 0;        // errno of the failed call
  const char* operation = "";  // the call that failed, e.g. "setsockopt(CAN_RAW_FILTER)"
};

// One sentence on what went wrong and what to do about it.
const char* describe(OpenStatus status);

class SocketCanPort final : public CanPort {
 public:
  struct Counters {
    std::size_t rx_frames = 0;
    std::size_t rx_invalid = 0;    // a read of neither CAN_MTU nor CANFD_MTU bytes, or a malformed frame
    std::size_t rx_errors = 0;     // recvmsg failed with something other than EAGAIN (e.g. ENETDOWN)
    std::uint32_t rx_dropped = 0;  // kernel count of frames lost to a full socket queue (SO_RXQ_OVFL)
    std::size_t error_frames = 0;
    std::size_t tx_frames = 0;
    std::size_t tx_overruns = 0;
    std::size_t tx_bus_off = 0;
    std::size_t tx_errors = 0;
    int last_errno = 0;  // of the last rx or tx error
  };

  SocketCanPort() = default;
  ~SocketCanPort();
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  // Opens, configures and binds the socket; on failure nothing stays open. Receives only `ids`.
  OpenResult open(const char* interface, const socketcan::RxId* ids, std::size_t count);
  void close();
  bool is_open() const { return fd_ >= 0; }

  bool receive(RxFrame& out) override;
  TxResult transmit(const CanFrame& frame) override;
  // Error-active from open() until an error frame says otherwise: vcan never sends any.
  BusState state() const override { return state_; }

  const Counters& counters() const { return counters_; }

 private:
  enum class ReadOutcome : std::uint8_t { kFrame, kDiscarded, kEmpty };

  ReadOutcome read_one(RxFrame& out);
  std::int64_t reception_time_us(const socketcan::Ancillary& ancillary);
  OpenResult configure(const socketcan::RxId* ids, std::size_t count);
  OpenResult bind_to(const char* interface);

  int fd_ = -1;
  bool fd_frames_ = false;  // CAN_RAW_FD_FRAMES accepted by the kernel
  BusState state_ = BusState::kErrorActive;
  bool has_received_ = false;
  std::int64_t last_rx_us_ = 0;
  Counters counters_{};
};

}  // namespace mu::hal
