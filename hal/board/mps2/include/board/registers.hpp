#pragma once
// Memory-mapped registers of the Cortex-M core and the MPS2 board (QEMU hw/arm/mps2.c, Armv7-M ARM).

#include <cstdint>

namespace mu::board {

inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);  // NOLINT(performance-no-int-to-ptr): MMIO
}

// MPS2 FPGA images AN386/AN500: every peripheral and the core run from SYSCLK.
inline constexpr std::uint32_t kSysclkHz = 25'000'000u;

namespace systick {
inline constexpr std::uintptr_t kCsr = 0xE000E010u;  // control and status
inline constexpr std::uintptr_t kRvr = 0xE000E014u;  // reload value
inline constexpr std::uintptr_t kCvr = 0xE000E018u;  // current value (counts down)
inline constexpr std::uint32_t kEnable = 1u << 0;
inline constexpr std::uint32_t kTickInterrupt = 1u << 1;
inline constexpr std::uint32_t kProcessorClock = 1u << 2;  // CLKSOURCE = core clock, not the reference
inline constexpr std::uint32_t kMaxReload = 0x00FFFFFFu;   // a 24-bit counter
}  // namespace systick

namespace nvic {
inline constexpr std::uintptr_t kIser0 = 0xE000E100u;  // set-enable, interrupts 0..31
inline void enable(unsigned irq) { reg(kIser0 + 4u * (irq / 32u)) = 1u << (irq % 32u); }
}  // namespace nvic

}  // namespace mu::board
