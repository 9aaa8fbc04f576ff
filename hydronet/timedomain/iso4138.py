"""ISO 4138 steady-state circular driving: the understeer gradient by the constant-radius and
the constant-speed methods, with the closed-loop driver of :mod:`hydronet.timedomain.driver`.

- **Constant radius**: the driver follows a circle of radius ``R`` while a speed controller
  holds a staircase of speeds ``V_k = sqrt(a_k g R)`` (lateral accelerations ``a_k`` in steps
  of ``step_g``): each speed is ramped in over ``ramp`` s and held ``hold`` s.
- **Constant speed**: the speed controller holds ``V`` while the road-wheel steer steps
  through ``(L / V^2 + K) a_k`` (the bicycle model's estimate of the steer for ``a_k``),
  each ramped in over 1 s and held 5 s (ISO 4138's steer increments; a continuous ramp
  biases the result where the tyres are nonlinear, see :func:`constant_speed`).

The last 1.5 s of each hold are its steady-state point (means of steer, lateral
acceleration, yaw rate and speed; the speeds' minimum and maximum are reported), up to the
first step not held. Either way the understeer gradient is the slope, fitted by least
squares over the linear range (the steps of level up to ``fit_max_g``, 0.4 g by default), of
the road-wheel steer
beyond the kinematic (Ackermann) angle, ``delta - L kappa`` with the path curvature
``kappa = r / u`` actually driven, against the lateral acceleration ``a_y`` (body axes at the
sprung CG): ISO 4138's ``d delta / d a_y - d(L / R) / d a_y``. Where the vehicle gives a
steering ratio the steering-wheel angle gradient ``i_s d delta / d a_y`` is reported too.
The limit lateral acceleration is the highest steady ``a_y`` of a step held.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hydronet.tables import Tidy
from hydronet.timedomain.driver import Driver
from hydronet.timedomain.inputs import Manoeuvre

MAX_STEER_DEG = 15.0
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


def constant_speed(speed: float, steers_deg, ramp: float = 1.0, hold: float = 5.0,
                   lead_in: float = 2.0) -> Manoeuvre:
    """ISO 4138's constant-speed method, by steer increments: the speed held while the steer
    input steps through ``steers_deg``, each ramped in over ``ramp`` s and held ``hold`` s (a
    continuous ramp biases the gradient where the tyres are nonlinear: at 120 km/h even 0.03
    deg/s of road-wheel steer raises the lateral acceleration 0.018 g/s, and the yaw
    acceleration that takes shifts the axles' side-force split by 0.1 %, 20 % of the steer
    beyond Ackermann at 0.4 g).

    Parameters
    ----------
    speed : float
        The speed held (m/s).
    steers_deg : sequence of float
        Steer input levels (degrees at unit steer gain; positive a left turn), increasing in
        size.
    ramp, hold : float
        Time to ramp each level in and to hold it (s).
    lead_in : float
        Straight running before the first step (s).

    Returns
    -------
    Manoeuvre
        Steer (rad at gain 1), the target speed, and ``marks``: ``holds`` (each step's hold
        window, s), ``steers`` (rad) and ``duration`` (s).
    """
    steers = np.radians(np.asarray(steers_deg, float))
    if steers.ndim != 1 or not len(steers) or not np.all(np.isfinite(steers)) \
            or np.any(np.abs(steers) > math.radians(30.0)):
        raise ValueError("steer levels: give finite levels of at most 30 degrees")
    for name, value, lo, hi in (("ramp", ramp, 0.0, 60.0), ("hold", hold, 1.0, 600.0)):
        if not (math.isfinite(value) and lo < value <= hi):
            raise ValueError(f"{name} {value!r}: give a finite value in ({lo:g}, {hi:g}]")
    times, values, holds, t = [0.0, lead_in], [0.0, 0.0], [], lead_in
    for level in steers:
        t += ramp
        times.append(t)
        values.append(level)
        holds.append((t, t + hold))
        t += hold
        times.append(t)
        values.append(level)
    times, values = np.array(times), np.array(values)

    def steer(time):
        return float(np.interp(time, times, values))
    return Manoeuvre(f"ISO 4138 constant speed {3.6 * speed:g} km/h", steer,
                     target_speed=lambda time: speed, driver=Driver(speed_control=True),
                     marks={"holds": tuple(holds), "steers": tuple(steers),
                            "duration": float(t)},
                     breaks=tuple(times[1:-1]), linear=True)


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
        Highest steady lateral acceleration of a step held (g; nan when none was).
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


def _steps(holds, levels, targets, t, ay, u, r, delta, beyond, radius, spun) -> list[dict]:
    """The steady-state steps of either method up to the first one not held, each judged
    over the last 1.5 s of its hold: the speed within 2 % of its target, the lateral
    acceleration spread at most :data:`HELD_SPREAD_G`, the car not spun out by then, and
    (constant radius) the radius driven within 2 % of the circle's."""
    steps = []
    for (t0, t1), level, target in zip(holds, levels, targets):
        w = (t >= t1 - 1.5) & (t <= t1)
        if t[-1] < t1 - 1e-9 or not w.any():
            break
        driven = float(np.mean(u[w] / np.where(np.abs(r[w]) > 1e-9, np.abs(r[w]), np.inf)))
        held = (abs(np.mean(u[w]) - target) <= 0.02 * target
                and np.ptp(ay[w]) <= HELD_SPREAD_G and spun > t1
                and (radius is None or abs(driven - abs(radius)) <= 0.02 * abs(radius)))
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


