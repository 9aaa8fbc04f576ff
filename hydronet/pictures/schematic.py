"""Drawing of a circuit schematic (layout from :mod:`hydronet.pictures.layout`), ISO 1219 style:
cylinders with piston and rod, gas accumulators as capsules with their separator, throttle
valves, pipes; one colour per circuit.

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

from hydronet.pictures.layout import CYL_H, CYL_W, Layout, layout
from hydronet.pictures.plots import _pyplot


def draw_schematic(circuit, path: str | None = None, ax=None):
    """Draw ``circuit`` (a Circuit or a :class:`Layout`); write ``path`` (.png/.svg/.pdf).

    Parameters
    ----------
    circuit : Circuit or Layout
        The circuit, or its layout from :func:`hydronet.pictures.layout.layout`.
    path : str, optional
        File to write (PNG, SVG, PDF); the figure is returned either way.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure sized to the layout when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on (that of ``ax`` when given).
    """
    lay = circuit if isinstance(circuit, Layout) else layout(circuit)
    plt = _pyplot(path)
    from matplotlib.patches import Arc, Ellipse, FancyBboxPatch, Rectangle

    x0, x1, y0, y1 = lay.extent
    if ax is None:
        scale = 0.62
        fig, ax = plt.subplots(figsize=(max(6.0, (x1 - x0) * scale),
                                        max(4.5, (y1 - y0) * scale)))
    else:
        fig = ax.figure
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.axis("off")
    # body outline and corners
    bx0, bx1, by0, by1 = lay.body
    ax.add_patch(FancyBboxPatch((bx0, by0), bx1 - bx0, by1 - by0, boxstyle="round,pad=0.05",
                                fill=False, ls=(0, (4, 4)), ec="#999999", lw=0.8, zorder=0))
    mid = (bx0 + bx1) / 2
    ax.annotate("front", xy=(mid, by1 + 0.7), xytext=(mid, by1 + 0.12), ha="center",
                fontsize=8, color="#555555",
                arrowprops={"arrowstyle": "->", "color": "#555555"})
    for corner, (cx, cy) in lay.corners.items():
        ax.text(cx, cy, corner, ha="center", va="center", fontsize=11, weight="bold",
                color="#333333")
        lines = lay.mechanical.get(corner, [])
        if lines:  # beyond the corner label, away from the circuits
            front = corner.startswith("F")
            ax.text(cx, cy + (0.25 if front else -0.25), "\n".join(lines),
                    ha="left" if corner.endswith("L") else "right",
                    va="bottom" if front else "top", fontsize=6, color="#555555")
    for name, a, b in lay.bars:
        (ax_, ay), (bx, by) = lay.corners[a], lay.corners[b]
        ax.plot([ax_ + 0.4, bx - 0.4], [ay, by], ls="--", color="#555555", lw=1.2)
        ax.text((ax_ + bx) / 2, ay + 0.12, f"{name} (anti-roll bar)", ha="center",
                fontsize=6.5, color="#555555")
    # buses and wires
    for bus in lay.buses:
        ax.plot([bus.x0, bus.x1], [bus.y, bus.y], color=bus.colour, lw=1.6, zorder=2)
        ax.text(bus.x0 + 0.22, bus.y + 0.04, bus.net, fontsize=6, color=bus.colour,
                va="bottom", zorder=3)
    for wire in lay.wires:
        px, py = zip(*wire.points)
        ax.plot(px, py, color=wire.colour, lw=1.2, zorder=2)
        if wire.dot:
            ax.plot(*wire.dot, "o", ms=3.2, color=wire.colour, zorder=4)
    # cylinders and struts
    for cyl in lay.cylinders:
        left, bottom = cyl.x - CYL_W / 2, cyl.y - CYL_H / 2
        ax.add_patch(Rectangle((left, bottom), CYL_W, CYL_H, fc="white", ec="black", lw=1.1,
                               zorder=3))
        piston = cyl.y - CYL_H / 8 if cyl.kind == "cylinder" else cyl.y - CYL_H / 4
        ax.plot([left, left + CYL_W], [piston, piston], color="black", lw=2.2, zorder=4)
        ax.plot([cyl.x, cyl.x], [piston, bottom - 0.3], color="black", lw=1.6, zorder=4)
        front = cyl.corner.startswith("F")
        ax.text(cyl.x, (bottom + CYL_H + 0.08) if front else (bottom - 0.38), cyl.name,
                ha="center", va="bottom" if front else "top", fontsize=6.5, zorder=5)
        for port, (px, py) in cyl.ports.items():
            ax.plot(px, py, "s", ms=2.5, color="black", zorder=5)
    # accumulators, valves, pipes
    for el in lay.elements:
        if el.kind == "accumulator":
            ax.add_patch(Ellipse((el.x, el.y + 0.05), 0.28, 0.36, fc="white", ec=el.colour,
                                 lw=1.3, zorder=5))
            ax.plot([el.x - 0.14, el.x + 0.14], [el.y + 0.05, el.y + 0.05], color=el.colour,
                    lw=1.0, zorder=6)
            ax.plot([el.x, el.x], [el.y - 0.13, el.y - 0.22], color=el.colour, lw=1.2,
                    zorder=5)
            ax.plot(el.x, el.y - 0.22, "o", ms=3.2, color=el.colour, zorder=6)
            ax.text(el.x, el.y + 0.28, el.name, ha="center", va="bottom", fontsize=6,
                    rotation=90, color=el.colour, zorder=6)
        else:
            ax.add_patch(Rectangle((el.x - 0.16, el.y - 0.16), 0.32, 0.32, fc="white",
                                   ec=el.colour, lw=1.2, zorder=5))
            if el.kind == "valve":  # throttle: two facing arcs
                for sign in (-1, 1):
                    ax.add_patch(Arc((el.x + sign * 0.2, el.y), 0.3, 0.28,
                                     theta1=90 + 90 * (sign > 0) - 60 if sign > 0 else -60,
                                     theta2=90 + 90 * (sign > 0) + 60 if sign > 0 else 60,
                                     color=el.colour, lw=1.0, zorder=6))
            else:  # pipe: resistance and inertance, drawn as a hatched tube
                ax.add_patch(Rectangle((el.x - 0.07, el.y - 0.16), 0.14, 0.32, fc="none",
                                       ec=el.colour, hatch="////", lw=0.8, zorder=6))
            ax.text(el.x + 0.2, el.y, el.name, ha="left", va="center", fontsize=6,
                    rotation=90, color=el.colour, zorder=6)
    groups: dict[int, list[str]] = {}
    for bus in lay.buses:
        groups.setdefault(bus.circuit, []).append(bus.net)
    handles = [plt.Line2D([], [], color=next(b.colour for b in lay.buses if b.circuit == k),
                          lw=2, label=f"circuit {k + 1}: {', '.join(nets)}")
               for k, nets in sorted(groups.items())]
    if handles:
        ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, -0.02),
                  ncol=min(4, len(handles)), fontsize=7, frameon=False)
    ax.set_title(f"{lay.name}: hydraulic schematic (plan view, front at the top)",
                 fontsize=10)
    if path:
        fig.savefig(path, dpi=150, bbox_inches="tight")
    return fig
