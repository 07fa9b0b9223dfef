"""Raster reading, warping and writing between GDAL and numpy.

The model works on plain numpy arrays on a north-up grid (row 0 at the top). This module is
the one place where rasters become arrays and arrays become files:

* :func:`read_raster` reads one band of a DEM (or any raster) into a :class:`RasterGrid`;
* :func:`warp_to_grid` resamples another raster (a ground-cover map, say, with another cell
  size, CRS or extent) onto the cells of a :class:`RasterGrid`;
* :func:`write_raster` writes bands on such a grid atomically, in the format the file's
  extension names (GeoTIFF, Esri ASCII grid, SAGA, ...); :func:`check_raster_format` tells
  before a run whether that format can hold the bands.

Errors are ``QgsProcessingException`` naming the input at fault, so algorithms can let them
through to the user.
"""

import os
import shutil
import tempfile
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


def grid_differences(a, b):
    """What differs between the grids of RasterGrids ``a`` and ``b``: a list of (what, text)
    pairs, ``what`` one of "size", "cells" (origin or cell size), "crs"; empty for the same
    size, cells, origin and CRS."""
    return _differences((a.width, a.height), a.geotransform, a.crs_wkt,
                        (b.width, b.height), b.geotransform, b.crs_wkt)


def _differences(size_a, gt_a, wkt_a, size_b, gt_b, wkt_b):
    """grid_differences of two grids given by (width, height), geotransform and CRS WKT."""
    from qgis.core import QgsCoordinateReferenceSystem

    out = []
    if tuple(size_a) != tuple(size_b):
        out.append(("size", "size {} x {} against {} x {} cells".format(*size_a, *size_b)))
    tolerance = 1e-6 * min(gt_a[1], -gt_a[5])
    if not np.allclose(gt_a, gt_b, rtol=0.0, atol=tolerance):
        out.append(("cells", "cells and origin {} against {} (GDAL geotransform)".format(
            tuple(round(v, 6) for v in gt_a), tuple(round(v, 6) for v in gt_b))))
    crs_a = QgsCoordinateReferenceSystem.fromWkt(wkt_a)
    crs_b = QgsCoordinateReferenceSystem.fromWkt(wkt_b)
    if crs_a != crs_b:
        out.append(("crs", "CRS {} against {}".format(
            crs_a.authid() or crs_a.description() or "none",
            crs_b.authid() or crs_b.description() or "none")))
    return out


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


class FileGrid:
    """The grid of a raster (band 1) read from its dataset, without its cells: for work done
    window by window on rasters too large for memory (rockgis:sourceareas, regional runs).

    ``source``: a gdal.Dataset or the path of one (opened read-only); ``crs_wkt``: the CRS to
    take when the file has none. Raises QgsProcessingException naming ``name`` for a grid
    that is not north-up."""

    def __init__(self, source, name="DEM", crs_wkt=""):
        ds = gdal.Open(source, gdal.GA_ReadOnly) if isinstance(source, str) else source
        gt = ds.GetGeoTransform(can_return_null=True)
        if gt is None or gt[2] != 0 or gt[4] != 0 or not (gt[1] > 0 and gt[5] < 0):
            raise QgsProcessingException(
                "{}: not a north-up grid (geotransform {}); warp it first (gdalwarp)."
                .format(name, gt))
        self.path = source if isinstance(source, str) else ds.GetDescription()
        self.width, self.height = ds.RasterXSize, ds.RasterYSize
        self.geotransform = tuple(float(v) for v in gt)
        self.x_min, self.cell_w = self.geotransform[0], self.geotransform[1]
        self.y_max, self.cell_h = self.geotransform[3], -self.geotransform[5]
        self.crs_wkt = ds.GetProjection() or crs_wkt
        self.nodata = ds.GetRasterBand(1).GetNoDataValue()

    @property
    def shape(self):
        return (self.height, self.width)

    def extent(self):
        return (self.x_min, self.y_max - self.height * self.cell_h,
                self.x_min + self.width * self.cell_w, self.y_max)

    def dataset(self):
        return gdal.Open(self.path, gdal.GA_ReadOnly)

    def nodata_of(self, values):
        """True where ``values`` (read from band 1) are NaN, infinite or the nodata value."""
        bad = ~np.isfinite(values)
        if self.nodata is not None:
            bad |= values == self.nodata
        return bad

    def nodata_cells(self, band, row0, col0, rows, cols):
        """True on the cells of the window without data: nodata_of, and the band's mask band
        (as read_raster)."""
        bad = self.nodata_of(band.ReadAsArray(col0, row0, cols, rows).astype(np.float64))
        if not band.GetMaskFlags() & gdal.GMF_ALL_VALID:
            bad |= band.GetMaskBand().ReadAsArray(col0, row0, cols, rows) == 0
        return bad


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


