"""Attaches CM_, BA_, VAL_, SIG_VALTYPE_, BO_TX_BU_ and SG_MUL_VAL_ statements to what they name.

A statement that names a message or signal the file does not define is an error: it is
almost always a renamed signal or a mistyped ID, and silently dropping it would lose an SNA
code, a cycle time or an E2E data ID.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Dict, Optional

from dbc_errors import DbcError
from dbc_model import EXTENDED_ID_FLAG, MUX_SELECTED, MUX_SWITCH, AttributeDefinition, AttributeValue, \
    Database, Message, Signal
from dbc_parser import ObjectRef, ParseResult

FRAME_FORMAT_ATTRIBUTE = "VFrameFormat"


class _Resolver:
    def __init__(self, parsed: ParseResult) -> None:
        self._parsed = parsed
        self._db: Database = parsed.database
        self._by_id: Dict[int, Message] = {message.dbc_id: message for message in self._db.messages}
        self._ignored = set(parsed.ignored_message_ids)
        self._frame_format_lines: Dict[int, int] = {}

    # ----------------------------------------------------------------- lookups
    def _message(self, line: int, message_id: int, statement: str) -> Optional[Message]:
        """The message, or None for references into the pseudo-message that is not emitted."""
        if message_id in self._ignored:
            return None
        message = self._by_id.get(message_id)
        if message is None:
            raise DbcError(line, f"{statement} refers to unknown message ID {message_id}")
        return message

    def _signal(self, line: int, message_id: int, name: str, statement: str) -> Optional[Signal]:
        message = self._message(line, message_id, statement)
        if message is None:
            return None
        signal = message.find_signal(name)
        if signal is None:
            raise DbcError(line, f"{statement} refers to unknown signal '{name}' in message '{message.name}'")
        return signal

    def _check_node(self, line: int, node: str, statement: str) -> None:
        if node not in self._db.nodes:
            raise DbcError(line, f"{statement} refers to unknown node '{node}' (not listed in BU_)")

    # ----------------------------------------------------------------- attributes
    def _typed_value(self, line: int, definition: AttributeDefinition, value: AttributeValue,
                     statement: str) -> AttributeValue:
        what = f"{statement} \"{definition.name}\""
        if definition.value_type in ("INT", "HEX"):
            if not isinstance(value, int):
                raise DbcError(line, f"{what} needs an integer value ({definition.value_type}), found {value!r}")
            return value
        if definition.value_type == "FLOAT":
            if isinstance(value, str):
                raise DbcError(line, f"{what} needs a number (FLOAT), found a string")
            return Fraction(value)
        if definition.value_type == "STRING":
            if not isinstance(value, str):
                raise DbcError(line, f"{what} needs a string value (STRING)")
            return value
        if isinstance(value, str):  # ENUM given by its text
            if value not in definition.enum_values:
                raise DbcError(line, f"{what}: '{value}' is not one of its ENUM values")
            return value
        if not isinstance(value, int) or not 0 <= value < len(definition.enum_values):
            raise DbcError(line, f"{what}: ENUM index {value} is outside 0..{len(definition.enum_values) - 1}")
        return definition.enum_values[value]

    def _definition(self, line: int, name: str, statement: str) -> AttributeDefinition:
        definition = self._db.attribute_definitions.get(name)
        if definition is None:
            raise DbcError(line, f"{statement} uses attribute \"{name}\" that no BA_DEF_ defines")
        return definition

    def _apply_defaults(self) -> None:
        for (name, value), (_, line) in zip(self._parsed.defaults, self._parsed.default_lines):
            definition = self._definition(line, name, "BA_DEF_DEF_")
            definition.default = self._typed_value(line, definition, value, "BA_DEF_DEF_")

    def _apply_attributes(self) -> None:
        for ref in self._parsed.attributes:
            definition = self._definition(ref.line, ref.name, "BA_")
            if definition.object_type != ref.target.kind:
                expected = definition.object_type or "the network"
                found = ref.target.kind or "the network"
                raise DbcError(ref.line, f"BA_ \"{ref.name}\" is defined for {expected} but set on {found}")
            value = self._typed_value(ref.line, definition, ref.value, "BA_")
            self._store_attribute(ref.line, ref.name, ref.target, value)

    def _store_attribute(self, line: int, name: str, target: ObjectRef, value: AttributeValue) -> None:
        if target.kind == "BO_":
            message = self._message(line, target.message_id, "BA_")
            if message is not None:
                message.attributes[name] = value
                message.attribute_lines[name] = line
        elif target.kind == "SG_":
            signal = self._signal(line, target.message_id, target.name, "BA_")
            if signal is not None:
                signal.attributes[name] = value
                signal.attribute_lines[name] = line
        elif target.kind == "BU_":
            self._check_node(line, target.name, "BA_")

    # ----------------------------------------------------------------- other references
    def _apply_comments(self) -> None:
        for ref in self._parsed.comments:
            kind = ref.target.kind
            if kind == "":
                self._db.comment = ref.text
            elif kind == "BU_":
                self._check_node(ref.line, ref.target.name, "CM_")
            elif kind == "BO_":
                message = self._message(ref.line, ref.target.message_id, "CM_")
                if message is not None:
                    message.comment = ref.text
            elif kind == "SG_":
                signal = self._signal(ref.line, ref.target.message_id, ref.target.name, "CM_")
                if signal is not None:
                    signal.comment = ref.text

    def _apply_value_descriptions(self) -> None:
        for ref in self._parsed.value_descriptions:
            signal = self._signal(ref.line, ref.message_id, ref.signal, "VAL_")
            if signal is None:
                continue
            if signal.choices_line:
                raise DbcError(ref.line, f"signal '{signal.name}' has VAL_ descriptions twice "
                               f"(first on line {signal.choices_line})")
            entries = ref.entries
            if ref.table:
                if ref.table not in self._db.value_tables:
                    raise DbcError(ref.line, f"VAL_ refers to unknown value table '{ref.table}'")
                entries = self._db.value_tables[ref.table]
            signal.choices = list(entries)
            signal.choices_line = ref.line

    def _apply_value_types(self) -> None:
        for ref in self._parsed.value_types:
            signal = self._signal(ref.line, ref.message_id, ref.signal, "SIG_VALTYPE_")
            if signal is not None:
                signal.value_type = ref.value_type
                signal.value_type_line = ref.line

    def _apply_senders(self) -> None:
        for ref in self._parsed.senders:
            message = self._message(ref.line, ref.message_id, "BO_TX_BU_")
            if message is not None:
                message.senders.extend(ref.nodes)

    def _apply_mux_ranges(self) -> None:
        seen: Dict[tuple, int] = {}
        for ref in self._parsed.mux_ranges:
            signal = self._signal(ref.line, ref.message_id, ref.signal, "SG_MUL_VAL_")
            switch = self._signal(ref.line, ref.message_id, ref.switch, "SG_MUL_VAL_")
            if signal is None or switch is None:
                continue
            if switch.mux_kind != MUX_SWITCH:
                raise DbcError(ref.line, f"SG_MUL_VAL_: '{ref.switch}' is not the message's multiplexer switch "
                               "(M); cascaded extended multiplexing is not supported")
            if signal.mux_kind != MUX_SELECTED:
                raise DbcError(ref.line, f"SG_MUL_VAL_: signal '{ref.signal}' is not multiplexed (needs m<k>)")
            key = (ref.message_id, ref.signal)
            if key in seen:
                raise DbcError(ref.line, f"SG_MUL_VAL_ for '{ref.signal}' appears twice (first on line {seen[key]})")
            seen[key] = ref.line
            for low, high in ref.ranges:
                if low > high:
                    raise DbcError(ref.line, f"SG_MUL_VAL_ range {low}-{high} runs backwards")
            signal.mux_ranges = sorted(ref.ranges)

    def _resolve_frame_formats(self) -> None:
        for message in self._db.messages:
            message.is_extended = bool(message.dbc_id & EXTENDED_ID_FLAG)
            frame_format = message.attributes.get(FRAME_FORMAT_ATTRIBUTE)
            if not isinstance(frame_format, str):
                continue  # only an explicit BA_ counts: writers default it to StandardCAN for every frame
            text = frame_format.lower()
            if "extended" in text:
                message.is_extended = True
            elif "standard" in text and message.is_extended:
                raise DbcError(message.attribute_lines[FRAME_FORMAT_ATTRIBUTE],
                               f"message '{message.name}': VFrameFormat '{frame_format}' contradicts "
                               "the extended-frame bit 31 of its ID")

    def resolve(self) -> Database:
        self._apply_defaults()
        self._apply_attributes()
        self._apply_comments()
        self._apply_value_descriptions()
        self._apply_value_types()
        self._apply_senders()
        self._apply_mux_ranges()
        self._resolve_frame_formats()
        return self._db


def resolve_references(parsed: ParseResult) -> Database:
    return _Resolver(parsed).resolve()
