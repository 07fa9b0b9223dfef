"""Protection barriers and evaluation lines: the lines a simulation crosses, and the
statistics that size a barrier from its crossings.

A **barrier** (a rockfall net, a dam, a wall) is a polyline with a capacity (kJ, the energy it
absorbs, such as a net's maximum energy level, MEL) and an effective height (m above the
ground). A piece whose path crosses it below that height:

- with a kinetic energy E up to the capacity C stops there (stop status ``barrier``);
- above it breaks through and goes on in the same direction with the kinetic energy
  ``s (E - C)``: the barrier absorbs its capacity, and the piece keeps the share s
  (Params.barrier_residual_share, default 0.8) of the rest (the original RockGIS code's law as
  it means it; it computes ``(C - E) * 0.8``, a negative energy that turns into NaN speeds);
- a piece passing above the height passes over it unchanged.

An **evaluation line** stops nothing: every crossing is recorded (PlatRock's checkpoints), to
size a barrier where there is none yet. A piece crosses one line at most once per direction
of travel (the side it comes from). Crossings are found exactly: on the flight's parabola
(where its straight ground track meets the line) and on every step of the contact phase.

Heights are the clearance of the lumped mass over the bilinear terrain (the passing height of
the rasters). This module is QGIS-free; the kernel side is in kernel.propagate (crossings).
"""
import numpy as np

#: kinds of line
KIND_BARRIER = 0
KIND_EVALUATION = 1
KIND_NAMES = ("barrier", "evaluation")

#: outcomes of a crossing, by code (the crossing records' ``outcome``)
STOPPED = 0
BROKE_THROUGH = 1
PASSED_OVER = 2
CROSSED = 3
OUTCOME_NAMES = ("stopped", "broke_through", "passed_over", "crossed")

#: the fields of SimulationResult.crossings, one entry per crossing, ordered by released
#: block, piece, then time. line: index into Barriers.lines; block_id, root_id, parent_id,
#: generation, source_id: of the piece (as in the stop points); energy_kj: kinetic energy at
#: the line, before the barrier acts; residual_energy_kj: after it (energy_kj unless it broke
#: through; 0 when stopped); passing_height_m: clearance of the piece above the ground at the
#: line; speed_m_s: speed at the line; angle_deg: angle of the horizontal path to the line
#: (90 = square to it); direction: +1 crossing from the line's left to its right (looking
#: along the line), -1 the other way; time_s: the piece's travel time at the line.
CROSSING_FIELDS = ("line", "x", "y", "z", "block_id", "root_id", "parent_id", "generation",
                   "source_id", "volume_m3", "mass_kg", "energy_kj", "residual_energy_kj",
                   "passing_height_m", "speed_m_s", "angle_deg", "outcome", "direction",
                   "time_s")

#: the kernel's crossing record fields (kernel.propagate X_* columns, in that order)
RECORD_FIELDS = ("line", "x", "y", "z", "passing_height_m", "speed_m_s", "energy_kj",
                 "residual_energy_kj", "angle_deg", "outcome", "direction", "time_s")
#: A run's raw records: RECORD_FIELDS and the columns of their pieces (numbered within their
#: released block), as assemble_crossings takes them.
RAW_FIELDS = RECORD_FIELDS + ("piece", "parent_piece", "generation", "volume_m3")

#: the levels (%) of the summary's percentiles
SUMMARY_PERCENTILES = (50.0, 95.0, 99.0)


class Line:
    """One barrier or evaluation line: its parts (each an (n, 2) array of x, y), kind, capacity
    (kJ; 0 for an evaluation line), height (m; inf for an evaluation line), name, and the id
    of the feature it came from (fid) and the layer (for messages)."""

    def __init__(self, parts, kind, capacity_kj, height_m, name, fid, layer):
        self.parts = parts
        self.kind = kind
        self.capacity_kj = float(capacity_kj)
        self.height_m = float(height_m)
        self.name = name
        self.fid = fid
        self.layer = layer

    @property
    def label(self):
        """How messages name it: the layer, the feature id, the name."""
        text = "{} feature {}".format(self.layer, self.fid)
        return text + (" ('{}')".format(self.name) if self.name else "")

    def segments(self):
        """(n, 4) array of its segments x0, y0, x1, y1 (zero-length ones left out)."""
        out = []
        for p in self.parts:
            seg = np.column_stack((p[:-1], p[1:]))
            keep = (seg[:, 0] != seg[:, 2]) | (seg[:, 1] != seg[:, 3])
            out.append(seg[keep])
        return np.concatenate(out) if out else np.empty((0, 4))


