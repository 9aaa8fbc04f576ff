"""Distributed pipes exact in the frequency domain: their modes replaced by the four-pole
matrix.

The coupled system realises a distributed pipe by its modal expansion
(:mod:`hydronet.linear.pipemodels`), whose end admittance ``Y_modes(s)`` differs from the
exact line's ``Y_line(s)`` (:func:`hydronet.linear.lines.line_admittance`) above the modes
kept.
With ``w`` extra flows into the end nets (``c_n p_n' = ... + w_n``) and ``p`` their pressures,
the system's responses ``G_yu, G_yw, G_pu, G_pw`` at ``s`` give, for the extra outflow
``Delta Y p`` with ``Delta Y = Y_line - Y_modes``::

    H = G_yu - G_yw Delta Y (I + G_pw Delta Y)^-1 G_pu

which is exact at every frequency (no truncation: the modes only carry the time domain).

Stage: linear; may import hydronet.statics and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.linear.lines import Line, line_admittance


def end_states(lines: list) -> list[int]:
    """The state indices of the nets at the ends of distributed pipes, each once.

    Parameters
    ----------
    lines : list of (PipeNetwork, int, int)
        :attr:`hydronet.linear.coupler.LinearSystem.lines`.

    Returns
    -------
    list of int
        Pressure-state indices (in order of first appearance).
    """
    return list(dict.fromkeys(i for _, a, b in lines for i in (a, b)))


def port_matrices(system, ends: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Input columns for flows into the end nets and output rows of their pressures.

    Parameters
    ----------
    system : LinearSystem
        Its energy weights hold each pressure state's compliance (m^3/Pa).
    ends : list of int
        From :func:`end_states`.

    Returns
    -------
    (ndarray, ndarray)
        ``B_w`` (*batch, states, ends), 1/compliance (Pa/m^3) at each end's row, and
        ``C_p`` (states, ends) transposed: ``(ends, states)`` unit rows (Pa per Pa).
    """
    size = system.A.shape[-1]
    bw = np.zeros(system.batch + (size, len(ends)), system.A.dtype)
    cp = np.zeros((len(ends), size))
    for k, i in enumerate(ends):
        bw[..., i, k] = 1.0 / system.energy_weights[..., i]
        cp[k, i] = 1.0
    return bw, cp


def admittance_change(lines: list, ends: list[int], s: np.ndarray,
                      batch: tuple[int, ...]) -> np.ndarray:
    """``Delta Y = Y_line - Y_modes`` of every distributed pipe, on the end nets.

    Parameters
    ----------
    lines : list of (PipeNetwork, int, int)
    ends : list of int
        From :func:`end_states`.
    s : ndarray (F,) of complex
        ``j omega`` (1/s).
    batch : tuple of int
        The system's batch shape.

    Returns
    -------
    ndarray (*batch, F, ends, ends) of complex
        m^3/s per Pa.
    """
    out = np.zeros(batch + s.shape + (len(ends), len(ends)), complex)
    for pn, a, b in lines:
        k = [ends.index(a), ends.index(b)]
        delta = _exact(pn.line, s, batch) - pn.end_admittance(s)
        for r in range(2):
            for c in range(2):
                out[..., k[r], k[c]] += delta[..., r, c]
    return out


def _exact(line: Line, s: np.ndarray, batch: tuple[int, ...]) -> np.ndarray:
    """The line's exact admittance over the system's batch (a distributed pipe's own values
    are one design: :func:`hydronet.linear.pipemodels.realise` refuses a batch of them)."""
    return np.broadcast_to(line_admittance(line, s), batch + s.shape + (2, 2))


def close_lines(h: np.ndarray, ny: int, nu: int, delta: np.ndarray) -> np.ndarray:
    """Close the loop of the extra flows: the exact response from the extended one.

    Parameters
    ----------
    h : ndarray (*batch, F, ny + m, nu + m) of complex
        Responses of the outputs and end pressures to the inputs and end flows.
    ny, nu : int
        Numbers of the system's own outputs and inputs.
    delta : ndarray (*batch, F, m, m)
        From :func:`admittance_change`.

    Returns
    -------
    ndarray (*batch, F, ny, nu) of complex
    """
    g_yu, g_yw = h[..., :ny, :nu], h[..., :ny, nu:]
    g_pu, g_pw = h[..., ny:, :nu], h[..., ny:, nu:]
    eye = np.eye(delta.shape[-1])
    return g_yu - g_yw @ delta @ np.linalg.solve(eye + g_pw @ delta, g_pu)
