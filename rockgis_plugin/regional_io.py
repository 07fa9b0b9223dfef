"""Regional runs of rockgis:simulaterockfall: the dask engine with TILE_SIZE, for DEMs too large
for one process's memory.

What differs from an ordinary run (the same seed gives the same stops and raster values):
- The client never reads the whole DEM: it reads the DEM's size, grid and CRS, checks the
  release points with small windowed reads, and resamples the ground cover onto the DEM's
  grid with ``gdal.Warp`` into a tiled GeoTIFF in the work folder. The workers read their
  windows of both files (``rockgis_plugin.gdal_window.GdalWindowReader``).
- Each task's window is its release points plus MAX_RUNOUT (grown up to twice that where
  blocks reach its edge; blocks still cut are reported).
- The rasters are written tile by tile straight into the destination GeoTIFFs, or for a .vrt
  destination into GeoTIFF tiles of their own beside it and a VRT over them
  (:class:`DestinationTiles`), as the run finishes each tile.
- Each task writes its stop records into the work folder; they are gathered into
  STOP_POINTS one task at a time (``rockfall.distributed.StreamedStops``), and the density
  polygons come from the merged grid of stops per cell (``rockgis_plugin.tiled_density``).

- The tasks go tile by tile, and the open tiles (those a task still to finish may touch) are
  held in the client's memory up to TILE_MEMORY; beyond it, the ones touched longest ago go
  to the work folder until a task touches them again (``rockfall.tile_store``).

The client then holds the release records and at most TILE_MEMORY of open tiles (plus the
tiles of the task it is merging), never the whole grid or every stop, whatever the region's
width; a worker holds its task's window. What the regional path does not do (refused before
any work, naming the parameter): repetitions, trajectories, barriers and evaluation lines,
forests, convergence batches, and raster formats other than GeoTIFF (or a VRT of tiles).
"""

import math
import os
import shutil
import tempfile
import uuid
from types import SimpleNamespace

import numpy as np
from osgeo import gdal
from qgis.core import (QgsCoordinateReferenceSystem, QgsProcessingException,
                       QgsProcessingParameterFile, QgsProcessingParameterNumber)
from qgis.PyQt.QtCore import QCoreApplication

from .compat import NUMBER_DOUBLE, NUMBER_INTEGER
from .raster_io import FileGrid

MAX_RUNOUT = "MAX_RUNOUT"
TILE_SIZE = "TILE_SIZE"
WORK_FOLDER = "WORK_FOLDER"
TILE_MEMORY = "TILE_MEMORY"

#: Default of TILE_MEMORY (MB).
TILE_MEMORY_MB = 1024

#: Nodata of the ground cover resampled onto the DEM's grid (no class code can be this).
COVER_NODATA = -2147483648

#: Creation options of the rasters written tile by tile.
TILED_GTIFF = ["TILED=YES", "COMPRESS=DEFLATE", "BIGTIFF=YES", "SPARSE_OK=TRUE"]

#: Released blocks per task of a regional run: it bounds what the client reads back from a
#: task's stop file at a time (and a worker's records), whatever the number of blocks.
BLOCKS_PER_TASK = 20000

#: GDAL's block cache in the client during a regional run (bytes).
GDAL_CACHE_BYTES = 256 * 1024 * 1024

#: Cells per side of the blocks in which the client reads a file (coverage checks).
SCAN_BLOCK = 2048


def tr(text):
    return QCoreApplication.translate("RockGIS", text)


