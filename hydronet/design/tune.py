"""Sizing a topology to targets: bounded least squares on the named quantities.

``tune`` moves the free parameters inside their bounds until the quantities reach their
targets. Residuals are relative, ``w (q - t) / |t|`` (``w (q - t)`` in the quantity's unit for a
zero target); an inequality target (``q <= t`` or ``q >= t``) adds a residual only when it is
violated. The solver is :func:`scipy.optimize.least_squares` (trust region reflective) on the
free parameters scaled to ``[0, 1]``. Static and modal quantities come with their exact
derivatives (:mod:`hydronet.design.sensitivity`); FRF, ride and time-domain quantities are
differentiated by forward differences, all steps of one iteration in one batched evaluation
(the time domain one run per design). Tied parameters follow their leader: a mirror-equal
pair stays equal, so a decoupled topology stays decoupled; the tuned circuit is checked again.

Stage: design; may import hydronet.timedomain and the stages below.
"""
from __future__ import annotations

import math
import re
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from hydronet.design.quantities import METRICS, evaluate_designs
from hydronet.design.sensitivity import (
    EXACT_GROUPS,
    check_quantities,
    exact_derivatives,
    expand_parameters,
)
from hydronet.errors import HydronetError
from hydronet.statics.model import SuspensionModel

TOLERANCE = {"exact": 1e-6, "differences": 1e-3}
"""Relative distance at which a target counts as reached: with exact derivatives, and with
finite differences (time-domain quantities carry the integrator's tolerance)."""
MAX_EVALUATIONS = 200
"""The most residual evaluations of one tuning."""
UNDEFINED = 1e6
"""Residual of a quantity that is undefined at a trial point (its mode vanished, its run hit a
fault): large, so the solver rejects the step and shrinks its trust region."""
FD_STEP = {"frf": 1e-6, "ride": 1e-6, "time": 1e-3}
"""Forward-difference step per group, as a fraction of each parameter's range."""


@dataclass(frozen=True)
class Target:
    """One target: ``quantity`` ``=``, ``<=`` or ``>=`` ``value``, with a weight.

    Attributes
    ----------
    quantity : str
        A name of :data:`~hydronet.design.quantities.METRICS`.
    value : float
        In the quantity's unit.
    weight : float
        Dimensionless.
    relation : str
        ``=``, ``<=`` or ``>=``.
    """

    quantity: str
    value: float
    weight: float = 1.0
    relation: str = "="

    @classmethod
    def parse(cls, text: str) -> "Target":
        """``QUANTITY=VALUE[:WEIGHT]`` (also ``<=`` and ``>=``).

        Parameters
        ----------
        text : str

        Returns
        -------
        Target

        Raises
        ------
        HydronetError
            For text of another form or a value or weight that is not a finite number (a
            weight must be positive).
        """
        m = re.fullmatch(r"\s*([A-Za-z0-9_]+)\s*(<=|>=|=)\s*([^:]+?)\s*(?::\s*(.+?))?\s*", text)
        try:
            if not m:
                raise ValueError
            value, weight = float(m.group(3)), float(m.group(4) or 1.0)
            if not (math.isfinite(value) and math.isfinite(weight) and weight > 0):
                raise ValueError
        except ValueError:
            raise HydronetError(f"--target {text}: use QUANTITY=VALUE[:WEIGHT] (or <=, >=) with "
                                "a finite value and a positive weight, for example "
                                "roll_frequency=1.8 or yaw_rate_mismatch<=10") from None
        return cls(m.group(1), value, weight, m.group(2))

    @property
    def scale(self) -> float:
        """What one unit of residual is, in the quantity's unit: ``|value|``, or 1."""
        return abs(self.value) if self.value != 0 else 1.0

    def residual(self, q):
        """Weighted relative residual of value(s) ``q`` (zero where an inequality holds).

        Parameters
        ----------
        q : float or array_like
            Value(s) of the quantity, in its unit.

        Returns
        -------
        ndarray
            Dimensionless.
        """
        r = (np.asarray(q, float) - self.value) / self.scale
        if self.relation == "<=":
            r = np.maximum(r, 0.0)
        elif self.relation == ">=":
            r = np.minimum(r, 0.0)
        return self.weight * r


