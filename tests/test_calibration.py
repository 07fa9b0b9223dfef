"""Calibration (rockfall.calibration and rockgis:calibrate): recovery, determinism, inputs."""

import csv
import json

import numpy as np
import pytest
from osgeo import gdal, ogr, osr

from rockgis.rockfall import CoverageTable, Params, Releases, Terrain, simulate
from rockgis.rockfall import calibration as cal
from rockgis.rockfall.streams import derive_seed

CELL = 2.0
ROWS, COLS = 200, 40
EPSG = 25831
X0, Y0 = 300000.0, 4600000.0

#: rn and rt that make the synthetic "field" stops; the sweep must find them.
TRUE_RN, TRUE_RT = 0.3, 0.6
SWEEP = "rn[1]:0.1:0.5:0.1; rt[1]:0.4:0.8:0.1"
STEP = 0.1


def dem():
    """A slope falling to the south, steep at the top and flattening (exponential profile),
    with a low sine relief across it."""
    s = (np.arange(ROWS) + 0.5)[:, None] * CELL
    x = (np.arange(COLS) + 0.5)[None, :] * CELL
    return 160.0 - 100.0 * (1.0 - np.exp(-s / 40.0)) - 0.05 * s + 0.3 * np.sin(x / 5.0)


def terrain():
    return Terrain(dem(), X0, Y0, CELL, CELL)


def releases(n=40):
    return Releases(np.linspace(X0 + 30.0, X0 + 50.0, n), np.full(n, Y0 - 5.0), 5.0, 1.0)


def params():
    # Pure bouncing (the paper's model): rn and rt alone decide where blocks stop.
    return Params(fragmentation=False, rolling=False)


def table(rn=TRUE_RN, rt=TRUE_RT):
    return CoverageTable([1], ["ground"], [rn], [rt], [0.5])


def field_inventory():
    """The "field": one run with the true rn, rt and a seed the calibration does not use."""
    stops = simulate(terrain(), releases(), params(), table=table(), seed=987654).stops
    keep = stops["status"] == 0
    return cal.Inventory(stops["x"][keep], stops["y"][keep])


def _table(result):
    """The table as text (NaN criteria compare equal there, unlike in dicts)."""
    return json.dumps(result.rows, sort_keys=True)


def test_sweep_recovers_the_parameters_of_the_field_stops():
    result = cal.calibrate(terrain(), releases(), field_inventory(), SWEEP, params=params(),
                           table=table(0.5, 0.5), repetitions=3, seed=1)
    assert len(result.rows) == 25
    best = result.best_row
    assert abs(best["rn_1"] - TRUE_RN) <= STEP + 1e-9
    assert abs(best["rt_1"] - TRUE_RT) <= STEP + 1e-9
    # the best set is the one with the lowest score, and the far corners score worse
    scores = [r["score"] for r in result.rows]
    assert best["score"] == min(scores)
    corner = next(r for r in result.rows if r["rn_1"] == 0.1 and r["rt_1"] == 0.4)
    assert corner["score"] > best["score"]
    assert result.best_table.rn[0] == best["rn_1"]


def test_same_seed_same_table_and_another_seed_another():
    inv = field_inventory()
    sweep = "rn[1]:0.2:0.4:0.1; rt[1]=0.6"
    a = cal.calibrate(terrain(), releases(20), inv, sweep, params=params(), table=table(),
                      repetitions=2, seed=5)
    b = cal.calibrate(terrain(), releases(20), inv, sweep, params=params(), table=table(),
                      repetitions=2, seed=5)
    c = cal.calibrate(terrain(), releases(20), inv, sweep, params=params(), table=table(),
                      repetitions=2, seed=6)
    assert _table(a) == _table(b)
    assert _table(a) != _table(c)


