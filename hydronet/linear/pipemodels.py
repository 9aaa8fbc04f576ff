"""A circuit's pipe as a small network of lumped parts, for every model of the pipe.

Every model (the pipe's ``model`` key) becomes the same kind of description
(:class:`PipeNetwork`): internal nodes with compliance to ground, compliance added at the
two ends, and branches, each with a flow state, a resistance, an inertance and optionally a
compliance in series (a pressure state). Node 0 is the net at port ``a``, node 1 the net at
port ``b``, nodes ``2, 3, ...`` the internal ones. A branch's flow ``Q`` leaves node ``a``
and enters node ``b`` (``sign`` +1), or leaves both (``sign`` -1); it is driven by
``dp_a - sign dp_b - p_c`` (changes from the static pressure, ``p_c`` the series
compliance's pressure)::

    I Q' = dp_a - sign dp_b - p_c - R Q,        C p_c' = Q

Each branch stores ``I Q^2 / 2 + C p_c^2 / 2`` and dissipates ``R Q^2``: every model is
passive by construction.

- ``lumped``: one branch ``(R, I)`` and half the line's compliance at each end (today's pipe).
- ``segments``: ``N`` pi-sections: ``N`` branches ``(R/N, I/N)``, ``N - 1`` internal nodes of
  compliance ``C/N`` and ``C/(2N)`` at each end.
- ``distributed``: the modal expansion of the transmission line. The admittance of a line of
  series impedance ``Z`` and shunt admittance ``Y`` per length has the exact expansion
  (``coth x = 1/x + sum 2x / (x^2 + k^2 pi^2)`` and the like for ``csch``)::

      Y_line = [[1, -1], [-1, 1]] / (L Z) + sum_k [[1, -s_k], [-s_k, 1]] / Z_k,
      Z_k = L Z / 2 + k^2 pi^2 / (2 L Y),      s_k = (-1)^k

  so mode 0 is the rigid oil column (Hagen-Poiseuille resistance, plug-flow inertance) and
  mode ``k`` a branch of resistance and inertance half the line's, taken from the
  frequency-dependent friction at the mode's frequency ``f_k = k c / (2 L)``, in series with
  the compliance ``2 C / (k^2 pi^2)``; odd modes draw oil from both ends (``s_k = -1``), even
  ones pass it through. The modes up to twice the frequency of interest are kept, and more
  until the whole is within 2 % of the exact line up to that frequency
  (:data:`MODE_TOLERANCE`) or two more improve it by less than a tenth (near a resonance the
  friction taken at each mode's own frequency limits it); the compliance of the odd modes
  left out is added at the ends, so that the line holds exactly its oil at every pressure
  (the static stiffness is exact, whatever the count).

Every piece of line (a segment, the column of mode 0) carries its oil with laminar friction
that depends on frequency, as parallel branches (:func:`profile_branches`); only ``lumped``
keeps today's single Hagen-Poiseuille branch. The counts follow from the frequency of
interest ``f`` (the pipe's ``max_frequency``): a lumped piece's admittance is off the exact
lossless line by about ``theta^2 / 6`` at ``theta = 2 pi f L / c``, and ``segments`` takes the
fewest segments each within 1 % of its piece up to ``f`` (:func:`segment_count`).

Stage: linear; may import hydronet.statics, hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq
from scipy.special import jn_zeros

from hydronet.errors import HydronetError, NumericalError
from hydronet.linear.lines import Line, line_admittance

MODE_SPAN = 2.0
"""The modes kept reach this multiple of the frequency of interest."""

MIN_MODES = 0
"""Modes kept at least (beyond those up to MODE_SPAN times the frequency of interest)."""

MODE_TOLERANCE = 0.02
"""A distributed pipe keeps modes until its time-domain form is within this relative error of
the exact line up to its frequency of interest."""

MAX_MODES = 512
"""At most this many modes per distributed pipe."""

MAX_BRANCHES = 2000
"""At most this many branches (flow states) per pipe: a larger model is refused."""

MAX_SEGMENTS = 256
"""At most this many segments are chosen automatically."""

MAX_PROFILE = 24
"""At most this many velocity-profile branches (beside their tail) per piece of line."""


def lumped_error(theta: float) -> float:
    """Largest relative error of a lumped lossless line's admittance entries against the
    exact ones, at ``theta = omega L / c``.

    Parameters
    ----------
    theta : float
        Electrical length (rad), in ``(0, pi)``.

    Returns
    -------
    float
        ``max(|(1/theta - theta/2) / cot theta - 1|, |sin theta / theta - 1|)`` (-).
    """
    own = abs((1 / theta - theta / 2) / (math.cos(theta) / math.sin(theta)) - 1)
    transfer = abs(math.sin(theta) / theta - 1)
    return max(own, transfer)


SEGMENT_LIMIT = brentq(lambda t: lumped_error(t) - 0.01, 1e-3, 1.5)
"""``theta`` (rad) where a lumped piece's admittance is 1 % off the exact lossless line:
about 0.24."""

LUMPED_TOLERANCE = 0.05
"""The lumped model's relative error past which ``check`` warns."""


