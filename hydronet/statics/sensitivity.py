"""Exact sensitivities of the static quantities to the parameters of a circuit.

Two layers, kept apart as everywhere in hydronet:

- **symbolic**: each static quantity ``q`` (the four mode stiffnesses in the thesis's
  definitions, the front axle's share of the roll stiffness, the corner-pattern modal
  stiffness matrix) is an expression in the derivation's symbols ``v`` (chamber areas, volume
  stiffnesses ``k_<volume>``, spring and bar rates, track widths, axle distances); sympy
  differentiates it once, ``dq/dv``, and the partials are lambdified together.
- **parameters**: the file's parameters ``p`` (bores, rods, gas volumes, precharges, working
  pressures, gamma, rates, vehicle fields) set ``v`` through the working point, which is
  solved numerically (the load-bearing pressures are a least-squares equilibrium). ``dv/dp``
  is taken by the complex step: ``p + i h`` with ``h = 1e-20 |p|`` gives
  ``dv/dp = Im v / h``, exact to rounding because every operation on the way is analytic
  (:mod:`hydronet.numbers`).

``dq/dp = dq/dv @ dv/dp``. The same complex-step circuits give the derivative of the linear
model's state matrix (:mod:`hydronet.linear.sensitivity`).

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp

from hydronet.circuit.fluid import FLUID_FIELDS
from hydronet.circuit.loader import Circuit
from hydronet.circuit.network import Network
from hydronet.circuit.vehicle import VEHICLE_LIMITS
from hydronet.errors import HydronetError
from hydronet.statics.numeric import compile_expressions
from hydronet.statics.symbolic import Derivation

STEP = 1e-20
"""Relative complex step ``h / |p|`` (dimensionless): far below rounding, so exact."""

STATIC_QUANTITIES = {
    "bounce_stiffness": ("bounce", "N/m"),
    "roll_stiffness": ("roll", "N m/rad"),
    "pitch_stiffness": ("pitch", "N m/rad"),
    "warp_stiffness": ("warp", "N m/rad"),
    "front_roll_share": ("front_roll_share", "-"),
}
"""Static quantity name (as ``hydronet sweep --metric`` names it) -> (expression key, unit)."""


def parameter_names(circuit: Circuit) -> list[str]:
    """Every numeric parameter of a circuit with one value: ``component.param``,
    ``vehicle.field`` and ``fluid.property``.

    Parameters
    ----------
    circuit : Circuit

    Returns
    -------
    list of str
        Component parameters in file order, then the vehicle's numeric fields that are set,
        then the fluid's properties that are set (``fluid.bulk_modulus``).
    """
    out = []
    for comp in circuit.components.values():
        for spec in comp.params:
            value = comp.values.get(spec.name)
            if spec.kind == "number" and value is not None and np.ndim(value) == 0:
                out.append(f"{comp.name}.{spec.name}")
    veh = circuit.vehicle
    out += [f"vehicle.{f}" for f in VEHICLE_LIMITS
            if getattr(veh, f) is not None and not isinstance(getattr(veh, f), str)]
    fluid = circuit.network.fluid
    out += [f"fluid.{f}" for f in FLUID_FIELDS if getattr(fluid, f) is not None]
    return out


def parameter_value(circuit: Circuit, name: str) -> float:
    """The value of ``component.param`` or ``vehicle.field`` (SI units).

    Parameters
    ----------
    circuit : Circuit
    name : str

    Returns
    -------
    float

    Raises
    ------
    HydronetError
        For a name that is not a numeric parameter of the circuit.
    """
    comp, _, param = name.partition(".")
    if comp == "vehicle":
        value = getattr(circuit.vehicle, param, None) if param in VEHICLE_LIMITS else None
    elif comp == "fluid":
        value = getattr(circuit.network.fluid, param, None) if param in FLUID_FIELDS else None
    else:
        value = circuit.components[comp].values.get(param) if comp in circuit.components \
            else None
    if value is None or np.ndim(value) != 0 or isinstance(value, (str, bool)):
        from hydronet.textutil import closest
        hint = closest(name, parameter_names(circuit))
        raise HydronetError(f"{name} is not a numeric parameter of {circuit.name}"
                            + (f"; did you mean {hint}?" if hint else ""))
    return float(value)


def tangent_circuits(circuit: Circuit, names: Sequence[str]):
    """Complex-step copies of a circuit: each parameter of ``names`` carries ``+ i h``.

    Component parameters share one copy whose perturbed values are arrays with one entry per
    component parameter (a batch of directions); each vehicle field gets a copy of its own.

    Parameters
    ----------
    circuit : Circuit
    names : sequence of str
        ``component.param`` or ``vehicle.field``.

    Yields
    ------
    (list of int, Circuit, ndarray)
        Indices into ``names`` of the directions of this copy, the copy, and the steps ``h``
        (SI units of each parameter) of those directions.
    """
    own = ("vehicle.", "fluid.")  # each of these directions gets a copy of its own
    comp_dirs = [k for k, n in enumerate(names) if not n.startswith(own)]
    if comp_dirs:
        comps = {name: type(c)(name, dict(c.values)) for name, c in circuit.components.items()}
        steps = np.array([STEP * max(abs(parameter_value(circuit, names[k])), 1e-300)
                          for k in comp_dirs])
        for j, k in enumerate(comp_dirs):
            comp, _, param = names[k].partition(".")
            base = comps[comp].values[param]
            if not np.iscomplexobj(base) or np.ndim(base) == 0:
                base = np.full(len(comp_dirs), float(np.real(base)), complex) \
                    if np.ndim(base) == 0 else base
            base = np.array(base, complex)
            base[j] += 1j * steps[j]
            comps[comp].values[param] = base
        network = Network(comps, circuit.network.nets, circuit.network.fluid)
        yield comp_dirs, dataclasses.replace(circuit, network=network), steps
    for k, n in enumerate(names):
        if n.startswith(own):
            table, _, field = n.partition(".")
            value = parameter_value(circuit, n)
            h = STEP * max(abs(value), 1e-300)
            if table == "vehicle":
                vehicle = dataclasses.replace(circuit.vehicle, **{field: value + 1j * h})
                yield [k], dataclasses.replace(circuit, vehicle=vehicle), np.array([h])
            else:
                net = circuit.network
                fluid = dataclasses.replace(net.fluid, **{field: value + 1j * h})
                network = Network(net.components, net.nets, fluid)
                yield [k], dataclasses.replace(circuit, network=network), np.array([h])


def value_jacobian(model, names: Sequence[str]) -> dict[str, np.ndarray]:
    """``dv/dp``: derivative of every parameter value of the derivation to each parameter.

    Parameters
    ----------
    model : SuspensionModel
        One design.
    names : sequence of str
        The parameters ``p`` (``component.param``, ``vehicle.field``).

    Returns
    -------
    dict
        Derivation symbol name -> array ``(len(names),)`` of ``dv/dp`` (unit of ``v`` per
        unit of ``p``).
    """
    from hydronet.statics.model import SuspensionModel

    out = {key: np.zeros(len(names)) for key in model.values}
    for dirs, circuit, steps in tangent_circuits(model.circuit, names):
        tangent = SuspensionModel(circuit, model.linearisation, model.derivation)
        for key, value in tangent.values.items():
            if key in out:
                out[key][dirs] = np.imag(np.broadcast_to(value, (len(dirs),))) / steps
    return out


@dataclass
class StaticPartials:
    """``dq/dv`` of the static quantities, derived and compiled once per topology.

    Every static quantity is a function ``f(K_s, g)`` of the strut-space stiffness and the
    geometry ``g = (w_f, w_r, l_f, l_r)``. sympy differentiates ``K_s`` by each derivation
    symbol (its entries are short sums of products of areas, volume stiffnesses and rates);
    ``f`` is compiled once for every topology and differentiated by the complex step in its
    sixteen entries and four lengths (exact: ``f`` is rational). The chain rule joins them:
    ``dq/dv = sum_ab df/dK_ab dK_ab/dv + df/dg dg/dv``. :meth:`partial` gives the whole
    symbolic ``dq/dv`` for reading.
    """

    derivation: Derivation

    @cached_property
    def expressions(self) -> dict[str, sp.Expr]:
        """Quantity name -> its expression in the derivation's symbols."""
        der = self.derivation
        keys = dict(der.stiffness)
        keys["front_roll_share"] = der.front_roll_share
        return {q: keys[key] for q, (key, _) in STATIC_QUANTITIES.items()}

    @cached_property
    def symbols(self) -> list[sp.Symbol]:
        """The derivation symbols ``K_s`` and the geometry depend on, in name order."""
        der = self.derivation
        used = set().union(*(e.free_symbols for e in der.K_s)) | set(der.geometry.values())
        return sorted(used, key=lambda s: s.name)

    def partial(self, quantity: str, symbol: sp.Symbol) -> sp.Expr:
        """``d quantity / d symbol``, as a sympy expression in the derivation's symbols.

        Parameters
        ----------
        quantity : str
            A key of :data:`STATIC_QUANTITIES`.
        symbol : sympy.Symbol

        Returns
        -------
        sympy.Expr
        """
        return sp.diff(self.expressions[quantity], symbol)

    @cached_property
    def compiled_matrix(self):
        """``K_s`` and ``dK_s/dv`` over :attr:`symbols` (compiled)."""
        der, syms = self.derivation, self.symbols
        rows = [[sp.diff(e, s) for s in syms] for e in der.K_s]
        return compile_expressions({"K": der.K_s, "dK": sp.Matrix(rows)})

    @property
    def compiled_functions(self):
        """Each quantity ``f(K, g)`` and its partials by ``K_ab`` and ``g`` (compiled).

        They depend on no circuit (only on the generic matrix and the geometry symbols), so
        one compilation serves every topology.
        """
        return _quantity_functions(self.derivation)


    def evaluate(self, values) -> dict[str, tuple[float, np.ndarray]]:
        """Quantities and their gradients ``dq/dv`` at one parameter set.

        Parameters
        ----------
        values : mapping
            Derivation symbol name -> value (SI units), one design.

        Returns
        -------
        dict
            Quantity -> ``(value, gradient over :attr:`symbols`)``; ``modal_stiffness`` ->
            ``(4 x 4 value, (S, 4, 4) gradient)`` in the corner-pattern basis (N/m).
        """
        der, syms = self.derivation, self.symbols
        mat = self.compiled_matrix(values)
        k, dk = np.asarray(mat["K"], float), np.asarray(mat["dK"], float).reshape(4, 4, -1)
        # df/dK and df/dg by the complex step of the compiled f: 16 + 4 directions at once
        geometry = [s.name for s in der.geometry.values()]
        inputs = [f"K_{a}{b}" for a in range(4) for b in range(4)] + geometry
        point = np.concatenate([k.ravel(), [values[g] for g in geometry]]).astype(float)
        steps = np.full(len(point), STEP * np.abs(point).max())  # any tiny h is exact
        trial = point[:, None] + 1j * np.diag(steps)  # (inputs, directions)
        got = self.compiled_functions(dict(zip(inputs, trial)))
        index = {s.name: i for i, s in enumerate(syms)}
        out = {}
        for q in STATIC_QUANTITIES:
            d = np.imag(np.asarray(got[q])) / steps
            grad = np.einsum("ab,abs->s", d[:16].reshape(4, 4), dk)
            for g, dg in zip(geometry, d[16:]):
                grad[index[g]] += dg
            out[q] = (float(np.real(got[q][0])), grad)
        phi = np.array(der.Phi, float)
        out["modal_stiffness"] = (phi.T @ k @ phi,
                                  np.einsum("ai,abs,bj->sij", phi, dk, phi))
        return out


