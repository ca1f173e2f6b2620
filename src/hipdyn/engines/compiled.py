"""Python driver of the compiled engine (``solver.engine: compiled``).

The numba kernels of :mod:`hipdyn.engines.kernels` do the stepping, the event roots and the
output grid, and stop at the first accepted step beyond the penetration bound or with a state
that is not finite; this driver runs the segments between contact events, grows the step
record, checks the budgets every :data:`~hipdyn.engines.base.CHECK_EVERY` steps (every
:data:`QUIET_STRIDE` times that without progress calls) and the states at each event, and
returns the same :class:`~hipdyn.engines.base.Trajectory` as the solve_ivp engine: with
``solver.arithmetic: scipy`` bit for bit where numba and numpy reach the same BLAS kernels,
with ``fast`` to round-off per step (see the kernels' module notes).
"""

from __future__ import annotations

import math
import time as _time

import numpy as np

from ..model.params import Case
from .base import (
    CHECK_EVERY,
    CONTACT,
    FREE,
    EventLog,
    ProgressGuard,
    SimulationError,
    Trajectory,
    next_mode,
    output_grid,
    state_failure,
)
from .kernels import (
    BUFFER_FULL,
    EPS,
    EVENT,
    I_GRID,
    I_NFEV,
    I_REC,
    I_STEPS,
    I_STOP,
    OUT_OF_BOUNDS,
    ROOT_NAN,
    ROOT_NOT_CONVERGED,
    ROOT_SIGN,
    RUNNING,
    S_H_ABS,
    S_T,
    TOO_SMALL_STEP,
    _ADVANCE,
    _start,
    arithmetic_code,
    pack_params,
    with_impact_velocity,
)


class _Store:
    """Growable record of samples: time, state, mode and impact velocity."""

    def __init__(self, capacity):
        self.t = np.empty(capacity)
        self.z = np.empty((capacity, 4))
        self.contact = np.zeros(capacity, dtype=bool)
        self.vimp = np.ones(capacity)
        self.n = 0

    def reserve(self, extra):
        if self.n + extra < self.t.size:
            return
        cap = max(2 * self.t.size, self.n + extra + 1)
        for name in ("t", "z", "contact", "vimp"):
            old = getattr(self, name)
            new = np.empty((cap,) + old.shape[1:], dtype=old.dtype)
            new[: self.n] = old[: self.n]
            setattr(self, name, new)

    def append(self, t, z):
        self.reserve(1)
        self.t[self.n] = t
        self.z[self.n] = z
        self.n += 1

    def mark(self, start, contact, vimp):
        self.contact[start : self.n] = contact
        self.vimp[start : self.n] = vimp


def _hand_over(rec: _Store, seg_start: int, contact: bool, vimp: float, on_steps) -> int:
    """Mark the current segment's samples so far, hand every sample but the last to
    ``on_steps`` and keep the last as the record's first; returns the segment's new start
    index (the kept sample belongs to the segment and is marked already)."""
    rec.mark(seg_start + 1, contact, vimp)
    n = rec.n - 1
    on_steps(rec.t[:n], rec.z[:n].T, rec.contact[:n], rec.vimp[:n])
    rec.t[0], rec.z[0], rec.contact[0], rec.vimp[0] = rec.t[n], rec.z[n], rec.contact[n], rec.vimp[n]
    rec.n = 1
    return 0


def _settings_vector(settings, t_bound, direction, pen_limit, arith):
    """The solver settings vector (layout ``T_*``) of one segment; ``pen_limit`` is the
    penetration bound of every accepted step [m], ``arith`` the arithmetic
    (:func:`~hipdyn.engines.kernels.arithmetic_code`)."""
    rtol = settings.rtol
    if rtol < 100 * EPS:  # scipy's validate_tol raises too-small rtol to 100 eps
        rtol = 100 * EPS
    return np.array([rtol, *settings.atol, settings.max_step, t_bound, direction, float(arith), pen_limit],
                    dtype=float)


#: with ``on_steps``, the step record is handed over once it holds more steps than this
HANDOVER_STEPS = 1 << 18
#: without a progress callback, the kernel runs up to this many times CHECK_EVERY steps per call
QUIET_STRIDE = 16


