"""solver.method: scipy's DOP853 beside RK45 in the solve_ivp engine (the accuracy benchmark's
higher-order pair), and its refusal with the compiled engine."""

from __future__ import annotations

import numpy as np
import pytest

from hipdyn.config import ConfigError
from hipdyn.engines.driver import simulate
from helpers import make_config


def _case(config_data, **solver):
    return make_config(config_data, a={"time": {"end_s": 0.005}, "solver": solver}).case("a")


def test_dop853_runs_the_same_events_and_agrees_with_rk45(config_data):
    rk = simulate(_case(config_data, engine="solve_ivp", method="RK45"))
    dop = simulate(_case(config_data, engine="solve_ivp", method="DOP853"))
    assert dop.events.kind == rk.events.kind
    np.testing.assert_allclose(dop.events.t, rk.events.t, rtol=1e-6)
    c = rk.case.geometry.clearance
    assert np.abs(dop.grid_z[:2] - rk.grid_z[:2]).max() < 1e-4 * c  # positions within 0.01 % of c
    assert dop.n_steps < rk.n_steps  # the higher order takes longer steps


def test_dop853_needs_the_solve_ivp_engine(config_data):
    with pytest.raises(ConfigError, match="solver.method: 'DOP853' needs solver.engine: solve_ivp"):
        _case(config_data, engine="compiled", method="DOP853")
