"""The integrator compiled together with the generated kernel: a whole run is one call.

With the ``fast`` extra the numba kernel module of a topology (:mod:`hydronet.timedomain.kernel`)
also holds ``integrate`` (its source: :mod:`hydronet.timedomain.integrator_source`), which
runs

- the embedded explicit pair of Dormand and Prince, 5(4), with its fourth-order dense
  output, while the run is not stiff; Hairer's stiffness test (the step times the local
  Lipschitz estimate from the last two stages beyond 3.25, for 15 accepted steps without
  six calm ones in a row between) hands the run to
- ROS34PW2 (Rang and Angermann 2005), a Rosenbrock-W method: four stages, order 3 with an
  embedded order-2 error estimate, L-stable, and of full order for *any* approximation of
  the Jacobian. Its Jacobian keeps only the stiff columns (states whose own rate
  ``|df_j/dy_j|`` exceeds :data:`FAST`, by forward differences: the wheel spins under tyre
  slip, oil-only pressures), so each stage solves a system of that size only, and the
  inputs' time derivative is left out, which a W-method allows. The columns are refreshed
  every ten steps and after a rejected step, the set of stiff states every 200 steps; its
  output is by cubic Hermite interpolation (the rates at both ends are the next step's
  first stage). It hands the run back to the explicit pair once its steps have stayed well
  inside the explicit method's stability bound (the step times the stiff block's Gershgorin
  bound below 1 for 15 steps, after at least 50): a run stiff only while the tyres slide
  (the fishhook's counter-steer) goes back to the cheaper steps afterwards.

Every step ends on the inputs' kinks (the manoeuvre's break points, a road profile's
samples), where the solution's derivatives jump, so no input (a bump) is stepped over; unlike
LSODA's, the steps are not bounded by the output interval (in straight running they grow
past it, and the samples come from the dense output). After each output sample the loop
tests the run's stop conditions
(:func:`stop_checks`: at rest, rollover, a net's gas empty or its pressure out of range)
and a non-finite state, and ends there; the caller words the event from the samples as for
the other engines.

Inputs are a table (:func:`input_table`): the manoeuvre's and road's values at their break
points (where they kink or jump; a road profile at its samples) and, for smooth inputs, on a
uniform grid, interpolated linearly.

``integrate`` releases the GIL: :func:`hydronet.timedomain.batch.simulate_batch` runs many
designs on threads, one compiled call each, over the cores.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.timedomain.vehicle14 import N_INPUTS, TARGET_SPEED

FAST = 100.0
"""The own rate (1/s) above which a state's Jacobian column is kept."""

INPUT_STEP = 1e-3
"""Spacing (s) of the uniform part of an input table."""

STATUS = {0: "ok", 1: "stopped at an event", 2: "step size underflow", 3: "too many steps",
          4: "state not finite"}
"""The compiled integrator's status codes."""



def input_table(inputs, manoeuvre, road, speed: float, wheelbase: float, duration: float,
                step: float = INPUT_STEP):
    """The inputs (:data:`~hydronet.timedomain.vehicle14.INPUTS`) tabulated for the compiled
    integrator, exact where they are piecewise linear; the road rates are not tabulated but
    taken in the loop as the slope of the span of the heights (exact for a profile).

    A piecewise-linear manoeuvre (:attr:`Manoeuvre.linear`) is tabulated at its break
    points alone, another at its break points and every ``step``; a road profile at the
    times its front and rear wheels reach the profile's samples (evaluated for all at once);
    a rig input at its break points and every ``step``. A jump is tabulated on both sides.

    Parameters
    ----------
    inputs : callable
        ``inputs(t)`` -> the inputs at time ``t`` (s): steer (rad), drive torques FL..RR
        (N m), brake torques FL..RR (N m), road heights FL..RR (m), their rates (m/s), the
        target speed (m/s).
    manoeuvre : Manoeuvre
    road : RoadInput
    speed : float
        Forward speed (m/s) of the road profile.
    wheelbase : float
        Axle distance (m) delaying the rear wheels.
    duration : float
        Length of the run (s).
    step : float
        Spacing (s) of the uniform part of a smooth input.

    Returns
    -------
    (ndarray, ndarray, ndarray)
        Times (s, increasing from 0 to at least ``duration``) and the inputs there
        (samples x N_INPUTS), to be interpolated linearly; and the times (s, increasing, ending
        with infinity) where an input kinks or jumps, where the integrator ends a step.
    """
    from hydronet.timedomain.inputs import _none
    uniform = np.arange(0.0, duration + step, step)

    def points(breaks, linear):
        out = [0.0, duration]
        for b in breaks:
            if b is not None and 0.0 < b < duration:
                out += [b - 1e-9, b]
        return np.concatenate([np.asarray(out, float), [] if linear else uniform])

    t_m = np.unique(points(manoeuvre.breaks, manoeuvre.linear))
    if road.road is not None and speed > 0:
        x = np.asarray(road.road.distance, float)
        knots = np.concatenate([x / speed, (x + wheelbase) / speed])
        ends = np.array([x[0], x[-1]])   # the profile's ends may jump from the zero outside
        road_kinks = np.concatenate([knots, ends / speed, (ends + wheelbase) / speed])
        road_kinks = road_kinks[(road_kinks > 0) & (road_kinks < duration)]
        knots = np.concatenate([knots, ends / speed - 1e-9, (ends + wheelbase) / speed - 1e-9,
                                ends / speed + 1e-9, (ends + wheelbase) / speed + 1e-9])
        t_r = np.unique(np.concatenate([[0.0, duration], knots[(knots > 0) & (knots < duration)]]))
    else:
        t_r = np.unique(points(road.breaks, road.heights is _none))
    times = np.unique(np.concatenate([t_m, t_r]))
    kinks = [b for b in manoeuvre.breaks if b is not None and 0.0 < b < duration]
    if road.road is not None and speed > 0:
        kinks += list(road_kinks)
    else:
        kinks += [b for b in road.breaks if b is not None and 0.0 < b < duration]
    kinks = np.unique(np.concatenate([np.asarray(kinks, float), [np.inf]]))
    table = np.zeros((len(times), N_INPUTS))   # the road rates are the spans' slopes
    driver = np.array([np.array(inputs(t), float) for t in t_m])
    for j in (*range(9), TARGET_SPEED):
        table[:, j] = np.interp(times, t_m, driver[:, j])
    if road.road is not None and speed > 0:
        table[:, 9:13] = road.road.wheel_inputs(times, speed, wheelbase)
    else:
        heights = np.array([np.array(inputs(t), float)[9:13] for t in t_r])
        for j in range(4):
            table[:, 9 + j] = np.interp(times, t_r, heights[:, j])
    return times, table, kinks


