"""Road profiles: ISO 8608 random roads, bumps, warp inputs and profiles from CSV.

ISO 8608 gives the displacement PSD ``G_d(n) = G_d(n0) (n / n0)^-2`` with ``n0 = 0.1``
cycles/m and, for classes A to H, the geometric-mean ``G_d(n0) = 16e-6 * 4^k`` m^3
(k = 0 for A, ..., 7 for H). A profile is synthesised as a sum of cosines of random phase,
``z(x) = sum sqrt(2 G_d(n_i) dn) cos(2 pi n_i x + phi_i)``, seeded, so its variance is the
PSD's integral over the band exactly.

Left and right tracks are **coherent** by default: the isotropic road model of Dodds and
Robson ("The description of road surface roughness", J. Sound Vib. 31, 1973; Robson, "The
application of isotropy in road surface modelling", 1978) gives, for a profile PSD falling as
``n^-2`` (ISO 8608's slope), the coherence of two tracks ``B`` apart in closed form::

    rho(n) = x K_1(x),   x = 2 pi n B

(``K_1`` the modified Bessel function of the second kind): long waves are common to both
tracks, short ones independent. Each cosine of the right track is then ``rho`` times the left
one's plus ``sqrt(1 - rho^2)`` times an independent one, so both tracks keep the class's PSD and
their cross-spectrum is ``rho G_d``. ``identical`` and ``independent`` tracks, and a constant
correlation ``rho`` (``correlated``), remain for comparison.

Stage: ride; may import hydronet.linear and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CLASSES = "ABCDEFGH"
SIDES = ("left", "right", "both")
"""The tracks a bump may lie under."""
MIN_BUMP = 0.05
"""The shortest bump (m): five samples of the 0.01 m profile."""
MAX_ROAD_SAMPLES = 1_000_000
"""The most samples of one synthesised road."""
N0 = 0.1  # cycles/m
RUN_DX = 0.05
"""Sample spacing (m) of the road of a run (:func:`iso8608_run`)."""
RUN_MARGIN = 50.0
"""Road beyond the distance a run covers (m): the rear axle starts behind the front, and an
integrator may step past the end."""


def class_psd(road_class: str) -> float:
    """``G_d(n0)`` (m^3) of an ISO 8608 class, the geometric mean of its band.

    Parameters
    ----------
    road_class : str
        ``"A"`` to ``"H"`` (either case).

    Returns
    -------
    float
        Displacement PSD at ``n0 = 0.1`` cycles/m (m^3).

    Raises
    ------
    ValueError
        For any other class.
    """
    cls = road_class.upper()
    if len(cls) != 1 or cls not in CLASSES:
        raise ValueError(f"ISO 8608 road class must be one of {', '.join(CLASSES)}, "
                         f"not {road_class!r}")
    return 16e-6 * 4.0 ** CLASSES.index(cls)


@dataclass(frozen=True)
class Road:
    """Road height (m) under the left and right tracks as functions of distance (m).

    Attributes
    ----------
    distance : ndarray
        Increasing sample distances along the road (m).
    left, right : ndarray
        Height under the left and right tracks at each distance (m).
    name : str
        A description (class, bump size, file).
    """

    distance: np.ndarray
    left: np.ndarray
    right: np.ndarray
    name: str = ""

    def height(self, side: str, x) -> np.ndarray:
        """Height (m) under the ``"left"`` or ``"right"`` track at distances ``x`` (m).

        Parameters
        ----------
        side : {"left", "right"}
            The track.
        x : array_like
            Distances along the road (m).

        Returns
        -------
        ndarray
            Height (m), linearly interpolated; zero before and beyond the profile.
        """
        return np.interp(x, self.distance, getattr(self, side), left=0.0, right=0.0)

    def wheel_inputs(self, t, speed: float, wheelbase: float) -> np.ndarray:
        """Road height under FL, FR, RL, RR (m) at times ``t`` (s); rear wheels delayed by
        ``wheelbase / speed``. Shape ``(len(t), 4)``.

        Parameters
        ----------
        t : array_like
            Times (s); the front axle is at distance 0 at t = 0.
        speed : float
            Forward speed (m/s).
        wheelbase : float
            Front-to-rear axle distance (m).

        Returns
        -------
        ndarray (len(t), 4)
            Height under each wheel (m): left track for FL and RL, right for FR and RR.
        """
        x_front = speed * np.asarray(t, float)
        x_rear = x_front - wheelbase
        return np.stack([self.height("left", x_front), self.height("right", x_front),
                         self.height("left", x_rear), self.height("right", x_rear)], axis=-1)


TRACKS = ("coherent", "identical", "independent", "correlated")
"""Left-right track models of :func:`iso8608`."""


def isotropic_coherence(n, track_width: float) -> np.ndarray:
    """Coherence of two tracks ``track_width`` apart on an isotropic ``n^-2`` road.

    Parameters
    ----------
    n : array_like
        Spatial frequency (cycles/m).
    track_width : float
        Distance between the tracks (m).

    Returns
    -------
    ndarray
        ``x K_1(x)`` with ``x = 2 pi n B`` (dimensionless, 1 at ``n = 0``, falling to 0).
    """
    from scipy.special import k1
    x = 2 * np.pi * np.asarray(n, float) * track_width
    with np.errstate(invalid="ignore", over="ignore"):
        return np.where(x > 1e-12, x * k1(np.maximum(x, 1e-12)), 1.0)


def iso8608(road_class: str, length: float = 500.0, dx: float = 0.05, seed: int = 0,
            n_min: float = 0.011, n_max: float = 2.83, tracks: str = "coherent",
            rho: float = 0.0, waves: int = 2000, track_width: float = 1.5) -> Road:
    """An ISO 8608 random road of ``length`` m sampled every ``dx`` m.

    Parameters
    ----------
    road_class : str
        ``"A"`` to ``"H"``.
    length : float
        Road length (m).
    dx : float
        Sample spacing (m).
    seed : int
        Seed of the random phases (same seed, same road).
    n_min, n_max : float
        Spatial frequency band (cycles/m) of the synthesis (ISO 8608's 0.011-2.83).
    tracks : {"coherent", "identical", "independent", "correlated"}
        Right track with the isotropic coherence ``x K_1(x)`` to the left (see the module
        docstring), equal to it, independent of it, or ``rho`` left + ``sqrt(1 - rho^2)``
        independent at every frequency.
    rho : float
        Left-right correlation coefficient for ``tracks="correlated"`` (dimensionless,
        -1 to 1).
    waves : int
        Number of cosines, evenly spaced over ``n_min .. n_max``; the profile repeats every
        ``(waves - 1) / (n_max - n_min)`` m (709 m for the defaults).
    track_width : float
        Distance between the wheel tracks (m) of ``coherent`` tracks.

    Returns
    -------
    Road
        Heights (m) at distances ``0, dx, ..., length`` (m). The height at a distance does
        not depend on ``length``: a longer road of the same seed extends a shorter one.

    Raises
    ------
    ValueError
        For an unknown ``tracks``, a bad band or bad sampling.
    """
    if tracks not in TRACKS:
        raise ValueError(f"tracks must be one of {', '.join(TRACKS)}, not {tracks!r}")
    if not (np.isfinite(track_width) and 0.1 <= track_width <= 5.0):
        raise ValueError(f"track width {track_width!r} m: give 0.1 to 5 m")
    if not (0 < n_min < n_max and dx > 0 and length > dx):
        raise ValueError("need 0 < n_min < n_max, dx > 0 and length > dx")
    if length / dx > MAX_ROAD_SAMPLES:
        raise ValueError(f"a road of {length:g} m at {dx:g} m spacing is "
                         f"{length / dx:,.0f} samples; at most {MAX_ROAD_SAMPLES:,}")
    if not -1.0 <= rho <= 1.0:
        raise ValueError(f"rho {rho!r}: a correlation coefficient lies in [-1, 1]")
    rng = np.random.default_rng(seed)
    x = np.arange(0.0, length + dx / 2, dx)
    n = np.linspace(n_min, n_max, waves)
    amp = wave_amplitudes(road_class, n, n[1] - n[0])

    def track(amplitude, phase):
        out = np.empty_like(x)
        step = max(1, 4_000_000 // waves)  # bounded memory: rows of x at a time
        for k in range(0, len(x), step):
            xs = x[k:k + step, None]
            out[k:k + step] = (amplitude[None, :]
                               * np.cos(2 * np.pi * n[None, :] * xs + phase)).sum(1)
        return out

    left_phase = rng.uniform(0, 2 * np.pi, waves)
    left = track(amp, left_phase)
    name = f"ISO 8608 class {road_class.upper()}"
    if tracks == "identical":
        return Road(x, left, left, f"{name}, identical tracks")
    if tracks == "coherent":
        coh = isotropic_coherence(n, track_width)
        right = track(amp * coh, left_phase) + track(amp * np.sqrt(1 - coh**2),
                                                     rng.uniform(0, 2 * np.pi, waves))
        return Road(x, left, right, f"{name}, coherent tracks {track_width:g} m apart "
                    "(isotropic, Dodds and Robson 1973)")
    other = track(amp, rng.uniform(0, 2 * np.pi, waves))
    if tracks == "independent":
        return Road(x, left, other, f"{name}, independent tracks")
    return Road(x, left, rho * left + np.sqrt(1 - rho**2) * other,
                f"{name}, tracks correlated {rho:g}")


def wave_amplitudes(road_class: str, n, dn: float) -> np.ndarray:
    """Amplitudes (m) ``sqrt(2 G_d(n) dn)`` of cosines at spatial frequencies ``n`` spaced
    ``dn`` apart: the one discretisation of the ISO 8608 PSD that :func:`iso8608` and
    :func:`iso8608_batch` share.

    Parameters
    ----------
    road_class : str
        ``"A"`` to ``"H"``.
    n : array_like
        Spatial frequencies (cycles/m), positive.
    dn : float
        Their spacing (cycles/m).

    Returns
    -------
    ndarray
        Amplitude of each cosine (m).
    """
    return np.sqrt(2 * class_psd(road_class) * (np.asarray(n, float) / N0) ** -2 * dn)


def iso8608_run(road_class: str, duration: float, speed: float, seed: int = 0,
                tracks: str = "coherent", track_width: float = 1.5) -> Road:
    """The ISO 8608 road of a run of ``duration`` s at ``speed`` m/s: :func:`iso8608` of
    length ``speed * duration + RUN_MARGIN`` m sampled every :data:`RUN_DX` m, its other
    settings the defaults. The road ``hydronet simulate --road iso8608:CLASS,SEED,TRACKS``
    drives (with the mean of the vehicle's front and rear tracks as ``track_width``), and the
    report's.

    Parameters
    ----------
    road_class : str
        ``"A"`` to ``"H"``.
    duration : float
        Run time (s).
    speed : float
        Forward speed (m/s).
    seed : int
        Seed of the random phases.
    tracks : {"coherent", "identical", "independent", "correlated"}
        Left-right track model (see :func:`iso8608`; ``correlated`` with ``rho = 0``).
    track_width : float
        Distance between the wheel tracks (m) of ``coherent`` tracks.

    Returns
    -------
    Road
        Heights (m) at distances ``0, RUN_DX, ...`` (m).

    Raises
    ------
    ValueError
        As :func:`iso8608` (a road of more than :data:`MAX_ROAD_SAMPLES` samples).
    """
    return iso8608(road_class, length=speed * duration + RUN_MARGIN, dx=RUN_DX, seed=seed,
                   tracks=tracks, track_width=track_width)


def bump(height: float = 0.08, length: float = 0.5, start: float = 5.0, side: str = "left",
         total: float = 50.0, dx: float = 0.01) -> Road:
    """A (1 - cos) bump of ``height`` and ``length`` m at ``start`` m, under one side or both.

    Parameters
    ----------
    height : float
        Peak height of the bump (m).
    length : float
        Length of the bump along the road (m).
    start : float
        Distance where the bump begins (m).
    side : {"left", "right", "both"}
        Track(s) the bump lies under; the other track stays flat.
    total : float
        Road length (m).
    dx : float
        Sample spacing (m).

    Returns
    -------
    Road
        Heights (m) at distances ``0, dx, ..., total`` (m).
    """
    if total / dx > MAX_ROAD_SAMPLES:
        raise ValueError(f"a road of {total:g} m at {dx:g} m spacing is {total / dx:,.0f} "
                         f"samples; at most {MAX_ROAD_SAMPLES:,}")
    if side not in SIDES:
        raise ValueError(f"bump side {side!r}: use one of {', '.join(SIDES)}")
    if not (np.isfinite(height) and np.isfinite(length) and length >= MIN_BUMP):
        raise ValueError(f"bump of height {height!r} m and length {length!r} m: give finite "
                         f"values, a length of at least {MIN_BUMP} m")
    x = np.arange(0.0, total + dx / 2, dx)
    inside = (x >= start) & (x <= start + length)
    z = np.where(inside, height / 2 * (1 - np.cos(2 * np.pi * (x - start) / length)), 0.0)
    zero = np.zeros_like(z)
    left = z if side in ("left", "both") else zero
    right = z if side in ("right", "both") else zero
    return Road(x, left, right, f"{height:g} m bump ({side})")


def iso8608_batch(road_class: str, samples: int, dx: float, seeds, n_min: float = 0.011,
                  n_max: float = 2.83) -> np.ndarray:
    """Many ISO 8608 profiles at once (one per seed), ``(len(seeds), samples)`` m.

    The same PSD discretisation as :func:`iso8608` (:func:`wave_amplitudes`) with the waves
    on the FFT grid (``dn = 1 / (samples dx)``), summed by an inverse FFT: periodic over the
    record, variance equal to the PSD's integral over the band. Its waves are not those of
    :func:`iso8608` (whose ``waves`` are evenly spaced over the band), so its profile for a
    seed is a different realisation of the same road class, not the same road: it is the
    linear batch's own (:func:`hydronet.ride.spectral.ride_batch`), one track, and row ``k``
    does not depend on the other seeds.

    Parameters
    ----------
    road_class : str
        ``"A"`` to ``"H"``.
    samples : int
        Samples per profile.
    dx : float
        Sample spacing (m).
    seeds : sequence of int
        One seed of the random phases per profile.
    n_min, n_max : float
        Spatial frequency band (cycles/m) of the synthesis.

    Returns
    -------
    ndarray (len(seeds), samples)
        Road heights (m) at distances ``0, dx, ...``; one track, one profile per seed.
    """
    n = np.fft.rfftfreq(samples, dx)
    dn = n[1]
    band = (n >= n_min) & (n <= n_max)
    amp = np.zeros_like(n)
    amp[band] = wave_amplitudes(road_class, n[band], dn)
    phases = np.stack([np.random.default_rng(s).uniform(0, 2 * np.pi, n.size) for s in seeds])
    spectrum = amp * np.exp(1j * phases) * samples / 2
    return np.fft.irfft(spectrum, n=samples, axis=-1)
