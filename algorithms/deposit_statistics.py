"""rockgis:depositstatistics - the seven calibration criteria of the paper's section 4.2."""

import math

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsGeometry,
    QgsPointXY,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
)

from ..rockfall import statistics as st
from ..rockgis_plugin.compat import (FIELD_NUMERIC, GEOMETRY_NONE, GEOMETRY_POINT, NUMBER_DOUBLE,
                                     QT_TRANSLATE_NOOP, SOURCE_LINE, SOURCE_POINT, SOURCE_POLYGON,
                                     SOURCE_VECTOR, make_field)
from ..rockgis_plugin.analysis_io import (
    line_parts,
    no_crs,
    read_points,
    release_centroid,
    require_points,
    require_projected,
)
from ..rockgis_plugin.density import density_polygons
from ..rockgis_plugin.outputs import check_destinations, missing_as_null
from ..rockgis_plugin.report import (
    HtmlReport,
    plot_crossings,
    plot_deposit_map,
    plot_runout_histograms,
    plot_volume_distributions,
)
from .base import RockGISAlgorithm

FIELD = "field"
NAN = float("nan")

#: Output tables: name -> [(field, type)]. Field names are API (models refer to them).
TABLES = {
    "COG": [("run", "string"), ("kind", "string"), ("x", "double"),
            ("y", "double"), ("blocks", "int"), ("volume_m3", "double"),
            ("distance_to_field_m", "double")],
    "RUNOUT_HISTOGRAM": [("run", "string"), ("kind", "string"),
                         ("bin_from_m", "double"), ("bin_to_m", "double"),
                         ("blocks", "int"), ("share_pct", "double"),
                         ("volume_m3", "double")],
    "VOLUME_DISTRIBUTION": [("run", "string"), ("kind", "string"),
                            ("volume_m3", "double"), ("n_at_least", "int"),
                            ("share_at_least", "double")],
    "CROSSINGS": [("run", "string"), ("kind", "string"),
                  ("total_crossing", "int"), ("crossing_above_cut", "int"),
                  ("total_blocks", "int"), ("crossing_pct_above_cut", "double"),
                  ("crossing_volume_m3", "double"),
                  ("crossing_volume_above_cut_m3", "double"),
                  ("volume_variation_pct", "double")],
    "SUMMARY": [("run", "string"), ("kind", "string"), ("blocks", "int"),
                ("blocks_above_cut", "int"), ("volume_m3", "double"),
                ("cog_x", "double"), ("cog_y", "double"),
                ("cog_runout_m", "double"), ("cog_distance_m", "double"),
                ("mean_runout_m", "double"), ("max_runout_m", "double"),
                ("lateral_std_m", "double"), ("lateral_width_m", "double"),
                ("longitudinal_std_m", "double"), ("extent_area_m2", "double"),
                ("extent_iou", "double")],
}


def _run_sort_key(label):
    try:
        return (0, float(label), label)
    except ValueError:
        return (1, 0.0, label)


def _fields(name):
    fields = QgsFields()
    for field_name, kind in TABLES[name]:
        fields.append(make_field(field_name, kind))
    return fields


def _rings(geometry):
    """Exterior and interior rings of a (multi)polygon geometry as (K, 2) arrays."""
    rings = []
    for polygon in geometry.asMultiPolygon():
        for ring in polygon:
            rings.append(np.array([[p.x(), p.y()] for p in ring]))
    return rings


