"""Ride comfort to ISO 2631-1 (1997): the frequency weightings, weighted RMS values, the
vibration dose value and the point vibration total value, with the weightings applied
causally in time as the standard's filters.

Analogue weightings (ISO 2631-1 Annex A, parameters as ISO 8041 tabulates them). Each is the
product of second-order sections in ``s = j 2 pi f``:

- band limit, Butterworth (Q = 1/sqrt 2) high pass at f1 and low pass at f2:
  ``s^2 / (s^2 + sqrt2 w1 s + w1^2)`` and ``w2^2 / (s^2 + sqrt2 w2 s + w2^2)``;
- acceleration-velocity transition ``(1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)`` (numerator 1
  where f3 is infinite, the whole section absent where f4 is);
- upward step ``(1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) (w5/w6)^2``
  (absent where f5 and f6 are infinite).

====  =====  =====  =====  =====  ====  ======  ====  =====  ====
      f1 Hz  f2 Hz  f3 Hz  f4 Hz  Q4    f5 Hz   Q5    f6 Hz  Q6
====  =====  =====  =====  =====  ====  ======  ====  =====  ====
Wk    0.4    100    12.5   12.5   0.63  2.37    0.91  3.35   0.91
Wd    0.4    100    2.0    2.0    0.63  -       -     -      -
Wc    0.4    100    8.0    8.0    0.63  -       -     -      -
We    0.4    100    1.0    1.0    0.63  -       -     -      -
Wj    0.4    100    -      -      -     3.75    0.91  5.32   0.91
Wf    0.08   0.63   -      0.25   0.86  0.0625  0.80  0.10   0.80
====  =====  =====  =====  =====  ====  ======  ====  =====  ====

The analogue ``|W(f)|`` rounds to the standard's Tables 3 and 4 at every one-third-octave
centre (``tests/data/iso2631_weighting_factors.csv``, two misprints noted there).

Discretisation (:func:`weighting_sos`): each analogue section becomes one digital
second-order section. Its poles are mapped exactly, ``z = exp(p dt)`` (impulse invariance of
the poles: stable and exact for any corner frequency, including a band limit f2 = 100 Hz at or
above the Nyquist frequency of the 5-10 ms records hydronet writes). Its zeros are chosen so
that the digital magnitude matches the analogue one (Vicanek, "Matched second order digital
filters", 2016): a double zero at z = 1 and the gain at Nyquist for the high pass; for the
other sections the DC gain exactly and ``|H|^2``, which is linear in three numerator
parameters, fitted by relative least squares from far below the section's corner to 0.6 of
the Nyquist frequency, then factored into minimum-phase zeros. The bilinear transform is not
used: it maps the analogue's infinite band onto 0..Nyquist, so a 100 Hz band limit cannot be
pre-warped at dt >= 5 ms, and the transition's 1/f fall is compressed near Nyquist (17 % too
low at 25 Hz with dt = 10 ms for a section pre-warped at its 12.5 Hz corner). Measured: the
digital ``|W|`` is within 0.4 % of the analogue's up to half the Nyquist frequency for every
weighting and dt 0.5-20 ms (tests/test_comfort.py).

Applying it (:func:`weighted_signal`): causal, in time, as ``scipy.signal.sosfilt`` would
apply the sections, computed as the record's exact convolution with the filter's impulse
response (the sections run once on an impulse, cached per weighting, step and length; the
convolution by FFT, so a batch of records costs one transform and a time-domain run does not
import ``scipy.signal``, about a second); the filter
starts in the steady state of the record's first sample (as if the record had held that value
before it began), so a constant offset gives no transient and a record starting at rest starts
the filter at rest. Weighted RMS, vibration dose value ``(integral a_w^4 dt)^(1/4)``
(m/s^1.75) and the maximum transient vibration value all use this causal signal.

The point vibration total value combines the weighted RMS values of the axes,
``a_v = sqrt(sum (k_i a_wi)^2)``, with the multipliers of :data:`COMFORT_MULTIPLIERS`
(comfort, seated, seat surface: 1 for x, y and z; 0.63, 0.4 and 0.2 m/rad for roll, pitch
and yaw).

Stage: ride; may import hydronet.linear and the stages below.
"""
from __future__ import annotations

import warnings
from functools import lru_cache

import numpy as np

from hydronet.errors import SamplingWarning

