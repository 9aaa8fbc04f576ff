"""The design verbs of the command line: ``synthesize`` and ``sweep``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from hydronet.errors import HydronetError
from hydronet.files import write_text
from hydronet.progress import Bar


def cmd_synthesize(args) -> int:
    from hydronet.cli.common import count, writable_folder
    from hydronet.design.circuit_files import circuit_text
    from hydronet.design.synthesis import Spec, synthesize
    from hydronet.design.topology import ChamberSpace, CylinderSet
    count("--circuits", args.circuits, 1, 5)
    count("--limit", args.limit, 1, 1_000_000)
    if args.write:
        writable_folder("--write", args.write)
    space = ChamberSpace([CylinderSet.parse(c) for c in args.cylinders], args.symmetry,
                         args.relations)
    spec = Spec.parse(args.want)
    bar = Bar("synthesize")
    result = synthesize(space, args.circuits, spec, vented=args.vented, limit=args.limit,
                        progress=bar.update)
    bar.done(f"{result.classes:,} classes in {result.seconds:.2f} s")
    if args.simulate:
        _simulate_matches(args, space, result.found)
    if args.write:
        folder = Path(args.write)
        folder.mkdir(exist_ok=True)
        for k, match in enumerate(result.found, 1):
            path = folder / f"synth-{k:03d}.toml"
            try:
                text = circuit_text(space, match, f"synth-{k:03d}")
            except HydronetError as exc:
                match["file"], match["not_written"] = None, str(exc)
                continue
            write_text(path, text)
            match["file"] = str(path)
    if args.json:
        out = result.to_dict()
        for match in out["matches"]:
            match.pop("labels", None)
        print(json.dumps(out, indent=2))
        return 0
    print(f"{result.raw:,} raw assignments, {result.relabelled:,} up to relabelling, "
          f"{result.classes:,} classes up to symmetry ({args.symmetry}); "
          f"{len(result.found)} match {args.want} ({result.seconds:.2f} s)")
    for k, match in enumerate(result.found, 1):
        sig = match["signature"]
        levels = ", ".join(f"{m} {sig[m]}" for m in ("bounce", "roll", "pitch", "warp"))
        needs = [p for p, s in sig["pairs"].items() if s == "relations"]
        coupled = [p for p, s in sig["pairs"].items() if s == "coupled"]
        print(f"{k:3d}. {match['lines']} lines; {levels}"
              + (f"; decoupled given mirror-equal circuits: {', '.join(needs)}" if needs else "")
              + (f"; coupled: {', '.join(coupled)}" if coupled else "")
              + (f" -> {match['file']}" if match.get("file") else "")
              + (f" (not written: {match['not_written']})" if "not_written" in match else ""))
        for net, ports in match["nets"].items():
            print(f"       {net}: {', '.join(ports)}")
        run = match.get("simulation")
        if run is not None:
            print("       " + _run_words(run))
        if match["vented"]:
            print(f"       vented: {', '.join(match['vented'])}")
    return 0


def _simulate_matches(args, space, found: list) -> None:
    """Run each match's circuit through ``--simulate`` on the 14-DOF vehicle and put the
    result in the match (``simulation``): the compiled data kernel runs every topology without
    compiling it (plain Python where the compiled engine is not built)."""
    import time

    from hydronet.circuit.loader import parse_circuit
    from hydronet.cli.common import bounded
    from hydronet.cli.timedomain import _manoeuvre, engine_note
    from hydronet.design.circuit_files import circuit_text
    from hydronet.statics.model import SuspensionModel
    from hydronet.timedomain.compiled import resolve_engine
    from hydronet.timedomain.simulate import simulate
    bounded("--speed", args.speed, 0.0, 400.0, "km/h")
    if args.speed < 10.0:
        raise HydronetError(f"--speed {args.speed:g}: a steering manoeuvre needs the car "
                            "moving; give at least 10 km/h")
    bounded("--duration", args.duration, 0.01, 3600.0, "s (the runs sample every 0.01 s)")
    _check_vehicle(args.vehicle)
    manoeuvre = _manoeuvre(args.simulate)
    engine_note(args.engine)
    engine = args.engine if args.engine != "auto" else resolve_engine("auto")
    if engine in ("numba", "generated"):
        from hydronet.timedomain.compiled import numba_available
        if not numba_available():
            raise HydronetError(f"--engine {engine} needs the optional fast extra: pip install "
                                "'hydronet[fast]' (or --engine python)")
    bar = Bar(f"simulate {args.simulate}", len(found))
    for k, match in enumerate(found, 1):
        name = f"synth-{k:03d}"
        start = time.perf_counter()
        try:
            text = circuit_text(space, match, name)
            circuit = parse_circuit(text, f"{name}.toml", vehicle=args.vehicle)
            run = simulate(SuspensionModel(circuit), manoeuvre, speed=args.speed / 3.6,
                           duration=args.duration, dt=0.01, engine=engine)
        except HydronetError as exc:   # a topology this model cannot run: said per match
            match["simulation"] = {"manoeuvre": args.simulate, "error": str(exc)}
        else:
            m = run.metrics
            match["simulation"] = {
                "manoeuvre": run.manoeuvre, "vehicle": circuit.vehicle.name,
                "speed_km_h": args.speed, "engine": run.work.get("engine", engine),
                "status": run.status, "outcome": run.outcome,
                "max_roll_deg": m["max_roll_deg"], "max_yaw_rate_deg_s": m["max_yaw_rate_deg_s"],
                "max_ltr": m["max_ltr"], "min_tyre_load_N": m["min_tyre_load"],
                "seconds": time.perf_counter() - start}
        bar.update(k)
    bar.done(f"{len(found)} runs")


def _check_vehicle(spec: str | None) -> None:
    """``--vehicle`` of ``--simulate``: it loads and has the 14-DOF model's fields (None: each
    match's own vehicle, checked with its run)."""
    if spec is None:
        return
    from pathlib import Path

    from hydronet.circuit.vehicle import load_vehicle
    from hydronet.timedomain.vehicle14 import missing_fields
    try:
        missing = missing_fields(load_vehicle(spec, Path.cwd()))
    except HydronetError as exc:
        raise HydronetError(f"--vehicle {spec}: {exc}") from None
    if missing:
        raise HydronetError(f"--vehicle {spec}: lacks {', '.join(missing)} for the 14-DOF "
                            "model; give a vehicle with the handling fields")


