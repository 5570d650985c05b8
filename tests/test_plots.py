"""Figures, headless: the expected files with real content, and clear messages for empty runs."""

import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")

import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import sdps  # noqa: E402
from sdps import dispersion_plots as dp  # noqa: E402
from sdps.cli import main  # noqa: E402
from sdps.plots import TIME_PLOTS, NoDataError  # noqa: E402

from _outputs_support import synthetic_monte_carlo, validation_flight  # noqa: E402

SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def flight():
    return validation_flight(parachute=True)


def _png_ok(path, min_px=200):
    img = mpimg.imread(path)
    h, w = img.shape[:2]
    assert h >= min_px and w >= min_px, f"{path.name}: {w}x{h} px"
    rgb = img[..., :3].reshape(-1, 3)
    # Not blank: a figure with axes, lines and text has many colours and a spread of grey levels.
    assert len(np.unique((rgb * 255).astype(np.uint8), axis=0)) > 20, f"{path.name} looks blank"
    assert rgb.std() > 0.05, f"{path.name} looks blank"


def _svg_text(path) -> str:
    root = ET.parse(path).getroot()
    return " ".join("".join(t.itertext()) for t in root.iter(SVG + "text"))


def test_svg_has_axis_labels(flight, tmp_path):
    from sdps.plots import save_figures

    paths = save_figures([("altitude", lambda: flight.plot("altitude")),
                          ("thrust_mass_cg", lambda: flight.plot("thrust_mass_cg")),
                          ("ground_track", lambda: flight.plot("ground_track"))], tmp_path, ["svg"], 40)
    text = {p.stem: _svg_text(p) for p in paths}
    assert "time, s" in text["altitude"] and "altitude, km" in text["altitude"]
    assert "apogee" in text["altitude"]  # events are marked
    assert "thrust, N" in text["thrust_mass_cg"] and "mass, kg" in text["thrust_mass_cg"]
    assert "east of pad, km" in text["ground_track"] and "north of pad, km" in text["ground_track"]
    assert "N" in text["ground_track"].split()  # north arrow


def test_flight_plot_returns_figures(flight):
    for kind in ("summary", "trajectory_3d", "mach"):
        fig = flight.plot(kind)
        assert isinstance(fig, matplotlib.figure.Figure)
        plt.close(fig)
    with pytest.raises(sdps.InputError, match="expected one of"):
        flight.plot("nonsense")


def test_ascent_window_for_long_descents(flight):
    fig = flight.plot("alpha_beta")
    ax = fig.axes[0]
    t_end = max(line.get_xdata().max() for line in ax.get_lines() if len(line.get_xdata()) > 2)
    deploy = flight.summary["deployments"][0]["time_s"]
    assert deploy < t_end <= deploy + 20.0 + 0.5
    plt.close(fig)


def test_empty_flight_is_a_clear_error():
    base = validation_flight(parachute=False)
    hollow = sdps.Flight(None, "empty case")
    hollow.summary, hollow.events, hollow.history = dict(base.summary), [], base.history.iloc[:0]
    hollow.end_reason, hollow.failed = "failed: test", True
    with pytest.raises(NoDataError, match="empty case has no trajectory rows"):
        hollow.plot()


def test_monte_carlo_figures(tmp_path):
    a, summary = synthetic_monte_carlo(seed=1)
    b, _ = synthetic_monte_carlo(seed=2, center=(-9000.0, 3500.0), cov=((6e6, -1e6), (-1e6, 3e6)))
    paths = dp.save_monte_carlo_plots(a, summary, tmp_path, formats=("png", "svg"), dpi=50,
                                      compare=[("fins B", b, summary)], wind_m_s=(0.0, -28.3))
    assert {p.name for p in paths} == {f"{n}.{f}" for n in ("apogee_histogram", "landing_distance_histogram",
                                                           "dispersion_map") for f in ("png", "svg")}
    for p in paths:
        if p.suffix == ".png":
            _png_ok(p)
    text = _svg_text(tmp_path / "dispersion_map.svg")
    for label in ("fins B", "95 % ellipse", "99.7 % ellipse", "50 % ellipse", "wind 28.3 m/s", "east of pad, km"):
        assert label in text
    assert "apogee above the pad, km" in _svg_text(tmp_path / "apogee_histogram.svg")
    # The paper's Fig. 8: the histogram's stated sigma is the samples' (ddof = 1) in km.
    ok = a[~a["failed"]]
    assert f"σ {ok['apogee_agl_m'].std(ddof=1) / 1e3:,.2f} km" in _svg_text(tmp_path / "apogee_histogram.svg")


