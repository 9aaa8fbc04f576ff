"""Nonlinear static curves: force or moment vs deflection in each mode (fixed body).

The data of the thesis's static-stiffness figures (3.5, 3.10, 5.2, 6.2): every
accumulator follows its polytropic law ``p V**gamma = const`` (the gas
linearisation option does not apply here), springs and anti-roll bars are
linear. Forces are changes from the static state. Tangent stiffness is the
derivative of the force or moment with respect to the mode coordinate, secant
stiffness their ratio.

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hydronet.circuit.modes import (
    COORDINATE_UNITS,
    FORCE_UNITS,
    MODES,
    UNITS,
    axle_roll_vectors,
    bounce_vectors,
    pitch_vectors,
    roll_vectors,
)
from hydronet.errors import NumericalError
from hydronet.statics.model import SuspensionModel
from hydronet.statics.numeric import evaluate
from hydronet.statics.working_point import volume_incidence

DEFAULT_RANGES = {"bounce": 0.08, "roll": np.radians(4.0), "pitch": np.radians(2.0),
                  "warp": np.radians(6.0)}
"""Half-range of each mode coordinate (m for bounce, rad otherwise)."""


@dataclass
class ModeCurve:
    """One mode's static curve; NaN where the computation failed (see notes)."""

    mode: str
    coordinate: np.ndarray
    force: np.ndarray
    tangent: np.ndarray
    secant: np.ndarray


