"""ISO 2631-1 weightings: the analogue formula against the standard's tables, the causal
digital filters against the analogue formula, and weighted RMS, VDV and MTVV against closed
forms."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from hydronet.errors import SamplingWarning
from hydronet.ride.comfort import (
    WEIGHTINGS,
    maximum_transient_vibration_value,
    vibration_dose_value,
    weighted_rms,
    weighted_signal,
    weighting,
    weighting_sos,
)

TABLE = Path(__file__).parent / "data" / "iso2631_weighting_factors.csv"
DTS = (1e-3, 2e-3, 4e-3, 5e-3, 1e-2)
"""The output intervals hydronet's runs use (s)."""


def table_rows():
    with open(TABLE, encoding="utf-8") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def beyond_rounding(row) -> float:
    """How far the analogue formula lies from a printed factor beyond its rounding to the
    printed digits, relative to the factor (0 where it rounds to it)."""
    text = row["factor_x1000"]
    unit = 10.0 ** -(len(text.split(".")[1]) if "." in text else 0)
    formula = 1000 * abs(weighting(row["weighting"], float(row["frequency_hz"])))
    return max(0.0, abs(formula - float(text)) - unit / 2) / float(text)


@pytest.mark.parametrize("kind", ["Wk", "Wd", "We", "Wc", "Wj", "Wf"])
def test_analogue_weighting_rounds_to_the_standards_tables(kind):
    """ISO 2631-1 Tables 3 and 4 print the Annex A formula at the nominal band centres to
    three or four significant figures: the formula lies within half a unit of the last printed
    digit, plus 0.05 % of the value (the largest such excess, 0.026 %, at Wk 16 Hz, is the
    standard's own arithmetic), at every entry without a note."""
    rows = [r for r in table_rows() if r["weighting"] == kind and not r["note"]]
    assert len(rows) >= 23
    bad = [(r["frequency_hz"], r["factor_x1000"]) for r in rows if beyond_rounding(r) > 5e-4]
    assert not bad


def test_the_noted_table_entries_are_the_ones_the_formula_disagrees_with():
    """The two noted entries (Wd 10 Hz printed 212, Wj 4 Hz transcribed 528) lie more than
    4 % from the formula; no other does."""
    far = {(r["weighting"], r["frequency_hz"]) for r in table_rows() if beyond_rounding(r) > 0.04}
    noted = {(r["weighting"], r["frequency_hz"]) for r in table_rows() if r["note"]}
    assert far == noted == {("Wd", "10"), ("Wj", "4")}


@pytest.mark.filterwarnings("ignore::hydronet.errors.SamplingWarning")  # Wj at 10 ms
@pytest.mark.parametrize("kind", list(WEIGHTINGS))
@pytest.mark.parametrize("dt", DTS)
def test_digital_filter_matches_the_analogue_weighting_to_half_nyquist(kind, dt):
    """|W| of the digital filter within 0.5 % of the analogue one from 0.01 Hz (0.001 Hz for
    Wf) to half the Nyquist frequency (measured at most 0.36 %); stable poles."""
    nyquist = 0.5 / dt
    f = np.geomspace(1e-3 if kind == "Wf" else 1e-2, 0.5 * nyquist, 3000)
    sos = weighting_sos(kind, dt)
    _, h = signal.sosfreqz(sos, worN=f, fs=1 / dt)
    np.testing.assert_allclose(np.abs(h), np.abs(weighting(kind, f)), rtol=5e-3)
    assert np.all(np.abs(np.concatenate([np.roots(s[3:]) for s in sos])) < 1.0)


@pytest.mark.parametrize("kind,f0", [("Wk", 1.0), ("Wk", 6.3), ("Wk", 16.0), ("Wd", 2.0),
                                     ("We", 1.0)])
