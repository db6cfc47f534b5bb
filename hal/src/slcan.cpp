#include "hal/slcan.hpp"

namespace mu::hal::slcan {
namespace {

constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;
constexpr std::size_t kTimestampDigits = 4;
constexpr std::uint8_t kNotHex = 0xFFU;

constexpr std::array<char, 16> kHexUpper{'0', '1', '2', '3', '4', '5', '6', '7',
                                         '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};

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

// At most 8 digits, so the value always fits.
bool parse_hex(const char* text, std::size_t digits, std::uint32_t& value) {
  value = 0;
  for (std::size_t i = 0; i < digits; ++i) {
    const std::uint8_t nibble = hex_value(text[i]);
    if (nibble == kNotHex) {
      return false;
    }
    value = (value << 4U) | nibble;
  }
  return true;
}

// Writes `digits` upper-case hex digits of `value`, most significant first.
char* put_hex(char* out, std::uint32_t value, std::size_t digits) {
  for (std::size_t i = digits; i > 0; --i) {
    *out++ = kHexUpper[(value >> (4U * (i - 1U))) & 0xFU];
  }
  return out;
}

std::size_t format_line(const CanFrame& frame, const std::uint16_t* timestamp_ms, LineBuffer& out) {
  if (!is_representable(frame)) {
    return 0;
  }
  char* const begin = out.data();
  char* cursor = begin;
  const bool extended = frame.is_extended();
  if (frame.is_rtr()) {
    *cursor++ = extended ? 'R' : 'r';
  } else {
    *cursor++ = extended ? 'T' : 't';
  }
  cursor = put_hex(cursor, frame.id, extended ? kExtendedIdDigits : kStandardIdDigits);
  *cursor++ = static_cast<char>('0' + frame.len);
  for (std::size_t i = 0; i < frame.payload_size(); ++i) {
    cursor = put_hex(cursor, frame.data[i], 2);
  }
  if (timestamp_ms != nullptr) {
    cursor = put_hex(cursor, *timestamp_ms % kTimestampModulusMs, kTimestampDigits);
  }
  *cursor++ = kOk;
  return static_cast<std::size_t>(cursor - begin);
}

ParsedLine rejected(ParseError error, Command command = Command::kUnknown) {
  ParsedLine line;
  line.kind = LineKind::kRejected;
  line.error = error;
  line.command = command;
  return line;
}

// Everything after the DLC: the data digits, then nothing or a timestamp.
ParsedLine parse_payload(const char* text, std::size_t length, std::size_t position, ParsedLine line) {
  const std::size_t data_digits = 2U * line.frame.payload_size();
  if (length - position < data_digits) {
    return rejected(ParseError::kDataLengthMismatch);
  }
  for (std::size_t i = 0; i < line.frame.payload_size(); ++i) {
    std::uint32_t byte = 0;
    if (!parse_hex(text + position + 2U * i, 2, byte)) {
      return rejected(ParseError::kNonHexData);
    }
    line.frame.data[i] = static_cast<std::uint8_t>(byte);
  }
  position += data_digits;
  const std::size_t trailing = length - position;
  if (trailing == 0U) {
    return line;
  }
  if (trailing != kTimestampDigits) {
    return rejected(ParseError::kDataLengthMismatch);
  }
  std::uint32_t timestamp = 0;
  if (!parse_hex(text + position, kTimestampDigits, timestamp) || timestamp >= kTimestampModulusMs) {
    return rejected(ParseError::kBadTimestamp);
  }
  line.has_timestamp = true;
  line.timestamp_ms = static_cast<std::uint16_t>(timestamp);
  return line;
}

ParsedLine parse_frame(const char* text, std::size_t length, bool extended, bool rtr) {
  const std::size_t id_digits = extended ? kExtendedIdDigits : kStandardIdDigits;
  if (length - 1U < id_digits) {
    return rejected(ParseError::kTruncatedIdentifier);
  }
  std::uint32_t id = 0;
  if (!parse_hex(text + 1, id_digits, id)) {
    return rejected(ParseError::kNonHexIdentifier);
  }
  if (id > (extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId)) {
    return rejected(ParseError::kIdentifierOutOfRange);
  }
  ParsedLine line;
  line.kind = LineKind::kFrame;
  line.frame.id = id;
  line.frame.flags =
      static_cast<std::uint8_t>((extended ? CanFrame::kExtended : 0U) | (rtr ? CanFrame::kRtr : 0U));
  std::size_t position = 1U + id_digits;
  if (position == length) {
    // slcanpty accepts RTR lines without a DLC, which a commercial tool sends: length 0.
    return rtr ? line : rejected(ParseError::kMissingDlc);
  }
  // Hex digits above 9 are DLC values too (FD and len8_dlc codes): reported as out of range, not garbage.
  const std::uint8_t dlc = hex_value(text[position]);
  if (dlc == kNotHex) {
    return rejected(ParseError::kBadDlc);
  }
  if (dlc > CanFrame::kMaxClassicalData) {
    return rejected(ParseError::kDlcOutOfRange);
  }
  line.frame.len = dlc;
  ++position;
  return parse_payload(text, length, position, line);
}

ParsedLine command(Command which, std::uint32_t argument = 0) {
  ParsedLine line;
  line.kind = LineKind::kCommand;
  line.command = which;
  line.argument = argument;
  return line;
}

// A command letter followed by exactly `digits` hex digits whose value is at most `maximum`.
ParsedLine command_with_hex(const char* text, std::size_t length, Command which, std::size_t digits,
                            std::uint32_t maximum) {
  std::uint32_t argument = 0;
  if (length != 1U + digits || !parse_hex(text + 1, digits, argument) || argument > maximum) {
    return rejected(ParseError::kBadArgument, which);
  }
  return command(which, argument);
}

// A command letter followed by one decimal digit, at most `maximum`.
ParsedLine command_with_digit(const char* text, std::size_t length, Command which, std::uint32_t maximum) {
  if (length != 2U || text[1] < '0' || text[1] > '9') {
    return rejected(ParseError::kBadArgument, which);
  }
  const auto argument = static_cast<std::uint32_t>(text[1] - '0');
  return argument <= maximum ? command(which, argument) : rejected(ParseError::kBadArgument, which);
}

ParsedLine command_alone(std::size_t length, Command which) {
  return length == 1U ? command(which) : rejected(ParseError::kBadArgument, which);
}

ParsedLine parse_command(const char* text, std::size_t length) {
  switch (text[0]) {
    case 'O':
      return command_alone(length, Command::kOpen);
    case 'L':
      return command_alone(length, Command::kListenOnly);
    case 'C':
      return command_alone(length, Command::kClose);
    case 'V':
      return command_alone(length, Command::kVersion);
    case 'v':
      return command_alone(length, Command::kDetailedVersion);
    case 'N':
      return command_alone(length, Command::kSerialNumber);
    case 'F':
      return command_alone(length, Command::kStatusFlags);
    case 'P':
      return command_alone(length, Command::kPoll);
    case 'A':
      return command_alone(length, Command::kPollAll);
    case 'S':
      return command_with_digit(text, length, Command::kBitrate, 8);
    case 'Z':
      return command_with_digit(text, length, Command::kTimestamps, 1);
    case 'X':
      return command_with_digit(text, length, Command::kAutoPoll, 1);
    case 'U':
      return command_with_digit(text, length, Command::kUartSpeed, 9);
    case 's':
      return command_with_hex(text, length, Command::kBitTiming, 4, 0xFFFFU);
    case 'M':
      return command_with_hex(text, length, Command::kAcceptanceCode, 8, 0xFFFFFFFFU);
    case 'm':
      return command_with_hex(text, length, Command::kAcceptanceMask, 8, 0xFFFFFFFFU);
    default:
      return rejected(ParseError::kUnknownCommand);
  }
}

}  // namespace

bool is_representable(const CanFrame& frame) {
  return is_well_formed(frame) && !frame.is_fd() && !frame.is_error();
}

std::size_t format_frame(const CanFrame& frame, LineBuffer& out) { return format_line(frame, nullptr, out); }

std::size_t format_frame(const CanFrame& frame, std::uint16_t timestamp_ms, LineBuffer& out) {
  return format_line(frame, &timestamp_ms, out);
}

std::uint16_t timestamp_ms(std::int64_t time_us) {
  constexpr std::int64_t kModulus = kTimestampModulusMs;
  // Floor division keeps negative times in range and consistent with positive ones.
  std::int64_t ms = time_us / 1000;
  if (time_us % 1000 < 0) {
    --ms;
  }
  std::int64_t within = ms % kModulus;
  if (within < 0) {
    within += kModulus;
  }
  return static_cast<std::uint16_t>(within);
}

ParsedLine parse_line(const char* text, std::size_t length) {
  if (length == 0U) {
    return rejected(ParseError::kEmpty);
  }
  if (length > kMaxLineLength) {
    return rejected(ParseError::kTooLong);
  }
  switch (text[0]) {
    case 't':
      return parse_frame(text, length, false, false);
    case 'T':
      return parse_frame(text, length, true, false);
    case 'r':
      return parse_frame(text, length, false, true);
    case 'R':
      return parse_frame(text, length, true, true);
    default:
      return parse_command(text, length);
  }
}

const char* to_string(ParseError error) {
  switch (error) {
    case ParseError::kNone:
      return "ok";
    case ParseError::kEmpty:
      return "empty line";
    case ParseError::kTooLong:
      return "line too long";
    case ParseError::kUnknownCommand:
      return "unknown command";
    case ParseError::kBadArgument:
      return "bad command argument";
    case ParseError::kTruncatedIdentifier:
      return "truncated identifier";
    case ParseError::kNonHexIdentifier:
      return "non-hex identifier";
    case ParseError::kIdentifierOutOfRange:
      return "identifier out of range";
    case ParseError::kMissingDlc:
      return "missing DLC";
    case ParseError::kBadDlc:
      return "DLC is not a digit";
    case ParseError::kDlcOutOfRange:
      return "DLC above 8";
    case ParseError::kDataLengthMismatch:
      return "data length does not match the DLC";
    case ParseError::kNonHexData:
      return "non-hex data";
    case ParseError::kBadTimestamp:
      return "bad timestamp";
  }
  return "unknown error";
}

LineAssembler::Result LineAssembler::push(char byte) {
  if (completed_) {
    size_ = 0;
    overlong_ = false;
    completed_ = false;
  }
  if (byte == kOk) {
    completed_ = true;
    if (overlong_) {
      size_ = 0;  // what is left is only the line's head: nobody should read it as a line
      return Result::kOverlong;
    }
    return Result::kLine;
  }
  if (overlong_) {
    return Result::kPending;
  }
  if (size_ == buffer_.size()) {
    overlong_ = true;
    return Result::kPending;
  }
  buffer_[size_++] = byte;
  return Result::kPending;
}

void LineAssembler::reset() {
  size_ = 0;
  overlong_ = false;
  completed_ = false;
}

}  // namespace mu::hal::slcan
