"""The ``hydronet`` console script: the parser of every command group and the error contract
(bad input: one line and exit 2).

Stage: cli; may import every stage.
"""
from __future__ import annotations

import argparse
import os
import sys
import traceback
from collections.abc import Sequence

from hydronet.cli import (
    calibrate,
    design,
    edit,
    export,
    linear,
    pictures,
    sizing,
    statics,
    timedomain,
)
from hydronet.cli.common import Parser
from hydronet.errors import CircuitFileError, HydronetError


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every ``hydronet`` command."""
    parser = Parser(
        prog="hydronet", description="Hydraulically interconnected suspensions: mode "
        "stiffness, D-matrices and mode-decoupling certificates from circuit files.",
        epilog="Exit status: 0 done; 1 a claim failed or a run hit a fault; 2 bad input; "
        "3 an unexpected error (a bug: set HYDRONET_DEBUG=1 or give --debug for the "
        "traceback).")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an "
                        "unexpected error")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                parser_class=Parser)
    for group in (statics, linear, timedomain, design, sizing, calibrate, pictures, export,
                  edit):
        group.add_commands(sub)
    return parser


BUG = 3
"""Exit status of an unexpected exception (a bug), distinct from every documented outcome."""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``hydronet`` console script.

    Returns
    -------
    int
        0 done; 1 a claim failed or a run hit a fault; 2 bad input; 3 a bug.
    """
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    debug = args.debug or os.environ.get("HYDRONET_DEBUG", "") not in ("", "0")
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
    except BrokenPipeError:  # the reader closed the pipe (| head): end quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the contract: a bug never looks like an outcome
        if debug:
            traceback.print_exc()
        print(f"hydronet: internal error (a bug, please report it): "
              f"{type(exc).__name__}: {exc}" + ("" if debug else
                                                " (HYDRONET_DEBUG=1 shows the traceback)"),
              file=sys.stderr)
        return BUG


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