@dataclass
class StaticCurves:
    """Static curves of one suspension, one :class:`ModeCurve` per mode."""

    name: str
    curves: dict[str, ModeCurve]
    notes: list[str] = field(default_factory=list)
    colour: str | None = None

    def to_dict(self) -> dict:
        """JSON-ready curves: per mode the coordinate, force and tangent stiffness with units."""
        return {"name": self.name, "notes": self.notes,
                "curves": {m: {"coordinate": c.coordinate.tolist(), "force": c.force.tolist(),
                               "tangent": c.tangent.tolist(), "secant": c.secant.tolist(),
                               "units": {"coordinate": COORDINATE_UNITS[m],
                                         "force": FORCE_UNITS[m], "stiffness": UNITS[m]}}
                           for m, c in self.curves.items()}}

    def rows(self):
        """Tidy rows: configuration, mode, coordinate, force, tangent, secant and units."""
        for m, c in self.curves.items():
            for x, f, kt, ks in zip(c.coordinate, c.force, c.tangent, c.secant):
                yield {"configuration": self.name, "mode": m, "coordinate": x,
                       "coordinate_unit": COORDINATE_UNITS[m], "force": f,
                       "force_unit": FORCE_UNITS[m], "tangent_stiffness": kt,
                       "secant_stiffness": ks, "stiffness_unit": UNITS[m]}

    def table(self) -> str:
        """Plain-text summary of the curves for the terminal."""
        lines = [f"{self.name}: static curves (polytropic gas, change from the static state)"]
        for m, c in self.curves.items():
            lines.append(f"  {m}: {'coordinate':>12} {'force/moment':>14} {'tangent':>14} "
                         f"({COORDINATE_UNITS[m]}, {FORCE_UNITS[m]}, {UNITS[m]})")
            for i in np.linspace(0, len(c.coordinate) - 1, min(9, len(c.coordinate))).astype(int):
                lines.append(f"         {c.coordinate[i]:12.5g} {c.force[i]:14.6g} "
                             f"{c.tangent[i]:14.6g}")
        return "\n".join(lines)

    def plot(self, path: str | None = None, quantity: str = "stiffness"):
        """Plot the curves (see :func:`hydronet.pictures.plots.plot_static_curves`).

        Parameters
        ----------
        path : str, optional
            File to write (.png, .svg, .pdf).
        quantity : {"stiffness", "force"}
            Tangent stiffness (N/m, N m/rad) or force and moment (N, N m).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from hydronet.pictures.plots import plot_static_curves
        return plot_static_curves([self], path, quantity=quantity)


class _Struts:
    """Numeric nonlinear strut forces F(X) (N) of a model, from the static state."""

    def __init__(self, model: SuspensionModel):
        der = model.derivation
        self.k_mech = evaluate(der.K_springs + der.K_bars, der, model.values)
        self.g = volume_incidence(model.circuit.network)
        self.states = list(model.states.values())

    def force(self, x: np.ndarray) -> np.ndarray:
        pushed = self.g @ x
        dp = np.array([s.pressure_after(v) - s.pressure for s, v in zip(self.states, pushed)])
        return self.k_mech @ x + (self.g.T @ dp if len(dp) else 0.0)


def static_curves(model: SuspensionModel, modes: list[str] | None = None, points: int = 41,
                  ranges: dict[str, float] | None = None) -> StaticCurves:
    """Nonlinear static force/moment and stiffness vs mode deflection.

    Parameters
    ----------
    model : SuspensionModel
    modes : list of str, optional
        Modes to compute (default all four).
    points : int
        Points per curve, symmetric about zero.
    ranges : dict, optional
        Half-range per mode (m for bounce, rad for roll, pitch and warp);
        defaults in :data:`DEFAULT_RANGES`.

    Returns
    -------
    StaticCurves
        Points beyond a failure (an accumulator emptied or its gas compressed
        to nothing) are NaN and the failure is listed in ``notes``.
    """
    struts = _Struts(model)
    veh = model.circuit.vehicle
    ranges = {**DEFAULT_RANGES, **(ranges or {})}
    out, notes = {}, []
    for mode in modes or MODES:
        coord = np.linspace(-ranges[mode], ranges[mode], points)
        force = np.full(points, np.nan)
        failed: set[int] = set()  # sides (-1, +1) that have failed
        for i in np.argsort(np.abs(coord), kind="stable"):
            side = int(np.sign(coord[i]))
            if side in failed:
                continue
            try:
                force[i] = _mode_force(struts, veh, mode, coord[i])
            except NumericalError as exc:
                failed.add(side)
                notes.append(f"{mode} at {coord[i]:.4g} {COORDINATE_UNITS[mode]}: {exc}")
        tangent = np.gradient(force, coord)
        with np.errstate(invalid="ignore", divide="ignore"):
            secant = np.where(coord != 0, force / coord, tangent)
        out[mode] = ModeCurve(mode, coord, force, tangent, secant)
    return StaticCurves(model.circuit.name, out, notes, model.circuit.colour)


def _mode_force(struts: _Struts, veh, mode: str, q: float) -> float:
    wf, wr = veh.track_front, veh.track_rear
    if mode == "bounce":
        u, w = bounce_vectors()
    elif mode == "roll":
        u, w = roll_vectors(wf, wr)
    elif mode == "pitch":
        u, w = pitch_vectors(veh.cg_to_front_axle, veh.cg_to_rear_axle)
    else:
        return _warp_moment(struts, veh, q)
    return float(np.dot(w, struts.force(np.asarray(u, float) * q)))


def _warp_moment(struts: _Struts, veh, theta: float) -> float:
    """Front-axle moment at warp angle ``theta`` with zero net roll moment (N m)."""
    from scipy.optimize import brentq

    uf, ur = (np.asarray(v, float) for v in axle_roll_vectors(veh.track_front, veh.track_rear))

    def moments(phi_f):
        f = struts.force(uf * phi_f + ur * (phi_f - theta))
        return float(uf @ f), float(ur @ f)

    def net(phi_f):
        mf, mr = moments(phi_f)
        return mf + mr

    if theta == 0:
        return 0.0
    lin = _linear_split(struts, uf, ur)
    if lin is None:  # no roll stiffness at all: any split, no moment
        return 0.0
    guess = theta * lin

    def side(phi_f):  # sign of the net roll moment; None where the gas law fails
        try:
            return np.sign(net(phi_f))
        except NumericalError:
            return None

    step = 1e-3 * abs(theta)
    s0 = side(guess)
    if s0 is None:
        raise NumericalError(f"the zero-roll-moment split at warp {theta:.4g} rad empties an "
                             "accumulator", component="warp")
    lo = hi = guess
    for _ in range(80):  # grow the bracket geometrically from the linear split
        if s0 == 0:
            return moments(guess)[0]
        for trial in (guess - step, guess + step):
            st = side(trial)
            if st is not None and st != s0:
                lo, hi = sorted((guess, trial))
                break
        else:
            step *= 2
            continue
        break
    else:
        raise NumericalError(f"no zero-roll-moment split found at warp {theta:.4g} rad",
                             component="warp")
    phi_f = brentq(net, lo, hi, xtol=1e-14, rtol=1e-12)
    return moments(phi_f)[0]


def _linear_split(struts: _Struts, uf: np.ndarray, ur: np.ndarray) -> float | None:
    """Front roll angle per unit warp angle from the linear stiffness, or None."""
    k = struts.k_mech + struts.g.T @ np.diag([s.stiffness() for s in struts.states]) @ struts.g \
        if struts.states else struts.k_mech
    a, b, c = uf @ k @ uf, uf @ k @ ur, ur @ k @ ur
    total = a + 2 * b + c
    return None if abs(total) < 1e-12 * max(abs(a), abs(c), 1.0) else (b + c) / total


def write_csv(results: list[StaticCurves], path: str) -> None:
    """Write the curves of several suspensions to one tidy CSV file, atomically.

    Parameters
    ----------
    results : list of StaticCurves
    path : str
        The CSV file.
    """
    from hydronet.files import write_rows
    write_rows([r for res in results for r in res.rows()], path)


__all__ = ["ModeCurve", "StaticCurves", "static_curves", "write_csv"]
