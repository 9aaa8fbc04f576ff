"""Many runs of one topology in one call: the compiled integrator over the cores.

:func:`simulate_batch` takes a model whose parameters are arrays (a batch of designs, as
:func:`hydronet.circuit.parameters.with_parameters` makes) and runs each design through the
same manoeuvre and road. With the ``fast`` extra the designs are integrated together by
the data kernel (:mod:`hydronet.timedomain.datakernel`: every topology is a data vector), one
compiled call per design on threads over the cores (the call releases the GIL), in groups of
one shape (states, nets and stop checks); each result is then finished exactly as
:func:`simulate` finishes a run, so a batch's results equal the runs one at a time. Without
numba the designs run one at a time.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor
from typing import Callable

import numpy as np

from hydronet.statics.model import SuspensionModel
from hydronet.timedomain.inputs import Manoeuvre, RoadInput
from hydronet.timedomain.vehicle14 import N_INPUTS


def simulate_batch(model: SuspensionModel, manoeuvre: Manoeuvre | None = None,
                   road: RoadInput | None = None, speed: float = 60 / 3.6,
                   duration: float = 10.0, dt: float = 0.005, rtol: float = 1e-6,
                   mu: float = 1.0, tyre=None,
                   progress: Callable[[int, int], None] | None = None,
                   engine: str = "numba") -> list:
    """Simulate every design of ``model`` (a batch) through one manoeuvre and road.

    Parameters
    ----------
    model : SuspensionModel
        The designs: parameters as arrays of one length ``n``, or one design.
    manoeuvre, road, speed, duration, dt, rtol, mu, tyre
        As for :func:`~hydronet.timedomain.simulate.simulate` (speed m/s, times s).
    progress : callable, optional
        Called with (designs prepared, designs in all) while the runs are set up.
    engine : {"numba", "generated"}
        The data kernel (every topology on one compiled kernel) or each topology's generated
        kernel (compiled once per topology); without numba the runs use the python engine.

    Returns
    -------
    list of SimulationResult
        One per design, in order; each equal to its own :func:`simulate` run with the numba
        engine (without numba: the python engine).

    Raises
    ------
    ValueError
        For settings :func:`simulate` refuses.
    """
    from hydronet.circuit.parameters import batch_size, designs as each_design
    from hydronet.timedomain.events import rollover_angle
    from hydronet.timedomain.integrator import stop_checks
    from hydronet.timedomain.kernel import Kernel, numba_available, source
    from hydronet.timedomain.packing import pack
    from hydronet.timedomain.simulate import prepare, simulate
    n = batch_size(model.circuit) or 1
    designs = [SuspensionModel(c, model.linearisation, model.derivation)   # one derivation
               for c in each_design(model.circuit)] if batch_size(model.circuit) else [model]
    if engine not in ("numba", "generated"):
        raise ValueError(f"unknown batch engine {engine!r}; use numba or generated")
    if not numba_available():
        return [simulate(d, manoeuvre, road, speed=speed, duration=duration, dt=dt, rtol=rtol,
                         mu=mu, tyre=tyre, engine="python") for d in designs]
    runs, groups = [], {}
    for i, d in enumerate(designs):
        run = prepare(d, manoeuvre, road, speed, duration, dt, rtol, mu, tyre, engine)
        if engine == "generated":
            text, p = source(run.vehicle, "numba")
        else:
            text, p = "", pack(run.vehicle)
        if run.driver is not None:
            p[:len(run.driver)] = run.driver
        runs.append((run, p))
        kinds, index, _ = stop_checks(run.vehicle, run.rest, rollover_angle(run.vehicle))
        shape = (text, run.vehicle.size, len(run.vehicle.network.names), kinds.tobytes(),
                 index.tobytes())
        groups.setdefault(shape, []).append(i)   # one shape of states, outputs and checks
        if progress is not None:
            progress(i + 1, n)
    results: list = [None] * n
    if engine == "numba":
        from hydronet.timedomain.build import ensure_built
        ensure_built(runs[0][0].vehicle)   # the first numba run here compiles it
    for members in groups.values():
        kernel = Kernel(runs[members[0]][0].vehicle, engine)
        for at in range(0, len(members), CHUNK):
            _run_chunk(kernel, [runs[i] for i in members[at:at + CHUNK]],
                       members[at:at + CHUNK], results, speed, duration, rtol)
        kernel.p = runs[members[0]][1]
    return results


def threads() -> int:
    """The threads of a batch: the cores this process may use.

    Returns
    -------
    int
        ``os.sched_getaffinity`` where it exists, else ``os.cpu_count()``; at least 1.
    """
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:   # not on Linux
        return max(1, os.cpu_count() or 1)


CHUNK = 64
"""Designs integrated together: enough to keep the cores busy, few enough that the samples'
buffers (about 0.8 MB per design of a 10 s run at 0.01 s) stay small."""


def _run_chunk(kernel, runs: list, members: list, results: list, speed: float,
               duration: float, rtol: float) -> None:
    """Integrate the (prepared run, parameter vector) pairs ``runs`` of one kernel together
    and put each finished result at its index of ``members`` in ``results``."""
    from hydronet.timedomain.events import rollover_angle
    from hydronet.timedomain.integrator import (
        FAST,
        METHODS,
        WORK,
        effort,
        input_table,
        step_budget,
        stop_checks,
    )
    from hydronet.timedomain.simulate import finish_compiled
    tables = [input_table(run.inputs, run.manoeuvre, run.road, speed, run.wheelbase, duration)
              for run, _ in runs]
    d = len(runs)
    length = max(len(tu) for tu, _, _ in tables)
    breaks = max(len(tb) for _, _, tb in tables)
    tus, tabs = np.empty((d, length)), np.empty((d, length, N_INPUTS))
    tbs = np.full((d, breaks), np.inf)
    for k, (tu, table, tb) in enumerate(tables):   # padded with the last row, later
        tbs[k, :len(tb)] = tb
        tus[k, :len(tu)] = tu
        tus[k, len(tu):] = tu[-1] + 1.0 + np.arange(length - len(tu))
        tabs[k, :len(tu)] = table
        tabs[k, len(tu):] = table[-1]
    checks = [stop_checks(run.vehicle, run.rest, rollover_angle(run.vehicle)) for run, _ in runs]
    kinds, index = checks[0][0], checks[0][1]
    values = np.stack([c[2] for c in checks])
    y0s = np.stack([run.vehicle.initial_state(speed) for run, _ in runs])
    ps = np.zeros((d, max(p.size for _, p in runs)))   # topologies of one shape, any length
    for k, (_, p) in enumerate(runs):
        ps[k, :p.size] = p
    atol = np.stack([run.atol for run, _ in runs])
    times = runs[0][0].times
    ys = _samples((d, len(times), y0s.shape[1]))
    works = np.zeros((d, WORK))
    rows = np.zeros(d, np.int64)
    codes = np.zeros(d, np.int64)
    us = _samples((d, len(times), N_INPUTS))
    outs = _samples((d, len(times), kernel.n_outputs))
    budget = step_budget(len(times))

    def one(k: int) -> None:   # a compiled call that releases the GIL: threads share the cores
        rows[k], codes[k] = kernel.integrate(
            y0s[k], ps[k], tus[k], tabs[k], tbs[k], times, float(rtol), atol[k], kinds, index,
            values[k], budget, FAST, METHODS["auto"], ys[k], works[k])
        kernel.sample_outputs(ys[k], rows[k], ps[k], tus[k], tabs[k], times, us[k], outs[k])
    with ThreadPoolExecutor(max_workers=min(d, threads())) as pool:
        list(pool.map(one, range(d)))
    for k, i in enumerate(members):
        run = runs[k][0]
        kernel.p = ps[k]
        tu, table, _ = tables[k]
        r = rows[k]
        results[i] = finish_compiled(run, kernel, times[:r], ys[k, :r], int(codes[k]),
                                     effort(works[k]),
                                     tu, table, (us[k, :r], outs[k, :r]))


def _samples(shape: tuple) -> np.ndarray:
    """An uninitialised float array for a chunk's samples, allocated without numpy's advice to
    back it with transparent huge pages: where the kernel compacts memory for that advice on
    first touch (``defrag`` ``madvise``, the common default), writing the samples of a chunk
    took five times longer with it (measured here: 75 ms against 15 ms for 36 MB), and the
    results keep this memory, so every chunk touches new pages."""
    try:
        from numpy._core import multiarray
    except ImportError:   # numpy 1
        from numpy.core import multiarray
    advise = getattr(multiarray, "_set_madvise_hugepage", None)
    if advise is None:   # another numpy: its default
        return np.empty(shape)
    with _ADVICE:   # the setting is numpy's, for the whole process: one thread at a time
        before = advise(False)
        try:
            return np.empty(shape)
        finally:
            advise(before)


_ADVICE = threading.Lock()
