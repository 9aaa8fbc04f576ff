"""Mode-decoupling certificate: which modes the interconnection couples, exactly.

The certificate is ``Phi^T K_i Phi`` in the bounce/roll/pitch/warp basis,
with ``K_i`` the interconnection (network and anti-roll bars), and the same
for the valves' damping. An off-diagonal term is

- ``structural`` when it expands to 0 for every parameter value;
- ``relations`` when it is 0 once the parameters that are equal in the file
  are set equal (each relation used is listed: equal areas, equal volume
  stiffnesses, ...), an exact symbolic test, not a floating-point threshold;
- ``coupled`` otherwise (its value is given).

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from itertools import combinations

import numpy as np
import sympy as sp

from hydronet.circuit.modes import MODES
from hydronet.statics.symbolic import Derivation

STIFFENS_FRACTION = 0.01
"""``stiffens`` means the interconnection adds more than this fraction of the springs' rate."""


@dataclass(frozen=True)
class Pair:
    """Verdict on one off-diagonal term of a modal matrix."""

    modes: tuple[str, str]
    status: str            # structural, relations or coupled
    value: float           # numeric value at the file's parameters
    relations: tuple[str, ...] = ()
    expression: str = ""

    @property
    def decoupled(self) -> bool:
        return self.status != "coupled"


class Relations:
    """Equalities among a derivation's parameters, from the file's values.

    Parameters of one kind (areas, volume stiffnesses, rates, ...) with
    identical values are one group; applying the relations replaces each
    group by its first member. Groups are read from the derivation's symbols
    when used, so symbols created later (resistances, say) are included.
    """

    def __init__(self, der: Derivation, values: dict[str, float]):
        self.der = der
        self.values = values

    RTOL = 1e-12
    """Values equal to this relative tolerance are equal (derived values such as volume
    stiffnesses reach the same number by different arithmetic)."""

    @property
    def groups(self) -> list[list[sp.Symbol]]:
        bins: dict[str, list[tuple[float, sp.Symbol]]] = defaultdict(list)
        for name, sym in self.der.symbols.items():
            if name in self.values and np.ndim(self.values[name]) == 0:
                bins[self.der.kinds[sym]].append((float(self.values[name]), sym))
        groups = []
        for items in bins.values():
            items.sort(key=lambda vs: vs[0])
            current = [items[0]]
            for value, sym in items[1:]:
                if abs(value - current[0][0]) <= self.RTOL * max(abs(value), abs(current[0][0])):
                    current.append((value, sym))
                else:
                    groups.append(current)
                    current = [(value, sym)]
            groups.append(current)
        return [[s for _, s in sorted(g, key=lambda vs: vs[1].name)] for g in groups if len(g) > 1]

    def substitution(self, groups=None) -> dict[sp.Symbol, sp.Symbol]:
        return {s: g[0] for g in (self.groups if groups is None else groups) for s in g[1:]}

    def apply(self, expr: sp.Expr, groups=None) -> sp.Expr:
        """``expr`` with each group (default: all) replaced by its first member."""
        return expr.xreplace(self.substitution(groups))

    def display(self, expr: sp.Expr) -> sp.Expr:
        """``expr`` with each group replaced by one symbol named after all its members,
        such as ``cyl_{FL,FR,RL,RR}.A_top`` or ``k_{A,B}``, for printing."""
        subs = {}
        for g in self.groups:
            merged = sp.Symbol(merged_name([s.name for s in g]), positive=True)
            subs.update({s: merged for s in g})
        return expr.xreplace(subs)

    def used_by(self, expr: sp.Expr) -> tuple[str, ...]:
        """The relations that change ``expr`` when applied, as ``a = b = c`` strings."""
        free = expr.free_symbols
        return tuple(" = ".join(s.name for s in g) for g in self.groups if free & set(g[1:]))

    def needed_for_zero(self, expr: sp.Expr) -> tuple[str, ...]:
        """A minimal set of relations under which ``expr`` is exactly zero (greedy)."""
        free = expr.free_symbols
        keep = [g for g in self.groups if free & set(g[1:])]
        for g in list(keep):
            trial = [h for h in keep if h is not g]
            if is_zero(self.apply(expr, trial)):
                keep = trial
        return tuple(" = ".join(s.name for s in g) for g in keep)