def _on_grid(ds, target, src_wkt):
    """True when the dataset ``ds`` (CRS ``src_wkt``) lies on the grid of ``target`` (a
    RasterGrid): no grid_differences between them."""
    return not _differences((ds.RasterXSize, ds.RasterYSize), ds.GetGeoTransform(), src_wkt,
                            (target.width, target.height), target.geotransform,
                            target.crs_wkt)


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
    if _on_grid(ds, target, src_wkt):
        # already on the target's grid (the usual coverage, cut from the DEM's): its values
        # as they are, valid where GDAL's mask of the band says so (its nodata value, alpha
        # band or mask), which is what the warp below would give, without resampling
        with _gdal_exceptions():
            src = ds.GetRasterBand(band)
            array = src.ReadAsArray().astype(np.float64)
            valid = (src.GetMaskBand().ReadAsArray() > 0) & np.isfinite(array)
        array[~valid] = np.nan
        return array, valid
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


#: Extensions offered when an output cannot be written in the format its name asks for: the
#: common formats a GIS reads, in this order (only those that can hold the output are named).
COMMON_EXTENSIONS = ("tif", "img", "asc", "sdat", "bil")

#: Creation options of the GeoTIFFs (the default format, and the format of .tif / .tiff).
#: NUM_THREADS: the tiles compressed on every core (the same bytes, in about 60 % of the time).
_GTIFF_OPTIONS = ["COMPRESS=DEFLATE", "TILED=YES", "BIGTIFF=IF_SAFER", "NUM_THREADS=ALL_CPUS"]

_TYPE_NAMES = {gdal.GDT_Byte: "8-bit integers", gdal.GDT_Int16: "16-bit integers",
               gdal.GDT_UInt16: "16-bit integers", gdal.GDT_Int32: "32-bit integers",
               gdal.GDT_UInt32: "32-bit integers", gdal.GDT_Float32: "32-bit reals",
               gdal.GDT_Float64: "64-bit reals"}


def extension(path):
    """The extension of ``path`` in lower case without the dot ("" for none)."""
    return os.path.splitext(os.fspath(path))[1].lower().lstrip(".")


def raster_driver(path):
    """The GDAL driver writing rasters named like ``path``, or None if no driver knows its
    extension.

    A path without an extension is written as GeoTIFF (what QGIS reads without one). Otherwise
    the driver is the first GDAL raster driver (in GDAL's registration order, so GTiff for
    .tif before COG) that lists the extension in DMD_EXTENSIONS and can create files (Create,
    or CreateCopy only, as AAIGrid for .asc).
    """
    ext = extension(path)
    if not ext:
        return gdal.GetDriverByName("GTiff")
    for i in range(gdal.GetDriverCount()):
        driver = gdal.GetDriver(i)
        meta = driver.GetMetadata() or {}
        if meta.get(gdal.DCAP_RASTER) != "YES":
            continue
        if meta.get(gdal.DCAP_CREATE) != "YES" and meta.get(gdal.DCAP_CREATECOPY) != "YES":
            continue
        if ext in (meta.get(gdal.DMD_EXTENSIONS) or "").lower().split():
            return driver
    return None


def _write_dataset(driver, filename, bands, band_names, grid, nodata, dtype):
    """Write the bands with ``driver`` to ``filename`` (and the side files the format has).

    Drivers that cannot Create (AAIGrid and other CreateCopy-only formats) get an in-memory
    dataset copied with CreateCopy (strict: a format that cannot hold the bands, data type or
    nodata fails rather than writing something else)."""
    can_create = driver.GetMetadataItem(gdal.DCAP_CREATE) == "YES"
    if can_create:
        options = _GTIFF_OPTIONS if driver.ShortName == "GTiff" else []
        ds = driver.Create(filename, grid.width, grid.height, len(bands), dtype,
                           options=options)
    else:
        ds = gdal.GetDriverByName("MEM").Create("", grid.width, grid.height, len(bands), dtype)
    if ds is None:
        raise RuntimeError("{} could not create the file".format(driver.ShortName))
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
    if not can_create:
        out = driver.CreateCopy(filename, ds, strict=1)
        if out is None:
            raise RuntimeError("{} could not write the file".format(driver.ShortName))
        out.FlushCache()
        out = None
    ds.FlushCache()
    ds = None  # closing the dataset is what writes the file completely


def _format_name(driver, ext):
    if not ext or "(." in driver.LongName:
        return driver.LongName
    return "{} (.{})".format(driver.LongName, ext)


