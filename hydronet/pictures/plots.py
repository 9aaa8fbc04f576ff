"""Pictures. The only module that imports matplotlib.

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

import zlib

import numpy as np

from hydronet.circuit.modes import MODES

PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf")


LINESTYLES = ("-", "--", ":", "-.")


def colour(name: str, given: str | None = None) -> str:
    """The colour of a configuration: its file's ``colour``, else one fixed by its name.

    Parameters
    ----------
    name : str
        Configuration name (hashed into :data:`PALETTE`).
    given : str, optional
        The colour given in the circuit file; returned as is when set.

    Returns
    -------
    str
        A matplotlib colour.
    """
    return given or PALETTE[zlib.crc32(name.encode()) % len(PALETTE)]


def plot_static_curves(results, path: str | None = None, quantity: str = "stiffness"):
    """Static curves of one or more suspensions, a panel per mode.

    Parameters
    ----------
    results : list of StaticCurves
        One per configuration (deflection m or angle rad; stiffness N/m or N m/rad;
        force N or moment N m).
    path : str, optional
        File to write (PNG, PDF, SVG); the figure is returned either way.
    quantity : {"stiffness", "force"}
        Tangent stiffness (N/m, N m/rad) or force/moment (N, N m).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not registered with pyplot), written to ``path`` when given.
    """
    plt = _pyplot(path)
    modes = [m for m in MODES if any(m in r.curves for r in results)]
    fig, axes = plt.subplots(1, len(modes), figsize=(3.6 * len(modes), 3.7), squeeze=False)
    handles = {}
    for ax, mode in zip(axes[0], modes):
        xs, ys, xlabel, ylabel = ENGINEERING[(mode == "bounce", quantity)]
        top = 0.0
        for k, r in enumerate(results):
            if mode not in r.curves:
                continue
            c = r.curves[mode]
            y = (c.tangent if quantity == "stiffness" else c.force) * ys
            line, = ax.plot(c.coordinate * xs, y, color=colour(r.name, getattr(r, "colour", None)),
                            label=r.name, lw=1.6, ls=LINESTYLES[k % len(LINESTYLES)])
            handles.setdefault(r.name, line)
            finite = y[np.isfinite(y)]
            top = max(top, float(np.abs(finite).max()) if finite.size else 0.0)
        label = "tangent stiffness" if quantity == "stiffness" else (
            "force" if mode == "bounce" else "moment")
        _mode_axis(ax, mode, xlabel, f"{label} ({ylabel})")
        if quantity == "stiffness" and top > 0:  # from zero, every curve inside the frame
            ax.set_ylim(0.0, 1.12 * top)
    fig.legend(list(handles.values()), list(handles), loc="lower center",
               ncol=min(len(handles), 6), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


ENGINEERING = {
    (True, "stiffness"): (1e3, 1e-3, "deflection (mm)", "kN/m"),
    (False, "stiffness"): (np.degrees(1.0), np.radians(1.0) * 1e-3, "angle (deg)", "kN m/deg"),
    (True, "force"): (1e3, 1e-3, "deflection (mm)", "kN"),
    (False, "force"): (np.degrees(1.0), 1e-3, "angle (deg)", "kN m"),
}
"""(bounce?, quantity) -> (x scale, y scale, x label, y unit): the SI curves in the units an
engineer reads (mm and degrees; kN/m, kN m/deg; kN, kN m)."""


def _mode_axis(ax, title: str, xlabel: str, ylabel: str) -> None:
    """The common look of a per-mode panel: title, SI labels, grid, compact ticks."""
    from matplotlib.ticker import MaxNLocator
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.ticklabel_format(axis="y", style="plain", useOffset=False)


class _Figures:
    """The little of pyplot's interface the plot functions use, made of plain
    :class:`matplotlib.figure.Figure` objects: nothing is registered with pyplot, so no
    backend is chosen or switched, a figure is freed when the caller drops it, and in a
    notebook the returned figure shows itself."""

    @staticmethod
    def subplots(nrows: int = 1, ncols: int = 1, figsize=None, **kwargs):
        from hydronet.pictures.figure import ShownFigure
        fig = ShownFigure(figsize=figsize)
        return fig, fig.subplots(nrows, ncols, **kwargs)

    @staticmethod
    def figure(figsize=None):
        from hydronet.pictures.figure import ShownFigure
        return ShownFigure(figsize=figsize)

    @staticmethod
    def Line2D(*args, **kwargs):  # noqa: N802 - pyplot's name
        from matplotlib.lines import Line2D
        return Line2D(*args, **kwargs)


def _pyplot(path=None) -> type[_Figures]:
    """Figures that never touch pyplot's state or the user's backend (``path`` is unused:
    writing a file needs no backend)."""
    return _Figures


def plot_frf(responses, output: str, input: str, path: str | None = None):
    """Magnitude (dB) and phase of one output/input pair for several configurations.

    Parameters
    ----------
    responses : list of FrequencyResponse
        One design each (frequencies in Hz), all with ``output`` and ``input``.
    output : str
        Output name (its unit from the first response).
    input : str
        Input name (m or N m).
    path : str, optional
        File to write (PNG, PDF, SVG); the figure is returned either way.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not registered with pyplot), written to ``path`` when given.
    """
    plt = _pyplot(path)
    fig, (ax_m, ax_p) = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True)
    for k, r in enumerate(responses):
        style = dict(color=colour(r.name, r.colour), ls=LINESTYLES[k % len(LINESTYLES)],
                     lw=1.5, label=r.name)
        ax_m.semilogx(r.frequency_hz, r.magnitude_db(output, input), **style)
        ax_p.semilogx(r.frequency_hz, r.phase_deg(output, input), **style)
    unit = responses[0].unit(output, input)
    ax_m.set_ylabel(f"magnitude (dB re 1 {unit})")
    ax_p.set_ylabel("phase (deg)")
    ax_p.set_xlabel("frequency (Hz)")
    for ax in (ax_m, ax_p):
        ax.grid(True, which="both", alpha=0.3)
    ax_m.legend(fontsize=8)
    ax_m.set_title(f"{signal_words(output)} per unit {signal_words(input)}", fontsize=10)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def signal_words(name: str) -> str:
    """A coupled system's input or output name in words, with its unit.

    Parameters
    ----------
    name : str
        ``tyre_load_FL``, ``roll_acc``, ``road_RR``, ``warp`` ...

    Returns
    -------
    str
        ``"front-left tyre load (N)"``, ``"body roll acceleration (rad/s^2)"`` ...
    """
    corners = {"FL": "front-left", "FR": "front-right", "RL": "rear-left", "RR": "rear-right"}
    for prefix, words, unit in (("tyre_load_", "tyre load", "N"),
                                ("deflection_", "strut deflection", "m"),
                                ("road_", "road height", "m")):
        if name.startswith(prefix) and name[len(prefix):] in corners:
            return f"{corners[name[len(prefix):]]} {words} ({unit})"
    fixed = {"heave": "body heave (m)", "roll": "body roll (rad)", "pitch": "body pitch (rad)",
             "heave_acc": "body heave acceleration (m/s^2)",
             "roll_acc": "body roll acceleration (rad/s^2)",
             "pitch_acc": "body pitch acceleration (rad/s^2)",
             "roll_moment": "roll moment on the body (N m)",
             "pitch_moment": "pitch moment on the body (N m)",
             "bounce": "bounce road input (m, all four wheels)",
             "warp": "warp road input (m, FL and RR up, FR and RL down)",
             "front_bump": "front axle bump (m)", "rear_bump": "rear axle bump (m)"}
    return fixed.get(name, name.replace("_", " "))


def plot_steps(results, outputs, path: str | None = None):
    """Step responses of several configurations, one panel per output.

    Parameters
    ----------
    results : list of StepResponse
        Responses to the same step (times in s); the first one's step titles the figure.
    outputs : list of str
        Output names, one panel each (units from the first response).
    path : str, optional
        File to write (PNG, PDF, SVG); the figure is returned either way.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not registered with pyplot), written to ``path`` when given.
    """
    plt = _pyplot(path)
    cols = min(2, len(outputs))
    rows = (len(outputs) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 3.2 * rows), squeeze=False)
    for ax, out in zip(axes.flat, outputs):
        for k, r in enumerate(results):
            ax.plot(r.time, r.output(out), color=colour(r.name, r.colour),
                    ls=LINESTYLES[k % len(LINESTYLES)], lw=1.5, label=r.name)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"{out} ({results[0].output_units[out]})")
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(outputs):]:
        ax.set_visible(False)
    r0 = results[0]
    axes.flat[0].legend(fontsize=8)
    fig.suptitle(f"step of {r0.amplitude:g} {r0.input_unit} in {r0.input}", fontsize=10)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def plot_simulations(results, path: str | None = None):
    """Time histories of several runs: roll, pitch, lateral acceleration, tyre loads.

    Parameters
    ----------
    results : list of SimulationResult
        Runs of the 14-DOF model: roll and pitch (rad), lateral acceleration (m/s^2) and
        the smallest of the four tyre loads (N) against time (s).
    path : str, optional
        File to write (PNG, PDF, SVG); the figure is returned either way.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not registered with pyplot), written to ``path`` when given.
    """
    plt = _pyplot(path)
    fig, axes = plt.subplots(2, 3, figsize=(13.0, 6.6))
    panels = (("roll angle (deg)", lambda r: np.degrees(r.channel("phi"))),
              ("yaw rate (deg/s)", lambda r: np.degrees(r.channel("r"))),
              ("lateral acceleration (m/s^2)", lambda r: r.outputs["lateral_acc"]),
              ("pitch angle (deg)", lambda r: np.degrees(r.channel("theta"))),
              ("body sideslip (deg)", lambda r: np.degrees(np.arctan2(
                  r.channel("v"), np.maximum(np.abs(r.channel("u")), 1.0)))),
              ("smallest tyre load (N)", lambda r: np.min(r.outputs["tyre_load"], axis=1)))
    marks = {"lift-off": "v", "spun out": "x", "rest": "s", "rollover": "*"}
    for k, r in enumerate(results):
        outcome = r.outcome if r.status == "ok" else r.status
        style = dict(color=colour(r.name, r.colour), ls=LINESTYLES[k % len(LINESTYLES)],
                     lw=1.4, label=f"{r.name}: {outcome}")
        for ax, (_, value) in zip(axes.flat, panels):
            y = value(r)
            ax.plot(r.time, y, **style)
            for kind, when in r.events:  # what happened to the car, where it happened
                ax.plot([when], [np.interp(when, r.time, y)], marks[kind], ms=7,
                        color=style["color"], mfc="none", mew=1.5)
            if r.status != "ok" and len(r.time):  # a fault ended the run here
                ax.plot([r.time[-1]], [y[-1]], "o", ms=7, color=style["color"])
    spans = (1.0, 1.0, 0.5, 0.1, 1.0, 100.0)  # the least span shown: roundoff reads as zero
    for ax, (label, _), least in zip(axes.flat, panels, spans):
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="y", useOffset=False, style="plain")
        lo, hi = ax.get_ylim()
        if hi - lo < least:
            mid = 0.5 * (lo + hi)
            ax.set_ylim(mid - least / 2, mid + least / 2)
    speeds = sorted({f"{3.6 * r.speed:.0f}" for r in results})
    names = sorted({r.manoeuvre.replace("; ", ", road: ") for r in results if r.manoeuvre})
    fig.suptitle(f"{' | '.join(names) or 'simulation'}, at {', '.join(speeds)} km/h",
                 fontsize=11)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    legend = "markers: v lift-off, x spun out, square at rest, * rollover, o fault"
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 3), fontsize=8,
               frameon=False, title=legend, title_fontsize=8)
    fig.tight_layout(rect=(0, 0.1, 1, 0.96))
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def plot_pareto(result, metrics, path: str | None = None):
    """Every design of a sweep (grey) and its Pareto front (the configuration's colour) in
    the plane of two metrics, with the direction of improvement on each axis label.

    Parameters
    ----------
    result : SweepResult
        A finished sweep (metric values in the units of
        :data:`hydronet.design.sweep.METRICS`).
    metrics : sequence of str
        The metrics of the x and y axes (one name plots it against itself).
    path : str, optional
        File to write (PNG, PDF, SVG); the figure is returned either way.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not registered with pyplot), written to ``path`` when given.
    """
    from hydronet.design.sweep import METRICS
    plt = _pyplot(path)
    x_name, y_name = metrics[0], metrics[1] if len(metrics) > 1 else metrics[0]
    x, y = result.values[x_name], result.values[y_name]
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    ax.scatter(x, y, s=4, c="#bbbbbb", label=f"{len(x):,} designs", rasterized=True)
    from hydronet.design.sweep import pareto
    c = colour(result.name, result.colour)
    if len(result.values) > 2:  # the front of all metrics, seen in this plane
        ax.scatter(x[result.pareto], y[result.pareto], s=14, facecolors="none", edgecolors=c,
                   lw=0.8, label=f"Pareto front of all {len(result.values)} metrics "
                   f"({int(result.pareto.sum())})")
    plane = pareto(np.column_stack([x, y]), [result.better[x_name], result.better[y_name]])
    order = np.argsort(x[plane])
    ax.plot(x[plane][order], y[plane][order], "o-", ms=4, lw=1.2, color=c,
            label=f"{result.name}: Pareto front of these two ({int(plane.sum())})")
    for axis, name in ((ax.set_xlabel, x_name), (ax.set_ylabel, y_name)):
        m = METRICS[name]
        axis(f"{m.text} ({m.unit}; {result.better[name]} is better)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    if path:
        fig.savefig(path, dpi=150)
    return fig


def plot_mode_curves(statics, dampings, path: str | None = None):
    """Static tangent stiffness against mode deflection (top row, thesis figures 3.5, 5.2,
    6.2) and quasi-static damping force against mode velocity (bottom row, figures 5.3, 6.3),
    one column per mode, every configuration in its colour.

    Parameters
    ----------
    statics : list of StaticCurves
        Static curves (deflection m or angle rad; stiffness N/m or N m/rad).
    dampings : list of DampingCurves
        Quasi-static damping curves (velocity m/s or rad/s; force N or moment N m).
    path : str, optional
        File to write (PNG, PDF, SVG); the figure is returned either way.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not registered with pyplot), written to ``path`` when given.
    """
    plt = _pyplot(path)
    fig, axes = plt.subplots(2, 4, figsize=(14.5, 6.8))
    handles = {}
    rate_scale = {True: (1.0, 1e-3, "velocity (m/s)", "kN"),
                  False: (np.degrees(1.0), 1e-3, "angular velocity (deg/s)", "kN m")}
    for col, mode in enumerate(MODES):
        top, bottom = axes[0][col], axes[1][col]
        xs, ys, xlabel, yunit = ENGINEERING[(mode == "bounce", "stiffness")]
        peak = 0.0
        for k, r in enumerate(statics):
            if mode in r.curves:
                c = r.curves[mode]
                y = c.tangent * ys
                line, = top.plot(c.coordinate * xs, y, color=colour(r.name, r.colour), lw=1.6,
                                 ls=LINESTYLES[k % len(LINESTYLES)], label=r.name)
                handles.setdefault(r.name, line)
                finite = y[np.isfinite(y)]
                peak = max(peak, float(np.abs(finite).max()) if finite.size else 0.0)
        vs, fs, vlabel, funit = rate_scale[mode == "bounce"]
        for k, d in enumerate(dampings):
            line, = bottom.plot(d.velocity[mode] * vs, d.force[mode] * fs,
                                color=colour(d.name, d.colour), lw=1.6,
                                ls=LINESTYLES[k % len(LINESTYLES)], label=d.name)
            handles.setdefault(d.name, line)
        _mode_axis(top, f"{mode}: stiffness", xlabel, f"tangent stiffness ({yunit})")
        if peak > 0:  # from zero, every curve (constant ones too) inside the frame
            top.set_ylim(0.0, 1.12 * peak)
        _mode_axis(bottom, f"{mode}: damping", vlabel,
                   f"damping {'force' if mode == 'bounce' else 'moment'} ({funit})")
    fig.legend(list(handles.values()), list(handles), loc="lower center",
               ncol=min(len(handles), 6), fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def tune_plot(result, path: str | None = None):
    """Convergence of a tuning: the cost and each free parameter's place in its range, per
    evaluation of the residuals.

    Parameters
    ----------
    result : TuneResult
        A finished tuning.
    path : str, optional
        File to write (PNG, PDF, SVG); the figure is returned either way.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, not registered with pyplot.
    """
    plt = _pyplot(path)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True)
    steps = np.arange(1, len(result.path) + 1)
    cost = np.array([p["cost"] for p in result.path])
    top.semilogy(steps, np.maximum(cost, 1e-32), "o-", ms=3, color=colour(result.name))
    top.set_ylabel("cost, 0.5 sum r^2 (-)")
    top.set_title(f"{result.name}: tuning to {len(result.targets)} target(s)")
    top.grid(True, alpha=0.3)
    for k, (p, (lo, hi)) in enumerate(result.bounds.items()):
        where = [(row[p] - lo) / (hi - lo) for row in result.path]
        bottom.plot(steps, where, "o-", ms=3, color=PALETTE[k % len(PALETTE)],
                    label=f"{p} ({lo:g} .. {hi:g})")
    bottom.set_ylim(-0.05, 1.05)
    from matplotlib.ticker import MaxNLocator
    bottom.xaxis.set_major_locator(MaxNLocator(integer=True))
    bottom.set_xlabel("evaluation of the residuals")
    bottom.set_ylabel("in bounds, 0 lower .. 1 upper (-)")
    fig.align_ylabels([top, bottom])
    bottom.grid(True, alpha=0.3)
    bottom.legend(fontsize=7, loc="best")
    fig.tight_layout()
    if path:
        fig.savefig(path, dpi=150)
    return fig
