"""Accumulating the per-block cell records into the rasters, exactly and in block order.

Every summary merges exactly, whatever the chunking or the number of workers: counts are
integers, sums are fixed-point int64, maxima are maxima, and the high percentile comes from
per-cell histograms with fixed logarithmic bins. Histograms exist only for cells that were
passed (a row table indexed through `hist_row`), so memory grows with the area reached, not
with the DEM.
"""

import numpy as np
from numba import njit, prange

# state vector slots
ST_PIECE_STAMP = 0   # last piece stamp issued
ST_ROOT_STAMP = 1    # last root stamp issued
ST_HIST_ROWS = 2     # histogram rows in use


# Bins: three an octave, edges vmin 2^(k/3). With vmin a power of two (config), the bin of a
# value follows from its IEEE exponent and the top of its mantissa: no logarithm, no
# division in the merge loop. Mantissa (52 bits) thresholds of 2^(1/3) and 2^(2/3):
_M1 = np.int64(int((2.0 ** (1.0 / 3.0) - 1.0) * 2 ** 52))
_M2 = np.int64(int((2.0 ** (2.0 / 3.0) - 1.0) * 2 ** 52))
_MANT = np.int64((1 << 52) - 1)


@njit(cache=True)
def hist_bin(value, vmin_exp, n_bins, f_buf, i_view):
    """Bin 0 holds [0, 2^vmin_exp); bin k >= 1 holds [vmin 2^((k-1)/3), vmin 2^(k/3)); the
    last bin also takes everything above. f_buf / i_view: a float64 scratch cell and its
    int64 view (the float's bits)."""
    f_buf[0] = value
    bits = i_view[0]
    e = ((bits >> 52) & 2047) - 1023  # value = 1.m 2^e
    if value <= 0.0 or e < vmin_exp:
        return 0
    m = bits & _MANT
    k = 1 + 3 * (e - vmin_exp)
    if m >= _M2:
        k += 2
    elif m >= _M1:
        k += 1
    if k >= n_bins:
        k = n_bins - 1
    return k


