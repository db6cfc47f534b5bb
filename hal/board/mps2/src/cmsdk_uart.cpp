#include "board/cmsdk_uart.hpp"

#include "board/registers.hpp"

namespace mu::board {
namespace {

constexpr std::uintptr_t kData = 0x00u;
constexpr std::uintptr_t kState = 0x04u;
constexpr std::uintptr_t kCtrl = 0x08u;
constexpr std::uintptr_t kIntStatus = 0x0Cu;  // INTCLEAR on write
constexpr std::uintptr_t kBaudDiv = 0x10u;

constexpr std::uint32_t kStateTxFull = 1u << 0;
constexpr std::uint32_t kStateRxFull = 1u << 1;
constexpr std::uint32_t kStateRxOverrun = 1u << 3;
constexpr std::uint32_t kCtrlTxEnable = 1u << 0;
constexpr std::uint32_t kCtrlRxEnable = 1u << 1;
constexpr std::uint32_t kCtrlTxInterrupt = 1u << 2;
constexpr std::uint32_t kCtrlRxInterrupt = 1u << 3;
constexpr std::uint32_t kIntTx = 1u << 0;
constexpr std::uint32_t kIntRx = 1u << 1;
constexpr std::uint32_t kMinBaudDivisor = 16u;

CmsdkUart::Buffers g_uart0_buffers;
CmsdkUart g_uart0(g_uart0_buffers);

// Main-loop code that shares the transmitter with the TX interrupt masks interrupts around it.
class InterruptLock {
 public:
  InterruptLock() { __asm volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask_)::"memory"); }
  ~InterruptLock() { __asm volatile("msr primask, %0" ::"r"(primask_) : "memory"); }
  InterruptLock(const InterruptLock&) = delete;
  InterruptLock& operator=(const InterruptLock&) = delete;

 private:
  std::uint32_t primask_ = 0;
};

}  // namespace

CmsdkUart& uart0() { return g_uart0; }

volatile std::uint32_t& CmsdkUart::reg(std::uintptr_t offset) const { return board::reg(base_ + offset); }

bool CmsdkUart::tx_full() const { return (reg(kState) & kStateTxFull) != 0u; }

void CmsdkUart::start(const Instance& instance, std::uint32_t baud_divisor) {
  base_ = instance.base;
  reg(kCtrl) = 0u;
  reg(kBaudDiv) = baud_divisor < kMinBaudDivisor ? kMinBaudDivisor : baud_divisor;
  reg(kIntStatus) = kIntTx | kIntRx;
  reg(kCtrl) = kCtrlTxEnable | kCtrlRxEnable | kCtrlTxInterrupt | kCtrlRxInterrupt;
  nvic::enable(instance.rx_irq);
  nvic::enable(instance.tx_irq);
}

void CmsdkUart::on_rx_interrupt() {
  reg(kIntStatus) = kIntRx;
  if ((reg(kState) & kStateRxOverrun) != 0u) {
    reg(kState) = kStateRxOverrun;  // write one to clear
    rx_overruns_ = rx_overruns_ + 1u;
  }
  while ((reg(kState) & kStateRxFull) != 0u) {
    const auto byte = static_cast<std::uint8_t>(reg(kData));
    rx_bytes_ = rx_bytes_ + 1u;
    if (!rx_ring_.push(byte)) {
      rx_dropped_ = rx_dropped_ + 1u;
    }
  }
}

void CmsdkUart::on_tx_interrupt() {
  reg(kIntStatus) = kIntTx;
  feed_transmitter();
}

void CmsdkUart::feed_transmitter() {
  std::uint8_t byte = 0;
  while (!tx_full() && tx_ring_.pop(byte)) {
    reg(kData) = byte;
    tx_bytes_ = tx_bytes_ + 1u;
  }
}

std::size_t CmsdkUart::read(std::uint8_t* buffer, std::size_t capacity) {
  std::size_t count = 0;
  while (count < capacity && rx_ring_.pop(buffer[count])) {
    ++count;
  }
  return count;
}

std::size_t CmsdkUart::write(const std::uint8_t* data, std::size_t length) {
  std::size_t count = 0;
  while (count < length && tx_ring_.push(data[count])) {
    ++count;
  }
  // The TX interrupt only fires once a byte has gone out: the first byte of a burst is fed from here.
  const InterruptLock lock;
  feed_transmitter();
  return count;
}

CmsdkUart::Counters CmsdkUart::counters() const {
  Counters counters;
  counters.rx_bytes = rx_bytes_;
  counters.rx_dropped = rx_dropped_;
  counters.rx_overruns = rx_overruns_;
  counters.tx_bytes = tx_bytes_;
  return counters;
}

}  // namespace mu::board

extern "C" void UART0RX_Handler() { mu::board::uart0().on_rx_interrupt(); }
extern "C" void UART0TX_Handler() { mu::board::uart0().on_tx_interrupt(); }
