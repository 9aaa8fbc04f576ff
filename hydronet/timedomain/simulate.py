"""Time-domain simulation of the 14-DOF vehicle and its metrics (the inputs: inputs.py).

``simulate`` integrates :class:`~hydronet.timedomain.vehicle14.FourteenDOF` (or its generated kernel,
:mod:`hydronet.timedomain.kernel`): with the numba kernel by the compiled integrator of
:mod:`hydronet.timedomain.integrator` in one call, otherwise with LSODA in segments. A
numerical failure (an accumulator emptied, a pressure below vapour, the solver giving up)
ends the run with a message naming the component and the time and keeps the results computed
before it (its ``status``). What happens to the car is the run's ``outcome`` (:data:`OUTCOMES`):
a wheel lifting off or the car spinning out is recorded and the run goes on; coming to rest
or rolling over ends it. The gas follows the polytropic
law in every accumulator (the linear models' ``thesis`` linearisation does not apply).

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from hydronet.statics.model import SuspensionModel
from hydronet.tables import Tidy
from hydronet.timedomain.inputs import (  # noqa: F401 - the inputs, importable from here too
    ZERO4,
    Manoeuvre,
    RoadInput,
    _no_steer,
    _none,
    braking,
    constant_radius,
    sine_with_dwell,
    fishhook,
    flat,
    four_post,
    manoeuvre_csv,
    profile,
    road_csv,
    road_rate,
    step_steer,
    straight,
    warp_sine,
)
from hydronet.timedomain.kernel import OUTPUTS
from hydronet.timedomain.events import (  # noqa: F401 - the outcomes, importable from here
    OUTCOMES,
    _events,
    _first_unphysical,
    _likely_cause,
    outcome_text,
    rollover_angle,
    spin_sideslip,
)
from hydronet.timedomain.network import VAPOUR
from hydronet.timedomain.metrics import (  # noqa: F401 - the metrics, importable here too
    SINE_DWELL_LIMITS,
    beginning_of_steer,
    lateral_displacement,
    run_metrics,
)
from hydronet.timedomain.vehicle14 import (N_INPUTS, ROAD, ROAD_RATE, TARGET_SPEED,
                                           FourteenDOF)


@dataclass(repr=False)
class SimulationResult(Tidy):
    """Time histories and metrics of one run; ``status`` says how it ended."""

    name: str
    time: np.ndarray
    states: np.ndarray
    outputs: dict[str, np.ndarray]
    status: str
    speed: float
    model: FourteenDOF = field(repr=False, default=None)
    colour: str | None = None
    work: dict = field(default_factory=dict)
    """Integrator effort: ``steps``; ``rhs_calls`` by LSODA (with the reference engine these
    include its own Jacobian differences); ``jacobian_calls`` and ``jacobian_columns`` (the
    stiff columns each Jacobian differences, see :mod:`hydronet.timedomain.kernel`); the
    ``engine``."""
    outcome: str = "completed"
    """What happened to the car, in time order (:data:`OUTCOMES`): ``completed`` when nothing
    did, else for example ``wheel lift-off at t = 3.12 s; spun out at t = 4.05 s``. An
    outcome, not a fault: ``status`` stays ``ok``."""
    manoeuvre: str = ""
    """The manoeuvre's name (with its amplitude) and the road's."""
    marks: dict = field(default_factory=dict)
    """The manoeuvre's marked times (s), for the sine with dwell's metrics."""
    events: list = field(default_factory=list)
    """The outcomes as ``(kind, time)``: ``lift-off``, ``spun out``, ``rest``, ``rollover``."""

    def channel(self, name: str) -> np.ndarray:
        """The time history of a body state or an output.

        Parameters
        ----------
        name : str
            A body state of :data:`~hydronet.timedomain.vehicle14.BODY` (such as ``phi``,
            rad) or a key of :attr:`outputs` (such as ``lateral_acc``, m/s^2).

        Returns
        -------
        numpy.ndarray
            Its value at every output time, in its SI unit.
        """
        from hydronet.timedomain.vehicle14 import BODY
        if name in BODY:
            return self.states[:, BODY.index(name)]
        return self.outputs[name]

    @property
    def metrics(self) -> dict:
        """The run's metrics (:func:`run_metrics`)."""
        return run_metrics(self)

    def to_dict(self) -> dict:
        """JSON-ready name, status, outcome and metrics."""
        return {"name": self.name, "status": self.status, "outcome": self.outcome,
                "metrics": self.metrics}

    def __repr__(self) -> str:
        return (f"SimulationResult({self.name!r}, status {self.status!r}, outcome "
                f"{self.outcome!r}, {self.time[-1]:.3g} s at {3.6 * self.speed:.4g} km/h, "
                f"max roll {self.metrics['max_roll_deg']:.3g} deg)")

    def rows(self) -> list[dict]:
        """Tidy time-history rows for CSV: time, body states, per-corner loads and travel."""
        return list(self._rows())

    def _rows(self):
        from hydronet.circuit.components import CORNERS
        from hydronet.timedomain.vehicle14 import BODY
        for k, t in enumerate(self.time):
            row = {"configuration": self.name, "time_s": t}
            row.update({b: self.states[k, i] for i, b in enumerate(BODY)})
            for i, c in enumerate(CORNERS):
                row[f"tyre_load_{c}_N"] = self.outputs["tyre_load"][k, i]
                row[f"deflection_{c}_m"] = self.outputs["deflection"][k, i]
                row[f"strut_force_{c}_N"] = self.outputs["strut_force"][k, i]
            row["lateral_acc_m_s2"] = self.outputs["lateral_acc"][k]
            row["steer_rad"] = self.outputs["steer"][k]
            yield row


