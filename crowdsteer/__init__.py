"""CrowdSteer: lidar + depth-camera fusion for robot navigation in crowds, built on Drake."""

from pathlib import Path as _Path

__version__ = "0.1.0"

# Installed, systems/, sdf/ and models/ ship as crowdsteer.systems, .sdf and .models (see
# pyproject.toml). Imported straight from a source checkout, find them beside this package.
_checkout = _Path(__file__).resolve().parent.parent
if (_checkout / "pyproject.toml").is_file() and (_checkout / "systems" / "__init__.py").is_file():
    if not any((_Path(p) / "systems").is_dir() for p in __path__ if _Path(p) != _checkout):
        __path__.append(str(_checkout))


def _register_env() -> None:
    # Registering is a string entry point: it imports neither Drake nor the environment module.
    try:
        import gymnasium
    except ImportError:  # the "learn" extra is not installed
        return
    if "CrowdSteer-v0" not in gymnasium.registry:
        gymnasium.register("CrowdSteer-v0", entry_point="crowdsteer.learn.env:CrowdSteerEnv")
    if "CrowdSteerVec-v0" not in gymnasium.registry:
        gymnasium.register(
            "CrowdSteerVec-v0", vector_entry_point="crowdsteer.batched.env:CrowdSteerVecEnv"
        )


_register_env()