class _Budget:
    """Where a compiled driver's kernel returns to Python, and the checks made there: the
    step budget, the wall-time budget and the progress call.

    The kernel runs until the step count ``ist[I_STOP]``; :attr:`first_stop` is the first
    and :meth:`check` returns each next one.  With a progress callback the stops are every
    CHECK_EVERY steps, as the default engine's recorder reports; without, the stride
    doubles after each return up to ``QUIET_STRIDE * CHECK_EVERY`` (or ``cap``), which saves
    the call overhead (about 10 us a return) and still checks the budgets after the first
    CHECK_EVERY steps.  The step budget stops at the step count the default engine stops
    at, the first multiple of CHECK_EVERY above ``max_steps``.
    """

    def __init__(self, case: Case, t_wall: float, progress=None, cap: int | None = None):
        solver = case.solver
        self.name = case.name
        self.guard = ProgressGuard(case, case.t_start)
        self.max_steps = solver.max_steps
        self.max_wall = solver.max_wall_time
        self.t_wall = t_wall
        self.deadline = t_wall + solver.max_wall_time
        self.progress = progress
        self.max_stride = CHECK_EVERY if progress is not None else CHECK_EVERY * QUIET_STRIDE
        if cap is not None:
            self.max_stride = max(CHECK_EVERY, min(self.max_stride, cap))
        self.stride = CHECK_EVERY
        self.last_stop = (self.max_steps // CHECK_EVERY + 1) * CHECK_EVERY
        self.first_stop = min(self.stride, self.last_stop)

    def check(self, steps: int, stop: int, t_here: float, z, mode: int) -> int:
        """The checks at a return with ``steps`` >= ``stop`` steps done, at time ``t_here``
        [s] with state ``z`` in ``mode``; returns the next stop.  Raises SimulationError
        (kinds ``steps``, ``wall``, ``stall``: :class:`~hipdyn.engines.base.ProgressGuard`)."""
        self.stride = min(2 * self.stride, self.max_stride)
        after = min(stop + self.stride, self.last_stop) if stop < self.last_stop else stop + self.stride
        if steps > self.max_steps:
            raise SimulationError(self.name, t_here, "steps", value=steps, limit=self.max_steps)
        now = _time.perf_counter()
        if now > self.deadline:
            raise SimulationError(self.name, t_here, "wall", value=now - self.t_wall, limit=self.max_wall)
        self.guard.check(steps, t_here, z, mode)
        if self.progress is not None:
            self.progress(t_here)
        return after


def simulate_compiled(case: Case, progress=None, on_steps=None):
    """Integrate one case with the compiled engine; same result type, budgets, failures
    and progress calls as :func:`hipdyn.engines.scipy_rk45.simulate_solve_ivp`.

    Parameters
    ----------
    case : Case
    progress : callable(t) or None
        Called every 1024 steps with the time reached [s].
    on_steps : callable(t, z, contact, vimp) or None
        When given, the step record is handed over in time order whenever it holds more than
        :data:`HANDOVER_STEPS` steps (t (n,), z (4, n), contact (n,), vimp (n,); views, valid
        during the call) and emptied, so memory stays bounded however many steps a case
        takes; the returned trajectory's ``step_*`` then hold only the steps after the last
        hand-over (every step is handed over or returned exactly once).

    Returns
    -------
    hipdyn.engines.base.Trajectory

    Raises
    ------
    hipdyn.engines.base.SimulationError
        Kinds ``solver``, ``steps``, ``wall``, ``nan``, ``penetration``.
    """
    t_wall = _time.perf_counter()
    # the record is handed over at returns: with on_steps they come at least that often
    budget = _Budget(case, t_wall, progress, HANDOVER_STEPS if on_steps is not None else None)
    grid = output_grid(case.t_start, case.t_end, case.output_step)
    grid_z = np.empty((grid.size, 4))
    grid_contact = np.zeros(grid.size, dtype=bool)
    grid_vimp = np.ones(grid.size)
    span = max(case.t_end - case.t_start, 0.0)
    est = int(min(max(span / min(case.solver.free.max_step, case.solver.contact.max_step) * 4, 1024), 4_000_000))
    rec = _Store(est)
    events = EventLog()
    pen_limit = case.solver.max_penetration_fraction * case.geometry.clearance
    p_free = pack_params(case)

    st = np.zeros(3)
    ist = np.zeros(5, dtype=np.int64)
    y = np.array(case.initial_state, dtype=float)
    f = np.empty(4)
    K = np.empty((7, 4))
    y_old = np.empty(4)
    Q = np.empty((4, 4))
    work = np.empty((4, 4))
    arith = arithmetic_code(case.solver.arithmetic)
    advance = _ADVANCE[arith]

    st[S_T] = case.t_start
    ist[I_STOP] = budget.first_stop
    rec.append(case.t_start, y)  # the initial state is a sample of the step record
    mode = FREE
    v_imp = 1.0
    n_segments = 0
    while st[S_T] < case.t_end:
        n_segments += 1
        if mode == CONTACT:
            p = with_impact_velocity(case, p_free, v_imp)
            tol = _settings_vector(case.solver.contact, case.t_end, -1.0, pen_limit, arith)
        else:
            p = p_free
            tol = _settings_vector(case.solver.free, case.t_end, 1.0, pen_limit, arith)
        seg_start = rec.n - 1
        grid_start = int(ist[I_GRID])
        vimp_here = v_imp if mode == CONTACT else 1.0
        _start(mode, p, tol, st, y, f, work, ist)
        if not math.isfinite(st[S_H_ABS]):  # a NaN initial step: RK45 would retry it forever
            raise SimulationError(case.name, float(rec.t[rec.n - 1]), "nan")
        while True:
            rec.reserve(budget.max_stride)
            ist[I_REC] = rec.n
            code = advance(mode, p, tol, st, ist, y, f, K, y_old, Q, work, grid, grid_z, rec.t, rec.z)
            rec.n = int(ist[I_REC])
            if on_steps is not None and rec.n > HANDOVER_STEPS:
                seg_start = _hand_over(rec, seg_start, mode == CONTACT, vimp_here, on_steps)
            if ist[I_STEPS] >= ist[I_STOP]:
                ist[I_STOP] = budget.check(int(ist[I_STEPS]), int(ist[I_STOP]), float(rec.t[rec.n - 1]), y, mode)
            if code in (RUNNING, BUFFER_FULL):
                continue
            break
        rec.mark(seg_start + 1, mode == CONTACT, vimp_here)
        i_grid = int(ist[I_GRID])
        grid_contact[grid_start:i_grid] = mode == CONTACT
        grid_vimp[grid_start:i_grid] = vimp_here
        if code == OUT_OF_BOUNDS:  # the last recorded step penetrates too deep, or is NaN
            raise state_failure(case, float(rec.t[rec.n - 1]), rec.z[rec.n - 1], pen_limit)
        if code == TOO_SMALL_STEP:
            raise SimulationError(
                case.name, float(rec.t[rec.n - 1]), "solver",
                message="Required step size is less than spacing between numbers.",
            )
        if code in (ROOT_SIGN, ROOT_NOT_CONVERGED, ROOT_NAN):
            if code == ROOT_NAN:
                raise SimulationError(case.name, float(rec.t[rec.n - 1]), "nan")
            msg = "f(a) and f(b) must have different signs" if code == ROOT_SIGN else "event root did not converge"
            raise SimulationError(case.name, float(rec.t[rec.n - 1]), "solver", message=f"event root: {msg}")
        if code == EVENT:
            t_ev = float(st[S_T])
            # the kernel checked every step it recorded except the one that ends at the
            # root, which the root state (delta = 0) follows: both are checked here
            for z_here in (rec.z[rec.n - 1], y):
                delta = math.hypot(z_here[0], z_here[1]) - case.geometry.clearance
                if not (np.isfinite(z_here).all() and delta <= pen_limit):
                    raise state_failure(case, t_ev, z_here, pen_limit)
            mode, v_imp = next_mode(mode, v_imp, events, t_ev, y, case)
            rec.append(t_ev, y)
            rec.mark(rec.n - 1, mode == CONTACT, v_imp if mode == CONTACT else 1.0)
        else:  # FINISHED
            st[S_T] = case.t_end
    n = rec.n
    ng = int(ist[I_GRID])
    return Trajectory(
        case=case,
        grid_t=grid[:ng].copy(),
        grid_z=np.ascontiguousarray(grid_z[:ng].T),
        grid_contact=grid_contact[:ng].copy(),
        grid_vimp=grid_vimp[:ng].copy(),
        step_t=rec.t[:n].copy(),
        step_z=np.ascontiguousarray(rec.z[:n].T),
        step_contact=rec.contact[:n].copy(),
        step_vimp=rec.vimp[:n].copy(),
        events=events,
        n_steps=int(ist[I_STEPS]),
        n_fev=int(ist[I_NFEV]),
        n_segments=n_segments,
        wall_time=_time.perf_counter() - t_wall,
    )

