"""rockgis:sourceareas - release points from the steep cells of a DEM (slope-angle method).

The DEM is read strip by strip (GDAL computes its slope into a temporary tiled GeoTIFF), so a
regional DEM of hundreds of millions of cells needs memory for a strip, not the grid."""

import os
import shutil
import tempfile

import numpy as np
from osgeo import gdal, ogr, osr
from qgis.core import (
    QgsFeature,
    QgsFeatureRequest,
    QgsFeatureSink,
    QgsGeometry,
    QgsPointXY,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
)

from ..rockfall.sources import block_candidates, block_cells, spaced_points
from ..rockgis_plugin.compat import (GEOMETRY_POINT, NUMBER_DOUBLE, NUMBER_INTEGER,
                                     QT_TRANSLATE_NOOP, SOURCE_POINT, SOURCE_POLYGON,
                                     make_fields)
from ..rockgis_plugin.crs_scale import require_metric_crs
from ..rockgis_plugin.outputs import check_destinations
from ..rockgis_plugin.raster_io import FileGrid, _open
from .base import RockGISAlgorithm

#: The fields of OUTPUT; n_blocks, volume and height are those simulaterockfall's SOURCES read.
OUTPUT_FIELDS = [("n_blocks", "int"), ("volume", "double"), ("height", "double"),
                 ("slope_deg", "double")]

#: Cells read at a time (a strip of whole thinning blocks of about this many cells).
STRIP_CELLS = 4_000_000

#: GDAL block cache while sourceareas runs (restored after it).
GDAL_CACHE_BYTES = 128 * 1024 * 1024

#: Creation options of the temporary slope and mask rasters.
_TILED = ["TILED=YES", "COMPRESS=DEFLATE", "BIGTIFF=IF_SAFER", "SPARSE_OK=TRUE"]


