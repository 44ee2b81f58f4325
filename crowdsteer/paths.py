"""Where the installed package keeps its data (works for editable and regular installs)."""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def scenarios_dir() -> Path:
    return PACKAGE_DIR / "scenarios"


def data_dir() -> Path:
    return PACKAGE_DIR / "data"


def sdf_dir() -> Path:
    import crowdsteer.sdf

    return Path(crowdsteer.sdf.__file__).resolve().parent


def models_dir() -> Path:
    import crowdsteer.models

    return Path(crowdsteer.models.__file__).resolve().parent
