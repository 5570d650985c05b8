"""OpenRocket components as sdps ``[[vehicle.components]]``.

Each placed OpenRocket component becomes one or more sdps components (a nose
cone and its shoulder, a parachute's packed mass ...), each carrying the path of
the OpenRocket component it came from (written as a comment in the case). The
mass comes from the shape and the material's bulk density as OpenRocket computes
it; surface (kg/m^2) and line (kg/m) materials, used by recovery devices and
cords, are turned into a mass here. Mass and CG overrides are applied as
OpenRocket applies them (``ComponentAssembly`` and ``RocketComponent.getMass``:
an override of the subcomponents replaces the mass of the whole subtree).

What sdps cannot fly yet is reported by name in the notes (e.g. a second
stage, pods, a cluster), never dropped silently.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from sdps.openrocket.clusters import cluster_points
from sdps.openrocket.tree import AUTO, POD_TAGS, STACKED, Placed, is_auto, radius
from sdps.openrocket.xmlvalues import Auto, Filled, flag, material_density, number, required, text
from sdps.openrocket.xmlvalues import count as xml_count

#: OpenRocket's finishes (``ExternalComponent.Finish``) as sdps finishes.
FINISHES = {"rough": "rough", "unfinished": "unfinished", "normal": "regular_paint", "smooth": "smooth_paint",
            "finishpolished": "polished", "polished": "polished", "mirror": "mirror"}
#: OpenRocket's smallest shoulder that has mass (``Transition.MINFEATURE``), m.
_MIN_FEATURE_M = 0.001
#: OpenRocket's default parachute drag coefficient ("auto" CD, ``Parachute.DEFAULT_CD``).
PARACHUTE_DEFAULT_CD = 0.8


@dataclass
class Imported:
    """The sdps components of a design and what the conversion had to say."""

    components: list[dict] = field(default_factory=list)
    #: The OpenRocket path of each component (same order), for the case's comments.
    sources: list[str] = field(default_factory=list)
    parachutes: list[dict] = field(default_factory=list)
    motor_mounts: list[Placed] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    #: Names of the components that form the outer body (nose cones, body tubes, transitions).
    outer_body: list[str] = field(default_factory=list)
    #: Components whose mass OpenRocket puts at a station: (first, end index, station, node).
    cg_overrides: list = field(default_factory=list)
    #: Subtrees whose total mass OpenRocket overrides: (first, end index, mass, node).
    mass_overrides: list = field(default_factory=list)
    #: The pod sets (``[[vehicle.pods]]``): OpenRocket's pod sets and parallel stages.
    pods: list[dict] = field(default_factory=list)
    #: The motor mounts inside pods: (mount, its pod set's entry of ``pods``).
    pod_mounts: list[tuple[Placed, dict]] = field(default_factory=list)
    #: The parallel stages (strap-on boosters): their element, pod set name and motor mounts. Their
    #: components carry ``stage = <the pod set's name>``, their parachutes ``_stage``.
    parallel_stages: list[dict] = field(default_factory=list)


class _Names:
    """Unique snake-case component names."""

    def __init__(self) -> None:
        self.seen: dict[str, int] = {}

    def __call__(self, name: str) -> str:
        base = re.sub(r"[^0-9a-z]+", "_", name.lower()).strip("_") or "component"
        n = self.seen.get(base, 0) + 1
        self.seen[base] = n
        return base if n == 1 else f"{base}_{n}"


def _fill(el, where: str, mass_override: float | None) -> dict:
    """The fill keys: an override mass, or the bulk density of the material."""
    if mass_override is not None:
        return {"mass_kg": mass_override}
    m = material_density(el)
    if m is None:
        from sdps.errors import FileFormatError

        raise FileFormatError(f"{where}: no <material> and no mass override")
    _, density, _ = m
    return {"density_kg_m3": density}


def _finish(el) -> dict:
    f = text(el, "finish")
    return {"finish": FINISHES[f]} if f in FINISHES else {}


def _inner_radius(node: Placed | None) -> float | None:
    """The inside radius of a tube-like parent, m (an automatic radius resolved through its parents)."""
    if node is None:
        return None
    el, where = node.element, node.path
    r = _outer_radius(node)
    if r is None or node.tag not in ("bodytube", "innertube", "tubecoupler", "engineblock", "launchlug"):
        return None
    t = number(el, "thickness", 0.0, where)
    return max(r - (0.0 if isinstance(t, Auto) else t), 0.0)


def _outer_radius(node: Placed | None, visiting: frozenset = frozenset()) -> float | None:
    """The outside radius of a body or tube component, m. OpenRocket's automatic radii: a body tube's
    is its neighbour's in the stack (the aft radius of the one before, else the fore radius of the one
    after), an inner tube's or coupler's is its parent's inside radius."""
    if node is None:
        return None
    el, where = node.element, node.path
    if node.tag == "bodytube":
        auto = _stack_radius(node, "fore", visiting) if is_auto(el, "radius") else None
        return radius(el, "radius", where, auto)
    if node.tag in ("innertube", "tubecoupler", "engineblock"):
        return radius(el, "outerradius", where, _inner_radius(node.parent))
    if node.tag in ("nosecone", "transition"):
        return _end_radius(node, "aft", visiting)
    return None


