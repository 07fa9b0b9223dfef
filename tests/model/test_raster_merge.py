"""The raster merge (rockfall.kernel.rasters) against a plain reference of its definition.

Per cell: passage counts runs (a piece's consecutive records), reach released blocks, the
maxima, fixed-point sums and histograms take each run's largest value in the cell. The merge
keeps the histograms as 8-bit windows with overflow rows and merges band by band; these
cases make every path of that run: windows placed by the first piece, values outside them,
counters carried past 255 and borrowed back when a piece returns to a cell with a larger
value, tables grown from one row, several owners, several calls.
"""
import math

import numpy as np
import pytest

from rockgis.rockfall import config
from rockgis.rockfall.accumulate import hist_bins
from rockgis.rockfall.kernel import rasters

pytestmark = pytest.mark.kernel

N_E, N_H = hist_bins()
E_EXP = int(round(math.log2(config.ENERGY_HIST_MIN_KJ)))
H_EXP = int(round(math.log2(config.HEIGHT_HIST_MIN_M)))


def _bin(value, vmin_exp, n_bins):
    f_buf = np.empty(1)
    return int(rasters.hist_bin(float(value), vmin_exp, n_bins, f_buf, f_buf.view(np.int64)))


def reference(n_cells, blocks):
    """The summaries of `blocks` (per block: cells, pieces, energies, heights) by definition."""
    s = {"passage": np.zeros(n_cells, np.int32), "reach": np.zeros(n_cells, np.int32),
         "e_max": np.zeros(n_cells, np.float32), "h_max": np.zeros(n_cells, np.float32),
         "e_sum": np.zeros(n_cells, np.int64), "h_sum": np.zeros(n_cells, np.int64)}
    e_hist = np.zeros((n_cells, N_E), np.int32)
    h_hist = np.zeros((n_cells, N_H), np.int32)
    for cells, pieces, e, h in blocks:
        reached = set()
        k = 0
        while k < len(cells):
            end = k
            while end < len(cells) and pieces[end] == pieces[k]:
                end += 1
            top_e, top_h = {}, {}
            for i in range(k, end):
                c = int(cells[i])
                top_e[c] = max(top_e.get(c, e[i]), e[i])
                top_h[c] = max(top_h.get(c, h[i]), h[i])
            for c in top_e:
                s["passage"][c] += 1
                s["e_max"][c] = max(s["e_max"][c], top_e[c])
                s["h_max"][c] = max(s["h_max"][c], top_h[c])
                s["e_sum"][c] += int(float(top_e[c]) * (1.0 / config.ENERGY_QUANTUM_KJ) + 0.5)
                s["h_sum"][c] += int(float(top_h[c]) * (1.0 / config.HEIGHT_QUANTUM_M) + 0.5)
                e_hist[c, _bin(top_e[c], E_EXP, N_E)] += 1
                h_hist[c, _bin(top_h[c], H_EXP, N_H)] += 1
            reached.update(top_e)
            k = end
        for c in reached:
            s["reach"][c] += 1
    passed = np.flatnonzero(s["passage"])
    s["hist_row"] = np.full(n_cells, -1, np.int64)
    s["hist_row"][passed] = np.arange(passed.size)
    s["e_hist"], s["h_hist"] = e_hist[passed], h_hist[passed]
    rows = np.arange(passed.size)
    for name, vmin, key in (("e", config.ENERGY_HIST_MIN_KJ, "e_hist"),
                            ("h", config.HEIGHT_HIST_MIN_M, "h_hist")):
        s[name + "_pct"] = np.zeros(n_cells)
        rasters.percentile_from_hist(passed, rows, s[key], s[name + "_max"].astype(np.float64),
                                     vmin, config.HIGH_PERCENTILE, s[name + "_pct"])
    return s


def merged(shape, chunks, owners, band, rows_first=1, over_first=1, slots=None):
    """The summaries of the blocks by RasterAccumulator, chunk by chunk (a chunk: a list of
    blocks), each block's records at the head of its own slot as the kernel writes them;
    slots: a generator to deal the slots out at random (default: in block order)."""
    acc = rasters.RasterAccumulator(shape, owners, band, N_E, N_H, config.ENERGY_QUANTUM_KJ,
                                    config.HEIGHT_QUANTUM_M, config.ENERGY_HIST_MIN_KJ,
                                    config.HEIGHT_HIST_MIN_M, rows_first, over_first)
    for blocks in chunks:
        slot = max(len(b[0]) for b in blocks) + 3
        n = len(blocks)
        c_off = np.arange(n, dtype=np.int64) * slot
        if slots is not None:
            c_off = slots.permutation(c_off)
        counts = np.zeros((n, 6), np.int64)
        rec = [np.full(n * slot, -7, np.int64), np.full(n * slot, -7, np.int32),
               np.full(n * slot, np.nan, np.float32), np.full(n * slot, np.nan, np.float32)]
        for r, block in enumerate(blocks):
            counts[r, 1] = len(block[0])
            for buf, values in zip(rec, block):
                buf[c_off[r]:c_off[r] + len(values)] = values
        acc.add(np.arange(n, dtype=np.int64), c_off, counts, *rec)
    return acc.summaries(config.HIGH_PERCENTILE)


