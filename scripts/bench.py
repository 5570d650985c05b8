"""sdps speed, measured through the Python API, beside RocketPy 1.13 on the same vehicle.

What it measures (best of --repeat runs; wall time and the calling thread's CPU time):

- flights of the paper's validation vehicle (examples/validation-vehicle*.toml) and the
  hybrid example (examples/phoenix-hybrid.toml), with the history (``sdps.simulate``, the
  DataFrame included) and without it (``record=False``): the history's cost as a ratio;
- Monte Carlo (``sdps.monte_carlo``, 10 % sd on the four aerodynamic coefficient families
  as scripts/bench_montecarlo.py, with the per-flight table): 500 flights on 2 threads,
  1 and 2 threads for the scaling, 10,000 flights on 2 threads, and the hybrid example;
- with ``--dask``: 10,000 flights on a Dask LocalCluster of 2 single-thread workers
  against the local pool (the cluster's start timed apart), the tasks per chunk and
  the bytes moved per flight;
- with ``--big N``: an N-flight run streamed to Parquet chunks in a child process, its
  peak resident memory;
- RocketPy 1.13 (installed by this script in its own venv, out/bench/rocketpy-venv, with
  pip) flying the same vehicle (scripts/bench_rocketpy.py builds it from sdps's mass
  budget, drag table and geometry) at its default tolerance and along a tolerance ladder;
  sdps along its own. The ratio is stated at RocketPy's default tolerance and at matched
  accuracy: each code's cheapest run whose apogee is within --accuracy (relative) of its
  own most converged run.

Prints a table and writes out/bench/bench.json. Not a test: numbers depend on the machine
and on what else runs on it (the load average is recorded).

Run: .venv/bin/python scripts/bench.py [--quick] [--dask] [--big 100000] [--no-rocketpy]
(``make bench`` runs it after the criterion benches).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
import venv
from pathlib import Path

import numpy as np
import pandas as pd

import sdps
from sdps import _core

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "bench"
ROCKETPY = "rocketpy==1.13.*"
VARY = "".join(f"""
[[montecarlo.vary]]
key = "aerodynamics.scale.{k}"
dist = "normal"
relative_sd = 0.10
""" for k in ("cd", "cn", "cm", "damping"))


def timed(fn, repeat: int) -> dict:
    """Best wall time, CPU time of this thread and CPU time of the process (every
    thread: a Monte Carlo pool's) of `repeat` calls, s."""
    walls, cpus, procs = [], [], []
    for _ in range(repeat):
        p0, c0, t0 = time.process_time(), time.thread_time(), time.perf_counter()
        fn()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.thread_time() - c0)
        procs.append(time.process_time() - p0)
    return {"best_s": min(walls), "median_s": float(np.median(walls)), "cpu_best_s": min(cpus),
            "process_cpu_best_s": min(procs)}


def example(name: str) -> Path:
    return ROOT / "examples" / f"{name}.toml"


def case_with(name: str, **simulation) -> "_core.Case":
    """An example with `simulation` keys changed."""
    case = sdps.load_case(example(name))
    tree = json.loads(case.to_json())
    tree["simulation"].update(simulation)
    return sdps.load_case(tree, base_dir=case.base_dir)


def montecarlo_case(name: str) -> Path:
    """An example with the Monte Carlo section of scripts/bench_montecarlo.py."""
    src = example(name)
    out = OUT / f"mc-{name}.toml"
    out.parent.mkdir(parents=True, exist_ok=True)
    text = src.read_text().replace('"aero/', f'"{ROOT}/examples/aero/').replace('"motors/', f'"{ROOT}/examples/motors/')
    out.write_text(text + "\n[montecarlo]\nseed = 1\n" + VARY)
    return out


# --- flights -------------------------------------------------------------------

