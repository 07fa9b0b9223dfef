"""Density polygons: the regions holding given shares of the stop points, as QGIS geometries.

The grid work (histogram, Gaussian smoothing, thresholds) is ``rockfall.density``; this
adapter traces each region with GDAL (``gdal.Polygonize`` of a 0/1 mask band into an in-memory
OGR layer) and unites the pieces of a region into one multipolygon. Shared by
``rockgis:densitypolygons`` and the DENSITY_POLYGONS output of ``rockgis:simulaterockfall``,
with the one parser of their percentages (:func:`parse_percentages`) and the one writer of
their layers (:func:`write_density_polygons`).
"""

import math

import numpy as np
from osgeo import gdal, ogr, osr
from qgis.core import QgsFeature, QgsFeatureSink, QgsGeometry, QgsProcessingException

from .compat import GEOMETRY_MULTIPOLYGON, make_fields

from ..rockfall.density import density_regions


class StageFeedback:
    """The part of a feedback a stage uses (isCanceled, setProgress), with the stage's 0-100 %
    mapped onto [start, start + share] of the whole progress bar."""

    def __init__(self, feedback, start, share):
        self.feedback, self.start, self.share = feedback, start, share

    def isCanceled(self):
        return self.feedback.isCanceled()

    def setProgress(self, percent):
        self.feedback.setProgress(self.start + self.share * min(max(percent, 0.0), 100.0) / 100.0)


def trace_mask(mask, geotransform, crs_wkt):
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
        parts = trace_mask(mask, grid.geotransform, crs_wkt)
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


def parse_percentages(text, key):
    """'50,80,90' -> the sorted, distinct percentages; QgsProcessingException naming ``key``
    (the parameter) otherwise.

    The rule of every density polygon of RockGIS (rockfall.density.check_percentages): each
    value above 0 and at most 100, that is in (0, 100]. 100 % is the region of highest density
    holding every point (the cells a point fell in, joined by the smoothing); 0 % would be no
    region at all. Commas or semicolons separate the values.
    """
    try:
        values = [float(t) for t in str(text).replace(";", ",").split(",") if t.strip()]
    except ValueError:
        raise QgsProcessingException(
            "{} must be numbers separated by commas, such as 50,80,90,96,99 (got '{}')."
            .format(key, text)) from None
    if not values:
        raise QgsProcessingException("{} is empty; give at least one percentage, such as "
                                     "50,80,90,96,99.".format(key))
    bad = [v for v in values if not (0.0 < v <= 100.0) or not math.isfinite(v)]
    if bad:
        raise QgsProcessingException(
            "{} must lie between 0 and 100, in (0, 100] (above 0, at most 100); {:g} does not "
            "(got '{}').".format(key, bad[0], text))
    return sorted(set(values))


#: The fields a density polygon layer may carry: name -> (kind, polygon dict key).
#: percent: the share asked for; points_pct: the share the polygon really holds (at least the
#: one asked for); area_m2: its area.
DENSITY_FIELDS = {"percent": ("double", "percent"),
                  "points_pct": ("double", "achieved_percent"),
                  "area_m2": ("double", "area_m2")}


def write_density_polygons(alg, parameters, key, context, polygons, crs, columns, feedback,
                           what="points", written=None):
    """Write ``polygons`` (from :func:`density_polygons`) into the feature sink ``key`` of
    ``alg``: one multipolygon per percentage, largest share first (so that the inner polygons
    are drawn on top), with the fields ``columns`` (names of DENSITY_FIELDS, in that order).
    Reports each polygon on ``feedback`` (``what``: what the shares are of). The destination
    is appended to ``written`` (if given) as soon as it exists. Returns its id."""
    fields = make_fields([(name, DENSITY_FIELDS[name][0]) for name in columns])
    sink, dest = alg.parameterAsSink(parameters, key, context, fields, GEOMETRY_MULTIPOLYGON,
                                     crs)
    if sink is None:
        raise QgsProcessingException(alg.invalidSinkError(parameters, key))
    if written is not None:
        written.append(dest)
    for item in sorted(polygons, key=lambda d: -d["percent"]):
        feature = QgsFeature(fields)
        feature.setGeometry(item["geometry"])
        feature.setAttributes([item[DENSITY_FIELDS[name][1]] for name in columns])
        sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
        feedback.pushInfo("Density polygon {:g} %: {:.1f} m2, holds {:.2f} % of the {}.".format(
            item["percent"], item["area_m2"], item["achieved_percent"], what))
    del sink  # commit the output (a GeoPackage writer commits when it goes)
    return dest
