#!/bin/bash
# HIL test of the live ECU on a real Linux CAN stack: boots Debian's kernel under qemu-system-x86_64 (no
# KVM) with an initramfs holding busybox, can-utils, a statically linked mu_ecu and a scenario log;
# creates vcan0, runs `mu_ecu --can vcan0`, replays the scenario with canplayer, records the bus with
# candump -L, injects bad frames with cansend, and prints the capture on the serial console. The host then
# checks the capture (check_vcan_capture.py), also against offline replays of the same log.
#
#   run_vcan_hil.sh --mu-ecu STATIC_MU_ECU --mu-sim MU_SIM --work DIR [--scenario NAME]
#   (ctest: hil.qemu_vcan, with the mu_ecu_static and mu_sim targets of the build)
#
# The kernel package comes by name: linux-image-amd64 names the current linux-image-<abi>-amd64, which
# `apt-get download` fetches into DIR/kernel (kept for later runs). MU_HIL_KERNEL_DEB=<file.deb> uses a
# given package instead. Exit status: 0 pass, 1 fail, 77 skipped (a prerequisite is missing; the reason
# is printed).

set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
scenario=iso21994_abs_braking
mu_ecu=""
mu_sim=""
work=""
guest_timeout_s=150

skip() {
  echo "SKIPPED: $*"
  exit 77
}
die() {
  echo "HIL FAILED: $*" >&2
  exit 1
}

while [ $# -gt 0 ]; do
  case "$1" in
    --mu-ecu) mu_ecu=$2; shift 2 ;;
    --mu-sim) mu_sim=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    *) echo "usage: $0 --mu-ecu STATIC_MU_ECU --mu-sim MU_SIM --work DIR [--scenario NAME]" >&2; exit 2 ;;
  esac
done
if [ -z "$mu_ecu" ] || [ -z "$mu_sim" ] || [ -z "$work" ]; then
  echo "usage: $0 --mu-ecu STATIC_MU_ECU --mu-sim MU_SIM --work DIR [--scenario NAME]" >&2
  exit 2
fi

# --- prerequisites: missing tools make the test skip, never pass
for tool in qemu-system-x86_64 busybox cpio gzip candump canplayer cansend python3 apt-get apt-cache dpkg-deb ldd; do
  command -v "$tool" > /dev/null || skip "$tool not installed (apt-get install qemu-system-x86 busybox-static cpio can-utils)"
done
busybox_path=$(command -v busybox)
ldd "$busybox_path" > /dev/null 2>&1 && skip "$busybox_path is not statically linked (install busybox-static)"
[ -x "$mu_ecu" ] || die "no mu_ecu at $mu_ecu"
ldd "$mu_ecu" > /dev/null 2>&1 && die "$mu_ecu is dynamically linked; use the mu_ecu_static target"
[ -x "$mu_sim" ] || die "no mu_sim at $mu_sim"

mkdir -p "$work"
work=$(cd "$work" && pwd)

# --- kernel: Debian's, by package name
kernel_dir=$work/kernel
mkdir -p "$kernel_dir"
if [ -n "${MU_HIL_KERNEL_DEB:-}" ]; then
  deb=$MU_HIL_KERNEL_DEB
