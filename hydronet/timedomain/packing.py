"""A vehicle with its suspension network as one vector of numbers: the data kernel's input.

The compiled data kernel (:mod:`hydronet.timedomain.datakernel`) is one routine for every
topology; what distinguishes one topology from another at run time is only this vector. It
holds, in order:

- the driver's :data:`~hydronet.timedomain.driver.SLOTS` (set per run);
- the fixed-size vehicle block :data:`FIELDS` (corner positions, tyre, body, mass matrix
  inverse) and the network's counts and section offsets;
- the network's variable-size sections, each a run of fixed-length records: compliant nets
  (with their gas records), the chamber incidence ``G`` (its nonzero entries, corner by
  corner: net, m^2), static pressures, pipes, the valve trees (leaf to root) and the valves
  between compliant nets (each pointing at a tagged valve-law record), the anti-roll bars'
  ``K``, and the corner elements (tagged force-law records);
- the tyre's coefficients.

Indices and tags are stored as floats (exact below 2^53). Every component type of the circuit
format is packed here (:data:`PACKED` says how); a type added to the format without a data
form fails :func:`pack` loudly, and ``tests/test_datakernel.py`` checks that every
registered type is listed.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.timedomain import driver as driving

FIELDS = (
    ("WHEELBASE", 1), ("DRIVER_GAIN", 1), ("CX", 4), ("CY", 4), ("FZ_STATIC", 4),
    ("TYRE_RATE", 1), ("TYRE_DAMPING", 1), ("WHEEL_RADIUS", 1), ("SPIN_INERTIA", 1),
    ("MU", 1), ("STEER_GAIN", 4), ("TYRE_KIND", 1), ("TYRE_AT", 1),
    ("RELAX_KIND", 1), ("RELAX", 3), ("GEOMETRY", 1), ("JACKING", 4), ("OVERTURN", 4),
    ("MASS", 1), ("SX", 1), ("SY", 1), ("ROLL_G", 1), ("ROLL_C", 1), ("PITCH_G", 1),
    ("PITCH_C", 1), ("SPRUNG", 1), ("MASS_INV", 25), ("UNSPRUNG", 4),
    ("N_NETS", 1), ("N_COMPLIANT", 1), ("N_PIPES", 1), ("N_ORDER", 1), ("N_BETWEEN", 1),
    ("N_ELEMENTS", 1), ("N_LAG", 1), ("INCIDENCE_SPAN", 5), ("N_MODES", 1),
    ("AT_COMPLIANT", 1), ("AT_GASES", 1), ("AT_G", 1), ("AT_PSTATIC", 1), ("AT_PIPES", 1),
    ("AT_ORDER", 1), ("AT_BETWEEN", 1), ("AT_KBARS", 1), ("AT_ELEMENTS", 1), ("AT_LAWS", 1),
    ("AT_MODES", 1),
)
"""The fixed-size block after the driver's slots: (name, entries), SI units."""

OFFSET: dict[str, int] = {}
_at = driving.SLOTS
for _name, _size in FIELDS:
    OFFSET[_name] = _at
    _at += _size
HEAD = _at
"""Entries before the first variable-size section."""

COMPLIANT_RECORD = 5   # net index, gas count, offset in the gas section, oil compliance
                       # (m^3/Pa), compliance floor (m^3/Pa)
GAS_RECORD = 4         # precharge (Pa), precharge volume (m^3), 1/gamma, gamma
INCIDENCE_RECORD = 2   # net, chamber area into it (m^2): G's nonzero entries, corner by
                       # corner (INCIDENCE_SPAN: where each corner's entries begin)
PIPE_RECORD = 4        # net a, net b, resistance (Pa s/m^3), inertance (Pa s^2/m^3)
MODE_RECORD = 6        # net a, net b, sign (+1 through, -1 from both), resistance
                       # (Pa s/m^3), inertance (Pa s^2/m^3), series compliance (m^3/Pa)
ORDER_RECORD = 4       # offset in the law section, child net, parent net, sign
BETWEEN_RECORD = 3     # offset in the law section, net a, net b
ELEMENT_RECORD = 7     # offset in the law section, quantity (0 deflection, 1 rate),
                       # corner mask x 4, unused

VALVE_LINEAR, VALVE_ORIFICE, VALVE_TABLE = 0, 1, 2
"""Valve-law tags: ``[0, R]``; ``[1, k_bump, k_rebound]``; ``[2, n, dp(0), q x n, dp x n]``."""
FORCE_LINEAR, FORCE_STOP, FORCE_TABLE = 0, 1, 2
"""Force-law tags: ``[0, rate]``; ``[1, rate, bump clearance, has rebound, rebound
clearance]``; ``[2, n, f(0), x x n, f x n]`` (continued with the end slopes)."""
TYRE_MF1987, TYRE_MF1989, TYRE_TIR = 0, 1, 2
"""Tyre tags: the built-in Magic Formula forms and ``.tir`` files."""
RELAX_NONE, RELAX_CONSTANT, RELAX_TIR = 0, 1, 2
"""Relaxation tags: none; ``[sigma]``; ``[2 a R0, b, floor]``."""

