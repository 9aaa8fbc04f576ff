"""Driver and road inputs of the 14-DOF runs: manoeuvres (steer, drive and brake torque
against time), road profiles, four-post rig inputs and their CSV files.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from hydronet.ride.roads import Road

ZERO4 = np.zeros(4)


def _none(*args) -> np.ndarray:
    """No input: zero torques or road heights (recognised and not re-evaluated)."""
    return ZERO4


def _no_steer(t: float) -> float:
    """No steering (recognised and not re-evaluated)."""
    return 0.0


@dataclass
class Manoeuvre:
    """Driver inputs vs time (s): front-wheel steer angle (rad), drive torque at each wheel
    (N m, forward positive) and brake torque at each wheel (N m, >= 0, opposing the wheel's
    spin whichever way it turns)."""

    name: str
    steer: Callable[[float], float] = _no_steer
    torque: Callable[[float], np.ndarray] = _none
    brake: Callable[[float], np.ndarray] = _none
    for_vehicle: Callable | None = None
    """For a manoeuvre scaled to the vehicle (the NHTSA fishhook): vehicle -> the manoeuvre
    for it; :func:`~hydronet.timedomain.simulate.simulate` applies it."""
    marks: dict = field(default_factory=dict)
    """Times (s) a standard's metrics refer to: ``begin_steer``, ``end_steer`` of the sine
    with dwell."""
    breaks: tuple = ()
    """Times (s) where an input kinks or jumps (tabulated exactly for the compiled
    integrator)."""
    linear: bool = False
    """True when every input is linear between :attr:`breaks` (then the break points alone
    tabulate it exactly)."""
    driver: object = None
    """A closed-loop :class:`~hydronet.timedomain.driver.Driver` (path following, speed
    control), or None: the inputs are applied open loop."""
    target_speed: Callable[[float], float] | None = None
    """The speed (m/s) the driver's speed controller holds, against time (s)."""


def straight() -> Manoeuvre:
    """Straight running: no steer, drive or brake input.

    Returns
    -------
    Manoeuvre
    """
    return Manoeuvre("straight", linear=True)


def _ramp(t: float, start: float, duration: float) -> float:
    return float(np.clip((t - start) / duration, 0.0, 1.0)) if duration > 0 else float(t >= start)


NHTSA_SPEED = 50 * 0.44704
"""Speed of NHTSA's slowly increasing steer test that scales the fishhook: 50 mph (m/s)."""
NHTSA_LATERAL_G = 0.3
"""Lateral acceleration whose handwheel angle ``A`` scales the fishhook (g)."""
NHTSA_FACTOR = 6.5
"""Fishhook 1a amplitude in units of ``A``."""


def nhtsa_angle(vehicle) -> float:
    """Road-wheel angle (rad) of 0.3 g steady cornering at 50 mph: NHTSA's ``A``.

    From the linear bicycle model of the vehicle with its tyre's cornering stiffness at the
    static axle loads (whole-vehicle mass and its CG): ``delta = (L / u^2 + K) a_y`` with the
    understeer gradient ``K = m (b C_r - a C_f) / (L C_f C_r)``. (NHTSA measures ``A`` on the
    car in a slowly increasing steer; at 0.3 g the tyres are linear, and the 14-DOF settles
    within 2 % of this model: ``tests/test_tyres.py``.)

    Parameters
    ----------
    vehicle : FourteenDOF
        The vehicle with its tyre.

    Returns
    -------
    float
        Road-wheel angle (rad), divided by the front steer gain.
    """
    from hydronet.timedomain.bicycle import bicycle
    v = vehicle.vehicle
    g, wheelbase = v.gravity, v.wheelbase
    understeer = bicycle(vehicle).understeer_gradient
    delta = (wheelbase / NHTSA_SPEED**2 + understeer) * NHTSA_LATERAL_G * g
    from hydronet.errors import HydronetError
    if v.steer_front == 0:
        raise HydronetError(f"vehicle {v.name}: steer_front is 0, so no steering manoeuvre can "
                            "turn it; give the front wheels a steer gain")
    angle = float(delta / v.steer_front)
    if not (np.isfinite(angle) and 0 < abs(angle) < 0.5):
        raise HydronetError(f"vehicle {v.name}: its tyre gives no usable cornering stiffness at "
                            f"the static loads (0.3 g needs {angle!r} rad of steer); check the "
                            "tyre's coefficients")
    return angle


