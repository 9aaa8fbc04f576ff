"""Every public function, class and method of the package has a numpydoc docstring: a
``Parameters`` section where it takes arguments, a ``Returns`` (or ``Yields``) section where a
module-level function returns a value."""
from __future__ import annotations

import ast
from pathlib import Path

import hydronet

PACKAGE = Path(hydronet.__file__).resolve().parent


def _decorated_property(node) -> bool:
    return any((isinstance(d, ast.Name) and d.id in ("property", "cached_property"))
               or (isinstance(d, ast.Attribute) and d.attr == "setter")
               for d in node.decorator_list)


def missing() -> list[str]:
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if "cli" in path.relative_to(PACKAGE).parts:
            continue  # the command line documents itself through --help (tested there)
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in tree.body:
            if not isinstance(node, (ast.FunctionDef, ast.ClassDef)) or node.name[0] == "_":
                continue
            items = [(node, None)]
            if isinstance(node, ast.ClassDef):
                items += [(n, node.name) for n in node.body
                          if isinstance(n, ast.FunctionDef) and n.name[0] != "_"]
            for n, owner in items:
                name = f"{path.relative_to(PACKAGE.parent)}:{owner + '.' if owner else ''}{n.name}"
                doc = ast.get_docstring(n)
                if not doc:
                    out.append(f"{name}: no docstring")
                    continue
                if not isinstance(n, ast.FunctionDef) or _decorated_property(n):
                    continue
                args = [a.arg for a in n.args.args + n.args.kwonlyargs
                        if a.arg not in ("self", "cls")] + \
                    ([n.args.vararg.arg] if n.args.vararg else []) + \
                    ([n.args.kwarg.arg] if n.args.kwarg else [])
                if args and "Parameters" not in doc:
                    out.append(f"{name}: no Parameters section")
                ret = n.returns
                returns = ret is not None and not (isinstance(ret, ast.Constant)
                                                   and ret.value is None)
                if owner is None and returns and "Returns" not in doc and "Yields" not in doc:
                    out.append(f"{name}: no Returns section")
    return out


def test_every_public_name_has_a_numpydoc_docstring():
    problems = missing()
    assert not problems, "\n".join(problems)


def test_the_top_level_api_is_documented():
    for name in hydronet.__all__:
        obj = getattr(hydronet, name)
        if isinstance(obj, tuple):  # MODES
            continue
        assert obj.__doc__ and len(obj.__doc__.strip()) > 20, name
