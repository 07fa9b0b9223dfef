"""rockgis:simulaterockfall - rockfall propagation with fragmentation (Matas et al. 2017).

Orchestration only: the inputs are read and checked by ``rockgis_plugin.simulation_io``, the
physics is ``rockfall.simulate``, the density polygons come from the shared
``rockgis_plugin.density.density_polygons`` (the one rockgis:densitypolygons uses).

Choices documented here (and in the help):
* SOURCES multipoints with several points are an error naming the feature (each point would need
  its own attributes); single-point multipoints are read as points.
* Repetitions: run r (0-based) uses rockfall.streams.derive_seed(SEED, r) and is numbered r + 1
  in the outputs. PASSAGE_FREQUENCY is the sum over runs, REACH_PROBABILITY the blocks that
  reached a cell over the blocks released in all runs; energy and height bands: max over runs,
  mean weighted by passages, p95 the largest of the runs' p95 (exact for one run). The numbers
  (RELEASED_BLOCKS, ...) are totals over all runs, matching the stop-point layer.
* DENSITY_POLYGONS: shares of the stopped blocks (status stopped) of all runs together, on a
  grid of the DEM's cell size smoothed with a Gaussian of DENSITY_BANDWIDTH_CELLS cells.
* Nothing is written before every run has finished and the density polygons are traced; every
  output path is checked for writing before the simulation starts. A run cancelled while
  writing removes what it had written: a cancelled run leaves no output at all.
"""

import os
import time

import numpy as np
from osgeo import gdal
from qgis.core import (
    QgsFeatureSink,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterRasterDestination,
    QgsProcessingParameterString,
)

from ..rockfall import config
from ..rockfall.accumulate import RunRasters
from ..rockfall.statistics import deposit_runout
from ..rockgis_plugin.compat import (GEOMETRY_LINESTRING_Z, GEOMETRY_NONE, GEOMETRY_POINT_Z,
                                     QT_TRANSLATE_NOOP, SOURCE_LINE, SOURCE_POINT, SOURCE_POLYGON,
                                     SOURCE_VECTOR, check_dependencies)
from ..rockgis_plugin.density import (StageFeedback, density_polygons, parse_percentages,
                                      write_density_polygons)
from ..rockgis_plugin.outputs import check_destinations, remove_outputs
from ..rockgis_plugin.phase_times import PhaseTimes, clock_line, mark
from ..rockgis_plugin.simulation_inputs import (add_simulation_parameters, check_inputs,
                                                generic_check_values, read_inputs)
from ..rockgis_plugin.styling import style_on_load
from .base import RockGISAlgorithm

#: Smoothing of the density polygons, in DEM cells (5 m on a 2 m DEM).
DENSITY_BANDWIDTH_CELLS = 2.5

#: Shares of the progress bar: the simulation, then the density polygons, then the writing.
SIMULATION_SHARE = 85.0
DENSITY_SHARE = 5.0

#: Stop points written between two progress reports (and cancel checks).
WRITE_BATCH = 256

#: The fields of the DENSITY_POLYGONS output (rockgis_plugin.density.DENSITY_FIELDS).
DENSITY_POLYGON_FIELDS = ("percent", "area_m2")


