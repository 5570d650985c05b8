"""Measured flights (validation): Defiance Mk IV 2024, Bella Lui 2020 and NDRT 2020.

The cases are in the repository, validation/flights/<name>/ (case.toml, the thrust curve, the drag
curve, the measured record and the launch day's ERA5 file; RocketPy's flight archive, MIT: see the
README there). Each flight is compared with the measurement on its apogee and, where a record
exists, on its altitude curve, with RocketPy's published simulations of the same inputs beside it.

A flight's inputs are not all known: each case states its uncertain ones (site elevation,
propellant mass, the drag curve's range, the record's clock offset...) and a small Monte Carlo
over them gives the apogee band the data allow; the measured apogee is judged against that band
as well as against a fixed tolerance.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

import sdps
from sdps.validate._toml import tomllib
from sdps.validate.registry import CaseResult, Context, Skip, case

FT = 0.3048


@dataclass
class Uncertain:
    """An uncertain input: a ``[[montecarlo.vary]]`` table and where its spread comes from."""

    vary: dict
    why: str


@dataclass
class MeasuredFlight:
    name: str                       # folder under validation/flights
    title: str
    measured_apogee_m: float
    measured_source: str
    tolerance: float                # relative, on the apogee
    tolerance_why: str
    uncertain: list[Uncertain]
    rocketpy: list[tuple[str, float]] = field(default_factory=list)   # (source, simulated apogee AGL m)
    record: str | None = None       # the measured record's reader (a function name below)
    clock_offset_s: float = 0.0     # the record's clock may be off by up to this much (s)
    clock_why: str = ""
    weather: bool = False           # flies a weather file (needs the weather extra)
    quick: bool = False
    not_in_band: str = ""           # an uncertain input reported beside the band, not in it
    impulse_sd: float = 0.03        # relative sd of the motor's total impulse
    impulse_why: str = "the thrust curve's total impulse, 3 % sd (RocketPy states 3 to 3.3 % for these motors)"


def bella_lui_record(folder: Path) -> pd.DataFrame:
    """The filtered record: time (s, approximate), altitude AGL (m)."""
    raw = pd.read_csv(folder / "bella_lui_flight_data_filtered.csv")
    return pd.DataFrame({"time_s": raw["time aprox (s)"], "altitude_agl_m": raw["z (m)"]})


def ndrt_record(folder: Path) -> pd.DataFrame:
    """The Raven altimeter's altitude (ft AGL at 20 Hz, its own time base)."""
    raw = pd.read_csv(folder / "ndrt_2020_flight_data.csv", skipinitialspace=True)
    raw.columns = [c.strip() for c in raw.columns]
    df = raw[["Time (s)", "Altitude (Ft-AGL)"]].dropna()
    return pd.DataFrame({"time_s": df["Time (s)"].to_numpy(),
                         "altitude_agl_m": df["Altitude (Ft-AGL)"].to_numpy() * FT})


RECORDS = {"bella_lui": bella_lui_record, "ndrt": ndrt_record}

