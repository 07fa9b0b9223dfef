"""The final assembly of a simulation from its exact, mergeable pieces.

A local run (``rockfall.simulate``) and a distributed run (``rockfall.distributed``) both end
here, so their results are computed by the same code: the raw stop records in block order,
the pieces per released block, and the per-cell summaries that merge exactly (integer counts,
fixed-point int64 sums, float32 maxima, per-cell histograms with fixed logarithmic bins).

``RasterMerge`` adds the summaries of windows of the grid (one per distributed task) into the
whole grid, or into one output tile, exactly: the order of the additions does not matter.
``RunRasters`` combines the published rasters of several runs (repetitions) of one site.
"""
import time as _time

import numpy as np

from . import config

#: Raw stop fields of the kernel, in its output order (``piece`` and ``parent_piece`` are
#: indices within the released block; block ids are assigned here).
STOP_FIELDS = ("x", "y", "z", "volume_m3", "piece", "parent_piece", "generation", "runout_m",
               "max_energy_kj", "impacts", "status", "birth_x", "birth_y", "birth_energy_kj",
               "final_speed")

#: The mergeable per-cell summaries, as flat arrays over a grid (e_hist / h_hist: one row per
#: passed cell, indexed through hist_row; -1 = never passed).
SUMMARY_FIELDS = ("passage", "reach", "e_max", "h_max", "e_sum", "h_sum", "hist_row",
                  "e_hist", "h_hist")


def hist_bins():
    """(energy bins, height bins) of the per-cell histograms."""
    return (2 + 3 * config.ENERGY_HIST_OCTAVES, 2 + 3 * config.HEIGHT_HIST_OCTAVES)


def sums_of(shape, summaries):
    """SimulationResult.sums from a dict of SUMMARY_FIELDS."""
    return {"e_sum": summaries["e_sum"].reshape(shape),
            "h_sum": summaries["h_sum"].reshape(shape),
            "hist_row": summaries["hist_row"].reshape(shape),
            "e_hist": summaries["e_hist"], "h_hist": summaries["h_hist"]}


def derived_rasters(shape, n_released, s):
    """The published rasters of a grid (or a tile of it) from its summaries ``s`` (a dict of
    SUMMARY_FIELDS, flat arrays over the cells of ``shape``; with e_pct / h_pct too, the
    high percentiles are taken from there: a local run computes them with the histograms).

    Returns a dict: passage, reach (int32), reach_probability, energy_max / energy_mean /
    energy_p95 (kJ), height_max / height_mean / height_p95 (m), all 2-D of ``shape``.
    """
    from .kernel.rasters import percentile_from_hist

    passage = s["passage"]
    out = {"passage": passage.reshape(shape), "reach": s["reach"].reshape(shape),
           "reach_probability": (s["reach"] / float(n_released)).reshape(shape)}
    with np.errstate(invalid="ignore", divide="ignore"):
        cnt = np.maximum(passage, 1)
        out["energy_max"] = s["e_max"].astype(np.float64).reshape(shape)
        out["energy_mean"] = np.where(passage > 0, s["e_sum"] * config.ENERGY_QUANTUM_KJ / cnt,
                                      0.0).reshape(shape)
        out["height_max"] = s["h_max"].astype(np.float64).reshape(shape)
        out["height_mean"] = np.where(passage > 0, s["h_sum"] * config.HEIGHT_QUANTUM_M / cnt,
                                      0.0).reshape(shape)
    if "e_pct" in s:
        # computed with the histograms already (as below)
        out["energy_p95"] = s["e_pct"].reshape(shape)
        out["height_p95"] = s["h_pct"].reshape(shape)
        return out
    # the percentiles of the passed cells only, from their histogram rows
    passed = np.flatnonzero(s["hist_row"] >= 0)
    rows = s["hist_row"][passed]
    out["energy_p95"] = np.zeros(shape)
    percentile_from_hist(passed, rows, s["e_hist"], out["energy_max"].ravel(),
                         config.ENERGY_HIST_MIN_KJ, config.HIGH_PERCENTILE,
                         out["energy_p95"].ravel())
    out["height_p95"] = np.zeros(shape)
    percentile_from_hist(passed, rows, s["h_hist"], out["height_max"].ravel(),
                         config.HEIGHT_HIST_MIN_M, config.HIGH_PERCENTILE,
                         out["height_p95"].ravel())
    return out


def piece_bases(pieces_per_root):
    """The block id of the first piece of every released block: the prefix sum of the pieces
    (broken ones included) of the blocks before it, so every piece of the run has its own."""
    pieces_per_root = np.asarray(pieces_per_root, dtype=np.int64)
    return np.concatenate(([0], np.cumsum(pieces_per_root)[:-1])).astype(np.int64)


