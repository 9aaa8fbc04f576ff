"""Drawing of a circuit schematic (layout from :mod:`hydronet.pictures.layout`), ISO 1219 style:
cylinders with piston and rod, gas accumulators as capsules with their separator, throttle
valves, pipes, springs, dampers and bump stops at their corners; one colour per circuit.

Every artist carries a ``gid`` naming what it belongs to (``net:NAME``, ``part:NAME``,
``label:OWNER``, ``bar:NAME``), which the overlap test reads.

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

from hydronet.pictures.layout import CYL_H, CYL_W, GREY, SCALE, SYMBOL, Layout, layout
from hydronet.pictures.plots import _pyplot


def draw_schematic(circuit, path: str | None = None, ax=None, values: bool = False):
    """Draw ``circuit`` (a Circuit or a :class:`Layout`); write ``path`` (.png/.svg/.pdf).

    Parameters
    ----------
    circuit : Circuit or Layout
        The circuit, or its layout from :func:`hydronet.pictures.layout.layout`.
    path : str, optional
        File to write (PNG, SVG, PDF); the figure is returned either way.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure at :data:`~hydronet.pictures.layout.SCALE` inch per
        drawing unit when omitted (the scale the labels were placed at).
    values : bool
        Write bores, gas volumes, precharges and pipe sizes beside the parts (ignored when
        ``circuit`` is already a Layout).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on (that of ``ax`` when given).
    """
    lay = circuit if isinstance(circuit, Layout) else layout(circuit, values=values)
    plt = _pyplot(path)
    from matplotlib.patches import Arc, Ellipse, FancyBboxPatch, Rectangle

    x0, x1, y0, y1 = lay.extent
    title_h = 0.45  # inch
    if ax is None:
        w, h = (x1 - x0) * SCALE, (y1 - y0) * SCALE
        fig = plt.figure(figsize=(w, h + title_h))
        ax = fig.add_axes((0, 0, 1, h / (h + title_h)))
    else:
        fig = ax.figure
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.axis("off")

    def line(xs, ys, gid, **kw):
        (artist,) = ax.plot(xs, ys, **kw)
        artist.set_gid(gid)
        return artist

    def patch(p, gid):
        p.set_gid(gid)
        ax.add_patch(p)

    bx0, bx1, by0, by1 = lay.body
    patch(FancyBboxPatch((bx0, by0), bx1 - bx0, by1 - by0, boxstyle="round,pad=0,rounding_size=0.4",
                         fill=False, ls=(0, (4, 4)), ec="#aaaaaa", lw=0.8, zorder=0), "body")
    for bar in lay.bars:
        px, py = zip(*bar.points)
        line(px, py, f"bar:{bar.name}", ls="--", color=GREY, lw=1.2, zorder=1)
    for bus in lay.buses:
        line([bus.x0, bus.x1], [bus.y, bus.y], f"net:{bus.net}", color=bus.colour, lw=1.6,
             zorder=2)
    for wire in lay.wires:
        px, py = zip(*wire.points)
        line(px, py, wire.owner, color=wire.colour, lw=1.2, zorder=2)
        if wire.dot:
            line([wire.dot[0]], [wire.dot[1]], wire.owner, marker="o", ms=3.2,
                 color=wire.colour, zorder=4)
    for part in lay.parts:
        _draw_part(ax, part, line, patch, Rectangle)
    for el in lay.elements:
        gid = f"part:{el.name}"
        if el.kind == "accumulator":
            patch(Ellipse((el.x, el.y), SYMBOL * 0.85, SYMBOL, fc="white", ec=el.colour,
                          lw=1.3, zorder=5), gid)
            line([el.x - SYMBOL * 0.42, el.x + SYMBOL * 0.42], [el.y, el.y], gid,
                 color=el.colour, lw=1.0, zorder=6)
        else:
            h = SYMBOL / 2
            patch(Rectangle((el.x - h, el.y - h), SYMBOL, SYMBOL, fc="white", ec=el.colour,
                            lw=1.2, zorder=5), gid)
            if el.kind == "valve":  # throttle: two facing arcs
                for sign in (-1, 1):
                    patch(Arc((el.x + sign * 0.19, el.y), 0.28, 0.26,
                              theta1=120 if sign > 0 else -60, theta2=240 if sign > 0 else 60,
                              color=el.colour, lw=1.0, zorder=6), gid)
            else:  # pipe: resistance and inertance, drawn as a hatched tube
                patch(Rectangle((el.x - 0.065, el.y - h), 0.13, SYMBOL, fc="none",
                                ec=el.colour, hatch="////", lw=0.8, zorder=6), gid)
    for colour, sx0, sx1, sy in lay.swatches:
        line([sx0, sx1], [sy, sy], "label:legend", color=colour, lw=2.2)
    for lab in lay.labels:
        text = ax.text(lab.x, lab.y, lab.text, ha=lab.ha, va=lab.va, fontsize=lab.size,
                       color=lab.colour, weight=lab.weight, zorder=7, linespacing=1.2)
        text.set_gid(f"label:{lab.owner}")
    kind = "hydraulic schematic" if lay.buses else "schematic"
    fig.suptitle(f"{lay.name}: {kind} (plan view, front at the top)",
                 fontsize=10, y=1 - 0.12 / (fig.get_figheight()))
    if path:
        fig.savefig(path, dpi=150)
    return fig


def _draw_part(ax, part, line, patch, Rectangle) -> None:
    """One corner part: cylinder or strut (piston and rod), spring (zigzag), damper (tube and
    plunger) or bump stop (a block on a stalk)."""
    gid = f"part:{part.name}"
    left, bottom = part.x - CYL_W / 2, part.y - CYL_H / 2
    if part.kind in ("cylinder", "strut"):
        patch(Rectangle((left, bottom), CYL_W, CYL_H, fc="white", ec="black", lw=1.1,
                        zorder=3), gid)
        piston = part.y - CYL_H / 8 if part.kind == "cylinder" else part.y - CYL_H / 4
        line([left, left + CYL_W], [piston, piston], gid, color="black", lw=2.2, zorder=4)
        line([part.x, part.x], [piston, bottom - 0.3], gid, color="black", lw=1.6, zorder=4)
        for px, py in part.ports.values():
            line([px], [py], gid, marker="s", ms=2.5, color="black", zorder=5)
    elif part.kind == "spring":
        n = 7
        ys = [bottom + CYL_H * k / (n + 1) for k in range(n + 2)]
        xs = [part.x] + [part.x + (0.14 if k % 2 else -0.14) for k in range(1, n + 1)] + [part.x]
        line(xs, ys, gid, color="#444444", lw=1.1, zorder=3)
    elif part.kind == "damper":
        patch(Rectangle((part.x - 0.13, bottom), 0.26, CYL_H * 0.6, fc="white", ec="#444444",
                        lw=1.0, zorder=3), gid)
        line([part.x - 0.1, part.x + 0.1], [bottom + CYL_H * 0.45] * 2, gid, color="#444444",
             lw=1.8, zorder=4)
        line([part.x, part.x], [bottom + CYL_H * 0.45, bottom + CYL_H], gid, color="#444444",
             lw=1.1, zorder=4)
    else:  # bump stop
        patch(Rectangle((part.x - 0.15, part.y - 0.12), 0.3, 0.24, fc="#dddddd",
                        ec="#444444", lw=1.0, zorder=3), gid)
        line([part.x, part.x], [bottom, part.y - 0.12], gid, color="#444444", lw=1.1,
             zorder=3)
