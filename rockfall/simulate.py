"""The public, validating entry point: ``simulate(terrain, releases, params, ...)``.

Work is organised in chunks of released blocks, and a chunk in waves of pieces: first its
blocks, then the fragments they broke into, then theirs, until no piece breaks. A wave runs
its pieces in parallel (one piece per iteration), so the fragments of one block spread over
all threads. Then the chunk's cell records are added to the rasters, block by block. Memory
is bounded by the chunk, not by the thread count: the chunk's flat buffers hold its pieces'
stop records, cell records (16 bytes each; a piece first gets room for 2 (rows + cols),
more if it needs it) and vertices, and the rasters exist once.
Results do not depend on threads, chunk size or order: every random draw has an address
(seed, block, piece, impact, purpose), pieces are numbered within their block in an order
fixed by the block alone, and every raster summary merges exactly.
"""
import contextlib
import time as _time

import numpy as np

from . import config
from .accumulate import STOP_FIELDS, assemble, sums_of, hist_bins
from .coverage import CoverageIndex, CoverageTable
from .params import Params

#: Stop status of a final piece, by code: stopped on the DEM, left the DEM over its edge or
#: its outline (nodata connected to the raster border), stopped by a safety limit, entered a
#: nodata hole inside the DEM (rockfall.terrain.nodata_codes), held by a barrier
#: (rockfall.barriers).
STATUS_NAMES = ("stopped", "left_dem", "limit", "nodata", "barrier", "tree")

#: Status codes of the pieces that came to rest on the slope (stopped, held by a barrier or by
#: a tree): what the density polygons count.
DEPOSITED_STATUS = tuple(STATUS_NAMES.index(name) for name in ("stopped", "barrier", "tree"))


class Cancelled(Exception):
    """Raised when the progress callback asks to stop."""


class SimulationResult:
    """Stops, rasters and counts of one simulation.

    stops: dict of equal-length arrays, one entry per final piece, ordered by released block
        then piece (x, y, z, volume_m3, mass_kg, block_id, root_id, parent_id, generation,
        source_id, runout_m, max_energy_kj, impacts, status, birth_x, birth_y,
        birth_energy_kj, final_speed (m/s; 0 for stopped pieces)). block_id numbers every
        piece of the run (broken ones included, so that parent_id refers to the piece a
        fragment came from; -1 for released blocks).
    passage: int32 raster, pieces passing each cell (each piece once per cell).
    reach: int32 raster, released blocks any piece of which reached the cell.
    reach_probability: reach / released blocks.
    energy_max / energy_mean / energy_p95: kJ per cell over the pieces passing it.
    height_max / height_mean / height_p95: passing height above ground (m).
    crossings: dict of rockfall.barriers.CROSSING_FIELDS arrays, one entry per crossing of a
        barrier or evaluation line (empty without them), ordered by released block, piece,
        then time.
    tree_impacts: dict of rockfall.forest.TREE_IMPACT_FIELDS arrays, one entry per tree met
        (empty without a forest); with a forest, stops also hold tree_impacts and
        tree_energy_kj (the energy the trees took from the piece) per piece.
    sums: the exact, mergeable per-cell summaries (fixed-point sums, histogram tables) that
        a distributed run adds up; built when first asked for (they are large: 676 bytes
        per passed cell).
    """

    RASTERS = ("passage", "reach_probability", "energy_max", "energy_mean", "energy_p95",
               "height_max", "height_mean", "height_p95")

    def __init__(self):
        self.stops = {}
        self.summary = {}
        self.trajectories = []
        self.crossings = {}
        self.tree_impacts = {}
        self._sums = None
        self._sums_builder = None

    @property
    def sums(self):
        if self._sums is None and self._sums_builder is not None:
            self._sums = self._sums_builder()
            self._sums_builder = None
        return self._sums

    @sums.setter
    def sums(self, value):
        self._sums = value
        self._sums_builder = None

    def __repr__(self):
        return (f"SimulationResult({self.summary.get('released_blocks', 0)} released, "
                f"{self.summary.get('final_blocks', 0)} final pieces)")


