"""Commands of the linear stage: ``modal``, ``frf`` and ``step``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json

from hydronet.cli.common import (
    add_dynamic,
    bounded,
    check_outputs,
    command,
    linear_systems,
    unknown,
)
from hydronet.errors import HydronetError
from hydronet.files import write_rows


def cmd_modal(args) -> int:
    from hydronet.linear.modal import modal_analysis

    check_outputs(args)
    systems = linear_systems(args)
    results = [modal_analysis(s) for s in systems]
    if args.csv:
        write_rows([row for r in results for row in r.rows()], args.csv)
    if args.json:
        print(json.dumps([{"file": f, **r.to_dict()} for f, r in zip(args.file, results)],
                         indent=2))
        return 0
    print(results[0].table() if len(results) == 1 else _side_by_side(results))
    for s in systems:
        if s.pipe_models:
            modal = ("; distributed ones as their modal form (modes up to each pipe's "
                     "max_frequency, docs/physics.md)" if "distributed" in s.pipe_models else "")
            print(f"  pipes of {s.name}: {pipe_words(s.pipe_models)}{modal}")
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

    from hydronet.linear.response import frequency_response

    check_outputs(args)
    bounded("--fmax", args.fmax, 0.0, 1e5, "Hz")
    bounded("--fmin", args.fmin, 0.0, args.fmax, "Hz (below --fmax)")
    if args.fmin >= args.fmax:
        raise HydronetError("--fmin and --fmax: need fmin < fmax")
    freqs = np.logspace(np.log10(args.fmin), np.log10(args.fmax), args.points)
    systems = linear_systems(args)
    for name, known in (("input", systems[0].inputs), ("output", systems[0].outputs)):
        value = getattr(args, name)
        if value not in known:
            raise unknown(f"--{name}", value, known)
    responses = [frequency_response(s, freqs, [args.input], [args.output]) for s in systems]
    if args.csv:
        write_rows([row for r in responses for row in r.rows(args.output, args.input)],
                   args.csv)
    if args.plot:
        from hydronet.pictures.plots import plot_frf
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
    for s in systems:
        if s.pipe_models:
            exact = ("; distributed ones exact here (their four-pole matrix at every "
                     "frequency)" if "distributed" in s.pipe_models else "")
            print(f"  pipes of {s.name}: {pipe_words(s.pipe_models)}{exact}")
    if args.plot:
        print(f"wrote {args.plot}")
    return 0


def pipe_words(counts: dict[str, int]) -> str:
    """``"8 distributed, 2 lumped"``."""
    return ", ".join(f"{n} {model}" for model, n in sorted(counts.items()))


STEP_OUTPUTS = ("pitch", "pitch_acc", "heave", "heave_acc")


STEP_AMPLITUDES = {"pitch_moment": 1000.0, "roll_moment": 1000.0}


def cmd_step(args) -> int:
    from hydronet.linear.response import step_response

    check_outputs(args)
    import math
    bounded("--duration", args.duration, 0.0, 3600.0, "s")
    bounded("--dt", args.dt, 0.0, args.duration, "s (below the duration)")
    if args.duration / args.dt > 1_000_000:
        raise HydronetError(f"--duration {args.duration} with --dt {args.dt} is over a million "
                            "steps; use a larger --dt")
    if args.amplitude is not None and not math.isfinite(args.amplitude):
        raise HydronetError("--amplitude must be a finite number")
    systems = linear_systems(args)
    inputs = systems[0].inputs
    if args.input is None:
        args.input = "pitch_moment" if "pitch_moment" in inputs else "front_bump"
    if args.input not in inputs:
        raise unknown("--input", args.input, inputs)
    bad = [o for o in args.output or [] if o not in systems[0].outputs]
    if bad:
        raise unknown("--output", bad[0], systems[0].outputs)
    outputs = args.output or [o for o in STEP_OUTPUTS if o in systems[0].outputs] or \
        [o for o in systems[0].outputs if o.startswith("deflection")]
    amplitude = args.amplitude if args.amplitude is not None else \
        STEP_AMPLITUDES.get(args.input, 0.01)
    results = [step_response(s, args.input, amplitude, args.duration, args.dt, outputs)
               for s in systems]
    if args.csv:
        write_rows([row for r in results for row in r.rows()], args.csv)
    if args.plot:
        from hydronet.pictures.plots import plot_steps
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


def add_commands(sub) -> None:
    """Add this group's commands to the ``hydronet`` subparsers."""
    p = command(sub, "modal", "modes of the coupled vehicle: frequency, damping ratio, shape, "
                "the fluid's energy shares and name (one rule in every --hydraulics form)")
    add_dynamic(p)
    p.set_defaults(func=cmd_modal)

    p = command(sub, "frf", "frequency response of one output to one input")
    add_dynamic(p, outputs=("json", "csv", "plot"))
    p.add_argument("--input", default="warp", help="input: road_FL..road_RR (m), bounce, "
                   "roll, pitch, warp, front_bump, rear_bump (m of road), pitch_moment, "
                   "roll_moment (N m)")
    p.add_argument("--output", default="tyre_load_FL", help="output: heave (m), roll, pitch "
                   "(rad), their _acc, deflection_XX (m), tyre_load_XX (N)")
    p.add_argument("--fmin", type=float, default=0.1, help="lowest frequency (Hz)")
    p.add_argument("--fmax", type=float, default=100.0, help="highest frequency (Hz)")
    p.add_argument("--points", type=int, default=500, help="frequencies, log-spaced")
    p.set_defaults(func=cmd_frf)

    p = command(sub, "step", "step response of the linear model")
    add_dynamic(p, outputs=("json", "csv", "plot"))
    p.add_argument("--input", help="pitch_moment (braking, N m; taken where the body model "
                   "has it), front_bump (m; taken otherwise), or any input of frf")
    p.add_argument("--output", action="append", help="output (repeatable; default pitch, "
                   "pitch_acc, heave, heave_acc where the body model has them)")
    p.add_argument("--amplitude", type=float, help="step size (default 1000 N m for moments, "
                   "0.01 m for road inputs)")
    p.add_argument("--duration", type=float, default=3.0, help="simulated time (s)")
    p.add_argument("--dt", type=float, default=1e-3, help="output time step (s)")
    p.set_defaults(func=cmd_step)