def test_runner_hook_gives_the_serial_table():
    inv = field_inventory()
    calls = []

    def runner(evaluate, items):
        calls.append(len(items))
        return [evaluate(item) for item in reversed(items)]      # any order of evaluation

    kwargs = dict(params=params(), table=table(), repetitions=1, seed=3)
    serial = cal.calibrate(terrain(), releases(10), inv, "rn[1]:0.2:0.4:0.1", **kwargs)
    hooked = cal.calibrate(terrain(), releases(10), inv, "rn[1]:0.2:0.4:0.1", runner=runner,
                           **kwargs)
    assert calls == [3]
    assert _table(hooked) == _table(serial)


def test_progress_per_set_and_cancel_between_sets():
    from rockgis.rockfall import Cancelled

    seen = []

    def progress(fraction):
        seen.append(fraction)
        return len(seen) == 2          # cancel after the second set

    with pytest.raises(Cancelled):
        cal.calibrate(terrain(), releases(5), field_inventory(), "rn[1]:0.1:0.5:0.1",
                      params=params(), table=table(), progress=progress)
    assert seen == [0.2, 0.4]


def test_a_set_rerun_with_its_seeds_gives_the_scored_stops():
    """The sets use derive_seed(seed, r), the seeds of rockgis:simulaterockfall's runs."""
    inv = field_inventory()
    res = cal.calibrate(terrain(), releases(10), inv, "rt[1]=0.6", params=params(),
                        table=table(), repetitions=2, seed=11)
    for r, stops in enumerate(res.best_stops):
        again = simulate(terrain(), releases(10), params(), table=table(),
                         seed=derive_seed(11, r)).stops
        np.testing.assert_array_equal(again["x"], stops["x"])


def test_parse_sweep():
    axes = cal.parse_sweep("rn[1]:0.2:0.6:0.1; RT[2]=0.5,0.7; CONE_ANGLE:10:40:10",
                           aliases={"CONE_ANGLE": "cone_angle_deg"})
    assert [a.column for a in axes] == ["rn_1", "rt_2", "CONE_ANGLE"]
    assert axes[0].values == (0.2, 0.3, 0.4, 0.5, 0.6)
    assert axes[1].values == (0.5, 0.7)
    assert axes[2].target == ("params", "cone_angle_deg")
    assert len(cal.parameter_grid(axes)) == 5 * 2 * 4
    assert cal.parse_sweep("power_law_b:0.5:1.5:0.25")[0].values == (0.5, 0.75, 1.0, 1.25, 1.5)
    for text, match in (("", "no parameter"), ("rn[1]:0.2:0.6", "name:start:stop:step"),
                        ("rn[1]:0.6:0.2:0.1", "below start"), ("rn[1]:0.2:0.6:0", "step"),
                        ("colour:1:2:1", "unknown parameter 'colour'"),
                        ("rolling:0:1:1", "unknown"),
                        ("rn[1]:0.1:0.2:0.1; rn[1]=0.3", "same parameter"),
                        ("rn[1]=a", "numbers")):
        with pytest.raises(ValueError, match=match):
            cal.parse_sweep(text)


def test_sets_are_checked_before_any_run():
    axes = cal.parse_sweep("rn[1]:0.8:1.2:0.2")
    with pytest.raises(ValueError, match=r"rn\[1\]=1.2.*outside \[0, 1\]"):
        cal.calibrate(terrain(), releases(5), field_inventory(), axes, params=params(),
                      table=table())
    with pytest.raises(ValueError, match="class 7 is not in the coverage table"):
        cal.calibrate(terrain(), releases(5), field_inventory(), "rn[7]=0.3", params=params(),
                      table=table())


