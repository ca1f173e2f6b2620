"""The planar engine's numba kernels: a twin of ``solve_ivp(method="RK45")`` with contact events,
and the compiled right-hand sides.

The compiled engine (``solver.engine: compiled``, driven by :mod:`hipdyn.engines.compiled`)
integrates the same equations of motion
(article Eqs. 2-3, 8-10, with the contact laws of Eqs. 15-20 and the ISO 14242-1 inputs)
with the same method, step by step, as the default engine (:mod:`hipdyn.engines.scipy_rk45`):

* Dormand-Prince 5(4) with scipy's tableau (``RK45.A, B, C, E, P``), the same error norm
  (RMS of ``err / (atol + max(|y|, |y_new|) rtol)``), the same controller (SAFETY 0.9,
  MIN_FACTOR 0.2, MAX_FACTOR 10, exponent -1/5, no growth right after a rejection, the
  minimum step 10 ulp(t)), and scipy's ``select_initial_step`` at each segment start;
* events as ``solve_ivp`` handles them: a sign change of delta = r - c over an accepted
  step, in the event's direction (``g <= 0 <= g_new`` entering contact, ``g >= 0 >= g_new``
  leaving it), the root found by Brent's method (a line-by-line twin of scipy's
  ``brentq``, xtol = rtol = 4 eps, 100 iterations) on the step's dense output, terminal;
* the uniform output grid filled from the same quartic dense output (``RkDenseOutput``)
  at the grid times inside each step, as ``t_eval`` does.

Arithmetic (``solver.arithmetic``, :func:`arithmetic_code`; compile-time constants
``ARITH_*`` of the stepping loops, an argument of the shared helpers).

* ``scipy``: scipy's arithmetic, operation for operation.  Where scipy calls ``np.dot`` (the
  stage sums ``K[:s].T @ a``, the solution and error sums, the error norm, the dense output's
  ``Q = K.T @ P`` and ``Q @ p``) this module calls ``np.dot`` on arrays of the same shapes and
  layouts, which numba hands to BLAS as numpy does (``ARITH_BLAS``); elementwise operations
  are written out in numpy's order.  BLAS kernels sum in their own order, with fused
  multiply-adds, so a plain loop differs in the last bit.  Calling BLAS for 4-vectors costs
  more than the sums themselves, so when a self-check at the first run
  (:func:`arithmetic_mode`) finds that loops with fused multiply-adds in OpenBLAS's order
  (:func:`_bsum4` and friends) give numpy's ``np.dot`` results bit for bit on this machine,
  those loops are used instead (``ARITH_FMA``).  Either way the engine reproduces the default
  engine bit for bit where numba and numpy reach the same BLAS kernels.
* ``fast`` (``ARITH_PLAIN``): plain multiplies and adds in stage order (:func:`_psum4`,
  :func:`_norm4_plain`, the plain branches of the dense output), no BLAS and no self-check,
  and the right-hand side with 1/r and 1/m hoisted (:func:`_make_rhs_vals`): one step differs
  from scipy's by round-off.  The friction-induced stick-slip does not turn these last-bit
  differences into different cycles: over a whole walking cycle of the article's cases a and
  d, P_max (peak, mean) agrees with the scipy arithmetic within 1e-7 relative, the alpha
  range within 5e-7, the contact share exactly and the peak and mean |M| within 3.3e-4
  (``tests/test_engine_fast.py``), as perturbing the initial state by 1e-15..1e-9 changes no
  penetration sample by more than 0.1 % of its maximum.

The planar kernels live in this one file on purpose: numba's on-disk cache
(``cache=True``) is invalidated by the modification of the file that holds a function,
not of the files it calls, so a kernel split across files could load stale machine code.
The spatial kernels (:mod:`hipdyn.engines.spatial_kernels`) call the shared pieces here
(the dense output, the event root, the stage sums, the load); their cache entries carry the
stamp of this file too.  :func:`_penetration` and the dense output take a planar state of 4
or the spatial state of 6 components.
The right-hand-side kernels here are also the compiled right-hand sides that the default
engine calls from Python (:func:`hipdyn.engines.scipy_rk45.rhs_functions`); the plain-Python
right-hand sides of :class:`hipdyn.model.dynamics.Model` are their reference (tests check
they agree bit for bit).

The cache goes where numba puts it: ``__pycache__`` beside this file when that folder is
writable (an editable install: ``src/hipdyn/engines/__pycache__``, ignored by git), else the
user-wide cache; ``NUMBA_CACHE_DIR`` overrides both (set it before numba is imported).
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from ..model.contact import FRICTION_LAWS
from ..model.params import Case
from .base import CONTACT, FREE, blas_core  # noqa: F401  (blas_core: the BLAS scipy's arithmetic follows)

# -- layout of the parameter vector of one case (see pack_params) ------------------------
P_M, P_C, P_RJ, P_K, P_DAMP, P_CF, P_CD, P_V0, P_XI, P_INV_V0SQ, P_G, P_INV_M = range(12)
P_PERIOD, P_OMEGA_COEF, P_W, P_NBREAKS = 12, 13, 14, 15
# readings of the printed equations: friction law code (FRICTION_LAWS), Eq. 19 sign twice
# (1/0), friction in the equations of motion (1/0), Eq. 13 as printed (1/0)
P_LAW, P_TWICE, P_TRANSLATION, P_ALPHA_PRINTED = 16, 17, 18, 19
P_BREAKS = 20  # then n_breaks breaks, then 4 coefficients per piece

# return codes of advance (_make_advance)
RUNNING, FINISHED, EVENT, BUFFER_FULL = 0, 1, 2, 3
TOO_SMALL_STEP, ROOT_SIGN, ROOT_NOT_CONVERGED, ROOT_NAN = -1, -2, -3, -4
# an accepted step beyond the penetration bound tol[T_PEN_LIMIT], or with a NaN position
OUT_OF_BOUNDS = -5

# layout of the float state st and the integer state ist of advance
S_T, S_H_ABS, S_G = 0, 1, 2
I_GRID, I_REC, I_STEPS, I_NFEV, I_STOP = 0, 1, 2, 3, 4
# layout of the solver settings vector tol
T_RTOL, T_ATOL, T_MAX_STEP, T_BOUND, T_DIRECTION, T_ARITH, T_PEN_LIMIT = 0, 1, 5, 6, 7, 8, 9

# the arithmetic of the sums (tol[T_ARITH], :func:`arithmetic_code`): np.dot (BLAS) as scipy
# calls it; loops in OpenBLAS's order with FMAs (scipy's bits where the self-check passes);
# plain loops in a fixed order (solver.arithmetic: fast)
ARITH_BLAS, ARITH_FMA, ARITH_PLAIN = 0, 1, 2
#: the name of each arithmetic, as datasets record it
ARITH_NAMES = {ARITH_BLAS: "blas", ARITH_FMA: "fma-loops", ARITH_PLAIN: "plain-loops"}

# scipy.integrate._ivp.rk (RK45 = Dormand-Prince 5(4)) and common
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
ERROR_EXPONENT = -1 / (4 + 1)  # -1 / (error_estimator_order + 1)
EPS = np.finfo(float).eps
RK_C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1])
RK_A = np.array([
    [0, 0, 0, 0, 0],
    [1 / 5, 0, 0, 0, 0],
    [3 / 40, 9 / 40, 0, 0, 0],
    [44 / 45, -56 / 15, 32 / 9, 0, 0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
])
RK_B = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
RK_E = np.array([-71 / 57600, 0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
# the stage sums' coefficients as rows of one table: row s = 1..5 is RK_A[s] (s terms),
# row 6 RK_B (6 terms), row 7 RK_E (7 terms), zero-padded; row r always has r terms
RK_TAB = np.zeros((8, 7))
RK_TAB[1:6, :5] = RK_A[1:]
RK_TAB[6, :6] = RK_B
RK_TAB[7, :] = RK_E
RK_P = np.array([
    [1, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
    [0, 0, 0, 0],
    [0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
    [0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
    [0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
    [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
    [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
])

_JIT = {"cache": True, "error_model": "numpy"}
# kernels that take arrays but never allocate: no reference counting of their arguments
_JIT_NO_NRT = dict(_JIT, _nrt=False)
# the right-hand side and the stage sums, inlined into the steppers by numba itself: numba
# compiles every jitted function on its own, and LLVM did not inline these calls, which
# kept the stage sums and the right-hand side from overlapping in the CPU (inlined, the
# planar step takes a quarter to a third less time, the spatial one 10-25 % less).
# Inlining changes no operation: the steps are the same to the bit
# (tests/test_engine_compiled.py, benchmarks/RESULTS.md).  Inlining the load, omega or the
# scalar helpers as well made the step slower (code size).
_JIT_INLINE = dict(_JIT_NO_NRT, inline="always")


def pack_params(case: Case, v_imp: float = 1.0) -> np.ndarray:
    """The constants of one case as one float vector (layout ``P_*``), SI units.

    ``P_DAMP`` holds h / max(v_imp, floor) of the normal force law (Eq. 17) for the impact
    velocity ``v_imp`` [m s-1] of the current contact.  The model's readings enter as
    :class:`hipdyn.model.dynamics.Model` takes them: Eq. 10 as printed is m = 1 and
    g -> m g in the equations of motion, the spin sign of Eq. 7 multiplies ``P_RJ``.
    """
    cyc = case.cycle
    fr = case.friction
    breaks = np.asarray(cyc.breaks, dtype=float)
    coefs = np.asarray(cyc.coefficients, dtype=float)
    w = 2.0 * math.pi / cyc.period
    printed_motion = case.equations.motion == "printed"
    m_eom = 1.0 if printed_motion else case.mass
    head = np.array([
        m_eom,
        case.geometry.clearance,
        case.kinematics.spin_sign * case.ball_radius,
        case.stiffness,
        case.contact.hysteresis_factor / max(v_imp, case.contact.impact_velocity_floor),
        fr.static,
        fr.dynamic,
        fr.stribeck_velocity,
        fr.decay,
        1.0 / (fr.stribeck_velocity * fr.stribeck_velocity),
        case.mass * case.gravity if printed_motion else case.gravity,
        1.0 / m_eom,
        cyc.period,
        -cyc.flexion_amplitude * w,
        w,
        float(breaks.size),
        float(FRICTION_LAWS[fr.law]),
        1.0 if fr.sign == "twice" else 0.0,
        1.0 if fr.acts_on == "translation_and_moment" else 0.0,
        1.0 if case.kinematics.alpha_dot == "printed" else 0.0,
    ])
    return np.concatenate([head, breaks, coefs.ravel()])


def with_impact_velocity(case: Case, p: np.ndarray, v_imp: float) -> np.ndarray:
    """A copy of the parameter vector ``p`` for a contact entered at ``v_imp`` [m s-1]."""
    q = p.copy()
    q[P_DAMP] = case.contact.hysteresis_factor / max(v_imp, case.contact.impact_velocity_floor)
    return q


# =========================================================================================
# physics: the same arithmetic, in the same order, as hipdyn.model.dynamics / .iso14242
# =========================================================================================


@njit(**_JIT_NO_NRT)
def load(t, p):
    """ISO 14242-1 axial load f_y(t) [N]: periodic PCHIP by bisection + Horner
    (:meth:`hipdyn.model.iso14242.WalkingCycle.load`)."""
    tm = t
    if t < 0.0 or t >= p[P_PERIOD]:  # t % period is t itself inside the first period
        tm = t % p[P_PERIOD]
    nb = int(p[P_NBREAKS])
    lo = 0
    hi = nb
    while lo < hi:  # bisect.bisect_right
        mid = (lo + hi) // 2
        if tm < p[P_BREAKS + mid]:
            hi = mid
        else:
            lo = mid + 1
    i = lo - 1
    c = P_BREAKS + nb + 4 * i
    d = tm - p[P_BREAKS + i]
    return ((p[c] * d + p[c + 1]) * d + p[c + 2]) * d + p[c + 3]


@njit(**_JIT_NO_NRT)
def omega(t, p):
    """Ball angular velocity omega = d theta / dt [rad s-1] (article Fig. 7b)."""
    return p[P_OMEGA_COEF] * math.sin(p[P_W] * t)


@njit(**_JIT_INLINE)
def _mu_of_speed(a, p):
    """The friction coefficient |mu| at the sliding speed ``a`` = |v_t| >= 0 [m s-1] (Eqs.
    19-20) by ``friction.law`` (code ``P_LAW``): 0 Stribeck, 1 Stribeck as printed (the
    low-speed branch times |v_t|), 2 c_d tanh(|v_t| / v0); shared by the planar and spatial
    right-hand sides, the operations of :mod:`hipdyn.model.contact`."""
    v0 = p[P_V0]
    cf = p[P_CF]
    cd = p[P_CD]
    law = p[P_LAW]
    if law == 2.0:  # coulomb_tanh
        return cd * math.tanh(a / v0)
    if a < v0:
        d = a - v0
        mu = cf * (1.0 - d * d * p[P_INV_V0SQ])
        if law == 1.0:  # stribeck_printed: times v_t, not sgn(v_t)
            mu = mu * a
        return mu
    return cd + (cf - cd) * math.exp(-p[P_XI] * (a - v0))


@njit(**_JIT)
def _rhs(mode, t, y, p, out):
    """Right-hand side of the state ``y`` into ``out`` [m s-1, m s-2]: :func:`_rhs_vals`."""
    out[0], out[1], out[2], out[3] = _rhs_vals(mode, t, y[0], y[1], y[2], y[3], p)


def _make_rhs_vals(FAST):
    """The right-hand side of the steppers; ``FAST`` (compile-time) multiplies by 1 / r and
    1 / m where the exact variant divides by r and m, as :class:`hipdyn.model.dynamics.Model`
    does (the same equations, other roundings: ``solver.arithmetic: fast`` only)."""

    @njit(**_JIT_INLINE)
    def rhs_vals(mode, t, x, yy, vx, vy, p):
        """Right-hand side (x', y', vx', vy') [m s-1, m s-2] of the state (x, yy, vx, vy)
        [m, m s-1] (Eqs. 8-10), as a tuple (no array, no reference counting in the stepper).

        Free flight: m z'' = f - m g.  Contact: F_n = K delta^1.5 (1 + h delta_dot / v_imp),
        never negative (Eqs. 15-17); F_t = -mu(v_t) F_n with the Stribeck law (Eqs. 19-20)
        and v_t = r alpha_dot + R_j omega (Eq. 7); force on the ball -F_n n + F_t t.
        """
        if mode == FREE:
            return vx, vy, 0.0, load(t, p) * p[P_INV_M] - p[P_G]
        r = math.sqrt(x * x + yy * yy)
        if FAST:
            inv_r = 1.0 / r
            nx = x * inv_r
            ny = yy * inv_r
        else:
            nx = x / r
            ny = yy / r
        delta = r - p[P_C]
        if delta > 0.0:
            rdot = nx * vx + ny * vy
            fn = p[P_K] * delta * math.sqrt(delta) * (1.0 + p[P_DAMP] * rdot)
            if fn < 0.0:
                fn = 0.0
        else:
            fn = 0.0
        rel = nx * vy - ny * vx
        if p[P_ALPHA_PRINTED] != 0.0:  # Eq. 13 as printed: alpha_dot carries a factor x^2
            rel = rel * x * x
        vt = rel + p[P_RJ] * omega(t, p)
        a = vt if vt >= 0.0 else -vt
        mu = _mu_of_speed(a, p)
        if p[P_TWICE] != 0.0:  # Eq. 19 as printed: F_t = -|mu| F_n
            ft = -mu * fn
        else:
            ft = -mu * fn if vt >= 0.0 else mu * fn
        if p[P_TRANSLATION] == 0.0:  # friction acts on the moment only
            ft = 0.0
        if FAST:
            inv_m = p[P_INV_M]
            return vx, vy, (-fn * nx - ft * ny) * inv_m, (load(t, p) - fn * ny + ft * nx) * inv_m - p[P_G]
        m = p[P_M]
        return vx, vy, (-fn * nx - ft * ny) / m, (load(t, p) - fn * ny + ft * nx) / m - p[P_G]

    return rhs_vals


#: the right-hand side of the scipy arithmetic and of the solve_ivp engine's compiled calls
#: (bit for bit :class:`hipdyn.model.dynamics.Model`'s), and that of ``solver.arithmetic: fast``
_rhs_vals = _make_rhs_vals(False)
_rhs_vals_fast = _make_rhs_vals(True)


@njit(**_JIT)
def rhs_free(t, z, p):
    """Free-flight right-hand side as a new array (called from Python by the default
    engine) [m s-1, m s-2]."""
    out = np.empty(4)
    _rhs(FREE, t, z, p, out)
    return out


@njit(**_JIT)
def rhs_contact(t, z, p):
    """Contact right-hand side as a new array (called from Python by the default
    engine); ``p`` from :func:`with_impact_velocity` [m s-1, m s-2]."""
    out = np.empty(4)
    _rhs(CONTACT, t, z, p, out)
    return out


@njit(**_JIT)
def rhs_free_into(t, z, p, out):
    """Free-flight right-hand side into ``out`` (called from Python by the default engine,
    which allocates ``out``: cheaper than returning a new array from numba)."""
    _rhs(FREE, t, z, p, out)


@njit(**_JIT)
def rhs_contact_into(t, z, p, out):
    """Contact right-hand side into ``out``; ``p`` from :func:`with_impact_velocity`."""
    _rhs(CONTACT, t, z, p, out)


@njit(**_JIT_NO_NRT)
def _penetration(y, c):
    """Event function delta = r - c [m] (Eq. 4).  A state of 6 components is the spatial
    engine's [x, y, vx, vy, z, vz] (:mod:`hipdyn.engines.spatial_kernels`), r = |(x, y, z)|."""
    if y.shape[0] == 6:
        return math.sqrt(y[0] * y[0] + y[1] * y[1] + y[4] * y[4]) - c
    return math.sqrt(y[0] * y[0] + y[1] * y[1]) - c


