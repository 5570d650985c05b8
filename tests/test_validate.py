"""`sdps validate`: the quick suite as `make test` runs it, its report, and the rules a case is judged by."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import sdps
from sdps.validate import registry
from sdps.validate.registry import Check, CaseResult

ROOT = Path(__file__).resolve().parent.parent


def run_cli(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sdps", *args], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **(env or {})}, timeout=600)


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("validate-quick")
    start = time.perf_counter()
    res = run_cli("validate", "--quick", "-o", str(out))
    return res, out, time.perf_counter() - start


def test_quick_suite_passes_in_under_two_minutes(quick):
    # The bar: --quick runs in CI through `make test` in under 2 minutes on the 2-core
    # development machine (measured 28 s there, with ../shared present and other builds running).
    res, out, elapsed = quick
    assert res.returncode == 0, res.stdout + res.stderr
    assert elapsed < 120.0, f"--quick took {elapsed:.0f} s"
    assert "PASS:" in res.stdout


def test_quick_report_has_every_number_of_every_case(quick):
    res, out, _ = quick
    report = json.loads((out / "report.json").read_text())
    assert report["quick"] is True and report["passed"] is True
    families = {c["family"] for c in report["cases"]}
    assert families == set(registry.FAMILIES), families          # at least one case of every family
    for c in report["cases"]:
        if c["status"] == "skip":
            # Only what needs the GPL data outside the repository may skip, with the reason.
            assert c["family"] == "openrocket" and "../shared/validation" in c["skipped"], c
            continue
        assert c["status"] == "pass", (c["name"], c["error"], [k for k in c["checks"] if k["outcome"] == "fail"])
        assert c["checks"], c["name"]
        for k in c["checks"]:
            assert k["source"] and k["justification"] and k["outcome"] in ("pass", "documented")
            assert isinstance(k["value"], float) and isinstance(k["reference"], float)
            assert k["tolerance"] >= 0
            # The stated difference is the stated value minus the reference (relative when so marked).
            d = k["value"] - k["reference"]
            if k["relative"]:
                d /= abs(k["reference"])
            assert k["difference"] == pytest.approx(d, rel=1e-12, abs=1e-300)
            if k["outcome"] == "pass":
                assert abs(k["difference"]) <= k["tolerance"]
    md = (out / "report.md").read_text()
    for c in report["cases"]:
        assert f"### {c['name']}:" in md
        for plot in c["plots"]:
            assert (out / "plots" / plot).stat().st_size > 5000, plot
            assert f"(plots/{plot})" in md


def test_measured_flights_report_their_band_and_inputs(quick):
    _, out, _ = quick
    cases = {c["name"]: c for c in json.loads((out / "report.json").read_text())["cases"]}
    defiance = cases["flight-defiance-mk4"]
    band = defiance["data"]["apogee_band"]
    assert band["p2_5_m"] < defiance["data"]["summary"]["apogee_agl_m"] < band["p97_5_m"]
    assert {u["key"] for u in defiance["data"]["uncertain_inputs"]} >= {"motor.propellant_mass_kg",
                                                                        "aerodynamics.scale.cd"}
    # The measured apogee (9,308.32 m, RocketPy PR #1156) is the reference of the apogee check.
    (apogee,) = [k for k in defiance["checks"] if k["quantity"] == "apogee AGL"]
    assert apogee["reference"] == 9308.32 and apogee["relative"]


def test_the_flight_cases_weigh_what_their_sources_state():
    # Lift-off mass of each committed case against the sum its source gives (CASE.md of each flight in
    # ../shared/validation/flights): Defiance 37.211 + 13.832 + 17 + 2.53 kg (RocketPy's notebook),
    # Bella Lui 17.227 + 1 kg dry + 1.45 kg propellant (the .eng file), NDRT 23.321 kg loaded
    # (RocketPy's test). 1 g: the masses are given to the gram.
    for name, want in (("defiance-mk4", 37.211 + 13.832 + 17.0 + 2.53), ("bella-lui-2020", 17.227 + 1.0 + 1.45),
                       ("ndrt-2020", 23.321)):
        case = ROOT / "validation" / "flights" / name / "case.toml"
        if name != "defiance-mk4":
            pytest.importorskip("xarray", reason="the weather extra (xarray) is not installed")
        history = sdps.simulate(case).history
        assert history["mass_kg"].iloc[0] == pytest.approx(want, abs=1e-3), name


def test_a_check_is_judged_on_its_stated_tolerance():
    # Absolute and relative bands, closed forms: |9.5 - 10| = 0.5 and 0.5 / 10 = 5 %.
    absolute = Check("x", 9.5, 10.0, "ref", 0.5, "why")
    assert absolute.difference == -0.5 and absolute.outcome == "pass"
    assert Check("x", 9.4, 10.0, "ref", 0.5, "why").outcome == "fail"
    relative = Check("x", 10.5, 10.0, "ref", 0.05, "why", relative=True)
    assert relative.difference == pytest.approx(0.05) and relative.outcome == "pass"
    assert Check("x", 10.6, 10.0, "ref", 0.05, "why", relative=True).outcome == "fail"
    # A known, explained difference is shown but does not fail its case; a NaN never passes.
    documented = Check("x", 20.0, 10.0, "ref", 0.05, "why", relative=True, documented=True)
    assert documented.outcome == "documented"
    assert Check("x", math.nan, 10.0, "ref", 1e9, "why").outcome == "fail"
    r = CaseResult("c", "paper", "t")
    r.checks.append(documented)
    assert r.status == "pass"
    r.check("y", 1.0, 0.0, source="s", tolerance=0.5, justification="j")
    assert r.status == "fail"
    assert r.to_dict()["checks"][0]["value"] == 20.0


def test_a_failing_case_fails_the_command(tmp_path, monkeypatch):
    from sdps import cli

    def broken(ctx, r):
        r.check("two", 1.0 + 1.0, 3.0, source="arithmetic", tolerance=0.0, justification="exact")

    def crashing(ctx, r):
        raise RuntimeError("boom")

    registry.cases()  # the families register first
    monkeypatch.setattr(registry, "_CASES", registry._CASES + [
        registry.Case("broken", "invariants", "a wrong sum", broken, False, 0.0),
        registry.Case("crashing", "invariants", "a case that raises", crashing, False, 0.0)])
    code = cli.main(["validate", "--case", "broken", "--case", "crashing", "--case", "invariant-kepler",
                     "-o", str(tmp_path)])
    assert code == 1
    report = json.loads((tmp_path / "report.json").read_text())
    status = {c["name"]: c["status"] for c in report["cases"]}
    assert status == {"broken": "fail", "crashing": "error", "invariant-kepler": "pass"}
    assert "RuntimeError: boom" in [c for c in report["cases"] if c["name"] == "crashing"][0]["error"]
    assert "**FAIL**" in (tmp_path / "report.md").read_text()


def test_cases_needing_the_shared_data_skip_with_a_message_without_it(tmp_path):
    res = run_cli("validate", "--case", "openrocket-simple-model-rocket", "--case", "nasa-atmos01", "-o",
                  str(tmp_path), "--no-plots", env={"SDPS_SHARED_VALIDATION": str(tmp_path / "absent")})
    assert res.returncode == 0, res.stdout + res.stderr
    cases = {c["name"]: c for c in json.loads((tmp_path / "report.json").read_text())["cases"]}
    assert cases["openrocket-simple-model-rocket"]["status"] == "skip"
    assert "../shared/validation/openrocket/ork is absent" in cases["openrocket-simple-model-rocket"]["skipped"]
    # The NASA comparison at 30 s needs only the committed SIM 4 rows.
    assert cases["nasa-atmos01"]["status"] == "pass"
    assert "skip  openrocket-simple-model-rocket" in res.stdout


def test_unknown_case_is_one_line_and_exit_2(tmp_path):
    res = run_cli("validate", "--case", "atmos99", "-o", str(tmp_path))
    assert res.returncode == 2
    assert res.stderr.strip().count("\n") == 0 and "atmos99" in res.stderr and "--list" in res.stderr
