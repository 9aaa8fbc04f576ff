"""Fuzzing the loader and the analyses built on it: random mutations of the shipped circuits
and random TOML values of every kind. The only exceptions allowed out of ``load_circuit``,
``check``, ``mode_stiffness``, ``couple`` and ``modal_analysis`` are hydronet's own, and no
accepted file gives a NaN or an infinity.

The normal suite runs a few hundred examples; the long run is
``HYDRONET_FUZZ_EXAMPLES=10000 python -m pytest tests/test_fuzz.py -q`` (see the README).
"""
from __future__ import annotations

import math
import os
import random
import warnings

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hydronet import (
    HydronetError,
    SuspensionModel,
    check,
    couple,
    modal_analysis,
    mode_stiffness,
    parse_circuit,
)

from .conftest import CIRCUITS, SHIPPED
from .mutate import mutate, paths, replace

EXAMPLES = int(os.environ.get("HYDRONET_FUZZ_EXAMPLES", "0")) or None
TEXTS = {name: (CIRCUITS / f"{name}.toml").read_text() for name in SHIPPED}
PATHS = {name: paths(text) for name, text in TEXTS.items()}


def analyse(text: str, name: str, full: bool = True) -> None:
    """Every analysis of the mutated file; a clean refusal is fine, a crash or NaN is not."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            circuit = parse_circuit(text, f"{name}-mutated.toml", folder=CIRCUITS)
            stiffness = mode_stiffness(circuit)
            numbers = list(stiffness.stiffness.values()) + \
                list(stiffness.spring_stiffness.values()) + list((stiffness.damping or {}).values())
            assert np.all(np.isfinite(numbers)), (stiffness, text)
            if not full:
                return
            result = check(circuit)
            assert np.all(np.isfinite(result.modal_stiffness)), text
            modes = modal_analysis(couple(SuspensionModel(circuit)))
            assert all(math.isfinite(m.frequency_hz) and math.isfinite(m.damping_ratio)
                       for m in modes.modes), text
        except HydronetError:
            pass


@settings(max_examples=EXAMPLES or 300, deadline=None, derandomize=EXAMPLES is None,
          suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(SHIPPED), seed=st.integers(0, 2 ** 32 - 1),
       edits=st.integers(1, 3))
def test_mutated_circuits_fail_cleanly_or_give_finite_results(name, seed, edits):
    analyse(mutate(TEXTS[name], random.Random(seed), edits), name)


TOML_VALUES = st.recursive(
    st.one_of(st.floats(), st.integers(-2 ** 63, 2 ** 63 - 1), st.booleans(),
              st.text(max_size=8), st.sampled_from([0.0, -0.0, 1e-320, 1e308, 32.0, 1e6])),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=4), inner,
                                                                max_size=3),
    max_leaves=6)


@settings(max_examples=EXAMPLES or 300, deadline=None, derandomize=EXAMPLES is None,
          suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(SHIPPED), where=st.integers(0, 10 ** 6), value=TOML_VALUES)
def test_any_toml_value_anywhere_is_refused_or_finite(name, where, value):
    path = PATHS[name][where % len(PATHS[name])]
    analyse(replace(TEXTS[name], path, value), name, full=EXAMPLES is not None)