# =========================================================================================
# the integrator: scipy's RK45 and solve_ivp's event and t_eval handling, in numba
# =========================================================================================


@njit(**_JIT)
def _pymin(a, b):
    """Python's min(a, b) (keeps a unless b < a; NaN-faithful)."""
    return b if b < a else a


@njit(**_JIT)
def _pymax(a, b):
    """Python's max(a, b) (keeps a unless b > a; NaN-faithful)."""
    return b if b > a else a


@njit(**_JIT)
def _npmax(a, b):
    """np.maximum(a, b) (NaN-propagating)."""
    if a != a or b != b:
        return a + b
    return a if a >= b else b


@intrinsic
def _fma(typingctx, a, b, c):
    """Fused multiply-add a * b + c with one rounding (llvm.fma.f64)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.DoubleType(), [ir.DoubleType()] * 3)
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.fma.f64")
        return builder.call(fn, args)

    return sig, codegen


@njit(**_JIT_INLINE)
def _bsum4(K, C, r, n):
    """np.dot(K[:n].T, C[r, :n]) as a 4-tuple, in OpenBLAS dgemv_n's order: per state
    component, column blocks of 4 (FMA chain 1, 0, 2, 3), then of 2 (one FMA), then 1 (a
    product), the blocks added to y = 0.  Used only when :func:`arithmetic_mode` has
    checked it against np.dot.

    The four components' chains are interleaved, so that they overlap in the CPU instead
    of waiting on each other (2.5x faster than one component at a time, same bits).  A
    tuple and a row index instead of arrays and slices: each view of a numba array costs
    an atomic reference-count update, which was about half the time of a step."""
    y0 = 0.0
    y1 = 0.0
    y2 = 0.0
    y3 = 0.0
    j = 0
    while n - j >= 4:
        a0 = C[r, j]
        a1 = C[r, j + 1]
        a2 = C[r, j + 2]
        a3 = C[r, j + 3]
        b0 = K[j + 1, 0] * a1
        b1 = K[j + 1, 1] * a1
        b2 = K[j + 1, 2] * a1
        b3 = K[j + 1, 3] * a1
        b0 = _fma(K[j, 0], a0, b0)
        b1 = _fma(K[j, 1], a0, b1)
        b2 = _fma(K[j, 2], a0, b2)
        b3 = _fma(K[j, 3], a0, b3)
        b0 = _fma(K[j + 2, 0], a2, b0)
        b1 = _fma(K[j + 2, 1], a2, b1)
        b2 = _fma(K[j + 2, 2], a2, b2)
        b3 = _fma(K[j + 2, 3], a2, b3)
        b0 = _fma(K[j + 3, 0], a3, b0)
        b1 = _fma(K[j + 3, 1], a3, b1)
        b2 = _fma(K[j + 3, 2], a3, b2)
        b3 = _fma(K[j + 3, 3], a3, b3)
        y0 = y0 + b0
        y1 = y1 + b1
        y2 = y2 + b2
        y3 = y3 + b3
        j += 4
    if n - j >= 2:
        a0 = C[r, j]
        a1 = C[r, j + 1]
        y0 = y0 + _fma(K[j, 0], a0, K[j + 1, 0] * a1)
        y1 = y1 + _fma(K[j, 1], a0, K[j + 1, 1] * a1)
        y2 = y2 + _fma(K[j, 2], a0, K[j + 1, 2] * a1)
        y3 = y3 + _fma(K[j, 3], a0, K[j + 1, 3] * a1)
        j += 2
    if n - j == 1:
        a0 = C[r, j]
        y0 = y0 + K[j, 0] * a0
        y1 = y1 + K[j, 1] * a0
        y2 = y2 + K[j, 2] * a0
        y3 = y3 + K[j, 3] * a0
    return y0, y1, y2, y3


@njit(**_JIT)
def _stage_blas(K, C, r, n, out):
    """np.dot(K[:n].T, C[r, :n]) by BLAS into ``out``, returned as a 4-tuple."""
    np.dot(K[:n].T, C[r, :n], out)
    return out[0], out[1], out[2], out[3]


@njit(**_JIT_INLINE)
def _psum4(K, C, r, n):
    """sum over j < n of K[j] C[r, j] as a 4-tuple with plain multiplies and adds, in stage
    order (``solver.arithmetic: fast``; no BLAS, no FMA, the same bits on every machine
    whose numba compiles IEEE double arithmetic without contraction)."""
    a = C[r, 0]
    y0 = K[0, 0] * a
    y1 = K[0, 1] * a
    y2 = K[0, 2] * a
    y3 = K[0, 3] * a
    for j in range(1, n):
        a = C[r, j]
        y0 = y0 + K[j, 0] * a
        y1 = y1 + K[j, 1] * a
        y2 = y2 + K[j, 2] * a
        y3 = y3 + K[j, 3] * a
    return y0, y1, y2, y3


@njit(**_JIT_NO_NRT)
def _norm4_plain(x0, x1, x2, x3):
    """:func:`_norm` of the 4-vector (x0, x1, x2, x3) with plain multiplies and adds."""
    return math.sqrt(x0 * x0 + x1 * x1 + x2 * x2 + x3 * x3) / 2.0


@njit(**_JIT_NO_NRT)
def _norm4(x0, x1, x2, x3):
    """:func:`_norm` of the 4-vector (x0, x1, x2, x3) from scalars, ddot's order (an FMA
    chain; checked by :func:`arithmetic_mode`)."""
    s = x0 * x0
    s = _fma(x1, x1, s)
    s = _fma(x2, x2, s)
    s = _fma(x3, x3, s)
    return math.sqrt(s) / 2.0


@njit(**_JIT)
def _norm4_blas(x0, x1, x2, x3, v):
    """:func:`_norm` of the 4-vector (x0, x1, x2, x3) by BLAS (ddot), through ``v``."""
    v[0] = x0
    v[1] = x1
    v[2] = x2
    v[3] = x3
    return _norm(v, False)


@njit(**_JIT)
def _norm(x, arith):
    """scipy.integrate._ivp.common.norm: ``np.linalg.norm(x) / x.size ** 0.5`` of a
    4-vector (norm = sqrt(x.dot(x))) in the arithmetic ``arith`` (``ARITH_*``):
    :func:`_norm4` (the self-check tests it through here), :func:`_norm4_plain`, or
    BLAS's ddot."""
    if arith == ARITH_FMA:
        return _norm4(x[0], x[1], x[2], x[3])
    if arith == ARITH_PLAIN:
        return _norm4_plain(x[0], x[1], x[2], x[3])
    return math.sqrt(np.dot(x, x)) / 2.0


