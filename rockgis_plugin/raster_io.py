"""Raster reading, warping and writing between GDAL and numpy.

The model works on plain numpy arrays on a north-up grid (row 0 at the top). This module is
the one place where rasters become arrays and arrays become GeoTIFFs:

* :func:`read_raster` reads one band of a DEM (or any raster) into a :class:`RasterGrid`;
* :func:`warp_to_grid` resamples another raster (a ground-cover map, say, with another cell
  size, CRS or extent) onto the cells of a :class:`RasterGrid`;
* :func:`write_raster` writes bands on such a grid to a GeoTIFF atomically.

Errors are ``QgsProcessingException`` naming the input at fault, so algorithms can let them
through to the user.
"""

import os
import uuid
from contextlib import contextmanager

import numpy as np
from osgeo import gdal
from qgis.core import QgsProcessingException, QgsRasterLayer

_RESAMPLING = {
    "near": gdal.GRA_NearestNeighbour,
    "nearest": gdal.GRA_NearestNeighbour,
    "bilinear": gdal.GRA_Bilinear,
    "cubic": gdal.GRA_Cubic,
    "average": gdal.GRA_Average,
    "mode": gdal.GRA_Mode,
    "max": gdal.GRA_Max,
    "min": gdal.GRA_Min,
}


@contextmanager
def _gdal_exceptions():
    """Turn GDAL errors into Python exceptions here, and restore the caller's setting after.

    The setting is process-wide in GDAL 3.6; QGIS and other plugins may rely on it being off.
    """
    was_on = gdal.GetUseExceptions()
    if not was_on:
        gdal.UseExceptions()
    try:
        yield
    finally:
        if not was_on:
            gdal.DontUseExceptions()


class RasterGrid:
    """One raster band on a north-up grid.

    Attributes:
        array: 2-D float64 array (rows, cols); row 0 is the northernmost row. Cells of
            ``nodata_mask`` hold NaN.
        geotransform: the GDAL 6-tuple (x_min, cell_w, 0, y_max, 0, -cell_h).
        nodata_mask: bool array of the shape of ``array``, True where there is no data.
        crs_wkt: the CRS as WKT ("" if the raster has none).
        width, height: number of columns and rows.
        cell_w, cell_h: cell size in CRS units (both positive).
        x_min, y_max: the west and north edges of the grid.
    """

    def __init__(self, array, geotransform, nodata_mask=None, crs_wkt=""):
        array = np.asarray(array, dtype=np.float64)
        if array.ndim != 2:
            raise ValueError("array must be 2-D, got shape {}".format(array.shape))
        gt = tuple(float(v) for v in geotransform)
        if len(gt) != 6:
            raise ValueError("geotransform must have 6 values, got {}".format(len(gt)))
        if gt[2] != 0.0 or gt[4] != 0.0:
            raise ValueError("rotated grids are not supported (geotransform {})".format(gt))
        if not (gt[1] > 0.0 and gt[5] < 0.0):
            raise ValueError("grid must be north-up with positive cell width "
                             "(geotransform {})".format(gt))
        if nodata_mask is None:
            nodata_mask = ~np.isfinite(array)
        nodata_mask = np.asarray(nodata_mask, dtype=bool)
        if nodata_mask.shape != array.shape:
            raise ValueError("nodata_mask shape {} differs from array shape {}".format(
                nodata_mask.shape, array.shape))
        self.array = array
        self.geotransform = gt
        self.nodata_mask = nodata_mask
        self.crs_wkt = crs_wkt or ""

    @property
    def height(self):
        return self.array.shape[0]

    @property
    def width(self):
        return self.array.shape[1]

    @property
    def cell_w(self):
        return self.geotransform[1]

    @property
    def cell_h(self):
        return -self.geotransform[5]

    @property
    def x_min(self):
        return self.geotransform[0]

    @property
    def y_max(self):
        return self.geotransform[3]

    def extent(self):
        """(xmin, ymin, xmax, ymax) of the outer cell edges."""
        return (self.x_min, self.y_max - self.height * self.cell_h,
                self.x_min + self.width * self.cell_w, self.y_max)

    def cell_centres(self):
        """(x, y): two arrays of the shape of ``array`` with the coordinates of cell centres."""
        xs = self.x_min + (np.arange(self.width) + 0.5) * self.cell_w
        ys = self.y_max - (np.arange(self.height) + 0.5) * self.cell_h
        return np.meshgrid(xs, ys)

    def __repr__(self):
        return "RasterGrid({}x{} cells of {}x{}, extent {})".format(
            self.width, self.height, self.cell_w, self.cell_h, self.extent())


