"""The simulation inputs of rockgis:simulaterockfall and rockgis:calibrate: declared and read once.

Both algorithms simulate with the same inputs: the DEM, the ground cover and its table, the
release points with their defaults, the IBSD, and the parameters of ``rockfall.params``
(their one table). :func:`add_simulation_parameters` declares them on an algorithm (numbers
and switches from the table: title, default, bounds, help, Advanced flag), :func:`check_inputs`
checks what ``checkParameterValues`` can check without reading layers, and
:func:`read_inputs` reads and checks them all, before any work, into a
:class:`SimulationInputs`. Inputs still to come (barriers, forest) are read here as well, so
that both algorithms get them at once.

Every error is a QgsProcessingException naming the parameter key at fault.
"""
from dataclasses import dataclass

from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsProcessingException,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
)
from qgis.PyQt.QtCore import QCoreApplication

from ..rockfall.coverage import (COLUMNS as COVERAGE_COLUMNS, FOREST as COVERAGE_FOREST,
                                 ROUGHNESS as COVERAGE_ROUGHNESS)
from ..rockfall.coverage import CoverageTable
from ..rockfall.params import (MODEL_PARAMETERS, PARAMETERS, TRANSLATION_CONTEXT,
                               ParameterError, Params)
from . import simulation_io as sio
from .compat import FLAG_ADVANCED, NUMBER_DOUBLE, NUMBER_INTEGER, SOURCE_POINT, SOURCE_VECTOR

DEM = "DEM"
COVERAGE = "COVERAGE"
COVERAGE_TABLE = "COVERAGE_TABLE"
SOURCES = "SOURCES"
IBSD = "IBSD"
IBSD_FIELD = "IBSD_FIELD"


def tr(text):
    return QCoreApplication.translate("RockGIS", text)


def tr_table(text):
    """A title or help text of rockfall.params.PARAMETERS, translated (they are marked there
    with QT_TRANSLATE_NOOP in this context)."""
    return QCoreApplication.translate(TRANSLATION_CONTEXT, text)


def table_parameter(spec):
    """The Processing parameter of one row of rockfall.params.PARAMETERS, help and flags set."""
    if spec.kind == "bool":
        param = QgsProcessingParameterBoolean(spec.key, tr_table(spec.title),
                                              defaultValue=spec.default)
    else:
        low, high = spec.dialog_bounds()
        kwargs = {}
        if low is not None:
            kwargs["minValue"] = low
        if high is not None:
            kwargs["maxValue"] = high
        param = QgsProcessingParameterNumber(spec.key, tr_table(spec.title),
                                             NUMBER_INTEGER if spec.integer else NUMBER_DOUBLE,
                                             spec.default, **kwargs)
    param.setHelp(tr_table(spec.help))
    if spec.advanced:
        param.setFlags(param.flags() | FLAG_ADVANCED)
    return param


