"""rockgis:sourceareas: release points from the steep cells of a DEM."""
import math
import os

import numpy as np
import pytest
from osgeo import gdal, ogr, osr
from qgis.core import QgsProcessingException

from rockgis_dev import simulate_data as data

CELL = 2.0
ROWS, COLS = 60, 50
#: Rows of the 60-degree band: the segments between rows 20 and 39 fall at 60 degrees, so
#: the cells 21..38 have both neighbours on the band (Horn's slope 60 degrees); rows 20 and 39
#: average 10 and 60 degrees (about 44 degrees, below the 45 of the default).
BAND = (21, 38)
N_BAND_ROWS = BAND[1] - BAND[0] + 1
#: Columns of the band that may hold a point: the DEM's outer ring never does (a release
#: point needs the cells around it).
INNER_COLS = range(1, COLS - 1)


def band_dem():
    drops = np.full(ROWS - 1, math.tan(math.radians(10.0)) * CELL)
    drops[20:39] = math.tan(math.radians(60.0)) * CELL
    z = 500.0 - np.concatenate([[0.0], np.cumsum(drops)])
    return np.repeat(z[:, None], COLS, axis=1).astype(np.float32)


def write_band_dem(folder, name="band.tif", **kwargs):
    return data.write_raster(os.path.join(str(folder), name), band_dem(), **kwargs)


def write_polygon(folder, name, x0, y0, x1, y1, epsg=data.EPSG):
    path = os.path.join(str(folder), name)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    layer = ds.CreateLayer("poly", data.srs(epsg), ogr.wkbPolygon)
    feature = ogr.Feature(layer.GetLayerDefn())
    feature.SetGeometry(ogr.CreateGeometryFromWkt(
        "POLYGON(({0} {1},{2} {1},{2} {3},{0} {3},{0} {1}))".format(x0, y0, x1, y1)))
    layer.CreateFeature(feature)
    ds = None
    return path


def rows_cols(path):
    """Row and column of the DEM cell of every output point, and its attributes."""
    names, features = data.read_features(path)
    out = []
    for _fid, wkt, attrs in features:
        x, y = ogr.CreateGeometryFromWkt(wkt).GetX(), ogr.CreateGeometryFromWkt(wkt).GetY()
        col = (x - data.X0) / CELL - 0.5
        row = (data.Y0 - y) / CELL - 0.5
        assert abs(col - round(col)) < 1e-6 and abs(row - round(row)) < 1e-6
        out.append((int(round(row)), int(round(col)), x, y, attrs))
    return names, out


def run_sources(run_alg, tmp_path, **extra):
    params = {"DEM": write_band_dem(tmp_path), "SPACING": 10.0,
              "OUTPUT": str(tmp_path / "sources.gpkg")}
    params.update(extra)
    return run_alg("sourceareas", params), params["OUTPUT"]


