#include "board/semihosting.hpp"

#include <cstdint>
#include <cstring>

namespace mu::board {
namespace {

// Operation numbers of the Arm semihosting specification (v2.0, "Semihosting operations").
enum class Operation : std::uint32_t {
  kOpen = 0x01u,
  kClose = 0x02u,
  kWrite0 = 0x04u,  // NUL-terminated string to the debug console
  kWrite = 0x05u,
  kRead = 0x06u,
  kGetCommandLine = 0x15u,
  kExitExtended = 0x20u,  // exit with reason and status code
};
constexpr std::uint32_t kApplicationExit = 0x20026u;  // ADP_Stopped_ApplicationExit

// r0 carries the operation, r1 the argument block; the host answers in r0.
std::int32_t call(Operation operation, const void* argument) {
  std::int32_t result = 0;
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

std::uint32_t word(const void* pointer) {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(pointer));
}

}  // namespace

void semihosting_write(const char* text) { static_cast<void>(call(Operation::kWrite0, text)); }

void semihosting_exit(int status) {
  const std::uint32_t block[2] = {kApplicationExit, static_cast<std::uint32_t>(status)};
  static_cast<void>(call(Operation::kExitExtended, block));
  for (;;) {
  }
}

SemihostingHandle semihosting_open(const char* path, OpenMode mode) {
  const std::uint32_t block[3] = {word(path), static_cast<std::uint32_t>(mode),
                                  static_cast<std::uint32_t>(std::strlen(path))};
  return call(Operation::kOpen, block);
}

bool semihosting_close(SemihostingHandle handle) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  return call(Operation::kClose, block) == 0;
}

// SYS_READ answers with the number of bytes NOT read: equal to the request at the end of the file.
std::int32_t semihosting_read(SemihostingHandle handle, char* buffer, std::size_t capacity) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle), word(buffer),
                                  static_cast<std::uint32_t>(capacity)};
  const std::int32_t not_read = call(Operation::kRead, block);
  if (not_read < 0 || static_cast<std::size_t>(not_read) > capacity) {
    return -1;
  }
  return static_cast<std::int32_t>(capacity - static_cast<std::size_t>(not_read));
}

// SYS_WRITE answers with the number of bytes NOT written.
bool semihosting_write_file(SemihostingHandle handle, const char* data, std::size_t length) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle), word(data),
                                  static_cast<std::uint32_t>(length)};
  return call(Operation::kWrite, block) == 0;
}

bool semihosting_command_line(char* buffer, std::size_t capacity) {
  if (capacity == 0U) {
    return false;
  }
  std::uint32_t block[2] = {word(buffer), static_cast<std::uint32_t>(capacity)};
  if (call(Operation::kGetCommandLine, block) != 0) {
    return false;
  }
  buffer[block[1] < capacity ? block[1] : capacity - 1U] = '\0';
  return true;
}

}  // namespace mu::board