def stop_checks(vehicle, rest: float, rollover: float):
    """The stop conditions of a run as arrays for the compiled loop: ``(kinds, index,
    value)``, the same conditions as the samples' check in
    :mod:`hydronet.timedomain.simulate` (at rest, rollover, each compliant net's gas floor
    and pressure ceiling).

    Parameters
    ----------
    vehicle : FourteenDOF
        The vehicle and design.
    rest : float
        The speed (m/s) at which the car is at rest.
    rollover : float
        The roll angle (rad) of a rollover
        (:func:`hydronet.timedomain.events.rollover_angle`).

    Returns
    -------
    tuple of ndarray
        Kinds (0 speed, 1 roll, 2 floor, 3 ceiling), state indices and values (SI units).
    """
    from hydronet.timedomain.network import VAPOUR
    net = vehicle.network
    kinds, index, value = [0, 1], [0, 8], [rest, rollover]
    for k, i in enumerate(net.compliant):
        floor = min(g[1] for g in net.gases[i]) if net.gases[i] else 2 * VAPOUR
        kinds += [2, 3]
        index += [24 + k, 24 + k]
        value += [floor, 1e3 * max(net.p_static[i], 1e5)]
    return (np.array(kinds, np.int64), np.array(index, np.int64), np.array(value, float))


METHODS = {"auto": 0, "rosw": 1}
"""``auto``: Dormand-Prince 5(4), handing over to ROS34PW2 when the run turns stiff;
``rosw``: ROS34PW2 throughout."""


def run(kernel, vehicle, y0, times_u, table, kinks, tout, rtol: float, atol, rest: float,
        rollover: float, max_steps: int | None = None, method: str = "auto"):
    """One run of the compiled integrator.

    Parameters
    ----------
    kernel : Kernel
        A numba kernel of the vehicle's topology.
    vehicle : FourteenDOF
        The vehicle and design (its stop conditions).
    y0 : ndarray
        Initial state (SI units).
    times_u, table, kinks : ndarray
        The input table and its kinks (:func:`input_table`).
    tout : ndarray
        Output times (s), increasing from the start.
    rtol : float
        Relative tolerance.
    atol : ndarray
        Absolute tolerance per state (SI units).
    rest : float
        The at-rest speed (m/s).
    rollover : float
        The rollover roll angle (rad).
    max_steps : int, optional
        Steps (accepted and rejected) before the run is given up; default
        :func:`step_budget`.
    method : {"auto", "rosw"}
        See :data:`METHODS`.

    Returns
    -------
    (ndarray, ndarray, int, dict)
        Output times and states reached, the status code (:data:`STATUS`) and the effort
        (:func:`effort`).
    """
    kinds, index, value = stop_checks(vehicle, rest, rollover)
    max_steps = step_budget(len(tout)) if max_steps is None else max_steps
    ys = np.empty((len(tout), len(y0)))
    work = np.zeros(WORK)
    rows, status = kernel.integrate(np.asarray(y0, float), kernel.p, times_u, table,
                                    np.asarray(kinks, float), np.asarray(tout, float), float(rtol),
                                    np.asarray(atol, float), kinds, index, value,
                                    int(max_steps), FAST, METHODS[method], ys, work)
    return np.asarray(tout)[:rows], ys[:rows], int(status), effort(work)


WORK = 7
"""Entries of the compiled loop's effort record (:func:`effort`)."""


def effort(work) -> dict:
    """The compiled loop's effort record in words.

    Parameters
    ----------
    work : ndarray, shape (WORK,)
        As the loop fills it.

    Returns
    -------
    dict
        steps, rhs_calls, rejected, jacobian_refreshes, reached (s), stiff_from (s, the
        first hand-over to the stiff method, or None) and handovers (how many).
    """
    return {"steps": int(work[0]), "rhs_calls": int(work[1]), "rejected": int(work[2]),
            "jacobian_refreshes": int(work[3]), "reached": float(work[4]),
            "stiff_from": None if work[5] < 0 else float(work[5]),
            "handovers": int(work[6])}


def step_budget(samples: int) -> int:
    """Steps a run may take before it is given up: 20,000 per output interval, as LSODA's
    ``mxstep``, and at least two million.

    Parameters
    ----------
    samples : int
        Output samples of the run.

    Returns
    -------
    int
    """
    return max(2_000_000, 20_000 * int(samples))
