#pragma once
// Reception monitoring of one input frame (docs/can_interface.md 3 and 7, docs/background.md 4.1 and 8.3):
// the E2E Profile 1 check, the deadline monitoring (timeout after 5 cycles without an accepted frame,
// first-reception timeout 200 ms after start), and the frame-level code that MUE_Rx_* reports.
//
// Only accepted frames refresh the deadline: a stream of frames with a bad CRC or a stale counter times
// out like silence does. After a timeout the sender must prove it is alive again before its data are
// used (AUTOSAR E2E state machine, MinOkStateInit): the first frame only re-synchronises the counter,
// the next one in sequence is accepted. A sender stuck on one frame therefore stays timed out instead of
// being accepted again after every timeout. The content of an accepted frame (SNA, qualifiers, range) is
// judged by the caller, which knows the frame's signals, and reported back with note_content().

#include <cstddef>
#include <cstdint>

#include "can_dbc/e2e_p1.hpp"

namespace mu::fw {

// The codes of MUE_Rx_* (docs/can_interface.md 6.4).
enum class RxCode : std::uint8_t { kOk = 0, kTimeout = 1, kE2eError = 2, kInvalidContent = 3 };

struct RxCounters {
  std::uint32_t accepted = 0;
  std::uint32_t lost = 0;  // frames missing between accepted counters (jumps of 2..3)
  std::uint32_t wrong_crc = 0;
  std::uint32_t repeated = 0;        // stale counter: the last accepted counter again
  std::uint32_t wrong_sequence = 0;  // counter jump above 3
  std::uint32_t invalid_counter = 0;
  std::uint32_t wrong_length = 0;
  std::uint32_t invalid_content = 0;  // accepted frames with a used signal unusable
  std::uint32_t timeouts = 0;         // entries into the timed-out state, first-reception included
};

class RxMonitor {
 public:
  static constexpr std::uint32_t kTimeoutCycles = 5;
  static constexpr std::int64_t kFirstTimeoutUs = 200000;

  RxMonitor(std::uint16_t data_id, std::uint32_t cycle_ms);

  // Deadline monitoring starts here (the ECU's first tick).
  void start(std::int64_t now_us);

  // The E2E check of a received payload. True when the frame is accepted: its content may be used and it
  // refreshes the deadline.
  bool check_frame(const std::uint8_t* payload, std::size_t length, std::int64_t now_us);

  // Whether every signal the ECU uses from the accepted frame is usable.
  void note_content(bool usable);
  // A signal of the accepted frame that passed the content check was found implausible by the
  // estimator's input guard (out of its range, a jump, frozen): the frame's content is reported invalid
  // until the next accepted frame. Counted once per frame.
  void note_implausible();

  // Deadline monitoring; call after every drain of the receive queue.
  void update(std::int64_t now_us);

  RxCode code() const;
  // An accepted frame is held and has not timed out: its signals may be used.
  bool has_data() const { return received_ && !timed_out_; }
  // Never received, and the first-reception window is still open.
  bool waiting_first() const { return !received_ && !timed_out_; }
  // Never received, and the first-reception window has closed.
  bool never_received() const { return !received_ && timed_out_; }

  // The most severe code since the previous call, the current one included: an event shorter than the
  // 100 ms diagnostics cycle (one frame with a bad CRC between good ones) still reaches MUE_Diagnostics.
  RxCode take_reported_code();

  const RxCounters& counters() const { return counters_; }

 private:
  void reject(e2e::P1Status status);
  void latch();

  e2e::P1Receiver receiver_;
  std::int64_t timeout_us_;
  std::int64_t start_us_ = 0;
  std::int64_t last_accepted_us_ = 0;
  RxCounters counters_{};
  bool received_ = false;
  bool timed_out_ = false;
  bool e2e_error_ = false;        // the latest frame was rejected (held until the next accepted frame)
  bool content_ok_ = true;        // of the latest accepted frame
  bool resynchronising_ = false;  // timed out: the next frame only re-synchronises the counter
  RxCode reported_ = RxCode::kOk;
};

// Severity order for the reported code: timeout (no data at all) above invalid content above E2E error.
// Invalid content ranks above an E2E error because a frame with SNA content that passed E2E is the sender's
// own statement about its signals, while a rejection is often the mere echo of another fault: a frame
// injected with the next counter makes the genuine frame that follows it a repeat.
constexpr int severity(RxCode code) {
  switch (code) {
    case RxCode::kTimeout:
      return 3;
    case RxCode::kInvalidContent:
      return 2;
    case RxCode::kE2eError:
      return 1;
    case RxCode::kOk:
      return 0;
  }
  return 0;
}

constexpr RxCode more_severe(RxCode a, RxCode b) { return severity(b) > severity(a) ? b : a; }

}  // namespace mu::fw
