"""rockgis_plugin.tiled_density: density polygons of a stop-count raster, tile by tile, equal to
the whole-grid density_polygons of the same points, with memory bounded by the tile."""

import os
import tracemalloc

import numpy as np
import pytest
from osgeo import gdal, osr
from qgis.core import QgsProcessingException, QgsProcessingFeedback
from scipy.ndimage import gaussian_filter

from rockgis.rockfall import density as dn
from rockgis.rockgis_plugin.density import density_polygons
from rockgis.rockgis_plugin.tiled_density import CountRaster, tiled_density_polygons

CELL = 2.0
COLS, ROWS = 600, 500
X0, Y0 = 500000.0, 5200000.0  # lower-left corner, a multiple of the cell
BANDWIDTH = 5.0
PERCENTAGES = [50, 80, 95, 100]


def _crs_wkt():
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32632)
    return srs.ExportToWkt()


def _write_counts(path, counts, x_min, y_max, cell_w, cell_h, block=64, sparse=False):
    rows, cols = counts.shape
    options = ["TILED=YES", "BLOCKXSIZE={}".format(block), "BLOCKYSIZE={}".format(block)]
    if sparse:
        options.append("SPARSE_OK=TRUE")
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, 1, gdal.GDT_Int32, options)
    ds.SetGeoTransform((x_min, cell_w, 0.0, y_max, 0.0, -cell_h))
    ds.SetProjection(_crs_wkt())
    if not sparse:
        ds.GetRasterBand(1).WriteArray(counts.astype(np.int32))
    ds.FlushCache()
    return ds


def _points(seed=7):
    """Two clusters and a few scattered points, well inside the grid."""
    rng = np.random.default_rng(seed)
    x = np.concatenate([rng.normal(X0 + 400.0, 30.0, 2000), rng.normal(X0 + 850.0, 15.0, 1500),
                        rng.uniform(X0 + 100.0, X0 + 1100.0, 40)])
    y = np.concatenate([rng.normal(Y0 + 500.0, 25.0, 2000), rng.normal(Y0 + 300.0, 20.0, 1500),
                        rng.uniform(Y0 + 100.0, Y0 + 900.0, 40)])
    inside = ((x > X0 + 60) & (x < X0 + COLS * CELL - 60)
              & (y > Y0 + 60) & (y < Y0 + ROWS * CELL - 60))
    return x[inside], y[inside]


@pytest.fixture(scope="module")
def stops(tmp_path_factory):
    """(x, y, count raster path, binned counts) on the 600 x 500 grid of 2 m cells."""
    folder = tmp_path_factory.mktemp("tiled_density")
    x, y = _points()
    grid = dn.DensityGrid(X0, Y0 + ROWS * CELL, CELL, COLS, ROWS)
    counts = dn.histogram(x, y, None, grid)
    assert counts.sum() == x.size
    path = folder / "counts.tif"
    _write_counts(path, counts, grid.x_min, grid.y_max, CELL, CELL)
    return x, y, path, counts


def _rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


@pytest.mark.parametrize("tile", [64, 1000])
def test_matches_whole_grid_density_polygons(stops, tmp_path, tile):
    x, y, path, _counts = stops
    expected = density_polygons(x, y, None, _crs_wkt(), CELL, BANDWIDTH, PERCENTAGES)
    feedback = QgsProcessingFeedback()
    seen = []
    feedback.progressChanged.connect(seen.append)
    got = tiled_density_polygons(path, BANDWIDTH, PERCENTAGES, tmp_path / "work", tile=tile,
                                 feedback=feedback)
    assert [d["percent"] for d in got] == [float(p) for p in PERCENTAGES]
    assert len(got) == len(expected)
    for g, e in zip(got, expected):
        assert _rel(g["threshold"], e["threshold"]) <= 1e-12
        assert _rel(g["achieved_percent"], e["achieved_percent"]) <= 1e-12
        assert g["achieved_percent"] >= g["percent"]
        assert _rel(g["area_m2"], e["area_m2"]) <= 1e-9
        assert abs(g["density_percent"] - e["density_percent"]) <= 1e-9
        assert g["geometry"].isMultipart()
        assert g["geometry"].symDifference(e["geometry"]).area() < 1e-6
        assert g["area_m2"] == pytest.approx(g["cells"] * CELL * CELL, rel=1e-12)
    # The 100 % region holds the scattered points as islands; the regions nest.
    assert got[-1]["geometry"].constGet().numGeometries() > 1
    for inner, outer in zip(got, got[1:]):
        assert inner["geometry"].difference(outer["geometry"]).area() < 1e-6
    assert seen and seen[-1] == 100.0 and seen == sorted(seen)
    assert os.listdir(tmp_path / "work") == []  # the temporary rasters are gone


