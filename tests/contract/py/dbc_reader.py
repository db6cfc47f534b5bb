"""A deliberately small DBC reader for the contract test, written apart from can_dbc/dbcgen so that a mistake
in the generator's parser cannot hide the same mistake in the DBC. It understands the statements the project
DBC uses (docs/background.md 2.1) and raises DbcError on a BO_/SG_/VAL_/BA_ line it cannot read."""

from __future__ import annotations

import dataclasses
import re
from typing import Dict, List, Optional, Tuple

from contract_model import INTEL, MOTOROLA, E2e, Frame, Signal


class DbcError(ValueError):
    pass


@dataclasses.dataclass
class Dbc:
    nodes: List[str]
    frames: Dict[str, Frame]
    comments_missing: List[str]
    # References to frames or signals that do not exist (a renamed signal, a changed ID): reported by the
    # comparison like any other difference rather than aborting the read.
    dangling: List[str]


_NUM = r"[-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?"
_BO = re.compile(r"^BO_ (\d+) (\w+)\s*: (\d+) (\w+)\s*$")
_SG = re.compile(
    rf"^SG_ (\w+)(?: (M|m\d+M?))? : (\d+)\|(\d+)@([01])([+-]) \(({_NUM}),({_NUM})\) "
    rf"\[({_NUM})\|({_NUM})\] \"([^\"]*)\" (.+)$"
)
_VAL = re.compile(r"^VAL_ (\d+) (\w+) ((?:\s*-?\d+ \"[^\"]*\")*)\s*;$")
_VAL_ITEM = re.compile(r"(-?\d+) \"([^\"]*)\"")
_BA_BO = re.compile(r"^BA_ \"(\w+)\" BO_ (\d+) (.+);$")
_BA_SG = re.compile(r"^BA_ \"(\w+)\" SG_ (\d+) (\w+) (.+);$")
_BA_DEF_DEF = re.compile(r"^BA_DEF_DEF_ \"(\w+)\" (.+);$")
_CM_SG = re.compile(r"^CM_ SG_ (\d+) (\w+) \"([^\"]*)\";$")
_CM_BO = re.compile(r"^CM_ BO_ (\d+) \"([^\"]*)\";$")

_EXTENDED_FLAG = 0x80000000


def _value(text: str):
    text = text.strip()
    if text.startswith('"'):
        return text.strip('"')
    return float(text) if re.search(r"[.eE]", text) else int(text)


