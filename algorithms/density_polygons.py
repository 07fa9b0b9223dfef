"""rockgis:densitypolygons - polygons holding given shares of a point layer (paper Fig. 9)."""

from qgis.core import (
    QgsProcessingException,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterNumber,
    QgsProcessingParameterString,
)

from ..rockgis_plugin.compat import (FIELD_NUMERIC, NUMBER_DOUBLE, QT_TRANSLATE_NOOP, SOURCE_POINT,
                                     SOURCE_POLYGON)
from ..rockgis_plugin.analysis_io import read_points, require_points, require_projected
from ..rockgis_plugin.density import (density_polygons, parse_percentages,
                                      write_density_polygons)
from ..rockgis_plugin.outputs import check_destinations
from .base import RockGISAlgorithm


#: The fields of OUTPUT (rockgis_plugin.density.DENSITY_FIELDS).
OUTPUT_FIELDS = ("percent", "points_pct", "area_m2")


class DensityPolygonsAlgorithm(RockGISAlgorithm):
    ALG_ID = "densitypolygons"
    ALG_NAME = QT_TRANSLATE_NOOP("RockGIS", "Density polygons")
    GROUP_ID = "analysis"
    GROUP = QT_TRANSLATE_NOOP("RockGIS", "Analysis")
    HELP = QT_TRANSLATE_NOOP(
        "RockGIS",
        "Polygons enclosing given percentages of the points of a layer (stop points of a "
        "simulation or a field inventory), as in Figs. 9 and 14 of Matas et al. (2017). The "
        "points (or a weight such as their volume) are binned on a grid, smoothed with a Gaussian"
        " kernel, and for each percentage the smallest region of highest density that holds that "
        "share of the points (or of the weight) is traced with GDAL. The polygons are nested: the"
        " 80 % polygon contains the 50 % one. The layer must be in a projected CRS (metres).")

    INPUT = "INPUT"
    WEIGHT_FIELD = "WEIGHT_FIELD"
    CELL_SIZE = "CELL_SIZE"
    BANDWIDTH = "BANDWIDTH"
    PERCENTAGES = "PERCENTAGES"
    OUTPUT = "OUTPUT"

    def initAlgorithm(self, config=None):
        self.add_parameter(
            QgsProcessingParameterFeatureSource(
                self.INPUT, self.tr("Points (stop points or field inventory)"),
                [SOURCE_POINT]),
            self.tr("Point layer whose density is mapped, in a projected CRS (metres) with true "
                    "scale at the points (within 1 %: Web Mercator EPSG:3857 is refused)."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.WEIGHT_FIELD, self.tr("Weight field (empty: count the points)"),
                parentLayerParameterName=self.INPUT,
                type=FIELD_NUMERIC, optional=True),
            self.tr("Numeric field weighting each point, for example volume_m3 for shares of the "
                    "deposited volume. Empty: every point counts once (shares of the number of "
                    "blocks, as in the paper)."))
        cell = QgsProcessingParameterNumber(
            self.CELL_SIZE, self.tr("Cell size of the density grid (m)"),
            NUMBER_DOUBLE, 2.0, minValue=0.01)
        self.add_parameter(
            cell, self.tr("Side of the square cells (m) the density is computed on; the polygon "
                          "edges follow these cells. Typically the DEM cell size or a few times "
                          "it."))
        bandwidth = QgsProcessingParameterNumber(
            self.BANDWIDTH, self.tr("Smoothing bandwidth (m)"),
            NUMBER_DOUBLE, 5.0, minValue=0.0)
        self.add_parameter(
            bandwidth, self.tr("Standard deviation (m) of the Gaussian kernel smoothing the "
                               "density. Larger values give rounder polygons; 0 traces the "
                               "occupied cells themselves."))
        self.add_parameter(
            QgsProcessingParameterString(
                self.PERCENTAGES, self.tr("Percentages (comma separated)"),
                defaultValue="50, 80, 96, 99"),
            self.tr("Shares of the points (or weight), in percent, each polygon encloses: each "
                    "above 0 and at most 100 (100: the region of every point). The paper uses 50, "
                    "80, 96 and 99 %."))
        self.add_parameter(
            QgsProcessingParameterFeatureSink(
                self.OUTPUT, self.tr("Density polygons"),
                SOURCE_POLYGON),
            self.tr("One multipolygon per percentage: percent (requested share), points_pct (share"
                    " actually enclosed, at least the requested one), area_m2."))

    def checkParameterValues(self, parameters, context):
        ok, message = super().checkParameterValues(parameters, context)
        if not ok:
            return ok, message
        try:
            parse_percentages(self.parameterAsString(parameters, self.PERCENTAGES, context),
                              self.PERCENTAGES)
        except QgsProcessingException as err:
            return False, str(err)
        return True, ""

    def processAlgorithm(self, parameters, context, feedback):
        source = self.parameterAsSource(parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INPUT))
        weight_field = self.parameterAsString(parameters, self.WEIGHT_FIELD, context)
        cell = self.parameterAsDouble(parameters, self.CELL_SIZE, context)
        bandwidth = self.parameterAsDouble(parameters, self.BANDWIDTH, context)
        percentages = parse_percentages(
            self.parameterAsString(parameters, self.PERCENTAGES, context), self.PERCENTAGES)
        require_points(source, "INPUT")
        require_projected(source.sourceCrs(), "INPUT", source.sourceExtent())
        numeric = [(weight_field, self.WEIGHT_FIELD)] if weight_field else []
        x, y, values = read_points(source, context, "INPUT", numeric=numeric,
                                   feedback=feedback)
        weights = values[weight_field] if weight_field else None
        if weights is not None and (weights < 0).any():
            raise QgsProcessingException(
                "INPUT: the weight field '{}' holds negative values.".format(weight_field))
        if weights is not None and not weights.sum() > 0:
            raise QgsProcessingException(
                "INPUT: the weight field '{}' sums to zero.".format(weight_field))

        check_destinations(self, parameters, context, [self.OUTPUT])

        feedback.pushInfo("{} points, grid cells of {:g} m, bandwidth {:g} m.".format(
            x.size, cell, bandwidth))
        # Traced before the output exists, so a cancelled run leaves no half-written layer.
        polygons = density_polygons(x, y, weights, source.sourceCrs().toWkt(), cell, bandwidth,
                                    percentages, feedback=feedback)
        if feedback.isCanceled():
            raise self.cancelled()

        dest_id = write_density_polygons(self, parameters, self.OUTPUT, context, polygons,
                                         source.sourceCrs(), OUTPUT_FIELDS, feedback)
        return {self.OUTPUT: dest_id}
