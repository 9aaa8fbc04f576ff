"""Pictures: the schematic's geometry is a readable hydraulic diagram for every shipped
circuit and a user's; the draw, plot and report verbs write their files; the report renders
in headless Chromium when it is installed."""
from __future__ import annotations

import shutil
import subprocess
from itertools import combinations

import numpy as np
import pytest

from hydronet import SuspensionModel, load_circuit, parse_circuit
from hydronet.cli.main import main
from hydronet.pictures.layout import BUS_GAP, CYL_H, CYL_W, layout
from hydronet.pictures.schematic import draw_schematic
from hydronet.timedomain.damping import damping_curves

from .conftest import CIRCUITS, SHIPPED

USER = (CIRCUITS / "rhis.toml").read_text().replace('name = "RHIS"', 'name = "mine"').replace(
    'A = ["cyl_FL.top", "cyl_RL.top", "cyl_FR.bottom", "cyl_RR.bottom", "acc_A.port"]',
    'A = ["cyl_FL.top", "cyl_RR.top", "cyl_FR.bottom", "cyl_RL.bottom", "acc_A.port"]').replace(
    'B = ["cyl_FR.top", "cyl_RR.top", "cyl_FL.bottom", "cyl_RL.bottom", "acc_B.port"]',
    'B = ["cyl_FR.top", "cyl_RL.top", "cyl_FL.bottom", "cyl_RR.bottom", "acc_B.port"]')


def circuits():
    out = {name: load_circuit(CIRCUITS / f"{name}.toml") for name in SHIPPED}
    out["user"] = parse_circuit(USER, "mine.toml")
    return out


def segments(lay):
    for wire in lay.wires:
        for (x0, y0), (x1, y1) in zip(wire.points, wire.points[1:]):
            yield wire.colour, (x0, y0, x1, y1)


@pytest.mark.parametrize("name, circuit", circuits().items())
def test_schematic_is_a_readable_diagram(name, circuit):
    lay = layout(circuit)
    bus = {b.net: b for b in lay.buses}
    net_of = circuit.network.net_of
    # every connected chamber has a wire that ends on its own bus with a junction dot
    for cyl in lay.parts:
        for port in cyl.ports:
            n = net_of.get(f"{cyl.name}.{port}")
            if n is None:
                continue
            ends = [w for w in lay.wires if w.points[0] == cyl.ports[port]]
            assert len(ends) == 1 and ends[0].dot is not None
            x, y = ends[0].dot
            assert y == pytest.approx(bus[n].y) and bus[n].x0 <= x <= bus[n].x1
    # no two vertical lines of different circuits overlap (they could be misread as one)
    vertical = [(c, s) for c, s in segments(lay) if s[0] == s[2] and s[1] != s[3]]
    for (c1, a), (c2, b) in combinations(vertical, 2):
        if a[0] == pytest.approx(b[0]) and (a[1], a[3]) != (b[1], b[3]):
            lo = max(min(a[1], a[3]), min(b[1], b[3]))
            hi = min(max(a[1], a[3]), max(b[1], b[3]))
            assert hi - lo <= 1e-9 or c1 == c2, (name, a, b)
    # buses are distinct levels; cylinders do not overlap each other
    levels = sorted(b.y for b in lay.buses)
    assert all(b - a > 0.3 for a, b in zip(levels, levels[1:]))
    for p, q in combinations(lay.parts, 2):
        assert abs(p.x - q.x) >= CYL_W or abs(p.y - q.y) >= CYL_H
    # every accumulator and two-port is drawn; elements sharing a column are a bus gap apart
    hydraulic = [c for c in circuit.components.values()
                 if c.type_name in ("accumulator", "valve", "pipe")]
    assert sorted(e.name for e in lay.elements) == sorted(c.name for c in hydraulic)
    spans = {e.name: sorted((bus[n].y for n in e.nets), reverse=True) for e in lay.elements}
    for p, q in combinations(lay.elements, 2):
        if p.x == pytest.approx(q.x):
            (p_hi, *_, p_lo), (q_hi, *_, q_lo) = spans[p.name] * 2, spans[q.name] * 2
            p_lo -= BUS_GAP if p.kind == "accumulator" else 0
            q_lo -= BUS_GAP if q.kind == "accumulator" else 0
            assert p_hi < q_lo or q_hi < p_lo, (name, p.name, q.name)


