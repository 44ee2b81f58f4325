"""The package layout: every module imports, and no two modules import each other, directly or
through others (module-level imports and the lazy ones inside functions alike)."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SOURCES = {"crowdsteer": ROOT / "crowdsteer", "crowdsteer.systems": ROOT / "systems"}


def _modules() -> dict[str, Path]:
    out = {}
    for pkg, folder in SOURCES.items():
        for f in sorted(folder.rglob("*.py")):
            parts = f.relative_to(folder).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join((pkg, *parts))] = f
    return out


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The project modules ``name`` imports (``from pkg import mod`` counts as ``pkg.mod``)."""
    pkg = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                base = ".".join([*up, base] if base else up)
            found |= {base} | {f"{base}.{a.name}" for a in node.names}
    return {m for m in found if m in known and m != name and not name.startswith(m + ".")}


def test_no_import_cycles():
    mods = _modules()
    graph = {m: _imports(m, p, set(mods)) for m, p in mods.items()}
    graph = {m: {d for d in deps if d != "crowdsteer"} for m, deps in graph.items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    cycles: list[list[str]] = []

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                cycles.append([*path[path.index(d) :], d] if d in path else [m, d])
            elif d not in state:
                visit(d, [*path, d])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert not cycles, cycles[:5]


@pytest.mark.parametrize("name", sorted(_modules()))
def test_every_module_imports(name):
    importlib.import_module(name)


# Layers, lowest first: a module imports only from its own layer or lower ones. The Diagram's
# assembly (world/builder.py and what draws it) sits above the systems it wires; learn and
# evaluation are one layer (validation evaluates, evaluation loads checkpoints); deploy and
# bench sit on top, the CLI above all.
LAYERS = {
    "errors": 0, "paths": 0, "procs": 0, "heap": 0, "cli_args": 0,
    "world": 1,
    "systems": 2,
    "world.builder": 3, "world.diagram_plot": 3, "batched": 3,
    "learn": 4, "evaluation": 4,
    "deploy": 5, "bench": 5,
    "cli": 6, "__main__": 6,
}  # fmt: skip
# The batched world reads a scene through the Diagram once (put_model): only model.py may.
BATCHED_BUILD = {"crowdsteer.batched.model"}


def _layer(module: str) -> tuple[str, int]:
    parts = module.split(".")
    if parts[:2] == ["crowdsteer", "systems"]:
        return "systems", LAYERS["systems"]
    for key in (".".join(parts[1:3]), parts[1] if len(parts) > 1 else ""):
        if key in LAYERS:
            return key, LAYERS[key]
    raise AssertionError(f"{module}: no layer (add its folder to LAYERS)")


def test_imports_run_from_higher_layers_to_lower_ones():
    mods = _modules()
    wrong = []
    for m, path in mods.items():
        if m == "crowdsteer":
            continue
        name, rank = _layer(m)
        for d in _imports(m, path, set(mods)) - {"crowdsteer"}:
            dname, drank = _layer(d)
            if drank > rank:
                wrong.append(f"{m} ({name}) -> {d} ({dname})")
            if name == "batched" and dname in ("systems", "world.builder", "learn", "evaluation"):
                if m not in BATCHED_BUILD or dname in ("learn", "evaluation"):
                    wrong.append(f"{m} -> {d}: the batched world outside its build step")
    assert not wrong, wrong


def test_no_private_name_is_imported_from_another_module():
    mods = _modules()
    found = []
    for m, path in mods.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("crowdsteer"):
                found += [f"{m}: {node.module}.{a.name}" for a in node.names
                          if a.name.startswith("_") and a.name != "__version__"]  # fmt: skip
    assert not found, found
