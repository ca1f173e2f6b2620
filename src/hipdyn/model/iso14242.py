"""ISO 14242-1 walking-cycle inputs: axial load and flexion/extension as functions of time.

The standard's tables are not public; the article (Figs. 6-7) shows Paul's double-peak
load curve with 3 kN peaks and a cosine-like flexion/extension between +25 deg at heel
strike and -18 deg at mid-cycle.  Our definitions (``docs/model.md``, section on the walking cycle):

* load f_y(t): a periodic, monotone piecewise-cubic Hermite interpolant (PCHIP) through
  control points given in configuration.  PCHIP keeps every control value a local
  extremum where the data have one, so the peaks are exactly the configured values and the
  load never leaves the range of the control values (never negative); the interpolant is
  checked against that range all the same (:func:`hipdyn.model.interpolation.overshoot`);
* flexion theta(t) = theta_m + theta_a cos(2 pi t / T); omega and theta'' analytically.

All functions take time in s and return SI values (N, rad, rad s-1, rad s-2).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np

from .interpolation import OVERSHOOT_RELATIVE, overshoot

#: the interpolated load may leave the control values' range by OVERSHOOT_RELATIVE of it plus this [N]
LOAD_OVERSHOOT_FLOOR_N = 1.0


class CycleError(ValueError):
    """Invalid walking-cycle control points."""


def _pchip_edge(h0, h1, m0, m1):
    """End slope of PCHIP: the one-sided three-point estimate, kept shape-preserving
    (``scipy.interpolate.PchipInterpolator._edge_case``; Moler, pchiptx.m)."""
    d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(d) != np.sign(m0):
        return 0.0
    if np.sign(m0) != np.sign(m1) and abs(d) > 3.0 * abs(m0):
        return 3.0 * m0
    return d


def pchip_coefficients(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Piecewise-cubic coefficients, shape (4, n - 1), highest power first, of the PCHIP
    interpolant (Fritsch and Butland 1984) through the points (x, y), x strictly increasing.

    The arithmetic of ``scipy.interpolate.PchipInterpolator(x, y).c``, operation for
    operation, so the numbers are the same to the last bit (tests/test_iso14242.py checks
    it against scipy): the slopes d_k are 0 where the secant slopes m_{k-1}, m_k change
    sign or vanish, else the weighted harmonic mean (w1 + w2) / (w1 / m_{k-1} + w2 / m_k)
    with w1 = 2 h_k + h_{k-1}, w2 = h_k + 2 h_{k-1}; then the cubic Hermite pieces.  Here
    so that loading a configuration does not import scipy.interpolate (0.6 s per process).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    hk = x[1:] - x[:-1]
    mk = (y[1:] - y[:-1]) / hk
    dk = np.zeros_like(y)
    if y.size == 2:  # linear
        dk[:] = mk[0]
    else:
        smk = np.sign(mk)
        condition = (smk[1:] != smk[:-1]) | (mk[1:] == 0) | (mk[:-1] == 0)
        w1 = 2 * hk[1:] + hk[:-1]
        w2 = hk[1:] + 2 * hk[:-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            whmean = (w1 / mk[:-1] + w2 / mk[1:]) / (w1 + w2)
        inner = dk[1:-1]
        inner[~condition] = 1.0 / whmean[~condition]
        dk[0] = _pchip_edge(hk[0], hk[1], mk[0], mk[1])
        dk[-1] = _pchip_edge(hk[-1], hk[-2], mk[-1], mk[-2])
    # CubicHermiteSpline(x, y, dk)
    dx = np.diff(x)
    slope = np.diff(y) / dx
    t = (dk[:-1] + dk[1:] - 2 * slope) / dx
    return np.stack((t / dx, (slope - dk[:-1]) / dx - t, dk[:-1], y[:-1]))


def _periodic_pchip(times: np.ndarray, values: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoints and coefficients (4, n) of the PCHIP through (times, values) extended by
    one period on each side, so that value and slope match across t = 0 and t = period."""
    t_ext = np.concatenate([times - period, times, times + period])
    v_ext = np.concatenate([values, values, values])
    return t_ext, pchip_coefficients(t_ext, v_ext)


