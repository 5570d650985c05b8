"""Flights: load a case, simulate it, and look at the result.

>>> import sdps
>>> case = sdps.load_case("examples/validation-vehicle.toml")
>>> flight = sdps.simulate(case)
>>> flight.summary["apogee_agl_m"]          # doctest: +SKIP
>>> flight.history[["time_s", "altitude_agl_m", "mach"]]   # doctest: +SKIP
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Mapping, Union

import numpy as np
import pandas as pd

from sdps import _core

__all__ = ["Case", "Flight", "load_case", "simulate", "case_schema"]

Case = _core.Case
CaseLike = Union[str, os.PathLike, Mapping[str, Any], "_core.Case"]


def load_case(case: CaseLike, base_dir: str | os.PathLike | None = None) -> "_core.Case":
    """Reads and checks a case from a TOML/JSON file path or a dict.

    A dict follows the case-file schema (``sdps schema`` prints it); relative
    file paths in it are resolved against ``base_dir`` (default: the current
    folder). Every mistake raises :class:`sdps.InputError` naming the key path.
    An OpenRocket design (``.ork``) is imported with its default simulation
    (:func:`sdps.openrocket.import_ork` chooses another); what the import could
    not map exactly is reported as :class:`sdps.openrocket.OrkImportWarning`.
    """
    if isinstance(case, _core.Case):
        return case
    if isinstance(case, Mapping):
        try:
            text = json.dumps(case, allow_nan=False)
        except (TypeError, ValueError) as exc:
            raise _core.InputError(f"the case dict cannot be read: {exc}") from exc
        return _with_weather(_core.load_case_json(text, str(base_dir if base_dir is not None else Path.cwd())))
    path = Path(case)
    if not path.exists():
        raise _core.InputError(f"case file {str(path)!r} does not exist")
    if path.suffix.lower() == ".ork":
        import warnings

        from sdps.openrocket import OrkImportWarning, import_ork

        imported = import_ork(path)
        for note in imported.notes:
            warnings.warn(note, OrkImportWarning, stacklevel=2)
        return load_case(imported.case, base_dir=path.parent)
    return _with_weather(_core.load_case_file(str(path)))


def _with_weather(case: "_core.Case") -> "_core.Case":
    """Reads the weather file an [environment.weather] section names into its profiles (sdps.weather.case)."""
    from sdps.weather.case import prepare_loaded

    return prepare_loaded(case)


def case_schema() -> dict:
    """The JSON Schema of the case file."""
    return json.loads(_core.case_schema())


#: The history's column labels, built once (a DataFrame reuses an Index and its lookup table).
_COLUMN_INDEX: dict[tuple, pd.Index] = {}
_PHASE_DTYPES: dict[tuple, pd.CategoricalDtype] = {}


def _history_frame(raw: dict) -> pd.DataFrame:
    """The history DataFrame of a raw flight. The core hands over its buffer as one
    (columns x rows) array, each column contiguous; the frame takes it as one block
    without a copy. The phase codes become a categorical of the phase names."""
    names, phases = tuple(raw["columns"]), tuple(raw["phases"])
    index = _COLUMN_INDEX.get(names)
    if index is None:
        index = _COLUMN_INDEX.setdefault(names, pd.Index(names))
    dtype = _PHASE_DTYPES.get(phases)
    if dtype is None:
        dtype = _PHASE_DTYPES.setdefault(phases, pd.CategoricalDtype(list(phases)))
    columns = raw["history"]
    frame = pd.DataFrame(columns.T, columns=index, copy=False)
    codes = columns[names.index("phase")].astype(np.int8)
    # The codes come from the core's Phase enum (0..3), so they need no check.
    try:
        frame["phase"] = pd.Categorical.from_codes(codes, dtype=dtype, validate=False)
    except TypeError:  # pandas < 2.1 has no `validate`
        frame["phase"] = pd.Categorical.from_codes(codes, dtype=dtype)
    return frame


class Flight:
    """A simulated flight.

    - ``summary``: dict of the key numbers (apogee, burnout, max Mach, impact...).
    - ``history``: pandas DataFrame, one row per output time (columns in SI units,
      angles in degrees, named with their units).
    - ``events``: list of dicts (name, time_s, altitude_agl_m).
    - ``end_reason``: why the flight ended; ``failed`` is True for a numerical failure
      (the partial history is kept).
    - ``warnings``: what is physically doubtful about the result, a list of dicts
      (``code``, ``message``, ``time_s``); see docs/reliability.md.
    - ``bodies``: a staged flight's dropped stages (``[[stages]]``), each a :class:`Flight`
      from its separation to its own end (its ``case_name`` is the stage's name); empty for one body.
    """

    #: The frame of ``history`` once built, else the raw columns it is built from.
    _history: pd.DataFrame | None = None
    _raw_history: dict | None = None

    def __init__(self, raw: dict | None, case_name: str):
        self.case_name = case_name
        if raw is None:  # filled in by Flight.load
            return
        self.summary: dict = json.loads(raw["summary"])
        self.events: list = json.loads(raw["events"])
        self.end_reason: str = raw["end_reason"]
        self.failed: bool = bool(raw["failed"])
        # The DataFrame is built on first use: its assembly (the categorical
        # phase column splits the frame's block) costs more than a hundred
        # microseconds, a twentieth of a whole flight, for a caller that reads the summary only.
        self._raw_history = {k: raw[k] for k in ("columns", "phases", "history")}
        self.bodies: list[Flight] = [Flight(b, json.loads(b["summary"]).get("name", "")) for b in raw.get("bodies", [])]

    @property
    def history(self) -> pd.DataFrame:
        """One row per output time (built from the core's columns on first use)."""
        if self._history is None:
            if self._raw_history is None:
                raise AttributeError("this flight has no history")
            self._history = _history_frame(self._raw_history)
            self._raw_history = None
        return self._history

    @history.setter
    def history(self, frame: pd.DataFrame) -> None:
        self._history, self._raw_history = frame, None

    @classmethod
    def load(cls, outdir: str | os.PathLike) -> "Flight":
        """Reads a flight back from a results folder (``sdps run`` output):
        trajectory.parquet (or trajectory.csv) and summary.json."""
        outdir = Path(outdir)
        summary_path = outdir / "summary.json"
        if not outdir.is_dir():
            raise _core.InputError(f"results folder {str(outdir)!r} does not exist")
        if not summary_path.is_file():
            raise _core.InputError(f"{str(outdir)!r} has no summary.json: expected the output folder of `sdps run`")
        try:
            saved = json.loads(summary_path.read_text())
            summary, events = dict(saved["summary"]), list(saved.get("events", []))
        except (ValueError, KeyError, TypeError) as exc:
            raise _core.FileFormatError(f"{summary_path}: expected JSON with \"summary\" and \"events\" ({exc})") from exc
        history = None
        for name, reader in (("trajectory.parquet", pd.read_parquet), ("trajectory.csv", pd.read_csv)):
            if (outdir / name).is_file():
                try:
                    history = reader(outdir / name)
                except Exception as exc:  # pyarrow and the CSV parser raise many types
                    raise _core.FileFormatError(f"{outdir / name}: cannot be read ({exc})") from exc
                break
        if history is None:
            raise _core.InputError(f"{str(outdir)!r} has no trajectory.parquet or trajectory.csv")
        flight = cls(None, summary.get("name", outdir.name))
        flight.summary, flight.events, flight.history = summary, events, history
        flight.bodies = [cls.load(d) for d in sorted((outdir / "bodies").glob("*")) if (d / "summary.json").is_file()]
        flight.end_reason = summary.get("end_reason", "")
        # EndReason::describe (crates/sdps-core/src/flight/summary.rs): "failed: <why>" for a numerical failure.
        flight.failed = flight.end_reason.startswith("failed")
        return flight

    @property
    def warnings(self) -> list[dict]:
        """The flight's sanity warnings (code, message, time_s), from its summary."""
        return list(self.summary.get("warnings", []))

    def __repr__(self) -> str:
        s = self.summary
        apogee = s.get("apogee_agl_m")
        apogee_text = f"{apogee:.1f} m AGL" if apogee is not None else "none"
        return f"<Flight {self.case_name!r}: apogee {apogee_text}, {len(self.history)} rows, {self.end_reason}>"

    def to_csv(self, path: str | os.PathLike) -> Path:
        """Writes the history as CSV (the phase as its name)."""
        path = Path(path)
        self.history.to_csv(path, index=False, float_format="%.10g")
        return path

    def to_parquet(self, path: str | os.PathLike) -> Path:
        """Writes the history as Parquet (requires pyarrow)."""
        path = Path(path)
        self.history.to_parquet(path, index=False)
        return path

    def plot(self, kind: str = "summary", **kwargs):
        """A matplotlib Figure: ``"summary"`` (one page), ``"trajectory_3d"``, ``"trajectory_views"``
        (two elevations at true scale), ``"ground_track"`` (over the site map) or a time plot
        (``sdps.plots.TIME_PLOTS``: ``"altitude"``, ``"mach"``, ``"alpha_beta"``...); ``ax=`` draws a
        one-panel time plot onto a given axis, so that two flights overlay."""
        from sdps import plots

        makers = {"summary": plots.summary_figure, "trajectory_3d": plots.trajectory_3d,
                  "trajectory_views": plots.trajectory_views, "ground_track": plots.ground_track}
        if kind in makers:
            return makers[kind](self, **kwargs)
        return plots.time_plot(self, kind, **kwargs)  # ax=: onto another flight's axis, to overlay

    def _repr_html_(self) -> str:
        """Jupyter's rich display: the key numbers as a table (sdps.report.notebook)."""
        from sdps.report.notebook import flight_html_summary

        return flight_html_summary(self)

    def info(self) -> None:
        """Prints the full text summary (as `sdps run` prints it)."""
        from sdps.report.html import _flight_text

        print(_flight_text(self))

    def report(self, path: str | os.PathLike, case_toml: str | None = None) -> Path:
        """Writes the interactive HTML page of the flight (sdps.report.html.flight_report)."""
        from sdps.report.data import history_wind
        from sdps.report.html import flight_report

        return flight_report(self, path, case_toml=case_toml, wind=history_wind(self))

    def to_kml(self, path: str | os.PathLike) -> Path:
        """Writes the trajectory, events, pad and impact point as KML (Google Earth)."""
        from sdps.geo_export import flight_kml

        return flight_kml(self, path)

    def to_geojson(self, path: str | os.PathLike) -> Path:
        """Writes the trajectory, events, pad and impact point as GeoJSON."""
        from sdps.geo_export import flight_geojson

        return flight_geojson(self, path)

    def summary_json(self) -> str:
        """The summary and events as JSON text."""
        return json.dumps({"summary": self.summary, "events": self.events}, indent=2)


def simulate(case: CaseLike, record: bool = True) -> Flight:
    """Flies a case (a path, a dict or a loaded case) and returns the :class:`Flight`."""
    loaded = load_case(case)
    return Flight(_core.simulate(loaded, record), loaded.name)
