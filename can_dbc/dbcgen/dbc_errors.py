"""The one error type of the generator: a reason tied to a line of the input file."""

from __future__ import annotations


class DbcError(Exception):
    """A problem in the DBC input; `line` is 1-based, 0 when no line applies."""

    def __init__(self, line: int, reason: str) -> None:
        super().__init__(reason)
        self.line = line
        self.reason = reason

    def format(self, file_name: str) -> str:
        return f"{file_name}:{self.line}: error: {self.reason}"
