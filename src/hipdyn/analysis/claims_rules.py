"""What the article's claims share: verdicts, thresholds, statements, criteria, the result of
a claim and the rules that combine its parts.

A claim's verdict is :data:`SUPPORTED`, :data:`PARTLY`, :data:`CONTRADICTED`, or
:data:`NOT_EVALUATED` with the reason when the datasets cannot test it (e.g. spans shorter
than the cycle); :func:`score` counts verdicts.  The thresholds are module constants read
from the article's words (what "several", "about 1 %", "about constant" mean), each with a
comment; docs/claims.md says which of them were set with our results in view.
:data:`STATEMENTS` holds each claim in our words, :data:`CRITERIA` its thresholds in words.

A claim with several parts judges each part as :data:`HELD`, :data:`FAILED` or
:data:`NOT_EVALUABLE` (:func:`part`), a part about every case of a figure over all its cases
(:func:`across_cases`), and combines them with :func:`combine` or, when one part is the
claim's substance, :func:`with_principal`; a part that is not evaluable never counts as held.
:func:`graded` grades one number against two thresholds.

The claims are in :mod:`hipdyn.analysis.claims_start` (C1-C6) and
:mod:`hipdyn.analysis.claims_motion` (C7-C12); :mod:`hipdyn.analysis.claims` runs them all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .metrics import OSC_WINDOW_S, SEAT_HOLD_S, case_name, cycle_period_s, span_s

SUPPORTED, PARTLY, CONTRADICTED = "supported", "partly supported", "contradicted"
#: the verdict of a claim the given datasets cannot test (the reason is in the result)
NOT_EVALUATED = "not evaluated"


#: what a verdict counts in a claims score (supported 1, partly 0.5, anything else 0)
SCORE = {SUPPORTED: 1.0, PARTLY: 0.5}


def score(verdicts) -> float:
    """The claims score of a set of verdicts: :data:`SCORE` summed."""
    return float(sum(SCORE.get(str(v), 0.0) for v in verdicts))


def verdict(ok: bool | None) -> str:
    """:data:`SUPPORTED` when ``ok``, :data:`CONTRADICTED` when not, :data:`PARTLY` for None."""
    if ok is None:
        return PARTLY
    return SUPPORTED if ok else CONTRADICTED


# ---- thresholds: read from the article's words (docs/claims.md), never fitted to a result
#: C1 "does not change": a cycle mean that moves by less than 2 % is not told apart on the
#: article's Figs. 8-9 (a 2 % shift of a ~30 MPa mean is about a line width on their axes)
C1_SUPPORTED_SPREAD = 0.02
#: C1: a spread up to 5 % still reads as "about the same" (partly); beyond it the mean changes
C1_PARTLY_SPREAD = 0.05
#: C2 "bounces several times": at least two rebounds (contacts that end in a separation)
#: before the ball sits; one rebound alone is "bounces once"
C2_MIN_REBOUNDS = 2
#: C2 "rises suddenly and sharply at each impact": from 0 to its first maximum within 1 ms,
#: 1/1000 of the article's 1 s time axis, i.e. a vertical step on Figs. 8-9
SHARP_RISE_S = 1.0e-3
#: C4 "oscillates around its average": an amplitude of at least 1 % of the mean (visible on
#: Fig. 8); 0.1-1 % is a ripple (partly); below 0.1 % the curve is smooth
C4_SUPPORTED_REL = 0.01
C4_PARTLY_REL = 0.001
#: C5 "an amplitude comparable with the maximum contact pressure itself": at least half the
#: mean; 0.1-0.5 is a large vibration but not comparable (partly); < 0.1 is a ripple
C5_SUPPORTED_REL = 0.5
C5_PARTLY_REL = 0.1
#: C5 "makes its vibration grow": the relative amplitude of the last third of the stance
#: phase exceeds that of the first third after the ball sits (ratio > 1)
C5_GROWTH_RATIO = 1.0
#: start of the swing phase [s into the cycle]: the ISO 14242-1 load is at its 0.3 kN floor
#: from 0.62 s to the end of the cycle (the control points of docs/model.md, section 6)
SWING_START_S = 0.62
#: C6 partly: in contact for at least 99 % of the span after sitting and of the swing phase
#: (supported asks for no separation at all: "stay in contact for the rest of the cycle")
C6_PARTLY_SHARE = 0.99
#: C7 "considerable differences in the stance phase, about constant in the swing phase": the
#: standard deviation of dif in stance at least 5 times that in swing; 2-5 times is partly
C7_SUPPORTED_RATIO = 5.0
C7_PARTLY_RATIO = 2.0
#: C8 "a wide arc" against "a narrower arc": the arc of Fig. 10 at least twice that of Fig. 11
C8_ARC_RATIO = 2.0
#: C8 is about the motion through the cycle, not the landing: both arcs are measured from
#: 10 ms on (1 % of the cycle, as :data:`SEAT_HOLD_S`; the fall and the bounces of C2 take a
#: few ms), and the first 10 ms are reported beside them
C8_TRANSIENT_S = 0.01
#: C8 "on both sides of 90 deg": at least 2 deg on each side (1.7 um of arc on the 50 um
#: clearance circle, a visible excursion on Fig. 11a)
C8_SIDE_DEG = 2.0
#: C9 "oscillates more": a relative P_max oscillation amplitude at least 1.5 times that of
#: the other case; 1.1-1.5 is partly; below 1.1 the two are alike
C9_SUPPORTED_RATIO = 1.5
C9_PARTLY_RATIO = 1.1
#: C10 "only about 1 % of walking cycle": "about" read as within a factor of 2 of the
#: article's 1 %, i.e. a share of the cycle in contact in the sub-interval of 90 deg from
#: 0.5 % to 2 % (a number stated as "about 1 %" would be stated as "about 2 %" or "half a
#: per cent" beyond that band)
C10_SHARE_PCT = 1.0
C10_SHARE_FACTOR = 2.0
#: C11 "1000x less friction gives about 1000x less moment": the ratio of the cycle-mean |M|
#: within a factor 1.5 of the friction ratio (|log(ratio_M / ratio_mu)| <= log 1.5)
C11_SCALE_FACTOR = 1.5
#: C11 "the moment follows the trend of the external force": correlation of the 5 ms moving
#: average of |M| with f_y over the contact after sitting of at least 0.9
C11_MIN_CORRELATION = 0.9
#: C11 "the contact pressure is not notably affected": cycle-mean P_max changes by < 1 %
C11_MAX_P_CHANGE = 0.01

#: id -> (section and figure of the article, the claim in our words)
STATEMENTS = {
    "C1": ("5.1, Figs 8-9", "The initial condition does not change the cycle-average contact pressure, nor the "
                            "cycle-average moment."),
    "C2": ("5.1", "The ball starts in free flight and bounces several times off the cup before it sits on the cup; "
                  "in free flight the contact stress is zero and it rises suddenly and sharply at each impact."),
    "C3": ("5.1, Fig 8c", "A larger initial impact velocity (case c, (0, 0.02) mm, against case a, (0, 0.0499) mm) "
                          "gives a faster force rise, shorter contacts, and a later settling onto the cup."),
    "C4": ("5.1, Fig 8", "The contact pressure oscillates around its average."),
    "C5": ("5.1, Fig 8d", "With the initial condition (0.0489, 0.01) mm the ball slides along the circumference of the "
                          "cup and friction makes its vibration grow: the maximum contact pressure oscillates with an "
                          "amplitude comparable with the maximum contact pressure itself."),
    "C6": ("5.1, Fig 9", "Once the ball has entered contact, head and cup stay in contact for the rest of the cycle, "
                         "even in the swing phase where the load is low."),
    "C7": ("5.1, Fig 10b", "dif shows considerable differences in the stance phase and is about constant in the swing "
                           "phase."),
    "C8": ("5.1, Figs 10-11", "The trajectory of case (0.0489, 0.01) mm (Fig 10a, R_b 20 mm) sweeps a wide arc of the "
                              "clearance circle; case (0, 0.0499) mm with R_b = 14 mm (Fig 11a) stays within a narrower "
                              "arc around the top, on both sides of 90 deg."),
    "C9": ("5.1, Figs 10-11", "Case (0.0489, 0.01) mm oscillates more than case (0, 0.0499) mm, because its initial "
                              "tangential impact velocity is larger."),
    "C10": ("5.1, Fig 11", "The head spends only about 1 % of the walking cycle in the alpha sub-interval that "
                           "contains 90 deg, and the maximum contact pressures for alpha > 90 deg are greater than those for "
                           "alpha <= 90 deg."),
    "C11": ("5.2, Fig 12", "The moment is linear in the friction coefficient: 1000x less friction gives about 1000x "
                           "less moment; the moment follows the trend of the external force (friction dominates the "
                           "I theta'' term); the contact pressure is not notably affected by friction except for its "
                           "oscillation."),
    "C12": ("5.2, Figs 12a-b", "With the higher friction the ball sits on the cup sooner: lower friction gives more "
                               "impacts and rebounds at the start of the cycle."),
}

#: id -> the criterion, as shown in the report (the constants above, in words)
CRITERIA = {
    "C1": (f"spread (max - min) / mean across the Fig. 8 cases of the cycle-mean P_max and of the cycle-mean |M|: "
           f"supported if both < {100 * C1_SUPPORTED_SPREAD:g} %, partly if both < {100 * C1_PARTLY_SPREAD:g} %, "
           "else contradicted"),
    "C2": (f"every Fig. 8 case: (principal) >= {C2_MIN_REBOUNDS} rebounds before the ball sits (in contact for >= "
           f"{1e3 * SEAT_HOLD_S:g} ms); starts in free flight with P_max = 0 at every free-flight sample while "
           f"f_y is not 0; P_max reaches its first maximum within {1e3 * SHARP_RISE_S:g} ms of every impact up to "
           "sitting. A part fails if it fails in one case. Contradicted if the bounces fail, supported if all "
           "three parts hold, else partly; a part the data cannot test is not evaluable and never counts as held"),
    "C3": ("case c against case a: higher first force rise rate; shorter rebound contacts (median; not evaluable "
           "unless both cases rebound); longer time from the first impact to sitting: supported if all three "
           "hold, contradicted if none, else partly (a not evaluable part does not hold)"),
    "C4": (f"relative amplitude of the P_max oscillation (detrended over {1e3 * OSC_WINDOW_S:g} ms, in contact after "
           f"sitting), smallest over the Fig. 8 cases: supported >= {100 * C4_SUPPORTED_REL:g} %, partly >= "
           f"{100 * C4_PARTLY_REL:g} %, else contradicted"),
    "C5": (f"case d, relative P_max oscillation amplitude in contact after sitting: supported >= {C5_SUPPORTED_REL:g}, "
           f"partly >= {C5_PARTLY_REL:g}, else contradicted; a supported amplitude is only partly unless the vibration "
           f"grows (relative amplitude, last / first third of the stance after sitting, > {C5_GROWTH_RATIO:g}; not "
           "evaluable if a third has no measurable oscillation)"),
    "C6": (f"Fig. 8 cases, after sitting: supported if no separation and 100 % contact in the swing phase "
           f"(t >= {SWING_START_S:g} s) in every case; partly if in contact >= {100 * C6_PARTLY_SHARE:g} % of both "
           "spans in every case; else contradicted"),
    "C7": (f"Fig. 10 case, std of dif in contact, stance (after sitting, t < {SWING_START_S:g} s) / swing: supported "
           f">= {C7_SUPPORTED_RATIO:g}, partly >= {C7_PARTLY_RATIO:g}, else contradicted"),
    "C8": (f"alpha range in contact from {1e3 * C8_TRANSIENT_S:g} ms on (the first {1e3 * C8_TRANSIENT_S:g} ms "
           f"reported apart): supported if Fig. 10's >= {C8_ARC_RATIO:g} x Fig. 11's AND Fig. 11's reaches >= "
           f"{C8_SIDE_DEG:g} deg on both sides of 90 deg; partly if one of the two; else contradicted"),
    "C9": (f"relative P_max oscillation amplitude (in contact after sitting), case d / case a (same cup, only the "
           f"initial condition differs): supported >= {C9_SUPPORTED_RATIO:g}, partly >= {C9_PARTLY_RATIO:g}, else "
           "contradicted; supported only if also d's tangential impact velocity is larger than a's. Fig. 10 / "
           "Fig. 11 (cup radius differs too) reported, not counted"),
    "C10": (f"Fig. 11 case: share of the span in contact in every alpha sub-interval containing 90 deg within "
            f"{C10_SHARE_PCT / C10_SHARE_FACTOR:g}-{C10_SHARE_PCT * C10_SHARE_FACTOR:g} % (\"about "
            f"{C10_SHARE_PCT:g} %\"), and mean P_max in contact for alpha > 90 deg greater than for alpha <= 90 deg "
            "(not evaluable without samples on both sides): supported if both hold, contradicted if none, else partly"),
    "C11": (f"high vs low friction: (a) cycle-mean |M| ratio within a factor {C11_SCALE_FACTOR:g} of the friction "
            f"ratio; (b) correlation of |M| ({1e3 * OSC_WINDOW_S:g} ms moving average) with f_y in contact after "
            f"sitting >= {C11_MIN_CORRELATION:g} (high friction); (c) cycle-mean P_max changes by < "
            f"{100 * C11_MAX_P_CHANGE:g} %: supported if all three hold, contradicted if none, else partly ((b) not "
            "evaluable when the correlation is undefined, and then not held)"),
    "C12": ("high vs low friction: supported if the low-friction case has more impacts before sitting AND sits "
            "later; partly if one of the two; contradicted if neither"),
}


@dataclass(frozen=True)
class ClaimResult:
    """One claim and its test.

    Attributes
    ----------
    id : str
        ``"C1"`` ... ``"C12"``.
    statement : str
        The claim in our words, with the article's section and figure.
    value : float
        The main number (NaN when not evaluated); its meaning is in ``value_text``.
    value_text : str
        The numbers behind the verdict, human readable, with units.
    criterion : str
        The thresholds, in words (:data:`CRITERIA`).
    verdict : str
        :data:`SUPPORTED`, :data:`PARTLY`, :data:`CONTRADICTED` or :data:`NOT_EVALUATED`.
    details : dict
        Everything computed on the way (per-case rows, sub-checks, the reason when not
        evaluated).
    """

    id: str
    statement: str
    value: float
    value_text: str
    criterion: str
    verdict: str
    details: dict = field(default_factory=dict, compare=False, hash=False)

    @property
    def section(self) -> str:
        """The article's section and figures of the claim."""
        return STATEMENTS[self.id][0]


