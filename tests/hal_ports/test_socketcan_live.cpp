// The SocketCAN port on a real CAN stack (vcan): filters, timestamps, error-free TX and RX through the
// kernel. Needs a kernel with AF_CAN and an up vcan interface (MU_TEST_CAN_INTERFACE, default vcan0),
// which only root can create. Without them it exits with kSkipped and says why, so ctest reports
// the test as skipped instead of passed.

#include <errno.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hal/host_clock.hpp"
#include "hal/socketcan_port.hpp"
#include "hal_test_support.hpp"

namespace {

constexpr int kSkipped = 77;  // SKIP_RETURN_CODE in CMakeLists.txt

std::string interface_name() {
  const char* name = std::getenv("MU_TEST_CAN_INTERFACE");
  return name != nullptr && name[0] != '\0' ? name : "vcan0";
}

// Why the live test cannot run here, or "" when it can.
std::string missing_prerequisite(const std::string& interface) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    return std::string("socket(PF_CAN, SOCK_RAW, CAN_RAW): ") + std::strerror(errno) +
           " - this kernel has no SocketCAN support (the QEMU vcan HIL covers it)";
  }
  close(fd);
  if (if_nametoindex(interface.c_str()) == 0U) {
    return "no interface " + interface + " (create it as root: ip link add dev " + interface +
           " type vcan && ip link set up " + interface + ")";
  }
  return "";
}

// A second raw socket on the same interface: the other node on the bus.
class Peer {
 public:
  explicit Peer(const std::string& interface) {
    fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(if_nametoindex(interface.c_str()));
    bound_ = fd_ >= 0 && bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
  }
  ~Peer() {
    if (fd_ >= 0) {
      close(fd_);
    }
  }
  bool bound() const { return bound_; }

  bool send(canid_t can_id, std::uint8_t len, std::uint8_t first_byte) {
    can_frame frame{};
    frame.can_id = can_id;
    frame.len = len;
    frame.data[0] = first_byte;
    return write(fd_, &frame, sizeof(frame)) == static_cast<ssize_t>(sizeof(frame));
  }

  bool receive(can_frame& frame, int timeout_ms) {
    pollfd waiter{fd_, POLLIN, 0};
    return poll(&waiter, 1, timeout_ms) == 1 &&
           read(fd_, &frame, sizeof(frame)) == static_cast<ssize_t>(sizeof(frame));
  }

 private:
  int fd_ = -1;
  bool bound_ = false;
};

// Polls the non-blocking port for up to `timeout_ms`.
bool receive_within(mu::hal::SocketCanPort& port, mu::hal::RxFrame& frame, int timeout_ms) {
  const mu::hal::HostClock clock;
  const std::int64_t deadline = clock.now_us() + timeout_ms * 1000;
  while (clock.now_us() < deadline) {
    if (port.receive(frame)) {
      return true;
    }
    usleep(200);
  }
  return false;
}

const mu::hal::socketcan::RxId kIds[] = {{0x0B0, false}, {0x1ABCDEF0, true}};

TEST(hal, LiveSocketCanReceivesOnlyItsIdsWithMonotonicTimestamps) {
  const std::string interface = interface_name();
  mu::hal::SocketCanPort port;
  const mu::hal::OpenResult result = port.open(interface.c_str(), kIds, 2);
  ASSERT_EQ(result.status, mu::hal::OpenStatus::kOk)
      << mu::hal::describe(result.status) << " " << result.operation;
  Peer peer(interface);
  ASSERT_TRUE(peer.bound());
  const mu::hal::HostClock clock;
  const std::int64_t before = clock.now_us();
  ASSERT_TRUE(peer.send(0x0B1, 1, 1));                 // not subscribed
  ASSERT_TRUE(peer.send(0x0B0 | CAN_RTR_FLAG, 0, 2));  // a remote request, not data
  ASSERT_TRUE(peer.send(0x0B0 | CAN_EFF_FLAG, 1, 3));  // same low bits, 29-bit
  ASSERT_TRUE(peer.send(0x0B0, 1, 4));
  ASSERT_TRUE(peer.send(0x1ABCDEF0 | CAN_EFF_FLAG, 1, 5));
  mu::hal::RxFrame frame{};
  ASSERT_TRUE(receive_within(port, frame, 1000));
  EXPECT_EQ(frame.frame.id, 0x0B0U);
  EXPECT_EQ(frame.frame.data[0], 4U);
  EXPECT_GE(frame.timestamp_us, before);
  EXPECT_LE(frame.timestamp_us, clock.now_us());
  ASSERT_TRUE(receive_within(port, frame, 1000));
  EXPECT_EQ(frame.frame.id, 0x1ABCDEF0U);
  EXPECT_TRUE(frame.frame.is_extended());
  EXPECT_FALSE(receive_within(port, frame, 100));
  EXPECT_EQ(port.counters().rx_frames, 2U);
}

TEST(hal, LiveSocketCanTransmitsToOtherNodes) {
  const std::string interface = interface_name();
  mu::hal::SocketCanPort port;
  ASSERT_EQ(port.open(interface.c_str(), kIds, 2).status, mu::hal::OpenStatus::kOk);
  Peer peer(interface);
  ASSERT_TRUE(peer.bound());
  EXPECT_EQ(port.transmit(mu::hal::test::make_frame(0x300, {0x5A, 1, 2, 3, 4, 5, 6, 7})),
            mu::hal::TxResult::kOk);
  can_frame seen{};
  ASSERT_TRUE(peer.receive(seen, 1000));
  EXPECT_EQ(seen.can_id, 0x300U);
  EXPECT_EQ(seen.len, 8U);
  EXPECT_EQ(seen.data[0], 0x5AU);
  EXPECT_EQ(port.state(), mu::hal::BusState::kErrorActive);
  // The port does not hear its own frames (CAN_RAW_RECV_OWN_MSGS off), and 0x300 is not subscribed anyway.
  mu::hal::RxFrame frame{};
  EXPECT_FALSE(port.receive(frame));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string reason = missing_prerequisite(interface_name());
  if (!reason.empty()) {
    std::printf("SKIPPED: %s\n", reason.c_str());
    return kSkipped;
  }
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
