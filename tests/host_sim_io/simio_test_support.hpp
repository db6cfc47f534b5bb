#pragma once
// Helpers shared by the simio tests: in-memory sinks and reading a candump log back with mu::canlog.

#include <cstddef>
#include <string>
#include <vector>

#include "hal/byte_stream.hpp"
#include "hal/candump_log.hpp"

namespace mu::sim::test {

class StringSink final : public hal::ByteSink {
 public:
  bool write(const char* data, std::size_t length) override {
    text.append(data, length);
    return true;
  }
  std::string text;
};

struct ReadLog {
  std::vector<canlog::LogRecord> records;
  std::size_t malformed_lines = 0;
  std::size_t backwards_timestamps = 0;
};

inline ReadLog read_log(const std::string& text) {
  hal::MemoryByteSource source(text.data(), text.size());
  canlog::LogReader reader(source, canlog::Strictness::kSkipMalformed);
  ReadLog result;
  canlog::LogRecord record{};
  while (reader.next(record) == canlog::LogReader::Status::kRecord) {
    result.records.push_back(record);
  }
  result.malformed_lines = reader.malformed_lines();
  result.backwards_timestamps = reader.backwards_timestamps();
  return result;
}

// Splits CSV text into rows of fields (no quoting: the simulator writes none).
inline std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  for (const char c : text) {
    if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field.push_back(c);
    }
  }
  return rows;
}

}  // namespace mu::sim::test
