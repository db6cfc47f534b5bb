"""Field-by-field comparison of the contract read from the matrix page (tests/contract/data/can_matrix.md)
with the DBC. Each difference is one human-readable line naming the frame, the signal and the field, so
that a failing test says what to fix."""

from __future__ import annotations

import math
from typing import List

from contract_model import Frame, Signal, network_bits
from dbc_reader import Dbc
from matrix_spec import Matrix

_SIGNAL_FIELDS_EXACT = ("start", "length", "order", "signed", "unit", "sna")
_SIGNAL_FIELDS_FLOAT = ("factor", "offset", "minimum", "maximum")


def _same_float(a: float, b: float) -> bool:
    # The page's decimals and the DBC's decimals are the same numbers; only binary rounding may differ.
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)


def _compare_codes(where: str, want: Signal, have: Signal) -> List[str]:
    # A 1-bit flag may name its complement (QBit 0 "Invalid") where the page names only the meaningful code.
    complement_only = have.length == 1 and have.codes <= {0, 1}
    missing = want.codes - have.codes
    extra = have.codes - want.codes
    diffs = []
    if missing:
        diffs.append(f"{where}: codes {sorted(missing)} of the matrix have no VAL_ entry")
    if extra and not complement_only:
        diffs.append(f"{where}: VAL_ codes {sorted(extra)} are not in the matrix")
    return diffs


def compare_signal(frame: str, want: Signal, have: Signal) -> List[str]:
    where = f"{frame}.{want.name}"
    diffs = []
    for field in _SIGNAL_FIELDS_EXACT:
        a, b = getattr(want, field), getattr(have, field)
        if a != b:
            diffs.append(f"{where}: {field} matrix={a!r} dbc={b!r}")
    for field in _SIGNAL_FIELDS_FLOAT:
        a, b = getattr(want, field), getattr(have, field)
        if not _same_float(a, b):
            diffs.append(f"{where}: {field} matrix={a!r} dbc={b!r}")
    diffs += _compare_codes(where, want, have)
    missing_receivers = set(want.receivers) - set(have.receivers)
    if missing_receivers:
        diffs.append(f"{where}: receivers lack {sorted(missing_receivers)}")
    return diffs


def compare_frame(want: Frame, have: Frame) -> List[str]:
    diffs = []
    for field in ("frame_id", "extended", "dlc", "cycle_ms", "sender"):
        a, b = getattr(want, field), getattr(have, field)
        if a != b:
            diffs.append(f"{want.name}: {field} matrix={a!r} dbc={b!r}")
    if want.e2e != have.e2e:
        diffs.append(f"{want.name}: e2e matrix={want.e2e} dbc={have.e2e}")
    for name in sorted(set(want.signals) - set(have.signals)):
        diffs.append(f"{want.name}.{name}: missing in the DBC")
    for name in sorted(set(have.signals) - set(want.signals)):
        diffs.append(f"{want.name}.{name}: extra in the DBC (not in the matrix)")
    for name in sorted(set(want.signals) & set(have.signals)):
        diffs += compare_signal(want.name, want.signals[name], have.signals[name])
    return diffs


def compare(matrix: Matrix, dbc: Dbc) -> List[str]:
    diffs = list(dbc.dangling)
    want_nodes = {f.sender for f in matrix.frames.values()} | {matrix.ecu_node}
    if set(dbc.nodes) != want_nodes:
        diffs.append(f"nodes matrix={sorted(want_nodes)} dbc={sorted(dbc.nodes)}")
    for name in sorted(set(matrix.frames) - set(dbc.frames)):
        diffs.append(f"{name}: frame missing in the DBC")
    for name in sorted(set(dbc.frames) - set(matrix.frames)):
        diffs.append(f"{name}: extra frame in the DBC (not in the matrix)")
    for name in sorted(set(matrix.frames) & set(dbc.frames)):
        diffs += compare_frame(matrix.frames[name], dbc.frames[name])
    return diffs


def layout_problems(frame: Frame) -> List[str]:
    """Overlapping signals and signals outside the DLC, in network bit numbering (both byte orders)."""
    owner = {}
    problems = []
    for sig in frame.signals.values():
        for bit in network_bits(sig):
            if not 0 <= bit < 8 * frame.dlc:
                problems.append(f"{frame.name}.{sig.name}: bit outside the {frame.dlc}-byte payload")
                break
            if bit in owner:
                problems.append(f"{frame.name}.{sig.name} overlaps {owner[bit]}")
                break
            owner[bit] = sig.name
    return problems
