"""How much memory and time a simulation needs, estimated before it starts.

The estimate is built from the sizes of what a run holds (rockfall/simulate.py and
rockfall/accumulate.py; the byte figures are in rockfall/config.py under "Sizing"):

* per released block: the release arrays and the run's bookkeeping (ground height, random
  keys, room estimates, two pools' counts and slice offsets): config.BYTES_PER_BLOCK;
* per final piece: its stop record in the chunk pool, the per-chunk copies, their
  concatenation and the sorted stops of the result: config.BYTES_PER_PIECE while its run
  lasts, config.BYTES_PER_PIECE_KEPT afterwards (the results of every run are kept until
  the outputs are written);
* per grid cell: the rasters of every run's result and its raster accumulator (every cell
  passed, the worst case): config.BYTES_PER_CELL_KEPT, plus the run's summaries and the
  merge of the runs' rasters: config.BYTES_PER_CELL;
* the chunk's cell records (16 bytes each), at most config.CHUNK_RECORD_BUDGET.

The number of final pieces of a released block of volume V is at most the smaller of
MAX_FRAGMENTS (after the run-wide cap, simulate.fragment_cap) and 2 V / vmin, vmin = c^(1/b)
the smallest fragment (Eqs. 5-6: every fragment but a breakage's remainder is at least vmin,
and each breakage leaves one remainder); 1 without fragmentation, or when the block can
never have more kinetic energy than the breakage threshold (Eq. 4; energy_bound: its initial
energy plus the potential energy of its release height and the DEM's relief). That worst
case is what is compared with the memory available (available_memory), so that a run that
is let start cannot run out of memory on its pieces. The time is that many pieces at
config.SECONDS_PER_PIECE per thread (measured: see config).
"""
import os

import numpy as np

from . import config
from .params import Params

GIB = float(2 ** 30)

#: Blocks whose worst case is computed at a time (bounds the estimate's own temporaries).
SLICE = 2 ** 20


