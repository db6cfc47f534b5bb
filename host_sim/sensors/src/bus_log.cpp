#include "sensors/bus_log.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <utility>

namespace mu::sim {

namespace {

constexpr std::int64_t kMicrosPerSecond = 1000000;

bool write_text(hal::ByteSink& sink, const char* text, int length) {
  return length > 0 && sink.write(text, static_cast<std::size_t>(length));
}

}  // namespace

bool FaultCsvWriter::write_header() {
  constexpr char kHeader[] = "time_s,frame_id,kind,detail\n";
  return sink_.write(kHeader, sizeof(kHeader) - 1U);
}

bool FaultCsvWriter::write(std::int64_t time_us, std::uint32_t frame_id, FaultKind kind,
                           std::int64_t detail) {
  char line[96];
  const int length = std::snprintf(line, sizeof(line), "%lld.%06lld,0x%03X,%s,%lld\n",
                                   static_cast<long long>(time_us / kMicrosPerSecond),
                                   static_cast<long long>(time_us % kMicrosPerSecond), frame_id,
                                   fault_kind_name(kind), static_cast<long long>(detail));
  return write_text(sink_, line, length);
}

BusLog::BusLog(hal::ByteSink& log, hal::ByteSink& fault_csv, std::vector<FaultInjector::Backwards> backwards)
    : log_(log), fault_csv_(fault_csv), backwards_(std::move(backwards)) {
  failed_ = !fault_csv_.write_header();
}

void BusLog::submit(std::int64_t time_us, const hal::CanFrame& frame, const FrameFaults& faults) {
  pending_.push(Pending{time_us, next_sequence_++, frame, faults});
}

void BusLog::submit_flood(const FloodFrame& flood) {
  FrameFaults faults{};
  faults.note(FaultKind::kFlood, 0);
  submit(flood.time_us, flood.frame, faults);
}

void BusLog::flush_before(std::int64_t time_us) {
  while (!pending_.empty() && pending_.top().time_us < time_us) {
    Pending entry = pending_.top();
    pending_.pop();
    emit(std::move(entry));
  }
}

void BusLog::flush_all() {
  while (!pending_.empty()) {
    Pending entry = pending_.top();
    pending_.pop();
    emit(std::move(entry));
  }
}

void BusLog::emit(Pending entry) {
  if (entry.faults.drop) {
    note_faults(entry.time_us, entry);
    return;
  }
  const std::int64_t time_us = logged_time(entry);
  note_faults(time_us, entry);
  log_frame(time_us, entry.frame);
}

// The backwards fault is applied here, after ordering, because it is a property of the logged sequence.
std::int64_t BusLog::logged_time(Pending& entry) {
  if (next_backwards_ >= backwards_.size() || entry.time_us < backwards_[next_backwards_].time_us ||
      frames_logged_ == 0U) {
    return entry.time_us;
  }
  const std::int64_t step_us = std::min(backwards_[next_backwards_].step_us, last_logged_us_);
  ++next_backwards_;
  entry.faults.note(FaultKind::kBackwardsTimestamp, step_us);
  return last_logged_us_ - step_us;
}

void BusLog::log_frame(std::int64_t time_us, const hal::CanFrame& frame) {
  canlog::LogRecord record{};
  record.time_us = time_us;
  std::memcpy(record.interface.data(), kBusInterface, std::strlen(kBusInterface) + 1U);
  record.frame = frame;
  record.direction = '\0';
  if (!failed_ && !log_.write(record)) {
    failed_ = true;
  }
  last_logged_us_ = time_us;
  ++frames_logged_;
}

void BusLog::note_faults(std::int64_t time_us, const Pending& entry) {
  for (const FaultNote& note : entry.faults.notes) {
    if (!failed_ && !fault_csv_.write(time_us, entry.frame.id, note.kind, note.detail)) {
      failed_ = true;
    }
  }
}

}  // namespace mu::sim
