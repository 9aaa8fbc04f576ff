"""Command-line interface: parse, call the API, print. Errors become one line and exit 2."""
from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from .errors import CircuitFileError, HydronetError
from .statics import LINEARISATIONS


def _load(args):
    from .library import resolve
    from .loader import load_circuit
    from .model import SuspensionModel

    circuit = load_circuit(resolve(args.file), vehicle=getattr(args, "vehicle", None))
    return SuspensionModel(circuit, getattr(args, "linearisation", "polytropic"))


def cmd_stiffness(args) -> int:
    from .stiffness import mode_stiffness

    result = mode_stiffness(_load(args))
    if args.json:
        out = result.to_dict()
        if args.symbolic:
            out["expressions"] = {m: str(e) for m, e in result.expressions.items()}
            out["relations"] = result.relations
        print(json.dumps(out, indent=2))
    else:
        print(result.table(symbolic=args.symbolic))
    return 0


def cmd_check(args) -> int:
    from .check import check

    result = check(_load(args))
    print(json.dumps(result.to_dict(), indent=2) if args.json else result.report())
    return 0 if result.passed else 1


def cmd_circuits(args) -> int:
    from .library import circuits_folder, shipped_circuits
    from .vehicle import preset_names

    folder = circuits_folder()
    print(f"circuits ({folder if folder else 'none found; set HYDRONET_CIRCUITS'}):")
    for name, _, desc in shipped_circuits():
        print(f"  {name:<14} {desc}")
    print("vehicle presets:")
    for name in preset_names():
        print(f"  {name}")
    return 0


def cmd_curves(args) -> int:
    from .curves import static_curves

    results = [static_curves(_load(argparse.Namespace(**{**vars(args), "file": f})),
                             modes=args.mode, points=args.points) for f in args.file]
    if args.csv:
        from .curves import write_csv
        write_csv(results, args.csv)
        print(f"wrote {args.csv}")
    if args.plot:
        from .plotting import plot_static_curves
        plot_static_curves(results, args.plot, quantity=args.quantity)
        print(f"wrote {args.plot}")
    if not args.csv and not args.plot:
        for r in results:
            print(r.table())
    for r in results:
        for note in r.notes:
            print(f"note: {r.name}: {note}", file=sys.stderr)
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hydronet", description="Hydraulically interconnected suspensions: mode "
        "stiffness, D-matrices and mode-decoupling certificates from circuit files.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def common(p, json_flag=True):
        p.add_argument("file", help="circuit TOML (or the name of a shipped circuit)")
        p.add_argument("--vehicle", help="vehicle preset or vehicle TOML (overrides the file)")
        p.add_argument("--linearisation", choices=LINEARISATIONS, default="polytropic",
                       help="gas linearisation at the working point (default polytropic)")
        if json_flag:
            p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser("stiffness", help="the four mode stiffnesses")
    common(p)
    p.add_argument("--symbolic", action="store_true", help="print the sympy expressions")
    p.set_defaults(func=cmd_stiffness)

    p = sub.add_parser("check", help="D-matrices, volume response, decoupling certificate, "
                       "[expect] claims (exit 1 when a claim fails)")
    common(p)
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("circuits", help="list the shipped circuits and vehicle presets")
    p.set_defaults(func=cmd_circuits)

    p = sub.add_parser("curves", help="nonlinear static force/moment and stiffness vs "
                       "deflection for each mode")
    p.add_argument("file", nargs="+", help="one or more circuit TOMLs (compared in one plot)")
    p.add_argument("--vehicle", help="vehicle preset or vehicle TOML (overrides the files)")
    p.add_argument("--mode", action="append", choices=("bounce", "roll", "pitch", "warp"),
                   help="mode(s) to compute (default all)")
    p.add_argument("--points", type=int, default=41, help="points per curve (default 41)")
    p.add_argument("--csv", help="write the curves to this CSV file")
    p.add_argument("--plot", help="write a plot (PNG, PDF or SVG) to this file")
    p.add_argument("--quantity", choices=("stiffness", "force"), default="stiffness",
                   help="what to plot: tangent stiffness or force/moment (default stiffness)")
    p.set_defaults(func=cmd_curves)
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
        print(f"error: {args.file if isinstance(getattr(args, 'file', None), str) else ''}"
              f"{': ' if isinstance(getattr(args, 'file', None), str) else ''}{exc}",
              file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
