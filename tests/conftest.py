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
