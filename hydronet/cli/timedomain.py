"""Commands of the time-domain stage: ``simulate``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json

from hydronet.cli.common import add_common, check_outputs, command, load_model, unknown
from hydronet.errors import HydronetError
from hydronet.progress import Bar


def _manoeuvre(text: str):
    from hydronet.timedomain import simulate as sim
    named = {"straight": sim.straight, "fishhook": sim.fishhook, "braking": sim.braking,
             "step-steer": sim.step_steer, "constant-radius": sim.constant_radius}
    if text in named:
        return named[text]()
    if text.endswith(".csv"):
        return sim.manoeuvre_csv(text)
    raise unknown("--manoeuvre", text, list(named) + ["FILE.csv"])


def _road(text: str, duration: float, speed: float):
    from hydronet.ride import roads
    from hydronet.timedomain import simulate as sim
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
    raise unknown("--road", kind, ["flat", "iso8608:C[,seed]", "bump[:h,l,side]",
                                   "warp-sine:0.2Hz,0.05m", "four-post:7.1..7.4", "FILE.csv"])


def cmd_simulate(args) -> int:
    import math

    from hydronet.timedomain.simulate import simulate

    check_outputs(args)
    if not (math.isfinite(args.speed) and args.speed > 0 and math.isfinite(args.duration)
            and args.duration > 0 and 0 < args.dt < args.duration):
        raise HydronetError("--speed, --duration and --dt: need positive finite values, "
                            "dt < duration")
    speed = args.speed / 3.6
    manoeuvre = _manoeuvre(args.manoeuvre)
    road = _road(args.road, args.duration, speed)
    results = []
    for f in args.file:
        model = load_model(args, f)
        bar = Bar(f, args.duration, "s")
        res = simulate(model, manoeuvre, road, speed, args.duration, args.dt, mu=args.mu,
                       progress=bar.update if bar.active else None, engine=args.engine)
        bar.done(f"({res.time[-1] / max(bar.elapsed, 1e-9):.1f}x real time)")
        results.append((f, res))
    if args.csv:
        from hydronet.files import write_rows
        write_rows([row for _, r in results for row in r.rows()], args.csv)
    if args.plot:
        from hydronet.pictures.plots import plot_simulations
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


def add_commands(sub) -> None:
    """Add this group's commands to the ``hydronet`` subparsers."""
    p = command(sub, "simulate", "nonlinear 14-DOF time domain: manoeuvres and roads "
                "(exit 1 when a run hits a fault)")
    add_common(p, many=True, outputs=("json", "csv", "plot"))
    p.add_argument("--manoeuvre", default="straight",
                   help="straight, fishhook, braking, step-steer, constant-radius, or "
                   "a .csv file (time s, steer rad, torque_FL..RR N m)")
    p.add_argument("--road", default="flat", help="flat, iso8608:C[,seed], "
                   "bump[:h,l,side] (m, m, left|right|both), warp-sine:0.2Hz,0.05m, "
                   "four-post:7.1..7.4, or a .csv file")
    p.add_argument("--speed", type=float, default=60.0, help="entry speed (km/h)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time (s)")
    p.add_argument("--dt", type=float, default=0.005, help="output interval (s)")
    p.add_argument("--mu", type=float, default=1.0, help="road friction coefficient (dimensionless)")
    p.add_argument("--engine", choices=("auto", "numba", "python", "reference"),
                   default="auto", help="right-hand side: generated and compiled with numba "
                   "(the fast extra; auto takes it when installed), generated plain Python, "
                   "or the numpy reference")
    p.set_defaults(func=cmd_simulate)
