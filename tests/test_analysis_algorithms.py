"""The analysis algorithms through the Processing registry and through qgis_process.

Inputs are small GeoPackages written with OGR in EPSG:25831 (metres), with known answers:
symmetric deposits about a known centre, a road across the slope, clusters of points,
fragment volumes drawn by Eq. 6.
"""

import html.parser
import math
import pathlib

import numpy as np
import pytest
from osgeo import ogr, osr
from qgis.core import QgsGeometry, QgsPointXY, QgsProcessingException, QgsVectorLayer

EPSG = 25831


def _srs(epsg):
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(epsg)
    return srs


def write_layer(path, name, geoms, fields=None, epsg=EPSG, geom_type=ogr.wkbPoint):
    """A GeoPackage layer ``name`` in ``path``: ``geoms`` WKT strings (None: a table), and
    ``fields`` name -> list of values (float, int or str typed by the first value)."""
    fields = fields or {}
    ds = ogr.Open(str(path), 1) if pathlib.Path(path).exists() else \
        ogr.GetDriverByName("GPKG").CreateDataSource(str(path))
    layer = ds.CreateLayer(name, _srs(epsg) if geoms is not None else None,
                           geom_type if geoms is not None else ogr.wkbNone)
    for fname, values in fields.items():
        kind = (ogr.OFTString if isinstance(values[0], str) else
                ogr.OFTInteger if isinstance(values[0], (int, np.integer)) else ogr.OFTReal)
        layer.CreateField(ogr.FieldDefn(fname, kind))
    count = len(geoms) if geoms is not None else len(next(iter(fields.values())))
    for i in range(count):
        feature = ogr.Feature(layer.GetLayerDefn())
        if geoms is not None:
            feature.SetGeometry(ogr.CreateGeometryFromWkt(geoms[i]))
        for fname, values in fields.items():
            value = values[i]
            feature.SetField(fname, value.item() if isinstance(value, np.generic) else value)
        layer.CreateFeature(feature)
    ds = None
    return "{}|layername={}".format(path, name)


def points_wkt(x, y):
    return ["POINT ({!r} {!r})".format(float(a), float(b)) for a, b in zip(x, y)]


def features(uri):
    layer = QgsVectorLayer(uri, "out", "ogr")
    assert layer.isValid(), uri
    return list(layer.getFeatures())


class PageChecker(html.parser.HTMLParser):
    """Collects img sources and checks that non-void elements are closed in order."""

    VOID = {"meta", "img", "br", "hr", "link", "input"}

    def __init__(self):
        super().__init__()
        self.stack, self.images, self.errors = [], [], []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs)["src"])
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if not self.stack or self.stack.pop() != tag:
            self.errors.append("unbalanced </{}>".format(tag))


def check_report(path, min_images):
    """The report is a complete HTML page and every image it shows is a PNG file."""
    path = pathlib.Path(path)
    text = path.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html>")
    checker = PageChecker()
    checker.feed(text)
    checker.close()
    assert checker.errors == [] and checker.stack == []
    assert len(checker.images) >= min_images
    for src in checker.images:
        assert src.startswith(path.stem + "_files/")
        image = path.parent / src
        assert image.is_file(), src
        assert image.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return text, checker.images


# ---------------------------------------------------------------------------------------------
# A known deposit: released at (1000, 5000), blocks travel south to a road at y = 4750.
RELEASE = (1000.0, 5000.0)
LOW_DX = np.array([-20.0, -10.0, -5.0, 5.0, 10.0, 20.0])     # stopped below the road
LOW_V = np.array([2.0, 1.0, 0.4, 0.4, 1.0, 2.0])
HIGH_DX = np.array([-30.0, -15.0, 15.0, 30.0])                # stopped above the road
HIGH_V = np.full(4, 0.3)
FIELD_DX = np.array([-25.0, -10.0, 10.0, 25.0])
FIELD_V = np.full(4, 1.2)