WEIGHTINGS = {
    "Wk": {"f1": 0.4, "f2": 100.0, "f3": 12.5, "f4": 12.5, "q4": 0.63, "f5": 2.37, "q5": 0.91,
           "f6": 3.35, "q6": 0.91},
    "Wd": {"f1": 0.4, "f2": 100.0, "f3": 2.0, "f4": 2.0, "q4": 0.63},
    "Wc": {"f1": 0.4, "f2": 100.0, "f3": 8.0, "f4": 8.0, "q4": 0.63},
    "We": {"f1": 0.4, "f2": 100.0, "f3": 1.0, "f4": 1.0, "q4": 0.63},
    "Wj": {"f1": 0.4, "f2": 100.0, "f5": 3.75, "q5": 0.91, "f6": 5.32, "q6": 0.91},
    "Wf": {"f1": 0.08, "f2": 0.63, "f4": 0.25, "q4": 0.86, "f5": 0.0625, "q5": 0.80,
           "f6": 0.1, "q6": 0.80},
}
"""ISO 2631-1 Annex A parameters (Hz, dimensionless Q) of each weighting; a missing ``f3``
is infinite, a missing ``f4`` or ``f5``/``f6`` removes that section."""
COMFORT_MULTIPLIERS = {"x": 1.0, "y": 1.0, "z": 1.0, "roll": 0.63, "pitch": 0.4, "yaw": 0.2}
"""ISO 2631-1 axis multipliers for comfort at the seat surface (rotations in m/rad)."""
AXIS_WEIGHTING = {"x": "Wd", "y": "Wd", "z": "Wk", "roll": "We", "pitch": "We", "yaw": "We"}
"""The weighting of each axis."""
Q12 = 1 / np.sqrt(2)
"""Quality factor of the Butterworth band limits."""
FIT_TOP = 0.6
"""Top of the band (fraction of the Nyquist frequency) over which a section's zeros are fitted."""
RESOLVED = 4.0
"""Multiple of the transition corner f4 that a record's band must reach
(:func:`resolved_band`)."""


def _check(kind: str) -> dict:
    if kind not in WEIGHTINGS:
        raise ValueError(f"unknown weighting {kind!r}; use one of {', '.join(WEIGHTINGS)}")
    return WEIGHTINGS[kind]


def _sections(kind: str) -> list[tuple[str, np.ndarray, np.ndarray, float]]:
    """(name, numerator, denominator, corner in rad/s) of each analogue section, polynomials
    in s, highest power first."""
    p = _check(kind)
    w1, w2 = 2 * np.pi * p["f1"], 2 * np.pi * p["f2"]
    out = [("high pass", np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / Q12, w1**2]), w1),
           ("low pass", np.array([0.0, 0.0, w2**2]), np.array([1.0, w2 / Q12, w2**2]), w2)]
    if "f4" in p:
        w4 = 2 * np.pi * p["f4"]
        b1 = w4**2 / (2 * np.pi * p["f3"]) if "f3" in p else 0.0
        out.append(("transition", np.array([0.0, b1, w4**2]),
                    np.array([1.0, w4 / p["q4"], w4**2]), w4))
    if "f5" in p:
        w5, w6 = 2 * np.pi * p["f5"], 2 * np.pi * p["f6"]
        out.append(("step", np.array([1.0, w5 / p["q5"], w5**2]),
                    np.array([1.0, w6 / p["q6"], w6**2]), w6))
    return out


def weighting(kind: str, frequency_hz) -> np.ndarray:
    """Complex analogue ISO 2631-1 weighting ``W(j 2 pi f)`` of ``kind``.

    Parameters
    ----------
    kind : {"Wk", "Wd", "Wc", "We", "Wj", "Wf"}
        Vertical (``Wk``), horizontal (``Wd``), seat-back (``Wc``), rotational (``We``),
        recumbent head (``Wj``) or motion-sickness (``Wf``) weighting.
    frequency_hz : array_like
        Frequencies (Hz).

    Returns
    -------
    ndarray, complex
        Weighting of acceleration at each frequency (dimensionless), band limits included.

    Raises
    ------
    ValueError
        For an unknown ``kind``.
    """
    s = 2j * np.pi * np.asarray(frequency_hz, float)
    h = np.ones_like(s)
    for _, b, a, _ in _sections(kind):
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return h


