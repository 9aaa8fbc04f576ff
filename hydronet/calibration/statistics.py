"""What a fit means: standard errors, correlations, identifiability, profile likelihood.

With residuals ``r`` in noise units and their Jacobian ``J`` at the fit, the parameters'
covariance is ``(J^T J)^-1`` (the stated noise taken as true; the reduced chi-square
``sum r^2 / (m - n)`` says whether it was). Identifiability is judged on the Jacobian per
unit relative change, ``J_s = J diag(|p|)`` (per unit ``ln p`` where ``p > 0``), whose
singular value decomposition ``J_s = U diag(s) V^T`` gives, for each direction ``v_k``, the
standard error ``1 / s_k`` of the combination ``v_k . ln p``. A parameter's relative
standard error is ``sqrt(sum_k v_ik^2 / s_k^2)`` (infinite when it has any share of a
direction the data do not see at all); above :data:`UNDETERMINED` (50 %) it is reported as
unidentifiable. Unidentifiable parameters that share an undetermined direction (one known
worse than 50 %) form a group, and the products of powers of the group's parameters that the
data do determine to within 50 % are printed instead (the directions of the group's
coordinates orthogonal to its undetermined ones).

A profile-likelihood interval of one parameter holds it at values on either side of the
fit, refits the others, and finds where ``sum r^2`` has risen by 3.841 (the 95 % point of
chi-square with one degree of freedom); an interval that reaches a bound first is open
there.

Stage: calibration; may import hydronet.export and the stages below.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

UNDETERMINED = 0.5
"""A combination of ``ln p`` whose standard error exceeds this (50 %) is undetermined."""
SHARE = 0.5
"""An unidentifiable parameter belongs to the group of the undetermined directions that hold
at least this share of its variance."""
Z95 = 1.959963984540054
"""Two-sided 95 % point of the standard normal distribution."""
CHI2_95 = 3.841458820694124
"""95 % point of chi-square with one degree of freedom."""
PROFILE_STEPS = 40
"""Most refits on each side of a profile."""


@dataclass
class Profile:
    """A profile-likelihood interval of one parameter.

    Attributes
    ----------
    name : str
    lower, upper : float
        Ends of the 95 % interval (SI); a bound where the interval is open.
    lower_open, upper_open : bool
        True where ``sum r^2`` did not rise by :data:`CHI2_95` before the bound.
    values, rise : list of float
        Every value tried (SI) and its rise of ``sum r^2`` (dimensionless).
    """

    name: str
    lower: float
    upper: float
    lower_open: bool
    upper_open: bool
    values: list = field(default_factory=list)
    rise: list = field(default_factory=list)


@dataclass
class Statistics:
    """Uncertainty and identifiability of a fit.

    Attributes
    ----------
    standard_error : numpy.ndarray
        Per parameter (SI); ``inf`` for an unidentifiable one.
    interval : numpy.ndarray, shape (n, 2)
        95 % intervals ``value +- 1.96 standard error`` (SI).
    correlation : numpy.ndarray, shape (n, n)
        Correlations of the parameters (an undetermined pair shows near +-1).
    singular_values : numpy.ndarray
        Of the Jacobian per unit ``ln p`` (dimensionless), descending.
    directions : numpy.ndarray, shape (n, n)
        Columns: the directions in ``ln p`` of the singular values.
    identifiable : list of bool
        Per parameter.
    combinations : list of dict
        Per group of unidentifiable parameters: ``names``, ``exponents`` of the determined
        product ``prod p_i^e_i`` and its ``relative_error`` (1 sigma).
    data_sets : list of dict
        Per measurement: ``name``, ``rig``, ``points``, ``rms`` (residual RMS in noise units)
        and ``channels`` (the same per channel).
    chi_square : float
        ``sum r^2`` (dimensionless).
    dof : int
        Residuals minus parameters.
    """

    standard_error: np.ndarray
    interval: np.ndarray
    correlation: np.ndarray
    singular_values: np.ndarray
    directions: np.ndarray
    identifiable: list
    combinations: list
    data_sets: list
    chi_square: float
    dof: int

    @property
    def reduced_chi_square(self) -> float:
        """``sum r^2 / (m - n)``: about 1 when the residuals are the stated noise."""
        return self.chi_square / self.dof if self.dof > 0 else math.nan


def statistics(names: Sequence[str], theta: np.ndarray, jac: np.ndarray, r: np.ndarray,
               measurements, fallback: np.ndarray | None = None) -> Statistics:
    """Standard errors, intervals, correlations and identifiability at a fit.

    Parameters
    ----------
    names : sequence of str
        Parameters.
    theta : numpy.ndarray
        Fitted values (SI).
    jac : numpy.ndarray
        ``dr / dp`` at the fit, residuals in noise units (per unit of each parameter).
    r : numpy.ndarray
        Residuals at the fit (noise units).
    measurements : sequence of Measurement
        The data sets, in the residuals' order.
    fallback : numpy.ndarray, optional
        The scale (SI) of a parameter fitted to exactly zero, whose relative change is
        undefined (default 1).

    Returns
    -------
    Statistics
    """
    n = len(names)
    fallback = np.ones(n) if fallback is None else np.asarray(fallback, float)
    scale = np.where(theta != 0, np.abs(theta), fallback)  # positive: signs of p are kept
    js = jac * scale[None, :]  # per unit relative change, d ln p where p > 0
    _, s, vt = np.linalg.svd(js, full_matrices=False)
    v = vt.T
    null = s <= np.finfo(float).eps * max(js.shape) * max(s.max(initial=0.0), 1e-300)
    with np.errstate(divide="ignore"):
        inv2 = np.where(null, 0.0, 1.0 / np.where(null, 1.0, s) ** 2)
    undetermined = null | (np.sqrt(inv2) > UNDETERMINED)
    # each parameter's relative variance over every direction; any share of a direction
    # that the data do not see at all makes it infinite
    var_rel = (v ** 2) @ inv2 + np.where((v[:, null] ** 2 > 1e-12).any(axis=1), np.inf, 0.0)
    se_rel = np.sqrt(var_rel)
    identifiable = [bool(x <= UNDETERMINED) for x in se_rel]
    se = np.where(identifiable, scale * se_rel, np.inf)
    interval = np.stack([theta - Z95 * se, theta + Z95 * se], axis=1)
    cov_ln = (v * inv2) @ v.T
    ridge = 1e-10 * s.max(initial=0.0) ** 2 + 1e-300
    c_reg = np.linalg.inv(js.T @ js + ridge * np.eye(n))
    d = np.sqrt(np.diag(c_reg))
    correlation = np.clip(c_reg / np.outer(d, d), -1.0, 1.0)
    combos = _combinations(names, v, s, undetermined, identifiable, cov_ln)
    sets, at = [], 0
    for meas in measurements:
        channels = {}
        for ch, data in meas.channels.items():
            k = np.size(data)
            channels[ch] = float(np.sqrt(np.mean(r[at:at + k] ** 2)))
            at += k
        points = sum(np.size(x) for x in meas.channels.values())
        rms = float(np.sqrt(np.mean(np.square(list(channels.values())))))
        sets.append({"name": meas.name, "rig": meas.rig, "points": points,
                     "rms": rms, "channels": channels})
    return Statistics(se, interval, correlation, s, v, identifiable, combos, sets,
                      float(r @ r), int(r.size - n))


def _combinations(names, v, s, undetermined, identifiable, cov_ln) -> list[dict]:
    """The determined products of each group of unidentifiable parameters."""
    out = []
    loose = [i for i, ok in enumerate(identifiable) if not ok]
    null = ~(s > np.finfo(float).eps * max(v.shape) * max(s.max(initial=0.0), 1e-300))
    with np.errstate(divide="ignore"):
        weight = np.where(null, np.inf, 1.0 / np.where(null, 1.0, s) ** 2)
    groups: list[set[int]] = []
    for i in loose:  # the undetermined directions that make parameter i unidentifiable
        share = np.where(v[i] ** 2 > 1e-12, v[i] ** 2 * weight, 0.0)
        total = share.sum()
        mine = {int(k) for k in np.flatnonzero(undetermined)
                if share[k] >= SHARE * total or (np.isinf(share[k]))}
        members = {i} | {j for j in loose for k in mine if v[j, k] ** 2 > 1e-6}
        merged = [g for g in groups if g & members]
        for g in merged:
            groups.remove(g)
            members |= g
        groups.append(members)
    for group in (sorted(g) for g in groups):
        dirs = np.flatnonzero(undetermined)
        u, sv, _ = np.linalg.svd(v[np.ix_(group, dirs)], full_matrices=True)
        rank = int(np.sum(sv > 0.5))  # the group's directions mostly undetermined
        found = False
        for c in u[:, rank:].T:  # the group's directions the data determine
            lead = int(np.argmax(np.abs(c)))
            c = c / c[lead]
            full = np.zeros(len(names))
            full[group] = c
            err = float(np.sqrt(max(full @ cov_ln @ full, 0.0)))
            if err <= UNDETERMINED:
                found = True
                out.append({"names": [names[i] for i in group],
                            "exponents": [float(x) for x in c], "relative_error": err})
        if not found:
            out.append({"names": [names[i] for i in group], "exponents": [],
                        "relative_error": math.inf})
    return out


def profile_interval(refit: Callable, name: str, value: float, se: float, best_cost: float,
                     lo: float, hi: float) -> Profile:
    """The 95 % profile-likelihood interval of one parameter.

    Parameters
    ----------
    refit : callable
        ``refit(value, x0) -> (cost, x)``: the least cost (``sum r^2 / 2``) with the
        parameter held at ``value`` (SI), refitting the others from ``x0`` (None: from the
        fit), and where they ended.
    name : str
    value : float
        The fitted value (SI).
    se : float
        Its standard error (SI), the first step; ``inf`` for an unidentifiable parameter.
    best_cost : float
        The fit's cost.
    lo, hi : float
        The parameter's bounds (SI).

    Returns
    -------
    Profile
    """
    tried, rises = [value], [0.0]
    ends, opened = [], []
    first = se if math.isfinite(se) and se > 0 else 0.1 * max(abs(value), 1e-300)
    for side, bound in ((-1, lo), (1, hi)):
        prev_v, prev_rise, x0 = value, 0.0, None
        step = 1.5 * first
        end, is_open = bound, True
        for _ in range(PROFILE_STEPS):
            v = value + side * step
            at_bound = (side < 0 and v <= bound) or (side > 0 and v >= bound)
            v = bound if at_bound else v
            cost, x0 = refit(v, x0)
            rise = 2.0 * (cost - best_cost)
            tried.append(v)
            rises.append(rise)
            if rise >= CHI2_95:
                end = _crossing(refit, best_cost, prev_v, prev_rise, v, rise, x0, tried, rises)
                is_open = False
                break
            if at_bound:
                break
            prev_v, prev_rise = v, rise
            step *= 1.6
        ends.append(end)
        opened.append(is_open)
    order = np.argsort(tried)
    return Profile(name, ends[0], ends[1], opened[0], opened[1],
                   [float(tried[i]) for i in order], [float(rises[i]) for i in order])


def _crossing(refit, best_cost, a, fa, b, fb, x0, tried, rises) -> float:
    """Where the rise of ``sum r^2`` passes :data:`CHI2_95` between ``a`` and ``b``: the
    regula falsi (Illinois) on ``rise - CHI2_95``."""
    fa, fb = fa - CHI2_95, fb - CHI2_95
    side = 0
    for _ in range(12):
        c = b - fb * (b - a) / (fb - fa) if fb != fa else 0.5 * (a + b)
        cost, x0 = refit(c, x0)
        fc = 2.0 * (cost - best_cost) - CHI2_95
        tried.append(c)
        rises.append(fc + CHI2_95)
        if abs(fc) < 1e-3:
            return c
        if fc * fb > 0:
            b, fb = c, fc
            if side == -1:
                fa /= 2
            side = -1
        else:
            a, fa = c, fc
            if side == 1:
                fb /= 2
            side = 1
    return c


def product_text(combo: dict) -> str:
    """A determined combination as a product of powers, ``a * b^0.7143``.

    Parameters
    ----------
    combo : dict
        An entry of :attr:`Statistics.combinations` (``names``, ``exponents``).

    Returns
    -------
    str
    """
    return " * ".join(n if f"{e:.4g}" == "1" else f"{n}^{e:.4g}"
                      for n, e in zip(combo["names"], combo["exponents"]) if abs(e) > 1e-6)


def _number(x: float, unit: str = "") -> str:
    if not math.isfinite(x):
        return "undetermined"
    return f"{x:.5g} {'' if unit == '1' else unit}".rstrip()


def report(fit) -> str:
    """A fit as text: each line names what it states.

    Parameters
    ----------
    fit : Fit

    Returns
    -------
    str
    """
    st = fit.statistics
    lines = [f"calibrate {fit.name}: {len(fit.names)} parameters fitted to "
             f"{len(fit.measurements)} data sets ({st.dof + len(fit.names)} measured values)",
             f"  solver: least squares, trust-region reflective, exact Jacobian; "
             f"{'converged' if fit.converged else 'NOT CONVERGED'} ({fit.message}); "
             f"{fit.evaluations} model evaluations in {fit.seconds:.2f} s"]
    if len(fit.starts) > 1:
        costs = np.array([s["cost"] for s in fit.starts])
        same = int(np.sum(costs <= fit.cost * (1 + 1e-6) + 1e-12))
        lines.append(f"  starts: {len(fit.starts)}; {same} reached the best cost "
                     f"{fit.cost:.6g}")
    lines.append(f"  residuals: chi-square {st.chi_square:.5g} over {st.dof} degrees of "
                 f"freedom, reduced {st.reduced_chi_square:.4g} (1 when the residuals are "
                 "the stated noise)")
    lines.append("  parameters (SI units; standard errors and 95 % intervals from the Jacobian "
                 "with the stated noise):")
    width = max(len(n) for n in fit.names)
    for i, name in enumerate(fit.names):
        unit = fit.units.get(name, "")
        se = st.standard_error[i]
        value = fit.value[name]
        rel = f" ({100 * se / abs(value):.2g} %)" if math.isfinite(se) and value else ""
        verdict = "identifiable" if st.identifiable[i] else "UNIDENTIFIABLE"
        bound = f", at its {fit.active[name]} bound" if name in fit.active else ""
        interval = (f"[{st.interval[i, 0]:.5g}, {st.interval[i, 1]:.5g}]"
                    if math.isfinite(se) else "undetermined")
        lines.append(f"    {name:<{width}}  start {_number(fit.start[name], unit)}, fitted "
                     f"{_number(value, unit)}, standard error {_number(se, unit)}{rel}, "
                     f"95 % {interval}: {verdict}{bound}")
    for combo in st.combinations:
        if combo["exponents"]:
            product = product_text(combo)
            lines.append(f"  unidentifiable: {', '.join(combo['names'])}: the data determine "
                         f"only {product} (to {100 * combo['relative_error']:.2g} %, 1 sigma)")
        elif len(combo["names"]) == 1:
            lines.append(f"  unidentifiable: {combo['names'][0]}: the data do not determine it "
                         f"to within {100 * UNDETERMINED:g} %")
        else:
            lines.append(f"  unidentifiable: {', '.join(combo['names'])}: the data determine "
                         f"no product of them to within {100 * UNDETERMINED:g} %")
    for name, prof in fit.profiles.items():
        unit = fit.units.get(name, "")
        lo = f"open at the bound {prof.lower:.5g}" if prof.lower_open else f"{prof.lower:.5g}"
        hi = f"open at the bound {prof.upper:.5g}" if prof.upper_open else f"{prof.upper:.5g}"
        lines.append(f"  profile likelihood 95 % interval of {name}: [{lo}, {hi}] {unit} "
                     f"({len(prof.values) - 1} refits)".rstrip())
    lines.append("  data sets (RMS of residual / stated noise; about 1 for a good fit):")
    for ds in st.data_sets:
        per = ", ".join(f"{c} {v:.3g}" for c, v in ds["channels"].items())
        lines.append(f"    {ds['name']} ({ds['rig']}, {ds['points']} values): {ds['rms']:.3g}"
                     f" ({per})")
    lines.append("  correlation matrix of the parameters:")
    short = [f"p{i + 1}" for i in range(len(fit.names))]
    lines.append("    " + " " * (width + 5) + " ".join(f"{s:>6}" for s in short))
    for i, name in enumerate(fit.names):
        lines.append(f"    {short[i]:>3} {name:<{width}} " + " ".join(
            f"{c:6.3f}" for c in st.correlation[i]))
    lines.append("  singular values of the Jacobian per unit ln(parameter): " + ", ".join(
        f"{x:.4g}" for x in st.singular_values) + f" (a direction below {1 / UNDETERMINED:g} "
        f"is undetermined: worse than {100 * UNDETERMINED:g} %)")
    return "\n".join(lines)


def _finite(x):
    return float(x) if math.isfinite(x) else None


def as_dict(fit) -> dict:
    """JSON-ready fit (SI units; null where undetermined).

    Parameters
    ----------
    fit : Fit

    Returns
    -------
    dict
    """
    st = fit.statistics
    params = []
    for i, name in enumerate(fit.names):
        params.append({"name": name, "unit": fit.units.get(name, ""),
                       "start": fit.start[name], "value": fit.value[name],
                       "lower_bound": fit.bounds[name][0], "upper_bound": fit.bounds[name][1],
                       "standard_error": _finite(st.standard_error[i]),
                       "interval_95": [_finite(x) for x in st.interval[i]],
                       "identifiable": st.identifiable[i],
                       "at_bound": fit.active.get(name)})
    return {"circuit": fit.name, "parameters": params,
            "correlation": st.correlation.tolist(),
            "singular_values": st.singular_values.tolist(),
            "undetermined_above": UNDETERMINED,
            "unidentifiable": [{**c, "relative_error": _finite(c["relative_error"])}
                               for c in st.combinations],
            "data_sets": st.data_sets,
            "chi_square": st.chi_square, "degrees_of_freedom": st.dof,
            "reduced_chi_square": _finite(st.reduced_chi_square),
            "cost": fit.cost, "converged": fit.converged, "message": fit.message,
            "starts": fit.starts, "evaluations": fit.evaluations, "seconds": fit.seconds,
            "series": [one for m, fitted, started in
                       zip(fit.measurements, fit.predictions, fit.start_predictions)
                       for one in series(m, fitted, started)],
            "profiles": {n: {"lower": p.lower, "upper": p.upper, "lower_open": p.lower_open,
                             "upper_open": p.upper_open, "values": p.values, "rise": p.rise}
                         for n, p in fit.profiles.items()}}


def series(meas, fitted, started) -> list[dict]:
    """One data set's measured, fitted and starting values for plotting (SI units).

    Parameters
    ----------
    meas : Measurement
    fitted, started : Prediction
        The fitted and the starting model's values.

    Returns
    -------
    list of dict
        One entry (a ``steady`` road test: one per angle, each against its own
        acceleration): ``name``, ``rig``, ``x`` (the abscissa: ``name``, ``unit``, ``values``: time,
        frequency, or the static rig's most moved strut deflection), ``displacement`` (corner
        -> m, for force-deflection loops; not for ``frf`` and ``step``), ``transfer``
        (``frf``, ``step``) and
        ``channels``: name -> ``measured``, ``fitted``, ``start``, ``noise`` and ``unit``.
    """
    from hydronet.circuit.components import CORNERS

    out = {"name": meas.name, "rig": meas.rig, "channels": {}}
    if meas.rig == "frf":
        out["x"] = {"name": "frequency", "unit": "Hz",
                    "values": meas.inputs["frequency"].tolist()}
        out["transfer"] = {"output": meas.output, "input": meas.input, "body": meas.body,
                           "unit": meas.units.get("magnitude", "")}
    elif meas.rig == "steady" and len(meas.channels) > 1:  # each angle on its own axis
        import dataclasses
        return [one for ch in meas.channels for one in series(
            dataclasses.replace(meas, name=f"{meas.name} {ch}",
                                channels={ch: meas.channels[ch]}), fitted, started)]
    elif meas.rig == "steady":
        key = "lateral_acceleration" if "roll" in meas.channels else \
            "longitudinal_acceleration"
        out["x"] = {"name": key.replace("_", " "), "unit": "m/s^2",
                    "values": meas.inputs[key].tolist()}
    elif meas.rig == "step":
        out["x"] = {"name": "time from the step", "unit": "s",
                    "values": meas.inputs["time"].tolist()}
        out["transfer"] = {"output": meas.output, "input": meas.input, "body": meas.body,
                           "unit": meas.units.get("response", ""),
                           "amplitude": f"{meas.amplitude:g} {meas.units.get('amplitude', '')}"}
    else:
        disp = meas.inputs["displacement"]
        out["displacement"] = {c: disp[:, k].tolist() for k, c in enumerate(CORNERS)}
        if meas.rig == "time":
            out["x"] = {"name": "time", "unit": "s", "values": meas.inputs["time"].tolist()}
        else:
            k = int(np.argmax(np.ptp(disp, axis=0)))
            out["x"] = {"name": f"{CORNERS[k]}.displacement", "unit": "m",
                        "values": disp[:, k].tolist()}
    for ch, data in meas.channels.items():
        if meas.rig in ("frf", "step"):
            unit = "rad" if ch == "phase" else out["transfer"]["unit"]
        elif meas.rig == "steady":
            unit = "rad"
        else:
            unit = "N" if ch.endswith(".force") else "Pa"
        out["channels"][ch] = {"measured": np.asarray(data).tolist(),
                               "fitted": np.asarray(fitted.values[ch]).tolist(),
                               "start": np.asarray(started.values[ch]).tolist(),
                               "noise": meas.noise[ch], "unit": unit,
                               "relative_noise": meas.rig == "frf" and ch == "magnitude"}
    return [out]


MAX_RESULT_VALUES = 2_000_000
"""The most numbers a calibration result file may hold."""


def read_result(path) -> dict:
    """A calibration result (``hydronet calibrate --json``), checked as it is loaded.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    dict

    Raises
    ------
    CircuitFileError
        Naming the file and the key: not JSON, a missing or mistyped key, a non-finite
        value where one is needed, series of unequal lengths.
    """
    import json

    from hydronet.circuit.components import CORNERS
    from hydronet.errors import CircuitFileError, Problem
    from hydronet.files import read_text

    def fail(key, why):
        return CircuitFileError(str(path), [Problem(key, why + "; give the JSON that "
                                                    "'hydronet calibrate --json' printed")])

    try:
        data = json.loads(read_text(path))
    except ValueError as exc:
        raise fail("file", f"not JSON ({exc})") from None
    if not isinstance(data, dict):
        raise fail("file", "not a calibration result")
    for key, kind in (("circuit", str), ("parameters", list), ("correlation", list),
                      ("data_sets", list), ("series", list), ("unidentifiable", list)):
        if not isinstance(data.get(key), kind):
            raise fail(key, f"missing or not a {kind.__name__}")

    def finite(x, key, optional=False):
        if x is None and optional:
            return
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise fail(key, f"{x!r} is not a finite number")

    n = len(data["parameters"])
    if not 1 <= n <= 50:
        raise fail("parameters", f"{n} parameters; a result has 1 to 50")
    for p in data["parameters"]:
        if not isinstance(p, dict) or not isinstance(p.get("name"), str) or \
                not isinstance(p.get("unit"), str) or not isinstance(p.get("identifiable"),
                                                                     bool):
            raise fail("parameters", "an entry without name, unit or identifiable")
        if "standard_error" not in p:
            raise fail(f"parameters.{p['name']}.standard_error", "missing")
        finite(p.get("start"), f"parameters.{p['name']}.start")
        finite(p.get("value"), f"parameters.{p['name']}.value")
        finite(p.get("standard_error"), f"parameters.{p['name']}.standard_error", True)
        iv = p.get("interval_95")
        if not (isinstance(iv, list) and len(iv) == 2):
            raise fail(f"parameters.{p['name']}.interval_95", "not a pair")
        for x in iv:
            finite(x, f"parameters.{p['name']}.interval_95", True)
    corr = np.asarray(data["correlation"], dtype=object)
    if corr.shape != (n, n):
        raise fail("correlation", f"not {n} x {n}")
    for x in corr.ravel():
        finite(x, "correlation")
    if "reduced_chi_square" not in data:
        raise fail("reduced_chi_square", "missing")
    finite(data.get("reduced_chi_square"), "reduced_chi_square", True)
    for d in data["data_sets"]:
        if not (isinstance(d, dict) and isinstance(d.get("name"), str)
                and isinstance(d.get("rig"), str) and isinstance(d.get("points"), int)):
            raise fail("data_sets", "an entry without name, rig or points")
        finite(d.get("rms"), f"data_sets.{d['name']}.rms")
    for c in data["unidentifiable"]:
        if not (isinstance(c, dict) and isinstance(c.get("names"), list)
                and isinstance(c.get("exponents"), list)
                and all(isinstance(n, str) for n in c["names"])
                and len(c["exponents"]) in (0, len(c["names"]))):
            raise fail("unidentifiable", "an entry without names or exponents")
        for x in c["exponents"]:
            finite(x, "unidentifiable.exponents")
    total = 0
    for s in data["series"]:
        if not (isinstance(s, dict) and isinstance(s.get("name"), str)
                and s.get("rig") in ("static", "frf", "step", "steady", "time")
                and isinstance(s.get("x"), dict)
                and isinstance(s.get("channels"), dict)):
            raise fail("series", "an entry without name, rig, x or channels")
        linear = s["rig"] in ("frf", "step")
        if linear and not (isinstance(s.get("transfer"), dict) and all(
                isinstance(s["transfer"].get(k), str) for k in ("output", "input", "unit"))):
            raise fail(f"series.{s['name']}.transfer", "missing, or without output, input "
                       "and unit")
        if s["rig"] in ("static", "time") and not (isinstance(s.get("displacement"), dict) and
                                      sorted(s["displacement"]) == sorted(CORNERS)):
            raise fail(f"series.{s['name']}.displacement", "missing, or not one list per "
                       "corner")
        x = s["x"].get("values")
        if not isinstance(x, list) or not x or not isinstance(s["x"].get("unit"), str) \
                or not isinstance(s["x"].get("name"), str):
            raise fail(f"series.{s['name']}.x", "name, unit or values missing")
        if not s["channels"]:
            raise fail(f"series.{s['name']}.channels", "empty")
        arrays = [x] + [ch.get(k) for ch in s["channels"].values() if isinstance(ch, dict)
                        for k in ("measured", "fitted", "start")]
        displacement = s.get("displacement") if isinstance(s.get("displacement"), dict) else {}
        arrays += list(displacement.values())
        if len(arrays) != 1 + 3 * len(s["channels"]) + len(displacement):
            raise fail(f"series.{s['name']}.channels", "an entry without its values")
        for a in arrays:
            if not isinstance(a, list) or len(a) != len(x):
                raise fail(f"series.{s['name']}", "values of unequal lengths")
            total += len(a)
            if total > MAX_RESULT_VALUES:
                raise fail("series", f"more than {MAX_RESULT_VALUES} values")
            for v in a:
                finite(v, f"series.{s['name']}")
        for name, ch in s["channels"].items():
            finite(ch.get("noise"), f"series.{s['name']}.{name}.noise")
            if not (isinstance(ch.get("unit"), str) and ch["noise"] > 0):
                raise fail(f"series.{s['name']}.{name}", "unit or positive noise missing")
            if ch.get("relative_noise") and min(ch["measured"] + ch["fitted"]) <= 0:
                raise fail(f"series.{s['name']}.{name}", "a magnitude must be positive")
    return data
