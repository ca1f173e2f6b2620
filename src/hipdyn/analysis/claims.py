"""The article's claims, one by one, with the numbers that test them and their verdicts.

Section 5 of the article makes twelve qualitative claims (C1-C12, :data:`STATEMENTS`); each has
a function :func:`claim_c1` ... :func:`claim_c12` that takes the case datasets it needs by
their role in the article (the Fig. 8 cases a-d, the Fig. 10 and Fig. 11 cases, the two
friction levels of Fig. 12) and returns a :class:`ClaimResult`: the main number, the numbers
behind it, the criterion and the verdict (:data:`SUPPORTED`, :data:`PARTLY`,
:data:`CONTRADICTED`, or :data:`NOT_EVALUATED` with the reason when the datasets cannot test
the claim).  :func:`evaluate_claims` runs all twelve; :func:`claims_from_figures` picks the
roles from a configuration's ``figures`` map.  ``docs/claims.md`` states every claim, its
number, its thresholds and why.

This module holds the roles of the datasets (:func:`fig8_roles`, :func:`claim_datasets`) and
:func:`evaluate_claims`, and names the claims' public names (``__all__``) from the modules
that define them:

* :mod:`hipdyn.analysis.metrics`: the measurements on one or two datasets (seat time,
  contacts, rebounds, oscillation, impact summaries, alpha arcs, ...), none of which judges;
* :mod:`hipdyn.analysis.claims_rules`: the verdicts, the thresholds, :data:`STATEMENTS`,
  :data:`CRITERIA`, :class:`ClaimResult` and the rules that combine a claim's parts;
* :mod:`hipdyn.analysis.claims_start`: C1-C6;
* :mod:`hipdyn.analysis.claims_motion`: C7-C12.
"""

from __future__ import annotations

import xarray as xr

from ..config import case_from_dataset
from .claims_motion import claim_c7, claim_c8, claim_c9, claim_c10, claim_c11, claim_c12, friction_scaling
from .claims_rules import (C1_PARTLY_SPREAD, C1_SUPPORTED_SPREAD, C2_MIN_REBOUNDS, C4_PARTLY_REL, C4_SUPPORTED_REL,
                           C5_GROWTH_RATIO, C5_PARTLY_REL, C5_SUPPORTED_REL, C6_PARTLY_SHARE, C7_PARTLY_RATIO,
                           C7_SUPPORTED_RATIO, C8_ARC_RATIO, C8_SIDE_DEG, C8_TRANSIENT_S, C9_PARTLY_RATIO,
                           C9_SUPPORTED_RATIO, C10_SHARE_FACTOR, C10_SHARE_PCT, C11_MAX_P_CHANGE, C11_MIN_CORRELATION,
                           C11_SCALE_FACTOR, CONTRADICTED, CRITERIA, FAILED, HELD, NOT_EVALUABLE, NOT_EVALUATED,
                           PARTLY, SCORE, SHARP_RISE_S, STATEMENTS, SUPPORTED, SWING_START_S, ClaimResult,
                           _not_evaluated, across_cases, combine, graded, part, score, verdict, with_principal)
from .claims_start import (claim_c1, claim_c2, claim_c3, claim_c4, claim_c5, claim_c6, impact_comparison,
                           initial_condition_table)
from .metrics import OSC_WINDOW_S, SEAT_HOLD_S, impact_summary, oscillation, oscillation_after_seat, settle_time

__all__ = [
    # the claims and their tables
    "claim_c1", "claim_c2", "claim_c3", "claim_c4", "claim_c5", "claim_c6", "claim_c7", "claim_c8", "claim_c9",
    "claim_c10", "claim_c11", "claim_c12", "evaluate_claims", "claims_from_figures", "claim_datasets", "fig8_roles",
    "ARTICLE_FIG8_INITIAL_MM", "initial_condition_table", "impact_comparison", "friction_scaling",
    # verdicts, parts and their rules
    "SUPPORTED", "PARTLY", "CONTRADICTED", "NOT_EVALUATED", "HELD", "FAILED", "NOT_EVALUABLE", "SCORE", "score",
    "verdict", "graded", "part", "across_cases", "combine", "with_principal", "ClaimResult", "STATEMENTS",
    "CRITERIA",
    # thresholds
    "C1_SUPPORTED_SPREAD", "C1_PARTLY_SPREAD", "SEAT_HOLD_S", "C2_MIN_REBOUNDS", "SHARP_RISE_S", "OSC_WINDOW_S",
    "C4_SUPPORTED_REL", "C4_PARTLY_REL", "C5_SUPPORTED_REL", "C5_PARTLY_REL", "C5_GROWTH_RATIO", "SWING_START_S",
    "C6_PARTLY_SHARE", "C7_SUPPORTED_RATIO", "C7_PARTLY_RATIO", "C8_ARC_RATIO", "C8_TRANSIENT_S", "C8_SIDE_DEG",
    "C9_SUPPORTED_RATIO", "C9_PARTLY_RATIO", "C10_SHARE_PCT", "C10_SHARE_FACTOR", "C11_SCALE_FACTOR",
    "C11_MIN_CORRELATION", "C11_MAX_P_CHANGE",
    # measurements (hipdyn.analysis.metrics) the claims' users read
    "impact_summary", "oscillation", "oscillation_after_seat", "settle_time",
]

