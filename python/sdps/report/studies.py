"""The report pages of the studies that run many Monte Carlos or flights: a monthly study
(``sdps montecarlo --months``: a ``month-MM`` Monte Carlo folder per month and ``months.csv``) and
a design optimisation (``sdps optimize``: ``history.parquet``, ``best.json`` and ``best-case.toml``).

Each page is built from the folder alone, as :func:`sdps.report.html.write_report` does for one run.
"""

from __future__ import annotations

import json
from pathlib import Path
import numpy as np
import pandas as pd

from sdps.errors import InputError
from sdps.report import figures as F
from sdps.report import html as H


def is_monthly(folder: Path) -> bool:
    return any((d / "flights.parquet").is_file() for d in Path(folder).glob("month-*"))


def is_optimisation(folder: Path) -> bool:
    folder = Path(folder)
    return (folder / "history.parquet").is_file() and (folder / "best.json").is_file()


def _table_html(table: pd.DataFrame, limit: int = 1000) -> str:
    more = f'<p class="note">first {limit:,} of {len(table):,} rows</p>' if len(table) > limit else ""
    return table.head(limit).to_html(index=False, classes="sdps", float_format=lambda v: f"{v:,.4g}",
                                     border=0) + more


def _case_toml(folder: Path, name: str = "case.toml") -> str | None:
    path = folder / name
    return path.read_text() if path.is_file() else None


def monthly_report(folder, path, range_safety=None) -> Path:
    """The page of a monthly study: the months' table (wind, apogee, landing), one map with every
    month's landing points and ellipses (a colour per month) and the case."""
    folder = Path(folder)
    months = sorted(d for d in folder.glob("month-*") if (d / "flights.parquet").is_file())
    if not months:
        raise InputError(f"{str(folder)!r}: no month-MM folder with flights.parquet (sdps montecarlo --months)")
    stages, summary0 = [], None
    for d in months:
        summary = json.loads((d / "summary.json").read_text()) if (d / "summary.json").is_file() else {}
        summary0 = summary0 or summary
        table = pd.read_parquet(d / "flights.parquet")
        try:
            e, n = H._impacts(table, hover=False)
        except Exception:  # noqa: BLE001 - a month without landing points is left off the map
            continue
        stages.append((d.name.replace("month-", "month "), (e, n), H._ellipses(table, summary)))
    from sdps.report.data import read_zones

    frame = H._frame(None, summary0)
    zones = read_zones(range_safety, frame)
    name = (summary0 or {}).get("case") or "monthly study"
    figures = {"plot-map": F.site_map(frame, zones=zones, stages=stages,
                                      title=f"Landing by month: {name}")}
    sections = []
    months_csv = folder / "months.csv"
    if months_csv.is_file():
        sections.append(("months", "Months", _table_html(pd.read_csv(months_csv))))
    sections.append(("map", "Landing by month", H._plot_div("plot-map")))
    sections.append(H._case_section(_case_toml(months[0])))
    return H._write(path, H.page(name, H._stamp(f"Monthly study, {len(months)} months"), sections, figures))


def optimisation_report(folder, path, range_safety=None) -> Path:
    """The page of a design optimisation: the best design and the baseline, every trial's objective
    (feasible or not) against its number, the trials' table, and the best case's flight."""
    import sdps

    folder = Path(folder)
    best = json.loads((folder / "best.json").read_text())
    history = pd.read_parquet(folder / "history.parquet")
    objectives = best.get("objectives") or []
    figures: dict[str, dict] = {}
    sections = [("summary", "Summary", f"<pre>{H._esc(json.dumps(best, indent=2, default=str))}</pre>")]
    traces = []
    for k, name in enumerate(objectives):
        col = f"objective_{k}"
        if col not in history:
            continue
        feasible = history["feasible"].astype(bool) if "feasible" in history else np.ones(len(history), bool)
        for ok, label, colour in ((True, "feasible", "#1a5fb4"), (False, "infeasible", "#c01c28")):
            rows = history[feasible == ok]
            if len(rows):
                traces.append({"type": "scatter", "mode": "markers", "x": rows["trial"].tolist(),
                               "y": rows[col].astype(float).tolist(), "name": f"{name}: {label}",
                               "marker": {"color": colour, "size": 7}, "yaxis": "y" if k == 0 else f"y{k + 1}"})
    if traces:
        layout = {"title": {"text": "Objectives by trial"}, "height": 420, "xaxis": {"title": {"text": "trial"}},
                  "yaxis": {"title": {"text": objectives[0]}}, "hovermode": "closest"}
        for k in range(1, len(objectives)):
            layout[f"yaxis{k + 1}"] = {"title": {"text": objectives[k]}, "overlaying": "y", "side": "right"}
        figures["plot-trials"] = {"data": traces, "layout": layout}
        sections.append(("trials", "Objectives by trial", H._plot_div("plot-trials")))
    shown = [c for c in history.columns if c in ("trial", "status", "feasible") or c.startswith("objective_")
             or "." in c]
    sections.append(("table", "Trials", _table_html(history[shown])))
    best_case = folder / "best-case.toml"
    if best_case.is_file():
        try:
            flight = sdps.simulate(best_case)
        except sdps.SdpsError as exc:
            sections.append(("best", "Best design's flight", f'<p class="note">{H._esc(exc)}</p>'))
        else:
            from sdps.report.data import case_zones, read_zones

            frame = H._frame(flight)
            tree = json.loads(sdps.load_case(best_case).to_json())
            zones = case_zones(tree, frame) + read_zones(range_safety, frame)
            sections.append(("best", "Best design's flight", f"<pre>{H._esc(H._flight_text(flight))}</pre>"))
            sections += H._flight_sections(flight, frame, figures, zones=zones, prefix="best-",
                                           nominal_note=" (best design)")
    sections.append(H._case_section(_case_toml(folder, "best-case.toml")))
    name = best.get("case") or "optimisation"
    return H._write(path, H.page(name, H._stamp(f"Optimisation, {len(history):,} trials"), sections, figures))


