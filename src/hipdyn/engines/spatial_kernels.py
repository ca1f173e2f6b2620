"""Numba kernels of the spatial model (:mod:`hipdyn.model.spatial`): its right-hand sides and
a compiled twin of the spatial solve_ivp engine (:mod:`hipdyn.engines.spatial`).

The twin is the planar compiled engine's scheme (:mod:`hipdyn.engines.kernels`) on the
6-component state in the spatial engine's order [x, y, vx, vy, z, vz]: scipy's RK45
(Dormand-Prince 5(4), its step-size controller and first-step rule), the directed contact
events on delta = |r| - c with scipy's brentq on the step's dense output and the event rule
of :mod:`hipdyn.engines.base` (the shared :func:`hipdyn.engines.kernels._step_event`), the output grid from the dense output, and the
penetration bound checked at every accepted step.  The error norm is the spatial engine's,
||e / scale||_2 / 2 (the RMS over the in-plane pair, see :mod:`hipdyn.engines.spatial`).

Arithmetic.  The spatial solve_ivp engine forms its stage sums, error norm and dense output
with numpy's BLAS on 6-vectors.  For the leading four components OpenBLAS's dgemv gives the
bits of the planar 4-vector sums (:func:`hipdyn.engines.kernels._bsum4`, shared); for the
last two it sums the stages in one fused multiply-add chain (:func:`_chain2`); the norm of a
6-vector is an FMA chain over its components (:func:`_norm6`); K^T P and Q p are those of
the planar kernels row for row (:func:`hipdyn.engines.kernels._dense_q`, ``_qp``, shared).
With ``solver.arithmetic: scipy`` these loops are used only when :func:`arithmetic_mode`
finds them equal to numpy's results bit for bit on this machine (and the planar check
passes), else the kernels call ``np.dot`` as scipy does: either way the twin computes the
solve_ivp engine's numbers, bit for bit where numba's sums match numpy's.  With
``solver.arithmetic: fast`` the sums are plain loops in stage order (:func:`_stage6_plain`,
:func:`_norm6_plain`, the planar dense output's plain loops): the same method, other
roundings; the right-hand side stays :func:`_rhs6`.

Shared pieces.  The load, the parameter vector (with the flexion rate), the FMA intrinsic, the
controller's min/max, the dense output, the event root (brentq) and the planar stage sums are
the planar kernels' own functions, called from here.  The stepper itself is not shared: the
planar step holds its 4 components in scalars for speed; a step generic in the state size
would slow the planar engine.

numba's cache.  numba keys a cached kernel to the source file that defines it, not to the
files it calls; the kernels here call into :mod:`hipdyn.engines.kernels`, so their cache
entries carry the stamp of both files (:class:`_Locator`): a change of either recompiles them.
"""

from __future__ import annotations

import math
import os

import numpy as np
from numba import njit
from numba.core import caching

from . import kernels as _planar
from .base import FREE
from .kernels import (
    _JIT,
    _JIT_INLINE,
    _JIT_NO_NRT,
    ARITH_BLAS,
    ARITH_FMA,
    ARITH_PLAIN,
    BUFFER_FULL,
    ERROR_EXPONENT,
    EVENT,
    FINISHED,
    I_GRID,
    I_NFEV,
    I_REC,
    I_STEPS,
    I_STOP,
    MAX_FACTOR,
    MIN_FACTOR,
    OUT_OF_BOUNDS,
    P_C,
    P_DAMP,
    P_INV_M,
    P_K,
    P_M,
    P_OMEGA_COEF,
    P_RJ,
    P_W,
    RK_C,
    RK_P,
    RK_TAB,
    RUNNING,
    S_G,
    S_H_ABS,
    S_T,
    SAFETY,
    TOO_SMALL_STEP,
    _bsum4,
    _dense_batch,
    _dense_eval,
    _dense_q,
    _fma,
    _mu_of_speed,
    _npmax,
    _penetration,
    _pymax,
    _psum4,
    _pymin,
    _qp,
    _step_event,
    load,
)


