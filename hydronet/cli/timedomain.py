"""Commands of the time-domain stage: ``simulate``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json
import math
import sys

from hydronet.cli.common import (
    add_common,
    bounded,
    check_outputs,
    command,
    load_model,
    unknown,
)
from hydronet.errors import HydronetError
from hydronet.progress import Bar

MANOEUVRES = ("straight", "fishhook", "sine-with-dwell", "braking", "step-steer",
              "constant-radius")
ROAD_FORMS = ("flat", "iso8608:CLASS[,SEED][,TRACKS]", "bump[:HEIGHT,LENGTH,SIDE]",
              "warp-sine[:FREQUENCYHz,AMPLITUDEm]", "four-post:7.1|7.2|7.3|7.4", "FILE.csv")


def _manoeuvre(text: str):
    from hydronet.timedomain import simulate as sim
    named = {"straight": sim.straight, "fishhook": sim.fishhook, "braking": sim.braking,
             "step-steer": sim.step_steer, "constant-radius": sim.constant_radius,
             "sine-with-dwell": sim.sine_with_dwell}
    if text in named:
        return named[text]()
    if text.lower().endswith(".csv"):
        try:
            return sim.manoeuvre_csv(text)
        except (OSError, ValueError) as exc:
            raise HydronetError(f"--manoeuvre {text}: {_reason(exc)}") from None
    raise unknown("--manoeuvre", text, list(MANOEUVRES) + ["FILE.csv"])


def _tyre(spec: str):
    """The ``--tyre`` override: a built-in set's name or a ``.tir`` file (shipped ones by name,
    such as ``bakker-1987-mf61.tir``)."""
    from pathlib import Path

    from hydronet.circuit.vehicle import TYRE_SETS
    from hydronet.timedomain.tyres import tyre_model
    if spec in TYRE_SETS:
        return tyre_model(spec)
    if not spec.lower().endswith(".tir"):
        raise unknown("--tyre", spec, list(TYRE_SETS) + ["FILE.tir"])
    path = Path(spec)
    if not path.exists():
        from importlib import resources
        shipped = Path(str(resources.files("hydronet.circuit") / "vehicles")) / path.name
        if shipped.exists() and path.name == spec:  # a shipped file, by its bare name
            path = shipped
        else:
            raise HydronetError(f"--tyre {spec}: no such file; check the path")
    return tyre_model(str(path))


def _reason(exc: Exception) -> str:
    if isinstance(exc, FileNotFoundError):
        return "no such file; check the path"
    if isinstance(exc, OSError):
        return f"cannot read it ({exc.strerror or exc})"
    return str(exc)


def _number(text: str, what: str, form: str, lo: float, hi: float, unit: str,
            suffix: str = "") -> float:
    """A number of a road spec, finite and in ``(lo, hi]``, or a clear error."""
    raw = text.strip()
    if suffix and raw.lower().endswith(suffix.lower()):
        raw = raw[:-len(suffix)]
    try:
        value = float(raw)
    except ValueError:
        raise HydronetError(f"{what} {text!r} is not a number; use {form}") from None
    if not (math.isfinite(value) and lo < value <= hi):
        raise HydronetError(f"{what} {text!r}: give a finite value in ({lo:g}, {hi:g}] {unit}; "
                            f"use {form}")
    return value


def _road(text: str, duration: float, speed: float, track: float = 1.5):
    try:
        return _parse_road(text, duration, speed, track)
    except ValueError as exc:  # a road the library refuses (too long a run for its sampling)
        raise HydronetError(f"--road {text}: {exc}; shorten --duration or lower --speed") \
            from None


def _parse_road(text: str, duration: float, speed: float, track: float = 1.5):
    from hydronet.ride import roads
    from hydronet.timedomain import simulate as sim
    kind, _, arg = text.partition(":")
    parts = [p.strip() for p in arg.split(",")] if arg else []
    if kind == "flat":
        if arg:
            raise HydronetError(f"--road {text}: flat takes no argument; give --road flat")
        return sim.flat()
    if kind == "iso8608":
        form = ("iso8608:CLASS[,SEED][,TRACKS], CLASS A to H, SEED a whole number, TRACKS "
                "coherent (default), identical or independent, e.g. iso8608:C,3")
        tracks = "coherent"
        if parts and parts[-1].lower() in ("coherent", "identical", "independent"):
            tracks = parts.pop().lower()
        if len(parts) > 2 or (parts and parts[0].upper() not in roads.CLASSES):
            raise HydronetError(f"--road {text}: use {form}")
        seed = parts[1] if len(parts) == 2 else "0"
        if not seed.isdigit():
            raise HydronetError(f"--road {text}: the seed {seed!r} is not a whole number; "
                                f"use {form}")
        return sim.profile(roads.iso8608_run((parts or ["C"])[0].upper(), duration, speed,
                                             seed=int(seed), tracks=tracks,
                                             track_width=track))
    if kind == "bump":  # single-side bump of thesis 5.3.2, or bump:H,L,side
        form = "bump:HEIGHT,LENGTH,SIDE (m, m, left|right|both), e.g. bump:0.08,0.5,left"
        if len(parts) > 3:
            raise HydronetError(f"--road {text}: use {form}")
        parts += [""] * (3 - len(parts))
        height = _number(parts[0], f"--road {text}: height", form, 0.0, 0.5, "m") \
            if parts[0] else 0.08
        length = _number(parts[1], f"--road {text}: length", form, 0.0, 100.0, "m") \
            if parts[1] else 0.5
        if length < roads.MIN_BUMP:
            raise HydronetError(f"--road {text}: a bump shorter than {roads.MIN_BUMP:g} m is "
                                "lost between the road's samples; give a longer one")
        side = parts[2] or "left"
        if side not in roads.SIDES:
            raise unknown(f"--road {text}: side", side, roads.SIDES)
        return sim.profile(roads.bump(height, length, start=5.0, side=side,
                                      total=speed * duration + 50.0))
    if kind == "warp-sine":
        form = "warp-sine:FREQUENCYHz,AMPLITUDEm, e.g. warp-sine:0.2Hz,0.05m"
        if len(parts) > 2:
            raise HydronetError(f"--road {text}: use {form}")
        parts += [""] * (2 - len(parts))
        f = _number(parts[0], f"--road {text}: frequency", form, 0.0, 50.0, "Hz", "Hz") \
            if parts[0] else 0.2
        a = _number(parts[1], f"--road {text}: amplitude", form, 0.0, 0.3, "m", "m") \
            if parts[1] else 0.05
        return sim.warp_sine(f, a)
    if kind == "four-post":
        if arg not in ("7.1", "7.2", "7.3", "7.4"):
            raise unknown(f"--road {text}: equation", arg, ["7.1", "7.2", "7.3", "7.4"])
        return sim.four_post(arg)
    if text.lower().endswith(".csv"):
        try:
            return sim.road_csv(text)
        except (OSError, ValueError) as exc:
            raise HydronetError(f"--road {text}: {_reason(exc)}") from None
    raise unknown("--road", kind if kind in ("flat",) or not arg else text,
                  ["flat", "iso8608", "bump", "warp-sine", "four-post", "FILE.csv"])


MAX_SAMPLES = 2_000_000
"""The most output samples one run may have (duration / dt)."""


ENGINE_CHOICES = ("auto", "numba", "generated", "python", "reference")


def engine_note(engine: str) -> None:
    """Say once on stderr, when ``auto`` runs plain Python, how to get the compiled engine.

    Parameters
    ----------
    engine : str
        The ``--engine`` given.
    """
    from hydronet.timedomain.compiled import compiled_ready, numba_available
    if engine != "auto" or _NOTED or compiled_ready():
        return
    _NOTED.append(True)
    if not numba_available():
        print("hydronet: running in plain Python; for the compiled engine install the fast "
              "extra (pip install 'hydronet[fast]') and run hydronet compile once",
              file=sys.stderr)
    else:
        print("hydronet: running in plain Python; the compiled engine is not built on this "
              "machine yet: run hydronet compile once (about a minute, for every topology), "
              "or pass --engine numba to build it at this run", file=sys.stderr)


_NOTED: list[bool] = []


def cmd_compile(args) -> int:
    from hydronet.timedomain.compiled import compiled_ready, kernel_folder, numba_available
    if not numba_available():
        raise HydronetError("the compiled engine needs numba, the optional fast extra: pip "
                            "install 'hydronet[fast]'")
    if compiled_ready() and not args.force:
        print(f"compiled engine: already built (cache in {kernel_folder()}); every topology "
              "runs compiled; --force builds it again")
        return 0
    from hydronet.timedomain.build import STEPS, build

    def show(step: int, name: str) -> None:
        print(f"  step {step}/{len(STEPS)}: compiling the {name}", file=sys.stderr, flush=True)
    if args.force:
        _clear_compiled()
    seconds = build(_any_vehicle(), progress=show)
    print(f"compiled engine: built in {seconds:.0f} s (cache in {kernel_folder()}); every "
          "topology now runs compiled (hydronet simulate ... --engine auto or numba)")
    return 0


def _any_vehicle():
    """A vehicle to build the compiled engine with: the first topology synthesis finds for
    four double-acting cylinders, on the vehicle its circuit file names (numba compiles for
    the types, so any one will do)."""
    from hydronet.circuit.loader import parse_circuit
    from hydronet.design.circuit_files import circuit_text
    from hydronet.design.synthesis import Spec, synthesize
    from hydronet.design.topology import ChamberSpace, CylinderSet
    from hydronet.statics.model import SuspensionModel
    from hydronet.timedomain.vehicle14 import FourteenDOF
    space = ChamberSpace([CylinderSet.parse("double:FL,FR,RL,RR")])
    match = synthesize(space, 2, Spec.parse(""), limit=1).found[0]
    circuit = parse_circuit(circuit_text(space, match, "build"), "build.toml")
    return FourteenDOF(SuspensionModel(circuit))


def _clear_compiled() -> None:
    """Drop the data kernel's compiled cache (its source stays), so a build compiles anew."""
    from hydronet.timedomain.compiled import _data_name, kernel_folder
    name = _data_name()
    for stale in [*(kernel_folder() / "__pycache__").glob(f"{name}*"),
                  kernel_folder() / f"{name}.ready"]:
        stale.unlink(missing_ok=True)


