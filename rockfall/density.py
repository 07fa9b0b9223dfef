"""Density surfaces of stop points and the regions holding given shares of them.

QGIS-free (numpy and scipy only). The paper (Matas et al. 2017, Figs. 9 and 14) draws
"polygons containing specific percentages with respect to the total amount of simulated
blocks" (50, 80, 96, 99 %). This module does the grid part of that work:

1. :func:`grid_for_points` chooses a north-up grid around the points;
2. :func:`density_surface` bins the points (counts or weights such as volumes) onto it and
   smooths the histogram with a Gaussian kernel (``scipy.ndimage.gaussian_filter``);
3. :func:`density_levels` finds, for every percentage p, the smallest set of cells of highest
   smoothed density that holds p % of the total weight, and labels each cell with the index of
   the smallest percentage whose region contains it; its thresholds come from
   :func:`level_thresholds`, which needs only the density and weight of the cells holding
   weight (so that a tiled caller, rockgis_plugin.tiled_density, can collect just those).

Choice documented here: a region is an upper level set {density >= t} of the smoothed surface
(so its outline is a contour of the kernel estimate, and the regions are nested by
construction: a larger share has a lower or equal threshold), with t chosen so that the region
encloses p % of the *binned point weights*, not p % of the smoothed surface. A region thus
holds at least p % of the blocks themselves, as the paper's wording asks ("polygons containing
specific percentages with respect to the total amount of simulated blocks"). Taking p % of the
smoothed surface instead would enclose noticeably more than p % of the points (smoothing
moves weight outwards from a compact cluster); that share is reported as ``density_share``.
The shape still depends on the bandwidth: a bandwidth smaller than the spacing of sparse points
(a small field inventory) gives separate islands around the points.

Rows run from north (row 0) to south, as in GDAL rasters: cell (row, col) covers
x in [x_min + col * cell, x_min + (col + 1) * cell) and y in (y_max - (row + 1) * cell,
y_max - row * cell].
"""

from dataclasses import dataclass

import numpy as np

#: Label of cells that belong to no region, in the level raster.
OUTSIDE = -1

#: Largest density grid accepted (cells); a larger one means the cell size is too small for
#: the extent of the points (memory: a few arrays of this many float64 values).
MAX_GRID_CELLS = 25_000_000

#: Kernel radius in standard deviations used by scipy's gaussian_filter (its default, 4.0);
#: the default grid margin covers it so that smoothing is not cut at the grid edge.
KERNEL_TRUNCATE = 4.0


