"""Every import in src/ploughsim follows the layer order of :mod:`ploughsim.layers`, and no
two modules import each other, directly or round a longer loop."""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

from ploughsim.layers import ENGINE_LIBRARIES, KNOWN_EXCEPTIONS, LAYERS

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "ploughsim"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(path): path for path in PACKAGE.rglob("*.py")}


@cache
def syntax_tree(name: str) -> ast.Module:
    return ast.parse(MODULES[name].read_text())


def imports_of(name: str, inside: bool = True) -> set[str]:
    """Modules ``name`` imports, at module level or inside functions: only those of the
    package when ``inside``, else every top-level name (``exudyn``, ``numpy``...)."""
    path = MODULES[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(syntax_tree(name)):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            for alias in node.names:
                # "from package import module" imports the module, else the package
                found.add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in MODULES else base)
    if not inside:
        return {module.partition(".")[0] for module in found}
    return {module for module in found if module in MODULES and module != name}


def position(name: str) -> tuple[int, int]:
    """(layer, group) of a module: the most specific entry of :data:`LAYERS` that holds it."""
    best, length = None, -1
    for layer, groups in enumerate(LAYERS):
        for group, entries in enumerate(groups):
            for entry in entries:
                if (name == entry or name.startswith(entry + ".")) and len(entry) > length:
                    best, length = (layer, group), len(entry)
    assert best is not None, f"{name} is in no layer of ploughsim.layers.LAYERS"
    return best


GRAPH = {name: imports_of(name) for name in MODULES}


def test_every_module_has_a_layer():
    for name in MODULES:
        position(name)


def test_no_import_goes_up_or_across_the_layers():
    offending = []
    for name, imported in sorted(GRAPH.items()):
        layer, group = position(name)
        for target in sorted(imported):
            target_layer, target_group = position(target)
            allowed = target_layer < layer or (target_layer, target_group) == (layer, group)
            if not allowed and (name, target) not in KNOWN_EXCEPTIONS:
                offending.append(f"{name} -> {target}")
    assert not offending, "imports against ploughsim.layers.LAYERS:\n" + "\n".join(offending)


def test_no_import_cycles():
    # Tarjan's strongly connected components: a component of more than one module is a cycle
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def visit(name: str) -> None:
        index[name] = low[name] = len(index)
        stack.append(name)
        for target in GRAPH[name]:
            if (name, target) in KNOWN_EXCEPTIONS:
                continue
            if target not in index:
                visit(target)
                low[name] = min(low[name], low[target])
            elif target in stack:
                low[name] = min(low[name], index[target])
        if low[name] == index[name]:
            component = []
            while True:
                member = stack.pop()
                component.append(member)
                if member == name:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for name in sorted(GRAPH):
        if name not in index:
            visit(name)
    lines = [
        ", ".join(cycle)
        + ": "
        + "; ".join(f"{a} -> {b}" for a in cycle for b in sorted(GRAPH[a]) if b in cycle)
        for cycle in cycles
    ]
    assert not cycles, "import cycles:\n" + "\n".join(lines)


def test_known_exceptions_still_exist():
    """A removed exception is taken off the list, so the list says what is left."""
    stale = [f"{a} -> {b}" for a, b in KNOWN_EXCEPTIONS if b not in GRAPH.get(a, set())]
    assert not stale, "no longer imported, remove from KNOWN_EXCEPTIONS:\n" + "\n".join(stale)


def test_only_the_engine_layer_imports_an_engine():
    offending = [
        f"{name} -> {library}"
        for name in sorted(MODULES)
        if not name.startswith("ploughsim.engine")
        for library in sorted(imports_of(name, inside=False) & set(ENGINE_LIBRARIES))
    ]
    assert not offending, "engine imports outside ploughsim.engine:\n" + "\n".join(offending)
