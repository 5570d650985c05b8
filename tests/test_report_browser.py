"""The HTML report in a real browser: Debian's Chromium, driven headless by playwright.

The module's fixture installs Chromium with apt-get where it is missing and the user may
(root, apt-get present: as on CI), and skips with the reason where it cannot. One browser
serves every test of the module; each page is opened once (a module fixture) and its
console messages, requests and timings are kept for the tests that check them.
"""

from __future__ import annotations

import io
import json
import math
import os
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

import sdps
from sdps.report import html as report_html
from sdps.report.data import save_case

from _outputs_support import EXAMPLES, synthetic_monte_carlo, validation_flight

sync_api = pytest.importorskip("playwright.sync_api", reason="the browser tests need playwright "
                                                              "(pip install -e '.[test]')")

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
# Software WebGL (SwiftShader) for the 3-D scene on machines without a GPU, as on CI.
CHROMIUM_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox",
                 "--disable-dev-shm-usage"]
VIEWPORT = {"width": 1280, "height": 900}


def _find_chromium() -> str | None:
    if os.environ.get("SDPS_CHROMIUM"):
        return os.environ["SDPS_CHROMIUM"]
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


def _install_chromium() -> str:
    """Debian's chromium package, installed when missing (root with apt-get only); the reason otherwise."""
    if not shutil.which("apt-get"):
        return "no chromium and no apt-get to install it: set SDPS_CHROMIUM to a Chromium or Chrome binary"
    if hasattr(os, "geteuid") and os.geteuid() != 0:
        return "no chromium, and installing it (apt-get install chromium) needs root"
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for cmd in (["apt-get", "update", "-qq"], ["apt-get", "install", "-y", "-qq", "--no-install-recommends",
                                               "chromium"]):
        try:
            done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900)
        except (OSError, subprocess.TimeoutExpired) as exc:
            return f"{' '.join(cmd)} failed: {exc}"
        if done.returncode != 0:
            return f"{' '.join(cmd)} failed: {done.stderr.strip().splitlines()[-1:] or done.returncode}"
    return ""


@pytest.fixture(scope="module")
def browser():
    path = _find_chromium()
    if path is None:
        reason = _install_chromium()
        path = _find_chromium()
        if path is None:
            pytest.skip(f"browser tests skipped: {reason or 'chromium is not on PATH after apt-get install'}")
    with sync_api.sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=path, args=CHROMIUM_ARGS, headless=True)
        yield b
        b.close()


class Page:
    """A report opened in the browser, with what it did while loading."""

    def __init__(self, browser, path: Path):
        self.path = path
        self.page = browser.new_page(viewport=VIEWPORT)
        self.console: list[tuple[str, str]] = []
        self.requests: list[str] = []
        self.page.on("console", lambda m: self.console.append((m.type, m.text)))
        self.page.on("pageerror", lambda e: self.console.append(("pageerror", str(e))))
        self.page.on("request", lambda r: self.requests.append(r.url))
        t0 = time.perf_counter()
        self.page.goto(path.resolve().as_uri())
        # Ready when every plot is drawn (the page's own flag); generous for a loaded CI machine.
        self.page.wait_for_function("document.body.dataset.ready", timeout=180_000)
        self.load_s = time.perf_counter() - t0
        self.ready = self.page.evaluate("document.body.dataset.ready")
        self.timings = self.page.evaluate("window.sdpsTimings")

    def plot_ids(self) -> list[str]:
        return self.page.evaluate("Array.from(document.querySelectorAll('div.plot')).map(d => d.id)")

    def box(self, div_id: str) -> dict:
        return self.page.evaluate(f"(() => {{ const r = document.getElementById('{div_id}')"
                                  f".getBoundingClientRect(); return {{x: r.x, y: r.y + window.scrollY, "
                                  f"width: r.width, height: r.height}}; }})()")

    def inked_fraction(self, div_id: str) -> float:
        """The share of the plot's pixels that are not the page's white (its screenshot)."""
        from PIL import Image

        png = self.page.locator(f"#{div_id}").screenshot()
        rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)
        return float((np.abs(rgb - 255).sum(axis=2) > 30).mean())


