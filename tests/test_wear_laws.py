"""The wear laws of hipdyn.analysis.wear_laws against hand-computed cases."""

import math

import numpy as np
import pytest

from hipdyn.analysis import wear, wear_laws
from hipdyn.analysis.wear import CupGrid, map_volume
from hipdyn.analysis.cup_contact import HertzPatch
from hipdyn.analysis.wear_laws import area_law, archard, cell_integrals, cross_shear, cross_shear_archard


class Uniform:
    """A contact model with one pressure p0 [Pa] on the cells ``mask`` (all by default)."""

    def __init__(self, p0, mask=None):
        self.p0, self.mask = p0, mask

    def pressure(self, grid, n, f_n, depth=None):
        p = np.full((np.size(f_n), grid.n_polar * grid.n_azimuth), self.p0)
        if self.mask is not None:
            p[:, ~self.mask] = 0.0
        return p


def _samples(omegas, m=40):
    """m samples per angular velocity of ``omegas`` (each a 3-vector), contact at the pole."""
    om = np.concatenate([np.repeat(np.asarray(o, dtype=float)[:, None], m, axis=1) for o in omegas], axis=1)
    k = om.shape[1]
    n = np.repeat(np.array([[0.0], [1.0], [0.0]]), k, axis=1)
    return n, np.full(k, 1000.0), om


def test_unidirectional_sliding_has_no_cross_shear():
    """Flexion back and forth about one axis: every cell slides along one line, CS = 0."""
    grid = CupGrid(0.016, 18, 36)
    n, f, om = _samples([(0.0, 0.0, 2.0), (0.0, 0.0, -1.0)])
    ints = cell_integrals(grid, Uniform(1e6), n, f, om, 1e-3, 0.0159)
    cs = cross_shear(ints)
    assert np.all(ints["work"] > 0)
    assert np.max(cs) < 1e-12


def test_crossing_path_with_equal_work_has_cross_shear_one_half():
    """At one cell, equal work along e_beta and along e_phi (omega along e_phi, then along
    e_beta, same speed): T = W/2 diag(1, 1), CS = 0.5; a third of the work crossing gives
    CS = 1/3 (T = diag(2, 1) W/3)."""
    grid = CupGrid(0.016, 18, 36)
    e_b, e_p = wear_laws.tangent_basis(grid)
    j = 5 * 36 + 7
    mask = np.zeros(18 * 36, dtype=bool)
    mask[j] = True
    n, f, om = _samples([e_p[:, j] * 1.5, e_b[:, j] * 1.5])
    ints = cell_integrals(grid, Uniform(2e6, mask), n, f, om, 1e-3, 0.0159)
    assert cross_shear(ints)[j] == pytest.approx(0.5, abs=1e-12)
    # W = p |v| dt summed: 2e6 Pa x (1.5 rad/s x 0.0159 m) x 1e-3 s x 80 samples
    assert ints["work"][j] == pytest.approx(2e6 * 1.5 * 0.0159 * 1e-3 * 80, rel=1e-12)
    n, f, om = _samples([e_p[:, j], e_p[:, j], e_b[:, j]])
    assert cross_shear(cell_integrals(grid, Uniform(2e6, mask), n, f, om, 1e-3, 0.0159))[j] == \
        pytest.approx(1.0 / 3.0, abs=1e-12)
    # k_0 + k_cs CS: (1 + 4 / 3) W at CS = 1/3
    ints = cell_integrals(grid, Uniform(2e6, mask), n, f, om, 1e-3, 0.0159)
    h = cross_shear_archard(ints, 1e-15, 4e-15)
    assert h[j] == pytest.approx((1e-15 + 4e-15 / 3.0) * ints["work"][j], rel=1e-12)


