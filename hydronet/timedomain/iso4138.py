"""ISO 4138 steady-state circular driving: the understeer gradient by the constant-radius and
the constant-speed methods, with the closed-loop driver of :mod:`hydronet.timedomain.driver`.

- **Constant radius**: the driver follows a circle of radius ``R`` while a speed controller
  holds a staircase of speeds ``V_k = sqrt(a_k g R)`` (lateral accelerations ``a_k`` in steps
  of ``step_g``): each speed is ramped in over ``ramp`` s and held ``hold`` s; the last
  ``window`` s of each hold are its steady-state point (means of steer, lateral
  acceleration, yaw rate and speed; the speeds' minimum and maximum are reported).
- **Constant speed**: the speed controller holds ``V`` while the road-wheel steer rises slowly
  (``steer_rate``); every sample is a quasi-steady point.

Either way the understeer gradient is the slope, fitted by least squares over the linear
range (steady points with ``|a_y| <= fit_max_g``, 0.4 g by default), of the road-wheel steer
beyond the kinematic (Ackermann) angle, ``delta - L kappa`` with the path curvature
``kappa = r / u`` actually driven, against the lateral acceleration ``a_y`` (body axes at the
sprung CG): ISO 4138's ``d delta / d a_y - d(L / R) / d a_y``. Where the vehicle gives a
steering ratio the steering-wheel angle gradient ``i_s d delta / d a_y`` is reported too.
The limit lateral acceleration is the highest steady ``a_y`` reached (constant radius: the
last step whose circle and speed were held; constant speed: the peak).

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hydronet.tables import Tidy
from hydronet.timedomain.driver import Driver
from hydronet.timedomain.inputs import Manoeuvre

MAX_STEER_DEG = 6.0
"""Last road-wheel steer angle (degrees) of the constant-speed method's ramp."""
FIT_MAX_G = 0.4
"""Upper end (g) of the lateral-acceleration range the gradient is fitted over."""
HELD_SPREAD_G = 0.05
"""A constant-radius step is held when, over the last 1.5 s of its hold, the radius driven
and the speed are within 2 % of the circle's and the target's and the lateral acceleration
spreads (max - min) by at most this (g)."""


def constant_radius(radius: float = 100.0, step_g: float = 0.05, max_g: float = 1.0,
                    ramp: float = 2.0, hold: float = 5.0, gravity: float = 9.81,
                    lead_in: float = 6.0) -> Manoeuvre:
    """ISO 4138's constant-radius method: the circle followed, the speed held in steps.

    Parameters
    ----------
    radius : float
        Circle radius (m; positive a left turn).
    step_g, max_g : float
        Lateral-acceleration steps and the last step (g).
    ramp, hold : float
        Time to ramp each speed in and to hold it (s).
    lead_in : float
        Extra time of the first step (s): the driver turns in from the straight entry.
    gravity : float
        g (m/s^2) of the steps' speeds.

    Returns
    -------
    Manoeuvre
        With its driver, target speed and ``marks``: ``radius``, ``holds`` (each step's hold
        window, s) and ``speeds`` (m/s); the run's entry speed is ``speeds[0]``.
    """
    for name, value, lo, hi in (("step_g", step_g, 0.0, 1.0), ("max_g", max_g, 0.0, 2.0),
                                ("ramp", ramp, 0.0, 60.0), ("hold", hold, 1.0, 600.0)):
        if not (math.isfinite(value) and lo < value <= hi):
            raise ValueError(f"{name} {value!r}: give a finite value in ({lo:g}, {hi:g}]")
    levels = np.arange(step_g, max_g + step_g / 2, step_g)
    speeds = np.sqrt(levels * gravity * abs(radius))
    times, values, holds = [0.0], [speeds[0]], []
    t = 0.0
    for k, v in enumerate(speeds):
        if k:
            t += ramp
            times.append(t)
            values.append(v)
        extra = lead_in if k == 0 else 0.0
        holds.append((t, t + hold + extra))
        t += hold + extra
        times.append(t)
        values.append(v)
    times, values = np.array(times), np.array(values)

    def target(time):
        return float(np.interp(time, times, values))
    return Manoeuvre(f"ISO 4138 constant radius {abs(radius):g} m", target_speed=target,
                     driver=Driver(radius=radius, speed_control=True),
                     marks={"radius": radius, "holds": tuple(holds), "speeds": tuple(speeds),
                            "levels": tuple(levels), "duration": float(t)},
                     breaks=tuple(times[1:-1]), linear=True)


