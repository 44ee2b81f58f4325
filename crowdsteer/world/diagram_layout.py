"""A layered layout of a Drake Diagram's systems and port connections, as plain geometry.

Each system is a box: its name and LeafSystem class in a header, then one row per connected
port, inputs on the left edge and outputs on the right. Every edge runs from its output port's
anchor to its input port's anchor. Boxes stand in columns by their longest path from the
diagram's sources after the edges that close feedback loops are set aside (those are drawn
dashed); an edge between neighbouring columns is one curve across the gap between them, a
longer one runs down the gap into a lane of its own below the boxes and up again, so that no
edge crosses a box; within a column, the systems of one robot (``robotK_...``)
stand together, then the shared ones. Text is monospace, so its extent is known here and no two
labels overlap by construction (tests/test_diagram.py checks the geometry).

Units are SVG pixels; y grows downward.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

FONT_PX = 11.0  # port rows
TITLE_PX = 12.0  # system names
CHAR_W = 0.6  # monospace advance per font pixel
ROW_H = 16.0
HEADER_H = 34.0  # name and class rows
PAD_X = 8.0
MID_GAP = 28.0  # between an input's and an output's name on one row
COL_GAP = 110.0
BOX_GAP = 26.0
MARGIN = 20.0


@dataclass
class Box:
    """One system: its rectangle and its ports' anchors (port name -> (x, y))."""

    name: str
    cls: str
    x: float
    y: float
    w: float
    h: float
    inputs: dict[str, tuple[float, float]] = field(default_factory=dict)
    outputs: dict[str, tuple[float, float]] = field(default_factory=dict)


@dataclass
class Edge:
    """A connection drawn as a cubic Bezier path: points (start, c1, c2, end)[, c1, c2, end]."""

    src: str
    out_port: str
    dst: str
    in_port: str
    points: list[tuple[float, float]]
    loop: bool


@dataclass
class Label:
    """A text's anchor and its extent (x0, y0, x1, y1); ``anchor`` is SVG's text-anchor."""

    text: str
    x: float
    y: float
    size: float
    anchor: str
    bbox: tuple[float, float, float, float]
    style: str = "port"


@dataclass
class Layout:
    boxes: dict[str, Box]
    edges: list[Edge]
    labels: list[Label]
    width: float
    height: float


def text_width(text: str, size: float) -> float:
    return len(text) * CHAR_W * size


def robot_of(name: str) -> int:
    """The robot index of ``robotK_...`` systems; shared systems come after every robot."""
    m = re.match(r"robot(\d+)_", name)
    return int(m.group(1)) if m else 1 << 20


def ranks(nodes: list[str], edges: list[tuple[str, str]], first: tuple[str, ...] = ()):
    """Column of every node and the loop-closing (back) edges: every edge into a node of
    ``first`` (the robots' bases), then those a depth-first search from the sources finds."""
    out: dict[str, list[str]] = {n: [] for n in nodes}
    indeg = dict.fromkeys(nodes, 0)
    roots = set(first)
    back, state = set(), {}
    for a, b in edges:
        if b in roots:  # every loop closes into a root: all roots stand in the first column
            back.add((a, b))
            continue
        out[a].append(b)
        indeg[b] += 1

    def visit(n):
        state[n] = 1
        for m in out[n]:
            if state.get(m) == 1:
                back.add((n, m))
            elif m not in state:
                visit(m)
        state[n] = 2

    for n in [*first, *sorted(nodes, key=lambda n: (indeg[n], n))]:
        if n not in state:
            visit(n)
    rank = dict.fromkeys(nodes, 0)
    for _ in nodes:  # longest path over the acyclic rest
        for a, b in edges:
            if (a, b) not in back:
                rank[b] = max(rank[b], rank[a] + 1)
    return rank, back


