"""Modal analysis of a coupled linear system: frequencies, damping ratios, named shapes.

Eigenvalues ``lambda`` of the first-order system; natural frequency ``|lambda| / 2 pi``,
damping ratio ``-Re(lambda) / |lambda|``; the shape is the eigenvector's displacement part
normalised to its largest entry (as the thesis, Table 3.3). Zero eigenvalues (oil conserved
in a closed fluid volume) and real ones (overdamped hydraulic relaxation) are reported
apart from the oscillatory modes.

Naming rule (thesis Table 3.3 names), one rule from the mode shape in every form:

0. A mode is ``hydraulic`` when the fluid is both its mass and its spring: over half of its
   kinetic energy is oil moving in pipes (against body and wheels;
   :func:`hydronet.linear.energy.flow_share`) and over half of its potential energy is
   compression of the oil and gas (against springs, bars and tyres;
   :func:`~hydronet.linear.energy.compression_share`). A share of exactly one half is not
   over half (the mode is mechanical). Without pipes no mode is hydraulic.
1. Otherwise, body or wheel mode: compare the largest body displacement at a corner,
   ``|z_0 + y_i phi - x_i theta|``, with the largest wheel displacement.
2. A wheel mode is named after the largest projection of the four wheel displacements on the
   mode basis: ``wheel bounce``, ``wheel roll``, ``wheel pitch`` or ``warp``; a bounce or
   pitch one that lives on one axle (the other axle's wheels move less than 30 %) is that
   axle's ``front wheel hop`` or ``rear wheel hop`` (the bounce/pitch split would hang on a
   few percent of coupling there).
3. A body mode whose body corner motion projects most on roll is ``body roll``; otherwise it
   is in the pitch plane and Olley's oscillation centre ``x_c = z_0 / theta`` (m forward of the
   CG, where the body does not move vertically) decides: within the wheelbase ``body pitch``,
   outside ``body bounce``.
4. Names repeated within a design are numbered in order of frequency (``wheel roll 2`` is
   the second-lowest wheel roll).

Why both halves and not the oil and gas's share of the whole energy: a mode's amplitude
energies obey kinetic = potential (exactly without valves, whatever the damping), so that
share is the mean of the two above, and a body on gas springs (ZWHPIS: no coil springs,
no pipes) has nearly all its potential energy in the gas and sits just under one half (0.45
for ZWHPIS body pitch), one change of tyre or valve away from "hydraulic"; a wheel mode
on a stiff oil column with a little pipe flow would cross it. A mode whose mass is mostly
the pipes' oil but whose spring is mostly steel and rubber (or the reverse) is a vehicle mode
loaded by the fluid and keeps its mechanical name. Every share is reported
(:attr:`Mode.energy`), a condensed net's compression included, rebuilt from its pressure
``G_n L q / c_n`` (:mod:`hydronet.linear.energy`): without it the condensed form would count
that energy as springs.

The names of both forms agree because every rule reads quantities that are the same in both
(the displacement part of the shape and the energy shares, equal to rounding, about 1e-13);
only a share within rounding of one half, or a shape on the edge of rules 1-3, could name a
mode differently, and the tests measure how close the random networks come.

Stage: linear; may import hydronet.statics and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.circuit.modes import PHI
from hydronet.linear.coupler import LinearSystem
from hydronet.linear.energy import PARTS, compression_share, energy_shares, flow_share
from hydronet.tables import Tidy

CHUNK = 4096  # designs per chunk of a batch
ZERO = 1e-6   # |lambda| below this fraction of the mechanical scale is a conserved quantity
REAL = 1e-9   # |Im lambda| below this fraction of |lambda| is a real (overdamped) root
HYDRAULIC = 0.5
"""A mode with more than this share of its kinetic energy in the oil in pipes and more than
this share of its potential energy in the compression of oil and gas is ``hydraulic``."""
HYDRAULIC_RULE = ("hydraulic: over half of the kinetic energy in the pipes' oil and over half of "
                  "the potential energy in the oil and gas")
"""The naming rule of ``hydraulic`` modes in words, as the modal table prints it."""


@dataclass
class Mode:
    """One oscillatory mode.

    Attributes
    ----------
    name : str
        Thesis Table 3.3 name (see the module docstring), numbered when repeated.
    frequency_hz : float
        Natural frequency ``|lambda| / 2 pi`` (Hz).
    damping_ratio : float
        ``-Re(lambda) / |lambda|`` (dimensionless).
    eigenvalue : complex
        ``lambda`` (1/s), with positive imaginary part.
    shape : dict
        Coordinate name -> displacement part of the eigenvector, normalised so its largest
        entry is 1 (relative amplitudes in the coordinates' units, m or rad).
    centre : float or None
        Olley oscillation centre (m forward of the CG), for body bounce and pitch modes.
    energy : dict
        Part -> share of the mode's energy (dimensionless, summing to 1): ``body`` and
        ``wheels`` (kinetic), ``springs`` (springs, bars, tyres), ``compression`` (oil and
        gas) and ``flow`` (oil in pipes); see :mod:`hydronet.linear.energy`.
    """

    name: str
    frequency_hz: float
    damping_ratio: float
    eigenvalue: complex
    shape: dict[str, float]
    centre: float | None = None  # Olley oscillation centre, m forward of the CG
    energy: dict[str, float] = field(default_factory=dict)

    @property
    def hydraulic_share(self) -> float:
        """Share of the mode's energy in the oil and gas, compression plus pipe flow
        (dimensionless)."""
        return self.energy.get("compression", 0.0) + self.energy.get("flow", 0.0)

    @property
    def flow_share(self) -> float:
        """Share of the mode's kinetic energy in the oil moving in pipes (dimensionless)."""
        kinetic = sum(self.energy.get(p, 0.0) for p in ("body", "wheels", "flow"))
        return self.energy.get("flow", 0.0) / kinetic if kinetic else 0.0

    @property
    def compression_share(self) -> float:
        """Share of the mode's potential energy in the compression of oil and gas
        (dimensionless; with :attr:`flow_share`, both over :data:`HYDRAULIC` name the mode
        ``hydraulic``)."""
        potential = self.energy.get("springs", 0.0) + self.energy.get("compression", 0.0)
        return self.energy.get("compression", 0.0) / potential if potential else 0.0

    def to_dict(self) -> dict:
        """JSON-ready name, frequency (Hz), damping ratio, shape, energy shares
        (dimensionless, as ``energy_shares``) and Olley centre (m, when known, as
        ``oscillation_centre_m``)."""
        out = {"name": self.name, "frequency_hz": self.frequency_hz,
               "damping_ratio": self.damping_ratio, "shape": self.shape,
               "energy_shares": self.energy}
        if self.centre is not None:
            out["oscillation_centre_m"] = self.centre
        return out


@dataclass(repr=False)
class ModalResult(Tidy):
    """Modes of one system, sorted by frequency.

    Attributes
    ----------
    name : str
        Configuration name.
    modes : list of Mode
        The oscillatory modes, lowest frequency first.
    overdamped : list of float
        Time constants ``-1 / lambda`` of the real roots (s).
    conserved : int
        Number of zero roots (oil conserved in a closed fluid volume).
    colour : str or None
        The configuration's plot colour.
    """

    name: str
    modes: list[Mode]
    overdamped: list[float] = field(default_factory=list)  # time constants (s)
    conserved: int = 0
    colour: str | None = None
    vehicle: object = field(default=None, repr=False, compare=False)
    """The vehicle of the system (corner positions), for drawing the shapes."""

    def to_dict(self) -> dict:
        """JSON-ready modes, overdamped time constants (s) and number of conserved
        quantities."""
        return {"name": self.name, "modes": [m.to_dict() for m in self.modes],
                "overdamped_time_constants_s": self.overdamped,
                "conserved_quantities": self.conserved}

    def rows(self) -> list[dict]:
        """One row per mode: name, frequency (Hz), damping ratio, shape entries, energy
        shares (dimensionless)."""
        return [{"configuration": self.name, "mode": m.name, "frequency_hz": m.frequency_hz,
                 "damping_ratio": m.damping_ratio,
                 **{f"shape_{k}": v for k, v in m.shape.items()},
                 **{f"energy_{k}": v for k, v in m.energy.items()}} for m in self.modes]

    def __repr__(self) -> str:
        modes = ", ".join(f"{m.name} {m.frequency_hz:.3g} Hz" for m in self.modes[:8])
        more = f", ... ({len(self.modes)} modes)" if len(self.modes) > 8 else ""
        return f"ModalResult({self.name!r}: {modes}{more})"

    def _repr_html_(self) -> str:
        """Jupyter's view: the modal table and the mode shapes as thumbnails."""
        from hydronet.tables import html_table
        table = html_table([{"mode": m.name, "frequency (Hz)": round(m.frequency_hz, 3),
                             "damping ratio": round(m.damping_ratio, 3)} for m in self.modes])
        if self.vehicle is None or not self.modes:
            return f"<div>{table}</div>"
        import base64

        from hydronet.pictures.modes import plot_modes
        image = base64.b64encode(plot_modes(self, self.vehicle)._repr_png_()).decode()
        return (f"<div>{table}<img alt='{self.name}: mode shapes' style='max-width:100%' "
                f"src='data:image/png;base64,{image}'></div>")

    def by_name(self) -> dict[str, Mode]:
        """Mode name -> the lowest-frequency mode of that name."""
        out: dict[str, Mode] = {}
        for m in self.modes:
            out.setdefault(m.name, m)
        return out

    def table(self) -> str:
        """A plain-text table, one column per mode: name, frequency (Hz), damping ratio,
        shape entries, Olley centre (m), the fluid's shares of the kinetic and the potential
        energy, then the overdamped time constants (s) and the rule that names hydraulic
        modes."""
        dofs = list(self.modes[0].shape) if self.modes else []
        lines = [f"{self.name}: modes"]
        lines.append(f"  {'':<18}" + "".join(f"{i + 1:>17}" for i in range(len(self.modes))))
        lines.append(f"  {'mode':<18}" + "".join(f"{m.name:>17}" for m in self.modes))
        lines.append(f"  {'frequency (Hz)':<18}" + "".join(f"{m.frequency_hz:17.4g}"
                                                         for m in self.modes))
        lines.append(f"  {'damping ratio':<18}" + "".join(f"{m.damping_ratio:17.3g}"
                                                        for m in self.modes))
        for d in dofs:
            lines.append(f"  {d:<18}" + "".join(f"{m.shape[d]:17.3f}" for m in self.modes))
        if any(m.centre is not None for m in self.modes):
            lines.append(f"  {'Olley centre (m)':<18}" + "".join(
                f"{m.centre:17.3f}" if m.centre is not None else f"{'':>17}"
                for m in self.modes))
        if any(m.energy for m in self.modes):
            lines.append(f"  {'kinetic in oil':<18}" + "".join(
                f"{m.flow_share:17.3f}" if m.energy else f"{'':>17}" for m in self.modes))
            lines.append(f"  {'potential in fluid':<18}" + "".join(
                f"{m.compression_share:17.3f}" if m.energy else f"{'':>17}"
                for m in self.modes))
        if self.overdamped:
            lines.append("  overdamped time constants (s): "
                         + ", ".join(f"{t:.4g}" for t in self.overdamped))
        if any(m.energy for m in self.modes):
            lines.append(f"  {HYDRAULIC_RULE}")
        return "\n".join(lines)


def modal_analysis(system: LinearSystem) -> ModalResult:
    """Modes of one design (see the module docstring for the naming rule).

    Modes that share a name get a number (``wheel roll 2``): that happens for modes of equal
    frequency (the fixed-body model's left and right wheels), whose shapes are any mix.

    Parameters
    ----------
    system : LinearSystem
        One design (no batch axes), from :func:`~hydronet.linear.coupler.couple`.

    Returns
    -------
    ModalResult
        Oscillatory modes (frequencies in Hz, damping ratios dimensionless), overdamped
        time constants (s) and the number of conserved quantities.

    Raises
    ------
    ValueError
        For a batch of designs (use :func:`modal_batch`).
    """
    if system.batch:
        raise ValueError("modal_analysis takes one design; use modal_batch for a batch")
    out = modal_batch(system)  # one design: repeated frequencies aligned to the mode basis
    modes, seen = [], {}
    for k in range(out["frequency_hz"].shape[-1]):
        f = float(out["frequency_hz"][k])
        if np.isnan(f):
            continue
        shape = {d: float(out["shape"][k, i]) for i, d in enumerate(system.body.dofs)}
        centre = None if np.isnan(out["centre"][k]) else float(out["centre"][k])
        energy = {p: float(out["energy"][k, i]) for i, p in enumerate(PARTS)}
        name = NAMES[out["name_code"][k]]
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            name = f"{name} {seen[name]}"
        modes.append(Mode(name, f, float(out["damping_ratio"][k]),
                          complex(out["eigenvalue"][k]), shape, centre, energy))
    return ModalResult(system.name, modes, [float(t) for t in out["time_constants"]
                                            if not np.isnan(t)],
                       int(out["conserved"]), system.colour,
                       system.body.vehicle if "z_0" in system.body.dofs else None)


MODE_KEYS = {"bounce": "body bounce", "roll": "body roll", "pitch": "body pitch",
             "warp": "warp", "front_hop": "front wheel hop", "rear_hop": "rear wheel hop"}
"""Quantity prefix (``roll_frequency``, ``roll_damping``) -> the named mode it is of."""

NAMES = ("body bounce", "body roll", "body pitch", "wheel bounce", "wheel roll",
         "wheel pitch", "warp", "front wheel hop", "rear wheel hop", "hydraulic")
LOCALISED = 0.3
"""A wheel mode whose smaller axle moves less than this fraction of the larger one is an
axle's wheel hop: its bounce/pitch split would hang on a few percent of coupling."""


def modal_batch(system: LinearSystem) -> dict[str, np.ndarray]:
    """Modes of every design of a batch at once (no Python loop over designs).

    Zero roots are those below 1e-6 of the mechanical frequency scale
    ``sqrt(max |M^-1 K|)``, so fast hydraulic states do not hide slow modes. A mode with
    over half of its kinetic energy in the pipes' oil and over half of its potential energy
    in the oil and gas is ``hydraulic`` (see the module docstring).
    For one design (no batch axes), modes of equal frequency are first turned onto the mode
    basis.

    Parameters
    ----------
    system : LinearSystem
        One design or a batch (from :func:`~hydronet.linear.coupler.couple`; its output
        matrices are not used, so ``couple(..., outputs=False)`` will do).

    Returns
    -------
    dict of str to ndarray
        Arrays with the batch shape first and one column per oscillatory mode (sorted by
        frequency, NaN where a design has fewer): ``frequency_hz`` (Hz), ``damping_ratio``
        (dimensionless), ``eigenvalue`` (1/s, complex), ``name_code`` (index into
        :data:`NAMES`, -1 for none), ``body`` (bool), ``centre`` (Olley, m; NaN outside the
        body pitch-plane modes), ``shape`` (``(..., mode, dof)``, largest entry 1),
        ``energy`` (``(..., mode, part)``, the shares of
        :data:`hydronet.linear.energy.PARTS`, dimensionless), plus ``time_constants`` of real
        roots (s, sorted, NaN-padded) and ``conserved`` (count of zero roots).
    """
    batch = system.batch
    if not batch:
        return _align_repeated(system, _modes(system.designs(None), vectors=True))
    if len(batch) == 1 and batch[0] > CHUNK:  # chunks keep the temporaries in cache
        parts = [modal_batch(system.designs(slice(i, i + CHUNK)))
                 for i in range(0, batch[0], CHUNK)]
        return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    return _modes(system)


def _modes(system: LinearSystem, vectors: bool = False) -> dict[str, np.ndarray]:
    """:func:`modal_batch` of a batch, without the alignment of repeated frequencies; with
    ``vectors``, also the eigenvectors of the modes (``(..., state, mode)``)."""
    body = system.body
    n = body.n
    lam, vec = np.linalg.eig(system.A)
    mag = np.abs(lam)
    omega = np.sqrt(np.max(np.abs(system.A[..., n:2 * n, :n]), axis=(-1, -2)))[..., None]
    zero = mag <= ZERO * omega
    real = ~zero & (np.abs(lam.imag) <= REAL * mag)
    osc = ~zero & ~real & (lam.imag > 0)
    width = system.A.shape[-1] // 2
    key = np.where(osc, mag, np.inf)
    order = np.argsort(key, axis=-1)[..., :width]
    take = lambda a: np.take_along_axis(a, order, axis=-1)  # noqa: E731
    lam_k, ok = take(lam), take(osc)
    vec_k = np.take_along_axis(vec, order[..., None, :], axis=-1)  # (..., state, mode)
    shares = energy_shares(system, vec_k)  # (..., mode, part)
    shape = _shape(vec_k, n)
    with np.errstate(invalid="ignore", divide="ignore"):
        freq = np.where(ok, np.abs(lam_k) / (2 * np.pi), np.nan)
        zeta = np.where(ok, -lam_k.real / np.abs(lam_k), np.nan)
    code, is_body, centre = _named(body, shape, shares)
    is_body &= ok
    pitch_plane = is_body & ((code == 0) | (code == 2))
    real_roots = np.where(real, -1.0 / np.where(real, lam.real, -1.0), np.nan)
    out = {"frequency_hz": freq, "damping_ratio": zeta,
           "eigenvalue": np.where(ok, lam_k, np.nan),
           "name_code": np.where(ok, code, -1), "body": is_body,
           "centre": np.where(pitch_plane, centre, np.nan),
           "shape": np.where(ok[..., None], shape, np.nan),
           "energy": np.where(ok[..., None], shares, np.nan),
           "time_constants": np.sort(real_roots, axis=-1),
           "conserved": np.sum(zero, axis=-1)}
    if vectors:
        out["vectors"] = vec_k
    return out


def _shape(vec: np.ndarray, n: int) -> np.ndarray:
    """Real displacement shapes ``(..., mode, dof)``, largest entry 1, of eigenvectors
    ``(..., state, mode)``."""
    shape = np.swapaxes(vec[..., :n, :], -1, -2)
    big = np.argmax(np.abs(shape), axis=-1)
    pivot = np.take_along_axis(shape, big[..., None], axis=-1)
    return (shape / np.where(pivot == 0, 1, pivot)).real


def _named(body, shape: np.ndarray, shares: np.ndarray):
    """Name codes, body flags and Olley centres from the shapes ``(..., mode, dof)`` and the
    energy shares ``(..., mode, part)``: rule 0 of the module docstring over rules 1-3."""
    code, is_body, centre = _names(body, shape)
    hydraulic = (flow_share(shares) > HYDRAULIC) & (compression_share(shares) > HYDRAULIC)
    return np.where(hydraulic, NAMES.index("hydraulic"), code), is_body & ~hydraulic, centre


def modal_sweep(circuit, designs: dict, body: str = "7dof", hydraulics: str = "auto",
                linearisation: str = "polytropic", chunk: int = CHUNK) -> dict[str, np.ndarray]:
    """:func:`modal_batch` of many designs of one circuit, built and solved chunk by chunk.

    Parameters
    ----------
    circuit : Circuit
        The loaded circuit; its own values hold for every parameter not in ``designs``.
    designs : dict
        Parameter name -> 1-D array, one entry per design (see
        :func:`hydronet.circuit.parameters.grid`), each in the parameter's SI unit (m^3, Pa,
        N/m, ...).
    body : str or BodyModel
        ``"7dof"`` (default) or ``"fixed-body"``, as in :func:`~hydronet.linear.coupler.couple`.
    hydraulics : {"auto", "states", "condensed"}
        Treatment of the compliant nets, as in :func:`~hydronet.linear.coupler.couple`.
    linearisation : {"polytropic", "thesis"}
        Gas linearisation of the accumulators.
    chunk : int
        Designs per chunk: each is assembled and solved while its arrays fit in cache; the
        symbolic derivation and its compiled kernels are shared by all chunks.

    Returns
    -------
    dict of str to ndarray
        The arrays of :func:`modal_batch` (frequencies in Hz, centres in m, time constants
        in s), one row per design.
    """
    from hydronet.circuit.parameters import with_parameters
    from hydronet.linear.coupler import couple
    from hydronet.statics.model import SuspensionModel

    n = len(next(iter(designs.values())))
    der = SuspensionModel(circuit, linearisation).derivation
    parts = []
    for start in range(0, n, chunk):
        part = {k: np.asarray(v)[start:start + chunk] for k, v in designs.items()}
        model = SuspensionModel(with_parameters(circuit, part), linearisation, der)
        parts.append(modal_batch(couple(model, body, hydraulics, outputs=False)))
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def _align_repeated(system: LinearSystem, out: dict) -> dict:
    """One design: modes of equal frequency (any mix of each other) turned onto the mode
    basis before naming, so two equal wheels are one bounce and one roll, not two mixes.

    The mixes are taken of the whole eigenvectors, so the energy shares (and with them a
    ``hydraulic`` name) are those of the aligned modes, whatever mix the solver returned."""
    out = {k: v[0] for k, v in out.items()}
    vec = out.pop("vectors")
    f = out["frequency_hz"]
    body = system.body
    n = body.n
    wheels = list(body.wheel_dofs)
    phi = np.array(PHI, float)
    done = set()
    for i in range(len(f)):
        if np.isnan(f[i]) or i in done:
            continue
        group = [j for j in range(len(f)) if not np.isnan(f[j])
                 and abs(f[j] - f[i]) <= 1e-9 * f[i]]
        done.update(group)
        if not 2 <= len(group) <= len(phi):
            continue
        q = vec[:n, group]
        pivot = np.take_along_axis(q, np.argmax(np.abs(q), axis=0)[None], axis=0)
        full = vec[:, group] / np.where(pivot == 0, 1, pivot)  # displacement real, largest 1
        w = out["shape"][group][:, wheels]  # (k, 4)
        coef, *_ = np.linalg.lstsq(w.T, phi.T, rcond=None)  # (k, 4): best mix for each pattern
        fit = np.linalg.norm(w.T @ coef - phi.T, axis=0)
        best = np.argsort(fit)[:len(group)]
        mixed = full @ coef[:, best]  # (state, k)
        shape = _shape(mixed[None], n)[0]
        shares = energy_shares(system, mixed[None])[0]
        code, is_body, centre = _named(body, shape[None], shares[None])
        out["shape"][group], out["energy"][group] = shape, shares
        out["name_code"][group], out["body"][group] = code[0], is_body[0]
        pitch_plane = is_body[0] & ((code[0] == 0) | (code[0] == 2))
        out["centre"][group] = np.where(pitch_plane, centre[0], np.nan)
    return out


def _names(body, shape: np.ndarray):
    """Name codes, body flags and Olley centres for real shapes ``(..., mode, dof)``."""
    wheels = shape[..., list(body.wheel_dofs)]
    phi = np.array(PHI, float)  # (mode basis, corner)
    wheel_proj = np.abs(wheels @ phi.T)  # (..., mode, 4)
    wheel_code = 3 + np.argmax(wheel_proj, axis=-1)  # wheel bounce, roll, pitch, warp
    front = np.max(np.abs(wheels[..., :2]), axis=-1)
    rear = np.max(np.abs(wheels[..., 2:]), axis=-1)
    hop = ((wheel_code == 3) | (wheel_code == 5)) & (
        np.minimum(front, rear) < LOCALISED * np.maximum(front, rear))
    wheel_code = np.where(hop, np.where(front > rear, 7, 8), wheel_code)
    v = body.vehicle
    if not body.body_outputs or v is None:
        none = np.zeros(shape.shape[:-1], bool)
        return wheel_code, none, np.full(shape.shape[:-1], np.nan)
    z0 = shape[..., body.body_outputs["heave"][0]]
    ph = shape[..., body.body_outputs["roll"][0]]
    th = shape[..., body.body_outputs["pitch"][0]]
    corner = np.stack([z0 + v.corner_position(c)[1] * ph - v.corner_position(c)[0] * th
                       for c in CORNERS], axis=-1)
    is_body = np.max(np.abs(corner), axis=-1) > np.max(np.abs(wheels), axis=-1)
    proj = np.abs(corner @ phi[:3].T)  # bounce, roll, pitch of the body corner motion
    rolls = np.argmax(proj, axis=-1) == 1
    with np.errstate(divide="ignore", invalid="ignore"):
        centre = z0 / th
    inside = (centre > -v.cg_to_rear_axle) & (centre < v.cg_to_front_axle)
    body_code = np.where(rolls, 1, np.where(inside, 2, 0))
    return np.where(is_body, body_code, wheel_code), is_body, centre
