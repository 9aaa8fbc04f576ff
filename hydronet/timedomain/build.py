"""Building the compiled engine once per installation: every compiled path of the data
kernel (:mod:`hydronet.timedomain.datakernel`) run once, so that numba compiles and caches
each function with the types the runs use.

``hydronet compile`` calls :func:`build`; so does the first run of the numba engine on a
machine (:func:`ensure_built`). Afterwards every topology runs compiled at once (numba loads
the cache in under a second). A build shows its steps on a terminal.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import sys
import time
from typing import Callable

STEPS = ("right-hand side and outputs", "Jacobian", "integrator and its samples")
"""What a build compiles, in order."""


def ensure_built(vehicle) -> None:
    """Build the compiled engine unless it is built (the first numba run on a machine, with
    its own vehicle).

    Processes that start together (a sweep's workers, a parallel test session) build it
    once: each waits for a lock in the cache folder, and finds it built when the first is
    done.

    Parameters
    ----------
    vehicle : FourteenDOF
        The run's vehicle and design (any one serves: numba compiles for the types).
    """
    from hydronet.timedomain.compiled import compiled_ready, kernel_folder
    if compiled_ready():
        return
    with _Lock(kernel_folder() / "build.lock"):
        if not compiled_ready():
            build(vehicle)


class _Lock:
    """An exclusive lock on a file, held for a ``with`` block (``fcntl``; where the platform
    has none, no lock: a concurrent build then compiles twice, correctly)."""

    def __init__(self, path):
        self.path, self.handle = path, None

    def __enter__(self):
        try:
            import fcntl
        except ImportError:
            return self
        self.handle = open(self.path, "a")   # noqa: SIM115 - held until __exit__
        fcntl.flock(self.handle, fcntl.LOCK_EX)
        return self

    def __exit__(self, *exc):
        if self.handle is not None:
            import fcntl
            fcntl.flock(self.handle, fcntl.LOCK_UN)
            self.handle.close()


def build(vehicle, progress: Callable[[int, str], None] | None = None) -> float:
    """Compile the data kernel's functions on this machine and record it.

    Runs ``vehicle`` (any one: numba compiles for the types, not the numbers) through each
    compiled path: the right-hand side and outputs at one state and at a batch of states,
    the Jacobian, and 0.1 s of straight running through the compiled integrator with its
    output samples.

    Parameters
    ----------
    vehicle : FourteenDOF
        A vehicle and design to run.
    progress : callable, optional
        Called with (step number from 1, step name) before each step; default: a line on
        stderr when it is a terminal.

    Returns
    -------
    float
        Wall-clock seconds the build took.
    """
    from hydronet.timedomain.compiled import data_module, mark_ready
    if progress is None:
        progress = _announce
    start = time.perf_counter()
    _compile_paths(vehicle, progress)
    mark_ready(data_module())
    seconds = time.perf_counter() - start
    if progress is _announce and sys.stderr.isatty():
        print(f"hydronet: compiled engine built in {seconds:.0f} s; every topology now runs "
              "compiled", file=sys.stderr)
    return seconds


def _compile_paths(vehicle, progress) -> None:
    import numpy as np

    from hydronet.timedomain import integrator
    from hydronet.timedomain.kernel import Kernel
    from hydronet.timedomain.vehicle14 import N_INPUTS, TARGET_SPEED
    speed = 15.0
    progress(1, STEPS[0])
    kernel = Kernel(vehicle, "numba")
    y, u = vehicle.initial_state(speed), np.zeros(N_INPUTS)
    u[TARGET_SPEED] = speed
    kernel.rhs(y, u)
    kernel.outputs(y, u)
    kernel.outputs(np.stack([y, y]), np.stack([u, u]))
    progress(2, STEPS[1])
    kernel.jacobian(y, u)
    kernel._columns(y, u, kernel.p, np.arange(2, dtype=np.int64))
    progress(3, STEPS[2])
    times = np.array([0.0, 0.1])
    table = np.stack([u, u])
    tout = np.linspace(0.0, 0.1, 11)
    atol = 1e-6 * vehicle.state_scale()
    _, states, _, _ = integrator.run(kernel, vehicle, y, times, table, np.array([np.inf]),
                                     tout, 1e-6, atol, 0.1, 1.0)
    us = np.empty((len(states), N_INPUTS))
    outs = np.empty((len(states), kernel.n_outputs))
    kernel.sample_outputs(states, len(states), kernel.p, times, table, tout, us, outs)


def _announce(step: int, name: str) -> None:
    if sys.stderr.isatty():
        print(f"hydronet: building the compiled engine (once per installation), step {step}/"
              f"{len(STEPS)}: {name}", file=sys.stderr)
