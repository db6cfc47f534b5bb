// Random records through LogWriter and LogReader. The writer's text is checked against an independent
// formatter built on snprintf with candump's own conversions ("(%010llu.%06llu) ", "%03X", "%08X", "%02X").

#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "canlog_test_support.hpp"
#include "hal/candump_log.hpp"

namespace {

using mu::canlog::LogReader;
using mu::canlog::LogRecord;
using mu::canlog::LogWriter;
using mu::canlog::Strictness;
using mu::hal::CanFrame;

constexpr std::uint32_t kCanErrFlag = 0x20000000U;  // linux/can.h

class RecordGenerator {
 public:
  explicit RecordGenerator(std::uint32_t seed) : random_(seed) {}

  LogRecord next() {
    LogRecord record{};
    record.time_us = next_time();
    fill_interface(record);
    fill_frame(record.frame);
    record.direction = pick<char>({'\0', 'R', 'T'});
    return record;
  }

 private:
  template <typename T>
  T pick(std::initializer_list<T> values) {
    std::uniform_int_distribution<std::size_t> index(0, values.size() - 1U);
    return values.begin()[index(random_)];
  }

  std::uint32_t uniform(std::uint32_t low, std::uint32_t high) {
    return std::uniform_int_distribution<std::uint32_t>(low, high)(random_);
  }

  std::int64_t next_time() {
    switch (uniform(0, 3)) {
      case 0:
        return std::uniform_int_distribution<std::int64_t>(0, 999999)(random_);
      case 1:
        return std::uniform_int_distribution<std::int64_t>(INT64_MAX - 1000000, INT64_MAX)(random_);
      default:
        return std::uniform_int_distribution<std::int64_t>(0, INT64_MAX)(random_);
    }
  }

  void fill_interface(LogRecord& record) {
    const std::uint32_t length = uniform(1, mu::canlog::kMaxInterfaceLength);
    for (std::uint32_t i = 0; i < length; ++i) {
      record.interface[i] = static_cast<char>(uniform('!', '~'));  // printable, no blank
    }
  }

  void fill_payload(CanFrame& frame, std::size_t length) {
    frame.len = static_cast<std::uint8_t>(length);
    for (std::size_t i = 0; i < length; ++i) {
      frame.data[i] = static_cast<std::uint8_t>(uniform(0, 255));
    }
  }

  void fill_frame(CanFrame& frame) {
    const bool extended = uniform(0, 1) == 1U;
    frame.id = extended ? uniform(0, CanFrame::kMaxExtendedId) : uniform(0, CanFrame::kMaxStandardId);
    frame.flags = extended ? CanFrame::kExtended : 0U;
    switch (uniform(0, 3)) {
      case 0:
        fill_payload(frame, uniform(0, 8));
        break;
      case 1:
        frame.flags = static_cast<std::uint8_t>(frame.flags | CanFrame::kRtr);
        frame.len = static_cast<std::uint8_t>(uniform(0, 8));
        break;
      case 2:
        frame.id = uniform(0, CanFrame::kMaxExtendedId);
        frame.flags = CanFrame::kError;
        fill_payload(frame, uniform(0, 8));
        break;
      default:
        frame.flags =
            static_cast<std::uint8_t>(frame.flags | CanFrame::kFd | pick<std::uint8_t>({0, CanFrame::kBrs}) |
                                      pick<std::uint8_t>({0, CanFrame::kEsi}));
        fill_payload(frame, pick<std::size_t>({0, 1, 5, 8, 12, 16, 20, 24, 32, 48, 64}));
        break;
    }
  }

