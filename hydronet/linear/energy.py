"""Where a mode's energy lives: body, wheels, springs, oil and gas, pipe flow.

For an eigenvector ``v = [q, q', p, Q]`` of ``x' = A x`` (complex amplitudes), each part's
energy at that amplitude, doubled (the factor 1/2 cancels in the shares)::

    body, wheels   q'^H M q'        over the body and the wheel coordinates (J)
    springs        q^H K_mech q     springs, anti-roll bars and tyres (J)
    compression    sum_n c_n |p_n|^2 oil and gas of every compliant net, and the series
                   compliances of distributed pipes' modes (J)
    flow           sum_j I_j |Q_j|^2 oil moving in the pipes (J)

``|.|^2`` adds the energies of the mode's two quadratures (its cosine and sine parts), so the
shares are those of the mode over a cycle and do not depend on the eigenvector's phase or
scale. A condensed net (a net that no valve or pipe touches, folded into the stiffness by
:func:`~hydronet.linear.coupler.couple`) has no pressure state, but its pressure follows the
coordinates exactly, ``p_n = G_n L q / c_n`` (:attr:`LinearSystem.condensed_pressure`): its
``c_n |p_n|^2`` is taken out of the stiffness's energy and counted as compression. With a
pressure state instead, ``c_n lambda p_n = G_n L lambda q`` gives the same pressure, so the
shares are the same physical quantity in the condensed and the pressure-state forms (equal to
rounding, tested).

Stage: linear; may import hydronet.statics and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.linear.coupler import LinearSystem

PARTS = ("body", "wheels", "springs", "compression", "flow")
"""The energy parts of a mode, in the order of the shares' axis."""

HYDRAULIC_PARTS = ("compression", "flow")
"""The parts in the oil and gas: its compression (gas and oil compliance) and its motion in
the pipes (inertance)."""


def energy_shares(system: LinearSystem, vectors: np.ndarray) -> np.ndarray:
    """Share of each part of :data:`PARTS` in the energy of each mode.

    Parameters
    ----------
    system : LinearSystem
        One design or a batch, from :func:`~hydronet.linear.coupler.couple`.
    vectors : ndarray (*batch, states, modes)
        Eigenvectors of ``system.A`` as columns (states in m, rad, m/s, rad/s, Pa, m^3/s).

    Returns
    -------
    ndarray (*batch, modes, 5)
        Shares (dimensionless, each in [0, 1], summing to 1 per mode) of body kinetic,
        wheel kinetic, mechanical potential (springs, bars, tyres), oil and gas compression
        and pipe-flow energy. NaN for a zero vector.
    """
    body = system.body
    n = body.n
    q, v, h = vectors[..., :n, :], vectors[..., n:2 * n, :], vectors[..., 2 * n:, :]
    mass = np.diag(body.mass).real
    kinetic = np.abs(v) ** 2 * mass[:, None]  # (*batch, n, modes)
    wheel = np.zeros(n, bool)
    wheel[list(body.wheel_dofs)] = True
    stiffness = (-body.mass @ system.A[..., n:2 * n, :n]).real  # K_mech + condensed nets
    potential = (q.conj() * (stiffness @ q)).real.sum(axis=-2)
    w = system.energy_weights
    if w is None:
        w = np.zeros(system.A.shape[:-1])
    pressure = np.array([s.startswith("p_") for s in system.states[2 * n:]], bool)
    stored = np.abs(h) ** 2 * w[..., 2 * n:, None].real
    compression = stored[..., pressure, :].sum(axis=-2)   # nets and series compliances
    flow = stored[..., ~pressure, :].sum(axis=-2)
    if system.condensed_pressure is not None and system.condensed_pressure.shape[-2]:
        p = system.condensed_pressure.real @ q  # (*batch, condensed, modes): Pa
        held = (np.abs(p) ** 2 * system.condensed_compliance.real[..., :, None]).sum(axis=-2)
        compression = compression + held
        potential = potential - held
    parts = np.stack([kinetic[..., ~wheel, :].sum(axis=-2), kinetic[..., wheel, :].sum(axis=-2),
                      np.maximum(potential, 0.0), compression, flow], axis=-1)
    total = parts.sum(axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return parts / total


def hydraulic_share(shares: np.ndarray) -> np.ndarray:
    """The oil and gas's share (compression plus pipe flow) of each mode's energy.

    Parameters
    ----------
    shares : ndarray (..., 5)
        Shares of :data:`PARTS` from :func:`energy_shares` (dimensionless).

    Returns
    -------
    ndarray (...)
        Share in :data:`HYDRAULIC_PARTS` (dimensionless, 0 to 1).
    """
    return sum(shares[..., PARTS.index(p)] for p in HYDRAULIC_PARTS)


def flow_share(shares: np.ndarray) -> np.ndarray:
    """The oil's share of each mode's kinetic energy: pipe flow against body and wheels.

    Parameters
    ----------
    shares : ndarray (..., 5)
        Shares of :data:`PARTS` from :func:`energy_shares` (dimensionless).

    Returns
    -------
    ndarray (...)
        ``flow / (body + wheels + flow)`` (dimensionless, 0 to 1; exactly 0 without pipes;
        NaN without motion).
    """
    return _ratio(shares, "flow", ("body", "wheels", "flow"))


def compression_share(shares: np.ndarray) -> np.ndarray:
    """The oil and gas's share of each mode's potential energy: compression against springs,
    anti-roll bars and tyres.

    Parameters
    ----------
    shares : ndarray (..., 5)
        Shares of :data:`PARTS` from :func:`energy_shares` (dimensionless).

    Returns
    -------
    ndarray (...)
        ``compression / (springs + compression)`` (dimensionless, 0 to 1; NaN without
        motion).
    """
    return _ratio(shares, "compression", ("springs", "compression"))


def _ratio(shares: np.ndarray, part: str, parts: tuple[str, ...]) -> np.ndarray:
    i = [PARTS.index(p) for p in parts]
    with np.errstate(invalid="ignore", divide="ignore"):
        return shares[..., PARTS.index(part)] / shares[..., i].sum(axis=-1)