_FUNCTIONS: dict = {}


def _quantity_functions(der: Derivation):
    """The compiled ``f(K, g)`` of :class:`StaticPartials` (shared by every topology)."""
    if "fn" not in _FUNCTIONS:
        k = sp.Matrix(4, 4, lambda a, b: sp.Symbol(f"K_{a}{b}", real=True))
        funcs = dict(der.mode_stiffness(k))
        funcs["front_roll_share"] = der.front_roll_share_of(k)
        _FUNCTIONS["fn"] = compile_expressions({q: funcs[key] for q, (key, _) in
                                                STATIC_QUANTITIES.items()})
    return _FUNCTIONS["fn"]


def static_partials(der: Derivation) -> StaticPartials:
    """The cached :class:`StaticPartials` of a derivation.

    Parameters
    ----------
    der : Derivation

    Returns
    -------
    StaticPartials
    """
    return der.__dict__.setdefault("_static_partials", StaticPartials(der))


def static_sensitivities(model, names: Sequence[str]) -> dict[str, tuple[float, np.ndarray]]:
    """Values and exact derivatives of the static quantities of one design.

    Parameters
    ----------
    model : SuspensionModel
        One design at its working point.
    names : sequence of str
        Parameters ``component.param`` / ``vehicle.field`` to differentiate by.

    Returns
    -------
    dict
        Quantity -> ``(value, d value / d p)`` with the derivative an array over ``names``
        (quantity unit per parameter unit); ``modal_stiffness`` gives a 4 x 4 value and a
        ``(len(names), 4, 4)`` derivative (N/m per parameter unit).
    """
    if any(np.ndim(v) for v in model.values.values()):
        raise HydronetError("sensitivities take one design, not a batch")
    partials = static_partials(model.derivation)
    got = partials.evaluate(model.values)
    dv = value_jacobian(model, names)
    jac = np.array([dv.get(s.name, np.zeros(len(names))) for s in partials.symbols])  # (S, N)
    out = {q: (value, grad @ jac) for q, (value, grad) in got.items()
           if q != "modal_stiffness"}
    value, grad = got["modal_stiffness"]
    out["modal_stiffness"] = (value, np.einsum("sij,sn->nij", grad, jac))
    return out
