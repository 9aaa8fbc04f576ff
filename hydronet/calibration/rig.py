"""A measured strut-rig record: the nonlinear network driven by the measured motion, with
its forward sensitivities.

The network (:class:`~hydronet.timedomain.network.NonlinearNetwork`: compliant-net
pressures and pipe flows) is integrated over the record with the measured strut velocities,
from the static state, by BDF2 (variable steps, backward Euler for the first; L-stable) on
the record's own samples, each interval cut into equal steps of at most :data:`MAX_STEP`.
Each step's implicit equation ``y - (a1 y_n + a2 y_n-1) - h beta f(y) = 0`` is solved by
Newton's method to rounding. Fixed steps make the discrete solution a smooth function of the
parameters, so its derivatives exist and are computed exactly:

forward sensitivities of the discrete scheme, each parameter's by the complex step. A copy
of the network whose parameter ``p_j`` carries ``+ i h_j`` is evaluated at the converged
step ``y + i h_j S`` (``S`` the last step's sensitivity, a first guess); ``Im / h_j`` of the
step's residual is ``(I - h beta f_y) S - (a1 S_n + a2 S_n-1) - h beta f_p``, and one solve
with ``I - h beta f_y`` (``f_y`` exact, by the complex step of the real network) gives the
step's sensitivity. The strut forces and net pressures at the samples follow the same way.
The result equals a central difference of the same integration (to its truncation error);
``tests/test_calibration.py`` checks it.

Stage: calibration; may import hydronet.export and the stages below.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hydronet.calibration.data import Measurement
from hydronet.circuit.components import CORNERS
from hydronet.circuit.parameters import design
from hydronet.errors import NumericalError
from hydronet.statics.model import SuspensionModel
from hydronet.statics.sensitivity import STEP, tangent_circuits
from hydronet.timedomain.network import NonlinearNetwork
from hydronet.timedomain.rig import FLOW_SCALE

MAX_STEP = 2e-3
"""Longest integration step (s)."""
NEWTON_TOL = 1e-12
"""Newton's tolerance on a step, relative to the state's scale (dimensionless)."""
NEWTON_STEPS = 24
"""Most Newton iterations of a step."""
REFRESH = 4
"""Newton iterations after which the Jacobian is taken again at the iterate."""
MAX_STEPS = 2_000_000
"""The most integration steps one record may take."""


def velocity_of(meas: Measurement):
    """The struts' velocity (m/s) as a function of time (s): the measured one, linearly
    interpolated, or the derivative of the displacement's cubic spline.

    Parameters
    ----------
    meas : Measurement
        A ``time`` measurement.

    Returns
    -------
    callable
        ``t -> ndarray (4,)``.
    """
    t = meas.inputs["time"]
    if "velocity" in meas.inputs:
        v = meas.inputs["velocity"]
        return lambda s: np.stack([np.interp(s, t, v[:, k]) for k in range(4)], axis=-1)
    from scipy.interpolate import CubicSpline
    spline = CubicSpline(t, meas.inputs["displacement"], axis=0).derivative()
    return lambda s: spline(s)


def _scale(net: NonlinearNetwork) -> np.ndarray:
    """Each state's size: 1e5 Pa for a pressure (the modes' series pressures among them),
    :data:`FLOW_SCALE` for a flow."""
    return np.where(net.pressure_states(), 1e5, FLOW_SCALE)


def _jacobian(net: NonlinearNetwork, y: np.ndarray, v: np.ndarray, t: float,
              scale: np.ndarray) -> np.ndarray:
    """``df/dy`` at ``y``, exact: the complex step of each state."""
    n = y.size
    out = np.empty((n, n))
    for k in range(n):
        h = STEP * scale[k]
        yc = y.astype(complex)
        yc[k] += 1j * h
        out[:, k] = np.imag(net.rates(yc, v, t)[0]) / h
    return out


def _newton(net, base: np.ndarray, hb: float, v: np.ndarray, t: float, y: np.ndarray,
            w_inv: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Solve ``Y - base - hb f(Y) = 0`` from ``y`` with ``w_inv``, the inverse of
    ``I - hb J``; ``J`` is taken again at the iterate when the iteration is slow (a gas
    law's knee, an accumulator emptying)."""
    for k in range(NEWTON_STEPS):
        if k and k % REFRESH == 0:
            w_inv = np.linalg.inv(np.eye(y.size) - hb * _jacobian(net, y, v, t, scale))
        r = y - base - hb * net.rates(y, v, t)[0]
        dy = w_inv @ r
        y = y - dy
        if np.all(np.abs(dy) <= NEWTON_TOL * scale):
            return y
    raise NumericalError(f"the rig's implicit step did not converge at t = {t:.6g} s "
                         "(the network is driven beyond what it can follow)", at=t)


