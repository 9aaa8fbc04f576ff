"""Road profiles: ISO 8608 statistics, reproducibility, tracks, bumps, wheel delay."""
from __future__ import annotations

import numpy as np
import pytest

from hydronet.ride.roads import bump, class_psd, iso8608


def test_class_psd_values():
    assert class_psd("A") == pytest.approx(16e-6)
    assert class_psd("c") == pytest.approx(256e-6)
    assert class_psd("H") == pytest.approx(16e-6 * 4**7)
    with pytest.raises(ValueError, match="one of A, B"):
        class_psd("Z")


def test_iso8608_variance_is_the_psd_integral():
    """Variance = integral of G_d(n0) (n/n0)^-2 dn over the band (within 5 % for 2 km)."""
    n_min, n_max = 0.05, 2.0
    road = iso8608("C", length=2000, dx=0.1, seed=3, n_min=n_min, n_max=n_max, waves=800)
    expected = class_psd("C") * 0.1**2 * (1 / n_min - 1 / n_max)
    assert np.var(road.left) == pytest.approx(expected, rel=0.05)


def test_seeded_and_track_options():
    a = iso8608("B", length=100, seed=7, tracks="identical")
    b = iso8608("B", length=100, seed=7, tracks="identical")
    np.testing.assert_array_equal(a.left, b.left)
    assert np.array_equal(a.left, a.right)
    # short waves only, so 1 km holds many of them and sample correlations settle
    kw = dict(length=1000, dx=0.1, seed=7, n_min=0.2, n_max=2.0, waves=500)
    ind = iso8608("B", tracks="independent", **kw)
    assert abs(np.corrcoef(ind.left, ind.right)[0, 1]) < 0.1
    cor = iso8608("B", tracks="correlated", rho=0.8, **kw)
    assert np.corrcoef(cor.left, cor.right)[0, 1] == pytest.approx(0.8, abs=0.08)


def test_single_side_bump_and_rear_delay():
    road = bump(height=0.08, length=0.5, start=5.0, side="left")
    speed, wheelbase = 5.0, 2.85
    t = np.linspace(0, 3, 3001)
    z = road.wheel_inputs(t, speed, wheelbase)
    assert z[:, 0].max() == pytest.approx(0.08, rel=1e-3)
    assert z[:, 1].max() == 0.0 and z[:, 3].max() == 0.0
    t_front, t_rear = t[np.argmax(z[:, 0])], t[np.argmax(z[:, 2])]
    assert t_rear - t_front == pytest.approx(wheelbase / speed, abs=2e-3)


def test_isotropic_coherence_closed_form():
    """x K_1(x) with x = 2 pi n B: 1 for long waves, about 0.5 where x = 1.5, and falling
    like sqrt(pi x / 2) exp(-x) for short ones."""
    from scipy.special import k1

    from hydronet.ride.roads import isotropic_coherence
    assert isotropic_coherence(1e-9, 1.5) == pytest.approx(1.0, abs=1e-6)
    x = 1.5
    assert isotropic_coherence(x / (2 * np.pi * 1.5), 1.5) == pytest.approx(x * k1(x))
    big = 12.0
    assert isotropic_coherence(big / (2 * np.pi), 1.0) == pytest.approx(
        np.sqrt(np.pi * big / 2) * np.exp(-big), rel=0.05)


def test_coherent_tracks_keep_the_psd_and_have_the_isotropic_coherence():
    """Default tracks: each keeps the class's variance; their sample coherence in bands
    follows x K_1(x) (long waves nearly common, short ones nearly independent)."""
    from scipy.signal import coherence

    from hydronet.ride.roads import isotropic_coherence
    road = iso8608("C", length=4000, dx=0.1, seed=11, n_min=0.02, n_max=2.0, waves=3000,
                   track_width=1.5)
    assert "coherent" in road.name
    assert np.var(road.right) == pytest.approx(np.var(road.left), rel=0.1)
    f, c = coherence(road.left, road.right, fs=10.0, nperseg=4096)
    for lo, hi in ((0.03, 0.06), (0.2, 0.3)):
        band = (f >= lo) & (f <= hi)
        expected = np.mean(isotropic_coherence(f[band], 1.5) ** 2)  # magnitude-squared
        assert np.mean(c[band]) == pytest.approx(expected, abs=0.12), (lo, hi)
    short = (f >= 1.0) & (f <= 1.5)  # nearly independent: only the estimator's bias remains
    assert np.mean(c[short]) < 0.2 and np.mean(isotropic_coherence(f[short], 1.5)) < 1e-3


def test_cli_road_is_the_api_road_to_the_last_bit():
    """``--road iso8608:C,3`` (and with identical tracks) is :func:`iso8608_run` of the same
    class, seed, duration, speed and track width, which is :func:`iso8608` of the run's length
    at 0.05 m with its defaults: equal heights, bit for bit."""
    from hydronet.cli.timedomain import _road
    from hydronet.ride.roads import RUN_DX, RUN_MARGIN, iso8608_run
    duration, speed, track = 6.0, 60 / 3.6, 1.55
    for text, seed, tracks in (("iso8608:C,3", 3, "coherent"),
                               ("iso8608:B,7,identical", 7, "identical")):
        cli = _road(text, duration, speed, track).road
        api = iso8608_run(text[8], duration, speed, seed=seed, tracks=tracks,
                          track_width=track)
        plain = iso8608(text[8], length=speed * duration + RUN_MARGIN, dx=RUN_DX, seed=seed,
                        tracks=tracks, track_width=track)
        for road in (api, plain):
            assert np.array_equal(cli.distance, road.distance)
            assert np.array_equal(cli.left, road.left) and np.array_equal(cli.right, road.right)


def test_a_seed_is_one_road_whatever_its_length_and_seeds_differ():
    """A longer run on the same seed extends the shorter one's road exactly (the heights do
    not depend on the length); another seed is another road (correlation below 0.3)."""
    from hydronet.ride.roads import iso8608_run
    short = iso8608_run("C", 5.0, 20.0, seed=3)
    long = iso8608_run("C", 20.0, 20.0, seed=3)
    k = len(short.distance)
    assert np.array_equal(long.left[:k], short.left) and np.array_equal(long.right[:k],
                                                                        short.right)
    other = iso8608_run("C", 20.0, 20.0, seed=4)
    assert abs(np.corrcoef(long.left, other.left)[0, 1]) < 0.3


def test_batch_profiles_are_seeded_per_row_and_share_the_psd():
    """:func:`iso8608_batch`: row k is the profile of seed k alone (the same with other seeds
    around it, bit for bit); seeds differ; each row's variance is the FFT grid's in-band sum of
    ``G_d dn`` exactly (the same amplitudes as :func:`iso8608`'s), within 1e-9."""
    from hydronet.ride.roads import iso8608_batch, wave_amplitudes
    samples, dx = 4096, 0.1
    batch = iso8608_batch("D", samples, dx, [5, 6, 7])
    alone = iso8608_batch("D", samples, dx, [6])
    assert np.array_equal(batch[1], alone[0])
    assert not np.allclose(batch[0], batch[1])
    n = np.fft.rfftfreq(samples, dx)
    band = n[(n >= 0.011) & (n <= 2.83)]
    expected = np.sum(wave_amplitudes("D", band, n[1]) ** 2 / 2)
    assert band[-1] < 0.5 / dx  # no Nyquist bin in the band: every wave's mean square is A^2/2
    np.testing.assert_allclose(np.mean(batch**2, axis=-1), expected, rtol=1e-9)
