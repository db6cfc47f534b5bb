#include "hal/socketcan_port.hpp"

#include <errno.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstring>

#include "hal/can_error_frame.hpp"

namespace mu::hal {

// The shared error-frame constants must be the kernel's.
static_assert(can_error::kTxTimeout == CAN_ERR_TX_TIMEOUT && can_error::kLostArbitration == CAN_ERR_LOSTARB &&
              can_error::kController == CAN_ERR_CRTL && can_error::kProtocol == CAN_ERR_PROT &&
              can_error::kTransceiver == CAN_ERR_TRX && can_error::kNoAck == CAN_ERR_ACK &&
              can_error::kBusOff == CAN_ERR_BUSOFF && can_error::kBusError == CAN_ERR_BUSERROR &&
              can_error::kRestarted == CAN_ERR_RESTARTED && can_error::kCounters == CAN_ERR_CNT);
static_assert(can_error::kRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW &&
              can_error::kTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              can_error::kRxWarning == CAN_ERR_CRTL_RX_WARNING &&
              can_error::kTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              can_error::kRxPassive == CAN_ERR_CRTL_RX_PASSIVE &&
              can_error::kTxPassive == CAN_ERR_CRTL_TX_PASSIVE && can_error::kActive == CAN_ERR_CRTL_ACTIVE);
static_assert(CanFrame::kMaxData == CANFD_MAX_DLEN && CanFrame::kMaxClassicalData == CAN_MAX_DLEN);

namespace socketcan {
namespace {

constexpr std::int64_t kNanosPerMicro = 1000;
constexpr std::int64_t kNanosPerSecond = 1000000000;

template <typename T>
bool read_payload(const cmsghdr& header, T& out) {
  if (header.cmsg_len < CMSG_LEN(sizeof(T))) {
    return false;
  }
  // CMSG_DATA need not be aligned for T.
  std::memcpy(&out, CMSG_DATA(&header), sizeof(T));
  return true;
}

std::int64_t realtime_ns(const timespec& time) {
  return static_cast<std::int64_t>(time.tv_sec) * kNanosPerSecond + static_cast<std::int64_t>(time.tv_nsec);
}

std::uint8_t flags_from_kernel(canid_t can_id, std::size_t size, std::uint8_t fd_flags) {
  std::uint8_t flags = 0;
  if ((can_id & CAN_ERR_FLAG) != 0U) {
    flags |= CanFrame::kError;
  } else if ((can_id & CAN_EFF_FLAG) != 0U) {
    flags |= CanFrame::kExtended;
  }
  if ((can_id & CAN_RTR_FLAG) != 0U) {
    flags |= CanFrame::kRtr;
  }
  if (size == CANFD_MTU) {
    flags |= CanFrame::kFd;
    flags |= (fd_flags & CANFD_BRS) != 0U ? CanFrame::kBrs : 0U;
    flags |= (fd_flags & CANFD_ESI) != 0U ? CanFrame::kEsi : 0U;
  }
  return flags;
}

canid_t id_mask_for(std::uint8_t flags) {
  return (flags & (CanFrame::kExtended | CanFrame::kError)) != 0U ? CAN_EFF_MASK : CAN_SFF_MASK;
}

}  // namespace

bool is_valid_rx_id(RxId id) { return id.id <= (id.extended ? CAN_EFF_MASK : CAN_SFF_MASK); }

can_filter exact_filter(RxId id) {
  can_filter filter{};
  if (id.extended) {
    filter.can_id = (id.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
    filter.can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_EFF_MASK;
  } else {
    filter.can_id = id.id & CAN_SFF_MASK;
    filter.can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK;
  }
  return filter;
}

bool decode_kernel_frame(const canfd_frame& raw, std::size_t size, CanFrame& out) {
  if (size != CAN_MTU && size != CANFD_MTU) {
    return false;
  }
  CanFrame frame{};
  // A classical frame's byte 5 is padding, not FD flags.
  frame.flags = flags_from_kernel(raw.can_id, size, size == CANFD_MTU ? raw.flags : 0U);
  frame.id = raw.can_id & id_mask_for(frame.flags);
  frame.len = raw.len;
  if (!is_well_formed(frame)) {
    return false;
  }
  std::memcpy(frame.data.data(), raw.data, frame.payload_size());
  out = frame;
  return true;
}

std::size_t encode_kernel_frame(const CanFrame& frame, canfd_frame& out) {
  if (!is_well_formed(frame)) {
    return 0;
  }
  canfd_frame raw{};
  raw.can_id = frame.id;
  if (frame.is_error()) {
    raw.can_id |= CAN_ERR_FLAG;
  } else if (frame.is_extended()) {
    raw.can_id |= CAN_EFF_FLAG;
  }
  if (frame.is_rtr()) {
    raw.can_id |= CAN_RTR_FLAG;
  }
  raw.len = frame.len;
  if (frame.is_fd()) {
    raw.flags = static_cast<__u8>((frame.has_brs() ? CANFD_BRS : 0U) | (frame.has_esi() ? CANFD_ESI : 0U));
  }
  std::memcpy(raw.data, frame.data.data(), frame.payload_size());
  out = raw;
  return frame.is_fd() ? CANFD_MTU : CAN_MTU;
}

Ancillary parse_ancillary(const msghdr& message) {
  Ancillary ancillary{};
  // CMSG_NXTHDR takes a non-const msghdr but only reads it.
  msghdr& walk = const_cast<msghdr&>(message);
  for (cmsghdr* header = CMSG_FIRSTHDR(&walk); header != nullptr; header = CMSG_NXTHDR(&walk, header)) {
    if (header->cmsg_level != SOL_SOCKET) {
      continue;
    }
    if (header->cmsg_type == SCM_TIMESTAMPNS) {
      timespec stamp{};
      if (read_payload(*header, stamp)) {
        ancillary.has_timestamp = true;
        ancillary.timestamp_ns = realtime_ns(stamp);
      }
    } else if (header->cmsg_type == SO_RXQ_OVFL) {
      ancillary.has_drop_count = read_payload(*header, ancillary.drop_count);
    }
  }
  return ancillary;
}

std::int64_t monotonic_reception_us(std::int64_t stamp_realtime_ns, std::int64_t realtime_now_ns,
                                    std::int64_t monotonic_now_ns) {
  const std::int64_t age_ns = realtime_now_ns > stamp_realtime_ns ? realtime_now_ns - stamp_realtime_ns : 0;
  return (monotonic_now_ns - age_ns) / kNanosPerMicro;
}

TxResult classify_send_error(int error_number, BusState state) {
  if (error_number == ENOBUFS || error_number == EAGAIN || error_number == EWOULDBLOCK) {
    return state == BusState::kBusOff ? TxResult::kBusOff : TxResult::kOverrun;
  }
  return TxResult::kError;
}

}  // namespace socketcan

namespace {

// At most this many unusable reads (error frames, malformed frames) per receive() call, so a flood cannot
// hold the cycle; the rest waits in the socket queue for the next call.
constexpr int kMaxDiscardsPerCall = 64;

OpenResult failure(OpenStatus status, int error_number, const char* operation) {
  return OpenResult{status, error_number, operation};
}

OpenResult system_failure(const char* operation) {
  return failure(OpenStatus::kSystemError, errno, operation);
}

template <typename T>
bool set_option(int fd, int level, int name, const T& value) {
  return setsockopt(fd, level, name, &value, sizeof(value)) == 0;
}

std::int64_t read_clock_ns(clockid_t clock) {
  timespec now{};
  static_cast<void>(clock_gettime(clock, &now));
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + static_cast<std::int64_t>(now.tv_nsec);
}

}  // namespace

const char* describe(OpenStatus status) {
  switch (status) {
    case OpenStatus::kOk:
      return "ok";
    case OpenStatus::kNoCanSupport:
      return "this kernel has no SocketCAN support (address family AF_CAN not supported); load the can and "
             "can_raw modules or run on a kernel built with CONFIG_CAN";
    case OpenStatus::kNoSuchInterface:
      return "no such network interface; create it first (e.g. ip link add dev vcan0 type vcan)";
    case OpenStatus::kNotCanInterface:
      return "the interface is not a CAN interface";
    case OpenStatus::kInterfaceDown:
      return "the interface is down; bring it up (e.g. ip link set up vcan0)";
    case OpenStatus::kBadInterfaceName:
      return "the interface name is empty or longer than 15 characters";
    case OpenStatus::kBadReceiveIds:
      return "the receive identifier list is too long or holds an identifier out of range";
    case OpenStatus::kSystemError:
      return "a system call failed";
  }
  return "unknown error";
}

SocketCanPort::~SocketCanPort() { close(); }

void SocketCanPort::close() {
  if (fd_ >= 0) {
    static_cast<void>(::close(fd_));
    fd_ = -1;
  }
}

OpenResult SocketCanPort::open(const char* interface, const socketcan::RxId* ids, std::size_t count) {
  close();
  if (interface == nullptr || interface[0] == '\0' || std::strlen(interface) >= IFNAMSIZ) {
    return failure(OpenStatus::kBadInterfaceName, 0, "");
  }
  if (count > socketcan::kMaxRxIds || (count != 0U && ids == nullptr)) {
    return failure(OpenStatus::kBadReceiveIds, 0, "");
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!socketcan::is_valid_rx_id(ids[i])) {
      return failure(OpenStatus::kBadReceiveIds, 0, "");
    }
  }
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int error_number = errno;
    const bool no_can = error_number == EAFNOSUPPORT || error_number == EPROTONOSUPPORT;
    return failure(no_can ? OpenStatus::kNoCanSupport : OpenStatus::kSystemError, error_number,
                   "socket(PF_CAN)");
  }
  OpenResult result = configure(ids, count);
  if (result.status == OpenStatus::kOk) {
    result = bind_to(interface);
  }
  if (result.status != OpenStatus::kOk) {
    close();
    return result;
  }
  state_ = BusState::kErrorActive;
  has_received_ = false;
  counters_ = Counters{};
  return result;
}