def lumped_limit_frequency(pipe, fluid) -> float:
    """Lowest frequency (Hz) where a lumped pipe's admittance is 5 % off the exact line.

    The error is ``||Y_lumped - Y_line|| / ||Y_line||`` (Frobenius norms of the 2 x 2
    admittances, laminar friction that depends on frequency in ``Y_line``). For the lines of
    a suspension it is passed first by the velocity profile (the column's inertance is
    ``4/3 rho L / A`` at low frequency and its resistance grows with frequency), often well
    below the first resonance ``c / (2 L)``.

    Parameters
    ----------
    pipe : Pipe
        A pipe component (any model: judged as if it were lumped).
    fluid : Fluid
        The circuit's oil (density, viscosity and bulk modulus).

    Returns
    -------
    float
        Hz; ``inf`` when the error stays below 5 % up to 100 kHz.
    """
    lumped = _lumped(pipe, fluid)

    def error(log_f):
        s = 2j * np.pi * 10.0 ** np.atleast_1d(log_f)
        exact = line_admittance(lumped.line, s)
        diff = np.linalg.norm(lumped.end_admittance(s) - exact, axis=(-1, -2))
        return np.max(diff / np.linalg.norm(exact, axis=(-1, -2)), axis=tuple(
            range(diff.ndim - 1))) - LUMPED_TOLERANCE

    grid = np.linspace(-3.0, 5.0, 321)
    above = np.nonzero(error(grid) > 0)[0]
    if not above.size:
        return math.inf
    k = above[0]
    if k == 0:
        return 10.0 ** grid[0]
    return 10.0 ** brentq(lambda x: float(error(x)[0]), grid[k - 1], grid[k], xtol=1e-6)


def first_resonance(line: Line) -> float:
    """The line's first half-wave resonance ``c / (2 L)`` (Hz; the lowest over a batch).

    Parameters
    ----------
    line : Line

    Returns
    -------
    float
    """
    return float(np.min(line.wave_speed / (2 * line.length)))


def segment_count(line: Line, frequency: float) -> int:
    """Fewest lumped segments each within 1 % of its piece of lossless line up to
    ``frequency`` (electrical length at most :data:`SEGMENT_LIMIT`).

    The chain's resonances up to ``frequency`` are then within 0.25 % of the line's
    (``(theta / 2N)^2 / 6``) and its admittance within 2 % below the first resonance (tested).

    Parameters
    ----------
    line : Line
    frequency : float
        Highest frequency of interest (Hz).

    Returns
    -------
    int
        At least 1 (the largest over a batch of designs; at most :data:`MAX_SEGMENTS`).
    """
    theta = 2 * np.pi * frequency * float(np.max(line.length / line.wave_speed))
    return min(MAX_SEGMENTS, max(1, math.ceil(theta / SEGMENT_LIMIT)))


def mode_count(line: Line, frequency: float) -> int:
    """Modes of the distributed line kept in the time domain: those up to
    :data:`MODE_SPAN` times ``frequency``, at least :data:`MIN_MODES`.

    Parameters
    ----------
    line : Line
    frequency : float
        Highest frequency of interest (Hz).

    Returns
    -------
    int
        The count (the largest over a batch of designs).
    """
    first = np.min(line.wave_speed / (2 * line.length))   # Hz, mode 1
    return max(MIN_MODES, int(math.floor(MODE_SPAN * frequency / first)))


