"""Command-line interface: parse, call the API, print. Errors become one line and exit 2."""
from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from .errors import CircuitFileError, HydronetError
from .statics import LINEARISATIONS


def _load(args, file=None):
    from .batch import parse_override, with_parameters
    from .library import resolve
    from .loader import load_circuit
    from .model import SuspensionModel

    circuit = load_circuit(resolve(file or args.file), vehicle=getattr(args, "vehicle", None))
    overrides = getattr(args, "set", None) or []
    if overrides:
        try:
            pairs = dict(parse_override(o) for o in overrides)
        except ValueError as exc:
            raise HydronetError(str(exc)) from None
        circuit = with_parameters(circuit, pairs)
    return SuspensionModel(circuit, getattr(args, "linearisation", "polytropic"))


def _systems(args):
    from .coupler import couple

    return [couple(_load(args, f), args.body, args.hydraulics) for f in args.file]


def cmd_modal(args) -> int:
    from .modal import modal_analysis

    results = [modal_analysis(s) for s in _systems(args)]
    if args.json:
        print(json.dumps([{"file": f, **r.to_dict()} for f, r in zip(args.file, results)],
                         indent=2))
        return 0
    if len(results) == 1:
        print(results[0].table())
        return 0
    print(_side_by_side(results))
    return 0


def _side_by_side(results) -> str:
    """Frequencies of several configurations by mode name."""
    names = []
    for r in results:
        for m in r.modes:
            if m.name not in names:
                names.append(m.name)
    width = max(12, *(len(r.name) + 2 for r in results))
    lines = ["natural frequency (Hz) [damping ratio] by mode",
             f"  {'mode':<14}" + "".join(f"{r.name:>{width + 8}}" for r in results)]
    for name in names:
        cells = []
        for r in results:
            m = r.by_name().get(name)
            cells.append(f"{m.frequency_hz:{width}.4g} [{m.damping_ratio:4.2f}]" if m else
                         f"{'-':>{width + 8}}")
        lines.append(f"  {name:<14}" + "".join(cells))
    return "\n".join(lines)


def cmd_frf(args) -> int:
    import numpy as np

    from .response import frequency_response

    _check_outputs(args)
    if not (np.isfinite(args.fmin) and np.isfinite(args.fmax) and 0 < args.fmin < args.fmax):
        raise HydronetError("--fmin and --fmax: need finite 0 < fmin < fmax")
    freqs = np.logspace(np.log10(args.fmin), np.log10(args.fmax), args.points)
    systems = _systems(args)
    for name, known in (("input", systems[0].inputs), ("output", systems[0].outputs)):
        value = getattr(args, name)
        if value not in known:
            raise HydronetError(f"unknown {name} {value!r}; use one of {', '.join(known)}")
    responses = [frequency_response(s, freqs, [args.input], [args.output]) for s in systems]
    if args.plot:
        from .plotting import plot_frf
        plot_frf(responses, args.output, args.input, args.plot)
    if args.json:
        print(json.dumps({"frequency_hz": freqs.tolist(), "input": args.input,
                          "output": args.output,
                          "responses": [{**r.to_dict(args.output, args.input), "file": f}
                                        for f, r in zip(args.file, responses)]}))
        return 0
    unit = responses[0].unit(args.output, args.input)
    print(f"{args.output} per unit {args.input} ({unit}): magnitude (dB)")
    print(f"  {'f (Hz)':>10}" + "".join(f"{r.name:>14}" for r in responses))
    for i in np.linspace(0, len(freqs) - 1, min(len(freqs), 13)).astype(int):
        print(f"  {freqs[i]:10.4g}" + "".join(
            f"{r.magnitude_db(args.output, args.input)[i]:14.2f}" for r in responses))
    if args.plot:
        print(f"wrote {args.plot}")
    return 0


STEP_OUTPUTS = ("pitch", "pitch_acc", "heave", "heave_acc")
STEP_AMPLITUDES = {"pitch_moment": 1000.0, "roll_moment": 1000.0}


def cmd_step(args) -> int:
    from .response import step_response

    _check_outputs(args)
    import math
    if not (math.isfinite(args.duration) and math.isfinite(args.dt)
            and 0 < args.dt < args.duration):
        raise HydronetError("--duration and --dt: need finite 0 < dt < duration")
    if args.duration / args.dt > 1_000_000:
        raise HydronetError(f"--duration {args.duration} with --dt {args.dt} is over a million "
                            "steps; use a larger --dt")
    if args.amplitude is not None and not math.isfinite(args.amplitude):
        raise HydronetError("--amplitude must be a finite number")
    systems = _systems(args)
    inputs = systems[0].inputs
    if args.input is None:
        args.input = "pitch_moment" if "pitch_moment" in inputs else "front_bump"
    if args.input not in inputs:
        raise HydronetError(f"unknown input {args.input!r}; use one of {', '.join(inputs)}")
    bad = [o for o in args.output or [] if o not in systems[0].outputs]
    if bad:
        raise HydronetError(f"unknown output {bad[0]!r}; use one of "
                            f"{', '.join(systems[0].outputs)}")
    outputs = args.output or [o for o in STEP_OUTPUTS if o in systems[0].outputs] or \
        [o for o in systems[0].outputs if o.startswith("deflection")]
    amplitude = args.amplitude if args.amplitude is not None else \
        STEP_AMPLITUDES.get(args.input, 0.01)
    results = [step_response(s, args.input, amplitude, args.duration, args.dt, outputs)
               for s in systems]
    if args.plot:
        from .plotting import plot_steps
        plot_steps(results, outputs, args.plot)
    if args.json:
        print(json.dumps([{**r.to_dict(), "file": f} for f, r in zip(args.file, results)]))
        return 0
    print(f"step of {amplitude:g} {results[0].input_unit} in {args.input}: peak and final")
    for r in results:
        cells = [f"{o} peak {r.output(o)[abs(r.output(o)).argmax()]:.4g} final "
                 f"{r.output(o)[-1]:.4g} {r.output_units[o]}" for o in outputs]
        print(f"  {r.name}: " + "; ".join(cells))
    if args.plot:
        print(f"wrote {args.plot}")
    return 0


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


