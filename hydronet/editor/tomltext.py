"""Writing an edited circuit back as TOML text, keeping what the hand-written file had.

TOML readers drop comments and layout. The editor holds the circuit as the nested tables a
reader gives; :func:`render` writes them back into the text they came from: a table that did
not change keeps its lines as they were (comments, blank lines, spacing, the order of its
keys), a changed value is rewritten in place with its line's comment kept, a removed key or
table is dropped, and a new one is written after the last table of its kind. Text with no
source is written plainly, in the order of the tables.

The subset written is the circuit format's: tables, dotted table headers, numbers, booleans,
strings, arrays and inline tables. Arrays of tables (``[[x]]``) are not part of it.

Stage: editor; may import the stages below.
"""
from __future__ import annotations

import json
import math
import re
import tomllib
from dataclasses import dataclass, field
from typing import Any

from hydronet.errors import HydronetError

_BARE = re.compile(r"^[A-Za-z0-9_\-]+$")
_HEADER = re.compile(r"^\s*\[(?!\[)")
_PART = r"(?:\"(?:[^\"\\]|\\.)*\"|'[^']*'|[A-Za-z0-9_\-]+)"
_KEY = re.compile(rf"^\s*{_PART}(?:\s*\.\s*{_PART})*\s*=")
_DOTTED = re.compile(rf"^\s*{_PART}\s*\.")

Path_ = tuple[str, ...]


def key_text(key: str) -> str:
    """A key as TOML writes it: bare when it can be, quoted otherwise.

    Parameters
    ----------
    key : str

    Returns
    -------
    str
    """
    return key if _BARE.match(key) else value_text(key)


def value_text(value: Any) -> str:
    """A value as TOML text that reads back to exactly the same value.

    Parameters
    ----------
    value : bool, int, float, str, list or dict

    Returns
    -------
    str

    Raises
    ------
    HydronetError
        For a value TOML cannot hold (NaN, infinity, None, another type).
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise HydronetError(f"{value!r} cannot be written to a circuit file: use a finite "
                                "number")
        return _float_text(value)
    if isinstance(value, str):  # JSON's escapes are TOML's; TOML also forbids a raw DEL
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(value_text(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{key_text(k)} = {value_text(v)}" for k, v in value.items()) + "}"
    raise HydronetError(f"a {type(value).__name__} cannot be written to a circuit file")


def _float_text(value: float) -> str:
    """The shortest text of a float that reads back exactly: ``0.032``, ``40000.0``, ``1e9``."""
    if value == 0 or 1e-3 <= abs(value) < 1e6:
        return repr(value)
    for digits in range(17):
        text = f"{value:.{digits}e}"
        if float(text) == value:
            break
    mantissa, _, exponent = text.partition("e")
    return f"{mantissa}e{int(exponent)}"  # TOML's exponent has no leading zeros


@dataclass
class _Entry:
    """One ``key = value`` of a table in the source: its lines and the comment after it."""

    key: str
    lines: list[str]
    value: Any
    comment: str = ""


@dataclass
class _Table:
    """One table of the source: the lines above its header, the header, its entries."""

    path: Path_
    lead: list[str] = field(default_factory=list)
    header: str = ""
    body: list[_Entry | str] = field(default_factory=list)


def _split_comment(line: str) -> tuple[str, str]:
    """``(code, comment)`` of one line, a ``#`` inside a string not counted."""
    quote = None
    i = 0
    while i < len(line):
        ch = line[i]
        if quote:
            if ch == "\\" and quote == '"':
                i += 1
            elif ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch == "#":
            return line[:i].rstrip(), line[i:]
        i += 1
    return line.rstrip(), ""


def _header_path(line: str) -> Path_:
    """The table path a header line names (``[components."a b"]`` -> components, a b)."""
    code, _ = _split_comment(line)
    data = tomllib.loads(code + "\n")
    path: list[str] = []
    while isinstance(data, dict) and len(data) == 1:
        key = next(iter(data))
        path.append(key)
        data = data[key]
    return tuple(path)


