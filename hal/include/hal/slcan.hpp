#pragma once
// slcan (Lawicel serial-line CAN) ASCII codec: one classical CAN frame or one adapter command per line,
// each line ended by CR (docs/background.md section 6). Fixed buffers, no heap, no stdio: the same code runs
// in the target firmware (UART side) and in host tools.
//
//   t<iii><l><dd..>[tttt]        11-bit data frame          t4563112233
//   T<iiiiiiii><l><dd..>[tttt]   29-bit data frame          T12ABCDEF2AA55
//   r<iii>[l][tttt], R<iiiiiiii>[l][tttt]   RTR frames      r1230
//
// Output is upper-case hex, as the kernel's hex_asc_upper; input accepts either case. The optional
// timestamp (Z1) is 4 hex digits of milliseconds modulo 60000.

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"

namespace mu::hal::slcan {

// The adapter's answers: CR for OK, BEL for error.
inline constexpr char kOk = '\r';
inline constexpr char kBell = '\a';

// SLC_MTU of the kernel driver and slcanpty: the longest classical line (extended id, 8 data bytes and a
// timestamp), its CR and a NUL, plus one.
inline constexpr std::size_t kMtu = sizeof("T1111222281122334455667788EA5F\r") + 1;
// Characters before the CR in that longest line: a longer line cannot be valid.
inline constexpr std::size_t kMaxLineLength = sizeof("T1111222281122334455667788EA5F") - 1;
static_assert(kMtu == 33U && kMaxLineLength == 30U, "SLC_MTU as in slcan-core.c and slcanpty.c");

// Timestamps count milliseconds within the minute, as slcanpty's (sec % 60) * 1000 + usec / 1000.
inline constexpr std::uint16_t kTimestampModulusMs = 60000U;

// Room for any formatted line, CR included.
using LineBuffer = std::array<char, kMtu>;

// True for the frames slcan can carry: well-formed classical data or RTR frames (no FD, no error frames).
bool is_representable(const CanFrame& frame);

// Writes the frame's line, CR included, into `out` and returns its length; 0 (and `out` unspecified) when
// the frame is not representable. The second form appends the Z1 timestamp (taken modulo 60000).
std::size_t format_frame(const CanFrame& frame, LineBuffer& out);
std::size_t format_frame(const CanFrame& frame, std::uint16_t timestamp_ms, LineBuffer& out);

// The Z1 timestamp of a monotonic time in microseconds (negative times wrap into 0..59999 as well).
std::uint16_t timestamp_ms(std::int64_t time_us);

enum class Command : std::uint8_t {
  kOpen,             // O
  kListenOnly,       // L: open without sending onto the bus
  kClose,            // C
  kBitrate,          // Sn: argument n, 0..8 (10k, 20k, 50k, 100k, 125k, 250k, 500k, 800k, 1M)
  kBitTiming,        // sxxyy: argument BTR0 << 8 | BTR1
  kVersion,          // V
  kDetailedVersion,  // v
  kSerialNumber,     // N
  kStatusFlags,      // F
  kTimestamps,       // Zn: argument 0 (off) or 1 (on)
  kAcceptanceCode,   // Mxxxxxxxx: argument the 32-bit SJA1000 code
  kAcceptanceMask,   // mxxxxxxxx: argument the 32-bit SJA1000 mask
  kUartSpeed,        // Un: argument n, one decimal digit
  kAutoPoll,         // Xn: argument 0 or 1
  kPoll,             // P
  kPollAll,          // A
  kUnknown,          // none of the above
};

// Why a line was rejected. Checks run left to right, so the reason names the first bad field.
enum class ParseError : std::uint8_t {
  kNone,
  kEmpty,                 // nothing before the CR
  kTooLong,               // more than kMaxLineLength characters
  kUnknownCommand,        // the first character is no frame type and no command
  kBadArgument,           // a command with a missing, extra, non-hex or out-of-range argument
  kTruncatedIdentifier,   // fewer than 3 (t/r) or 8 (T/R) identifier digits
  kNonHexIdentifier,      // a non-hex character among the identifier digits
  kIdentifierOutOfRange,  // above 0x7FF (t/r) or 0x1FFFFFFF (T/R)
  kMissingDlc,            // a data frame that ends after its identifier (tolerated for RTR: length 0)
  kBadDlc,                // the DLC is not a digit
  kDlcOutOfRange,         // a DLC digit above 8 ('9', or hex 'A'..'F')
  kDataLengthMismatch,    // fewer or more data digits than the DLC says (besides a 4-digit timestamp)
  kNonHexData,            // a non-hex character among the data digits
  kBadTimestamp,          // the 4 trailing digits are not hex, or not below 60000
};

enum class LineKind : std::uint8_t { kFrame, kCommand, kRejected };

struct ParsedLine {
  LineKind kind = LineKind::kRejected;
  ParseError error = ParseError::kNone;  // kNone unless kind is kRejected
  CanFrame frame{};                      // kFrame: a classical, well-formed frame
  bool has_timestamp = false;            // kFrame: the line carried a Z1 timestamp
  std::uint16_t timestamp_ms = 0;
  // kCommand, and kRejected with kBadArgument: the command the line names.
  Command command = Command::kUnknown;
  std::uint32_t argument = 0;  // kCommand: see Command
};

// Parses one line given without its CR. Never reads beyond `length`; `text` may be null when length is 0.
ParsedLine parse_line(const char* text, std::size_t length);

// A short fixed description for diagnostics, e.g. "identifier out of range".
const char* to_string(ParseError error);

// Cuts a byte stream into lines at CR, in a buffer of kMaxLineLength characters. A line that does not fit
// is discarded up to its CR, which then reports kOverlong, so the stream resynchronises on the next line.
class LineAssembler {
 public:
  enum class Result : std::uint8_t {
    kPending,   // the byte was stored (or dropped as part of an overlong line)
    kLine,      // a CR ended a line: data()/size() hold it, without the CR, until the next push
    kOverlong,  // a CR ended a line longer than kMaxLineLength; its characters are gone
  };

  Result push(char byte);
  const char* data() const { return buffer_.data(); }
  std::size_t size() const { return size_; }
  // Forgets the partial line, e.g. after the link was reset.
  void reset();

 private:
  std::array<char, kMaxLineLength> buffer_{};
  std::size_t size_ = 0;
  bool overlong_ = false;
  bool completed_ = false;  // the previous push ended a line: the next one starts afresh
};

}  // namespace mu::hal::slcan
