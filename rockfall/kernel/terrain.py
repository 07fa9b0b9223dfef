"""Bilinear terrain on a north-up grid, heights at cell centres."""
import math

from numba import njit


@njit(cache=True)
def surface(dem, nodata, x0, y0, cw, ch, r0, c0, x, y):
    """Height and gradient of the bilinear patch at (x, y).

    (x0, y0) is the origin of the whole grid and (r0, c0) the first row and column of the
    window `dem` holds: positions are always taken relative to the whole grid's origin, so a
    window computes bit for bit what the whole grid computes (a distributed run with windows
    equals the local run).
    Returns (h, dh/dx, dh/dy, ok): ok = 1 on data, 0 outside the domain spanned by the cell
    centres, -1 on a patch with a nodata corner of the DEM's outline, -2 on a patch with a
    corner in a hole inside the DEM (nodata code 2, rockfall.terrain.nodata_codes).
    """
    rows, cols = dem.shape
    u = (x - x0) / cw - 0.5
    v = (y0 - y) / ch - 0.5
    if not (u >= c0 and v >= r0 and u <= c0 + cols - 1.0 and v <= r0 + rows - 1.0):
        return 0.0, 0.0, 0.0, 0
    jg = int(u)
    ig = int(v)
    fu = u - jg
    fv = v - ig
    j = jg - c0
    i = ig - r0
    if j > cols - 2:
        j = cols - 2
        fu = u - (c0 + j)
    if i > rows - 2:
        i = rows - 2
        fv = v - (r0 + i)
    if nodata[i, j] or nodata[i, j + 1] or nodata[i + 1, j] or nodata[i + 1, j + 1]:
        # a point on the western or northern edge of this patch lies on its neighbour's
        # too: on the terrain if that patch is on data (the contact phase ends steps on
        # patch edges, and the edge's height is the same from either side)
        if fu == 0.0 and j > 0 and not (nodata[i, j - 1] or nodata[i + 1, j - 1]
                                        or nodata[i, j] or nodata[i + 1, j]):
            j -= 1
            fu = 1.0
        elif fv == 0.0 and i > 0 and not (nodata[i - 1, j] or nodata[i - 1, j + 1]
                                          or nodata[i, j] or nodata[i, j + 1]):
            i -= 1
            fv = 1.0
        elif (fu == 0.0 and fv == 0.0 and i > 0 and j > 0 and not nodata[i, j]
              and not (nodata[i - 1, j - 1] or nodata[i - 1, j] or nodata[i, j - 1])):
            i -= 1
            j -= 1
            fu = 1.0
            fv = 1.0
    if nodata[i, j] or nodata[i, j + 1] or nodata[i + 1, j] or nodata[i + 1, j + 1]:
        if (nodata[i, j] == 2 or nodata[i, j + 1] == 2 or nodata[i + 1, j] == 2
                or nodata[i + 1, j + 1] == 2):
            return 0.0, 0.0, 0.0, -2
        return 0.0, 0.0, 0.0, -1
    z00 = dem[i, j]
    z01 = dem[i, j + 1]
    z10 = dem[i + 1, j]
    z11 = dem[i + 1, j + 1]
    h = (z00 * (1.0 - fu) * (1.0 - fv) + z01 * fu * (1.0 - fv)
         + z10 * (1.0 - fu) * fv + z11 * fu * fv)
    dhdu = (z01 - z00) * (1.0 - fv) + (z11 - z10) * fv
    dhdv = (z10 - z00) * (1.0 - fu) + (z11 - z01) * fu
    # v grows southwards (y decreases), hence the minus sign on dh/dy.
    return h, dhdu / cw, -dhdv / ch, 1


@njit(cache=True)
def unit_normal(gx, gy):
    """The upward unit normal (nx, ny, nz) of a surface with gradient (dh/dx, dh/dy): the one
    formula the kernel, its contact phase and Terrain.normal use."""
    nrm = math.sqrt(gx * gx + gy * gy + 1.0)
    return -gx / nrm, -gy / nrm, 1.0 / nrm


@njit(cache=True)
def cell_index(x0, y0, cw, ch, r0, c0, rows, cols, x, y):
    """Flat index (in the window) of the cell holding (x, y), clipped to the window."""
    j = int((x - x0) / cw) - c0
    i = int((y0 - y) / ch) - r0
    if j < 0:
        j = 0
    elif j >= cols:
        j = cols - 1
    if i < 0:
        i = 0
    elif i >= rows:
        i = rows - 1
    return i * cols + j


@njit(cache=True)
def surface_many(dem, nodata, x0, y0, cw, ch, r0, c0, xs, ys, out):
    """surface() at every point (xs[k], ys[k]): out[k] = (h, dh/dx, dh/dy, ok)."""
    for k in range(xs.size):
        h, gx, gy, ok = surface(dem, nodata, x0, y0, cw, ch, r0, c0, xs[k], ys[k])
        out[k, 0] = h
        out[k, 1] = gx
        out[k, 2] = gy
        out[k, 3] = ok
