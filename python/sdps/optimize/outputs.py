"""A design written as a complete case file.

The design is written into the user's own TOML (tomlkit keeps its comments and
layout): the design variables set at their key paths, the ``[optimize]``
section removed (the file is a design, not a study), and every relative file
path of the case rewritten relative to the folder the file is written to, so
that it flies from there. A case given as a dict is written from its tree.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Mapping

from sdps.optimize import keypaths

__all__ = ["write_case"]


def _strip_nulls(node: Any) -> Any:
    if isinstance(node, dict):
        return {k: _strip_nulls(v) for k, v in node.items() if v is not None}
    if isinstance(node, list):
        return [_strip_nulls(v) for v in node]
    return node


def _rebase_paths(node: Any, base_dir: Path, out_dir: Path) -> None:
    """Rewrites, in place, the strings that name an existing file relative to the case's folder."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in list(items):
        if isinstance(v, str):
            p = Path(v)
            if v and not p.is_absolute() and (base_dir / p).is_file():
                target, here = (base_dir / p).resolve(), out_dir.resolve()
                # Relative where the two folders share more than the root, else absolute.
                shared = os.path.commonpath([target, here]) != os.path.abspath(os.sep)
                node[k] = os.path.relpath(target, here) if shared else str(target)
        elif isinstance(v, (dict, list)):
            _rebase_paths(v, base_dir, out_dir)


def write_case(path: Path, source: Path | None, tree: Mapping, base_dir: str, params: Mapping[str, Any],
               header: str) -> Path:
    """Writes the case with ``params`` (key path -> value) set to ``path``."""
    import tomlkit

    path = Path(path)
    out_dir = path.parent
    if source is not None and source.suffix.lower() == ".toml":
        doc = tomlkit.parse(source.read_text())
        for key, value in params.items():
            keypaths.set_toml_value(doc, key, value.item() if hasattr(value, "item") else value)
        doc.pop("optimize", None)
    else:
        clean = _strip_nulls(json.loads(json.dumps(tree)))
        clean.pop("optimize", None)
        doc = tomlkit.document()
        doc.update(clean)
    _rebase_paths(doc, Path(base_dir), out_dir)
    text = "".join(f"# {line}\n".replace("# \n", "#\n") for line in header.splitlines()) + "\n" + tomlkit.dumps(doc)
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
    return path
