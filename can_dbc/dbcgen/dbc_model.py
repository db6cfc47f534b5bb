"""What a DBC describes, after parsing: the part the code generator needs, with source lines."""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Dict, List, Optional, Tuple, Union

INTEL = "intel"
MOTOROLA = "motorola"

VALUE_INTEGER = 0
VALUE_FLOAT32 = 1
VALUE_FLOAT64 = 2

MUX_NONE = "none"
MUX_SWITCH = "switch"
MUX_SELECTED = "selected"

EXTENDED_ID_FLAG = 0x80000000

AttributeValue = Union[int, Fraction, str]


def integral_value(value: Optional[AttributeValue]) -> Optional[int]:
    """The attribute value as an integer when it is one (FLOAT-typed attributes give Fractions)."""
    if isinstance(value, int):
        return value
    if isinstance(value, Fraction) and value.denominator == 1:
        return int(value)
    return None


@dataclass
class Number:
    """A DBC number: its exact value (for raw-range arithmetic) and its double for C++ literals."""

    exact: Fraction
    text: str

    @property
    def as_float(self) -> float:
        return float(self.exact)


@dataclass
class Signal:
    name: str
    line: int
    start_bit: int
    bit_length: int
    byte_order: str
    is_signed: bool
    factor: Number
    offset: Number
    minimum: Number
    maximum: Number
    unit: str
    receivers: List[str]
    mux_kind: str = MUX_NONE
    mux_value: int = -1  # k of m<k>
    mux_ranges: List[Tuple[int, int]] = field(default_factory=list)  # switch values selecting it
    value_type: int = VALUE_INTEGER
    value_type_line: int = 0
    choices: List[Tuple[int, str]] = field(default_factory=list)
    choices_line: int = 0
    comment: str = ""
    attributes: Dict[str, AttributeValue] = field(default_factory=dict)
    attribute_lines: Dict[str, int] = field(default_factory=dict)

    @property
    def is_float(self) -> bool:
        return self.value_type != VALUE_INTEGER


@dataclass
class Message:
    dbc_id: int  # as written, with the bit-31 extended marker
    name: str
    line: int
    length: int
    transmitter: str
    signals: List[Signal] = field(default_factory=list)
    senders: List[str] = field(default_factory=list)
    comment: str = ""
    attributes: Dict[str, AttributeValue] = field(default_factory=dict)
    attribute_lines: Dict[str, int] = field(default_factory=dict)
    is_extended: bool = False  # resolved after the attributes are read

    @property
    def frame_id(self) -> int:
        return self.dbc_id & ~EXTENDED_ID_FLAG

    def find_signal(self, name: str) -> Optional[Signal]:
        for signal in self.signals:
            if signal.name == name:
                return signal
        return None


@dataclass
class AttributeDefinition:
    name: str
    line: int
    object_type: str  # "" network, "BU_", "BO_", "SG_", "EV_"
    value_type: str  # INT, HEX, FLOAT, STRING, ENUM
    minimum: Optional[Fraction] = None
    maximum: Optional[Fraction] = None
    enum_values: List[str] = field(default_factory=list)
    default: Optional[AttributeValue] = None


@dataclass
class Database:
    version: str = ""
    nodes: List[str] = field(default_factory=list)
    messages: List[Message] = field(default_factory=list)
    value_tables: Dict[str, List[Tuple[int, str]]] = field(default_factory=dict)
    attribute_definitions: Dict[str, AttributeDefinition] = field(default_factory=dict)
    comment: str = ""