class _Locator(caching._CacheLocator):
    """numba's own cache locator for the functions of this file, with a source stamp that
    also covers :mod:`hipdyn.engines.kernels` (module notes)."""

    _here = os.path.abspath(__file__)
    _also = os.path.abspath(_planar.__file__)

    def __init__(self, inner):
        self._inner = inner

    def ensure_cache_path(self):
        self._inner.ensure_cache_path()

    def get_cache_path(self):
        return self._inner.get_cache_path()

    def get_disambiguator(self):
        return self._inner.get_disambiguator()

    def get_source_stamp(self):
        st = os.stat(self._also)
        return self._inner.get_source_stamp(), caching._hash_source_file(self._also, st.st_mtime, st.st_size)

    @classmethod
    def from_function(cls, py_func, py_file):
        if os.path.abspath(py_file) != cls._here:
            return None
        for other in caching.CacheImpl._locator_classes:
            if other is not cls:
                inner = other.from_function(py_func, py_file)
                if inner is not None:
                    return cls(inner)
        return None


if _Locator not in caching.CacheImpl._locator_classes:
    caching.CacheImpl._locator_classes.insert(0, _Locator)


# =========================================================================================
# the spatial model's right-hand sides: the arithmetic of hipdyn.model.spatial, in its order
# =========================================================================================

# layout of the spatial parameter vector q (see pack_spatial_params); the planar vector p
# gives the load, the flexion rate and the contact and friction constants
Q_FE_MEAN, Q_FE_AMP, Q_AA_MEAN, Q_AA_AMP, Q_AA_COS, Q_AA_SIN, Q_IE_AMP, Q_IE_COS, Q_IE_SIN = range(9)
Q_LOAD_DIR, Q_G_VEC, Q_RT = 9, 12, 15  # 3, 3 and 9 (row-major R_cup^T) values
# 1.0 with a gait given as data, then its table (hipdyn.model.gait.Gait.packed): the number
# of breaks n, the n breaks, 4 coefficients per piece for each of the 6 channels
Q_GAIT, Q_GAIT_TABLE = 24, 25
Q_SIZE = 25  # without a gait table

# layout of the spatial solver settings vector (the planar T_* with six atol)
U_RTOL, U_ATOL, U_MAX_STEP, U_BOUND, U_DIRECTION, U_PEN_LIMIT = 0, 1, 7, 8, 9, 10


def pack_spatial_params(model) -> np.ndarray:
    """What the third dimension adds to :func:`hipdyn.engines.kernels.pack_params`, as one
    float vector (layout ``Q_*``), from a :class:`hipdyn.model.spatial.SpatialModel`: flexion
    mean and amplitude, abduction mean, amplitude, cosine and sine of its phase, rotation
    amplitude, cosine and sine of its phase [rad, -]; the load direction [-] and gravity
    vector [m s-2] in the cup frame; R_cup^T."""
    m = model.case.motion
    cyc = model.cycle
    (ca, sa), (ci, si) = model.phase_cos_sin
    head = [cyc.flexion_mean, cyc.flexion_amplitude, m.abduction.mean, m.abduction.amplitude, ca, sa,
            m.rotation.amplitude, ci, si]
    gait = model.gait
    q = np.array(head + list(model.load_dir) + list(model.g_vec) + [v for row in model.rt for v in row]
                 + [0.0 if gait is None else 1.0])
    assert q.size == Q_SIZE
    return q if gait is None else np.concatenate([q, gait.packed()])


@njit(**_JIT_NO_NRT)
def _gait_eval(t, q, k):
    """Channel ``k`` of the gait table at time ``t`` [s]: (value, first derivative)
    (:meth:`hipdyn.model.gait.Gait.eval`: bisection and Horner, the same operations)."""
    nb = int(q[Q_GAIT_TABLE])
    b0 = Q_GAIT_TABLE + 1
    period = q[b0 + nb - 1]
    tm = t
    if t < 0.0 or t >= period:
        tm = t % period
    lo = 0
    hi = nb
    while lo < hi:  # bisect.bisect_right
        mid = (lo + hi) // 2
        if tm < q[b0 + mid]:
            hi = mid
        else:
            lo = mid + 1
    i = lo - 1
    if i > nb - 2:
        i = nb - 2
    c = b0 + nb + 4 * (k * (nb - 1) + i)
    d = tm - q[b0 + i]
    c0, c1, c2, c3 = q[c], q[c + 1], q[c + 2], q[c + 3]
    return ((c0 * d + c1) * d + c2) * d + c3, (3.0 * c0 * d + 2.0 * c1) * d + c2