def _for_vehicle(name: str, scaled: Callable) -> Manoeuvre:
    """A manoeuvre made for its vehicle when the run starts (``scaled(vehicle)``); its steer
    cannot be read before that."""
    def unscaled(t):
        raise ValueError(f"the {name} is made for its vehicle: pass it to simulate, or call "
                         ".for_vehicle(FourteenDOF(model)) first")
    return Manoeuvre(name, unscaled, for_vehicle=scaled)


def fishhook(amplitude_deg: float | None = None, ratio: float = 18.0,
             rate_deg_s: float = 720.0, dwell: float = 0.25, start: float = 1.0,
             hold: float = 3.0) -> Manoeuvre:
    """NHTSA fishhook 1a with fixed timing (thesis figures 4.7, 5.5): handwheel to
    ``+amplitude`` at ``rate``, ``dwell`` s, to ``-amplitude`` at ``rate``, ``hold`` s, back to
    zero. Road-wheel angle = handwheel / ``ratio``.

    Without an amplitude the manoeuvre is scaled to the vehicle as NHTSA scales it: 6.5 times
    the handwheel angle ``A`` of 0.3 g steady cornering at 50 mph (:func:`nhtsa_angle`).

    Parameters
    ----------
    amplitude_deg : float, optional
        Handwheel amplitude (degrees, not rad); default NHTSA's 6.5 ``A`` of the vehicle.
    ratio : float
        Steering ratio, handwheel angle over road-wheel angle (dimensionless).
    rate_deg_s : float
        Handwheel rate (degrees/s).
    dwell : float
        Time held at ``+amplitude`` (s).
    start : float
        Time the handwheel starts to turn (s).
    hold : float
        Time held at ``-amplitude`` before returning to zero (s).

    Returns
    -------
    Manoeuvre
        The steer input (rad of road-wheel angle) against time (s).
    """
    if amplitude_deg is None:
        def scaled(vehicle):
            amp = NHTSA_FACTOR * np.degrees(nhtsa_angle(vehicle)) * ratio
            out = fishhook(amp, ratio, rate_deg_s, dwell, start, hold)
            out.name = f"fishhook 1a, {amp:.3g} deg (NHTSA: 6.5 A)"
            return out
        return _for_vehicle("fishhook 1a (NHTSA: 6.5 A)", scaled)
    a = np.radians(amplitude_deg) / ratio
    rise = amplitude_deg / rate_deg_s
    t1 = start + rise
    t2 = t1 + dwell
    t3 = t2 + 2 * rise
    t4 = t3 + hold

    def steer(t):
        if t < start:
            return 0.0
        if t < t1:
            return a * (t - start) / rise
        if t < t2:
            return a
        if t < t3:
            return a - 2 * a * (t - t2) / (2 * rise)
        if t < t4:
            return -a
        return -a + a * min(1.0, (t - t4) / rise)
    return Manoeuvre(f"fishhook {amplitude_deg:g} deg", steer,
                     breaks=(start, t1, t2, t3, t4, t4 + rise), linear=True)


def braking(front: float = 1600.0, rear: float = 700.0, start: float = 1.0,
            ramp: float = 0.3) -> Manoeuvre:
    """Ramp-step brake torque (N m per wheel) from ``start`` (thesis figure 5.7).

    Parameters
    ----------
    front, rear : float
        Final brake torque at each front and each rear wheel (N m, >= 0).
    start : float
        Time the braking starts (s).
    ramp : float
        Time the torque takes to rise to its final value (s; 0 for a step).

    Returns
    -------
    Manoeuvre
    """
    return Manoeuvre("braking", brake=lambda t: _ramp(t, start, ramp) * np.array(
        [front, front, rear, rear]), breaks=(start, start + ramp), linear=True)


def step_steer(angle_deg: float = 3.0, start: float = 1.0, ramp: float = 0.2) -> Manoeuvre:
    """Road-wheel step steer of ``angle_deg`` degrees.

    Parameters
    ----------
    angle_deg : float
        Final road-wheel steer angle (degrees, not rad; positive steers left).
    start : float
        Time the steer starts (s).
    ramp : float
        Time to reach the final angle (s; 0 for a step).

    Returns
    -------
    Manoeuvre
        The steer input (rad) against time (s).
    """
    return Manoeuvre(f"step steer {angle_deg:g} deg",
                     lambda t: np.radians(angle_deg) * _ramp(t, start, ramp),
                     breaks=(start, start + ramp), linear=True)