@njit(**_JIT)
def _select_initial_step(mode, p, t0, y0, f0, t_bound, max_step, rtol, atol, work, arith):
    """scipy.integrate._ivp.common.select_initial_step (error estimator order 4,
    direction +1); one right-hand-side evaluation."""
    interval_length = abs(t_bound - t0)
    if interval_length == 0.0:
        return 0.0
    scale = work[0]
    tmp = work[1]
    y1 = work[2]
    f1 = work[3]
    for i in range(4):
        scale[i] = atol[i] + abs(y0[i]) * rtol
    for i in range(4):
        tmp[i] = y0[i] / scale[i]
    d0 = _norm(tmp, arith)
    for i in range(4):
        tmp[i] = f0[i] / scale[i]
    d1 = _norm(tmp, arith)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = _pymin(h0, interval_length)
    for i in range(4):
        y1[i] = y0[i] + h0 * 1.0 * f0[i]
    _rhs(mode, t0 + h0 * 1.0, y1, p, f1)
    for i in range(4):
        tmp[i] = (f1[i] - f0[i]) / scale[i]
    d2 = _norm(tmp, arith) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = _pymax(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / _pymax(d1, d2)) ** (1 / (4 + 1))
    return _pymin(_pymin(_pymin(100 * h0, h1), interval_length), max_step)


