"""Recursive-descent parser for the DBC sections the generator uses (docs/background.md 2.1).

Statements that refer to messages or signals (CM_, BA_, VAL_, SIG_VALTYPE_, BO_TX_BU_,
SG_MUL_VAL_) are collected as references and resolved by dbc_references once the whole file
is read, because writers are free to order sections as they like.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from fractions import Fraction
from typing import List, Optional, Tuple

from dbc_errors import DbcError
from dbc_lexer import IDENT, NUMBER, PUNCT, STRING, Token, tokenize
from dbc_model import (
    INTEL,
    MOTOROLA,
    MUX_SELECTED,
    MUX_SWITCH,
    AttributeDefinition,
    AttributeValue,
    Database,
    Message,
    Number,
    Signal,
)

# Sections the generator has no use for; each runs up to its ';'.
SKIPPED_SECTIONS = frozenset(
    """EV_ ENVVAR_DATA_ EV_DATA_ SGTYPE_ SGTYPE_VAL_ BA_DEF_SGTYPE_ BA_SGTYPE_ SIG_TYPE_REF_
    SIG_GROUP_ SIGTYPE_VALTYPE_ BA_DEF_REL_ BA_REL_ BA_DEF_DEF_REL_ BU_SG_REL_ BU_EV_REL_
    BU_BO_REL_ CAT_DEF_ CAT_ FILTER NS_DESC_""".split())
HANDLED_SECTIONS = frozenset(
    """VERSION NS_ BS_ BU_ VAL_TABLE_ BO_ SG_ BO_TX_BU_ CM_ BA_DEF_ BA_DEF_DEF_ BA_ VAL_
    SIG_VALTYPE_ SG_MUL_VAL_""".split())
SECTION_KEYWORDS = SKIPPED_SECTIONS | HANDLED_SECTIONS
OBJECT_KEYWORDS = ("BU_", "BO_", "SG_", "EV_")
ATTRIBUTE_TYPES = ("INT", "HEX", "FLOAT", "STRING", "ENUM")

# CANdb++ keeps signals that belong to no frame in this pseudo-message; it is not a frame.
INDEPENDENT_SIGNALS_ID = 0xC0000000

_MUX_RE = re.compile(r"(?:M|m([0-9]+)(M?))\Z")


@dataclass
class ObjectRef:
    """The object a CM_ or BA_ statement is about: network, node, message or signal."""

    kind: str  # "", "BU_", "BO_", "SG_", "EV_"
    name: str = ""  # node, signal or environment variable name
    message_id: int = 0


@dataclass
class CommentRef:
    line: int
    target: ObjectRef
    text: str


@dataclass
class AttributeRef:
    line: int
    name: str
    target: ObjectRef
    value: AttributeValue


@dataclass
class ValueDescriptionRef:
    line: int
    message_id: int
    signal: str
    entries: List[Tuple[int, str]]
    table: str = ""  # set when the signal names a VAL_TABLE_ instead of listing entries


@dataclass
class ValueTypeRef:
    line: int
    message_id: int
    signal: str
    value_type: int


@dataclass
class SenderRef:
    line: int
    message_id: int
    nodes: List[str]


@dataclass
class MuxRangesRef:
    line: int
    message_id: int
    signal: str
    switch: str
    ranges: List[Tuple[int, int]]


@dataclass
class ParseResult:
    database: Database
    ignored_message_ids: List[int] = field(default_factory=list)
    comments: List[CommentRef] = field(default_factory=list)
    attributes: List[AttributeRef] = field(default_factory=list)
    default_lines: List[Tuple[str, int]] = field(default_factory=list)  # (attribute, line) of BA_DEF_DEF_
    defaults: List[Tuple[str, AttributeValue]] = field(default_factory=list)
    value_descriptions: List[ValueDescriptionRef] = field(default_factory=list)
    value_types: List[ValueTypeRef] = field(default_factory=list)
    senders: List[SenderRef] = field(default_factory=list)
    mux_ranges: List[MuxRangesRef] = field(default_factory=list)


class Parser:
    def __init__(self, tokens: List[Token]) -> None:
        self._tokens = tokens
        self._pos = 0
        self._result = ParseResult(Database())
        self._current_message: Optional[Message] = None  # the BO_ that SG_ lines attach to
        self._in_ignored_message = False

    # ----------------------------------------------------------------- token helpers
    def _peek(self, ahead: int = 0) -> Optional[Token]:
        index = self._pos + ahead
        return self._tokens[index] if index < len(self._tokens) else None

    def _line(self) -> int:
        token = self._peek()
        if token is not None:
            return token.line
        return self._tokens[-1].line if self._tokens else 1

    def _fail(self, expected: str) -> DbcError:
        token = self._peek()
        found = token.describe() if token is not None else "end of file"
        return DbcError(self._line(), f"expected {expected}, found {found}")

    def _advance(self) -> Token:
        token = self._tokens[self._pos]
        self._pos += 1
        return token

    def _at_punct(self, char: str) -> bool:
        token = self._peek()
        return token is not None and token.kind == PUNCT and token.text == char

    def _accept_punct(self, char: str) -> bool:
        if self._at_punct(char):
            self._pos += 1
            return True
        return False

    def _expect_punct(self, char: str, context: str) -> Token:
        if not self._at_punct(char):
            raise self._fail(f"'{char}' {context}")
        return self._advance()

    def _expect_kind(self, kind: str, what: str) -> Token:
        token = self._peek()
        if token is None or token.kind != kind:
            raise self._fail(what)
        return self._advance()

    def _expect_ident(self, what: str) -> str:
        return self._expect_kind(IDENT, what).text

    def _expect_string(self, what: str) -> str:
        return self._expect_kind(STRING, what).text

    def _expect_number(self, what: str) -> Number:
        negative = False
        if self._at_punct("-") or self._at_punct("+"):
            negative = self._advance().text == "-"
        token = self._expect_kind(NUMBER, what)
        text = token.text
        if text[:2].lower() == "0x":
            exact = Fraction(int(text, 16))
        else:
            exact = Fraction(text)
        if negative:
            exact = -exact
        return Number(exact, ("-" if negative else "") + text)

    def _expect_int(self, what: str) -> int:
        line = self._line()
        number = self._expect_number(what)
        if number.exact.denominator != 1 or not re.fullmatch(r"-?(?:0[xX][0-9A-Fa-f]+|[0-9]+)", number.text):
            raise DbcError(line, f"expected {what} (an integer), found '{number.text}'")
        return int(number.exact)

    def _expect_end(self, statement: str) -> None:
        self._expect_punct(";", f"at the end of {statement}")

    def _skip_to_semicolon(self, keyword: str, line: int) -> None:
        while self._peek() is not None:
            token = self._advance()
            if token.kind == PUNCT and token.text == ";":
                return
        raise DbcError(line, f"expected ';' at the end of {keyword}, found end of file")

    def _attribute_value(self, what: str) -> AttributeValue:
        token = self._peek()
        if token is not None and token.kind == STRING:
            return self._advance().text
        number = self._expect_number(what)
        return int(number.exact) if number.exact.denominator == 1 and "." not in number.text else number.exact

    # ----------------------------------------------------------------- top level
    def parse(self) -> ParseResult:
        while self._peek() is not None:
            token = self._peek()
            if token.kind != IDENT or token.text not in SECTION_KEYWORDS:
                raise self._fail("a section keyword (BO_, SG_, CM_, BA_, VAL_, ...)")
            self._advance()
            keyword = token.text
            if keyword not in ("BO_", "SG_"):  # SG_ lines attach only to the BO_ right above them
                self._current_message = None
                self._in_ignored_message = False
            if keyword in SKIPPED_SECTIONS:
                self._skip_to_semicolon(keyword, token.line)
            else:
                getattr(self, "_parse_" + keyword.strip("_").lower())(token)
        return self._result

    def _rest_of_line(self, keyword: Token, continue_indented: bool) -> List[Token]:
        """Tokens on the keyword's line, and (for lists) on the indented lines that follow."""
        taken: List[Token] = []
        while self._peek() is not None:
            token = self._peek()
            same_line = token.line == keyword.line
            continued = continue_indented and token.indented and token.kind == IDENT \
                and token.text not in ("SG_", "BO_")
            if not (same_line or continued):
                break
            taken.append(self._advance())
        return taken

    def _parse_version(self, keyword: Token) -> None:
        self._result.database.version = self._expect_string("the version string after VERSION")

    def _parse_ns(self, keyword: Token) -> None:
        self._expect_punct(":", "after NS_")
        self._rest_of_line(keyword, continue_indented=True)

    def _parse_bs(self, keyword: Token) -> None:
        self._expect_punct(":", "after BS_")
        self._rest_of_line(keyword, continue_indented=False)

    def _parse_bu(self, keyword: Token) -> None:
        self._expect_punct(":", "after BU_")
        for token in self._rest_of_line(keyword, continue_indented=True):
            if token.kind != IDENT:
                raise DbcError(token.line, f"expected a node name in BU_, found {token.describe()}")
            self._result.database.nodes.append(token.text)

    def _value_entries(self, statement: str) -> List[Tuple[int, str]]:
        entries: List[Tuple[int, str]] = []
        while not self._at_punct(";"):
            value = self._expect_int(f"a raw value or ';' in {statement}")
            entries.append((value, self._expect_string(f"the description of value {value} in {statement}")))
        self._expect_end(statement)
        return entries

    def _parse_val_table(self, keyword: Token) -> None:
        name = self._expect_ident("the value table name after VAL_TABLE_")
        tables = self._result.database.value_tables
        if name in tables:
            raise DbcError(keyword.line, f"value table '{name}' is defined twice")
        tables[name] = self._value_entries("VAL_TABLE_")

    # ----------------------------------------------------------------- messages and signals
    def _parse_bo(self, keyword: Token) -> None:
        dbc_id = self._expect_int("the message ID after BO_")
        name_token = self._expect_kind(IDENT, "the message name after the ID")
        self._expect_punct(":", "after the message name")
        length = self._expect_int("the message length (DLC in bytes)")
        transmitter = ""
        token = self._peek()
        if token is not None and token.kind == IDENT and token.line == name_token.line \
                and token.text not in SECTION_KEYWORDS:
            transmitter = self._advance().text
        if dbc_id == INDEPENDENT_SIGNALS_ID:
            self._result.ignored_message_ids.append(dbc_id)
            self._current_message = None
            self._in_ignored_message = True
            return
        message = Message(dbc_id, name_token.text, keyword.line, length, transmitter)
        self._result.database.messages.append(message)
        self._current_message = message
        self._in_ignored_message = False

    def _mux_indicator(self, signal: Signal) -> None:
        token = self._peek()
        if token is None or token.kind != IDENT:
            return
        match = _MUX_RE.match(token.text)
        if not match:
            raise self._fail("a multiplexer indicator (M or m<k>) or ':' after the signal name")
        self._advance()
        if match.group(2):
            raise DbcError(token.line, f"signal '{signal.name}': extended multiplexing ('{token.text}', a "
                           "multiplexed signal that is itself a switch) is not supported")
        if match.group(1) is None:
            signal.mux_kind = MUX_SWITCH
        else:
            signal.mux_kind = MUX_SELECTED
            signal.mux_value = int(match.group(1))
            signal.mux_ranges = [(signal.mux_value, signal.mux_value)]

    def _byte_order_and_sign(self) -> Tuple[str, bool]:
        order = self._expect_kind(NUMBER, "the byte order (0 Motorola or 1 Intel) after '@'")
        if order.text not in ("0", "1"):
            raise DbcError(order.line, f"expected the byte order 0 (Motorola) or 1 (Intel), found '{order.text}'")
        if not (self._at_punct("+") or self._at_punct("-")):
            raise self._fail("the sign '+' (unsigned) or '-' (signed) after the byte order")
        signed = self._advance().text == "-"
        return (INTEL if order.text == "1" else MOTOROLA), signed

    def _parse_sg(self, keyword: Token) -> None:
        if self._current_message is None and not self._in_ignored_message:
            raise DbcError(keyword.line, "SG_ outside a message: a signal must follow its BO_ line")
        name = self._expect_ident("the signal name after SG_")
        signal = Signal(name, keyword.line, 0, 0, INTEL, False, Number(Fraction(1), "1"),
                        Number(Fraction(0), "0"), Number(Fraction(0), "0"), Number(Fraction(0), "0"), "", [])
        self._mux_indicator(signal)
        self._expect_punct(":", "after the signal name (or multiplexer indicator)")
        signal.start_bit = self._expect_int("the start bit")
        self._expect_punct("|", "between start bit and length")
        signal.bit_length = self._expect_int("the bit length")
        self._expect_punct("@", "before the byte order")
        signal.byte_order, signal.is_signed = self._byte_order_and_sign()
        self._expect_punct("(", "before the factor")
        signal.factor = self._expect_number("the factor")
        self._expect_punct(",", "between factor and offset")
        signal.offset = self._expect_number("the offset")
        self._expect_punct(")", "after the offset")
        self._expect_punct("[", "before the minimum")
        signal.minimum = self._expect_number("the minimum")
        self._expect_punct("|", "between minimum and maximum")
        signal.maximum = self._expect_number("the maximum")
        self._expect_punct("]", "after the maximum")
        signal.unit = self._expect_string("the unit string")
        unit_end_line = self._tokens[self._pos - 1].line + signal.unit.count("\n")
        while self._peek() is not None and self._peek().line == unit_end_line and \
                (self._peek().kind == IDENT or self._at_punct(",")):
            token = self._advance()
            if token.kind == IDENT:
                signal.receivers.append(token.text)
        if self._current_message is not None:
            self._current_message.signals.append(signal)

    # ----------------------------------------------------------------- references
    def _parse_bo_tx_bu(self, keyword: Token) -> None:
        message_id = self._expect_int("the message ID after BO_TX_BU_")
        self._expect_punct(":", "after the message ID")
        nodes = [self._expect_ident("a transmitter node name")]
        while not self._at_punct(";"):
            self._accept_punct(",")
            nodes.append(self._expect_ident("a transmitter node name or ';'"))
        self._expect_end("BO_TX_BU_")
        self._result.senders.append(SenderRef(keyword.line, message_id, nodes))

    def _object_ref(self, statement: str) -> ObjectRef:
        token = self._peek()
        if token is None or token.kind != IDENT:
            return ObjectRef("")
        if token.text not in OBJECT_KEYWORDS:
            raise self._fail(f"BU_, BO_, SG_, EV_ or the value in {statement}")
        kind = self._advance().text
        if kind in ("BU_", "EV_"):
            return ObjectRef(kind, self._expect_ident(f"a name after {kind} in {statement}"))
        message_id = self._expect_int(f"the message ID after {kind} in {statement}")
        name = self._expect_ident(f"the signal name in {statement}") if kind == "SG_" else ""
        return ObjectRef(kind, name, message_id)

    def _parse_cm(self, keyword: Token) -> None:
        target = self._object_ref("CM_")
        text = self._expect_string("the comment string in CM_")
        self._expect_end("CM_")
        self._result.comments.append(CommentRef(keyword.line, target, text))

    def _parse_ba_def(self, keyword: Token) -> None:
        object_type = ""
        token = self._peek()
        if token is not None and token.kind == IDENT and token.text in OBJECT_KEYWORDS:
            object_type = self._advance().text
        name = self._expect_string("the attribute name (a string) in BA_DEF_")
        type_token = self._peek()
        value_type = self._expect_ident("the attribute type INT, HEX, FLOAT, STRING or ENUM")
        if value_type not in ATTRIBUTE_TYPES:
            raise DbcError(type_token.line, f"expected the attribute type INT, HEX, FLOAT, STRING or ENUM, "
                           f"found '{value_type}'")
        definition = AttributeDefinition(name, keyword.line, object_type, value_type)
        if value_type in ("INT", "HEX"):
            definition.minimum = Fraction(self._expect_int(f"the {value_type} minimum"))
            definition.maximum = Fraction(self._expect_int(f"the {value_type} maximum"))
        elif value_type == "FLOAT":
            definition.minimum = self._expect_number("the FLOAT minimum").exact
            definition.maximum = self._expect_number("the FLOAT maximum").exact
        elif value_type == "ENUM":
            while not self._at_punct(";"):
                if definition.enum_values:
                    self._accept_punct(",")
                definition.enum_values.append(self._expect_string("an ENUM value string or ';'"))
        self._expect_end("BA_DEF_")
        definitions = self._result.database.attribute_definitions
        if name in definitions:
            raise DbcError(keyword.line, f"attribute '{name}' is defined twice "
                           f"(first on line {definitions[name].line})")
        definitions[name] = definition

    def _parse_ba_def_def(self, keyword: Token) -> None:
        name = self._expect_string("the attribute name (a string) in BA_DEF_DEF_")
        value = self._attribute_value("the default value in BA_DEF_DEF_")
        self._expect_end("BA_DEF_DEF_")
        self._result.defaults.append((name, value))
        self._result.default_lines.append((name, keyword.line))

    def _parse_ba(self, keyword: Token) -> None:
        name = self._expect_string("the attribute name (a string) in BA_")
        target = self._object_ref("BA_")
        value = self._attribute_value("the attribute value in BA_")
        self._expect_end("BA_")
        self._result.attributes.append(AttributeRef(keyword.line, name, target, value))

    def _parse_val(self, keyword: Token) -> None:
        token = self._peek()
        if token is not None and token.kind == IDENT:  # value descriptions of an environment variable
            self._skip_to_semicolon("VAL_", keyword.line)
            return
        message_id = self._expect_int("the message ID (or environment variable) after VAL_")
        signal = self._expect_ident("the signal name in VAL_")
        token = self._peek()
        if token is not None and token.kind == IDENT:
            table = self._advance().text
            self._expect_end("VAL_")
            self._result.value_descriptions.append(ValueDescriptionRef(keyword.line, message_id, signal, [], table))
            return
        entries = self._value_entries("VAL_")
        self._result.value_descriptions.append(ValueDescriptionRef(keyword.line, message_id, signal, entries))

    def _parse_sig_valtype(self, keyword: Token) -> None:
        message_id = self._expect_int("the message ID after SIG_VALTYPE_")
        signal = self._expect_ident("the signal name in SIG_VALTYPE_")
        self._accept_punct(":")
        line = self._line()
        value_type = self._expect_int("the value type 0 (integer), 1 (float32) or 2 (float64)")
        if value_type not in (0, 1, 2):
            raise DbcError(line, f"expected the value type 0 (integer), 1 (float32) or 2 (float64), "
                           f"found {value_type}")
        self._expect_end("SIG_VALTYPE_")
        self._result.value_types.append(ValueTypeRef(keyword.line, message_id, signal, value_type))

    def _parse_sg_mul_val(self, keyword: Token) -> None:
        message_id = self._expect_int("the message ID after SG_MUL_VAL_")
        signal = self._expect_ident("the multiplexed signal name in SG_MUL_VAL_")
        switch = self._expect_ident("the multiplexer switch name in SG_MUL_VAL_")
        ranges: List[Tuple[int, int]] = []
        while not self._at_punct(";"):
            if ranges:
                self._expect_punct(",", "between value ranges in SG_MUL_VAL_")
            low = self._expect_int("a range start in SG_MUL_VAL_")
            self._expect_punct("-", "inside the value range <low>-<high>")
            high = self._expect_int("a range end in SG_MUL_VAL_")
            ranges.append((low, high))
        self._expect_end("SG_MUL_VAL_")
        self._result.mux_ranges.append(MuxRangesRef(keyword.line, message_id, signal, switch, ranges))


def parse_dbc(text: str) -> ParseResult:
    return Parser(tokenize(text)).parse()
