"""A cup that wears (``docs/spatial.md``, section on the wearing cup): Archard's depth map of
a steady cycle, laid into the cup's surface every ``update_every`` cycles, with the contact
re-solved on the worn surface at each update.

Archard's law per cell, dh = k p |v_t| dt (:mod:`hipdyn.analysis.wear`), summed over the
steady cycle with the pressure of the elastic foundation on the current surface
(:class:`hipdyn.analysis.cup_contact.ElasticFoundation`, whose overlap takes the worn depth
D: delta = e.u + S - R_b - D), gives the map's increment per cycle dh_c [m] and its volume
dV = sum_c dh_c A_c [m3] (A_c = R_b^2 dOmega_c, the unworn cell's area: the map's volume, as
:func:`hipdyn.analysis.wear.map_volume`).  An update of N cycles adds N dh_c to the map and
moves the cup's surface of each cell from R_b + D to R_b + D' with

    ((R_b + D')^3 - (R_b + D)^3) / 3 dOmega_c = N dh_c A_c   [m3],

so that the mesh (the worn surface, radius R_b + D along each cell's direction) holds exactly
the map's volume: the volume between the unworn sphere and the worn surface,
sum_c ((R_b + D_c)^3 - R_b^3) / 3 dOmega_c (:func:`mesh_volume`), equals the map's sum_c h_c A_c.
(D' - D = N dh_c (R_b / (R_b + D))^2 to first order: a recession per unit of the current
surface; the two differ by 2 D / R_b, 0.5 % at 40 um in a 16 mm cup.)  The depth that the
contact model takes is the mesh's, D.

The same cycle (its load, direction and sliding speed) is repeated at every update: the
dynamics are not re-run on the worn cup, and the sliding speed of every cell is the contact
point's (as in the wear map).  Without the update the volume is the first cycle's times the
cycle count (the linear extrapolation of :func:`hipdyn.analysis.wear.run_wear`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .wear import CupGrid


class WornThroughError(ValueError):
    """The recession of the cup's surface reached the liner's thickness (the liner is worn
    through); the message names the depth, the thickness and the cycle count."""


def mesh_volume(grid: CupGrid, depth):
    """Volume between the unworn cup and the worn surface R_b + D [m3]:
    sum_c ((R_b + D_c)^3 - R_b^3) / 3 dOmega_c, dOmega_c = A_c / R_b^2 (module notes).

    Parameters
    ----------
    grid : CupGrid
    depth : array (n_polar, n_azimuth) or (n_cells,), the surface's recession D [m]
    """
    r_b = grid.cup_radius
    d = np.asarray(depth, dtype=float).reshape(grid.area.shape)
    omega = grid.area / r_b**2
    # (R + D)^3 - R^3 = D (3 R^2 + 3 R D + D^2), without the cancellation
    return float(np.sum(d * (3.0 * r_b * r_b + 3.0 * r_b * d + d * d) / 3.0 * omega))


def grow_surface(grid: CupGrid, depth, increment):
    """The recession D' [m] after the map's increment ``increment`` [m] (module notes):
    (R_b + D')^3 = (R_b + D)^3 + 3 R_b^2 dh, so that the mesh gains sum dh A exactly.

    Parameters
    ----------
    grid : CupGrid
    depth : array (n_polar, n_azimuth), the current recession D [m], >= 0
    increment : array (n_polar, n_azimuth), the map's depth increment dh [m], >= 0
    """
    r_b = grid.cup_radius
    d = np.asarray(depth, dtype=float)
    dh = np.asarray(increment, dtype=float)
    r = r_b + d
    # D' - D = r ((1 + 3 R^2 dh / r^3)^(1/3) - 1), by expm1/log1p to keep the small step exact
    x = 3.0 * r_b * r_b * dh / r**3
    return d + r * np.expm1(np.log1p(x) / 3.0)


@dataclass(frozen=True)
class WearHistory:
    """Volume of a wearing cup against cycles.

    Attributes
    ----------
    cycles : array (k + 1,)
        Cycle counts at the updates, from 0.
    volume : array (k + 1,)
        Worn volume with the geometry update [m3] (the map's, equal to the mesh's).
    volume_linear : array (k + 1,)
        The first cycle's volume times the cycle count [m3] (no update).
    volume_per_cycle : array (k,)
        The map's volume per cycle on the surface of each interval's start [m3].
    max_depth : array (k + 1,)
        Deepest recession of the surface [m].
    max_depth_linear : array (k + 1,)
        The first cycle's deepest map depth times the cycle count [m] (no update).
    depth : array (n_polar, n_azimuth)
        The final recession D [m].
    map_depth : array (n_polar, n_azimuth)
        The final map, sum of N dh [m].
    """

    cycles: np.ndarray
    volume: np.ndarray
    volume_linear: np.ndarray
    volume_per_cycle: np.ndarray
    max_depth: np.ndarray
    max_depth_linear: np.ndarray
    depth: np.ndarray
    map_depth: np.ndarray

    def linear_holds_until(self, rel=0.05, quantity="volume"):
        """The cycle count at which |X - X_linear| / X first reaches ``rel``, linearly
        interpolated between updates; None if it does not within the history.  X is the
        worn volume (``quantity="volume"``) or the deepest recession (``"max_depth"``)."""
        if quantity not in ("volume", "max_depth"):
            raise ValueError(f"linear_holds_until: quantity: {quantity!r} is not 'volume' or 'max_depth'")
        x, lin = getattr(self, quantity), getattr(self, quantity + "_linear")
        with np.errstate(invalid="ignore", divide="ignore"):
            dev = np.where(x > 0, np.abs(x - lin) / x, 0.0)
        over = np.flatnonzero(dev >= rel)
        if over.size == 0:
            return None
        i = over[0]
        if i == 0:
            return float(self.cycles[0])
        t = (rel - dev[i - 1]) / (dev[i] - dev[i - 1])
        return float(self.cycles[i - 1] + t * (self.cycles[i] - self.cycles[i - 1]))


def wear_cup(grid: CupGrid, contact_model, n, f_n, slip, dt, wear_factor, cycles, update_every, liner_thickness=None,
             compiled=None, progress=None):
    """Wear the cup for ``cycles`` cycles of the steady cycle (n, f_n, slip, dt), updating its
    surface every ``update_every`` cycles (module notes).

    Parameters
    ----------
    grid : CupGrid
    contact_model : ElasticFoundation
        A model whose ``weighted_sum`` takes the worn depth (Hertz's patch refuses one); each
        update starts its balance from the offsets of the update before.
    n : array (3, m), f_n, slip : arrays (m,), dt : float or array (m,)
        The cycle's contact directions [-], normal loads [N], sliding speeds [m s-1] and
        sample spacing [s] (a run's steady cycle, :func:`steady_cycle`).
    wear_factor : float
        k [m3 N-1 m-1].
    cycles, update_every : float
        Cycles to wear, > 0, and cycles between updates, > 0 (the last interval is shorter
        when ``cycles`` is not a multiple).
    liner_thickness : float or None
        h [m]: a recession reaching it raises :class:`WornThroughError` (the liner worn
        through); default the model's ``thickness``.
    progress : callable or None
        Called with (cycles done, cycles) after each update.

    Returns
    -------
    WearHistory
    """
    from .cup_contact import ElasticFoundation

    if not isinstance(contact_model, ElasticFoundation):
        raise ValueError(f"wear_cup: contact_model: {type(contact_model).__name__} does not follow a worn surface; "
                         "give an ElasticFoundation")
    for key, v in (("cycles", cycles), ("update_every", update_every)):
        if not (math.isfinite(float(v)) and float(v) > 0):
            raise ValueError(f"wear_cup: {key}: {v!r} must be a finite number of cycles > 0")
    k = float(wear_factor)
    if not (math.isfinite(k) and k > 0):
        raise ValueError(f"wear_cup: wear_factor: {wear_factor!r} must be a finite k > 0 [m3 N-1 m-1]")
    h_max = getattr(contact_model, "thickness", None) if liner_thickness is None else float(liner_thickness)
    f_n = np.asarray(f_n, dtype=float)
    slip = np.asarray(slip, dtype=float)
    dt = np.broadcast_to(np.asarray(dt, dtype=float), f_n.shape)
    keep = (f_n > 0) & (slip > 0)
    n, f_n, w = np.asarray(n, dtype=float)[:, keep], f_n[keep], k * slip[keep] * dt[keep]
    area = grid.area
    shape = area.shape
    depth = np.zeros(shape)
    mapped = np.zeros(shape)
    done = 0.0
    counts, vols, per_cycle, deepest = [0.0], [0.0], [], [0.0]
    first = first_deep = None
    start = None
    while done < cycles * (1.0 - 1e-12):
        step = min(float(update_every), float(cycles) - done)
        dh, start = contact_model.weighted_sum(grid, n, f_n, w, depth=depth, compiled=compiled, start=start,
                                               return_displacement=True)
        dh = dh.reshape(shape)
        dv = float(np.sum(dh * area))
        if first is None:
            first, first_deep = dv, float(dh.max())
        per_cycle.append(dv)
        mapped = mapped + step * dh
        grown = grow_surface(grid, depth, step * dh)
        # the next balance starts from these offsets moved out by the surface's recession at them
        start = start + _cell_values(grid, grown - depth, start) * start / np.sqrt((start * start).sum(axis=0))
        depth = grown
        done += step
        counts.append(done)
        vols.append(vols[-1] + step * dv)
        deepest.append(float(depth.max()))
        if h_max is not None and deepest[-1] >= h_max:
            raise WornThroughError(f"wear_cup: the recession {deepest[-1]!r} m reaches the liner thickness {h_max!r} m "
                                   f"after {done:g} cycles (worn through)")
        if progress is not None:
            progress(done, cycles)
    counts = np.asarray(counts)
    return WearHistory(cycles=counts, volume=np.asarray(vols), volume_linear=counts * first,
                       volume_per_cycle=np.asarray(per_cycle), max_depth=np.asarray(deepest),
                       max_depth_linear=counts * first_deep, depth=depth, map_depth=mapped)


def _cell_values(grid: CupGrid, field, e):
    """``field`` (n_polar, n_azimuth) at the cells holding the directions of the offsets e
    (3, m); 0 beyond the rim."""
    s = np.sqrt((e * e).sum(axis=0))
    beta = np.arccos(np.clip(e[1] / s, -1.0, 1.0))
    phi = np.mod(np.arctan2(e[2], e[0]), 2.0 * np.pi)
    i = np.minimum((beta / (0.5 * np.pi) * grid.n_polar).astype(int), grid.n_polar - 1)
    j = np.minimum((phi / (2.0 * np.pi) * grid.n_azimuth).astype(int), grid.n_azimuth - 1)
    return np.where(beta <= 0.5 * np.pi, field[i, j], 0.0)


def steady_cycle(result):
    """(n, f_n, slip, dt) of the steady cycle of a :func:`hipdyn.analysis.wear.run_wear` result."""
    d, sel = result["derived"], result["steady"]
    return d["n"][:, sel], d["f_n"][sel], d["slip"][sel], result["case"].base.output_step
