#include "target/semihosting.hpp"

#include <cstdint>

namespace mu::target {
namespace {

enum class Operation : std::uint32_t {
  kWrite0 = 0x04u,        // SYS_WRITE0: NUL-terminated string to the debug console
  kExitExtended = 0x20u,  // SYS_EXIT_EXTENDED: exit with reason and status code
};
constexpr std::uint32_t kApplicationExit = 0x20026u;  // ADP_Stopped_ApplicationExit

std::uint32_t call(Operation operation, const void* argument) {
  std::uint32_t result = 0;
  __asm volatile(
      "mov r0, %[op]\n\t"
      "mov r1, %[arg]\n\t"
      "bkpt 0xAB\n\t"
      "mov %[res], r0"
      : [res] "=r"(result)
      : [op] "r"(static_cast<std::uint32_t>(operation)), [arg] "r"(argument)
      : "r0", "r1", "memory");
  return result;
}

}  // namespace

void semihosting_write(const char* text) { call(Operation::kWrite0, text); }

void semihosting_exit(int status) {
  const std::uint32_t block[2] = {kApplicationExit, static_cast<std::uint32_t>(status)};
  call(Operation::kExitExtended, block);
  for (;;) {
  }
}

}  // namespace mu::target
