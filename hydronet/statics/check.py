"""The ``hydronet check`` verb: D-matrices, per-volume mode response, certificate, claims.

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from hydronet.circuit.loader import Circuit
from hydronet.circuit.modes import MODES
from hydronet.errors import HydronetError
from hydronet.statics.certificate import (
    Claims,
    Pair,
    classify,
    evaluate_claims,
    is_zero,
)
from hydronet.statics.model import SuspensionModel
from hydronet.statics.numeric import evaluate


@dataclass
class CheckResult:
    """Everything ``hydronet check`` reports for one circuit.

    Attributes
    ----------
    modal_stiffness : ndarray (4, 4)
        ``Phi^T K_i Phi``: the interconnection (network and anti-roll bars), N/m.
    spring_modal_stiffness : ndarray (4, 4)
        ``Phi^T K_springs Phi``: the corner springs alone, N/m.
    pairs : list of Pair
        Verdict on each off-diagonal stiffness term.
    damping_pairs : list of Pair or None
        The same for the valves' damping (None when not defined).
    volumes : dict
        Fluid volume -> mode -> oil pushed in per unit mode deflection (m^3/m).
    claims : Claims
        The ``[expect]`` claims and whether each holds.
    """

    model: SuspensionModel
    modal_stiffness: np.ndarray
    spring_modal_stiffness: np.ndarray
    modal_damping: np.ndarray | None
    pairs: list[Pair]
    damping_pairs: list[Pair] | None
    volumes: dict[str, dict[str, float]]
    volume_modes: dict[str, list[str]]
    claims: Claims
    damping_note: str = ""

    @property
    def decoupled(self) -> bool:
        """No off-diagonal stiffness term remains at the file's parameters."""
        return all(p.decoupled for p in self.pairs)

    @property
    def passed(self) -> bool:
        return self.claims.passed

    def matrices(self) -> dict[str, sp.Matrix]:
        """The symbolic D-matrices: L, S, A, D1 = L^T S^T, D2 (= D, chamber to volume), G."""
        d = self.model.derivation
        return {"L": d.L, "S": d.S, "A": d.A, "D1": d.D1, "D2": d.D, "G": d.G}

    def to_dict(self) -> dict:
        """JSON-ready dictionary (the CLI's ``--json``)."""
        der = self.model.derivation
        return {
            "name": self.model.circuit.name,
            "linearisation": self.model.linearisation,
            "modes": list(MODES),
            "modal_stiffness": self.modal_stiffness.tolist(),
            "spring_modal_stiffness": self.spring_modal_stiffness.tolist(),
            "modal_damping": None if self.modal_damping is None else self.modal_damping.tolist(),
            "decoupled": self.decoupled,
            "pairs": [_pair_dict(p) for p in self.pairs],
            "damping_pairs": None if self.damping_pairs is None else
            [_pair_dict(p) for p in self.damping_pairs],
            "volumes": self.volumes,
            "volume_modes": self.volume_modes,
            "chambers": [ch.key for ch in der.chambers],
            "volume_nets": {v.name: list(v.nets) for v in der.network.volumes},
            "matrices": {k: [[str(e) for e in row] for row in m.tolist()]
                         for k, m in self.matrices().items()},
            "expect": dict(self.claims.results),
            "expect_reasons": dict(self.claims.reasons),
            "passed": self.passed,
        }

    def report(self) -> str:
        """Plain-text report for the terminal."""
        der = self.model.derivation
        out = [f"{self.model.circuit.name}: {self.model.circuit.description}".rstrip(": "),
               f"  chambers (rows of S, A, D2): {', '.join(ch.key for ch in der.chambers)}",
               "  fluid volumes (columns of D2): " + ("; ".join(
                   v.name + (f" = {' + '.join(v.nets)}" if len(v.nets) > 1 else "")
                   for v in der.network.volumes) or "none")]
        for name, m in self.matrices().items():
            if m.shape[0] and m.shape[1]:
                out.extend(_symbolic_lines(name, m))
        out.append("  oil pushed into each volume per unit mode (m^3/m):")
        out.append(f"    {'volume':<12}" + "".join(f"{m:>12}" for m in MODES) + "   responds to")
        for name, resp in self.volumes.items():
            out.append(f"    {name:<12}" + "".join(f"{resp[m]:12.4g}" for m in MODES)
                       + "   " + (", ".join(self.volume_modes[name]) or "nothing"))
        out.append("  modal stiffness of the interconnection, Phi^T K_i Phi (N/m):")
        out.extend(_matrix_lines(self.modal_stiffness))
        out.append("  corner springs alone, Phi^T K_springs Phi (N/m):")
        out.extend(_matrix_lines(self.spring_modal_stiffness))
        out.append("  stiffness coupling:")
        out.extend(_pair_lines(self.pairs))
        if self.damping_pairs is not None:
            out.append("  valve damping, Phi^T C_valves Phi (N s/m):")
            out.extend(_matrix_lines(self.modal_damping))
            out.extend(_pair_lines(self.damping_pairs))
        else:
            out.append(f"  valve damping: {self.damping_note}")
        out.append(f"  verdict: {'decoupled' if self.decoupled else 'coupled'}")
        for claim, ok in self.claims.results.items():
            out.append(f"  expect {claim}: {'PASS' if ok else 'FAIL'} "
                       f"({self.claims.reasons[claim]})")
        return "\n".join(out)