@pytest.mark.parametrize("name", [*SHIPPED, "user"])
def test_draw_and_plot_every_circuit(name, tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(USER)
    target = str(path) if name == "user" else name
    for ext in ("png", "svg"):
        assert main(["draw", target, "--plot", str(tmp_path / f"s.{ext}")]) == 0
        assert (tmp_path / f"s.{ext}").stat().st_size > 5_000
    assert main(["plot", "modes", target, "--plot", str(tmp_path / "m.png")]) == 0
    assert main(["plot", "stiffness", target, "--points", "7",
                 "--plot", str(tmp_path / "k.pdf")]) == 0


@pytest.mark.parametrize("name", ["rhis", "zwhpis", "rpitis-half", "arb"])
def test_damping_curve_slope_is_the_linear_mode_damping(name):
    from hydronet import mode_stiffness
    model = SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml"))
    curves = damping_curves(model, points=201)
    linear = mode_stiffness(model).damping
    for mode, v in curves.velocity.items():
        f, i = curves.force[mode], len(v) // 2
        assert f[i] == pytest.approx(0.0, abs=1e-9 * abs(f).max())
        assert (f[i + 1] - f[i - 1]) / (v[i + 1] - v[i - 1]) == pytest.approx(linear[mode],
                                                                            rel=1e-3)
        # resists the motion (the thesis's moment arms w need not be the velocity pattern u,
        # so w.F need not grow monotonically once table valves blow off unequally)
        assert np.all(f * v >= 0)


def test_table_valves_soften_at_high_flow():
    """Thesis figure 5.4's valve shape: the secant damping at the largest velocity is below
    the slope at zero (RPITIS-half's roll and pitch valves)."""
    curves = damping_curves(SuspensionModel(load_circuit(CIRCUITS / "rpitis-half.toml")))
    for mode in ("roll", "pitch"):
        v, f = curves.velocity[mode], curves.force[mode]
        i = len(v) // 2
        slope = (f[i + 1] - f[i - 1]) / (v[i + 1] - v[i - 1])
        assert f[-1] / v[-1] < 0.9 * slope


@pytest.mark.parametrize("argv, text", [
    (["draw", "rhis", "--plot", "x.gif"], ".png or .svg or .pdf"),
    (["draw", "rhis", "--plot", "/no/such/folder/x.png"], "does not exist"),
    (["plot", "modes", "rhis", "arb", "--plot", "m.png"], "unrecognized arguments: arb"),
    (["report", "rhis", "--html", "r.pdf"], ".html"),
])
def test_bad_picture_requests(argv, text, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


PROBE = """<script>
window.addEventListener('load', () => {
  const el = document.documentElement;
  const r = {scroll: el.scrollWidth, inner: window.innerWidth,
    images: [...document.images].map(i => [i.alt, i.naturalWidth, i.naturalHeight]),
    svgs: [...document.querySelectorAll('svg')].map(s => {
      const b = s.getBoundingClientRect(); return [s.getAttribute('aria-label'), b.width, b.height,
      s.querySelectorAll('text').length]; }),
    rows: [...document.querySelectorAll('tr[data-verdict]')].map(tr => [tr.cells[0].innerText,
      tr.cells[1].innerText, tr.cells[3].innerText])};
  const pre = document.createElement('pre'); pre.id = 'probe'; pre.textContent = JSON.stringify(r);
  document.body.appendChild(pre);
});
</script></body>"""


def probe(browser: str, page, width: int = 1280) -> dict:
    """Load ``page`` in headless Chromium at ``width`` px and read what the page measured of
    itself: its scroll width, every image's natural size, every SVG's size and text count,
    and the certificate rows (verdict and claims as rendered)."""
    import html as html_module
    import json
    import re
    probed = page.with_name("probe.html")
    probed.write_text(page.read_text().replace("</body>", PROBE))
    dom = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                          "--hide-scrollbars", f"--window-size={width},900",
                          "--virtual-time-budget=10000", "--dump-dom", probed.as_uri()],
                         check=True, capture_output=True, text=True, timeout=180).stdout
    found = re.search(r'<pre id="probe">(.*?)</pre>', dom, re.S)
    assert found, "the page did not finish loading"
    return json.loads(html_module.unescape(found.group(1)))


def claims_contradict(verdict: str, claims: str) -> list[str]:
    """Claims whose PASS or FAIL disagrees with the verdict's coupled pairs."""
    import re
    coupled: set[frozenset] = set()
    if verdict.startswith("coupled: "):
        pairs = verdict.removeprefix("coupled: ").split(";")[0]
        coupled = {frozenset(p.strip().split("-")) for p in pairs.split(",")}
    touched = {m for p in coupled for m in p}
    wrong = []
    for line in claims.splitlines():
        text, _, result = line.rpartition(": ")
        passed = result.strip() == "PASS"
        m = re.match(r"(\w+) and (\w+) coupled", text)
        if m:
            holds = frozenset(m.groups()) in coupled
        elif "decoupled from the other modes" in text:
            modes = re.findall(r"bounce|roll|pitch|warp", text.split("decoupled")[0])
            holds = not (set(modes) & touched)
        elif text.startswith("all four modes decoupled"):
            holds = not coupled
        else:
            continue
        if holds != passed:
            wrong.append(f"{line!r} against the verdict {verdict!r}")
    return wrong