def regional_parameters():
    """(parameter, help) of the Advanced inputs of regional runs."""
    runout = QgsProcessingParameterNumber(MAX_RUNOUT, tr("Largest runout for task windows (m)"),
                                          NUMBER_DOUBLE, 0.0, minValue=0.0)
    tile = QgsProcessingParameterNumber(TILE_SIZE, tr("Tile size of a regional run (cells)"),
                                        NUMBER_INTEGER, 0, minValue=0)
    memory = QgsProcessingParameterNumber(TILE_MEMORY,
                                          tr("Memory for open tiles of a regional run (MB)"),
                                          NUMBER_INTEGER, TILE_MEMORY_MB, minValue=1)
    folder = QgsProcessingParameterFile(WORK_FOLDER, tr("Work folder of a regional run"),
                                        behavior=QgsProcessingParameterFile.Folder,
                                        optional=True)
    return [
        (runout, tr(
            "Dask engine only. Each task reads the DEM only within this distance (m) of its "
            "release points; a task whose blocks reach the edge of its window runs again on "
            "a window twice as large (up to the whole DEM, or up to twice this value in a "
            "regional run), and blocks still cut are reported. 0: every task reads the whole "
            "DEM. Choose a little more than the longest runout you expect.")),
        (tile, tr(
            "Dask engine only; 0 (the default) is an ordinary run. A value of 256 or more makes "
            "a regional run for DEMs too large for memory: the workers read their windows of the"
            " DEM and ground-cover files, the rasters are written tile by tile (tiles of this "
            "many cells) into the destination GeoTIFFs (a .vrt destination such as energy.vrt: "
            "one GeoTIFF per tile in the folder energy_tiles beside it, and the VRT over them), "
            "each task writes its stop points into WORK_FOLDER and they are gathered from there,"
            " and the density polygons come from the merged grid of stops per cell. Needs "
            "MAX_RUNOUT, a DEM file the workers can read, one repetition, GeoTIFF or VRT raster "
            "outputs, and no trajectories, barriers, evaluation lines, forest or convergence "
            "batches. The same seed gives the same stops and raster values as an ordinary run, "
            "except on DEMs with nodata holes: a window cannot tell a hole from the DEM's "
            "outline, so pieces that reach one end as left_dem, not nodata.")),
        (memory, tr(
            "Regional runs only (TILE_SIZE > 0). The client keeps a tile in memory while a "
            "task still to finish may touch it; such open tiles beyond this many megabytes "
            "(those touched longest ago first) go to WORK_FOLDER and are read back when a task "
            "touches them again, with the same values. This bounds the client's memory "
            "whatever the region's width. A tile costs about 40 bytes per cell plus 676 per "
            "cell a piece passed (a 1024-cell tile: 42 MB and more); the tiles of the task "
            "being merged are always held.")),
        (folder, tr(
            "Regional runs: a folder this computer and every Dask worker can read and write "
            "(a shared file system for a remote cluster), for the stop files of the tasks, "
            "the ground cover resampled onto the DEM grid and the open tiles over "
            "TILE_MEMORY; a sub-folder is made and removed "
            "at the end. Empty: a temporary folder on this computer (enough for the local "
            "cluster).")),
    ]


def read_regional(alg, parameters, context, engine):
    """(max_runout_m or None, tile size or 0, work folder or "", tile memory in MB) after
    their checks; QgsProcessingException naming the parameter at fault."""
    runout = alg.parameterAsDouble(parameters, MAX_RUNOUT, context)
    tile = alg.parameterAsInt(parameters, TILE_SIZE, context)
    memory = alg.parameterAsInt(parameters, TILE_MEMORY, context)
    folder = (alg.parameterAsFile(parameters, WORK_FOLDER, context) or "").strip()
    if engine != "dask":
        for key, value in ((MAX_RUNOUT, runout), (TILE_SIZE, tile)):
            if value:
                raise QgsProcessingException(
                    "{}: applies to the dask engine only (ENGINE is local); set ENGINE to 1 "
                    "(dask) or {} to 0.".format(key, key))
        return None, 0, "", memory
    if tile and tile < 256:
        raise QgsProcessingException(
            "TILE_SIZE: {} cells is too small for a regional run (at least 256; 0 for an "
            "ordinary run).".format(tile))
    if tile and not runout:
        raise QgsProcessingException(
            "TILE_SIZE: a regional run needs MAX_RUNOUT, the largest runout (m) that bounds "
            "each task's window; set MAX_RUNOUT to a little more than the longest runout "
            "you expect.")
    if folder and not os.path.isdir(folder):
        raise QgsProcessingException("WORK_FOLDER: '{}' is not a folder.".format(folder))
    if memory < 1:
        raise QgsProcessingException(
            "TILE_MEMORY: {} MB is too little for the open tiles of a regional run (at least "
            "1; default {}).".format(memory, TILE_MEMORY_MB))
    return (runout or None), tile, folder, memory


