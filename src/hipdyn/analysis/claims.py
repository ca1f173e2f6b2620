"""The article's claims, one by one, with the numbers that test them and their verdicts.

Section 5 of the article makes twelve qualitative claims (C1-C12, :data:`STATEMENTS`); each has
a function :func:`claim_c1` ... :func:`claim_c12` that takes the case datasets it needs by
their role in the article (the Fig. 8 cases a-d, the Fig. 10 and Fig. 11 cases, the two
friction levels of Fig. 12) and returns a :class:`ClaimResult`: the main number, the numbers
behind it, the criterion and the verdict (:data:`SUPPORTED`, :data:`PARTLY`,
:data:`CONTRADICTED`, or :data:`NOT_EVALUATED` with the reason when the datasets cannot test
the claim, e.g. spans shorter than the cycle).  :func:`evaluate_claims` runs all twelve;
:func:`claims_from_figures` picks the roles from a configuration's ``figures`` map.
``docs/claims.md`` states every claim, its number, its thresholds and why.

The thresholds are module constants read from the article's words (what "several",
"about 1 %", "about constant" mean), each with a comment; docs/claims.md says which of them
were set with our results in view.  A claim with several parts judges each part as
:data:`HELD`, :data:`FAILED` or :data:`NOT_EVALUABLE` (the datasets cannot test it), a part
about every case of a figure over all its cases (:func:`across_cases`), and combines them
with :func:`combine` or, when one part is the claim's substance, :func:`with_principal`; a
part that is not evaluable never counts as held.

The helpers of the per-case tables stay: :func:`initial_condition_table` (cycle means and
their spread), :func:`impact_summary` / :func:`impact_comparison` (impacts, contacts, force
rise, settling), :func:`oscillation` (detrended vibration amplitude and frequency),
:func:`friction_scaling` (ratios between friction levels).

Every function reads case datasets of :mod:`hipdyn.io.case_dataset` (SI units) and returns plain
numbers in the units named in the keys (``_MPa``, ``_N_m``, ``_s``, ``_ms``, ...).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from ..config import case_from_dataset
from .timeseries import TREND_WINDOW_S, contacts, moving_average, relative_spread, time_average, window_samples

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


def quasi_static_normal_force(ds: xr.Dataset, case=None) -> np.ndarray:
    """Normal component of the external load, F_qs = f_x cos(alpha) + (f_y - m g) sin(alpha)
    [N] (the force of Eqs. 27-28), on the dataset's samples."""
    case = case or case_from_dataset(ds)
    weight = case.mass * case.gravity
    return (ds["f_y"].values - weight) * np.sin(ds["alpha"].values)


# ---------------------------------------------------------------------------------------
# claim 1: initial condition
# ---------------------------------------------------------------------------------------
def cycle_means(ds: xr.Dataset) -> dict:
    """Cycle-average dynamic P_max [MPa] and |M| [N m] of one case (time averages over
    the whole span, free flight counted as 0 pressure)."""
    x0, y0 = float(ds["x"][0]) * 1e3, float(ds["y"][0]) * 1e3
    return {
        "case": ds.attrs.get("case", ""),
        "x0_mm": x0,
        "y0_mm": y0,
        "mean_p_max_MPa": time_average(ds, ds["p_max_dyn"].values) * 1e-6,
        "mean_abs_moment_N_m": time_average(ds, np.abs(ds["moment"].values)),
        "peak_p_max_MPa": float(ds["peak_p_max_dyn"]) * 1e-6,
        "peak_abs_moment_N_m": float(ds["peak_abs_moment"]),
    }


def initial_condition_table(datasets: dict, tolerance: float = 0.02) -> dict:
    """Claim 1: cycle means of each case and their relative spread across the cases.

    The claim is supported when both spreads are below ``tolerance`` (default 2 %).

    Returns
    -------
    dict with ``rows`` (one :func:`cycle_means` dict per case, in order),
    ``spread_p_max`` / ``spread_abs_moment``: (max - min) / mean across the cases [-],
    ``tolerance`` and ``verdict``.
    """
    rows = [cycle_means(ds) | {"case": name} for name, ds in datasets.items()]
    spread_p = relative_spread(r["mean_p_max_MPa"] for r in rows)
    spread_m = relative_spread(r["mean_abs_moment_N_m"] for r in rows)
    return {
        "rows": rows,
        "spread_p_max": spread_p,
        "spread_abs_moment": spread_m,
        "tolerance": tolerance,
        "verdict": verdict(spread_p < tolerance and spread_m < tolerance),
    }


# ---------------------------------------------------------------------------------------
# claim 2: impacts and settling
# ---------------------------------------------------------------------------------------
def settle_time(ds: xr.Dataset, tol: float = 0.1, hold_s: float = 0.01, case=None) -> float:
    """Time [s] from which the ball is settled: in contact with F_n within ``tol`` of the
    quasi-static normal force F_qs (:func:`quasi_static_normal_force`) at every sample of
    the following ``hold_s`` seconds.

    The friction-induced oscillation that persists during contact (a few per cent of the
    load) stays inside the default 10 % band; the impact transients (rebounds, force
    overshoots of tens of per cent) do not.  NaN if the case never settles.
    """
    t = ds["time"].values
    f_qs = quasi_static_normal_force(ds, case)
    ok = (ds["in_contact"].values == 1) & (np.abs(ds["f_n"].values - f_qs) <= tol * np.abs(f_qs))
    dt = float(np.median(np.diff(t)))
    n_hold = max(1, int(round(hold_s / dt)))
    if ok.size < n_hold:
        return math.nan
    # runs of consecutive ok samples: first start of a run of >= n_hold samples
    bad = np.flatnonzero(~ok)
    starts = np.concatenate([[0], bad + 1])
    ends = np.concatenate([bad, [ok.size]])
    long = np.flatnonzero(ends - starts >= n_hold)
    if long.size == 0:
        return math.nan
    return float(t[starts[long[0]]])


def first_force_rise(ds: xr.Dataset) -> dict:
    """The compression phase of the first impact: peak F_n [N] of the first contact's
    first force maximum, time from impact to it [s] and mean rise rate [N s-1].

    Read from the output grid (10 us for full-cycle cases): the rise lasts a few samples,
    so the rise time is resolved to one output step only.
    """
    cs = contacts(ds)
    if not cs:
        return {"first_peak_f_n_N": math.nan, "rise_time_s": math.nan, "rise_rate_N_per_s": math.nan}
    c0 = cs[0]
    t = ds["time"].values
    f = ds["f_n"].values
    i0 = int(np.searchsorted(t, c0["start_s"]))
    i1 = int(np.searchsorted(t, c0["end_s"], side="right"))
    seg = f[i0:i1]
    if seg.size == 0:
        return {"first_peak_f_n_N": math.nan, "rise_time_s": math.nan, "rise_rate_N_per_s": math.nan}
    # the first local maximum (first sample followed by a smaller one)
    drops = np.flatnonzero(np.diff(seg) < 0)
    k = int(drops[0]) if drops.size else int(np.argmax(seg))
    rise = float(t[i0 + k] - c0["start_s"])
    return {
        "first_peak_f_n_N": float(seg[k]),
        "rise_time_s": rise,
        "rise_rate_N_per_s": float(seg[k] / rise) if rise > 0 else math.nan,
    }


