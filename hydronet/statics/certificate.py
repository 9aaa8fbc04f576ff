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
from functools import lru_cache
from itertools import combinations

import numpy as np
import sympy as sp

from hydronet.circuit.modes import MODES, PHI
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
        """Whether the term vanishes (structurally or given the file's relations)."""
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
    def rods(self) -> dict[sp.Symbol, tuple[sp.Expr, float]]:
        """Each double-acting chamber pair's annulus as ``A_top - A_rod``.

        ``A_bottom`` symbol -> (``A_top - A_rod`` with ``A_rod`` a new symbol, the rod area's
        value in m^2), for every component with a full-bore and an annulus chamber. Terms that
        cancel because rods are equal (``A_top - A_bottom`` alike at several corners, whatever
        the bores) are zero only in this form.
        """
        chambers: dict[str, dict[str, sp.Symbol]] = defaultdict(dict)
        for name, sym in self.der.symbols.items():
            comp, _, area = name.partition(".")
            if area in ("A_top", "A_bottom") and self.der.kinds.get(sym) == "area":
                chambers[comp][area] = sym
        out = {}
        for comp, pair in chambers.items():
            top, bottom = pair.get("A_top"), pair.get("A_bottom")
            if top is None or bottom is None or np.ndim(self.values.get(top.name, 0.0)):
                continue
            rod = sp.Symbol(f"{comp}.A_rod", positive=True)
            out[bottom] = (top - rod, float(self.values[top.name]) -
                           float(self.values[bottom.name]))
        return out

    def with_rods(self, expr: sp.Expr) -> sp.Expr:
        """``expr`` with every annulus written as ``A_top - A_rod`` (see :attr:`rods`).

        Parameters
        ----------
        expr : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        return expr.xreplace({b: form for b, (form, _) in self.rods.items()})

    @property
    def groups(self) -> list[list[sp.Symbol]]:
        """Groups of parameter symbols of one kind with equal values (two or more each); rod
        areas (:attr:`rods`) form groups of their own."""
        bins: dict[str, list[tuple[float, sp.Symbol]]] = defaultdict(list)
        for name, sym in self.der.symbols.items():
            if name in self.values and np.ndim(self.values[name]) == 0:
                bins[self.der.kinds[sym]].append((float(self.values[name]), sym))
        for form, value in self.rods.values():
            bins["rod_area"].append((value, next(s for s in form.free_symbols
                                                 if s.name.endswith(".A_rod"))))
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
        """Each member of a group -> the group's first member.

        Parameters
        ----------
        groups : list of list of sympy.Symbol, optional
            The groups to use (default: all of :attr:`groups`).

        Returns
        -------
        dict
        """
        return {s: g[0] for g in (self.groups if groups is None else groups) for s in g[1:]}

    def apply(self, expr: sp.Expr, groups=None) -> sp.Expr:
        """An expression with each group replaced by its first member.

        Parameters
        ----------
        expr : sympy.Expr
        groups : list of list of sympy.Symbol, optional
            The groups to apply (default: all).

        Returns
        -------
        sympy.Expr
        """
        return expr.xreplace(self.substitution(groups))

    def display(self, expr: sp.Expr) -> sp.Expr:
        """An expression with each group merged into one symbol, for printing.

        The symbol is named after all its members, such as ``cyl_{FL,FR,RL,RR}.A_top`` or
        ``k_{A,B}``.

        Parameters
        ----------
        expr : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        subs = {}
        for g in self.groups:
            merged = sp.Symbol(merged_name([s.name for s in g]), positive=True)
            subs.update({s: merged for s in g})
        return expr.xreplace(subs)

    def used_by(self, expr: sp.Expr) -> tuple[str, ...]:
        """The relations that change an expression when applied.

        Parameters
        ----------
        expr : sympy.Expr

        Returns
        -------
        tuple of str
            As ``"a = b = c"`` strings.
        """
        free = expr.free_symbols
        return tuple(" = ".join(s.name for s in g) for g in self.groups if free & set(g[1:]))

    def needed_for_zero(self, expr: sp.Expr) -> tuple[str, ...]:
        """A minimal set of relations under which an expression is exactly zero (greedy).

        Parameters
        ----------
        expr : sympy.Expr
            An expression that is zero once all relations are applied.

        Returns
        -------
        tuple of str
            As ``"a = b = c"`` strings.
        """
        free = expr.free_symbols
        keep = [g for g in self.groups if free & set(g[1:])]
        for g in list(keep):
            trial = [h for h in keep if h is not g]
            if is_zero(self.apply(expr, trial)):
                keep = trial
        return tuple(" = ".join(s.name for s in g) for g in keep)


