"""Reading the values of OpenRocket's XML elements.

OpenRocket writes lengths in metres, masses in kg, densities in kg/m^3 (bulk),
kg/m^2 (surface) or kg/m (line), and angles in degrees in the component elements.
A dimension that OpenRocket sizes from a neighbour is written ``auto`` or
``auto 0.0125`` (the resolved value after the word, when the file has it).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from sdps.errors import FileFormatError


class Auto:
    """A dimension OpenRocket sizes automatically and whose value the file does not give."""

    def __repr__(self) -> str:
        return "auto"


AUTO = Auto()


class Filled(Auto):
    """A nose cone or transition written as solid (``<thickness>filled</thickness>``)."""

    def __repr__(self) -> str:
        return "filled"


FILLED = Filled()


def text(el: ET.Element, tag: str, default: str | None = None) -> str | None:
    value = el.findtext(tag)
    return default if value is None else value.strip()


def number(el: ET.Element, tag: str, default: float | None = None, where: str = "") -> float | Auto | None:
    """A number, ``AUTO`` for a bare ``auto``, or ``default`` when the element is absent."""
    value = el.findtext(tag)
    if value is None:
        return default
    words = value.split()
    if not words:
        return default
    if words[0] == "filled":
        return FILLED
    if words[0] == "auto":
        if len(words) == 1:
            return AUTO
        words = words[1:]
    try:
        out = float(words[-1])
    except ValueError:
        raise FileFormatError(f"{where or el.tag}.{tag} = {value.strip()!r}: expected a number") from None
    if not math.isfinite(out):
        raise FileFormatError(f"{where or el.tag}.{tag} = {value.strip()!r}: expected a finite number")
    return out


def required(el: ET.Element, tag: str, where: str) -> float:
    """A number the component must give."""
    value = number(el, tag, None, where)
    if value is None or isinstance(value, Auto):
        raise FileFormatError(f"{where}: <{tag}> missing (expected a number)")
    return value


def count(el: ET.Element, tag: str, default: int, where: str = "") -> int:
    """A whole number (a fin or instance count) of at least 1."""
    value = number(el, tag, float(default), where)
    if isinstance(value, Auto) or value is None or value < 1 or value != int(value):
        raise FileFormatError(f"{where or el.tag}.{tag} = {el.findtext(tag)!r}: expected a whole number of at least 1")
    return int(value)


def flag(el: ET.Element, tag: str) -> bool:
    return (el.findtext(tag) or "").strip().lower() == "true"


def material_density(el: ET.Element, tag: str = "material") -> tuple[str, float, str] | None:
    """(type, density, name) of a material element: type "bulk" (kg/m^3), "surface" (kg/m^2) or "line" (kg/m)."""
    m = el.find(tag)
    if m is None:
        return None
    try:
        density = float(m.get("density", "nan"))
    except ValueError:
        density = math.nan
    return m.get("type", "bulk"), density, (m.text or "").strip()
