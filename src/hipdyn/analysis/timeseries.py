"""Helpers on the time series of a case dataset: time averages, spreads, contact intervals,
and the centred moving average that separates the vibration from the walking cycle's trend."""

from __future__ import annotations

import numpy as np
import xarray as xr


#: window of the centred moving average that separates the vibration from the walking
#: cycle's trend [s] (5 ms: shorter than the load's rise, 110 ms, longer than a stick-slip
#: period, < 1 ms); the claims and the spectra use it
TREND_WINDOW_S = 0.005


def window_samples(t: np.ndarray, window_s: float) -> int:
    """The odd number of samples, at least 3, of a window of ``window_s`` [s] on the uniform
    grid ``t``."""
    dt = float(np.median(np.diff(t)))
    return max(3, int(round(window_s / dt)) | 1)


def moving_average(y: np.ndarray, k: int) -> np.ndarray:
    """Centred moving average of ``y`` over an odd number ``k`` of samples (zero-padded at
    the ends, as ``np.convolve(y, np.ones(k) / k, mode="same")``); for a series shorter than
    the window, its mean.

    Running sums instead of the convolution (O(n) instead of O(n k); benchmarks/RESULTS.md
    gives the time per study point).  The sums run over the deviations from
    the series' mean, so that their rounding error scales with the deviations, not with the
    mean: the result agrees with the convolution to about 1e-15 of max |y| (tested).
    """
    y = np.asarray(y, dtype=float)
    n = y.size
    if n < k:
        return np.full_like(y, y.mean() if n else 0.0)
    if k % 2 != 1:
        raise ValueError(f"moving_average: the window k = {k} must be odd")
    mean = y.mean()
    c = np.empty(n + 1)
    c[0] = 0.0
    np.cumsum(y - mean, out=c[1:])
    h = k // 2
    # sample i averages y[lo:hi], lo = max(i - h, 0), hi = min(i + h + 1, n): c[hi] - c[lo]
    # plus the mean times hi - lo; the window is whole from i = h to n - h - 1
    out = np.empty(n)
    np.subtract(c[k:], c[: n + 1 - k], out=out[h: n - h])
    out[h: n - h] += k * mean
    head = np.arange(h + 1, k)  # the spans [0, i + h + 1) of the first h samples
    out[:h] = c[head] + head * mean
    tail = np.arange(n - k + 1, n - h)  # the spans [i - h, n) of the last h samples
    out[n - h:] = c[n] - c[tail] + (n - tail) * mean
    out /= k
    return out


def time_average(ds: xr.Dataset, values) -> float:
    """Time average of ``values`` (sampled on ``ds.time``) over the span, trapezoidal."""
    t = ds["time"].values
    v = np.asarray(values, dtype=float)
    span = t[-1] - t[0]
    if span <= 0:
        raise ValueError("time_average: the dataset spans no time")
    return float(np.trapezoid(v, t) / span)


def relative_spread(values) -> float:
    """(max - min) / |mean| of a sequence [-]."""
    v = np.asarray(list(values), dtype=float)
    return float((v.max() - v.min()) / abs(v.mean()))


def contacts(ds: xr.Dataset) -> list[dict]:
    """Contact intervals from the event log: start, end and duration [s] of each contact.

    A contact still open at the end of the span ends there (``open`` True).  A case that
    starts in contact (no impact event first) is not handled: the model starts in free
    flight.
    """
    t_end = float(ds["time"].values[-1])
    times = ds["event_time"].values
    kinds = ds["event_kind"].values
    out = []
    start = None
    for t, k in zip(times, kinds):
        if k == 1:
            start = float(t)
        elif k == -1 and start is not None:
            out.append({"start_s": start, "end_s": float(t), "duration_s": float(t) - start, "open": False})
            start = None
    if start is not None:
        out.append({"start_s": start, "end_s": t_end, "duration_s": t_end - start, "open": True})
    return out
