"""The ``hydronet`` console script: the parser of every command group and the error contract
(bad input: one line and exit 2).

Stage: cli; may import every stage.
"""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from hydronet.cli import design, linear, pictures, statics, timedomain
from hydronet.errors import CircuitFileError, HydronetError


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every ``hydronet`` command."""
    parser = argparse.ArgumentParser(
        prog="hydronet", description="Hydraulically interconnected suspensions: mode "
        "stiffness, D-matrices and mode-decoupling certificates from circuit files.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for group in (statics, linear, timedomain, design, pictures):
        group.add_commands(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``hydronet`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except CircuitFileError as exc:
        for line in exc.lines():
            print(f"error: {line}", file=sys.stderr)
        return 2
    except HydronetError as exc:
        where = getattr(args, "file", None)
        where = where if isinstance(where, str) else " ".join(where or [])
        print(f"error: {where + ': ' if where else ''}{exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
