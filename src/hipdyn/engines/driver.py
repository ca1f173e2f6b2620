"""Run one case with the engine its configuration names (``solver.engine``)."""

from __future__ import annotations

from ..model.params import Case
from .base import Trajectory

ENGINES = ("solve_ivp", "compiled")


def simulate(case: Case, progress=None, on_steps=None) -> Trajectory:
    """Integrate one case over [t_start, t_end] and return the raw trajectory.

    Parameters
    ----------
    case : Case
    progress : callable(t) or None
        Called now and then with the time reached [s].
    on_steps : callable(t, z, contact, vimp) or None
        The compiled engine hands its step record over to it piece by piece while it
        integrates, and returns only the steps after the last piece (bounded memory; see
        :func:`hipdyn.engines.compiled.simulate_compiled`); the solve_ivp engine keeps its
        whole record and never calls it.

    Raises
    ------
    SimulationError
        When the case cannot be integrated (solver failure, NaN, budgets, penetration).
    """
    if case.solver.engine == "compiled":
        from .compiled import simulate_compiled  # needs numba: imported only when asked for

        return simulate_compiled(case, progress=progress, on_steps=on_steps)
    from .scipy_rk45 import simulate_solve_ivp

    return simulate_solve_ivp(case, progress=progress)


def arithmetic_used(solver, spatial: bool = False) -> str:
    """The arithmetic of a run with the solver settings ``solver``
    (:class:`~hipdyn.model.params.Solver`), as datasets record it: ``"blas"`` for the
    solve_ivp engine (numpy's np.dot, as scipy calls it), else the compiled engine's for
    ``solver.arithmetic`` (:data:`hipdyn.engines.kernels.ARITH_NAMES`: ``"fma-loops"`` or
    ``"blas"`` for scipy, ``"plain-loops"`` for fast); ``spatial``: of the spatial engines."""
    if solver.engine != "compiled":
        return "blas"
    from . import kernels

    if spatial:
        from . import spatial_kernels

        return kernels.ARITH_NAMES[spatial_kernels.arithmetic_code(solver.arithmetic)]
    return kernels.ARITH_NAMES[kernels.arithmetic_code(solver.arithmetic)]
