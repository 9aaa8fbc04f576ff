"""Tidy tables of results: rows as dicts, and pandas data frames where pandas is installed
(foundation: standard library and hydronet.errors only)."""
from __future__ import annotations

from hydronet.errors import HydronetError


class Tidy:
    """Mixin for result objects with a ``rows()`` method (dicts with the same keys)."""

    def rows(self) -> list[dict]:  # pragma: no cover - every result defines it
        """The result as tidy rows (dicts with the same keys), units in names or a column."""
        raise NotImplementedError

    def to_dataframe(self):
        """The rows as a ``pandas.DataFrame`` (needs pandas, an optional dependency).

        Returns
        -------
        pandas.DataFrame
            One row per entry of :meth:`rows`, with units in the column names or a
            ``unit`` column.
        """
        try:
            import pandas as pd
        except ImportError:
            raise HydronetError("to_dataframe needs pandas: pip install pandas") from None
        return pd.DataFrame(self.rows())
