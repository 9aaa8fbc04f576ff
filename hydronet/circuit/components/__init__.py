"""Component types. Each module registers one type; importing this package registers all.

Stage: circuit; may import the foundation modules.
"""
from . import accumulator, antiroll_bar, bump_stop, cylinder, pipe, spring, strut, valve  # noqa: F401
from .base import CORNERS, REGISTRY, Chamber, Component, CornerCoupling, Param, register

__all__ = ["CORNERS", "REGISTRY", "Chamber", "Component", "CornerCoupling", "Param", "register"]
