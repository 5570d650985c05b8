"""A large Monte Carlo run in bounded memory (``keep_table=False``): the output
files are written chunk by chunk. Reference: the same run written from the whole
table (``keep_table=True``, the writer every other run uses); both must give the
same flights.parquet table, the same flights.csv text, the same summary.json."""

from __future__ import annotations

import pandas as pd
import pytest

import sdps
from sdps.errors import InputError

from _cases import SPHERE  # noqa: E402

CASE = SPHERE + """[montecarlo]
samples = 130
seed = 3
[[montecarlo.vary]]
key = "aerodynamics.cd"
dist = "normal"
relative_sd = 0.1
[[montecarlo.vary]]
key = "environment.wind.speed_m_s"
dist = "uniform"
low = 0.0
high = 60.0
"""


def test_streamed_outputs_equal_the_whole_table_outputs(tmp_path):
    path = tmp_path / "sphere.toml"
    path.write_text(CASE)
    whole = sdps.monte_carlo(path, threads=2, chunk_size=40, output=tmp_path / "whole")
    streamed = sdps.monte_carlo(path, threads=2, chunk_size=40, output=tmp_path / "streamed", keep_table=False)
    a, b = tmp_path / "whole", tmp_path / "streamed"
    pd.testing.assert_frame_equal(pd.read_parquet(b / "flights.parquet"), pd.read_parquet(a / "flights.parquet"))
    assert (b / "flights.csv").read_text() == (a / "flights.csv").read_text()
    assert (b / "summary.json").read_text() == (a / "summary.json").read_text()
    assert streamed.summary == whole.summary
    # The returned table is the whole one without its text column.
    pd.testing.assert_frame_equal(streamed.table, whole.table.drop(columns=["reason"]))
    assert [p.name for p in streamed.files] == ["flights.parquet", "flights.csv", "summary.json"]


def test_streaming_needs_an_output_folder(tmp_path):
    path = tmp_path / "sphere.toml"
    path.write_text(CASE)
    with pytest.raises(InputError, match="keep_table"):
        sdps.monte_carlo(path, samples=5, keep_table=False)
