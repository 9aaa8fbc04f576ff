"""Layout of a circuit's hydraulic schematic, read as an engineer reads a hydraulic diagram.

Plan view, front at the top: the cylinders and struts of each corner stand side by side at
their corner (front row above, rear row below, left corners on the left). Every net is a
horizontal bus in the band between the axles; each chamber drops to its net's bus with an
orthogonal line (full-bore ``top`` chambers from the cylinder's outer side, annuli
``bottom`` from its inner side, so a cylinder's two lines never cross). Accumulators sit on
the left, above the left end of their bus (lower buses further left, so no bus runs through
another's accumulator); valves and pipes stand in columns on the right, joining their two
buses vertically. Connections are dots; lines that cross without a dot are not connected.
Nets joined by valves or pipes form one circuit and share its colour.

:func:`layout` returns plain geometry (no matplotlib): the drawing is
:func:`hydronet.pictures.schematic.draw_schematic`.

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx

from hydronet.circuit.loader import Circuit

CIRCUIT_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
                   "#e377c2", "#17becf", "#bcbd22", "#7f7f7f")
CYL_W, CYL_H, PITCH = 0.5, 1.3, 1.25   # cylinder width, height, spacing (drawing units)
BUS_GAP, COLUMN = 0.42, 0.75           # spacing of buses and of right/left columns


@dataclass
class Cylinder:
    """A cylinder or strut standing at its corner.

    Attributes
    ----------
    name : str
        Component name.
    kind : {"cylinder", "strut"}
        Component type.
    corner : str
        ``FL``, ``FR``, ``RL`` or ``RR``.
    x, y : float
        Centre of the symbol (drawing units).
    ports : dict
        Port name (``top``, ``bottom``, ``chamber``) -> point on the outline where its line
        leaves (drawing units).
    """

    name: str
    kind: str               # cylinder or strut
    corner: str
    x: float                # centre
    y: float                # centre
    ports: dict[str, tuple[float, float]] = field(default_factory=dict)  # port -> exit point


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
    """An accumulator (on one bus) or a two-port (between two buses) at column ``x``."""

    name: str
    kind: str               # accumulator, valve, pipe
    x: float
    y: float                # symbol centre
    nets: tuple[str, ...]
    colour: str
    text: str = ""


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
    """

    points: list[tuple[float, float]]
    colour: str
    dot: tuple[float, float] | None = None   # junction on a bus


@dataclass
class Layout:
    """Plain geometry of a circuit's schematic, in drawing units (see the module docstring).

    Attributes
    ----------
    name : str
        Circuit name.
    cylinders : list of Cylinder
    buses : list of Bus
    elements : list of Element
        Accumulators, valves and pipes.
    wires : list of Wire
    corners : dict
        Corner -> position of its label.
    mechanical : dict
        Corner -> text lines of its springs, dampers and bump stops.
    bars : list of (str, str, str)
        Anti-roll bars as (name, corner, corner).
    extent : tuple of float
        ``(x0, x1, y0, y1)`` of the whole drawing.
    circuits : dict
        Net -> circuit index.
    body : tuple of float
        ``(x0, x1, y0, y1)`` of the vehicle outline.
    """

    name: str
    cylinders: list[Cylinder]
    buses: list[Bus]
    elements: list[Element]
    wires: list[Wire]
    corners: dict[str, tuple[float, float]]       # label positions
    mechanical: dict[str, list[str]]              # corner -> text lines
    bars: list[tuple[str, str, str]]              # (name, corner, corner)
    extent: tuple[float, float, float, float]     # x0, x1, y0, y1
    circuits: dict[str, int]
    body: tuple[float, float, float, float]       # the vehicle outline x0, x1, y0, y1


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