@njit(**_JIT_NO_NRT)
def _load_vector(t, p, q):
    """The load on the head in the cup frame [N] (:meth:`SpatialModel.load_vector`)."""
    if q[Q_GAIT] != 0.0:
        fx = _gait_eval(t, q, 3)[0]
        fy = _gait_eval(t, q, 4)[0]
        fz = _gait_eval(t, q, 5)[0]
        r = Q_RT
        return (q[r] * fx + q[r + 1] * fy + q[r + 2] * fz,
                q[r + 3] * fx + q[r + 4] * fy + q[r + 5] * fz,
                q[r + 6] * fx + q[r + 7] * fy + q[r + 8] * fz)
    f = load(t, p)
    return f * q[Q_LOAD_DIR], f * q[Q_LOAD_DIR + 1], f * q[Q_LOAD_DIR + 2]


@njit(**_JIT_NO_NRT)
def _spatial_omega(t, p, q):
    """Head angular velocity in the cup frame [rad s-1] (:meth:`SpatialModel.omega`, the same
    operations): omega = FE' e_z + AA' Rz(FE) e_x + IE' Rz(FE) Rx(AA) e_y, turned by R_cup^T."""
    if q[Q_GAIT] != 0.0:
        fe, fe_d = _gait_eval(t, q, 0)
        a, a_d = _gait_eval(t, q, 1)
        i_d = _gait_eval(t, q, 2)[1]
    else:
        w = p[P_W]
        wt = w * t
        cwt = math.cos(wt)
        swt = math.sin(wt)
        fe = q[Q_FE_MEAN] + q[Q_FE_AMP] * cwt
        fe_d = p[P_OMEGA_COEF] * swt  # omega(t, p), the planar flexion rate
        a = q[Q_AA_MEAN] + q[Q_AA_AMP] * (cwt * q[Q_AA_COS] + swt * q[Q_AA_SIN])
        a_d = -q[Q_AA_AMP] * w * (swt * q[Q_AA_COS] - cwt * q[Q_AA_SIN])
        i_d = -q[Q_IE_AMP] * w * (swt * q[Q_IE_COS] - cwt * q[Q_IE_SIN])
    cf, sf = math.cos(fe), math.sin(fe)
    ca, sa = math.cos(a), math.sin(a)
    ox = a_d * cf - i_d * (sf * ca)
    oy = a_d * sf + i_d * (cf * ca)
    oz = fe_d + i_d * sa
    r = Q_RT
    return (q[r] * ox + q[r + 1] * oy + q[r + 2] * oz,
            q[r + 3] * ox + q[r + 4] * oy + q[r + 5] * oz,
            q[r + 6] * ox + q[r + 7] * oy + q[r + 8] * oz)