def test_archard_with_contact_point_slip_is_the_wear_map():
    """Archard's law through the cell integrals, each cell at the contact point's speed, is
    hipdyn.analysis.wear.wear_map (the numpy path) to round-off."""
    rng = np.random.default_rng(3)
    grid = CupGrid(0.016, 30, 60)
    m = 300
    n = rng.normal(size=(3, m)) * 0.2 + np.array([[0.0], [1.0], [0.0]])
    n /= np.linalg.norm(n, axis=0)
    f = rng.uniform(0.0, 3000.0, m)
    slip = rng.uniform(0.0, 0.05, m)
    om = rng.normal(size=(3, m))
    k_a = 1.3e-3
    ref = wear.wear_map(grid, n, f, slip, 1e-4, k_a, 8e-17, compiled=False).ravel()
    ints = cell_integrals(grid, HertzPatch(k_a), n, f, om, 1e-4, 0.0159, slip=slip)
    got = archard(ints, 8e-17)
    assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(ref)


def test_area_law_on_a_hertz_patch():
    """A load held at the pole, the contact point sliding at s0: the area law's volume is C x
    the cap area 2 pi R_b^2 (1 - cos(a / R_b)) x the sliding distance, a the Hertz radius
    (to the grid's resolution of the cap's edge)."""
    r_b, k_a, f0, s0, dt, m = 0.016, 4.0e-4, 2000.0, 0.03, 1e-3, 50
    grid = CupGrid(r_b, 360, 90)
    n = np.repeat(np.array([[0.0], [1.0], [0.0]]), m, axis=1)
    om = np.repeat(np.array([[0.0], [0.0], [1.0]]), m, axis=1)
    ints = cell_integrals(grid, HertzPatch(k_a), n, np.full(m, f0), om, dt, 0.0159, slip=np.full(m, s0))
    a = k_a * f0 ** (1.0 / 3.0)
    cap = 2.0 * math.pi * r_b**2 * (1.0 - math.cos(a / r_b))
    v = map_volume(grid, area_law(ints, 2.5e-9).reshape(grid.n_polar, grid.n_azimuth))
    assert v == pytest.approx(2.5e-9 * cap * s0 * m * dt, rel=2e-3)


def test_archard_volume_of_a_spinning_head_on_a_uniform_cap():
    """Spin about the pole at omega0 on a uniform pressure p0 over the cap beta < beta0: each
    cell slides at omega0 R_j sin(beta), so V = k p0 omega0 R_j T 2 pi R_b^2 (beta0 / 2 -
    sin(2 beta0) / 4)."""
    r_b, r_j, p0, w0, dt, m, b0 = 0.016, 0.0159, 1e6, 2.0, 1e-3, 20, math.radians(30.0)
    grid = CupGrid(r_b, 360, 36)
    mask = np.repeat((grid.polar < b0)[:, None], grid.n_azimuth, axis=1).ravel()
    n = np.repeat(np.array([[0.0], [1.0], [0.0]]), m, axis=1)
    om = np.repeat(np.array([[0.0], [w0], [0.0]]), m, axis=1)
    ints = cell_integrals(grid, Uniform(p0, mask), n, np.full(m, 1.0), om, dt, r_j)
    v = map_volume(grid, archard(ints, 1e-16).reshape(grid.n_polar, grid.n_azimuth))
    exact = 1e-16 * p0 * w0 * r_j * m * dt * 2.0 * math.pi * r_b**2 * (b0 / 2.0 - math.sin(2.0 * b0) / 4.0)
    assert v == pytest.approx(exact, rel=1e-4)
    # a spin slides every cell along its azimuth only: no cross-shear
    assert np.max(cross_shear(ints)) < 1e-12


@pytest.mark.parametrize("law, kwargs, key", [
    (archard, {"wear_factor": math.nan}, "wear_factor"),
    (archard, {"wear_factor": -1e-16}, "wear_factor"),
    (cross_shear_archard, {"k_0": 1e-16, "k_cs": -1.0}, "k_cs"),
    (cross_shear_archard, {"k_0": math.inf, "k_cs": 1.0}, "k_0"),
    (area_law, {"coefficient": -2.0}, "coefficient"),
    (area_law, {"coefficient": "x"}, "coefficient"),
])
def test_bad_coefficients_are_refused_in_one_line(law, kwargs, key):
    ints = {k: np.ones(3) for k in ("work", "t_bb", "t_bp", "t_pp", "sliding_in_contact")}
    with pytest.raises(ValueError) as exc:
        law(ints, **kwargs)
    msg = str(exc.value)
    assert msg.startswith(f"{key}: ") and "\n" not in msg


