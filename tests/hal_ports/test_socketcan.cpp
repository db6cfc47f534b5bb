// The SocketCAN port's kernel-independent parts: exact-ID filters against the kernel's matching rule,
// frame conversion against hand-built kernel structs, cmsg parsing, clock conversion, errno mapping;
// and the open() paths that any kernel can reach (bad arguments, no AF_CAN, no such interface).

#include <errno.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "hal/socketcan_port.hpp"
#include "hal_test_support.hpp"

namespace mu::hal {
namespace {

using socketcan::RxId;
using test::make_frame;

// The rule of the kernel's receive path (Documentation/networking/can.rst, 4.1.1):
// <received_can_id> & mask == can_id & mask.
bool kernel_accepts(const can_filter& filter, canid_t received) {
  return (received & filter.can_mask) == (filter.can_id & filter.can_mask);
}

TEST(hal, ExactStandardFilterIsTheDocumentedOne) {
  const can_filter filter = socketcan::exact_filter(RxId{0x123, false});
  // candump's "123:C00007FF": only the 11-bit data frame 0x123 (docs/background.md 3.2).
  EXPECT_EQ(filter.can_id, 0x123U);
  EXPECT_EQ(filter.can_mask, 0xC00007FFU);
}

TEST(hal, ExactStandardFilterPassesOnlyItsDataFrame) {
  const can_filter filter = socketcan::exact_filter(RxId{0x0B0, false});
  EXPECT_TRUE(kernel_accepts(filter, 0x0B0));
  EXPECT_FALSE(kernel_accepts(filter, 0x0B1));
  EXPECT_FALSE(kernel_accepts(filter, 0x4B0));  // differs in bit 10
  EXPECT_FALSE(kernel_accepts(filter, 0x0B0 | CAN_RTR_FLAG));
  EXPECT_FALSE(kernel_accepts(filter, 0x000000B0 | CAN_EFF_FLAG));  // 29-bit ID with the same low bits
  EXPECT_FALSE(kernel_accepts(filter, 0x1FFFF8B0 | CAN_EFF_FLAG));
}

TEST(hal, ExactExtendedFilterPassesOnlyItsDataFrame) {
  const can_filter filter = socketcan::exact_filter(RxId{0x12345678, true});
  EXPECT_EQ(filter.can_id, 0x92345678U);
  EXPECT_EQ(filter.can_mask, 0xDFFFFFFFU);
  EXPECT_TRUE(kernel_accepts(filter, 0x12345678 | CAN_EFF_FLAG));
  EXPECT_FALSE(kernel_accepts(filter, 0x12345679 | CAN_EFF_FLAG));
  EXPECT_FALSE(kernel_accepts(filter, 0x12345678 | CAN_EFF_FLAG | CAN_RTR_FLAG));
  EXPECT_FALSE(kernel_accepts(filter, 0x678));
}

TEST(hal, ReceiveIdRangeFollowsTheFormat) {
  EXPECT_TRUE(socketcan::is_valid_rx_id(RxId{0x7FF, false}));
  EXPECT_FALSE(socketcan::is_valid_rx_id(RxId{0x800, false}));
  EXPECT_TRUE(socketcan::is_valid_rx_id(RxId{0x1FFFFFFF, true}));
  EXPECT_FALSE(socketcan::is_valid_rx_id(RxId{0x20000000, true}));
}

canfd_frame kernel_frame(canid_t can_id, std::uint8_t len, std::vector<std::uint8_t> data,
                         std::uint8_t fd_flags = 0) {
  canfd_frame raw{};
  raw.can_id = can_id;
  raw.len = len;
  raw.flags = fd_flags;
  std::copy(data.begin(), data.end(), raw.data);
  return raw;
}

TEST(hal, DecodesClassicalFramesAndIgnoresThePaddingByte) {
  // Byte 5 of struct can_frame is __pad: garbage there must not turn into FD flags.
  const canfd_frame raw = kernel_frame(0x0B0, 3, {0x11, 0x22, 0x33}, 0xFF);
  CanFrame frame{};
  ASSERT_TRUE(socketcan::decode_kernel_frame(raw, CAN_MTU, frame));
  EXPECT_EQ(frame, make_frame(0x0B0, {0x11, 0x22, 0x33}));
}

TEST(hal, DecodesIdentifierFlags) {
  CanFrame frame{};
  ASSERT_TRUE(
      socketcan::decode_kernel_frame(kernel_frame(0x1ABCDEF0 | CAN_EFF_FLAG, 1, {7}), CAN_MTU, frame));
  EXPECT_EQ(frame, make_frame(0x1ABCDEF0, {7}, CanFrame::kExtended));

  ASSERT_TRUE(socketcan::decode_kernel_frame(kernel_frame(0x123 | CAN_RTR_FLAG, 4, {}), CAN_MTU, frame));
  EXPECT_EQ(frame.id, 0x123U);
  EXPECT_EQ(frame.flags, CanFrame::kRtr);
  EXPECT_EQ(frame.len, 4U);

  ASSERT_TRUE(
      socketcan::decode_kernel_frame(kernel_frame(0x040 | CAN_ERR_FLAG, 8, {0, 0x20}), CAN_MTU, frame));
  EXPECT_EQ(frame.id, 0x040U);
  EXPECT_EQ(frame.flags, CanFrame::kError);
  EXPECT_EQ(frame.data[1], 0x20U);
}

TEST(hal, DecodesFdFramesWithTheirFlags) {
  std::vector<std::uint8_t> data(12);
  for (std::size_t i = 0; i < data.size(); ++i) {
    data[i] = static_cast<std::uint8_t>(0xA0 + i);
  }
  // CANFD_FDF (0x04) is set by newer kernels and carries no extra meaning here.
  const canfd_frame raw = kernel_frame(0x300, 12, data, CANFD_BRS | 0x04);
  CanFrame frame{};
  ASSERT_TRUE(socketcan::decode_kernel_frame(raw, CANFD_MTU, frame));
  EXPECT_EQ(frame.flags, CanFrame::kFd | CanFrame::kBrs);
  EXPECT_EQ(frame.len, 12U);
  EXPECT_EQ(frame.data[11], 0xABU);
}

TEST(hal, RejectsReadsOfOtherSizesAndImpossibleFrames) {
  CanFrame frame = make_frame(0x555, {5});
  const CanFrame untouched = frame;
  EXPECT_FALSE(socketcan::decode_kernel_frame(kernel_frame(0x0B0, 8, {}), 15, frame));
  EXPECT_FALSE(socketcan::decode_kernel_frame(kernel_frame(0x0B0, 8, {}), 0, frame));
  EXPECT_FALSE(socketcan::decode_kernel_frame(kernel_frame(0x0B0, 9, {}), CAN_MTU, frame));
  EXPECT_FALSE(socketcan::decode_kernel_frame(kernel_frame(0x0B0, 13, {}), CANFD_MTU, frame));
  EXPECT_FALSE(socketcan::decode_kernel_frame(kernel_frame(0x0B0 | CAN_RTR_FLAG, 8, {}), CANFD_MTU, frame));
  EXPECT_EQ(frame, untouched);
}

TEST(hal, EncodesTheKernelLayout) {
  canfd_frame raw{};
  ASSERT_EQ(socketcan::encode_kernel_frame(make_frame(0x310, {1, 2, 3, 4, 5, 6, 7, 8}), raw), CAN_MTU);
  EXPECT_EQ(raw.can_id, 0x310U);
  EXPECT_EQ(raw.len, 8U);
  EXPECT_EQ(raw.flags, 0U);
  // Byte view of the 16 bytes written: id little-endian, len, pad, res0, res1, then the data.
  std::array<std::uint8_t, CAN_MTU> bytes{};
  std::memcpy(bytes.data(), &raw, bytes.size());
  EXPECT_EQ(bytes, (std::array<std::uint8_t, CAN_MTU>{0x10, 0x03, 0, 0, 8, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8}));

  ASSERT_EQ(socketcan::encode_kernel_frame(make_frame(0x1ABCDEF0, {}, CanFrame::kExtended), raw), CAN_MTU);
  EXPECT_EQ(raw.can_id, 0x9ABCDEF0U);

  ASSERT_EQ(socketcan::encode_kernel_frame(make_frame(0x300, {1}, CanFrame::kFd | CanFrame::kEsi), raw),
            CANFD_MTU);
  EXPECT_EQ(raw.flags, CANFD_ESI);

  CanFrame bad = make_frame(0x800, {});  // 12 bits in an 11-bit identifier
  EXPECT_EQ(socketcan::encode_kernel_frame(bad, raw), 0U);
}

TEST(hal, KernelFrameConversionRoundTrips) {
  std::vector<CanFrame> frames{make_frame(0x000, {}),
                               make_frame(0x7FF, {0xFF, 0, 0xFF}),
                               make_frame(0x1FFFFFFF, {1, 2, 3, 4, 5, 6, 7, 8}, CanFrame::kExtended),
                               make_frame(0x0D0, {}, CanFrame::kRtr),
                               make_frame(0x300, std::initializer_list<std::uint8_t>{}, CanFrame::kFd),
                               make_frame(0x100, {9, 9, 9, 9, 9, 9, 9, 9}, CanFrame::kError)};
  CanFrame fd64 = make_frame(0x12345, {}, CanFrame::kFd | CanFrame::kBrs | CanFrame::kExtended);
  fd64.len = 64;
  for (std::size_t i = 0; i < 64; ++i) {
    fd64.data[i] = static_cast<std::uint8_t>(i * 3);
  }
  frames.push_back(fd64);
  for (const CanFrame& frame : frames) {
    canfd_frame raw{};
    const std::size_t size = socketcan::encode_kernel_frame(frame, raw);
    ASSERT_NE(size, 0U) << frame.id;
    CanFrame back{};
    ASSERT_TRUE(socketcan::decode_kernel_frame(raw, size, back)) << frame.id;
    EXPECT_EQ(back, frame) << frame.id;
  }
}

// A control buffer as the kernel fills it: cmsghdr {len, level, type} and the payload, each CMSG_ALIGNed.
class ControlBuffer {
 public:
  template <typename T>
  void add(int level, int type, const T& payload, std::size_t claimed_length = 0) {
    cmsghdr header{};
    header.cmsg_len = claimed_length != 0 ? claimed_length : CMSG_LEN(sizeof(T));
    header.cmsg_level = level;
    header.cmsg_type = type;
    const std::size_t start = bytes_.size();
    bytes_.resize(start + CMSG_SPACE(sizeof(T)));
    std::memcpy(bytes_.data() + start, &header, sizeof(header));
    std::memcpy(bytes_.data() + start + CMSG_LEN(0), &payload, sizeof(T));
  }

