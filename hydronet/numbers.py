"""Numbers that may carry a complex-step tangent.

Sensitivities differentiate the numeric layers by the complex step: a parameter
``p + i h`` with a tiny ``h`` gives ``df/dp = Im f(p + i h) / h``, exact to rounding, for
every function built from analytic operations. The working point, the parameter values and
the coupler therefore keep a complex dtype where one enters, instead of casting to float.

Stage: foundation.
"""
from __future__ import annotations

import numpy as np


def as_number(value) -> np.ndarray:
    """``value`` as a float array, or a complex one when it is complex.

    Parameters
    ----------
    value : float, complex or array_like

    Returns
    -------
    ndarray
        Float, unless ``value`` is complex (a complex-step tangent), then complex.
    """
    return np.asarray(value) if np.iscomplexobj(value) else np.asarray(value, float)


def dtype_of(*values) -> type:
    """``complex`` when any of ``values`` is complex (carries a tangent), else ``float``.

    Parameters
    ----------
    *values : float, complex or array_like

    Returns
    -------
    type
    """
    return complex if any(np.iscomplexobj(v) for v in values) else float


def interp(x, xp, fp):
    """``numpy.interp`` (ends held) that carries a complex-step tangent of ``x``.

    Parameters
    ----------
    x : float or array_like
        Where to interpolate (its real part picks the segment).
    xp : array_like
        Increasing knots.
    fp : array_like
        Values at the knots.

    Returns
    -------
    ndarray
        ``fp`` interpolated linearly at ``x`` (complex when ``x`` is).
    """
    x = as_number(x)
    xp, fp = np.asarray(xp, float), np.asarray(fp, float)
    if not np.iscomplexobj(x):
        return np.interp(x, xp, fp)
    xr = np.real(x)
    i = np.clip(np.searchsorted(xp, xr, side="right") - 1, 0, len(xp) - 2)
    inside = fp[i] + (fp[i + 1] - fp[i]) / (xp[i + 1] - xp[i]) * (x - xp[i])
    return np.where(xr < xp[0], fp[0], np.where(xr > xp[-1], fp[-1], inside))


def signed_square(x):
    """``x |x|``, analytic where ``x`` carries a complex-step tangent.

    Parameters
    ----------
    x : float or array_like

    Returns
    -------
    ndarray
    """
    x = as_number(x)
    return x * np.where(np.real(x) < 0, -x, x)


def signed_root(x):
    """``sign(x) sqrt(|x|)``, the inverse of :func:`signed_square`, analytic where ``x``
    carries a complex-step tangent (away from zero).

    Parameters
    ----------
    x : float or array_like

    Returns
    -------
    ndarray
    """
    x = as_number(x)
    sign = np.sign(np.real(x))
    return sign * np.sqrt(sign * x)
