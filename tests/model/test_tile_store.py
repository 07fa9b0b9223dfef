"""The open tiles of a regional run within a memory budget (rockfall.tile_store).

A tile moved to disk and read back holds the same numbers; a merge of many task windows into
tiles gives the same tiles bit for bit with any budget; and with a budget the client's tile
memory stays bounded when the region gets wider, where without one it grows with the width.
"""
import numpy as np
import pytest

from rockgis.rockfall.accumulate import RasterMerge, hist_bins
from rockgis.rockfall.distributed import _Merge
from rockgis.rockfall.tile_store import OpenTiles, Tile

N_E, N_H = hist_bins()
TILE = 64


def window_part(rng, window, share=0.3):
    """Sparse summaries (accumulate.sparse_summaries' form) of random passages through a
    share of the cells of ``window`` = (row0, col0, rows, cols)."""
    rows, cols = window[2], window[3]
    cells = np.flatnonzero(rng.random(rows * cols) < share)
    n = cells.size
    passage = rng.integers(1, 9, n).astype(np.int32)
    return {"cells": cells, "shape": (rows, cols), "passage": passage,
            "reach": np.minimum(passage, rng.integers(1, 5, n)).astype(np.int32),
            "e_max": rng.random(n).astype(np.float32) * 900,
            "h_max": rng.random(n).astype(np.float32) * 12,
            "e_sum": rng.integers(0, 10 ** 9, n), "h_sum": rng.integers(0, 10 ** 6, n),
            "hist_row": np.arange(n, dtype=np.int64),
            "e_hist": rng.integers(0, 4, (n, N_E)).astype(np.int32),
            "h_hist": rng.integers(0, 4, (n, N_H)).astype(np.int32)}


def test_a_tile_moved_to_disk_comes_back_the_same(tmp_path):
    rng = np.random.default_rng(3)
    acc = RasterMerge((TILE, TILE - 7), 128, 64)
    for _ in range(3):
        acc.add(100 + int(rng.integers(0, 40)), 50 + int(rng.integers(0, 40)),
                window_part(rng, (0, 0, 60, 50)))
    count = np.zeros(TILE * (TILE - 7), np.int32)
    count[rng.integers(0, count.size, 200)] = rng.integers(1, 9, 200)
    Tile(acc, count).save(str(tmp_path / "t.npz"))
    back = Tile.load(str(tmp_path / "t.npz"), (TILE, TILE - 7), 128, 64)
    assert (back.acc.row0, back.acc.col0, back.acc.rows_used) == (128, 64, acc.rows_used)
    want, got = acc.summaries(), back.acc.summaries()
    for key in want:
        np.testing.assert_array_equal(got[key], want[key], err_msg=key)
        assert got[key].dtype == want[key].dtype
    np.testing.assert_array_equal(back.count, count)
    # and it merges on as the original does
    part = window_part(rng, (0, 0, 30, 30))
    acc.add(130, 70, part)
    back.acc.add(130, 70, part)
    for key, value in acc.summaries().items():
        np.testing.assert_array_equal(back.acc.summaries()[key], value, err_msg=key)


def sweep(width_tiles, budget, folder, seed=5, height_tiles=4):
    """Merge task windows sweeping a grid of height_tiles x width_tiles tiles (three task
    rows per tile row, windows of 1.5 tiles, as plan_tasks' bins give them) into _Merge.
    Returns (the written tiles, the OpenTiles store)."""
    rng = np.random.default_rng(seed)
    shape = (height_tiles * TILE, width_tiles * TILE)
    step = TILE // 3
    size = TILE + TILE // 2
    windows = []
    for r in range(0, shape[0], step):
        for c in range(0, shape[1], step * 2):
            r0, c0 = max(0, r - TILE // 4), max(0, c - TILE // 4)
            windows.append((r0, c0, min(size, shape[0] - r0), min(size, shape[1] - c0)))
    written = {}

    def writer(row0, col0, rasters):
        assert (row0, col0) not in written
        written[(row0, col0)] = rasters

    merge = _Merge(shape, 1000, TILE, writer, windows, tile_memory=budget, tile_folder=folder)
    for k, window in enumerate(windows):
        merge.add({"window": window, "index": k, "summaries": window_part(rng, window),
                   "root": np.empty(0, np.int64), "stops": {}, "root_ids": np.empty(0, int),
                   "pieces_per_root": np.empty(0, np.int64), "breakages": 0, "capped": 0,
                   "reruns": 0, "cut_roots": np.empty(0, np.int64), "lines": None})
    assert len(written) == height_tiles * width_tiles
    return written, merge.tiles


@pytest.mark.parametrize("budget_tiles", [0, 2, 5])
def test_any_budget_gives_the_same_tiles(tmp_path, budget_tiles):
    """The tiles written with a budget of 0, 2 or 5 tiles' worth of memory equal those of
    a merge without one, bit for bit; nothing is left in the folder."""
    want, free = sweep(6, None, None)
    assert free.spills == 0
    tile_bytes = Tile(RasterMerge((TILE, TILE))).nbytes
    got, store = sweep(6, budget_tiles * tile_bytes, str(tmp_path))
    assert store.spills > 0 and store.reads > 0
    assert not list(tmp_path.iterdir())
    assert got.keys() == want.keys()
    for key, rasters in want.items():
        for name, value in rasters.items():
            np.testing.assert_array_equal(got[key][name], value, err_msg=f"{key} {name}")


def test_the_tile_memory_does_not_grow_with_the_region_width(tmp_path):
    """Without a budget the open tiles form a front as wide as the region: the peak grows
    with the width. With one, the peak stays within the budget and the tiles of one task."""
    tile_bytes = Tile(RasterMerge((TILE, TILE))).nbytes
    _w, narrow = sweep(4, None, None, height_tiles=3)
    _w, wide = sweep(16, None, None, height_tiles=3)
    assert wide.peak_bytes > 2.5 * narrow.peak_bytes
    budget = 3 * tile_bytes
    peaks = []
    for width in (4, 16):
        _w, store = sweep(width, budget, str(tmp_path), height_tiles=3)
        peaks.append(store.peak_bytes)
    # a task's window of 1.5 tiles touches at most 2 x 2 tiles, each held with its histogram
    # rows (a share of its cells, at most the tile's cells)
    per_tile = tile_bytes + TILE * TILE * 4 * (N_E + N_H)
    assert max(peaks) <= budget + 4 * per_tile
    assert peaks[1] < 0.5 * wide.peak_bytes


def test_a_budget_needs_a_folder():
    with pytest.raises(ValueError, match="folder"):
        OpenTiles((10, 10), 4, budget=100)