def available_memory():
    """Bytes of memory available to a new run: MemAvailable of /proc/meminfo (Linux), else
    the free physical pages (os.sysconf); None when neither is known (no check then)."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def worst_pieces(volumes, params, n_released, energy_j=None):
    """Most final pieces each block of ``volumes`` (m3) can end as, in a run of n_released
    blocks (see the module docstring). energy_j: the most kinetic energy each block can ever
    have (J, see energy_bound); a block that can never exceed the breakage threshold (Eq. 4)
    stays whole."""
    volumes = np.asarray(volumes, dtype=np.float64)
    if not params.fragmentation:
        return np.ones(volumes.shape)
    breaks = True
    if energy_j is not None:
        breaks = np.asarray(energy_j, dtype=np.float64) > params.energy_threshold_kj * 1e3
    cap = params.max_fragments
    total = n_released * cap
    if total > config.MAX_PIECES_TOTAL:
        cap = max(1, config.MAX_PIECES_TOTAL // max(1, n_released))
    vmin = params.power_law_c ** (1.0 / params.power_law_b)
    return np.where(breaks, np.clip(np.floor(2.0 * volumes / vmin), 1.0, float(cap)), 1.0)


def energy_bound(volumes, params, drop_m, speed2):
    """The most kinetic energy (J) a block can ever have: its initial kinetic energy plus the
    potential energy of the largest drop open to it (drop_m: release height above ground plus
    the DEM's relief, m); energy never grows otherwise (rebounds and friction only lose it).
    speed2: squared initial speed (m2/s2)."""
    mass = np.asarray(volumes, dtype=np.float64) * params.rock_density
    return mass * (config.GRAVITY * np.asarray(drop_m, dtype=np.float64)
                   + 0.5 * np.asarray(speed2, dtype=np.float64))


class Estimate:
    """Memory (bytes) and time (s) of a simulation; see estimate()."""

    def __init__(self, released, pieces, parts, seconds, repetitions):
        self.released = released          # released blocks per run
        self.pieces = pieces              # final pieces per run, at most
        self.parts = parts                # bytes: blocks, pieces, rasters, chunk
        self.bytes = sum(parts.values())
        self.seconds = seconds            # all runs, at most
        self.repetitions = repetitions

    def __repr__(self):
        return "Estimate({:.3g} GiB, {:.3g} s, {} blocks, {} pieces per run)".format(
            self.bytes / GIB, self.seconds, self.released, self.pieces)

    def describe(self):
        """'about 38.7 GiB (blocks 38.7, pieces 0.01, rasters 0.02 GiB)'."""
        return "about {} (blocks {:.3g}, pieces {:.3g}, rasters {:.3g} GiB)".format(
            gib(self.bytes), self.parts["blocks"] / GIB, self.parts["pieces"] / GIB,
            (self.parts["rasters"] + self.parts["chunk"]) / GIB)


def gib(n_bytes):
    return "{:.3g} GiB".format(n_bytes / GIB) if n_bytes >= 0.1 * GIB \
        else "{:.3g} MiB".format(n_bytes / 2.0 ** 20)


def estimate(volumes, counts, params, shape, repetitions=1, threads=1, drop_m=None,
             speed2=0.0):
    """Estimate of a simulation before it runs.

    volumes: block volume (m3) of each group of blocks (a release point, or IBSD blocks);
    counts: blocks of each group per run; params: rockfall.Params; shape: the DEM's (rows,
    cols); repetitions: runs (each holds its results until all are written); threads: threads
    the kernel runs on. drop_m, speed2: the largest drop (m) and squared initial speed
    (m2/s2) of each group (or one for all; energy_bound): blocks that can never reach the
    breakage threshold stay whole; None: every block may break. Returns an Estimate.
    """
    params = Params() if params is None else params
    volumes = np.asarray(volumes, dtype=np.float64).ravel()
    counts = np.asarray(counts, dtype=np.float64).ravel()
    n = float(counts.sum())
    pieces = 0.0
    for k in range(0, volumes.size, SLICE):  # in slices: a run may release 10^8 blocks
        energy = None
        if drop_m is not None:
            energy = energy_bound(volumes[k:k + SLICE], params, _part(drop_m, k),
                                  _part(speed2, k))
        pieces += float((worst_pieces(volumes[k:k + SLICE], params, int(n), energy)
                         * counts[k:k + SLICE]).sum())
    rows, cols = int(shape[0]), int(shape[1])
    cells = float(rows * cols)
    reps = max(1, int(repetitions))
    per_block = pieces / n if n else 1.0
    records = min(float(config.CHUNK_RECORD_BUDGET),
                  min(n, float(config.MAX_CHUNK)) * per_block * (rows + cols))
    parts = {
        "blocks": n * config.BYTES_PER_BLOCK,
        "pieces": pieces * (config.BYTES_PER_PIECE + (reps - 1) * config.BYTES_PER_PIECE_KEPT),
        "rasters": cells * (config.BYTES_PER_CELL + reps * config.BYTES_PER_CELL_KEPT),
        "chunk": records * 16.0,
    }
    seconds = reps * pieces * config.SECONDS_PER_PIECE / max(1, int(threads))
    return Estimate(int(n), int(pieces), parts, seconds, reps)


def _part(value, k):
    """value[k:k + SLICE] of a per-group array, or the scalar itself."""
    value = np.asarray(value, dtype=np.float64)
    return value if value.ndim == 0 else value.ravel()[k:k + SLICE]


def largest_fitting(need, lo, hi, limit):
    """The largest integer k in [lo, hi] with need(k) <= limit (need increasing in k), or
    lo - 1 when even need(lo) does not fit (bisection)."""
    if need(lo) > limit:
        return lo - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if need(mid) <= limit:
            lo = mid
        else:
            hi = mid - 1
    return lo


class TooLarge(ValueError):
    """A run that would not fit in memory. ``knob`` says what to lower: "blocks" (the
    released blocks: fit is the number that fits, scale the factor on every group's count),
    "max_fragments", "repetitions" or "grid" (fit: the DEM cells that fit)."""

    def __init__(self, message, estimate, available, knob, fit, scale=None):
        super().__init__(message)
        self.estimate, self.available, self.knob, self.fit, self.scale = (
            estimate, available, knob, fit, scale)


def check_memory(volumes, counts, params, shape, repetitions=1, threads=1, available=None,
                 drop_m=None, speed2=0.0):
    """The Estimate of the run (see estimate), or TooLarge (a ValueError) when it would need
    more than the memory available (available_memory() unless given), saying what to lower
    and to what."""
    params = Params() if params is None else params
    est = estimate(volumes, counts, params, shape, repetitions, threads, drop_m, speed2)
    if available is None:
        available = available_memory()
    if available is None or est.bytes <= available:
        return est
    volumes = np.asarray(volumes, dtype=np.float64).ravel()
    counts = np.asarray(counts, dtype=np.int64).ravel()
    head = "{} blocks per run x {} run(s) need {} and this machine has {} available".format(
        "{:,}".format(est.released), est.repetitions, est.describe(), gib(available))
    rows, cols = int(shape[0]), int(shape[1])

    def need(vol=volumes, cnt=counts, prm=params, shp=shape, reps=repetitions, drop=drop_m):
        return estimate(vol, cnt, prm, shp, reps, threads, drop, speed2).bytes

    one = np.ones(1)
    if need(one, one, shp=shape, reps=1, drop=None) > available:
        # the grid alone does not fit: fewer cells (a coarser or smaller DEM)
        fit = largest_fitting(lambda k: need(one, one, shp=(k, 1), drop=None), 1, rows * cols,
                              available)
        raise TooLarge("{}; the DEM's {:,} cells alone do not fit: at most about {:,} cells "
                       "fit".format(head, rows * cols, max(fit, 0)), est, available, "grid",
                       max(fit, 0))
    if repetitions > 1 and need(reps=1) <= available:
        fit = largest_fitting(lambda k: need(reps=k), 1, int(repetitions), available)
        raise TooLarge("{}; at most {} run(s) fit".format(head, fit), est, available,
                       "repetitions", fit)
    if params.fragmentation and est.pieces > est.released \
            and need(prm=_with(params, max_fragments=1)) <= available:
        fit = largest_fitting(lambda k: need(prm=_with(params, max_fragments=k)), 1,
                              int(params.max_fragments), available)
        raise TooLarge("{}; at most about {:,} pieces per released block fit".format(
            head, fit), est, available, "max_fragments", fit)
    # fewer blocks: every group's count scaled by the same factor
    total = int(counts.sum())

    def scaled(k):
        return np.floor(counts * (k / float(total))).astype(np.int64)

    fit = largest_fitting(lambda k: need(cnt=scaled(k)), 1, total, available)
    raise TooLarge("{}; at most about {:,} blocks per run fit".format(head, max(fit, 0)),
                   est, available, "blocks", max(fit, 0), max(fit, 0) / float(total))


def _with(params, **changes):
    return Params(**{**params.__dict__, **changes})