ENGINES = ("auto", "numba", "generated", "python", "reference")


def simulate(model: SuspensionModel, manoeuvre: Manoeuvre | None = None,
             road: RoadInput | None = None, speed: float = 60 / 3.6, duration: float = 10.0,
             dt: float = 0.005, rtol: float = 1e-6, mu: float = 1.0,
             progress: Callable[[float], None] | None = None,
             engine: str = "auto", tyre=None) -> SimulationResult:
    """Simulate the 14-DOF vehicle with ``model``'s suspension.

    Parameters
    ----------
    model : SuspensionModel
        One design; its vehicle needs the handling fields (``suv-14dof``).
    manoeuvre : Manoeuvre, optional
        Driver inputs (default :func:`straight`).
    road : RoadInput, optional
        Road heights (default :func:`flat`).
    speed : float
        Entry speed (m/s).
    duration, dt : float
        Simulated time and output interval (s).
    rtol : float
        Relative tolerance of the integrator; the absolute tolerance is ``rtol`` times each
        state's scale (:data:`~hydronet.timedomain.vehicle14.SCALE`: 1e-8 m, rad, m/s and
        rad/s, 1 Pa and 1e-9 m^3/s at the default 1e-6).
    mu : float
        Road friction coefficient (dimensionless).
    progress : callable, optional
        Called with the simulated time (s) after each segment.
    engine : {"auto", "numba", "generated", "python", "reference"}
        The right-hand side and integrator. ``numba`` (the ``fast`` extra): the data kernel,
        one compiled routine for every topology (:mod:`hydronet.timedomain.datakernel`;
        built once per installation, at its first use or by ``hydronet compile``), with the
        compiled integrator (:mod:`hydronet.timedomain.integrator`); ``generated``: the
        topology's own straight-line source compiled by numba with the same integrator
        (faster per run, but compiled once per topology); ``python``: that source as plain
        Python under LSODA; ``reference``: the readable numpy :meth:`FourteenDOF.evaluate
        <hydronet.timedomain.vehicle14.FourteenDOF.evaluate>` under LSODA; ``auto``: numba
        when it is built, else python (no run waits for a compilation). All integrate the
        same equations to the same tolerance.
    tyre : MagicFormula or TirTyre, optional
        Overrides the tyre the vehicle names (:func:`~hydronet.timedomain.tyres.tyre_model`
        reads a name or a ``.tir`` file).

    Returns
    -------
    SimulationResult
        Time histories up to the end or to the first failure; ``status`` is ``ok`` or says
        what stopped the run (a net emptied or cavitating, the vehicle at rest, the
        integrator failing) and when.

    Raises
    ------
    ValueError
        For an unknown engine, or a speed, duration, step, tolerance or friction that is not
        finite and positive (``dt`` at most ``duration``, ``mu`` at most 2).
    """
    run = prepare(model, manoeuvre, road, speed, duration, dt, rtol, mu, tyre, engine)
    vehicle, inputs = run.vehicle, run.inputs
    if engine != "reference":
        from hydronet.timedomain.compiled import resolve_engine
        engine = resolve_engine(engine)
    kernel = None
    if engine == "reference":
        def rhs(y, t):
            return vehicle.evaluate(t, y, inputs(t), run.driver)[0]
        jac = None
    else:
        kernel = _kernel(vehicle, engine)
        kernel.set_driver(run.driver)
        rhs, jac = kernel.integrand(inputs)
    if kernel is not None and kernel.integrate is not None:
        from hydronet.timedomain.integrator import input_table
        tu, table, kinks = input_table(inputs, run.manoeuvre, run.road, speed, run.wheelbase,
                                       duration)
        time, states, code, effort = _compiled_run(kernel, run, tu, table, kinks)
        result = finish_compiled(run, kernel, time, states, code, effort, tu, table)
        if progress is not None:
            progress(float(result.time[-1]) if len(result.time) else 0.0)
        return result
    time, states, status, stop, work = _lsoda(vehicle, kernel, rhs, jac, run.times, duration,
                                              dt, rtol, run.atol, speed, run.rest, progress)
    return finish(run, kernel, time, states, status, stop, work, None)