def constant_speed(speed: float, steer_rate_deg_s: float = 0.1, max_steer_deg: float = 6.0,
                   start: float = 2.0, steer_sign: float = 1.0) -> Manoeuvre:
    """ISO 4138's constant-speed method: the speed held, the road-wheel steer ramped slowly.

    Parameters
    ----------
    speed : float
        The speed held (m/s).
    steer_rate_deg_s : float
        Road-wheel steer rate (degrees/s, not rad).
    max_steer_deg : float
        Last road-wheel steer angle (degrees).
    start : float
        Time the ramp starts (s).
    steer_sign : float
        +1 a left turn, -1 a right turn.

    Returns
    -------
    Manoeuvre
        Steer (rad at gain 1, divided by the vehicle's front gain when run: see
        :func:`understeer`), the target speed, and ``marks``: ``steady`` (the ramp's start, s)
        and ``duration``.
    """
    for name, value, lo, hi in (("steer rate", steer_rate_deg_s, 0.0, 10.0),
                                ("max steer", max_steer_deg, 0.0, 30.0)):
        if not (math.isfinite(value) and lo < value <= hi):
            raise ValueError(f"{name} {value!r} deg: give a finite value in ({lo:g}, {hi:g}]")
    rate = math.radians(steer_rate_deg_s) * math.copysign(1.0, steer_sign)
    end = start + max_steer_deg / steer_rate_deg_s

    def steer(t):
        return rate * min(max(t - start, 0.0), end - start)
    return Manoeuvre(f"ISO 4138 constant speed {3.6 * speed:g} km/h", steer,
                     target_speed=lambda t: speed, driver=Driver(speed_control=True),
                     marks={"steady": start, "duration": float(end)},
                     breaks=(start, end), linear=True)


@dataclass
class UndersteerResult(Tidy):
    """ISO 4138 steady-state result of one design (angles in degrees, accelerations in g).

    Attributes
    ----------
    name, method : str
        The design and the method (``constant radius`` or ``constant speed``).
    gradient_deg_g : float
        Understeer gradient: road-wheel steer beyond the kinematic angle per lateral
        acceleration (deg/g), fitted over ``fit_range_g``.
    steering_wheel_gradient_deg_g : float or None
        Steering-wheel angle gradient ``i_s d delta / d a_y`` (deg/g), where the vehicle
        gives a steering ratio.
    fit_range_g : (float, float)
        Lateral accelerations of the points fitted (g).
    residual_deg : float
        RMS residual of the fit (degrees of road-wheel steer).
    points : int
        Points fitted.
    limit_lateral_g : float
        Highest steady lateral acceleration reached (g): constant radius, the last step
        held; constant speed, the peak (nan when the steer ramp ended before it).
    bicycle_deg_g : float
        The linear whole-vehicle bicycle model's gradient (deg/g), for reference.
    steps : list of dict
        Constant radius: each speed step's level (g), target and held speeds (km/h,
        min/max), lateral acceleration (g), road-wheel steer and steer beyond the kinematic
        angle (deg), radius driven (m) and whether it was held (up to the first one not
        held); constant speed: the fitted samples in bins of ``step_g``.
    status, outcome : str
        Of the run.
    """

    name: str
    method: str
    gradient_deg_g: float
    steering_wheel_gradient_deg_g: float | None
    fit_range_g: tuple[float, float]
    residual_deg: float
    points: int
    limit_lateral_g: float
    bicycle_deg_g: float
    steps: list = field(default_factory=list)
    status: str = "ok"
    outcome: str = "completed"

    def to_dict(self) -> dict:
        """The result as plain numbers and text (JSON-ready)."""
        return {"name": self.name, "method": self.method, "standard": "ISO 4138",
                "understeer_gradient_deg_g": self.gradient_deg_g,
                "steering_wheel_gradient_deg_g": self.steering_wheel_gradient_deg_g,
                "fit_range_g": list(self.fit_range_g), "fit_residual_deg": self.residual_deg,
                "points_fitted": self.points, "limit_lateral_acceleration_g":
                self.limit_lateral_g, "bicycle_model_gradient_deg_g": self.bicycle_deg_g,
                "steps": self.steps, "status": self.status, "outcome": self.outcome}

    def rows(self) -> list[dict]:
        """One row per constant-radius step or constant-speed bin."""
        return [{"name": self.name, **s} for s in self.steps]


