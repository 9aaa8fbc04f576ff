"""Strut rigs: the nonlinear network driven by prescribed strut motions.

A rig moves the four struts in one mode shape of :data:`hydronet.circuit.modes.PHI`
(bounce, roll, pitch, warp: each corner up or down by the amplitude) with a raised cosine,
``x(t) = a phi (1 - cos 2 pi f t) / 2``, which starts at the static position at rest and
stays smooth, and integrates the network
(:class:`~hydronet.timedomain.network.NonlinearNetwork`) with it: the strut forces, every
net's pressure and every accumulator's gas volume against time. It is hydronet's own
time-domain result for a network on its own, the reference an exported FMU is compared
with (``tests/test_export.py``), and a rig record a measurement can be laid beside.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydronet.circuit.modes import MODES, PHI
from hydronet.errors import HydronetError, NumericalError
from hydronet.statics.model import SuspensionModel
from hydronet.timedomain.network import VAPOUR, NonlinearNetwork

FLOW_SCALE = 1e-4
"""Pipe-flow scale (m^3/s) of the absolute tolerance."""


@dataclass(frozen=True)
class StrutMotion:
    """Prescribed strut motion: ``x(t) = amplitude * shape * (1 - cos(2 pi f t)) / 2``.

    Attributes
    ----------
    mode : str
        The mode it moves (one of :data:`~hydronet.circuit.modes.MODES`).
    amplitude : float
        Peak strut deflection (m, bump positive for the corners with +1).
    frequency : float
        Frequency of the cosine (Hz).
    """

    mode: str
    amplitude: float
    frequency: float

    @property
    def shape(self) -> np.ndarray:
        """The mode's corner pattern (+-1 at FL, FR, RL, RR)."""
        return np.asarray(PHI[MODES.index(self.mode)], float)

    def displacement(self, t) -> np.ndarray:
        """Strut deflections (m) at time(s) ``t`` (s): shape ``(..., 4)``.

        Parameters
        ----------
        t : float or array_like
            Time (s).

        Returns
        -------
        numpy.ndarray
        """
        w = 2 * np.pi * self.frequency
        return self.amplitude * 0.5 * (1 - np.cos(w * np.asarray(t, float)))[..., None] * self.shape

    def velocity(self, t) -> np.ndarray:
        """Strut deflection rates (m/s) at time(s) ``t`` (s): shape ``(..., 4)``.

        Parameters
        ----------
        t : float or array_like
            Time (s).

        Returns
        -------
        numpy.ndarray
        """
        w = 2 * np.pi * self.frequency
        return self.amplitude * 0.5 * w * np.sin(w * np.asarray(t, float))[..., None] * self.shape

    def acceleration(self, t) -> np.ndarray:
        """Strut deflection accelerations (m/s^2) at time(s) ``t`` (s): shape ``(..., 4)``.

        Parameters
        ----------
        t : float or array_like
            Time (s).

        Returns
        -------
        numpy.ndarray
        """
        w = 2 * np.pi * self.frequency
        return self.amplitude * 0.5 * w * w * np.cos(w * np.asarray(t, float))[..., None] * self.shape


def strut_motion(mode: str, amplitude: float = 0.02, frequency: float = 1.0) -> StrutMotion:
    """A checked :class:`StrutMotion`.

    Parameters
    ----------
    mode : str
        bounce, roll, pitch or warp.
    amplitude : float
        Peak strut deflection (m), 0 < amplitude <= 0.2.
    frequency : float
        Hz, 0 < frequency <= 100.

    Returns
    -------
    StrutMotion

    Raises
    ------
    HydronetError
        For a value out of range.
    """
    if mode not in MODES:
        raise HydronetError(f"rig mode {mode!r}: use one of {', '.join(MODES)}")
    if not (np.isfinite(amplitude) and 0 < amplitude <= 0.2):
        raise HydronetError(f"rig amplitude {amplitude!r} m: give 0 < amplitude <= 0.2")
    if not (np.isfinite(frequency) and 0 < frequency <= 100):
        raise HydronetError(f"rig frequency {frequency!r} Hz: give 0 < frequency <= 100")
    return StrutMotion(mode, float(amplitude), float(frequency))


@dataclass
class RigResult:
    """A rig run.

    Attributes
    ----------
    time : numpy.ndarray
        s.
    displacement, velocity : numpy.ndarray, shape (n, 4)
        Strut deflections (m) and their rates (m/s), FL..RR.
    force : numpy.ndarray, shape (n, 4)
        Strut force changes from the static state, hydraulic plus mechanical (N).
    hydraulic_force : numpy.ndarray, shape (n, 4)
        Their hydraulic part (N).
    pressure : numpy.ndarray, shape (n, nets)
        Absolute net pressures (Pa), nets in the circuit file's order.
    gas_volume : numpy.ndarray, shape (n, accumulators)
        Gas volumes (m^3).
    nets, accumulators : list of str
        Column names.
    status : str
        ``ok``, or the fault that ended the run early (naming the net or accumulator and the
        time); the rows before it are kept.
    """

    time: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    force: np.ndarray
    hydraulic_force: np.ndarray
    pressure: np.ndarray
    gas_volume: np.ndarray
    nets: list[str]
    accumulators: list[str]
    status: str = "ok"


