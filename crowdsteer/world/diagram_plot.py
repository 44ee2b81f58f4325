"""``crowdsteer diagram``: draw a scenario's built Drake Diagram — its systems and the port
connections between them — as SVG or PNG (matplotlib; no Graphviz install needed), or write
Drake's own Graphviz text with a ``.dot`` suffix.

Layout: systems in columns by their longest path from the diagram's sources, after dropping the
edges that close feedback loops (the controller -> base -> sensors -> controller loop), so that
signals flow left to right; the loop-closing edges are drawn dashed.
"""

from __future__ import annotations

from pathlib import Path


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


def _layers(
    nodes: list[str], edges, first: tuple[str, ...] = ()
) -> tuple[dict[str, int], set[tuple[str, str]]]:
    """Column of every node and the set of loop-closing (back) edges, by depth-first search from
    ``first`` (then from the sources), so that the loops close into those nodes."""
    out: dict[str, list[str]] = {n: [] for n in nodes}
    indeg = dict.fromkeys(nodes, 0)
    for a, b, _ in edges:
        out[a].append(b)
        indeg[b] += 1
    back, state = set(), {}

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
        for a, b, _port in edges:
            if (a, b) not in back:
                rank[b] = max(rank[b], rank[a] + 1)
    return rank, back


def draw_diagram(diagram, path: str | Path, title: str = "") -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix in (".dot", ".gv"):
        path.write_text(diagram.GetGraphvizString())
        return path
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    nodes, edges = diagram_graph(diagram)
    bases = tuple(n for n in nodes if n.endswith("_base"))  # the robots: the loops start there
    rank, back = _layers(nodes, edges, bases)
    cols: dict[int, list[str]] = {}
    for n in sorted(nodes, key=lambda n: (rank[n], n)):
        cols.setdefault(rank[n], []).append(n)
    xy = {n: (3.2 * r, -1.4 * i) for r, ns in cols.items() for i, n in enumerate(ns)}
    height = max(len(ns) for ns in cols.values())
    plt.rcParams["svg.fonttype"] = "none"  # system names stay searchable text in the SVG
    fig, ax = plt.subplots(figsize=(2.2 * len(cols) + 1, 1.2 * height + 2.0), dpi=110)
    for a, b, port in edges:
        (x0, y0), (x1, y1) = xy[a], xy[b]
        loop = (a, b) in back
        ax.annotate(
            "",
            xy=(x1 - 1.2, y1),
            xytext=(x0 + 1.2, y0),
            arrowprops={
                "arrowstyle": "->",
                "lw": 0.8,
                "color": "#888" if loop else "#333",
                "ls": "--" if loop else "-",
                "connectionstyle": "arc3,rad=0.25" if loop else "arc3,rad=0",
            },
        )
        ax.text((x0 + x1) / 2, (y0 + y1) / 2 + 0.12, port, fontsize=5, ha="center",
                color="#666")  # fmt: skip
    classes = system_classes(diagram)
    for n, (x, y) in xy.items():
        ax.text(x, y, n, ha="center", va="center", fontsize=7,
                bbox={"boxstyle": "round,pad=0.4", "fc": "#eef3fb", "ec": "#2a5599"})  # fmt: skip
        if classes[n] != n:  # what the system is: the policy, the lidar, the pedestrians...
            ax.text(x, y - 0.42, classes[n], ha="center", va="center", fontsize=5,
                    style="italic", color="#2a5599")  # fmt: skip
    ax.set_xlim(-1.8, 3.2 * (len(cols) - 1) + 1.8)
    ax.set_ylim(-1.4 * height, 1.2)
    ax.axis("off")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