def merged_name(names: list[str]) -> str:
    """One name for equal parameters: the common prefix and suffix around their differences.

    Parameters
    ----------
    names : list of str
        Parameter names, cut at ``_`` or ``.``.

    Returns
    -------
    str
        ``["cyl_FL.A_top", "cyl_RR.A_top"]`` -> ``"cyl_{FL,RR}.A_top"``.
    """
    import os

    prefix = os.path.commonprefix(names)
    suffix = os.path.commonprefix([n[::-1] for n in names])[::-1]
    while prefix and prefix[-1] not in "_.":
        prefix = prefix[:-1]
    while suffix and suffix[0] not in "_.":
        suffix = suffix[1:]
    middles = [n[len(prefix):len(n) - len(suffix)] for n in names]
    return f"{prefix}{{{','.join(middles)}}}{suffix}"


@lru_cache(maxsize=16384)
def is_zero(expr: sp.Expr) -> bool:
    """Exact zero test of a rational expression (its numerator expands to 0).

    Answers are remembered per expression: a circuit checked again (the editor's live panel
    after a value edit, a sweep's next chunk) asks the same questions.

    Parameters
    ----------
    expr : sympy.Expr

    Returns
    -------
    bool
    """
    expr = sp.expand(expr)
    if expr == 0:
        return True
    return sp.expand(sp.numer(sp.together(expr))) == 0


def classify(matrix: sp.Matrix, numeric: np.ndarray, relations: Relations) -> list[Pair]:
    """Verdicts on the off-diagonal terms of a 4 x 4 modal matrix.

    Parameters
    ----------
    matrix : sympy.Matrix
        The modal matrix (corner-pattern basis), symbolic.
    numeric : ndarray (4, 4)
        Its value at the file's parameters (N/m, or N s/m for damping).
    relations : Relations
        The file's equal parameters.

    Returns
    -------
    list of Pair
        One verdict per mode pair: structural, relations (naming them) or coupled (its value
        and factored expression).
    """
    pairs = []
    for i, j in combinations(range(4), 2):
        term = matrix[i, j]
        modes = (MODES[i], MODES[j])
        if is_zero(term):
            pairs.append(Pair(modes, "structural", 0.0))
        elif is_zero(relations.apply(term)):
            pairs.append(Pair(modes, "relations", 0.0, relations.needed_for_zero(term)))
        elif relations.rods and is_zero(relations.apply(relations.with_rods(term))):
            rods = relations.with_rods(term)  # zero because rods are equal, bores may differ
            pairs.append(Pair(modes, "relations", 0.0, relations.needed_for_zero(rods)))
        else:
            pairs.append(Pair(modes, "coupled", float(numeric[i, j]),
                              expression=str(sp.factor(relations.apply(term)))))
    return pairs


