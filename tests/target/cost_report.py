#!/usr/bin/env python3
"""Instructions per estimator step and per 10 ms cycle on the target, from mu_fw_replay's cost files.

Each cost line is "<tick> <timer counts of the tick> <timer counts of the estimator step, 0 if none>", the
timer running at 25 MHz. Under QEMU -icount shift=0 an instruction takes 1 ns, so one count is 40
instructions (docs/background.md 7.3). A cycle is the 10 ms from one estimator tick to the next: every
task of the ECU (reception drain every tick, the estimator, the five output frames, diagnostics) runs in
it.

Prints the figures; --json writes them; --step-limit and --cycle-limit make the run fail above them.
"""
import argparse
import json
import pathlib
import statistics
import sys

INSTRUCTIONS_PER_COUNT = 40
CYCLE_TICKS = 10


def read_cost(path):
    rows = []
    with open(path) as cost:
        for number, line in enumerate(cost, 1):
            fields = line.split()
            if len(fields) != 3 or not all(field.isdigit() for field in fields):
                sys.exit(f"cost_report: {path}:{number}: expected '<tick> <counts> <counts>', got {line!r}")
            rows.append(tuple(int(field) for field in fields))
    if not rows:
        sys.exit(f"cost_report: {path} is empty")
    return rows


def summarise(rows):
    steps = [step * INSTRUCTIONS_PER_COUNT for _, _, step in rows if step]
    ticks = [counts * INSTRUCTIONS_PER_COUNT for _, counts, _ in rows]
    first_step = next((index for index, row in enumerate(rows) if row[2]), 0)
    cycles = [sum(ticks[start:start + CYCLE_TICKS]) for start in range(first_step, len(ticks) - CYCLE_TICKS + 1,
                                                                        CYCLE_TICKS)]
    if not steps or not cycles:
        sys.exit("cost_report: no estimator step in the cost file")
    return {
        "steps": len(steps),
        "step_median": statistics.median(steps),
        "step_max": max(steps),
        "cycles": len(cycles),
        "cycle_median": statistics.median(cycles),
        "cycle_max": max(cycles),
        "tick_max": max(ticks),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("cost_files", nargs="+", type=pathlib.Path)
    parser.add_argument("--json", type=pathlib.Path)
    parser.add_argument("--step-limit", type=int, help="fail if an estimator step takes more instructions")
    parser.add_argument("--cycle-limit", type=int, help="fail if a 10 ms cycle takes more instructions")
    args = parser.parse_args()

    results = {}
    print("| log | steps | step median | step max | 10 ms cycle median | cycle max | tick max |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for path in args.cost_files:
        figures = summarise(read_cost(path))
        results[path.stem] = figures
        print(f"| {path.stem} | {figures['steps']} | {figures['step_median']:.0f} | {figures['step_max']} | "
              f"{figures['cycle_median']:.0f} | {figures['cycle_max']} | {figures['tick_max']} |")
    worst_step = max(figures["step_max"] for figures in results.values())
    worst_cycle = max(figures["cycle_max"] for figures in results.values())
    print(f"cost_report: instructions (QEMU -icount shift=0): estimator step max {worst_step}, "
          f"10 ms cycle max {worst_cycle}")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    failures = []
    if args.step_limit is not None and worst_step > args.step_limit:
        failures.append(f"estimator step {worst_step} instructions > limit {args.step_limit}")
    if args.cycle_limit is not None and worst_cycle > args.cycle_limit:
        failures.append(f"10 ms cycle {worst_cycle} instructions > limit {args.cycle_limit}")
    for failure in failures:
        print(f"cost_report: FAIL {failure}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