def _make_rk45_step(ARITH):
    """The compiled step for one arithmetic ``ARITH`` (``ARITH_*``), a compile-time
    constant: numba drops the other branches, so the loop variants call no BLAS, allocate
    nothing and are compiled without reference counting (``_nrt=False``: their array
    arguments cost no atomic updates).  numba caches the closures apart (their cache key
    holds the captured values, plain bools)."""
    FMA = ARITH == ARITH_FMA
    PLAIN = ARITH == ARITH_PLAIN

    @njit(**(_JIT if ARITH == ARITH_BLAS else _JIT_NO_NRT))
    def rk45_step(mode, p, tol, st, y, f, K, y_old, work, ist):
        """One accepted step of scipy's ``RungeKutta._step_impl`` and ``rk_step`` for RK45
        (direction +1).

        On success y, f, st[S_T], st[S_H_ABS] hold the new state and y_old the old one;
        returns the old time, or NaN when the step size fell below 10 ulp(t).  The state is
        held in scalars and arrays are indexed, never sliced (a slice is a new array view with
        an atomic reference count); the arithmetic is that of scipy's array code, element by
        element.  ``work[3]`` is the scratch vector of the BLAS path.
        """
        t = st[S_T]
        rtol = tol[T_RTOL]
        max_step = tol[T_MAX_STEP]
        t_bound = tol[T_BOUND]
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        h_abs = st[S_H_ABS]
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        y0 = y[0]
        y1 = y[1]
        y2 = y[2]
        y3 = y[3]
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
            # rk_step: dy = np.dot(K[:s].T, a[:s]) * h; K[s] = fun(t + c h, y + dy)
            K[0, 0] = f[0]
            K[0, 1] = f[1]
            K[0, 2] = f[2]
            K[0, 3] = f[3]
            for s in range(1, 6):
                if FMA:
                    d0, d1, d2, d3 = _bsum4(K, RK_TAB, s, s)
                elif PLAIN:
                    d0, d1, d2, d3 = _psum4(K, RK_TAB, s, s)
                else:
                    d0, d1, d2, d3 = _stage_blas(K, RK_TAB, s, s, work[3])
                if PLAIN:
                    k0, k1, k2, k3 = _rhs_vals_fast(mode, t + RK_C[s] * h, y0 + d0 * h, y1 + d1 * h, y2 + d2 * h,
                                                    y3 + d3 * h, p)
                else:
                    k0, k1, k2, k3 = _rhs_vals(mode, t + RK_C[s] * h, y0 + d0 * h, y1 + d1 * h, y2 + d2 * h,
                                               y3 + d3 * h, p)
                K[s, 0] = k0
                K[s, 1] = k1
                K[s, 2] = k2
                K[s, 3] = k3
            # y_new = y + h * np.dot(K[:-1].T, B)
            if FMA:
                d0, d1, d2, d3 = _bsum4(K, RK_TAB, 6, 6)
            elif PLAIN:
                d0, d1, d2, d3 = _psum4(K, RK_TAB, 6, 6)
            else:
                d0, d1, d2, d3 = _stage_blas(K, RK_TAB, 6, 6, work[3])
            n0 = y0 + h * d0
            n1 = y1 + h * d1
            n2 = y2 + h * d2
            n3 = y3 + h * d3
            if PLAIN:
                k0, k1, k2, k3 = _rhs_vals_fast(mode, t + h, n0, n1, n2, n3, p)
            else:
                k0, k1, k2, k3 = _rhs_vals(mode, t + h, n0, n1, n2, n3, p)
            K[6, 0] = k0
            K[6, 1] = k1
            K[6, 2] = k2
            K[6, 3] = k3
            ist[I_NFEV] += 6
            # error norm: norm(np.dot(K.T, E) * h / scale), scale = atol + max(|y|, |y_new|) rtol
            if FMA:
                d0, d1, d2, d3 = _bsum4(K, RK_TAB, 7, 7)
            elif PLAIN:
                d0, d1, d2, d3 = _psum4(K, RK_TAB, 7, 7)
            else:
                d0, d1, d2, d3 = _stage_blas(K, RK_TAB, 7, 7, work[3])
            e0 = d0 * h / (tol[T_ATOL] + _npmax(abs(y0), abs(n0)) * rtol)
            e1 = d1 * h / (tol[T_ATOL + 1] + _npmax(abs(y1), abs(n1)) * rtol)
            e2 = d2 * h / (tol[T_ATOL + 2] + _npmax(abs(y2), abs(n2)) * rtol)
            e3 = d3 * h / (tol[T_ATOL + 3] + _npmax(abs(y3), abs(n3)) * rtol)
            if FMA:
                error_norm = _norm4(e0, e1, e2, e3)
            elif PLAIN:
                error_norm = _norm4_plain(e0, e1, e2, e3)
            else:
                error_norm = _norm4_blas(e0, e1, e2, e3, work[3])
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
        y_old[0] = y0
        y_old[1] = y1
        y_old[2] = y2
        y_old[3] = y3
        y[0] = n0
        y[1] = n1
        y[2] = n2
        y[3] = n3
        f[0] = k0
        f[1] = k1
        f[2] = k2
        f[3] = k3
        st[S_T] = t_new
        st[S_H_ABS] = h_abs
        return t

    return rk45_step


