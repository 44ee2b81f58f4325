"""The one error type for bad input: what a user gave (a file, a flag, a name) cannot be used.

The CLI prints such an error as one line and exits with 2; every other exception is a bug and
ends with a traceback and exit 1. Subclasses (``ScenarioError``, ``ConfigError``,
``CheckpointError``, ``TrajectoryError``, ``UnsupportedGeometryError``) say which input.
"""

from __future__ import annotations


class InputError(ValueError):
    """Input that cannot be used; the message names the file or flag and the reason."""
