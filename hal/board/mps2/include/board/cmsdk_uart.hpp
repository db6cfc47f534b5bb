#pragma once
// Driver of the Arm CMSDK APB UART (MPS2 UART0..4) as a HAL serial link: received bytes are moved by the RX
// interrupt into a ring buffer, so none are lost while a task runs; transmitted bytes go through a ring
// buffer that the TX interrupt drains. Neither call ever waits on the line.
//
// Registers (CMSDK TRM DDI0479C; QEMU hw/char/cmsdk-apb-uart.c): DATA 0x00, STATE 0x04, CTRL 0x08,
// INTSTATUS/INTCLEAR 0x0C, BAUDDIV 0x10.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "hal/serial_link.hpp"

namespace mu::board {

// A single-producer single-consumer byte queue between an interrupt handler and the main loop. The
// indices run freely and are masked on use; each side writes only its own index.
template <std::size_t Capacity>
class ByteRing {
  static_assert(Capacity != 0U && (Capacity & (Capacity - 1U)) == 0U, "a power of two, for the index mask");

 public:
  std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  std::size_t space() const { return Capacity - size(); }

  [[nodiscard]] bool push(std::uint8_t byte) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == Capacity) {
      return false;
    }
    bytes_[head & (Capacity - 1U)] = byte;
    head_.store(head + 1U, std::memory_order_release);
    return true;
  }

  [[nodiscard]] bool pop(std::uint8_t& byte) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == tail) {
      return false;
    }
    byte = bytes_[tail & (Capacity - 1U)];
    tail_.store(tail + 1U, std::memory_order_release);
    return true;
  }

 private:
  std::array<std::uint8_t, Capacity> bytes_{};
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
};

class CmsdkUart final : public hal::SerialLink {
 public:
  static constexpr std::size_t kRxBufferSize = 2048;
  static constexpr std::size_t kTxBufferSize = 2048;

  struct Counters {
    std::uint32_t rx_bytes = 0;
    std::uint32_t rx_dropped = 0;   // the ring was full: the main loop did not read for too long
    std::uint32_t rx_overruns = 0;  // the UART's own one-byte buffer was overwritten
    std::uint32_t tx_bytes = 0;
  };

  // Which UART: its registers and interrupt numbers.
  struct Instance {
    std::uintptr_t base;
    unsigned rx_irq;
    unsigned tx_irq;
  };

  // The rings live outside the driver object: the driver has a vtable pointer, so it is initialised
  // from flash (.data), and the 4 KiB of zeroed rings would be copied along with it; on their own they
  // are .bss.
  struct Buffers {
    ByteRing<kRxBufferSize> rx;
    ByteRing<kTxBufferSize> tx;
  };

  // Nothing is touched until start().
  explicit constexpr CmsdkUart(Buffers& buffers) : rx_ring_(buffers.rx), tx_ring_(buffers.tx) {}

  // Enables the transmitter, the receiver and their interrupts. `baud_divisor` = SYSCLK / baud (>= 16).
  void start(const Instance& instance, std::uint32_t baud_divisor);
  // From the UART's RX and TX interrupt handlers only.
  void on_rx_interrupt();
  void on_tx_interrupt();

  std::size_t read(std::uint8_t* buffer, std::size_t capacity) override;
  std::size_t write_space() const override { return tx_ring_.space(); }
  std::size_t write(const std::uint8_t* data, std::size_t length) override;

  // Received bytes are counted in the interrupt: read them with interrupts in mind (a snapshot).
  Counters counters() const;

 private:
  volatile std::uint32_t& reg(std::uintptr_t offset) const;
  bool tx_full() const;
  // Moves queued bytes into the transmitter while it has room. Callers keep it from racing itself.
  void feed_transmitter();

  std::uintptr_t base_ = 0;
  ByteRing<kRxBufferSize>& rx_ring_;
  ByteRing<kTxBufferSize>& tx_ring_;
  volatile std::uint32_t rx_bytes_ = 0;
  volatile std::uint32_t rx_dropped_ = 0;
  volatile std::uint32_t rx_overruns_ = 0;
  volatile std::uint32_t tx_bytes_ = 0;
};

// UART0 of the MPS2 board (QEMU's first -serial): RX = IRQ 0, TX = IRQ 1 (docs/background.md 7.1). Its
// interrupt handlers are defined with the driver.
inline constexpr CmsdkUart::Instance kUart0{0x40004000u, 0u, 1u};
CmsdkUart& uart0();

}  // namespace mu::board
