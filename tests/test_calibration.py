"""The v0 / xi calibration on Table 2: the fit recovers known parameters from synthetic
ratios, the profiles and the valley are those of made-up misfit surfaces, bad input is
refused with one line; the runner's configurations are the Table 2 cases with the point's
changes only, and its piecewise-linear load is linear between the control points."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from hipdyn import calibrate as runs
from hipdyn.analysis import calibration as cal
from hipdyn.config import Config
from hipdyn.model import contact
from hipdyn.model.iso14242 import WalkingCycle

C_F, C_D = 0.15, 0.10
#: sliding speeds of six made-up rows [m s-1]: different speeds make v0 and xi separable
SPEEDS = np.array([0.004, 0.006, 0.01, 0.015, 0.02, 0.03])


def synthetic_ratios(v0, xi, speeds=SPEEDS):
    """P_dyn / P_qs of a ball sliding steadily at ``speeds``: F_n = f_y / sqrt(1 + mu^2),
    so the ratio is (1 + mu^2)^(-1/6) with mu the Stribeck law (Eq. 20)."""
    mu = contact.stribeck(speeds, C_F, C_D, v0, xi)
    return (1.0 + mu**2) ** (-1.0 / 6.0)


def surface_of(v0s, xis, published):
    return np.array([[cal.misfit(synthetic_ratios(a, b), published) for b in xis] for a in v0s])


def test_fit_recovers_known_v0_and_xi_from_synthetic_ratios():
    v0_true, xi_true = 2.0e-3, 60.0
    published = synthetic_ratios(v0_true, xi_true)
    v0s, xis = np.logspace(-5, 0, 11), np.logspace(-2, 4, 13)
    s = surface_of(v0s, xis, published)
    best = cal.grid_minimum(v0s, xis, s)
    # the grid's best point is the grid point nearest the truth (0.5 decade spacing)
    assert abs(math.log10(best["v0"] / v0_true)) <= 0.25 + 1e-9
    assert abs(math.log10(best["xi"] / xi_true)) <= 0.25 + 1e-9
    fit = cal.refine(lambda a, b: float(cal.misfit(synthetic_ratios(a, b), published)), best["v0"], best["xi"],
                     (v0s[0], v0s[-1]), (xis[0], xis[-1]), step_decades=(0.5, 0.5), max_evaluations=300,
                     xatol_decades=1e-4, fatol=1e-16)
    assert fit["v0"] == pytest.approx(v0_true, rel=0.02)
    assert fit["xi"] == pytest.approx(xi_true, rel=0.02)
    assert fit["misfit"] < 1e-3 * best["misfit"]
    assert len(fit["evaluations"]) <= 300


def test_refine_fits_v0_alone_when_xi_is_unused():
    """A law without xi (coulomb_tanh): only v0 moves; xi stays at its start."""
    speeds = SPEEDS

    def ratios(v0):
        mu = contact.stribeck(speeds, C_F, C_D, v0, 1.0, law="coulomb_tanh")
        return (1.0 + mu**2) ** (-1.0 / 6.0)

    published = ratios(8e-3)
    fit = cal.refine(lambda a, b: float(cal.misfit(ratios(a), published)), 1e-3, 100.0, (1e-5, 1.0), (1e-2, 1e4),
                     step_decades=(0.5, 0.5), max_evaluations=200, xatol_decades=1e-4, fatol=1e-16, fit_xi=False)
    assert fit["v0"] == pytest.approx(8e-3, rel=0.02)
    assert {e[1] for e in fit["evaluations"]} == {100.0}


def test_refine_moves_away_from_failed_runs():
    """A NaN misfit (failed run) is +inf for the optimiser; the result is a finite point."""
    def objective(a, b):
        return math.nan if a > 1e-2 else (math.log10(a) + 3.0) ** 2 + (math.log10(b) - 1.0) ** 2

    fit = cal.refine(objective, 1e-2, 10.0, (1e-5, 1.0), (1e-2, 1e4), max_evaluations=200, xatol_decades=1e-3)
    assert math.isfinite(fit["misfit"])
    assert fit["v0"] == pytest.approx(1e-3, rel=0.05) and fit["xi"] == pytest.approx(10.0, rel=0.05)
    assert any(math.isnan(e[2]) for e in fit["evaluations"])


def test_profiles_and_valley_of_a_surface_flat_in_v0():
    """misfit = (log10 xi - 0.5)^2 + 1e-6: every v0 fits equally, xi is fixed near 3 s/m.
    The valley spans the whole v0 grid (5 decades) and one xi column."""
    v0s, xis = np.logspace(-5, 0, 11), np.logspace(-2, 4, 13)
    s = (np.log10(xis)[None, :] - 0.5) ** 2 + 1e-6 + 0.0 * v0s[:, None]
    prof = cal.profiles(v0s, xis, s)
    assert np.allclose(prof["v0"], 1e-6)  # min over xi at each v0: the same everywhere
    assert np.argmin(prof["xi"]) == 5 and xis[5] == pytest.approx(10**0.5)
    assert np.allclose(prof["best_xi_for_v0"], xis[5])
    val = cal.valley(v0s, xis, s, factor=2.0)
    assert val["is_valley"]
    assert val["v0_range"] == pytest.approx((1e-5, 1.0)) and val["v0_decades"] == pytest.approx(5.0)
    assert val["xi_range"] == pytest.approx((xis[5], xis[5])) and val["xi_decades"] == 0.0
    assert val["size"] == 11 and val["mask"][:, 5].all()


def test_valley_of_a_diagonal_trough_and_a_sharp_minimum():
    """A trough along log10 xi = -log10 v0 (the data fix the product v0 xi) is a valley in
    both directions; a paraboloid whose curvature is large against the tolerance is a point."""
    v0s, xis = np.logspace(-4, 0, 9), np.logspace(0, 4, 9)
    lv, lx = np.meshgrid(np.log10(v0s), np.log10(xis), indexing="ij")
    trough = (lv + lx) ** 2 + 1e-4 * (lv + 2.0) ** 2 + 1e-8
    val = cal.valley(v0s, xis, trough, factor=1.0, floor=1e-3)
    on_line = np.isclose(lv + lx, 0.0)
    assert val["mask"][on_line].all() and val["is_valley"]
    assert val["v0_decades"] == pytest.approx(4.0) and val["xi_decades"] == pytest.approx(4.0)
    sharp = (lv + 2.0) ** 2 + (lx - 2.0) ** 2
    point = cal.valley(v0s, xis, sharp, factor=2.0)
    assert not point["is_valley"] and point["size"] == 1
    assert point["v0_range"] == pytest.approx((1e-2, 1e-2)) and point["xi_range"] == pytest.approx((100.0, 100.0))


def test_valley_keeps_only_points_connected_to_the_minimum_and_skips_failed_points():
    v0s, xis = np.logspace(-3, 0, 4), np.logspace(0, 3, 4)
    s = np.full((4, 4), 1.0)
    s[0, 0], s[0, 1] = 1e-3, 1.5e-3  # the minimum and a neighbour within 2x
    s[3, 3] = 1.2e-3                  # as low, but far from the minimum
    s[1, 0] = np.nan                  # a failed run
    val = cal.valley(v0s, xis, s, factor=2.0)
    assert val["mask"].sum() == 2 and val["mask"][0, 0] and val["mask"][0, 1] and not val["mask"][3, 3]
    best = cal.grid_minimum(v0s, xis, s)
    assert (best["i"], best["j"], best["misfit"]) == (0, 0, 1e-3)
    prof = cal.profiles(v0s, xis, s)
    assert prof["v0"][1] == 1.0  # the NaN is skipped, not propagated


def test_misfit_and_published_ratios():
    rows = [{"p_dyn_MPa": 99.0, "p_qs_MPa": 100.0}, {"p_dyn_MPa": 50.0, "p_qs_MPa": 50.0}]
    pub = cal.published_ratios(rows)
    assert pub.tolist() == [0.99, 1.0]
    assert cal.misfit([[0.98, 1.01], [0.99, 1.0]], pub) == pytest.approx([2e-4, 0.0])
    assert math.isnan(cal.misfit([np.nan, 1.0], pub))
    # printing to 0.01 MPa: variance 0.01^2 / 12 per pressure, relative to each
    floor = cal.rounding_floor(rows)
    assert floor == pytest.approx(0.99**2 * (1 / 99**2 + 1 / 100**2) * 1e-4 / 12 + 2 / 50**2 * 1e-4 / 12)


@pytest.mark.parametrize("call, name", [
    (lambda: cal.grid_minimum([], [1.0], np.zeros((0, 1))), "v0_values"),
    (lambda: cal.grid_minimum([1e-3, np.nan], [1.0], np.zeros((2, 1))), "v0_values"),
    (lambda: cal.grid_minimum([1e-3], [1.0, 0.5], np.zeros((1, 2))), "xi_values"),
    (lambda: cal.grid_minimum([1e-3], [-1.0], np.zeros((1, 1))), "xi_values"),
    (lambda: cal.grid_minimum([1e-3], [1.0], np.full((1, 1), np.nan)), "misfit"),
    (lambda: cal.profiles([1e-3, 1e-2], [1.0], np.zeros((1, 2))), "misfit"),
    (lambda: cal.misfit([1.0, 1.0], [0.99, np.nan]), "published"),
    (lambda: cal.misfit([1.0], [0.99, 0.98]), "ratios"),
    (lambda: cal.published_ratios([]), "table2_rows"),
    (lambda: cal.published_ratios([{"p_dyn_MPa": float("nan"), "p_qs_MPa": 1.0}]), "table2_rows[0]"),
    (lambda: cal.valley([1e-3], [1.0], [[1.0]], factor=0.5), "factor"),
    (lambda: cal.valley([1e-3], [1.0], [[1.0]], floor=np.nan), "floor"),
    (lambda: cal.refine(lambda a, b: 0.0, np.nan, 1.0, (1e-5, 1.0), (1.0, 10.0)), "v0_start"),
    (lambda: cal.refine(lambda a, b: 0.0, 1e-3, 1.0, (1e-5, 1.0), (1.0, 10.0), method="BFGS"), "method"),
])
def test_bad_input_is_refused_with_one_line(call, name):
    with pytest.raises(cal.CalibrationError) as err:
        call()
    message = str(err.value)
    assert message.startswith(f"{name}:") and "\n" not in message


def test_runner_refuses_bad_settings_before_any_run(config_data):
    for kwargs, name in (({"v0_values": []}, "v0_values"), ({"xi_values": [1.0, np.nan]}, "xi_values"),
                         ({"max_steps": 0}, "max_steps"), ({"end_s": 0.05}, "end_s"), ({"workers": 0}, "workers")):
        with pytest.raises(cal.CalibrationError, match=rf"^{name}:") as err:
            runs.run_grid(config_data, **kwargs)
        assert "\n" not in str(err.value)
    with pytest.raises(cal.CalibrationError, match=r"^reading: 'nonsense'"):
        runs.calibrate_reading(config_data, "nonsense")


def test_point_configuration_changes_only_the_point(config_data):
    """The Table 2 cases of one point: the reading's override, v0, xi, the compiled engine,
    the span and the step budget; everything else as the project's cases."""
    data = runs.table2_config_data(config_data, runs.READINGS["spin_minus"], 3e-4, 7.0, end_s=0.111, max_steps=12345)
    cfg = Config(data)
    project = Config(copy.deepcopy(config_data))
    assert [r["case"] for r in config_data["table2"]] == list(data["cases"])
    for name in data["cases"]:
        case, ref = cfg.case(name), project.case(name)
        assert case.friction.stribeck_velocity == 3e-4 and case.friction.decay == 7.0
        assert case.kinematics.spin_sign == -1.0 and ref.kinematics.spin_sign == 1.0
        assert case.solver.engine == "compiled" and case.solver.max_steps == 12345 and case.t_end == 0.111
        assert case.geometry == ref.geometry and case.initial_state == ref.initial_state
        assert case.contact == ref.contact and case.material == ref.material