def sine_with_dwell(amplitude_deg: float | None = None, ratio: float = 18.0,
                    frequency: float = 0.7, dwell: float = 0.5, start: float = 1.0) -> Manoeuvre:
    """The sine with dwell of FMVSS 126 / UN ECE R13-H: a 0.7 Hz handwheel sine, held for
    0.5 s at its second peak, then completed.

    ``delta = A sin(2 pi f t)`` from ``start`` to three quarters of the cycle (the second,
    opposite peak), ``dwell`` s there, then the last quarter back to zero (the completion of
    steer, COS). Without an amplitude it is the standard's largest: 6.5 times the handwheel
    angle ``A`` of 0.3 g at 50 mph (:func:`nhtsa_angle`) and 270 degrees (300 when 6.5 A
    exceeds 300), as FMVSS 126 S7.6 ends its series. The run's
    metrics then include the standard's yaw-rate ratios at 1.0 s and 1.75 s after COS and the
    lateral displacement 1.07 s after the start of steer.

    Parameters
    ----------
    amplitude_deg : float, optional
        Handwheel amplitude (degrees).
    ratio : float
        Steering ratio (dimensionless).
    frequency : float
        Sine frequency (Hz).
    dwell : float
        Hold at the second peak (s).
    start : float
        Time the steer begins (s).

    Returns
    -------
    Manoeuvre
        Road-wheel steer (rad) against time (s), with ``marks`` ``begin_steer`` and
        ``end_steer`` (s).
    """
    if amplitude_deg is None:
        def scaled(vehicle):
            six = NHTSA_FACTOR * np.degrees(nhtsa_angle(vehicle)) * ratio
            amp = 300.0 if six > 300.0 else max(six, 270.0)
            out = sine_with_dwell(amp, ratio, frequency, dwell, start)
            out.name = (f"sine with dwell, {amp:.3g} deg (FMVSS 126's last run: the greater of "
                        f"6.5 A = {six:.3g} deg and 270, 300 above 300)")
            return out

        return _for_vehicle("sine with dwell (FMVSS 126)", scaled)
    a = np.radians(amplitude_deg) / ratio
    quarter = 1 / (4 * frequency)
    t_peak = start + 3 * quarter
    t_end = t_peak + dwell + quarter

    def steer(t):
        if t < start or t >= t_end:
            return 0.0
        if t < t_peak:
            return a * np.sin(2 * np.pi * frequency * (t - start))
        if t < t_peak + dwell:
            return -a
        return a * np.sin(2 * np.pi * frequency * (t - dwell - start))
    return Manoeuvre(f"sine with dwell {amplitude_deg:g} deg", steer,
                     marks={"begin_steer": start, "end_steer": t_end,
                            "reverse": start + 2 * quarter, "hold": t_peak + dwell / 2,
                            "ratio": ratio},
                     breaks=(start, t_peak, t_peak + dwell, t_end))


def constant_radius(radius: float = 40.0) -> Manoeuvre:
    """Steady driving on a circle at the entry speed: the closed-loop driver follows the
    circle (:class:`~hydronet.timedomain.driver.Driver`) and holds the run's entry speed with
    a drive torque. Its metrics are the steady state's lateral acceleration, steer and the
    radius and speed held; the understeer gradient needs ISO 4138's speed steps
    (:func:`hydronet.timedomain.iso4138.understeer`, ``hydronet understeer``).

    Parameters
    ----------
    radius : float
        Circle radius (m; positive a left turn).

    Returns
    -------
    Manoeuvre
    """
    from hydronet.timedomain.driver import Driver
    return Manoeuvre(f"constant radius {radius:g} m", driver=Driver(radius=radius,
                                                                     speed_control=True),
                     marks={"radius": radius, "steady": 0.0}, linear=True)


@dataclass
class RoadInput:
    """Road height under FL, FR, RL, RR (m) as a function of time, speed and wheelbase."""

    name: str
    heights: Callable[[float, float, float], np.ndarray] = _none
    travelled: bool = False
    """True for a profile the car drives over (it needs a speed); rig inputs, given against
    time, also run at standstill."""
    road: object = None
    """The :class:`~hydronet.ride.roads.Road` of a profile (evaluated at many times at once,
    its samples the break points of the heights)."""
    breaks: tuple = ()
    """Times (s) where a rig input kinks or jumps."""


