"""The data kernel (hydronet.timedomain.datakernel): one compiled module for every topology,
the topology as a vector (hydronet.timedomain.packing). Its equality with the numpy
reference at random states is tested for every shipped circuit and every element in
tests/test_kernel.py (engine numba) and whole runs in tests/test_integrator.py; here: that
no topology compiles anything, that every component type has a data form, the engine rules
(auto never compiles), the build record, the generated option, and synthesis candidates
simulated on the one kernel."""
from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hydronet import SuspensionModel, load_circuit, parse_circuit
from hydronet.circuit.components import REGISTRY
from hydronet.cli.main import main
from hydronet.timedomain import compiled as kernels
from hydronet.timedomain.kernel import Kernel, compiled_ready, numba_available, resolve_engine
from hydronet.timedomain.packing import HEAD, OFFSET, PACKED, pack
from hydronet.timedomain.simulate import fishhook, simulate
from hydronet.timedomain.vehicle14 import FourteenDOF

from .conftest import CIRCUITS
from .test_kernel import VEHICLES, random_states, reference

needs_numba = pytest.mark.skipif(not numba_available(), reason="numba (the fast extra) not "
                                 "installed")


def test_every_component_type_has_a_data_form():
    assert set(REGISTRY) == set(PACKED)


def test_a_type_without_a_data_form_is_refused_by_name():
    from types import SimpleNamespace as NS
    odd = NS(name="cv1", type_name="check_valve")
    vehicle = NS(model=NS(circuit=NS(components={"cv1": odd})))
    with pytest.raises(ValueError, match="component cv1: type 'check_valve' has no data form"):
        pack(vehicle)


@pytest.mark.parametrize("name", sorted(VEHICLES))
def test_the_vector_holds_its_topology(name):
    """Counts and offsets in the head describe the network; every offset lies inside."""
    vehicle = VEHICLES[name]
    p = pack(vehicle)
    net = vehicle.network
    assert p[OFFSET["N_NETS"]] == len(net.names)
    assert p[OFFSET["N_COMPLIANT"]] == len(net.compliant)
    assert p[OFFSET["N_ORDER"]] == len(net.order)
    assert p[OFFSET["N_BETWEEN"]] == len(net.between)
    assert p[OFFSET["N_PIPES"]] == len(net.pipes)
    assert p[OFFSET["INCIDENCE_SPAN"] + 4] == np.count_nonzero(net.g)
    for field in [f for f in OFFSET if f.startswith("AT_")] + ["TYRE_AT"]:
        assert HEAD <= p[OFFSET[field]] <= p.size, field
    assert np.all(np.isfinite(p))


@needs_numba
def test_one_compiled_module_runs_every_topology():
    """Kernels of different topologies share the data kernel's functions: a new topology
    loads no module and compiles nothing."""
    before = {m for m in sys.modules if m.startswith("hydronet_kernel_")}
    kernels_ = [Kernel(v, "numba") for v in VEHICLES.values()]
    after = {m for m in sys.modules if m.startswith("hydronet_kernel_")}
    assert len(after - before) <= 1   # the data kernel itself, at most
    assert len({id(k._rhs) for k in kernels_}) == 1
    assert len({id(k.integrate) for k in kernels_}) == 1
    for k, v in zip(kernels_, VEHICLES.values(), strict=True):   # one signature for all
        k.rhs(v.initial_state(15.0), np.zeros(18))
    assert len(kernels_[0]._rhs.signatures) == 1


@needs_numba
def test_the_generated_option_equals_the_reference():
    """engine generated (the topology's own source, compiled per topology: one topology
    here, as each costs a compilation) gives the same derivatives as the reference and the
    data kernel."""
    vehicle = VEHICLES["rpitis-half"]
    generated, data = Kernel(vehicle, "generated"), Kernel(vehicle, "numba")
    for y, u in random_states(vehicle, np.random.default_rng(5), n=10):
        want = reference(vehicle, y, u)[0]
        for got in (generated.rhs(y, u), data.rhs(y, u)):
            np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())