def resolved_band(kind: str) -> float:
    """The frequency (Hz) up to which a record must hold a weighting's content: four times
    the acceleration-velocity transition's corner f4 (where the transition has fallen to a
    quarter of its plateau) or the band limit f2, whichever is lower (50 Hz for Wk, 8 Hz for
    Wd, 4 Hz for We, 100 Hz for Wj).

    Parameters
    ----------
    kind : {"Wk", "Wd", "Wc", "We", "Wj", "Wf"}
        The weighting.

    Returns
    -------
    float
        Frequency (Hz).
    """
    p = _check(kind)
    return min(RESOLVED * p.get("f4", np.inf), p["f2"])


def _matched_section(name: str, b: np.ndarray, a: np.ndarray, corner: float,
                     dt: float) -> np.ndarray:
    """One digital second-order section ``[b0, b1, b2, 1, a1, a2]`` of an analogue one: poles
    ``exp(p dt)``, zeros matching the magnitude (see the module docstring)."""
    az = np.real(np.poly(np.exp(np.roots(a) * dt)))

    def analogue2(w):  # |H(j w / dt)|^2 |D(e^{jw})|^2, the target |N(e^{jw})|^2
        s = 1j * np.asarray(w, float) / dt
        d = az[0] + az[1] * np.exp(-1j * w) + az[2] * np.exp(-2j * w)
        return np.abs(np.polyval(b, s) / np.polyval(a, s)) ** 2 * np.abs(d) ** 2

    if name == "high pass":  # (1 - 1/z)^2 keeps the analogue's s^2 at low frequency
        return np.r_[np.sqrt(analogue2(np.pi)) / 4 * np.array([1.0, -2.0, 1.0]), az]
    # |N|^2 = A0 cos^2(w/2) + A1 sin^2(w/2) + A2 sin^2(w); A0 from DC, A1, A2 fitted
    w = np.geomspace(min(1e-3 * np.pi, 0.05 * corner * dt), FIT_TOP * np.pi, 400)
    target = analogue2(w)
    p1 = np.sin(w / 2) ** 2
    a0 = float(analogue2(0.0))
    m = np.c_[p1, np.sin(w) ** 2] / target[:, None]
    a1, a2 = np.linalg.lstsq(m, 1 - a0 * (1 - p1) / target, rcond=None)[0]
    r0, r1 = np.sqrt(a0), np.sqrt(max(a1, 0.0))
    half_sum, b1 = (r0 + r1) / 2, (r0 - r1) / 2  # b0 + b2 and b1
    b0 = (half_sum + np.sqrt(max(half_sum**2 + a2, 0.0))) / 2  # |b0| >= |b2|: minimum phase
    return np.r_[b0, b1, -a2 / (4 * b0), az]


@lru_cache(maxsize=64)
def _sos(kind: str, dt: float) -> np.ndarray:
    return np.array([_matched_section(*sec, dt) for sec in _sections(kind)])


def weighting_sos(kind: str, dt: float) -> np.ndarray:
    """The digital ISO 2631-1 weighting filter of ``kind`` for samples ``dt`` apart, as
    second-order sections for ``scipy.signal.sosfilt`` (discretisation in the module
    docstring).

    Parameters
    ----------
    kind : {"Wk", "Wd", "Wc", "We", "Wj", "Wf"}
        The weighting.
    dt : float
        Sample interval (s).

    Returns
    -------
    ndarray (sections, 6)
        ``[b0, b1, b2, 1, a1, a2]`` per section (a copy: the design is cached).

    Raises
    ------
    ValueError
        For an unknown ``kind``, a ``dt`` that is not a positive finite number, or a Nyquist
        frequency ``1 / (2 dt)`` at or below the weighting's high-pass band limit f1 (the
        sampled band would lie below the weighting's pass band).

    Warns
    -----
    SamplingWarning
        Where the Nyquist frequency is below :func:`resolved_band` (50 Hz, dt = 10 ms, for
        Wk): the record cannot hold frequencies where the weighting is still above about a
        quarter of its plateau. The filter is
        still returned, exact in its magnitude within its stated accuracy for what the record
        holds. A band limit f2 above the Nyquist frequency needs no clamping (its poles are
        mapped exactly); it is not warned about.
    """
    p = _check(kind)
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"sample interval dt = {dt!r} s: give a positive finite value")
    nyquist = 0.5 / dt
    if nyquist <= p["f1"]:
        raise ValueError(f"dt = {dt:g} s samples up to {nyquist:g} Hz (Nyquist), below the "
                         f"{kind} weighting's {p['f1']:g} Hz band limit; sample faster")
    need = resolved_band(kind)
    if nyquist < need * (1 - 1e-9):
        warnings.warn(SamplingWarning(
            f"dt = {dt:g} s samples up to {nyquist:g} Hz (Nyquist), below the {need:g} Hz "
            f"up to which the {kind} weighting needs the record: its weighted values miss "
            "what the record cannot hold"), stacklevel=3)
    return _sos(kind, float(dt)).copy()


