"""The house checks, run as tests so that one command runs everything: ruff and strict mypy."""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import re
import shutil
import subprocess
import sys
import types
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tool(name: str) -> str:
    exe = Path(sys.executable).with_name(name)
    found = str(exe) if exe.exists() else shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is not installed: pip install -e '.[dev]'")
    return found


def test_ruff_is_clean() -> None:
    result = subprocess.run([_tool("ruff"), "check", "."], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_mypy_strict_is_clean() -> None:
    result = subprocess.run([_tool("mypy")], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_planning_layers_load_neither_matplotlib_nor_ipywidgets() -> None:
    code = ("import sys, namo_edu.physics, namo_edu.geometry, namo_edu.scenarios, namo_edu.cli; "
            "print(sorted(m for m in ('matplotlib', 'ipywidgets', 'IPython') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


# ---------------------------------------------------------------------------- docstrings

#: Modules others are writing now: not checked yet.
_DOCS_SKIP: tuple[str, ...] = ()
#: Modules whose docstrings their owner has not brought to numpydoc shape yet. The test
#: runs on them as a strict xfail, so it turns red (XPASS) the day they pass: remove them then.
_DOCS_PENDING: tuple[str, ...] = ()
_SECTION = re.compile(r"^(?P<name>[A-Z][A-Za-z ]*)\n(?P<rule>-+)$", re.MULTILINE)


def _package_modules() -> list[str]:
    """Every module of ``namo_edu`` (its ``__init__`` too), found without importing any."""
    import namo_edu

    names = ["namo_edu"]
    todo = [(list(namo_edu.__path__), "namo_edu.")]
    while todo:
        path, prefix = todo.pop()
        for info in pkgutil.iter_modules(path, prefix):
            name = info.name
            if name == "namo_edu.__main__" or any(name == s or name.startswith(s + ".") for s in _DOCS_SKIP):
                continue  # __main__ runs the command line when imported
            names.append(name)
            if info.ispkg:
                todo.append(([str(Path(path[0]) / name.rsplit(".", 1)[1])], name + "."))
    return sorted(names)


def _public_api(module: types.ModuleType) -> Iterator[tuple[str, Any, bool]]:
    """Every public function, class and method defined in ``module`` (not imported into it).

    Yields (qualified name, object, whether its parameters need a section).
    """
    for name, obj in sorted(vars(module).items()):
        if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isfunction(obj):
            yield name, obj, True
        elif inspect.isclass(obj):
            yield name, obj, "__init__" in vars(obj) or "__new__" in vars(obj)
            for attr, member in sorted(vars(obj).items()):
                if attr.startswith("_"):
                    continue
                if isinstance(member, staticmethod | classmethod):
                    yield f"{name}.{attr}", member.__func__, True
                elif inspect.isfunction(member):
                    yield f"{name}.{attr}", member, True
                elif isinstance(member, property):
                    yield f"{name}.{attr}", member, False


def _parameters(obj: Any) -> list[str]:
    """Parameter names of a function or a class's constructor, less self, cls and private ones."""
    target = obj
    if inspect.isclass(obj):
        target = vars(obj).get("__init__") or vars(obj).get("__new__")
    try:
        params = inspect.signature(target).parameters
    except (TypeError, ValueError):
        return []
    return [p for p in params if p not in ("self", "cls") and not p.startswith("_")]  # NamedTuple: _cls


def _docstring_problems(qualname: str, obj: Any, check_params: bool) -> list[str]:
    doc = obj.__doc__  # its own: not inherited, and not the signature a dataclass makes up
    if not doc and inspect.isfunction(obj) and inspect.getdoc(obj):
        return []  # an override that inherits its base method's docstring (checked there)
    if not doc or not doc.strip() or (inspect.isclass(obj) and doc.startswith(f"{obj.__name__}(")):
        return [f"{qualname}: no docstring"]
    doc = inspect.cleandoc(doc)
    lines = doc.splitlines()
    problems = []
    if not lines[0].strip():
        problems.append(f"{qualname}: the docstring does not start with a summary line")
    elif len(lines) > 1 and lines[1].strip():
        problems.append(f"{qualname}: the summary is more than one line (leave a blank line after it)")
    sections = {m["name"]: m["rule"] for m in _SECTION.finditer(doc)}
    for section, rule in sections.items():
        if len(rule) != len(section):
            problems.append(f"{qualname}: the underline of {section!r} is not as long as the title")
    if check_params and _parameters(obj):
        wanted = ("Parameters", "Attributes") if inspect.isclass(obj) else ("Parameters",)
        if not any(w in sections for w in wanted):
            problems.append(f"{qualname}: takes {', '.join(_parameters(obj))} but has no "
                            f"{' or '.join(repr(w) for w in wanted)} section")
    return problems


_MODULES = _package_modules()


@pytest.mark.parametrize(
    "module_name",
    [pytest.param(m, marks=pytest.mark.xfail(
        strict=True, reason=f"{m}: docstrings not in numpydoc shape yet; once they are, remove it "
        "from _DOCS_PENDING in tests/test_quality.py"))
     if m in _DOCS_PENDING else m for m in _MODULES],
)
def test_public_api_has_numpydoc_docstrings(module_name: str) -> None:
    """Every public function, class and method has a docstring with a one-line summary.

    Whatever takes parameters has a ``Parameters`` section (a class: ``Parameters`` or
    ``Attributes``), and every section's underline is as long as its title.
    """
    module = importlib.import_module(module_name)
    problems = [p for q, obj, check in _public_api(module) for p in _docstring_problems(q, obj, check)]
    assert not problems, f"{len(problems)} docstring problems in {module_name}:\n" + "\n".join(problems)


def test_the_api_page_lists_every_public_module() -> None:
    """docs/conf.py names every public top-level module of the package for the API page."""
    tree = ast.parse((ROOT / "docs" / "conf.py").read_text(encoding="utf-8"))
    listed: set[str] = set()
    for node in tree.body:
        names = [getattr(t, "id", "") for t in node.targets] if isinstance(node, ast.Assign) else []
        if any(n.endswith("API_MODULES") for n in names):
            listed.update(ast.literal_eval(node.value))
    tops = {m for m in _MODULES if m.count(".") == 1}
    public = {m for m in tops if not m.rsplit(".", 1)[1].startswith("_")}
    assert not public - listed, f"not on the API page (docs/conf.py API_MODULES): {sorted(public - listed)}"


def test_the_docstring_check_sees_every_module() -> None:
    assert {"namo_edu", "namo_edu.model", "namo_edu.push_search", "namo_edu.cli"} <= set(_MODULES)
    assert not any(m.startswith(_DOCS_SKIP) or m == "namo_edu.__main__" for m in _MODULES)


# ---------------------------------------------------------------------------- layers

ARCHITECTURE = ROOT / "docs" / "architecture.md"
PACKAGE = ROOT / "namo_edu"
#: The planning layer's modules may reach pymunk only through the world (physics) module,
#: and never draw.
PLANNING_FORBIDDEN = ("matplotlib", "ipywidgets", "IPython", "pymunk")


def _layer_of() -> dict[str, str]:
    """``LAYER_OF`` of docs/architecture.md (module → layer), the table its picture draws."""
    text = ARCHITECTURE.read_text(encoding="utf-8")
    start = text.index("LAYER_OF = {")
    tree = ast.parse(text[start:text.index("\n}\n", start) + 2])
    literal = ast.literal_eval(tree.body[0].value)  # type: ignore[attr-defined]
    return {mod: layer for mod, (layer, _colour) in literal.items()}


def _top(path: Path) -> str:
    rel = path.relative_to(PACKAGE)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def _runtime_nodes(tree: ast.AST) -> Iterator[ast.AST]:
    """Every node of a module but those under ``if TYPE_CHECKING:`` (imports for type hints)."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and getattr(child.test, "id", None) == "TYPE_CHECKING":
                todo.extend(child.orelse)
            else:
                todo.append(child)


def _imports(path: Path) -> set[str]:
    """Every module a file imports (top-level names; ``namo_edu.X`` as ``namo_edu.X``),
    at module level or inside functions."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    package = parts[:-1]
    found: set[str] = set()
    for node in _runtime_nodes(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                mods = [base + node.module.split(".")] if node.module else \
                    [base + [a.name] for a in node.names]
                found.update(".".join(m) for m in mods)
            elif node.module:
                found.add(node.module)
    out = set()
    for name in found:
        bits = name.split(".")
        out.add(".".join(bits[:2]) if bits[0] == "namo_edu" and len(bits) > 1 else bits[0])
    return out


def _module_files() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py")
                  if p.name != "__main__.py" and p != PACKAGE / "__init__.py")


def test_every_module_has_a_layer_on_the_architecture_page() -> None:
    layer_of = _layer_of()
    missing = sorted({_top(p) for p in _module_files()} - set(layer_of))
    assert not missing, f"docs/architecture.md LAYER_OF lacks {missing}"


def test_no_module_imports_from_a_layer_above_it() -> None:
    layer_of = _layer_of()
    rank = {layer: i for i, layer in enumerate(dict.fromkeys(layer_of.values()))}
    upward = []
    for path in _module_files():
        mod = _top(path)
        for dep in _imports(path):
            d = dep.split(".")[1] if dep.startswith("namo_edu.") else ""
            if d in layer_of and d != mod and rank[layer_of[d]] > rank[layer_of[mod]]:
                upward.append(f"{path.relative_to(ROOT)} ({layer_of[mod]}) imports {d} ({layer_of[d]})")
    assert not upward, "\n".join(upward)


def test_planning_layer_neither_draws_nor_touches_pymunk() -> None:
    layer_of = _layer_of()
    bad = [f"{p.relative_to(ROOT)} imports {dep}" for p in _module_files()
           if layer_of.get(_top(p)) == "planning"
           for dep in _imports(p) if dep in PLANNING_FORBIDDEN]
    assert not bad, "\n".join(bad)


def test_the_import_graph_has_no_cycle() -> None:
    """The architecture page draws the modules by their longest chain of imports: a DAG."""
    graph: dict[str, set[str]] = {}
    for path in _module_files():
        mod = _top(path)
        deps = {d.split(".")[1] for d in _imports(path) if d.startswith("namo_edu.")}
        graph.setdefault(mod, set()).update(deps - {mod})
    done: set[str] = set()

    def visit(mod: str, chain: tuple[str, ...]) -> None:
        assert mod not in chain, f"import cycle: {' -> '.join((*chain, mod))}"
        if mod not in done:
            for dep in sorted(graph.get(mod, ())):
                visit(dep, (*chain, mod))
            done.add(mod)

    for mod in sorted(graph):
        visit(mod, ())