@pytest.fixture(scope="module")
def flight():
    return validation_flight(parachute=True)


@pytest.fixture(scope="module")
def flight_page(browser, flight, tmp_path_factory):
    out = tmp_path_factory.mktemp("report-flight")
    case_file = EXAMPLES / "validation-vehicle-parachute.toml"
    save_case(case_file, sdps.load_case(case_file), out)
    path = report_html.flight_report(flight, out / "report.html", case_toml=case_file.read_text(),
                                     wind={"speed_m_s": 5.0, "from_deg": 270.0, "label": "(test)"})
    page = Page(browser, path)
    yield page
    page.page.close()


@pytest.fixture(scope="module")
def monte_carlo_page(browser, flight, tmp_path_factory):
    """A 10,000-flight Monte Carlo page (a synthetic table of the Monte Carlo's columns, so
    that the test measures the page, not 10,000 flights) with the nominal flight under it."""
    table, summary = synthetic_monte_carlo(n=10_000)
    summary["case"] = "synthetic 10,000-flight dispersion"
    out = tmp_path_factory.mktemp("report-mc")
    zone = {"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"name": "keep-out"},
            "geometry": {"type": "Polygon", "coordinates": [[[20.30, -34.70], [20.36, -34.70], [20.36, -34.66],
                                                             [20.30, -34.66], [20.30, -34.70]]]}}]}
    (out / "zones.geojson").write_text(json.dumps(zone))
    from sdps.geo import PadFrame
    from sdps.report.data import read_zones

    zones = read_zones(out / "zones.geojson", PadFrame(summary["launch_site"]["latitude_deg"],
                                                       summary["launch_site"]["longitude_deg"]))
    path = report_html.monte_carlo_report(table, summary, out / "report.html", nominal=flight,
                                          wind={"speed_m_s": 5.0, "from_deg": 270.0}, zones=zones)
    page = Page(browser, path)
    page.table = table
    yield page
    page.page.close()


def _errors(page: Page) -> list:
    return [m for m in page.console if m[0] in ("error", "pageerror")]


@pytest.mark.parametrize("which", ["flight_page", "monte_carlo_page"])
def test_loads_offline_without_errors(which, request):
    page = request.getfixturevalue(which)
    assert page.ready == "1", page.console
    assert _errors(page) == []
    # Nothing but the file itself: plotly.js and the data are inlined, no map tiles, no fonts.
    assert page.requests == [page.path.resolve().as_uri()]


@pytest.mark.parametrize("which", ["flight_page", "monte_carlo_page"])
def test_every_plot_is_drawn(which, request):
    page = request.getfixturevalue(which)
    ids = page.plot_ids()
    assert len(ids) >= 3
    for div_id in ids:
        # A drawn plot: plotly's container class, and ink on at least 2 % of its box (an empty
        # plotly frame with axes only is about 1 %; a drawn figure several times that).
        assert page.page.evaluate(f"document.getElementById('{div_id}').classList.contains('js-plotly-plot')")
        assert page.inked_fraction(div_id) > 0.02, div_id
    # The 3-D scene is WebGL: its canvas has non-blank pixels of its own.
    scene = [i for i in ids if i.endswith("plot-3d")][0]
    painted = page.page.evaluate(f"""(() => {{
        const c = document.querySelector('#{scene} canvas');
        const g = c.getContext('webgl', {{preserveDrawingBuffer: true}}) || c.getContext('webgl2');
        const px = new Uint8Array(c.width * c.height * 4);
        g.readPixels(0, 0, c.width, c.height, g.RGBA, g.UNSIGNED_BYTE, px);
        let n = 0; for (let i = 3; i < px.length; i += 4) if (px[i] > 0) n++;
        return n; }})()""")
    assert painted > 1000, f"the 3-D canvas has {painted} painted pixels"