@dataclass
class Branch:
    """One flow path of a pipe's network (see the module docstring).

    Attributes
    ----------
    a, b : int
        Node indices (0 and 1 the ends, 2... internal).
    sign : int
        +1: the flow passes from ``a`` to ``b``; -1: it leaves both.
    resistance : float or ndarray
        Pa s/m^3.
    inertance : float or ndarray
        kg/m^4.
    compliance : float, ndarray or None
        Series compliance (m^3/Pa); None for none.
    label : str
        ``"segment 3"``, ``"mode 2"``, for state names.
    """

    a: int
    b: int
    sign: int
    resistance: object
    inertance: object
    compliance: object = None
    label: str = ""


@dataclass
class PipeNetwork:
    """A pipe as lumped parts (see the module docstring).

    Attributes
    ----------
    name : str
        The pipe.
    model : str
        Its model.
    end_compliance : float or ndarray
        Compliance added to each end's net (m^3/Pa).
    node_compliance : list
        Compliance of each internal node (m^3/Pa).
    branches : list of Branch
    line : Line or None
        The exact line (``None`` for a lumped pipe of incompressible oil).
    """

    name: str
    model: str
    end_compliance: object
    node_compliance: list = field(default_factory=list)
    branches: list = field(default_factory=list)
    line: Line | None = None

    @property
    def nodes(self) -> int:
        """Number of nodes: the two ends and the internal ones."""
        return 2 + len(self.node_compliance)

    def node_names(self) -> list[str]:
        """The internal nodes' net names, ``<pipe>:<k>`` (k from 1).

        Returns
        -------
        list of str
        """
        return [f"{self.name}:{k + 1}" for k in range(len(self.node_compliance))]

    def branch_names(self) -> list[str]:
        """Each branch's name: the pipe's for a single branch, else ``<pipe>:<label>``
        (``line_A_FL:mode_1``).

        Returns
        -------
        list of str
        """
        if len(self.branches) == 1:
            return [self.name]
        return [f"{self.name}:{br.label.replace(' ', '_')}" for br in self.branches]

    def end_admittance(self, s: np.ndarray) -> np.ndarray:
        """Admittance of these parts seen from the two ends, internal nodes eliminated.

        Parameters
        ----------
        s : ndarray of complex
            Laplace variables (1/s), not 0; any shape ``S``.

        Returns
        -------
        ndarray (*batch, *S, 2, 2) of complex
            Flows out of the end nets per their pressures (m^3/s per Pa), end compliances
            included.
        """
        s = np.asarray(s, complex)
        batch = np.broadcast_shapes(*[np.shape(x) for x in self._numbers()])
        grid = s.reshape((1,) * len(batch) + s.shape)
        n = self.nodes
        y = np.zeros(np.broadcast_shapes(batch + (1,) * s.ndim, grid.shape) + (n, n), complex)
        for i, c in enumerate([self.end_compliance] * 2 + list(self.node_compliance)):
            y[..., i, i] += grid * _expand(c, s.ndim)
        for br in self.branches:
            z = _expand(br.resistance, s.ndim) + grid * _expand(br.inertance, s.ndim)
            if br.compliance is not None:
                z = z + 1 / (grid * _expand(br.compliance, s.ndim))
            e = np.zeros(n)
            e[br.a] = 1.0
            e[br.b] = -float(br.sign)
            y += (1 / z)[..., None, None] * np.outer(e, e)
        if n == 2:
            return y
        inner = np.linalg.solve(y[..., 2:, 2:], y[..., 2:, :2])
        return y[..., :2, :2] - y[..., :2, 2:] @ inner

    def _numbers(self):
        out = [self.end_compliance, *self.node_compliance]
        for br in self.branches:
            out += [br.resistance, br.inertance] + ([br.compliance] if br.compliance
                                                    is not None else [])
        return out


def _expand(x, ndim: int):
    x = np.asarray(x)
    return x.reshape(x.shape + (1,) * ndim)