def layout(
    nodes: dict[str, str], connections: list[tuple[str, str, str, str]], first: tuple[str, ...] = ()
) -> Layout:
    """Place ``nodes`` (name -> class) and ``connections`` (src, out port, dst, in port)."""
    pairs = sorted({(a, c) for a, _, c, _ in connections})
    rank, back = ranks(list(nodes), pairs, first)
    ins: dict[str, list[str]] = {n: [] for n in nodes}
    outs: dict[str, list[str]] = {n: [] for n in nodes}
    for a, op, c, ip in sorted(connections):
        if op not in outs[a]:
            outs[a].append(op)
        if ip not in ins[c]:
            ins[c].append(ip)
    cols: dict[int, list[str]] = {}
    for n in nodes:
        cols.setdefault(rank[n], []).append(n)
    # Column order: robot first, then the mean row of the systems feeding it (fewer crossings).
    order: dict[str, float] = {}
    for r in sorted(cols):

        def bary(n, r=r):
            preds = [order[a] for a, b in pairs if b == n and a in order and rank[a] < r]
            return sum(preds) / len(preds) if preds else 0.0

        cols[r].sort(key=lambda n: (robot_of(n), bary(n), n))
        for i, n in enumerate(cols[r]):
            order[n] = float(i)

    def box_width(n: str) -> float:
        rows = max(len(ins[n]), len(outs[n]))
        port_w = max(
            (text_width(ins[n][i] if i < len(ins[n]) else "", FONT_PX)
             + text_width(outs[n][i] if i < len(outs[n]) else "", FONT_PX) + 2 * PAD_X
             + MID_GAP
             for i in range(rows)),
            default=0.0,
        )  # fmt: skip
        head = max(text_width(n, TITLE_PX), text_width(nodes[n], FONT_PX)) + 2 * PAD_X
        return max(port_w, head, 90.0)

    def box_height(n: str) -> float:
        return HEADER_H + ROW_H * max(len(ins[n]), len(outs[n]), 1) + 4.0

    col_w = {r: max(box_width(n) for n in ns) for r, ns in cols.items()}
    col_h = {r: sum(box_height(n) for n in ns) + BOX_GAP * (len(ns) - 1) for r, ns in cols.items()}
    total_h = max(col_h.values())
    boxes, labels = {}, []
    x = MARGIN
    for r in sorted(cols):
        y = MARGIN + (total_h - col_h[r]) / 2
        for n in cols[r]:
            w, h = col_w[r], box_height(n)
            b = Box(n, nodes[n], x, y, w, h)
            top = y + HEADER_H
            for i, p in enumerate(ins[n]):
                b.inputs[p] = (x, top + (i + 0.5) * ROW_H)
                labels.append(_label(p, x + PAD_X, top + (i + 0.5) * ROW_H, FONT_PX, "start"))
            for i, p in enumerate(outs[n]):
                b.outputs[p] = (x + w, top + (i + 0.5) * ROW_H)
                labels.append(_label(p, x + w - PAD_X, top + (i + 0.5) * ROW_H, FONT_PX, "end"))
            labels.append(_label(n, x + w / 2, y + 11.0, TITLE_PX, "middle", "name"))
            labels.append(_label(nodes[n], x + w / 2, y + 25.0, FONT_PX, "middle", "class"))
            boxes[n] = b
            y += h + BOX_GAP
        x += col_w[r] + COL_GAP
    width = x - COL_GAP + MARGIN
    floor = MARGIN + total_h + 12.0  # edges that skip a column run in lanes below the boxes
    col_of = {n: rank[n] for n in nodes}
    edges, lane = [], 0
    leave: dict[int, int] = {}  # vertical runs already placed in the gap after / before a column
    enter: dict[int, int] = {}
    for a, op, c, ip in sorted(connections, key=lambda t: (col_of[t[0]], t)):
        (x0, y0), (x1, y1) = boxes[a].outputs[op], boxes[c].inputs[ip]
        loop = (a, c) in back or col_of[c] <= col_of[a]
        if not loop and col_of[c] == col_of[a] + 1:  # neighbours: one curve across the gap
            dx = (x1 - x0) / 2
            pts = [(x0, y0), (x0 + dx, y0), (x1 - dx, y1), (x1, y1)]
        else:  # out into the gap, down to a lane of its own, along it, up into the gap, in
            ka, kc = leave.get(col_of[a], 0), enter.get(col_of[c], 0)
            leave[col_of[a]], enter[col_of[c]] = ka + 1, kc + 1
            xa, xc = x0 + 14.0 + 7.0 * ka, x1 - 14.0 - 7.0 * kc
            y_lane = floor + LANE_H * lane
            lane += 1
            pts = _polyline([(x0, y0), (xa, y0), (xa, y_lane), (xc, y_lane), (xc, y1), (x1, y1)])
        edges.append(Edge(a, op, c, ip, pts, loop))
    height = floor + LANE_H * max(lane, 1) + MARGIN
    return Layout(boxes, edges, labels, width, height)


LANE_H = 7.0


def _polyline(corners: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Straight segments through ``corners`` as cubic Bezier points (each control point on its
    segment's ends)."""
    pts = [corners[0]]
    for p, q in zip(corners, corners[1:], strict=False):
        pts += [p, q, q]
    return pts


def _label(text: str, x: float, y: float, size: float, anchor: str, style: str = "port") -> Label:
    w = text_width(text, size)
    x0 = {"start": x, "middle": x - w / 2, "end": x - w}[anchor]
    return Label(text, x, y, size, anchor, (x0, y - size * 0.6, x0 + w, y + size * 0.6), style)


def overlaps(a: tuple[float, float, float, float], b: tuple[float, float, float, float]) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]