def cmd_simulate(args) -> int:
    from hydronet.timedomain.simulate import simulate

    check_outputs(args)
    if not (math.isfinite(args.speed) and 0.0 <= args.speed <= 400.0):
        raise HydronetError(f"--speed {args.speed}: give a finite value in [0, 400] km/h (0: a "
                            "standstill rig run)")
    bounded("--duration", args.duration, 0.0, 3600.0, "s")
    bounded("--dt", args.dt, 0.0, args.duration, "s (at most the duration)")
    if args.duration / args.dt > MAX_SAMPLES:
        raise HydronetError(f"--duration {args.duration:g} s with --dt {args.dt:g} s is "
                            f"{args.duration / args.dt:,.0f} samples; at most {MAX_SAMPLES:,}: "
                            "use a larger --dt")
    bounded("--mu", args.mu, 0.0, 2.0, "(dimensionless road friction)")
    speed = args.speed / 3.6
    manoeuvre = _manoeuvre(args.manoeuvre)
    models = [load_model(args, f) for f in args.file]
    if args.tyre is not None and not args.tyre.strip():
        raise HydronetError("--tyre '': give a tyre name (bakker-1987, thesis-print) or a .tir "
                            "file")
    tyre = _tyre(args.tyre) if args.tyre else None
    v = models[0].circuit.vehicle
    road = _road(args.road, args.duration, speed, (v.track_front + v.track_rear) / 2)
    if speed == 0 and road.travelled:
        raise HydronetError(f"--speed 0 with --road {args.road}: a road profile is driven over, "
                            "so it needs a speed; at standstill give a rig input (warp-sine or "
                            "four-post:7.x)")
    from hydronet.timedomain.inputs import _no_steer
    from hydronet.timedomain.simulate import MIN_STEER_SPEED
    if speed < MIN_STEER_SPEED and (manoeuvre.steer is not _no_steer
                                    or manoeuvre.for_vehicle is not None):
        raise HydronetError(f"--speed {args.speed:g} with --manoeuvre {args.manoeuvre}: a "
                            "steering manoeuvre needs the car moving; give --speed of at least "
                            f"{3.6 * MIN_STEER_SPEED:g} km/h")
    results = []
    engine_note(args.engine)
    for f, model in zip(args.file, models):
        bar = Bar(f, args.duration, "s")
        res = simulate(model, manoeuvre, road, speed, args.duration, args.dt, mu=args.mu,
                       progress=bar.update if bar.active else None, engine=args.engine,
                       tyre=tyre)
        bar.done(f"({res.time[-1] / max(bar.elapsed, 1e-9):.1f}x real time)")
        results.append((f, res))
    if args.csv:
        from hydronet.files import write_rows
        write_rows([row for _, r in results for row in r.rows()], args.csv)
    if args.plot:
        from hydronet.pictures.plots import plot_simulations
        plot_simulations([r for _, r in results], args.plot)
    if args.json:
        from hydronet.cli.sizing import _finite
        print(json.dumps(_finite([{"file": f, "manoeuvre": r.manoeuvre, "metrics": r.metrics,
                           "status": r.status, "outcome": r.outcome,
                           "events": [{"kind": k, "time_s": te} for k, te in r.events]}
                          for f, r in results]), indent=2))
    else:
        for f, r in results:
            m = r.metrics
            print(f"{r.name} ({f}), {r.manoeuvre}: status {r.status}; outcome {r.outcome}; "
                  f"max roll {m['max_roll_deg']:.3f} deg, max yaw rate "
                  f"{m['max_yaw_rate_deg_s']:.1f} deg/s, max sideslip "
                  f"{m['max_sideslip_deg']:.1f} deg, max pitch "
                  f"{m['max_pitch_deg']:.3f} deg, RMS vertical {m['rms_vertical_accel']:.4g} "
                  f"m/s^2 (ISO 2631-1 Wk-weighted {m['weighted_rms_vertical_accel']:.4g}), "
                  f"max LTR "
                  f"{m['max_ltr']:.3f} (lateral load-transfer ratio |F_L - F_R| / (F_L + F_R):"
                  f" 1 = one side off the ground), max RCF {m['max_rcf']:.3f} (thesis eq 5.14:"
                  f" 1 = rigid-body static rollover threshold, not lift-off), min tyre load "
                  f"{m['min_tyre_load']:.0f} N, load "
                  f"variation {m['max_tyre_load_variation']:.0f} N, lift-off "
                  f"{'yes' if m['lift_off'] else 'no'}")
            standard = abs(3.6 * r.speed - 80.0) <= 2.0  # FMVSS 126 tests at 80 +- 2 km/h
            if "yaw_rate_ratio_1s" in m and not standard:
                print(f"  sine with dwell at {3.6 * r.speed:.0f} km/h: yaw-rate ratio "
                      f"{100 * m['yaw_rate_ratio_1s']:.1f} % at 1.0 s, "
                      f"{100 * m['yaw_rate_ratio_1_75s']:.1f} % at 1.75 s after the steer ends; "
                      "FMVSS 126's limits apply at 80 km/h")
            if "yaw_rate_ratio_1s" in m and standard:
                from hydronet.timedomain.simulate import SINE_DWELL_LIMITS as lim
                ok = (m["yaw_rate_ratio_1s"] <= lim["yaw_rate_ratio_1s"]
                      and m["yaw_rate_ratio_1_75s"] <= lim["yaw_rate_ratio_1_75s"])
                print(f"  FMVSS 126 lateral stability: yaw-rate ratio {100 * m['yaw_rate_ratio_1s']:.1f} "
                      f"% at 1.0 s after the steer ends (limit 35 %), "
                      f"{100 * m['yaw_rate_ratio_1_75s']:.1f} % at 1.75 s (limit 20 %): "
                      + ("within" if ok else "OUTSIDE") + " the limits")
            if "lateral_displacement_m" in m and "yaw_rate_ratio_1s" in m and standard:
                ok = m["lateral_displacement_m"] >= 1.83
                print(f"  FMVSS 126 responsiveness: lateral displacement {m['lateral_displacement_m']:.2f} m "
                      "1.07 s after the steer begins (S7.11: the double integral of the CG's "
                      "lateral acceleration from the beginning of steer; at least 1.83 m for "
                      "vehicles up to 3,500 kg): "
                      + ("within" if ok else "OUTSIDE") + " the limit")
            if "steady_lateral_acc_g" in m:
                print(f"  steady state on the circle (closed-loop driver, last second): "
                      f"lateral acceleration {m['steady_lateral_acc_g']:.3f} g, road-wheel steer "
                      f"{m['steady_road_wheel_steer_deg']:.3f} deg, radius driven "
                      f"{m['steady_radius_m']:.2f} m, speed {m['steady_speed_kmh']:.1f} km/h "
                      "(ISO 4138's understeer gradient: hydronet understeer)")
    return 0 if all(r.status == "ok" for _, r in results) else 1