def _source_path(source, name):
    """The GDAL-openable string of ``source`` (a path or a QgsRasterLayer)."""
    if isinstance(source, QgsRasterLayer):
        if not source.isValid():
            raise QgsProcessingException("{}: the raster layer is not valid.".format(name))
        if source.providerType() != "gdal":
            raise QgsProcessingException(
                "{}: layers of the '{}' provider cannot be read; use a file-based raster "
                "(e.g. a GeoTIFF).".format(name, source.providerType()))
        return source.source()
    if isinstance(source, (str, os.PathLike)):
        return os.fspath(source)
    raise QgsProcessingException("{}: expected a raster file or layer, got {!r}.".format(
        name, source))


def _layer_crs_wkt(source):
    if isinstance(source, QgsRasterLayer) and source.crs().isValid():
        return source.crs().toWkt()
    return ""


def _open(source, name):
    path = _source_path(source, name)
    try:
        with _gdal_exceptions():
            ds = gdal.Open(path, gdal.GA_ReadOnly)
    except RuntimeError as exc:
        raise QgsProcessingException("{}: cannot read the raster '{}' ({}).".format(
            name, path, exc)) from exc
    if ds is None:
        raise QgsProcessingException("{}: cannot read the raster '{}'.".format(name, path))
    return ds


def read_raster(source, band=1, name="DEM"):
    """Read band ``band`` of ``source`` (path or QgsRasterLayer) into a :class:`RasterGrid`.

    Nodata cells (the band's nodata value, its mask band, NaN or infinities) are True in
    ``nodata_mask`` and NaN in ``array``. Raises QgsProcessingException naming ``name`` if the
    raster cannot be read, lacks the band, or is rotated or not north-up.
    """
    ds = _open(source, name)
    if not 1 <= band <= ds.RasterCount:
        raise QgsProcessingException("{}: band {} does not exist (the raster has {}).".format(
            name, band, ds.RasterCount))
    gt = ds.GetGeoTransform(can_return_null=True)
    if gt is None:
        raise QgsProcessingException(
            "{}: the raster is not georeferenced (no geotransform).".format(name))
    if gt[2] != 0.0 or gt[4] != 0.0:
        raise QgsProcessingException(
            "{}: rotated rasters are not supported; warp it to a north-up grid first "
            "(Raster > Projections > Warp).".format(name))
    if not (gt[1] > 0.0 and gt[5] < 0.0):
        raise QgsProcessingException(
            "{}: the raster must be north-up (positive cell width, negative cell height in "
            "the geotransform); got {}.".format(name, tuple(gt)))
    rb = ds.GetRasterBand(band)
    try:
        with _gdal_exceptions():
            array = rb.ReadAsArray().astype(np.float64)
            mask = rb.GetMaskBand().ReadAsArray() == 0
    except RuntimeError as exc:
        raise QgsProcessingException("{}: reading band {} failed ({}).".format(
            name, band, exc)) from exc
    nodata = rb.GetNoDataValue()
    if nodata is not None and np.isfinite(nodata):
        mask |= array == nodata
    mask |= ~np.isfinite(array)
    array[mask] = np.nan
    crs_wkt = ds.GetProjection() or _layer_crs_wkt(source)
    return RasterGrid(array, gt, mask, crs_wkt)


