"""rockgis:densitypolygons - polygons holding given shares of a point layer (paper Fig. 9)."""

from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterNumber,
    QgsProcessingParameterString,
    QgsWkbTypes,
)

from ..rockgis_plugin.analysis_io import read_points, require_points, require_projected
from ..rockgis_plugin.compat import make_field
from ..rockgis_plugin.density import density_polygons
from ..rockgis_plugin.outputs import check_destinations
from .base import RockGISAlgorithm


def parse_percentages(text):
    """'50, 80, 96, 99' -> [50.0, 80.0, 96.0, 99.0]; QgsProcessingException if malformed."""
    try:
        values = [float(t) for t in text.replace(";", ",").split(",") if t.strip()]
    except ValueError:
        raise QgsProcessingException(
            "PERCENTAGES must be numbers separated by commas, such as 50, 80, 96, 99 "
            "(got '{}').".format(text)) from None
    if not values or any(not 0 < v <= 100 for v in values):
        raise QgsProcessingException(
            "PERCENTAGES must be one or more values in (0, 100] (got '{}').".format(text))
    return values


class DensityPolygonsAlgorithm(RockGISAlgorithm):
    ALG_ID = "densitypolygons"
    ALG_NAME = "Density polygons"
    GROUP_ID = "analysis"
    GROUP = "Analysis"
    HELP = (
        "Polygons enclosing given percentages of the points of a layer (stop points of a "
        "simulation or a field inventory), as in Figs. 9 and 14 of Matas et al. (2017). "
        "The points (or a weight such as their volume) are binned on a grid, smoothed with a "
        "Gaussian kernel, and for each percentage the smallest region of highest density that "
        "holds that share of the points (or of the weight) is traced with GDAL. The polygons "
        "are nested: the 80 % polygon contains the 50 % one. The layer must be in a projected "
        "CRS (metres).")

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
                [QgsProcessing.SourceType.TypeVectorPoint]),
            "Point layer whose density is mapped, in a projected CRS (metres) with true scale "
            "at the points (within 1 %: Web Mercator EPSG:3857 is refused).")
        self.add_parameter(
            QgsProcessingParameterField(
                self.WEIGHT_FIELD, self.tr("Weight field (empty: count the points)"),
                parentLayerParameterName=self.INPUT,
                type=QgsProcessingParameterField.DataType.Numeric, optional=True),
            "Numeric field weighting each point, for example volume_m3 for shares of the "
            "deposited volume. Empty: every point counts once (shares of the number of blocks, "
            "as in the paper).")
        cell = QgsProcessingParameterNumber(
            self.CELL_SIZE, self.tr("Cell size of the density grid (m)"),
            QgsProcessingParameterNumber.Type.Double, 2.0, minValue=0.01)
        self.add_parameter(
            cell, "Side of the square cells (m) the density is computed on; the polygon edges "
            "follow these cells. Typically the DEM cell size or a few times it.")
        bandwidth = QgsProcessingParameterNumber(
            self.BANDWIDTH, self.tr("Smoothing bandwidth (m)"),
            QgsProcessingParameterNumber.Type.Double, 5.0, minValue=0.0)
        self.add_parameter(
            bandwidth, "Standard deviation (m) of the Gaussian kernel smoothing the density. "
            "Larger values give rounder polygons; 0 traces the occupied cells themselves.")
        self.add_parameter(
            QgsProcessingParameterString(
                self.PERCENTAGES, self.tr("Percentages (comma separated)"),
                defaultValue="50, 80, 96, 99"),
            "Shares of the points (or weight), in percent, each polygon encloses. The paper "
            "uses 50, 80, 96 and 99 %.")
        self.add_parameter(
            QgsProcessingParameterFeatureSink(
                self.OUTPUT, self.tr("Density polygons"),
                QgsProcessing.SourceType.TypeVectorPolygon),
            "One multipolygon per percentage: percent (requested share), points_pct (share "
            "actually enclosed, at least the requested one), area_m2.")

    def checkParameterValues(self, parameters, context):
        ok, message = super().checkParameterValues(parameters, context)
        if not ok:
            return ok, message
        try:
            parse_percentages(self.parameterAsString(parameters, self.PERCENTAGES, context))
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
            self.parameterAsString(parameters, self.PERCENTAGES, context))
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

        fields = QgsFields()
        fields.append(make_field("percent", "double"))
        fields.append(make_field("points_pct", "double"))
        fields.append(make_field("area_m2", "double"))
        sink, dest_id = self.parameterAsSink(parameters, self.OUTPUT, context, fields,
                                             QgsWkbTypes.MultiPolygon, source.sourceCrs())
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.OUTPUT))

        # Largest share first: in the default rendering the inner polygons are drawn on top.
        for item in sorted(polygons, key=lambda d: -d["percent"]):
            feature = QgsFeature(fields)
            feature.setGeometry(item["geometry"])
            feature.setAttributes([item["percent"], item["achieved_percent"], item["area_m2"]])
            sink.addFeature(feature, QgsFeatureSink.FastInsert)
            feedback.pushInfo("{:g} %: {:.1f} m2, encloses {:.2f} %.".format(
                item["percent"], item["area_m2"], item["achieved_percent"]))
        del sink     # commit the output (a GeoPackage writer commits when it goes)
        return {self.OUTPUT: dest_id}
