"""The terrain: a north-up DEM grid with bilinear heights and the normal of the same patch.

Heights are given at cell centres. Between four neighbouring centres the surface is the
bilinear patch through them; its normal is the normalised (-dz/dx, -dz/dy, 1). The usable
domain is the rectangle spanned by the outermost cell centres (half a cell inside the raster
edge); a block that leaves it, or enters a patch with a nodata corner, ends.

Nodata comes in two kinds, told apart here once for the whole grid (``nodata_codes``): the
DEM's outline (nodata cells connected to the raster border through nodata, 8-neighbours: the
area outside an irregular DEM) and holes inside it (every other nodata cell: gaps in the data).
A piece that reaches the outline ends with status `left_dem`, one that reaches a hole with
status `nodata`.
"""
import math

import numpy as np

#: Values of Terrain.nodata (the kernels' nodata array): data, the DEM's outline, a hole.
DATA = 0
NODATA_OUTLINE = 1
NODATA_HOLE = 2


def nodata_codes(mask):
    """uint8 codes of a nodata mask: 0 data, 1 nodata connected to the raster border through
    nodata (8-neighbours: the DEM's outline), 2 nodata inside the DEM (a hole)."""
    mask = np.asarray(mask, dtype=bool)
    codes = mask.astype(np.uint8)
    if not mask.any():
        return codes
    from scipy import ndimage
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), bool))
    if n == 0:
        return codes
    border = np.unique(np.concatenate((labels[0], labels[-1], labels[:, 0], labels[:, -1])))
    outline = np.zeros(n + 1, bool)
    outline[border] = True
    codes[mask & ~outline[labels]] = NODATA_HOLE
    return codes


