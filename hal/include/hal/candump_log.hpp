#pragma once
// candump log files (`candump -l` / `candump -L`): parse and format single lines, and stream whole logs.
//
// Line format (can-utils lib.c, docs/background.md section 3.1):  (<sec>.<usec>) <iface> <frame>[ R|T]
//   <frame>:  123#DEADBEEF  123#11.22.33  123#  123#R  123#R5  12345678#...  20000080#...  123##1112233
// Everything here is pure C++ over a ByteSource/ByteSink with fixed buffers: it runs on the host and on a
// heap-free target alike.

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/byte_stream.hpp"
#include "hal/can_frame.hpp"

namespace mu::canlog {

// Linux IFNAMSIZ is 16 including the terminator; one more character is accepted for non-Linux loggers.
inline constexpr std::size_t kMaxInterfaceLength = 16;
// Longest line the reader accepts, without the '\n' but including a '\r' of a CRLF ending. A 64-byte FD
// frame with '.' between all bytes, a 16-character interface and a 9-digit fraction needs about 250.
inline constexpr std::size_t kMaxLineLength = 512;
// Enough for any line format_line can produce (13-digit seconds, 64-byte FD payload, direction, '\n').
inline constexpr std::size_t kMaxFormattedLength = 192;

struct LogRecord {
  std::int64_t time_us;
  std::array<char, kMaxInterfaceLength + 1> interface;  // NUL-terminated
  hal::CanFrame frame;
  char direction;  // '\0' (not logged), 'R' (received) or 'T' (transmitted), from `candump -x`
};

// Equal as log entries: bytes after the interface name's terminator and beyond the payload are ignored.
bool operator==(const LogRecord& a, const LogRecord& b);
inline bool operator!=(const LogRecord& a, const LogRecord& b) { return !(a == b); }

enum class LineError : std::uint8_t {
  kNone,
  kLineTooLong,       // longer than kMaxLineLength (reader only)
  kCarriageReturn,    // a '\r' inside the line: CR-only line endings run lines together (reader only)
  kMissingTimestamp,  // does not start with '('
  kBadTimestamp,      // not "(<digits>.<6 or 9 digits>)" followed by a blank, or out of range
  kMissingInterface,
  kBadInterface,  // longer than kMaxInterfaceLength, or not printable ASCII
  kMissingFrame,
  kBadIdentifier,     // not 3 hex digits <= 7FF or 8 hex digits with bits 31..30 clear
  kMissingSeparator,  // no '#' after the identifier
  kBadData,           // odd number of hex digits, a non-hex character, or a misplaced '.'
  kDataTooLong,       // more than 8 (classical) or 64 (FD) bytes
  kBadFdLength,       // FD byte count that no DLC encodes (9..11, 13..15, ...)
  kBadFdFlags,        // FD flag nibble missing, not hex, or with bit 3 set
  kBadRtr,            // 'R' not followed by nothing or by a single length digit 0..8
  kBadErrorFrame,     // CAN_ERR_FLAG together with RTR or FD
  kTrailingGarbage,   // anything after the frame other than a single R/T direction token
};

const char* to_string(LineError error);

// Parses one line without its '\n' (a trailing '\r' is accepted). On kNone, `out` holds the record with the
// unused bytes of interface[] and data[] zeroed; on any error `out` is left unchanged. Blank and comment
// lines are errors here (kMissingTimestamp); the reader filters them out first with is_ignorable_line().
LineError parse_line(const char* text, std::size_t length, LogRecord& out);

// Blank (only spaces, tabs, '\r') or a comment starting with '#'.
bool is_ignorable_line(const char* text, std::size_t length);

// True when format_line can write the record so that parse_line gives it back: time_us >= 0, interface of
// 1..kMaxInterfaceLength printable non-blank characters, a well-formed frame, direction '\0', 'R' or 'T'.
bool is_representable(const LogRecord& record);

// Writes "(%010lld.%06lld) <iface> <frame>[ R|T]\n" with upper-case hex and no '.' separators, as candump
// does. Returns the number of characters written (no terminating NUL), or 0 when the record is not
// representable or `capacity` is too small (kMaxFormattedLength always suffices).
std::size_t format_line(const LogRecord& record, char* buffer, std::size_t capacity);

enum class Strictness : std::uint8_t { kSkipMalformed, kStopAtMalformed };

struct Diagnostic {
  std::size_t line;  // 1-based
  LineError error;   // kNone when only the timestamp went backwards
  bool timestamp_backwards;
};

class DiagnosticSink {
 public:
  virtual void report(const Diagnostic& diagnostic) = 0;