  std::mt19937 random_;
};

std::string oracle_identifier(const CanFrame& frame) {
  char text[16];
  if (frame.is_error()) {
    std::snprintf(text, sizeof text, "%08" PRIX32, frame.id | kCanErrFlag);
  } else if (frame.is_extended()) {
    std::snprintf(text, sizeof text, "%08" PRIX32, frame.id);
  } else {
    std::snprintf(text, sizeof text, "%03" PRIX32, frame.id);
  }
  return text;
}

std::string oracle_line(const LogRecord& record) {
  char text[64];
  std::snprintf(text, sizeof text, "(%010" PRId64 ".%06" PRId64 ") %s ", record.time_us / 1000000,
                record.time_us % 1000000, record.interface.data());
  std::string line = text + oracle_identifier(record.frame) + "#";
  const CanFrame& frame = record.frame;
  if (frame.is_rtr()) {
    line += "R";
    if (frame.len != 0U) {
      line += std::to_string(frame.len);
    }
  } else {
    if (frame.is_fd()) {
      std::snprintf(text, sizeof text, "#%X", (frame.has_brs() ? 1U : 0U) | (frame.has_esi() ? 2U : 0U));
      line += text;
    }
    for (std::size_t i = 0; i < frame.len; ++i) {
      std::snprintf(text, sizeof text, "%02X", frame.data[i]);
      line += text;
    }
  }
  if (record.direction != '\0') {
    line += std::string(" ") + record.direction;
  }
  return line + "\n";
}

// Field by field, all 64 data bytes and all interface bytes: the reader must reproduce the records exactly.
void expect_bit_exact(const LogRecord& expected, const LogRecord& actual, std::size_t index) {
  EXPECT_EQ(expected, actual) << "record " << index;
  EXPECT_EQ(expected.time_us, actual.time_us) << index;
  EXPECT_EQ(expected.interface, actual.interface) << index;
  EXPECT_EQ(expected.frame.id, actual.frame.id) << index;
  EXPECT_EQ(expected.frame.flags, actual.frame.flags) << index;
  EXPECT_EQ(expected.frame.len, actual.frame.len) << index;
  EXPECT_EQ(expected.frame.data, actual.frame.data) << index;
  EXPECT_EQ(expected.direction, actual.direction) << index;
}

TEST(canlog, RoundTripRandomRecordsMatchesOracleAndReadsBackExactly) {
  constexpr std::size_t kRecords = 20000;
  RecordGenerator generator(20240611U);
  std::vector<LogRecord> written;
  std::string oracle_text;
  mu::canlog::test::StringSink sink;
  LogWriter writer(sink);
  for (std::size_t i = 0; i < kRecords; ++i) {
    written.push_back(generator.next());
    ASSERT_TRUE(writer.write(written.back())) << i;
    oracle_text += oracle_line(written.back());
  }
  EXPECT_EQ(writer.records(), kRecords);
  ASSERT_EQ(sink.text, oracle_text);

  const auto result = mu::canlog::test::read_all(sink.text, Strictness::kStopAtMalformed);
  EXPECT_EQ(result.final_status, LogReader::Status::kEnd);
  ASSERT_EQ(result.records.size(), kRecords);
  for (std::size_t i = 0; i < kRecords; ++i) {
    expect_bit_exact(written[i], result.records[i], i);
  }
  // Random times go backwards about half the time; every such step must be reported and nothing else.
  std::size_t backwards = 0;
  for (std::size_t i = 1; i < kRecords; ++i) {
    backwards += written[i].time_us < written[i - 1].time_us ? 1U : 0U;
  }
  EXPECT_EQ(result.diagnostics.size(), backwards);
  for (const auto& diagnostic : result.diagnostics) {
    EXPECT_TRUE(diagnostic.timestamp_backwards);
    EXPECT_EQ(diagnostic.error, mu::canlog::LineError::kNone);
  }
}

TEST(canlog, RoundTripCoversEveryFrameKind) {
  RecordGenerator generator(7U);
  std::size_t kinds[6] = {};
  for (std::size_t i = 0; i < 2000; ++i) {
    const CanFrame frame = generator.next().frame;
    kinds[0] += frame.is_extended() ? 1U : 0U;
    kinds[1] += frame.is_rtr() ? 1U : 0U;
    kinds[2] += frame.is_error() ? 1U : 0U;
    kinds[3] += frame.is_fd() && frame.len == 64U ? 1U : 0U;
    kinds[4] += frame.has_brs() ? 1U : 0U;
    kinds[5] += frame.has_esi() ? 1U : 0U;
  }
  for (std::size_t count : kinds) {
    EXPECT_GT(count, 20U);
  }
}

}  // namespace