FLIGHTS = [
    MeasuredFlight(
        "defiance-mk4", "Defiance Mk IV 2024, N2O hybrid to 9.3 km (apogee only)",
        9308.32, "measured apogee AGL, RocketPy acceptance test (PR #1156)",
        0.015, "RocketPy's acceptance criterion for its measured flights (1.5 %); PR #1156 holds RocketPy's own "
        "model of this flight to 1 %, but sdps flies the thrust curve with an impulse-proportional propellant drain, "
        "not RocketPy's prescribed tank flow, and Barrowman constants for the normal force",
        [Uncertain({"key": "motor.propellant_mass_kg", "dist": "normal", "sd": 0.5},
                   "the N2O load is given as 17 kg without a tolerance: 0.5 kg sd (3 % of the load)"),
         Uncertain({"key": "aerodynamics.scale.cd", "dist": "normal", "relative_sd": 0.05},
                   "the drag curve stops at Mach 0.5 and is held above it while the flight reached Mach 1.3: "
                   "5 % sd, the spread RocketPy gives its Bella Lui curve"),
         Uncertain({"key": "launch.rail.elevation_deg", "dist": "truncated_normal", "sd": 1.0, "high": 90.0},
                   "rail inclination, 1 deg sd (as in RocketPy's dispersions)"),
         Uncertain({"key": "environment.wind.speed_m_s", "dist": "truncated_normal", "relative_sd": 0.3, "low": 0.0},
                   "the constant 3 m/s wind is a guess for the whole column: 30 % sd")],
        rocketpy=[("RocketPy notebook, stored output", 9238.009), ("RocketPy PR #1156 acceptance test", 9242.183)],
        quick=True,
        impulse_why="the measured thrust curve's total impulse (38,151 N s), 3 % sd: no tolerance is given, "
        "3 % is what RocketPy states for the commercial motors of the other two flights",
        not_in_band="site elevation: the notebook's 1,383.4 is flown as metres; read as feet (421.7 m, Ontario has "
        "no terrain above 700 m) it is a different flight, given beside the band (full suite)"),
    MeasuredFlight(
        "bella-lui-2020", "Bella Lui 2020, K828FJ solid, launch-day ERA5 weather",
        458.97, "maximum of the filtered flight record (RocketPy data, EPFL Rocket Team)",
        0.04, "RocketPy's criterion is 1.5 % with its full motor and rocket models; this case flies the curve motor "
        "and Barrowman constants: 4 %, as tests/test_weather_flights.py (the impulse's stated 3 % alone moves the "
        "apogee 6 %, see the band)",
        [Uncertain({"key": "aerodynamics.scale.cd", "dist": "normal", "relative_sd": 0.05},
                   "RocketPy's stated drag spread (scale factor 1 +- 5 %)"),
         Uncertain({"key": "motor.propellant_mass_kg", "dist": "normal", "relative_sd": 0.03},
                   "the propellant mass (1.45 kg in the .eng file; RocketPy's test comments 1.373 kg): 3 % sd, "
                   "the impulse spread RocketPy states"),
         Uncertain({"key": "launch.elevation_m", "dist": "normal", "sd": 10.0},
                   "site elevation 407 m against the ERA5 grid's surface: 10 m sd"),
         Uncertain({"key": "launch.rail.elevation_deg", "dist": "truncated_normal", "sd": 1.0, "high": 90.0},
                   "rail inclination 89 +- 1 deg (RocketPy)"),
         Uncertain({"key": "launch.rail.azimuth_deg", "dist": "normal", "sd": 5.0}, "heading 45 +- 5 deg (RocketPy)")],
        record="bella_lui", clock_offset_s=0.2,
        clock_why="the record's time column is 'time aprox (s)': up to 0.2 s either way", weather=True, quick=True),
    MeasuredFlight(
        "ndrt-2020", "NDRT 2020, L1395 solid with dual deployment, launch-day ERA5 weather",
        4331.88 * FT, "maximum of the Raven altimeter record, 4,331.88 ft (RocketPy data, Notre Dame Rocket Team)",
        0.04, "as Bella Lui: RocketPy's 1.5 % is for its full models; the curve motor and Barrowman constants here: "
        "4 %, as tests/test_weather_flights.py (the impulse's stated 3.3 % alone moves the apogee 4 %)",
        [Uncertain({"key": "aerodynamics.scale.cd", "dist": "normal", "relative_sd": 0.033},
                   "RocketPy's scale factor 1 +- 3.3 % on the constant Cd (its Cd +- 0.1 would be 23 %, a range "
                   "the apogee of 1.3 km excludes)"),
         Uncertain({"key": "motor.propellant_mass_kg", "dist": "normal", "relative_sd": 0.033},
                   "the impulse spread RocketPy states (3.3 %), as a propellant mass spread"),
         Uncertain({"key": "launch.rail.elevation_deg", "dist": "truncated_normal", "sd": 1.0, "high": 90.0},
                   "rail inclination 90 +- 1 deg (RocketPy)"),
         Uncertain({"key": "launch.rail.azimuth_deg", "dist": "normal", "sd": 3.0}, "heading 181 +- 3 deg (RocketPy)")],
        record="ndrt", clock_offset_s=0.1,
        clock_why="the altimeter's altitude samples start at 0.044 s on their own time base: up to 0.1 s",
        weather=True, quick=True, impulse_sd=0.033, impulse_why="the L1395's total impulse, 3.3 % sd (RocketPy)",
        not_in_band="the pitch inertia (83.351 kg m^2 +- 30 % in RocketPy) is not dispersed: alone it breaks the "
        "triangle inequality with the roll and yaw inertias, and it hardly moves the apogee"),
]


