"""Mode shapes drawn on the vehicle: body and four wheels in an isometric view, one panel per
mode with its frequency and damping ratio (7-DOF coordinates ``z_FL..z_RR, z_0, phi,
theta``; ISO 8855 axes: x forward, y left, z up; pitch positive lowers the nose).

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

import textwrap

import numpy as np

from hydronet.pictures.plots import _pyplot, colour

COS30, SIN30 = np.cos(np.radians(30)), 0.5


def _project(x, y, z):
    """Isometric projection of vehicle coordinates (m) to the page (m)."""
    return (x - y) * COS30, (x + y) * SIN30 + z


def corner_motion(shape: dict[str, float], vehicle) -> tuple[np.ndarray, np.ndarray]:
    """Body corner and wheel vertical displacements (FL, FR, RL, RR) of a mode shape.

    Parameters
    ----------
    shape : dict
        Coordinate name -> displacement (``z_FL`` ... ``z_RR``, ``z_0`` in m; ``phi``,
        ``theta`` in rad), e.g. :attr:`Mode.shape`; missing coordinates count as zero.
    vehicle : Vehicle
        Gives the corner positions (m from the CG).

    Returns
    -------
    body, wheels : ndarray (4,)
        Vertical displacement (m, in the scale of ``shape``) of the body above each corner,
        ``z_0 + y phi - x theta``, and of each wheel.
    """
    from hydronet.circuit.components import CORNERS
    z0, phi, theta = shape.get("z_0", 0.0), shape.get("phi", 0.0), shape.get("theta", 0.0)
    body, wheels = [], []
    for c in CORNERS:
        x, y = vehicle.corner_position(c)
        body.append(z0 + y * phi - x * theta)
        wheels.append(shape.get(f"z_{c}", 0.0))
    return np.array(body), np.array(wheels)


def plot_modes(result, vehicle, path: str | None = None, scale: float = 0.35):
    """One panel per mode of ``result`` (a ModalResult of the 7-DOF model).

    Parameters
    ----------
    result : ModalResult
        Modes of the 7-DOF model (from :func:`hydronet.linear.modal.modal_analysis`).
    vehicle : Vehicle
        The vehicle of the modes (corner positions in m).
    path : str, optional
        File to write (PNG, PDF, SVG); the figure is returned either way.
    scale : float
        Drawn size of each mode's largest displacement (m on the isometric page, where the
        vehicle is drawn to scale).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not registered with pyplot), written to ``path`` when given.
    """
    plt = _pyplot(path)
    from hydronet.circuit.components import CORNERS
    modes = result.modes
    n = len(modes)
    cols = min(4, n) or 1
    rows = -(-n // cols) or 1
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 3.1 * rows), squeeze=False)
    pos = np.array([vehicle.corner_position(c) for c in CORNERS])
    order = [0, 1, 3, 2, 0]  # FL, FR, RR, RL around the body
    c = colour(result.name, result.colour)
    height = 0.6  # body plane above the wheel centres, m (drawing only)
    for k, ax in enumerate(axes.flat):
        ax.axis("off")
        ax.set_aspect("equal")
        if k >= n:
            continue
        mode = modes[k]
        body, wheels = corner_motion(mode.shape, vehicle)
        peak = max(np.abs(body).max(), np.abs(wheels).max(), 1e-12)
        share = (np.abs(body).max() / peak, np.abs(wheels).max() / peak)
        body, wheels = body / peak * scale, wheels / peak * scale
        for z_body, z_wheel, style in ((np.zeros(4), np.zeros(4), dict(color="#bbbbbb",
                                                                         ls="--", lw=1.0)),
                                       (body, wheels, dict(color=c, lw=1.8))):
            px, py = _project(pos[order, 0], pos[order, 1], height + z_body[order])
            ax.plot(px, py, **style)
            for i in range(4):
                wx, wy = _project(pos[i, 0], pos[i, 1], z_wheel[i])
                bx, by = _project(pos[i, 0], pos[i, 1], height + z_body[i])
                ax.plot([wx, bx], [wy, by], color=style["color"], lw=0.8,
                        ls=style.get("ls", "-"))
                ax.plot(wx, wy, "o", ms=7 if style.get("ls") is None else 5,
                        mfc="white" if style.get("ls") else c, mec=style["color"])
        tail, head = _project(-0.6, 0.0, height), _project(0.6, 0.0, height)
        ax.annotate("", xy=head, xytext=tail,
                    arrowprops={"arrowstyle": "->", "color": "#777777", "lw": 1.2})
        centre = np.array(_project(0.0, 0.0, 0.0))
        for i, name in enumerate(CORNERS):  # corner names beside the wheels at rest
            at = np.array(_project(pos[i, 0], pos[i, 1], 0.0))
            away = (at - centre) / max(np.linalg.norm(at - centre), 1e-9)
            ax.text(*(at + 0.45 * away), name, fontsize=8, color="#333333", ha="center",
                    va="center", weight="bold")
        # amplitude scale: the bar is the drawn length of the mode's largest displacement
        x_bar, y_bar = _project(pos[:, 0].min() - 0.2, pos[:, 1].max() + 0.9, 0.0)
        ax.plot([x_bar, x_bar], [y_bar, y_bar + scale], color="#333333", lw=2.0)
        ax.text(x_bar + 0.08, y_bar + scale / 2, "1", fontsize=7, va="center", color="#333333")

        ax.set_title(f"{mode.name}\n{mode.frequency_hz:.2f} Hz, damping ratio "
                     f"{mode.damping_ratio:.2f}\nbody {share[0]:.2f}, wheels {share[1]:.2f} "
                     "of the bar", fontsize=8.5)
    key = ("How to read: each mode is scaled so that its largest vertical displacement (body "
           "corner or wheel) is drawn as long as the black bar (1); each title gives the "
           "largest body-corner and wheel displacements relative to it. Grey dashed: at rest; "
           "arrow: forward; filled dots: wheels.")
    spare = [ax for k, ax in enumerate(axes.flat) if k >= n]
    if spare:
        spare[0].text(0.02, 0.5, textwrap.fill(key, 44), transform=spare[0].transAxes,
                      va="center", ha="left", fontsize=8, color="#333333")
    fig.suptitle(f"{result.name}: mode shapes (isometric)", fontsize=10)
    if spare:
        fig.tight_layout()
    else:
        fig.text(0.5, 0.01, textwrap.fill(key, 150), ha="center", va="bottom", fontsize=8,
                 color="#333333")
        fig.tight_layout(rect=(0, 0.06, 1, 1))
    if path:
        fig.savefig(path, dpi=130)
    return fig