def run_points(shift):
    x = np.concatenate([1000.0 + LOW_DX, 1000.0 + HIGH_DX]) + shift
    y = np.concatenate([np.full(6, 4700.0), np.full(4, 4800.0)])
    v = np.concatenate([LOW_V, HIGH_V])
    return x, y, v


@pytest.fixture
def deposit(tmp_path):
    gpkg = tmp_path / "deposit.gpkg"
    x1, y1, v1 = run_points(0.0)
    x2, y2, v2 = run_points(10.0)
    x, y, v = np.concatenate([x1, x2]), np.concatenate([y1, y2]), np.concatenate([v1, v2])
    run = [1] * 10 + [2] * 10
    runout = np.hypot(x - RELEASE[0], y - RELEASE[1])
    return {
        "STOP_POINTS": write_layer(gpkg, "stops", points_wkt(x, y),
                                   {"run": run, "volume_m3": v, "runout_m": runout}),
        "INVENTORY": write_layer(gpkg, "field",
                                 points_wkt(1000.0 + FIELD_DX, np.full(4, 4700.0)),
                                 {"vol": FIELD_V}),
        "REFERENCE_LINE": write_layer(gpkg, "road",
                                      ["LINESTRING (900 4750, 1000 4750, 1100 4750)"],
                                      {"name": ["road"]}, geom_type=ogr.wkbLineString),
        "RELEASE": write_layer(gpkg, "release", points_wkt([RELEASE[0]], [RELEASE[1]])),
        "gpkg": gpkg,
    }


def deposit_params(deposit, tmp_path, **extra):
    params = {
        "STOP_POINTS": deposit["STOP_POINTS"], "VOLUME_FIELD": "volume_m3",
        "INVENTORY": deposit["INVENTORY"],
        "INVENTORY_VOLUME_FIELD": "vol", "REFERENCE_LINE": deposit["REFERENCE_LINE"],
        "RELEASE": deposit["RELEASE"], "VOLUME_CUT": 0.5, "CELL_SIZE": 1.0, "BANDWIDTH": 3.0,
        "RUNOUT_BIN": 50.0,
    }
    for key in ("COG", "RUNOUT_HISTOGRAM", "VOLUME_DISTRIBUTION", "CROSSINGS", "SUMMARY"):
        params[key] = str(tmp_path / "{}.gpkg".format(key.lower()))
    params["REPORT"] = str(tmp_path / "report.html")
    params.update(extra)
    return params


def by_run(uri):
    return {f["run"]: f for f in features(uri)}


