"""hipdyn.analysis.claims, part by part: for each part of a claim a made-up dataset it fails
on (and one it holds on), and the datasets on which a part can not be tested, which must be
reported "not evaluable" and must not count as held."""

from __future__ import annotations

import numpy as np
import pytest

from hipdyn.analysis import claims

from helpers import make_config
from claim_series import CYCLE, SHORT, _c10_case, bouncing, oscillating, series

NE = claims.NOT_EVALUABLE


@pytest.fixture(scope="module")
def y(config_data):
    """The case record of fig08a's configuration (the article's friction)."""
    return make_config(config_data, high={}).case_yaml("high")


@pytest.fixture(scope="module")
def yamls(config_data):
    cfg = make_config(config_data, high={}, low={"friction": {"static_coefficient": 0.00015,
                                                               "dynamic_coefficient": 0.0001}})
    return {n: cfg.case_yaml(n) for n in ("high", "low")}


def status(result, name):
    return result.details["parts"][name]["status"]


# ---- C2 -----------------------------------------------------------------------------------
C2_BOUNCES, C2_FREE, C2_SHARP = ("bounces several times", "starts in free flight, stress 0 there under load",
                                 "sharp rise at each impact")


def test_c2_one_rebound_is_not_several(y):
    r = claims.claim_c2({"a": bouncing(y, 3, first_s=1e-3), "b": bouncing(y, 1, first_s=1e-3)})
    assert status(r, C2_BOUNCES) == claims.FAILED and "b" in r.details["parts"][C2_BOUNCES]["reason"]
    assert r.verdict == claims.CONTRADICTED  # the principal part fails, whatever the side parts do
    assert status(r, C2_FREE) == status(r, C2_SHARP) == claims.HELD


def test_c2_starting_in_contact_fails_free_flight(y):
    r = claims.claim_c2({"a": bouncing(y, 2, first_s=0.0)})
    assert status(r, C2_FREE) == claims.FAILED and r.verdict == claims.PARTLY
    assert status(r, C2_BOUNCES) == claims.HELD


def test_c2_stress_in_free_flight_fails(y):
    ds = bouncing(y, 2, first_s=1e-3)
    ds["p_max_dyn"][ds["in_contact"].values == 0] = 1.0
    r = claims.claim_c2({"a": ds})
    assert status(r, C2_FREE) == claims.FAILED and r.verdict == claims.PARTLY


def test_c2_free_flight_without_load_is_not_evaluable(y):
    """With f_y = 0 in free flight a zero stress there tells nothing: not evaluable, not held."""
    r = claims.claim_c2({"a": bouncing(y, 2, first_s=1e-3, f_y=0.0)})
    assert status(r, C2_FREE) == NE and r.verdict == claims.PARTLY
    assert "not evaluable" in r.value_text


def test_c2_slow_rise_fails(y):
    r = claims.claim_c2({"a": bouncing(y, 2, first_s=1e-3, rise_s=3e-3, contact_s=4e-3)})
    assert status(r, C2_SHARP) == claims.FAILED and r.verdict == claims.PARTLY


def test_c2_a_case_that_does_not_sit_leaves_the_bounces_untested_unless_another_fails(y):
    never = bouncing(y, 3, sit_after=False, first_s=1e-3)
    r = claims.claim_c2({"a": bouncing(y, 2, first_s=1e-3), "b": never})
    assert status(r, C2_BOUNCES) == NE and r.verdict == claims.NOT_EVALUATED
    r = claims.claim_c2({"a": bouncing(y, 0, first_s=1e-3), "b": never})
    assert status(r, C2_BOUNCES) == claims.FAILED and r.verdict == claims.CONTRADICTED


# ---- C3 -----------------------------------------------------------------------------------
def test_c3_shorter_contacts_not_evaluable_without_rebounds_in_case_a(y):
    """Case a sits at its first impact: no rebound contact to compare c's with, and a delay of
    0 from impact to sitting, which c's bounces exceed."""
    a = bouncing(y, 0, rise_s=1e-3)
    c = bouncing(y, 3, rise_s=2e-5, first_s=2e-3)
    r = claims.claim_c3(a, c)
    assert status(r, "shorter contacts") == NE and "case" in r.details["parts"]["shorter contacts"]["reason"]
    assert status(r, "faster rise") == status(r, "later settling") == claims.HELD
    assert r.verdict == claims.PARTLY


