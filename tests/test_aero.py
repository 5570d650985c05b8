"""Aerodynamics from Python: `sdps aero` (estimated table and plots), flying the
written table, the out-of-table warning, bad tables, and the estimator against
OpenRocket's stored results."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

import sdps

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "validation-vehicle-geometry.toml"
SHARED = ROOT.parent / "shared" / "validation" / "openrocket"


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "sdps", *args], capture_output=True, text=True, cwd=cwd)


def case_dict(tmp_path, **aero):
    import tomllib

    case = tomllib.loads(EXAMPLE.read_text())
    case["aerodynamics"] = aero
    case["simulation"]["max_time_s"] = 60.0
    return case


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("aero")
    res = run_cli("aero", str(EXAMPLE), "-o", str(out))
    assert res.returncode == 0, res.stderr
    return out, res


def test_sdps_aero_writes_table_and_plots(written):
    out, res = written
    for name in ["aero_table.csv", "aero_cd.png", "aero_cn_alpha.png", "aero_cp.png", "static_margin.png"]:
        assert (out / name).stat().st_size > 1000, name
    assert "static margin" in res.stdout
    header = [l for l in (out / "aero_table.csv").read_text().splitlines() if not l.startswith("#")][0]
    assert header == ("mach,alpha_deg,ca_power_off,ca_power_on,cn,cn_alpha_per_rad,cp_station_m,clp,cmq,cnr,"
                      "cn_q,cy_r,cl_forcing")


def test_written_table_flies_like_the_geometry(written, tmp_path):
    # The flight with the geometry uses the estimate; the same table read back from CSV
    # (written exactly), with the damping reference the table states, must give the same flight.
    out, _ = written
    import tomllib

    geometry = tomllib.loads(EXAMPLE.read_text())["aerodynamics"]["geometry"]
    est = sdps.simulate(case_dict(tmp_path, geometry=geometry, estimate_altitude_m=5000.0), record=False)
    reference = sdps.aero.estimate(EXAMPLE).damping_reference_m
    tab = sdps.simulate(sdps.load_case(case_dict(tmp_path, table=str(out / "aero_table.csv"),
                                                 damping_reference_m=reference), base_dir=tmp_path), record=False)
    assert est.summary["max_mach"] == pytest.approx(tab.summary["max_mach"], rel=1e-12)
    assert est.summary["time_outside_aero_table_s"] == 0.0


def test_estimated_vehicle_agrees_with_the_derived_table():
    # examples/aero/validation-vehicle.csv was derived by hand (scripts/derive_validation_vehicle_aero.py)
    # from the same layout with the same Barrowman relations: at low Mach, where its cruder
    # 1/beta scaling of the fin slope and Diederich's relation coincide, CN_alpha and CP must agree.
    est = sdps.aero.estimate(EXAMPLE)
    p = est.points.set_index("mach")
    import pandas as pd

    ref = pd.read_csv(ROOT / "examples" / "aero" / "validation-vehicle.csv", comment="#").set_index("mach")
    for m in [0.0, 0.1]:
        assert p.loc[m, "cn_alpha_per_rad"] == pytest.approx(ref.loc[m, "cn_alpha_per_rad"], rel=0.01)
        assert p.loc[m, "cp_station_m"] == pytest.approx(ref.loc[m, "cp_station_m"], abs=0.01)
    # Drag: the same build-up with different friction Reynolds numbers and leading-edge models.
    for m in [0.3, 0.5, 2.0]:
        assert p.loc[m, "cd_power_off"] == pytest.approx(ref.loc[m, "cd_power_off"], rel=0.15)


def test_run_warns_when_the_flight_leaves_the_table(tmp_path):
    (tmp_path / "narrow.csv").write_text("mach,cd,cn_alpha_per_rad,cp_station_m\n0,0.45,11,3.2\n0.5,0.45,11,3.2\n")
    import json

    case = case_dict(tmp_path, table=str(tmp_path / "narrow.csv"))
    (tmp_path / "case.json").write_text(json.dumps(case))
    res = run_cli("run", str(tmp_path / "case.json"), "--no-files")
    assert res.returncode == 0, res.stderr
    assert "outside its aerodynamic table" in res.stderr


def test_bad_table_is_one_line_naming_file_row_and_column(tmp_path):
    import json

    (tmp_path / "bad.csv").write_text("mach,cd\n0,0.5\n0.5,nan\n")
    (tmp_path / "case.json").write_text(json.dumps(case_dict(tmp_path, table=str(tmp_path / "bad.csv"))))
    res = run_cli("run", str(tmp_path / "case.json"), "--no-files")
    assert res.returncode == 2
    assert "Traceback" not in res.stderr
    assert "bad.csv" in res.stderr and "line 3" in res.stderr and "column 'cd'" in res.stderr


def test_sdps_aero_without_geometry_is_exit_2(tmp_path):
    # The NASA sphere has its mass properties given directly: no components, no geometry.
    case = ROOT / "examples" / "nasa" / "atmos_06_sphere_wgs84.toml"
    res = run_cli("aero", str(case), "--no-flight", "-o", str(tmp_path / "none"))
    assert res.returncode == 2
    assert "aerodynamics.geometry" in res.stderr


def test_sdps_aero_estimates_from_the_components(tmp_path):
    res = run_cli("aero", str(ROOT / "examples" / "validation-vehicle.toml"), "--no-flight", "-o", str(tmp_path))
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "aero_table.csv").stat().st_size > 1000


def _comparison():
    spec = importlib.util.spec_from_file_location("orcmp", ROOT / "scripts" / "openrocket_aero_comparison.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.skipif(not SHARED.exists(), reason="../shared/validation/openrocket is absent")
def test_estimator_against_openrocket():
    # The bar of the aerodynamics issue, on the imported designs as `sdps run DESIGN.ork` flies them:
    # mean CD within 5 % and mean CP (and static margin, with OpenRocket's CG) within 0.1 calibre of
    # OpenRocket's stored values, per design. Both codes use the Barrowman/Niskanen build-up; measured
    # within 1.6 % and 0.04 cal (docs/validation/aerodynamics-openrocket.md explains the rest).
    mod = _comparison()
    for r in mod.run_all():
        s = r["summary"]
        assert abs(s["cp_mean_cal"]) < 0.1, (r["design"], s)
        assert abs(s["margin_mean_cal"]) < 0.1, (r["design"], s)
        assert abs(s["cd_mean_pct"]) < 5.0, (r["design"], s)
