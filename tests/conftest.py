"""Shared fixtures: the Agg backend, shipped circuits and thesis symbols."""
from __future__ import annotations

from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parent.parent
CIRCUITS = ROOT / "circuits"
DATA = Path(__file__).resolve().parent / "data"
SHIPPED = sorted(p.stem for p in CIRCUITS.glob("*.toml"))


def pytest_sessionstart(session):
    """Build the compiled engine first (once per installation, about a minute; parallel
    workers wait for one build), so that every test sees the same engines whatever the order
    (``auto`` is numba once it is built)."""
    from hydronet.timedomain.compiled import numba_available
    if numba_available():
        from hydronet import SuspensionModel, load_circuit
        from hydronet.timedomain.build import ensure_built
        from hydronet.timedomain.vehicle14 import FourteenDOF
        ensure_built(FourteenDOF(SuspensionModel(load_circuit(CIRCUITS / "sd-14dof.toml"))))


@pytest.fixture
def load():
    """Load a shipped circuit by name (``load("rhis")``)."""
    from hydronet import load_circuit

    return lambda name, **kw: load_circuit(CIRCUITS / f"{name}.toml", **kw)


@pytest.fixture
def model():
    """A SuspensionModel of a shipped circuit (``model("rhis", "thesis")``)."""
    from hydronet import SuspensionModel, load_circuit

    return lambda name, lin="polytropic": SuspensionModel(
        load_circuit(CIRCUITS / f"{name}.toml"), lin)