class Barriers:
    """The barriers and evaluation lines of a run (in the DEM's CRS).

    add_barrier / add_evaluation_line validate each line as it comes and raise ValueError
    naming it; check_on(terrain) refuses a line outside the DEM. Line ids are the order of
    addition (the crossing records' ``line``)."""

    def __init__(self):
        self.lines = []
        self.checked = False

    def __len__(self):
        return len(self.lines)

    def add_barrier(self, parts, capacity_kj, height_m, name=None, fid=None,
                    layer="BARRIERS"):
        """A barrier of capacity_kj (> 0, kJ) and height_m (> 0, m above the ground); parts:
        one (n, 2) array of vertices (x, y) or a list of them (a multi-line)."""
        label = Line([], KIND_BARRIER, 0, 0, name, self._fid(fid), layer).label
        for value, what, unit, field in ((capacity_kj, "capacity", "kJ", "capacity_kj"),
                                         (height_m, "height", "m", "height_m")):
            try:
                ok = value is not None and np.isfinite(float(value)) and float(value) > 0.0
            except (TypeError, ValueError):
                ok = False
            if not ok:
                raise ValueError("{}: field {} is {!r}; a barrier needs a positive {} ({})"
                                 .format(label, field, value, what, unit))
        return self._add(parts, KIND_BARRIER, capacity_kj, height_m, name, fid, layer)

    def add_evaluation_line(self, parts, name=None, fid=None, layer="EVALUATION_LINES"):
        """An evaluation line: it stops nothing, every crossing is recorded."""
        return self._add(parts, KIND_EVALUATION, 0.0, np.inf, name, fid, layer)

    def _fid(self, fid):
        return len(self.lines) if fid is None else fid

    def _add(self, parts, kind, capacity_kj, height_m, name, fid, layer):
        if isinstance(parts, np.ndarray) and parts.ndim == 2:
            parts = [parts]
        parts = [np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in parts]
        line = Line(parts, kind, capacity_kj, height_m, name, self._fid(fid), layer)
        if not parts or any(not np.all(np.isfinite(p)) for p in parts):
            raise ValueError("{}: has no vertices or a vertex that is not a number"
                             .format(line.label))
        seg = line.segments()
        if seg.shape[0] == 0:
            raise ValueError("{}: is a line of no length; draw it across the slope"
                             .format(line.label))
        where = self_crossing(seg, [p.shape[0] for p in parts])
        if where is not None:
            raise ValueError("{}: crosses itself near ({:.2f}, {:.2f}); split it into lines "
                             "that do not".format(line.label, *where))
        self.lines.append(line)
        return line

    def check_on(self, terrain):
        """ValueError naming the first line with a vertex outside the DEM's extent (terrain: a
        Terrain, or its extent x_min, y_min, x_max, y_max). Lines of a distributed task were
        checked on the whole DEM by the client (from_dict), not on the task's window."""
        if self.checked:
            return
        x_min, y_min, x_max, y_max = (terrain.extent() if hasattr(terrain, "extent")
                                      else terrain)
        for line in self.lines:
            for p in line.parts:
                out = ((p[:, 0] < x_min) | (p[:, 0] > x_max) | (p[:, 1] < y_min)
                       | (p[:, 1] > y_max))
                if out.any():
                    x, y = p[np.flatnonzero(out)[0]]
                    raise ValueError(
                        "{}: vertex ({:.2f}, {:.2f}) is outside the DEM (x {:.2f} to {:.2f}, "
                        "y {:.2f} to {:.2f}); clip the line to the DEM".format(
                            line.label, x, y, x_min, x_max, y_min, y_max))

    def to_dict(self):
        """Plain data (lists, arrays, numbers) for a distributed task (from_dict)."""
        return {"lines": [{"parts": ln.parts, "kind": ln.kind, "capacity_kj": ln.capacity_kj,
                           "height_m": ln.height_m, "name": ln.name, "fid": ln.fid,
                           "layer": ln.layer} for ln in self.lines]}

    @classmethod
    def from_dict(cls, data):
        out = cls()
        out.lines = [Line(d["parts"], d["kind"], d["capacity_kj"], d["height_m"], d["name"],
                          d["fid"], d["layer"]) for d in data["lines"]]
        out.checked = True
        return out

    def kernel_arrays(self, j_per_kj):
        """The lines for the kernel: (seg (n, 4) x0, y0, x1, y1; seg_line (n,) int64 line id;
        capacity (L,) J; height (L,) m, inf for evaluation lines; kind (L,) int64)."""
        segs, ids = [], []
        for k, line in enumerate(self.lines):
            s = line.segments()
            segs.append(s)
            ids.append(np.full(s.shape[0], k, np.int64))
        seg = np.ascontiguousarray(np.concatenate(segs)) if segs else np.empty((0, 4))
        seg_line = np.concatenate(ids) if ids else np.empty(0, np.int64)
        cap = np.array([ln.capacity_kj * j_per_kj for ln in self.lines], np.float64)
        height = np.array([ln.height_m for ln in self.lines], np.float64)
        kind = np.array([ln.kind for ln in self.lines], np.int64)
        return seg, seg_line, cap, height, kind


