"""Barriers and evaluation lines on the QGIS side (rockgis_plugin.barrier_io): line layers read
into rockfall.barriers.Barriers (reprojected, fields matched without regard to case, errors
naming the layer key, the feature and the field), crossing points and the summary table as
features, the design report with its figures, the crossings' style."""

import re

import numpy as np
import pytest
from osgeo import osr
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsFeature,
    QgsGeometry,
    QgsProcessingAlgorithm,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProject,
    QgsVectorLayer,
)

from rockgis.rockfall.barriers import (CROSSING_FIELDS, KIND_BARRIER, KIND_EVALUATION,
                                       OUTCOME_NAMES, Barriers, summary_rows)
from rockgis.rockgis_plugin import barrier_io
from rockgis.rockgis_plugin.attributes import is_null

DEM_CRS = "EPSG:25831"


class LinesAlgorithm(QgsProcessingAlgorithm):
    """The two line parameters alone, so that read_lines reads them as an algorithm does."""

    def initAlgorithm(self, config=None):
        for param in barrier_io.line_parameters():
            self.addParameter(param)

    def name(self):
        return "lines"

    def displayName(self):
        return "lines"

    def createInstance(self):
        return LinesAlgorithm()

    def processAlgorithm(self, parameters, context, feedback):
        return {}


@pytest.fixture
def alg():
    algorithm = LinesAlgorithm()
    algorithm.initAlgorithm({})
    return algorithm


@pytest.fixture
def context():
    ctx = QgsProcessingContext()
    ctx.setProject(QgsProject.instance())
    return ctx


def dem_crs():
    return QgsCoordinateReferenceSystem(DEM_CRS)


def line_layer(wkts, fields=(), values=(), crs=DEM_CRS, geometry="LineString"):
    """A memory layer of ``geometry`` with ``fields`` [(name, type)], one feature per WKT
    (None: no geometry) with the attributes of ``values`` (one tuple per feature)."""
    uri = "{}?crs={}".format(geometry, crs) + "".join(
        "&field={}:{}".format(name, kind) for name, kind in fields)
    layer = QgsVectorLayer(uri, "lines", "memory")
    assert layer.isValid()
    features = []
    for k, wkt in enumerate(wkts):
        feature = QgsFeature(layer.fields())
        if wkt is not None:
            feature.setGeometry(QgsGeometry.fromWkt(wkt))
        feature.setAttributes(list(values[k]) if values else [])
        features.append(feature)
    ok, _added = layer.dataProvider().addFeatures(features)
    assert ok
    return layer


BARRIER_FIELDS = (("capacity_kj", "double"), ("height_m", "double"), ("name", "string"))


def read(alg, context, barriers=None, evaluation=None, crs=None):
    parameters = {"BARRIERS": barriers, "EVALUATION_LINES": evaluation}
    return barrier_io.read_lines(alg, parameters, context, crs or dem_crs(), "BARRIERS",
                                 "EVALUATION_LINES")


def expected_utm(lon, lat):
    """(x, y) in EPSG:25831 of a WGS 84 point, by GDAL/OSR (not by QGIS)."""
    src = osr.SpatialReference()
    src.ImportFromEPSG(4326)
    src.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    dst = osr.SpatialReference()
    dst.ImportFromEPSG(25831)
    x, y, _z = osr.CoordinateTransformation(src, dst).TransformPoint(lon, lat)
    return x, y


# --- reading ------------------------------------------------------------------------------------