def layout(circuit: Circuit) -> Layout:
    """Geometry of the schematic of ``circuit`` (see the module docstring).

    Parameters
    ----------
    circuit : Circuit
        The loaded circuit.

    Returns
    -------
    Layout
        Positions in drawing units (a cylinder is 0.5 wide and 1.3 high), no matplotlib.
    """
    net = circuit.network
    comps = circuit.components
    circuits = circuits_of(circuit)
    colour = {n: CIRCUIT_COLOURS[c % len(CIRCUIT_COLOURS)] for n, c in circuits.items()}
    per_corner = {c: [comp for comp in comps.values()
                      if comp.type_name in ("cylinder", "strut") and comp.values["corner"] == c]
                  for c in ("FL", "FR", "RL", "RR")}
    width = max(2, max(len(v) for v in per_corner.values())) * PITCH
    gap = 2.2  # between the left and right halves
    x_left = [width - PITCH / 2 - k * PITCH for k in range(8)]          # outward from centre
    x_right = [width + gap + PITCH / 2 + k * PITCH for k in range(8)]
    nets = sorted(net.nets, key=lambda n: (circuits[n], list(net.nets).index(n)))
    band = max(1, len(nets)) * BUS_GAP
    y_rear = 0.0
    y_bus0 = y_rear + CYL_H / 2 + 0.6
    y_front = y_bus0 + band + 0.6 + CYL_H / 2
    bus_y = {n: y_bus0 + band - (k + 0.5) * BUS_GAP for k, n in enumerate(nets)}
    cylinders, wires = [], []
    net_of = net.net_of
    xs: dict[str, list[float]] = {n: [] for n in nets}
    for corner, members in per_corner.items():
        left = corner.endswith("L")
        y = y_front if corner.startswith("F") else y_rear
        for k, comp in enumerate(sorted(members, key=lambda c: c.name)):
            x = (x_left if left else x_right)[k]
            cyl = Cylinder(comp.name, comp.type_name, corner, x, y)
            outer = -1 if left else 1  # outer side of the vehicle
            ports = ("top", "bottom") if comp.type_name == "cylinder" else ("chamber",)
            for port in ports:
                side = outer if port in ("top", "chamber") else -outer
                py = y + (CYL_H / 4 if port in ("top", "chamber") else -CYL_H / 4)
                if comp.type_name == "strut":
                    py = y
                # front and rear rows drop at different offsets, so a front line going down
                # and a rear line going up in the same column never overlap
                exit_x = x + side * (CYL_W / 2 + (0.14 if corner.startswith("F") else 0.3))
                cyl.ports[port] = (x + side * CYL_W / 2, py)
                key = f"{comp.name}.{port}"
                if key in net_of:
                    n = net_of[key]
                    by = bus_y[n]
                    wires.append(Wire([(x + side * CYL_W / 2, py), (exit_x, py), (exit_x, by)],
                                      colour[n], (exit_x, by)))
                    xs[n].append(exit_x)
            cylinders.append(cyl)
    most = max(1, max(len(v) for v in per_corner.values()))
    x_min = x_left[most - 1] - 1.0
    x_max = x_right[most - 1] + 1.0
    elements = []
    accumulators = [(n, comps[p.split(".")[0]]) for n in nets for p in net.nets[n]
                    if comps[p.split(".")[0]].type_name == "accumulator"]
    # accumulators: lower buses further left, symbol above the bus's left end
    for k, (n, acc) in enumerate(sorted(accumulators, key=lambda t: -bus_y[t[0]])):
        x = x_min - 0.4 - k * COLUMN
        elements.append(Element(acc.name, "accumulator", x, bus_y[n] + 0.22, (n,), colour[n]))
        xs[n].append(x)
    for k, (comp, a, b) in enumerate(net.two_ports):
        x = x_max + 0.4 + k * COLUMN
        top, bottom = sorted((a, b), key=lambda m: -bus_y[m])
        # the symbol sits just below the upper bus, between two buses, never on a third
        elements.append(Element(comp.name, comp.type_name, x, bus_y[top] - BUS_GAP / 2,
                                (a, b), colour[a]))
        for m in (a, b):
            xs[m].append(x)
        wires.append(Wire([(x, bus_y[top]), (x, bus_y[bottom])], colour[a]))
    buses = [Bus(n, circuits[n], bus_y[n], min(xs[n], default=0.0), max(xs[n], default=0.0),
                 colour[n]) for n in nets]
    mechanical: dict[str, list[str]] = {c: [] for c in per_corner}
    bars = []
    for comp in comps.values():
        if comp.type_name == "antiroll_bar":
            a, b = comp.values["corners"]
            bars.append((comp.name, a, b))
        elif "corners" in comp.values and not comp.hydraulic:
            for c in comp.values["corners"]:
                mechanical[c].append(_mechanical_text(comp))
    lift = CYL_H / 2 + 0.75  # corner labels beyond the cylinder names
    corners = {"FL": (x_min + 0.3, y_front + lift), "FR": (x_max - 0.3, y_front + lift),
               "RL": (x_min + 0.3, y_rear - lift), "RR": (x_max - 0.3, y_rear - lift)}
    n_acc, n_two = len(accumulators), len(net.two_ports)
    text = 0.28 * max([len(v) for v in mechanical.values()] + [0])
    extent = (x_min - 0.6 - n_acc * COLUMN, x_max + 0.6 + n_two * COLUMN,
              y_rear - lift - 0.6 - text, y_front + lift + 0.6 + text)
    body = (x_min + 0.4, x_max - 0.4, y_rear - CYL_H / 2 - 0.25, y_front + CYL_H / 2 + 0.25)
    return Layout(circuit.name, cylinders, buses, elements, wires, corners, mechanical, bars,
                  extent, {n: circuits[n] for n in nets}, body)


def _mechanical_text(comp) -> str:
    v = comp.values
    if comp.type_name == "spring":
        return f"{comp.name}: " + (f"{v['rate'] / 1e3:g} kN/m" if "rate" in v else "table")
    if comp.type_name == "damper":
        return f"{comp.name}: " + (f"{v['coefficient'] / 1e3:g} kN s/m" if "coefficient" in v
                                   else "table")
    if comp.type_name == "bump_stop":
        return f"{comp.name}: stop at {v['bump_clearance'] * 1e3:g} mm"
    return comp.name
