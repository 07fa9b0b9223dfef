"""Distributed runs on dask.distributed: the released blocks split into tasks, the results
merged exactly, so that a run gives, for the same seed, the local run's result (every stop
record, every raster value) for any number of workers or tasks.

    from rockfall.distributed import simulate_distributed, ArrayReader
    result = simulate_distributed(terrain, releases, params, seed=1,
                                  scheduler="tcp://host:8786")   # None: a LocalCluster

Why it is exact: every random draw is addressed by (seed, global block id, piece, impact,
purpose), so a block computes the same path in any task; a task passes the global ids of its
blocks (``simulate(..., root_ids=...)``); the per-cell summaries are integers, fixed-point
sums, float32 maxima and fixed-bin histograms, merged by ``rockfall.accumulate.RasterMerge``;
stops are put in global (block, piece) order and numbered by ``rockfall.accumulate.assemble``,
the code the local run ends with.

Windows: with ``max_runout_m`` a task reads only the part of the DEM its blocks can reach
(the bounding box of its release points plus that halo) through a *reader* (``ArrayReader``
for arrays in memory; ``rockgis_plugin.gdal_window.GdalWindowReader`` for a raster file the
workers can read), so a worker's memory is bounded by its window. A block that ends on the
window's edge where the window is not the DEM's edge may have been cut: the task runs again
on a window with twice the halo (up to ``max_halo_m``, by default up to the whole DEM), and
blocks still cut are reported (``summary['window_edge_blocks']``, ``result.window_edge_roots``).
Results are then identical to the local run whenever no block is reported.

Code on the workers: nothing needs installing there but Python, numpy, numba (and GDAL for the
GDAL reader): the ``rockfall`` package and the reader's module travel with the tasks as a zip
archive (see ``rockfall.remote``). The workers' versions are checked against the client's.

dask.distributed is imported only here, lazily; the local engine never needs it.
"""
import hashlib
import inspect
import io
import math
import os
import shutil
import sys
import tempfile
import time as _time
import uuid
import warnings
import zipfile
from dataclasses import asdict

import numpy as np

from .accumulate import (STOP_FIELDS, RasterMerge, assemble, derived_rasters,
                         sparse_summaries, stop_records)
from .barriers import RAW_FIELDS, RECORD_FIELDS
from .coverage import CoverageTable
from .params import Params
from .simulate import (DEPOSITED_STATUS, STATUS_NAMES, Cancelled, SimulationResult,
                       check_inputs, fragment_cap)
from .terrain import nodata_codes
from .tile_store import OpenTiles

#: Released blocks per task when neither ``tasks`` nor ``blocks_per_task`` is given: a few
#: tasks per worker thread, so a lost worker costs little and the load stays balanced.
TASKS_PER_THREAD = 4

#: Tasks queued or running per worker thread at a time (they are submitted in their order as
#: others finish).
IN_FLIGHT_PER_THREAD = 2

#: Seconds between checks for cancellation while tasks run.
POLL_S = 0.1

#: A stop within this many cells of an inner window side may have been cut by the window
#: (a block ends at its last position on the terrain, within one flight or contact step,
#: i.e. half a cell, of the usable domain, which is half a cell inside the raster's edge).
EDGE_CELLS = 2

#: The module versions a worker must share with the client (major.minor), and why: numpy and
#: numba compile and round the kernels; a different version may change the last bits.
CHECKED_MODULES = ("numpy", "numba")

_INSTALL_HINT = ("dask.distributed is needed for distributed runs (ENGINE dask): install "
                 "python3-distributed (Debian/Ubuntu: sudo apt-get install python3-distributed) "
                 "or 'pip install distributed' for the Python that runs RockGIS. The local "
                 "engine does not need it.")


def import_distributed():
    """The ``distributed`` module, or ImportError with the install hint."""
    try:
        import distributed
    except ImportError as err:
        raise ImportError(_INSTALL_HINT) from err
    return distributed


# ---------------------------------------------------------------------------------------------
# readers: where a task gets its window of the DEM (and of the coverage classes)

class ArrayReader:
    """Windows of a DEM (and coverage class codes) held in memory.

    dem: 2-D float array; nodata: bool mask (True = no data) or the uint8 codes of
    rockfall.terrain.nodata_codes, or None; coverage: class codes on
    the DEM grid or None; geotransform: GDAL-style (x_min, cw, 0, y_max, 0, -ch).
    On a cluster the arrays are scattered to every worker once; for DEMs larger than a
    worker's memory use a file reader (rockgis_plugin.gdal_window.GdalWindowReader).
    """

    REQUIRES = ()

    def __init__(self, dem, geotransform, nodata=None, coverage=None):
        self.dem = np.asarray(dem, dtype=np.float64)
        # kept as the codes of terrain.nodata_codes, found on the whole grid: they tell the
        # DEM's holes from its outline, which a window alone cannot
        self.nodata = None
        if nodata is not None:
            nodata = np.asarray(nodata)
            self.nodata = (nodata_codes(nodata) if nodata.dtype == bool
                           else nodata.astype(np.uint8))
        self.coverage = None if coverage is None else np.asarray(coverage)
        self.geotransform = tuple(float(v) for v in geotransform)

    @classmethod
    def from_terrain(cls, terrain, coverage=None):
        if terrain.row0 or terrain.col0 or (terrain.x_origin, terrain.y_origin) != (
                terrain.x_min, terrain.y_max):
            raise ValueError("terrain: distributed runs need the whole grid, not a window")
        if coverage is not None and np.shape(coverage) != terrain.shape:
            raise ValueError(f"coverage raster: shape {np.shape(coverage)} differs from the "
                             f"DEM's {terrain.shape}; resample it onto the DEM grid first")
        return cls(terrain.dem, terrain.geotransform, terrain.nodata, coverage)

    def remote_kwargs(self):
        return {"dem": self.dem, "geotransform": self.geotransform, "nodata": self.nodata,
                "coverage": self.coverage}

    def grid(self):
        """(rows, cols, x_min, y_max, cell_w, cell_h)."""
        x0, cw, _a, y0, _b, ch = self.geotransform
        return self.dem.shape[0], self.dem.shape[1], x0, y0, cw, -ch

    def read(self, row0, col0, rows, cols):
        """(dem, nodata mask, coverage codes or None, coverage valid mask or None)."""
        win = (slice(row0, row0 + rows), slice(col0, col0 + cols))
        nodata = None if self.nodata is None else self.nodata[win].copy()
        cov = None if self.coverage is None else self.coverage[win].copy()
        return self.dem[win].copy(), nodata, cov, None