def cells_near(seg, terrain):
    """uint8 raster on the terrain's grid (a window's own): 1 in every cell a segment passes
    through, and in their 8 neighbours (samples every quarter cell along the segments, so
    that no cell a segment touches is missed by rounding). A contact step stays inside one
    cell: only a step in a marked cell can cross a line (kernel: step_crossings)."""
    near = np.zeros(terrain.shape, np.uint8)
    if seg.shape[0] == 0:
        return near
    spacing = 0.25 * min(terrain.cell_w, terrain.cell_h)
    xs, ys = [], []
    for x0, y0, x1, y1 in seg:
        n = int(np.ceil(np.hypot(x1 - x0, y1 - y0) / spacing)) + 1
        t = np.linspace(0.0, 1.0, n + 1)
        xs.append(x0 + t * (x1 - x0))
        ys.append(y0 + t * (y1 - y0))
    col = np.floor((np.concatenate(xs) - terrain.x_min) / terrain.cell_w).astype(np.int64)
    row = np.floor((terrain.y_max - np.concatenate(ys)) / terrain.cell_h).astype(np.int64)
    rows, cols = terrain.shape
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            r = row + dr
            c = col + dc
            ok = (r >= 0) & (r < rows) & (c >= 0) & (c < cols)
            near[r[ok], c[ok]] = 1
    return near


def self_crossing(seg, part_sizes):
    """A point where two segments of one line (seg: (n, 4), parts of part_sizes vertices
    each, zero-length segments already out) meet other than at a shared vertex of
    neighbours, or None. A closed part (first vertex = last) is allowed."""
    n = seg.shape[0]
    if n < 2:
        return None
    x0, y0, x1, y1 = seg.T
    dx = x1 - x0
    dy = y1 - y0
    scale = max(np.ptp(seg[:, [0, 2]]), np.ptp(seg[:, [1, 3]]), 1.0)
    eps = 1e-9 * scale
    for i in range(n - 1):
        j = np.arange(i + 1, n)
        # segment i against the later ones: p_i + s d_i = p_j + t d_j
        den = dx[i] * dy[j] - dy[i] * dx[j]
        rx = x0[j] - x0[i]
        ry = y0[j] - y0[i]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (rx * dy[j] - ry * dx[j]) / den
            t = (rx * dy[i] - ry * dx[i]) / den
        hit = (den != 0.0) & (s >= 0.0) & (s <= 1.0) & (t >= 0.0) & (t <= 1.0)
        # neighbours share an end point: only a proper crossing away from it counts
        shared = ((np.abs(x1[i] - x0[j]) <= eps) & (np.abs(y1[i] - y0[j]) <= eps)) \
            | ((np.abs(x0[i] - x1[j]) <= eps) & (np.abs(y0[i] - y1[j]) <= eps))
        end_touch = shared & ((np.abs(s - 1.0) <= 1e-9) | (np.abs(s) <= 1e-9))
        hit &= ~end_touch
        # parallel and overlapping (collinear) segments
        cross = rx * dy[i] - ry * dx[i]
        col = (den == 0.0) & (np.abs(cross) <= eps * np.hypot(dx[i], dy[i]))
        if col.any():
            L2 = dx[i] ** 2 + dy[i] ** 2
            a = (rx * dx[i] + ry * dy[i]) / L2
            b = ((x1[j] - x0[i]) * dx[i] + (y1[j] - y0[i]) * dy[i]) / L2
            lo = np.minimum(a, b)
            hi = np.maximum(a, b)
            overlap = (hi > 1e-9) & (lo < 1.0 - 1e-9)
            hit |= col & overlap
        if hit.any():
            k = int(np.flatnonzero(hit)[0])
            jj = j[k]
            if den[k] != 0.0:
                return float(x0[i] + s[k] * dx[i]), float(y0[i] + s[k] * dy[i])
            return float(x0[jj]), float(y0[jj])
    return None


