#include "hal/candump_log.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace mu::canlog {
namespace {

using hal::CanFrame;

constexpr std::uint8_t kNotHex = 0xFFU;
constexpr std::uint64_t kMicrosPerSecond = 1000000U;
constexpr std::size_t kMicroDigits = 6;
constexpr std::size_t kNanoDigits = 9;  // `candump -N` (upstream); truncated to microseconds
constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;
constexpr std::uint32_t kErrorFlag = 0x20000000U;       // CAN_ERR_FLAG
constexpr std::uint32_t kEffRtrFlagBits = 0xC0000000U;  // CAN_EFF_FLAG | CAN_RTR_FLAG: never part of a log id
constexpr std::uint8_t kFdBrsBit = 0x1U;                // CANFD_BRS
constexpr std::uint8_t kFdEsiBit = 0x2U;                // CANFD_ESI
constexpr std::uint8_t kFdUnknownBit = 0x8U;            // no such flag; CANFD_FDF (0x4) is implied, accepted
constexpr char kIdDelimiter = '#';
constexpr char kDataSeparator = '.';

std::uint8_t hex_value(char c) {
  if (c >= '0' && c <= '9') {
    return static_cast<std::uint8_t>(c - '0');
  }
  if (c >= 'A' && c <= 'F') {
    return static_cast<std::uint8_t>(c - 'A' + 10);
  }
  if (c >= 'a' && c <= 'f') {
    return static_cast<std::uint8_t>(c - 'a' + 10);
  }
  return kNotHex;
}

bool is_blank(char c) { return c == ' ' || c == '\t'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
// Printable ASCII without the blank: what survives being written as a whitespace-delimited token.
bool is_token_char(char c) { return c > ' ' && c < '\x7F'; }

// A read position inside one line.
class Cursor {
 public:
  Cursor(const char* begin, const char* end) : position_(begin), end_(end) {}

  bool at_end() const { return position_ == end_; }
  char peek() const { return *position_; }
  const char* position() const { return position_; }
  void advance() { ++position_; }

  bool consume(char c) {
    if (at_end() || peek() != c) {
      return false;
    }
    advance();
    return true;
  }

  void skip_blanks() {
    while (!at_end() && is_blank(peek())) {
      advance();
    }
  }

  // Consumes up to the next blank or the end; returns the end of the token.
  const char* take_token() {
    while (!at_end() && !is_blank(peek())) {
      advance();
    }
    return position_;
  }

 private:
  const char* position_;
  const char* end_;
};

// Digits of the seconds part; saturates instead of overflowing so that absurd values are rejected below.
bool parse_seconds(Cursor& cursor, std::uint64_t& seconds) {
  constexpr std::uint64_t kSaturation = std::numeric_limits<std::uint64_t>::max() / 10U - 10U;
  bool any = false;
  seconds = 0;
  while (!cursor.at_end() && is_digit(cursor.peek())) {
    seconds = std::min(kSaturation, seconds * 10U + static_cast<std::uint64_t>(cursor.peek() - '0'));
    cursor.advance();
    any = true;
  }
  return any;
}

// Exactly 6 (microseconds) or 9 (nanoseconds) digits; more precision than microseconds is dropped.
bool parse_fraction(Cursor& cursor, std::uint64_t& micros) {
  std::size_t digits = 0;
  micros = 0;
  while (!cursor.at_end() && is_digit(cursor.peek())) {
    if (digits < kMicroDigits) {
      micros = micros * 10U + static_cast<std::uint64_t>(cursor.peek() - '0');
    }
    ++digits;
    cursor.advance();
  }
  return digits == kMicroDigits || digits == kNanoDigits;
}

LineError parse_timestamp(Cursor& cursor, std::int64_t& time_us) {
  if (!cursor.consume('(')) {
    return LineError::kMissingTimestamp;
  }
  std::uint64_t seconds = 0;
  std::uint64_t micros = 0;
  if (!parse_seconds(cursor, seconds) || !cursor.consume('.') || !parse_fraction(cursor, micros) ||
      !cursor.consume(')')) {
    return LineError::kBadTimestamp;
  }
  constexpr auto kMaxTime = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (seconds > (kMaxTime - micros) / kMicrosPerSecond) {
    return LineError::kBadTimestamp;
  }
  time_us = static_cast<std::int64_t>(seconds * kMicrosPerSecond + micros);
  if (cursor.at_end()) {
    return LineError::kMissingInterface;
  }
  return is_blank(cursor.peek()) ? LineError::kNone : LineError::kBadTimestamp;
}

LineError parse_interface(Cursor& cursor, std::array<char, kMaxInterfaceLength + 1>& name) {
  cursor.skip_blanks();
  if (cursor.at_end()) {
    return LineError::kMissingInterface;
  }
  const char* begin = cursor.position();
  const char* end = cursor.take_token();
  const auto length = static_cast<std::size_t>(end - begin);
  if (length > kMaxInterfaceLength || !std::all_of(begin, end, is_token_char)) {
    return LineError::kBadInterface;
  }
  name.fill('\0');
  std::copy(begin, end, name.begin());
  return LineError::kNone;
}

bool parse_hex_number(const char* begin, const char* end, std::uint32_t& value) {
  value = 0;
  for (const char* p = begin; p != end; ++p) {
    const std::uint8_t nibble = hex_value(*p);
    if (nibble == kNotHex) {
      return false;
    }
    value = (value << 4U) | nibble;
  }
  return true;
}

// 3 digits: standard id. 8 digits: extended id, or an error frame when CAN_ERR_FLAG is set (lib.c rule).
LineError parse_identifier(const char* begin, const char* end, CanFrame& frame) {
  const auto digits = static_cast<std::size_t>(end - begin);
  std::uint32_t value = 0;
  if ((digits != kStandardIdDigits && digits != kExtendedIdDigits) || !parse_hex_number(begin, end, value)) {
    return LineError::kBadIdentifier;
  }
  if (digits == kStandardIdDigits) {
    frame.id = value;
    return value <= CanFrame::kMaxStandardId ? LineError::kNone : LineError::kBadIdentifier;
  }
  if ((value & kEffRtrFlagBits) != 0U) {
    return LineError::kBadIdentifier;
  }
  frame.id = value & CanFrame::kMaxExtendedId;
  frame.flags = ((value & kErrorFlag) != 0U) ? CanFrame::kError : CanFrame::kExtended;
  return LineError::kNone;
}

// Hex byte pairs, optionally with one '.' between two bytes.
LineError parse_payload(const char* begin, const char* end, std::size_t max_bytes, CanFrame& frame) {
  std::size_t count = 0;
  const char* p = begin;
  while (p != end) {
    if (count != 0U && *p == kDataSeparator) {
      ++p;
      if (p == end) {
        return LineError::kBadData;
      }
    }
    if (end - p < 2) {
      return LineError::kBadData;
    }
    const std::uint8_t high = hex_value(p[0]);
    const std::uint8_t low = hex_value(p[1]);
    if (high == kNotHex || low == kNotHex) {
      return LineError::kBadData;
    }
    if (count == max_bytes) {
      return LineError::kDataTooLong;
    }
    frame.data[count] = static_cast<std::uint8_t>((high << 4U) | low);
    ++count;
    p += 2;
  }
  frame.len = static_cast<std::uint8_t>(count);
  return LineError::kNone;
}

// After "#R": nothing (length 0) or one length digit 0..8.
LineError parse_rtr_length(const char* begin, const char* end, CanFrame& frame) {
  if (begin == end) {
    frame.len = 0;
    return LineError::kNone;
  }
  if (end - begin != 1 || !is_digit(*begin) || *begin > '8') {
    return LineError::kBadRtr;
  }
  frame.len = static_cast<std::uint8_t>(*begin - '0');
  return LineError::kNone;
}

// After "##": the flag nibble, then up to 64 bytes of a valid FD length.
LineError parse_fd_body(const char* begin, const char* end, CanFrame& frame) {
  const std::uint8_t nibble = (begin == end) ? kNotHex : hex_value(*begin);
  if (nibble == kNotHex || (nibble & kFdUnknownBit) != 0U) {
    return LineError::kBadFdFlags;
  }
  frame.flags = static_cast<std::uint8_t>(frame.flags | CanFrame::kFd);
  if ((nibble & kFdBrsBit) != 0U) {
    frame.flags = static_cast<std::uint8_t>(frame.flags | CanFrame::kBrs);
  }
  if ((nibble & kFdEsiBit) != 0U) {
    frame.flags = static_cast<std::uint8_t>(frame.flags | CanFrame::kEsi);
  }
  const LineError error = parse_payload(begin + 1, end, CanFrame::kMaxData, frame);
  if (error != LineError::kNone) {
    return error;
  }
  return hal::is_valid_fd_length(frame.len) ? LineError::kNone : LineError::kBadFdLength;
}

// The part after "<id>#": FD body, RTR request or classical payload.
LineError parse_frame_body(const char* begin, const char* end, CanFrame& frame) {
  const bool fd = begin != end && *begin == kIdDelimiter;
  const bool rtr = begin != end && (*begin == 'R' || *begin == 'r');
  if (frame.is_error() && (fd || rtr)) {
    return LineError::kBadErrorFrame;
  }
  if (fd) {
    return parse_fd_body(begin + 1, end, frame);
  }
  if (rtr) {
    frame.flags = static_cast<std::uint8_t>(frame.flags | CanFrame::kRtr);
    return parse_rtr_length(begin + 1, end, frame);
  }
  return parse_payload(begin, end, CanFrame::kMaxClassicalData, frame);
}

LineError parse_frame(Cursor& cursor, CanFrame& frame) {
  cursor.skip_blanks();
  if (cursor.at_end()) {
    return LineError::kMissingFrame;
  }
  const char* begin = cursor.position();
  const char* end = cursor.take_token();
  const char* delimiter = std::find(begin, end, kIdDelimiter);
  if (delimiter == end) {
    return LineError::kMissingSeparator;
  }
  frame = CanFrame{};
  const LineError error = parse_identifier(begin, delimiter, frame);
  return error != LineError::kNone ? error : parse_frame_body(delimiter + 1, end, frame);
}

// An optional single 'R' or 'T' token (`candump -x`), then only blanks.
LineError parse_direction(Cursor& cursor, char& direction) {
  cursor.skip_blanks();
  direction = '\0';
  if (cursor.at_end()) {
    return LineError::kNone;
  }
  const char* begin = cursor.position();
  const char* end = cursor.take_token();
  if (end - begin != 1 || (*begin != 'R' && *begin != 'T')) {
    return LineError::kTrailingGarbage;
  }
  direction = *begin;
  cursor.skip_blanks();
  return cursor.at_end() ? LineError::kNone : LineError::kTrailingGarbage;
}

std::size_t without_carriage_return(const char* text, std::size_t length) {
  return (length != 0U && text[length - 1U] == '\r') ? length - 1U : length;
}

// A '\r' with more of the line after it: only the one before '\n' belongs to a line ending (CRLF).
bool has_carriage_return_inside(const char* text, std::size_t length) {
  return length > 1U && std::memchr(text, '\r', length - 1U) != nullptr;
}

std::size_t interface_length(const std::array<char, kMaxInterfaceLength + 1>& name) {
  return static_cast<std::size_t>(std::find(name.begin(), name.end(), '\0') - name.begin());
}

// Appends to a caller buffer and remembers whether it ran out of room.
class LineBuilder {
 public:
  LineBuilder(char* buffer, std::size_t capacity) : buffer_(buffer), capacity_(capacity) {}

  void put(char c) {
    if (size_ == capacity_) {
      overflow_ = true;
      return;
    }
    buffer_[size_] = c;
    ++size_;
  }

  void put_text(const char* text, std::size_t length) {
    for (std::size_t i = 0; i < length; ++i) {
      put(text[i]);
    }
  }

  void put_decimal(std::uint64_t value, std::size_t min_digits) {
    std::array<char, 20> digits{};  // 2^64 has 20 decimal digits
    std::size_t count = 0;
    do {
      digits[count] = static_cast<char>('0' + static_cast<int>(value % 10U));
      ++count;
      value /= 10U;
    } while (value != 0U);
    for (std::size_t i = count; i < min_digits; ++i) {
      put('0');
    }
    while (count != 0U) {
      --count;
      put(digits[count]);
    }
  }

  void put_hex(std::uint32_t value, std::size_t digits) {
    constexpr std::array<char, 16> kUpperHex = {'0', '1', '2', '3', '4', '5', '6', '7',
                                                '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};
    while (digits != 0U) {
      --digits;
      put(kUpperHex[(value >> (4U * digits)) & 0xFU]);
    }
  }

  std::size_t finish() const { return overflow_ ? 0U : size_; }

 private:
  char* buffer_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool overflow_ = false;
};

void put_identifier(LineBuilder& builder, const CanFrame& frame) {
  if (frame.is_error()) {
    builder.put_hex(frame.id | kErrorFlag, kExtendedIdDigits);
  } else if (frame.is_extended()) {
    builder.put_hex(frame.id, kExtendedIdDigits);
  } else {
    builder.put_hex(frame.id, kStandardIdDigits);
  }
}

void put_frame(LineBuilder& builder, const CanFrame& frame) {
  put_identifier(builder, frame);
  builder.put(kIdDelimiter);
  if (frame.is_fd()) {
    builder.put(kIdDelimiter);
    const unsigned nibble = (frame.has_brs() ? kFdBrsBit : 0U) | (frame.has_esi() ? kFdEsiBit : 0U);
    builder.put_hex(nibble, 1);
  } else if (frame.is_rtr()) {
    builder.put('R');
    if (frame.len != 0U) {
      builder.put_decimal(frame.len, 1);
    }
    return;
  }
  for (std::size_t i = 0; i < frame.len; ++i) {
    builder.put_hex(frame.data[i], 2);
  }
}

}  // namespace

bool operator==(const LogRecord& a, const LogRecord& b) {
  const std::size_t length = interface_length(a.interface);
  return a.time_us == b.time_us && a.direction == b.direction && a.frame == b.frame &&
         length == interface_length(b.interface) &&
         std::equal(a.interface.begin(), a.interface.begin() + static_cast<std::ptrdiff_t>(length),
                    b.interface.begin());
}

const char* to_string(LineError error) {
  switch (error) {
    case LineError::kNone:
      return "no error";
    case LineError::kLineTooLong:
      return "line too long";
    case LineError::kCarriageReturn:
      return "no line ending (CR-only line endings)";
    case LineError::kMissingTimestamp:
      return "missing timestamp";
    case LineError::kBadTimestamp:
      return "bad timestamp";
    case LineError::kMissingInterface:
      return "missing interface";
    case LineError::kBadInterface:
      return "bad interface name";
    case LineError::kMissingFrame:
      return "missing frame";
    case LineError::kBadIdentifier:
      return "bad identifier";
    case LineError::kMissingSeparator:
      return "missing '#' separator";
    case LineError::kBadData:
      return "bad data";
    case LineError::kDataTooLong:
      return "data too long";
    case LineError::kBadFdLength:
      return "invalid CAN FD length";
    case LineError::kBadFdFlags:
      return "bad CAN FD flags";
    case LineError::kBadRtr:
      return "bad RTR length";
    case LineError::kBadErrorFrame:
      return "error frame with RTR or FD";
    case LineError::kTrailingGarbage:
      return "trailing garbage";
  }
  return "unknown error";
}

LineError parse_line(const char* text, std::size_t length, LogRecord& out) {
  Cursor cursor(text, text + without_carriage_return(text, length));
  LogRecord record{};
  LineError error = parse_timestamp(cursor, record.time_us);
  if (error == LineError::kNone) {
    error = parse_interface(cursor, record.interface);
  }
  if (error == LineError::kNone) {
    error = parse_frame(cursor, record.frame);
  }
  if (error == LineError::kNone) {
    error = parse_direction(cursor, record.direction);
  }
  if (error == LineError::kNone) {
    out = record;
  }
  return error;
}

bool is_ignorable_line(const char* text, std::size_t length) {
  const char* end = text + without_carriage_return(text, length);
  return (text != end && *text == '#') || std::all_of(text, end, is_blank);
}

bool is_representable(const LogRecord& record) {
  const std::size_t name_length = interface_length(record.interface);
  const auto* name = record.interface.data();
  const bool name_ok = name_length != 0U && name_length <= kMaxInterfaceLength &&
                       std::all_of(name, name + name_length, is_token_char);
  const bool direction_ok = record.direction == '\0' || record.direction == 'R' || record.direction == 'T';
  return record.time_us >= 0 && name_ok && direction_ok && hal::is_well_formed(record.frame);
}

std::size_t format_line(const LogRecord& record, char* buffer, std::size_t capacity) {
  if (!is_representable(record)) {
    return 0U;
  }
  const auto time_us = static_cast<std::uint64_t>(record.time_us);
  LineBuilder builder(buffer, capacity);
  builder.put('(');
  builder.put_decimal(time_us / kMicrosPerSecond, 10);
  builder.put('.');
  builder.put_decimal(time_us % kMicrosPerSecond, kMicroDigits);
  builder.put(')');
  builder.put(' ');
  builder.put_text(record.interface.data(), interface_length(record.interface));
  builder.put(' ');
  put_frame(builder, record.frame);
  if (record.direction != '\0') {
    builder.put(' ');
    builder.put(record.direction);
  }
  builder.put('\n');
  return builder.finish();
}

LogReader::LogReader(hal::ByteSource& source, Strictness strictness, DiagnosticSink* sink)
    : source_(source), sink_(sink), strictness_(strictness) {}

LogReader::Status LogReader::next(LogRecord& out) {
  Line line{};
  while (!stopped_ && next_line(line)) {
    switch (handle_line(line, out)) {
      case Outcome::kRecord:
        return Status::kRecord;
      case Outcome::kStop:
        stopped_ = true;
        break;
      case Outcome::kSkipped:
        break;
    }
  }
  return stopped_ ? Status::kStopped : Status::kEnd;
}

bool LogReader::refill() {
  if (source_exhausted_) {
    return false;
  }
  chunk_position_ = 0;
  // A source that over-reports must not make the reader index past its own buffer.
  chunk_size_ = std::min(source_.read(chunk_.data(), chunk_.size()), chunk_.size());
  source_exhausted_ = chunk_size_ == 0U;
  return !source_exhausted_;
}

bool LogReader::next_line(Line& line) {
  for (;;) {
    if (chunk_position_ == chunk_size_ && !refill()) {
      // A last line without '\n' still counts.
      const bool pending = line_buffer_length_ != 0U || line_buffer_overflow_;
      if (pending) {
        line = take_line_buffer();
      }
      return pending;
    }
    const char* begin = chunk_.data() + chunk_position_;
    const std::size_t available = chunk_size_ - chunk_position_;
    const auto* newline = static_cast<const char*>(std::memchr(begin, '\n', available));
    const std::size_t piece = (newline != nullptr) ? static_cast<std::size_t>(newline - begin) : available;
    chunk_position_ += (newline != nullptr) ? piece + 1U : piece;
    if (newline != nullptr && line_buffer_length_ == 0U && !line_buffer_overflow_) {
      line = Line{begin, piece, piece > kMaxLineLength, has_carriage_return_inside(begin, piece)};
      return true;
    }
    append_to_line_buffer(begin, piece);
    if (newline != nullptr) {
      line = take_line_buffer();
      return true;
    }
  }
}

void LogReader::append_to_line_buffer(const char* text, std::size_t length) {
  note_carriage_returns(text, length);
  if (line_buffer_overflow_ || length > line_buffer_.size() - line_buffer_length_) {
    line_buffer_overflow_ = true;  // the rest of the line is dropped until its '\n'
    return;
  }
  std::memcpy(line_buffer_.data() + line_buffer_length_, text, length);
  line_buffer_length_ += length;
}

// Kept across pieces and past an overflow: a CR-only log is one line far longer than the buffer.
void LogReader::note_carriage_returns(const char* text, std::size_t length) {
  if (length == 0U) {
    return;
  }
  line_buffer_carriage_return_ = line_buffer_carriage_return_ || line_buffer_ends_in_carriage_return_ ||
                                 has_carriage_return_inside(text, length);
  line_buffer_ends_in_carriage_return_ = text[length - 1U] == '\r';
}

// The buffer is reset at once; its bytes stay valid until the next append, i.e. the next next_line().
LogReader::Line LogReader::take_line_buffer() {
  const Line line{line_buffer_.data(), line_buffer_length_, line_buffer_overflow_,
                  line_buffer_carriage_return_};
  line_buffer_length_ = 0;
  line_buffer_overflow_ = false;
  line_buffer_carriage_return_ = false;
  line_buffer_ends_in_carriage_return_ = false;
  return line;
}

LogReader::Outcome LogReader::handle_line(const Line& line, LogRecord& out) {
  ++line_number_;
  // First: the lines that CR-only endings run together are usually too long as well.
  if (line.carriage_return_inside) {
    return reject(LineError::kCarriageReturn);
  }
  if (line.too_long) {
    return reject(LineError::kLineTooLong);
  }
  if (is_ignorable_line(line.text, line.length)) {
    return Outcome::kSkipped;
  }
  const LineError error = parse_line(line.text, line.length, out);
  if (error != LineError::kNone) {
    return reject(error);
  }
  check_timestamp_order(out.time_us);
  ++records_;
  return Outcome::kRecord;
}

LogReader::Outcome LogReader::reject(LineError error) {
  ++malformed_lines_;
  report(error, false);
  return strictness_ == Strictness::kStopAtMalformed ? Outcome::kStop : Outcome::kSkipped;
}

// Backwards time is a property of the recording (can-utils #233), not a parse error: report, keep the record.
void LogReader::check_timestamp_order(std::int64_t time_us) {
  if (has_previous_time_ && time_us < previous_time_us_) {
    ++backwards_timestamps_;
    report(LineError::kNone, true);
  }
  has_previous_time_ = true;
  previous_time_us_ = time_us;
}

void LogReader::report(LineError error, bool timestamp_backwards) {
  if (sink_ != nullptr) {
    sink_->report(Diagnostic{line_number_, error, timestamp_backwards});
  }
}

bool LogWriter::write(const LogRecord& record) {
  std::array<char, kMaxFormattedLength> line{};
  const std::size_t length = format_line(record, line.data(), line.size());
  if (length == 0U || !sink_.write(line.data(), length)) {
    return false;
  }
  ++records_;
  return true;
}

}  // namespace mu::canlog
