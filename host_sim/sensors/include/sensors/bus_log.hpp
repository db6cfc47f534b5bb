#pragma once
// The simulated bus as a logger sees it: frames of all senders in timestamp order, written in candump -L
// format, plus the fault CSV that lists every injected fault.

#include <cstddef>
#include <cstdint>
#include <queue>
#include <vector>

#include "hal/byte_stream.hpp"
#include "hal/can_frame.hpp"
#include "hal/candump_log.hpp"
#include "sensors/fault_plan.hpp"

namespace mu::sim {

inline constexpr const char* kBusInterface = "can0";

// One row per injected fault: "time_s,frame_id,kind,detail", time with 6 decimals (the log's resolution),
// frame id as 0x%03X. detail: bad_crc the XOR mask applied to the CRC, jumping_counter the counter delta,
// timestamp_jitter the extra delay in us, backwards_timestamp how far (us) the line is before the previous
// one; 0 otherwise. Dropped frames are listed at the time they would have had.
class FaultCsvWriter {
 public:
  explicit FaultCsvWriter(hal::ByteSink& sink) : sink_(sink) {}

  bool write_header();
  bool write(std::int64_t time_us, std::uint32_t frame_id, FaultKind kind, std::int64_t detail);

 private:
  hal::ByteSink& sink_;
};

class BusLog {
 public:
  BusLog(hal::ByteSink& log, hal::ByteSink& fault_csv, std::vector<FaultInjector::Backwards> backwards);

  // A frame stamped `time_us` with the faults injected into it; a dropped frame only reaches the fault CSV.
  void submit(std::int64_t time_us, const hal::CanFrame& frame, const FrameFaults& faults);
  void submit_flood(const FloodFrame& flood);
  // Writes every submitted frame stamped before `time_us`; nothing submitted later may be stamped earlier.
  void flush_before(std::int64_t time_us);
  void flush_all();

  // A sink failed; everything after the failure is lost.
  bool failed() const { return failed_; }
  std::size_t frames_logged() const { return frames_logged_; }

 private:
  struct Pending {
    std::int64_t time_us;
    std::uint64_t sequence;  // submission order breaks ties, so equal stamps stay in a deterministic order
    hal::CanFrame frame;
    FrameFaults faults;
  };
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      return a.time_us != b.time_us ? a.time_us > b.time_us : a.sequence > b.sequence;
    }
  };

  void emit(Pending entry);
  std::int64_t logged_time(Pending& entry);
  void log_frame(std::int64_t time_us, const hal::CanFrame& frame);
  void note_faults(std::int64_t time_us, const Pending& entry);

  canlog::LogWriter log_;
  FaultCsvWriter fault_csv_;
  std::vector<FaultInjector::Backwards> backwards_;
  std::size_t next_backwards_ = 0;
  std::priority_queue<Pending, std::vector<Pending>, Later> pending_;
  std::uint64_t next_sequence_ = 0;
  std::int64_t last_logged_us_ = 0;
  std::size_t frames_logged_ = 0;
  bool failed_ = false;
};

}  // namespace mu::sim