def stop_records(raw_stops, stop_release, piece_base, root_key, source_id, rock_density):
    """The published stop records (SimulationResult.stops) of raw STOP_FIELDS arrays, in
    (released block, piece) order: block_id, parent_id from ``piece_base`` (piece_bases of the
    whole run), root_id (``root_key``), source_id, mass_kg, release_index. Used for a whole
    run (assemble) and for one part of a run whose stops were written per task
    (rockfall.distributed.read_stop_part). ``piece_base`` and ``source_id`` are indexed by
    release index (arrays, or objects such as rockfall.distributed.SparseBases); ``root_key``
    None: the release index is the root id."""
    root = np.asarray(stop_release, dtype=np.int64)
    # (released block, piece) is unique: one deterministic order whatever the merge order
    order = np.lexsort((np.asarray(raw_stops["piece"]), root))
    stops = {name: np.asarray(raw_stops[name])[order] for name in STOP_FIELDS}
    root = root[order]
    parent = stops.pop("parent_piece").astype(np.int64)
    piece = stops.pop("piece").astype(np.int64)
    stops["block_id"] = piece_base[root] + piece
    stops["parent_id"] = np.where(parent < 0, -1, piece_base[root] + parent)
    stops["root_id"] = root.copy() if root_key is None else np.asarray(root_key, np.int64)[root]
    # source_id: an array, or anything indexed by block ids (PointReleases.source_id)
    stops["source_id"] = np.asarray(source_id[root])
    stops["generation"] = stops["generation"].astype(np.int64)
    stops["impacts"] = stops["impacts"].astype(np.int64)
    stops["status"] = stops["status"].astype(np.int64)
    stops["mass_kg"] = stops["volume_m3"] * rock_density
    stops["piece"] = piece
    stops["release_index"] = root
    return stops


def assemble(result, shape, releases, params, root_key, raw_stops, stop_release,
             pieces_per_root, summaries, breakages, capped, warning, seed, t_start,
             lines=None, crossings=None, forested=False):
    """Fill ``result`` (a SimulationResult) from the raw, mergeable pieces of a run.

    shape: the grid's (rows, cols). releases: the Releases of the run (all its blocks).
    root_key: global id of every released block (keys its random streams).
    raw_stops: dict of STOP_FIELDS arrays, in any order (put here in released block, then
    piece order). stop_release: index into ``releases`` of every stop record.
    pieces_per_root: pieces (broken ones included) of every released block.
    summaries: dict of SUMMARY_FIELDS (flat arrays over the grid; e_hist / h_hist only the
        rows in use). lines: trajectory polylines as (release index, piece, xyz array).
    crossings: (raw crossing records, release index of each) (rockfall.barriers), or None;
    forested: the run had trees (their records are among the crossings': tree_impacts).
    Block ids number every piece of the run: the prefix sum of pieces_per_root in block
    order plus the piece index, so a distributed run numbers them as the local run does.
    """
    n = len(releases)
    pieces_per_root = np.asarray(pieces_per_root, dtype=np.int64)
    piece_base = piece_bases(pieces_per_root)
    stops = stop_records(raw_stops, stop_release, piece_base, root_key, releases.source_id,
                         params.rock_density)
    result.stops = stops

    rasters = derived_rasters(shape, n, summaries)
    for name, value in rasters.items():
        setattr(result, name, value)
    # the exact, mergeable per-cell summaries (for distributed runs); without histogram
    # tables, the caller sets a builder for them (SimulationResult.sums)
    if "e_hist" in summaries:
        result.sums = sums_of(shape, summaries)
    result.pieces_per_root = pieces_per_root
    if lines is not None:
        result.trajectories = [(int(r), int(piece_base[r] + p), xyz) for r, p, xyz in lines]

    tree = None
    if crossings is None and forested:
        from .barriers import RAW_FIELDS
        crossings = ({name: np.empty(0) for name in RAW_FIELDS}, np.empty(0, np.int64))
    if crossings is not None:
        from .barriers import assemble_crossings
        from .forest import split_trees, tree_records
        (raw_x, rel_x), (raw_t, rel_t) = split_trees(*crossings, forested)
        result.crossings = assemble_crossings(raw_x, rel_x, piece_base, root_key,
                                              releases.source_id, params.rock_density)
        if raw_t is not None:
            tree = tree_records(assemble_crossings(raw_t, rel_t, piece_base, root_key,
                                                   releases.source_id, params.rock_density,
                                                   ints=("line", "outcome")))
    if tree is not None:
        from .forest import impacts_per_piece
        result.tree_impacts = tree
        stops["tree_impacts"], stops["tree_energy_kj"] = impacts_per_piece(
            tree, stops["release_index"], stops["piece"])
    status = stops["status"]
    vol = stops["volume_m3"]
    result.summary = {
        "released_blocks": n,
        "final_blocks": int(vol.size),
        "released_volume": releases.total_volume,
        "deposited_volume": float(vol[status == 0].sum()),
        "left_dem_volume": float(vol[status == 1].sum()),
        "limit_volume": float(vol[status == 2].sum()),
        "nodata_volume": float(vol[status == 3].sum()),
        "barrier_volume": float(vol[status == 4].sum()),
        "tree_volume": float(vol[status == 5].sum()),
        "breakages": int(breakages),
        "capped_breakages": int(capped),
        "max_fragments": int(params.max_fragments),
        "warning": warning,
        "seed": seed,
        "wall_time_s": _time.perf_counter() - t_start,
    }
    if tree is not None:
        from .forest import summary as tree_summary
        result.summary.update(tree_summary(tree, stops, 5))
    return result


