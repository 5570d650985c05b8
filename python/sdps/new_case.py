"""A commented starting case around a motor of the database (``sdps new``).

The vehicle is sized from the motor by rules of thumb of amateur high-power rocketry, then checked
by flying it: the body is the motor's diameter plus room for centring rings, the nose an ogive of
four calibres, the body the motor's length plus six calibres for recovery and avionics, the fins
trapezoidal at the aft end. The fin span is then the smallest (in steps of 5 % of the body
diameter) that gives a static margin of at least ``MIN_MARGIN_CAL`` at rail exit, and the rail the
shortest of ``RAIL_LENGTHS_M`` that gives a rail-exit speed of at least ``MIN_RAIL_EXIT_M_S`` (a
common range-safety rule). The parachute gives ``DESCENT_SPEED_M_S`` at sea level with the
burnout mass at the pad (terminal speed v = sqrt(2 m g / (rho Cd A)), rho of the US Standard
Atmosphere 1976 and g of the J2 model there).

This is a starting point that flies, not a design: every key has a comment saying what to change.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass

from sdps.errors import InputError

DEFAULT_MOTOR = "AeroTech H128W"
MIN_MARGIN_CAL = 1.5
MIN_RAIL_EXIT_M_S = 15.0
RAIL_LENGTHS_M = (1.5, 2.4, 3.0, 4.5, 6.0, 9.0, 12.0)
DESCENT_SPEED_M_S = 6.0
PARACHUTE_CD = 0.8
#: The pad of the starting case (Spaceport America, New Mexico): latitude, longitude (deg), altitude (m MSL).
PAD = (32.990, -106.975, 1401.0)


@dataclass
class Sizing:
    body_d: float
    wall: float
    nose_len: float
    body_len: float
    motor_d: float
    motor_len: float
    fin_count: int
    root: float
    tip: float
    sweep: float
    fin_t: float
    span: float
    rail_m: float
    chute_d: float
    payload_kg: float
    material: str
    small: bool


def _mm(x: float) -> float:
    """Rounded to whole millimetres (sizes a builder can buy or cut)."""
    return round(x * 1000.0) / 1000.0


def initial_sizing(motor) -> Sizing:
    d = motor.diameter_m
    body = _mm(max(1.35 * d, d + 0.012))
    small = body < 0.06
    wall = 0.0005 if body < 0.03 else 0.0012 if small else 0.002
    return Sizing(body_d=body, wall=wall, nose_len=_mm(4 * body), body_len=_mm(max(motor.length_m + 8 * body, 14 * body)),
                  motor_d=d, motor_len=motor.length_m, fin_count=3 if body < 0.076 else 4,
                  root=_mm(2 * body), tip=_mm(body), sweep=_mm(body), fin_t=0.003 if small else 0.0048,
                  span=_mm(0.6 * body), rail_m=RAIL_LENGTHS_M[0], chute_d=0.3,
                  payload_kg=round(max(0.01, 0.5 * motor.total_mass_kg), 3),
                  material="kraft_phenolic" if small else "fiberglass", small=small)


def case_text(name: str, motor, s: Sizing) -> str:
    """The case file: every value from the sizing ``s``, every key commented."""
    d, r = s.body_d, s.body_d / 2
    aft = s.nose_len + s.body_len
    tube_od = _mm(s.motor_d + 0.003)
    ring_t = 0.003 if s.small else 0.006
    inner_d = d - 2 * s.wall
    fins_at = aft - s.root
    bay = s.nose_len + 0.5 * d
    guide = ("launch_lug", 0.03 if s.small else 0.05) if s.small else ("rail_button", 0.0)
    guides = []
    if guide[0] == "launch_lug":
        guides.append(f"""[[vehicle.components]]
name = "lug"                     # the rod or rail guide; use rail buttons above 60 mm
shape = "launch_lug"
position_m = {_mm(fins_at - 0.05):.3f}
length_m = {guide[1]:.3f}
outer_diameter_m = 0.007
wall_m = 0.001
material = "cardboard"
""")
    else:
        for label, at in (("fore", _mm(s.nose_len + 0.45 * s.body_len)), ("aft", _mm(aft - 0.05))):
            guides.append(f"""[[vehicle.components]]
name = "{label}_button"              # 1010-size rail button (OpenRocket's default dimensions)
shape = "rail_button"
position_m = {at:.3f}
outer_diameter_m = 0.0097
inner_diameter_m = 0.008
height_m = 0.0097
base_height_m = 0.002
flange_height_m = 0.002
material = "delrin"
""")
    material = s.material
    slug = re.sub(r"[^A-Za-z0-9]+", "-", name).strip("-").lower() or "rocket"
    return f"""# {name}: a starting case written by `sdps new` around the {motor.manufacturer} {motor.designation}
