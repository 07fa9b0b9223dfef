"""The calibration criteria of the paper's section 4.2, on arrays (QGIS-free, numpy only).

Matas et al. (2017) judge a simulation against the field inventory with seven criteria:
centre of gravity of the deposit, runout histogram, deposit extent (see ``rockfall.density``),
lateral dispersion, number of blocks, volume distribution (RBSD, Figs. 13 and 15) and the
blocks crossing a reference line (Table 2). Coordinates are in metres of a projected CRS,
volumes in m3.
"""

import math
from dataclasses import dataclass

import numpy as np

#: Below this length (m) a mean displacement gives no direction of travel.
MIN_TRAVEL_M = 1e-9

#: Blocks per chunk times line segments in the vectorised crossing test (memory bound).
CROSSING_CHUNK_CELLS = 2_000_000

CROSSING_RULES = ("any", "beyond")


def _vec(a, name):
    a = np.asarray(a, dtype=np.float64).ravel()
    if not np.all(np.isfinite(a)):
        raise ValueError("{} must hold finite numbers".format(name))
    return a


def _weights(weights, n, name="weights"):
    if weights is None:
        return np.ones(n)
    w = _vec(weights, name)
    if w.size != n:
        raise ValueError("{} must have one value per block ({} != {})".format(name, w.size, n))
    if np.any(w < 0):
        raise ValueError("{} must not be negative".format(name))
    return w


def weighted_centre(x, y, weights):
    """(x, y) of the points weighted by ``weights`` (arrays of one length, the weights summing
    to more than 0): the one computation of every centre of gravity and release centroid."""
    w = np.asarray(weights, dtype=np.float64)
    total = w.sum()
    return float(np.dot(w, x) / total), float(np.dot(w, y) / total)


def deposit_runout(stops, releases):
    """(x, y, distance) of the mass-weighted centre of gravity of the pieces that stopped on
    the DEM (``stops``: a SimulationResult.stops) and its horizontal distance (m) from the
    volume-weighted centroid of ``releases`` (a rockfall.Releases); None if none stopped."""
    keep = stops["status"] == 0
    mass = stops["mass_kg"][keep]
    if not mass.size or not mass.sum() > 0:
        return None
    cx, cy = weighted_centre(stops["x"][keep], stops["y"][keep], mass)
    rx, ry = weighted_centre(releases.x, releases.y, releases.volume)
    return cx, cy, math.hypot(cx - rx, cy - ry)


def centre_of_gravity(x, y, weights=None):
    """Mass-weighted centre of gravity (x, y) of the stop points.

    With one rock density for all blocks, volumes are proportional to masses and serve as
    weights. ValueError if there are no points or the weights sum to zero.
    """
    x = _vec(x, "x")
    y = _vec(y, "y")
    if x.size == 0 or x.size != y.size:
        raise ValueError("centre of gravity needs at least one point with x and y")
    w = _weights(weights, x.size)
    total = w.sum()
    if not total > 0:
        raise ValueError("the weights (volumes) sum to zero: no centre of gravity")
    return weighted_centre(x, y, w)


def runout(stop_x, stop_y, release_x, release_y):
    """Horizontal distance (m) from the release point(s) to each stop point.

    ``release_x``/``release_y`` are scalars (one release centroid) or one value per block.
    """
    sx = _vec(stop_x, "stop_x")
    sy = _vec(stop_y, "stop_y")
    return np.hypot(sx - np.asarray(release_x, dtype=np.float64),
                    sy - np.asarray(release_y, dtype=np.float64))


def histogram_edges(values, bin_width, start=0.0):
    """Bin edges of width ``bin_width`` from ``start`` covering all ``values`` (at least one
    bin). Shared by simulated and field histograms so that they compare bin for bin."""
    v = _vec(values, "values")
    if not bin_width > 0:
        raise ValueError("bin width must be positive (got {})".format(bin_width))
    top = max(float(v.max()) if v.size else start, start)
    n = int(np.floor((top - start) / bin_width)) + 1
    return start + bin_width * np.arange(n + 1)


def runout_histogram(runouts, edges, weights=None):
    """Counts (or summed weights) of blocks per runout bin; edges from
    :func:`histogram_edges`. Returns a float array of len(edges) - 1."""
    r = _vec(runouts, "runout")
    w = _weights(weights, r.size)
    counts, _ = np.histogram(r, bins=np.asarray(edges, dtype=np.float64), weights=w)
    return counts.astype(np.float64)


