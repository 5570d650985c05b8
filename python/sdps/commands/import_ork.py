"""``sdps import DESIGN.ork [-o CASE.toml]``: convert an OpenRocket design into a case file.

The case is readable: its header names the design, the simulation and motor taken and every
note of the conversion; each component's comment names the OpenRocket component it came from.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sdps.commands.run import add_import_options


def register(sub) -> None:
    p = sub.add_parser("import", help="convert an OpenRocket design (.ork) into an sdps case file")
    p.add_argument("design", help="the OpenRocket design (.ork: zipped or plain XML)")
    p.add_argument("-o", "--output", default=None,
                   help="the case file to write (default: print it)")
    add_import_options(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from sdps.openrocket import import_ork

    imported = import_ork(args.design, simulation=args.simulation, motor=args.motor)
    text = imported.to_toml()
    for note in imported.notes:
        print(f"sdps: note: {note}", file=sys.stderr)
    if args.output is None:
        sys.stdout.write(text)
        return 0
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(f"wrote {out} ({len(imported.case['vehicle']['components'])} components"
          f"{', ' + imported.motor if imported.motor else ''})")
    return 0
