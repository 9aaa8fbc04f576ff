"""The comments a circuit file gives its values (``rate = 21e3  # N/m, Table 4.1``).

TOML readers drop comments; an exported model keeps them as its parameters' descriptions,
so this reads them from the text: the comment after a ``key = value`` line, by its table.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import re
from pathlib import Path

_TABLE = re.compile(r"^\s*\[\s*([^\[\]]+?)\s*\]\s*(#.*)?$")
_VALUE = re.compile(r"^\s*([A-Za-z0-9_\-]+)\s*=")


def value_comments(path: str | Path | None) -> dict[tuple[str, str], str]:
    """``(table, key) -> comment`` for every value line with a trailing comment.

    Parameters
    ----------
    path : str or Path or None
        The circuit file (None or unreadable: no comments).

    Returns
    -------
    dict
        Tables as written (``components.acc_A``, ``fluid``); the comment without its ``#``.
    """
    try:
        text = Path(path).read_text(encoding="utf-8") if path else ""
    except (OSError, UnicodeDecodeError):
        return {}
    out: dict[tuple[str, str], str] = {}
    table = ""
    for line in text.splitlines():
        m = _TABLE.match(line)
        if m:
            table = m.group(1).replace(" ", "")
            continue
        m = _VALUE.match(line)
        if not m:
            continue
        comment = _trailing_comment(line)
        if comment:
            out[table, m.group(1)] = comment
    return out


def _trailing_comment(line: str) -> str:
    """The comment after a value (a ``#`` outside quotes), stripped."""
    quote = None
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch == "#":
            return line[i + 1:].strip()
    return ""
