"""Reads the CAN contract from the matrix page's own wording (tests/contract/data/can_matrix.md),
independently of the DBC and of the generator.

The page writes signals as `Name start|len@order sign (factor,offset) unit`, abbreviates repeated ones
(`WhlTq_FR 28|12@1-`, `MUE_MuX_FR 28|12`, `_FR 24|8`, "(all `@1+`)"), states SNA codes after the spec or after
a list ("...; SNA 4095."), lists enumerations after a colon ("0 standstill, 1 forward, ..., 3 SNA"), and
describes two frames as "the same layout" as the frame before. Anything in a frame description that looks
like a spec but is not understood raises MatrixError, so a rewording of the page fails the test loudly
instead of being skipped.
"""

from __future__ import annotations

import dataclasses
import re
from typing import Dict, List, Optional, Tuple

from contract_model import INTEL, MOTOROLA, E2e, Frame, Signal


class MatrixError(ValueError):
    pass


@dataclasses.dataclass
class Matrix:
    frames: Dict[str, Frame]
    ecu_node: str
    crc_names: Dict[str, str]  # frame -> name of its CRC signal
    counter_names: Dict[str, str]


_SPEC = re.compile(
    r"^(?P<name>\w+) (?P<start>\d+)\|(?P<len>\d+)"
    r"(?:@(?P<order>[01])(?P<sign>[+-]))?"
    r"(?: \((?P<factor>[-+0-9.eE]+),(?P<offset>[-+0-9.eE]+)\))?"
    r"(?: (?P<unit>\S+))?$"
)
_ALL_ORDER = re.compile(r"\(all `@([01])([+-])`\)")
_SNA = re.compile(r"\bSNA (?:raw )?(-?\d+)")
_BACKTICK = re.compile(r"`([^`]*)`")
_FRAME_BULLET = re.compile(r"^\* \*\*(\w+) \(0x([0-9A-Fa-f]+)\)(?:, (Intel|Motorola))?\*\*:?(.*)$")
_CODE_ITEM = re.compile(r"^(-?\d+) ([A-Za-z].*)$")


def _section(text: str, heading: str) -> str:
    match = re.search(rf"^## {re.escape(heading)}.*?$(.*?)(?=^## |\Z)", text, re.M | re.S)
    if not match:
        raise MatrixError(f"section '## {heading}' not found")
    return match.group(0)


def _order_name(digit: str) -> str:
    return INTEL if digit == "1" else MOTOROLA


def _parse_bus(text: str) -> int:
    match = re.search(r"DLC (\d+) for every frame", _section(text, "Bus"))
    if not match:
        raise MatrixError("Bus section does not state the DLC")
    return int(match.group(1))


def _parse_frame_table(section: str, default_sender: Optional[str]) -> Dict[str, dict]:
    rows: Dict[str, dict] = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not re.fullmatch(r"0x[0-9A-Fa-f]+", cells[1]):
            continue
        cycle = re.fullmatch(r"(\d+) ms", cells[2])
        if not cycle:
            raise MatrixError(f"cycle time not understood: {line}")
        sender = cells[3] if len(cells) > 3 else default_sender
        order = cells[4].lower() if len(cells) > 4 else INTEL
        if order not in (INTEL, MOTOROLA):
            raise MatrixError(f"byte order not understood: {line}")
        rows[cells[0]] = {"id": int(cells[1], 16), "cycle": int(cycle.group(1)), "sender": sender, "order": order}
    return rows


@dataclasses.dataclass
class _E2eRules:
    crc: Dict[str, Tuple[int, int]]  # byte order -> (start, length)
    counter: Dict[str, Tuple[int, int]]
    counter_max: int
    counter_invalid: int
    profile: str
    max_delta: int


def _parse_e2e(text: str) -> _E2eRules:
    sec = _section(text, "E2E protection")

    def positions(signal: str) -> Dict[str, Tuple[int, int]]:
        line = next((l for l in sec.splitlines() if f"`<Msg>_{signal}`" in l), None)
        if line is None:
            raise MatrixError(f"E2E rule for <Msg>_{signal} not found")
        found = {}
        for start, length, order in re.findall(r"`(\d+)\|(\d+)@([01])\+`", line):
            found[_order_name(order)] = (int(start), int(length))
        if set(found) != {INTEL, MOTOROLA}:
            raise MatrixError(f"E2E rule for <Msg>_{signal} lacks an Intel or Motorola position")
        return found

    flat = " ".join(sec.split())
    values = re.search(r"values (\d+)\.\.(\d+)", flat)
    invalid = re.search(r"(\d+) is invalid", flat)
    jump = re.search(r"counter jump of 2\.\.(\d+) \(lost frames\) is accepted", flat)
    if not (values and invalid and jump):
        raise MatrixError("E2E counter rules not understood")
    if "Profile 1" not in flat or "DataIDMode BOTH" not in flat:
        raise MatrixError("E2E profile or DataID mode not understood")
    if "DataID of each frame = its CAN identifier" not in flat:
        raise MatrixError("E2E DataID rule not understood")
    return _E2eRules(positions("CRC"), positions("Counter"), int(values.group(2)), int(invalid.group(1)),
                     "P1_BOTH", int(jump.group(1)))


