"""Density polygons of a stop-count raster, tile by tile: memory bounded by a tile, not by the grid.

For regional runs (grids of 100 million cells and more) the stop counts come as a tiled
GeoTIFF on the DEM's grid (one count of stopped pieces per cell), too large for the whole-grid
work of :func:`rockgis_plugin.density.density_polygons`. :func:`tiled_density_polygons` turns
that raster into the same polygons:

1. Pass 1, tile by tile: the tile is read with a halo of the kernel radius (zeros outside the
   raster) and smoothed with ``scipy.ndimage.gaussian_filter`` (mode "constant", truncate
   4.0); the tile's part is divided by the cell area and written into a temporary sparse
   Float64 GeoTIFF. Tiles whose window holds no count are skipped (their density is zero).
   Only the density and count of the cells holding a count are kept in memory (at most one
   value per stopped piece).
2. The thresholds come from ``rockfall.density.level_thresholds`` on those cells.
3. Pass 2, over the tiles with density: a temporary sparse Byte "level" raster (i + 1 in the
   cells of the smallest region i containing the cell, 0 outside), and the share of the
   smoothed surface each region holds.
4. One ``gdal.Polygonize`` of the level band (4-connected, the band as its own mask) into an
   in-memory OGR layer; region i is the union of the polygons of levels 1 to i + 1.

The result matches ``density_polygons`` of the same points on a grid whose cells are the
DEM's (the same smoothed values to the last bit, since the Gaussian filter is separable and
each tile's window holds the kernel radius on both axes; the same thresholds; the same
regions), provided the points lie far enough inside the raster that the kernel is not cut
at its edge (``density_polygons`` chooses its grid with a margin around the points). The
temporary files are removed before returning.
"""

import math
import os
import shutil
import tempfile

import numpy as np
from osgeo import gdal, ogr, osr
from qgis.core import QgsGeometry, QgsProcessingException
from scipy.ndimage import gaussian_filter

from .raster_io import _gdal_exceptions

from ..rockfall.density import KERNEL_TRUNCATE, check_percentages, level_thresholds

#: Most percentages one call can take: the level raster is Byte, 0 is "outside".
MAX_LEVELS = 255

#: Creation options of the temporary rasters: tiled, and blocks never written take no space.
_TEMP_OPTIONS = ["TILED=YES", "SPARSE_OK=TRUE", "BIGTIFF=IF_SAFER"]

#: Largest block side (cells) of the temporary rasters.
_BLOCK = 256

#: Progress (0-100) at the end of each step: pass 1, pass 2, tracing, then the unions.
_PASS1_END, _PASS2_END, _TRACE_END = 40.0, 65.0, 80.0


def kernel_radius(sigma):
    """Radius in cells of the kernel scipy's gaussian_filter uses for ``sigma`` (cells) on one
    axis: int(truncate * sigma + 0.5), and none when scipy skips the axis (sigma <= 1e-15)."""
    if sigma <= 1e-15:
        return 0
    return int(KERNEL_TRUNCATE * float(sigma) + 0.5)


def _tiles(rows, cols, tile):
    """(row0, col0, rows, cols) of the tiles of a rows x cols grid, row-major."""
    for row0 in range(0, rows, tile):
        for col0 in range(0, cols, tile):
            yield row0, col0, min(tile, rows - row0), min(tile, cols - col0)


