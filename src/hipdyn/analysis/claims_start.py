"""The article's claims about the start of the cycle and the contact pressure, C1-C6
(Section 5.1, Figs. 8-9): one function each, which takes the Fig. 8 cases (or the cases the
claim names) and returns a :class:`~hipdyn.analysis.claims_rules.ClaimResult`.

Also the two tables with a simple verdict of their own: :func:`initial_condition_table`
(cycle means and their spread, the numbers of C1) and :func:`impact_comparison` (the case
with the fastest first impact against the others).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .claims_rules import (C1_PARTLY_SPREAD, C1_SUPPORTED_SPREAD, C2_MIN_REBOUNDS, C4_PARTLY_REL, C4_SUPPORTED_REL,
                           C5_GROWTH_RATIO, C5_PARTLY_REL, C5_SUPPORTED_REL, C6_PARTLY_SHARE, CONTRADICTED, FAILED,
                           HELD, NOT_EVALUATED, PARTLY, SHARP_RISE_S, SUPPORTED, SWING_START_S, ClaimResult,
                           _duration, _fmt, _missing, _ms, _nan_low, _not_evaluated, _parts_text, _result,
                           _short_of_cycle, _statuses, across_cases, combine, graded, part, verdict, with_principal)
from .metrics import (case_name, cycle_means, cycle_phase_s, impact_summary, oscillation_after_seat, seat_time, span_s,
                      start_summary)
from .timeseries import relative_spread


# ---- the per-case tables -------------------------------------------------------------
def initial_condition_table(datasets: dict, tolerance: float = 0.02) -> dict:
    """Claim 1: cycle means of each case and their relative spread across the cases.

    Its verdict is supported when both spreads are below ``tolerance`` (default 2 %);
    :func:`claim_c1` grades the larger spread with its own two thresholds.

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


def impact_comparison(datasets: dict, tol: float = 0.1, hold_s: float = 0.01) -> dict:
    """The case with the fastest first impact against the others.

    Its verdict is supported when the fastest impact has the sharpest force rise (highest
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
                                        f"(span {span_s(ds):.4g} s)")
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
        return _not_evaluated("C5", f"case {case_name(case_d)} ends at {float(case_d['time'].values[-1]):.4g} s, before "
                                    f"the end of the stance phase ({SWING_START_S:g} s)")
    whole = oscillation_after_seat(case_d)
    ts = whole["seat_time_s"]
    if not math.isfinite(whole["relative_amplitude"]):
        return _not_evaluated("C5", f"case {case_name(case_d)}: no oscillation measurable in contact after sitting")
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
        swing = cycle_phase_s(ds) >= SWING_START_S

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