def test_piecewise_linear_load_is_linear_between_control_points(config_data):
    iso = config_data["iso14242"]
    lin = runs.piecewise_linear_load(iso, step_s=1e-3)
    cycle = WalkingCycle(period=iso["period_s"], load_times=tuple(lin["load_time_s"]),
                         load_forces=tuple(lin["load_force_N"]), flexion_mean=0.0, flexion_amplitude=0.0)
    knots = np.append(iso["load_time_s"], iso["period_s"])
    values = np.append(iso["load_force_N"], iso["load_force_N"][0])
    t = np.linspace(0.0, 0.999, 4000)
    near_knot = np.min(np.abs(t[:, None] - knots[None, :]), axis=1) < 1e-3
    exact = np.interp(t, knots, values)
    assert np.allclose(cycle.load_array(t)[~near_knot], exact[~near_knot], rtol=0, atol=1e-6)
    # the peaks stay the configured 3 kN at the control points
    assert cycle.load(0.11) == pytest.approx(3000.0) and cycle.load(0.5) == pytest.approx(3000.0)
    # and the shape differs from the PCHIP just before the peak (the point of the comparison)
    pchip = Config(copy.deepcopy(config_data)).cycle
    assert abs(cycle.load(0.09) - pchip.load(0.09)) > 10.0