def sparse_summaries(summaries, shape):
    """The per-cell summaries (SUMMARY_FIELDS, 2-D or flat over a window of ``shape``) of
    the passed cells only: {"cells": flat indices into the window, "shape", and each field at
    those cells; e_hist / h_hist as they are}. What a distributed task sends: a window holds
    mostly cells no piece passed (RasterMerge.add takes either form, with the same sums)."""
    passage = np.asarray(summaries["passage"]).ravel()
    cells = np.flatnonzero(passage)
    out = {"cells": cells, "shape": (int(shape[0]), int(shape[1]))}
    for key in ("passage", "reach", "e_max", "h_max", "e_sum", "h_sum", "hist_row"):
        out[key] = np.asarray(summaries[key]).ravel()[cells]
    out["e_hist"] = summaries["e_hist"]
    out["h_hist"] = summaries["h_hist"]
    return out


class RasterMerge:
    """Exact sum of per-cell summaries of windows into a grid of ``shape`` whose first cell
    is (row0, col0) of the whole grid (the whole grid itself, or one output tile).

    Windows that stick out of this grid contribute their overlap only. Additions commute,
    so tasks may be merged in the order they finish.
    """

    def __init__(self, shape, row0=0, col0=0):
        self.shape = (int(shape[0]), int(shape[1]))
        self.row0, self.col0 = int(row0), int(col0)
        n_cells = self.shape[0] * self.shape[1]
        n_e, n_h = hist_bins()
        self.s = {"passage": np.zeros(n_cells, np.int32), "reach": np.zeros(n_cells, np.int32),
                  "e_max": np.zeros(n_cells, np.float32), "h_max": np.zeros(n_cells, np.float32),
                  "e_sum": np.zeros(n_cells, np.int64), "h_sum": np.zeros(n_cells, np.int64),
                  "hist_row": np.full(n_cells, -1, np.int64),
                  "e_hist": np.zeros((min(n_cells, 1024), n_e), np.int32),
                  "h_hist": np.zeros((min(n_cells, 1024), n_h), np.int32)}
        self.rows_used = 0

    def add(self, row0, col0, part):
        """Add the summaries ``part`` (SUMMARY_FIELDS; 2-D window arrays, or flat with
        part['shape']; or sparse, sparse_summaries) of the window starting at (row0, col0) of
        the whole grid."""
        if "cells" in part:
            self._add_sparse(row0, col0, part)
            return
        w_rows, w_cols = part["passage"].shape
        # overlap of the window with this grid, in whole-grid rows and columns
        r_a, r_b = max(row0, self.row0), min(row0 + w_rows, self.row0 + self.shape[0])
        c_a, c_b = max(col0, self.col0), min(col0 + w_cols, self.col0 + self.shape[1])
        if r_a >= r_b or c_a >= c_b:
            return
        win = (slice(r_a - row0, r_b - row0), slice(c_a - col0, c_b - col0))
        own = (slice(r_a - self.row0, r_b - self.row0), slice(c_a - self.col0, c_b - self.col0))
        s = {k: v.reshape(self.shape) for k, v in self.s.items()
             if k not in ("e_hist", "h_hist")}
        s["passage"][own] += part["passage"][win]
        s["reach"][own] += part["reach"][win]
        np.maximum(s["e_max"][own], part["e_max"][win], out=s["e_max"][own])
        np.maximum(s["h_max"][own], part["h_max"][win], out=s["h_max"][own])
        s["e_sum"][own] += part["e_sum"][win]
        s["h_sum"][own] += part["h_sum"][win]
        p_rows = part["hist_row"][win]
        wr, wc = np.nonzero(p_rows >= 0)
        if not wr.size:
            return
        src = p_rows[wr, wc]
        cells = (wr + (r_a - self.row0)) * self.shape[1] + (wc + (c_a - self.col0))
        self._add_hist(cells, src, part)

    def _add_sparse(self, row0, col0, part):
        """add() of a sparse part: the passed cells of its window only."""
        w_cols = int(part["shape"][1])
        rows = part["cells"] // w_cols + (row0 - self.row0)
        cols = part["cells"] % w_cols + (col0 - self.col0)
        sel = np.flatnonzero((rows >= 0) & (rows < self.shape[0])
                             & (cols >= 0) & (cols < self.shape[1]))
        if not sel.size:
            return
        own = rows[sel] * self.shape[1] + cols[sel]
        s = self.s
        # one entry per cell: fancy-index additions have no repeated indices
        for key in ("passage", "reach", "e_sum", "h_sum"):
            s[key][own] += part[key][sel]
        for key in ("e_max", "h_max"):
            s[key][own] = np.maximum(s[key][own], part[key][sel])
        p_rows = part["hist_row"][sel]
        has = p_rows >= 0
        if has.any():
            self._add_hist(own[has], p_rows[has], part)

    def _add_hist(self, cells, src, part):
        """The histogram rows ``src`` of the part into those of this grid's ``cells``."""
        rows = self.s["hist_row"][cells]
        new = rows < 0
        n_new = int(new.sum())
        if self.rows_used + n_new > self.s["e_hist"].shape[0]:
            cap = max(self.rows_used + n_new, int(self.s["e_hist"].shape[0] * 1.5))
            for k in ("e_hist", "h_hist"):
                grown = np.zeros((cap, self.s[k].shape[1]), np.int32)
                grown[:self.rows_used] = self.s[k][:self.rows_used]
                self.s[k] = grown
        rows[new] = np.arange(self.rows_used, self.rows_used + n_new)
        self.rows_used += n_new
        self.s["hist_row"][cells] = rows
        # one row per cell: fancy-index addition has no repeated indices
        self.s["e_hist"][rows] += part["e_hist"][src]
        self.s["h_hist"][rows] += part["h_hist"][src]

    def summaries(self):
        """The merged summaries (flat arrays; histogram rows in use only)."""
        out = dict(self.s)
        out["e_hist"] = self.s["e_hist"][:self.rows_used]
        out["h_hist"] = self.s["h_hist"][:self.rows_used]
        return out