def impact_summary(ds: xr.Dataset, tol: float = 0.1, hold_s: float = 0.01) -> dict:
    """Claim 2 for one case: impacts, contact durations, force rise and settling.

    Returns
    -------
    dict: n_impacts; first_impact_time_s; first_impact_velocity_m_per_s (delta_dot at the
    first impact); contact durations of the closed contacts (min, max, all) [s];
    contact_share_pct (time in contact / span); :func:`first_force_rise`; settle_time_s
    (:func:`settle_time`); impacts_before_settling (impacts up to the settle time).
    """
    case = case_from_dataset(ds)
    t = ds["time"].values
    cs = contacts(ds)
    closed = [c["duration_s"] for c in cs if not c["open"]]
    kinds = ds["event_kind"].values
    times = ds["event_time"].values
    impacts = times[kinds == 1]
    ts = settle_time(ds, tol, hold_s, case)
    span = t[-1] - t[0]
    return {
        "case": ds.attrs.get("case", ""),
        "n_impacts": int(impacts.size),
        "first_impact_time_s": float(impacts[0]) if impacts.size else math.nan,
        "first_impact_velocity_m_per_s": float(ds["event_delta_dot"].values[kinds == 1][0]) if impacts.size else math.nan,
        "closed_contact_durations_s": closed,
        "min_closed_contact_s": min(closed) if closed else math.nan,
        "max_closed_contact_s": max(closed) if closed else math.nan,
        "contact_share_pct": 100.0 * sum(c["duration_s"] for c in cs) / span,
        **first_force_rise(ds),
        "settle_time_s": ts,
        "impacts_before_settling": int(np.sum(impacts <= ts)) if math.isfinite(ts) else int(impacts.size),
    }


def impact_comparison(datasets: dict, tol: float = 0.1, hold_s: float = 0.01) -> dict:
    """Claim 2 across cases: the case with the fastest first impact against the others.

    The claim is supported when the fastest impact has the sharpest force rise (highest
    rise rate), contacts shorter than every closed contact of the others, and the latest
    settling (:func:`settle_time`).

    Returns
    -------
    dict: ``rows`` (:func:`impact_summary` per case), ``fast`` (the row of the fastest
    impact), ``sharper``, ``shorter``, ``later`` (bool) and ``verdict``.
    """
    rows = [impact_summary(ds, tol, hold_s) | {"case": name} for name, ds in datasets.items()]
    fast = max(rows, key=lambda r: r["first_impact_velocity_m_per_s"])
    others = [r for r in rows if r is not fast]
    sharper = all(fast["rise_rate_N_per_s"] > r["rise_rate_N_per_s"] for r in others)
    later = all(fast["settle_time_s"] > r["settle_time_s"] for r in others)
    shorter = bool(fast["closed_contact_durations_s"]) and all(
        not r["closed_contact_durations_s"] or fast["max_closed_contact_s"] < r["min_closed_contact_s"] for r in others)
    return {
        "rows": rows,
        "fast": fast,
        "others": others,
        "sharper": sharper,
        "shorter": shorter,
        "later": later,
        "tol": tol,
        "hold_s": hold_s,
        "verdict": verdict(sharper and later and shorter),
    }


# ---------------------------------------------------------------------------------------
# claim 3: friction-induced oscillation
# ---------------------------------------------------------------------------------------
def oscillation(ds: xr.Dataset, var: str, window_s: float = TREND_WINDOW_S, t_from: float | None = None,
                t_to: float | None = None, factor: float = 1.0, frequency: bool = True) -> dict:
    """Amplitude and dominant frequency of the fast oscillation of ``var`` in contact.

    The slow trend (the walking cycle) is removed with a centred moving average over
    ``window_s``; what is left is the vibration.  Only samples in contact between
    ``t_from`` (default: the settle time, :func:`settle_time`) and ``t_to`` (default: the
    end) are used, minus half a window at each end.

    Returns
    -------
    dict: amplitude (half the 1st-99th percentile range of the residual, in the unit of
    ``var`` times ``factor``), rms of the residual, mean of ``var`` over the same samples,
    relative amplitude (amplitude / |mean|), dominant frequency [Hz] of the residual (NaN
    with ``frequency=False``, which skips its Fourier transform).
    """
    t = ds["time"].values
    y = ds[var].values.astype(float) * factor
    dt = float(np.median(np.diff(t)))
    k = window_samples(t, window_s)
    if t_from is None:
        t_from = settle_time(ds)
        if not math.isfinite(t_from):
            t_from = t[0]
    t_to = t[-1] if t_to is None else t_to
    resid = y - moving_average(y, k)
    half = k // 2
    sel = np.zeros(t.size, bool)
    sel[half:t.size - half] = True
    sel &= (t >= t_from) & (t <= t_to) & (ds["in_contact"].values == 1)
    if sel.sum() < 2 * k:
        nan = math.nan
        return {"var": var, "amplitude": nan, "rms": nan, "mean": nan, "relative_amplitude": nan, "frequency_Hz": nan}
    r = resid[sel]
    lo, hi = np.percentile(r, [1, 99])
    amp = 0.5 * (hi - lo)
    mean = float(np.mean(y[sel]))
    f_dom = _dominant_frequency(resid, sel, dt) if frequency else math.nan
    return {
        "var": var,
        "amplitude": float(amp),
        "rms": float(np.sqrt(np.mean(r * r))),
        "mean": mean,
        "relative_amplitude": float(amp / abs(mean)) if mean != 0 else math.nan,
        "frequency_Hz": f_dom,
    }


def _dominant_frequency(resid, sel, dt: float) -> float:
    """The frequency [Hz] of the largest non-zero Fourier component of the residual over the
    longest contiguous stretch of selected samples (sample step ``dt`` [s])."""
    idx = np.flatnonzero(sel)
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks + 1, [idx.size]])
    j = int(np.argmax(ends - starts))
    run = resid[idx[starts[j]]:idx[ends[j] - 1] + 1]
    spec = np.abs(np.fft.rfft(run - run.mean()))
    freqs = np.fft.rfftfreq(run.size, dt)
    return float(freqs[1 + int(np.argmax(spec[1:]))]) if spec.size > 1 else math.nan


# ---------------------------------------------------------------------------------------
# claim 4: friction scaling
# ---------------------------------------------------------------------------------------
def friction_scaling(high: xr.Dataset, low: xr.Dataset) -> dict:
    """Claim 4: ratios (high friction / low friction) of the friction coefficient, of the
    cycle-average |M| (Eq. 29), of its friction part |R_j mu F_n| = |M - I theta''|, and
    of the cycle-average P_max, with the verdict: supported when the |M| ratio is at least
    half the friction ratio (``scales``) and P_max changes by less than 1 % (``barely``).

    If M were proportional to friction, its ratio would equal the friction ratio; the
    inertial part I theta'' does not scale, so the ratio of |M| is smaller, and the
    friction part alone is shown too.
    """
    out = {}
    for tag, ds in (("high", high), ("low", low)):
        case = case_from_dataset(ds)
        m = ds["moment"].values
        fric = m - case.inertia * ds["theta_ddot"].values
        out[tag] = {
            "case": ds.attrs.get("case", ""),
            "static": case.friction.static,
            "dynamic": case.friction.dynamic,
            "mean_abs_moment_N_m": time_average(ds, np.abs(m)),
            "mean_abs_friction_moment_N_m": time_average(ds, np.abs(fric)),
            "mean_abs_inertial_moment_N_m": time_average(ds, np.abs(case.inertia * ds["theta_ddot"].values)),
            "mean_p_max_MPa": time_average(ds, ds["p_max_dyn"].values) * 1e-6,
        }
    h, lo = out["high"], out["low"]

    def ratio(a, b):
        return a / b if b != 0 else math.inf

    out["friction_ratio"] = ratio(h["dynamic"], lo["dynamic"])
    out["moment_ratio"] = ratio(h["mean_abs_moment_N_m"], lo["mean_abs_moment_N_m"])
    out["friction_moment_ratio"] = ratio(h["mean_abs_friction_moment_N_m"], lo["mean_abs_friction_moment_N_m"])
    out["p_max_ratio"] = ratio(h["mean_p_max_MPa"], lo["mean_p_max_MPa"])
    # verdict: the moment follows the friction (its ratio at least half the friction ratio)
    # and the mean pressure changes by less than 1 %
    out["scales"] = out["friction_ratio"] > 1 and out["moment_ratio"] > 0.5 * out["friction_ratio"]
    out["barely"] = abs(out["p_max_ratio"] - 1.0) < 0.01
    out["verdict"] = verdict(out["scales"] and out["barely"])
    return out


