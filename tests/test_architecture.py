"""The package's structure, read from its sources with ``ast``: imports go down the layers and
close no cycle (at module level or inside functions), no module is over 450 lines, no function
takes more than 12 parameters, and no packed vector is indexed with a bare number."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "fullcar"
DOCS = Path(__file__).resolve().parents[1] / "docs" / "architecture.md"

LAYERS = [
    ("_version", "_cache", "_jit", "errors", "fileio", "progress", "units", "vmath", "layouts"),
    ("params",),
    ("tires",),
    ("models",),
    ("control",),
    ("maneuvers",),
    ("sim",),
    ("analysis", "procedures"),
    ("plotting",),
    ("report", "fmu"),
    ("cli", "commands"),
    ("fullcar",),
]
"""Bottom to top; a module may import its own layer and the ones below. ``fullcar`` is the
package root (the public API), which imports every layer and is imported by none."""

LAYOUT_ARRAYS = {
    "x", "dx", "xt", "x0", "X0", "k1", "k2", "k3", "k4", "s", "p", "P", "cp", "CP", "cs",
    "cout", "aux", "row", "out", "OUT", "xout", "XOUT", "rec", "REC", "tab", "table", "tc",
    "settings", "cfg", "z", "Z", "lin", "ew", "sc", "t_new", "t_old", "mixed", "values",
}
"""Names the sources give to packed vectors (states, stage inputs, parameters, controller
vectors, signal rows, records, tables): their last axis is a declared layout."""
PACKED_TUPLES = {"mem", "_mem", "flags", "mm", "rr"}
"""Names of the loop's packed tuples (its memory, a named tuple read by field, also as an
attribute ``self._mem``; its flags, read through FLAG_* constants; the 14-DOF elimination's
matrix and right-hand side, unpacked): an integer index into one is refused too."""


def _modules() -> dict[str, Path]:
    mods = {}
    for f in SRC.rglob("*.py"):
        rel = f.relative_to(SRC.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        mods[".".join(parts)] = f
    return mods


MODULES = _modules()


def _is_package(name: str) -> bool:
    return MODULES[name].name == "__init__.py"


def _resolve(module: str, node: ast.ImportFrom | ast.Import) -> list[str]:
    """Modules of the package that an import statement in ``module`` loads."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.split(".")[0] == "fullcar"]
    if node.level:
        base = module.split(".") if _is_package(module) else module.split(".")[:-1]
        base = base[: len(base) - (node.level - 1)]
        target = ".".join(base + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    if target.split(".")[0] != "fullcar":
        return []
    out = []
    for a in node.names:
        sub = f"{target}.{a.name}"
        out.append(sub if sub in MODULES else target)
    return out


def _graph() -> dict[str, set[str]]:
    """module -> modules it imports (anywhere in the file), with the packages an import runs
    implicitly (the parents of the target that are not the importer's own parents)."""
    g = {}
    for name, path in MODULES.items():
        deps = set()
        own = {".".join(name.split(".")[:i]) for i in range(1, name.count(".") + 2)}
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                for t in _resolve(name, node):
                    parts = t.split(".")
                    for i in range(1, len(parts) + 1):
                        anc = ".".join(parts[:i])
                        if anc in MODULES and (anc == t or anc not in own):
                            deps.add(anc)
        deps.discard(name)
        g[name] = deps
    return g


def _layer(module: str) -> int:
    parts = module.split(".")
    key = parts[1] if len(parts) > 1 else "fullcar"
    for i, group in enumerate(LAYERS):
        if key in group:
            return i
    raise AssertionError(f"module {module} is in no layer; add its package to LAYERS and the docs")


def _upward(graph) -> list[str]:
    return [f"{m} (layer {_layer(m)}) imports {d} (layer {_layer(d)})"
            for m, deps in sorted(graph.items()) for d in sorted(deps) if _layer(d) > _layer(m)]


def _cycles(graph) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out = []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_imports_go_down_the_layers_and_close_no_cycle():
    g = _graph()
    assert _upward(g) == []
    assert _cycles(g) == []


def test_the_checks_catch_an_upward_import_and_a_cycle():
    """The two checks above fail on what they exist to catch: a model importing the simulation
    loop (upward), and two modules importing each other."""
    g = {k: set(v) for k, v in _graph().items()}
    g["fullcar.models.full14"].add("fullcar.sim.loop")
    assert _upward(g) == ["fullcar.models.full14 (layer 3) imports fullcar.sim.loop (layer 6)"]
    g["fullcar.sim.loop"].add("fullcar.models.full14")
    assert ["fullcar.models.full14", "fullcar.sim.loop"] in [c[:2] for c in _cycles(g)] or any(
        {"fullcar.models.full14", "fullcar.sim.loop"} <= set(c) for c in _cycles(g))


def test_no_dynamic_imports():
    for name, path in MODULES.items():
        text = path.read_text()
        assert "__import__(" not in text and "import_module(" not in text, name


def test_docs_list_the_same_layers():
    """docs/architecture.md lists the layers in this order (one numbered line each)."""
    lines = [ln for ln in DOCS.read_text().splitlines() if re.match(r"^\d+\. ", ln)]
    listed = [tuple(re.findall(r"`([\w.]+)/?`", ln.split(":")[0])) for ln in lines]
    want = [tuple("fullcar" if n == "fullcar" else n for n in group) for group in LAYERS]
    assert listed[: len(want)] == want


@pytest.mark.parametrize("name", sorted(MODULES))
def test_module_size_and_parameter_counts(name):
    path = MODULES[name]
    text = path.read_text()
    assert text.count("\n") <= 450, f"{name}: {text.count(chr(10))} lines"
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            a = node.args
            n = len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs) + bool(a.vararg) \
                + bool(a.kwarg)
            if a.args and a.args[0].arg in ("self", "cls"):
                n -= 1
            assert n <= 12, f"{name}.{node.name} takes {n} parameters"