def check(circuit: Circuit | SuspensionModel, linearisation: str = "polytropic") -> CheckResult:
    """Decoupling certificate and ``[expect]`` claims of a suspension.

    Parameters
    ----------
    circuit : Circuit or SuspensionModel
    linearisation : {"polytropic", "thesis"}

    Returns
    -------
    CheckResult
    """
    model = SuspensionModel.of(circuit, linearisation)
    der, values, rel = model.derivation, model.values, model.relations
    modal = der.modal(der.K_interconnection)
    modal_num = _exact_zeros(modal, evaluate(modal, der, values), rel)
    spring_num = evaluate(der.modal(der.K_springs), der, values)
    pairs = classify(modal, modal_num, rel)
    modal_damping = damping_pairs = None
    note = ""
    try:
        cv = der.modal(model.valve_damping())
        modal_damping = _exact_zeros(cv, evaluate(cv, der, values), rel)
        damping_pairs = classify(cv, modal_damping, rel)
    except HydronetError as exc:
        note = f"not available: {exc}"
    response = der.volume_response
    volumes, volume_modes = {}, {}
    resp_num = _exact_zeros(response, evaluate(response, der, values), rel) \
        if response.shape[0] else np.zeros((0, 4))
    for v, name in enumerate(der.volume_names):
        volumes[name] = {m: float(resp_num[v, i]) for i, m in enumerate(MODES)}
        volume_modes[name] = [m for i, m in enumerate(MODES)
                              if sp.expand(rel.apply(response[v, i])) != 0]
    claims = evaluate_claims(model.circuit.expect, pairs, modal, modal_num, spring_num,
                             der.stiffness, rel)
    return CheckResult(model, modal_num, spring_num, modal_damping, pairs, damping_pairs,
                       volumes, volume_modes, claims, note)


def _exact_zeros(matrix: sp.Matrix, numeric: np.ndarray, rel) -> np.ndarray:
    """``numeric`` with the entries that are exactly zero (given the relations) set to 0."""
    out = np.array(numeric, float)
    for i in range(matrix.shape[0]):
        for j in range(matrix.shape[1]):
            if is_zero(rel.apply(matrix[i, j])):
                out[i, j] = 0.0
    return out


def _pair_dict(p: Pair) -> dict:
    return {"modes": list(p.modes), "status": p.status, "value": p.value,
            "relations": list(p.relations), "expression": p.expression}


def _symbolic_lines(name: str, m: sp.Matrix) -> list[str]:
    """A symbolic matrix, one row a line (a diagonal matrix as its diagonal)."""
    if m.is_square and m.is_diagonal() and m.shape[0] > 1:
        return [f"  {name} = diag({', '.join(sp.sstr(m[i, i]) for i in range(m.shape[0]))})"]
    cells = [[sp.sstr(e) for e in row] for row in m.tolist()]
    width = max(len(c) for row in cells for c in row)
    lines = [f"  {name} ({m.shape[0]} x {m.shape[1]}) ="]
    lines += ["    [" + " ".join(c.rjust(width) for c in row) + "]" for row in cells]
    return lines


def _matrix_lines(m: np.ndarray) -> list[str]:
    lines = [f"    {'':<8}" + "".join(f"{x:>13}" for x in MODES)]
    for i, mode in enumerate(MODES):
        lines.append(f"    {mode:<8}" + "".join(f"{m[i, j]:13.6g}" for j in range(4)))
    return lines


def _pair_lines(pairs: list[Pair]) -> list[str]:
    lines = []
    for p in pairs:
        text = {"structural": "decoupled (structurally: zero for any parameters)",
                "relations": "decoupled given " + "; ".join(p.relations),
                "coupled": f"COUPLED: {p.value:.6g} = {p.expression}"}[p.status]
        lines.append(f"    {p.modes[0]}-{p.modes[1]}: {text}")
    return lines
