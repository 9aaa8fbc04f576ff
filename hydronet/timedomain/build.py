"""Building the compiled engine once per installation: every compiled path of the data
kernel (:mod:`hydronet.timedomain.datakernel`) run once, so that numba compiles and caches
each function with the types the runs use.

``hydronet compile`` calls :func:`build`; so does the first use of the numba engine on a
machine. Afterwards every topology runs compiled at once (numba loads the cache in about a
second). A build shows its steps on a terminal.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import sys
import time
from typing import Callable

BUILDING = False
"""True while :func:`build` runs (its own runs use the module being built)."""

STEPS = ("right-hand side and outputs", "Jacobian", "integrator", "batch over the cores")
"""What a build compiles, in order."""


def build(module=None, progress: Callable[[int, str], None] | None = None,
          batch: bool = True) -> float:
    """Compile the data kernel's functions on this machine and record it.

    Runs a shipped circuit (``rpitis-half`` on ``suv-14dof``) through each compiled path: the
    right-hand side and outputs at one state, the Jacobian, a 0.1 s fishhook through the
    compiled integrator, and (with ``batch``) a batch of two designs over the cores.

    Parameters
    ----------
    module : module, optional
        The data kernel's module (:func:`hydronet.timedomain.kernel.data_module`).
    progress : callable, optional
        Called with (step number from 1, step name) before each step; default: a line on
        stderr when it is a terminal.
    batch : bool
        Also compile the batch over the cores (a single run's first use leaves it to the
        first batch).

    Returns
    -------
    float
        Wall-clock seconds the build took.
    """
    global BUILDING
    from hydronet.timedomain.kernel import data_module, mark_ready
    if progress is None:
        progress = _announce
    start = time.perf_counter()
    BUILDING = True
    try:
        module = module or data_module()
        _compile_paths(progress, batch)
    finally:
        BUILDING = False
    mark_ready()
    seconds = time.perf_counter() - start
    if progress is _announce and sys.stderr.isatty():
        print(f"hydronet: compiled engine built in {seconds:.0f} s; every topology now runs "
              "compiled", file=sys.stderr)
    return seconds


def _compile_paths(progress, batch: bool) -> None:
    import numpy as np

    from hydronet.circuit.library import resolve
    from hydronet.circuit.loader import load_circuit
    from hydronet.statics.model import SuspensionModel
    from hydronet.timedomain.batch import simulate_batch
    from hydronet.timedomain.kernel import Kernel
    from hydronet.timedomain.simulate import fishhook, simulate
    from hydronet.timedomain.vehicle14 import N_INPUTS, FourteenDOF

    circuit = load_circuit(resolve("rpitis-half"), vehicle="suv-14dof")
    model = SuspensionModel(circuit)
    vehicle = FourteenDOF(model)
    progress(1, STEPS[0])
    kernel = Kernel(vehicle, "numba")
    y, u = vehicle.initial_state(15.0), np.zeros(N_INPUTS)
    kernel.rhs(y, u)
    kernel.outputs(y, u)
    kernel.outputs(np.stack([y, y]), np.stack([u, u]))
    progress(2, STEPS[1])
    kernel.jacobian(y, u)
    kernel._columns(y, u, kernel.p, np.arange(2, dtype=np.int64))
    progress(3, STEPS[2])
    simulate(model, fishhook(), speed=15.0, duration=0.1, dt=0.01, engine="numba")
    if not batch:
        return
    progress(4, STEPS[3])
    simulate_batch(SuspensionModel(_two_designs(circuit)), fishhook(), speed=15.0,
                   duration=0.1, dt=0.01)


def _two_designs(circuit):
    """``circuit`` as a batch of two equal designs."""
    from hydronet.circuit.parameters import with_parameters
    for comp in circuit.components.values():
        for key, value in comp.values.items():
            if isinstance(value, float) and key not in ("corner",):
                return with_parameters(circuit, {f"{comp.name}.{key}": [value, value]})
    raise ValueError("no numeric parameter to batch")


def _announce(step: int, name: str) -> None:
    if sys.stderr.isatty():
        print(f"hydronet: building the compiled engine (once per installation), step {step}: "
              f"{name}", file=sys.stderr)
