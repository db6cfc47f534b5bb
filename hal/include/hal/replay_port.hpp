#pragma once
// candump-log replay on virtual time: the offline CAN port of the host ECU, and of target runs that read a
// log over semihosting. Pure C++ over ByteSource/ByteSink with fixed buffers (no heap, no stdio), so it
// builds for the target as well.
//
// Time is the log's own: the virtual clock starts at the first record's timestamp, rounded down to the
// tick grid so that ticks fall on whole log milliseconds, and moves only when the main loop calls advance().
// Nothing reads a wall clock, so the same log gives byte-identical output, at whatever speed the CPU allows.
//
//   for (; !port.finished(); port.advance(kTickUs)) { ecu.tick(); }
//
// A step between consecutive log times longer than ReplayOptions::max_gap_us, either way, is a
// discontinuity (a logger restarted, a clock set), which the replay never ticks through: forward, the
// clock jumps by whole ticks to the frame after the gap, so the ECU's timing restarts there (its scheduler
// sees skipped ticks, its inputs time out and come back) and the output keeps the log's time; backward,
// the clock cannot follow, so the rest of the log is shifted to go on from the latest time, as a single
// backwards timestamp is held at the previous one. In strict mode the replay ends there instead. Records
// beyond kMaxTimeUs, where the clock and its tail could overflow, are skipped (strict: the replay ends).

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "hal/byte_stream.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/candump_log.hpp"

namespace mu::hal {

// A clock that only moves when told to.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(std::int64_t start_us = 0) : now_us_(start_us) {}

  std::int64_t now_us() const override { return now_us_; }
  // Negative steps are ignored: the clock is monotonic.
  void advance(std::int64_t step_us) { now_us_ += step_us > 0 ? step_us : 0; }

 private:
  std::int64_t now_us_;
};

// A cycle counter that counts virtual microseconds: work done inside one tick measures zero. Replay uses
// it so that the execution-time fields of the output (MUE_Diagnostics) do not depend on the host's speed,
// which would break byte-identical replays.
class VirtualCycleCounter final : public CycleCounter {
 public:
  explicit VirtualCycleCounter(const Clock& clock) : clock_(clock) {}

  // The low 32 bits of the microsecond count: differences stay correct across the wrap.
  std::uint32_t now() const override { return static_cast<std::uint32_t>(clock_.now_us() & 0xFFFFFFFF); }
  std::uint32_t ticks_per_second() const override { return 1000000U; }

 private:
  const Clock& clock_;
};

// A time discontinuity in the log (see above), in log times; `line` is the record's after it.
struct Discontinuity {
  std::size_t line;
  std::int64_t from_us;  // the previous record's log time
  std::int64_t to_us;    // this record's log time
  bool beyond_clock;     // to_us is past ReplayPort::kMaxTimeUs: the record is not replayed
};

class DiscontinuitySink {
 public:
  virtual void report(const Discontinuity& discontinuity) = 0;

 protected:
  DiscontinuitySink() = default;
  DiscontinuitySink(const DiscontinuitySink&) = default;
  DiscontinuitySink& operator=(const DiscontinuitySink&) = default;
  ~DiscontinuitySink() = default;
};

struct ReplayOptions {
  const char* tx_interface = "can0";  // interface name written on every output line
  std::int64_t tail_us = 1000000;     // the replay ends this long after the last record
  std::int64_t grid_us = 1000;        // the start of virtual time is a multiple of this (the tick period)
  std::int64_t max_gap_us = 5000000;  // longer steps between log times are discontinuities (> 0)
  bool strict = false;                // end the replay at the first malformed line or discontinuity
  DiscontinuitySink* discontinuities = nullptr;  // told of each discontinuity; may be null
};

class ReplayPort final : public CanPort {
 public:
  // Latest log time replayed (about 73,000 years): clock, tail and tick stay far from overflow.
  static constexpr std::int64_t kMaxTimeUs = std::numeric_limits<std::int64_t>::max() / 4;

  // What made strict mode end the replay before the end of its input.
  enum class Stop : std::uint8_t { kNone, kMalformedLine, kDiscontinuity, kBeyondClock };

