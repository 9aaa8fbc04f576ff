"""The network's constants as C expressions of the circuit's own parameters.

An exported model (:mod:`hydronet.export`) keeps the circuit's parameters (bores, rods,
precharges, volumes, rates, pipe sizes, the oil's properties) as parameters that its user can
change, so the quantities the network equations use (the chamber incidence ``G_nets``, the
anti-roll bars' strut-space stiffness ``K_bars``, each net's oil compliance, each pipe's
resistance and inertance) are printed as C expressions of them. They come from the same
relations the rest of hydronet evaluates: :attr:`Derivation.G_nets` and
:attr:`Derivation.K_bars` with each chamber's area taken from its component with symbolic
values, and each pipe's resistance, inertance and volume from its component the same way.
Vehicle geometry (track widths, axle positions) enters as numbers: it is the vehicle's, not
the circuit's.

This is the only module that prints C (:func:`sympy.ccode`).

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import sympy as sp

from hydronet.circuit.loader import Circuit
from hydronet.statics.symbolic import GEOMETRY, Derivation

FLUID_DOCS = {"bulk_modulus": ("Pa", "effective bulk modulus of the oil"),
              "density": ("kg/m^3", "density of the oil"),
              "viscosity": ("Pa s", "dynamic viscosity of the oil")}
"""The fluid's parameters: unit and meaning."""


@dataclass
class Parameter:
    """One exported parameter of the circuit.

    Attributes
    ----------
    name : str
        ``component.key`` as in ``--set`` (``fluid.key`` for the oil).
    value : float
        Its value in the circuit file (SI units).
    unit : str
        SI unit.
    doc : str
        What it is (the format's one-line meaning).
    limits : str
        Its kind of quantity, a key of :data:`hydronet.circuit.ranges.RANGES` (its physical
        range).
    """

    name: str
    value: float
    unit: str
    doc: str
    limits: str = ""


@dataclass
class NetworkConstants:
    """C expressions (``P[k]`` the k-th parameter) of the network's constants.

    Attributes
    ----------
    parameters : list of Parameter
        Every circuit parameter an expression may use, in ``P`` order.
    g : dict
        ``(net index, corner index) -> expression`` of each nonzero entry of ``G_nets`` (m^2).
    k_bars : dict
        ``(corner, corner) -> expression`` of each nonzero entry of ``K_bars`` (N/m).
    oil : dict
        ``net index -> expression`` of the net's oil compliance (m^3/Pa), where it has one.
    pipe_resistance, pipe_inertance : dict
        ``pipe name -> expression`` (Pa s/m^3, kg/m^4).
    """

    parameters: list[Parameter] = field(default_factory=list)
    g: dict = field(default_factory=dict)
    k_bars: dict = field(default_factory=dict)
    oil: dict = field(default_factory=dict)
    pipe_resistance: dict = field(default_factory=dict)
    pipe_inertance: dict = field(default_factory=dict)

    def parameter(self, name: str) -> str:
        """The C expression of parameter ``name`` (``P[k]``).

        Parameters
        ----------
        name : str
            ``component.key`` or ``fluid.key``.

        Returns
        -------
        str
        """
        return f"P[{next(k for k, p in enumerate(self.parameters) if p.name == name)}]"


def network_constants(circuit: Circuit, der: Derivation) -> NetworkConstants:
    """The network's constants of ``circuit`` as C expressions of its parameters.

    Parameters
    ----------
    circuit : Circuit
        One design (float parameters).
    der : Derivation
        Its symbolic derivation (:func:`hydronet.statics.symbolic.derive`).

    Returns
    -------
    NetworkConstants
        The parameters (every numeric value of every component, and the oil's), and the
        expressions.
    """
    out = NetworkConstants()
    symbols: dict[str, sp.Symbol] = {}
    for comp in circuit.components.values():
        for par in type(comp).params:
            value = comp.values.get(par.name)
            if par.kind == "number" and value is not None:
                name = f"{comp.name}.{par.name}"
                out.parameters.append(Parameter(name, float(value), par.unit, par.doc,
                                                par.limits))
                symbols[name] = sp.Symbol(name, positive=True)
    fluid = circuit.network.fluid
    for key, (unit, doc) in FLUID_DOCS.items():
        if getattr(fluid, key) is not None:
            name = f"fluid.{key}"
            out.parameters.append(Parameter(name, float(getattr(fluid, key)), unit, doc, key))
            symbols[name] = sp.Symbol(name, positive=True)
    symbolic = {c.name: _symbolic(c, symbols) for c in circuit.components.values()}
    veh = circuit.vehicle
    by_name: dict[str, sp.Expr] = {name: sp.Float(getattr(veh, attr), 17)
                                   for name, attr in GEOMETRY.items()}
    for ch in circuit.network.chambers:
        area = next(c.area for c in symbolic[ch.component].chambers() if c.port == ch.port)
        by_name[f"{ch.component}.{ch.area_name}"] = area
    by_name.update(symbols)
    subs = {s: by_name[s.name] for s in der.K_bars.free_symbols | der.G_nets.free_symbols
            if s.name in by_name}
    printer = _Printer({s: i for i, s in enumerate(symbols.values())})
    g = der.G_nets.xreplace(subs)
    for n in range(g.shape[0]):
        for i in range(4):
            if g[n, i] != 0:
                out.g[n, i] = printer.doprint(g[n, i])
    kb = der.K_bars.xreplace(subs)
    for i in range(4):
        for j in range(4):
            if kb[i, j] != 0:
                out.k_bars[i, j] = printer.doprint(sp.simplify(kb[i, j]))
    net = circuit.network
    sym_fluid = SimpleNamespace(**{k: symbols.get(f"fluid.{k}") for k in FLUID_DOCS})
    pipes = [(symbolic[c.name], a, b) for c, a, b in net.two_ports if c.type_name == "pipe"]
    if fluid.bulk_modulus:
        for n, name in enumerate(net.nets):
            oil = sum((symbolic[p.split(".")[0]].get("dead_volume", 0) for p in net.nets[name]),
                      sp.Integer(0))
            oil += sum((sp.Rational(1, 2) * c.effective_volume(sym_fluid)
                        for c, a, b in pipes if name in (a, b)), sp.Integer(0))
            if oil != 0:
                out.oil[n] = printer.doprint(oil / sym_fluid.bulk_modulus)
    for c, _, _ in pipes:
        out.pipe_resistance[c.name] = printer.doprint(c.linear_resistance(sym_fluid))
        out.pipe_inertance[c.name] = printer.doprint(c.inertance(sym_fluid))
    return out


def _symbolic(comp, symbols: dict[str, sp.Symbol]):
    """A copy of ``comp`` whose numeric parameters are their symbols (its relations then
    give expressions: areas, resistances, volumes)."""
    values = {k: symbols.get(f"{comp.name}.{k}", v) for k, v in comp.values.items()}
    return type(comp)(comp.name, values)


class _Printer:
    """C printing with the parameter symbols as ``P[k]``."""

    def __init__(self, index: dict[sp.Symbol, int]):
        self.names = {s: sp.Symbol(f"P[{k}]") for s, k in index.items()}

    def doprint(self, expr) -> str:
        """``expr`` as a C expression (double precision literals)."""
        expr = sp.sympify(expr).xreplace(self.names)
        return sp.ccode(sp.N(expr, 17), standard="c99")
