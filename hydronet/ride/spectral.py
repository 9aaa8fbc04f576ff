"""Ride on ISO 8608 random roads with the linear model, many seeded runs as one batch.

Identical left and right tracks, rear wheels delayed by wheelbase / speed (thesis 5.3.2).
The linear system is discretised exactly for a piecewise-linear road (first-order hold), then
every run advances together: one ``(runs x states) @ (states x states)`` product per step.

Stage: ride; may import hydronet.linear and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.linear.coupler import LinearSystem
from hydronet.ride.comfort import weighted_rms
from hydronet.ride.roads import iso8608_batch


def ride_batch(system: LinearSystem, road_class: str, speed: float, runs: int = 100,
               duration: float = 20.0, dt: float = 0.002, seed: int = 0,
               output: str = "heave_acc") -> dict[str, np.ndarray]:
    """RMS and ISO 2631 Wk-weighted RMS of ``output`` over ``runs`` seeded ISO 8608 roads.

    Parameters
    ----------
    system : LinearSystem
        One design (from :func:`hydronet.linear.coupler.couple`).
    road_class : str
        ISO 8608 class, ``"A"`` to ``"H"``.
    speed : float
        Forward speed (m/s).
    runs : int
        Number of seeded roads, run together as one batch.
    duration : float
        Simulated time per run (s); the first fifth (at most 2 s) is dropped as settling.
    dt : float
        Time step (s); the road is sampled every ``speed * dt`` m.
    seed : int
        Seed of the first road; run ``k`` uses ``seed + k``.
    output : str
        An output of ``system`` (unit in its ``output_units``, m/s^2 for ``heave_acc``).

    Returns
    -------
    dict of str to ndarray
        ``rms`` and ``weighted_rms`` (ISO 2631-1 Wk) of ``output``, one entry per run, in
        the output's unit (m/s^2 for an acceleration).
    """
    from scipy.linalg import expm

    sub = system.select(["road_FL", "road_FR", "road_RL", "road_RR"], [output])
    n = sub.A.shape[0]
    steps = int(round(duration / dt))
    wheelbase = system.body.vehicle.wheelbase
    delay = int(round(wheelbase / (speed * dt)))
    samples = 1 << int(np.ceil(np.log2(steps + delay + 2)))
    z = iso8608_batch(road_class, samples, speed * dt, range(seed, seed + runs))
    front = z[:, delay:delay + steps + 1]
    rear = z[:, :steps + 1]
    u = np.stack([front, front, rear, rear], axis=-1)  # (runs, steps + 1, 4)
    # first-order-hold discretisation: x+ = Phi x + G0 u_k + G1 (u_{k+1} - u_k)
    m = np.zeros((n + 8, n + 8))
    m[:n, :n], m[:n, n:n + 4], m[n:n + 4, n + 4:] = sub.A * dt, sub.B * dt, np.eye(4)
    e = expm(m)
    phi, g0, g1 = e[:n, :n], e[:n, n:n + 4], e[:n, n + 4:]
    x = np.zeros((runs, n))
    y = np.empty((runs, steps))
    c, d = sub.C[0], sub.D[0]
    for k in range(steps):
        x = x @ phi.T + u[:, k] @ (g0 - g1).T + u[:, k + 1] @ g1.T
        y[:, k] = x @ c + u[:, k + 1] @ d
    settle = min(steps // 5, int(2.0 / dt))
    y = y[:, settle:]
    return {"rms": np.sqrt(np.mean(y**2, axis=-1)), "weighted_rms": weighted_rms(y, dt, "Wk")}