@njit(**_JIT_INLINE)
def _rhs6(mode, t, x, yy, vx, vy, z, vz, p, q):
    """Spatial right-hand side (3-D Eqs. 8-10 with Eqs. 15-20, :class:`SpatialModel`) of the
    state (x, yy, vx, vy, z, vz) [m, m s-1], as the tuple (x', y', vx', vy', z', vz')
    [m s-1, m s-2] (the spatial engine's order).

    Free flight: m r'' = f_load d - m g.  Contact: F_n = K delta^1.5 (1 + h delta' / v_imp)
    along -n (never negative), v_t = s x n with s = n x v + R_j omega, friction
    -mu(|v_t|) F_n v_t / |v_t|.  ``p`` from :func:`hipdyn.engines.kernels.with_impact_velocity`,
    ``q`` from :func:`pack_spatial_params`.  Only the corrected readings (the spatial model's).
    """
    gx, gy, gz = q[Q_G_VEC], q[Q_G_VEC + 1], q[Q_G_VEC + 2]
    lx, ly, lz = _load_vector(t, p, q)
    if mode == FREE:
        inv_m = p[P_INV_M]
        return vx, vy, lx * inv_m - gx, ly * inv_m - gy, vz, lz * inv_m - gz
    m = p[P_M]
    r = math.sqrt(x * x + yy * yy + z * z)
    nx = x / r
    ny = yy / r
    nz = z / r
    delta = r - p[P_C]
    if delta > 0.0:
        rdot = nx * vx + ny * vy + nz * vz
        fn = p[P_K] * delta * math.sqrt(delta) * (1.0 + p[P_DAMP] * rdot)
        if fn < 0.0:
            fn = 0.0
    else:
        fn = 0.0
    ox, oy, oz = _spatial_omega(t, p, q)
    r_j = p[P_RJ]
    sx = (ny * vz - nz * vy) + r_j * ox
    sy = (nz * vx - nx * vz) + r_j * oy
    sz = (nx * vy - ny * vx) + r_j * oz
    sn = sx * nx + sy * ny + sz * nz
    sx = sx - sn * nx
    sy = sy - sn * ny
    sz = sz - sn * nz
    a = math.sqrt(sx * sx + sy * sy + sz * sz)
    if a > 0.0:
        mu = _mu_of_speed(a, p)
        ft = -mu * fn
        ux, uy, uz = sx / a, sy / a, sz / a
        fx = ft * (uy * nz - uz * ny)
        fy = ft * (uz * nx - ux * nz)
        fz = ft * (ux * ny - uy * nx)
    else:
        fx = fy = fz = 0.0
    return (vx, vy, (lx - fn * nx + fx) / m - gx, (ly - fn * ny + fy) / m - gy, vz,
            (lz - fn * nz + fz) / m - gz)


@njit(**_JIT)
def spatial_rhs_into(mode, t, y, p, q, out):
    """:func:`_rhs6` of the state ``y`` into ``out``, both in the spatial engine's order
    [x, y, vx, vy, z, vz] [m, m s-1; m s-1, m s-2] (called from Python by the solve_ivp
    spatial engine)."""
    out[0], out[1], out[2], out[3], out[4], out[5] = _rhs6(mode, t, y[0], y[1], y[2], y[3], y[4], y[5], p, q)


# =========================================================================================
# the 6-component sums in numpy's BLAS order (checked by arithmetic_mode)
# =========================================================================================


@njit(**_JIT_INLINE)
def _chain2(K, C, r, n):
    """Components 4 and 5 of np.dot(K[:n].T, C[r, :n]) for a (7, 6) K: OpenBLAS dgemv_n's
    remainder rows, one FMA chain over the stages each."""
    a0 = C[r, 0]
    y4 = K[0, 4] * a0
    y5 = K[0, 5] * a0
    for j in range(1, n):
        a = C[r, j]
        y4 = _fma(K[j, 4], a, y4)
        y5 = _fma(K[j, 5], a, y5)
    return y4, y5


@njit(**_JIT_NO_NRT)
def _norm6(x0, x1, x2, x3, x4, x5):
    """The spatial error norm ||x||_2 / 2 of a 6-vector from scalars, ddot's order (an FMA
    chain)."""
    s = x0 * x0
    s = _fma(x1, x1, s)
    s = _fma(x2, x2, s)
    s = _fma(x3, x3, s)
    s = _fma(x4, x4, s)
    s = _fma(x5, x5, s)
    return math.sqrt(s) / 2.0


@njit(**_JIT_INLINE)
def _pchain2(K, C, r, n):
    """Components 4 and 5 of the stage sum with plain multiplies and adds, in stage order
    (:func:`hipdyn.engines.kernels._psum4`)."""
    a0 = C[r, 0]
    y4 = K[0, 4] * a0
    y5 = K[0, 5] * a0
    for j in range(1, n):
        a = C[r, j]
        y4 = y4 + K[j, 4] * a
        y5 = y5 + K[j, 5] * a
    return y4, y5