RATE_STEP = 2e-6
"""Width (s) of the difference that gives a road's height rate."""


def road_rate(heights, t: float, speed: float, wheelbase: float, duration: float) -> np.ndarray:
    """The road heights' rate (m/s) under each wheel at ``t``: their forward difference over
    :data:`RATE_STEP` (backward at the run's end; zero across a jump, :data:`JUMP`). At a
    profile's sample, where the slope changes, that is the slope of the span that begins
    there, as the compiled integrator's table gives it; between samples it is exact.

    Parameters
    ----------
    heights : callable
        ``heights(t, speed, wheelbase)`` (m).
    t, speed, wheelbase, duration : float
        Time (s), speed (m/s), wheelbase (m) and the run's length (s).

    Returns
    -------
    numpy.ndarray, shape (4,)
    """
    lo, hi = (t, t + RATE_STEP) if t + RATE_STEP <= duration else (t - RATE_STEP, t)
    lo = max(lo, 0.0)
    if hi <= lo:
        return np.zeros(4)
    step = (np.asarray(heights(hi, speed, wheelbase), float)
            - np.asarray(heights(lo, speed, wheelbase), float))
    # a jump (a profile's end off zero) has no rate, as in the compiled integrator's table
    return np.where(np.abs(step) > JUMP, 0.0, step / (hi - lo))


JUMP = 1e-4
"""A height change (m) over :data:`RATE_STEP` that is a jump, not a slope (50 m/s): its rate
is taken as zero, as the compiled integrator takes a span shorter than 0.1 us."""


def flat() -> RoadInput:
    """A flat road: zero height under every wheel.

    Returns
    -------
    RoadInput
    """
    return RoadInput("flat")


def profile(road: Road) -> RoadInput:
    """A :class:`~hydronet.ride.roads.Road`, rear wheels delayed by wheelbase / speed.

    Parameters
    ----------
    road : Road
        Left and right track heights (m) against distance (m).

    Returns
    -------
    RoadInput
        Heights under FL, FR, RL, RR (m) at time (s) for the run's speed (m/s) and
        wheelbase (m).
    """
    return RoadInput(road.name, lambda t, v, l: road.wheel_inputs(np.array([t]), v, l)[0],
                     travelled=True, road=road)


def warp_sine(frequency: float = 0.2, amplitude: float = 0.05, start: float = 0.0) -> RoadInput:
    """Axle articulation (thesis figure 5.13, eqs 7.1-7.2): FL and RR up while FR and RL down.

    Parameters
    ----------
    frequency : float
        Frequency of the sine (Hz).
    amplitude : float
        Height amplitude at each wheel (m).
    start : float
        Time the sine starts from zero (s); the road is flat before.

    Returns
    -------
    RoadInput
    """
    pattern = np.array([1.0, -1.0, -1.0, 1.0])
    return RoadInput(f"warp sine {frequency:g} Hz {amplitude:g} m", lambda t, v, l: (
        amplitude * np.sin(2 * np.pi * frequency * max(t - start, 0.0)) * pattern),
        breaks=(start,))


def four_post(equation: str) -> RoadInput:
    """The four-post rig inputs of thesis eqs 7.1-7.4 as warp (axle articulation) patterns:
    7.1 0.05 sin(2 pi 0.2 t), 7.2 0.05 cos(2 pi 0.2 t), 7.3 and 7.4 the same at 2.5 Hz for
    0.2 s (impulses), FL and RR in phase, FR and RL opposite.

    Parameters
    ----------
    equation : {"7.1", "7.2", "7.3", "7.4"}
        The thesis equation.

    Returns
    -------
    RoadInput
        Heights (m, amplitude 0.05 m) against time (s).

    Raises
    ------
    ValueError
        For another equation.
    """
    pattern = np.array([1.0, -1.0, -1.0, 1.0])
    table = {"7.1": (0.2, np.sin, None), "7.2": (0.2, np.cos, None),
             "7.3": (2.5, np.sin, 0.2), "7.4": (2.5, np.cos, 0.2)}
    if equation not in table:
        raise ValueError(f"four-post input must be one of {', '.join(table)}")
    f, fn, stop = table[equation]

    def heights(t, v, l):
        if stop is not None and t >= stop:
            return ZERO4
        return 0.05 * fn(2 * np.pi * f * t) * pattern
    return RoadInput(f"four-post eq {equation}", heights,
                     breaks=(stop,) if stop is not None else ())


