#include "hal/can_frame.hpp"

#include <gtest/gtest.h>

#include <set>

namespace {

using mu::hal::CanFrame;

CanFrame frame_with(std::uint32_t id, std::uint8_t flags, std::uint8_t len) {
  CanFrame frame{};
  frame.id = id;
  frame.flags = flags;
  frame.len = len;
  return frame;
}

// ISO 11898-1:2015 Table 5 (DLC 0..15 -> data bytes in an FD frame).
TEST(canlog, FdLengthsAreExactlyTheDlcTable) {
  const std::set<std::size_t> dlc_table = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::size_t length = 0; length <= 80; ++length) {
    EXPECT_EQ(mu::hal::is_valid_fd_length(length), dlc_table.count(length) == 1U) << "length " << length;
  }
}

TEST(canlog, FrameIdentifierRangeFollowsFormat) {
  EXPECT_TRUE(is_well_formed(frame_with(0x7FF, 0, 0)));
  EXPECT_FALSE(is_well_formed(frame_with(0x800, 0, 0)));
  EXPECT_TRUE(is_well_formed(frame_with(0x1FFFFFFF, CanFrame::kExtended, 0)));
  EXPECT_FALSE(is_well_formed(frame_with(0x20000000, CanFrame::kExtended, 0)));
  EXPECT_TRUE(is_well_formed(frame_with(0x1FFFFFFF, CanFrame::kError, 8)));
  EXPECT_FALSE(is_well_formed(frame_with(0x20000000, CanFrame::kError, 8)));
}

TEST(canlog, FrameFlagCombinations) {
  EXPECT_TRUE(is_well_formed(frame_with(1, CanFrame::kFd | CanFrame::kBrs | CanFrame::kEsi, 64)));
  EXPECT_TRUE(is_well_formed(frame_with(1, CanFrame::kRtr | CanFrame::kExtended, 8)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kBrs, 0)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kEsi, 0)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kFd | CanFrame::kRtr, 0)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kError | CanFrame::kExtended, 8)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kError | CanFrame::kRtr, 0)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kError | CanFrame::kFd, 8)));
  EXPECT_FALSE(is_well_formed(frame_with(1, 0x40, 0)));
  EXPECT_FALSE(is_well_formed(frame_with(1, 0x80, 0)));
}

TEST(canlog, FrameLengthLimits) {
  EXPECT_TRUE(is_well_formed(frame_with(1, 0, 8)));
  EXPECT_FALSE(is_well_formed(frame_with(1, 0, 9)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kRtr, 9)));
  EXPECT_TRUE(is_well_formed(frame_with(1, CanFrame::kFd, 12)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kFd, 13)));
  EXPECT_FALSE(is_well_formed(frame_with(1, CanFrame::kFd, 65)));
}

TEST(canlog, FrameEqualityIgnoresBytesBeyondPayload) {
  CanFrame a = frame_with(0x123, 0, 2);
  CanFrame b = a;
  a.data[0] = 1;
  b.data[0] = 1;
  b.data[5] = 0x55;
  EXPECT_EQ(a, b);
  b.data[1] = 2;
  EXPECT_NE(a, b);

  // An RTR frame's len is a request: there is no payload to compare.
  CanFrame rtr_a = frame_with(0x123, CanFrame::kRtr, 4);
  CanFrame rtr_b = rtr_a;
  rtr_b.data[0] = 0xFF;
  EXPECT_EQ(rtr_a, rtr_b);
  rtr_b.len = 3;
  EXPECT_NE(rtr_a, rtr_b);
}

}  // namespace
