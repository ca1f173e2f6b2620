"""The Archard wear map's loop (:func:`hipdyn.analysis.wear.wear_map`)."""

from __future__ import annotations

import math

from numba import njit

from .rk45 import _JIT_NO_NRT


@njit(**_JIT_NO_NRT)
def _hertz_pressure(cp, cos_lim, r_b, inv_a, p_max):
    """Hertz's pressure laid on the cup at a cell with cos psi = n . u = ``cp`` [Pa]:
    p_max sqrt(1 - rho^2 / a^2), rho = R_b acos(cp) (Eqs. 22-24), 0 outside the patch; a cell
    with cp <= ``cos_lim`` = cos(a / R_b) lies outside it and is skipped without the arc cosine
    (``inv_a`` = 1 / a [m-1], ``r_b`` R_b [m])."""
    if cp <= cos_lim:
        return 0.0
    if cp > 1.0:
        cp = 1.0
    x = r_b * math.acos(cp) * inv_a
    q = 1.0 - x * x
    return p_max * math.sqrt(q) if q > 0.0 else 0.0


@njit(**_JIT_NO_NRT)
def wear_depth_add(u, n, a, p_max, w, r_b, depth):
    """Add the Archard depth of each sample to ``depth`` [m] on the cells ``u``:
    depth_c += w_s p_max_s sqrt(1 - rho^2 / a_s^2), rho = R_b acos(n_s . u_c) < a_s (the Hertz
    field of Eqs. 22-24 laid on the sphere, :func:`hipdyn.analysis.wear.wear_map`).

    Parameters
    ----------
    u : array (3, cells), unit cell directions [-]
    n : array (3, samples), unit contact normals [-]
    a, p_max : arrays (samples,), contact radius [m] and peak pressure [Pa]
    w : array (samples,), k |v_t| dt [m Pa-1]
    r_b : float, cup radius [m]
    depth : array (cells,) [m]

    A cell farther than a_s / R_b from n_s (n_s . u_c <= cos(a_s / R_b)) lies outside the patch
    and is skipped without the arc cosine (:func:`_hertz_pressure`).
    """
    n_cells = u.shape[1]
    for s in range(n.shape[1]):
        nx = n[0, s]
        ny = n[1, s]
        nz = n[2, s]
        a_s = a[s]
        half = a_s / r_b
        cos_lim = math.cos(half) if half < math.pi else -1.0
        inv_a = 1.0 / a_s
        ws = w[s]
        pm = p_max[s]
        for c in range(n_cells):
            p = _hertz_pressure(nx * u[0, c] + ny * u[1, c] + nz * u[2, c], cos_lim, r_b, inv_a, pm)
            if p > 0.0:
                depth[c] += ws * p



@njit(**_JIT_NO_NRT)
def _cell_add(p, c, ox, oy, oz, a_b, a_p, sl, use_slip, dt, out):
    """Add sample's terms at cell ``c`` carrying pressure ``p`` > 0 [Pa] to ``out`` (the rows of
    :func:`cell_integrals_add`); (ox, oy, oz) = R_j omega [m s-1], ``sl`` the contact point's
    sliding speed [m s-1] when ``use_slip``."""
    vb = ox * a_b[0, c] + oy * a_b[1, c] + oz * a_b[2, c]
    vp = ox * a_p[0, c] + oy * a_p[1, c] + oz * a_p[2, c]
    speed = math.sqrt(vb * vb + vp * vp)
    if not speed > 0.0:
        return
    inv = 1.0 / speed
    sp = sl if use_slip else speed
    w = p * sp * dt
    tb = vb * inv
    tp = vp * inv
    out[0, c] += w
    out[1, c] += w * tb * tb
    out[2, c] += w * tb * tp
    out[3, c] += w * tp * tp
    out[4, c] += sp * dt


@njit(**_JIT_NO_NRT)
def cell_integrals_add(p, omega, a_b, a_p, slip, use_slip, dt, r_j, out):
    """Add the wear laws' cell integrals of the samples of ``p`` to ``out``
    (:func:`hipdyn.analysis.wear_laws.cell_integrals`): per cell c with p_sc > 0 and the head
    surface's velocity over it v = omega_s x (R_j u_c) = (v_b, v_p) on the cell's tangents
    (v_b = R_j omega_s . a_b[:, c], a_b = u x e_beta, likewise v_p), t = v / |v| and the
    sliding speed s = |v| (or the contact point's ``slip[s]`` when ``use_slip``):
    out[0] += p s dt (the work W) [N m-1], out[1..3] += p s dt (t_b t_b, t_b t_p, t_p t_p)
    [N m-1], out[4] += s dt (the sliding distance in contact) [m].  A cell with |v| = 0 adds
    nothing.

    Parameters
    ----------
    p : array (samples, cells), the contact model's pressure [Pa]
    omega : array (3, samples), the head's angular velocity in the cup frame [rad s-1]
    a_b, a_p : arrays (3, cells), u x e_beta and u x e_phi of the cells [-]
    slip : array (samples,) [m s-1], read when ``use_slip``
    dt : float [s]; r_j : float, the head radius [m]
    out : array (5, cells)
    """
    m, n_cells = p.shape
    for s in range(m):
        ox = r_j * omega[0, s]
        oy = r_j * omega[1, s]
        oz = r_j * omega[2, s]
        sl = slip[s] if use_slip else 0.0
        for c in range(n_cells):
            ps = p[s, c]
            if ps > 0.0:
                _cell_add(ps, c, ox, oy, oz, a_b, a_p, sl, use_slip, dt, out)


@njit(**_JIT_NO_NRT)
def hertz_cell_integrals_add(u, n, a, p_max, r_b, omega, a_b, a_p, slip, use_slip, dt, r_j, out):
    """:func:`cell_integrals_add` with Hertz's field laid on the cup in place of a pressure
    array: p = p_max_s sqrt(1 - rho^2 / a_s^2), rho = R_b acos(n_s . u_c) < a_s (Eqs. 22-24;
    :class:`hipdyn.analysis.cup_contact.HertzPatch`); a cell with n_s . u_c <= cos(a_s / R_b)
    lies outside the patch and is skipped without the arc cosine (:func:`_hertz_pressure`, as in
    :func:`wear_depth_add`).

    Parameters
    ----------
    u : array (3, cells), unit cell directions [-]
    n : array (3, samples), unit contact normals [-]
    a, p_max : arrays (samples,), contact radius [m] (> 0) and peak pressure [Pa]
    r_b : float, cup radius [m]
    omega, a_b, a_p, slip, use_slip, dt, r_j, out : as :func:`cell_integrals_add`
    """
    n_cells = u.shape[1]
    for s in range(n.shape[1]):
        nx = n[0, s]
        ny = n[1, s]
        nz = n[2, s]
        half = a[s] / r_b
        cos_lim = math.cos(half) if half < math.pi else -1.0
        inv_a = 1.0 / a[s]
        pm = p_max[s]
        ox = r_j * omega[0, s]
        oy = r_j * omega[1, s]
        oz = r_j * omega[2, s]
        sl = slip[s] if use_slip else 0.0
        for c in range(n_cells):
            p = _hertz_pressure(nx * u[0, c] + ny * u[1, c] + nz * u[2, c], cos_lim, r_b, inv_a, pm)
            if p > 0.0:
                _cell_add(p, c, ox, oy, oz, a_b, a_p, sl, use_slip, dt, out)