def _run_words(run: dict) -> str:
    """One line on a match's simulation."""
    if "error" in run:
        return f"{run['manoeuvre']}: not simulated ({run['error']})"
    return (f"{run['manoeuvre']} at {run['speed_km_h']:g} km/h on {run['vehicle']}: status "
            f"{run['status']}, outcome {run['outcome']}, max roll {run['max_roll_deg']:.2f} deg, "
            f"max yaw rate {run['max_yaw_rate_deg_s']:.1f} deg/s, max LTR {run['max_ltr']:.3f} "
            f"(lateral load-transfer ratio), min tyre load {run['min_tyre_load_N']:.0f} N "
            f"({run['engine']}, {run['seconds']:.2f} s)")


def cmd_sweep(args) -> int:
    from hydronet.circuit.library import resolve
    from hydronet.circuit.parameters import parse_override
    from hydronet.design.sweep import METRICS, parse_axis, run_sweep

    path = resolve(args.file)
    parsed = [parse_axis(p) for p in args.param]
    axes = dict(parsed)
    if len(axes) < len(parsed):
        raise HydronetError("--param: a parameter is swept twice; give each one --param")
    metrics, better = [], {}
    for text in args.metric:
        name, _, direction = text.partition(":")
        if direction and direction not in ("min", "max"):
            raise HydronetError(f"--metric {text}: the direction after ':' is min or max")
        metrics.append(name)
        if direction:
            better[name] = direction
    try:
        fixed = dict(parse_override(s) for s in args.set or [])
    except ValueError as exc:
        raise HydronetError(f"--set: {exc}") from None
    both = sorted(set(fixed) & set(axes))
    if both:
        raise HydronetError(f"--set {both[0]}: the parameter is also swept by --param; give "
                            "one or the other")
    from hydronet.cli.common import bounded, check_outputs, count, load_reference, unknown
    check_outputs(args)
    if args.samples is not None:
        count("--samples", args.samples, 1, 10_000_000)
    count("--chunk", args.chunk, 1, 1_000_000)
    count("--workers", args.workers, 0, 256)
    count("--seed", args.seed, 0, 2 ** 32 - 1)
    bounded("--speed", args.speed, 0.0, 400.0, "km/h")
    if args.road.upper() not in "ABCDEFGH" or len(args.road) != 1:
        raise unknown("--road", args.road, list("ABCDEFGH"))
    if args.csv and args.parquet:
        raise HydronetError("--csv and --parquet: give one results file")
    out = args.csv or args.parquet
    for name in metrics:
        if name not in METRICS:
            raise unknown("--metric", name, METRICS)
    bar = Bar(f"sweep {path.name}")
    result = run_sweep(path, axes, metrics, samples=args.samples, seed=args.seed,
                       vehicle=args.vehicle, fixed=fixed, linearisation=args.linearisation,
                       body=args.body, road=args.road, speed=args.speed / 3.6,
                       chunk=args.chunk, workers=args.workers, scheduler=args.scheduler,
                       out=out, better=better, progress=bar.update,
                       reference=load_reference(args.reference) if args.reference else None,
                       pipes=args.pipes)
    n = len(result.pareto)
    bar.done(f"{n:,} designs")
    if args.plot:
        from hydronet.pictures.plots import plot_pareto
        plot_pareto(result, metrics[:2], args.plot)
    front = result.pareto_rows()
    if args.json:
        print(json.dumps({"output": out, "designs": n, "metrics": metrics,
                          "better": result.better, "reused_chunks": result.chunks_reused,
                          "pareto": front}, indent=2))
        return 0
    print(f"{result.name}: {n:,} designs, {len(metrics)} metrics"
          + (f", results in {out}" if out else "")
          + (f" ({result.chunks_reused} chunks reused)" if result.chunks_reused else ""))
    for m in metrics:
        v = result.values[m]
        print(f"  {m:22s} {np.nanmin(v):12.5g} .. {np.nanmax(v):12.5g} {METRICS[m].unit}"
              f"  ({result.better[m]} is better)")
    if len(metrics) >= 2:
        print(f"  Pareto front: {len(front)} design{'' if len(front) == 1 else 's'}")
        for row in front[:10]:
            print("   " + ", ".join(f"{k} {row[k]:.4g}" for k in list(result.params)
                                     + metrics))
    return 0


