#!/usr/bin/env python3
"""Compares two output logs of the ECU (candump -L) frame by frame, decoded with mu_decode.

The target HIL test runs the same scenario log through the host build (`mu_ecu --replay`) and the Cortex-M4F
image under QEMU, and the two outputs must agree:
  * the same frames at the same cycles: identical (time, ID) sequences and E2E verdicts;
  * mu within --mu-tolerance: every signal with "Mu" in its name (MUE_MuPeak, MUE_MuX_FL, ...);
  * the same statuses: every discrete signal (status, source, road class, RX codes, counters, resets and
    overruns) equal, and a signal SNA in one log is SNA in the other.
Float results may differ in the last bits between x86-64 and the Cortex-M4F (another libm, another
instruction order), hence the tolerance. The logs carry encoded values: two estimates within the tolerance
can round to neighbouring raw codes, so a decoded difference of up to tolerance + one raw step (the
signal's factor, from the DBC) is what "within the tolerance" allows; more is a mismatch. Not compared: the CRCs (they follow from the contents) and the
execution-time signals MUE_CpuLoadMax/MUE_StepTimeMax, which measure the CPU the ECU runs on. The remaining
continuous signals (excitation, optimal slip) are reported with their largest difference.
"""

import argparse
import re
import subprocess
import sys

IGNORED = re.compile(r"_CRC$|^MUE_CpuLoadMax$|^MUE_StepTimeMax$")
MU_SIGNAL = re.compile(r"Mu")
CONTINUOUS = re.compile(r"^MUE_Excitation$|^MUE_OptSlip_")
NUMBER = re.compile(r"^(-?[0-9.]+)")


def decode(decoder, path):
    """Returns a list of (time, id, name, e2e, {signal: text}) for every frame of the log."""
    result = subprocess.run([decoder, "--strict", path], capture_output=True, text=True, check=False)
    if result.returncode != 0:
        sys.exit(f"compare_outputs: {decoder} failed on {path}: {result.stderr.strip()}")
    frames = []
    for number, line in enumerate(result.stdout.splitlines(), 1):
        fields = line.split()
        if len(fields) < 4:
            sys.exit(f"compare_outputs: {path}: decoder line {number} unexpected: {line!r}")
        time, frame_id, name, e2e = fields[:4]
        signals = {}
        # Values may carry a unit after a space ("MUE_Excitation=4 %"): a token without '=' is a unit.
        for token in fields[4:]:
            if "=" in token:
                key, value = token.split("=", 1)
                signals[key] = value
        frames.append((time, frame_id, name, e2e, signals))
    return frames


def signal_factors(dbc_path):
    """The factor (one raw step in physical units) of every signal in the DBC."""
    factors = {}
    pattern = re.compile(r"^\s*SG_\s+(\w+)\s*(?:\w+\s*)?:\s*\d+\|\d+@[01][+-]\s*\(([^,]+),")
    with open(dbc_path, encoding="cp1252") as dbc:
        for line in dbc:
            match = pattern.match(line)
            if match:
                factors[match.group(1)] = abs(float(match.group(2)))
    if not factors:
        sys.exit(f"compare_outputs: no signals found in {dbc_path}")
    return factors


def value_of(text):
    match = NUMBER.match(text)
    return float(match.group(1)) if match else None


class Comparison:
    def __init__(self, mu_tolerance, factors):
        self.mu_tolerance = mu_tolerance
        self.factors = factors
        self.failures = []
        self.max_mu_difference = 0.0
        self.max_continuous = {}

    def fail(self, index, frame, message):
        self.failures.append(f"frame {index + 1} ({frame[0]} s, {frame[1]} {frame[2]}): {message}")

    def signal(self, index, frame, key, reference, candidate):
        if IGNORED.search(key):
            return
        if (reference == "SNA") != (candidate == "SNA"):
            self.fail(index, frame, f"{key} is {reference} on the reference, {candidate} on the candidate")
            return
        if reference == "SNA":
            return
        if MU_SIGNAL.search(key) or CONTINUOUS.search(key):
            difference = abs(value_of(reference) - value_of(candidate))
            if MU_SIGNAL.search(key):
                self.max_mu_difference = max(self.max_mu_difference, difference)
                # The small margin absorbs the decimal printing of the decoded values.
                allowed = self.mu_tolerance + self.factors.get(key, 0.0) + 1e-9
                if difference > allowed:
                    self.fail(index, frame, f"{key} {reference} vs {candidate} (|diff| {difference:.4f})")
            else:
                self.max_continuous[key] = max(self.max_continuous.get(key, 0.0), difference)
            return
        if reference != candidate:
            self.fail(index, frame, f"{key} {reference} vs {candidate}")

    def frame(self, index, reference, candidate):
        if reference[:3] != candidate[:3]:
            self.fail(index, reference, f"candidate has {candidate[0]} s {candidate[1]} here")
            return False
        if reference[3] != candidate[3]:
            self.fail(index, reference, f"E2E {reference[3]} vs {candidate[3]}")
        for key in sorted(set(reference[4]) | set(candidate[4])):
            self.signal(index, reference, key, reference[4].get(key, "missing"), candidate[4].get(key, "missing"))
        return True


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--decoder", required=True, help="path of mu_decode")
    parser.add_argument("--reference", required=True, help="output log of the host build")
    parser.add_argument("--candidate", required=True, help="output log of the target image")
    parser.add_argument("--dbc", required=True, help="the CAN matrix (for the signals' raw steps)")
    parser.add_argument("--mu-tolerance", type=float, default=0.005)
    parser.add_argument("--max-failures", type=int, default=10, help="failures printed")
    args = parser.parse_args()

    reference = decode(args.decoder, args.reference)
    candidate = decode(args.decoder, args.candidate)
    comparison = Comparison(args.mu_tolerance, signal_factors(args.dbc))
    for index, (left, right) in enumerate(zip(reference, candidate)):
        if not comparison.frame(index, left, right):
            break  # after a timing mismatch every later frame would be reported too
    if len(reference) != len(candidate):
        comparison.failures.append(f"{len(reference)} frames on the reference, {len(candidate)} on the candidate")

    continuous = ", ".join(f"{key} {value:.4g}" for key, value in sorted(comparison.max_continuous.items()))
    print(f"compare_outputs: {len(reference)} frames; max |mu difference| {comparison.max_mu_difference:.4f} "
          f"(tolerance {args.mu_tolerance}); largest other differences: {continuous or 'none'}")
    for failure in comparison.failures[: args.max_failures]:
        print(f"compare_outputs: MISMATCH {failure}")
    if comparison.failures:
        print(f"compare_outputs: FAIL, {len(comparison.failures)} mismatches")
        return 1
    print("compare_outputs: PASS (same frames at the same times, mu within tolerance, same statuses)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