def test_criteria_on_known_points():
    inv = cal.Inventory([0.0, 10.0], [0.0, 0.0], volume=[1.0, 3.0])
    # the simulation = the field, twice (two runs): every criterion at its best
    stops = {"x": np.array([0.0, 10.0]), "y": np.zeros(2), "volume_m3": np.array([1.0, 3.0]),
             "status": np.zeros(2, dtype=np.int64)}
    s = cal.score_stops([stops, stops], inv, (0.0, 20.0), cell=1.0)
    assert s.raw["cog_distance_m"] == pytest.approx(0.0)
    assert s.raw["runout_ks"] == pytest.approx(0.0)
    assert s.raw["count_diff"] == pytest.approx(0.0)
    assert s.raw["volume_diff"] == pytest.approx(0.0)
    assert s.raw["rbsd_ks"] == pytest.approx(0.0)
    assert s.raw["inside_95"] == 1.0
    # shifted 3 m east and the large block left the DEM: the c.o.g. is the small block at
    # x = 3, the field c.o.g. at x = 7.5 (volume-weighted); count and volume lower
    moved = dict(stops, x=stops["x"] + 3.0, status=np.array([0, 1]))
    s2 = cal.score_stops([moved], inv, (0.0, 20.0), cell=1.0)
    assert s2.raw["cog_distance_m"] == pytest.approx(4.5)
    assert s2.raw["count_diff"] == pytest.approx(-0.5)
    assert s2.raw["volume_diff"] == pytest.approx(-0.75)
    assert s2.score > s.score
    assert cal.ks_statistic([1, 2, 3], [4, 5, 6]) == 1.0
    # no volumes: volume criteria left out of the score
    s3 = cal.score_stops([stops], cal.Inventory([0.0, 10.0], [0.0, 0.0]), (0.0, 20.0), 1.0)
    assert np.isnan(s3.raw["volume_diff"]) and np.isnan(s3.raw["rbsd_ks"])
    assert not np.isnan(s3.score)


# --- rockgis:calibrate through qgis_process ---------------------------------------------------

def _srs():
    ref = osr.SpatialReference()
    ref.ImportFromEPSG(EPSG)
    ref.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    return ref


def _write_points(path, xs, ys, fields=None):
    fields = fields or {}
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(str(path))
    layer = ds.CreateLayer("points", _srs(), ogr.wkbPoint)
    for name in fields:
        layer.CreateField(ogr.FieldDefn(name, ogr.OFTReal))
    for k, (x, y) in enumerate(zip(xs, ys)):
        feature = ogr.Feature(layer.GetLayerDefn())
        for name, values in fields.items():
            feature.SetField(name, float(values[k]))
        point = ogr.Geometry(ogr.wkbPoint)
        point.AddPoint_2D(float(x), float(y))
        feature.SetGeometry(point)
        layer.CreateFeature(feature)
    ds = None


@pytest.fixture
def tiny_case(tmp_path):
    path = tmp_path / "dem.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(path), COLS, ROWS, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((X0, CELL, 0.0, Y0, 0.0, -CELL))
    ds.SetProjection(_srs().ExportToWkt())
    ds.GetRasterBand(1).WriteArray(dem())
    ds = None
    rel = releases(8)
    _write_points(tmp_path / "sources.gpkg", rel.x[::2], rel.y[::2],
                  {"height": np.full(4, 5.0), "volume": np.full(4, 1.0),
                   "n_blocks": np.full(4, 2)})
    inv = field_inventory()
    _write_points(tmp_path / "inventory.gpkg", inv.x, inv.y,
                  {"vol": np.full(len(inv), 1.0)})
    with open(tmp_path / "table.csv", "w", encoding="utf-8") as handle:
        handle.write("class,name,rn,rt,friction\n1,ground,0.5,0.5,0.5\n")
    return tmp_path