@dataclass(frozen=True)
class Dispersion:
    """Spread of the deposit about its centre of gravity, in the frame of travel.

    ``direction``: unit vector (dx, dy) of the mean direction of travel;
    ``lateral_std_m``: weighted standard deviation across it (the lateral dispersion);
    ``lateral_width_m``: weighted 5 %-95 % range across it;
    ``longitudinal_std_m``: weighted standard deviation along it.
    All NaN when the mean displacement is zero (no direction of travel).
    """

    direction: tuple
    lateral_std_m: float
    lateral_width_m: float
    longitudinal_std_m: float


def weighted_quantile(values, q, weights=None):
    """Quantile(s) ``q`` in [0, 1] of ``values`` with non-negative ``weights`` (linear
    interpolation on the mid-points of the cumulative weights)."""
    v = _vec(values, "values")
    w = _weights(weights, v.size)
    if v.size == 0 or not w.sum() > 0:
        return np.full(np.shape(q), np.nan)
    order = np.argsort(v, kind="stable")
    v, w = v[order], w[order]
    cw = (np.cumsum(w) - 0.5 * w) / w.sum()
    return np.interp(q, cw, v)


def lateral_dispersion(stop_x, stop_y, release_x, release_y, weights=None):
    """Lateral dispersion of the deposit across the mean direction of travel.

    The mean direction of travel is the weighted mean displacement from the release point(s)
    (scalars: one release centroid, or one per block) to the stop points, normalised. Each
    stop point is then expressed about the weighted centre of gravity in that frame: the
    component across the direction measures how far the trajectories spread sideways
    (the paper's fourth criterion), the component along it the spread in runout.
    """
    sx = _vec(stop_x, "stop_x")
    sy = _vec(stop_y, "stop_y")
    if sx.size == 0 or sx.size != sy.size:
        raise ValueError("lateral dispersion needs at least one stop point with x and y")
    w = _weights(weights, sx.size)
    if not w.sum() > 0:
        raise ValueError("the weights (volumes) sum to zero: no dispersion")
    rx = np.broadcast_to(np.asarray(release_x, dtype=np.float64), sx.shape)
    ry = np.broadcast_to(np.asarray(release_y, dtype=np.float64), sy.shape)
    dx = np.dot(w, sx - rx) / w.sum()
    dy = np.dot(w, sy - ry) / w.sum()
    length = np.hypot(dx, dy)
    if length < MIN_TRAVEL_M:
        nan = float("nan")
        return Dispersion((nan, nan), nan, nan, nan)
    ux, uy = dx / length, dy / length
    cx, cy = centre_of_gravity(sx, sy, w)
    along = (sx - cx) * ux + (sy - cy) * uy
    # Across: positive to the left of the direction of travel.
    across = -(sx - cx) * uy + (sy - cy) * ux
    lat_std = float(np.sqrt(np.dot(w, across ** 2) / w.sum()))
    lon_std = float(np.sqrt(np.dot(w, along ** 2) / w.sum()))
    q05, q95 = weighted_quantile(across, [0.05, 0.95], w)
    return Dispersion((float(ux), float(uy)), lat_std, float(q95 - q05), lon_std)


def _line_segments(lines):
    """(M, 4) array x0, y0, x1, y1 of the segments of polylines, and a bool array telling
    which segment is the last of its polyline (its end vertex belongs to it)."""
    segs = []
    last = []
    for part in lines:
        v = np.asarray(part, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] < 2 or v.shape[0] < 2:
            raise ValueError("a reference line part needs at least two (x, y) vertices")
        if not np.all(np.isfinite(v[:, :2])):
            raise ValueError("reference line vertices must be finite numbers")
        s = np.hstack([v[:-1, :2], v[1:, :2]])
        segs.append(s)
        flag = np.zeros(len(s), dtype=bool)
        flag[-1] = True
        last.append(flag)
    if not segs:
        raise ValueError("the reference line has no segments")
    return np.vstack(segs), np.concatenate(last)


