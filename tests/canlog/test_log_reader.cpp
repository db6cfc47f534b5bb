// LogReader: line numbering, diagnostics, skip/strict modes, buffer limits and read-size independence.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "canlog_test_support.hpp"
#include "hal/candump_log.hpp"
#include "hal/stdio_stream.hpp"

namespace mu::canlog {
// Lets gtest print diagnostics in failure messages.
inline void PrintTo(const Diagnostic& d, std::ostream* os) {
  *os << "{line " << d.line << ", " << to_string(d.error) << (d.timestamp_backwards ? ", backwards}" : "}");
}
}  // namespace mu::canlog

namespace {

using mu::canlog::Diagnostic;
using mu::canlog::kMaxLineLength;
using mu::canlog::LineError;
using mu::canlog::LogReader;
using mu::canlog::LogRecord;
using mu::canlog::Strictness;
using mu::canlog::test::read_all;
using mu::canlog::test::ReadResult;

std::string good_line(int second, const char* frame = "123#11") {
  return "(" + std::to_string(second) + ".000000) can0 " + frame;
}

std::vector<std::int64_t> times_of(const ReadResult& result) {
  std::vector<std::int64_t> times;
  for (const LogRecord& record : result.records) {
    times.push_back(record.time_us);
  }
  return times;
}

// One line per malformed class, between good lines; comments and blank lines count as lines but are silent.
std::string mixed_log() {
  return "# candump log\n"                               // 1
         + good_line(1) + "\n"                           // 2
         + "\n"                                          // 3
         + "no timestamp\n"                              // 4
         + "(1.00000) can0 123#\n"                       // 5
         + "(1.000000)\n"                                // 6
         + "(1.000000) abcdefghijklmnopq 123#\n"         // 7
         + "(1.000000) can0\n"                           // 8
         + "(1.000000) can0 1234#\n"                     // 9
         + "(1.000000) can0 123\n"                       // 10
         + good_line(2) + "\n"                           // 11
         + "(1.000000) can0 123#1\n"                     // 12
         + "(1.000000) can0 123#112233445566778899\n"    // 13
         + "(1.000000) can0 123##0112233445566778899\n"  // 14
         + "(1.000000) can0 123##8\n"                    // 15
         + "(1.000000) can0 123#R9\n"                    // 16
         + "(1.000000) can0 20000001#R\n"                // 17
         + "(1.000000) can0 123#11 X\n"                  // 18
         + std::string(kMaxLineLength + 1U, 'x') + "\n"  // 19
         + good_line(3);                                 // 20, no final newline
}

std::vector<Diagnostic> mixed_log_diagnostics() {
  return {{4, LineError::kMissingTimestamp, false},  {5, LineError::kBadTimestamp, false},
          {6, LineError::kMissingInterface, false},  {7, LineError::kBadInterface, false},
          {8, LineError::kMissingFrame, false},      {9, LineError::kBadIdentifier, false},
          {10, LineError::kMissingSeparator, false}, {12, LineError::kBadData, false},
          {13, LineError::kDataTooLong, false},      {14, LineError::kBadFdLength, false},
          {15, LineError::kBadFdFlags, false},       {16, LineError::kBadRtr, false},
          {17, LineError::kBadErrorFrame, false},    {18, LineError::kTrailingGarbage, false},
          {19, LineError::kLineTooLong, false}};
}

TEST(canlog, ReaderReportsEveryMalformedClassWithItsLineNumber) {
  const ReadResult result = read_all(mixed_log(), Strictness::kSkipMalformed);
  EXPECT_EQ(result.final_status, LogReader::Status::kEnd);
  EXPECT_EQ(times_of(result), (std::vector<std::int64_t>{1000000, 2000000, 3000000}));
  EXPECT_EQ(result.diagnostics, mixed_log_diagnostics());
  EXPECT_EQ(result.lines, 20U);
}

TEST(canlog, ReaderCountersMatchTheLog) {
  const std::string text = mixed_log();
  mu::canlog::test::ChunkedSource source(text, LogReader::kChunkSize);
  LogReader reader(source, Strictness::kSkipMalformed);  // no sink: counting must not depend on one
  LogRecord record{};
  while (reader.next(record) == LogReader::Status::kRecord) {
  }
  EXPECT_EQ(reader.records(), 3U);
  EXPECT_EQ(reader.malformed_lines(), mixed_log_diagnostics().size());
  EXPECT_EQ(reader.backwards_timestamps(), 0U);
  EXPECT_EQ(reader.line_number(), 20U);
  EXPECT_EQ(reader.next(record), LogReader::Status::kEnd);  // end is sticky
}

TEST(canlog, StrictReaderStopsAtFirstMalformedLine) {
  const std::string text = mixed_log();
  mu::canlog::test::ChunkedSource source(text, LogReader::kChunkSize);
  mu::canlog::test::RecordingSink sink;
  LogReader reader(source, Strictness::kStopAtMalformed, &sink);
  LogRecord record{};
  ASSERT_EQ(reader.next(record), LogReader::Status::kRecord);
  EXPECT_EQ(record.time_us, 1000000);
  EXPECT_EQ(reader.next(record), LogReader::Status::kStopped);
  EXPECT_EQ(reader.line_number(), 4U);
  EXPECT_EQ(sink.diagnostics, (std::vector<Diagnostic>{{4, LineError::kMissingTimestamp, false}}));
  EXPECT_EQ(reader.next(record), LogReader::Status::kStopped);  // stays stopped, reads no further
  EXPECT_EQ(reader.line_number(), 4U);
  EXPECT_EQ(reader.malformed_lines(), 1U);
}

TEST(canlog, StrictReaderReadsCleanLogToTheEnd) {
  const ReadResult result =
      read_all("# header\n" + good_line(1) + "\n\n" + good_line(2) + "\n", Strictness::kStopAtMalformed);
  EXPECT_EQ(result.final_status, LogReader::Status::kEnd);
  EXPECT_EQ(times_of(result), (std::vector<std::int64_t>{1000000, 2000000}));
  EXPECT_TRUE(result.diagnostics.empty());
  EXPECT_EQ(result.lines, 4U);
}

TEST(canlog, LineLengthLimitIsExact) {
  std::string longest = good_line(1);
  longest.resize(kMaxLineLength, ' ');  // trailing blanks are legal
  const std::string text = longest + "\n" + longest + " \n" + good_line(2) + "\n";
  const ReadResult result = read_all(text, Strictness::kSkipMalformed);
  EXPECT_EQ(times_of(result), (std::vector<std::int64_t>{1000000, 2000000}));
  EXPECT_EQ(result.diagnostics, (std::vector<Diagnostic>{{2, LineError::kLineTooLong, false}}));
}

TEST(canlog, LineAfterTooLongLineIsRead) {
  // Longer than a whole read chunk, so the overflow spans several refills.
  for (std::size_t length :
       {kMaxLineLength + 1U, LogReader::kChunkSize - 1U, 3U * LogReader::kChunkSize + 7U}) {
    const std::string text = good_line(1) + "\n" + std::string(length, '7') + "\n" + good_line(2) + "\n";
    for (std::size_t max_read : {std::size_t{1}, std::size_t{100}, LogReader::kChunkSize}) {
      const ReadResult result = read_all(text, Strictness::kSkipMalformed, max_read);
      EXPECT_EQ(times_of(result), (std::vector<std::int64_t>{1000000, 2000000})) << length << " " << max_read;
      EXPECT_EQ(result.diagnostics, (std::vector<Diagnostic>{{2, LineError::kLineTooLong, false}}));
    }
  }
}

TEST(canlog, TooLongLastLineWithoutNewlineIsReported) {
  const ReadResult result =
      read_all(good_line(1) + "\n" + std::string(2000, 'x'), Strictness::kSkipMalformed);
  EXPECT_EQ(times_of(result), (std::vector<std::int64_t>{1000000}));
  EXPECT_EQ(result.diagnostics, (std::vector<Diagnostic>{{2, LineError::kLineTooLong, false}}));
  EXPECT_EQ(result.lines, 2U);
}

// A log saved with CR-only line endings is one line: it is named for its endings, not "line too long",
// however long it is and however the reads split it; a CRLF log still reads.
TEST(canlog, CarriageReturnOnlyLineEndingsAreNamed) {
  for (const int lines : {3, 100}) {
    std::string text;
    for (int i = 0; i < lines; ++i) {
      text += good_line(i) + "\r";
    }
    for (std::size_t max_read : {std::size_t{1}, std::size_t{7}, LogReader::kChunkSize}) {
      const ReadResult result = read_all(text, Strictness::kSkipMalformed, max_read);
      EXPECT_TRUE(result.records.empty());
      EXPECT_EQ(result.diagnostics, (std::vector<Diagnostic>{{1, LineError::kCarriageReturn, false}}))
          << lines << " lines, reads of " << max_read;
    }
  }
  EXPECT_STREQ(mu::canlog::to_string(LineError::kCarriageReturn), "no line ending (CR-only line endings)");
  const ReadResult crlf =
      read_all(good_line(1) + "\r\n" + good_line(2) + "\r\n", Strictness::kSkipMalformed, 1);
  EXPECT_EQ(times_of(crlf), (std::vector<std::int64_t>{1000000, 2000000}));
  EXPECT_TRUE(crlf.diagnostics.empty());
}

TEST(canlog, BackwardsTimestampIsReportedAndDelivered) {
  const std::string text = good_line(5) + "\n" + good_line(5) + "\n" + good_line(4) + "\n" + "bad\n" +
                           good_line(6) + "\n" + good_line(1) + "\n";
  const ReadResult result = read_all(text, Strictness::kStopAtMalformed);
  // Equal times are not backwards; strict mode stops only at the malformed line, not at the time step.
  EXPECT_EQ(times_of(result), (std::vector<std::int64_t>{5000000, 5000000, 4000000}));
  EXPECT_EQ(result.final_status, LogReader::Status::kStopped);

  const ReadResult skipping = read_all(text, Strictness::kSkipMalformed);
  EXPECT_EQ(times_of(skipping), (std::vector<std::int64_t>{5000000, 5000000, 4000000, 6000000, 1000000}));
  EXPECT_EQ(skipping.diagnostics, (std::vector<Diagnostic>{{3, LineError::kNone, true},
                                                           {4, LineError::kMissingTimestamp, false},
                                                           {6, LineError::kNone, true}}));
}

TEST(canlog, CrlfLineEndingsAreAccepted) {
  const std::string text = "# comment\r\n" + good_line(1, "123#AB R") + "\r\n\r\n" + good_line(2) + "\r\n";
  const ReadResult result = read_all(text, Strictness::kStopAtMalformed);
  EXPECT_EQ(result.final_status, LogReader::Status::kEnd);
  ASSERT_EQ(times_of(result), (std::vector<std::int64_t>{1000000, 2000000}));
  EXPECT_EQ(result.records[0].direction, 'R');
  EXPECT_EQ(result.records[0].frame.data[0], 0xABU);
  EXPECT_TRUE(result.diagnostics.empty());
}

TEST(canlog, EmptyAndNewlineOnlyInputs) {
  EXPECT_EQ(read_all("", Strictness::kStopAtMalformed).lines, 0U);
  const ReadResult newlines = read_all("\n\n\n", Strictness::kStopAtMalformed);
  EXPECT_EQ(newlines.lines, 3U);
  EXPECT_TRUE(newlines.records.empty());
  EXPECT_EQ(newlines.final_status, LogReader::Status::kEnd);
}

void expect_same_result(const ReadResult& a, const ReadResult& b, std::size_t max_read) {
  EXPECT_EQ(a.final_status, b.final_status) << max_read;
  EXPECT_EQ(a.diagnostics, b.diagnostics) << max_read;
  EXPECT_EQ(a.lines, b.lines) << max_read;
  ASSERT_EQ(a.records.size(), b.records.size()) << max_read;
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    EXPECT_EQ(a.records[i], b.records[i]) << max_read << " record " << i;
  }
}

