"""C++ naming rules for generated code: DBC names are used verbatim, so they must be legal there."""

from __future__ import annotations

import re
from typing import Dict, Iterable, List, Tuple

from dbc_errors import DbcError
from dbc_model import Database

# C++17 keywords and alternative tokens, plus the C++20 ones so the header survives a newer -std.
CPP_KEYWORDS = frozenset(
    """alignas alignof and and_eq asm auto bitand bitor bool break case catch char char16_t char32_t
    class compl const constexpr const_cast continue decltype default delete do double dynamic_cast
    else enum explicit export extern false float for friend goto if inline int long mutable namespace
    new noexcept not not_eq nullptr operator or or_eq private protected public register
    reinterpret_cast return short signed sizeof static static_assert static_cast struct switch
    template this thread_local throw true try typedef typeid typename union unsigned using virtual
    void volatile wchar_t while xor xor_eq char8_t concept consteval constinit co_await co_return
    co_yield requires""".split())

# Members of every generated message struct; a signal of that name would collide with them.
MESSAGE_MEMBERS = frozenset(
    "kName kFrameId kIsExtended kLength kCycleTimeMs kHasE2e kE2eDataId Raw init pack unpack "
    "for_each_signal".split())
# Members of every generated signal struct; a signal (a struct) cannot contain a member of its own name.
SIGNAL_MEMBERS = frozenset(
    "kName kUnit raw_type kStartBit kBitLength kByteOrder kIsSigned kIsFloat kFactor kOffset kMinimum "
    "kMaximum kHasPhysicalRange kMuxValue kHasSna kSna kRawMin kRawMax Choice is_sna is_in_range encode "
    "decode".split())
# Names the generated code looks up unqualified first (std::, mu::dbc::) or defines beside the
# messages; a struct of that name would hide them.
LOOKUP_NAMES = frozenset(("std", "mu", "for_each_message"))

_IDENTIFIER_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _check_identifier(line: int, name: str, what: str, extra_reserved: Iterable[str] = ()) -> None:
    if not _IDENTIFIER_RE.match(name):
        raise DbcError(line, f"{what} '{name}' is not a C++ identifier")
    if name in CPP_KEYWORDS:
        raise DbcError(line, f"{what} '{name}' is a C++ keyword")
    if name.startswith("__") or re.match(r"_[A-Z]", name):
        raise DbcError(line, f"{what} '{name}' is reserved for the C++ implementation")
    if name in LOOKUP_NAMES or name in extra_reserved:
        raise DbcError(line, f"{what} '{name}' clashes with a name the generated code uses")


def check_namespace(namespace: str) -> List[str]:
    parts = namespace.split("::")
    for part in parts:
        if not _IDENTIFIER_RE.match(part) or part in CPP_KEYWORDS:
            raise DbcError(0, f"--namespace '{namespace}': '{part}' is not a usable C++ namespace name")
    return parts


def check_names(db: Database, namespace_parts: List[str]) -> None:
    namespace_reserved = set(namespace_parts)
    for message in db.messages:
        _check_identifier(message.line, message.name, "message name", MESSAGE_MEMBERS | namespace_reserved)
        for signal in message.signals:
            reserved = MESSAGE_MEMBERS | SIGNAL_MEMBERS | namespace_reserved | {message.name}
            _check_identifier(signal.line, signal.name, f"signal name in message '{message.name}'", reserved)


def _words(text: str) -> List[str]:
    return [word for word in re.split(r"[^A-Za-z0-9]+", text) if word]


def _capitalised(word: str) -> str:
    if word.isupper() or word.islower():
        return word[0].upper() + word[1:].lower()
    return word[0].upper() + word[1:]


def _fallback_name(value: int) -> str:
    return f"kValue{value}" if value >= 0 else f"kValueMinus{-value}"


def choice_names(choices: List[Tuple[int, str]]) -> List[Tuple[str, int]]:
    """Enumerator names in the house style (kCamelCase), made unique with the raw value."""
    used: Dict[str, int] = {}
    named: List[Tuple[str, int]] = []
    for value, text in choices:
        words = _words(text)
        name = "k" + "".join(_capitalised(word) for word in words) if words else _fallback_name(value)
        if name in used:
            suffix = str(value) if value >= 0 else f"Minus{-value}"
            name = f"{name}_{suffix}"
        while name in used:
            name += "_"
        used[name] = value
        named.append((name, value))
    return named