def test_descent_overlay():
    flights = {f"Cd {cd}": validation_flight(parachute=True) for cd in (0.8,)}
    flights["no parachute"] = validation_flight(parachute=False)
    fig = dp.descent_overlay(flights, legend_title="parachute")
    ax = fig.axes[0]
    assert len([line for line in ax.get_lines() if len(line.get_xdata()) > 2]) == 2
    assert ax.get_ylabel() == "altitude above the pad, km"
    plt.close(fig)
    with pytest.raises(NoDataError):
        dp.descent_overlay({})


def test_monte_carlo_empty_or_all_failed():
    table, summary = synthetic_monte_carlo(n=10)
    with pytest.raises(NoDataError, match="no samples"):
        dp.apogee_histogram(table.iloc[:0])
    table["failed"] = True
    with pytest.raises(NoDataError, match="no impact points"):
        dp.plot_dispersion(table, summary)


def _saved(tmp_path, flight):
    from sdps.commands.run import write_results

    out = tmp_path / "run"
    write_results(flight, out)
    return out


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "sdps", *args], capture_output=True, text=True)


def test_sdps_run_with_plots(tmp_path):
    from _outputs_support import EXAMPLES

    out = tmp_path / "run"
    case = EXAMPLES / "validation-vehicle.toml"
    assert main(["run", str(case), "-o", str(out), "--plots", "--format", "png", "--dpi", "40"]) == 0
    pngs = sorted((out / "plots").glob("*.png"))
    assert {p.stem for p in pngs} == set(TIME_PLOTS) | {"summary", "trajectory_3d", "trajectory_views", "ground_track"}
    for p in pngs:
        _png_ok(p, min_px=150)
    assert (out / "trajectory.kml").is_file() and (out / "trajectory.geojson").is_file()
    # A bad option is reported before the flight, as one line.
    res = run_cli("run", str(case), "-o", str(out), "--plots", "--format", "bmp")
    assert res.returncode == 2 and "--format = 'bmp'" in res.stderr and "Traceback" not in res.stderr


def test_sdps_plot_failed_and_empty_runs(flight, tmp_path):
    out = _saved(tmp_path, flight)
    saved = json.loads((out / "summary.json").read_text())
    saved["summary"]["end_reason"] = "failed: the state became non-finite at t = 12 s"
    (out / "summary.json").write_text(json.dumps(saved))
    (out / "trajectory.parquet").unlink()
    res = run_cli("plot", str(out), "--format", "png", "--dpi", "30")
    assert res.returncode == 0, res.stderr
    assert "the flight failed" in res.stderr and "partial trajectory" in res.stderr
    # An empty trajectory: one line, exit 2, no traceback.
    header = (out / "trajectory.csv").read_text().splitlines()[0]
    (out / "trajectory.csv").write_text(header + "\n")
    res = run_cli("plot", str(out))
    assert res.returncode == 2
    assert "Traceback" not in res.stderr
    assert res.stderr.strip().startswith("sdps: error:") and "no trajectory rows" in res.stderr
    # Not a results folder.
    res = run_cli("plot", str(tmp_path / "nowhere"))
    assert res.returncode == 2 and "does not exist" in res.stderr and "Traceback" not in res.stderr
    res = run_cli("plot", str(out), "--format", "gif")
    assert res.returncode == 2 and "--format" in res.stderr