# =======================================================================================
# the twelve claims of Section 5, one function each
# =======================================================================================
# ---- thresholds: read from the article's words (docs/claims.md), never fitted to a result
#: C1 "does not change": a cycle mean that moves by less than 2 % is not told apart on the
#: article's Figs. 8-9 (a 2 % shift of a ~30 MPa mean is about a line width on their axes)
C1_SUPPORTED_SPREAD = 0.02
#: C1: a spread up to 5 % still reads as "about the same" (partly); beyond it the mean changes
C1_PARTLY_SPREAD = 0.05
#: "sits on the cup": in contact without a break for at least 10 ms (1 % of the cycle),
#: long against one bounce (a contact of tens of microseconds, flights of milliseconds)
SEAT_HOLD_S = 0.01
#: C2 "bounces several times": at least two rebounds (contacts that end in a separation)
#: before the ball sits; one rebound alone is "bounces once"
C2_MIN_REBOUNDS = 2
#: C2 "rises suddenly and sharply at each impact": from 0 to its first maximum within 1 ms,
#: 1/1000 of the article's 1 s time axis, i.e. a vertical step on Figs. 8-9
SHARP_RISE_S = 1.0e-3
#: centred moving average that separates the vibration from the walking cycle's trend
#: (:data:`hipdyn.analysis.timeseries.TREND_WINDOW_S`, 5 ms)
OSC_WINDOW_S = TREND_WINDOW_S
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

#: the initial (x, y) [mm] of the article's Fig. 8 cases a-d (Section 5.1)
ARTICLE_FIG8_INITIAL_MM = {"a": (0.0, 0.0499), "b": (0.01, 0.0489), "c": (0.0, 0.02), "d": (0.0489, 0.01)}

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


# ---- helpers on one case ------------------------------------------------------------
def _name(ds: xr.Dataset, default: str = "") -> str:
    return str(ds.attrs.get("case", default))


def _span_s(ds: xr.Dataset) -> float:
    t = ds["time"].values
    return float(t[-1] - t[0]) if t.size else 0.0


def _period_s(ds: xr.Dataset) -> float:
    return float(case_from_dataset(ds).cycle.period)


def _short_of_cycle(datasets: dict) -> str | None:
    """The reason none of ``datasets`` (name -> dataset) may be used for a cycle claim, or None:
    each must span one walking cycle."""
    for name, ds in datasets.items():
        if ds is None:
            return f"no dataset for the {name} case"
        span, period = _span_s(ds), _period_s(ds)
        dt = float(np.median(np.diff(ds["time"].values))) if ds["time"].size > 1 else 0.0
        if span < period - 0.5 * dt:
            return f"case {_name(ds, name)} spans {span:.4g} s, less than one walking cycle ({period:g} s)"
    return None


def _phase_s(ds: xr.Dataset) -> np.ndarray:
    """Time into the walking cycle [s] of every sample."""
    return np.mod(ds["time"].values, _period_s(ds))


def seat_time(ds: xr.Dataset, hold_s: float = SEAT_HOLD_S) -> float:
    """Time [s] the ball sits on the cup: the start of the first contact that lasts at least
    ``hold_s`` (a contact still open at the end of the span counts only if it has lasted
    ``hold_s`` by then).  NaN if no contact does.

    This reads "sits on the cup" as "stays in contact": unlike :func:`settle_time` it does not
    ask F_n to be near the load, so a ball that slides and vibrates in contact has sat.
    """
    for c in contacts(ds):
        if c["duration_s"] >= hold_s:
            return c["start_s"]
    return math.nan


def contact_rises(ds: xr.Dataset, until_s: float | None = None) -> list[float]:
    """Rise time [s] of F_n (and so of P_max) at every impact up to ``until_s``: from the
    impact to the first output sample followed by a smaller one, within that contact.  A
    contact shorter than one output step gives the output step (the rise is not resolved)."""
    t = ds["time"].values
    f = ds["f_n"].values
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    out = []
    for c in contacts(ds):
        if until_s is not None and c["start_s"] > until_s:
            break
        i0 = int(np.searchsorted(t, c["start_s"]))
        i1 = int(np.searchsorted(t, c["end_s"], side="right"))
        seg = f[i0:i1]
        if seg.size < 2:
            out.append(dt)
            continue
        drops = np.flatnonzero(np.diff(seg) < 0)
        k = int(drops[0]) if drops.size else int(np.argmax(seg))
        out.append(max(float(t[i0 + k] - c["start_s"]), 0.0))
    return out


def start_summary(ds: xr.Dataset, hold_s: float = SEAT_HOLD_S) -> dict:
    """The start of a case: impacts, rebounds and contact durations up to the time the
    ball sits (:func:`seat_time`), the first force rise (:func:`first_force_rise`), the rise
    time at every impact up to sitting (:func:`contact_rises`), whether the first sample is in
    free flight, and the largest |P_max| and |f_y| over the free-flight samples (NaN without any)."""
    ts = seat_time(ds, hold_s)
    kinds = ds["event_kind"].values
    times = ds["event_time"].values
    impacts = times[kinds == 1]
    cs = contacts(ds)
    before = [c for c in cs if math.isfinite(ts) and c["start_s"] < ts]
    rebounds = [c["duration_s"] for c in before if not c["open"]]
    if rebounds:
        typical = float(np.median(rebounds))
    else:
        typical = cs[0]["duration_s"] if cs else math.nan
    free = ds["in_contact"].values == 0
    p = ds["p_max_dyn"].values
    rises = contact_rises(ds, ts if math.isfinite(ts) else None)
    first_v = ds["event_delta_dot"].values[kinds == 1]
    return {
        "case": _name(ds),
        "seat_time_s": ts,
        "n_impacts": int(impacts.size),
        "impacts_before_seat": int(np.sum(impacts <= ts)) if math.isfinite(ts) else int(impacts.size),
        "rebounds_before_seat": len(rebounds),
        "rebound_contacts_s": rebounds,
        "typical_contact_s": typical,
        "first_impact_time_s": float(impacts[0]) if impacts.size else math.nan,
        "first_impact_velocity_m_per_s": float(first_v[0]) if first_v.size else math.nan,
        **first_force_rise(ds),
        "max_rise_time_s": max(rises) if rises else math.nan,
        "starts_in_free_flight": bool(free.size and free[0]),
        "free_flight_samples": int(free.sum()),
        "max_free_flight_p_max_Pa": float(np.max(np.abs(p[free]))) if free.any() else math.nan,
        "max_free_flight_load_N": float(np.max(np.abs(ds["f_y"].values[free]))) if free.any() else math.nan,
    }


