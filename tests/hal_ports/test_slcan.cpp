// slcan codec: the example lines of docs/background.md section 6 (and 7.2) in both directions, every
// rejection reason, commands, timestamps, the line assembler, and two properties: format-then-parse gives
// back any classical frame, and no line, however mangled, parses into a frame slcan cannot carry or into a
// frame that is not what the line says.

#include <gtest/gtest.h>

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "hal/slcan.hpp"
#include "hal_test_support.hpp"

namespace mu::hal {
namespace {

using test::make_frame;

std::string format(const CanFrame& frame) {
  slcan::LineBuffer buffer{};
  const std::size_t length = slcan::format_frame(frame, buffer);
  return std::string(buffer.data(), length);
}

std::string format(const CanFrame& frame, std::uint16_t timestamp_ms) {
  slcan::LineBuffer buffer{};
  const std::size_t length = slcan::format_frame(frame, timestamp_ms, buffer);
  return std::string(buffer.data(), length);
}

slcan::ParsedLine parse(const std::string& line) { return slcan::parse_line(line.data(), line.size()); }

CanFrame rtr(std::uint32_t id, std::uint8_t length, std::uint8_t flags = 0) {
  CanFrame frame = make_frame(id, {}, static_cast<std::uint8_t>(flags | CanFrame::kRtr));
  frame.len = length;
  return frame;
}

// --- Example lines --------------------------------------------------------------------------------------

TEST(hal, SlcanFormatsTheDocumentedExampleLines) {
  EXPECT_EQ(format(make_frame(0x456, {0x11, 0x22, 0x33})), "t4563112233\r");
  EXPECT_EQ(format(make_frame(0x12ABCDEF, {0xAA, 0x55}, CanFrame::kExtended)), "T12ABCDEF2AA55\r");
  EXPECT_EQ(format(rtr(0x123, 0)), "r1230\r");
  EXPECT_EQ(format(make_frame(0x1F0, {0xC0, 0x06, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00})),
            "t1F08C006E00000000000\r");  // docs/background.md 7.2
}

TEST(hal, SlcanParsesTheDocumentedExampleLines) {
  const slcan::ParsedLine standard = parse("t4563112233");
  ASSERT_EQ(standard.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(standard.frame, make_frame(0x456, {0x11, 0x22, 0x33}));
  EXPECT_FALSE(standard.has_timestamp);

  const slcan::ParsedLine extended = parse("T12ABCDEF2AA55");
  ASSERT_EQ(extended.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(extended.frame, make_frame(0x12ABCDEF, {0xAA, 0x55}, CanFrame::kExtended));

  const slcan::ParsedLine remote = parse("r1230");
  ASSERT_EQ(remote.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(remote.frame, rtr(0x123, 0));
}

// SLC_MTU is defined by this line: extended id, 8 data bytes, timestamp 0xEA5F = 59999, the largest.
TEST(hal, SlcanLongestLineIsTheMtuLineAndRoundTrips) {
  const std::string longest = "T1111222281122334455667788EA5F";
  EXPECT_EQ(longest.size(), slcan::kMaxLineLength);
  EXPECT_EQ(longest.size() + 3U, slcan::kMtu);  // + CR + NUL + 1, as the kernel's sizeof(...) + 1

  const slcan::ParsedLine line = parse(longest);
  ASSERT_EQ(line.kind, slcan::LineKind::kFrame) << slcan::to_string(line.error);
  const CanFrame expected =
      make_frame(0x11112222, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}, CanFrame::kExtended);
  EXPECT_EQ(line.frame, expected);
  EXPECT_TRUE(line.has_timestamp);
  EXPECT_EQ(line.timestamp_ms, 59999U);
  EXPECT_EQ(format(expected, 59999), longest + "\r");
}

TEST(hal, SlcanAcceptsLowerCaseHexAndWritesUpperCase) {
  const slcan::ParsedLine line = parse("T12abcdef2aA55");
  ASSERT_EQ(line.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(line.frame, make_frame(0x12ABCDEF, {0xAA, 0x55}, CanFrame::kExtended));
  EXPECT_EQ(format(line.frame), "T12ABCDEF2AA55\r");

  const slcan::ParsedLine timestamped = parse("t7ff1bcea5f");
  ASSERT_EQ(timestamped.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(timestamped.frame, make_frame(0x7FF, {0xBC}));
  EXPECT_EQ(timestamped.timestamp_ms, 0xEA5FU);
}

TEST(hal, SlcanRemoteFramesWithAndWithoutDlc) {
  EXPECT_EQ(format(rtr(0x123, 5)), "r1235\r");
  EXPECT_EQ(format(rtr(0x1ABCDEF0, 8, CanFrame::kExtended)), "R1ABCDEF08\r");

  EXPECT_EQ(parse("r1235").frame, rtr(0x123, 5));
  EXPECT_EQ(parse("R1ABCDEF08").frame, rtr(0x1ABCDEF0, 8, CanFrame::kExtended));
  // The tolerated protocol violation: no DLC means length 0.
  const slcan::ParsedLine short_rtr = parse("r123");
  ASSERT_EQ(short_rtr.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(short_rtr.frame, rtr(0x123, 0));
  const slcan::ParsedLine short_ext_rtr = parse("R12345678");
  ASSERT_EQ(short_ext_rtr.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(short_ext_rtr.frame, rtr(0x12345678, 0, CanFrame::kExtended));
  // A timestamp after the DLC.
  const slcan::ParsedLine stamped = parse("r12340010");
  ASSERT_EQ(stamped.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(stamped.frame, rtr(0x123, 4));
  EXPECT_EQ(stamped.timestamp_ms, 0x10U);
}

TEST(hal, SlcanIdentifierAndLengthLimitsAreInclusive) {
  EXPECT_EQ(parse("t7FF0").frame, make_frame(0x7FF, {}));
  EXPECT_EQ(parse("t0000").frame, make_frame(0x000, {}));
  EXPECT_EQ(parse("T1FFFFFFF0").frame, make_frame(0x1FFFFFFF, {}, CanFrame::kExtended));
  EXPECT_EQ(format(make_frame(0x7FF, {})), "t7FF0\r");
  EXPECT_EQ(format(make_frame(0x1FFFFFFF, {}, CanFrame::kExtended)), "T1FFFFFFF0\r");
  EXPECT_EQ(format(make_frame(0x0, {}, CanFrame::kExtended)), "T000000000\r");
  EXPECT_EQ(format(make_frame(0x001, {0x0F})), "t00110F\r");
}

// --- Formatting refusals and timestamps -----------------------------------------------------------------

TEST(hal, SlcanRefusesToFormatFramesItCannotCarry) {
  CanFrame fd = make_frame(0x123, {1, 2, 3}, CanFrame::kFd);
  CanFrame fd_brs = make_frame(0x123, {1}, CanFrame::kFd | CanFrame::kBrs);
  CanFrame error = make_frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}, CanFrame::kError);
  CanFrame too_long = make_frame(0x123, {1, 2, 3, 4, 5, 6, 7, 8});
  too_long.len = 9;
  CanFrame rtr_too_long = rtr(0x123, 9);
  CanFrame wide_standard = make_frame(0x800, {});
  CanFrame wide_extended = make_frame(0x20000000, {}, CanFrame::kExtended);
  CanFrame unknown_flag = make_frame(0x123, {}, 0x80);
  for (const CanFrame& frame :
       {fd, fd_brs, error, too_long, rtr_too_long, wide_standard, wide_extended, unknown_flag}) {
    slcan::LineBuffer buffer{};
    EXPECT_FALSE(slcan::is_representable(frame)) << frame.id;
    EXPECT_EQ(slcan::format_frame(frame, buffer), 0U) << frame.id;
    EXPECT_EQ(slcan::format_frame(frame, 1234, buffer), 0U) << frame.id;
  }
}

TEST(hal, SlcanTimestampsAreMillisecondsWithinTheMinute) {
  EXPECT_EQ(slcan::timestamp_ms(0), 0U);
  EXPECT_EQ(slcan::timestamp_ms(999), 0U);
  EXPECT_EQ(slcan::timestamp_ms(1000), 1U);
  EXPECT_EQ(slcan::timestamp_ms(59999999), 59999U);
  EXPECT_EQ(slcan::timestamp_ms(60000000), 0U);
  // slcanpty: (sec % 60) * 1000 + usec / 1000 = (1700000000 % 60 = 20) * 1000 + 123.
  EXPECT_EQ(slcan::timestamp_ms(1700000000123456), 20123U);
  EXPECT_EQ(slcan::timestamp_ms(-1), 59999U);
  EXPECT_EQ(slcan::timestamp_ms(-1000), 59999U);
  EXPECT_EQ(slcan::timestamp_ms(-1001), 59998U);

  EXPECT_EQ(format(make_frame(0x456, {0x11}), 20123),
            "t456111"
            "4E9B\r");
  EXPECT_EQ(format(make_frame(0x456, {}), 60001),
            "t4560"
            "0001\r");  // taken modulo 60000
  EXPECT_EQ(format(rtr(0x456, 2), 0),
            "r4562"
            "0000\r");
}

// --- Rejections -----------------------------------------------------------------------------------------

struct Rejection {
  const char* line;
  slcan::ParseError error;
};

TEST(hal, SlcanRejectsEachMalformedLineWithItsReason) {
  using E = slcan::ParseError;
  const std::vector<Rejection> cases{
      {"", E::kEmpty},
      {"T1111222281122334455667788EA5F0", E::kTooLong},
      {"t1111111111111111111111111111111111", E::kTooLong},
      {"Q", E::kUnknownCommand},
      {"e1a", E::kUnknownCommand},  // kernel error-frame extension: adapter-to-host only
      {"\a", E::kUnknownCommand},
      {"t", E::kTruncatedIdentifier},
      {"t12", E::kTruncatedIdentifier},
      {"T1234567", E::kTruncatedIdentifier},
      {"r12", E::kTruncatedIdentifier},
      {"t12G0", E::kNonHexIdentifier},
      {"t-120", E::kNonHexIdentifier},
      {"T1234567G0", E::kNonHexIdentifier},
      {"T 12345670", E::kNonHexIdentifier},
      {"t8000", E::kIdentifierOutOfRange},
      {"tFFF0", E::kIdentifierOutOfRange},
      {"T200000000", E::kIdentifierOutOfRange},
      {"RFFFFFFFF", E::kIdentifierOutOfRange},
      {"t123", E::kMissingDlc},
      {"T12345678", E::kMissingDlc},
      {"t123x", E::kBadDlc},
      {"t123-", E::kBadDlc},
      {"r123 ", E::kBadDlc},
      {"t1239112233445566778899", E::kDlcOutOfRange},
      {"t123A", E::kDlcOutOfRange},
      {"tFFFF", E::kIdentifierOutOfRange},
      {"T12345678F", E::kDlcOutOfRange},
      {"r1239", E::kDlcOutOfRange},
      {"t1232112", E::kDataLengthMismatch},       // odd number of digits, too few
      {"t12321", E::kDataLengthMismatch},         // too few
      {"t123211223", E::kDataLengthMismatch},     // 2 digits beyond the DLC
      {"t12311122", E::kDataLengthMismatch},      // 3 digits beyond the DLC
      {"t123111223344", E::kDataLengthMismatch},  // 5 digits beyond the DLC
      {"r123211", E::kDataLengthMismatch},        // RTR frames carry no data
      {"t1232G122", E::kNonHexData},
      {"t12321G22", E::kNonHexData},
      {"T123456781 1", E::kNonHexData},
      {"t1230GGGG", E::kBadTimestamp},
      {"t1230EA60", E::kBadTimestamp},  // 60000 ms is not within the minute
      {"t1230FFFF", E::kBadTimestamp},
      {"r1230EA6z", E::kBadTimestamp},
      {"S9", E::kBadArgument},
      {"S", E::kBadArgument},
      {"S66", E::kBadArgument},
      {"Sx", E::kBadArgument},
      {"Ox", E::kBadArgument},
      {"CC", E::kBadArgument},
      {"V1", E::kBadArgument},
      {"Z2", E::kBadArgument},
      {"Z", E::kBadArgument},
      {"X2", E::kBadArgument},
      {"U", E::kBadArgument},
      {"s12", E::kBadArgument},
      {"s12G4", E::kBadArgument},
      {"sb256256", E::kBadArgument},  // kernel state-frame extension: adapter-to-host only
      {"M1234567", E::kBadArgument},
      {"m123456789", E::kBadArgument},
      {"M1234567x", E::kBadArgument},
  };
  for (const Rejection& c : cases) {
    const std::string text = c.line;
    const slcan::ParsedLine line = parse(text);
    EXPECT_EQ(line.kind, slcan::LineKind::kRejected) << '"' << text << '"';
    EXPECT_EQ(line.error, c.error) << '"' << text << "\": " << slcan::to_string(line.error);
  }
}

TEST(hal, SlcanEveryParseErrorHasADescription) {
  for (int error = 0; error <= static_cast<int>(slcan::ParseError::kBadTimestamp); ++error) {
    const std::string text = slcan::to_string(static_cast<slcan::ParseError>(error));
    EXPECT_FALSE(text.empty());
    EXPECT_NE(text, "unknown error");
  }
}

TEST(hal, SlcanRejectedCommandsStillNameTheCommand) {
  EXPECT_EQ(parse("S9").command, slcan::Command::kBitrate);
  EXPECT_EQ(parse("Z2").command, slcan::Command::kTimestamps);
  EXPECT_EQ(parse("Ox").command, slcan::Command::kOpen);
  EXPECT_EQ(parse("Q").command, slcan::Command::kUnknown);
}

TEST(hal, SlcanNeverReadsBeyondTheGivenLength) {
  // The frame is complete at 5 characters; what follows in memory is not part of the line.
  const std::string text = "t1230GARBAGE";
  const slcan::ParsedLine line = slcan::parse_line(text.data(), 5);
  ASSERT_EQ(line.kind, slcan::LineKind::kFrame);
  EXPECT_EQ(line.frame, make_frame(0x123, {}));
  EXPECT_EQ(slcan::parse_line(nullptr, 0).error, slcan::ParseError::kEmpty);
}

// --- Commands -------------------------------------------------------------------------------------------

struct CommandCase {
  const char* line;
  slcan::Command command;
  std::uint32_t argument;
};

TEST(hal, SlcanParsesEveryCommandOfTheTable) {
  using C = slcan::Command;
  const std::vector<CommandCase> cases{
      {"O", C::kOpen, 0},
      {"L", C::kListenOnly, 0},
      {"C", C::kClose, 0},
      {"S0", C::kBitrate, 0},
      {"S6", C::kBitrate, 6},
      {"S8", C::kBitrate, 8},
      {"s031C", C::kBitTiming, 0x031C},
      {"s031c", C::kBitTiming, 0x031C},
      {"V", C::kVersion, 0},
      {"v", C::kDetailedVersion, 0},
      {"N", C::kSerialNumber, 0},
      {"F", C::kStatusFlags, 0},
      {"Z0", C::kTimestamps, 0},
      {"Z1", C::kTimestamps, 1},
      {"M00000000", C::kAcceptanceCode, 0},
      {"MFFFFFFFF", C::kAcceptanceCode, 0xFFFFFFFF},
      {"m1234abcd", C::kAcceptanceMask, 0x1234ABCD},
      {"U1", C::kUartSpeed, 1},
      {"X0", C::kAutoPoll, 0},
      {"X1", C::kAutoPoll, 1},
      {"P", C::kPoll, 0},
      {"A", C::kPollAll, 0},
  };
  for (const CommandCase& c : cases) {
    const std::string text = c.line;
    const slcan::ParsedLine line = parse(text);
    ASSERT_EQ(line.kind, slcan::LineKind::kCommand) << text << ": " << slcan::to_string(line.error);
    EXPECT_EQ(line.command, c.command) << text;
    EXPECT_EQ(line.argument, c.argument) << text;
  }
}

// --- Line assembler -------------------------------------------------------------------------------------

std::vector<std::string> assemble(slcan::LineAssembler& assembler, const std::string& bytes,
                                  std::size_t* overlong = nullptr) {
  std::vector<std::string> lines;
  for (const char byte : bytes) {
    switch (assembler.push(byte)) {
      case slcan::LineAssembler::Result::kLine:
        lines.emplace_back(assembler.data(), assembler.size());
        break;
      case slcan::LineAssembler::Result::kOverlong:
        if (overlong != nullptr) {
          ++*overlong;
        }
        lines.emplace_back("<overlong>");
        break;
      case slcan::LineAssembler::Result::kPending:
        break;
    }
  }
  return lines;
}

TEST(hal, SlcanAssemblerCutsLinesAtCarriageReturns) {
  slcan::LineAssembler assembler;
  EXPECT_EQ(assemble(assembler, "O\rt1230\r\rV"), (std::vector<std::string>{"O", "t1230", ""}));
  EXPECT_EQ(assemble(assembler, "\r"), (std::vector<std::string>{"V"}));
}

TEST(hal, SlcanAssemblerDiscardsOverlongLinesAndResynchronises) {
  slcan::LineAssembler assembler;
  const std::string longest = "T1111222281122334455667788EA5F";
  std::size_t overlong = 0;
  const auto lines =
      assemble(assembler, longest + "\r" + longest + "0\r" + std::string(500, 'x') + "\rC\r", &overlong);
  EXPECT_EQ(lines, (std::vector<std::string>{longest, "<overlong>", "<overlong>", "C"}));
  EXPECT_EQ(overlong, 2U);
}

TEST(hal, SlcanAssemblerResetForgetsThePartialLine) {
  slcan::LineAssembler assembler;
  EXPECT_TRUE(assemble(assembler, "t12").empty());
  assembler.reset();
  EXPECT_EQ(assemble(assembler, "O\r"), (std::vector<std::string>{"O"}));
  EXPECT_TRUE(assemble(assembler, std::string(40, 'x')).empty());
  assembler.reset();
  EXPECT_EQ(assemble(assembler, "C\r"), (std::vector<std::string>{"C"}));
}

// --- Properties -----------------------------------------------------------------------------------------

CanFrame random_classical_frame(std::mt19937& rng) {
  CanFrame frame{};
  const bool extended = (rng() & 1U) != 0U;
  const bool remote = rng() % 8U == 0U;
  frame.flags =
      static_cast<std::uint8_t>((extended ? CanFrame::kExtended : 0U) | (remote ? CanFrame::kRtr : 0U));
  frame.id = static_cast<std::uint32_t>(
      rng() % ((extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId) + 1U));
  frame.len = static_cast<std::uint8_t>(rng() % 9U);
  for (std::size_t i = 0; i < frame.payload_size(); ++i) {
    frame.data[i] = static_cast<std::uint8_t>(rng());
  }
  return frame;
}

// Lower-cases every hex digit: the frame-type letter stays, since it carries the identifier width.
std::string lower_digits(const std::string& line) {
  std::string lowered = line;
  for (std::size_t i = 1; i < lowered.size(); ++i) {
    lowered[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(lowered[i])));
  }
  return lowered;
}

TEST(hal, SlcanPropertyFormatThenParseGivesTheSameFrame) {
  std::mt19937 rng(20240601U);
  constexpr int kFrames = 100000;
  for (int i = 0; i < kFrames; ++i) {
    const CanFrame frame = random_classical_frame(rng);
    const bool stamped = (i & 1) != 0;
    const auto stamp = static_cast<std::uint16_t>(rng() % slcan::kTimestampModulusMs);
    slcan::LineBuffer buffer{};
    const std::size_t length =
        stamped ? slcan::format_frame(frame, stamp, buffer) : slcan::format_frame(frame, buffer);
    ASSERT_GT(length, 0U) << i;
    ASSERT_LE(length, slcan::kMaxLineLength + 1U) << i;
    ASSERT_EQ(buffer[length - 1U], '\r') << i;
    const std::string line(buffer.data(), length - 1U);

    for (const std::string& text : {line, lower_digits(line)}) {
      const slcan::ParsedLine parsed = parse(text);
      ASSERT_EQ(parsed.kind, slcan::LineKind::kFrame) << text << ": " << slcan::to_string(parsed.error);
      ASSERT_EQ(parsed.frame, frame) << text;
      ASSERT_EQ(parsed.has_timestamp, stamped) << text;
      if (stamped) {
        ASSERT_EQ(parsed.timestamp_ms, stamp) << text;
      }
    }
  }
}

// A mangled copy of a valid line: characters replaced, inserted, removed, or the line cut short.
std::string mangle(std::string line, std::mt19937& rng) {
  static const std::string kAlphabet = "0123456789ABCDEFabcdefgGxX tTrRSOCVZ\a\n\x7F\xFF";
  const int edits = 1 + static_cast<int>(rng() % 3U);
  for (int e = 0; e < edits; ++e) {
    const std::size_t position = line.empty() ? 0U : rng() % (line.size() + 1U);
    const char c = kAlphabet[rng() % kAlphabet.size()];
    switch (rng() % 4U) {
      case 0:
        if (position < line.size()) {
          line[position] = c;
        }
        break;
      case 1:
        line.insert(position, 1, c);
        break;
      case 2:
        if (position < line.size()) {
          line.erase(position, 1);
        }
        break;
      default:
        line.resize(position);
        break;
    }
  }
  return line;
}

std::string random_bytes(std::mt19937& rng) {
  std::string line(rng() % (slcan::kMtu + 4U), '\0');
  for (char& c : line) {
    c = static_cast<char>(rng());
  }
  if (!line.empty() && rng() % 2U == 0U) {
    line[0] = "tTrR"[rng() % 4U];
  }
  return line;
}

// What an accepted line must have said: its canonical form is the line itself, but for the case of its
// digits and the tolerated missing DLC of an RTR frame.
std::string canonical(const std::string& line, const slcan::ParsedLine& parsed) {
  const std::size_t id_digits = parsed.frame.is_extended() ? 8U : 3U;
  std::string expected = line.substr(0, 1);
  for (std::size_t i = 1; i < line.size(); ++i) {
    expected += static_cast<char>(std::toupper(static_cast<unsigned char>(line[i])));
  }
  if (parsed.frame.is_rtr() && line.size() == 1U + id_digits) {
    expected += '0';
  }
  return expected + "\r";
}

TEST(hal, SlcanPropertyGarbageNeverCrashesAndNeverYieldsAnInvalidFrame) {
  std::mt19937 rng(77U);
  constexpr int kLines = 200000;
  int frames = 0;
  int rejected = 0;
  for (int i = 0; i < kLines; ++i) {
    std::string line;
    if (i % 4 == 0) {
      line = random_bytes(rng);
    } else {
      const std::string valid =
          format(random_classical_frame(rng), static_cast<std::uint16_t>(rng() % 60000U));
      line = mangle(valid.substr(0, rng() % 2U == 0U ? valid.size() - 1U : valid.size() - 5U), rng);
    }
    const slcan::ParsedLine parsed = parse(line);
    switch (parsed.kind) {
      case slcan::LineKind::kFrame: {
        ++frames;
        ASSERT_EQ(parsed.error, slcan::ParseError::kNone);
        ASSERT_TRUE(slcan::is_representable(parsed.frame)) << line;
        ASSERT_TRUE(is_well_formed(parsed.frame)) << line;
        const std::string reformatted =
            parsed.has_timestamp ? format(parsed.frame, parsed.timestamp_ms) : format(parsed.frame);
        ASSERT_EQ(reformatted, canonical(line, parsed)) << line;
        break;
      }
      case slcan::LineKind::kCommand:
        ASSERT_EQ(parsed.error, slcan::ParseError::kNone);
        ASSERT_NE(parsed.command, slcan::Command::kUnknown) << line;
        break;
      case slcan::LineKind::kRejected:
        ++rejected;
        ASSERT_NE(parsed.error, slcan::ParseError::kNone) << line;
        break;
    }
  }
  // The generator must exercise both outcomes, or the property says little.
  EXPECT_GT(frames, kLines / 20);
  EXPECT_GT(rejected, kLines / 2);
}

}  // namespace
}  // namespace mu::hal
