"""True scale of a projected CRS: a CRS in metres may still be far from true where the data
lie (EPSG:3857 Web Mercator: 1/cos(lat), 1.35 at 42 deg N), and then distances, slopes and
areas are off by that factor. Such inputs are refused (config.MAX_MAP_SCALE_FACTOR)."""
import numpy as np
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsCoordinateTransformContext,
    QgsCsException,
    QgsDistanceArea,
    QgsPointXY,
    QgsProcessingException,
)

from ..rockfall import config


def map_scale(crs, extent):
    """(factor, (lon, lat)) of ``crs`` at the centre of ``extent`` (a QgsRectangle in the
    CRS): the largest ratio, either way, between a short map distance east or north and the
    same distance on the ellipsoid (QgsDistanceArea). 1/cos(lat) for Mercator, about 1.0004
    inside a UTM zone. None when QGIS cannot measure on the ellipsoid of ``crs``."""
    centre = extent.center()
    step = max(1.0, min(1000.0, 0.1 * max(extent.width(), extent.height())))
    area = QgsDistanceArea()
    area.setSourceCrs(crs, QgsCoordinateTransformContext())
    if not area.setEllipsoid(crs.ellipsoidAcronym() or "EPSG:7030"):
        area.setEllipsoid("EPSG:7030")  # WGS 84
    if not area.willUseEllipsoid():
        return None
    factors = []
    for dx, dy in ((step, 0.0), (0.0, step)):
        try:
            true = area.measureLine(QgsPointXY(centre.x() - dx / 2, centre.y() - dy / 2),
                                    QgsPointXY(centre.x() + dx / 2, centre.y() + dy / 2))
        except QgsCsException:
            return None
        if not (true > 0.0 and np.isfinite(true)):
            return None
        factors.append(max(step / true, true / step))
    try:
        lonlat = QgsCoordinateTransform(crs, QgsCoordinateReferenceSystem("EPSG:4326"),
                                        QgsCoordinateTransformContext()).transform(centre)
    except QgsCsException:
        return None
    return max(factors), (lonlat.x(), lonlat.y())


def utm_zone(lon, lat):
    """'EPSG:326zz (WGS 84 / UTM zone zzN)' (or 327zz, S) of a longitude and latitude."""
    zone = int(min(60, max(1, np.floor((lon + 180.0) / 6.0) + 1)))
    north = lat >= 0.0
    return "EPSG:{}{:02d} (WGS 84 / UTM zone {}{})".format(326 if north else 327, zone, zone,
                                                           "N" if north else "S")


def check_true_scale(crs, extent, name, what="layer"):
    """Raise naming ``name``, the CRS, the scale factor at the centre of ``extent`` and the
    UTM zone to reproject to, when the scale (map_scale) is beyond MAX_MAP_SCALE_FACTOR.
    ``what``: the kind of input in the message ("DEM", "layer")."""
    if extent is None or extent.isNull() or not np.isfinite(extent.center().x()):
        return
    scale = map_scale(crs, extent)
    if scale is None or scale[0] <= config.MAX_MAP_SCALE_FACTOR:
        return
    factor, (lon, lat) = scale
    raise QgsProcessingException(
        "{} is in {} ({}), whose map units are metres but whose scale at the {}'s centre "
        "(lon {:.3f}, lat {:.3f}) is {:.3g}: a metre on the map is {:.3g} m on the ground "
        "(1/cos(lat) for Mercator), so distances, slopes and areas would be off by that "
        "factor (more than {:g} % is refused). Reproject the {} to a local projected CRS "
        "with true distances, such as {} ({}).".format(
            name, crs.authid() or "a custom CRS", crs.description(), what, lon, lat, factor,
            1.0 / factor, round(100.0 * (config.MAX_MAP_SCALE_FACTOR - 1.0), 6), what,
            utm_zone(lon, lat), "Raster > Projections > Warp" if what == "DEM"
            else "Processing: Reproject layer"))


def require_metric_crs(crs, name, extent=None, what="layer"):
    """The one CRS rule of RockGIS: raise QgsProcessingException unless ``crs`` is a valid,
    projected CRS in metres whose scale at the centre of ``extent`` (if given) is true within
    config.MAX_MAP_SCALE_FACTOR (check_true_scale). Every input whose distances, heights,
    slopes or areas are used (the DEM, the analysed point layers) passes it.

    ``name``: the parameter in the message; ``what``: the kind of input ("DEM", "layer").
    A CRS whose units are unknown or degrees without being geographic (QGIS 3.22 reads a
    GeoPackage layer without SRS as "Undefined geographic SRS") is told to be assigned; one in
    other units (feet) to be reprojected.
    """
    from .compat import UNIT_DEGREES, UNIT_METRES, UNIT_UNKNOWN

    the = "the " + what
    assign = ("assign {} its CRS (Layer Properties > Source{}), a projected CRS in metres such "
              "as a UTM zone".format(the, ", or Raster > Projections > Assign Projection"
                                     if what == "DEM" else ""))
    reproject = ("reproject {} to a projected CRS in metres (for example a UTM zone)"
                 .format(the))
    if crs is None or not crs.isValid():
        raise QgsProcessingException("{} has no coordinate reference system: {}.".format(
            name, assign))
    if crs.isGeographic():
        raise QgsProcessingException("{} is in a geographic CRS ({}), in degrees: {}.".format(
            name, crs.authid() or crs.description(), reproject))
    units = crs.mapUnits()
    if units in (UNIT_DEGREES, UNIT_UNKNOWN):
        raise QgsProcessingException(
            "{} has an undefined CRS ({}) whose units are not metres: {}.".format(
                name, crs.description() or "no name", assign))
    if units != UNIT_METRES:
        from qgis.core import QgsUnitTypes

        raise QgsProcessingException("{} is in a CRS ({}) whose units are {}, not metres: {}."
                                     .format(name, crs.authid() or crs.description(),
                                             QgsUnitTypes.toString(units), reproject))
    if extent is not None:
        check_true_scale(crs, extent, name, what)
