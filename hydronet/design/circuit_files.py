"""Circuit files from synthesised topologies, and the topology of an existing circuit.

:func:`circuit_text` writes a match of :func:`hydronet.design.synthesis.synthesize` as a circuit file
that ``hydronet check`` verifies: cylinders of the thesis's sizes (double-acting 32/14 mm,
Table 3.2; single-acting struts 50 mm, Table 6.1), one accumulator per circuit, corner springs
and dampers of Table 3.1 unless struts carry the vehicle at every corner, and an ``[expect]``
block stating the signature's claims. :func:`topology_of` reads the chamber-to-circuit
assignment back from any circuit file (nets joined by valves or pipes count as one circuit),
so a known configuration can be looked up among the matches.

Stage: design; may import hydronet.timedomain and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.circuit.loader import Circuit
from hydronet.circuit.modes import MODES
from hydronet.design.synthesis import PAIR_NAMES, component_name
from hydronet.design.topology import VENT, ChamberSpace, RelabelCode, relabel
from hydronet.errors import HydronetError

DOUBLE = {"bore": 0.032, "rod": 0.014}        # m, thesis Table 3.2
SINGLE = {"bore": 0.050}                      # m, thesis Table 6.1
ACCUMULATOR = {"volume": 3.2e-4, "precharge": 1.0e6, "working_pressure": 2.0e6, "gamma": 1.4}
STRUT_ACCUMULATOR = {"volume": 1.2e-3, "precharge": 1.0e6, "gamma": 1.4}


def _block(name: str, values: dict) -> str:
    lines = [f"[components.{name}]"]
    for key, value in values.items():
        lines.append(f"{key} = {value!r}".replace("'", '"'))
    return "\n".join(lines) + "\n"


def circuit_text(space: ChamberSpace, match: dict, name: str) -> str:
    """TOML of the circuit ``match`` (an entry of ``Synthesis.found``).

    Struts carry the vehicle alone when there is one at every corner, their circuits stiffen
    bounce, roll and pitch, and they can balance the static corner loads; otherwise corner
    springs are added (a strut circuit joining a front and a rear corner cannot carry their
    different loads at one pressure; struts that leave roll free would leave the body a
    mechanism).

    Parameters
    ----------
    space : ChamberSpace
        The chambers the match's labels refer to.
    match : dict
        A match as :func:`hydronet.design.synthesis.describe` gives it (``labels``,
        ``nets``, ``signature``).
    name : str
        The suspension's name, written into the file.

    Returns
    -------
    str
        The circuit file's TOML text.

    Raises
    ------
    HydronetError
        For a match with vented chambers (the file format has no vent).
    """
    labels = match["labels"]
    if VENT in labels:
        raise HydronetError("a vented chamber has no circuit-file form yet (every port must "
                            "be in a net); search without --vented to write files")
    strut_corners = {ch.corner for ch, lab in zip(space.chambers, labels, strict=True)
                     if space.sets[ch.set_index].kind == "single" and lab != VENT}
    carried = all(match["signature"][m] == "stiff" for m in ("bounce", "roll", "pitch"))
    if strut_corners == set(CORNERS) and carried:
        from hydronet.circuit.loader import parse_circuit
        from hydronet.errors import CircuitFileError
        from hydronet.statics.model import SuspensionModel
        text = _text(space, match, name, springs=False)
        try:
            SuspensionModel(parse_circuit(text, f"{name}.toml")).states  # the static solve
            return text
        except CircuitFileError:
            pass
    return _text(space, match, name, springs=True)


def _text(space: ChamberSpace, match: dict, name: str, springs: bool) -> str:
    signature = match["signature"]
    head = [f"# {name}: found by hydronet synthesize (mode levels "
            + ", ".join(f"{m} {signature[m]}" for m in MODES) + ").",
            "# Cylinder, accumulator and spring values: thesis Tables 3.1, 3.2 and 6.1.",
            "format_version = 1", "[suspension]", f'name = "{name}"',
            'description = "Synthesised interconnection"', 'vehicle = "suv-7dof"', ""]
    parts = ["\n".join(head)]
    if springs:
        parts.append(_block("spring_F", {"type": "spring", "corners": ["FL", "FR"],
                                         "rate": 40e3}))
        parts.append(_block("spring_R", {"type": "spring", "corners": ["RL", "RR"],
                                         "rate": 44e3}))
        parts.append(_block("damper_all", {"type": "damper", "corners": list(CORNERS),
                                           "coefficient": 2500.0}))
    for s, cs in enumerate(space.sets):
        for corner in cs.corners:
            values = ({"type": "cylinder", "corner": corner, **DOUBLE} if cs.kind == "double"
                      else {"type": "strut", "corner": corner, **SINGLE})
            parts.append(_block(component_name(space, s, corner), values))
    nets = match["nets"]
    for net, ports in nets.items():
        loaded = any(p.startswith("strut") for p in ports)
        parts.append(_block(f"acc_{net}", {"type": "accumulator",
                                           **(STRUT_ACCUMULATOR if loaded else ACCUMULATOR)}))
    net_lines = ["[nets]"] + [f'{net} = [{", ".join(f"{p!r}" for p in ports)}, '
                              f'"acc_{net}.port"]'.replace("'", '"')
                              for net, ports in nets.items()]
    parts.append("\n".join(net_lines) + "\n")
    parts.append(_expect(signature, springs))
    return "\n".join(parts)


def _expect(signature: dict, springs: bool) -> str:
    stiff = [m for m in MODES if signature[m] == "stiff"]
    free = [m for m in MODES if signature[m] == "none"]
    pairs = signature["pairs"]
    clean = [m for m in MODES if all(pairs[p] != "coupled" for p in PAIR_NAMES
                                     if m in p.split("-"))]
    lines = ["[expect]"]
    if len(clean) == 4:
        lines.append("decoupled = true")
    elif clean:
        lines.append(f"decoupled = {clean!r}".replace("'", '"'))
    if stiff:
        lines.append(f"stiffens = {stiff!r}".replace("'", '"'))
    if free:
        lines.append(f"adds_nothing = {free!r}".replace("'", '"'))
        if not springs:
            lines.append(f"zero_stiffness = {free!r}".replace("'", '"'))
    return "\n".join(lines) + "\n"


def topology_of(circuit: Circuit, space: ChamberSpace) -> np.ndarray:
    """The chamber labels (restricted-growth, ``-1`` vented) of ``circuit`` in ``space``:
    each cylinder goes to the first set of its kind with its corner not yet taken (in name
    order); nets joined by valves or pipes form one circuit.

    Parameters
    ----------
    circuit : Circuit
        A loaded circuit; its cylinders and struts must fit the sets of ``space``.
    space : ChamberSpace
        The cylinder sets to place them in.

    Returns
    -------
    numpy.ndarray of int8, shape (chambers,)
        Circuit label of each chamber of ``space`` (dimensionless), relabelled in order of
        first use; ``-1`` for chambers with no cylinder or port in a net.

    Raises
    ------
    HydronetError
        If the circuit's cylinders do not fit the sets.
    """
    net = circuit.network
    parent = {n: n for n in net.nets}

    def root(n):
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n
    for _, a, b in net.two_ports:
        parent[root(a)] = root(b)
    port_net = {port: root(n) for n, ports in net.nets.items() for port in ports}
    taken: set[tuple[int, str]] = set()
    labels = np.full(space.size, VENT, dtype=np.int8)
    circuit_index: dict[str, int] = {}
    for comp in sorted(circuit.components.values(), key=lambda c: c.name):
        kind = {"cylinder": "double", "strut": "single"}.get(comp.type_name)
        if kind is None:
            continue
        corner = comp.values["corner"]
        s = next((s for s, cs in enumerate(space.sets) if cs.kind == kind
                  and corner in cs.corners and (s, corner) not in taken), None)
        if s is None:
            raise HydronetError(f"{circuit.name}: {comp.type_name} {comp.name} at {corner} "
                                "has no place in the given cylinder sets")
        taken.add((s, corner))
        for port in ("top", "bottom") if kind == "double" else ("chamber",):
            where = port_net.get(f"{comp.name}.{port}")
            if where is not None:
                labels[space.index[(s, corner, port)]] = circuit_index.setdefault(
                    where, len(circuit_index))
    return relabel(labels[None, :])[0]


def canonical(labels: np.ndarray, space: ChamberSpace, coder: RelabelCode) -> np.ndarray:
    """The member of ``labels``'s symmetry class that synthesis reports.

    Parameters
    ----------
    labels : numpy.ndarray of int, shape (chambers,)
        Circuit label of each chamber (dimensionless; ``-1`` vented), as from
        :func:`topology_of`.
    space : ChamberSpace
        The chambers and their symmetry group.
    coder : RelabelCode
        Relabelling-class code for the space's chambers and circuit count.

    Returns
    -------
    numpy.ndarray, shape (chambers,)
        The restricted-growth string with the smallest code among the images of
        ``labels`` under the symmetry group.
    """
    rows = np.array([labels] + [labels[perm] for perm in space.group])
    rows = relabel(rows)
    return rows[int(np.argmin(coder(rows)))]


def with_values(text: str, values: dict[str, float], note: list[str],
                verb: str = "tuned", flag: str = "--write") -> str:
    """Circuit file text with some component parameters replaced, and a note on top.

    Each replaced line keeps its comment and says what it was; a parameter the file does not
    give yet is added under its component's table. The note (comment lines) goes after the
    file's opening comments.

    Parameters
    ----------
    text : str
        The circuit file's text.
    values : dict
        ``component.param`` -> new value (SI units; written to round-trip exactly).
    note : list of str
        Lines of the note (without ``#``).
    verb : str
        What was done to the values (``tuned``, ``calibrated``), for each line's comment.
    flag : str
        The output flag, for the messages.

    Returns
    -------
    str

    Raises
    ------
    HydronetError
        For a vehicle field (it lives in the vehicle file) or a component whose table the
        file does not write as ``[components.NAME]``.
    """
    import re

    vehicle = [k for k in values if k.startswith("vehicle.")]
    if vehicle:
        raise HydronetError(f"{flag}: {vehicle[0]} is a vehicle field; it belongs in the "
                            f"vehicle file, not the circuit file: set it there, or run "
                            f"without {flag}")
    lines = text.splitlines()
    header: dict[str, int] = {}
    done: set[str] = set()
    section = None
    for i, line in enumerate(lines):
        m = re.match(r"\s*\[\s*components\s*\.\s*\"?([A-Za-z0-9_\-]+)\"?\s*\]\s*(#.*)?$", line)
        if not m:  # the [fluid] table holds fluid.* as a component table holds its values
            m = re.match(r"\s*\[\s*(fluid)\s*\]\s*(#.*)?$", line)
        if m:
            section = m.group(1)
            header[section] = i
            continue
        if re.match(r"\s*\[", line):
            section = None
            continue
        m = re.match(r"(\s*)\"?([A-Za-z0-9_]+)\"?(\s*=\s*)([^#]*?)\s*(#\s*(.*))?$", line)
        key = f"{section}.{m.group(2)}" if (section and m) else None
        if key in values:
            comment = m.group(6)
            lines[i] = (f"{m.group(1)}{m.group(2)}{m.group(3)}{float(values[key])!r}  "
                        f"# {verb}, was {m.group(4).strip()}"
                        + (f"; {comment}" if comment else ""))
            done.add(key)
    missing = [k for k in values if k not in done]
    for key in sorted(missing, key=lambda k: -header.get(k.partition(".")[0], -1)):
        comp, _, param = key.partition(".")
        if comp not in header:
            table = "fluid" if comp == "fluid" else f"components.{comp}"
            raise HydronetError(f"{flag}: cannot find the table [{table}] in the "
                                f"file to write {key}; write it by hand")
        lines.insert(header[comp] + 1, f"{param} = {values[key]!r}  # {verb} (was not given)")
    top = 0
    while top < len(lines) and lines[top].lstrip().startswith("#"):
        top += 1
    note = [part for n in note for part in (n.splitlines() or [""])]
    lines[top:top] = [f"# {n}" if n else "#" for n in note]
    return "\n".join(lines) + "\n"