def _probe(driver, ext, n_bands, dtype, nodata):
    """None if ``driver`` writes a small raster of ``n_bands`` bands of ``dtype`` that GDAL
    reads back with as many bands, else the reason (GDAL's message)."""
    grid = RasterGrid(np.zeros((3, 3)), (0.0, 1.0, 0.0, 3.0, 0.0, -1.0))
    folder = tempfile.mkdtemp(prefix="rockgis-format-")
    filename = os.path.join(folder, "probe" + ("." + ext if ext else ""))
    try:
        with _gdal_exceptions():
            _write_dataset(driver, filename, [np.zeros((3, 3))] * n_bands,
                           ["b{}".format(i) for i in range(n_bands)], grid, nodata, dtype)
            back = gdal.Open(filename)
            count = back.RasterCount
            back = None
        if count != n_bands:
            return "it reads back {} band(s) instead of {}".format(count, n_bands)
        return None
    except (RuntimeError, TypeError, ValueError, AttributeError) as exc:
        reason = str(exc).replace(filename + ": ", "").replace(filename, "the file")
        return " ".join(reason.split()).rstrip(". ") or "GDAL failed"
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def formats_that_fit(n_bands, dtype=gdal.GDT_Float32, nodata=None):
    """The COMMON_EXTENSIONS formats that can hold ``n_bands`` bands of ``dtype``, as a
    readable list ("GeoTIFF (.tif), ...")."""
    names = []
    for ext in COMMON_EXTENSIONS:
        driver = raster_driver("x." + ext)
        if driver is not None and _probe(driver, ext, n_bands, dtype, nodata) is None:
            names.append(_format_name(driver, ext))
    return ", ".join(names)


def check_raster_format(path, name, n_bands=1, dtype=gdal.GDT_Float32, nodata=None):
    """Raise QgsProcessingException naming the output ``name`` unless the format that the
    extension of ``path`` names can hold ``n_bands`` bands of ``dtype`` (with ``nodata``).

    A dry run: a 3 x 3 raster is written in a temporary folder with the driver write_raster
    will use, and read back. Called before any work, so an output the format cannot hold (the
    three bands of the energy raster as .asc, a .png of real numbers) or an unknown extension
    is refused before the run rather than after it."""
    ext = extension(path)
    driver = raster_driver(path)
    bands_text = "{} band{} of {}".format(n_bands, "" if n_bands == 1 else "s",
                                          _TYPE_NAMES.get(dtype, gdal.GetDataTypeName(dtype)))
    if driver is None:
        raise QgsProcessingException(
            "{}: no raster format is known for the extension '.{}' of '{}'; name the file "
            "with the extension of a format GDAL writes, such as {}.".format(
                name, ext, path, formats_that_fit(n_bands, dtype, nodata)))
    reason = _probe(driver, ext, n_bands, dtype, nodata)
    if reason is not None:
        raise QgsProcessingException(
            "{}: the {} format cannot hold this output ({}): {}. Name '{}' with the extension "
            "of a format that can, such as {}.".format(
                name, _format_name(driver, ext), bands_text, reason, path,
                formats_that_fit(n_bands, dtype, nodata)))


def write_raster(path, bands, band_names, grid, nodata=None, dtype=gdal.GDT_Float32):
    """Write ``bands`` (2-D arrays of the shape of ``grid``) to ``path``, in the format its
    extension names (:func:`raster_driver`: GeoTIFF for .tif or no extension, Esri ASCII grid
    for .asc, SAGA for .sdat, ...), with the format's side files (.prj, .sgrd, .aux.xml).

    Band ``i`` gets the description ``band_names[i]`` and, if ``nodata`` is given, every band
    gets that nodata value, where the format keeps them; cells that are non-finite or nodata in
    ``grid`` are written as ``nodata``. The files are written in a temporary folder next to
    ``path``, then renamed into place (the main file last), so ``path`` never holds a
    half-written raster; on failure nothing is left behind and QgsProcessingException is
    raised. An extension no GDAL driver writes, or a format that cannot hold the bands (several
    bands as .asc), raises QgsProcessingException too (check_raster_format tells it before the
    run).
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
    driver = raster_driver(path)
    if driver is None:
        raise QgsProcessingException(
            "Cannot write the raster '{}': no raster format is known for the extension '.{}'."
            .format(path, extension(path)))
    # Same folder, so os.replace is an atomic rename; names GDAL creates itself, so the files
    # get the usual permissions (mkstemp would make them private). The folder keeps the
    # basename, so the side files get the names they must have next to the main file.
    tmp_folder = os.path.join(folder, ".{}.{}.tmp".format(os.path.basename(path),
                                                          uuid.uuid4().hex))
    try:
        os.mkdir(tmp_folder)
        tmp = os.path.join(tmp_folder, os.path.basename(path))
        with _gdal_exceptions():
            _write_dataset(driver, tmp, bands, band_names, grid, nodata, dtype)
        main = os.path.basename(path)
        names = sorted(os.listdir(tmp_folder), key=lambda n: (n == main, n))
        if main not in names:
            raise RuntimeError("{} wrote no file named {}".format(driver.ShortName, main))
        for name in names:
            os.replace(os.path.join(tmp_folder, name), os.path.join(folder, name))
        os.rmdir(tmp_folder)
    except (RuntimeError, OSError, TypeError, ValueError, AttributeError) as exc:
        shutil.rmtree(tmp_folder, ignore_errors=True)
        raise QgsProcessingException("Cannot write the raster '{}' ({}).".format(
            path, " ".join(str(exc).split()))) from exc
    return path
