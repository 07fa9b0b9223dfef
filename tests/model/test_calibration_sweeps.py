"""rockfall.calibration without QGIS: a sweep over any numeric parameter of
simulaterockfall (not only the coverage table's) recovers a value planted in synthetic field
data, and cross-validation scores every fold on runs its calibration has not seen."""
import numpy as np
import pytest

from rockgis.rockfall import CoverageTable, Params, Releases, simulate
from rockgis.rockfall import calibration as cal
from rockgis.rockfall.params import MODEL_KEYS
from rockgis_dev.kernel_cases import bumpy_slope

TABLE = CoverageTable([1], ["meadow"], [0.3], [0.8], [0.35])


@pytest.fixture(scope="module")
def site():
    terr = bumpy_slope()
    rng = np.random.default_rng(5)
    n = 60
    x = rng.uniform(60.0, 100.0, n)
    y = terr.y_max - rng.uniform(6.0, 10.0, n)
    rel = Releases(x, y, 2.0, rng.uniform(0.005, 0.05, n), source_id=np.arange(n))
    return terr, rel


def field_inventory(terr, rel, params, table, seed=99):
    """The stops of a run with planted values, as a field inventory (another seed than the
    calibration's: the field is not the model's own draw)."""
    s = simulate(terr, rel, params, table=table, seed=seed).stops
    ok = s["status"] == 0
    return cal.Inventory(s["x"][ok], s["y"][ok], s["volume_m3"][ok])


def best_value(result):
    return result.best_row[result.axes[0].column]


def size_effect_sweep(site, planted, sweep):
    """The calibration of SIZE_EFFECT over ``sweep`` against field stops made with the
    ``planted`` value."""
    terr, rel = site
    inventory = field_inventory(terr, rel, Params(fragmentation=False, size_effect=planted),
                                TABLE)
    return cal.calibrate(terr, rel, inventory, sweep, params=Params(fragmentation=False),
                         table=TABLE, repetitions=5, seed=1, aliases=MODEL_KEYS)


def test_a_sweep_over_a_parameter_key_recovers_the_planted_value(site):
    result = size_effect_sweep(site, 0.4, "SIZE_EFFECT:0:0.8:0.2")
    assert result.axes[0].target == ("params", "size_effect")
    assert best_value(result) == pytest.approx(0.4)
    assert result.best_params.size_effect == pytest.approx(0.4)
    # the planted set wins clearly, not by a hair
    scores = sorted(r["score"] for r in result.rows)
    assert scores[1] > 2.0 * scores[0]


def test_a_sweep_over_a_roughness_column_recovers_the_planted_height(site):
    terr, rel = site
    planted = CoverageTable([1], ["meadow"], [0.3], [0.8], [0.35], rg70=[0.02])
    inventory = field_inventory(terr, rel, Params(fragmentation=False), planted)
    result = cal.calibrate(terr, rel, inventory, "rg70[1]=0,0.01,0.02,0.03,0.04",
                           params=Params(fragmentation=False), table=TABLE, repetitions=5,
                           seed=1)
    assert result.axes[0].column == "rg70_1"
    assert best_value(result) == pytest.approx(0.02)
    assert result.best_table.rg70[0] == pytest.approx(0.02)


def test_every_numeric_key_of_simulaterockfall_is_sweepable():
    for key, name in MODEL_KEYS.items():
        if name in cal.NOT_SWEEPABLE:
            continue
        axes = cal.parse_sweep("{}=1".format(key), aliases=MODEL_KEYS)
        assert axes[0].target == ("params", name)
    for column in ("rn", "rt", "friction", "rg70", "rg20", "rg10"):
        assert cal.parse_sweep("{}[3]:0:0.2:0.1".format(column))[0].target == (
            "table", column, 3)
    with pytest.raises(ValueError, match="sweepable are .*rg70\\[class\\].*FRICTION_VARIATION"):
        cal.parse_sweep("ROUGHNESS:0:1:0.5", aliases=MODEL_KEYS)


def test_the_spread_weighs_as_much_as_the_centre_of_gravity():
    w = cal.DEFAULT_WEIGHTS
    assert w["inside_50"] + w["inside_80"] + w["inside_95"] == pytest.approx(w["cog_distance_m"])


