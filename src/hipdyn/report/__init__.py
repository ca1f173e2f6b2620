"""Pieces of the reproduction report (``notebooks/report.ipynb``): HTML tables of
Tables 1 and 2, the claims table (C1-C12, :mod:`hipdyn.analysis.claims`) with its supporting
per-case tables, and the list of assumptions, all built from the
configuration, the table CSV files and the case datasets.

The functions return HTML strings; the notebook displays them with
``IPython.display.HTML`` so that ``hipdyn html`` (the report's page, code cells hidden)
keeps them as they are.

* :mod:`.html` -- the HTML primitives (escaping, tables, inlined figures, the page);
* :mod:`.sections` -- the report's sections, each from the configuration, a CSV file or a dataset.

Every name of both is one of this package (``from hipdyn import report; report.table2_html(...)``).
"""

from __future__ import annotations

from .html import (display_width, esc, figure_html, fmt, html_table, matplotlib_html, notebook_html,
                   OFFLINE_TEMPLATE, read_csv, STYLE)
from .sections import (assumptions_html, claims_at_fit_html, claims_table_html, fig8_cases_html,
                       frequencies_html, friction_cases_html, head_size_html, rebuild_html,
                       spatial_planar_html, SQUEAK_HZ, table1_html, TABLE2_COLUMNS, table2_html,
                       table2_rows_from_csv, variants_html, VIBRATION_CLAIMS, wear_compare_html,
                       wear_saikko_html, wear_study_html, worn_cup_html)

__all__ = [
    "esc",
    "fmt",
    "html_table",
    "STYLE",
    "read_csv",
    "display_width",
    "figure_html",
    "matplotlib_html",
    "OFFLINE_TEMPLATE",
    "notebook_html",
    "TABLE2_COLUMNS",
    "table1_html",
    "table2_rows_from_csv",
    "table2_html",
    "claims_table_html",
    "fig8_cases_html",
    "friction_cases_html",
    "assumptions_html",
    "rebuild_html",
    "SQUEAK_HZ",
    "frequencies_html",
    "VIBRATION_CLAIMS",
    "variants_html",
    "claims_at_fit_html",
    "spatial_planar_html",
    "wear_saikko_html",
    "wear_study_html",
    "head_size_html",
    "wear_compare_html",
    "worn_cup_html",
]