def refuse_unsupported(alg, parameters, context, inputs_table, repetitions):
    """Refuse what the regional path does not do, naming the parameter."""
    from .barrier_io import BARRIERS
    from .forest_io import DBH_STD, MEAN_DBH, STEM_DENSITY

    if repetitions != 1:
        raise QgsProcessingException(
            "REPETITIONS: a regional run (TILE_SIZE > 0) makes one run; set REPETITIONS to 1 "
            "and run the algorithm again with another SEED for more.")
    if alg.parameterAsOutputLayer(parameters, "TRAJECTORIES", context):
        raise QgsProcessingException(
            "TRAJECTORIES: not recorded in a regional run (TILE_SIZE > 0); leave it unset.")
    for key in (BARRIERS, "EVALUATION_LINES"):
        if parameters.get(key):
            raise QgsProcessingException(
                "{}: barriers and evaluation lines are not available in a regional run "
                "(TILE_SIZE > 0); leave {} empty or set TILE_SIZE to 0.".format(key, key))
    for key in (STEM_DENSITY, MEAN_DBH, DBH_STD):
        if parameters.get(key):
            raise QgsProcessingException(
                "{}: forests are not available in a regional run (TILE_SIZE > 0); leave it "
                "empty or set TILE_SIZE to 0.".format(key))
    if inputs_table.has_forest:
        raise QgsProcessingException(
            "COVERAGE_TABLE: its stems_per_ha columns describe a forest, which a regional run "
            "(TILE_SIZE > 0) does not simulate; use a table without forest columns or set "
            "TILE_SIZE to 0.")
    if alg.parameterAsInt(parameters, "CONVERGENCE_BATCHES", context):
        raise QgsProcessingException(
            "CONVERGENCE_BATCHES: not available in a regional run (TILE_SIZE > 0); set it "
            "to 0.")
    for key in alg.RASTER_LAYOUTS:
        path = alg.parameterAsOutputLayer(parameters, key, context)
        if path and os.path.splitext(path)[1].lower() not in (".tif", ".tiff", ".vrt"):
            raise QgsProcessingException(
                "{}: a regional run writes its rasters tile by tile, as a GeoTIFF or as a VRT "
                "of GeoTIFF tiles; give a .tif or .vrt file name (got '{}').".format(key, path))
        if path and is_vrt(path):
            _VrtOutput.check(key, path)


def dem_grid(alg, parameters, context):
    """The FileGrid of the DEM and its QgsCoordinateReferenceSystem, after the CRS check."""
    from .simulation_io import check_dem_crs

    layer = alg.parameterAsRasterLayer(parameters, "DEM", context)
    if layer is None:
        raise QgsProcessingException(alg.invalidRasterError(parameters, "DEM"))
    check_dem_crs(layer.crs(), "DEM", layer.extent())
    path = layer.source() if layer.providerType() == "gdal" else ""
    ds = gdal.Open(path, gdal.GA_ReadOnly) if path else None
    if ds is None:
        raise QgsProcessingException(
            "DEM: a regional run (TILE_SIZE > 0) needs a raster file the workers can read "
            "with GDAL; '{}' cannot be opened. Save the layer as a GeoTIFF first.".format(path))
    grid = FileGrid(path)
    if grid.width < 2 or grid.height < 2:
        raise QgsProcessingException("DEM has {} x {} cells; at least 2 x 2 are needed."
                                     .format(grid.width, grid.height))
    crs = QgsCoordinateReferenceSystem.fromWkt(grid.crs_wkt)
    if not crs.isValid():
        crs = layer.crs()
        grid.crs_wkt = crs.toWkt()
    return grid, crs


def check_points(grid, x, y, fid):
    """Refuse release points outside the DEM or on its nodata, naming their features: the four
    cell centres around each point (its bilinear ground) must hold data. Reads 2 x 2 windows,
    never the grid."""
    from .simulation_io import _list_ids

    ds = grid.dataset()
    band = ds.GetRasterBand(1)
    # positions in cell-centre units: the usable area is [0, width - 1] x [0, height - 1]
    # (half a cell inside the edge, as rockfall.Terrain.height); the node to the north-west
    # of the point is the bilinear patch's first, the last patch also holds the last centre
    u = (np.asarray(x, np.float64) - grid.x_min) / grid.cell_w - 0.5
    v = (grid.y_max - np.asarray(y, np.float64)) / grid.cell_h - 0.5
    bad = ~((u >= 0) & (u <= grid.width - 1) & (v >= 0) & (v <= grid.height - 1))
    c = np.minimum(np.floor(np.where(bad, 0, u)), grid.width - 2).astype(np.int64)
    r = np.minimum(np.floor(np.where(bad, 0, v)), grid.height - 2).astype(np.int64)
    for i in np.flatnonzero(~bad):
        values = band.ReadAsArray(int(c[i]), int(r[i]), 2, 2).astype(np.float64)
        bad[i] = grid.nodata_of(values).any()
    if bad.any():
        raise QgsProcessingException(
            "SOURCES: release point(s) of feature(s) {} lie outside the DEM or on its nodata "
            "cells (the usable area ends half a cell inside the DEM's edge).".format(
                _list_ids(np.asarray(fid)[bad])))


