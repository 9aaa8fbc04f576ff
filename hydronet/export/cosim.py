"""Co-simulation of an exported network with hydronet's 14-DOF body and tyres.

The FMU is the suspension: every communication step the body hands it the four struts'
displacements and velocities and takes back their forces (hydraulic and mechanical); the
body, wheels and tyres of :class:`~hydronet.timedomain.vehicle14.FourteenDOF` integrate over
the step with those forces held (classical fixed-step RK4), the FMU integrates itself
(co-simulation) over the same step. This is how an engineer's own vehicle model uses the
FMU, with hydronet's vehicle standing in for it: ``tests/test_export.py`` checks that a
fishhook run this way gives the peak roll of ``hydronet simulate``.

Stage: export; may import hydronet.design and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hydronet.errors import HydronetError
from hydronet.export.drive import FmuRunner
from hydronet.circuit.components import CORNERS
from hydronet.statics.model import SuspensionModel
from hydronet.timedomain.vehicle14 import FourteenDOF

FORCES = [f"{c}.force" for c in CORNERS]


class HeldForces:
    """The network side of the body: strut forces set from outside, no states."""

    size = 0
    compliant: list[int] = []
    names: list[str] = []

    def __init__(self):
        self.force = np.zeros(4)

    def initial_state(self) -> np.ndarray:
        """No states.

        Returns
        -------
        numpy.ndarray
        """
        return np.zeros(0)

    def rates(self, state, xdot, t=0.0):
        """(no rates, the held strut forces (N), no pressures).

        Parameters
        ----------
        state, xdot : numpy.ndarray
            Unused.
        t : float
            Unused.

        Returns
        -------
        tuple
        """
        return np.zeros(0), self.force, np.zeros(0)

    def mechanical_force(self, x, xdot) -> np.ndarray:
        """Zero: the FMU's forces include the springs, dampers and bars.

        Parameters
        ----------
        x, xdot : numpy.ndarray
            Unused.

        Returns
        -------
        numpy.ndarray
        """
        return np.zeros(4)


@dataclass
class CoSimulation:
    """A co-simulated run.

    Attributes
    ----------
    time : numpy.ndarray
        Communication points (s).
    roll : numpy.ndarray
        Body roll angle (rad, ISO 8855: positive lifts the left side).
    states : numpy.ndarray
        The body's states at each point (:meth:`FourteenDOF.initial_state` order).
    force : numpy.ndarray, shape (n, 4)
        The FMU's strut forces (N).
    """

    time: np.ndarray
    roll: np.ndarray
    states: np.ndarray
    force: np.ndarray


def cosimulate(fmu: str | Path, model: SuspensionModel, manoeuvre, speed: float,
               duration: float, step: float = 1e-3, mu: float = 1.0) -> CoSimulation:
    """Run ``manoeuvre`` with the FMU as the suspension of ``model``'s 14-DOF vehicle.

    Parameters
    ----------
    fmu : str or Path
        A co-simulation FMU exported from ``model``'s circuit.
    model : SuspensionModel
        The suspension (its vehicle and the static state the body starts from).
    manoeuvre : Manoeuvre
        Open-loop driver inputs (:mod:`hydronet.timedomain.inputs`), on a flat road.
    speed : float
        Entry speed (m/s).
    duration : float
        s.
    step : float
        Communication step (s): motion and force are exchanged this often.
    mu : float
        Road friction coefficient.

    Returns
    -------
    CoSimulation

    Raises
    ------
    HydronetError
        For a model-exchange FMU or a closed-loop manoeuvre.
    """
    from hydronet.timedomain.simulate import prepare
    run = prepare(model, manoeuvre, None, speed, duration, step, 1e-6, mu, None, "reference")
    if run.driver is not None:
        raise HydronetError("co-simulation takes open-loop manoeuvres (no path driver)")
    held = HeldForces()
    body = FourteenDOF(model, run.vehicle.tyre, mu, network=held)
    runner = FmuRunner(fmu)
    if not runner.cs:
        runner.close()
        raise HydronetError(f"{fmu}: a model-exchange FMU; co-simulation needs --kind cs")
    inputs = run.inputs
    try:
        runner.start()
        y = body.initial_state(speed)
        n = int(round(duration / step))
        times, states, forces = [], [], []

        def strut(y):
            z, zd, phi, phid, th, thd = y[6], y[7], y[8], y[9], y[10], y[11]
            xs = y[12:16] - (z + body.y * phi - body.x * th)
            xsd = y[16:20] - (zd + body.y * phid - body.x * thd)
            return xs, xsd

        def f(t, y):
            return body.evaluate(t, y, inputs(t).copy())[0]

        for k in range(n + 1):
            t = k * step
            xs, xsd = strut(y)
            runner.set_inputs(xs, xsd)
            held.force = runner.get(FORCES)
            times.append(t)
            states.append(y.copy())
            forces.append(held.force.copy())
            if k == n:
                break
            k1 = f(t, y)
            k2 = f(t + step / 2, y + step / 2 * k1)
            k3 = f(t + step / 2, y + step / 2 * k2)
            k4 = f(t + step, y + step * k3)
            runner.step(t, step)
            y = y + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        states = np.array(states)
        return CoSimulation(np.array(times), states[:, 8], states, np.array(forces))
    finally:
        runner.close()