# ({motor.total_impulse_ns:.0f} N s, {motor.diameter_m * 1000:.0f} x {motor.length_m * 1000:.0f} mm,
# {motor.total_mass_kg:.3f} kg loaded). Sized by rules of thumb and checked by flying it: a static
# margin of at least {MIN_MARGIN_CAL} calibres at rail exit, at least {MIN_RAIL_EXIT_M_S:.0f} m/s off the rail,
# {DESCENT_SPEED_M_S:.0f} m/s under the parachute. Change every value to your own vehicle.
#
# Run:         sdps run {slug}.toml -o out/{slug} --plots
# Dispersion:  sdps montecarlo {slug}.toml -n 200
# Other motor: sdps motors search TEXT, then motor.designation below.
name = "{name}"

[launch]
latitude_deg = {PAD[0]:.3f}            # the pad: here Spaceport America, New Mexico
longitude_deg = {PAD[1]:.3f}
elevation_m = {PAD[2]:.1f}             # pad altitude above mean sea level, m
[launch.rail]
length_m = {s.rail_m:.1f}                 # the shortest rail giving {MIN_RAIL_EXIT_M_S:.0f} m/s at its end
elevation_deg = 85.0             # from the horizontal
azimuth_deg = 0.0                # direction the rail points, deg from north

[environment.wind]
speed_m_s = 3.0                  # steady surface wind
from_deg = 270.0                 # where it comes from (270: a west wind)

[vehicle]
reference_diameter_m = {d:.3f}

# The outer body: nose, body tube, fins. Stations (position_m) are m aft of the nose tip.
[[vehicle.components]]
name = "nose"
shape = "tangent_ogive"          # or conical, von_karman, lv_haack, elliptical, power_series, ...
length_m = {s.nose_len:.3f}
outer_diameter_m = {d:.3f}
wall_m = {s.wall:.4f}
material = "{'pla' if s.small else 'fiberglass'}"

[[vehicle.components]]
name = "body"
shape = "tube"
position_m = {s.nose_len:.3f}
length_m = {s.body_len:.3f}
outer_diameter_m = {d:.3f}
wall_m = {s.wall:.4f}
material = "{material}"

[[vehicle.components]]
name = "fins"
shape = "trapezoidal_fins"
position_m = {fins_at:.3f}             # root leading edge; the fins end at the aft end
count = {s.fin_count}
root_chord_m = {s.root:.3f}
tip_chord_m = {s.tip:.3f}
span_m = {s.span:.3f}                  # sized for the static margin: change with care
sweep_m = {s.sweep:.3f}                 # tip leading edge aft of the root leading edge
thickness_m = {s.fin_t:.4f}
cross_section = "rounded"
material = "{'plywood' if s.small else 'fiberglass'}"

{chr(10).join(guides)}
# Inside: motor mount, rings, recovery and payload (mass only; they do not shape the body).
[[vehicle.components]]
name = "motor_tube"
shape = "tube"
position_m = {aft - s.motor_len:.3f}
length_m = {s.motor_len:.3f}
outer_diameter_m = {tube_od:.3f}
inner_diameter_m = {_mm(s.motor_d + 0.0005):.4f}
material = "kraft_phenolic"

[[vehicle.components]]
name = "forward_ring"
shape = "tube"
position_m = {aft - s.motor_len:.3f}
length_m = {ring_t:.3f}
outer_diameter_m = {inner_d:.4f}
inner_diameter_m = {tube_od:.3f}
material = "plywood"

[[vehicle.components]]
name = "aft_ring"
shape = "tube"
position_m = {aft - ring_t - 0.005:.3f}
length_m = {ring_t:.3f}
outer_diameter_m = {inner_d:.4f}
inner_diameter_m = {tube_od:.3f}
material = "plywood"

[[vehicle.components]]
name = "payload"                 # avionics and payload: put your own mass and station here
shape = "point_mass"
position_m = {bay:.3f}
mass_kg = {s.payload_kg:.3f}

[[vehicle.components]]
name = "parachute"
shape = "parachute"              # packed: a solid cylinder in the budget
position_m = {_mm(s.nose_len + 1.5 * d):.3f}
length_m = {_mm(1.5 * d):.3f}
outer_diameter_m = {_mm(0.9 * inner_d):.3f}
mass_kg = {round(0.1 * s.chute_d ** 2 + 0.02, 3):.3f}
canopy_diameter_m = {s.chute_d:.2f}

