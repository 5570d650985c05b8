"""The type stub of the Rust extension (python/sdps/_core.pyi) against the built
module: mypy's stubtest must find no difference, and does find one when the
stub is wrong."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import sdps

pytest.importorskip("mypy")

PACKAGE = Path(sdps.__file__).resolve().parent


def stubtest(cwd: Path, search_path: Path | None = None) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env.pop("MYPYPATH", None)
    if search_path is not None:
        env["MYPYPATH"] = str(search_path)
    return subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "sdps._core", "--mypy-config-file", os.devnull],
        capture_output=True, text=True, cwd=cwd, env=env,
    )


def test_package_is_typed():
    assert (PACKAGE / "py.typed").is_file()
    assert (PACKAGE / "_core.pyi").is_file()


def test_stub_matches_the_extension(tmp_path):
    out = stubtest(cwd=tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.parametrize("wrong, message", [
    # A default that differs from the extension's.
    (("threads: int = 0", "threads: int = 1"), "different from stub parameter default"),
    # A function of the extension left out.
    (("def case_schema() -> str: ...\n", ""), "case_schema is not present in stub"),
    # A parameter the extension does not have.
    (("def vehicle_report(case: Case)", "def vehicle_report(case: Case, verbose: bool)"), "verbose"),
])
def test_stubtest_finds_a_wrong_stub(tmp_path, wrong, message):
    stubs = tmp_path / "stubs" / "sdps"
    stubs.mkdir(parents=True)
    (stubs / "__init__.pyi").write_text("")
    shutil.copy(PACKAGE / "errors.py", stubs / "errors.py")
    text = (PACKAGE / "_core.pyi").read_text()
    old, new = wrong
    assert old in text
    (stubs / "_core.pyi").write_text(text.replace(old, new))
    out = stubtest(cwd=tmp_path, search_path=stubs.parent)
    assert out.returncode != 0
    assert message in out.stdout, out.stdout + out.stderr
