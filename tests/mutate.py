"""Random mutations of circuit files for the fuzz tests: a small TOML writer and the
mutation of one value, table or key of a parsed circuit (shared by tests/test_fuzz.py and
its long run)."""
from __future__ import annotations

import math
import random
import tomllib

VALUES = [0, -1, 1, 1e-300, 5e-324, 1e300, 1e200, float("inf"), float("-inf"), float("nan"),
          -0.0, 2 ** 63, 3, 0.5, 1e6, 32, 1e-9, "text", "", True, False, [], [1, 2], [0.0],
          ["FL"], ["FL", "FL"], {}, {"a": 1}, "FX", [1e300, -1e300], [float("nan")]]


def dumps(data: dict) -> str:
    """TOML text of nested dicts of scalars and lists (what circuit files hold)."""
    out: list[str] = []

    def scalar(v) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, int):
            return str(v)
        if isinstance(v, float):
            if math.isnan(v):
                return "nan"
            if math.isinf(v):
                return "inf" if v > 0 else "-inf"
            return repr(v)
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        if isinstance(v, list):
            return "[" + ", ".join(scalar(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{" + ", ".join(f'"{k}" = {scalar(x)}' for k, x in v.items()) + "}"
        raise TypeError(type(v))

    def table(prefix: str, d: dict) -> None:
        plain = {k: v for k, v in d.items() if not isinstance(v, dict) or not v or
                 not all(isinstance(x, dict) for x in v.values())}
        nested = {k: v for k, v in d.items() if k not in plain}
        if prefix:
            out.append(f"[{prefix}]")
        for k, v in plain.items():
            out.append(f'"{k}" = {scalar(v)}')
        for k, v in nested.items():
            table(f'{prefix}."{k}"' if prefix else f'"{k}"', v)

    table("", data)
    return "\n".join(out) + "\n"


def mutate(text: str, rng: random.Random, count: int = 1) -> str:
    """``text`` with ``count`` random edits: a value replaced, scaled or deleted, a key added."""
    data = tomllib.loads(text)
    for _ in range(count):
        paths = []

        def walk(d, path):
            for k, v in d.items():
                paths.append(path + [k])
                if isinstance(v, dict):
                    walk(v, path + [k])
        walk(data, [])
        path = rng.choice(paths)
        parent = data
        for k in path[:-1]:
            parent = parent[k]
        key = path[-1]
        old = parent[key]
        kind = rng.random()
        if kind < 0.45 and isinstance(old, (int, float)) and not isinstance(old, bool):
            parent[key] = old * rng.choice([0, -1, 1e-3, 1e3, 1e6, 1e-6, 10, 0.1, 1e100,
                                            1e-100, 0.5, 2])
        elif kind < 0.55 and isinstance(old, list) and old:
            items = list(old)
            i = rng.randrange(len(items))
            items[i] = rng.choice(VALUES) if rng.random() < 0.5 else items[i]
            if rng.random() < 0.3:
                items = items[:rng.randrange(len(items) + 1)]
            parent[key] = items
        elif kind < 0.65:
            del parent[key]
        elif kind < 0.7:
            parent[rng.choice(["extra", key + "x", "type", "corner", "volume"])] = \
                rng.choice(VALUES)
        else:
            parent[key] = rng.choice(VALUES)
    return dumps(data)


def paths(text: str) -> list[list[str]]:
    """Every key path of a circuit's TOML (tables and values)."""
    out: list[list[str]] = []

    def walk(d, path):
        for k, v in d.items():
            out.append(path + [k])
            if isinstance(v, dict):
                walk(v, path + [k])
    walk(tomllib.loads(text), [])
    return out


def replace(text: str, path: list[str], value) -> str:
    """``text`` with the value at ``path`` replaced by ``value`` (any TOML value)."""
    data = tomllib.loads(text)
    parent = data
    for k in path[:-1]:
        parent = parent[k]
    parent[path[-1]] = value
    return dumps(data)
