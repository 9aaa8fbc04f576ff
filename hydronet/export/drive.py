"""Driving an exported FMU from Python through FMPy (the ``fmu`` extra): a strut rig through
the FMU, model exchange or co-simulation, for comparison with hydronet's own rig
(:func:`hydronet.timedomain.rig.run_rig`) and for co-simulation
(:mod:`hydronet.export.cosim`).

Stage: export; may import hydronet.design and the stages below.
"""
from __future__ import annotations

import ctypes
import shutil
from pathlib import Path

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.errors import HydronetError, NumericalError
from hydronet.timedomain.rig import FLOW_SCALE, RigResult, StrutMotion

INPUTS = [f"{c}.displacement" for c in CORNERS] + [f"{c}.velocity" for c in CORNERS]


def _fmpy():
    try:
        import fmpy
    except ImportError:
        raise HydronetError("driving an FMU from Python needs FMPy: pip install "
                            "'hydronet[fmu]'") from None
    return fmpy


class FmuRunner:
    """One instance of an FMU, opened through FMPy.

    Parameters
    ----------
    path : str or Path
        The ``.fmu``.
    name : str
        Instance name.
    """

    def __init__(self, path: str | Path, name: str = "hydronet"):
        fmpy = _fmpy()
        self.md = fmpy.read_model_description(str(path))
        self.folder = fmpy.extract(str(path))
        self.fmi3 = self.md.fmiVersion.startswith("3")
        self.cs = self.md.coSimulation is not None
        kind = self.md.coSimulation if self.cs else self.md.modelExchange
        common = dict(unzipDirectory=self.folder, modelIdentifier=kind.modelIdentifier,
                      instanceName=name)
        if self.fmi3:
            from fmpy.fmi3 import FMU3Model, FMU3Slave
            self.fmu = (FMU3Slave if self.cs else FMU3Model)(
                guid=self.md.instantiationToken, **common)
        else:
            from fmpy.fmi2 import FMU2Model, FMU2Slave
            self.fmu = (FMU2Slave if self.cs else FMU2Model)(guid=self.md.guid, **common)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.states = [v.derivative.name for v in self.md.modelVariables
                       if v.derivative is not None]
        self.n = len(self.states)
        self._x = (ctypes.c_double * max(self.n, 1))()
        self._dx = (ctypes.c_double * max(self.n, 1))()
        self.messages: list[str] = []

    def refs(self, names) -> list[int]:
        """Value references of ``names``.

        Parameters
        ----------
        names : list of str

        Returns
        -------
        list of int
        """
        return [self.vr[n] for n in names]

    def instantiate(self) -> None:
        """Instantiate the FMU with a logger that keeps its messages (:attr:`messages`)."""
        f = self.fmu
        if self.fmi3:
            def log(env, status, category, message):
                self.messages.append(message.decode("utf-8", "replace"))
            self._log = log
            f.instantiate(logMessage=log)
        else:
            from fmpy import calloc, free
            from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                                   fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

            def log(env, instance, status, category, message):
                self.messages.append(message.decode("utf-8", "replace").replace("%%", "%"))
            callbacks = fmi2CallbackFunctions()
            callbacks.logger = fmi2CallbackLoggerTYPE(log)
            callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            self._callbacks = callbacks
            f.instantiate(callbacks=callbacks)

    def start(self, parameters: dict | None = None, tolerance: float | None = None) -> None:
        """Instantiate, set ``parameters`` (name -> value), and initialise at t = 0.

        Parameters
        ----------
        parameters : dict, optional
        tolerance : float, optional
            The co-simulation integrator's relative tolerance.
        """
        self.instantiate()
        f = self.fmu
        if self.fmi3:
            if parameters:
                f.setFloat64(self.refs(parameters), list(parameters.values()))
            f.enterInitializationMode(tolerance=tolerance, startTime=0.0)
            f.exitInitializationMode()
            if not self.cs:
                f.enterContinuousTimeMode()
        else:
            f.setupExperiment(tolerance=tolerance, startTime=0.0)
            if parameters:
                f.setReal(self.refs(parameters), list(parameters.values()))
            f.enterInitializationMode()
            f.exitInitializationMode()
            if not self.cs:
                f.enterContinuousTimeMode()

    def set(self, names, values) -> None:
        """Set real variables by name.

        Parameters
        ----------
        names : list of str
        values : array_like
        """
        values = [float(v) for v in values]
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)(self.refs(names), values)

    def get(self, names) -> np.ndarray:
        """Real variables by name.

        Parameters
        ----------
        names : list of str

        Returns
        -------
        numpy.ndarray
        """
        return np.array((self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)(self.refs(names)))

    def set_inputs(self, x, xdot) -> None:
        """The strut displacements (m) and velocities (m/s), FL..RR.

        Parameters
        ----------
        x, xdot : array_like, shape (4,)
        """
        self.set(INPUTS, np.r_[x, xdot])

    def derivatives(self, t: float, states) -> np.ndarray:
        """Model exchange: the state derivatives at time ``t`` and ``states``.

        Parameters
        ----------
        t : float
            s.
        states : array_like, shape (n,)

        Returns
        -------
        numpy.ndarray
        """
        self.fmu.setTime(t)
        if self.n:
            self._x[:self.n] = [float(s) for s in states]
            self.fmu.setContinuousStates(self._x, self.n)
            if self.fmi3:
                self.fmu.getContinuousStateDerivatives(self._dx, self.n)
            else:
                self.fmu.getDerivatives(self._dx, self.n)
        return np.array(self._dx[:self.n])

    def initial_states(self) -> np.ndarray:
        """Model exchange: the states after initialisation.

        Returns
        -------
        numpy.ndarray
        """
        if self.n:
            self.fmu.getContinuousStates(self._x, self.n)
        return np.array(self._x[:self.n])

    def step(self, t: float, h: float) -> None:
        """Co-simulation: one communication step from ``t`` over ``h`` (s).

        Parameters
        ----------
        t, h : float
            s.

        Raises
        ------
        NumericalError
            When the FMU reports a fault (its log names the net and time).
        """
        try:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        except Exception as exc:  # FMPy raises on an error status
            said = self.messages[-1] if self.messages else str(exc)
            raise NumericalError(f"the FMU stopped in the step from t = {t:.6g} s: {said}",
                                 at=t) from None

    def close(self) -> None:
        """Terminate, free the instance and remove the extracted files."""
        try:
            self.fmu.terminate()
            self.fmu.freeInstance()
        finally:
            shutil.rmtree(self.folder, ignore_errors=True)


