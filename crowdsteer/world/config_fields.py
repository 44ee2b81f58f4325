"""Typed configuration sections: each field's type from its annotation and its bounds, choices
or check declared beside it (``spec``), read by one loader for every section of the scenario and
training files (``load_section``) and rebuilt from stored plain data by ``from_plain``.

    lr: float = spec(3e-4, lo=0.0, hi=1.0, lo_open=True)
    objective: str = spec("kl", choices=("kl", "clip"))

A field without a ``spec`` takes the section's default bounds (``load_section``'s
``int_bounds`` / ``float_bounds``). Errors are the loader's: ``file: section.field: reason``.
"""

from __future__ import annotations

import types
import typing
from collections.abc import Callable
from dataclasses import MISSING, field, fields, is_dataclass
from typing import Any


def spec(
    default: Any,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    choices: tuple[str, ...] | None = None,
    unit: str = "",
    check: Callable[[Any], str | None] | None = None,
) -> Any:
    """A dataclass field with its ``default`` (``dataclasses.MISSING``: none) and what a config
    may set it to: ``[lo, hi]`` (an end left out by ``lo_open`` / ``hi_open``) in ``unit``, one
    of ``choices``, or ``check(value)`` returning the reason it is refused (None: accepted)."""
    meta = {"lo": lo, "hi": hi, "lo_open": lo_open, "hi_open": hi_open, "choices": choices,
            "unit": unit, "check": check}  # fmt: skip
    return field(default=default, metadata=meta)


def _kind(tp: Any) -> tuple[Any, bool]:
    """(the base type, whether None is allowed) of an annotation such as ``float | None``."""
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return (args[0] if len(args) == 1 else tp), True
    return tp, False


def _interval(m: dict) -> str:
    left = "(" if m["lo_open"] or m["lo"] is None else "["
    right = ")" if m["hi_open"] or m["hi"] is None else "]"
    lo = "-inf" if m["lo"] is None else f"{m['lo']:g}"
    hi = "inf" if m["hi"] is None else f"{m['hi']:g}"
    unit = f" {m['unit']}" if m["unit"] else ""
    return f"{left}{lo}, {hi}{right}{unit}"


def _outside(x: float, m: dict) -> bool:
    lo, hi = m["lo"], m["hi"]
    return (lo is not None and (x < lo or (m["lo_open"] and x <= lo))) or (
        hi is not None and (x > hi or (m["hi_open"] and x >= hi))
    )


def load_section(
    ld,
    cls: type,
    raw: Any,
    f: str,
    int_bounds: tuple[int, int] = (1, 10_000_000),
    float_bounds: tuple[float | None, float | None] = (-1e6, 1e6),
    skip: frozenset[str] = frozenset(),
    required: frozenset[str] = frozenset(),
    extra: dict | None = None,
):
    """The dataclass ``cls`` of a config mapping ``raw`` (section name ``f``) checked field by
    field with ``ld`` (a ``FieldLoader``); unknown keys fail, ``required`` ones must be there.
    Fields in ``skip`` (lists, nested sections: the caller reads them) take their values from
    ``extra``."""
    hints = typing.get_type_hints(cls)
    declared = {x.name: x for x in fields(cls)}
    raw = ld.mapping(raw, f, set(declared), required)
    kw = {}
    for k, val in raw.items():
        if k in skip:
            continue
        name, m = f"{f}.{k}" if f else k, dict(declared[k].metadata)
        kind, optional = _kind(hints[k])
        if val is None and optional:
            kw[k] = None
            continue
        if kind is bool:
            x = ld.boolean(val, name)
        elif kind is int:
            lo = int_bounds[0] if m.get("lo") is None else int(m["lo"])
            hi = int_bounds[1] if m.get("hi") is None else int(m["hi"])
            x = ld.integer(val, name, lo, hi)
        elif kind is str:
            x = ld.string(val, name, m.get("choices"))
        elif kind is float:
            if m.get("lo") is not None or m.get("hi") is not None:
                x = ld.number(val, name)
                if _outside(x, m):
                    raise ld.err(name, f"must be in {_interval(m)}, got {x:g}")
            else:
                x = ld.number(val, name, *float_bounds)
        else:
            raise TypeError(f"{cls.__name__}.{k}: no loader for {hints[k]!r}")
        reason = m["check"](x) if m.get("check") else None
        if reason:
            raise ld.err(name, reason)
        kw[k] = x
    return cls(**kw, **(extra or {}))


def from_plain(cls: type, data: dict):
    """The dataclass ``cls`` (with nested dataclasses and tuples) rebuilt from the plain data
    ``dataclasses.asdict`` made of it, as a checkpoint stores it; keys it lacks take their
    defaults. No checks: the data was checked when it was loaded from its file."""
    hints = typing.get_type_hints(cls)
    kw = {}
    for x in fields(cls):
        if x.name not in data:
            if x.default is MISSING and x.default_factory is MISSING:
                raise KeyError(f"{cls.__name__}.{x.name}")
            continue
        kw[x.name] = _plain_value(hints[x.name], data[x.name])
    return cls(**kw)


def _plain_value(tp: Any, v: Any):
    kind, _ = _kind(tp)
    if v is None:
        return None
    if is_dataclass(kind):
        return from_plain(kind, v)
    if typing.get_origin(kind) is tuple:
        (item, *_rest) = typing.get_args(kind)
        return tuple(_plain_value(item, e) for e in v)
    return v