def _blocks(rows, cols, size=SCAN_BLOCK):
    for r0 in range(0, rows, size):
        for c0 in range(0, cols, size):
            yield r0, c0, min(size, rows - r0), min(size, cols - c0)


def prepare_cover(layer, grid, table, default_class, folder, feedback):
    """The ground cover resampled onto the DEM's grid (nearest neighbour, gdal.Warp) into a
    tiled GeoTIFF in ``folder``, checked block by block: its path, or None without a
    COVERAGE (then DEFAULT_CLASS must be in the table)."""
    from .raster_io import _layer_crs_wkt, _open
    from .simulation_io import check_default_class, check_uncovered

    if layer is None:
        check_default_class(table, default_class)
        return None
    src = _open(layer, "COVERAGE")
    src_wkt = src.GetProjection() or _layer_crs_wkt(layer)
    path = os.path.join(folder, "coverage_on_dem.tif")
    options = dict(format="GTiff", outputBounds=grid.extent(), width=grid.width,
                   height=grid.height, resampleAlg="near", outputType=gdal.GDT_Int32,
                   dstNodata=COVER_NODATA, creationOptions=TILED_GTIFF, multithread=False)
    if src_wkt and grid.crs_wkt:
        options.update(srcSRS=src_wkt, dstSRS=grid.crs_wkt)
    gdal.UseExceptions()
    try:
        gdal.Warp(path, src, **options)
    except RuntimeError as exc:
        raise QgsProcessingException("COVERAGE: resampling onto the DEM grid failed ({})."
                                     .format(exc)) from exc
    # block by block: the classes present, and the DEM cells without a class
    # (the datasets stay referenced while their bands are read: GDAL frees bands with them)
    cov_ds, dem_ds = gdal.Open(path), grid.dataset()
    cov, dem = cov_ds.GetRasterBand(1), dem_ds.GetRasterBand(1)
    classes = set()
    uncovered = dem_cells = 0
    for r0, c0, nr, nc in _blocks(grid.height, grid.width):
        on_dem = ~grid.nodata_of(dem.ReadAsArray(c0, r0, nc, nr).astype(np.float64))
        values = cov.ReadAsArray(c0, r0, nc, nr)
        valid = values != COVER_NODATA
        classes.update(np.unique(values[valid & on_dem]).tolist())
        uncovered += int((on_dem & ~valid).sum())
        dem_cells += int(on_dem.sum())
    missing = sorted(c for c in classes if c not in set(int(v) for v in table.codes))
    if missing:
        raise QgsProcessingException(
            "COVERAGE: class(es) {} of the ground cover are not in the coverage table (it has "
            "{}); add them to COVERAGE_TABLE.".format(
                ", ".join(str(c) for c in missing),
                ", ".join(str(int(c)) for c in table.codes)))
    check_uncovered(layer, uncovered, dem_cells, table, default_class, feedback)
    return path


class _GeoTiffOutput:
    """One raster output of a regional run written tile by tile into one tiled GeoTIFF
    (under a temporary name next to ``path`` until finish)."""

    def __init__(self, writer, path, names, dtype, nodata):
        self.path, self.nodata = path, nodata
        self.tmp = os.path.join(os.path.dirname(os.path.abspath(path)),
                                ".{}.{}.tmp.tif".format(os.path.basename(path),
                                                        uuid.uuid4().hex))
        self.ds = writer.create(self.tmp, len(names), dtype)
        for i, name in enumerate(names, start=1):
            self.ds.GetRasterBand(i).SetDescription(str(name))
            self.ds.GetRasterBand(i).SetNoDataValue(float(nodata))

    def write(self, row0, col0, bands):
        for i, data in enumerate(bands, start=1):
            self.ds.GetRasterBand(i).WriteArray(data, int(col0), int(row0))

    def close(self):
        if self.ds is not None:
            self.ds.FlushCache()
        self.ds = None

    def finish(self):
        os.replace(self.tmp, self.path)

    def discard(self):
        self.ds = None
        if os.path.exists(self.tmp):
            os.remove(self.tmp)


