"""Design optimisation under constraints (``sdps optimize``, docs/optimize.md).

>>> import sdps
>>> result = sdps.optimize("examples/optimize-fins.toml", output="out/fins")   # doctest: +SKIP
>>> result.best["params"], result.best["objectives"]                          # doctest: +SKIP

A case's ``[optimize]`` section names the design variables (key paths of the
case with bounds, integers, choices), the objectives (maximise, minimise or
reach a target of any summary quantity) and the constraints; a term with a
``statistic`` is taken over a Monte Carlo of each candidate (the case's
``[montecarlo]``). optuna's samplers propose the candidates (TPE, NSGA-II for
several objectives, CMA-ES, random), seeded; each batch of candidates flies in
parallel in the Rust core; the study is an optuna journal file, so a killed
run resumes. Outputs: ``history.parquet`` (one row per trial), ``best.json``,
the best design as a complete case file (``best-case.toml``; with several
objectives one file per design of the Pareto front) and the convergence and
Pareto figures.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import types
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import pandas as pd

from sdps import _core
from sdps.errors import InputError
from sdps.optimize import config
from sdps.optimize.config import Study, Term, Variable
from sdps.optimize.evaluate import CaseEvaluator, FunctionEvaluator, evaluate_payload
from sdps.optimize.study import STUDY_FILE, best_row, history_table, pareto_mask, run_study

__all__ = ["optimize", "optimize_function", "OptimizeResult", "Study", "Variable", "Term", "CaseEvaluator",
           "FunctionEvaluator", "evaluate_payload", "read_section"]


@dataclass
class OptimizeResult:
    """A study's outcome.

    - ``history``: one row per trial (``trial``, ``batch``, ``status``, the design
      variables by key path, ``objective_i`` (the quantity), ``score_i`` (what the
      sampler optimised: the quantity, or |quantity - target|), ``constraint_i``,
      ``violation_i`` (<= 0: met), ``feasible`` and every quantity computed);
    - ``best``: the best feasible trial (one objective), a dict of ``trial``,
      ``params``, ``objectives``, ``constraints``, or None when no trial is feasible;
    - ``pareto``: the feasible non-dominated trials (several objectives), rows of ``history``;
    - ``output``, ``files``: the folder and what was written there.
    """

    study: Study
    history: pd.DataFrame
    best: dict | None
    pareto: pd.DataFrame | None
    output: Path | None = None
    files: list = field(default_factory=list)

    def plot_convergence(self):
        from sdps.optimize.plots import convergence_figure

        return convergence_figure(self.history, [t.axis_label for t in self.study.objectives], self.study.directions)

    def plot_pareto(self):
        from sdps.optimize.plots import pareto_figure

        if self.pareto is None:
            raise InputError("a Pareto front needs at least two objectives")
        return pareto_figure(self.history, [t.axis_label for t in self.study.objectives], self.pareto)

    def save_plots(self, outdir, formats=("png",), dpi: int = 100) -> list[Path]:
        from sdps.optimize.plots import save_plots

        return save_plots(self, outdir, formats=formats, dpi=dpi)


def read_section(loaded: "_core.Case", settings: Mapping[str, Any] | None = None) -> dict:
    """The case's ``[optimize]`` table, with ``settings`` (keys of the section) laid over it."""
    section = json.loads(loaded.to_json()).get("optimize")
    if section is None and settings is None:
        raise InputError(f"{loaded.name!r}: the case has no [optimize] section (design variables, objectives; "
                         f"see docs/optimize.md)", key="optimize")
    merged = dict(section or {})
    merged.update(settings or {})
    return merged


def _row_to_best(row: pd.Series, study: Study) -> dict:
    return {"trial": int(row["trial"]),
            "params": {v.key: _plain(row[v.key]) for v in study.variables},
            "objectives": {t.label: float(row[f"objective_{i}"]) for i, t in enumerate(study.objectives)},
            "constraints": {f"{t.label} in [{t.min if t.min is not None else '-inf'}, "
                            f"{t.max if t.max is not None else 'inf'}]": float(row[f"constraint_{i}"])
                            for i, t in enumerate(study.constraints)}}


def _plain(v: Any) -> Any:
    return v.item() if hasattr(v, "item") else v


def _summarize(s, study: Study) -> tuple[pd.DataFrame, dict | None, pd.DataFrame | None]:
    history = history_table(s, study)
    if len(study.objectives) == 1:
        row = best_row(history, study)
        return history, (None if row is None else _row_to_best(row, study)), None
    ok = history[history["feasible"]] if len(history) else history
    if not len(ok):
        return history, None, ok
    scores = ok[[f"score_{i}" for i in range(len(study.objectives))]].to_numpy()
    front = ok[pareto_mask(scores, study.directions)].reset_index(drop=True)
    return history, None, front


