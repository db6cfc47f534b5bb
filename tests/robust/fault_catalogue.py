#!/usr/bin/env python3
"""Named input faults through the whole ECU (issue 11 items 1 and 2): each fault of the catalogue below is
put into every scenario's good log at 55 % of its length, replayed through `mu_ecu --replay` and scored by
`mu_eval` against the truth. Where the random mutations of mutation_fuzz.py draw their faults at random,
these are the classes a field log shows: short outages of a required input (a signal at SNA, a bad CRC,
a sender reporting itself not calibrated or of low quality, lost frames) and implausible content that
passes E2E (a sender at a wrong level). Every case must hold:

  * the replay ends with exit status 0, every output frame keeps its cycle and its E2E protection;
  * no Valid frame is further than 0.1 from the truth, before, during or after the fault;
  * a content fault is reported: while it lasts, MUE_Diagnostics names the frame that carries it with
    MUE_Rx_<frame> = 3 (invalid content) at least once (if the scenario sends that frame).

Frames are edited from the contract page (docs/can_interface.md 5) and re-protected with E2E Profile 1,
except the CRC fault. Prints one line per case and the counts.
"""
import argparse
import pathlib
import struct
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "hil"))
from hil_can import DIAGNOSTICS, RX_FIELDS, Frame, diagnostics_codes, e2e_crc, parse_line, read_log  # noqa: E402
from mutation_fuzz import add_common_arguments, check_row, evaluate, good_log, run  # noqa: E402  (one of each)

WHEELS_FRONT, WHEELS_REAR, VEHICLE_DYNAMICS, STEERING, INS = 0x0B0, 0x0B1, 0x0C0, 0x0D0, 0x0F0
ALL_INPUTS = (WHEELS_FRONT, WHEELS_REAR, VEHICLE_DYNAMICS, STEERING, 0x0E0, INS)
RX_FIELD_OF = {WHEELS_FRONT: "WhlF", WHEELS_REAR: "WhlR", VEHICLE_DYNAMICS: "VDY", STEERING: "SAS", INS: "INS"}
KMH_LSB = 0.01  # wheel speed [km/h per bit]


def wheel_speeds(front_kmh, rear_kmh):
    """Both wheels of the front frame at front_kmh, of the rear frame at rear_kmh (None: unchanged)."""
    def edit(can_id, data):
        kmh = front_kmh if can_id == WHEELS_FRONT else rear_kmh
        if kmh is not None:
            raw = struct.pack("<H", round(kmh / KMH_LSB))
            data[2:4] = raw
            data[4:6] = raw
        return data
    return edit


def one_front_wheel(kmh):
    def edit(_can_id, data):
        data[2:4] = struct.pack("<H", round(kmh / KMH_LSB))
        return data
    return edit


def yaw_rate_sna(_can_id, data):
    data[2:4] = b"\x7f\xff"  # VDY_YawRate, Motorola 23|16, raw 32767
    return data


def sas_not_calibrated(_can_id, data):
    data[1] &= ~0x40  # SAS_Calibrated, bit 14
    return data


def wheel_quality_zero(_can_id, data):
    data[1] &= 0x0F  # both Qf fields, bits 12..15
    return data


def ins_lat_velocity(mps):
    def edit(_can_id, data):
        data[4:6] = struct.pack("<h", round(mps / 0.001))  # INS_Vy 32|16, 0.001 m/s
        return data
    return edit


# name: (frames, duration [s] or count of frames, edit, reported content fault frames). An edit returns the
# new payload, or None to drop the frame. "crc" keeps the payload and breaks its CRC.
CATALOGUE = {
    "yaw_rate_sna_1s": ((VEHICLE_DYNAMICS,), 1.0, yaw_rate_sna, ()),
    "vdy_bad_crc_1s": ((VEHICLE_DYNAMICS,), 1.0, "crc", ()),
    "sas_not_calibrated_1s": ((STEERING,), 1.0, sas_not_calibrated, ()),
    "wheel_quality_0_1s": ((WHEELS_FRONT, WHEELS_REAR), 1.0, wheel_quality_zero, ()),
    "all_frames_lost_100ms": (ALL_INPUTS, 0.1, None, ()),
    "vdy_3_frames_lost": ((VEHICLE_DYNAMICS,), 3, None, ()),
    "vdy_6_frames_lost": ((VEHICLE_DYNAMICS,), 6, None, ()),
    "wheels_300_and_0_kmh_1s": ((WHEELS_FRONT, WHEELS_REAR), 1.0, wheel_speeds(300.0, 0.0),
                                (WHEELS_FRONT, WHEELS_REAR)),
    "wheels_300_and_0_kmh_to_end": ((WHEELS_FRONT, WHEELS_REAR), 1e9, wheel_speeds(300.0, 0.0),
                                    (WHEELS_FRONT, WHEELS_REAR)),
    "front_left_wheel_300_kmh_1s": ((WHEELS_FRONT,), 1.0, one_front_wheel(300.0), (WHEELS_FRONT,)),
    "ins_vy_2_mps_to_end": ((INS,), 1e9, ins_lat_velocity(2.0), (INS,)),
}