  struct Counters {
    std::size_t frames_delivered = 0;
    std::size_t error_frames = 0;        // log records with CAN_ERR_FLAG: applied to state(), not delivered
    std::size_t timestamps_clamped = 0;  // backwards log times delivered at the previous time instead
    std::size_t frames_transmitted = 0;
    std::size_t tx_bus_off = 0;       // refused because the log put the bus off
    std::size_t tx_errors = 0;        // not representable, bad interface name, or the output sink failed
    std::size_t discontinuities = 0;  // steps between log times beyond max_gap_us
    std::size_t beyond_clock = 0;     // records past kMaxTimeUs
  };

  // Reads the first record at once: it sets the start of virtual time (0 for a log without records).
  // Malformed input lines are skipped and reported to `diagnostics` (may be null). `input`, `output` and
  // `diagnostics` must outlive the port.
  ReplayPort(ByteSource& input, ByteSink& output, canlog::DiagnosticSink* diagnostics,
             const ReplayOptions& options = ReplayOptions{});

  // Next record whose time has come (timestamp <= now), in log order. The frame carries its log time,
  // held at the previous one if the log went backwards, so reception times never decrease.
  bool receive(RxFrame& out) override;
  // Writes the frame to the output log at the current virtual time.
  TxResult transmit(const CanFrame& frame) override;
  // Error-active until an error frame in the log says otherwise (can_error::next_bus_state).
  BusState state() const override { return state_; }

  const Clock& clock() const { return clock_; }
  // Moves the clock on by `step_us`, and past a forward discontinuity by whole grid steps, so that the
  // phase of the caller's ticks on the grid stays as it was.
  void advance(std::int64_t step_us);

  // True once every record was delivered and the clock passed the last record's time plus the tail.
  bool finished() const;
  bool has_records() const { return has_records_; }
  std::int64_t start_us() const { return start_us_; }
  // Latest record timestamp read so far (the log's latest once input_exhausted()): the end of replay is
  // measured from it, so a backwards timestamp at the end of a log does not cut the tail short.
  std::int64_t latest_record_us() const { return latest_record_us_; }
  bool input_exhausted() const { return input_exhausted_; }
  // The output sink refused a write; everything after it was dropped (and counted as tx_errors).
  bool output_failed() const { return output_failed_; }
  // Not kNone once strict mode ended the replay before the end of its input.
  Stop stop() const { return stop_; }

  const Counters& counters() const { return counters_; }
  const canlog::LogReader& reader() const { return reader_; }

 private:
  void read_ahead();
  bool next_record();
  bool place_on_clock(std::int64_t log_us);
  bool cross_discontinuity(std::int64_t log_us);
  bool refuse_beyond_clock(std::int64_t log_us);
  void report(std::int64_t log_us, bool beyond_clock);
  bool is_due() const { return has_pending_ && pending_.time_us <= clock_.now_us(); }
  void apply_error_frame(const CanFrame& frame);
  std::int64_t reception_time(std::int64_t log_time_us);
  bool set_tx_interface(const char* name);

  canlog::LogReader reader_;
  canlog::LogWriter writer_;
  std::array<char, canlog::kMaxInterfaceLength + 1> tx_interface_{};
  bool tx_interface_valid_ = false;
  std::int64_t tail_us_;
  std::int64_t grid_us_;
  std::int64_t max_gap_us_;
  bool strict_;
  DiscontinuitySink* discontinuities_;
  canlog::LogRecord pending_{};
  bool has_pending_ = false;
  bool has_records_ = false;
  bool input_exhausted_ = false;
  bool output_failed_ = false;
  Stop stop_ = Stop::kNone;
  bool has_log_time_ = false;
  std::int64_t previous_log_us_ = 0;  // the latest placed record's own log time
  std::int64_t offset_us_ = 0;        // virtual time - log time, raised at backward discontinuities
  bool jump_pending_ = false;         // pending_ is the record after a forward discontinuity
  std::int64_t start_us_ = 0;
  std::int64_t latest_record_us_ = 0;
  bool has_delivered_ = false;
  std::int64_t last_delivered_us_ = 0;
  VirtualClock clock_;
  BusState state_ = BusState::kErrorActive;
  Counters counters_{};
};

}  // namespace mu::hal
