"""``crowdsteer diagram``: draw a scenario's built Drake Diagram — its systems and the port
connections between them — as SVG or PNG, or write Drake's own Graphviz text with ``.dot``.

SVG and PNG come from the pure-Python layered layout of ``diagram_layout.py`` (every edge from
its output port to its input port, systems grouped by robot, loop-closing edges dashed), or
with ``engine="dot"`` from Graphviz's ``dot`` on Drake's own Graphviz text where it is installed.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path
from xml.sax.saxutils import escape

from crowdsteer.errors import InputError
from crowdsteer.world.diagram_layout import HEADER_H, MARGIN, Layout, layout, robot_of


def system_label(system) -> str:
    """A system's name, or its class name where Drake gave it a default ``type@address`` one."""
    name = system.get_name()
    return type(system).__name__ if "@" in name else name


def _labels(systems) -> dict[int, str]:
    labels, seen = {}, {}
    for s in systems:
        base = system_label(s)
        seen[base] = seen.get(base, 0) + 1
        labels[id(s)] = base if seen[base] == 1 else f"{base} ({seen[base]})"
    return labels


def system_classes(diagram) -> dict[str, str]:
    """Each node label's LeafSystem class (``robot0_controller`` -> ``PolicyController``)."""
    systems = list(diagram.GetSystems())
    labels = _labels(systems)
    return {labels[id(s)]: type(s).__name__ for s in systems}


def diagram_graph(diagram) -> tuple[list[str], list[tuple[str, str, str]]]:
    """Unique node labels (one per system) and edges (source, destination, "out -> in")."""
    systems = list(diagram.GetSystems())
    labels = _labels(systems)
    edges = []
    for (dst, in_idx), (src, out_idx) in diagram.connection_map().items():
        port = (
            f"{src.get_output_port(out_idx).get_name()} -> {dst.get_input_port(in_idx).get_name()}"
        )
        edges.append((labels[id(src)], labels[id(dst)], port))
    return [labels[id(s)] for s in systems], sorted(edges)


def diagram_layout(diagram) -> Layout:
    """The layered layout (``world/diagram_layout.py``) of a built Diagram's systems and ports."""
    systems = list(diagram.GetSystems())
    labels = _labels(systems)
    nodes = {labels[id(s)]: type(s).__name__ for s in systems}
    conns = [
        (labels[id(src)], src.get_output_port(o).get_name(), labels[id(dst)],
         dst.get_input_port(i).get_name())
        for (dst, i), (src, o) in diagram.connection_map().items()
    ]  # fmt: skip
    bases = tuple(n for n in nodes if n.endswith("_base"))  # the robots: the loops start there
    return layout(nodes, conns, bases)


ROBOT_FILL = ("#e3edf9", "#e4f3e6", "#fbeedd", "#f1e6f6")
SHARED_FILL = "#f2f2f2"


def _fill(name: str) -> str:
    r = robot_of(name)
    return SHARED_FILL if r >= 1 << 20 else ROBOT_FILL[r % len(ROBOT_FILL)]


def _path_d(points: list[tuple[float, float]]) -> str:
    (x, y), rest = points[0], points[1:]
    segs = [f"M {x:.1f} {y:.1f}"]
    for k in range(0, len(rest), 3):
        (a, b), (c, d), (e, f) = rest[k : k + 3]
        segs.append(f"C {a:.1f} {b:.1f} {c:.1f} {d:.1f} {e:.1f} {f:.1f}")
    return " ".join(segs)


