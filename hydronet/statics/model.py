"""A circuit on its vehicle at its static working point: the object analyses start from.

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from functools import cached_property

from hydronet.circuit.loader import Circuit
from hydronet.errors import HydronetError
from hydronet.statics.certificate import Relations
from hydronet.statics.numeric import parameter_values
from hydronet.statics.symbolic import Derivation, derive
from hydronet.statics.working_point import LINEARISATIONS, VolumeState, static_state


class SuspensionModel:
    """Derivation, static state and parameter values of one circuit.

    Parameters
    ----------
    circuit : Circuit
        A loaded circuit (see :func:`hydronet.load_circuit`).
    linearisation : {"polytropic", "thesis"}
        Gas linearisation at the working point: ``polytropic``
        (``dp/dV = gamma p / V``, default) or ``thesis`` (eq 3.26 with
        gamma = 1: ``dp/dV = p**2 / (p_pre V_pre)``).
    derivation : Derivation, optional
        The derivation of a circuit of the same topology, to reuse (its symbols do not depend
        on parameter values), as a batch split into chunks does.
    """

    def __init__(self, circuit: Circuit, linearisation: str = "polytropic",
                 derivation: Derivation | None = None):
        if linearisation not in LINEARISATIONS:
            raise ValueError(f"linearisation must be one of {', '.join(LINEARISATIONS)}, "
                             f"not {linearisation!r}")
        self.circuit = circuit
        self.linearisation = linearisation
        if derivation is not None:  # same topology: reuse the symbolic work and its kernels
            self.__dict__["derivation"] = derivation

    @classmethod
    def of(cls, circuit: "Circuit | SuspensionModel",
           linearisation: str = "polytropic") -> "SuspensionModel":
        """``circuit`` itself when it is a model already, else a new model of it.

        Parameters
        ----------
        circuit : Circuit or SuspensionModel
        linearisation : {"polytropic", "thesis"}
            Gas linearisation of a new model (a given model keeps its own).

        Returns
        -------
        SuspensionModel
        """
        return circuit if isinstance(circuit, cls) else cls(circuit, linearisation)

    def valve_damping(self):
        """``C_valves`` (4 x 4 sympy matrix, N s/m) with infinite accumulators.

        Raises
        ------
        HydronetError
            When a valve has no linear resistance or a net's flow is locked.
        """
        if self.damping_problems:
            raise HydronetError("; ".join(self.damping_problems))
        return self.derivation.C_valves

    @cached_property
    def states(self) -> dict[str, VolumeState]:
        """Working point of each fluid volume."""
        return static_state(self.circuit)

    @cached_property
    def derivation(self) -> Derivation:
        """Symbolic matrices of the circuit's topology."""
        return derive(self.circuit)

    @cached_property
    def values(self) -> dict[str, float]:
        """Parameter name -> value (SI) at the working point."""
        return parameter_values(self.derivation, self.states, self.linearisation, self.circuit)

    @cached_property
    def damping_problems(self) -> list[str]:
        """Why linear valve damping is undefined (empty when it is defined)."""
        problems = []
        for comp, _, _ in self.circuit.network.two_ports:
            try:
                comp.linear_resistance(self.circuit.network.fluid)
            except HydronetError as exc:
                problems.append(str(exc))
        return problems

    @cached_property
    def relations(self) -> Relations:
        """Equalities among the parameters in this file."""
        return Relations(self.derivation, self.values)
