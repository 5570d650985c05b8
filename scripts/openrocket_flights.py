"""Flies OpenRocket's example designs through the importer and compares each stored simulation.

For every design in ../shared/validation/openrocket/ork (GPL: read at run time, never copied
here) and every stored simulation in it, the design is imported with that simulation's launch
conditions and motor configuration (`sdps.openrocket.import_ork`), flown by sdps, and compared
with OpenRocket 24.12's stored summary (`<flightdata>`): apogee, maximum speed, time to
apogee, rail-exit speed and flight time. Designs sdps cannot fly as OpenRocket does yet
(several stages, pods, clusters: see the notes) are listed but not compared.

The stored results come from a simulation with 10 % turbulence drawn from an unsaved seed
(see the validation README), so they cannot be reproduced exactly by any code: differences
below ~1 % are within that noise.

Run: .venv/bin/python scripts/openrocket_flights.py [--write docs/validation/openrocket-flights.md]
"""

from __future__ import annotations

import argparse
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "validation" / "openrocket"

#: Notes that mean the flight is not the one OpenRocket flew (not compared).
NOT_COMPARABLE = ("stages:", "pods are not flown", "cluster configuration", "motors in the configuration",
                  "not flown by sdps yet", "no motor in the selected configuration", "simulation extension")


@dataclass
class Row:
    design: str
    simulation: int
    name: str
    motor: str
    openrocket: dict
    sdps: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    comparable: bool = True
    error: str = ""


def stored(design_path: Path) -> list[tuple[str, dict]]:
    """(name, flightdata attributes) of each stored simulation, in file order."""
    from sdps.openrocket.document import read_document

    root = read_document(design_path)
    out = []
    for sim in root.iter("simulation"):
        fd = sim.find("flightdata")
        data = {k: float(v) for k, v in (fd.attrib.items() if fd is not None else []) if _is_number(v)}
        out.append((sim.findtext("name") or "", data))
    return out


def _is_number(v: str) -> bool:
    try:
        float(v)
        return True
    except ValueError:
        return False


def fly(design: str, index: int) -> Row:
    import sdps
    from sdps.openrocket import import_ork

    path = SHARED / "ork" / f"{design}.ork"
    name, ref = stored(path)[index - 1]
    row = Row(design, index, name, "", ref)
    try:
        imported = import_ork(path, simulation=index)
    except sdps.SdpsError as exc:
        row.error, row.comparable = str(exc), False
        return row
    row.motor, row.notes = imported.motor, list(imported.notes)
    row.comparable = not any(k in n for n in imported.notes for k in NOT_COMPARABLE)
    if imported.case.get("stages"):
        # Staged flights are compared stage by stage in tests/test_openrocket_staged.py.
        row.notes.append(f"stages: {len(imported.case['stages']) + 1} stages, flown staged (each stage's apogee is "
                         "compared in docs/validation/openrocket-import.md)")
        row.comparable = False
    try:
        flight = sdps.simulate(imported.case, record=False)
    except sdps.SdpsError as exc:
        row.error, row.comparable = str(exc), False
        return row
    s = flight.summary
    row.sdps = {"maxaltitude": s.get("apogee_agl_m"), "maxvelocity": s.get("max_speed_m_s"),
                "timetoapogee": s.get("apogee_time_s"), "launchrodvelocity": s.get("rail_exit_speed_m_s"),
                "flighttime": s.get("flight_time_s")}
    return row


def all_rows() -> list[Row]:
    rows = []
    for path in sorted((SHARED / "ork").glob("*.ork")):
        for i, _ in enumerate(stored(path)):
            rows.append(fly(path.stem, i + 1))
    return rows


def deviation(row: Row, key: str) -> float | None:
    a, b = row.sdps.get(key), row.openrocket.get(key)
    if a is None or b is None or b == 0:
        return None
    return a / b - 1


def table(rows: list[Row]) -> str:
    keys = [("maxaltitude", "apogee"), ("maxvelocity", "max speed"), ("timetoapogee", "time to apogee"),
            ("launchrodvelocity", "rail exit speed"), ("flighttime", "flight time")]
    lines = ["| design | # | motor | " + " | ".join(f"{label}: OpenRocket / sdps" for _, label in keys) + " |",
             "|---|---|---|" + "---|" * len(keys)]
    skipped = []
    for r in rows:
        if not r.comparable:
            why = r.error or "; ".join(n for n in r.notes if any(k in n for k in NOT_COMPARABLE))
            skipped.append(f"- `{r.design}` #{r.simulation} ({r.name}): {why}")
            continue
        cells = []
        for k, _ in keys:
            a, b = r.sdps.get(k), r.openrocket.get(k)
            d = deviation(r, k)
            cells.append("-" if a is None or b is None else f"{b:.4g} / {a:.4g} ({d:+.1%})")
        lines.append(f"| `{r.design}` | {r.simulation} | {r.motor} | " + " | ".join(cells) + " |")
    out = "\n".join(lines)
    if skipped:
        out += "\n\nNot compared (sdps does not fly these as OpenRocket does yet):\n\n" + "\n".join(skipped)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write", type=Path, help="replace the generated part of this Markdown file")
    args = p.parse_args(argv)
    if not SHARED.exists():
        print(f"{SHARED} is absent: nothing to compare", file=sys.stderr)
        return 1
    text = table(all_rows())
    if args.write:
        doc = args.write.read_text()
        start, end = "<!-- BEGIN GENERATED -->", "<!-- END GENERATED -->"
        i, j = doc.index(start) + len(start), doc.index(end)
        args.write.write_text(doc[:i] + "\n" + text + "\n" + doc[j:])
    else:
        print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