def optimize_function(function: Callable[[Mapping[str, Any]], Mapping[str, float]],
                      settings: Mapping[str, Any], output: str | os.PathLike | None = None,
                      resume: bool = False, overwrite: bool = False) -> OptimizeResult:
    """The same study machinery on a stand-in: ``function(params) -> {quantity: value}``
    instead of flights (the analytic test problems of the tests and docs)."""
    study = config.parse(settings)
    outdir = Path(output) if output is not None else None
    storage = _prepare_folder(outdir, resume, overwrite)
    try:
        s = run_study(study, FunctionEvaluator(function), storage, resume,
                      digest=_digest(study.settings()))
    finally:
        _release(outdir)
    history, best, pareto = _summarize(s, study)
    return OptimizeResult(study, history, best, pareto, outdir)


_LOCKS: dict = {}


def _prepare_folder(outdir: Path | None, resume: bool, overwrite: bool) -> Path | None:
    if outdir is None:
        return None
    from sdps.montecarlo import _FolderLock

    outdir.mkdir(parents=True, exist_ok=True)
    lock = _FolderLock(outdir)
    _LOCKS[str(outdir)] = lock
    journal = outdir / STUDY_FILE
    if overwrite:
        for name in (STUDY_FILE, STUDY_FILE + ".lock", "history.parquet", "best.json", "best-case.toml"):
            p = outdir / name
            if p.is_dir():
                shutil.rmtree(p)
            elif p.exists():
                p.unlink()
        shutil.rmtree(outdir / "pareto", ignore_errors=True)
    elif journal.exists() and not resume:
        _release(outdir)
        raise InputError(f"{outdir} already holds a study: pass --resume to continue it, or --overwrite to start "
                         f"again", path=str(journal))
    return journal


def _release(outdir: Path | None) -> None:
    if outdir is not None:
        lock = _LOCKS.pop(str(outdir), None)
        if lock is not None:
            lock.release()


def _digest(obj: Any) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True, default=str).encode()).hexdigest()


def _check_design_space(evaluator: CaseEvaluator, study: Study) -> None:
    """Every bound and choice, one variable at a time (the others as in the
    case), must give a valid case: a bound outside a key's valid range is reported
    before any flight, with the variable's key."""
    base = evaluator.baseline()
    for i, v in enumerate(study.variables):
        values = list(v.choices) if v.kind == "choice" else [v.low, v.high]
        for value in values:
            params = dict(base)
            params[v.key] = value
            try:
                _core.load_case_json(json.dumps(evaluator.case_tree(params)), evaluator.base_dir)
            except (InputError, _core.FileFormatError) as exc:
                which = "choice" if v.kind == "choice" else ("low" if value == v.low else "high")
                raise InputError(f"optimize.variables[{i}].{'choices' if which == 'choice' else which} = {value!r} "
                                 f"({v.key}): the case is not valid there: {exc}",
                                 key=f"optimize.variables[{i}].{which if which != 'choice' else 'choices'}",
                                 value=repr(value)) from None


def _check_quantities(evaluator: CaseEvaluator, study: Study) -> dict:
    """Flies the case as written; every term's quantity must be one it gives."""
    base = evaluator([evaluator.baseline()])[0]
    if base["status"] == "invalid_input":
        raise InputError(f"the case as written: {base['reason']}")
    nominal = {k for k in base["quantities"] if "(" not in k} | {v.key for v in study.variables if v.kind != "choice"}
    columns: set[str] = set()
    if evaluator.robust is not None:
        plan = _core.monte_carlo_plan(evaluator.loaded, 3, 0)
        names, _ = plan.run([0], 1)
        columns = set(names)
    for t in study.terms:
        if t.quantity in config.RANGE_QUANTITIES:
            continue
        if t.statistic is None and t.quantity not in nominal:
            raise InputError(f"{t.key}: {t.quantity!r} is not a number of the flight's summary (it has: "
                             f"{', '.join(sorted(nominal))})", key=t.key, value=t.quantity)
        if t.statistic is not None and t.quantity not in columns:
            cols = sorted(c for c in columns if c not in ("sample", "status", "reason"))
            raise InputError(f"{t.key}: {t.quantity!r} is not a column of the Monte Carlo table (it has: "
                             f"{', '.join(cols)})", key=t.key, value=t.quantity)
    return base