def _result(cid: str, value, value_text: str, verdict_: str, **details) -> ClaimResult:
    if verdict_ == NOT_EVALUATED:  # every part untestable: the reasons are the parts'
        parts = details.get("parts", {})
        reason = "; ".join(f"{k}: {p['reason']}" for k, p in parts.items()) or "nothing to test"
        return _not_evaluated(cid, reason, **details)
    return ClaimResult(cid, STATEMENTS[cid][1], float(value), value_text, CRITERIA[cid], verdict_, details)


def _not_evaluated(cid: str, reason: str, **details) -> ClaimResult:
    return ClaimResult(cid, STATEMENTS[cid][1], math.nan, f"not evaluated: {reason}", CRITERIA[cid], NOT_EVALUATED,
                       {"reason": reason, **details})


def graded(value: float, supported_at: float, partly_at: float) -> str:
    """:data:`SUPPORTED` if ``value >= supported_at``, :data:`PARTLY` if ``>= partly_at``, else
    :data:`CONTRADICTED` (the larger, the more the claim holds)."""
    if value >= supported_at:
        return SUPPORTED
    return PARTLY if value >= partly_at else CONTRADICTED


# ---- parts of a claim ---------------------------------------------------------------
#: the status of one part of a claim: it holds, it fails, or the datasets cannot test it
#: (nothing to compare, no sample to measure); a part that is not evaluable never counts as held
HELD, FAILED, NOT_EVALUABLE = "held", "failed", "not evaluable"


