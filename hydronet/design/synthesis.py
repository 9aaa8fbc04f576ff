"""Topology synthesis: every interconnection whose mode signature meets a specification.

The signature of a topology (see :mod:`hydronet.design.topology`) comes from exact integer
arithmetic on the chambers' incidence and areas, the same algebra as the decoupling
certificate but over *generic* areas (one variable per chamber kind and cylinder set):

- circuit ``n`` takes the oil ``v_n = sum_c W_c`` from its chambers per unit mode coordinate
  (bounce, roll, pitch, warp in the PHI basis), an integer combination of the areas;
- its interconnection stiffness in mode coordinates is ``K = sum_n k_n v_n v_n^T`` with one
  volume stiffness ``k_n > 0`` per circuit.

Each mode's *level*: ``stiff`` when some circuit responds to it with the rod areas set to zero
(a full response), ``rod`` when the response vanishes for equal chamber areas (RHIS's bounce:
only the rod area pumps oil), ``none`` when no circuit responds at all. Each mode pair is
``structural`` (every circuit's ``v_n,i v_n,j`` is the zero polynomial), ``relations`` (zero
once circuits that are mirror images of each other have equal ``k``: left-right always,
front-rear too when no load-bearing strut makes front and rear pressures differ) or
``coupled``. Everything is integer arithmetic on small tables indexed by a circuit's chamber
set; :func:`referee` re-derives a written circuit with sympy.

A specification such as ``roll=stiff,bounce=unchanged,pitch=unchanged,warp=unchanged,
decoupled`` asks for levels (``stiff``; ``unchanged``: rod or none; ``free``: none; ``any``)
and decoupled pairs (``decoupled`` for all, ``decoupled=roll+pitch`` for the listed modes
against every other).

Stage: design; may import hydronet.timedomain and the stages below.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from itertools import combinations
from typing import Callable

import numpy as np

from hydronet.circuit.modes import MODES
from hydronet.design.topology import (
    VENT,
    ChamberSpace,
    RelabelCode,
    assignments,
    chunk_count,
    encode,
    raw_count,
)
from hydronet.errors import HydronetError

LEVELS = ("none", "rod", "stiff")
STATUSES = ("structural", "relations", "coupled")
PAIRS = tuple(combinations(range(4), 2))
PAIR_NAMES = tuple(f"{MODES[i]}-{MODES[j]}" for i, j in PAIRS)
WANTS = {"stiff": {2}, "unchanged": {0, 1}, "free": {0}, "any": {0, 1, 2}}
MAX_CHAMBERS = 20


@dataclass(frozen=True)
class Spec:
    """Wanted level per mode (sets of allowed levels) and modes that must be decoupled."""

    levels: dict[str, set[int]]
    decoupled: frozenset[str] = frozenset()

    @classmethod
    def parse(cls, text: str) -> "Spec":
        """A specification from its command-line form (``--want``).

        Parameters
        ----------
        text : str
            Comma-separated items: ``MODE=LEVEL`` with a mode of bounce, roll, pitch, warp and
            a level of ``stiff``, ``unchanged`` (rod or none), ``free`` (none) or ``any``;
            ``decoupled`` (every mode) or ``decoupled=MODE+MODE`` (the listed modes against
            every other).

        Returns
        -------
        Spec

        Raises
        ------
        HydronetError
            For an unknown mode, level or item.
        """
        levels, decoupled = {}, set()
        for item in filter(None, (t.strip() for t in text.split(","))):
            key, _, value = item.partition("=")
            if key == "decoupled":
                modes = set(MODES) if not value else set(value.split("+"))
                bad = modes - set(MODES)
                if bad:
                    raise HydronetError(f"--want {item}: unknown mode {sorted(bad)[0]}; use "
                                        f"{', '.join(MODES)}")
                decoupled |= modes
            elif key in MODES and value in WANTS:
                levels[key] = WANTS[value]
            else:
                raise HydronetError(f"--want {item}: use MODE=stiff|unchanged|free|any "
                                    f"(modes {', '.join(MODES)}) or decoupled[=MODE+MODE]")
        return cls(levels, frozenset(decoupled))

    def pairs(self) -> list[int]:
        """Indices of the pairs that must be decoupled."""
        return [k for k, (i, j) in enumerate(PAIRS)
                if MODES[i] in self.decoupled or MODES[j] in self.decoupled]


class Tables:
    """Per chamber set (bit mask): mode levels, pair products and lines, all integer.

    Parameters
    ----------
    space : ChamberSpace
        The chambers (at most :data:`MAX_CHAMBERS`: the tables have ``2 ** chambers`` rows).
    """

    def __init__(self, space: ChamberSpace):
        n = space.size
        if n > MAX_CHAMBERS:
            raise HydronetError(f"{n} chambers: synthesis handles at most {MAX_CHAMBERS}")
        w = space.response()                                    # (chambers, 4, areas)
        v = np.zeros((1 << n, 4, w.shape[2]), dtype=np.int64)
        corner_bits = np.zeros(1 << n, dtype=np.int64)
        corners = ["FL", "FR", "RL", "RR"]
        for b, ch in enumerate(space.chambers):
            lo = slice(0, 1 << b)
            hi = slice(1 << b, 1 << (b + 1))
            v[hi] = v[lo] + w[b]
            corner_bits[hi] = corner_bits[lo] | (1 << corners.index(ch.corner))
        merged = v @ space.rod_merge()
        full = (merged != 0).any(axis=2)
        some = (v != 0).any(axis=2)
        self.levels = np.where(full, 2, np.where(some, 1, 0)).astype(np.int8)   # (masks, 4)
        a, b = np.triu_indices(w.shape[2])
        q = np.stack([v[:, i, a] * v[:, j, b] + np.where(a != b, v[:, i, b] * v[:, j, a], 0)
                      for i, j in PAIRS], axis=1)                # (masks, 6, coefficients)
        self.products = q.astype(np.int32)
        self.nonzero = (q != 0).any(axis=2)                      # (masks, 6)
        count = np.array([bin(x).count("1") for x in range(16)])
        self.lines = np.maximum(count[corner_bits] - 1, 0).astype(np.int8)
        # one word per chamber set, OR-combined over a topology's circuits: bit 2m "mode m
        # responds", bit 2m+1 "mode m responds with zero rod area", bit 8+k "pair k's
        # product is not the zero polynomial"
        info = np.zeros(1 << n, dtype=np.int64)
        for m in range(4):
            info |= some[:, m].astype(np.int64) << (2 * m)
            info |= full[:, m].astype(np.int64) << (2 * m + 1)
        for k in range(len(PAIRS)):
            info |= self.nonzero[:, k].astype(np.int64) << (8 + k)
        self.info = info.astype(np.uint16)
        self.strut = np.zeros(1 << n, bool)
        for b, ch in enumerate(space.chambers):
            if space.sets[ch.set_index].kind == "single":
                self.strut[np.arange(1 << n) & (1 << b) != 0] = True


@dataclass
class Signatures:
    """Signatures of a chunk of assignments (one row each)."""

    labels: np.ndarray      # (rows, chambers), -1 vented
    levels: np.ndarray      # (rows, 4) in LEVELS
    status: np.ndarray      # (rows, 6) in STATUSES
    lines: np.ndarray       # (rows,)


def signatures(labels: np.ndarray, space: ChamberSpace, tables: Tables, circuits: int,
               coder: RelabelCode) -> Signatures:
    """Mode levels and pair statuses of each row of ``labels`` (restricted-growth strings).

    Parameters
    ----------
    labels : numpy.ndarray of int, shape (rows, chambers)
        Circuit label of each chamber (dimensionless; ``-1`` vented).
    space : ChamberSpace
        The chambers and their mirror symmetries (``relations`` decides which pairs may
        count as decoupled by relations).
    tables : Tables
        The per-chamber-set tables of ``space``.
    circuits : int
        Largest number of circuits (dimensionless).
    coder : RelabelCode
        Relabelling-class code, to recognise the mirrors that map a topology onto itself.

    Returns
    -------
    Signatures
        Levels (indices into :data:`LEVELS`), pair statuses (indices into :data:`STATUSES`)
        and lines of each row.
    """
    masks = chamber_masks(labels, circuits)                     # (rows, circuits)
    word = np.bitwise_or.reduce(tables.info[masks], axis=1).astype(np.int64)
    levels = np.stack([((word >> (2 * m)) & 1) + ((word >> (2 * m + 1)) & 1)
                       for m in range(4)], axis=1).astype(np.int8)
    loose = np.stack([(word >> (8 + k)) & 1 for k in range(len(PAIRS))], axis=1) == 1
    status = np.where(loose, 2, 0).astype(np.int8)
    lines = tables.lines[masks].sum(axis=1, dtype=np.int64)
    need = loose.any(axis=1)
    if need.any() and space.relation_mirrors:
        rows = np.flatnonzero(need)
        orbit = _orbits(labels[rows], masks[rows], space, tables, circuits, coder)
        if orbit is not None:
            sym_rows, rep = orbit
            r = rows[sym_rows]
            q = tables.products[masks[r]]                       # (rows, n, 6, coefficients)
            total = np.zeros_like(q)
            np.add.at(total, (np.arange(len(r))[:, None], rep), q)
            cancels = ~(total != 0).any(axis=(1, 3))             # zero in every orbit
            status[r] = np.where(loose[r] & cancels, 1, status[r])
    return Signatures(labels, levels, status, lines)


def chamber_masks(labels: np.ndarray, circuits: int) -> np.ndarray:
    """Bit mask of each circuit's chambers, one row per assignment: (rows, circuits).

    Blocks of four chambers index a small table of their masks (labels -1 vented).

    Parameters
    ----------
    labels : numpy.ndarray of int, shape (rows, chambers)
        Circuit label of each chamber (dimensionless; ``-1`` vented).
    circuits : int
        Number of circuits (dimensionless): columns of the result.

    Returns
    -------
    numpy.ndarray of int64, shape (rows, circuits)
        Bit ``b`` of entry ``[row, n]`` is set when chamber ``b`` belongs to circuit ``n``.
    """
    rows, n = labels.shape
    base = circuits + 1
    table = _block_table(circuits)
    out = np.zeros((rows, circuits), dtype=np.int64)
    for start in range(0, n, 4):
        block = labels[:, start:start + 4]
        code = np.zeros(rows, dtype=np.int64)
        for col in range(block.shape[1]):
            code = code * base + (block[:, col] + 1)
        code *= base ** (4 - block.shape[1])
        out |= table[code] << start
    return out


_BLOCKS: dict[int, np.ndarray] = {}


def _block_table(circuits: int) -> np.ndarray:
    """``table[code] -> (circuits,)`` masks of four chambers whose labels (+1, base
    circuits + 1) spell ``code``."""
    if circuits not in _BLOCKS:
        base = circuits + 1
        digits = np.indices((base,) * 4).reshape(4, -1).T - 1
        table = np.zeros((len(digits), circuits), dtype=np.int64)
        for c in range(circuits):
            for k in range(4):
                table[:, c] |= (digits[:, k] == c).astype(np.int64) << k
        _BLOCKS[circuits] = table
    return _BLOCKS[circuits]


def _orbits(labels, masks, space, tables, circuits, coder):
    """Rows with a non-trivial symmetry, and each circuit's orbit representative there: the
    smallest circuit it maps to under the mirrors that map the topology onto itself (front-
    rear mirrors only where the topology has no load-bearing strut)."""
    has_strut = tables.strut[masks].any(axis=1)
    own = coder(labels)
    rep = np.tile(np.arange(circuits), (len(labels), 1))
    any_sym = np.zeros(len(labels), bool)
    first = np.stack([np.where((labels == n).any(axis=1), (labels == n).argmax(axis=1), 0)
                      for n in range(circuits)], axis=1)
    for name, perm in space.relation_mirrors:
        image = labels[:, perm]
        stab = coder(image) == own
        if "fr" in name:
            stab &= ~has_strut
        if not stab.any():
            continue
        any_sym |= stab
        mapped = np.take_along_axis(image, first, axis=1)       # circuit n -> circuit pi(n)
        mapped = np.where(masks != 0, mapped, np.arange(circuits))
        rep = np.where(stab[:, None], np.minimum(rep, mapped), rep)
    if not any_sym.any():
        return None
    return np.flatnonzero(any_sym), rep[any_sym]


def codes(sig: Signatures) -> np.ndarray:
    """One integer per signature: levels in base 3, then pair statuses in base 3.

    Parameters
    ----------
    sig : Signatures
        Signatures of a chunk of assignments.

    Returns
    -------
    numpy.ndarray of int64, shape (rows,)
        Codes below ``3 ** 10``; :func:`decode` inverts them.
    """
    out = np.zeros(len(sig.levels), dtype=np.int64)
    for k in range(4):
        out = out * 3 + sig.levels[:, k]
    for k in range(6):
        out = out * 3 + sig.status[:, k]
    return out


def decode(code: int) -> dict:
    """The signature dictionary of a code from :func:`codes`.

    Parameters
    ----------
    code : int
        A signature code (dimensionless, below ``3 ** 10``).

    Returns
    -------
    dict
        Mode name -> level (``none``, ``rod``, ``stiff``), and ``pairs``: pair name such as
        ``bounce-roll`` -> status (``structural``, ``relations``, ``coupled``).
    """
    status = []
    for _ in range(6):
        status.append(code % 3)
        code //= 3
    levels = []
    for _ in range(4):
        levels.append(code % 3)
        code //= 3
    levels, status = levels[::-1], status[::-1]
    out = {m: LEVELS[lv] for m, lv in zip(MODES, levels, strict=True)}
    out["pairs"] = {p: STATUSES[s] for p, s in zip(PAIR_NAMES, status, strict=True)}
    return out


def matches(sig: Signatures, spec: Spec) -> np.ndarray:
    """Which signatures meet a specification.

    A pair that must be decoupled passes when it is ``structural`` or ``relations``.

    Parameters
    ----------
    sig : Signatures
        Signatures of a chunk of assignments.
    spec : Spec
        The wanted levels and decoupled modes.

    Returns
    -------
    numpy.ndarray of bool, shape (rows,)
        True for the rows that match.
    """
    ok = np.ones(len(sig.levels), bool)
    for mode, allowed in spec.levels.items():
        ok &= np.isin(sig.levels[:, MODES.index(mode)], list(allowed))
    for k in spec.pairs():
        ok &= sig.status[:, k] < 2
    return ok


@dataclass
class Synthesis:
    """Result of a search: counts, the signature histogram and the matching classes."""

    space: ChamberSpace
    circuits: int
    vented: bool
    raw: int
    relabelled: int = 0
    classes: int = 0
    seconds: float = 0.0
    histogram: dict[int, int] = field(default_factory=dict)
    found: list[dict] = field(default_factory=list)

    def to_dict(self) -> dict:
        """JSON-ready counts, time (s), classes per second and the matches."""
        return {"raw": self.raw, "relabelled": self.relabelled, "classes": self.classes,
                "seconds": round(self.seconds, 3),
                "classes_per_second": round(self.classes / max(self.seconds, 1e-9)),
                "matches": self.found}


def synthesize(space: ChamberSpace, circuits: int, spec: Spec | None = None,
               vented: bool = False, limit: int = 1000,
               progress: Callable[[float], None] | None = None) -> Synthesis:
    """Classify every topology of ``space`` with at most ``circuits`` circuits.

    Returns the number of raw assignments, of relabelling classes, of symmetry classes, the
    histogram of signatures over the classes and (with ``spec``) the matching classes, ranked
    by fewest lines (corners joined per circuit, less one, summed), then fewest pairs that
    need relations, then fewest vented chambers; at most ``limit`` are kept.

    Parameters
    ----------
    space : ChamberSpace
        The chambers and the symmetries that identify topologies.
    circuits : int
        Largest number of circuits (dimensionless, at most 5).
    spec : Spec, optional
        The wanted signature; without it only the counts and histogram are computed.
    vented : bool
        Also let chambers vent to the reservoir.
    limit : int
        Most matches kept (dimensionless).
    progress : callable, optional
        Called with the fraction of chunks done (dimensionless, 0 to 1) after each chunk.

    Returns
    -------
    Synthesis
        Counts, histogram (signature code -> classes), the matches as :func:`describe`
        dictionaries and the time taken (s).

    Raises
    ------
    HydronetError
        For more than 5 circuits or more than :data:`MAX_CHAMBERS` chambers.
    """
    if circuits > 5:
        raise HydronetError("--circuits: at most 5")
    start = time.perf_counter()
    tables = Tables(space)
    coder = RelabelCode(space.size, circuits, vented)
    result = Synthesis(space, circuits, vented, raw_count(space.size, circuits, vented))
    hist = np.zeros(3 ** 10, dtype=np.int64)
    found = []
    n_chunks = chunk_count(space.size, circuits, vented)
    for k, labels in enumerate(assignments(space.size, circuits, vented)):
        result.relabelled += len(labels)
        labels = labels[space.canonical(labels, coder)]
        result.classes += len(labels)
        sig = signatures(labels, space, tables, circuits, coder)
        code = codes(sig)
        hist += np.bincount(code, minlength=3 ** 10)
        if spec is not None:
            hit = np.flatnonzero(matches(sig, spec))
            vents = (sig.labels[hit] == VENT).sum(axis=1)
            relations = (sig.status[hit] == 1).sum(axis=1)
            found += list(zip(sig.lines[hit].tolist(), relations.tolist(), vents.tolist(),
                              encode(sig.labels[hit]).tolist(), map(tuple, sig.labels[hit]),
                              code[hit].tolist(), strict=True))
            if len(found) > 4 * limit:
                found = sorted(found)[:limit]
        if progress is not None:
            progress((k + 1) / n_chunks)
    result.histogram = {int(c): int(n) for c, n in enumerate(hist) if n}
    result.found = [describe(space, np.array(lab), code, lines)
                    for lines, _, _, _, lab, code in sorted(found)[:limit]]
    result.seconds = time.perf_counter() - start
    return result


def describe(space: ChamberSpace, labels: np.ndarray, code: int, lines: int) -> dict:
    """A match as JSON: nets (circuit -> chamber ports), vented chambers, signature.

    Parameters
    ----------
    space : ChamberSpace
        The chambers the labels refer to.
    labels : numpy.ndarray of int, shape (chambers,)
        Circuit label of each chamber (dimensionless; ``-1`` vented).
    code : int
        Its signature code from :func:`codes`.
    lines : int
        Its lines: corners joined per circuit, less one, summed (dimensionless).

    Returns
    -------
    dict
        ``nets`` (circuit letter A.. -> ports such as ``cyl_FL.top``), ``vented`` (ports),
        ``lines``, ``signature`` (as :func:`decode`) and ``labels``.
    """
    nets: dict[str, list[str]] = {}
    vented = []
    for ch, lab in zip(space.chambers, labels, strict=True):
        port = f"{component_name(space, ch.set_index, ch.corner)}.{ch.port}"
        if lab == VENT:
            vented.append(port)
        else:
            nets.setdefault("ABCDE"[lab], []).append(port)
    return {"nets": dict(sorted(nets.items())), "vented": vented, "lines": int(lines),
            "signature": decode(int(code)), "labels": [int(x) for x in labels]}


def component_name(space: ChamberSpace, set_index: int, corner: str) -> str:
    """``cyl_FL``, ``strut_RR``, or ``cyl2_FL`` when there are several sets of a kind.

    Parameters
    ----------
    space : ChamberSpace
        The cylinder sets.
    set_index : int
        Index of the set in ``space.sets`` (dimensionless).
    corner : str
        FL, FR, RL or RR.

    Returns
    -------
    str
        The component name used in circuit files and in :func:`describe`.
    """
    kind = space.sets[set_index].kind
    same = [s for s, cs in enumerate(space.sets) if cs.kind == kind]
    stem = "cyl" if kind == "double" else "strut"
    number = "" if len(same) == 1 else str(same.index(set_index) + 1)
    return f"{stem}{number}_{corner}"