class CountRaster:
    """Band 1 of a stop-count raster (north-up, read window by window).

    Cells equal to the band's nodata value (if it has one) count as no stop. Raises
    QgsProcessingException when the file cannot be opened or is not a north-up grid.
    Attributes: path, rows, cols, geotransform, crs_wkt, cell_w, cell_h (m).
    """

    def __init__(self, path):
        self.path = os.fspath(path)
        try:
            with _gdal_exceptions():
                ds = gdal.Open(self.path, gdal.GA_ReadOnly)
        except RuntimeError as err:
            raise QgsProcessingException("Density polygons: cannot open the count raster "
                                         "'{}' ({}).".format(self.path, err)) from err
        if ds is None:
            raise QgsProcessingException("Density polygons: cannot open the count raster "
                                         "'{}'.".format(self.path))
        x0, cell_w, rot_x, y0, rot_y, cell_h = ds.GetGeoTransform()
        if rot_x != 0 or rot_y != 0 or cell_w <= 0 or cell_h >= 0:
            raise QgsProcessingException(
                "Density polygons: the count raster '{}' is not a north-up grid "
                "(geotransform {}); warp it first (e.g. gdalwarp).".format(
                    self.path, ds.GetGeoTransform()))
        self._ds = ds
        self._band = ds.GetRasterBand(1)
        self._nodata = self._band.GetNoDataValue()
        self.rows = ds.RasterYSize
        self.cols = ds.RasterXSize
        self.geotransform = ds.GetGeoTransform()
        self.crs_wkt = ds.GetProjection()
        self.cell_w = float(cell_w)
        self.cell_h = float(-cell_h)

    @property
    def cell_area(self):
        """Area of one cell (m2)."""
        return self.cell_w * self.cell_h

    def sigma(self, bandwidth_m):
        """Standard deviation of the kernel in cells, per axis (rows, columns)."""
        return (float(bandwidth_m) / self.cell_h, float(bandwidth_m) / self.cell_w)

    def read(self, row0, col0, rows, cols):
        """Counts (float64 rows x cols) of a window that may reach beyond the raster: only the
        part inside the raster is read, the rest is zero (mode "constant" at the edge)."""
        out = np.zeros((rows, cols), dtype=np.float64)
        r0, r1 = max(row0, 0), min(row0 + rows, self.rows)
        c0, c1 = max(col0, 0), min(col0 + cols, self.cols)
        if r0 >= r1 or c0 >= c1:
            return out
        with _gdal_exceptions():
            part = self._band.ReadAsArray(c0, r0, c1 - c0, r1 - r0, buf_type=gdal.GDT_Float64)
        if part is None:
            raise RuntimeError(gdal.GetLastErrorMsg() or "reading failed")
        if self._nodata is not None:
            part[part == self._nodata] = 0.0
        if not np.all(np.isfinite(part)) or np.any(part < 0):
            raise QgsProcessingException(
                "Density polygons: the count raster '{}' holds negative or non-finite counts "
                "(rows {}-{}, columns {}-{}).".format(self.path, r0, r1 - 1, c0, c1 - 1))
        out[r0 - row0:r1 - row0, c0 - col0:c1 - col0] = part
        return out

    def density_tile(self, row0, col0, rows, cols, bandwidth_m):
        """(density, counts) of a tile, float64 rows x cols, or None when the tile's window
        (the tile and the kernel radius around it) holds no count, so the density is zero.

        The density is the counts smoothed with ``gaussian_filter`` (sigma
        ``self.sigma(bandwidth_m)``, mode "constant", truncate 4.0) divided by the cell area:
        the values of the whole-grid filter, to the last bit (each pass of the separable
        filter computes a cell from the values within the radius only, the same way wherever
        the cell lies, and the window holds them).
        """
        sigma = self.sigma(bandwidth_m)
        halo_r, halo_c = kernel_radius(sigma[0]), kernel_radius(sigma[1])
        window = self.read(row0 - halo_r, col0 - halo_c, rows + 2 * halo_r, cols + 2 * halo_c)
        if not window.any():
            return None
        smoothed = gaussian_filter(window, sigma=sigma, mode="constant", cval=0.0,
                                   truncate=KERNEL_TRUNCATE)
        inner = (slice(halo_r, halo_r + rows), slice(halo_c, halo_c + cols))
        return smoothed[inner] / self.cell_area, window[inner].copy()

    def release(self):
        """Drop the blocks GDAL keeps in its cache for this band (they are read once)."""
        self._band.FlushCache()

    def close(self):
        self._band = None
        self._ds = None


def _create(path, like, dtype, tile):
    """An empty sparse tiled GeoTIFF on the grid of ``like`` (a CountRaster)."""
    options = list(_TEMP_OPTIONS)
    block = min(tile, _BLOCK)
    if block % 16 == 0:  # GeoTIFF tiles are multiples of 16; else GDAL's default (256)
        options += ["BLOCKXSIZE={}".format(block), "BLOCKYSIZE={}".format(block)]
    ds = gdal.GetDriverByName("GTiff").Create(path, like.cols, like.rows, 1, dtype, options)
    if ds is None:
        raise RuntimeError(gdal.GetLastErrorMsg() or "cannot create {}".format(path))
    ds.SetGeoTransform(like.geotransform)
    if like.crs_wkt:
        ds.SetProjection(like.crs_wkt)
    return ds


class _Progress:
    """Progress and cancel of an optional QgsProcessingFeedback."""

    def __init__(self, feedback):
        self.feedback = feedback

    def canceled(self):
        return self.feedback is not None and self.feedback.isCanceled()

    def set(self, value):
        if self.feedback is not None:
            self.feedback.setProgress(float(value))