def test_auto_never_compiles(tmp_path, monkeypatch):
    """With no built engine (an empty cache) auto runs plain Python at once; an unknown
    engine is refused."""
    monkeypatch.setenv("HYDRONET_CACHE", str(tmp_path))
    assert not compiled_ready()
    assert resolve_engine("auto") == "python"
    m = SuspensionModel(load_circuit(CIRCUITS / "sd-14dof.toml"))
    run = simulate(m, fishhook(), speed=60 / 3.6, duration=0.5, dt=0.01)
    assert run.work["engine"] == "python"
    assert not (tmp_path / "kernels").exists() or not any((tmp_path / "kernels").glob("*.py"))
    with pytest.raises(ValueError, match="unknown engine 'fortran'"):
        resolve_engine("fortran")


@needs_numba
def test_the_build_record_is_checked(tmp_path, monkeypatch):
    """compiled_ready needs the record of this numba, Python and kernel source and numba's
    own index: another numba, a changed source or a missing index means not built. (The
    shared record is only read: other test workers rely on it.)"""
    assert compiled_ready()   # the session built it (conftest)
    assert resolve_engine("auto") == "numba"
    record = kernels.kernel_folder() / f"{kernels._data_name()}.ready"
    stamp, index = record.read_text().splitlines()[:2]
    monkeypatch.setattr(kernels, "_stamp", lambda source: stamp.replace("numba ", "numba 0.0-"))
    assert not compiled_ready()
    monkeypatch.undo()
    monkeypatch.setenv("HYDRONET_CACHE", str(tmp_path))
    folder = tmp_path / "kernels"
    folder.mkdir()
    source = folder / f"{kernels._data_name()}.py"
    source.write_text(kernels._data_source())
    good = kernels._stamp(source)
    (folder / record.name).write_text(good + index + "\n")
    assert compiled_ready()   # this source and an index that exists
    (folder / record.name).write_text(good + str(tmp_path / "missing.nbi") + "\n")
    assert not compiled_ready()
    (folder / record.name).write_text(good + index + "\n")
    source.write_text(kernels._data_source() + "\n# changed\n")
    assert not compiled_ready()   # numba would recompile a changed source


def test_auto_says_once_how_to_get_the_compiled_engine(tmp_path, monkeypatch, capsys):
    from hydronet.cli import timedomain
    monkeypatch.setenv("HYDRONET_CACHE", str(tmp_path))
    monkeypatch.setattr(timedomain, "_NOTED", [])
    path = str(CIRCUITS / "sd-14dof.toml")
    assert main(["simulate", path, path, "--duration", "0.2"]) == 0
    err = capsys.readouterr().err
    assert err.count("running in plain Python") == 1
    assert "hydronet compile" in err
    assert main(["simulate", path, "--duration", "0.2", "--engine", "python"]) == 0
    assert "plain Python" not in capsys.readouterr().err


@needs_numba
def test_compile_command_reports_the_build(capsys):
    assert main(["compile"]) == 0
    out = capsys.readouterr().out
    assert "already built" in out and "every topology" in out


def test_compile_without_numba_says_how_to_install(monkeypatch, capsys):
    monkeypatch.setattr(kernels, "numba_available", lambda: False)
    assert main(["compile"]) == 2
    assert "pip install 'hydronet[fast]'" in capsys.readouterr().err