def _mechanical(net: NonlinearNetwork, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Springs, dampers, stops and bars (N) at every sample: ``(samples, 4)``."""
    return net.mechanical_force(x, v)


def rig_prediction(model: SuspensionModel, meas: Measurement,
                   names: Sequence[str]) -> tuple[dict, dict]:
    """Strut forces and net pressures of a measured rig record, with their derivatives.

    Parameters
    ----------
    model : SuspensionModel
        One design.
    meas : Measurement
        A ``time`` measurement (displacements from the static position, starting at rest).
    names : sequence of str
        Parameters to differentiate by.

    Returns
    -------
    (dict, dict)
        Channel -> values at the record's samples (SI), and channel -> derivatives
        ``(len(names), samples)`` (per unit of each parameter).

    Raises
    ------
    NumericalError
        Where the network leaves its physical range (an accumulator empties), naming the
        component and the time.
    """
    net = NonlinearNetwork(model)
    tangents = []  # (direction index, network carrying + i h, h)
    for dirs, circuit, steps in tangent_circuits(model.circuit, names):
        for j, (k, h) in enumerate(zip(dirs, steps)):
            one = design(circuit, j)  # each direction its own network of one design
            tangents.append((k, NonlinearNetwork(SuspensionModel(one, model.linearisation,
                                                                 model.derivation)), h))
    time = meas.inputs["time"]
    x_samples = meas.inputs["displacement"]
    velocity = velocity_of(meas)
    v_samples = velocity(time)
    scale = _scale(net)
    m = len(names)
    y = net.initial_state()
    sens = np.zeros((m, y.size))
    for k, tnet, h in tangents:
        sens[k] = np.imag(tnet.initial_state()) / h
    steps = np.maximum(1.0, np.ceil(np.diff(time) / MAX_STEP - 1e-9))
    if float(steps.sum()) > MAX_STEPS:
        raise meas.error("time", f"the record needs {float(steps.sum()):.4g} integration steps "
                         f"of at most {MAX_STEP:g} s; shorten it (at most {MAX_STEPS})")
    steps = steps.astype(int)
    channels = list(meas.channels)
    picks = [(c, c.endswith(".force"), CORNERS.index(c.rpartition(".")[0])
              if c.endswith(".force") else net.names.index(c.rpartition(".")[0]))
             for c in channels]
    # the mechanical forces follow the prescribed motion alone: all samples at once
    values = {c: np.real(_mechanical(net, x_samples, v_samples)[:, j]) if is_force
              else np.zeros(time.size) for c, is_force, j in picks}
    derivs = {c: np.zeros((m, time.size)) for c in channels}
    for k, tn, hh in tangents:
        mech = _mechanical(tn, x_samples, v_samples)
        for c, is_force, j in picks:
            if is_force:
                derivs[c][k] = np.imag(mech[:, j]) / hh

    def sample(i: int) -> None:
        """The hydraulic forces and the pressures at sample ``i``, and their derivatives."""
        t, v = float(time[i]), v_samples[i]
        _, force, pressure = net.rates(y, v, t)
        for c, is_force, j in picks:
            values[c][i] += np.real(force[j] if is_force else pressure[j])
        for k, tn, hh in tangents:
            _, force, pressure = tn.rates(y + 1j * hh * sens[k], v, t)
            for c, is_force, j in picks:
                derivs[c][k, i] += np.imag(force[j] if is_force else pressure[j]) / hh

    sample(0)
    if not y.size:  # no compliant net and no pipe: the forces follow the motion alone
        for i in range(1, time.size):
            sample(i)
        return values, derivs
    nodes = np.concatenate([time[i] + (time[i + 1] - time[i]) * np.arange(steps[i]) / steps[i]
                            for i in range(time.size - 1)] + [time[-1:]])
    v_nodes = velocity(nodes)
    sample_at = np.cumsum(np.r_[0, steps])  # node index of each sample
    eye = np.eye(y.size)
    y_prev, s_prev, h_prev = y, sens, 0.0
    jac = _jacobian(net, y, v_nodes[0], 0.0, scale)
    sample_index = 1
    for n in range(nodes.size - 1):
        t1, h = float(nodes[n + 1]), float(nodes[n + 1] - nodes[n])
        if h_prev:  # BDF2 with variable steps
            w = h / h_prev
            a1, a2, beta = (1 + w) ** 2 / (1 + 2 * w), -w * w / (1 + 2 * w), \
                (1 + w) / (1 + 2 * w)
        else:  # the first step: BDF1 (backward Euler)
            a1, a2, beta = 1.0, 0.0, 1.0
        hb = h * beta
        base = a1 * y + a2 * y_prev
        w_inv = np.linalg.inv(eye - hb * jac)
        y_new = _newton(net, base, hb, v_nodes[n + 1], t1, y, w_inv, scale)
        jac = _jacobian(net, y_new, v_nodes[n + 1], t1, scale)
        w_inv = np.linalg.inv(eye - hb * jac)
        s_new = np.empty_like(sens)
        for k, tn, hh in tangents:
            guess = y_new + 1j * hh * sens[k]
            sb = a1 * sens[k] + a2 * s_prev[k]
            r = np.imag(guess - (base + 1j * hh * sb)
                        - hb * tn.rates(guess, v_nodes[n + 1], t1)[0]) / hh
            s_new[k] = sens[k] - w_inv @ r
        net.check(y_new, t1)
        y_prev, s_prev, h_prev = y, sens, h
        y, sens = y_new, s_new
        if n + 1 == sample_at[sample_index]:
            sample(sample_index)
            sample_index += 1
    return values, derivs
