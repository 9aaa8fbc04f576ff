"""Mode stiffness (and damping) of a suspension: the ``hydronet stiffness`` verb.

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from hydronet.circuit.loader import Circuit
from hydronet.circuit.modes import MODES, UNITS
from hydronet.errors import HydronetError
from hydronet.statics.certificate import is_zero
from hydronet.statics.model import SuspensionModel
from hydronet.statics.numeric import evaluate
from hydronet.tables import Tidy

DAMPING_UNITS = {"bounce": "N s/m", "roll": "N m s/rad", "pitch": "N m s/rad",
                 "warp": "N m s/rad"}


@dataclass(repr=False)
class StiffnessResult(Tidy):
    """Mode stiffnesses of one circuit.

    Attributes
    ----------
    name : str
        The suspension's name.
    stiffness : dict
        Mode -> stiffness (bounce N/m; roll, pitch, warp N m/rad).
    spring_stiffness : dict
        The same for the corner springs alone.
    damping : dict or None
        Mode -> damping of dampers and valves (infinite accumulators), or
        None when a valve has no linear resistance.
    expressions : dict
        Mode -> sympy expression, with the file's equal parameters merged into one symbol
        named after all of them (``k_{A,B}``).
    relations : list of str
        The equalities used to merge parameters in ``expressions``.
    linearisation : str
        Gas linearisation used.
    volumes : dict
        Fluid volume -> working pressure (Pa), stiffness dp/dV (Pa/m^3), load bearing.
    """

    name: str
    stiffness: dict[str, float]
    spring_stiffness: dict[str, float]
    damping: dict[str, float] | None
    expressions: dict[str, sp.Expr]
    relations: list[str]
    linearisation: str
    volumes: dict[str, dict] = field(default_factory=dict)
    damping_note: str = ""

    def to_dict(self) -> dict:
        """JSON-ready dictionary (the CLI's ``--json``)."""
        out: dict = {m: self.stiffness[m] for m in MODES}
        out["units"] = dict(UNITS)
        out["linearisation"] = self.linearisation
        out["name"] = self.name
        out["spring_stiffness"] = dict(self.spring_stiffness)
        out["damping"] = self.damping
        out["damping_units"] = dict(DAMPING_UNITS)
        out["volumes"] = self.volumes
        return out

    def rows(self) -> list[dict]:
        """One row per mode: stiffness of the suspension and of the springs, damping."""
        return [{"configuration": self.name, "mode": m, "stiffness": self.stiffness[m],
                 "spring_stiffness": self.spring_stiffness[m], "unit": UNITS[m],
                 "damping": self.damping[m] if self.damping else float("nan"),
                 "damping_unit": DAMPING_UNITS[m]} for m in MODES]

    def __repr__(self) -> str:
        values = ", ".join(f"{m}={self.stiffness[m]:.6g} {UNITS[m]}" for m in MODES)
        return f"StiffnessResult({self.name!r}, {values})"

    def table(self, symbolic: bool = False) -> str:
        """Plain-text table for the terminal.

        Parameters
        ----------
        symbolic : bool
            Also print the sympy expression of each mode stiffness.

        Returns
        -------
        str
        """
        lines = [f"{self.name}: mode stiffness (thesis definitions, eqs 3.1-3.4; "
                 f"{self.linearisation} gas linearisation)"]
        lines.append(f"  {'mode':<7} {'stiffness':>14} {'springs alone':>14} {'damping':>14}")
        for m in MODES:
            damp = f"{self.damping[m]:14.6g}" if self.damping else f"{'-':>14}"
            lines.append(f"  {m:<7} {self.stiffness[m]:14.6g} {self.spring_stiffness[m]:14.6g} "
                         f"{damp}  {UNITS[m]}, {DAMPING_UNITS[m]}")
        if self.damping_note:
            lines.append(f"  damping: {self.damping_note}")
        for name, v in self.volumes.items():
            lines.append(f"  volume {name}: p = {v['pressure']:.6g} Pa"
                         f"{' (from the static load)' if v['load_bearing'] else ''}, "
                         f"dp/dV = {v['stiffness']:.6g} Pa/m^3")
        if symbolic:
            lines.append("  legend: k_<volume>: volume stiffness dp/dV (Pa/m^3); <cylinder>.A_top, "
                         "A_bottom, <strut>.A: chamber areas (m^2); <spring>.rate (N/m), "
                         "<bar>.rate (N m/rad); w_f, w_r: track widths (m); l_f, l_r: CG to "
                         "front and rear axle (m); {a,b} in a name: parameters equal in the "
                         "file, merged")
            if self.relations:
                lines.append("  with " + "; ".join(self.relations))
            for m in MODES:
                lines.append(f"  K_{m} = {self.expressions[m]}")
        return "\n".join(lines)


def mode_stiffness(circuit: Circuit | SuspensionModel,
                   linearisation: str = "polytropic") -> StiffnessResult:
    """Linear mode stiffness of a suspension at its working point.

    Parameters
    ----------
    circuit : Circuit or SuspensionModel
        The suspension.
    linearisation : {"polytropic", "thesis"}
        Gas linearisation (ignored when a model is passed).

    Returns
    -------
    StiffnessResult
    """
    model = SuspensionModel.of(circuit, linearisation)
    der, values, rel = model.derivation, model.values, model.relations
    stiffness = _numbers(der, der.K_s, values, rel)
    springs = _numbers(der, der.K_springs, values, rel)
    damping, note = None, ""
    try:
        damping = _numbers(der, der.C_dampers + model.valve_damping(), values, rel)
        note = "shock absorbers and valves with infinite accumulators (thesis 5.2.3)"
    except HydronetError as exc:
        note = f"not available: {exc}"
    expressions = {m: _compact(rel.display(e)) for m, e in der.stiffness.items()}
    used = sorted({r for e in der.stiffness.values() for r in rel.used_by(e)})
    volumes = {name: {"pressure": s.pressure, "stiffness": s.stiffness(model.linearisation),
                      "load_bearing": s.load_bearing} for name, s in model.states.items()}
    return StiffnessResult(model.circuit.name, stiffness, springs, damping, expressions, used,
                           model.linearisation, volumes, note)


def _numbers(der, k: sp.Matrix, values, rel) -> dict[str, float]:
    """Mode values of a strut-space matrix; exact zeros as 0, warp 0 without roll stiffness."""
    exprs = der.stiffness if k is der.K_s else der.mode_stiffness(k)
    out = {m: 0.0 if is_zero(rel.apply(e)) else evaluate(e, der, values)
           for m, e in exprs.items()}
    det, total = der.warp_parts(k)
    scale = max(abs(out["roll"]), abs(out["bounce"]), 1.0)
    if is_zero(rel.apply(total)) or abs(evaluate(total, der, values)) <= 1e-12 * scale:
        out["warp"] = 0.0
    return out


def _compact(expr: sp.Expr) -> sp.Expr:
    """A short form for printing: factor small expressions, cancel quotients."""
    num, den = sp.fraction(sp.together(expr))
    if den == 1:
        return sp.factor(sp.expand(num))
    return sp.factor(sp.cancel(num / den))
