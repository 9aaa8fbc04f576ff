"""``hydronet calibrate``: fit a circuit's parameters to measured rig data.

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json
import math
import shlex
import sys

from hydronet.cli.common import (
    add_common,
    check_outputs,
    command,
    count,
    load_model,
    verify_written,
    writable_file,
    writable_folder,
)
from hydronet.errors import HydronetError


def cmd_calibrate(args) -> int:
    from hydronet.calibration.data import read_measurement
    from hydronet.calibration.fit import calibrate
    from hydronet.design.tune import parse_bounds
    from hydronet.progress import Bar

    check_outputs(args)
    if args.out:
        writable_file("--out", args.out, (".toml",))
    if args.plot_dir:
        writable_folder("--plot", args.plot_dir, "the pictures")
    count("--starts", args.starts, 1, 100)
    fit = _split(args.fit)
    if not fit:
        raise HydronetError("--fit: name at least one parameter, for example "
                            "--fit acc_A.volume,acc_A.gamma")
    if len(set(fit)) < len(fit):
        twice = next(n for n in fit if fit.count(n) > 1)
        raise HydronetError(f"--fit {twice} is given twice; give each parameter once")
    bounds = {}
    for text in args.bounds or []:
        name, lo, hi = parse_bounds(text, "--bounds")
        if name in bounds:
            raise HydronetError(f"--bounds {name} is given twice; give each parameter once")
        bounds[name] = (lo, hi)
    measurements = [read_measurement(path) for path in args.data]
    model = load_model(args)
    if args.out:
        _refuse_vehicle(model.circuit, fit)
        if args.vehicle or any(s.strip().startswith("vehicle.") for s in args.set or []):
            raise HydronetError("--out with --vehicle or --set vehicle.*: the written circuit "
                                "file cannot hold a vehicle change; edit the vehicle file, or "
                                "calibrate without --out")
    bar = Bar("calibrate")
    result = calibrate(model, measurements, fit, bounds, starts=args.starts,
                       profile=_split(args.profile), seed=args.seed,
                       linearisation=args.linearisation, progress=bar.update)
    bar.done(f"{result.evaluations} model evaluations in {result.seconds:.2f} s")
    if args.out:
        _write(args, model, result)
    if args.plot_dir:
        from pathlib import Path
        Path(args.plot_dir).mkdir(exist_ok=True)
        written = result.plot(args.plot_dir)
        if not args.json:
            print(f"  pictures: {len(written)} in {args.plot_dir}")
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
    else:
        print(result.report())
        if args.out:
            print(f"  written: {args.out}")
    return 0 if result.converged else 1


def _write(args, model, result) -> None:
    """The fitted circuit file: the source file with the fitted values and a note."""
    from hydronet import __version__
    from hydronet.circuit.parameters import parse_override
    from hydronet.design.circuit_files import with_values
    from hydronet.files import read_text, write_text

    st = result.statistics
    command_line = "hydronet calibrate " + " ".join(shlex.quote(a) for a in sys.argv[2:]) \
        if sys.argv[1:2] == ["calibrate"] else "hydronet calibrate (Python API)"
    note = [f"Calibrated by hydronet {__version__}:", "  " + command_line]
    for i, name in enumerate(result.names):
        se = st.standard_error[i]
        unit = result.units.get(name, "")
        unit = "" if unit in ("", "1") else f" {unit}"
        spread = f" +- {se:.3g}{unit} (1 sigma)" if math.isfinite(se) else \
            " (UNIDENTIFIABLE from these data)"
        note.append(f"  {name} = {result.value[name]:.6g}{unit}{spread}")
    for ds in st.data_sets:
        note.append(f"  data {ds['name']} ({ds['rig']}): residual RMS {ds['rms']:.3g} x noise")
    note.append("")
    written = dict(parse_override(s) for s in args.set or [])
    written.update(result.value)
    text = with_values(read_text(model.circuit.path), written, note, verb="calibrated",
                       flag="--out")
    verify_written(text, args.out, result.value)
    write_text(args.out, text)


def _refuse_vehicle(circuit, fit) -> None:
    from hydronet.design.sensitivity import expand_parameters
    vehicle = [n for n in expand_parameters(circuit, fit) if n.startswith("vehicle.")]
    if vehicle:
        raise HydronetError(f"--out: {vehicle[0]} is a vehicle field; the circuit file cannot "
                            "hold it (it belongs in the vehicle file): calibrate without "
                            "--out, or fit component parameters only")


def _split(values) -> list[str]:
    return [v.strip() for item in (values or []) for v in item.split(",") if v.strip()]


def add_commands(sub) -> None:
    """Add ``calibrate`` to the ``hydronet`` subparsers."""
    p = command(sub, "calibrate", "fit circuit parameters to measured data (static "
                "force-deflection, frequency and step responses, steady road tests, strut-rig "
                "time records) by bounded least squares with exact Jacobians; standard "
                "errors, correlations and an identifiability verdict per parameter (exit 1 "
                "when the fit does not converge)")
    add_common(p, outputs=("json",))
    p.add_argument("--data", action="append", required=True, metavar="FILE.csv",
                   help="a measurement file (CSV with a '# rig:' and '# noise:' header; "
                   "see docs/calibration.md) (repeatable)")
    p.add_argument("--fit", action="append", metavar="NAME[,NAME...]",
                   help="parameters to fit (component.param, vehicle.field or globs) "
                   "(repeatable)")
    p.add_argument("--bounds", action="append", metavar="NAME=LO:HI",
                   help="bounds of a fitted parameter in SI units (default: a factor 10 "
                   "either way within its physical range) (repeatable)")
    p.add_argument("--starts", type=int, default=1, metavar="N",
                   help="starts: the circuit's values, then random ones within the bounds; the "
                   "best fit is kept")
    p.add_argument("--seed", type=int, default=0, metavar="N", help="seed of the random starts")
    p.add_argument("--profile", action="append", metavar="NAME[,NAME...]",
                   help="also compute the profile-likelihood 95 %% interval of these fitted "
                   "parameters")
    p.add_argument("--out", metavar="FITTED.toml", help="write the fitted circuit file (the "
                   "source with the fitted values and a note of the fit)")
    p.add_argument("--plot", metavar="DIR", dest="plot_dir",
                   help="write measured against fitted, residuals and the correlation matrix "
                   "as PNG files into this folder")
    p.set_defaults(func=cmd_calibrate)
