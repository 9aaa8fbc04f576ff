"""The circuit as the canvas shows it: nodes with ports, and the lines between them.

Every component is a node; a hydraulic component's ports (a cylinder's ``top`` and
``bottom``, a strut's ``chamber``, an accumulator's ``port``, a valve's or pipe's ``a`` and
``b``) are its handles. Every net is a node too, with one handle that takes any number of
ports; a port in a net is a line from the port to the net, whose id is the port
(``cyl_FL.top``), since a port is in one net at most. Positions are those of
``hydronet draw`` (:func:`hydronet.pictures.layout.layout`, plan view, front at the top):
cylinders, struts, springs and dampers at their corners, each net at the middle of its bus,
accumulators, valves and pipes where the schematic puts them. Nets of one circuit (one
fluid volume) share the schematic's colour.

Nothing here depends on the web framework: the nodes and edges are plain dictionaries in
React Flow's shape.

Stage: editor; may import the stages below.
"""
from __future__ import annotations

from hydronet.circuit.components import REGISTRY
from hydronet.editor.document import CircuitDocument

PIXELS = (130.0, 200.0)
"""Canvas pixels per unit of the schematic's drawing, across and down (the nodes are
taller, for their labels, than the schematic's symbols)."""

NET = "net"
"""Node type of a net."""

NET_HANDLE = "port"
"""The one handle of a net node."""

NET_ID = "net:"
"""Prefix of a net node's id (a net may share its name with a component)."""


def node_id(name: str, kind: str = "component") -> str:
    """The canvas id of a component (its name) or a net (``net:`` and its name).

    Parameters
    ----------
    name : str
    kind : {"component", "net"}

    Returns
    -------
    str
    """
    return NET_ID + name if kind == "net" else name


def parse_id(node: str) -> tuple[str, str]:
    """``(kind, name)`` of a canvas id (see :func:`node_id`).

    Parameters
    ----------
    node : str

    Returns
    -------
    (str, str)
    """
    return ("net", node[len(NET_ID):]) if node.startswith(NET_ID) else ("component", node)

GREY = "#7f7f7f"


def node_types() -> dict[str, dict]:
    """React Flow node types: one per component type (its ports as handles) and the net.

    Returns
    -------
    dict
        Type name -> ``{"type", "label", "inputs", "outputs"}``.
    """
    out = {name: {"type": name, "label": name.replace("_", " "), "inputs": [],
                  "outputs": [{"id": p, "label": p} for p in cls.ports]}
           for name, cls in REGISTRY.items()}
    out[NET] = {"type": NET, "label": NET, "inputs": [{"id": NET_HANDLE}],
                "outputs": []}
    return out


def schematic_positions(doc: CircuitDocument) -> tuple[dict[str, tuple[float, float]],
                                                        dict[str, str]]:
    """Where ``hydronet draw`` puts each component and net, and each net's colour.

    Parameters
    ----------
    doc : CircuitDocument

    Returns
    -------
    (dict, dict)
        Node id (:func:`node_id`) -> canvas position (px, y down), and node id -> colour;
        both empty when the circuit does not load (nothing to lay out).
    """
    import warnings

    from hydronet.errors import HydronetError
    from hydronet.pictures.layout import layout
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            drawing = layout(doc.circuit())
    except HydronetError:
        return {}, {}
    x0, _, _, y1 = drawing.extent
    place = lambda x, y: (round((x - x0) * PIXELS[0], 1), round((y1 - y) * PIXELS[1], 1))  # noqa
    positions: dict[str, tuple[float, float]] = {}
    colours: dict[str, str] = {}
    for part in drawing.parts:
        positions.setdefault(part.name, place(part.x, part.y))
    for bus in drawing.buses:
        positions[node_id(bus.net, "net")] = place((bus.x0 + bus.x1) / 2, bus.y)
        colours[node_id(bus.net, "net")] = bus.colour
    for element in drawing.elements:
        positions[element.name] = place(element.x, element.y)
        colours[element.name] = element.colour
    return positions, colours


CANVAS = (900.0, 640.0)
"""The canvas size (px) the editor plans its view for: the page's canvas is at least this."""

NODE = (175.0, 64.0)
"""A node's footprint on the canvas (px), with room around it."""


