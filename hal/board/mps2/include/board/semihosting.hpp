#pragma once
// Arm semihosting (BKPT 0xAB): the debug host's console, files, command line and exit, as QEMU provides them
// with -semihosting-config enable=on,target=native. Own implementation rather than rdimon.specs, whose
// newlib stdio would pull in malloc.
//
// Every call stops the core until the host has answered: use it for test I/O and reports, never inside a
// timed task.

#include <cstddef>
#include <cstdint>

namespace mu::board {

void semihosting_write(const char* text);
[[noreturn]] void semihosting_exit(int status);

// A host file handle; negative when the host refused the open.
using SemihostingHandle = std::int32_t;

enum class OpenMode : std::uint32_t {
  kReadBinary = 1,   // "rb"
  kWriteBinary = 5,  // "wb": created or truncated
};

SemihostingHandle semihosting_open(const char* path, OpenMode mode);
bool semihosting_close(SemihostingHandle handle);
// Bytes read, 0 at the end of the file; negative on an error.
std::int32_t semihosting_read(SemihostingHandle handle, char* buffer, std::size_t capacity);
// True when every byte was written.
bool semihosting_write_file(SemihostingHandle handle, const char* data, std::size_t length);
// The command line the host passed (QEMU: the -semihosting-config arg= values joined by spaces), as a
// NUL-terminated string in `buffer`; false if it does not fit or the host has none.
bool semihosting_command_line(char* buffer, std::size_t capacity);

}  // namespace mu::board