def test_cross_validation_scores_each_fold_on_runs_it_was_not_calibrated_on(site):
    terr, rel = site
    planted = Params(fragmentation=False, size_effect=0.4)
    field = simulate(terr, rel, planted, table=TABLE, seed=99).stops
    ok = field["status"] == 0
    inventory = cal.Inventory(field["x"][ok], field["y"][ok], field["volume_m3"][ok])
    # three folds of twenty release points each; a field stop is in its block's fold
    source_folds = {int(s): float(s % 3) for s in rel.source_id}
    stop_folds = np.array([source_folds[int(s)] for s in field["source_id"][ok]])
    calls = []
    folds = cal.cross_validate(terr, rel, inventory, "SIZE_EFFECT:0:0.8:0.2", source_folds,
                               stop_folds, progress=lambda f: calls.append(f) and False,
                               params=Params(fragmentation=False), table=TABLE,
                               repetitions=3, seed=1, aliases=MODEL_KEYS)
    assert [f.fold for f in folds] == [0.0, 1.0, 2.0]
    assert calls[-1] == pytest.approx(1.0)
    for f in folds:
        assert f.train_sources == 40 and f.test_sources == 20
        assert f.train_stops + f.test_stops == len(inventory)
        assert f.test_stops == int(np.sum(stop_folds == f.fold))
        # the held-out fold's own stops, not the training ones: a held-out score of its own
        assert f.test.score != f.train.best_row["score"]
        assert f.train.best_params.size_effect == pytest.approx(0.4)
    summary = cal.fold_summary(folds)
    train, test = summary["score"]
    assert np.isfinite(train) and np.isfinite(test)
    assert set(summary) >= {"score", "cog_distance_m", "inside_95"}


def test_cross_validation_refuses_folds_without_runs_or_stops(site):
    terr, rel = site
    inventory = cal.Inventory([50.0, 60.0], [100.0, 110.0])
    folds = {int(s): 1.0 for s in rel.source_id}
    with pytest.raises(ValueError, match="at least two folds"):
        cal.cross_validate(terr, rel, inventory, "SIZE_EFFECT=0", folds, [1.0, 1.0],
                           aliases=MODEL_KEYS)
    with pytest.raises(ValueError, match="fold 2 has field stops but no release points"):
        cal.cross_validate(terr, rel, inventory, "SIZE_EFFECT=0", folds, [1.0, 2.0],
                           aliases=MODEL_KEYS)
    with pytest.raises(ValueError, match="one fold label per field stop"):
        cal.cross_validate(terr, rel, inventory, "SIZE_EFFECT=0", folds, [1.0],
                           aliases=MODEL_KEYS)


def test_the_calibrated_tschamut_set_is_a_simulaterockfall_parameter_file(repo_root):
    import json
    from rockgis.rockfall.params import BY_KEY
    folder = repo_root / "resources" / "example" / "tschamut"
    values = json.loads((folder / "calibrated.json").read_text(encoding="utf-8"))
    table = CoverageTable.from_csv(folder / values.pop("COVERAGE_TABLE"))
    assert set(values) <= set(BY_KEY)
    for key, value in values.items():
        BY_KEY[key].check(value)
    assert list(table.codes) == [values["DEFAULT_CLASS"]]


def test_the_runout_error_per_run_pairs_each_field_stop_with_its_release_point():
    rel = Releases([0.0, 100.0], [0.0, 0.0], 1.0, 1.0, source_id=[7, 8])
    # field: block 7 ran 10 m east, block 8 ran 20 m east
    inventory = cal.Inventory([10.0, 120.0], [0.0, 0.0], source_id=[7, 8])

    def stops(runouts7, runouts8):
        r = np.array(runouts7 + runouts8, dtype=float)
        sid = np.array([7] * len(runouts7) + [8] * len(runouts8))
        x = np.where(sid == 7, 0.0, 100.0) + r
        return {"x": x, "y": np.zeros(r.size), "volume_m3": np.ones(r.size),
                "status": np.zeros(r.size, dtype=np.int64), "source_id": sid, "runout_m": r}
    # run-by-run medians 12 m (20 % off) and 20 m (exact): median of the errors 0.1
    s = [stops([11.0, 12.0, 13.0], [19.0, 20.0, 21.0])]
    assert cal.runout_error(s, inventory, rel) == pytest.approx(0.1)
    scores = cal.score_stops(s, inventory, (50.0, 0.0), 1.0, releases=rel)
    assert scores.raw["runout_error"] == pytest.approx(0.1)
    assert scores.normalised["runout_error"] == pytest.approx(0.1)
    # a release point whose blocks never stopped counts as the worst error
    none8 = [stops([10.0], [])]
    assert cal.runout_error(none8, inventory, rel) == pytest.approx(0.5)
    # without the inventory's release points the criterion is left out
    plain = cal.Inventory([10.0, 120.0], [0.0, 0.0])
    assert np.isnan(cal.score_stops(s, plain, (50.0, 0.0), 1.0, releases=rel)
                    .raw["runout_error"])
    with pytest.raises(ValueError, match="whole numbers"):
        cal.Inventory([1.0], [2.0], source_id=[1.5])