@pytest.mark.parametrize("dt", [1e-3, 5e-3, 1e-2])
def test_sine_weighted_rms_and_vdv_are_the_closed_forms(kind, f0, dt):
    """A sine ``A sin(2 pi f0 t)`` weighted is ``A |W(f0)| sin(2 pi f0 t + phi)`` once the
    filter's transient has gone (its slowest pole, the 0.4 Hz high pass, decays by e^-18 in
    10 s): RMS ``A |W| / sqrt 2``; and since the integral of sin^4 over whole half periods is
    3 T / 8, the dose accumulated over T is ``VDV^4 = (A |W|)^4 3 T / 8``, i.e.
    ``VDV = a_w (3 T / 2)^(1/4)`` with ``a_w`` the RMS. Compared over 10 s after the first
    10 s (the sampled sums of the cos 2x and cos 4x terms vanish over whole periods): within
    0.5 % (the digital |W| is within 0.4 % of the analogue's here)."""
    amplitude, t1, t2 = 2.0, 10.0, 20.0
    t = np.arange(round(t2 / dt)) * dt
    a = amplitude * np.sin(2 * np.pi * f0 * t)
    aw = amplitude * abs(weighting(kind, f0))
    late = weighted_signal(a, dt, kind)[round(t1 / dt):]
    assert np.sqrt(np.mean(late**2)) == pytest.approx(aw / np.sqrt(2), rel=5e-3)
    dose = (vibration_dose_value(a, dt, kind) ** 4
            - vibration_dose_value(a[:round(t1 / dt)], dt, kind) ** 4)
    assert dose ** 0.25 == pytest.approx(aw / np.sqrt(2) * (1.5 * (t2 - t1)) ** 0.25, rel=5e-3)
    assert weighted_rms(a, dt, kind) == pytest.approx(aw / np.sqrt(2), rel=0.02)


@pytest.mark.parametrize("kind", ["Wk", "Wd", "We"])
@pytest.mark.parametrize("dt", [1e-3, 5e-3, 1e-2])
def test_causal_rms_equals_the_spectral_rms_of_a_long_stationary_record(kind, dt):
    """On 600 s of white noise (content up to Nyquist, the hardest case for the digital
    filter) the causal weighted RMS equals the spectral one (the record's FFT times the
    analogue W, Parseval) within 1 % (measured 0.08-0.8 %)."""
    rng = np.random.default_rng(1)
    n = round(600 / dt)
    a = rng.standard_normal(n)
    spectrum = np.fft.rfft(a) * weighting(kind, np.fft.rfftfreq(n, dt))
    spectral = np.sqrt(np.mean(np.fft.irfft(spectrum, n=n) ** 2))
    assert weighted_rms(a, dt, kind) == pytest.approx(spectral, rel=0.01)


@pytest.mark.parametrize("kind", list(WEIGHTINGS))
def test_weighting_is_causal(kind):
    """An impulse at sample 1000 of a record at rest: the weighted signal is zero before it
    (to the rounding of the FFT that convolves it: 1e-12 of its peak) and the filter's
    impulse response after it (as the sections give it, scipy.signal.sosfilt)."""
    from scipy.signal import sosfilt
    a = np.zeros(3000)
    a[1000] = 1.0
    y = weighted_signal(a, 0.005, kind)
    peak = np.abs(y).max()
    assert np.abs(y[:1000]).max() < 1e-12 * peak and y[1000] != 0.0
    impulse = sosfilt(weighting_sos(kind, 0.005), a[1000:])
    np.testing.assert_allclose(y[1000:], impulse, rtol=0, atol=1e-12 * peak)


def test_a_batch_weights_each_record_alone_and_an_offset_gives_no_transient():
    rng = np.random.default_rng(4)
    batch = rng.standard_normal((3, 2000))
    rows = np.array([weighted_signal(r, 0.005, "Wk") for r in batch])
    np.testing.assert_allclose(weighted_signal(batch, 0.005, "Wk"), rows, rtol=1e-12,
                               atol=1e-15)
    assert np.abs(weighted_signal(np.full(500, 3.0), 0.005, "Wd")).max() < 1e-9