class SimulateRockfallAlgorithm(RockGISAlgorithm):
    ALG_ID = "simulaterockfall"
    ALG_NAME = QT_TRANSLATE_NOOP("RockGIS", "Simulate rockfall (with fragmentation)")
    GROUP_ID = "simulation"
    GROUP = QT_TRANSLATE_NOOP("RockGIS", "Simulation")
    HELP = QT_TRANSLATE_NOOP(
        "RockGIS",
        "Simulates rockfall blocks falling, bouncing, rolling and breaking over a DEM, as the "
        "RockGIS model of Matas et al. (2017): lumped-mass flight (parabolas), rebounds with the "
        "normal and tangential restitution coefficients of the ground cover (Eq. 3, Table 1), "
        "optional rolling/sliding, and fragmentation at impacts (Eqs. 1-8).<br>Release points "
        "carry optional fields n_blocks, volume (m3), height (m above ground), vx, vy, vz (m/s), "
        "matched without regard to case; absent or empty values take the parameter defaults. An "
        "integer field source_id, if present, numbers the release points in the outputs "
        "(otherwise their feature id). With an IBSD (block size distribution), every IBSD block "
        "is assigned to a random release point, anew for every run.<br>Outputs: stop points of "
        "every final block or fragment; passage frequency, kinetic energy, passing height (bands "
        "max, mean, p95) and reach probability rasters on the DEM grid; density polygons holding "
        "given shares of the stopped blocks (those held by barriers included); optionally the "
        "trajectories (small runs only).<br>Barriers and evaluation lines (optional line layers):"
        " a piece crossing a barrier below its height_m is held there when its kinetic energy is"
        " at most capacity_kj (status barrier), else it breaks through and goes on with "
        "BARRIER_RESIDUAL_SHARE x (E - capacity); above the height it passes over. Evaluation "
        "lines stop nothing. Every crossing of either (found exactly on the flight parabola and "
        "along the rolling path, once per line and direction) is a BARRIER_CROSSINGS point; "
        "BARRIER_SUMMARY has a row per line and run, BARRIER_REPORT the design curves "
        "(exceedance of energy and passing height, fragments against unbroken blocks). The "
        "rasters are computed with the barriers in place.<br>Protection forest (optional, "
        "beyond the paper): with stems_per_ha, dbh_cm (and dbh_std_cm) in the coverage table, "
        "or the STEM_DENSITY, MEAN_DBH and DBH_STD rasters, pieces meet trunks at random below "
        "TREE_IMPACT_HEIGHT, one per mean free path 1 / (n (d + D)); a tree takes up to "
        "TREE_ENERGY_A DBH^TREE_ENERGY_B J (Dorren and Berger 2006), less off its axis, turns "
        "the piece and may break it (Eq. 4); a piece it stops has status tree. The stop points "
        "then have tree_impacts and tree_energy_kj, TREE_IMPACTS counts the trees met per cell,"
        " and rockgis:foresteffect compares two runs (the forest's protective effect). "
        "Rasters are written in the format their file extension names (.tif GeoTIFF, .asc Esri "
        "ASCII grid with its .prj, .sdat SAGA grid, .img, ...; no extension: GeoTIFF); the energy"
        " and height rasters have three bands and need a multi-band format such as .tif or .img. "
        "An extension no format has, or a format that cannot hold the raster, is refused before "
        "the run.<br>Repetitions: run r uses a seed derived from SEED and r and is numbered r in "
        "the outputs. Passage frequency is then summed over runs and reach probability is reached"
        " / released over all runs; energy and height: max over runs, mean weighted by passages, "
        "p95 the largest of the runs' p95. The numbers are totals over all runs. The same inputs "
        "and seed give the same outputs.<br>The first run on a computer compiles the simulation "
        "kernel (on a 2-core machine about a minute with numba 0.56, about six with numba 0.61); "
        "later runs load it from a cache. In QGIS "
        "desktop this happens in the background when the plugin loads (a message bar shows it); a"
        " run started meanwhile waits for it.")

    DEM = "DEM"
    COVERAGE = "COVERAGE"
    COVERAGE_TABLE = "COVERAGE_TABLE"
    DEFAULT_CLASS = "DEFAULT_CLASS"
    SOURCES = "SOURCES"
    N_BLOCKS = "N_BLOCKS"
    BLOCK_VOLUME = "BLOCK_VOLUME"
    RELEASE_HEIGHT = "RELEASE_HEIGHT"
    IBSD = "IBSD"
    IBSD_FIELD = "IBSD_FIELD"
    ROCK_DENSITY = "ROCK_DENSITY"
    RESTITUTION_VARIATION = "RESTITUTION_VARIATION"
    STOP_VELOCITY = "STOP_VELOCITY"
    ROLLING = "ROLLING"
    FRAGMENTATION = "FRAGMENTATION"
    ENERGY_THRESHOLD = "ENERGY_THRESHOLD"
    SURVIVAL_PROBABILITY = "SURVIVAL_PROBABILITY"
    BREAKAGE_ENERGY_LOSS = "BREAKAGE_ENERGY_LOSS"
    POWER_LAW_C = "POWER_LAW_C"
    POWER_LAW_B = "POWER_LAW_B"
    CONE_ANGLE = "CONE_ANGLE"
    MAX_FRAGMENTS = "MAX_FRAGMENTS"
    SIZE_EFFECT = "SIZE_EFFECT"
    MAX_IMPACTS = "MAX_IMPACTS"
    MAX_TIME = "MAX_TIME"
    MAX_PATH = "MAX_PATH"
    SEED = "SEED"
    REPETITIONS = "REPETITIONS"
    DENSITY_PERCENTAGES = "DENSITY_PERCENTAGES"
    ENGINE = "ENGINE"
    DASK_SCHEDULER = "DASK_SCHEDULER"
    ENGINES = ("local", "dask")

    STOP_POINTS = "STOP_POINTS"
    PASSAGE_FREQUENCY = "PASSAGE_FREQUENCY"
    DENSITY_POLYGONS = "DENSITY_POLYGONS"
    KINETIC_ENERGY = "KINETIC_ENERGY"
    PASSING_HEIGHT = "PASSING_HEIGHT"
    REACH_PROBABILITY = "REACH_PROBABILITY"
    TRAJECTORIES = "TRAJECTORIES"
    BARRIERS = "BARRIERS"
    EVALUATION_LINES = "EVALUATION_LINES"
    BARRIER_CROSSINGS = "BARRIER_CROSSINGS"
    BARRIER_SUMMARY = "BARRIER_SUMMARY"
    BARRIER_REPORT = "BARRIER_REPORT"

    NUMBERS = (
        ("RELEASED_BLOCKS",
         QT_TRANSLATE_NOOP("RockGIS", "Released blocks (all runs)")),
        ("FINAL_BLOCKS",
         QT_TRANSLATE_NOOP("RockGIS", "Final blocks and fragments (all runs)")),
        ("RELEASED_VOLUME",
         QT_TRANSLATE_NOOP("RockGIS", "Released volume (m3, all runs)")),
        ("DEPOSITED_VOLUME",
         QT_TRANSLATE_NOOP("RockGIS", "Deposited volume (m3, all runs)")),
        ("LEFT_DEM_VOLUME",
         QT_TRANSLATE_NOOP("RockGIS", "Volume that left the DEM (m3, all runs)")),
        ("NODATA_VOLUME",
         QT_TRANSLATE_NOOP("RockGIS",
                           "Volume that entered nodata holes of the DEM (m3, all runs)")),
        ("BREAKAGES",
         QT_TRANSLATE_NOOP("RockGIS", "Breakages (all runs)")),
        ("BARRIER_VOLUME",
         QT_TRANSLATE_NOOP("RockGIS", "Volume held by barriers (m3, all runs)")),
        ("TREE_STOPPED",
         QT_TRANSLATE_NOOP("RockGIS", "Pieces stopped by trees (all runs)")),
        ("TREE_VOLUME",
         QT_TRANSLATE_NOOP("RockGIS", "Volume stopped by trees (m3, all runs)")),
        ("CONVERGED",
         QT_TRANSLATE_NOOP("RockGIS", "Convergence check: enough blocks (1) or not (0); "
                                      "-1 without the check")),
        ("BLOCKS_NEEDED",
         QT_TRANSLATE_NOOP("RockGIS", "Convergence check: released blocks per run needed for "
                                      "the precisions asked (0 without the check)")),
    )

    RASTER_NODATA = -9999.0

    #: Raster output -> the name of what its style draws (band 1): the band line of its legend
    #: when QGIS loads it, and the band description of the single-band rasters.
    LEGEND_LABELS = {
        PASSAGE_FREQUENCY: "Passage frequency (blocks)",
        KINETIC_ENERGY: "Kinetic energy, max (kJ)",
        PASSING_HEIGHT: "Passing height, max (m)",
        REACH_PROBABILITY: "Reach probability (0-1)",
    }

    #: Raster output -> (bands, GDAL data type, nodata) written there, for the format check
    #: before the run (three bands do not fit a single-band format such as .asc or .sdat).
    RASTER_LAYOUTS = {
        PASSAGE_FREQUENCY: (1, gdal.GDT_Int32, -1),
        KINETIC_ENERGY: (3, gdal.GDT_Float32, RASTER_NODATA),
        PASSING_HEIGHT: (3, gdal.GDT_Float32, RASTER_NODATA),
        REACH_PROBABILITY: (1, gdal.GDT_Float32, RASTER_NODATA),
    }

    def initAlgorithm(self, config_=None):
        # DEM, ground cover, release points, IBSD and every number of rockfall.params
        add_simulation_parameters(self)
        from ..rockgis_plugin.barrier_io import line_parameters
        from ..rockgis_plugin.forest_io import forest_parameters, impacts_parameter
        for param in line_parameters(self.BARRIERS, self.EVALUATION_LINES):
            self.addParameter(param)
        for param, help_text in forest_parameters(self.tr):
            self.add_parameter(param, help_text)
        self.add_parameter(
            QgsProcessingParameterString(self.DENSITY_PERCENTAGES,
                                         self.tr("Density polygon percentages"),
                                         defaultValue="50,80,90,96,99"),
            self.tr("Shares (%) of the stopped blocks the density polygons hold, comma separated, "
                    "each above 0 and at most 100 (100: the region of every stopped block). The "
                    "density is computed on the DEM's cell size with a Gaussian smoothing of {:g} "
                    "cells.").format(DENSITY_BANDWIDTH_CELLS))
        self.add_parameter(
            QgsProcessingParameterEnum(self.ENGINE, self.tr("Engine"),
                                       options=[self.tr("local (this computer's threads)"),
                                                self.tr("dask (a dask.distributed cluster)")],
                                       defaultValue=0),
            self.tr("Where the blocks are simulated: 0 local (numba threads of this computer), or "
                    "1 dask: the released blocks are split into tasks run on a dask.distributed "
                    "cluster (needs python3-distributed or 'pip install distributed'). The same "
                    "seed gives exactly the same outputs with either engine."), advanced=True)
        self.add_parameter(
            QgsProcessingParameterString(self.DASK_SCHEDULER,
                                         self.tr("Dask scheduler address"), defaultValue="",
                                         optional=True),
            self.tr("Address of the Dask scheduler (such as tcp://10.0.0.5:8786) "
                    "when ENGINE is dask; empty starts a local cluster of one "
                    "worker process per CPU core for this run. Workers need Python"
                    " with numpy and numba of this computer's versions; the "
                    "RockGIS model code is sent to them with the tasks."), advanced=True)
        from ..rockgis_plugin.regional_io import regional_parameters
        for param, help_text in regional_parameters():
            self.add_parameter(param, help_text, advanced=True)

        self.add_parameter(
            QgsProcessingParameterFeatureSink(self.STOP_POINTS, self.tr("Stop points"),
                                              SOURCE_POINT),
            self.tr("One point (with z) per final block or fragment: block_id, root_id (released "
                    "block), parent_id (-1 for released blocks), generation, source_id, run, "
                    "volume_m3, mass_kg, runout_m (horizontal, from its release point), "
                    "max_energy_kj, impacts, status (stopped; left_dem: left over the DEM's edge "
                    "or outline; limit: a safety limit; nodata: entered a nodata hole inside the "
                    "DEM; barrier: held by a barrier)."))
        self.add_parameter(
            QgsProcessingParameterRasterDestination(self.PASSAGE_FREQUENCY,
                                                    self.tr("Passage frequency")),
            self.tr("Blocks that passed over each DEM cell (each block once per cell; sum over "
                    "runs)."))
        self.add_parameter(
            QgsProcessingParameterFeatureSink(self.DENSITY_POLYGONS, self.tr("Density polygons"),
                                              SOURCE_POLYGON),
            self.tr("One multipolygon per percentage (fields percent, area_m2): the smallest "
                    "region of the stop-point density holding that share of the stopped blocks; "
                    "nested."))
        self.add_parameter(
            QgsProcessingParameterRasterDestination(self.KINETIC_ENERGY,
                                                    self.tr("Kinetic energy (kJ)")),
            self.tr("Kinetic energy (kJ) of the blocks passing each cell; bands max, mean, p95."))
        self.add_parameter(
            QgsProcessingParameterRasterDestination(self.PASSING_HEIGHT,
                                                    self.tr("Passing height (m)")),
            self.tr("Height (m) above ground of the blocks passing each cell; bands max, mean, "
                    "p95."))
        self.add_parameter(
            QgsProcessingParameterRasterDestination(self.REACH_PROBABILITY,
                                                    self.tr("Reach probability")),
            self.tr("Share (0-1) of the released blocks of which some piece reached each cell."))
        self.add_parameter(
            QgsProcessingParameterFeatureSink(
                self.TRAJECTORIES, self.tr("Trajectories"),
                SOURCE_LINE, optional=True, createByDefault=False),
            self.tr("Optional 3D lines of every piece's path"
                    " (block_id, root_id, source_id, run); "
                    "only for runs of up to {} released "
                    "blocks.").format(config.MAX_TRAJECTORY_BLOCKS))
        self.add_parameter(
            QgsProcessingParameterFeatureSink(
                self.BARRIER_CROSSINGS, self.tr("Barrier crossings"), SOURCE_POINT,
                optional=True, createByDefault=True),
            self.tr("With BARRIERS or EVALUATION_LINES: one point (z: the piece's) per crossing "
                    "of a line: line_id, line_name, line_kind, run, block_id, root_id, "
                    "parent_id, generation (0: an unbroken block), source_id, volume_m3, "
                    "mass_kg, energy_kj (kinetic energy at the line), residual_energy_kj (after "
                    "it), passing_height_m, speed_m_s, angle_deg (of the path to the line, 90 "
                    "square), outcome (stopped, broke_through, passed_over; crossed for "
                    "evaluation lines), direction (+1 from the line's left), time_s. Not "
                    "written without lines."))
        self.add_parameter(
            QgsProcessingParameterFeatureSink(
                self.BARRIER_SUMMARY, self.tr("Barrier summary"), SOURCE_VECTOR,
                optional=True, createByDefault=True),
            self.tr("With BARRIERS or EVALUATION_LINES: a table with one row per line and run "
                    "(run 0: all runs, when there are several): pieces reaching it, stopped, "
                    "broke through, passed over, crossed, fragments among them, and the 50, 95 "
                    "and 99 % and largest energy (kJ) and passing height (m) at the line. Not "
                    "written without lines."))
        self.add_parameter(
            QgsProcessingParameterFileDestination(
                self.BARRIER_REPORT, self.tr("Barrier design report"),
                self.tr("HTML files (*.html)"), optional=True, createByDefault=False),
            self.tr("Optional HTML report (with a folder of its figures beside it) of the design "
                    "curves of every line: the probability that a piece reaching it exceeds an "
                    "energy or a passing height, for all pieces, unbroken blocks and fragments, "
                    "with the barrier's capacity and height, and the values exceeded with 50, "
                    "20, 10, 5 and 1 %."))
        self.add_parameter(*impacts_parameter(self.tr))
        from ..rockgis_plugin.convergence_io import convergence_parameters
        for param, help_text, advanced in convergence_parameters(self.tr):
            self.add_parameter(param, help_text, advanced)
        for key, title in self.NUMBERS:
            self.addOutput(QgsProcessingOutputNumber(key, self.translated(title)))

    def checkParameterValues(self, parameters, context):
        mark("parameter check")
        ok, message = super().checkParameterValues(generic_check_values(parameters), context)
        if not ok:
            return ok, message
        try:
            parse_percentages(self.parameterAsString(parameters, self.DENSITY_PERCENTAGES,
                                                     context), self.DENSITY_PERCENTAGES)
            check_inputs(self, parameters, context)
        except QgsProcessingException as err:
            return False, str(err)
        return True, ""

    # ------------------------------------------------------------------------------------
    def processAlgorithm(self, parameters, context, feedback):
        mark("algorithm start")
        try:
            return self._process(parameters, context, feedback)
        finally:
            mark("algorithm end")
            line = clock_line()  # only when asked for (phase_times.CLOCK_ENV: make bench)
            if line:
                feedback.pushInfo(line)

    def _process(self, parameters, context, feedback):
        check_dependencies()
        self._engine = (self.parameterAsEnum(parameters, self.ENGINE, context),
                        (self.parameterAsString(parameters, self.DASK_SCHEDULER, context)
                         or "").strip())
        if self.ENGINES[self._engine[0]] == "dask":
            from ..rockfall.distributed import import_distributed
            try:
                import_distributed()
            except ImportError as err:
                raise QgsProcessingException("ENGINE dask: {}".format(err)) from err
        from ..rockgis_plugin import regional_io
        self._regional = regional_io.read_regional(self, parameters, context,
                                                   self.ENGINES[self._engine[0]])

        t_start = time.perf_counter()
        if self._regional[1]:
            # TILE_SIZE: a regional run, which never holds the whole grid (regional_io)
            return regional_io.run_regional(self, parameters, context, feedback,
                                            self._regional, self._engine[1], t_start,
                                            (DENSITY_BANDWIDTH_CELLS, DENSITY_POLYGON_FIELDS))
        times = PhaseTimes()
        # ---- read and check everything before any work -----------------------------------
        percentages = parse_percentages(
            self.parameterAsString(parameters, self.DENSITY_PERCENTAGES, context),
            self.DENSITY_PERCENTAGES)
        inputs = read_inputs(self, parameters, context, feedback)
        n_per_run = inputs.blocks_per_run
        self._lines = self._read_lines(parameters, context, inputs, feedback)
        line_outputs = ([self.BARRIER_CROSSINGS, self.BARRIER_SUMMARY]
                        if self._lines is not None else [])
        from ..rockgis_plugin.forest_io import TREE_IMPACTS, read_forest
        self._forest = read_forest(self, parameters, context, inputs.grid, feedback)
        if inputs.table.has_forest or self._forest is not None:
            line_outputs.append(TREE_IMPACTS)
        from ..rockgis_plugin import convergence_io as cio
        self._batches = cio.read_batches(self, parameters, context,
                                         self.ENGINES[self._engine[0]], n_per_run)
        self._density = (percentages, DENSITY_BANDWIDTH_CELLS)
        if self._batches[0]:
            line_outputs += [cio.REACH_SE, cio.CONVERGENCE]

        trajectories_wanted = bool(self.parameterAsOutputLayer(parameters, self.TRAJECTORIES,
                                                               context))
        if trajectories_wanted and n_per_run > config.MAX_TRAJECTORY_BLOCKS:
            raise QgsProcessingException(
                "TRAJECTORIES: trajectory lines are recorded only for runs of up to {} "
                "released blocks; this run releases {}. Leave TRAJECTORIES unset, or release "
                "fewer blocks.".format(config.MAX_TRAJECTORY_BLOCKS, n_per_run))
        self._check_size(inputs, feedback)
        # every output path must be writable before the simulation starts
        check_destinations(self, parameters, context,
                           [self.STOP_POINTS, self.PASSAGE_FREQUENCY, self.DENSITY_POLYGONS,
                            self.KINETIC_ENERGY, self.PASSING_HEIGHT, self.REACH_PROBABILITY]
                           + ([self.TRAJECTORIES] if trajectories_wanted else [])
                           + line_outputs,
                           file_keys=[self.BARRIER_REPORT] if line_outputs else [],
                           rasters=self.RASTER_LAYOUTS)

        times.lap("reading and checking inputs")
        load_times = {}
        terrain = inputs.terrain(feedback, load_times)
        times.lap("terrain and kernel load")

        if inputs.used_fields:
            feedback.pushInfo("SOURCES: fields used: {}.".format(", ".join(inputs.used_fields)))
        feedback.pushInfo("{} release point(s), {} block(s) per run{}, {} run(s), seed {}."
                          .format(inputs.points["x"].size, n_per_run,
                                  " (IBSD, {:.6g} m3)".format(inputs.ibsd.sum())
                                  if inputs.ibsd is not None else "", inputs.repetitions,
                                  inputs.seed))

        # ---- simulate ------------------------------------------------------------------
        runs = self._simulate(terrain, inputs, trajectories_wanted, feedback)
        times.lap("simulation")

        # ---- write (nothing exists under the output paths before this point) -------------
        return self._write(parameters, context, feedback, inputs.grid, inputs.dem_crs, runs,
                           percentages, trajectories_wanted, t_start, times, load_times)

    def _read_lines(self, parameters, context, inputs, feedback):
        """The barriers and evaluation lines (rockfall.barriers.Barriers, in the DEM's CRS),
        checked to lie on the DEM, or None without them."""
        from ..rockgis_plugin.barrier_io import read_lines
        lines = read_lines(self, parameters, context, inputs.dem_crs, self.BARRIERS,
                           self.EVALUATION_LINES, feedback)
        if lines is None or not len(lines):
            return None
        try:
            lines.check_on(inputs.grid.extent())
        except ValueError as err:
            raise QgsProcessingException(str(err)) from None
        from ..rockfall.barriers import KIND_BARRIER
        n_barriers = sum(1 for ln in lines.lines if ln.kind == KIND_BARRIER)
        feedback.pushInfo("{} barrier(s) and {} evaluation line(s).".format(
            n_barriers, len(lines) - n_barriers))
        return lines

    # ------------------------------------------------------------------------------------
    def _check_size(self, inputs, feedback):
        """Refuse a run that would not fit in memory, naming the parameter to lower and a
        value that fits; warn when it would take long (rockfall.sizing, worst case)."""
        from ..rockfall import sizing

        points, ibsd, params, grid = inputs.points, inputs.ibsd, inputs.params, inputs.grid
        repetitions = inputs.repetitions
        shape = grid.array.shape
        heights = grid.array[~grid.nodata_mask]
        relief = float(heights.max() - heights.min())  # the largest drop under a block
        drop = points["height"] + relief
        speed2 = points["vx"] ** 2 + points["vy"] ** 2 + points["vz"] ** 2
        if ibsd is not None:
            # any IBSD block may go to any release point: the largest drop and speed
            volumes, counts = ibsd, np.ones(ibsd.size)
            drop, speed2 = float(drop.max()), float(speed2.max())
        else:
            volumes, counts = points["volume"], points["n_blocks"]
        threads = os.cpu_count() or 1
        try:
            est = sizing.check_memory(volumes, counts, params, shape, repetitions, threads,
                                      drop_m=drop, speed2=speed2)
        except sizing.TooLarge as err:
            raise QgsProcessingException(self._size_message(err, inputs, shape)) from None
        feedback.pushInfo("Sizing: at most {:,} final piece(s) per run, memory {}, time up to "
                          "about {:.0f} s on {} thread(s).".format(
                              est.pieces, est.describe(), est.seconds, threads))
        if est.seconds > config.LONG_RUN_S:
            feedback.pushWarning(
                "This run may take up to about {:.0f} min: at most {:,} final piece(s) per "
                "run x {} run(s) at about {:g} us a piece on {} thread(s) (blocks of up to "
                "{:.6g} m3 may break into pieces down to c^(1/b) = {:.3g} m3, at most "
                "MAX_FRAGMENTS each). Lower N_BLOCKS, MAX_FRAGMENTS or REPETITIONS for a "
                "shorter run; progress is reported as blocks finish.".format(
                    est.seconds / 60.0, est.pieces, est.repetitions,
                    config.SECONDS_PER_PIECE * 1e6, threads, float(np.max(volumes)),
                    params.power_law_c ** (1.0 / params.power_law_b)))

    def _size_message(self, err, inputs, shape):
        """The message of a run too large for memory, naming the parameter to lower."""
        points, ibsd, params = inputs.points, inputs.ibsd, inputs.params
        used_fields, defaults = inputs.used_fields, inputs.defaults
        text = str(err)
        if err.knob == "grid":
            return ("DEM: {} x {} cells: {}. Clip the DEM to the slope and its run-out, or "
                    "resample it to coarser cells.".format(shape[0], shape[1], text))
        if err.knob == "repetitions":
            return "REPETITIONS: {}: set REPETITIONS to at most {}.".format(text, err.fit)
        if err.knob == "max_fragments":
            return ("MAX_FRAGMENTS: {} (MAX_FRAGMENTS is {:,}): set MAX_FRAGMENTS to at most "
                    "{:,}, or raise POWER_LAW_C (larger smallest fragments).".format(
                        text, params.max_fragments, err.fit))
        if ibsd is not None:
            return ("IBSD: {} ({:,} IBSD blocks): use a sample of at most {:,} blocks.".format(
                text, ibsd.size, err.fit))
        n_field = "n_blocks" in [f.lower() for f in used_fields]
        per_point = max(1, int(defaults["n_blocks"] * err.scale))
        return ("N_BLOCKS: {:,} blocks per release point ({} point(s){}): {}: set N_BLOCKS to "
                "at most about {:,}{}.".format(
                    defaults["n_blocks"], points["x"].size,
                    ", some with their own n_blocks" if n_field else "", text, per_point,
                    " and lower the n_blocks field of SOURCES in the same proportion "
                    "(x {:.3g})".format(err.scale) if n_field else ""))

    # ------------------------------------------------------------------------------------
    def _simulate(self, terrain, inputs, trajectories, feedback):
        """Run every repetition; a list of (run number, seed, releases, result). Raises
        QgsProcessingException (self.cancelled()) if the user cancels."""
        from ..rockfall import Cancelled, simulate
        from ..rockfall.streams import derive_seed

        engine, scheduler = getattr(self, "_engine", (0, ""))
        closers = []
        # local runs take the coverage as mapped when it was checked (no run maps it again);
        # the dask engine cuts the class raster itself into its windows
        coverage = inputs.local_coverage
        if self.ENGINES[engine] == "dask":
            coverage = inputs.coverage
            from ..rockfall import distributed as dist
            from ..rockgis_plugin.simulation_io import connect_dask
            client, closers = connect_dask(scheduler, feedback)

            max_runout = getattr(self, "_regional", (None,))[0]

            def simulate(*args, **kwargs):  # noqa: F811 (the dask engine, same signature)
                return dist.simulate_distributed(*args, client=client, max_runout_m=max_runout,
                                                 **kwargs)
        try:
            return self._runs(simulate, Cancelled, derive_seed, terrain, inputs, trajectories,
                              feedback, coverage)
        finally:
            for thing in closers:
                thing.close()

    def _runs(self, simulate, Cancelled, derive_seed, terrain, inputs, trajectories,
              feedback, coverage):
        runs = []
        repetitions = inputs.repetitions
        for r in range(repetitions):
            seed_r = derive_seed(inputs.seed, r)
            releases = inputs.releases(seed_r)

            def progress(fraction, r=r):
                feedback.setProgress(SIMULATION_SHARE * (r + fraction) / repetitions)
                return feedback.isCanceled()

            if feedback.isCanceled():
                raise self.cancelled()
            kwargs = dict(coverage=coverage, table=inputs.table,
                          trajectories=trajectories, default_class=inputs.default_class,
                          barriers=getattr(self, "_lines", None),
                          forest=getattr(self, "_forest", None))
            batches, reach_precision, relative_precision = getattr(self, "_batches",
                                                                   (0, None, None))
            try:
                if batches:
                    from ..rockfall.convergence import simulate_batches
                    percentages, bandwidth_cells = self._density
                    cell = max(inputs.grid.cell_w, inputs.grid.cell_h)
                    result, conv = simulate_batches(
                        simulate, terrain, releases, inputs.params, batches, seed=seed_r,
                        progress=progress, reach_precision=reach_precision,
                        relative_precision=relative_precision, percentages=percentages,
                        density_cell=cell, density_bandwidth=bandwidth_cells * cell,
                        **kwargs)
                    result.convergence = conv
                    for line in conv.text():
                        feedback.pushInfo("Run {}: {}".format(r + 1, line.strip()))
                else:
                    result = simulate(terrain, releases, inputs.params, seed=seed_r,
                                      progress=progress, **kwargs)
            except Cancelled:
                raise self.cancelled() from None
            except ValueError as err:
                raise QgsProcessingException(str(err)) from err
            # the exact mergeable sums (SimulationResult.sums) serve distributed runs only;
            # their builder holds the run's merge state (cell records and histograms), given
            # back here, before the outputs are written
            result.sums = None
            self._report_run(feedback, r + 1, seed_r, releases, result, repetitions)
            runs.append((r + 1, seed_r, releases, result))
        return runs

    def _report_run(self, feedback, run, seed_r, releases, result, repetitions):
        from ..rockgis_plugin.forest_io import tree_text
        s = result.summary
        cog = deposit_runout(result.stops, releases)
        cog_text = ("c.o.g. of the deposit (mass-weighted) at ({:.1f}, {:.1f}), runout "
                    "{:.1f} m from the release centroid".format(*cog) if cog
                    else "no block stopped on the DEM")
        feedback.pushInfo(
            "Run {}/{} (seed {}): {} released block(s), {} final piece(s), {} breakage(s); "
            "volume released {:.6g} m3, deposited {:.6g} m3, left the DEM {:.6g} m3{}{}{}{}; "
            "{}; {:.1f} s.".format(
                run, repetitions, seed_r, s["released_blocks"], s["final_blocks"],
                s["breakages"], s["released_volume"], s["deposited_volume"],
                s["left_dem_volume"],
                ", held by barriers {:.6g} m3".format(s["barrier_volume"])
                if s.get("barrier_volume") else "",
                ", entered nodata holes {:.6g} m3".format(s["nodata_volume"])
                if s.get("nodata_volume") else "",
                ", stopped by a safety limit {:.6g} m3".format(s["limit_volume"])
                if s.get("limit_volume") else "", tree_text(s), cog_text, s["wall_time_s"]))
        if s.get("capped_breakages"):
            feedback.pushWarning(
                "Run {}: {} breakage(s) were skipped because a released block reached "
                "MAX_FRAGMENTS ({} pieces).".format(run, s["capped_breakages"],
                                                    s["max_fragments"]))
        if s.get("warning"):
            feedback.pushWarning("Run {}: {}.".format(run, s["warning"]))

    # ------------------------------------------------------------------------------------
    def _style(self, context, dest_id, qml_name, name=None, band_label=None):
        """Apply resources/styles/<qml_name> when QGIS loads the output ``dest_id`` (and name
        the band line of a raster's legend ``band_label``): rockgis_plugin.styling."""
        style_on_load(context, dest_id, qml_name, name, band_label)

    def _sink(self, parameters, key, context, fields, wkb, crs):
        sink, dest_id = self.parameterAsSink(parameters, key, context, fields, wkb, crs)
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, key))
        return sink, dest_id

    def _write(self, parameters, context, feedback, grid, dem_crs, runs, percentages,
               trajectories_wanted, t_start, times, load_times=None):
        """Trace the density polygons, then write every output. Cancelled (or failed) while
        writing: what was written is removed, so the outputs exist whole or not at all."""
        # density polygons of the stopped blocks of all runs (before anything is written)
        xs = np.concatenate([res.stops["x"][_deposited(res.stops)] for *_x, res in runs])
        ys = np.concatenate([res.stops["y"][_deposited(res.stops)] for *_x, res in runs])
        cell = max(grid.cell_w, grid.cell_h)
        polygons = []
        if xs.size:
            polygons = density_polygons(xs, ys, None, grid.crs_wkt, cell,
                                        DENSITY_BANDWIDTH_CELLS * cell, percentages,
                                        feedback=StageFeedback(feedback, SIMULATION_SHARE,
                                                               DENSITY_SHARE))
        if feedback.isCanceled():
            raise self.cancelled()
        times.lap("density polygons")
        written = []
        try:
            results = self._write_outputs(parameters, context, feedback, grid, dem_crs, runs,
                                          polygons, xs.size, trajectories_wanted, written,
                                          times)
        except BaseException:
            remove_outputs(written, context)
            raise
        if results is None:
            remove_outputs(written, context)
            raise self.cancelled("Cancelled by the user while writing: the outputs written so "
                                 "far were removed; nothing was written.")
        results = self._numbers(feedback, runs, results, t_start)
        # where the time went; the simulation split into trajectories, raster merge and the
        # rest (set-up, assembly of the results)
        kernel = sum(res.summary.get("kernel_time_s", 0.0) for *_x, res in runs)
        merge = sum(res.summary.get("raster_time_s", 0.0) for *_x, res in runs)
        rest = max(0.0, times.phases["simulation"] - kernel - merge)
        feedback.pushInfo(times.text({
            "terrain and kernel load": load_times or {},
            "simulation": {"trajectories": kernel, "raster merge": merge,
                           "set-up and assembly": rest}}))
        return results

    def _write_outputs(self, parameters, context, feedback, grid, dem_crs, runs, polygons,
                       n_stopped, trajectories_wanted, written, times):
        """Write the outputs, appending each destination to ``written`` as it is created;
        None when the user cancels (checked every WRITE_BATCH stop points and between
        outputs)."""
        from ..rockgis_plugin import simulation_io as sio
        from ..rockgis_plugin.raster_io import write_raster

        results = {}
        total_pieces = sum(int(res.stops["x"].size) for _r, _s, _rel, res in runs)
        done = 0
        write_start = SIMULATION_SHARE + DENSITY_SHARE

        def step(count=0):
            nonlocal done
            done += count
            feedback.setProgress(write_start + (100.0 - write_start)
                                 * min(1.0, done / max(2 * total_pieces + 5, 1)))
            return feedback.isCanceled()

        # stop points
        dest = self._write_stop_points(parameters, context, dem_crs, runs, written, step)
        if dest is None:
            return None
        results[self.STOP_POINTS] = dest
        times.lap("writing STOP_POINTS")
        if step():
            return None

        # rasters
        acc = RunRasters(grid.array.shape)
        for _run, _seed, rel, res in runs:
            acc.add(res, len(rel))
        times.lap("raster summaries")
        rasters = (
            (self.PASSAGE_FREQUENCY, [acc.passage], [self.LEGEND_LABELS[self.PASSAGE_FREQUENCY]],
             gdal.GDT_Int32, -1, "passage_frequency.qml"),
            (self.KINETIC_ENERGY, acc.bands("energy"), ["max", "mean", "p95"],
             gdal.GDT_Float32, self.RASTER_NODATA, "kinetic_energy.qml"),
            (self.PASSING_HEIGHT, acc.bands("height"), ["max", "mean", "p95"],
             gdal.GDT_Float32, self.RASTER_NODATA, "passing_height.qml"),
            (self.REACH_PROBABILITY, [acc.reach_probability()],
             [self.LEGEND_LABELS[self.REACH_PROBABILITY]], gdal.GDT_Float32,
             self.RASTER_NODATA, "reach_probability.qml"),
        )
        for key, bands, names, dtype, nodata, qml in rasters:
            path = self.parameterAsOutputLayer(parameters, key, context)
            if not path:
                continue
            written.append(path)
            write_raster(path, bands, names, grid, nodata=nodata, dtype=dtype)
            results[key] = path
            times.lap("writing " + key)
            if step(1):
                return None
        if any(res.tree_impacts for *_x, res in runs):
            from ..rockgis_plugin.forest_io import TREE_IMPACTS, impacts_grid
            path = self.parameterAsOutputLayer(parameters, TREE_IMPACTS, context)
            if path:
                written.append(path)
                write_raster(path, [impacts_grid(runs, grid)], ["Tree impacts"], grid,
                             nodata=-1, dtype=gdal.GDT_Int32)
                results[TREE_IMPACTS] = path
                times.lap("writing " + TREE_IMPACTS)

        # density polygons (traced before writing started)
        if not n_stopped:
            feedback.pushWarning("DENSITY_POLYGONS: no block stopped on the DEM; the layer "
                                 "is empty.")
        dest = write_density_polygons(self, parameters, self.DENSITY_POLYGONS, context,
                                      polygons, dem_crs, DENSITY_POLYGON_FIELDS, feedback,
                                      what="stopped blocks", written=written)
        results[self.DENSITY_POLYGONS] = dest
        times.lap("writing DENSITY_POLYGONS")
        if step(1):
            return None

        # trajectories
        if trajectories_wanted:
            tfields = sio.trajectory_fields()
            sink, dest = self._sink(parameters, self.TRAJECTORIES, context, tfields,
                                    GEOMETRY_LINESTRING_Z, dem_crs)
            written.append(dest)
            for run, _seed, rel, res in runs:
                for feature in sio.trajectory_features(res.trajectories, rel.source_id, run,
                                                       tfields):
                    sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
                if feedback.isCanceled():
                    del sink
                    return None
            del sink
            results[self.TRAJECTORIES] = dest
            times.lap("writing TRAJECTORIES")
            if step():
                return None

        # the convergence check: the reach probability's standard error and the table
        convergences = [(run, res.convergence) for run, _s, _r, res in runs
                        if getattr(res, "convergence", None) is not None]
        if convergences:
            self._write_convergence(parameters, context, grid, dem_crs, convergences, results,
                                    written)
            times.lap("writing the convergence check")

        # barrier crossings, summary and design report
        if getattr(self, "_lines", None) is not None:
            if not self._write_lines(parameters, context, feedback, dem_crs, runs, results,
                                     written):
                return None
            times.lap("writing BARRIER_CROSSINGS")

        # styles only for outputs that are there to stay
        for key, qml in ((self.STOP_POINTS, "stop_points.qml"),
                         (self.BARRIER_CROSSINGS, "barrier_crossings.qml"),
                         (self.PASSAGE_FREQUENCY, "passage_frequency.qml"),
                         (self.KINETIC_ENERGY, "kinetic_energy.qml"),
                         (self.PASSING_HEIGHT, "passing_height.qml"),
                         (self.REACH_PROBABILITY, "reach_probability.qml"),
                         ("TREE_IMPACTS", "tree_impacts.qml"),
                         ("REACH_SE", "reach_se.qml"),
                         (self.DENSITY_POLYGONS, "density_polygons.qml")):
            if key in results:
                self._style(context, results[key], qml,
                            band_label=self.LEGEND_LABELS.get(key))
        times.lap("styles")
        return results

    def _write_lines(self, parameters, context, feedback, dem_crs, runs, results, written):
        """BARRIER_CROSSINGS, BARRIER_SUMMARY and BARRIER_REPORT (those asked for); False when
        the user cancels."""
        from ..rockfall.barriers import CROSSING_FIELDS, summary_rows
        from ..rockgis_plugin import barrier_io as bio

        lines = self._lines
        if self.parameterAsOutputLayer(parameters, self.BARRIER_CROSSINGS, context):
            dest = self._write_points(
                parameters, self.BARRIER_CROSSINGS, context, bio.crossing_fields(), dem_crs,
                runs, written, lambda n=0: feedback.isCanceled(),
                lambda res, run: (res.crossings,
                                  bio.crossing_columns(res.crossings, lines, run)),
                lambda res, run, fields: bio.crossing_features(res.crossings, lines, run,
                                                               fields))
            if dest is None:
                return False
            results[self.BARRIER_CROSSINGS] = dest
        # every run's crossings together, with their run numbers
        together = {name: np.concatenate([res.crossings[name] for *_x, res in runs])
                    for name in CROSSING_FIELDS}
        together["run"] = np.concatenate([np.full(res.crossings["line"].size, run, np.int64)
                                          for run, _s, _r, res in runs])
        rows = summary_rows(together, lines, runs=[run for run, *_x in runs])
        self._write_table(parameters, self.BARRIER_SUMMARY, context, bio.summary_fields(),
                          lambda fields: bio.summary_features(rows, fields), dem_crs, written,
                          results)
        report = self.parameterAsFileOutput(parameters, self.BARRIER_REPORT, context)
        if report:
            written.append(report)
            bio.write_design_report(report, together, lines, rows)
            results[self.BARRIER_REPORT] = report
        for row in rows:
            if row["run"] in (0, runs[0][0]) and (row["run"] == 0 or len(runs) == 1):
                feedback.pushInfo(_line_text(row))
        return True

    def _write_table(self, parameters, key, context, fields, features, dem_crs, written,
                     results):
        """The table (no geometry) ``key``, if asked for: ``features(fields)`` its rows."""
        if not self.parameterAsOutputLayer(parameters, key, context):
            return
        sink, dest = self._sink(parameters, key, context, fields, GEOMETRY_NONE, dem_crs)
        written.append(dest)
        sink.addFeatures(list(features(fields)), QgsFeatureSink.Flag.FastInsert)
        del sink
        results[key] = dest

    def _write_convergence(self, parameters, context, grid, dem_crs, convergences, results,
                           written):
        """REACH_SE and CONVERGENCE (those asked for; small: no cancel point inside)."""
        from ..rockgis_plugin import convergence_io as cio
        from ..rockgis_plugin.raster_io import write_raster

        path = self.parameterAsOutputLayer(parameters, cio.REACH_SE, context)
        if path:
            written.append(path)
            write_raster(path, [cio.combined_se([c for _r, c in convergences])],
                         ["Standard error of the reach probability"], grid,
                         nodata=self.RASTER_NODATA, dtype=gdal.GDT_Float32)
            results[cio.REACH_SE] = path
        self._write_table(parameters, cio.CONVERGENCE, context, cio.table_fields(),
                          lambda fields: cio.table_features(convergences, fields), dem_crs,
                          written, results)

    def _write_stop_points(self, parameters, context, dem_crs, runs, written, step):
        """Write STOP_POINTS; its destination, or None when the user cancels (_write_points).
        """
        from ..rockgis_plugin import simulation_io as sio
        trees = any("tree_impacts" in res.stops for *_x, res in runs)
        return self._write_points(
            parameters, self.STOP_POINTS, context, sio.stop_fields(trees), dem_crs, runs,
            written,
            step, lambda res, run: (res.stops, sio.stop_columns(res.stops, run)),
            lambda res, run, fields: sio.stop_features(res.stops, run, fields))

    def _write_points(self, parameters, key, context, fields, dem_crs, runs, written, step,
                      columns, features):
        """Write the PointZ layer ``key`` of every run; its destination, or None when the user
        cancels. ``step(n)`` reports n more features written and returns True when the user
        has cancelled; ``columns(result, run)``: (a dict with the arrays x, y, z, one list per
        field in field order); ``features(result, run, fields)``: the same as QgsFeatures.

        The layer is created by the feature sink. A GeoPackage file given by its path (what
        qgis_process and most dialog runs write) then gets its rows in bulk, in one SQL
        transaction (rockgis_plugin.gpkg_writer: the same features, fields, ids, spatial
        index and extent as the sink writes, several times faster); temporary outputs,
        memory layers, provider URIs and other formats get the features through the sink,
        WRITE_BATCH at a time."""
        from ..rockgis_plugin import gpkg_writer
        from ..rockgis_plugin.outputs import given_destination

        sink, dest = self._sink(parameters, key, context, fields, GEOMETRY_POINT_Z, dem_crs)
        written.append(dest)
        path = None
        if given_destination(parameters, key, context) is not None:
            path = gpkg_writer.geopackage_path(dest)
        if path is not None:
            del sink  # the empty layer, as the sink makes it
            try:
                layer = gpkg_writer.open_points(path, fields.names())
            except gpkg_writer.NotBulkWritable:
                layer = None
            if layer is not None:
                for run, _seed, _rel, res in runs:
                    xyz, cols = columns(res, run)
                    layer.append(xyz["x"], xyz["y"], xyz["z"], cols)
                    if step(len(xyz["x"])):
                        layer.rollback()
                        return None
                layer.commit()
                return dest
            # not a layer the bulk writer knows (never seen): through the sink after all
            sink, dest = self._sink(parameters, key, context, fields, GEOMETRY_POINT_Z,
                                    dem_crs)
        for run, _seed, _rel, res in runs:
            batch = []
            for feature in features(res, run, fields):
                batch.append(feature)
                if len(batch) == WRITE_BATCH:
                    sink.addFeatures(batch, QgsFeatureSink.Flag.FastInsert)
                    batch = []
                    if step(WRITE_BATCH):
                        del sink
                        return None
            sink.addFeatures(batch, QgsFeatureSink.Flag.FastInsert)
            step(len(batch))
        del sink
        return dest

    def _numbers(self, feedback, runs, results, t_start):
        # numbers and the summary
        totals = {k: 0.0 for k in ("released_blocks", "final_blocks", "released_volume",
                                   "deposited_volume", "left_dem_volume", "nodata_volume",
                                   "breakages", "barrier_volume", "tree_stopped",
                                   "tree_volume")}
        for *_x, res in runs:
            for k in totals:
                totals[k] += res.summary.get(k, 0)
        results.update({
            "RELEASED_BLOCKS": int(totals["released_blocks"]),
            "FINAL_BLOCKS": int(totals["final_blocks"]),
            "RELEASED_VOLUME": float(totals["released_volume"]),
            "DEPOSITED_VOLUME": float(totals["deposited_volume"]),
            "LEFT_DEM_VOLUME": float(totals["left_dem_volume"]),
            "NODATA_VOLUME": float(totals["nodata_volume"]),
            "BREAKAGES": int(totals["breakages"]),
            "BARRIER_VOLUME": float(totals["barrier_volume"]),
            "TREE_STOPPED": int(totals["tree_stopped"]),
            "TREE_VOLUME": float(totals["tree_volume"]),
        })
        checks = [res.convergence for *_x, res in runs
                  if getattr(res, "convergence", None) is not None]
        results["CONVERGED"] = (int(all(c.enough for c in checks)) if checks else -1)
        results["BLOCKS_NEEDED"] = max((c.blocks_needed for c in checks), default=0)
        if len(runs) > 1:
            feedback.pushInfo(
                "All {} runs: {} released block(s), {} final piece(s), {} breakage(s); volume "
                "released {:.6g} m3, deposited {:.6g} m3, left the DEM {:.6g} m3{}.".format(
                    len(runs), results["RELEASED_BLOCKS"], results["FINAL_BLOCKS"],
                    results["BREAKAGES"], results["RELEASED_VOLUME"],
                    results["DEPOSITED_VOLUME"], results["LEFT_DEM_VOLUME"],
                    ", entered nodata holes {:.6g} m3".format(results["NODATA_VOLUME"])
                    if results["NODATA_VOLUME"] else ""))
        feedback.pushInfo("Done in {:.1f} s.".format(time.perf_counter() - t_start))
        feedback.setProgress(100.0)
        return results


def _deposited(stops):
    """The pieces that came to rest on the slope: stopped, held by a barrier or by a tree."""
    from ..rockfall.simulate import DEPOSITED_STATUS
    return np.isin(stops["status"], DEPOSITED_STATUS)


def _line_text(row):
    """The log line of a barrier's or evaluation line's summary row (all runs)."""
    head = "{} {}{}: {} piece(s) reached it".format(
        "Barrier" if row["kind"] == "barrier" else "Evaluation line", row["line"],
        " ('{}')".format(row["name"]) if row["name"] else "", row["reaching"])
    if row["kind"] == "barrier":
        head += ", {} stopped, {} broke through, {} passed over".format(
            row["stopped"], row["broke_through"], row["passed_over"])
    if row["reaching"]:
        head += "; energy p95 {:.1f} kJ, max {:.1f} kJ; passing height p95 {:.2f} m".format(
            row["energy_p95"], row["energy_max"], row["height_p95"])
        head += "; {} fragment(s)".format(row["fragments"])
    return head + "."
