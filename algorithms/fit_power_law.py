"""rockgis:fitpowerlaw - back-analysis of c and b of Eq. 5 from fragment volumes (Fig. 4)."""

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
)

from ..rockfall.powerlaw import cumulative_frequency, fit_power_law
from ..rockgis_plugin.compat import (FIELD_NUMERIC, GEOMETRY_NONE, NUMBER_DOUBLE,
                                     QT_TRANSLATE_NOOP, SOURCE_VECTOR, make_field)
from ..rockgis_plugin.analysis_io import no_crs, read_values
from ..rockgis_plugin.outputs import check_destinations, missing_as_null, remove_outputs
from ..rockgis_plugin.report import HtmlReport, plot_power_law_fits
from .base import RockGISAlgorithm

ALL_GROUPS = "all"


class FitPowerLawAlgorithm(RockGISAlgorithm):
    ALG_ID = "fitpowerlaw"
    ALG_NAME = QT_TRANSLATE_NOOP("RockGIS", "Fit fragment power law")
    GROUP_ID = "analysis"
    GROUP = QT_TRANSLATE_NOOP("RockGIS", "Analysis")
    HELP = QT_TRANSLATE_NOOP(
        "RockGIS",
        "Fits the power law of Eq. 5 of Matas et al. (2017), P = c V^-b, to fragment volumes: P "
        "is the relative cumulative frequency (the share of fragments with a volume of at least "
        "V), and c and b come from least squares on log10 P against log10 V, as in the paper's "
        "Fig. 4. Use it to back-analyse c and b from the fragments of field breakage tests or an "
        "inventory, then use them in the simulation. With a group field, each group (for example "
        "each tested block) is fitted apart; the number outputs C, B, R2 are the fit of all "
        "volumes together. The report shows the curves and the fits.")

    INPUT = "INPUT"
    VOLUME_FIELD = "VOLUME_FIELD"
    GROUP_FIELD = "GROUP_FIELD"
    MIN_VOLUME = "MIN_VOLUME"
    MAX_VOLUME = "MAX_VOLUME"
    OUTPUT = "OUTPUT"
    REPORT = "REPORT"

    def initAlgorithm(self, config=None):
        self.add_parameter(
            QgsProcessingParameterFeatureSource(
                self.INPUT, self.tr("Fragment volumes (table or layer)"),
                [SOURCE_VECTOR]),
            self.tr("A table (CSV, spreadsheet) or a layer with one row per fragment."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.VOLUME_FIELD, self.tr("Volume field (m3)"), defaultValue="volume_m3",
                parentLayerParameterName=self.INPUT,
                type=FIELD_NUMERIC, optional=True),
            self.tr("Numeric field with the volume of each fragment in m3 (values must be > 0). "
                    "Empty: volume_m3."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.GROUP_FIELD, self.tr("Group field (one fit per group)"),
                parentLayerParameterName=self.INPUT, optional=True),
            self.tr("Optional field telling which fragments belong together (for example the id of"
                    " the broken block or of the run); each group gets its own fit."))
        vmin = QgsProcessingParameterNumber(
            self.MIN_VOLUME, self.tr("Smallest volume fitted (m3, 0: no limit)"),
            NUMBER_DOUBLE, 0.0, minValue=0.0)
        self.add_parameter(
            vmin, self.tr("Points of the cumulative curve below this volume (m3) "
                          "are left out of the fit, for example the range of small"
                          " fragments that were not measured. The frequencies are "
                          "still computed over all fragments."), advanced=True)
        vmax = QgsProcessingParameterNumber(
            self.MAX_VOLUME, self.tr("Largest volume fitted (m3, 0: no limit)"),
            NUMBER_DOUBLE, 0.0, minValue=0.0)
        self.add_parameter(
            vmax, self.tr("Points of the cumulative curve above this volume (m3) are left out of "
                          "the fit (0: none)."), advanced=True)
        self.add_parameter(
            QgsProcessingParameterFeatureSink(
                self.OUTPUT, self.tr("Power-law fits"), SOURCE_VECTOR,
                optional=True, createByDefault=True),
            self.tr("Table, one row per group (and one for all volumes): group, n (fragments), "
                    "n_points (distinct volumes fitted), c, b, r2 (log-log), v_min_m3, v_max_m3."))
        self.add_parameter(
            QgsProcessingParameterFileDestination(
                self.REPORT, self.tr("Report"), self.tr("HTML files (*.html)"),
                optional=True, createByDefault=True),
            self.tr("HTML report with the fit table and the log-log plot of the cumulative "
                    "frequencies and fitted lines; its image lies in the folder <name>_files next "
                    "to it."))
        self.addOutput(QgsProcessingOutputNumber("C", self.tr("c of all volumes")))
        self.addOutput(QgsProcessingOutputNumber("B", self.tr("b of all volumes")))
        self.addOutput(QgsProcessingOutputNumber("R2", self.tr("R2 of the fit of all volumes")))

    def processAlgorithm(self, parameters, context, feedback):
        source = self.parameterAsSource(parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INPUT))
        volume_field = (self.parameterAsString(parameters, self.VOLUME_FIELD, context)
                        or "volume_m3")
        group_field = self.parameterAsString(parameters, self.GROUP_FIELD, context)
        v_min = self.parameterAsDouble(parameters, self.MIN_VOLUME, context) or None
        v_max = self.parameterAsDouble(parameters, self.MAX_VOLUME, context) or None
        report_path = self.parameterAsFileOutput(parameters, self.REPORT, context)
        if v_min and v_max and v_min >= v_max:
            raise QgsProcessingException(
                "MIN_VOLUME ({:g}) must be smaller than MAX_VOLUME ({:g}).".format(v_min, v_max))
        volumes, groups = read_values(source, context, "INPUT", volume_field, self.VOLUME_FIELD,
                                      group_field or None, self.GROUP_FIELD)
        if (volumes <= 0).any():
            raise QgsProcessingException(
                "INPUT: field '{}' holds {} volume(s) <= 0; fragment volumes must be positive."
                .format(volume_field, int((volumes <= 0).sum())))

        batches = []
        if groups is not None:
            labels = np.asarray(groups)
            for label in sorted(set(groups)):
                batches.append((label, volumes[labels == label]))
        batches.append((ALL_GROUPS, volumes))

        check_destinations(self, parameters, context, [self.OUTPUT], [self.REPORT])

        fields = QgsFields()
        for name, kind in (("group", "string"), ("n", "int"),
                           ("n_points", "int"), ("c", "double"),
                           ("b", "double"), ("r2", "double"),
                           ("v_min_m3", "double"), ("v_max_m3", "double")):
            fields.append(make_field(name, kind))
        sink, dest_id = self.parameterAsSink(parameters, self.OUTPUT, context, fields,
                                             GEOMETRY_NONE, no_crs())
        if sink is None and parameters.get(self.OUTPUT) is not None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.OUTPUT))

        rows, plot_series, overall = [], {}, None
        for i, (label, vols) in enumerate(batches):
            if feedback.isCanceled():
                break
            feedback.setProgress(90.0 * i / len(batches))
            try:
                fit = fit_power_law(vols, v_min=v_min, v_max=v_max)
            except ValueError as err:
                if label == ALL_GROUPS:
                    raise QgsProcessingException("INPUT: {}.".format(err)) from err
                feedback.pushWarning("Group '{}': no fit ({}).".format(label, err))
                fit = None
            nan = float("nan")
            values = ([fit.n, fit.n_points, fit.c, fit.b, fit.r2, fit.v_min, fit.v_max]
                      if fit else [int(vols.size), 0, nan, nan, nan, nan, nan])
            feature = QgsFeature(fields)
            feature.setAttributes(missing_as_null([label] + values))
            if sink is not None:
                sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
            rows.append([label] + values)
            if label != ALL_GROUPS or len(batches) == 1:
                v, p = cumulative_frequency(vols)
                plot_series[label] = (v, p, fit)
            if label == ALL_GROUPS:
                overall = fit
            if fit is not None:
                feedback.pushInfo("{}: c = {:.5g}, b = {:.4g}, R2 = {:.4f} ({} fragments)."
                                  .format(label, fit.c, fit.b, fit.r2, fit.n))

        # Close the table (a GeoPackage commits when its writer goes) before the report.
        has_table = sink is not None
        del sink
        if feedback.isCanceled():
            # the table holds only the groups fitted so far: remove it (whole or not at all)
            remove_outputs([dest_id] if has_table else [], context)
            raise self.cancelled()

        nan = float("nan")
        results = {
            "C": overall.c if overall else nan,
            "B": overall.b if overall else nan,
            "R2": overall.r2 if overall else nan,
        }
        if has_table:
            results[self.OUTPUT] = dest_id
        if report_path:
            report = HtmlReport("RockGIS power-law fit of fragment volumes")
            report.paragraph(
                "P = c V^-b (Eq. 5 of Matas et al. 2017), P the relative cumulative frequency "
                "of the fragments with a volume of at least V, fitted by least squares in "
                "log10-log10 space. Volume field: {}.".format(volume_field))
            report.table(["group", "n", "points fitted", "c", "b", "R2", "V min (m3)",
                          "V max (m3)"], rows)
            report.figure(lambda fig: plot_power_law_fits(fig, plot_series),
                          "Relative cumulative frequency of fragment volumes and fitted power "
                          "laws")
            report.write(report_path)
            results[self.REPORT] = report_path
        feedback.setProgress(100.0)
        return results
