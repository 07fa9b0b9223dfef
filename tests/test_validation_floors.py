"""What the field stops alone allow (run_validation.data_floors), against closed forms."""
import importlib.util
import math
import pathlib

import numpy as np
import pytest
from scipy.stats import binom

SCRIPT = (pathlib.Path(__file__).resolve().parents[1] / "resources" / "example" / "tschamut"
          / "run_validation.py")


@pytest.fixture(scope="module")
def rv():
    spec = importlib.util.spec_from_file_location("run_validation_under_test", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _obs(x, y, runout, fold, volume=None):
    n = len(x)
    return {"x": np.asarray(x, float), "y": np.asarray(y, float),
            "observed_runout_m": np.asarray(runout, float), "fold": np.asarray(fold, float),
            "volume": np.ones(n) if volume is None else np.asarray(volume, float)}


def test_runout_error_of_the_fields_own_prediction(rv):
    # two folds; each run is predicted by the median runout of the other fold
    obs = _obs([0, 1, 2, 3], [0, 0, 0, 0], [100, 100, 50, 200], [1, 1, 2, 2])
    f = rv.data_floors(obs, draws=1000)
    # fold 1 predicted by median(50, 200) = 125: errors 0.25, 0.25; fold 2 by 100: 1.0, 0.5
    assert f["runout_error"] == pytest.approx(np.median([0.25, 0.25, 1.0, 0.5]))
    same = rv.data_floors(_obs([0, 1, 2, 3], [0, 0, 0, 0], [80] * 4, [1, 1, 2, 2]),
                          draws=1000)
    assert same["runout_error"] == 0.0


def test_cog_distance_between_a_fold_and_the_others(rv):
    # fold 1 centred at (0, 0), fold 2 at (3, 4), volume-weighted
    obs = _obs([-1, 1, 2, 4, 3], [0, 0, 4, 4, 4], [50] * 5, [1, 1, 2, 2, 2],
               volume=[1, 1, 1, 1, 2])
    f = rv.data_floors(obs, draws=1000)
    cx2 = (2 + 4 + 2 * 3) / 4.0
    assert f["cog_median"] == pytest.approx(math.hypot(cx2, 4.0))
    assert f["cog_max"] == pytest.approx(math.hypot(cx2, 4.0))


def test_perfect_model_cog_scatter_and_polygon_chances(rv):
    # isotropic stops (sd s per axis), k a fold: the c.o.g.'s distance is Rayleigh with
    # scale s / sqrt(k), median scale * sqrt(2 ln 2)
    rng = np.random.default_rng(5)
    n, k = 3000, 3
    x = rng.normal(0.0, 10.0, n)
    y = rng.normal(0.0, 10.0, n)
    fold = np.repeat(np.arange(n // k), k)
    f = rv.data_floors(_obs(x, y, np.full(n, 90.0), fold), draws=100000, seed=2)
    sd = math.sqrt(0.5 * (np.var(x, ddof=1) + np.var(y, ddof=1)))
    scale = sd / math.sqrt(k)
    assert f["per_fold"] == k
    assert f["perfect_cog_median"] == pytest.approx(scale * math.sqrt(2 * math.log(2)),
                                                    rel=0.03)
    within = 1.0 - math.exp(-rv.TARGETS["cog_m"] ** 2 / (2 * scale ** 2))
    assert f["perfect_cog_within"] == pytest.approx(within, abs=0.01)
    for p in (80, 95):
        need = math.ceil(rv.TARGETS["inside_{}".format(p)] * n)
        assert f["inside_chance"][p] == pytest.approx(binom.sf(need - 1, n, p / 100.0))


def _held(flags, errors):
    """Folds as held_figures and bootstrap_held read them: inside flags per polygon and
    per_run rows (source, observed, simulated median, below, width) with the given errors."""
    out = []
    for f, e in zip(flags, errors):
        out.append({"inside": {p: np.asarray(f, bool) for p in (50, 80, 95)},
                    "per_run": [(k, 100.0, 100.0 * (1.0 + x), 0.5, 1.0)
                                for k, x in enumerate(e)],
                    "shares": {p: float(np.mean(f)) for p in (50, 80, 95)},
                    "n_obs": len(f), "cog_distance_m": 1.0})
    return out


def test_bootstrap_of_the_held_out_figures(rv):
    # all inside, one error: no spread at all
    b = rv.bootstrap_held(_held([[1, 1, 1], [1, 1, 1]], [[0.1] * 3, [0.1] * 3]), draws=500)
    assert b["inside_95"] == (1.0, 1.0)
    assert b["runout_error"] == pytest.approx((0.1, 0.1))
    # half the stops inside: the share of n resampled stops is binomial(n, 1/2) / n
    n = 40
    flags = [[1, 0] * (n // 4), [0, 1] * (n // 4)]
    errors = [list(np.linspace(0.0, 0.3, n // 2)), list(np.linspace(0.3, 0.6, n // 2))]
    b = rv.bootstrap_held(_held(flags, errors), draws=20000, seed=3, level=0.90)
    assert b["n"] == n
    lo, hi = b["inside_80"]
    assert lo == pytest.approx(binom.ppf(0.05, n, 0.5) / n, abs=1.01 / n)
    assert hi == pytest.approx(binom.ppf(0.95, n, 0.5) / n, abs=1.01 / n)
    # the interval of the median error holds the pooled median, and is narrower than the range
    lo, hi = b["runout_error"]
    pooled = float(np.median(np.concatenate(errors)))
    assert 0.0 < lo < pooled < hi < 0.6
    assert rv.held_figures(_held(flags, errors))["runout_error"] == pytest.approx(pooled)


def test_the_sweep_edge_warnings_of_the_calibration_reach_the_report(rv):
    doc = {"log": {"info": [
        "Best rt[1] = 0.95",
        "Best set at the edge of the sweep: rt[1] = 0.95 is the largest value of its sweep "
        "and 1 would be accepted: the score may improve beyond it; widen the sweep past 0.95.",
        "  fold 2: best set at the edge of the sweep: rg20[1] = 0.05 is the largest value of "
        "its sweep and 0.08 would be accepted: the score may improve beyond it; widen the "
        "sweep past 0.05."]}}
    doc["log"]["info"].append(doc["log"]["info"][2].replace("fold 2", "fold 3"))
    lines = rv.edge_lines(doc)
    assert len(lines) == 3 and lines[1].startswith("fold 2: ")
    text = rv.edges_markdown(lines)
    assert "\n| rt[1] | 0.95 | largest | 1 | all runs |\n" in text
    assert text.endswith("\n| rg20[1] | 0.05 | largest | 0.08 | fold 2, fold 3 |")
    assert "No best set" in rv.edges_markdown(rv.edge_lines({"log": {"info": ["Best x"]}}))
    with pytest.raises(ValueError, match="unexpected rockgis:calibrate warning"):
        rv.edges_markdown(["fold 1: best set at the edge of the sweep: something else"])