def oscillation_after_seat(ds: xr.Dataset, t_to: float | None = None, t_from: float | None = None,
                            var: str = "p_max_dyn", factor: float = 1.0, frequency: bool = True) -> dict:
    """:func:`oscillation` of ``var`` in contact from the time the ball sits (:func:`seat_time`,
    or ``t_from`` if later) to ``t_to``, with the seat time under ``seat_time_s`` (the measure
    of C4, C5 and C9); ``frequency=False`` leaves the dominant frequency out (NaN)."""
    ts = seat_time(ds)
    if not math.isfinite(ts):
        return {"seat_time_s": ts, "relative_amplitude": math.nan, "amplitude": math.nan, "mean": math.nan}
    start = ts if t_from is None else max(ts, t_from)
    o = oscillation(ds, var, window_s=OSC_WINDOW_S, t_from=start, t_to=t_to, factor=factor, frequency=frequency)
    return {"seat_time_s": ts, **o}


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


def _missing(**roles) -> str | None:
    for role, ds in roles.items():
        if ds is None:
            return f"no dataset for the {role.replace('_', ' ')} (see the configuration's figures map)"
    return None


# ---- C1 ---------------------------------------------------------------------------------
def claim_c1(fig8: dict) -> ClaimResult:
    """C1: the initial condition does not change the cycle-average P_max nor |M| (Figs. 8-9).

    Number: the larger of the two relative spreads (max - min) / mean across the Fig. 8
    cases (:func:`initial_condition_table`).  Supported if both < :data:`C1_SUPPORTED_SPREAD`
    (2 %), partly if both < :data:`C1_PARTLY_SPREAD` (5 %), else contradicted.  Every case
    must span one walking cycle.
    """
    if len(fig8) < 2:
        return _not_evaluated("C1", f"{len(fig8)} Fig. 8 case(s); two or more are needed")
    why = _short_of_cycle(fig8)
    if why:
        return _not_evaluated("C1", why)
    with np.errstate(invalid="ignore", divide="ignore"):  # a zero mean gives NaN, handled below
        tab = initial_condition_table(fig8, C1_SUPPORTED_SPREAD)
    sp, sm = tab["spread_p_max"], tab["spread_abs_moment"]
    if not (math.isfinite(sp) and math.isfinite(sm)):
        return _not_evaluated("C1", "a cycle mean is zero: no relative spread")
    worst = max(sp, sm)
    v = SUPPORTED if worst < C1_SUPPORTED_SPREAD else PARTLY if worst < C1_PARTLY_SPREAD else CONTRADICTED
    ps = [r["mean_p_max_MPa"] for r in tab["rows"]]
    ms = [r["mean_abs_moment_N_m"] for r in tab["rows"]]
    text = (f"spread P_max {100 * sp:.2f} % (cycle means {min(ps):.3f}-{max(ps):.3f} MPa), |M| {100 * sm:.2f} % "
            f"({min(ms):.4f}-{max(ms):.4f} N m) over {len(ps)} cases")
    return _result("C1", worst, text, v, rows=tab["rows"], spread_p_max=sp, spread_abs_moment=sm)


# ---- C2 ---------------------------------------------------------------------------------
def _c2_parts(r: dict) -> dict:
    """The three parts of C2 in one case (a :func:`start_summary` row)."""
    if math.isfinite(r["seat_time_s"]):
        several = part(r["rebounds_before_seat"] >= C2_MIN_REBOUNDS)
    else:
        several = part(None, "does not sit on the cup within its span")
    if not r["starts_in_free_flight"]:
        free = part(False)
    elif not r["max_free_flight_load_N"] > 0:
        free = part(None, "no load acts in free flight")
    else:
        free = part(r["max_free_flight_p_max_Pa"] == 0.0)
    if math.isfinite(r["max_rise_time_s"]):
        sharp = part(r["max_rise_time_s"] <= SHARP_RISE_S)
    else:
        sharp = part(None, "no impact")
    return {"bounces several times": several, "starts in free flight, stress 0 there under load": free,
            "sharp rise at each impact": sharp}


def claim_c2(fig8: dict) -> ClaimResult:
    """C2: the ball starts in free flight and bounces several times before it sits; P_max is 0
    in free flight and rises sharply at each impact.

    Parts, each about every Fig. 8 case (:func:`across_cases`: a part fails if it fails in one
    case): (principal) at least :data:`C2_MIN_REBOUNDS` (2) rebounds before sitting
    (:func:`seat_time`; not evaluable in a case that does not sit); the first sample is in
    free flight, and P_max is exactly 0 at every free-flight sample while the load f_y is not
    (not evaluable without a load in free flight); P_max rises to its first maximum within
    :data:`SHARP_RISE_S` (1 ms) of every impact up to sitting.  Verdict
    (:func:`with_principal`): contradicted if the bounces fail, supported if all three parts
    hold, partly if the bounces hold and a side part does not.  Number: the fewest rebounds
    before sitting over the cases that sit.
    """
    if not fig8:
        return _not_evaluated("C2", "no Fig. 8 case")
    rows = [start_summary(ds) | {"case": name} for name, ds in fig8.items()]
    per = {r["case"]: _c2_parts(r) for r in rows}
    parts = {k: across_cases({n: p[k] for n, p in per.items()}) for k in next(iter(per.values()))}
    several = parts["bounces several times"]
    principal = {HELD: SUPPORTED, FAILED: CONTRADICTED}.get(several["status"], NOT_EVALUATED)
    v = with_principal(principal, {k: p for k, p in parts.items() if k != "bounces several times"})
    if v == NOT_EVALUATED:
        return _not_evaluated("C2", several["reason"], rows=rows, parts=parts)
    reb = [r["rebounds_before_seat"] for r in rows if math.isfinite(r["seat_time_s"])]
    zero = all(r["max_free_flight_p_max_Pa"] == 0.0 for r in rows)
    text = ("rebounds before sitting " + ", ".join(f"{r['case']} {r['rebounds_before_seat']}" for r in rows)
            + "; sits at " + ", ".join(_ms(r["seat_time_s"]) for r in rows)
            + "; starts in free flight " + ", ".join(f"{r['case']} {'yes' if r['starts_in_free_flight'] else 'no'}"
                                                     for r in rows)
            + f"; P_max in free flight {'0 exactly' if zero else 'not 0'}"
            + "; first rise rate " + ", ".join(f"{_fmt(1e-6 * r['rise_rate_N_per_s'])}" for r in rows) + " N/us"
            + f"; slowest rise {_fmt(max((1e6 * r['max_rise_time_s'] for r in rows), key=_nan_low))} us"
            + _parts_text(parts))
    return _result("C2", min(reb), text, v, rows=rows, parts=parts, part_status=_statuses(parts),
                   several=[r["rebounds_before_seat"] >= C2_MIN_REBOUNDS for r in rows])


