"""Fitting a circuit's parameters to measurements: ``calibrate``.

The fit is a bounded nonlinear least squares (:func:`scipy.optimize.least_squares`,
trust-region reflective) of the residuals ``(model - measured) / noise`` of every
measurement (an ``frf``'s magnitude as ``ln |H|`` over its relative noise, its phase
wrapped to (-180, 180] deg), so data sets of different kinds weigh by their own stated
noise. The parameters are scaled by their starting values (order one), and the Jacobian is
the exact one of :mod:`hydronet.calibration.predict`.

What the fit means (:mod:`hydronet.calibration.statistics`): standard errors and 95 %
intervals from the Jacobian, correlations, the residual RMS of each data set against its
noise, an identifiability verdict per parameter from the singular values of the Jacobian
scaled per unit ``ln p``, and on request a profile-likelihood interval.

Stage: calibration; may import hydronet.export and the stages below.
"""
from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from hydronet.calibration.data import Measurement
from hydronet.calibration.predict import predict
from hydronet.errors import HydronetError
from hydronet.statics.model import SuspensionModel

UNDEFINED = 1e6
"""Residual (in noise units) at a trial point where the model has no answer (the working
point does not exist, an accumulator empties): large, so the solver steps back."""
MAX_PARAMETERS = 50
"""The most parameters one fit may free."""
MAX_STARTS = 100
"""The most starts ``--starts`` may ask for."""
MAX_EVALUATIONS = 200
"""The most model evaluations of one start's least squares."""
PROFILE_EVALUATIONS = 400
"""The evaluations a profile is budgeted for (its refits' least squares together)."""
DEFAULT_SPAN = 10.0
"""Without ``--bounds`` a parameter may move by this factor either way (within its physical
range)."""


@dataclass
class Residuals:
    """The stacked, noise-normalised residuals of every measurement at one parameter set.

    Attributes
    ----------
    r : numpy.ndarray
        Residuals (dimensionless: noise units).
    jac : numpy.ndarray or None
        ``dr / dp`` (per unit of each parameter, SI), ``(residuals, parameters)``.
    predictions : list of Prediction
        The model's values per measurement.
    """

    r: np.ndarray
    jac: np.ndarray | None
    predictions: list


def residuals(model: SuspensionModel, measurements: Sequence[Measurement],
              names: Sequence[str], derivatives: bool = True,
              strict: bool = False) -> Residuals:
    """Noise-normalised residuals ``(model - measured) / noise`` and their exact Jacobian.

    Parameters
    ----------
    model : SuspensionModel
        One design.
    measurements : sequence of Measurement
    names : sequence of str
        Parameters the Jacobian's columns belong to.
    derivatives : bool
        Also compute the Jacobian.
    strict : bool
        A measurement the model cannot predict is an error naming the measurement's file
        (at the starting values), instead of the model's own error (a trial point).

    Returns
    -------
    Residuals
    """
    from hydronet.errors import CircuitFileError

    rows, jacs, preds = [], [], []
    for meas in measurements:
        try:
            pred = predict(model, meas, names, derivatives)
        except CircuitFileError:
            raise
        except HydronetError as exc:
            if not strict:
                raise
            raise meas.error("rig", f"{model.circuit.name} cannot run this {meas.rig} rig at "
                             f"its starting values: {exc}") from None
        preds.append(pred)
        for channel, measured in meas.channels.items():
            value, sd = pred.values[channel], meas.noise[channel]
            d = pred.derivatives.get(channel)
            if meas.rig == "frf" and channel == "magnitude":
                rows.append(np.log(value / measured) / sd)
                if derivatives:
                    jacs.append((d / value).T / sd)
            elif meas.rig == "frf":
                rows.append(np.angle(np.exp(1j * (value - measured))) / sd)
                if derivatives:
                    jacs.append(d.T / sd)
            else:
                rows.append((value - measured) / sd)
                if derivatives:
                    jacs.append(d.T / sd)
    r = np.concatenate(rows)
    return Residuals(r, np.concatenate(jacs) if derivatives else None, preds)