def weighted_signal(acceleration, dt: float, kind: str = "Wk") -> np.ndarray:
    """The frequency-weighted acceleration history, filtered causally in time.

    The filter of :func:`weighting_sos` starts in the steady state of the first sample (a
    record that starts at rest starts it at rest; a constant offset gives no transient).

    Parameters
    ----------
    acceleration : array_like
        Samples (m/s^2 or rad/s^2), time along the last axis.
    dt : float
        Sample interval (s).
    kind : {"Wk", "Wd", "Wc", "We", "Wj", "Wf"}
        The ISO 2631-1 weighting (see :func:`weighting`).

    Returns
    -------
    ndarray
        Same shape and unit.
    """
    a = np.asarray(acceleration, float)
    sos = weighting_sos(kind, dt)   # checks kind and dt (and warns of a coarse dt)
    n = a.shape[-1]
    if n == 0:
        return a.copy()
    h, gain = _impulse(kind, float(dt), n), float(np.prod(_dc_gains(sos)))
    rows = a.reshape(-1, n)
    out = np.empty_like(rows)
    size = _fast_length(2 * n - 1)   # the linear convolution, without wrap-around
    spectrum_h = np.fft.rfft(h, size)
    step = max(1, (1 << 24) // size)   # rows per transform: about 256 MB of spectra at most
    for at in range(0, len(rows), step):
        block = rows[at:at + step]
        first = block[:, :1]
        y = np.fft.irfft(np.fft.rfft(block - first, size) * spectrum_h, size)[:, :n]
        out[at:at + step] = y + gain * first
    for r in np.flatnonzero(~np.isfinite(rows).all(axis=1)):   # causal up to a NaN or inf
        out[r] = _recursion(sos, rows[r])
    return out.reshape(a.shape)


def _fast_length(n: int) -> int:
    """The least length >= n whose prime factors are 2, 3 and 5 (fast for numpy's FFT)."""
    best = 1 << (n - 1).bit_length()
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            k = p35
            while k < n:
                k *= 2
            best = min(best, k)
            p35 *= 3
        p5 *= 5
    return best


def _dc_gains(sos: np.ndarray) -> np.ndarray:
    """Each section's gain at zero frequency, ``(b0 + b1 + b2) / (1 + a1 + a2)``."""
    return sos[:, :3].sum(axis=1) / sos[:, 3:].sum(axis=1)


def _recursion(sos: np.ndarray, record: np.ndarray, rest: bool = False) -> np.ndarray:
    """The sections run over one record in transposed direct form II (``y = b0 x + z1``,
    ``z1 <- b1 x - a1 y + z2``, ``z2 <- b2 x - a2 y``), from rest (``rest``, or a first
    sample that is not finite) or else from the steady state of the first sample."""
    signal = record.tolist()
    x0 = signal[0] if np.isfinite(signal[0]) and not rest else 0.0
    scale = 1.0
    for b0, b1, b2, _, a1, a2 in sos.tolist():
        gain = (b0 + b1 + b2) / (1.0 + a1 + a2)
        z2 = (b2 - a2 * gain) * scale * x0
        z1 = (b1 - a1 * gain) * scale * x0 + z2
        scale *= gain
        for k, x in enumerate(signal):
            y = b0 * x + z1
            z1 = b1 * x - a1 * y + z2
            z2 = b2 * x - a2 * y
            signal[k] = y
    return np.array(signal)


_IMPULSES: dict[tuple[str, float], np.ndarray] = {}


def _impulse(kind: str, dt: float, n: int) -> np.ndarray:
    """The first ``n`` samples of the weighting filter's impulse response (read-only): the
    filter's output over a record of ``n`` samples is its convolution with this, exactly (no
    truncation: sample ``k`` needs ``h[0..k]``). One array per weighting and step, grown as
    longer records come."""
    key = (kind, dt)
    h = _IMPULSES.get(key)
    if h is None or len(h) < n:
        impulse = np.zeros(max(n, 2 * len(h) if h is not None else n))
        impulse[0] = 1.0
        h = _recursion(_sos(kind, dt), impulse, rest=True)
        h.flags.writeable = False
        _IMPULSES[key] = h
    return h[:n]


def weighted_rms(acceleration, dt: float, kind: str = "Wk"):
    """ISO 2631-1 frequency-weighted RMS acceleration of sampled signals along the last axis
    (weighted causally, :func:`weighted_signal`); a float for one record, an array for a batch.

    Parameters
    ----------
    acceleration : array_like
        Acceleration samples (m/s^2, or rad/s^2 for a rotation), time along the last axis.
    dt : float
        Sample interval (s).
    kind : {"Wk", "Wd", "Wc", "We", "Wj", "Wf"}
        The ISO 2631-1 weighting (see :func:`weighting`).

    Returns
    -------
    float or ndarray
        Weighted RMS acceleration (m/s^2 or rad/s^2), with the shape of ``acceleration`` less
        its last axis.
    """
    rms = np.sqrt(np.mean(weighted_signal(acceleration, dt, kind) ** 2, axis=-1))
    return float(rms) if rms.ndim == 0 else rms


def vibration_dose_value(acceleration, dt: float, kind: str = "Wk"):
    """ISO 2631-1 vibration dose value ``(integral a_w^4 dt)^(1/4)`` of the causally weighted
    signal (:func:`weighted_signal`), the integral a sum of samples times ``dt``.

    Parameters
    ----------
    acceleration : array_like
        Samples (m/s^2, or rad/s^2 for a rotation), time along the last axis.
    dt : float
        Sample interval (s).
    kind : {"Wk", "Wd", "Wc", "We", "Wj", "Wf"}
        The ISO 2631-1 weighting (see :func:`weighting`).

    Returns
    -------
    float or ndarray
        m/s^1.75 (rad/s^1.75 for a rotation).
    """
    vdv = np.sum(weighted_signal(acceleration, dt, kind) ** 4 * dt, axis=-1) ** 0.25
    return float(vdv) if np.ndim(vdv) == 0 else vdv


def maximum_transient_vibration_value(acceleration, dt: float, kind: str = "Wk",
                                      tau: float = 1.0):
    """ISO 2631-1 (6.3.1) maximum transient vibration value: the largest running RMS
    ``(1/tau integral_{t - tau}^{t} a_w^2 dt)^(1/2)`` of the causally weighted signal, by
    linear integration over the last ``tau`` seconds (the signal taken as zero before the
    record began, as the filter is).

    Parameters
    ----------
    acceleration : array_like
        Samples (m/s^2, or rad/s^2 for a rotation), time along the last axis.
    dt : float
        Sample interval (s).
    kind : {"Wk", "Wd", "Wc", "We", "Wj", "Wf"}
        The ISO 2631-1 weighting (see :func:`weighting`).
    tau : float
        Integration time (s); the standard recommends 1 s.

    Returns
    -------
    float or ndarray
        m/s^2 (rad/s^2 for a rotation).

    Raises
    ------
    ValueError
        For ``tau`` shorter than one sample.
    """
    if not (np.isfinite(tau) and tau >= dt):
        raise ValueError(f"integration time tau = {tau!r} s: give at least one sample, "
                         f"{dt:g} s")
    a2 = weighted_signal(acceleration, dt, kind) ** 2
    n = max(1, round(tau / dt))
    c = np.cumsum(a2, axis=-1)
    lagged = np.zeros_like(c)
    lagged[..., n:] = c[..., :-n]
    mtvv = np.sqrt(np.max((c - lagged) / n, axis=-1))
    return float(mtvv) if np.ndim(mtvv) == 0 else mtvv


def point_vibration_total(weighted: dict) -> float:
    """ISO 2631-1 point vibration total value ``sqrt(sum (k_i a_wi)^2)`` (comfort multipliers).

    Parameters
    ----------
    weighted : dict
        Axis (keys of :data:`COMFORT_MULTIPLIERS`) -> its weighted RMS (m/s^2 or rad/s^2).

    Returns
    -------
    float or ndarray
        m/s^2.
    """
    return np.sqrt(sum((COMFORT_MULTIPLIERS[axis] * np.asarray(a)) ** 2
                       for axis, a in weighted.items()))