 protected:
  DiagnosticSink() = default;
  DiagnosticSink(const DiagnosticSink&) = default;
  DiagnosticSink& operator=(const DiagnosticSink&) = default;
  ~DiagnosticSink() = default;
};

// Streams records out of a candump log. Memory is the object itself (one read chunk plus one line buffer);
// nothing is allocated. Lines that fit in one chunk are parsed in place, others are assembled in the line
// buffer, so the result does not depend on how the source splits its reads.
class LogReader {
 public:
  static constexpr std::size_t kChunkSize = 4096;

  enum class Status : std::uint8_t { kRecord, kEnd, kStopped };

  LogReader(hal::ByteSource& source, Strictness strictness, DiagnosticSink* sink = nullptr);

  // kRecord: `out` holds the next record. kEnd: the source is exhausted. kStopped: strict mode met a
  // malformed line (reported to the sink); every later call returns kStopped as well.
  [[nodiscard]] Status next(LogRecord& out);

  std::size_t line_number() const { return line_number_; }  // lines consumed so far
  std::size_t records() const { return records_; }
  std::size_t malformed_lines() const { return malformed_lines_; }
  std::size_t backwards_timestamps() const { return backwards_timestamps_; }

 private:
  struct Line {
    const char* text;
    std::size_t length;
    bool too_long;
    bool carriage_return_inside;
  };
  enum class Outcome : std::uint8_t { kRecord, kSkipped, kStop };

  bool next_line(Line& line);
  bool refill();
  void append_to_line_buffer(const char* text, std::size_t length);
  void note_carriage_returns(const char* text, std::size_t length);
  Line take_line_buffer();
  Outcome handle_line(const Line& line, LogRecord& out);
  Outcome reject(LineError error);
  void check_timestamp_order(std::int64_t time_us);
  void report(LineError error, bool timestamp_backwards);

  hal::ByteSource& source_;
  DiagnosticSink* sink_;
  Strictness strictness_;
  std::array<char, kChunkSize> chunk_{};
  std::size_t chunk_position_ = 0;
  std::size_t chunk_size_ = 0;
  std::array<char, kMaxLineLength> line_buffer_{};
  std::size_t line_buffer_length_ = 0;
  bool line_buffer_overflow_ = false;
  bool line_buffer_carriage_return_ = false;  // a '\r' followed by more of the line
  bool line_buffer_ends_in_carriage_return_ = false;
  bool source_exhausted_ = false;
  bool stopped_ = false;
  bool has_previous_time_ = false;
  std::int64_t previous_time_us_ = 0;
  std::size_t line_number_ = 0;
  std::size_t records_ = 0;
  std::size_t malformed_lines_ = 0;
  std::size_t backwards_timestamps_ = 0;
};

// Writes records as log lines to a sink.
class LogWriter {
 public:
  explicit LogWriter(hal::ByteSink& sink) : sink_(sink) {}

  // False (and nothing written) when the record is not representable; false when the sink fails.
  [[nodiscard]] bool write(const LogRecord& record);
  std::size_t records() const { return records_; }

 private:
  hal::ByteSink& sink_;
  std::size_t records_ = 0;
};

}  // namespace mu::canlog
