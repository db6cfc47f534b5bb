// format_line against hand-written candump -L lines (docs/background.md section 3.1: "(%010llu.%06llu) ",
// upper case).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "canlog_test_support.hpp"
#include "hal/candump_log.hpp"

namespace {

using mu::canlog::format_line;
using mu::canlog::kMaxFormattedLength;
using mu::canlog::LogRecord;
using mu::canlog::test::make_record;
using mu::hal::CanFrame;

std::string format(const LogRecord& record) {
  std::string buffer(kMaxFormattedLength, '\0');
  const std::size_t length = format_line(record, buffer.data(), buffer.size());
  buffer.resize(length);
  return buffer;
}

TEST(canlog, FormatDocumentedLine) {
  EXPECT_EQ(format(make_record(1700000000123456LL, "vcan0", 0x123, 0, {0xDE, 0xAD, 0xBE, 0xEF})),
            "(1700000000.123456) vcan0 123#DEADBEEF\n");
}

TEST(canlog, FormatPadsTimestampAndIdentifier) {
  EXPECT_EQ(format(make_record(100, "can0", 0x7, 0, {})), "(0000000000.000100) can0 007#\n");
  EXPECT_EQ(format(make_record(INT64_MAX, "can0", 0x7, 0, {})), "(9223372036854.775807) can0 007#\n");
}

TEST(canlog, FormatFrameKinds) {
  EXPECT_EQ(format(make_record(0, "c", 0x1ABCDEF, CanFrame::kExtended, {0x0A})),
            "(0000000000.000000) c 01ABCDEF#0A\n");
  EXPECT_EQ(format(make_record(0, "c", 0x80, CanFrame::kError, std::vector<std::uint8_t>(8, 0))),
            "(0000000000.000000) c 20000080#0000000000000000\n");
  EXPECT_EQ(format(make_record(0, "c", 0x123, CanFrame::kFd | CanFrame::kBrs, {0x11, 0x22, 0x33})),
            "(0000000000.000000) c 123##1112233\n");
  EXPECT_EQ(format(make_record(0, "c", 0x123, CanFrame::kFd, {})), "(0000000000.000000) c 123##0\n");
  EXPECT_EQ(format(make_record(0, "c", 0x123, CanFrame::kFd | CanFrame::kEsi, {0xFF})),
            "(0000000000.000000) c 123##2FF\n");
  EXPECT_EQ(format(make_record(0, "c", 0x123, CanFrame::kFd | CanFrame::kBrs | CanFrame::kEsi, {})),
            "(0000000000.000000) c 123##3\n");
}

TEST(canlog, FormatRtr) {
  LogRecord record = make_record(0, "c", 0x123, CanFrame::kRtr, {});
  EXPECT_EQ(format(record), "(0000000000.000000) c 123#R\n");
  record.frame.len = 5;
  record.frame.data[0] = 0x99;  // not payload: must not appear
  EXPECT_EQ(format(record), "(0000000000.000000) c 123#R5\n");
}

TEST(canlog, FormatDirection) {
  EXPECT_EQ(format(make_record(0, "c", 0x1, 0, {0x01}, 'R')), "(0000000000.000000) c 001#01 R\n");
  EXPECT_EQ(format(make_record(0, "c", 0x1, 0, {0x01}, 'T')), "(0000000000.000000) c 001#01 T\n");
}

TEST(canlog, FormatNeedsRoomForTheWholeLine) {
  const LogRecord record = make_record(1, "vcan0", 0x123, 0, {0x01});
  const std::string expected = "(0000000000.000001) vcan0 123#01\n";
  std::string buffer(expected.size(), '\0');
  EXPECT_EQ(format_line(record, buffer.data(), buffer.size()), expected.size());
  EXPECT_EQ(buffer, expected);
  EXPECT_EQ(format_line(record, buffer.data(), expected.size() - 1U), 0U);
  EXPECT_EQ(format_line(record, buffer.data(), 0U), 0U);
}

TEST(canlog, FormatLongestLineFitsTheDocumentedBound) {
  LogRecord record = make_record(INT64_MAX, "abcdefghijklmnop", 0x1FFFFFFF,
                                 CanFrame::kExtended | CanFrame::kFd | CanFrame::kBrs | CanFrame::kEsi,
                                 std::vector<std::uint8_t>(64, 0xEE), 'T');
  // 22 (time) + 1 + 16 + 1 + 8 + 2 + 1 + 128 + 2 + 1 ('\n')
  EXPECT_EQ(format(record).size(), 182U);
  EXPECT_LE(182U, kMaxFormattedLength);
}

TEST(canlog, FormatRefusesUnrepresentableRecords) {
  const LogRecord good = make_record(0, "can0", 0x123, 0, {0x01});
  ASSERT_FALSE(format(good).empty());
  std::vector<LogRecord> bad(13, good);
  bad[0].time_us = -1;
  bad[1].interface.fill('\0');
  bad[2].interface = {'c', 'a', ' ', '0'};
  bad[3].interface.fill('x');  // no terminator
  bad[4].interface = {'c', '\n'};
  bad[5].frame.id = 0x800;
  bad[6].frame.len = 9;
  bad[7].frame.flags = CanFrame::kBrs;
  bad[8].frame.flags = CanFrame::kFd | CanFrame::kRtr;
  bad[9].frame.flags = CanFrame::kError | CanFrame::kExtended;
  bad[10].frame.flags = CanFrame::kFd;
  bad[10].frame.len = 9;
  bad[11].direction = 'X';
  bad[12].frame.flags = 0x40;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_FALSE(mu::canlog::is_representable(bad[i])) << i;
    EXPECT_EQ(format(bad[i]), "") << i;
  }
}

TEST(canlog, WriterCountsOnlyWrittenRecords) {
  mu::canlog::test::StringSink sink;
  mu::canlog::LogWriter writer(sink);
  EXPECT_TRUE(writer.write(make_record(1, "can0", 0x123, 0, {0x01})));
  LogRecord bad = make_record(2, "can0", 0x923, 0, {});
  EXPECT_FALSE(writer.write(bad));
  EXPECT_EQ(writer.records(), 1U);
  EXPECT_EQ(sink.text, "(0000000000.000001) can0 123#01\n");
}

}  // namespace