@njit(**_JIT_NO_NRT)
def _norm6_plain(x0, x1, x2, x3, x4, x5):
    """The spatial error norm with plain multiplies and adds."""
    return math.sqrt(x0 * x0 + x1 * x1 + x2 * x2 + x3 * x3 + x4 * x4 + x5 * x5) / 2.0


@njit(**_JIT)
def _norm6_blas(v):
    """||v||_2 / 2 of a 6-vector by BLAS (ddot)."""
    return math.sqrt(np.dot(v, v)) / 2.0


@njit(**_JIT)
def _norm6_blas_of(x0, x1, x2, x3, x4, x5, v):
    """:func:`_norm6_blas` of (x0, ..., x5) through the scratch vector ``v``."""
    v[0], v[1], v[2], v[3], v[4], v[5] = x0, x1, x2, x3, x4, x5
    return _norm6_blas(v)


@njit(**_JIT)
def _stage6_blas(K, r, n, out):
    """np.dot(K[:n].T, RK_TAB[r, :n]) by BLAS into ``out``, returned as a 6-tuple."""
    np.dot(K[:n].T, RK_TAB[r, :n], out)
    return out[0], out[1], out[2], out[3], out[4], out[5]


@njit(**_JIT_INLINE)
def _stage6_fma(K, r):
    """np.dot(K[:r].T, RK_TAB[r, :r]) as a 6-tuple, in BLAS's order (module notes)."""
    d0, d1, d2, d3 = _bsum4(K, RK_TAB, r, r)
    d4, d5 = _chain2(K, RK_TAB, r, r)
    return d0, d1, d2, d3, d4, d5


@njit(**_JIT_INLINE)
def _stage6_plain(K, r):
    """The stage sum of row ``r`` as a 6-tuple with plain multiplies and adds."""
    d0, d1, d2, d3 = _psum4(K, RK_TAB, r, r)
    d4, d5 = _pchain2(K, RK_TAB, r, r)
    return d0, d1, d2, d3, d4, d5


@njit(**_JIT)
def _norm6v(v, arith):
    """The spatial error norm of the 6-vector ``v`` in the arithmetic ``arith``
    (``ARITH_*``): :func:`_norm6`, :func:`_norm6_plain` or BLAS."""
    if arith == ARITH_FMA:
        return _norm6(v[0], v[1], v[2], v[3], v[4], v[5])
    if arith == ARITH_PLAIN:
        return _norm6_plain(v[0], v[1], v[2], v[3], v[4], v[5])
    return _norm6_blas(v)


@njit(**_JIT)
def _select_initial_step6(mode, p, q, t0, y0, f0, tol, work, arith):
    """The spatial engine's first step (scipy's ``select_initial_step``, order 4, with the
    spatial norm; :func:`hipdyn.engines.spatial._first_step`); one right-hand-side evaluation."""
    t_bound = tol[U_BOUND]
    interval_length = abs(t_bound - t0)
    if interval_length == 0.0:
        return 0.0
    rtol = tol[U_RTOL]
    scale = work[0]
    tmp = work[1]
    y1 = work[2]
    f1 = work[3]
    for i in range(6):
        scale[i] = tol[U_ATOL + i] + abs(y0[i]) * rtol
    for i in range(6):
        tmp[i] = y0[i] / scale[i]
    d0 = _norm6v(tmp, arith)
    for i in range(6):
        tmp[i] = f0[i] / scale[i]
    d1 = _norm6v(tmp, arith)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = _pymin(h0, interval_length)
    for i in range(6):
        y1[i] = y0[i] + h0 * 1.0 * f0[i]
    spatial_rhs_into(mode, t0 + h0 * 1.0, y1, p, q, f1)
    for i in range(6):
        tmp[i] = (f1[i] - f0[i]) / scale[i]
    d2 = _norm6v(tmp, arith) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = _pymax(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / _pymax(d1, d2)) ** (1 / (4 + 1))
    return _pymin(_pymin(_pymin(100 * h0, h1), interval_length), tol[U_MAX_STEP])


