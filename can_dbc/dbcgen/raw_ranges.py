"""Raw-value ranges of a signal, computed exactly from the decimal text of the DBC.

Floating point would turn `[0|655.34]` with factor 0.01 into 65533.99999 and lose the top
count, so factor, offset, minimum and maximum are kept as exact fractions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Optional, Tuple

from dbc_errors import DbcError
from dbc_model import Signal

# A physical bound that lands this close to a whole raw count means that count: writers print
# bounds as rounded decimals of raw*factor+offset.
_COUNT_TOLERANCE = Fraction(1, 10**6)


def width_range(signal: Signal) -> Tuple[int, int]:
    if signal.is_signed and not signal.is_float:
        half = 1 << (signal.bit_length - 1)
        return -half, half - 1
    return 0, (1 << signal.bit_length) - 1


def has_physical_range(signal: Signal) -> bool:
    return not (signal.minimum.exact == 0 and signal.maximum.exact == 0)


def _snap_to_count(value: Fraction) -> Fraction:
    nearest = round(value)
    return Fraction(nearest) if abs(value - nearest) <= _COUNT_TOLERANCE else value


def physical_raw_bounds(signal: Signal) -> Optional[Tuple[int, int]]:
    """Raw counts whose physical value lies in [min|max], or None when the range is unspecified."""
    if not has_physical_range(signal):
        return None
    factor = signal.factor.exact
    a = _snap_to_count((signal.minimum.exact - signal.offset.exact) / factor)
    b = _snap_to_count((signal.maximum.exact - signal.offset.exact) / factor)
    return math.ceil(min(a, b)), math.floor(max(a, b))


def sna_value(signal: Signal) -> Optional[int]:
    for value, text in signal.choices:
        if text.strip().upper() == "SNA":
            return value
    return None


@dataclass(frozen=True)
class EncodableRange:
    raw_min: int
    raw_max: int
    sna: Optional[int]
    sna_inside: bool  # SNA lies strictly inside [raw_min, raw_max]: encode must step around it


def encodable_range(signal: Signal) -> EncodableRange:
    """Bit width ∩ [min|max] with an SNA code at either end removed (integer signals)."""
    low, high = width_range(signal)
    bounds = physical_raw_bounds(signal)
    if bounds is not None:
        low, high = max(low, bounds[0]), min(high, bounds[1])
    sna = sna_value(signal)
    if sna is not None and low <= sna <= high:
        if sna == low:
            low += 1
        elif sna == high:
            high -= 1
    if low > high:
        raise DbcError(signal.line, f"signal '{signal.name}': [{signal.minimum.text}|{signal.maximum.text}] "
                       f"leaves no encodable raw value in its {signal.bit_length}-bit field"
                       + (" once the SNA code is excluded" if sna is not None else ""))
    inside = sna is not None and low < sna < high
    return EncodableRange(low, high, sna, inside)