// Filters go in before bind(), so that no unfiltered frame is queued in between.
OpenResult SocketCanPort::configure(const socketcan::RxId* ids, std::size_t count) {
  std::array<can_filter, socketcan::kMaxRxIds> filters{};
  for (std::size_t i = 0; i < count; ++i) {
    filters[i] = socketcan::exact_filter(ids[i]);
  }
  // An empty list makes a send-only socket (kernel can.rst).
  const void* filter_data = count != 0U ? filters.data() : nullptr;
  const auto filter_size = static_cast<socklen_t>(count * sizeof(can_filter));
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filter_data, filter_size) != 0) {
    return system_failure("setsockopt(CAN_RAW_FILTER)");
  }
  const can_err_mask_t error_mask = can_error::kSubscribedClasses;
  if (!set_option(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, error_mask)) {
    return system_failure("setsockopt(CAN_RAW_ERR_FILTER)");
  }
  // Old kernels lack FD (ENOPROTOOPT): classical frames still work.
  fd_frames_ = set_option(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1);
  if (!set_option(fd_, SOL_SOCKET, SO_TIMESTAMPNS, 1)) {
    return system_failure("setsockopt(SO_TIMESTAMPNS)");
  }
  // The drop counter is diagnostics only: its absence is no reason to refuse the bus.
  static_cast<void>(set_option(fd_, SOL_SOCKET, SO_RXQ_OVFL, 1));
  return OpenResult{};
}

