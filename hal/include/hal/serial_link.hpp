#pragma once
// A byte-oriented serial line (a UART on the target, a socket or a test double on the host) as the slcan
// port sees it. Both calls are non-blocking: the cyclic scheduler never waits on a character.
//
// The destructor is protected and non-virtual, as for the other HAL interfaces (hal/can_port.hpp).

#include <cstddef>
#include <cstdint>

namespace mu::hal {

class SerialLink {
 public:
  // Copies up to `capacity` received bytes into `buffer`; returns how many (0: nothing pending now).
  virtual std::size_t read(std::uint8_t* buffer, std::size_t capacity) = 0;
  // Bytes that write() accepts right now without dropping any.
  virtual std::size_t write_space() const = 0;
  // Queues bytes for transmission; returns how many were accepted (fewer than `length` only when the
  // transmit queue is full: the caller checks write_space() first to keep messages whole).
  virtual std::size_t write(const std::uint8_t* data, std::size_t length) = 0;

 protected:
  ~SerialLink() = default;
};

}  // namespace mu::hal