def _end_radius(node: Placed, end: str, visiting: frozenset = frozenset()) -> float | None:
    """The fore or aft radius of a stacked component (nose, body tube, transition), automatic ones
    resolved from the neighbours (the value cached in the file when they are automatic too)."""
    el, where = node.element, node.path
    if node.tag == "bodytube":
        return _outer_radius(node, visiting)
    if node.tag == "nosecone" and end == "fore":
        return 0.0
    if node.tag not in ("nosecone", "transition"):
        return None
    tag = f"{end}radius"
    auto = _stack_radius(node, end, visiting) if is_auto(el, tag) else None
    return radius(el, tag, where, auto)


def _stack_radius(node: Placed, end: str, visiting: frozenset) -> float | None:
    """The radius an automatic end takes from its neighbours in the stack: the fore end (and a body tube)
    from the aft end of the component before, else from the fore end of the one after; an aft end from
    the fore end of the component after, else from the one before."""
    if id(node) in visiting:
        return None
    visiting = visiting | {id(node)}
    siblings = [s for s in (node.parent.children if node.parent else []) if s.tag in STACKED]
    i = siblings.index(node)
    before = [(p, "aft") for p in reversed(siblings[:i])][:1]
    after = [(p, "fore") for p in siblings[i + 1:]][:1]
    for neighbour, side in (before + after if end == "fore" else after + before):
        if id(neighbour) in visiting:
            continue
        r = _end_radius(neighbour, side, visiting)
        if r:
            return r
    return None


def _per_instance(comp: dict, count: int) -> dict:
    """A component of ``count`` instances (rail buttons, lugs, rings) split into its copies: an override
    mass is the whole set's (OpenRocket's ``getComponentMass`` of an instanced component covers every
    instance, e.g. ``RailButton.getComponentVolume``, and ``MassCalculation.calculateStructure`` puts the
    override in its place), so each copy carries its share."""
    if count > 1 and "mass_kg" in comp:
        return {**comp, "mass_kg": comp["mass_kg"] / count}
    return comp


def _radial_offsets(el, where: str) -> dict:
    """Off-axis placement of an inner component (radial position and direction)."""
    r = number(el, "radialposition", 0.0, where)
    if isinstance(r, Auto) or not r:
        return {}
    phi = math.radians(float(number(el, "radialdirection", 0.0, where) or 0.0))
    return {"offset_y_m": r * math.cos(phi), "offset_z_m": r * math.sin(phi)}


def _enclosing_cluster_points(node: Placed) -> list[tuple[float, float]] | None:
    """The tube centres (body y, z) of the nearest clustered inner tube around ``node``, if any."""
    parent = node.parent
    while parent is not None:
        el = parent.element
        if parent.tag == "innertube" and (text(el, "clusterconfiguration", "single") or "single") != "single":
            r = _outer_radius(parent) or 0.0
            return cluster_points(text(el, "clusterconfiguration", "single"), r,
                                  float(number(el, "clusterscale", 1.0, parent.path) or 1.0),
                                  float(number(el, "clusterrotation", 0.0, parent.path) or 0.0), parent.path)
        parent = parent.parent
    return None