def _vehicle(model: SuspensionModel, tyre, mu: float) -> FourteenDOF:
    """The 14-DOF vehicle of a design, built once per model, tyre and friction (its network
    and working point take milliseconds; runs do not change it)."""
    cache = model.__dict__.setdefault("_fourteen_dof", {})
    key = (id(tyre), float(mu))
    if key not in cache or cache[key][0] is not tyre:
        cache[key] = (tyre, FourteenDOF(model, tyre=tyre, mu=mu))
    return cache[key][1]


def _kernel(vehicle: FourteenDOF, engine: str):
    """The generated kernel of a vehicle, built once per engine."""
    from hydronet.timedomain.kernel import Kernel
    cache = vehicle.__dict__.setdefault("_kernels", {})
    if engine == "numba" and engine not in cache:
        from hydronet.timedomain.build import ensure_built
        ensure_built(vehicle)   # the first numba run on this machine compiles it, with progress
    if engine not in cache:
        cache[engine] = Kernel(vehicle, engine)
    return cache[engine]


@dataclass
class Prepared:
    """A run made ready: the vehicle with its design, the manoeuvre scaled to it, the road,
    the input function and the run's times and tolerances (SI units)."""

    model: SuspensionModel
    vehicle: FourteenDOF
    manoeuvre: Manoeuvre
    road: RoadInput
    inputs: Callable
    speed: float
    wheelbase: float
    times: np.ndarray
    atol: np.ndarray
    rtol: float
    rest: float
    driver: np.ndarray | None = None
    """The driver's kernel parameters (:func:`hydronet.timedomain.driver.parameters`), or
    None for open-loop inputs."""