def _parse(source: str) -> tuple[_Table, list[_Table]]:
    """The source as its top-level table and its other tables, in order."""
    lines = source.split("\n")  # not splitlines(): U+0085 and U+2028 may sit in strings
    top = _Table(())
    tables: list[_Table] = []
    current = top
    pending: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.lstrip().startswith("[["):
            raise HydronetError("arrays of tables ([[...]]) are not part of the circuit format")
        if _HEADER.match(line):
            current = _Table(_header_path(line), pending, line)
            pending = []
            tables.append(current)
            i += 1
            continue
        m = _KEY.match(line)
        if m and _DOTTED.match(line):
            raise HydronetError(f"line {i + 1} uses a dotted key; its layout cannot be kept")
        if not m:
            pending.append(line)
            i += 1
            continue
        current.body.extend(pending)
        pending = []
        chunk = [line]
        while True:  # a value may run over several lines (an array, a multi-line string)
            try:
                value = tomllib.loads("\n".join(chunk) + "\n")
                break
            except tomllib.TOMLDecodeError:
                if i + len(chunk) >= len(lines):
                    raise HydronetError(f"line {i + 1} does not read as TOML") from None
                chunk.append(lines[i + len(chunk)])
        key = next(iter(value))
        _, comment = _split_comment(chunk[-1])
        current.body.append(_Entry(key, chunk, value[key], comment))
        i += len(chunk)
    if pending:
        (tables[-1] if tables else top).body.extend(pending)
    return top, tables


def _get(data: dict, path: Path_) -> Any:
    for key in path:
        if not isinstance(data, dict) or key not in data:
            return None
        data = data[key]
    return data


def _same(a: Any, b: Any) -> bool:
    """Equal as TOML values (1 and 1.0 are different values)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b


def _entry_line(key: str, value: Any, comment: str = "") -> str:
    line = f"{key_text(key)} = {value_text(value)}"
    if comment:
        line = f"{line:<22} {comment}" if len(line) < 22 else f"{line}  {comment}"
    return line


def _own_tables(data: dict, path: Path_, inline: set[Path_],
                written: frozenset = frozenset()) -> list[Path_]:
    """Every table below ``path`` written with a header of its own, in data order."""
    out = []
    for key, value in data.items():
        sub = path + (key,)
        if isinstance(value, dict) and sub not in inline:
            children = _own_tables(value, sub, inline, written)
            implicit = children and not _scalars(value, sub, inline)
            if not implicit or sub in written:  # [components] is implied by its sub-tables
                out.append(sub)
            out.extend(children)
    return out


def _scalars(table: dict, path: Path_, inline: set[Path_]) -> dict[str, Any]:
    """The entries a table's own lines hold (sub-tables with headers left out)."""
    return {k: v for k, v in table.items()
            if not isinstance(v, dict) or path + (k,) in inline}


def keeps_layout(source: str) -> bool:
    """Whether :func:`render` can keep this text's layout (no dotted keys, no arrays of
    tables; otherwise it writes the tables afresh, without the comments).

    Parameters
    ----------
    source : str

    Returns
    -------
    bool
    """
    try:
        _parse(source)
    except (HydronetError, tomllib.TOMLDecodeError):
        return False
    return True


def render(data: dict, source: str = "") -> str:
    """TOML text of ``data``, written into ``source`` so that what did not change stays.

    A source whose layout cannot be kept (see :func:`keeps_layout`) is written afresh.

    Parameters
    ----------
    data : dict
        The tables, as :func:`tomllib.loads` gives them (insertion order is kept).
    source : str
        The text the data was read from ("" for a new file).

    Returns
    -------
    str
        Text that :func:`tomllib.loads` reads back to ``data``.

    Raises
    ------
    HydronetError
        When a value cannot be written.
    """
    if source and not keeps_layout(source):
        source = ""
    top, tables = _parse(source)
    inline = {tuple(t.path) + (e.key,) for t in [top, *tables] for e in t.body
              if isinstance(e, _Entry) and isinstance(e.value, dict)}
    known = {t.path: t for t in tables}
    wanted = _own_tables(data, (), inline, frozenset(known))
    out: list[str] = []
    out.extend(_body(top, _scalars(data, (), inline)))
    order = [t.path for t in tables if t.path in set(wanted)]
    for path in wanted:
        if path not in known:
            order.insert(_place(path, data, order), path)
    for path in order:
        table = _get(data, path)
        fields = _scalars(table, path, inline)
        if path in known:
            t = known[path]
            out.extend(t.lead)
            out.append(t.header)
            out.extend(_body(t, fields))
        else:
            if out and out[-1].strip() and len(path) == 1:
                out.append("")
            out.append("[" + ".".join(key_text(k) for k in path) + "]")
            out.extend(_entry_line(k, v) for k, v in fields.items())
    text = "\n".join(out).rstrip("\n") + "\n"
    if not source:
        text = text.lstrip("\n")
    if not _same(tomllib.loads(text), _plain(data)):  # the promise: it reads back to the data
        raise HydronetError("the circuit could not be written back exactly (a bug)")
    return text


