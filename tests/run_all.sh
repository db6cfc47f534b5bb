#!/usr/bin/env bash
# Every test of the project, as CI runs it: host (optimised, asserts on), host-asan (AddressSanitizer +
# UndefinedBehaviorSanitizer), the Cortex-M4F and M7 cross builds with their target checks (symbol table,
# QEMU runs), and the libFuzzer build of the log reader. Installs missing Debian packages first.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MU_JOBS:-$(nproc)}

step() { printf '\n=== %s ===\n' "$*"; }

step "dependencies"
bash toolchain/install-deps.sh all

for preset in host host-asan m4f m7; do
  step "$preset: configure, build, test"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
done

step "host-fuzz: libFuzzer on the candump reader (clang)"
cmake --preset host-fuzz >/dev/null
cmake --build --preset host-fuzz -j "$jobs" --target canlog_libfuzzer_candump_reader
ctest --preset host-fuzz -R 'libfuzzer' 

step "all tests passed"