def test_deposit_statistics_known_deposit(run_alg, deposit, tmp_path):
    params = deposit_params(deposit, tmp_path)
    res = run_alg("depositstatistics", params)
    assert res["RUNS"] == 2

    cog = by_run(res["COG"])
    assert set(cog) == {"1", "2", "field"}
    assert cog["field"]["kind"] == "field" and cog["1"]["kind"] == "simulated"
    # Mass-weighted: 6.8 m3 at y = 4700 and 1.2 m3 at y = 4800 -> 4715; x symmetric.
    assert (cog["1"]["x"], cog["1"]["y"]) == pytest.approx((1000.0, 4715.0))
    assert (cog["2"]["x"], cog["2"]["y"]) == pytest.approx((1010.0, 4715.0))
    assert (cog["field"]["x"], cog["field"]["y"]) == pytest.approx((1000.0, 4700.0))
    assert cog["1"]["distance_to_field_m"] == pytest.approx(15.0)
    assert cog["2"]["distance_to_field_m"] == pytest.approx(math.hypot(10.0, 15.0))
    point = cog["2"].geometry().asPoint()
    assert (point.x(), point.y()) == pytest.approx((1010.0, 4715.0))
    assert res["MEAN_COG_DISTANCE"] == pytest.approx((15.0 + math.hypot(10.0, 15.0)) / 2)

    summary = by_run(res["SUMMARY"])
    for run, shift in (("1", 0.0), ("2", 10.0)):
        # Across the mean direction of travel, from the release to the c.o.g. (for run 2 it
        # leans 10 m east over 285 m south).
        x, y, v = run_points(shift)
        ux, uy = np.array([shift, -285.0]) / math.hypot(shift, 285.0)
        across = (x - 1000.0 - shift) * -uy + (y - 4715.0) * ux
        lateral = math.sqrt(np.sum(v * across ** 2) / v.sum())
        assert summary[run]["lateral_std_m"] == pytest.approx(lateral)
    # Run 1 travels straight south: across is simply x - 1000.
    x, _y, v = run_points(0.0)
    assert summary["1"]["lateral_std_m"] == pytest.approx(
        math.sqrt(np.sum(v * (x - 1000.0) ** 2) / v.sum()))
    assert summary["1"]["blocks"] == 10 and summary["1"]["blocks_above_cut"] == 4
    assert summary["1"]["volume_m3"] == pytest.approx(8.0)
    assert summary["1"]["cog_runout_m"] == pytest.approx(285.0)
    assert summary["field"]["blocks"] == 4
    assert 0.0 < summary["1"]["extent_iou"] <= 1.0
    assert summary["1"]["extent_area_m2"] > 0

    crossings = by_run(res["CROSSINGS"])
    row = crossings["1"]
    assert row["total_crossing"] == 6 and row["crossing_above_cut"] == 4
    assert row["total_blocks"] == 10
    assert row["crossing_pct_above_cut"] == pytest.approx(40.0)
    assert row["crossing_volume_m3"] == pytest.approx(6.8)
    assert row["crossing_volume_above_cut_m3"] == pytest.approx(6.0)
    assert crossings["field"]["crossing_volume_above_cut_m3"] == pytest.approx(4.8)
    assert row["volume_variation_pct"] == pytest.approx(25.0)

    hist = [f for f in features(res["RUNOUT_HISTOGRAM"]) if f["run"] == "1"]
    assert sum(f["blocks"] for f in hist) == 10
    assert sum(f["share_pct"] for f in hist) == pytest.approx(100.0)
    assert all(f["bin_to_m"] - f["bin_from_m"] == pytest.approx(50.0) for f in hist)

    vd = [f for f in features(res["VOLUME_DISTRIBUTION"]) if f["run"] == "1"]
    assert [(f["volume_m3"], f["n_at_least"]) for f in vd] == [
        (0.3, 10), (0.4, 6), (1.0, 4), (2.0, 2)]

    text, images = check_report(res["REPORT"], min_images=4)
    assert "Table 2" in text and "field" in text


def test_deposit_statistics_without_optional_inputs(run_alg, deposit, tmp_path):
    params = {"STOP_POINTS": deposit["STOP_POINTS"], "VOLUME_FIELD": "volume_m3",
              "RUN_FIELD": "", "RUNOUT_FIELD": "",
              "CELL_SIZE": 1.0, "BANDWIDTH": 2.0,
              "REPORT": str(tmp_path / "bare.html")}
    for key in ("COG", "RUNOUT_HISTOGRAM", "VOLUME_DISTRIBUTION", "CROSSINGS", "SUMMARY"):
        params[key] = str(tmp_path / "bare_{}.gpkg".format(key.lower()))
    res = run_alg("depositstatistics", params)
    assert res["RUNS"] == 1
    cog = by_run(res["COG"])
    assert list(cog) == ["1"]
    assert (cog["1"]["x"], cog["1"]["y"]) == pytest.approx((1005.0, 4715.0))
    assert features(res["CROSSINGS"]) == []
    assert features(res["RUNOUT_HISTOGRAM"]) == []
    assert math.isnan(res["MEAN_COG_DISTANCE"])
    check_report(res["REPORT"], min_images=2)