def _radius_steps(manoeuvre, t, ay, u, r, delta, beyond, radius, spun) -> list[dict]:
    """The constant-radius method's steps up to the first one not held (each judged over the
    last 1.5 s of its hold: :data:`HELD_SPREAD_G`, and the car not spun out by then)."""
    steps = []
    g_levels = manoeuvre.marks["levels"]
    for (t0, t1), target, level in zip(manoeuvre.marks["holds"], manoeuvre.marks["speeds"],
                                       g_levels):
        w = (t >= t1 - 1.5) & (t <= t1)
        if t[-1] < t1 - 1e-9 or not w.any():
            break
        driven = float(np.mean(u[w] / np.where(np.abs(r[w]) > 1e-9, np.abs(r[w]), np.inf)))
        held = (abs(driven - abs(radius)) <= 0.02 * abs(radius)
                and abs(np.mean(u[w]) - target) <= 0.02 * target
                and np.ptp(ay[w]) <= HELD_SPREAD_G and spun > t1)
        steps.append({"level_g": float(level), "target_speed_kmh": 3.6 * float(target),
                      "min_speed_kmh": 3.6 * float(u[w].min()),
                      "max_speed_kmh": 3.6 * float(u[w].max()),
                      "lateral_acceleration_g": float(np.mean(ay[w])),
                      "road_wheel_steer_deg": float(np.degrees(np.mean(delta[w]))),
                      "beyond_deg": float(np.mean(beyond[w])),
                      "radius_driven_m": driven, "held": bool(held)})
        if not held:
            break
    return steps


def _speed_bins(ay, beyond, u, r, delta, top: float, width: float) -> list[dict]:
    """The constant-speed method's quasi-steady samples up to ``top`` g summarised in
    lateral-acceleration bins of ``width`` g: the speeds held (min/max), the mean lateral
    acceleration and steer in each."""
    bins = []
    for lo in np.arange(0.0, top, width):
        w = (ay >= lo) & (ay < min(lo + width, top + 1e-12))
        if not w.any():
            continue
        bins.append({"level_g": float(lo + width / 2), "target_speed_kmh": 3.6 * float(u[0]),
                     "min_speed_kmh": 3.6 * float(u[w].min()),
                     "max_speed_kmh": 3.6 * float(u[w].max()),
                     "lateral_acceleration_g": float(np.mean(ay[w])),
                     "road_wheel_steer_deg": float(np.degrees(np.mean(delta[w]))),
                     "beyond_deg": float(np.mean(beyond[w])),
                     "radius_driven_m": float(np.mean(u[w] / np.maximum(np.abs(r[w]), 1e-9))),
                     "held": True})
    return bins


