#!/usr/bin/env python3
"""Line up an `mu_ecu --trace` CSV with the plant's truth CSV (mu_sim's *_truth.csv) and print, every
STEP seconds, what the estimator believed against what was true: the estimate and its band, the error
of the pre-estimated v_x and v_y, the same after the friction filter's velocity-error states, the slips
of two wheels and the excitation. It names the input or model term that is wrong before anyone tunes.

usage: trace_vs_truth.py TRACE.csv TRUTH.csv [--step SECONDS] [--latency SECONDS]
  --latency: age of the frames the estimator saw (default 0.015 s), applied to the truth's kinematics
"""
import argparse
import bisect
import csv
import sys


def read_truth(path):
    with open(path, newline="") as file:
        rows = list(csv.reader(file))
    names = [column.split(" ")[0] for column in rows[0]]  # "vx [m/s]" -> "vx"
    columns = {name: [float(row[i]) for row in rows[1:]] for i, name in enumerate(names)}
    return columns


def at(truth, name, time):
    """Linear interpolation of a truth column at `time` (clamped to the log)."""
    times = truth["time"]
    i = min(max(bisect.bisect_left(times, time), 1), len(times) - 1)
    weight = min(max((time - times[i - 1]) / (times[i] - times[i - 1]), 0.0), 1.0)
    return truth[name][i - 1] * (1.0 - weight) + truth[name][i] * weight


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trace")
    parser.add_argument("truth")
    parser.add_argument("--step", type=float, default=1.0, help="seconds between printed rows")
    parser.add_argument("--latency", type=float, default=0.015, help="age of the estimator's inputs [s]")
    args = parser.parse_args()
    truth = read_truth(args.truth)
    with open(args.trace, newline="") as file:
        trace = list(csv.DictReader(file))
    if not trace:
        sys.exit(f"trace_vs_truth: {args.trace} has no estimator steps")
    print("time  status      mu [lower upper]      true | vx err  +dvx | vy err  +dvy | kappa FL est/true"
          "      kappa RL est/true | excitation")
    next_time = 0.0
    for row in trace:
        t = float(row["time"])
        if t < next_time:
            continue
        next_time = t + args.step
        seen = t - args.latency
        value = lambda key: float(row[key])
        vx_err = value("vx") - at(truth, "vx", seen)
        vy_err = value("vy") - at(truth, "vy", seen)
        print(f"{t:6.2f} {row['status']:10s} {value('mu_peak'):.3f} [{value('mu_lower'):.3f} "
              f"{value('mu_upper'):.3f}] {at(truth, 'mu_peak_FL', t):.2f} | {vx_err:+.3f} "
              f"{vx_err + value('dvx'):+.3f} | {vy_err:+.3f} {vy_err + value('dvy'):+.3f} | "
              f"{value('kappa_FL'):+.4f}/{at(truth, 'kappa_FL', seen):+.4f} "
              f"{value('kappa_RL'):+.4f}/{at(truth, 'kappa_RL', seen):+.4f} | {value('excitation'):.2f}")


if __name__ == "__main__":
    main()