def prepare(model, manoeuvre, road, speed, duration, dt, rtol, mu, tyre, engine) -> Prepared:
    """Check a run's settings and build its vehicle, manoeuvre and inputs.

    Parameters
    ----------
    model, manoeuvre, road, speed, duration, dt, rtol, mu, tyre, engine
        As for :func:`simulate` (speed m/s, times s).

    Returns
    -------
    Prepared

    Raises
    ------
    ValueError
        For settings :func:`simulate` refuses.
    """
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; use one of {', '.join(ENGINES)}")
    for name, value, hi in (("duration", duration, 3600.0),
                            ("dt", dt, duration), ("rtol", rtol, 0.1), ("mu", mu, 2.0)):
        if not (np.isfinite(value) and 0 < value <= hi):
            raise ValueError(f"{name} {value!r}: give a finite value in (0, {hi:g}]")
    if not (np.isfinite(speed) and 0 <= speed <= 120.0):
        raise ValueError(f"speed {speed!r}: give a finite value in [0, 120] m/s")
    manoeuvre = manoeuvre or straight()
    road = road or flat()
    if speed == 0 and road.travelled:
        raise ValueError(f"speed 0: the road {road.name!r} is a profile driven over; a "
                         "standstill rig run takes a rig input (warp sine, four-post)")
    if speed < MIN_STEER_SPEED and (manoeuvre.steer is not _no_steer
                                    or manoeuvre.for_vehicle is not None
                                    or manoeuvre.driver is not None):
        raise ValueError(f"speed {speed:g} m/s: a steering manoeuvre needs the car moving (the "
                         f"tyre slips are regularised below 0.5 m/s); give at least "
                         f"{MIN_STEER_SPEED:g} m/s")
    vehicle = _vehicle(model, tyre, mu)
    if manoeuvre.driver is not None and manoeuvre.driver.radius is not None \
            and model.circuit.vehicle.steer_front == 0:
        from hydronet.errors import HydronetError
        raise HydronetError(f"vehicle {model.circuit.vehicle.name}: steer_front is 0, so the "
                            "driver cannot steer it round the circle; give the front wheels a "
                            "steer gain")
    if manoeuvre.for_vehicle is not None:  # scaled to the vehicle (the NHTSA fishhook)
        manoeuvre = manoeuvre.for_vehicle(vehicle)
    wheelbase = model.circuit.vehicle.wheelbase

    buffer = np.zeros(N_INPUTS)
    steer, torque, brake, heights = (None if f in (_none, _no_steer) else f for f in (
        manoeuvre.steer, manoeuvre.torque, manoeuvre.brake, road.heights))
    target = manoeuvre.target_speed
    if target is None and manoeuvre.driver is not None and manoeuvre.driver.speed_control:
        target = lambda t: speed  # noqa: E731 - hold the entry speed

    def inputs(t):  # steer, drive and brake torques, road heights and rates, target speed
        if steer is not None:
            buffer[0] = steer(t)
        if torque is not None:
            buffer[1:5] = torque(t)
        if brake is not None:
            buffer[5:9] = brake(t)
        if heights is not None:
            buffer[ROAD] = heights(t, speed, wheelbase)
            buffer[ROAD_RATE] = road_rate(heights, t, speed, wheelbase, duration)
        if target is not None:
            buffer[TARGET_SPEED] = target(t)
        return buffer

    times = np.arange(0.0, duration + dt / 2, dt)
    times = times[times <= duration * (1 + 1e-12) + 1e-12]   # no sample beyond the run
    atol = rtol * vehicle.state_scale()
    from hydronet.timedomain.driver import parameters
    return Prepared(model, vehicle, manoeuvre, road, inputs, speed, wheelbase, times, atol,
                    rtol, min(0.5, 0.5 * speed),
                    None if manoeuvre.driver is None else parameters(manoeuvre.driver, vehicle))


def finish(run: Prepared, kernel, time, states, status, stop, work, u_samples, flat=None):
    """The SimulationResult of integrated samples: outputs, the faults the samples show
    (cavitation, a non-finite state), the outcomes, the metrics.

    Parameters
    ----------
    run : Prepared
    kernel : Kernel or None
        The generated kernel (None for the reference engine).
    time, states : ndarray
        The samples reached (s; SI units).
    status : str
        ``ok`` or the fault that stopped the run.
    stop : (str, float) or None
        The outcome that ended the run and its time (s).
    work : dict
        The integrator's effort.
    u_samples : ndarray or None
        The inputs at the samples, when known.
    flat : ndarray, optional
        The kernel's outputs at the samples, when computed already (samples x outputs).

    Returns
    -------
    SimulationResult
    """
    vehicle, inputs, model, manoeuvre, road, speed = (run.vehicle, run.inputs, run.model,
                                                     run.manoeuvre, run.road, run.speed)
    outputs = _outputs(vehicle, kernel, inputs, time, states, u_samples, flat, run.driver)
    cavitating = outputs["pressures"] < VAPOUR  # every net, those without compliance too
    if len(time) > 1 and cavitating[1:].any():
        k = 1 + int(np.flatnonzero(cavitating[1:].any(axis=1))[0])
        i = int(np.flatnonzero(cavitating[k])[0])
        status = (f"stopped: net {vehicle.network.names[i]} cavitates at t = {time[k]:.4g} s "
                  f"({outputs['pressures'][k, i]:.4g} Pa absolute, below vapour pressure)")
        time, states = time[:k], states[:k]
        outputs = {name: v[:k] for name, v in outputs.items()}
    bad = ~np.all(np.isfinite(states), axis=1) if len(states) else np.zeros(0, bool)
    if bad.any():  # an overflow no event caught: a fault, the finite part kept
        k = int(np.argmax(bad))
        status = (f"stopped: the state is not finite at t = {time[k]:.4g} s (a value out of "
                  "range for this model: check the tyre and the parameters)")
        time, states = time[:k], states[:k]
        outputs = {name: v[:k] for name, v in outputs.items()}
    events = _events(vehicle, time, states, outputs, stop)
    return SimulationResult(model.circuit.name, time, states, outputs, status, speed, vehicle,
                            model.circuit.colour, work,
                            outcome_text(events) if status == "ok" or events else
                            "none (the run stopped on a fault)",
                            f"{manoeuvre.name}; {road.name}", dict(manoeuvre.marks), events)