def understeer(model, method: str = "constant-radius", radius: float = 100.0,
               speed: float = 80 / 3.6, fit_max_g: float = FIT_MAX_G, step_g: float = 0.05,
               max_g: float = 1.0, engine: str = "auto", tyre=None, mu: float = 1.0,
               dt: float = 0.01) -> UndersteerResult:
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
        Lateral-acceleration steps (g): of the speed (constant radius), or of the steer
        (constant speed: road-wheel steer levels ``(L / u^2 + K) a`` from the bicycle model's
        gradient ``K``, at most :data:`MAX_STEER_DEG`).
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
    if method not in ("constant-radius", "constant-speed"):
        raise ValueError(f"unknown method {method!r}; use constant-radius or constant-speed")
    if fit_max_g < 2 * step_g - 1e-9:
        raise ValueError(f"fit_max_g {fit_max_g:g} g holds fewer than two steps of "
                         f"{step_g:g} g; give at least {2 * step_g:g} g")
    from hydronet.timedomain.bicycle import understeer_gradient
    vehicle = _vehicle(model, tyre, mu)
    bicycle = understeer_gradient(vehicle)          # rad per m/s^2
    if method == "constant-radius":
        manoeuvre = constant_radius(radius, step_g, max_g, gravity=g)
        entry = manoeuvre.marks["speeds"][0]
        turn = math.copysign(1.0, radius)
        levels, targets = manoeuvre.marks["levels"], manoeuvre.marks["speeds"]
    else:
        levels = np.arange(step_g, max_g + step_g / 2, step_g)
        road_wheel = np.degrees((v.wheelbase / speed ** 2 + bicycle) * levels * g)
        keep = np.abs(road_wheel) <= MAX_STEER_DEG
        levels, road_wheel = levels[keep], road_wheel[keep]
        if len(levels) < 2:
            raise ValueError(f"speed {3.6 * speed:.0f} km/h: under two steer steps of "
                             f"{step_g:g} g fit below {MAX_STEER_DEG:g} degrees of road-wheel "
                             "steer; give a higher speed")
        manoeuvre = constant_speed(speed, road_wheel / v.steer_front)
        entry, turn = speed, 1.0
        targets = [speed] * len(levels)
    run = simulate(model, manoeuvre, speed=entry, duration=manoeuvre.marks["duration"], dt=dt,
                   engine=engine, tyre=tyre, mu=mu)
    t, out = run.time, run.outputs
    ay = turn * out["lateral_acc"] / g          # positive in the turn's direction
    u, r = run.channel("u"), run.channel("r")
    delta = out["steer"] * v.steer_front
    beyond = turn * np.degrees(delta - v.wheelbase * r / np.maximum(u, 1.0))
    spun = min((te for kind, te in run.events if kind == "spun out"), default=np.inf)
    steps = _steps(manoeuvre.marks["holds"], levels, targets, t, ay, u, r, delta, beyond,
                   radius if method == "constant-radius" else None, spun)
    held = [s for s in steps if s["held"]]
    fitted = [s for s in held if s["level_g"] <= fit_max_g + 1e-9]
    x = np.array([s["lateral_acceleration_g"] for s in fitted])
    yv = np.array([s["beyond_deg"] for s in fitted])
    limit = max((s["lateral_acceleration_g"] for s in held), default=float("nan"))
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
    return UndersteerResult(model.circuit.name, method.replace("-", " "), gradient, wheel,
                            (lo, hi), residual, len(x), limit,
                            float(math.degrees(bicycle * g)), steps,
                            run.status, run.outcome)