def test_layout_of_the_page(flight_page):
    """The plots stack in document order, none overlaps the next, each as wide as the page's
    column and as tall as its figure asks (the coarse layout, robust to fonts)."""
    page = flight_page
    ids = page.plot_ids()
    assert ids == ["plot-3d", "plot-time", "plot-map"]
    boxes = [page.box(i) for i in ids]
    widths = [b["width"] for b in boxes]
    # 1280 px less the sections' margins and padding (24 + 16 + 1 px each side): 1198 px.
    assert all(abs(w - 1198) <= 20 for w in widths), widths
    for above, below in zip(boxes, boxes[1:]):
        assert above["y"] + above["height"] <= below["y"] + 0.5
    figs = json.loads(page.page.evaluate("document.getElementById('sdps-figures').textContent"))
    for div_id, b in zip(ids, boxes):
        assert abs(b["height"] - figs[div_id]["layout"]["height"]) <= 2, (div_id, b)
    # The whole page's screenshot, compared coarsely: as tall as its plots, each plot's box
    # inked (the figure is where the DOM says), the margins beside the sections blank.
    from PIL import Image

    shot = np.asarray(Image.open(io.BytesIO(page.page.screenshot(full_page=True))).convert("RGB"), dtype=int)
    assert shot.shape[0] >= sum(b["height"] for b in boxes)
    ink = np.abs(shot - 255).sum(axis=2) > 30
    for div_id, b in zip(ids, boxes):
        region = ink[int(b["y"]):int(b["y"] + b["height"]), int(b["x"]):int(b["x"] + b["width"])]
        assert region.mean() > 0.02, div_id
    assert ink[int(boxes[0]["y"]):, :20].mean() < 0.01  # the left margin: page background only


def test_hover_reports_values_with_units(flight_page, flight):
    """Hovering the time plots reports every panel's value at the cursor's time, with units; the
    altitude shown is the history's at that time (interpolated, to the 4 digits shown)."""
    p = flight_page.page
    box = p.evaluate("""(() => { const d = document.getElementById('plot-time'); d.scrollIntoView();
        const r = d.querySelector('.nsewdrag').getBoundingClientRect();
        return [r.x, r.y, r.width, r.height]; })()""")
    p.mouse.move(box[0] + 0.3 * box[2], box[1] + 0.5 * box[3])
    p.wait_for_function("document.querySelector('#plot-time .hoverlayer').textContent.length > 0", timeout=10_000)
    text = p.evaluate("document.querySelector('#plot-time .hoverlayer').textContent")
    for unit in ("km", "m/s", "deg", "kg", " N"):
        assert unit in text, text
    hovered = p.evaluate("document.getElementById('plot-time')._hoverdata[0].x")
    shown = float(text.split("above pad: ")[1].split(" km")[0])
    h = flight.history
    expected = float(np.interp(hovered, h["time_s"], h["altitude_agl_m"])) / 1e3
    # The hovered point is one of the rows kept by the thinning, i.e. a history row (its time is
    # the hover's x), so the value differs from the history's only by the 4 significant digits
    # shown (half a unit of the 4th) and the 5 digits the page stores (half a unit of the 5th).
    digit = 10 ** (math.floor(math.log10(abs(expected))) - 3)
    assert abs(shown - expected) <= 0.5 * digit + 0.05 * digit + 1e-12


