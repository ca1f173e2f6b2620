"""Event-driven solve_ivp integration of a spatial case (:mod:`hipdyn.model.spatial`).

The scheme of :mod:`hipdyn.engines.scipy_rk45` on the 6-component state [x, y, z, vx, vy, vz]:
the same recording RK45 stepper, the same segments (free flight / contact, each with its
mode's tolerances and maximum step), the same directed entry and exit events on
delta = |r| - c, the same event rule (:mod:`hipdyn.engines.base`), and the
same impact velocity rule (:func:`hipdyn.engines.base.next_mode`).  The right-hand sides are
the numba kernel :func:`hipdyn.engines.spatial_kernels.spatial_rhs_into` when numba is there (the
plain-Python ones of :class:`~hipdyn.model.spatial.SpatialModel` otherwise; both give the
same bits, :func:`spatial_rhs_functions`).

Error norm.  scipy's RK45 measures the local error by the RMS of the scaled error over the
state's components, ||e / scale||_2 / sqrt(N).  With N = 6 instead of the planar 4, a motion
whose z and vz stay exactly zero would get an error control sqrt(4/6) times looser than the
planar one.  The spatial stepper divides by sqrt(4) = 2 instead: ||e / scale||_2 / 2, the RMS
over the two in-plane coordinates and velocities, so that the same tolerances give the same
error control (in 3-D it is the 6-component RMS made sqrt(6/4) = 1.22 times stricter).  The
first step is chosen by scipy's rule (Hairer, Norsett & Wanner, Sec. II.4, as
``scipy.integrate._ivp.common.select_initial_step``) with that norm.  With z = vz = 0 the
whole integration is then the planar one operation for operation: the planar reduction
holds bit for bit (tests/test_spatial.py).  Only RK45 is offered (``solver.method: RK45``).

Component order.  The stepper's linear combinations of stages (numpy dot products, BLAS) are
not guaranteed to give, for one component, the same bits whatever the length of the state.
They do for the leading components.  So the engine integrates the state in the order
[x, y, vx, vy, z, vz], the planar state followed by the out-of-plane pair, and returns it in
the model's order [x, y, z, vx, vy, vz].

Compiled twin.  :func:`simulate_spatial_compiled` runs the same scheme in the numba kernels of
:mod:`hipdyn.engines.spatial_kernels` (the stepper, events and output grid; this module drives
the segments, budgets and checks) and returns the same trajectory: with ``solver.arithmetic:
scipy`` bit for bit where the kernels' arithmetic check passes, with ``fast`` to round-off
per step; :func:`simulate_spatial_with` runs the engine asked for
(``compiled`` by default when numba is installed).
"""

from __future__ import annotations

import math
import time as _time

import numpy as np

from ..model.spatial import SpatialCase, SpatialModel
from .base import CONTACT, FREE, EventLog, SimulationError, Trajectory, next_mode, output_grid
from .scipy_rk45 import _NO_T_EVAL, _Budget, _Recorder, _recording


def _norm(x):
    """The spatial error norm: ||x||_2 / 2 (module notes)."""
    return np.linalg.norm(x) / 2.0


def _first_step(fun, t0, y0, t_bound, max_step, rtol, atol, order=4):
    """Initial step of Hairer, Norsett & Wanner (Sec. II.4), the operations of scipy's
    ``select_initial_step`` with the norm :func:`_norm`."""
    f0 = np.asarray(fun(t0, y0), dtype=float)
    interval_length = abs(t_bound - t0)
    scale = atol + np.abs(y0) * rtol
    d0 = _norm(y0 / scale)
    d1 = _norm(f0 / scale)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, interval_length)
    y1 = y0 + h0 * 1.0 * f0
    f1 = np.asarray(fun(t0 + h0 * 1.0, y1), dtype=float)
    d2 = _norm((f1 - f0) / scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1 / (order + 1))
    return min(100 * h0, h1, interval_length, max_step)


_STEPPER = None


def _stepper():
    """The planar engine's recording RK45 with the spatial error norm (module notes)."""
    global _STEPPER
    if _STEPPER is None:
        base = _recording("RK45")

        class _Spatial(base):
            def _estimate_error_norm(self, K, h, scale):
                return _norm(self._estimate_error(K, h) / scale)

        _STEPPER = _Spatial
    return _STEPPER