def random_blocks(rng, rows, cols, n_blocks, max_pieces=4, max_len=40):
    """Pieces walking over the grid, coming back to cells, a piece now and then split in two
    runs by another; energies and heights over many octaves (outside the windows)."""
    blocks = []
    for _ in range(n_blocks):
        cells, pieces = [], []
        for p in range(rng.integers(1, max_pieces + 1)):
            r, c = rng.integers(0, rows), rng.integers(0, cols)
            for _ in range(rng.integers(1, max_len)):
                cells.append(r * cols + c)
                pieces.append(p)
                r = min(rows - 1, max(0, r + rng.integers(-1, 2)))
                c = min(cols - 1, max(0, c + rng.integers(-1, 2)))
        if len(set(pieces)) > 1 and rng.random() < 0.3:
            pieces.append(pieces[0])   # the first piece again, in a run of its own
            cells.append(cells[0])
        e = np.exp(rng.uniform(np.log(1e-5), np.log(1e8), len(cells))).astype(np.float32)
        h = np.exp(rng.uniform(np.log(1e-4), np.log(1e4), len(cells))).astype(np.float32)
        e[rng.random(len(cells)) < 0.05] = 0.0
        h[rng.random(len(cells)) < 0.05] = 0.0
        blocks.append((np.array(cells), np.array(pieces), e, h))
    return blocks


def carry_blocks(cell, other):
    """255 pieces through `cell` in one bin, then one that makes it 256 (a carry) and comes
    back larger (a borrow), twice the same on the height."""
    one = np.float32(1.0)
    blocks = [(np.array([cell]), np.array([0]), np.array([one]), np.array([one]))
              for _ in range(255)]
    blocks.append((np.array([cell, other, cell]), np.array([0, 0, 0]),
                   np.array([one, 5.0, 1000.0], np.float32),
                   np.array([one, 5.0, 100.0], np.float32)))
    blocks += blocks[:300]
    return blocks


def assert_same(got, want):
    for name, value in want.items():
        assert got[name].dtype == value.dtype, name
        np.testing.assert_array_equal(got[name], value, err_msg=name)


def test_a_few_blocks_merge_as_defined():
    rng = np.random.default_rng(3)
    blocks = random_blocks(rng, 7, 5, 12, max_len=15)
    assert_same(merged((7, 5), [blocks[:5], blocks[5:]], 2, 2), reference(35, blocks))


@pytest.mark.parametrize("owners, band", [(1, 16), (2, 1), (3, 2)])
def test_random_walks_merge_as_defined(owners, band):
    rng = np.random.default_rng(owners)
    blocks = random_blocks(rng, 23, 17, 400)
    chunks = [blocks[:1], blocks[1:150], blocks[150:]]
    assert_same(merged((23, 17), chunks, owners, band), reference(23 * 17, blocks))


def test_carries_and_borrows_of_the_8_bit_counters():
    blocks = carry_blocks(7, 8)
    want = reference(20, blocks)
    assert want["e_hist"].max() > 255   # the case is what it says
    for owners in (1, 2):
        assert_same(merged((4, 5), [blocks[:100], blocks[100:]], owners, 1), want)


def test_the_layout_of_the_buffers_changes_nothing():
    rng = np.random.default_rng(11)
    blocks = random_blocks(rng, 9, 8, 150)
    assert_same(merged((9, 8), [blocks[:70], blocks[70:]], 2, 2, slots=rng), reference(72, blocks))


def test_large_first_tables_change_nothing():
    rng = np.random.default_rng(9)
    blocks = random_blocks(rng, 11, 13, 200)
    assert_same(merged((11, 13), [blocks], 2, 3, rows_first=4096, over_first=4096),
                merged((11, 13), [blocks[:50], blocks[50:]], 2, 3))


def test_float32_bins_are_the_float64_bins():
    rng = np.random.default_rng(5)
    bits = rng.integers(-2 ** 31, 2 ** 31, 20_000, dtype=np.int64).astype(np.int32)
    # and the edges: around every bin edge, zero, the smallest and largest floats
    edges = (config.ENERGY_HIST_MIN_KJ * 2.0 ** (np.arange(N_E + 3) / 3.0)).astype(np.float32)
    special = np.array([0.0, -0.0, 1e-45, 1e-38, 3.4e38, np.inf, -np.inf, np.nan, -1.0],
                       np.float32)
    values = np.concatenate([bits.view(np.float32), edges, np.nextafter(edges, 0),
                             np.nextafter(edges, np.inf), special])
    for vmin_exp, n_bins in ((E_EXP, N_E), (H_EXP, N_H)):
        got = [rasters.hist_bin32(b, vmin_exp, n_bins) for b in values.view(np.int32)]
        want = [_bin(v, vmin_exp, n_bins) for v in values]
        assert got == want


@pytest.mark.jit_only  # a whole slope run: half a minute in plain Python
def test_a_local_runs_percentiles_equal_those_of_its_histogram_tables():
    # a local run takes its percentiles straight from the merge's windows and builds the
    # histogram tables only when SimulationResult.sums is asked for: both give the same bits
    from rockgis.rockfall.accumulate import derived_rasters
    from rockgis_dev.kernel_cases import run, slope_run

    terr, rel, params = slope_run(n=60, fragmentation=True, energy_threshold_kj=20.0,
                                  survival_probability=0.3)
    res = run(terr, rel, params, seed=2)
    s = res.sums
    summaries = {"passage": res.passage.ravel(), "reach": res.reach.ravel(),
                 "e_max": res.energy_max.ravel().astype(np.float32),
                 "h_max": res.height_max.ravel().astype(np.float32),
                 "e_sum": s["e_sum"].ravel(), "h_sum": s["h_sum"].ravel(),
                 "hist_row": s["hist_row"].ravel(), "e_hist": s["e_hist"], "h_hist": s["h_hist"]}
    again = derived_rasters(terr.shape, len(rel), summaries)
    assert (res.passage > 0).sum() > 100
    np.testing.assert_array_equal(again["energy_p95"], res.energy_p95)
    np.testing.assert_array_equal(again["height_p95"], res.height_p95)
