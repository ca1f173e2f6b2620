"""The article's vibration figures under two readings of its printed Eq. 13.

The configuration holds, beside the cases of Figs. 10 and 11 (corrected equations), the same
cases with ``kinematics.alpha_dot: printed`` (friction sees the spin R_j omega alone).
:func:`reading_pairs` finds them by their configuration, and :func:`reading_numbers` gives the
numbers of the vibration claims C5, C8 and C10 for each reading.
"""

from __future__ import annotations

import copy

import xarray as xr

from . import claims

#: the reading key and the value of the printed Eq. 13
PRINTED = ("kinematics", "alpha_dot", "printed")


def _physics(parameters: dict) -> dict:
    """The merged parameters of a case without what does not change its physics (the
    engine and the arithmetic of the solver) and without the Eq. 13 reading."""
    p = copy.deepcopy(parameters)
    p.get("solver", {}).pop("engine", None)
    p.get("solver", {}).pop("arithmetic", None)
    p.get("kinematics", {}).pop("alpha_dot", None)
    return p


def printed_twin(cfg, name: str) -> str | None:
    """The case of ``cfg`` that is case ``name`` under the printed Eq. 13 (same physics
    otherwise), or None."""
    own = cfg.case_config(name)["parameters"]
    if own.get("kinematics", {}).get("alpha_dot") == PRINTED[2]:
        return None
    target = _physics(own)
    for other in cfg.case_names:
        par = cfg.case_config(other)["parameters"]
        if other != name and par.get("kinematics", {}).get("alpha_dot") == PRINTED[2] and _physics(par) == target:
            return other
    return None


def reading_pairs(cfg, datasets: dict) -> dict:
    """{reading: (case d dataset, Fig. 11 case dataset)} for the corrected equations and the
    printed Eq. 13, from the configuration's ``figures`` map (``fig10``, ``fig11``) and the
    cases under the printed Eq. 13 that match them; {} when a case or a dataset is missing."""
    try:
        d, f11 = cfg.figures["fig10"][0], cfg.figures["fig11"][0]
    except (KeyError, IndexError):
        return {}
    d_p, f11_p = printed_twin(cfg, d), printed_twin(cfg, f11)
    names = (d, f11, d_p, f11_p)
    if None in names or any(n not in datasets for n in names):
        return {}
    return {"corrected Eq. 13": (datasets[d], datasets[f11]), "printed Eq. 13": (datasets[d_p], datasets[f11_p])}


def reading_numbers(case_d: xr.Dataset, case_11: xr.Dataset) -> dict:
    """The numbers of C5, C8 and C10 of one reading, with their verdicts: C5 the relative
    P_max oscillation of case d, C8 the arc ratio Fig. 10 / Fig. 11 after the start transient,
    with both arcs [deg], C10 the share of the cycle [%] in the sub-interval containing 90 deg."""
    c5, c8, c10 = claims.claim_c5(case_d), claims.claim_c8(case_d, case_11), claims.claim_c10(case_11)
    return {
        "C5": c5.value, "C5 verdict": c5.verdict,
        "C8": c8.value, "C8 verdict": c8.verdict,
        "arc Fig. 10 [deg]": c8.details.get("range_fig10_deg", float("nan")),
        "arc Fig. 11 [deg]": c8.details.get("range_fig11_deg", float("nan")),
        "C10": c10.value, "C10 verdict": c10.verdict,
    }
