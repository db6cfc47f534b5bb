#!/usr/bin/env python3
"""Bounded random mutation fuzzer through the whole ECU (issue 11): good logs from truth-carrying scenarios
are mutated in a random window, replayed through `mu_ecu --replay` and scored by `mu_eval` against the
truth. Every case must hold these properties:

  * the replay ends within --case-timeout seconds with exit status 0 (malformed lines are skipped, not
    fatal);
  * every output frame keeps its cycle for the whole log and its E2E protection (mu_eval: frame counts,
    e2e_errors, malformed_lines of the ECU's output);
  * no Valid frame is further than 0.1 from the truth (mu_eval's false Valid), before, during or after the
    fault: a fault may take Valid away, never make it wrong. The unmutated logs are checked the same way.

Mutations (one kind per case, on a random non-empty set of input frames, in a window of 10 ms to 1.5 s):
drop the frames; flip one random payload bit (a CRC error); repeat the previous payload of the frame (a
stale counter); freeze the first payload of the window (a stuck sender); replace a signal byte and
re-protect the frame (implausible content that passes E2E); duplicate every line; delay lines by up to
5 ms (reordering); insert malformed text lines. Deterministic for a given --seed. Prints one line per
failing case and the counts (cases, crashes, hangs, frame or E2E faults, wrong Valid).
"""
import argparse
import csv
import pathlib
import random
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "hil"))
from hil_can import INPUT_IDS, OUTPUT_CYCLES_US, Frame, e2e_crc, parse_line  # noqa: E402  (the tests' one reading of the contract)

KINDS = ["drop", "bitflip", "repeat", "freeze", "content", "duplicate", "delay", "garbage"]

def mutate(lines, rng, duration):
    """The mutated log and a description of the mutation."""
    kind = rng.choice(KINDS)
    ids = set(rng.sample(sorted(INPUT_IDS), rng.randint(1, 3)))
    start = rng.uniform(0.2, 0.7) * duration
    length = 10 ** rng.uniform(-2.0, 0.18)  # 10 ms .. 1.5 s, log-uniform
    end = start + length
    previous = {}
    frozen = {}
    out = []
    for line in lines:
        frame = parse_line(line)
        if frame is None:
            out.append(line)
            continue
        t = frame.time_us * 1e-6
        if not (start <= t < end and frame.can_id in ids):
            previous[frame.can_id] = frame.data
            out.append(line)
            continue
        data = bytearray(frame.data)
        if kind == "drop":
            continue
        if kind == "bitflip":
            data[rng.randrange(len(data))] ^= 1 << rng.randrange(8)
        elif kind == "repeat" and frame.can_id in previous:
            data = bytearray(previous[frame.can_id])
        elif kind == "freeze":
            data = bytearray(frozen.setdefault(frame.can_id, frame.data))
        elif kind == "content":
            data[rng.randrange(2, len(data))] = rng.randrange(256)
            data[0] = e2e_crc(frame.can_id, data)
        elif kind == "duplicate":
            out.append(line)
        elif kind == "delay":
            frame.time_us += rng.randrange(5000)
        elif kind == "garbage":
            out.append(rng.choice(["garbage", "(1.0) can0", "(x) can0 0B0#00", f"({t:.6f}) can0 {frame.can_id:03X}#0"]))
        previous[frame.can_id] = bytes(data)
        out.append(Frame(frame.time_us, frame.interface, frame.can_id, bytes(data)).line())
    return out, f"{kind} {','.join(f'{i:03X}' for i in sorted(ids))} {start:.3f}..{end:.3f} s"


def run(command, timeout):
    started = time.monotonic()
    # One pipe for both streams: a tool's buffered stdout may be flushed in the middle of a UTF-8
    # character with a stderr line in between (mu_eval's table has en dashes), so decode leniently.
    try:
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                errors="backslashreplace", timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, timeout
    return result, time.monotonic() - started


def check_row(row, failures, name):
    duration = float(row["duration_s"])
    for can_id, cycle_us in OUTPUT_CYCLES_US.items():
        column = f"frames_0x{can_id:03x}"
        if int(row[column]) < int(duration * 1e6 / cycle_us):
            failures["frames"].append(f"{name}: {row[column]} frames 0x{can_id:03x}")
    if int(row["e2e_errors"]) != 0 or int(row["malformed_lines"]) != 0:
        failures["frames"].append(f"{name}: e2e_errors {row['e2e_errors']}, malformed {row['malformed_lines']}")
    if row["false_valid"] not in ("nan", "") and float(row["false_valid"]) > 0.0:
        failures["wrong_valid"].append(
            f"{name}: Valid {100 * float(row['availability']):.1f} % of the log, "
            f"{100 * float(row['false_valid']):.1f} % of it > 0.1 from the truth (max error {row['max_error']})")


