"""Commands of the static stage: ``stiffness``, ``check``, ``curves`` and ``circuits``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json
import sys

from hydronet.cli.common import add_common, check_outputs, load_model


def cmd_stiffness(args) -> int:
    from hydronet.statics.stiffness import mode_stiffness

    result = mode_stiffness(load_model(args))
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
    from hydronet.statics.check import check

    result = check(load_model(args))
    print(json.dumps(result.to_dict(), indent=2) if args.json else result.report())
    return 0 if result.passed else 1


def cmd_circuits(args) -> int:
    from hydronet.circuit.library import circuits_folder, shipped_circuits
    from hydronet.circuit.vehicle import preset_names

    folder = circuits_folder()
    print(f"circuits ({folder if folder else 'none found; set HYDRONET_CIRCUITS'}):")
    for name, _, desc in shipped_circuits():
        print(f"  {name:<14} {desc}")
    print("vehicle presets:")
    for name in preset_names():
        print(f"  {name}")
    return 0


def cmd_curves(args) -> int:
    from hydronet.statics.curves import static_curves

    check_outputs(args)
    results = [static_curves(load_model(args, f), modes=args.mode, points=args.points)
               for f in args.file]
    if args.csv:
        from hydronet.statics.curves import write_csv
        write_csv(results, args.csv)
        print(f"wrote {args.csv}")
    if args.plot:
        from hydronet.pictures.plots import plot_static_curves
        plot_static_curves(results, args.plot, quantity=args.quantity)
        print(f"wrote {args.plot}")
    if not args.csv and not args.plot:
        for r in results:
            print(r.table())
    for r in results:
        for note in r.notes:
            print(f"note: {r.name}: {note}", file=sys.stderr)
    return 0


def add_commands(sub) -> None:
    """Add this group's commands to the ``hydronet`` subparsers."""
    p = sub.add_parser("stiffness", help="the four mode stiffnesses")
    add_common(p)
    p.add_argument("--symbolic", action="store_true", help="print the sympy expressions")
    p.set_defaults(func=cmd_stiffness)

    p = sub.add_parser("check", help="D-matrices, volume response, decoupling certificate, "
                       "[expect] claims (exit 1 when a claim fails)")
    add_common(p)
    p.set_defaults(func=cmd_check)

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
    p = sub.add_parser("circuits", help="list the shipped circuits and vehicle presets")
    p.set_defaults(func=cmd_circuits)