def test_deposit_statistics_beyond_rule(run_alg, deposit, tmp_path):
    # A second road above the first: blocks below both cross twice ("any" counts them, the
    # "beyond" rule does not), blocks between the roads cross once.
    for name in ("any", "beyond"):
        (tmp_path / name).mkdir()
    road2 = write_layer(deposit["gpkg"], "roads2",
                        ["MULTILINESTRING ((900 4750, 1100 4750), (900 4850, 1100 4850))"],
                        {"name": ["two"]}, geom_type=ogr.wkbMultiLineString)
    any_res = run_alg("depositstatistics", deposit_params(
        deposit, tmp_path / "any", REFERENCE_LINE=road2, CROSSING_RULE=0))
    beyond_res = run_alg("depositstatistics", deposit_params(
        deposit, tmp_path / "beyond", REFERENCE_LINE=road2, CROSSING_RULE=1))
    assert by_run(any_res["CROSSINGS"])["1"]["total_crossing"] == 10
    assert by_run(beyond_res["CROSSINGS"])["1"]["total_crossing"] == 4


def test_deposit_statistics_rejects_bad_inputs(run_alg, deposit, tmp_path):
    with pytest.raises(QgsProcessingException, match="no field 'vol_x'"):
        run_alg("depositstatistics", deposit_params(
            deposit, tmp_path, INVENTORY_VOLUME_FIELD="vol_x"))
    with pytest.raises(QgsProcessingException, match="REFERENCE_LINE needs RELEASE"):
        run_alg("depositstatistics", deposit_params(deposit, tmp_path, RELEASE=None))
    bad = write_layer(deposit["gpkg"], "bad", points_wkt([1.0, 2.0], [3.0, 4.0]),
                      {"run": [1, 1], "volume_m3": ["big", "1.0"]})
    with pytest.raises(QgsProcessingException, match="volume_m3.*not a number"):
        run_alg("depositstatistics", deposit_params(deposit, tmp_path, STOP_POINTS=bad,
                                                    VOLUME_FIELD="volume_m3"))
    geographic = write_layer(deposit["gpkg"], "geo", points_wkt([2.0], [42.0]),
                             {"volume_m3": [1.0]}, epsg=4326)
    with pytest.raises(QgsProcessingException, match="geographic CRS"):
        run_alg("depositstatistics", deposit_params(deposit, tmp_path, STOP_POINTS=geographic))
    assert not (tmp_path / "report.html").exists()


# ---------------------------------------------------------------------------------------------
def cluster_points(seed=3):
    rng = np.random.default_rng(seed)
    return np.vstack([rng.normal([400000.0, 4650000.0], 6.0, (600, 2)),
                      rng.normal([400150.0, 4650000.0], 25.0, (400, 2))])


def test_density_polygons_hold_their_shares(run_alg, tmp_path):
    pts = cluster_points()
    uri = write_layer(tmp_path / "pts.gpkg", "pts", points_wkt(pts[:, 0], pts[:, 1]),
                      {"volume_m3": np.ones(len(pts))})
    res = run_alg("densitypolygons", {"INPUT": uri, "CELL_SIZE": 2.0, "BANDWIDTH": 5.0,
                                      "PERCENTAGES": "50, 80, 96, 99",
                                      "OUTPUT": str(tmp_path / "poly.gpkg")})
    polys = {f["percent"]: f for f in features(res["OUTPUT"])}
    assert sorted(polys) == [50.0, 80.0, 96.0, 99.0]
    points = [QgsGeometry.fromPointXY(QgsPointXY(*p)) for p in pts]
    for pct, feature in polys.items():
        geom = feature.geometry()
        assert geom.isGeosValid()
        inside = 100.0 * sum(geom.contains(p) for p in points) / len(points)
        assert pct <= inside < pct + 2.0
        assert feature["points_pct"] == pytest.approx(inside)
        assert feature["area_m2"] == pytest.approx(geom.area())
    for small, large in ((50.0, 80.0), (80.0, 96.0), (96.0, 99.0)):
        outer = polys[large].geometry()
        inner = polys[small].geometry()
        assert outer.area() > inner.area()
        assert inner.difference(outer).area() == pytest.approx(0.0, abs=1e-6)


def test_density_polygons_rejects_bad_percentages(run_alg, tmp_path):
    pts = cluster_points()
    uri = write_layer(tmp_path / "pts.gpkg", "pts", points_wkt(pts[:, 0], pts[:, 1]))
    with pytest.raises(QgsProcessingException, match="PERCENTAGES"):
        run_alg("densitypolygons", {"INPUT": uri, "PERCENTAGES": "50, 180",
                                    "OUTPUT": str(tmp_path / "poly.gpkg")})


