"""The open output tiles of a regional run, held within a memory budget.

A distributed run that writes its rasters tile by tile (``simulate_distributed(tile_writer=)``)
keeps a tile open, in a ``RasterMerge``, until the last task whose window touches it is done.
The tasks run in order across the region, so the open tiles form a front as wide as the region.
``OpenTiles`` holds them within ``budget`` bytes: when the tiles in memory exceed it, the ones
touched longest ago are written to ``folder`` (the cells any piece passed, exactly) and read back
when a task touches them again. The client's memory is then bounded by the budget and the tiles
of one task, not by the region's width; the merged values are the same bit for bit, because the
additions happen in the same order on the same numbers.
"""
import os
from collections import OrderedDict

import numpy as np

from .accumulate import RasterMerge

#: Fields of a RasterMerge's flat per-cell arrays, and their values before any addition.
_CELL_FIELDS = (("passage", 0), ("reach", 0), ("e_max", 0), ("h_max", 0), ("e_sum", 0),
                ("h_sum", 0), ("hist_row", -1))


class Tile:
    """One open output tile: its summaries (``acc``, a RasterMerge at its place in the grid)
    and, when stops are written per task, the deposited pieces per cell (``count``)."""

    def __init__(self, acc, count=None):
        self.acc = acc
        self.count = count

    @property
    def nbytes(self):
        n = sum(v.nbytes for v in self.acc.s.values())
        return n + (self.count.nbytes if self.count is not None else 0)

    def add_counts(self, cells, counts):
        """Add ``counts`` deposited pieces at the tile's flat ``cells``."""
        if self.count is None:
            self.count = np.zeros(self.acc.shape[0] * self.acc.shape[1], np.int32)
        np.add.at(self.count, cells, counts)

    def save(self, path):
        """Write the tile's state to ``path`` (.npz): the cells that differ from an empty tile,
        the histogram rows in use, the stop counts' non-zero cells."""
        s = self.acc.s
        used = np.zeros(s["passage"].size, bool)
        for key, empty in _CELL_FIELDS:
            used |= s[key] != empty
        cells = np.flatnonzero(used)
        arrays = {key: s[key][cells] for key, _empty in _CELL_FIELDS}
        arrays["e_hist"] = s["e_hist"][:self.acc.rows_used]
        arrays["h_hist"] = s["h_hist"][:self.acc.rows_used]
        arrays["cells"] = cells
        if self.count is not None:
            arrays["count_cells"] = np.flatnonzero(self.count)
            arrays["count"] = self.count[arrays["count_cells"]]
        tmp = path + ".part.npz"
        np.savez(tmp, **arrays)
        os.replace(tmp, path)

    @classmethod
    def load(cls, path, shape, row0, col0):
        """The tile saved at ``path`` (its grid ``shape`` and place), as it was."""
        acc = RasterMerge(shape, row0, col0)
        with np.load(path) as f:
            cells = f["cells"]
            for key, _empty in _CELL_FIELDS:
                acc.s[key][cells] = f[key]
            acc.rows_used = int(f["e_hist"].shape[0])
            for key in ("e_hist", "h_hist"):
                rows = np.zeros((max(acc.rows_used, acc.s[key].shape[0]), acc.s[key].shape[1]),
                                np.int32)
                rows[:acc.rows_used] = f[key]
                acc.s[key] = rows
            count = None
            if "count" in f.files:
                count = np.zeros(shape[0] * shape[1], np.int32)
                count[f["count_cells"]] = f["count"]
        return cls(acc, count)


class OpenTiles:
    """The open tiles of a grid of ``shape`` cut into tiles of ``tile`` cells, at most
    ``budget`` bytes of them in memory (None: no limit), the others in ``folder``.

    ``get(key)`` gives tile ``key`` = (tile row, tile col), opened empty or read back;
    ``pop(key)`` takes a finished tile out; ``trim(keep)`` moves the tiles touched longest ago
    (but not those in ``keep``) to the folder until the rest fit the budget.
    """

    def __init__(self, shape, tile, budget=None, folder=None):
        if budget is not None and folder is None:
            raise ValueError("OpenTiles: a memory budget needs a folder for the tiles over it")
        self.shape = shape
        self.tile = int(tile)
        self.budget = budget
        self.folder = folder
        self.held = OrderedDict()       # key -> Tile, the one touched longest ago first
        self.saved = {}                 # key -> path of a tile moved out of memory
        self.sizes = {}                 # key -> bytes counted for a held tile
        self.held_bytes = 0
        self.peak_bytes = 0
        self.spills = 0
        self.reads = 0

    def _place(self, key):
        r0, c0 = key[0] * self.tile, key[1] * self.tile
        return ((min(self.tile, self.shape[0] - r0), min(self.tile, self.shape[1] - c0)),
                r0, c0)

    def empty(self, key):
        """A new, empty tile ``key`` (not held)."""
        return Tile(RasterMerge(*self._place(key)))

    def get(self, key):
        """Tile ``key``, in memory (call touched(key) after changing it)."""
        tile = self.held.get(key)
        if tile is not None:
            self.held.move_to_end(key)
            return tile
        path = self.saved.pop(key, None)
        if path is not None:
            tile = Tile.load(path, *self._place(key))
            os.remove(path)
            self.reads += 1
        else:
            tile = self.empty(key)
        self.held[key] = tile
        self.sizes[key] = 0
        self.touched(key)
        return tile

    def touched(self, key):
        """Count the memory of tile ``key`` again (after changing it)."""
        size = self.held[key].nbytes
        self.held_bytes += size - self.sizes[key]
        self.sizes[key] = size
        self.peak_bytes = max(self.peak_bytes, self.held_bytes)

    def pop(self, key):
        """Take the finished tile ``key`` out."""
        tile = self.held.pop(key)
        self.held_bytes -= self.sizes.pop(key)
        return tile

    def trim(self, keep=()):
        if self.budget is None:
            return
        for key in list(self.held):
            if self.held_bytes <= self.budget:
                break
            if key in keep:
                continue
            tile = self.pop(key)
            path = os.path.join(self.folder, "tile-{}-{}.npz".format(*key))
            tile.save(path)
            self.saved[key] = path
            self.spills += 1

    def close(self):
        """Remove the tiles still in the folder (a run that ended early)."""
        for path in self.saved.values():
            if os.path.exists(path):
                os.remove(path)
        self.saved.clear()
        self.held.clear()
        self.sizes.clear()
        self.held_bytes = 0
