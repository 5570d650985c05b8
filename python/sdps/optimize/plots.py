"""Figures of a study: convergence (each trial and the best feasible so far)
and the Pareto front of two objectives (pairs of objectives with more)."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

__all__ = ["convergence_figure", "pareto_figure", "save_plots"]


def _figure(**kw):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt.subplots(**kw)


def convergence_figure(history: pd.DataFrame, labels: Sequence[str], directions: Sequence[str]):
    """One panel per objective: the objective of each trial (feasible filled,
    infeasible hollow) and the best feasible value after each trial."""
    n = len(labels)
    fig, axes = _figure(nrows=n, ncols=1, figsize=(7.5, 3.2 * n), squeeze=False)
    for i, (ax, label, direction) in enumerate(zip(axes[:, 0], labels, directions)):
        col = f"objective_{i}"
        score = f"score_{i}"
        ok = history["status"] == "ok"
        feas = history["feasible"].astype(bool)
        ax.plot(history.loc[ok & feas, "trial"], history.loc[ok & feas, col], "o", ms=3.5, color="C0",
                label="feasible trial")
        ax.plot(history.loc[ok & ~feas, "trial"], history.loc[ok & ~feas, col], "o", ms=3.5, mfc="none",
                color="C3", label="infeasible trial")
        # The raw quantity of the best feasible trial so far (a target's score is |q - T|, not q).
        best_raw, current = [], None
        for j in history.index:
            v = history.loc[j, score]
            if bool(ok[j] and feas[j]) and np.isfinite(v) and (
                    current is None or (v > history.loc[current, score] if direction == "maximize"
                                        else v < history.loc[current, score])):
                current = j
            best_raw.append(np.nan if current is None else history.loc[current, col])
        ax.step(history["trial"], best_raw, where="post", color="k", lw=1.5, label="best feasible so far")
        # Frame the bulk of the trials: a few wild designs (an unstable vehicle) would flatten the rest.
        values = history.loc[ok, col].to_numpy(dtype=float)
        values = values[np.isfinite(values)]
        if values.size >= 10:
            lo, hi = np.percentile(values, [3, 100])
            pad = 0.05 * (hi - lo or abs(hi) or 1.0)
            ax.set_ylim(lo - pad, hi + pad)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if i == 0:
            ax.legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("trial")
    fig.suptitle("Optimisation history")
    fig.tight_layout()
    return fig


def pareto_figure(history: pd.DataFrame, labels: Sequence[str], front: pd.DataFrame):
    """The trials in the plane of two objectives (a grid of pairs for more), the
    Pareto front of the feasible ones joined."""
    n = len(labels)
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    fig, axes = _figure(nrows=len(pairs), ncols=1, figsize=(6.5, 5.0 * len(pairs)), squeeze=False)
    ok = history["status"] == "ok"
    feas = history["feasible"].astype(bool)
    for ax, (i, j) in zip(axes[:, 0], pairs):
        xi, yj = f"objective_{i}", f"objective_{j}"
        ax.plot(history.loc[ok & ~feas, xi], history.loc[ok & ~feas, yj], "o", ms=3.5, mfc="none", color="C3",
                label="infeasible")
        ax.plot(history.loc[ok & feas, xi], history.loc[ok & feas, yj], "o", ms=3.5, color="C0", alpha=0.6,
                label="feasible")
        f = front.sort_values(xi)
        ax.plot(f[xi], f[yj], "-o", ms=5, color="k", label="Pareto front")
        ax.set_xlabel(labels[i])
        ax.set_ylabel(labels[j])
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return fig


def save_plots(result, outdir, formats=("png",), dpi: int = 100) -> list[Path]:
    import matplotlib.pyplot as plt

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    labels = [t.axis_label for t in result.study.objectives]
    figures = [("convergence", convergence_figure(result.history, labels, result.study.directions))]
    if len(labels) > 1 and result.pareto is not None and len(result.pareto):
        figures.append(("pareto", pareto_figure(result.history, labels, result.pareto)))
    paths = []
    for name, fig in figures:
        for fmt in formats:
            p = outdir / f"{name}.{fmt}"
            fig.savefig(p, dpi=dpi)
            paths.append(p)
        plt.close(fig)
    return paths