def add_common_arguments(parser):
    """The tools, scenarios and work directory of the robust suite's scripts."""
    for tool in ("mu-sim", "mu-ecu", "mu-eval"):
        parser.add_argument(f"--{tool}", required=True, type=pathlib.Path)
    parser.add_argument("--scenario", action="append", required=True, type=pathlib.Path,
                        help="scenario JSON (repeatable)")
    parser.add_argument("--work", required=True, type=pathlib.Path)


def good_log(args, scenario):
    """The scenario simulated without faults: its truth CSV, its log lines and the time of its last frame
    [us]."""
    result, _ = run([args.mu_sim, scenario, "--road-mode", "consistent", "--no-faults", "--out-dir", args.work], 300)
    if result is None or result.returncode != 0:
        sys.exit(f"FAIL: mu_sim {scenario}: {result.stdout if result else 'timed out'}")
    stem = f"{scenario.stem}_consistent"
    lines = (args.work / f"{stem}.log").read_text().splitlines()
    return args.work / f"{stem}_truth.csv", lines, max(f.time_us for f in map(parse_line, lines) if f)


def evaluate(args, eval_args):
    """mu_eval's rows for the replayed logs."""
    result, _ = run([args.mu_eval, "--out-dir", args.work / "eval", "--no-plots"] + eval_args, 1800)
    if result is None or result.returncode != 0:
        sys.exit(f"FAIL: mu_eval: {result.stdout[-2000:] if result else 'timed out'}")
    return list(csv.DictReader(open(args.work / "eval" / "results.csv", newline="")))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_common_arguments(parser)
    parser.add_argument("--cases", type=int, default=200)
    parser.add_argument("--seed", type=int, default=20261220)
    parser.add_argument("--case-timeout", type=float, default=60.0, help="seconds per replay")
    args = parser.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    failures = {"crash": [], "hang": [], "frames": [], "wrong_valid": []}

    bases = []
    for scenario in args.scenario:
        truth, lines, end_us = good_log(args, scenario)
        bases.append((scenario.stem, truth, lines, end_us * 1e-6))

    rng = random.Random(args.seed)
    evaluations = []
    cases = [(name, truth, lines, "unmutated") for name, truth, lines, _ in bases]
    for index in range(args.cases):
        name, truth, lines, duration = rng.choice(bases)
        mutated, what = mutate(lines, rng, duration)
        cases.append((name, truth, mutated, what))
    for index, (name, truth, lines, what) in enumerate(cases):
        case = f"case{index:04d}_{name}"
        log_in = args.work / f"{case}.log"
        log_out = args.work / f"{case}_ecu.log"
        log_in.write_text("\n".join(lines) + "\n")
        result, seconds = run([args.mu_ecu, "--replay", log_in, "--out", log_out, "--quiet"], args.case_timeout)
        label = f"{case} ({what})"
        if result is None:
            failures["hang"].append(f"{label}: no end within {args.case_timeout:.0f} s")
        elif result.returncode != 0:
            failures["crash"].append(f"{label}: exit {result.returncode}: {result.stdout.strip()[-300:]}")
        else:
            evaluations.append((case, truth, log_out, label))
        if (index + 1) % 50 == 0:
            print(f"[{index + 1}/{len(cases)}] replayed", flush=True)

    eval_args = []
    for case, truth, log_out, _ in evaluations:
        eval_args += ["--truth", truth, "--log", log_out, "--estimator", "ecu", "--scenario", case,
                      "--road-mode", "consistent"]
    labels = {case: label for case, _, _, label in evaluations}
    for row in evaluate(args, eval_args):
        check_row(row, failures, labels[row["scenario"]])

    for kind, items in failures.items():
        for item in items:
            print(f"FAIL ({kind}): {item}")
    print(f"mutation fuzz: {len(cases)} logs ({len(bases)} unmutated, {args.cases} mutated, seed {args.seed}): "
          f"{len(failures['crash'])} crashes, {len(failures['hang'])} hangs, "
          f"{len(failures['frames'])} with frame or E2E faults, {len(failures['wrong_valid'])} with a wrong Valid")
    return 1 if any(failures.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
