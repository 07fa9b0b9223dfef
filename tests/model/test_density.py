"""Density surface and share regions (rockfall.density), QGIS-free."""

import numpy as np
import pytest

from rockgis.rockfall import density as dn


def clusters(seed=0):
    """A known pattern: 700 points in a tight cluster, 300 in a loose one 200 m away."""
    rng = np.random.default_rng(seed)
    a = rng.normal([500.0, 500.0], 5.0, (700, 2))
    b = rng.normal([700.0, 500.0], 20.0, (300, 2))
    pts = np.vstack([a, b])
    return pts[:, 0], pts[:, 1]


def test_grid_covers_points_with_margin_and_snaps():
    g = dn.grid_for_points([10.0, 33.0], [-5.0, 20.0], 2.0, 3.0)
    xmin, ymin, xmax, ymax = g.extent()
    assert xmin <= 7.0 and xmax >= 36.0 and ymin <= -8.0 and ymax >= 23.0
    assert xmin % 2.0 == 0 and ymin % 2.0 == 0
    assert g.geotransform == (xmin, 2.0, 0.0, ymax, 0.0, -2.0)
    row, col = g.cell_index([10.0, 33.0], [-5.0, 20.0])
    assert np.all(row >= 0) and np.all(col >= 0)
    # A point exactly on the far edge is still inside.
    g0 = dn.grid_for_points([0.0, 10.0], [0.0, 10.0], 5.0, 0.0)
    assert np.all(g0.cell_index([10.0], [0.0])[0] >= 0)
    with pytest.raises(ValueError):
        dn.grid_for_points([], [], 1.0, 0.0)
    with pytest.raises(ValueError):
        dn.grid_for_points([0.0], [0.0], 0.0, 0.0)


def test_histogram_and_surface_keep_the_weight():
    x, y = clusters()
    w = np.linspace(0.1, 2.0, x.size)
    g = dn.grid_for_points(x, y, 2.0, dn.default_margin(2.0, 6.0))
    h = dn.histogram(x, y, w, g)
    assert h.sum() == pytest.approx(w.sum())
    d = dn.density_surface(x, y, w, g, 6.0)
    assert d.sum() * g.cell_area == pytest.approx(w.sum(), rel=1e-6)
    # Row 0 is north: the cluster centre y = 500 sits at row (y_max - 500) / cell.
    r, c = np.unravel_index(np.argmax(d), d.shape)
    assert abs(g.y_max - (r + 0.5) * g.cell - 500.0) < 4.0
    assert abs(g.x_min + (c + 0.5) * g.cell - 500.0) < 4.0


@pytest.mark.parametrize("bandwidth", [0.0, 6.0])
def test_surface_from_a_given_histogram_is_the_same_and_leaves_it_alone(bandwidth):
    """density_regions hands its histogram to density_surface instead of binning the points
    twice: the same surface to the last bit, and the histogram is not written."""
    x, y = clusters()
    w = np.linspace(0.1, 2.0, x.size)
    g = dn.grid_for_points(x, y, 2.0, dn.default_margin(2.0, 6.0))
    h = dn.histogram(x, y, w, g)
    kept = h.copy()
    given = dn.density_surface(x, y, w, g, bandwidth, hist=h)
    assert np.array_equal(given, dn.density_surface(x, y, w, g, bandwidth))
    assert np.array_equal(h, kept)
    assert given is not h
    grid, density, _levels = dn.density_regions(x, y, w, 2.0, bandwidth, [50, 95])
    assert np.array_equal(density, dn.density_surface(x, y, w, grid, bandwidth))