def test_c3_a_later_first_impact_is_not_a_later_settling(y):
    """c falls further and hits later, then sits at once: later on the clock, not later after
    its impact, so the part fails."""
    a = bouncing(y, 1, rise_s=5e-5, contact_s=2e-4)
    c = bouncing(y, 0, rise_s=2e-5, first_s=5e-3)
    r = claims.claim_c3(a, c)
    assert c["time"].size and r.details["c"]["seat_time_s"] > r.details["a"]["seat_time_s"]
    assert status(r, "later settling") == claims.FAILED


def test_c3_longer_contacts_fail(y):
    a = bouncing(y, 1, rise_s=5e-5, contact_s=1e-4)
    c = bouncing(y, 3, rise_s=2e-5, contact_s=3e-4, first_s=2e-3)
    r = claims.claim_c3(a, c)
    assert status(r, "shorter contacts") == claims.FAILED
    assert status(r, "faster rise") == status(r, "later settling") == claims.HELD and r.verdict == claims.PARTLY


def test_c3_no_case_sits_not_evaluated(y):
    r = claims.claim_c3(bouncing(y, 0, sit_after=False), bouncing(y, 0, sit_after=False))
    assert r.verdict == claims.NOT_EVALUATED


# ---- C5 -----------------------------------------------------------------------------------
def test_c5_growth_fails_and_holds(y):
    stance = np.minimum(CYCLE / claims.SWING_START_S, 1.0)
    assert status(claims.claim_c5(oscillating(y, CYCLE, 0.9 - 0.3 * stance)), "grows") == claims.FAILED
    assert status(claims.claim_c5(oscillating(y, CYCLE, 0.3 + 0.6 * stance)), "grows") == claims.HELD


def test_c5_growth_not_evaluable_without_contact_in_the_first_third(y):
    """Sits at 0 with an 11 ms contact, flies until 0.3 s: the first third of the stance after
    sitting has too little contact to measure; a large amplitude is then only partly supported."""
    ds = oscillating(y, CYCLE, 0.9, events=((0.0, 1), (0.011, -1), (0.3, 1)))
    r = claims.claim_c5(ds)
    assert status(r, "grows") == NE and r.verdict == claims.PARTLY and r.value > 0.5


# ---- C7 -----------------------------------------------------------------------------------
def test_c7_constant_dif_everywhere_is_no_contrast(y):
    r = claims.claim_c7(series(y, CYCLE, dif=1e20))
    assert r.verdict == claims.CONTRADICTED and r.value == 0.0


# ---- C8 -----------------------------------------------------------------------------------
def test_c8_a_sweep_in_the_start_transient_does_not_count(y):
    """Fig. 10's case sweeps 60 deg in its first 5 ms and then stays within 12 deg: after the
    transient its arc is 1.2 times Fig. 11's, below the factor 2."""
    deg = np.where(CYCLE < 0.005, 30.0 + 60.0 * CYCLE / 0.005, 84.0 + 12.0 * CYCLE)
    fig10 = series(y, CYCLE, alpha=np.radians(deg))
    fig11 = series(y, CYCLE, alpha=np.radians(np.linspace(85.0, 95.0, CYCLE.size)))
    r = claims.claim_c8(fig10, fig11)
    assert status(r, "wider") == claims.FAILED and status(r, "both sides") == claims.HELD
    assert r.verdict == claims.PARTLY and r.value == pytest.approx(1.2, rel=0.01)
    # the transient is reported beside it
    assert r.details["transient_fig10_deg"][2] == pytest.approx(60.0 * 0.0049 / 0.005)  # last sample 4.9 ms
    assert r.details["ratio_whole_span"] > claims.C8_ARC_RATIO


def test_c8_no_contact_after_the_transient_not_evaluated(y):
    fig10 = series(y, CYCLE, events=((0.0, 1), (0.005, -1)))
    fig11 = series(y, CYCLE, alpha=np.radians(np.linspace(85.0, 95.0, CYCLE.size)))
    assert claims.claim_c8(fig10, fig11).verdict == claims.NOT_EVALUATED


# ---- C9 -----------------------------------------------------------------------------------
C9_PREMISE = "d's tangential impact velocity larger"


def test_c9_premise_fails_when_d_is_not_faster_tangentially(y):
    d, a = oscillating(y, SHORT, 0.03), oscillating(y, SHORT, 0.01, vx=0.02)
    r = claims.claim_c9(d, a)
    assert status(r, C9_PREMISE) == claims.FAILED and r.verdict == claims.PARTLY