def test_thresholds_are_bit_identical_to_the_whole_grid(stops, tmp_path):
    x, y, path, _counts = stops
    grid, _d, levels = dn.density_regions(x, y, None, CELL, BANDWIDTH, PERCENTAGES)
    got = tiled_density_polygons(path, BANDWIDTH, PERCENTAGES, tmp_path, tile=64)
    assert [d["threshold"] for d in got] == levels.thresholds.tolist()
    assert [d["achieved_percent"] for d in got] == levels.achieved.tolist()
    assert [d["cells"] for d in got] == levels.cell_counts.tolist()


@pytest.mark.parametrize("cell_w, cell_h, tile",
                         [(2.0, 2.0, 64), (2.0, 2.0, 1000), (2.0, 3.0, 50), (1.5, 2.5, 37)])
def test_tile_density_is_bit_identical_to_the_whole_grid_filter(stops, tmp_path,
                                                                cell_w, cell_h, tile):
    _x, _y, _path, counts = stops
    path = tmp_path / "counts.tif"
    _write_counts(path, counts, X0, Y0 + ROWS * cell_h, cell_w, cell_h)
    sigma = (BANDWIDTH / cell_h, BANDWIDTH / cell_w)
    whole = gaussian_filter(counts, sigma=sigma, mode="constant", cval=0.0,
                            truncate=4.0) / (cell_w * cell_h)
    if cell_w == cell_h:
        grid = dn.DensityGrid(X0, Y0 + ROWS * cell_h, cell_w, COLS, ROWS)
        surface = dn.density_surface(_x, _y, None, grid, BANDWIDTH)
        assert np.array_equal(surface.view(np.uint64), whole.view(np.uint64))
    source = CountRaster(path)
    skipped = 0
    try:
        for row0 in range(0, ROWS, tile):
            for col0 in range(0, COLS, tile):
                rows, cols = min(tile, ROWS - row0), min(tile, COLS - col0)
                result = source.density_tile(row0, col0, rows, cols, BANDWIDTH)
                expected = whole[row0:row0 + rows, col0:col0 + cols]
                if result is None:
                    skipped += 1
                    assert not expected.any()
                    continue
                dens, tile_counts = result
                assert np.array_equal(dens.view(np.uint64),
                                      np.ascontiguousarray(expected).view(np.uint64))
                assert np.array_equal(tile_counts, counts[row0:row0 + rows, col0:col0 + cols])
    finally:
        source.close()
    if tile < 100:
        assert skipped > 0  # the empty tiles near the edges are skipped


def test_level_thresholds_of_the_cells_with_counts_equal_the_whole_grid(stops):
    x, y, _path, _counts = stops
    for bandwidth, pct in [(BANDWIDTH, PERCENTAGES), (0.0, [10, 50, 100]),
                           (12.0, [1, 33.3, 99, 99.9, 100])]:
        grid, density, levels = dn.density_regions(x, y, None, CELL, bandwidth, pct)
        counts = dn.histogram(x, y, None, grid)
        flat_d, flat_c = density.ravel(), counts.ravel()
        keep = flat_c > 0
        p, thresholds, achieved = dn.level_thresholds(flat_d[keep], flat_c[keep], pct)
        assert np.array_equal(p, levels.percentages)
        assert np.array_equal(thresholds, levels.thresholds)
        assert np.array_equal(achieved, levels.achieved)


def test_no_count_gives_no_polygon(tmp_path):
    path = tmp_path / "zero.tif"
    _write_counts(path, np.zeros((300, 200)), X0, Y0, CELL, CELL, sparse=True)
    assert tiled_density_polygons(path, BANDWIDTH, PERCENTAGES, tmp_path / "work", 64) == []
    assert os.listdir(tmp_path / "work") == []


@pytest.mark.parametrize("pct", [[], [0], [50, 101], [float("nan")], [-5]])
def test_bad_percentages_raise(stops, tmp_path, pct):
    with pytest.raises(QgsProcessingException, match="percentage"):
        tiled_density_polygons(stops[2], BANDWIDTH, pct, tmp_path)