def svg_text(lay: Layout, title: str = "") -> str:
    """The layout as a standalone SVG document (monospace text, as the layout measured it)."""
    top = 24.0 if title else 0.0
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{lay.width:.0f}" '
           f'height="{lay.height + top:.0f}" viewBox="0 {-top:.0f} {lay.width:.0f} '
           f'{lay.height + top:.0f}" font-family="DejaVu Sans Mono, monospace">',
           '<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" '
           'markerHeight="7" orient="auto"><path d="M 0 0 L 10 5 L 0 10 z" fill="#333"/>'
           "</marker></defs>",
           '<rect x="0" y="-100%" width="100%" height="300%" fill="white"/>']  # fmt: skip
    if title:
        out.append(f'<text x="{MARGIN}" y="-6" font-size="14">{escape(title)}</text>')
    for b in lay.boxes.values():
        out.append(f'<rect x="{b.x:.1f}" y="{b.y:.1f}" width="{b.w:.1f}" height="{b.h:.1f}" '
                   f'rx="5" fill="{_fill(b.name)}" stroke="#2a5599"/>')  # fmt: skip
        out.append(f'<line x1="{b.x:.1f}" y1="{b.y + HEADER_H:.1f}" x2="{b.x + b.w:.1f}" '
                   f'y2="{b.y + HEADER_H:.1f}" stroke="#2a5599" stroke-width="0.5"/>')  # fmt: skip
    for e in lay.edges:
        dash = ' stroke-dasharray="5 3"' if e.loop else ""
        colour = "#777" if e.loop else "#333"
        out.append(f'<path d="{_path_d(e.points)}" fill="none" stroke="{colour}" '
                   f'stroke-width="1.1"{dash} marker-end="url(#arrow)"/>')  # fmt: skip
    for b in lay.boxes.values():
        for x, y in [*b.inputs.values(), *b.outputs.values()]:
            out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="2.5" fill="#2a5599"/>')
    style = {"name": ' font-weight="bold"', "class": ' font-style="italic" fill="#2a5599"',
             "port": ' fill="#333"'}  # fmt: skip
    for lb in lay.labels:
        out.append(f'<text x="{lb.x:.1f}" y="{lb.y:.1f}" font-size="{lb.size:g}" '
                   f'text-anchor="{lb.anchor}" dominant-baseline="central"{style[lb.style]}>'
                   f"{escape(lb.text)}</text>")  # fmt: skip
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _png(lay: Layout, path: Path, title: str) -> None:
    """The same drawing through matplotlib (no SVG rasterizer needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyBboxPatch, PathPatch
    from matplotlib.path import Path as MPath

    dpi = 100
    fig = plt.figure(figsize=(lay.width / dpi, (lay.height + 24) / dpi), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, lay.width)
    ax.set_ylim(lay.height, -24)
    ax.axis("off")
    pt = 72.0 / dpi  # font pixels to points
    for b in lay.boxes.values():
        ax.add_patch(FancyBboxPatch((b.x, b.y), b.w, b.h, boxstyle="round,pad=0,rounding_size=5",
                                    fc=_fill(b.name), ec="#2a5599", lw=0.8))  # fmt: skip
    for e in lay.edges:
        codes = [MPath.MOVETO] + [MPath.CURVE4] * (len(e.points) - 1)
        ax.add_patch(PathPatch(MPath(e.points, codes), fc="none", ec="#777" if e.loop else "#333",
                               lw=0.9, ls="--" if e.loop else "-"))  # fmt: skip
        ax.annotate("", xy=e.points[-1], xytext=(e.points[-1][0] - 8, e.points[-1][1]),
                    arrowprops={"arrowstyle": "-|>", "color": "#333", "lw": 0.8})  # fmt: skip
    for lb in lay.labels:
        ha = {"start": "left", "middle": "center", "end": "right"}[lb.anchor]
        ax.text(lb.x, lb.y, lb.text, ha=ha, va="center", fontsize=lb.size * pt,
                family="monospace", fontweight="bold" if lb.style == "name" else "normal",
                style="italic" if lb.style == "class" else "normal")  # fmt: skip
    if title:
        ax.text(MARGIN, -8, title, fontsize=14 * pt)
    fig.savefig(path)
    plt.close(fig)


def draw_diagram(diagram, path: str | Path, title: str = "", engine: str = "layered") -> Path:
    """Draw ``diagram`` to ``path``: ``.dot`` writes Drake's Graphviz text; ``.svg`` and
    ``.png`` come from the layered layout of ``world/diagram_layout.py`` (``engine="layered"``,
    the tested one) or from Graphviz's ``dot`` on Drake's text (``engine="dot"``, if installed)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix in (".dot", ".gv"):
        path.write_text(diagram.GetGraphvizString())
        return path
    if engine == "dot":
        dot = shutil.which("dot")
        if dot is None:
            raise InputError("--engine dot: Graphviz's dot is not installed (apt install graphviz)")
        fmt = path.suffix.lstrip(".")
        subprocess.run([dot, f"-T{fmt}", "-o", str(path)], input=diagram.GetGraphvizString(),
                       text=True, check=True, timeout=120)  # fmt: skip
        return path
    lay = diagram_layout(diagram)
    if path.suffix == ".png":
        _png(lay, path, title)
    else:
        path.write_text(svg_text(lay, title))
    return path
