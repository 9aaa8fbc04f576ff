"""The editor's palette: what a new component starts as, and what it is called.

A component added from the palette starts with the typical values of the thesis's
passenger-car circuits (Tables 3.1 and 3.2: 32 mm bores with 14 mm rods, 0.32 L gas at
1 MPa precharge and 2 MPa working pressure, 40 kN/m springs, 2500 N s/m dampers), so that
every new part is valid at once and the live check has something to say; the user edits
them in the side form. Names follow the shipped circuits: ``cyl_FL``, ``acc_A``, nets
``A``, ``B``, ...

Stage: editor; may import the stages below.
"""
from __future__ import annotations

import string

from hydronet.circuit.components import CORNERS, REGISTRY

TYPICAL: dict[str, dict] = {
    "cylinder": {"bore": 0.032, "rod": 0.014},
    "strut": {"bore": 0.05},
    "accumulator": {"volume": 3.2e-4, "precharge": 1.0e6, "working_pressure": 2.0e6,
                    "gamma": 1.4},
    "valve": {"model": "linear", "resistance": 1.0e9},
    "pipe": {"length": 2.0, "diameter": 0.008},
    "spring": {"rate": 40e3},
    "damper": {"coefficient": 2500.0},
    "antiroll_bar": {"corners": ["FL", "FR"], "rate": 2.0e4},
    "bump_stop": {"rate": 5.0e5, "bump_clearance": 0.08},
}
"""Component type -> the values a new one starts with (SI units)."""

PREFIX = {"cylinder": "cyl", "accumulator": "acc", "antiroll_bar": "bar"}
"""Name prefix of a new component (its type otherwise)."""


def palette_types() -> list[str]:
    """Every component type the palette offers, hydraulic parts first.

    Returns
    -------
    list of str
    """
    hydraulic = sorted(t for t, c in REGISTRY.items() if c.hydraulic)
    return hydraulic + sorted(t for t, c in REGISTRY.items() if not c.hydraulic)


def new_component(type_name: str, components: dict[str, dict]) -> tuple[str, dict]:
    """Name and table of a new component of one type, beside the ones there are.

    Parameters
    ----------
    type_name : str
        A registered component type.
    components : dict
        The circuit's component tables (name -> table).

    Returns
    -------
    (str, dict)
        A name not yet used and the table (``type`` first, then the typical values).
    """
    table: dict = {"type": type_name}
    prefix = PREFIX.get(type_name, type_name)
    params = {p.name: p for p in REGISTRY[type_name].params}
    if "corner" in params:
        taken = {t.get("corner") for t in components.values() if t.get("type") == type_name}
        corner = next((c for c in CORNERS if c not in taken), CORNERS[0])
        table["corner"] = corner
        name = unused(f"{prefix}_{corner}", components)
    elif "corners" in params:  # every corner, unless the typical values say which
        table["corners"] = list(CORNERS)
        name = unused(prefix, components)
    else:
        name = next_letter(f"{prefix}_", components)
    table.update(TYPICAL.get(type_name, {}))
    return name, table


def unused(name: str, taken) -> str:
    """``name``, or ``name_2``, ``name_3``, ... the first not in ``taken``.

    Parameters
    ----------
    name : str
    taken : container of str

    Returns
    -------
    str
    """
    if name not in taken:
        return name
    k = 2
    while f"{name}_{k}" in taken:
        k += 1
    return f"{name}_{k}"


def next_letter(prefix: str, taken) -> str:
    """``prefix`` + the first capital letter (then letter pairs) not in ``taken``.

    Parameters
    ----------
    prefix : str
        ``"acc_"`` for accumulators, ``""`` for nets.
    taken : container of str

    Returns
    -------
    str
    """
    letters = string.ascii_uppercase
    for name in [prefix + a for a in letters] + [prefix + a + b for a in letters
                                                 for b in letters]:
        if name not in taken:
            return name
    return unused(prefix + "Z", taken)
