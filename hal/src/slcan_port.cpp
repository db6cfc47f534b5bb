#include "hal/slcan_port.hpp"

namespace mu::hal {
namespace {

// Replies of slcanpty (docs/background.md section 6), so host tools see a familiar adapter.
constexpr char kVersionReply[] = "V1013\r";
constexpr char kDetailedVersionReply[] = "v1014\r";
constexpr char kSerialNumberReply[] = "N4242\r";
constexpr char kStatusFlagsReply[] = "F00\r";

template <std::size_t N>
constexpr std::size_t text_length(const char (&)[N]) {
  return N - 1U;  // without the NUL
}

}  // namespace

SlcanPort::SlcanPort(SerialLink& link, const Clock& clock, const SlcanPortOptions& options)
    // A zero budget would never read the link: one byte per round is the least that makes progress.
    : link_(link),
      clock_(clock),
      max_bytes_per_round_(options.max_bytes_per_round > 0U ? options.max_bytes_per_round : 1U),
      round_budget_(max_bytes_per_round_) {}

bool SlcanPort::receive(RxFrame& out) {
  while (round_budget_ > 0U) {
    if (chunk_position_ == chunk_size_) {
      chunk_position_ = 0;
      chunk_size_ = link_.read(chunk_.data(), chunk_.size());
      if (chunk_size_ == 0U) {
        break;
      }
    }
    const auto byte = static_cast<char>(chunk_[chunk_position_++]);
    --round_budget_;
    if (handle_byte(byte, out)) {
      return true;
    }
  }
  end_round();
  return false;
}

void SlcanPort::end_round() {
  if (round_budget_ == 0U) {
    ++counters_.rounds_at_budget;
  }
  round_budget_ = max_bytes_per_round_;
}

bool SlcanPort::handle_byte(char byte, RxFrame& out) {
  switch (assembler_.push(byte)) {
    case slcan::LineAssembler::Result::kPending:
      return false;
    case slcan::LineAssembler::Result::kOverlong:
      ++counters_.overlong_lines;
      answer(false);
      return false;
    case slcan::LineAssembler::Result::kLine:
      return handle_line(out);
  }
  return false;
}

bool SlcanPort::handle_line(RxFrame& out) {
  if (assembler_.size() == 0U) {
    return false;  // a bare CR: hosts send them to flush the line buffer, and expect no answer
  }
  const slcan::ParsedLine line = slcan::parse_line(assembler_.data(), assembler_.size());
  switch (line.kind) {
    case slcan::LineKind::kFrame:
      return accept_frame(line.frame, out);
    case slcan::LineKind::kCommand:
      execute(line);
      return false;
    case slcan::LineKind::kRejected:
      reject_line(line);
      return false;
  }
  return false;
}

bool SlcanPort::accept_frame(const CanFrame& frame, RxFrame& out) {
  // Listen-only keeps the host off the bus: its frames are refused like on a closed channel.
  if (mode_ != Mode::kOpen) {
    ++counters_.rx_dropped_closed;
    answer(false);
    return false;
  }
  out.frame = frame;
  out.timestamp_us = clock_.now_us();
  ++counters_.frames_received;
  answer(true);
  return true;
}

void SlcanPort::reject_line(const slcan::ParsedLine& line) {
  if (line.error == slcan::ParseError::kUnknownCommand) {
    ++counters_.commands_refused;
  } else {
    ++counters_.malformed_lines;
  }
  answer(false);
}

void SlcanPort::execute(const slcan::ParsedLine& line) {
  bool ok = true;
  switch (line.command) {
    case slcan::Command::kOpen:
      ok = open(Mode::kOpen);
      break;
    case slcan::Command::kListenOnly:
      ok = open(Mode::kListenOnly);
      break;
    case slcan::Command::kClose:
      mode_ = Mode::kClosed;
      break;
    case slcan::Command::kBitrate:
    case slcan::Command::kBitTiming:
      ok = configure_bitrate(line);
      break;
    case slcan::Command::kTimestamps:
      timestamps_ = line.argument == 1U;
      break;
    case slcan::Command::kVersion:
      ++counters_.commands_accepted;
      reply(kVersionReply, text_length(kVersionReply));
      return;
    case slcan::Command::kDetailedVersion:
      ++counters_.commands_accepted;
      reply(kDetailedVersionReply, text_length(kDetailedVersionReply));
      return;
    case slcan::Command::kSerialNumber:
      ++counters_.commands_accepted;
      reply(kSerialNumberReply, text_length(kSerialNumberReply));
      return;
    case slcan::Command::kStatusFlags:
      ++counters_.commands_accepted;
      reply(kStatusFlagsReply, text_length(kStatusFlagsReply));
      return;
    case slcan::Command::kAcceptanceCode:
    case slcan::Command::kAcceptanceMask:
    case slcan::Command::kUartSpeed:
      break;  // acknowledged, not applied (slcanpty does the same)
    case slcan::Command::kAutoPoll:
      ok = line.argument == 1U;  // frames are always forwarded: auto-poll cannot be switched off
      break;
    case slcan::Command::kPoll:
    case slcan::Command::kPollAll:
    case slcan::Command::kUnknown:
      ok = false;
      break;
  }
  if (ok) {
    ++counters_.commands_accepted;
  } else {
    ++counters_.commands_refused;
  }
  answer(ok);
}

bool SlcanPort::open(Mode mode) {
  if (mode_ != Mode::kClosed) {
    return mode_ == mode;  // already open as asked: harmless; in the other mode: close first
  }
  mode_ = mode;
  return true;
}

bool SlcanPort::configure_bitrate(const slcan::ParsedLine& line) {
  if (mode_ != Mode::kClosed) {
    return false;
  }
  if (line.command == slcan::Command::kBitrate) {
    bitrate_index_ = static_cast<std::uint8_t>(line.argument);
  } else {
    bitrate_index_ = kNoBitrate;
    bit_timing_ = static_cast<std::uint16_t>(line.argument);
  }
  return true;
}

void SlcanPort::answer(bool ok) {
  const char code = ok ? slcan::kOk : slcan::kBell;
  reply(&code, 1);
}

// Replies are written whole or not at all: half a reply would desynchronise the host's parser.
void SlcanPort::reply(const char* text, std::size_t length) {
  if (link_.write_space() < length) {
    ++counters_.answers_dropped;
    return;
  }
  // char and std::uint8_t are both byte types: the cast only changes the view of the same bytes.
  if (link_.write(reinterpret_cast<const std::uint8_t*>(text), length) != length) {
    ++counters_.answers_dropped;
  }
}

TxResult SlcanPort::transmit(const CanFrame& frame) {
  if (mode_ == Mode::kClosed) {
    ++counters_.tx_closed;
    return TxResult::kError;
  }
  slcan::LineBuffer line{};
  const std::size_t length = timestamps_
                                 ? slcan::format_frame(frame, slcan::timestamp_ms(clock_.now_us()), line)
                                 : slcan::format_frame(frame, line);
  if (length == 0U) {
    ++counters_.tx_unrepresentable;
    return TxResult::kError;
  }
  if (link_.write_space() < length) {
    ++counters_.tx_overruns;
    return TxResult::kOverrun;
  }
  // char and std::uint8_t are both byte types: the cast only changes the view of the same bytes.
  if (link_.write(reinterpret_cast<const std::uint8_t*>(line.data()), length) != length) {
    ++counters_.tx_link_errors;
    return TxResult::kError;
  }
  ++counters_.frames_transmitted;
  return TxResult::kOk;
}

}  // namespace mu::hal
