"""``crowdsteer diagram``: the drawn Diagram names every system of the built scene."""

from __future__ import annotations

from crowdsteer.cli import main


def test_diagram_svg_names_every_system_and_dot_is_drakes(tmp_path, capsys):
    from crowdsteer.evaluation.episode import make_controllers
    from crowdsteer.world.builder import build_world
    from crowdsteer.world.diagram_plot import diagram_graph
    from crowdsteer.world.scenario import load_scenario

    svg = tmp_path / "d.svg"
    assert main(["diagram", "dense-ped", "--out", str(svg)]) == 0
    text = svg.read_text()
    sc = load_scenario("dense-ped")
    world = build_world(sc, controllers=make_controllers("crowdsteer-cpu", sc))
    nodes, edges = diagram_graph(world.diagram)
    assert len(nodes) == len(list(world.diagram.GetSystems())) >= 10
    for name in nodes:
        assert f">{name}<" in text, name
    for must in ("robot0_lidar", "robot0_rgbd", "crowd", "robot0_controller"):
        assert must in nodes  # the lidar, the depth camera, the pedestrians, the policy
    assert ("robot0_controller", "robot0_gate", "command -> command") in edges
    for cls in ("Lidar2D", "RgbdSensor", "Pedestrians", "PolicyController"):
        assert f">{cls}<" in text, cls  # each box says what kind of system it is
    dot = tmp_path / "d.dot"
    assert main(["diagram", "dense-ped", "--out", str(dot)]) == 0
    assert dot.read_text().startswith("digraph") and "robot0_lidar" in dot.read_text()