def cmd_understeer(args) -> int:
    from hydronet.timedomain.iso4138 import understeer

    check_outputs(args)
    bounded("--radius", args.radius, 5.0, 10000.0, "m")
    if not (math.isfinite(args.speed) and 20.0 <= args.speed <= 250.0):
        raise HydronetError(f"--speed {args.speed}: give a finite value in [20, 250] km/h")
    if not (math.isfinite(args.fit_max) and 0.05 <= args.fit_max <= 1.5):
        raise HydronetError(f"--fit-max {args.fit_max}: give a finite value in [0.05, 1.5] g")
    bounded("--mu", args.mu, 0.0, 2.0, "(dimensionless road friction)")
    if args.method == "constant-radius" and args.fit_max < 0.1:
        raise HydronetError(f"--fit-max {args.fit_max:g}: the constant-radius method steps by "
                            "0.05 g, so a fit needs at least two steps; give at least 0.1 g")
    tyre = _tyre(args.tyre) if args.tyre else None
    results = []
    engine_note(args.engine)
    for f in args.file:
        model = load_model(args, f)
        try:
            results.append((f, understeer(model, args.method, radius=args.radius,
                                          speed=args.speed / 3.6, fit_max_g=args.fit_max,
                                          engine=args.engine, tyre=tyre, mu=args.mu)))
        except ValueError as exc:   # settings the method refuses for this vehicle
            raise HydronetError(str(exc)) from None
    if args.csv:
        from hydronet.files import write_rows
        write_rows([row for _, r in results for row in r.rows()], args.csv)
    if args.json:
        from hydronet.cli.sizing import _finite
        print(json.dumps(_finite([{"file": f, **r.to_dict()} for f, r in results]), indent=2))
        return 0 if all(r.status == "ok" for _, r in results) else 1
    for f, r in results:
        where = (f"{args.radius:g} m circle, speed in steps" if args.method == "constant-radius"
                 else f"{args.speed:g} km/h, steer in steps of about 0.05 g")
        print(f"{r.name} ({f}): ISO 4138 {r.method} method ({where}); status {r.status}; "
              f"outcome {r.outcome}")
        print(f"  understeer gradient {r.gradient_deg_g:.3f} deg/g (road-wheel steer beyond "
              f"the kinematic angle L u/r per lateral acceleration, fitted over "
              f"{r.fit_range_g[0]:.2f}-{r.fit_range_g[1]:.2f} g, {r.points} points, RMS "
              f"residual {r.residual_deg:.4f} deg)")
        if r.steering_wheel_gradient_deg_g is not None:
            print(f"  steering-wheel angle gradient {r.steering_wheel_gradient_deg_g:.2f} deg/g "
                  "(steering ratio times d delta / d a_y)")
        limit = (f"{r.limit_lateral_g:.3f} g" if math.isfinite(r.limit_lateral_g) else
                 "not reached")
        how = ("the highest step held within 2 % of the circle and of its speed"
               if args.method == "constant-radius" else
               "the highest steer step held within 2 % of its speed")
        print(f"  limit lateral acceleration {limit} ({how}); linear bicycle model "
              f"{r.bicycle_deg_g:.3f} deg/g (whole-vehicle CG, cornering stiffness at the "
              "static loads: the small-a_y limit)")
        label = "step"
        for s in r.steps:
            print(f"  {label} {s['level_g']:.3f} g, {s['target_speed_kmh']:6.1f} km/h: held "
                  f"{s['min_speed_kmh']:.2f}-"
                  f"{s['max_speed_kmh']:.2f} km/h, {s['lateral_acceleration_g']:.3f} g, "
                  f"steer {s['road_wheel_steer_deg']:.3f} deg, radius "
                  f"{s['radius_driven_m']:.2f} m" + ("" if s["held"] else
                                                     " (not held: the limit)"))
    return 0 if all(r.status == "ok" for _, r in results) else 1