def merged_name(names: list[str]) -> str:
    """One name for equal parameters: the common prefix and suffix around their differences,
    cut at ``_`` or ``.``: ``["cyl_FL.A_top", "cyl_RR.A_top"]`` -> ``cyl_{FL,RR}.A_top``."""
    import os

    prefix = os.path.commonprefix(names)
    suffix = os.path.commonprefix([n[::-1] for n in names])[::-1]
    while prefix and prefix[-1] not in "_.":
        prefix = prefix[:-1]
    while suffix and suffix[0] not in "_.":
        suffix = suffix[1:]
    middles = [n[len(prefix):len(n) - len(suffix)] for n in names]
    return f"{prefix}{{{','.join(middles)}}}{suffix}"


def is_zero(expr: sp.Expr) -> bool:
    """Exact zero test of a rational expression (numerator expands to 0)."""
    expr = sp.expand(expr)
    if expr == 0:
        return True
    return sp.expand(sp.numer(sp.together(expr))) == 0


def classify(matrix: sp.Matrix, numeric: np.ndarray, relations: Relations) -> list[Pair]:
    """Verdicts on the off-diagonal terms of a 4 x 4 modal matrix."""
    pairs = []
    for i, j in combinations(range(4), 2):
        term = matrix[i, j]
        modes = (MODES[i], MODES[j])
        if is_zero(term):
            pairs.append(Pair(modes, "structural", 0.0))
        elif is_zero(relations.apply(term)):
            pairs.append(Pair(modes, "relations", 0.0, relations.needed_for_zero(term)))
        else:
            pairs.append(Pair(modes, "coupled", float(numeric[i, j]),
                              expression=str(sp.factor(relations.apply(term)))))
    return pairs


@dataclass
class Claims:
    """Evaluation of a circuit's ``[expect]`` block."""

    results: dict[str, bool] = field(default_factory=dict)
    reasons: dict[str, str] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return all(self.results.values())


def evaluate_claims(expect: dict, pairs: list[Pair], modal: sp.Matrix, modal_num: np.ndarray,
                    spring_num: np.ndarray, stiffness: dict[str, sp.Expr],
                    relations: Relations) -> Claims:
    """Check each claim of ``expect`` against the certificate.

    Claims: ``decoupled`` (true, or a list of modes with no off-diagonal
    term), ``coupled`` (mode pairs such as ``"roll-warp"`` that must keep an
    off-diagonal term), ``stiffens`` (adds more than 1 % of the springs' modal rate, or
    anything where there are no springs), ``unchanged`` (adds exactly
    nothing), ``zero_stiffness`` (the total mode stiffness is exactly 0).
    """
    claims = Claims()
    if "decoupled" in expect:
        want = expect["decoupled"]
        modes = set(MODES) if want is True else set(want or ())
        bad = [p for p in pairs if not p.decoupled and set(p.modes) & modes]
        if want is False:
            ok = any(not p.decoupled for p in pairs)
            claims.results["decoupled"] = ok
            claims.reasons["decoupled"] = "some modes are coupled" if ok else "all decoupled"
        else:
            claims.results["decoupled"] = not bad
            claims.reasons["decoupled"] = ("no off-diagonal term" if not bad else "coupled: " +
                                           ", ".join("-".join(p.modes) for p in bad))
    for text in expect.get("coupled", []):
        want = set(text.split("-"))
        pair = next(p for p in pairs if set(p.modes) == want)
        claims.results[f"coupled {text}"] = not pair.decoupled
        claims.reasons[f"coupled {text}"] = (f"coupled: {pair.value:.6g} N/m" if not pair.decoupled
                                             else f"decoupled ({pair.status})")
    for mode in expect.get("stiffens", []):
        i = MODES.index(mode)
        added, springs = modal_num[i, i], spring_num[i, i]
        ok = bool(added > STIFFENS_FRACTION * springs if springs > 0 else added > 0)
        claims.results[f"stiffens {mode}"] = ok
        claims.reasons[f"stiffens {mode}"] = (f"adds {added:.6g} N/m to springs' "
                                              f"{springs:.6g} N/m")
    for mode in expect.get("unchanged", []):
        i = MODES.index(mode)
        ok = is_zero(relations.apply(modal[i, i]))
        claims.results[f"unchanged {mode}"] = ok
        claims.reasons[f"unchanged {mode}"] = ("adds exactly nothing" if ok else
                                               f"adds {modal_num[i, i]:.6g} N/m")
    for mode in expect.get("zero_stiffness", []):
        ok = is_zero(relations.apply(stiffness[mode]))
        claims.results[f"zero_stiffness {mode}"] = ok
        claims.reasons[f"zero_stiffness {mode}"] = ("exactly zero" if ok else "not zero")
    return claims
