"""Figures of a sensitivity study: the tornado of the one-at-a-time screening
and the Sobol first and total order indices with their confidence intervals."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["tornado_figure", "sobol_figure", "save_plots"]


def _subplots(**kw):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt.subplots(**kw)


def tornado_figure(result, outcome: str):
    """Bars from the lowest to the highest outcome (minus the case as written)
    as each input alone spans its 5-95 % range, widest on top."""
    if result.screening is None:
        raise ValueError("the study has no screening (method = \"sobol\")")
    t = result.screening[result.screening["outcome"] == outcome].copy()
    t = t.sort_values("swing", ascending=True)
    fig, ax = _subplots(figsize=(7.5, 0.5 * len(t) + 1.6))
    y = np.arange(len(t))
    ax.barh(y, t["high_delta"].clip(lower=0), left=0, color="C0", label="above the case as written")
    ax.barh(y, t["low_delta"].clip(upper=0), left=0, color="C3", label="below")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(y)
    ax.set_yticklabels(t["input"], fontsize=8)
    ax.set_xlabel(f"{outcome} minus {result.baseline.get(outcome, float('nan')):,.6g}")
    ax.set_title(f"One-at-a-time screening: {outcome}")
    ax.grid(axis="x", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    return fig


def sobol_figure(result, outcome: str):
    """First and total order indices per input, with the half-widths of their intervals."""
    if result.sobol is None:
        raise ValueError("the study has no Sobol indices (method = \"screening\")")
    t = result.sobol[result.sobol["outcome"] == outcome].sort_values("ST", ascending=True)
    fig, ax = _subplots(figsize=(7.5, 0.55 * len(t) + 1.6))
    y = np.arange(len(t))
    ax.barh(y - 0.18, t["S1"], height=0.35, xerr=t["S1_conf"], color="C0", label="first order S1", capsize=2)
    ax.barh(y + 0.18, t["ST"], height=0.35, xerr=t["ST_conf"], color="C1", label="total order ST", capsize=2)
    ax.set_yticks(y)
    ax.set_yticklabels(t["input"], fontsize=8)
    ax.set_xlabel(f"Sobol index ({int(round(100 * result.settings.get('confidence', 0.95)))} % intervals)")
    ax.set_title(f"Sobol indices: {outcome}")
    ax.grid(axis="x", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    return fig


def save_plots(result, outdir, formats=("png",), dpi: int = 100) -> list[Path]:
    import matplotlib.pyplot as plt

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = []
    for o in result.outcomes:
        figures = []
        if result.screening is not None:
            figures.append((f"tornado-{o}", tornado_figure(result, o)))
        if result.sobol is not None:
            figures.append((f"sobol-{o}", sobol_figure(result, o)))
        for name, fig in figures:
            for fmt in formats:
                p = outdir / f"{name}.{fmt}"
                fig.savefig(p, dpi=dpi)
                paths.append(p)
            plt.close(fig)
    return paths
