"""OpenRocket designs (``.ork``) as sdps cases.

:func:`import_ork` reads a design and one of its stored simulations and
returns the case as a dict (what :func:`sdps.simulate` and ``sdps run`` fly)
with the notes of the conversion: every component or setting that sdps cannot
fly yet is named there, never dropped silently. :meth:`ImportedCase.to_toml`
writes a readable case whose comments name the OpenRocket component each
part came from.

The mapping (components, positions, masses and overrides) is in
:mod:`sdps.openrocket.components`; the launch conditions and the recovery
events in :mod:`sdps.openrocket.conditions`; the motor database in
:mod:`sdps.openrocket.motors`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from sdps.errors import FileFormatError
from sdps.openrocket.components import Converter
from sdps.openrocket.document import read_document
from sdps.openrocket.tree import build_tree

__all__ = ["import_ork", "ImportedCase", "OrkImportWarning"]


class OrkImportWarning(UserWarning):
    """Something of an OpenRocket design that sdps flies differently or not at all (named in the message)."""


@dataclass
class ImportedCase:
    """A design converted into an sdps case."""

    case: dict
    #: The OpenRocket component each of ``case["vehicle"]["components"]`` came from.
    sources: list[str]
    #: What the conversion could not map exactly (each names the component or setting).
    notes: list[str] = field(default_factory=list)
    design: str = ""
    simulation: str = ""
    motor: str = ""

    def to_toml(self) -> str:
        from sdps.openrocket.case_toml import case_to_toml

        return case_to_toml(self)


def import_ork(path: str | Path, simulation: int | str | None = None, motor: str | Path | None = None,
               stage: int | None = None) -> ImportedCase:
    """Converts an OpenRocket design into an sdps case.

    ``simulation``: the stored simulation whose launch conditions and motor configuration to take (1-based
    number or name; default: the first one that flies the default motor configuration, else the first).
    ``motor``: a thrust-curve file (.eng, .rse or CSV) that supplies or replaces the design's motor.
    ``stage``: None (the default) flies every axial stage (``[[stages]]``, :mod:`sdps.openrocket.stages`);
    a number flies that stage alone (0: the sustainer), the others named in the notes.
    """
    from sdps.openrocket import conditions

    path = Path(path)
    root = read_document(path)
    rocket = root.find("rocket")
    stages = build_tree(rocket)
    conv = Converter()
    notes = conv.out.notes
    staged = len(stages) > 1 and stage is None
    if staged and motor is not None:
        raise FileFormatError(f"{path}: --motor FILE with a design of {len(stages)} stages: import it "
                              "(sdps import) and give each stage's motor in the case")
    parts: list[tuple[int, int, int, int, int, int]] = []
    if staged:
        for st in stages:
            out = conv.out
            c0, m0, p0 = len(out.components), len(out.motor_mounts), len(out.parachutes)
            conv.convert(st)
            parts.append((c0, len(out.components), m0, len(out.motor_mounts), p0, len(out.parachutes)))
    else:
        stage = stage or 0
        if len(stages) > 1:
            others = ", ".join(s.name for i, s in enumerate(stages) if i != stage)
            notes.append(f"{len(stages)} stages: only {stages[stage].name!r} is flown; left out: {others}")
        conv.convert(stages[stage])
    imported = conv.out
    sim = conditions.select_simulation(root, simulation, notes)
    case: dict = {"name": (rocket.findtext("name") or path.stem) + (f" ({sim.name})" if sim is not None else "")}
    case.update(conditions.launch_and_environment(sim, notes))
    body = [c for c in imported.components if c["name"] in imported.outer_body]
    if not body:
        raise FileFormatError(f"{path}: stage {stages[stage].name!r} has no nose cone, body tube or transition")
    ref_d = max(max(c.get("outer_diameter_m", 0.0), c.get("fore_diameter_m", 0.0), c.get("aft_diameter_m", 0.0))
                for c in body)
    length = max(c["position_m"] + c.get("length_m", 0.0) for c in body)
    case["vehicle"] = {"reference_diameter_m": ref_d, "length_m": length, "components": imported.components}
    if imported.pods:
        case["vehicle"]["pods"] = imported.pods
    pod_of = {mount.path: pod for mount, pod in imported.pod_mounts}
    # Parallel stages (strap-on boosters) separate when the whole vehicle is flown, else ride as pods.
    parallel = imported.parallel_stages if stage is None or len(stages) == 1 else []
    for ps in imported.parallel_stages:
        if ps not in parallel:
            notes.append(f"{ps['path']}: a parallel stage, flown as a pod set that stays on (one stage is flown)")
    boosters: list[dict] = []
    if parallel:
        from sdps.openrocket.stages import parallel_stage_entry

        for ps in parallel:
            entry = parallel_stage_entry(root, ps, sim, 0.0, imported.parachutes, pod_of, notes)
            if entry is None:
                imported.motor_mounts.extend(ps["mounts"])
                for c in imported.components:
                    if c.get("stage") == ps["name"]:
                        del c["stage"]
                for p in imported.parachutes:
                    if p.get("_stage") == ps["name"]:
                        del p["_stage"]
            else:
                boosters.append(entry)
    if not staged and not parallel:
        for ps in imported.parallel_stages:
            imported.motor_mounts.extend(ps["mounts"])
            for c in imported.components:
                c.pop("stage", None)
            for p in imported.parachutes:
                p.pop("_stage", None)
    main_chutes = [p for p in imported.parachutes if "_stage" not in p]
    if staged:
        from sdps.openrocket.stages import stage_name, staged_sections

        taken: set[str] = set()
        names = [stage_name(st.name, taken) for st in stages]
        for i, (c0, c1, *_rest) in enumerate(parts[1:], start=1):
            for c in imported.components[c0:c1]:
                c.setdefault("stage", names[i])
        from sdps.openrocket.stages import clamp_to_stage_front

        clamp_to_stage_front(imported.components, names, notes)
        chutes = [[p for p in imported.parachutes[p0:p1] if "_stage" not in p] for (*_, p0, p1) in parts]
        motor_part, lower, merged = staged_sections(
            root, stages, [imported.motor_mounts[m0:m1] for (_, _, m0, m1, _, _) in parts], chutes, sim, names,
            notes, pods=pod_of)
        # A stage that never separates is part of the one above it (names[0]: the upper stage).
        def into(name: str) -> str:
            while name in merged:
                name = merged[name]
            return name
        for c in imported.components:
            if c.get("stage") in merged:
                target = into(c["stage"])
                if target == names[0]:
                    del c["stage"]
                else:
                    c["stage"] = target
        parachutes = [p for i, ps in enumerate(chutes) if into(names[i]) == names[0] for p in ps]
        if boosters:
            notes.append("parallel stages in a design of axial stages: the boosters are listed to separate first")
        case["stages"] = boosters + lower
        case["vehicle"].pop("length_m", None)
    else:
        motor_part = conditions.motor_section(root, imported.motor_mounts, sim, motor, notes, pods=pod_of)
        parachutes = main_chutes
        if boosters:
            case["stages"] = boosters
            case["vehicle"].pop("length_m", None)
    if motor_part is not None:
        case["motor"] = motor_part
    recovery = conditions.recovery_section(parachutes, case.get("motor"), notes,
                                           sim.config_id if sim is not None else None)
    motor_label = case["motor"].pop("_label", "") if "motor" in case else ""
    if "motor" in case:
        for key in ("_ejection_s", "_ignition_event", "_burn_end_s", "_delay_s"):
            case["motor"].pop(key, None)
        more = case["motor"].pop("_more", None)
        if more:
            case["motors"] = more
    if recovery:
        case["recovery"] = {"parachutes": recovery}
    case["simulation"] = conditions.simulation_section(sim)
    _apply_mass_overrides(case, imported)
    _fit_rail_guides(case, notes)
    return ImportedCase(case, imported.sources, notes, design=str(path), simulation=sim.name if sim else "",
                        motor=motor_label)


def _fit_rail_guides(case: dict, notes: list[str]) -> None:
    """The rail guides that are on the rail at the launch.

    sdps slides the vehicle until its forward guide (the fore end of the first lug or button) leaves the
    rail; a guide already above the rail's top at the launch (a staged design's upper-stage buttons over a
    short rail) does not hold it, and OpenRocket flies such a design: the guides below the top are taken,
    with a note; with none on the rail the vehicle flies off the rail's length without guides.
    """
    comps = case["vehicle"]["components"]
    rail = case["launch"]["rail"]
    guides = []
    for c in comps:
        if c["shape"] == "launch_lug":
            guides.append((c["position_m"], c["position_m"] + c["length_m"], c["name"]))
        elif c["shape"] == "rail_button":
            half = 0.5 * c.get("inner_diameter_m", 0.0)
            guides.append((c["position_m"] - half, c["position_m"] + half, c["name"]))
    if not guides:
        return
    # The vehicle's aft end as the core finds it (the furthest aft station of any component).
    def aft(c: dict) -> float:
        points = c.get("points_m") or [[0.0, 0.0]]
        return c["position_m"] + max(c.get("length_m", 0.0), c.get("root_chord_m", 0.0), max(p[0] for p in points))

    motors = [case.get("motor", {})] + [st.get("motor", {}) for st in case.get("stages", [])]
    aft_end = max([aft(c) for c in comps] + [m.get("nozzle_exit_station_m", 0.0) for m in motors])
    top = aft_end - rail["length_m"]
    guides.sort()
    if guides[0][0] > top:
        return
    on_rail = [g for g in guides if g[0] > top]
    if on_rail:
        rail["fore_guide_station_m"], rail["aft_guide_station_m"] = on_rail[0][0], max(g[1] for g in on_rail)
        above = ", ".join(g[2] for g in guides if g[0] <= top)
        notes.append(f"rail guides {above} stand above the {rail['length_m']:g} m rail at the launch: the vehicle "
                     f"is guided by {', '.join(g[2] for g in on_rail)}")


def _apply_mass_overrides(case: dict, imported) -> None:
    """OpenRocket's overrides, once the masses of the shapes are known.

    - Mass of a component with its subcomponents (``overridesubcomponentsmass``, also on a stage): the
      subtree weighs the given total with its CG and its inertia about that CG unchanged, i.e. the
      difference is a point mass at the subtree's CG (this reproduces the launch mass, CG and pitch
      inertia of OpenRocket's stored time series of dual-parachute-deployment.ork, whose stage carries
      such an override; a total below the parts' mass scales them down instead).
    - CG (``overridecg``): the mass acts at the given station; the shapes stay (for the aerodynamics)
      without mass and a point mass carries theirs at the CG.
    """
    if not imported.cg_overrides and not imported.mass_overrides:
        return
    from sdps import vehicle

    comps = imported.components

    def masses() -> dict[str, float]:
        report = vehicle.budget({**case, "motor": {"kind": "none"}, "recovery": {}})
        return {r["name"]: r["mass_kg"] for r in report["components"]}

    if imported.mass_overrides:
        report = vehicle.budget({**case, "motor": {"kind": "none"}, "recovery": {}})
        m = {r["name"]: (r["mass_kg"], r["cg_station_m"]) for r in report["components"]}
        for start, end, total_kg, node in reversed(imported.mass_overrides):
            parts = [c for c in comps[start:end] if c["shape"] not in _PROPELLANT]
            now = sum(m[c["name"]][0] for c in parts if c["name"] in m)
            if now <= 0:
                imported.notes.append(f"{node.path}: mass override {total_kg:g} kg on parts without mass: ignored")
                continue
            cg = sum(m[c["name"]][0] * m[c["name"]][1] for c in parts if c["name"] in m) / now
            if total_kg >= now:
                # The difference acts at the subtree's CG: its inertia about that CG is unchanged.
                comps.insert(end, {"name": _unique(comps, (comps[start]["name"] if node.tag != "stage" else
                                                            "stage") + "_mass_override"),
                                   "shape": "point_mass", "position_m": cg, "mass_kg": total_kg - now})
                imported.sources.insert(end, f"{node.path} (mass override {total_kg:g} kg with its subcomponents: "
                                        "the difference at their CG)")
            else:
                for c in parts:
                    for k in ("density_kg_m3", "material"):
                        c.pop(k, None)
                    c["mass_kg"] = m[c["name"]][0] * total_kg / now
                imported.notes.append(f"{node.path}: mass override {total_kg:g} kg below the parts' "
                                      f"{now:.4g} kg: their masses (and so their inertia) scaled down")
    if imported.cg_overrides:
        m = masses()
        for start, end, station, node in reversed(imported.cg_overrides):
            total = sum(m.get(c["name"], 0.0) for c in comps[start:end])
            for c in comps[start:end]:
                for k in ("density_kg_m3", "material", "mass_kg"):
                    c.pop(k, None)
                c["mass_kg"] = 0.0
            if total > 0:
                comps.insert(end, {"name": comps[start]["name"] + "_cg", "shape": "point_mass",
                                   "position_m": station, "mass_kg": total})
                imported.sources.insert(end, f"{node.path} (its mass at the overridden CG)")


_PROPELLANT = {"fuel_grain", "oxidizer_tank"}


def _unique(components: list[dict], name: str) -> str:
    names = {c["name"] for c in components}
    out, n = name, 1
    while out in names:
        n += 1
        out = f"{name}_{n}"
    return out
