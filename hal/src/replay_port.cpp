#include "hal/replay_port.hpp"

#include <algorithm>
#include <cstring>

#include "hal/can_error_frame.hpp"

namespace mu::hal {

ReplayPort::ReplayPort(ByteSource& input, ByteSink& output, canlog::DiagnosticSink* diagnostics,
                       const ReplayOptions& options)
    : reader_(input,
              options.strict ? canlog::Strictness::kStopAtMalformed : canlog::Strictness::kSkipMalformed,
              diagnostics),
      writer_(output),
      tail_us_(options.tail_us > 0 ? std::min(options.tail_us, kMaxTimeUs) : 0),
      grid_us_(options.grid_us > 0 ? options.grid_us : 1),
      max_gap_us_(options.max_gap_us > 0 ? options.max_gap_us : ReplayOptions{}.max_gap_us),
      strict_(options.strict),
      discontinuities_(options.discontinuities) {
  tx_interface_valid_ = set_tx_interface(options.tx_interface);
  read_ahead();
  has_records_ = has_pending_;
  if (has_records_) {
    // Log times are never negative (canlog::parse_line), so the remainder is too.
    start_us_ = pending_.time_us - pending_.time_us % grid_us_;
    latest_record_us_ = pending_.time_us;
  }
  clock_ = VirtualClock(start_us_);
}

// The name goes on every output line, so it must be one the log format can carry.
bool ReplayPort::set_tx_interface(const char* name) {
  if (name == nullptr) {
    return false;
  }
  const std::size_t length = std::strlen(name);
  if (length > canlog::kMaxInterfaceLength) {
    return false;
  }
  std::memcpy(tx_interface_.data(), name, length);
  canlog::LogRecord probe{};
  probe.interface = tx_interface_;
  return canlog::is_representable(probe);
}

void ReplayPort::read_ahead() {
  has_pending_ = !input_exhausted_ && next_record();
  if (!has_pending_) {
    input_exhausted_ = true;
    return;
  }
  if (pending_.time_us > latest_record_us_) {
    latest_record_us_ = pending_.time_us;
  }
}

// The next record that goes on the virtual clock, with its virtual time.
bool ReplayPort::next_record() {
  for (;;) {
    const canlog::LogReader::Status status = reader_.next(pending_);
    if (status != canlog::LogReader::Status::kRecord) {
      stop_ = status == canlog::LogReader::Status::kStopped ? Stop::kMalformedLine : stop_;
      return false;
    }
    if (place_on_clock(pending_.time_us)) {
      return true;
    }
    if (stop_ != Stop::kNone) {
      return false;
    }
  }
}

// False for a record that is not replayed (beyond the clock's range) or that ends the replay (strict).
bool ReplayPort::place_on_clock(std::int64_t log_us) {
  if (log_us > kMaxTimeUs - offset_us_) {
    return refuse_beyond_clock(log_us);
  }
  // Both times are in [0, kMaxTimeUs], so the step cannot overflow.
  const std::int64_t step_us = log_us - previous_log_us_;
  const bool discontinuous = has_log_time_ && (step_us > max_gap_us_ || step_us < -max_gap_us_);
  if (discontinuous && !cross_discontinuity(log_us)) {
    return false;
  }
  has_log_time_ = true;
  previous_log_us_ = log_us;
  pending_.time_us = log_us + offset_us_;
  return true;
}

bool ReplayPort::cross_discontinuity(std::int64_t log_us) {
  ++counters_.discontinuities;
  report(log_us, false);
  if (strict_) {
    stop_ = Stop::kDiscontinuity;
    return false;
  }
  if (log_us < previous_log_us_) {
    offset_us_ = latest_record_us_ - log_us;  // the record goes on at the latest time
  } else {
    jump_pending_ = true;
  }
  return true;
}

bool ReplayPort::refuse_beyond_clock(std::int64_t log_us) {
  ++counters_.beyond_clock;
  report(log_us, true);
  if (strict_) {
    stop_ = Stop::kBeyondClock;
  }
  return false;
}

void ReplayPort::report(std::int64_t log_us, bool beyond_clock) {
  if (discontinuities_ != nullptr) {
    discontinuities_->report(Discontinuity{reader_.line_number(), previous_log_us_, log_us, beyond_clock});
  }
}

void ReplayPort::advance(std::int64_t step_us) {
  clock_.advance(step_us);
  if (!jump_pending_ || !has_pending_) {
    return;
  }
  // Every record before the gap has been delivered (pending_ is the one after it).
  jump_pending_ = false;
  const std::int64_t ahead_us = pending_.time_us - clock_.now_us();
  clock_.advance(ahead_us - ahead_us % grid_us_);
}

bool ReplayPort::receive(RxFrame& out) {
  while (is_due()) {
    const canlog::LogRecord record = pending_;
    read_ahead();
    if (record.frame.is_error()) {
      apply_error_frame(record.frame);
      continue;
    }
    out.frame = record.frame;
    out.timestamp_us = reception_time(record.time_us);
    ++counters_.frames_delivered;
    return true;
  }
  return false;
}

// A real port stamps frames on a monotonic clock; a log may not be monotonic (can-utils #233).
std::int64_t ReplayPort::reception_time(std::int64_t log_time_us) {
  std::int64_t time_us = log_time_us;
  if (has_delivered_ && time_us < last_delivered_us_) {
    time_us = last_delivered_us_;
    ++counters_.timestamps_clamped;
  }
  has_delivered_ = true;
  last_delivered_us_ = time_us;
  return time_us;
}

void ReplayPort::apply_error_frame(const CanFrame& frame) {
  ++counters_.error_frames;
  state_ = can_error::next_bus_state(state_, frame);
}

TxResult ReplayPort::transmit(const CanFrame& frame) {
  if (state_ == BusState::kBusOff) {
    ++counters_.tx_bus_off;
    return TxResult::kBusOff;
  }
  canlog::LogRecord record{};
  record.time_us = clock_.now_us();
  record.interface = tx_interface_;
  record.frame = frame;
  // After a failed write the output is cut short: later lines would leave a silent hole in the log.
  if (output_failed_ || !tx_interface_valid_ || !canlog::is_representable(record)) {
    ++counters_.tx_errors;
    return TxResult::kError;
  }
  if (!writer_.write(record)) {
    output_failed_ = true;
    ++counters_.tx_errors;
    return TxResult::kError;
  }
  ++counters_.frames_transmitted;
  return TxResult::kOk;
}

bool ReplayPort::finished() const {
  // The clock and the tail are both in [0, kMaxTimeUs + a tick]: the difference cannot overflow.
  return input_exhausted_ && !has_pending_ && clock_.now_us() - tail_us_ > latest_record_us_;
}

}  // namespace mu::hal
