#pragma once
// Memory-mapped registers of the Cortex-M core and the MPS2 board (QEMU hw/arm/mps2.c, Armv7-M ARM).

#include <cstdint>

namespace mu::board {

inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);  // NOLINT(performance-no-int-to-ptr): MMIO
}

// MPS2 FPGA images AN386/AN500: every peripheral and the core run from SYSCLK.
inline constexpr std::uint32_t kSysclkHz = 25'000'000u;

namespace nvic {
inline constexpr std::uintptr_t kIser0 = 0xE000E100u;  // set-enable, interrupts 0..31
inline void enable(unsigned irq) { reg(kIser0 + 4u * (irq / 32u)) = 1u << (irq % 32u); }
}  // namespace nvic

}  // namespace mu::board
