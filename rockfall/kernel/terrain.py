"""Bilinear terrain on a north-up grid, heights at cell centres."""
from numba import njit


@njit(cache=True)
def surface(dem, nodata, x_min, y_max, cw, ch, x, y):
    """Height and gradient of the bilinear patch at (x, y).

    Returns (h, dh/dx, dh/dy, ok): ok = 1 on data, 0 outside the domain spanned by the cell
    centres, -1 on a patch with a nodata corner.
    """
    rows, cols = dem.shape
    u = (x - x_min) / cw - 0.5
    v = (y_max - y) / ch - 0.5
    if not (u >= 0.0 and v >= 0.0 and u <= cols - 1.0 and v <= rows - 1.0):
        return 0.0, 0.0, 0.0, 0
    j = int(u)
    i = int(v)
    if j > cols - 2:
        j = cols - 2
    if i > rows - 2:
        i = rows - 2
    if nodata[i, j] or nodata[i, j + 1] or nodata[i + 1, j] or nodata[i + 1, j + 1]:
        return 0.0, 0.0, 0.0, -1
    fu = u - j
    fv = v - i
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
def cell_index(x_min, y_max, cw, ch, rows, cols, x, y):
    """Flat index of the cell holding (x, y), clipped to the grid."""
    j = int((x - x_min) / cw)
    i = int((y_max - y) / ch)
    if j < 0:
        j = 0
    elif j >= cols:
        j = cols - 1
    if i < 0:
        i = 0
    elif i >= rows:
        i = rows - 1
    return i * cols + j
