#pragma once
// Small doubles shared by the canlog tests.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "hal/byte_stream.hpp"
#include "hal/candump_log.hpp"

namespace mu::canlog {
// In the type's namespace so that comparisons of std::vector<Diagnostic> find it.
inline bool operator==(const Diagnostic& a, const Diagnostic& b) {
  return a.line == b.line && a.error == b.error && a.timestamp_backwards == b.timestamp_backwards;
}
}  // namespace mu::canlog

namespace mu::canlog::test {

// Serves a string in reads of at most `max_read` bytes, to exercise every way a line can straddle reads.
class ChunkedSource final : public hal::ByteSource {
 public:
  ChunkedSource(const std::string& text, std::size_t max_read) : text_(text), max_read_(max_read) {}

  std::size_t read(char* buffer, std::size_t capacity) override {
    const std::size_t count = std::min({capacity, max_read_, text_.size() - position_});
    std::memcpy(buffer, text_.data() + position_, count);
    position_ += count;
    return count;
  }

 private:
  const std::string& text_;
  std::size_t max_read_;
  std::size_t position_ = 0;
};

class StringSink final : public hal::ByteSink {
 public:
  bool write(const char* data, std::size_t length) override {
    text.append(data, length);
    return true;
  }
  std::string text;
};

class RecordingSink final : public DiagnosticSink {
 public:
  void report(const Diagnostic& diagnostic) override { diagnostics.push_back(diagnostic); }
  std::vector<Diagnostic> diagnostics;
};

inline LogRecord make_record(std::int64_t time_us, const char* interface_name, std::uint32_t id,
                             std::uint8_t flags, std::vector<std::uint8_t> payload, char direction = '\0') {
  LogRecord record{};
  record.time_us = time_us;
  for (std::size_t i = 0; i < kMaxInterfaceLength && interface_name[i] != '\0'; ++i) {
    record.interface[i] = interface_name[i];
  }
  record.frame.id = id;
  record.frame.flags = flags;
  record.frame.len = static_cast<std::uint8_t>(payload.size());
  std::copy(payload.begin(), payload.end(), record.frame.data.begin());
  record.direction = direction;
  return record;
}

struct ReadResult {
  std::vector<LogRecord> records;
  std::vector<Diagnostic> diagnostics;
  LogReader::Status final_status = LogReader::Status::kEnd;
  std::size_t lines = 0;
};

inline ReadResult read_all(const std::string& text, Strictness strictness,
                           std::size_t max_read = LogReader::kChunkSize) {
  ChunkedSource source(text, max_read);
  RecordingSink sink;
  LogReader reader(source, strictness, &sink);
  ReadResult result;
  LogRecord record{};
  LogReader::Status status = LogReader::Status::kRecord;
  while ((status = reader.next(record)) == LogReader::Status::kRecord) {
    result.records.push_back(record);
  }
  result.final_status = status;
  result.diagnostics = sink.diagnostics;
  result.lines = reader.line_number();
  return result;
}

}  // namespace mu::canlog::test
