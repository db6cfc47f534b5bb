"""Writes the header-only C++17 codec for a checked database (shape: the dbcgen contract).

Everything the generated functions need is decided here, at generation time, so that the
C++ contains no comparison that is always true or false (GCC and clang warn about those).
"""

from __future__ import annotations

import struct
from fractions import Fraction
from typing import Dict, List, Optional, Sequence, Tuple

from cpp_names import choice_names
from dbc_model import INTEL, MUX_SELECTED, MUX_SWITCH, VALUE_FLOAT32, AttributeValue, Database, \
    Message, Signal, integral_value
from layout_checks import CYCLE_TIME_ATTRIBUTE, E2E_DATA_ID_ATTRIBUTE, START_VALUE_ATTRIBUTE
from raw_ranges import EncodableRange, encodable_range, has_physical_range, width_range

_INT64_MIN = -(1 << 63)


# ------------------------------------------------------------------------ literals and comments
def raw_type_of(signal: Signal) -> Tuple[str, int, int]:
    """C++ type holding the raw value, with that type's own range."""
    for bits in (8, 16, 32, 64):
        if signal.bit_length <= bits:
            if signal.is_signed and not signal.is_float:
                return f"std::int{bits}_t", -(1 << (bits - 1)), (1 << (bits - 1)) - 1
            return f"std::uint{bits}_t", 0, (1 << bits) - 1
    raise AssertionError("bit length checked to be at most 64")


def int_literal(value: int, signed: bool) -> str:
    if not signed:
        return f"{value}u" if value <= 0xFFFFFFFF else f"{value}ull"
    if value == _INT64_MIN:
        return "(-9223372036854775807 - 1)"
    return str(value)


def double_literal(value: Fraction) -> str:
    text = repr(float(value))
    return text if any(c in text for c in ".eE") else text + ".0"


