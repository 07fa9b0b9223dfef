"""Bad inputs of every algorithm (issue 9): a message naming the culprit and saying what to do,
raised before any work, and nothing written at any output path; through the registry (which
calls checkParameterValues first, as the dialog does) and through qgis_process (non-zero exit,
message on stderr).

The whole matrix, and the file each case lives in (E = tests/test_simulate_errors.py,
B = this file, C = tests/test_cancel_and_limits.py, S = tests/test_simulate_algorithm.py):

DEM (simulaterockfall)
    geographic CRS .............................. E test_dem_geographic, E test_qgis_process_errors
    no CRS ...................................... E test_dem_without_crs
    rotated / not north-up geotransform ......... E test_dem_rotated, E test_dem_not_north_up
    all nodata .................................. E test_dem_all_nodata
    nodata under release points ................. E test_release_on_nodata
    nodata hole on the path (warning, status
    nodata, run goes on) ........................ B test_nodata_hole_on_the_path
    nodata along the border (outline: left_dem) . B test_nodata_border_is_the_outline
Coverage raster
    not overlapping the DEM ..................... B test_coverage_not_overlapping
    partly overlapping (default class, warning) . B test_coverage_partly_overlapping
    other CRS ................................... S test_sources_and_coverage_in_other_crs
    other cell size (resampled onto the DEM) .... B test_coverage_resampled_onto_dem_grid
    classes missing from the table .............. E test_coverage_class_missing_from_table,
                                                  E test_default_class_missing_from_table
    non-integer values .......................... B test_coverage_non_integer
    unreadable file ............................. E test_coverage_unreadable
Coverage table CSV (file, line, column)
    non-numeric cell ............................ E test_coverage_table_csv_error
    missing columns ............................. E test_coverage_table_header_error,
                                                  B test_coverage_table_bad (missing rn)
    duplicate classes, rn/rt outside [0, 1],
    negative friction, short row ................ B test_coverage_table_bad
    separated by ';' or tabs, decimal commas .... B test_coverage_table_semicolons_*,
                                                  B test_coverage_table_errors_name_the_separator
Release points
    outside the DEM / on nodata (feature ids) ... E test_release_outside_dem, E ..._on_nodata
    empty layer, null geometry, multipoint ...... E test_sources_empty, ..._null_geometry,
                                                  ..._multipoint
    wrong field types, volume/height/n_blocks
    zero or negative, fractional n_blocks ....... E test_sources_bad_fields,
                                                  B test_sources_more_bad_fields
    negative default height ..................... E test_negative_default_height_is_refused...
    PointZ (Z ignored, said once) ............... B test_pointz_releases_z_is_ignored
IBSD: zero, negative, non-numeric, NULL volumes;
    empty; missing field ........................ E test_ibsd_bad, E test_ibsd_missing_field
IBSD as a one-column .csv/.txt (accepted; bad
    lines named; calibrate, qgis_process) ....... E test_ibsd_one_column_file*,
                                                  E test_qgis_process_ibsd_one_column_file
Parameters out of range (Processing bounds and Params.validate)
    P_br > 1, cone > 180, c = 0, others ......... E test_parameters_out_of_range
    negative threshold, P_br < 0, b <= 0, c < 0,
    cone < 0, density <= 0 ...................... B test_parameters_out_of_range_more,
                                                  B test_qgis_process_refuses_parameters,
                                                  B test_model_validation_names_the_field
    percentages outside (0, 100) ................ E test_density_percentages (simulation),
                                                  B test_density_polygons_bad_inputs
Analysis algorithms (densitypolygons, depositstatistics, fitpowerlaw)
    no / geographic CRS, empty layer, bad fields,
    a table without geometry,
    out-of-range parameters ..................... B test_density_polygons_bad_inputs,
                                                  B test_analysis_on_a_table_without_geometry,
                                                  B test_deposit_statistics_bad_inputs,
                                                  B test_fit_power_law_bad_inputs,
                                                  B test_qgis_process_analysis_errors
Output paths that cannot be written (every algorithm; inputs untouched)
                                                  B test_unwritable_outputs_*
Raster outputs in the format of their extension (.asc, .sdat written so; three bands to a
    single-band format, unknown extension: refused before the run)
                                                  B test_raster_outputs_in_the_format_asked,
                                                  B test_raster_format_refused_before_the_run
Fragments beyond memory (cap, warning, count, peak memory)
                                                  C test_fragment_cap_*
Cancel during the kernel, the density polygons, the writing (every algorithm)
                                                  C test_cancel_*, S test_cancel_leaves_no_output
Safety limits (impacts, path length, time: status limit, never an endless loop)
                                                  C test_safety_limit_*
Trajectories for too many blocks ................ E test_trajectories_limit
"""

