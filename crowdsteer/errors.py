"""The one error type for bad input: what a user gave (a file, a flag, a name) cannot be used.

The CLI prints such an error as one line and exits with 2; every other exception is a bug and
ends with a traceback and exit 1. Subclasses (``ScenarioError``, ``ConfigError``,
``CheckpointError``, ``TrajectoryError``, ``UnsupportedGeometryError``) say which input.
"""

from __future__ import annotations


class InputError(ValueError):
    """Input that cannot be used; the message names the file or flag and the reason."""


def read_yaml(path, error: type[InputError]):
    """The parsed YAML file ``path``; a file that cannot be read or parsed raises
    ``error(str(path), "", reason)`` with a one-line reason (the parser's line and column)."""
    import yaml

    try:
        return yaml.safe_load(open(path, encoding="utf-8").read())
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise error(str(path), "", f"not valid YAML: {exc.problem or exc.context}{where}") from None
    except yaml.YAMLError as exc:
        raise error(str(path), "", f"not valid YAML: {str(exc).splitlines()[0]}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise error(str(path), "", f"cannot read: {exc}") from None
