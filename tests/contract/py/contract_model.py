"""The common shape both readers produce, so that the matrix and the DBC can be compared field by field."""

from __future__ import annotations

import dataclasses
from typing import Dict, FrozenSet, Optional, Tuple

INTEL = "intel"
MOTOROLA = "motorola"


@dataclasses.dataclass
class Signal:
    name: str
    start: int
    length: int
    order: str
    signed: bool
    factor: float = 1.0
    offset: float = 0.0
    unit: str = ""
    sna: Optional[int] = None
    # Raw codes with a meaning other than SNA. "exhaustive" means every other raw value is invalid, so the
    # valid range ends at the highest named code (an enumeration such as MUE_Status).
    codes: FrozenSet[int] = frozenset()
    codes_exhaustive: bool = False
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    receivers: Tuple[str, ...] = ()
    start_value: Optional[int] = None
    comment: str = ""

    def raw_limits(self) -> Tuple[int, int]:
        if self.signed:
            return -(1 << (self.length - 1)), (1 << (self.length - 1)) - 1
        return 0, (1 << self.length) - 1

    def valid_raw_range(self) -> Tuple[int, int]:
        """The raw values that carry a usable value: the bit range without the SNA code, or the named codes."""
        low, high = self.raw_limits()
        if self.codes_exhaustive and self.codes:
            return min(self.codes), max(self.codes)
        if self.sna is not None:
            if self.sna == high:
                high -= 1
            elif self.sna == low:
                low += 1
            else:
                raise ValueError(f"{self.name}: SNA {self.sna} is not at an end of the raw range")
        return low, high

    def valid_physical_range(self) -> Tuple[float, float]:
        low, high = self.valid_raw_range()
        a, b = low * self.factor + self.offset, high * self.factor + self.offset
        return (a, b) if a <= b else (b, a)


@dataclasses.dataclass
class E2e:
    profile: str
    data_id: int
    max_delta: int


@dataclasses.dataclass
class Frame:
    name: str
    frame_id: int
    dlc: int
    cycle_ms: int
    sender: str
    order: str
    signals: Dict[str, Signal]
    e2e: Optional[E2e] = None
    extended: bool = False
    comment: str = ""


def network_bits(sig: Signal) -> Tuple[int, ...]:
    """Bit positions in MSB-first "network" numbering (docs/background.md 2.2), for overlap and DLC checks."""

    def net(b: int) -> int:
        return 8 * (b // 8) + 7 - b % 8

    if sig.order == INTEL:
        return tuple(net(b) for b in range(sig.start, sig.start + sig.length))
    first = net(sig.start)
    return tuple(range(first, first + sig.length))