# ---- C3 ---------------------------------------------------------------------------------
def claim_c3(case_a: xr.Dataset | None, case_c: xr.Dataset | None) -> ClaimResult:
    """C3: the faster impact of case c (against case a) gives a faster force rise, shorter
    contacts and a later settling (Fig. 8c).

    Number: the ratio of the first force rise rates, c / a.  Three parts, combined with
    :func:`combine`:

    * faster rise: first force rise rate (:func:`first_force_rise`) c > a; not evaluable
      without an impact in both;
    * shorter contacts: median duration of the rebound contacts (contacts that end before
      sitting) c < a; not evaluable unless both cases have a rebound contact, since the
      contact the ball sits with is not one of the contacts the sentence compares;
    * later settling: the time from the first impact to sitting (:func:`seat_time`) c > a;
      measured from the first impact because case c starts further from the cup, so that its
      first impact, and with it an absolute seat time, is later whether or not it bounces;
      not evaluable if a case does not sit.  The absolute seat times are reported too.
    """
    why = _missing(fig8_case_a=case_a, fig8_case_c=case_c)
    if why:
        return _not_evaluated("C3", why)
    a, c = start_summary(case_a), start_summary(case_c)
    names = {"a": a["case"] or "a", "c": c["case"] or "c"}
    if math.isfinite(c["rise_rate_N_per_s"]) and math.isfinite(a["rise_rate_N_per_s"]):
        faster = part(c["rise_rate_N_per_s"] > a["rise_rate_N_per_s"])
        ratio = c["rise_rate_N_per_s"] / a["rise_rate_N_per_s"]
    else:
        faster = part(None, "a case has no impact")
        ratio = math.nan
    no_rebound = [k for k, r in (("a", a), ("c", c)) if not r["rebound_contacts_s"]]
    med = {k: float(np.median(r["rebound_contacts_s"])) if r["rebound_contacts_s"] else math.nan
           for k, r in (("a", a), ("c", c))}
    if no_rebound:
        shorter = part(None, "no rebound contact in case " + " or ".join(names[k] for k in no_rebound))
    else:
        shorter = part(med["c"] < med["a"])
    delay = {k: r["seat_time_s"] - r["first_impact_time_s"] for k, r in (("a", a), ("c", c))}
    if all(math.isfinite(x) for x in delay.values()):
        later = part(delay["c"] > delay["a"])
    else:
        later = part(None, "a case does not sit on the cup within its span")
    parts = {"faster rise": faster, "shorter contacts": shorter, "later settling": later}
    v = combine(parts)
    text = (f"impact velocity c {_fmt(c['first_impact_velocity_m_per_s'])} vs a "
            f"{_fmt(a['first_impact_velocity_m_per_s'])} m/s; rise rate c/a {_fmt(ratio)} "
            f"({_fmt(1e-6 * c['rise_rate_N_per_s'])} vs {_fmt(1e-6 * a['rise_rate_N_per_s'])} N/us); "
            f"rebound contacts c {len(c['rebound_contacts_s'])} (median {_duration(med['c'])}) vs a "
            f"{len(a['rebound_contacts_s'])} (median {_duration(med['a'])}); sits {_ms(delay['c'])} vs "
            f"{_ms(delay['a'])} after the first impact (at {_ms(c['seat_time_s'])} vs {_ms(a['seat_time_s'])})"
            + _parts_text(parts))
    return _result("C3", ratio, text, v, a=a, c=c, parts=parts,
                   part_status=_statuses(parts), median_rebound_contact_s=med, seat_delay_s=delay,
                   faster_impact=c["first_impact_velocity_m_per_s"] > a["first_impact_velocity_m_per_s"])


# ---- C4 ---------------------------------------------------------------------------------
def claim_c4(fig8: dict) -> ClaimResult:
    """C4: the contact pressure oscillates around its average (Fig. 8).

    Number: the smallest, over the Fig. 8 cases, relative amplitude of the P_max oscillation
    in contact after sitting (:func:`oscillation`, :data:`OSC_WINDOW_S` detrending).  Every
    panel of Fig. 8 is meant, so the smallest counts.  Supported >= :data:`C4_SUPPORTED_REL`
    (1 %), partly >= :data:`C4_PARTLY_REL` (0.1 %), else contradicted.
    """
    if not fig8:
        return _not_evaluated("C4", "no Fig. 8 case")
    rows = []
    for name, ds in fig8.items():
        o = oscillation_after_seat(ds)
        if not math.isfinite(o["relative_amplitude"]):
            return _not_evaluated("C4", f"case {name}: too little contact after sitting to measure an oscillation "
                                        f"(span {_span_s(ds):.4g} s)")
        rows.append({"case": name, "seat_time_s": o["seat_time_s"], "relative_amplitude": o["relative_amplitude"],
                     "amplitude_MPa": 1e-6 * o["amplitude"], "mean_MPa": 1e-6 * o["mean"],
                     "frequency_Hz": o["frequency_Hz"]})
    low = min(r["relative_amplitude"] for r in rows)
    text = "P_max amplitude / mean " + ", ".join(
        f"{r['case']} {100 * r['relative_amplitude']:.2f} % ({r['amplitude_MPa']:.3g} of {r['mean_MPa']:.3g} MPa, "
        f"{_fmt(r['frequency_Hz'])} Hz)" for r in rows)
    return _result("C4", low, text, graded(low, C4_SUPPORTED_REL, C4_PARTLY_REL), rows=rows)


# ---- C5 ---------------------------------------------------------------------------------
def claim_c5(case_d: xr.Dataset | None) -> ClaimResult:
    """C5: in case d friction makes the vibration grow, to an amplitude comparable with P_max.

    Number: relative amplitude of the P_max oscillation of case d in contact after sitting.
    Supported >= :data:`C5_SUPPORTED_REL` (0.5), partly >= :data:`C5_PARTLY_REL` (0.1), else
    contradicted.  Side part "grows" (:func:`with_principal`: a supported amplitude becomes
    partly unless it holds): the relative amplitude over the last third of the stance phase
    (after sitting, before :data:`SWING_START_S`) over that of the first third exceeds
    :data:`C5_GROWTH_RATIO`; not evaluable when either third has no measurable oscillation.
    The span must reach the swing phase.
    """
    why = _missing(fig8_case_d=case_d)
    if why:
        return _not_evaluated("C5", why)
    if float(case_d["time"].values[-1]) < SWING_START_S:
        return _not_evaluated("C5", f"case {_name(case_d)} ends at {float(case_d['time'].values[-1]):.4g} s, before "
                                    f"the end of the stance phase ({SWING_START_S:g} s)")
    whole = oscillation_after_seat(case_d)
    ts = whole["seat_time_s"]
    if not math.isfinite(whole["relative_amplitude"]):
        return _not_evaluated("C5", f"case {_name(case_d)}: no oscillation measurable in contact after sitting")
    third = (SWING_START_S - ts) / 3.0
    first = oscillation_after_seat(case_d, t_from=ts, t_to=ts + third)
    last = oscillation_after_seat(case_d, t_from=SWING_START_S - third, t_to=SWING_START_S)
    r1, r3 = first["relative_amplitude"], last["relative_amplitude"]
    if math.isfinite(r1) and math.isfinite(r3):
        growth = r3 / r1 if r1 > 0 else (math.inf if r3 > 0 else math.nan)
        grows = part(r3 > C5_GROWTH_RATIO * r1)
    else:
        growth = math.nan
        grows = part(None, "no oscillation measurable in the first or the last third of the stance after sitting")
    rel = whole["relative_amplitude"]
    parts = {"grows": grows}
    v = with_principal(graded(rel, C5_SUPPORTED_REL, C5_PARTLY_REL), parts)
    text = (f"amplitude / mean {rel:.3g} ({1e-6 * whole['amplitude']:.3g} of {1e-6 * whole['mean']:.3g} MPa) "
            f"after sitting at {_ms(ts)}; stance last / first third {_fmt(growth)} "
            f"({_fmt(r3)} / {_fmt(r1)})" + _parts_text(parts))
    return _result("C5", rel, text, v, seat_time_s=ts, whole=whole, first_third=first, last_third=last,
                   growth=growth, grows=grows["status"] == HELD, parts=parts, part_status=_statuses(parts))