@njit(**_JIT)
def _start6(mode, p, q, tol, st, y, f, work, ist, arith):
    """A segment's solver start: f = fun(t0, y0), the first step, g = delta(y0)."""
    spatial_rhs_into(mode, st[S_T], y, p, q, f)
    st[S_H_ABS] = _select_initial_step6(mode, p, q, st[S_T], y, f, tol, work, arith)
    ist[I_NFEV] += 2
    st[S_G] = _penetration(y, p[P_C])


def _make_rk45_step6(ARITH):
    """The spatial step for one arithmetic ``ARITH`` (``ARITH_*``), compile-time constants as
    in :func:`hipdyn.engines.kernels._make_rk45_step`; the closure captures only bools, which
    keeps numba's cache key stable.  The right-hand side is :func:`_rhs6` in every
    arithmetic."""
    FMA = ARITH == ARITH_FMA
    PLAIN = ARITH == ARITH_PLAIN

    @njit(**(_JIT if ARITH == ARITH_BLAS else _JIT_NO_NRT))
    def rk45_step(mode, p, q, tol, st, y, f, K, y_old, work, ist):
        """One accepted step of scipy's RK45 (``_step_impl``, ``rk_step``) with the spatial
        error norm: the planar :func:`hipdyn.engines.kernels._make_rk45_step` on 6 components.
        Returns the old time, or NaN when the step size fell below 10 ulp(t)."""
        t = st[S_T]
        rtol = tol[U_RTOL]
        max_step = tol[U_MAX_STEP]
        t_bound = tol[U_BOUND]
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        h_abs = st[S_H_ABS]
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        y0, y1, y2, y3, y4, y5 = y[0], y[1], y[2], y[3], y[4], y[5]
        step_rejected = False
        while True:
            if h_abs < min_step:
                return np.nan
            h = h_abs
            t_new = t + h
            if t_new - t_bound > 0:
                t_new = t_bound
            h = t_new - t
            h_abs = abs(h)
            for i in range(6):
                K[0, i] = f[i]
            for s in range(1, 6):
                d0, d1, d2, d3, d4, d5 = (_stage6_fma(K, s) if FMA else _stage6_plain(K, s) if PLAIN
                                      else _stage6_blas(K, s, s, work[3]))
                k = _rhs6(mode, t + RK_C[s] * h, y0 + d0 * h, y1 + d1 * h, y2 + d2 * h, y3 + d3 * h,
                          y4 + d4 * h, y5 + d5 * h, p, q)
                K[s, 0], K[s, 1], K[s, 2], K[s, 3], K[s, 4], K[s, 5] = k
            d0, d1, d2, d3, d4, d5 = (_stage6_fma(K, 6) if FMA else _stage6_plain(K, 6) if PLAIN
                                      else _stage6_blas(K, 6, 6, work[3]))
            n0 = y0 + h * d0
            n1 = y1 + h * d1
            n2 = y2 + h * d2
            n3 = y3 + h * d3
            n4 = y4 + h * d4
            n5 = y5 + h * d5
            k = _rhs6(mode, t + h, n0, n1, n2, n3, n4, n5, p, q)
            K[6, 0], K[6, 1], K[6, 2], K[6, 3], K[6, 4], K[6, 5] = k
            ist[I_NFEV] += 6
            d0, d1, d2, d3, d4, d5 = (_stage6_fma(K, 7) if FMA else _stage6_plain(K, 7) if PLAIN
                                      else _stage6_blas(K, 7, 7, work[3]))
            e0 = d0 * h / (tol[U_ATOL] + _npmax(abs(y0), abs(n0)) * rtol)
            e1 = d1 * h / (tol[U_ATOL + 1] + _npmax(abs(y1), abs(n1)) * rtol)
            e2 = d2 * h / (tol[U_ATOL + 2] + _npmax(abs(y2), abs(n2)) * rtol)
            e3 = d3 * h / (tol[U_ATOL + 3] + _npmax(abs(y3), abs(n3)) * rtol)
            e4 = d4 * h / (tol[U_ATOL + 4] + _npmax(abs(y4), abs(n4)) * rtol)
            e5 = d5 * h / (tol[U_ATOL + 5] + _npmax(abs(y5), abs(n5)) * rtol)
            if FMA:
                error_norm = _norm6(e0, e1, e2, e3, e4, e5)
            elif PLAIN:
                error_norm = _norm6_plain(e0, e1, e2, e3, e4, e5)
            else:
                error_norm = _norm6_blas_of(e0, e1, e2, e3, e4, e5, work[3])
            if error_norm < 1:
                if error_norm == 0:
                    factor = MAX_FACTOR
                else:
                    factor = _pymin(MAX_FACTOR, SAFETY * error_norm**ERROR_EXPONENT)
                if step_rejected:
                    factor = _pymin(1.0, factor)
                h_abs *= factor
                break
            else:
                h_abs *= _pymax(MIN_FACTOR, SAFETY * error_norm**ERROR_EXPONENT)
                step_rejected = True
        y_old[0], y_old[1], y_old[2], y_old[3], y_old[4], y_old[5] = y0, y1, y2, y3, y4, y5
        y[0], y[1], y[2], y[3], y[4], y[5] = n0, n1, n2, n3, n4, n5
        f[0], f[1], f[2], f[3], f[4], f[5] = k
        st[S_T] = t_new
        st[S_H_ABS] = h_abs
        return t

    return rk45_step


