// Cortex-M start-up: vector table, .data/.bss initialisation, FPU enable, static constructors, main().
// Written for -nostartfiles: nothing from crt0 runs before Reset_Handler.

#include <cstdint>

#include "board/semihosting.hpp"

extern "C" {
// Symbols from the linker script.
extern std::uint32_t _sidata;
extern std::uint32_t _sdata;
extern std::uint32_t _edata;
extern std::uint32_t _sbss;
extern std::uint32_t _ebss;
extern std::uint32_t _estack;

void __libc_init_array();  // NOLINT(bugprone-reserved-identifier): newlib's name
// The application entry. Not called main(): ISO C++ forbids calling main, and nothing else runs first.
int firmware_main();

// __libc_init_array calls these; crti/crtn are not linked with -nostartfiles.
void _init() {}
void _fini() {}

[[noreturn]] void Reset_Handler();
[[noreturn]] void Default_Handler();
void SysTick_Handler();
void UART0RX_Handler();
void UART0TX_Handler();
void TIMER1_Handler();
}

namespace {

using Handler = void (*)();

// MPS2 external interrupts in use: UART0 RX = IRQ 0, UART0 TX = IRQ 1, timer 1 = IRQ 9
// (docs/background.md 7.1). The table runs to the last one used; an interrupt beyond it is never enabled.
constexpr unsigned kExternalInterrupts = 10;

struct VectorTable {
  std::uint32_t* initial_stack_pointer;
  Handler exceptions[15];
  Handler interrupts[kExternalInterrupts];
};

constexpr std::uintptr_t kCpacr = 0xE000ED88u;  // Coprocessor Access Control Register

void enable_fpu() {
  // Full access to CP10/CP11 must be granted before the first floating-point instruction executes.
  auto* cpacr = reinterpret_cast<volatile std::uint32_t*>(kCpacr);  // NOLINT(performance-no-int-to-ptr): MMIO
  *cpacr = *cpacr | (0xFu << 20);
  __asm volatile("dsb\n\tisb" ::: "memory");
}

void copy_data_and_zero_bss() {
  const std::uint32_t* source = &_sidata;
  for (std::uint32_t* word = &_sdata; word < &_edata; ++word, ++source) {
    *word = *source;
  }
  for (std::uint32_t* word = &_sbss; word < &_ebss; ++word) {
    *word = 0u;
  }
}

}  // namespace

__attribute__((section(".isr_vector"), used)) const VectorTable g_vector_table = {
    &_estack,
    {
        Reset_Handler,    // Reset
        Default_Handler,  // NMI
        Default_Handler,  // HardFault
        Default_Handler,  // MemManage
        Default_Handler,  // BusFault
        Default_Handler,  // UsageFault
        nullptr, nullptr, nullptr, nullptr,
        Default_Handler,  // SVCall
        Default_Handler,  // DebugMonitor
        nullptr,
        Default_Handler,  // PendSV
        SysTick_Handler,  // SysTick
    },
    {
        UART0RX_Handler,  // IRQ 0
        UART0TX_Handler,  // IRQ 1
        Default_Handler,  // IRQ 2..8 (UART1, UART2, timer 0, ...): never enabled
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        TIMER1_Handler,  // IRQ 9
    },
};

extern "C" void Reset_Handler() {
  copy_data_and_zero_bss();
  enable_fpu();
  __libc_init_array();
  const int status = firmware_main();
  mu::board::semihosting_exit(status);
}

// Empty by default. The UART driver (board/cmsdk_uart) overrides its two and the wake-up timer
// (board/wakeup_timer) its one in the images that use them; no image enables SysTick.
extern "C" __attribute__((weak)) void SysTick_Handler() {}
extern "C" __attribute__((weak)) void UART0RX_Handler() {}
extern "C" __attribute__((weak)) void UART0TX_Handler() {}
extern "C" __attribute__((weak)) void TIMER1_Handler() {}

// An unexpected exception is a firmware defect: report it to the host when one is attached, then stop.
extern "C" void Default_Handler() {
  mu::board::semihosting_write("fault: unexpected exception\n");
  mu::board::semihosting_exit(128);
}
