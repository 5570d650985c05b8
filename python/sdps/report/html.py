"""One self-contained HTML page of a flight, a Monte Carlo or a sweep (``sdps report``).

The page holds everything it shows: plotly.js (the bundle that ships inside the
``plotly`` Python package, inlined in a ``<script>``), the figures as JSON, the
summary text and the case as TOML. It loads nothing from the network (no CDN, no
map tiles, no fonts), so it opens by double-click, offline, and is the run's record.

Sizes: plotly.js is about 4.7 MB of the file; a flight adds a few hundred kB (each
trajectory trace thinned to :data:`sdps.report.figures.MAX_ROWS` rows), a
10,000-flight Monte Carlo about 1 MB (its impact points rounded to 5 digits).
"""

from __future__ import annotations

import datetime as _dt
import html as _html
import json
from pathlib import Path
from typing import Sequence

import numpy as np

from sdps.geo import PadFrame
from sdps.report import figures as F

__all__ = ["write_report", "flight_report", "monte_carlo_report", "sweep_report", "page"]

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;color:#222;background:#fafafa}
header{background:#1d3557;color:#fff;padding:14px 24px}header h1{margin:0;font-size:20px}
header p{margin:4px 0 0;font-size:13px;opacity:.85}
nav{position:sticky;top:0;background:#e9eef5;padding:6px 24px;z-index:10;font-size:13px;border-bottom:1px solid #ccd}
nav a{margin-right:14px;color:#1d3557;text-decoration:none}
section{background:#fff;margin:14px 24px;padding:10px 16px;border:1px solid #dde;border-radius:6px}
section h2{font-size:16px;margin:6px 0 8px}
pre{font-size:12px;overflow:auto;max-height:520px;background:#f5f5f5;padding:8px;border-radius:4px}
.plot{width:100%}.control{font-size:13px;margin:6px 0}.note{font-size:12px;color:#555}
table.sdps{border-collapse:collapse;font-size:12px}table.sdps td,table.sdps th{border:1px solid #ccd;padding:2px 6px;
text-align:right}table.sdps th{background:#eef}
"""

# Draws every figure, then flags the page ready (document.body.dataset.ready) for whoever waits on it.
_JS = """
(function(){
  const timings = window.sdpsTimings = {plotly_loaded_ms: performance.now(), plots_ms: {}};
  const figs = JSON.parse(document.getElementById('sdps-figures').textContent);
  timings.figures_parsed_ms = performance.now();
  const config = {responsive: true, displaylogo: false, scrollZoom: true};
  // One plot after the other, each in a task of its own: the page scrolls and answers
  // between them instead of freezing until the last one is drawn.
  const draw = ([id, fig]) => new Promise((resolve, reject) => setTimeout(() => {
    const t0 = performance.now();
    Plotly.newPlot(id, fig.data, fig.layout, config).then(() => {
      timings.plots_ms[id] = performance.now() - t0; resolve(); }, reject);
  }, 0));
  // The 3-D scenes last: in software WebGL they take seconds, and the 2-D plots need not wait.
  const entries = Object.entries(figs).sort((a, b) => a[0].endsWith('3d') - b[0].endsWith('3d'));
  const jobs = [entries.reduce((chain, entry) => chain.then(() => draw(entry)), Promise.resolve())];
  const exag = document.getElementById('sdps-exaggeration');
  if (exag) {
    const div = document.getElementById(exag.dataset.plot);
    const r = JSON.parse(exag.dataset.ranges);
    const out = document.getElementById('sdps-exaggeration-value');
    const apply = () => {
      const k = Math.pow(10, parseFloat(exag.value));
      const s = {x: r.x, y: r.y, z: r.z * k};
      const big = Math.max(s.x, s.y, s.z);
      out.textContent = k.toFixed(k < 10 ? 2 : 1) + ' x' + (Math.abs(k - 1) < 1e-9 ? ' (true scale)' : '');
      Plotly.relayout(div, {'scene.aspectratio': {x: s.x / big, y: s.y / big, z: s.z / big}});
    };
    exag.addEventListener('input', apply);
    jobs.push(Promise.resolve().then(() => { out.textContent = '1.00 x (true scale)'; }));
  }
  Promise.all(jobs).then(() => { timings.ready_ms = performance.now(); document.body.dataset.ready = '1'; },
                         (e) => { document.body.dataset.ready = 'error'; console.error(e); });
})();
"""


def _plotly_js() -> str:
    try:
        from plotly.offline import get_plotlyjs
    except ImportError as exc:  # pragma: no cover - plotly is a dependency
        raise ImportError("the HTML report needs plotly (pip install plotly): its plotly.js bundle is inlined "
                          "in the page") from exc
    return get_plotlyjs()


def _esc(text) -> str:
    return _html.escape(str(text))


def _json_script(obj) -> str:
    # "</" would end the <script> element early; JSON allows "<\\/" for it.
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


def page(title: str, subtitle: str, sections: Sequence[tuple[str, str, str]], figures: dict[str, dict]) -> str:
    """The HTML text: ``sections`` are (anchor, heading, inner HTML); ``figures`` map a div id
    (used in a section's HTML) to its plotly figure dict."""
    nav = "".join(f'<a href="#{a}">{_esc(h)}</a>' for a, h, _ in sections)
    body = "".join(f'<section id="{a}"><h2>{_esc(h)}</h2>{inner}</section>' for a, h, inner in sections)
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{_esc(title)}</title>"
            f"<style>{_CSS}</style><script>window.sdpsStart = performance.now();</script>"
            f"<script>{_plotly_js()}</script></head><body>"
            f"<header><h1>{_esc(title)}</h1><p>{_esc(subtitle)}</p></header><nav>{nav}</nav>{body}"
            f"<script type=\"application/json\" id=\"sdps-figures\">{_json_script(figures)}</script>"
            f"<script>{_JS}</script></body></html>\n")


def _plot_div(div_id: str) -> str:
    return f'<div id="{div_id}" class="plot"></div>'


def _stamp(kind: str) -> str:
    import sdps

    when = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return f"{kind}, written by sdps {sdps.__version__} on {when}"


def _case_section(case_toml: str | None) -> tuple[str, str, str]:
    if case_toml:
        return ("case", "Case (TOML)", f"<pre>{_esc(case_toml)}</pre>")
    return ("case", "Case (TOML)", '<p class="note">This results folder does not hold its case (case.toml): it was '
                                   "written before sdps stored it. <code>sdps report DIR --case CASE.toml</code> "
                                   "adds it.</p>")


def _frame(flight=None, summary: dict | None = None) -> PadFrame:
    if flight is not None and len(flight.history):
        from sdps.plots import pad_frame

        return pad_frame(flight)
    from sdps.dispersion_plots import launch_site

    lat, lon = launch_site(summary)
    return PadFrame(lat, lon, float((summary or {}).get("launch_site", {}).get("elevation_m", 0.0)))


def _flight_sections(flight, frame, figures, impacts=None, wind=None, zones=(), prefix="", nominal_note="",
                     with_map: bool = True):
    """The 3-D trajectory, the time plots and (when ``impacts`` is None) the map of one flight."""
    fig3d, ranges = F.trajectory_3d(flight, frame, impacts=impacts)
    figures[f"{prefix}plot-3d"] = fig3d
    control = (f'<div class="control">vertical exaggeration <input type="range" id="sdps-exaggeration" min="-1" '
               f'max="1.3" step="any" value="0" data-plot="{prefix}plot-3d" '
               f"data-ranges='{json.dumps(ranges)}'> <span id=\"sdps-exaggeration-value\"></span></div>")
    rows = len(flight.history)
    shown = len(F.thinned(flight))
    thin = (f'<p class="note">{rows:,} history rows, {shown:,} drawn (evenly thinned; every event and phase change '
            f"kept).</p>" if shown < rows else "")
    out = [(f"{prefix}trajectory", "3-D trajectory" + nominal_note,
            control + _plot_div(f"{prefix}plot-3d") + thin)]
    figures[f"{prefix}plot-time"] = F.time_plots(flight)
    out.append((f"{prefix}time", "Time plots" + nominal_note, _plot_div(f"{prefix}plot-time")))
    if impacts is None and with_map:
        figures[f"{prefix}plot-map"] = F.site_map(frame, flight=flight, wind=wind, zones=zones)
        out.append((f"{prefix}map", "Ground track", _plot_div(f"{prefix}plot-map")))
    return out


def _flight_text(flight) -> str:
    from sdps.commands.run import body_lines
    from sdps.report.text import summary_table

    lines = [summary_table(flight.summary, flight.events)] + body_lines(flight)
    for w in flight.summary.get("warnings", []):
        at = f" (t = {w['time_s']:.2f} s)" if w.get("time_s") is not None else ""
        lines.append(f"warning: {w['message']}{at}")
    return "\n".join(lines)


def flight_report(flight, path, case_toml: str | None = None, wind: dict | None = None,
                  zones: Sequence[dict] = ()) -> Path:
    """Writes the page of one flight: summary, 3-D trajectory, time plots, ground track, case."""
    from sdps.plots import _require_history

    _require_history(flight)
    frame = _frame(flight)
    figures: dict[str, dict] = {}
    sections = [("summary", "Summary", f"<pre>{_esc(_flight_text(flight))}</pre>")]
    sections += _flight_sections(flight, frame, figures, wind=wind, zones=zones)
    sections.append(_case_section(case_toml))
    return _write(path, page(flight.case_name or "sdps flight", _stamp("Flight"), sections, figures))


def _impacts(table, hover: bool = True):
    from sdps.dispersion_plots import impact_points

    pts = impact_points(table)
    e = pts["impact_east_m"].to_numpy(dtype=float)
    n = pts["impact_north_m"].to_numpy(dtype=float)
    if not hover:
        return e, n
    samples = pts["sample"].to_numpy() if "sample" in pts else np.arange(len(pts))
    apogee = pts["apogee_agl_m"].to_numpy(dtype=float) if "apogee_agl_m" in pts else np.full(len(pts), np.nan)
    text = [f"sample {int(s)}, apogee {a / 1e3:.2f} km" for s, a in zip(samples, apogee)]
    return e, n, text


def _ellipses(table, summary):
    from sdps.dispersion_plots import resolve_ellipses

    try:
        return resolve_ellipses(table, summary)
    except Exception:  # noqa: BLE001 - a table without impact points has no ellipses
        return []


def _stages(table, summary) -> list[tuple]:
    """A staged Monte Carlo's dropped stages: (name, (east_m, north_m), ellipses) each."""
    from sdps.dispersion_plots import body_runs

    out = []
    for name, t, s in body_runs(table, summary):
        try:
            e, n = _impacts(t, hover=False)
        except Exception:  # noqa: BLE001 - a stage without impact columns is left out
            continue
        if len(e):
            out.append((name, (e, n), _ellipses(t, s)))
    return out


def monte_carlo_report(table, summary: dict, path, nominal=None, case_toml: str | None = None,
                       wind: dict | None = None, zones: Sequence[dict] = ()) -> Path:
    """Writes the page of a Monte Carlo: summary, impact map with 50/95/99.7 % ellipses, the
    nominal landing, the wind and the range-safety zones, histograms, the nominal flight's 3-D
    trajectory (over every landing point) and time plots, the case."""
    from sdps.dispersion import format_summary
    from sdps.dispersion_plots import _ok

    frame = _frame(nominal, summary)
    figures: dict[str, dict] = {}
    name = summary.get("case") or (nominal.case_name if nominal is not None else "Monte Carlo")
    sections = [("summary", "Summary", f"<pre>{_esc(format_summary(summary))}</pre>")]
    impacts = _impacts(table)
    figures["plot-map"] = F.site_map(frame, flight=nominal, impacts=impacts, ellipses=_ellipses(table, summary),
                                     nominal=nominal.summary if nominal is not None else None, wind=wind,
                                     zones=zones, title=f"Landing dispersion: {name}", stages=_stages(table, summary))
    note = "" if nominal is not None else ('<p class="note">No nominal flight: the folder does not hold its case '
                                           "(give <code>--case</code>).</p>")
    sections.append(("map", "Landing dispersion", _plot_div("plot-map") + note))
    ok = _ok(table)
    hist = []
    nom = nominal.summary if nominal is not None else {}
    for col, title, xlabel in (("apogee_agl_m", "Apogee", "apogee above the pad, km"),
                               ("impact_distance_m", "Landing distance", "landing distance from the pad, km")):
        if col in ok:
            figures[f"plot-hist-{col}"] = F.histogram(ok[col], title, xlabel, "km", 1e-3, nom.get(col))
            hist.append(_plot_div(f"plot-hist-{col}"))
    if hist:
        sections.append(("histograms", "Histograms", "".join(hist)))
    if nominal is not None and len(nominal.history):
        sections += _flight_sections(nominal, frame, figures, impacts=impacts[:2], prefix="nominal-",
                                     nominal_note=" (nominal flight)")
    sections.append(_case_section(case_toml))
    return _write(path, page(name, _stamp(f"Monte Carlo, {len(table):,} flights"), sections, figures))


_SWEEP_OUTCOMES = [("apogee_agl_m", "apogee", "km", 1e-3), ("impact_distance_m", "landing distance", "km", 1e-3),
                   ("max_mach", "max Mach", "", 1.0), ("flight_time_s", "flight time", "s", 1.0)]


def sweep_report(table, summary: dict, path, nominal=None, case_toml: str | None = None,
                 wind: dict | None = None, zones: Sequence[dict] = ()) -> Path:
    """Writes the page of a sweep: the table of its members, their outcomes against the swept
    values, their landing points on the map, the nominal flight (the case as written), the case."""
    from sdps.dispersion import format_summary

    keys = [k for k, _ in summary.get("sets", [])] or [c for c in table.columns if "." in c and not
                                                       c.startswith(("warn.",))][:1]
    frame = _frame(nominal, summary)
    figures: dict[str, dict] = {}
    name = summary.get("case") or "sweep"
    cols = [c for c in ["sample", *keys, "status", "apogee_agl_m", "max_mach", "impact_distance_m",
                        "impact_bearing_deg", "impact_speed_m_s", "flight_time_s"] if c in table]
    shown = table[cols].head(1000)
    more = f'<p class="note">first 1,000 of {len(table):,} members</p>' if len(table) > 1000 else ""
    table_html = shown.to_html(index=False, classes="sdps", float_format=lambda v: f"{v:,.4g}", border=0)
    sections = [("summary", "Summary", f"<pre>{_esc(format_summary(summary))}</pre>"),
                ("members", "Members", table_html + more)]
    if keys:
        outcomes = [o for o in _SWEEP_OUTCOMES if o[0] in table]
        figures["plot-outcomes"] = F.sweep_outcomes(table, keys, outcomes)
        sections.append(("outcomes", "Outcomes", _plot_div("plot-outcomes")))
    ok = table[table["status"].astype(str) == "ok"] if "status" in table else table
    ok = ok[np.isfinite(ok.get("impact_east_m", np.nan))] if "impact_east_m" in ok else ok.iloc[0:0]
    members = [{"east_m": float(r["impact_east_m"]), "north_m": float(r["impact_north_m"]),
                "label": ", ".join(f"{k.split('.')[-1]} = {r[k]}" for k in keys)} for _, r in ok.iterrows()]
    figures["plot-map"] = F.site_map(frame, flight=nominal, members=members, wind=wind, zones=zones,
                                     title=f"Landing points of the sweep: {name}")
    sections.append(("map", "Landing points", _plot_div("plot-map")))
    if nominal is not None and len(nominal.history):
        sections += _flight_sections(nominal, frame, figures, impacts=None, prefix="nominal-",
                                     nominal_note=" (the case as written)", with_map=False)
    sections.append(_case_section(case_toml))
    return _write(path, page(name, _stamp(f"Sweep, {len(table):,} members"), sections, figures))


def _write(path, text: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path


def write_report(folder, output=None, case=None, range_safety=None, nominal: bool = True) -> Path:
    """Writes ``report.html`` (or ``output``) for any results folder of ``sdps run``,
    ``sdps montecarlo`` (a monthly study's folder too), ``sdps sweep`` or ``sdps optimize``;
    returns its path.

    ``case``: the case file when the folder does not hold one (older folders);
    ``range_safety``: a GeoJSON file of range-safety polygons drawn on the map, beside the case's
    own range polygon (``[optimize.range]``) when it gives one.
    """
    from sdps.report import studies
    from sdps.report.data import case_wind, case_zones, history_wind, load_result, read_zones

    if studies.is_monthly(folder):
        return studies.monthly_report(folder, Path(output) if output else Path(folder) / "report.html",
                                      range_safety=range_safety)
    if studies.is_sensitivity(folder):
        return studies.sensitivity_report(folder, Path(output) if output else Path(folder) / "report.html")
    if studies.is_optimisation(folder):
        return studies.optimisation_report(folder, Path(output) if output else Path(folder) / "report.html",
                                           range_safety=range_safety)
    result = load_result(folder, case=case, nominal=nominal)
    out = Path(output) if output else Path(folder) / "report.html"
    tree = json.loads(result.case.to_json()) if result.case is not None else None
    wind = case_wind(tree)
    frame = _frame(result.flight, result.summary)
    zones = case_zones(tree, frame) + read_zones(range_safety, frame)
    if result.kind == "flight":
        return flight_report(result.flight, out, case_toml=result.case_toml,
                             wind=wind or history_wind(result.flight), zones=zones)
    if result.kind == "montecarlo":
        return monte_carlo_report(result.table, result.summary, out, nominal=result.flight,
                                  case_toml=result.case_toml, wind=wind, zones=zones)
    return sweep_report(result.table, result.summary, out, nominal=result.flight, case_toml=result.case_toml,
                        wind=wind, zones=zones)
