#include "app/rx_monitor.hpp"

#include "app/saturating.hpp"

namespace mu::fw {

RxMonitor::RxMonitor(std::uint16_t data_id, std::uint32_t cycle_ms)
    : receiver_(data_id), timeout_us_(static_cast<std::int64_t>(cycle_ms) * kTimeoutCycles * 1000) {}

void RxMonitor::start(std::int64_t now_us) { start_us_ = now_us; }

bool RxMonitor::check_frame(const std::uint8_t* payload, std::size_t length, std::int64_t now_us) {
  const std::uint32_t lost_before = receiver_.lost_frames();
  const e2e::P1Status status = receiver_.check(payload, length);
  if (!e2e::p1_accepted(status)) {
    reject(status);
    latch();
    return false;
  }
  if (resynchronising_) {
    // Synchronised on this frame; its successor shows whether the sender is alive.
    resynchronising_ = false;
    return false;
  }
  saturating_increment(counters_.accepted);
  saturating_add(counters_.lost, receiver_.lost_frames() - lost_before);
  received_ = true;
  timed_out_ = false;
  e2e_error_ = false;
  last_accepted_us_ = now_us;
  latch();
  return true;
}

void RxMonitor::note_content(bool usable) {
  content_ok_ = usable;
  if (!usable) {
    saturating_increment(counters_.invalid_content);
  }
  latch();
}

void RxMonitor::note_implausible() {
  if (content_ok_) {
    saturating_increment(counters_.invalid_content);
  }
  content_ok_ = false;
  latch();
}

void RxMonitor::update(std::int64_t now_us) {
  if (!timed_out_) {
    const bool expired =
        received_ ? now_us - last_accepted_us_ > timeout_us_ : now_us - start_us_ > kFirstTimeoutUs;
    if (expired) {
      timed_out_ = true;
      saturating_increment(counters_.timeouts);
      // The sender's counter has moved on arbitrarily: the first frame after the gap re-synchronises.
      receiver_.reset();
      resynchronising_ = received_;
    }
  }
  latch();
}

RxCode RxMonitor::code() const {
  if (timed_out_) {
    return RxCode::kTimeout;
  }
  const RxCode e2e = e2e_error_ ? RxCode::kE2eError : RxCode::kOk;
  const RxCode content = received_ && !content_ok_ ? RxCode::kInvalidContent : RxCode::kOk;
  return more_severe(e2e, content);
}

RxCode RxMonitor::take_reported_code() {
  const RxCode reported = more_severe(reported_, code());
  reported_ = RxCode::kOk;
  return reported;
}

void RxMonitor::reject(e2e::P1Status status) {
  e2e_error_ = true;
  switch (status) {
    case e2e::P1Status::kWrongCrc:
      saturating_increment(counters_.wrong_crc);
      break;
    case e2e::P1Status::kRepeated:
      saturating_increment(counters_.repeated);
      break;
    case e2e::P1Status::kWrongSequence:
      saturating_increment(counters_.wrong_sequence);
      break;
    case e2e::P1Status::kInvalidCounter:
      saturating_increment(counters_.invalid_counter);
      break;
    case e2e::P1Status::kWrongLength:
      saturating_increment(counters_.wrong_length);
      break;
    case e2e::P1Status::kOk:  // accepted statuses are no rejection
    case e2e::P1Status::kOkInitial:
    case e2e::P1Status::kOkLost:
      break;
  }
}

void RxMonitor::latch() { reported_ = more_severe(reported_, code()); }

}  // namespace mu::fw