PACKED = {
    "cylinder": "chamber areas in the incidence G (double-acting: both chambers)",
    "strut": "chamber area in the incidence G (single-acting)",
    "accumulator": "a gas record on its net (polytropic p V^gamma)",
    "valve": "a tagged valve law (linear, orifice, table) in a tree or between nets",
    "pipe": "the branches of its model: pipe records (resistance, inertance), mode records "
            "(with a series compliance), internal nets, and its end compliance on each net",
    "spring": "a tagged force law on its corners (rate or table)",
    "damper": "a tagged force law on the corners' rates (coefficient or table)",
    "bump_stop": "a tagged stop law on its corners",
    "antiroll_bar": "its stiffness in the bar matrix K",
}
"""How each component type of the circuit format enters the vector (dead volumes and the
fluid's bulk modulus enter as each net's oil compliance)."""


def pack(vehicle) -> np.ndarray:
    """The data kernel's vector of ``vehicle`` (a FourteenDOF).

    Parameters
    ----------
    vehicle : FourteenDOF
        The vehicle and design.

    Returns
    -------
    numpy.ndarray
        The driver's slots (zero), the vehicle block, the network's sections and the tyre's
        coefficients; each number in its SI unit, indices and tags as floats.

    Raises
    ------
    ValueError
        For a component type or law this packer does not know (a format change without a
        data form).
    """
    for comp in vehicle.model.circuit.components.values():
        if comp.type_name not in PACKED:
            raise ValueError(f"component {comp.name}: type {comp.type_name!r} has no data form "
                             "in the compiled kernel (hydronet.timedomain.packing.PACKED)")
    p = np.zeros(HEAD)
    v, net = vehicle.vehicle, vehicle.network

    def put(name, value):
        at = OFFSET[name]
        value = np.atleast_1d(np.asarray(value, float)).ravel()
        p[at:at + value.size] = value

    put("WHEELBASE", v.wheelbase)
    put("DRIVER_GAIN", 1.0 / v.steer_front if v.steer_front else 0.0)
    put("CX", vehicle.x)
    put("CY", vehicle.y)
    put("FZ_STATIC", vehicle.fz_static)
    put("TYRE_RATE", v.tyre_rate)
    put("TYRE_DAMPING", v.tyre_damping or 0.0)
    put("WHEEL_RADIUS", v.wheel_radius)
    put("SPIN_INERTIA", v.wheel_spin_inertia)
    put("MU", vehicle.mu)
    put("STEER_GAIN", vehicle.steer_gain)
    relax = vehicle.relaxation
    if relax is None:
        put("RELAX_KIND", RELAX_NONE)
    elif relax[0] == "constant":
        put("RELAX_KIND", RELAX_CONSTANT)
        put("RELAX", [relax[1], 0.0, 0.0])
    else:
        a, b, r0 = relax[1:]
        put("RELAX_KIND", RELAX_TIR)
        put("RELAX", [2 * a * r0, b, vehicle.RELAXATION_FLOOR])
    put("GEOMETRY", 1.0 if vehicle.geometry else 0.0)
    if vehicle.geometry:
        put("JACKING", -vehicle.h_rc / vehicle.y)
        put("OVERTURN", -vehicle.m_u * (v.wheel_radius - vehicle.h_rc) / vehicle.y)
    g, ms, hs, hg = v.gravity, v.sprung_mass, vehicle.h_s, vehicle.h_g
    put("MASS", vehicle.mass)
    put("SX", float(vehicle.m_u @ vehicle.x))
    put("SY", float(vehicle.m_u @ vehicle.y))
    put("ROLL_G", ms * g * hs)
    put("ROLL_C", ms * hs)
    put("PITCH_G", ms * g * hg)
    put("PITCH_C", ms * hg)
    put("SPRUNG", ms)
    put("MASS_INV", vehicle.mass_inv)
    put("UNSPRUNG", vehicle.m_u)
    put("N_LAG", vehicle.n_lag)
    sections = _network_sections(net, put)
    tyre_kind, coefficients = _tyre(vehicle.tyre)
    put("TYRE_KIND", tyre_kind)
    at = HEAD
    for name, block in sections:
        put(name, at)
        at += block.size
    put("TYRE_AT", at)
    return np.concatenate([p] + [block for _, block in sections] + [coefficients])