def _check_outputs(args) -> None:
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


def cmd_curves(args) -> int:
    from .curves import static_curves

    _check_outputs(args)
    results = [static_curves(_load(args, f), modes=args.mode, points=args.points)
               for f in args.file]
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


def _manoeuvre(text: str):
    from . import simulate as sim
    named = {"straight": sim.straight, "fishhook": sim.fishhook, "braking": sim.braking,
             "step-steer": sim.step_steer, "constant-radius": sim.constant_radius}
    if text in named:
        return named[text]()
    if text.endswith(".csv"):
        return sim.manoeuvre_csv(text)
    raise HydronetError(f"unknown manoeuvre {text!r}; use {', '.join(named)} or a .csv file")


def _road(text: str, duration: float, speed: float):
    from . import roads
    from . import simulate as sim
    kind, _, arg = text.partition(":")
    try:
        if kind == "flat":
            return sim.flat()
        if kind == "iso8608":
            cls, _, seed = (arg or "C").partition(",")
            length = speed * duration + 50.0
            return sim.profile(roads.iso8608(cls, length=length, dx=0.05,
                                             seed=int(seed or 0), waves=1000))
        if kind == "bump":  # single-side bump of thesis 5.3.2, or bump:H,L,side
            parts = (arg.split(",") + [""] * 3)[:3] if arg else ["", "", ""]
            h, length = float(parts[0] or 0.08), float(parts[1] or 0.5)
            return sim.profile(roads.bump(h, length, start=5.0, side=parts[2] or "left",
                                          total=speed * duration + 50.0))
        if kind == "warp-sine":
            f, _, a = (arg or "0.2Hz,0.05m").partition(",")
            return sim.warp_sine(float(f.lower().rstrip("hz")), float((a or "0.05").rstrip("m")))
        if kind == "four-post":
            return sim.four_post(arg or "7.1")
        if text.endswith(".csv"):
            return sim.road_csv(text)
    except ValueError as exc:
        raise HydronetError(f"--road {text}: {exc}") from None
    raise HydronetError(f"unknown road {text!r}; use flat, iso8608:C[,seed], bump[:h,l,side], "
                        "warp-sine:0.2Hz,0.05m, four-post:7.1..7.4 or a .csv file")


def cmd_simulate(args) -> int:
    import math
    import time

    from .simulate import simulate

    _check_outputs(args)
    if not (math.isfinite(args.speed) and args.speed > 0 and math.isfinite(args.duration)
            and args.duration > 0 and 0 < args.dt < args.duration):
        raise HydronetError("--speed, --duration and --dt: need positive finite values, "
                            "dt < duration")
    speed = args.speed / 3.6
    manoeuvre = _manoeuvre(args.manoeuvre)
    road = _road(args.road, args.duration, speed)
    results = []
    for f in args.file:
        model = _load(args, f)
        bar = _Progress(f, args.duration) if sys.stderr.isatty() else None
        start = time.perf_counter()
        res = simulate(model, manoeuvre, road, speed, args.duration, args.dt, mu=args.mu,
                       progress=bar.update if bar else None, engine=args.engine)
        if bar:
            bar.done(time.perf_counter() - start)
        results.append((f, res))
    if args.csv:
        from .curves import write_rows
        write_rows([row for _, r in results for row in r.rows()], args.csv)
    if args.plot:
        from .plotting import plot_simulations
        plot_simulations([r for _, r in results], args.plot)
    if args.json:
        print(json.dumps([{"file": f, "metrics": r.metrics, "status": r.status}
                          for f, r in results], indent=2))
    else:
        for f, r in results:
            m = r.metrics
            print(f"{r.name} ({f}): {r.status}; max roll {m['max_roll_deg']:.3f} deg, max pitch "
                  f"{m['max_pitch_deg']:.3f} deg, RMS vertical {m['rms_vertical_accel']:.4g} "
                  f"m/s^2 (Wk {m['weighted_rms_vertical_accel']:.4g}), max RCF "
                  f"{m['max_rcf']:.3f}, min tyre load {m['min_tyre_load']:.0f} N, load "
                  f"variation {m['max_tyre_load_variation']:.0f} N, lift-off "
                  f"{'yes' if m['lift_off'] else 'no'}")
    return 0 if all(r.status == "ok" for _, r in results) else 1