class RunRasters:
    """The rasters of several runs (repetitions with their own seeds) of one site, combined.

    passage: sum over runs; reach probability: blocks that reached a cell over blocks released
    in all runs; energy and height: max over runs, mean weighted by the passages of each run,
    p95 the largest of the runs' p95 (exact for one run, an upper bound otherwise).

    One run (the default REPETITIONS) is its own combination: its arrays are used as they are
    (read, never written), and the sums are only built when a second run is added, so that a
    single run costs no pass over the grid here.
    """

    def __init__(self, shape):
        self.shape = tuple(shape)
        self.released = 0
        self.runs = 0
        self._first = None  # the only run so far, published as it is (see bands)
        self._empty_sums()

    def _empty_sums(self):
        # np.zeros: no page is touched before the sums are written
        self.passage = np.zeros(self.shape, np.int64)
        self.reach = np.zeros(self.shape, np.int64)
        self.values = {q: {k: np.zeros(self.shape) for k in ("max", "sum", "p95")}
                       for q in ("energy", "height")}

    def add(self, result, released):
        """Add a run: its SimulationResult and the number of blocks it released."""
        self.released += int(released)
        self.runs += 1
        if self.runs == 1:
            self._first = result
            self.passage = np.asarray(result.passage, dtype=np.int64)
            self.reach = np.asarray(result.reach, dtype=np.int64)
            return
        if self.runs == 2:
            # a second run: the sums start, with the first run in them
            first, self._first = self._first, None
            self._empty_sums()
            self._sum(first)
        self._sum(result)

    def _sum(self, result):
        passage = np.asarray(result.passage, dtype=np.int64)
        self.passage += passage
        self.reach += np.asarray(result.reach, dtype=np.int64)
        for q in ("energy", "height"):
            acc = self.values[q]
            np.maximum(acc["max"], getattr(result, q + "_max"), out=acc["max"])
            acc["sum"] += getattr(result, q + "_mean") * passage
            np.maximum(acc["p95"], getattr(result, q + "_p95"), out=acc["p95"])

    def bands(self, quantity):
        """[max, mean, p95] arrays of "energy" (kJ) or "height" (m)."""
        if self.runs == 1:
            return [np.asarray(getattr(self._first, quantity + "_" + k), dtype=np.float64)
                    for k in ("max", "mean", "p95")]
        acc = self.values[quantity]
        mean = np.where(self.passage > 0, acc["sum"] / np.maximum(self.passage, 1), 0.0)
        return [acc["max"], mean, acc["p95"]]

    def reach_probability(self):
        return self.reach / float(max(self.released, 1))