import hashlib
import os
import pathlib

import numpy as np
import pytest
from osgeo import gdal, ogr
from qgis.core import QgsCoordinateReferenceSystem, QgsProcessingException, QgsRasterLayer

from rockgis.rockfall.coverage import CoverageTable
from rockgis.rockfall.params import Params

from rockgis_dev import simulate_data as data


def output_files(folder):
    """Files in ``folder`` that an algorithm could have written (anything but our inputs)."""
    return sorted(p for p in os.listdir(str(folder))
                  if p.startswith("out") or p.startswith(".") or p.endswith(".html"))


def assert_fails(run_alg, alg, params, folder, *words):
    with pytest.raises(QgsProcessingException) as info:
        run_alg(alg, params)
    message = str(info.value)
    for word in words:
        assert word in message, (word, message)
    assert output_files(folder) == [], message
    return message


def digest(paths):
    return {p: hashlib.sha256(pathlib.Path(p).read_bytes()).hexdigest() for p in paths}


# --- DEM: nodata on the path -------------------------------------------------------------------

def test_nodata_hole_on_the_path(run_alg, good, tmp_path, feedback):
    """A hole of nodata across the slope below the release points (not touching the DEM's
    border): reported before the run (count, share, where), the pieces that reach it end
    there with status nodata (not left_dem), the others go on, and the run completes."""
    dem = data.dem_array()
    hole_rows = slice(16, 19)                  # 32-38 m south of the top edge
    dem[hole_rows, 20:80] = -9999.0
    good["DEM"] = data.write_raster(tmp_path / "hole.tif", dem, nodata=-9999.0)
    good["N_BLOCKS"] = 20
    res = run_alg("simulaterockfall", good)
    assert res["RELEASED_BLOCKS"] == 60
    warning = [w for w in feedback.warnings if "hole(s) inside the DEM" in w]
    assert len(warning) == 1, feedback.warnings
    assert "180 nodata cell(s)" in warning[0] and "3 % of the DEM" in warning[0], warning
    x_a, y_a = data.X0 + 40.0, data.Y0 - 38.0
    assert "x {:.1f}..{:.1f}, y {:.1f}..{:.1f}".format(
        x_a, x_a + 120.0, y_a, y_a + 6.0) in warning[0], warning
    _names, stops = data.read_features(res["STOP_POINTS"])
    assert len(stops) == 60
    status = [attrs["status"] for _f, _w, attrs in stops]
    assert status.count("nodata") > 0, status
    assert res["NODATA_VOLUME"] == pytest.approx(
        sum(a["volume_m3"] for _f, _w, a in stops if a["status"] == "nodata"))
    assert res["NODATA_VOLUME"] > 0
    assert "entered nodata holes" in feedback.text()
    # nothing stops inside the hole, and the nodata pieces end on its northern side
    for _fid, wkt, attrs in stops:
        x, y = (float(v) for v in wkt.split("(")[1].split()[:2])
        row, col = int((data.Y0 - y) // data.CELL), int((x - data.X0) // data.CELL)
        if attrs["status"] == "stopped":
            assert dem[row, col] != -9999.0, (x, y)
        if attrs["status"] == "nodata":
            assert row < 17, (x, y)


def test_nodata_border_is_the_outline(run_alg, good, tmp_path, feedback):
    """Nodata along the DEM's border (an irregular outline, reaching in from the southern
    edge): no hole warning, and pieces that reach it end with status left_dem, as before."""
    dem = data.dem_array()
    dem[16:, 20:80] = -9999.0                  # open to the southern edge
    dem[:, :3] = -9999.0
    good["DEM"] = data.write_raster(tmp_path / "outline.tif", dem, nodata=-9999.0)
    good["N_BLOCKS"] = 20
    res = run_alg("simulaterockfall", good)
    assert not [w for w in feedback.warnings if "hole" in w], feedback.warnings
    _names, stops = data.read_features(res["STOP_POINTS"])
    status = [attrs["status"] for _f, _w, attrs in stops]
    assert "nodata" not in status and status.count("left_dem") > 0, status
    assert res["NODATA_VOLUME"] == 0.0 and res["LEFT_DEM_VOLUME"] > 0


# --- coverage raster ----------------------------------------------------------------------------

def test_coverage_not_overlapping(run_alg, good, tmp_path):
    arr = np.full((10, 10), 2, np.uint8)
    good["COVERAGE"] = data.write_raster(
        tmp_path / "far.tif", arr, geotransform=(data.X0 + 5000.0, 5.0, 0, data.Y0, 0, -5.0),
        dtype=gdal.GDT_Byte)
    assert_fails(run_alg, "simulaterockfall", good, tmp_path, "COVERAGE", "does not overlap",
                 "EPSG:25831", "leave COVERAGE empty")


def test_coverage_partly_overlapping(run_alg, good, tmp_path, feedback):
    """The site's coverage misses the DEM's southern rows: those cells get DEFAULT_CLASS and
    a warning gives their share."""
    good["COVERAGE"] = data.write_coverage(tmp_path)
    run_alg("simulaterockfall", good)
    # coverage from Y0 + 5 down 22 cells of 5 m; DEM cell centres at Y0 - 1 - 2 k
    # (the centre of row 52 lies on the coverage's edge, and GDAL counts it outside)
    outside_rows = sum(1 for k in range(data.ROWS)
                       if data.Y0 - 1.0 - 2.0 * k <= data.Y0 - 105.0)
    share = 100.0 * outside_rows / data.ROWS
    text = "\n".join(feedback.warnings)
    assert "COVERAGE: {:.2f} %".format(share) in text, text
    assert "({} of {})".format(outside_rows * data.COLS, data.ROWS * data.COLS) in text
    assert "DEFAULT_CLASS 2" in text


def test_coverage_resampled_onto_dem_grid(tmp_path, registry, feedback):
    """5 m cells onto the 2 m DEM grid, nearest neighbour: every DEM cell takes the class of
    the coverage cell its centre lies in; uncovered cells are NaN (default class later)."""
    from rockgis.rockgis_plugin import simulation_io as sio

    grid = sio.read_dem(QgsRasterLayer(data.write_dem(tmp_path), "dem"))
    cov = QgsRasterLayer(data.write_coverage(tmp_path, classes=(3, 1)), "cov")
    classes = sio.prepare_coverage(cov, grid, CoverageTable.default(), 2, feedback)
    centre_y = data.Y0 - 1.0 - 2.0 * np.arange(data.ROWS)
    expected = np.where(centre_y > data.Y0 + 5.0 - 40.0, 3.0,
                        np.where(centre_y > data.Y0 - 105.0, 1.0, np.nan))
    # rows whose centres lie exactly on an edge of the coverage cells may go either way
    edge = np.isin(centre_y, [data.Y0 + 5.0 - 40.0, data.Y0 - 105.0])
    np.testing.assert_array_equal(classes[~edge],
                                  np.repeat(expected[~edge, None], data.COLS, axis=1))


def test_coverage_non_integer(run_alg, good, tmp_path):
    arr = np.full((60, 100), 2.0, np.float32)
    arr[10:20, 10:20] = 2.5
    good["COVERAGE"] = data.write_raster(tmp_path / "float.tif", arr)
    assert_fails(run_alg, "simulaterockfall", good, tmp_path, "COVERAGE", "integers", "2.5")


@pytest.mark.parametrize("text, words", [
    ("class,name,rn,rt,friction\n1,forest,0.2,0.4,0.6\n1,talus,0.3,0.5,0.5\n",
     ["line 3", "'class'", "class 1 already defined on line 2"]),
    ("class,name,rn,rt,friction\n1,forest,1.2,0.4,0.6\n",
     ["line 2", "'rn'", "outside [0, 1]"]),
    ("class,name,rn,rt,friction\n1,forest,0.2,0.4,0.6\n2,talus,0.3,-0.1,0.5\n",
     ["line 3", "'rt'", "outside [0, 1]"]),
    ("class,name,rn,rt,friction\n1,forest,0.2,0.4,-1\n",
     ["line 2", "'friction'", ">= 0"]),
    ("class,name,rt,friction\n1,forest,0.4,0.6\n", ["line 1", "missing column(s) rn"]),
    ("class,name,rn,rt,friction\n1,forest,0.2\n", ["line 2", "expected 5 columns, found 3"]),
])
def test_coverage_table_bad(run_alg, good, tmp_path, text, words):
    csv = tmp_path / "table.csv"
    csv.write_text(text)
    good["COVERAGE_TABLE"] = str(csv)
    assert_fails(run_alg, "simulaterockfall", good, tmp_path, "COVERAGE_TABLE", str(csv), *words)


@pytest.mark.parametrize("text", [
    "class;name;rn;rt;friction\n1;forest;0,2;0,4;0,45\n2;talus;0,37;0,5;\n",
    "Class;Name;RN;RT\r\n1;forest;0.2;0.4\r\n2;talus;0.37;0.5\r\n",
    "class\tname\trn\trt\tfriction\n1\tforest\t0,2\t0,4\t0,45\n2\ttalus\t0,37\t0,5\t\n",
])
def test_coverage_table_semicolons_and_decimal_commas(tmp_path, text):
    path = tmp_path / "table.csv"
    path.write_text(text, encoding="utf-8")
    table = CoverageTable.from_csv(path)
    assert table.codes.tolist() == [1, 2]
    np.testing.assert_allclose(table.rn, [0.2, 0.37])
    np.testing.assert_allclose(table.rt, [0.4, 0.5])
    np.testing.assert_allclose(table.friction, [0.45, 0.40])  # empty: the default of class 2


def test_coverage_table_semicolons_through_the_algorithm(run_alg, good, tmp_path):
    path = tmp_path / "table.csv"
    path.write_text("class;name;rn;rt;friction\n2;talus;0,37;0,5;0,4\n", encoding="utf-8")
    good["COVERAGE_TABLE"] = str(path)
    assert run_alg("simulaterockfall", good)["RELEASED_BLOCKS"] == 6


@pytest.mark.parametrize("text, words", [
    ("class;name;rt\n1;forest;0,4\n",
     ["line 1", "missing column(s) rn", "separated by semicolons"]),
    ("class;name;rn;rt\n1;forest;0,2;zero\n",
     ["line 2", "'rt'", "'zero'", "separated by semicolons"]),
    ("class,name,rn,rt\n1,forest,0.2,x\n", ["line 2", "'rt'", "separated by commas"]),
])
def test_coverage_table_errors_name_the_separator(run_alg, good, tmp_path, text, words):
    path = tmp_path / "table.csv"
    path.write_text(text)
    good["COVERAGE_TABLE"] = str(path)
    assert_fails(run_alg, "simulaterockfall", good, tmp_path, "COVERAGE_TABLE", str(path),
                 *words)


# --- release points -----------------------------------------------------------------------------

@pytest.mark.parametrize("with_height_field", [False, True])
def test_pointz_releases_z_is_ignored(run_alg, good, tmp_path, feedback, with_height_field):
    """Z of PointZ release points is ignored, said once; the run equals the one in 2-D."""
    RecordingFeedback = type(feedback)
    fields = {"height": (ogr.OFTReal, [15.0, 15.0, 15.0])} if with_height_field else None
    flat = dict(good, SOURCES=data.write_points(tmp_path, "flat.gpkg", fields=fields))
    flat.update(data.outputs(tmp_path, "out_flat"))
    flat_feedback = RecordingFeedback()
    run_alg("simulaterockfall", flat, feedback=flat_feedback)
    assert not [w for w in flat_feedback.warnings if "Z" in w]

    zs = ["POINT Z ({} {} 5000)".format(x, y) for x, y in data.RELEASES]
    with_z = dict(good, SOURCES=data.write_points(tmp_path, "z.gpkg", fields=fields,
                                                  geometry_type=ogr.wkbPoint25D,
                                                  geometries=zs))
    feedback = RecordingFeedback()
    run_alg("simulaterockfall", with_z, feedback=feedback)
    said = [w for w in feedback.warnings if "Z is ignored" in w]
    assert len(said) == 1, feedback.warnings
    assert "SOURCES" in said[0]
    assert ("field 'height'" if with_height_field else "RELEASE_HEIGHT (20 m)") in said[0]
    assert (data.read_features(with_z["STOP_POINTS"])
            == data.read_features(flat["STOP_POINTS"]))


@pytest.mark.parametrize("field, ftype, values, words", [
    ("volume", ogr.OFTReal, [1.0, 2.0, -2.0], ["SOURCES", "'volume'", "> 0", "feature(s) 3",
                                               "-2"]),
    ("n_blocks", ogr.OFTInteger, [2, -1, 2], ["SOURCES", "'n_blocks'", "at least 1",
                                              "feature(s) 2"]),
    ("height", ogr.OFTString, ["1", "2", "high"], ["SOURCES", "'height'", "feature 3",
                                                   "not a number"]),
    ("source_id", ogr.OFTReal, [1.0, 2.5, 3.0], ["SOURCES", "'source_id'", "feature 2",
                                                 "whole number"]),
])
def test_sources_more_bad_fields(run_alg, good, tmp_path, field, ftype, values, words):
    good["SOURCES"] = data.write_points(tmp_path, "fields.gpkg", fields={field: (ftype, values)})
    assert_fails(run_alg, "simulaterockfall", good, tmp_path, *words)


# --- parameters ---------------------------------------------------------------------------------

OUT_OF_RANGE = [
    ("ENERGY_THRESHOLD", -1.0), ("SURVIVAL_PROBABILITY", -0.1), ("POWER_LAW_B", 0.0),
    ("POWER_LAW_B", -1.0), ("POWER_LAW_C", -0.02), ("CONE_ANGLE", -5.0),
    ("ROCK_DENSITY", 0.0), ("ROCK_DENSITY", -2700.0), ("BLOCK_VOLUME", 0.0),
    ("N_BLOCKS", 0),
]


@pytest.mark.parametrize("key, value", OUT_OF_RANGE)
def test_parameters_out_of_range_more(run_alg, registry, processing_context, good, tmp_path,
                                      key, value):
    good[key] = value
    assert_fails(run_alg, "simulaterockfall", good, tmp_path, key)
    # refused by the parameter definition itself, as the dialog's widgets do
    alg = registry.createAlgorithmById("rockgis:simulaterockfall")
    assert not alg.parameterDefinition(key).checkValueIsAcceptable(value, processing_context)


@pytest.mark.parametrize("field, value", [
    ("energy_threshold_kj", -1.0), ("survival_probability", 1.5),
    ("survival_probability", -0.1), ("power_law_b", 0.0), ("power_law_c", 0.0),
    ("cone_angle_deg", 180.5), ("cone_angle_deg", -1.0), ("rock_density", 0.0),
    ("max_impacts", 0), ("max_path_m", 0.0), ("max_time_s", -1.0),
])
def test_model_validation_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        Params(**{field: value}).validate()


def test_qgis_process_refuses_parameters(qgis_process, good, tmp_path):
    for key, value in (("ENERGY_THRESHOLD", -1), ("POWER_LAW_B", 0), ("ROCK_DENSITY", 0)):
        res = qgis_process.run_raw("simulaterockfall", **dict(good, **{key: value}))
        assert res.returncode != 0, key
        assert key in res.stderr, (key, res.stderr)
    assert output_files(tmp_path) == []


# --- analysis algorithms ------------------------------------------------------------------------

def write_points(path, layer, points, fields=None, epsg=data.EPSG):
    """A point layer ``layer`` in the GeoPackage ``path`` (None geometries allowed)."""
    exists = os.path.exists(path)
    ds = ogr.Open(str(path), 1) if exists else ogr.GetDriverByName("GPKG").CreateDataSource(
        str(path))
    lyr = ds.CreateLayer(layer, data.srs(epsg) if epsg else None,
                         ogr.wkbPoint if points is not None else ogr.wkbNone)
    fields = fields or {}
    for name, (ftype, _v) in fields.items():
        lyr.CreateField(ogr.FieldDefn(name, ftype))
    count = len(points) if points is not None else len(next(iter(fields.values()))[1])
    for i in range(count):
        feature = ogr.Feature(lyr.GetLayerDefn())
        if points is not None and points[i] is not None:
            feature.SetGeometry(ogr.CreateGeometryFromWkt("POINT ({} {})".format(*points[i])))
        for name, (_t, values) in fields.items():
            feature.SetField(name, values[i])
        lyr.CreateFeature(feature)
    ds = None
    return "{}|layername={}".format(path, layer)


def write_shapefile(path, points):
    """A shapefile without .prj: a layer QGIS sees with no CRS at all."""
    ds = ogr.GetDriverByName("ESRI Shapefile").CreateDataSource(str(path))
    lyr = ds.CreateLayer(path.stem, None, ogr.wkbPoint)
    lyr.CreateField(ogr.FieldDefn("volume_m3", ogr.OFTReal))
    for p in points:
        feature = ogr.Feature(lyr.GetLayerDefn())
        feature.SetGeometry(ogr.CreateGeometryFromWkt("POINT ({} {})".format(*p)))
        feature.SetField("volume_m3", 1.0)
        lyr.CreateFeature(feature)
    ds = None
    return str(path)


def cloud(n=200, seed=4):
    rng = np.random.default_rng(seed)
    return [tuple(p) for p in rng.normal([data.X0 + 100.0, data.Y0 - 60.0], 10.0, (n, 2))]


@pytest.fixture
def analysis_inputs(tmp_path):
    gpkg = tmp_path / "inputs.gpkg"
    pts = cloud()
    n = len(pts)
    return {
        "gpkg": gpkg,
        "points": write_points(gpkg, "pts", pts, {
            "volume_m3": (ogr.OFTReal, list(np.linspace(0.1, 3.0, n))),
            "text": (ogr.OFTString, ["a"] * (n - 1) + ["x"]),
            "neg": (ogr.OFTReal, [1.0] * (n - 1) + [-1.0])}),
        "geographic": write_points(gpkg, "geo", [(2.0, 42.0), (2.1, 42.1)], epsg=4326),
        "nocrs": write_points(gpkg, "nocrs", pts[:5], epsg=None),
        "nocrs_shp": write_shapefile(tmp_path / "nocrs.shp", pts[:5]),
        "empty": write_points(gpkg, "empty", [], {"volume_m3": (ogr.OFTReal, [])}),
        "release": write_points(gpkg, "release", [(data.X0 + 100.0, data.Y0 - 5.0)]),
        # EPSG:3857 at 42 deg N: metres on the map, 1/1.35 m on the ground
        "mercator": write_points(gpkg, "mercator", [(222640.0 + dx, 5160980.0 + dy)
                                                    for dx, dy in ((0, 0), (50, 20), (90, 70))],
                                 {"volume_m3": (ogr.OFTReal, [1.0, 2.0, 3.0])}, epsg=3857),
        "table": write_points(gpkg, "table", None, {"volume_m3": (ogr.OFTReal, [1.0, 2.0])},
                              epsg=None),
    }


def density_params(inputs, tmp_path, **extra):
    params = {"INPUT": inputs["points"], "CELL_SIZE": 2.0, "BANDWIDTH": 5.0,
              "PERCENTAGES": "50,80", "OUTPUT": str(tmp_path / "out_poly.gpkg")}
    params.update(extra)
    return params


@pytest.mark.parametrize("extra, words", [
    ({"INPUT": "geographic"}, ["INPUT", "geographic CRS", "reproject"]),
    ({"INPUT": "nocrs_shp"}, ["INPUT", "no coordinate reference system", "assign"]),
    # a GeoPackage layer without SRS: QGIS 3.22 reads "Undefined geographic SRS", 3.40 no CRS
    ({"INPUT": "nocrs"}, ["INPUT", "assign", "CRS"]),
    ({"INPUT": "empty"}, ["INPUT", "no points"]),
    ({"INPUT": "mercator"}, ["INPUT", "EPSG:3857", "is 1.35", "UTM zone 31N",
                             "Reproject layer"]),
    ({"WEIGHT_FIELD": "neg"}, ["INPUT", "'neg'", "negative"]),
    ({"PERCENTAGES": "0,50"}, ["PERCENTAGES", "(0, 100]"]),
    ({"PERCENTAGES": "50,abc"}, ["PERCENTAGES", "abc"]),
    ({"PERCENTAGES": ""}, ["PERCENTAGES"]),
    ({"CELL_SIZE": 0.0}, ["CELL_SIZE"]),
    ({"BANDWIDTH": -1.0}, ["BANDWIDTH"]),
])
def test_density_polygons_bad_inputs(run_alg, analysis_inputs, tmp_path, extra, words):
    extra = {k: analysis_inputs.get(v, v) if isinstance(v, str) else v
             for k, v in extra.items()}
    assert_fails(run_alg, "densitypolygons", density_params(analysis_inputs, tmp_path, **extra),
                 tmp_path, *words)


def test_analysis_on_a_table_without_geometry(run_alg, analysis_inputs, tmp_path):
    """A table (no geometry, hence no CRS) is refused for what it is, not for its CRS."""
    table = analysis_inputs["table"]
    for alg, params, key in (
            ("densitypolygons", density_params(analysis_inputs, tmp_path, INPUT=table),
             "INPUT"),
            ("depositstatistics", stats_params(analysis_inputs, tmp_path, STOP_POINTS=table),
             "STOP_POINTS"),
            ("depositstatistics", stats_params(analysis_inputs, tmp_path, INVENTORY=table),
             "INVENTORY")):
        message = assert_fails(run_alg, alg, params, tmp_path, key, "table without geometry",
                               "point layer is needed")
        assert "CRS" not in message and "coordinate reference" not in message, message


def stats_params(inputs, tmp_path, **extra):
    params = {"STOP_POINTS": inputs["points"], "RELEASE": inputs["release"],
              "VOLUME_FIELD": "volume_m3", "REPORT": str(tmp_path / "out_report.html")}
    for key in ("COG", "RUNOUT_HISTOGRAM", "VOLUME_DISTRIBUTION", "CROSSINGS", "SUMMARY"):
        params[key] = str(tmp_path / "out_{}.gpkg".format(key.lower()))
    params.update(extra)
    return params


@pytest.mark.parametrize("extra, words", [
    ({"STOP_POINTS": "nocrs_shp"}, ["STOP_POINTS", "no coordinate reference system"]),
    ({"STOP_POINTS": "nocrs"}, ["STOP_POINTS", "assign", "CRS"]),
    ({"STOP_POINTS": "empty"}, ["STOP_POINTS", "no points"]),
    ({"STOP_POINTS": "mercator"}, ["STOP_POINTS", "EPSG:3857", "is 1.35", "Reproject the layer"]),
    ({"VOLUME_FIELD": "neg"}, ["STOP_POINTS", "'neg'", "negative"]),
    ({"VOLUME_FIELD": "text"}, ["STOP_POINTS", "'text'", "not a number", "fill in"]),
    ({"EXTENT_PERCENT": 0.0}, ["EXTENT_PERCENT"]),
    ({"EXTENT_PERCENT": 150.0}, ["EXTENT_PERCENT"]),
    ({"RUNOUT_BIN": 0.0}, ["RUNOUT_BIN"]),
    ({"VOLUME_CUT": -1.0}, ["VOLUME_CUT"]),
])
def test_deposit_statistics_bad_inputs(run_alg, analysis_inputs, tmp_path, extra, words):
    extra = {k: analysis_inputs.get(v, v) if isinstance(v, str) else v
             for k, v in extra.items()}
    assert_fails(run_alg, "depositstatistics", stats_params(analysis_inputs, tmp_path, **extra),
                 tmp_path, *words)


def fit_params(table, tmp_path, **extra):
    params = {"INPUT": table, "VOLUME_FIELD": "v", "OUTPUT": str(tmp_path / "out_fit.gpkg"),
              "REPORT": str(tmp_path / "out_fit.html")}
    params.update(extra)
    return params


@pytest.mark.parametrize("values, extra, words", [
    ([1.0, -0.5, 2.0], {}, ["INPUT", "'v'", "<= 0", "positive"]),
    (["1.0", "lots", "2"], {}, ["INPUT", "'v'", "not a number", "lots"]),
    ([], {}, ["INPUT", "no features"]),
    ([0.1, 0.2, 0.4, 0.8], {"MIN_VOLUME": 2.0, "MAX_VOLUME": 1.0},
     ["MIN_VOLUME", "MAX_VOLUME"]),
    ([0.1, 0.2, 0.4, 0.8], {"MIN_VOLUME": -1.0}, ["MIN_VOLUME"]),
])
def test_fit_power_law_bad_inputs(run_alg, tmp_path, values, extra, words):
    ftype = ogr.OFTString if values and isinstance(values[0], str) else ogr.OFTReal
    table = data.write_table(tmp_path, "frag.gpkg", "v", values, ftype)
    assert_fails(run_alg, "fitpowerlaw", fit_params(table, tmp_path, **extra), tmp_path, *words)


def test_qgis_process_analysis_errors(qgis_process, analysis_inputs, tmp_path):
    res = qgis_process.run_raw("densitypolygons", **density_params(
        analysis_inputs, tmp_path, PERCENTAGES="0,50"))
    assert res.returncode != 0 and "PERCENTAGES" in res.stderr, res.stderr
    res = qgis_process.run_raw("depositstatistics", **stats_params(
        analysis_inputs, tmp_path, STOP_POINTS=analysis_inputs["nocrs"]))
    assert res.returncode != 0 and "STOP_POINTS" in res.stderr, res.stderr
    table = data.write_table(tmp_path, "frag.gpkg", "v", [1.0, 0.0])
    res = qgis_process.run_raw("fitpowerlaw", **fit_params(table, tmp_path))
    assert res.returncode != 0 and "'v'" in res.stderr, res.stderr
    assert output_files(tmp_path) == []


# --- output paths that cannot be written ------------------------------------------------------

def unwritable_paths(tmp_path):
    """A path below a regular file (no one can create it, root included) and one in /proc."""
    blocker = tmp_path / "blocker.txt"
    blocker.write_text("a file, not a folder")
    return [str(blocker / "sub" / "out_x"), "/proc/rockgis_out_x"]


@pytest.mark.parametrize("key, ext", [("STOP_POINTS", ".gpkg"), ("REACH_PROBABILITY", ".tif"),
                                      ("DENSITY_POLYGONS", ".gpkg")])
def test_unwritable_outputs_simulation(run_alg, good, tmp_path, key, ext):
    inputs = digest([good["DEM"], good["SOURCES"]])
    for bad in unwritable_paths(tmp_path):
        params = dict(good, **{key: bad + ext})
        message = assert_fails(run_alg, "simulaterockfall", params, tmp_path, key, bad + ext,
                               "choose another output path")
        assert "file, not a folder" in message or "not writable" in message, message
    assert digest([good["DEM"], good["SOURCES"]]) == inputs
    assert not os.path.exists("/proc/rockgis_out_x" + ext)


def test_unwritable_outputs_analysis(run_alg, analysis_inputs, tmp_path):
    gpkg = str(analysis_inputs["gpkg"])
    before = digest([gpkg])
    table = data.write_table(tmp_path, "frag.gpkg", "v", [0.1, 0.2, 0.4, 0.8, 1.6])
    for bad in unwritable_paths(tmp_path):
        assert_fails(run_alg, "densitypolygons", density_params(
            analysis_inputs, tmp_path, OUTPUT=bad + ".gpkg"), tmp_path, "OUTPUT", bad)
        assert_fails(run_alg, "depositstatistics", stats_params(
            analysis_inputs, tmp_path, SUMMARY=bad + ".gpkg"), tmp_path, "SUMMARY", bad)
        assert_fails(run_alg, "depositstatistics", stats_params(
            analysis_inputs, tmp_path, REPORT=bad + ".html"), tmp_path, "REPORT", bad)
        assert_fails(run_alg, "fitpowerlaw", fit_params(table, tmp_path, REPORT=bad + ".html"),
                     tmp_path, "REPORT", bad)
    assert digest([gpkg]) == before


def test_missing_output_folder_for_a_layer(run_alg, good, tmp_path):
    good["STOP_POINTS"] = str(tmp_path / "no_such_folder" / "stops.gpkg")
    assert_fails(run_alg, "simulaterockfall", good, tmp_path, "STOP_POINTS", "does not exist")


def test_qgis_process_unwritable_output(qgis_process, good, tmp_path):
    bad = unwritable_paths(tmp_path)[0] + ".gpkg"
    res = qgis_process.run_raw("simulaterockfall", **dict(good, STOP_POINTS=bad))
    assert res.returncode != 0
    assert "STOP_POINTS" in res.stderr and bad in res.stderr, res.stderr
    assert output_files(tmp_path) == []


# --- raster outputs in the format their extension names ---------------------------------------

def test_raster_outputs_in_the_format_asked(run_alg, good, tmp_path):
    good["PASSAGE_FREQUENCY"] = str(tmp_path / "out_passage.asc")
    good["REACH_PROBABILITY"] = str(tmp_path / "out_reach.sdat")
    results = run_alg("simulaterockfall", good)
    assert results["PASSAGE_FREQUENCY"] == good["PASSAGE_FREQUENCY"]
    passage = gdal.Open(good["PASSAGE_FREQUENCY"])
    assert passage.GetDriver().ShortName == "AAIGrid"
    # (the type GDAL reads an .asc as is its choice: QGIS makes it Float64; the text is ints)
    assert "." not in pathlib.Path(good["PASSAGE_FREQUENCY"]).read_text().split("NODATA")[1]
    assert passage.GetRasterBand(1).GetNoDataValue() == -1
    assert passage.GetRasterBand(1).ReadAsArray().max() > 0  # blocks passed
    reach = gdal.Open(good["REACH_PROBABILITY"])
    assert reach.GetDriver().ShortName == "SAGA"
    assert reach.GetRasterBand(1).GetNoDataValue() == -9999.0
    assert 0 < reach.GetRasterBand(1).ReadAsArray().max() <= 1
    files = set(os.listdir(tmp_path))
    assert {"out_passage.asc", "out_passage.prj", "out_reach.sdat", "out_reach.sgrd",
            "out_reach.prj"} <= files, files
    for ds in (passage, reach):
        assert ds.GetProjection(), "the CRS went into the .prj"
    assert not [f for f in files if f.startswith(".")], files
    # the .tif outputs of the same run are GeoTIFFs as before
    assert gdal.Open(results["KINETIC_ENERGY"]).GetDriver().ShortName == "GTiff"
    assert gdal.Open(results["KINETIC_ENERGY"]).RasterCount == 3


@pytest.mark.parametrize("key, name, words", [
    ("KINETIC_ENERGY", "out_energy.asc", ["3 bands", "Arc/Info ASCII Grid", "GeoTIFF (.tif)"]),
    ("PASSING_HEIGHT", "out_height.sdat", ["3 bands", "SAGA", "GeoTIFF (.tif)"]),
    ("REACH_PROBABILITY", "out_reach.xyz1", ["no raster format", "'.xyz1'", "GeoTIFF (.tif)"]),
    ("PASSAGE_FREQUENCY", "out_passage.png", ["32-bit integers", "Portable Network Graphics"]),
])
def test_raster_format_refused_before_the_run(run_alg, good, tmp_path, feedback, key, name,
                                              words):
    good[key] = str(tmp_path / name)
    assert_fails(run_alg, "simulaterockfall", good, tmp_path, key, str(tmp_path / name),
                 *words)
    assert "Run 1/1" not in feedback.text()  # refused before the simulation


def test_cancelled_outputs_take_their_side_files(tmp_path):
    """remove_outputs (a cancelled run) deletes the .prj / .sgrd a raster was written with."""
    from rockgis.rockgis_plugin.outputs import remove_outputs
    from rockgis.rockgis_plugin.raster_io import RasterGrid, write_raster

    grid = RasterGrid(np.ones((3, 4)), (400000.0, 10.0, 0.0, 4700030.0, 0.0, -10.0),
                      crs_wkt=QgsCoordinateReferenceSystem("EPSG:25831").toWkt())
    written = [write_raster(tmp_path / "out_a.asc", [np.ones((3, 4))], ["a"], grid),
               write_raster(tmp_path / "out_b.sdat", [np.ones((3, 4))], ["b"], grid)]
    assert len(os.listdir(tmp_path)) >= 5
    remove_outputs(written)
    assert os.listdir(tmp_path) == []