def load(ctx: Context, f: MeasuredFlight) -> tuple[dict, Path]:
    folder = ctx.root / "validation" / "flights" / f.name
    if f.weather:
        try:
            import xarray  # noqa: F401
        except ImportError:
            raise Skip("the launch-day weather needs the weather extra (pip install 'sdps[weather]': xarray)")
    return tomllib.loads((folder / "case.toml").read_text()), folder


def fly(case_dict: dict, folder: Path, record: bool = True) -> sdps.Flight:
    return sdps.simulate(sdps.load_case(case_dict, base_dir=folder), record=record)


def apogee_band(case_dict: dict, folder: Path, f: MeasuredFlight, samples: int) -> dict:
    """The apogee over the stated uncertain inputs (a Monte Carlo of ``samples`` flights)."""
    c = copy.deepcopy(case_dict)
    c["montecarlo"] = {"samples": samples, "seed": 21, "vary": [u.vary for u in f.uncertain]}
    result = sdps.monte_carlo(sdps.load_case(c, base_dir=folder), samples=samples, threads=0)
    table = result.table
    ok = table[table["status"] == "ok"]["apogee_agl_m"].to_numpy()
    lo, hi = np.percentile(ok, [2.5, 97.5])
    return {"samples": samples, "flown": int(len(ok)), "mean_m": float(ok.mean()), "sd_m": float(ok.std(ddof=1)),
            "p2_5_m": float(lo), "p97_5_m": float(hi), "min_m": float(ok.min()), "max_m": float(ok.max())}


def scaled_curve(source: Path, factor: float, folder: Path) -> Path:
    """A copy of a thrust-curve file (.eng or headerless CSV) with every thrust times ``factor``."""
    out = []
    header_seen = source.suffix.lower() != ".eng"
    for line in source.read_text().splitlines():
        text = line.strip()
        if not text or text.startswith(";") or text.startswith("#") or not header_seen:
            if text and not text.startswith(";") and not text.startswith("#"):
                header_seen = True  # the .eng header line (name, diameter, length, delays, masses, maker)
            out.append(line)
            continue
        sep = "," if "," in text else None
        t, f = text.split(sep)[:2]
        out.append(f"{t}{sep or ' '}{float(f) * factor:.6f}")
    path = folder / f"{source.stem}-x{factor:.4f}{source.suffix}"
    path.write_text("\n".join(out) + "\n")
    return path


def impulse_sensitivity(case_dict: dict, folder: Path, rel_sd: float) -> dict:
    """The apogee at the total impulse 1 -+ rel_sd (the thrust curve scaled; propellant unchanged)."""
    import tempfile

    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for sign in (-1, 1):
            c = copy.deepcopy(case_dict)
            c["motor"]["file"] = str(scaled_curve(folder / case_dict["motor"]["file"], 1 + sign * rel_sd, Path(tmp)))
            out[sign] = fly(c, folder, record=False).summary["apogee_agl_m"]
    return {"impulse_rel_sd": rel_sd, "apogee_low_impulse_m": out[-1], "apogee_high_impulse_m": out[1],
            "apogee_per_sd_m": 0.5 * (out[1] - out[-1])}


def curve_rms(h: pd.DataFrame, rec: pd.DataFrame, offset_s: float, until_s: float) -> float:
    """RMS of sdps's altitude minus the record's at the record's times, its clock shifted by
    ``offset_s``, from launch to ``until_s`` (both on sdps's clock)."""
    t = rec["time_s"].to_numpy() + offset_s
    keep = (t >= 0) & (t <= until_s)
    ours = np.interp(t[keep], h["time_s"], h["altitude_agl_m"])
    return float(np.sqrt(np.mean((ours - rec["altitude_agl_m"].to_numpy()[keep]) ** 2)))


