"""The repository's study scripts (scripts/*.py), imported by path so the suite reuses their logic."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType


def load_script(root: Path, name: str) -> ModuleType:
    """scripts/<name>.py of the checkout as a module (registered under ``sdps_script_<name>``)."""
    key = f"sdps_script_{name}"
    if key in sys.modules:
        return sys.modules[key]
    spec = importlib.util.spec_from_file_location(key, root / "scripts" / f"{name}.py")
    if spec is None or spec.loader is None:
        raise ImportError(f"scripts/{name}.py cannot be loaded")
    module = importlib.util.module_from_spec(spec)
    sys.modules[key] = module  # dataclasses resolve their module by name
    spec.loader.exec_module(module)
    return module