def understeer(model, method: str = "constant-radius", radius: float = 100.0,
               speed: float = 80 / 3.6, fit_max_g: float = FIT_MAX_G, step_g: float = 0.05,
               max_g: float = 1.0, steer_rate_deg_s: float = 0.1, engine: str = "auto",
               tyre=None, mu: float = 1.0, dt: float = 0.01) -> UndersteerResult:
    """Run ISO 4138 on one design and fit its understeer gradient.

    Parameters
    ----------
    model : SuspensionModel
        One design on a 14-DOF vehicle.
    method : {"constant-radius", "constant-speed"}
        ISO 4138's method.
    radius : float
        Circle radius of the constant-radius method (m).
    speed : float
        Speed of the constant-speed method (m/s).
    fit_max_g : float
        Upper end of the fitted lateral-acceleration range (g).
    step_g, max_g : float
        Lateral-acceleration steps of the constant-radius method (g).
    steer_rate_deg_s : float
        Road-wheel steer rate of the constant-speed method (degrees/s).
    engine, tyre, mu, dt
        As for :func:`~hydronet.timedomain.simulate.simulate` (dt in s).

    Returns
    -------
    UndersteerResult
    """
    from hydronet.timedomain.simulate import _vehicle, simulate
    if not (math.isfinite(fit_max_g) and 0.05 <= fit_max_g <= 1.5):
        raise ValueError(f"fit_max_g {fit_max_g!r}: give a finite value in [0.05, 1.5] g")
    v = model.circuit.vehicle
    g = v.gravity
    if v.steer_front == 0:
        raise ValueError(f"vehicle {v.name}: steer_front is 0, so no steer can turn it")
    if method == "constant-radius":
        if fit_max_g < 2 * step_g - 1e-9:
            raise ValueError(f"fit_max_g {fit_max_g:g} g holds fewer than two steps of "
                             f"{step_g:g} g; give at least {2 * step_g:g} g")
        manoeuvre = constant_radius(radius, step_g, max_g, gravity=g)
        entry = manoeuvre.marks["speeds"][0]
        turn = math.copysign(1.0, radius)
    elif method == "constant-speed":
        gain = abs(v.steer_front)
        manoeuvre = constant_speed(speed, steer_rate_deg_s / gain, MAX_STEER_DEG / gain)
        entry, turn = speed, 1.0
    else:
        raise ValueError(f"unknown method {method!r}; use constant-radius or constant-speed")
    run = simulate(model, manoeuvre, speed=entry, duration=manoeuvre.marks["duration"], dt=dt,
                   engine=engine, tyre=tyre, mu=mu)
    vehicle = _vehicle(model, tyre, mu)
    t, out = run.time, run.outputs
    ay = turn * out["lateral_acc"] / g          # positive in the turn's direction
    u, r = run.channel("u"), run.channel("r")
    delta = out["steer"] * v.steer_front
    beyond = turn * np.degrees(delta - v.wheelbase * r / np.maximum(u, 1.0))
    spun = min((te for kind, te in run.events if kind == "spun out"), default=np.inf)
    if method == "constant-radius":
        steps = _radius_steps(manoeuvre, t, ay, u, r, delta, beyond, radius, spun)
        held = [s for s in steps if s["held"]]
        fitted = [s for s in held if s["level_g"] <= fit_max_g + 1e-9]
        x = np.array([s["lateral_acceleration_g"] for s in fitted])
        yv = np.array([s["beyond_deg"] for s in fitted])
        limit = max((s["lateral_acceleration_g"] for s in held), default=float("nan"))
    else:
        late = (t >= manoeuvre.marks["steady"] + 1.0) & (t < spun)
        index = np.flatnonzero(late)
        peak = index[int(np.argmax(ay[index]))] if len(index) else 0
        rising = index[index <= peak]
        x, yv = ay[rising], beyond[rising]
        # the peak is the limit unless the steer ramp ended first (then not reached)
        limit = float(ay[peak]) if len(index) and peak < index[-1] - 10 else float("nan")
        x, yv = x[x <= fit_max_g], yv[x <= fit_max_g]
        steps = _speed_bins(ay[rising], beyond[rising], u[rising], r[rising], delta[rising],
                            float(x.max()) if len(x) else 0.0, step_g)
    if len(x) < 2:
        gradient, residual, lo, hi = (float("nan"),) * 4
    else:
        slope, intercept = np.polyfit(x, yv, 1)
        gradient = float(slope)
        residual = float(np.sqrt(np.mean((yv - (slope * x + intercept)) ** 2)))
        lo, hi = float(x.min()), float(x.max())
    ratio = getattr(v, "steering_ratio", None)
    wheel = None
    if ratio is not None and np.isfinite(gradient):
        ackermann = 0.0 if method == "constant-radius" else math.degrees(
            v.wheelbase * g / speed ** 2)
        wheel = float(ratio * (gradient + ackermann))
    from hydronet.timedomain.bicycle import understeer_gradient
    return UndersteerResult(model.circuit.name, method.replace("-", " "), gradient, wheel,
                            (lo, hi), residual, len(x), limit,
                            float(math.degrees(understeer_gradient(vehicle) * g)), steps,
                            run.status, run.outcome)
