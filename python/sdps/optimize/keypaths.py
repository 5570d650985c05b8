"""Key paths into a case tree, as the Monte Carlo runner reads them.

The same rules as the core's ``montecarlo::keypath`` (crates/sdps-core/src/montecarlo/keypath.rs):
tables by key (``launch.rail.elevation_deg``), array elements by index
(``vehicle.mass.inertia_kg_m2.1``) and elements of arrays of tables by their
``name`` (``vehicle.components.fins.span_m``). Every step but the last must
exist; the last may be unset (null in the case's JSON) but must be a key of the
schema, so a typo is reported with the keys that do exist.

:func:`set_value` works on the case's JSON tree (what the core flies);
:func:`set_toml_value` on a tomlkit document, so that a design is written back
into the user's own file with its comments.
"""

from __future__ import annotations

from typing import Any

from sdps.errors import InputError

__all__ = ["resolve", "get_value", "set_value", "set_toml_value"]

Step = tuple  # ("key", name) or ("index", i)


def resolve(text: str, root: Any, field: str | None = None) -> list[Step]:
    """The steps of ``text`` in ``root``; an :class:`sdps.InputError` naming
    ``field`` (the key of the case that holds the path) when it does not resolve."""
    field = field or text

    def fail(msg: str) -> InputError:
        return InputError(f"{field} = {text!r}: {msg}", key=field, value=text, expected="a key path of the case")

    if not isinstance(text, str) or not text.strip():
        raise InputError(f"{field} = {text!r}: expected a key path of the case (\"launch.rail.elevation_deg\")",
                         key=field, value=text, expected="a key path of the case")
    steps: list[Step] = []
    node = root
    walked = ""
    parts = text.split(".")
    for i, part in enumerate(parts):
        here = f"{walked!r}" if walked else "the case"
        if not part:
            raise fail("has an empty part (two dots, or a dot at an end)")
        if isinstance(node, dict):
            if part not in node:
                raise fail(f"{here} has no key {part!r} (it has: {', '.join(sorted(node))})")
            steps.append(("key", part))
            node = node[part]
        elif isinstance(node, list):
            if part.isdigit():
                index = int(part)
                if index >= len(node):
                    raise fail(f"{here} has {len(node)} elements; index {index} is past the end")
            else:
                names = [v.get("name") for v in node if isinstance(v, dict) and isinstance(v.get("name"), str)]
                if part not in names:
                    raise fail(f"{here} has no element named {part!r} (names: {', '.join(names) or 'none'})")
                index = names.index(part) if len(names) == len(node) else next(
                    j for j, v in enumerate(node) if isinstance(v, dict) and v.get("name") == part)
            steps.append(("index", index))
            node = node[index]
        elif node is None:
            raise fail(f"{here} is not set in the case, so {part!r} cannot be set; give {here} a value first")
        else:
            raise fail(f"{here} is a single value; it has no {part!r}")
        walked = f"{walked}.{part}" if walked else part
        if i + 1 == len(parts) and isinstance(node, (dict, list)):
            raise fail(f"{walked!r} is a table or an array, not a single value; name one of its entries")
    return steps


def get_value(root: Any, steps: list[Step]) -> Any:
    node = root
    for _, s in steps:
        node = node[s]
    return node


def set_value(root: Any, steps: list[Step], value: Any) -> None:
    """Sets the value at resolved ``steps`` of a JSON tree (in place)."""
    node = root
    for _, s in steps[:-1]:
        node = node[s]
    node[steps[-1][1]] = value


def set_toml_value(doc: Any, text: str, value: Any) -> None:
    """Sets key path ``text`` in a tomlkit document, creating the tables the
    file leaves out (a key the case takes from its defaults)."""
    import tomlkit

    node = doc
    parts = text.split(".")
    for part in parts[:-1]:
        if isinstance(node, list):
            if part.isdigit():
                node = node[int(part)]
            else:
                node = next(v for v in node if isinstance(v, dict) and v.get("name") == part)
        else:
            if part not in node:
                node[part] = tomlkit.table()
            node = node[part]
    last = parts[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