def run_flight(ctx: Context, r: CaseResult, f: MeasuredFlight) -> None:
    case_dict, folder = load(ctx, f)
    flight = fly(case_dict, folder)
    s = flight.summary
    apogee = s["apogee_agl_m"]
    r.data["summary"] = {k: s.get(k) for k in ("apogee_agl_m", "apogee_time_s", "max_speed_m_s", "max_mach",
                                                "rail_exit_speed_m_s", "impact_speed_m_s", "flight_time_s")}
    r.data["warnings"] = [w.get("code") for w in s.get("warnings", [])]
    r.check("apogee AGL", apogee, f.measured_apogee_m, source=f.measured_source, tolerance=f.tolerance,
            justification=f.tolerance_why, unit="m", relative=True)
    for source, value in f.rocketpy:
        r.check("apogee AGL against RocketPy's run of the same inputs", apogee, value, source=source, tolerance=0.01,
                justification="code-to-code on the same inputs: the two codes' motor-mass and normal-force models "
                "differ (1 %)", unit="m", relative=True)
    samples = 40 if ctx.quick else 200
    band = apogee_band(case_dict, folder, f, samples)
    if f.impulse_sd:
        sens = impulse_sensitivity(case_dict, folder, f.impulse_sd)
        # The impulse cannot be dispersed by the Monte Carlo (a thrust curve has no numeric key): its
        # effect, linearised from two flights at -+1 sd, is added in quadrature to the sampled spread.
        sd = math.hypot(band["sd_m"], sens["apogee_per_sd_m"])
        band.update(impulse=sens, sd_sampled_m=band["sd_m"], sd_m=sd, p2_5_m=band["mean_m"] - 1.96 * sd,
                    p97_5_m=band["mean_m"] + 1.96 * sd)
    r.data["apogee_band"] = band
    r.data["uncertain_inputs"] = [dict(u.vary, why=u.why) for u in f.uncertain]
    outside = max(0.0, band["p2_5_m"] - f.measured_apogee_m, f.measured_apogee_m - band["p97_5_m"])
    r.check("measured apogee outside sdps's 95 % band over the uncertain inputs", outside, 0.0,
            source=f"{band['samples']} flights; band {band['p2_5_m']:,.1f} to {band['p97_5_m']:,.1f} m",
            tolerance=0.0, justification="the band is what the stated uncertain inputs allow: a measured apogee inside "
            "it is explained by them", unit="m")
    lines = [f"Uncertain inputs (the band's Monte Carlo, {band['samples']} flights, seed 21):", ""]
    lines += [f"- `{u.vary['key']}` ({u.vary['dist']}): {u.why}" for u in f.uncertain]
    if f.impulse_sd:
        lines.append(f"- total impulse: {f.impulse_why}; flown at -+1 sd (the curve scaled), "
                     f"{band['impulse']['apogee_per_sd_m']:+.1f} m per sd, added in quadrature to the sampled sd "
                     f"({band['sd_sampled_m']:.1f} m)")
    if f.not_in_band:
        lines.append(f"- {f.not_in_band}")
    if f.clock_offset_s:
        lines.append(f"- the record's clock offset: {f.clock_why} (the altitude curve is compared at the best "
                     "offset in that range)")
    lines.append("")
    lines.append(f"Apogee band: mean {band['mean_m']:,.1f} m, sd {band['sd_m']:,.1f} m, 95 % from "
                 f"{band['p2_5_m']:,.1f} to {band['p97_5_m']:,.1f} m; measured {f.measured_apogee_m:,.1f} m, "
                 f"sdps nominal {apogee:,.1f} m.")
    r.notes.append("\n".join(lines))
    newer = ctx.shared / "weather" / "ndrt_2020_weather_data_ERA5_new.nc" if ctx.shared else None
    if f.name == "ndrt-2020" and newer is not None and newer.is_file():
        # The same day in ERA5's newer download layout (more levels; 2.4 MB, kept in ../shared only).
        other = copy.deepcopy(case_dict)
        other["environment"]["weather"]["file"] = str(newer)
        apogee_newer = fly(other, folder, record=False).summary["apogee_agl_m"]
        r.check("apogee AGL with the newer ERA5 file of the day", apogee_newer, f.measured_apogee_m,
                source=f"{f.measured_source}; weather ../shared/validation/weather/{newer.name}",
                tolerance=f.tolerance, justification=f.tolerance_why, unit="m", relative=True)
    if f.name == "defiance-mk4" and not ctx.quick:
        feet = copy.deepcopy(case_dict)
        feet["launch"]["elevation_m"] = 1383.4 * FT
        r.data["elevation_as_feet"] = {"elevation_m": 1383.4 * FT,
                                       "apogee_agl_m": fly(feet, folder, record=False).summary["apogee_agl_m"]}
        r.notes.append(f"With the site elevation read as feet ({1383.4 * FT:.1f} m) the apogee is "
                       f"{r.data['elevation_as_feet']['apogee_agl_m']:,.1f} m AGL.")
    rec = None
    if f.record:
        rec = RECORDS[f.record](folder)
        peak = float(rec["time_s"].iloc[int(rec["altitude_agl_m"].idxmax())])
        offsets = np.linspace(-f.clock_offset_s, f.clock_offset_s, 9)
        rms = [curve_rms(flight.history, rec, o, peak + o) for o in offsets]
        best = int(np.argmin(rms))
        r.data["ascent_curve"] = {"rms_at_zero_offset_m": rms[len(rms) // 2], "best_offset_s": float(offsets[best]),
                                  "rms_at_best_offset_m": rms[best]}
        r.check("altitude curve over the ascent, RMS of sdps - record", rms[best], 0.0,
                source=f"the measured record, clock offset {offsets[best]:+.2f} s (best in +-{f.clock_offset_s} s)",
                tolerance=f.tolerance * f.measured_apogee_m, justification="the apogee's tolerance, as a height: a "
                "curve within it everywhere on average", unit="m")
        r.check("time of apogee", s["apogee_time_s"], peak + offsets[best], source="the measured record",
                tolerance=0.05,
                justification="RocketPy's criterion 2 % plus the curve's flat top: a record within 1 m of its "
                "apogee for +-0.45 s (g t^2 / 2 = 1 m), 3-4 % of these apogee times", unit="s", relative=True)
        if f.name == "bella-lui-2020":
            falling = rec[(rec["time_s"] > peak + 5) & (rec["altitude_agl_m"] > 50)]
            rate = -np.polyfit(falling["time_s"], falling["altitude_agl_m"], 1)[0]
            ours = flight.history[(flight.history["time_s"] > s["apogee_time_s"] + 5)
                                  & (flight.history["altitude_agl_m"] > 50)]
            our_rate = -np.polyfit(ours["time_s"], ours["altitude_agl_m"], 1)[0]
            r.check("descent rate under the drogue", our_rate, rate, source="slope of the record from 5 s after apogee "
                    "to 50 m AGL", tolerance=0.1, justification="the drogue's CdS is stated +- 20 %, which is +- 10 % "
                    "in the descent rate (v ~ CdS^-1/2)", unit="m/s", relative=True)
    if ctx.plots:
        r.plots.append(plot_flight(ctx.plot_path(r.name, "altitude"), f, flight, rec, band))


def plot_flight(path: Path, f: MeasuredFlight, flight: sdps.Flight, rec: pd.DataFrame | None, band: dict) -> Path:
    import matplotlib.pyplot as plt

    h = flight.history
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    ax.plot(h["time_s"], h["altitude_agl_m"], color="k", label="sdps")
    if rec is not None:
        ax.plot(rec["time_s"], rec["altitude_agl_m"], color="tab:orange", lw=1.0, label="measured record")
    t_apo = flight.summary["apogee_time_s"]
    ax.errorbar([t_apo], [band["mean_m"]], yerr=[[band["mean_m"] - band["p2_5_m"]], [band["p97_5_m"] - band["mean_m"]]],
                fmt="o", color="tab:blue", capsize=4, ms=3, label="sdps apogee, 95 % band of the uncertain inputs")
    ax.axhline(f.measured_apogee_m, color="tab:red", ls="--", lw=0.8,
               label=f"measured apogee {f.measured_apogee_m:,.0f} m")
    for i, (source, value) in enumerate(f.rocketpy):
        ax.plot([t_apo + 2 + i], [value], "s", ms=4, label=f"{source}: {value:,.0f} m")
    ax.set(xlabel="time (s)", ylabel="altitude AGL (m)", title=f.title)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _register(f: MeasuredFlight) -> None:
    @case(f"flight-{f.name}", "flights", f.title, quick=f.quick, cost_s=2.0)
    def run(ctx: Context, r: CaseResult) -> None:
        run_flight(ctx, r, f)


for _f in FLIGHTS:
    _register(_f)

__all__ = ["FLIGHTS", "MeasuredFlight", "Uncertain", "run_flight", "curve_rms", "apogee_band"]
