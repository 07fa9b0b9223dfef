"""Thinning source cells to release points (rockfall.sources), numpy only."""
import numpy as np
import pytest

from rockgis.rockfall.sources import block_cells, source_summary, thin_to_spacing


def _min_distance(rows, cols, cell):
    x = (cols + 0.5) * cell
    y = (rows + 0.5) * cell
    d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    np.fill_diagonal(d, np.inf)
    return d.min()


def test_block_cells():
    assert block_cells(10.0, 2.0, 2.0) == (5, 5)
    assert block_cells(3.0, 2.0, 2.0) == (2, 2)
    assert block_cells(1.0, 2.0, 2.0) == (1, 1)
    with pytest.raises(ValueError):
        block_cells(0.0, 2.0, 2.0)


def test_spacing_of_one_cell_keeps_every_source_cell():
    source = np.zeros((6, 7), dtype=bool)
    source[2:4, 1:6] = True
    rows, cols = thin_to_spacing(source, np.ones(source.shape), 2.0, 2.0, 2.0)
    assert sorted(zip(rows.tolist(), cols.tolist())) == sorted(zip(*np.nonzero(source)))


def test_no_two_points_closer_than_the_spacing_on_random_slopes():
    rng = np.random.default_rng(3)
    slope = rng.uniform(0.0, 90.0, (80, 90))
    source = slope > 40.0
    rows, cols = thin_to_spacing(source, slope, 2.0, 2.0, 10.0)
    assert rows.size > 20
    assert source[rows, cols].all()
    assert _min_distance(rows, cols, 2.0) >= 10.0 - 1e-9
    # at most one per 5 x 5 block
    blocks = set(zip((rows // 5).tolist(), (cols // 5).tolist()))
    assert len(blocks) == rows.size
    # deterministic
    again = thin_to_spacing(source, slope, 2.0, 2.0, 10.0)
    assert np.array_equal(again[0], rows) and np.array_equal(again[1], cols)


def test_the_steepest_cell_of_a_block_is_kept():
    slope = np.full((5, 5), 50.0)
    slope[3, 2] = 70.0
    rows, cols = thin_to_spacing(np.ones((5, 5), bool), slope, 2.0, 2.0, 10.0)
    assert (rows.tolist(), cols.tolist()) == ([3], [2])


def test_summary_and_empty():
    source = np.zeros((4, 4), dtype=bool)
    rows, cols = thin_to_spacing(source, np.zeros((4, 4)), 2.0, 2.0, 10.0)
    assert rows.size == 0
    source[1, 1:3] = True
    assert source_summary(source, 2.0, 3.0, 1) == {"cells": 2, "area_m2": 12.0, "n_points": 1}


def test_strips_of_whole_blocks_give_the_whole_grid_points():
    """block_candidates on strips (as rockgis:sourceareas reads a DEM) then spaced_points:
    the points of thin_to_spacing on the whole grid, with ties."""
    from rockgis.rockfall.sources import block_candidates, spaced_points
    rng = np.random.default_rng(5)
    slope = np.round(rng.uniform(0.0, 90.0, (97, 61)))      # many equal slopes
    source = slope > 45.0
    whole = thin_to_spacing(source, slope, 2.0, 3.0, 10.0)
    br, bc = block_cells(10.0, 2.0, 3.0)
    for strip in (br, 3 * br, 100 * br):
        found = [block_candidates(source[r0:r0 + strip], slope[r0:r0 + strip], r0, br, bc)
                 for r0 in range(0, source.shape[0], strip)]
        rows, cols, s = (np.concatenate([f[i] for f in found]) for i in range(3))
        keep = spaced_points(rows, cols, s, source.shape, 2.0, 3.0, 10.0)
        np.testing.assert_array_equal(rows[keep], whole[0])
        np.testing.assert_array_equal(cols[keep], whole[1])
        np.testing.assert_array_equal(s[keep], slope[whole])