@njit(cache=True)
def merge_records(todo, c_off, counts, rec_cell, rec_piece, rec_e, rec_h,
                  passage, reach, e_max, e_sum, h_max, h_sum, hist_row, e_hist, h_hist,
                  piece_stamp, root_stamp, tmp_e, tmp_h, uniq, state,
                  e_quantum, h_quantum, e_min, h_min, owner=0, n_owners=1, band=1, cols=1):
    """Add the records of the blocks in `todo` (in that order) to the rasters, for the cells
    this owner has: bands of `band` grid rows dealt out in turn to `n_owners` owners, so that
    owners never write the same cell (see merge_parallel).

    Each piece counts once per cell (its largest energy and height in the cell); each
    released block counts once per cell in `reach`. Returns how many blocks of `todo` were
    merged: fewer when this owner's histogram table is full (the caller grows it and calls
    again with the blocks not yet merged)."""
    n_e_bins = e_hist.shape[1]
    n_h_bins = h_hist.shape[1]
    inv_eq = 1.0 / e_quantum
    inv_hq = 1.0 / h_quantum
    f_buf = np.empty(1)
    i_view = f_buf.view(np.int64)
    e_exp = int(np.round(np.log2(e_min)))
    h_exp = int(np.round(np.log2(h_min)))
    for q in range(todo.size):
        r = todo[q]
        start = c_off[r]
        n = counts[r, 1]
        # the worst case for this block: every record a new histogram row, but never more
        # rows than cells (else a block with more records than the grid has cells, many
        # pieces over a small grid or window, would be refused forever)
        worst = min(n, hist_row.size - state[ST_HIST_ROWS])
        if state[ST_HIST_ROWS] + worst > e_hist.shape[0]:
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
                if n_owners > 1 and ((cell // cols) // band) % n_owners != owner:
                    k += 1
                    continue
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
                # fixed point (values are >= 0): exact, order-independent sums
                e_sum[cell] += np.int64(e * inv_eq + 0.5)
                h_sum[cell] += np.int64(hh * inv_hq + 0.5)
                row = hist_row[cell]
                if row < 0:
                    row = state[ST_HIST_ROWS]
                    hist_row[cell] = row
                    state[ST_HIST_ROWS] += 1
                e_hist[row, hist_bin(e, e_exp, n_e_bins, f_buf, i_view)] += 1
                h_hist[row, hist_bin(hh, h_exp, n_h_bins, f_buf, i_view)] += 1
    return todo.size


@njit(cache=True)
def bin_floors(vmin, n_bins):
    """The lower edges of the histogram bins 1 .. n_bins - 1 (vmin: the upper edge of bin 0),
    as _percentile interpolates from them."""
    lo = np.zeros(n_bins)
    for b in range(1, n_bins):
        lo[b] = vmin * 2.0 ** ((b - 1) / 3.0)
    return lo


@njit(cache=True)
def _percentile(h, first, vmax, vmin, floors, pct):
    """The pct-th percentile of the histogram h (zero below bin `first`), interpolated
    inside the bin (linearly in bin 0, logarithmically above), never above vmax, the largest
    value: resolution one bin, a ratio of 2^(1/3) = 1.26. vmin: the upper edge of bin 0,
    floors: bin_floors(vmin, h.size)."""
    n_bins = h.size
    total = 0
    for b in range(first, n_bins):
        total += h[b]
    target = pct / 100.0 * total
    # the first bin where the running count reaches target; counts are integers (exact in
    # float64 too), so the count reaches target where it reaches ceil(target). Eight bins at
    # a time while their sum leaves the count below that.
    need = np.int64(np.ceil(target))
    cum = 0
    start = first
    while start + 8 <= n_bins:
        s = 0
        for b in range(start, start + 8):
            s += h[b]
        if cum + s >= need:
            break
        cum += s
        start += 8
    value = vmax
    for b in range(start, n_bins):
        c = h[b]
        if c > 0 and cum + c >= need:
            frac = (target - cum) / c
            if b == 0:
                value = vmin * frac
            elif b == n_bins - 1:
                value = vmax
            else:
                value = floors[b] * 2.0 ** (frac / 3.0)
            break
        cum += c
    if value > vmax:
        value = vmax
    return value


@njit(parallel=True, nogil=True, cache=True)
def percentile_from_hist(passed, hist_rows, hist, vmax, vmin, pct, out):
    """The pct-th percentile (see _percentile) of the cells `passed`, whose histograms are
    hist[hist_rows] and largest values vmax[passed], into out[passed]."""
    floors = bin_floors(vmin, hist.shape[1])
    for i in prange(passed.size):
        out[passed[i]] = _percentile(hist[hist_rows[i]], 0, vmax[passed[i]], vmin, floors, pct)


@njit(parallel=True, nogil=True, cache=True)
def merge_parallel(todo, first, c_off, counts, rec_cell, rec_piece, rec_e, rec_h,
                   passage, reach, e_max, e_sum, h_max, h_sum, hist_row, e_hist, h_hist,
                   piece_stamp, root_stamp, tmp_e, tmp_h, uniq, state,
                   e_quantum, h_quantum, e_min, h_min, band, cols):
    """merge_records in parallel: owner t (one per thread) takes the cells of every t-th
    band of grid rows, with its own histogram table e_hist[t], h_hist[t], scratch uniq[t]
    and state[t]. first[t]: blocks of `todo` owner t has merged so far (updated); the
    caller grows the tables of all owners and calls again until every owner is done.
    Which owner adds a value changes nothing in the result (integer counts, fixed-point
    sums, maxima, histograms)."""
    n_owners = state.shape[0]
    for t in prange(n_owners):
        if first[t] < todo.size:
            first[t] += merge_records(todo[first[t]:], c_off, counts, rec_cell, rec_piece,
                                      rec_e, rec_h, passage, reach, e_max, e_sum, h_max,
                                      h_sum, hist_row, e_hist[t], h_hist[t], piece_stamp,
                                      root_stamp, tmp_e, tmp_h, uniq[t], state[t],
                                      e_quantum, h_quantum, e_min, h_min, t, n_owners,
                                      band, cols)
