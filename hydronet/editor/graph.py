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
    out[NET] = {"type": NET, "label": NET, "inputs": [{"id": NET_HANDLE, "label": "net"}],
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
        Name -> canvas position (px, y down), and net or component -> colour; both empty
        when the circuit does not load (nothing to lay out).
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
        positions[bus.net] = place((bus.x0 + bus.x1) / 2, bus.y)
        colours[bus.net] = bus.colour
    for element in drawing.elements:
        positions[element.name] = place(element.x, element.y)
        colours[element.name] = element.colour
    return positions, colours


def free_position(taken: list[tuple[float, float]]) -> tuple[float, float]:
    """A place for a new node: the first free cell of a grid above the drawing.

    Parameters
    ----------
    taken : list of (float, float)
        Positions of the nodes there are (px).

    Returns
    -------
    (float, float)
    """
    top = min((y for _, y in taken), default=0.0) - 110.0
    for k in range(400):
        x, y = 20.0 + 150.0 * (k % 8), top - 70.0 * (k // 8)
        if all(abs(x - a) > 120 or abs(y - b) > 50 for a, b in taken):
            return x, y
    return 20.0, top


def flow_graph(doc: CircuitDocument, positions: dict[str, tuple[float, float]],
               colours: dict[str, str]) -> tuple[list[dict], list[dict]]:
    """The canvas's nodes and edges for a document.

    Parameters
    ----------
    doc : CircuitDocument
    positions : dict
        Name -> position (px); a name without one gets a free place (and keeps it:
        ``positions`` is updated).
    colours : dict
        Net or component -> colour (grey when absent).

    Returns
    -------
    (list of dict, list of dict)
        Nodes (``id`` = the name, ``type`` = the component type or ``net``, ``label``) and
        edges (``id`` = the port, from the component's port handle to the net).
    """
    nodes, edges = [], []
    for name, table in doc.components.items():
        kind = str(table.get("type"))
        if name not in positions:
            positions[name] = free_position(list(positions.values()))
        where = table.get("corner") or ",".join(table.get("corners", []) or [])
        nodes.append({"id": name, "type": kind if kind in REGISTRY else "default",
                      "label": f"{name}\n{kind.replace('_', ' ')} {where}".rstrip(),
                      "position": _xy(positions[name]), "data": {},
                      "style": {"borderColor": colours.get(name, GREY)}})
    for net in doc.nets:
        if net not in positions:
            positions[net] = free_position(list(positions.values()))
        colour = colours.get(net, GREY)
        nodes.append({"id": net, "type": NET, "label": f"{net}\nnet",
                      "position": _xy(positions[net]), "data": {}, "className": "hn-net",
                      "style": {"borderColor": colour, "borderWidth": 3}})
        for port in doc.nets[net]:
            name, _, handle = port.partition(".")
            if name in doc.components and handle in doc.ports(name):
                edges.append({"id": port, "source": name, "sourceHandle": handle,
                              "target": net, "targetHandle": NET_HANDLE,
                              "style": {"stroke": colour, "strokeWidth": 2}})
    return nodes, edges


def _xy(position: tuple[float, float]) -> dict[str, float]:
    return {"x": float(position[0]), "y": float(position[1])}
