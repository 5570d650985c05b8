"""The paper's monthly dispersion studies: one Monte Carlo per month of a
multi-year weather file, the landing ellipse of each month on one map, and a
per-month table of wind statistics and landing dispersion.

For each month ``m`` the case's ``[environment.weather]`` becomes
``ensemble = "times", month = m`` (with ``hour_utc`` when given): its profiles
are every time of that month in the file, all years together, and every sample
of the month's Monte Carlo flies one of them, drawn uniformly as one of its
inputs (``environment.weather.member``, :mod:`sdps.weather.case`). The case's
own ``[[montecarlo.vary]]`` and ``[[montecarlo.fail]]`` stay; a vary of
``environment.weather.member`` is replaced by the month's draw. Every month runs
with the same seed, so apart from the weather a sample's draws are the same in
every month (common random numbers: the months differ by their winds only).

Why an outer loop over months rather than a case key: a case is one Monte Carlo
plan whose samples are a pure function of (seed, index); twelve plans of
different ensembles are twelve runs, each resumable in its own folder
(``OUT/month-MM``), and the case stays valid for a single month.

>>> from sdps.weather import monthly_dispersion
>>> result = monthly_dispersion("case.toml", months=[6, 7, 8], samples=200,
...                             output="out/case-months")          # doctest: +SKIP
>>> result.table                                                   # doctest: +SKIP
>>> result.plot().savefig("months.png")                            # doctest: +SKIP
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np
import pandas as pd

from sdps import _core
from sdps.errors import InputError

__all__ = ["MonthlyDispersion", "monthly_dispersion", "parse_months", "WIND_HEIGHTS_AGL_M"]

#: Heights above the pad of the per-month wind columns, m.
WIND_HEIGHTS_AGL_M = (10.0, 1000.0, 3000.0)


def parse_months(text: str | Iterable[int] | None) -> list[int] | None:
    """``"1-12"``, ``"6,7,8"``, ``"12,1-2"`` or a list of ints -> sorted months; None stays None."""
    if text is None:
        return None
    if isinstance(text, str):
        months: list[int] = []
        for part in text.split(","):
            part = part.strip()
            m = re.fullmatch(r"(\d{1,2})(?:-(\d{1,2}))?", part)
            if not m:
                raise InputError(f"--months = {text!r}: expected months 1 to 12 as a list and ranges, e.g. 1-12 "
                                 "or 6,7,8", key="months", value=text, expected="months 1 to 12, e.g. 1-12 or 6,7,8")
            a, b = int(m.group(1)), int(m.group(2) or m.group(1))
            months += list(range(a, b + 1)) if a <= b else list(range(a, 13)) + list(range(1, b + 1))
    else:
        months = [int(m) for m in text]
    bad = [m for m in months if not 1 <= m <= 12]
    if bad or not months:
        raise InputError(f"months = {text!r}: expected months 1 to 12", key="months", value=str(text),
                         expected="months 1 to 12")
    return sorted(set(months))


@dataclass
class MonthlyDispersion:
    """The Monte Carlo of each month (``results[m]``), the per-month table and
    the folder the runs were written to."""

    months: list[int]
    results: dict
    table: pd.DataFrame
    probability: float = 0.95
    output: Path | None = None
    files: list = field(default_factory=list)

    def runs(self) -> list[tuple[int, pd.DataFrame, dict]]:
        return [(m, self.results[m].table, self.results[m].summary) for m in self.months]

    def plot(self, probability: float | None = None, **kwargs):
        """The landing ellipse of every month on one map (see
        :func:`sdps.dispersion_plots.monthly_dispersion_map`)."""
        from sdps.dispersion_plots import monthly_dispersion_map

        return monthly_dispersion_map(self.runs(), probability=probability or self.probability, **kwargs)

    def save(self, outdir, formats: Sequence[str] = ("png", "svg"), dpi: int = 100, **kwargs) -> list[Path]:
        """Writes ``months.csv`` and the ``monthly_dispersion_map`` figure; returns the paths."""
        from sdps.plots import save_figures

        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        csv = outdir / "months.csv"
        self.table.to_csv(csv, index=False)
        figures = save_figures([("monthly_dispersion_map", lambda: self.plot(**kwargs))], outdir,
                               [f.lower().lstrip(".") for f in formats], dpi)
        return [csv, *figures]


def _raw_tree(case, base_dir) -> tuple[dict, str]:
    """The case as a tree, its weather not yet prepared, and its base folder."""
    if isinstance(case, _core.Case):
        loaded = case
    elif isinstance(case, dict):
        loaded = _core.load_case_json(json.dumps(case, allow_nan=False),
                                      str(base_dir if base_dir is not None else Path.cwd()))
    else:
        path = Path(case)
        if not path.exists():
            raise InputError(f"case file {str(path)!r} does not exist", path=str(path))
        if path.suffix.lower() == ".ork":
            raise InputError(f"{path}: a monthly dispersion needs a case with [environment.weather]; import the "
                             "design with `sdps import-ork` and add the section", path=str(path))
        loaded = _core.load_case_file(str(path))
    return json.loads(loaded.to_json()), loaded.base_dir


def _month_tree(tree: dict, month: int, hour_utc: int | None, samples: int | None) -> dict:
    out = json.loads(json.dumps(tree))
    weather = dict(out["environment"]["weather"])
    for k in ("profiles", "member", "time"):
        weather.pop(k, None)
    weather["ensemble"] = "times"
    weather["month"] = month
    if hour_utc is not None:
        weather["hour_utc"] = int(hour_utc)
    out["environment"]["weather"] = weather
    mc = out.get("montecarlo") or {}
    mc["vary"] = [v for v in (mc.get("vary") or []) if v.get("key") != "environment.weather.member"]
    if samples is not None:
        mc["samples"] = int(samples)
    out["montecarlo"] = mc
    return out


def _wind_columns(profile_files: Sequence[str], ground_m: float, heights: Sequence[float]) -> dict:
    """Mean wind speed, and the mean and sd of the east and north wind, over a month's profiles."""
    from sdps.weather.profile import Profile

    east, north = [], []
    for f in profile_files:
        p = Profile.from_csv(f)
        z = ground_m + np.asarray(heights, dtype=float)
        east.append(np.interp(z, p.altitude_m, p.wind_east_m_s))
        north.append(np.interp(z, p.altitude_m, p.wind_north_m_s))
    east_a, north_a = np.array(east), np.array(north)
    ddof = 1 if len(profile_files) > 1 else 0
    out = {}
    for k, h in enumerate(heights):
        tag = f"{h:g}m"
        out[f"wind_speed_mean_{tag}_m_s"] = float(np.hypot(east_a[:, k], north_a[:, k]).mean())
        out[f"wind_east_mean_{tag}_m_s"] = float(east_a[:, k].mean())
        out[f"wind_north_mean_{tag}_m_s"] = float(north_a[:, k].mean())
        out[f"wind_east_sd_{tag}_m_s"] = float(east_a[:, k].std(ddof=ddof))
        out[f"wind_north_sd_{tag}_m_s"] = float(north_a[:, k].std(ddof=ddof))
    return out


