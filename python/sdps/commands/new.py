"""``sdps new NAME [--motor DESIGNATION] [-o FILE]``: a commented starting case that flies as written.

The vehicle is sized around the motor (``sdps.new_case``: body, nose, fins, motor mount, rings,
payload, parachute, rail guides), its fins grown until it is stable at rail exit and its rail
lengthened until it leaves at 15 m/s; the file has a ``[montecarlo]`` section ready for
``sdps montecarlo``.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

from sdps.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("new", help="write a commented starting case around a motor of the database")
    p.add_argument("name", help="the rocket's name (the file is NAME.toml, in lower case with dashes)")
    p.add_argument("--motor", default=None,
                   help="a motor of the database, e.g. 'AeroTech J570W' (default AeroTech H128W; "
                        "sdps motors search TEXT lists them)")
    p.add_argument("-o", "--output", default=None, help="the case file to write (default NAME.toml)")
    p.add_argument("--force", action="store_true", help="replace the file when it exists")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from sdps.new_case import new_case

    slug = re.sub(r"[^A-Za-z0-9]+", "-", args.name).strip("-").lower() or "rocket"
    out = Path(args.output) if args.output else Path(f"{slug}.toml")
    if out.exists() and not args.force:
        raise InputError(f"sdps new: {out} exists; give another -o FILE or --force to replace it")
    text, summary = new_case(args.name, args.motor)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(f"wrote {out}: apogee {summary['apogee_agl_m']:.0f} m AGL, max Mach {summary['max_mach']:.2f}, "
          f"{summary['rail_exit_speed_m_s']:.1f} m/s off the rail, static margin "
          f"{summary['static_margin_at_rail_exit_cal']:.2f} cal at rail exit, landing at "
          f"{summary['impact_speed_m_s']:.1f} m/s")
    print(f"run it: sdps run {out}")
    return 0