class _VrtOutput:
    """One raster output of a regional run as a VRT of tiles: every tile a GeoTIFF of its
    own in the folder ``<name>_tiles`` next to the .vrt ``path`` (a temporary folder until
    finish), and the VRT built over them by gdal.BuildVRT at the end."""

    def __init__(self, writer, path, names, dtype, nodata):
        self.writer, self.path, self.names = writer, path, list(names)
        self.dtype, self.nodata = dtype, nodata
        self.tiles_dir = self.tiles_folder(path)
        self.tmp_dir = os.path.join(os.path.dirname(self.tiles_dir), ".{}.{}.tmp".format(
            os.path.basename(self.tiles_dir), uuid.uuid4().hex))
        os.makedirs(self.tmp_dir)
        self.tiles = []

    @staticmethod
    def tiles_folder(path):
        """The folder of the tiles of the .vrt ``path``: <name>_tiles beside it."""
        return os.path.splitext(os.path.abspath(path))[0] + "_tiles"

    @classmethod
    def check(cls, key, path):
        """Refuse a .vrt destination whose tiles folder holds other files than tiles."""
        tiles_dir = cls.tiles_folder(path)
        if os.path.exists(tiles_dir):
            other = [n for n in os.listdir(tiles_dir) if not n.startswith("tile_")] \
                if os.path.isdir(tiles_dir) else [tiles_dir]
            if other:
                raise QgsProcessingException(
                    "{}: the tiles of '{}' go into the folder '{}', which holds other files "
                    "({}); choose another file name or empty that folder.".format(
                        key, path, tiles_dir, ", ".join(sorted(other)[:3])))

    def write(self, row0, col0, bands):
        name = "tile_{:06d}_{:06d}.tif".format(int(row0), int(col0))
        rows, cols = bands[0].shape
        ds = self.writer.create(os.path.join(self.tmp_dir, name), len(bands), self.dtype,
                                (int(row0), int(col0), rows, cols))
        for i, data in enumerate(bands, start=1):
            band = ds.GetRasterBand(i)
            band.SetDescription(str(self.names[i - 1]))
            band.SetNoDataValue(float(self.nodata))
            band.WriteArray(data)
        ds.FlushCache()
        ds = None
        self.tiles.append(name)

    def close(self):
        pass

    def finish(self):
        if os.path.isdir(self.tiles_dir):
            shutil.rmtree(self.tiles_dir)
        os.replace(self.tmp_dir, self.tiles_dir)
        tmp = os.path.join(os.path.dirname(os.path.abspath(self.path)),
                           ".{}.{}.tmp.vrt".format(os.path.basename(self.path),
                                                   uuid.uuid4().hex))
        vrt = gdal.BuildVRT(tmp, [os.path.join(self.tiles_dir, n) for n in sorted(self.tiles)])
        if vrt is None:
            raise QgsProcessingException("Cannot build the VRT '{}': {}".format(
                self.path, gdal.GetLastErrorMsg()))
        for i, name in enumerate(self.names, start=1):
            vrt.GetRasterBand(i).SetDescription(str(name))
            vrt.GetRasterBand(i).SetNoDataValue(float(self.nodata))
        vrt.FlushCache()
        vrt = None
        os.replace(tmp, self.path)

    def discard(self):
        shutil.rmtree(self.tmp_dir, ignore_errors=True)


