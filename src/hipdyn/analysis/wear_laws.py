"""Wear laws of the cup beyond Archard's constant wear factor (``docs/spatial.md``, section on
wear laws): what each cup cell accumulates over a cycle, and the laws that turn it into depth.

Per cell of the cup grid (:class:`hipdyn.analysis.wear.CupGrid`, cell direction u in the cup
frame) and per output sample i, with the pressure p_i of the contact model at the cell [Pa]
(any object with ``pressure(grid, n, f_n, depth=None) -> (m, n_cells)``: the models of
:mod:`hipdyn.analysis.cup_contact`, Hertz's patch and the liner's elastic foundation) and the sliding velocity of the head's surface over the cell

    v_i = omega_i x (R_j u)  [m s-1]   (omega the head's angular velocity in the cup frame),

resolved on the cell's tangent basis e_beta = du/dbeta, e_phi = du/dphi / sin(beta), the
integrals over the cycle (:func:`cell_integrals`) are

- ``work`` W = sum_i p_i |v_i| dt [Pa m = N m-1]: the friction work per unit area divided by the
  friction coefficient (mu is one number over the patch, so it drops out of every ratio);
- the work-weighted direction tensor T = sum_i p_i |v_i| dt t_i t_i^T, t_i = v_i / |v_i| (2 x 2,
  on e_beta, e_phi) [N m-1];
- ``sliding_in_contact`` S = sum_i [p_i > 0] |v_i| dt [m]: the sliding distance of the cell while
  it carries pressure.

The laws (depth h per cell [m]; volume sum h A over the cells, :func:`hipdyn.analysis.wear.map_volume`):

- :func:`archard`: h = k W, Archard's law dh = k p |v| dt with one wear factor k [m3 N-1 m-1].
- :func:`cross_shear`: CS = lambda_min / (lambda_min + lambda_max) of T, the share of the friction
  work across the cell's principal direction of sliding (the direction that carries the most
  work, taken as the polyethylene's principal molecular orientation): the work W cos^2 and W sin^2
  of each sample's angle to that direction, summed, and the perpendicular part divided by the
  whole.  CS = 0 for sliding along one line (either way), 0.5 for equal work along two
  perpendicular lines.  The hip-wear literature weights the sliding directions with the friction
  work; the squared projections (which make the two parts add up to W) are our reading, the
  sources' own formula could not be read here.
- :func:`cross_shear_archard`: h = (k_0 + k_cs CS) W, a wear factor rising with cross-shear; k_0
  and k_cs [m3 N-1 m-1] have no default (no sourced value was found): they are compared by trend.
- :func:`area_law`: h = C S, the contact-area law V = C A S (a dimensionless coefficient C, the
  contact area A and the sliding distance S; named so in the brief's citation of Kang, Galvin,
  Fisher and Jin, J. Biomech. 2009, and "a contact area dependent wear law" in the abstract of
  Liu, Fisher and Jin, Proc. IMechE J 226 (2012) 552-563) laid cell by cell: a cell in contact
  wears by C times its sliding distance, so the map's volume is C sum_i A_i s_i.  C has no
  default (none could be read).
"""

from __future__ import annotations

import math

import numpy as np

from ..model import contact
from .cup_contact import HertzPatch