def warp_to_grid(source, target, resample="near", name="COVERAGE", band=1):
    """Resample band ``band`` of ``source`` onto the grid of ``target`` (a RasterGrid).

    Reprojects to the target CRS, cuts or pads to its extent and resamples to its cell size
    with ``resample`` ("near" for class rasters, "bilinear", "average", ...). Returns
    ``(array, valid_mask)``: a float64 array of the target's shape, NaN where the source has
    no data, and a bool array True where a value was found.
    """
    if resample not in _RESAMPLING:
        raise ValueError("resample must be one of {}, got {!r}".format(
            sorted(_RESAMPLING), resample))
    ds = _open(source, name)
    if not 1 <= band <= ds.RasterCount:
        raise QgsProcessingException("{}: band {} does not exist (the raster has {}).".format(
            name, band, ds.RasterCount))
    if ds.GetGeoTransform(can_return_null=True) is None:
        raise QgsProcessingException(
            "{}: the raster is not georeferenced (no geotransform).".format(name))
    src_wkt = ds.GetProjection() or _layer_crs_wkt(source)
    if bool(src_wkt) != bool(target.crs_wkt):
        raise QgsProcessingException(
            "{}: one of the rasters has a CRS and the other has none; assign the CRS of the "
            "DEM to both.".format(name))
    options = dict(
        format="MEM",
        outputBounds=target.extent(),
        width=target.width,
        height=target.height,
        resampleAlg=_RESAMPLING[resample],
        outputType=gdal.GDT_Float64,
        # The alpha band tells which target cells received source data; it is more reliable
        # than a sentinel nodata value, which could be a real class code.
        dstAlpha=True,
        multithread=False,
    )
    if src_wkt:
        options.update(srcSRS=src_wkt, dstSRS=target.crs_wkt)
    try:
        with _gdal_exceptions():
            if ds.RasterCount > 1:
                ds = gdal.Translate("", ds, format="VRT", bandList=[band])
            out = gdal.Warp("", ds, **options)
            array = out.GetRasterBand(1).ReadAsArray().astype(np.float64)
            alpha = out.GetRasterBand(2).ReadAsArray()
    except RuntimeError as exc:
        raise QgsProcessingException("{}: resampling onto the DEM grid failed ({}).".format(
            name, exc)) from exc
    valid = (alpha > 0) & np.isfinite(array)
    array[~valid] = np.nan
    return array, valid


def write_raster(path, bands, band_names, grid, nodata=None, dtype=gdal.GDT_Float32):
    """Write ``bands`` (2-D arrays of the shape of ``grid``) to the GeoTIFF ``path``.

    Band ``i`` gets the description ``band_names[i]``. If ``nodata`` is given it is set on
    every band, and cells that are non-finite or nodata in ``grid`` are written as ``nodata``.
    The file is written next to ``path`` under a temporary name, then renamed onto ``path``,
    so ``path`` never holds a half-written raster; on failure nothing is left behind and
    QgsProcessingException is raised.
    """
    bands = [np.asarray(b) for b in bands]
    band_names = list(band_names)
    if not bands:
        raise ValueError("write_raster needs at least one band")
    if len(band_names) != len(bands):
        raise ValueError("{} bands but {} band names".format(len(bands), len(band_names)))
    shape = (grid.height, grid.width)
    for i, b in enumerate(bands):
        if b.shape != shape:
            raise ValueError("band {} ({}) has shape {}, the grid is {}".format(
                i + 1, band_names[i], b.shape, shape))
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise QgsProcessingException("Cannot write the raster '{}' ({}).".format(
            path, exc)) from exc
    # Same folder, so os.replace is an atomic rename; a name GDAL creates itself, so the file
    # gets the usual permissions (mkstemp would make it private).
    tmp = os.path.join(folder, ".{}.{}.tmp.tif".format(os.path.basename(path), uuid.uuid4().hex))
    ds = None
    try:
        with _gdal_exceptions():
            driver = gdal.GetDriverByName("GTiff")
            ds = driver.Create(tmp, grid.width, grid.height, len(bands), dtype,
                               options=["COMPRESS=DEFLATE", "TILED=YES", "BIGTIFF=IF_SAFER"])
            ds.SetGeoTransform(grid.geotransform)
            if grid.crs_wkt:
                ds.SetProjection(grid.crs_wkt)
            for i, (data, band_name) in enumerate(zip(bands, band_names), start=1):
                rb = ds.GetRasterBand(i)
                rb.SetDescription(str(band_name))
                if nodata is not None:
                    data = np.where(grid.nodata_mask | ~np.isfinite(data), nodata, data)
                    rb.SetNoDataValue(float(nodata))
                rb.WriteArray(data)
            ds.FlushCache()
            ds = None  # closing the dataset is what writes the file completely
        os.replace(tmp, path)
    except (RuntimeError, OSError, TypeError, ValueError) as exc:
        ds = None
        for leftover in (tmp, tmp + ".aux.xml"):
            if os.path.exists(leftover):
                os.remove(leftover)
        raise QgsProcessingException("Cannot write the raster '{}' ({}).".format(
            path, exc)) from exc
    return path