_rk45_step_blas = _make_rk45_step(ARITH_BLAS)
_rk45_step_fma = _make_rk45_step(ARITH_FMA)
_rk45_step_plain = _make_rk45_step(ARITH_PLAIN)


@njit(**_JIT)
def _dense_q(K, Q, arith):
    """Q = K.T.dot(P) of RK45's dense output (``_dense_output_impl``) in the arithmetic
    ``arith``; gemm's order for this size is an FMA chain over the 7 stages (for 4 and 6
    state components), the plain loops sum the stages in order."""
    if arith == ARITH_FMA:
        for i in range(Q.shape[0]):
            for k in range(4):
                acc = K[0, i] * RK_P[0, k]
                for j in range(1, 7):
                    acc = _fma(K[j, i], RK_P[j, k], acc)
                Q[i, k] = acc
    elif arith == ARITH_PLAIN:
        for i in range(Q.shape[0]):
            for k in range(4):
                acc = K[0, i] * RK_P[0, k]
                for j in range(1, 7):
                    acc = acc + K[j, i] * RK_P[j, k]
                Q[i, k] = acc
    else:
        np.dot(K.T, RK_P, Q)


@njit(**_JIT)
def _qp(Q, pw, out, arith):
    """out = np.dot(Q, pw[:4]) for the powers pw (dgemv_t's order: (q0 p0 + q2 p2) + (q1 p1 + q3 p3),
    for 4 and 6 rows; the plain loops sum q0 p0 + q1 p1 + q2 p2 + q3 p3 in order)."""
    if arith == ARITH_FMA:
        for i in range(Q.shape[0]):
            out[i] = (Q[i, 0] * pw[0] + Q[i, 2] * pw[2]) + (Q[i, 1] * pw[1] + Q[i, 3] * pw[3])
    elif arith == ARITH_PLAIN:
        for i in range(Q.shape[0]):
            out[i] = Q[i, 0] * pw[0] + Q[i, 1] * pw[1] + Q[i, 2] * pw[2] + Q[i, 3] * pw[3]
    else:
        np.dot(Q, pw[:4], out)