# ---------------------------------------------------------------------------------------------
def eq6(c, b, n, seed):
    return (c / (1.0 - np.random.default_rng(seed).random(n))) ** (1.0 / b)


@pytest.fixture
def fragments(tmp_path):
    v = np.concatenate([eq6(0.02, 1.0, 3000, 1), eq6(0.05, 1.5, 3000, 2)])
    group = ["a"] * 3000 + ["b"] * 3000
    return write_layer(tmp_path / "frag.gpkg", "fragments", None,
                       {"volume_m3": v, "block": group})


def test_fit_power_law_per_group(run_alg, fragments, tmp_path):
    res = run_alg("fitpowerlaw", {"INPUT": fragments, "VOLUME_FIELD": "volume_m3",
                                  "GROUP_FIELD": "block", "OUTPUT": str(tmp_path / "fit.gpkg"),
                                  "REPORT": str(tmp_path / "fit.html")})
    rows = {f["group"]: f for f in features(res["OUTPUT"])}
    assert set(rows) == {"a", "b", "all"}
    assert rows["a"]["b"] == pytest.approx(1.0, rel=0.06)
    assert rows["a"]["c"] == pytest.approx(0.02, rel=0.2)
    assert rows["b"]["b"] == pytest.approx(1.5, rel=0.06)
    assert rows["b"]["c"] == pytest.approx(0.05, rel=0.2)
    assert rows["a"]["n"] == 3000 and rows["all"]["n"] == 6000
    assert res["B"] == pytest.approx(rows["all"]["b"])
    assert res["C"] == pytest.approx(rows["all"]["c"])
    assert 0 < res["R2"] <= 1
    check_report(res["REPORT"], min_images=1)


def test_fit_power_law_rejects_non_positive_volumes(run_alg, tmp_path):
    uri = write_layer(tmp_path / "bad.gpkg", "t", None, {"volume_m3": [1.0, 0.0, 2.0]})
    with pytest.raises(QgsProcessingException, match="volume_m3"):
        run_alg("fitpowerlaw", {"INPUT": uri, "VOLUME_FIELD": "volume_m3",
                                "OUTPUT": str(tmp_path / "fit.gpkg"),
                                "REPORT": str(tmp_path / "fit.html")})


# ---------------------------------------------------------------------------------------------
# The same algorithms as users run them from the command line.

def test_qgis_process_density_polygons(qgis_process, tmp_path):
    pts = cluster_points()
    uri = write_layer(tmp_path / "pts.gpkg", "pts", points_wkt(pts[:, 0], pts[:, 1]))
    out = qgis_process.run("densitypolygons", INPUT=uri, CELL_SIZE=2, BANDWIDTH=5,
                           PERCENTAGES="50,80", OUTPUT=str(tmp_path / "poly.gpkg"))
    polys = features(out["results"]["OUTPUT"])
    assert sorted(f["percent"] for f in polys) == [50.0, 80.0]


def test_qgis_process_deposit_statistics(qgis_process, deposit, tmp_path):
    params = deposit_params(deposit, tmp_path)
    out = qgis_process.run("depositstatistics", **params)
    results = out["results"]
    assert results["RUNS"] == 2
    assert by_run(results["CROSSINGS"])["2"]["crossing_above_cut"] == 4
    check_report(results["REPORT"], min_images=4)


def test_qgis_process_fit_power_law(qgis_process, fragments, tmp_path):
    out = qgis_process.run("fitpowerlaw", INPUT=fragments, VOLUME_FIELD="volume_m3",
                           GROUP_FIELD="block", OUTPUT=str(tmp_path / "fit.gpkg"),
                           REPORT=str(tmp_path / "fit.html"))
    rows = {f["group"]: f for f in features(out["results"]["OUTPUT"])}
    assert rows["a"]["b"] == pytest.approx(1.0, rel=0.06)
    assert rows["b"]["b"] == pytest.approx(1.5, rel=0.06)
    # The two groups pooled are no single power law: a poorer fit.
    assert out["results"]["R2"] < min(rows["a"]["r2"], rows["b"]["r2"])
    check_report(out["results"]["REPORT"], min_images=1)


