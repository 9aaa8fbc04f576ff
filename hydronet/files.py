"""Files read with a size cap and written whole or not at all (foundation: standard library
and hydronet.errors only)."""
from __future__ import annotations

import csv
import glob
import os
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from hydronet.errors import CircuitFileError, HydronetError, Problem

MAX_TEXT_BYTES = 4 * 1024 * 1024
"""The largest circuit, vehicle or table file read (bytes); larger input is refused."""


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path that replaces ``path`` when the block succeeds.

    The temporary file sits beside ``path`` (same suffix, so writers that add one do not) and
    is removed when the block fails: a reader never sees half a file.

    Parameters
    ----------
    path : str or Path
        The file to write.

    Yields
    ------
    Path
        The temporary path to write to.
    """
    path = Path(path)
    remove_stale(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def remove_stale(path: str | Path) -> list[Path]:
    """Remove the temporary files that writers of ``path`` killed mid-write left behind.

    A temporary file of :func:`atomic_path` names its writer's process; it is stale when that
    process no longer runs.

    Parameters
    ----------
    path : str or Path
        The file whose stale temporaries to remove.

    Returns
    -------
    list of Path
        The files removed.
    """
    path = Path(path)
    removed = []
    try:
        candidates = list(path.parent.glob(f".{glob.escape(path.name)}.*.tmp*"))
    except OSError:
        return removed
    for tmp in candidates:
        pid = tmp.name[len(path.name) + 2:].split(".", 1)[0]
        if pid.isdigit() and int(pid) != os.getpid() and not _running(int(pid)):
            tmp.unlink(missing_ok=True)
            removed.append(tmp)
    return removed


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def writable_file(flag: str, path: str | Path, suffixes: tuple[str, ...]) -> None:
    """Refuse an output file that cannot be written, before any work: not one of
    ``suffixes``, a folder, in a folder that does not exist, or where it cannot be written.

    Parameters
    ----------
    flag : str
        The flag (or key) that named it, for the message (``--csv``).
    path : str or Path
        The file to write.
    suffixes : tuple of str
        The endings it may have (``(".csv",)``).

    Raises
    ------
    HydronetError
        Naming the flag, the path and the fix.
    """
    path = str(path)
    if os.path.splitext(path)[1].lower() not in suffixes:
        raise HydronetError(f"{flag} {path}: give a file name ending in "
                            f"{' or '.join(suffixes)}")
    if os.path.isdir(path):
        raise HydronetError(f"{flag} {path}: is a folder; give a file name")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise HydronetError(f"{flag} {path}: its folder {folder} does not exist; "
                            "create it first")
    if not os.access(folder, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise HydronetError(f"{flag} {path}: the folder {folder} cannot be written")


def write_text(path: str | Path, text: str) -> None:
    """Write text to a file atomically (UTF-8).

    Parameters
    ----------
    path : str or Path
        The file to write.
    text : str
        Its contents.
    """
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_rows(rows: list[dict], path: str | Path) -> None:
    """Write tidy rows to a CSV file atomically: a failure leaves no half-written file.

    Parameters
    ----------
    rows : list of dict
        Rows with the same keys (the header).
    path : str or Path
        The CSV file.
    """
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["configuration"])
        writer.writeheader()
        writer.writerows(rows)


def read_text(path: str | Path, limit: int = MAX_TEXT_BYTES) -> str:
    """The UTF-8 text of a file of limited size.

    Parameters
    ----------
    path : str or Path
        The file.
    limit : int
        Largest size read (bytes).

    Returns
    -------
    str

    Raises
    ------
    CircuitFileError
        Naming the file and why it cannot be read: missing, a folder, not a regular file,
        larger than ``limit``, or not UTF-8.
    """
    where = str(path)
    path = Path(path)

    def refuse(why: str) -> CircuitFileError:
        return CircuitFileError(where, [Problem("file", why)])

    if not path.exists():
        raise refuse("no such file; check the path")
    if path.is_dir():
        raise refuse("is a folder, not a file; give the path of a .toml file")
    if path.exists() and not path.is_file():
        raise refuse("is not a regular file (a device or a pipe); give the path of a "
                     "text file")
    try:
        with open(path, "rb") as fh:
            data = fh.read(limit + 1)
    except OSError as exc:
        raise refuse(f"cannot read it ({exc.strerror}); check the path") from None
    if len(data) > limit:
        raise refuse(f"is larger than {limit // (1024 * 1024)} MiB, the most hydronet reads "
                     "from one input file")
    try:
        return data.decode("utf-8").removeprefix("\ufeff")  # a byte-order mark is fine
    except UnicodeDecodeError:
        raise refuse("is not UTF-8 text; save it as UTF-8") from None


def cache_folder() -> Path:
    """hydronet's cache folder.

    ``$HYDRONET_CACHE``, else the platform's convention: ``$XDG_CACHE_HOME/hydronet`` or
    ``~/.cache/hydronet`` on Linux, ``~/Library/Caches/hydronet`` on macOS,
    ``%LOCALAPPDATA%\\hydronet`` on Windows.

    Returns
    -------
    Path
    """
    if os.environ.get("HYDRONET_CACHE"):
        return Path(os.environ["HYDRONET_CACHE"])
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        return Path(os.environ["LOCALAPPDATA"]) / "hydronet"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "hydronet"
    base = os.environ.get("XDG_CACHE_HOME")
    return (Path(base) if base and Path(base).is_absolute() else Path.home() / ".cache") / \
        "hydronet"
