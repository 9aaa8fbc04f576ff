"""The netlist graph, derived fluid volumes, presets and the circuit library."""
from __future__ import annotations

import networkx as nx
import pytest

from hydronet import derive, load_vehicle
from hydronet.circuit.library import circuits_folder, resolve
from hydronet.circuit.vehicle import preset_names


def test_graph_is_bipartite_netlist(load):
    net = load("zwhpis").network
    g = net.graph()
    kinds = nx.get_node_attributes(g, "kind")
    for a, b in g.edges():
        pair = {kinds[a], kinds[b]}
        assert pair in ({"component", "net"}, {"component", "corner"}), (a, b)
    assert g.degree(("net", "C")) == 3
    assert sorted(n[1] for n in g.neighbors(("corner", "FL"))) == ["cyl_FL", "strut_FL"]


def test_fluid_volumes_are_derived_from_valves(load):
    net = load("zwhpis").network
    names = {v.name: set(v.nets) for v in net.volumes}
    assert names == {"C": {"strut_FL", "strut_FR", "C"}, "D": {"strut_RL", "strut_RR", "D"},
                     "A": {"A", "A_gas"}, "B": {"B", "B_gas"}}
    vol = net.volume_of_net("A_gas")
    assert vol.separators == ("roll_valve_A",) and vol.accumulators == ("acc_A",)


def test_incidence_signs(load):
    der = derive(load("rhis"))
    # chamber order: cyl_FL.top, cyl_FL.bottom, ...; top squeezed in bump (+1)
    assert list(der.S[:2, 0]) == [1, -1]
    assert der.D.shape == (8, 2) and all(sum(der.D[i, :]) == 1 for i in range(8))


def test_presets_and_static_loads():
    assert {"suv-7dof", "suv-14dof"} <= set(preset_names())
    v = load_vehicle("suv-7dof")
    loads = v.static_corner_loads()
    assert sum(loads.values()) == pytest.approx(v.sprung_mass * v.gravity)
    # moment balance about the CG
    assert (loads["FL"] + loads["FR"]) * v.cg_to_front_axle == pytest.approx(
        (loads["RL"] + loads["RR"]) * v.cg_to_rear_axle)
    h = load_vehicle("suv-14dof")
    assert h.yaw_inertia == 3800 and h.unsprung_mass_front == 40


def test_vehicle_file_path(tmp_path):
    text = (load_vehicle.__globals__["resources"].files("hydronet.circuit") / "vehicles" /
            "suv-7dof.toml").read_text().replace("1800.0", "1500.0")
    path = tmp_path / "car.toml"
    path.write_text(text)
    assert load_vehicle(str(path)).sprung_mass == 1500.0


def test_library_finds_circuits():
    assert circuits_folder() is not None
    assert resolve("rhis").name == "rhis.toml"