def test_barriers_are_reprojected_and_fields_matched_without_case(alg, context):
    lonlat = [[(1.50, 42.30), (1.51, 42.301)], [(1.52, 42.31), (1.525, 42.31), (1.53, 42.312)]]
    wkts = ["LINESTRING({})".format(", ".join("{} {}".format(*p) for p in line))
            for line in lonlat]
    layer = line_layer(wkts, (("Capacity_KJ", "double"), ("HEIGHT_M", "double"),
                              ("Name", "string")),
                       [(500.0, 4.0, "net A"), (2000, 5.5, None)], crs="EPSG:4326")
    evaluation = line_layer(["LINESTRING(375000 4690000, 375100 4690010)"],
                            (("NAME", "string"),), [("road",)])
    barriers = read(alg, context, layer, evaluation)
    assert isinstance(barriers, Barriers)
    assert len(barriers) == 3
    first, second, road = barriers.lines
    assert [ln.kind for ln in barriers.lines] == [KIND_BARRIER, KIND_BARRIER, KIND_EVALUATION]
    assert (first.capacity_kj, first.height_m, first.name) == (500.0, 4.0, "net A")
    assert (second.capacity_kj, second.height_m, second.name) == (2000.0, 5.5, None)
    assert [ln.layer for ln in barriers.lines] == ["BARRIERS", "BARRIERS", "EVALUATION_LINES"]
    ids = [f.id() for f in layer.getFeatures()]
    assert [first.fid, second.fid] == ids
    for line, points in zip((first, second), lonlat):
        assert len(line.parts) == 1
        expected = np.array([expected_utm(*p) for p in points])
        np.testing.assert_allclose(line.parts[0], expected, atol=1e-3)
        assert 300000 < line.parts[0][0, 0] < 500000   # metres of UTM 31N, not degrees
    np.testing.assert_allclose(road.parts[0], [[375000, 4690000], [375100, 4690010]])
    assert road.name == "road" and np.isinf(road.height_m)


def test_no_layer_gives_none(alg, context):
    assert read(alg, context) is None
    assert read(alg, context, barriers="", evaluation=None) is None


def test_evaluation_lines_alone_without_fields(alg, context):
    layer = line_layer(["LINESTRING(0 0, 10 0)", "LINESTRING(0 5, 10 5, 20 8)"])
    barriers = read(alg, context, evaluation=layer)
    assert len(barriers) == 2
    assert all(ln.kind == KIND_EVALUATION and ln.name is None for ln in barriers.lines)
    assert all(ln.layer == "EVALUATION_LINES" for ln in barriers.lines)
    np.testing.assert_allclose(barriers.lines[1].parts[0], [[0, 5], [10, 5], [20, 8]])


def test_multi_line_is_one_line_of_several_parts(alg, context):
    layer = line_layer(["MULTILINESTRING((0 0, 10 0), (20 0, 30 1, 40 0))"], BARRIER_FIELDS,
                       [(300.0, 3.0, "two nets")], geometry="MultiLineString")
    barriers = read(alg, context, layer)
    assert len(barriers) == 1
    line = barriers.lines[0]
    assert len(line.parts) == 2
    np.testing.assert_allclose(line.parts[0], [[0, 0], [10, 0]])
    np.testing.assert_allclose(line.parts[1], [[20, 0], [30, 1], [40, 0]])
    assert line.segments().shape == (3, 4)


def test_missing_field_names_layer_field_and_lists_fields(alg, context):
    layer = line_layer(["LINESTRING(0 0, 10 0)"], (("capacity_kj", "double"),
                                                   ("label", "string")), [(300.0, "x")])
    with pytest.raises(QgsProcessingException) as err:
        read(alg, context, layer)
    text = str(err.value)
    assert "BARRIERS" in text and "'height_m'" in text
    assert "capacity_kj, label" in text


def test_non_numeric_field_type_is_refused(alg, context):
    layer = line_layer(["LINESTRING(0 0, 10 0)"], (("capacity_kj", "date"),
                                                   ("height_m", "double")),
                       [(None, 3.0)])
    with pytest.raises(QgsProcessingException, match="BARRIERS: field 'capacity_kj'.*numeric"):
        read(alg, context, layer)


@pytest.mark.parametrize("capacity", [0.0, -50.0])
def test_non_positive_capacity_names_the_feature(alg, context, capacity):
    layer = line_layer(["LINESTRING(0 0, 10 0)", "LINESTRING(0 5, 10 5)"], BARRIER_FIELDS,
                       [(300.0, 3.0, "good"), (capacity, 3.0, "bad net")])
    fid = [f.id() for f in layer.getFeatures()][1]
    with pytest.raises(QgsProcessingException) as err:
        read(alg, context, layer)
    text = str(err.value)
    assert "BARRIERS feature {} ('bad net')".format(fid) in text
    assert "capacity_kj" in text and "positive capacity" in text


