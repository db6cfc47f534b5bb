#!/usr/bin/env python3
"""Host side of the vcan HIL: takes the candump capture out of the guest's serial console and checks it.

  * every output frame of docs/can_interface.md 2.2 is on the bus at its cycle, within the jitter bound;
  * every output frame passes E2E (CRC and a counter that advances by one: nothing lost or repeated);
  * each injected bad frame shows in the next MUE_Diagnostics frames with its code (wrong CRC and stale
    counter: E2E error, SNA: invalid content), while the inputs read OK before the first injection;
  * the Valid estimates are within the scenario's accuracy bound of the simulator's truth;
  * the estimates are those of offline replays (mu_ecu --replay) of the same traffic (the scenario log as
    canplayer sent it, and the bad frames) at some tick phase.
Bounds are fixed here, with what they were derived from; a failure prints every offending value.

usage: check_vcan_capture.py --console FILE --mu-ecu MU_ECU --log SCENARIO.log --truth TRUTH.csv
                             --injection INJECTION.json --guest-seconds N --work DIR"""

import argparse
import bisect
import csv
import json
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hil_can  # noqa: E402
import offline_replays  # noqa: E402

# The guest must finish in this long (issue 5: "the guest run stays under 2 minutes").
MAX_GUEST_SECONDS = 120
# Output timing: the ECU sends each frame on its 1 ms tick; a frame a whole tick off its cycle means a
# missed or doubled tick. Every interval between two frames of one ID must be its cycle within this bound
# (measured under -icount shift=2 with SCHED_FIFO: within +-0.1 ms).
JITTER_BOUND_US = 1000
# A diagnostics frame within this long after the injection must carry its code: one 100 ms cycle for the
# report, plus the jitter of the injecting cansend process.
REPORT_WINDOW_US = 250000
# The inputs must read OK in every MUE_Diagnostics frame between this long after the traffic starts
# (first reception of all required inputs) and the first injection.
SETTLE_US = 500000
# Accuracy of the Valid estimates against the simulator's mu_peak (mean of the four wheels), 95th
# percentile. iso21994_abs_braking offline: p95 0.042, max 0.095 (measured when the HIL was written).
ACCURACY_P95 = 0.10
# Live against offline: replays of the captured input traffic at every tick phase (offline_replays.py).
# The live ECU runs at one phase, so one of the replays must reproduce its MUE_RoadFriction frames: the
# same status and mu_peak within one step of its 0.001 resolution, in at least this fraction of the frames
# (measured: 100 % at the best phase; the same run against a calibration with 4x the filter's process
# noise: 92 %).
# The rest is left to frames whose reception jitter puts them on the other side of a tick.
MATCH_FRACTION = 0.95
MU_MATCH = 0.0015  # one step of 0.001, plus rounding
PAIRING_US = 5000  # half the 0x300 cycle

failures = []


def check(condition, message):
    print(("  ok   " if condition else "  FAIL ") + message)
    if not condition:
        failures.append(message)
    return condition


def section(console, name):
    match = re.search(r"HIL-%s-BEGIN\r?\n(.*?)HIL-%s-END" % (name, name), console, re.S)
    return match.group(1).replace("\r", "") if match else None


def percentile(values, q):
    ordered = sorted(values)
    return ordered[min(int(q * len(ordered)), len(ordered) - 1)]


def check_outputs(frames):
    print("output frames: cycle and E2E")
    for can_id, cycle in sorted(hil_can.OUTPUT_CYCLES_US.items()):
        own = [f for f in frames if f.can_id == can_id]
        if not check(len(own) >= 2, "0x%03X: %d frames on the bus" % (can_id, len(own))):
            continue
        intervals = [b.time_us - a.time_us for a, b in zip(own, own[1:])]
        late = [(i, d) for i, d in enumerate(intervals) if abs(d - cycle) > JITTER_BOUND_US]
        check(not late, "0x%03X: every interval %d us +- %d us (min %d, max %d, median %d)%s"
              % (can_id, cycle, JITTER_BOUND_US, min(intervals), max(intervals), percentile(intervals, 0.5),
                 "" if not late else "; off: %s" % late[:10]))
        bad_crc = [f.line() for f in own if len(f.data) != 8 or f.data[0] != hil_can.e2e_crc(can_id, f.data)]
        check(not bad_crc, "0x%03X: every CRC valid%s" % (can_id, "" if not bad_crc else "; bad: %s" % bad_crc[:5]))
        steps = [(hil_can.counter(b.data) - hil_can.counter(a.data)) % 15 for a, b in zip(own, own[1:])]
        wrong = [i for i, s in enumerate(steps) if s != 1]
        invalid = [f.line() for f in own if hil_can.counter(f.data) == 15]
        check(not wrong and not invalid, "0x%03X: counter advances by 1 every frame%s"
              % (can_id, "" if not wrong else "; not at %s" % wrong[:10]))