def _param_vector(params, terrain, table=None):
    from .kernel import propagate as k
    prm = np.zeros(k.N_PARAMS)
    cell = min(terrain.cell_w, terrain.cell_h)
    prm[k.P_G] = config.GRAVITY
    prm[k.P_DENSITY] = params.rock_density
    prm[k.P_VARIATION] = params.restitution_variation
    prm[k.P_SIZE_EFFECT] = params.size_effect
    prm[k.P_VSTOP] = params.stop_velocity
    prm[k.P_ROLLING] = 1.0 if params.rolling else 0.0
    prm[k.P_FRAGMENTATION] = 1.0 if params.fragmentation else 0.0
    # the one unit conversion of the parameters: kJ (Params) -> J (kernel)
    prm[k.P_ETHRESHOLD_J] = params.energy_threshold_kj * config.J_PER_KJ
    prm[k.P_PBR] = params.survival_probability
    prm[k.P_CB] = params.breakage_energy_loss
    prm[k.P_C] = params.power_law_c
    prm[k.P_B] = params.power_law_b
    prm[k.P_HALF_CONE] = np.radians(params.cone_angle_deg) / 2.0  # theta is the FULL angle
    prm[k.P_MAX_PIECES] = params.max_fragments
    prm[k.P_MAX_IMPACTS] = params.max_impacts
    prm[k.P_MAX_TIME] = params.max_time_s
    prm[k.P_MAX_PATH] = params.max_path_m
    prm[k.P_CONTACT_STEP] = config.CONTACT_STEP_FRACTION * cell
    prm[k.P_TOL] = config.CONTACT_TOLERANCE_M
    prm[k.P_ROLL_VN] = config.ROLL_NORMAL_SPEED
    prm[k.P_CONTACT_IMPACT_VN] = config.CONTACT_IMPACT_SPEED
    prm[k.P_TAKEOFF_ANGLE] = config.CONTACT_TAKEOFF_ANGLE
    prm[k.P_HOLLOW_STEPS] = config.CONTACT_HOLLOW_STEPS
    prm[k.P_REF_VOLUME] = config.REFERENCE_VOLUME_M3
    prm[k.P_SIZE_DECADES] = config.SIZE_EFFECT_DECADES
    prm[k.P_CEILING] = config.RESTITUTION_CEILING
    prm[k.P_MAX_CONTACT_STEPS] = config.MAX_CONTACT_STEPS
    prm[k.P_SPEED_FLOOR] = config.SPEED_FLOOR_M_S
    prm[k.P_ZERO_RUN_MAX] = config.ZERO_RUN_MAX
    prm[k.P_ZERO_FLIGHTS_MAX] = config.ZERO_FLIGHTS_MAX
    prm[k.P_BOUNDARY_TOL] = config.HALF_CELL_BOUNDARY_TOLERANCE
    prm[k.P_TURN_BACK] = config.CONTACT_TURN_BACK
    prm[k.P_WALK_PATCHES] = 1.0 if config.CONTACT_WALK_PATCHES else 0.0
    prm[k.P_TINY] = config.KERNEL_TINY
    prm[k.P_LOOP_PASSES] = config.LOOP_PASSES_PER_CONTACT_STEP
    prm[k.P_RECORD_VERTICES] = 0.0
    prm[k.P_VERTEX_SPACING] = cell
    # terrain roughness (on when some class has an obstacle height) and variability
    prm[k.P_ROUGHNESS] = 1.0 if table is not None and table.has_roughness else 0.0
    prm[k.P_FRICTION_VARIATION] = params.friction_variation
    prm[k.P_MAX_TILT] = np.radians(config.ROUGHNESS_MAX_TILT_DEG)
    prm[k.P_OBSTACLE_SPACING] = params.obstacle_spacing_m
    prm[k.P_BARRIER_SHARE] = params.barrier_residual_share
    prm[k.P_TREE_HEIGHT] = params.tree_impact_height_m
    prm[k.P_TREE_A] = params.tree_energy_a
    prm[k.P_TREE_B] = params.tree_energy_b
    prm[k.P_TREE_CENTRAL] = params.tree_central_share
    prm[k.P_TREE_DEFLECTION] = np.radians(params.tree_max_deflection_deg)
    return prm


def check_inputs(releases, params, table):
    """(params, table) with their defaults, validated; ValueError naming the culprit."""
    if params is None:
        params = Params()
    params.validate()
    if table is None:
        table = CoverageTable.default()
    if len(releases) == 0:
        raise ValueError("releases: there are no blocks to release")
    return params, table


def _validate(terrain, releases, params, coverage, table, default_class, barriers=None):
    params, table = check_inputs(releases, params, table)
    if barriers is not None:
        barriers.check_on(terrain)
    if coverage is None:
        if default_class is None:
            default_class = int(table.codes[0])
        cls = np.full(terrain.shape, table.index_of(default_class), dtype=np.int32)
    elif isinstance(coverage, CoverageIndex):
        # mapped once for several runs (CoverageTable.indexed)
        cls = coverage.for_table(table, terrain.shape, default_class)
    else:
        coverage = np.asarray(coverage)
        if coverage.shape != terrain.shape:
            raise ValueError(f"coverage raster: shape {coverage.shape} differs from the DEM's "
                             f"{terrain.shape}; resample it onto the DEM grid first")
        cls = table.index_raster(coverage, default_class=default_class)
    ground = np.asarray(terrain.height(releases.x, releases.y), dtype=np.float64).ravel()
    bad = np.flatnonzero(~np.isfinite(ground))
    if bad.size:
        raise ValueError("releases: block(s) " + ", ".join(map(str, bad[:10]))
                         + (" and more" if bad.size > 10 else "")
                         + " are outside the DEM or on nodata")
    check_size(releases, params, terrain, ground)
    params, warning = fragment_cap(params, len(releases))
    return params, table, cls, ground, warning