def _place(path: Path_, data: dict, order: list[Path_]) -> int:
    """Where a new table goes among the tables written: after its previous sibling in the
    data (and that sibling's sub-tables), else before its next one, else after the last
    table that shares the most of its path, else at the end."""
    siblings = list(_get(data, path[:-1]) or {})
    at = siblings.index(path[-1])
    for key in reversed(siblings[:at]):
        sib = path[:-1] + (key,)
        spots = [i for i, p in enumerate(order) if p[:len(sib)] == sib]
        if spots:
            return spots[-1] + 1
    for key in siblings[at + 1:]:
        sib = path[:-1] + (key,)
        spots = [i for i, p in enumerate(order) if p[:len(sib)] == sib]
        if spots:
            return spots[0]
    best, where = 0, len(order)
    for i, other in enumerate(order):
        share = next((k for k, (a, b) in enumerate(zip(path, other)) if a != b),
                     min(len(path), len(other)))
        if share >= best and share > 0:
            best, where = share, i + 1
    return where


def rename_table(source: str, old: Path_, new: Path_) -> str:
    """The source with the header of table ``old`` (and of its sub-tables) naming ``new``,
    so that a renamed table keeps its lines, comments and place.

    Lines inside multi-line strings and arrays are values, not headers, and stay as they
    are; a source this module cannot read is returned unchanged (the renamed table is then
    written as a new one).

    Parameters
    ----------
    source : str
    old, new : tuple of str
        Table paths.

    Returns
    -------
    str
    """
    try:
        top, tables = _parse(source)
    except (HydronetError, tomllib.TOMLDecodeError):
        return source
    for t in tables:
        header = t.header
        if t.path[:len(old)] == old:
            _, comment = _split_comment(header)
            header = "[" + ".".join(key_text(k) for k in new + t.path[len(old):]) + "]"
            t.header = header + (f"  {comment}" if comment else "")
    return _join(top, tables)


def rename_key(source: str, table: Path_, old: str, new: str) -> str:
    """The source with entry ``old`` of ``table`` renamed ``new`` on its own line (its value
    and comment kept), so that a renamed net keeps its place and comment.

    Parameters
    ----------
    source : str
    table : tuple of str
        The table's path (``("nets",)``).
    old, new : str
        The entry's key before and after.

    Returns
    -------
    str
        Unchanged when the source cannot be read or has no such entry.
    """
    try:
        top, tables = _parse(source)
    except (HydronetError, tomllib.TOMLDecodeError):
        return source
    for t in [top, *tables]:
        if t.path != table:
            continue
        for item in t.body:
            if isinstance(item, _Entry) and item.key == old:
                m = re.match(rf"^(\s*){_PART}(\s*=)", item.lines[0])
                item.lines = [m.group(1) + key_text(new) + m.group(2)
                              + item.lines[0][m.end():]] + item.lines[1:]
    return _join(top, tables)


def _join(top: _Table, tables: list[_Table]) -> str:
    """The parsed source as text again (every line where it was)."""
    out = [line for item in top.body for line in _lines(item)]
    for t in tables:
        out += t.lead + [t.header] + [line for item in t.body for line in _lines(item)]
    return "\n".join(out)


def _lines(item: "_Entry | str") -> list[str]:
    return [item] if isinstance(item, str) else item.lines


def _plain(data: Any) -> Any:
    """The data as a reader gives it back (tuples as lists)."""
    if isinstance(data, dict):
        return {k: _plain(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [_plain(v) for v in data]
    return data


def _body(table: _Table, fields: dict[str, Any]) -> list[str]:
    """A table's lines with its entries brought up to ``fields``."""
    out: list[str] = []
    seen = set()
    last_entry = -1
    for item in table.body:
        if isinstance(item, str):
            out.append(item)
            continue
        if item.key not in fields:
            continue
        seen.add(item.key)
        value = fields[item.key]
        if _same(value, item.value):
            out.extend(item.lines)
        else:
            indent = item.lines[0][:len(item.lines[0]) - len(item.lines[0].lstrip())]
            out.append(indent + _entry_line(item.key, value, item.comment))
        last_entry = len(out)
    new = [_entry_line(k, v) for k, v in fields.items() if k not in seen]
    if new:
        at = last_entry if last_entry >= 0 else len(out)
        if last_entry < 0:  # a table with no entries yet: before its trailing blank lines
            while at > 0 and not out[at - 1].strip():
                at -= 1
        out[at:at] = new
    return out
