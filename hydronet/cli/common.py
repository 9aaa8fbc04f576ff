"""What every command shares: loading a circuit with its overrides, the common flags and
output checks (may import every stage; imported by the command modules).

Stage: cli; may import every stage.
"""
from __future__ import annotations

import argparse
import sys
import warnings

from hydronet.errors import HydronetError, PlausibilityWarning
from hydronet.files import writable_file  # noqa: F401 - the commands' output check
from hydronet.statics.working_point import LINEARISATIONS


def load_model(args, file=None):
    """The :class:`SuspensionModel` of ``file`` (or ``args.file``) with ``--vehicle``, ``--set``
    and ``--linearisation`` applied."""
    from hydronet.circuit.library import resolve
    from hydronet.circuit.loader import load_circuit
    from hydronet.circuit.parameters import parse_override, with_parameters, with_pipe_model
    from hydronet.statics.model import SuspensionModel

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlausibilityWarning)  # printed below, once
        circuit = load_circuit(resolve(file or args.file), vehicle=getattr(args, "vehicle", None))
        if getattr(args, "pipes", None):   # before --set, which may then give segments
            circuit = with_pipe_model(circuit, args.pipes)
        overrides = getattr(args, "set", None) or []
        if overrides:
            try:
                items = [parse_override(o) for o in overrides]
            except ValueError as exc:
                raise HydronetError(f"--set: {exc}") from None
            pairs = dict(items)
            if len(pairs) < len(items):
                twice = next(k for k in pairs if sum(1 for n, _ in items if n == k) > 1)
                raise HydronetError(f"--set {twice} is given twice; give each parameter once")
            circuit = with_parameters(circuit, pairs)
    report_warnings(circuit, getattr(args, "strict", False))
    report_pipe_models(circuit)
    return SuspensionModel(circuit, getattr(args, "linearisation", "polytropic"))


def load_reference(file: str):
    """A reference circuit as its file gives it (``--set`` and ``--vehicle`` are the tuned
    or swept circuit's, not the reference's)."""
    from hydronet.circuit.library import resolve
    from hydronet.circuit.loader import load_circuit

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlausibilityWarning)
        return load_circuit(resolve(file))


def report_warnings(circuit, strict: bool) -> None:
    """Print a circuit's plausibility warnings on stderr, or refuse them under ``--strict``."""
    from hydronet.errors import CircuitFileError

    if circuit.warnings and strict:
        raise CircuitFileError(circuit.path, [*circuit.warnings])
    for w in circuit.warnings:
        print(f"warning: {w.format(circuit.path)} (--strict makes this an error)",
              file=sys.stderr)


def report_pipe_models(circuit) -> None:
    """Print on stderr each lumped pipe used beyond the frequency where it is 5 % off."""
    from hydronet.linear.pipemodels import pipe_advice

    for advice in pipe_advice(circuit):
        if advice.warns:
            print(f"warning: {circuit.path}: {advice.message()}", file=sys.stderr)


def linear_systems(args):
    """The coupled linear systems of every file in ``args.file``."""
    from hydronet.linear.coupler import couple

    return [couple(load_model(args, f), args.body, args.hydraulics) for f in args.file]


MAX_POINTS = 100_000
"""The most points a curve or frequency response may have."""
PICTURES = (".png", ".svg", ".pdf")
"""Picture formats that ``--plot`` writes."""
OUTPUTS = {"plot": PICTURES, "csv": (".csv",), "html": (".html",), "parquet": (".parquet",)}
"""Every output flag and the file suffixes it takes: one rule for all commands."""


def check_outputs(args) -> None:
    """Output paths and counts checked before any work, so nothing is half written.

    Every output flag (``--plot``, ``--csv``, ``--html``, ``--parquet``) must name a file with
    one of its suffixes, in a folder that exists and can be written, and not a folder itself.
    """
    points = getattr(args, "points", None)
    if points is not None:
        count("--points", points, 3, MAX_POINTS)
    for flag, suffixes in OUTPUTS.items():
        path = getattr(args, flag, None)
        if path:
            writable_file(f"--{flag}", path, suffixes)


def bounded(flag: str, value: float, lo: float, hi: float, unit: str) -> float:
    """A flag's number, finite and in ``(lo, hi]``, or an error saying the range."""
    import math

    if not (isinstance(value, (int, float)) and math.isfinite(value) and lo < value <= hi):
        raise HydronetError(f"{flag} {value}: give a finite value in ({lo:g}, {hi:g}] {unit}")
    return value


def count(flag: str, value: int, lo: int, hi: int) -> int:
    """A flag's whole number in ``[lo, hi]``, or an error saying the range."""
    if not lo <= value <= hi:
        raise HydronetError(f"{flag} {value}: give a whole number from {lo:,} to {hi:,}")
    return value


def writable_folder(flag: str, path: str, what: str = "the circuit files") -> None:
    """An output folder that the command creates: not a file, its parent existing and
    writable (the same rule as for output files)."""
    import os

    if os.path.exists(path) and not os.path.isdir(path):
        raise HydronetError(f"{flag} {path}: is a file; give a folder for {what}")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise HydronetError(f"{flag} {path}: its folder {parent} does not exist; create it "
                            "first")
    if not os.access(parent if not os.path.isdir(path) else path, os.W_OK):
        raise HydronetError(f"{flag} {path}: cannot be written")


