"""Global sensitivity of a case's outcomes to its ``[montecarlo]`` inputs
(``sdps sensitivity``, docs/sensitivity.md).

>>> import sdps
>>> result = sdps.sensitivity("examples/validation-vehicle-montecarlo.toml", samples=256)  # doctest: +SKIP
>>> result.ranked("apogee_agl_m")                                                            # doctest: +SKIP

Sobol first and total order indices with bootstrap confidence intervals
(Saltelli's design, SALib's estimators: :mod:`sdps.sensitivity.indices`), and a
one-at-a-time screening; a ranked table per outcome and a tornado plot. The
inputs have the distributions of the case's ``[[montecarlo.vary]]`` tables
(:mod:`sdps.sensitivity.inputs`); injected failures (``[[montecarlo.fail]]``)
are not inputs of the indices and are left out (every flight flies as designed).
"""

from __future__ import annotations

import json
import os
import sys
import types
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import pandas as pd

from sdps import _core
from sdps.errors import InputError
from sdps.sensitivity import indices as _indices
from sdps.sensitivity.inputs import UncertainInput, from_montecarlo

__all__ = ["sensitivity", "sensitivity_function", "SensitivityResult", "UncertainInput", "DEFAULT_OUTCOMES"]

DEFAULT_OUTCOMES = ("apogee_agl_m", "impact_distance_m", "impact_north_m", "impact_east_m", "max_mach")


@dataclass
class SensitivityResult:
    """``sobol``: rows (outcome, input) with ``S1``, ``S1_conf``, ``ST``, ``ST_conf``
    (half-widths of the ``confidence`` intervals); ``screening``: rows (outcome,
    input) with the swing of the outcome from the case as written;
    ``samples``: every flight's inputs and outcomes; ``baseline``: the outcomes
    of the case as written."""

    inputs: list[UncertainInput]
    outcomes: list[str]
    sobol: pd.DataFrame | None
    screening: pd.DataFrame | None
    baseline: dict
    samples: pd.DataFrame | None = None
    settings: dict = field(default_factory=dict)
    output: Path | None = None
    files: list = field(default_factory=list)

    def ranked(self, outcome: str) -> pd.DataFrame:
        """The inputs of one outcome, most influential first (by total order, else by swing)."""
        parts = []
        if self.sobol is not None:
            parts.append(self.sobol[self.sobol["outcome"] == outcome].set_index("input")
                         [["S1", "S1_conf", "ST", "ST_conf"]])
        if self.screening is not None:
            parts.append(self.screening[self.screening["outcome"] == outcome].set_index("input")
                         [["low_delta", "high_delta", "swing"]])
        if not parts:
            raise InputError(f"outcome {outcome!r}: no indices were computed")
        table = pd.concat(parts, axis=1)
        by = "ST" if "ST" in table and table["ST"].notna().any() else "swing"
        table = table.sort_values(by, ascending=False, key=lambda s: s.abs())
        table.insert(0, "rank", range(1, len(table) + 1))
        return table

    def table_text(self) -> str:
        lines = []
        for o in self.outcomes:
            lines.append(f"{o} (case as written: {self.baseline.get(o, float('nan')):,.6g})")
            lines.append(self.ranked(o).to_string(float_format=lambda v: f"{v:,.4g}"))
            lines.append("")
        return "\n".join(lines)

    def plot_tornado(self, outcome: str):
        from sdps.sensitivity.plots import tornado_figure

        return tornado_figure(self, outcome)

    def plot_sobol(self, outcome: str):
        from sdps.sensitivity.plots import sobol_figure

        return sobol_figure(self, outcome)

    def save_plots(self, outdir, formats=("png",), dpi: int = 100) -> list[Path]:
        from sdps.sensitivity.plots import save_plots

        return save_plots(self, outdir, formats=formats, dpi=dpi)


def _quantities(results: Sequence[dict], outcomes: Sequence[str]) -> pd.DataFrame:
    return pd.DataFrame([{o: r["quantities"].get(o, np.nan) for o in outcomes} for r in results])


def sensitivity_function(function: Callable[[pd.DataFrame], Any], inputs: Sequence[UncertainInput],
                         samples: int = 512, seed: int = 0, confidence: float = 0.95, resamples: int = 1000,
                         method: str = "both") -> SensitivityResult:
    """The same analysis of a stand-in model: ``function(inputs DataFrame) ->
    outcomes`` (a DataFrame or a dict of arrays, one row per input row)."""
    _check_method(method)
    inputs = list(inputs)
    sob = scr = None
    design = None
    base_row = pd.DataFrame([{i.key: i.nominal if i.nominal is not None else float(i.ppf(0.5)) for i in inputs}])
    base = _indices.evaluate_function(function, base_row).iloc[0]
    outcomes = list(base.index)
    if method in ("sobol", "both"):
        design = _indices.sobol_samples(inputs, samples, seed)
        y = _indices.evaluate_function(function, design)
        sob = _indices.sobol_indices(inputs, y, confidence, resamples, seed)
        design = pd.concat([design, y], axis=1)
    if method in ("screening", "both"):
        points = _indices.screening_points(inputs)
        rows = pd.DataFrame([{**base_row.iloc[0].to_dict(), k: v} for k, v in points])
        scr = _indices.screening_table(inputs, points, base, _indices.evaluate_function(function, rows))
    return SensitivityResult(inputs, outcomes, sob, scr, base.to_dict(), design,
                             {"samples": samples, "seed": seed, "confidence": confidence, "method": method})