def string_literal(text: str) -> str:
    """A narrow literal holding the UTF-8 bytes; non-ASCII goes as octal escapes (never greedy)."""
    out = []
    for byte in text.encode("utf-8"):
        char = chr(byte)
        if char in '"\\':
            out.append("\\" + char)
        elif 0x20 <= byte < 0x7F:
            out.append(char)
        else:
            out.append(f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


def comment_lines(text: str, indent: str) -> List[str]:
    lines = []
    for raw_line in text.replace("\r\n", "\n").replace("\r", "\n").split("\n"):
        line = "".join(c if c >= " " or c == "\t" else " " for c in raw_line).rstrip()
        if line.endswith("\\"):  # a trailing backslash would splice the next source line into the comment
            line += " "
            line = line.rstrip() + "(\\)"
        lines.append(f"{indent}// {line}".rstrip())
    return lines


def _attribute_or_default(db: Database, attributes: Dict[str, AttributeValue], name: str) -> Optional[AttributeValue]:
    if name in attributes:
        return attributes[name]
    definition = db.attribute_definitions.get(name)
    return definition.default if definition is not None else None


def _order_text(signal: Signal) -> str:
    return "Intel" if signal.byte_order == INTEL else "Motorola"


def _float_bits(signal: Signal, value: float) -> int:
    if signal.value_type == VALUE_FLOAT32:
        return struct.unpack("<I", struct.pack("<f", value))[0]
    return struct.unpack("<Q", struct.pack("<d", value))[0]


class _SignalFacts:
    """What the generated code of one signal depends on, computed once."""

    def __init__(self, signal: Signal) -> None:
        self.signal = signal
        self.type_name, self.type_min, self.type_max = raw_type_of(signal)
        self.type_signed = self.type_name.startswith("std::int")
        if signal.is_float:
            low, high = width_range(signal)
            self.range = EncodableRange(low, high, None, False)
        else:
            self.range = encodable_range(signal)
        self.has_sna = self.range.sna is not None

    def literal(self, value: int) -> str:
        return int_literal(value, self.type_signed)

    @property
    def mux_value(self) -> int:
        if self.signal.mux_kind == MUX_SWITCH:
            return -2
        if self.signal.mux_kind == MUX_SELECTED:
            return self.signal.mux_value
        return -1


# ------------------------------------------------------------------------ signal structs
class _SignalWriter:
    def __init__(self, facts: _SignalFacts, out: List[str]) -> None:
        self.f = facts
        self.s = facts.signal
        self.out = out

    def _line(self, text: str = "") -> None:
        self.out.append(("    " + text) if text else "")

    def write(self) -> None:
        self._description()
        self.out.append(f"  struct {self.s.name} {{")
        self._constants()
        self._choices()
        self._is_sna()
        if self.s.is_float:
            self._float_functions()
        else:
            self._is_in_range()
            self._encode()
            self._decode()
        self.out.append("  };")
        self.out.append("")

    def _description(self) -> None:
        s = self.s
        sign = "-" if s.is_signed else "+"
        order = "1" if s.byte_order == INTEL else "0"
        range_text = f"[{s.minimum.text}|{s.maximum.text}]"
        kind = {0: "", 1: ", float32", 2: ", float64"}[s.value_type]
        mux = ""
        if s.mux_kind == MUX_SWITCH:
            mux = ", multiplexer switch"
        elif s.mux_kind == MUX_SELECTED:
            mux = ", multiplexed for " + ", ".join(str(lo) if lo == hi else f"{lo}..{hi}" for lo, hi in s.mux_ranges)
        unspecified = "" if has_physical_range(s) else ", physical range unspecified"
        raw = "" if s.is_float else f", raw {self.f.range.raw_min}..{self.f.range.raw_max}"
        self.out.extend(comment_lines(
            f"{s.name}: {s.start_bit}|{s.bit_length}@{order}{sign} ({s.factor.text},{s.offset.text}) "
            f'{range_text} "{s.unit}"{kind}{mux}{unspecified}{raw}', "  "))
        if s.comment:
            self.out.extend(comment_lines(s.comment, "  "))

    def _constants(self) -> None:
        s, f = self.s, self.f
        self._line(f"static constexpr const char* kName = {string_literal(s.name)};")
        self._line(f"static constexpr const char* kUnit = {string_literal(s.unit)};")
        self._line(f"using raw_type = {f.type_name};")
        self._line(f"static constexpr unsigned kStartBit = {s.start_bit}u;")
        self._line(f"static constexpr unsigned kBitLength = {s.bit_length}u;")
        order = "kIntel" if s.byte_order == INTEL else "kMotorola"
        self._line(f"static constexpr mu::dbc::ByteOrder kByteOrder = mu::dbc::ByteOrder::{order};")
        self._line(f"static constexpr bool kIsSigned = {'true' if s.is_signed else 'false'};")
        self._line(f"static constexpr bool kIsFloat = {'true' if s.is_float else 'false'};")
        self._line(f"static constexpr double kFactor = {double_literal(s.factor.exact)};")
        self._line(f"static constexpr double kOffset = {double_literal(s.offset.exact)};")
        self._line(f"static constexpr double kMinimum = {double_literal(s.minimum.exact)};")
        self._line(f"static constexpr double kMaximum = {double_literal(s.maximum.exact)};")
        self._line(f"static constexpr bool kHasPhysicalRange = {'true' if has_physical_range(s) else 'false'};")
        self._line(f"static constexpr int kMuxValue = {f.mux_value};")
        self._line(f"static constexpr bool kHasSna = {'true' if f.has_sna else 'false'};")
        self._line(f"static constexpr raw_type kSna = {f.literal(f.range.sna if f.has_sna else 0)};")
        self._line(f"static constexpr raw_type kRawMin = {f.literal(f.range.raw_min)};")
        self._line(f"static constexpr raw_type kRawMax = {f.literal(f.range.raw_max)};")

    def _choices(self) -> None:
        names = choice_names(self.s.choices)
        if not names:
            self._line("enum class Choice : raw_type {};")
            return
        self._line("enum class Choice : raw_type {")
        for name, value in names:
            self._line(f"  {name} = {self.f.literal(value)},")
        self._line("};")

    def _is_sna(self) -> None:
        if self.f.has_sna:
            self._line("static constexpr bool is_sna(raw_type raw) { return raw == kSna; }")
        else:
            self._line("static constexpr bool is_sna(raw_type /*raw*/) { return false; }")

    def _is_in_range(self) -> None:
        f = self.f
        checks = []
        if f.range.raw_min > f.type_min:
            checks.append("raw >= kRawMin")
        if f.range.raw_max < f.type_max:
            checks.append("raw <= kRawMax")
        if f.range.sna_inside:
            checks.append("raw != kSna")
        if not checks:
            self._line("static constexpr bool is_in_range(raw_type /*raw*/) { return true; }")
            return
        self._line(f"static constexpr bool is_in_range(raw_type raw) {{ return {' && '.join(checks)}; }}")

    def _encode(self) -> None:
        scaled = "mu::dbc::unscale(physical, kFactor, kOffset)"
        self._line("// Rounds to nearest and saturates into [kRawMin, kRawMax] (never kSna); NaN gives kRawMin.")
        self._line("template <typename T>")
        self._line("static constexpr raw_type encode(T physical) {")
        rounded = f"mu::dbc::round_saturate<raw_type>({scaled}, kRawMin, kRawMax)"
        if self.f.range.sna_inside:
            self._line(f"  return mu::dbc::step_off_code<raw_type>({rounded}, kSna, {scaled}, kRawMin, kRawMax);")
        else:
            self._line(f"  return {rounded};")
        self._line("}")

    def _decode(self) -> None:
        self._line("template <typename T>")
        self._line("static constexpr T decode(raw_type raw) { return mu::dbc::scale<T>(raw, kFactor, kOffset); }")

    def _float_functions(self) -> None:
        s = self.s
        bits_type = "float" if s.value_type == VALUE_FLOAT32 else "double"
        has_range = "true" if has_physical_range(s) else "false"
        self._line("// Finite and, when [min|max] is given, inside it.")
        self._line("static MU_DBC_BIT_CAST_CONSTEXPR bool is_in_range(raw_type raw) {")
        self._line(f"  return mu::dbc::is_finite_within(decode<double>(raw), {has_range}, kMinimum, kMaximum);")
        self._line("}")
        value = "static_cast<mu::dbc::real_t<T>>(physical)"
        note = ""
        if has_physical_range(s):
            value = f"mu::dbc::clamp_physical({value}, kMinimum, kMaximum)"
            note = ", clamped into [kMinimum, kMaximum] first (NaN gives kMinimum)"
        self._line(f"// The IEEE 754 {bits_type} bit pattern of (physical - kOffset) / kFactor{note}.")
        self._line("template <typename T>")
        self._line("static MU_DBC_BIT_CAST_CONSTEXPR raw_type encode(T physical) {")
        scaled = f"mu::dbc::unscale({value}, kFactor, kOffset)"
        self._line(f"  return mu::dbc::bit_cast<raw_type>(static_cast<{bits_type}>({scaled}));")
        self._line("}")
        self._line("template <typename T>")
        self._line("static MU_DBC_BIT_CAST_CONSTEXPR T decode(raw_type raw) {")
        self._line(f"  return mu::dbc::scale<T>(mu::dbc::bit_cast<{bits_type}>(raw), kFactor, kOffset);")
        self._line("}")


# ------------------------------------------------------------------------ message structs
class _MessageWriter:
    def __init__(self, db: Database, message: Message, out: List[str]) -> None:
        self.db = db
        self.m = message
        self.out = out
        self.facts = [_SignalFacts(signal) for signal in message.signals]
        self.switch = next((f for f in self.facts if f.signal.mux_kind == MUX_SWITCH), None)

    def _line(self, text: str = "", depth: int = 1) -> None:
        self.out.append(("  " * depth + text) if text else "")

    def write(self) -> None:
        self._description()
        self.out.append(f"struct {self.m.name} {{")
        self._constants()
        self._line()
        for facts in self.facts:
            _SignalWriter(facts, self.out).write()
        self._raw_struct()
        self._init()
        self._pack()
        self._unpack()
        self._for_each_signal("Raw&")
        self._for_each_signal("const Raw&")
        self.out.append("};")
        self.out.append("")

    def _description(self) -> None:
        m = self.m
        senders = [name for name in [m.transmitter] + m.senders if name and name != "Vector__XXX"]
        sent_by = f", sent by {', '.join(senders)}" if senders else ""
        kind = "extended" if m.is_extended else "standard"
        self.out.extend(comment_lines(f"{m.name}: {kind} ID 0x{m.frame_id:X}, {m.length} bytes{sent_by}.", ""))
        if m.comment:
            self.out.extend(comment_lines(m.comment, ""))

    def _constants(self) -> None:
        m = self.m
        id_digits = 8 if m.is_extended else 3
        cycle = integral_value(_attribute_or_default(self.db, m.attributes, CYCLE_TIME_ATTRIBUTE))
        cycle = cycle if cycle is not None and 0 <= cycle <= 0xFFFFFFFF else 0
        data_id = integral_value(m.attributes.get(E2E_DATA_ID_ATTRIBUTE))
        self._line(f"static constexpr const char* kName = {string_literal(m.name)};")
        self._line(f"static constexpr std::uint32_t kFrameId = 0x{m.frame_id:0{id_digits}X}u;")
        self._line(f"static constexpr bool kIsExtended = {'true' if m.is_extended else 'false'};")
        self._line(f"static constexpr std::size_t kLength = {m.length}u;")
        self._line(f"static constexpr std::uint32_t kCycleTimeMs = {cycle}u;")
        self._line(f"static constexpr bool kHasE2e = {'true' if data_id is not None else 'false'};")
        self._line(f"static constexpr std::uint16_t kE2eDataId = 0x{(data_id or 0):04X}u;")

    def _raw_struct(self) -> None:
        self._line("// Raw values as on the bus.")
        if not self.facts:
            self._line("struct Raw {};")
        else:
            self._line("struct Raw {")
            for facts in self.facts:
                self._line(f"{facts.type_name} {facts.signal.name}{{}};", 2)
            self._line("};")
        self._line()

    def _start_value(self, facts: _SignalFacts) -> int:
        value = _attribute_or_default(self.db, facts.signal.attributes, START_VALUE_ATTRIBUTE)
        if value is None or isinstance(value, str):
            return 0
        if facts.signal.is_float:
            return _float_bits(facts.signal, float(value))
        value = integral_value(value)
        return value if value is not None and facts.type_min <= value <= facts.type_max else 0

    def _init(self) -> None:
        starts = [(facts, self._start_value(facts)) for facts in self.facts]
        starts = [(facts, value) for facts, value in starts if value != 0]
        self._line("// GenSigStartValue where the DBC gives one, else 0.")
        if not starts:
            self._line("static constexpr Raw init() { return Raw{}; }")
            self._line()
            return
        self._line("static constexpr Raw init() {")
        self._line("Raw raw{};", 2)
        for facts, value in starts:
            self._line(f"raw.{facts.signal.name} = {facts.literal(value)};", 2)
        self._line("return raw;", 2)
        self._line("}")
        self._line()

    def _mux_groups(self) -> List[Tuple[Sequence[Tuple[int, int]], List[_SignalFacts]]]:
        groups: List[Tuple[Sequence[Tuple[int, int]], List[_SignalFacts]]] = []
        for facts in self.facts:
            if facts.signal.mux_kind != MUX_SELECTED:
                continue
            ranges = tuple(facts.signal.mux_ranges)
            for key, members in groups:
                if key == ranges:
                    members.append(facts)
                    break
            else:
                groups.append((ranges, [facts]))
        return groups

    def _mux_condition(self, ranges: Sequence[Tuple[int, int]], holder: str) -> str:
        switch = self.switch
        assert switch is not None
        field = f"{holder}.{switch.signal.name}"

        def typed(value: int) -> str:
            return f"static_cast<{switch.type_name}>({switch.literal(value)})"

        terms = []
        for low, high in ranges:
            if low == high:
                terms.append(f"{field} == {typed(low)}")
                continue
            parts = []
            if low > switch.type_min:
                parts.append(f"{field} >= {typed(low)}")
            if high < switch.type_max:
                parts.append(f"{field} <= {typed(high)}")
            terms.append("(" + " && ".join(parts) + ")" if parts else "true")
        return " || ".join(terms)

    @staticmethod
    def _insert_call(facts: _SignalFacts) -> str:
        s = facts.signal
        order = "kIntel" if s.byte_order == INTEL else "kMotorola"
        return (f"mu::dbc::insert_bits(dst, {s.start_bit}u, {s.bit_length}u, mu::dbc::ByteOrder::{order}, "
                f"static_cast<std::uint64_t>(src.{s.name}));")

    @staticmethod
    def _extract_statement(facts: _SignalFacts) -> str:
        s = facts.signal
        order = "kIntel" if s.byte_order == INTEL else "kMotorola"
        extracted = f"mu::dbc::extract_bits(src, {s.start_bit}u, {s.bit_length}u, mu::dbc::ByteOrder::{order})"
        if facts.type_signed:
            extracted = f"mu::dbc::sign_extend({extracted}, {s.bit_length}u)"
        return f"dst.{s.name} = static_cast<{facts.type_name}>({extracted});"

    def _per_signal_body(self, statement, holder: str) -> None:
        for facts in self.facts:
            if facts.signal.mux_kind != MUX_SELECTED:
                self._line(statement(facts), 2)
        for ranges, members in self._mux_groups():
            self._line(f"if ({self._mux_condition(ranges, holder)}) {{", 2)
            for facts in members:
                self._line(statement(facts), 3)
            self._line("}", 2)

    def _size_guard(self) -> None:
        if self.m.length == 0:
            self._line("static_cast<void>(size);", 2)
            return
        self._line("if (size < kLength) {", 2)
        self._line("return -1;", 3)
        self._line("}", 2)

    def _pack(self) -> None:
        self._line("// Zero-fills kLength bytes and writes every signal the switch selects; -1 when size < kLength.")
        src = "src" if self.facts else "/*src*/"
        self._line(f"static constexpr int pack(std::uint8_t* dst, std::size_t size, const Raw& {src}) {{")
        self._size_guard()
        if self.m.length:
            self._line("mu::dbc::clear_payload(dst, kLength);", 2)
        else:
            self._line("static_cast<void>(dst);", 2)
        self._per_signal_body(self._insert_call, "src")
        self._line("return static_cast<int>(kLength);", 2)
        self._line("}")
        self._line()

    def _unpack(self) -> None:
        self._line("// 0, or -1 when size < kLength; fields of signals the switch does not select are left as they are.")
        dst, src = ("dst", "src") if self.facts else ("/*dst*/", "/*src*/")
        self._line(f"static constexpr int unpack(Raw& {dst}, const std::uint8_t* {src}, std::size_t size) {{")
        self._size_guard()
        self._per_signal_body(self._extract_statement, "dst")
        self._line("return 0;", 2)
        self._line("}")
        self._line()

    def _for_each_signal(self, raw_parameter: str) -> None:
        self._line("template <typename F>")
        if not self.facts:
            self._line(f"static constexpr void for_each_signal({raw_parameter} /*raw*/, F&& /*f*/) {{}}")
            return
        self._line(f"static constexpr void for_each_signal({raw_parameter} raw, F&& f) {{")
        for facts in self.facts:
            # Qualified: a signal may share its name with the template parameter F or a parameter.
            self._line(f"f({self.m.name}::{facts.signal.name}{{}}, raw.{facts.signal.name});", 2)
        self._line("}")


# ------------------------------------------------------------------------ file
def emit_header(db: Database, namespace: str, source_name: str) -> str:
    out: List[str] = [f"#pragma once  // Generated by dbcgen.py from {source_name}; do not edit."]
    if db.comment:
        out.extend(comment_lines(db.comment, ""))
    out += ["", "#include <cstddef>", "#include <cstdint>", "#include <type_traits>", "",
            '#include "can_dbc/bits.hpp"', "", f"namespace {namespace} {{", ""]
    for message in db.messages:
        _MessageWriter(db, message, out).write()
    out.append("// Calls f(Message{}) for every message, in DBC order.")
    out.append("template <typename F>")
    if not db.messages:
        out.append("constexpr void for_each_message(F&& /*f*/) {}")
    else:
        out.append("constexpr void for_each_message(F&& f) {")
        for message in db.messages:
            out.append(f"  f(::{namespace}::{message.name}{{}});")
        out.append("}")
    out += ["", f"}}  // namespace {namespace}", ""]
    return "\n".join(out)