class DestinationTiles:
    """The tile_writer of a regional run: the rasters of every finished tile go into the
    destinations (a tiled GeoTIFF, under a temporary name next to it until :meth:`finish`
    renames it; or, for a .vrt destination, a GeoTIFF per tile in the folder ``<name>_tiles``
    and the VRT over them), with the bands, names, types and nodata of an ordinary run (the
    same arithmetic: rockfall.accumulate.RunRasters on the tile); the stops per cell into
    ``count_path``."""

    def __init__(self, grid, outputs, count_path, n_released, nodata_value):
        """outputs: {key: (path, [band names], GDAL type, nodata)} of the asked rasters."""
        self.grid = grid
        self.n = int(n_released)
        self.nodata_value = nodata_value
        self.outputs = {}
        self.dem_ds = grid.dataset()   # kept: GDAL frees a band with its dataset
        self.dem = self.dem_ds.GetRasterBand(1)
        try:
            for key, (path, names, dtype, nodata) in outputs.items():
                kind = _VrtOutput if is_vrt(path) else _GeoTiffOutput
                self.outputs[key] = kind(self, path, names, dtype, nodata)
            self.count_path = count_path
            self.count = self.create(count_path, 1, gdal.GDT_Int32)
        except BaseException:
            self.discard()
            raise

    def create(self, path, bands, dtype, window=None):
        """A tiled GeoTIFF of the DEM's grid, or of ``window`` (row0, col0, rows, cols)."""
        folder = os.path.dirname(os.path.abspath(path))
        os.makedirs(folder, exist_ok=True)
        r0, c0, rows, cols = window or (0, 0, self.grid.height, self.grid.width)
        ds = gdal.GetDriverByName("GTiff").Create(path, cols, rows, bands, dtype, TILED_GTIFF)
        if ds is None:
            raise QgsProcessingException("Cannot create the raster '{}': {}".format(
                path, gdal.GetLastErrorMsg()))
        gt = list(self.grid.geotransform)
        gt[0] += c0 * gt[1] + r0 * gt[2]
        gt[3] += c0 * gt[4] + r0 * gt[5]
        ds.SetGeoTransform(gt)
        if self.grid.crs_wkt:
            ds.SetProjection(self.grid.crs_wkt)
        return ds

    def bands(self, rasters):
        """{output key: [bands]} of one tile (the ordinary run's RunRasters arithmetic)."""
        from ..rockfall.accumulate import RunRasters

        acc = RunRasters(rasters["passage"].shape)
        acc.add(SimpleNamespace(**rasters), self.n)
        return {"PASSAGE_FREQUENCY": [acc.passage], "KINETIC_ENERGY": acc.bands("energy"),
                "PASSING_HEIGHT": acc.bands("height"),
                "REACH_PROBABILITY": [acc.reach_probability()]}

    def __call__(self, row0, col0, rasters):
        rows, cols = rasters["passage"].shape
        if rasters["stop_count"].any():
            self.count.GetRasterBand(1).WriteArray(rasters["stop_count"], int(col0), int(row0))
        if not self.outputs:
            return
        bad = self.grid.nodata_of(self.dem.ReadAsArray(int(col0), int(row0), cols, rows)
                                  .astype(np.float64))
        bands = self.bands(rasters)
        for key, out in self.outputs.items():
            out.write(row0, col0, [np.where(bad | ~np.isfinite(data), out.nodata, data)
                                   for data in bands[key]])

    def close(self):
        for out in self.outputs.values():
            out.close()
        if self.count is not None:
            self.count.FlushCache()
        self.count = None
        self.dem = self.dem_ds = None

    def finish(self):
        """Move the finished rasters into place: {key: path}."""
        done = {}
        for key, out in self.outputs.items():
            out.finish()
            done[key] = out.path
        return done

    def discard(self):
        for out in self.outputs.values():
            out.discard()


def is_vrt(path):
    return os.path.splitext(str(path))[1].lower() == ".vrt"


class _PartRuns:
    """The (run, seed, releases, result) rows _write_points takes, one per task's stop file,
    read when iterated (so only one task's stops are in memory at a time)."""

    def __init__(self, streamed, seed):
        self.streamed = streamed
        self.seed = seed

    def __iter__(self):
        for stops in self.streamed:
            yield 1, self.seed, None, SimpleNamespace(stops=stops)