@dataclass
class Claims:
    """Evaluation of a circuit's ``[expect]`` block.

    Attributes
    ----------
    results : dict
        Claim key (``"unchanged pitch"``, ``"decoupled"``, ...) -> whether it holds.
    reasons : dict
        Claim key -> the evidence, with numbers in the thesis's mode units.
    labels : dict
        Claim key -> what exactly is claimed, in words (``"bounce and pitch decoupled from
        the other modes (stiffness)"``).
    """

    results: dict[str, bool] = field(default_factory=dict)
    reasons: dict[str, str] = field(default_factory=dict)
    labels: dict[str, str] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        """Every claim holds (True when there are none)."""
        return all(self.results.values())

    def add(self, key: str, label: str, ok: bool, reason: str) -> None:
        """Record one claim.

        Parameters
        ----------
        key : str
            The claim as written (``"unchanged pitch"``).
        label : str
            What is claimed, in words.
        ok : bool
            Whether it holds.
        reason : str
            The evidence, with numbers and units.
        """
        self.results[key], self.labels[key], self.reasons[key] = bool(ok), label, reason

    def lines(self) -> list[str]:
        """``expect <label>: PASS|FAIL (<reason>)``, one line per claim."""
        return [f"expect {self.labels[k]}: {'PASS' if ok else 'FAIL'} ({self.reasons[k]})"
                for k, ok in self.results.items()]

    def to_list(self) -> list[dict]:
        """JSON-ready list: ``[{"claim", "label", "passed", "reason"}]``."""
        return [{"claim": k, "label": self.labels[k], "passed": ok, "reason": self.reasons[k]}
                for k, ok in self.results.items()]


def said(relations) -> str:
    """Relations in short words: ``("k_A = k_B", ...)`` -> ``"k_{A,B} equal; ..."``.

    Parameters
    ----------
    relations : iterable of str
        Relations as ``"a = b = c"`` strings.

    Returns
    -------
    str
    """
    return "; ".join(f"{merged_name(r.split(' = '))} equal" for r in relations)


def words(modes) -> str:
    """Modes as words: ``["bounce", "pitch", "warp"]`` -> ``"bounce, pitch and warp"``.

    Parameters
    ----------
    modes : iterable of str

    Returns
    -------
    str
    """
    modes = list(modes)
    return modes[0] if len(modes) == 1 else ", ".join(modes[:-1]) + " and " + modes[-1]


