#!/usr/bin/env python3
"""Writes a random, valid DBC and a C++ table of its layout for random_roundtrip_test.cpp.

The layout table is this script's own record of where it put each signal; the round-trip test
packs through the generated codec and compares with the bit-by-bit oracle placed by this table,
so a generator that misreads a start bit, byte order or sign fails. Signals are placed with the
sawtooth walk (docs/background.md 2.2), not with the generator's network-bit formula.
"""

from __future__ import annotations

import argparse
import random
from dataclasses import dataclass, field
from typing import List, Optional, Set

PAYLOAD_SIZES = [1, 2, 3, 4, 5, 6, 7, 8, 8, 8, 8, 12, 16, 20, 24, 32, 48, 64, 64]


@dataclass
class RandomSignal:
    name: str
    start: int
    length: int
    motorola: bool
    signed: bool
    is_float: bool
    mux: int  # -1 plain, -2 switch, k selected by switch value k
    bits: Set[int] = field(default_factory=set)


@dataclass
class RandomMessage:
    name: str
    frame_id: int
    extended: bool
    length: int
    signals: List[RandomSignal] = field(default_factory=list)


def sawtooth_bits(start: int, length: int, motorola: bool) -> List[int]:
    if not motorola:
        return list(range(start, start + length))
    bits, position = [], start
    for _ in range(length):
        bits.append(position)
        position = position + 15 if position % 8 == 0 else position - 1
    return bits


def random_length(rng: random.Random, limit: int) -> int:
    if rng.random() < 0.5:
        return rng.randint(1, min(16, limit))
    return rng.randint(1, min(64, limit))


def try_place(rng: random.Random, payload_bits: int, length: int, motorola: bool, taken: Set[int]) -> Optional[int]:
    for _ in range(60):
        start = rng.randrange(payload_bits)
        bits = sawtooth_bits(start, length, motorola)
        if all(bit < payload_bits for bit in bits) and not taken.intersection(bits):
            return start
    return None


def make_signal(rng: random.Random, name: str, payload_bits: int, taken: Set[int], mux: int,
                max_length: int = 64) -> Optional[RandomSignal]:
    motorola = rng.random() < 0.5
    length = random_length(rng, min(max_length, payload_bits))
    is_float = mux == -1 and rng.random() < 0.06
    if is_float:
        length = rng.choice([size for size in (32, 64) if size <= payload_bits] or [length])
        is_float = length in (32, 64)
    start = try_place(rng, payload_bits, length, motorola, taken)
    if start is None:
        return None
    signal = RandomSignal(name, start, length, motorola, rng.random() < 0.5 and mux != -2, is_float, mux)
    signal.bits = set(sawtooth_bits(start, length, motorola))
    return signal


def make_message(rng: random.Random, index: int, used_ids: Set[tuple]) -> RandomMessage:
    extended = rng.random() < 0.3
    while True:
        frame_id = rng.randrange(1 << 29) if extended else rng.randrange(0x800)
        if (frame_id, extended) not in used_ids:
            used_ids.add((frame_id, extended))
            break
    length = rng.choice(PAYLOAD_SIZES)
    message = RandomMessage(f"Msg{index}", frame_id, extended, length)
    payload_bits = 8 * length
    base: Set[int] = set()
    multiplexed = length >= 2 and rng.random() < 0.2
    if multiplexed:
        switch = make_signal(rng, f"Msg{index}_Mux", payload_bits, base, -2, max_length=8)
        if switch is not None:
            message.signals.append(switch)
            base |= switch.bits
        else:
            multiplexed = False
    for number in range(rng.randint(1, 10)):
        signal = make_signal(rng, f"Msg{index}_S{number}", payload_bits, base, -1)
        if signal is not None:
            message.signals.append(signal)
            base |= signal.bits
    if multiplexed:
        switch_max = (1 << message.signals[0].length) - 1
        for value in sorted(rng.sample(range(switch_max + 1), min(3, switch_max + 1))):
            taken = set(base)
            for number in range(rng.randint(1, 3)):
                signal = make_signal(rng, f"Msg{index}_M{value}_S{number}", payload_bits, taken, value)
                if signal is not None:
                    message.signals.append(signal)
                    taken |= signal.bits
    return message


def dbc_text(messages: List[RandomMessage], seed: int) -> str:
    lines = [f'VERSION "random layout, seed {seed}"', "", "NS_ :", "\tCM_", "\tSIG_VALTYPE_", "", "BS_:", "",
             "BU_: Node", ""]
    for message in messages:
        dbc_id = message.frame_id | (0x80000000 if message.extended else 0)
        lines.append(f"BO_ {dbc_id} {message.name}: {message.length} Node")
        for s in message.signals:
            mux = " M" if s.mux == -2 else (f" m{s.mux}" if s.mux >= 0 else "")
            order = "0" if s.motorola else "1"
            sign = "-" if s.signed or s.is_float else "+"
            lines.append(f' SG_ {s.name}{mux} : {s.start}|{s.length}@{order}{sign} (1,0) [0|0] "" Vector__XXX')
        lines.append("")
    for message in messages:
        dbc_id = message.frame_id | (0x80000000 if message.extended else 0)
        for s in message.signals:
            if s.is_float:
                lines.append(f"SIG_VALTYPE_ {dbc_id} {s.name} : {1 if s.length == 32 else 2};")
    return "\r\n".join(lines) + "\r\n"


def layout_text(messages: List[RandomMessage], seed: int) -> str:
    out = [f"// Generated by gen_random_dbc.py, seed {seed}: where the script placed each signal.",
           "// {name, start bit, length, Motorola, signed, float, mux (-1 plain, -2 switch, k for mk)}", ""]
    for message in messages:
        if not message.signals:
            continue
        out.append(f"inline constexpr RandomSignalLayout k{message.name}Signals[] = {{")
        for s in message.signals:
            out.append(f'    {{"{s.name}", {s.start}u, {s.length}u, {str(s.motorola).lower()}, '
                       f'{str(s.signed and not s.is_float).lower()}, {str(s.is_float).lower()}, {s.mux}}},')
        out.append("};")
    out.append("")
    out.append("inline constexpr RandomMessageLayout kRandomMessages[] = {")
    for message in messages:
        signals = f"k{message.name}Signals" if message.signals else "nullptr"
        out.append(f'    {{"{message.name}", 0x{message.frame_id:X}u, {str(message.extended).lower()}, '
                   f"{message.length}u, {len(message.signals)}u, {signals}}},")
    out.append("};")
    return "\n".join(out) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--messages", type=int, default=100)
    parser.add_argument("--dbc", required=True)
    parser.add_argument("--layout", required=True)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    used_ids: Set[tuple] = set()
    messages = [make_message(rng, index, used_ids) for index in range(args.messages)]
    with open(args.dbc, "w", encoding="ascii", newline="") as handle:
        handle.write(dbc_text(messages, args.seed))
    with open(args.layout, "w", encoding="ascii") as handle:
        handle.write(layout_text(messages, args.seed))


if __name__ == "__main__":
    main()
