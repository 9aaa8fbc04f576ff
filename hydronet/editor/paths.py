"""Which files the editor may read and write.

The editor writes one file: the one it was started on (or told to save to with ``--out``),
or one the user names in the page, which must lie inside the folder ``hydronet edit`` was
started in (after symbolic links are followed). A path outside that folder is refused
unless it was given on the command line, so that a page (or anyone who reached it) cannot
read or overwrite the user's other files.

Stage: editor; may import the stages below.
"""
from __future__ import annotations

from pathlib import Path

from hydronet.errors import HydronetError

MAX_PATH = 1024
"""Longest path typed into the page (characters)."""


def checked_path(text: str, root: Path, allowed: set[Path] = frozenset()) -> Path:
    """A circuit file path typed in the page, if the editor may use it.

    Parameters
    ----------
    text : str
        The path as typed (relative paths are taken from ``root``).
    root : Path
        The folder the editor was started in.
    allowed : set of Path
        Resolved paths given on the command line (allowed wherever they are).

    Returns
    -------
    Path
        The resolved path.

    Raises
    ------
    HydronetError
        For an empty, too long or non-``.toml`` path, or one outside ``root`` and not in
        ``allowed``.
    """
    text = text.strip()
    if not text or len(text) > MAX_PATH or "\x00" in text:
        raise HydronetError("give the path of a .toml circuit file")
    path = (root / text).resolve()
    if path.suffix != ".toml":
        raise HydronetError(f"{text}: a circuit file ends in .toml")
    if path in allowed:
        return path
    if not path.is_relative_to(root.resolve()):
        raise HydronetError(f"{text}: outside the folder the editor was started in "
                            f"({root.resolve()}); start it there, or give the file on the "
                            "command line (hydronet edit FILE)")
    return path
