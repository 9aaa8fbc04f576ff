"""ISO 2631-1 weightings against the standard's tabulated factors (Table 3)."""
from __future__ import annotations

import numpy as np
import pytest

from hydronet.ride.comfort import weighted_rms, weighting

# ISO 2631-1:1997 Table 3, weighting factors (x 1000)
WK = {1.0: 482, 2.0: 531, 4.0: 967, 6.3: 1054, 10.0: 988, 16.0: 768, 31.5: 405}
WD = {0.5: 853, 1.0: 1011, 2.0: 890, 4.0: 512, 8.0: 253}


@pytest.mark.parametrize("kind,table", [("Wk", WK), ("Wd", WD)])
def test_weighting_matches_table_3(kind, table):
    """Realisable weightings within 3 % of the tabulated factors (the standard's tolerance
    band between the formula and the table is about this size at band centres)."""
    f = np.array(list(table))
    np.testing.assert_allclose(np.abs(weighting(kind, f)), np.array(list(table.values())) / 1000,
                               rtol=0.03)


def test_weighted_rms_of_a_sine_is_amplitude_times_weight_over_root_two():
    dt, f0 = 1e-3, 6.3
    t = np.arange(0, 20, dt)
    a = 2.0 * np.sin(2 * np.pi * f0 * t)
    expected = 2.0 / np.sqrt(2) * abs(weighting("Wk", f0))
    assert weighted_rms(a, dt, "Wk") == pytest.approx(expected, rel=1e-3)


def test_unknown_weighting():
    with pytest.raises(ValueError, match="unknown weighting"):
        weighting("Wz", 1.0)
