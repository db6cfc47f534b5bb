#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds and tests with, only those that are missing.
# Idempotent: a second run installs nothing and prints one line. Needs root (or sudo) only when
# something is missing. Usage: toolchain/install-deps.sh [host|all]
#   host : host build, unit tests, plots        all : also the Cortex-M cross toolchain and QEMU (default)
set -euo pipefail

host_packages=(
  build-essential cmake ninja-build python3 pkg-config
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev
  clang clang-tidy clang-format libclang-rt-14-dev
  gnuplot-nox
)
target_packages=(
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  qemu-system-arm qemu-system-x86 can-utils busybox-static cpio
)

profile="${1:-all}"
wanted=("${host_packages[@]}")
[[ "$profile" == all ]] && wanted+=("${target_packages[@]}")

missing=()
for pkg in "${wanted[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#wanted[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
((EUID == 0)) || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
