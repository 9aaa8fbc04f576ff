"""The picture verbs of the command line: ``draw``, ``plot stiffness|modes`` and ``report``.

Stage: cli; may import every stage.
"""
from __future__ import annotations

from hydronet.cli.common import add_common, check_outputs, command, load_model


def _models(args):
    return [load_model(args, f) for f in args.file]


def cmd_draw(args) -> int:
    from hydronet.circuit.library import resolve
    from hydronet.circuit.loader import load_circuit
    from hydronet.pictures.schematic import draw_schematic

    check_outputs(args)
    draw_schematic(load_circuit(resolve(args.file)), args.plot, values=args.values)
    print(f"wrote {args.plot}")
    return 0


def cmd_plot_stiffness(args) -> int:
    from hydronet.pictures.plots import plot_mode_curves
    from hydronet.statics.curves import static_curves
    from hydronet.timedomain.damping import damping_curves

    check_outputs(args)
    models = _models(args)
    plot_mode_curves([static_curves(m, points=args.points) for m in models],
                     [damping_curves(m, points=args.points) for m in models], args.plot)
    print(f"wrote {args.plot}")
    return 0


def cmd_plot_modes(args) -> int:
    from hydronet.linear.coupler import couple
    from hydronet.linear.modal import modal_analysis
    from hydronet.pictures.modes import plot_modes

    check_outputs(args)
    model = load_model(args)
    plot_modes(modal_analysis(couple(model, args.body, args.hydraulics)),
               model.circuit.vehicle, args.plot)
    print(f"wrote {args.plot}")
    return 0


def cmd_report(args) -> int:
    from hydronet.pictures.report import write_report

    check_outputs(args)
    calibration = None
    if args.calibration:
        from hydronet.calibration.statistics import read_result
        calibration = read_result(args.calibration)
    write_report(_models(args), args.html, files=args.file,
                 time_domain=not args.no_time_domain, calibration=calibration)
    print(f"wrote {args.html}")
    return 0


def _picture(p) -> None:
    p.add_argument("--plot", metavar="FILE", required=True,
                   help="the picture to write (.png, .svg or .pdf)")


def add_commands(sub) -> None:
    """Add ``draw``, ``plot`` and ``report`` to the ``hydronet`` subparsers."""
    p = command(sub, "draw", "the circuit's hydraulic schematic (plan view)")
    p.add_argument("file", help="circuit TOML (or the name of a shipped circuit)")
    _picture(p)
    p.add_argument("--values", action="store_true",
                   help="write bores (mm), gas volumes (L), precharges (MPa) and pipe sizes "
                   "beside the parts")
    p.set_defaults(func=cmd_draw)

    p = command(sub, "plot", "stiffness and damping curves, or mode shapes")
    what = p.add_subparsers(dest="what", required=True, metavar="WHAT")
    q = command(what, "stiffness", "static tangent stiffness against mode deflection and "
                "quasi-static damping force against mode velocity, per mode")
    add_common(q, many=True, outputs=(), linearised=False)
    _picture(q)
    q.add_argument("--points", type=int, default=41, help="points per curve")
    q.set_defaults(func=cmd_plot_stiffness)
    q = command(what, "modes", "the mode shapes of the 7-DOF vehicle, one panel per mode")
    add_common(q, outputs=())
    _picture(q)
    q.add_argument("--body", default="7dof", choices=("7dof", "fixed-body"), help="body model")
    q.add_argument("--hydraulics", choices=("auto", "states", "condensed"), default="auto",
                   help="hydraulic states, as for modal")
    q.set_defaults(func=cmd_plot_modes)

    p = command(sub, "report", "one self-contained HTML page comparing configurations")
    add_common(p, many=True, outputs=())
    p.add_argument("--html", metavar="FILE.html", required=True, help="the page to write")
    p.add_argument("--no-time-domain", action="store_true",
                   help="leave out the nonlinear fishhook and braking runs")
    p.add_argument("--calibration", metavar="FIT.json", help="add a calibration: the JSON "
                   "that 'hydronet calibrate --json' printed")
    p.set_defaults(func=cmd_report)



