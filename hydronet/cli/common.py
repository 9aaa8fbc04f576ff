"""What every command shares: loading a circuit with its overrides, the common flags and
output checks (may import every stage; imported by the command modules).

Stage: cli; may import every stage.
"""
from __future__ import annotations

import argparse

from hydronet.errors import HydronetError
from hydronet.statics.working_point import LINEARISATIONS


def load_model(args, file=None):
    """The :class:`SuspensionModel` of ``file`` (or ``args.file``) with ``--vehicle``, ``--set``
    and ``--linearisation`` applied."""
    from hydronet.circuit.library import resolve
    from hydronet.circuit.loader import load_circuit
    from hydronet.circuit.parameters import parse_override, with_parameters
    from hydronet.statics.model import SuspensionModel

    circuit = load_circuit(resolve(file or args.file), vehicle=getattr(args, "vehicle", None))
    overrides = getattr(args, "set", None) or []
    if overrides:
        try:
            pairs = dict(parse_override(o) for o in overrides)
        except ValueError as exc:
            raise HydronetError(str(exc)) from None
        circuit = with_parameters(circuit, pairs)
    return SuspensionModel(circuit, getattr(args, "linearisation", "polytropic"))


def linear_systems(args):
    """The coupled linear systems of every file in ``args.file``."""
    from hydronet.linear.coupler import couple

    return [couple(load_model(args, f), args.body, args.hydraulics) for f in args.file]


def check_outputs(args) -> None:
    """Output paths and counts checked before any work, so nothing is half written."""
    import os

    if getattr(args, "points", 3) < 3:
        raise HydronetError(f"--points {args.points}: give at least 3 points")
    for flag in ("csv", "plot"):
        path = getattr(args, flag, None)
        if path and not os.path.isdir(os.path.dirname(os.path.abspath(path))):
            raise HydronetError(f"--{flag} {path}: its folder does not exist; create it first")
    plot = getattr(args, "plot", None)
    if plot and os.path.splitext(plot)[1].lower() not in (".png", ".pdf", ".svg", ".jpg"):
        raise HydronetError(f"--plot {plot}: use a .png, .pdf, .svg or .jpg file name")


def add_common(p: argparse.ArgumentParser, json_flag: bool = True, many: bool = False) -> None:
    """The file argument(s) and the flags every analysis takes."""
    if many:
        p.add_argument("file", nargs="+", help="circuit TOMLs (or shipped circuit names)")
    else:
        p.add_argument("file", help="circuit TOML (or the name of a shipped circuit)")
    p.add_argument("--vehicle", help="vehicle preset or vehicle TOML (overrides the file)")
    p.add_argument("--linearisation", choices=LINEARISATIONS, default="polytropic",
                   help="gas linearisation at the working point (default polytropic)")
    p.add_argument("--set", action="append", metavar="NAME.PARAM=VALUE",
                   help="override a parameter, e.g. acc_A.volume=2e-4 (repeatable)")
    if json_flag:
        p.add_argument("--json", action="store_true", help="print JSON")

def add_dynamic(p: argparse.ArgumentParser) -> None:
    """The flags of the linear-dynamics commands."""
    add_common(p, many=True)
    p.add_argument("--body", choices=("7dof", "fixed-body"), default="7dof",
                   help="body model (default 7dof)")
    p.add_argument("--hydraulics", choices=("auto", "states"), default="auto",
                   help="auto: nets with no valve or pipe become added stiffness; states: a "
                   "pressure state for every compliant net (default auto)")
