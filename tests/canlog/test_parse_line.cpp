// parse_line against hand-decoded lines: the examples of docs/background.md section 3.1 (can-utils
// lib.c format).

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "canlog_test_support.hpp"
#include "hal/candump_log.hpp"

namespace {

using mu::canlog::LineError;
using mu::canlog::LogRecord;
using mu::canlog::parse_line;
using mu::hal::CanFrame;

LineError parse(const std::string& line, LogRecord& out) { return parse_line(line.data(), line.size(), out); }

LineError parse_error(const std::string& line) {
  LogRecord record{};
  return parse(line, record);
}

LogRecord parse_ok(const std::string& line) {
  LogRecord record{};
  EXPECT_EQ(parse(line, record), LineError::kNone) << line;
  return record;
}

std::string interface_of(const LogRecord& record) { return std::string(record.interface.data()); }

std::vector<std::uint8_t> payload_of(const LogRecord& record) {
  return {record.frame.data.begin(), record.frame.data.begin() + record.frame.len};
}

std::string line_with_frame(const std::string& frame) { return "(1700000000.123456) vcan0 " + frame; }

std::string repeat(const std::string& text, std::size_t times) {
  std::string result;
  for (std::size_t i = 0; i < times; ++i) {
    result += text;
  }
  return result;
}

TEST(canlog, ParseDocumentedClassicalLine) {
  const LogRecord record = parse_ok("(1700000000.123456) vcan0 123#DEADBEEF");
  EXPECT_EQ(record.time_us, 1700000000123456LL);
  EXPECT_EQ(interface_of(record), "vcan0");
  EXPECT_EQ(record.frame.id, 0x123U);
  EXPECT_EQ(record.frame.flags, 0U);
  EXPECT_EQ(payload_of(record), (std::vector<std::uint8_t>{0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(record.direction, '\0');
}

TEST(canlog, ParseDocumentedErrorFrame) {
  // 0x20000080 = CAN_ERR_FLAG | CAN_ERR_BUSERROR; the kernel always sends CAN_ERR_DLC = 8 bytes.
  const LogRecord record = parse_ok(line_with_frame("20000080#0000000000000000"));
  EXPECT_EQ(record.frame.id, 0x80U);
  EXPECT_EQ(record.frame.flags, CanFrame::kError);
  EXPECT_EQ(payload_of(record), std::vector<std::uint8_t>(8, 0));
}

TEST(canlog, ParseDocumentedPayloadForms) {
  EXPECT_EQ(payload_of(parse_ok(line_with_frame("123#11.22.33"))),
            (std::vector<std::uint8_t>{0x11, 0x22, 0x33}));
  const LogRecord empty = parse_ok(line_with_frame("123#"));
  EXPECT_EQ(empty.frame.len, 0U);
  EXPECT_EQ(empty.frame.flags, 0U);
  EXPECT_EQ(payload_of(parse_ok(line_with_frame("1ab#deadBEEF"))),
            (std::vector<std::uint8_t>{0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(parse_ok(line_with_frame("1ab#deadBEEF")).frame.id, 0x1ABU);
}

TEST(canlog, ParseDocumentedRtrForms) {
  const LogRecord plain = parse_ok(line_with_frame("123#R"));
  EXPECT_EQ(plain.frame.flags, CanFrame::kRtr);
  EXPECT_EQ(plain.frame.len, 0U);
  const LogRecord with_length = parse_ok(line_with_frame("123#R5"));
  EXPECT_EQ(with_length.frame.flags, CanFrame::kRtr);
  EXPECT_EQ(with_length.frame.len, 5U);
  const LogRecord lower_case = parse_ok(line_with_frame("123#r8"));
  EXPECT_EQ(lower_case.frame.flags, CanFrame::kRtr);
  EXPECT_EQ(lower_case.frame.len, 8U);
  const LogRecord extended = parse_ok(line_with_frame("12345678#R"));
  EXPECT_EQ(extended.frame.flags, CanFrame::kRtr | CanFrame::kExtended);
}

TEST(canlog, ParseDocumentedFdLine) {
  const LogRecord record = parse_ok(line_with_frame("123##1112233"));
  EXPECT_EQ(record.frame.flags, CanFrame::kFd | CanFrame::kBrs);
  EXPECT_EQ(payload_of(record), (std::vector<std::uint8_t>{0x11, 0x22, 0x33}));
}

TEST(canlog, ParseFdFlagNibble) {
  // linux/can.h: CANFD_BRS 0x01, CANFD_ESI 0x02, CANFD_FDF 0x04 (implied by "##").
  EXPECT_EQ(parse_ok(line_with_frame("123##0")).frame.flags, CanFrame::kFd);
  EXPECT_EQ(parse_ok(line_with_frame("123##2")).frame.flags, CanFrame::kFd | CanFrame::kEsi);
  EXPECT_EQ(parse_ok(line_with_frame("123##3")).frame.flags, CanFrame::kFd | CanFrame::kBrs | CanFrame::kEsi);
  EXPECT_EQ(parse_ok(line_with_frame("123##4")).frame.flags, CanFrame::kFd);
  EXPECT_EQ(parse_ok(line_with_frame("123##5")).frame.flags, CanFrame::kFd | CanFrame::kBrs);
}

TEST(canlog, ParseEveryValidFdLength) {
  for (std::size_t length : {0U, 1U, 7U, 8U, 12U, 16U, 20U, 24U, 32U, 48U, 64U}) {
    std::string data;
    for (std::size_t i = 0; i < length; ++i) {
      data += "A5";
    }
    const LogRecord record = parse_ok(line_with_frame("7FF##0" + data));
    EXPECT_EQ(record.frame.len, length);
    EXPECT_EQ(payload_of(record), std::vector<std::uint8_t>(length, 0xA5));
  }
}

TEST(canlog, ParseExtendedIdentifiers) {
  const LogRecord record = parse_ok(line_with_frame("1FFFFFFF#01"));
  EXPECT_EQ(record.frame.id, 0x1FFFFFFFU);
  EXPECT_EQ(record.frame.flags, CanFrame::kExtended);
  // Eight digits make a frame extended even when the value would fit in 11 bits.
  const LogRecord small = parse_ok(line_with_frame("00000123#"));
  EXPECT_EQ(small.frame.id, 0x123U);
  EXPECT_EQ(small.frame.flags, CanFrame::kExtended);
}

TEST(canlog, ParseTimestampForms) {
  EXPECT_EQ(parse_ok("(1700000000.123456789) vcan0 123#").time_us, 1700000000123456LL);  // ns, truncated
  EXPECT_EQ(parse_ok("(000.000100) vcan0 123#").time_us, 100);                           // candump -t z
  EXPECT_EQ(parse_ok("(0.000000) vcan0 123#").time_us, 0);
  EXPECT_EQ(parse_ok("(9223372036854.775807) vcan0 123#").time_us, INT64_MAX);
}

TEST(canlog, ParseDirectionAndBlanks) {
  EXPECT_EQ(parse_ok(line_with_frame("123#11 R")).direction, 'R');
  EXPECT_EQ(parse_ok(line_with_frame("123#11 T")).direction, 'T');
  // candump pads interface names to a common width; tabs and trailing blanks are harmless.
  const LogRecord padded = parse_ok("(1.000000)   can0\t123#11  T  ");
  EXPECT_EQ(interface_of(padded), "can0");
  EXPECT_EQ(padded.direction, 'T');
  EXPECT_EQ(interface_of(parse_ok("(1.000000) abcdefghijklmnop 123#")), "abcdefghijklmnop");
}

TEST(canlog, ParseAcceptsCarriageReturn) {
  const LogRecord record = parse_ok(line_with_frame("123#11\r"));
  EXPECT_EQ(payload_of(record), std::vector<std::uint8_t>{0x11});
  EXPECT_EQ(parse_ok(line_with_frame("123#11 R\r")).direction, 'R');
}

TEST(canlog, ParseZeroesUnusedBytes) {
  LogRecord record{};
  std::memset(&record, 0xAA, sizeof record);
  ASSERT_EQ(parse(line_with_frame("123#11"), record), LineError::kNone);
  for (std::size_t i = 1; i < CanFrame::kMaxData; ++i) {
    EXPECT_EQ(record.frame.data[i], 0U) << i;
  }
  for (std::size_t i = 5; i < record.interface.size(); ++i) {
    EXPECT_EQ(record.interface[i], '\0') << i;
  }
}

TEST(canlog, ParseLeavesOutputUnchangedOnError) {
  LogRecord before{};
  std::memset(&before, 0x5A, sizeof before);
  LogRecord record = before;
  ASSERT_EQ(parse(line_with_frame("123#11223"), record), LineError::kBadData);
  EXPECT_EQ(std::memcmp(&before, &record, sizeof record), 0);
}

struct MalformedCase {
  const char* line;
  LineError error;
};

TEST(canlog, ParseRejectsEachMalformedClass) {
  const std::vector<MalformedCase> cases = {
      {"", LineError::kMissingTimestamp},
      {"vcan0  123   [4]  DE AD BE EF", LineError::kMissingTimestamp},  // human-readable candump output
      {" (1.000000) vcan0 123#", LineError::kMissingTimestamp},
      {"(1700000000.12345) vcan0 123#", LineError::kBadTimestamp},
      {"(1700000000.1234567) vcan0 123#", LineError::kBadTimestamp},
      {"(1700000000123456) vcan0 123#", LineError::kBadTimestamp},
      {"(.123456) vcan0 123#", LineError::kBadTimestamp},
      {"(1.123456 vcan0 123#", LineError::kBadTimestamp},
      {"(1.123456)vcan0 123#", LineError::kBadTimestamp},
      {"(-1.000000) vcan0 123#", LineError::kBadTimestamp},
      {"(2023-11-14 22:13:20.123456) vcan0 123#", LineError::kBadTimestamp},  // candump -t A
      {"(9223372036854.775808) vcan0 123#", LineError::kBadTimestamp},        // INT64_MAX + 1 us
      {"(99999999999999999999999.000000) vcan0 123#", LineError::kBadTimestamp},
      {"(1.000000)", LineError::kMissingInterface},
      {"(1.000000)   ", LineError::kMissingInterface},
      {"(1.000000) abcdefghijklmnopq 123#", LineError::kBadInterface},  // 17 characters
      {"(1.000000) vc\x01n0 123#", LineError::kBadInterface},
      {"(1.000000) vc\x80n0 123#", LineError::kBadInterface},
      {"(1.000000) vcan0", LineError::kMissingFrame},
      {"(1.000000) vcan0 \t", LineError::kMissingFrame},
      {"(1.000000) vcan0 123", LineError::kMissingSeparator},
      {"(1.000000) vcan0 DEADBEEF", LineError::kMissingSeparator},
      {"(1.000000) vcan0 #11", LineError::kBadIdentifier},
      {"(1.000000) vcan0 12#11", LineError::kBadIdentifier},
      {"(1.000000) vcan0 1234#11", LineError::kBadIdentifier},
      {"(1.000000) vcan0 123456789#11", LineError::kBadIdentifier},
      {"(1.000000) vcan0 800#11", LineError::kBadIdentifier},
      {"(1.000000) vcan0 12G#11", LineError::kBadIdentifier},
      {"(1.000000) vcan0 80000123#11", LineError::kBadIdentifier},  // CAN_EFF_FLAG bit inside the id
      {"(1.000000) vcan0 40000123#", LineError::kBadIdentifier},    // CAN_RTR_FLAG bit inside the id
      {"(1.000000) vcan0 123#1", LineError::kBadData},
      {"(1.000000) vcan0 123#112", LineError::kBadData},
      {"(1.000000) vcan0 123#GG", LineError::kBadData},
      {"(1.000000) vcan0 123#.11", LineError::kBadData},
      {"(1.000000) vcan0 123#11.", LineError::kBadData},
      {"(1.000000) vcan0 123#11..22", LineError::kBadData},
      {"(1.000000) vcan0 123#1122334455667788_E", LineError::kBadData},  // upstream-only len8_dlc suffix
      {"(1.000000) vcan0 123#1122334455667788.99", LineError::kDataTooLong},
      {"(1.000000) vcan0 123#112233445566778899", LineError::kDataTooLong},
      {"(1.000000) vcan0 123#R9", LineError::kBadRtr},
      {"(1.000000) vcan0 123#R55", LineError::kBadRtr},
      {"(1.000000) vcan0 123#RX", LineError::kBadRtr},
      {"(1.000000) vcan0 123#R11", LineError::kBadRtr},
      {"(1.000000) vcan0 123##", LineError::kBadFdFlags},
      {"(1.000000) vcan0 123##G11", LineError::kBadFdFlags},
      {"(1.000000) vcan0 123##811", LineError::kBadFdFlags},
      {"(1.000000) vcan0 123##F", LineError::kBadFdFlags},
      {"(1.000000) vcan0 20000080#R", LineError::kBadErrorFrame},
      {"(1.000000) vcan0 20000080##0", LineError::kBadErrorFrame},
      {"(1.000000) vcan0 123#11 X", LineError::kTrailingGarbage},
      {"(1.000000) vcan0 123#11 r", LineError::kTrailingGarbage},
      {"(1.000000) vcan0 123#11 RT", LineError::kTrailingGarbage},
      {"(1.000000) vcan0 123#11 R T", LineError::kTrailingGarbage},
      {"(1.000000) vcan0 123#11 R 123#22", LineError::kTrailingGarbage},
  };
  for (const MalformedCase& c : cases) {
    EXPECT_EQ(parse_error(c.line), c.error) << '"' << c.line << '"';
  }
}

TEST(canlog, ParseRejectsFdPayloadsOfUnencodableLength) {
  for (std::size_t length : {9U, 10U, 11U, 13U, 15U, 17U, 31U, 33U, 47U, 49U, 63U}) {
    EXPECT_EQ(parse_error(line_with_frame("123##0" + repeat("00", length))), LineError::kBadFdLength)
        << length;
  }
  EXPECT_EQ(parse_error(line_with_frame("123##0" + repeat("00", 65))), LineError::kDataTooLong);
  EXPECT_EQ(parse_error(line_with_frame("123##0" + repeat("00", 64) + "0")), LineError::kBadData);
}

TEST(canlog, ParseBinaryZeroIsNotAccepted) {
  const std::string line("(1.000000) vcan0 123#1\0", 23);
  EXPECT_EQ(parse_error(line), LineError::kBadData);
}

TEST(canlog, IgnorableLines) {
  using mu::canlog::is_ignorable_line;
  for (const char* line : {"", " ", "\t \r", "\r", "# comment", "#(1.000000) vcan0 123#"}) {
    EXPECT_TRUE(is_ignorable_line(line, std::strlen(line))) << '"' << line << '"';
  }
  for (const char* line : {"(1.000000) vcan0 123#", " #", "DROPCOUNT: 3"}) {
    EXPECT_FALSE(is_ignorable_line(line, std::strlen(line))) << '"' << line << '"';
  }
}

TEST(canlog, ErrorNamesAreDistinct) {
  std::vector<std::string> names;
  for (int value = 0; value <= static_cast<int>(LineError::kTrailingGarbage); ++value) {
    names.emplace_back(mu::canlog::to_string(static_cast<LineError>(value)));
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_NE(names[i], "unknown error");
    for (std::size_t j = i + 1; j < names.size(); ++j) {
      EXPECT_NE(names[i], names[j]);
    }
  }
}

}  // namespace