def test_claims_checker_sees_a_contradiction():
    assert claims_contradict("coupled: roll-warp; bounce and pitch decoupled from every "
                             "other mode", "roll and warp decoupled from the other modes "
                             "(stiffness): PASS")
    assert not claims_contradict("decoupled: no off-diagonal stiffness term between any two "
                                 "modes", "all four modes decoupled (stiffness): PASS")


def test_report_is_self_contained_and_renders(tmp_path):
    out = tmp_path / "report.html"
    assert main(["report", "sd-14dof", "rpitis-half", "rhis", "--html", str(out)]) == 0
    text = out.read_text()
    for section in ("Circuits", "Mode stiffness and decoupling certificate", "Modes of the "
                    "coupled 7-DOF vehicle", "Frequency responses", "Stiffness and damping "
                    "curves", "Ride: ISO 8608 class C road", "Nonlinear 14-DOF time domain"):
        assert section in text
    assert "http://" not in text.replace("http://www.w3.org", "") and "https://" not in text
    assert text.count('src="data:image/png;base64,') >= 9
    assert text.count('<svg class="schematic"') == 3      # vector schematics, text as text
    assert "fishhook: time histories" in text and "braking: time histories" in text
    assert text.count("<td class=\"l\">RHIS</td>") >= 3  # certificate, ride, time domain
    assert len(text.encode()) < 3e6
    browser = chromium()
    if browser is None:
        pytest.skip("chromium not installed (Debian: apt-get install chromium)")
    seen = probe(browser, out)
    assert seen["scroll"] <= seen["inner"] == 1280           # no horizontal scroll at 1280 px
    assert seen["images"] and all(w > 0 and h > 0 for _, w, h in seen["images"])
    assert len(seen["svgs"]) == 3
    assert all(w > 200 and h > 200 and texts > 10 for _, w, h, texts in seen["svgs"])
    assert len(seen["rows"]) == 3
    for name, verdict, claims in seen["rows"]:
        assert "PASS" in claims or "FAIL" in claims, name
        assert not claims_contradict(verdict, claims), name
    shot = tmp_path / "shot.png"
    subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                    "--window-size=1280,3000", f"--screenshot={shot}", out.as_uri()],
                   check=True, capture_output=True, timeout=180)
    import matplotlib.image as mpimg
    pixels = mpimg.imread(shot)
    assert pixels.shape[0] == 3000 and pixels.shape[1] == 1280
    ink = (pixels[..., :3].mean(axis=2) < 0.6).mean()  # text, lines and pictures, not blank
    assert 0.01 < ink < 0.6


def test_plots_return_figures_and_never_touch_pyplot_or_the_backend(tmp_path):
    """A plot written to a file neither switches the user's backend nor registers a pyplot
    figure (notebooks keep their inline figures); the Figure is returned to the caller."""
    import matplotlib
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    from hydronet import load_circuit
    from hydronet.statics.curves import static_curves

    backend, open_before = matplotlib.get_backend(), plt.get_fignums()
    circuit = load_circuit("rhis")
    figures = [draw_schematic(circuit, tmp_path / "s.svg"),
               static_curves(SuspensionModel(circuit), points=7).plot(tmp_path / "c.png")]
    assert all(isinstance(f, Figure) for f in figures)
    assert matplotlib.get_backend() == backend and plt.get_fignums() == open_before
    assert (tmp_path / "s.svg").stat().st_size > 1000 and (tmp_path / "c.png").exists()


def test_results_show_themselves_in_a_notebook():
    """_repr_html_ of the main results: their text report (units and definitions) and a
    table, escaped; a run shows its metrics; a tuning its report."""
    import hydronet
    from hydronet.statics.model import SuspensionModel
    circuit = load_circuit(CIRCUITS / "rhis.toml")
    stiffness = hydronet.mode_stiffness(circuit)._repr_html_()
    assert "N m/rad" in stiffness and "<table>" in stiffness
    check = hydronet.check(circuit)._repr_html_()
    assert "decoupled" in check and "Phi^T K_i Phi" in check
    assert check.count("0 (given equal parameters)") == 12 and "<details>" in check
    assert "A: stiffens roll 99 %, bounce 1 %" in check    # what each circuit does
    modal = hydronet.modal_analysis(hydronet.couple(SuspensionModel(circuit)))._repr_html_()
    assert "body roll" in modal and "Hz" in modal
    assert "src='data:image/png;base64," in modal          # the mode-shape thumbnails
    fixed = hydronet.modal_analysis(hydronet.couple(SuspensionModel(circuit), "fixed-body"))
    assert "<img" not in fixed._repr_html_()                # no body to draw
    run = hydronet.simulate(SuspensionModel(load_circuit(CIRCUITS / "sd-14dof.toml")),
                            duration=0.5)._repr_html_()
    assert "max_roll_deg" in run and "completed" in run
    tuned = hydronet.tune(circuit, {"acc_*.volume": (1e-4, 8e-4)},
                          {"roll_stiffness": 150e3}, recheck=False)._repr_html_()
    assert "met" in tuned and tuned.startswith("<pre>")