@dataclass(frozen=True)
class DensityGrid:
    """A north-up grid of square cells: origin at the upper-left corner (m), size in cells."""

    x_min: float
    y_max: float
    cell: float
    cols: int
    rows: int

    @property
    def geotransform(self):
        """The GDAL-style geotransform tuple of the grid (north-up, square cells)."""
        return (self.x_min, self.cell, 0.0, self.y_max, 0.0, -self.cell)

    @property
    def cell_area(self):
        """Area of one cell (m2)."""
        return self.cell * self.cell

    def extent(self):
        """(x_min, y_min, x_max, y_max) in CRS units (m)."""
        return (self.x_min, self.y_max - self.rows * self.cell,
                self.x_min + self.cols * self.cell, self.y_max)

    def cell_index(self, x, y):
        """(row, col) integer arrays of the cells holding the points; -1 outside the grid."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        col = np.floor((x - self.x_min) / self.cell).astype(np.int64)
        row = np.floor((self.y_max - y) / self.cell).astype(np.int64)
        outside = (col < 0) | (col >= self.cols) | (row < 0) | (row >= self.rows)
        col[outside] = -1
        row[outside] = -1
        return row, col


@dataclass(frozen=True)
class DensityLevels:
    """Result of :func:`density_levels`.

    ``levels``: int32 raster, each cell the index (into ``percentages``) of the smallest
    percentage whose region contains the cell, or ``OUTSIDE`` (-1).
    ``percentages``: the requested percentages, sorted ascending.
    ``thresholds``: density threshold of each region (cells with density >= threshold).
    ``achieved``: percentage of the point weight each region encloses (>= requested).
    ``density_share``: percentage of the smoothed surface each region holds (for information).
    ``cell_counts``: number of cells of each region.
    """

    levels: np.ndarray
    percentages: np.ndarray
    thresholds: np.ndarray
    achieved: np.ndarray
    density_share: np.ndarray
    cell_counts: np.ndarray


def _as_points(x, y, weights):
    x = np.asarray(x, dtype=np.float64).ravel()
    y = np.asarray(y, dtype=np.float64).ravel()
    if x.shape != y.shape:
        raise ValueError("x and y must have the same length ({} != {})".format(x.size, y.size))
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("point coordinates x, y must be finite numbers")
    if weights is None:
        w = np.ones_like(x)
    else:
        w = np.asarray(weights, dtype=np.float64).ravel()
        if w.shape != x.shape:
            raise ValueError("weights must have one value per point ({} != {})"
                             .format(w.size, x.size))
        if not np.all(np.isfinite(w)):
            raise ValueError("weights must be finite numbers")
        if np.any(w < 0):
            raise ValueError("weights must not be negative (smallest {})".format(w.min()))
    return x, y, w


def grid_for_points(x, y, cell, margin):
    """Choose a grid of square cells of size ``cell`` (m) around the points.

    The grid reaches at least ``margin`` (m) beyond the outermost points on every side; its
    corners are snapped to multiples of ``cell`` so that grids of different runs align.
    Raises ValueError for no points, a non-positive cell or a negative margin.
    """
    x = np.asarray(x, dtype=np.float64).ravel()
    y = np.asarray(y, dtype=np.float64).ravel()
    if x.size == 0 or x.size != y.size:
        raise ValueError("grid_for_points needs at least one point with x and y")
    if not (np.isfinite(cell) and cell > 0):
        raise ValueError("cell size must be positive (got {})".format(cell))
    if not (np.isfinite(margin) and margin >= 0):
        raise ValueError("margin must be zero or positive (got {})".format(margin))
    # Columns count from the west edge and rows from the north edge (GDAL order); the +1
    # keeps a point lying exactly on the east or south edge inside the last cell.
    x_min = np.floor((x.min() - margin) / cell) * cell
    y_max = np.ceil((y.max() + margin) / cell) * cell
    cols = int(np.floor((x.max() + margin - x_min) / cell)) + 1
    rows = int(np.floor((y_max - (y.min() - margin)) / cell)) + 1
    if cols * rows > MAX_GRID_CELLS:
        raise ValueError("a density grid of {} x {} cells of {} m is too large (limit {} cells): "
                         "choose a larger cell size".format(rows, cols, cell, MAX_GRID_CELLS))
    return DensityGrid(float(x_min), float(y_max), float(cell), cols, rows)


def default_margin(cell, bandwidth):
    """Grid margin (m) that keeps the Gaussian kernel inside the grid: 4 sigma plus 2 cells."""
    return KERNEL_TRUNCATE * max(float(bandwidth), 0.0) + 2.0 * float(cell)


def histogram(x, y, weights, grid):
    """Sum of the point weights in each cell of ``grid`` (float64 rows x cols).

    Points outside the grid raise ValueError (the grid must be chosen around the points).
    """
    x, y, w = _as_points(x, y, weights)
    row, col = grid.cell_index(x, y)
    if np.any(row < 0):
        raise ValueError("{} point(s) lie outside the density grid".format(int(np.sum(row < 0))))
    flat = np.bincount(row * grid.cols + col, weights=w, minlength=grid.rows * grid.cols)
    return flat.reshape(grid.rows, grid.cols)


def density_surface(x, y, weights, grid, bandwidth, hist=None):
    """Smoothed point density on ``grid`` (weight per m2).

    ``bandwidth`` is the standard deviation of the Gaussian kernel in metres (0: no smoothing);
    it is converted to cells for ``scipy.ndimage.gaussian_filter``. Weight smoothed beyond the
    grid edge is lost (mode "constant"), which :func:`default_margin` makes negligible.
    ``hist``: the points' :func:`histogram` on ``grid`` when the caller has it already (it is
    not computed again).
    """
    from scipy.ndimage import gaussian_filter

    if hist is None:
        hist = histogram(x, y, weights, grid)
    if not (np.isfinite(bandwidth) and bandwidth >= 0):
        raise ValueError("bandwidth must be zero or positive (got {})".format(bandwidth))
    sigma_cells = float(bandwidth) / grid.cell
    if sigma_cells > 0:
        smoothed = gaussian_filter(hist, sigma=sigma_cells, mode="constant", cval=0.0,
                                   truncate=KERNEL_TRUNCATE)
    else:
        smoothed = hist.copy()
    smoothed /= grid.cell_area  # a new array either way: divided in place
    return smoothed


def check_percentages(percentages):
    """Sorted, de-duplicated float array of percentages in (0, 100]; ValueError otherwise."""
    p = np.asarray(percentages, dtype=np.float64).ravel()
    if p.size == 0:
        raise ValueError("give at least one percentage")
    if not np.all(np.isfinite(p)) or np.any(p <= 0) or np.any(p > 100):
        raise ValueError("percentages must lie in (0, 100] (got {})".format(p.tolist()))
    return np.unique(p)


def level_thresholds(density_values, counts, percentages):
    """Density thresholds of the regions holding the requested shares of ``counts``.

    ``density_values`` and ``counts``: 1-D arrays (or anything that flattens to them) of the
    smoothed density and the binned point weight of the same cells. For every p in
    ``percentages`` the threshold t is the highest density such that the cells with
    density >= t hold at least p % of the total weight; ties at t are all included, so the
    achieved share may exceed p.

    Returns ``(percentages, thresholds, achieved)``: the percentages sorted ascending and
    de-duplicated (:func:`check_percentages`), the threshold of each, and the percentage of
    the weight each region {density >= t} holds. Raises ValueError for bad percentages, or
    if the cells carry no weight or have no positive density.

    Passing only the cells with weight > 0 gives the same thresholds as passing the whole
    grid. The cells are ranked by decreasing density and the cumulative weight only rises at
    the cells with weight: adding a zero is exact, so the cumulative sums at those cells are
    the same numbers either way, and the first cell where the cumulative weight reaches a
    target (p % of the total, a positive number) is always a cell with weight. The total is
    the same too: zero cells change a sum only by its rounding, and not at all for integer
    counts (their sums are exact below 2**53). The order of tied cells (a stable sort keeps
    the order given) does not change a threshold, which is the density of the tie; with
    non-integer weights it can change the rounding of the cumulative sums, so pass the cells
    in the grid's row-major order (restricting to the cells with weight keeps that order) for
    results equal to the last bit.

    The guard: a threshold is never below the smallest positive density of the cells passed
    (a zero threshold would take in every cell of the grid). For the cells with weight only,
    this is the same as the whole grid's guard: it acts only when the threshold found is
    below it. Every cell with weight has a positive density (a Gaussian kernel, all of whose
    weights are positive, smoothing non-negative counts), and a threshold found is the
    density of a cell with weight, hence at least the smallest density of the cells with
    weight, which is at least the smallest positive density of the whole grid; so the guard
    changes nothing in either case. The one exception is a target left above the last
    cumulative sum by rounding (impossible for integer counts): then the whole grid falls
    back to its smallest positive density (the whole support of the surface) and the cells
    with weight to the smallest density among them (a smaller region still holding all the
    weight).
    """
    flat_d = np.asarray(density_values, dtype=np.float64).ravel()
    flat_c = np.asarray(counts, dtype=np.float64).ravel()
    if flat_d.shape != flat_c.shape:
        raise ValueError("density and counts must have one value per cell ({} != {})"
                         .format(flat_d.size, flat_c.size))
    p = check_percentages(percentages)
    total_counts = flat_c.sum()
    if not total_counts > 0:
        raise ValueError("the points carry no weight (total weight is zero)")
    positive = flat_d > 0
    if not np.any(positive):
        raise ValueError("the density is zero at every cell passed")
    order = np.argsort(-flat_d, kind="stable")
    cum = np.cumsum(flat_c[order])
    # A relative guard so that p = 100 is reached despite summation rounding.
    targets = p / 100.0 * total_counts * (1.0 - 1e-12)
    k = np.searchsorted(cum, targets, side="left")
    k = np.minimum(k, flat_d.size - 1)
    thresholds = flat_d[order][k]
    # A zero threshold would take in the whole grid (it can arise only from rounding, since a
    # cell holding a point has a positive density); the support of the density suffices.
    thresholds = np.maximum(thresholds, flat_d[positive].min())
    achieved = np.empty(p.size)
    for i in range(p.size):
        achieved[i] = 100.0 * flat_c[flat_d >= thresholds[i]].sum() / total_counts
    return p, thresholds, achieved


def density_levels(density, counts, percentages):
    """Regions of highest ``density`` holding the requested shares of ``counts``.

    ``density``: smoothed surface (decides the order of the cells); ``counts``: binned point
    weights on the same grid (decides the share). For every p in ``percentages`` the region is
    the smallest upper level set {density >= t} whose cells hold at least p % of the total
    point weight (:func:`level_thresholds`). Ties at the threshold are all included, so the
    achieved share may exceed p. Raises ValueError if the points carry no weight.
    """
    density = np.asarray(density, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.float64)
    if density.shape != counts.shape or density.ndim != 2:
        raise ValueError("density and counts must be 2-D arrays of the same shape")
    check_percentages(percentages)
    total = density.sum()
    if not (total > 0 and counts.sum() > 0):
        raise ValueError("the points carry no weight (total weight is zero)")
    flat_d = density.ravel()
    p, thresholds, achieved = level_thresholds(flat_d, counts.ravel(), percentages)
    levels = np.full(flat_d.size, OUTSIDE, dtype=np.int32)
    density_share = np.empty(p.size)
    cell_counts = np.empty(p.size, dtype=np.int64)
    # Largest share first, so that smaller (inner) regions overwrite the label.
    for i in range(p.size - 1, -1, -1):
        inside = flat_d >= thresholds[i]
        levels[inside] = i
        density_share[i] = 100.0 * flat_d[inside].sum() / total
        cell_counts[i] = int(inside.sum())
    return DensityLevels(levels.reshape(density.shape), p, thresholds, achieved, density_share,
                         cell_counts)


def density_regions(x, y, weights, cell, bandwidth, percentages, margin=None):
    """Convenience: grid, surface and levels for points in one call.

    Returns (grid, density, DensityLevels). ``margin`` defaults to :func:`default_margin`.
    """
    x, y, w = _as_points(x, y, weights)
    if x.size == 0:
        raise ValueError("no points to compute a density from")
    if margin is None:
        margin = default_margin(cell, bandwidth)
    grid = grid_for_points(x, y, cell, margin)
    counts = histogram(x, y, w, grid)
    density = density_surface(x, y, w, grid, bandwidth, hist=counts)
    return grid, density, density_levels(density, counts, percentages)