def tiled_density_polygons(count_path, bandwidth_m, percentages, work_folder, tile=1024,
                           feedback=None):
    """Polygons enclosing the given percentages of the stops counted in a raster.

    count_path: a single-band GeoTIFF (north-up, any cell size, CRS in the file) of the
    number of stopped pieces in each cell; cells never written (or nodata) count as 0.
    bandwidth_m: standard deviation (m) of the Gaussian smoothing (0: none), bandwidth_m /
    cell size in cells on each axis. percentages in (0, 100]. work_folder: where the
    temporary rasters go (created if missing; removed before returning, also on error).
    tile: the side (cells) of the tiles, which bounds the memory used (about
    (tile + 2 x kernel radius) squared float64 values a few times over, plus one density and
    one count per cell holding a count).

    Returns what :func:`rockgis_plugin.density.density_polygons` returns for the same points
    on a grid of the raster's cells: one dict per percentage, ascending, with ``percent``,
    ``area_m2``, ``geometry`` (a multipolygon QgsGeometry of the whole region; regions nest),
    ``achieved_percent`` (share of the counts the region holds, >= percent),
    ``density_percent`` (share of the smoothed surface it holds) and ``threshold`` (density,
    stops per m2, at the region's edge); here also ``cells`` (number of cells of the region).
    An empty list when the raster holds no count. When ``feedback`` is cancelled: an empty
    list before the tracing, else the regions done so far. Raises QgsProcessingException for
    bad percentages or bandwidth, a raster that cannot be read, or a GDAL failure.
    """
    try:
        pct = check_percentages(percentages)
    except ValueError as err:
        raise QgsProcessingException("Density polygons: {}".format(err)) from err
    if pct.size > MAX_LEVELS:
        raise QgsProcessingException("Density polygons: at most {} percentages (got {})."
                                     .format(MAX_LEVELS, pct.size))
    if not (math.isfinite(float(bandwidth_m)) and float(bandwidth_m) >= 0):
        raise QgsProcessingException("Density polygons: the bandwidth must be zero or "
                                     "positive (got {}).".format(bandwidth_m))
    tile = int(tile)
    if tile < 1:
        raise QgsProcessingException("Density polygons: the tile size must be at least 1 "
                                     "cell (got {}).".format(tile))
    source = CountRaster(count_path)
    temp = None
    try:
        os.makedirs(work_folder, exist_ok=True)
        temp = tempfile.mkdtemp(prefix="rockgis_density_", dir=work_folder)
        with _gdal_exceptions():
            return _polygons(source, float(bandwidth_m), pct, temp, tile, _Progress(feedback))
    except (RuntimeError, OSError) as err:
        raise QgsProcessingException(
            "Density polygons of '{}': GDAL or the file system failed in the work folder "
            "'{}' ({}).".format(source.path, work_folder, err)) from err
    finally:
        source.close()
        if temp is not None:
            shutil.rmtree(temp, ignore_errors=True)