def test_points_only_in_the_band_at_the_spacing(run_alg, tmp_path, feedback):
    results, path = run_sources(run_alg, tmp_path)
    names, points = rows_cols(path)
    assert {"n_blocks", "volume", "height", "slope_deg"} <= set(names)
    assert points
    assert all(BAND[0] <= r <= BAND[1] for r, *_ in points)
    assert {r for r, *_ in points} >= {BAND[0]}  # the band is covered from its top row
    xy = np.array([(x, y) for _r, _c, x, y, _a in points])
    d = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
    np.fill_diagonal(d, np.inf)
    assert d.min() >= 10.0 - CELL
    assert d.min() >= 10.0 - 1e-6  # the greedy pass keeps the full spacing
    # at most one point per 5 x 5 block of the grid
    blocks = {(r // 5, c // 5) for r, c, *_ in points}
    assert len(blocks) == len(points) == results["N_POINTS"]
    # and the band covered: every band cell within twice the spacing of a point
    bx = data.X0 + (np.arange(COLS) + 0.5) * CELL
    by = data.Y0 - (np.arange(BAND[0], BAND[1] + 1) + 0.5) * CELL
    gx, gy = np.meshgrid(bx, by)
    near = np.hypot(gx.ravel()[:, None] - xy[None, :, 0], gy.ravel()[:, None] - xy[None, :, 1])
    assert near.min(axis=1).max() <= 2 * 10.0
    for *_rc, attrs in points:
        assert attrs["n_blocks"] == 10 and attrs["volume"] == 1.0 and attrs["height"] == 1.0
        assert attrs["slope_deg"] == pytest.approx(60.0, abs=0.01)
    assert results["SOURCE_AREA_M2"] == pytest.approx(N_BAND_ROWS * len(INNER_COLS) * CELL
                                                      * CELL)
    assert "release points" in feedback.text()


def test_spacing_of_one_cell_keeps_the_band(run_alg, tmp_path):
    results, path = run_sources(run_alg, tmp_path, SPACING=CELL, N_BLOCKS=3, BLOCK_VOLUME=2.5,
                                RELEASE_HEIGHT=0.0)
    _names, points = rows_cols(path)
    assert len(points) == N_BAND_ROWS * len(INNER_COLS) == results["N_POINTS"]
    band = {(r, c) for r in range(BAND[0], BAND[1] + 1) for c in INNER_COLS}
    assert {(r, c) for r, c, *_ in points} == band
    attrs = points[0][4]
    assert (attrs["n_blocks"], attrs["volume"], attrs["height"]) == (3, 2.5, 0.0)


def test_mask_keeps_only_the_points_inside(run_alg, tmp_path):
    # columns 10..29 (x from 20 m to 60 m), every row
    mask = write_polygon(tmp_path, "mask.gpkg", data.X0 + 20.0, data.Y0 - ROWS * CELL,
                         data.X0 + 60.0, data.Y0)
    results, path = run_sources(run_alg, tmp_path, MASK=mask, SPACING=CELL)
    _names, points = rows_cols(path)
    assert points and all(10 <= c <= 29 for _r, c, *_ in points)
    assert results["SOURCE_AREA_M2"] == pytest.approx(N_BAND_ROWS * 20 * CELL * CELL)


def test_exclude_removes_the_points_inside(run_alg, tmp_path):
    exclude = write_polygon(tmp_path, "forest.gpkg", data.X0 + 20.0, data.Y0 - ROWS * CELL,
                            data.X0 + 60.0, data.Y0)
    results, path = run_sources(run_alg, tmp_path, EXCLUDE=exclude, SPACING=CELL)
    _names, points = rows_cols(path)
    assert points and not any(10 <= c <= 29 for _r, c, *_ in points)
    assert results["SOURCE_AREA_M2"] == pytest.approx(N_BAND_ROWS * 28 * CELL * CELL)


def test_mask_in_another_crs_is_reprojected(run_alg, tmp_path, feedback):
    src, dst = data.srs(data.EPSG), data.srs(4326)
    transform = osr.CoordinateTransformation(src, dst)
    ring = ogr.Geometry(ogr.wkbLinearRing)
    for x, y in ((20, 0), (60, 0), (60, ROWS * CELL), (20, ROWS * CELL), (20, 0)):
        ring.AddPoint_2D(data.X0 + x, data.Y0 - y)
    poly = ogr.Geometry(ogr.wkbPolygon)
    poly.AddGeometry(ring)
    poly.Transform(transform)
    path = os.path.join(str(tmp_path), "mask4326.gpkg")
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    layer = ds.CreateLayer("poly", dst, ogr.wkbPolygon)
    feature = ogr.Feature(layer.GetLayerDefn())
    feature.SetGeometry(poly)
    layer.CreateFeature(feature)
    ds = None
    results, out = run_sources(run_alg, tmp_path, MASK=path, SPACING=CELL)
    _names, points = rows_cols(out)
    assert points and all(9 <= c <= 30 for _r, c, *_ in points)
    assert "reprojected" in feedback.text()


def test_geographic_dem_is_refused(run_alg, tmp_path):
    dem = write_band_dem(tmp_path, "geo.tif", epsg=4326,
                         geotransform=(2.0, 1e-5, 0.0, 42.0, 0.0, -1e-5))
    with pytest.raises(QgsProcessingException, match="DEM.*geographic"):
        run_alg("sourceareas", {"DEM": dem, "OUTPUT": str(tmp_path / "o.gpkg")})
    assert not (tmp_path / "o.gpkg").exists()


def test_threshold_above_every_slope(run_alg, tmp_path):
    with pytest.raises(QgsProcessingException,
                       match=r"SLOPE_THRESHOLD.*steepest slope is 60\.0"):
        run_sources(run_alg, tmp_path, SLOPE_THRESHOLD=70.0)
    assert not (tmp_path / "sources.gpkg").exists()


@pytest.mark.parametrize("key, value, match", [
    ("SLOPE_THRESHOLD", 90.0, "SLOPE_THRESHOLD is 90 degrees"),
    ("SLOPE_THRESHOLD", 0.0, "SLOPE_THRESHOLD is 0 degrees"),
    ("SPACING", 0.0, "SPACING is 0 m"),
    ("SPACING", -5.0, "SPACING is -5 m"),
])
def test_bad_numbers_are_refused(run_alg, tmp_path, key, value, match):
    with pytest.raises(QgsProcessingException, match=match):
        run_sources(run_alg, tmp_path, **{key: value})


def test_output_runs_into_simulaterockfall(run_alg, tmp_path):
    dem = write_band_dem(tmp_path)
    run_alg("sourceareas", {"DEM": dem, "SPACING": 20.0, "N_BLOCKS": 2,
                            "OUTPUT": str(tmp_path / "sources.gpkg")})
    params = {"DEM": dem, "SOURCES": str(tmp_path / "sources.gpkg"), "FRAGMENTATION": False}
    params.update(data.outputs(tmp_path))
    results = run_alg("simulaterockfall", params)
    assert results["RELEASED_BLOCKS"] == 2 * len(data.read_features(
        tmp_path / "sources.gpkg")[1])
    assert gdal.Open(params["REACH_PROBABILITY"]) is not None


def test_strips_give_the_points_of_the_whole_grid(run_alg, tmp_path, monkeypatch):
    """The DEM read in strips of one thinning block of rows (instead of all at once): the
    same points, fields and summary."""
    from rockgis.algorithms import source_areas
    whole, whole_path = run_sources(run_alg, tmp_path, SPACING=6.0)
    monkeypatch.setattr(source_areas, "STRIP_CELLS", 1)
    strips, strips_path = run_sources(run_alg, tmp_path, SPACING=6.0,
                                      OUTPUT=str(tmp_path / "strips.gpkg"))
    assert strips["N_POINTS"] == whole["N_POINTS"] > 10
    assert strips["SOURCE_AREA_M2"] == whole["SOURCE_AREA_M2"]
    assert rows_cols(strips_path) == rows_cols(whole_path)


def test_nodata_cells_are_no_source(run_alg, tmp_path):
    """Nodata in the band: no point on it or on the cells whose slope needs it."""
    dem = band_dem()
    dem[25:30, 10:20] = -9999.0
    path = data.write_raster(str(tmp_path / "holes.tif"), dem, nodata=-9999.0)
    res, out = run_sources(run_alg, tmp_path, DEM=path, SPACING=2.0)
    _names, points = rows_cols(out)
    assert points
    assert not [p for p in points if 25 <= p[0] < 30 and 10 <= p[1] < 20]
    # the rest of the band is there
    assert {p[0] for p in points} == set(range(BAND[0], BAND[1] + 1))


def test_a_mask_that_misses_the_dem_is_refused(run_alg, tmp_path):
    mask = write_polygon(tmp_path, "far.gpkg", data.X0 + 5000.0, data.Y0 + 5000.0,
                         data.X0 + 5100.0, data.Y0 + 5100.0)
    with pytest.raises(QgsProcessingException, match="MASK/EXCLUDE: none of the"):
        run_sources(run_alg, tmp_path, MASK=mask)


def test_no_point_on_the_outer_ring(run_alg, tmp_path):
    """A DEM steep everywhere: points everywhere but on the first and last rows and columns,
    which simulaterockfall refuses as release points."""
    z = 500.0 - np.arange(ROWS)[:, None] * CELL * 2.0 + 0.0 * np.arange(COLS)[None, :]
    path = data.write_raster(str(tmp_path / "steep.tif"), z.astype(np.float32))
    results, out = run_sources(run_alg, tmp_path, DEM=path, SPACING=CELL)
    _names, points = rows_cols(out)
    rows = {r for r, *_ in points}
    cols = {c for _r, c, *_ in points}
    assert rows == set(range(1, ROWS - 1)) and cols == set(INNER_COLS)
    assert results["N_POINTS"] == (ROWS - 2) * (COLS - 2)