def _lsoda(vehicle, kernel, rhs, jac, times, duration, dt, rtol, atol, speed, rest, progress):
    """The run by LSODA in segments of up to 2 s (the python and reference engines):
    ``(time, states, status, stop, work)``, ``stop`` the outcome that ended it."""
    from scipy.integrate import odeint   # LSODA engines only (an import of 0.3 s)
    y = vehicle.initial_state(speed)
    kept_t, kept_y = [0.0], [y]
    status, stop = "ok", None
    seg = max(dt, min(2.0, duration))
    t0 = 0.0
    work = {"engine": kernel.engine if kernel else "reference", "steps": 0, "rhs_calls": 0,
            "jacobian_calls": 0}
    while t0 < duration - 1e-12:
        t1 = min(duration, t0 + seg)
        samples = times[(times > t0 + 1e-12) & (times <= t1 + 1e-12)]
        # the segment always ends exactly at t1 (an extra point when t1 is not a sample), so
        # the next one starts from the state at t1: no time is skipped between segments
        extra = not len(samples) or abs(samples[-1] - t1) > 1e-12
        grid = np.concatenate([[t0], samples, [t1] if extra else []])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ys, info = odeint(rhs, y, grid, Dfun=jac, rtol=rtol, atol=atol, full_output=True,
                              mxstep=20000, hmax=dt)
        ts, ys = grid[1:], ys[1:]
        failed = info["message"] != "Integration successful."
        n_good = len(ts)
        if failed:  # keep the points the integrator reached
            reached = np.asarray(info["tcur"], float)
            good = np.isfinite(reached) & (reached >= ts - 1e-9 * max(1.0, t1))
            n_good = len(ts) if good.all() else int(np.argmin(good))
            ts, ys = ts[:n_good], ys[:n_good]
        if n_good:  # effort up to the last good point (later entries are undefined)
            for key, name in (("steps", "nst"), ("rhs_calls", "nfe"), ("jacobian_calls", "nje")):
                work[key] += int(np.asarray(info[name])[n_good - 1])
        if jac is None:
            work["jacobian_calls"] = 0  # LSODA differenced the Jacobian: in rhs_calls
        else:
            work["jacobian_columns"] = int(len(jac.stiff)) if jac.stiff is not None else 0
        k, event, fault = _first_unphysical(vehicle, np.concatenate([[t0], ts]),
                                            np.vstack([y, ys]), rest=rest)
        if k is not None:
            if fault:
                status = "stopped: " + event
            else:
                kind = "rest" if event.startswith("came to rest") else "rollover"
                stop = (kind, float(event.rsplit("t = ", 1)[1].split(" s")[0]))
        keep = min(len(samples), len(ts))  # output samples only, not the extra end point
        if k is not None:
            kept_t.extend(ts[:min(k - 1, keep)])
            kept_y.extend(ys[:min(k - 1, keep)])
            break
        kept_t.extend(ts[:keep])
        kept_y.extend(ys[:keep])
        if failed:
            last, y_last = (ts[-1], ys[-1]) if len(ts) else (t0, y)
            status = (f"stopped: the integrator failed after t = {last:.4g} s "
                      f"({info['message'].split(' (perhaps')[0].strip().rstrip('.')})"
                      + _likely_cause(vehicle, last, y_last, np.asarray(rhs(y_last, last)), dt))
            break
        y = ys[-1]
        t0 = t1
        if progress is not None:
            progress(t0)
    return np.array(kept_t), np.array(kept_y), status, stop, work


def _compiled_run(kernel, run: Prepared, tu, table, kinks):
    """One run by the compiled integrator: ``(time, states, status code, effort)``."""
    from hydronet.timedomain.integrator import run as integrate
    return integrate(kernel, run.vehicle, run.vehicle.initial_state(run.speed), tu, table,
                     kinks, run.times, run.rtol, run.atol, run.rest,
                     rollover_angle(run.vehicle))


