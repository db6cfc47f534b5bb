#!/usr/bin/env python3
"""HIL test of the Cortex-M image: scenario logs replayed on the target under QEMU, against the host build.

Per scenario: mu_sim makes the vehicle's CAN log; `mu_ecu --replay` runs the host build on it; the target
image mu_fw_replay runs under qemu-system-arm with semihosting (reads the same log from this host, writes
its output log and one cost line per tick); compare_outputs.py checks the two outputs frame by frame; and
mu_eval scores both against the truth, which must agree (the same estimator on two CPUs).

QEMU runs with -icount shift=0: deterministic virtual time, one instruction per nanosecond, so the cost
lines (25 MHz timer counts) convert to instructions at 40 per count. cost_report.py summarises them.
"""
import argparse
import csv
import pathlib
import shutil
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import compare_outputs  # noqa: E402  (the comparison of the two output logs)

# mu_eval figures that must agree between the host and the target scoring of one scenario.
SCORE_COLUMNS = ("availability", "rmse", "false_valid")
SCORE_TOLERANCE = 0.005


def run(command, timeout, cwd=None):
    started = time.monotonic()
    result = subprocess.run([str(part) for part in command], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, timeout=timeout, check=False, cwd=cwd)
    if result.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, command))} exited {result.returncode}:\n{result.stdout}")
    return result.stdout, time.monotonic() - started


def qemu_replay(args, log, output, cost):
    # File names relative to the work directory, QEMU's working directory: the target's command line is
    # bounded, and semihosting paths are opened relative to QEMU's directory.
    names = [path.relative_to(args.work) for path in (log, output, cost)]
    semihosting = ",".join(["enable=on", "target=native", "arg=mu_fw_replay"] + [f"arg={name}" for name in names])
    command = [args.qemu, "-M", args.machine, "-nographic", "-monitor", "none", "-serial", "null",
               "-icount", "shift=0,align=off,sleep=off", "-semihosting-config", semihosting, "-kernel", args.image]
    text, seconds = run(command, args.qemu_timeout, cwd=args.work)
    return text.strip(), seconds


def compare(args, host_log, target_log):
    factors = compare_outputs.signal_factors(args.dbc)
    reference = compare_outputs.decode(args.mu_decode, host_log)
    candidate = compare_outputs.decode(args.mu_decode, target_log)
    comparison = compare_outputs.Comparison(args.mu_tolerance, factors)
    for index, (left, right) in enumerate(zip(reference, candidate)):
        if not comparison.frame(index, left, right):
            break
    if len(reference) != len(candidate):
        comparison.failures.append(f"{len(reference)} frames on the host, {len(candidate)} on the target")
    return len(reference), comparison


def score(args, runs, out_dir):
    eval_args = []
    for truth, log, estimator in runs:
        eval_args += ["--truth", truth, "--log", log, "--estimator", estimator]
    text, _ = run([args.mu_eval, "--out-dir", out_dir, "--no-plots"] + eval_args, 600)
    with open(out_dir / "results.csv", newline="") as results:
        return text, list(csv.DictReader(results))


def check_scores(rows, failures):
    by_key = {(row["scenario"], row["estimator"]): row for row in rows}
    for (scenario, estimator), host in sorted(by_key.items()):
        if estimator != "host":
            continue
        target = by_key.get((scenario, "target"))
        if target is None:
            failures.append(f"{scenario}: mu_eval has no target row")
            continue
        for column in SCORE_COLUMNS:
            left, right = float(host[column] or "nan"), float(target[column] or "nan")
            same = (left != left and right != right) or abs(left - right) <= SCORE_TOLERANCE
            if not same:
                failures.append(f"{scenario}: mu_eval {column} host {left:.4f} target {right:.4f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for tool in ("mu-sim", "mu-ecu", "mu-eval", "mu-decode", "qemu", "image", "dbc"):
        parser.add_argument(f"--{tool}", required=True, type=pathlib.Path)
    parser.add_argument("--machine", required=True)
    parser.add_argument("--work", required=True, type=pathlib.Path)
    parser.add_argument("--mu-tolerance", type=float, default=0.005)
    parser.add_argument("--qemu-timeout", type=float, default=900)
    parser.add_argument("scenarios", nargs="+", type=pathlib.Path)
    args = parser.parse_args()
    args.work = args.work.resolve()
    for tool in (args.mu_sim, args.mu_ecu, args.mu_eval, args.mu_decode):
        if not tool.exists():
            sys.exit(f"FAIL: {tool} is missing: the target HIL test uses the host tools (build the host preset first)")
    if args.work.exists():
        shutil.rmtree(args.work)
    args.work.mkdir(parents=True)

    failures = []
    runs = []
    for index, scenario in enumerate(args.scenarios, 1):
        stem = f"{scenario.stem}_consistent"
        print(f"[{index}/{len(args.scenarios)}] {scenario.stem}: simulate, replay on the host, replay on "
              f"{args.machine}", flush=True)
        run([args.mu_sim, scenario, "--road-mode", "consistent", "--out-dir", args.work], 300)
        log = args.work / f"{stem}.log"
        host_log = args.work / f"{stem}_host.log"
        target_log = args.work / f"{stem}_target.log"
        run([args.mu_ecu, "--replay", log, "--out", host_log, "--quiet"], 300)
        summary, seconds = qemu_replay(args, log, target_log, args.work / f"{stem}_cost.txt")
        print(f"    {summary.splitlines()[-1] if summary else '(no output)'} [{seconds:.1f} s in QEMU]", flush=True)
        frames, comparison = compare(args, host_log, target_log)
        print(f"    {frames} frames compared; max |mu difference| {comparison.max_mu_difference:.4f}; "
              f"{len(comparison.failures)} mismatches", flush=True)
        failures += [f"{scenario.stem}: {failure}" for failure in comparison.failures[:10]]
        truth = args.work / f"{stem}_truth.csv"
        runs += [(truth, host_log, "host"), (truth, target_log, "target")]

    text, rows = score(args, runs, args.work / "eval")
    print(text.strip())
    check_scores(rows, failures)
    for failure in failures:
        print("FAIL:", failure)
    print(f"target HIL: {len(args.scenarios)} scenarios on {args.machine}, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
