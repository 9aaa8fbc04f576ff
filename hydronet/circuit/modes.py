"""The four suspension modes: the strut-space basis and the thesis's mode definitions.

Corner order is FL, FR, RL, RR; strut deflection positive in bump. The
*mode basis* ``PHI`` (used by the decoupling certificate) has one row per
mode with entries +-1::

    bounce  +1 +1 +1 +1
    roll    +1 -1 +1 -1     left up
    pitch   +1 +1 -1 -1     front up
    warp    +1 -1 -1 +1     FL and RR up

The *mode stiffnesses* follow the thesis's definitions (Xu, eqs 3.1-3.4):

- bounce (N/m): all struts deflect by x; force = sum of strut forces.
- roll (N m/rad): roll angle phi, struts deflect by +-w/2 phi on each axle;
  moment = sum of y_i F_i.
- pitch (N m/rad, eq 3.3): front struts x, rear -x, angle 2x/(l_f + l_r);
  moment about the centre of gravity l_f (F_fl + F_fr) - l_r (F_rl + F_rr).
- warp (N m/rad, eq 3.4): front axle rolls by phi_f, rear by phi_r, with
  zero net roll moment; warp angle phi_f - phi_r; torsional moment = the
  front axle's moment. With ``K2`` the 2x2 axle roll stiffness matrix
  this gives ``K_w = det(K2) / sum(K2)``.

Signs in strut space: a positive mode coordinate puts the struts with a +1 in bump, so
positive roll here compresses the left struts (the body's left side goes down relative to
its wheels), positive pitch compresses the front ones. Stiffnesses do not depend on this
choice; the body coordinates of the 7-DOF model follow ISO 8855 (see
:mod:`hydronet.linear.bodies`).

The functions take floats or sympy symbols alike (plain arithmetic).

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

MODES: tuple[str, ...] = ("bounce", "roll", "pitch", "warp")
PHI: tuple[tuple[int, ...], ...] = ((1, 1, 1, 1), (1, -1, 1, -1), (1, 1, -1, -1), (1, -1, -1, 1))
UNITS: dict[str, str] = {"bounce": "N/m", "roll": "N m/rad", "pitch": "N m/rad",
                         "warp": "N m/rad"}
COORDINATE_UNITS: dict[str, str] = {"bounce": "m", "roll": "rad", "pitch": "rad", "warp": "rad"}
FORCE_UNITS: dict[str, str] = {"bounce": "N", "roll": "N m", "pitch": "N m", "warp": "N m"}


def bounce_vectors():
    """(deflection per unit bounce (m/m), force weights) for the bounce mode."""
    return (1, 1, 1, 1), (1, 1, 1, 1)


def roll_vectors(w_f, w_r):
    """Strut deflections and moment arms of the roll mode (thesis eq 3.2).

    Parameters
    ----------
    w_f, w_r : float or sympy.Expr
        Front and rear track widths (m).

    Returns
    -------
    (tuple, tuple)
        Deflection per unit roll angle (m/rad) and moment arms (m), corners FL, FR, RL, RR.
    """
    u = (w_f / 2, -w_f / 2, w_r / 2, -w_r / 2)
    return u, u


def pitch_vectors(l_f, l_r):
    """Strut deflections and moment arms of the pitch mode (thesis eq 3.3).

    Parameters
    ----------
    l_f, l_r : float or sympy.Expr
        Distances of the front and rear axles from the centre of gravity (m).

    Returns
    -------
    (tuple, tuple)
        Deflection per unit pitch angle (m/rad) and moment arms about the CG (m).
    """
    half = (l_f + l_r) / 2
    return (half, half, -half, -half), (l_f, l_f, -l_r, -l_r)


def axle_roll_vectors(w_f, w_r):
    """Strut deflections per unit roll angle of each axle, for the warp mode (eq 3.4).

    Parameters
    ----------
    w_f, w_r : float or sympy.Expr
        Front and rear track widths (m).

    Returns
    -------
    (tuple, tuple)
        Deflection per unit front-axle and per unit rear-axle roll angle (m/rad).
    """
    return (w_f / 2, -w_f / 2, 0, 0), (0, 0, w_r / 2, -w_r / 2)
