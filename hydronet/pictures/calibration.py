"""Pictures of a calibration: measured against fitted, residuals, correlations.

Everything is drawn from the fit's JSON form (:meth:`hydronet.calibration.fit.Fit.to_dict`),
so ``hydronet report --calibration`` draws the same figures from a saved result.

Stage: pictures; may import hydronet.design and the stages below (the only stage that
imports matplotlib).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from hydronet.pictures.figure import ShownFigure

SHOWN = {"N": ("N", 1.0), "Pa": ("bar", 1e-5), "m": ("mm", 1e3), "rad": ("deg", 180 / math.pi),
         "s": ("s", 1.0), "Hz": ("Hz", 1.0), "m/s^2": ("g", 1 / 9.80665)}
"""SI unit -> (unit shown, factor)."""
MEASURED, FITTED, STARTED = "o", "-", ":"


def _colours(names):
    from matplotlib import colormaps
    cmap = colormaps["tab10"]
    return {n: cmap(i % 10) for i, n in enumerate(names)}


def _shown(unit: str) -> tuple[str, float]:
    return SHOWN.get(unit, (unit, 1.0))


def _residual(ch: dict) -> np.ndarray:
    m, f = np.asarray(ch["measured"]), np.asarray(ch["fitted"])
    if ch.get("relative_noise"):
        return np.log(f / m) / ch["noise"]
    if ch["unit"] == "rad":
        return np.angle(np.exp(1j * (f - m))) / ch["noise"]
    return (f - m) / ch["noise"]


def data_set_figure(series: dict) -> ShownFigure:
    """Measured (dots), fitted (line) and starting (dotted) values of one data set, with the
    residuals in noise units below; a time record also gets its force-deflection loops.

    Parameters
    ----------
    series : dict
        One entry of the fit's ``series`` (:func:`hydronet.calibration.statistics.series`).

    Returns
    -------
    ShownFigure
    """
    channels = series["channels"]
    groups: dict[str, list[str]] = {}
    for name, ch in channels.items():
        key = "phase" if series["rig"] == "frf" and name == "phase" else ch["unit"]
        groups.setdefault(key, []).append(name)
    loops = series["rig"] == "time" and any(n.endswith(".force") for n in channels)
    rows = len(groups) + 1
    cols = 2 if loops else 1
    fig = ShownFigure(figsize=(7.6 * cols, 2.3 * rows + 0.6), layout="constrained")
    grid = fig.add_gridspec(rows, cols)
    colour = _colours(channels)
    x_unit, x_scale = _shown(series["x"]["unit"])
    x = np.asarray(series["x"]["values"]) * x_scale
    # rows in the file's order; lines are drawn along the abscissa
    order = np.argsort(x, kind="stable") if series["rig"] in ("static", "steady") else \
        np.arange(x.size)
    x = x[order]
    channels = {n: {**ch, **{k: np.asarray(ch[k])[order] for k in ("measured", "fitted",
                                                                    "start")}}
                for n, ch in channels.items()}
    marks = len(x) <= 200
    first = None
    for row, names in enumerate(groups.values()):
        ax = fig.add_subplot(grid[row, 0], sharex=first)
        first = first or ax
        unit, scale = _shown(channels[names[0]]["unit"])
        for name in names:
            ch = channels[name]
            c = colour[name]
            ax.plot(x, np.asarray(ch["measured"]) * scale, MEASURED if marks else ".",
                    color=c, ms=3 if marks else 1.5, alpha=0.45 if marks else 0.6)
            ax.plot(x, np.asarray(ch["fitted"]) * scale, FITTED, color=c, lw=1.4, label=name)
            ax.plot(x, np.asarray(ch["start"]) * scale, STARTED, color=c, lw=1.0)
        if series["rig"] == "frf":
            ax.set_xscale("log")
            if names != ["phase"]:
                ax.set_yscale("log")
        if names == ["phase"]:
            label = "phase (deg)"
        elif series["rig"] == "frf":
            label = f"|{series['transfer']['output']}/{series['transfer']['input']}| ({unit})"
        elif series["rig"] == "step":
            label = f"{series['transfer']['output']} ({unit})"
        elif series["rig"] == "steady":
            label = f"body {' and '.join(names)} ({unit})"
        else:
            label = f"{'force' if unit == 'N' else 'pressure'} ({unit})"
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        if row == 0:  # the key to the line styles, once
            from matplotlib.lines import Line2D
            grey = "#555555"
            handles += [Line2D([], [], color=grey, marker="o" if marks else ".", ls="none",
                               alpha=0.5, ms=3),
                        Line2D([], [], color=grey, lw=1.4), Line2D([], [], color=grey,
                                                                   ls=STARTED)]
            labels += ["measured", "fitted", "start"]
        if series["rig"] not in ("frf", "step"):
            ax.legend(handles, labels, fontsize=7, loc="upper left",
                      bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    ax = fig.add_subplot(grid[rows - 1, 0], sharex=first)
    for name, ch in channels.items():
        ax.plot(x, _residual(ch), ".", color=colour[name], ms=2, label=name)
    ax.axhline(0, color="#444444", lw=0.8)
    for level in (-2, 2):
        ax.axhline(level, color="#999999", lw=0.6, ls="--")
    ax.set_ylabel("residual / noise")
    ax.set_xlabel(f"{series['x']['name']} ({x_unit})")
    if series["rig"] == "frf":
        ax.set_xscale("log")
    ax.grid(True, alpha=0.3)
    if series["rig"] in ("frf", "step"):  # one transfer: the style key beside the residuals
        from matplotlib.lines import Line2D
        grey = "#555555"
        ax.legend([Line2D([], [], color=grey, marker="o", ls="none", alpha=0.5, ms=3),
                   Line2D([], [], color=grey, lw=1.4), Line2D([], [], color=grey, ls=STARTED)],
                  ["measured", "fitted", "start"], fontsize=7, loc="upper left",
                  bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    else:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0,
                  markerscale=3)
    if loops:
        ax = fig.add_subplot(grid[:, 1])
        for name, ch in channels.items():
            if not name.endswith(".force"):
                continue
            d = np.asarray(series["displacement"][name.partition(".")[0]]) * 1e3
            ax.plot(d, ch["measured"], "-", color=colour[name], lw=0.8, alpha=0.4)
            ax.plot(d, ch["fitted"], "-", color=colour[name], lw=1.4, label=name)
        ax.set_xlabel("strut deflection (mm, bump positive)")
        ax.set_ylabel("strut force change (N)")
        ax.set_title("force-deflection loops", fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    what = {"static": "static rig", "frf": "frequency response", "time": "rig record",
            "step": "step response", "steady": "steady road test"}
    fig.suptitle(f"{series['name']} ({what.get(series['rig'], series['rig'])}): measured, "
                 "fitted and starting model", fontsize=10)
    return fig


def correlation_figure(result: dict) -> ShownFigure:
    """The fitted parameters' correlation matrix, each cell written out.

    Parameters
    ----------
    result : dict
        The fit's JSON form.

    Returns
    -------
    ShownFigure
    """
    names = [p["name"] for p in result["parameters"]]
    corr = np.asarray(result["correlation"], float)
    n = len(names)
    fig = ShownFigure(figsize=(2.2 + 0.75 * n, 1.6 + 0.6 * n), layout="constrained")
    ax = fig.add_subplot()
    image = ax.imshow(corr, vmin=-1, vmax=1, cmap="RdBu_r")
    ax.set_xticks(range(n), [f"p{i + 1}" for i in range(n)])
    ax.set_yticks(range(n), [f"p{i + 1} {name}" for i, name in enumerate(names)], fontsize=8)
    for i in range(n):
        for j in range(n):
            ax.text(j, i, f"{round(corr[i, j], 2) + 0.0:.2f}", ha="center", va="center", fontsize=7,
                    color="white" if abs(corr[i, j]) > 0.6 else "black")
    fig.colorbar(image, ax=ax, label="correlation (-)", shrink=0.8)
    ax.set_title("parameter correlations at the fit", fontsize=10)
    return fig


def calibration_figures(fit, folder: str | None = None) -> list:
    """Every picture of a fit: one per data set, then the correlation matrix.

    Parameters
    ----------
    fit : Fit or dict
        The fit, or its JSON form.
    folder : str, optional
        Also write them there as ``<data set>.png`` and ``correlation.png``.

    Returns
    -------
    list of ShownFigure
    """
    result = fit if isinstance(fit, dict) else fit.to_dict()
    figures = [(s["name"], data_set_figure(s)) for s in result["series"]]
    figures.append(("correlation", correlation_figure(result)))
    if folder:
        from hydronet.files import atomic_path
        used: set[str] = set()
        for name, fig in figures:
            stem = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name) or "data"
            while stem in used:
                stem += "_"
            used.add(stem)
            with atomic_path(Path(folder) / f"{stem}.png") as tmp:
                fig.savefig(tmp, dpi=130, format="png")
    return [fig for _, fig in figures]
