"""Reports of a run: the text summary (:mod:`sdps.report.text`) and the interactive
HTML page of a flight, a Monte Carlo or a sweep folder (:mod:`sdps.report.html`).

``sdps.report.summary_table`` and the other text helpers keep their former home
(``sdps.report`` was the text module before the HTML report joined it).
"""

from sdps.report.text import _fmt, aerodynamics_text, stability_text, summary_table  # noqa: F401

__all__ = ["summary_table", "aerodynamics_text", "stability_text", "write_report", "flight_report",
           "monte_carlo_report", "sweep_report", "compare", "flight_html_summary", "monte_carlo_html_summary"]


def __getattr__(name):
    # The HTML side imports plotly: only when it is asked for, so `sdps run` stays quick to start.
    if name in ("write_report", "flight_report", "monte_carlo_report", "sweep_report"):
        from sdps.report import html

        return getattr(html, name)
    if name in ("flight_html_summary", "monte_carlo_html_summary"):
        from sdps.report import notebook

        return getattr(notebook, name)
    if name == "compare":
        from sdps.report.compare import compare

        return compare
    raise AttributeError(f"module 'sdps.report' has no attribute {name!r}")