def test_synthesized_topologies_run_on_the_one_kernel(tmp_path, capsys):
    """hydronet synthesize --simulate fishhook: each match's run equals simulate on its
    written circuit file, and no match compiles a kernel of its own."""
    before = {m for m in sys.modules if m.startswith("hydronet_kernel_")}
    assert main(["synthesize", "--cylinders", "double:FL,FR,RL,RR", "--circuits", "2",
                 "--want", "roll=stiff", "--limit", "6", "--simulate", "fishhook",
                 "--duration", "3", "--write", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    after = {m for m in sys.modules if m.startswith("hydronet_kernel_")}
    engine = resolve_engine("auto")
    if engine == "numba":
        assert len(after - before) <= 1
    runs = [m["simulation"] for m in out["matches"]]
    assert len(runs) == 6 and all(r["engine"] == engine for r in runs)
    first = out["matches"][0]
    circuit = load_circuit(first["file"])   # --simulate runs each file's own vehicle
    want = simulate(SuspensionModel(circuit), fishhook(), speed=60 / 3.6, duration=3.0,
                    dt=0.01, engine=engine)
    assert runs[0]["max_roll_deg"] == pytest.approx(want.metrics["max_roll_deg"], rel=1e-9)
    assert runs[0]["status"] == want.status


def test_synthesize_simulate_refuses_bad_flags(capsys):
    base = ["synthesize", "--cylinders", "double:FL,FR,RL,RR", "--circuits", "2", "--limit",
            "2"]
    assert main(base + ["--simulate", "slalom"]) == 2
    assert "--simulate: invalid choice: 'slalom'" in capsys.readouterr().err
    assert main(base + ["--simulate", "fishhook", "--speed", "nan"]) == 2
    assert "--speed" in capsys.readouterr().err
    assert main(base + ["--simulate", "fishhook", "--speed", "5"]) == 2
    assert "at least 10 km/h" in capsys.readouterr().err


@needs_numba
def test_a_batch_of_mixed_vector_lengths_pads_safely():
    """The batch pads the vectors of one shape (the same network layout, different tables)
    with zeros beyond their own end; each design reads only its own entries."""
    from hydronet.timedomain.batch import simulate_batch
    from hydronet.circuit.parameters import with_parameters
    base = load_circuit(CIRCUITS / "rpitis-half.toml")
    batch = with_parameters(base, {"acc_A.volume": [6e-4, 8e-4]})
    runs = simulate_batch(SuspensionModel(batch), fishhook(), speed=60 / 3.6, duration=2.0,
                          dt=0.01)
    one = simulate(SuspensionModel(with_parameters(base, {"acc_A.volume": 8e-4})), fishhook(),
                   speed=60 / 3.6, duration=2.0, dt=0.01, engine="numba")
    np.testing.assert_array_equal(runs[1].states, one.states)


def _synthesized_pool():
    """Every class of 4 double-acting cylinders in at most 3 circuits, as circuit texts."""
    from hydronet.design.circuit_files import circuit_text
    from hydronet.design.synthesis import Spec, synthesize
    from hydronet.design.topology import ChamberSpace, CylinderSet
    space = ChamberSpace([CylinderSet.parse("double:FL,FR,RL,RR")])
    found = synthesize(space, 3, Spec.parse(""), limit=10 ** 6).found
    return [circuit_text(space, m, f"pool{k}") for k, m in enumerate(found)]


POOL = _synthesized_pool()


@needs_numba
@settings(max_examples=30, deadline=None)
@given(k=st.integers(0, len(POOL) - 1), seed=st.integers(0, 2 ** 16),
       volume=st.floats(2e-4, 1e-3), bulk=st.sampled_from([None, 1.2e9]))
def test_random_topologies_on_the_data_kernel_equal_the_reference(k, seed, volume, bulk):
    """Any synthesized topology (any chamber-to-circuit assignment), with random accumulator
    volumes and with or without oil compliance: the one compiled kernel gives the reference's
    derivatives and outputs within 1e-9 at random states."""
    from hydronet.circuit.parameters import with_parameters
    text = POOL[k]
    if bulk is not None:
        text = text.replace("[suspension]", f"[fluid]\nbulk_modulus = {bulk}\n\n[suspension]", 1)
    circuit = parse_circuit(text, f"pool{k}.toml", vehicle="suv-14dof")
    accumulators = [c.name for c in circuit.components.values() if c.type_name == "accumulator"]
    circuit = with_parameters(circuit, {f"{accumulators[0]}.volume": volume})
    vehicle = FourteenDOF(SuspensionModel(circuit))
    kernel = Kernel(vehicle, "numba")
    for y, u in random_states(vehicle, np.random.default_rng(seed), n=5):
        want, want_out = reference(vehicle, y, u)
        np.testing.assert_allclose(kernel.rhs(y, u), want, rtol=1e-9,
                                   atol=1e-9 * np.abs(want).max())
        np.testing.assert_allclose(kernel.outputs(y, u), want_out, rtol=1e-9,
                                   atol=1e-9 * np.abs(want_out).max())