def fit_viewport(positions: dict[str, tuple[float, float]]) -> dict[str, float]:
    """The view (pan and zoom) that shows every node on a canvas of :data:`CANVAS`.

    Parameters
    ----------
    positions : dict
        Name -> node position (px).

    Returns
    -------
    dict
        React Flow's viewport: ``x``, ``y`` (px) and ``zoom``.
    """
    if not positions:
        return {"x": 0.0, "y": 0.0, "zoom": 1.0}
    xs = [p[0] for p in positions.values()]
    ys = [p[1] for p in positions.values()]
    x0, x1 = min(xs) - 20, max(xs) + NODE[0] + 20
    y0, y1 = min(ys) - 20, max(ys) + NODE[1] + 20
    zoom = max(0.2, min(CANVAS[0] / (x1 - x0), CANVAS[1] / (y1 - y0), 1.25))
    return {"x": (CANVAS[0] - (x1 - x0) * zoom) / 2 - x0 * zoom,
            "y": (CANVAS[1] - (y1 - y0) * zoom) / 2 - y0 * zoom, "zoom": zoom}


def free_position(taken: list[tuple[float, float]],
                  viewport: dict[str, float] | None = None) -> tuple[float, float]:
    """A place for a new node in view: the first free cell of a grid from the view's top left.

    Parameters
    ----------
    taken : list of (float, float)
        Positions of the nodes there are (px).
    viewport : dict, optional
        The view (``x``, ``y``, ``zoom``); without one, the grid starts at the origin.

    Returns
    -------
    (float, float)
    """
    zoom = (viewport or {}).get("zoom") or 1.0
    left = -(viewport or {}).get("x", 0.0) / zoom + 10.0
    top = -(viewport or {}).get("y", 0.0) / zoom + 10.0
    columns = max(1, int(CANVAS[0] / zoom // NODE[0]) - 1)
    for k in range(2000):
        x, y = left + NODE[0] * (k % columns), top + NODE[1] * (k // columns)
        if all(abs(x - a) >= NODE[0] - 10 or abs(y - b) >= NODE[1] - 8 for a, b in taken):
            return round(x, 1), round(y, 1)
    return left, top


def flow_graph(doc: CircuitDocument, positions: dict[str, tuple[float, float]],
               colours: dict[str, str], viewport: dict[str, float] | None = None
               ) -> tuple[list[dict], list[dict]]:
    """The canvas's nodes and edges for a document.

    Parameters
    ----------
    doc : CircuitDocument
    positions : dict
        Node id -> position (px); a node without one gets a free place (and keeps it:
        ``positions`` is updated).
    colours : dict
        Node id -> colour (grey when absent).
    viewport : dict, optional
        The view, so that a new node is placed where it is seen.

    Returns
    -------
    (list of dict, list of dict)
        Nodes (``id`` from :func:`node_id`, ``type`` = the component type or ``net``,
        ``label``) and edges (``id`` = the port, from the component's port handle to the
        net).
    """
    nodes, edges = [], []
    for name, table in doc.components.items():
        kind = str(table.get("type"))
        if name not in positions:
            positions[name] = free_position(list(positions.values()), viewport)
        corners = table.get("corners")
        where = str(table.get("corner") or (",".join(map(str, corners))
                                            if isinstance(corners, list) else corners or ""))
        nodes.append({"id": name, "type": kind if kind in REGISTRY else "default",
                      "label": f"{name}\n{kind.replace('_', ' ')} {where}".rstrip(),
                      "position": _xy(positions[name]), "data": {},
                      "style": {"borderColor": colours.get(name, GREY)}})
    for net in doc.nets:
        key = node_id(net, "net")
        if key not in positions:
            positions[key] = free_position(list(positions.values()), viewport)
        colour = colours.get(key, GREY)
        nodes.append({"id": key, "type": NET, "label": f"{net}\nnet",
                      "position": _xy(positions[key]), "data": {}, "className": "hn-net",
                      "style": {"borderColor": colour, "borderWidth": 3}})
        for port in doc.nets[net]:
            name, _, handle = port.partition(".")
            if name in doc.components and handle in doc.ports(name):
                edges.append({"id": port, "source": name, "sourceHandle": handle,
                              "target": key, "targetHandle": NET_HANDLE,
                              "style": {"stroke": colour, "strokeWidth": 2}})
    return nodes, edges


def _xy(position: tuple[float, float]) -> dict[str, float]:
    return {"x": float(position[0]), "y": float(position[1])}
