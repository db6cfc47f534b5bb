"""A bit-at-a-time encoder of DBC signals plus E2E P1, used to check the DBC against the independent
conformance vectors before (and apart from) any generated C++ code."""

from __future__ import annotations

import dataclasses
from typing import Dict, List, Union

from contract_model import INTEL, Frame, Signal

SNA = "SNA"


@dataclasses.dataclass
class VectorRow:
    message: str
    can_id: int
    counter: int
    values: Dict[str, Union[float, str]]
    payload: bytes


def read_vectors(text: str) -> List[VectorRow]:
    rows = []
    for line in text.splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        message, can_id, counter, signals, payload = line.split("\t")
        values: Dict[str, Union[float, str]] = {}
        for item in signals.split(";"):
            name, value = item.split("=")
            values[name] = SNA if value == SNA else float(value)
        rows.append(VectorRow(message, int(can_id, 16), int(counter), values, bytes.fromhex(payload)))
    return rows


def crc8_0x1d(data: bytes, crc: int = 0) -> int:
    """Polynomial long division, MSB first: the textbook definition, not a shift-register trick."""
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def p1_crc(data_id: int, payload: bytes) -> int:
    return crc8_0x1d(bytes([data_id & 0xFF, data_id >> 8]) + payload[1:])


def dbc_bits_lsb_first(sig: Signal) -> List[int]:
    if sig.order == INTEL:
        return list(range(sig.start, sig.start + sig.length))
    bits, bit = [], sig.start
    for _ in range(sig.length):  # the sawtooth walk from the MSB (docs/background.md 2.2)
        bits.append(bit)
        bit = bit + 15 if bit % 8 == 0 else bit - 1
    return bits[::-1]


def physical_to_raw(sig: Signal, value: Union[float, str]) -> int:
    if value == SNA:
        if sig.sna is None:
            raise ValueError(f"{sig.name} has no SNA code")
        return sig.sna
    return int(round((float(value) - sig.offset) / sig.factor))


def _write(payload: bytearray, sig: Signal, raw: int) -> None:
    pattern = raw & ((1 << sig.length) - 1)
    for i, bit in enumerate(dbc_bits_lsb_first(sig)):
        if (pattern >> i) & 1:
            payload[bit // 8] |= 1 << (bit % 8)


def encode(frame: Frame, row: VectorRow, crc_name: str, counter_name: str) -> bytes:
    """Packs the row's physical values with the DBC's layout, then writes the P1 CRC through the DBC's own CRC
    signal, so a misplaced CRC or counter signal in the DBC shows up as a byte mismatch."""
    payload = bytearray(frame.dlc)
    for name, value in row.values.items():
        _write(payload, frame.signals[name], physical_to_raw(frame.signals[name], value))
    _write(payload, frame.signals[counter_name], row.counter)
    _write(payload, frame.signals[crc_name], p1_crc(frame.e2e.data_id, bytes(payload)))
    return bytes(payload)