def finish_compiled(run: Prepared, kernel, time, states, code, effort, tu, table,
                    sampled=None):
    """The SimulationResult of a compiled run (:mod:`hydronet.timedomain.integrator`): the
    event that ended it worded as for LSODA's runs, then :func:`finish`.

    Parameters
    ----------
    run : Prepared
    kernel : Kernel
        The numba kernel (its ``p`` the run's design).
    time, states : ndarray
        The samples the compiled loop returned (s; SI units).
    code : int
        Its status code (:data:`hydronet.timedomain.integrator.STATUS`).
    effort : dict
        Its effort.
    tu, table : ndarray
        The input table of the run.
    sampled : (ndarray, ndarray), optional
        The inputs and the kernel's outputs at the samples (a batch computes them over the
        cores); else computed here by the same compiled function.

    Returns
    -------
    SimulationResult
    """
    from hydronet.timedomain.integrator import STATUS
    vehicle = run.vehicle
    stiff = effort["stiff_from"]
    work = {"engine": kernel.engine, "integrator": "compiled: Dormand-Prince 5(4)" + (
        "" if stiff is None else f", ROS34PW2 where stiff (from t = {stiff:.4g} s" + (
            ")" if effort["handovers"] == 1 else f"; {effort['handovers']} spells)")), **effort}
    status, stop = "ok", None
    k, event, fault = _first_unphysical(vehicle, time, states, rest=run.rest)
    if k is not None:
        time, states = time[:k], states[:k]
        if fault:
            status = "stopped: " + event
        else:
            stop = _stop_event(event)
    elif code in (1, 4):   # the loop stopped on a sample the checks here do not see
        status = (f"stopped: the compiled integrator stopped at t = {time[-1]:.4g} s "
                  f"({STATUS[code]}) where the samples show no event")
    elif code in (2, 3):
        last = time[-1] if len(time) else 0.0
        u = np.array([np.interp(last, tu, table[:, j]) for j in range(N_INPUTS)])
        dt = run.times[1] - run.times[0] if len(run.times) > 1 else 1.0
        status = (f"stopped: the integrator failed after t = {last:.4g} s ({STATUS[code]})"
                  + _likely_cause(vehicle, last, states[-1], kernel.rhs(states[-1], u), dt))
    if sampled is None:
        sampled = _sampled(kernel, states, tu, table, time)
    u_samples, flat = (a[:len(time)] for a in sampled)
    return finish(run, kernel, time, states, status, stop, work, u_samples, flat)


def _sampled(kernel, states, tu, table, time):
    """``(inputs, outputs)`` at the samples of a compiled run, by its compiled
    ``sample_outputs`` (the function a batch runs over the cores)."""
    n = len(time)
    us, flat = np.zeros((n, N_INPUTS)), np.zeros((n, kernel.n_outputs))
    kernel.sample_outputs(np.ascontiguousarray(states), n, kernel.p, tu, table,
                          np.asarray(time, float), us, flat)
    return us, flat


def _stop_event(message: str) -> tuple[str, float]:
    """``(kind, time)`` of an outcome that ended a run, from its message."""
    kind = "rest" if message.startswith("came to rest") else "rollover"
    return kind, float(message.rsplit("t = ", 1)[1].split(" s")[0])


MIN_STEER_SPEED = 2.0
"""The lowest speed (m/s) of a steering manoeuvre."""

def _outputs(vehicle, kernel, inputs, time, states, u=None, flat=None, driver=None):
    """Derived quantities at the output samples, from the kernel or the reference (``u``:
    the inputs at the samples when known; ``flat``: the kernel's outputs there when
    computed already)."""
    if u is None:
        u = np.array([inputs(t).copy() for t in time]).reshape(len(time), N_INPUTS)
    if kernel is not None:
        if flat is None:
            flat = kernel.outputs(states, u)
        out, k = {}, 0
        for name, size in OUTPUTS:
            out[name] = flat[:, k] if size == 1 else flat[:, k:k + size]
            k += size
        out["pressures"] = flat[:, k:]
        return out
    rows: dict[str, list] = {}
    for t, y, ut in zip(time, states, u):
        for k, v in vehicle.evaluate(t, y, ut, driver)[1].items():
            rows.setdefault(k, []).append(v)
    return {k: np.array(v) for k, v in rows.items()}