def _reader_target(reader):
    """(package, module, class) of a reader's class as the workers import it, and the source
    file to ship when it lives outside the rockfall package."""
    cls = type(reader)
    path = os.path.abspath(inspect.getsourcefile(cls))
    here = os.path.dirname(os.path.abspath(__file__))
    if os.path.dirname(path) == here:
        return ("rockfall", os.path.splitext(os.path.basename(path))[0], cls.__name__), None
    return ("extra", os.path.splitext(os.path.basename(path))[0], cls.__name__), path


# ---------------------------------------------------------------------------------------------
# the code archive

def code_archive(extra_files=()):
    """(digest, zip bytes) of the rockfall package (its .py files) and ``extra_files``
    (stored under extra/). The digest names the code version on the workers."""
    here = os.path.dirname(os.path.abspath(__file__))
    entries = []
    for folder, dirs, files in os.walk(here):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            if name.endswith(".py"):
                full = os.path.join(folder, name)
                rel = os.path.relpath(full, os.path.dirname(here)).replace(os.sep, "/")
                # stored under the name "rockfall/" whatever this package is called here
                rel = "rockfall/" + rel.split("/", 1)[1]
                entries.append((rel, full))
    for full in extra_files:
        entries.append(("extra/" + os.path.basename(full), full))
    digest = hashlib.sha256()
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for rel, full in entries:
            with open(full, "rb") as handle:
                data = handle.read()
            digest.update(rel.encode() + b"\0" + data + b"\0")
            # fixed timestamps: the same code gives the same archive
            info = zipfile.ZipInfo(rel, date_time=(2017, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            zf.writestr(info, data)
    return digest.hexdigest(), buf.getvalue()


def _by_value(func):
    """A copy of ``func`` (same code, globals and defaults) that plain pickle cannot find by
    name, so that every version of distributed sends it with cloudpickle, by value.

    distributed tries plain pickle first and falls back to cloudpickle only when that fails,
    when the result mentions ``__main__``, or when the object pickled is itself from a module
    registered by value. distributed 2024 pickles the task (not the function), so a function
    of ``rockfall.remote`` went by reference ("No module named 'rockgis'" on the worker,
    which then dropped the task). Under the name ``__main__.<unique>`` plain pickle fails and
    cloudpickle pickles the code, and the globals it uses (functions of the registered
    ``rockfall.remote``), by value.
    """
    import types

    copy = types.FunctionType(func.__code__, func.__globals__, func.__name__,
                              func.__defaults__, func.__closure__)
    copy.__kwdefaults__ = func.__kwdefaults__
    copy.__doc__ = func.__doc__
    copy.__module__ = "__main__"
    copy.__qualname__ = "_rockgis_remote_" + func.__name__
    return copy


def _remote():
    """The worker entry points (rockfall.remote.call, .versions) as by-value functions;
    the module is registered with cloudpickle, so what they call travels by value too."""
    import types

    import cloudpickle

    from . import remote
    if remote.__name__ not in cloudpickle.list_registry_pickle_by_value():
        cloudpickle.register_pickle_by_value(remote)
    return types.SimpleNamespace(call=_by_value(remote.call),
                                 versions=_by_value(remote.versions))


def check_worker_versions(client, requires=()):
    """Compare the workers' numpy and numba (major.minor) with this process's; ValueError
    naming the worker and module when one is missing or differs."""
    remote = _remote()
    names = tuple(CHECKED_MODULES) + tuple(requires)
    mine = remote.versions(CHECKED_MODULES)
    found = client.run(remote.versions, names)
    problems = []
    for worker, theirs in sorted(found.items()):
        for name in names:
            if theirs.get(name) is None:
                problems.append(f"{worker}: {name} is missing")
            elif name in mine and _minor(theirs[name]) != _minor(mine[name]):
                problems.append(f"{worker}: {name} {theirs[name]} (here {mine[name]})")
    if problems:
        raise ValueError("Dask workers: " + "; ".join(problems) + ". Install the same numpy "
                         "and numba on the workers (and GDAL for raster files).")
    return found


def _minor(version):
    return ".".join(str(version).split(".")[:2])


# ---------------------------------------------------------------------------------------------
# the task (runs on a worker, in the shipped code)

def window_for(x, y, halo_m, grid):
    """(row0, col0, rows, cols): the cells holding the points (x, y) plus ``halo_m`` metres,
    clipped to the grid; the whole grid when halo_m is None."""
    rows, cols, x0, y0, cw, ch = grid
    if halo_m is None:
        return 0, 0, rows, cols
    col = np.floor((np.asarray(x) - x0) / cw).astype(np.int64)
    row = np.floor((y0 - np.asarray(y)) / ch).astype(np.int64)
    hc = int(math.ceil(halo_m / cw)) + 1
    hr = int(math.ceil(halo_m / ch)) + 1
    r_a, r_b = max(0, int(row.min()) - hr), min(rows, int(row.max()) + hr + 1)
    c_a, c_b = max(0, int(col.min()) - hc), min(cols, int(col.max()) + hc + 1)
    return r_a, c_a, max(2, r_b - r_a), max(2, c_b - c_a)


def edge_roots(stops, window, grid):
    """Global ids of released blocks with a piece that left the DEM on an inner side of the
    window (so a larger window might have let it go on)."""
    rows, cols, x0, y0, cw, ch = grid
    r0, c0, wr, wc = window
    left = stops["status"] == 1
    if not left.any():
        return np.empty(0, np.int64)
    col = np.floor((stops["x"][left] - x0) / cw)
    row = np.floor((y0 - stops["y"][left]) / ch)
    cut = np.zeros(col.size, bool)
    if r0 > 0:
        cut |= row <= r0 + EDGE_CELLS - 1
    if r0 + wr < rows:
        cut |= row >= r0 + wr - EDGE_CELLS
    if c0 > 0:
        cut |= col <= c0 + EDGE_CELLS - 1
    if c0 + wc < cols:
        cut |= col >= c0 + wc - EDGE_CELLS
    return np.unique(stops["root_id"][left][cut])


def run_task(resolve, task):
    """One task: simulate its released blocks on their window, growing the window while
    blocks end on its inner edge. Returns plain data (numpy arrays, numbers)."""
    from .simulate import simulate
    from .releases import Releases
    from .terrain import Terrain

    t0 = _time.perf_counter()
    reader = resolve(*task["reader"])(**task["reader_kwargs"])
    grid = reader.grid()
    rel = task["releases"]
    if "repeat" in rel:
        # the task's release points and how many blocks each (PointReleases)
        rel = {name: np.repeat(rel[name], rel["repeat"]) for name in Releases.FIELDS}
        task = dict(task, root_ids=np.concatenate(
            [np.arange(a, a + n, dtype=np.int64) for a, n in task["root_ranges"]]))
    releases = Releases(rel["x"], rel["y"], rel["height"], rel["volume"], rel["vx"], rel["vy"],
                        rel["vz"], rel["source_id"])
    params = Params(**task["params"])
    table = CoverageTable(**task["table"])
    barriers = None
    if task.get("barriers"):
        from .barriers import Barriers
        barriers = Barriers.from_dict(task["barriers"])
    stand = None
    if task.get("forest"):
        from .forest import ForestRasters
        stand = ForestRasters(**task["forest"])
    halo = task["halo_m"]
    reruns = 0
    while True:
        window = window_for(releases.x, releases.y, halo, grid)
        r0, c0, wr, wc = window
        dem, nodata, cov, cov_valid = reader.read(r0, c0, wr, wc)
        if cov is not None and cov_valid is not None:
            cov = np.where(cov_valid, cov, task["default_class"])
        x0, cw, y0, ch = grid[2], grid[4], grid[3], grid[5]
        terrain = Terrain(dem, x0 + c0 * cw, y0 - r0 * ch, cw, ch, nodata,
                          window=(r0, c0, x0, y0))
        res = simulate(terrain, releases, params, coverage=cov, table=table,
                       seed=task["seed"], threads=task["threads"],
                       trajectories=task["trajectories"],
                       default_class=task["default_class"], root_ids=task["root_ids"],
                       barriers=barriers,
                       forest=None if stand is None else stand.window(r0, c0, wr, wc))
        cut = edge_roots(res.stops, window, grid)
        whole = window == (0, 0, grid[0], grid[1])
        limit = task["max_halo_m"]
        if not cut.size or whole or halo is None or (limit is not None and halo >= limit):
            break
        halo = 2.0 * halo if limit is None else min(2.0 * halo, limit)
        reruns += 1
    part = result_part(res, task["index"], window, task["root_ids"], reruns, cut,
                       task["trajectories"], t0)
    if task.get("stop_folder"):
        spill_stops(part, task["stop_folder"], grid, params.rock_density)
    return part


#: Status codes counted apart in a run's summary (rockfall.STATUS_NAMES).
N_STATUS = len(STATUS_NAMES)


def stop_part_path(folder, index):
    """The file a task writes its stop records to (spill_stops)."""
    return os.path.join(str(folder), "stops-{:06d}.npz".format(int(index)))


def spill_stops(part, folder, grid, rock_density):
    """Write the raw stop records of a task's ``part`` to ``folder`` (on the worker), and put
    in their place what the client needs to merge them without reading them: their number,
    the volume of every status, the mass-weighted sums of the centre of gravity of the
    stopped pieces, and the deposited pieces per DEM cell (sparse: cell index, count).

    The file is written under a temporary name and renamed into place, so a task that runs
    again (a lost worker) leaves one whole file."""
    raw, root = part["stops"], part["root"]
    path = stop_part_path(folder, part["index"])
    tmp = "{}.{}.tmp".format(path, uuid.uuid4().hex)
    with open(tmp, "wb") as handle:
        np.savez(handle, root=root, **raw)
    os.replace(tmp, path)
    rows, cols, x0, y0, cw, ch = grid
    status = np.asarray(raw["status"], np.int64)
    vol = np.asarray(raw["volume_m3"], np.float64)
    stopped = status == 0
    mass = vol[stopped] * rock_density
    kept = np.isin(status, DEPOSITED_STATUS)
    col = np.floor((raw["x"][kept] - x0) / cw).astype(np.int64)
    row = np.floor((y0 - raw["y"][kept]) / ch).astype(np.int64)
    inside = (col >= 0) & (col < cols) & (row >= 0) & (row < rows)
    cells, counts = np.unique(row[inside] * cols + col[inside], return_counts=True)
    part["stops"] = None
    part["stop_file"] = path
    part["stop_sums"] = {
        "count": int(status.size),
        "volume": np.bincount(status, weights=vol, minlength=N_STATUS)[:N_STATUS],
        "cog": np.array([mass.sum(), (mass * raw["x"][stopped]).sum(),
                         (mass * raw["y"][stopped]).sum()])}
    part["stop_cells"] = (cells.astype(np.int64), counts.astype(np.int32))
    return part


def read_stop_part(path, piece_base, root_key, source_id, rock_density):
    """The published stop records (as SimulationResult.stops) of one task's file, numbered
    within the whole run: ``piece_base``, ``root_key`` (None: the block ids) and
    ``source_id`` are the run's (StreamedStops holds them)."""
    with np.load(path) as data:
        raw = {name: data[name] for name in STOP_FIELDS}
        root = data["root"]
    return stop_records(raw, root, piece_base, root_key, source_id, rock_density)


class SparseBases:
    """piece_bases of a run from the blocks that broke only: ``broken`` = (block ids, their
    pieces) or None; every other block has one piece. Index it with block ids."""

    def __init__(self, broken=None):
        if broken is None:
            self.roots = np.empty(0, np.int64)
            self.extra = np.zeros(1, np.int64)
            return
        roots, pieces = (np.asarray(a, np.int64) for a in broken)
        order = np.argsort(roots, kind="stable")
        self.roots = roots[order]
        # the pieces beyond one of the broken blocks before each
        self.extra = np.concatenate(([0], np.cumsum(pieces[order] - 1)))

    def __getitem__(self, root):
        root = np.asarray(root, np.int64)
        return root + self.extra[np.searchsorted(self.roots, root, side="left")]


class StreamedStops:
    """The stop records of a run whose tasks wrote them to files (simulate_distributed with
    ``stop_folder``): ``parts`` the files in task order, ``count`` the records in all. Iterate
    to get them one task at a time (a dict as SimulationResult.stops, in (released block,
    piece) order within the task), so no process ever holds them all. ``piece_base`` and
    ``source_id`` are indexed by block id (SparseBases, an array or PointReleases.source_id);
    the root ids are the block ids."""

    def __init__(self, parts, count, piece_base, source_id, rock_density):
        self.parts = list(parts)
        self.count = int(count)
        self.piece_base = piece_base
        self.source_id = source_id
        self.rock_density = float(rock_density)

    def __len__(self):
        return len(self.parts)

    def __iter__(self):
        for path in self.parts:
            yield read_stop_part(path, self.piece_base, None, self.source_id,
                                 self.rock_density)

    def remove(self):
        """Delete the part files."""
        for path in self.parts:
            try:
                os.remove(path)
            except OSError:
                pass


def result_part(res, index, window, root_ids, reruns=0, cut=None, trajectories=False,
                t0=None):
    """The mergeable part (plain data) of the result ``res`` of the released blocks
    ``root_ids`` (global ids) simulated on ``window`` of the grid: what a task returns and
    _Merge adds (rockfall.convergence merges its batches the same way)."""
    if cut is None:
        cut = np.empty(0, np.int64)
    st = res.stops
    base = st["block_id"] - st["piece"]
    raw = {name: st[name] for name in STOP_FIELDS if name in st}
    raw["parent_piece"] = np.where(st["parent_id"] < 0, -1, st["parent_id"] - base)
    crossings = None
    parts = []
    if res.crossings:
        parts.append((res.crossings, {name: res.crossings[name] for name in RECORD_FIELDS}))
    if res.tree_impacts:
        from .forest import raw_records
        parts.append((res.tree_impacts, raw_records(res.tree_impacts)))
    if parts:
        # raw crossing (and tree-impact) records, pieces numbered within their block (as
        # the stops)
        for xc, raw_x in parts:
            x_base = xc["block_id"] - xc["piece"]
            raw_x.update({"piece": xc["piece"], "generation": xc["generation"],
                          "volume_m3": xc["volume_m3"],
                          "parent_piece": np.where(xc["parent_id"] < 0, -1,
                                                   xc["parent_id"] - x_base),
                          "root": xc["root_id"]})
        crossings = {name: np.concatenate([np.asarray(raw_x[name], np.float64)
                                           if name != "root" else raw_x[name]
                                           for _xc, raw_x in parts])
                     for name in parts[0][1]}
    lines = None
    if trajectories:
        local_base = np.concatenate(([0], np.cumsum(res.pieces_per_root)[:-1]))
        lines = [(int(root_ids[r]), int(b - local_base[r]), xyz)
                 for r, b, xyz in res.trajectories]
    return {
        "index": index, "window": window, "reruns": reruns, "cut_roots": cut,
        "stops": raw, "root": np.asarray(st["root_id"], np.int64),
        "root_ids": np.asarray(root_ids, np.int64),
        "pieces_per_root": res.pieces_per_root,
        # the passed cells only (a window is mostly cells no piece passed)
        "summaries": sparse_summaries(
            {"passage": res.passage, "reach": res.reach,
             "e_max": res.energy_max.astype(np.float32),
             "h_max": res.height_max.astype(np.float32),
             "e_sum": res.sums["e_sum"], "h_sum": res.sums["h_sum"],
             "hist_row": res.sums["hist_row"], "e_hist": res.sums["e_hist"],
             "h_hist": res.sums["h_hist"]}, res.passage.shape),
        "breakages": res.summary["breakages"], "capped": res.summary["capped_breakages"],
        "lines": lines, "crossings": crossings, "forested": bool(res.tree_impacts),
        "seconds": _time.perf_counter() - t0 if t0 is not None else 0.0,
    }


# ---------------------------------------------------------------------------------------------
# the client side

#: Most neighbouring bins (of the halo's size, along a row of bins) one task of
#: ``blocks_per_task`` may take: its window then spans at most this many bins plus the halo.
MAX_BINS_PER_TASK = 4


def plan_tasks(releases, grid, n_tasks, halo_m, blocks_per_task=None, tile_size=None):
    """Lists of global block indices, one per task (for a rockfall.PointReleases, a
    PointTask each: ranges of block ids of its points). With a halo, blocks are grouped by
    their position (bins of the halo's size, row by row), so a task's window stays small;
    with ``blocks_per_task`` too, a task never takes blocks of more than MAX_BINS_PER_TASK
    neighbouring bins of one row (nor more than that many blocks), so its window is bounded
    by the halo whatever the region's size. With ``tile_size`` (cells) too, the bins go
    tile by tile (row by row of tiles, then row by row of bins within each): a tile then sees
    its tasks in three bursts (from the tile row above, its own, the one below) rather than one
    per row of bins. The result does not depend on the split."""
    n = len(releases)
    n_tasks = max(1, min(int(n_tasks), n))
    if hasattr(releases, "n_blocks"):
        return _point_tasks(releases, grid, halo_m, int(blocks_per_task or -(-n // n_tasks)),
                            tile_size if blocks_per_task else None)
    if halo_m is None:
        order = np.arange(n)
    else:
        keys, bx, by = _bins(releases.x, releases.y, grid, halo_m,
                             tile_size if blocks_per_task else None)
        order = np.lexsort(keys)
        if blocks_per_task:
            return _bin_tasks(order, bx, by, int(blocks_per_task))
    return [np.sort(part) for part in np.array_split(order, n_tasks) if part.size]


def _bins(x, y, grid, halo_m, tile_size):
    """The sort keys (lexsort's, last first) of positions x, y: bins of the halo's size row
    by row, within tiles of tile_size cells row by row (when given); and (bx, by)."""
    rows, cols, x0, y0, cw, ch = grid
    size = max(float(halo_m), cw, ch)
    bx = np.floor((x - x0) / size).astype(np.int64)
    by = np.floor((y0 - y) / size).astype(np.int64)
    keys = (np.arange(x.size), bx, by)
    if tile_size:
        keys = keys + (np.floor((x - x0) / (tile_size * cw)).astype(np.int64),
                       np.floor((y0 - y) / (tile_size * ch)).astype(np.int64))
    return keys, bx, by


class PointTask:
    """A task's blocks of a PointReleases run: (point, first block id, blocks) ranges, in
    block id order; ``ids()`` the block ids."""

    def __init__(self, ranges):
        ranges = sorted(ranges, key=lambda r: r[1])
        self.points = np.array([r[0] for r in ranges], np.int64)
        self.starts = np.array([r[1] for r in ranges], np.int64)
        self.counts = np.array([r[2] for r in ranges], np.int64)
        self.size = int(self.counts.sum())

    def ids(self):
        return np.concatenate([np.arange(a, a + n, dtype=np.int64)
                               for a, n in zip(self.starts, self.counts)])


def _point_tasks(releases, grid, halo_m, per_task, tile_size):
    """plan_tasks of a PointReleases: _group over the release points (a point with more
    blocks than a task's room split between tasks). A list of PointTask."""
    p = releases.points
    if halo_m is None:
        order = np.arange(p.x.size)
        bx = by = np.zeros(p.x.size, np.int64)
    else:
        keys, bx, by = _bins(p.x, p.y, grid, halo_m, tile_size)
        order = np.lexsort(keys)
    return [PointTask([(i, int(releases.first[i]) + offset, take)
                       for i, offset, take in task])
            for task in _group(order, bx, by, releases.n_blocks, per_task)]


def _bin_tasks(order, bx, by, per_task):
    """Tasks of at most ``per_task`` blocks from the bin-ordered blocks ``order`` (their bins
    bx, by, indexed by block): _group with one block per item."""
    groups = _group(order, bx, by, np.ones(bx.size, np.int64), per_task)
    return [np.sort(np.array([i for i, _o, _n in task], np.int64)) for task in groups]


def _group(order, bx, by, counts, per_task):
    """The tasks of items ``order`` (in that order; bins bx, by and ``counts`` blocks,
    indexed by item): neighbouring bins of a row share a task while it has room and spans at
    most MAX_BINS_PER_TASK bins; an item with more blocks than the room left is split. Each
    task a list of (item, first block within the item, blocks)."""
    tasks, cur, room = [], [], per_task
    cur_by = first_bx = 0
    for i in np.asarray(order).tolist():
        left, offset = int(counts[i]), 0
        while left:
            if cur and not (by[i] == cur_by and 0 <= bx[i] - first_bx < MAX_BINS_PER_TASK
                            and room):
                tasks.append(cur)
                cur, room = [], per_task
            if not cur:
                cur_by, first_bx = by[i], bx[i]
            take = min(left, room)
            cur.append((i, offset, take))
            room -= take
            offset += take
            left -= take
    if cur:
        tasks.append(cur)
    return tasks


def _client(distributed, client, scheduler, n_workers, threads_per_worker):
    """(client, things to close): the given client, one to ``scheduler``, or a LocalCluster."""
    if client is not None:
        return client, []
    if scheduler:
        c = distributed.Client(scheduler)
        return c, [c]
    _fix_spawn_executable()
    cluster = distributed.LocalCluster(n_workers=n_workers, threads_per_worker=threads_per_worker,
                                       processes=True, dashboard_address=":0")
    c = distributed.Client(cluster)
    return c, [c, cluster]


def connect(scheduler=None, n_workers=None):
    """(client, things to close when done): a Client of the scheduler at ``scheduler``, or of
    a LocalCluster of ``n_workers`` single-threaded processes (default: one per core)."""
    return _client(import_distributed(), None, scheduler, n_workers, 1)


def _fix_spawn_executable():
    """Inside QGIS sys.executable is the QGIS binary, which multiprocessing would start as a
    worker; point it at the Python interpreter that runs this code."""
    import multiprocessing

    exe = sys.executable or ""
    inside = os.path.realpath(exe).startswith(os.path.realpath(sys.exec_prefix) + os.sep)
    if os.path.basename(exe).startswith("python") and inside:
        return
    # QGIS's embedded Python may also report a "python3" found on PATH (a pyenv shim, say),
    # which is another interpreter without the QGIS bindings: use this one's own binary
    version = "python%d.%d" % sys.version_info[:2]
    candidate = os.path.join(sys.exec_prefix, "bin", version)
    if not os.path.exists(candidate):
        candidate = shutil.which(version) or shutil.which("python3")
    if candidate:
        multiprocessing.set_executable(candidate)


def simulate_distributed(source, releases, params=None, coverage=None, table=None, seed=1,
                         client=None, scheduler=None, n_workers=None, tasks=None,
                         blocks_per_task=None, max_runout_m=None, max_halo_m=None,
                         threads=1, progress=None, trajectories=False, default_class=None,
                         tile_size=None, tile_writer=None, check_versions=True,
                         barriers=None, forest=None, stop_folder=None, tile_memory_mb=None,
                         tile_folder=None):
    """Simulate on a dask.distributed cluster; the same result as ``rockfall.simulate`` for
    the same seed (every stop record and raster value), for any number of workers or tasks.

    source: a rockfall.Terrain (with ``coverage`` codes on its grid, or None) or a reader
        (ArrayReader, rockgis_plugin.gdal_window.GdalWindowReader: grid(), read()).
    client: a distributed.Client; else ``scheduler`` (address such as tcp://host:8786); else
        a LocalCluster of ``n_workers`` processes (default: the CPU count) is started and
        closed again.
    tasks / blocks_per_task: how the released blocks are split (default: TASKS_PER_THREAD
        tasks per worker thread). max_runout_m: halo (m) around a task's release points that
        its window covers (None: every task reads the whole DEM). max_halo_m: largest halo the
        window may grow to when blocks reach its edge (None: up to the whole DEM).
    threads: numba threads per task (default 1: Dask runs the tasks in parallel).
    progress: callable(fraction) after every finished task; True cancels the run (pending
        tasks are cancelled, Cancelled is raised).
    tile_size, tile_writer: for grids too large for memory, rasters are written tile by
        tile: tile_writer(row0, col0, rasters) is called with the derived rasters of every
        tile of tile_size x tile_size cells as soon as no task can touch it any more (needs
        max_runout_m; the window growth is then capped at max_halo_m, default 2 x
        max_runout_m); the result then has no raster attributes. The tasks then go tile by
        tile (plan_tasks).
    tile_memory_mb, tile_folder: with tile_writer, the open tiles held in the client's memory
        are kept within tile_memory_mb (MB; None: no limit) by moving those touched longest
        ago to tile_folder (default: a temporary folder) until a task touches them again
        (rockfall.tile_store: the same values bit for bit). The client's memory is then
        bounded by this budget, not by the region's width.
    barriers: rockfall.barriers.Barriers or None (as rockfall.simulate).
    forest: rockfall.forest.ForestRasters on the whole grid, or None (as rockfall.simulate;
        the rasters go to every worker once, each task takes its window).
    stop_folder: a folder every worker can write to (and the client read): each task writes
        its stop records there (spill_stops) instead of sending them to the client, which
        keeps only their counts. ``result.stops`` is then a StreamedStops (iterate it for
        the records, task by task), ``result.stop_count`` the deposited pieces per cell
        (int32, whole grid; with tile_writer the tiles get it as ``stop_count``), and
        ``summary['deposit_cog']`` the mass-weighted sums (m, m x, m y) of the stopped
        pieces. Not with trajectories, barriers or a forest.
    summary (beyond the local run's): engine, tasks, workers, window_edge_blocks (released
    blocks cut by their final window; 0 means the result equals the local run), window_reruns.
    """
    distributed = import_distributed()
    # a task carries its blocks' release records (about 1 MB for 20,000 blocks), meant so:
    # not the "large object in the task graph" Dask warns of (the serializer may run in
    # Dask's own thread, so the filter stays)
    warnings.filterwarnings("ignore", message="Large object of size", category=UserWarning)
    t_start = _time.perf_counter()
    params, table = check_inputs(releases, params, table)
    if max_runout_m is not None and not (max_runout_m > 0):
        raise ValueError(f"max_runout_m: must be > 0 m, got {max_runout_m}")
    tiled = tile_writer is not None
    if stop_folder is not None:
        given = [name for name, value in (("trajectories", trajectories),
                                          ("barriers", barriers), ("forest", forest))
                 if value]
        if given:
            raise ValueError("stop_folder: stops written per task are not available with "
                             "{} (their records go with the stops)".format(", ".join(given)))
        os.makedirs(str(stop_folder), exist_ok=True)
    if tiled:
        if max_runout_m is None or not tile_size:
            raise ValueError("tile_writer: needs max_runout_m and tile_size")
        if max_halo_m is None:
            max_halo_m = 2.0 * max_runout_m
        if tile_memory_mb is not None and not (tile_memory_mb > 0):
            raise ValueError(f"tile_memory_mb: must be > 0 MB, got {tile_memory_mb}")
    by_point = hasattr(releases, "n_blocks")
    if by_point and stop_folder is None:
        raise ValueError("releases: PointReleases are for runs whose stops are written per "
                         "task (stop_folder); give Releases otherwise")
    reader = source if hasattr(source, "read") else ArrayReader.from_terrain(source, coverage)
    grid = reader.grid()
    shape = (int(grid[0]), int(grid[1]))
    if barriers is not None:
        # every line on the DEM (rows, cols, x_min, y_max, cell_w, cell_h)
        barriers.check_on((grid[2], grid[3] - grid[0] * grid[5], grid[2] + grid[1] * grid[4],
                           grid[3]))
    if forest is not None:
        forest.check_on(shape)
    if default_class is None:
        default_class = int(table.codes[0])
    # the run-wide memory guard, once for all blocks (as the local run applies it)
    params, warning = fragment_cap(params, len(releases))

    target, extra = _reader_target(reader)
    code = code_archive([extra] if extra else [])
    remote = _remote()
    cl, to_close = _client(distributed, client, scheduler, n_workers, 1)
    to_remove = []
    try:
        if check_versions:
            check_worker_versions(cl, getattr(reader, "REQUIRES", ()))
        n_threads = max(1, sum(cl.nthreads().values()))
        if blocks_per_task:
            n_tasks = math.ceil(len(releases) / int(blocks_per_task))
        else:
            n_tasks = tasks or TASKS_PER_THREAD * n_threads
        plan = plan_tasks(releases, grid, n_tasks, max_runout_m, blocks_per_task,
                          tile_size if tiled else None)
        # the code archive once to every worker, not with every task (it is ~150 kB: with
        # many tasks the client would hold one copy per task it has not sent yet)
        code_ref = cl.scatter([code], broadcast=True, hash=False)[0]
        kwargs = reader.remote_kwargs()
        if isinstance(reader, ArrayReader):
            # arrays once to every worker (replicas survive the loss of a worker)
            kwargs = cl.scatter([kwargs], broadcast=True, hash=False)[0]
        stand = None
        if forest:
            stand = cl.scatter([forest.to_dict()], broadcast=True, hash=False)[0]
        base = {"reader": target, "reader_kwargs": kwargs, "params": asdict(params),
                "table": table.to_dict(),
                "seed": int(seed), "threads": threads, "trajectories": bool(trajectories),
                "default_class": default_class, "halo_m": max_runout_m,
                "max_halo_m": max_halo_m,
                "barriers": barriers.to_dict() if barriers is not None else None,
                "forest": stand,
                "stop_folder": None if stop_folder is None else str(stop_folder)}
        halo = max_halo_m if tiled else max_runout_m
        if by_point:
            pts = releases.points
            windows = [window_for(pts.x[t.points], pts.y[t.points], halo, grid) for t in plan]
        else:
            windows = [window_for(releases.x[ids], releases.y[ids], halo, grid)
                       for ids in plan]

        def submit(k):
            if by_point:
                # the points and their block counts, not an array per block (run_task
                # expands them)
                t = plan[k]
                rel = {name: getattr(releases.points, name)[t.points]
                       for name in releases.FIELDS}
                rel["repeat"] = t.counts
                task = dict(base, index=k, releases=rel,
                            root_ranges=list(zip(t.starts.tolist(), t.counts.tolist())))
            else:
                ids = plan[k]
                task = dict(base, index=k, root_ids=ids, releases={
                    name: getattr(releases, name)[ids] for name in releases.FIELDS})
            return cl.submit(remote.call, code_ref, ("rockfall", "distributed", "run_task"),
                             task, key=f"rockgis-task-{k}-{uuid.uuid4().hex}")

        budget = None
        if tiled and tile_memory_mb is not None:
            budget = int(tile_memory_mb * 2 ** 20)
            if tile_folder is None:
                tile_folder = tempfile.mkdtemp(prefix="rockgis-tiles-")
                to_remove.append(tile_folder)
            os.makedirs(str(tile_folder), exist_ok=True)
        merged = _Merge(shape, len(releases), tile_size if tiled else None, tile_writer,
                        windows, streamed=stop_folder is not None, tile_memory=budget,
                        tile_folder=None if tile_folder is None else str(tile_folder))
        try:
            _collect(distributed, cl, submit, len(plan), IN_FLIGHT_PER_THREAD * n_threads + 2,
                     merged, progress)
        finally:
            if tiled:
                merged.tiles.close()
        n_workers_seen = len(cl.nthreads())
    finally:
        for thing in to_close:
            thing.close()
        for folder in to_remove:
            shutil.rmtree(folder, ignore_errors=True)
    result = merged.result(releases, params, warning, seed, t_start)
    result.summary.update({"engine": "dask", "tasks": len(plan), "workers": n_workers_seen,
                           "window_edge_blocks": int(merged.cut.size),
                           "window_reruns": merged.reruns})
    if tiled:
        store = merged.tiles
        result.summary.update({"tile_memory_peak_mb": store.peak_bytes / 2 ** 20,
                               "tiles_moved_to_disk": store.spills,
                               "tiles_read_back": store.reads})
    result.window_edge_roots = merged.cut
    return result


def _collect(distributed, cl, submit, n_tasks, in_flight, merged, progress):
    """Run the tasks ``submit(0..n_tasks-1)`` (in their order, at most ``in_flight`` at a
    time, so the tiles of a regional run are finished in order and only a front of them is
    open) and merge their results as they finish; between them, ask ``progress`` (every
    POLL_S seconds) whether to cancel. On any error or a cancel, the tasks still running are
    cancelled."""
    live = [submit(k) for k in range(min(in_flight, n_tasks))]
    next_k = len(live)
    done = 0
    ready = distributed.as_completed(live)
    try:
        while not ready.is_empty():
            batch = ready.next_batch(block=False)
            for fut in batch:
                merged.add(fut.result())
                live.remove(fut)
                fut.release()
                done += 1
                if next_k < n_tasks:
                    new = submit(next_k)
                    next_k += 1
                    live.append(new)
                    ready.add(new)
            if progress is not None and progress(done / n_tasks):
                raise Cancelled("cancelled by the user")
            if not batch:
                _time.sleep(POLL_S)
    except BaseException:
        cl.cancel(live)
        raise


class _Merge:
    """The client's running merge of task results (rasters whole or by tiles, stops)."""

    def __init__(self, shape, n_released, tile_size, writer, windows, streamed=False,
                 tile_memory=None, tile_folder=None):
        self.shape = shape
        # stops written per task (spill_stops): their files and sums, counts per cell
        self.streamed = streamed
        self.stop_files = {}
        self.stop_sums = {"count": 0, "volume": np.zeros(N_STATUS), "cog": np.zeros(3)}
        self.counts = {}
        self.n = n_released
        self.stops = []
        # pieces of every released block; with stops written per task, only those of the
        # blocks that broke (the others have one), so nothing is held per released block
        self.pieces = None if streamed else np.zeros(n_released, np.int64)
        self.broken = []
        self.breakages = 0
        self.capped = 0
        self.reruns = 0
        self.cut = np.empty(0, np.int64)
        self.lines = []
        self.crossings = []
        self.forested = False
        self.writer = writer
        if tile_size is None:
            self.whole = RasterMerge(shape)
            if streamed:
                self.counts[None] = np.zeros(shape[0] * shape[1], np.int32)
            return
        self.whole = None
        self.tile = int(tile_size)
        self.tiles = OpenTiles(shape, self.tile, tile_memory, tile_folder)
        self.pending = {}
        self.task_tiles = []
        for r0, c0, wr, wc in windows:
            keys = [(tr, tc) for tr in range(r0 // self.tile, (r0 + wr - 1) // self.tile + 1)
                    for tc in range(c0 // self.tile, (c0 + wc - 1) // self.tile + 1)]
            self.task_tiles.append(keys)
            for key in keys:
                self.pending[key] = self.pending.get(key, 0) + 1
        # tiles no task touches are empty: write them at once
        for tr in range(math.ceil(shape[0] / self.tile)):
            for tc in range(math.ceil(shape[1] / self.tile)):
                if (tr, tc) not in self.pending:
                    self._write(self.tiles.empty((tr, tc)))

    def _write(self, tile):
        acc = tile.acc
        rasters = derived_rasters(acc.shape, self.n, acc.summaries())
        if self.streamed:
            rasters["stop_count"] = (np.zeros(acc.shape, np.int32) if tile.count is None
                                     else tile.count.reshape(acc.shape))
        self.writer(acc.row0, acc.col0, rasters)

    def _add_counts(self, part):
        """The deposited pieces per cell of a streamed part, into the grid or its tiles."""
        cells, counts = part["stop_cells"]
        if not cells.size:
            return
        if self.whole is not None:
            np.add.at(self.counts[None], cells, counts)
            return
        rows, cols = np.divmod(cells, self.shape[1])
        keys = (rows // self.tile) * (self.shape[1] // self.tile + 1) + cols // self.tile
        for key in np.unique(keys):
            sel = keys == key
            tile_key = (int(rows[sel][0] // self.tile), int(cols[sel][0] // self.tile))
            tile = self.tiles.get(tile_key)
            t_cols = tile.acc.shape[1]
            tile.add_counts((rows[sel] - tile.acc.row0) * t_cols + (cols[sel] - tile.acc.col0),
                            counts[sel])
            self.tiles.touched(tile_key)

    def add(self, part):
        r0, c0 = part["window"][:2]
        if self.streamed:
            # before the tiles this part completes are written
            self._add_counts(part)
        if self.whole is not None:
            self.whole.add(r0, c0, part["summaries"])
        else:
            keys = self.task_tiles[part["index"]]
            for j, key in enumerate(keys):
                tile = self.tiles.get(key)
                tile.acc.add(r0, c0, part["summaries"])
                self.tiles.touched(key)
                self.pending[key] -= 1
                if self.pending[key] == 0:
                    self._write(self.tiles.pop(key))
                # tiles over the memory budget to disk, those touched longest ago first
                # (not the ones this part has still to add to)
                self.tiles.trim(keep=keys[j + 1:])
        if self.streamed:
            self.stop_files[part["index"]] = part["stop_file"]
            sums = part["stop_sums"]
            self.stop_sums["count"] += sums["count"]
            self.stop_sums["volume"] += sums["volume"]
            self.stop_sums["cog"] += sums["cog"]
        else:
            self.stops.append((part["root"], part["stops"]))
        if self.pieces is None:
            many = part["pieces_per_root"] != 1
            if many.any():
                self.broken.append((part["root_ids"][many], part["pieces_per_root"][many]))
        else:
            self.pieces[part["root_ids"]] = part["pieces_per_root"]
        self.breakages += int(part["breakages"])
        self.capped += int(part["capped"])
        self.reruns += int(part["reruns"])
        self.cut = np.union1d(self.cut, part["cut_roots"])
        if part["lines"]:
            self.lines.extend(part["lines"])
        if part.get("crossings") is not None:
            self.crossings.append(part["crossings"])
        self.forested = self.forested or bool(part.get("forested"))

    def result(self, releases, params, warning, seed, t_start):
        if self.streamed:
            root = np.empty(0, np.int64)
            raw = {name: np.empty(0) for name in STOP_FIELDS}
        else:
            root = np.concatenate([r for r, _s in self.stops])
            raw = {name: np.concatenate([s[name] for _r, s in self.stops])
                   for name in STOP_FIELDS}
        if self.whole is not None:
            summaries = self.whole.summaries()
        else:
            # rasters went to the tile writer: assemble on an empty 1 x 1 stand-in
            one = RasterMerge((1, 1))
            summaries = one.summaries()
        shape = self.shape if self.whole is not None else (1, 1)
        crossings = None
        if self.crossings:
            crossings = ({name: np.concatenate([c[name] for c in self.crossings])
                          for name in RAW_FIELDS},
                         np.concatenate([c["root"] for c in self.crossings]))
        # with stops written per task, nothing per released block: the stops are numbered
        # by StreamedStops (root_key, pieces are then empty stand-ins)
        keys = (np.empty(0, np.int64) if self.streamed
                else np.arange(len(releases), dtype=np.int64))
        pieces = np.empty(0, np.int64) if self.streamed else self.pieces
        result = assemble(SimulationResult(), shape, releases, params, keys, raw, root, pieces,
                          summaries, self.breakages, self.capped, warning, seed, t_start,
                          lines=sorted(self.lines, key=lambda t: t[0])
                          if self.lines else None, crossings=crossings,
                          forested=self.forested)
        if self.whole is None:
            for name in SimulationResult.RASTERS + ("reach",):
                setattr(result, name, None)
            result.sums = None
        if self.streamed:
            self._streamed_result(result, releases, params)
        return result

    def _streamed_result(self, result, releases, params):
        """Stops that stayed in their files: the StreamedStops, counts and the summary."""
        sums = self.stop_sums
        broken = (np.concatenate([r for r, _p in self.broken]),
                  np.concatenate([p for _r, p in self.broken])) if self.broken else None
        result.stops = StreamedStops([self.stop_files[k] for k in sorted(self.stop_files)],
                                     sums["count"], SparseBases(broken), releases.source_id,
                                     params.rock_density)
        result.pieces_per_root = None
        result.stop_count = (self.counts[None].reshape(self.shape) if self.whole is not None
                             else None)
        vol = sums["volume"]
        result.summary.update({
            "final_blocks": int(sums["count"]), "deposited_volume": float(vol[0]),
            "left_dem_volume": float(vol[1]), "limit_volume": float(vol[2]),
            "nodata_volume": float(vol[3]), "barrier_volume": float(vol[4]),
            "tree_volume": float(vol[5]), "deposit_cog": tuple(float(v) for v in sums["cog"])})
