"""The Figure every hydronet plot returns: a plain :class:`matplotlib.figure.Figure` that
also shows itself in a notebook as a PNG, with no pyplot and no backend involved.

Stage: pictures; may import hydronet.design and the stages below (the only stage that imports matplotlib).
"""
from __future__ import annotations

import io

from matplotlib.figure import Figure


class ShownFigure(Figure):
    """A matplotlib Figure with ``_repr_png_``: Jupyter shows it as the last value of a cell
    even when pyplot was never imported (so no inline backend is active)."""

    def _repr_png_(self) -> bytes:
        buf = io.BytesIO()
        self.savefig(buf, format="png", dpi=100, bbox_inches="tight")
        return buf.getvalue()
