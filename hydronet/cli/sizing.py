"""Sizing commands: ``sensitivity`` and ``tune``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json
import shlex
import sys

from hydronet.cli.common import (
    add_common,
    bounded,
    check_outputs,
    command,
    load_model,
    load_reference,
    verify_written,
    writable_file,
)
from hydronet.errors import HydronetError
from hydronet.files import write_rows


def cmd_sensitivity(args) -> int:
    from hydronet.design.sensitivity import DEFAULT_QUANTITIES, sensitivity

    check_outputs(args)
    if args.top < 0:
        raise HydronetError(f"--top {args.top}: give 0 (all) or a positive count")
    quantities = _split(args.quantity) or list(DEFAULT_QUANTITIES)
    result = sensitivity(load_model(args), quantities, _split(args.param) or None,
                         body=args.body, symbolic=args.symbolic)
    if args.csv:
        write_rows(result.rows(), args.csv)
    if args.json:
        print(json.dumps(_finite(result.to_dict()), indent=2))
    else:
        print(result.table(args.top or None))
    return 0


def cmd_tune(args) -> int:
    from hydronet.design.circuit_files import with_values
    from hydronet.design.tune import Target, parse_bounds, tune
    from hydronet.files import read_text, write_text

    check_outputs(args)
    if args.write:
        writable_file("--write", args.write, (".toml",))
    bounded("--speed", args.speed, 0.0, 400.0, "km/h")
    if args.road not in tuple("ABCDEFGH"):
        from hydronet.cli.common import unknown
        raise unknown("--road", args.road, list("ABCDEFGH"))
    free = {}
    for text in args.free:
        name, lo, hi = parse_bounds(text)
        if name in free:
            raise HydronetError(f"--free {name} is given twice; give each parameter once")
        free[name] = (lo, hi)
    ties = {}
    for text in args.tie or []:
        follower, sep, leader = text.partition("=")
        if not sep or not follower.strip() or not leader.strip():
            raise HydronetError(f"--tie {text}: use FOLLOWER=LEADER, for example "
                                "roll_FR.bore=roll_FL.bore (the leader must be free)")
        ties[follower.strip()] = leader.strip()
    targets = [Target.parse(t) for t in args.target]
    model = load_model(args)
    reference = load_reference(args.reference) if args.reference else None
    if args.write:
        _refuse_vehicle_fields(model.circuit, free, ties)
        if args.vehicle or any(s.strip().startswith("vehicle.") for s in args.set or []):
            raise HydronetError("--write with --vehicle or --set vehicle.*: the written circuit "
                                "file cannot hold a vehicle change; edit the vehicle file, or "
                                "tune without --write")
    from hydronet.progress import Bar
    bar = Bar("tune")
    result = tune(model, free, targets, ties=ties, body=args.body, road=args.road,
                  speed=args.speed / 3.6, reference=reference, progress=bar.update)
    bar.done(f"{len(result.path)} evaluations in {result.seconds:.2f} s")
    if args.write:
        command_line = "hydronet tune " + " ".join(shlex.quote(a) for a in sys.argv[2:]) \
            if sys.argv[1:2] == ["tune"] else "hydronet tune (Python API)"
        note = ["Tuned by hydronet " + _version() + ":", "  " + command_line]
        note += [f"  free {p}: {lo:g} .. {hi:g}" for p, (lo, hi) in result.bounds.items()]
        for q, t in result.targets.items():
            unit = "" if t["unit"] == "-" else f" {t['unit']}"
            note.append(f"  target {q} {t['relation']} {t['target']:.6g}{unit}: reached "
                        f"{t['reached']:.6g}{unit}, " + ("met" if t["met"] else "NOT MET"))
        note.append(f"  check: {result.verdict}")
        note.append("")
        from hydronet.circuit.parameters import parse_override
        written = dict(parse_override(s) for s in args.set or [])  # --set values go in too
        written.update(result.parameter_values())
        if args.set:
            note.insert(2, "  with --set " + " ".join(args.set))
        text = with_values(read_text(model.circuit.path), written, note)
        verify_written(text, args.write, result.parameter_values())
        write_text(args.write, text)
    if args.csv:
        write_rows(_rows(result), args.csv)
    if args.plot:
        result.plot().savefig(args.plot, dpi=150)
    if args.json:
        print(json.dumps(_finite(result.to_dict()), indent=2))
    else:
        print(result.report())
        if args.write:
            print(f"  written: {args.write}")
    return 0 if result.reached and result.claims_passed is not False else 1


def _finite(data):
    """JSON-ready: NaN and infinities (an absent mode, a zero warp stiffness) as null."""
    import math
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: _finite(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [_finite(v) for v in data]
    return data


def _version() -> str:
    from hydronet import __version__
    return __version__


def _refuse_vehicle_fields(circuit, free, ties) -> None:
    from hydronet.design.sensitivity import expand_parameters
    names = expand_parameters(circuit, list(free) + list(ties))
    vehicle = [n for n in names if n.startswith("vehicle.")]
    if vehicle:
        raise HydronetError(f"--write: {vehicle[0]} is a vehicle field; the circuit file "
                            "cannot hold it (it belongs in the vehicle file): tune without "
                            "--write, or free component parameters only")


def _rows(result) -> list[dict]:
    rows = []
    for p, v in result.parameter_values().items():
        lead = result.ties.get(p, p)
        lo, hi = result.bounds[lead]
        rows.append({"kind": "parameter", "name": p, "value": v, "start": result.start[lead],
                     "lower": lo, "upper": hi, "tied_to": result.ties.get(p, ""),
                     "active_bound": result.active.get(lead, ""), "unit": "SI"})
    for q, t in result.targets.items():
        rows.append({"kind": "target", "name": q, "value": t["reached"], "start": t["start"],
                     "target": t["target"], "relation": t["relation"], "met": t["met"],
                     "unit": t["unit"], "derivatives": t["gradient"]})
    keys = list(dict.fromkeys(k for r in rows for k in r))
    return [{k: r.get(k, "") for k in keys} for r in rows]


def _split(values) -> list[str]:
    return [v.strip() for item in (values or []) for v in item.split(",") if v.strip()]


def add_commands(sub) -> None:
    """Add this group's commands to the ``hydronet`` subparsers."""
    from hydronet.design.quantities import METRICS
    from hydronet.design.sensitivity import DEFAULT_QUANTITIES, EXACT_GROUPS

    exact = [m for m, s in METRICS.items() if s.group in EXACT_GROUPS]
    p = command(sub, "sensitivity", "exact normalised sensitivities d ln q / d ln p of the mode "
                "stiffnesses, frequencies and damping ratios to every parameter")
    add_common(p)
    p.add_argument("--quantity", action="append", metavar="Q[,Q...]",
                   help=f"quantities (default {','.join(DEFAULT_QUANTITIES)}); any of "
                   f"{', '.join(exact)}")
    p.add_argument("--param", action="append", metavar="NAME[,NAME...]",
                   help="parameters or globs such as 'roll_*.bore' (default: every numeric "
                   "parameter and vehicle field)")
    p.add_argument("--body", choices=("7dof", "fixed-body"), default="7dof",
                   help="body model of the modal quantities")
    p.add_argument("--top", type=int, default=8, help="parameters listed per quantity (0: all)")
    p.add_argument("--symbolic", action="store_true", help="also print the static quantities' "
                   "expressions and partial derivatives in the derivation's symbols")
    p.set_defaults(func=cmd_sensitivity)

    p = command(sub, "tune", "size free parameters to targets by bounded least squares (exit 1 "
                "when a target is not met or the tuned circuit's [expect] claims fail)")
    add_common(p, outputs=("json", "csv", "plot"))
    p.add_argument("--free", action="append", required=True, metavar="NAME=LO:HI",
                   help="a free parameter and its bounds in SI units; a glob such as "
                   "'roll_*.bore=0.02:0.05' frees a mirror-equal set as one value (repeatable)")
    p.add_argument("--target", action="append", required=True, metavar="Q=VALUE[:WEIGHT]",
                   help="a target (also Q<=VALUE, Q>=VALUE) in the quantity's unit; "
                   f"quantities: {', '.join(METRICS)} (repeatable)")
    p.add_argument("--tie", action="append", metavar="FOLLOWER=LEADER",
                   help="keep a parameter equal to a free one (repeatable)")
    p.add_argument("--write", metavar="OUT.toml", help="write the tuned circuit file, with a "
                   "note of what was tuned, to which targets and what was reached")
    p.add_argument("--reference", metavar="FILE", help="circuit whose fishhook yaw-rate "
                   "history yaw_rate_mismatch compares with")
    p.add_argument("--body", choices=("7dof", "fixed-body"), default="7dof",
                   help="body model of the modal, FRF and ride quantities")
    p.add_argument("--road", default="C", help="ISO 8608 road class (A-H) of the ride "
                   "quantities")
    p.add_argument("--speed", type=float, default=60.0, help="speed of the ride quantities and "
                   "the fishhook (km/h)")
    p.set_defaults(func=cmd_tune)
