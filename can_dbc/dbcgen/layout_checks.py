"""Checks that a parsed database describes frames a codec can be generated for.

Positions are compared in network bit numbering (MSB of byte 0 first), where both Intel and
Motorola signals are contiguous runs (docs/background.md 2.2).
"""

from __future__ import annotations

from typing import Dict, List, Tuple

from dbc_errors import DbcError
from dbc_model import EXTENDED_ID_FLAG, INTEL, MUX_SELECTED, MUX_SWITCH, VALUE_FLOAT32, \
    VALUE_FLOAT64, Database, Message, Signal, integral_value
from raw_ranges import encodable_range, width_range

MAX_PAYLOAD_BYTES = 64
MAX_STANDARD_ID = 0x7FF
MAX_EXTENDED_ID = 0x1FFFFFFF
E2E_DATA_ID_ATTRIBUTE = "E2E_DataID"
CYCLE_TIME_ATTRIBUTE = "GenMsgCycleTime"
START_VALUE_ATTRIBUTE = "GenSigStartValue"


def network_bit(dbc_bit: int) -> int:
    """Sawtooth DBC numbering to MSB-first linear numbering; the mapping is its own inverse."""
    return 8 * (dbc_bit // 8) + 7 - dbc_bit % 8


def network_bits(signal: Signal) -> List[int]:
    if signal.byte_order == INTEL:
        return sorted(network_bit(signal.start_bit + i) for i in range(signal.bit_length))
    first = network_bit(signal.start_bit)
    return list(range(first, first + signal.bit_length))


def _order_name(signal: Signal) -> str:
    return "Intel" if signal.byte_order == INTEL else "Motorola"


# --------------------------------------------------------------------- uniqueness (before references)
def check_unique_ids_and_names(db: Database) -> None:
    ids: Dict[int, Message] = {}
    names: Dict[str, Message] = {}
    for message in db.messages:
        if message.dbc_id in ids:
            raise DbcError(message.line, f"message ID {message.dbc_id} of '{message.name}' is already used by "
                           f"'{ids[message.dbc_id].name}' (line {ids[message.dbc_id].line})")
        if message.name in names:
            raise DbcError(message.line, f"message name '{message.name}' is already used (line "
                           f"{names[message.name].line})")
        ids[message.dbc_id] = message
        names[message.name] = message
        seen: Dict[str, Signal] = {}
        for signal in message.signals:
            if signal.name in seen:
                raise DbcError(signal.line, f"signal name '{signal.name}' appears twice in message "
                               f"'{message.name}' (first on line {seen[signal.name].line})")
            seen[signal.name] = signal


# --------------------------------------------------------------------- per-message checks
def _check_frame_id(message: Message) -> None:
    if message.dbc_id < 0 or message.dbc_id > 0xFFFFFFFF:
        raise DbcError(message.line, f"message ID {message.dbc_id} does not fit in 32 bits")
    if message.is_extended:
        if message.frame_id > MAX_EXTENDED_ID:
            raise DbcError(message.line, f"message '{message.name}': extended ID 0x{message.frame_id:X} "
                           "exceeds 29 bits")
    elif message.frame_id > MAX_STANDARD_ID:
        raise DbcError(message.line, f"message '{message.name}': standard ID 0x{message.frame_id:X} exceeds "
                       "0x7FF (an extended ID has bit 31 set in the DBC, e.g. "
                       f"{message.frame_id | EXTENDED_ID_FLAG})")


def _check_length(message: Message) -> None:
    if not 0 <= message.length <= MAX_PAYLOAD_BYTES:
        raise DbcError(message.line, f"message '{message.name}': length {message.length} is outside "
                       f"0..{MAX_PAYLOAD_BYTES} bytes")


def _check_signal_shape(message: Message, signal: Signal) -> None:
    if not 1 <= signal.bit_length <= 64:
        raise DbcError(signal.line, f"signal '{signal.name}': bit length {signal.bit_length} is outside 1..64")
    if signal.value_type == VALUE_FLOAT32 and signal.bit_length != 32:
        raise DbcError(signal.value_type_line, f"signal '{signal.name}': SIG_VALTYPE_ 1 (float32) needs a "
                       f"32-bit signal, it has {signal.bit_length} bits")
    if signal.value_type == VALUE_FLOAT64 and signal.bit_length != 64:
        raise DbcError(signal.value_type_line, f"signal '{signal.name}': SIG_VALTYPE_ 2 (float64) needs a "
                       f"64-bit signal, it has {signal.bit_length} bits")
    if signal.factor.exact == 0:
        raise DbcError(signal.line, f"signal '{signal.name}': factor 0 makes every value decode alike")
    if signal.minimum.exact > signal.maximum.exact:
        raise DbcError(signal.line, f"signal '{signal.name}': minimum {signal.minimum.text} is above maximum "
                       f"{signal.maximum.text}")
    payload_bits = 8 * message.length
    if signal.start_bit < 0 or signal.start_bit >= 8 * MAX_PAYLOAD_BYTES or \
            network_bits(signal)[-1] >= payload_bits:
        raise DbcError(signal.line, f"signal '{signal.name}' ({signal.start_bit}|{signal.bit_length} "
                       f"{_order_name(signal)}) extends beyond the {message.length}-byte payload of message "
                       f"'{message.name}'")


def _mux_values_conflict(a: Signal, b: Signal) -> bool:
    """Signals shown for disjoint switch values may share bits; everything else may not."""
    if a.mux_kind != MUX_SELECTED or b.mux_kind != MUX_SELECTED:
        return True
    return any(lo_a <= hi_b and lo_b <= hi_a for lo_a, hi_a in a.mux_ranges for lo_b, hi_b in b.mux_ranges)


def _check_overlaps(message: Message) -> None:
    placed: List[Tuple[Signal, int]] = []
    for signal in message.signals:
        mask = 0
        for bit in network_bits(signal):
            mask |= 1 << bit
        for other, other_mask in placed:
            if mask & other_mask and _mux_values_conflict(signal, other):
                raise DbcError(signal.line, f"signal '{signal.name}' overlaps signal '{other.name}' (line "
                               f"{other.line}) in message '{message.name}'")
        placed.append((signal, mask))


def _check_multiplexing(message: Message) -> None:
    switches = [signal for signal in message.signals if signal.mux_kind == MUX_SWITCH]
    if len(switches) > 1:
        raise DbcError(switches[1].line, f"message '{message.name}' has a second multiplexer switch "
                       f"'{switches[1].name}' (first '{switches[0].name}'); extended multiplexing is not supported")
    selected = [signal for signal in message.signals if signal.mux_kind == MUX_SELECTED]
    if selected and not switches:
        raise DbcError(selected[0].line, f"signal '{selected[0].name}' is multiplexed (m{selected[0].mux_value}) "
                       f"but message '{message.name}' has no multiplexer switch (M)")
    if not switches:
        return
    switch = switches[0]
    if switch.is_float:
        raise DbcError(switch.value_type_line, f"multiplexer switch '{switch.name}' cannot be a float signal")
    low, high = width_range(switch)
    for signal in selected:
        for lo, hi in signal.mux_ranges:
            if lo < low or hi > high:
                raise DbcError(signal.line, f"signal '{signal.name}': multiplexer value {lo if lo < low else hi} "
                               f"does not fit switch '{switch.name}' ({low}..{high})")


def _normalised_choice_value(signal: Signal, value: int) -> int:
    """Signed signals' VAL_ codes may be written as two's complement; store the signed value."""
    low, high = width_range(signal)
    if signal.is_signed and high < value < (1 << signal.bit_length):
        value -= 1 << signal.bit_length
    if not low <= value <= high:
        raise DbcError(signal.choices_line, f"VAL_ value {value} does not fit signal '{signal.name}' "
                       f"({low}..{high})")
    return value


def _check_choices(signal: Signal) -> None:
    if not signal.choices:
        return
    if signal.is_float:
        raise DbcError(signal.choices_line, f"VAL_ on float signal '{signal.name}' is not supported")
    normalised = []
    seen: Dict[int, str] = {}
    sna_count = 0
    for value, text in signal.choices:
        value = _normalised_choice_value(signal, value)
        if value in seen:
            raise DbcError(signal.choices_line, f"VAL_ for '{signal.name}' describes raw value {value} twice")
        seen[value] = text
        sna_count += text.strip().upper() == "SNA"
        normalised.append((value, text))
    if sna_count > 1:
        raise DbcError(signal.choices_line, f"VAL_ for '{signal.name}' names more than one value SNA")
    signal.choices = normalised


def _check_start_value(signal: Signal) -> None:
    value = signal.attributes.get(START_VALUE_ATTRIBUTE)
    if value is None or signal.is_float:
        return
    line = signal.attribute_lines.get(START_VALUE_ATTRIBUTE, signal.line)
    low, high = width_range(signal)
    value = integral_value(value)
    if value is None or not low <= value <= high:
        raise DbcError(line, f"GenSigStartValue {value} of '{signal.name}' is not a raw value of its "
                       f"{signal.bit_length}-bit field ({low}..{high})")


def _check_message_attributes(message: Message) -> None:
    limits = {E2E_DATA_ID_ATTRIBUTE: 0xFFFF, CYCLE_TIME_ATTRIBUTE: 0xFFFFFFFF}
    for name, limit in limits.items():
        if name not in message.attributes:
            continue
        value = integral_value(message.attributes[name])
        if value is None or not 0 <= value <= limit:
            raise DbcError(message.attribute_lines[name], f"{name} {message.attributes[name]} of '{message.name}' "
                           f"is not an integer in 0..{limit}")


def check_layout(db: Database) -> None:
    seen_frames: Dict[Tuple[int, bool], Message] = {}
    for message in db.messages:
        _check_frame_id(message)
        key = (message.frame_id, message.is_extended)
        if key in seen_frames:
            raise DbcError(message.line, f"message '{message.name}' has the same frame ID as "
                           f"'{seen_frames[key].name}' (line {seen_frames[key].line})")
        seen_frames[key] = message
        _check_length(message)
        _check_message_attributes(message)
        for signal in message.signals:
            _check_signal_shape(message, signal)
            _check_choices(signal)
            _check_start_value(signal)
            if not signal.is_float:
                encodable_range(signal)  # raises when [min|max] leaves nothing to encode
        _check_multiplexing(message)
        _check_overlaps(message)
