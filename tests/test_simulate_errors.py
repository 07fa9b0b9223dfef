"""Bad inputs of rockgis:simulaterockfall: a QgsProcessingException naming the culprit, raised
before any work, and nothing written at the output paths."""

import os

import numpy as np
import pytest
from osgeo import gdal, ogr
from qgis.core import QgsProcessingException

from rockgis_dev import simulate_data as data


def assert_fails(run_alg, params, *words):
    with pytest.raises(QgsProcessingException) as info:
        run_alg("simulaterockfall", params)
    message = str(info.value)
    for word in words:
        assert word in message, (word, message)
    for key, path in data.outputs(os.path.dirname(params["STOP_POINTS"])).items():
        assert not os.path.exists(path), (key, message)
    return message


# --- DEM -----------------------------------------------------------------------------------

def test_dem_geographic(run_alg, good, tmp_path):
    good["DEM"] = data.write_raster(tmp_path / "geo.tif", data.dem_array(),
                                    geotransform=(1.0, 0.0001, 0, 42.0, 0, -0.0001), epsg=4326)
    assert_fails(run_alg, good, "DEM", "geographic", "reproject the DEM to a projected CRS")


def test_dem_web_mercator(run_alg, good, tmp_path):
    """EPSG:3857 has metres as units, but at 42 deg N a map metre is 1/1.35 m on the ground:
    refused with the factor, and the UTM zone to reproject to."""
    import math
    x = 6378137.0 * math.radians(2.0)
    y = 6378137.0 * math.log(math.tan(math.pi / 4 + math.radians(42.0) / 2))
    good["DEM"] = data.write_raster(tmp_path / "mercator.tif", data.dem_array(),
                                    geotransform=(x, 2.0, 0, y + 120.0, 0, -2.0), epsg=3857)
    message = assert_fails(run_alg, good, "DEM is in EPSG:3857", "Pseudo-Mercator",
                           "lat 42.0", "is 1.35", "off by that factor", "1 % is refused",
                           "EPSG:32631 (WGS 84 / UTM zone 31N)", "Reproject the DEM")
    assert "0.74" in message, message


def test_map_scale_of_projected_crs_is_true():
    from qgis.core import QgsCoordinateReferenceSystem, QgsRectangle
    from rockgis.rockgis_plugin.crs_scale import map_scale

    factor, (lon, lat) = map_scale(QgsCoordinateReferenceSystem("EPSG:25831"),
                                   QgsRectangle(data.X0, data.Y0 - 120.0, data.X0 + 200.0,
                                                data.Y0))
    assert 1.0 <= factor < 1.001 and 1.0 < lon < 2.0 and 42.0 < lat < 43.0


def test_dem_without_crs(run_alg, good, tmp_path):
    good["DEM"] = data.write_raster(tmp_path / "nocrs.tif", data.dem_array(), epsg=None)
    message = assert_fails(run_alg, good, "DEM", "no coordinate reference system",
                           "assign the DEM its CRS")
    assert "reproject" not in message, message  # nothing to reproject from


def test_dem_rotated(run_alg, good, tmp_path):
    good["DEM"] = data.write_raster(
        tmp_path / "rot.tif", data.dem_array(),
        geotransform=(data.X0, data.CELL, 0.3, data.Y0, 0.3, -data.CELL))
    assert_fails(run_alg, good, "DEM", "rotated")


def test_dem_not_north_up(run_alg, good, tmp_path):
    good["DEM"] = data.write_raster(
        tmp_path / "south.tif", data.dem_array(),
        geotransform=(data.X0, data.CELL, 0.0, data.Y0 - 120.0, 0.0, data.CELL))
    assert_fails(run_alg, good, "DEM", "north-up")


def test_dem_all_nodata(run_alg, good, tmp_path):
    good["DEM"] = data.write_raster(tmp_path / "empty.tif",
                                    np.full((data.ROWS, data.COLS), -9999.0, np.float32),
                                    nodata=-9999.0)
    assert_fails(run_alg, good, "DEM", "nodata")


# --- release points -------------------------------------------------------------------------

def test_release_outside_dem(run_alg, good, tmp_path):
    pts = data.RELEASES + [(data.X0 - 50.0, data.Y0 - 10.0), (data.X0 + 500.0, data.Y0)]
    good["SOURCES"] = data.write_points(tmp_path, "out.gpkg", points=pts)
    assert_fails(run_alg, good, "SOURCES", "feature(s) 4, 5", "outside the DEM")


