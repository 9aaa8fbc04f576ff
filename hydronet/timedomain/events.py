"""What happened in a run: the outcomes (lift-off, spin-out, rest, rollover), their
thresholds from the vehicle, and the faults the samples show (a net's gas empty or its oil
cavitating, a pressure out of range), each worded with the component and the time.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.timedomain.network import VAPOUR
from hydronet.timedomain.vehicle14 import FourteenDOF

OUTCOMES = {
    "lift-off": "wheel lift-off at t = {t} s",
    "spun out": "spun out at t = {t} s",
    "rest": "came to rest at t = {t} s",
    "rollover": "rollover at t = {t} s",
}
"""What can happen to the car (the run goes on after ``lift-off`` and ``spun out``, and ends
at ``rest`` and ``rollover``):

- ``lift-off``: a tyre's normal load reaches zero;
- ``spun out``: the body sideslip ``atan(v / u)`` exceeds :func:`spin_sideslip`, twice the
  slip angle at which the tyre's lateral force peaks at the mean static load (both axles are
  then past their peak and cannot restore the yaw);
- ``rest``: the speed falls through 0.5 m/s (or half a slower entry speed);
- ``rollover``: the body roll exceeds the static stability angle ``atan(T / 2 h)`` (track
  ``T`` the mean of front and rear, ``h`` the CG height), a whole-vehicle tip angle the body's
  roll about its roll axis reaches only when the car is going over: a late, conservative
  trigger.
"""


def spin_sideslip(vehicle: FourteenDOF) -> float:
    """Body sideslip (rad) beyond which a run counts as spun out (see :data:`OUTCOMES`).

    Parameters
    ----------
    vehicle : FourteenDOF

    Returns
    -------
    float
        Twice the slip angle of the tyre's peak lateral force at the mean static corner load
        (rad); about 19 degrees for the shipped tyre.
    """
    fz = float(np.mean(vehicle.fz_static))
    key = (id(vehicle.tyre), fz)   # the tyre kept beside its value: its id is not reused
    if key not in _SPIN or _SPIN[key][0] is not vehicle.tyre:
        if len(_SPIN) > 256:   # bounded: a sweep over masses makes a new load per design
            _SPIN.clear()
        alpha = np.radians(np.linspace(0.05, 45.0, 9000))
        _SPIN[key] = (vehicle.tyre, float(2 * alpha[np.argmax(vehicle.tyre.pure_fy(alpha, fz))]))
    return _SPIN[key][1]


_SPIN: dict = {}
"""spin_sideslip's values by tyre and load (the designs of a sweep share them)."""


def rollover_angle(vehicle: FourteenDOF) -> float:
    """Body roll (rad) beyond which a run counts as rolled over: ``atan(T / 2 h)``.

    Parameters
    ----------
    vehicle : FourteenDOF

    Returns
    -------
    float
    """
    v = vehicle.vehicle
    return float(np.arctan((v.track_front + v.track_rear) / 4 / v.cg_height))


def _events(vehicle: FourteenDOF, time: np.ndarray, states: np.ndarray, outputs: dict,
            stop: tuple | None) -> list:
    """The outcomes of a finished run in time order (``stop``: the event that ended it)."""
    from hydronet.timedomain.vehicle14 import BODY
    events = []
    if len(time) > 1:
        lifted = np.flatnonzero((outputs["tyre_load"] <= 0).any(axis=1))
        if len(lifted):
            events.append(("lift-off", float(time[lifted[0]])))
        u, v = states[:, BODY.index("u")], states[:, BODY.index("v")]
        moving = np.hypot(u, v) > 1.0
        beta = np.abs(np.arctan2(v, np.abs(u)))
        spun = np.flatnonzero(moving & (beta > spin_sideslip(vehicle)))
        if len(spun):
            events.append(("spun out", float(time[spun[0]])))
    if stop is not None:
        events.append(stop)
    return sorted(events, key=lambda e: e[1])


def outcome_text(events: list) -> str:
    """``completed``, or the outcomes in words: ``spun out at t = 4.05 s; ...``.

    Parameters
    ----------
    events : list of (str, float)
        Kinds of :data:`OUTCOMES` and times (s).

    Returns
    -------
    str
    """
    if not events:
        return "completed"
    return "; ".join(OUTCOMES[kind].format(t=f"{te:.4g}") for kind, te in events)


def _first_unphysical(vehicle: FourteenDOF, t: np.ndarray, y: np.ndarray, rest: float = 0.5):
    """``(k, message, fault)`` for the first sample ``k`` of a segment (``t[0]`` its accepted
    start) where the vehicle has come to rest (an outcome, ``fault`` False), a net's gas has
    run out or its oil cavitates, or a pressure rose beyond the physical range (faults);
    ``(None, "ok", False)`` if there is none. The time of the
    event is interpolated between samples. At rest means the speed falling through ``rest``
    (0.5 m/s, or half a slower entry speed: the slips need the vehicle moving)."""
    net = vehicle.network
    checks = [(np.hypot(y[:, 3], y[:, 4]) - rest, "came to rest at t = {t} s", False),
              (rollover_angle(vehicle) - np.abs(y[:, 8]), "rollover at t = {t} s", False)]
    for k, i in enumerate(net.compliant):
        names = ", ".join(g[0] for g in net.gases[i])
        floor = min(g[1] for g in net.gases[i]) if names else 2 * VAPOUR
        message = (f"accumulator {names} on net {net.names[i]} empties at t = {{t}} s"
                   if names else f"net {net.names[i]} reaches vapour pressure at t = {{t}} s")
        checks.append((y[:, 24 + k] - floor, message, True))
        ceiling = 1e3 * max(net.p_static[i], 1e5)
        checks.append((ceiling - y[:, 24 + k], f"net {net.names[i]}: pressure above {ceiling:.3g}"
                       " Pa at t = {t} s (gas compressed to nothing)", True))
    first, status, fault = None, "ok", False
    for c, (margin, message, is_fault) in enumerate(checks):
        below = margin[1:] < 0
        if c == 0:  # at rest: only a crossing from moving (a slow rig run starts below it)
            below &= margin[:-1] >= 0
        bad = np.flatnonzero(below)
        if len(bad) and (first is None or bad[0] + 1 < first):
            k = bad[0] + 1
            a, b = margin[k - 1], margin[k]
            te = t[k - 1] + (t[k] - t[k - 1]) * a / (a - b) if a != b else t[k]
            first, status, fault = k, message.format(t=f"{te:.4g}"), is_fault
    return first, status, fault


def _likely_cause(vehicle: FourteenDOF, t: float, y: np.ndarray, dydt: np.ndarray,
                  dt: float) -> str:
    """Name the net closest to emptying its accumulators (or cavitating) after the
    integrator's last good sample: within 5 % of its floor, or reaching it within two output
    intervals at the rate there."""
    net = vehicle.network
    best, cause = 0.05, ""
    for k, i in enumerate(net.compliant):
        floor = min(g[1] for g in net.gases[i]) if net.gases[i] else 2 * VAPOUR
        margin, rate = y[24 + k] - floor, dydt[24 + k]
        closeness = min(margin / floor, margin / (-rate * 2 * dt) * 0.05 if rate < 0 else np.inf)
        if closeness < best:
            best = closeness
            names = ", ".join(g[0] for g in net.gases[i])
            cause = (f"; accumulator {names} on net {net.names[i]} is nearly empty"
                     if names else f"; net {net.names[i]} is near vapour pressure") + \
                f" ({y[24 + k]:.4g} Pa against {floor:.4g} Pa)"
    return cause
