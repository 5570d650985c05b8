"""The optimisation loop: optuna's samplers asked for candidates in batches,
the batch flown together, the results told back; the study kept in an optuna
journal file so that a killed run resumes where it stopped.

Reproducibility: the sampler of trial ``n`` is seeded from (seed, n) alone
(numpy's SeedSequence), and a batch's candidates are all asked before any is
told, so the candidates depend on the seed, the batch size and the results of
the earlier batches, never on the thread count, the backend or where a run was
interrupted. A resumed study first asks the rest of a batch the kill cut short,
then flies again the trials that were asked but not told (flights are
deterministic): its history is the history of an uninterrupted run.
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import pandas as pd

from sdps.errors import InputError
from sdps.optimize.config import Study

__all__ = ["run_study", "history_table", "pareto_mask", "best_row", "STUDY_FILE", "INFEASIBLE"]

STUDY_FILE = "study.journal"
STUDY_NAME = "sdps"
#: The violation recorded for a constraint whose quantity is missing (NaN): infeasible, finite for the samplers.
INFEASIBLE = 1e30
_ATTR = "sdps"


def _optuna():
    try:
        import optuna
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise InputError("sdps optimize needs optuna: pip install 'sdps[optimize]'") from exc
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    return optuna


def _distributions(study: Study) -> dict:
    optuna = _optuna()
    d = optuna.distributions
    out = {}
    for v in study.variables:
        if v.kind == "choice":
            out[v.key] = d.CategoricalDistribution(list(v.choices))
        elif v.kind == "int":
            out[v.key] = d.IntDistribution(int(v.low), int(v.high), log=v.log, step=int(v.step or 1))
        else:
            out[v.key] = d.FloatDistribution(float(v.low), float(v.high), log=v.log,
                                             step=None if v.step is None else float(v.step))
    return out


def _trial_seed(seed: int, number: int) -> int:
    return int(np.random.SeedSequence([int(seed), int(number)]).generate_state(1)[0])


def _sampler(study: Study, number: int):
    """The sampler that asks trial ``number``: seeded from (seed, number)."""
    optuna = _optuna()
    seed = _trial_seed(study.seed, number)
    if study.sampler == "tpe":
        kw = {} if study.startup_trials is None else {"n_startup_trials": study.startup_trials}
        return optuna.samplers.TPESampler(seed=seed, multivariate=True, **kw)
    if study.sampler == "nsga2":
        return optuna.samplers.NSGAIISampler(seed=seed, population_size=max(study.batch, 2))
    if study.sampler == "cmaes":
        kw = {} if study.startup_trials is None else {"n_startup_trials": study.startup_trials}
        return optuna.samplers.CmaEsSampler(seed=seed, **kw)
    return optuna.samplers.RandomSampler(seed=seed)


def _open(study: Study, storage_path: Path | None, resume: bool, digest: str):
    optuna = _optuna()
    if storage_path is None:
        storage = optuna.storages.InMemoryStorage()
    else:
        from optuna.storages.journal import JournalFileBackend

        storage = optuna.storages.JournalStorage(JournalFileBackend(str(storage_path)))
    exists = STUDY_NAME in [s.study_name for s in optuna.get_all_study_summaries(storage)] if storage_path else False
    if exists and not resume:
        raise InputError(f"{storage_path.parent} already holds a study: pass --resume to continue it, or --overwrite "
                         f"to start again", path=str(storage_path))
    s = optuna.create_study(storage=storage, study_name=STUDY_NAME, directions=study.directions,
                            load_if_exists=True, sampler=_sampler(study, 0))
    old = s.user_attrs.get("settings_digest")
    if old is None:
        s.set_user_attr("settings_digest", digest)
        s.set_user_attr("settings", json.loads(json.dumps(study.settings())))
    elif old != digest:
        raise InputError(f"{storage_path} holds a study of another case or other [optimize] settings; use another "
                         f"output folder or --overwrite", path=str(storage_path))
    return s


def _design_key(params) -> str:
    return json.dumps({k: params[k] for k in sorted(params)}, default=str)


def _tell(s, trial, study: Study, result: dict) -> None:
    optuna = _optuna()
    q = result.get("quantities", {})
    values = [q.get(t.quantity if not t.statistic else f"{t.statistic}({t.quantity})", math.nan)
              for t in study.objectives]
    constraint_values = [q.get(t.quantity if not t.statistic else f"{t.statistic}({t.quantity})", math.nan)
                         for t in study.constraints]
    violations = [min(t.violation(v), INFEASIBLE) for t, v in zip(study.constraints, constraint_values)]
    status, reason = result["status"], result.get("reason", "")
    if status == "ok" and not all(math.isfinite(v) for v in values):
        status, reason = "failed", "an objective is missing (NaN) in this flight"
    trial.set_user_attr(_ATTR, {"status": status, "reason": reason, "quantities": q, "objectives": values,
                                "constraints": constraint_values, "violations": violations})
    if status == "ok":
        # optuna's convention: feasible when every constraint value is <= 0 (read by TPE and NSGA-II).
        for i, v in enumerate(violations):
            trial.set_constraint(f"c{i:03d}", v)
        s.tell(trial, [t.score(v) for t, v in zip(study.objectives, values)])
    else:
        s.tell(trial, state=optuna.trial.TrialState.FAIL)


def run_study(study: Study, evaluate: Callable[[Sequence[dict]], list[dict]], storage_path: Path | None = None,
              resume: bool = False, digest: str = "", progress: Any = None):
    """Runs (or resumes) a study to ``study.trials`` trials; the optuna study."""
    optuna = _optuna()
    s = _open(study, storage_path, resume, digest or json.dumps(study.settings(), sort_keys=True))
    dists = _distributions(study)
    total = study.trials
    bar = None
    if progress is True:
        from tqdm import tqdm

        bar = tqdm(total=total, initial=min(len(s.trials), total), unit="trial", dynamic_ncols=True)

    def ask(number: int):
        s.sampler = _sampler(study, number)
        return s.ask(fixed_distributions=dists)

    # Flights are deterministic: a design asked again (NSGA-II's crossover can copy a
    # parent, a step grid repeats points) takes the result of its first evaluation.
    done: dict[str, dict] = {}
    for t in s.get_trials(deepcopy=False):
        a = t.user_attrs.get(_ATTR)
        if a is not None:
            done.setdefault(_design_key(t.params), {"status": a["status"], "reason": a["reason"],
                                                    "quantities": a["quantities"]})

    def fly(trials: list) -> None:
        keys = [_design_key(t.params) for t in trials]
        todo = [i for i, k in enumerate(keys) if k not in done and k not in keys[:i]]
        for i, r in zip(todo, evaluate([dict(trials[i].params) for i in todo]) if todo else []):
            done[keys[i]] = r
        results = [done[k] for k in keys]
        for t, r in zip(trials, results):
            _tell(s, t, study, r)
        if bar is not None:
            bar.update(len(trials))
        elif callable(progress):
            progress(len(s.trials), total)

    try:
        # A run killed inside a batch: ask the rest of that batch, then fly every trial asked but not told.
        n = len(s.trials)
        if n % study.batch and n < total:
            for number in range(n, min(total, n - n % study.batch + study.batch)):
                ask(number)
        stale = [optuna.trial.Trial(s, t._trial_id) for t in s.get_trials(deepcopy=False)
                 if t.state == optuna.trial.TrialState.RUNNING]
        if stale:
            fly(stale)
        while len(s.trials) < total:
            n = len(s.trials)
            fly([ask(number) for number in range(n, min(total, n + study.batch))])
    finally:
        if bar is not None:
            bar.close()
    return s


def history_table(s, study: Study) -> pd.DataFrame:
    """One row per trial: its number and batch, status, the design, the
    objectives and constraints (raw quantities and violations), feasibility and
    every quantity computed for it."""
    rows = []
    for t in s.get_trials(deepcopy=False):
        a = t.user_attrs.get(_ATTR)
        if a is None:
            continue
        row: dict[str, Any] = {"trial": t.number, "batch": t.number // study.batch, "status": a["status"],
                               "reason": a["reason"]}
        row.update({v.key: t.params.get(v.key) for v in study.variables})
        for i, (term, v) in enumerate(zip(study.objectives, a["objectives"])):
            row[f"objective_{i}"] = v
            row[f"score_{i}"] = term.score(v)
        for i, (v, viol) in enumerate(zip(a["constraints"], a["violations"])):
            row[f"constraint_{i}"] = v
            row[f"violation_{i}"] = viol
        row["feasible"] = a["status"] == "ok" and all(x <= 0 for x in a["violations"])
        row.update({k: v for k, v in a["quantities"].items() if k not in row})
        rows.append(row)
    table = pd.DataFrame(rows)
    if len(table):
        table = table.sort_values("trial", ignore_index=True)
    return table


def pareto_mask(scores: np.ndarray, directions: Sequence[str]) -> np.ndarray:
    """Which rows are not dominated (rows: candidates, columns: objectives).
    A row is dominated when another is at least as good in every objective and
    better in one."""
    signs = np.array([-1.0 if d == "maximize" else 1.0 for d in directions])
    x = np.asarray(scores, dtype=float) * signs
    keep = np.ones(len(x), dtype=bool)
    for i in range(len(x)):
        dominated = np.all(x <= x[i], axis=1) & np.any(x < x[i], axis=1)
        keep[i] = not dominated.any()
    return keep


def best_row(history: pd.DataFrame, study: Study) -> pd.Series | None:
    """The best feasible trial of a single-objective study (the first of equals)."""
    if not len(history):
        return None
    ok = history[history["feasible"]]
    if not len(ok):
        return None
    col = ok["score_0"]
    i = col.idxmax() if study.directions[0] == "maximize" else col.idxmin()
    return ok.loc[i]
