#pragma once
// Test doubles of the HAL interfaces: a clock and a cycle counter the test sets by hand, and a CAN port
// with a receive queue the test fills and a record of everything transmitted (with the clock time).

#include <cstdint>
#include <deque>
#include <vector>

#include "hal/can_port.hpp"

namespace mu::fw::test {

class FakeClock final : public hal::Clock {
 public:
  std::int64_t now_us() const override { return now_; }
  void set(std::int64_t now_us) { now_ = now_us; }
  void advance(std::int64_t us) { now_ += us; }

 private:
  std::int64_t now_ = 0;
};

// 1 MHz, so one count is one microsecond. Every read adds `per_read`, and a test can make it jump.
class FakeCycleCounter final : public hal::CycleCounter {
 public:
  std::uint32_t now() const override {
    value_ += per_read_;
    return value_;
  }
  std::uint32_t ticks_per_second() const override { return 1000000u; }
  void jump(std::uint32_t counts) { value_ += counts; }
  void set_per_read(std::uint32_t counts) { per_read_ = counts; }

 private:
  mutable std::uint32_t value_ = 0;
  std::uint32_t per_read_ = 0;
};

struct SentFrame {
  hal::CanFrame frame;
  std::int64_t time_us;
};

class FakeCanPort final : public hal::CanPort {
 public:
  explicit FakeCanPort(const FakeClock& clock) : clock_(clock) {}

  bool receive(hal::RxFrame& out) override {
    if (rx_.empty()) {
      return false;
    }
    out = rx_.front();
    rx_.pop_front();
    return true;
  }

  hal::TxResult transmit(const hal::CanFrame& frame) override {
    if (tx_result_ == hal::TxResult::kOk) {
      sent_.push_back({frame, clock_.now_us()});
    }
    return tx_result_;
  }

  hal::BusState state() const override { return hal::BusState::kErrorActive; }

  void push(const hal::CanFrame& frame) { rx_.push_back({frame, clock_.now_us()}); }
  std::size_t pending() const { return rx_.size(); }
  void set_tx_result(hal::TxResult result) { tx_result_ = result; }
  const std::vector<SentFrame>& sent() const { return sent_; }
  void clear_sent() { sent_.clear(); }

 private:
  const FakeClock& clock_;
  std::deque<hal::RxFrame> rx_;
  std::vector<SentFrame> sent_;
  hal::TxResult tx_result_ = hal::TxResult::kOk;
};

}  // namespace mu::fw::test