def part(ok: bool | None, reason: str = "") -> dict:
    """One part of a claim: :data:`HELD` if ``ok``, :data:`FAILED` if not, :data:`NOT_EVALUABLE`
    (with ``reason``) if ``ok`` is None."""
    if ok is None:
        return {"status": NOT_EVALUABLE, "reason": reason}
    return {"status": HELD if ok else FAILED, "reason": ""}


def across_cases(per_case: dict) -> dict:
    """A part about every case a sentence covers, from that part in each case (name -> part):
    :data:`FAILED` if it fails in any case, else :data:`NOT_EVALUABLE` if some case cannot test
    it, else :data:`HELD`.  The failing (or untestable) cases are named in the reason."""
    failed = [n for n, p in per_case.items() if p["status"] == FAILED]
    if failed:
        return {"status": FAILED, "reason": "fails in " + ", ".join(failed), "cases": per_case}
    untested = [f"{n} ({p['reason']})" for n, p in per_case.items() if p["status"] == NOT_EVALUABLE]
    if untested or not per_case:
        return {"status": NOT_EVALUABLE, "reason": "not testable in " + ", ".join(untested) if untested
                else "no case", "cases": per_case}
    return {"status": HELD, "reason": "", "cases": per_case}


def combine(parts: dict) -> str:
    """The combination rule of a claim made of parts (name -> :func:`part`): :data:`NOT_EVALUATED`
    if no part is evaluable, :data:`SUPPORTED` if every part holds, :data:`CONTRADICTED` if none
    holds, else :data:`PARTLY` (so a part that is not evaluable keeps the claim from being
    supported)."""
    st = [p["status"] for p in parts.values()]
    if all(x == NOT_EVALUABLE for x in st):
        return NOT_EVALUATED
    if all(x == HELD for x in st):
        return SUPPORTED
    return PARTLY if HELD in st else CONTRADICTED