def test_release_on_nodata(run_alg, good, tmp_path):
    dem = data.dem_array()
    row, col = int(9.0 / data.CELL), int(100.0 / data.CELL)
    dem[row - 1:row + 2, col - 1:col + 2] = -9999.0
    good["DEM"] = data.write_raster(tmp_path / "holes.tif", dem, nodata=-9999.0)
    assert_fails(run_alg, good, "SOURCES", "feature(s) 2", "nodata")


def test_sources_empty(run_alg, good, tmp_path):
    good["SOURCES"] = data.write_points(tmp_path, "none.gpkg", geometries=[])
    assert_fails(run_alg, good, "SOURCES", "no release points")


def test_sources_null_geometry(run_alg, good, tmp_path):
    geoms = ["POINT ({} {})".format(*data.RELEASES[0]), None]
    good["SOURCES"] = data.write_points(tmp_path, "null.gpkg", geometries=geoms)
    assert_fails(run_alg, good, "SOURCES", "feature(s) 2", "no geometry")


def test_sources_multipoint(run_alg, good, tmp_path):
    (x1, y1), (x2, y2), _ = data.RELEASES
    geoms = ["MULTIPOINT (({} {}))".format(x1, y1),
             "MULTIPOINT (({} {}), ({} {}))".format(x1, y1, x2, y2)]
    good["SOURCES"] = data.write_points(tmp_path, "multi.gpkg", geometries=geoms,
                                        geometry_type=ogr.wkbMultiPoint)
    assert_fails(run_alg, good, "SOURCES", "feature(s) 2", "multipoint")


@pytest.mark.parametrize("field, ftype, values, words", [
    ("volume", ogr.OFTString, ["1", "big", "2"], ["SOURCES", "'volume'", "feature 2",
                                                  "not a number"]),
    ("Volume", ogr.OFTReal, [1.0, 0.0, 2.0], ["SOURCES", "'Volume'", "> 0", "feature(s) 2"]),
    ("HEIGHT", ogr.OFTReal, [1.0, 2.0, -3.0], ["SOURCES", "'HEIGHT'", ">= 0", "feature(s) 3"]),
    ("n_blocks", ogr.OFTInteger, [0, 2, 2], ["SOURCES", "'n_blocks'", "at least 1",
                                             "feature(s) 1"]),
    ("n_blocks", ogr.OFTReal, [1.5, 2, 2], ["SOURCES", "'n_blocks'", "whole number",
                                            "feature 1"]),
    ("vx", ogr.OFTDate, ["2020-01-01"] * 3, ["SOURCES", "'vx'", "numeric"]),
])
def test_sources_bad_fields(run_alg, good, tmp_path, field, ftype, values, words):
    good["SOURCES"] = data.write_points(tmp_path, "fields.gpkg", fields={field: (ftype, values)})
    assert_fails(run_alg, good, *words)


def test_negative_default_height_is_refused_by_bounds(run_alg, good):
    good["RELEASE_HEIGHT"] = -1.0
    assert_fails(run_alg, good, "RELEASE_HEIGHT")


# --- IBSD -----------------------------------------------------------------------------------

@pytest.mark.parametrize("values, ftype, words", [
    ([], ogr.OFTReal, ["IBSD", "no blocks", "empty"]),
    ([1.0, 0.0, 2.0], ogr.OFTReal, ["IBSD", "> 0", "feature(s) 2"]),
    ([1.0, 2.0, -4.0], ogr.OFTReal, ["IBSD", "> 0", "feature(s) 3", "-4"]),
    (["1.0", "two", "3"], ogr.OFTString, ["IBSD", "'volume'", "feature 2", "not a number"]),
    ([1.0, None], ogr.OFTReal, ["IBSD", "NULL", "feature(s) 2"]),
])
def test_ibsd_bad(run_alg, good, tmp_path, values, ftype, words):
    good["IBSD"] = data.write_table(tmp_path, "ibsd.gpkg", "volume", values, ftype)
    assert_fails(run_alg, good, *words)


def test_ibsd_missing_field(run_alg, good, tmp_path):
    good["IBSD"] = data.write_table(tmp_path, "ibsd.gpkg", "size", [1.0])
    good["IBSD_FIELD"] = "volume"
    assert_fails(run_alg, good, "IBSD", "no field 'volume'", "size")


# --- IBSD as a one-column text file (GDAL's CSV reader needs two columns) ---------------------