@dataclass
class Fit:
    """A finished fit: what :func:`calibrate` found and how well it is determined.

    Attributes
    ----------
    name : str
        The circuit's name.
    names : list of str
        The fitted parameters.
    start, value : dict
        Starting and fitted values (SI units).
    bounds : dict
        Parameter -> (lower, upper) (SI).
    units : dict
        Parameter -> SI unit.
    statistics : Statistics
        Standard errors, intervals, correlations, identifiability
        (:class:`~hydronet.calibration.statistics.Statistics`).
    measurements : list of Measurement
    predictions : list of Prediction
        The fitted model's values per measurement.
    start_predictions : list of Prediction
        The starting model's values.
    cost : float
        ``sum r^2 / 2`` at the fit (dimensionless).
    starts : list of dict
        Per start: its values and the cost it reached.
    profiles : dict
        Parameter -> :class:`~hydronet.calibration.statistics.Profile`.
    circuit : Circuit
        The fitted circuit.
    message : str
        The solver's last word.
    converged : bool
    seconds : float
        Wall time (s).
    evaluations : int
        Model evaluations (each with its Jacobian).
    """

    name: str
    names: list
    start: dict
    value: dict
    bounds: dict
    units: dict
    statistics: object
    measurements: list
    predictions: list
    start_predictions: list
    cost: float
    starts: list
    profiles: dict
    circuit: object
    message: str
    converged: bool
    seconds: float
    evaluations: int
    active: dict = field(default_factory=dict)

    def report(self) -> str:
        """The fit as text: parameters, data sets, correlations, identifiability.

        Returns
        -------
        str
        """
        from hydronet.calibration.statistics import report
        return report(self)

    def to_dict(self) -> dict:
        """JSON-ready result (SI units; NaN where a value is undetermined).

        Returns
        -------
        dict
        """
        from hydronet.calibration.statistics import as_dict
        return as_dict(self)

    def plot(self, folder: str | None = None):
        """Measured against fitted for every data set, the residuals and the correlations.

        Parameters
        ----------
        folder : str, optional
            Write the figures there as PNG files.

        Returns
        -------
        list of matplotlib.figure.Figure
        """
        from hydronet.pictures.calibration import calibration_figures
        return calibration_figures(self, folder)

    def __repr__(self) -> str:
        return (f"Fit({self.name!r}, {len(self.names)} parameters, {len(self.measurements)} "
                f"data sets, cost {self.cost:.6g})")


def parameter_range(circuit, name: str) -> tuple[str, float, float]:
    """SI unit and physical range ``(lo, hi)`` of a parameter (the loader's limits).

    Parameters
    ----------
    circuit : Circuit
    name : str
        ``component.param``, ``vehicle.field`` or ``fluid.property``.

    Returns
    -------
    (str, float, float)
    """
    from hydronet.circuit.ranges import RANGES
    from hydronet.circuit.vehicle import VEHICLE_LIMITS

    table, _, key = name.partition(".")
    if table == "vehicle":
        limits, unit = VEHICLE_LIMITS.get(key), ""
        rng = RANGES.get(limits) if limits else None
        unit = rng.unit if rng else ""
    elif table == "fluid":
        from hydronet.circuit.fluid import FLUID_FIELDS
        rng, unit = RANGES.get(key), FLUID_FIELDS[key]
    else:
        spec = next(s for s in circuit.components[table].params if s.name == key)
        rng = RANGES.get(spec.limits) if getattr(spec, "limits", None) else None
        unit = spec.unit
    return (unit, rng.lo if rng else -np.inf, rng.hi if rng else np.inf)


