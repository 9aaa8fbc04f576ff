"""Labels of the schematic and the room they take: a text's extent from matplotlib's font
metrics at the drawing's scale, and a record of what is drawn so far, for placing each
label where it touches nothing but its owner.

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

SCALE = 0.62
"""Inch per drawing unit: the scale the schematic is laid out and drawn at."""
INK = "#222222"
MARGIN = 0.04
"""Clearance kept around every label (drawing units)."""
Box = tuple[float, float, float, float]  # x0, y0, x1, y1


@lru_cache(maxsize=4096)
def text_extent(text: str, size: float, weight: str = "normal") -> tuple[float, float]:
    """Width and height of ``text`` at ``size`` points, in drawing units.

    Parameters
    ----------
    text : str
        One or more lines.
    size : float
        Font size (points).
    weight : str
        Font weight.

    Returns
    -------
    (float, float)
        Width and height as matplotlib renders it (line spacing 1.2), in drawing units.
    """
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextToPath

    prop = FontProperties(size=size, weight=weight)
    lines = text.split("\n")
    width = max(TextToPath().get_text_width_height_descent(line or " ", prop, ismath=False)[0]
                for line in lines)
    height = size * (1.2 * (len(lines) - 1) + 1.2)   # matplotlib's line box
    return width / 72 / SCALE, height / 72 / SCALE


@dataclass
class Label:
    """A text placed in the drawing.

    Attributes
    ----------
    text : str
    x, y : float
        Anchor (drawing units).
    size : float
        Font size (points).
    ha, va : str
        Matplotlib alignment of the anchor.
    colour, weight : str
    owner : str
        What it names (``part:NAME``, ``net:NAME``, ``corner:FL``, ``bar:NAME``,
        ``legend``): it may touch its owner's lines and symbols, nothing else.
    """

    text: str
    x: float
    y: float
    size: float
    ha: str = "left"
    va: str = "center"
    colour: str = INK
    weight: str = "normal"
    owner: str = ""

    @property
    def box(self) -> Box:
        """Extent of the text (drawing units), from matplotlib's font metrics."""
        w, h = text_extent(self.text, self.size, self.weight)
        x0 = {"left": self.x, "center": self.x - w / 2, "right": self.x - w}[self.ha]
        y0 = {"bottom": self.y, "center": self.y - h / 2, "top": self.y - h,
              "baseline": self.y - 0.25 * h}[self.va]
        return (x0, y0, x0 + w, y0 + h)


def _overlaps(a: Box, b: Box) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _hits_segment(box: Box, seg: tuple[float, float, float, float]) -> bool:
    """Whether a segment passes through ``box`` (orthogonal segments exactly, others by
    their bounding box)."""
    x0, y0, x1, y1 = seg
    if y0 == y1:
        return box[1] < y0 < box[3] and min(x0, x1) < box[2] and box[0] < max(x0, x1)
    if x0 == x1:
        return box[0] < x0 < box[2] and min(y0, y1) < box[3] and box[1] < max(y0, y1)
    return _overlaps(box, (min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)))


def _grow(box: Box, d: float = MARGIN) -> Box:
    return (box[0] - d, box[1] - d, box[2] + d, box[3] + d)


class Space:
    """What is drawn so far, for placing labels where they touch nothing else."""

    def __init__(self):
        self.boxes: list[tuple[Box, str]] = []
        self.segments: list[tuple[tuple[float, float, float, float], str]] = []

    def free(self, box: Box, owner: str) -> bool:
        """Whether ``box`` (grown by :data:`MARGIN`) touches nothing but its owner's own
        horizontal line.

        Parameters
        ----------
        box : tuple of float
            ``(x0, y0, x1, y1)`` in drawing units.
        owner : str
            What the box belongs to (``net:NAME``, ``part:NAME``, ...).

        Returns
        -------
        bool
        """
        grown = _grow(box)
        return (not any(_overlaps(grown, b) for b, o in self.boxes if o != owner)
                and not any(_hits_segment(grown, s) for s, o in self.segments
                            if not (o == owner and s[1] == s[3])))

    def add_box(self, box: Box, owner: str) -> None:
        """Record a symbol or label.

        Parameters
        ----------
        box : tuple of float
            ``(x0, y0, x1, y1)`` in drawing units.
        owner : str
            What it belongs to.
        """
        self.boxes.append((box, owner))

    def add_line(self, points, owner: str) -> None:
        """Record the segments of a polyline.

        Parameters
        ----------
        points : sequence of (float, float)
            Its vertices (drawing units).
        owner : str
            What it belongs to.
        """
        for (x0, y0), (x1, y1) in zip(points, points[1:]):
            self.segments.append(((x0, y0, x1, y1), owner))