def test_a_law_without_its_coefficient_is_refused():
    ints = {k: np.ones(3) for k in ("work", "t_bb", "t_bp", "t_pp", "sliding_in_contact")}
    with pytest.raises(ValueError, match="cross_shear_archard: coefficient 'k_cs' is required"):
        wear_laws.depth("cross_shear_archard", ints, k_0=1e-16)
    with pytest.raises(ValueError, match="law: 'wang' is not one of"):
        wear_laws.depth("wang", ints)
    with pytest.raises(ValueError, match="area: unknown coefficient 'k'"):
        wear_laws.depth("area", ints, coefficient=1.0, k=2.0)
    assert np.all(wear_laws.depth("area", ints, coefficient=3.0) == 3.0)


def test_archard_with_the_elastic_foundation_is_its_wear_map():
    """The same through the liner's elastic foundation: the cell integrals at the contact
    point's speed give wear.wear_map(contact_model=...) to round-off."""
    from hipdyn.analysis.cup_contact import ElasticFoundation

    rng = np.random.default_rng(5)
    grid = CupGrid(0.01615, 30, 60)
    ef = ElasticFoundation.for_couple("ceramic_on_polyethylene", 0.016)
    m = 40
    n = rng.normal(size=(3, m)) * 0.1 + np.array([[0.0], [1.0], [0.0]])
    n /= np.linalg.norm(n, axis=0)
    f = rng.uniform(300.0, 3000.0, m)
    slip = rng.uniform(0.001, 0.05, m)
    ref = wear.wear_map(grid, n, f, slip, 1e-4, None, 8e-17, compiled=False, contact_model=ef).ravel()
    ints = cell_integrals(grid, ef, n, f, rng.normal(size=(3, m)), 1e-4, 0.016, slip=slip)
    got = archard(ints, 8e-17)
    assert np.max(ref) > 0
    assert np.max(np.abs(got - ref)) <= 1e-9 * np.max(ref)


@pytest.mark.parametrize("model", ["uniform", "hertz", "elastic_foundation"])
@pytest.mark.parametrize("with_slip", [False, True])
def test_numba_loops_are_the_numpy_integrals(model, with_slip):
    """The numba loops (over the cells that carry pressure; Hertz's field laid by the loop
    itself) give the numpy integrals over every cell to round-off, for each contact model, with
    each cell's own speed and with the contact point's, including samples at rest (omega = 0)
    and a cell strip without pressure."""
    pytest.importorskip("numba")
    from hipdyn.analysis.cup_contact import ElasticFoundation

    rng = np.random.default_rng(11)
    grid = CupGrid(0.01615, 30, 60)
    m = 300
    n = rng.normal(size=(3, m)) * 0.2 + np.array([[0.0], [1.0], [0.0]])
    n /= np.linalg.norm(n, axis=0)
    f = rng.uniform(300.0, 3000.0, m)
    f[::17] = 0.0
    om = rng.normal(size=(3, m))
    om[:, ::13] = 0.0
    slip = rng.uniform(0.001, 0.05, m) if with_slip else None
    mask = np.ones(30 * 60, dtype=bool)
    mask[:200] = False
    cm = {"uniform": Uniform(2e6, mask), "hertz": HertzPatch(2.5e-4),
          "elastic_foundation": ElasticFoundation.for_couple("ceramic_on_polyethylene", 0.016)}[model]
    ref = cell_integrals(grid, cm, n, f, om, 1e-4, 0.016, slip=slip, chunk=64, compiled=False)
    got = cell_integrals(grid, cm, n, f, om, 1e-4, 0.016, slip=slip, chunk=64, compiled=True)
    for key in wear_laws.INTEGRALS:
        assert np.max(ref[key]) > 0
        assert np.max(np.abs(got[key] - ref[key])) <= 1e-12 * np.max(np.abs(ref[key])), key
    assert np.array_equal(cross_shear(got) > 0, cross_shear(ref) > 0)