_rk45_step6_blas = _make_rk45_step6(ARITH_BLAS)
_rk45_step6_fma = _make_rk45_step6(ARITH_FMA)
_rk45_step6_plain = _make_rk45_step6(ARITH_PLAIN)


def _make_advance6(ARITH):
    """The spatial stepping loop for one arithmetic (``ARITH_*``), calling the step of that
    arithmetic only."""
    FMA = ARITH == ARITH_FMA
    PLAIN = ARITH == ARITH_PLAIN

    @njit(**_JIT)
    def advance(mode, p, q, tol, st, ist, y, f, K, y_old, Q, work, grid, grid_z, rec_t, rec_z):
        """Step on until the segment ends or Python is needed: the planar
        :func:`hipdyn.engines.kernels._make_advance` on 6 components (same return codes)."""
        c = p[P_C]
        t_bound = tol[U_BOUND]
        direction = tol[U_DIRECTION]
        pen_limit = tol[U_PEN_LIMIT]
        n_grid = grid.shape[0]
        cap = rec_t.shape[0]
        tmp = work[2:4]
        arith = ARITH
        while True:
            if FMA:
                t_old = _rk45_step6_fma(mode, p, q, tol, st, y, f, K, y_old, work, ist)
            elif PLAIN:
                t_old = _rk45_step6_plain(mode, p, q, tol, st, y, f, K, y_old, work, ist)
            else:
                t_old = _rk45_step6_blas(mode, p, q, tol, st, y, f, K, y_old, work, ist)
            if t_old != t_old:
                return TOO_SMALL_STEP
            ist[I_STEPS] += 1
            t = st[S_T]
            h = t - t_old
            finished = t - t_bound >= 0
            g = st[S_G]
            g_new = _penetration(y, c)
            st[S_G] = g_new
            code, t_out, have_q = _step_event(direction, g, g_new, t_old, t, y_old, K, Q, c, tmp, arith)
            if code < 0:
                return code
            active = code == 1
            i = ist[I_GRID]
            j = i
            while j < n_grid and grid[j] <= t_out:
                j += 1
            if j > i:
                if not have_q:
                    _dense_q(K, Q, arith)
                    have_q = True
                _dense_batch(grid, i, j, t_old, h, y_old, Q, grid_z, arith)
            ist[I_GRID] = j
            if active:
                if t <= t_out:
                    n = ist[I_REC]
                    rec_t[n] = t
                    for k in range(6):
                        rec_z[n, k] = y[k]
                    ist[I_REC] = n + 1
                if t_out < t:  # else y is the step's end state, on the new side by the crossing rule
                    _dense_eval(t_out, t_old, h, y_old, Q, y, tmp[1], arith)
                st[S_T] = t_out
                return EVENT
            n = ist[I_REC]
            rec_t[n] = t
            for k in range(6):
                rec_z[n, k] = y[k]
            ist[I_REC] = n + 1
            if not g_new <= pen_limit:
                return OUT_OF_BOUNDS
            if finished:
                return FINISHED
            if n + 1 >= cap:
                return BUFFER_FULL
            if ist[I_STEPS] >= ist[I_STOP]:
                return RUNNING

    return advance


