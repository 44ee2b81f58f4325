"""Training configs that build on another: a top-level ``base:`` names the config a file changes.

    # experiments/configs/my-branch.yaml
    base: crowdsteer-cpu-100m-std-floor.yaml   # a file beside this one, or a shipped config name
    ppo: {lr: 0.00005}                         # only what the branch changes

The file's mapping is laid over its base's: a mapping merges key by key (so ``ppo: {lr: ...}``
keeps the base's other PPO fields), anything else (a number, a string, a list such as
``stages``) replaces the base's value whole. A base may have a base of its own; a cycle is an
error. ``base`` paths ending in ``.yaml`` / ``.yml`` are relative to the directory of the file
that names them; other names are shipped configs (``crowdsteer/configs/``). Every key of the
merged mapping remembers the file that set it, so that an error in an inherited field names the
file where that field is written (``origin_of``).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from crowdsteer.errors import InputError, read_yaml

_INDEX = re.compile(r"\[\d+\]")


def resolve_base(
    name: Any, owner: Path, resolve: Callable[[str], Path], error: type[InputError]
) -> Path:
    """The file that ``base: name`` in the config ``owner`` refers to (see the module doc):
    a ``.yaml`` path is taken from ``owner``'s folder, then ``resolve`` (the loader's own lookup
    of a file or shipped config name) finds it; its refusal is reported as ``owner``'s ``base``."""
    if not isinstance(name, str) or not name:
        raise error(str(owner), "base", "expected a config file name or a shipped config name")
    p = Path(name)
    if p.suffix in (".yaml", ".yml") and not p.is_absolute():
        p = owner.parent / p
    try:
        return resolve(str(p))
    except InputError as exc:
        raise error(str(owner), "base", f"{name}: {getattr(exc, 'reason', exc)}") from None


def merge_over(
    base: dict, top: dict, top_src: str, origins: dict[str, str], prefix: str = ""
) -> dict:
    """``top`` laid over ``base`` (new dict; inputs untouched): mappings merge key by key, other
    values replace. Every key ``top`` sets is recorded in ``origins`` (dotted path -> file)."""
    out = dict(base)
    for k, v in top.items():
        path = f"{prefix}{k}"
        origins[path] = top_src
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = merge_over(out[k], v, top_src, origins, f"{path}.")
        else:
            for stale in [p for p in origins if p.startswith(f"{path}.")]:
                del origins[stale]  # a replaced mapping's keys are gone with it
            origins.update(dict.fromkeys(_paths(v, f"{path}.") if isinstance(v, dict) else [],
                                         top_src))  # fmt: skip
            out[k] = v
    return out


def read_with_bases(
    path: Path,
    resolve: Callable[[str], Path],
    error: type[InputError],
    chain: tuple[Path, ...] = (),
) -> tuple[dict, dict[str, str]]:
    """(the mapping of the config ``path`` over its chain of bases, the file of every key)."""
    src = str(path)
    key = path.resolve()
    if key in chain:
        names = " -> ".join(str(p) for p in (*chain, key))
        raise error(src, "base", f"the bases form a cycle: {names}")
    raw = read_yaml(path, error)
    if not isinstance(raw, dict):
        raise error(src, "", "the file must hold a mapping of fields")
    raw = dict(raw)
    if "base" not in raw:
        return raw, dict.fromkeys(_paths(raw), src)
    base_path = resolve_base(raw.pop("base"), path, resolve, error)
    merged, origins = read_with_bases(base_path, resolve, error, (*chain, key))
    return merge_over(merged, raw, src, origins), origins


def _paths(d: dict, prefix: str = "") -> list[str]:
    out = []
    for k, v in d.items():
        out.append(f"{prefix}{k}")
        if isinstance(v, dict):
            out += _paths(v, f"{prefix}{k}.")
    return out


def origin_of(origins: dict[str, str], default: str) -> Callable[[str], str]:
    """A function from a field's dotted name (``stages[2].generated.seed``) to the file that
    set it: the longest recorded prefix's file (list indices ignored), else ``default``."""

    def find(f: str) -> str:
        parts = _INDEX.sub("", f).split(".")
        for n in range(len(parts), 0, -1):
            src = origins.get(".".join(parts[:n]))
            if src is not None:
                return src
        return default

    return find