def test_null_height_names_the_feature(alg, context):
    layer = line_layer(["LINESTRING(0 0, 10 0)"], BARRIER_FIELDS, [(300.0, None, "n")])
    fid = next(layer.getFeatures()).id()
    with pytest.raises(QgsProcessingException,
                       match=r"BARRIERS: field 'height_m' of feature {} is empty \(NULL\)"
                       .format(fid)):
        read(alg, context, layer)


def test_text_that_is_not_a_number_names_the_feature(alg, context):
    layer = line_layer(["LINESTRING(0 0, 10 0)"], (("capacity_kj", "string"),
                                                   ("height_m", "string")), [("lots", "3")])
    with pytest.raises(QgsProcessingException,
                       match="BARRIERS: field 'capacity_kj' of feature .* is not a number"):
        read(alg, context, layer)


def test_self_crossing_line_is_refused(alg, context):
    layer = line_layer(["LINESTRING(0 0, 10 10, 10 0, 0 10)"], BARRIER_FIELDS,
                       [(300.0, 3.0, None)])
    fid = next(layer.getFeatures()).id()
    with pytest.raises(QgsProcessingException,
                       match=r"BARRIERS feature {}: crosses itself near \(5.00, 5.00\)"
                       .format(fid)):
        read(alg, context, layer)


def test_self_crossing_evaluation_line_is_refused(alg, context):
    layer = line_layer(["LINESTRING(0 0, 10 10, 10 0, 0 10)"])
    with pytest.raises(QgsProcessingException, match="EVALUATION_LINES feature .* crosses"):
        read(alg, context, evaluation=layer)


def test_missing_and_empty_geometry_name_the_feature(alg, context):
    layer = line_layer(["LINESTRING(0 0, 10 0)", None], BARRIER_FIELDS,
                       [(300.0, 3.0, None), (300.0, 3.0, None)])
    fid = [f.id() for f in layer.getFeatures()][1]
    with pytest.raises(QgsProcessingException,
                       match="BARRIERS: feature {} has no geometry".format(fid)):
        read(alg, context, layer)
    empty = line_layer(["LINESTRING EMPTY"])
    with pytest.raises(QgsProcessingException, match="EVALUATION_LINES: feature .* no geom"):
        read(alg, context, evaluation=empty)


def test_line_of_one_vertex_or_no_length_is_refused(alg, context):
    single = line_layer(["LINESTRING(0 0, 0 0)"])
    with pytest.raises(QgsProcessingException, match="EVALUATION_LINES feature .* no length"):
        read(alg, context, evaluation=single)
    layer = line_layer(["MULTILINESTRING((0 0, 10 0), (5 5))"], geometry="MultiLineString")
    if next(layer.getFeatures()).geometry().isEmpty():
        pytest.skip("this QGIS does not keep a part of one vertex")
    with pytest.raises(QgsProcessingException, match="part 2 has 1 vertex"):
        read(alg, context, evaluation=layer)


def test_point_layer_and_empty_layer_are_refused(alg, context):
    points = line_layer(["POINT(0 0)"], geometry="Point")
    with pytest.raises(QgsProcessingException, match="BARRIERS is a point layer; a line layer"):
        read(alg, context, points)
    empty = line_layer([])
    with pytest.raises(QgsProcessingException, match="EVALUATION_LINES holds no lines"):
        read(alg, context, evaluation=empty)


def test_unloadable_layer_is_refused(alg, context, tmp_path):
    with pytest.raises(QgsProcessingException, match="BARRIERS"):
        read(alg, context, str(tmp_path / "missing.gpkg"))