def test_regions_hold_their_shares_and_nest():
    x, y = clusters()
    pct = [99, 50, 80, 96]
    g, d, lev = dn.density_regions(x, y, None, 2.0, 5.0, pct)
    assert lev.percentages.tolist() == [50, 80, 96, 99]
    row, col = g.cell_index(x, y)
    point_level = lev.levels[row, col]
    for i, p in enumerate(lev.percentages):
        inside = np.mean((point_level >= 0) & (point_level <= i)) * 100
        # At least the share, and not much more: a region is the smallest one.
        assert p <= inside < p + 2.0
        assert inside == pytest.approx(lev.achieved[i])
    assert np.all(np.diff(lev.thresholds) <= 0)
    assert np.all(np.diff(lev.cell_counts) > 0)
    # 50 % of the points lie in the tight cluster: its region is small and there.
    in50 = lev.levels == 0
    assert lev.cell_counts[0] * g.cell_area < np.pi * 15.0 ** 2
    cols = np.nonzero(in50.any(axis=0))[0]
    assert np.all(np.abs(g.x_min + (cols + 0.5) * g.cell - 500.0) < 20.0)
    # The loose cluster only joins in the 80 % region and beyond.
    far = np.abs(g.x_min + (np.arange(g.cols) + 0.5) * g.cell - 700.0) < 15.0
    assert not np.any(lev.levels[:, far] == 0)
    assert np.any(lev.levels[:, far] == 1)


def test_weights_shift_the_regions():
    x, y = clusters()
    row_plain = dn.density_regions(x, y, None, 2.0, 5.0, [50])
    assert np.any(row_plain[2].levels == 0)
    # Weighted, the loose cluster carries 30000 of 30700 and becomes the densest region: the
    # 50 % region moves there entirely.
    w = np.where(x > 600.0, 100.0, 1.0)
    g, d, lev = dn.density_regions(x, y, w, 2.0, 5.0, [50])
    row, col = g.cell_index(x, y)
    in50 = lev.levels[row, col] == 0
    assert w[in50].sum() / w.sum() >= 0.5
    assert not np.any(in50 & (x < 600.0))
    # Unweighted, the 50 % region is the tight cluster and holds none of the loose one.
    g, d, lev = row_plain
    row, col = g.cell_index(x, y)
    assert not np.any((lev.levels[row, col] == 0) & (x > 600.0))


def test_without_smoothing_100_percent_is_the_occupied_cells():
    x = np.array([0.5, 0.5, 3.5, 7.5])
    y = np.array([0.5, 0.5, 3.5, 7.5])
    g, d, lev = dn.density_regions(x, y, None, 1.0, 0.0, [50, 100], margin=1.0)
    assert lev.cell_counts.tolist() == [1, 3]
    assert lev.achieved.tolist() == pytest.approx([50.0, 100.0])


@pytest.mark.parametrize("pct", [[], [0], [120], [np.nan]])
def test_bad_percentages_raise(pct):
    with pytest.raises(ValueError):
        dn.density_regions([0.0, 1.0], [0.0, 1.0], None, 1.0, 1.0, pct)


def test_bad_weights_raise():
    with pytest.raises(ValueError):
        dn.density_regions([0.0, 1.0], [0.0, 1.0], [1.0, -1.0], 1.0, 1.0, [50])
    with pytest.raises(ValueError):
        dn.density_regions([0.0, 1.0], [0.0, 1.0], [0.0, 0.0], 1.0, 1.0, [50])


def test_too_fine_a_grid_is_refused():
    with pytest.raises(ValueError, match="larger cell size"):
        dn.grid_for_points([0.0, 1e5], [0.0, 1e5], 1.0, 0.0)


def test_bandwidth_joins_sparse_points_into_one_region():
    from scipy.ndimage import label

    x = np.array([0.0, 30.0, 0.0, 30.0])
    y = np.array([0.0, 0.0, 30.0, 30.0])
    parts = []
    for bandwidth in (3.0, 20.0):
        _g, _d, lev = dn.density_regions(x, y, None, 1.0, bandwidth, [80])
        parts.append(label(lev.levels == 0)[1])
        assert lev.achieved[0] == pytest.approx(100.0)
        assert 0 < lev.density_share[0] <= 100.0
    # Narrow kernel: an island per point; wide kernel: one region holding all four.
    assert parts == [4, 1]
