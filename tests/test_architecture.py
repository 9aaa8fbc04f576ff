"""The package's layout: stages import only stages below them, no import circles, and
matplotlib and sympy each stay in their one stage."""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import networkx as nx
import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "hydronet"

# the pipeline, lowest first: a module may import its own stage and the stages before it
STAGES = ("foundation", "circuit", "statics", "linear", "ride", "timedomain", "design", "export",
          "calibration",
          "pictures", "editor", "cli", "api")
FOUNDATION = {"errors", "files", "numbers", "textutil", "progress", "tables"}
# result objects may offer .plot() and notebook displays that hand over to hydronet.pictures
PICTURE_HOOKS = {"plot", "_repr_html_", "_repr_png_", "_repr_svg_"}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def stage(module: str) -> str:
    parts = module.split(".")
    if len(parts) == 1 or parts[1] == "__main__":
        return "api"
    return "foundation" if parts[1] in FOUNDATION else parts[1]


def imports(module: str) -> list[tuple[str, str | None, int]]:
    """(imported module, enclosing function name or None, line) for every import."""
    path = MODULES[module]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = []

    def visit(node, func):
        for child in ast.iter_child_nodes(node):
            name = child.name if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)) \
                else func
            if isinstance(child, ast.Import):
                found.extend((a.name, func, child.lineno) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:
                    anchor = package.split(".")
                    anchor = anchor[:len(anchor) - child.level + 1]
                    base = ".".join(anchor + ([base] if base else []))
                found.append((base, func, child.lineno))
                for a in child.names:  # from hydronet.x import module
                    if f"{base}.{a.name}" in MODULES:
                        found.append((f"{base}.{a.name}", func, child.lineno))
            visit(child, name)

    visit(tree, None)
    return found


def internal(target: str) -> str | None:
    """The hydronet module that an import of ``target`` loads, or None for third parties."""
    while target and target not in MODULES:
        target = target.rpartition(".")[0]
    return target or None


def test_stages_import_only_lower_stages():
    bad = []
    for module in MODULES:
        for target, func, line in imports(module):
            dep = internal(target)
            if dep is None or dep == "hydronet":
                continue
            if STAGES.index(stage(dep)) <= STAGES.index(stage(module)):
                continue
            if func in PICTURE_HOOKS and stage(dep) == "pictures":
                continue
            bad.append(f"{module}:{line} imports {dep} ({stage(module)} -> {stage(dep)})")
    assert not bad, "\n".join(bad)


def test_no_import_circles():
    for scope in ("module level", "anywhere"):
        graph = nx.DiGraph()
        graph.add_nodes_from(MODULES)
        for module in MODULES:
            for target, func, _ in imports(module):
                dep = internal(target)
                if dep is None or dep == module or (scope == "module level" and func):
                    continue
                if func in PICTURE_HOOKS and stage(dep) == "pictures":
                    continue
                if MODULES[dep].name == "__init__.py" and dep != "hydronet":
                    continue  # a stage's __init__ holds only its docstring
                graph.add_edge(module, dep)
        cycles = list(nx.simple_cycles(graph))
        assert not cycles, f"import circles ({scope}): {cycles}"


@pytest.mark.parametrize("library, home", [("matplotlib", "pictures"), ("sympy", "statics")])
def test_libraries_stay_in_their_stage(library, home):
    users = sorted({f"{m}:{line}" for m in MODULES for target, _, line in imports(m)
                    if target.split(".")[0] == library and stage(m) != home})
    assert not users, f"{library} imported outside hydronet/{home}/: {users}"


def test_stage_packages_hold_only_a_docstring():
    for name in STAGES[1:-1]:
        tree = ast.parse((PACKAGE / name / "__init__.py").read_text(encoding="utf-8"))
        body = [n for n in tree.body if not (isinstance(n, ast.Expr)
                                             and isinstance(n.value, ast.Constant))]
        if name == "cli":  # the console script's entry point
            body = [n for n in body if not isinstance(n, (ast.ImportFrom, ast.Assign))]
        assert not body, f"hydronet/{name}/__init__.py should hold only its docstring"
        assert "May import" in ast.get_docstring(tree), name


def test_every_module_says_what_it_is_for():
    missing = [m for m, p in MODULES.items()
               if not ast.get_docstring(ast.parse(p.read_text(encoding="utf-8")))]
    assert not missing, missing


def test_each_module_imports_alone():
    """Every module imports in a fresh interpreter state (no hydronet module loaded before)."""
    script = (
        "import importlib, sys\n"
        f"names = {sorted(m for m in MODULES if not m.endswith('__main__'))!r}\n"
        "bad = []\n"
        "for name in names:\n"
        "    for loaded in [m for m in sys.modules if m.split('.')[0] == 'hydronet']:\n"
        "        del sys.modules[loaded]\n"
        "    try:\n"
        "        importlib.import_module(name)\n"
        "    except Exception as exc:\n"
        "        bad.append(f'{name}: {exc!r}')\n"
        "print('\\n'.join(bad))\n")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         cwd=PACKAGE.parent, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "", out.stdout