def add_commands(sub) -> None:
    """Add this group's commands to the ``hydronet`` subparsers."""
    p = command(sub, "simulate", "nonlinear 14-DOF time domain: manoeuvres and roads. Each "
                "run has a status (ok, or the fault that stopped it: an accumulator emptied, "
                "cavitation, a pressure out of range, the integrator failing; exit 1) and an "
                "outcome (completed, wheel lift-off, spun out: body sideslip over twice the "
                "tyre's peak slip angle, came to rest, rollover: roll past atan(T/2h); exit 0 "
                "whatever the outcome)")
    add_common(p, many=True, outputs=("json", "csv", "plot"), linearised=False)
    p.add_argument("--manoeuvre", default="straight",
                   help="straight, fishhook (NHTSA 1a, amplitude 6.5 times the handwheel "
                   "angle of 0.3 g at 50 mph), sine-with-dwell (FMVSS 126, with its yaw-rate "
                   "ratios and lateral displacement), braking, step-steer, constant-radius "
                   "(40 m circle, closed-loop driver holding the entry speed; the ISO 4138 "
                   "understeer gradient is 'hydronet understeer'), or a .csv "
                   "file (time s, steer rad, torque_FL..RR N m)")
    p.add_argument("--road", default="flat", help="flat, iso8608:C[,seed][,coherent|"
                   "identical|independent] (left and right tracks coherent by default: the "
                   "isotropic road of Dodds and Robson 1973), "
                   "bump[:h,l,side] (m, m, left|right|both), warp-sine:0.2Hz,0.05m, "
                   "four-post:7.1..7.4, or a .csv file")
    p.add_argument("--speed", type=float, default=60.0, help="entry speed (km/h)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time (s)")
    p.add_argument("--dt", type=float, default=0.005, help="output interval (s)")
    p.add_argument("--mu", type=float, default=1.0, help="road friction coefficient (dimensionless)")
    p.add_argument("--tyre", metavar="NAME|FILE.tir", help="tyre for every run instead of "
                   "the vehicle's: bakker-1987 (the default), thesis-print (the thesis's "
                   "evaluation of it), or an MF-Tyre 5.2/6.1 .tir file (bakker-1987-mf61.tir "
                   "ships)")
    p.add_argument("--engine", choices=ENGINE_CHOICES,
                   default="auto", help="numba: one compiled kernel for every topology with "
                   "the compiled integrator (the fast extra; built once per installation, at "
                   "its first use or by hydronet compile); generated: the topology's own "
                   "source compiled by numba (faster per run, compiled once per topology); "
                   "python: that source as plain Python under LSODA; reference: the numpy "
                   "reference under LSODA; auto: numba when it is built, else python")
    p.set_defaults(func=cmd_simulate)

    p = command(sub, "compile", "build the compiled time-domain engine once for every "
                "topology (numba, the fast extra; about a minute on two cores); afterwards "
                "every circuit runs compiled at once")
    p.add_argument("--force", action="store_true", help="build it again even if it is built")
    p.set_defaults(func=cmd_compile)

    p = command(sub, "understeer", "ISO 4138 steady-state circular driving on the 14-DOF "
                "vehicle: the understeer gradient (deg/g), the speeds held, the fit's range "
                "and residual, and the limit lateral acceleration")
    add_common(p, many=True, outputs=("json", "csv"), linearised=False)
    p.add_argument("--method", choices=("constant-radius", "constant-speed"),
                   default="constant-radius", help="constant-radius: a closed-loop driver "
                   "follows the circle while the speed rises in steps of 0.05 g; "
                   "constant-speed: the speed is held while the steer rises in steps")
    p.add_argument("--radius", type=float, default=100.0, help="circle radius (m)")
    p.add_argument("--speed", type=float, default=80.0,
                   help="speed of the constant-speed method (km/h)")
    p.add_argument("--fit-max", type=float, default=0.4,
                   help="upper end of the fitted lateral-acceleration range (g, in units of gravity)")
    p.add_argument("--mu", type=float, default=1.0, help="road friction coefficient (dimensionless)")
    p.add_argument("--tyre", metavar="NAME|FILE.tir", help="tyre instead of the vehicle's")
    p.add_argument("--engine", choices=ENGINE_CHOICES, default="auto", help="as for simulate")
    p.set_defaults(func=cmd_understeer)
