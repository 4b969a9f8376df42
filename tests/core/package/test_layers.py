"""The layers of the package: each imports only those below it, and nothing imports in a circle.

Imports are read from the source (every ``import`` statement, also those inside
functions), so the test needs neither Blender nor the modules' own imports to run.
A new package or top-level module must be given its layer here: that is the moment to
decide where it belongs.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

import pathglide

ROOT = Path(pathglide.__file__).resolve().parent

#: Layers of the core, lowest first; a unit may import units of lower layers only.
CORE_LAYERS: list[set[str]] = [
    {"core.errors", "core.version", "core.files"},
    {"core.messages", "core.checks", "core.registry", "core.tables", "core.tridiagonal", "core.datapaths"},
    {"core.rotations", "core.timing"},
    {"core.paths"},
    {"core.keys"},
    {"core.arclength"},
    {"core.tracks"},
    {"core.smoothing"},
    {"core.surfaces"},
    {"core.avoidance"},
    {"core.orientation"},
    {"core.motion"},
    {"core.requests"},
    {"core"},
]
#: Layers of the Blender side, lowest first (any of them may import the core).
ADDON_LAYERS: list[set[str]] = [
    {"addon.compat"},
    {"addon.scene"},
    {"addon.settings"},
    {"addon.bake"},
    {"addon.ui"},
    {"addon.registration"},
    {"addon.cli", "addon.api"},
    {"addon"},
    {""},  # the package itself: register() and the public API
]


def module_name(path: Path) -> str:
    """``core/paths/bezier.py`` -> ``"core.paths.bezier"``; the package root is ``""``."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def package_files() -> dict[str, Path]:
    files = {"": ROOT / "__init__.py"}
    for top in ("core", "addon"):
        files.update({module_name(p): p for p in (ROOT / top).rglob("*.py")})
    return files


def imports_of(name: str, path: Path, modules: set[str]) -> Iterator[tuple[str, int]]:
    """The package modules ``name`` imports (relative and absolute), with the line."""
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    package = [p for p in package if p]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)] + ([node.module] if node.module else [])
                target = ".".join(base)
            elif node.module and (node.module == "pathglide" or node.module.startswith("pathglide.")):
                target = node.module.removeprefix("pathglide").lstrip(".")
            else:
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}" if target else alias.name
                yield (sub if sub in modules else target), node.lineno
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("pathglide."):
                    yield alias.name.removeprefix("pathglide."), node.lineno


def edges() -> list[tuple[str, str, int]]:
    files = package_files()
    modules = set(files)
    out = []
    for name, path in files.items():
        for target, line in imports_of(name, path, modules):
            while target not in modules:
                target = target.rpartition(".")[0]
            if target != name:
                out.append((name, target, line))
    return out


def unit(module: str, layers: list[set[str]]) -> str | None:
    """The layer unit a module belongs to: the longest unit that is it or contains it."""
    names = [u for layer in layers for u in layer if module == u or (u and module.startswith(u + "."))]
    return max(names, key=len) if names else None


def rank(module: str) -> tuple[str, int] | None:
    for side, layers in (("core", CORE_LAYERS), ("addon", ADDON_LAYERS)):
        u = unit(module, layers)
        if u is not None:
            return side, next(i for i, layer in enumerate(layers) if u in layer)
    return None


def test_every_module_has_a_layer():
    unplaced = sorted(m for m in package_files() if m and rank(m) is None)
    assert not unplaced, f"give these a layer in tests/core/package/test_layers.py: {unplaced}"


def test_the_core_never_imports_the_blender_side():
    wrong = [(a, b, line) for a, b, line in edges() if a.startswith("core") and not b.startswith("core")]
    assert not wrong, wrong


@pytest.mark.parametrize("side, layers", [("core", CORE_LAYERS), ("addon", ADDON_LAYERS)])
def test_each_layer_imports_only_the_layers_below_it(side, layers):
    wrong = []
    for a, b, line in edges():
        ra, rb = rank(a), rank(b)
        if ra is None or rb is None or ra[0] != side or rb[0] != side:
            continue
        ua, ub = unit(a, layers), unit(b, layers)
        if ua != ub and rb[1] >= ra[1]:
            wrong.append(f"{a} (layer {ra[1]}) imports {b} (layer {rb[1]}) at line {line}")
    assert not wrong, "\n".join(wrong)


def test_no_import_cycles_not_even_inside_functions():
    graph: dict[str, set[str]] = {}
    for a, b, _ in edges():
        graph.setdefault(a, set()).add(b)
    # Tarjan's strongly connected components, iteratively.
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    cycles: list[list[str]] = []
    counter = 0
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.get(start, ()))))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    cycles.append(sorted(component))
    assert not cycles, cycles


def test_the_checker_sees_relative_imports_inside_functions(tmp_path):
    # The test above can only fail if edges() finds imports in function bodies.
    found = {(a, b) for a, b, _ in edges()}
    assert ("", "addon") in found  # imported inside register()
    assert ("core.requests.options", "core.requests.schema") in found