def inject(lines, start_us, fault):
    """The log with the fault from start_us on, the fault's end [us] (with a count: the last frame taken)
    and the IDs of the frames it changed (a scenario without INS_Velocity has none to change)."""
    frames, extent, edit, _ = fault
    by_count = isinstance(extent, int)
    end_us = start_us if by_count else start_us + round(extent * 1e6)
    left = extent if by_count else None
    out, changed = [], set()
    for line in lines:
        frame = parse_line(line)
        if frame is None or frame.can_id not in frames or frame.time_us < start_us:
            out.append(line)
            continue
        if by_count:
            if left == 0:
                out.append(line)
                continue
            left -= 1
            end_us = frame.time_us
        elif frame.time_us >= end_us:
            out.append(line)
            continue
        changed.add(frame.can_id)
        if edit is None:
            continue
        data = bytearray(frame.data)
        if edit == "crc":
            data[0] ^= 0x01
        else:
            data = edit(frame.can_id, data)
            data[0] = e2e_crc(frame.can_id, data)
        out.append(Frame(frame.time_us, frame.interface, frame.can_id, bytes(data)).line())
    return out, end_us, changed


def reported_content_faults(ecu_log, start_us, end_us):
    """The input frames that MUE_Diagnostics reported with invalid content (3) within the window."""
    reported = set()
    for frame in read_log(ecu_log):
        if frame.can_id == DIAGNOSTICS and start_us <= frame.time_us <= end_us + 100000:
            codes = diagnostics_codes(frame.data)
            reported |= {name for name in RX_FIELDS if codes[name] == 3}
    return reported


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_common_arguments(parser)
    args = parser.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    failures = {"crash": [], "hang": [], "frames": [], "wrong_valid": [], "unreported": []}
    eval_args, cases = [], 0
    for scenario in args.scenario:
        truth, lines, end_of_log_us = good_log(args, scenario)
        start_us = round(0.55 * end_of_log_us)
        for name, fault in CATALOGUE.items():
            cases += 1
            case = f"{scenario.stem}__{name}"
            faulty, end_us, changed = inject(lines, start_us, fault)
            log_in, log_out = args.work / f"{case}.log", args.work / f"{case}_ecu.log"
            log_in.write_text("\n".join(faulty) + "\n")
            result, _ = run([args.mu_ecu, "--replay", log_in, "--out", log_out, "--quiet"], 120)
            if result is None:
                failures["hang"].append(f"{case}: no end within 120 s")
                continue
            if result.returncode != 0:
                failures["crash"].append(f"{case}: exit {result.returncode}: {result.stdout.strip()[-300:]}")
                continue
            expected = {RX_FIELD_OF[f] for f in fault[3] if f in changed}
            missing = expected - reported_content_faults(log_out, start_us, end_us)
            if missing:
                failures["unreported"].append(f"{case}: MUE_Rx_{'/'.join(sorted(missing))} never 3 during the fault")
            eval_args += ["--truth", truth, "--log", log_out, "--estimator", "ecu",
                          "--scenario", case, "--road-mode", "consistent"]
    for row in evaluate(args, eval_args):
        check_row(row, failures, row["scenario"])
        valid = float(row["availability"])
        print(f"{row['scenario']:60s} Valid {100 * valid:5.1f} % of the log, max error while Valid {row['max_error']}")
    for kind, items in failures.items():
        for item in items:
            print(f"FAIL ({kind}): {item}")
    print(f"fault catalogue: {cases} cases ({len(CATALOGUE)} faults x {len(args.scenario)} scenarios): "
          + ", ".join(f"{len(items)} {kind.replace('_', ' ')}" for kind, items in failures.items()))
    return 1 if any(failures.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