TEST(canlog, ResultDoesNotDependOnReadSize) {
  // Enough lines to cross several 4 KiB chunk boundaries at different offsets within a line.
  std::string text = mixed_log() + "\n";
  for (int i = 0; i < 300; ++i) {
    text += good_line(10 + i, (i % 3 == 0) ? "1FFFFFFF##1000102030405060708090A0B" : "7FF#0102.03") + "\r\n";
    if (i % 50 == 0) {
      text += std::string(700, 'z') + "\n" + good_line(5) + "\n";
    }
  }
  text += good_line(1000);
  for (Strictness strictness : {Strictness::kSkipMalformed, Strictness::kStopAtMalformed}) {
    const ReadResult whole = read_all(text, strictness, LogReader::kChunkSize);
    EXPECT_EQ(whole.lines, strictness == Strictness::kSkipMalformed ? 20U + 300U + 2U * 6U + 1U : 4U);
    for (std::size_t max_read : {1U, 2U, 3U, 7U, 511U, 512U, 513U, 4095U}) {
      expect_same_result(whole, read_all(text, strictness, max_read), max_read);
    }
  }
}

TEST(canlog, StdioStreamsCarryALogBothWays) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  mu::hal::StdioByteSink sink(file);
  mu::canlog::LogWriter writer(sink);
  const LogRecord first = mu::canlog::test::make_record(1, "can0", 0x123, 0, {0x01, 0x02}, 'T');
  const LogRecord second = mu::canlog::test::make_record(
      2, "vcan1", 0x1234567, mu::hal::CanFrame::kExtended | mu::hal::CanFrame::kRtr, {});
  ASSERT_TRUE(writer.write(first));
  ASSERT_TRUE(writer.write(second));
  ASSERT_TRUE(sink.flush());
  std::rewind(file);

  mu::hal::StdioByteSource source(file);
  LogReader reader(source, Strictness::kStopAtMalformed);
  LogRecord record{};
  ASSERT_EQ(reader.next(record), LogReader::Status::kRecord);
  EXPECT_EQ(record, first);
  ASSERT_EQ(reader.next(record), LogReader::Status::kRecord);
  EXPECT_EQ(record, second);
  EXPECT_EQ(reader.next(record), LogReader::Status::kEnd);
  EXPECT_FALSE(source.failed());
  std::fclose(file);
}

class FailingSink final : public mu::hal::ByteSink {
 public:
  bool write(const char*, std::size_t) override { return false; }
};

TEST(canlog, WriterReportsSinkFailure) {
  FailingSink sink;
  mu::canlog::LogWriter writer(sink);
  EXPECT_FALSE(writer.write(mu::canlog::test::make_record(1, "can0", 0x123, 0, {})));
  EXPECT_EQ(writer.records(), 0U);
}

TEST(canlog, MemorySourceServesItsBuffer) {
  const std::string text = good_line(1) + "\n" + good_line(2);
  mu::hal::MemoryByteSource source(text.data(), text.size());
  LogReader reader(source, Strictness::kStopAtMalformed);
  LogRecord record{};
  EXPECT_EQ(reader.next(record), LogReader::Status::kRecord);
  EXPECT_EQ(reader.next(record), LogReader::Status::kRecord);
  EXPECT_EQ(record.time_us, 2000000);
  EXPECT_EQ(reader.next(record), LogReader::Status::kEnd);
}

}  // namespace
