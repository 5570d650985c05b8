"""Flying candidates: a design (values at key paths) -> the quantities its
objectives and constraints read.

One function, :func:`evaluate_payload`, flies one candidate from a picklable
payload (the candidate's case as JSON, its folder, what to compute); every
backend calls it, so the local thread pool and a Dask cluster give the same
numbers. The flights run in the Rust core with the GIL released, so the
candidates of a batch fly in parallel on the local threads. A candidate's
Monte Carlo (robust terms) is the core's own Monte Carlo plan on the
candidate's case: the case's ``[montecarlo]`` inputs and failures, with the same
seed for every candidate (common random numbers: two candidates are compared
on the same draws, so their difference is not masked by sampling noise).
"""

from __future__ import annotations

import copy
import json
import math
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from sdps import _core
from sdps.errors import InputError, SdpsError
from sdps.optimize import keypaths
from sdps.optimize.config import ELLIPSE_LEVELS, Study

__all__ = ["CaseEvaluator", "FunctionEvaluator", "evaluate_payload", "nominal_quantities", "statistic"]


def statistic(values: Sequence[float], name: str) -> float:
    """A statistic of the finite values (NaN when there are none): mean, sd (n - 1),
    min, max, median or pNN (linear interpolation between order statistics, numpy's default)."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0 or (name == "sd" and x.size < 2):
        return math.nan
    if name == "mean":
        return float(x.mean())
    if name == "sd":
        return float(x.std(ddof=1))
    if name == "min":
        return float(x.min())
    if name == "max":
        return float(x.max())
    if name == "median":
        return float(np.median(x))
    return float(np.percentile(x, float(name[1:])))


def nominal_quantities(summary: Mapping[str, Any]) -> dict[str, float]:
    """The numbers of a flight's summary, with each deployment's as
    ``deployment.<name>.<field>``; a missing number (no impact) is NaN."""
    out: dict[str, float] = {}
    for k, v in summary.items():
        if isinstance(v, bool):
            out[k] = float(v)
        elif isinstance(v, (int, float)):
            out[k] = float(v)
        elif v is None:
            out[k] = math.nan
    for d in summary.get("deployments") or []:
        for f in ("time_s", "altitude_agl_m", "speed_m_s"):
            if f in d:
                out[f"deployment.{d['name']}.{f}"] = float(d[f])
    return out


def _signed_distances(polygon, north, east) -> np.ndarray:
    """Distance of each point to the polygon's boundary, positive inside, negative outside."""
    import shapely

    pts = shapely.points(np.asarray(east, dtype=float), np.asarray(north, dtype=float))
    d = shapely.distance(polygon.exterior, pts)
    inside = shapely.contains(polygon, pts)
    return np.where(inside, d, -d)


def _polygon(points_north_east):
    from shapely.geometry import Polygon

    return Polygon([(e, n) for n, e in points_north_east])


def _robust_quantities(table, stats: Sequence[tuple[str, str]], range_ne, wanted: Sequence[str]) -> dict[str, float]:
    out = {f"{s}({c})": statistic(table[c], s) if c in table else math.nan for s, c in stats}
    out["mc_ok_fraction"] = float((table["status"] == "ok").mean())
    if range_ne is not None:
        poly = _polygon(range_ne)
        n = np.asarray(table["impact_north_m"], dtype=float)
        e = np.asarray(table["impact_east_m"], dtype=float)
        landed = np.isfinite(n) & np.isfinite(e)
        inside = np.zeros(len(n), dtype=bool)
        if landed.any():
            inside[landed] = _signed_distances(poly, n[landed], e[landed]) >= 0
        out["probability_inside_range"] = float(inside.mean())
        for name, p in ELLIPSE_LEVELS.items():
            if name not in wanted:
                continue
            if landed.sum() < 3:
                out[name] = math.nan
                continue
            from sdps.ellipses import dispersion_ellipse, ellipse_boundary

            bn, be = ellipse_boundary(dispersion_ellipse(n[landed], e[landed], p), points=181)
            out[name] = float(_signed_distances(poly, bn, be).min())
    return out


