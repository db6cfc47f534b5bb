#pragma once
// Arm semihosting (BKPT 0xAB) calls used on QEMU: console output and exit with a status code.
// Own implementation rather than rdimon.specs, whose newlib stdio would pull in malloc.

namespace mu::target {

void semihosting_write(const char* text);
[[noreturn]] void semihosting_exit(int status);

}  // namespace mu::target
