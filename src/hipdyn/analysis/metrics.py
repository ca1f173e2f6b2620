"""The measurements behind the article's claims: numbers read from one or two case datasets.

Every function reads case datasets of :mod:`hipdyn.io.case_dataset` (SI units) and returns
plain numbers in the units named in the keys (``_MPa``, ``_N_m``, ``_s``, ``_ms``, ...);
none of them judges a claim (the thresholds and verdicts are in :mod:`hipdyn.analysis.claims`).

* one case: :func:`case_name`, :func:`span_s`, :func:`cycle_period_s`, :func:`cycle_phase_s`;
* the load and the cycle means: :func:`quasi_static_normal_force`, :func:`cycle_means`;
* impacts and contacts: :func:`seat_time` (the ball sits on the cup: in contact for
  :data:`SEAT_HOLD_S`), :func:`settle_time` (F_n near the load), :func:`first_force_rise`,
  :func:`contact_rises`, :func:`impact_summary`, :func:`start_summary`,
  :func:`tangential_impact_velocity`;
* the vibration: :func:`oscillation` (detrended amplitude and frequency, :data:`OSC_WINDOW_S`),
  :func:`oscillation_after_seat`;
* the trajectory: :func:`alpha_in_contact_deg`, :func:`alpha_arc`;
* the moment: :func:`friction_ratios` (two friction levels), :func:`moment_load_correlation`.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..config import case_from_dataset
from .timeseries import TREND_WINDOW_S, contacts, moving_average, time_average, window_samples

#: "sits on the cup": in contact without a break for at least 10 ms (1 % of the cycle),
#: long against one bounce (a contact of tens of microseconds, flights of milliseconds)
SEAT_HOLD_S = 0.01
#: centred moving average that separates the vibration from the walking cycle's trend
#: (:data:`hipdyn.analysis.timeseries.TREND_WINDOW_S`, 5 ms)
OSC_WINDOW_S = TREND_WINDOW_S


# ---------------------------------------------------------------------------------------
# one case: its name, span and walking cycle
# ---------------------------------------------------------------------------------------
def case_name(ds: xr.Dataset, default: str = "") -> str:
    """The case name of a dataset (its ``case`` attribute), ``default`` without one."""
    return str(ds.attrs.get("case", default))


def span_s(ds: xr.Dataset) -> float:
    """Time from the first to the last sample [s] (0 without samples)."""
    t = ds["time"].values
    return float(t[-1] - t[0]) if t.size else 0.0


def cycle_period_s(ds: xr.Dataset) -> float:
    """The walking cycle's period [s] of the case the dataset records."""
    return float(case_from_dataset(ds).cycle.period)


def cycle_phase_s(ds: xr.Dataset) -> np.ndarray:
    """Time into the walking cycle [s] of every sample."""
    return np.mod(ds["time"].values, cycle_period_s(ds))


# ---------------------------------------------------------------------------------------
# the load, the cycle means
# ---------------------------------------------------------------------------------------
def quasi_static_normal_force(ds: xr.Dataset, case=None) -> np.ndarray:
    """Normal component of the external load, F_qs = f_x cos(alpha) + (f_y - m g) sin(alpha)
    [N] (the force of Eqs. 27-28), on the dataset's samples."""
    case = case or case_from_dataset(ds)
    weight = case.mass * case.gravity
    return (ds["f_y"].values - weight) * np.sin(ds["alpha"].values)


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


# ---------------------------------------------------------------------------------------
# impacts, contacts, sitting and settling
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
    """Impacts, contact durations, force rise and settling of one case.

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
        "case": case_name(ds),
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


# ---------------------------------------------------------------------------------------
# the friction-induced oscillation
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


# ---------------------------------------------------------------------------------------
# the trajectory: alpha in contact
# ---------------------------------------------------------------------------------------
def alpha_in_contact_deg(ds: xr.Dataset, t_from: float | None = None, t_to: float | None = None) -> np.ndarray:
    """alpha [deg] at the contact samples with ``t_from <= t < t_to`` (None: no bound)."""
    t = ds["time"].values
    sel = ds["in_contact"].values == 1
    if t_from is not None:
        sel &= t >= t_from
    if t_to is not None:
        sel &= t < t_to
    return np.degrees(ds["alpha"].values[sel])


def alpha_arc(a: np.ndarray) -> tuple:
    """(min, max, range) [deg] of alpha samples, NaN without any."""
    if a.size == 0:
        return (math.nan, math.nan, math.nan)
    return (float(a.min()), float(a.max()), float(a.max() - a.min()))


# ---------------------------------------------------------------------------------------
# two friction levels
# ---------------------------------------------------------------------------------------
def friction_ratios(high: xr.Dataset, low: xr.Dataset) -> dict:
    """Ratios (high friction / low friction) of the dynamic friction coefficient, of the
    cycle-average |M| (Eq. 29), of its friction part |R_j mu F_n| = |M - I theta''|, and of
    the cycle-average P_max, with the means of each level under ``high`` and ``low``.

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
    return out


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
