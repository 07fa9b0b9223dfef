"""rockgis:calibrate - parameter sweep against a field inventory of stops (paper section 4.2).

Orchestration only: the simulation inputs are those of rockgis:simulaterockfall, declared and
read by the same code (``rockgis_plugin.simulation_inputs``, from the one table of parameters
``rockfall.params``), so both offer the same keys, defaults, bounds and help; the sweep, the
criteria and the combined score are ``rockfall.calibration`` (its docstring documents them);
the parameter file and the report are ``rockgis_plugin.calibration_io``.
"""

import json
import time

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterString,
)

from ..rockfall.params import MODEL_KEYS
from ..rockgis_plugin.compat import (FIELD_NUMERIC, GEOMETRY_NONE, QT_TRANSLATE_NOOP, SOURCE_POINT,
                                     SOURCE_VECTOR, check_dependencies, make_field)
from ..rockgis_plugin.outputs import missing_as_null
from ..rockgis_plugin.simulation_inputs import (add_simulation_parameters, check_inputs,
                                                generic_check_values, read_inputs,
                                                read_params, read_table)
from .base import RockGISAlgorithm

#: Runs per set by default (the paper ran five simulations of its calibrated set).
DEFAULT_REPETITIONS = 5


class CalibrateAlgorithm(RockGISAlgorithm):
    ALG_ID = "calibrate"
    ALG_NAME = QT_TRANSLATE_NOOP("RockGIS", "Calibrate against a field inventory")
    GROUP_ID = "calibration"
    GROUP = QT_TRANSLATE_NOOP("RockGIS", "Calibration")
    HELP = QT_TRANSLATE_NOOP(
        "RockGIS",
        "Runs rockgis:simulaterockfall for every parameter set of a sweep and scores each set "
        "against a field inventory of stopping points, as the calibration of Matas et al. (2017, "
        "section 4.2) by fixed intervals.<br>SWEEP: ranges name:start:stop:step (stop included) "
        "or lists name=v1,v2, separated by ';'. Names: rn[c], rt[c], friction[c] for coverage "
        "class c, or a parameter key of this algorithm (CONE_ANGLE, ENERGY_THRESHOLD, "
        "SURVIVAL_PROBABILITY, BREAKAGE_ENERGY_LOSS, POWER_LAW_C, POWER_LAW_B, STOP_VELOCITY, "
        "...). Every combination is run (a full grid). Example: rn[1]:0.2:0.6:0.1; "
        "rt[1]:0.4:0.8:0.1.<br>Each set runs REPETITIONS runs with the seeds "
        "rockgis:simulaterockfall uses for SEED and REPETITIONS, the same for every set; the same"
        " seed gives the same table.<br>Criteria (stopped blocks of all runs pooled): distance "
        "between the centres of gravity (volume-weighted when the inventory has volumes), "
        "Kolmogorov-Smirnov statistic of the runouts (measured from the release centroid), shares"
        " of field stops inside the simulated 50, 80 and 95 % density polygons, relative "
        "differences of the stop count and stopped volume per run, and the KS statistic of the "
        "block volumes. Combined score (lower is better): the weighted mean of normalised "
        "criteria (c.o.g. distance / field mean runout; KS as is; |share - p/100|; min(1, "
        "|relative difference|)); weights 1, except 0.5 for each of the 80 and 95 % polygons and "
        "0 for the 50 % polygon. Criteria the inventory cannot support (no volumes) are left "
        "out.<br>The sets run one after another; each run uses every core (numba threads).")

    INVENTORY = "INVENTORY"
    INVENTORY_VOLUME_FIELD = "INVENTORY_VOLUME_FIELD"
    SWEEP = "SWEEP"
    TABLE = "TABLE"
    BEST = "BEST"
    BEST_SET = "BEST_SET"
    BEST_SCORE = "BEST_SCORE"
    BEST_PARAMETERS = "BEST_PARAMETERS"
    REPORT = "REPORT"

    def initAlgorithm(self, config_=None):
        added = add_simulation_parameters(self)
        added["REPETITIONS"].setDefaultValue(DEFAULT_REPETITIONS)
        added["REPETITIONS"].setHelp(self.tr("Runs per parameter set, each with its own seed "
                                             "derived from SEED (the same seeds for every set). "
                                             "More runs make the scores steadier and the sweep "
                                             "slower (sets x runs simulations)."))
        self.add_parameter(
            QgsProcessingParameterFeatureSource(
                self.INVENTORY, self.tr("Field inventory of stopping points"),
                [SOURCE_POINT]),
            self.tr("Where blocks stopped in the field (points, any CRS: transformed to the "
                    "DEM's). Multipoints give one stop per part."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.INVENTORY_VOLUME_FIELD, self.tr("Inventory volume field (m3)"),
                parentLayerParameterName=self.INVENTORY, optional=True,
                type=FIELD_NUMERIC),
            self.tr("Optional field of INVENTORY with the block volumes (m3). With it the centres "
                    "of gravity are volume-weighted and the stopped volume and block volume "
                    "distribution are compared; without it those criteria are left out."))
        self.add_parameter(
            QgsProcessingParameterString(self.SWEEP, self.tr("Sweep (ranges of parameters)"),
                                         defaultValue="rn[2]:0.27:0.47:0.1; "
                                                      "rt[2]:0.4:0.6:0.1"),
            self.tr("Ranges name:start:stop:step or lists name=v1,v2, separated by ';'. Names: "
                    "rn[c], rt[c], friction[c] (coverage class c) or a parameter key such as "
                    "CONE_ANGLE. Example: rn[1]:0.2:0.6:0.1; rt[1]:0.4:0.8:0.1; "
                    "CONE_ANGLE:10:40:10."))
        self.add_parameter(
            QgsProcessingParameterFeatureSink(self.TABLE, self.tr("Calibration table"),
                                              SOURCE_VECTOR),
            self.tr("One row per parameter set (no geometry): set, the swept values, every "
                    "criterion (cog_distance_m, runout_ks, inside_50/80/95, count_diff, "
                    "volume_diff, rbsd_ks) and score; rank 1 is the best set."))
        self.add_parameter(
            QgsProcessingParameterFileDestination(
                self.BEST_PARAMETERS, self.tr("Best parameters (JSON)"),
                fileFilter="JSON files (*.json)", optional=True, createByDefault=False),
            self.tr("Optional JSON object of rockgis:simulaterockfall parameter keys to the best "
                    "set's values; its COVERAGE_TABLE names a CSV written beside it "
                    "(<name>_coverage.csv)."))
        self.add_parameter(
            QgsProcessingParameterFileDestination(self.REPORT, self.tr("Calibration report"),
                                                  fileFilter="HTML files (*.html)"),
            self.tr("HTML report: settings, the best sets, runout distributions, a map of the "
                    "field and best-set stops with its density polygons, score against each "
                    "parameter."))
        self.addOutput(QgsProcessingOutputString(self.BEST, self.tr("Best set (JSON)")))
        self.addOutput(QgsProcessingOutputNumber(self.BEST_SET, self.tr("Best set number")))
        self.addOutput(QgsProcessingOutputNumber(self.BEST_SCORE, self.tr("Best score")))

    # ------------------------------------------------------------------------------------
    def _sweep(self, parameters, context, params, table):
        from ..rockfall import calibration as cal

        text = self.parameterAsString(parameters, self.SWEEP, context)
        try:
            axes = cal.parse_sweep(text, aliases=MODEL_KEYS)
            sets = cal.parameter_grid(axes)
            for values in sets:
                cal.apply_set(axes, values, params, table)
        except ValueError as err:
            raise QgsProcessingException("SWEEP: {}".format(err)) from err
        return axes, sets

    def checkParameterValues(self, parameters, context):
        ok, message = super().checkParameterValues(generic_check_values(parameters), context)
        if not ok:
            return ok, message
        try:
            check_inputs(self, parameters, context)
            self._sweep(parameters, context, read_params(self, parameters, context),
                        read_table(self, parameters, context))
        except QgsProcessingException as err:
            return False, str(err)
        return True, ""

    def _inventory(self, parameters, context, dem_crs, feedback):
        """The field inventory (rockfall.calibration.Inventory) in the DEM's CRS, and the
        name of its volume field ("" without)."""
        from ..rockfall import calibration as cal
        from ..rockgis_plugin import analysis_io

        source = self.parameterAsSource(parameters, self.INVENTORY, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INVENTORY))
        analysis_io.require_points(source, self.INVENTORY)
        volume_field = self.parameterAsString(parameters, self.INVENTORY_VOLUME_FIELD, context)
        numeric = [(volume_field, self.INVENTORY_VOLUME_FIELD)] if volume_field else []
        ix, iy, values = analysis_io.read_points(source, context, self.INVENTORY,
                                                 numeric=numeric, crs=dem_crs,
                                                 feedback=feedback)
        try:
            inventory = cal.Inventory(ix, iy, values.get(volume_field) if volume_field
                                      else None)
        except ValueError as err:
            raise QgsProcessingException("INVENTORY: {}".format(err)) from err
        return inventory, volume_field

    def processAlgorithm(self, parameters, context, feedback):
        check_dependencies()
        from ..rockfall import calibration as cal
        from ..rockfall import Cancelled

        t_start = time.perf_counter()
        # ---- read and check everything before any work -----------------------------------
        inputs = read_inputs(self, parameters, context, feedback)
        params, table = inputs.params, inputs.table
        axes, sets = self._sweep(parameters, context, params, table)
        inventory, volume_field = self._inventory(parameters, context, inputs.dem_crs,
                                                  feedback)
        if inputs.ibsd is not None:
            # the IBSD blocks go to the release points anew for every run's seed
            releases = inputs.releases
            releases(inputs.seed)  # the errors of the release points, before any work
        else:
            releases = inputs.releases(inputs.seed)
        terrain = inputs.terrain(feedback)
        repetitions = inputs.repetitions
        if inputs.used_fields:
            feedback.pushInfo("SOURCES: fields used: {}.".format(", ".join(inputs.used_fields)))
        feedback.pushInfo("{} parameter set(s) x {} run(s) = {} simulations; inventory of {} "
                          "stop(s){}.".format(len(sets), repetitions, len(sets) * repetitions,
                                              len(inventory), " with volumes" if volume_field
                                              else ""))

        # ---- sweep ---------------------------------------------------------------------
        def progress(fraction):
            feedback.setProgress(95.0 * fraction)
            return feedback.isCanceled()

        try:
            result = cal.calibrate(terrain, releases, inventory, axes, params=params,
                                   table=table, coverage=inputs.coverage,
                                   default_class=inputs.default_class, repetitions=repetitions,
                                   seed=inputs.seed, progress=progress)
        except Cancelled:
            raise self.cancelled("Cancelled by the user between parameter sets: nothing was "
                                 "written.") from None
        except ValueError as err:
            raise QgsProcessingException(str(err)) from err

        # ---- outputs -------------------------------------------------------------------
        best = result.best_row
        results = {self.TABLE: self._write_table(parameters, context, result, inputs.dem_crs)}
        results.update(self._write_best(parameters, context, result, inputs))
        report_path = self.parameterAsFileOutput(parameters, self.REPORT, context)
        if report_path:
            self._write_report(report_path, parameters, context, result, inputs, inventory,
                               volume_field, len(sets))
            results[self.REPORT] = report_path

        for axis in result.axes:
            feedback.pushInfo("Best {} = {:g}".format(axis.name, best[axis.column]))
        feedback.pushInfo("Best set {} of {}: score {:.4g}; c.o.g. distance {:.2f} m, runout "
                          "KS {:.3f}, inside 80 % {:.2f}, inside 95 % {:.2f}. Done in {:.1f} s."
                          .format(best["set"], len(result.rows), best["score"],
                                  best["cog_distance_m"], best["runout_ks"],
                                  best["inside_80"], best["inside_95"],
                                  time.perf_counter() - t_start))
        feedback.setProgress(100.0)
        return results

    # ------------------------------------------------------------------------------------
    def _write_table(self, parameters, context, result, crs):
        """The calibration table (one row per set, ranked); returns its destination."""
        order = sorted(range(len(result.rows)), key=lambda i: (result.rows[i]["score"], i))
        rank = {i: k + 1 for k, i in enumerate(order)}
        fields = QgsFields()
        for column in result.columns:
            fields.append(make_field(column, "int" if column == "set" else "double"))
        fields.append(make_field("rank", "int"))
        sink, dest = self.parameterAsSink(parameters, self.TABLE, context, fields,
                                          GEOMETRY_NONE, crs)
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.TABLE))
        for i, row in enumerate(result.rows):
            feature = QgsFeature(fields)
            feature.setAttributes(missing_as_null(
                [int(row[c]) if c == "set" else float(row[c]) for c in result.columns]
                + [rank[i]]))
            sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
        del sink
        return dest

    def _write_best(self, parameters, context, result, inputs):
        """BEST, BEST_SET, BEST_SCORE and the parameter file (BEST_PARAMETERS, if asked)."""
        from ..rockgis_plugin import calibration_io as cio

        best = result.best_row
        sim_values = cio.simulation_parameters(result.best_params, inputs.seed,
                                               inputs.repetitions, inputs.default_class)
        best_json = json.dumps({"set": int(best["set"]), "score": float(best["score"]),
                                "criteria": {k: best[k] for k in result.columns
                                             if k not in ("set", "score")},
                                "parameters": sim_values,
                                "coverage_table": cio.coverage_rows(result.best_table)},
                               sort_keys=True, allow_nan=True)
        results = {self.BEST: best_json, self.BEST_SET: int(best["set"]),
                   self.BEST_SCORE: float(best["score"])}
        best_path = self.parameterAsFileOutput(parameters, self.BEST_PARAMETERS, context)
        if best_path:
            cio.write_parameter_file(best_path, sim_values, result.best_table)
            results[self.BEST_PARAMETERS] = best_path
        return results

    def _write_report(self, path, parameters, context, result, inputs, inventory,
                      volume_field, n_sets):
        """The HTML report, with the best set's 50, 80 and 95 % density polygons."""
        from ..rockfall import calibration as cal
        from ..rockgis_plugin import calibration_io as cio
        from ..rockgis_plugin.density import density_polygons

        grid = inputs.grid
        stops = result.best_stops
        xs = np.concatenate([s["x"][s["status"] == 0] for s in stops])
        ys = np.concatenate([s["y"][s["status"] == 0] for s in stops])
        cell = max(grid.cell_w, grid.cell_h)
        polys = (density_polygons(xs, ys, None, grid.crs_wkt, cell,
                                  cal.DENSITY_BANDWIDTH_CELLS * cell, [50, 80, 95])
                 if xs.size else [])
        settings = [["sweep", self.parameterAsString(parameters, self.SWEEP, context)],
                    ["parameter sets", n_sets], ["runs per set", inputs.repetitions],
                    ["seed", inputs.seed], ["inventory stops", len(inventory)],
                    ["inventory volumes", volume_field or "none"]]
        rings = cio.geometry_rings([p["geometry"] for p in polys])
        report = cio.build_report(result, inventory, result.release_xy, rings,
                                  "RockGIS calibration", settings)
        report.write(path)