def calibrate(circuit, measurements: Sequence[Measurement], fit: Sequence[str],
              bounds: Mapping[str, tuple[float, float]] | None = None, *, starts: int = 1,
              profile: Sequence[str] = (), seed: int = 0, linearisation: str = "polytropic",
              progress: Callable[[float], None] | None = None) -> Fit:
    """Fit parameters of a circuit to measurements.

    Parameters
    ----------
    circuit : Circuit or SuspensionModel
        The circuit with its starting values.
    measurements : sequence of Measurement
        Data sets (:func:`~hydronet.calibration.data.read_measurement`).
    fit : sequence of str
        Parameters to fit (``component.param``, ``vehicle.field`` or globs, each match
        fitted on its own).
    bounds : mapping, optional
        Parameter -> ``(lo, hi)`` (SI). Others may move by :data:`DEFAULT_SPAN` either way
        within their physical range.
    starts : int
        Starts: the circuit's values, then ``starts - 1`` drawn log-uniformly within the
        bounds (seeded by ``seed``); the best fit is kept.
    profile : sequence of str
        Fitted parameters to compute a profile-likelihood interval for.
    seed : int
        Seed of the extra starts.
    linearisation : {"polytropic", "thesis"}
        Gas linearisation of the linear (``frf``) models.
    progress : callable, optional
        Called with the fraction done (dimensionless).

    Returns
    -------
    Fit

    Raises
    ------
    HydronetError
        An unknown parameter or one given twice, bounds that exclude the starting value or
        leave its physical range, no measurement, a measurement the circuit cannot run.
    """
    from scipy.optimize import least_squares

    from hydronet.calibration.statistics import profile_interval, statistics
    from hydronet.circuit.parameters import with_parameters
    from hydronet.design.sensitivity import expand_parameters
    from hydronet.statics.sensitivity import parameter_value

    began = time.perf_counter()
    model = SuspensionModel.of(circuit, linearisation)
    base = model.circuit
    if not measurements:
        raise HydronetError("--data: give at least one measurement file")
    names = expand_parameters(base, list(fit))
    if len(names) > MAX_PARAMETERS:
        raise HydronetError(f"--fit: {len(names)} parameters; fit at most {MAX_PARAMETERS}")
    if not 1 <= starts <= MAX_STARTS:
        raise HydronetError(f"--starts {starts}: give 1 to {MAX_STARTS}")
    start = np.array([parameter_value(base, n) for n in names])
    lo, hi, units = _bounds(base, names, start, dict(bounds or {}))
    for p in profile:
        if p not in names:
            raise HydronetError(f"--profile {p}: not a fitted parameter ({', '.join(names)})")
    scale = np.where(start != 0, np.abs(start), np.maximum(hi - lo, 1e-300))
    counter = {"evaluations": 0}
    budget = MAX_EVALUATIONS * starts + PROFILE_EVALUATIONS * len(profile)
    cache: dict = {}

    def at(theta: np.ndarray, derivatives: bool = True,
           strict: bool = False) -> Residuals | None:
        """The residuals at ``theta`` (SI), cached; None where the model has no answer, or
        (``strict``, at the start) the error naming the measurement."""
        key = (tuple(theta.tolist()), derivatives)
        if key in cache:
            return cache[key]
        try:
            one = SuspensionModel(with_parameters(base, dict(zip(names, theta.tolist()))),
                                  linearisation, model.derivation)
            got = residuals(one, measurements, names, derivatives, strict)
            if not np.all(np.isfinite(got.r)) or (derivatives and
                                                   not np.all(np.isfinite(got.jac))):
                got = None
        except HydronetError:  # no model at this trial point (the solver steps back)
            if strict:
                raise
            got = None
        counter["evaluations"] += 1
        if progress:  # of the evaluation budget of every start and profile refit
            progress(min(1.0, counter["evaluations"] / budget))
        cache.clear()
        cache[key] = got
        return got

    # at the starting values every rig must run (the evaluation the solver starts from)
    first = at((start / scale) * scale, strict=True)
    if first is None:
        first = residuals(SuspensionModel(with_parameters(base, dict(zip(names, start))),
                                          linearisation, model.derivation), measurements,
                          names)  # its residuals are not finite: said below
    m = first.r.size
    unseen = [n for n, col in zip(names, first.jac.T) if not np.any(col)]
    if unseen:
        raise HydronetError(f"--fit {', '.join(unseen)}: none of the data depend on "
                            f"{'it' if len(unseen) == 1 else 'them'} at the starting values; "
                            "fit it with data that see it (a damper needs motion, not a "
                            "static rig)")
    if not np.all(np.isfinite(first.r)) or not np.all(np.isfinite(first.jac)):
        raise HydronetError("the residuals at the starting values are not finite numbers: "
                            "a stated noise is too small for them; give the noise in the "
                            "unit of its channel")
    if m < len(names):
        raise HydronetError(f"--fit: {len(names)} parameters but only {m} measured values; "
                            "fit fewer parameters or give more data")

    def solve(x0: np.ndarray, free: np.ndarray, fixed: np.ndarray):
        """Least squares over the ``free`` scaled coordinates, others at ``fixed``."""
        def theta_of(x):
            full = fixed.copy()
            full[free] = x
            return full * scale

        def fun(x):
            got = at(theta_of(x))
            return np.full(m, UNDEFINED) if got is None else got.r

        def jac(x):
            got = at(theta_of(x))
            if got is None:
                return np.zeros((m, int(free.sum())))
            return got.jac[:, free] * scale[free]

        return least_squares(fun, x0, jac=jac, bounds=(lo[free] / scale[free],
                                                       hi[free] / scale[free]),
                             method="trf", x_scale=1.0, xtol=1e-12, ftol=1e-12, gtol=1e-10,
                             max_nfev=MAX_EVALUATIONS)

    rng = np.random.default_rng(seed)
    tried, best = [], None
    all_free = np.ones(len(names), bool)
    for k in range(starts):
        if k == 0:
            x0 = start / scale
        else:
            x0 = np.exp(rng.uniform(np.log(np.maximum(lo, 1e-300)),
                                    np.log(hi))) / scale
            x0 = np.where(lo > 0, x0, rng.uniform(lo, hi) / scale)
        sol = solve(x0, all_free, x0.copy())
        tried.append({"start": dict(zip(names, (x0 * scale).tolist())),
                      "value": dict(zip(names, (sol.x * scale).tolist())),
                      "cost": float(sol.cost)})
        if best is None or sol.cost < best.cost:
            best = sol
    theta = best.x * scale
    final = at(theta)
    if final is None:
        raise HydronetError("the fit ended where the model has no answer; give bounds that "
                            "keep the circuit valid")
    active = {}
    for n, x, a, b in zip(names, theta, lo, hi):
        if x <= a * (1 + 1e-9) + 1e-300:
            active[n] = "lower"
        elif x >= b * (1 - 1e-9):
            active[n] = "upper"
    stats = statistics(names, theta, final.jac, final.r, measurements, scale)
    profiles = {}
    for p in profile:
        i = names.index(p)
        free = all_free.copy()
        free[i] = False
        profiles[p] = profile_interval(
            lambda value, x0, i=i, free=free: _refit(solve, value, i, free, best.x, scale, x0),
            p, theta[i], float(stats.standard_error[i]), float(best.cost), lo[i], hi[i])
    fitted = with_parameters(base, dict(zip(names, theta.tolist())))
    return Fit(base.name, names, dict(zip(names, start.tolist())),
               dict(zip(names, theta.tolist())),
               {n: (float(a), float(b)) for n, a, b in zip(names, lo, hi)}, units, stats,
               list(measurements), final.predictions, first.predictions, float(best.cost),
               tried, profiles, fitted, str(best.message), bool(best.status > 0),
               time.perf_counter() - began, counter["evaluations"], active)


