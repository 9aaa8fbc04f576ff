"""Shipped circuits: found in a source checkout and in an installed package alike.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import os
import sys
import tomllib
from pathlib import Path

from hydronet.errors import CircuitFileError
from hydronet.files import read_text

ENV_VAR = "HYDRONET_CIRCUITS"


def circuits_folder() -> Path | None:
    """The folder of shipped circuits, or None when none can be found.

    Looked for in order: ``$HYDRONET_CIRCUITS``; ``circuits/`` beside the
    package (a source checkout or editable install); ``share/hydronet/circuits``
    under the installation prefix (a wheel install).

    Returns
    -------
    Path or None
    """
    candidates = []
    if os.environ.get(ENV_VAR):
        candidates.append(Path(os.environ[ENV_VAR]))
    candidates.append(Path(__file__).resolve().parents[2] / "circuits")
    candidates += [Path(p) / "share" / "hydronet" / "circuits"
                   for p in (sys.prefix, sys.base_prefix)]
    return next((c for c in candidates if c.is_dir()), None)


def shipped_circuits() -> list[tuple[str, Path, str]]:
    """Every shipped circuit file.

    Returns
    -------
    list of (str, Path, str)
        ``(name, path, description)``; an unreadable file is listed with the reason.
    """
    folder = circuits_folder()
    if folder is None:
        return []
    out = []
    for path in sorted(folder.glob("*.toml")):
        try:
            suspension = tomllib.loads(read_text(path)).get("suspension", {})
            desc = suspension.get("description", "") if isinstance(suspension, dict) else ""
        except tomllib.TOMLDecodeError:
            desc = "(not valid TOML)"
        except CircuitFileError as exc:
            desc = f"(unreadable: {exc.problems[0].message})"
        out.append((path.stem, path, desc))
    return out


def resolve(spec: str) -> Path:
    """A circuit path, accepting a shipped circuit's bare name too.

    Parameters
    ----------
    spec : str
        A path, or the bare name of a shipped circuit file (its stem).

    Returns
    -------
    Path
        The shipped file when ``spec`` names one and is not itself a file, else ``spec``.
    """
    path = Path(spec)
    if path.exists() or path.suffix:
        return path
    folder = circuits_folder()
    if folder is not None and (folder / f"{spec}.toml").exists():
        return folder / f"{spec}.toml"
    return path
