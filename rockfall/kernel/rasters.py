"""Accumulating the per-block cell records into the rasters, exactly and in block order.

Every summary merges exactly, whatever the chunking or the number of workers: counts are
integers, sums are fixed-point int64, maxima are maxima, and the high percentile comes from
per-cell histograms with fixed logarithmic bins. Only cells that were passed have merge
state (a record in a row table, found through `cell_row`), so memory grows with the area
reached, not with the DEM.

The merge is bound by memory: the records of a chunk cross the whole area reached, and each
updates its cell's summaries and two histogram counters. Hence:

* everything the merge keeps of a cell is one 192-byte record (CELL_RECORD, three cache
  lines): its summaries, and its two histograms as windows of 64 8-bit counters (a factor
  2^21 in value; the height histogram fits whole). What a window cannot hold, a bin outside
  it or the carries of its counters, goes to a full int32 overflow row, which few cells
  need. The full histograms are put together once, at the end (summaries);
* a piece's records are merged in one pass: when the piece comes back to a cell with a larger
  value, its earlier contribution (fixed-point sum, histogram bin) is taken back and the new
  one added, exactly (integers);
* the records are merged band by band of grid rows (the bands an owner thread has, see
  merge_parallel), so that the cell records in use stay in the cache. The records are not
  moved: a scan cuts them into segments (consecutive records of one piece in one band),
  which are merged in band order, each band's in record order;
* the cell records and the records a few steps ahead are prefetched.

RasterAccumulator holds the state of a run and drives the kernels.
"""

import numpy as np
from llvmlite import ir
from numba import njit, prange, types
from numba.core import cgutils
from numba.extending import intrinsic, overload

#: Counters of a histogram window (8 bits each).
WINDOW = 64

#: What the merge keeps of a passed cell: 192 bytes, three cache lines once aligned.
CELL_RECORD = np.dtype([
    ("stamp", np.int64),      # stamp of the last run of records (one piece's) in the cell
    ("run_e", np.float32),    # that run's largest energy and height in the cell
    ("run_h", np.float32),
    ("passage", np.int32),    # pieces (runs) that passed the cell
    ("reach", np.int32),      # released blocks that reached it
    ("e_max", np.float32),
    ("h_max", np.float32),
    ("e_sum", np.int64),      # fixed point, one term per run: int64(max / quantum + 0.5)
    ("h_sum", np.int64),
    ("over", np.int32),       # the cell's overflow row, -1: none
    ("e_lo", np.int16),       # first bin of each window
    ("h_lo", np.int16),
    ("e_bin", np.int16),      # the bins of run_e and run_h
    ("h_bin", np.int16),
    ("spare", np.int32),
    ("e_win", np.uint8, (WINDOW,)),   # counts of bins e_lo .. e_lo + WINDOW - 1, modulo 256
    ("h_win", np.uint8, (WINDOW,))], align=True)
assert CELL_RECORD.itemsize == 192

# state vector slots (one vector per owner)
ST_STAMP = 0      # stamps of this call start here (stamps grow through the run)
ST_ROWS = 1       # cell records in use
ST_OVER = 2       # overflow rows in use
ST_RESUME = 3     # segments of the current call already merged (0: a new call)
ST_NEED = 4       # when a call returns early: the cell records / overflow rows it needs
N_STATE = 5

#: merge_records' answers
DONE = -1
NEED_ROWS = 1
NEED_OVER = 2

# cell_row values besides a row
_NO_ROW = -1
_PENDING = -2     # counted by the scan of this call, no row given yet

