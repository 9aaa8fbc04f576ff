"""Shared by the chapter examples: the command line (--out, --quick) and model loading."""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import hydronet  # noqa: E402

CIRCUITS = Path(__file__).resolve().parent.parent / "circuits"


def arguments(chapter: str, doc: str) -> argparse.Namespace:
    """``--out DIR`` (default ``out/<chapter>``, ignored by git) and ``--quick`` (short runs, for tests)."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--out", default=f"out/{chapter}", help="folder for the figures")
    parser.add_argument("--quick", action="store_true", help="small settings (tests)")
    args, _ = parser.parse_known_args()
    args.out = Path(args.out)
    args.out.mkdir(parents=True, exist_ok=True)
    return args


def model(name: str, vehicle: str | None = None, **overrides) -> hydronet.SuspensionModel:
    circuit = hydronet.load_circuit(CIRCUITS / f"{name}.toml", vehicle=vehicle)
    if overrides:
        from hydronet.circuit.parameters import with_parameters
        circuit = with_parameters(circuit, overrides)
    return hydronet.SuspensionModel(circuit)


def save(fig, folder: Path, name: str) -> None:
    import matplotlib.pyplot as plt
    path = folder / name
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


def save_mode_curves(models, folder: Path, quick: bool) -> None:
    """Stiffness and damping curves of ``models`` (fewer points with ``quick``)."""
    from hydronet.pictures.plots import plot_mode_curves
    from hydronet.statics.curves import static_curves
    from hydronet.timedomain.damping import damping_curves
    points = 9 if quick else 41
    save(plot_mode_curves([static_curves(m, points=points) for m in models],
                          [damping_curves(m, points=points) for m in models]),
         folder, "mode-curves.png")
