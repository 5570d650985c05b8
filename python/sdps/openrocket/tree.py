"""The component tree of an OpenRocket design, placed on the vehicle axis.

OpenRocket positions every component relative to its parent (its
``AxialMethod``, written as ``<axialoffset method=...>`` in document version
1.10 and ``<position type=...>`` before): ``top`` (fore ends aligned, plus the
offset), ``middle`` (centres aligned), ``bottom`` (aft ends aligned),
``absolute`` (from the nose tip) and ``after`` (aft of the previous sibling: the
default of the stacked body components, nose cone, body tubes and transitions,
and of stages). Stations here are m aft of the rocket's nose tip, as in an sdps
case.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

from sdps.errors import FileFormatError
from sdps.openrocket.xmlvalues import AUTO, Auto, number

#: Components that stack along the rocket in a stage (default position: after the previous one).
STACKED = {"nosecone", "bodytube", "transition"}
#: The assemblies beside the body: pod sets and parallel stages (boosters).
POD_TAGS = {"parallelstage", "podset", "boosterset"}
#: Every component element the importer knows (others are reported, never dropped silently).
KNOWN = STACKED | {
    "stage", "parallelstage", "podset", "boosterset",
    "trapezoidfinset", "ellipticalfinset", "freeformfinset", "tubefinset",
    "launchlug", "railbutton", "innertube", "tubecoupler", "centeringring", "bulkhead", "engineblock",
    "masscomponent", "shockcord", "parachute", "streamer",
}


@dataclass
class Placed:
    """A component at its place: fore-end station, its own axial length and its parent."""

    element: ET.Element
    tag: str
    name: str
    x_m: float
    length_m: float
    parent: "Placed | None"
    stage: int
    children: list["Placed"] = field(default_factory=list)

    @property
    def aft_m(self) -> float:
        return self.x_m + self.length_m

    @property
    def path(self) -> str:
        names = []
        node: Placed | None = self
        while node is not None:
            names.append(node.name)
            node = node.parent
        return " / ".join(reversed(names))

    def walk(self):
        yield self
        for c in self.children:
            yield from c.walk()


def _axial_length(el: ET.Element, tag: str, where: str) -> float:
    """The axial extent OpenRocket positions a component by."""
    if tag == "stage":
        return 0.0  # set from the children
    if tag in POD_TAGS:
        # OpenRocket's length of a pod set or parallel stage (ComponentAssembly.updateBounds): the sum of
        # the lengths of its children stacked "after" one another; it is placed by that length.
        subs = el.find("subcomponents")
        total = 0.0
        for child in subs if subs is not None else []:
            if child.tag in STACKED and _offset(child, True)[0] == "after":
                total += _axial_length(child, child.tag, where)
        return total
    if tag in ("trapezoidfinset", "ellipticalfinset"):
        v = number(el, "rootchord", 0.0, where)
        return 0.0 if isinstance(v, Auto) else v
    if tag == "freeformfinset":
        # OpenRocket's length of a free-form fin set is its root chord, from the first point to the
        # last (FreeformFinSet.setPoints / update), not the outline's extent: an outline reaching aft
        # of its root trailing edge (base-drag-hack-short-wide.ork) is placed "bottom" by the root.
        xs = [float(p.get("x", "0")) for p in el.iter("point")]
        return xs[-1] - xs[0] if xs else 0.0
    if tag == "railbutton":
        v = number(el, "outerdiameter", 0.0, where)
        return 0.0 if isinstance(v, Auto) else v
    if tag in ("masscomponent", "shockcord", "parachute", "streamer"):
        v = number(el, "packedlength", 0.0, where)
        return 0.0 if isinstance(v, Auto) else v
    v = number(el, "length", 0.0, where)
    return 0.0 if isinstance(v, Auto) else v


def _offset(el: ET.Element, stacked: bool) -> tuple[str, float]:
    node = el.find("axialoffset")
    if node is not None:
        method = node.get("method", "after" if stacked else "top")
    else:
        node = el.find("position")
        method = node.get("type", "after" if stacked else "top") if node is not None else ("after" if stacked else "top")
    try:
        value = float(node.text) if node is not None and node.text else 0.0
    except ValueError:
        raise FileFormatError(f"{el.findtext('name') or el.tag}: axial offset {node.text!r} is not a number") from None
    return method.lower(), value


def _place(method: str, offset: float, length: float, parent: Placed | None, previous_aft: float | None,
           where: str) -> float:
    x_parent = parent.x_m if parent is not None else 0.0
    l_parent = parent.length_m if parent is not None else 0.0
    if method == "absolute":
        return offset
    if method == "after":
        return (previous_aft if previous_aft is not None else x_parent) + offset
    if method == "top":
        return x_parent + offset
    if method == "middle":
        return x_parent + (l_parent - length) / 2 + offset
    if method == "bottom":
        return x_parent + l_parent - length + offset
    raise FileFormatError(f"{where}: axial position method {method!r}; expected top, middle, bottom, "
                          "absolute or after")


def build_tree(rocket: ET.Element) -> list[Placed]:
    """The stages of the rocket (each a tree of placed components), fore to aft."""
    subs = rocket.find("subcomponents")
    if subs is None:
        raise FileFormatError("<rocket> has no components")
    stages: list[Placed] = []
    previous_aft = 0.0
    for i, el in enumerate(c for c in subs if c.tag in ("stage",)):
        name = el.findtext("name") or f"Stage {i + 1}"
        stage = Placed(el, "stage", name, previous_aft, 0.0, None, i)
        _children(stage, el, i)
        ends = [c.aft_m for c in stage.children if c.tag in STACKED]
        stage.length_m = (max(ends) if ends else stage.x_m) - stage.x_m
        previous_aft = stage.aft_m
        stages.append(stage)
    if not stages:
        raise FileFormatError("<rocket> has no <stage>")
    return stages


def _children(node: Placed, el: ET.Element, stage: int) -> None:
    subs = el.find("subcomponents")
    if subs is None:
        return
    previous_aft: float | None = None
    for child in subs:
        name = child.findtext("name") or child.tag
        where = f"{node.path} / {name}"
        stacked = child.tag in STACKED
        length = _axial_length(child, child.tag, where)
        method, offset = _offset(child, stacked)
        if node.tag == "stage" and previous_aft is None:
            previous_aft = node.x_m
        x = _place(method, offset, length, node, previous_aft, where)
        placed = Placed(child, child.tag, name, x, length, node, stage)
        node.children.append(placed)
        if child.tag in KNOWN:
            _children(placed, child, stage)
        if stacked or node.tag == "stage":
            previous_aft = placed.aft_m


def is_auto(el: ET.Element, tag: str) -> bool:
    """True when OpenRocket sizes the dimension automatically (``auto`` or ``auto <cached value>``)."""
    return (el.findtext(tag) or "").strip().startswith("auto")


def radius(el: ET.Element, tag: str, where: str, auto: float | None = None) -> float | None:
    """A radius; an automatic one is ``auto`` when that can be resolved, because OpenRocket recomputes
    it from the neighbours on loading and the value cached after the word can be stale (a body tube
    of dual-parachute-deployment.ork stores ``auto 0.025`` beside a 0.0283 m nose). None when unknown."""
    v = number(el, tag, None, where)
    if is_auto(el, tag) and auto is not None:
        return auto
    if v is AUTO or v is None:
        return auto
    return v