# Bins: three an octave, edges vmin 2^(k/3). With vmin a power of two (config), the bin of a
# value follows from its IEEE exponent and the top of its mantissa: no logarithm, no
# division in the merge loop. Mantissa thresholds of 2^(1/3) and 2^(2/3), for float64 (52
# bits) and for float32 (23 bits: the smallest float32 mantissa at or above the float64
# threshold, so that a float32 value has the same bin as the float64 it converts to):
_M1 = np.int64(int((2.0 ** (1.0 / 3.0) - 1.0) * 2 ** 52))
_M2 = np.int64(int((2.0 ** (2.0 / 3.0) - 1.0) * 2 ** 52))
_MANT = np.int64((1 << 52) - 1)
_M1_32 = np.int32(-(-int(_M1) // 2 ** 29))
_M2_32 = np.int32(-(-int(_M2) // 2 ** 29))
_MANT_32 = np.int32((1 << 23) - 1)

#: Records between the prefetch of a cell record and its merge, and segments between the
#: prefetch of a segment's records and its merge.
PREFETCH_RECORDS = 8
PREFETCH_SEGMENTS = 4


def _aligned_zeros(shape, dtype):
    """np.zeros(shape, dtype) starting on a cache line (numpy aligns to 16 bytes only)."""
    dtype = np.dtype(dtype)
    size = int(np.prod(shape)) * dtype.itemsize
    raw = np.zeros(size + 64, np.uint8)
    skip = -raw.ctypes.data % 64
    return raw[skip:skip + size].view(dtype).reshape(shape)


def cell_records(owners, rows):
    """Empty row tables of cell records, one per owner."""
    return _aligned_zeros((owners, rows), CELL_RECORD)


def grow_tables(table, used, rows):
    """The owners' row tables `table` (owners, rows, ...) with room for `rows` rows each;
    used[t]: rows in use in owner t's table (only those are copied)."""
    new = _aligned_zeros((table.shape[0], rows) + table.shape[2:], table.dtype)
    for t in range(table.shape[0]):
        new[t, :used[t]] = table[t, :used[t]]
    return new


def prefetch(arr, index, offset):
    """A hint that the byte `offset` bytes after arr[index] (index: a tuple of ints) will be
    written soon; no effect on any result (and nothing at all without the JIT)."""


@intrinsic
def _llvm_prefetch(typingctx, arr, index, offset):
    sig = types.void(arr, index, offset)

    def codegen(context, builder, signature, args):
        ary = context.make_array(signature.args[0])(context, builder, args[0])
        idx = cgutils.unpack_tuple(builder, args[1])
        ptr = cgutils.get_item_pointer(context, builder, signature.args[0], ary, idx)
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        ptr = builder.gep(builder.bitcast(ptr, i8p), [args[2]])
        fn = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]),
            "llvm.prefetch")
        # write, keep in all cache levels, data
        builder.call(fn, [ptr, i32(1), i32(3), i32(1)])
        return context.get_dummy_value()
    return sig, codegen


@overload(prefetch)
def _prefetch_jit(arr, index, offset):
    return lambda arr, index, offset: _llvm_prefetch(arr, index, offset)


@njit(cache=True)
def hist_bin(value, vmin_exp, n_bins, f_buf, i_view):
    """Bin 0 holds [0, 2^vmin_exp); bin k >= 1 holds [vmin 2^((k-1)/3), vmin 2^(k/3)); the
    last bin also takes everything above. f_buf / i_view: a float64 scratch cell and its
    int64 view (the float's bits). The definition: the merge uses hist_bin32."""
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
def hist_bin32(bits, vmin_exp, n_bins):
    """hist_bin of a float32 value from its bits (an int32): the same bin as hist_bin of the
    value (for vmin_exp > -127), without the float64 round trip through memory."""
    e = ((bits >> 23) & 255) - 127
    m = bits & _MANT_32
    # bits <= 0: zero or negative, but a NaN is not <= 0 (it lands in the last bin)
    if e < vmin_exp or (bits <= 0 and not (e == 128 and m != 0)):
        return 0
    k = 1 + 3 * (e - vmin_exp)
    if m >= _M2_32:
        k += 2
    elif m >= _M1_32:
        k += 1
    if k >= n_bins:
        k = n_bins - 1
    return k


@njit(cache=True)
def _scan_block(start, end, stamp0, block_stamp, rec_cell, rec_piece, cell_row, seg, n_seg,
                band_start, new_cells, n_new, owner, n_owners, band_cells):
    """Cut the records [start, end) of one slice (the records of pieces of one released
    block) into this owner's segments:
    consecutive records of one run (a piece's consecutive records) in one band. Appends
    them to seg (start, end, run stamp, block stamp, band), counts them per band in
    band_start[band + 1], and appends the owner's cells without a record yet to new_cells
    (marking them pending). Returns (n_seg, n_new).

    A run's stamp is stamp0 + the index of its first record in the slice, stamp0 the
    slice's stamp; block_stamp: the stamp of the block's first slice. Stamps are unique and
    grow in merge order (see merge_records).
    """
    k = start
    while k < end:
        # a new segment (ours or not) starts at k: its run, its band
        piece = rec_piece[k]
        stamp = stamp0 + k - start
        while k < end:
            band = rec_cell[k] // band_cells
            lo = band * band_cells
            hi = lo + band_cells
            first = k
            if band % n_owners != owner:
                # not ours: to the end of the segment
                k += 1
                while k < end and rec_piece[k] == piece and lo <= rec_cell[k] < hi:
                    k += 1
            else:
                while True:
                    cell = rec_cell[k]
                    if cell_row[cell] == _NO_ROW:
                        cell_row[cell] = _PENDING
                        new_cells[n_new] = cell
                        n_new += 1
                    k += 1
                    if k == end or rec_piece[k] != piece or not lo <= rec_cell[k] < hi:
                        break
                seg[n_seg, 0] = first
                seg[n_seg, 1] = k
                seg[n_seg, 2] = stamp
                seg[n_seg, 3] = block_stamp
                seg[n_seg, 4] = band
                band_start[band + 1] += 1
                n_seg += 1
            if k < end and rec_piece[k] != piece:
                break   # the run ends; else the band changed: same run, next band
    return n_seg, n_new


@njit(cache=True)
def _window_start(b, n_bins):
    """First bin of a window centred on bin b (inside the bins)."""
    return max(0, min(b - WINDOW // 2, n_bins - WINDOW))


@njit(cache=True)
def _count(c, win, lo, b, col, over, n_over, delta):
    """Add delta (+1 or -1) to bin b of a histogram of cell record c: window `win` from bin
    `lo`, column `col` of the overflow row. Returns the overflow rows in use."""
    j = b - lo
    if j >= 0 and j < WINDOW:
        v = win[j]
        if delta > 0:
            if v < 255:
                win[j] = v + 1
                return n_over
            win[j] = 0         # carry
            delta = 256
        else:
            if v > 0:
                win[j] = v - 1
                return n_over
            win[j] = 255       # borrow (the count is > 0: it was carried before)
            delta = -256
    if c["over"] < 0:
        c["over"] = n_over
        n_over += 1
    over[c["over"], col] += delta
    return n_over


@njit(cache=True)
def _over_needed(seg, i, n_over, n_rows):
    """Overflow rows in use after segment i at worst: each record may give its cell one,
    but there are never more than cell records."""
    return n_over + min(seg[i, 1] - seg[i, 0], n_rows - n_over)


@njit(cache=True)
def _prefetch_cell(recs, row):
    """Prefetch the three cache lines of cell record recs[row]."""
    prefetch(recs, (row,), 0)
    prefetch(recs, (row,), 64)
    prefetch(recs, (row,), 128)


@njit(cache=True)
def _merge_segments(first, order, seg, rec_cell, rec_e, rec_h, cell_row, recs, n_rows, over,
                    n_over, inv_eq, inv_hq, e_exp, h_exp, n_e, n_h):
    """Add the records of the segments seg[order[first:]] to the cell records recs (n_rows
    in use; their overflow rows in over: n_e energy bins, then n_h height bins). Stops
    before a segment for which the overflow rows might not suffice (see _over_needed).
    Returns (segments merged, overflow rows in use)."""
    e_bits = rec_e.view(np.int32)
    h_bits = rec_h.view(np.int32)
    n_seg = order.size
    if first >= n_seg:
        return n_seg, n_over
    for j in range(first, n_seg):
        i = order[j]
        if _over_needed(seg, i, n_over, n_rows) > over.shape[0]:
            return j, n_over
        stamp = seg[i, 2]
        block_stamp = seg[i, 3]
        end = seg[i, 1]
        if j + PREFETCH_SEGMENTS < n_seg:
            # the records of a segment further on: they lie elsewhere in the buffers
            i2 = order[j + PREFETCH_SEGMENTS]
            for k2 in range(seg[i2, 0], seg[i2, 1], 8):
                prefetch(rec_cell, (k2,), 0)
            for k2 in range(seg[i2, 0], seg[i2, 1], 16):
                prefetch(rec_e, (k2,), 0)
                prefetch(rec_h, (k2,), 0)
        if j + 1 < n_seg:
            # the cell records of the next segment's first records
            i2 = order[j + 1]
            for k2 in range(seg[i2, 0], min(seg[i2, 1], seg[i2, 0] + PREFETCH_RECORDS)):
                _prefetch_cell(recs, cell_row[rec_cell[k2]])
        for k in range(seg[i, 0], end):
            if k + PREFETCH_RECORDS < end:
                _prefetch_cell(recs, cell_row[rec_cell[k + PREFETCH_RECORDS]])
            c = recs[cell_row[rec_cell[k]]]
            e = rec_e[k]
            hh = rec_h[k]
            if c["stamp"] != stamp:
                # the run's first record in this cell
                if c["stamp"] < block_stamp:
                    c["reach"] += 1
                c["stamp"] = stamp
                c["run_e"] = e
                c["run_h"] = hh
                be = hist_bin32(e_bits[k], e_exp, n_e)
                bh = hist_bin32(h_bits[k], h_exp, n_h)
                c["e_bin"] = be
                c["h_bin"] = bh
                if c["passage"] == 0:
                    # the cell's first piece places the windows
                    c["e_lo"] = _window_start(be, n_e)
                    c["h_lo"] = _window_start(bh, n_h)
                c["passage"] += 1
                if e > c["e_max"]:
                    c["e_max"] = e
                if hh > c["h_max"]:
                    c["h_max"] = hh
                # fixed point (values are >= 0): exact, order-independent sums
                c["e_sum"] += np.int64(e * inv_eq + 0.5)
                c["h_sum"] += np.int64(hh * inv_hq + 0.5)
                n_over = _count(c, c["e_win"], c["e_lo"], be, be, over, n_over, 1)
                n_over = _count(c, c["h_win"], c["h_lo"], bh, n_e + bh, over, n_over, 1)
                continue
            # the run is back in the cell (rare): its value is its largest; replace the
            # earlier contribution, exactly
            if e > c["run_e"]:
                c["e_sum"] += np.int64(e * inv_eq + 0.5) - np.int64(c["run_e"] * inv_eq + 0.5)
                b_old = c["e_bin"]
                n_over = _count(c, c["e_win"], c["e_lo"], b_old, b_old, over, n_over, -1)
                be = hist_bin32(e_bits[k], e_exp, n_e)
                n_over = _count(c, c["e_win"], c["e_lo"], be, be, over, n_over, 1)
                c["run_e"] = e
                c["e_bin"] = be
                if e > c["e_max"]:
                    c["e_max"] = e
            if hh > c["run_h"]:
                c["h_sum"] += np.int64(hh * inv_hq + 0.5) - np.int64(c["run_h"] * inv_hq + 0.5)
                b_old = c["h_bin"]
                n_over = _count(c, c["h_win"], c["h_lo"], b_old, n_e + b_old, over, n_over, -1)
                bh = hist_bin32(h_bits[k], h_exp, n_h)
                n_over = _count(c, c["h_win"], c["h_lo"], bh, n_e + bh, over, n_over, 1)
                c["run_h"] = hh
                c["h_bin"] = bh
                if hh > c["h_max"]:
                    c["h_max"] = hh
    return n_seg, n_over


@njit(cache=True)
def merge_records(todo, block_start, c_off, counts, rec_cell, rec_piece, rec_e, rec_h,
                  cell_row, recs, over, state, n_e, e_quantum, h_quantum, e_min, h_min,
                  owner=0, n_owners=1, band=1, cols=1):
    """Add the records of the slices in `todo` to the rasters, for the cells this owner
    has: bands of `band` grid rows dealt out in turn to `n_owners` owners, so that owners
    never write the same cell (see merge_parallel). Slice q is [c_off[todo[q]],
    c_off[todo[q]] + counts[todo[q], 1]); block_start[q] is true where a slice is the first
    of a released block (the slices of one block follow one another in todo).

    Each run of a piece (its consecutive records) counts once per cell with its largest
    energy and height there; each released block counts once per cell in `reach`.
    cell_row: every cell's row in its owner's tables (-1: never passed). recs, over: this
    owner's cell records and overflow rows (n_e energy bins, then the height bins).
    Returns DONE, or NEED_ROWS / NEED_OVER when a table is too small, state[ST_NEED] the
    rows it needs: the caller grows it and calls again (the call goes on where it stopped).
    """
    band_cells = band * cols
    n_bands = (cell_row.size + band_cells - 1) // band_cells
    # stamps: the records of this call numbered on from state[ST_STAMP] in merge order (the
    # slices of todo in turn), so that a record's run and block have stamps above those of
    # every run and block merged before; stamp0: the current slice's, block_stamp: its block's
    stamp0 = state[ST_STAMP]
    block_stamp = stamp0
    # 1. the owner's segments, counted per band, and its cells new to the merge
    seg = np.empty((1024, 5), np.int64)
    n_seg = 0
    band_start = np.zeros(n_bands + 1, np.int64)
    new_cells = np.empty(1024, np.int64)
    n_new = 0
    for q in range(todo.size):
        r = todo[q]
        start = c_off[r]
        n = counts[r, 1]
        # room for the worst case of this block, grown here and not in _scan_block: arrays
        # reassigned inside a hot loop cost numba a reference count update per iteration
        if n_seg + n > seg.shape[0]:
            grown = np.empty((max(2 * seg.shape[0], n_seg + n), 5), np.int64)
            grown[:n_seg] = seg[:n_seg]
            seg = grown
        if n_new + n > new_cells.size:
            grown_cells = np.empty(max(2 * new_cells.size, n_new + n), np.int64)
            grown_cells[:n_new] = new_cells[:n_new]
            new_cells = grown_cells
        if block_start[q]:
            block_stamp = stamp0
        n_seg, n_new = _scan_block(start, start + n, stamp0, block_stamp, rec_cell, rec_piece,
                                   cell_row, seg, n_seg, band_start, new_cells, n_new, owner,
                                   n_owners, band_cells)
        stamp0 += n
    # 2. records for the new cells (none when the call goes on)
    rows = state[ST_ROWS]
    if rows + n_new > recs.shape[0]:
        for u in range(n_new):
            cell_row[new_cells[u]] = _NO_ROW
        state[ST_NEED] = rows + n_new
        return NEED_ROWS
    for u in range(n_new):
        cell_row[new_cells[u]] = rows + u
        recs[rows + u]["over"] = -1
    state[ST_ROWS] = rows + n_new
    # 3. the segments in band order, each band's in record order (counting sort)
    for b in range(n_bands):
        band_start[b + 1] += band_start[b]
    order = np.empty(n_seg, np.int64)
    for i in range(n_seg):
        b = seg[i, 4]
        order[band_start[b]] = i
        band_start[b] += 1
    done, n_over = _merge_segments(state[ST_RESUME], order, seg, rec_cell, rec_e, rec_h,
                                   cell_row, recs, state[ST_ROWS], over, state[ST_OVER],
                                   # float64 also without the JIT: under numpy 2 a float32
                                   # times a Python float stays float32 (NEP 50)
                                   np.float64(1.0 / e_quantum),
                                   np.float64(1.0 / h_quantum), int(np.round(np.log2(e_min))),
                                   int(np.round(np.log2(h_min))), n_e, over.shape[1] - n_e)
    state[ST_OVER] = n_over
    if done < n_seg:
        state[ST_RESUME] = done
        state[ST_NEED] = _over_needed(seg, order[done], n_over, state[ST_ROWS])
        return NEED_OVER
    state[ST_RESUME] = 0
    state[ST_STAMP] = stamp0
    return DONE


@njit(parallel=True, nogil=True, cache=True)
def merge_parallel(todo, block_start, status, c_off, counts, rec_cell, rec_piece, rec_e, rec_h,
                   cell_row, recs, over, state, n_e, e_quantum, h_quantum, e_min, h_min, band,
                   cols):
    """merge_records in parallel: owner t (one per thread) takes the cells of every t-th
    band of grid rows, with its own tables recs[t], over[t] and state[t]. status[t]:
    merge_records' answer for owner t (owners DONE are skipped, so the caller grows the
    tables and calls again until all are DONE). Which owner adds a value changes nothing
    in the result (integer counts, fixed-point sums, maxima, histograms)."""
    n_owners = state.shape[0]
    for t in prange(n_owners):
        if status[t] != DONE:
            status[t] = merge_records(todo, block_start, c_off, counts, rec_cell, rec_piece,
                                      rec_e, rec_h, cell_row, recs[t], over[t], state[t], n_e,
                                      e_quantum, h_quantum, e_min, h_min, t, n_owners, band,
                                      cols)


@njit(parallel=True, nogil=True, cache=True)
def gather_summaries(passed, cell_row, recs, over, band_cells, e_vmin, h_vmin, pct, passage,
                     reach, e_max, h_max, e_sum, h_sum, e_hist, h_hist, e_pct, h_pct):
    """The per-cell summaries from the owners' tables: passage .. h_sum over the grid (zero
    where no piece passed: left as they are), e_hist / h_hist one row per cell of `passed`
    (the cells with a record, ascending), and while each row is at hand, the pct-th
    percentiles e_pct, h_pct (as percentile_from_hist: e_vmin, h_vmin the first bins'
    upper edges). With e_hist / h_hist of no rows, the histograms are only built (in
    scratch rows) for the percentiles and not kept."""
    n_owners = recs.shape[0]
    n_e = e_hist.shape[1]
    n_h = h_hist.shape[1]
    keep = e_hist.shape[0] == passed.size and passed.size > 0
    e_floors = bin_floors(e_vmin, n_e)
    h_floors = bin_floors(h_vmin, n_h)
    block = 1024
    for q in prange((passed.size + block - 1) // block):
        e_tmp = np.empty((1, n_e), np.int32)
        h_tmp = np.empty((1, n_h), np.int32)
        for i in range(q * block, min(passed.size, (q + 1) * block)):
            e_row = e_hist[i] if keep else e_tmp[0]
            h_row = h_hist[i] if keep else h_tmp[0]
            cell = passed[i]
            t = (cell // band_cells) % n_owners
            c = recs[t, cell_row[cell]]
            passage[cell] = c["passage"]
            reach[cell] = c["reach"]
            e_max[cell] = c["e_max"]
            h_max[cell] = c["h_max"]
            e_sum[cell] = c["e_sum"]
            h_sum[cell] = c["h_sum"]
            if not keep and c["over"] < 0:
                # all of the counts are in the windows: the percentiles straight from them
                e_pct[cell] = _percentile_window(c["e_win"], c["e_lo"], n_e,
                                                 np.float64(c["e_max"]), e_vmin, e_floors, pct)
                h_pct[cell] = _percentile_window(c["h_win"], c["h_lo"], n_h,
                                                 np.float64(c["h_max"]), h_vmin, h_floors, pct)
                continue
            # below the windows, nothing unless in the overflow row
            e_first = c["e_lo"]
            h_first = c["h_lo"]
            if c["over"] >= 0:
                e_first = h_first = 0
                for b in range(n_e):
                    e_row[b] = over[t, c["over"], b]
                for b in range(n_h):
                    h_row[b] = over[t, c["over"], n_e + b]
            else:
                e_row[:] = 0
                h_row[:] = 0
            for j in range(min(WINDOW, n_e - c["e_lo"])):
                e_row[c["e_lo"] + j] += c["e_win"][j]
            for j in range(min(WINDOW, n_h - c["h_lo"])):
                h_row[c["h_lo"] + j] += c["h_win"][j]
            e_pct[cell] = _percentile(e_row, e_first, np.float64(c["e_max"]), e_vmin,
                                      e_floors, pct)
            h_pct[cell] = _percentile(h_row, h_first, np.float64(c["h_max"]), h_vmin,
                                      h_floors, pct)


@njit(cache=True)
def bin_floors(vmin, n_bins):
    """The lower edges of the histogram bins 1 .. n_bins - 1 (vmin: the upper edge of bin 0),
    as _percentile interpolates from them."""
    lo = np.zeros(n_bins)
    for b in range(1, n_bins):
        lo[b] = vmin * 2.0 ** ((b - 1) / 3.0)
    return lo


@njit(cache=True)
def _in_bin(b, frac, n_bins, vmax, vmin, floors):
    """The value a fraction frac into bin b: linear in bin 0, logarithmic above, vmax in the
    last bin (it takes everything above its lower edge)."""
    if b == 0:
        return vmin * frac
    if b == n_bins - 1:
        return vmax
    return floors[b] * 2.0 ** (frac / 3.0)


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
            value = _in_bin(b, (target - cum) / c, n_bins, vmax, vmin, floors)
            break
        cum += c
    if value > vmax:
        value = vmax
    return value


@njit(cache=True)
def _percentile_window(win, lo, n_bins, vmax, vmin, floors, pct):
    """_percentile of a histogram whose counts are all in the window win of bins lo ..
    lo + WINDOW - 1 (the same arithmetic in the same order, so the same value)."""
    n = min(WINDOW, n_bins - lo)
    total = 0
    for j in range(n):
        total += win[j]
    target = pct / 100.0 * total
    need = np.int64(np.ceil(target))
    cum = 0
    value = vmax
    for j in range(n):
        c = np.int64(win[j])
        if c > 0 and cum + c >= need:
            value = _in_bin(lo + j, (target - cum) / c, n_bins, vmax, vmin, floors)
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


class RasterAccumulator:
    """The rasters of a run while its chunks are merged (they exist once): every cell's row,
    and each owner's tables of cell records and overflow rows, grown as cells are passed.

    shape: the grid's (rows, cols). owners: merge threads, each owning every owners-th band
    of `band` grid rows. n_e, n_h: energy and height histogram bins. e_quantum, h_quantum:
    the fixed-point sums' quanta; e_min, h_min: the first histogram bins' upper edges (powers
    of two). rows_first, over_first: first sizes of the tables (they grow as needed).
    """

    def __init__(self, shape, owners, band, n_e, n_h, e_quantum, h_quantum, e_min, h_min,
                 rows_first=4096, over_first=256):
        self.rows, self.cols = int(shape[0]), int(shape[1])
        n_cells = self.rows * self.cols
        self.band, self.n_e, self.n_h = int(band), int(n_e), int(n_h)
        self.scale = (float(e_quantum), float(h_quantum), float(e_min), float(h_min))
        n_bands = -(-self.rows // self.band)
        # rows an owner can ever need: the cells of its bands
        self.max_rows = min(n_cells, -(-n_bands // owners) * self.band * self.cols)
        self.cell_row = np.full(n_cells, _NO_ROW,
                                np.int32 if self.max_rows < 2 ** 31 else np.int64)
        self.recs = cell_records(owners, min(self.max_rows, rows_first))
        self.over = np.zeros((owners, min(self.max_rows, over_first), self.n_e + self.n_h),
                             np.int32)
        self.state = np.zeros((owners, N_STATE), np.int64)
        self.state[:, ST_STAMP] = 1  # a record's stamp 0: no run yet

    def add(self, todo, c_off, counts, rec_cell, rec_piece, rec_e, rec_h, merge=None,
            block_start=None):
        """Merge the cell records of the slices `todo` (see merge_records). block_start:
        true where a slice is the first of its released block (default: every slice is a
        block of its own). merge: merge_parallel or a function that calls it (default
        merge_parallel)."""
        merge = merge_parallel if merge is None else merge
        block_start = (np.ones(todo.size, np.bool_) if block_start is None
                       else np.ascontiguousarray(block_start, dtype=np.bool_))
        status = np.zeros(self.state.shape[0], np.int64)
        while True:
            merge(todo, block_start, status, c_off, counts, rec_cell, rec_piece, rec_e, rec_h,
                  self.cell_row, self.recs, self.over, self.state, self.n_e, *self.scale,
                  self.band, self.cols)
            if np.all(status == DONE):
                return
            # an owner's table is too small (it stopped where it was): grow that table of
            # every owner, by doubling, to twice what the owner needs at least
            self.recs = self._grown(self.recs, status == NEED_ROWS, ST_ROWS)
            self.over = self._grown(self.over, status == NEED_OVER, ST_OVER)

    def _grown(self, table, short, used):
        if not short.any():
            return table
        need = int(self.state[short, ST_NEED].max())
        return grow_tables(table, self.state[:, used],
                           min(self.max_rows, 2 * max(need, table.shape[1])))

    def summaries(self, pct, hists=True):
        """The mergeable summaries of the run (accumulate.SUMMARY_FIELDS: flat arrays over
        the grid, e_hist / h_hist one row per passed cell in cell order, hist_row their
        rows), with the pct-th percentiles e_pct / h_pct (see accumulate.derived_rasters).
        hists=False: e_hist / h_hist not kept (no rows): a local run's rasters need only
        the percentiles, and the tables, 676 bytes per passed cell, cost their first-touch
        page faults (see SimulationResult.sums)."""
        n_cells = self.cell_row.size
        passed = np.flatnonzero(self.cell_row >= 0)
        hist_row = np.full(n_cells, -1, np.int64)
        hist_row[passed] = np.arange(passed.size)
        kept = passed.size if hists else 0
        out = {"passage": np.zeros(n_cells, np.int32), "reach": np.zeros(n_cells, np.int32),
               "e_max": np.zeros(n_cells, np.float32), "h_max": np.zeros(n_cells, np.float32),
               "e_sum": np.zeros(n_cells, np.int64), "h_sum": np.zeros(n_cells, np.int64),
               "hist_row": hist_row, "e_hist": np.empty((kept, self.n_e), np.int32),
               "h_hist": np.empty((kept, self.n_h), np.int32),
               "e_pct": np.zeros(n_cells), "h_pct": np.zeros(n_cells)}
        gather_summaries(passed, self.cell_row, self.recs, self.over, self.band * self.cols,
                         self.scale[2], self.scale[3], float(pct), out["passage"],
                         out["reach"], out["e_max"], out["h_max"], out["e_sum"],
                         out["h_sum"], out["e_hist"], out["h_hist"], out["e_pct"],
                         out["h_pct"])
        if not hists:
            del out["e_hist"], out["h_hist"]
        return out