IBSD_VOLUMES = [0.5, 1.5, 2.0, 0.25, 3.0]


def stop_volumes(path):
    return sorted(round(f[2]["volume_m3"], 9) for f in data.read_features(path))


@pytest.mark.parametrize("name, text", [
    ("ibsd.csv", "volume\n0.5\n1.5\n2\n0.25\n3\n"),
    ("ibsd.csv", "Size (m3)\r\n0.5\r\n1.5\r\n\r\n2.0\r\n0.25\r\n3\r\n"),
    ("blocks.txt", "0.5\n1.5\n2\n0.25\n3\n"),
    ("blocks.txt", "\"volume\"\n0,5\n1,5\n2\n0,25\n3\n"),
])
def test_ibsd_one_column_file(run_alg, good, tmp_path, feedback, name, text):
    """The one-column file gives the run of the same volumes given as a table."""
    table = dict(good, IBSD=data.write_table(tmp_path, "ibsd.gpkg", "volume", IBSD_VOLUMES))
    table.update(data.outputs(tmp_path, "table"))
    expected = run_alg("simulaterockfall", table)
    path = tmp_path / name
    path.write_bytes(text.encode("utf-8"))
    good["IBSD"] = str(path)
    results = run_alg("simulaterockfall", good)
    assert results["RELEASED_BLOCKS"] == 5
    assert results["RELEASED_VOLUME"] == pytest.approx(sum(IBSD_VOLUMES))
    assert results["DEPOSITED_VOLUME"] == pytest.approx(expected["DEPOSITED_VOLUME"])
    assert (data.read_features(results["STOP_POINTS"])
            == data.read_features(expected["STOP_POINTS"]))
    assert "5 block volume(s) read from the one-column file" in feedback.text()


@pytest.mark.parametrize("text, words", [
    ("volume\n1\nabc\n2\n", ["IBSD", "line 3", "'abc'", "not a number"]),
    ("1\n0\n2\n-3\n", ["IBSD", "> 0", "line(s) 2, 4", "0"]),
    ("volume\n1\ninf\n", ["IBSD", "line 3", "not a finite number"]),
    ("volume\n\n", ["IBSD", "no blocks", "empty"]),
    ("", ["IBSD", "no blocks"]),
])
def test_ibsd_one_column_file_bad(run_alg, good, tmp_path, text, words):
    path = tmp_path / "ibsd.csv"
    path.write_text(text)
    good["IBSD"] = str(path)
    message = assert_fails(run_alg, good, str(path), *words)
    assert "not found" not in message and "Could not load" not in message, message


def test_ibsd_one_column_file_in_calibrate(registry, processing_context, good, tmp_path):
    """calibrate takes the IBSD parameter too: its check accepts the file, and names a bad
    line."""
    alg = registry.createAlgorithmById("rockgis:calibrate")
    params = {k: v for k, v in good.items() if alg.parameterDefinition(k) is not None}
    params.update(INVENTORY=good["SOURCES"], SWEEP="ROCK_DENSITY=2600,2700",
                  TABLE=str(tmp_path / "out_table.gpkg"),
                  REPORT=str(tmp_path / "out_report.html"))
    path = tmp_path / "ibsd.csv"
    path.write_text("volume\n1.0\n2.0\n")
    ok, message = alg.checkParameterValues(dict(params, IBSD=str(path)), processing_context)
    assert ok, message
    path.write_text("volume\n1.0\nlarge\n")
    ok, message = alg.checkParameterValues(dict(params, IBSD=str(path)), processing_context)
    assert not ok and "line 3" in message and "'large'" in message, message


def test_qgis_process_ibsd_one_column_file(qgis_process, good, tmp_path):
    path = tmp_path / "ibsd.csv"
    path.write_text("volume\n0.5\n1.5\n2\n")
    doc = qgis_process.run("simulaterockfall", **dict(good, IBSD=str(path)))
    assert doc["results"]["RELEASED_BLOCKS"] == 3
    assert doc["results"]["RELEASED_VOLUME"] == pytest.approx(4.0)
    path.write_text("volume\n0.5\n-1.5\n")
    res = qgis_process.run_raw("simulaterockfall", **dict(good, IBSD=str(path)))
    assert res.returncode != 0
    assert "line(s) 3" in res.stderr and "> 0" in res.stderr, res.stderr


# --- coverage -------------------------------------------------------------------------------

