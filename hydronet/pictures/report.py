"""One self-contained HTML page comparing configurations side by side.

Sections: schematics; mode stiffness and the decoupling certificate; the coupled 7-DOF
model's modes; warp, roll and pitch frequency responses; stiffness and damping curves; mode
shapes; and, for configurations whose vehicle has the handling fields, the nonlinear 14-DOF
fishhook and braking metrics and time histories, and ride on an ISO 8608 road with ISO 2631-1
weighted values. The schematics are inline SVG (vector, text selectable, readable at any
zoom); the plots are PNGs embedded as data URIs; the style sheet is inline: the page needs no
network and no other file.

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

import base64
import datetime
import html
import io
from pathlib import Path

import numpy as np

from hydronet.circuit.modes import MODES, UNITS

STYLE = """
body { font-family: sans-serif; margin: 24px; color: #222; max-width: 1500px; }
h1 { font-size: 22px; } h2 { font-size: 17px; border-bottom: 1px solid #ccc; margin-top: 28px; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
th { background: #f2f2f2; } td.l, th.l { text-align: left; }
.grid { display: flex; flex-wrap: wrap; gap: 12px; }
.grid figure { margin: 0; } figcaption { font-size: 12px; color: #555; }
img { max-width: 100%; border: 1px solid #eee; }
svg.schematic { max-width: 100%; height: auto; border: 1px solid #eee; }
.scroll { max-width: 100%; overflow-x: auto; }
.ok { color: #2a7d2a; } .bad { color: #b22; } .note { font-size: 12px; color: #666; }
"""


def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def _img(fig, caption: str, width: int | None = None) -> str:
    style = f' style="width:{width}px"' if width else ""
    return (f'<figure><img alt="{html.escape(caption)}" src="{_png(fig)}"{style}>'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def _svg(fig, caption: str, width: int, key: str) -> str:
    """The figure as inline SVG with its text kept as text; its ids prefixed with ``key`` so
    that several figures on one page never share one."""
    import re

    import matplotlib
    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": key}):
        fig.savefig(buf, format="svg")
    text = buf.getvalue()
    text = text[text.index("<svg"):]
    text = re.sub(r"<metadata>.*?</metadata>", "", text, flags=re.S)   # no links to fetch
    text = re.sub(r' xmlns:(dc|cc|rdf)="[^"]*"', "", text)
    ids = set(re.findall(r'id="([^"]+)"', text))
    text = re.sub(r'(id="|href="#|url\(#)([^")]+)',
                  lambda m: m.group(1) + (f"{key}-{m.group(2)}" if m.group(2) in ids
                                          else m.group(2)), text)
    text = re.sub(r'<svg ', f'<svg class="schematic" role="img" aria-label='
                  f'"{html.escape(caption)}" style="width:{width}px" ', text, count=1)
    text = re.sub(r'(<svg[^>]*?) width="[^"]*" height="[^"]*"', r"\1", text, count=1)
    return f"<figure>{text}<figcaption>{html.escape(caption)}</figcaption></figure>"


def _table(header: list[str], rows: list[list[str]], left: int = 1,
           attrs: list[str] | None = None) -> str:
    head = "".join(f'<th class="l">{h}</th>' if i < left else f"<th>{h}</th>"
                   for i, h in enumerate(header))
    attrs = attrs or [""] * len(rows)
    body = "".join(f"<tr {a}>".replace(" >", ">") + "".join(
        f'<td class="l">{c}</td>' if i < left else f"<td>{c}</td>" for i, c in enumerate(row))
        + "</tr>" for row, a in zip(rows, attrs, strict=True))
    return f"<div class='scroll'><table><tr>{head}</tr>{body}</table></div>"


def write_report(models, path: str | Path, files=None, time_domain: bool = True,
                 calibration: dict | None = None) -> None:
    """Write the page for ``models`` (SuspensionModels) to ``path``, whole or not at all.

    Parameters
    ----------
    models : list of SuspensionModel
        The configurations compared, one design each; the first one's gas linearisation is
        named in the header.
    path : str or Path
        The HTML file to write.
    files : list of str or Path, optional
        The circuit files named in the header.
    time_domain : bool
        Add the nonlinear 14-DOF fishhook and braking runs at 60 km/h (16.7 m/s) for
        configurations whose vehicle has the handling fields.
    calibration : dict, optional
        A calibration (``hydronet calibrate --json``, checked by
        :func:`hydronet.calibration.statistics.read_result`) to add as its own section.
    """
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>hydronet report"
             f"</title><style>{STYLE}</style></head><body>",
             f"<h1>hydronet report: {html.escape(', '.join(m.circuit.name for m in models))}"
             "</h1>"]
    parts += _title_block(models, files)
    parts += _schematics(models)
    parts += _parameters(models)
    parts += _pipes(models)
    parts += _stiffness(models)
    parts += _modal(models)
    parts += _sensitivities(models)
    parts += _responses(models)
    parts += _curves(models)
    parts += _ride(models)
    if time_domain:
        parts += _time_domain(models)
    if calibration is not None:
        parts += _calibration(calibration)
    parts.append("</body></html>")
    from hydronet.files import write_text
    write_text(path, "\n".join(parts))


def _title_block(models, files) -> list[str]:
    """Version, date, linearisation, and each input file with a hash of its content."""
    import hashlib

    from hydronet import __version__
    rows = []
    for m in models:
        path = Path(m.circuit.path)
        digest = (hashlib.sha256(path.read_bytes()).hexdigest()[:16] if path.is_file()
                  else "(not a file)")
        rows.append([html.escape(m.circuit.name), html.escape(str(path.name)),
                     f"<code>{digest}</code>", html.escape(m.circuit.vehicle.name),
                     html.escape(str(getattr(m.circuit.vehicle, "tyre", "")))])
    return [f"<p class='note'>hydronet {html.escape(__version__)}, generated "
            f"{datetime.datetime.now().isoformat(timespec='seconds')}; gas linearisation "
            f"{html.escape(models[0].linearisation)} (the linear analyses).</p>",
            _table(["configuration", "file", "SHA-256 of the file (first 16)", "vehicle",
                    "tyre"], rows, left=5)]


def _parameters(models) -> list[str]:
    """Each configuration's numeric parameters (SI units), component by component."""
    out = ["<h2>Parameters</h2><div class='grid'>"]
    for m in models:
        rows = []
        for comp in m.circuit.components.values():
            values = [f"{html.escape(s.name)} = {comp.values[s.name]:.6g} {html.escape(s.unit)}"
                      for s in comp.params if s.kind == "number" and s.name in comp.values
                      and isinstance(comp.values[s.name], (int, float))]
            if values:
                rows.append([html.escape(comp.name), html.escape(comp.type_name),
                             "<br>".join(values)])
        out.append(f"<div><h3>{html.escape(m.circuit.name)}</h3>"
                   + _table(["component", "type", "parameters (SI)"], rows, left=3) + "</div>")
    out.append("</div>")
    return out


def _pipes(models) -> list[str]:
    """Each pipe's model, wave speed, first resonance and the frequency past which a lumped
    model of it is 5 % off the exact line, with a warning where a lumped one is used beyond."""
    from hydronet.linear.lines import Line
    from hydronet.linear.pipemodels import pipe_advice

    blocks = []
    for m in models:
        advice = pipe_advice(m.circuit)
        if not advice:
            continue
        fluid = m.circuit.network.fluid
        rows, attrs = [], []
        for a in advice:
            line = Line.from_pipe(m.circuit.components[a.pipe], fluid)
            verdict = ("lumped beyond its 5 % frequency: use distributed" if a.warns
                       else "accurate to max_frequency" if a.model != "lumped"
                       or a.lumped_limit >= a.max_frequency else "")
            rows.append([html.escape(a.pipe), a.model, verdict, f"{float(line.length):.4g}",
                         f"{1e3 * float(line.diameter):.4g}", f"{float(line.wave_speed):.0f}",
                         f"{a.first_resonance:.4g}", f"{a.lumped_limit:.3g}",
                         f"{a.max_frequency:.4g}"])
            attrs.append("class='bad'" if a.warns else "")
        blocks.append(f"<div><h3>{html.escape(m.circuit.name)}</h3>" + _table(
            ["pipe", "model", "verdict", "length (m)", "bore (mm)", "wave speed (m/s)",
             "first resonance c/2L (Hz)", "lumped 5 % off above (Hz)", "max_frequency (Hz)"],
            rows, left=3, attrs=attrs) + "</div>")
    if not blocks:
        return []
    return ["<h2>Pipes</h2><p class='note'>Wave speed with the wall's compliance; a lumped "
            "pipe's error against the exact line (laminar friction that depends on frequency) "
            "passes 5 % first through the oil's velocity profile, well below the first "
            "resonance. Frequency responses of distributed pipes are exact "
            "(docs/physics.md).</p><div class='grid'>", *blocks, "</div>"]


def _schematics(models) -> list[str]:
    from hydronet.pictures.schematic import draw_schematic
    figs = []
    for k, m in enumerate(models):
        fig = draw_schematic(m.circuit, values=True)
        figs.append(_svg(fig, f"{m.circuit.name}: schematic, with the parts' values",
                         min(1240, int(fig.get_figwidth() * 96)), f"s{k}"))
    return ["<h2>Circuits</h2><p class='note'>Plan view, front at the top; the legend of each "
            "schematic says which modes each circuit stiffens. Vector graphics: zoom in to "
            "read any label.</p><div class='grid'>", *figs, "</div>"]


def _stiffness(models) -> list[str]:
    from hydronet.statics.check import check
    from hydronet.statics.stiffness import mode_stiffness
    rows, verdicts, attrs = [], [], []
    results = [mode_stiffness(m) for m in models]
    for mode in MODES:
        rows.append([f"{mode} ({UNITS[mode]})"] + [f"{r.stiffness[mode]:,.0f} "
                                                   f"<span class='note'>(springs "
                                                   f"{r.spring_stiffness[mode]:,.0f})</span>"
                                                   for r in results])
    for m in models:
        res = check(m)
        pairs = ", ".join(f"{'-'.join(p.modes)}: {p.status}" for p in res.pairs)
        claims = "<br>".join(f"<span class='{'ok' if ok else 'bad'}'>"
                             f"{html.escape(res.claims.labels[k])}: "
                             f"{'PASS' if ok else 'FAIL'}</span>"
                             for k, ok in res.claims.results.items()) or "none"
        verdicts.append([html.escape(m.circuit.name), html.escape(res.verdict()),
                         html.escape(pairs), claims])
        attrs.append(f'data-verdict="{html.escape(res.verdict())}" '
                     f'data-passed="{str(res.passed).lower()}"')
    return ["<h2>Mode stiffness and decoupling certificate</h2>",
            _table(["mode"] + [html.escape(m.circuit.name) for m in models], rows),
            "<p class='note'>Linear mode stiffness at the working point (thesis eqs 3.1-3.4), "
            "with the corner springs alone in brackets. Certificate: each off-diagonal term "
            "of the interconnection's modal stiffness is structurally zero, zero given the "
            "listed parameter relations, or coupled.</p>",
            _table(["configuration", "verdict", "mode pairs", "[expect] claims"], verdicts,
                   left=4, attrs=attrs)]


def _modal(models) -> list[str]:
    from hydronet.linear.coupler import couple
    from hydronet.linear.modal import modal_analysis
    results = [modal_analysis(couple(m)) for m in models]
    names = []
    for r in results:
        for mode in r.modes:
            if mode.name not in names:
                names.append(mode.name)
    rows = []
    for name in names:
        row = [html.escape(name)]
        for r in results:
            mode = r.by_name().get(name)
            row.append(f"{mode.frequency_hz:.2f} Hz, &zeta; {mode.damping_ratio:.2f}"
                       if mode else "-")
        rows.append(row)
    from hydronet.pictures.modes import plot_modes
    shapes = [_img(plot_modes(r, m.circuit.vehicle), f"{m.circuit.name}: mode shapes", 760)
              for r, m in zip(results, models, strict=True)]
    return ["<h2>Modes of the coupled 7-DOF vehicle</h2>",
            _table(["mode"] + [html.escape(m.circuit.name) for m in models], rows),
            "<div class='grid'>", *shapes, "</div>"]


SENSITIVITY_QUANTITIES = ("bounce_frequency", "roll_frequency", "pitch_frequency",
                          "roll_stiffness", "pitch_stiffness", "front_roll_share")
"""The quantities of the report's sensitivity tables."""


def _sensitivities(models, top: int = 4) -> list[str]:
    from hydronet.design.quantities import METRICS
    from hydronet.design.sensitivity import sensitivity
    out = ["<h2>Sensitivities</h2>",
           "<p class='note'>Normalised sensitivity d ln q / d ln p: the per cent change of the "
           "quantity for one per cent of the parameter, exact (symbolic derivation and "
           f"eigenvalue derivatives); the {top} largest per quantity. <code>hydronet "
           "sensitivity FILE</code> lists them all.</p>", "<div class='grid'>"]
    for m in models:
        res = sensitivity(m, SENSITIVITY_QUANTITIES)
        rows = []
        for q in SENSITIVITY_QUANTITIES:
            unit = METRICS[q].unit
            value = res.values[q]
            if value != value:  # NaN: the mode is absent
                continue
            ranked = res.ranked(q, top)
            rows.append([f"{html.escape(q)} = {value:.4g} {'' if unit == '-' else unit}",
                         "<br>".join(f"{s:+.3f} {html.escape(p)}" for p, s, _ in ranked)])
        out.append(f"<div><h3>{html.escape(m.circuit.name)}</h3>"
                   + _table(["quantity", "largest sensitivities"], rows, left=2) + "</div>")
    out.append("</div>")
    return out


def _responses(models) -> list[str]:
    from hydronet.linear.coupler import couple
    from hydronet.linear.response import frequency_response
    from hydronet.pictures.plots import plot_frf
    f = np.logspace(-1, np.log10(30), 400)
    systems = [couple(m) for m in models]
    figs = []
    for inp, out in (("warp", "tyre_load_FL"), ("roll_moment", "roll"),
                     ("pitch_moment", "pitch")):
        responses = [frequency_response(s, f, [inp], [out]) for s in systems]
        figs.append(_img(plot_frf(responses, out, inp), f"{out} per unit {inp}", 470))
    return ["<h2>Frequency responses</h2><div class='grid'>", *figs, "</div>"]


def _curves(models) -> list[str]:
    from hydronet.pictures.plots import plot_mode_curves
    from hydronet.statics.curves import static_curves
    from hydronet.timedomain.damping import damping_curves
    fig = plot_mode_curves([static_curves(m) for m in models],
                           [damping_curves(m) for m in models])
    return ["<h2>Stiffness and damping curves</h2>",
            _img(fig, "static tangent stiffness and quasi-static damping per mode", 1400)]


RIDE_ROAD, RIDE_SPEED = "C", 60 / 3.6
"""ISO 8608 class and speed (m/s) of the report's ride section."""


def _ride(models) -> list[str]:
    """Ride on an ISO 8608 road: the linear 7-DOF spectral values for every configuration,
    and the nonlinear 14-DOF run's ISO 2631-1 weighted values where the vehicle has the
    handling fields."""
    from hydronet.design.quantities import evaluate_designs
    from hydronet.errors import HydronetError
    from hydronet.ride.roads import iso8608_run
    from hydronet.timedomain.simulate import profile, simulate
    linear, nonlinear, skipped = [], [], []
    duration = 10.0
    for m in models:
        q = evaluate_designs(m, ["ride_total", "ride_rms", "tyre_load_rms"], road=RIDE_ROAD,
                             speed=RIDE_SPEED)
        linear.append([html.escape(m.circuit.name), f"{float(q['ride_total'][0]):.3f}",
                       f"{float(q['ride_rms'][0]):.3f}", f"{float(q['tyre_load_rms'][0]):.0f}"])
        try:
            v = m.circuit.vehicle  # the road `hydronet simulate --road iso8608:C,0` drives
            road = profile(iso8608_run(RIDE_ROAD, duration, RIDE_SPEED, seed=0,
                                       tracks="coherent",
                                       track_width=(v.track_front + v.track_rear) / 2))
            run = simulate(m, None, road=road, speed=RIDE_SPEED, duration=duration, dt=0.005)
        except HydronetError as exc:
            skipped.append(f"{m.circuit.name}: {exc}")
            continue
        r = run.metrics
        nonlinear.append([html.escape(m.circuit.name),
                          f"{r['weighted_rms_vertical_accel']:.3f}",
                          f"{r['weighted_rms_roll_accel']:.3f}",
                          f"{r['weighted_rms_pitch_accel']:.3f}", f"{r['vdv_vertical']:.3f}",
                          f"{r['vibration_total_value']:.3f}",
                          f"{r['max_tyre_load_variation']:.0f}",
                          html.escape(_run_words(run))])
    out = [f"<h2>Ride: ISO 8608 class {RIDE_ROAD} road at {3.6 * RIDE_SPEED:.0f} km/h</h2>",
           "<p class='note'>Coherent left and right tracks of an isotropic road (Dodds and "
           "Robson). Linear 7-DOF, spectral: ISO 2631-1 point vibration total value at the "
           "CG (heave Wk, roll and pitch We with their comfort multipliers), unweighted RMS "
           "heave acceleration, RMS dynamic tyre load at FL.</p>",
           _table(["configuration", "vibration total value (m/s^2)",
                   "RMS heave acceleration (m/s^2)", "RMS dynamic tyre load FL (N)"], linear)]
    if nonlinear:
        out += [f"<p class='note'>Nonlinear 14-DOF, {duration:.0f} s on the same road class "
                "(seed 0): ISO 2631-1 weighted RMS values at the CG, Wk vibration dose value, "
                "point vibration total value, and the largest peak-to-peak tyre load.</p>",
                _table(["configuration", "weighted vertical (m/s^2, Wk)",
                        "weighted roll (rad/s^2, We)", "weighted pitch (rad/s^2, We)",
                        "VDV vertical (m/s^1.75)", "vibration total value (m/s^2)",
                        "largest tyre load swing (N)", "status and outcome"], nonlinear)]
    for note in skipped:
        out.append(f"<p class='note'>Nonlinear ride not run: {html.escape(note)}</p>")
    return out


def _run_words(run) -> str:
    """A run's status and outcome in words."""
    status = "completed" if run.status == "ok" else f"stopped by a fault: {run.status}"
    if run.outcome == "completed":
        return status + "; nothing happened to the car beyond the manoeuvre"
    return f"{status}; the car: {run.outcome}"


def _time_domain(models) -> list[str]:
    from hydronet.errors import HydronetError
    from hydronet.pictures.plots import plot_simulations
    from hydronet.timedomain.simulate import braking, fishhook, simulate
    rows, skipped, hooks, stops = [], [], [], []
    for m in models:
        try:
            hook = simulate(m, fishhook(), speed=60 / 3.6, duration=10.0, dt=0.01)
            stop = simulate(m, braking(), speed=60 / 3.6, duration=4.0, dt=0.01)
        except HydronetError as exc:
            skipped.append(f"{m.circuit.name}: {exc}")
            continue
        hooks.append(hook)
        stops.append(stop)
        h, b = hook.metrics, stop.metrics
        ended = "<br>".join(html.escape(f"{what}: {_run_words(run)}")
                            for what, run in (("fishhook", hook), ("braking", stop)))
        rows.append([html.escape(m.circuit.name), f"{h['max_roll_deg']:.2f}",
                     f"{h['max_yaw_rate_deg_s']:.1f}", f"{h['max_sideslip_deg']:.1f}",
                     f"{h['max_lateral_accel']:.2f}", f"{h['max_ltr']:.3f}",
                     f"{h['max_rcf']:.3f}",
                     f"{h['min_tyre_load']:.0f}", f"{b['max_pitch_deg']:.2f}", ended])
    out = ["<h2>Nonlinear 14-DOF time domain (60 km/h)</h2>",
           "<p class='note'>NHTSA fishhook 1a, its amplitude scaled to the vehicle (6.5 times "
           "the handwheel angle of 0.3 g at 50 mph), and a ramp-step brake torque. Each run's "
           "status says whether the computation completed (or which fault stopped it); its "
           "outcome what happened to the car (lift-off, spin-out: body sideslip beyond twice "
           "the tyre's peak slip angle, rest, rollover). Angles in degrees. LTR is the lateral "
           "load-transfer ratio of the tyre loads, |F<sub>L</sub> - F<sub>R</sub>| / "
           "(F<sub>L</sub> + F<sub>R</sub>): 1 when one side's wheels are off the ground. RCF "
           "is the thesis's rollover critical factor (eq 5.14): 1 at its rigid-body static "
           "rollover threshold, not a lift-off indicator.</p>"]
    if rows:
        out.append(_table(["configuration", "fishhook peak roll (deg)",
                           "peak yaw rate (deg/s)", "peak sideslip (deg)",
                           "peak lateral acc (m/s^2)",
                           "peak LTR", "peak RCF (eq 5.14)",
                           "min tyre load (N)",
                           "braking peak pitch (deg)", "status and outcome"], rows, left=1))
        out += ["<div class='grid'>",
                _img(plot_simulations(hooks), "fishhook: time histories of every "
                     "configuration", 1240),
                _img(plot_simulations(stops), "braking: time histories (pitch in the "
                     "lower left panel)", 1240), "</div>"]
    for note in skipped:
        out.append(f"<p class='note'>Not run: {html.escape(note)}</p>")
    return out


def _calibration(result: dict) -> list[str]:
    """The fitted parameters, the data sets' fit and the pictures of a calibration."""
    import math

    from hydronet.calibration.statistics import product_text
    from hydronet.pictures.calibration import calibration_figures

    def num(x, unit=""):
        return "undetermined" if x is None or not math.isfinite(x) else \
            f"{x:.5g} {'' if unit == '1' else unit}".rstrip()

    rows = []
    for p in result["parameters"]:
        se, value = p["standard_error"], p["value"]
        rel = f" ({100 * se / abs(value):.2g} %)" if se is not None and value else ""
        lo, hi = p["interval_95"]
        rows.append([html.escape(p["name"]), num(p["start"], p["unit"]),
                     num(value, p["unit"]), num(se, p["unit"]) + rel,
                     f"[{num(lo)}, {num(hi)}]" if se is not None else "undetermined",
                     "identifiable" if p["identifiable"] else "<b>unidentifiable</b>"])
    sets = [[html.escape(d["name"]), d["rig"], str(d["points"]), f"{d['rms']:.3g}"]
            for d in result["data_sets"]]
    notes = []
    for combo in result["unidentifiable"]:
        product = product_text(combo)
        notes.append(f"<p class='note'>Unidentifiable: {html.escape(', '.join(combo['names']))}"
                     + (f"; the data determine only {html.escape(product)}." if product
                        else "; the data determine no combination of them.") + "</p>")
    figs = [_img(fig, f"calibration: {name}", 760) for fig, name in zip(
        calibration_figures(result), [s["name"] for s in result["series"]] + ["correlations"])]
    return [f"<h2>Calibration of {html.escape(result['circuit'])}</h2>",
            "<p class='note'>Bounded least squares with the exact Jacobian; standard errors "
            "and 95 % intervals from the Jacobian with each data set's stated noise (SI "
            f"units). Reduced chi-square {num(result['reduced_chi_square'])} (1 when the "
            "residuals are the stated noise).</p>",
            _table(["parameter", "start", "fitted", "standard error", "95 % interval",
                    "verdict"], rows),
            *notes,
            _table(["data set", "rig", "values", "residual RMS / noise"], sets),
            "<div class='grid'>", *figs, "</div>"]