def realise(pipe, fluid) -> PipeNetwork:
    """The pipe's model as lumped parts.

    Parameters
    ----------
    pipe : Pipe
        A circuit's pipe component.
    fluid : Fluid
        The circuit's oil.

    Returns
    -------
    PipeNetwork
        For the pipe's ``model``; segments and modes counted from its ``segments`` or
        ``max_frequency`` keys.

    Raises
    ------
    HydronetError
        Naming the pipe, when the fluid lacks what the model needs.
    """
    if pipe.model != "lumped":
        numbers = [v for v in pipe.values.values() if not isinstance(v, str)] + [
            getattr(fluid, k) for k in ("density", "viscosity", "bulk_modulus")]
        if any(np.iscomplexobj(v) or np.ndim(v) for v in numbers):
            raise HydronetError(f"pipe {pipe.name}: its {pipe.model} model takes one design "
                                "of real values (not a batch, nor the complex steps of "
                                "sensitivities and calibration): use --pipes lumped for those")
    parts = _MODELS[pipe.model](pipe, fluid)
    if len(parts.branches) > MAX_BRANCHES:
        raise HydronetError(f"pipe {pipe.name}: its {pipe.model} model has "
                            f"{len(parts.branches):,} branches, more than {MAX_BRANCHES:,}; "
                            "give fewer segments or a lower max_frequency")
    return parts


def _lumped(pipe, fluid) -> PipeNetwork:
    half = 0.5 * pipe.compliance(fluid)
    line = Line.from_pipe(pipe, fluid) if all(getattr(fluid, k, None) is not None for k in (
        "density", "viscosity", "bulk_modulus")) else None
    return PipeNetwork(pipe.name, "lumped", half, [], [
        Branch(0, 1, 1, pipe.linear_resistance(fluid), pipe.inertance(fluid), None, "")], line)


def profile_branches(line: Line, frequency: float, share: float, a: int, b: int,
                     label: str) -> list[Branch]:
    """The oil column of a piece of line with laminar friction that depends on frequency,
    as parallel branches.

    The column's admittance is exactly (Mittag-Leffler expansion of ``I1(z) / (z I0(z))``
    over the zeros ``j_n`` of ``J0``)::

        Y(s) = A N(s) / (rho l s) = sum_n 1 / (R_n + s I_n),
        I_n = rho l j_n^2 / (4 A),    R_n = I_n nu j_n^2 / r^2

    (``sum 1/R_n`` is the Hagen-Poiseuille conductance, ``sum 1/I_n`` the plug-flow
    one). Branches with ``nu j_n^2 / r^2`` up to ``2 pi`` :data:`MODE_SPAN` times
    ``frequency`` are kept; the rest are one tail branch with their summed conductance and
    inverse inertance, so that the steady resistance and the high-frequency inertance are
    exact whatever the count.

    Parameters
    ----------
    line : Line
    frequency : float
        Highest frequency of interest (Hz).
    share : float
        The piece's share of the line's length (-).
    a, b : int
        The nodes the piece joins.
    label : str
        Prefix of the branches' labels.

    Returns
    -------
    list of Branch
    """
    nu_r2 = np.max(line.viscosity / line.density / (line.diameter / 2) ** 2)
    zeros = jn_zeros(0, MAX_PROFILE)
    kept = int(np.sum(nu_r2 * zeros ** 2 <= 2 * np.pi * MODE_SPAN * frequency))
    inert = line.inertance * share
    res = line.resistance * share
    out = []
    inv_i, inv_r = 1.0 / inert, 1.0 / res
    for n, j in enumerate(zeros[:kept]):
        i_n = inert * j ** 2 / 4
        r_n = res * j ** 4 / 32
        out.append(Branch(a, b, 1, r_n, i_n, None, f"{label} profile {n + 1}"))
        inv_i, inv_r = inv_i - 1 / i_n, inv_r - 1 / r_n
    out.append(Branch(a, b, 1, 1 / inv_r, 1 / inv_i, None, f"{label}" if not kept
                      else f"{label} profile tail"))
    return out


def _segments(pipe, fluid) -> PipeNetwork:
    line = Line.from_pipe(pipe, fluid)
    count = int(np.max(pipe.values["segments"])) if "segments" in pipe.values else \
        segment_count(line, pipe.max_frequency)
    if count < 1:
        raise HydronetError(f"pipe {pipe.name}: segments {count} must be at least 1")
    piece = line.compliance / count
    nodes = [0] + list(range(2, count + 1)) + [1]
    branches = [br for k in range(count) for br in profile_branches(
        line, pipe.max_frequency, 1.0 / count, nodes[k], nodes[k + 1], f"segment {k + 1}")]
    return PipeNetwork(pipe.name, "segments", piece / 2, [piece] * (count - 1), branches, line)