def bench_flights(repeat: int) -> list[dict]:
    rows = []
    for name in ("validation-vehicle", "validation-vehicle-parachute", "phoenix-hybrid"):
        case = sdps.load_case(example(name))
        flight = sdps.simulate(case)
        with_history = timed(lambda: sdps.simulate(case), repeat)
        without = timed(lambda: sdps.simulate(case, record=False), repeat)
        frame = timed(lambda: sdps.flight._history_frame(_core.simulate(case, True)), 1)
        rows.append({"case": name, "rows": len(flight.history), "steps": flight.summary["steps"],
                     "evaluations": flight.summary["evaluations"], "with_history": with_history,
                     "without_history": without,
                     "history_cost_ratio_cpu": with_history["cpu_best_s"] / without["cpu_best_s"],
                     "apogee_agl_m": flight.summary["apogee_agl_m"], "frame_check_s": frame["best_s"]})
    return rows


# --- Monte Carlo -----------------------------------------------------------------

def bench_montecarlo(quick: bool) -> dict:
    out: dict = {}
    ballistic = montecarlo_case("validation-vehicle")
    hybrid = montecarlo_case("phoenix-hybrid")
    for threads in (1, 2):
        r = timed(lambda: sdps.monte_carlo(ballistic, samples=500, threads=threads, chunk_size=500), 1 if quick else 3)
        out[f"ballistic_500_{threads}_threads"] = r
    out["scaling_1_to_2"] = out["ballistic_500_1_threads"]["best_s"] / out["ballistic_500_2_threads"]["best_s"]
    n = 2_000 if quick else 10_000
    out[f"ballistic_{n}_2_threads"] = timed(lambda: sdps.monte_carlo(ballistic, samples=n, threads=2), 1)
    out["hybrid_500_2_threads"] = timed(lambda: sdps.monte_carlo(hybrid, samples=500, threads=2, chunk_size=500), 1)
    out["hybrid_flights_per_s"] = 500 / out["hybrid_500_2_threads"]["best_s"]
    return out


def bench_dask(samples: int) -> dict:
    import pickle

    from dask.distributed import Client, LocalCluster

    from sdps import montecarlo as mc

    path = montecarlo_case("validation-vehicle")
    local = timed(lambda: sdps.monte_carlo(path, samples=samples, threads=2), 1)
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           host="127.0.0.1")
    client = Client(cluster)
    start_s = time.perf_counter() - t0
    try:
        on_cluster = timed(lambda: sdps.monte_carlo(path, samples=samples, scheduler=cluster.scheduler_address), 1)
    finally:
        client.close()
        cluster.close()
    whole = timed(lambda: sdps.monte_carlo(path, samples=samples, scheduler="local", workers=2), 1)
    case = sdps.load_case(path)
    spec = mc._spec(case, "montecarlo", samples=samples, seed=1)
    chunk = mc.run_chunk(spec, list(range(mc.DEFAULT_CHUNK)), 1)
    return {"samples": samples, "local_pool": local, "cluster_start_s": start_s, "on_running_cluster": on_cluster,
            "scheduler_local_with_start": whole, "chunk_size": mc.DEFAULT_CHUNK, "tasks_per_chunk": 1,
            "task_arguments_bytes": len(pickle.dumps((spec, list(range(mc.DEFAULT_CHUNK)), 1))),
            "result_bytes_per_flight": len(pickle.dumps(chunk)) / len(chunk),
            "ratio_running_cluster": on_cluster["best_s"] / local["best_s"],
            "ratio_with_start": whole["best_s"] / local["best_s"]}