#: the model's state [x, y, z, vx, vy, vz] from the engine's [x, y, vx, vy, z, vz], and back
TO_MODEL = [0, 1, 4, 2, 3, 5]
TO_ENGINE = [0, 1, 3, 4, 2, 5]


class SpatialEventLog(EventLog):
    """Contact events of a spatial case: time [s], kind (+1 impact, -1 separation),
    delta_dot [m s-1] and the azimuth alpha = atan2(y, x) [rad] of the head centre.
    ``add`` takes the engine's state order [x, y, vx, vy, z, vz]."""

    def add(self, t, kind, z):
        r = math.hypot(z[0], z[1], z[4])
        self.t.append(float(t))
        self.kind.append(int(kind))
        self.delta_dot.append(float((z[0] * z[2] + z[1] * z[3] + z[4] * z[5]) / r))
        self.alpha.append(float(math.atan2(z[1], z[0])))


def _engine_order(rhs):
    """``rhs`` (model order) as a function of the engine's state order."""

    def f(t, y):
        d = rhs(t, (y[0], y[1], y[4], y[2], y[3], y[5]))
        return [d[0], d[1], d[3], d[4], d[2], d[5]]

    return f


def spatial_rhs_functions(case: SpatialCase, compiled: bool | None = None):
    """The free-flight right-hand side f(t, y) and the factory of contact right-hand sides
    (v_imp -> f(t, y)) of a spatial case, in the engine's state order [x, y, vx, vy, z, vz].

    ``compiled``: the numba kernel :func:`hipdyn.engines.spatial_kernels.spatial_rhs_into` (True), the
    plain-Python right-hand sides of :class:`SpatialModel` (False), or the kernel when numba
    can be imported (None).  Both give the same numbers bit for bit (the same operations in
    the same order; tests/test_spatial.py).
    """
    model = SpatialModel(case)
    kernels = None
    if compiled is None or compiled:
        try:
            from . import kernels, spatial_kernels
        except ImportError:  # numba is an optional dependency (hipdyn[compiled])
            if compiled:
                raise
    if kernels is None:
        return _engine_order(model.rhs_free), lambda v_imp: _engine_order(model.make_rhs_contact(v_imp))
    p_free = kernels.pack_params(case.base)
    q = spatial_kernels.pack_spatial_params(model)
    kernel = spatial_kernels.spatial_rhs_into
    empty = np.empty
    free, contact = FREE, CONTACT

    def rhs_free(t, y):
        out = empty(6)  # a new array per call: scipy keeps the returned derivative
        kernel(free, t, y, p_free, q, out)
        return out

    def make_rhs_contact(v_imp):
        p = kernels.with_impact_velocity(case.base, p_free, v_imp)

        def rhs_contact(t, y):
            out = empty(6)
            kernel(contact, t, y, p, q, out)
            return out

        return rhs_contact

    return rhs_free, make_rhs_contact


class _Recorder6(_Recorder):
    """The planar engine's recorder for a state of six components."""

    def __init__(self, case, progress=None, grid=None):
        super().__init__(case, progress, grid)
        self.grid_z = np.empty((self.grid.size, 6))