def _result_at(sweep, best, params=None, table=TABLE):
    """A CalibrationResult whose best set has the values `best` (axis column -> value): what
    sweep_edges reads, without running the sets."""
    axes = cal.parse_sweep(sweep, aliases=MODEL_KEYS)
    params = Params() if params is None else params
    values = [best[a.column] for a in axes]
    best_params, best_table = cal.apply_set(axes, values, params, table)
    row = {"set": 1, "score": 0.1}
    row.update(best)
    return cal.CalibrationResult(axes, [row], 0, best_params, best_table, [], None,
                                 ["set"] + list(best) + ["score"])


def test_a_best_value_at_the_edge_of_its_sweep_is_reported_with_the_next_value_out():
    res = _result_at("rt[1]=0.85,0.9,0.95; friction[1]:0.2:0.4:0.1; SIZE_EFFECT=0.3",
                     {"rt_1": 0.95, "friction_1": 0.2, "SIZE_EFFECT": 0.3})
    edges = cal.sweep_edges(res)
    assert [(e.axis.column, e.value, e.side) for e in edges] == [
        ("rt_1", 0.95, "largest"), ("friction_1", 0.2, "smallest")]
    assert edges[0].beyond == pytest.approx(1.0) and edges[1].beyond == pytest.approx(0.1)
    assert "rt[1] = 0.95 is the largest value of its sweep" in edges[0].message()
    assert "widen the sweep past 0.95" in edges[0].message()
    # inside its sweep, or a sweep of one value: nothing to report
    assert cal.sweep_edges(_result_at("rt[1]=0.85,0.9,0.95", {"rt_1": 0.9})) == []


def test_an_edge_that_is_the_parameters_own_bound_is_not_reported():
    # rt cannot exceed 1, rg70 and FRICTION_VARIATION cannot go below 0: the model's own
    # validation (apply_set) says where a sweep cannot go further
    res = _result_at("rt[1]=0.9,1.0; rg70[1]=0,0.01; FRICTION_VARIATION=0,0.3",
                     {"rt_1": 1.0, "rg70_1": 0.0, "FRICTION_VARIATION": 0.0},
                     table=CoverageTable([1], ["meadow"], [0.3], [0.8], [0.35], rg70=[0.0]))
    assert cal.sweep_edges(res) == []
    # the other end of the same sweeps can go further
    res = _result_at("rt[1]=0.9,1.0; rg70[1]=0,0.01; FRICTION_VARIATION=0,0.3",
                     {"rt_1": 0.9, "rg70_1": 0.01, "FRICTION_VARIATION": 0.3},
                     table=CoverageTable([1], ["meadow"], [0.3], [0.8], [0.35], rg70=[0.0]))
    assert [(e.axis.column, e.side, round(e.beyond, 9)) for e in cal.sweep_edges(res)] == [
        ("rt_1", "smallest", 0.8), ("rg70_1", "largest", 0.02),
        ("FRICTION_VARIATION", "largest", 0.6)]


def test_a_planted_value_beyond_the_sweep_puts_the_best_set_on_its_edge(site):
    result = size_effect_sweep(site, 0.6, "SIZE_EFFECT:0:0.4:0.2")
    assert best_value(result) == pytest.approx(0.4)
    (edge,) = cal.sweep_edges(result)
    assert edge.side == "largest" and edge.beyond == pytest.approx(0.6)
    # widened past it, the planted value wins and nothing is at an edge
    wider = size_effect_sweep(site, 0.6, "SIZE_EFFECT:0.2:0.8:0.2")
    assert best_value(wider) == pytest.approx(0.6)
    assert cal.sweep_edges(wider) == []
