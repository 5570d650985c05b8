"""An imported case as a readable TOML file: a header naming the design, the simulation
and every note of the conversion, and beside each component the OpenRocket component it
came from (written with tomlkit, which keeps comments)."""

from __future__ import annotations

import tomlkit


def _clean(value):
    """Floats rounded to 12 significant digits (OpenRocket stores doubles such as 0.11800000000000001)."""
    if isinstance(value, float):
        return float(f"{value:.12g}")
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def case_to_toml(imported) -> str:
    case = _clean(imported.case)
    doc = tomlkit.document()
    doc.add(tomlkit.comment(f"Imported from the OpenRocket design {imported.design}"))
    if imported.simulation:
        doc.add(tomlkit.comment(f"with the launch conditions of its simulation {imported.simulation!r}"))
    if imported.motor:
        doc.add(tomlkit.comment(f"motor: {imported.motor}"))
    if imported.notes:
        doc.add(tomlkit.comment("What the conversion could not map exactly:"))
        for note in imported.notes:
            doc.add(tomlkit.comment(f"  - {note}"))
    doc.add(tomlkit.nl())
    for key, value in case.items():
        if key == "vehicle":
            continue
        doc.add(key, value)
    vehicle = tomlkit.table()
    for key, value in case["vehicle"].items():
        if key != "components":
            vehicle.add(key, value)
    components = tomlkit.aot()
    for comp, source in zip(case["vehicle"]["components"], imported.sources):
        table = tomlkit.table()
        table.comment(f"OpenRocket: {source}")
        for k, v in comp.items():
            table.add(k, v)
        components.append(table)
    vehicle.add("components", components)
    doc.add("vehicle", vehicle)
    return tomlkit.dumps(doc)
