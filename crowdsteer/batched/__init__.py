"""The batched training world: the Drake world's robots, sensors and crowd for many episodes at
once, as arrays (``put_model`` once, then ``reset`` / ``step`` / ``sense``). It trains; the Drake
Diagram judges (validation, Table 1 and every shipped figure run in the Diagram)."""

from crowdsteer.batched.model import Model, UnsupportedSceneError, put_model
from crowdsteer.batched.world import State, init_state, reset, sense, step

__all__ = ["Model", "State", "UnsupportedSceneError", "init_state", "put_model", "reset",
           "sense", "step"]  # fmt: skip