def _check_method(method: str) -> None:
    if method not in ("sobol", "screening", "both"):
        raise InputError(f"method = {method!r}: expected \"sobol\", \"screening\" or \"both\"", key="method",
                         value=repr(method), expected="sobol, screening or both")


def sensitivity(case, outcomes: Sequence[str] = DEFAULT_OUTCOMES, samples: int = 256, seed: int | None = None,
                method: str = "both", confidence: float = 0.95, resamples: int = 1000, threads: int = 0,
                output: str | os.PathLike | None = None, progress: Any = None, plots: bool = False
                ) -> SensitivityResult:
    """Sensitivity of ``outcomes`` (flight summary numbers) to the case's
    ``[[montecarlo.vary]]`` inputs.

    - ``samples``: N, the base samples of the Sobol design (a power of 2; N (D + 2) flights);
    - ``method``: ``"sobol"``, ``"screening"`` (one at a time, 2 D flights) or ``"both"``;
    - ``confidence``: level of the bootstrap intervals; ``seed``: default the case's ``montecarlo.seed``;
    - ``output``: a folder for ``indices.csv``, ``screening.csv``, ``samples.parquet``,
      ``sensitivity.json`` and, with ``plots``, the tornado and Sobol figures.
    """
    from sdps.flight import load_case
    from sdps.montecarlo import _check_something_varies
    from sdps.optimize.evaluate import fly_designs

    _check_method(method)
    if not 0.0 < confidence < 1.0:
        raise InputError(f"confidence = {confidence!r}: expected a level in (0, 1), e.g. 0.95", key="confidence")
    loaded = load_case(case)
    tree = json.loads(loaded.to_json())
    mc = tree.get("montecarlo") or {}
    _check_something_varies(case, loaded, mc)
    _core.monte_carlo_plan(loaded, 1, 0)  # the core's checks of every key path and distribution
    inputs = from_montecarlo(tree)
    if not inputs:
        raise InputError("the case's [montecarlo] section has failures but no [[montecarlo.vary]] input: a "
                         "sensitivity study needs at least one", key="montecarlo.vary")
    seed = int(seed if seed is not None else mc.get("seed", 0))
    base_run = fly_designs(tree, loaded.base_dir, [{}], threads=1)[0]
    if base_run["status"] == "invalid_input":
        raise InputError(f"the case as written: {base_run['reason']}")
    missing = [o for o in outcomes if o not in base_run["quantities"]]
    if missing:
        raise InputError(f"outcome {missing[0]!r}: not a number of the flight's summary (it has: "
                         f"{', '.join(sorted(base_run['quantities']))})", key="outcomes", value=missing[0])
    base = pd.Series({o: base_run["quantities"][o] for o in outcomes})
    sob = scr = design = None
    if method in ("sobol", "both"):
        design = _indices.sobol_samples(inputs, samples, seed)
        results = fly_designs(tree, loaded.base_dir, design.to_dict("records"), threads=threads, progress=progress,
                              field="montecarlo.vary.key")
        y = _quantities(results, outcomes)
        sob = _indices.sobol_indices(inputs, y, confidence, resamples, seed)
        design = pd.concat([design, y, pd.DataFrame({"status": [r["status"] for r in results]})], axis=1)
    if method in ("screening", "both"):
        points = _indices.screening_points(inputs)
        results = fly_designs(tree, loaded.base_dir, [{k: v} for k, v in points], threads=threads)
        scr = _indices.screening_table(inputs, points, base, _quantities(results, outcomes))
    settings = {"case": loaded.name, "samples": samples, "seed": seed, "confidence": confidence,
                "resamples": resamples, "method": method,
                "flights": (0 if design is None else len(design)) + (0 if scr is None else len(points)) + 1}
    result = SensitivityResult(inputs, list(outcomes), sob, scr, base.to_dict(), design, settings)
    if output is not None:
        result.output = Path(output)
        result.files = _write(result, plots)
    return result


def _plain(node: Any) -> Any:
    """JSON-ready: numpy numbers as Python numbers, NaN as null."""
    if isinstance(node, dict):
        return {str(k): _plain(v) for k, v in node.items()}
    if isinstance(node, (list, tuple)):
        return [_plain(v) for v in node]
    if hasattr(node, "item"):
        node = node.item()
    if isinstance(node, float) and not np.isfinite(node):
        return None
    return node


def _write(result: SensitivityResult, plots: bool) -> list[Path]:
    out = result.output
    out.mkdir(parents=True, exist_ok=True)
    files = []
    if result.sobol is not None:
        files.append(out / "indices.csv")
        result.sobol.to_csv(files[-1], index=False)
    if result.screening is not None:
        files.append(out / "screening.csv")
        result.screening.to_csv(files[-1], index=False)
    if result.samples is not None:
        files.append(out / "samples.parquet")
        result.samples.to_parquet(files[-1], index=False)
    summary = {**result.settings, "baseline": result.baseline,
               "inputs": [{"key": i.key, "distribution": i.describe()} for i in result.inputs],
               "ranked": {o: result.ranked(o).reset_index().to_dict("records") for o in result.outcomes}}
    files.append(out / "sensitivity.json")
    files[-1].write_text(json.dumps(_plain(summary), indent=2, allow_nan=False) + "\n")
    if plots:
        files += result.save_plots(out / "plots")
    return files


class _CallableModule(types.ModuleType):
    """``sdps.sensitivity(...)`` is :func:`sensitivity`, and ``sdps.sensitivity`` stays the package of its parts."""

    def __call__(self, *args, **kwargs):
        return sensitivity(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