def test_c9_premise_not_evaluable_without_velocities(y):
    d, a = oscillating(y, SHORT, 0.03).drop_vars(["vx", "vy"]), oscillating(y, SHORT, 0.01)
    r = claims.claim_c9(d, a)
    assert status(r, C9_PREMISE) == NE and r.verdict == claims.PARTLY


# ---- C10 ----------------------------------------------------------------------------------
def _stays(record, stays, edges=(80.0, 85.0, 90.0, 95.0, 100.0)):
    return _c10_case(record, stays, edges)


@pytest.mark.parametrize("share", [0.003, 0.03])
def test_c10_a_share_outside_the_band_is_not_about_one_percent(y, share):
    r = claims.claim_c10(_stays(y, [(82, 0.49, 50), (87, share, 50), (92, share, 80), (97, 0.51 - 2 * share, 80)]))
    assert status(r, "about 1 %") == claims.FAILED


def test_c10_both_sub_intervals_at_90_must_be_about_one_percent(y):
    r = claims.claim_c10(_stays(y, [(82, 0.49, 50), (87, 0.01, 50), (92, 0.1, 80), (97, 0.40, 80)]))
    assert status(r, "about 1 %") == claims.FAILED and r.details["shares_pct"][0] == pytest.approx(1.0, abs=0.05)


def test_c10_pressure_comparison_not_evaluable_without_contact_above_90(y):
    r = claims.claim_c10(_stays(y, [(82, 0.49, 50), (87, 0.01, 50), (89, 0.5, 80)], edges=(80, 85, 90, 95)))
    assert status(r, "greater above 90 deg") == NE
    assert r.verdict != claims.SUPPORTED


def test_c10_lower_pressure_above_90_fails(y):
    r = claims.claim_c10(_stays(y, [(82, 0.49, 60), (87, 0.01, 60), (92, 0.01, 40), (97, 0.49, 40)]))
    assert status(r, "greater above 90 deg") == claims.FAILED and status(r, "about 1 %") == claims.HELD


# ---- C11 ----------------------------------------------------------------------------------
def test_c11_correlation_not_evaluable_under_a_constant_load(yamls):
    """f_y constant: the correlation with the load is undefined, so "follows the load" is not
    evaluable and the other two parts holding give partly, not supported."""
    high = series(yamls["high"], CYCLE, moment=1e-3, name="high")
    low = series(yamls["low"], CYCLE, moment=1e-6, name="low")
    r = claims.claim_c11(high, low)
    assert status(r, "follows the load") == NE and r.verdict == claims.PARTLY
    assert status(r, "linear") == status(r, "pressure barely affected") == claims.HELD


def test_c11_pressure_change_fails(yamls):
    load = 300.0 + 2700.0 * np.sin(np.pi * CYCLE) ** 2
    high = series(yamls["high"], CYCLE, f_y=load, moment=1e-3 * load, name="high")
    low = series(yamls["low"], CYCLE, f_y=load, f_n=1050.0, moment=1e-6 * load, name="low")
    r = claims.claim_c11(high, low)
    assert status(r, "pressure barely affected") == claims.FAILED and r.verdict == claims.PARTLY


# ---- C12 ----------------------------------------------------------------------------------
def test_c12_parts_fail_alone(yamls):
    hi, lo = yamls["high"], yamls["low"]
    # as many impacts, sits later: "more impacts" fails
    r = claims.claim_c12(bouncing(hi, 0), bouncing(lo, 0, first_s=1e-3))
    assert status(r, "more impacts") == claims.FAILED and status(r, "sits later") == claims.HELD
    # more impacts but sits sooner: "sits later" fails
    r = claims.claim_c12(bouncing(hi, 0, first_s=5e-3), bouncing(lo, 2))
    assert status(r, "more impacts") == claims.HELD and status(r, "sits later") == claims.FAILED


def test_every_multi_part_claim_reports_its_parts(y, yamls):
    """The claims made of parts carry each part's status in their details."""
    two = bouncing(y, 2, first_s=1e-3)
    results = [claims.claim_c2({"a": two}), claims.claim_c3(two, two),
               claims.claim_c5(oscillating(y, CYCLE, 0.6)),
               claims.claim_c8(series(y, CYCLE), series(y, CYCLE)),
               claims.claim_c9(oscillating(y, SHORT, 0.03), oscillating(y, SHORT, 0.01))]
    for r in results:
        assert r.details["parts"] and all(p["status"] in (claims.HELD, claims.FAILED, NE)
                                          for p in r.details["parts"].values()), r.id
