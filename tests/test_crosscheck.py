"""Linear mode stiffness against an independent computation.

``data/crosscheck_linear.py`` (plain numpy, written separately from the package from the
thesis text and the conventions in its docstring) produced ``data/crosscheck_linear.json``.
Agreement to 1e-9 relative shows the graph-derived symbolic model and the hand-wired one
are the same physics.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from hydronet import check, mode_stiffness

from .conftest import DATA

REFERENCE = json.loads((DATA / "crosscheck_linear.json").read_text())
CASES = {"SD": "sd", "ARB": "arb", "RHIS": "rhis", "PHIS": "phis", "RPITIS": "rpitis",
         "ZWHPIS": "zwhpis"}
RTOL = 1e-9


@pytest.mark.parametrize("key", CASES)
def test_mode_stiffness_matches_independent_computation(model, key):
    ref = REFERENCE[key]
    k = mode_stiffness(model(CASES[key])).stiffness
    for mode, name in (("bounce", "K_B"), ("roll", "K_R"), ("pitch", "K_P"), ("warp", "K_W")):
        assert k[mode] == pytest.approx(ref[name], rel=RTOL, abs=1e-6), mode


@pytest.mark.parametrize("key", CASES)
def test_modal_matrix_matches_independent_computation(model, key):
    ref = np.array(REFERENCE[key]["PhiT_Kint_Phi"])
    got = check(model(CASES[key])).modal_stiffness
    np.testing.assert_allclose(got, ref, rtol=RTOL, atol=1e-6 * max(1.0, np.abs(ref).max()))


def test_zwhpis_strut_pressures_from_static_load(model):
    states = model("zwhpis").states
    assert states["C"].pressure == pytest.approx(REFERENCE["ZWHPIS"]["p_strut_front_C"], rel=RTOL)
    assert states["D"].pressure == pytest.approx(REFERENCE["ZWHPIS"]["p_strut_rear_D"], rel=RTOL)
    assert states["C"].load_bearing and not states["A"].load_bearing