OpenResult SocketCanPort::bind_to(const char* interface) {
  ifreq request{};
  std::memcpy(request.ifr_name, interface, std::strlen(interface));
  if (ioctl(fd_, SIOCGIFINDEX, &request) != 0) {
    return errno == ENODEV ? failure(OpenStatus::kNoSuchInterface, ENODEV, "ioctl(SIOCGIFINDEX)")
                           : system_failure("ioctl(SIOCGIFINDEX)");
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = request.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    // can_raw refuses a device that is not ARPHRD_CAN with ENODEV.
    return errno == ENODEV ? failure(OpenStatus::kNotCanInterface, ENODEV, "bind") : system_failure("bind");
  }
  if (ioctl(fd_, SIOCGIFFLAGS, &request) != 0) {
    return system_failure("ioctl(SIOCGIFFLAGS)");
  }
  if ((request.ifr_flags & IFF_UP) == 0) {
    return failure(OpenStatus::kInterfaceDown, ENETDOWN, "ioctl(SIOCGIFFLAGS)");
  }
  return OpenResult{};
}

bool SocketCanPort::receive(RxFrame& out) {
  if (fd_ < 0) {
    return false;
  }
  for (int discarded = 0; discarded < kMaxDiscardsPerCall; ++discarded) {
    switch (read_one(out)) {
      case ReadOutcome::kFrame:
        return true;
      case ReadOutcome::kEmpty:
        return false;
      case ReadOutcome::kDiscarded:
        break;
    }
  }
  return false;
}

