#pragma once
// The interfaces the firmware sees. Implementations: SocketCAN (Linux), candump-log replay on virtual
// time (any host, and the target over semihosting), slcan over a UART (target), and an in-memory
// loopback for tests. Every call is non-blocking: the cyclic scheduler must never wait on I/O.
//
// The destructors are protected and not virtual: ports are never deleted through the interface (they
// are static or stack objects), and a virtual destructor would pull operator delete into the target.

#include <cstdint>

#include "hal/can_frame.hpp"

namespace mu::hal {

struct RxFrame {
  CanFrame frame;
  std::int64_t timestamp_us;  // reception time on the port's clock (monotonic, microseconds)
};

enum class TxResult : std::uint8_t {
  kOk,
  kOverrun,  // the driver queue is full (ENOBUFS, EAGAIN): the frame was dropped, counted by the caller
  kBusOff,   // the controller is bus-off: nothing can be sent
  kError,    // any other failure
};

enum class BusState : std::uint8_t { kErrorActive, kErrorWarning, kErrorPassive, kBusOff, kUnknown };

class CanPort {
 public:
  // Takes the next received frame, if any; false when nothing is pending.
  [[nodiscard]] virtual bool receive(RxFrame& out) = 0;
  [[nodiscard]] virtual TxResult transmit(const CanFrame& frame) = 0;
  virtual BusState state() const = 0;

 protected:
  ~CanPort() = default;
};

// Monotonic time that drives the scheduler: real time on SocketCAN, log time in replay.
class Clock {
 public:
  virtual std::int64_t now_us() const = 0;

 protected:
  ~Clock() = default;
};

// A free-running counter for execution-time measurement (DWT/SysTick on the target, a host clock or
// a simulated one in tests).
class CycleCounter {
 public:
  virtual std::uint32_t now() const = 0;
  virtual std::uint32_t ticks_per_second() const = 0;

 protected:
  ~CycleCounter() = default;
};

class Watchdog {
 public:
  virtual void kick() = 0;

 protected:
  ~Watchdog() = default;
};

}  // namespace mu::hal