else
  package=$(apt-cache depends linux-image-amd64 2> /dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
  [ -n "$package" ] || skip "apt-cache cannot resolve linux-image-amd64 (run apt-get update)"
  deb=$(ls "$kernel_dir"/"${package}"_*.deb 2> /dev/null | head -n 1 || true)
  if [ -z "$deb" ]; then
    (cd "$kernel_dir" && apt-get download "$package" > download.txt 2>&1) ||
      skip "apt-get download $package failed: $(tail -n 1 "$kernel_dir/download.txt")"
    deb=$(ls "$kernel_dir"/"${package}"_*.deb | head -n 1)
  fi
fi
echo "HIL: kernel package $(basename "$deb")"
rm -rf "$kernel_dir/root"
dpkg-deb -x "$deb" "$kernel_dir/root"
vmlinuz=$(ls "$kernel_dir"/root/boot/vmlinuz-* | head -n 1)
modules=$(ls -d "$kernel_dir"/root/lib/modules/*/kernel | head -n 1)

# --- scenario log and the bad frames to inject
scenario_dir=$work/scenario
mkdir -p "$scenario_dir"
"$mu_sim" "$repo/host_sim/scenario/library/$scenario.json" --road-mode consistent --out-dir "$scenario_dir" \
  > "$scenario_dir/mu_sim.txt" 2>&1 || die "mu_sim failed: $(tail -n 3 "$scenario_dir/mu_sim.txt")"
log=$scenario_dir/${scenario}_consistent.log
python3 -B "$here/make_injection.py" "$log" "$work"

# --- initramfs
root=$work/initramfs
rm -rf "$root"
mkdir -p "$root"/{bin,dev,proc,sys,tmp,hil,lib/modules}
cp "$busybox_path" "$root/bin/busybox"
ln -s busybox "$root/bin/sh"  # for /init's #! line; /init installs the other applets
for tool in candump canplayer cansend; do
  cp "$(command -v $tool)" "$root/bin/"
  # can-utils need only the C library and the loader (docs/background.md 1.1); keep each at its absolute path.
  for library in $(ldd "$(command -v $tool)" | awk '/=> \// {print $3} /^\t\/lib/ {print $1}'); do
    mkdir -p "$root$(dirname "$library")"
    cp -L "$library" "$root$library"
  done
done
cp "$mu_ecu" "$root/bin/mu_ecu"
for module in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  source=$modules/$module
  if [ -f "$source.xz" ]; then xz -dc "$source.xz" > "$root/lib/modules/$(basename "$module")";
  else cp "$source" "$root/lib/modules/"; fi
done
cp "$log" "$root/hil/scenario.log"
cp "$work/inject.sh" "$root/hil/inject.sh"
log_seconds=$(python3 -B -c "import sys; sys.path.insert(0, '$here'); import hil_can; f = hil_can.read_log('$log'); print(int((f[-1].time_us - f[0].time_us) / 1e6) + 3)")
echo "ECU_SECONDS=$log_seconds" > "$root/hil/hil.conf"
install -m 755 "$here/guest_init.sh" "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) > "$work/initramfs.gz"

# --- boot; the guest prints everything on its serial console and powers off.
# -icount shift=2,sleep=off: guest time advances with the instructions executed (4 ns each), and jumps
# ahead while the guest idles. Plain TCG lets guest time follow the host's wall clock, so on a loaded
# machine the guest's 1 ms timers fire late and the timing checks would measure the host's load; with
# icount they measure the ECU, canplayer and the kernel's CAN stack. icount needs one vCPU.
console=$work/console.txt
echo "HIL: booting $(basename "$vmlinuz") under qemu-system-x86_64 (TCG), guest timeout ${guest_timeout_s} s"
started=$(date +%s)
timeout "$guest_timeout_s" qemu-system-x86_64 -m 512 -smp 1 -icount shift=2,sleep=off -nographic -no-reboot \
  -monitor none -kernel "$vmlinuz" -initrd "$work/initramfs.gz" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 rdinit=/init" > "$console" 2>&1 ||
  die "qemu did not power off within ${guest_timeout_s} s (exit $?); console in $console"
guest_seconds=$(( $(date +%s) - started ))
echo "HIL: guest ran ${guest_seconds} s"
grep -a -E "HIL-FAIL|Kernel panic" "$console" && die "the guest failed; console in $console"

rm -rf "$work/offline"
python3 -B "$here/check_vcan_capture.py" --console "$console" --mu-ecu "$mu_ecu" --log "$log" \
  --truth "$scenario_dir/${scenario}_consistent_truth.csv" --injection "$work/injection.json" \
  --guest-seconds "$guest_seconds" --work "$work"