def evaluate_payload(payload: Mapping[str, Any]) -> dict:
    """Flies one candidate: its nominal flight and, when asked, its Monte Carlo.

    ``payload``: ``case`` (JSON text), ``base_dir``, ``stats`` ([statistic,
    column] pairs of the Monte Carlo table), ``wanted`` (the quantities the terms
    read), ``robust`` (None or {samples, seed}), ``range`` (the polygon's
    [north, east] points or None). Returns ``status`` (``ok``, ``failed``: the
    flight did not finish, ``invalid_input``: the design is not a valid case),
    ``reason`` and ``quantities``."""
    try:
        case = _core.load_case_json(payload["case"], payload["base_dir"])
        raw = _core.simulate(case, False)
    except SdpsError as exc:
        kind = "failed" if isinstance(exc, _core.SimulationError) else "invalid_input"
        return {"status": kind, "reason": str(exc), "quantities": {}}
    summary = json.loads(raw["summary"])
    quantities = nominal_quantities(summary)
    range_ne = payload.get("range")
    if range_ne is not None:
        quantities["range_margin_m"] = float(_signed_distances(
            _polygon(range_ne), [summary.get("impact_north_m") or math.nan],
            [summary.get("impact_east_m") or math.nan])[0]) if summary.get("impact_north_m") is not None else math.nan
    status, reason = ("failed", summary.get("end_reason", "")) if raw["failed"] else ("ok", "")
    robust = payload.get("robust")
    if robust is not None and status == "ok":
        try:
            plan = _core.monte_carlo_plan(case, robust["samples"], robust["seed"])
            names, cols = plan.run(list(range(plan.samples)), int(payload.get("threads", 1)))
        except SdpsError as exc:
            return {"status": "invalid_input", "reason": f"Monte Carlo: {exc}", "quantities": quantities}
        import pandas as pd

        table = pd.DataFrame({n: cols[n] for n in names})
        quantities.update(_robust_quantities(table, payload.get("stats", []), range_ne, payload.get("wanted", [])))
    return {"status": status, "reason": reason, "quantities": quantities}


class CaseEvaluator:
    """Flies the candidates of a study on a case.

    ``threads`` local threads (0: one per core) fly the candidates of a batch in
    parallel; with ``scheduler`` (``"local"`` or a Dask address, as
    :func:`sdps.monte_carlo`) each candidate is a Dask task."""

    def __init__(self, loaded: "_core.Case", study: Study, threads: int = 0, scheduler: str | None = None,
                 workers: int | None = None):
        self.loaded = loaded
        self.study = study
        self.tree = json.loads(loaded.to_json())
        self.tree.pop("optimize", None)
        self.base_dir = loaded.base_dir
        self.threads = int(threads) or (os.cpu_count() or 1)
        self.scheduler = scheduler
        self.workers = workers
        self._client = None
        self.steps = {v.key: keypaths.resolve(v.key, self.tree, f"optimize.variables[{i}].key")
                      for i, v in enumerate(study.variables)}
        robust_terms = [t for t in study.terms if t.robust]
        self.stats = sorted({(t.statistic, t.quantity) for t in robust_terms if t.statistic})
        self.robust = None
        if robust_terms:
            mc = self.tree.get("montecarlo") or {}
            if not (mc.get("vary") or mc.get("fail")):
                t = robust_terms[0]
                raise InputError(
                    f"{t.key}: {t.label} is over a Monte Carlo of each candidate, but the case has no "
                    f"[[montecarlo.vary]] or [[montecarlo.fail]] to draw from (see docs/montecarlo.md)", key=t.key)
            seed = study.robust_seed if study.robust_seed is not None else int(mc.get("seed", 0))
            self.robust = {"samples": study.robust_samples, "seed": seed}

    def baseline(self) -> dict:
        """The case as written (the design variables at their values in the file)."""
        return {k: keypaths.get_value(self.tree, s) for k, s in self.steps.items()}

    def case_tree(self, params: Mapping[str, Any]) -> dict:
        tree = copy.deepcopy(self.tree)
        for key, value in params.items():
            keypaths.set_value(tree, self.steps[key], value)
        return tree

    def payload(self, params: Mapping[str, Any]) -> dict:
        return {"case": json.dumps(self.case_tree(params), allow_nan=False), "base_dir": self.base_dir,
                "stats": [list(s) for s in self.stats], "wanted": [t.quantity for t in self.study.terms],
                "robust": self.robust, "range": self.study.range_north_east_m, "threads": 1}

    def __call__(self, batch: Sequence[Mapping[str, Any]]) -> list[dict]:
        payloads = [self.payload(p) for p in batch]
        if self.scheduler:
            results = self._dask(payloads)
        elif len(payloads) == 1 or self.threads == 1:
            if len(payloads) == 1 and self.robust is not None:
                payloads[0]["threads"] = self.threads
            results = [evaluate_payload(p) for p in payloads]
        else:
            with ThreadPoolExecutor(max_workers=min(self.threads, len(payloads))) as pool:
                results = list(pool.map(evaluate_payload, payloads))
        # The design's own numbers are quantities too (minimise an oxidizer mass, a fin area...).
        for params, r in zip(batch, results):
            for k, v in params.items():
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    r["quantities"].setdefault(k, float(v))
        return results

    def _dask(self, payloads: list[dict]) -> list[dict]:
        if self._client is None:
            from sdps.montecarlo import _dask_client

            self._client, self._cluster = _dask_client(self.scheduler, self.workers)
        futures = self._client.map(evaluate_payload, payloads, pure=False)
        return self._client.gather(futures)

    def close(self) -> None:
        if self._client is not None:
            self._client.close()
            if self._cluster is not None:
                self._cluster.close()
            self._client = None