def run_regional(alg, parameters, context, feedback, regional, scheduler, t_start, density):
    """The whole regional run of ``alg`` (rockgis:simulaterockfall): read and check, simulate
    on Dask, write; the results dict of processAlgorithm. ``regional``: read_regional's
    values; ``density``: (bandwidth in cells, fields) of the density polygons."""
    from ..rockfall import Cancelled
    from ..rockfall import distributed as dist
    from ..rockfall.streams import derive_seed
    from .density import StageFeedback, parse_percentages, write_density_polygons
    from .gdal_window import GdalWindowReader
    from .outputs import (check_destination, check_destinations, given_destination,
                          remove_outputs)
    from .phase_times import PhaseTimes
    from .simulation_inputs import (SimulationInputs, read_ibsd, read_params, read_table)
    from .simulation_io import (connect_dask, read_sources, stop_columns, stop_features,
                                stop_fields)
    from .tiled_density import tiled_density_polygons

    max_runout, tile, work_root, tile_memory = regional
    times = PhaseTimes()
    percentages = parse_percentages(alg.parameterAsString(parameters, "DENSITY_PERCENTAGES",
                                                          context), "DENSITY_PERCENTAGES")
    params = read_params(alg, parameters, context)
    table = read_table(alg, parameters, context)
    default_class = alg.parameterAsInt(parameters, "DEFAULT_CLASS", context)
    seed = alg.parameterAsInt(parameters, "SEED", context)
    refuse_unsupported(alg, parameters, context, table,
                       alg.parameterAsInt(parameters, "REPETITIONS", context))
    grid, dem_crs = dem_grid(alg, parameters, context)
    sources = alg.parameterAsSource(parameters, "SOURCES", context)
    if sources is None:
        raise QgsProcessingException(alg.invalidSourceError(parameters, "SOURCES"))
    defaults = {"n_blocks": alg.parameterAsInt(parameters, "N_BLOCKS", context),
                "volume": alg.parameterAsDouble(parameters, "BLOCK_VOLUME", context),
                "height": alg.parameterAsDouble(parameters, "RELEASE_HEIGHT", context)}
    points, used_fields = read_sources(sources, context, dem_crs, defaults, feedback=feedback)
    check_points(grid, points["x"], points["y"], points["fid"])
    ibsd = read_ibsd(alg, parameters, context, feedback)
    inputs = SimulationInputs(params, table, default_class, seed, 1, grid, dem_crs, None,
                              points, used_fields, defaults, ibsd)
    # a .vrt of tiles is written as GeoTIFF tiles: its path is checked, not VRT's format
    vrts = [key for key in alg.RASTER_LAYOUTS
            if is_vrt(alg.parameterAsOutputLayer(parameters, key, context) or "")]
    check_destinations(alg, parameters, context,
                       [alg.STOP_POINTS, alg.DENSITY_POLYGONS]
                       + [key for key in alg.RASTER_LAYOUTS if key not in vrts],
                       rasters=alg.RASTER_LAYOUTS)
    for key in vrts:
        check_destination(given_destination(parameters, key, context), key, True)
    work = tempfile.mkdtemp(prefix="rockgis-regional-", dir=work_root or None)
    writer = None
    written = []
    cache = gdal.GetCacheMax()
    # GDAL's block cache (5 % of the RAM by default) would fill with the tiles written: a
    # few tiles' worth is enough (restored at the end)
    gdal.SetCacheMax(min(cache, GDAL_CACHE_BYTES))
    try:
        cover = prepare_cover(alg.parameterAsRasterLayer(parameters, "COVERAGE", context),
                              grid, table, default_class, work, feedback)
        seed_r = derive_seed(seed, 0)
        # held per release point, not per block (an IBSD is a list of blocks already)
        releases = inputs.releases(seed_r, by_point=True)
        feedback.pushInfo(
            "Regional run: DEM {} x {} cells ({:.1f} million), {:,} released block(s) from "
            "{:,} point(s), tiles of {} cells, task windows of {:g} m around their release "
            "points.".format(grid.width, grid.height, grid.width * grid.height / 1e6,
                             len(releases), points["x"].size, tile, max_runout))
        times.lap("reading and checking inputs")
        outputs = {}
        for key, (n_bands, dtype, nodata) in alg.RASTER_LAYOUTS.items():
            path = alg.parameterAsOutputLayer(parameters, key, context)
            if path:
                names = ([alg.LEGEND_LABELS[key]] if n_bands == 1 else ["max", "mean", "p95"])
                outputs[key] = (path, names, dtype, nodata)
        writer = DestinationTiles(grid, outputs, os.path.join(work, "stop_count.tif"),
                                  len(releases), grid.nodata)
        client, closers = connect_dask(scheduler, feedback)

        def progress(fraction):
            feedback.setProgress(80.0 * fraction)
            return feedback.isCanceled()

        try:
            result = dist.simulate_distributed(
                GdalWindowReader(grid.path, cover), releases, params, table=table,
                seed=seed_r, client=client, max_runout_m=max_runout, tile_size=tile,
                blocks_per_task=BLOCKS_PER_TASK,
                tile_writer=writer, stop_folder=os.path.join(work, "stops"),
                tile_memory_mb=tile_memory, tile_folder=os.path.join(work, "tiles"),
                default_class=default_class, progress=progress)
        except Cancelled:
            raise alg.cancelled() from None
        except ValueError as err:
            raise QgsProcessingException(str(err)) from err
        finally:
            for thing in closers:
                thing.close()
        writer.close()
        times.lap("simulation")
        _report(feedback, result, releases, params)

        results = {}
        cell = max(grid.cell_w, grid.cell_h)
        bandwidth_cells, density_fields = density
        polygons = tiled_density_polygons(writer.count_path, bandwidth_cells * cell,
                                          percentages, work, tile=max(tile, 256),
                                          feedback=StageFeedback(feedback, 80.0, 5.0))
        times.lap("density polygons")
        if feedback.isCanceled():
            raise alg.cancelled()
        n_stops = result.stops.count
        done = [0]

        def step(count=0):
            done[0] += count
            feedback.setProgress(85.0 + 15.0 * min(1.0, done[0] / max(n_stops, 1)))
            return feedback.isCanceled()

        dest = alg._write_points(
            parameters, alg.STOP_POINTS, context, stop_fields(), dem_crs,
            _PartRuns(result.stops, seed_r), written, step,
            lambda res, run: (res.stops, stop_columns(res.stops, run)),
            lambda res, run, fields: stop_features(res.stops, run, fields))
        if dest is None:
            raise alg.cancelled("Cancelled by the user while writing: the outputs written so "
                                "far were removed; nothing was written.")
        results[alg.STOP_POINTS] = dest
        times.lap("writing STOP_POINTS")
        if not polygons:
            feedback.pushWarning("DENSITY_POLYGONS: no block stopped on the DEM; the layer "
                                 "is empty.")
        results[alg.DENSITY_POLYGONS] = write_density_polygons(
            alg, parameters, alg.DENSITY_POLYGONS, context, polygons, dem_crs,
            density_fields, feedback, what="stopped blocks", written=written)
        rasters = writer.finish()
        written.extend(rasters.values())
        results.update(rasters)
        times.lap("writing rasters and polygons")
        for key, qml in ((alg.STOP_POINTS, "stop_points.qml"),
                         (alg.PASSAGE_FREQUENCY, "passage_frequency.qml"),
                         (alg.KINETIC_ENERGY, "kinetic_energy.qml"),
                         (alg.PASSING_HEIGHT, "passing_height.qml"),
                         (alg.REACH_PROBABILITY, "reach_probability.qml"),
                         (alg.DENSITY_POLYGONS, "density_polygons.qml")):
            if key in results:
                alg._style(context, results[key], qml, band_label=alg.LEGEND_LABELS.get(key))
        result.summary["seed"] = seed_r
        results = alg._numbers(feedback, [(1, seed_r, releases, result)], results, t_start)
        feedback.pushInfo(times.text())
        return results
    except BaseException:
        if writer is not None:
            writer.discard()
        remove_outputs(written, context)
        raise
    finally:
        gdal.SetCacheMax(cache)
        shutil.rmtree(work, ignore_errors=True)


