"""Argument types and the parser class of the ``crowdsteer`` command: a bad value stops with one
line (``crowdsteer CMD: error: argument --seed: must be an integer >= 0, got '-1'``) and exit 2,
and ``--help`` shows every default."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn


class Parser(argparse.ArgumentParser):
    """``argparse`` with one-line errors (no usage block) and defaults in ``--help``."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", argparse.ArgumentDefaultsHelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(2)


def int_at_least(lo: int) -> Callable[[str], int]:
    """An argparse type: an integer >= ``lo``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer >= {lo}, got {text!r}") from None
        if value < lo:
            raise argparse.ArgumentTypeError(f"must be an integer >= {lo}, got {text!r}")
        return value

    parse.__name__ = f"integer >= {lo}"
    return parse


def float_above(lo: float) -> Callable[[str], float]:
    """An argparse type: a finite number > ``lo``."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number > {lo}, got {text!r}") from None
        if not (value > lo and value < float("inf")):
            raise argparse.ArgumentTypeError(f"must be a finite number > {lo}, got {text!r}")
        return value

    parse.__name__ = f"number > {lo}"
    return parse


def path_with_suffix(*suffixes: str) -> Callable[[str], Path]:
    """An argparse type: a path whose name ends in one of ``suffixes`` (``.svg``, ...)."""

    def parse(text: str) -> Path:
        path = Path(text)
        if path.suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(
                f"must end in {', '.join(suffixes)}, got {path.name!r}"
            )
        return path

    parse.__name__ = "path"
    return parse


SEED = int_at_least(0)
COUNT = int_at_least(1)