class FunctionEvaluator:
    """A stand-in for the flights: ``function(params) -> {quantity: value}``
    (an analytic test problem run through the same study machinery)."""

    def __init__(self, function: Callable[[Mapping[str, Any]], Mapping[str, float]]):
        self.function = function

    def __call__(self, batch: Sequence[Mapping[str, Any]]) -> list[dict]:
        out = []
        for params in batch:
            try:
                q = {k: float(v) for k, v in self.function(params).items()}
                out.append({"status": "ok", "reason": "", "quantities": q})
            except SdpsError as exc:
                out.append({"status": "invalid_input", "reason": str(exc), "quantities": {}})
        return out

    def close(self) -> None:
        pass


def fly_designs(tree: Mapping, base_dir: str, designs: Sequence[Mapping[str, Any]], threads: int = 0,
                progress: Any = None, field: str = "key") -> list[dict]:
    """Flies the case ``tree`` once per design (key path -> value), in order,
    on ``threads`` local threads (0: one per core); each result as
    :func:`evaluate_payload` gives it (nominal flights only)."""
    base = copy.deepcopy(dict(tree))
    base.pop("optimize", None)
    steps: dict[str, list] = {}
    for d in designs:
        for k in d:
            if k not in steps:
                steps[k] = keypaths.resolve(k, base, field)

    def payload(design: Mapping[str, Any]) -> dict:
        t = copy.deepcopy(base)
        for k, v in design.items():
            keypaths.set_value(t, steps[k], v.item() if hasattr(v, "item") else v)
        return {"case": json.dumps(t, allow_nan=False), "base_dir": base_dir}

    n = int(threads) or (os.cpu_count() or 1)
    bar = None
    if progress is True:
        from tqdm import tqdm

        bar = tqdm(total=len(designs), unit="flight", dynamic_ncols=True)
    out: list[dict] = []
    try:
        with ThreadPoolExecutor(max_workers=n) as pool:
            for start in range(0, len(designs), 256):
                chunk = [payload(d) for d in designs[start:start + 256]]
                out += list(pool.map(evaluate_payload, chunk))
                if bar is not None:
                    bar.update(len(chunk))
                elif callable(progress):
                    progress(len(out), len(designs))
    finally:
        if bar is not None:
            bar.close()
    return out
