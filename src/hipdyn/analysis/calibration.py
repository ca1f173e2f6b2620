"""Calibration of the Stribeck velocity v0 and decay xi (Eq. 20) on Table 2's P_dyn / P_qs.

The article states neither v0 nor xi (docs/model.md, section 9).  Table 2 gives, for six
(R_b, c) pairs, P_max dynamic and quasi-static at t = 0.11 s; their ratio is 0.9956-0.9961
in every row.  This module holds the fitting only, on numbers handed to it (no simulation):

* :func:`published_ratios` and :func:`rounding_floor`: the published ratios and the misfit a
  perfect model would still show because the table prints pressures to 0.01 MPa;
* :func:`misfit`: sum over the rows of (ratio_ours - ratio_published)^2 [-];
* :func:`grid_minimum`: the least-squares point of a misfit grid over (v0, xi);
* :func:`profiles`: the misfit profiles, min over xi for each v0 and min over v0 for each xi;
* :func:`valley`: the grid points whose misfit is within a stated tolerance of the minimum,
  connected to it, and their extent in decades of v0 and xi;
* :func:`refine`: scipy.optimize from a grid point, on log10 v0 and log10 xi.

Grids are log-spaced: distances and extents are measured in decades (log10).  A grid point
whose simulation failed carries a NaN misfit; it is never a minimum and never in a valley.
Bad input is refused with a one-line :class:`CalibrationError` naming the argument and value.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np


class CalibrationError(ValueError):
    """Invalid input to a calibration function (one line: the argument, its value, the rule)."""


def _short(values) -> str:
    a = np.asarray(values, dtype=float).ravel()
    text = np.array2string(a[:6], precision=4, separator=", ")
    return text if a.size <= 6 else text[:-1] + f", ... ({a.size} values)]"


def check_grid(name: str, values) -> np.ndarray:
    """``values`` as a 1-D float array of positive, finite, strictly increasing grid values;
    else :class:`CalibrationError` naming ``name``."""
    try:
        a = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise CalibrationError(f"{name}: {values!r} is not a list of numbers") from None
    if a.ndim != 1 or a.size == 0:
        raise CalibrationError(f"{name}: {values!r} must be a non-empty 1-D list of values")
    if not np.all(np.isfinite(a)):
        raise CalibrationError(f"{name}: {_short(a)} holds a non-finite value")
    if np.any(a <= 0):
        raise CalibrationError(f"{name}: {_short(a)} must be > 0 (the grid is in log10)")
    if np.any(np.diff(a) <= 0):
        raise CalibrationError(f"{name}: {_short(a)} must be strictly increasing")
    return a


def published_ratios(table2_rows: list) -> np.ndarray:
    """P_max dynamic / quasi-static of each Table 2 row, ``p_dyn_MPa / p_qs_MPa`` [-]."""
    if not table2_rows:
        raise CalibrationError(f"table2_rows: {table2_rows!r} must hold at least one row")
    out = []
    for i, row in enumerate(table2_rows):
        p_d, p_q = float(row["p_dyn_MPa"]), float(row["p_qs_MPa"])
        if not (math.isfinite(p_d) and math.isfinite(p_q) and p_d > 0 and p_q > 0):
            raise CalibrationError(f"table2_rows[{i}]: p_dyn_MPa, p_qs_MPa = {p_d!r}, {p_q!r} must be finite and > 0")
        out.append(p_d / p_q)
    return np.array(out)


def rounding_floor(table2_rows: list, resolution_MPa: float = 0.01) -> float:
    """Expected misfit [-] of a model that reproduced the article's pressures exactly, from
    the table's printing alone: each pressure carries a rounding error uniform over
    +-resolution/2 (variance resolution^2 / 12), so the ratio P_d / P_q has the variance
    (P_d / P_q)^2 (1 / P_d^2 + 1 / P_q^2) resolution^2 / 12; summed over the rows."""
    if not resolution_MPa > 0:
        raise CalibrationError(f"resolution_MPa: {resolution_MPa!r} must be > 0")
    ratio = published_ratios(table2_rows)
    p_d = np.array([float(r["p_dyn_MPa"]) for r in table2_rows])
    p_q = np.array([float(r["p_qs_MPa"]) for r in table2_rows])
    return float(np.sum(ratio**2 * (1 / p_d**2 + 1 / p_q**2) * resolution_MPa**2 / 12.0))


def misfit(ratios, published) -> np.ndarray:
    """Sum over the last axis (the Table 2 rows) of (ratios - published)^2 [-].

    ``ratios`` may hold NaN (a failed run): the misfit of that point is NaN.  ``published``
    must be finite, one value per row.
    """
    pub = np.asarray(published, dtype=float)
    if pub.ndim != 1 or pub.size == 0 or not np.all(np.isfinite(pub)):
        raise CalibrationError(f"published: {_short(pub)} must be a non-empty list of finite ratios")
    r = np.asarray(ratios, dtype=float)
    if r.ndim == 0 or r.shape[-1] != pub.size:
        raise CalibrationError(f"ratios: shape {r.shape} must end with the {pub.size} rows of published")
    return np.sum((r - pub) ** 2, axis=-1)


def _check_surface(v0, xi, surface) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    v0 = check_grid("v0_values", v0)
    xi = check_grid("xi_values", xi)
    s = np.asarray(surface, dtype=float)
    if s.shape != (v0.size, xi.size):
        raise CalibrationError(f"misfit: shape {s.shape} must be (len(v0_values), len(xi_values)) = {(v0.size, xi.size)}")
    if not np.any(np.isfinite(s)):
        raise CalibrationError(f"misfit: all {s.size} values are NaN or infinite (every run failed?)")
    if np.nanmin(s) < 0:
        raise CalibrationError(f"misfit: {np.nanmin(s)!r} is negative; a sum of squares is >= 0")
    return v0, xi, np.where(np.isfinite(s), s, np.nan)


def grid_minimum(v0_values, xi_values, surface) -> dict:
    """The grid point of least misfit.

    Parameters
    ----------
    v0_values, xi_values : array (n,), (m,)
        The grid [m s-1], [s m-1].
    surface : array (n, m)
        Misfit [-] at each (v0, xi); NaN where the run failed.

    Returns
    -------
    dict with ``i``, ``j`` (indices), ``v0`` [m s-1], ``xi`` [s m-1], ``misfit`` [-].
    """
    v0, xi, s = _check_surface(v0_values, xi_values, surface)
    i, j = np.unravel_index(int(np.nanargmin(s)), s.shape)
    return {"i": int(i), "j": int(j), "v0": float(v0[i]), "xi": float(xi[j]), "misfit": float(s[i, j])}


def profiles(v0_values, xi_values, surface) -> dict:
    """Misfit profiles [-]: ``v0`` the minimum over xi at each v0 (n values), ``xi`` the
    minimum over v0 at each xi (m values), and the argmins ``best_xi_for_v0`` [s m-1],
    ``best_v0_for_xi`` [m s-1].  A row or column with no finished run gives NaN."""
    v0, xi, s = _check_surface(v0_values, xi_values, surface)
    finite = np.isfinite(s)
    big = np.where(finite, s, np.inf)
    p_v0 = np.where(finite.any(axis=1), big.min(axis=1), np.nan)
    p_xi = np.where(finite.any(axis=0), big.min(axis=0), np.nan)
    best_xi = np.where(finite.any(axis=1), xi[np.argmin(big, axis=1)], np.nan)
    best_v0 = np.where(finite.any(axis=0), v0[np.argmin(big, axis=0)], np.nan)
    return {"v0": p_v0, "xi": p_xi, "best_xi_for_v0": best_xi, "best_v0_for_xi": best_v0}


def valley(v0_values, xi_values, surface, factor: float = 2.0, floor: float = 0.0, min_decades: float = 1.0) -> dict:
    """The grid points within a tolerance of the least misfit, connected to it.

    A point belongs when its misfit is at most ``threshold = s_min + max((factor - 1) s_min,
    floor)``: within ``factor`` times the minimum, or within ``floor`` (a noise floor, such as
    :func:`rounding_floor`) of it, whichever is wider.  Only the points connected to the
    minimum through such points count (8-neighbours on the grid, so that a valley oblique to
    the grid, such as one along constant v0 xi, is one set).  The set is a *valley* when
    it spans more than ``min_decades`` decades in v0 or in xi: the data then fix a curve or a
    region, not a point.

    Returns
    -------
    dict with ``mask`` (bool (n, m)), ``threshold`` [-], ``v0_range`` and ``xi_range``
    ((lowest, highest) of the member points), ``v0_decades``, ``xi_decades``
    (log10 highest / lowest), ``is_valley`` (bool) and ``size`` (member points).
    """
    if not (math.isfinite(factor) and factor >= 1.0):
        raise CalibrationError(f"factor: {factor!r} must be a finite number >= 1")
    if not (math.isfinite(floor) and floor >= 0.0):
        raise CalibrationError(f"floor: {floor!r} must be a finite number >= 0")
    if not (math.isfinite(min_decades) and min_decades >= 0.0):
        raise CalibrationError(f"min_decades: {min_decades!r} must be a finite number >= 0")
    v0, xi, s = _check_surface(v0_values, xi_values, surface)
    best = grid_minimum(v0, xi, s)
    s_min = best["misfit"]
    threshold = s_min + max((factor - 1.0) * s_min, floor)
    within = np.isfinite(s) & (s <= threshold)
    mask = np.zeros_like(within)
    stack = [(best["i"], best["j"])]
    mask[best["i"], best["j"]] = True
    while stack:
        i, j = stack.pop()
        for a, b in ((i + di, j + dj) for di in (-1, 0, 1) for dj in (-1, 0, 1)):
            if 0 <= a < s.shape[0] and 0 <= b < s.shape[1] and within[a, b] and not mask[a, b]:
                mask[a, b] = True
                stack.append((a, b))
    rows, cols = np.nonzero(mask)
    v_lo, v_hi = float(v0[rows.min()]), float(v0[rows.max()])
    x_lo, x_hi = float(xi[cols.min()]), float(xi[cols.max()])
    v_dec, x_dec = math.log10(v_hi / v_lo), math.log10(x_hi / x_lo)
    return {
        "mask": mask, "threshold": float(threshold), "v0_range": (v_lo, v_hi), "xi_range": (x_lo, x_hi),
        "v0_decades": v_dec, "xi_decades": x_dec, "is_valley": bool(v_dec > min_decades or x_dec > min_decades),
        "size": int(mask.sum()),
    }


def refine(objective: Callable[[float, float], float], v0_start: float, xi_start: float,
           v0_bounds: tuple[float, float], xi_bounds: tuple[float, float], step_decades: tuple[float, float] = (0.5, 0.5),
           method: str = "Nelder-Mead", max_evaluations: int = 40, xatol_decades: float = 0.02,
           fatol: float = 0.0, fit_xi: bool = True) -> dict:
    """Minimise ``objective(v0, xi)`` [-] from (v0_start, xi_start) with scipy.optimize, on
    log10 v0 and log10 xi inside the bounds.

    Parameters
    ----------
    objective : callable (v0 [m s-1], xi [s m-1]) -> misfit [-]
        NaN or inf (a failed run) is taken as +inf: the optimiser moves away from it.
    v0_start, xi_start : float
        The starting point, usually :func:`grid_minimum`'s.
    v0_bounds, xi_bounds : (float, float)
        Lowest and highest v0 [m s-1] and xi [s m-1] (usually the grid's ends).
    step_decades : (float, float)
        Size of the initial simplex along log10 v0 and log10 xi [decades] (Nelder-Mead), or
        nothing for L-BFGS-B (finite differences of 1e-3 decades).
    method : ``"Nelder-Mead"`` or ``"L-BFGS-B"``
    max_evaluations : int
        Budget of objective calls.
    xatol_decades, fatol : float
        Nelder-Mead's stopping tolerances on the simplex (decades) and on the misfit [-].
    fit_xi : bool
        False: xi stays at ``xi_start`` and only v0 is fitted (a friction law without xi).

    Returns
    -------
    dict with ``v0``, ``xi``, ``misfit``, ``evaluations`` (list of (v0, xi, misfit) in call
    order), ``message``, ``success``.
    """
    if method not in ("Nelder-Mead", "L-BFGS-B"):
        raise CalibrationError(f"method: {method!r} must be 'Nelder-Mead' or 'L-BFGS-B'")
    if not (isinstance(max_evaluations, (int, np.integer)) and max_evaluations >= 1):
        raise CalibrationError(f"max_evaluations: {max_evaluations!r} must be an integer >= 1")
    for name, value in (("v0_start", v0_start), ("xi_start", xi_start)):
        if not (math.isfinite(value) and value > 0):
            raise CalibrationError(f"{name}: {value!r} must be finite and > 0")
    lo = np.log10(check_grid("v0_bounds", v0_bounds)[[0, -1]])
    xlo = np.log10(check_grid("xi_bounds", xi_bounds)[[0, -1]])
    from scipy import optimize

    history = []

    def f(p):
        v0 = 10.0 ** float(p[0])
        xi = 10.0 ** float(p[1]) if fit_xi else float(xi_start)
        value = float(objective(v0, xi))
        history.append((v0, xi, value))
        return value if math.isfinite(value) else math.inf

    x0 = [math.log10(v0_start)] + ([math.log10(xi_start)] if fit_xi else [])
    x0 = np.clip(x0, [lo[0]] + ([xlo[0]] if fit_xi else []), [lo[1]] + ([xlo[1]] if fit_xi else []))
    bounds = [tuple(lo)] + ([tuple(xlo)] if fit_xi else [])
    if method == "Nelder-Mead":
        simplex = [x0.copy()]
        for k, step in enumerate(step_decades[: len(x0)]):
            vertex = x0.copy()
            # step inwards when the start sits on the upper bound
            vertex[k] = x0[k] + step if x0[k] + step <= bounds[k][1] else x0[k] - step
            simplex.append(vertex)
        res = optimize.minimize(f, x0, method="Nelder-Mead", bounds=bounds,
                                options={"initial_simplex": np.array(simplex), "maxfev": int(max_evaluations),
                                         "xatol": float(xatol_decades), "fatol": float(fatol)})
    else:
        res = optimize.minimize(f, x0, method="L-BFGS-B", bounds=bounds,
                                options={"maxfun": int(max_evaluations), "eps": 1e-3})
    finite = [h for h in history if math.isfinite(h[2])]
    v0, xi, value = min(finite, key=lambda h: h[2]) if finite else (math.nan, math.nan, math.nan)
    return {"v0": v0, "xi": xi, "misfit": value, "evaluations": history, "message": str(res.message),
            "success": bool(res.success)}