def _layer_parameters():
    """The layer and file inputs: key -> (parameter, help), translated."""
    dem = QgsProcessingParameterRasterLayer(DEM, tr("DEM (projected CRS, metres)"))
    dem.setHelp(tr(
        "Digital elevation model, band 1, heights in m, in a projected CRS with metre "
        "units and true scale at the DEM (within 1 %: Web Mercator EPSG:3857 and the like "
        "are refused, with the factor and the UTM zone to use), north-up. Nodata cells end "
        "a trajectory: nodata connected to the raster's border (the DEM's outline) with "
        "status left_dem, holes of nodata inside the DEM with status nodata; holes are "
        "reported (count, share, where) before the run."))
    coverage = QgsProcessingParameterRasterLayer(COVERAGE, tr("Ground cover (classes)"),
                                                 optional=True)
    coverage.setHelp(tr(
        "Optional raster of integer ground-cover classes (codes of the coverage table). It "
        "is resampled onto the DEM grid (nearest neighbour) whatever its extent, cell size "
        "or CRS; DEM cells it does not cover get DEFAULT_CLASS (with a warning giving their "
        "share). Without it the whole DEM is DEFAULT_CLASS."))
    table = QgsProcessingParameterFile(COVERAGE_TABLE, tr("Coverage table (CSV)"),
                                       extension="csv", optional=True)
    table.setHelp(tr(
        "Optional CSV with header {}: the normal and tangential "
        "restitution coefficients (0-1) and the rolling friction coefficient of every "
        "class. Optional columns {} give the terrain roughness: the heights (m) of the "
        "obstacles a block meets in 70, 20 and 10 % of its impacts (as Rockyfor3D's); they "
        "tilt the impact normal by up to atan(height / block radius) and raise the rolling "
        "friction likewise, so small blocks feel them more (docs/model.md). Without them, "
        "no roughness. Optional columns {} describe a class's protection forest: stems per "
        "hectare (0-2000), their mean diameter at breast height and its standard deviation "
        "(cm, 0-200); pieces then meet trees (docs/model.md, \"Protection forest\"; the "
        "STEM_DENSITY, MEAN_DBH and DBH_STD rasters override them). Columns separated by "
        "commas, or by semicolons or tabs (then decimal commas such as 0,37 are read too). "
        "Default: the paper's Table 1 (1 forest 0.20/0.40, 2 talus deposit 0.37/0.50, 3 bare "
        "rock 0.52/0.70).").format(
            ",".join(COVERAGE_COLUMNS), ",".join(COVERAGE_ROUGHNESS),
            ",".join(COVERAGE_FOREST)))
    sources = QgsProcessingParameterFeatureSource(SOURCES, tr("Release points"),
                                                  [SOURCE_POINT])
    sources.setHelp(tr(
        "Release points, in any CRS (transformed to the DEM's). Optional fields, matched "
        "without regard to case: n_blocks, volume (m3), height (release height above "
        "ground, m), vx, vy, vz (initial velocity, m/s); an integer source_id numbers them "
        "in the outputs. Multipoints with several points are refused: split them first. Z "
        "values of the points are ignored (with a warning): blocks start at the value of "
        "the height field, or RELEASE_HEIGHT, above the DEM's ground."))
    ibsd = QgsProcessingParameterFeatureSource(
        IBSD, tr("In situ block size distribution (IBSD)"), [SOURCE_VECTOR], optional=True)
    ibsd.setHelp(tr(
        "Optional table or layer with one block volume (m3) per feature, or a one-column "
        ".csv or .txt file: one volume per line, after an optional header line naming the "
        "column (IBSD_FIELD is not needed then). When given, each block is assigned to a "
        "random release point, anew for every run (seed), and N_BLOCKS, n_blocks and the "
        "volumes of the release points are ignored."))
    ibsd_field = QgsProcessingParameterField(IBSD_FIELD, tr("IBSD volume field (m3)"),
                                             defaultValue="volume",
                                             parentLayerParameterName=IBSD, optional=True)
    ibsd_field.setHelp(tr("Field of IBSD holding the block volumes in m3 (numbers, > 0)."))
    return {DEM: dem, COVERAGE: coverage, COVERAGE_TABLE: table, SOURCES: sources, IBSD: ibsd,
            IBSD_FIELD: ibsd_field}


#: Where the layer inputs stand among the rows of the table (the dialog's order): before
#: DEFAULT_CLASS the DEM and the ground cover, before N_BLOCKS the release points, after
#: RELEASE_HEIGHT the IBSD.
_LAYERS_BEFORE = {"DEFAULT_CLASS": (DEM, COVERAGE, COVERAGE_TABLE), "N_BLOCKS": (SOURCES,)}
_LAYERS_AFTER = {"RELEASE_HEIGHT": (IBSD, IBSD_FIELD)}


