"""Density polygons: the regions holding given shares of the stop points, as QGIS geometries.

The grid work (histogram, Gaussian smoothing, thresholds) is ``rockfall.density``; this
adapter traces each region with GDAL (``gdal.Polygonize`` of a 0/1 mask band into an in-memory
OGR layer) and unites the pieces of a region into one multipolygon. Shared by
``rockgis:densitypolygons`` and the DENSITY_POLYGONS output of ``rockgis:simulaterockfall``.
"""

import numpy as np
from osgeo import gdal, ogr, osr
from qgis.core import QgsGeometry, QgsProcessingException

from ..rockfall.density import density_regions


def _trace_mask(mask, geotransform, crs_wkt):
    """Polygons of the cells where ``mask`` is 1, as a list of QgsGeometry (GDAL Polygonize).

    The mask band is its own mask, so the zero cells produce no polygon.
    """
    rows, cols = mask.shape
    raster = gdal.GetDriverByName("MEM").Create("", cols, rows, 1, gdal.GDT_Byte)
    raster.SetGeoTransform(geotransform)
    srs = None
    if crs_wkt:
        raster.SetProjection(crs_wkt)
        srs = osr.SpatialReference()
        srs.ImportFromWkt(crs_wkt)
    band = raster.GetRasterBand(1)
    band.WriteArray(mask.astype(np.uint8))
    source = ogr.GetDriverByName("Memory").CreateDataSource("density")
    layer = source.CreateLayer("region", srs, ogr.wkbPolygon)
    layer.CreateField(ogr.FieldDefn("inside", ogr.OFTInteger))
    err = gdal.Polygonize(band, band, layer, 0, [], callback=None)
    if err != 0:
        raise QgsProcessingException(
            "GDAL could not trace the density polygons (Polygonize error {}): {}"
            .format(err, gdal.GetLastErrorMsg()))
    parts = []
    for feature in layer:
        geom = QgsGeometry()
        geom.fromWkb(bytes(feature.GetGeometryRef().ExportToWkb()))
        parts.append(geom)
    return parts


def density_polygons(x, y, weights, crs_wkt, cell_size, bandwidth_m, percentages, feedback=None):
    """Polygons enclosing the given percentages of the points (paper Figs. 9 and 14).

    x, y: point coordinates (m, projected CRS ``crs_wkt``); weights: one non-negative value per
    point (block counts when None, or volumes); cell_size (m) of the density grid; bandwidth_m:
    standard deviation (m) of the Gaussian smoothing (0: none); percentages in (0, 100].

    Returns one dict per percentage, ascending: ``percent``, ``area_m2``, ``geometry`` (a
    multipolygon QgsGeometry of the whole region, so regions are nested: the 80 % polygon
    contains the 50 % one), ``achieved_percent`` (share of the weight the region really holds,
    >= percent), ``density_percent`` (share of the smoothed surface it holds, for information)
    and ``threshold`` (density, weight per m2, at the region's edge). No points:
    an empty list. Stops between levels when ``feedback`` is cancelled (the levels done so far
    are returned). Raises QgsProcessingException for invalid values.
    """
    x = np.asarray(x, dtype=np.float64).ravel()
    y = np.asarray(y, dtype=np.float64).ravel()
    if x.size == 0:
        return []
    try:
        grid, _density, levels = density_regions(x, y, weights, float(cell_size),
                                                 float(bandwidth_m), percentages)
    except ValueError as err:
        raise QgsProcessingException("Density polygons: {}".format(err)) from err
    results = []
    count = len(levels.percentages)
    for i, percent in enumerate(levels.percentages):
        if feedback is not None:
            if feedback.isCanceled():
                break
            feedback.setProgress(100.0 * i / count)
        mask = (levels.levels >= 0) & (levels.levels <= i)
        parts = _trace_mask(mask, grid.geotransform, crs_wkt)
        geometry = QgsGeometry.unaryUnion(parts) if len(parts) > 1 else parts[0]
        geometry.convertToMultiType()
        results.append({
            "percent": float(percent),
            "area_m2": float(geometry.area()),
            "geometry": geometry,
            "achieved_percent": float(levels.achieved[i]),
            "density_percent": float(levels.density_share[i]),
            "threshold": float(levels.thresholds[i]),
        })
    if feedback is not None and not feedback.isCanceled():
        feedback.setProgress(100.0)
    return results
