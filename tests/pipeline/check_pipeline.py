#!/usr/bin/env python3
"""The whole host pipeline on every scenario of the library (road mode "consistent"): mu_sim makes the
vehicle's CAN log, mu_ecu --replay runs the firmware on it, mu_eval scores the output against the truth.

Checks per scenario: every output frame at its cycle for the whole log, no E2E error and no malformed line
in the ECU's output, and the accuracy figures against the results measured on 2026-12-20 (README "Results on
the simulated scenarios"): availability at most 0.05 below, RMSE while Valid at most 0.01 above, and the time
with a false Valid (|error| > 0.05 while Valid, as a share of the whole log) at most 0.005 above. A scenario
measured never Valid must stay never Valid. These pin the estimator as it is, misses included (README marks
them against the product's targets); change them only together with a reviewed change of the results.
"""
import argparse
import csv
import math
import pathlib
import subprocess
import sys

# scenario: (measured availability, measured RMSE while Valid, measured false-Valid share); None = never Valid
MEASURED = {
    "highway_cruise_10min": None,
    "iso14512_split_mu_braking": None,
    "iso21994_abs_braking": (0.709, 0.010, 0.000),
    "iso3888_2_double_lane_change": None,
    "iso4138_steady_circle": (0.084, 0.005, 0.000),
    "iso7401_step_steer": (0.387, 0.004, 0.000),
    "iso7975_braking_in_turn": (0.013, 0.025, 0.000),
    "low_speed_manoeuvring": None,
    "mu_step_dry_wet_snow_ice": (0.181, 0.008, 0.000),
    "paper_circle_braking": None,
    "paper_half_circle_33m": None,
    "paper_straight_35kph": (0.007, 0.043, 0.000),
    "paper_straight_braking": None,
}
CYCLES_MS = {"0x300": 10, "0x301": 20, "0x302": 20, "0x303": 20, "0x310": 100}


def run(command):
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, command))} exited {result.returncode}:\n{result.stdout}")


def check_row(row, failures):
    name = row["scenario"]
    duration = float(row["duration_s"])
    for frame, cycle_ms in CYCLES_MS.items():
        expected = int(duration * 1000 / cycle_ms)
        got = int(row[f"frames_{frame}"])
        if got < expected:
            failures.append(f"{name}: {got} frames {frame}, expected at least {expected}")
    for column in ("e2e_errors", "malformed_lines"):
        if int(row[column]) != 0:
            failures.append(f"{name}: {column} = {row[column]}")
    availability = float(row["availability"])
    measured = MEASURED[name]
    if measured is None:
        if availability > 0.0:
            failures.append(f"{name}: Valid {availability:.3f} of the time, measured never")
        return
    availability_ref, rmse_ref, false_valid_ref = measured
    rmse = float(row["rmse"])
    false_valid = float(row["false_valid"])
    if availability < availability_ref - 0.05:
        failures.append(f"{name}: availability {availability:.3f} < {availability_ref - 0.05:.3f}")
    if not (rmse <= rmse_ref + 0.01):
        failures.append(f"{name}: RMSE {rmse:.3f} > {rmse_ref + 0.01:.3f}")
    false_valid_time = availability * false_valid
    false_valid_time_ref = availability_ref * false_valid_ref
    if not (false_valid_time <= false_valid_time_ref + 0.005):
        failures.append(f"{name}: false Valid {100 * false_valid_time:.2f} % of the log > "
                        f"{100 * (false_valid_time_ref + 0.005):.2f} %")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    for tool in ("mu-sim", "mu-ecu", "mu-eval"):
        parser.add_argument(f"--{tool}", required=True, type=pathlib.Path)
    parser.add_argument("--scenarios", required=True, type=pathlib.Path)
    parser.add_argument("--work", required=True, type=pathlib.Path)
    args = parser.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    files = sorted(args.scenarios.glob("*.json"))
    if sorted(f.stem for f in files) != sorted(MEASURED):
        sys.exit(f"FAIL: scenario library {sorted(f.stem for f in files)} differs from MEASURED")
    eval_args = []
    for index, scenario in enumerate(files, 1):
        stem = f"{scenario.stem}_consistent"
        print(f"[{index}/{len(files)}] {scenario.stem}", flush=True)
        run([args.mu_sim, scenario, "--road-mode", "consistent", "--out-dir", args.work])
        ecu_log = args.work / f"{stem}_ecu.log"
        run([args.mu_ecu, "--replay", args.work / f"{stem}.log", "--out", ecu_log, "--quiet"])
        eval_args += ["--truth", args.work / f"{stem}_truth.csv", "--log", ecu_log, "--estimator", "ecu"]
    run([args.mu_eval, "--out-dir", args.work / "eval", "--no-plots"] + eval_args)
    failures = []
    rows = list(csv.DictReader(open(args.work / "eval" / "results.csv", newline="")))
    if sorted(r["scenario"] for r in rows) != sorted(MEASURED):
        failures.append("results.csv does not have one row per scenario")
    for row in rows:
        check_row(row, failures)
    for failure in failures:
        print("FAIL:", failure)
    print(f"pipeline: {len(rows)} scenarios, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
