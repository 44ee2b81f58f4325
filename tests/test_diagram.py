"""``crowdsteer diagram``: the drawn Diagram names every system of the built scene."""

from __future__ import annotations

import pytest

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


def _bezier(points, steps=12):
    """Sample points of a path of cubic segments (start, then c1, c2, end per segment)."""
    import numpy as np

    out = []
    p0 = np.array(points[0])
    for k in range(1, len(points), 3):
        c1, c2, p1 = (np.array(p) for p in points[k : k + 3])
        for t in np.linspace(0.0, 1.0, steps):
            out.append((1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * c1 + 3 * (1 - t) * t**2 * c2
                       + t**3 * p1)  # fmt: skip
        p0 = p1
    return out


@pytest.mark.parametrize("scene", ["dense-ped", "circle"])
def test_the_layout_joins_ports_and_nothing_overlaps(scene):
    from crowdsteer.evaluation.episode import make_controllers
    from crowdsteer.world.builder import build_world
    from crowdsteer.world.diagram_layout import overlaps, robot_of
    from crowdsteer.world.diagram_plot import diagram_layout
    from crowdsteer.world.scenario import load_scenario

    sc = load_scenario(scene)
    world = build_world(sc, controllers=make_controllers("crowdsteer-cpu", sc))
    lay = diagram_layout(world.diagram)
    boxes = lay.boxes
    assert len(boxes) == len(list(world.diagram.GetSystems()))
    assert len(lay.edges) == len(world.diagram.connection_map())
    for e in lay.edges:  # each edge starts on its output port and ends on its input port
        src, dst = boxes[e.src], boxes[e.dst]
        assert e.points[0] == src.outputs[e.out_port] and e.points[-1] == dst.inputs[e.in_port]
        assert src.outputs[e.out_port][0] == src.x + src.w and dst.inputs[e.in_port][0] == dst.x
        for b, (_, y) in ((src, e.points[0]), (dst, e.points[-1])):
            assert b.y < y < b.y + b.h
        for x, y in _bezier(e.points)[1:-1]:  # and crosses no box on its way
            for b in boxes.values():
                inside = b.x + 1 < x < b.x + b.w - 1 and b.y + 1 < y < b.y + b.h - 1
                assert not inside, f"{e.src}.{e.out_port} -> {e.dst}.{e.in_port} crosses {b.name}"
    rects = [(b.x, b.y, b.x + b.w, b.y + b.h) for b in boxes.values()]
    assert not any(overlaps(a, b) for i, a in enumerate(rects) for b in rects[i + 1 :])
    labels = [lb.bbox for lb in lay.labels]
    clash = [(lay.labels[i].text, lay.labels[j].text) for i in range(len(labels))
             for j in range(i + 1, len(labels)) if overlaps(labels[i], labels[j])]  # fmt: skip
    assert not clash, clash
    for lb in lay.labels:  # every label inside the box it names or belongs to
        assert any(r[0] <= lb.bbox[0] and lb.bbox[2] <= r[2] and r[1] <= lb.bbox[1]
                   and lb.bbox[3] <= r[3] for r in rects), lb.text  # fmt: skip
    columns: dict[float, list] = {}
    for b in sorted(boxes.values(), key=lambda b: b.y):
        columns.setdefault(b.x, []).append(robot_of(b.name))
    for robots in columns.values():  # one robot's systems stand together in each column
        assert robots == sorted(robots), robots
    if scene == "circle":
        assert {robot_of(n) for n in boxes} >= {0, 1, 2, 3}