def bench_big(samples: int) -> dict:
    """An N-flight run streamed to Parquet chunks in a child process (its own peak RSS)."""
    path = montecarlo_case("validation-vehicle")
    outdir = OUT / f"big-{samples}"
    code = ("import resource, sys, time, sdps\n"
            "t0 = time.perf_counter()\n"
            f"r = sdps.monte_carlo({str(path)!r}, samples={samples}, threads=2, output={str(outdir)!r}, "
            "overwrite=True, chunk_size=1000, keep_table=False)\n"
            "print(time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    wall, rss_kb = res.stdout.split()
    parquet = outdir / "flights.parquet"
    return {"samples": samples, "wall_s": float(wall), "peak_rss_mb": int(rss_kb) / 1024,
            "flights_parquet_mb": parquet.stat().st_size / 2**20 if parquet.exists() else None}


# --- RocketPy ----------------------------------------------------------------------

def rocketpy_python() -> Path:
    """The Python of the RocketPy venv, created (and RocketPy installed with pip) when missing."""
    env = OUT / "rocketpy-venv"
    py = env / "bin" / "python"
    if not py.exists():
        print(f"creating {env} with {ROCKETPY} (once)", flush=True)
        venv.create(env, with_pip=True)
        subprocess.run([str(py), "-m", "pip", "install", "--quiet", ROCKETPY], check=True)
    return py


def rocketpy_vehicle() -> dict:
    """The validation vehicle as RocketPy takes it, from sdps's own build of the case."""
    case = sdps.load_case(example("validation-vehicle"))
    tree = json.loads(case.to_json())
    report = json.loads(_core.vehicle_report(case))
    ign, dry = report["ignition"], report["burnout"]
    m_p = report["propellant_mass_kg"]
    # The propellant's CG and its own inertia about it, from the totals at ignition and burnout.
    cg_p = (ign["mass_kg"] * ign["cg_station_m"] - dry["mass_kg"] * dry["cg_station_m"]) / m_p
    shift = dry["mass_kg"] * (dry["cg_station_m"] - ign["cg_station_m"]) ** 2 + m_p * (cg_p - ign["cg_station_m"]) ** 2
    iyy_p = ign["inertia_kg_m2"][1] - dry["inertia_kg_m2"][1] - shift
    ixx_p = ign["inertia_kg_m2"][0] - dry["inertia_kg_m2"][0]
    radius = (2 * ixx_p / m_p) ** 0.5               # a solid cylinder: Ixx = m r^2 / 2
    height = (12 * (iyy_p / m_p - radius**2 / 4)) ** 0.5   # Iyy = m (3 r^2 + h^2) / 12
    table = pd.read_csv(ROOT / "examples" / tree["aerodynamics"]["table"], comment="#")
    comps = {c["name"]: c for c in tree["vehicle"]["components"]}
    fins, nose = comps["fins"], comps["nose"]
    motor = tree["motor"]
    return {
        "latitude_deg": tree["launch"]["latitude_deg"], "longitude_deg": tree["launch"]["longitude_deg"],
        "elevation_m": tree["launch"].get("elevation_m", 0.0), "rail": tree["launch"]["rail"],
        "radius_m": report["reference_diameter_m"] / 2, "max_time_s": 600.0,
        "dry": {"mass_kg": dry["mass_kg"], "cg_station_m": dry["cg_station_m"],
                "ixx_kg_m2": dry["inertia_kg_m2"][0], "iyy_kg_m2": dry["inertia_kg_m2"][1]},
        "motor": {"thrust_n": motor["thrust_n"], "burn_time_s": motor["burn_time_s"], "propellant_mass_kg": m_p,
                  "chamber_radius_m": radius, "chamber_height_m": height,
                  "chamber_centre_from_nozzle_m": motor["nozzle_exit_station_m"] - cg_p,
                  "nozzle_radius_m": 0.055, "nozzle_exit_station_m": motor["nozzle_exit_station_m"]},
        "drag_power_off": [[float(m), float(c)] for m, c in zip(table["mach"], table["cd_power_off"])],
        "drag_power_on": [[float(m), float(c)] for m, c in zip(table["mach"], table["cd_power_on"])],
        "nose": {"length_m": nose["length_m"]},
        "fins": {k: fins[k] for k in ("count", "root_chord_m", "tip_chord_m", "span_m", "sweep_m", "position_m")},
    }


def run_rocketpy(ladder: list[tuple[float, float, int]]) -> list[dict]:
    py = rocketpy_python()
    spec = OUT / "rocketpy-vehicle.json"
    spec.write_text(json.dumps(rocketpy_vehicle(), indent=1))
    res = subprocess.run([str(py), str(ROOT / "scripts" / "bench_rocketpy.py"), str(spec), json.dumps(ladder)],
                         capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"RocketPy run failed:\n{res.stderr[-3000:]}")
    return [json.loads(line) for line in res.stdout.splitlines() if line.startswith("{")]


def sdps_ladder(rtols: list[float], repeat: int) -> list[dict]:
    """The ballistic flight with its history at each rtol (atol = 100 rtol, as the default's 1e-4 at 1e-6)."""
    out = []
    for rtol in rtols:
        case = case_with("validation-vehicle", rtol=rtol, atol=1e-6 * rtol / 1e-8)
        f = sdps.simulate(case)
        t = timed(lambda: sdps.simulate(case), repeat)
        out.append({"rtol": rtol, **t, "apogee_agl_m": f.summary["apogee_agl_m"], "max_mach": f.summary["max_mach"],
                    "impact_distance_m": f.summary.get("impact_distance_m"), "steps": f.summary["steps"]})
    return out


def cheapest_within(runs: list[dict], accuracy: float) -> dict | None:
    """The fastest run whose apogee is within `accuracy` of the most converged (smallest rtol) run's."""
    ref = min(runs, key=lambda r: r["rtol"])["apogee_agl_m"]
    for r in runs:
        r["apogee_error"] = abs(r["apogee_agl_m"] - ref) / ref
    ok = [r for r in runs if r["apogee_error"] <= accuracy]
    return min(ok, key=lambda r: r["cpu_best_s"]) if ok else None


# --- main ----------------------------------------------------------------------------

def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=20, help="runs per flight timing (best of)")
    ap.add_argument("--quick", action="store_true", help="fewer repeats and flights")
    ap.add_argument("--dask", action="store_true", help="the Dask LocalCluster comparison (10,000 flights)")
    ap.add_argument("--big", type=int, default=0, help="an N-flight run streamed to Parquet (peak RSS)")
    ap.add_argument("--no-rocketpy", action="store_true")
    ap.add_argument("--accuracy", type=float, default=1e-4, help="matched accuracy: relative apogee error")
    args = ap.parse_args()
    repeat = 3 if args.quick else args.repeat
    OUT.mkdir(parents=True, exist_ok=True)
    result: dict = {"machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
                    "sdps": sdps.__version__, "load_average_before": os.getloadavg()[0]}
    print(f"{result['machine']}, sdps {sdps.__version__}, load average {result['load_average_before']:.2f} "
          f"(other processes share the cores: wall times are only meaningful near 0)")

    result["flights"] = bench_flights(repeat)
    print(f"\n{'flight':<30}{'rows':>7}{'steps':>7}{'with hist ms':>14}{'CPU ms':>9}{'without ms':>12}"
          f"{'CPU ms':>9}{'hist CPU x':>11}")
    for r in result["flights"]:
        w, wo = r["with_history"], r["without_history"]
        print(f"{r['case']:<30}{r['rows']:>7}{r['steps']:>7}{1e3 * w['best_s']:>14.2f}{1e3 * w['cpu_best_s']:>9.2f}"
              f"{1e3 * wo['best_s']:>12.2f}{1e3 * wo['cpu_best_s']:>9.2f}{r['history_cost_ratio_cpu']:>11.2f}")

    result["montecarlo"] = mc = bench_montecarlo(args.quick)
    print("\nMonte Carlo (10 % sd on cd, cn, cm, damping; with the per-flight table)")
    for k, v in mc.items():
        if isinstance(v, dict):
            n = int(k.split("_")[1])
            print(f"  {k:<32}{v['best_s']:>8.2f} s {n / v['best_s']:>9.0f} flights/s"
                  f"{v['process_cpu_best_s']:>9.2f} CPU s {n / v['process_cpu_best_s']:>7.0f} flights/CPU-s")
    print(f"  thread scaling 1 -> 2: {mc['scaling_1_to_2']:.2f}x; hybrid: {mc['hybrid_flights_per_s']:.0f} flights/s")

    if args.dask:
        result["dask"] = d = bench_dask(2_000 if args.quick else 10_000)
        print(f"\nDask, {d['samples']} flights: local pool {d['local_pool']['best_s']:.2f} s; LocalCluster(2 x 1 "
              f"thread) running {d['on_running_cluster']['best_s']:.2f} s ({d['ratio_running_cluster']:.2f}x), "
              f"with its start {d['scheduler_local_with_start']['best_s']:.2f} s ({d['ratio_with_start']:.2f}x; "
              f"start alone {d['cluster_start_s']:.2f} s); {d['tasks_per_chunk']} task per chunk of "
              f"{d['chunk_size']}, {d['task_arguments_bytes']} B of task arguments per chunk, "
              f"{d['result_bytes_per_flight']:.0f} B of results per flight")
    if args.big:
        result["big"] = b = bench_big(args.big)
        print(f"\n{b['samples']} flights streamed to Parquet: {b['wall_s']:.1f} s, peak RSS {b['peak_rss_mb']:.0f} MB")

    if not args.no_rocketpy:
        rtols = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10] if not args.quick else [1e-6, 1e-8, 1e-10]
        sd = sdps_ladder(rtols, 5 if args.quick else 10)
        ladder = [(1e-6, 1.0, 3), (1e-7, 0.1, 1), (1e-8, 0.01, 1), (1e-9, 1e-3, 1), (1e-10, 1e-4, 1)]
        if args.quick:
            ladder = [(1e-6, 1.0, 2), (1e-9, 1e-3, 1)]
        rp = run_rocketpy(ladder)
        # sdps's default tolerance (ROS34PW2 at rtol 1e-6, docs/validation/timestep-study.md) is on the ladder.
        sdps_default = next(r for r in sd if r["rtol"] == 1e-6)
        rp_default = rp[0]
        best_sd, best_rp = cheapest_within(sd, args.accuracy), cheapest_within(rp, args.accuracy)
        matched = best_sd is not None and best_rp is not None
        result["rocketpy"] = {
            "sdps_ladder": sd, "rocketpy_ladder": rp, "accuracy": args.accuracy, "sdps_default": sdps_default,
            "ratio_at_rocketpy_default": rp_default["best_s"] / sdps_default["best_s"],
            "ratio_at_rocketpy_default_cpu": rp_default["cpu_best_s"] / sdps_default["cpu_best_s"],
            "ratio_at_matched_accuracy": best_rp["best_s"] / best_sd["best_s"] if matched else None,
            "ratio_at_matched_accuracy_cpu": best_rp["cpu_best_s"] / best_sd["cpu_best_s"] if matched else None,
            "apogee_sdps_m": sdps_default["apogee_agl_m"], "apogee_rocketpy_m": rp_default["apogee_agl_m"]}
        print(f"\nRocketPy 1.13 against sdps, validation vehicle, ballistic (sdps with its history)")
        print(f"{'code':<10}{'rtol':>8}{'best s':>10}{'CPU s':>10}{'apogee m':>12}{'err vs own ref':>16}")
        for name, runs in (("sdps", sd), ("RocketPy", rp)):
            for r in runs:
                print(f"{name:<10}{r['rtol']:>8.0e}{r['best_s']:>10.4f}{r['cpu_best_s']:>10.4f}"
                      f"{r['apogee_agl_m']:>12.1f}{r.get('apogee_error', float('nan')):>16.2e}")
        rr = result["rocketpy"]
        print(f"ratio at RocketPy's default tolerance (rtol 1e-6) against sdps's default (rtol 1e-6): "
              f"{rr['ratio_at_rocketpy_default']:.0f}x wall, {rr['ratio_at_rocketpy_default_cpu']:.0f}x CPU")
        if matched:
            print(f"ratio at matched accuracy (apogee within {args.accuracy:.0e} of each code's converged run): "
                  f"{rr['ratio_at_matched_accuracy']:.0f}x wall, {rr['ratio_at_matched_accuracy_cpu']:.0f}x CPU "
                  f"(sdps rtol {best_sd['rtol']:.0e}, RocketPy rtol {best_rp['rtol']:.0e})")

    path = OUT / "bench.json"
    path.write_text(json.dumps(result, indent=2) + "\n")
    print(f"\nwrote {path}")


if __name__ == "__main__":
    main()
