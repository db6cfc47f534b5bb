"""Offline replays of what the live ECU received in the HIL, at every tick phase.

The live ECU samples the bus on its own 1 ms grid, whose phase against the frames is arbitrary; which
tick sees a frame that arrives near a tick boundary depends on that phase, and the estimate can follow
(measured on iso21994_abs_braking: one sub-millisecond phase of the captured traffic leaves the status
NotExcited for 2 s, another turns Converging after 30 ms). Replaying the captured input frames shifted
by 0, 25, ..., 975 us covers every phase, so the live run can be compared with what the same ECU does
offline on the same frames."""

import os
import subprocess

import hil_can

SHIFTS_US = range(0, 1000, 25)


def replay_at_every_phase(mu_ecu, frames, out_dir):
    """One `mu_ecu --replay` per phase; returns, per phase, the output frames with the shift taken out."""
    os.makedirs(out_dir, exist_ok=True)
    runs = []
    for shift in SHIFTS_US:
        shifted = os.path.join(out_dir, "input_%d.log" % shift)
        output = os.path.join(out_dir, "offline_%d.log" % shift)
        with open(shifted, "w") as out:
            for frame in frames:
                out.write(hil_can.Frame(frame.time_us + shift, "can0", frame.can_id, frame.data).line() + "\n")
        result = subprocess.run([mu_ecu, "--replay", shifted, "--out", output, "--quiet"],
                                stderr=subprocess.PIPE, text=True)
        if result.returncode != 0:
            raise RuntimeError("offline replay at phase %d us failed: %s" % (shift, result.stderr))
        runs.append([hil_can.Frame(f.time_us - shift, f.interface, f.can_id, f.data) for f in hil_can.read_log(output)])
    return runs
