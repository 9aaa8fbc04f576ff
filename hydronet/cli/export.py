"""``hydronet export``: a circuit's network as an FMU (FMI 2.0/3.0, co-simulation or model
exchange), or its linearisation as an FMU or as state-space matrices (JSON, MAT).

Stage: cli; may import every stage.
"""
from __future__ import annotations

import json
import time

from hydronet.cli.common import add_common, command, load_model, writable_file
from hydronet.errors import HydronetError


def cmd_export(args) -> int:
    from hydronet import __version__
    from hydronet.export.fmu import (FMI_VERSIONS, KINDS, build_fmu, check_destination,
                                     check_exportable, find_compiler)
    if args.fmu is None and args.format is None:
        raise HydronetError("export: give --fmu OUT.fmu (an FMU), or --linear --format "
                            "json|mat --out FILE (the linearised network's matrices)")
    if args.fmu is not None and args.format is not None:
        raise HydronetError("export: give either --fmu or --format, not both")
    if args.format is not None:
        if not args.linear:
            raise HydronetError("--format writes the linearised network's matrices; add "
                                "--linear (the nonlinear network exports as --fmu)")
        if args.format not in ("json", "mat"):
            raise HydronetError(f"--format {args.format}: use json or mat")
        if not args.out:
            raise HydronetError(f"--format {args.format}: give --out FILE.{args.format}")
        writable_file("--out", args.out, (f".{args.format}",))
    else:
        if args.fmi not in [str(v) for v in FMI_VERSIONS]:
            raise HydronetError(f"--fmi {args.fmi}: unsupported FMI version; use 2 or 3")
        if args.kind not in KINDS:
            raise HydronetError(f"--kind {args.kind}: unsupported interface; use cs "
                                "(co-simulation) or me (model exchange)")
        if args.out:
            raise HydronetError("--out is for --format; the FMU goes where --fmu says")
        check_destination(args.fmu)
        find_compiler()
    start = time.perf_counter()
    model = load_model(args)
    check_exportable(model.circuit)
    if args.linear:
        from hydronet.export.linear import linear_source, state_space, write_matrices
        if args.format:
            ss = state_space(model)
            path = write_matrices(ss, args.out, args.format)
            summary = {"circuit": model.circuit.name, "file": str(path), "format": args.format,
                       "states": ss.states, "inputs": ss.inputs, "outputs": ss.outputs,
                       "seconds": time.perf_counter() - start}
            _report(args, summary, f"{model.circuit.name}: linearised network written to "
                    f"{path} ({args.format}): {len(ss.states)} states, {len(ss.inputs)} "
                    f"inputs, {len(ss.outputs)} outputs; x' = A x + B u, y = C x + D u in "
                    "deviations from the static equilibrium, SI units")
            return 0
        source = linear_source(model)
        what = "the network linearised about its static equilibrium"
    else:
        from hydronet.export.cmodel import network_source
        source = network_source(model)
        what = "the nonlinear network"
    fmi = int(args.fmi)
    description = (f"{model.circuit.name}: {what} (hydronet {__version__}). Inputs: strut "
                   "displacements and velocities FL..RR (bump positive); outputs: strut force "
                   "changes from the static state, net pressures, gas volumes.")
    done = build_fmu(source, model.circuit.name, description, args.fmu, fmi, args.kind,
                     __version__)
    seconds = time.perf_counter() - start
    kind = "co-simulation" if args.kind == "cs" else "model exchange"
    summary = {"circuit": model.circuit.name, "file": str(done.path), "fmi": fmi,
               "kind": args.kind, "linear": bool(args.linear), "model_identifier":
               done.identifier, "variables": done.variables, "states": done.states,
               "compiler": done.compiler, "seconds": seconds}
    _report(args, summary, f"{model.circuit.name}: FMI {fmi}.0 {kind} FMU of {what} written "
            f"to {done.path} ({done.variables} variables, {done.states} states; binary built "
            f"with {done.compiler}, sources in sources/) in {seconds:.1f} s")
    return 0


def _report(args, summary: dict, line: str) -> None:
    print(json.dumps(summary, indent=1) if args.json else line)


def add_commands(sub) -> None:
    """Add this group's commands to the ``hydronet`` subparsers."""
    p = command(sub, "export", "a circuit's network as an FMU (FMI 2.0/3.0, co-simulation "
                "or model exchange; C source from hydronet's derivation, compiled with the "
                "system C compiler) or its linearisation as an FMU or as A, B, C, D matrices")
    add_common(p, outputs=("json",))
    p.add_argument("--fmu", metavar="OUT.fmu", help="write an FMU there")
    p.add_argument("--fmi", default="2", metavar="2|3", help="FMI version")
    p.add_argument("--kind", default="cs", metavar="cs|me", help="cs: co-simulation (the "
                   "FMU integrates itself: ROS34PW2, adaptive, for stiff hydraulics); me: model "
                   "exchange (the importing tool integrates)")
    p.add_argument("--linear", action="store_true", help="export the network linearised "
                   "about its static equilibrium (an FMU with --fmu, matrices with --format)")
    p.add_argument("--format", metavar="json|mat", help="with --linear: write A, B, C, D with "
                   "named states, inputs and outputs to --out")
    p.add_argument("--out", metavar="FILE", help="the matrices' file (with --format)")
    p.set_defaults(func=cmd_export)