SocketCanPort::ReadOutcome SocketCanPort::read_one(RxFrame& out) {
  canfd_frame raw{};
  iovec vector{&raw, sizeof(raw)};
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
      control{};
  // Every field is set afresh for each call: recvmsg overwrites the lengths and flags (candump does the
  // same).
  msghdr message{};
  message.msg_iov = &vector;
  message.msg_iovlen = 1;
  message.msg_control = control.data();
  message.msg_controllen = control.size();
  ssize_t size = -1;
  do {
    size = recvmsg(fd_, &message, MSG_DONTWAIT);
  } while (size < 0 && errno == EINTR);
  if (size < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      ++counters_.rx_errors;
      counters_.last_errno = errno;
    }
    return ReadOutcome::kEmpty;
  }
  const socketcan::Ancillary ancillary = socketcan::parse_ancillary(message);
  if (ancillary.has_drop_count) {
    counters_.rx_dropped = ancillary.drop_count;
  }
  CanFrame frame{};
  if ((message.msg_flags & MSG_TRUNC) != 0 ||
      !socketcan::decode_kernel_frame(raw, static_cast<std::size_t>(size), frame)) {
    ++counters_.rx_invalid;
    return ReadOutcome::kDiscarded;
  }
  if (frame.is_error()) {
    ++counters_.error_frames;
    state_ = can_error::next_bus_state(state_, frame);
    return ReadOutcome::kDiscarded;
  }
  out.frame = frame;
  out.timestamp_us = reception_time_us(ancillary);
  ++counters_.rx_frames;
  return ReadOutcome::kFrame;
}

// Reception times never decrease, whatever the wall clock did between two frames.
std::int64_t SocketCanPort::reception_time_us(const socketcan::Ancillary& ancillary) {
  const std::int64_t monotonic_now_ns = read_clock_ns(CLOCK_MONOTONIC);
  std::int64_t time_us = monotonic_now_ns / 1000;
  if (ancillary.has_timestamp) {
    time_us = socketcan::monotonic_reception_us(ancillary.timestamp_ns, read_clock_ns(CLOCK_REALTIME),
                                                monotonic_now_ns);
  }
  if (has_received_ && time_us < last_rx_us_) {
    time_us = last_rx_us_;
  }
  has_received_ = true;
  last_rx_us_ = time_us;
  return time_us;
}

TxResult SocketCanPort::transmit(const CanFrame& frame) {
  canfd_frame raw{};
  const std::size_t size = socketcan::encode_kernel_frame(frame, raw);
  if (fd_ < 0 || size == 0U || (frame.is_fd() && !fd_frames_)) {
    ++counters_.tx_errors;
    return TxResult::kError;
  }
  ssize_t written = -1;
  do {
    written = send(fd_, &raw, size, MSG_DONTWAIT);
  } while (written < 0 && errno == EINTR);
  if (written == static_cast<ssize_t>(size)) {
    ++counters_.tx_frames;
    return TxResult::kOk;
  }
  const int error_number = written < 0 ? errno : EIO;  // a short write of a CAN frame is an I/O error
  const TxResult result = socketcan::classify_send_error(error_number, state_);
  switch (result) {
    case TxResult::kOverrun:
      ++counters_.tx_overruns;
      break;
    case TxResult::kBusOff:
      ++counters_.tx_bus_off;
      break;
    default:
      ++counters_.tx_errors;
      counters_.last_errno = error_number;
      break;
  }
  return result;
}

}  // namespace mu::hal