def check_size(releases, params, terrain, ground):
    """ValueError (sizing.TooLarge) naming what to lower when the run would not fit in the
    memory available (rockfall.sizing: the worst case of its pieces). ground: the terrain
    height under every release (m)."""
    from . import sizing
    lowest = float(terrain.dem[terrain.nodata == 0].min())
    speed2 = releases.vx ** 2 + releases.vy ** 2 + releases.vz ** 2
    try:
        return sizing.check_memory(releases.volume, np.ones(len(releases)), params,
                                   terrain.shape, drop_m=ground + releases.height - lowest,
                                   speed2=speed2)
    except sizing.TooLarge as err:
        what = {"blocks": "releases", "max_fragments": "max_fragments",
                "grid": "terrain"}.get(err.knob, err.knob)
        raise sizing.TooLarge("{}: {}".format(what, err), err.estimate, err.available,
                              err.knob, err.fit, err.scale) from None


def fragment_cap(params, n_released):
    """(params, warning): max_fragments lowered where n_released x max_fragments would exceed
    the run-wide piece budget (a deterministic memory guard: it depends on the inputs only;
    a distributed run applies it once for the whole run, so its tasks match the local run)."""
    total = n_released * params.max_fragments
    if params.fragmentation and total > config.MAX_PIECES_TOTAL:
        capped = max(1, config.MAX_PIECES_TOTAL // n_released)
        params = Params(**{**params.__dict__, "max_fragments": int(capped)})
        return params, (f"max_fragments lowered to {capped} so that at most "
                        f"{config.MAX_PIECES_TOTAL:,} pieces fit in memory")
    return params, None


def simulate(terrain, releases, params=None, coverage=None, table=None, seed=1,
             progress=None, threads=None, chunk_size=None, trajectories=False,
             default_class=None, root_ids=None, barriers=None, forest=None):
    """Simulate the released blocks over the terrain.

    terrain: rockfall.Terrain. releases: rockfall.Releases (one entry per block).
    params: rockfall.Params. coverage: class codes on the DEM grid (None: the whole DEM is
    `default_class`, by default the table's first class), or their CoverageIndex
    (CoverageTable.indexed: mapped once for runs that share them; valid for any table with
    the same classes). table: CoverageTable (default:
    paper Table 1). seed: integer; fixes the run. progress: callable(fraction) called between
    chunks; returning True cancels (raises Cancelled). threads: numba threads (default: all).
    chunk_size: released blocks per chunk (default: adaptive, about a quarter second each;
    results do not depend on it). trajectories: record path vertices (small runs only).
    root_ids: global ids of the released blocks (for distributed runs; default 0..n-1).
    barriers: rockfall.barriers.Barriers (barriers and evaluation lines, in the DEM's
    coordinates), or None; their crossings are in result.crossings.
    forest: rockfall.forest.ForestRasters (stem density, mean DBH, its spread on the DEM
    grid, overriding the table's stand columns where they have values), or None; with stems
    in the table or the rasters, the trees are met (result.tree_impacts).
    """
    return _simulate(terrain, releases, params, coverage, table, seed, progress, threads,
                     chunk_size, trajectories, default_class, root_ids, barriers, forest)


def _simulate(terrain, releases, params, coverage, table, seed, progress, threads,
              chunk_size, trajectories, default_class, root_ids, barriers=None, forest=None):
    params, table, cls, ground, warning = _validate(terrain, releases, params, coverage,
                                                    table, default_class, barriers)
    from .forest import stand_grid
    stand = stand_grid(table, cls, forest)  # (it checks the rasters' grid first)
    if trajectories and len(releases) > config.MAX_TRAJECTORY_BLOCKS:
        raise ValueError(f"trajectories: recorded only for runs of up to "
                         f"{config.MAX_TRAJECTORY_BLOCKS} released blocks "
                         f"({len(releases)} given)")
    import numba

    from .kernel.propagate import run_pieces
    from .kernel.rasters import merge_parallel

    old_threads = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    try:
        return _run(terrain, releases, params, table, cls, ground, int(seed), progress,
                    chunk_size, trajectories, warning, root_ids, run_pieces, merge_parallel,
                    barriers, stand)
    finally:
        numba.set_num_threads(old_threads)


class _Arena:
    """Flat output arrays (one per dtype) handed out in consecutive slices, used again from
    chunk to chunk (reset) and grown (never shrunk) when a chunk needs more room.

    A task writes the head of its slice; the rest is never touched and costs no memory, but
    only with ordinary pages: numpy asks for transparent huge pages on large arrays, and then
    the first touch of every slice zeroes and keeps 2 MB. So no huge pages for these arrays.
    Kept from chunk to chunk, their pages are already mapped: a chunk does not pay the
    first-touch page faults again (on this kind of buffer they cost as much as the
    simulation itself). The first reservation takes at least `first` items of address space
    (untouched, it costs no memory), so that growing stays rare; growing copies only the
    slices still of use (`live`), so that the untouched rest of the slices is not touched."""

    def __init__(self, types, cols=1, first=0):
        self.types = types
        self.cols = cols  # values per item (an item: a row of `cols` values, see rows)
        self.first = int(first) * cols
        self.arrays = [np.empty(0, t) for t in types]
        self.used = 0

    def reset(self):
        self.used = 0

    def release(self):
        """Give the arrays' pages back (the next reservation takes fresh address space):
        after a chunk whose slices were mostly left untouched, their scattered heads would
        otherwise stay in memory for the rest of the run."""
        self.arrays = [np.empty(0, t) for t in self.types]
        self.used = 0

    def rows(self):
        """The first array as rows of `cols` values."""
        flat = self.arrays[0]
        return flat[:flat.size - flat.size % self.cols].reshape(-1, self.cols)

    def reserve(self, caps, live=None):
        """Offsets (in items) of new slices of `caps` items, after those in use.

        live: the slices in use, as (offsets, lengths) pairs of arrays (items): if the arrays
        must grow, only these are copied, one after the other, and their offsets arrays are
        rewritten in place. Without it, all in use is copied."""
        cols = self.cols
        caps = np.asarray(caps, np.int64) * cols
        total = int(caps.sum())
        if self.used + total > self.arrays[0].size:
            if live is not None:
                keep = sum(int(np.sum(length)) for _off, length in live) * cols
                grown = self._new(max(2 * (keep + total), self.first))
                pos = 0
                for off, length in live:
                    length = np.asarray(length, np.int64)
                    idx = _slices(np.asarray(off, np.int64) * cols, length * cols)
                    for new, old in zip(grown, self.arrays):
                        new[pos:pos + idx.size] = old[idx]
                    off[:] = pos // cols + np.concatenate(([0], np.cumsum(length)[:-1]))
                    pos += idx.size
                self.used = pos
            else:
                grown = self._new(max(2 * (self.used + total), self.first))
                for new, old in zip(grown, self.arrays):
                    new[:self.used] = old[:self.used]
            self.arrays = grown
        off = self.used + np.concatenate(([0], np.cumsum(caps)[:-1])).astype(np.int64)
        self.used += total
        return off // self.cols

    def _new(self, size):
        with _no_hugepages():
            return [np.empty(size, t) for t in self.types]


#: dtypes of the stop record fields (STOP_FIELDS order), of the trajectory vertices
_P_TYPES = (np.float64,) * 4 + (np.int64,) * 3 + (np.float64,) * 2 + (np.int64,) * 2 \
    + (np.float64,) * 4
_V_TYPES = (np.float64, np.float64, np.float64, np.int64)


class _Wave:
    """The tasks of one wave (pieces of the chunk's blocks that run in parallel: the blocks,
    then their fragments, then theirs, ...) and their slices of the chunk's arenas."""

    def __init__(self, tasks, room, arenas, spawn, before):
        from .kernel.propagate import C_CELLS, C_CROSS, C_VERTS, N_COUNTS
        p_arena, c_arena, v_arena, x_arena = arenas
        m = tasks.shape[0]
        self.tasks = tasks
        self.c_cap, self.v_cap, self.x_cap, self.s_cap = room
        self.p_off = p_arena.reserve(np.ones(m, np.int64))
        self.c_off = c_arena.reserve(self.c_cap, live(before, "c_off", C_CELLS))
        self.v_off = v_arena.reserve(self.v_cap, live(before, "v_off", C_VERTS))
        self.x_off = x_arena.reserve(self.x_cap, live(before, "x_off", C_CROSS))
        spawn.reset()
        self.s_off = spawn.reserve(self.s_cap)
        self.counts = np.zeros((m, N_COUNTS), np.int64)


def live(waves, offsets, column, over=None):
    """The slices of cell records (offsets "c_off", column C_CELLS), vertices ("v_off",
    C_VERTS) or crossing records ("x_off", C_CROSS) that the waves' pieces wrote, as
    _Arena.reserve takes them; over: the tasks of the last wave that run again (their slices
    are of no use)."""
    pairs = [(getattr(w, offsets), w.counts[:, column].copy()) for w in waves]
    if over is not None:
        pairs[-1][1][over] = 0
    return pairs


@contextlib.contextmanager
def _no_hugepages():
    """numpy's transparent huge pages for large arrays off while the block runs."""
    # numpy 2 moved numpy.core to numpy._core (the old name warns); numpy 1 has only the old.
    core = getattr(np, "_core", None) or np.core
    switch = getattr(core.multiarray, "_set_madvise_hugepage", None)
    old = switch(False) if switch is not None else None
    try:
        yield
    finally:
        if switch is not None:
            switch(old)


def _run(terrain, releases, params, table, cls, ground, seed, progress, chunk_size,
         trajectories, warning, root_ids, run_pieces, merge_parallel, barriers=None,
         stand=None):
    from . import barriers as fence
    from .kernel import propagate as kp
    from .kernel.rasters import RasterAccumulator

    t_start = _time.perf_counter()
    n = len(releases)
    prm = _param_vector(params, terrain, table)
    if trajectories:
        prm[kp.P_RECORD_VERTICES] = 1.0
    geo = terrain.kernel_geometry()
    root_key = (np.arange(n, dtype=np.int64) if root_ids is None
                else np.ascontiguousarray(np.asarray(root_ids, dtype=np.int64)))
    rz = ground + releases.height
    rn_t = np.ascontiguousarray(table.rn)
    rt_t = np.ascontiguousarray(table.rt)
    mu_t = np.ascontiguousarray(table.friction)
    rg_t = table.roughness()

    # the rasters (exist once): the merge runs on every thread, each owning every n-th band of
    # MERGE_BAND_ROWS grid rows (kernel.rasters)
    rasters = RasterAccumulator(terrain.shape, max(1, int(numba_threads())),
                                config.MERGE_BAND_ROWS, *hist_bins(), config.ENERGY_QUANTUM_KJ,
                                config.HEIGHT_QUANTUM_M, config.ENERGY_HIST_MIN_KJ,
                                config.HEIGHT_HIST_MIN_M)

    stop_parts = {name: [] for name in STOP_FIELDS}
    stop_root = []
    pieces_per_root = np.zeros(n, np.int64)
    totals = np.zeros(kp.N_COUNTS, np.int64)  # counts summed over all tasks
    vert_parts = []
    cross_parts = []  # per chunk: (crossing records, their tasks' columns)

    # the released blocks' states (task columns S_X ... S_VOL) and what the kernel reads of
    # them: keys of their random streams, release points (where runouts are measured from)
    released = (releases.x, releases.y, rz, releases.vx, releases.vy, releases.vz,
                releases.volume)
    # the lines, or None: numba then compiles (and caches) a kernel without their code, as
    # fast as if they did not exist (passing even empty arrays costs a fifth more time)
    fences = None
    if barriers is not None and len(barriers):
        lines = barriers.kernel_arrays(config.J_PER_KJ)
        fences = lines + (fence.cells_near(lines[0], terrain),)
    # the stand of every cell (rockfall.forest.stand_grid), or None without trees (the
    # variant without their code); the trees' records share the crossings' buffer
    recorded = fences is not None or stand is not None
    kernel_args = (np.uint64(seed & 0xFFFFFFFFFFFFFFFF), (root_key, releases.x, releases.y),
                   (terrain.dem, terrain.nodata, cls, rn_t, rt_t, mu_t, rg_t, geo), fences,
                   stand, prm)
    piece_est, cell_est = _room_estimate(releases.volume, params, terrain)
    adaptive = chunk_size is None
    # a first chunk of about PIECES_PER_FIRST_CHUNK expected pieces (one block per thread at
    # least, FIRST_CHUNK_MAX at most), so that progress moves when every block shatters
    per_block = max(1, int(piece_est.max()) if n else 1)
    first_chunk = int(min(config.FIRST_CHUNK_MAX,
                          max(numba_threads(), config.PIECES_PER_FIRST_CHUNK // per_block)))
    chunk = first_chunk if adaptive else max(1, int(chunk_size))
    done = 0
    compiled_probe = False
    # the chunk's outputs, task by task (used again chunk after chunk): stop records, cell
    # records, vertices; and the fragments of the current wave
    arenas = (_Arena(_P_TYPES, first=config.CHUNK_TASKS_FIRST),
              _Arena(_cell_types(terrain.shape[0] * terrain.shape[1]),
                     first=config.CHUNK_RECORD_BUDGET),
              _Arena(_V_TYPES, first=config.CHUNK_TASKS_FIRST * config.VERTICES_PER_BLOCK_FIRST
                     if trajectories else 0),
              _Arena((np.float64,), kp.X_COLS,
                     first=config.CHUNK_TASKS_FIRST if recorded else 0))
    spawn = _Arena((np.float64,), kp.S_COLS, first=config.CHUNK_TASKS_FIRST)
    hint = _CellHint(terrain)
    t_kernel = 0.0  # seconds in the trajectory kernel and in the raster merge (reported)
    t_raster = 0.0
    while done < n:
        t_chunk = _time.perf_counter()
        # as many blocks as the chunk and the record budget allow (np.empty reserves address
        # space; untouched pages cost no memory)
        end = min(n, done + chunk)
        csum = np.cumsum(cell_est[done:end])
        end = min(n, done + max(1, int(np.searchsorted(csum, config.CHUNK_RECORD_BUDGET,
                                                       "right"))))
        m = end - done
        for arena in arenas:
            arena.reset()
        t0 = _time.perf_counter()
        waves, next_piece = _run_chunk(done, end, released, prm, params, hint, trajectories,
                                       run_pieces, kernel_args, arenas, spawn, recorded)
        t_kernel += _time.perf_counter() - t0
        pieces_per_root[done:end] = next_piece
        # every task of the chunk, in (block, piece) order: a block's slices follow one
        # another, so that the merge counts each block once per cell in `reach`
        t_root = np.concatenate([w.tasks[:, kp.S_ROOT] for w in waves]).astype(np.int64)
        t_piece = np.concatenate([w.tasks[:, kp.S_PIECE] for w in waves]).astype(np.int64)
        counts = np.concatenate([w.counts for w in waves])
        c_off = np.concatenate([w.c_off for w in waves])
        totals += counts.sum(axis=0)
        order = np.lexsort((t_piece, t_root))
        block_start = np.ones(order.size, np.bool_)
        block_start[1:] = t_root[order[1:]] != t_root[order[:-1]]
        # Merge into the rasters. The order of blocks does not matter (integer counts and
        # fixed-point sums, maxima, histograms).
        t0 = _time.perf_counter()
        rasters.add(order, c_off, counts, *arenas[1].arrays, merge=merge_parallel,
                    block_start=block_start)
        t_raster += _time.perf_counter() - t0
        # the first pieces of a run get the room of the longest path (_CellHint): the cell
        # records fill a small part of their slices, whose heads lie far apart and, once
        # touched, keep their pages. When the chunk used less than a fourth of the room it
        # took, its buffers are given back; the next chunks, sized from the pieces run so
        # far, take compact slices (a few pages to touch again, against hundreds of MB kept)
        if arenas[1].used > config.SPARSE_ROOM_RATIO * int(counts[:, kp.C_CELLS].sum()):
            arenas[1].release()
        # final pieces (put in block, piece order at the end)
        final = counts[:, kp.C_FINAL] == 1
        rows = np.concatenate([w.p_off for w in waves])[final]
        for name, arr in zip(STOP_FIELDS, arenas[0].arrays):
            stop_parts[name].append(arr[rows])
        stop_root.append(t_root[final])
        n_cross = counts[:, kp.C_CROSS]
        if n_cross.any():
            # crossing records, in (block, piece) order, with their pieces' columns
            x_off = np.concatenate([w.x_off for w in waves])
            tasks_all = np.concatenate([w.tasks for w in waves])
            idx = _slices(x_off[order], n_cross[order])
            cross_parts.append((arenas[3].rows()[idx].copy(),
                                np.repeat(tasks_all[order], n_cross[order], axis=0)))
        if trajectories:
            v_off = np.concatenate([w.v_off for w in waves])
            for t in order:
                nv = int(counts[t, kp.C_VERTS])
                if nv:
                    sl = slice(int(v_off[t]), int(v_off[t]) + nv)
                    part = tuple(a[sl].copy() for a in arenas[2].arrays)
                    vert_parts.append((int(t_root[t]),) + part)
        done = end
        elapsed = _time.perf_counter() - t_chunk
        if adaptive and compiled_probe:
            # aim at about CHUNK_SECONDS per chunk, so progress and cancel stay responsive
            rate = m / max(elapsed, 1e-6)
            chunk = int(min(config.MAX_CHUNK, max(min(config.MIN_CHUNK, first_chunk),
                                                  config.CHUNK_SECONDS * rate)))
        compiled_probe = True
        if progress is not None and progress(done / n):
            raise Cancelled("cancelled by the user")

    # the chunks' buffers (their touched pages: most of the run's memory besides the
    # rasters) are of no further use: freed before the summaries and the published rasters
    # are made, not added to them at the run's peak
    arenas = spawn = waves = None
    raw = {name: (np.concatenate(parts) if parts else np.empty(0))
           for name, parts in stop_parts.items()}
    root = np.concatenate(stop_root) if stop_root else np.empty(0, np.int64)
    # the summaries, one histogram table in cell order whatever the number of owners, and
    # the percentiles; without huge pages: for this one pass over fresh memory the kernel
    # would stall to gather them
    t0 = _time.perf_counter()
    summaries = rasters.summaries(config.HIGH_PERCENTILE, hists=False)
    t_raster += _time.perf_counter() - t0
    raw_x, x_root = _raw_crossings(cross_parts)
    result = assemble(SimulationResult(), terrain.shape, releases, params, root_key, raw, root,
                      pieces_per_root, summaries, int(totals[kp.C_BROKEN]),
                      int(totals[kp.C_CAPPED]), warning, seed, t_start,
                      lines=_split_vertices(vert_parts) if trajectories else None,
                      crossings=(raw_x, x_root), forested=stand is not None)
    result._sums_builder = lambda: _sums_with_histograms(rasters, terrain.shape)
    # where the time went: trajectories (kernel), raster merge and summaries (raster)
    result.summary["kernel_time_s"] = t_kernel
    # flights that ended where they started (a contact at no time): 0 by design
    result.summary["zero_length_flights"] = int(totals[kp.C_ZERO])
    result.summary["raster_time_s"] = t_raster
    return result


def _run_chunk(start, end, released, prm, params, hint, trajectories, run_pieces, kernel_args,
               arenas, spawn, fenced=False):
    """The released blocks [start, end) and all their fragments, in waves: first the blocks,
    then the fragments they broke into, then theirs, until no piece breaks. Every wave runs
    its pieces in parallel, so the fragments of one block spread over all threads.
    Fragments are numbered block by block in the order of their birth: wave by wave, then by
    the piece they came from, then in the order breakage made them; the numbers key their
    random streams, so the result depends on neither threads nor chunks.

    Returns the waves (_Wave: tasks, slices and counts) and the pieces of every block
    (broken ones included)."""
    from .kernel import propagate as kp
    m = end - start
    tasks = np.zeros((m, kp.S_COLS))
    for col, values in zip((kp.S_X, kp.S_Y, kp.S_Z, kp.S_VX, kp.S_VY, kp.S_VZ, kp.S_VOL),
                           released):
        tasks[:, col] = values[start:end]
    speed2 = tasks[:, kp.S_VX] ** 2 + tasks[:, kp.S_VY] ** 2 + tasks[:, kp.S_VZ] ** 2
    tasks[:, kp.S_BIRTH_E] = 0.5 * tasks[:, kp.S_VOL] * params.rock_density * speed2
    tasks[:, kp.S_PARENT] = -1.0
    tasks[:, kp.S_ROOT] = np.arange(start, end)
    tasks[:, kp.S_BUDGET] = prm[kp.P_MAX_PIECES]
    next_piece = np.ones(m, np.int64)  # the next piece number of every block
    waves = []
    while tasks.shape[0]:
        wave = _Wave(tasks, _piece_room(tasks, params, hint, trajectories, fenced), arenas,
                     spawn, waves)
        _call(run_pieces, _dealt(tasks.shape[0]), kernel_args, wave, arenas, spawn)
        cnt = wave.counts
        over = np.flatnonzero((cnt[:, kp.C_CELLS] > wave.c_cap)
                              | (cnt[:, kp.C_VERTS] > wave.v_cap)
                              | (cnt[:, kp.C_CROSS] > wave.x_cap)
                              | (cnt[:, kp.C_SPAWN] > wave.s_cap))
        if over.size:
            # the few pieces that needed more room: again, with exactly what they need
            for cap, name, arena, col in ((wave.c_cap, "c_off", arenas[1], kp.C_CELLS),
                                          (wave.v_cap, "v_off", arenas[2], kp.C_VERTS),
                                          (wave.x_cap, "x_off", arenas[3], kp.C_CROSS),
                                          (wave.s_cap, "s_off", spawn, kp.C_SPAWN)):
                cap[over] = cnt[over, col]
                slices = (live(waves + [wave], name, col, over) if arena is not spawn
                          else None)
                getattr(wave, name)[over] = arena.reserve(cap[over], slices)
            _call(run_pieces, over, kernel_args, wave, arenas, spawn)
        hint.update(cnt[:, kp.C_CELLS])
        waves.append(wave)
        # the fragments: the next wave's tasks, numbered within their block
        made = cnt[:, kp.C_SPAWN] * cnt[:, kp.C_BROKEN]
        tasks = spawn.rows()[_slices(wave.s_off, made)]
        if tasks.shape[0]:
            block = tasks[:, kp.S_ROOT].astype(np.int64) - start
            first = np.ones(block.size, np.bool_)
            first[1:] = block[1:] != block[:-1]
            start_of = np.maximum.accumulate(np.where(first, np.arange(block.size), 0))
            tasks[:, kp.S_PIECE] = next_piece[block] + np.arange(block.size) - start_of
            next_piece += np.bincount(block, minlength=m)
    return waves, next_piece


def _dealt(m):
    """The tasks 0..m-1 in an order that deals neighbours out to different threads.

    numba's parallel loop gives each thread one contiguous share of the iterations, and
    neighbouring tasks cost alike (fragments of one block, born at one point): in task order,
    one thread could get the fragments of the blocks that run far, the other those that stop
    at once. Shuffled (always the same way), every share gets a like mix. The order changes
    no result (every task writes only its own slices)."""
    return np.random.default_rng(m).permutation(m).astype(np.int64)


class _CellHint:
    """First-attempt room for a piece's cell records, learnt from the pieces run so far.

    A piece crosses at most about rows + cols cells on a straight path; twice that covers a
    winding one, and is the room of the first pieces. Most pieces pass far fewer cells (a
    fragment born low on the slope, a block that stops soon), and room reserved for tens of
    thousands of fragments adds up: once SAMPLES pieces have run, a piece gets 1.5 times the
    99th percentile of the cell records of the last SAMPLES pieces (at least MIN). The few
    that need more are run again with what they need: the room changes the speed, never a
    result."""

    SAMPLES = 256
    MIN = 64

    def __init__(self, terrain):
        self.most = max(config.CELLS_PER_BLOCK_FIRST, 2 * (terrain.rows + terrain.cols))
        self.seen = np.empty(0, np.int64)
        self.cells = self.most

    def update(self, used):
        self.seen = np.concatenate((self.seen, used))[-self.SAMPLES:]
        if self.seen.size >= self.SAMPLES:
            q = float(np.quantile(self.seen, 0.99))
            self.cells = int(min(self.most, max(self.MIN, 1.5 * q)))


def _piece_room(tasks, params, hint, trajectories, fenced=False):
    """First-attempt room per piece: cell records (see _CellHint), vertices, crossing records
    (with barriers or evaluation lines, and tree impacts with a forest: fenced) and fragment
    rows.

    A piece that breaks gets rows for the pieces it may make (_pieces_estimate, within its
    budget). Pieces that need more are run again with exactly what they needed, so the
    estimate affects speed only."""
    from .kernel import propagate as kp
    m = tasks.shape[0]
    cells = np.full(m, hint.cells, np.int64)
    verts = np.full(m, config.VERTICES_PER_BLOCK_FIRST if trajectories else 0, np.int64)
    if params.fragmentation:
        frags = np.minimum(np.maximum(_pieces_estimate(tasks[:, kp.S_VOL], params),
                                      config.PIECES_PER_BLOCK_FIRST),
                           tasks[:, kp.S_BUDGET]).astype(np.int64)
    else:
        frags = np.zeros(m, np.int64)
    crossings = np.full(m, config.CROSSINGS_PER_PIECE_FIRST if fenced else 0, np.int64)
    return cells, verts, crossings, frags


def _sums_with_histograms(rasters, shape):
    """SimulationResult.sums of a local run, histogram tables included: without huge
    pages (for this one pass over fresh memory the kernel would stall to gather them)."""
    with _no_hugepages():
        return sums_of(shape, rasters.summaries(config.HIGH_PERCENTILE))


def _room_estimate(volume, params, terrain):
    """Room per released block, for sizing chunks: final pieces and cell records.

    Without fragmentation a block is one piece; with it, see _pieces_estimate. A piece
    crosses at most about rows + cols cells on a straight path; twice that covers a winding
    one. The estimate affects the chunks, and so the speed, never a result.
    """
    if params.fragmentation:
        pieces = np.clip(_pieces_estimate(volume, params), config.PIECES_PER_BLOCK_FIRST,
                         max(config.PIECES_PER_BLOCK_FIRST, params.max_fragments))
    else:
        pieces = np.ones(volume.size)
    per_piece = 2 * (terrain.rows + terrain.cols)
    cells = np.maximum(config.CELLS_PER_BLOCK_FIRST, per_piece * (1.0 + 0.5 * (pieces - 1)))
    return pieces.astype(np.int64), cells.astype(np.int64)


def _pieces_estimate(volume, params):
    """Pieces a block (or fragment) of `volume` may make when it shatters: about V / E[V_i],
    E[V_i] ~ vmin (1 + ln(V / vmin)) for b = 1 and vmin = c^(1/b) (Eq. 6), and three times
    that for later generations."""
    vmin = params.power_law_c ** (1.0 / params.power_law_b)
    ratio = np.maximum(volume / vmin, 1.0)
    return np.ceil(1.0 + 3.0 * ratio / (1.0 + np.log(ratio)))


def _slices(starts, lengths):
    """Indices of the concatenated slices [start, start + length)."""
    lengths = np.asarray(lengths, np.int64)
    total = int(lengths.sum())
    if total == 0:
        return np.empty(0, np.int64)
    ends = np.cumsum(lengths)
    idx = np.arange(total, dtype=np.int64) - np.repeat(ends - lengths, lengths)
    return idx + np.repeat(np.asarray(starts, np.int64), lengths)


def numba_threads():
    import numba
    return numba.get_num_threads()


def _call(run_pieces, todo, kernel_args, wave, arenas, spawn):
    from .kernel.propagate import split_tuple

    p_arena, c_arena, v_arena, x_arena = arenas
    seed, roots, ground, fences, stand, prm = kernel_args
    # tuples of at most four arrays: the dispatcher types those from its cache (run_pieces)
    run_pieces(todo, seed, wave.tasks, roots, *split_tuple(ground, 2), fences, stand, prm,
               *split_tuple((wave.p_off,) + tuple(p_arena.arrays), 4),
               *split_tuple((wave.c_off, wave.c_cap) + tuple(c_arena.arrays), 2),
               *split_tuple((wave.v_off, wave.v_cap) + tuple(v_arena.arrays), 2),
               (wave.x_off, wave.x_cap, x_arena.rows())
               if fences is not None or stand is not None else None,
               (wave.s_off, wave.s_cap, spawn.rows()), wave.counts)


def _raw_crossings(parts):
    """The crossing records of a run (rockfall.barriers.RAW_CROSSING_FIELDS) and the index of
    the released block of each, from the chunks' (records, task rows) pairs."""
    from . import barriers as fence
    from .kernel import propagate as kp
    rec = (np.concatenate([r for r, _t in parts]) if parts
           else np.empty((0, kp.X_COLS)))
    task = (np.concatenate([t for _r, t in parts]) if parts
            else np.empty((0, kp.S_COLS)))
    raw = {name: rec[:, k] for k, name in enumerate(fence.RECORD_FIELDS)}
    raw["piece"] = task[:, kp.S_PIECE]
    raw["parent_piece"] = task[:, kp.S_PARENT]
    raw["generation"] = task[:, kp.S_GEN]
    raw["volume_m3"] = task[:, kp.S_VOL]
    return raw, task[:, kp.S_ROOT].astype(np.int64)


def _cell_types(n_cells):
    """dtypes of the cell records (cell, piece, energy, height): cell indices in 4 bytes where
    the grid allows (less memory traffic in the kernel and the merge), 8 on grids of 2^31
    cells or more."""
    return (np.int32 if n_cells < 2 ** 31 else np.int64, np.int32, np.float32, np.float32)


def _split_vertices(vert_parts):
    """Trajectory polylines: list of (root, piece, xyz array) from the vertex runs."""
    lines = []
    for r, xs, ys, zs, pieces in vert_parts:
        start = 0
        for k in range(xs.size + 1):
            if k == xs.size or np.isnan(xs[k]):
                if k - start >= 2:
                    lines.append((int(r), int(pieces[start]),
                                  np.column_stack((xs[start:k], ys[start:k], zs[start:k]))))
                start = k + 1
    return lines