def manoeuvre_csv(path) -> Manoeuvre:
    """Driver inputs from a CSV with columns ``time`` (s), ``steer`` (rad, road wheel) and
    optionally ``torque_FL`` .. ``torque_RR`` (N m), linearly interpolated; a negative torque
    is a brake torque (it opposes the wheel's spin).

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    Manoeuvre
        Steer (rad), drive torques and brake torques (N m) against time (s).

    Raises
    ------
    ValueError
        For an empty file or a header without ``time``.
    """
    t, cols = _csv_columns(path, "time", ("steer", "torque_FL", "torque_FR", "torque_RL",
                                         "torque_RR"), ("time",))
    steer = cols["steer"]
    torque = np.stack([cols[f"torque_{c}"] for c in ("FL", "FR", "RL", "RR")], axis=1)

    def at(x):
        return np.array([np.interp(x, t, torque[:, i]) for i in range(4)])
    return Manoeuvre(f"csv {path}", lambda x: float(np.interp(x, t, steer)),
                     lambda x: np.maximum(at(x), 0.0), lambda x: np.maximum(-at(x), 0.0),
                     breaks=tuple(float(v) for v in t))


def road_csv(path) -> RoadInput:
    """A road profile from a CSV with columns ``distance`` (m), ``left`` and ``right`` (m).

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    RoadInput
        As :func:`profile` of the road read.

    Raises
    ------
    ValueError
        For an empty file or a header without ``distance``, ``left`` and ``right``.
    """
    x, cols = _csv_columns(path, "distance", ("left", "right"),
                           ("distance", "left", "right"))
    road = Road(x, cols["left"], cols["right"], f"csv {path}")
    return profile(road)


def _csv_columns(path, key: str, columns: tuple[str, ...], required: tuple[str, ...]):
    """``(key column, {column: values})`` of a numeric CSV file, every value finite, the key
    strictly increasing; a missing optional column is zeros.

    Raises
    ------
    ValueError
        Naming the file, row and column of what is wrong.
    """
    import csv
    import io

    from hydronet.errors import CircuitFileError
    from hydronet.files import read_text
    try:
        text = read_text(path, limit=64 * 1024 * 1024)
    except CircuitFileError as exc:
        raise ValueError(exc.problems[0].message) from None
    rows = list(csv.DictReader(io.StringIO(text)))
    if not rows or not set(required) <= set(rows[0]):
        raise ValueError(f"needs a header line with {', '.join(required)}"
                         + (f" (optional: {', '.join(c for c in columns if c not in required)})"
                            if set(columns) - set(required) else ""))
    extra = [c for c in rows[0] if c not in (key,) + tuple(columns)]
    if extra:
        from hydronet.textutil import closest
        hint = closest(extra[0], (key,) + tuple(columns))
        raise ValueError(f"unknown column {extra[0]!r}" + (f"; did you mean {hint!r}?" if hint
                                                           else "") +
                         f" (columns: {', '.join((key,) + tuple(columns))})")
    if len(rows) > 1_000_000:
        raise ValueError(f"{len(rows):,} rows; at most 1,000,000")
    out = {}
    for name in (key,) + tuple(columns):
        values = []
        for i, row in enumerate(rows, start=2):
            if None in row or (name in row and row[name] is None):
                raise ValueError(f"line {i} has {'more' if None in row else 'fewer'} fields "
                                 "than the header")
            if name in row and not row[name].strip():
                raise ValueError(f"line {i}, column {name}: empty")
            cell = (row.get(name) or "").strip()
            try:
                value = float(cell) if cell else 0.0
            except ValueError:
                raise ValueError(f"line {i}, column {name}: {cell!r} is not a number") from None
            if not np.isfinite(value):
                raise ValueError(f"line {i}, column {name}: {cell!r} is not finite")
            values.append(value)
        out[name] = np.array(values)
    k = out.pop(key)
    if len(k) < 2 or np.any(np.diff(k) <= 0):
        raise ValueError(f"column {key} must increase from row to row (at least two rows)")
    return k, out
