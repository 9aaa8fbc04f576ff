"""The schematic is legible: measured on the rendered figure (matplotlib's own extents of every
text, symbol and line), no label overlaps another label, a symbol or a line it does not
belong to, and no accumulator, valve or pipe symbol sits on a line that is not its own; on
every shipped circuit, on random circuits (struts, cylinders, valves both ways, pipes, bars,
bump stops) and on random synthesised topologies. The legend says what each circuit does."""
from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hydronet import HydronetError, SuspensionModel, load_circuit, parse_circuit
from hydronet.design.circuit_files import circuit_text
from hydronet.design.synthesis import Spec, synthesize
from hydronet.design.topology import ChamberSpace, CylinderSet
from hydronet.pictures.layout import is_asymmetric, layout
from hydronet.pictures.schematic import draw_schematic
from hydronet.statics.roles import circuit_roles

from .conftest import CIRCUITS, SHIPPED

CORNERS = ("FL", "FR", "RL", "RR")


def owner(gid: str | None) -> str:
    return (gid or "").removeprefix("label:")


def rendered(fig):
    """Display-space geometry: texts (bbox, owner), symbols (bbox, owner), segments
    ((x0, y0, x1, y1), owner) and marker boxes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    ax = fig.axes[0]
    texts = [(t.get_window_extent(renderer), owner(t.get_gid()), t.get_text())
             for t in ax.texts]
    symbols = [(p.get_window_extent(renderer), owner(p.get_gid())) for p in ax.patches
               if p.get_gid() != "body"]
    segments, markers = [], []
    for line in ax.lines:
        xy = line.get_transform().transform(line.get_xydata())
        who = owner(line.get_gid())
        if line.get_marker() not in (None, "None", "", " "):
            r = line.get_markersize() * fig.dpi / 72 / 2
            markers += [((x - r, y - r, x + r, y + r), who) for x, y in xy]
        segments += [((a[0], a[1], b[0], b[1]), who) for a, b in zip(xy, xy[1:])]
    return texts, symbols, segments, markers


def boxes_overlap(a, b, tol=0.5) -> bool:
    return a[0] + tol < b[2] and b[0] + tol < a[2] and a[1] + tol < b[3] and b[1] + tol < a[3]


def segment_hits(box, seg, tol=0.5) -> bool:
    """Whether a segment passes through the inside of ``box`` (display pixels)."""
    x0, y0, x1, y1 = seg
    bx0, by0, bx1, by1 = box[0] + tol, box[1] + tol, box[2] - tol, box[3] - tol
    if bx0 >= bx1 or by0 >= by1:
        return False
    # Liang-Barsky clipping of the segment against the box
    t0, t1 = 0.0, 1.0
    dx, dy = x1 - x0, y1 - y0
    for p, q in ((-dx, x0 - bx0), (dx, bx1 - x0), (-dy, y0 - by0), (dy, by1 - y0)):
        if p == 0:
            if q < 0:
                return False
        else:
            t = q / p
            if p < 0:
                t0 = max(t0, t)
            else:
                t1 = min(t1, t)
    return t0 < t1


def bbox(b):
    return (b.x0, b.y0, b.x1, b.y1)


def overlaps(fig) -> list[str]:
    """Every overlap of a label or an element symbol with something not its own."""
    texts, symbols, segments, markers = rendered(fig)
    found = []
    for i, (a, who, text) in enumerate(texts):
        box = bbox(a)
        for b, other, text2 in texts[i + 1:]:
            if boxes_overlap(box, bbox(b)):
                found.append(f"label {text!r} overlaps label {text2!r}")
        for b, other in symbols:
            if other != who and boxes_overlap(box, bbox(b)):
                found.append(f"label {text!r} overlaps symbol {other}")
        for seg, other in segments:
            if other != who and segment_hits(box, seg):
                found.append(f"label {text!r} overlaps line {other}")
        for mbox, other in markers:
            if other != who and boxes_overlap(box, mbox):
                found.append(f"label {text!r} overlaps marker {other}")
    for b, who in symbols:
        if not who.startswith("part:") or b.width > 60:   # accumulators, valves, pipes
            continue
        for seg, other in segments:
            if other != who and segment_hits(bbox(b), seg, tol=1.0):
                found.append(f"symbol {who} sits on line {other}")
    return found


def assert_legible(circuit):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fig = draw_schematic(circuit, values=True)
    problems = overlaps(fig)
    assert not problems, problems[:10]
    # the figure holds every label inside it
    W, H = fig.get_size_inches() * fig.dpi
    for b, _, text in rendered(fig)[0]:
        assert b.x0 >= -1 and b.x1 <= W + 1 and b.y0 >= -1 and b.y1 <= H + 1, text


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_schematics_are_legible(name):
    assert_legible(load_circuit(CIRCUITS / f"{name}.toml"))


def test_the_checker_sees_an_overlap():
    """The measurement itself: a label moved onto a bus is reported."""
    circuit = load_circuit(CIRCUITS / "rhis.toml")
    lay = layout(circuit)
    bus = lay.buses[0]
    lay.labels.append(type(lay.labels[0])("stray", (bus.x0 + bus.x1) / 2, bus.y, 6.0,
                                          "center", "center", owner="stray"))
    problems = overlaps(draw_schematic(lay))
    assert any("'stray' overlaps line net:" in p for p in problems)


@st.composite
def random_circuits(draw) -> str:
    """Cylinders and struts at random corners, chambers in 1-4 circuits, each circuit's
    accumulator on the net, behind a valve (linear or asymmetric orifice) or behind a pipe,
    some nets split by a further valve; springs, bump stops and anti-roll bars."""
    lines = ['format_version = 1', '[suspension]', 'name = "random"', 'vehicle = "suv-7dof"',
             '[components.springs]', 'type = "spring"', 'corners = ["FL", "FR", "RL", "RR"]',
             'rate = 3e4', '[components.dampers]', 'type = "damper"',
             'corners = ["FL", "FR", "RL", "RR"]', 'coefficient = 2500']
    if draw(st.booleans()):
        lines += ['[components.stops]', 'type = "bump_stop"', 'corners = ["FL", "FR"]',
                  'rate = 2e5', 'bump_clearance = 0.06', 'rebound_clearance = 0.08']
    if draw(st.booleans()):
        lines += ['[components.bar_front]', 'type = "antiroll_bar"', 'corners = ["FL", "FR"]',
                  'rate = 2e4']
    chambers = []
    for k in range(draw(st.integers(1, 8))):
        corner = draw(st.sampled_from(CORNERS))
        if draw(st.integers(0, 3)) == 0:
            lines += [f'[components.strut{k}]', 'type = "strut"', f'corner = "{corner}"',
                      'bore = 0.05']
            chambers.append(f"strut{k}.chamber")
        else:
            lines += [f'[components.cylinder_{corner}_{k}]', 'type = "cylinder"',
                      f'corner = "{corner}"', 'bore = 0.032', 'rod = 0.014']
            chambers += [f"cylinder_{corner}_{k}.top", f"cylinder_{corner}_{k}.bottom"]
    circuits = draw(st.integers(1, 4))
    labels = [draw(st.integers(0, circuits - 1)) for _ in chambers]
    nets = []
    for c in sorted(set(labels)):
        ports = [f'"{ch}"' for ch, lab in zip(chambers, labels) if lab == c]
        if len(ports) > 1 and draw(st.booleans()):   # a valve between two chamber nets
            lines += [f'[components.split_valve_{c}]', 'type = "valve"', 'resistance = 3e8']
            nets.append(f'side{c} = [{ports.pop()}, "split_valve_{c}.a"]')
            ports.append(f'"split_valve_{c}.b"')
        lines += [f'[components.accumulator_{c}]', 'type = "accumulator"', 'volume = 3e-4',
                  'precharge = 1.0e6', 'working_pressure = 2.0e6', 'gamma = 1.4']
        link = draw(st.sampled_from(["direct", "valve", "orifice", "pipe"]))
        if link == "direct":
            nets.append(f'n{c} = [{", ".join(ports)}, "accumulator_{c}.port"]')
            continue
        two = f"{link}_{c}"
        if link == "valve":
            lines += [f'[components.{two}]', 'type = "valve"', 'resistance = 3e8']
        elif link == "orifice":
            lines += [f'[components.{two}]', 'type = "valve"', 'model = "orifice"',
                      'coefficient = 2e13', 'coefficient_rebound = 6e13',
                      'reference_flow = 2e-4']
        else:
            lines += [f'[components.{two}]', 'type = "pipe"', 'length = 2.0',
                      'diameter = 0.01']
        nets += [f'n{c} = [{", ".join(ports)}, "{two}.a"]',
                 f'gas{c} = ["{two}.b", "accumulator_{c}.port"]']
    lines += ['[nets]']
    return "\n".join(lines + nets) + "\n"


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(random_circuits())
def test_random_schematics_are_legible(text):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            circuit = parse_circuit(text, "random.toml")
    except HydronetError:
        return
    assert_legible(circuit)


@pytest.mark.parametrize("sets, circuits", [("double:FL,FR,RL,RR", 2),
                                             ("double:FL,FR,RL,RR", 3),
                                             ("single:FL,FR,RL,RR double:FL,FR,RL,RR", 3)])
def test_synthesised_schematics_are_legible(sets, circuits):
    space = ChamberSpace([CylinderSet.parse(s) for s in sets.split()])
    found = synthesize(space, circuits, Spec.parse(""), limit=10 ** 5).found
    rng = np.random.default_rng(7)
    for k in rng.choice(len(found), size=min(4, len(found)), replace=False):
        text = circuit_text(space, found[k], f"synthesised{k}")
        assert_legible(parse_circuit(text, f"synthesised{k}.toml"))


def test_legend_says_what_each_circuit_does():
    """RHIS's diagonal circuits stiffen roll (and a little bounce, from the rods); RPITIS's
    pitch circuits stiffen pitch; the shares are the diagonal of k r r^T normalised."""
    lay = layout(load_circuit(CIRCUITS / "rhis.toml"))
    legend = [lab.text.replace("\n", " ") for lab in lay.labels if lab.owner == "legend"]
    assert any(t.startswith("circuit A: stiffens roll 99 %, bounce 1 %") for t in legend)
    roles = {r.volume: r for r in circuit_roles(SuspensionModel(
        load_circuit(CIRCUITS / "rpitis.toml")))}
    assert roles["C"].modes[0] == "pitch" and roles["A"].modes[0] == "roll"
    for role in roles.values():
        assert sum(role.shares.values()) == pytest.approx(1.0, abs=1e-12)
    # struts on one axle: bounce and pitch equally (ZWHPIS's front circuit)
    roles = {r.volume: r for r in circuit_roles(SuspensionModel(
        load_circuit(CIRCUITS / "zwhpis.toml")))}
    assert roles["C"].shares["bounce"] == pytest.approx(0.5, abs=1e-12)
    assert roles["C"].shares["pitch"] == pytest.approx(0.5, abs=1e-12)


def test_valve_direction_is_shown_where_the_valve_is_asymmetric():
    """A symmetric valve has no direction mark; an orifice stiffer in rebound shows its a->b
    direction, pointing from its a net's bus to its b net's."""
    text = (CIRCUITS / "zwhpis.toml").read_text()
    plain = load_circuit(CIRCUITS / "zwhpis.toml")
    valves = [c for c in plain.components.values() if c.type_name == "valve"]
    assert valves and not any(is_asymmetric(c) for c in valves)
    assert "\u2192" not in "".join(lab.text for lab in layout(plain).labels
                                    if lab.owner.startswith("part:"))
    name = valves[0].name
    marked = parse_circuit(text.replace(f"[components.{name}]", f"[components.{name}]\n"
                                        "coefficient_rebound = 5e13", 1), "marked.toml",
                           folder=CIRCUITS)
    valve = marked.components[name]
    valve.values.update(model="orifice", coefficient=2e13, reference_flow=1e-4)
    assert is_asymmetric(valve)
    lay = layout(marked)
    label = next(lab.text for lab in lay.labels if lab.owner == f"part:{name}")
    el = next(e for e in lay.elements if e.name == name)
    a, b = el.nets
    ya, yb = (next(bus.y for bus in lay.buses if bus.net == n) for n in (a, b))
    assert el.direction == ("down" if ya > yb else "up")
    assert ("a\u2192b \u2193" if ya > yb else "a\u2192b \u2191") in label


def test_values_are_written_beside_the_parts():
    lay = layout(load_circuit(CIRCUITS / "rpitis-half.toml"), values=True)
    text = {lab.owner: lab.text for lab in lay.labels}
    assert "\u00d843.8/14 mm" in text["part:roll_FL"]
    assert "0.723 L, 1 MPa" in text["part:acc_A"]
    assert "\u00d8" not in "".join(lab.text for lab in layout(
        load_circuit(CIRCUITS / "rpitis-half.toml")).labels if lab.owner == "part:roll_FL")


def test_a_circuit_without_hydraulics_shows_its_corners():
    """SD: springs and dampers drawn at every corner, no empty box."""
    lay = layout(load_circuit(CIRCUITS / "sd.toml"))
    kinds = {(p.corner, p.kind) for p in lay.parts}
    assert kinds == {(c, k) for c in CORNERS for k in ("spring", "damper")}
