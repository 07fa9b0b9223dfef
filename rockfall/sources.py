"""Release points from a grid of source cells (numpy only; rockgis:sourceareas reads the DEM,
computes the slope with GDAL and rasterizes the masks).

* :func:`thin_to_spacing` - one point per SPACING x SPACING block of the grid, the steepest
  source cell of the block, then a greedy pass (steepest first) dropping any point closer than
  SPACING to one kept already: no two points closer than the spacing, the same points for the
  same grid (ties go to the first cell in row-major order). Its two passes,
  :func:`block_candidates` (per strip of whole blocks) and :func:`spaced_points` (on the
  candidates of all strips), serve grids read strip by strip.
* :func:`source_summary` - the area of the source cells and the number of points.
"""

import math

import numpy as np


def block_cells(spacing, cell_w, cell_h):
    """(rows, cols) of grid cells per thinning block: at least the spacing, at least 1."""
    if not spacing > 0.0:
        raise ValueError("spacing must be > 0, got {!r}".format(spacing))
    return (max(1, int(math.ceil(spacing / cell_h - 1e-9))),
            max(1, int(math.ceil(spacing / cell_w - 1e-9))))


def thin_to_spacing(source, slope, cell_w, cell_h, spacing):
    """Row and column indices (two int arrays) of the cells kept as release points.

    ``source``: bool array, True on the source cells; ``slope``: array of the same shape (any
    value off the source cells); ``cell_w``, ``cell_h``: cell size (m); ``spacing``: the least
    distance (m) between two points. Each block of block_cells() cells holds at most one
    point, its steepest source cell; the candidates are then taken steepest first and one
    closer than ``spacing`` to a point kept already is dropped. The points are returned in
    row-major order. (block_candidates on strips of whole blocks, then spaced_points, give
    the same points without the whole grid in memory.)
    """
    source = np.asarray(source, dtype=bool)
    slope = np.asarray(slope, dtype=np.float64)
    if source.shape != slope.shape or source.ndim != 2:
        raise ValueError("source and slope must be 2-D arrays of one shape")
    br, bc = block_cells(spacing, cell_w, cell_h)
    rows, cols, s = block_candidates(source, slope, 0, br, bc)
    keep = spaced_points(rows, cols, s, source.shape, cell_w, cell_h, spacing)
    return rows[keep], cols[keep]


def block_candidates(source, slope, row0, br, bc):
    """(rows, cols, slopes) of the steepest source cell of every thinning block of a strip of
    the grid: ``source`` and ``slope`` hold grid rows row0, row0 + 1, ... (all columns), and
    row0 is a multiple of ``br`` (blocks of br x bc cells, block_cells), so no block straddles
    two strips. Ties go to the first cell in row-major order. Rows are of the whole grid."""
    source = np.asarray(source, dtype=bool)
    rows, cols = np.nonzero(source)
    if rows.size == 0:
        return (np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0))
    s = np.asarray(slope, dtype=np.float64)[rows, cols]
    rows = rows.astype(np.int64) + int(row0)
    cols = cols.astype(np.int64)
    n_cols = source.shape[1]
    block = (rows // br) * ((n_cols + bc - 1) // bc) + cols // bc
    # steepest first, then the first cell (row-major) of equal slopes: a stable order
    order = np.lexsort((rows * n_cols + cols, -s, block))
    first = np.ones(order.size, dtype=bool)
    first[1:] = block[order][1:] != block[order][:-1]
    cand = order[first]
    return rows[cand], cols[cand], s[cand]


def spaced_points(rows, cols, slopes, shape, cell_w, cell_h, spacing):
    """Indices into the candidates (block_candidates of every strip, concatenated) kept so
    that no two points are closer than ``spacing``: steepest first (then row-major), a
    candidate within ``spacing`` of one kept already is dropped. In row-major order."""
    rows = np.asarray(rows, np.int64)
    cols = np.asarray(cols, np.int64)
    s = np.asarray(slopes, np.float64)
    if rows.size == 0:
        return np.empty(0, np.int64)
    br, bc = block_cells(spacing, cell_w, cell_h)
    n_cols = int(shape[1])
    # greedy minimum distance, steepest candidate first; a point within ``spacing`` of
    # another lies in one of the 3 x 3 neighbouring blocks (a block is at least ``spacing``)
    cand = np.lexsort((rows * n_cols + cols, -s))
    n_brow = (int(shape[0]) + br - 1) // br
    n_bcol = (n_cols + bc - 1) // bc
    kept_x = np.full((n_brow + 2, n_bcol + 2), np.nan)
    kept_y = np.full((n_brow + 2, n_bcol + 2), np.nan)
    xs = (cols + 0.5) * cell_w
    ys = (rows + 0.5) * cell_h
    keep = []
    limit = spacing * spacing * (1.0 - 1e-12)
    for i in cand.tolist():
        r, c = rows[i] // br + 1, cols[i] // bc + 1
        dx = kept_x[r - 1:r + 2, c - 1:c + 2] - xs[i]
        dy = kept_y[r - 1:r + 2, c - 1:c + 2] - ys[i]
        d2 = dx * dx + dy * dy
        if np.any(d2[np.isfinite(d2)] < limit):
            continue
        kept_x[r, c] = xs[i]
        kept_y[r, c] = ys[i]
        keep.append(i)
    return np.asarray(sorted(keep, key=lambda i: (rows[i], cols[i])), dtype=np.int64)


def source_summary(source, cell_w, cell_h, n_points):
    """{"cells", "area_m2", "n_points"} of a bool grid of source cells."""
    cells = int(np.count_nonzero(source))
    return {"cells": cells, "area_m2": float(cells * cell_w * cell_h),
            "n_points": int(n_points)}
