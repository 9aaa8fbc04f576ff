"""Frequency and step responses of a coupled linear system.

Stage: linear; may import hydronet.statics and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from hydronet.linear.coupler import LinearSystem
from hydronet.linear.exact import admittance_change, close_lines, end_states, port_matrices
from hydronet.tables import Tidy


@dataclass(repr=False)
class FrequencyResponse(Tidy):
    """``H(j w) = C (j w I - A)^-1 B + D`` at frequencies ``frequency_hz``.

    ``H`` has shape ``(frequencies, outputs, inputs)`` (batch axes first for a batch).

    Attributes
    ----------
    name : str
        Configuration name.
    frequency_hz : ndarray
        Frequencies (Hz).
    H : ndarray, complex
        Response of each output per unit of each input (output unit / input unit).
    inputs, outputs : tuple of str
        Input and output names, the order of the last two axes of ``H``.
    input_units, output_units : dict
        Name -> unit (``m``, ``N m``; ``m``, ``rad``, ``N``, ``m/s^2``, ...).
    colour : str or None
        The configuration's plot colour.
    """

    name: str
    frequency_hz: np.ndarray
    H: np.ndarray
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    input_units: dict[str, str]
    output_units: dict[str, str]
    colour: str | None = None

    def response(self, output: str, input: str) -> np.ndarray:
        """Complex response of one output per unit of one input.

        Parameters
        ----------
        output : str
            An output name of :attr:`outputs` (unit in :attr:`output_units`).
        input : str
            An input name of :attr:`inputs` (unit in :attr:`input_units`).

        Returns
        -------
        ndarray, complex
            ``H`` at every frequency (batch axes first), in :meth:`unit`.
        """
        return self.H[..., self.outputs.index(output), self.inputs.index(input)]

    def magnitude(self, output: str, input: str) -> np.ndarray:
        """Magnitude ``|H|`` of one output per unit of one input.

        Parameters
        ----------
        output : str
            An output name of :attr:`outputs` (unit in :attr:`output_units`).
        input : str
            An input name of :attr:`inputs` (unit in :attr:`input_units`).

        Returns
        -------
        ndarray
            ``|H|`` at every frequency, in :meth:`unit`.
        """
        return np.abs(self.response(output, input))

    def magnitude_db(self, output: str, input: str) -> np.ndarray:
        """Magnitude ``20 log10 |H|`` of one output per unit of one input.

        Parameters
        ----------
        output : str
            An output name of :attr:`outputs` (unit in :attr:`output_units`).
        input : str
            An input name of :attr:`inputs` (unit in :attr:`input_units`).

        Returns
        -------
        ndarray
            dB re 1 :meth:`unit` at every frequency (floored at -6000 dB for a zero).
        """
        return 20 * np.log10(np.maximum(self.magnitude(output, input), 1e-300))

    def phase_deg(self, output: str, input: str) -> np.ndarray:
        """Phase of one output relative to one input, unwrapped along frequency.

        Parameters
        ----------
        output : str
            An output name of :attr:`outputs` (unit in :attr:`output_units`).
        input : str
            An input name of :attr:`inputs` (unit in :attr:`input_units`).

        Returns
        -------
        ndarray
            Phase (deg) at every frequency.
        """
        return np.degrees(np.unwrap(np.angle(self.response(output, input)), axis=-1))

    def unit(self, output: str, input: str) -> str:
        """Unit of the response of one output to one input.

        Parameters
        ----------
        output : str
            An output name of :attr:`outputs` (unit in :attr:`output_units`).
        input : str
            An input name of :attr:`inputs` (unit in :attr:`input_units`).

        Returns
        -------
        str
            ``"<output unit>/<input unit>"``, e.g. ``"N/m"`` or ``"rad/N m"``.
        """
        return f"{self.output_units[output]}/{self.input_units[input]}"

    def rows(self, output: str | None = None, input: str | None = None) -> list[dict]:
        """One row per frequency and output/input pair (default every pair): magnitude,
        magnitude (dB), phase (deg) and unit.

        Parameters
        ----------
        output : str, optional
            Only this output (unit in :attr:`output_units`); every output when omitted.
        input : str, optional
            Only this input (unit in :attr:`input_units`); every input when omitted.

        Returns
        -------
        list of dict
            Keys ``configuration``, ``output``, ``input``, ``frequency_hz`` (Hz),
            ``magnitude`` (in ``unit``), ``magnitude_db`` (dB), ``phase_deg`` (deg), ``unit``.

        Raises
        ------
        ValueError
            For the response of a batch of designs.
        """
        if np.ndim(self.H) > 3:
            raise ValueError("rows() takes the response of one design")
        pairs = [(o, i) for o in ([output] if output else self.outputs)
                 for i in ([input] if input else self.inputs)]
        rows = []
        for o, i in pairs:
            mag, db, ph = self.magnitude(o, i), self.magnitude_db(o, i), self.phase_deg(o, i)
            rows += [{"configuration": self.name, "output": o, "input": i,
                      "frequency_hz": float(f), "magnitude": float(m), "magnitude_db": float(d),
                      "phase_deg": float(p), "unit": self.unit(o, i)}
                     for f, m, d, p in zip(self.frequency_hz, mag, db, ph)]
        return rows

    def __repr__(self) -> str:
        f = self.frequency_hz
        return (f"FrequencyResponse({self.name!r}, {len(f)} frequencies {f[0]:.3g}-{f[-1]:.3g} "
                f"Hz, outputs {list(self.outputs)}, inputs {list(self.inputs)})")

    def to_dict(self, output: str | None = None, input: str | None = None) -> dict:
        """JSON-ready response of one output to one input, or of every pair.

        Parameters
        ----------
        output : str, optional
            An output name of :attr:`outputs` (unit in :attr:`output_units`).
        input : str, optional
            An input name of :attr:`inputs` (unit in :attr:`input_units`). Without both, the
            result holds ``frequency_hz`` and every pair under ``"responses"``.

        Returns
        -------
        dict
            ``file`` (the configuration name), ``magnitude`` (in ``unit``), ``magnitude_db``
            (dB), ``phase_deg`` (deg) and ``unit`` of the pair.
        """
        if output is None or input is None:
            return {"name": self.name, "frequency_hz": self.frequency_hz.tolist(),
                    "responses": [{"output": o, "input": i, **self.to_dict(o, i)}
                                  for o in self.outputs for i in self.inputs]}
        return {"file": self.name, "magnitude": self.magnitude(output, input).tolist(),
                "magnitude_db": self.magnitude_db(output, input).tolist(),
                "phase_deg": self.phase_deg(output, input).tolist(),
                "unit": self.unit(output, input)}


def frequency_response(system: LinearSystem, frequency_hz: np.ndarray,
                       inputs=None, outputs=None) -> FrequencyResponse:
    """Frequency response, vectorised over frequency.

    Distributed pipes are exact: their modal branches are corrected to the four-pole matrix
    at every frequency (:mod:`hydronet.linear.exact`).

    The states are balanced (pressures in Pa beside displacements in m), then one
    eigen-decomposition ``A = V diag(lambda) V^-1`` gives
    ``H = (C V) diag(1 / (j w - lambda)) (V^-1 B) + D`` for all frequencies at once; a design
    whose ``V`` is ill-conditioned is solved directly, frequency block by block.

    Parameters
    ----------
    system : LinearSystem
        One design or a batch (from :func:`~hydronet.linear.coupler.couple`).
    frequency_hz : array_like
        Frequencies (Hz), 1-D.
    inputs : sequence of str, optional
        Input names to keep (m or N m; see :meth:`LinearSystem.select`); every input when
        omitted.
    outputs : sequence of str, optional
        Output names to keep; every output when omitted.

    Returns
    -------
    FrequencyResponse
        ``H`` of shape ``(*batch, frequencies, outputs, inputs)``, each entry in output
        unit per input unit.
    """
    from scipy.linalg import matrix_balance

    sys = system.select(inputs, outputs)
    w = 2j * np.pi * np.asarray(frequency_hz, float)
    names = sys
    ends = end_states(sys.lines)
    if ends:  # flows into and pressures of the distributed pipes' end nets ride along
        bw, cp = port_matrices(sys, ends)
        ny, nu = len(sys.outputs), len(sys.inputs)
        sys = replace(sys, B=np.concatenate([np.broadcast_to(sys.B, bw.shape[:-1] + (nu,)),
                                             bw], axis=-1),
                      C=np.concatenate([np.broadcast_to(sys.C, sys.batch + sys.C.shape[-2:]),
                                        np.broadcast_to(cp, sys.batch + cp.shape)], axis=-2),
                      D=np.zeros(sys.batch + (ny + len(ends), nu + len(ends))))
        sys.D[..., :ny, :nu] = names.D
    first = sys.A.reshape((-1,) + sys.A.shape[-2:])[0]
    _, (scale, _) = matrix_balance(first, permute=False, separate=True)  # Pa against m
    a = sys.A / scale[:, None] * scale[None, :]
    b = sys.B / scale[:, None]
    c = sys.C * scale[None, :]
    lam, vec = np.linalg.eig(a)
    good = np.linalg.cond(vec) < 1e8
    cv = c @ vec
    vb = np.linalg.solve(vec, b.astype(complex))
    res = 1.0 / (w[:, None] - lam[..., None, :])  # (..., f, k)
    h = (cv[..., None, :, :] * res[..., :, None, :]) @ vb[..., None, :, :] \
        + sys.D[..., None, :, :]
    if not np.all(good):  # defective or nearly so: solve those designs directly
        eye = np.eye(a.shape[-1])
        for idx in zip(*np.nonzero(~np.atleast_1d(good))):
            at = a[idx] if sys.batch else a
            for k in range(0, len(w), 256):
                wk = w[k:k + 256]
                x = np.linalg.solve(wk[:, None, None] * eye - at,
                                    np.broadcast_to(b[idx] if sys.batch else b,
                                                    (len(wk),) + b.shape[-2:]).astype(complex))
                block = (c[idx] if sys.batch else c) @ x + (sys.D[idx] if sys.batch else sys.D)
                if sys.batch:
                    h[idx][k:k + 256] = block
                else:
                    h[k:k + 256] = block
    if ends:
        h = close_lines(h, ny, nu, admittance_change(sys.lines, ends, w, sys.batch))
    return FrequencyResponse(names.name, np.asarray(frequency_hz, float), h, names.inputs,
                             names.outputs, names.input_units, names.output_units,
                             names.colour)


@dataclass(repr=False)
class StepResponse(Tidy):
    """Response to a step of one input: ``y`` has shape ``(times, outputs)``.

    Attributes
    ----------
    name : str
        Configuration name.
    time : ndarray
        Sample times from the step (s).
    y : ndarray
        Output time histories, units in ``output_units``.
    input : str
        The stepped input.
    amplitude : float
        Step size, in ``input_unit`` (m or N m).
    outputs : tuple of str
        Output names, the order of the columns of ``y``.
    output_units : dict
        Output name -> unit.
    input_unit : str
        Unit of ``input``.
    colour : str or None
        The configuration's plot colour.
    """

    name: str
    time: np.ndarray
    y: np.ndarray
    input: str
    amplitude: float
    outputs: tuple[str, ...]
    output_units: dict[str, str]
    input_unit: str
    colour: str | None = None

    def output(self, name: str) -> np.ndarray:
        """The time history of one output (its unit in ``output_units``).

        Parameters
        ----------
        name : str
            An output name of :attr:`outputs`.

        Returns
        -------
        ndarray
            One value per entry of :attr:`time`, in ``output_units[name]``.
        """
        return self.y[:, self.outputs.index(name)]

    def rows(self) -> list[dict]:
        """One row per time step: time (s) and every output (unit in the column name)."""
        names = [f"{o} ({self.output_units[o]})" for o in self.outputs]
        return [{"configuration": self.name, "time_s": float(t),
                 **{n: float(v) for n, v in zip(names, row)}}
                for t, row in zip(self.time, self.y)]

    def __repr__(self) -> str:
        return (f"StepResponse({self.name!r}, step {self.amplitude:g} {self.input_unit} in "
                f"{self.input}, {len(self.time)} samples to {self.time[-1]:g} s, outputs "
                f"{list(self.outputs)})")

    def to_dict(self) -> dict:
        """JSON-ready step (input, amplitude and its unit), times (s), outputs and units."""
        return {"file": self.name, "input": self.input, "amplitude": self.amplitude,
                "input_unit": self.input_unit, "time_s": self.time.tolist(),
                "outputs": {o: self.output(o).tolist() for o in self.outputs},
                "units": {o: self.output_units[o] for o in self.outputs}}


def step_response(system: LinearSystem, input: str, amplitude: float = 1.0,
                  duration: float = 3.0, dt: float = 1e-3, outputs=None) -> StepResponse:
    """Response from rest to a step of ``amplitude`` in ``input`` at t = 0.

    Exact discretisation of the linear system (matrix exponential of the augmented
    ``[[A, B], [0, 0]] dt``), so the result does not depend on a solver tolerance.

    Parameters
    ----------
    system : LinearSystem
        One design (no batch axes), from :func:`~hydronet.linear.coupler.couple`.
    input : str
        The input stepped (an entry of ``system.inputs``).
    amplitude : float
        Step size in the input's unit (m for a road input, N m for a moment).
    duration : float
        Length of the record (s).
    dt : float
        Sample interval (s).
    outputs : sequence of str, optional
        Output names to keep; every output when omitted.

    Returns
    -------
    StepResponse
        ``round(duration / dt) + 1`` samples from t = 0 (s), outputs in their units.

    Raises
    ------
    ValueError
        For a batch of designs.
    """
    from scipy.linalg import expm

    sys = system.select([input], outputs)
    if sys.batch:
        raise ValueError("step_response takes one design")
    n = sys.A.shape[0]
    aug = np.zeros((n + 1, n + 1))
    aug[:n, :n], aug[:n, n:] = sys.A, sys.B
    e = expm(aug * dt)
    phi, gamma = e[:n, :n], e[:n, n] * amplitude
    steps = int(round(duration / dt)) + 1
    x = np.zeros((steps, n))
    for k in range(1, steps):
        x[k] = phi @ x[k - 1] + gamma
    y = x @ sys.C.T + sys.D[:, 0] * amplitude
    y[0] = 0.0 if not np.any(sys.D) else y[0]  # the step starts at t = 0+
    return StepResponse(sys.name, np.arange(steps) * dt, y, input, amplitude, sys.outputs,
                        sys.output_units, sys.input_units.get(input, ""), sys.colour)