def test_calibrate_through_qgis_process(qgis_process, tiny_case):
    out = tiny_case
    doc = qgis_process.run(
        "calibrate", DEM=str(out / "dem.tif"), SOURCES=str(out / "sources.gpkg"),
        COVERAGE_TABLE=str(out / "table.csv"), DEFAULT_CLASS=1, ROLLING=False,
        FRAGMENTATION=False, INVENTORY=str(out / "inventory.gpkg"),
        INVENTORY_VOLUME_FIELD="vol", SWEEP="rn[1]:0.2:0.4:0.1; rt[1]=0.5,0.6",
        REPETITIONS=2, SEED=4, TABLE=str(out / "table.csv.gpkg"),
        BEST_PARAMETERS=str(out / "best.json"), REPORT=str(out / "report.html"))
    res = doc["results"]
    ds = ogr.Open(res["TABLE"].split("|")[0])
    layer = ds.GetLayer(0)
    rows = [f.items() for f in layer]
    ds = None
    assert len(rows) == 6
    assert {r["rn_1"] for r in rows} == {0.2, 0.3, 0.4}
    best = min(rows, key=lambda r: (r["score"], r["set"]))
    assert best["rank"] == 1 and res["BEST_SET"] == best["set"]
    assert res["BEST_SCORE"] == pytest.approx(best["score"])
    summary = json.loads(res["BEST"])
    assert summary["coverage_table"][0]["rn"] == pytest.approx(best["rn_1"])
    saved = json.loads((out / "best.json").read_text())
    assert saved["SEED"] == 4 and saved["REPETITIONS"] == 2 and saved["DEFAULT_CLASS"] == 1
    assert saved["ROLLING"] is False and saved["COVERAGE_TABLE"] == "best_coverage.csv"
    with open(out / "best_coverage.csv", encoding="utf-8") as handle:
        table_rows = list(csv.DictReader(handle))
    assert float(table_rows[0]["rn"]) == pytest.approx(best["rn_1"])
    assert float(table_rows[0]["rt"]) == pytest.approx(best["rt_1"])
    html = (out / "report.html").read_text()
    assert "Best set: {} of 6".format(best["set"]) in html
    assert (out / "report_files" / "figure_03.png").exists()
    # a best value on the edge of its sweep is a warning, in the log and in the report: rt
    # has two values (always an edge), rn three (an edge unless the best is 0.3)
    log = json.dumps(doc["log"])
    edges = ["rt[1] = {:g} is the {} value of its sweep".format(
        best["rt_1"], "largest" if best["rt_1"] == 0.6 else "smallest")]
    if best["rn_1"] != 0.3:
        edges.append("rn[1] = {:g} is the {} value of its sweep".format(
            best["rn_1"], "largest" if best["rn_1"] == 0.4 else "smallest"))
    for text in edges:
        assert text in log
    assert log.count("is the largest value") + log.count("is the smallest value") == len(edges)
    assert "Best sets at the edge of the sweep" in html
    assert html.count("<td>all runs</td>") == len(edges)


def test_calibrate_refuses_a_bad_sweep_before_running(qgis_process, tiny_case):
    out = tiny_case
    raw = qgis_process.run_raw(
        "calibrate", DEM=str(out / "dem.tif"), SOURCES=str(out / "sources.gpkg"),
        INVENTORY=str(out / "inventory.gpkg"), SWEEP="rn[9]:0.2:0.4:0.1",
        TABLE=str(out / "t.gpkg"), REPORT=str(out / "r.html"))
    assert raw.returncode != 0
    assert "class 9 is not in the coverage table" in raw.stderr + raw.stdout
    assert not (out / "r.html").exists()


def _fold_case(out, inventory_fold=True):
    """The tiny case with a fold field: release points 1, 2, 1, 2; field stops alternating."""
    rel = releases(8)
    _write_points(out / "sources_f.gpkg", rel.x[::2], rel.y[::2],
                  {"height": np.full(4, 5.0), "volume": np.full(4, 1.0),
                   "n_blocks": np.full(4, 2), "run_fold": [1, 2, 1, 2]})
    inv = field_inventory()
    # the release point (its fid, 1-4) a field stop is said to come from
    fields = {"vol": np.full(len(inv), 1.0), "src": 1 + np.arange(len(inv)) % 4}
    if inventory_fold:
        fields["run_fold"] = 1 + np.arange(len(inv)) % 2
    _write_points(out / "inventory_f.gpkg", inv.x, inv.y, fields)
    return len(inv)