def _report(feedback, result, releases, params):
    """The run's log line (as an ordinary run's), the c.o.g. from the tasks' sums."""
    from ..rockfall.statistics import weighted_centre

    s = result.summary
    m, mx, my = s["deposit_cog"]
    cog = "no block stopped on the DEM"
    if m > 0:
        if hasattr(releases, "n_blocks"):
            pts = releases.points
            rx, ry = weighted_centre(pts.x, pts.y, pts.volume * releases.n_blocks)
        else:
            rx, ry = weighted_centre(releases.x, releases.y, releases.volume)
        cx, cy = mx / m, my / m
        cog = ("c.o.g. of the deposit (mass-weighted) at ({:.1f}, {:.1f}), runout {:.1f} m "
               "from the release centroid".format(cx, cy, math.hypot(cx - rx, cy - ry)))
    feedback.pushInfo(
        "Run 1/1: {} released block(s), {} final piece(s), {} breakage(s); volume released "
        "{:.6g} m3, deposited {:.6g} m3, left the DEM {:.6g} m3; {}; {} task(s) on {} "
        "worker(s), {} window rerun(s); {:.1f} s.".format(
            s["released_blocks"], s["final_blocks"], s["breakages"], s["released_volume"],
            s["deposited_volume"], s["left_dem_volume"], cog, s["tasks"], s["workers"],
            s["window_reruns"], s["wall_time_s"]))
    feedback.pushInfo(
        "Open tiles: at most {:.0f} MB held in memory; {} moved to the work folder and {} "
        "read back (TILE_MEMORY).".format(s["tile_memory_peak_mb"], s["tiles_moved_to_disk"],
                                          s["tiles_read_back"]))
    if s.get("window_edge_blocks"):
        feedback.pushWarning(
            "MAX_RUNOUT: {} released block(s) reached the edge of their task's window even at "
            "twice MAX_RUNOUT and were cut there (status left_dem); raise MAX_RUNOUT."
            .format(s["window_edge_blocks"]))
    if s.get("warning"):
        feedback.pushWarning("Run 1: {}.".format(s["warning"]))