#: the spatial stepping loop per arithmetic (``ARITH_*``)
_ADVANCE6 = {a: _make_advance6(a) for a in (ARITH_BLAS, ARITH_FMA, ARITH_PLAIN)}


# =========================================================================================
# arithmetic mode
# =========================================================================================

_MODE = None


def arithmetic_mode() -> str:
    """How the spatial twin forms the solve_ivp engine's dot products: ``"fma-loops"`` when
    the planar check (:func:`hipdyn.engines.kernels.arithmetic_mode`) and :func:`_self_check`
    find the loops bit-for-bit equal to numpy's ``np.dot`` on this machine, else ``"blas"``."""
    global _MODE
    if _MODE is None:
        _MODE = "fma-loops" if _planar.arithmetic_mode() == "fma-loops" and _self_check() else "blas"
    return _MODE


def _self_check(n=200, seed=20140907):
    """Compare the 6-component loops with numpy on the shapes and layouts of scipy's RK45 on
    a 6-vector: K[:s].T @ a[:s] (s = 1..7, the tableau and random coefficients), K.T @ P,
    Q @ p and the norm.  Stage values span 16 decades."""
    rng = np.random.default_rng(seed)
    q = np.empty((6, 4))
    out = np.empty(6)
    for _ in range(n):
        K = rng.normal(size=(7, 6)) * 10.0 ** rng.uniform(-8, 8, size=(7, 1))
        K *= 10.0 ** rng.uniform(-4, 4, size=(1, 6))
        for C in (RK_TAB, rng.normal(size=(8, 7))):
            for r in range(1, 8):
                got = np.array(_bsum4(K, C, r, r) + _chain2(K, C, r, r))
                if not np.array_equal(got, np.dot(K[:r].T, C[r, :r])):
                    return False
        _dense_q(K, q, ARITH_FMA)
        ref_q = K.T.dot(RK_P)
        if not np.array_equal(q, ref_q):
            return False
        pw = np.cumprod(np.tile(rng.uniform(), 4))
        _qp(ref_q, pw, out, ARITH_FMA)
        if not np.array_equal(out, np.dot(ref_q, pw)):
            return False
        v = rng.normal(size=6) * 10.0 ** rng.uniform(-8, 8, size=6)
        if _norm6(*v) != np.linalg.norm(v) / 2.0:
            return False
    return True


def arithmetic_code(setting: str) -> int:
    """The arithmetic (``ARITH_*``) of the setting ``solver.arithmetic`` for the spatial twin:
    ``"scipy"`` the FMA loops where :func:`arithmetic_mode` finds them equal to numpy's sums,
    else BLAS; ``"fast"`` the plain loops."""
    if setting == "scipy":
        return ARITH_FMA if arithmetic_mode() == "fma-loops" else ARITH_BLAS
    return _planar.arithmetic_code(setting)


def kernels_for(arith: int):
    """(start, advance) of the arithmetic ``arith`` (:func:`arithmetic_code`); ``start`` takes
    the arithmetic as its last argument."""
    return _start6, _ADVANCE6[arith]



# =========================================================================================
# Archard wear map (hipdyn.analysis.wear.wear_map)
# =========================================================================================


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
    and is skipped without the arc cosine.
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
            cp = nx * u[0, c] + ny * u[1, c] + nz * u[2, c]
            if cp <= cos_lim:
                continue
            if cp > 1.0:
                cp = 1.0
            x = r_b * math.acos(cp) * inv_a
            q = 1.0 - x * x
            if q > 0.0:
                depth[c] += ws * (pm * math.sqrt(q))