@dataclass(frozen=True)
class WalkingCycle:
    """One ISO 14242-1 walking cycle.

    Parameters
    ----------
    period : float
        Cycle period T [s].
    load_times : tuple of float
        Control-point times in [0, T), strictly increasing [s].  A last point at t = T is
        accepted only if its force equals the first one (periodicity), and is dropped.
    load_forces : tuple of float
        Axial load at the control points [N], non-negative.
    flexion_mean : float
        theta_m [rad].
    flexion_amplitude : float
        theta_a [rad].
    load_scale : float
        Factor applied to every load value [-].
    """

    period: float
    load_times: tuple
    load_forces: tuple
    flexion_mean: float
    flexion_amplitude: float
    load_scale: float = 1.0
    _breaks: tuple = field(init=False, repr=False, compare=False)
    _coefs: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        t = np.asarray(self.load_times, dtype=float)
        f = np.asarray(self.load_forces, dtype=float) * self.load_scale
        if not self.period > 0:
            raise CycleError(f"iso14242.period_s: {self.period!r} must be > 0")
        if t.ndim != 1 or t.shape != f.shape or t.size < 2:
            raise CycleError(
                f"iso14242.load_time_s / load_force_N: need two or more points of equal "
                f"count, got {t.size} and {f.size}"
            )
        if not np.all(np.isfinite(t)) or not np.all(np.isfinite(f)):
            raise CycleError(f"iso14242.load_time_s / load_force_N: non-finite value in {t.tolist()} / {f.tolist()}")
        if np.any(np.diff(t) <= 0):
            raise CycleError(f"iso14242.load_time_s: {t.tolist()} must be strictly increasing")
        if t[0] < 0 or t[-1] > self.period:
            raise CycleError(f"iso14242.load_time_s: {t.tolist()} must lie in [0, period_s = {self.period}]")
        if t[-1] == self.period:
            if f[-1] != f[0]:
                raise CycleError(
                    f"iso14242.load_force_N: the point at t = period ({f[-1]} N) must equal the "
                    f"point at t = 0 ({f[0]} N) for a periodic load"
                )
            t, f = t[:-1], f[:-1]
            if t[0] != 0.0:
                raise CycleError("iso14242.load_time_s: a point at t = period needs one at t = 0")
        if np.any(f < 0):
            raise CycleError(f"iso14242.load_force_N: {f.tolist()} must be >= 0 (the load only pushes)")
        x, c = _periodic_pchip(t, f, self.period)
        worst = overshoot(x, c.T, f, LOAD_OVERSHOOT_FLOOR_N)
        if worst is not None:
            value, at, lo, hi, tol = worst
            raise CycleError(
                f"iso14242.load_time_s / load_force_N: the load interpolated through {t.tolist()} s / {f.tolist()} N "
                f"reaches {value:.4g} N at t = {at % self.period:.6g} s, outside the control values' range "
                f"[{lo:g}, {hi:g}] N by more than {tol:.4g} N ({OVERSHOOT_RELATIVE:.0%} of the range + "
                f"{LOAD_OVERSHOOT_FLOOR_N:g} N)"
            )
        # keep plain tuples: evaluation by bisect + Horner is ~20x faster than PPoly.__call__
        object.__setattr__(self, "_breaks", tuple(x.tolist()))
        object.__setattr__(self, "_coefs", tuple(map(tuple, c.T.tolist())))

    # -- load ----------------------------------------------------------------------------
    @property
    def breaks(self) -> np.ndarray:
        """Breakpoints of the piecewise-cubic load [s] (covering [-T, 2T))."""
        return np.asarray(self._breaks)

    @property
    def coefficients(self) -> np.ndarray:
        """Cubic coefficients per piece, shape (n_pieces, 4), highest power first [N s-k]."""
        return np.asarray(self._coefs)

    def load(self, t: float) -> float:
        """Axial load f_y(t) [N] (article Fig. 6), pushing the head up into the cup."""
        tm = t % self.period
        b = self._breaks
        i = bisect.bisect_right(b, tm) - 1
        c0, c1, c2, c3 = self._coefs[i]
        d = tm - b[i]
        return ((c0 * d + c1) * d + c2) * d + c3

    def load_array(self, t) -> np.ndarray:
        """Vectorised :meth:`load` [N]."""
        tm = np.asarray(t, dtype=float)
        # t mod T is t itself (exactly) inside the first period: skip the division
        if not (tm.size and tm.min() >= 0.0 and tm.max() < self.period):
            tm = np.mod(tm, self.period)
        b = self.breaks
        i = np.searchsorted(b, tm, side="right") - 1
        # one np.take of the (4, pieces) columns: a third of the time of indexing (pieces, 4)
        c0, c1, c2, c3 = np.take(self.coefficients.T, i, axis=1)
        d = tm - np.take(b, i)
        return ((c0 * d + c1) * d + c2) * d + c3

    # -- flexion / extension -------------------------------------------------------------
    def theta(self, t):
        """Flexion/extension angle theta(t) [rad] (article Fig. 7a)."""
        w = 2.0 * math.pi / self.period
        return self.flexion_mean + self.flexion_amplitude * np.cos(w * np.asarray(t, dtype=float))

    def omega(self, t: float) -> float:
        """Angular velocity omega = d theta / dt [rad s-1] (article Fig. 7b); scalar."""
        w = 2.0 * math.pi / self.period
        return -self.flexion_amplitude * w * math.sin(w * t)

    def omega_array(self, t) -> np.ndarray:
        """Vectorised :meth:`omega` [rad s-1]."""
        w = 2.0 * math.pi / self.period
        return -self.flexion_amplitude * w * np.sin(w * np.asarray(t, dtype=float))

    def theta_ddot(self, t) -> np.ndarray:
        """Angular acceleration theta'' [rad s-2]."""
        w = 2.0 * math.pi / self.period
        return -self.flexion_amplitude * w * w * np.cos(w * np.asarray(t, dtype=float))
