"""rockgis_plugin.raster_io: rasters in, arrays out, and back, on small GDAL-made GeoTIFFs."""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from osgeo import gdal, osr
from qgis.core import QgsProcessingException, QgsRasterLayer

from rockgis.rockgis_plugin import raster_io
from rockgis_dev import simulate_data as data
from rockgis.rockgis_plugin.raster_io import RasterGrid, read_raster, warp_to_grid, write_raster

UTM31N = 25831  # ETRS89 / UTM zone 31N (the Pyrenees)


def srs_wkt(epsg):
    return data.srs(epsg).ExportToWkt()


def make_tif(path, array, geotransform, epsg=UTM31N, nodata=None, dtype=gdal.GDT_Float32):
    """A one-band GeoTIFF (rockgis_dev.simulate_data.write_raster with a required
    geotransform; epsg None: no CRS)."""
    return data.write_raster(path, np.asarray(array), geotransform, epsg=epsg, nodata=nodata,
                             dtype=dtype)


@pytest.fixture
def dem_path(tmp_path):
    # 4 rows x 5 cols of 10 m, west edge 400000, north edge 4700040; one nodata cell.
    dem = np.arange(20, dtype=np.float64).reshape(4, 5) * 1.5 + 1000.0
    dem[2, 3] = -9999.0
    return make_tif(tmp_path / "dem.tif", dem, (400000.0, 10.0, 0.0, 4700040.0, 0.0, -10.0),
                    nodata=-9999.0)


def test_read_raster_grid(dem_path):
    grid = read_raster(dem_path)
    assert isinstance(grid, RasterGrid)
    assert grid.array.dtype == np.float64
    assert (grid.height, grid.width) == (4, 5)
    assert (grid.cell_w, grid.cell_h) == (10.0, 10.0)
    assert (grid.x_min, grid.y_max) == (400000.0, 4700040.0)
    assert grid.extent() == (400000.0, 4700000.0, 400050.0, 4700040.0)
    assert grid.geotransform == (400000.0, 10.0, 0.0, 4700040.0, 0.0, -10.0)
    expected_mask = np.zeros((4, 5), bool)
    expected_mask[2, 3] = True
    np.testing.assert_array_equal(grid.nodata_mask, expected_mask)
    assert np.isnan(grid.array[2, 3])
    assert grid.array[0, 0] == 1000.0 and grid.array[3, 4] == 1000.0 + 19 * 1.5
    srs = osr.SpatialReference(wkt=grid.crs_wkt)
    assert srs.GetAuthorityCode(None) == str(UTM31N)


def test_cell_centres(dem_path):
    x, y = read_raster(dem_path).cell_centres()
    assert x.shape == y.shape == (4, 5)
    assert (x[0, 0], y[0, 0]) == (400005.0, 4700035.0)
    assert (x[3, 4], y[3, 4]) == (400045.0, 4700005.0)


def test_read_raster_from_layer(dem_path):
    layer = QgsRasterLayer(dem_path, "dem", "gdal")
    assert layer.isValid()
    grid = read_raster(layer)
    np.testing.assert_array_equal(grid.array, read_raster(dem_path).array)


def test_read_raster_errors_name_the_input(tmp_path, dem_path):
    with pytest.raises(QgsProcessingException, match="^DEM: cannot read"):
        read_raster(tmp_path / "missing.tif")
    not_raster = tmp_path / "notes.tif"
    not_raster.write_text("not a raster")
    with pytest.raises(QgsProcessingException, match="^ELEVATION: cannot read"):
        read_raster(not_raster, name="ELEVATION")
    with pytest.raises(QgsProcessingException, match="^DEM: band 2 does not exist"):
        read_raster(dem_path, band=2)
    rotated = make_tif(tmp_path / "rotated.tif", np.zeros((2, 2)),
                       (0.0, 10.0, 1.0, 100.0, 1.0, -10.0))
    with pytest.raises(QgsProcessingException, match="rotated"):
        read_raster(rotated)


def test_gdal_exception_setting_is_kept(tmp_path):
    """raster_io turns GDAL errors into exceptions only while it works: the process-wide
    setting others rely on is left as it was, also after an error."""
    before = gdal.GetUseExceptions()
    with pytest.raises(QgsProcessingException):
        read_raster(tmp_path / "missing.tif")
    assert gdal.GetUseExceptions() == before


