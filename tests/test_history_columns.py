"""The history handed over in columns: ``sdps.simulate(...).history`` against the
history recorded row by row.

Reference: the golden snapshots (crates/sdps-core/tests/golden/*.json,
``history_every_1s``), blessed by the row-by-row recorder before the history was
kept in columns; JSON keeps an f64 exactly. The handover (one columns x rows array
from the core, one DataFrame block) must reproduce those rows to round-off
(1e-12 relative, with a floor of 1e-12 of each column's largest magnitude, as the
Rust test of the same name), keep the column names and order, the phase names as
a categorical, and write the same Parquet and CSV files.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import sdps
from sdps import _core

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "crates" / "sdps-core" / "tests" / "golden"
CASES = ["validation-vehicle", "validation-vehicle-parachute", "phoenix-hybrid"]
REL_TOL = 1e-12


@pytest.mark.parametrize("name", CASES)
def test_history_equals_the_row_built_one(name):
    flight = sdps.simulate(ROOT / "examples" / f"{name}.toml")
    golden = json.loads((GOLDEN / f"{name}.json").read_text())
    h = flight.history
    assert list(h.columns) == golden["history_columns"]
    assert isinstance(h["phase"].dtype, pd.CategoricalDtype)
    assert list(h["phase"].cat.categories) == ["rail", "powered", "coast", "under_canopy"]
    want = np.array([[np.nan if v is None else v for v in row] for row in golden["history_every_1s"]])
    whole = h[np.abs(h["time_s"] - h["time_s"].round()) < 1e-9]
    assert len(whole) == len(want)
    codes = whole["phase"].cat.codes.to_numpy()
    np.testing.assert_array_equal(codes, want[:, 1])
    got = whole.drop(columns="phase").to_numpy(dtype=float)
    ref = np.delete(want, 1, axis=1)
    floor = REL_TOL * np.nanmax(np.abs(ref), axis=0)
    both_nan = np.isnan(got) & np.isnan(ref)
    ok = both_nan | (np.abs(got - ref) <= REL_TOL * np.abs(ref) + floor)
    assert ok.all(), f"{name}: {np.argwhere(~ok)[:5]}"


def test_the_frame_takes_the_core_buffer_without_a_copy():
    case = sdps.load_case(ROOT / "examples" / "validation-vehicle.toml")
    raw = _core.simulate(case, True)
    buffer = raw["history"]
    assert buffer.shape == (len(raw["columns"]), buffer.shape[1]) and buffer.flags["C_CONTIGUOUS"]
    frame = sdps.flight._history_frame(raw)
    for name in ("time_s", "mach", "ecef_y_m"):
        column = frame[name].to_numpy()
        assert np.shares_memory(column, buffer), name
        np.testing.assert_array_equal(column, buffer[raw["columns"].index(name)])


def test_written_files_keep_their_columns_and_values(tmp_path):
    flight = sdps.simulate(ROOT / "examples" / "validation-vehicle.toml")
    back = pd.read_parquet(flight.to_parquet(tmp_path / "t.parquet"))
    pd.testing.assert_frame_equal(back, flight.history)
    csv = pd.read_csv(flight.to_csv(tmp_path / "t.csv"))
    assert list(csv.columns) == list(flight.history.columns)
    assert list(csv["phase"].unique()) == ["rail", "powered", "coast"]
    # %.10g in the CSV: ten significant digits.
    np.testing.assert_allclose(csv["altitude_agl_m"], flight.history["altitude_agl_m"], rtol=1e-9, atol=1e-9)
