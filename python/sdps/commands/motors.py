"""``sdps motors search TEXT`` and ``sdps motors show NAME``: the motor database.

The database is OpenRocket's bundled thrust curves shipped with sdps (``sdps/data/motors``,
1,452 motors, with their own licence note) and any folder in ``$SDPS_MOTOR_DIR`` with an
``index.csv`` in the same layout. An OpenRocket design finds its motor there by digest
(``sdps import``); a case names the curve file the search shows.
"""

from __future__ import annotations

import argparse
import re

from sdps.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("motors", help="search the motor database, or show one motor")
    actions = p.add_subparsers(dest="action", required=True)
    s = actions.add_parser("search", help="motors whose manufacturer, designation or common name contain TEXT")
    s.add_argument("text", help="e.g. J570, 'AeroTech H', 'Cesaroni 1400'")
    s.add_argument("--limit", type=int, default=40, help="at most this many rows (default 40)")
    s.set_defaults(func=search)
    w = actions.add_parser("show", help="one motor: data, masses, curve file and its points")
    w.add_argument("name", help="'MANUFACTURER DESIGNATION' (e.g. 'AeroTech H128W') or the file name that "
                                "search lists (AeroTech_J570W_2)")
    w.set_defaults(func=show)


def _norm(s: str) -> str:
    return re.sub(r"[^0-9a-z]", "", s.lower())


def _entries():
    from sdps.openrocket.motors import _index, motor_dirs

    dirs = motor_dirs()
    if not dirs:
        raise InputError("motor database: no folder with an index.csv (the package's sdps/data/motors is missing)")
    return [e for d in dirs for e in _index(d)]


def matches(text: str) -> list:
    """Every entry whose manufacturer + designation (or common name) contains each word of ``text``."""
    words = [_norm(w) for w in text.split() if _norm(w)]
    if not words:
        raise InputError(f"motors search {text!r}: expected some letters or digits to look for")
    out = []
    for e in _entries():
        hay = _norm(e.manufacturer) + " " + _norm(e.designation) + " " + _norm(e.common_name)
        if all(w in hay for w in words):
            out.append(e)
    return out


def find(name: str):
    """The entry named 'MANUFACTURER DESIGNATION' or MANUFACTURER_DESIGNATION (designation alone if unique)."""
    want = _norm(name)
    by_file = [e for e in _entries() if _norm(e.path.stem) == want]
    if len(by_file) == 1:
        return by_file[0]
    exact = [e for e in _entries() if want in (_norm(e.manufacturer + e.designation), _norm(e.designation))]
    if len(exact) == 1 or (exact and all(e.digest == exact[0].digest for e in exact)):
        return exact[0]
    if len(exact) > 1:
        names = ", ".join(e.path.stem for e in exact[:6])
        raise InputError(f"motor {name!r}: {len(exact)} curves match; name one by its file: {names}")
    # Every word found ("Cesaroni 4895L1395" for Cesaroni Technology Inc. 4895L1395-P): one motor only.
    close = matches(name)
    if close and all(e.digest == close[0].digest for e in close):
        return close[0]
    hint = f"; did you mean {', '.join(e.path.stem for e in close[:5])}?" if close else ""
    raise InputError(f"motor {name!r}: no such motor in the database{hint}")


def search(args: argparse.Namespace) -> int:
    rows = matches(args.text)
    if not rows:
        print(f"no motor matches {args.text!r}")
        return 0
    print(f"{'motor (file)':<34} {'d mm':>5} {'l mm':>5} {'I N s':>8} {'F avg N':>8} {'t s':>6} {'m kg':>7}")
    for e in rows[: args.limit]:
        impulse = e.total_impulse_ns
        print(f"{e.path.stem[:34]:<34} {e.diameter_m * 1000:5.0f} {e.length_m * 1000:5.0f} "
              f"{impulse:8.1f} {impulse / e.burn_time_s if e.burn_time_s else 0:8.1f} {e.burn_time_s:6.2f} "
              f"{e.total_mass_kg:7.4f}")
    if len(rows) > args.limit:
        print(f"... {len(rows) - args.limit} more (--limit)")
    return 0


def show(args: argparse.Namespace) -> int:
    from sdps.openrocket.motors import curve_info

    e = find(args.name)
    info = curve_info(e.path)
    print(f"{e.manufacturer} {e.designation} ({e.common_name})")
    print(f"  diameter {e.diameter_m * 1000:g} mm, length {e.length_m * 1000:g} mm")
    print(f"  total impulse {e.total_impulse_ns:.2f} N s, burn time {e.burn_time_s:.3f} s "
          f"(thrust above 5 % of its peak), curve ends at {info['end_time_s']:.3f} s")
    print(f"  loaded {e.total_mass_kg:.4f} kg, propellant {e.propellant_mass_kg:.4f} kg, "
          f"hardware {e.total_mass_kg - e.propellant_mass_kg:.4f} kg, CG {e.cg_x_m:.4f} m from the fore end")
    print(f"  curve file: {e.path}")
    print(f"  in a case: [motor] kind = \"curve\", designation = \"{e.path.stem}\" "
          f"(its {e.total_mass_kg - e.propellant_mass_kg:.4f} kg hardware joins the vehicle at the motor)")
    return 0