# ---- C6 ---------------------------------------------------------------------------------
def claim_c6(fig8: dict) -> ClaimResult:
    """C6: once in contact, head and cup stay in contact for the rest of the cycle, even in
    the swing phase (Fig. 9).

    Number: the smallest share [%] of the swing phase (t >= :data:`SWING_START_S` into the
    cycle) in contact over the Fig. 8 cases.  Supported if no case separates after sitting
    and every case is in contact through the whole swing phase; partly if every case is in
    contact for >= :data:`C6_PARTLY_SHARE` (99 %) of the span after sitting and of the swing
    phase; else contradicted.  Every case must span one cycle.  The share of the span after
    the first impact in contact is reported too (the bounces of C2 are its gaps).
    """
    if not fig8:
        return _not_evaluated("C6", "no Fig. 8 case")
    why = _short_of_cycle(fig8)
    if why:
        return _not_evaluated("C6", why)
    rows = []
    for name, ds in fig8.items():
        t = ds["time"].values
        ic = ds["in_contact"].values == 1
        ts = seat_time(ds)
        kinds, times = ds["event_kind"].values, ds["event_time"].values
        imp = times[kinds == 1]
        after_first = t >= imp[0] if imp.size else np.zeros(t.size, bool)
        after_seat = t >= ts if math.isfinite(ts) else np.zeros(t.size, bool)
        swing = _phase_s(ds) >= SWING_START_S

        def share(mask):
            return float(ic[mask].mean()) if mask.any() else math.nan

        rows.append({
            "case": name, "seat_time_s": ts,
            "separations_after_seat": int(np.sum((kinds == -1) & (times > ts))) if math.isfinite(ts) else -1,
            "share_after_first_impact": share(after_first),
            "share_after_seat": share(after_seat),
            "share_swing": share(swing),
        })
    ok = [r["separations_after_seat"] == 0 and r["share_swing"] == 1.0 for r in rows]
    near = [r["share_after_seat"] >= C6_PARTLY_SHARE and r["share_swing"] >= C6_PARTLY_SHARE for r in rows]
    v = SUPPORTED if all(ok) else PARTLY if all(near) else CONTRADICTED
    low = min(r["share_swing"] for r in rows)
    text = ("separations after sitting " + ", ".join(f"{r['case']} {r['separations_after_seat']}" for r in rows)
            + f"; in contact after sitting >= {100 * min(r['share_after_seat'] for r in rows):.2f} %, in the swing "
            f"phase >= {100 * low:.2f} %; after the first impact "
            + ", ".join(f"{100 * r['share_after_first_impact']:.2f}" for r in rows) + " %")
    return _result("C6", 100 * low, text, v, rows=rows)


# ---- C7 ---------------------------------------------------------------------------------
def claim_c7(case: xr.Dataset | None) -> ClaimResult:
    """C7: dif varies considerably in the stance phase and is about constant in the swing
    phase (Fig. 10b).

    Number: std of dif in contact in the stance phase (after sitting, before
    :data:`SWING_START_S`) over its std in contact in the swing phase.  Supported >=
    :data:`C7_SUPPORTED_RATIO` (5), partly >= :data:`C7_PARTLY_RATIO` (2), else contradicted.
    """
    why = _missing(fig10_case=case)
    if why:
        return _not_evaluated("C7", why)
    why = _short_of_cycle({"Fig. 10": case})
    if why:
        return _not_evaluated("C7", why)
    ts = seat_time(case)
    if not math.isfinite(ts):
        return _not_evaluated("C7", f"case {_name(case)} does not sit on the cup")
    t, phase = case["time"].values, _phase_s(case)
    ic = case["in_contact"].values == 1
    dif = case["dif"].values
    stance = ic & (t >= ts) & (phase < SWING_START_S)
    swing = ic & (phase >= SWING_START_S)
    if stance.sum() < 2 or swing.sum() < 2:
        return _not_evaluated("C7", "too few contact samples in the stance or the swing phase")
    s_st, s_sw = float(np.std(dif[stance])), float(np.std(dif[swing]))
    # dif constant in both phases: no "considerable differences" in stance, ratio 0
    ratio = s_st / s_sw if s_sw > 0 else (math.inf if s_st > 0 else 0.0)
    text = (f"std of dif: stance {s_st * 1e-18:.4g} MPa^3, swing {s_sw * 1e-18:.4g} MPa^3, ratio {ratio:.3g} "
            f"(mean stance {np.mean(dif[stance]) * 1e-18:.4g}, swing {np.mean(dif[swing]) * 1e-18:.4g} MPa^3)")
    return _result("C7", ratio, text, graded(ratio, C7_SUPPORTED_RATIO, C7_PARTLY_RATIO), seat_time_s=ts,
                   std_stance_Pa3=s_st, std_swing_Pa3=s_sw)


# ---- C8 ---------------------------------------------------------------------------------
def _alpha_in_contact_deg(ds: xr.Dataset, t_from: float | None = None, t_to: float | None = None) -> np.ndarray:
    """alpha [deg] at the contact samples with ``t_from <= t < t_to`` (None: no bound)."""
    t = ds["time"].values
    sel = ds["in_contact"].values == 1
    if t_from is not None:
        sel &= t >= t_from
    if t_to is not None:
        sel &= t < t_to
    return np.degrees(ds["alpha"].values[sel])


def _arc(a: np.ndarray) -> tuple:
    """(min, max, range) [deg] of alpha samples, NaN without any."""
    if a.size == 0:
        return (math.nan, math.nan, math.nan)
    return (float(a.min()), float(a.max()), float(a.max() - a.min()))


def claim_c8(fig10: xr.Dataset | None, fig11: xr.Dataset | None) -> ClaimResult:
    """C8: the trajectory of Fig. 10 (case d, R_b 20 mm) sweeps a wide arc; that of Fig. 11
    (R_b 14 mm, (0, 0.0499) mm) a narrower one around the top, on both sides of 90 deg.

    Both arcs are the alpha ranges (max - min) in contact from :data:`C8_TRANSIENT_S` (10 ms)
    to the end of the cycle: the sentence describes the motion through the cycle, and the
    landing of the first milliseconds is left out (its arcs, and the ratio over the whole span,
    are reported in the details and the text).  Number: the ratio Fig. 10 / Fig. 11.  Parts
    (:func:`combine`): "wider", the ratio >= :data:`C8_ARC_RATIO` (2); "both sides", Fig. 11's
    range reaches :data:`C8_SIDE_DEG` (2 deg) below and above 90 deg.
    """
    why = _missing(fig10_case=fig10, fig11_case=fig11)
    if why:
        return _not_evaluated("C8", why)
    why = _short_of_cycle({"Fig. 10": fig10, "Fig. 11": fig11})
    if why:
        return _not_evaluated("C8", why)
    cut10 = float(fig10["time"].values[0]) + C8_TRANSIENT_S
    cut11 = float(fig11["time"].values[0]) + C8_TRANSIENT_S
    a10, a11 = _alpha_in_contact_deg(fig10, cut10), _alpha_in_contact_deg(fig11, cut11)
    if a10.size == 0 or a11.size == 0:
        return _not_evaluated("C8", f"a case is not in contact after the first {1e3 * C8_TRANSIENT_S:g} ms")
    (lo10, hi10, r10), (lo11, hi11, r11) = _arc(a10), _arc(a11)
    ratio = r10 / r11 if r11 > 0 else math.inf
    parts = {"wider": part(ratio >= C8_ARC_RATIO),
             "both sides": part(lo11 <= 90.0 - C8_SIDE_DEG and hi11 >= 90.0 + C8_SIDE_DEG)}
    start10 = _arc(_alpha_in_contact_deg(fig10, None, cut10))
    start11 = _arc(_alpha_in_contact_deg(fig11, None, cut11))
    whole10, whole11 = _arc(_alpha_in_contact_deg(fig10)), _arc(_alpha_in_contact_deg(fig11))
    ratio_whole = whole10[2] / whole11[2] if whole11[2] > 0 else math.inf
    ms = f"{1e3 * C8_TRANSIENT_S:g} ms"
    text = (f"alpha in contact from {ms}: Fig. 10 {lo10:.1f}-{hi10:.1f} deg (range {r10:.1f}), Fig. 11 "
            f"{lo11:.1f}-{hi11:.1f} deg (range {r11:.1f}); ratio {ratio:.3g}; first {ms}: Fig. 10 range "
            f"{_fmt(start10[2])}, Fig. 11 {_fmt(start11[2])} deg; whole span ratio {_fmt(ratio_whole)}")
    return _result("C8", ratio, text, combine(parts), range_fig10_deg=r10, range_fig11_deg=r11,
                   fig10_deg=(lo10, hi10), fig11_deg=(lo11, hi11), wider=parts["wider"]["status"] == HELD,
                   both_sides=parts["both sides"]["status"] == HELD, parts=parts, part_status=_statuses(parts),
                   transient_s=C8_TRANSIENT_S, transient_fig10_deg=start10, transient_fig11_deg=start11,
                   whole_fig10_deg=whole10, whole_fig11_deg=whole11, ratio_whole_span=ratio_whole)