@njit(**_JIT)
def _dense_eval(t, t_old, h, y_old, Q, out, pw, arith):
    """RkDenseOutput(t_old, t_old + h, y_old, Q)(t) for a scalar t into ``out``:
    x = (t - t_old) / h, p = cumprod([x] * 4), y = h * np.dot(Q, p) + y_old."""
    x = (t - t_old) / h
    pw[0] = x
    pw[1] = pw[0] * x
    pw[2] = pw[1] * x
    pw[3] = pw[2] * x
    _qp(Q, pw, out, arith)
    for i in range(out.shape[0]):
        out[i] = h * out[i] + y_old[i]


@njit(**_JIT)
def _dense_batch(times, i0, i1, t_old, h, y_old, Q, grid_z, arith):
    """RkDenseOutput(...)(times[i0:i1]) into grid_z[i0:i1] (the ``t_eval`` call: one
    matrix product for the batch, as numpy does; point by point with :func:`_dense_eval`'s
    plain loops in the plain arithmetic)."""
    if arith == ARITH_PLAIN:
        for j in range(i0, i1):
            x = (times[j] - t_old) / h
            x2 = x * x
            x3 = x2 * x
            x4 = x3 * x
            for i in range(grid_z.shape[1]):
                grid_z[j, i] = h * (Q[i, 0] * x + Q[i, 1] * x2 + Q[i, 2] * x3 + Q[i, 3] * x4) + y_old[i]
        return
    m = i1 - i0
    pw = np.empty((4, m))
    for j in range(m):
        x = (times[i0 + j] - t_old) / h
        pw[0, j] = x
        pw[1, j] = pw[0, j] * x
        pw[2, j] = pw[1, j] * x
        pw[3, j] = pw[2, j] * x
    yy = np.dot(Q, pw)
    for j in range(m):
        for i in range(grid_z.shape[1]):
            grid_z[i0 + j, i] = h * yy[i, j] + y_old[i]


