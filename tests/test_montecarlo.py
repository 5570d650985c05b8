"""Monte Carlo and sweeps: determinism over threads and backends, statistics of
the draws and of the landing ellipses, fault isolation, resume after a kill."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import sdps
from sdps.dispersion import ellipse, ellipse_coverage
from sdps.montecarlo import parse_set
from _cases import SPHERE  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
SDPS = [sys.executable, "-m", "sdps"]


MC = """
[montecarlo]
samples = 400
seed = 5
chunk_size = 64
[[montecarlo.vary]]
key = "aerodynamics.cd"
dist = "normal"
relative_sd = 0.1
[[montecarlo.vary]]
key = "initial.velocity_ned_m_s.1"
dist = "normal"
mean = 0.0
sd = 8.0
[[montecarlo.vary]]
key = "initial.altitude_m"
dist = "uniform"
low = 1500.0
high = 2500.0
[[montecarlo.vary]]
key = "environment.wind.from_deg"
dist = "uniform_direction"
[[montecarlo.vary]]
key = "vehicle.mass.mass_kg"
dist = "truncated_normal"
sd = 1.0
low = 4.5
[[montecarlo.fail]]
what = "motor.no_ignition"
probability = 0.2
"""


def write_case(tmp_path: Path, text: str, name: str = "case.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.fixture()
def sphere_mc(tmp_path):
    # No motor in the sphere case: drop the ignition failure (it needs a motor).
    return write_case(tmp_path, SPHERE + MC.split("[[montecarlo.fail]]")[0])


def vehicle_case(tmp_path: Path, extra: str, parachute: bool = False) -> Path:
    """The validation vehicle (at the default tolerance), with its aero table path made absolute."""
    src = EXAMPLES / ("validation-vehicle-parachute.toml" if parachute else "validation-vehicle.toml")
    text = src.read_text().replace('table = "aero/', f'table = "{EXAMPLES}/aero/')
    return write_case(tmp_path, text + "\n" + extra, "vehicle.toml")


def test_one_and_two_threads_give_identical_tables(sphere_mc):
    one, s1 = sdps.monte_carlo(sphere_mc, samples=120, threads=1, chunk_size=50)
    two, s2 = sdps.monte_carlo(sphere_mc, samples=120, threads=2, chunk_size=7)
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    assert list(one["sample"]) == list(range(120))
    assert (one["status"] == "ok").all()
    assert s1 == s2


def test_sampled_inputs_have_the_requested_distribution(sphere_mc):
    table, summary = sdps.monte_carlo(sphere_mc)
    n = len(table)
    assert n == 400
    def within(x, mean, sd, what):
        # Sample mean within 4 standard errors, sample sd within 4 of its standard
        # errors (sd / sqrt(2 (n - 1)) for a normal).
        assert abs(x.mean() - mean) < 4 * sd / math.sqrt(n), f"{what}: mean {x.mean()} vs {mean}"
        assert abs(x.std(ddof=1) - sd) < 4 * sd / math.sqrt(2 * (n - 1)), f"{what}: sd {x.std()} vs {sd}"
    within(table["aerodynamics.cd"], 0.5, 0.05, "cd (10 % of 0.5)")
    within(table["initial.velocity_ned_m_s.1"], 0.0, 8.0, "east velocity")
    # Uniform on [a, b): mean (a + b) / 2, sd (b - a) / sqrt(12); the sample sd of a
    # uniform has a smaller standard error than a normal's, so the bound holds.
    within(table["initial.altitude_m"], 2000.0, 1000.0 / math.sqrt(12), "altitude")
    within(table["environment.wind.from_deg"], 180.0, 360.0 / math.sqrt(12), "direction")
    assert table["environment.wind.from_deg"].between(0, 360).all()
    m = table["vehicle.mass.mass_kg"]
    assert m.min() >= 4.5
    # Normal(5, 1) truncated below at 4.5 (a = -0.5): mean 5 + phi(a) / (1 - Phi(a)).
    phi = math.exp(-0.125) / math.sqrt(2 * math.pi)
    tail = 0.5 * math.erfc(-0.5 / math.sqrt(2))
    assert abs(m.mean() - (5 + phi / tail)) < 4 * 1.0 / math.sqrt(n)
    # The summary holds the same statistics.
    assert summary["inputs"]["aerodynamics.cd"]["mean"] == pytest.approx(table["aerodynamics.cd"].mean())
    # Heavier, less draggy spheres fall faster: flight time anticorrelates with mass / cd.
    assert np.corrcoef(table["vehicle.mass.mass_kg"] / table["aerodynamics.cd"], table["flight_time_s"]
                       / table["initial.altitude_m"])[0, 1] < -0.5


def chute_rate_ok(table):
    # Both outcomes occur among the 24 samples (seeded, so fixed).
    f = table["fail.recovery.parachutes.main"]
    return f.any() and (~f).any()


def test_failure_probabilities_and_ballistic_fall(tmp_path):
    extra = """