def segment_crossings(start_x, start_y, end_x, end_y, lines):
    """Number of times each straight segment start -> end intersects the polylines.

    ``lines``: a sequence of (K, 2) vertex arrays (the parts of a (multi)line layer). ``start``
    may be scalars (one release centroid) or per block. Vectorised with numpy (blocks x line
    segments, chunked). Conventions that keep counts exact at shared vertices: a line segment
    owns its start vertex, not its end vertex (except the last segment of a part), so a path
    through a vertex counts once; parallel (and collinear) pairs do not count.
    """
    ex = _vec(end_x, "end_x")
    ey = _vec(end_y, "end_y")
    sx = np.broadcast_to(np.asarray(start_x, dtype=np.float64), ex.shape)
    sy = np.broadcast_to(np.asarray(start_y, dtype=np.float64), ey.shape)
    segs, last = _line_segments(lines)
    qx, qy = segs[:, 0], segs[:, 1]
    sdx, sdy = segs[:, 2] - qx, segs[:, 3] - qy
    counts = np.zeros(ex.size, dtype=np.int64)
    chunk = max(1, CROSSING_CHUNK_CELLS // max(1, len(segs)))
    for lo in range(0, ex.size, chunk):
        hi = min(ex.size, lo + chunk)
        px, py = sx[lo:hi, None], sy[lo:hi, None]
        rdx, rdy = ex[lo:hi, None] - px, ey[lo:hi, None] - py
        denom = rdx * sdy - rdy * sdx
        wx, wy = qx[None, :] - px, qy[None, :] - py
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (wx * sdy - wy * sdx) / denom     # along the block path
            u = (wx * rdy - wy * rdx) / denom     # along the line segment
        hit = ((denom != 0) & (t >= 0) & (t <= 1) & (u >= 0)
               & ((u < 1) | ((u <= 1) & last[None, :])))
        counts[lo:hi] = hit.sum(axis=1)
    return counts


def crossing_mask(start_x, start_y, end_x, end_y, lines, rule="any"):
    """Which blocks crossed the reference line.

    The stop-point layer does not keep trajectories, so the straight segment from a block's
    release point to its stop point stands for its path. ``rule``:
    "any": the segment intersects the line at least once (the block passed over the line);
    "beyond": an odd number of intersections, i.e. the block stopped on the far side of the
    line, as the paper's Fig. 12 counts the blocks stopped below the forest road. The two agree
    for a line that crosses the path once, such as a road across the slope.
    """
    if rule not in CROSSING_RULES:
        raise ValueError("crossing rule must be one of {} (got {!r})".format(CROSSING_RULES, rule))
    n = segment_crossings(start_x, start_y, end_x, end_y, lines)
    return n > 0 if rule == "any" else (n % 2) == 1


def volume_distribution(volumes):
    """Cumulative number of blocks of at least V against V (the RBSD of Figs. 13 and 15).

    Returns (v, n_ge, p_ge): the distinct volumes ascending, the number of blocks with volume
    >= v, and that number relative to the total (P_i of Eq. 5).
    """
    v = _vec(volumes, "volumes")
    if v.size == 0:
        return np.empty(0), np.empty(0, dtype=np.int64), np.empty(0)
    values, counts = np.unique(v, return_counts=True)
    n_ge = np.cumsum(counts[::-1])[::-1]
    return values, n_ge.astype(np.int64), n_ge / float(v.size)


def crossing_summary(volumes, crossed, volume_cut=0.5, field=None):
    """One row of the paper's Table 2 for a run (or the field inventory).

    ``volumes`` of all blocks of the run, ``crossed`` the bool mask of those crossing the
    line, ``volume_cut`` (m3): blocks strictly above it are counted apart, as the paper's
    "> 0.5 m3". ``field``: the summary of the field inventory (a dict from this function) to
    compute the volume variation against, or None.

    Keys: total_crossing, crossing_above_cut, total_blocks, crossing_pct_above_cut (100 x
    crossing_above_cut / total_blocks; the paper's Table 2 column labelled "%" equals this value
    times 10, i.e. it is per mille: 25 / 60066 = 0.042 %, printed 0.42), crossing_volume_m3
    (all crossing blocks), crossing_volume_above_cut_m3, volume_variation_pct (100 x (crossing
    volume above cut - field's) / field's; the field inventory holds only blocks above the cut,
    so the volumes above the cut are the ones compared; NaN without field data).
    """
    v = _vec(volumes, "volumes")
    c = np.asarray(crossed, dtype=bool).ravel()
    if c.size != v.size:
        raise ValueError("crossed must have one value per block ({} != {})".format(c.size, v.size))
    above = v > volume_cut
    n = int(v.size)
    n_cross_above = int(np.sum(c & above))
    vol_above = float(v[c & above].sum())
    out = {
        "total_crossing": int(c.sum()),
        "crossing_above_cut": n_cross_above,
        "total_blocks": n,
        "crossing_pct_above_cut": 100.0 * n_cross_above / n if n else float("nan"),
        "crossing_volume_m3": float(v[c].sum()),
        "crossing_volume_above_cut_m3": vol_above,
        "volume_variation_pct": float("nan"),
    }
    if field is not None:
        ref = field["crossing_volume_above_cut_m3"]
        if ref > 0:
            out["volume_variation_pct"] = 100.0 * (vol_above - ref) / ref
    return out
