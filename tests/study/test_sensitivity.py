"""Sensitivity: Sobol' indices of the Ishigami function, OAT lines cross-checked with the engine."""

import numpy as np
import pytest

from railride.frequency.sweep import SweepEngine
from railride.model.parameters import PAPER_VEHICLE
from railride.study.design import saltelli_design
from railride.study.runner import open_results, run_study
from railride.study.sensitivity import (
    oat_effects,
    oat_from_engine,
    ranking,
    sobol_from_results,
    sobol_indices,
    target,
)
from railride.study.spec import parse_study


def ishigami(x, a=7.0, b=0.1):
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def ishigami_indices(a=7.0, b=0.1):
    """Closed form (Ishigami & Homma 1990; Saltelli et al. 2008, sec. 4.7)."""
    v1 = 0.5 * (1 + b * np.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * np.pi**8 * 8 / 225
    var = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / var, np.array([v1 + v13, v2, v13]) / var


TOL = 0.02
"""Absolute tolerance on every index with N = 8192 base samples (the estimator's spread is ~0.005)."""


@pytest.mark.parametrize("seed", [1, 2], ids=["seed1", "seed2"])
def test_sobol_indices_of_the_ishigami_function(seed):
    s1_true, st_true = ishigami_indices()
    v, block = saltelli_design([(-np.pi, np.pi)] * 3, 8192, seed=seed)
    y = ishigami(v)
    res = sobol_indices(y[block == 0], y[block == 1], np.stack([y[block == 2 + i] for i in range(3)]),
                        ["x1", "x2", "x3"], n_resamples=100, seed=seed)
    np.testing.assert_allclose(res.first_order, s1_true, atol=TOL)
    np.testing.assert_allclose(res.total_order, st_true, atol=TOL)
    assert np.all(res.total_order_ci[:, 0] <= res.total_order) and np.all(res.total_order <= res.total_order_ci[:, 1])
    df = res.to_pandas()
    assert df["parameter"].tolist()[:2] == ["x1", "x2"]  # ranked by total index: 0.558 > 0.442 > 0.244
    assert res.plot().get_ylabel().startswith("Sobol")


def grid_study():
    return parse_study({"study": {"speeds": [60, 140, 220], "points": ["M", "B2"], "chunk_size": 4},
                        "parameters": {"secondary_vertical_damping": [20e3, 34.28e3, 50e3],
                                       "primary_damping": [15e3, 26.105e3, 40e3]}})


@pytest.fixture(scope="module")
def grid_results(tmp_path_factory):
    out = tmp_path_factory.mktemp("grid")
    run_study(grid_study(), out, workers=1)
    return open_results(out)


def test_oat_lines_on_a_grid_equal_direct_engine_runs(grid_results):
    oat = oat_effects(grid_results, "wz_rq", "B2")
    assert oat.reference == {"secondary_vertical_damping": 34.28e3, "primary_damping": 26.105e3}
    eng = SweepEngine([60, 140, 220], ["M", "B2"])
    x, y = oat.lines["secondary_vertical_damping"]
    direct = [eng.evaluate(PAPER_VEHICLE.replace(secondary_vertical_damping=float(v)))[0][:, 1, 0].max() for v in x]
    np.testing.assert_array_equal(y, direct)
    df = oat.to_pandas()
    row = df.set_index("parameter").loc["secondary_vertical_damping"]
    assert row["effect"] == pytest.approx(max(direct) - min(direct), rel=1e-15)
    assert df["rank"].tolist() == [1, 2] and df["effect"].is_monotonic_decreasing


@pytest.mark.parametrize("quantity, point, label", [
    ("wz_rq", "B2", "max Wz RQ over speed at B2 [-]"),
    ("rms", None, "max RMS acceleration over speed at the worst point [m/s$^2$]"),
], ids=["wz_rq-B2", "rms-worst"])
def test_the_oat_figure_names_its_target_with_the_registry_label_and_unit(grid_results, quantity, point, label):
    """oat.png's y axis: the index registry's label and unit (comfort_index(key).label / .unit), not the raw key."""
    from railride.comfort.indices import comfort_index
    from railride.units import unit_text

    q = comfort_index(quantity)
    assert label == f"max {q.label} over speed at {point or 'the worst point'} [{unit_text(q.unit, 'tex')}]"
    oat = oat_effects(grid_results, quantity, point)
    assert oat.plot().get_ylabel() == label and quantity not in label


def test_target_is_the_max_over_speed_and_points(grid_results):
    ds = grid_results
    worst = target(ds, "wz_rc")
    np.testing.assert_array_equal(worst, ds["value"].sel(quantity="wz_rc").max(("speed", "point")).values)
    with pytest.raises(ValueError, match="point"):
        target(ds, "wz_rq", "B1")
    with pytest.raises(ValueError, match="quantity"):
        target(ds, "wz_xx")


def test_oat_from_engine_matches_an_oat_design(tmp_path):
    bounds = {"secondary_vertical_damping": {"bounds": [20e3, 50e3]}, "bending_frequency": {"bounds": [7.0, 10.0]}}
    sampled = parse_study({"study": {"speeds": [80, 200], "points": ["M"]}, "parameters": bounds,
                           "design": {"method": "lhs", "samples": 4, "seed": 0}})
    computed = oat_from_engine(sampled, "wz_rq", levels=4)
    levels = {n: computed.lines[n][0].tolist() for n in bounds}
    oat = parse_study({"study": {"speeds": [80, 200], "points": ["M"]}, "parameters": levels,
                       "design": {"method": "oat"}})
    run_study(oat, tmp_path, workers=1)
    stored = oat_effects(open_results(tmp_path), "wz_rq")
    for n in bounds:
        x, y = stored.lines[n]
        keep = np.isin(x, computed.lines[n][0])   # the base row may sit inside the line
        np.testing.assert_allclose(y[keep], computed.lines[n][1], rtol=1e-12)
    assert computed.source == "engine" and stored.source == "oat"


def test_sobol_from_a_saltelli_study_and_the_ranking_table(tmp_path):
    s = parse_study({"study": {"speeds": [80, 200], "points": ["M"], "outputs": ["wz_rq"]},
                     "parameters": {"secondary_vertical_damping": {"bounds": [15e3, 60e3]},
                                    "bending_frequency": {"bounds": [7.0, 11.0]}},
                     "design": {"method": "saltelli", "samples": 16, "seed": 4}})
    run_study(s, tmp_path, workers=1)
    ds = open_results(tmp_path)
    res = sobol_from_results(ds, "wz_rq", n_resamples=20)
    assert res.n_base == 16 and res.first_order.shape == (2,)
    table = ranking(oat_from_engine(s, "wz_rq", levels=3), res)
    assert {"effect", "S1", "ST"} <= set(table.columns) and table["rank"].tolist() == [1, 2]
    with pytest.raises(ValueError, match="saltelli"):
        sobol_from_results(ds.assign_attrs(design="lhs"))