@njit(**_JIT)
def _event_at(t, t_old, h, y_old, Q, c, tmp, arith):
    """delta(t) on the dense output in the arithmetic ``arith``; NaN is passed through."""
    _dense_eval(t, t_old, h, y_old, Q, tmp[0], tmp[1], arith)
    return _penetration(tmp[0], c)


@njit(**_JIT)
def _brentq(xa, xb, t_old, h, y_old, Q, c, tmp, arith):
    """scipy.optimize.brentq (scipy/optimize/Zeros/brentq.c) of delta on the dense
    output over [xa, xb], xtol = rtol = 4 eps, 100 iterations.

    Returns (root, code): code 0 converged, ROOT_SIGN, ROOT_NOT_CONVERGED or ROOT_NAN.
    """
    xtol = 4 * EPS
    rtol = 4 * EPS
    xpre = xa
    xcur = xb
    xblk = 0.0
    fblk = 0.0
    spre = 0.0
    scur = 0.0
    fpre = _event_at(xpre, t_old, h, y_old, Q, c, tmp, arith)
    if fpre != fpre:
        return xpre, ROOT_NAN
    fcur = _event_at(xcur, t_old, h, y_old, Q, c, tmp, arith)
    if fcur != fcur:
        return xcur, ROOT_NAN
    if fpre == 0:
        return xpre, 0
    if fcur == 0:
        return xcur, 0
    if (fpre < 0) == (fcur < 0):  # signbit (fpre, fcur are nonzero here)
        return 0.0, ROOT_SIGN
    for _ in range(100):
        if fpre != 0 and fcur != 0 and ((fpre < 0) != (fcur < 0)):
            xblk = xpre
            fblk = fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre = xcur
            xcur = xblk
            xblk = xpre
            fpre = fcur
            fcur = fblk
            fblk = fpre
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur, 0
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre = scur
                scur = stry
            else:
                spre = sbis
                scur = sbis
        else:
            spre = sbis
            scur = sbis
        xpre = xcur
        fpre = fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0 else -delta
        fcur = _event_at(xcur, t_old, h, y_old, Q, c, tmp, arith)
        if fcur != fcur:
            return xcur, ROOT_NAN
    return xcur, ROOT_NOT_CONVERGED


@njit(**_JIT)
def _root_past(root, t, direction, t_old, h, y_old, Q, c, tmp, arith):
    """The event time: the Brent root ``root`` of delta on the step's dense output, moved
    onto the side the event leads to (delta > 0 after an impact, ``direction`` +1; delta < 0
    after a separation, -1) when it lies on the other side or on zero.

    Brent's root is within its tolerance tol = 4 eps (1 + |root|) [s] of the crossing, on
    either side.  A root on the side it left starts the next segment there: a separation state
    with delta = +1e-18 m starts a free flight that is already "in contact".  So the root is
    moved to root + tol, root + 2 tol, root + 4 tol, ... up to the step's end ``t`` (where
    delta is on the new side), the first of these on the new side.  Each segment then starts
    strictly on its own side of delta = 0, and a sign change of delta over a step, in the
    event's direction, is the only event rule (:mod:`hipdyn.engines.base`).
    """
    if direction * _event_at(root, t_old, h, y_old, Q, c, tmp, arith) > 0:
        return root
    step = 4 * EPS * (1.0 + abs(root))
    x = root + step
    while x < t:
        if direction * _event_at(x, t_old, h, y_old, Q, c, tmp, arith) > 0:
            return x
        step = 2.0 * step
        x = root + step
    return t


@njit(**_JIT)
def _step_event(direction, g, g_new, t_old, t, y_old, K, Q, c, tmp, arith):
    """The event test of one accepted step from ``t_old`` to ``t`` [s], with delta = ``g`` at
    its start and ``g_new`` at its end [m] (:mod:`hipdyn.engines.base`): returns
    (code, t_out, have_q).  code 1: a crossing in the segment's direction (delta from <= 0 to
    > 0 in free flight, ``direction`` +1; from >= 0 to < 0 in contact, -1), t_out the event
    time (:func:`_root_past`) and Q the step's dense output; code 0: no event, t_out = t; a
    negative code: the root failed (ROOT_*).  ``arith``: the arithmetic of the dense output
    (``ARITH_*``).  Shared by the planar and spatial loops."""
    if not (direction * g <= 0 and direction * g_new > 0):
        return 0, t, False
    h = t - t_old
    _dense_q(K, Q, arith)
    root, code = _brentq(t_old, t, t_old, h, y_old, Q, c, tmp, arith)
    if code != 0:
        return code, t, True
    return 1, _root_past(root, t, direction, t_old, h, y_old, Q, c, tmp, arith), True


@njit(**_JIT)
def _start(mode, p, tol, st, y, f, work, ist):
    """A segment's solver start: f = fun(t0, y0), the initial step, g = delta(y0)
    (RungeKutta.__init__ and the event set-up of solve_ivp)."""
    _rhs(mode, st[S_T], y, p, f)
    st[S_H_ABS] = _select_initial_step(
        mode, p, st[S_T], y, f, tol[T_BOUND], tol[T_MAX_STEP], tol[T_RTOL], tol[T_ATOL:T_ATOL + 4], work,
        int(tol[T_ARITH]),
    )
    ist[I_NFEV] += 2
    st[S_G] = _penetration(y, p[P_C])