def _parse_quality_codes(text: str) -> Dict[str, Tuple[int, frozenset]]:
    """Suffix -> (bit length, named codes) from the quality section."""
    sec = _section(text, "Quality and signal-not-available codes")
    result = {}
    for suffix, length, codes in re.findall(r"`(_\w+)` \((\d+) bits?\): ([^.]*)\.", sec):
        result[suffix] = (int(length), frozenset(int(c) for c in re.findall(r"(?:^|, )(\d+) [A-Za-z]", codes)))
    if set(result) != {"_Qf", "_QBit"}:
        raise MatrixError(f"quality codes not understood: {sorted(result)}")
    return result


def _frame_blocks(section: str) -> List[Tuple[re.Match, str]]:
    """Each top-level frame bullet with the text of its sub-bullets."""
    blocks: List[Tuple[re.Match, List[str]]] = []
    for line in section.splitlines():
        head = _FRAME_BULLET.match(line)
        if head:
            blocks.append((head, [head.group(4)]))
        elif blocks and line.startswith("  "):
            blocks[-1][1].append(line)
        elif blocks and line.strip() and not line.startswith("|"):
            blocks[-1][1].append(line)
    return [(head, "\n".join(lines)) for head, lines in blocks]


def _groups(block: str) -> List[str]:
    """Clauses of one frame description: sub-bullets, then ';' and sentence ends (". ", not decimals)."""
    parts: List[str] = []
    for bullet in re.split(r"\n\s*\* ", block):
        flat = " ".join(bullet.split())
        parts.extend(p for p in re.split(r";|\.(?=\s|$)", flat) if p.strip())
    return parts


def _strip_parentheses(text: str) -> str:
    previous = None
    while previous != text:
        previous = text
        text = re.sub(r"\([^()]*\)", "", text)
    return text


def _codes_after_colon(group: str) -> Tuple[frozenset, Optional[int]]:
    tail = _BACKTICK.sub("", _strip_parentheses(group))
    match = re.search(r":\s*(-?\d+ [A-Za-z].*)$", tail)
    if not match:
        return frozenset(), None
    codes, sna = set(), None
    for item in match.group(1).split(","):
        code = _CODE_ITEM.match(item.strip())
        if not code:
            raise MatrixError(f"enumeration item not understood: '{item.strip()}' in '{group}'")
        if code.group(2).strip() == "SNA":
            sna = int(code.group(1))
        else:
            codes.add(int(code.group(1)))
    return frozenset(codes), sna


class _SpecReader:
    """Turns the backticked specs of one frame into signals, resolving the page's abbreviations."""

    def __init__(self, frame_order: str):
        self.frame_order = frame_order
        self.signals: Dict[str, Signal] = {}
        self.explicit: Dict[str, set] = {}
        self.last_group: List[Signal] = []

    def read_group(self, group: str) -> None:
        default_order = _ALL_ORDER.search(group)
        specs = _BACKTICK.findall(_ALL_ORDER.sub("", group))
        members: List[Signal] = []
        previous: Optional[Signal] = None
        for spec in specs:
            sig = self._signal(spec, previous, default_order)
            members.append(sig)
            previous = sig
        codes, code_sna = _codes_after_colon(group)
        numeric_sna = _SNA.search(_BACKTICK.sub("", group))
        sna = code_sna if code_sna is not None else (int(numeric_sna.group(1)) if numeric_sna else None)
        # "...; SNA 4095." stands alone after a list and applies to the whole list before it.
        targets = members if members else (self.last_group if sna is not None else [])
        for sig in targets:
            if sna is not None:
                sig.sna = sna
            if codes:
                sig.codes, sig.codes_exhaustive = codes, True
        if members:
            self.last_group = members

    def _signal(self, spec: str, previous: Optional[Signal], default_order) -> Signal:
        match = _SPEC.match(spec)
        if not match:
            raise MatrixError(f"signal spec not understood: `{spec}`")
        name = match.group("name")
        if name.startswith("_"):
            if previous is None:
                raise MatrixError(f"`{spec}` abbreviates a name but has no predecessor")
            name = previous.name.rsplit("_", 1)[0] + name
        if name in self.signals:
            raise MatrixError(f"signal {name} is described twice")
        explicit = {"start", "length"}
        if match.group("order"):
            order, signed = _order_name(match.group("order")), match.group("sign") == "-"
            explicit |= {"order", "signed"}
        elif default_order:
            order, signed = _order_name(default_order.group(1)), default_order.group(2) == "-"
        elif previous:
            order, signed = previous.order, previous.signed
        else:
            order, signed = self.frame_order, False
        if match.group("factor"):
            factor, offset = float(match.group("factor")), float(match.group("offset"))
            unit = match.group("unit") or ""
            explicit |= {"factor", "offset", "unit"}
        elif previous:
            factor, offset, unit = previous.factor, previous.offset, previous.unit
        else:
            factor, offset, unit = 1.0, 0.0, match.group("unit") or ""
        sig = Signal(name, int(match.group("start")), int(match.group("len")), order, signed, factor, offset, unit)
        self.signals[name] = sig
        self.explicit[name] = explicit
        return sig