def _outputs(runner: FmuRunner, time, states_at) -> dict:
    """The rig's output columns read from the FMU at each time (``states_at(k)`` sets the
    state and inputs of row ``k`` first)."""
    rows = []
    for k in range(len(time)):
        states_at(k)
        rows.append(runner.get(_columns(runner)))
    return _split(runner, np.array(rows))


def fmu_rig(path: str | Path, motion: StrutMotion, duration: float = 4.0, dt: float = 0.005,
            rtol: float = 1e-10, method: str = "LSODA", step: float = 1e-3,
            input_derivatives: bool = True, parameters: dict | None = None) -> RigResult:
    """A strut rig through an exported FMU.

    Model exchange: the FMU's derivatives are integrated by :func:`scipy.integrate.solve_ivp`
    with ``method`` and ``rtol`` (and the absolute tolerances of
    :func:`hydronet.timedomain.rig.run_rig`): the same integrator as hydronet's own rig.
    Co-simulation: communication steps of ``step`` (s), the inputs set at each
    communication point (with their first derivatives in FMI 2 when
    ``input_derivatives``).

    Parameters
    ----------
    path : str or Path
        The FMU.
    motion : StrutMotion
        The struts' motion.
    duration, dt : float
        s; outputs every ``dt`` (a multiple of ``step`` for co-simulation).
    rtol : float
        Relative tolerance (model exchange).
    method : str
        solve_ivp method (model exchange).
    step : float
        Communication step (s, co-simulation).
    input_derivatives : bool
        Hand FMI 2 co-simulation the inputs' rates.
    parameters : dict, optional
        Parameter values to set (name -> SI value).

    Returns
    -------
    RigResult
        A co-simulation FMU that reports a fault ends the run there: ``status`` holds its
        message (naming the net or accumulator and the time).
    """
    runner = FmuRunner(path)
    try:
        runner.start(parameters)
        time = np.arange(0.0, duration + 0.5 * dt, dt)
        xs, xd = motion.displacement(time), motion.velocity(time)
        if not runner.cs:
            from scipy.integrate import solve_ivp
            x0 = runner.initial_states()
            atol = rtol * np.array([1e5 if s.endswith("pressure") else FLOW_SCALE
                                    for s in runner.states])

            def rates(t, s):
                runner.set_inputs(motion.displacement(t), motion.velocity(t))
                return runner.derivatives(t, s)

            if runner.n:
                sol = solve_ivp(rates, (0.0, time[-1]), x0, method=method, t_eval=time,
                                rtol=rtol, atol=atol)
                states = sol.y.T
            else:
                states = np.zeros((time.size, 0))

            def at(k):
                runner.set_inputs(xs[k], xd[k])
                runner.derivatives(time[k], states[k])
        else:
            every = int(round(dt / step))
            if every < 1 or abs(every * step - dt) > 1e-9 * dt:
                raise HydronetError(f"dt {dt} s must be a multiple of the step {step} s")
            stored = []

            n_steps = int(round(time[-1] / step))
            status = "ok"
            for k in range(n_steps + 1):
                t = k * step
                runner.set_inputs(motion.displacement(t), motion.velocity(t))
                if k % every == 0:
                    stored.append(runner.get(_columns(runner)))
                if k == n_steps:
                    break
                if input_derivatives and not runner.fmi3:
                    runner.fmu.setRealInputDerivatives(
                        runner.refs(INPUTS), [1] * 8,
                        list(np.r_[motion.velocity(t), motion.acceleration(t)]))
                try:
                    runner.step(t, step)
                except NumericalError as exc:   # a fault: keep the rows before it
                    status = str(exc)
                    break
            out = _split(runner, np.array(stored))
            time = time[:len(stored)]
            xs, xd = xs[:len(stored)], xd[:len(stored)]
        if not runner.cs:
            out = _outputs(runner, time, at)
        return RigResult(time, xs, xd, out["force"], out["hydraulic_force"], out["pressure"],
                         out["gas_volume"], out["nets"], out["accumulators"],
                         status if runner.cs else "ok")
    finally:
        runner.close()


def _names(runner: FmuRunner):
    names = [v.name for v in runner.md.modelVariables]
    nets = [n[5:-9] for n in names if n.startswith("nets.") and n.endswith(".pressure")]
    accs = [n[:-11] for n in names if n.endswith(".gas_volume")]
    return nets, accs


def _columns(runner: FmuRunner) -> list[str]:
    nets, accs = _names(runner)
    return ([f"{c}.force" for c in CORNERS] + [f"{c}.hydraulic_force" for c in CORNERS]
            + [f"nets.{n}.pressure" for n in nets] + [f"{a}.gas_volume" for a in accs])


def _split(runner: FmuRunner, table: np.ndarray) -> dict:
    nets, accs = _names(runner)
    return dict(force=table[:, :4], hydraulic_force=table[:, 4:8],
                pressure=table[:, 8:8 + len(nets)], gas_volume=table[:, 8 + len(nets):],
                nets=nets, accumulators=accs)