def _make_advance(ARITH):
    """:func:`advance` for one arithmetic ``ARITH`` (``ARITH_*``), calling the step of that
    arithmetic only (so a process compiles the BLAS variant only when it uses it)."""
    FMA = ARITH == ARITH_FMA
    PLAIN = ARITH == ARITH_PLAIN

    @njit(**_JIT)
    def advance(mode, p, tol, st, ist, y, f, K, y_old, Q, work, grid, grid_z, rec_t, rec_z):
        """Step on until the segment ends or Python is needed.

        Per accepted step, in solve_ivp's order: the step (recorded with the step count),
        the event check and root, the output grid times up to the step's end (or the root).
        Returns FINISHED (t reached t_bound), EVENT (state set to the root), BUFFER_FULL
        (rec_* full), RUNNING (ist[I_STOP] steps reached: budgets and progress), or a
        failure code: OUT_OF_BOUNDS when a recorded step that ends no segment penetrates
        deeper than ``tol[T_PEN_LIMIT]`` [m] or has a state that is not finite (the step is
        the last one recorded).  ``tol[T_ARITH]`` must match the variant (:data:`_ADVANCE`).
        """
        c = p[P_C]
        t_bound = tol[T_BOUND]
        direction = tol[T_DIRECTION]
        pen_limit = tol[T_PEN_LIMIT]
        n_grid = grid.shape[0]
        cap = rec_t.shape[0]
        tmp = work[2:4]
        arith = ARITH
        while True:
            # FMA and PLAIN are compile-time constants: numba drops the other branches
            # before typing (the closure captures only bools and an int, which keeps numba's
            # cache key stable)
            if FMA:
                t_old = _rk45_step_fma(mode, p, tol, st, y, f, K, y_old, work, ist)
            elif PLAIN:
                t_old = _rk45_step_plain(mode, p, tol, st, y, f, K, y_old, work, ist)
            else:
                t_old = _rk45_step_blas(mode, p, tol, st, y, f, K, y_old, work, ist)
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
                if t <= t_out:  # the step is not beyond the root: it stays in the record
                    n = ist[I_REC]
                    rec_t[n] = t
                    rec_z[n, :] = y
                    ist[I_REC] = n + 1
                if t_out < t:  # else y is the step's end state, on the new side by the crossing rule
                    _dense_eval(t_out, t_old, h, y_old, Q, y, tmp[1], arith)
                st[S_T] = t_out
                return EVENT
            n = ist[I_REC]
            rec_t[n] = t
            for k in range(4):
                rec_z[n, k] = y[k]
            ist[I_REC] = n + 1
            # every accepted step within the penetration bound, its state finite: a
            # runaway case stops at its first step out of bounds (delta = g_new, computed
            # above for the event test; NaN fails the comparison, and v - v is NaN for an
            # infinite or NaN velocity)
            if not (g_new <= pen_limit and y[2] - y[2] == 0.0 and y[3] - y[3] == 0.0):
                return OUT_OF_BOUNDS
            if finished:
                return FINISHED
            if n + 1 >= cap:
                return BUFFER_FULL
            if ist[I_STEPS] >= ist[I_STOP]:
                return RUNNING

    return advance


#: the stepping loop per arithmetic (``ARITH_*``)
_ADVANCE = {a: _make_advance(a) for a in (ARITH_BLAS, ARITH_FMA, ARITH_PLAIN)}


# =========================================================================================
# arithmetic: scipy's (FMA loops where they equal BLAS bit for bit, else BLAS), or plain loops
# =========================================================================================

_MODE = None

#: the values of ``solver.arithmetic``
ARITHMETIC_SETTINGS = ("scipy", "fast")


def arithmetic_code(setting: str) -> int:
    """The arithmetic (``ARITH_*``) of the setting ``solver.arithmetic``: ``"scipy"`` the
    twin of scipy's sums (:func:`arithmetic_mode`: the FMA loops where the self-check
    passes, else BLAS), ``"fast"`` the plain loops (no BLAS, no self-check) and the right-hand
    side with hoisted divisions (:func:`_make_rhs_vals`)."""
    if setting == "fast":
        return ARITH_PLAIN
    if setting == "scipy":
        return ARITH_FMA if arithmetic_mode() == "fma-loops" else ARITH_BLAS
    raise ValueError(f"solver.arithmetic: {setting!r} is not one of {', '.join(ARITHMETIC_SETTINGS)}")




def arithmetic_mode() -> str:
    """How the compiled engine forms scipy's dot products: ``"fma-loops"`` or ``"blas"``.

    ``"fma-loops"`` is chosen only when :func:`_self_check` finds the loops bit-for-bit
    equal to numpy's ``np.dot`` (the BLAS scipy calls) on every probe; the check runs once
    per process (~20 ms).  Either way the engine computes scipy's RK45 numbers; the loops
    only skip the cost of calling BLAS for 4-vectors.
    """
    global _MODE
    if _MODE is None:
        _MODE = "fma-loops" if _self_check() else "blas"
    return _MODE


def _self_check(n=200, seed=20140906):
    """Compare the FMA loops with np.dot on the shapes and layouts scipy's RK45 uses:
    K[:s].T @ a[:s] for the tableau rows (s = 1..5), B, E and random coefficients
    (s = 1..7); K.T @ P; Q @ p; x.dot(x).  Stage values span 16 decades."""
    rng = np.random.default_rng(seed)
    out = np.empty(4)
    q = np.empty((4, 4))
    for _ in range(n):
        K = rng.normal(size=(7, 4)) * 10.0 ** rng.uniform(-8, 8, size=(7, 1))
        K *= 10.0 ** rng.uniform(-4, 4, size=(1, 4))
        # the tableau (RK_TAB rows 1-7: RK_A, B, E) and random coefficients, r terms in row r
        for C in (RK_TAB, rng.normal(size=(8, 7))):
            for r in range(1, 8):
                got = np.array(_bsum4(K, C, r, r))
                if not np.array_equal(got, np.dot(K[:r].T, C[r, :r])):
                    return False
        _dense_q(K, q, ARITH_FMA)
        ref_q = K.T.dot(RK_P)
        if not np.array_equal(q, ref_q):
            return False
        x = rng.uniform()
        pw = np.cumprod(np.tile(x, 4))
        _qp(ref_q, pw, out, ARITH_FMA)
        if not np.array_equal(out, np.dot(ref_q, pw)):
            return False
        v = rng.normal(size=4) * 10.0 ** rng.uniform(-8, 8)
        if _norm(v, ARITH_FMA) != np.linalg.norm(v) / v.size**0.5:
            return False
    return True