def test_calibrate_cross_validates_on_folds_and_sweeps_any_parameter(qgis_process, tiny_case):
    out = tiny_case
    n_stops = _fold_case(out)
    doc = qgis_process.run(
        "calibrate", DEM=str(out / "dem.tif"), SOURCES=str(out / "sources_f.gpkg"),
        COVERAGE_TABLE=str(out / "table.csv"), DEFAULT_CLASS=1, ROLLING=True,
        FRAGMENTATION=False, INVENTORY=str(out / "inventory_f.gpkg"),
        INVENTORY_VOLUME_FIELD="vol", INVENTORY_SOURCE_FIELD="src",
        SWEEP="rg70[1]=0,0.2; FRICTION_VARIATION=0,0.3; rt[1]=0.5,0.6",
        REPETITIONS=2, SEED=4, FOLD_FIELD="run_fold", TABLE=str(out / "cv_table.gpkg"),
        FOLDS=str(out / "folds.gpkg"), BEST_PARAMETERS=str(out / "cv.json"),
        REPORT=str(out / "cv.html"))
    res = doc["results"]
    ds = ogr.Open(res["FOLDS"].split("|")[0])
    folds = [f.items() for f in ds.GetLayer(0)]
    ds = None
    assert [f["fold"] for f in folds] == [1.0, 2.0]
    for f in folds:
        assert f["train_sources"] == 2 and f["test_sources"] == 2
        assert f["train_stops"] + f["test_stops"] == n_stops
        assert f["rg70_1"] in (0.0, 0.2) and f["FRICTION_VARIATION"] in (0.0, 0.3)
        for name in ("score", "cog_distance_m", "inside_50", "inside_80", "inside_95",
                     "runout_error"):
            assert f["train_" + name] is not None and f["test_" + name] is not None
    # each fold's best set at the edge of its sweep, where the parameter can go further: rt
    # always (two values), rg70 and FRICTION_VARIATION unless 0 (their own bounds)
    everything = json.dumps(doc["log"])
    for f in folds:
        head = "fold {:g}: best set at the edge of the sweep: ".format(f["fold"])
        assert head + "rt[1] = {:g} is the {} value".format(
            f["rt_1"], "largest" if f["rt_1"] == 0.6 else "smallest") in everything
        for column, name in (("rg70_1", "rg70[1]"), ("FRICTION_VARIATION",
                                                     "FRICTION_VARIATION")):
            text = head + "{} = {:g} is the largest".format(name, f[column])
            assert (text in everything) == (f[column] > 0)
    log = "\n".join(doc["log"]["info"])
    assert "Cross-validation (training folds | fold left out):" in log
    assert "median over folds: score" in log
    html = (out / "cv.html").read_text()
    assert "Cross-validation" in html and "test_inside_95" in html
    # the whole-run sweep and its parameter file as without folds, roughness column kept
    saved = json.loads((out / "cv.json").read_text())
    assert saved["FRICTION_VARIATION"] in (0.0, 0.3)
    header = (out / "cv_coverage.csv").read_text().splitlines()[0].split(",")
    rows = _rows(res["TABLE"])
    assert all(r["runout_error"] is not None and r["runout_error"] >= 0.0 for r in rows)
    best_rg = {r["set"]: r for r in rows}[res["BEST_SET"]]["rg70_1"]
    assert ("rg70" in header) == (best_rg > 0)


def _rows(uri):
    ds = ogr.Open(uri.split("|")[0])
    rows = [f.items() for f in ds.GetLayer(0)]
    ds = None
    return rows


def test_calibrate_names_a_fold_field_missing_from_the_inventory(qgis_process, tiny_case):
    out = tiny_case
    _fold_case(out, inventory_fold=False)
    raw = qgis_process.run_raw(
        "calibrate", DEM=str(out / "dem.tif"), SOURCES=str(out / "sources_f.gpkg"),
        INVENTORY=str(out / "inventory_f.gpkg"), SWEEP="rn[2]=0.3", FOLD_FIELD="run_fold",
        TABLE=str(out / "t.gpkg"), REPORT=str(out / "r.html"))
    assert raw.returncode != 0
    text = raw.stderr + raw.stdout
    assert "INVENTORY has no field 'run_fold' (set FOLD_FIELD)" in text
    assert not (out / "r.html").exists()