def add_simulation_parameters(alg):
    """Declare every simulation input on ``alg`` (a QgsProcessingAlgorithm), in the dialog's
    order. Returns {key: parameter} of what was added (to adjust a default or a help)."""
    layers = _layer_parameters()
    added = {}

    def add(param):
        alg.addParameter(param)
        added[param.name()] = param

    for spec in PARAMETERS:
        for key in _LAYERS_BEFORE.get(spec.key, ()):
            add(layers[key])
        add(table_parameter(spec))
        for key in _LAYERS_AFTER.get(spec.key, ()):
            add(layers[key])
    return added


# --- reading ------------------------------------------------------------------------------------

def generic_check_values(parameters):
    """The parameters for QgsProcessingAlgorithm.checkParameterValues: without IBSD when it is
    a one-column text file, which the generic check refuses as a layer it cannot load
    (read_ibsd_file reads it, read_ibsd checks it)."""
    if sio.ibsd_text_file(parameters.get(IBSD)) is None:
        return parameters
    return {k: v for k, v in parameters.items() if k != IBSD}


def read_params(alg, parameters, context):
    """rockfall.Params from the parameters, validated (the error names the parameter key)."""
    values = {}
    for spec in MODEL_PARAMETERS:
        read = (alg.parameterAsBoolean if spec.kind == "bool" else
                alg.parameterAsInt if spec.integer else alg.parameterAsDouble)
        values[spec.field] = read(parameters, spec.key, context)
    params = Params(**values)
    try:
        params.validate()
    except ParameterError as err:
        raise QgsProcessingException("{}: {}".format(err.key, err)) from err
    return params


def read_table(alg, parameters, context):
    """The CoverageTable of COVERAGE_TABLE (the paper's Table 1 without one)."""
    path = alg.parameterAsFile(parameters, COVERAGE_TABLE, context)
    if not path:
        return CoverageTable.default()
    try:
        return CoverageTable.from_csv(path)
    except ValueError as err:
        raise QgsProcessingException("{}: {}".format(COVERAGE_TABLE, err)) from err


def read_ibsd(alg, parameters, context, feedback=None, text_only=False):
    """The IBSD block volumes (m3), or None without an IBSD: from a one-column text file
    (read_ibsd_file), otherwise from the table or layer (read_ibsd, field IBSD_FIELD; not with
    ``text_only``: checkParameterValues checks the file the generic check skipped, and leaves a
    layer to processAlgorithm)."""
    path = sio.ibsd_text_file(parameters.get(IBSD))
    if path is not None:
        volumes, header = sio.read_ibsd_file(path)
        if feedback is not None:
            feedback.pushInfo("IBSD: {} block volume(s) read from the one-column file {}{}."
                              .format(volumes.size, path,
                                      " (column '{}')".format(header) if header else ""))
        return volumes
    if text_only:
        return None
    source = alg.parameterAsSource(parameters, IBSD, context)
    if source is None:
        return None
    field = alg.parameterAsString(parameters, IBSD_FIELD, context) or "volume"
    return sio.read_ibsd(source, field)


def check_inputs(alg, parameters, context):
    """What checkParameterValues checks of the simulation inputs (the parameters, the table,
    an IBSD text file); QgsProcessingException naming the key at fault."""
    read_params(alg, parameters, context)
    read_table(alg, parameters, context)
    read_ibsd(alg, parameters, context, text_only=True)