def optimize(case, settings: Mapping[str, Any] | None = None, output: str | os.PathLike | None = None,
             resume: bool = False, overwrite: bool = False, trials: int | None = None, seed: int | None = None,
             threads: int = 0, scheduler: str | None = None, workers: int | None = None,
             progress: Any = None, plots: bool = False) -> OptimizeResult:
    """Runs the ``[optimize]`` study of a case (a path, a dict or a loaded case).

    - ``settings``: keys of the ``[optimize]`` section laid over the case's (or the whole section);
    - ``trials``, ``seed``: override the section's;
    - ``output``: a folder for ``study.journal`` (the resumable study),
      ``history.parquet``, ``best.json``, ``best-case.toml`` (or ``pareto/``) and,
      with ``plots``, ``plots/``; ``resume=True`` continues a study there;
    - ``threads``: local threads flying a batch's candidates (0: one per core);
      ``scheduler``: ``"local"`` or a Dask address, as :func:`sdps.monte_carlo`.

    Everything is checked before the study starts (:class:`sdps.InputError`):
    the section, every key path, every bound (the case is built there), and the
    quantities (the case as written is flown once).
    """
    from sdps.flight import load_case
    from sdps.geo import PadFrame

    loaded = load_case(case)
    section = read_section(loaded, settings)
    if trials is not None:
        section["trials"] = trials
    if seed is not None:
        section["seed"] = seed
    launch = json.loads(loaded.to_json())["launch"]
    pad = PadFrame(launch["latitude_deg"], launch["longitude_deg"], launch.get("elevation_m") or 0.0)
    study = config.parse(section, pad)
    evaluator = CaseEvaluator(loaded, study, threads=threads, scheduler=scheduler, workers=workers)
    try:
        _check_design_space(evaluator, study)
        baseline = _check_quantities(evaluator, study)
        outdir = Path(output) if output is not None else None
        storage = _prepare_folder(outdir, resume, overwrite)
        try:  # the folder stays locked until its outputs are written
            digest = _digest({"case": evaluator.tree, "base_dir": evaluator.base_dir, **study.settings()})
            s = run_study(study, evaluator, storage, resume, digest=digest, progress=progress)
            history, best, pareto = _summarize(s, study)
            result = OptimizeResult(study, history, best, pareto, outdir)
            if outdir is not None:
                result.files = _write_outputs(result, loaded, case, evaluator, baseline, plots)
        finally:
            _release(outdir)
    finally:
        evaluator.close()
    return result


def _write_outputs(result: OptimizeResult, loaded, case, evaluator: CaseEvaluator, baseline: dict,
                   plots: bool) -> list[Path]:
    from sdps.optimize.outputs import write_case

    outdir = result.output
    files = []
    p = outdir / "history.parquet"
    tmp = outdir / "history.parquet.tmp"
    result.history.to_parquet(tmp, index=False)
    os.replace(tmp, p)
    files.append(p)
    source = Path(case) if isinstance(case, (str, os.PathLike)) else None
    study = result.study
    summary = {"case": loaded.name, "trials": int(len(result.history)), "sampler": study.sampler,
               "seed": study.seed, "batch": study.batch,
               "feasible": int(result.history["feasible"].sum()) if len(result.history) else 0,
               "objectives": [t.label for t in study.objectives],
               "directions": study.directions,
               "baseline": {t.label: baseline["quantities"].get(t.quantity) for t in study.terms if not t.robust},
               "best": result.best}
    head = f"The best design of `sdps optimize` on {loaded.name!r}"
    if result.best is not None:
        text = "\n".join([head, f"(trial {result.best['trial']} of {len(result.history)}):"]
                         + [f"  {k} = {v!r}" for k, v in result.best["params"].items()]
                         + [f"  {k}: {v:.6g}" for k, v in result.best["objectives"].items()]
                         + [f"  {k}: {v:.6g}" for k, v in result.best["constraints"].items()])
        files.append(write_case(outdir / "best-case.toml", source, evaluator.case_tree(result.best["params"]),
                                evaluator.base_dir, result.best["params"], text))
    if result.pareto is not None and len(result.pareto):
        summary["pareto"] = [_row_to_best(r, study) for _, r in result.pareto.iterrows()]
        for entry in summary["pareto"]:
            text = "\n".join([f"A design of the Pareto front of `sdps optimize` on {loaded.name!r} "
                              f"(trial {entry['trial']}):"]
                             + [f"  {k} = {v!r}" for k, v in entry["params"].items()]
                             + [f"  {k}: {v:.6g}" for k, v in entry["objectives"].items()])
            files.append(write_case(outdir / "pareto" / f"trial-{entry['trial']:05d}.toml", source,
                                    evaluator.case_tree(entry["params"]), evaluator.base_dir, entry["params"], text))
    p = outdir / "best.json"
    p.write_text(json.dumps(summary, indent=2, default=_plain) + "\n")
    files.append(p)
    if plots:
        files += result.save_plots(outdir / "plots")
    return files


class _CallableModule(types.ModuleType):
    """``sdps.optimize(...)`` is :func:`optimize`, and ``sdps.optimize`` stays the package of its parts."""

    def __call__(self, *args, **kwargs):
        return optimize(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
