"""The spatial model's numba kernels as the rest of hipdyn calls them: the spatial constants
vector, the compiled right-hand side (which the solve_ivp spatial engine calls from Python,
:func:`hipdyn.engines.spatial.spatial_rhs_functions`), the arithmetic of
``solver.arithmetic``, the Archard wear map's loop and the wear laws' cell integrals.

The kernels themselves are in the private sub-package :mod:`hipdyn.engines._kernels`
(:mod:`~hipdyn.engines._kernels.spatial`, :mod:`~hipdyn.engines._kernels.wear`).
"""

from __future__ import annotations

from ._kernels.rk45 import arithmetic_code as _arithmetic_code
from ._kernels.rk45 import arithmetic_mode as _arithmetic_mode
from ._kernels.spatial import pack_spatial_params, spatial_rhs_into  # noqa: F401
from ._kernels.wear import cell_integrals_add, hertz_cell_integrals_add, wear_depth_add  # noqa: F401


def arithmetic_code(setting: str) -> int:
    """The spatial kernels' arithmetic (``ARITH_*``) of ``solver.arithmetic``: ``"scipy"``
    the FMA loops where both self-checks find them equal to numpy's sums, else BLAS;
    ``"fast"`` the plain loops (:func:`hipdyn.engines._kernels.rk45.arithmetic_code`)."""
    return _arithmetic_code(setting, spatial=True)


def arithmetic_mode() -> str:
    """How the spatial compiled engine forms the solve_ivp engine's dot products,
    ``"fma-loops"`` or ``"blas"`` (:func:`hipdyn.engines._kernels.rk45.arithmetic_mode`)."""
    return _arithmetic_mode(spatial=True)
