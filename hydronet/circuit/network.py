"""The hydraulic network: components and nets, with networkx as a derived view.

A *net* is a set of ports joined by lossless lines (one pressure). Valves and
pipes join nets through a resistance. At zero flow (statics) nets joined by
valves and pipes share one pressure: such a group is a *fluid volume*, the
pressure node of the static model, and its compliance comes from its
accumulators (and, where the fluid is compressible, its fluid).

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import networkx as nx

from hydronet.circuit.components import CORNERS, Chamber, Component
from hydronet.circuit.components.accumulator import Accumulator
from hydronet.circuit.fluid import Fluid


@dataclass(frozen=True)
class FluidVolume:
    """Nets that share one pressure at zero flow.

    Attributes
    ----------
    name : str
        Name of the volume: its net with the shortest name (the first in file
        order among equals), so ``A`` joined to ``A_gas`` by a valve is ``A``.
    nets : tuple of str
        Nets in the volume.
    chambers : tuple of Chamber
        Cylinder and strut chambers whose fluid is in the volume.
    accumulators : tuple of str
        Accumulator components on the volume's nets.
    separators : tuple of str
        Valves and pipes joining the volume's nets (they separate pressures when flow runs).
    fluid_volume : float
        Oil in pipes and chamber dead volumes (m^3).
    """

    name: str
    nets: tuple[str, ...]
    chambers: tuple[Chamber, ...]
    accumulators: tuple[str, ...]
    separators: tuple[str, ...]
    fluid_volume: float


class Network:
    """Components wired by nets.

    Parameters
    ----------
    components : dict
        Component name -> :class:`~hydronet.circuit.components.Component`.
    nets : dict
        Net name -> list of ``"component.port"`` strings.
    fluid : Fluid
        Fluid properties.
    """

    def __init__(self, components: dict[str, Component], nets: dict[str, list[str]],
                 fluid: Fluid | None = None):
        self.components = dict(components)
        self.nets = {k: list(v) for k, v in nets.items()}
        self.fluid = fluid or Fluid()

    # -- lookups -----------------------------------------------------------
    @cached_property
    def net_of(self) -> dict[str, str]:
        """Port key ``component.port`` -> net name."""
        return {port: net for net, ports in self.nets.items() for port in ports}

    def of_type(self, type_name: str) -> list[Component]:
        """Components of one registered type, in file order.

        Parameters
        ----------
        type_name : str
            A registered type (``"cylinder"``, ``"accumulator"``, ...).

        Returns
        -------
        list of Component
        """
        return [c for c in self.components.values() if c.type_name == type_name]

    @cached_property
    def chambers(self) -> list[Chamber]:
        """Every chamber, in component order (the order of the area matrix A)."""
        return [ch for comp in self.components.values() for ch in comp.chambers()]

    @cached_property
    def two_ports(self) -> list[tuple[Component, str, str]]:
        """Valves and pipes as (component, net at port a, net at port b)."""
        return [(c, self.net_of[f"{c.name}.a"], self.net_of[f"{c.name}.b"])
                for c in self.components.values() if c.ports == ("a", "b")]

    def net_accumulators(self, net: str) -> list[Accumulator]:
        """Accumulators whose port is on a net.

        Parameters
        ----------
        net : str
            Net name.

        Returns
        -------
        list of Accumulator
        """
        return [self.components[p.split(".")[0]] for p in self.nets[net]
                if self.components[p.split(".")[0]].type_name == "accumulator"]

    # -- graph views -------------------------------------------------------
    def graph(self) -> nx.Graph:
        """Bipartite netlist: component and net nodes, one edge per port.

        Corner nodes are joined to the components that act on them. Node
        attribute ``kind`` is ``component``, ``net`` or ``corner``; edge
        attribute ``port`` names the port (``corner`` for corner links).
        """
        g = nx.Graph()
        for corner in CORNERS:
            g.add_node(("corner", corner), kind="corner")
        for comp in self.components.values():
            g.add_node(("component", comp.name), kind="component", type=comp.type_name)
            for corner in comp.corners_attached():
                g.add_edge(("component", comp.name), ("corner", corner), port="corner")
        for net, ports in self.nets.items():
            g.add_node(("net", net), kind="net")
            for port in ports:
                name, port_name = port.split(".", 1)
                g.add_edge(("net", net), ("component", name), port=port_name)
        return g

    def static_graph(self) -> nx.Graph:
        """Nets joined through valves and pipes, taken from :meth:`graph`.

        The netlist restricted to net nodes and two-port components (which conduct at zero
        flow); its connected components are the fluid volumes.
        """
        g = self.graph()
        keep = [n for n, d in g.nodes(data=True) if d["kind"] == "net" or (
            d["kind"] == "component" and self.components[n[1]].ports == ("a", "b"))]
        return g.subgraph(keep)

    @cached_property
    def volumes(self) -> list[FluidVolume]:
        """Fluid volumes (static pressure nodes), in the order their first net appears."""
        order = {net: i for i, net in enumerate(self.nets)}
        groups = self.__dict__.get("_groups")   # a design of a batch: its batch's grouping
        if groups is None:
            groups = sorted((sorted((n[1] for n in c if n[0] == "net"), key=order.get)
                             for c in nx.connected_components(self.static_graph())),
                            key=lambda nets: order[nets[0]])
        volumes = []
        for nets in groups:
            net_set = set(nets)
            chambers = tuple(ch for ch in self.chambers if self.net_of.get(ch.key) in net_set)
            accs = tuple(a.name for n in nets for a in self.net_accumulators(n))
            seps = tuple(c.name for c, a, b in self.two_ports if a in net_set)
            named = min(nets, key=len)  # the shortest net name, first in file order on ties
            oil = sum(c.effective_volume(self.fluid) for c, a, b in self.two_ports
                      if a in net_set and c.type_name == "pipe")
            oil += sum(self.components[ch.component].get("dead_volume", 0.0) for ch in chambers)
            volumes.append(FluidVolume(named, tuple(nets), chambers, accs, seps, oil))
        return volumes

    def volume_of_net(self, net: str) -> FluidVolume:
        """The fluid volume containing a net.

        Parameters
        ----------
        net : str
            Net name.

        Returns
        -------
        FluidVolume
            The nets joined to ``net`` without a valve or pipe between them (one pressure).
        """
        return next(v for v in self.volumes if net in v.nets)

    # -- validation --------------------------------------------------------
    def fluid_problems(self) -> list[tuple[str, str]]:
        """Problems of the components with the circuit's oil (a pipe model that needs a
        property the ``[fluid]`` lacks, a wave speed above the oil's): (key, message)."""
        return [p for comp in self.components.values()
                for p in getattr(comp, "fluid_problems", lambda fluid: [])(self.fluid)]

    def connectivity_problems(self) -> list[tuple[str, str]]:
        """Wiring problems as (key, message with the fix); empty when the network is sound."""
        problems: list[tuple[str, str]] = []
        seen: dict[str, str] = {}
        for net, ports in self.nets.items():
            if len(ports) < 2:
                problems.append((f"nets.{net}", f"net {net} joins only {len(ports)} port; "
                                 "join at least two ports or remove the net"))
            for port in ports:
                if port in seen:
                    problems.append((f"nets.{net}", f"port {port} is already in net "
                                     f"{seen[port]}; a port belongs to exactly one net "
                                     "(list it once)"))
                seen.setdefault(port, net)
        for comp in self.components.values():
            ends = [seen.get(f"{comp.name}.{p}") for p in comp.ports]
            # a flow path between two ports (valve, pipe; no chamber) joined to itself
            if len(ends) == 2 and ends[0] is not None and ends[0] == ends[1] \
                    and not comp.chambers():
                problems.append((f"components.{comp.name}",
                                 f"both ports of {comp.name} are in net {ends[0]}: it would "
                                 "join a net to itself and do nothing; put its ports in two nets"))
            for port in comp.ports:
                if f"{comp.name}.{port}" not in seen:
                    problems.append((f"components.{comp.name}",
                                     f"port {comp.name}.{port} is not connected; add it to a "
                                     "net in [nets]"))
        if problems:
            return problems
        problems += self.fluid_problems()
        bulk = self.fluid.bulk_modulus
        for vol in self.volumes:
            if not vol.chambers:
                problems.append((f"nets.{vol.name}", f"fluid volume {'+'.join(vol.nets)} "
                                 "reaches no cylinder or strut chamber; connect it or remove it"))
            elif not vol.accumulators and not (bulk and vol.fluid_volume > 0):
                problems.append((f"nets.{vol.name}", f"fluid volume {'+'.join(vol.nets)} has no "
                                 "compliance (hydraulic lock): add an accumulator to one of its "
                                 "nets, or give [fluid] bulk_modulus and the chambers a "
                                 "dead_volume"))
        return problems
