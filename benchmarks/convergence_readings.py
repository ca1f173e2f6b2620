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
import copy
import math
import time
from pathlib import Path

import yaml

from hipdyn.analysis import claims
from hipdyn.config import Config
from hipdyn.engines.driver import simulate
from hipdyn.io.case_dataset import to_dataset

ROOT = Path(__file__).resolve().parents[1]
READINGS = {"corrected": {}, "printed": {"kinematics": {"alpha_dot": "printed"}}}
CASES = ["fig08a", "fig08b", "fig08c", "fig08d", "fig11", "fig12_low_friction"]

#: the thresholds of each claim's main number (claims.py's constants), for the distance
THRESHOLDS = {
    "C1": (claims.C1_SUPPORTED_SPREAD, claims.C1_PARTLY_SPREAD),
    "C4": (claims.C4_PARTLY_REL, claims.C4_SUPPORTED_REL),
    "C5": (claims.C5_PARTLY_REL, claims.C5_SUPPORTED_REL),
    "C8": (claims.C8_ARC_RATIO,),
    "C9": (claims.C9_PARTLY_RATIO, claims.C9_SUPPORTED_RATIO),
    "C10": (claims.C10_SHARE_PCT / claims.C10_SHARE_FACTOR, claims.C10_SHARE_PCT * claims.C10_SHARE_FACTOR),
}


def _data(reading: dict, tight: bool) -> dict:
    data = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for section in ("studies", "wear", "wear_study", "table2"):
        data.pop(section, None)
    data["cases"] = {n: data["cases"][n] for n in CASES}
    d = data["defaults"]
    for key, sub in reading.items():
        d[key].update(sub)
    d["solver"]["engine"] = "compiled"
    if tight:
        for mode in ("free", "contact"):
            d["solver"][mode]["rtol"] = d["solver"][mode]["rtol"] / 10
        d["solver"]["contact"]["max_step_s"] = d["solver"]["contact"]["max_step_s"] / 10
    return data


def claim_numbers(reading: dict, tight: bool) -> tuple[dict, dict, float]:
    cfg = Config(copy.deepcopy(_data(reading, tight)), root=ROOT / "config")
    t0 = time.perf_counter()
    ds = {}
    for name in CASES:
        try:
            ds[name] = to_dataset(simulate(cfg.case(name)), cfg.analysis, spectra=False, rev="bench")
        except Exception as exc:  # a failed case is reported, its claims are not evaluated
            print(f"  {name}: {exc}")
    wall = time.perf_counter() - t0
    fig8 = {k: ds.get(k) for k in CASES[:4]}
    results = claims.evaluate_claims(fig8, ds.get("fig08d"), ds.get("fig11"), ds.get("fig08a"),
                                     ds.get("fig12_low_friction"))
    return {r.id: r.value for r in results}, {r.id: r.verdict for r in results}, wall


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