def _check(case: SpatialCase, t, z, start, limit):
    z = z[6 * start:]
    t = t[start:]
    if not np.all(np.isfinite(z)):
        bad = int(np.argmax(~np.isfinite(z)) // 6)
        raise SimulationError(case.name, float(t[max(bad - 1, 0)]), "nan")
    delta = np.sqrt(z[0::6] ** 2 + z[1::6] ** 2 + z[4::6] ** 2) - case.base.geometry.clearance
    if delta.size and delta.max() > limit:
        i = int(np.argmax(delta > limit))
        raise SimulationError(case.name, float(t[i]), "penetration", value=float(delta[i]), limit=limit,
                              fraction=case.base.solver.max_penetration_fraction)


def simulate_spatial(case: SpatialCase, progress=None, tolerance_scale: float = 1.0,
                     compiled: bool | None = None) -> Trajectory:
    """Integrate one spatial case over [t_start, t_end] with solve_ivp (RK45 with the spatial
    error norm, module notes) and return the raw trajectory.

    Parameters
    ----------
    case : SpatialCase
    progress : callable(t) or None
    tolerance_scale : float
        Factor on every rtol and atol (1: the configured tolerances).
    compiled : bool or None
        Right-hand sides of :func:`spatial_rhs_functions` (None: compiled when numba is there).

    Raises
    ------
    SimulationError
    """
    from scipy.integrate import solve_ivp

    base = case.base
    model = SpatialModel(case)
    grid = output_grid(base.t_start, base.t_end, base.output_step)
    rec = _Recorder6(base, progress, grid)
    events = SpatialEventLog()
    grid_c = np.zeros(grid.size, dtype=bool)
    grid_v = np.ones(grid.size)
    pen_limit = base.solver.max_penetration_fraction * base.geometry.clearance

    t0 = base.t_start
    z0 = np.asarray(case.initial_state, dtype=float)[TO_ENGINE]
    rhs_free, make_rhs_contact = spatial_rhs_functions(case, compiled)

    def penetration(t, y):
        return math.sqrt(y[0] * y[0] + y[1] * y[1] + y[4] * y[4]) - model.c

    mode, v_imp = FREE, 1.0
    n_fev = n_segments = 0
    t_wall = _time.perf_counter()
    rec.append(t0, z0)
    while t0 < base.t_end:
        st = base.solver.contact if mode == CONTACT else base.solver.free
        if mode == CONTACT:
            fun, event = make_rhs_contact(v_imp), (penetration, -1.0)
        else:
            fun, event = rhs_free, (penetration, 1.0)
        rec.mode = mode
        rec.v_imp = v_imp if mode == CONTACT else 1.0
        i_grid = rec.i_grid
        n_segments += 1
        seg_start = len(rec.t) - 1
        atol = np.array((st.atol_position,) * 2 + (st.atol_velocity,) * 2 + (st.atol_position, st.atol_velocity))
        atol = atol * tolerance_scale
        rtol = st.rtol * tolerance_scale
        try:
            h0 = _first_step(fun, t0, z0, base.t_end, st.max_step, rtol, atol)
            sol = solve_ivp(
                fun, (t0, base.t_end), z0, method=_stepper(), t_eval=_NO_T_EVAL,
                rtol=rtol, atol=atol, max_step=st.max_step, first_step=h0, recorder=rec, event=event,
            )
        except _Budget as exc:
            limit = base.solver.max_steps if exc.kind == "steps" else base.solver.max_wall_time
            raise SimulationError(case.name, rec.t[-1], exc.kind, value=exc.value, message=exc.value, limit=limit) from None
        n_fev += sol.nfev
        if sol.status == -1:
            raise SimulationError(case.name, float(rec.t[-1]), "solver", message=sol.message)
        grid_c[i_grid:rec.i_grid] = mode == CONTACT
        grid_v[i_grid:rec.i_grid] = rec.v_imp
        if rec.event is not None:
            t_ev, z_ev = rec.event
            t_ev, z_ev = float(t_ev), np.array(z_ev, dtype=float)
            rec.event = None
            mode, v_imp = next_mode(mode, v_imp, events, t_ev, z_ev, base)
            rec.mode = mode
            rec.v_imp = v_imp if mode == CONTACT else 1.0
            rec.append(t_ev, z_ev)
            t0, z0 = t_ev, z_ev
        else:
            t0 = base.t_end
        _check(case, np.frombuffer(rec.t, dtype=float), np.frombuffer(rec.z, dtype=float), seg_start, pen_limit)
    n = rec.i_grid
    return Trajectory(
        case=case,
        grid_t=grid[:n].copy(),
        grid_z=np.ascontiguousarray(rec.grid_z[:n].T[TO_MODEL]),
        grid_contact=grid_c[:n],
        grid_vimp=grid_v[:n],
        step_t=np.frombuffer(rec.t, dtype=float).copy(),
        step_z=np.ascontiguousarray(np.frombuffer(rec.z, dtype=float).reshape(-1, 6).T[TO_MODEL]),
        step_contact=np.frombuffer(rec.contact, dtype=np.int8).astype(bool),
        step_vimp=np.frombuffer(rec.vimp, dtype=float).copy(),
        events=events,
        n_steps=rec.n,
        n_fev=n_fev,
        n_segments=n_segments,
        wall_time=_time.perf_counter() - t_wall,
    )


#: the spatial engines: ``solve_ivp`` (:func:`simulate_spatial`) and ``compiled``
#: (:func:`simulate_spatial_compiled`, needs numba)
SPATIAL_ENGINES = ("solve_ivp", "compiled")


def default_engine() -> str:
    """``compiled`` when numba can be imported, else ``solve_ivp``."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return "solve_ivp"
    return "compiled"


def simulate_spatial_with(case: SpatialCase, engine: str | None = None, progress=None) -> Trajectory:
    """Integrate a spatial case with ``engine`` (one of :data:`SPATIAL_ENGINES`; None:
    :func:`default_engine`)."""
    engine = engine or default_engine()
    if engine == "compiled":
        return simulate_spatial_compiled(case, progress=progress)
    if engine == "solve_ivp":
        return simulate_spatial(case, progress=progress)
    raise ValueError(f"engine: {engine!r} is not one of {', '.join(SPATIAL_ENGINES)}")


def _settings6(st, t_bound, direction, pen_limit):
    """The spatial kernels' solver settings vector (layout ``U_*``) of one segment."""
    from .kernels import EPS

    rtol = st.rtol
    if rtol < 100 * EPS:  # scipy's validate_tol raises too-small rtol to 100 eps
        rtol = 100 * EPS
    atol = (st.atol_position,) * 2 + (st.atol_velocity,) * 2 + (st.atol_position, st.atol_velocity)
    return np.array([rtol, *atol, st.max_step, t_bound, direction, pen_limit], dtype=float)


def simulate_spatial_compiled(case: SpatialCase, progress=None) -> Trajectory:
    """Integrate one spatial case with the compiled twin of :func:`simulate_spatial`
    (:mod:`hipdyn.engines.spatial_kernels`): the same method, events, error norm and output
    grid, the same result; budgets and progress as the planar compiled engine
    (:func:`hipdyn.engines.compiled.simulate_compiled`), the penetration bound at every
    accepted step.

    Raises
    ------
    SimulationError
        Kinds ``solver``, ``steps``, ``wall``, ``nan``, ``penetration``.
    """
    from . import spatial_kernels as sk
    from .compiled import _Budget, _Store
    from .kernels import I_GRID, I_NFEV, I_REC, I_STEPS, I_STOP, S_H_ABS, S_T, pack_params, with_impact_velocity

    base = case.base
    t_wall = _time.perf_counter()
    budget = _Budget(base, t_wall, progress)
    grid = output_grid(base.t_start, base.t_end, base.output_step)
    grid_z = np.empty((grid.size, 6))
    grid_contact = np.zeros(grid.size, dtype=bool)
    grid_vimp = np.ones(grid.size)
    span = max(base.t_end - base.t_start, 0.0)
    # a run in contact takes some 4-8 steps per maximum step; the record is reserved for 8
    # (np.empty: pages are only touched as the record fills), so it rarely has to grow
    est = int(min(max(span / min(base.solver.free.max_step, base.solver.contact.max_step) * 8, 1024), 8_000_000))
    rec = _Store(1)
    rec.t, rec.z, rec.contact, rec.vimp = np.empty(est), np.empty((est, 6)), np.zeros(est, dtype=bool), np.ones(est)
    events = SpatialEventLog()
    pen_limit = base.solver.max_penetration_fraction * base.geometry.clearance
    model = SpatialModel(case)
    p_free = pack_params(base)
    q = sk.pack_spatial_params(model)
    arith = sk.arithmetic_code(base.solver.arithmetic)
    start, advance = sk.kernels_for(arith)

    st = np.zeros(3)
    ist = np.zeros(5, dtype=np.int64)
    y = np.asarray(case.initial_state, dtype=float)[TO_ENGINE].copy()
    f = np.empty(6)
    K = np.empty((7, 6))
    y_old = np.empty(6)
    Q = np.empty((6, 4))
    work = np.empty((4, 6))

    st[S_T] = base.t_start
    ist[I_STOP] = budget.first_stop
    rec.append(base.t_start, y)
    mode, v_imp = FREE, 1.0
    n_segments = 0
    while st[S_T] < base.t_end:
        n_segments += 1
        if mode == CONTACT:
            p = with_impact_velocity(base, p_free, v_imp)
            tol = _settings6(base.solver.contact, base.t_end, -1.0, pen_limit)
        else:
            p = p_free
            tol = _settings6(base.solver.free, base.t_end, 1.0, pen_limit)
        seg_start = rec.n - 1
        grid_start = int(ist[I_GRID])
        vimp_here = v_imp if mode == CONTACT else 1.0
        start(mode, p, q, tol, st, y, f, work, ist, arith)
        if not math.isfinite(st[S_H_ABS]):  # a NaN initial step: RK45 would retry it forever
            raise SimulationError(case.name, float(rec.t[rec.n - 1]), "nan")
        while True:
            rec.reserve(budget.max_stride)
            ist[I_REC] = rec.n
            code = advance(mode, p, q, tol, st, ist, y, f, K, y_old, Q, work, grid, grid_z, rec.t, rec.z)
            rec.n = int(ist[I_REC])
            if ist[I_STEPS] >= ist[I_STOP]:
                ist[I_STOP] = budget.check(int(ist[I_STEPS]), int(ist[I_STOP]), float(rec.t[rec.n - 1]), y, mode)
            if code in (sk.RUNNING, sk.BUFFER_FULL):
                continue
            break
        rec.mark(seg_start + 1, mode == CONTACT, vimp_here)
        i_grid = int(ist[I_GRID])
        grid_contact[grid_start:i_grid] = mode == CONTACT
        grid_vimp[grid_start:i_grid] = vimp_here
        if code == sk.EVENT:
            t_ev = float(st[S_T])
            mode, v_imp = next_mode(mode, v_imp, events, t_ev, y, base)
            rec.append(t_ev, y)
            rec.mark(rec.n - 1, mode == CONTACT, v_imp if mode == CONTACT else 1.0)
        elif code == sk.FINISHED:
            st[S_T] = base.t_end
        else:
            _fail(case, code, rec, pen_limit)
        _check(case, rec.t[: rec.n], rec.z[: rec.n].ravel(), seg_start, pen_limit)
    n = rec.n
    ng = int(ist[I_GRID])
    return Trajectory(
        case=case,
        grid_t=grid[:ng].copy(),
        grid_z=np.ascontiguousarray(grid_z[:ng].T[TO_MODEL]),
        grid_contact=grid_contact[:ng].copy(),
        grid_vimp=grid_vimp[:ng].copy(),
        step_t=rec.t[:n].copy(),
        step_z=np.ascontiguousarray(rec.z[:n].T[TO_MODEL]),
        step_contact=rec.contact[:n].copy(),
        step_vimp=rec.vimp[:n].copy(),
        events=events,
        n_steps=int(ist[I_STEPS]),
        n_fev=int(ist[I_NFEV]),
        n_segments=n_segments,
        wall_time=_time.perf_counter() - t_wall,
    )


def _fail(case: SpatialCase, code: int, rec, pen_limit: float):
    """The SimulationError of a failure code of the spatial kernels."""
    from .kernels import OUT_OF_BOUNDS, ROOT_NAN, ROOT_SIGN, TOO_SMALL_STEP

    t = float(rec.t[rec.n - 1])
    if code == OUT_OF_BOUNDS:  # the last recorded step penetrates too deep, or is NaN
        _check(case, rec.t[rec.n - 1: rec.n], rec.z[rec.n - 1: rec.n].ravel(), 0, pen_limit)
    if code == ROOT_NAN or code == OUT_OF_BOUNDS:
        raise SimulationError(case.name, t, "nan")
    if code == TOO_SMALL_STEP:
        raise SimulationError(case.name, t, "solver", message="Required step size is less than spacing between numbers.")
    msg = "f(a) and f(b) must have different signs" if code == ROOT_SIGN else "event root did not converge"
    raise SimulationError(case.name, t, "solver", message=f"event root: {msg}")