class Terrain:
    """A DEM on a north-up grid.

    Parameters
    ----------
    dem : 2-D array (rows, cols), heights in m; row 0 is the northern (top) row.
    x_min, y_max : float, the grid's west and north edges (m, projected CRS).
    cell_w, cell_h : float, cell width and height (m, positive).
    nodata_mask : optional 2-D bool array, True where the DEM has no data (or the uint8
        codes of nodata_codes, for a window: see below).
    window : optional (row0, col0, x_origin, y_origin): this array is the window starting at
        row0, col0 of a larger grid whose west and north edges are x_origin, y_origin. The
        kernel then computes positions relative to the larger grid's origin, exactly as a
        run on the whole grid does (used by distributed runs on windows of a large DEM).
        A window cannot tell the DEM's outline from a hole: its nodata_mask cells equal to 2
        (NODATA_HOLE, from nodata_codes of the whole grid) are holes, every other nodata
        cell is outline. Without a window the codes are computed here.
    """

    def __init__(self, dem, x_min, y_max, cell_w, cell_h, nodata_mask=None, window=None):
        dem = np.asarray(dem, dtype=np.float64)
        if dem.ndim != 2:
            raise ValueError(f"DEM: expected a 2-D array, got {dem.ndim} dimensions")
        if dem.shape[0] < 2 or dem.shape[1] < 2:
            raise ValueError(f"DEM: needs at least 2 x 2 cells, got "
                             f"{dem.shape[0]} x {dem.shape[1]}")
        for name, value in (("cell width", cell_w), ("cell height", cell_h)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"DEM: {name} must be a positive number of metres, got {value}")
        if nodata_mask is None:
            nodata_mask = np.zeros(dem.shape, dtype=bool)
        given = np.asarray(nodata_mask)
        if given.shape != dem.shape:
            raise ValueError("DEM: the nodata mask does not have the DEM's shape")
        nodata_mask = given.astype(bool) | ~np.isfinite(dem)
        if nodata_mask.all():
            raise ValueError("DEM: every cell is nodata; there is no terrain to simulate on")
        self.dem = np.ascontiguousarray(np.where(nodata_mask, 0.0, dem))
        if window is None:
            codes = nodata_codes(nodata_mask)
        else:
            codes = nodata_mask.astype(np.uint8)
            if given.dtype != bool:
                codes[given == NODATA_HOLE] = NODATA_HOLE
        self.nodata = np.ascontiguousarray(codes)
        self.x_min = float(x_min)
        self.y_max = float(y_max)
        self.cell_w = float(cell_w)
        self.cell_h = float(cell_h)
        if window is None:
            window = (0, 0, self.x_min, self.y_max)
        self.row0, self.col0 = int(window[0]), int(window[1])
        self.x_origin, self.y_origin = float(window[2]), float(window[3])

    def holes(self, limit=5):
        """The nodata holes inside the DEM (nodata cells not connected to its border through
        nodata; see nodata_codes), for a report before a run: a dict with ``cells`` (count),
        ``share`` (of the DEM's cells), ``patches`` (connected groups, 8-neighbours), ``bbox``
        (x_min, y_min, x_max, y_max of the holes' cells, m) and ``centres`` (up to ``limit``
        cell centres (x, y), one per patch, largest patch first); None without holes."""
        hole = self.nodata == NODATA_HOLE
        count = int(hole.sum())
        if not count:
            return None
        from scipy import ndimage
        labels, n = ndimage.label(hole, structure=np.ones((3, 3), bool))
        sizes = np.bincount(labels.ravel())[1:]
        rows, cols = np.nonzero(hole)
        x0, y0 = self.x_min, self.y_max
        centres = []
        for lab in np.argsort(-sizes, kind="stable")[:limit] + 1:
            r, c = np.argwhere(labels == lab)[0]
            centres.append((x0 + (c + 0.5) * self.cell_w, y0 - (r + 0.5) * self.cell_h))
        return {"cells": count, "share": count / float(hole.size), "patches": int(n),
                "bbox": (x0 + cols.min() * self.cell_w, y0 - (rows.max() + 1) * self.cell_h,
                         x0 + (cols.max() + 1) * self.cell_w, y0 - rows.min() * self.cell_h),
                "centres": centres}

    def kernel_geometry(self):
        """The geometry vector of the kernels: origin of the whole grid, cell size, offset."""
        return np.array([self.x_origin, self.y_origin, self.cell_w, self.cell_h,
                         float(self.row0), float(self.col0)])

    @classmethod
    def from_geotransform(cls, dem, geotransform, nodata_mask=None):
        """Build from a GDAL geotransform; only north-up grids (no rotation) are accepted."""
        x0, cw, rx, y0, ry, ch = (float(v) for v in geotransform)
        if rx != 0.0 or ry != 0.0:
            raise ValueError("DEM: the grid is rotated (geotransform terms 2 and 4 are not 0); "
                             "warp it to a north-up grid first (e.g. gdalwarp)")
        if ch >= 0:
            raise ValueError("DEM: the grid is not north-up (positive cell height in the "
                             "geotransform); warp it to a north-up grid first (e.g. gdalwarp)")
        return cls(dem, x0, y0, cw, -ch, nodata_mask)

    @property
    def shape(self):
        return self.dem.shape

    @property
    def rows(self):
        return self.dem.shape[0]

    @property
    def cols(self):
        return self.dem.shape[1]

    @property
    def geotransform(self):
        return (self.x_min, self.cell_w, 0.0, self.y_max, 0.0, -self.cell_h)

    def extent(self):
        """(x_min, y_min, x_max, y_max) of the raster."""
        return (self.x_min, self.y_max - self.rows * self.cell_h,
                self.x_min + self.cols * self.cell_w, self.y_max)

    def cell_of(self, x, y):
        """Row and column index of the cell holding (x, y) (arrays), -1 outside the raster."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        col = np.floor((x - self.x_min) / self.cell_w).astype(np.int64)
        row = np.floor((self.y_max - y) / self.cell_h).astype(np.int64)
        outside = (col < 0) | (col >= self.cols) | (row < 0) | (row >= self.rows)
        return np.where(outside, -1, row), np.where(outside, -1, col)

    def height(self, x, y):
        """Bilinear height at (x, y) (scalars or arrays); NaN outside the domain or on nodata."""
        from .kernel.terrain import surface_many
        x = np.atleast_1d(np.asarray(x, dtype=np.float64))
        y = np.atleast_1d(np.asarray(y, dtype=np.float64))
        out = np.empty((x.size, 4))
        g = self.kernel_geometry()
        surface_many(self.dem, self.nodata, g[0], g[1], g[2], g[3], self.row0, self.col0,
                     np.ascontiguousarray(x.ravel()), np.ascontiguousarray(y.ravel()), out)
        h = np.where(out[:, 3] > 0, out[:, 0], np.nan)
        return h.reshape(x.shape) if h.size > 1 else float(h[0])

    def normal(self, x, y):
        """Unit normal (nx, ny, nz) of the bilinear patch at (x, y); NaN outside."""
        from .kernel.terrain import surface, unit_normal
        g = self.kernel_geometry()
        h, gx, gy, ok = surface(self.dem, self.nodata, g[0], g[1], g[2], g[3], self.row0,
                                self.col0, float(x), float(y))
        if ok <= 0:
            return (math.nan, math.nan, math.nan)
        return tuple(unit_normal(gx, gy))

    def inside(self, x, y):
        """True where (x, y) lies in the usable domain on data."""
        h = self.height(x, y)
        return np.isfinite(h)
