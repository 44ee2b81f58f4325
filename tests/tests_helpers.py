"""Shapes shared by the sensor tests."""

from pydrake.geometry import Box, Cylinder

WALL = (Box(0.2, 4.0, 2.0), (3.0, 0.0, 1.0))  # face at x = 2.9
POST = (Cylinder(0.5, 2.0), (0.0, 2.0, 1.0))  # circle r 0.5 at (0, 2)


def straight_and_resumed(make_cfg, tmp_path, stop_after: int):
    """Train ``make_cfg()`` straight through and, in a second folder, stopped after
    ``stop_after`` iterations and resumed by a new Trainer; asserts the two end with identical
    weights and returns the straight one."""
    import torch

    from crowdsteer.learn.train import Trainer

    straight = Trainer(make_cfg(), tmp_path / "a", quiet=True)
    straight.run()
    Trainer(make_cfg(), tmp_path / "b", quiet=True).run(stop_after=stop_after)
    resumed = Trainer(make_cfg(), tmp_path / "b", resume=True, quiet=True)
    resumed.run()
    for k, v in straight.model.state_dict().items():
        assert torch.equal(v, resumed.model.state_dict()[k]), k
    assert resumed.counters == straight.counters
    if straight.state.average is not None:  # validation.average's weights resume exactly too
        for k, v in straight.state.average.items():
            assert torch.equal(v, resumed.state.average[k]), k
    assert resumed.config_changes == []  # the same config: nothing recorded as changed
    return straight