def _refit(solve, value: float, i: int, free: np.ndarray, x_best: np.ndarray,
           scale: np.ndarray, x0: np.ndarray | None):
    """Cost of the best fit with parameter ``i`` held at ``value`` (SI), and its free
    coordinates (the next refit's start)."""
    fixed = x_best.copy()
    fixed[i] = value / scale[i]
    start = x_best[free] if x0 is None else x0
    sol = solve(start, free, fixed)
    return float(sol.cost), sol.x


def _bounds(circuit, names: Sequence[str], start: np.ndarray, given: dict):
    """Lower and upper bounds and units of the fitted parameters."""
    from hydronet.textutil import closest

    lo, hi, units = np.empty(len(names)), np.empty(len(names)), {}
    for name in given:
        if name not in names:
            hint = closest(name, names)
            raise HydronetError(f"--bounds {name}: not a fitted parameter"
                                + (f"; did you mean {hint}?" if hint else
                                   f" ({', '.join(names)})"))
    for k, (name, value) in enumerate(zip(names, start)):
        unit, phys_lo, phys_hi = parameter_range(circuit, name)
        units[name] = unit
        if name in given:
            a, b = given[name]
            if not (phys_lo <= a and b <= phys_hi):
                raise HydronetError(f"--bounds {name}={a:g}:{b:g}: outside its physical range "
                                    f"[{phys_lo:g}, {phys_hi:g}] {unit}".rstrip())
        elif value > 0:
            a, b = max(value / DEFAULT_SPAN, phys_lo), min(value * DEFAULT_SPAN, phys_hi)
        else:
            span = max(abs(value), 1.0)
            a, b = max(value - DEFAULT_SPAN * span, phys_lo), min(value + DEFAULT_SPAN * span,
                                                                  phys_hi)
        if not a <= value <= b:
            raise HydronetError(f"--bounds {name}={a:g}:{b:g} exclude its starting value "
                                f"{value:g} {unit}: widen them, or start elsewhere with --set "
                                f"{name}=VALUE".replace(" :", ":"))
        lo[k], hi[k] = a, b
    return lo, hi, units