def _check_coefficient(name: str, value) -> float:
    """A law's coefficient: a finite number >= 0 (one-line ValueError naming it otherwise)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: {value!r} must be a number") from None
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name}: {value!r} must be a finite number >= 0")
    return v


def tangent_basis(grid):
    """(e_beta, e_phi), each (3, n_cells): the unit tangents of the cell centres along the polar
    angle and the azimuth, in the cup frame (u = (sin b cos p, cos b, sin b sin p))."""
    b, p = np.meshgrid(grid.polar, grid.azimuth, indexing="ij")
    e_b = np.stack([np.cos(b) * np.cos(p), -np.sin(b), np.cos(b) * np.sin(p)]).reshape(3, -1)
    e_p = np.stack([-np.sin(p), np.zeros_like(p), np.cos(p)]).reshape(3, -1)
    return e_b, e_p


def _load_integral_kernels():
    from ..engines.spatial_kernels import cell_integrals_add, hertz_cell_integrals_add

    return cell_integrals_add, hertz_cell_integrals_add


#: the five integrals of :func:`cell_integrals`, in the rows of the numba loop's output
INTEGRALS = ("work", "t_bb", "t_bp", "t_pp", "sliding_in_contact")


def cell_integrals(grid, contact_model, n, f_n, omega, dt, head_radius: float, slip=None, chunk: int = 256,
                   compiled: bool | None = None):
    """The integrals over the samples of each cup cell (module notes): ``work`` W [N m-1],
    ``t_bb``, ``t_bp``, ``t_pp`` (the direction tensor T on e_beta, e_phi) [N m-1] and
    ``sliding_in_contact`` S [m], each (n_cells,).

    Parameters
    ----------
    grid : hipdyn.analysis.wear.CupGrid
    contact_model : object with ``pressure(grid, n, f_n, depth=None)`` -> (m, n_cells) [Pa]
    n : array (3, m), contact normal of each sample in the cup frame [-]
    f_n : array (m,) [N]
    omega : array (3, m), the head's angular velocity in the cup frame [rad s-1]
    dt : float, the samples' time step [s]
    head_radius : float, R_j [m]: the cell's sliding speed is |omega x (R_j u)|
    slip : array (m,) or None
        The contact point's sliding speed |v_t| [m s-1] of each sample, used as every cell's
        speed in place of |omega x (R_j u)| (as :func:`hipdyn.analysis.wear.wear_map` does; the
        directions still come from omega x u).  None: each cell's own speed.
    chunk : int
        Samples per call of ``contact_model.pressure``.
    compiled : bool or None
        The numba loops :func:`hipdyn.engines.spatial_kernels.cell_integrals_add` (over the
        cells that carry pressure; with :class:`~hipdyn.analysis.cup_contact.HertzPatch`,
        :func:`~hipdyn.engines.spatial_kernels.hertz_cell_integrals_add`, which lays Hertz's
        field itself) (True), numpy over every cell (False), or the loops when numba can be
        imported (None).  Both sum the same terms; they differ by round-off
        (tests/test_wear_laws.py).
    """
    from ..engines.base import optional_numba

    f_n = np.asarray(f_n, dtype=float)
    omega = np.asarray(omega, dtype=float)
    n = np.asarray(n, dtype=float)
    keep = f_n > 0
    if slip is not None:
        slip = np.asarray(slip, dtype=float)
        keep &= slip > 0
        slip = slip[keep]
    n, f_n, omega = n[:, keep], f_n[keep], omega[:, keep]
    u = grid.directions
    e_b, e_p = tangent_basis(grid)
    # (omega x u) . e = omega . (u x e)
    a_b = np.cross(u, e_b, axis=0)
    a_p = np.cross(u, e_p, axis=0)
    size = u.shape[1]
    kernels = optional_numba(_load_integral_kernels, compiled)
    if kernels is not None:
        add, hertz_add = kernels
        acc = np.zeros((5, size))
        use_slip = slip is not None
        sl = np.ascontiguousarray(slip) if use_slip else np.zeros(1)
        a_b, a_p, omega = np.ascontiguousarray(a_b), np.ascontiguousarray(a_p), np.ascontiguousarray(omega)
        if isinstance(contact_model, HertzPatch):
            hertz_add(np.ascontiguousarray(u), np.ascontiguousarray(n), contact.contact_radius(f_n, contact_model.k_a),
                      contact.max_contact_pressure(f_n, contact_model.k_a), float(grid.cup_radius), omega, a_b, a_p,
                      sl, use_slip, float(dt), float(head_radius), acc)
        else:
            for i in range(0, f_n.size, chunk):
                s = slice(i, i + chunk)
                p = np.ascontiguousarray(contact_model.pressure(grid, n[:, s], f_n[s]), dtype=float)
                add(p, np.ascontiguousarray(omega[:, s]), a_b, a_p, sl[s] if use_slip else sl, use_slip, float(dt),
                    float(head_radius), acc)
        return dict(zip(INTEGRALS, acc))
    out = {k: np.zeros(size) for k in INTEGRALS}
    for i in range(0, f_n.size, chunk):
        s = slice(i, i + chunk)
        p = contact_model.pressure(grid, n[:, s], f_n[s])
        vb = head_radius * (omega[:, s].T @ a_b)
        vp = head_radius * (omega[:, s].T @ a_p)
        speed = np.sqrt(vb * vb + vp * vp)
        moving = speed > 0
        inv = np.where(moving, 1.0 / np.where(moving, speed, 1.0), 0.0)
        sp = speed if slip is None else np.where(moving, slip[s, None], 0.0)
        w = p * sp * dt  # p |v| dt
        out["work"] += w.sum(axis=0)
        wb, wp = w * vb * inv, w * vp * inv
        out["t_bb"] += (wb * vb * inv).sum(axis=0)
        out["t_bp"] += (wb * vp * inv).sum(axis=0)
        out["t_pp"] += (wp * vp * inv).sum(axis=0)
        out["sliding_in_contact"] += ((p > 0) * sp * dt).sum(axis=0)
    return out


def archard(integrals, wear_factor):
    """Archard's law with one wear factor, h = k sum p |v| dt = k W [m] per cell; ``wear_factor``
    k [m3 N-1 m-1]."""
    return _check_coefficient("wear_factor", wear_factor) * integrals["work"]


#: a cross-shear ratio below this is the round-off of T's eigenvalues (tr - disc of numbers
#: ~1e16 times larger), and is taken as 0: sliding along one line
CS_ROUNDOFF = 1e-12


def cross_shear(integrals):
    """Cross-shear ratio CS per cell [-]: lambda_min / (lambda_min + lambda_max) of the
    work-weighted direction tensor T (module notes); 0 where the cell did no work, and below
    :data:`CS_ROUNDOFF`."""
    bb, bp, pp = integrals["t_bb"], integrals["t_bp"], integrals["t_pp"]
    tr = bb + pp
    disc = np.sqrt((bb - pp) ** 2 + 4.0 * bp * bp)
    lam_min = np.clip(0.5 * (tr - disc), 0.0, None)
    with np.errstate(invalid="ignore", divide="ignore"):
        cs = np.where(tr > 0, lam_min / np.where(tr > 0, tr, 1.0), 0.0)
    return np.where(cs < CS_ROUNDOFF, 0.0, cs)


def cross_shear_archard(integrals, k_0, k_cs):
    """A wear factor rising with cross-shear, h = (k_0 + k_cs CS) W [m] per cell; ``k_0``,
    ``k_cs`` [m3 N-1 m-1], required (no sourced values: compare by ratios)."""
    k_0 = _check_coefficient("k_0", k_0)
    k_cs = _check_coefficient("k_cs", k_cs)
    return (k_0 + k_cs * cross_shear(integrals)) * integrals["work"]


def area_law(integrals, coefficient):
    """The contact-area law V = C A S laid per cell: h = C S [m], S the cell's sliding distance
    while in contact; ``coefficient`` C [-], required (no sourced value: compare by ratios)."""
    return _check_coefficient("coefficient", coefficient) * integrals["sliding_in_contact"]


#: law name -> (function of the integrals and the coefficients, the coefficients' names)
LAWS = {
    "archard": (archard, ("wear_factor",)),
    "cross_shear_archard": (cross_shear_archard, ("k_0", "k_cs")),
    "area": (area_law, ("coefficient",)),
}


def depth(law: str, integrals, **coefficients):
    """The depth map of ``law`` (a key of :data:`LAWS`) with its coefficients [m]."""
    if law not in LAWS:
        raise ValueError(f"law: {law!r} is not one of {', '.join(LAWS)}")
    f, names = LAWS[law]
    missing = [k for k in names if k not in coefficients]
    if missing:
        raise ValueError(f"{law}: coefficient {missing[0]!r} is required (no default: no sourced value)")
    extra = [k for k in coefficients if k not in names]
    if extra:
        raise ValueError(f"{law}: unknown coefficient {extra[0]!r} (it takes {', '.join(names)})")
    return f(integrals, **coefficients)