def test_mtvv_of_a_burst_and_of_a_sine():
    """MTVV (1 s running RMS, linear): a steady sine's (6 Hz: whole periods in 1 s, so the
    running RMS has no ripple) equals its weighted RMS, within 1 % (the filter's start); a
    10 s burst in 60 s of quiet has the same MTVV (2 %) though its RMS is sqrt 6 lower."""
    dt, f0 = 0.005, 6.0
    t = np.arange(round(30 / dt)) * dt
    a = np.sin(2 * np.pi * f0 * t)
    steady = abs(weighting("Wk", f0)) / np.sqrt(2)
    assert maximum_transient_vibration_value(a, dt, "Wk") == pytest.approx(steady, rel=0.01)
    burst = np.zeros(round(60 / dt))
    burst[round(30 / dt):round(40 / dt)] = a[:round(10 / dt)]  # 10 s, the last 1 s counts
    assert maximum_transient_vibration_value(burst, dt, "Wk") == pytest.approx(steady, rel=0.02)
    assert weighted_rms(burst, dt, "Wk") == pytest.approx(steady / np.sqrt(6), rel=0.02)
    with pytest.raises(ValueError, match="integration time"):
        maximum_transient_vibration_value(a, dt, "Wk", tau=0.001)


def test_band_limit_above_nyquist_is_realised_and_coarse_records_warn_or_are_refused():
    """dt = 5 and 10 ms put the 100 Hz band limit at and above Nyquist: no warning, and the
    filter keeps the analogue's in-band gain (tested above). dt = 20 ms (Nyquist 25 Hz, below
    4 x Wk's 12.5 Hz corner) warns for Wk but not for We (4 x 1 Hz); a Nyquist frequency at or
    below the 0.4 Hz high pass (dt = 2 s) is refused."""
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        weighting_sos("Wk", 0.005)
        weighting_sos("Wk", 0.01)
        weighting_sos("We", 0.02)
    with pytest.warns(SamplingWarning, match="25 Hz .Nyquist., below the 50 Hz"):
        weighted_rms(np.ones(100), 0.02, "Wk")
    with pytest.raises(ValueError, match="below the Wk weighting's 0.4 Hz band limit"):
        weighting_sos("Wk", 2.0)
    with pytest.raises(ValueError, match="positive finite"):
        weighting_sos("Wk", 0.0)


def test_unknown_weighting():
    with pytest.raises(ValueError, match="unknown weighting"):
        weighting("Wz", 1.0)


@pytest.mark.parametrize("dt", [0.001, 0.005, 0.01])
def test_weighted_signal_is_the_sections_run_in_time(dt):
    """The convolution with the cached impulse response equals scipy's sosfilt from the first
    sample's steady state (1e-8 of the peak; the records in any shape, any order of lengths),
    and a sample that is not finite spoils only what comes after it (causal)."""
    from scipy.signal import sosfilt, sosfilt_zi
    rng = np.random.default_rng(8)
    for shape in [(1500,), (3, 400), (2, 2, 2500), (2,)]:
        x = rng.normal(size=shape) + 0.5
        for kind in WEIGHTINGS:
            sos = weighting_sos(kind, dt)
            first = x[..., 0]
            zi = sosfilt_zi(sos).reshape(len(sos), *([1] * first.ndim), 2) * first[..., None]
            want = sosfilt(sos, x, axis=-1, zi=zi)[0]
            got = weighted_signal(x, dt, kind)
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-8 * np.abs(want).max())
    x = rng.normal(size=800)
    x[300] = np.nan
    y = weighted_signal(x, dt, "Wk")
    clean = x.copy()
    clean[300:] = 0.0
    np.testing.assert_allclose(y[:300], weighted_signal(clean, dt, "Wk")[:300], rtol=1e-9,
                               atol=1e-12)
    assert np.all(np.isnan(y[300:]))
