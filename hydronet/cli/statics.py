"""Commands of the static stage: ``stiffness``, ``check``, ``curves`` and ``circuits``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json
import sys

from hydronet.cli.common import add_common, check_outputs, command, load_model
from hydronet.files import write_rows


def cmd_stiffness(args) -> int:
    from hydronet.statics.stiffness import mode_stiffness

    check_outputs(args)
    result = mode_stiffness(load_model(args))
    if args.csv:
        write_rows(result.rows(), args.csv)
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

    check_outputs(args)
    result = check(load_model(args))
    if args.csv:
        write_rows(result.rows(), args.csv)
    print(json.dumps(result.to_dict(), indent=2) if args.json else result.report())
    return 0 if result.passed else 1


def cmd_circuits(args) -> int:
    from hydronet.circuit.library import circuits_folder, shipped_circuits
    from hydronet.circuit.vehicle import preset_names

    check_outputs(args)
    folder = circuits_folder()
    circuits = [{"name": name, "path": str(path), "description": desc}
                for name, path, desc in shipped_circuits()]
    if args.csv:
        write_rows([{"kind": "circuit", **c} for c in circuits] +
                   [{"kind": "vehicle", "name": v, "path": "", "description": ""}
                    for v in preset_names()], args.csv)
    if args.json:
        print(json.dumps({"folder": str(folder) if folder else None, "circuits": circuits,
                          "vehicles": preset_names()}, indent=2))
        return 0
    print(f"circuits ({folder if folder else 'none found; set HYDRONET_CIRCUITS'}):")
    for c in circuits:
        print(f"  {c['name']:<14} {c['description']}")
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
        write_rows([row for r in results for row in r.rows()], args.csv)
    if args.plot:
        from hydronet.pictures.plots import plot_static_curves
        plot_static_curves(results, args.plot, quantity=args.quantity)
    if args.json:
        print(json.dumps([r.to_dict() for r in results], indent=2))
    else:
        for r in results:
            print(r.table())
        for path in (args.csv, args.plot):
            if path:
                print(f"wrote {path}")
    for r in results:
        for note in r.notes:
            print(f"note: {r.name}: {note}", file=sys.stderr)
    return 0


def add_commands(sub) -> None:
    """Add this group's commands to the ``hydronet`` subparsers."""
    p = command(sub, "stiffness", "the four mode stiffnesses (thesis definitions) and damping")
    add_common(p)
    p.add_argument("--symbolic", action="store_true", help="print the sympy expressions")
    p.set_defaults(func=cmd_stiffness)

    p = command(sub, "check", "D-matrices, volume response, decoupling certificate and "
                "[expect] claims (exit 1 when a claim fails)")
    add_common(p)
    p.set_defaults(func=cmd_check)

    p = command(sub, "curves", "nonlinear static force or moment and tangent stiffness "
                "against deflection, per mode")
    add_common(p, many=True, outputs=("json", "csv", "plot"), linearised=False)
    p.add_argument("--mode", action="append", choices=("bounce", "roll", "pitch", "warp"),
                   help="mode to compute (repeatable; default all four)")
    p.add_argument("--points", type=int, default=41, help="points per curve")
    p.add_argument("--quantity", choices=("stiffness", "force"), default="stiffness",
                   help="what --plot draws: tangent stiffness or force/moment")
    p.set_defaults(func=cmd_curves)

    p = command(sub, "circuits", "list the shipped circuits and vehicle presets")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.add_argument("--csv", metavar="FILE.csv", help="also write the list as a CSV table")
    p.set_defaults(func=cmd_circuits)
