"""Accumulating the per-block cell records into the rasters, exactly and in block order.

Every summary merges exactly, whatever the chunking or the number of workers: counts are
integers, sums are fixed-point int64, maxima are maxima, and the high percentile comes from
per-cell histograms with fixed logarithmic bins. Histograms exist only for cells that were
passed (a row table indexed through `hist_row`), so memory grows with the area reached, not
with the DEM.
"""
import math

import numpy as np
from numba import njit

# state vector slots
ST_PIECE_STAMP = 0   # last piece stamp issued
ST_ROOT_STAMP = 1    # last root stamp issued
ST_HIST_ROWS = 2     # histogram rows in use


@njit(cache=True)
def hist_bin(value, vmin, bins_per_decade, n_bins):
    """Bin 0 holds [0, vmin); bin k >= 1 holds [vmin 10^((k-1)/bpd), vmin 10^(k/bpd));
    the last bin also takes everything above."""
    if value < vmin:
        return 0
    k = 1 + int(math.floor(math.log10(value / vmin) * bins_per_decade))
    if k >= n_bins:
        k = n_bins - 1
    return k


@njit(cache=True)
def merge_records(todo, c_off, counts, rec_cell, rec_piece, rec_e, rec_h,
                  passage, reach, e_max, e_sum, h_max, h_sum, hist_row, e_hist, h_hist,
                  piece_stamp, root_stamp, tmp_e, tmp_h, uniq, state,
                  e_quantum, h_quantum, e_min, h_min, bins_per_decade):
    """Add the records of the blocks in `todo` (in that order) to the rasters.

    Each piece counts once per cell (its largest energy and height in the cell); each
    released block counts once per cell in `reach`. Returns False when the histogram table
    is full (the caller grows it and calls again with the blocks not yet merged)."""
    n_e_bins = e_hist.shape[1]
    n_h_bins = h_hist.shape[1]
    for q in range(todo.size):
        r = todo[q]
        start = c_off[r]
        n = counts[r, 1]
        # the worst case for this block: every record a new histogram row
        if state[ST_HIST_ROWS] + n > e_hist.shape[0]:
            return q
        state[ST_ROOT_STAMP] += 1
        rstamp = state[ST_ROOT_STAMP]
        k = 0
        while k < n:
            # one piece's run of records
            piece = rec_piece[start + k]
            state[ST_PIECE_STAMP] += 1
            pstamp = state[ST_PIECE_STAMP]
            n_uniq = 0
            while k < n and rec_piece[start + k] == piece:
                cell = rec_cell[start + k]
                e = rec_e[start + k]
                hh = rec_h[start + k]
                if piece_stamp[cell] != pstamp:
                    piece_stamp[cell] = pstamp
                    tmp_e[cell] = e
                    tmp_h[cell] = hh
                    uniq[n_uniq] = cell
                    n_uniq += 1
                else:
                    if e > tmp_e[cell]:
                        tmp_e[cell] = e
                    if hh > tmp_h[cell]:
                        tmp_h[cell] = hh
                k += 1
            for u in range(n_uniq):
                cell = uniq[u]
                e = tmp_e[cell]
                hh = tmp_h[cell]
                passage[cell] += 1
                if root_stamp[cell] != rstamp:
                    root_stamp[cell] = rstamp
                    reach[cell] += 1
                if e > e_max[cell]:
                    e_max[cell] = e
                if hh > h_max[cell]:
                    h_max[cell] = hh
                e_sum[cell] += np.int64(round(e / e_quantum))
                h_sum[cell] += np.int64(round(hh / h_quantum))
                row = hist_row[cell]
                if row < 0:
                    row = state[ST_HIST_ROWS]
                    hist_row[cell] = row
                    state[ST_HIST_ROWS] += 1
                e_hist[row, hist_bin(e, e_min, bins_per_decade, n_e_bins)] += 1
                h_hist[row, hist_bin(hh, h_min, bins_per_decade, n_h_bins)] += 1
    return todo.size


@njit(cache=True)
def percentile_from_hist(hist_row, hist, vmax, vmin, bins_per_decade, pct, out):
    """The pct-th percentile per cell from its histogram, interpolated inside the bin
    (linearly in bin 0, logarithmically above), never above the cell's maximum."""
    n_bins = hist.shape[1]
    for cell in range(hist_row.size):
        row = hist_row[cell]
        if row < 0:
            out[cell] = 0.0
            continue
        total = 0
        for b in range(n_bins):
            total += hist[row, b]
        target = pct / 100.0 * total
        cum = 0.0
        value = vmax[cell]
        for b in range(n_bins):
            c = hist[row, b]
            if c > 0 and cum + c >= target:
                frac = (target - cum) / c
                if b == 0:
                    value = vmin * frac
                elif b == n_bins - 1:
                    value = vmax[cell]
                else:
                    lo = vmin * 10.0 ** ((b - 1) / bins_per_decade)
                    value = lo * 10.0 ** (frac / bins_per_decade)
                break
            cum += c
        if value > vmax[cell]:
            value = vmax[cell]
        out[cell] = value