SIMULATED = ("fishhook", "sine-with-dwell", "braking", "step-steer", "constant-radius")
"""The manoeuvres ``synthesize --simulate`` runs."""


def add_commands(sub) -> None:
    """Register ``synthesize`` (and ``sweep``) on the main parser's subcommands."""
    from hydronet.cli.common import command

    p = command(sub, "synthesize", "every interconnection topology meeting a mode "
                       "specification")
    p.add_argument("--cylinders", action="append", required=True,
                   help="a cylinder set, kind:corners, e.g. double:FL,FR,RL,RR or "
                   "single:FL,FR,RL,RR; repeat for several sets")
    p.add_argument("--circuits", type=int, required=True, help="at most this many circuits")
    p.add_argument("--want", default="", help="e.g. roll=stiff,bounce=unchanged,pitch="
                   "unchanged,warp=unchanged,decoupled (levels stiff, unchanged, free, any)")
    p.add_argument("--vented", action="store_true", help="allow chambers vented to the "
                   "reservoir (in no circuit)")
    p.add_argument("--symmetry", default="lr+fr", choices=("lr+fr", "lr", "none"),
                   help="mirror symmetries that identify topologies (how the space is reduced "
                   "to classes: changes the counts, never a verdict)")
    p.add_argument("--relations", default="lr+fr", choices=("lr+fr", "lr", "none"),
                   help="mirror symmetries whose equal parameters a verdict may assume "
                   "(mirror-image circuits with equal volume stiffness)")
    p.add_argument("--limit", type=int, default=100, help="matches to keep")
    p.add_argument("--write", metavar="DIR", help="write each match as a circuit file")
    p.add_argument("--json", action="store_true", help="JSON: raw, classes, matches")
    from hydronet.cli.timedomain import ENGINE_CHOICES
    p.add_argument("--simulate", metavar="MANOEUVRE", choices=SIMULATED,
                   help="run each match on the 14-DOF vehicle through this manoeuvre (fishhook, sine-with-dwell, braking, "
                   "step-steer, constant-radius): status, outcome, peak roll, yaw rate and "
                   "load transfer per match, every topology on the one compiled kernel")
    p.add_argument("--vehicle", help="vehicle preset or vehicle TOML of --simulate (with the "
                   "handling fields; default: each written circuit's own)")
    p.add_argument("--speed", type=float, default=60.0, help="entry speed of --simulate (km/h)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time of --simulate (s)")
    p.add_argument("--engine", choices=ENGINE_CHOICES, default="auto",
                   help="engine of --simulate, as for simulate")
    p.set_defaults(func=cmd_synthesize)

    from hydronet.design.sweep import CHUNK, METRICS
    p = command(sub, "sweep", "parameter sweep of one circuit: metrics, Pareto front")
    p.add_argument("file", help="circuit TOML (or the name of a shipped circuit)")
    p.add_argument("--param", action="append", required=True,
                   help="NAME=lo:hi:n (grid axis), NAME=lo:hi (with --samples) or "
                   "NAME=v1,v2,...; repeat")
    p.add_argument("--metric", action="append", required=True,
                   help=f"NAME[:min|max]; one of {', '.join(METRICS)}")
    p.add_argument("--samples", type=int, help="Latin hypercube of this many designs "
                   "instead of the full grid")
    p.add_argument("--seed", type=int, default=0, help="Latin hypercube seed")
    p.add_argument("--csv", metavar="FILE.csv", help="write the results as CSV (an "
                   "interrupted sweep resumes from FILE.csv.parts)")
    p.add_argument("--parquet", metavar="FILE.parquet", help="write the results as Parquet "
                   "(the parquet extra)")
    p.add_argument("--plot", metavar="FILE", help="Pareto plot of the first two metrics "
                   "(.png, .svg or .pdf)")
    p.add_argument("--workers", type=int, default=0, help="local worker processes (0: in this process)")
    p.add_argument("--scheduler", help="Dask scheduler address tcp://HOST:PORT (dask extra)")
    p.add_argument("--chunk", type=int, default=CHUNK, help="designs per task")
    p.add_argument("--road", default="C", help="ISO 8608 road class (A-H) of the ride metrics")
    p.add_argument("--speed", type=float, default=60.0, help="speed of the ride and fishhook metrics (km/h)")
    p.add_argument("--body", default="7dof", choices=("7dof", "fixed-body"), help="body model")
    p.add_argument("--vehicle", help="vehicle preset or vehicle TOML (overrides the file's)")
    p.add_argument("--linearisation", default="polytropic", choices=("polytropic", "thesis"),
                   help="gas linearisation at the working point")
    p.add_argument("--set", action="append", metavar="NAME.PARAM=VALUE",
                   help="fixed override of a parameter in SI units (repeatable)")
    p.add_argument("--reference", metavar="FILE", help="circuit whose fishhook yaw-rate "
                   "history the yaw_rate_mismatch metric compares with")
    p.add_argument("--pipes", choices=("lumped", "segments", "distributed"),
                   help="model every pipe so, overriding the file's model keys (a pipe's own "
                   "values sweep only lumped)")
    p.add_argument("--json", action="store_true", help="JSON summary with the Pareto set")
    p.set_defaults(func=cmd_sweep)