#: the initial (x, y) [mm] of the article's Fig. 8 cases a-d (Section 5.1)
ARTICLE_FIG8_INITIAL_MM = {"a": (0.0, 0.0499), "b": (0.01, 0.0489), "c": (0.0, 0.02), "d": (0.0489, 0.01)}


# ---- all twelve -------------------------------------------------------------------------
def fig8_roles(fig8: dict) -> dict:
    """The article's labels a-d of the Fig. 8 datasets (name -> dataset, in order): by
    position when there are four, else by matching the initial position of each case with
    :data:`ARTICLE_FIG8_INITIAL_MM` (within 0.1 um).  Missing labels map to None."""
    roles = dict.fromkeys("abcd")
    items = list(fig8.values())
    if len(items) == 4:
        return dict(zip("abcd", items))
    for ds in items:
        x0, y0 = case_from_dataset(ds).initial_state[:2]
        for label, (x, y) in ARTICLE_FIG8_INITIAL_MM.items():
            if abs(x0 * 1e3 - x) < 1e-4 and abs(y0 * 1e3 - y) < 1e-4 and roles[label] is None:
                roles[label] = ds
    return roles


def evaluate_claims(fig8: dict, fig10: xr.Dataset | None = None, fig11: xr.Dataset | None = None,
                    fig12_high: xr.Dataset | None = None, fig12_low: xr.Dataset | None = None) -> list[ClaimResult]:
    """All twelve claims, C1-C12, from the datasets of their figures.

    Parameters
    ----------
    fig8 : dict
        Name -> dataset of the Fig. 8 cases, in the article's order a, b, c, d
        (:func:`fig8_roles` labels them).
    fig10, fig11 : Dataset or None
        The case of Fig. 10 (case d, R_b 20 mm) and of Fig. 11 (R_b 14 mm).
    fig12_high, fig12_low : Dataset or None
        The two friction levels of Fig. 12.

    A claim the datasets cannot test gets :data:`NOT_EVALUATED` and the reason; an error
    inside one claim's computation gives the same, with the error in the reason, so that one
    claim never stops the others.
    """
    fig8 = dict(fig8 or {})
    r8 = fig8_roles(fig8)
    d = fig10 if fig10 is not None else r8["d"]
    calls = [
        ("C1", lambda: claim_c1(fig8)),
        ("C2", lambda: claim_c2(fig8)),
        ("C3", lambda: claim_c3(r8["a"], r8["c"])),
        ("C4", lambda: claim_c4(fig8)),
        ("C5", lambda: claim_c5(r8["d"])),
        ("C6", lambda: claim_c6(fig8)),
        ("C7", lambda: claim_c7(d)),
        ("C8", lambda: claim_c8(d, fig11)),
        ("C9", lambda: claim_c9(d, r8["a"], fig11)),
        ("C10", lambda: claim_c10(fig11)),
        ("C11", lambda: claim_c11(fig12_high, fig12_low)),
        ("C12", lambda: claim_c12(fig12_high, fig12_low)),
    ]
    out = []
    for cid, call in calls:
        try:
            out.append(call())
        except Exception as exc:  # one claim must not stop the report: the error is its reason
            out.append(_not_evaluated(cid, f"error: {type(exc).__name__}: {exc}"))
    return out


def claim_datasets(figures, datasets: dict) -> dict:
    """The keyword arguments of :func:`evaluate_claims` from a configuration's ``figures``
    map (``fig08`` = [a, b, c, d], ``fig10`` = [d], ``fig11`` = [the R_b 14 mm case],
    ``fig12`` = [high, low]; a :class:`hipdyn.config.Config` or its ``figures`` dict) and the
    case datasets (name -> dataset).  Cases absent from ``datasets`` are left out (None)."""
    figures = getattr(figures, "figures", figures) or {}

    def one(fig, i):
        names = figures.get(fig) or []
        return datasets.get(names[i]) if len(names) > i else None

    return {
        "fig8": {n: datasets[n] for n in figures.get("fig08") or [] if n in datasets},
        "fig10": one("fig10", 0),
        "fig11": one("fig11", 0),
        "fig12_high": one("fig12", 0),
        "fig12_low": one("fig12", 1),
    }


def claims_from_figures(figures, datasets: dict) -> list[ClaimResult]:
    """:func:`evaluate_claims` on the roles :func:`claim_datasets` picks."""
    return evaluate_claims(**claim_datasets(figures, datasets))
