"""Modal analysis of a coupled linear system: frequencies, damping ratios, named shapes.

Eigenvalues ``lambda`` of the first-order system; natural frequency ``|lambda| / 2 pi``,
damping ratio ``-Re(lambda) / |lambda|``; the shape is the eigenvector's displacement part
normalised to its largest entry (as the thesis, Table 3.3). Zero eigenvalues (oil conserved
in a closed fluid volume) and real ones (overdamped hydraulic relaxation) are reported
apart from the oscillatory modes.

Naming rule (thesis Table 3.3 names):

1. Body or wheel mode: compare the largest body displacement at a corner,
   ``|z_0 + y_i phi - x_i theta|``, with the largest wheel displacement.
2. A wheel mode is named after the largest projection of the four wheel displacements on the
   mode basis: ``wheel bounce``, ``wheel roll``, ``wheel pitch`` or ``warp``.
3. A body mode whose body corner motion projects most on roll is ``body roll``; otherwise it
   is in the pitch plane and Olley's oscillation centre ``x_c = z_0 / theta`` (m forward of the
   CG, where the body does not move vertically) decides: within the wheelbase ``body pitch``,
   outside ``body bounce``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .components import CORNERS
from .coupler import LinearSystem
from .modes import PHI

ZERO = 1e-6   # |lambda| below this fraction of the largest is a conserved quantity (rad/s)
REAL = 1e-9   # |Im lambda| below this fraction of |lambda| is a real (overdamped) root


@dataclass
class Mode:
    """One oscillatory mode."""

    name: str
    frequency_hz: float
    damping_ratio: float
    eigenvalue: complex
    shape: dict[str, float]
    centre: float | None = None  # Olley oscillation centre, m forward of the CG

    def to_dict(self) -> dict:
        out = {"name": self.name, "frequency_hz": self.frequency_hz,
               "damping_ratio": self.damping_ratio, "shape": self.shape}
        if self.centre is not None:
            out["oscillation_centre_m"] = self.centre
        return out


@dataclass
class ModalResult:
    """Modes of one system, sorted by frequency."""

    name: str
    modes: list[Mode]
    overdamped: list[float] = field(default_factory=list)  # time constants (s)
    conserved: int = 0
    colour: str | None = None

    def to_dict(self) -> dict:
        return {"name": self.name, "modes": [m.to_dict() for m in self.modes],
                "overdamped_time_constants_s": self.overdamped,
                "conserved_quantities": self.conserved}

    def by_name(self) -> dict[str, Mode]:
        """Mode name -> the lowest-frequency mode of that name."""
        out: dict[str, Mode] = {}
        for m in self.modes:
            out.setdefault(m.name, m)
        return out

    def table(self) -> str:
        dofs = list(self.modes[0].shape) if self.modes else []
        lines = [f"{self.name}: modes"]
        lines.append(f"  {'':<18}" + "".join(f"{i + 1:>12}" for i in range(len(self.modes))))
        lines.append(f"  {'mode':<18}" + "".join(f"{m.name:>12}" for m in self.modes))
        lines.append(f"  {'frequency (Hz)':<18}" + "".join(f"{m.frequency_hz:12.4g}"
                                                         for m in self.modes))
        lines.append(f"  {'damping ratio':<18}" + "".join(f"{m.damping_ratio:12.3g}"
                                                        for m in self.modes))
        for d in dofs:
            lines.append(f"  {d:<18}" + "".join(f"{m.shape[d]:12.3f}" for m in self.modes))
        if any(m.centre is not None for m in self.modes):
            lines.append(f"  {'Olley centre (m)':<18}" + "".join(
                f"{m.centre:12.3f}" if m.centre is not None else f"{'':>12}"
                for m in self.modes))
        if self.overdamped:
            lines.append("  overdamped time constants (s): "
                         + ", ".join(f"{t:.4g}" for t in self.overdamped))
        return "\n".join(lines)


def modal_analysis(system: LinearSystem) -> ModalResult:
    """Modes of one design (see the module docstring for the naming rule)."""
    if system.batch:
        raise ValueError("modal_analysis takes one design; use modal_batch for a batch")
    out = modal_batch(system)
    modes = []
    for k in range(out["frequency_hz"].shape[-1]):
        f = float(out["frequency_hz"][k])
        if np.isnan(f):
            continue
        shape = {d: float(out["shape"][k, i]) for i, d in enumerate(system.body.dofs)}
        centre = float(out["centre"][k]) if out["body"][k] and out["name_code"][k] in (0, 2) \
            else None
        modes.append(Mode(NAMES[out["name_code"][k]], f, float(out["damping_ratio"][k]),
                          complex(out["eigenvalue"][k]), shape, centre))
    return ModalResult(system.name, modes, [float(t) for t in out["time_constants"]
                                            if not np.isnan(t)],
                       int(out["conserved"]), system.colour)


NAMES = ("body bounce", "body roll", "body pitch", "wheel bounce", "wheel roll",
         "wheel pitch", "warp")


def modal_batch(system: LinearSystem) -> dict[str, np.ndarray]:
    """Modes of every design of a batch at once (no Python loop over designs).

    Returns arrays with the batch shape first and one column per oscillatory mode
    (``n_dof`` columns, sorted by frequency, NaN where a design has fewer):
    ``frequency_hz``, ``damping_ratio``, ``eigenvalue``, ``name_code`` (index into
    :data:`NAMES`), ``body`` (bool), ``centre`` (Olley, m), ``shape`` (``(..., mode, dof)``),
    plus ``time_constants`` of real roots and ``conserved`` (count of zero roots).
    """
    batch = system.batch
    if len(batch) == 1 and batch[0] > CHUNK:  # chunks keep the temporaries in cache
        parts = [modal_batch(_rows(system, i, i + CHUNK)) for i in range(0, batch[0], CHUNK)]
        return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    body = system.body
    n = body.n
    lam, vec = np.linalg.eig(system.A)
    mag = np.abs(lam)
    scale = np.max(mag, axis=-1, keepdims=True)
    zero = mag <= ZERO * scale
    real = ~zero & (np.abs(lam.imag) <= REAL * mag)
    osc = ~zero & ~real & (lam.imag > 0)
    # sort: oscillatory first by frequency, then the rest
    key = np.where(osc, mag, np.inf)
    order = np.argsort(key, axis=-1)[..., :n]
    take = lambda a: np.take_along_axis(a, order, axis=-1)  # noqa: E731
    lam_k, ok = take(lam), take(osc)
    vec_k = np.take_along_axis(vec, order[..., None, :], axis=-1)[..., :n, :]  # (..., dof, mode)
    shape = np.swapaxes(vec_k, -1, -2)  # (..., mode, dof)
    big = np.argmax(np.abs(shape), axis=-1)
    pivot = np.take_along_axis(shape, big[..., None], axis=-1)
    shape = (shape / np.where(pivot == 0, 1, pivot)).real
    freq = np.where(ok, np.abs(lam_k) / (2 * np.pi), np.nan)
    zeta = np.where(ok, -lam_k.real / np.abs(lam_k), np.nan)
    code, is_body, centre = _names(body, shape)
    real_roots = np.where(real, -1.0 / np.where(real, lam.real, -1.0), np.nan)
    return {"frequency_hz": freq, "damping_ratio": zeta, "eigenvalue": np.where(ok, lam_k, np.nan),
            "name_code": np.where(ok, code, -1), "body": is_body & ok, "centre": centre,
            "shape": np.where(ok[..., None], shape, np.nan),
            "time_constants": np.sort(real_roots, axis=-1),
            "conserved": np.sum(zero, axis=-1)}


CHUNK = 4096


def _rows(system: LinearSystem, start: int, stop: int) -> LinearSystem:
    """Designs ``start:stop`` of a one-axis batch (A and B only: what modal analysis reads)."""
    return LinearSystem(system.A[start:stop], system.B[start:stop], system.C[start:stop],
                        system.D[start:stop], system.states, system.inputs, system.outputs,
                        system.input_units, system.output_units, system.body, system.name)


def _names(body, shape: np.ndarray):
    """Name codes, body flags and Olley centres for real shapes ``(..., mode, dof)``."""
    wheels = shape[..., list(body.wheel_dofs)]
    phi = np.array(PHI, float)  # (mode basis, corner)
    wheel_proj = np.abs(wheels @ phi.T)  # (..., mode, 4)
    wheel_code = 3 + np.argmax(wheel_proj, axis=-1)  # wheel bounce, roll, pitch, warp
    wheel_code = np.where(wheel_code == 6, 6, wheel_code)
    if not body.body_outputs:
        none = np.zeros(shape.shape[:-1], bool)
        return wheel_code, none, np.full(shape.shape[:-1], np.nan)
    v = body.vehicle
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