def save_optimisation_plots(folder, formats=("png",), dpi: int = 100) -> list[Path]:
    """An optimisation folder's convergence figure, redrawn from its history and best.json into
    ``plots/`` (the objectives' names and directions are those best.json records)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sdps.optimize.plots import convergence_figure

    folder = Path(folder)
    best = json.loads((folder / "best.json").read_text())
    history = pd.read_parquet(folder / "history.parquet")
    fig = convergence_figure(history, list(best.get("objectives") or []), list(best.get("directions") or []))
    out = folder / "plots"
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        p = out / f"convergence.{fmt}"
        fig.savefig(p, dpi=dpi)
        paths.append(p)
    plt.close(fig)
    return paths


def is_sensitivity(folder: Path) -> bool:
    return (Path(folder) / "sensitivity.json").is_file()


def sensitivity_report(folder, path) -> Path:
    """The page of a sensitivity study (``sdps sensitivity``): its summary, per outcome the Sobol
    indices (first order S1 and total ST with their intervals) and the one-at-a-time swings, and
    their tables."""
    folder = Path(folder)
    summary = json.loads((folder / "sensitivity.json").read_text())
    figures: dict[str, dict] = {}
    sections = [("summary", "Summary", f"<pre>{H._esc(json.dumps(summary, indent=2, default=str))}</pre>")]
    indices = folder / "indices.csv"
    if indices.is_file():
        t = pd.read_csv(indices)
        for k, (outcome, rows) in enumerate(t.groupby("outcome", sort=False)):
            data = [{"type": "bar", "orientation": "h", "y": rows["input"].tolist(), "x": rows[s].tolist(),
                     "name": s, "error_x": {"type": "data", "array": rows[f"{s}_conf"].tolist()}}
                    for s in ("S1", "ST")]
            figures[f"plot-sobol-{k}"] = {"data": data, "layout": {
                "title": {"text": f"Sobol indices: {outcome}"}, "barmode": "group", "height": 120 + 40 * len(rows),
                "xaxis": {"title": {"text": "share of the variance"}}, "margin": {"l": 260}}}
        sections.append(("sobol", "Sobol indices", "".join(H._plot_div(f"plot-sobol-{k}")
                                                            for k in range(t["outcome"].nunique()))
                         + _table_html(t)))
    screening = folder / "screening.csv"
    if screening.is_file():
        t = pd.read_csv(screening)
        for k, (outcome, rows) in enumerate(t.groupby("outcome", sort=False)):
            rows = rows.sort_values("swing")
            data = [{"type": "bar", "orientation": "h", "y": rows["input"].tolist(), "x": rows[c].tolist(),
                     "name": label} for c, label in (("low_delta", "lowest"), ("high_delta", "highest"))]
            figures[f"plot-tornado-{k}"] = {"data": data, "layout": {
                "title": {"text": f"One at a time: {outcome} minus the case as written"}, "barmode": "overlay",
                "height": 120 + 40 * len(rows), "margin": {"l": 260}}}
        sections.append(("screening", "One at a time", "".join(H._plot_div(f"plot-tornado-{k}")
                                                                for k in range(t["outcome"].nunique()))
                         + _table_html(t)))
    name = summary.get("case") or "sensitivity"
    return H._write(path, H.page(name, H._stamp("Sensitivity study"), sections, figures))


def save_sensitivity_plots(folder, formats=("png",), dpi: int = 100) -> list[Path]:
    """A sensitivity folder's tornado and Sobol figures, redrawn from its tables and
    sensitivity.json into ``plots/`` (as ``sdps sensitivity --plots`` draws them)."""
    import matplotlib

    matplotlib.use("Agg")
    from types import SimpleNamespace

    from sdps.sensitivity.plots import save_plots

    folder = Path(folder)
    summary = json.loads((folder / "sensitivity.json").read_text())
    read = (lambda name: pd.read_csv(folder / name) if (folder / name).is_file() else None)
    sobol, screening = read("indices.csv"), read("screening.csv")
    outcomes = list(summary.get("ranked") or (sobol if sobol is not None else screening)["outcome"].unique())
    study = SimpleNamespace(outcomes=outcomes, sobol=sobol, screening=screening,
                            baseline=summary.get("baseline") or {}, settings=summary)
    return save_plots(study, folder / "plots", formats=formats, dpi=dpi)
