"""Ride comfort to ISO 2631-1 (1997): frequency weightings Wk (vertical) and Wd (horizontal).

Each weighting is the product of a band limit (high pass at f1 = 0.4 Hz, low pass at
f2 = 100 Hz, both Butterworth, Q = 1/sqrt 2), an acceleration-velocity transition
``(1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)`` and, for Wk, an upward step
``(1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) (w5/w6)^2``:

====  =====  =====  ====  =====  ====  =====  ====
      f3 Hz  f4 Hz  Q4    f5 Hz  Q5    f6 Hz  Q6
====  =====  =====  ====  =====  ====  =====  ====
Wk    12.5   12.5   0.63  2.37   0.91  3.35   0.91
Wd    2.0    2.0    0.63  -      -     -      -
====  =====  =====  ====  =====  ====  =====  ====

Stage: ride; may import hydronet.linear and the stages below.
"""
from __future__ import annotations

import numpy as np

WEIGHTINGS = {
    "Wk": {"f3": 12.5, "f4": 12.5, "q4": 0.63, "f5": 2.37, "q5": 0.91, "f6": 3.35, "q6": 0.91},
    "Wd": {"f3": 2.0, "f4": 2.0, "q4": 0.63},
}
F1, F2, Q12 = 0.4, 100.0, 1 / np.sqrt(2)


def weighting(kind: str, frequency_hz) -> np.ndarray:
    """Complex ISO 2631-1 weighting ``W(j 2 pi f)`` of ``kind`` (``"Wk"`` or ``"Wd"``).

    Parameters
    ----------
    kind : {"Wk", "Wd"}
        Vertical (``Wk``) or horizontal (``Wd``) whole-body weighting.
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
    if kind not in WEIGHTINGS:
        raise ValueError(f"unknown weighting {kind!r}; use one of {', '.join(WEIGHTINGS)}")
    p = WEIGHTINGS[kind]
    s = 2j * np.pi * np.asarray(frequency_hz, float)
    w1, w2 = 2 * np.pi * F1, 2 * np.pi * F2
    h = s**2 / (s**2 + w1 * s / Q12 + w1**2) * w2**2 / (s**2 + w2 * s / Q12 + w2**2)
    w3, w4 = 2 * np.pi * p["f3"], 2 * np.pi * p["f4"]
    h = h * (1 + s / w3) / (1 + s / (p["q4"] * w4) + s**2 / w4**2)
    if "f5" in p:
        w5, w6 = 2 * np.pi * p["f5"], 2 * np.pi * p["f6"]
        h = h * (1 + s / (p["q5"] * w5) + s**2 / w5**2) / (
            1 + s / (p["q6"] * w6) + s**2 / w6**2) * (w5 / w6) ** 2
    return h


def weighted_rms(acceleration, dt: float, kind: str = "Wk"):
    """Frequency-weighted RMS acceleration (m/s^2) of sampled signals along the last axis
    (each record's mean removed); a float for one record, an array for a batch.

    The weighting is applied in the frequency domain (exact for the sampled record).

    Parameters
    ----------
    acceleration : array_like
        Acceleration samples (m/s^2), time along the last axis.
    dt : float
        Sample interval (s).
    kind : {"Wk", "Wd"}
        The ISO 2631-1 weighting (see :func:`weighting`).

    Returns
    -------
    float or ndarray
        Weighted RMS acceleration (m/s^2), with the shape of ``acceleration`` less its last
        axis.
    """
    a = np.asarray(acceleration, float)
    a = a - a.mean(axis=-1, keepdims=True)
    spectrum = np.fft.rfft(a, axis=-1)
    f = np.fft.rfftfreq(a.shape[-1], dt)
    weighted = np.fft.irfft(spectrum * weighting(kind, f), n=a.shape[-1], axis=-1)
    rms = np.sqrt(np.mean(weighted**2, axis=-1))
    return float(rms) if rms.ndim == 0 else rms