def _dispersion_columns(table: pd.DataFrame, probability: float) -> dict:
    from sdps.dispersion_plots import impact_points
    from sdps.ellipses import dispersion_ellipses

    ok = table[~table["failed"].astype(bool)] if "failed" in table else table
    out = {"samples": int(len(table)), "failed": int(len(table) - len(ok)),
           "apogee_mean_m": float(ok["apogee_agl_m"].mean()) if len(ok) else math.nan,
           "apogee_sd_m": float(ok["apogee_agl_m"].std(ddof=1)) if len(ok) > 1 else math.nan}
    pts = impact_points(table)
    out["impacts"] = int(len(pts))
    out["impact_distance_mean_m"] = float(pts["impact_distance_m"].mean()) if len(pts) else math.nan
    tag = f"{100 * probability:g}"
    if len(pts) >= 3:
        ell = dispersion_ellipses(pts["impact_north_m"], pts["impact_east_m"], [probability])[0]
        out.update({"impact_north_mean_m": ell["center_north_m"], "impact_east_mean_m": ell["center_east_m"],
                    f"ellipse_{tag}_semi_major_m": ell["semi_major_m"],
                    f"ellipse_{tag}_semi_minor_m": ell["semi_minor_m"],
                    f"ellipse_{tag}_orientation_deg": ell["orientation_deg"]})
    else:
        out.update({"impact_north_mean_m": float(pts["impact_north_m"].mean()) if len(pts) else math.nan,
                    "impact_east_mean_m": float(pts["impact_east_m"].mean()) if len(pts) else math.nan,
                    f"ellipse_{tag}_semi_major_m": math.nan, f"ellipse_{tag}_semi_minor_m": math.nan,
                    f"ellipse_{tag}_orientation_deg": math.nan})
    return out


def _file_months(path: Path, hour_utc: int | None) -> list[int]:
    from sdps.weather.grid import GridFile

    times = GridFile(path).times()
    if hour_utc is not None:
        times = times[(times - times.astype("datetime64[D]")).astype("timedelta64[h]").astype(int) == int(hour_utc)]
    return sorted({int(m) for m in times.astype("datetime64[M]").astype(int) % 12 + 1})


