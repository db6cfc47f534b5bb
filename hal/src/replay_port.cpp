#include "hal/replay_port.hpp"

#include <cstring>

#include "hal/can_error_frame.hpp"

namespace mu::hal {

ReplayPort::ReplayPort(ByteSource& input, ByteSink& output, canlog::DiagnosticSink* diagnostics,
                       const ReplayOptions& options)
    : reader_(input, canlog::Strictness::kSkipMalformed, diagnostics),
      writer_(output),
      tail_us_(options.tail_us > 0 ? options.tail_us : 0) {
  tx_interface_valid_ = set_tx_interface(options.tx_interface);
  read_ahead();
  has_records_ = has_pending_;
  if (has_records_) {
    // Log times are never negative (canlog::parse_line), so the remainder is too.
    start_us_ =
        options.grid_us > 0 ? pending_.time_us - pending_.time_us % options.grid_us : pending_.time_us;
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
  has_pending_ = !input_exhausted_ && reader_.next(pending_) == canlog::LogReader::Status::kRecord;
  if (!has_pending_) {
    input_exhausted_ = true;
    return;
  }
  if (pending_.time_us > latest_record_us_) {
    latest_record_us_ = pending_.time_us;
  }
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
  return input_exhausted_ && !has_pending_ && clock_.now_us() > latest_record_us_ + tail_us_;
}

}  // namespace mu::hal
