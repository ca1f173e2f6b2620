"""Peaks over solver steps: the numba pass that finds the candidate steps
(hipdyn.engines.peak_kernels) gives, with numpy at those steps, exactly the peaks of numpy at
every step (Eqs. 4, 17, 24, 29), for every reading that changes the peak quantities."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from helpers import make_config

from hipdyn.analysis import peaks as peaks_module
from hipdyn.analysis.peaks import PeakAccumulator
from hipdyn.engines import simulate
from hipdyn.engines.peak_kernels import candidates, diamond_angle, pack_peak_params, step_quantities
from hipdyn.model.dynamics import Model

pytest.importorskip("numba")

# the readings that enter Model.peak_quantities (friction law and sign, kinematics, moment)
READINGS = {
    "default": {},
    "stribeck_printed": {"friction": {"law": "stribeck_printed"}},
    "coulomb_tanh": {"friction": {"law": "coulomb_tanh"}},
    "sign_twice": {"friction": {"sign": "twice"}},
    "spin_minus": {"kinematics": {"spin_sign": -1}},
    "alpha_dot_printed": {"kinematics": {"alpha_dot": "printed"}},
    "moment_minus": {"equations": {"moment_friction_sign": -1}},
    "motion_printed": {"equations": {"motion": "printed"}},
}


def _both(case, traj):
    exact, fast = PeakAccumulator(Model(case), fast=False), PeakAccumulator(Model(case), fast=True)
    for acc in (exact, fast):
        acc.add(traj.step_t, traj.step_z, traj.step_contact, traj.step_vimp)
    return exact.result(), fast.result()


def _compiled(case, t_end):
    return dataclasses.replace(case, t_end=t_end, solver=dataclasses.replace(case.solver, engine="compiled"))


@pytest.mark.parametrize("reading", sorted(READINGS))
def test_fast_peaks_equal_numpy_peaks_for_every_reading(config_data, reading):
    """Every value and time of the peaks, bit for bit, over a run with impacts and sliding
    (the printed Stribeck law, whose jump at v0 makes the solver chatter, over 4 ms)."""
    t_end = 0.004 if reading == "stribeck_printed" else 0.02
    case = _compiled(make_config(config_data, v={**READINGS[reading]}).case("v"), t_end)
    traj = simulate(case)
    assert traj.step_contact.any() and not traj.step_contact.all()  # impacts and free flight
    exact, fast = _both(case, traj)
    assert fast == exact
    assert exact["peak_p_max_dyn"][0] > 0 and exact["peak_abs_moment"][0] > 0


@pytest.mark.parametrize("name, t_end", [("fig08a", 0.2), ("fig08c", 0.06), ("fig11", 0.01)])
def test_fast_peaks_equal_numpy_peaks_on_article_cases(cfg, name, t_end):
    case = _compiled(cfg.case(name), t_end)
    exact, fast = _both(case, simulate(case))
    assert fast == exact


def test_ties_keep_the_first_step_and_free_flight_counts(cfg):
    """Hand-made steps: the largest F_n and |M| reached twice keep the earlier time; a chunk
    wholly in free flight gives P = 0, |M| = I |theta''| and no alpha, as numpy does."""
    case = cfg.case("fig08a")
    model = Model(case)
    c = case.geometry.clearance
    n = 40
    t = np.linspace(0.1, 0.2, n)
    ang = np.linspace(1.3, 1.8, n)
    r = c + np.full(n, 1e-6)
    r[[7, 23]] = c + 2e-6  # the same deepest penetration twice
    z = np.vstack([r * np.cos(ang), r * np.sin(ang), np.zeros(n), np.zeros(n)])
    z[:, 23] = z[:, 7] * [1, 1, 0, 0]  # the same state: same F_n, P and alpha
    contact = np.ones(n, bool)
    vimp = np.full(n, 0.01)
    exact, fast = PeakAccumulator(model, fast=False), PeakAccumulator(model, fast=True)
    for acc in (exact, fast):
        acc.add(t, z, contact, vimp)
        acc.add(t + 1.0, z, np.zeros(n, bool), np.ones(n))  # later free flight, same positions
    assert fast.result() == exact.result()
    assert fast.result()["peak_f_n"][0] > 0
    free_e, free_f = PeakAccumulator(model, fast=False), PeakAccumulator(model, fast=True)
    for acc in (free_e, free_f):
        acc.add(t, z, np.zeros(n, bool), np.ones(n))
    assert free_f.result() == free_e.result()
    assert free_f.result()["peak_p_max_dyn"][0] == 0.0 and np.isnan(free_f.result()["alpha_min"][0])


def test_too_many_candidates_fall_back_to_every_step(cfg, monkeypatch):
    case = _compiled(cfg.case("fig08c"), 0.03)
    traj = simulate(case)
    exact, _ = _both(case, traj)
    calls = []
    every_step = PeakAccumulator._add_exact

    def counted(self, *args):
        calls.append(args[0].size)
        return every_step(self, *args)

    monkeypatch.setattr(peaks_module, "MAX_CANDIDATES", 0)
    monkeypatch.setattr(PeakAccumulator, "_add_exact", counted)
    fallback = PeakAccumulator(Model(case), fast=True)
    fallback.add(traj.step_t, traj.step_z, traj.step_contact, traj.step_vimp)
    assert sum(calls) == traj.step_t.size and fallback.result() == exact


def test_step_quantities_force_and_penetration_are_numpys(cfg):
    """delta (Eq. 4) and F_n (Eq. 17) bit for bit; |M| (Eq. 29) within 1e-14 relative where
    it can be the peak, an upper bound below half the peak elsewhere; the diamond angle in
    the order of alpha (Eq. 11)."""
    case = _compiled(cfg.case("fig08c"), 0.03)
    traj = simulate(case)
    model = Model(case)
    n = traj.step_t.size
    out = [np.empty(n) for _ in range(4)]
    ext = np.empty(6)
    step_quantities(traj.step_t, traj.step_z, traj.step_contact, traj.step_vimp, pack_peak_params(model), *out, ext)
    delta, f_n, abs_m, dia = out
    ref = model.peak_quantities(traj.step_t, traj.step_z, traj.step_contact, traj.step_vimp)
    assert np.array_equal(delta, ref["delta"]) and np.array_equal(f_n, ref["f_n"])
    exact_m = np.abs(ref["moment"])
    top = exact_m.max()
    near = exact_m >= top * (1 - 1e-6)
    np.testing.assert_allclose(abs_m[near], exact_m[near], rtol=1e-14, atol=0)
    # the other steps may carry the bound instead: never below |M|, and outside the
    # candidates' window of the peak where it differs from |M|
    assert np.all(abs_m >= exact_m * (1 - 1e-14))
    bounded = abs_m > exact_m * (1 + 1e-14)
    assert np.all(abs_m[bounded] < top * (1 - peaks_module.CANDIDATE_WINDOW))
    assert 0 < bounded.sum() < n  # the bound is used, and not everywhere
    cc = traj.step_contact
    assert np.isnan(dia[~cc]).all()
    order = np.argsort(ref["alpha"][cc], kind="stable")
    assert np.all(np.diff(dia[cc][order]) >= 0)
    assert list(ext) == [delta.max(), f_n.max(), abs_m.max(), dia[cc].min(), dia[cc].max(), 1.0]


def test_diamond_angle_orders_directions_as_atan2():
    from numba import njit

    @njit
    def many(x, y):
        out = np.empty(x.size)
        for i in range(x.size):
            out[i] = diamond_angle(x[i], y[i])
        return out

    rng = np.random.default_rng(3)
    x = np.r_[rng.normal(size=5000), -1.0, -1.0, 1.0, 1.0, 0.0, 0.0]
    y = np.r_[rng.normal(size=5000), 0.0, -0.0, 0.0, -0.0, 1.0, -1.0]
    d = many(x, y)
    order = np.argsort(np.arctan2(y, x), kind="stable")
    assert np.all(np.diff(d[order]) >= 0) and np.all(np.diff(d[order])[:-1] >= 0)
    assert list(d[-6:]) == [4.0, 0.0, 2.0, 2.0, 3.0, 1.0]  # pi, -pi, 0, -0, pi/2, -pi/2


def test_candidates_are_the_first_step_and_those_past_each_threshold():
    f = np.array([0.0, 5.0, 9.0, 1.0, 9.0])
    m = np.array([0.0, 3.0, 1.0, 7.0, 0.0])
    a = np.array([np.nan, 2.5, 2.0, 1.0, 3.5])
    contact = np.array([False, True, True, True, True])
    out = np.empty(5, dtype=np.int64)
    n = candidates(f, m, a, contact, 9.0, 7.0, 1.0, 3.5, out)
    assert list(out[:n]) == [0, 2, 3, 4]
    n = candidates(f, m, a, contact, np.inf, np.inf, -np.inf, np.inf, out)
    assert list(out[:n]) == [0]
    assert candidates(f, m, a, contact, 0.0, np.inf, -np.inf, np.inf, np.empty(3, dtype=np.int64)) == -1