[montecarlo]
samples = 24
seed = 9
[[montecarlo.fail]]
what = "recovery.parachutes.main"
probability = 0.3
[[montecarlo.fail]]
what = "motor.early_burnout"
probability = 0.1
"""
    case = vehicle_case(tmp_path, extra, parachute=True)
    table, summary = sdps.monte_carlo(case, threads=2)
    assert chute_rate_ok(table)
    assert set(table.columns) >= {"fail.recovery.parachutes.main", "fail.motor.early_burnout", "burn_fraction"}
    chute_failed = table["fail.recovery.parachutes.main"]
    # A parachute that does not deploy: the vehicle falls ballistic, quickly.
    assert (~table.loc[chute_failed, "under_canopy"]).all()
    assert (table.loc[~chute_failed, "under_canopy"]).all()
    assert table.loc[chute_failed, "flight_time_s"].max() < table.loc[~chute_failed, "flight_time_s"].min()
    assert summary["landing"]["ballistic"] == int(chute_failed.sum())


def test_failure_rates_match_the_probabilities(sphere_mc, tmp_path):
    # The rates of injected failures over many draws (flights are cheap here).
    text = SPHERE + "\n[[recovery.parachutes]]\nname = \"main\"\ncds_m2 = 1.0\ntrigger = \"apogee\"\n" + """
[montecarlo]
samples = 3000
seed = 2
[[montecarlo.fail]]
what = "recovery.parachutes.main"
probability = 0.25
"""
    table, summary = sdps.monte_carlo(write_case(tmp_path, text, "chute.toml"))
    rate = table["fail.recovery.parachutes.main"].mean()
    assert abs(rate - 0.25) < 4 * math.sqrt(0.25 * 0.75 / 3000)
    assert summary["failures"]["recovery.parachutes.main"] == int(table["fail.recovery.parachutes.main"].sum())


def test_ellipses_cover_a_bivariate_normal_cloud_as_chi_square_predicts():
    rng = np.random.default_rng(12)
    n = 20000
    cov = np.array([[400.0**2, 0.6 * 400 * 150], [0.6 * 400 * 150, 150.0**2]])
    pts = rng.multivariate_normal([1000.0, -3000.0], cov, size=n)
    for p in (0.5, 0.95, 0.997):
        got = ellipse_coverage(pts, p)
        assert abs(got - p) < 4 * math.sqrt(p * (1 - p) / n) + 1e-4, (p, got)
    # The 1-D sigma rule would be wrong in 2-D: the 1-sigma ellipse holds 39.3 %.
    inside_1sigma = np.mean(np.einsum("ij,jk,ik->i", pts - pts.mean(0), np.linalg.inv(np.cov(pts.T)),
                                      pts - pts.mean(0)) <= 1.0)
    assert abs(inside_1sigma - (1 - math.exp(-0.5))) < 0.01
    # Semi-axes from the eigenvalues of the true covariance, within sampling error (2 %).
    e95 = ellipse(pts, 0.95)
    lam = np.linalg.eigvalsh(cov)
    k = math.sqrt(-2 * math.log(0.05))
    assert e95["k"] == pytest.approx(2.4477, abs=1e-4)
    assert e95["semi_major_m"] == pytest.approx(k * math.sqrt(lam[1]), rel=0.02)
    assert e95["semi_minor_m"] == pytest.approx(k * math.sqrt(lam[0]), rel=0.02)


def test_failed_samples_are_recorded_and_the_batch_completes(tmp_path):
    # Rail elevations drawn above 90 deg make an invalid case; max_time 5 s stops
    # the rest in flight. Neither stops the batch.
    extra = """
