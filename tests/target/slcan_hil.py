#!/usr/bin/env python3
"""HIL test of the real-time image over slcan: a scenario log streamed into mu_fw_slcan under QEMU.

QEMU exposes UART0 as a Unix socket; slcan_stream.py opens the channel, streams the log's frames in real
time and records every frame the ECU sends back. The returned frames are checked:
  * the session itself: every streamed frame answered, nothing malformed coming back (slcan_stream's status);
  * the contract: every frame decodes against the DBC with valid E2E (mu_decode --strict: CRC and counter
    sequence per frame), no unknown IDs;
  * nothing the ECU sent is lost on the way: per output frame, the E2E counters run without a gap after
    the first frame. The publisher advances a frame's counter for every frame it hands to the port,
    also when the UART's TX ring has no room for it, so a counter gap is a frame lost between the ECU and
    the host, whatever QEMU's pacing; mu_decode accepts a gap ("OkLost"), this test does not (a loss of a
    whole counter cycle in a row would alias, and would show in the rates below);
  * the schedule is alive: each of the five output frames at no less than --min-rate of its nominal rate.
    This one does depend on QEMU's pacing: without -icount the core runs on the host's time, and ticks
    that a loaded host delays by a whole tick or more are dropped (by design: the ECU skips, it does not
    bunch), each with the frames released on it. It is a floor, not the schedule: the exact schedule and
    the estimate are verified frame by frame in the deterministic replay HIL (target_hil.py).
The ECU's last MUE_RoadFriction is printed next to the host replay's of the same log. It is not a pass
criterion yet: the estimator steps per input cycle, so the frames' phase against the ticks no longer
matters, and most runs end within 0.006 of the replay, but QEMU without -icount runs the core on a shared
host (every run overruns: the last MUE_Diagnostics, printed too, saturates MUE_TaskOverruns at 255 and
MUE_StepTimeMax at 4095 us), and about one run in four ends 0.07 lower. The cause of those is not isolated
(README, Known limits: Timing).
"""
import argparse
import pathlib
import re
import subprocess
import sys
import tempfile
import time

CYCLES_MS = {"0x300": 10, "0x301": 20, "0x302": 20, "0x303": 20, "0x310": 100}


def decode(decoder, path):
    result = subprocess.run([str(decoder), "--strict", str(path)], capture_output=True, text=True, check=False)
    return result.returncode, result.stdout.splitlines(), result.stderr.strip()


def e2e_verdicts(lines):
    """Per frame ID, how many frames got each E2E verdict (mu_decode: time, ID, name, verdict, signals)."""
    verdicts = {}
    for line in lines:
        fields = line.split()
        if len(fields) >= 4 and fields[1].startswith("0x"):
            per_id = verdicts.setdefault(fields[1], {})
            per_id[fields[3]] = per_id.get(fields[3], 0) + 1
    return verdicts


def last_signals(lines, frame_id, patterns):
    """The values of the last `frame_id` line of mu_decode's output, one per regex (a group each)."""
    for line in reversed(lines):
        if f" {frame_id} " in line:
            return tuple(re.search(pattern, line).group(1) for pattern in patterns)
    return (None,) * len(patterns)


ROAD_FRICTION = ("0x300", (r"MUE_Status=(\S+)", r"MUE_MuPeak=(\S+)"))
TIMING_FAULTS = ("0x310", (r"MUE_TaskOverruns=(\S+)", r"MUE_StepTimeMax=(\S+ \S+)"))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for tool in ("qemu", "image", "mu-decode", "mu-ecu", "stream", "log"):
        parser.add_argument(f"--{tool}", required=True, type=pathlib.Path)
    parser.add_argument("--machine", required=True)
    parser.add_argument("--work", required=True, type=pathlib.Path)
    parser.add_argument("--min-rate", type=float, default=0.5)
    args = parser.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    returned = args.work / "slcan_returned.log"
    host_out = args.work / "host_replay.log"

    failures = []
    with tempfile.TemporaryDirectory() as sockets:
        socket_path = pathlib.Path(sockets) / "uart0.sock"
        qemu = subprocess.Popen([str(args.qemu), "-M", args.machine, "-nographic", "-monitor", "none",
                                 "-chardev", f"socket,id=uart0,path={socket_path},server=on,wait=off",
                                 "-serial", "chardev:uart0", "-kernel", str(args.image)],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            started = time.monotonic()
            stream = subprocess.run([sys.executable, str(args.stream), "--socket", str(socket_path), "--log",
                                     str(args.log), "--out", str(returned), "--tail", "1"],
                                    capture_output=True, text=True, timeout=600, check=False)
            seconds = time.monotonic() - started
        finally:
            qemu.kill()
            qemu_output, _ = qemu.communicate()
    summary = stream.stderr.strip().splitlines()
    print(summary[-1] if summary else "(slcan_stream printed nothing)")
    if stream.returncode != 0:
        failures.append(f"slcan_stream exited {stream.returncode}: {stream.stderr.strip()}\n{qemu_output}")
        streamed_seconds = seconds
    else:
        streamed_seconds = seconds - 1.0  # the tail

    status, lines, decoder_summary = decode(args.mu_decode, returned)
    print(decoder_summary)
    if status != 0:
        failures.append(f"mu_decode --strict failed on the returned frames: {decoder_summary}")
    match = re.search(r"(\d+) unknown IDs, (\d+) E2E errors", decoder_summary)
    if not match or match.group(1) != "0" or match.group(2) != "0":
        failures.append(f"returned frames with unknown IDs or E2E errors: {decoder_summary}")
    # The first frame of each ID has no reference (OkInitial); from then on every counter must be the next.
    for frame_id, verdicts in sorted(e2e_verdicts(lines).items()):
        unexpected = {verdict: n for verdict, n in verdicts.items() if verdict not in ("Ok", "OkInitial")}
        if unexpected or verdicts.get("OkInitial", 0) != 1:
            failures.append(f"{frame_id}: frames lost or out of order between the ECU and the host "
                            f"(E2E verdicts {verdicts})")
    for frame_id, cycle_ms in CYCLES_MS.items():
        count = sum(1 for line in lines if f" {frame_id} " in line)
        expected = streamed_seconds * 1000.0 / cycle_ms
        print(f"{frame_id}: {count} frames in {streamed_seconds:.1f} s (nominal {expected:.0f})")
        if count < args.min_rate * expected:
            failures.append(f"{frame_id}: {count} frames, fewer than {args.min_rate} x {expected:.0f}")

    subprocess.run([str(args.mu_ecu), "--quiet", "--replay", str(args.log), "--out", str(host_out)], check=True)
    _, host_lines, _ = decode(args.mu_decode, host_out)
    target_status, target_mu = last_signals(lines, *ROAD_FRICTION)
    host_status, host_mu = last_signals(host_lines, *ROAD_FRICTION)
    print(f"last MUE_RoadFriction (reported, not checked): slcan status {target_status} mu {target_mu}; "
          f"host replay status {host_status} mu {host_mu}")
    overruns, step_time = last_signals(lines, *TIMING_FAULTS)
    print(f"last MUE_Diagnostics: MUE_TaskOverruns {overruns}, MUE_StepTimeMax {step_time}")
    if target_status is None:
        failures.append("no MUE_RoadFriction came back")

    for failure in failures:
        print("FAIL:", failure)
    print(f"slcan HIL: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
