// Fuzz target: arbitrary bytes through LogReader. Besides "no crash, no sanitizer report" it checks:
//  * every delivered record is well formed (len <= 64, SFF id <= 0x7FF, consistent flags) and survives
//    format_line -> parse_line unchanged;
//  * the result does not depend on how the source splits its reads (whole, 1 byte, odd sizes);
//  * strict mode delivers exactly the records skip mode delivers before the first malformed line;
//  * the counters agree with the delivered records and with an independent count of backwards steps.
// Built as a libFuzzer binary (MU_FUZZ) and, with fuzz_driver_main.cpp, as a plain GCC executable.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/byte_stream.hpp"
#include "hal/candump_log.hpp"

namespace {

using mu::canlog::Diagnostic;
using mu::canlog::LineError;
using mu::canlog::LogReader;
using mu::canlog::LogRecord;
using mu::canlog::Strictness;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

void require(bool condition, const char* what) {
  if (!condition) {
    fail(what);
  }
}

class SlicedSource final : public mu::hal::ByteSource {
 public:
  SlicedSource(const char* data, std::size_t size, std::size_t slice)
      : data_(data), size_(size), slice_(slice) {}

  std::size_t read(char* buffer, std::size_t capacity) override {
    std::size_t count = size_ - position_;
    count = count < capacity ? count : capacity;
    count = count < slice_ ? count : slice_;
    if (count != 0U) {
      std::memcpy(buffer, data_ + position_, count);
    }
    position_ += count;
    return count;
  }

 private:
  const char* data_;
  std::size_t size_;
  std::size_t slice_;
  std::size_t position_ = 0;
};

// Order-sensitive digest of the diagnostics, so two readers can be compared without storing them.
class DigestSink final : public mu::canlog::DiagnosticSink {
 public:
  void report(const Diagnostic& diagnostic) override {
    require(diagnostic.line > last_line_, "at most one report per line, in line order");
    require(diagnostic.timestamp_backwards == (diagnostic.error == LineError::kNone),
            "one reason per report");
    last_line_ = diagnostic.line;
    mix(diagnostic.line);
    mix(static_cast<std::uint64_t>(diagnostic.error));
    mix(diagnostic.timestamp_backwards ? 1U : 0U);
    ++count_;
  }
  std::uint64_t digest() const { return digest_; }
  std::size_t count() const { return count_; }

 private:
  void mix(std::uint64_t value) { digest_ = (digest_ ^ value) * 0x100000001B3ULL; }  // FNV-1a step

  std::uint64_t digest_ = 0xCBF29CE484222325ULL;
  std::size_t last_line_ = 0;
  std::size_t count_ = 0;
};

struct Lane {
  Lane(const char* data, std::size_t size, std::size_t slice, Strictness strictness)
      : source(data, size, slice), reader(source, strictness, &sink) {}
  SlicedSource source;
  DigestSink sink;
  LogReader reader;
  LogRecord record{};
};

void check_record(const LogRecord& record) {
  require(record.frame.len <= mu::hal::CanFrame::kMaxData, "len <= 64");
  require(record.frame.is_extended() || record.frame.is_error() || record.frame.id <= 0x7FFU,
          "SFF id <= 0x7FF");
  require(mu::hal::is_well_formed(record.frame), "frame well formed");
  require(mu::canlog::is_representable(record), "record representable");
  char line[mu::canlog::kMaxFormattedLength];
  const std::size_t length = mu::canlog::format_line(record, line, sizeof line);
  require(length != 0U && line[length - 1U] == '\n', "record formats");
  LogRecord reparsed{};
  require(mu::canlog::parse_line(line, length - 1U, reparsed) == LineError::kNone, "formatted line parses");
  require(reparsed == record, "format/parse round trip");
  require(std::memcmp(reparsed.frame.data.data(), record.frame.data.data(), record.frame.data.size()) == 0,
          "round trip keeps zeroed tail bytes");
}

bool same_record(const LogRecord& a, const LogRecord& b) {
  return a == b && std::memcmp(a.frame.data.data(), b.frame.data.data(), a.frame.data.size()) == 0 &&
         std::memcmp(a.interface.data(), b.interface.data(), a.interface.size()) == 0;
}

void check_same_counters(const Lane& a, const Lane& b) {
  require(a.reader.line_number() == b.reader.line_number(), "line numbers agree");
  require(a.reader.records() == b.reader.records(), "record counts agree");
  require(a.reader.malformed_lines() == b.reader.malformed_lines(), "malformed counts agree");
  require(a.reader.backwards_timestamps() == b.reader.backwards_timestamps(), "backwards counts agree");
  require(a.sink.digest() == b.sink.digest() && a.sink.count() == b.sink.count(), "diagnostics agree");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* text = reinterpret_cast<const char*>(data);
  const std::size_t odd_slice = size == 0U ? 1U : 1U + data[0] % 97U;
  Lane whole(text, size, LogReader::kChunkSize, Strictness::kSkipMalformed);
  Lane bytewise(text, size, 1, Strictness::kSkipMalformed);
  Lane odd(text, size, odd_slice, Strictness::kSkipMalformed);
  Lane strict(text, size, LogReader::kChunkSize, Strictness::kStopAtMalformed);

  bool strict_running = true;
  bool has_previous = false;
  std::int64_t previous_time = 0;
  std::size_t backwards = 0;
  std::size_t delivered = 0;
  for (;;) {
    const LogReader::Status status = whole.reader.next(whole.record);
    require(status != LogReader::Status::kStopped, "skip mode never stops");
    require(bytewise.reader.next(bytewise.record) == status, "1-byte reads give the same status");
    require(odd.reader.next(odd.record) == status, "odd-sized reads give the same status");
    if (strict_running) {
      const LogReader::Status strict_status = strict.reader.next(strict.record);
      if (strict_status == LogReader::Status::kStopped) {
        require(strict.reader.malformed_lines() == 1U, "strict mode stops at the first malformed line");
        strict_running = false;
      } else {
        require(strict_status == status, "strict mode follows skip mode until it stops");
        require(status == LogReader::Status::kEnd || same_record(strict.record, whole.record),
                "strict records agree");
      }
    }
    if (status == LogReader::Status::kEnd) {
      break;
    }
    require(same_record(whole.record, bytewise.record) && same_record(whole.record, odd.record),
            "records agree");
    check_record(whole.record);
    backwards += (has_previous && whole.record.time_us < previous_time) ? 1U : 0U;
    has_previous = true;
    previous_time = whole.record.time_us;
    ++delivered;
  }
  check_same_counters(whole, bytewise);
  check_same_counters(whole, odd);
  require(whole.reader.records() == delivered, "records() counts deliveries");
  require(whole.reader.backwards_timestamps() == backwards, "backwards steps counted independently");
  require(whole.reader.records() + whole.reader.malformed_lines() <= whole.reader.line_number(),
          "counts fit lines");
  require(whole.sink.count() == whole.reader.malformed_lines() + backwards, "one report per problem");
  return 0;
}