def unknown(what: str, value: str, choices) -> HydronetError:
    """The error for an unknown name, with the closest known one suggested."""
    from hydronet.textutil import closest

    choices = list(choices)
    hint = closest(value, choices)
    return HydronetError(f"unknown {what} {value!r}" + (f"; did you mean {hint!r}?" if hint
                                                         else "") +
                         f" (known: {', '.join(choices)})")


class HelpFormatter(argparse.HelpFormatter):
    """Help that states every option's default (when it has one)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if "%(default)" not in text and action.default is not None \
                and action.default is not False and action.default != argparse.SUPPRESS \
                and action.option_strings and action.nargs != 0:
            text += " (default: %(default)s)"
        return text


class Parser(argparse.ArgumentParser):
    """An argument parser whose unknown choices get a suggestion (``fishook`` -> did you
    mean ``fishhook``?); errors exit with status 2, as argparse's do."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str):
        import re

        from hydronet.textutil import closest

        m = re.search(r"invalid choice: '([^']*)' \(choose from (.*)\)", message)
        if m:
            choices = re.findall(r"'([^']*)'", m.group(2)) or \
                [c.strip() for c in m.group(2).split(",")]
            hint = closest(m.group(1), choices)
            if hint:
                message += f"; did you mean {hint!r}?"
        super().error(message)


def add_common(p: argparse.ArgumentParser, many: bool = False,
               outputs: tuple[str, ...] = ("json", "csv"), linearised: bool = True) -> None:
    """The file argument(s), the flags every analysis takes and its output flags.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    many : bool
        Several files (compared side by side) instead of one.
    outputs : tuple of str
        Output flags among ``json`` (print JSON), ``csv`` (write a table), ``plot`` (write a
        picture).
    linearised : bool
        Whether the analysis linearises the gas at the working point (and so takes
        ``--linearisation``); the nonlinear ones (curves, the time domain) do not.
    """
    if many:
        p.add_argument("file", nargs="+", help="circuit TOMLs (or shipped circuit names)")
    else:
        p.add_argument("file", help="circuit TOML (or the name of a shipped circuit)")
    p.add_argument("--vehicle", help="vehicle preset or vehicle TOML (overrides the file's)")
    if linearised:
        p.add_argument("--linearisation", choices=LINEARISATIONS, default="polytropic",
                       help="gas linearisation at the working point")
    p.add_argument("--set", action="append", metavar="NAME.PARAM=VALUE",
                   help="override a parameter in SI units, e.g. acc_A.volume=2e-4 "
                   "(repeatable)")
    p.add_argument("--pipes", choices=("lumped", "segments", "distributed"),
                   help="model every pipe so, overriding the file's model keys (segments: "
                   "their count from each pipe's max_frequency)")
    p.add_argument("--strict", action="store_true", help="refuse values outside the "
                   "plausible range for a road vehicle instead of warning")
    if "json" in outputs:
        p.add_argument("--json", action="store_true", help="print JSON instead of text")
    if "csv" in outputs:
        p.add_argument("--csv", metavar="FILE.csv", help="also write the results as a tidy "
                       "CSV table")
    if "plot" in outputs:
        p.add_argument("--plot", metavar="FILE", help="also write a picture (.png, .svg or "
                       ".pdf)")


def add_dynamic(p: argparse.ArgumentParser, outputs: tuple[str, ...] = ("json", "csv")) -> None:
    """The flags of the linear-dynamics commands."""
    add_common(p, many=True, outputs=outputs)
    p.add_argument("--body", choices=("7dof", "fixed-body"), default="7dof",
                   help="body model")
    p.add_argument("--hydraulics", choices=("auto", "states", "condensed"), default="auto",
                   help="auto: nets with no valve or pipe become added stiffness, the others "
                   "get a pressure state; states: a pressure state for every compliant net "
                   "(the thesis's 16/18-state form); condensed: every compliant net as added "
                   "stiffness (refused when a valve or pipe separates one)")


def command(sub, name: str, help: str) -> argparse.ArgumentParser:
    """A subcommand parser with hydronet's help formatter."""
    return sub.add_parser(name, help=help, description=help[:1].upper() + help[1:] + ".",
                          formatter_class=HelpFormatter)


def verify_written(text: str, path: str, values: dict[str, float]) -> None:
    """A circuit file about to be written must load from its folder and hold exactly
    ``values`` (``component.param`` -> SI value)."""
    from pathlib import Path

    from hydronet.circuit.loader import parse_circuit
    from hydronet.statics.sensitivity import parameter_value

    try:  # read as the file will be read: from its own folder (its warnings were printed)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PlausibilityWarning)
            circuit = parse_circuit(text, path, folder=Path(path).resolve().parent)
    except HydronetError as exc:
        raise HydronetError(f"{path}: the written file would not load there ({exc}); "
                            "write it beside the source file, or give its vehicle an absolute "
                            "path") from None
    for name, value in values.items():
        if parameter_value(circuit, name) != value:  # pragma: no cover - a writer bug
            raise RuntimeError(f"{path}: {name} did not round-trip")