def _bare_indices(tree) -> list[str]:
    bad = []
    for node in ast.walk(tree):
        target = node.value if isinstance(node, ast.Subscript) else None
        name = target.id if isinstance(target, ast.Name) else None
        if isinstance(target, ast.Attribute) and target.attr in PACKED_TUPLES:
            name = target.attr
        if name in LAYOUT_ARRAYS or name in PACKED_TUPLES:
            idx = node.slice.elts[-1] if isinstance(node.slice, ast.Tuple) else node.slice
            for sub in ast.walk(idx):
                if isinstance(sub, ast.Constant) and isinstance(sub.value, int) \
                        and not isinstance(sub.value, bool):
                    bad.append(f"line {node.lineno}: {ast.unparse(node)}")
                    break
    return bad


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_bare_index_into_a_packed_vector(name):
    """``x[13]``, ``cout[O_TORQUE + 2]`` or ``tab[:, 4:6]`` on a packed vector is refused: the
    index is a layout constant (plus a loop variable)."""
    assert _bare_indices(ast.parse(MODULES[name].read_text())) == []


def test_the_bare_index_check_catches_one():
    tree = ast.parse("def f(x, cout, t_new):\n    a = x[13]\n    cout[O_TORQUE + 2] = 0\n"
                     "    b = t_new[:, 4:6]\n    c = x[XT + i]\n    d = self._mem[2]\n"
                     "    flags[1] = 1\n    e = flags[FLAG_STOPPED]\n")
    assert len(_bare_indices(tree)) == 5


def test_the_project_points_nowhere_outside_itself():
    """Issue 29: no tracked file refers to the sibling reference folder (a clone elsewhere does
    not have it): what the project relies on is written in its own docs."""
    import subprocess

    root = SRC.parents[1]
    needle = ".." + "/shared"  # spelt apart so that this file does not match itself
    files = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True,
                           check=True).stdout.split()
    hits = []
    for name in files:
        path = root / name
        try:
            text = path.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        hits += [f"{name}:{i}" for i, line in enumerate(text.splitlines(), 1) if needle in line]
    assert files and hits == [], hits


