"""Turns DBC text into tokens that remember their line, so every error can name it.

DBC files come from Windows tools: they are cp1252 (bytes it leaves undefined are read as
Latin-1, as CANdb++ writes them through), often with CRLF line ends. A UTF-8 byte-order
mark means the writer chose UTF-8, so that file is decoded as UTF-8.
"""

from __future__ import annotations

import codecs
import re
from dataclasses import dataclass
from typing import List

from dbc_errors import DbcError

IDENT = "identifier"
NUMBER = "number"
STRING = "string"
PUNCT = "punctuation"

_UTF8_BOM = b"\xef\xbb\xbf"
_PUNCTUATION = set(":;,|@()[]+-")
_IDENT_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_NUMBER_RE = re.compile(r"0[xX][0-9A-Fa-f]+|(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_SPACE_RE = re.compile(r"[ \t\r\f\v]+")


def _latin1_fallback(error: UnicodeDecodeError):
    return error.object[error.start:error.end].decode("latin-1"), error.end


codecs.register_error("dbcgen_latin1", _latin1_fallback)


@dataclass(frozen=True)
class Token:
    kind: str
    text: str  # the string's content for STRING tokens, the source text otherwise
    line: int
    indented: bool  # something other than a line start precedes it (whitespace counts)

    def describe(self) -> str:
        if self.kind == STRING:
            return f'string "{self.text}"'
        return f"'{self.text}'"


def decode_dbc_bytes(data: bytes) -> str:
    if data.startswith(_UTF8_BOM):
        return data[len(_UTF8_BOM):].decode("utf-8", errors="dbcgen_latin1")
    return data.decode("cp1252", errors="dbcgen_latin1")


def _read_string(text: str, start: int, line: int) -> tuple[str, int, int]:
    """Returns (content, index after the closing quote, line after it). Backslash escapes a quote."""
    start_line = line
    pieces: List[str] = []
    pos = start + 1
    while pos < len(text):
        char = text[pos]
        if char == '"':
            return "".join(pieces).replace("\r\n", "\n"), pos + 1, line
        if char == "\\" and pos + 1 < len(text) and text[pos + 1] in '"\\':
            pieces.append(text[pos + 1])
            pos += 2
            continue
        if char == "\n":
            line += 1
        pieces.append(char)
        pos += 1
    raise DbcError(start_line, "unterminated string (missing closing '\"')")


def tokenize(text: str) -> List[Token]:
    tokens: List[Token] = []
    line = 1
    line_start = 0
    pos = 0
    while pos < len(text):
        char = text[pos]
        if char == "\n":
            line += 1
            pos += 1
            line_start = pos
            continue
        space = _SPACE_RE.match(text, pos)
        if space:
            pos = space.end()
            continue
        indented = pos != line_start
        if char == '"':
            content, pos, end_line = _read_string(text, pos, line)
            tokens.append(Token(STRING, content, line, indented))
            if end_line != line:
                line = end_line
                line_start = text.rfind("\n", 0, pos) + 1
            continue
        if text.startswith("//", pos):  # some writers leave C++ comments; they run to the line end
            end = text.find("\n", pos)
            pos = len(text) if end < 0 else end
            continue
        match = _IDENT_RE.match(text, pos) or _NUMBER_RE.match(text, pos)
        if match:
            kind = IDENT if _IDENT_RE.match(text, pos) else NUMBER
            tokens.append(Token(kind, match.group(0), line, indented))
            pos = match.end()
            continue
        if char in _PUNCTUATION:
            tokens.append(Token(PUNCT, char, line, indented))
            pos += 1
            continue
        raise DbcError(line, f"unexpected character {char!r}")
    return tokens