def test_3d_true_scale_and_exaggeration(flight_page, flight):
    """At 1x one km is as long on every axis (aspect ratios proportional to the spans); the
    control stretches the vertical alone by its factor."""
    p = flight_page.page
    ratio = p.evaluate("document.getElementById('plot-3d')._fullLayout.scene.aspectratio")
    ranges = p.evaluate("(() => { const s = document.getElementById('plot-3d')._fullLayout.scene; "
                        "return ['xaxis', 'yaxis', 'zaxis'].map(a => s[a].range); })()")
    spans = {k: r[1] - r[0] for k, r in zip("xyz", ranges)}
    apogee_km = flight.summary["apogee_agl_m"] / 1e3
    assert spans["z"] == pytest.approx(1.05 * apogee_km, rel=1e-3)
    for k in "xy":
        assert ratio[k] / ratio["z"] == pytest.approx(spans[k] / spans["z"], rel=1e-4)
    p.evaluate("""(() => { const e = document.getElementById('sdps-exaggeration');
        e.value = Math.log10(3).toString(); e.dispatchEvent(new Event('input')); })()""")
    p.wait_for_timeout(300)
    stretched = p.evaluate("document.getElementById('plot-3d')._fullLayout.scene.aspectratio")
    assert stretched["x"] / stretched["z"] == pytest.approx(ratio["x"] / ratio["z"] / 3.0, rel=1e-3)
    assert "3.00 x" in p.evaluate("document.getElementById('sdps-exaggeration-value').textContent")


def test_summary_and_case_on_the_page(flight_page, flight):
    text = flight_page.page.evaluate("document.body.innerText")
    assert f"{flight.summary['apogee_agl_m']:,.1f} m AGL" in text
    assert 'name = "Validation vehicle (paper, Table 1), parachute 1 s after apogee"' in text
    assert "[[vehicle.components]]" in text


def test_monte_carlo_map(monte_carlo_page, flight):
    """The map holds every finite landing point of the table, the three ellipses, the nominal
    landing where the nominal flight landed, the wind arrow and the range-safety zone."""
    p, table = monte_carlo_page.page, monte_carlo_page.table
    traces = p.evaluate("document.getElementById('plot-map').data.map(t => [t.name, t.x.length])")
    names = {n: k for n, k in traces}
    landings = [k for n, k in traces if n.startswith("landings")]
    finite = int(np.isfinite(table["impact_north_m"]).sum())
    assert landings == [finite]
    assert sum(1 for n in names if "% ellipse" in n) == 3
    assert "range safety: keep-out" in names
    nominal = p.evaluate("document.getElementById('plot-map').data.find(t => t.name.startsWith('nominal landing'))")
    assert nominal["x"][0] == pytest.approx(flight.summary["impact_east_m"] / 1e3, abs=1e-9)
    arrow = p.evaluate("document.getElementById('plot-map').layout.annotations[1].text")
    assert "5.0 m/s" in arrow and "from 270°" in arrow


def test_large_monte_carlo_stays_responsive(monte_carlo_page):
    """A 10,000-flight page: its data (all but the inlined plotly.js) stays small, each plot is
    drawn in its own task, and the page answers within a frame's budget after it is ready."""
    from plotly.offline import get_plotlyjs

    size = monte_carlo_page.path.stat().st_size
    data_bytes = size - len(get_plotlyjs().encode())
    # Measured: about 1.2 MB of data for 10,000 impact points with hover text, two histograms,
    # the nominal flight's 3-D trajectory and time plots; 3 MB leaves room, and catches an
    # unthinned history (12,000 rows x 30 columns would add some 4 MB).
    assert data_bytes < 3e6, f"{data_bytes / 1e6:.2f} MB of data"
    p = monte_carlo_page.page
    lag_ms = p.evaluate("""new Promise(r => { const t0 = performance.now();
        requestAnimationFrame(() => r(performance.now() - t0)); })""")
    assert lag_ms < 1000, f"a frame took {lag_ms:.0f} ms after the page was ready"
    print(f"\n10,000-flight page: {size / 1e6:.2f} MB ({data_bytes / 1e6:.2f} MB data), ready in "
          f"{monte_carlo_page.load_s:.1f} s; plots {monte_carlo_page.timings['plots_ms']}")