# ---- C9 ---------------------------------------------------------------------------------
def tangential_impact_velocity(ds: xr.Dataset) -> float:
    """|tangential velocity| [m s-1] of the ball centre at its first impact, (x vy - y vx) / r
    on the last output sample before the impact (NaN without an impact or velocities)."""
    if "vx" not in ds or "vy" not in ds:
        return math.nan
    times = ds["event_time"].values[ds["event_kind"].values == 1]
    if times.size == 0:
        return math.nan
    t = ds["time"].values
    i = max(int(np.searchsorted(t, times[0])) - 1, 0)
    x, y, vx, vy = (float(ds[k].values[i]) for k in ("x", "y", "vx", "vy"))
    r = math.hypot(x, y)
    return abs(x * vy - y * vx) / r if r > 0 else math.nan


def claim_c9(case_d: xr.Dataset | None, case_a: xr.Dataset | None, fig11: xr.Dataset | None = None) -> ClaimResult:
    """C9: case d oscillates more than case (0, 0.0499) mm, because its initial tangential
    impact velocity is larger (Figs. 10-11).

    The verdict follows the causal pair, case d over case a: the same cup, so only the
    initial condition, and with it the tangential impact velocity, differs.  Principal part:
    the ratio of the relative amplitudes of the P_max oscillation in contact after sitting
    (:func:`oscillation_after_seat`), graded >= :data:`C9_SUPPORTED_RATIO` (1.5) supported,
    >= :data:`C9_PARTLY_RATIO` (1.1) partly, else contradicted.  Side part (the premise of
    "because"): case d's tangential impact velocity (:func:`tangential_impact_velocity`) is
    larger than case a's; not evaluable without velocities or an impact.  A supported ratio
    becomes partly unless the premise holds (:func:`with_principal`).

    The article's own pair, the Fig. 10 case over the Fig. 11 case, differs in the cup radius
    too (20 and 14 mm); its ratio is reported in the details and the text and not counted.
    """
    why = _missing(fig8_case_d=case_d, fig8_case_a=case_a)
    if why:
        return _not_evaluated("C9", why)
    od, oa = oscillation_after_seat(case_d), oscillation_after_seat(case_a)
    if not (math.isfinite(od["relative_amplitude"]) and math.isfinite(oa["relative_amplitude"])):
        return _not_evaluated("C9", "too little contact after sitting to measure an oscillation")

    def ratio(x, y):
        return x / y if y > 0 else math.inf

    cause = ratio(od["relative_amplitude"], oa["relative_amplitude"])
    rad = 180.0 / math.pi
    amp = {k: oscillation_after_seat(ds, var="alpha", factor=rad)["amplitude"]
           for k, ds in (("d", case_d), ("a", case_a), ("fig11", fig11)) if ds is not None}
    vt = {k: tangential_impact_velocity(ds) for k, ds in (("d", case_d), ("a", case_a), ("fig11", fig11))
          if ds is not None}
    if math.isfinite(vt["d"]) and math.isfinite(vt["a"]):
        premise = part(vt["d"] > vt["a"])
    else:
        premise = part(None, "no tangential impact velocity (no velocities or no impact)")
    parts = {"d's tangential impact velocity larger": premise}
    v = with_principal(graded(cause, C9_SUPPORTED_RATIO, C9_PARTLY_RATIO), parts)
    details = {"d": od, "a": oa, "cause_ratio": cause, "alpha_amplitude_deg": amp,
               "tangential_impact_velocity_m_per_s": vt, "parts": parts, "part_status": _statuses(parts)}
    text = (f"same cup, d / a {cause:.3g} ({od['relative_amplitude']:.3g} / {oa['relative_amplitude']:.3g}); "
            "tangential impact velocity " + ", ".join(f"{k} {_fmt(v_)}" for k, v_ in vt.items()) + " m/s; "
            "alpha amplitude " + ", ".join(f"{k} {_fmt(v_)}" for k, v_ in amp.items()) + " deg")
    o11 = oscillation_after_seat(fig11) if fig11 is not None else None
    if o11 is not None and math.isfinite(o11["relative_amplitude"]):
        observation = ratio(od["relative_amplitude"], o11["relative_amplitude"])
        details |= {"fig11": o11, "observation_ratio": observation}
        text += (f"; not counted (cup radius differs too): Fig. 10 / Fig. 11 {observation:.3g} "
                 f"({od['relative_amplitude']:.3g} / {o11['relative_amplitude']:.3g})")
    return _result("C9", cause, text + _parts_text(parts), v, **details)


# ---- C10 --------------------------------------------------------------------------------
def claim_c10(fig11: xr.Dataset | None) -> ClaimResult:
    """C10: the head spends only about 1 % of the walking cycle in the alpha sub-interval
    containing 90 deg; P_max is greater for alpha > 90 deg than for alpha <= 90 deg (Fig. 11).

    Number: the share [%] of the span in contact in the sub-interval containing 90 deg (the
    dataset's ``contact_share`` per ``alpha_bin``; when 90 deg is an edge, both neighbours
    contain it and the larger share is the number).  Parts (:func:`combine`): "about 1 %",
    every sub-interval containing 90 deg has a share within a factor :data:`C10_SHARE_FACTOR`
    (2) of :data:`C10_SHARE_PCT` (1 %), i.e. 0.5-2 %; "greater above 90 deg", the mean P_max
    over the contact samples with alpha > 90 deg exceeds that over those with alpha <= 90 deg,
    not evaluable when one side has no contact sample.
    """
    why = _missing(fig11_case=fig11)
    if why:
        return _not_evaluated("C10", why)
    if "contact_share" not in fig11:
        return _not_evaluated("C10", f"case {_name(fig11)} has no alpha sub-interval statistics")
    why = _short_of_cycle({"Fig. 11": fig11})
    if why:
        return _not_evaluated("C10", why)
    lo, hi = fig11["alpha_bin_lower"].values, fig11["alpha_bin_upper"].values
    share = fig11["contact_share"].values
    sel = np.flatnonzero((lo <= 90.0) & (hi >= 90.0))
    if sel.size == 0:
        return _not_evaluated("C10", "no alpha sub-interval contains 90 deg")
    k = int(sel[np.argmax(share[sel])])
    s90 = float(share[k])
    band = (C10_SHARE_PCT / C10_SHARE_FACTOR, C10_SHARE_PCT * C10_SHARE_FACTOR)
    about = part(all(band[0] <= share[i] <= band[1] for i in sel))
    a = _alpha_in_contact_deg(fig11)
    p = fig11["p_max_dyn"].values[fig11["in_contact"].values == 1]
    above, below = p[a > 90.0], p[a <= 90.0]
    p_above = float(above.mean()) if above.size else math.nan
    p_below = float(below.mean()) if below.size else math.nan
    if above.size and below.size:
        greater = part(p_above > p_below)
    else:
        greater = part(None, f"no contact sample with alpha {'> 90' if not above.size else '<= 90'} deg")
    parts = {"about 1 %": about, "greater above 90 deg": greater}
    shares = ", ".join(f"{share[i]:.2f} % in [{lo[i]:g}, {hi[i]:g}] deg" for i in sel)
    text = (f"{shares} (about 1 %: {band[0]:g}-{band[1]:g} %); mean P_max alpha > 90: {_fmt(1e-6 * p_above, 4)} "
            f"MPa ({100 * above.size / max(a.size, 1):.1f} % of the contact), alpha <= 90: {_fmt(1e-6 * p_below, 4)} MPa"
            + _parts_text(parts))
    return _result("C10", s90, text, combine(parts), bin_deg=(float(lo[k]), float(hi[k])),
                   share_pct=s90, shares_pct=[float(share[i]) for i in sel], band_pct=band,
                   mean_p_above_MPa=1e-6 * p_above, mean_p_below_MPa=1e-6 * p_below,
                   about=about["status"] == HELD, greater=greater["status"] == HELD, parts=parts,
                   part_status=_statuses(parts))


