"""The one error type for bad input: it names the file, the field and what was expected.

The CLI turns it into a single line on stderr and exit status 2 (docs/design.md, CLI convention):
the message is always one line (a library's multi-line text is joined with "; ") and a long
``got`` is shortened, so a user sees file, field and expectation at once.
"""

from __future__ import annotations

from pathlib import Path


class InputError(Exception):
    """Bad user input: ``file: field: expected <expected>[, got <got>]``."""

    def __init__(
        self, file: str | Path | None, field: str | None, expected: str, got: object = None
    ):
        self.file = str(file) if file is not None else None
        self.field = field
        self.expected = expected
        self.got = got
        parts = [p for p in (self.file, field) if p]
        msg = f"expected {expected}" + (f", got {_short(got)}" if got is not None else "")
        super().__init__(one_line(": ".join(parts + [msg])))


def one_line(text: str) -> str:
    """``text`` on one line: its lines stripped and joined with "; " (empty lines dropped)."""
    return "; ".join(line.strip() for line in str(text).splitlines() if line.strip())


def _short(got: object, limit: int = 160) -> str:
    text = repr(got)
    return text if len(text) <= limit else text[: limit - 4] + " ..."
