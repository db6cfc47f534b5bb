#pragma once
// CAN port over an slcan serial line (docs/background.md sections 6 and 7.2): the ECU plays the slcan adapter
// and the host is the application (slcand, slcanpty's user, or tests/target/slcan_stream.py). Frame lines
// from the host are the frames the ECU receives; the ECU's transmitted frames go back as frame lines.
// Fixed buffers, no heap: it runs on the target over a UART and on the host over any SerialLink.
//
// Adapter behaviour (slcanpty's where the Lawicel description leaves a choice):
//   * The channel starts closed. O opens it, L opens it listen-only (frames from the host are refused, the
//     ECU's frames still go out), C closes it (also when already closed, so that "C, S6, O" always works).
//     O/L on a channel already open in the same mode answer CR; in the other mode BEL (close first).
//   * Every line is answered with CR (done) or BEL (refused), except empty lines, which are ignored as the
//     kernel and slcanpty do (hosts send bare CRs to flush the adapter's line buffer).
//   * A frame line is answered CR and delivered by receive() when the channel is open; BEL and counted when
//     the channel is closed or listen-only, or the line is malformed.
//   * V, v, N, F answer "V1013", "v1014", "N4242", "F00" (slcanpty's values) followed by CR. F reports no
//     flags: there is no controller whose errors it could report.
//   * Sn and sxxyy are stored (bitrate_index(), bit_timing()) and answered CR while closed, BEL while open:
//     a controller cannot change its bit rate on the bus. Zn switches timestamps on transmitted frames.
//   * M/m (acceptance filter) and Un (UART speed) are answered CR and not applied, as in slcanpty. X1 is
//     answered CR (frames are always forwarded), X0, P and A BEL (no polling mode). Unknown lines: BEL.
//   * A line longer than slcan::kMaxLineLength is discarded up to its CR, answered BEL and counted.
//   * An answer that does not fit in the link's write space is dropped and counted, never cut.
//
// The serial link is read only inside receive(), so the main loop must drain the port every tick:
//
//   RxFrame received{};
//   while (port.receive(received)) { handle(received); }
//
// One such drain round (calls up to the one that returns false) consumes at most
// SlcanPortOptions::max_bytes_per_round bytes of the link, so a flood of lines cannot starve the tick; the
// rest waits in the link. Frames are handed out as their lines complete, with no queue in between, so the
// port itself never drops a frame for lack of room.

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/serial_link.hpp"
#include "hal/slcan.hpp"

namespace mu::hal {

struct SlcanPortOptions {
  // Bytes taken from the link per drain round of receive(): 256 is more than a 2 Mbaud UART delivers in a
  // 1 ms tick, and at most 51 frame lines (the shortest, "r123", has 5 bytes with its CR).
  std::size_t max_bytes_per_round = 256;
};

class SlcanPort final : public CanPort {
 public:
  enum class Mode : std::uint8_t { kClosed, kOpen, kListenOnly };

  // No S or s command received yet.
  static constexpr std::uint8_t kNoBitrate = 0xFFU;

  struct Counters {
    std::size_t frames_received = 0;     // frame lines delivered by receive()
    std::size_t rx_dropped_closed = 0;   // valid frame lines while closed or listen-only (answered BEL)
    std::size_t malformed_lines = 0;     // frame lines or commands rejected by the parser (BEL)
    std::size_t overlong_lines = 0;      // longer than slcan::kMaxLineLength, discarded up to the CR (BEL)
    std::size_t commands_accepted = 0;   // answered CR (or with a reply)
    std::size_t commands_refused = 0;    // valid commands refused in this state, or unsupported (BEL)
    std::size_t answers_dropped = 0;     // CR/BEL/reply not written: no write space on the link
    std::size_t frames_transmitted = 0;  // whole lines written by transmit()
    std::size_t tx_overruns = 0;         // not enough write space for the whole line: kOverrun
    std::size_t tx_closed = 0;           // transmit() on a closed channel: kError
    std::size_t tx_unrepresentable = 0;  // FD, error or malformed frames: kError
    std::size_t tx_link_errors = 0;      // the link took fewer bytes than write_space() promised: kError
    std::size_t rounds_at_budget = 0;    // drain rounds that stopped at max_bytes_per_round
  };

  // `link` and `clock` must outlive the port. Reception times are the clock's at the moment the frame's
  // CR is processed; the clock also gives the Z1 timestamps of transmitted lines.
  SlcanPort(SerialLink& link, const Clock& clock, const SlcanPortOptions& options = SlcanPortOptions{});

  // Processes link bytes (answering commands on the way) until a frame line completes, the link has
  // nothing more, or the round's byte budget is spent.
  bool receive(RxFrame& out) override;
  // Writes the frame's line only if it fits whole in the link's write space (kOverrun otherwise). kError
  // on a closed channel (the host is not listening: not a full queue, and not a bus-off either) and for
  // frames slcan cannot carry. Listen-only still transmits: it only keeps the host off the bus.
  TxResult transmit(const CanFrame& frame) override;
  // Error-active while open (also listen-only); kUnknown while closed, when there is no bus to be on.
  BusState state() const override {
    return mode_ == Mode::kClosed ? BusState::kUnknown : BusState::kErrorActive;
  }

  Mode mode() const { return mode_; }
  bool timestamps_enabled() const { return timestamps_; }
  // Index of the last accepted S command (0..8), kNoBitrate if none or if sxxyy came later.
  std::uint8_t bitrate_index() const { return bitrate_index_; }
  // BTR0 << 8 | BTR1 of the last accepted s command, 0 if none.
  std::uint16_t bit_timing() const { return bit_timing_; }
  const Counters& counters() const { return counters_; }

 private:
  // Returns true when `out` received a frame.
  bool handle_byte(char byte, RxFrame& out);
  bool handle_line(RxFrame& out);
  bool accept_frame(const CanFrame& frame, RxFrame& out);
  void reject_line(const slcan::ParsedLine& line);
  void execute(const slcan::ParsedLine& line);
  bool open(Mode mode);
  bool configure_bitrate(const slcan::ParsedLine& line);
  void answer(bool ok);
  void reply(const char* text, std::size_t length);
  void end_round();

  // Bytes read from the link but not processed yet: the budget may stop a round in the middle of a read.
  static constexpr std::size_t kReadChunk = 64;

  SerialLink& link_;
  const Clock& clock_;
  std::size_t max_bytes_per_round_;
  std::size_t round_budget_;
  std::array<std::uint8_t, kReadChunk> chunk_{};
  std::size_t chunk_size_ = 0;
  std::size_t chunk_position_ = 0;
  slcan::LineAssembler assembler_;
  Mode mode_ = Mode::kClosed;
  bool timestamps_ = false;
  std::uint8_t bitrate_index_ = kNoBitrate;
  std::uint16_t bit_timing_ = 0;
  Counters counters_{};
};

}  // namespace mu::hal
