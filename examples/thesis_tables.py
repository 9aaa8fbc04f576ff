"""Side-by-side modal tables: the thesis (Tables 3.3, 3.4, 3.6, 6.2) against hydronet.

Prints markdown tables (the ones in docs/validation.md): for each configuration, each mode
name of the thesis with its frequency, ours by our naming rule, and the difference; our
damping ratios beside Table 3.3's.
"""
import json
from pathlib import Path

import hydronet
from hydronet.linear.coupler import couple
from hydronet.linear.modal import modal_analysis

ROOT = Path(__file__).resolve().parent.parent
THESIS = json.loads((ROOT / "tests" / "data" / "thesis_modal.json").read_text())
ORDER = ("body roll", "body bounce", "body pitch", "wheel bounce", "wheel roll",
         "wheel pitch", "warp")
ALIASES = THESIS["aliases"]


def match(mine, mode, circuit):
    """Our mode for a thesis name: the one with its physical content (Table 3.3's shapes)."""
    alias = dict(ALIASES["wheel"])
    if circuit in ALIASES["body_circuits"]:
        alias.update(ALIASES["body"])
    return mine.get(alias.get(mode)) or mine.get(mode)


def ours(name, linearisation="polytropic"):
    circuit = hydronet.load_circuit(ROOT / "circuits" / f"{name}.toml")
    result = modal_analysis(couple(hydronet.SuspensionModel(circuit, linearisation))).by_name()
    return name, result


def table(title, rows):
    print(f"\n{title}\n")
    print("| configuration | " + " | ".join(ORDER) + " |")
    print("| --- |" + " --- |" * len(ORDER))
    for label, theirs, (circuit, mine) in rows:
        cells = []
        for mode in ORDER:
            m = match(mine, mode, circuit)
            t = theirs.get(mode)
            if m is None or t is None:
                cells.append("-")
            else:
                cells.append(f"{t:g} / {m.frequency_hz:.3f} ({100 * (m.frequency_hz / t - 1):+.1f} %)"
                             + (f" [{m.name}]" if m.name != mode else ""))
        print(f"| {label} | " + " | ".join(cells) + " |")


print("Natural frequency (Hz): thesis / hydronet (difference), polytropic gas linearisation.")
print("Columns are the thesis's mode names; our mode is the one with the same physical content")
print("(Table 3.3's shapes, see the aliases in tests/data/thesis_modal.json), its own name in")
print("brackets where our rule names it differently.")
table("Table 3.4 (and 3.6)", [
    (n.upper(), THESIS["table_3_4"][n], ours(n)) for n in ("sd", "arb", "rhis")]
    + [("PHIS (Table 3.6)", THESIS["table_3_6"]["phis"], ours("phis"))])
table("Table 6.2", [(n.upper(), THESIS["table_6_2"][n], ours(n)) for n in ("sd", "arb", "zwhpis")])
table("With the thesis linearisation (eq 3.26, gamma = 1)", [
    (n.upper(), THESIS[t][n], ours(n, "thesis"))
    for t, n in (("table_3_4", "rhis"), ("table_3_6", "phis"), ("table_6_2", "zwhpis"))])

_, sd = ours("sd")
print("\nTable 3.3, SD damping ratio: thesis / hydronet\n")
print("| " + " | ".join(ORDER) + " |")
print("|" + " --- |" * len(ORDER))
print("| " + " | ".join(f"{THESIS['table_3_3']['damping_ratio'][m]:g} / "
                        f"{match(sd, m, 'sd').damping_ratio:.3f}" for m in ORDER) + " |")
print("\nBody pitch-plane pair of SD: pitch/heave ratio (nose-down positive) and Olley centre\n")
for m in ("body bounce", "body pitch"):
    mode = match(sd, m, "sd")
    theirs = -THESIS["table_3_3"]["pitch_over_heave"][m]  # the thesis's column is nose-up
    print(f"- thesis {m} {THESIS['table_3_3']['frequency_hz'][m]} Hz, theta/z_0 = {theirs:+.3f}, "
          f"centre {1 / theirs:+.2f} m; ours ({mode.name}) {mode.frequency_hz:.3f} Hz, "
          f"theta/z_0 = {mode.shape['theta'] / mode.shape['z_0']:+.3f}, "
          f"centre {mode.centre:+.2f} m")
