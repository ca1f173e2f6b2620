"""The range of a piecewise-cubic interpolant against the range of the samples it passes
through: the check of every interpolated input (the gait CSV's periodic cubic splines,
:mod:`hipdyn.model.gait`; the ISO 14242-1 load's PCHIP, :mod:`hipdyn.model.iso14242`).

Samples that pass their own checks can still make an interpolant swing far outside them (two
samples a microsecond apart give a cubic spline slopes of 1e9 per second and a swing to
1e6 N between its samples).  :func:`overshoot` evaluates every piece on a grid of
:data:`GRID` sub-intervals and reports the largest excursion beyond the samples' range;
the readers refuse one larger than ``OVERSHOOT_RELATIVE`` of that range plus a floor in the
channel's unit.
"""

from __future__ import annotations

import numpy as np

#: sub-intervals per piece of the grid an interpolant is evaluated on
GRID = 64
#: largest excursion beyond the samples' range, as a fraction of that range (peak to peak)
OVERSHOOT_RELATIVE = 0.10


def overshoot(breaks, coefficients, samples, floor: float):
    """The worst excursion of a piecewise cubic beyond the range of ``samples``.

    Parameters
    ----------
    breaks : array (n + 1,)
        Breakpoints [s].
    coefficients : array (n, 4)
        Per piece, the cubic's coefficients in ``d = t - breaks[i]``, highest power first.
    samples : array
        The values interpolated.
    floor : float
        Added to the allowance (in the samples' unit): a constant channel may still wobble
        by rounding.

    Returns
    -------
    None when every grid value lies within ``[min - tol, max + tol]``, with the tolerance
    ``tol = OVERSHOOT_RELATIVE * (max - min) + floor``; else ``(value, time, lo, hi, tol)``:
    the grid value furthest outside, where it is, the samples' range and the tolerance.
    """
    b = np.asarray(breaks, dtype=float)
    c = np.asarray(coefficients, dtype=float)
    v = np.asarray(samples, dtype=float)
    lo, hi = float(v.min()), float(v.max())
    tol = OVERSHOOT_RELATIVE * (hi - lo) + floor
    h = np.diff(b)
    d = h[:, None] * np.linspace(0.0, 1.0, GRID + 1)[None, :]  # (n, GRID + 1)
    y = ((c[:, 0:1] * d + c[:, 1:2]) * d + c[:, 2:3]) * d + c[:, 3:4]
    excess = np.maximum(y - hi, lo - y)
    k = int(np.argmax(excess))
    if not excess.flat[k] > tol:
        return None
    i, j = divmod(k, GRID + 1)
    return float(y[i, j]), float(b[i] + d[i, j]), lo, hi, tol