  msghdr message() {
    msghdr message{};
    message.msg_control = bytes_.data();
    message.msg_controllen = bytes_.size();
    return message;
  }

 private:
  std::vector<unsigned char> bytes_;  // std::vector storage is suitably aligned for cmsghdr
};

TEST(hal, ParsesTimestampAndDropCountFromAncillaryData) {
  ControlBuffer control;
  control.add(SOL_SOCKET, SCM_TIMESTAMPNS, timespec{1700000000, 123456789});
  control.add(SOL_SOCKET, SO_RXQ_OVFL, std::uint32_t{7});
  const msghdr message = control.message();
  const socketcan::Ancillary ancillary = socketcan::parse_ancillary(message);
  ASSERT_TRUE(ancillary.has_timestamp);
  EXPECT_EQ(ancillary.timestamp_ns, 1700000000123456789LL);
  ASSERT_TRUE(ancillary.has_drop_count);
  EXPECT_EQ(ancillary.drop_count, 7U);
}

TEST(hal, IgnoresForeignAndTruncatedControlMessages) {
  ControlBuffer control;
  control.add(SOL_CAN_RAW, SCM_TIMESTAMPNS, timespec{1, 2});              // not a socket-level message
  control.add(SOL_SOCKET, SCM_TIMESTAMPNS, timespec{3, 4}, CMSG_LEN(4));  // too short for a timespec
  control.add(SOL_SOCKET, SO_TIMESTAMP, timeval{5, 6});                   // microsecond stamp: not subscribed
  const msghdr message = control.message();
  const socketcan::Ancillary ancillary = socketcan::parse_ancillary(message);
  EXPECT_FALSE(ancillary.has_timestamp);
  EXPECT_FALSE(ancillary.has_drop_count);

  msghdr empty{};
  EXPECT_FALSE(socketcan::parse_ancillary(empty).has_timestamp);
}

TEST(hal, ReceptionTimeCarriesTheFramesAgeOverToTheMonotonicClock) {
  // Received at wall time 1000.000500 s, read at 1000.002500 s when the monotonic clock says 50 s.
  EXPECT_EQ(socketcan::monotonic_reception_us(1000000500000LL, 1000002500000LL, 50000000000LL), 49998000);
  // A stamp ahead of the wall clock (stepped back meanwhile): age 0.
  EXPECT_EQ(socketcan::monotonic_reception_us(1000003000000LL, 1000002500000LL, 50000000000LL), 50000000);
}

TEST(hal, SendErrorsMapToTxResults) {
  EXPECT_EQ(socketcan::classify_send_error(ENOBUFS, BusState::kErrorActive), TxResult::kOverrun);
  EXPECT_EQ(socketcan::classify_send_error(EAGAIN, BusState::kErrorPassive), TxResult::kOverrun);
  EXPECT_EQ(socketcan::classify_send_error(ENOBUFS, BusState::kBusOff), TxResult::kBusOff);
  EXPECT_EQ(socketcan::classify_send_error(ENETDOWN, BusState::kErrorActive), TxResult::kError);
  EXPECT_EQ(socketcan::classify_send_error(EINVAL, BusState::kErrorActive), TxResult::kError);
}

TEST(hal, EveryOpenStatusHasItsOwnMessage) {
  std::set<std::string> messages;
  for (const OpenStatus status :
       {OpenStatus::kOk, OpenStatus::kNoCanSupport, OpenStatus::kNoSuchInterface,
        OpenStatus::kNotCanInterface, OpenStatus::kInterfaceDown, OpenStatus::kBadInterfaceName,
        OpenStatus::kBadReceiveIds, OpenStatus::kSystemError}) {
    messages.insert(describe(status));
  }
  EXPECT_EQ(messages.size(), 8U);
  EXPECT_NE(std::string(describe(OpenStatus::kNoCanSupport)).find("AF_CAN"), std::string::npos);
}

TEST(hal, OpenRefusesBadArgumentsBeforeTouchingTheKernel) {
  SocketCanPort port;
  const RxId ids[] = {RxId{0x0B0, false}};
  EXPECT_EQ(port.open("", ids, 1).status, OpenStatus::kBadInterfaceName);
  EXPECT_EQ(port.open(nullptr, ids, 1).status, OpenStatus::kBadInterfaceName);
  EXPECT_EQ(port.open("sixteen_chars_ab", ids, 1).status, OpenStatus::kBadInterfaceName);
  const RxId bad[] = {RxId{0x800, false}};
  EXPECT_EQ(port.open("vcan0", bad, 1).status, OpenStatus::kBadReceiveIds);
  std::array<RxId, socketcan::kMaxRxIds + 1> too_many{};
  EXPECT_EQ(port.open("vcan0", too_many.data(), too_many.size()).status, OpenStatus::kBadReceiveIds);
  EXPECT_FALSE(port.is_open());
}

// Whether this kernel has AF_CAN, asked directly.
bool kernel_has_can() {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    return false;
  }
  close(fd);
  return true;
}

TEST(hal, OpenNamesTheMissingPieceOfTheStack) {
  SocketCanPort port;
  const RxId ids[] = {RxId{0x0B0, false}};
  const OpenResult result = port.open("mu_nosuchcan9", ids, 1);
  if (kernel_has_can()) {
    EXPECT_EQ(result.status, OpenStatus::kNoSuchInterface);
    EXPECT_EQ(result.error_number, ENODEV);
  } else {
    EXPECT_EQ(result.status, OpenStatus::kNoCanSupport);
    EXPECT_TRUE(result.error_number == EAFNOSUPPORT || result.error_number == EPROTONOSUPPORT)
        << result.error_number;
  }
  EXPECT_FALSE(port.is_open());
  RxFrame frame{};
  EXPECT_FALSE(port.receive(frame));
  EXPECT_EQ(port.transmit(make_frame(0x300, {})), TxResult::kError);
}

}  // namespace
}  // namespace mu::hal