def test_gdal_exceptions_stay_off_in_a_fresh_process(tmp_path, repo_root):
    """Where nobody turned GDAL exceptions on (as in QGIS desktop), they stay off.

    In a subprocess: other test modules turn them on for this process, and GDAL 3.6 refuses
    to turn them off again once ogr's are on too.
    """
    script = textwrap.dedent("""
        import runpy, sys
        from osgeo import gdal
        root = sys.argv[1]
        mod = runpy.run_path(root + "/tests/support/bootstrap.py")["register"](root)
        from rockgis.rockgis_plugin.raster_io import read_raster
        from qgis.core import QgsProcessingException
        assert gdal.GetUseExceptions() == 0
        try:
            read_raster(sys.argv[2])
        except QgsProcessingException:
            pass
        else:
            raise AssertionError("no error for a missing raster")
        assert gdal.GetUseExceptions() == 0
        sys.stdout.write("KEPT-OFF\\n")
    """)
    proc = subprocess.run([sys.executable, "-c", script, str(repo_root),
                           str(tmp_path / "missing.tif")], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "KEPT-OFF" in proc.stdout


def test_round_trip_with_band_names(tmp_path, dem_path):
    grid = read_raster(dem_path)
    energy = np.arange(20, dtype=np.float64).reshape(4, 5)
    height = energy / 10.0
    out = tmp_path / "sub" / "energy.tif"
    assert write_raster(out, [energy, height], ["energy_max_kj", "height_max_m"], grid,
                        nodata=-1.0) == str(out)
    ds = gdal.Open(str(out))
    assert ds.RasterCount == 2
    assert [ds.GetRasterBand(i).GetDescription() for i in (1, 2)] == [
        "energy_max_kj", "height_max_m"]
    assert ds.GetRasterBand(1).DataType == gdal.GDT_Float32
    ds = None
    back = read_raster(out)
    assert back.geotransform == grid.geotransform
    assert osr.SpatialReference(wkt=back.crs_wkt).IsSame(osr.SpatialReference(wkt=grid.crs_wkt))
    # The DEM's nodata cell is written as nodata; everything else round-trips.
    np.testing.assert_array_equal(back.nodata_mask, grid.nodata_mask)
    np.testing.assert_allclose(back.array[~grid.nodata_mask], energy[~grid.nodata_mask])
    np.testing.assert_allclose(read_raster(out, band=2).array[~grid.nodata_mask],
                               height[~grid.nodata_mask], rtol=1e-6)
    assert sorted(os.listdir(out.parent)) == ["energy.tif"]  # no temporary file left


def test_write_integer_band_without_nodata(tmp_path, dem_path):
    grid = read_raster(dem_path)
    passage = np.arange(20, dtype=np.int32).reshape(4, 5)
    out = write_raster(tmp_path / "passage.tif", [passage], ["passage"], grid,
                       dtype=gdal.GDT_Int32)
    ds = gdal.Open(out)
    band = ds.GetRasterBand(1)
    assert band.DataType == gdal.GDT_Int32
    assert band.GetNoDataValue() is None
    np.testing.assert_array_equal(band.ReadAsArray(), passage)


def test_write_rejects_wrong_shapes(tmp_path, dem_path):
    grid = read_raster(dem_path)
    with pytest.raises(ValueError, match="shape"):
        write_raster(tmp_path / "x.tif", [np.zeros((5, 4))], ["a"], grid)
    with pytest.raises(ValueError, match="band names"):
        write_raster(tmp_path / "x.tif", [np.zeros((4, 5))], ["a", "b"], grid)
    assert not (tmp_path / "x.tif").exists()


def test_write_is_atomic(tmp_path, dem_path):
    """A failure in the middle of writing leaves nothing at the path and no temporary file;
    an older file at the path stays as it was."""
    grid = read_raster(dem_path)
    # The second band cannot be converted to numbers: GDAL fails after the file was created
    # and the first band written.
    unwritable = np.full((4, 5), "x", dtype=object)
    bands = [np.ones((4, 5)), unwritable]
    folder = tmp_path / "out"
    folder.mkdir()
    target = folder / "result.tif"
    with pytest.raises(QgsProcessingException, match="could not convert"):
        write_raster(target, bands, ["a", "b"], grid)
    assert os.listdir(folder) == []

    target.write_bytes(b"previous result")
    with pytest.raises(QgsProcessingException, match="result.tif"):
        write_raster(target, bands, ["a", "b"], grid)
    assert target.read_bytes() == b"previous result"
    assert os.listdir(folder) == ["result.tif"]


def _utm_to_lonlat():
    utm = osr.SpatialReference()
    utm.ImportFromEPSG(UTM31N)
    geo = osr.SpatialReference()
    geo.ImportFromEPSG(4326)
    for srs in (utm, geo):
        srs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    return osr.CoordinateTransformation(utm, geo), osr.CoordinateTransformation(geo, utm)


def test_warp_coverage_in_other_crs_cell_size_and_extent(tmp_path):
    """A class raster in lon/lat with fine cells covering only the north of the DEM: classes
    land on the right DEM cells, cells it does not cover are invalid."""
    # DEM: 20 x 20 cells of 25 m in UTM 31N.
    x0, y0, cell = 400000.0, 4700500.0, 25.0
    dem = make_tif(tmp_path / "dem.tif", np.full((20, 20), 1500.0),
                   (x0, cell, 0.0, y0, 0.0, -cell))
    grid = read_raster(dem)
    x_mid = x0 + 10 * cell
    y_cut = y0 - 12 * cell  # the coverage reaches this far south
    to_geo, to_utm = _utm_to_lonlat()
    (lon_w, lat_n, _), (lon_e, lat_s, _) = (to_geo.TransformPoint(x0 - 100, y0 + 100),
                                            to_geo.TransformPoint(x0 + 600, y_cut))
    # Coverage: about 5 m cells in degrees; class 1 west of x_mid, 2 east (in UTM terms).
    dlon, dlat = 6e-5, 4.5e-5
    ncol = int(np.ceil((lon_e - lon_w) / dlon))
    nrow = int(np.ceil((lat_n - lat_s) / dlat))
    classes = np.zeros((nrow, ncol), np.int16)
    for r in range(nrow):
        for c in range(ncol):
            x, y, _ = to_utm.TransformPoint(lon_w + (c + 0.5) * dlon, lat_n - (r + 0.5) * dlat)
            classes[r, c] = 1 if x < x_mid else 2
            if y < y_cut:
                classes[r, c] = 0  # nodata below the cut, whatever the rounding of the grid
    coverage = make_tif(tmp_path / "coverage.tif", classes, (lon_w, dlon, 0.0, lat_n, 0.0, -dlat),
                        epsg=4326, nodata=0, dtype=gdal.GDT_Int16)

    array, valid = warp_to_grid(coverage, grid, resample="near")
    assert array.shape == valid.shape == (20, 20)
    assert array.dtype == np.float64 and valid.dtype == bool
    xs, ys = grid.cell_centres()
    # Well inside the covered part (one DEM cell away from the class boundary and the cut).
    inside = ys > y_cut + cell
    assert valid[inside].all()
    west = inside & (xs < x_mid - cell)
    east = inside & (xs > x_mid + cell)
    assert west.sum() > 50 and east.sum() > 50
    assert (array[west] == 1).all()
    assert (array[east] == 2).all()
    # South of the cut there is no coverage.
    outside = ys < y_cut - cell
    assert outside.sum() > 100
    assert not valid[outside].any()
    assert np.isnan(array[outside]).all()


def test_warp_coarser_raster_same_crs_partial_extent(tmp_path, dem_path):
    grid = read_raster(dem_path)  # 5 x 4 cells of 10 m from (400000, 4700040)
    # 20 m cells, starting 20 m east of the DEM: DEM columns 0-1 are not covered.
    coarse = make_tif(tmp_path / "coarse.tif", np.array([[7.0, 8.0], [9.0, 10.0]]),
                      (400020.0, 20.0, 0.0, 4700040.0, 0.0, -20.0))
    array, valid = warp_to_grid(coarse, grid, resample="near", name="COVERAGE")
    expected_valid = np.zeros((4, 5), bool)
    expected_valid[:, 2:] = True
    np.testing.assert_array_equal(valid, expected_valid)
    np.testing.assert_array_equal(array[:, 2:], [[7, 7, 8], [7, 7, 8], [9, 9, 10], [9, 9, 10]])


@pytest.mark.parametrize("case", ["nodata value", "no nodata", "NaN", "mask band", "two bands",
                                  "same CRS spelled otherwise"])
def test_a_raster_on_the_grid_is_read_as_the_warp_would_give_it(
        tmp_path, dem_path, case, monkeypatch):
    """A coverage on the DEM's own grid is read as it is, not warped: the same values and
    the same valid cells as the warp gives (nodata value, NaN, a mask band, band 2)."""
    grid = read_raster(dem_path)
    rng = np.random.default_rng(5)
    classes = rng.integers(1, 5, (4, 5)).astype(np.float32)
    gt = grid.geotransform
    path = str(tmp_path / "on_grid.tif")
    if case == "nodata value":
        classes[1, 2] = -1
        make_tif(path, classes, gt, nodata=-1)
    elif case == "NaN":
        classes[0, 4] = np.nan
        make_tif(path, classes, gt, nodata=float("nan"))
    elif case in ("no nodata", "same CRS spelled otherwise"):
        make_tif(path, classes, gt)
    else:
        ds = gdal.GetDriverByName("GTiff").Create(path, 5, 4, 2, gdal.GDT_Float32)
        ds.SetGeoTransform(gt)
        ds.SetProjection(srs_wkt(UTM31N))
        ds.GetRasterBand(1).WriteArray(classes)
        ds.GetRasterBand(2).WriteArray(classes + 10)
        if case == "mask band":
            ds.CreateMaskBand(gdal.GMF_PER_DATASET)
            mask = np.full((4, 5), 255, np.uint8)
            mask[3, 0] = 0
            ds.GetRasterBand(1).GetMaskBand().WriteArray(mask)
        ds = None
    band = 2 if case == "two bands" else 1
    if case == "same CRS spelled otherwise":
        srs = osr.SpatialReference()
        srs.ImportFromWkt(grid.crs_wkt)
        grid = RasterGrid(grid.array, grid.geotransform, grid.nodata_mask,
                          srs.ExportToPrettyWkt())
        assert grid.crs_wkt != srs_wkt(UTM31N)
    read = []
    real = raster_io._on_grid
    monkeypatch.setattr(raster_io, "_on_grid", lambda *a: read.append(real(*a)) or read[-1])
    direct = warp_to_grid(path, grid, band=band)
    monkeypatch.setattr(raster_io, "_on_grid", lambda *a: False)
    warped = warp_to_grid(path, grid, band=band)
    assert read == [True]
    np.testing.assert_array_equal(direct[1], warped[1])
    np.testing.assert_array_equal(direct[0], warped[0])   # NaN where not valid, both
    assert (~direct[1]).sum() == (0 if case in ("no nodata", "two bands",
                                                "same CRS spelled otherwise") else 1)


def test_a_raster_off_the_grid_is_warped(tmp_path, dem_path):
    grid = read_raster(dem_path)
    shifted = list(grid.geotransform)
    shifted[0] += 5.0
    path = make_tif(tmp_path / "shifted.tif", np.ones((4, 5)), shifted)
    assert not raster_io._on_grid(gdal.Open(str(path)), grid, srs_wkt(UTM31N))
    other = make_tif(tmp_path / "other_crs.tif", np.ones((4, 5)), grid.geotransform, epsg=25830)
    assert not raster_io._on_grid(gdal.Open(str(other)), grid, srs_wkt(25830))


def test_warp_errors_name_the_input(tmp_path, dem_path):
    grid = read_raster(dem_path)
    with pytest.raises(QgsProcessingException, match="^COVERAGE: cannot read"):
        warp_to_grid(tmp_path / "missing.tif", grid)
    no_crs = make_tif(tmp_path / "nocrs.tif", np.ones((2, 2)),
                      (400000.0, 20.0, 0.0, 4700040.0, 0.0, -20.0), epsg=None)
    with pytest.raises(QgsProcessingException, match="^FOREST: .*CRS"):
        warp_to_grid(no_crs, grid, name="FOREST")
    with pytest.raises(ValueError, match="resample"):
        warp_to_grid(dem_path, grid, resample="sideways")


def test_raster_grid_validates():
    with pytest.raises(ValueError, match="2-D"):
        RasterGrid(np.zeros(3), (0, 1, 0, 0, 0, -1))
    with pytest.raises(ValueError, match="north-up"):
        RasterGrid(np.zeros((2, 2)), (0, 1, 0, 0, 0, 1))
    grid = RasterGrid(np.array([[1.0, np.nan]]), (0, 2, 0, 10, 0, -2))
    np.testing.assert_array_equal(grid.nodata_mask, [[False, True]])
    assert grid.extent() == (0.0, 8.0, 4.0, 10.0)
    assert raster_io.RasterGrid is RasterGrid


# --- formats by extension -------------------------------------------------------------------

@pytest.mark.parametrize("ext, driver, side_files", [
    ("asc", "AAIGrid", ["{}.prj"]),
    ("sdat", "SAGA", ["{}.sgrd", "{}.prj"]),
    ("img", "HFA", []),
])
def test_write_in_the_format_of_the_extension(tmp_path, dem_path, ext, driver, side_files):
    grid = read_raster(dem_path)
    passage = np.arange(20, dtype=np.int32).reshape(4, 5)
    out = tmp_path / "out" / ("passage." + ext)
    assert write_raster(out, [passage], ["passage_frequency"], grid, nodata=-1,
                        dtype=gdal.GDT_Int32) == str(out)
    ds = gdal.Open(str(out))
    assert ds.GetDriver().ShortName == driver
    assert ds.RasterCount == 1
    assert ds.GetGeoTransform() == pytest.approx(grid.geotransform)
    assert osr.SpatialReference(wkt=ds.GetProjection()).GetUTMZone() == 31  # via the .prj
    band = ds.GetRasterBand(1)
    assert band.GetNoDataValue() == -1
    expected = np.where(grid.nodata_mask, -1, passage)
    np.testing.assert_array_equal(band.ReadAsArray(), expected)
    ds = None
    files = set(os.listdir(out.parent))
    for side in side_files:
        assert side.format("passage") in files, files
    assert not [f for f in files if "tmp" in f or f.startswith(".")], files


def test_write_tif_unchanged(tmp_path, dem_path):
    grid = read_raster(dem_path)
    out = write_raster(tmp_path / "e.tif", [np.ones((4, 5))] * 3, ["max", "mean", "p95"], grid,
                       nodata=-9999.0)
    ds = gdal.Open(out)
    assert ds.GetDriver().ShortName == "GTiff"
    assert ds.GetMetadata("IMAGE_STRUCTURE").get("COMPRESSION") == "DEFLATE"
    assert [ds.GetRasterBand(i).GetDescription() for i in (1, 2, 3)] == ["max", "mean", "p95"]
    assert sorted(os.listdir(tmp_path)) == ["dem.tif", "e.tif"]


def test_write_without_extension_is_geotiff(tmp_path, dem_path):
    grid = read_raster(dem_path)
    out = write_raster(tmp_path / "noext", [np.ones((4, 5))], ["a"], grid)
    assert gdal.Open(out).GetDriver().ShortName == "GTiff"


def test_write_refuses_what_the_format_cannot_hold(tmp_path, dem_path):
    grid = read_raster(dem_path)
    with pytest.raises(QgsProcessingException, match="1 band"):
        write_raster(tmp_path / "e.asc", [np.ones((4, 5))] * 3, ["a", "b", "c"], grid)
    with pytest.raises(QgsProcessingException, match="extension '.foo'"):
        write_raster(tmp_path / "e.foo", [np.ones((4, 5))], ["a"], grid)
    assert sorted(os.listdir(tmp_path)) == ["dem.tif"]


def test_raster_driver_by_extension():
    assert raster_io.raster_driver("a.tif").ShortName == "GTiff"
    assert raster_io.raster_driver("a.TIFF").ShortName == "GTiff"
    assert raster_io.raster_driver("a.asc").ShortName == "AAIGrid"
    assert raster_io.raster_driver("a.sdat").ShortName == "SAGA"
    assert raster_io.raster_driver("a.foo") is None


def test_check_raster_format(tmp_path):
    raster_io.check_raster_format(str(tmp_path / "e.tif"), "KINETIC_ENERGY", 3)
    raster_io.check_raster_format(str(tmp_path / "p.asc"), "PASSAGE_FREQUENCY", 1,
                                  gdal.GDT_Int32, -1)
    with pytest.raises(QgsProcessingException) as info:
        raster_io.check_raster_format(str(tmp_path / "e.asc"), "KINETIC_ENERGY", 3)
    message = str(info.value)
    for word in ("KINETIC_ENERGY", "3 bands", ".asc", "GeoTIFF (.tif)", "Erdas Imagine"):
        assert word.lower() in message.lower(), message
    assert "(.asc)," not in message.split("such as")[1]  # .asc is not offered for 3 bands
    with pytest.raises(QgsProcessingException, match="PASSAGE.*'.foo'.*GeoTIFF"):
        raster_io.check_raster_format(str(tmp_path / "p.foo"), "PASSAGE", 1)
    with pytest.raises(QgsProcessingException, match="Portable Network Graphics"):
        raster_io.check_raster_format(str(tmp_path / "p.png"), "PASSAGE", 1)
    assert os.listdir(tmp_path) == []  # the dry run leaves nothing