class DepositStatisticsAlgorithm(RockGISAlgorithm):
    ALG_ID = "depositstatistics"
    ALG_NAME = QT_TRANSLATE_NOOP("RockGIS", "Deposit statistics (calibration criteria)")
    GROUP_ID = "analysis"
    GROUP = QT_TRANSLATE_NOOP("RockGIS", "Analysis")
    HELP = QT_TRANSLATE_NOOP(
        "RockGIS",
        "The seven criteria Matas et al. (2017, section 4.2) judge a simulation by, for every run"
        " of a stop-point layer and for a field inventory alike: (1) the mass-weighted centre of "
        "gravity of the deposit and its distance to the field one, (2) the runout histogram, (3) "
        "the deposit extent (the polygon holding EXTENT_PERCENT % of the blocks, compared with "
        "the inventory's as intersection over union), (4) the lateral dispersion (weighted "
        "standard deviation across the mean direction of travel), (5) the number of blocks, (6) "
        "the volume distribution (number of blocks of at least V against V, log-log, Figs. 13 and"
        " 15) and (7) the blocks crossing a reference line (Table 2: count, count above the "
        "volume cut, share above the cut, crossing volume, volume variation against the "
        "inventory). The path of a block is taken as the straight segment from the release "
        "centroid to its stop point. Note: the column the paper's Table 2 labels '%' is per mille"
        " (25 of 60066 blocks prints 0.42); crossing_pct_above_cut here is a true percentage. All"
        " layers are reprojected to the CRS of the stop points, which must be projected (metres)."
        " Results go to tables and an HTML report with plots.")

    STOP_POINTS = "STOP_POINTS"
    RUN_FIELD = "RUN_FIELD"
    VOLUME_FIELD = "VOLUME_FIELD"
    RUNOUT_FIELD = "RUNOUT_FIELD"
    INVENTORY = "INVENTORY"
    INVENTORY_VOLUME_FIELD = "INVENTORY_VOLUME_FIELD"
    REFERENCE_LINE = "REFERENCE_LINE"
    RELEASE = "RELEASE"
    VOLUME_CUT = "VOLUME_CUT"
    CROSSING_RULE = "CROSSING_RULE"
    RUNOUT_BIN = "RUNOUT_BIN"
    EXTENT_PERCENT = "EXTENT_PERCENT"
    CELL_SIZE = "CELL_SIZE"
    BANDWIDTH = "BANDWIDTH"
    REPORT = "REPORT"

    CROSSING_RULES = ["any", "beyond"]

    def initAlgorithm(self, config=None):
        point = [SOURCE_POINT]
        self.add_parameter(
            QgsProcessingParameterFeatureSource(
                self.STOP_POINTS, self.tr("Simulated stop points"), point),
            self.tr("Stop points of rockgis:simulaterockfall (one or several runs), in a projected"
                    " CRS with true scale at the points (within 1 %: Web Mercator EPSG:3857 is "
                    "refused)."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.RUN_FIELD, self.tr("Run field"), defaultValue="run",
                parentLayerParameterName=self.STOP_POINTS, optional=True),
            self.tr("Field telling the runs apart; every run is judged on its own. Empty, or the "
                    "default 'run' absent from the layer: all points are one run."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.VOLUME_FIELD, self.tr("Volume field of the stop points (m3)"),
                defaultValue="volume_m3", parentLayerParameterName=self.STOP_POINTS,
                type=FIELD_NUMERIC, optional=True),
            self.tr("Numeric field with the block volume in m3; it weights the centre of gravity. "
                    "Empty: volume_m3."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.RUNOUT_FIELD, self.tr("Runout field of the stop points (m)"),
                defaultValue="runout_m", parentLayerParameterName=self.STOP_POINTS,
                type=FIELD_NUMERIC, optional=True),
            self.tr("Horizontal runout of each block from its own release point (m). Empty, or the"
                    " default 'runout_m' absent from the layer: runout is measured from the "
                    "centroid of RELEASE."))
        self.add_parameter(
            QgsProcessingParameterFeatureSource(
                self.INVENTORY, self.tr("Field inventory (points)"), point, optional=True),
            self.tr("Optional blocks measured in the field, with their volume; every criterion is "
                    "then also computed for them and compared."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.INVENTORY_VOLUME_FIELD, self.tr("Volume field of the inventory (m3)"),
                defaultValue="volume_m3", parentLayerParameterName=self.INVENTORY,
                type=FIELD_NUMERIC, optional=True),
            self.tr("Numeric field with the volume in m3 of each inventoried block. Empty: "
                    "volume_m3."))
        self.add_parameter(
            QgsProcessingParameterFeatureSource(
                self.REFERENCE_LINE, self.tr("Reference line (for example a road)"),
                [SOURCE_LINE], optional=True),
            self.tr("Optional line the crossing blocks are counted at (the paper's forest road, "
                    "Table 2). Needs RELEASE."))
        self.add_parameter(
            QgsProcessingParameterFeatureSource(
                self.RELEASE, self.tr("Release area or points"),
                [SOURCE_POINT,
                 SOURCE_POLYGON], optional=True),
            self.tr("Optional release points or source area. Its centroid is the start of the "
                    "direction of travel (lateral dispersion), of the block paths (crossings) and "
                    "of the runout of the field blocks and of the centre of gravity."))
        cut = QgsProcessingParameterNumber(
            self.VOLUME_CUT, self.tr("Volume cut (m3)"),
            NUMBER_DOUBLE, 0.5, minValue=0.0)
        self.add_parameter(
            cut, self.tr("Blocks larger than this volume (m3) are counted apart, as the paper's '>"
                         " 0.5 m3' (the field inventory measured only such blocks)."))
        rule = QgsProcessingParameterEnum(
            self.CROSSING_RULE, self.tr("Crossing rule"),
            options=[self.tr("Path intersects the line (any)"),
                     self.tr("Block stopped beyond the line (odd number of intersections)")],
            defaultValue=0)
        self.add_parameter(
            rule, self.tr("When a block counts as crossing: its straight path from the release "
                          "centroid intersects the line at least once, or it stopped on the far "
                          "side (an odd number of intersections, as the paper's Fig. 12). Both "
                          "agree for a line across the slope."), advanced=True)
        bin_width = QgsProcessingParameterNumber(
            self.RUNOUT_BIN, self.tr("Runout histogram bin width (m)"),
            NUMBER_DOUBLE, 10.0, minValue=0.01)
        self.add_parameter(bin_width, self.tr("Width (m) of the runout histogram "
                                              "bins."), advanced=True)
        extent = QgsProcessingParameterNumber(
            self.EXTENT_PERCENT, self.tr("Deposit extent share (%)"),
            NUMBER_DOUBLE, 80.0, minValue=1.0, maxValue=100.0)
        self.add_parameter(
            extent, self.tr("Share of the blocks (%) the extent polygon holds; the paper found the"
                            " 80 % polygon to match the young debris cover."), advanced=True)
        cell = QgsProcessingParameterNumber(
            self.CELL_SIZE, self.tr("Extent grid cell size (m)"),
            NUMBER_DOUBLE, 2.0, minValue=0.01)
        self.add_parameter(cell, self.tr("Cell size (m) of the density grid of the extent "
                                         "polygons."),
                           advanced=True)
        bandwidth = QgsProcessingParameterNumber(
            self.BANDWIDTH, self.tr("Extent smoothing bandwidth (m)"),
            NUMBER_DOUBLE, 5.0, minValue=0.0)
        self.add_parameter(bandwidth, self.tr("Standard deviation (m) of the "
                                              "Gaussian smoothing of the density "
                                              "behind the extent polygons."), advanced=True)
        self.add_parameter(
            QgsProcessingParameterFeatureSink(
                "COG", self.tr("Centres of gravity"), SOURCE_POINT,
                optional=True, createByDefault=True),
            self.tr("Mass-weighted centre of gravity of every run and of the inventory (kind "
                    "simulated/field), with the distance to the field one (m)."))

        def table(key, title, text):
            self.add_parameter(QgsProcessingParameterFeatureSink(
                key, title, SOURCE_VECTOR, optional=True, createByDefault=True), text)

        table("RUNOUT_HISTOGRAM", self.tr("Runout histogram"),
              self.tr("Blocks, share (%) and volume per runout bin, per run and for the field."))
        table("VOLUME_DISTRIBUTION", self.tr("Volume distribution"),
              self.tr("Number and share of blocks with a volume of at least volume_m3, per run "
                      "and for the field (plot log-log for Figs. 13 and 15)."))
        table("CROSSINGS", self.tr("Reference line crossings"),
              self.tr("Table 2 of the paper per run and for the field (empty without "
                      "REFERENCE_LINE)."))
        table("SUMMARY", self.tr("Summary"),
              self.tr("Per run and for the field: blocks, volume, centre of gravity, runouts, "
                      "lateral dispersion, extent polygon area and its overlap with the field "
                      "one (intersection over union)."))
        self.add_parameter(
            QgsProcessingParameterFileDestination(
                self.REPORT, self.tr("Report"), self.tr("HTML files (*.html)"),
                optional=True, createByDefault=True),
            self.tr("HTML report with the tables and plots (map, runout histograms, volume "
                    "distributions, crossings); its images lie in the folder <name>_files next to "
                    "it."))
        self.addOutput(QgsProcessingOutputNumber("RUNS", self.tr("Number of runs")))
        self.addOutput(QgsProcessingOutputNumber(
            "MEAN_COG_DISTANCE", self.tr("Mean distance of the simulated to the field centre of "
                                         "gravity (m)")))

    # -----------------------------------------------------------------------------------------
    def _optional_field(self, parameters, key, context, source, default, layer_name):
        """Field name or None; the default name may be absent (then None), another may not."""
        name = self.parameterAsString(parameters, key, context)
        if not name:
            return None
        if source.fields().lookupField(name) < 0:
            if name == default:
                return None
            raise QgsProcessingException("{} has no field '{}' (set {}). Its fields are: {}."
                                         .format(layer_name, name, key,
                                                 ", ".join(source.fields().names())))
        return name

    def processAlgorithm(self, parameters, context, feedback):
        stops = self.parameterAsSource(parameters, self.STOP_POINTS, context)
        if stops is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.STOP_POINTS))
        crs = stops.sourceCrs()
        require_points(stops, "STOP_POINTS")
        require_projected(crs, "STOP_POINTS", stops.sourceExtent())
        run_field = self._optional_field(parameters, self.RUN_FIELD, context, stops, "run",
                                         "STOP_POINTS")
        volume_field = (self.parameterAsString(parameters, self.VOLUME_FIELD, context)
                        or "volume_m3")
        runout_field = self._optional_field(parameters, self.RUNOUT_FIELD, context, stops,
                                            "runout_m", "STOP_POINTS")
        inventory = self.parameterAsSource(parameters, self.INVENTORY, context)
        inv_field = (self.parameterAsString(parameters, self.INVENTORY_VOLUME_FIELD, context)
                     or "volume_m3")
        line_source = self.parameterAsSource(parameters, self.REFERENCE_LINE, context)
        release = self.parameterAsSource(parameters, self.RELEASE, context)
        cut = self.parameterAsDouble(parameters, self.VOLUME_CUT, context)
        rule = self.CROSSING_RULES[self.parameterAsEnum(parameters, self.CROSSING_RULE, context)]
        bin_width = self.parameterAsDouble(parameters, self.RUNOUT_BIN, context)
        extent_pct = self.parameterAsDouble(parameters, self.EXTENT_PERCENT, context)
        cell = self.parameterAsDouble(parameters, self.CELL_SIZE, context)
        bandwidth = self.parameterAsDouble(parameters, self.BANDWIDTH, context)
        report_path = self.parameterAsFileOutput(parameters, self.REPORT, context)
        if line_source is not None and release is None:
            raise QgsProcessingException(
                "REFERENCE_LINE needs RELEASE: a block's path to the line is taken from the "
                "release centroid to its stop point.")

        # Every destination writable, and every input read, before any output is written.
        check_destinations(self, parameters, context, list(TABLES), [self.REPORT])
        numeric = [(volume_field, self.VOLUME_FIELD)]
        if runout_field:
            numeric.append((runout_field, self.RUNOUT_FIELD))
        text = [(run_field, self.RUN_FIELD)] if run_field else []
        x, y, values = read_points(stops, context, "STOP_POINTS", numeric=numeric, text=text,
                                   feedback=feedback)
        volume = values[volume_field]
        if (volume < 0).any():
            raise QgsProcessingException("STOP_POINTS: field '{}' holds negative volumes."
                                         .format(volume_field))
        labels = np.asarray(values[run_field]) if run_field else np.full(x.size, "1")
        runs = sorted(set(labels.tolist()), key=_run_sort_key)
        groups = [(run, "simulated", labels == run) for run in runs]

        centre = (release_centroid(release, context, "RELEASE", crs)
                  if release is not None else None)
        lines = (line_parts(line_source, context, "REFERENCE_LINE", crs)
                 if line_source is not None else [])
        data = {run: {"x": x[m], "y": y[m], "v": volume[m], "kind": kind,
                      "runout": values[runout_field][m] if runout_field else None}
                for run, kind, m in groups}
        if inventory is not None:
            require_points(inventory, "INVENTORY")
            require_projected(inventory.sourceCrs(), "INVENTORY")
            fx, fy, fvals = read_points(inventory, context, "INVENTORY",
                                        numeric=[(inv_field, self.INVENTORY_VOLUME_FIELD)],
                                        crs=crs, feedback=feedback)
            if (fvals[inv_field] < 0).any():
                raise QgsProcessingException("INVENTORY: field '{}' holds negative volumes."
                                             .format(inv_field))
            data[FIELD] = {"x": fx, "y": fy, "v": fvals[inv_field], "kind": "field",
                           "runout": None}
        if release is None and not runout_field:
            feedback.pushWarning("No RELEASE and no runout field: no runout histogram, no "
                                 "lateral dispersion, no runout of the centre of gravity.")
        for label, d in data.items():
            if not d["v"].sum() > 0:
                raise QgsProcessingException(
                    "{}: the volumes of run '{}' sum to zero, so it has no centre of gravity."
                    .format("INVENTORY" if label == FIELD else "STOP_POINTS", label))
            if d["runout"] is None and centre is not None:
                d["runout"] = st.runout(d["x"], d["y"], centre[0], centre[1])

        order = [FIELD] + runs if FIELD in data else list(runs)
        steps = len(order) + 1
        wkt = crs.toWkt()
        # The field first: every run is compared with it.
        for k, label in enumerate(order):
            if feedback.isCanceled():
                raise self.cancelled()
            feedback.setProgress(90.0 * k / steps)
            self._criteria(data[label], centre, lines, rule, cut, extent_pct, cell, bandwidth,
                           wkt, data.get(FIELD), feedback)
        runouts = [d["runout"] for d in data.values() if d["runout"] is not None]
        edges = (st.histogram_edges(np.concatenate(runouts), bin_width) if runouts else None)
        for d in data.values():
            if edges is not None and d["runout"] is not None:
                d["hist_n"] = st.runout_histogram(d["runout"], edges)
                d["hist_v"] = st.runout_histogram(d["runout"], edges, d["v"])

        outputs = self._write_tables(parameters, context, crs, data, order, edges, lines)
        feedback.setProgress(92.0)
        if report_path:
            self._write_report(report_path, data, order, edges, lines, centre, cut, rule,
                               extent_pct, stops.sourceName())
        feedback.setProgress(100.0)
        distances = [data[r]["cog_distance"] for r in runs
                     if not math.isnan(data[r]["cog_distance"])]
        outputs = {key: value for key, value in outputs.items() if value is not None}
        if report_path:
            outputs[self.REPORT] = report_path
        outputs.update({
            "RUNS": len(runs),
            "MEAN_COG_DISTANCE": float(np.mean(distances)) if distances else NAN,
        })
        return outputs

    def _criteria(self, d, centre, lines, rule, cut, extent_pct, cell, bandwidth, wkt, field,
                  feedback):
        """Fill ``d`` with the criteria of one run (or of the field inventory)."""
        d["n"] = int(d["x"].size)
        d["n_above"] = int(np.sum(d["v"] > cut))
        d["volume"] = float(d["v"].sum())
        d["cog"] = st.centre_of_gravity(d["x"], d["y"], d["v"])
        d["cog_distance"] = (math.hypot(d["cog"][0] - field["cog"][0],
                                        d["cog"][1] - field["cog"][1])
                             if field is not None and field is not d else NAN)
        if centre is not None:
            d["cog_runout"] = math.hypot(d["cog"][0] - centre[0], d["cog"][1] - centre[1])
            d["dispersion"] = st.lateral_dispersion(d["x"], d["y"], centre[0], centre[1],
                                                    d["v"])
        else:
            d["cog_runout"] = NAN
            d["dispersion"] = st.Dispersion((NAN, NAN), NAN, NAN, NAN)
        r = d["runout"]
        d["mean_runout"] = float(np.mean(r)) if r is not None else NAN
        d["max_runout"] = float(np.max(r)) if r is not None else NAN
        d["vd"] = st.volume_distribution(d["v"])
        polygons = density_polygons(d["x"], d["y"], None, wkt, cell, bandwidth, [extent_pct])
        d["extent"] = polygons[0]["geometry"] if polygons else None
        d["extent_area"] = polygons[0]["area_m2"] if polygons else NAN
        d["iou"] = NAN
        if field is not None and field is not d and d["extent"] is not None:
            inter = d["extent"].intersection(field["extent"]).area()
            union = d["extent"].combine(field["extent"]).area()
            d["iou"] = inter / union if union > 0 else NAN
        d["crossing"] = None
        if lines:
            crossed = st.crossing_mask(centre[0], centre[1], d["x"], d["y"], lines, rule)
            d["crossing"] = st.crossing_summary(
                d["v"], crossed, cut, field["crossing"] if field is not None and
                field is not d else None)

    def _sink(self, parameters, key, context, geometry=GEOMETRY_NONE, crs=None):
        fields = _fields(key)
        sink, dest = self.parameterAsSink(parameters, key, context, fields, geometry,
                                          crs if crs is not None else no_crs())
        if sink is None:
            if parameters.get(key) is None:
                return None, None, fields     # an optional output the user skipped
            raise QgsProcessingException(self.invalidSinkError(parameters, key))
        return sink, dest, fields

    @staticmethod
    def _add(sink, fields, attributes, geometry=None):
        if sink is None:
            return
        feature = QgsFeature(fields)
        if geometry is not None:
            feature.setGeometry(geometry)
        feature.setAttributes(missing_as_null(attributes))
        sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)

    def _write_tables(self, parameters, context, crs, data, order, edges, lines):
        out = {}
        sink, out["COG"], fields = self._sink(parameters, "COG", context, GEOMETRY_POINT,
                                              crs)
        for label in order:
            d = data[label]
            self._add(sink, fields, [label, d["kind"], d["cog"][0], d["cog"][1], d["n"],
                                     d["volume"], d["cog_distance"]],
                      QgsGeometry.fromPointXY(QgsPointXY(*d["cog"])))
        sink, out["RUNOUT_HISTOGRAM"], fields = self._sink(parameters, "RUNOUT_HISTOGRAM",
                                                           context)
        for label in order:
            d = data[label]
            if "hist_n" not in d:
                continue
            for i in range(len(edges) - 1):
                n = int(d["hist_n"][i])
                self._add(sink, fields, [label, d["kind"], float(edges[i]), float(edges[i + 1]),
                                         n, 100.0 * n / d["n"], float(d["hist_v"][i])])
        sink, out["VOLUME_DISTRIBUTION"], fields = self._sink(parameters, "VOLUME_DISTRIBUTION",
                                                              context)
        for label in order:
            d = data[label]
            for v, n, p in zip(*d["vd"]):
                self._add(sink, fields, [label, d["kind"], float(v), int(n), float(p)])
        sink, out["CROSSINGS"], fields = self._sink(parameters, "CROSSINGS", context)
        if lines:
            for label in order:
                c = data[label]["crossing"]
                self._add(sink, fields, [label, data[label]["kind"]]
                          + [c[name] for name, _t in TABLES["CROSSINGS"][2:]])
        sink, out["SUMMARY"], fields = self._sink(parameters, "SUMMARY", context)
        for label in order:
            d = data[label]
            disp = d["dispersion"]
            self._add(sink, fields, [
                label, d["kind"], d["n"], d["n_above"], d["volume"], d["cog"][0], d["cog"][1],
                d["cog_runout"], d["cog_distance"], d["mean_runout"], d["max_runout"],
                disp.lateral_std_m, disp.lateral_width_m, disp.longitudinal_std_m,
                d["extent_area"], d["iou"]])
        return out

    @staticmethod
    def _write_report(path, data, order, edges, lines, centre, cut, rule, extent_pct, name):
        report = HtmlReport("RockGIS deposit statistics: {}".format(name))
        report.paragraph(
            "The seven calibration criteria of Matas et al. (2017, section 4.2) for {} run(s){}."
            " Volume cut {:g} m3; crossing rule '{}'; extent polygon {:g} %.".format(
                sum(1 for k in order if k != FIELD),
                " against the field inventory" if FIELD in data else "", cut, rule,
                extent_pct))
        report.heading("Summary")
        rows = []
        for label in order:
            d = data[label]
            rows.append([label, d["n"], d["n_above"], d["volume"], d["cog"][0], d["cog"][1],
                         d["cog_distance"], d["cog_runout"], d["mean_runout"],
                         d["dispersion"].lateral_std_m, d["extent_area"], d["iou"]])
        report.table(["run", "blocks", "blocks > cut", "volume (m3)", "c.o.g. x", "c.o.g. y",
                      "c.o.g. to field (m)", "c.o.g. runout (m)", "mean runout (m)",
                      "lateral dispersion (m)", "extent area (m2)", "extent IoU"], rows,
                     float_format="{:.6g}")
        report.figure(lambda fig: plot_deposit_map(
            fig, {k: (data[k]["x"], data[k]["y"]) for k in order},
            {k: _rings(data[k]["extent"]) for k in order if data[k]["extent"] is not None},
            {k: data[k]["cog"] for k in order}, lines, centre),
            "Stop points, {:g} % extent polygons and centres of gravity".format(extent_pct),
            size=(7.0, 6.5))
        if edges is not None:
            report.heading("Runout histogram")
            report.figure(lambda fig: plot_runout_histograms(
                fig, edges, {k: data[k]["hist_n"] for k in order if "hist_n" in data[k]}),
                "Runout histograms (share of the blocks of each run, %)")
        report.heading("Volume distribution")
        report.figure(lambda fig: plot_volume_distributions(
            fig, {k: (data[k]["vd"][0], data[k]["vd"][1]) for k in order}),
            "Cumulative number of blocks with volume >= V (log-log)")
        if lines:
            report.heading("Blocks crossing the reference line (Table 2)")
            rows = []
            for label in order:
                c = data[label]["crossing"]
                rows.append([label, c["total_crossing"], c["crossing_above_cut"],
                             c["total_blocks"], c["crossing_pct_above_cut"],
                             c["crossing_volume_m3"], c["crossing_volume_above_cut_m3"],
                             c["volume_variation_pct"]])
            report.table(["run", "total crossing", "crossing > {:g} m3".format(cut),
                          "total blocks", "crossing % > cut", "crossing volume (m3)",
                          "crossing volume > cut (m3)", "volume variation %"], rows)
            report.figure(lambda fig: plot_crossings(
                fig, order, [data[k]["crossing"]["crossing_above_cut"] for k in order],
                [data[k]["crossing"]["crossing_volume_above_cut_m3"] for k in order], cut),
                "Blocks above the volume cut crossing the reference line")
        report.write(path)