class Converter:
    """Turns the placed components of one stage into sdps components."""

    def __init__(self) -> None:
        self.out = Imported()
        self.names = _Names()
        self.pod_names = _Names()
        #: The pod set the components being converted belong to (None: the main body).
        self.pod: str | None = None
        #: The parallel stage being converted (its pod set's name), None outside one.
        self.parallel: str | None = None

    def add(self, node: Placed, component: dict, note: str = "") -> None:
        points = _enclosing_cluster_points(node)
        if points:
            # Inside a clustered tube: a copy in each of the cluster's tubes (OpenRocket instances
            # the children with their parent: clustered-motors' engine block is four blocks).
            name = component.pop("name", node.name)
            y0, z0 = component.pop("offset_y_m", 0.0), component.pop("offset_z_m", 0.0)
            for i, (y, z) in enumerate(points):
                self._add_one(node, {**component, "name": f"{name} {i + 1}", "offset_y_m": y0 + y,
                                     "offset_z_m": z0 + z}, note)
            return
        self._add_one(node, component, note)

    def _add_one(self, node: Placed, component: dict, note: str = "") -> None:
        component = {"name": self.names(component.pop("name", node.name)), **component}
        if self.parallel is not None:
            component["stage"] = self.parallel
        if self.pod is not None:
            component["pod"] = self.pod
        elif node.tag in ("nosecone", "bodytube", "transition") and not note:
            self.out.outer_body.append(component["name"])
        self.out.components.append(component)
        self.out.sources.append(node.path + (f" ({note})" if note else ""))

    # -- overrides ---------------------------------------------------------------------------------
    def _mass_override(self, node: Placed) -> tuple[float | None, bool]:
        """(override mass, whether it covers the subcomponents) of a component."""
        el = node.element
        m = number(el, "overridemass", None, node.path)
        if m is None or isinstance(m, Auto):
            return None, False
        return m, flag(el, "overridesubcomponentsmass")

    def convert(self, node: Placed) -> None:
        override, covers_children = self._mass_override(node)
        handler = getattr(self, f"_{node.tag}", None)
        start = len(self.out.components)
        if handler is None:
            self.out.notes.append(f"{node.path}: OpenRocket component <{node.tag}> is not flown by sdps "
                                  "(its mass and drag are left out)")
        else:
            handler(node, None if covers_children else override)
        own_end = len(self.out.components)
        outer_pod, outer_parallel = self.pod, self.parallel
        if node.tag in POD_TAGS and node.children:
            self.pod = self.out.pods[-1]["name"]
            if node.tag == "parallelstage" and self.parallel is None:
                self.parallel = self.pod
                self.out.parallel_stages.append({"name": self.pod, "element": node.element, "path": node.path,
                                                 "mounts": []})
        for child in node.children:
            self.convert(child)
        self.pod, self.parallel = outer_pod, outer_parallel
        cd = number(node.element, "overridecd", None, node.path)
        if handler is not None and cd is not None and not isinstance(cd, Auto):
            # OpenRocket's override CD stands for the component's own drag; with "override
            # subcomponents" also for everything inside it (each outer part then carries it).
            end = len(self.out.components) if flag(node.element, "overridesubcomponentscd") else own_end
            for comp in self.out.components[start:end]:
                if comp["shape"] not in _NOT_OUTER:
                    comp["cd_override"] = cd
        if covers_children and override is not None:
            self.out.mass_overrides.append((start, len(self.out.components), override, node))
        cg = number(node.element, "overridecg", None, node.path)
        if cg is not None and not isinstance(cg, Auto) and len(self.out.components) > start:
            end = len(self.out.components) if flag(node.element, "overridesubcomponentscg") else own_end
            self.out.cg_overrides.append((start, end, node.x_m + cg, node))

    # -- body components ---------------------------------------------------------------------------
    def _nosecone(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        r = _end_radius(node, "aft")
        if r is None:
            r = required(el, "aftradius", where)
        shape = text(el, "shape", "ogive")
        param = number(el, "shapeparameter", None, where)
        comp: dict = {"name": node.name, "position_m": node.x_m, "length_m": node.length_m,
                      "outer_diameter_m": 2 * r}
        if shape == "ogive":
            comp["shape"] = "tangent_ogive"
            if param is not None and abs(param - 1.0) > 1e-9:
                self.out.notes.append(f"{where}: secant ogive (shape parameter {param:g}) flown as a tangent ogive")
        elif shape == "conical":
            comp["shape"] = "conical"
        elif shape == "ellipsoid":
            comp["shape"] = "elliptical"
        elif shape in ("power", "parabolic"):
            comp["shape"] = "power_series" if shape == "power" else "parabolic"
            if param is not None:
                comp["shape_parameter"] = param
        elif shape == "haack":
            comp["shape"] = "haack"
            comp["shape_parameter"] = 0.0 if param is None else param
        else:
            comp["shape"] = "tangent_ogive"
            self.out.notes.append(f"{where}: nose shape {shape!r} flown as a tangent ogive")
        t = number(el, "thickness", None, where)
        filled = flag(el, "filled") or isinstance(t, Filled) or (t is not None and not isinstance(t, Auto) and t >= r)
        if flag(el, "isflipped"):
            # A tail cone: its base forward, tip aft. sdps has no reversed nose shape: a conical transition
            # from the base diameter to a point (the same boattail pressure drag law, normal force and base as
            # OpenRocket's SymmetricComponentCalc takes from the end radii; the profile's volume and wetted
            # area are the cone's).
            comp = {"name": node.name, "shape": "transition", "position_m": node.x_m, "length_m": node.length_m,
                    "fore_diameter_m": 2 * r, "aft_diameter_m": 0.0}
            if shape != "conical":
                # Its mass keeps the profile's: the cone weighs nothing and a point mass carries the reversed
                # profile's mass, CG and inertia (integrated below).
                self.out.notes.append(f"{where}: a flipped {shape} nose cone (a tail cone) flown as a conical "
                                      "transition to a point (its mass, CG and inertia those of the "
                                      f"{shape} profile)")
                wall = None if filled or t is None or isinstance(t, Auto) else float(t)
                fill = _fill(el, where, override)
                point = _reversed_profile_mass(shape, param, node.length_m, r, wall, fill)
                comp.update({"mass_kg": 0.0, **_finish(el)})
                self.add(node, comp)
                self.add(node, {"name": f"{node.name} mass", "shape": "point_mass",
                                "position_m": node.x_m + node.length_m - point["from_tip_m"],
                                "mass_kg": point["mass_kg"], "inertia_kg_m2": point["inertia_kg_m2"]},
                         "mass of the flipped nose cone")
                self._shoulder(node, "aft", node.x_m, override, forward=True)
                return
        if not filled and t is not None and not isinstance(t, Auto):
            comp["wall_m"] = t
        comp.update(_fill(el, where, override))
        comp.update(_finish(el))
        self.add(node, comp)
        if flag(el, "isflipped"):
            # A flipped cone's shoulder (its "aft" shoulder) points forward from its base.
            self._shoulder(node, "aft", node.x_m, override, forward=True)
        else:
            self._shoulder(node, "aft", node.aft_m, override)

    def _shoulder(self, node: Placed, side: str, station: float, override: float | None,
                  forward: bool | None = None) -> None:
        el, where = node.element, node.path
        length = number(el, f"{side}shoulderlength", 0.0, where)
        r = number(el, f"{side}shoulderradius", 0.0, where)
        if not length or not r or isinstance(length, Auto) or isinstance(r, Auto):
            return
        t = number(el, f"{side}shoulderthickness", 0.0, where)
        # OpenRocket (Transition.calculateProperties) counts a shoulder longer than 1 mm
        # (MINFEATURE) as a ring from its radius to max(radius - thickness, 0), and its cap as a disc
        # of that inner radius and the thickness: a zero thickness is a shoulder without mass (the
        # tube-fin-rocket's nose shoulder), not a solid plug.
        if isinstance(t, Filled):
            t = r
        if length <= _MIN_FEATURE_M or isinstance(t, Auto) or not t or t <= 0:
            return
        forward = side == "fore" if forward is None else forward
        x = station - length if forward else station
        # A mass override of the component covers its shoulders (OpenRocket counts them as part of it).
        fill = {"mass_kg": 0.0} if override is not None else _fill(el, where, None)
        comp = {"name": f"{node.name} {side} shoulder", "shape": "tube", "position_m": x, "length_m": length,
                "outer_diameter_m": 2 * r}
        if t and not isinstance(t, Auto) and t < r:
            comp["wall_m"] = t
        else:
            comp["shape"] = "bulkhead"
        self.add(node, {**comp, **fill}, f"{side} shoulder")
        if flag(el, f"{side}shouldercapped") and t and not isinstance(t, Auto) and t < r:
            cap_x = x + length - t if side == "aft" else x
            self.add(node, {"name": f"{node.name} {side} shoulder cap", "shape": "bulkhead", "position_m": cap_x,
                            "length_m": t, "outer_diameter_m": 2 * (r - t), **fill}, f"{side} shoulder cap")

    def _bodytube(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        r = _outer_radius(node)
        if r is None:
            from sdps.errors import FileFormatError

            raise FileFormatError(f"{where}: an automatic radius with no neighbour to take it from")
        comp = {"name": node.name, "shape": "tube", "position_m": node.x_m, "length_m": node.length_m,
                "outer_diameter_m": 2 * r}
        t = number(el, "thickness", 0.0, where)
        if t and not isinstance(t, Auto) and t < r:
            comp["wall_m"] = t
        else:
            comp["shape"] = "bulkhead"
        if node.length_m <= 0 or r <= 0:
            # A phantom tube (OpenRocket's zero-length or zero-radius body, e.g. a pod that only carries
            # fins): no shape of its own; its children are placed on it.
            self.out.notes.append(f"{where}: a phantom body tube (length {node.length_m:g} m, radius {r:g} m): "
                                  "left out, its children kept")
            return
        comp.update(_fill(el, where, override))
        if comp["shape"] == "tube":
            comp.update(_finish(el))  # a solid rod (sdps's bulkhead) takes no finish: the default roughness
        self.add(node, comp)
        self._motor_mount(node)

    def _transition(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        r0, r1 = _end_radius(node, "fore"), _end_radius(node, "aft")
        if r0 is None or r1 is None:
            from sdps.errors import FileFormatError

            raise FileFormatError(f"{where}: an automatic radius with no neighbour to take it from")
        shape = text(el, "shape", "conical")
        if shape != "conical":
            self.out.notes.append(f"{where}: transition shape {shape!r} flown as a conical transition")
        comp = {"name": node.name, "shape": "transition", "position_m": node.x_m, "length_m": node.length_m,
                "fore_diameter_m": 2 * r0, "aft_diameter_m": 2 * r1}
        t = number(el, "thickness", None, where)
        filled = flag(el, "filled") or isinstance(t, Filled) or (
            t is not None and not isinstance(t, Auto) and t >= max(r0, r1))
        if not filled and t is not None and not isinstance(t, Auto):
            comp["wall_m"] = t
        comp.update(_fill(el, where, override))
        comp.update(_finish(el))
        self.add(node, comp)
        self._shoulder(node, "fore", node.x_m, override)
        self._shoulder(node, "aft", node.aft_m, override)

    # -- inner components --------------------------------------------------------------------------
    def _innertube(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        # A coupler's automatic radius fills its parent tube (TubeCoupler: outer radius = the parent's inner).
        r = _outer_radius(node)
        if r is None:
            from sdps.errors import FileFormatError

            raise FileFormatError(f"{where}: <outerradius> missing (expected a number)")
        t = number(el, "thickness", 0.0, where)
        comp = {"name": node.name, "shape": "tube", "position_m": node.x_m, "length_m": node.length_m,
                "outer_diameter_m": 2 * r, **_radial_offsets(el, where)}
        if t == 0.0:
            # OpenRocket's ring from r to r - t: a zero thickness has no volume, so no mass (not a
            # solid plug: three-stage-low-power-rocket's interstage couplers).
            comp["wall_m"] = min(1e-4, 0.5 * r)
            comp.update(_fill(el, where, override) if override is not None else {"mass_kg": 0.0})
        else:
            if t and not isinstance(t, Auto) and t < r:
                comp["wall_m"] = t
            else:
                comp["shape"] = "bulkhead"
            comp.update(_fill(el, where, override))
        cluster = text(el, "clusterconfiguration", "single") or "single"
        if cluster == "single":
            self.add(node, comp)
        else:
            # A cluster: a tube at each of the pattern's points (the motors' copies sit there too).
            points = cluster_points(cluster, r, float(number(el, "clusterscale", 1.0, where) or 1.0),
                                    float(number(el, "clusterrotation", 0.0, where) or 0.0), where)
            base_y, base_z = comp.pop("offset_y_m", 0.0), comp.pop("offset_z_m", 0.0)
            share = _per_instance(comp, len(points))
            for i, (y, z) in enumerate(points):
                self._add_one(node, {**share, "name": f"{comp['name']} {i + 1}", "offset_y_m": base_y + y,
                                     "offset_z_m": base_z + z})
        self._motor_mount(node)

    def _motor_mount(self, node: Placed) -> None:
        """A motor mount: of the main body, of a parallel stage, or of a pod (its motor flies in each pod)."""
        if node.element.find("motormount") is None:
            return
        if self.parallel is not None:
            self.out.parallel_stages[-1]["mounts"].append(node)
        elif self.pod is None:
            self.out.motor_mounts.append(node)
        else:
            self.out.motor_mounts.append(node)
        if self.pod is not None:
            pod = next(p for p in self.out.pods if p["name"] == self.pod)
            self.out.pod_mounts.append((node, pod))

    _tubecoupler = _innertube

    def _centeringring(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        ro = radius(el, "outerradius", where, _inner_radius(node.parent))
        ri = radius(el, "innerradius", where, self._inner_tube_radius(node))
        if ro is None:
            from sdps.errors import FileFormatError

            raise FileFormatError(f"{where}: an automatic outer radius inside a {node.parent.tag}")
        comp = {"name": node.name, "shape": "tube" if ri and ri > 0 else "bulkhead", "position_m": node.x_m,
                "length_m": node.length_m, "outer_diameter_m": 2 * ro, **_radial_offsets(el, where)}
        if ri and ri > 0:
            comp["inner_diameter_m"] = 2 * ri
        comp.update(_fill(el, where, override))
        self._instances(node, comp)

    def _inner_tube_radius(self, node: Placed) -> float:
        """OpenRocket's automatic inner radius of a centering ring: the largest inner tube that
        overlaps it axially (``CenteringRing.getInnerRadius``), else 0."""
        best = 0.0
        for s in node.parent.children if node.parent else []:
            if s.tag == "innertube" and s.x_m < node.aft_m and s.aft_m > node.x_m:
                r = radius(s.element, "outerradius", s.path)
                if r is not None:
                    best = max(best, r)
        return best

    def _bulkhead(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        ro = radius(el, "outerradius", where, _inner_radius(node.parent))
        comp = {"name": node.name, "shape": "bulkhead", "position_m": node.x_m, "length_m": node.length_m,
                "outer_diameter_m": 2 * ro, **_radial_offsets(el, where)}
        comp.update(_fill(el, where, override))
        self._instances(node, comp)

    def _engineblock(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        ro = radius(el, "outerradius", where, _inner_radius(node.parent))
        t = number(el, "thickness", 0.0, where)
        comp = {"name": node.name, "shape": "tube", "position_m": node.x_m, "length_m": node.length_m,
                "outer_diameter_m": 2 * ro}
        if t and not isinstance(t, Auto) and t < ro:
            comp["wall_m"] = t
        else:
            comp["shape"] = "bulkhead"
        comp.update(_fill(el, where, override))
        self.add(node, comp)

    def _instances(self, node: Placed, comp: dict) -> None:
        """A component with ``instancecount`` copies ``instanceseparation`` apart."""
        el = node.element
        count = xml_count(el, "instancecount", 1, node.path)
        sep = number(el, "instanceseparation", 0.0, node.path) or 0.0
        comp = _per_instance(comp, count)
        for i in range(max(count, 1)):
            c = dict(comp)
            c["position_m"] = comp["position_m"] + i * float(sep)
            if count > 1:
                c["name"] = f"{comp['name']} {i + 1}"
            self.add(node, c)

    # -- masses ------------------------------------------------------------------------------------
    def _packed_point(self, node: Placed, mass_kg: float, what: str) -> None:
        el = node.element
        self.add(node, {"name": node.name, "shape": "point_mass", "position_m": node.x_m + node.length_m / 2,
                        "mass_kg": mass_kg, **_radial_offsets(el, node.path)}, what)

    def _masscomponent(self, node: Placed, override: float | None) -> None:
        m = override if override is not None else required(node.element, "mass", node.path)
        self._packed_point(node, m, "mass component")

    def _shockcord(self, node: Placed, override: float | None) -> None:
        if override is None:
            kind, density, _ = material_density(node.element) or ("line", 0.0, "")
            override = required(node.element, "cordlength", node.path) * density
        self._packed_point(node, override, "shock cord")

    def _parachute(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        d = required(el, "diameter", where)
        if override is None:
            _, surface, _ = material_density(el) or ("surface", 0.0, "")
            _, line, _ = material_density(el, "linematerial") or ("line", 0.0, "")
            lines = float(number(el, "linecount", 0.0, where) or 0) * float(number(el, "linelength", 0.0, where) or 0)
            override = math.pi * d * d / 4 * surface + lines * line
        packed_r = number(el, "packedradius", 0.0, where)
        packed_d = 2 * packed_r if packed_r and not isinstance(packed_r, Auto) else 0.5 * d
        self.add(node, {"name": node.name, "shape": "parachute", "position_m": node.x_m,
                        "length_m": max(node.length_m, 1e-3), "outer_diameter_m": packed_d,
                        "mass_kg": max(override, 1e-9), "canopy_diameter_m": d}, "packed parachute")
        cd = number(el, "cd", AUTO, where)
        chute = {"name": self.out.components[-1]["name"], "diameter_m": d,
                 "cd": PARACHUTE_DEFAULT_CD if isinstance(cd, Auto) else cd}
        chute["_event"] = (text(el, "deployevent", "ejection"), float(number(el, "deployaltitude", 0.0, where) or 0),
                           float(number(el, "deploydelay", 0.0, where) or 0), where)
        chute["_element"] = el  # per-configuration deployment (conditions.recovery_section)
        if self.parallel is not None:
            chute["_stage"] = self.parallel
        self.out.parachutes.append(chute)

    def _streamer(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        length = required(el, "striplength", where)
        width = required(el, "stripwidth", where)
        if override is None:
            _, surface, _ = material_density(el) or ("surface", 0.0, "")
            override = length * width * surface
        self._packed_point(node, override, "packed streamer")
        cd = number(el, "cd", AUTO, where)
        # OpenRocket's automatic streamer CD (StreamerCalc / Streamer.getComponentCD): 0.034 (L + W) / L
        # on the strip area, after the streamer study it cites (Kidwell); a given CD is on the same area.
        cd_value = 0.034 * (length + width) / length if isinstance(cd, Auto) else cd
        chute = {"name": self.out.components[-1]["name"], "cds_m2": cd_value * length * width}
        chute["_event"] = (text(el, "deployevent", "ejection"), float(number(el, "deployaltitude", 0.0, where) or 0),
                           float(number(el, "deploydelay", 0.0, where) or 0), where)
        chute["_element"] = el  # per-configuration deployment (conditions.recovery_section)
        if self.parallel is not None:
            chute["_stage"] = self.parallel
        self.out.parachutes.append(chute)

    # -- fins and protuberances --------------------------------------------------------------------
    def _fin_common(self, node: Placed, override: float | None) -> dict:
        el, where = node.element, node.path
        body_r = _outer_radius(node.parent) or 0.0
        comp = {"name": node.name, "position_m": node.x_m, "count": xml_count(el, "fincount", 3, where),
                "thickness_m": required(el, "thickness", where), "body_diameter_m": 2 * body_r}
        rot = number(el, "rotation", None, where)
        if rot is None:
            rot = number(el, "angleoffset", 0.0, where)
        if rot:
            comp["roll_deg"] = float(rot)
        cs = text(el, "crosssection")
        if cs in ("square", "rounded", "airfoil"):
            comp["cross_section"] = cs
        cant = float(number(el, "cant", 0.0, where) or 0.0)
        fillet = float(number(el, "filletradius", 0.0, where) or 0.0)
        if cant:
            comp["cant_deg"] = cant
        if fillet:
            comp["fillet_radius_m"] = fillet
        comp.update(_fill(el, where, override))
        comp.update(_finish(el))
        return comp

    def _fin_tabs(self, node: Placed, fins: dict, override: float | None) -> None:
        """The fin tabs, one plate per fin inside the body (OpenRocket counts them in the fin set's mass and
        CG, FinSet.calculateCM; the air does not see them). A tab is the rectangle ``tablength`` along the
        root by ``tabheight`` below the body surface, full fin thickness (the cross-section factor applies to
        the exposed fin only), placed along the root chord by ``<tabposition relativeto=...>``: top/front
        (from the leading edge), middle/center (centre on the root's centre) or bottom/end (from the
        trailing edge)."""
        el, where = node.element, node.path
        length = number(el, "tablength", 0.0, where)
        height = number(el, "tabheight", 0.0, where)
        if override is not None or isinstance(length, Auto) or isinstance(height, Auto) or not length or not height:
            return
        # OpenRocket ignores tabs below 1e-8 m^2 (FinSet.isTabTrivial) and clamps the height to the body radius.
        body_r = 0.5 * fins["body_diameter_m"]
        height = min(height, body_r) if body_r > 0 else height
        if length * height < 1e-8 or height <= 0:
            return
        root = node.length_m
        method, offset = "middle", 0.0
        for tp in el.findall("tabposition"):
            rel = (tp.get("relativeto") or "").lower()
            if rel in _TAB_METHODS:
                method = _TAB_METHODS[rel]
                offset = float(number(tp, ".", 0.0, where) or 0.0) if tp.text else 0.0
                break
        front = {"top": offset, "middle": 0.5 * (root - length) + offset, "bottom": root - length + offset}[method]
        if node.parent is not None and node.parent.tag != "bodytube":
            self.out.notes.append(f"{where}: the fin tabs are taken as rectangles below a cylinder of the body's "
                                  "radius at the fins (the parent is not a body tube)")
        radial_centre = body_r - 0.5 * height
        count = fins["count"]
        fill = {k: fins[k] for k in ("density_kg_m3", "material", "mass_kg") if k in fins}
        for i in range(count):
            phi = fins.get("roll_deg", 0.0) + 360.0 * i / count
            self.add(node, {"name": f"{node.name} tab {i + 1}", "shape": "plate", "normal": "z",
                            "position_m": node.x_m + front, "width_m": length, "height_m": height,
                            "thickness_m": fins["thickness_m"], "roll_deg": phi,
                            "offset_y_m": radial_centre * math.cos(math.radians(phi)),
                            "offset_z_m": radial_centre * math.sin(math.radians(phi)), **fill}, "fin tab")

    def _trapezoidfinset(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        comp = self._fin_common(node, override)
        comp.update({"shape": "trapezoidal_fins", "root_chord_m": required(el, "rootchord", where),
                     "tip_chord_m": required(el, "tipchord", where), "span_m": required(el, "height", where),
                     "sweep_m": required(el, "sweeplength", where)})
        self.add(node, comp)
        self._fin_tabs(node, comp, override)

    def _ellipticalfinset(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        comp = self._fin_common(node, override)
        comp.update({"shape": "elliptical_fins", "root_chord_m": required(el, "rootchord", where),
                     "span_m": required(el, "height", where)})
        self.add(node, comp)
        self._fin_tabs(node, comp, override)

    def _freeformfinset(self, node: Placed, override: float | None) -> None:
        el = node.element
        # OpenRocket's points run from the root leading edge [0, 0] round the outline to the root
        # trailing edge; x aft, y outward: the free-form fins' points_m as they are.
        points = [[float(p.get("x", "0")), float(p.get("y", "0"))] for p in el.iter("point")]
        if len(points) >= 2 and points[-1][0] > 0 and points[-1][1] != 0.0:
            # A root that follows a nose or transition (its trailing edge off y = 0): heights are taken
            # above the straight root line, so the fin's exposed outline stands on a cylinder.
            x_end, y_end = points[-1]
            points = [[x, y - y_end * x / x_end] for x, y in points]
            points[-1][1] = 0.0
            self.out.notes.append(f"{node.path}: the fin root follows a curved body; flown on a straight root "
                              "(heights above the line from its leading to its trailing edge)")
        comp = self._fin_common(node, override)
        comp.update({"shape": "freeform_fins", "points_m": points})
        self.add(node, comp)
        self._fin_tabs(node, comp, override)

    def _tubefinset(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        body_r = _outer_radius(node.parent) or 0.0
        n = xml_count(el, "fincount", 6, where)
        r = radius(el, "radius", where)
        if r is None:
            # OpenRocket's automatic tube-fin radius (TubeFinSet.getOuterRadius): the tubes touch
            # their neighbours around the body: r = R sin(pi/N) / (1 - sin(pi/N)).
            s = math.sin(math.pi / n)
            r = body_r * s / (1 - s) if n > 2 else body_r
        comp = {"name": node.name, "shape": "tube_fins", "position_m": node.x_m, "count": n,
                "length_m": node.length_m, "outer_diameter_m": 2 * r,
                "wall_m": required(el, "thickness", where), "body_diameter_m": 2 * body_r}
        rot = number(el, "rotation", None, where)
        if rot:
            comp["roll_deg"] = float(rot)
        comp.update(_fill(el, where, override))
        comp.update(_finish(el))
        self.add(node, comp)

    def _launchlug(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        r = required(el, "radius", where)
        t = float(number(el, "thickness", 0.0, where) or 0.0)
        body_r = _outer_radius(node.parent) or 0.0
        phi = float(number(el, "radialdirection", number(el, "angleoffset", 0.0, where), where) or 0.0)
        comp = {"name": node.name, "shape": "launch_lug", "position_m": node.x_m, "length_m": node.length_m,
                "outer_diameter_m": 2 * r, "inner_diameter_m": 2 * max(r - t, 0.0), "body_diameter_m": 2 * body_r,
                "radial_direction_deg": phi, **_fill(el, where, override), **_finish(el)}
        self._instances(node, comp)

    def _railbutton(self, node: Placed, override: float | None) -> None:
        el, where = node.element, node.path
        d_out = required(el, "outerdiameter", where)
        body_r = _outer_radius(node.parent) or 0.0
        comp = {"name": node.name, "shape": "rail_button", "outer_diameter_m": d_out,
                "inner_diameter_m": float(number(el, "innerdiameter", 0.0, where) or 0.0),
                "height_m": float(number(el, "height", 0.0, where) or 0.0),
                "base_height_m": float(number(el, "baseheight", 0.0, where) or 0.0),
                "flange_height_m": float(number(el, "flangeheight", 0.0, where) or 0.0),
                "body_diameter_m": 2 * body_r,
                "radial_direction_deg": float(number(el, "angleoffset", 0.0, where) or 0.0),
                **_fill(el, where, override)}
        count = xml_count(el, "instancecount", 1, node.path)
        sep = float(number(el, "instanceseparation", 0.0, where) or 0.0)
        comp = _per_instance(comp, count)
        for i in range(max(count, 1)):
            # OpenRocket places a button by its fore edge; the component's station is its axis.
            axis = node.x_m + i * sep + d_out / 2
            name = f"{node.name} {i + 1}" if count > 1 else node.name
            self.add(node, {**comp, "name": name, "position_m": axis})

    def _stage(self, node: Placed, override: float | None) -> None:
        pass

    def _podset(self, node: Placed, override: float | None) -> None:
        """A pod set (and, for now, a parallel stage): ``[[vehicle.pods]]`` of ``instancecount`` pods on the
        ring OpenRocket's radius method gives (``RadiusMethod``: ``free`` the offset from the parent's axis,
        ``relative`` the offset plus the parent body tube's radius and the pod's own largest radius,
        ``surface`` those two radii, ``coaxial`` on the axis), the first at ``angleoffset``."""
        el, where = node.element, node.path
        if self.pod is not None:
            self.out.notes.append(f"{where}: a pod set inside pod set {self.pod!r} is not flown by sdps "
                                  "(left out with everything in it)")
            node.children = []
            return
        if not node.children:
            return
        count = xml_count(el, "instancecount", 1, where)
        offset_el = el.find("radiusoffset")
        method = (offset_el.get("method", "free") if offset_el is not None else "free").lower()
        offset = float(number(el, "radiusoffset", 0.0, where) or 0.0)
        parent_r = (_outer_radius(node.parent) or 0.0) if node.parent is not None and node.parent.tag == "bodytube" \
            else 0.0
        own_r = max([_pod_child_radius(c) for c in node.children] + [0.0])
        radius_m = {"free": offset, "relative": offset + parent_r + own_r, "surface": parent_r + own_r,
                    "coaxial": 0.0}.get(method)
        if radius_m is None:
            from sdps.errors import FileFormatError

            raise FileFormatError(f"{where}: radius method {method!r}; expected free, relative, surface or coaxial")
        angle = float(number(el, "angleoffset", 0.0, where) or 0.0)
        self.out.pods.append({"name": self.pod_names(node.name), "count": max(count, 1),
                              "radial_offset_m": max(radius_m, 0.0), "angle_deg": angle})
        if node.tag == "parallelstage" and self.parallel is not None:
            self.out.notes.append(f"{where}: a parallel stage inside parallel stage {self.parallel!r}: flown as a "
                                  "pod set of it that separates with it")

    _parallelstage = _podset


def _profile_radius(shape: str, param: float | None, xi: float, radius_m: float) -> float:
    """OpenRocket's nose profiles (``Transition.Shape``) at xi = x/L from the tip: conical R xi, ellipsoid
    R sqrt(xi (2 - xi)), tangent ogive, power series R xi^n, parabolic series R (2 xi - K xi^2)/(2 - K), Haack
    series R/sqrt(pi) sqrt(theta - sin(2 theta)/2 + C sin^3 theta) with theta = acos(1 - 2 xi)."""
    big_r = radius_m
    if shape == "conical":
        return big_r * xi
    if shape == "ellipsoid":
        return big_r * math.sqrt(max(xi * (2 - xi), 0.0))
    if shape == "power":
        return big_r * xi ** (0.5 if param is None else param)
    if shape == "parabolic":
        k = 1.0 if param is None else param
        return big_r * (2 * xi - k * xi * xi) / (2 - k)
    if shape == "haack":
        c = 0.0 if param is None else param
        theta = math.acos(1 - 2 * xi)
        return big_r / math.sqrt(math.pi) * math.sqrt(max(theta - math.sin(2 * theta) / 2
                                                          + c * math.sin(theta) ** 3, 0.0))
    return xi  # ogive: the caller scales (see _reversed_profile_mass)


def _reversed_profile_mass(shape: str, param: float | None, length_m: float, radius_m: float,
                           wall_m: float | None, fill: dict) -> dict:
    """Mass, CG (from the tip) and inertia [Ixx, Iyy, Izz] about the CG of a nose profile of length L and
    base radius R, solid or a shell of ``wall_m`` (midpoint rule on 2000 slices: the solid's volume
    pi r^2 dx, the shell's 2 pi r t ds; slices as discs and rings, their own pitch inertia included). ``fill``:
    ``density_kg_m3`` or an override ``mass_kg`` that keeps the distribution."""
    n, big_l = 2000, length_m
    rho_l = (radius_m ** 2 + big_l ** 2) / (2 * radius_m)

    def r_at(x: float) -> float:
        if shape not in ("conical", "ellipsoid", "power", "parabolic", "haack"):
            u = big_l - x  # tangent ogive
            return max(math.sqrt(max(rho_l * rho_l - u * u, 0.0)) - (rho_l - radius_m), 0.0)
        return _profile_radius(shape, param, x / big_l, radius_m)

    dx = big_l / n
    slices = []
    for i in range(n):
        x = (i + 0.5) * dx
        r = r_at(x)
        if wall_m is None:
            dm = math.pi * r * r * dx
            own_x, own_y = 0.5 * r * r * dm, (r * r / 4 + dx * dx / 12) * dm
        else:
            dr = r_at(min(x + 0.5 * dx, big_l)) - r_at(max(x - 0.5 * dx, 0.0))
            dm = 2 * math.pi * r * wall_m * math.hypot(dx, dr)
            own_x, own_y = r * r * dm, (r * r / 2 + dx * dx / 12) * dm
        slices.append((x, dm, own_x, own_y))
    volume = sum(s[1] for s in slices)
    scale = fill["mass_kg"] / volume if "mass_kg" in fill else fill.get("density_kg_m3", 0.0)
    mass = scale * volume
    xc = sum(s[0] * s[1] for s in slices) / volume
    ixx = scale * sum(s[2] for s in slices)
    iyy = scale * sum(s[3] + s[1] * (s[0] - xc) ** 2 for s in slices)
    return {"mass_kg": mass, "from_tip_m": xc, "inertia_kg_m2": [ixx, iyy, iyy]}


def _pod_child_radius(node: Placed) -> float:
    """A pod child's largest outer radius (OpenRocket's ``ComponentAssembly.getBoundingRadius``: body tubes,
    and transitions and nose cones by their larger end)."""
    if node.tag == "bodytube":
        return _outer_radius(node) or 0.0
    if node.tag in ("nosecone", "transition"):
        return max(_end_radius(node, "fore") or 0.0, _end_radius(node, "aft") or 0.0)
    return 0.0


#: OpenRocket's tab position references (``<tabposition relativeto=...>``, legacy and current names).
_TAB_METHODS = {"front": "top", "top": "top", "center": "middle", "middle": "middle", "end": "bottom",
                "bottom": "bottom"}

#: Components the air does not see (no drag override applies to them).
_NOT_OUTER = {"point_mass", "parachute", "bulkhead", "fuel_grain", "oxidizer_tank", "plate"}
