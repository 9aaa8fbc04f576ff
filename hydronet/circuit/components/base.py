"""The component contract: a registered type name, ports, parameters with units.

A component type is one small class in its own module, registered with
:func:`register`. It declares its ports and parameters; the loader validates
values against the declaration, and the network and symbolic layers read the
component's structural relations (chambers, corner couplings, resistances),
so that adding a type touches nothing else.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

CORNERS: tuple[str, ...] = ("FL", "FR", "RL", "RR")
"""Corner order used everywhere: front left, front right, rear left, rear right."""

LEFT_RIGHT_PAIRS = {frozenset(("FL", "FR")): "front", frozenset(("RL", "RR")): "rear"}

REGISTRY: dict[str, type["Component"]] = {}


def register(cls: type["Component"]) -> type["Component"]:
    """Class decorator: make ``cls`` available under ``cls.type_name`` in circuit files.

    Parameters
    ----------
    cls : type
        A :class:`Component` subclass with ``type_name``, ``ports`` and ``params``.

    Returns
    -------
    type
        ``cls`` itself, now in :data:`REGISTRY`.
    """
    if cls.type_name in REGISTRY:
        raise RuntimeError(f"component type {cls.type_name!r} registered twice")
    REGISTRY[cls.type_name] = cls
    return cls


@dataclass(frozen=True)
class Param:
    """A component parameter as it appears in a circuit file.

    Parameters
    ----------
    name : str
        Key in the component's table.
    unit : str
        SI unit, for messages and documentation.
    doc : str
        One-line meaning.
    required : bool
        Whether the key must be present.
    kind : str
        ``"number"``, ``"corner"``, ``"corners"``, ``"text"`` or ``"numbers"``.
    limits : str
        For numbers: the kind of quantity, a key of :data:`hydronet.circuit.ranges.RANGES`
        (its physical and plausible range); for tables the table's field decides.
    """

    name: str
    unit: str
    doc: str
    required: bool = True
    kind: str = "number"
    limits: str = ""


@dataclass(frozen=True)
class Chamber:
    """A fluid chamber at a corner: the boundary between mechanics and fluid.

    ``sign`` is +1 for a chamber squeezed in bump (fluid pushed out into its
    net by ``area * dX``; its pressure pushes the strut towards rebound) and -1
    for one that grows in bump (an annulus).
    """

    component: str
    port: str
    corner: str
    sign: int
    area_name: str
    area: float

    @property
    def key(self) -> str:
        """``component.port``, the name used in ``[nets]``."""
        return f"{self.component}.{self.port}"


@dataclass(frozen=True)
class CornerCoupling:
    """A mechanical element's linear contribution in strut space.

    The contribution to the 4x4 stiffness (or damping) matrix over
    :data:`CORNERS` is ``rate / length**2 * pattern`` placed on ``corners``;
    ``length`` is None for elements acting on one corner each (springs,
    dampers) and names a length (a track width or the element's own lever
    length) for rotational elements such as anti-roll bars.
    """

    component: str
    quantity: str  # "stiffness" or "damping"
    corners: tuple[str, ...]
    pattern: tuple[tuple[int, ...], ...]
    rate_name: str
    rate: float
    length_name: str | None = None
    length: float | None = None


class Component:
    """Base class of every component type.

    Subclasses set :attr:`type_name`, :attr:`ports` and :attr:`params`, and
    may override :meth:`check` for relations between parameters.
    """

    type_name: ClassVar[str] = ""
    ports: ClassVar[tuple[str, ...]] = ()
    params: ClassVar[tuple[Param, ...]] = ()
    hydraulic: ClassVar[bool] = False

    def __init__(self, name: str, values: dict[str, Any]):
        self.name = name
        self.values = dict(values)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"

    def get(self, key: str, default: Any = None) -> Any:
        """Value of one parameter.

        Parameters
        ----------
        key : str
            Parameter name (as in the circuit file).
        default : object, optional
            Returned when the parameter is not given.

        Returns
        -------
        object
            The value, in SI units (float, array of designs, or a table).
        """
        return self.values.get(key, default)

    @classmethod
    def param(cls, key: str) -> Param | None:
        """The declaration of one parameter.

        Parameters
        ----------
        key : str
            Parameter name.

        Returns
        -------
        Param or None
            Its declaration (unit, range, description), or None when the type has no such parameter.
        """
        return next((p for p in cls.params if p.name == key), None)

    def check(self) -> list[tuple[str, str]]:
        """Physical checks beyond one parameter: a list of (key, message with the fix)."""
        return []

    # Structural relations read by the network and symbolic layers -------
    def chambers(self) -> list[Chamber]:
        """Fluid chambers of this component (cylinders and struts)."""
        return []

    def couplings(self, tracks: dict[str, float]) -> list[CornerCoupling]:
        """Linear mechanical contributions in strut space (springs, dampers, bars).

        Parameters
        ----------
        tracks : dict
            ``"front"``/``"rear"`` -> the vehicle's track widths (m).

        Returns
        -------
        list of CornerCoupling
            Stiffness (N/m) or damping (N s/m) between strut deflections; empty for hydraulic
            components.
        """
        return []

    def corners_attached(self) -> tuple[str, ...]:
        """Corners this component acts on."""
        if "corner" in self.values:
            return (self.values["corner"],)
        return tuple(self.values.get("corners", ()))
