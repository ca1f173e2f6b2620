"""Physics checks run on every case before its dataset is written.

Each check is stored in the dataset (attributes ``check_*``) and a violated check raises
:class:`PhysicsCheckError`, so that no dataset with a wrong result is handed out:

* every stored value is finite;
* the penetration stays small against the clearance (max delta / c below
  ``solver.max_penetration_fraction``);
* the normal force is never negative (the contact does not pull, Eq. 15);
* for a conservative case (c_e = 1, no friction, no load, no gravity) the total energy
  E = m v^2 / 2 + 2/5 K delta^2.5 is conserved to ``ENERGY_RTOL`` over all solver steps.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..engines.base import Trajectory

ENERGY_RTOL = 1e-5


class PhysicsCheckError(RuntimeError):
    """A simulated case violates a physics check; the message names case and check."""


def is_conservative(case) -> bool:
    """True for c_e = 1, no friction, no load and no gravity (energy must be conserved)."""
    return (
        case.contact.restitution == 1.0
        and case.friction.static == 0.0
        and case.friction.dynamic == 0.0
        and case.cycle.load_scale == 0.0
        and case.gravity == 0.0
    )


def total_energy(case, z) -> np.ndarray:
    """Kinetic plus Hertz elastic energy E = m v^2 / 2 + 2/5 K delta^2.5 [J] (Eq. 15
    integrated over delta), for states z of shape (4, n)."""
    x, y, vx, vy = z
    delta = np.maximum(np.hypot(x, y) - case.geometry.clearance, 0.0)
    return 0.5 * case.mass * (vx * vx + vy * vy) + 0.4 * case.stiffness * delta**2.5


def energy_drift(traj: Trajectory) -> float:
    """Largest relative deviation of the total energy from its initial value over every
    recorded solver step [-]."""
    e = total_energy(traj.case, traj.step_z)
    return float(np.max(np.abs(e / e[0] - 1.0)))


def _all_finite(values: np.ndarray) -> bool:
    """Whether every value of a float array is finite (True for other dtypes).  A finite
    sum proves it without a boolean array of the whole series; a sum that overflows or meets
    a NaN or an infinity is settled value by value."""
    if values.dtype.kind != "f":
        return True
    with np.errstate(over="ignore", invalid="ignore"):
        total = values.sum()
    return bool(np.isfinite(total)) or bool(np.isfinite(values).all())


def run_checks(ds: xr.Dataset, traj: Trajectory) -> dict:
    """Evaluate the checks, store them as ``check_*`` attributes of ``ds`` and raise
    :class:`PhysicsCheckError` on the first violated one.

    Returns
    -------
    dict of the stored attributes.
    """
    case = traj.case
    name = case.name
    results = {}
    # NaN by design: alpha range of a case that never touches, empty alpha sub-intervals, gait
    # phases a short case does not reach
    may_be_nan = ("alpha_min", "alpha_max", "mean_p_max_dyn", "dominant_frequency_p_max", "dominant_frequency_moment")
    bad = [
        name
        for name in ds.data_vars
        if name not in may_be_nan and not _all_finite(ds.variables[name].values)
    ]
    results["check_finite"] = "pass" if not bad else f"fail: non-finite values in {', '.join(bad)}"
    pen = float(ds["peak_delta"]) / case.geometry.clearance
    limit = case.solver.max_penetration_fraction
    results["check_max_penetration_fraction"] = pen
    results["check_penetration"] = "pass" if pen <= limit else f"fail: max delta / c = {pen:.3g} > {limit:g}"
    fn_min = float(ds["f_n"].min()) if ds.sizes.get("time", 0) else 0.0
    results["check_normal_force_nonnegative"] = "pass" if fn_min >= 0.0 else f"fail: min F_n = {fn_min:.3g} N"
    if is_conservative(case):
        drift = energy_drift(traj)
        results["check_energy_drift"] = drift
        results["check_energy"] = "pass" if drift <= ENERGY_RTOL else f"fail: relative energy drift {drift:.3g} > {ENERGY_RTOL:g}"
    else:
        results["check_energy"] = "not applicable (dissipative or driven case)"
    ds.attrs.update(results)
    for key, value in results.items():
        if isinstance(value, str) and value.startswith("fail"):
            raise PhysicsCheckError(f"case {name!r}: physics check {key[6:]} failed: {value[6:]}")
    return results
