"""The claims at the v0, xi fitted to Table 2 (hipdyn.claims_at_fit): which points are run and
how their claims are gathered."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from hipdyn import claims_at_fit as caf


def _calibration(valley_mask, is_valley=True, fit=(1e-3, 1.0)):
    v0 = np.logspace(-5, 0, 6)
    xi = np.logspace(-2, 3, 6)
    return xr.Dataset(
        {"valley": (("v0", "xi"), np.asarray(valley_mask, dtype=np.int8))},
        coords={"v0": v0, "xi": xi},
        attrs={"fit_v0": fit[0], "fit_xi_value": fit[1], "valley_is_valley": int(is_valley),
               "reading": "made_up", "reading_override": "kinematics:\n  alpha_dot: printed\n"},
    )


def test_without_a_valley_only_the_fit_is_run():
    mask = np.zeros((6, 6))
    mask[2, 3] = 1
    pts = caf.fit_points(_calibration(mask, is_valley=False))
    assert pts == [("fit", 1e-3, 1.0)]


def test_the_valley_is_sampled_from_end_to_end():
    mask = np.zeros((6, 6))
    for k in range(6):  # a diagonal valley: v0 xi constant
        mask[k, 5 - k] = 1
    mask[0, 0] = 1
    pts = caf.fit_points(_calibration(mask), n_valley=3)
    assert pts[0][0] == "fit" and [p[0] for p in pts[1:]] == ["valley"] * 3
    v0 = [p[1] for p in pts[1:]]
    xi = [p[2] for p in pts[1:]]
    # the valley's two ends (smallest and largest log v0 + log xi) are both among the points
    s = np.log10(v0) + np.log10(xi)
    assert s.min() == pytest.approx(-7.0) and s.max() == pytest.approx(-2.0)
    assert all(mask[list(np.logspace(-5, 0, 6)).index(a), list(np.logspace(-2, 3, 6)).index(b)] for a, b in zip(v0, xi))


def test_the_points_are_gathered_with_their_reading(monkeypatch):
    mask = np.zeros((6, 6))
    mask[1, 1] = mask[3, 3] = 1
    seen = []

    def fake(cfg_data, override, v0, xi):
        seen.append((override, v0, xi))
        claims = {c: (float(i), "supported" if i % 2 else "contradicted") for i, c in enumerate(caf.CLAIM_IDS)}
        return {"claims": claims, "score": 6.0, "failures": "", "wall_s": 0.1}

    monkeypatch.setattr(caf, "evaluate_point", fake)
    out = caf.claims_at_fit({}, {"made_up": _calibration(mask)}, n_valley=2)
    assert out.sizes == {"point": 3, "claim": 12}
    assert list(out["kind"].values) == ["fit", "valley", "valley"]
    assert all(o == {"kinematics": {"alpha_dot": "printed"}} for o, _, _ in seen)
    assert float(out["value"].sel(claim="C5")[0]) == 4.0
    assert str(out["verdict"].sel(claim="C2")[0].values) == "supported"


def test_a_file_that_is_not_a_calibration_is_refused(tmp_path, capsys):
    p = tmp_path / "other.nc"
    xr.Dataset({"a": ("x", [1.0])}).to_netcdf(p)
    assert caf.main([str(p), "--out", str(tmp_path / "o.nc")]) == 1
    err = capsys.readouterr().err
    assert "not a calibration dataset" in err and err.count("\n") == 1