class SourceAreasAlgorithm(RockGISAlgorithm):
    ALG_ID = "sourceareas"
    ALG_NAME = QT_TRANSLATE_NOOP("RockGIS", "Source areas from the DEM")
    GROUP_ID = "simulation"
    GROUP = QT_TRANSLATE_NOOP("RockGIS", "Simulation")
    HELP = QT_TRANSLATE_NOOP(
        "RockGIS",
        "Release points from a DEM, as hazard indication maps derive them: the cells steeper "
        "than SLOPE_THRESHOLD (slope computed by GDAL, Horn's method), optionally only inside "
        "the MASK polygons (for example the rock outcrops of a geological map) and outside the "
        "EXCLUDE polygons (forest, buildings), thinned to one point per SPACING (the steepest "
        "cell of each SPACING x SPACING block, no two points closer than SPACING). The points "
        "carry the fields n_blocks, volume, height (read by the SOURCES of Simulate rockfall) "
        "and slope_deg. The default threshold of 45 degrees is the usual one of the slope-angle "
        "distribution method (Loye, Jaboyedoff and Pedrazzini 2009, Nat. Hazards Earth Syst. "
        "Sci. 9, 1643-1653: about 40-50 "
        "degrees depending on the DEM): a default to adapt to the DEM's "
        "resolution, steeper thresholds for finer DEMs. The DEM must be in a projected CRS in "
        "metres. The cells of the DEM's outer ring are never sources (a release point needs "
        "the cells around it). The DEM is read strip by strip, so regional DEMs of hundreds "
        "of millions of cells need no more memory than a strip.")

    DEM = "DEM"
    SLOPE_THRESHOLD = "SLOPE_THRESHOLD"
    MASK = "MASK"
    EXCLUDE = "EXCLUDE"
    SPACING = "SPACING"
    N_BLOCKS = "N_BLOCKS"
    BLOCK_VOLUME = "BLOCK_VOLUME"
    RELEASE_HEIGHT = "RELEASE_HEIGHT"
    OUTPUT = "OUTPUT"

    def initAlgorithm(self, config=None):
        self.add_parameter(
            QgsProcessingParameterRasterLayer(self.DEM, self.tr("DEM")),
            self.tr("Digital elevation model (band 1, heights in m) in a projected CRS in "
                    "metres; the slope is computed on its grid."))
        self.add_parameter(
            QgsProcessingParameterNumber(self.SLOPE_THRESHOLD, self.tr("Slope threshold (deg)"),
                                         NUMBER_DOUBLE, 45.0),
            self.tr("Cells steeper than this slope (degrees, between 0 and 90) are source "
                    "cells. 45 degrees is the usual value of the literature (Loye et al. 2009: "
                    "about 40-50 degrees depending on the DEM); adapt it to the DEM's "
                    "resolution."))
        self.add_parameter(
            QgsProcessingParameterFeatureSource(self.MASK, self.tr("Only inside (mask)"),
                                                [SOURCE_POLYGON], optional=True),
            self.tr("Optional polygons (for example rock outcrops of a geological map): only "
                    "cells whose centre lies inside them are sources. Reprojected to the DEM's "
                    "CRS."))
        self.add_parameter(
            QgsProcessingParameterFeatureSource(self.EXCLUDE, self.tr("Not inside (exclude)"),
                                                [SOURCE_POLYGON], optional=True),
            self.tr("Optional polygons (forest, buildings): cells whose centre lies inside them "
                    "are no sources. Reprojected to the DEM's CRS."))
        self.add_parameter(
            QgsProcessingParameterNumber(self.SPACING, self.tr("Point spacing (m)"),
                                         NUMBER_DOUBLE, 10.0),
            self.tr("Least distance (m) between two release points, above 0: one point per "
                    "block of SPACING x SPACING, the steepest source cell of the block. The DEM "
                    "cell size keeps every source cell."))
        self.add_parameter(
            QgsProcessingParameterNumber(self.N_BLOCKS, self.tr("Blocks per point (n_blocks)"),
                                         NUMBER_INTEGER, 10, minValue=1),
            self.tr("Value of the n_blocks field of every point: the blocks Simulate rockfall "
                    "releases from it."))
        self.add_parameter(
            QgsProcessingParameterNumber(self.BLOCK_VOLUME, self.tr("Block volume (m3)"),
                                         NUMBER_DOUBLE, 1.0, minValue=1e-9),
            self.tr("Value of the volume field (m3) of every point."))
        self.add_parameter(
            QgsProcessingParameterNumber(self.RELEASE_HEIGHT,
                                         self.tr("Release height above ground (m)"),
                                         NUMBER_DOUBLE, 1.0, minValue=0.0),
            self.tr("Value of the height field (m above the ground) of every point: blocks "
                    "detached from the cliff start close to it."))
        self.add_parameter(
            QgsProcessingParameterFeatureSink(self.OUTPUT, self.tr("Release points"),
                                              SOURCE_POINT),
            self.tr("One point per kept source cell (its centre), in the DEM's CRS, with the "
                    "fields n_blocks, volume, height and slope_deg: the SOURCES of Simulate "
                    "rockfall."))
        self.addOutput(QgsProcessingOutputNumber(
            "SOURCE_AREA_M2", self.tr("Source area (m2, steep cells kept by the masks)")))
        self.addOutput(QgsProcessingOutputNumber("N_POINTS", self.tr("Number of points")))

    # -----------------------------------------------------------------------------------------
    def _check_numbers(self, parameters, context):
        threshold = self.parameterAsDouble(parameters, self.SLOPE_THRESHOLD, context)
        if not 0.0 < threshold < 90.0:
            raise QgsProcessingException(
                "SLOPE_THRESHOLD is {:g} degrees; it must lie between 0 and 90 (45 is the "
                "usual value).".format(threshold))
        spacing = self.parameterAsDouble(parameters, self.SPACING, context)
        if not spacing > 0.0:
            raise QgsProcessingException(
                "SPACING is {:g} m; it must be above 0 (the DEM cell size keeps every source "
                "cell).".format(spacing))
        return threshold, spacing

    def checkParameterValues(self, parameters, context):
        ok, message = super().checkParameterValues(parameters, context)
        if not ok:
            return ok, message
        try:
            self._check_numbers(parameters, context)
        except QgsProcessingException as err:
            return False, str(err)
        return True, ""

    def processAlgorithm(self, parameters, context, feedback):
        threshold, spacing = self._check_numbers(parameters, context)
        layer = self.parameterAsRasterLayer(parameters, self.DEM, context)
        if layer is None:
            raise QgsProcessingException(self.invalidRasterError(parameters, self.DEM))
        require_metric_crs(layer.crs(), "DEM", layer.extent(), "DEM")
        masks = []
        for key in (self.MASK, self.EXCLUDE):
            source = self.parameterAsSource(parameters, key, context)
            if source is None and parameters.get(key):
                raise QgsProcessingException(self.invalidSourceError(parameters, key))
            masks.append(source)
        n_blocks = self.parameterAsInt(parameters, self.N_BLOCKS, context)
        volume = self.parameterAsDouble(parameters, self.BLOCK_VOLUME, context)
        height = self.parameterAsDouble(parameters, self.RELEASE_HEIGHT, context)
        check_destinations(self, parameters, context, [self.OUTPUT])

        work = tempfile.mkdtemp(prefix="rockgis-sources-")
        cache = gdal.GetCacheMax()
        try:
            # GDAL's block cache (5 % of the RAM by default) would fill with the slope's and
            # the masks' blocks: a strip's worth is enough
            gdal.SetCacheMax(min(cache, GDAL_CACHE_BYTES))
            grid, n_steep, cells, (rows, cols, slopes) = self._source_cells(
                layer, threshold, spacing, masks, context, feedback, work)
        finally:
            gdal.SetCacheMax(cache)
            shutil.rmtree(work, ignore_errors=True)
        summary = {"cells": cells, "area_m2": float(cells * grid.cell_w * grid.cell_h),
                   "n_points": int(rows.size)}
        if feedback.isCanceled():
            raise self.cancelled()
        feedback.setProgress(70.0)

        fields = make_fields(OUTPUT_FIELDS)
        sink, dest = self.parameterAsSink(parameters, self.OUTPUT, context, fields,
                                          GEOMETRY_POINT, layer.crs())
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.OUTPUT))
        xs = grid.x_min + (cols + 0.5) * grid.cell_w
        ys = grid.y_max - (rows + 0.5) * grid.cell_h
        for k in range(rows.size):
            if k % 1000 == 0:
                if feedback.isCanceled():
                    raise self.cancelled()
                feedback.setProgress(70.0 + 30.0 * k / rows.size)
            feature = QgsFeature(fields)
            feature.setGeometry(QgsGeometry.fromPointXY(QgsPointXY(float(xs[k]),
                                                                   float(ys[k]))))
            feature.setAttributes([n_blocks, volume, height, float(slopes[k])])
            sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
        del sink
        feedback.setProgress(100.0)
        feedback.pushInfo(
            "Source areas: {} cells steeper than {:g} degrees, {} kept by the masks ({:.1f} m2, "
            "{:.4g} ha); {} release points at a spacing of at least {:g} m.".format(
                n_steep, threshold, summary["cells"], summary["area_m2"],
                summary["area_m2"] / 1e4, summary["n_points"], spacing))
        return {self.OUTPUT: dest, "SOURCE_AREA_M2": summary["area_m2"],
                "N_POINTS": summary["n_points"]}

    # -----------------------------------------------------------------------------------------
    def _source_cells(self, layer, threshold, spacing, masks, context, feedback, work):
        """The DEM read strip by strip (never whole): its slope by gdal.DEMProcessing into a
        tiled GeoTIFF in ``work``, the masks rasterized there too, then per strip of whole
        thinning blocks the source cells and their block candidates
        (rockfall.sources.block_candidates), spaced at the end (spaced_points). Returns
        (grid, steep cells, source cells, (rows, cols, slopes) of the points)."""
        dem = _open(layer, "DEM")
        grid = FileGrid(dem, "DEM", layer.crs().toWkt())
        slope_ds = self._slope(dem, os.path.join(work, "slope.tif"))
        feedback.setProgress(30.0)
        if feedback.isCanceled():
            raise self.cancelled()
        burnt = []
        for key, source, inside in ((self.MASK, masks[0], True),
                                    (self.EXCLUDE, masks[1], False)):
            if source is not None:
                path = os.path.join(work, key.lower() + ".tif")
                burnt.append((self._rasterize(source, key, grid, layer.crs(), context,
                                              feedback, path), inside))
                if feedback.isCanceled():
                    raise self.cancelled()
        br, bc = block_cells(spacing, grid.cell_w, grid.cell_h)
        strip = br * max(1, (STRIP_CELLS // grid.width) // br)
        dem_band, slope_band = dem.GetRasterBand(1), slope_ds.GetRasterBand(1)
        slope_nodata = slope_band.GetNoDataValue()
        any_data = any_slope = False
        max_slope = -np.inf
        n_steep = cells = 0
        found = []
        for r0 in range(0, grid.height, strip):
            nr = min(strip, grid.height - r0)
            on_dem = ~grid.nodata_cells(dem_band, r0, 0, nr, grid.width)
            slope = slope_band.ReadAsArray(0, r0, grid.width, nr).astype(np.float64)
            bad = ~on_dem | ~np.isfinite(slope) | (slope < 0.0)
            if slope_nodata is not None:
                bad |= slope == slope_nodata
            slope[bad] = np.nan
            any_data = any_data or bool(on_dem.any())
            if not bad.all():
                any_slope = True
                max_slope = max(max_slope, float(np.nanmax(slope)))
            steep = ~bad & (slope > threshold)
            n_steep += int(steep.sum())
            # the DEM's outer ring is never a source: a release point needs the cells around
            # it (simulaterockfall's ground is bilinear between cell centres)
            steep[:, 0] = steep[:, -1] = False
            if r0 == 0:
                steep[0] = False
            if r0 + nr == grid.height:
                steep[-1] = False
            for ds, inside in burnt:
                mask = ds.GetRasterBand(1).ReadAsArray(0, r0, grid.width, nr) == 1
                steep &= mask if inside else ~mask
            cells += int(steep.sum())
            found.append(block_candidates(steep, slope, r0, br, bc))
            if feedback.isCanceled():
                raise self.cancelled()
            feedback.setProgress(30.0 + 30.0 * (r0 + nr) / grid.height)
        if not any_data:
            raise QgsProcessingException("DEM: every cell is nodata.")
        if not any_slope:
            raise QgsProcessingException("DEM: no cell has a slope (too much nodata).")
        if not n_steep:
            raise QgsProcessingException(
                "SLOPE_THRESHOLD: no cell of the DEM is steeper than {:g} degrees; the "
                "steepest slope is {:.2f} degrees. Lower SLOPE_THRESHOLD.".format(
                    threshold, max_slope))
        if not cells:
            raise QgsProcessingException(
                "MASK/EXCLUDE: none of the {} cells steeper than {:g} degrees lies inside MASK "
                "and outside EXCLUDE.".format(n_steep, threshold))
        rows, cols, slopes = (np.concatenate([f[i] for f in found]) for i in range(3))
        keep = spaced_points(rows, cols, slopes, (grid.height, grid.width), grid.cell_w,
                             grid.cell_h, spacing)
        return grid, n_steep, cells, (rows[keep], cols[keep], slopes[keep])

    @staticmethod
    def _slope(dem, path):
        """gdal.DEMProcessing's slope (degrees, Horn) of ``dem`` into the tiled GeoTIFF
        ``path``. A float DEM without a nodata value gets NaN as its nodata (through a VRT), so
        its NaN cells are holes to GDAL, as nodata cells are."""
        band = dem.GetRasterBand(1)
        source = dem
        floats = (gdal.GDT_Float32, gdal.GDT_Float64)
        if band.GetNoDataValue() is None and band.DataType in floats:
            source = gdal.Translate("", dem, format="VRT", bandList=[1], noData="nan")
        out = gdal.DEMProcessing(path, source, "slope", format="GTiff", band=1, scale=1.0,
                                 computeEdges=True, alg="Horn", creationOptions=_TILED)
        if out is None:
            raise QgsProcessingException("DEM: GDAL could not compute the slope ({})."
                                         .format(gdal.GetLastErrorMsg()))
        return out

    def _rasterize(self, source, key, grid, crs, context, feedback, path):
        """A Byte GeoTIFF ``path`` on the DEM's grid: 1 on the cells whose centre lies inside
        a polygon of ``source`` (transformed to the DEM's CRS ``crs``), 0 elsewhere; the open
        dataset."""
        if source.sourceCrs().isValid() and source.sourceCrs() != crs:
            feedback.pushInfo("{}: reprojected from {} to the DEM's CRS.".format(
                key, source.sourceCrs().authid() or source.sourceCrs().description()))
        request = QgsFeatureRequest()
        request.setDestinationCrs(crs, context.transformContext())
        srs = osr.SpatialReference()
        srs.ImportFromWkt(grid.crs_wkt)
        vector = ogr.GetDriverByName("Memory").CreateDataSource("")
        ogr_layer = vector.CreateLayer("mask", srs, ogr.wkbUnknown)
        count = 0
        for feature in source.getFeatures(request):
            geom = feature.geometry()
            if geom is None or geom.isNull() or geom.isEmpty():
                continue
            ogr_feature = ogr.Feature(ogr_layer.GetLayerDefn())
            ogr_feature.SetGeometry(ogr.CreateGeometryFromWkb(bytes(geom.asWkb())))
            ogr_layer.CreateFeature(ogr_feature)
            count += 1
        if count == 0:
            raise QgsProcessingException("{} holds no polygons.".format(key))
        target = gdal.GetDriverByName("GTiff").Create(path, grid.width, grid.height, 1,
                                                      gdal.GDT_Byte, _TILED)
        target.SetGeoTransform(grid.geotransform)
        target.SetProjection(grid.crs_wkt)
        target.GetRasterBand(1).Fill(0)
        gdal.RasterizeLayer(target, [1], ogr_layer, burn_values=[1])
        target.FlushCache()
        return target