def _same_layout(listed: _SpecReader, reference: Frame, frame_name: str) -> Dict[str, Signal]:
    """A frame described as "the same layout/the same for ..." as the frame before: the listed names take the
    reference's signals position by position (matched on start|length), and everything else is inherited."""
    by_position = {(s.start, s.length): s for s in reference.signals.values() if not s.name.endswith(("_CRC", "_Counter"))}
    result: Dict[str, Signal] = {}
    for name, sig in listed.signals.items():
        ref = by_position.pop((sig.start, sig.length), None)
        if ref is None:
            raise MatrixError(f"{frame_name}.{name}: no signal at {sig.start}|{sig.length} in {reference.name}")
        copy = dataclasses.replace(ref, name=name)
        for field in listed.explicit[name] - {"start", "length"}:
            setattr(copy, field, getattr(sig, field))
        result[name] = copy
    if by_position:
        missing = ", ".join(s.name for s in by_position.values())
        raise MatrixError(f"{frame_name} claims the layout of {reference.name} but lists no counterpart of {missing}")
    return result


def _apply_quality(signals: Dict[str, Signal], quality: Dict[str, Tuple[int, frozenset]], frame: str) -> None:
    for sig in signals.values():
        for suffix, (length, codes) in quality.items():
            if sig.name.endswith(suffix):
                if sig.length != length:
                    raise MatrixError(f"{frame}.{sig.name}: {suffix} signals are {length} bit, spec says {sig.length}")
                sig.codes = codes


def _add_e2e_signals(frame: Frame, rules: _E2eRules, crc_names: Dict[str, str], counter_names: Dict[str, str]) -> None:
    for kind, positions, maximum in (("CRC", rules.crc, 255), ("Counter", rules.counter, rules.counter_max)):
        explicit = [s for s in frame.signals.values() if s.name.endswith(f"_{kind}")]
        name = explicit[0].name if explicit else f"{frame.name}_{kind}"
        start, length = positions[frame.order]
        if explicit and (explicit[0].start, explicit[0].length, explicit[0].order) != (start, length, frame.order):
            raise MatrixError(f"{frame.name}.{name} contradicts the E2E rule {start}|{length}")
        sig = Signal(name, start, length, frame.order, False)
        sig.minimum, sig.maximum = 0.0, float(maximum)
        frame.signals[name] = sig
        (crc_names if kind == "CRC" else counter_names)[frame.name] = name


def _derive_ranges(frame: Frame) -> None:
    for sig in frame.signals.values():
        if sig.minimum is None:
            sig.minimum, sig.maximum = sig.valid_physical_range()


def parse_matrix(text: str) -> Matrix:
    dlc = _parse_bus(text)
    rules = _parse_e2e(text)
    quality = _parse_quality_codes(text)
    inputs = _section(text, "Inputs")
    outputs = _section(text, "Outputs")
    ecu = re.search(r"^## Outputs \(sent by the ECU, node (\w+)\)", outputs, re.M)
    if not ecu:
        raise MatrixError("the ECU node name is not stated in the Outputs heading")
    ecu_node = ecu.group(1)
    frames: Dict[str, Frame] = {}
    crc_names: Dict[str, str] = {}
    counter_names: Dict[str, str] = {}
    for section, receivers, sender in ((inputs, (ecu_node,), None), (outputs, (), ecu_node)):
        table = _parse_frame_table(section, sender)
        previous: Optional[Frame] = None
        for head, block in _frame_blocks(section):
            name, frame_id = head.group(1), int(head.group(2), 16)
            row = table.pop(name, None)
            if row is None or row["id"] != frame_id:
                raise MatrixError(f"frame {name} (0x{frame_id:X}) is not in its section's table with that ID")
            order = MOTOROLA if head.group(3) == "Motorola" else row["order"]
            if head.group(3) and head.group(3).lower() != row["order"]:
                raise MatrixError(f"{name}: byte order in the heading contradicts the table")
            reader = _SpecReader(order)
            for group in _groups(block):
                reader.read_group(group)
            if re.match(r"\s*the same\b", head.group(4)):
                if previous is None:
                    raise MatrixError(f"{name} refers to the layout of a previous frame but is the first one")
                signals = _same_layout(reader, previous, name)
            else:
                signals = reader.signals
            frame = Frame(name, frame_id, dlc, row["cycle"], row["sender"], order, signals)
            frame.e2e = E2e(rules.profile, frame_id, rules.max_delta)
            _apply_quality(frame.signals, quality, name)
            _add_e2e_signals(frame, rules, crc_names, counter_names)
            _derive_ranges(frame)
            for sig in frame.signals.values():
                sig.receivers = receivers
            frames[name] = frame
            previous = frame
        if table:
            raise MatrixError(f"frames in the table without a signal description: {sorted(table)}")
    return Matrix(frames, ecu_node, crc_names, counter_names)