[montecarlo]
samples = 12
seed = 4
[[montecarlo.vary]]
key = "launch.rail.elevation_deg"
dist = "normal"
mean = 89.5
sd = 1.0
"""
    path = vehicle_case(tmp_path, extra)
    path.write_text(path.read_text().replace("max_time_s = 3600.0", "max_time_s = 5.0"))
    table, summary = sdps.monte_carlo(path, threads=2)
    assert len(table) == 12
    bad = table["launch.rail.elevation_deg"] > 90
    assert bad.any() and (~bad).any()
    assert (table.loc[bad, "status"] == "invalid_input").all()
    assert table.loc[bad, "reason"].str.contains("launch.rail.elevation_deg").all()
    assert table.loc[bad, "apogee_agl_m"].isna().all()
    assert (table.loc[~bad, "status"] == "max_time").all()
    assert summary["status"] == {"max_time": int((~bad).sum()), "invalid_input": int(bad.sum())}


def test_bad_key_paths_fail_before_any_flight_with_exit_2(tmp_path):
    case = write_case(tmp_path, SPHERE + '[montecarlo]\n[[montecarlo.vary]]\nkey = "aerodynamics.cdd"\n'
                                          'dist = "normal"\nsd = 0.1\n')
    with pytest.raises(sdps.InputError, match=r"montecarlo.vary\[0\].*no key \"cdd\""):
        sdps.monte_carlo(case)
    r = subprocess.run(SDPS + ["montecarlo", str(case), "-o", str(tmp_path / "out")], capture_output=True, text=True)
    assert r.returncode == 2 and "no key \"cdd\"" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "out").exists()
    r = subprocess.run(SDPS + ["sweep", str(case), "--set", "aerodynamics.cd=0.3,abc"], capture_output=True,
                       text=True)
    assert r.returncode == 2 and "aerodynamics.cd = \"abc\"" in r.stderr, r.stderr


def run_cli(args, **kw):
    return subprocess.run(SDPS + args, capture_output=True, text=True, **kw)


def test_killed_run_resumes_to_the_uninterrupted_table(sphere_mc, tmp_path):
    full = tmp_path / "full"
    r = run_cli(["montecarlo", str(sphere_mc), "-n", "3000", "--chunk-size", "50", "--threads", "1",
                 "-o", str(full), "--no-progress"])
    assert r.returncode == 0, r.stderr
    reference = pd.read_parquet(full / "flights.parquet")
    part = tmp_path / "part"
    proc = subprocess.Popen(SDPS + ["montecarlo", str(sphere_mc), "-n", "3000", "--chunk-size", "50",
                                    "--threads", "1", "-o", str(part), "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while time.time() < deadline and len(list((part / "chunks").glob("*.parquet"))) < 5:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = len(list((part / "chunks").glob("*.parquet")))
    assert 5 <= done < 60, f"{done} chunks at the kill"
    assert not (part / "flights.parquet").exists()
    # Without --resume the folder is not overwritten silently.
    r = run_cli(["montecarlo", str(sphere_mc), "-n", "3000", "--chunk-size", "50", "-o", str(part)])
    assert r.returncode == 2 and "--resume" in r.stderr
    # A resumed run with a different seed is refused.
    r = run_cli(["montecarlo", str(sphere_mc), "-n", "3000", "--chunk-size", "50", "--seed", "99", "-o",
                 str(part), "--resume"])
    assert r.returncode == 2 and "different run" in r.stderr
    mtimes = {p.name: p.stat().st_mtime_ns for p in (part / "chunks").glob("*.parquet")}
    r = run_cli(["montecarlo", str(sphere_mc), "-n", "3000", "--chunk-size", "50", "-o", str(part), "--resume",
                 "--no-progress"])
    assert r.returncode == 0, r.stderr
    # The finished chunks were kept, not recomputed; the table is the uninterrupted one.
    assert all((part / "chunks" / n).stat().st_mtime_ns == t for n, t in mtimes.items())
    pd.testing.assert_frame_equal(pd.read_parquet(part / "flights.parquet"), reference, check_exact=True)
    csv = pd.read_csv(part / "flights.csv")
    assert np.array_equal(csv["impact_east_m"].to_numpy(), reference["impact_east_m"].to_numpy())
    summary = json.loads((part / "summary.json").read_text())
    assert summary["samples"] == 3000 and summary["landing"]["count"] == 3000


def test_interrupt_keeps_finished_chunks(sphere_mc, tmp_path):
    out = tmp_path / "int"
    # The child gets the default SIGINT disposition: a test worker process (pytest-xdist) may ignore
    # SIGINT, and an ignored signal stays ignored across exec (Python then installs no handler).
    proc = subprocess.Popen(SDPS + ["montecarlo", str(sphere_mc), "-n", "3000", "--chunk-size", "50",
                                    "--threads", "1", "-o", str(out), "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 60
    while time.time() < deadline and len(list((out / "chunks").glob("*.parquet"))) < 2:
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    assert len(list((out / "chunks").glob("*.parquet"))) >= 2


def test_sweep_flies_the_product_in_order(tmp_path):
    case = write_case(tmp_path, SPHERE)
    result = sdps.sweep(case, [parse_set("aerodynamics.cd=0.3,0.6"), parse_set("initial.altitude_m=1000,2000,3000")],
                        output=tmp_path / "sw")
    t = result.table
    assert list(t["aerodynamics.cd"]) == [0.3] * 3 + [0.6] * 3
    assert list(t["initial.altitude_m"]) == [1000, 2000, 3000] * 2
    # Same altitude, more drag: a longer fall.
    assert (t["flight_time_s"].iloc[3:].to_numpy() > t["flight_time_s"].iloc[:3].to_numpy()).all()
    assert (tmp_path / "sw" / "flights.csv").exists()
    assert parse_set("aerodynamics.table=a.csv,b.csv") == ("aerodynamics.table", ["a.csv", "b.csv"])
    r = run_cli(["sweep", str(case), "--set", "aerodynamics.cd=0.3,0.6", "-o", str(tmp_path / "cli"),
                 "--no-progress"])
    assert r.returncode == 0, r.stderr
    assert "aerodynamics.cd" in r.stdout


def test_dask_local_cluster_gives_the_local_table(sphere_mc):
    pytest.importorskip("dask.distributed")
    local, _ = sdps.monte_carlo(sphere_mc, samples=90, chunk_size=20)
    dask, _ = sdps.monte_carlo(sphere_mc, samples=90, chunk_size=20, scheduler="local", workers=2)
    pd.testing.assert_frame_equal(local, dask, check_exact=True)


def test_dask_scheduler_address_runs_on_worker_processes(sphere_mc, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None)
    try:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        local, _ = sdps.monte_carlo(sphere_mc, samples=60, seed=8, chunk_size=15)
        r = run_cli(["montecarlo", str(sphere_mc), "-n", "60", "--seed", "8", "--chunk-size", "15",
                     "--scheduler", address, "-o", str(tmp_path / "dask"), "--no-progress"])
        assert r.returncode == 0, r.stderr
        remote = pd.read_parquet(tmp_path / "dask" / "flights.parquet")
        pd.testing.assert_frame_equal(local, remote, check_exact=True)
    finally:
        cluster.close()
