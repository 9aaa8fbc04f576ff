"""Small text helpers for messages: closest-name suggestions and TOML line lookup
(foundation: standard library only)."""
from __future__ import annotations

import difflib
import re
from collections.abc import Iterable


def closest(word: str, choices: Iterable[str]) -> str | None:
    """The choice closest to a word, for "did you mean" suggestions.

    Parameters
    ----------
    word : str
        What was given.
    choices : iterable of str
        What is known.

    Returns
    -------
    str or None
        A case-insensitive match first, else the closest by difflib, else None.
    """
    choices = list(choices)
    same = [c for c in choices if c.lower() == word.lower()]
    if same:
        return same[0]
    match = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    return match[0] if match else None


def find_line(text: str, table: str | None, key: str | None = None) -> int | None:
    """The line of a key (or of a table header) in TOML text.

    Parameters
    ----------
    text : str
        The TOML text.
    table : str or None
        Dotted table name (``"components.acc_A"``), or None for the top level.
    key : str, optional
        Key inside the table; without it, the table header's line.

    Returns
    -------
    int or None
        1-based line number, or None when not found.
    """
    lines = text.splitlines()
    start = 0
    if table:
        header = re.compile(r"^\s*\[\s*" + re.escape(table).replace(r"\.", r"\s*\.\s*") + r"\s*\]")
        for i, line in enumerate(lines):
            if header.match(line):
                start = i
                break
        else:
            return None
        if key is None:
            return start + 1
    if key is None:
        return None
    pattern = re.compile(r"^\s*" + re.escape(key) + r"\s*=")
    for i in range(start + (1 if table else 0), len(lines)):
        if table and lines[i].lstrip().startswith("["):
            break
        if pattern.match(lines[i]):
            return i + 1
    return None