def assemble_crossings(raw, release_index, piece_base, root_key, source_id, density,
                       ints=("line", "outcome", "direction")):
    """SimulationResult.crossings (CROSSING_FIELDS) from the raw records of a run: raw holds
    RECORD_FIELDS and the pieces' piece, parent_piece, generation, volume_m3 (pieces
    numbered within their released block), release_index the released block of each record
    (index into the run's releases). Ordered by released block and piece (stable: a piece's
    records stay in the order it made them, the order of time)."""
    release_index = np.asarray(release_index, np.int64)
    piece = np.asarray(raw["piece"]).astype(np.int64)
    order = np.lexsort((piece, release_index))
    r = release_index[order]
    p = piece[order]
    parent = np.asarray(raw["parent_piece"]).astype(np.int64)[order]
    base = np.asarray(piece_base, np.int64)[r]
    out = {name: np.asarray(raw[name], np.float64)[order] for name in RECORD_FIELDS}
    for name in ints:
        out[name] = out[name].astype(np.int64)
    out["block_id"] = base + p
    out["parent_id"] = np.where(parent < 0, -1, base + parent)
    out["root_id"] = np.asarray(root_key, np.int64)[r]
    # source_id: an array, or anything indexed by release index (PointReleases.source_id)
    out["source_id"] = np.asarray(source_id[r])
    out["generation"] = np.asarray(raw["generation"]).astype(np.int64)[order]
    out["volume_m3"] = np.asarray(raw["volume_m3"], np.float64)[order]
    out["mass_kg"] = out["volume_m3"] * density
    out["piece"] = p
    out["release_index"] = r
    return out


def summary_rows(crossings, barriers, runs=None):
    """One row per line and run (and per line over all runs when there are several): a
    dict of line, name, kind, run (0: all runs), reaching (pieces that crossed it), stopped,
    broke_through, passed_over, crossed, fragments (pieces of generation > 0 among those
    reaching), and the 50/95/99 % and largest energy (kJ) and passing height (m) at the line.

    crossings: dict of CROSSING_FIELDS arrays (all runs together) with a ``run`` array when
    runs is given (the run numbers to report, in order)."""
    line = np.asarray(crossings["line"], np.int64)
    run = np.asarray(crossings.get("run", np.ones(line.size, np.int64)), np.int64)
    runs = sorted(set(run.tolist()) | {1}) if runs is None else list(runs)
    groups = [(r, run == r) for r in runs]
    if len(runs) > 1:
        groups.append((0, np.ones(line.size, bool)))
    rows = []
    for k, ln in enumerate(barriers.lines):
        at = line == k
        for r, sel in groups:
            m = at & sel
            rows.append(_summary_row(k, ln, r, m, crossings))
    return rows


def _summary_row(k, ln, run, m, c):
    outcome = np.asarray(c["outcome"])[m]
    energy = np.asarray(c["energy_kj"], np.float64)[m]
    height = np.asarray(c["passing_height_m"], np.float64)[m]
    gen = np.asarray(c["generation"])[m]
    row = {"line": k, "name": ln.name or "", "kind": KIND_NAMES[ln.kind], "run": run,
           "capacity_kj": ln.capacity_kj if ln.kind == KIND_BARRIER else None,
           "height_m": ln.height_m if ln.kind == KIND_BARRIER else None,
           "reaching": int(m.sum()), "stopped": int(np.sum(outcome == STOPPED)),
           "broke_through": int(np.sum(outcome == BROKE_THROUGH)),
           "passed_over": int(np.sum(outcome == PASSED_OVER)),
           "crossed": int(np.sum(outcome == CROSSED)), "fragments": int(np.sum(gen > 0))}
    for q, values in (("energy", energy), ("height", height)):
        for p in SUMMARY_PERCENTILES:
            row["{}_p{:g}".format(q, p)] = (float(np.percentile(values, p))
                                            if values.size else None)
        row[q + "_max"] = float(values.max()) if values.size else None
    return row


def exceedance(values):
    """The exceedance curve of ``values``: (sorted values, P(X >= value)) with the empirical
    probability (n - i) / n of the i-th smallest (i from 0): 1 at the smallest, 1/n at the
    largest."""
    v = np.sort(np.asarray(values, np.float64))
    n = v.size
    return v, (n - np.arange(n)) / float(max(n, 1))


def design_curves(crossings, line):
    """The design curves of one line: for energy_kj and passing_height_m, the exceedance
    curves of all crossings, of the unbroken blocks (generation 0) and of the fragments
    (generation > 0). Returns {quantity: {"all" | "blocks" | "fragments": (values, p)}}."""
    at = np.asarray(crossings["line"], np.int64) == line
    gen = np.asarray(crossings["generation"])[at]
    out = {}
    for q in ("energy_kj", "passing_height_m"):
        v = np.asarray(crossings[q], np.float64)[at]
        out[q] = {"all": exceedance(v), "blocks": exceedance(v[gen == 0]),
                  "fragments": exceedance(v[gen > 0])}
    return out
