"""The picture verbs of the command line: ``draw``, ``plot stiffness|modes`` and ``report``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import os
from pathlib import Path

from hydronet.errors import HydronetError

FORMATS = (".png", ".svg", ".pdf")


def _out(path: str, formats=FORMATS) -> str:
    """Check an output path before any work: a known format in an existing folder."""
    if Path(path).suffix.lower() not in formats:
        raise HydronetError(f"--out {path}: write one of {', '.join(formats)}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise HydronetError(f"--out {path}: folder {folder} does not exist; create it first")
    return path


def _close(fig) -> None:
    from hydronet.pictures.plots import close
    close(fig)


def _models(args):
    from hydronet.cli.common import load_model
    return [load_model(args, f) for f in args.file]


def cmd_draw(args) -> int:
    from hydronet.cli.common import load_model
    from hydronet.pictures.schematic import draw_schematic
    out = _out(args.out)
    _close(draw_schematic(load_model(args, args.file).circuit, out))
    print(f"wrote {out}")
    return 0


def cmd_plot(args) -> int:
    out = _out(args.out)
    if args.what == "stiffness":
        from hydronet.pictures.plots import plot_mode_curves
        from hydronet.statics.curves import static_curves
        from hydronet.timedomain.damping import damping_curves
        models = _models(args)
        _close(plot_mode_curves([static_curves(m, points=args.points) for m in models],
                                [damping_curves(m, points=args.points) for m in models], out))
    else:
        from hydronet.linear.coupler import couple
        from hydronet.linear.modal import modal_analysis
        from hydronet.pictures.modes import plot_modes
        if len(args.file) != 1:
            raise HydronetError("plot modes takes one file (one panel per mode)")
        model = _models(args)[0]
        _close(plot_modes(modal_analysis(couple(model, args.body)), model.circuit.vehicle,
                          out))
    print(f"wrote {out}")
    return 0


def cmd_report(args) -> int:
    from hydronet.pictures.report import write_report
    out = _out(args.out, (".html",))
    write_report(_models(args), out, files=args.file, time_domain=not args.no_time_domain)
    print(f"wrote {out}")
    return 0


def add_commands(sub) -> None:
    def common(p, many=True):
        if many:
            p.add_argument("file", nargs="+", help="circuit TOMLs (or shipped circuit names)")
        else:
            p.add_argument("file", help="circuit TOML (or the name of a shipped circuit)")
        p.add_argument("--vehicle", help="vehicle preset or TOML")
        p.add_argument("--linearisation", default="polytropic", choices=("polytropic",
                                                                         "thesis"))
        p.add_argument("--set", action="append", help="override NAME.PARAM=VALUE")

    p = sub.add_parser("draw", help="the circuit's hydraulic schematic (plan view)")
    common(p, many=False)
    p.add_argument("--out", required=True, help="picture .png, .svg or .pdf")
    p.set_defaults(func=cmd_draw)

    p = sub.add_parser("plot", help="stiffness and damping curves, or mode shapes")
    p.add_argument("what", choices=("stiffness", "modes"))
    common(p)
    p.add_argument("--out", required=True, help="picture .png, .svg or .pdf")
    p.add_argument("--points", type=int, default=41, help="points per curve (stiffness)")
    p.add_argument("--body", default="7dof", choices=("7dof", "fixed-body"))
    p.set_defaults(func=cmd_plot)

    p = sub.add_parser("report", help="one self-contained HTML page comparing configurations")
    common(p)
    p.add_argument("--out", required=True, help="the .html page")
    p.add_argument("--no-time-domain", action="store_true",
                   help="leave out the nonlinear fishhook and braking runs")
    p.set_defaults(func=cmd_report)