# ---------------------------------------------------------------------------------------------
def test_report_is_written_whole_or_not_at_all(tmp_path):
    from rockgis.rockgis_plugin.report import HtmlReport

    good = HtmlReport("first")
    good.table(["a", "b"], [[1, 2.5], ["x<y", float("nan")]])
    good.figure(lambda fig: fig.add_subplot(1, 1, 1).plot([1, 2], [3, 4]), "a line")
    images = good.write(tmp_path / "r.html")
    text, shown = check_report(tmp_path / "r.html", min_images=1)
    assert [pathlib.Path(p).name for p in images] == [pathlib.Path(s).name for s in shown]
    assert "x&lt;y" in text

    def broken(fig):
        raise RuntimeError("drawing failed")

    bad = HtmlReport("second")
    bad.figure(lambda fig: fig.add_subplot(1, 1, 1).plot([0, 1]), "fine")
    bad.figure(broken, "fails")
    with pytest.raises(RuntimeError):
        bad.write(tmp_path / "r.html")
    # The earlier report is untouched, and no temporary file or folder is left behind.
    assert check_report(tmp_path / "r.html", min_images=1)[0] == text
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.html", "r_files"]
    with pytest.raises(RuntimeError):
        bad.write(tmp_path / "new.html")
    assert not (tmp_path / "new.html").exists() and not (tmp_path / "new_files").exists()


def test_qgis_process_with_defaults_only(qgis_process, deposit, fragments, tmp_path):
    # Field names default to the simulation's (run, volume_m3, runout_m) and every output is
    # optional: the stop points and a report are all a command line needs.
    out = qgis_process.run("depositstatistics", STOP_POINTS=deposit["STOP_POINTS"],
                           REPORT=str(tmp_path / "only.html"))
    assert out["results"]["RUNS"] == 2
    check_report(out["results"]["REPORT"], min_images=2)
    out = qgis_process.run("fitpowerlaw", INPUT=fragments)
    assert out["results"]["B"] > 0


# ---------------------------------------------------------------------------------------------
# End to end: the stop points of rockgis:simulaterockfall, judged by rockgis:depositstatistics.

def slope_dem(path):
    """A 35 % plane 300 m long running south into a gentle run-out (2 m cells, EPSG:25831)."""
    from osgeo import gdal

    rows, cols, cell = 300, 100, 2.0
    d = (np.arange(rows) + 0.5) * cell                      # distance from the north edge (m)
    z = np.where(d < 300.0, 600.0 - 0.7 * d, 390.0 - 0.05 * (d - 300.0))
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((400000.0, cell, 0.0, 4650600.0, 0.0, -cell))
    ds.SetProjection(_srs(EPSG).ExportToWkt())
    ds.GetRasterBand(1).WriteArray(np.repeat(z[:, None], cols, axis=1))
    ds = None
    return str(path)