def test_line_parameters_are_optional_with_help(alg, context):
    for key in ("BARRIERS", "EVALUATION_LINES"):
        param = alg.parameterDefinition(key)
        assert param is not None and param.help().strip() and param.description()
    ok, message = alg.checkParameterValues({}, context)
    assert ok, message


# --- crossing points ----------------------------------------------------------------------------

def two_lines():
    barriers = Barriers()
    barriers.add_barrier(np.array([[0.0, 0.0], [100.0, 0.0]]), 500.0, 4.0, name="net A",
                         fid=7, layer="BARRIERS")
    barriers.add_evaluation_line(np.array([[0.0, -50.0], [100.0, -50.0]]), fid=2,
                                 layer="EVALUATION_LINES")
    barriers.add_barrier(np.array([[0.0, 50.0], [100.0, 50.0]]), 1000.0, 5.0, name="far",
                         fid=9, layer="BARRIERS")
    return barriers


def hand_crossings(n=3):
    """n crossings on lines 0 and 1 (none on line 2), every field filled."""
    rng = np.random.default_rng(1)
    line = np.array([0, 1, 0] * (n // 3 + 1))[:n]
    out = {
        "line": line, "x": rng.uniform(0, 100, n), "y": np.where(line == 0, 0.0, -50.0),
        "z": rng.uniform(900, 1000, n), "block_id": np.arange(n, dtype=np.int64) + 10,
        "root_id": np.arange(n, dtype=np.int64) // 2, "parent_id": np.full(n, -1, np.int64),
        "generation": np.arange(n) % 2, "source_id": np.full(n, 3, np.int64),
        "volume_m3": rng.uniform(0.1, 2, n), "mass_kg": rng.uniform(200, 5000, n),
        "energy_kj": rng.uniform(10, 1500, n), "residual_energy_kj": rng.uniform(0, 100, n),
        "passing_height_m": rng.uniform(0, 8, n), "speed_m_s": rng.uniform(1, 30, n),
        "angle_deg": rng.uniform(10, 90, n), "outcome": np.where(line == 0, np.arange(n) % 3, 3),
        "direction": np.where(np.arange(n) % 2 == 0, 1, -1), "time_s": rng.uniform(1, 20, n),
    }
    assert set(out) == set(CROSSING_FIELDS)
    return out


def test_crossing_features(qgis_app):
    barriers = two_lines()
    crossings = hand_crossings(3)
    fields = barrier_io.crossing_fields()
    assert fields.names() == [name for name, _kind in barrier_io.CROSSING_POINT_FIELDS]
    assert fields.names() == [
        "line_id", "line_name", "line_kind", "run", "block_id", "root_id", "parent_id",
        "generation", "source_id", "volume_m3", "mass_kg", "energy_kj", "residual_energy_kj",
        "passing_height_m", "speed_m_s", "angle_deg", "outcome", "direction", "time_s"]
    features = list(barrier_io.crossing_features(crossings, barriers, 4, fields))
    assert len(features) == 3
    for i, feature in enumerate(features):
        point = feature.geometry().constGet()
        assert point.is3D()
        assert (point.x(), point.y(), point.z()) == pytest.approx(
            (crossings["x"][i], crossings["y"][i], crossings["z"][i]))
        k = int(crossings["line"][i])
        assert feature["line_id"] == k
        assert feature["line_name"] == (barriers.lines[k].name or "")
        assert feature["line_kind"] == ("barrier" if k == 0 else "evaluation")
        assert feature["run"] == 4
        assert feature["outcome"] == OUTCOME_NAMES[int(crossings["outcome"][i])]
        assert feature["direction"] == int(crossings["direction"][i])
        for name in ("block_id", "root_id", "parent_id", "generation", "source_id"):
            assert feature[name] == int(crossings[name][i]), name
        for name in ("volume_m3", "mass_kg", "energy_kj", "residual_energy_kj",
                     "passing_height_m", "speed_m_s", "angle_deg", "time_s"):
            assert feature[name] == pytest.approx(float(crossings[name][i])), name
    assert [f["outcome"] for f in features] == ["stopped", "crossed", "passed_over"]


def test_crossing_features_into_a_layer_and_the_style(repo_root):
    barriers = two_lines()
    crossings = hand_crossings(8)
    crossings["outcome"][:4] = [0, 1, 2, 3]
    layer = QgsVectorLayer("PointZ?crs={}".format(DEM_CRS), "crossings", "memory")
    layer.dataProvider().addAttributes(barrier_io.crossing_fields().toList())
    layer.updateFields()
    ok, _added = layer.dataProvider().addFeatures(
        list(barrier_io.crossing_features(crossings, barriers, 1, layer.fields())))
    assert ok and layer.featureCount() == 8
    message, ok = layer.loadNamedStyle(str(repo_root / "resources" / "styles"
                                           / "barrier_crossings.qml"))
    assert ok, message
    renderer = layer.renderer()
    assert renderer.type() == "categorizedSymbol" and renderer.classAttribute() == "outcome"
    values = [c.value() for c in renderer.categories()]
    assert sorted(values) == sorted(OUTCOME_NAMES)
    colours = {c.symbol().color().name() for c in renderer.categories()}
    assert len(colours) == len(OUTCOME_NAMES)


def test_crossing_columns_with_the_runs_of_the_crossings():
    barriers = two_lines()
    crossings = hand_crossings(4)
    crossings["run"] = np.array([1, 1, 2, 2])
    columns = barrier_io.crossing_columns(crossings, barriers, None)
    names = [name for name, _kind in barrier_io.CROSSING_POINT_FIELDS]
    assert len(columns) == len(names)
    assert columns[names.index("run")] == [1, 1, 2, 2]
    assert all(isinstance(v, int) for v in columns[names.index("block_id")])


def test_no_crossings_give_no_features():
    barriers = two_lines()
    empty = {key: np.empty(0) for key in CROSSING_FIELDS}
    assert list(barrier_io.crossing_features(empty, barriers, 1)) == []
    assert list(barrier_io.crossing_features({}, barriers, 1)) == []
    assert list(barrier_io.crossing_features(None, barriers, 1)) == []


# --- summary table ------------------------------------------------------------------------------

def test_summary_features(qgis_app):
    barriers = two_lines()
    crossings = hand_crossings(6)
    crossings["run"] = np.array([1, 1, 1, 2, 2, 2])
    rows = summary_rows(crossings, barriers, runs=[1, 2])
    fields = barrier_io.summary_fields()
    assert fields.names() == [
        "line_id", "line_name", "kind", "run", "capacity_kj", "height_m", "reaching",
        "stopped", "broke_through", "passed_over", "crossed", "fragments", "energy_p50",
        "energy_p95", "energy_p99", "energy_max", "height_p50", "height_p95", "height_p99",
        "height_max"]
    features = list(barrier_io.summary_features(rows, fields))
    assert len(features) == 3 * 3          # 3 lines x (2 runs + all runs)
    assert all(not f.hasGeometry() for f in features)
    by_key = {(f["line_id"], f["run"]): f for f in features}
    net = by_key[(0, 0)]
    at = crossings["line"] == 0
    assert net["line_name"] == "net A" and net["kind"] == "barrier"
    assert (net["capacity_kj"], net["height_m"]) == (500.0, 4.0)
    assert net["reaching"] == int(at.sum())
    assert net["stopped"] + net["broke_through"] + net["passed_over"] == net["reaching"]
    assert net["fragments"] == int(np.sum(crossings["generation"][at] > 0))
    assert net["energy_max"] == pytest.approx(crossings["energy_kj"][at].max())
    assert net["height_p50"] == pytest.approx(np.percentile(
        crossings["passing_height_m"][at], 50))
    road = by_key[(1, 2)]
    assert road["kind"] == "evaluation" and road["line_name"] == ""
    assert is_null(road["capacity_kj"]) and is_null(road["height_m"])
    assert road["crossed"] == road["reaching"] == int(np.sum(
        (crossings["line"] == 1) & (crossings["run"] == 2)))
    far = by_key[(2, 1)]            # nobody reached it: counts 0, statistics NULL
    assert far["reaching"] == 0 and far["capacity_kj"] == 1000.0
    for name in ("energy_p50", "energy_p95", "energy_p99", "energy_max", "height_p50",
                 "height_max"):
        assert is_null(far[name]), name


# --- design report ------------------------------------------------------------------------------

def test_exceeded_values():
    values = np.arange(1.0, 101.0)          # 100 values: P(X >= v) = (101 - v) / 100
    expected = [51.0, 81.0, 91.0, 96.0, 100.0]
    assert barrier_io.exceeded_values(values, (50, 20, 10, 5, 1)) == expected
    # 10 values cannot say what 5 % or 1 % of the pieces exceed
    expected = [5.0, 9.0, None, None]
    assert barrier_io.exceeded_values(np.arange(10.0), (50, 10, 5, 1)) == expected
    assert barrier_io.exceeded_values([], (50,)) == [None]


def test_design_report(tmp_path):
    barriers = two_lines()
    crossings = hand_crossings(30)
    crossings["run"] = np.repeat([1, 2], 15)
    rows = summary_rows(crossings, barriers, runs=[1, 2])
    path = tmp_path / "report" / "design.html"
    images = barrier_io.write_design_report(str(path), crossings, barriers, rows,
                                            title="Design of the nets")
    assert path.is_file()
    # one figure per line reached (lines 0 and 1; line 2 was reached by nobody)
    assert len(images) == 2
    folder = tmp_path / "report" / "design_files"
    assert sorted(p.name for p in folder.iterdir()) == ["figure_01.png", "figure_02.png"]
    for image in images:
        with open(image, "rb") as handle:
            assert handle.read(8) == b"\x89PNG\r\n\x1a\n"
    text = path.read_text(encoding="utf-8")
    assert "Design of the nets" in text
    assert "Line 0: net A (barrier, capacity 500 kJ, height 4 m)" in text
    assert "Line 1: EVALUATION_LINES feature 2 (evaluation line)" in text
    assert "Line 2: far (barrier, capacity 1000 kJ, height 5 m)" in text
    assert "No piece reached this line in any of the 2 runs" in text
    at = crossings["line"] == 0
    fragments = int(np.sum(crossings["generation"][at] > 0))
    assert "{} crossing(s) (all 2 runs pooled); {} of them ({:.1f} %) by fragments".format(
        int(at.sum()), fragments, 100.0 * fragments / at.sum()) in text
    assert "exceeded with probability" in text
    assert text.count('src="design_files/figure_') == 2
    # the 50 % energy of line 0 over all pieces, as exceeded_values reads it
    e50 = barrier_io.exceeded_values(crossings["energy_kj"][at], (50,))[0]
    assert "{:.4g}".format(e50) in text
    assert not [p for p in (tmp_path / "report").iterdir() if p.name.startswith(".")]


def test_design_report_without_any_crossing(tmp_path):
    barriers = two_lines()
    for crossings in (None, {key: np.empty(0) for key in CROSSING_FIELDS}):
        rows = summary_rows(crossings or {key: np.empty(0) for key in CROSSING_FIELDS},
                            barriers)
        path = tmp_path / "empty.html"
        images = barrier_io.write_design_report(str(path), crossings, barriers, rows)
        assert images == []
        text = path.read_text(encoding="utf-8")
        assert len(re.findall("No piece reached this line", text)) == 3
        assert (tmp_path / "empty_files").is_dir()


def test_design_report_of_fragments_only_and_a_single_crossing(tmp_path):
    barriers = two_lines()
    crossings = hand_crossings(3)
    crossings["generation"] = np.array([1, 2, 1])
    rows = summary_rows(crossings, barriers)
    images = barrier_io.write_design_report(str(tmp_path / "r.html"), crossings, barriers,
                                            rows)
    assert len(images) == 2
    text = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "1 crossing(s); 1 of them (100.0 %) by fragments" in text