def test_bad_bandwidth_and_tile_raise(stops, tmp_path):
    with pytest.raises(QgsProcessingException, match="bandwidth"):
        tiled_density_polygons(stops[2], -1.0, PERCENTAGES, tmp_path)
    with pytest.raises(QgsProcessingException, match="tile"):
        tiled_density_polygons(stops[2], BANDWIDTH, PERCENTAGES, tmp_path, tile=0)


def test_missing_file_raises_naming_it(tmp_path):
    missing = tmp_path / "no_such_counts.tif"
    with pytest.raises(QgsProcessingException, match="no_such_counts.tif"):
        tiled_density_polygons(missing, BANDWIDTH, PERCENTAGES, tmp_path / "work")
    assert not (tmp_path / "work").exists() or os.listdir(tmp_path / "work") == []


def test_negative_counts_raise_and_clean_up(tmp_path):
    counts = np.zeros((100, 100))
    counts[50, 50] = -3
    path = tmp_path / "negative.tif"
    _write_counts(path, counts, X0, Y0, CELL, CELL)
    with pytest.raises(QgsProcessingException, match="negative"):
        tiled_density_polygons(path, BANDWIDTH, PERCENTAGES, tmp_path / "work", 64)
    assert os.listdir(tmp_path / "work") == []


def test_cancel_returns_nothing_and_cleans_up(stops, tmp_path):
    feedback = QgsProcessingFeedback()
    feedback.cancel()
    assert tiled_density_polygons(stops[2], BANDWIDTH, PERCENTAGES, tmp_path / "work", 64,
                                  feedback=feedback) == []
    assert os.listdir(tmp_path / "work") == []


def test_cancel_during_the_unions_returns_the_regions_done(stops, tmp_path):
    class CancelAtTheUnions(QgsProcessingFeedback):
        def setProgress(self, value):
            super().setProgress(value)
            if value > 80.0:  # the first region is done
                self.cancel()

    got = tiled_density_polygons(stops[2], BANDWIDTH, PERCENTAGES, tmp_path, 1000,
                                 feedback=CancelAtTheUnions())
    assert [d["percent"] for d in got] == [50.0]


def test_memory_is_bounded_by_the_tile(tmp_path):
    size, tile = 4000, 256
    path = tmp_path / "large.tif"
    ds = gdal.GetDriverByName("GTiff").Create(
        str(path), size, size, 1, gdal.GDT_Int32,
        ["TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256", "SPARSE_OK=TRUE"])
    ds.SetGeoTransform((X0, CELL, 0.0, Y0 + size * CELL, 0.0, -CELL))
    ds.SetProjection(_crs_wkt())
    rng = np.random.default_rng(3)
    band = ds.GetRasterBand(1)
    for row0, col0 in [(300, 400), (2000, 2100), (3700, 3600)]:  # a few blocks, some across
        block = np.zeros((300, 300), dtype=np.int32)  # tile edges
        r = np.clip(rng.normal(150, 30, 2000).astype(int), 0, 299)
        c = np.clip(rng.normal(150, 40, 2000).astype(int), 0, 299)
        np.add.at(block, (r, c), 1)
        band.WriteArray(block, col0, row0)
    ds = None

    class CacheWatch(QgsProcessingFeedback):
        """Records GDAL's block cache (not seen by tracemalloc) at every progress step."""
        cache = [gdal.GetCacheUsed()]

        def setProgress(self, value):
            super().setProgress(value)
            self.cache.append(gdal.GetCacheUsed())

    watch = CacheWatch()
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        got = tiled_density_polygons(path, BANDWIDTH, [50, 95, 100], tmp_path / "work", tile,
                                     feedback=watch)
        _current, peak = tracemalloc.get_traced_memory()
        # tracemalloc sees numpy's arrays: a whole-grid float64 array would show.
        tracemalloc.reset_peak()
        whole = np.ones((size, size))
        _c, peak_whole = tracemalloc.get_traced_memory()
        del whole
    finally:
        tracemalloc.stop()
    print("tracemalloc peak of the tiled run: {:.1f} MB; GDAL block cache at most {:.1f} MB"
          .format(peak / 1e6, max(watch.cache) / 1e6))
    assert peak_whole >= size * size * 8
    assert peak < 30e6
    assert max(watch.cache) < 30e6  # the 16 M cells of the count raster are 64 MB
    assert len(watch.cache) > 100
    assert len(got) == 3 and got[-1]["achieved_percent"] == 100.0
    assert got[-1]["geometry"].constGet().numGeometries() >= 3