def parse_bounds(text: str, flag: str = "--free") -> tuple[str, float, float]:
    """``NAME=LO:HI`` of ``--free`` (or of ``flag``).

    Parameters
    ----------
    text : str
    flag : str
        The flag it came with, for the message.

    Returns
    -------
    (str, float, float)

    Raises
    ------
    HydronetError
    """
    name, sep, spec = text.partition("=")
    try:
        lo, hi = (float(x) for x in spec.split(":"))
        if not (sep and name.strip() and math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError
    except ValueError:
        glob = " (a glob such as 'roll_*.bore' frees a mirror-equal set together)" \
            if flag == "--free" else ""
        raise HydronetError(f"{flag} {text}: use component.parameter=LO:HI with finite LO < HI "
                            "in the parameter's SI unit, for example acc_A.volume=1e-4:6e-4"
                            + glob) from None
    return name.strip(), lo, hi


@dataclass
class TuneResult:
    """The outcome of a tuning.

    Attributes
    ----------
    name : str
        The circuit's name.
    values : dict
        Free (leading) parameter -> tuned value (SI units).
    start : dict
        Free parameter -> starting value.
    bounds : dict
        Free parameter -> ``(lo, hi)``.
    ties : dict
        Follower -> the free parameter it equals.
    targets : dict
        Quantity -> ``{"target", "relation", "weight", "reached", "start", "unit", "error",
        "residual", "met", "gradient"}``: ``error`` is the distance from the target relative
        to it (in the quantity's unit for a zero target), zero where an inequality holds.
    path : list of dict
        Every evaluation: the free parameters' values and the cost ``0.5 sum r^2``.
    evaluations : int
        Model evaluations (a batch of finite-difference designs counts each design).
    active : dict
        Free parameter -> ``lower`` or ``upper`` where it ended on a bound.
    verdict : str
        ``hydronet check``'s verdict of the tuned circuit.
    claims_passed : bool or None
        Whether the tuned circuit's ``[expect]`` claims pass (None without claims).
    circuit : Circuit
        The tuned circuit.
    message : str
        The solver's message.
    seconds : float
        Wall time (s).
    """

    name: str
    values: dict[str, float]
    start: dict[str, float]
    bounds: dict[str, tuple[float, float]]
    ties: dict[str, str]
    targets: dict[str, dict]
    path: list[dict]
    evaluations: int
    active: dict[str, str]
    verdict: str
    claims_passed: bool | None
    circuit: object = field(repr=False)
    message: str = ""
    seconds: float = 0.0
    stopped: bool = False
    """True when the solver ran out of evaluations."""
    clipped: tuple = ()
    """Free parameters whose file value lay outside the bounds (started at the nearer one)."""

    @property
    def reached(self) -> bool:
        """True when every target is met within :data:`TOLERANCE`."""
        return all(t["met"] for t in self.targets.values())

    @property
    def residuals(self) -> dict[str, float]:
        """Quantity -> weighted relative residual at the tuned values (dimensionless)."""
        return {q: t["residual"] for q, t in self.targets.items()}

    def parameter_values(self) -> dict[str, float]:
        """Every tuned parameter, followers included (SI units)."""
        out = dict(self.values)
        out.update({f: self.values[lead] for f, lead in self.ties.items()})
        return out

    def to_dict(self) -> dict:
        """JSON-ready: values, targets, verdict, path and what bounds are active."""
        return {"circuit": self.name, "values": self.values, "tied": self.ties,
                "start": self.start, "bounds": {k: list(v) for k, v in self.bounds.items()},
                "targets": self.targets, "reached": self.reached, "active_bounds": self.active,
                "verdict": self.verdict, "claims_passed": self.claims_passed,
                "evaluations": self.evaluations, "iterations": len(self.path),
                "why_not_met": self.why(),
                "path": self.path, "message": self.message, "seconds": self.seconds}

    def report(self) -> str:
        """Text: the tuned values, each target and whether it was met, the verdict."""
        lines = [f"{self.name}: tuned {len(self.values)} parameter(s) to {len(self.targets)} "
                 f"target(s) in {len(self.path)} evaluations of the residuals "
                 f"({self.evaluations} model evaluations, {self.seconds:.2f} s)"]
        for p, v in self.values.items():
            lo, hi = self.bounds[p]
            followers = [f for f, lead in self.ties.items() if lead == p]
            bound = f"  <- {self.active[p]} bound active" if p in self.active else ""
            clipped = " (the file's value, clipped to the bounds)" if p in self.clipped else ""
            lines.append(f"  {p} = {v:.6g} (from {self.start[p]:.6g}{clipped}; bounds {lo:g} .. "
                         f"{hi:g})"
                         + (f"; also {', '.join(followers)}" if followers else "") + bound)
        for q, t in self.targets.items():
            unit = "" if t["unit"] == "-" else f" {t['unit']}"
            state = "met" if t["met"] else "NOT MET"
            off = (f"relative error {t['error']:.2e}" if t["target"] != 0 else
                   f"off by {t['error']:.4g}{unit}")
            lines.append(f"  target {q} {t['relation']} {t['target']:.6g}{unit}: reached "
                         f"{t['reached']:.6g}{unit} (from {t['start']:.6g}), {state}, "
                         f"{off} ({t['gradient']} derivatives)")
        if not self.reached:
            lines.append("  not every target is met: " + self.why())
        lines.append(f"  check of the tuned circuit: {self.verdict}"
                     + ("" if self.claims_passed is None else
                        f"; its [expect] claims {'pass' if self.claims_passed else 'FAIL'}"))
        return "\n".join(lines)

    def why(self) -> str:
        """Why the targets are not all met, in words (empty when they are)."""
        if self.reached:
            return ""
        if self.active:
            return ("the best point within the bounds has " + ", ".join(
                f"{p} at its {b} bound" for p, b in self.active.items())
                + "; widen that bound or choose other free parameters")
        if self.stopped:
            return (f"the solver stopped after {len(self.path)} evaluations ({self.message}); "
                    "a named mode may change its identity between trial points (see "
                    "hydronet modes); try other bounds or fewer targets")
        return ("no step within the bounds lowers the misfit further (a local minimum): the "
                "targets conflict for these free parameters; free more parameters or "
                "weight the targets")

    def _repr_html_(self) -> str:
        """Jupyter's view: the report (values, targets met or not and why, the verdict)."""
        import html
        return f"<pre>{html.escape(self.report())}</pre>"

    def plot(self):
        """Convergence: cost and the free parameters (relative to their range) per evaluation.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from hydronet.pictures.plots import tune_plot
        return tune_plot(self)


def tune(circuit, free: Mapping[str, tuple[float, float]],
         targets: Mapping[str, float | tuple] | Sequence[Target], *,
         ties: Mapping[str, str] | None = None, body: str = "7dof", road: str = "C",
         speed: float = 60 / 3.6, linearisation: str = "polytropic", reference=None,
         progress: Callable[[float], None] | None = None, recheck: bool = True) -> TuneResult:
    """Size a circuit's free parameters so that its quantities reach their targets.

    Parameters
    ----------
    circuit : Circuit or SuspensionModel
        One design.
    free : mapping
        Parameter name or glob -> ``(lo, hi)`` in its SI unit. A glob (``roll_*.bore``)
        frees every match as one value: they stay equal.
    targets : mapping or sequence of Target
        Quantity -> value, or ``(value, weight)``; or :class:`Target` objects (for ``<=`` and
        ``>=``). Quantities are the names of :data:`~hydronet.design.quantities.METRICS`.
    ties : mapping, optional
        Follower parameter -> the free parameter it equals.
    body : str
        Body model of the modal, FRF and ride quantities.
    road : str
        ISO 8608 class of the ride quantities.
    speed : float
        Speed (m/s) of the ride quantities and the fishhook.
    linearisation : {"polytropic", "thesis"}
    reference : Circuit or SuspensionModel, optional
        The circuit whose fishhook yaw-rate history ``yaw_rate_mismatch`` compares with.
    progress : callable, optional
        Called with the fraction of the evaluation budget used (dimensionless).
    recheck : bool
        Run ``hydronet check`` on the tuned circuit (its verdict and claims); without it the
        verdict says it was not checked.

    Returns
    -------
    TuneResult

    Raises
    ------
    HydronetError
        Bad bounds or names, a quantity no free parameter moves, contradictory targets.
    """
    from scipy.optimize import least_squares

    from hydronet.circuit.parameters import with_parameters
    from hydronet.statics.check import check
    from hydronet.statics.sensitivity import parameter_value

    start_time = time.perf_counter()
    model = SuspensionModel.of(circuit, linearisation)
    base = model.circuit
    goals = _targets(targets)
    check_quantities([g.quantity for g in goals])
    leaders, followers, bounds = _free(base, free, ties or {})
    members = {lead: [lead] + [f for f, ld in followers.items() if ld == lead]
               for lead in leaders}
    names = [m for lead in leaders for m in members[lead]]
    lo = np.array([bounds[p][0] for p in leaders])
    hi = np.array([bounds[p][1] for p in leaders])
    span = hi - lo
    start = np.array([min(max(parameter_value(base, p), bounds[p][0]), bounds[p][1])
                      for p in leaders])
    groups = {METRICS[g.quantity].group for g in goals}
    ref_yaw = _reference_yaw(goals, reference, linearisation, speed)
    exact_q = [g.quantity for g in goals if METRICS[g.quantity].group in EXACT_GROUPS]
    other_q = [g.quantity for g in goals if METRICS[g.quantity].group not in EXACT_GROUPS]
    counter = {"models": 0}
    path: list[dict] = []
    cache: dict = {}

    def params_of(theta: np.ndarray) -> dict:
        return {m: float(t) for lead, t in zip(leaders, theta) for m in members[lead]}

    def evaluate(x: np.ndarray):
        key = tuple(np.round(x, 15))
        if key in cache:
            return cache[key]
        theta = lo + span * np.clip(x, 0, 1)
        try:
            one = SuspensionModel(with_parameters(base, params_of(theta)), linearisation,
                                  model.derivation)
            one.states  # noqa: B018 - the working point may not exist there
        except HydronetError:  # no valid circuit at this trial point: step back
            nan = {g.quantity: float("nan") for g in goals}
            return nan, {q: np.zeros(len(leaders)) for q in nan}
        values, jac = {}, {}
        if exact_q:
            got = exact_derivatives(one, exact_q, names, body)
            for q in exact_q:
                d = got[q][1]
                values[q] = got[q][0]
                jac[q] = np.array([sum(d[names.index(m)] for m in members[lead])
                                   for lead in leaders]) * span
            counter["models"] += 1
        if other_q:
            try:
                values.update(_differences(one, base, other_q, leaders, members, theta, span,
                                           lo, hi, body, road, speed, ref_yaw, jac, counter,
                                           linearisation, model.derivation))
            except HydronetError:  # a step left the valid designs: undefined here
                values.update({q: float("nan") for q in other_q})
                jac.update({q: np.zeros(len(leaders)) for q in other_q})
        cache.clear()
        cache[key] = (values, jac)
        return values, jac

    def residuals(x):
        values, _ = evaluate(x)
        r = np.array([float(g.residual(values[g.quantity])) for g in goals])
        if not np.all(np.isfinite(r)):  # a mode vanished or a run failed there: step back
            r = np.where(np.isfinite(r), r, UNDEFINED)
        theta = lo + span * np.clip(x, 0, 1)
        path.append({**{p: float(t) for p, t in zip(leaders, theta)},
                     "cost": float(0.5 * r @ r)})
        if progress:
            progress(min(1.0, len(path) / MAX_EVALUATIONS))
        return r

    def jacobian(x):
        values, jac = evaluate(x)
        rows = []
        for g in goals:
            d = np.nan_to_num(jac[g.quantity], nan=0.0, posinf=0.0, neginf=0.0)
            q = values[g.quantity]
            active = float(np.isfinite(q) and (np.abs(g.residual(q)) > 0 or g.relation == "="))
            rows.append(g.weight * active * d / g.scale)
        return np.array(rows)

    x0 = (start - lo) / span
    values0, jac0 = evaluate(x0)
    _refuse_unmoved(goals, jac0, values0, leaders)
    undefined = [g.quantity for g in goals if not np.isfinite(values0[g.quantity])]
    if undefined:
        raise HydronetError(f"--target {', '.join(undefined)}: undefined at the starting values "
                            "(the mode is absent from this body model, or the run stopped "
                            "with a fault); choose another quantity or other starting values")
    solution = least_squares(residuals, x0, jac=jacobian, bounds=(0.0, 1.0), method="trf",
                             x_scale="jac", xtol=1e-14, ftol=1e-14, gtol=1e-14,
                             max_nfev=MAX_EVALUATIONS)
    theta = lo + span * solution.x
    final, _ = evaluate(solution.x)
    tuned = with_parameters(base, params_of(theta))
    report = check(SuspensionModel(tuned, linearisation, model.derivation)) if recheck else None
    out_targets = {}
    for g in goals:
        kind = "exact" if METRICS[g.quantity].group in EXACT_GROUPS else "differences"
        res = float(g.residual(final[g.quantity]) / g.weight)
        out_targets[g.quantity] = {
            "target": g.value, "relation": g.relation, "weight": g.weight,
            "reached": float(final[g.quantity]), "start": float(values0[g.quantity]),
            "unit": METRICS[g.quantity].unit, "error": abs(res), "residual": res * g.weight,
            "met": abs(res) <= TOLERANCE[kind],
            "gradient": "exact" if kind == "exact" else "finite-difference"}
    active = {}
    for p, x in zip(leaders, solution.x):
        if x <= 1e-9:
            active[p] = "lower"
        elif x >= 1 - 1e-9:
            active[p] = "upper"
    verdict = report.verdict() if report else "not checked (recheck=False)"
    claims = report.passed if report and report.claims.results else None
    return TuneResult(base.name, {p: float(t) for p, t in zip(leaders, theta)},
                      {p: float(t) for p, t in zip(leaders, start)},
                      {p: bounds[p] for p in leaders}, dict(followers), out_targets, path,
                      counter["models"], active, verdict, claims, tuned,
                      str(solution.message), time.perf_counter() - start_time,
                      solution.status == 0,
                      tuple(p for p in leaders if not bounds[p][0] <= parameter_value(base, p)
                            <= bounds[p][1]))


def _targets(targets) -> list[Target]:
    if isinstance(targets, Mapping):
        goals = []
        for q, v in targets.items():
            value, weight = (v if isinstance(v, tuple) else (v, 1.0))
            goals.append(Target(q, float(value), float(weight)))
    else:
        goals = list(targets)
    if not goals:
        raise HydronetError("give at least one target (--target QUANTITY=VALUE)")
    seen = set()
    for g in goals:
        if g.quantity in seen:
            raise HydronetError(f"--target {g.quantity} is given twice; give each quantity one "
                                "target")
        seen.add(g.quantity)
        if not (math.isfinite(g.value) and math.isfinite(g.weight) and g.weight > 0):
            raise HydronetError(f"--target {g.quantity}: give a finite value and a positive "
                                "weight")
        unit = METRICS[g.quantity].unit if g.quantity in METRICS else None
        if unit is not None and g.value < 0:
            raise HydronetError(f"--target {g.quantity}={g.value:g}: it cannot be negative "
                                f"({METRICS[g.quantity].text}, {unit})")
        if g.quantity == "front_roll_share" and g.value > 1:
            raise HydronetError(f"--target front_roll_share={g.value:g}: a share lies in 0..1")
    return goals


def _free(circuit, free: Mapping[str, tuple[float, float]], ties: Mapping[str, str]):
    """Leading free parameters, followers -> leader, and bounds (checked against the
    parameters' ranges)."""

    if not free:
        raise HydronetError("give at least one free parameter (--free NAME=LO:HI)")
    leaders: list[str] = []
    followers: dict[str, str] = {}
    bounds: dict[str, tuple[float, float]] = {}
    for pattern, (lo, hi) in free.items():
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise HydronetError(f"--free {pattern}={lo}:{hi}: give finite bounds LO < HI")
        hits = expand_parameters(circuit, [pattern])
        taken = [h for h in hits if h in bounds or h in followers]
        if taken:
            raise HydronetError(f"--free {pattern}: {taken[0]} is already free")
        kinds = sorted({h.rpartition(".")[2] for h in hits})
        if len(kinds) > 1:
            raise HydronetError(f"--free {pattern}: matches parameters of different kinds "
                                f"({', '.join(kinds)}), which one value cannot set; a glob "
                                "frees a mirror-equal set such as 'cyl_*.bore'")
        for value in (lo, hi):  # both bounds must be valid values of every match
            _valid(circuit, {h: value for h in hits}, f"--free {pattern}={lo:g}:{hi:g}")
        leaders.append(hits[0])
        bounds[hits[0]] = (float(lo), float(hi))
        followers.update({h: hits[0] for h in hits[1:]})
    for follower, leader in ties.items():
        follower_ = expand_parameters(circuit, [follower])
        leader_ = expand_parameters(circuit, [leader])
        if len(leader_) != 1:
            raise HydronetError(f"--tie {follower}={leader}: the right side must name one "
                                "parameter")
        lead = followers.get(leader_[0], leader_[0])
        if lead not in bounds:
            raise HydronetError(f"--tie {follower}={leader}: {leader_[0]} is not free; free it "
                                "with --free first")
        for f in follower_:
            if f in bounds:
                raise HydronetError(f"--tie {follower}={leader}: {f} is free itself; a tied "
                                    "parameter follows a free one")
            for value in bounds[lead]:
                _valid(circuit, {f: value}, f"--tie {follower}={leader}")
            followers[f] = lead
    for k in (0, 1):  # every free value at its lower, then its upper bound, together
        corner = {m: bounds[followers.get(m, m)][k] for m in list(bounds) + list(followers)}
        _valid(circuit, corner, "--free (all at their " + ("lower" if k == 0 else "upper")
               + " bounds together)")
    return leaders, followers, bounds


def _valid(circuit, values: dict, flag: str) -> None:
    """``values`` must make a valid circuit; else an error naming the flag."""
    from hydronet.circuit.parameters import with_parameters
    from hydronet.errors import CircuitFileError
    try:
        with_parameters(circuit, values)
    except CircuitFileError as exc:
        raise HydronetError(f"{flag}: " + "; ".join(exc.lines())) from None


def _refuse_unmoved(goals, jac, values, leaders) -> None:
    """A target whose quantity no free parameter moves cannot be reached: say so."""
    for g in goals:
        if METRICS[g.quantity].group not in EXACT_GROUPS:
            continue
        q = values[g.quantity]
        if not np.isfinite(q):
            raise HydronetError(f"--target {g.quantity}: undefined for this circuit and body "
                                "model (its mode is absent)")
        d = jac[g.quantity]
        if not np.all(np.isfinite(d)):
            raise HydronetError(f"--target {g.quantity}: it has no derivative here (its mode's "
                                "eigenvalue is repeated, as the left and right wheels of the "
                                "fixed-body model are); choose another quantity or body model")
        if np.all(np.abs(d) <= 1e-12 * max(abs(q), 1e-300)) and g.residual(q) != 0:
            raise HydronetError(f"--target {g.quantity}: no free parameter moves it (free: "
                                f"{', '.join(leaders)}); free a parameter it depends on "
                                "(hydronet sensitivity lists them)")


def _reference_yaw(goals, reference, linearisation, speed):
    if not any(g.quantity == "yaw_rate_mismatch" for g in goals):
        return None
    from hydronet.design.quantities import reference_yaw_rate
    return reference_yaw_rate(reference, linearisation, speed)


def _differences(one, base, quantities, leaders, members, theta, span, lo, hi, body, road,
                 speed, ref_yaw, jac, counter, linearisation, derivation) -> dict:
    """Values of FRF, ride and time quantities at ``theta`` and forward differences
    (one batch: the design and one step per free parameter)."""
    from hydronet.circuit.parameters import with_parameters

    n = len(leaders)
    groups = {METRICS[q].group for q in quantities}
    step = max(FD_STEP[g] for g in groups)
    h = step * span
    h = np.where(theta + h > hi, -h, h)  # step inwards at the upper bound
    batch = np.tile(theta, (n + 1, 1))
    batch[1:] += np.diag(h)
    if any(m.startswith("vehicle.") for ms in members.values() for m in ms):
        rows = []  # vehicle fields take one value: the designs one at a time
        for point in batch:
            params = {m: float(v) for v, lead in zip(point, leaders) for m in members[lead]}
            one = SuspensionModel(with_parameters(base, params), linearisation)
            rows.append(evaluate_designs(one, quantities, body=body, road=road, speed=speed,
                                         reference_yaw_rate=ref_yaw))
        got = {q: np.concatenate([r[q] for r in rows]) for q in quantities}
    else:
        params = {m: batch[:, k] for k, lead in enumerate(leaders) for m in members[lead]}
        model = SuspensionModel(with_parameters(base, params), linearisation, derivation)
        got = evaluate_designs(model, quantities, body=body, road=road, speed=speed,
                               reference_yaw_rate=ref_yaw)
    counter["models"] += n + 1
    out = {}
    for q in quantities:
        v = got[q]
        out[q] = float(v[0])
        jac[q] = (v[1:] - v[0]) / h * span
    return out
