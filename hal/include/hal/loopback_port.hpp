#pragma once
// In-memory CAN port for tests: the test injects received frames (with their reception time) and takes
// the transmitted ones back out, each direction a fixed-capacity ring buffer. Header-only, no heap.
//
// It behaves like a driver queue: a full receive ring drops the injected frame (counted), a full transmit
// ring answers kOverrun, a bus-off port answers kBusOff, and failures can be scripted to exercise the
// caller's overrun handling.

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"

namespace mu::hal {

// First in, first out, at most N elements; push on a full buffer fails and leaves it unchanged.
template <typename T, std::size_t N>
class RingBuffer {
  static_assert(N > 0, "a ring buffer needs room for one element");

 public:
  [[nodiscard]] bool push(const T& value) {
    if (full()) {
      return false;
    }
    slots_[(head_ + size_) % N] = value;
    ++size_;
    return true;
  }

  [[nodiscard]] bool pop(T& out) {
    if (empty()) {
      return false;
    }
    out = slots_[head_];
    head_ = (head_ + 1U) % N;
    --size_;
    return true;
  }

  void clear() {
    head_ = 0;
    size_ = 0;
  }

  std::size_t size() const { return size_; }
  static constexpr std::size_t capacity() { return N; }
  bool empty() const { return size_ == 0U; }
  bool full() const { return size_ == N; }

 private:
  std::array<T, N> slots_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

// A frame the port accepted for sending, stamped with the port's clock at transmit() (0 without a clock).
struct TxRecord {
  CanFrame frame;
  std::int64_t timestamp_us;
};

template <std::size_t kRxCapacity, std::size_t kTxCapacity>
class LoopbackPort final : public CanPort {
 public:
  struct Counters {
    std::size_t rx_dropped = 0;  // injected while the receive ring was full
    std::size_t tx_accepted = 0;
    std::size_t tx_overruns = 0;  // transmit ring full, or scripted kOverrun
    std::size_t tx_refused = 0;   // bus-off, or scripted kBusOff/kError
  };

  // `clock` (may be null) stamps transmitted frames; it must outlive the port.
  explicit LoopbackPort(const Clock* clock = nullptr) : clock_(clock) {}

  // Queues a frame for receive(); false (and counted) when the receive ring is full.
  [[nodiscard]] bool inject(const CanFrame& frame, std::int64_t timestamp_us) {
    if (!rx_.push(RxFrame{frame, timestamp_us})) {
      ++counters_.rx_dropped;
      return false;
    }
    return true;
  }

  // Oldest transmitted frame not taken yet; false when there is none.
  [[nodiscard]] bool take_transmitted(TxRecord& out) { return tx_.pop(out); }

  // The next `count` calls to transmit() return `result` (a failure; kOk scripts nothing) without
  // capturing the frame.
  void fail_next_transmits(std::size_t count, TxResult result) {
    scripted_failures_ = result == TxResult::kOk ? 0U : count;
    scripted_result_ = result;
  }

  void set_state(BusState state) { state_ = state; }

  bool receive(RxFrame& out) override { return rx_.pop(out); }

  TxResult transmit(const CanFrame& frame) override {
    const TxResult result = admit();
    if (result == TxResult::kOk) {
      static_cast<void>(
          tx_.push(TxRecord{frame, clock_ != nullptr ? clock_->now_us() : 0}));  // admit(): not full
      ++counters_.tx_accepted;
    } else if (result == TxResult::kOverrun) {
      ++counters_.tx_overruns;
    } else {
      ++counters_.tx_refused;
    }
    return result;
  }

  BusState state() const override { return state_; }

  std::size_t pending_rx() const { return rx_.size(); }
  std::size_t pending_tx() const { return tx_.size(); }
  const Counters& counters() const { return counters_; }

 private:
  TxResult admit() {
    if (scripted_failures_ != 0U) {
      --scripted_failures_;
      return scripted_result_;
    }
    if (state_ == BusState::kBusOff) {
      return TxResult::kBusOff;
    }
    return tx_.full() ? TxResult::kOverrun : TxResult::kOk;
  }

  const Clock* clock_;
  RingBuffer<RxFrame, kRxCapacity> rx_;
  RingBuffer<TxRecord, kTxCapacity> tx_;
  BusState state_ = BusState::kErrorActive;
  std::size_t scripted_failures_ = 0;
  TxResult scripted_result_ = TxResult::kOk;
  Counters counters_{};
};

}  // namespace mu::hal