def test_coverage_class_missing_from_table(run_alg, good, tmp_path):
    good["COVERAGE"] = data.write_coverage(tmp_path, classes=(7, 2))
    assert_fails(run_alg, good, "COVERAGE", "class(es) 7", "not in the coverage table")


def test_default_class_missing_from_table(run_alg, good):
    good["DEFAULT_CLASS"] = 9
    assert_fails(run_alg, good, "DEFAULT_CLASS", "9")


def test_coverage_table_csv_error(run_alg, good, tmp_path):
    csv = tmp_path / "table.csv"
    csv.write_text("class,name,rn,rt,friction\n1,forest,0.2,0.4,0.6\n2,talus,zero,0.5,0.5\n")
    good["COVERAGE_TABLE"] = str(csv)
    assert_fails(run_alg, good, "COVERAGE_TABLE", str(csv), "line 3", "'rn'", "zero")


def test_coverage_table_header_error(run_alg, good, tmp_path):
    csv = tmp_path / "table.csv"
    csv.write_text("code,name,rn,rt\n1,forest,0.2,0.4\n")
    good["COVERAGE_TABLE"] = str(csv)
    assert_fails(run_alg, good, "COVERAGE_TABLE", "line 1", "class")


def test_coverage_unreadable(run_alg, good, tmp_path):
    bad = tmp_path / "cov.tif"
    bad.write_text("not a raster")
    good["COVERAGE"] = str(bad)
    with pytest.raises(QgsProcessingException) as info:
        run_alg("simulaterockfall", good)
    assert "COVERAGE" in str(info.value)


# --- parameters -----------------------------------------------------------------------------

@pytest.mark.parametrize("key, value", [
    ("SURVIVAL_PROBABILITY", 1.5), ("CONE_ANGLE", 200.0), ("RESTITUTION_VARIATION", 1.0),
    ("BREAKAGE_ENERGY_LOSS", -0.1), ("POWER_LAW_C", 0.0), ("REPETITIONS", 0),
    ("STOP_VELOCITY", 0.0), ("MAX_FRAGMENTS", 0),
])
def test_parameters_out_of_range(run_alg, good, key, value):
    good[key] = value
    assert_fails(run_alg, good, key)


@pytest.mark.parametrize("text, words", [
    ("50,abc", ["DENSITY_PERCENTAGES", "abc"]),
    ("0,50", ["DENSITY_PERCENTAGES", "between 0 and 100", "0"]),
    # one rule for every density polygon of RockGIS, (0, 100] (rockgis_plugin.density
    # .parse_percentages): 100 is allowed (the region of every stop), above 100 is not
    ("50,100.5", ["DENSITY_PERCENTAGES", "100.5", "(0, 100]"]),
    ("", ["DENSITY_PERCENTAGES"]),
])
def test_density_percentages(run_alg, good, text, words):
    good["DENSITY_PERCENTAGES"] = text
    assert_fails(run_alg, good, *words)


def test_trajectories_limit(run_alg, good, tmp_path):
    good["N_BLOCKS"] = 400       # 3 x 400 > 1000
    good["TRAJECTORIES"] = str(tmp_path / "traj.gpkg")
    assert_fails(run_alg, good, "TRAJECTORIES", "1000", "1200")
    assert not os.path.exists(tmp_path / "traj.gpkg")


# --- through qgis_process ---------------------------------------------------------------------

def test_qgis_process_errors(qgis_process, good, tmp_path):
    geo = data.write_raster(tmp_path / "geo.tif", data.dem_array(),
                            geotransform=(1.0, 0.0001, 0, 42.0, 0, -0.0001), epsg=4326)
    res = qgis_process.run_raw("simulaterockfall", **dict(good, DEM=geo))
    assert res.returncode != 0
    assert "reproject the DEM to a projected CRS" in res.stderr
    pts = data.write_points(tmp_path, "out.gpkg", points=[(data.X0 - 50.0, data.Y0 - 10.0)])
    res = qgis_process.run_raw("simulaterockfall", **dict(good, SOURCES=pts))
    assert res.returncode != 0
    assert "SOURCES" in res.stderr and "outside the DEM" in res.stderr
    res = qgis_process.run_raw("simulaterockfall", **dict(good, DENSITY_PERCENTAGES="50,120"))
    assert res.returncode != 0
    assert "DENSITY_PERCENTAGES" in res.stderr
    for key, path in data.outputs(tmp_path).items():
        assert not os.path.exists(path), key
    assert gdal.Open(geo) is not None
