"""Are the claim numbers converged under a reading?  The twelve claims of the article on the
cases of Figs. 8-12, at the configured solver settings and with rtol and the contact max step
both tightened tenfold; prints each claim number at both settings, its change and its
distance to the nearest threshold of its verdict.

    python benchmarks/convergence_readings.py                        # corrected and printed Eq. 13
    python benchmarks/convergence_readings.py --reading printed      # one reading

A number is converged for its verdict when its change is below the distance to its nearest
threshold.  Results: benchmarks/RESULTS.md ("Convergence of the claim numbers per reading").
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import yaml

from hipdyn.analysis import claims
from hipdyn.claims_at_fit import evaluate_point
from hipdyn.config.schema import deep_merge

ROOT = Path(__file__).resolve().parents[1]
READINGS = {"corrected": {}, "printed": {"kinematics": {"alpha_dot": "printed"}}}

#: the thresholds of each claim's main number (claims.py's constants), for the distance
THRESHOLDS = {
    "C1": (claims.C1_SUPPORTED_SPREAD, claims.C1_PARTLY_SPREAD),
    "C4": (claims.C4_PARTLY_REL, claims.C4_SUPPORTED_REL),
    "C5": (claims.C5_PARTLY_REL, claims.C5_SUPPORTED_REL),
    "C8": (claims.C8_ARC_RATIO,),
    "C9": (claims.C9_PARTLY_RATIO, claims.C9_SUPPORTED_RATIO),
    "C10": (claims.C10_SHARE_PCT / claims.C10_SHARE_FACTOR, claims.C10_SHARE_PCT * claims.C10_SHARE_FACTOR),
}


def _tightened(cfg_data: dict) -> dict:
    """The solver override that tightens rtol (free and contact) and the contact max step of
    ``cfg_data``'s defaults tenfold."""
    s = cfg_data["defaults"]["solver"]
    return {"solver": {"free": {"rtol": s["free"]["rtol"] / 10},
                       "contact": {"rtol": s["contact"]["rtol"] / 10, "max_step_s": s["contact"]["max_step_s"] / 10}}}


def claim_numbers(reading: dict, tight: bool) -> tuple[dict, dict, float]:
    """The claims on the cases of Figs. 8-12 under ``reading`` at the configured v0 and xi
    (:func:`hipdyn.claims_at_fit.evaluate_point`), tightened tenfold with ``tight``."""
    cfg_data = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    override = deep_merge(reading, _tightened(cfg_data)) if tight else reading
    f = cfg_data["defaults"]["friction"]
    r = evaluate_point(cfg_data, override, f["stribeck_velocity_m_per_s"], f["decay_s_per_m"])
    if r["failures"]:
        print(f"  {r['failures']}")
    return {c: v for c, (v, _) in r["claims"].items()}, {c: vd for c, (_, vd) in r["claims"].items()}, r["wall_s"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reading", choices=sorted(READINGS), action="append")
    args = ap.parse_args(argv)
    for name in args.reading or list(READINGS):
        base, verdicts, w0 = claim_numbers(READINGS[name], False)
        tight, verdicts_t, w1 = claim_numbers(READINGS[name], True)
        print(f"\nreading {name}: configured settings {w0:.1f} s, tightened tenfold {w1:.1f} s")
        print(f"{'claim':6} {'number':>12} {'tightened':>12} {'change':>10} {'to threshold':>13}  verdict (tightened)")
        for cid in base:
            a, b = base[cid], tight[cid]
            change = abs(b - a) if math.isfinite(a) and math.isfinite(b) else math.nan
            dist = min((abs(a - th) for th in THRESHOLDS.get(cid, ())), default=math.nan)
            print(f"{cid:6} {a:12.5g} {b:12.5g} {change:10.3g} {dist:13.3g}  {verdicts[cid]} ({verdicts_t[cid]})")


if __name__ == "__main__":
    main()