def test_simulated_stop_points_through_deposit_statistics(qgis_process, tmp_path):
    # Through qgis_process, as a user chains the two: the simulation runs in its own process.
    dem = slope_dem(tmp_path / "dem.tif")
    sources = write_layer(tmp_path / "in.gpkg", "sources",
                          points_wkt([400090.0, 400100.0, 400110.0], [4650580.0] * 3))
    road = write_layer(tmp_path / "in.gpkg", "road",
                       ["LINESTRING (400000 4650300, 400200 4650300)"], {"name": ["road"]},
                       geom_type=ogr.wkbLineString)
    sim_params = {"DEM": dem, "SOURCES": sources, "N_BLOCKS": 4, "BLOCK_VOLUME": 5.0,
                  "REPETITIONS": 2, "SEED": 3}
    for key, name in (("STOP_POINTS", "stops.gpkg"), ("PASSAGE_FREQUENCY", "passage.tif"),
                      ("DENSITY_POLYGONS", "density.gpkg"), ("KINETIC_ENERGY", "energy.tif"),
                      ("PASSING_HEIGHT", "height.tif"), ("REACH_PROBABILITY", "reach.tif")):
        sim_params[key] = str(tmp_path / name)
    sim = qgis_process.run("simulaterockfall", **sim_params)["results"]
    stops = features(sim["STOP_POINTS"])
    assert stops
    params = deposit_params({"STOP_POINTS": sim["STOP_POINTS"], "INVENTORY": None,
                             "REFERENCE_LINE": road, "RELEASE": sources}, tmp_path,
                            INVENTORY=None)
    del params["INVENTORY"], params["INVENTORY_VOLUME_FIELD"]
    res = qgis_process.run("depositstatistics", **params)["results"]
    runs = sorted({str(f["run"]) for f in stops})
    assert res["RUNS"] == len(runs) == 2
    summary = by_run(res["SUMMARY"])
    crossed_total = 0
    for run in runs:
        mine = [f for f in stops if str(f["run"]) == run]
        assert summary[run]["blocks"] == len(mine)
        assert summary[run]["volume_m3"] == pytest.approx(sum(f["volume_m3"] for f in mine))
        # Blocks fall south: the centre of gravity lies downslope of the sources.
        assert summary[run]["cog_y"] < 4650580.0
        crossing = by_run(res["CROSSINGS"])[run]
        below = sum(1 for f in mine if f.geometry().asPoint().y() < 4650300.0)
        assert crossing["total_crossing"] == below
        crossed_total += below
    # Blocks do reach the run-out beyond the toe of the slope, so the count above was tested.
    assert crossed_total > 0
    check_report(res["REPORT"], min_images=4)


# --- CSV outputs: a missing value is an empty cell ----------------------------------------------

def read_csv(path):
    import csv
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def test_csv_outputs_leave_missing_values_empty(run_alg, deposit, tmp_path):
    """No "nan" in a CSV output: a group without a fit, a summary without field data."""
    v = np.concatenate([eq6(0.02, 1.0, 500, 1), [0.5, 0.7]])
    table = write_layer(tmp_path / "frag.gpkg", "fragments", None,
                        {"volume_m3": v, "block": ["a"] * 500 + ["tiny"] * 2})
    res = run_alg("fitpowerlaw", {"INPUT": table, "VOLUME_FIELD": "volume_m3",
                                  "GROUP_FIELD": "block", "OUTPUT": str(tmp_path / "fit.csv"),
                                  "REPORT": str(tmp_path / "fit.html")})
    rows = {r["group"]: r for r in read_csv(res["OUTPUT"])}
    assert rows["tiny"]["n"] == "2" and rows["tiny"]["b"] == "" and rows["tiny"]["c"] == ""
    assert float(rows["a"]["b"]) > 0
    text = pathlib.Path(res["OUTPUT"]).read_text().lower()
    assert "nan" not in text, text

    params = {"STOP_POINTS": deposit["STOP_POINTS"], "VOLUME_FIELD": "volume_m3",
              "CELL_SIZE": 1.0, "BANDWIDTH": 2.0, "REPORT": str(tmp_path / "bare.html")}
    for key in ("COG", "RUNOUT_HISTOGRAM", "VOLUME_DISTRIBUTION", "CROSSINGS", "SUMMARY"):
        params[key] = str(tmp_path / "bare_{}.csv".format(key.lower()))
    res = run_alg("depositstatistics", params)
    summary = read_csv(res["SUMMARY"])
    assert summary and any(value == "" for row in summary for value in row.values()), summary
    for key in ("COG", "RUNOUT_HISTOGRAM", "VOLUME_DISTRIBUTION", "CROSSINGS", "SUMMARY"):
        text = pathlib.Path(res[key]).read_text().lower()
        assert "nan" not in text, (key, text)
    assert "nan" not in pathlib.Path(res["REPORT"]).read_text().lower()
