"""The space of interconnection topologies: chambers, their symmetries, and enumeration.

A *topology* assigns every chamber of a set of cylinders to one of ``n`` circuits (or, where
allowed, vents it to the reservoir, where it carries no pressure). Double-acting cylinders
have two chambers (``top``, squeezed in bump, and the annulus ``bottom``, which grows in bump);
single-acting struts one (``chamber``, squeezed in bump).

Two assignments are the same topology when they differ only by

- relabelling the circuits (enumeration is over restricted-growth strings: circuit labels in
  order of first use, so each relabelling class is produced once);
- the vehicle's mirror symmetries: left-right and, unless asked otherwise, front-rear;
- swapping two identical cylinder sets (same kind at the same corners).

:func:`assignments` yields the restricted-growth strings in chunks (numpy arrays, one row per
assignment, one column per chamber, ``-1`` for vented), and :meth:`ChamberSpace.canonical`
keeps the smallest member of each symmetry class, so every class is counted once.

Stage: design; may import hydronet.timedomain and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import permutations, product
from typing import Iterator

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.circuit.modes import PHI
from hydronet.errors import HydronetError

KINDS = ("double", "single")
MIRRORS = {"lr": {"FL": "FR", "FR": "FL", "RL": "RR", "RR": "RL"},
           "fr": {"FL": "RL", "RL": "FL", "FR": "RR", "RR": "FR"}}
VENT = -1


@dataclass(frozen=True)
class CylinderSet:
    """Cylinders of one kind and size at the listed corners (``kind`` double or single)."""

    kind: str
    corners: tuple[str, ...]

    @classmethod
    def parse(cls, text: str) -> "CylinderSet":
        """A cylinder set from its command-line form, ``double:FL,FR,RL,RR`` or ``single:FL,FR``.

        Parameters
        ----------
        text : str
            ``KIND:CORNERS``: ``double`` or ``single``, then distinct corners of FL, FR, RL,
            RR separated by commas (all four when omitted).

        Returns
        -------
        CylinderSet
            With the corners in FL, FR, RL, RR order.

        Raises
        ------
        HydronetError
            For an unknown kind or a corner that is unknown or repeated.
        """
        kind, _, corners = text.partition(":")
        names = tuple(c.strip().upper() for c in (corners or ",".join(CORNERS)).split(",")
                      if c.strip())
        if kind not in KINDS:
            raise HydronetError(f"--cylinders {text}: kind must be double or single, as in "
                                "double:FL,FR,RL,RR")
        bad = [c for c in names if c not in CORNERS]
        if bad or len(set(names)) != len(names) or not names:
            raise HydronetError(f"--cylinders {text}: corners must be distinct ones of "
                                f"{', '.join(CORNERS)}")
        return cls(kind, tuple(c for c in CORNERS if c in names))


@dataclass(frozen=True)
class Chamber:
    """One chamber of a cylinder: its set, corner, port, direction and area variable.

    Attributes
    ----------
    set_index : int
        Index of its :class:`CylinderSet` in :attr:`ChamberSpace.sets`.
    corner : str
        FL, FR, RL or RR.
    port : str
        ``top`` or ``bottom`` (double-acting) or ``chamber`` (single-acting).
    sign : int
        +1 when squeezed in bump (pushes oil out), -1 when it grows in bump.
    area : int
        Index of its area variable in :attr:`ChamberSpace.areas`.
    """

    set_index: int
    corner: str
    port: str        # top, bottom (double-acting) or chamber (single-acting)
    sign: int        # +1 squeezed in bump, -1 grows in bump
    area: int        # index of the area variable


class ChamberSpace:
    """The chambers of some cylinder sets, their area variables and symmetry group.

    Parameters
    ----------
    sets : sequence of CylinderSet
        The cylinder sets; their chambers are numbered set by set, corner by corner.
    symmetry : {"lr+fr", "lr", "none"}
        Mirror symmetries of the vehicle used to identify topologies (how the space is
        reduced to classes; changes counts, never verdicts).
    relations : {"lr+fr", "lr", "none"}
        Mirror symmetries whose equal parameters a verdict may assume: circuits that are
        mirror images of each other have equal volume stiffness (left-right, and front-rear
        where no load-bearing strut makes front and rear pressures differ).
    """

    def __init__(self, sets, symmetry: str = "lr+fr", relations: str = "lr+fr"):
        for flag, value in (("--symmetry", symmetry), ("--relations", relations)):
            if value not in ("lr+fr", "lr", "none"):
                raise HydronetError(f"{flag} {value}: use lr+fr, lr or none")
        self.sets = tuple(sets)
        if not self.sets:
            raise HydronetError("give at least one --cylinders set")
        self.symmetry = symmetry
        self.relations = relations
        self.areas: list[str] = []
        self.chambers: list[Chamber] = []
        for s, cs in enumerate(self.sets):
            ports = (("top", 1), ("bottom", -1)) if cs.kind == "double" else (("chamber", 1),)
            first = len(self.areas)
            self.areas += [f"A{port[0]}{s + 1}" for port, _ in ports]
            for c in cs.corners:
                for k, (port, sign) in enumerate(ports):
                    self.chambers.append(Chamber(s, c, port, sign, first + k))
        self.index = {(ch.set_index, ch.corner, ch.port): i for i, ch in enumerate(self.chambers)}
        self.geometric = self._mirrors(symmetry)
        self.relation_mirrors = self._mirrors(relations)
        self.group = self._group()

    @property
    def size(self) -> int:
        """Number of chambers (columns of an assignment)."""
        return len(self.chambers)

    def response(self) -> np.ndarray:
        """``W[chamber, mode, area]``: oil the chamber pushes out per unit mode coordinate
        (the PHI basis of :mod:`hydronet.circuit.modes`), as integer coefficients of the areas."""
        w = np.zeros((self.size, 4, len(self.areas)), dtype=np.int64)
        for i, ch in enumerate(self.chambers):
            w[i, :, ch.area] = ch.sign * np.array([row[CORNERS.index(ch.corner)] for row in PHI])
        return w

    def rod_merge(self) -> np.ndarray:
        """Matrix taking area coefficients to those with every set's two areas equal (zero
        rod area): ``(n_areas, n_merged)``."""
        merged = np.zeros((len(self.areas), len(self.sets)), dtype=np.int64)
        for ch in self.chambers:
            merged[ch.area, ch.set_index] = 1
        return merged

    def _permutation(self, corner_map: dict[str, str], set_map: tuple[int, ...]):
        perm = []
        for ch in self.chambers:
            key = (set_map[ch.set_index], corner_map[ch.corner], ch.port)
            if key not in self.index:
                return None
            perm.append(self.index[key])
        return np.array(perm)

    def _mirrors(self, symmetry: str) -> list[tuple[str, np.ndarray]]:
        """The mirror symmetries (name, chamber permutation) of ``symmetry`` that map the
        cylinders onto themselves, without set swaps."""
        names = {"lr+fr": ["lr", "fr", "lr+fr"], "lr": ["lr"], "none": []}[symmetry]
        identity_sets = tuple(range(len(self.sets)))
        out = []
        for name in names:
            cmap = {c: c for c in CORNERS}
            for part in name.split("+"):
                cmap = {c: MIRRORS[part][cmap[c]] for c in CORNERS}
            perm = self._permutation(cmap, identity_sets)
            if perm is not None:
                out.append((name, perm))
        return out

    def _group(self) -> list[np.ndarray]:
        """Every non-identity chamber permutation of the symmetry group: mirrors composed
        with permutations of identical cylinder sets."""
        identity = np.arange(self.size)
        mirrors = [identity] + [p for _, p in self.geometric]
        groups: dict[CylinderSet, list[int]] = {}
        for s, cs in enumerate(self.sets):
            groups.setdefault(cs, []).append(s)
        set_maps = []
        for choice in product(*(permutations(m) for m in groups.values())):
            smap = list(range(len(self.sets)))
            for members, image in zip(groups.values(), choice, strict=True):
                for a, b in zip(members, image, strict=True):
                    smap[a] = b
            set_maps.append(tuple(smap))
        corner_identity = {c: c for c in CORNERS}
        seen, out = {tuple(identity)}, []
        for smap in set_maps:
            swap = self._permutation(corner_identity, smap)
            for m in mirrors:
                perm = m[swap]
                if tuple(perm) not in seen:
                    seen.add(tuple(perm))
                    out.append(perm)
        return out

    def canonical(self, labels: np.ndarray, coder: "RelabelCode") -> np.ndarray:
        """Mask of the rows (restricted-growth strings) that are the smallest member of their
        symmetry class, so each class is kept exactly once.

        Parameters
        ----------
        labels : numpy.ndarray of int, shape (rows, chambers)
            Restricted-growth strings of circuit labels (dimensionless; ``-1`` vented).
        coder : RelabelCode
            The relabelling-class code for this space's chambers and circuit count.

        Returns
        -------
        numpy.ndarray of bool, shape (rows,)
            True for the rows kept.
        """
        code = coder(labels)
        keep = np.ones(len(labels), bool)
        for perm in self.group:
            keep &= code <= coder(labels[:, perm])
        return keep


class RelabelCode:
    """``coder(labels)``: one integer per row identifying its relabelling class, i.e. the
    code of ``relabel(labels)``, by two table look-ups instead of a pass per label.

    The first half of the chambers indexes a table giving its restricted-growth code and the
    order in which it met the circuit labels; that order and the second half index a second
    table. Tables are built once, vectorised.
    """

    def __init__(self, n_chambers: int, circuits: int, vented: bool):
        self.offset = 1 if vented else 0            # digit = label + offset
        self.base = circuits + self.offset
        self.head = n_chambers // 2
        self.tail = n_chambers - self.head
        states = [()]
        for k in range(circuits):
            states += [s + (c,) for s in states if len(s) == k for c in range(circuits)
                       if c not in s]
        self.states = {s: i for i, s in enumerate(states)}
        self.circuits = circuits
        head_all = _all_strings(self.head, self.base) - self.offset
        c1 = circuits + 1
        self.state_of_key = np.full(c1 ** (circuits + 1), -1, dtype=np.int64)
        for st, i in self.states.items():
            key = len(st)
            for k in range(circuits):
                key = key * c1 + (st[k] if k < len(st) else circuits)
            self.state_of_key[key] = i
        codes, ends = self._run(head_all, np.zeros(len(head_all), dtype=np.int64), True)
        self.head_code, self.head_state = codes, ends
        tail_all = _all_strings(self.tail, self.base) - self.offset
        self.tail_code = np.empty((len(states), len(tail_all)), dtype=np.int64)
        for i in self.states.values():
            self.tail_code[i] = self._run(tail_all, np.full(len(tail_all), i))[0]
        # compact flat tables: the look-ups are the cost, so keep them in cache
        small = np.uint16 if self.base ** self.tail <= 1 << 16 else np.uint32
        self.tail_flat = self.tail_code.astype(small).ravel()
        self.head_row = (self.head_state * self.base ** self.tail).astype(np.int64)
        self.scale = self.base ** self.tail

    def _run(self, labels: np.ndarray, state: np.ndarray, want_end: bool = False):
        """Relabel ``labels`` continuing from ``state`` (index of labels already met, in
        order); returns (code of the relabelled digits, end state)."""
        by_index = list(self.states)
        order = np.full((len(labels), self.circuits), -1, dtype=np.int64)  # label -> new
        seen = np.zeros(len(labels), dtype=np.int64)
        for i, st in enumerate(by_index):
            rows = state == i
            for new, lab in enumerate(st):
                order[rows, lab] = new
            seen[rows] = len(st)
        code = np.zeros(len(labels), dtype=np.int64)
        rows = np.arange(len(labels))
        for col in range(labels.shape[1]):
            lab = labels[:, col].astype(np.int64)
            live = lab >= 0
            safe = np.maximum(lab, 0)
            fresh = live & (order[rows, safe] < 0)
            order[rows[fresh], safe[fresh]] = seen[fresh]
            seen += fresh
            new = np.where(live, order[rows, safe], -1)
            code = code * self.base + new + self.offset
        if not want_end:
            return code, None
        met = np.argsort(np.where(order >= 0, order, self.circuits), axis=1, kind="stable")
        key = seen.copy()
        for k in range(self.circuits):  # labels met, in order, as digits after the count
            key = key * (self.circuits + 1) + np.where(k < seen, met[:, k], self.circuits)
        return code, self.state_of_key[key]

    def __call__(self, labels: np.ndarray) -> np.ndarray:
        head = self._digits(labels[:, :self.head])
        tail = self._digits(labels[:, self.head:])
        return self.head_code[head] * self.scale + self.tail_flat[self.head_row[head] + tail]

    def _digits(self, labels: np.ndarray) -> np.ndarray:
        """Row index of digit strings (Horner's rule in int32)."""
        out = np.zeros(len(labels), dtype=np.int32)
        for col in range(labels.shape[1]):
            out = out * self.base + (labels[:, col] + self.offset)
        return out


def _all_strings(length: int, base: int) -> np.ndarray:
    """Every digit string of ``length`` in ``base``, in increasing order (rows)."""
    if length == 0:
        return np.zeros((1, 0), dtype=np.int64)
    grid = np.indices((base,) * length).reshape(length, -1).T
    return grid.astype(np.int64)


def relabel(labels: np.ndarray) -> np.ndarray:
    """Circuit labels renumbered in order of first use (vented chambers stay ``-1``).

    Parameters
    ----------
    labels : numpy.ndarray of int, shape (rows, chambers)
        Circuit label of each chamber (dimensionless; ``-1`` vented), one row per assignment.

    Returns
    -------
    numpy.ndarray, shape (rows, chambers)
        The restricted-growth string of each row: the first circuit met is 0, the next 1, ...
    """
    n_rows, n_cols = labels.shape
    n_labels = int(labels.max()) + 1 if labels.size else 0
    first = np.full((n_rows, max(n_labels, 1)), n_cols, dtype=np.int64)
    for lab in range(n_labels):
        hit = labels == lab
        first[:, lab] = np.where(hit.any(axis=1), hit.argmax(axis=1), n_cols)
    rank = np.argsort(np.argsort(first, axis=1, kind="stable"), axis=1, kind="stable")
    mapped = np.take_along_axis(rank, np.maximum(labels, 0), axis=1)
    return np.where(labels < 0, VENT, mapped)


def encode(labels: np.ndarray) -> np.ndarray:
    """One integer per row (base-6 digits ``label + 1``, vented as 0), for comparisons.

    Parameters
    ----------
    labels : numpy.ndarray of int, shape (rows, chambers)
        Circuit labels (dimensionless; at most 5 circuits, ``-1`` vented).

    Returns
    -------
    numpy.ndarray of int64, shape (rows,)
        The code of each row; codes order like the rows compared column by column.
    """
    digits = labels.astype(np.int64) + 1
    out = np.zeros(len(labels), dtype=np.int64)
    for col in range(labels.shape[1]):
        out = out * 6 + digits[:, col]
    return out


def _suffixes(length: int, circuits: int, vented: bool, start_max: int) -> np.ndarray:
    """All label strings of ``length`` that continue a restricted-growth string whose largest
    label so far is ``start_max`` (-1 before any)."""
    alphabet = np.arange(-1 if vented else 0, circuits)
    if length == 0:
        return np.zeros((1, 0), dtype=np.int8)
    grid = np.array(np.meshgrid(*[alphabet] * length, indexing="ij")).reshape(length, -1).T
    ok = np.ones(len(grid), bool)
    top = np.full(len(grid), start_max)
    for col in range(length):
        lab = grid[:, col]
        ok &= (lab < 0) | (lab <= top + 1)
        top = np.maximum(top, lab)
    return grid[ok].astype(np.int8)


def _prefixes(length: int, circuits: int, vented: bool) -> list[tuple[tuple[int, ...], int]]:
    out = []

    def grow(prefix, top):
        if len(prefix) == length:
            out.append((tuple(prefix), top))
            return
        for lab in range(-1 if vented else 0, min(top + 2, circuits)):
            grow(prefix + [lab], max(top, lab))
    grow([], -1)
    return out


def assignments(n_chambers: int, circuits: int, vented: bool = False,
                tail: int = 8) -> Iterator[np.ndarray]:
    """Every assignment of ``n_chambers`` to at most ``circuits`` circuits up to relabelling
    (restricted-growth strings; ``-1`` vented where allowed), in chunks of rows.

    Parameters
    ----------
    n_chambers : int
        Number of chambers (dimensionless).
    circuits : int
        Largest number of circuits (dimensionless, at least 1).
    vented : bool
        Also let chambers vent to the reservoir (label ``-1``).
    tail : int
        Number of trailing chambers enumerated together in one chunk (dimensionless); the
        leading ones take one fixed prefix per chunk.

    Yields
    ------
    numpy.ndarray of int8, shape (rows, n_chambers)
        One chunk of restricted-growth strings.

    Raises
    ------
    HydronetError
        If ``circuits`` is less than 1.
    """
    if circuits < 1:
        raise HydronetError("--circuits must be at least 1")
    tail = min(tail, n_chambers)
    tables = {m: _suffixes(tail, circuits, vented, m) for m in range(-1, circuits)}
    for prefix, top in _prefixes(n_chambers - tail, circuits, vented):
        suffix = tables[top]
        head = np.broadcast_to(np.array(prefix, dtype=np.int8), (len(suffix), len(prefix)))
        yield np.hstack([head, suffix])


def chunk_count(n_chambers: int, circuits: int, vented: bool = False, tail: int = 8) -> int:
    """How many chunks :func:`assignments` yields (for progress).

    Parameters
    ----------
    n_chambers, circuits : int
        Number of chambers and largest number of circuits (dimensionless).
    vented : bool
        Whether chambers may vent, as for :func:`assignments`.
    tail : int
        Trailing chambers per chunk (dimensionless), as for :func:`assignments`.

    Returns
    -------
    int
        The number of chunks.
    """
    return len(_prefixes(n_chambers - min(tail, n_chambers), circuits, vented))


def raw_count(n_chambers: int, circuits: int, vented: bool = False) -> int:
    """Assignments before any reduction: ``(circuits (+1 if vented)) ** n_chambers``.

    Parameters
    ----------
    n_chambers, circuits : int
        Number of chambers and largest number of circuits (dimensionless).
    vented : bool
        Whether a chamber may also vent to the reservoir.

    Returns
    -------
    int
        The number of labellings, every relabelling and mirror image counted.
    """
    return (circuits + int(vented)) ** n_chambers