def monthly_dispersion(case, months=None, samples: int | None = None, seed: int | None = None,
                       hour_utc: int | None = None, output=None, probability: float = 0.95,
                       wind_heights_agl_m: Sequence[float] = WIND_HEIGHTS_AGL_M, base_dir=None,
                       resume: bool = False, overwrite: bool = False, threads: int = 0, progress=None,
                       **monte_carlo_options) -> MonthlyDispersion:
    """Flies the case's Monte Carlo once per month of its weather file.

    - ``months``: a list or text such as ``"1-12"`` (default: every month the
      file holds, at ``hour_utc`` when given);
    - ``samples``, ``seed``: per month (default: the case's ``[montecarlo]``);
    - ``output``: a folder; each month's run goes to ``output/month-MM`` (resumable),
      and ``months.csv`` with the ``monthly_dispersion_map`` figure beside them.

    Returns the per-month results, the table (one row per month: the number of
    profiles, wind statistics at ``wind_heights_agl_m`` above the pad, apogee,
    the mean impact point and the ``probability`` ellipse) and the map.
    """
    from sdps.montecarlo import monte_carlo
    from sdps.weather.case import _resolve, prepare_tree

    if not 0.0 < float(probability) < 1.0:
        raise InputError(f"probability = {probability}: expected a probability between 0 and 1",
                         key="probability", value=str(probability), expected="0 < p < 1")
    tree, base = _raw_tree(case, base_dir)
    weather = (tree.get("environment") or {}).get("weather")
    if not weather or not weather.get("file"):
        raise InputError("a monthly dispersion needs the case's [environment.weather] file (a multi-year "
                         "reanalysis such as ERA5)", key="environment.weather.file",
                         expected="a gridded weather file")
    path = _resolve(base, weather["file"])
    if not path.exists():
        raise InputError(f"environment.weather.file = {weather['file']!r}: the file {str(path)!r} does not exist",
                         key="environment.weather.file", value=weather["file"], expected="an existing weather file")
    hour = hour_utc if hour_utc is not None else weather.get("hour_utc")
    available = _file_months(path, hour)
    chosen = parse_months(months) if months is not None else available
    missing = [m for m in chosen if m not in available]
    if missing:
        raise InputError(f"months {missing}: the weather file {str(path)!r} has no time in them"
                         + (f" at hour_utc = {hour}" if hour is not None else "")
                         + f"; it has months {available}", key="months", value=str(missing),
                         expected=f"months of the file: {available}")
    ground = float((tree.get("launch") or {}).get("elevation_m", 0.0))
    outdir = Path(output) if output is not None else None
    results, rows = {}, []
    for m in chosen:
        prepared = prepare_tree(_month_tree(tree, m, hour, samples), base)
        loaded = _core.load_case_json(json.dumps(prepared), base)
        try:
            result = monte_carlo(loaded, samples=samples, seed=seed, threads=threads,
                                 output=outdir / f"month-{m:02d}" if outdir else None, resume=resume,
                                 overwrite=overwrite, progress=progress, **monte_carlo_options)
        except InputError as exc:
            raise type(exc)(f"month {m}: {exc}", key=exc.key, value=exc.value, expected=exc.expected,
                            path=exc.path, line=exc.line) from exc
        results[m] = result
        files = prepared["environment"]["weather"]["profiles"]
        row = {"month": m, "profiles": len(files)}
        row.update(_wind_columns(files, ground, wind_heights_agl_m))
        row.update(_dispersion_columns(result.table, probability))
        rows.append(row)
    out = MonthlyDispersion(chosen, results, pd.DataFrame(rows), probability=probability, output=outdir)
    if outdir is not None:
        out.files = out.save(outdir)
    return out


def format_months(table: pd.DataFrame, probability: float = 0.95) -> str:
    """The per-month table as text (the main columns)."""
    tag = f"{100 * probability:g}"
    head = (f"{'month':>5} {'profiles':>8} {'wind10m':>8} {'wind1km':>8} {'apogee_m':>9} {'impacts':>7} "
            f"{'north_m':>9} {'east_m':>9} {'dist_m':>9} {'a' + tag + '_m':>9} {'b' + tag + '_m':>9} {'az_deg':>6}")
    lines = [head, "-" * len(head)]
    for r in table.to_dict("records"):
        def g(k, fmt="9.0f"):
            v = r.get(k, math.nan)
            return format(v, fmt) if v is not None and np.isfinite(v) else format("-", ">" + fmt.split(".")[0])
        lines.append(f"{r['month']:>5d} {r['profiles']:>8d} {g('wind_speed_mean_10m_m_s', '8.1f')} "
                     f"{g('wind_speed_mean_1000m_m_s', '8.1f')} {g('apogee_mean_m')} {r['impacts']:>7d} "
                     f"{g('impact_north_mean_m')} {g('impact_east_mean_m')} {g('impact_distance_mean_m')} "
                     f"{g(f'ellipse_{tag}_semi_major_m')} {g(f'ellipse_{tag}_semi_minor_m')} "
                     f"{g(f'ellipse_{tag}_orientation_deg', '6.0f')}")
    return "\n".join(lines)


def run_command(args, outdir: Path) -> int:
    """``sdps montecarlo CASE --months [MONTHS]``: runs, prints the table, writes the files."""
    months = None if args.months == "all" else args.months
    result = monthly_dispersion(args.case, months=months, samples=args.samples, seed=args.seed,
                                hour_utc=args.hour_utc, output=outdir, resume=args.resume, overwrite=args.overwrite,
                                threads=args.threads, chunk_size=args.chunk_size, scheduler=args.scheduler,
                                workers=args.workers, progress=not args.no_progress)
    print(format_months(result.table, result.probability))
    print("\nwrote " + ", ".join(str(p) for p in result.files) + f" and the runs in {outdir}/month-MM")
    return 0
