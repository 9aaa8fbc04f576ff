"""The design verbs of the command line: ``synthesize`` and ``sweep``."""
from __future__ import annotations

import json
from pathlib import Path

from .progress import Bar


def cmd_synthesize(args) -> int:
    from .synthesis import Spec, synthesize
    from .synthesis_files import circuit_text
    from .topology import ChamberSpace, CylinderSet

    space = ChamberSpace([CylinderSet.parse(c) for c in args.cylinders], args.symmetry)
    spec = Spec.parse(args.want)
    bar = Bar("synthesize")
    result = synthesize(space, args.circuits, spec, vented=args.vented, limit=args.limit,
                        progress=bar.update)
    bar.done(f"{result.classes:,} classes in {result.seconds:.2f} s")
    written = []
    if args.write:
        folder = Path(args.write)
        folder.mkdir(parents=True, exist_ok=True)
        for k, match in enumerate(result.found, 1):
            path = folder / f"synth-{k:03d}.toml"
            text = circuit_text(space, match, f"synth-{k:03d}")
            tmp = path.with_suffix(".toml.tmp")
            tmp.write_text(text)
            tmp.replace(path)
            match["file"] = str(path)
            written.append(path)
    if args.json:
        out = result.to_dict()
        for match in out["matches"]:
            match.pop("labels", None)
        print(json.dumps(out, indent=2))
        return 0
    print(f"{result.raw:,} raw assignments, {result.relabelled:,} up to relabelling, "
          f"{result.classes:,} classes up to symmetry ({args.symmetry}); "
          f"{len(result.found)} match {args.want} ({result.seconds:.2f} s)")
    for k, match in enumerate(result.found, 1):
        sig = match["signature"]
        levels = ", ".join(f"{m} {sig[m]}" for m in ("bounce", "roll", "pitch", "warp"))
        needs = [p for p, s in sig["pairs"].items() if s == "relations"]
        coupled = [p for p, s in sig["pairs"].items() if s == "coupled"]
        print(f"{k:3d}. {match['lines']} lines; {levels}"
              + (f"; decoupled given mirror-equal circuits: {', '.join(needs)}" if needs else "")
              + (f"; coupled: {', '.join(coupled)}" if coupled else "")
              + (f" -> {match['file']}" if "file" in match else ""))
        for net, ports in match["nets"].items():
            print(f"       {net}: {', '.join(ports)}")
        if match["vented"]:
            print(f"       vented: {', '.join(match['vented'])}")
    return 0


def add_commands(sub) -> None:
    """Register ``synthesize`` (and ``sweep``) on the main parser's subcommands."""
    p = sub.add_parser("synthesize", help="every interconnection topology meeting a mode "
                       "specification")
    p.add_argument("--cylinders", action="append", required=True,
                   help="a cylinder set, kind:corners, e.g. double:FL,FR,RL,RR or "
                   "single:FL,FR,RL,RR; repeat for several sets")
    p.add_argument("--circuits", type=int, required=True, help="at most this many circuits")
    p.add_argument("--want", default="", help="e.g. roll=stiff,bounce=unchanged,pitch="
                   "unchanged,warp=unchanged,decoupled (levels stiff, unchanged, free, any)")
    p.add_argument("--vented", action="store_true", help="allow chambers vented to the "
                   "reservoir (in no circuit)")
    p.add_argument("--symmetry", default="lr+fr", choices=("lr+fr", "lr", "none"),
                   help="mirror symmetries that identify topologies (default lr+fr)")
    p.add_argument("--limit", type=int, default=100, help="matches to keep (default 100)")
    p.add_argument("--write", metavar="DIR", help="write each match as a circuit file")
    p.add_argument("--json", action="store_true", help="JSON: raw, classes, matches")
    p.set_defaults(func=cmd_synthesize)