@dataclass
class SimulationInputs:
    """The simulation inputs of one algorithm run, read and checked.

    params: rockfall.Params; table: rockfall.CoverageTable; default_class, seed, repetitions:
    int; grid: the DEM (raster_io.RasterGrid); dem_crs: its QgsCoordinateReferenceSystem;
    coverage: classes on the DEM grid (float array, NaN uncovered) or None; points: the
    release points (simulation_io.read_sources: arrays x, y, fid, source_id, n_blocks,
    volume, height, vx, vy, vz), used_fields: the names of their fields used; defaults: the
    release defaults {"n_blocks", "volume", "height"}; ibsd: block volumes (m3) or None;
    coverage_index: the coverage's rockfall.CoverageIndex for ``table`` (or None), which the
    local runs take instead of ``coverage`` (mapped once, when it was checked).
    """

    params: object
    table: object
    default_class: int
    seed: int
    repetitions: int
    grid: object
    dem_crs: object
    coverage: object
    points: dict
    used_fields: list
    defaults: dict
    ibsd: object
    coverage_index: object = None

    @property
    def local_coverage(self):
        """What a local run takes as its coverage: the index (mapped once) if there is one,
        else ``coverage``."""
        return self.coverage_index if self.coverage_index is not None else self.coverage

    @property
    def blocks_per_run(self):
        """Blocks released by one run."""
        return int(self.ibsd.size if self.ibsd is not None else self.points["n_blocks"].sum())

    def releases(self, seed, by_point=False):
        """The rockfall.Releases of a run with ``seed`` (the IBSD blocks are assigned to the
        release points anew for every seed; without an IBSD the seed plays no part). With
        ``by_point`` and no IBSD: the same blocks as a rockfall.releases.PointReleases, which
        holds no array per block (a regional run)."""
        from ..rockfall import Releases
        from ..rockfall.releases import PointReleases

        p = self.points
        try:
            if by_point and self.ibsd is None:
                return PointReleases(p["x"], p["y"], p["height"], p["volume"], p["n_blocks"],
                                     p["vx"], p["vy"], p["vz"], p["source_id"])
            if self.ibsd is not None:
                return Releases.from_ibsd(self.ibsd, p["x"], p["y"], p["height"], seed,
                                          p["vx"], p["vy"], p["vz"], p["source_id"])
            return Releases.from_sources(p["x"], p["y"], p["height"], p["volume"],
                                         p["n_blocks"], p["vx"], p["vy"], p["vz"],
                                         p["source_id"])
        except ValueError as err:
            raise QgsProcessingException("{}: {}".format(SOURCES, err)) from err

    def terrain(self, feedback, times=None):
        """The rockfall.Terrain, with the kernels loaded (simulation_io.prepare_terrain;
        ``times``: a dict that gets the seconds of its parts)."""
        return sio.prepare_terrain(self.grid, self.points, feedback, times)


def read_inputs(alg, parameters, context, feedback):
    """Read and check every simulation input of ``parameters`` (before any work): a
    SimulationInputs. Raises QgsProcessingException naming the key at fault."""
    params = read_params(alg, parameters, context)
    table = read_table(alg, parameters, context)
    default_class = alg.parameterAsInt(parameters, "DEFAULT_CLASS", context)
    seed = alg.parameterAsInt(parameters, "SEED", context)
    repetitions = alg.parameterAsInt(parameters, "REPETITIONS", context)

    dem_layer = alg.parameterAsRasterLayer(parameters, DEM, context)
    if dem_layer is None:
        raise QgsProcessingException(alg.invalidRasterError(parameters, DEM))
    grid = sio.read_dem(dem_layer)
    dem_crs = QgsCoordinateReferenceSystem.fromWkt(grid.crs_wkt)
    if not dem_crs.isValid():
        dem_crs = dem_layer.crs()
    coverage_layer = alg.parameterAsRasterLayer(parameters, COVERAGE, context)
    coverage, coverage_index = sio.prepare_coverage(coverage_layer, grid, table, default_class,
                                                    feedback, indexed=True)

    sources = alg.parameterAsSource(parameters, SOURCES, context)
    if sources is None:
        raise QgsProcessingException(alg.invalidSourceError(parameters, SOURCES))
    defaults = {"n_blocks": alg.parameterAsInt(parameters, "N_BLOCKS", context),
                "volume": alg.parameterAsDouble(parameters, "BLOCK_VOLUME", context),
                "height": alg.parameterAsDouble(parameters, "RELEASE_HEIGHT", context)}
    points, used_fields = sio.read_sources(sources, context, dem_crs, defaults,
                                           feedback=feedback)
    ibsd = read_ibsd(alg, parameters, context, feedback)
    return SimulationInputs(params, table, default_class, seed, repetitions, grid, dem_crs,
                            coverage, points, used_fields, defaults, ibsd, coverage_index)