[motor]
kind = "curve"
designation = "{motor.path.stem}"   # from the motor database; its hardware mass is added at the motor
# nozzle_exit_station_m = {aft:.3f}   # default: the aft end (no overhang)

[[recovery.parachutes]]
name = "main"
cd = {PARACHUTE_CD}
diameter_m = {s.chute_d:.2f}               # {DESCENT_SPEED_M_S:.0f} m/s at the pad's altitude with the empty vehicle
trigger = "apogee"               # or "altitude" (altitude_m) for a main under a drogue
delay_s = 1.0

[simulation]
max_time_s = 1200.0
output_step_s = 0.05

# `sdps montecarlo` draws these; `sdps run` flies their centre.
[montecarlo]
samples = 200
seed = 1

[[montecarlo.vary]]
key = "aerodynamics.scale.cd"    # the drag estimate, 10 % (1 sd)
dist = "normal"
mean = 1.0
sd = 0.10

[[montecarlo.vary]]
key = "launch.rail.elevation_deg"
dist = "truncated_normal"
sd = 1.0
high = 90.0

[[montecarlo.vary]]
key = "environment.wind.speed_m_s"
dist = "uniform"
low = 0.0
high = 6.0

[[montecarlo.vary]]
key = "environment.wind.from_deg"
dist = "uniform_direction"

[[montecarlo.vary]]
key = "vehicle.components.payload.mass_kg"
dist = "normal"
relative_sd = 0.05

[[montecarlo.vary]]
key = "recovery.parachutes.main.cd"
dist = "normal"
relative_sd = 0.1

[[montecarlo.fail]]
what = "recovery.parachutes.main"   # the parachute does not open: a ballistic impact
probability = 0.01
"""


def _fly(text: str) -> dict:
    import sdps

    case = tomllib.loads(text)
    return sdps.simulate(case, record=False).summary


def new_case(name: str, motor: str | None = None) -> tuple[str, dict]:
    """The case text and the summary of its flight; raises InputError for an unknown motor."""
    from sdps.commands.motors import find
    from sdps.vehicle import budget

    if not name.strip():
        raise InputError("sdps new: NAME: expected a name for the rocket")
    entry = find(motor or DEFAULT_MOTOR)
    if not (entry.diameter_m > 0 and entry.length_m > 0 and entry.total_mass_kg > entry.propellant_mass_kg > 0):
        raise InputError(f"sdps new --motor {motor}: the database gives no size or masses for it; "
                         "write the case by hand with motor.hardware_mass_kg and motor.length_m")
    from sdps.env import atmosphere, gravity

    s = initial_sizing(entry)
    rho = float(atmosphere(PAD[2]).density_kg_m3)
    g = float(gravity(PAD[0], PAD[2], model="j2").magnitude_m_s2)

    def chute_for_empty_vehicle() -> float:
        empty = budget(tomllib.loads(case_text(name, entry, s)))["burnout"]["mass_kg"]
        area = 2 * empty * g / (rho * PARACHUTE_CD * DESCENT_SPEED_M_S ** 2)
        return math.ceil(math.sqrt(4 * area / math.pi) * 20) / 20  # up to the next 5 cm

    # The chute's mass is in the vehicle and a longer body weighs more: size both until they agree.
    for i in range(6):
        chute = chute_for_empty_vehicle()
        if i > 0 and chute == s.chute_d:
            break
        s.chute_d = chute
        summary = _fly(case_text(name, entry, s))
        while (summary.get("static_margin_at_rail_exit_cal") or 0.0) < MIN_MARGIN_CAL:
            if s.span > 3 * s.body_d:
                s.body_len = _mm(s.body_len + s.body_d)  # a longer body moves the CG forward of the fins
                s.span = _mm(s.body_d)
            else:
                s.span = _mm(s.span + 0.05 * s.body_d)
            if s.body_len > 40 * s.body_d:
                raise InputError(f"sdps new --motor {entry.path.stem}: no stable vehicle of this layout found")
            summary = _fly(case_text(name, entry, s))
    for rail in RAIL_LENGTHS_M:
        s.rail_m = rail
        summary = _fly(case_text(name, entry, s))
        if (summary.get("rail_exit_speed_m_s") or 0.0) >= MIN_RAIL_EXIT_M_S:
            break
    return case_text(name, entry, s), summary