def with_principal(principal: str, side_parts: dict) -> str:
    """The rule of a claim with one principal part (its substance, graded or held/failed) and
    side parts: the principal's verdict (:data:`SUPPORTED`, :data:`PARTLY`, :data:`CONTRADICTED`
    or :data:`NOT_EVALUATED`), except that a supported principal becomes :data:`PARTLY` unless
    every side part holds."""
    if principal == SUPPORTED and any(p["status"] != HELD for p in side_parts.values()):
        return PARTLY
    return principal


def _parts_text(parts: dict) -> str:
    """'; not evaluable: <part> (<reason>)' for the parts the datasets cannot test, else ''."""
    ne = [f"{k} ({p['reason']})" for k, p in parts.items() if p["status"] == NOT_EVALUABLE]
    return "; not evaluable: " + "; ".join(ne) if ne else ""


def _statuses(parts: dict) -> dict:
    return {k: p["status"] for k, p in parts.items()}


# ---- preconditions and text of the results --------------------------------------------
def _short_of_cycle(datasets: dict) -> str | None:
    """The reason none of ``datasets`` (name -> dataset) may be used for a cycle claim, or None:
    each must span one walking cycle."""
    for name, ds in datasets.items():
        if ds is None:
            return f"no dataset for the {name} case"
        span, period = span_s(ds), cycle_period_s(ds)
        dt = float(np.median(np.diff(ds["time"].values))) if ds["time"].size > 1 else 0.0
        if span < period - 0.5 * dt:
            return f"case {case_name(ds, name)} spans {span:.4g} s, less than one walking cycle ({period:g} s)"
    return None


def _missing(**roles) -> str | None:
    for role, ds in roles.items():
        if ds is None:
            return f"no dataset for the {role.replace('_', ' ')} (see the configuration's figures map)"
    return None


def _nan_low(v: float) -> float:
    """Sort key that puts NaN below every number."""
    return -math.inf if math.isnan(v) else v


def _fmt(v, digits: int = 3) -> str:
    if v is None or not math.isfinite(float(v)):
        return "n/a"
    return f"{float(v):.{digits}g}"


def _duration(v) -> str:
    if not math.isfinite(v):
        return "n/a"
    return f"{1e6 * v:.0f} us" if v < 1e-3 else f"{1e3 * v:.4g} ms"


def _ms(v) -> str:
    return "n/a" if not math.isfinite(v) else f"{1e3 * v:.2f} ms"
