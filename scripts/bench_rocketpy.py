"""The RocketPy side of scripts/bench.py: flies the validation vehicle in RocketPy
and prints the wall and CPU time and the outcomes of each flight as JSON.

Run by scripts/bench.py with the Python of its own venv (RocketPy 1.13 and its
dependencies are kept apart from sdps's). Reads the vehicle (as sdps builds it:
masses, CG, inertia, drag curves, fin and nose geometry, motor) from the JSON file
given as the first argument; the second argument is a JSON list of
[rtol, atol_scale, repeats] to fly (atol_scale multiplies RocketPy's default atol
vector, 6 x 1e-3, 4 x 1e-6, 3 x 1e-3). Only the Flight itself is timed (the
rocket, motor and environment are built once).

The equivalent vehicle: RocketPy's Rocket holds the dry vehicle (sdps's burnout
totals: mass, CG, inertia about the CG), a GenericMotor holds the 36 kg of
propellant on a cylinder whose centre is the propellant's CG in sdps, burning at
constant thrust with a linear mass flow (RocketPy's GenericMotor), the drag is
sdps's table (power off and on, by Mach), the normal force comes from RocketPy's
Barrowman terms of the same tangent-ogive nose and four trapezoidal fins.
"""

from __future__ import annotations

import json
import sys
import time
import warnings

from rocketpy import Environment, Flight, GenericMotor, Rocket

DEFAULT_ATOL = 6 * [1e-3] + 4 * [1e-6] + 3 * [1e-3]


def build(v: dict):
    env = Environment(latitude=v["latitude_deg"], longitude=v["longitude_deg"], elevation=v["elevation_m"])
    env.set_atmospheric_model(type="standard_atmosphere")
    m = v["motor"]
    motor = GenericMotor(
        thrust_source=m["thrust_n"], burn_time=m["burn_time_s"],
        chamber_radius=m["chamber_radius_m"], chamber_height=m["chamber_height_m"],
        # From the nozzle exit toward the nose (RocketPy's nozzle_to_combustion_chamber).
        chamber_position=m["chamber_centre_from_nozzle_m"],
        propellant_initial_mass=m["propellant_mass_kg"], nozzle_radius=m["nozzle_radius_m"],
        dry_mass=0.0, center_of_dry_mass_position=0.0, dry_inertia=(0.0, 0.0, 0.0), nozzle_position=0.0,
    )
    d = v["dry"]
    rocket = Rocket(
        radius=v["radius_m"], mass=d["mass_kg"], inertia=(d["iyy_kg_m2"], d["iyy_kg_m2"], d["ixx_kg_m2"]),
        power_off_drag=v["drag_power_off"], power_on_drag=v["drag_power_on"],
        center_of_mass_without_motor=d["cg_station_m"], coordinate_system_orientation="nose_to_tail",
    )
    rocket.add_motor(motor, position=m["nozzle_exit_station_m"])
    n = v["nose"]
    rocket.add_nose(length=n["length_m"], kind="tangent", position=0.0)
    f = v["fins"]
    rocket.add_trapezoidal_fins(n=f["count"], root_chord=f["root_chord_m"], tip_chord=f["tip_chord_m"],
                                span=f["span_m"], position=f["position_m"], sweep_length=f["sweep_m"])
    return env, rocket


def fly(env, rocket, v: dict, rtol: float, atol_scale: float) -> tuple[float, float, Flight]:
    rail = v["rail"]
    c0, t0 = time.process_time(), time.perf_counter()
    flight = Flight(rocket=rocket, environment=env, rail_length=rail["length_m"],
                    inclination=rail["elevation_deg"], heading=rail["azimuth_deg"],
                    rtol=rtol, atol=[a * atol_scale for a in DEFAULT_ATOL], max_time=v["max_time_s"])
    return time.perf_counter() - t0, time.process_time() - c0, flight


def main() -> None:
    v = json.loads(open(sys.argv[1]).read())
    runs = json.loads(sys.argv[2])
    warnings.simplefilter("ignore")
    env, rocket = build(v)
    fly(env, rocket, v, 1e-6, 1.0)  # warm-up: RocketPy's Functions build their caches on first use
    for rtol, atol_scale, repeats in runs:
        best, cpu, flight = float("inf"), float("inf"), None
        for _ in range(int(repeats)):
            dt, dc, flight = fly(env, rocket, v, rtol, atol_scale)
            best, cpu = min(best, dt), min(cpu, dc)
        out = {"rtol": rtol, "atol_scale": atol_scale, "repeats": repeats, "best_s": best, "cpu_best_s": cpu,
               "apogee_agl_m": float(flight.apogee - env.elevation), "apogee_time_s": float(flight.apogee_time),
               "max_mach": float(flight.max_mach_number), "impact_x_m": float(flight.x_impact),
               "impact_y_m": float(flight.y_impact), "flight_time_s": float(flight.t_final),
               "steps": len(flight.time) if hasattr(flight, "time") else None}
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