def _polygons(source, bandwidth_m, pct, temp, tile, progress):
    """The work of tiled_density_polygons, GDAL exceptions on; the temporary files in ``temp``
    (the caller removes them)."""
    tiles = list(_tiles(source.rows, source.cols, tile))
    density_ds = _create(os.path.join(temp, "density.tif"), source, gdal.GDT_Float64, tile)
    level_ds = density_band = level_band = None
    try:
        # Pass 1: smooth tile by tile, keep the density and count of the cells with counts.
        density_band = density_ds.GetRasterBand(1)
        with_density, dens_parts, count_parts, index_parts = [], [], [], []
        total = 0.0
        for n, (row0, col0, rows, cols) in enumerate(tiles):
            if progress.canceled():
                return []
            result = source.density_tile(row0, col0, rows, cols, bandwidth_m)
            if result is not None:
                dens, counts = result
                density_band.WriteArray(dens, col0, row0)
                total += float(dens.sum())
                with_density.append((row0, col0, rows, cols))
                rr, cc = np.nonzero(counts > 0)
                if rr.size:
                    dens_parts.append(dens[rr, cc])
                    count_parts.append(counts[rr, cc])
                    index_parts.append((rr + row0).astype(np.int64) * source.cols + cc + col0)
                # Write the tile out and free GDAL's cache: memory stays bounded by a tile.
                density_band.FlushCache()
            source.release()
            progress.set(_PASS1_END * (n + 1) / len(tiles))
        if not count_parts:
            return []
        # The grid's row-major order, so that even the rounding matches the whole grid's.
        order = np.argsort(np.concatenate(index_parts), kind="stable")
        dens_cells = np.concatenate(dens_parts)[order]
        count_cells = np.concatenate(count_parts)[order]
        del dens_parts, count_parts, index_parts, order
        try:
            pct, thresholds, achieved = level_thresholds(dens_cells, count_cells, pct)
        except ValueError as err:
            raise QgsProcessingException("Density polygons: {}".format(err)) from err
        del dens_cells, count_cells

        # Pass 2: the level raster and the share of the surface in each region.
        level_ds = _create(os.path.join(temp, "level.tif"), source, gdal.GDT_Byte, tile)
        level_band = level_ds.GetRasterBand(1)
        cells = np.zeros(pct.size, dtype=np.int64)
        dens_in = np.zeros(pct.size)
        for n, (row0, col0, rows, cols) in enumerate(with_density):
            if progress.canceled():
                return []
            dens = density_band.ReadAsArray(col0, row0, cols, rows, buf_type=gdal.GDT_Float64)
            level = np.zeros(dens.shape, dtype=np.uint8)
            # Largest share first, so that smaller (inner) regions overwrite the level.
            for i in range(pct.size - 1, -1, -1):
                inside = dens >= thresholds[i]
                level[inside] = i + 1
                cells[i] += int(np.count_nonzero(inside))
                dens_in[i] += float(dens[inside].sum())
            if level.any():
                level_band.WriteArray(level, col0, row0)
            level_band.FlushCache()
            density_band.FlushCache()
            progress.set(_PASS1_END + (_PASS2_END - _PASS1_END) * (n + 1) / len(with_density))
        density_band = density_ds = None
        level_band.FlushCache()

        parts = _trace(level_band, source.crs_wkt, pct.size, progress)
        level_band = None
    finally:
        # Close the rasters (a band keeps its dataset open) before the caller removes them.
        density_band = level_band = density_ds = level_ds = None  # noqa: F841
    if parts is None:
        return []

    results = []
    region = None
    for i, percent in enumerate(pct):
        if progress.canceled():
            break
        pieces = parts[i] + ([region] if region is not None else [])
        geometry = (QgsGeometry.unaryUnion(pieces) if len(pieces) > 1
                    else QgsGeometry(pieces[0]))
        geometry.convertToMultiType()
        region = geometry
        results.append({
            "percent": float(percent),
            "area_m2": float(geometry.area()),
            "geometry": geometry,
            "achieved_percent": float(achieved[i]),
            "density_percent": float(100.0 * dens_in[i] / total),
            "threshold": float(thresholds[i]),
            "cells": int(cells[i]),
        })
        progress.set(_TRACE_END + (100.0 - _TRACE_END) * (i + 1) / pct.size)
    return results


def _trace(level_band, crs_wkt, n_levels, progress):
    """Polygons of the level band (one gdal.Polygonize, 4-connected, the band as its own
    mask) as QgsGeometry lists, one per level 1..n_levels; None if cancelled."""
    srs = None
    if crs_wkt:
        srs = osr.SpatialReference()
        srs.ImportFromWkt(crs_wkt)
    source = ogr.GetDriverByName("Memory").CreateDataSource("density")
    layer = source.CreateLayer("level", srs, ogr.wkbPolygon)
    layer.CreateField(ogr.FieldDefn("level", ogr.OFTInteger))

    rows = level_band.YSize
    flushed = [0]

    def callback(complete, _message, _data):
        # Polygonize reads the band line by line, from north to south, through GDAL's block
        # cache, which would keep the whole band (one byte a cell) up to GDAL_CACHEMAX; the
        # blocks read are dropped every block height or so (the callback comes every 1 % of
        # the lines in GDAL 3.6), so the cache holds a few rows of blocks at a time.
        row = int(complete * rows)
        if row - flushed[0] >= _BLOCK:
            level_band.FlushCache()
            flushed[0] = row
        progress.set(_PASS2_END + (_TRACE_END - _PASS2_END) * complete)
        return 0 if progress.canceled() else 1

    try:
        err = gdal.Polygonize(level_band, level_band, layer, 0, [], callback=callback)
    except RuntimeError:
        if progress.canceled():
            return None
        raise
    if progress.canceled():
        return None
    if err != 0:
        raise RuntimeError("Polygonize error {}: {}".format(err, gdal.GetLastErrorMsg()))
    parts = [[] for _ in range(n_levels)]
    for feature in layer:
        geom = QgsGeometry()
        geom.fromWkb(bytes(feature.GetGeometryRef().ExportToWkb()))
        parts[feature.GetField(0) - 1].append(geom)
    return parts