def _distributed(pipe, fluid) -> PipeNetwork:
    line = Line.from_pipe(pipe, fluid)
    frequency = pipe.max_frequency
    s = 2j * np.pi * np.linspace(frequency / 20, frequency, 20)
    exact = line_admittance(line, s)
    count, errors = min(mode_count(line, frequency), MAX_MODES), []
    while True:   # more modes until within tolerance, or until two more no longer help
        parts = _modes(pipe.name, line, frequency, count)
        errors.append(np.max(np.linalg.norm(parts.end_admittance(s) - exact, axis=(-1, -2))
                             / np.linalg.norm(exact, axis=(-1, -2))))
        if not np.isfinite(errors[-1]):
            raise NumericalError(f"pipe {pipe.name}: its modes are not finite at "
                                 f"{frequency:g} Hz; check its wave speed and length",
                                 component=pipe.name)
        if errors[-1] <= MODE_TOLERANCE or count >= MAX_MODES or (
                len(errors) > 2 and errors[-1] > 0.9 * errors[-3]):
            return parts
        count += 1


def _modes(name: str, line: Line, frequency: float, count: int) -> PipeNetwork:
    """The column (mode 0) and the first ``count`` modes of the line, with the compliance of
    the odd modes left out at its ends."""
    branches = profile_branches(line, frequency, 1.0, 0, 1, "mode 0")
    kept_odd = 0.0
    for k in range(1, count + 1):
        omega = k * np.pi * line.wave_speed / line.length
        z = line.series_impedance(1j * omega) * line.length / 2
        sign = 1 if k % 2 == 0 else -1
        branches.append(Branch(0, 1, sign, np.real(z), np.imag(z) / omega,
                               2 * line.compliance / (k * np.pi) ** 2, f"mode {k}"))
        kept_odd += (1.0 / k ** 2) if k % 2 else 0.0
    residual = line.compliance * (0.5 - 4 / np.pi ** 2 * kept_odd)
    return PipeNetwork(name, "distributed", residual, [], branches, line)


_MODELS = {"lumped": _lumped, "segments": _segments, "distributed": _distributed}


@dataclass(frozen=True)
class PipeAdvice:
    """Whether a pipe's model is accurate up to its frequency of interest.

    Attributes
    ----------
    pipe, model : str
        The pipe and its model.
    max_frequency : float
        Its frequency of interest (Hz).
    lumped_limit : float
        Where a lumped model of it is 5 % off the exact line (Hz).
    first_resonance : float
        Its first half-wave resonance ``c / (2 L)`` (Hz).
    """

    pipe: str
    model: str
    max_frequency: float
    lumped_limit: float
    first_resonance: float

    @property
    def warns(self) -> bool:
        """A lumped pipe used beyond its 5 % frequency."""
        return self.model == "lumped" and self.lumped_limit < self.max_frequency

    def message(self) -> str:
        """One line: what is off, from where, and the model to use."""
        return (f"pipe {self.pipe}: the lumped model is more than 5 % off the exact line "
                f"above {self.lumped_limit:.3g} Hz (its max_frequency is "
                f"{self.max_frequency:.3g} Hz; first resonance {self.first_resonance:.4g} Hz):"
                ' set model = "distributed" (exact in frequency responses) or "segments"')


def pipe_advice(circuit) -> list[PipeAdvice]:
    """Every pipe of a circuit with its lumped model's 5 % frequency.

    Parameters
    ----------
    circuit : Circuit

    Returns
    -------
    list of PipeAdvice
        In file order; empty without pipes, or when the oil lacks the properties a line
        needs (density, viscosity and bulk modulus), as nothing then can be judged.
    """
    fluid = circuit.network.fluid
    if any(getattr(fluid, k, None) is None for k in ("density", "viscosity", "bulk_modulus")):
        return []
    out = []
    for comp in circuit.components.values():
        if comp.type_name != "pipe":
            continue
        line = Line.from_pipe(comp, fluid)
        out.append(PipeAdvice(comp.name, comp.model, comp.max_frequency,
                              lumped_limit_frequency(comp, fluid), first_resonance(line)))
    return out
