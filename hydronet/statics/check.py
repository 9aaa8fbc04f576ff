"""The ``hydronet check`` verb: D-matrices, per-volume mode response, certificate, claims.

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from hydronet.circuit.components import CORNERS
from hydronet.circuit.loader import Circuit
from hydronet.circuit.modes import MODES, UNITS
from hydronet.errors import HydronetError
from hydronet.statics.certificate import (
    Claims,
    Pair,
    classify,
    evaluate_claims,
    is_zero,
    said,
    words,
)
from hydronet.statics.model import SuspensionModel
from hydronet.statics.roles import CircuitRole
from hydronet.statics.numeric import evaluate
from hydronet.statics.stiffness import StiffnessResult, mode_stiffness
from hydronet.tables import Tidy

DOF_NAMES = ("z_FL", "z_FR", "z_RL", "z_RR", "z_0", "phi", "theta")
"""The 7-DOF coordinates, the columns of ``L`` and rows of ``D1``: wheel heights (m), body
heave (m), roll and pitch (rad), ISO 8855 axes."""

LEGEND = {
    "X": "strut deflections X_FL..X_RR (m, + in bump)",
    "q": "the 7-DOF coordinates z_FL..z_RR (wheel heights, m), z_0 (body heave, m), phi "
         "(roll, rad), theta (pitch, rad)",
    "L": "X = L q",
    "S": "chamber squeeze per unit strut deflection (+1 squeezed in bump)",
    "A": "chamber areas (m^2)",
    "D1": "L^T S^T",
    "D2": "chamber to fluid volume (1 = joined)",
    "G": "D2^T A S, oil pushed into each volume per unit strut deflection (m^2)",
    "K_i": "strut-space stiffness of the interconnection (network and anti-roll bars, N/m)",
    "K_springs": "the corner springs (N/m)",
    "C_valves": "the valves' damping (N s/m)",
    "{a,b}": "parameters equal in the file, named together (cyl_{FL,FR}.A_top)",
    "Phi": "the unit corner patterns (columns; strut deflection in m at FL FR RL RR): bounce "
           "(+1 +1 +1 +1), roll (+1 -1 +1 -1), pitch (+1 +1 -1 -1), warp (+1 -1 -1 +1)",
}
"""Every symbol that ``hydronet check`` prints, defined once."""


@dataclass(repr=False)
class CheckResult(Tidy):
    """Everything ``hydronet check`` reports for one circuit.

    Attributes
    ----------
    model : SuspensionModel
        The suspension at its working point.
    modal_stiffness : ndarray (4, 4)
        ``Phi^T K_i Phi``: the interconnection (network and anti-roll bars) in the basis of
        unit corner patterns, N/m per m of pattern (the certificate's matrix).
    spring_modal_stiffness : ndarray (4, 4)
        ``Phi^T K_springs Phi``: the corner springs alone in the same basis, N/m.
    modal_damping : ndarray (4, 4) or None
        ``Phi^T C_valves Phi`` in the same basis, N s/m (None when not defined).
    pairs : list of Pair
        Verdict on each off-diagonal stiffness term.
    damping_pairs : list of Pair or None
        The same for the valves' damping (None when not defined).
    volumes : dict
        Fluid volume -> mode -> oil pushed in per unit corner pattern (m^3/m).
    volume_modes : dict
        Fluid volume -> the modes it responds to (exactly, given the file's equalities).
    claims : Claims
        The ``[expect]`` claims and whether each holds.
    stiffness : StiffnessResult
        The mode stiffnesses in the thesis's definitions (eqs 3.1-3.4; bounce N/m, roll,
        pitch, warp N m/rad), the same numbers as ``hydronet stiffness``.
    damping_note : str
        Why the valve damping is not defined, when it is not.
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
    stiffness: StiffnessResult
    damping_note: str = ""
    same: dict[str, bool] = field(default_factory=dict)
    """Mode -> whether the whole suspension's mode stiffness is exactly the springs'."""

    @property
    def decoupled(self) -> bool:
        """No off-diagonal stiffness term remains at the file's parameters."""
        return all(p.decoupled for p in self.pairs)

    @property
    def passed(self) -> bool:
        """Every ``[expect]`` claim holds."""
        return self.claims.passed

    def verdict(self) -> str:
        """The stiffness certificate in one line, naming the coupled pairs and the modes
        decoupled from all others."""
        return stiffness_verdict([p.modes for p in self.pairs if not p.decoupled])

    def matrices(self) -> dict[str, sp.Matrix]:
        """The symbolic D-matrices: L, S, A, D1 = L^T S^T, D2 (= D, chamber to volume), G."""
        d = self.model.derivation
        return {"L": d.L, "S": d.S, "A": d.A, "D1": d.D1, "D2": d.D, "G": d.G}

    def labels(self) -> dict[str, tuple[list[str], list[str]]]:
        """Row and column names of each matrix of :meth:`matrices`."""
        der = self.model.derivation
        chambers = [ch.key for ch in der.chambers]
        struts = [f"X_{c}" for c in CORNERS]
        return {"L": (struts, list(DOF_NAMES)), "S": (chambers, struts),
                "A": (chambers, chambers),
                "D1": (list(DOF_NAMES), [f"c{k + 1}" for k in range(len(chambers))]),
                "D2": (chambers, der.volume_names), "G": (der.volume_names, struts)}

    def to_dict(self) -> dict:
        """JSON-ready dictionary (the CLI's ``--json``)."""
        der = self.model.derivation
        st = self.stiffness
        return {
            "name": self.model.circuit.name,
            "linearisation": self.model.linearisation,
            "modes": list(MODES),
            "mode_stiffness": {
                "definition": "thesis eqs 3.1-3.4 (as hydronet stiffness)",
                "units": dict(UNITS),
                "total": dict(st.stiffness), "springs": dict(st.spring_stiffness),
                "added": {m: 0.0 if self.same.get(m) else st.stiffness[m] - st.spring_stiffness[m]
                          for m in MODES}},
            "pattern_basis": {
                "legend": "Phi: " + LEGEND["Phi"],
                "unit": "N/m per m of pattern (stiffness), N s/m (damping)",
                "interconnection": self.modal_stiffness.tolist(),
                "springs": self.spring_modal_stiffness.tolist(),
                "valve_damping": None if self.modal_damping is None else
                self.modal_damping.tolist()},
            "modal_stiffness": self.modal_stiffness.tolist(),
            "spring_modal_stiffness": self.spring_modal_stiffness.tolist(),
            "modal_damping": None if self.modal_damping is None else self.modal_damping.tolist(),
            "decoupled": self.decoupled,
            "verdict": self.verdict(),
            "pairs": [_pair_dict(p) for p in self.pairs],
            "damping_pairs": None if self.damping_pairs is None else
            [_pair_dict(p) for p in self.damping_pairs],
            "volumes": self.volumes,
            "volume_modes": self.volume_modes,
            "chambers": [ch.key for ch in der.chambers],
            "volume_nets": {v.name: list(v.nets) for v in der.network.volumes},
            "matrices": {k: {"rows": self.labels()[k][0], "columns": self.labels()[k][1],
                             "entries": [[str(e) for e in row] for row in m.tolist()]}
                         for k, m in self.matrices().items()},
            "claims": self.claims.to_list(),
            "expect": dict(self.claims.results),
            "expect_reasons": dict(self.claims.reasons),
            "passed": self.passed,
        }

    def rows(self) -> list[dict]:
        """One row per mode pair (stiffness and valve damping) and per claim."""
        name = self.model.circuit.name
        rows = [{"configuration": name, "kind": f"{what} pair", "item": "-".join(p.modes),
                 "result": p.status, "value": p.value,
                 "unit": "N/m (pattern basis)" if what == "stiffness" else "N s/m (pattern basis)",
                 "detail": p.expression or "; ".join(p.relations)}
                for what, pairs in (("stiffness", self.pairs),
                                    ("valve damping", self.damping_pairs or []))
                for p in pairs]
        rows += [{"configuration": name, "kind": "claim", "item": c["label"],
                  "result": "PASS" if c["passed"] else "FAIL", "value": float("nan"),
                  "unit": "", "detail": c["reason"]} for c in self.claims.to_list()]
        return rows

    def roles(self) -> list[CircuitRole]:
        """What each circuit (fluid volume) does: the modes it stiffens and its share of
        stiffness in each (:mod:`hydronet.statics.roles`)."""
        nets = {v.name: tuple(v.nets) for v in self.model.circuit.network.volumes}
        return [CircuitRole(name, nets.get(name, ()), resp) for name, resp in
                self.volumes.items()]

    def _repr_html_(self) -> str:
        """Jupyter's view: the verdict, the certificate as a 4 x 4 table of the mode pairs
        (structurally zero, zero given the file's equalities, or coupled with its value), the
        claims, and the whole text report folded."""
        import html
        status = {(p.modes[0], p.modes[1]): p for p in self.pairs}
        colours = {"structural": "#e6f4e6", "relations": "#eef6ff", "coupled": "#fde8e8"}
        head = "".join(f"<th>{m}</th>" for m in MODES)
        rows = []
        for a in MODES:
            cells = []
            for b in MODES:
                p = status.get((a, b)) or status.get((b, a))
                if a == b or p is None:
                    cells.append(f"<td>{self.modal_stiffness[MODES.index(a), MODES.index(b)]:,.0f}"
                                 "</td>")
                else:
                    text = {"structural": "0 (structural)", "relations": "0 (given equal "
                            "parameters)"}.get(p.status, f"coupled: {p.value:,.0f}")
                    cells.append(f"<td style='background:{colours[p.status]}'>{text}</td>")
            rows.append(f"<tr><th>{a}</th>{''.join(cells)}</tr>")
        claims = "".join(f"<li>{html.escape(line)}</li>" for line in self.claims.lines())
        return (f"<div><p><b>{html.escape(self.model.circuit.name)}</b>: "
                f"{html.escape(self.verdict())}</p>"
                "<table><caption>certificate: Phi^T K_i Phi, the interconnection in the unit "
                "corner-pattern basis (N/m per m of pattern)</caption>"
                f"<tr><th></th>{head}</tr>{''.join(rows)}</table>"
                f"<ul>{claims or '<li>no [expect] claims</li>'}</ul>"
                f"<details><summary>full report</summary><pre>"
                f"{html.escape(self.report())}</pre></details></div>")

    def __repr__(self) -> str:
        return (f"CheckResult({self.model.circuit.name!r}, verdict={self.verdict()!r}, "
                f"claims={sum(self.claims.results.values())}/{len(self.claims.results)} pass)")

    def report(self) -> str:
        """Plain-text report for the terminal."""
        der = self.model.derivation
        st = self.stiffness
        out = [f"{self.model.circuit.name}: {self.model.circuit.description}".rstrip(": ")]
        hydraulic = ("S", "A", "D1", "D2", "G")
        legend = [f"{k}: {v}" for k, v in LEGEND.items() if der.chambers or k not in hydraulic]
        out += _wrapped("legend: " + "; ".join(legend) + ".", "  ", "    ")
        out += _wrapped("chambers (rows of S, A, D2; columns c1.. of D1): " + (", ".join(
            f"c{k + 1}={ch.key}" for k, ch in enumerate(der.chambers)) or "none"), "  ", "    ")
        out += _wrapped("fluid volumes (columns of D2): " + ("; ".join(
            v.name + (f" = {' + '.join(v.nets)}" if len(v.nets) > 1 else "")
            for v in der.network.volumes) or "none"), "  ", "    ")
        labels = self.labels()
        for name, m in self.matrices().items():
            if m.shape[0] and m.shape[1]:
                out.extend(_symbolic_lines(name, m, *labels[name]))
        if self.volumes:
            out.append("  oil pushed into each volume per unit corner pattern Phi (m^3 per m):")
            out.append(f"    {'volume':<12}" + "".join(f"{m:>12}" for m in MODES) +
                       "   responds to")
            for name, resp in self.volumes.items():
                out.append(f"    {name:<12}" + "".join(f"{resp[m]:12.4g}" for m in MODES)
                           + "   " + (", ".join(self.volume_modes[name]) or "nothing"))
            out.append("  what each circuit does (share of its stiffness k r r^T over the unit "
                       "corner patterns):")
            for role in self.roles():
                out.append(f"    {role.volume}: {role.words()}")
        out.append("  mode stiffness (thesis definitions, eqs 3.1-3.4; the numbers of "
                   "hydronet stiffness):")
        out.append(f"    {'mode':<8}{'springs alone':>15}{'whole suspension':>18}"
                   f"{'added':>14}  unit")
        for m in MODES:
            total, springs = st.stiffness[m], st.spring_stiffness[m]
            added = 0.0 if self.same[m] else total - springs  # exact zeros print as 0
            if self.same[m]:
                total = springs
            out.append(f"    {m:<8}{springs:15.6g}{total:18.6g}{added:14.6g}  {UNITS[m]}")
        out.append("  certificate: Phi^T K_i Phi, the interconnection in the corner-pattern "
                   "basis (N/m per m of pattern);")
        out.append("    only its off-diagonal zeros are claimed, and they do not depend on "
                   "how the patterns are scaled:")
        out.extend(_matrix_lines(self.modal_stiffness))
        out.append("    corner springs alone, Phi^T K_springs Phi (N/m), for comparison:")
        out.extend(_matrix_lines(self.spring_modal_stiffness))
        total = self.modal_stiffness + self.spring_modal_stiffness
        out.append("  stiffness coupling by pair (ratio = term / sqrt of the two diagonal "
                   "terms of the whole suspension):")
        out.extend(_pair_lines(self.pairs, total, "N/m"))
        valves = [c for c in self.model.circuit.components.values()
                  if c.type_name in ("valve", "pipe")]
        if self.damping_pairs is not None and not valves:
            out.append("  valve damping: no valve or pipe in the circuit")
        elif self.damping_pairs is not None:
            out.append("  valve damping, Phi^T C_valves Phi (N s/m per m/s of pattern):")
            out.extend(_matrix_lines(self.modal_damping))
            out.extend(_pair_lines(self.damping_pairs, self.modal_damping, "N s/m"))
        else:
            out.append(f"  valve damping: {self.damping_note}")
        out.append(f"  verdict (stiffness): {self.verdict()}")
        if self.damping_pairs is not None and valves:
            bad = [p for p in self.damping_pairs if not p.decoupled]
            out.append("  verdict (valve damping): " + (
                "coupled: " + ", ".join("-".join(p.modes) for p in bad) if bad else
                "decoupled: no off-diagonal damping term"))
        out += ["  " + line for line in self.claims.lines()]
        return "\n".join(out)


def stiffness_verdict(coupled: list[tuple[str, str]]) -> str:
    """The stiffness certificate in one line, from the pairs of modes that stay coupled.

    Parameters
    ----------
    coupled : list of (str, str)
        The coupled pairs, in :data:`MODES` order.

    Returns
    -------
    str
        ``decoupled: ...``, or ``coupled: roll-warp; bounce and pitch decoupled from every
        other mode``.
    """
    if not coupled:
        return "decoupled: no off-diagonal stiffness term between any two modes"
    touched = {m for pair in coupled for m in pair}
    free = [m for m in MODES if m not in touched]
    return ("coupled: " + ", ".join("-".join(pair) for pair in coupled) +
            (f"; {words(free)} decoupled from every other mode" if free else ""))


def check(circuit: Circuit | SuspensionModel, linearisation: str = "polytropic") -> CheckResult:
    """Decoupling certificate and ``[expect]`` claims of a suspension.

    Parameters
    ----------
    circuit : Circuit or SuspensionModel
        The suspension (a model keeps its own linearisation).
    linearisation : {"polytropic", "thesis"}
        Gas linearisation at the working point.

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
    stiffness = mode_stiffness(model)
    springs_expr = der.mode_stiffness(der.K_springs)
    claims = evaluate_claims(model.circuit.expect, pairs, modal, der.stiffness,
                             springs_expr, stiffness.stiffness,
                             stiffness.spring_stiffness, rel)
    same = {m: is_zero(rel.apply(der.stiffness[m] - springs_expr[m])) for m in MODES}
    return CheckResult(model, modal_num, spring_num, modal_damping, pairs, damping_pairs,
                       volumes, volume_modes, claims, stiffness, note, same)


def _exact_zeros(matrix: sp.Matrix, numeric: np.ndarray, rel) -> np.ndarray:
    """``numeric`` with the entries that are exactly zero (given the relations) set to 0."""
    out = np.array(numeric, float)
    for i in range(matrix.shape[0]):
        for j in range(matrix.shape[1]):
            if is_zero(rel.apply(matrix[i, j])):
                out[i, j] = 0.0
    return out


def _wrapped(text: str, first: str, rest: str, width: int = 96) -> list[str]:
    import textwrap
    return textwrap.wrap(text, width, initial_indent=first, subsequent_indent=rest,
                         break_on_hyphens=False)


def _pair_dict(p: Pair) -> dict:
    return {"modes": list(p.modes), "status": p.status, "value": p.value,
            "relations": list(p.relations), "expression": p.expression}


def _symbolic_lines(name: str, m: sp.Matrix, rows: list[str], cols: list[str]) -> list[str]:
    """A symbolic matrix with named rows and columns (a diagonal matrix as its diagonal)."""
    if m.is_square and m.is_diagonal() and m.shape[0] > 1:
        return _wrapped(f"{name} = diag({', '.join(sp.sstr(m[i, i]) for i in range(m.shape[0]))})"
                        " in the order of the chambers", "  ", "    ")
    cells = [[sp.sstr(e) for e in row] for row in m.tolist()]
    width = max([len(c) for row in cells for c in row] + [len(c) for c in cols])
    head = max(len(r) for r in rows)
    lines = [f"  {name} ({m.shape[0]} x {m.shape[1]}):",
             f"    {'':<{head}}  " + " ".join(c.rjust(width) for c in cols)]
    lines += [f"    {r:<{head}} [" + " ".join(c.rjust(width) for c in row) + "]"
              for r, row in zip(rows, cells)]
    return lines


def _matrix_lines(m: np.ndarray) -> list[str]:
    lines = [f"      {'':<8}" + "".join(f"{x:>13}" for x in MODES)]
    for i, mode in enumerate(MODES):
        lines.append(f"      {mode:<8}" + "".join(f"{m[i, j]:13.6g}" for j in range(4)))
    return lines


def _pair_lines(pairs: list[Pair], total: np.ndarray, unit: str) -> list[str]:
    lines = []
    for p in pairs:
        i, j = MODES.index(p.modes[0]), MODES.index(p.modes[1])
        scale = np.sqrt(abs(total[i, i] * total[j, j]))
        ratio = f", ratio {p.value / scale:.3g}" if scale > 0 else ""
        text = {"structural": "decoupled (structurally: zero for any parameters)",
                "relations": "decoupled given " + said(p.relations),
                "coupled": f"COUPLED: {p.value:.6g} {unit}{ratio} = {p.expression}"}[p.status]
        lines.append(f"    {p.modes[0]}-{p.modes[1]}: {text}")
    return lines