def parse_dbc(text: str) -> Dbc:
    frames_by_id: Dict[int, Frame] = {}
    nodes: List[str] = []
    defaults: Dict[str, object] = {}
    msg_attrs: Dict[Tuple[int, str], object] = {}
    sig_attrs: Dict[Tuple[int, str, str], object] = {}
    values: Dict[Tuple[int, str], Dict[int, str]] = {}
    sig_comments: Dict[Tuple[int, str], str] = {}
    msg_comments: Dict[int, str] = {}
    current: Optional[Frame] = None

    for raw_line in text.replace("\r\n", "\n").split("\n"):
        line = raw_line.strip()
        if line.startswith("BU_:"):
            nodes = line[len("BU_:"):].split()
        elif line.startswith("BO_ "):
            m = _BO.match(line)
            if not m:
                raise DbcError(f"BO_ line not understood: {line}")
            dbc_id = int(m.group(1))
            current = Frame(m.group(2), dbc_id & ~_EXTENDED_FLAG, int(m.group(3)), 0, m.group(4), INTEL, {},
                            extended=bool(dbc_id & _EXTENDED_FLAG))
            if dbc_id in frames_by_id:
                raise DbcError(f"BO_ {dbc_id} defined twice")
            frames_by_id[dbc_id] = current
        elif line.startswith("SG_ "):
            m = _SG.match(line)
            if not m or current is None:
                raise DbcError(f"SG_ line not understood: {line}")
            if m.group(2):
                raise DbcError(f"multiplexed signal {m.group(1)} is not part of this matrix")
            sig = Signal(m.group(1), int(m.group(3)), int(m.group(4)), INTEL if m.group(5) == "1" else MOTOROLA,
                         m.group(6) == "-", float(m.group(7)), float(m.group(8)), m.group(11),
                         minimum=float(m.group(9)), maximum=float(m.group(10)),
                         receivers=tuple(r.strip() for r in m.group(12).split(",")))
            if sig.name in current.signals:
                raise DbcError(f"{current.name}.{sig.name} defined twice")
            current.signals[sig.name] = sig
        elif line.startswith("VAL_ "):
            m = _VAL.match(line)
            if not m:
                raise DbcError(f"VAL_ line not understood: {line}")
            values[(int(m.group(1)), m.group(2))] = {int(v): t for v, t in _VAL_ITEM.findall(m.group(3))}
        elif line.startswith("BA_DEF_DEF_ "):
            m = _BA_DEF_DEF.match(line)
            if not m:
                raise DbcError(f"BA_DEF_DEF_ line not understood: {line}")
            defaults[m.group(1)] = _value(m.group(2))
        elif line.startswith("BA_ ") and " BO_ " in line:
            m = _BA_BO.match(line)
            if not m:
                raise DbcError(f"BA_ BO_ line not understood: {line}")
            msg_attrs[(int(m.group(2)), m.group(1))] = _value(m.group(3))
        elif line.startswith("BA_ ") and " SG_ " in line:
            m = _BA_SG.match(line)
            if not m:
                raise DbcError(f"BA_ SG_ line not understood: {line}")
            sig_attrs[(int(m.group(2)), m.group(3), m.group(1))] = _value(m.group(4))
        elif line.startswith("CM_ SG_ "):
            m = _CM_SG.match(line)
            if not m:
                raise DbcError(f"CM_ SG_ line not understood (one line per comment): {line}")
            sig_comments[(int(m.group(1)), m.group(2))] = m.group(3)
        elif line.startswith("CM_ BO_ "):
            m = _CM_BO.match(line)
            if not m:
                raise DbcError(f"CM_ BO_ line not understood (one line per comment): {line}")
            msg_comments[int(m.group(1))] = m.group(2)

    def attr(dbc_id: int, name: str):
        return msg_attrs.get((dbc_id, name), defaults.get(name))

    dangling = sorted({f"VAL_/BA_/CM_ for unknown signal {key[0]} {key[1]}"
                       for key in list(values) + list(sig_attrs) + list(sig_comments)
                       if key[0] not in frames_by_id or key[1] not in frames_by_id[key[0]].signals})
    dangling += sorted({f"BA_/CM_ for unknown message {dbc_id}"
                        for dbc_id in [k[0] for k in msg_attrs] + list(msg_comments) if dbc_id not in frames_by_id})

    missing_comments: List[str] = []
    for dbc_id, frame in frames_by_id.items():
        frame.cycle_ms = int(attr(dbc_id, "GenMsgCycleTime") or 0)
        profile = attr(dbc_id, "E2E_Profile")
        if profile:
            frame.e2e = E2e(str(profile), int(attr(dbc_id, "E2E_DataID")), int(attr(dbc_id, "E2E_MaxDeltaCounter")))
        frame.comment = msg_comments.get(dbc_id, "")
        if not frame.comment:
            missing_comments.append(frame.name)
        orders = {s.order for s in frame.signals.values()}
        frame.order = orders.pop() if len(orders) == 1 else "mixed"
        for sig in frame.signals.values():
            table = values.get((dbc_id, sig.name), {})
            sna = [v for v, t in table.items() if t == "SNA"]
            if len(sna) > 1:
                raise DbcError(f"{frame.name}.{sig.name} has more than one SNA code")
            sig.sna = sna[0] if sna else None
            sig.codes = frozenset(v for v, t in table.items() if t != "SNA")
            sig.start_value = int(sig_attrs.get((dbc_id, sig.name, "GenSigStartValue"),
                                                defaults.get("GenSigStartValue", 0)))
            sig.comment = sig_comments.get((dbc_id, sig.name), "")
            if not sig.comment:
                missing_comments.append(f"{frame.name}.{sig.name}")
    return Dbc(nodes, {f.name: f for f in frames_by_id.values()}, missing_comments, dangling)
