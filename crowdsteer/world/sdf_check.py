"""A world SDF checked before Drake parses it: well-formed XML and shapes of positive size.

Drake stops on malformed XML with a multi-line parser error, and takes a box of negative size
with a warning and a default 1 x 1 x 1 box (a changed world, exit 0); both become one
``ScenarioError`` here that names the file, the element and the value.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from crowdsteer.world.scenario_types import ScenarioError

# geometry element -> (child, number of values) that must be finite and > 0
SIZES = {"box": (("size", 3),), "cylinder": (("radius", 1), ("length", 1)),
         "sphere": (("radius", 1),), "capsule": (("radius", 1), ("length", 1))}  # fmt: skip


def _where(chain: list[ET.Element]) -> str:
    """``model 'm' > link 'l' > collision 'c'`` for the named elements above a shape."""
    named = [f"{e.tag} '{e.get('name')}'" for e in chain if e.get("name") is not None]
    return " > ".join(named)


def check_world_sdf(path: str | Path) -> None:
    """Raise ``ScenarioError(path, element, reason)`` if ``path`` is not well-formed XML or a
    box, cylinder, sphere or capsule has a size that is not a positive finite number."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ScenarioError(str(path), "", f"not well-formed XML ({exc})") from None
    except OSError as exc:
        raise ScenarioError(str(path), "", f"cannot read: {exc}") from None

    def visit(el: ET.Element, chain: list[ET.Element]) -> None:
        chain = [*chain, el]
        in_geometry = len(chain) > 1 and chain[-2].tag == "geometry"
        if el.tag in SIZES and in_geometry:
            for child, count in SIZES[el.tag]:
                node = el.find(child)
                text = (node.text or "").strip() if node is not None else ""
                try:
                    values = [float(t) for t in text.split()]
                except ValueError:
                    values = []
                ok = len(values) == count and all(math.isfinite(v) and v > 0 for v in values)
                if not ok:
                    where = _where(chain[:-1])
                    raise ScenarioError(
                        str(path), f"{where} <{el.tag}><{child}>".strip(),
                        f"must be {count} positive number{'s' if count > 1 else ''}, "
                        f"got '{text}'",
                    )  # fmt: skip
        for c in el:
            visit(c, chain)

    visit(root, [])