def _network_sections(net, put) -> list[tuple[str, np.ndarray]]:
    """The network's counts (put into the head) and its sections as (head field of the
    section's offset, values). Records point at gas records and laws by their offset in the
    gas and law sections."""
    n = len(net.names)
    put("N_NETS", n)
    put("N_COMPLIANT", len(net.compliant))
    put("N_PIPES", len(net.pipes))
    put("N_MODES", len(net.modes))
    put("N_ORDER", len(net.order))
    put("N_BETWEEN", len(net.between))
    put("N_ELEMENTS", len(net.corner_elements))
    gases: list[list[float]] = []
    compliant = []
    for i in net.compliant:
        floor = 1e-3 * sum(v_pre / (gamma * pre) for _, pre, v_pre, gamma in net.gases[i])
        compliant.append([i, len(net.gases[i]), len(gases) * GAS_RECORD, net.oil[i], floor])
        gases.extend([pre, v_pre, 1.0 / gamma, gamma] for _, pre, v_pre, gamma in net.gases[i])
    laws: list[float] = []
    order = [[_valve_law(laws, valve), child, parent, sign]
             for valve, child, parent, sign in net.order]
    between = [[_valve_law(laws, valve), a, b] for valve, a, b in net.between]
    elements = []
    for comp, idx, quantity in net.corner_elements:
        mask = [1.0 if i in idx else 0.0 for i in range(4)]
        elements.append([_force_law(laws, comp), 1.0 if quantity == "damping" else 0.0,
                         *mask, 0.0])
    pipes = [[a, b, res, inert] for _, a, b, res, inert in net.pipes]
    modes = [[a, b, sign, res, inert, c] for _, a, b, sign, res, inert, c in net.modes]
    incidence = [[k, net.g[k, i]] for i in range(4) for k in range(n) if net.g[k, i] != 0]
    put("INCIDENCE_SPAN", np.cumsum([0] + [int(np.count_nonzero(net.g[:, i])) for i in range(4)]))
    return [
        ("AT_COMPLIANT", _records(compliant, COMPLIANT_RECORD)),
        ("AT_GASES", _records(gases, GAS_RECORD)),
        ("AT_G", _records(incidence, INCIDENCE_RECORD)),
        ("AT_PSTATIC", np.asarray(net.p_static, float)),
        ("AT_PIPES", _records(pipes, PIPE_RECORD)),
        ("AT_MODES", _records(modes, MODE_RECORD)),
        ("AT_ORDER", _records(order, ORDER_RECORD)),
        ("AT_BETWEEN", _records(between, BETWEEN_RECORD)),
        ("AT_KBARS", np.asarray(net.k_bars, float).reshape(16)),
        ("AT_ELEMENTS", _records(elements, ELEMENT_RECORD)),
        ("AT_LAWS", np.asarray(laws, float)),
    ]


def _records(rows, width: int) -> np.ndarray:
    """Fixed-width records as one flat float array."""
    block = np.asarray(rows, float).reshape(len(rows), width) if rows else np.zeros((0, width))
    return block.ravel()


def _valve_law(laws: list[float], valve) -> int:
    """Append ``valve``'s tagged law to ``laws``; its offset there."""
    at = len(laws)
    v = valve.values
    if valve.model == "linear":
        laws += [VALVE_LINEAR, v["resistance"]]
    elif valve.model == "orifice":
        laws += [VALVE_ORIFICE, v["coefficient"], v.get("coefficient_rebound", v["coefficient"])]
    elif valve.model == "table":
        q, dp = np.asarray(v["flow"], float), np.asarray(v["pressure_drop"], float)
        laws += [VALVE_TABLE, q.size, float(np.interp(0.0, q, dp)), *q, *dp]
    else:
        raise ValueError(f"valve {valve.name}: model {valve.model!r} has no data form")
    return at


def _force_law(laws: list[float], comp) -> int:
    """Append a spring's, damper's or bump stop's tagged force law to ``laws``; its offset."""
    at = len(laws)
    v = comp.values
    if comp.type_name == "bump_stop":
        rebound = v.get("rebound_clearance")
        laws += [FORCE_STOP, v["rate"], v["bump_clearance"], 0.0 if rebound is None else 1.0,
                 0.0 if rebound is None else rebound]
    elif comp.rate_key in v:
        laws += [FORCE_LINEAR, v[comp.rate_key]]
    else:
        x, f = np.asarray(v[comp.table_key], float), np.asarray(v["force"], float)
        laws += [FORCE_TABLE, x.size, float(np.interp(0.0, x, f)), *x, *f]
    return at


def _tyre(tyre) -> tuple[int, np.ndarray]:
    """The tyre's tag and coefficients."""
    form = getattr(tyre, "form", None)
    if form == "tir":
        return TYRE_TIR, np.asarray(tyre.data_coefficients(), float)
    if form in ("1987", "1989"):
        kind = TYRE_MF1987 if form == "1987" else TYRE_MF1989
        return kind, np.asarray(tyre.kernel_parameters(), float)
    raise ValueError(f"tyre {getattr(tyre, 'name', tyre)!r}: no data form in the compiled kernel")