def gas_volumes(net: NonlinearNetwork, pressure: np.ndarray) -> np.ndarray:
    """Every accumulator's gas volume (m^3) at the nets' pressures (Pa).

    Parameters
    ----------
    net : NonlinearNetwork
    pressure : numpy.ndarray, shape (..., nets)

    Returns
    -------
    numpy.ndarray, shape (..., accumulators)
        Polytropic; the precharge volume where the net is below precharge (empty of oil).
    """
    cols = []
    for i, gases in enumerate(net.gases):
        for _, pre, v_pre, gamma in gases:
            p = pressure[..., i]
            with np.errstate(divide="ignore", invalid="ignore"):
                cols.append(np.where(p > pre, v_pre * (pre / np.maximum(p, 1e-300)) ** (1 / gamma),
                                     v_pre))
    return np.stack(cols, axis=-1) if cols else np.zeros(pressure.shape[:-1] + (0,))


def run_rig(model: SuspensionModel, motion: StrutMotion, duration: float = 4.0,
            dt: float = 0.005, rtol: float = 1e-10, method: str = "LSODA") -> RigResult:
    """Integrate the network under ``motion``.

    Parameters
    ----------
    model : SuspensionModel
        One design.
    motion : StrutMotion
        The struts' motion.
    duration : float
        s.
    dt : float
        Output interval (s).
    rtol : float
        Relative tolerance; the absolute one is ``rtol`` times 1e5 Pa for pressures and
        times :data:`FLOW_SCALE` for pipe flows.
    method : str
        A :func:`scipy.integrate.solve_ivp` method (LSODA: stiff and non-stiff alike).

    Returns
    -------
    RigResult

    A run that leaves the network's physical range (an accumulator emptied, a pressure
    below vapour) or that the integrator cannot continue ends there, with its ``status``
    saying why and where.
    """
    from scipy.integrate import solve_ivp
    net = NonlinearNetwork(model)
    time = np.arange(0.0, duration + 0.5 * dt, dt)
    x0 = net.initial_state()
    atol = rtol * np.where(net.pressure_states(), 1e5, FLOW_SCALE)
    events, faults = _fault_events(net)
    status = "ok"
    if x0.size:
        def rates(t, s):
            return net.rates(s, motion.velocity(t), t)[0]
        try:
            sol = solve_ivp(rates, (0.0, time[-1]), x0, method=method, t_eval=time,
                            rtol=rtol, atol=atol, events=events)
        except ValueError:  # scipy cannot locate an event that grazes its level at a step's
            sol = None      # start (its dense output there a rounding below the step's value)
        if sol is None:  # the same run without events, its samples judged one by one
            sol = solve_ivp(rates, (0.0, time[-1]), x0, method=method, t_eval=time,
                            rtol=rtol, atol=atol)
            for k, t in enumerate(sol.t):
                try:
                    net.check(sol.y[:, k], float(t))
                except NumericalError as exc:
                    status = str(exc)
                    sol.y = sol.y[:, :k]
                    break
        elif sol.status == 1:
            k = next(i for i, te in enumerate(sol.t_events) if te.size)
            status = f"{faults[k]} at t = {sol.t_events[k][0]:.6g} s"
        elif sol.status != 0:
            status = f"the integrator failed at t = {sol.t[-1]:.6g} s ({sol.message})"
        states = sol.y.T
        time = time[:states.shape[0]]
    else:
        states = np.zeros((time.size, 0))
    xs, xd = motion.displacement(time), motion.velocity(time)
    force = np.zeros((time.size, 4))
    hydraulic = np.zeros((time.size, 4))
    pressure = np.zeros((time.size, len(net.names)))
    for k, t in enumerate(time):
        _, f, p = net.rates(states[k], xd[k], float(t))
        hydraulic[k], pressure[k] = f, p
        force[k] = f + net.mechanical_force(xs[k], xd[k])
    accs = [a for gases in net.gases for a, _, _, _ in gases]
    return RigResult(time, xs, xd, force, hydraulic, pressure, gas_volumes(net, pressure),
                     list(net.names), accs, status)


def _fault_events(net: NonlinearNetwork):
    """Terminal events of the physical range (the checks of
    :meth:`NonlinearNetwork.check`) and what each one means."""
    events, faults = [], []

    def event(k, level, direction, what):
        def crossing(t, s):  # a state that is no number has crossed every level
            value = s[k] - level
            return value if np.isfinite(value) else float(direction)
        crossing.terminal, crossing.direction = True, direction
        events.append(crossing)
        faults.append(what)

    for k, i in enumerate(net.compliant):
        name = net.names[i]
        event(k, VAPOUR, -1, f"net {name}: pressure below vapour ({VAPOUR:g} Pa)")
        event(k, 1e3 * max(net.p_static[i], 1e5), 1, f"net {name}: pressure out of range "
              "(gas compressed to nothing)")
        if net.gases[i] and net.oil[i] <= 0:
            names = ", ".join(g[0] for g in net.gases[i])
            event(k, min(g[1] for g in net.gases[i]), -1,
                  f"accumulator {names} on net {name} is empty (pressure below precharge)")
    return events, faults