PRIVATE_MODULES = {"_cache", "_jit", "_version"}
"""The package's own private modules (imported as modules: ``from .. import _cache``)."""


def test_no_module_imports_another_modules_private_name():
    """Issue 30: what one module keeps private (a leading underscore) no other module imports;
    a name two modules share is public where it is defined."""
    bad = []
    for path in SRC.rglob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.level > 0 or (
                    node.module or "").startswith("fullcar")):
                for alias in node.names:
                    n = alias.name
                    if n.startswith("_") and not n.startswith("__") and n not in PRIVATE_MODULES:
                        bad.append(f"{path.relative_to(SRC)}:{node.lineno} imports {n}")
    assert bad == [], bad


SETUP = ("pack_vehicle", "initial_states", "run_settings", "resolve_control",
         "bind_controllers")
"""What builds a run: called only by the run plan (sim/plan.py), whichever entry point runs."""


def _calls(tree: ast.AST) -> set[str]:
    return {n.func.id if isinstance(n.func, ast.Name) else n.func.attr
            for n in ast.walk(tree) if isinstance(n, ast.Call)
            and isinstance(n.func, (ast.Name, ast.Attribute))}


def test_one_run_plan_for_every_entry_point():
    """simulate is at most 60 lines (its docstring included): it builds a plan and runs it;
    the run's setup (packing the vehicles, the initial states, the run settings, the
    controllers) is called from sim/plan.py only, so simulate, its SciPy methods and the
    Stepper cannot set up a run in different ways; both entry points build their plan there."""
    runner = ast.parse(MODULES["fullcar.sim.runner"].read_text())
    sim = next(n for n in runner.body if isinstance(n, ast.FunctionDef)
               and n.name == "simulate")
    assert sim.end_lineno - sim.lineno + 1 <= 60
    for name, path in MODULES.items():
        tree = ast.parse(path.read_text())
        defined = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
        stray = (_calls(tree) & set(SETUP)) - defined
        assert name == "fullcar.sim.plan" or not stray, (name, sorted(stray))
    for entry in ("fullcar.sim.runner", "fullcar.sim.stepper"):
        assert {"request", "plan"} <= _calls(ast.parse(MODULES[entry].read_text())), entry


def _equation_table() -> list[tuple[str, list[tuple[str, str | None]]]]:
    """docs/architecture.md's "Where each equation lives": (equation, [(module path, name or
    None)]) per row, reading each cell's backquoted items in order: ``path.py: name`` sets the
    module, a bare ``name`` is another one of it, ``path.py`` names a module alone."""
    text = DOCS.read_text().split("## Where each equation lives", 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 3 or cells[0] in ("equation (thesis)", "---"):
            continue
        module, items = None, []
        for token in re.findall(r"`([^`]+)`", cells[2]):
            if ".py" in token:
                module, _, name = token.partition(":")
                module, name = module.strip(), name.strip() or None
            else:
                name = token.strip()
            items.append((module, name))
        rows.append((cells[0], items))
    return rows


def test_the_equation_table_names_what_exists():
    """Every module and function (class attribute, or a ``prefix_*`` family) the equation
    table of docs/architecture.md names exists: the table cannot point at removed code."""
    import fnmatch
    import importlib

    rows = _equation_table()
    assert len(rows) > 25
    for equation, items in rows:
        assert items, equation
        for module, name in items:
            assert module is not None and (SRC / module).is_file(), (equation, module)
            if name is None:
                continue
            mod = importlib.import_module("fullcar." + module[:-3].replace("/", "."))
            obj, *attrs = name.split(".")
            target = getattr(mod, obj, None)
            assert target is not None, (equation, module, name)
            for a in attrs:
                found = fnmatch.filter(dir(target), a)
                assert found, (equation, module, name)
