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
        "or lists name=v1,v2, separated by ';'. Names: rn[c], rt[c], friction[c] and the "
        "roughness heights rg70[c], rg20[c], rg10[c] for coverage class c, or any numeric "
        "parameter key of this algorithm (RESTITUTION_VARIATION, SIZE_EFFECT, STOP_VELOCITY, "
        "FRICTION_VARIATION, CONE_ANGLE, ENERGY_THRESHOLD, SURVIVAL_PROBABILITY, ...). Every "
        "combination is run (a full grid). Example: rn[1]:0.2:0.6:0.1; "
        "rt[1]:0.4:0.8:0.1.<br>Each set runs REPETITIONS runs with the seeds "
        "rockgis:simulaterockfall uses for SEED and REPETITIONS, the same for every set; the same"
        " seed gives the same table.<br>Criteria (stopped blocks of all runs pooled): distance "
        "between the centres of gravity (volume-weighted when the inventory has volumes), "
        "Kolmogorov-Smirnov statistic of the runouts (measured from the release centroid), the "
        "runout error per run (with INVENTORY_SOURCE_FIELD), shares"
        " of field stops inside the simulated 50, 80 and 95 % density polygons, relative "
        "differences of the stop count and stopped volume per run, and the KS statistic of the "
        "block volumes. Combined score (lower is better): the weighted mean of normalised "
        "criteria (c.o.g. distance / field mean runout; KS as is; |share - p/100|; min(1, "
        "|relative difference|)); weights 1, except 1/3 for each of the 50, 80 and 95 % "
        "polygons: the spread weighs as much as the centre of gravity. Criteria the inventory "
        "cannot support (no volumes) are left out.<br>Cross-validation: with FOLD_FIELD (a "
        "field of both SOURCES and INVENTORY numbering the folds), every fold is also "
        "calibrated on the other folds and its best set scored on the fold left out; FOLDS "
        "and the log give the training and held-out scores side by side, so that a fit is not "
        "mistaken for a prediction.<br>A best value that is the smallest or largest of its "
        "sweep, where the parameter could go further, is reported as a warning in the log and"
        " in REPORT (for the calibration on all runs and for every fold): the score may "
        "improve beyond the sweep, so widen it before reading the best set as calibrated."
        "<br>The sets run one after another; each run uses every core (numba threads).")

    INVENTORY = "INVENTORY"
    INVENTORY_VOLUME_FIELD = "INVENTORY_VOLUME_FIELD"
    INVENTORY_SOURCE_FIELD = "INVENTORY_SOURCE_FIELD"
    SWEEP = "SWEEP"
    TABLE = "TABLE"
    BEST = "BEST"
    BEST_SET = "BEST_SET"
    BEST_SCORE = "BEST_SCORE"
    BEST_PARAMETERS = "BEST_PARAMETERS"
    REPORT = "REPORT"
    FOLD_FIELD = "FOLD_FIELD"
    FOLDS = "FOLDS"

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
            QgsProcessingParameterField(
                self.INVENTORY_SOURCE_FIELD, self.tr("Inventory release point field"),
                parentLayerParameterName=self.INVENTORY, optional=True,
                type=FIELD_NUMERIC),
            self.tr("Optional field of INVENTORY with the source_id of the release point each "
                    "field block came from (a field experiment, where every run is known). "
                    "With it the score also weighs the runout error per run: the median over "
                    "the field stops of |median simulated runout from its release point - its "
                    "own runout| / its own runout."))
        self.add_parameter(
            QgsProcessingParameterString(self.SWEEP, self.tr("Sweep (ranges of parameters)"),
                                         defaultValue="rn[2]:0.27:0.47:0.1; "
                                                      "rt[2]:0.4:0.6:0.1"),
            self.tr("Ranges name:start:stop:step or lists name=v1,v2, separated by ';'. Names: "
                    "rn[c], rt[c], friction[c], rg70[c], rg20[c], rg10[c] (coverage class c) or "
                    "any numeric parameter key such as STOP_VELOCITY or FRICTION_VARIATION. "
                    "Example: rn[1]:0.2:0.6:0.1; rt[1]:0.4:0.8:0.1; FRICTION_VARIATION=0,0.2,0.4."))
        self.add_parameter(
            QgsProcessingParameterField(
                self.FOLD_FIELD, self.tr("Cross-validation fold field"),
                parentLayerParameterName="SOURCES", optional=True, type=FIELD_NUMERIC),
            self.tr("Optional numeric field, present in both SOURCES and INVENTORY, giving "
                    "each release point and each field stop its fold (for example the "
                    "experiment's run number modulo 6). With it every fold is calibrated on "
                    "the other folds and its best set scored on the fold left out (k + 1 "
                    "sweeps in all: the folds, then all runs for the best set and the other "
                    "outputs); FOLDS and the log give training and held-out scores side by "
                    "side. Every fold needs release points and field stops."),
            advanced=True)
        self.add_parameter(
            QgsProcessingParameterFeatureSink(self.TABLE, self.tr("Calibration table"),
                                              SOURCE_VECTOR),
            self.tr("One row per parameter set (no geometry): set, the swept values, every "
                    "criterion (cog_distance_m, runout_ks, runout_error, inside_50/80/95, "
                    "count_diff, volume_diff, rbsd_ks) and score; rank 1 is the best set."))
        self.add_parameter(
            QgsProcessingParameterFeatureSink(self.FOLDS, self.tr("Cross-validation folds"),
                                              SOURCE_VECTOR, optional=True,
                                              createByDefault=False),
            self.tr("With FOLD_FIELD: one row per fold (no geometry): fold, release points "
                    "and field stops on either side, the best set of the other folds "
                    "(swept values), and every criterion and the score twice: train_* on the "
                    "folds it was calibrated on, test_* on the fold left out."))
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

    def _inventory(self, parameters, context, dem_crs, feedback, fold_field=""):
        """The field inventory (rockfall.calibration.Inventory) in the DEM's CRS, the
        name of its volume field ("" without) and the fold of every stop (None without
        fold_field)."""
        from ..rockfall import calibration as cal
        from ..rockgis_plugin import analysis_io

        source = self.parameterAsSource(parameters, self.INVENTORY, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INVENTORY))
        analysis_io.require_points(source, self.INVENTORY)
        volume_field = self.parameterAsString(parameters, self.INVENTORY_VOLUME_FIELD, context)
        numeric = [(volume_field, self.INVENTORY_VOLUME_FIELD)] if volume_field else []
        source_field = self.parameterAsString(parameters, self.INVENTORY_SOURCE_FIELD, context)
        if source_field:
            numeric.append((source_field, self.INVENTORY_SOURCE_FIELD))
        if fold_field:
            numeric.append((fold_field, self.FOLD_FIELD))
        ix, iy, values = analysis_io.read_points(source, context, self.INVENTORY,
                                                 numeric=numeric, crs=dem_crs,
                                                 feedback=feedback)
        try:
            inventory = cal.Inventory(ix, iy, values.get(volume_field) if volume_field
                                      else None,
                                      values.get(source_field) if source_field else None)
        except ValueError as err:
            raise QgsProcessingException("INVENTORY: {}".format(err)) from err
        return inventory, volume_field, (values[fold_field] if fold_field else None)

    def _source_folds(self, parameters, context, inputs, fold_field):
        """source_id -> fold of every release point of SOURCES (its FOLD_FIELD value)."""
        from ..rockgis_plugin import analysis_io

        source = self.parameterAsSource(parameters, "SOURCES", context)
        by_fid = analysis_io.values_by_id(source, "SOURCES", fold_field, self.FOLD_FIELD)
        return {int(sid): by_fid[int(fid)]
                for fid, sid in zip(inputs.points["fid"], inputs.points["source_id"])}

    def processAlgorithm(self, parameters, context, feedback):
        check_dependencies()
        from ..rockfall import calibration as cal
        from ..rockfall import Cancelled

        t_start = time.perf_counter()
        # ---- read and check everything before any work -----------------------------------
        inputs = read_inputs(self, parameters, context, feedback)
        params, table = inputs.params, inputs.table
        axes, sets = self._sweep(parameters, context, params, table)
        fold_field = self.parameterAsString(parameters, self.FOLD_FIELD, context)
        inventory, volume_field, stop_folds = self._inventory(parameters, context,
                                                              inputs.dem_crs, feedback,
                                                              fold_field)
        source_folds = (self._source_folds(parameters, context, inputs, fold_field)
                        if fold_field else None)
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

        # ---- cross-validation (with FOLD_FIELD), then the sweep on all runs ---------------
        n_folds = len(set(source_folds.values()) | set(stop_folds.tolist())) if fold_field \
            else 0
        share = n_folds / (n_folds + 1.0)
        options = dict(params=params, table=table, coverage=inputs.local_coverage,
                       default_class=inputs.default_class, repetitions=repetitions,
                       seed=inputs.seed)
        folds = None
        if fold_field:
            feedback.pushInfo("Cross-validation on {} folds of FOLD_FIELD '{}': {} sweeps of "
                              "{} sets.".format(n_folds, fold_field, n_folds, len(sets)))
            try:
                folds = cal.cross_validate(
                    terrain, releases, inventory, axes, source_folds, stop_folds,
                    progress=lambda f: (feedback.setProgress(95.0 * share * f)
                                        or feedback.isCanceled()), **options)
            except Cancelled:
                raise self.cancelled("Cancelled by the user during the cross-validation: "
                                     "nothing was written.") from None
            except ValueError as err:
                raise QgsProcessingException("FOLD_FIELD: {}".format(err)) from err

        def progress(fraction):
            feedback.setProgress(95.0 * (share + (1.0 - share) * fraction))
            return feedback.isCanceled()

        try:
            result = cal.calibrate(terrain, releases, inventory, axes, params=params,
                                   table=table, coverage=inputs.local_coverage,
                                   default_class=inputs.default_class, repetitions=repetitions,
                                   seed=inputs.seed, progress=progress)
        except Cancelled:
            raise self.cancelled("Cancelled by the user between parameter sets: nothing was "
                                 "written.") from None
        except ValueError as err:
            raise QgsProcessingException(str(err)) from err

        # ---- outputs -------------------------------------------------------------------
        best = result.best_row
        # best values at the edge of their sweep, of the run on all runs and of every fold
        # (for the log and the report)
        edges = cal.sweep_edges(result)
        fold_edges = {f.fold: cal.sweep_edges(f.train) for f in folds or ()}
        results = {self.TABLE: self._write_table(parameters, context, result, inputs.dem_crs)}
        results.update(self._write_best(parameters, context, result, inputs))
        if folds is not None:
            dest = self._write_folds(parameters, context, result, folds, inputs.dem_crs)
            if dest is not None:
                results[self.FOLDS] = dest
            self._log_folds(feedback, folds, fold_edges)
        report_path = self.parameterAsFileOutput(parameters, self.REPORT, context)
        if report_path:
            self._write_report(report_path, parameters, context, result, inputs, inventory,
                               volume_field, len(sets), folds, edges, fold_edges)
            results[self.REPORT] = report_path

        for axis in result.axes:
            feedback.pushInfo("Best {} = {:g}".format(axis.name, best[axis.column]))
        for edge in edges:
            feedback.pushWarning("Best set at the edge of the sweep: {}.".format(edge.message()))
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

    @staticmethod
    def fold_columns(result):
        """The columns of FOLDS: fold, counts, the swept values, train_* and test_* of the
        score and of every criterion."""
        criteria = ["score"] + [c for c in result.columns
                                if c not in ("set", "score") and c not in
                                [a.column for a in result.axes]]
        return (["fold", "train_sources", "test_sources", "train_stops", "test_stops"]
                + [a.column for a in result.axes]
                + ["{}_{}".format(side, c) for c in criteria for side in ("train", "test")])

    @staticmethod
    def fold_row(fold):
        """The values of one fold (a rockfall.calibration.FoldResult) by FOLDS column."""
        row = {"fold": fold.fold, "train_sources": fold.train_sources,
               "test_sources": fold.test_sources, "train_stops": fold.train_stops,
               "test_stops": fold.test_stops}
        best = fold.train.best_row
        row.update({a.column: best[a.column] for a in fold.train.axes})
        row["train_score"] = best["score"]
        row["test_score"] = fold.test.score
        for name, value in fold.test.raw.items():
            row["train_" + name] = best[name]
            row["test_" + name] = value
        return row

    def _write_folds(self, parameters, context, result, folds, crs):
        """FOLDS (if asked): one row per fold; returns its destination or None."""
        if not self.parameterAsOutputLayer(parameters, self.FOLDS, context):
            return None
        columns = self.fold_columns(result)
        fields = QgsFields()
        counts = ("train_sources", "test_sources", "train_stops", "test_stops")
        for column in columns:
            fields.append(make_field(column, "int" if column in counts else "double"))
        sink, dest = self.parameterAsSink(parameters, self.FOLDS, context, fields,
                                          GEOMETRY_NONE, crs)
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.FOLDS))
        for fold in folds:
            row = self.fold_row(fold)
            feature = QgsFeature(fields)
            feature.setAttributes(missing_as_null(
                [int(row[c]) if c in counts else float(row[c]) for c in columns]))
            sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
        del sink
        return dest

    @staticmethod
    def _log_folds(feedback, folds, fold_edges):
        """The training and held-out figures side by side, fold by fold and their medians,
        with each fold's best values at the edge of its sweep (fold_edges, by fold label)."""
        from ..rockfall import calibration as cal

        feedback.pushInfo("Cross-validation (training folds | fold left out):")
        for fold in folds:
            best = fold.train.best_row
            for edge in fold_edges[fold.fold]:
                feedback.pushWarning("  fold {:g}: best set at the edge of the sweep: {}."
                                     .format(fold.fold, edge.message()))
            feedback.pushInfo(
                "  fold {:g}: best {}; score {:.3f} | {:.3f}; c.o.g. {:.1f} | {:.1f} m; inside "
                "50/80/95 % {:.2f}/{:.2f}/{:.2f} | {:.2f}/{:.2f}/{:.2f}".format(
                    fold.fold, ", ".join("{}={:g}".format(a.name, best[a.column])
                                         for a in fold.train.axes),
                    best["score"], fold.test.score, best["cog_distance_m"],
                    fold.test.raw["cog_distance_m"], best["inside_50"], best["inside_80"],
                    best["inside_95"], fold.test.raw["inside_50"], fold.test.raw["inside_80"],
                    fold.test.raw["inside_95"]))
        med = cal.fold_summary(folds)
        feedback.pushInfo(
            "  median over folds: score {:.3f} | {:.3f}; c.o.g. {:.1f} | {:.1f} m; inside 95 % "
            "{:.2f} | {:.2f} (held-out figures are the prediction; training ones the fit)"
            .format(*med["score"], *med["cog_distance_m"], *med["inside_95"]))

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
                      volume_field, n_sets, folds=None, edges=(), fold_edges=None):
        """The HTML report, with the best set's 50, 80 and 95 % density polygons; edges,
        fold_edges: rockfall.calibration.sweep_edges of the run on all runs and of every fold
        (by fold label)."""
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
        edges = [("all runs", e) for e in edges]
        edges += [("fold {:g}".format(fold), e) for fold, found in (fold_edges or {}).items()
                  for e in found]
        if edges:
            report.heading("Best sets at the edge of the sweep")
            report.paragraph(
                "These best values are the smallest or largest of their sweep, and the model "
                "would accept values further out: the score may improve beyond the sweep. "
                "Widen it before reading the best set as calibrated.")
            report.table(["calibration", "parameter", "best value", "edge", "next value out"],
                         [[who, e.axis.name, "{:g}".format(e.value), e.side,
                           "{:g}".format(e.beyond)] for who, e in edges])
        if folds:
            columns = self.fold_columns(result)
            report.heading("Cross-validation")
            report.paragraph(
                "Every fold calibrated on the other folds (train_*) and its best set scored on "
                "the fold left out (test_*): the held-out figures say how well the model "
                "predicts runs it was not fitted to.")
            rows = [self.fold_row(f) for f in folds]
            report.table(columns, [[r[c] for c in columns] for r in rows])
        report.write(path)