def evaluate_claims(expect: dict, pairs: list[Pair], modal: sp.Matrix,
                    stiffness: dict[str, sp.Expr], spring_stiffness: dict[str, sp.Expr],
                    values: dict[str, float], spring_values: dict[str, float],
                    relations: Relations) -> Claims:
    """Check each claim of ``expect`` against the certificate and the mode stiffness.

    Parameters
    ----------
    expect : dict
        The circuit's ``[expect]`` table.
    pairs : list of Pair
        Verdicts on the off-diagonal terms of ``Phi^T K_i Phi`` (the stiffness certificate).
    modal : sympy.Matrix
        ``Phi^T K_i Phi``, the interconnection in the corner-pattern basis (4 x 4).
    stiffness, spring_stiffness : dict
        Mode -> symbolic mode stiffness (thesis eqs 3.1-3.4) of the whole suspension and of
        the corner springs alone.
    values, spring_values : dict
        The same at the file's parameters (bounce N/m; roll, pitch, warp N m/rad).
    relations : Relations
        Equal parameters of the file, which an exact zero test may assume.

    Returns
    -------
    Claims
        Claims (see ``docs/circuit-format.md``): ``decoupled`` (``true``: no off-diagonal
        stiffness term at all; ``false``: some pair coupled; a list of modes: no
        off-diagonal term in those modes' rows), ``coupled`` (these pairs keep a term),
        ``stiffens`` (the mode stiffness with the interconnection exceeds the springs'
        alone by more than 1 %, or is positive where the springs give nothing),
        ``unchanged`` (the mode stiffness is exactly the springs'), ``adds_nothing`` (the
        interconnection's term of the mode's corner pattern, ``Phi^T K_i Phi``, is exactly
        0: no volume takes oil and no bar twists in that pattern), ``zero_stiffness``
        (the mode stiffness is exactly 0).
    """
    from hydronet.circuit.modes import UNITS

    claims = Claims()
    if "decoupled" in expect:
        want = expect["decoupled"]
        coupled = [p for p in pairs if not p.decoupled]
        names = ", ".join("-".join(p.modes) for p in coupled)
        if want is True:
            claims.add("decoupled", "all four modes decoupled (stiffness)", not coupled,
                       "no off-diagonal stiffness term" if not coupled else f"coupled: {names}")
        elif want is False:
            claims.add("decoupled", "some modes coupled (stiffness)", bool(coupled),
                       f"coupled: {names}" if coupled else "every pair is decoupled")
        else:
            modes = [m for m in MODES if m in set(want)]
            bad = [p for p in coupled if set(p.modes) & set(modes)]
            claims.add("decoupled", f"{words(modes)} decoupled from the other modes "
                       "(stiffness)", not bad,
                       f"no off-diagonal stiffness term in the row{'s' if len(modes) > 1 else ''} "
                       f"of {words(modes)}"
                       if not bad else "coupled: " + ", ".join("-".join(p.modes) for p in bad))
    for text in expect.get("coupled", []):
        want = set(text.split("-"))
        pair = next(p for p in pairs if set(p.modes) == want)
        claims.add(f"coupled {text}", f"{pair.modes[0]} and {pair.modes[1]} coupled "
                   "(stiffness)", not pair.decoupled,
                   f"off-diagonal term {pair.value:.6g} N/m in the corner-pattern basis"
                   if not pair.decoupled else f"decoupled ({pair.status})")
    for mode in expect.get("stiffens", []):
        total, springs, unit = values[mode], spring_values[mode], UNITS[mode]
        exact_zero = is_zero(relations.apply(stiffness[mode]))
        ok = not exact_zero and (total > (1 + STIFFENS_FRACTION) * springs if springs > 0
                                 else total > 0)
        change = f", {100 * (total / springs - 1):+.1f} %" if springs > 0 else ""
        claims.add(f"stiffens {mode}", f"interconnection stiffens {mode}", ok,
                   f"{mode} stiffness {springs:.6g} {unit} with the springs alone, "
                   f"{total:.6g} {unit} with the interconnection{change}")
    for mode in expect.get("unchanged", []):
        diff = stiffness[mode] - spring_stiffness[mode]
        ok = is_zero(relations.apply(diff))
        used = relations.needed_for_zero(diff) if ok and not is_zero(diff) else ()
        unit = UNITS[mode]
        claims.add(f"unchanged {mode}", f"{mode} stiffness unchanged by the interconnection",
                   ok, (f"exactly the springs' {spring_values[mode]:.6g} {unit}" +
                        (f", given {said(used)}" if used else "")) if ok else
                   f"{spring_values[mode]:.6g} {unit} with the springs alone, "
                   f"{values[mode]:.6g} {unit} with the interconnection")
    for mode in expect.get("adds_nothing", []):
        i = MODES.index(mode)
        ok = is_zero(relations.apply(modal[i, i]))
        pattern = " ".join(f"{v:+d}" for v in PHI[i])
        diff = values[mode] - spring_values[mode]
        same = is_zero(relations.apply(stiffness[mode] - spring_stiffness[mode]))
        note = "" if not ok or same else (
            f"; the thesis's {mode} stiffness still changes by {diff:+.6g} {UNITS[mode]} "
            f"({100 * diff / spring_values[mode]:+.2f} %)" if spring_values[mode] else "")
        if note and mode == "warp":
            note += ": its warp lets the axles roll unequally when their roll stiffnesses differ"
        claims.add(f"adds_nothing {mode}", f"interconnection adds nothing in the {mode} corner "
                   f"pattern ({pattern})", ok,
                   (f"its Phi^T K_i Phi {mode} term is exactly 0{note}") if ok else
                   f"its Phi^T K_i Phi {mode} term is not 0")
    for mode in expect.get("zero_stiffness", []):
        ok = is_zero(relations.apply(stiffness[mode]))
        claims.add(f"zero_stiffness {mode}", f"{mode} stiffness exactly zero", ok,
                   "exactly zero" if ok else f"{values[mode]:.6g} {UNITS[mode]}")
    return claims