# ---- C11 --------------------------------------------------------------------------------
def _friction_pair_problem(high, low) -> str | None:
    why = _missing(high_friction_case=high, low_friction_case=low)
    if why:
        return why
    fh, fl = case_from_dataset(high).friction.dynamic, case_from_dataset(low).friction.dynamic
    if not fh > fl:
        return f"the high-friction case ({_name(high)}, c_d {fh:g}) does not have more friction than the low one " \
               f"({_name(low)}, c_d {fl:g})"
    return None


def moment_load_correlation(ds: xr.Dataset) -> float:
    """Pearson correlation of |M| (centred :data:`OSC_WINDOW_S` moving average) with the ISO
    load f_y over the contact samples after sitting (half a window cut at each end)."""
    ts = seat_time(ds)
    if not math.isfinite(ts):
        return math.nan
    t = ds["time"].values
    k = window_samples(t, OSC_WINDOW_S)
    m = moving_average(np.abs(ds["moment"].values), k)
    sel = np.zeros(t.size, bool)
    sel[k // 2:t.size - k // 2] = True
    sel &= (t >= ts) & (ds["in_contact"].values == 1)
    if sel.sum() < 3:
        return math.nan
    f = ds["f_y"].values[sel]
    m = m[sel]
    if np.std(f) == 0 or np.std(m) == 0:
        return math.nan
    return float(np.corrcoef(m, f)[0, 1])


def claim_c11(high: xr.Dataset | None, low: xr.Dataset | None) -> ClaimResult:
    """C11: the moment is linear in friction (1000x less friction, about 1000x less moment),
    it follows the external force, and the pressure is not notably affected (Fig. 12).

    Number: the ratio of the cycle-mean |M| (high / low) over the friction ratio
    (:func:`friction_scaling`).  Checks: (a) that number within a factor
    :data:`C11_SCALE_FACTOR` (1.5) of 1; (b) :func:`moment_load_correlation` of the high
    friction case >= :data:`C11_MIN_CORRELATION` (0.9); (c) cycle-mean P_max changes by less
    than :data:`C11_MAX_P_CHANGE` (1 %); (b) is not evaluable when the correlation is undefined
    (no contact after sitting, or |M| or f_y constant).  Combined with :func:`combine`.  The
    friction part |M - I theta''| and its share over the inertial part are
    reported too.
    """
    why = _friction_pair_problem(high, low) or _short_of_cycle({"high friction": high, "low friction": low})
    if why:
        return _not_evaluated("C11", why)
    r = friction_scaling(high, low)
    scale = r["moment_ratio"] / r["friction_ratio"]
    linear = abs(math.log(scale)) <= math.log(C11_SCALE_FACTOR) if scale > 0 and math.isfinite(scale) else False
    corr = moment_load_correlation(high)
    corr_low = moment_load_correlation(low)
    dp = r["p_max_ratio"] - 1.0
    parts = {"linear": part(linear),
             "follows the load": part(corr >= C11_MIN_CORRELATION) if math.isfinite(corr) else part(
                 None, "no correlation: no contact after sitting, or |M| or f_y constant there"),
             "pressure barely affected": part(abs(dp) < C11_MAX_P_CHANGE)}
    follows = parts["follows the load"]["status"] == HELD
    barely = parts["pressure barely affected"]["status"] == HELD
    h = r["high"]
    dominance = (h["mean_abs_friction_moment_N_m"] / h["mean_abs_inertial_moment_N_m"]
                 if h["mean_abs_inertial_moment_N_m"] > 0 else math.inf)
    text = (f"friction ratio {r['friction_ratio']:.4g}, |M| ratio {r['moment_ratio']:.4g} (x{scale:.3g} of it; "
            f"friction part {r['friction_moment_ratio']:.4g}); corr(|M|, f_y) {_fmt(corr)} (low friction "
            f"{_fmt(corr_low)}); |R_j mu F_n| / |I theta''| {_fmt(dominance)}; P_max {100 * dp:+.3f} %"
            + _parts_text(parts))
    return _result("C11", scale, text, combine(parts), scaling=r, linear=linear,
                   correlation=corr, correlation_low=corr_low, follows=follows, p_change=dp, barely=barely,
                   friction_over_inertia=dominance, parts=parts, part_status=_statuses(parts))


# ---- C12 --------------------------------------------------------------------------------
def claim_c12(high: xr.Dataset | None, low: xr.Dataset | None) -> ClaimResult:
    """C12: with the higher friction the ball sits sooner; lower friction gives more impacts
    and rebounds at the start (Figs. 12a-b).

    Number: seat time (:func:`seat_time`) of the low-friction case minus that of the high
    one [s].  Supported if the low-friction case has more impacts before sitting AND sits
    later; partly if one of the two; contradicted if neither.
    """
    why = _friction_pair_problem(high, low)
    if why:
        return _not_evaluated("C12", why)
    h, lo = start_summary(high), start_summary(low)
    for r in (h, lo):
        if not math.isfinite(r["seat_time_s"]):
            return _not_evaluated("C12", f"case {r['case']} does not sit on the cup within its span")
    more = lo["impacts_before_seat"] > h["impacts_before_seat"]
    later = lo["seat_time_s"] > h["seat_time_s"]
    settled = {"high": settle_time(high), "low": settle_time(low)}
    text = (f"impacts before sitting: low {lo['impacts_before_seat']} ({lo['rebounds_before_seat']} rebounds), "
            f"high {h['impacts_before_seat']} ({h['rebounds_before_seat']} rebounds); sits at low "
            f"{_ms(lo['seat_time_s'])}, high {_ms(h['seat_time_s'])} (F_n within 10 % of the load from low "
            f"{_ms(settled['low'])}, high {_ms(settled['high'])})")
    parts = {"more impacts": part(more), "sits later": part(later)}
    return _result("C12", lo["seat_time_s"] - h["seat_time_s"], text, combine(parts), high=h, low=lo,
                   more_impacts=more, later=later, settle_time_s=settled, parts=parts, part_status=_statuses(parts))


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