class _Progress:
    """A one-line progress bar on stderr (only on a terminal)."""

    def __init__(self, name: str, duration: float):
        self.name, self.duration = name, duration

    def update(self, t: float) -> None:
        done = int(30 * t / self.duration)
        print(f"\r{self.name}: [{'#' * done}{'.' * (30 - done)}] {t:6.2f}/{self.duration:g} s",
              end="", file=sys.stderr, flush=True)

    def done(self, wall: float) -> None:
        print(f"  ({self.duration / wall:.1f}x real time)", file=sys.stderr)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hydronet", description="Hydraulically interconnected suspensions: mode "
        "stiffness, D-matrices and mode-decoupling certificates from circuit files.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def common(p, json_flag=True, many=False):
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

    def dynamic(p):
        common(p, many=True)
        p.add_argument("--body", choices=("7dof", "fixed-body"), default="7dof",
                       help="body model (default 7dof)")
        p.add_argument("--hydraulics", choices=("auto", "states"), default="auto",
                       help="auto: nets with no valve or pipe become added stiffness; states: a "
                       "pressure state for every compliant net (default auto)")

    p = sub.add_parser("stiffness", help="the four mode stiffnesses")
    common(p)
    p.add_argument("--symbolic", action="store_true", help="print the sympy expressions")
    p.set_defaults(func=cmd_stiffness)

    p = sub.add_parser("check", help="D-matrices, volume response, decoupling certificate, "
                       "[expect] claims (exit 1 when a claim fails)")
    common(p)
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("modal", help="modes of the coupled vehicle: frequency, damping, "
                       "shape, name")
    dynamic(p)
    p.set_defaults(func=cmd_modal)

    p = sub.add_parser("frf", help="frequency response of one output to one input")
    dynamic(p)
    p.add_argument("--input", default="warp", help="input (default warp): road_FL.., bounce, "
                   "roll, pitch, warp, front_bump, rear_bump, pitch_moment, roll_moment")
    p.add_argument("--output", default="tyre_load_FL", help="output (default tyre_load_FL): "
                   "heave, roll, pitch, *_acc, deflection_XX, tyre_load_XX")
    p.add_argument("--fmin", type=float, default=0.1, help="lowest frequency (Hz)")
    p.add_argument("--fmax", type=float, default=100.0, help="highest frequency (Hz)")
    p.add_argument("--points", type=int, default=500, help="frequencies, log-spaced")
    p.add_argument("--plot", help="write a Bode plot to this file")
    p.set_defaults(func=cmd_frf)

    p = sub.add_parser("step", help="step response of the linear model")
    dynamic(p)
    p.add_argument("--input", help="pitch_moment (braking; the default where the body model "
                   "has it), front_bump (the default otherwise), or any input of frf")
    p.add_argument("--output", action="append", help="outputs (default pitch, pitch_acc, "
                   "heave, heave_acc)")
    p.add_argument("--amplitude", type=float, help="step size (default 1000 N m for moments, "
                   "0.01 m for road inputs)")
    p.add_argument("--duration", type=float, default=3.0, help="simulated time (s)")
    p.add_argument("--dt", type=float, default=1e-3, help="output time step (s)")
    p.add_argument("--plot", help="write a plot to this file")
    p.set_defaults(func=cmd_step)

    p = sub.add_parser("simulate", help="nonlinear 14-DOF time domain: manoeuvres and roads")
    common(p, many=True)
    p.add_argument("--manoeuvre", default="straight",
                   help="straight (default), fishhook, braking, step-steer, constant-radius, or "
                   "a .csv file (time, steer, torque_FL..RR)")
    p.add_argument("--road", default="flat", help="flat (default), iso8608:C[,seed], "
                   "bump[:h,l,side], warp-sine:0.2Hz,0.05m, four-post:7.1..7.4, or a .csv file")
    p.add_argument("--speed", type=float, default=60.0, help="entry speed (km/h, default 60)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time (s)")
    p.add_argument("--dt", type=float, default=0.005, help="output interval (s)")
    p.add_argument("--mu", type=float, default=1.0, help="road friction coefficient")
    p.add_argument("--engine", choices=("auto", "numba", "python", "reference"),
                   default="auto", help="right-hand side: generated and compiled with numba "
                   "(the fast extra; auto takes it when installed), generated plain Python, "
                   "or the numpy reference")
    p.add_argument("--csv", help="write the time histories to this CSV file")
    p.add_argument("--plot", help="write a plot of the runs to this file")
    p.set_defaults(func=cmd_simulate)

    from . import cli_design, cli_pictures
    cli_design.add_commands(sub)
    cli_pictures.add_commands(sub)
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
        where = getattr(args, "file", None)
        where = where if isinstance(where, str) else " ".join(where or [])
        print(f"error: {where + ': ' if where else ''}{exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
