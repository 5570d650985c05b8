"""Case texts shared by several test files."""

#: A cheap case for Monte Carlo tests: a draggy sphere released at 2 km with a horizontal
#: speed, in a wind (no motor, so its flights take a few milliseconds).
SPHERE = """
name = "dropped sphere"
[launch]
latitude_deg = -34.5
longitude_deg = 20.3
[initial]
altitude_m = 2000.0
velocity_ned_m_s = [20.0, 0.0, 0.0]
[environment.wind]
speed_m_s = 5.0
from_deg = 270.0
[vehicle]
reference_diameter_m = 0.2
[vehicle.mass]
mass_kg = 5.0
inertia_kg_m2 = [0.02, 0.02, 0.02]
[aerodynamics]
cd = 0.5
[simulation]
rtol = 1e-6
atol = 1e-3
"""
