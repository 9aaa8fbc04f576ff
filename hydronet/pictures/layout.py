"""Layout of a circuit's hydraulic schematic, read as an engineer reads a hydraulic diagram.

Plan view, front at the top. The parts of each corner stand side by side at their corner
(front row above, rear row below, left corners on the left): cylinders and struts nearest
the centre line, then the corner's springs, dampers and bump stops. Every net is a
horizontal bus in the band between the axles, only as long as its connections need; each
chamber drops to its net's bus with an orthogonal line (full-bore ``top`` chambers from the
cylinder's outer side, annuli ``bottom`` from its inner side, so a cylinder's two lines never
cross). Buses are stacked so that nets of the front corners lie high, those of the rear
corners low, and nets joined by a valve or pipe lie next to each other, which keeps risers
short and crossings few.

Accumulators, valves and pipes each stand in a column of their own, in one of three regions
(left of the car, between the left and right corners, right of the car) chosen from where
their nets connect, so that no bus reaches further than it must. A two-port joins its two
buses with a vertical line and sits in the gap just below the upper one; an accumulator
hangs in the gap below its bus. Each label is placed where it overlaps no other label, symbol
or line (net labels are searched along their bus). Connections are dots; lines that cross
without a dot are not connected. Nets joined by valves or pipes form one circuit (one fluid
volume) and share its colour; the legend says what each circuit does.

:func:`layout` returns plain geometry in drawing units (it uses matplotlib's font metrics
to size the labels, but draws nothing): the drawing is
:func:`hydronet.pictures.schematic.draw_schematic`, at :data:`SCALE` inch per unit.

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

import textwrap
from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.circuit.loader import Circuit
from hydronet.pictures.labels import (  # noqa: F401 - SCALE and Label, importable from here
    INK,
    SCALE,
    Box,
    Label,
    Space,
    text_extent,
)

CIRCUIT_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
                   "#e377c2", "#17becf", "#bcbd22", "#7f7f7f")
CYL_W, CYL_H, PITCH = 0.5, 1.3, 1.25   # part width, height, spacing (drawing units)
BUS_GAP = 0.56                         # spacing of buses (drawing units)
SYMBOL = 0.3                           # size of an accumulator, valve or pipe symbol
FONT = {"part": 6.5, "net": 6.0, "element": 6.0, "corner": 11.0, "legend": 7.0,
        "note": 6.0}                   # points
GREY = "#555555"


@dataclass
class Part:
    """A cylinder, strut, spring, damper or bump stop standing at its corner.

    Attributes
    ----------
    name : str
        Component name.
    kind : str
        Component type (``cylinder``, ``strut``, ``spring``, ``damper``, ``bump_stop``).
    corner : str
        ``FL``, ``FR``, ``RL`` or ``RR``.
    x, y : float
        Centre of the symbol (drawing units).
    ports : dict
        Port name (``top``, ``bottom``, ``chamber``) -> point on the outline where its line
        leaves (drawing units); empty for mechanical parts.
    """

    name: str
    kind: str
    corner: str
    x: float
    y: float
    ports: dict[str, tuple[float, float]] = field(default_factory=dict)

    @property
    def box(self) -> Box:
        """Extent of the symbol, its rod included (drawing units)."""
        return (self.x - CYL_W / 2, self.y - CYL_H / 2 - 0.3, self.x + CYL_W / 2,
                self.y + CYL_H / 2)


@dataclass
class Bus:
    """A net drawn as a horizontal line between the axles.

    Attributes
    ----------
    net : str
        Net name.
    circuit : int
        Index of its circuit (see :func:`circuits_of`).
    y : float
        Height of the line (drawing units).
    x0, x1 : float
        Left and right ends (drawing units).
    colour : str
        The circuit's colour.
    """

    net: str
    circuit: int
    y: float
    x0: float
    x1: float
    colour: str


@dataclass
class Element:
    """An accumulator (hanging from one bus) or a two-port (between two buses) in its column.

    Attributes
    ----------
    name, kind : str
        Component name and type (``accumulator``, ``valve``, ``pipe``).
    x, y : float
        Symbol centre (drawing units).
    nets : tuple of str
        The nets it joins (``a`` then ``b`` for a two-port).
    colour : str
        Its circuit's colour.
    direction : str or None
        For a valve whose curve is not the same both ways: ``"down"`` or ``"up"``, the way
        its ``a`` to ``b`` flow runs in the drawing; None otherwise.
    """

    name: str
    kind: str
    x: float
    y: float
    nets: tuple[str, ...]
    colour: str
    direction: str | None = None

    @property
    def box(self) -> Box:
        """Extent of the symbol (drawing units)."""
        h = SYMBOL / 2 + 0.02
        return (self.x - h, self.y - h, self.x + h, self.y + h)


@dataclass
class Wire:
    """An orthogonal line: a chamber to its bus, or a two-port's column between two buses.

    Attributes
    ----------
    points : list of (float, float)
        Polyline vertices (drawing units).
    colour : str
        The circuit's colour.
    dot : (float, float) or None
        Junction dot on a bus (drawing units), if any.
    owner : str
        What the line belongs to: ``net:NAME`` for a chamber's line, ``part:NAME`` for a
        two-port's column or an accumulator's stub.
    """

    points: list[tuple[float, float]]
    colour: str
    dot: tuple[float, float] | None = None
    owner: str = ""


@dataclass
class Bar:
    """An anti-roll bar drawn as a dashed polyline between its two corners."""

    name: str
    points: list[tuple[float, float]]


@dataclass
class Layout:
    """Plain geometry of a circuit's schematic, in drawing units (see the module docstring).

    Attributes
    ----------
    name : str
        Circuit name.
    parts : list of Part
    buses : list of Bus
    elements : list of Element
        Accumulators, valves and pipes.
    wires : list of Wire
    labels : list of Label
        Every text of the drawing, the legend included.
    bars : list of Bar
    swatches : list of (str, float, float, float)
        Legend colour lines as (colour, x0, x1, y).
    extent : tuple of float
        ``(x0, x1, y0, y1)`` of the whole drawing.
    circuits : dict
        Net -> circuit index.
    body : tuple of float
        ``(x0, x1, y0, y1)`` of the vehicle outline.
    """

    name: str
    parts: list[Part]
    buses: list[Bus]
    elements: list[Element]
    wires: list[Wire]
    labels: list[Label]
    bars: list[Bar]
    swatches: list[tuple[str, float, float, float]]
    extent: tuple[float, float, float, float]
    circuits: dict[str, int]
    body: tuple[float, float, float, float]


def circuits_of(circuit: Circuit) -> dict[str, int]:
    """Net -> circuit index: nets joined by valves or pipes, numbered in file order.

    Parameters
    ----------
    circuit : Circuit
        The loaded circuit.

    Returns
    -------
    dict of str to int
        Every net's circuit index, 0 for the circuit of the first net in the file.
    """
    g = nx.Graph()
    g.add_nodes_from(circuit.network.nets)
    g.add_edges_from((a, b) for _, a, b in circuit.network.two_ports)
    order = list(circuit.network.nets)
    groups = sorted(nx.connected_components(g), key=lambda c: min(order.index(n) for n in c))
    return {n: k for k, group in enumerate(groups) for n in group}


def is_asymmetric(valve) -> bool:
    """Whether a valve's pressure drop differs between ``a`` to ``b`` and ``b`` to ``a``.

    Parameters
    ----------
    valve : hydronet.circuit.components.valve.Valve

    Returns
    -------
    bool
        True when ``dp(q) != -dp(-q)`` at some flow of its table (or up to 1 L/s).
    """
    if valve.type_name != "valve":
        return False
    flows = np.abs(np.asarray(valve.values.get("flow", [1e-3]), float))
    q = np.linspace(0.0, float(flows.max()) or 1e-3, 41)[1:]
    up, down = valve.pressure_drop(q), valve.pressure_drop(-q)
    return bool(np.any(np.abs(up + down) > 1e-6 * np.maximum(np.abs(up), np.abs(down))))


def _bus_order(circuit: Circuit, circuits: dict[str, int]) -> list[str]:
    """Nets from the top of the band down: front nets high, rear nets low, a circuit's nets
    together and, inside it, nets joined by a two-port next to each other."""
    net = circuit.network
    order = list(net.nets)
    comps = circuit.components
    front: dict[str, list[float]] = {n: [] for n in order}
    for key, n in net.net_of.items():
        comp = comps[key.split(".")[0]]
        if comp.type_name in ("cylinder", "strut"):
            front[n].append(1.0 if comp.values["corner"].startswith("F") else -1.0)
    g = nx.Graph()
    g.add_nodes_from(order)
    g.add_edges_from((a, b) for _, a, b in net.two_ports)
    height = {n: float(np.mean(v)) if v else None for n, v in front.items()}
    for _ in range(len(order)):           # nets with no chamber take their neighbours' mean
        for n in order:
            if height[n] is None:
                known = [height[m] for m in g[n] if height[m] is not None]
                height[n] = float(np.mean(known)) if known else None
    height = {n: (h if h is not None else 0.0) for n, h in height.items()}
    groups: dict[int, list[str]] = {}
    for n in order:
        groups.setdefault(circuits[n], []).append(n)
    mean = {k: float(np.mean([height[n] for n in v])) for k, v in groups.items()}
    out: list[str] = []
    for k in sorted(groups, key=lambda k: (-mean[k], k)):
        nets = groups[k]
        start = max(nets, key=lambda n: (height[n], len(front[n]), -order.index(n)))
        seen: list[str] = []

        def visit(n: str) -> None:
            seen.append(n)
            for m in sorted(g[n], key=lambda m: (-height[m], order.index(m))):
                if m not in seen:
                    visit(m)

        visit(start)
        out += seen
    return out


def _mechanical_text(comp, corner: str) -> str:
    v = comp.values
    if comp.type_name == "spring":
        return f"{v['rate'] / 1e3:g} kN/m" if "rate" in v else "table"
    if comp.type_name == "damper":
        return f"{v['coefficient'] / 1e3:g} kN s/m" if "coefficient" in v else "table"
    if comp.type_name == "bump_stop":
        return f"stop at {v['bump_clearance'] * 1e3:g} mm"
    return ""


def _value_text(comp) -> str:
    """Bores, gas volumes and precharges, written beside a part with ``values``."""
    v = comp.values
    if comp.type_name == "cylinder":
        return f"\u00d8{v['bore'] * 1e3:.3g}/{v['rod'] * 1e3:.3g} mm"
    if comp.type_name == "strut":
        return f"\u00d8{v['bore'] * 1e3:.3g} mm"
    if comp.type_name == "accumulator":
        return f"{v['volume'] * 1e3:.3g} L, {v['precharge'] / 1e6:.3g} MPa"
    if comp.type_name == "pipe":
        return f"{v['length']:.3g} m \u00d7 \u00d8{v['diameter'] * 1e3:.3g} mm"
    return ""


def layout(circuit: Circuit, values: bool = False, roles=None) -> Layout:
    """Geometry of the schematic of ``circuit`` (see the module docstring).

    Parameters
    ----------
    circuit : Circuit
        The loaded circuit.
    values : bool
        Write bores, gas volumes, precharges and pipe sizes beside the parts.
    roles : list of hydronet.statics.roles.CircuitRole, optional
        What each circuit does, for the legend (computed from the circuit when omitted).

    Returns
    -------
    Layout
        Positions in drawing units (a cylinder is 0.5 wide and 1.3 high), no matplotlib
        figure.
    """
    net = circuit.network
    comps = circuit.components
    circuits = circuits_of(circuit)
    colour = {n: CIRCUIT_COLOURS[c % len(CIRCUIT_COLOURS)] for n, c in circuits.items()}
    if roles is None:
        from hydronet.statics.model import SuspensionModel
        from hydronet.statics.roles import circuit_roles
        roles = circuit_roles(SuspensionModel(circuit))
    # -- parts at the corners: hydraulic ones nearest the centre line ------------------------
    per_corner: dict[str, list] = {}
    for c in CORNERS:
        hyd = sorted((p for p in comps.values() if p.type_name in ("cylinder", "strut")
                      and p.values["corner"] == c), key=lambda p: p.name)
        mech = [p for p in comps.values() if not p.hydraulic and p.type_name != "antiroll_bar"
                and c in p.values.get("corners", ())]
        per_corner[c] = hyd + mech
    slots = {side: max(1, *(len(per_corner[c]) for c in CORNERS if c[1] == side))
             for side in "LR"}
    # -- buses, top to bottom ----------------------------------------------------------------
    nets = _bus_order(circuit, circuits)
    y_rear = 0.0
    y_low = y_rear + CYL_H / 2 + 0.45 + BUS_GAP
    bus_y = {n: y_low + (len(nets) - 1 - k) * BUS_GAP for k, n in enumerate(nets)}
    y_front = y_low + max(len(nets) - 1, 0) * BUS_GAP + 0.75 + CYL_H / 2 + 0.3
    # -- regions of the accumulators and two-ports -------------------------------------------
    side_of: dict[str, list[float]] = {n: [] for n in nets}
    for key, n in net.net_of.items():
        comp = comps[key.split(".")[0]]
        if comp.type_name in ("cylinder", "strut"):
            side_of[n].append(-1.0 if comp.values["corner"].endswith("L") else 1.0)
    items = [(p, (a, b)) for p, a, b in net.two_ports]
    items += [(comps[k.split(".")[0]], (n,)) for n in nets for k in net.nets[n]
              if comps[k.split(".")[0]].type_name == "accumulator"]
    region: dict[str, str] = {}
    pending = list(items)
    while pending:
        placed = False
        for comp, joined in list(pending):
            known = [float(np.mean(side_of[m])) for m in joined if side_of[m]]
            if not known and any(region.values()) and len(pending) < len(items):
                continue
            s = float(np.mean(known)) if known else 0.0
            region[comp.name] = "L" if s < -1 / 3 else "R" if s > 1 / 3 else "C"
            for m in joined:
                side_of[m].append({"L": -1.0, "C": 0.0, "R": 1.0}[region[comp.name]])
            pending.remove((comp, joined))
            placed = True
        if not placed:   # nets reachable from no chamber: the centre
            comp, joined = pending.pop(0)
            region[comp.name] = "C"
            for m in joined:
                side_of[m].append(0.0)
    level = {n: k for k, n in enumerate(nets)}

    def element_text(comp, joined) -> str:
        text = comp.name
        if is_asymmetric(comp):
            a, b = joined
            text += f", a\u2192b {'↓' if level[a] < level[b] else '↑'}"
        extra = _value_text(comp) if values else ""
        return text + (f"\n{extra}" if extra else "")

    def cell(comp, joined) -> float:   # width of a column: symbol, gap, label
        w, _ = text_extent(element_text(comp, joined), FONT["element"])
        return SYMBOL + 0.12 + w + 0.3

    def column_order(names):
        key = {comp.name: (circuits[joined[0]], min(level[m] for m in joined),
                           comp.type_name == "accumulator")
               for comp, joined in items}
        return sorted(names, key=lambda t: key[t[0].name])

    def span(comp, joined) -> tuple[float, float]:   # the heights an element occupies
        ys = [bus_y[m] for m in joined]
        return (min(ys) - (BUS_GAP if len(joined) == 1 else 0.0), max(ys))

    def columns(region_items) -> list[list]:
        """Elements sharing a column where their heights are a bus gap apart."""
        out: list[list] = []
        for t in column_order(region_items):
            lo, hi = span(*t)
            for col in out:
                if all(hi < span(*u)[0] - 0.5 * BUS_GAP or lo > span(*u)[1] + 0.5 * BUS_GAP
                       for u in col):
                    col.append(t)
                    break
            else:
                out.append([t])
        return out

    cols = {r: columns([t for t in items if region[t[0].name] == r]) for r in "LCR"}

    def width(col) -> float:
        return max(cell(*t) for t in col)

    # -- horizontal positions: left parts, centre columns, right parts, right columns -------
    riser = CYL_W / 2 + 0.3
    x_left_inner = 0.0
    centre = sum(width(c) for c in cols["C"])
    x_centre0 = x_left_inner + riser + 0.35
    x_right_inner = max(x_left_inner + 3.45, x_centre0 + centre + 0.35 + riser)
    x_slot = {"L": [x_left_inner - k * PITCH for k in range(slots["L"])],
              "R": [x_right_inner + k * PITCH for k in range(slots["R"])]}
    column_x: dict[str, float] = {}
    x = x_centre0
    for col in cols["C"]:
        for comp, _ in col:
            column_x[comp.name] = x + SYMBOL / 2
        x += width(col)
    x = x_slot["L"][-1] - riser - 0.35
    for col in cols["L"]:          # from the car outward
        x -= width(col)
        for comp, _ in col:
            column_x[comp.name] = x + SYMBOL / 2
    x_left_edge = min([x, x_slot["L"][-1] - CYL_W / 2])
    x = x_slot["R"][-1] + riser + 0.35
    for col in cols["R"]:
        for comp, _ in col:
            column_x[comp.name] = x + SYMBOL / 2
        x += width(col)
    x_right_edge = max(x, x_slot["R"][-1] + CYL_W / 2)
    space = Space()
    labels: list[Label] = []
    # -- parts and their risers --------------------------------------------------------------
    parts, wires = [], []
    xs: dict[str, list[float]] = {n: [] for n in nets}
    net_of = net.net_of
    for corner, members_c in per_corner.items():
        left = corner.endswith("L")
        front = corner.startswith("F")
        y = y_front if front else y_rear
        for k, comp in enumerate(members_c):
            x = x_slot[corner[1]][k]
            part = Part(comp.name, comp.type_name, corner, x, y)
            outer = -1 if left else 1
            ports = {"cylinder": ("top", "bottom"), "strut": ("chamber",)}.get(comp.type_name, ())
            for port in ports:
                side = outer if port in ("top", "chamber") else -outer
                py = y if comp.type_name == "strut" else \
                    y + (CYL_H / 4 if port == "top" else -CYL_H / 4)
                # front and rear rows drop at different offsets, so a front line going down
                # and a rear line going up in the same column never overlap
                exit_x = x + side * (CYL_W / 2 + (0.14 if front else 0.3))
                part.ports[port] = (x + side * CYL_W / 2, py)
                key = f"{comp.name}.{port}"
                if key in net_of:
                    n = net_of[key]
                    wire = Wire([(x + side * CYL_W / 2, py), (exit_x, py), (exit_x, bus_y[n])],
                                colour[n], (exit_x, bus_y[n]), f"net:{n}")
                    wires.append(wire)
                    space.add_line(wire.points, wire.owner)
                    xs[n].append(exit_x)
            parts.append(part)
            space.add_box(part.box, f"part:{comp.name}")
            text = comp.name
            extra = _mechanical_text(comp, corner) or (_value_text(comp) if values else "")
            if extra:
                text += "\n" + extra
            if front:
                lab = Label(text, x, y + CYL_H / 2 + 0.06, FONT["part"], "center", "bottom",
                            owner=f"part:{comp.name}")
            else:
                lab = Label(text, x, y - CYL_H / 2 - 0.36, FONT["part"], "center", "top",
                            owner=f"part:{comp.name}")
            labels.append(lab)
            space.add_box(lab.box, "label")
    # -- accumulators and two-ports -------------------------------------------------------------
    elements = []
    for comp, joined in items:
        x = column_x[comp.name]
        if comp.type_name == "accumulator":
            (n,) = joined
            y = bus_y[n] - BUS_GAP / 2
            el = Element(comp.name, "accumulator", x, y, joined, colour[n])
            stub = Wire([(x, bus_y[n]), (x, y + SYMBOL / 2)], colour[n], (x, bus_y[n]),
                        f"part:{comp.name}")
        else:
            a, b = joined
            top, bottom = sorted(joined, key=lambda m: -bus_y[m])
            y = bus_y[top] - BUS_GAP / 2
            direction = ("down" if bus_y[a] > bus_y[b] else "up") if is_asymmetric(comp) \
                else None
            el = Element(comp.name, comp.type_name, x, y, joined, colour[a], direction)
            stub = Wire([(x, bus_y[top]), (x, bus_y[bottom])], colour[a], None,
                        f"part:{comp.name}")
            wires.append(Wire([(x, bus_y[bottom])], colour[a], (x, bus_y[bottom]),
                              f"part:{comp.name}"))
            stub.dot = (x, bus_y[top])
        elements.append(el)
        wires.append(stub)
        space.add_line(stub.points, stub.owner)
        space.add_box(el.box, f"part:{comp.name}")
        for m in joined:
            xs[m].append(x)
        lab = Label(element_text(comp, joined), x + SYMBOL / 2 + 0.12, y, FONT["element"],
                    "left", "center", el.colour, owner=f"part:{comp.name}")
        labels.append(lab)
        space.add_box(lab.box, "label")
    buses = []
    for n in nets:
        x0, x1 = (min(xs[n]), max(xs[n])) if xs[n] else (x_centre0, x_centre0 + 1.0)
        bus = Bus(n, circuits[n], bus_y[n], x0, x1, colour[n])
        buses.append(bus)
        space.add_line([(x0, bus.y), (x1, bus.y)], f"net:{n}")
    # -- net labels, searched along their bus ----------------------------------------------------
    for bus in buses:
        labels.append(_net_label(bus, space))
    # -- corners, bars, the outline and the front arrow ---------------------------------------
    x_body0 = min(x_left_edge, x_slot["L"][-1] - CYL_W / 2) - 0.3
    x_body1 = max(x_right_edge, x_slot["R"][-1] + CYL_W / 2) + 0.3
    for corner in CORNERS:
        y = y_front if corner.startswith("F") else y_rear
        if corner.endswith("L"):
            lab = Label(corner, x_slot["L"][-1] - CYL_W / 2 - 0.3, y, FONT["corner"], "right",
                        "center", "#333333", "bold", f"corner:{corner}")
        else:
            lab = Label(corner, x_slot["R"][-1] + CYL_W / 2 + 0.3, y, FONT["corner"], "left",
                        "center", "#333333", "bold", f"corner:{corner}")
        labels.append(lab)
        space.add_box(lab.box, "label")
        x_body0 = min(x_body0, lab.box[0] - 0.2)
        x_body1 = max(x_body1, lab.box[2] + 0.2)
    top = max([y_front + CYL_H / 2] + [l.box[3] for l in labels])
    bottom = min([y_rear - CYL_H / 2 - 0.3] + [l.box[1] for l in labels])
    bars = []
    for comp in comps.values():
        if comp.type_name != "antiroll_bar":
            continue
        a, b = comp.values["corners"]
        text = f"{comp.name} (anti-roll bar, {comp.values['rate'] / 1e3:g} kN m/rad)"
        _, h = text_extent(text, FONT["note"])
        if a[0] == b[0] == "F":
            yb = top + 0.2
            top = yb + h + 0.15
            label = Label(text, (x_slot["L"][0] + x_slot["R"][0]) / 2, yb + 0.06, FONT["note"],
                          "center", "bottom", GREY, owner=f"bar:{comp.name}")
        elif a[0] == b[0] == "R":
            yb = bottom - 0.2
            bottom = yb - h - 0.15
            label = Label(text, (x_slot["L"][0] + x_slot["R"][0]) / 2, yb - 0.06, FONT["note"],
                          "center", "top", GREY, owner=f"bar:{comp.name}")
        else:   # a bar across the axles runs round the left of the drawing
            yb = None
        if yb is not None:
            points = [(x_slot["L"][-1], yb), (x_slot["R"][-1], yb)]
        else:
            xm = x_body0 - 0.3
            x_body0 = xm - 0.3
            ya = y_front if a[0] == "F" else y_rear
            yz = y_front if b[0] == "F" else y_rear
            xa = x_slot[a[1]][-1] + (-1 if a[1] == "L" else 1) * (CYL_W / 2 + 0.15)
            xb = x_slot[b[1]][-1] + (-1 if b[1] == "L" else 1) * (CYL_W / 2 + 0.15)
            points = [(xa, ya), (xm, ya), (xm, yz), (xb, yz)]
            label = Label(text, xm - 0.08, (ya + yz) / 2, FONT["note"], "right", "center",
                          GREY, owner=f"bar:{comp.name}")
            x_body0 = min(x_body0, label.box[0] - 0.2)
        bars.append(Bar(comp.name, points))
        labels.append(label)
    front = Label("\u2191 front", (x_slot["L"][0] + x_slot["R"][0]) / 2, top + 0.15,
                  FONT["legend"], "center", "bottom", GREY, owner="front")
    labels.append(front)
    body = (x_body0, x_body1, bottom - 0.2, front.box[1] - 0.1)
    # -- legend: what each circuit does -------------------------------------------------------
    swatches: list[tuple[str, float, float, float]] = []
    y = body[2] - 0.35
    width_chars = max(40, int((x_body1 - x_body0) / text_extent("m", FONT["legend"])[0]))
    by_net = {n: r for r in roles for n in r.nets}
    seen = set()
    for bus in buses:
        k = bus.circuit
        if k in seen:
            continue
        seen.add(k)
        own = [n for n in net.nets if circuits[n] == k]
        role = by_net.get(own[0])
        name = f"circuit {role.volume}" if role else f"circuit {k + 1}"
        words = role.words() if role else ""
        text = f"{name}: {words} (nets {', '.join(own)})"
        lines = textwrap.wrap(text, width_chars)
        lab = Label("\n".join(lines), x_body0 + 0.75, y, FONT["legend"], "left", "top",
                    INK, owner="legend")
        labels.append(lab)
        swatches.append((bus.colour, x_body0 + 0.1, x_body0 + 0.6,
                         y - text_extent("A", FONT["legend"])[1] / 2))
        y = lab.box[1] - 0.08
    notes = []
    if roles:
        notes.append("Shares of each circuit's stiffness over the unit corner patterns "
                     "(bounce +1 +1 +1 +1, roll +1 \u22121 +1 \u22121, pitch +1 +1 \u22121 "
                     "\u22121, warp +1 \u22121 \u22121 +1 at FL FR RL RR).")
    if any(e.direction for e in elements):
        notes.append("a\u2192b \u2193 / \u2191: the direction of a valve's a-to-b flow, "
                     "shown where its curve differs between the two directions.")
    if buses:
        notes.append("Dots join a line to a bus; lines that cross without a dot are not "
                     "connected.")
    for note in notes:
        lab = Label("\n".join(textwrap.wrap(note, width_chars + 10)), x_body0 + 0.1, y,
                    FONT["note"], "left", "top", GREY, owner="legend")
        labels.append(lab)
        y = lab.box[1] - 0.06
    extent = (min(body[0], min(l.box[0] for l in labels)) - 0.2,
              max(body[1], max(l.box[2] for l in labels)) + 0.2,
              y - 0.15, max(body[3], front.box[3]) + 0.2)
    return Layout(circuit.name, parts, buses, elements, wires, labels, bars, swatches,
                  extent, {n: circuits[n] for n in nets}, body)


def _net_label(bus: Bus, space: Space) -> Label:
    """The net's name on its bus where it touches nothing else: along the bus above the
    line, then below it, then beyond either end."""
    owner = f"net:{bus.net}"
    w, _ = text_extent(bus.net, FONT["net"])
    candidates = []
    steps = max(1, int((bus.x1 - bus.x0 - w) / 0.12))
    for va, dy in (("bottom", 0.04), ("top", -0.04)):
        for k in range(steps + 1):
            candidates.append(Label(bus.net, bus.x0 + 0.12 + k * 0.12, bus.y + dy,
                                    FONT["net"], "left", va, bus.colour, owner=owner))
    candidates += [Label(bus.net, bus.x0 - 0.12, bus.y, FONT["net"], "right", "center",
                         bus.colour, owner=owner),
                   Label(bus.net, bus.x1 + 0.12, bus.y, FONT["net"], "left", "center",
                         bus.colour, owner=owner)]
    for lab in candidates:
        if space.free(lab.box, owner):
            space.add_box(lab.box, "label")
            return lab
    lab = candidates[0]
    space.add_box(lab.box, "label")
    return lab