def find_injections(frames, injection):
    """(kind, capture time, injected frames) of each injection found in the capture."""
    found = []
    for item in injection:
        payloads = [bytes.fromhex(p) for p in item["payloads"]]
        matches = [f for f in frames if f.can_id == item["can_id"] and f.data in payloads]
        if not check(len(matches) >= len(payloads), "%s: injected frames seen on the bus (%d)" % (item["kind"], len(matches))):
            continue
        # A stale copy repeats a genuine frame: the copies cansend sent are the last ones with that payload.
        injected = matches[-len(payloads):]
        found.append((item["kind"], injected[0].time_us, injected))
    return found


EXPECTED_CODE = {"wrong_crc": ("WhlF", 2), "stale_counter": ("WhlR", 2), "sna": ("SAS", 3)}
REQUIRED_INPUTS = ["WhlF", "WhlR", "VDY", "SAS"]


def check_diagnostics(frames, injections, traffic_start):
    print("injected bad frames in MUE_Diagnostics")
    diagnostics = [(f.time_us, hil_can.diagnostics_codes(f.data)) for f in frames if f.can_id == hil_can.DIAGNOSTICS]
    if not injections:
        return
    first_injection = min(t for _, t, _ in injections)
    quiet = [(t, c) for t, c in diagnostics if traffic_start + SETTLE_US <= t < first_injection]
    noisy = [(t, c) for t, c in quiet if any(c[name] != 0 for name in REQUIRED_INPUTS)]
    check(quiet and not noisy, "before the first injection the required inputs read ok in all %d frames%s"
          % (len(quiet), "" if not noisy else "; not in %s" % noisy[:3]))
    for kind, time_us, _ in injections:
        field, code = EXPECTED_CODE[kind]
        window = [(t, c) for t, c in diagnostics if time_us < t <= time_us + REPORT_WINDOW_US]
        codes = [c[field] for _, c in window]
        check(code in codes, "%s at %.3f s: MUE_Rx_%s = %d (%s) within %d ms (seen %s)"
              % (kind, (time_us - traffic_start) / 1e6, field, code, hil_can.RX_CODES[code],
                 REPORT_WINDOW_US // 1000, codes))


def read_truth(path):
    times, mus = [], []
    with open(path) as truth:
        rows = csv.reader(truth)
        header = next(rows)
        columns = [header.index("mu_peak_%s [-]" % wheel) for wheel in ("FL", "FR", "RL", "RR")]
        for row in rows:
            times.append(float(row[0]))
            mus.append(sum(float(row[c]) for c in columns) / 4.0)
    return times, mus


def estimates(frames):
    return [(f.time_us,) + hil_can.road_friction(f.data) for f in frames if f.can_id == hil_can.ROAD_FRICTION]


def check_accuracy(live, live_to_log_us, truth):
    print("estimates against the truth")
    times, mus = truth
    errors = []
    for time_us, status, mu in live:
        if status == hil_can.STATUS_VALID and mu is not None:
            t = (time_us + live_to_log_us) / 1e6
            i = min(bisect.bisect_left(times, t), len(times) - 1)
            errors.append(abs(mu - mus[i]))
    if check(errors, "%d Valid estimates" % len(errors)):
        check(percentile(errors, 0.95) <= ACCURACY_P95, "p95 |mu - truth| %.3f <= %.3f (median %.3f, max %.3f)"
              % (percentile(errors, 0.95), ACCURACY_P95, percentile(errors, 0.5), max(errors)))


def nearest(estimates_list, times, time_us):
    i = bisect.bisect_left(times, time_us)
    near = [j for j in (i - 1, i) if 0 <= j < len(times)]
    j = min(near, key=lambda k: abs(times[k] - time_us))
    return estimates_list[j] if abs(times[j] - time_us) <= PAIRING_US else None


def matches(live_estimate, offline_estimate):
    _, status, mu = live_estimate
    _, offline_status, offline_mu = offline_estimate
    if status != offline_status or (mu is None) != (offline_mu is None):
        return False
    return mu is None or abs(mu - offline_mu) <= MU_MATCH


def check_against_offline(live, offline_runs):
    print("live against offline replays of the captured traffic at every tick phase (%d)" % len(offline_runs))
    best = None
    for phase, run in zip(offline_replays.SHIFTS_US, offline_runs):
        times = [t for t, _, _ in run]
        pairs = [(e, nearest(run, times, e[0])) for e in live]
        pairs = [(e, o) for e, o in pairs if o is not None]
        mismatches = [(round((e[0] - live[0][0]) / 1e6, 3), e[1:], o[1:]) for e, o in pairs if not matches(e, o)]
        if best is None or len(pairs) - len(mismatches) > best[1] - len(best[2]):
            best = (phase, len(pairs), mismatches)
    phase, paired, mismatches = best
    if check(paired >= len(live) // 2, "%d of %d live 0x300 frames paired at the best phase (%d us)"
             % (paired, len(live), phase)):
        check(paired - len(mismatches) >= MATCH_FRACTION * paired,
              "offline at phase %d us reproduces %d of %d frames (>= %.0f %%): same status, mu within %.4f%s"
              % (phase, paired - len(mismatches), paired, 100 * MATCH_FRACTION, MU_MATCH,
                 "" if not mismatches else "; differ (s, live, offline): %s" % mismatches[:6]))


# An identifier outside docs/can_interface.md 2, which the ECU ignores: it only starts the offline clock.
START_MARKER_ID = 0x7FF


def offline_traffic(frames, ecu_start_us):
    """The input frames the live ECU received, and a frame it ignores at its start, so that the offline ECU
    also starts that long before the traffic (the start-up rules count from the ECU's first tick)."""
    inputs = [f for f in frames if f.can_id in hil_can.INPUT_IDS]
    return [hil_can.Frame(ecu_start_us, "can0", START_MARKER_ID, bytes(8))] + inputs


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--console", required=True)
    parser.add_argument("--mu-ecu", required=True)
    parser.add_argument("--log", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--truth", required=True)
    parser.add_argument("--injection", required=True)
    parser.add_argument("--guest-seconds", type=int, required=True)
    args = parser.parse_args()
    hil_can.self_test()

    with open(args.console, errors="replace") as console_file:
        console = console_file.read()
    print("guest")
    check(args.guest_seconds < MAX_GUEST_SECONDS, "guest run %d s < %d s" % (args.guest_seconds, MAX_GUEST_SECONDS))
    check("HIL: mu_ecu exit 0" in console, "mu_ecu --can vcan0 ran to its end with exit status 0")
    capture = section(console, "CAPTURE")
    ecu = section(console, "ECU")
    if not check(capture is not None and ecu is not None, "capture and ECU log found between their markers"):
        return 1
    lines = [line for line in capture.split("\n") if line.strip()]
    frames = [hil_can.parse_line(line) for line in lines]
    check(all(frames), "all %d capture lines are candump -L lines" % len(lines))
    frames = [f for f in frames if f is not None]
    status_lines = [line for line in ecu.split("\n") if line.startswith("mu_ecu t ")]
    check(len(status_lines) >= 3, "%d status lines from mu_ecu" % len(status_lines))

    with open(args.injection) as injection_file:
        injection = json.load(injection_file)
    print("injected bad frames on the bus")
    injections = find_injections(frames, injection)
    injected = {id(f) for _, _, injected_frames in injections for f in injected_frames}
    inputs = [f for f in frames if f.can_id in hil_can.INPUT_IDS and id(f) not in injected]
    if not check(inputs, "scenario traffic in the capture"):
        return 1
    traffic_start = inputs[0].time_us
    # canplayer sends the log's first frame first: it maps capture time onto log time.
    live_to_log_us = hil_can.read_log(args.log)[0].time_us - traffic_start

    scenario = hil_can.read_log(args.log)
    check([(f.can_id, f.data) for f in inputs] == [(f.can_id, f.data) for f in scenario],
          "the capture holds the %d frames of the scenario log, in order (%d captured)" % (len(scenario), len(inputs)))
    lag = [c.time_us - traffic_start - (l.time_us - scenario[0].time_us) for c, l in zip(inputs, scenario)]
    print("       canplayer timing against the log: %.1f .. %.1f ms" % (min(lag) / 1e3, max(lag) / 1e3))

    check_outputs(frames)
    check_diagnostics(frames, injections, traffic_start)
    live = estimates(frames)
    check_accuracy(live, live_to_log_us, read_truth(args.truth))
    # The first MUE_RoadFriction goes out one tick after the ECU's first tick (its task offset).
    ecu_start_us = min(f.time_us for f in frames if f.can_id == hil_can.ROAD_FRICTION) - 1000
    offline_runs = offline_replays.replay_at_every_phase(args.mu_ecu, offline_traffic(frames, ecu_start_us),
                                                         os.path.join(args.work, "offline"))
    check_against_offline(live, [estimates(run) for run in offline_runs])
    if status_lines:
        print("last mu_ecu status: " + status_lines[-1])
    print("HIL %s (%d failed checks)" % ("PASSED" if not failures else "FAILED", len(failures)))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
