"""Propagation of pieces (lumped mass): released blocks and their fragments, one piece per
parallel iteration.

One piece is one task, from its release (or birth) to its stop or its breakage. A piece that
breaks writes its fragments into its own slice of a buffer of new tasks; the caller
(rockfall.simulate) numbers them and runs them as the next wave of tasks, so the fragments of
one breaking block spread over all threads. Every output goes into the task's own slices of
flat buffers (its stop record, raster cell records, path vertices, fragments). A task that
needs more room than its slice still finishes and reports how much it needed; the caller
re-runs it with exactly that room (the simulation is deterministic, so the re-run is
identical). Results depend only on the seed, the block and the piece (see kernel.rng), never
on the threads or the order of the tasks.
"""
import math

import numpy as np
from numba import njit, prange

from .rng import (BREAK_CRITERION, CONE_AZIMUTH, CONE_POLAR, FRAGMENT_VOLUME, REBOUND_N,
                  REBOUND_T, ROUGHNESS, TREE_DBH, TREE_OFFSET, TREE_PATH, VARIABILITY,
                  piece_key, uniform, uniform_open0)
from ..barriers import (BROKE_THROUGH as X_BROKE, CROSSED as X_CROSSED, KIND_EVALUATION,
                        PASSED_OVER as X_OVER, STOPPED as X_STOPPED)
from ..config import J_PER_KJ
from ..coverage import ROUGHNESS_SHARES
from .terrain import cell_index, surface, unit_normal

# indices into the float64 parameter vector `prm` (see rockfall/simulate.py::_param_vector)
P_G = 0
P_DENSITY = 1
P_VARIATION = 2
P_SIZE_EFFECT = 3
P_VSTOP = 4
P_ROLLING = 5
P_FRAGMENTATION = 6
P_ETHRESHOLD_J = 7
P_PBR = 8
P_CB = 9
P_C = 10
P_B = 11
P_HALF_CONE = 12
P_MAX_PIECES = 13
P_MAX_IMPACTS = 14
P_MAX_TIME = 15
P_MAX_PATH = 16
P_CONTACT_STEP = 17
P_TOL = 18
P_ROLL_VN = 19
P_CONTACT_IMPACT_VN = 20
P_REF_VOLUME = 21
P_SIZE_DECADES = 22
P_CEILING = 23
P_MAX_CONTACT_STEPS = 24
P_RECORD_VERTICES = 25
P_VERTEX_SPACING = 26
P_TAKEOFF_ANGLE = 27
P_HOLLOW_STEPS = 28
P_SPEED_FLOOR = 29
P_ZERO_RUN_MAX = 30
P_ZERO_FLIGHTS_MAX = 31
P_BOUNDARY_TOL = 32
P_TURN_BACK = 33
P_TINY = 34
P_LOOP_PASSES = 35
P_ROUGHNESS = 36
P_FRICTION_VARIATION = 37
P_MAX_TILT = 38
P_OBSTACLE_SPACING = 39
P_BARRIER_SHARE = 40
P_TREE_HEIGHT = 41
P_TREE_A = 42
P_TREE_B = 43
P_TREE_CENTRAL = 44
P_TREE_DEFLECTION = 45
P_WALK_PATCHES = 46
N_PARAMS = 47

# stop reasons (rockfall.STATUS_NAMES): LEFT_DEM is the DEM's edge or outline (nodata
# connected to its border), NODATA a hole inside it (nodata code 2, rockfall.terrain),
# BARRIER held by a barrier (rockfall.barriers), TREE stopped by a tree (rockfall.forest)
STOPPED = 0
LEFT_DEM = 1
LIMIT = 2
NODATA = 3
BARRIER = 4
TREE = 5

#: X_LINE of a tree-impact record (the crossing records' buffer holds them too): its X_DIR
#: column is the trunk's diameter (cm), X_ANGLE the deflection (deg, signed), X_OUTCOME
#: X_STOPPED (the tree stopped the piece) or X_BROKE (it went on)
TREE_RECORD = -1
#: fly's outcome `acted` when the flight ends at a tree (rather than at a barrier)
TREE_MET = 100

# columns of a task (a piece to propagate: its state at release or birth). S_ROOT: the index
# of its released block in the roots; S_BUDGET: the final pieces it may end as at most (its
# share of MAX_FRAGMENTS); S_PIECE is -1 in a fragment written by breakage (the caller
# numbers the fragments of a block in the order of their birth, wave by wave)
S_X, S_Y, S_Z, S_VX, S_VY, S_VZ, S_VOL, S_TIME, S_PATH, S_IMPACTS = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9
S_PIECE, S_PARENT, S_GEN, S_BIRTH_E, S_FROZEN, S_ROOT, S_BUDGET = 10, 11, 12, 13, 14, 15, 16
S_COLS = 17

# columns of a task's counts (see run_pieces)
C_FINAL, C_CELLS, C_VERTS, C_SPAWN, C_BROKEN, C_CAPPED, C_ZERO, C_CROSS = 0, 1, 2, 3, 4, 5, 6, 7
N_COUNTS = 8

# columns of a crossing record (a piece crossing a barrier or an evaluation line, see
# rockfall.barriers): line, position (z: the piece's), passing height (m), speed (m/s),
# kinetic energy at the line and after it (kJ), angle of the path to the line (deg),
# outcome (rockfall.barriers.OUTCOME_NAMES), direction (+1 from the line's left), time (s)
X_LINE, X_X, X_Y, X_Z, X_HEIGHT, X_SPEED, X_ENERGY, X_RESIDUAL = 0, 1, 2, 3, 4, 5, 6, 7
X_ANGLE, X_OUTCOME, X_DIR, X_TIME = 8, 9, 10, 11
X_COLS = 12

# mode of a piece
FLY = 0
CONTACT = 1
DONE = 2

#: the cumulative shares of the obstacle heights rg70, rg20 (rg10: the rest)
RG_SHARE_1 = ROUGHNESS_SHARES[0]
RG_SHARE_2 = ROUGHNESS_SHARES[0] + ROUGHNESS_SHARES[1]

#: kinetic energies are in J in the kernel and in kJ in its records
J_TO_KJ = 1.0 / J_PER_KJ
KJ_PER_HALF_V2 = 0.5 * J_TO_KJ  # kinetic energy (kJ) per kg and squared speed


@njit(cache=True)
def size_factor(volume, prm):
    """Restitution grows slightly with block size (paper section 3.1 states the effect, not
    the law): r(V) = r0 f(V), f(V) = 1 + s tanh(log10(V / Vref) / D): monotone, within
    1 +- s, 1 at Vref. It depends on the piece only, so it is computed once per piece."""
    return 1.0 + prm[P_SIZE_EFFECT] * math.tanh(math.log10(volume / prm[P_REF_VOLUME])
                                                / prm[P_SIZE_DECADES])


@njit(cache=True)
def sized(r0, factor, prm):
    """r0 times the size factor, never raised above the ceiling (unless r0 itself is)."""
    ceiling = max(prm[P_CEILING], r0)
    return min(r0 * factor, ceiling)


@njit(cache=True)
def size_law(r0, volume, prm):
    """The size law r(V) of size_factor and sized, for one coefficient and one volume."""
    return sized(r0, size_factor(volume, prm), prm)


@njit(cache=True)
def restitution(r0, factor, variation, u, prm):
    """The coefficient of one impact: the table value r0 times the size factor, times the
    stochastic perturbation 1 + variation (2u - 1) (paper section 4.2), and only then held
    under the ceiling (unless r0 itself is above it) and above 0: the perturbation can never
    lift a coefficient to 1 (no loss) from a table value under the ceiling (docs/model.md,
    "Gaps the paper leaves")."""
    r = r0 * factor
    if variation > 0.0:
        r *= 1.0 + variation * (2.0 * u - 1.0)
    return max(0.0, min(r, max(prm[P_CEILING], r0)))


@njit(cache=True)
def record_cell(cell, energy, height, piece, rec_cell, rec_piece, rec_e, rec_h, start, cap,
                count, last_cell):
    """One record of a cell crossed by a piece, with its energy (kJ) and passing height (m);
    a record of the same cell as the last one is merged into it (max). Returns (count,
    last_cell); writes only while count < cap (the caller re-runs blocks that overflow)."""
    if cell == last_cell and count > 0:
        if count <= cap:
            k = start + count - 1
            if energy > rec_e[k]:
                rec_e[k] = energy
            if height > rec_h[k]:
                rec_h[k] = height
    else:
        if count < cap:
            k = start + count
            rec_cell[k] = cell
            rec_piece[k] = piece
            rec_e[k] = energy
            rec_h[k] = height
        count += 1
        last_cell = cell
    return count, last_cell


@njit(cache=True)
def record_segment(x0, y0, x1, y1, energy, height, piece, x_min, y_max, cw, ch, r0, c0, rows,
                   cols, rec_cell, rec_piece, rec_e, rec_h, start, cap, count, last_cell):
    """Record every cell the segment (x0, y0)-(x1, y1) crosses (Amanatides-Woo grid walk), with
    the piece's energy (kJ) and passing height (m). Consecutive records of the same cell are
    merged (max). Returns (count, last_cell); writes only while count < cap."""
    # grid coordinates of the window (origin of the whole grid, minus the window's offset)
    u0 = (x0 - x_min) / cw - c0
    v0 = (y_max - y0) / ch - r0
    u1 = (x1 - x_min) / cw - c0
    v1 = (y_max - y1) / ch - r0
    j = int(math.floor(u0))
    i = int(math.floor(v0))
    j_end = int(math.floor(u1))
    i_end = int(math.floor(v1))
    step_i, step_j, t_i, t_j, t_di, t_dj = grid_walk_start(u0, v0, u1 - u0, v1 - v0, i, j)
    n_steps = abs(j_end - j) + abs(i_end - i)
    for s in range(n_steps + 1):
        if 0 <= i < rows and 0 <= j < cols:
            count, last_cell = record_cell(i * cols + j, energy, height, piece, rec_cell,
                                           rec_piece, rec_e, rec_h, start, cap, count,
                                           last_cell)
        if s == n_steps:
            break
        i, j, t_i, t_j = grid_walk_next(i, j, t_i, t_j, step_i, step_j, t_di, t_dj)
    return count, last_cell


@njit(cache=True)
def grid_walk_start(u0, v0, du, dv, i, j):
    """The start of a walk over the cells of grid coordinates (u, v) along the segment from
    (u0, v0) in cell (i, j) by (du, dv) (Amanatides-Woo): (step_i, step_j, t_i, t_j, t_di,
    t_dj), the steps of row and column, the segment's fractions at its next row and column
    boundaries and between two of them (1e300: none)."""
    step_j = 1 if du > 0 else -1
    step_i = 1 if dv > 0 else -1
    if du != 0.0:
        t_dj = abs(1.0 / du)
        t_j = ((j + 1 - u0) if du > 0 else (u0 - j)) * t_dj
    else:
        t_dj = 1e300
        t_j = 1e300
    if dv != 0.0:
        t_di = abs(1.0 / dv)
        t_i = ((i + 1 - v0) if dv > 0 else (v0 - i)) * t_di
    else:
        t_di = 1e300
        t_i = 1e300
    return step_i, step_j, t_i, t_j, t_di, t_dj


@njit(cache=True)
def grid_walk_next(i, j, t_i, t_j, step_i, step_j, t_di, t_dj):
    """The walk's next cell across the nearer boundary: (i, j, t_i, t_j)."""
    if t_j < t_i:
        return i, j + step_j, t_i, t_j + t_dj
    return i + step_i, j, t_i + t_di, t_j


@njit(cache=True)
def record_vertex(x, y, z, piece, vx_out, vy_out, vz_out, v_piece, start, cap, count):
    if count < cap:
        k = start + count
        vx_out[k] = x
        vy_out[k] = y
        vz_out[k] = z
        v_piece[k] = piece
    return count + 1


@njit(cache=True)
def first_root(c, b, a, length):
    """The first s in [0, length] at which f(s) = c + b s + a s^2 reaches 0 from above
    (c >= 0), or -1.0 if f stays positive on [0, length]. With c = 0 the block starts on
    the ground: it is airborne only if f rises (b > 0, or b = 0 and a > 0). Roots from the
    numerically stable form of the quadratic formula."""
    if c <= 0.0:
        if b > 0.0 or (b == 0.0 and a > 0.0):
            if a < 0.0:
                s = -b / a
                if s <= length:
                    return s
            return -1.0
        return 0.0
    if a == 0.0:
        if b < 0.0:
            s = -c / b
            if s <= length:
                return s
        return -1.0
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return -1.0
    sq = math.sqrt(disc)
    q = -0.5 * (b + sq) if b >= 0.0 else -0.5 * (b - sq)
    r1 = q / a
    r2 = c / q
    s = min(r1, r2)
    if s < 0.0:
        s = max(r1, r2)
    if s < 0.0 or s > length:
        return -1.0
    return s


@njit(cache=True)
def parabola_length(vh, vz0, t, g):
    """Arc length of the flight parabola over [0, t]: horizontal speed vh, vertical speed
    vz0 - g s (closed form of the integral of the speed)."""
    w0 = vz0
    w1 = vz0 - g * t
    if vh <= 0.0:
        # a vertical flight: |w| integrated, through the apex if it lies inside
        if w0 * w1 >= 0.0:
            return abs(w0 * w0 - w1 * w1) / (2.0 * g)
        return (w0 * w0 + w1 * w1) / (2.0 * g)
    s0 = math.sqrt(vh * vh + w0 * w0)
    s1 = math.sqrt(vh * vh + w1 * w1)
    # asinh(w / vh) = sign(w) log((|w| + sqrt(vh^2 + w^2)) / vh), without cancellation; the
    # difference of the two in one log where w keeps its sign (w1 <= w0: rising, or falling,
    # the whole flight, as every short hop does), in two through the apex
    p0 = abs(w0) + s0
    p1 = abs(w1) + s1
    if w1 >= 0.0:
        d = math.log(p0 / p1)
    elif w0 < 0.0:
        d = math.log(p1 / p0)
    else:
        d = math.log(p0 / vh) + math.log(p1 / vh)
    return 0.5 * (w0 * s0 - w1 * s1 + vh * vh * d) / g


@njit(cache=True)
def patch_at(dem, nodata, i, j):
    """The bilinear patch (i, j) of the window, corners at the centres of cells (i, j),
    (i, j + 1), (i + 1, j), (i + 1, j + 1): h = z00 + ca u + cb v + cc u v for u, v in
    [0, 1] (u eastwards, v southwards). Returns (usable, hole, z00, ca, cb, cc): not usable
    off the window or with a nodata corner; hole when that corner is in a hole inside the DEM
    (nodata code 2)."""
    rows, cols = dem.shape
    if i < 0 or j < 0 or i > rows - 2 or j > cols - 2:
        return False, False, 0.0, 0.0, 0.0, 0.0
    if nodata[i, j] or nodata[i, j + 1] or nodata[i + 1, j] or nodata[i + 1, j + 1]:
        hole = (nodata[i, j] == 2 or nodata[i, j + 1] == 2 or nodata[i + 1, j] == 2
                or nodata[i + 1, j + 1] == 2)
        return False, hole, 0.0, 0.0, 0.0, 0.0
    z00 = dem[i, j]
    return (True, False, z00, dem[i, j + 1] - z00, dem[i + 1, j] - z00,
            dem[i + 1, j + 1] - dem[i + 1, j] - dem[i, j + 1] + z00)


@njit(cache=True)
def fly(x, y, z, vx, vy, vz, mass, piece, dem, nodata, x_min, y_max, cw, ch, r0, c0, g,
        rec_cell, rec_piece, rec_e, rec_h, cstart, ccap, n_cells, last_cell,
        record_vertices, vertex_spacing, since_vertex, vx_out, vy_out, vz_out, v_piece,
        vstart, vcap, n_verts, given, kw_in, kq_in, lift, fences, crossed, xs, n_cross,
        time, share, forest, d_piece, h_tree, tree_left):
    """One flight from (x, y, z) with velocity (vx, vy, vz) on the exact parabola, to the
    first contact with the bilinear terrain, to the edge of the usable terrain or to a barrier
    that acts on it in the air.

    The ground track of a flight is a straight line, so it is walked (Amanatides-Woo) over
    the grid of half cells: each half cell lies in one raster cell and in one bilinear patch
    (cell centres at its corners). Inside a patch the terrain height along the track is a
    quadratic in time, and so is the parabola: the clearance f(t) = z(t) - h(x(t), y(t)) is
    a quadratic on every half cell, and its first root there is the contact, in closed form.
    No time step, no tolerance: the contact is exact to rounding, and no bump is stepped
    over. Every raster cell crossed gets one record with the largest kinetic energy (kJ)
    and clearance (m) over its part of the flight (the maxima of the quadratics).

    A take-off from the contact phase passes the half cell it starts in (given, kw_in, kq_in:
    the one ahead at a slope break, which decides the flight, however the start's
    coordinates round) and, when the velocity is tangent to the ground and the patch curves
    away faster than the parabola (lift), a clearance that does not start downwards.

    Barriers and evaluation lines (fences; crossed, xs, n_cross: the lines the piece has
    crossed, its crossing records and their count; time: its time at the start; share:
    BARRIER_RESIDUAL_SHARE) are met where the ground track crosses them, in the half cells
    of the raster cells they pass near (flight_crossings: exact, in time order); the first
    barrier that acts ends the flight there (cut), so nothing is recorded beyond it.

    Trees (forest: the stand of every cell, rockfall.forest, or None; d_piece: the piece's
    diameter, m; h_tree: TREE_IMPACT_HEIGHT; tree_left: the free-path measure to its next
    tree) are met where the clearance is below h_tree, in closed form on every half cell
    (tree_depth); a tree met ends the flight there (cut, acted TREE_MET).

    Returns (t, hit, hole, cut, acted, e_after, n_cross, n_cells, last_cell, since_vertex,
    n_verts, tree_left): hit is False when the flight leaves the usable terrain (domain edge
    or a patch with a nodata corner) at t; hole is True when that patch has a corner in a
    hole inside the DEM (nodata code 2); cut when a barrier acts at t (acted: its outcome,
    X_STOPPED or X_BROKE; e_after: the energy left, J; hit False) or a tree is met there
    (acted TREE_MET).
    """
    acted = -1
    e_after = 0.0
    rows, cols = dem.shape
    au = vx / cw  # d(u)/dt, u = column coordinate of the patch grid
    av = -vy / ch  # d(v)/dt, v grows southwards
    aw = 2.0 * au  # half-cell coordinates: w = 2 (x - x_min) / cw, q = 2 (y_max - y) / ch
    aq = 2.0 * av
    u0 = (x - x_min) / cw - 0.5  # patch-grid coordinates of the start (whole grid)
    v0 = (y_max - y) / ch - 0.5
    w0 = 2.0 * u0 + 1.0
    q0 = 2.0 * v0 + 1.0
    if given:
        kw = kw_in
        kq = kq_in
    else:
        kw = int(math.floor(w0))
        kq = int(math.floor(q0))
        if aw < 0.0 and kw == w0:
            kw -= 1  # on a boundary, moving into the half cell before it
        if aq < 0.0 and kq == q0:
            kq -= 1
    step_w = 1 if aw > 0.0 else -1
    step_q = 1 if aq > 0.0 else -1
    inv_aw = 1.0 / aw if aw != 0.0 else 0.0
    inv_aq = 1.0 / aq if aq != 0.0 else 0.0
    vh2 = vx * vx + vy * vy
    half_g = 0.5 * g
    e_per_v2 = KJ_PER_HALF_V2 * mass  # kinetic energy (kJ) per squared speed
    lin = 0.0
    a2 = 0.0
    cur = -1  # the raster cell being crossed, with its largest energy and clearance so far
    cur_e = 0.0
    cur_h = 0.0
    pi = -1  # current patch (window row, column)
    pj = -1
    z00 = 0.0
    ca = 0.0
    cb = 0.0
    cc = 0.0
    t_a = 0.0
    t_end = 0.0
    hit = False
    hole = False
    cut = False
    first = True
    lx = x
    ly = y
    lz = z
    while True:
        # the half cell (kq, kw) is crossed from t_a to t_b
        if aw > 0.0:
            tw = (kw + 1 - w0) * inv_aw
        elif aw < 0.0:
            tw = (kw - w0) * inv_aw
        else:
            tw = np.inf
        if aq > 0.0:
            tq = (kq + 1 - q0) * inv_aq
        elif aq < 0.0:
            tq = (kq - q0) * inv_aq
        else:
            tq = np.inf
        t_b = min(tw, tq)
        if t_b < t_a:
            t_b = t_a
        jg = (kw - 1) >> 1  # patch of the whole grid (corners at centres jg, jg + 1)
        ig = (kq - 1) >> 1
        i = ig - r0
        j = jg - c0
        if i != pi or j != pj:
            usable, hole, z00, ca, cb, cc = patch_at(dem, nodata, i, j)
            if not usable:
                # off the usable terrain: the domain's edge or a patch with a nodata corner
                t_end = t_a
                hit = False
                break
            # the patch's parts of the clearance's coefficients that do not depend on t_a
            lin = ca * au + cb * av
            a2 = -half_g - cc * au * av
            pi = i
            pj = j
        # clearance on this half cell: f(s) = f_a + b1 s + a2 s^2, s = t - t_a
        fu = u0 + au * t_a - jg
        fv = v0 + av * t_a - ig
        h_a = z00 + ca * fu + cb * fv + cc * fu * fv
        vz_a = vz - g * t_a
        f_a = z + (vz - half_g * t_a) * t_a - h_a
        b1 = vz_a - (lin + cc * (fu * av + fv * au))
        length = t_b - t_a
        f_e = f_a + (b1 + a2 * length) * length  # clearance at the exit
        if first:
            f_a = max(f_a, 0.0)
            if lift and b1 < 0.0:
                b1 = 0.0  # tangent to the ground (rounding aside), which falls away (a2 > 0)
            f_e = f_a + (b1 + a2 * length) * length
            s = first_root(f_a, b1, a2, length)
            first = False
        elif f_a < 0.0:
            s = 0.0  # the previous half cell ended on the ground (rounding): contact here
        elif f_e > 0.0 and (a2 <= 0.0 or not (b1 < 0.0 and b1 > -2.0 * a2 * length)):
            s = -1.0  # above the ground at both ends, no dip between: no contact (usual case)
        else:
            s = first_root(f_a, b1, a2, length)
        if s >= 0.0:
            end = s
            f_e = 0.0
        elif length == np.inf:
            # cannot happen (a vertical fall always lands), but never loop for ever
            t_end = t_a
            hit = False
            break
        else:
            end = length
        tree_rate = 0.0
        left_before = tree_left
        if forest is not None:
            # (a run without trees passes None: numba compiles that variant without this)
            n_stems = forest[(kq >> 1) - r0, (kw >> 1) - c0, 0]
            if n_stems > 0.0 and vh2 > 0.0:
                # the trunks met below the stems' height on [t_a, t_a + end]: the first
                # ends the flight there
                tree_rate = (n_stems * (d_piece + forest[(kq >> 1) - r0, (kw >> 1) - c0, 1])
                             * math.sqrt(vh2))
                s_tree, used = tree_depth(f_a - h_tree, b1, a2, end, tree_rate, tree_left)
                tree_left -= used
                if s_tree >= 0.0:
                    end = s_tree
                    f_e = f_a + (b1 + a2 * end) * end
                    s = -1.0
                    cut = True
                    acted = TREE_MET
        if fences is not None:
            # (a run without lines passes None: numba compiles that variant without this)
            if fences[5][(kq >> 1) - r0, (kw >> 1) - c0]:
                # a line passes near: its crossings on [t_a, t_a + end]; a barrier that
                # acts ends the flight there
                n_cross, f_acted, f_after, cut_at = flight_crossings(
                    t_a, end, f_a, b1, a2, x, y, z, vx, vy, vz, mass, time, g, fences,
                    crossed, share, xs, n_cross)
                if f_acted >= 0:
                    acted = f_acted
                    e_after = f_after
                    end = cut_at
                    f_e = f_a + (b1 + a2 * end) * end
                    s = -1.0
                    cut = True
                    if tree_rate > 0.0:
                        # before the tree: only the measure up to the barrier is used
                        _s, used = tree_depth(f_a - h_tree, b1, a2, end, tree_rate, np.inf)
                        tree_left = left_before - used
        # largest clearance and kinetic energy on [0, end]: the quadratics' maxima (an apex
        # inside when a2 < 0 and 0 < -b1 / (2 a2) < end)
        f_top = max(f_a, f_e)
        if a2 < 0.0 and b1 > 0.0 and b1 < -2.0 * a2 * end:
            f_top = max(f_top, f_a - b1 * b1 / (4.0 * a2))
        vz_e = vz_a - g * end
        v2 = max(vz_a * vz_a, vz_e * vz_e) + vh2
        # the raster cell of this half cell (inside the window: its patch is); its record
        # is written when the track leaves it (the same records, fewer writes)
        cell = ((kq >> 1) - r0) * cols + (kw >> 1) - c0
        if cell == cur:
            cur_e = max(cur_e, e_per_v2 * v2)
            cur_h = max(cur_h, f_top)
        else:
            if cur >= 0:
                n_cells, last_cell = record_cell(cur, cur_e, cur_h, piece, rec_cell,
                                                 rec_piece, rec_e, rec_h, cstart, ccap,
                                                 n_cells, last_cell)
            cur = cell
            cur_e = e_per_v2 * v2
            cur_h = f_top
        if s >= 0.0:
            t_end = t_a + s
            hit = True
            break
        if cut:
            t_end = t_a + end
            break
        if record_vertices:
            xb = x + vx * t_b
            yb = y + vy * t_b
            zb = z + (vz - half_g * t_b) * t_b
            since_vertex += math.sqrt((xb - lx) ** 2 + (yb - ly) ** 2 + (zb - lz) ** 2)
            lx = xb
            ly = yb
            lz = zb
            if since_vertex >= vertex_spacing:
                since_vertex = 0.0
                n_verts = record_vertex(xb, yb, zb, piece, vx_out, vy_out, vz_out, v_piece,
                                        vstart, vcap, n_verts)
        # into the next half cell
        if tw <= tq:
            kw += step_w
            t_a = tw
        else:
            kq += step_q
            t_a = tq
    # the record of the cell the flight ends in
    if cur >= 0:
        n_cells, last_cell = record_cell(cur, cur_e, cur_h, piece, rec_cell, rec_piece, rec_e,
                                         rec_h, cstart, ccap, n_cells, last_cell)
    return (t_end, hit, hole, cut, acted, e_after, n_cross, n_cells, last_cell, since_vertex,
            n_verts, tree_left)


@njit(cache=True)
def next_crossing(x, y, ux, uy, tau_min, tau_max, seg, seg_line, crossed):
    """The first crossing, at tau in [tau_min, tau_max], of the straight path
    (x + ux tau, y + uy tau) with a barrier or evaluation line segment (seg rows x0, y0, x1,
    y1 of line seg_line) whose line the piece has not crossed yet in that direction
    (crossed[2 line + (direction > 0)] == 0). Returns (tau, segment, direction): segment -1
    when there is none; direction +1 crossing from the line's left to its right (looking
    along the segment), -1 the other way. Equal taus: the first segment."""
    best = np.inf
    best_k = -1
    best_dir = 0
    for k in range(seg.shape[0]):
        ax = seg[k, 0]
        ay = seg[k, 1]
        dx = seg[k, 2] - ax
        dy = seg[k, 3] - ay
        den = dx * uy - ux * dy
        if den == 0.0:
            continue  # parallel: grazing along a line is no crossing
        rx = ax - x
        ry = ay - y
        # x + ux tau = ax + dx s, y + uy tau = ay + dy s (Cramer's rule)
        tau = (dx * ry - dy * rx) / den
        if tau < tau_min or tau > tau_max or tau >= best:
            continue
        s = (ux * ry - uy * rx) / den
        if s < 0.0 or s > 1.0:
            continue
        d = 1 if den < 0.0 else -1
        if crossed[flag_index(seg_line[k], d)] != 0:
            continue
        best = tau
        best_k = k
        best_dir = d
    return best, best_k, best_dir


@njit(cache=True)
def flag_index(line, direction):
    """The entry of a piece's crossing flags for crossing `line` in `direction` (+1 / -1)."""
    return 2 * line + (1 if direction > 0 else 0)


@njit(cache=True)
def meet_line(k, d, x, y, z, hc, v2, mass, ux, uy, time, fences, crossed, share, xs,
              n_cross):
    """A piece meets the line of segment k in direction d at (x, y, z), passing height hc,
    speed squared v2, along the horizontal path (ux, uy), at time `time`: marked as crossed,
    its outcome (crossing_outcome) recorded (record_crossing). Returns (n_cross, outcome,
    energy after, J)."""
    seg, seg_line, cap, height, kind, _near = fences
    xrec, xstart, xcap = xs
    line = seg_line[k]
    crossed[flag_index(line, d)] = 1
    out, e_res = crossing_outcome(kind[line], height[line], cap[line], share, hc,
                                  0.5 * mass * v2)
    n_cross = record_crossing(xrec, xstart, xcap, n_cross, line, x, y, z, hc, v2, mass, e_res,
                              ux, uy, seg, k, out, d, time)
    return n_cross, out, e_res


@njit(cache=True)
def crossing_outcome(kind, height, capacity_j, share, hc, e):
    """What a line does to a piece crossing it at passing height hc (m) with kinetic energy e
    (J): (outcome, energy after, J). An evaluation line records it (crossed); a barrier lets a
    piece above its height pass over; below it, it holds a piece with e up to its capacity
    (stopped) and takes its capacity from a faster one, which keeps the share `share` of the
    rest (broke through: s (E - C), rockfall.barriers)."""
    if kind == KIND_EVALUATION:
        return X_CROSSED, e
    if hc >= height:
        return X_OVER, e
    if e <= capacity_j:
        return X_STOPPED, 0.0
    return X_BROKE, share * (e - capacity_j)


@njit(cache=True)
def record_crossing(xrec, xstart, xcap, n_cross, line, x, y, z, hc, v2, mass, e_after, ux, uy,
                    seg, k, outcome, direction, time):
    """One crossing record (X_* columns) in the piece's slice of xrec, if there is room (the
    caller runs a piece that needs more again). Returns the piece's crossing count."""
    if n_cross < xcap:
        r = xstart + n_cross
        dx = seg[k, 2] - seg[k, 0]
        dy = seg[k, 3] - seg[k, 1]
        norm = math.sqrt((dx * dx + dy * dy) * (ux * ux + uy * uy))
        sin_a = abs(dx * uy - dy * ux) / norm if norm > 0.0 else 0.0
        xrec[r, X_LINE] = line
        xrec[r, X_X] = x
        xrec[r, X_Y] = y
        xrec[r, X_Z] = z
        xrec[r, X_HEIGHT] = hc
        xrec[r, X_SPEED] = math.sqrt(v2)
        xrec[r, X_ENERGY] = KJ_PER_HALF_V2 * mass * v2
        xrec[r, X_RESIDUAL] = J_TO_KJ * e_after
        xrec[r, X_ANGLE] = math.degrees(math.asin(min(1.0, sin_a)))
        xrec[r, X_OUTCOME] = outcome
        xrec[r, X_DIR] = direction
        xrec[r, X_TIME] = time
    return n_cross + 1


@njit(cache=True)
def flight_crossings(t_a, end, f_a, b1, a2, x, y, z, vx, vy, vz, mass, time, g, fences,
                     crossed, share, xs, n_cross):
    """The lines a flight from (x, y, z), velocity (vx, vy, vz), crosses on [t_a, t_a + end]
    (one half cell of fly: its clearance there f_a + b1 s + a2 s^2, s = t - t_a), in time
    order, recorded and marked, until the first barrier that acts on it: where its straight
    ground track meets them, the parabola's height and the clearance in closed form.
    Returns (n_cross, outcome, e_after (J), s): outcome -1 when no barrier acts; s its time
    in the half cell."""
    t_last = t_a
    while True:
        tau, k, d = next_crossing(x, y, vx, vy, t_last, t_a + end, fences[0], fences[1],
                                  crossed)
        if k < 0:
            break
        t_last = tau
        sc = min(max(tau - t_a, 0.0), end)
        vzc = vz - g * tau
        n_cross, out, e_res = meet_line(
            k, d, x + vx * tau, y + vy * tau, z + (vz - 0.5 * g * tau) * tau,
            max(f_a + (b1 + a2 * sc) * sc, 0.0), vx * vx + vy * vy + vzc * vzc, mass, vx, vy,
            time + tau, fences, crossed, share, xs, n_cross)
        if out == X_STOPPED or out == X_BROKE:
            return n_cross, out, e_res, sc
    return n_cross, -1, 0.0, end


@njit(cache=True)
def step_crossings(x, y, x1, y1, v2a, v2b, mass, time, dt, jg, ig, z00, ca, cb, cc, geo,
                   fences, crossed, prm, xs, n_cross):
    """The lines a contact step from (x, y) to (x1, y1) crosses (its chord; speed squared
    v2a at its start, v2b at its end, linear in between as in the step's energy balance),
    in order along it, recorded and marked, until the first barrier that acts on the piece.
    Returns (fraction of the step, outcome, e_after (J), n_cross): outcome -1 and fraction 1
    when no barrier acts."""
    x_min, y_max, cw, ch, r0, c0 = window(geo)
    ux = x1 - x
    uy = y1 - y
    f_last = 0.0
    while True:
        f, k, d = next_crossing(x, y, ux, uy, f_last, 1.0, fences[0], fences[1], crossed)
        if k < 0:
            break
        f_last = f
        xc = x + ux * f
        yc = y + uy * f
        zc, _gx, _gy = on_patch(xc, yc, jg, ig, z00, ca, cb, cc, x_min, y_max, cw, ch)
        n_cross, out, e_res = meet_line(
            k, d, xc, yc, zc, 0.0, max(0.0, v2a + (v2b - v2a) * f), mass, ux, uy,
            time + dt * f, fences, crossed, prm[P_BARRIER_SHARE], xs, n_cross)
        if out == X_STOPPED or out == X_BROKE:
            return f, out, e_res, n_cross
    return 1.0, -1, 0.0, n_cross


@njit(cache=True)
def half_cell_at(x, y, dx, dy, x_min, y_max, cw, ch):
    """The half cell (kw, kq) holding (x, y), on a boundary the one that the horizontal
    direction (dx, dy) moves into (half-cell coordinates w = 2 (x - x_min) / cw,
    q = 2 (y_max - y) / ch; q grows southwards)."""
    w = 2.0 * (x - x_min) / cw
    q = 2.0 * (y_max - y) / ch
    kw = int(math.floor(w))
    kq = int(math.floor(q))
    if dx < 0.0 and kw == w:
        kw -= 1
    if dy > 0.0 and kq == q:
        kq -= 1
    return kw, kq


@njit(cache=True)
def exit_time(c, b1, b2, length, turn_back):
    """The first time in [0, length] at which a displacement b1 t + b2 t^2 towards a
    boundary at distance c >= 0 reaches it, or -1.0. On the boundary (c = 0) a motion away
    from it (or none) is no exit, one towards it an exit at once; so is a motion away from it
    that turns back within the fraction turn_back of the step (the rounding of a velocity
    along it; config.CONTACT_TURN_BACK)."""
    if c <= 0.0:
        if b1 > 0.0 or (b1 == 0.0 and b2 > 0.0):
            return 0.0
        if b1 < 0.0 and b2 > 0.0:
            t = -b1 / b2  # back onto it
            if t <= turn_back * length:
                return 0.0
            return t if t <= length else -1.0
        return -1.0
    return first_root(c, -b1, -b2, length)


@njit(cache=True)
def leaving_side(wl, wh, ql, qh, x, y, vx, vy, x_min, y_max, cw, ch, tol):
    """The side (1: w up, 2: w down, 3: q up, 4: q down) through which a horizontal velocity
    (vx, vy) leaves the walk's box [wl, wh] x [ql, qh] (half-cell coordinates: a half cell,
    or a whole patch, see walk_box) at once from (x, y) on its boundary (to tol of a half
    cell, config.HALF_CELL_BOUNDARY_TOLERANCE), or 0."""
    w = 2.0 * (x - x_min) / cw
    q = 2.0 * (y_max - y) / ch
    if vx > 0.0 and wh - w <= tol:
        return 1
    if vx < 0.0 and w - wl <= tol:
        return 2
    if vy < 0.0 and qh - q <= tol:
        return 3
    if vy > 0.0 and q - ql <= tol:
        return 4
    return 0


@njit(cache=True)
def uniform_patch(ig, jg, r0, c0, cls):
    """True when the four raster cells that patch (ig, jg) of the whole grid overlaps (its
    corners are their centres) have the same coverage class: friction and obstacles do not
    change inside the patch, so its contact steps may cross the cells' boundaries (the
    surface is one bilinear patch across them: no slope break lies there). Trees and lines,
    which may differ from cell to cell, are met along each step's chord (stand_need,
    near_line)."""
    i = ig - r0
    j = jg - c0
    k = cls[i, j]
    return cls[i, j + 1] == k and cls[i + 1, j] == k and cls[i + 1, j + 1] == k


@njit(cache=True)
def near_line(near, kw, kq, whole, r0, c0):
    """Does a barrier or an evaluation line pass near the cell of half cell (kw, kq), or with
    `whole` near any of the four cells of its patch (near: the cell flags, fences[5])?"""
    if not whole:
        return near[(kq >> 1) - r0, (kw >> 1) - c0]
    i = ((kq - 1) >> 1) - r0
    j = ((kw - 1) >> 1) - c0
    return near[i, j] or near[i, j + 1] or near[i + 1, j] or near[i + 1, j + 1]


@njit(cache=True)
def stand_need(x0, y0, x1, y1, kw, kq, whole, forest, d_piece, tree_left, x_min, y_max, cw,
               ch, r0, c0):
    """The free-path measure (see fly) that a contact step's chord (x0, y0)-(x1, y1), from half
    cell (kw, kq), uses among the trunks of the cells it crosses: n (d + D) per metre in each
    (n stems per m2 of diameter D, the piece's diameter d); the cell of (kw, kq) alone, or with
    `whole` the cells of its patch, in their order along the chord. Returns (need, frac): frac
    the share of the chord where the measure reaches tree_left (the next tree; need is then
    tree_left), or -1.0."""
    length = math.sqrt((x1 - x0) ** 2 + (y1 - y0) ** 2)
    i = (kq >> 1) - r0
    j = (kw >> 1) - c0
    if not whole:
        n_stems = forest[i, j, 0]
        if n_stems > 0.0:
            need = n_stems * (d_piece + forest[i, j, 1]) * length
            if need >= tree_left and need > 0.0:
                return tree_left, tree_left / need
            return need, -1.0
        return 0.0, -1.0
    # the cells of the patch along the chord (Amanatides-Woo, as record_segment)
    i_lo = ((kq - 1) >> 1) - r0
    j_lo = ((kw - 1) >> 1) - c0
    u0 = (x0 - x_min) / cw - c0
    v0 = (y_max - y0) / ch - r0
    step_i, step_j, t_i, t_j, t_di, t_dj = grid_walk_start(
        u0, v0, (x1 - x_min) / cw - c0 - u0, (y_max - y1) / ch - r0 - v0, i, j)
    t_i = max(t_i, 0.0)
    t_j = max(t_j, 0.0)
    need = 0.0
    f0 = 0.0
    for _ in range(4):
        f1 = min(t_j, t_i, 1.0)
        ic = min(max(i, i_lo), i_lo + 1)
        jc = min(max(j, j_lo), j_lo + 1)
        n_stems = forest[ic, jc, 0]
        if n_stems > 0.0 and f1 > f0:
            rate = n_stems * (d_piece + forest[ic, jc, 1]) * length
            if need + rate * (f1 - f0) >= tree_left:
                return tree_left, f0 + (tree_left - need) / rate
            need += rate * (f1 - f0)
        if f1 >= 1.0:
            break
        f0 = f1
        i, j, t_i, t_j = grid_walk_next(i, j, t_i, t_j, step_i, step_j, t_di, t_dj)
    return need, -1.0


@njit(cache=True)
def walk_box(kw, kq, whole):
    """The box (wl, wh, ql, qh), in half-cell coordinates, that a contact step stays in: the
    half cell (kw, kq), or with `whole` the patch holding it (its 2 x 2 half cells, between
    the centres of the cells: slope breaks lie only on its sides)."""
    if whole:
        wl = ((kw - 1) >> 1) * 2 + 1
        ql = ((kq - 1) >> 1) * 2 + 1
        return wl, wl + 2, ql, ql + 2
    return kw, kw + 1, kq, kq + 1


@njit(cache=True)
def _clamped_floor(c, d, lo, hi):
    """The half cell in [lo, hi - 1] holding half-cell coordinate c; on a boundary the one
    that the direction d (of c's growth) moves into."""
    k = int(math.floor(c))
    if d < 0.0 and k == c:
        k -= 1
    return min(max(k, lo), hi - 1)


@njit(cache=True)
def across(side, wl, wh, ql, qh, x, y, vx, vy, x_min, y_max, cw, ch):
    """The half cell (kw, kq) that a piece on side `side` (1-4, see leaving_side) of the box
    [wl, wh] x [ql, qh] enters beyond it: the next along the side's axis, and along the other
    axis the one within the box's range that holds (x, y) (its velocity deciding on a
    boundary)."""
    if side == 1 or side == 2:
        kq = _clamped_floor(2.0 * (y_max - y) / ch, -vy, ql, qh)
        return (wh if side == 1 else wl - 1), kq
    kw = _clamped_floor(2.0 * (x - x_min) / cw, vx, wl, wh)
    return kw, (qh if side == 3 else ql - 1)


@njit(cache=True)
def cone_direction(axx, axy, axz, cos_half, nx, ny, nz, u_polar, u_azimuth):
    """A unit vector uniform in solid angle inside the cone of half apex angle acos(cos_half)
    around the unit axis (paper section 3.3, Fig. 5): cos(polar) uniform in [cos_half, 1],
    azimuth uniform. A direction into the ground (below the plane of normal n) is folded
    back above it by mirroring in that plane."""
    if abs(axz) < 0.9:
        hx, hy, hz = 0.0, 0.0, 1.0
    else:
        hx, hy, hz = 1.0, 0.0, 0.0
    e1x = axy * hz - axz * hy
    e1y = axz * hx - axx * hz
    e1z = axx * hy - axy * hx
    e1n = math.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
    e1x /= e1n
    e1y /= e1n
    e1z /= e1n
    e2x = axy * e1z - axz * e1y
    e2y = axz * e1x - axx * e1z
    e2z = axx * e1y - axy * e1x
    cos_p = 1.0 - u_polar * (1.0 - cos_half)
    sin_p = math.sqrt(max(0.0, 1.0 - cos_p * cos_p))
    psi = 2.0 * math.pi * u_azimuth
    cps = math.cos(psi)
    sps = math.sin(psi)
    dx = cos_p * axx + sin_p * (cps * e1x + sps * e2x)
    dy = cos_p * axy + sin_p * (cps * e1y + sps * e2y)
    dz = cos_p * axz + sin_p * (cps * e1z + sps * e2z)
    dn = dx * nx + dy * ny + dz * nz
    if dn < 0.0:
        dx -= 2.0 * dn * nx
        dy -= 2.0 * dn * ny
        dz -= 2.0 * dn * nz
    return dx, dy, dz


@njit(cache=True)
def contact_forces(vx, vy, vz, speed, nx, ny, nz, gx, gy, crease, mu, g):
    """Gravity's part along the ground (per unit mass) and the Coulomb friction against it,
    on a patch of unit normal (nx, ny, nz) with friction coefficient mu, or in a crease (a
    concave line where two patches meet, both pushing the block back onto it: crease 1
    along y, 2 along x, of gradient gy or gx): along the line, the rest of the velocity
    absorbed, gravity's part along it, friction of its inclination.
    Returns (vx, vy, vz, speed, gtx, gty, gtz, friction): the velocity (along the crease's
    line in a crease), gravity's tangential part and the friction deceleration."""
    if crease == 0:
        return (vx, vy, vz, speed, g * nz * nx, g * nz * ny, -g + g * nz * nz,
                mu * g * nz)
    if crease == 1:
        lx = 0.0
        ly = 1.0
        lz = gy
    else:
        lx = 1.0
        ly = 0.0
        lz = gx
    nl = math.sqrt(1.0 + lz * lz)
    lx /= nl
    ly /= nl
    lz /= nl
    vl = vx * lx + vy * ly + vz * lz
    return (vl * lx, vl * ly, vl * lz, abs(vl), -g * lz * lx, -g * lz * ly, -g * lz * lz,
            mu * g / nl)


@njit(cache=True)
def contact_acceleration(gtx, gty, gtz, gt, friction, vx, vy, vz, speed, speed_floor):
    """The acceleration of a contact step: gravity's tangential part (gtx, gty, gtz) of
    magnitude gt, less the friction deceleration against the velocity; from rest (speed
    under speed_floor) against gravity's part, on a slope steeper than the friction angle."""
    if speed > speed_floor:
        return (gtx - friction * vx / speed, gty - friction * vy / speed,
                gtz - friction * vz / speed)
    scale = 1.0 - friction / gt
    return gtx * scale, gty * scale, gtz * scale


@njit(cache=True)
def step_duration(x, y, vx, vy, vz, ax, ay, az, speed, wl, wh, ql, qh, crease, x_min, y_max,
                  cw, ch, contact_step, tiny, turn_back):
    """The duration of a contact step under constant acceleration (ax, ay, az) from (x, y)
    in the walk's box: it moves at most contact_step (whether speed or acceleration
    rules), ends at the latest where the velocity's own direction would be slowed to a halt
    (friction turns with the velocity, the constant acceleration of a step does not), and
    where its ground track (a parabola) leaves the walk's box [wl, wh] x [ql, qh] (a half cell
    or a patch, see walk_box; not across a crease's line). Returns (dt, side, capped): side
    1-4 the box's side it leaves by (0: none; 1: w up, 2: w down, 3: q up, 4: q down), capped
    when the halt ends it."""
    amag = math.sqrt(ax * ax + ay * ay + az * az)
    dt = math.sqrt(2.0 * contact_step / (amag + tiny))
    if speed * dt > contact_step:
        dt = contact_step / speed
    va = vx * ax + vy * ay + vz * az
    capped = False
    if va < 0.0 and dt * va < -speed * speed:
        dt = -speed * speed / va
        capped = True
    w = 2.0 * (x - x_min) / cw
    q = 2.0 * (y_max - y) / ch
    dw1 = 2.0 * vx / cw
    dw2 = ax / cw
    dq1 = -2.0 * vy / ch
    dq2 = -ay / ch
    side = 0
    if crease != 1:
        dt, side = _sooner(exit_time(max(wh - w, 0.0), dw1, dw2, dt, turn_back), 1, dt, side)
        dt, side = _sooner(exit_time(max(w - wl, 0.0), -dw1, -dw2, dt, turn_back), 2, dt,
                           side)
    if crease != 2:
        dt, side = _sooner(exit_time(max(qh - q, 0.0), dq1, dq2, dt, turn_back), 3, dt, side)
        dt, side = _sooner(exit_time(max(q - ql, 0.0), -dq1, -dq2, dt, turn_back), 4, dt,
                           side)
    return dt, side, capped


@njit(cache=True)
def _sooner(te, new_side, dt, side):
    """(te, new_side) when the exit time te (-1: none) comes before dt, else (dt, side)."""
    if te >= 0.0 and te < dt:
        return te, new_side
    return dt, side


@njit(cache=True)
def step_end(x, y, vx, vy, ax, ay, dt, side, wl, wh, ql, qh, jg, ig, z00, ca, cb, cc, x_min,
             y_max, cw, ch):
    """Where a contact step of duration dt ends: its ground track's end, put exactly on the
    side of the walk's box [wl, wh] x [ql, qh] it leaves by (side 1-4), in patch (ig, jg) of
    coefficients z00, ca, cb, cc (whole-grid indices). Returns (x1, y1, fu1, fv1, h1):
    position, patch coordinates and height there."""
    x1 = x + (vx + 0.5 * ax * dt) * dt
    y1 = y + (vy + 0.5 * ay * dt) * dt
    if side == 1:
        x1 = x_min + wh * 0.5 * cw
    elif side == 2:
        x1 = x_min + wl * 0.5 * cw
    elif side == 3:
        y1 = y_max - qh * 0.5 * ch
    elif side == 4:
        y1 = y_max - ql * 0.5 * ch
    return patch_point(x1, y1, jg, ig, z00, ca, cb, cc, x_min, y_max, cw, ch)


@njit(cache=True)
def patch_point(x1, y1, jg, ig, z00, ca, cb, cc, x_min, y_max, cw, ch):
    """(x1, y1, fu1, fv1, h1): a point of the patch (jg, ig) of the whole grid with its
    coordinates in the patch and the bilinear height there."""
    fu1 = (x1 - x_min) / cw - 0.5 - jg
    fv1 = (y_max - y1) / ch - 0.5 - ig
    return x1, y1, fu1, fv1, z00 + ca * fu1 + cb * fv1 + cc * fu1 * fv1


@njit(cache=True)
def cut_step(x, y, x1, y1, frac, ds, dt, jg, ig, z00, ca, cb, cc, x_min, y_max, cw, ch):
    """A contact step from (x, y) to (x1, y1) of length ds and duration dt, cut at the share
    `frac` of its chord (a rest, a tree, a barrier or an obstacle there; the energy balance
    is linear along it): (x1, y1, fu1, fv1, h1, ds, dt) of the step's part up to that point,
    on patch (jg, ig) (see patch_point)."""
    x1, y1, fu1, fv1, h1 = patch_point(x + (x1 - x) * frac, y + (y1 - y) * frac, jg, ig, z00,
                                       ca, cb, cc, x_min, y_max, cw, ch)
    return x1, y1, fu1, fv1, h1, ds * frac, dt * frac


@njit(cache=True)
def tangent_velocity(wx, wy, wz, gx, gy):
    """The velocity (wx, wy, wz) projected on the tangent plane of a surface of gradient
    (gx, gy), and its magnitude."""
    nx, ny, nz = unit_normal(gx, gy)
    wn = wx * nx + wy * ny + wz * nz
    wx -= wn * nx
    wy -= wn * ny
    wz -= wn * nz
    return wx, wy, wz, math.sqrt(wx * wx + wy * wy + wz * wz)


@njit(cache=True)
def window(geo):
    """The geometry vector of a DEM window (Terrain.kernel_geometry): the whole grid's
    origin (x_min, y_max), the cell size (cw, ch), and the window's first row and column
    in the whole grid (r0, c0; see kernel.terrain.surface)."""
    return geo[0], geo[1], geo[2], geo[3], int(geo[4]), int(geo[5])


@njit(cache=True)
def safety_limits(prm):
    """(max_time, max_path, max_contact_steps, max_passes): a piece's safety limits (status
    `limit`), the last the guard on its loop's passes (config.LOOP_PASSES_PER_CONTACT_STEP
    per allowed contact step)."""
    max_contact_steps = int(prm[P_MAX_CONTACT_STEPS])
    return (prm[P_MAX_TIME], prm[P_MAX_PATH], max_contact_steps,
            int(prm[P_LOOP_PASSES]) * max_contact_steps)


@njit(cache=True)
def within_friction(nz, mu):
    """True where a surface of unit normal z-component nz is no steeper than the friction
    angle of coefficient mu (tan(slope) <= mu): a slow piece may rest there."""
    return 1.0 - nz * nz <= mu * mu * nz * nz


@njit(cache=True)
def on_patch(x, y, jg, ig, z00, ca, cb, cc, x_min, y_max, cw, ch):
    """Height and gradient (dh/dx, dh/dy) at (x, y) on patch (ig, jg) of the whole grid, of
    coefficients z00, ca, cb, cc (see patch_at)."""
    fu = (x - x_min) / cw - 0.5 - jg
    fv = (y_max - y) / ch - 0.5 - ig
    return (z00 + ca * fu + cb * fv + cc * fu * fv, (ca + cc * fv) / cw,
            -(cb + cc * fu) / ch)


@njit(cache=True)
def entry_half_cell(x, y, vx, vy, gx, gy, x_min, y_max, cw, ch):
    """The half cell a piece entering the contact phase at (x, y) starts in: the one its
    velocity points into (at rest: the one downhill, gradient (gx, gy))."""
    if vx != 0.0 or vy != 0.0:
        return half_cell_at(x, y, vx, vy, x_min, y_max, cw, ch)
    return half_cell_at(x, y, -gx, -gy, x_min, y_max, cw, ch)


@njit(cache=True)
def takes_off_at_once(x, y, vx, vy, vz, gx, gy, dem, nodata, geo, prm):
    """The first test of the contact phase for a piece that enters it to launch a rebound's
    flight: does it leave the ground at once, from the half cell it is in (the velocity
    leaves the patch ahead, and not along the half cell's boundary)? Returns (yes, kw, kq,
    h, gx, gy): the half cell, and height and gradient there, as contact_phase finds them."""
    x_min, y_max, cw, ch, r0, c0 = window(geo)
    kw, kq = entry_half_cell(x, y, vx, vy, gx, gy, x_min, y_max, cw, ch)
    jg = (kw - 1) >> 1
    ig = (kq - 1) >> 1
    usable, hole, z00, ca, cb, cc = patch_at(dem, nodata, ig - r0, jg - c0)
    if not usable:
        return False, kw, kq, 0.0, gx, gy
    h, gx1, gy1 = on_patch(x, y, jg, ig, z00, ca, cb, cc, x_min, y_max, cw, ch)
    nx, ny, nz = unit_normal(gx1, gy1)
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    vn = vx * nx + vy * ny + vz * nz
    go = (speed > prm[P_SPEED_FLOOR] and vn > prm[P_TAKEOFF_ANGLE] * speed
          and leaving_side(kw, kw + 1, kq, kq + 1, x, y, vx, vy, x_min, y_max, cw, ch,
                           prm[P_BOUNDARY_TOL]) == 0)
    return go, kw, kq, h, gx1, gy1


@njit(cache=True)
def contact_phase(x, y, z, vx, vy, vz, gx, gy, time, path, e_max, status, crease, zero_run,
                  zero_side, contact_steps, launch, loops, mass, piece, ground, texture, rolled,
                  prm, cells, verts, cstart, ccap, n_cells, last_cell, vstart, vcap, n_verts,
                  since_vertex, fences, crossed, xs, n_cross, forest, d_piece, tree_left):
    """The contact phase of a piece (sliding / rolling), from where it enters it to its next
    event: a take-off (mode FLY; given: the flight starts in half cell (kw, kq); lift: from
    inside a patch that curves away), an impact (impact True: a sharp concave break; the
    rebound follows in simulate_root), or its end (mode DONE with its status: at rest, off
    the terrain, a safety limit).

    It is walked box by box (walk_box: a whole patch where its four cells have one class,
    uniform_patch, else a half cell): every step ends at the latest where its box ends, so no
    slope break (the patches meet at the boxes' boundaries) is crossed unseen, nor a change
    of class; there the velocity is compared with the patch ahead: it leaves the ground (a
    convex break: take-off at the break), meets it (a concave break: an impact when the
    normal speed exceeds contact_impact_vn, else a smooth change of direction at the same
    speed) or goes on along it. Inside a patch a step (step_duration, step_end) moves under
    gravity's tangential part and Coulomb friction (contact_forces, contact_acceleration),
    with the speed from the energy balance and the direction projected on the patch at the
    step's end (tangent_velocity).

    (gx, gy): the gradient where the piece is (its downhill direction when it enters at
    rest); crease, zero_run, zero_side, contact_steps and loops carry over from phase to
    phase; launch: entered to launch a rebound's flight. Returns the piece's state after the
    phase (unpacked in simulate_root). texture: (mu_fac, radius, base), the piece's friction
    factor (block-to-block variability), radius and random key; rolled: the distance (m) the
    piece has rolled or slid so far, which places the obstacles it meets (roughness: one every
    obstacle spacing, see rolling_over). fences, crossed, xs, n_cross: the barriers and
    evaluation lines, the ones the piece has crossed, its crossing records and their count
    (a step that crosses a barrier ends there: step_crossings). forest, d_piece, tree_left:
    the stand of every cell (or None), the piece's diameter and the free-path measure to its
    next tree (see fly): a step that meets a tree ends there, and so does the phase (tree_hit:
    simulate_piece takes the tree impact, and the phase goes on after it).
    """
    dem, nodata, cls, rn_t, rt_t, mu_t, rg_t, geo = ground
    mu_fac, radius, base = texture
    rough = prm[P_ROUGHNESS] > 0.5
    spacing = prm[P_OBSTACLE_SPACING]
    _c_off, _c_cap, rec_cell, rec_piece, rec_e, rec_h = cells
    _v_off, _v_cap, vx_out, vy_out, vz_out, v_piece = verts
    x_min, y_max, cw, ch, r0, c0 = window(geo)
    rows, cols = dem.shape
    g = prm[P_G]
    half_g = 0.5 * g
    vstop = prm[P_VSTOP]
    max_time, max_path, max_contact_steps, max_passes = safety_limits(prm)
    contact_step = prm[P_CONTACT_STEP]
    contact_impact_vn = prm[P_CONTACT_IMPACT_VN]
    record_vertices = prm[P_RECORD_VERTICES] > 0.5
    vertex_spacing = prm[P_VERTEX_SPACING]
    takeoff_eps = prm[P_TAKEOFF_ANGLE]
    hollow_steps = int(prm[P_HOLLOW_STEPS])
    speed_floor = prm[P_SPEED_FLOOR]
    zero_run_max = int(prm[P_ZERO_RUN_MAX])
    bnd_tol = prm[P_BOUNDARY_TOL]
    turn_back = prm[P_TURN_BACK]
    tiny = prm[P_TINY]

    mode = CONTACT
    impact = False
    tree_hit = False
    given = False
    lift = False
    from_contact = False
    kw, kq = entry_half_cell(x, y, vx, vy, gx, gy, x_min, y_max, cw, ch)
    loaded = False  # the current patch (whole grid) and its coefficients
    pig = -1
    pjg = -1
    z00 = 0.0
    ca = 0.0
    cb = 0.0
    cc = 0.0
    fresh = True  # a new patch: test the ground ahead (slope break)
    # the walk's box: the patch when its four cells have one class (uniform_patch), else the
    # half cell (kw, kq)
    walk_patches = prm[P_WALK_PATCHES] > 0.5
    whole = False
    turns = 0  # slow turns (a hollow: see below), the last one's place
    turn_x = 0.0
    turn_y = 0.0
    anchor_x = x  # where the steps have stayed within a cell of
    anchor_y = y
    anchor_steps = 0
    while mode == CONTACT and not impact:
        loops += 1
        if loops > max_passes:
            status = LIMIT
            mode = DONE
            break
        jg = (kw - 1) >> 1
        ig = (kq - 1) >> 1
        if not loaded or ig != pig or jg != pjg:
            usable, hole, z00, ca, cb, cc = patch_at(dem, nodata, ig - r0, jg - c0)
            if not usable:
                status = NODATA if hole else LEFT_DEM
                mode = DONE
                break
            pig = ig
            pjg = jg
            loaded = True
            fresh = True
            whole = walk_patches and uniform_patch(ig, jg, r0, c0, cls)
        wl, wh, ql, qh = walk_box(kw, kq, whole)
        h, gx, gy = on_patch(x, y, jg, ig, z00, ca, cb, cc, x_min, y_max, cw, ch)
        z = h
        nx, ny, nz = unit_normal(gx, gy)
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        vn = vx * nx + vy * ny + vz * nz
        if speed <= speed_floor:
            # no speed worth the name (a rebound with Rn, Rt near 0 leaves a velocity
            # whose squares underflow): from rest, the ground decides alone
            vx = 0.0
            vy = 0.0
            vz = 0.0
            speed = 0.0
            vn = 0.0
        if fresh:
            # a new patch ahead (or the phase begins): is there a slope break?
            fresh = False
            if speed > 0.0 and vn > takeoff_eps * speed:
                # convex: the ground falls away from the velocity, faster than any
                # parabola: take-off at the break (fly starts on the patch ahead),
                # unless the velocity leaves this box at once (along its boundary):
                # then the half cell it enters decides
                out = leaving_side(wl, wh, ql, qh, x, y, vx, vy, x_min, y_max, cw, ch,
                                   bnd_tol)
                if out != 0:
                    zero_run += 1
                    if zero_run > zero_run_max:
                        mode = DONE
                        status = STOPPED
                        break
                    zero_side = out
                    kw, kq = across(out, wl, wh, ql, qh, x, y, vx, vy, x_min, y_max, cw, ch)
                    continue
                mode = FLY
                given = True
                from_contact = not launch
                if record_vertices and not launch:
                    n_verts = record_vertex(x, y, z, piece, vx_out, vy_out, vz_out,
                                            v_piece, vstart, vcap, n_verts)
                    since_vertex = 0.0
                launch = False
                continue
            launch = False
            if vn < -contact_impact_vn:
                impact = True  # concave and sharp: an impact (Eq. 3) on this patch
        if not impact:
            # along the surface: a gentle concave break (or landing) takes the normal
            # part of the velocity away, as a contact without rebound (Eq. 3 with
            # Rn = 0, Rt = 1: -vn^2 / 2 of energy per unit mass, second order in the
            # angle of the break); elsewhere vn is rounding
            vx -= vn * nx
            vy -= vn * ny
            vz -= vn * nz
            speed = math.sqrt(vx * vx + vy * vy + vz * vz)
            # inside the patch: along the track the ground's height is a quadratic
            # in time whose curvature is -2 cc au av; it falls away faster than the
            # parabola where that exceeds g: take-off here
            au = vx / cw
            av = -vy / ch
            if (speed > 0.0 and -half_g - cc * au * av > 0.0
                    and leaving_side(wl, wh, ql, qh, x, y, vx, vy, x_min, y_max, cw, ch,
                                     bnd_tol) == 0):
                mode = FLY
                given = True
                lift = True
                from_contact = True
                if record_vertices:
                    n_verts = record_vertex(x, y, z, piece, vx_out, vy_out, vz_out,
                                            v_piece, vstart, vcap, n_verts)
                    since_vertex = 0.0
                continue
            k_cls = cls[(kq >> 1) - r0, (kw >> 1) - c0]
            mu = mu_t[k_cls] * mu_fac
            vx, vy, vz, speed, gtx, gty, gtz, friction = contact_forces(
                vx, vy, vz, speed, nx, ny, nz, gx, gy, crease, mu, g)
            gt = math.sqrt(gtx * gtx + gty * gty + gtz * gtz)
            if speed < vstop and gt <= friction:
                # slow on a slope within the friction angle: at rest
                mode = DONE
                status = STOPPED
                break
            ax, ay, az = contact_acceleration(gtx, gty, gtz, gt, friction, vx, vy, vz,
                                              speed, speed_floor)
            dt, side, capped = step_duration(
                x, y, vx, vy, vz, ax, ay, az, speed, wl, wh, ql, qh, crease, x_min, y_max,
                cw, ch, contact_step, tiny, turn_back)
            crease = 0
            if dt <= 0.0 and side != 0:
                # leaving through a boundary at once
                zero_run += 1
                if zero_run > zero_run_max:
                    # no way along the surface that does not climb into it: at rest
                    # in a hollow
                    mode = DONE
                    status = STOPPED
                    break
                if zero_side != 0 and (zero_side - 1) // 2 == (side - 1) // 2 \
                        and zero_side != side:
                    # and straight back through it: a crease along that boundary
                    crease = 1 if side <= 2 else 2
                    zero_side = 0
                    continue
                zero_side = side
                kw, kq = across(side, wl, wh, ql, qh, x, y, vx, vy, x_min, y_max, cw, ch)
                continue
            zero_run = 0
            zero_side = 0
            # a piece that circles within one cell for hollow_steps contact steps is
            # caught in a hollow or a crease of the bilinear surface: at rest there
            if abs(x - anchor_x) > cw or abs(y - anchor_y) > ch:
                anchor_x = x
                anchor_y = y
                anchor_steps = 0
            anchor_steps += 1
            if anchor_steps > hollow_steps:
                mode = DONE
                status = STOPPED
                break
            x1, y1, fu1, fv1, h1 = step_end(x, y, vx, vy, ax, ay, dt, side, wl, wh, ql,
                                            qh, jg, ig, z00, ca, cb, cc, x_min, y_max,
                                            cw, ch)
            ds = math.sqrt((x1 - x) ** 2 + (y1 - y) ** 2 + (h1 - h) ** 2)
            # energy-consistent speed: kinetic + potential - friction work
            s2 = speed * speed + 2.0 * g * (h - h1) - 2.0 * friction * ds
            if s2 <= 0.0 and speed < vstop:
                # slow, and the step would have to climb: at rest in a hollow or a
                # crease of the surface (steeper than friction, but no way down)
                mode = DONE
                status = STOPPED
                break
            if s2 <= 0.0:
                # the block comes to rest inside the step: where, from the linear
                # energy balance along it (inside the box)
                denom = speed * speed - s2
                frac = speed * speed / denom if denom > 0.0 else 0.0
                x1, y1, fu1, fv1, h1, ds, dt = cut_step(x, y, x1, y1, frac, ds, dt, jg, ig,
                                                        z00, ca, cb, cc, x_min, y_max, cw, ch)
                s2 = 0.0
                side = 0
            met_trees = False
            left_before = tree_left
            if forest is not None:
                # (a run without trees passes None: numba compiles that variant without this)
                # the trunks met along the step (on the ground: below any stem's height)
                need, frac = stand_need(x, y, x1, y1, kw, kq, whole, forest, d_piece,
                                        tree_left, x_min, y_max, cw, ch, r0, c0)
                met_trees = need > 0.0 or frac >= 0.0
                if frac >= 0.0:
                    # a tree: the step ends at it
                    x1, y1, fu1, fv1, h1, ds, dt = cut_step(x, y, x1, y1, frac, ds, dt, jg,
                                                            ig, z00, ca, cb, cc, x_min, y_max,
                                                            cw, ch)
                    s2 = speed * speed + (s2 - speed * speed) * frac
                    side = 0
                    capped = False
                    tree_hit = True
                    tree_left = 0.0
                else:
                    tree_left -= need
            held = False
            if fences is not None:
                # (a run without lines passes None: numba compiles that variant without this)
                if near_line(fences[5], kw, kq, whole, r0, c0):
                    # the lines along the step (it stays in this cell, or patch: only where a
                    # line passes near); a barrier that acts ends the step on it
                    frac, acted, e_after, n_cross = step_crossings(
                        x, y, x1, y1, speed * speed, s2, mass, time, dt, jg, ig, z00, ca, cb, cc,
                        geo, fences, crossed, prm, xs, n_cross)
                    if acted >= 0:
                        # the step ends on the line (its time: by the share of the chord)
                        x1, y1, fu1, fv1, h1, ds, dt = cut_step(x, y, x1, y1, frac, ds, dt,
                                                                jg, ig, z00, ca, cb, cc, x_min,
                                                                y_max, cw, ch)
                        side = 0
                        capped = False
                        s2 = 2.0 * e_after / mass
                        held = acted == X_STOPPED
                        if forest is not None and met_trees:
                            # the barrier comes first: the tree is not met
                            tree_hit = False
                            tree_left = left_before - stand_need(
                                x, y, x1, y1, kw, kq, whole, forest, d_piece, np.inf, x_min,
                                y_max, cw, ch, r0, c0)[0]
            # the direction at the end: the velocity's change, in the tangent plane
            # of the patch there
            wx, wy, wz, wmag = tangent_velocity(vx + ax * dt, vy + ay * dt,
                                                vz + az * dt, (ca + cc * fv1) / cw,
                                                -(cb + cc * fu1) / ch)
            lodged = False
            if rough:
                # the obstacles met along the step (one every `spacing` metres rolled)
                s1, lodged, at = rolling_over(speed * speed, s2, rolled, rolled + ds, spacing,
                                              rg_t, k_cls, radius, base, g)
                if lodged and ds > 0.0:
                    # caught by the obstacle at `at` (or at rest there): the step ends there
                    frac = min(1.0, max(0.0, (at - rolled) / ds))
                    x1, y1, fu1, fv1, h1, ds, dt = cut_step(x, y, x1, y1, frac, ds, dt, jg,
                                                            ig, z00, ca, cb, cc, x_min, y_max,
                                                            cw, ch)
                    side = 0
                rolled += ds
                s2 = s1 * s1
            else:
                s1 = math.sqrt(s2)
            n_cells, last_cell = record_segment(
                x, y, x1, y1, KJ_PER_HALF_V2 * mass * max(speed * speed, s2), 0.0, piece,
                x_min, y_max, cw, ch, r0, c0, rows, cols, rec_cell, rec_piece, rec_e,
                rec_h, cstart, ccap, n_cells, last_cell)
            path += ds
            time += dt
            x = x1
            y = y1
            z = h1
            # position and velocity of the same instant, whatever follows (D2)
            if wmag > 0.0:
                vx = wx * s1 / wmag
                vy = wy * s1 / wmag
                vz = wz * s1 / wmag
            else:
                vx = 0.0
                vy = 0.0
                vz = 0.0
            if 0.5 * mass * s2 > e_max:
                e_max = 0.5 * mass * s2
            if lodged:
                # caught behind an obstacle it cannot climb: at rest there
                vx = 0.0
                vy = 0.0
                vz = 0.0
                mode = DONE
                status = STOPPED
                break
            if held:
                # held by a barrier (its capacity took the piece's energy)
                vx = 0.0
                vy = 0.0
                vz = 0.0
                mode = DONE
                status = BARRIER
                break
            if tree_hit:
                break  # at a tree (simulate_piece takes the impact)
            if capped and s2 < vstop * vstop and side == 0:
                # slowed down to a turn: the second slow turn within a cell of the
                # first is a block rocking in a hollow, which friction would stop
                # there (rather than in a never-ending sequence of shorter swings)
                if turns > 0 and (abs(x - turn_x) <= cw and abs(y - turn_y) <= ch):
                    mode = DONE
                    status = STOPPED
                    break
                turns = 1
                turn_x = x
                turn_y = y
            if record_vertices:
                since_vertex += ds
                if since_vertex >= vertex_spacing:
                    since_vertex = 0.0
                    n_verts = record_vertex(x, y, z, piece, vx_out, vy_out, vz_out,
                                            v_piece, vstart, vcap, n_verts)
            if side != 0:
                # into the next half cell (beyond the box)
                kw, kq = across(side, wl, wh, ql, qh, x, y, vx, vy, x_min, y_max, cw, ch)
            elif whole:
                # the half cell of the box the step ended in
                kw = _clamped_floor(2.0 * (x - x_min) / cw, vx, wl, wh)
                kq = _clamped_floor(2.0 * (y_max - y) / ch, -vy, ql, qh)
            contact_steps += 1
            if (time > max_time or path > max_path
                    or contact_steps > max_contact_steps):
                mode = DONE
                status = LIMIT
                break
            continue
    return (mode, status, impact, given, lift, from_contact, x, y, z, vx, vy, vz, gx, gy, time,
            path, e_max, kw, kq, crease, zero_run, zero_side, contact_steps, loops, n_cells,
            last_cell, n_verts, since_vertex, rolled, n_cross, tree_left, tree_hit)


#: breakage's outcomes
BREAK_NONE = 0    # the first fragment would be the whole block: no breakage (Eq. 6)
BREAK_CAPPED = 1  # refused by the cap on fragments (max_fragments): the block goes on whole
BREAK_DONE = 2    # the fragments are written (or counted, when their slice is too small)


@njit(cache=True)
def breakage(spawn, s_start, s_cap, budget, base, impacts, piece, root, gen, x, y, z, time,
             path, vol, mass, vx, vy, vz, speed, nx, ny, nz, e_before, prm):
    """The breakage of a piece whose impact met Eq. 4, after its rebound (velocity vx, vy,
    vz of magnitude speed, unit normal nx, ny, nz, kinetic energy e_before (J) before it).

    Eqs. 6-7: fragment volumes V_i = (c / R_i)^(1/b) until their sum reaches the volume, the
    last one taking the remainder; Eq. 2: the breakage takes C_b E_k^bi of the energy left
    after the rebound (Eq. 1); Eq. 8: the rest is shared in proportion to mass, so every
    fragment leaves with the same speed, in a direction drawn in a cone around the velocity.

    budget: the final pieces this piece may end as (MAX_FRAGMENTS for a released block); a
    breakage into more fragments than that is refused. Each fragment gets 1 plus its share,
    by volume, of what is left of the budget (rounded down), so that a block never ends as
    more than MAX_FRAGMENTS pieces, whatever the order its fragments run in.
    The fragments are new tasks (S_* columns, S_PIECE -1) in rows s_start, s_start + 1, ...
    of spawn, if s_cap rows suffice; else only counted. Returns (outcome, fragments):
    BREAK_NONE, BREAK_CAPPED (0 fragments) or BREAK_DONE.
    """
    density = prm[P_DENSITY]
    c_b = prm[P_CB]
    pl_c = prm[P_C]
    pl_b = prm[P_B]
    # First count (draws have addresses, so the second pass below repeats them exactly).
    first = (pl_c / uniform_open0(base, impacts, FRAGMENT_VOLUME, 0)) ** (1.0 / pl_b)
    if first >= vol:
        return BREAK_NONE, 0
    room = budget  # fragments this breakage may make
    total = 0.0
    n_frag = 0
    while total < vol and n_frag <= room:
        v_i = (pl_c / uniform_open0(base, impacts, FRAGMENT_VOLUME, n_frag)) ** (1.0 / pl_b)
        total += v_i
        n_frag += 1
    if total < vol or n_frag > room:
        return BREAK_CAPPED, 0
    if n_frag > s_cap:
        return BREAK_DONE, n_frag  # the caller runs this piece again with room for them
    # Eq. 2: E_b = C_b E_k^bi, taken after the rebound loss (Eq. 1)
    e_after = 0.5 * mass * speed * speed
    e_left = e_after - c_b * e_before
    # Eq. 8: the energy left is shared in proportion to mass, so every fragment leaves with
    # the same speed
    v_frag = math.sqrt(2.0 * e_left / mass) if e_left > 0.0 else 0.0
    # cone axis: the post-rebound velocity (the normal if it has none)
    if speed > prm[P_TINY]:
        axx = vx / speed
        axy = vy / speed
        axz = vz / speed
    else:
        axx = nx
        axy = ny
        axz = nz
    cos_half = math.cos(prm[P_HALF_CONE])
    spare = budget - n_frag  # the budget left to share among the fragments
    remaining = vol
    for k in range(n_frag):
        if k < n_frag - 1:
            v_i = (pl_c / uniform_open0(base, impacts, FRAGMENT_VOLUME, k)) ** (1.0 / pl_b)
            remaining -= v_i
        else:
            v_i = remaining  # Eq. 7: the last takes the remainder
        dx, dy, dz = cone_direction(axx, axy, axz, cos_half, nx, ny, nz,
                                    uniform(base, impacts, CONE_POLAR, k),
                                    uniform(base, impacts, CONE_AZIMUTH, k))
        row = s_start + k
        spawn[row, S_X] = x
        spawn[row, S_Y] = y
        spawn[row, S_Z] = z
        spawn[row, S_VX] = v_frag * dx
        spawn[row, S_VY] = v_frag * dy
        spawn[row, S_VZ] = v_frag * dz
        spawn[row, S_VOL] = v_i
        spawn[row, S_TIME] = time
        spawn[row, S_PATH] = path
        spawn[row, S_IMPACTS] = impacts
        spawn[row, S_PIECE] = -1.0
        spawn[row, S_PARENT] = piece
        spawn[row, S_GEN] = gen + 1
        spawn[row, S_BIRTH_E] = 0.5 * v_i * density * v_frag * v_frag
        spawn[row, S_FROZEN] = 1.0 if v_frag <= 0.0 else 0.0
        spawn[row, S_ROOT] = root
        spawn[row, S_BUDGET] = 1 + math.floor(spare * min(1.0, v_i / vol))
    return BREAK_DONE, n_frag


@njit(cache=True)
def obstacle_height(rg_t, k, u):
    """The height (m) of the obstacle met on class k: rg70, rg20 or rg10 of the coverage
    table, with the shares 0.7, 0.2, 0.1 of the uniform u (Rockyfor3D's reading of them)."""
    if u < RG_SHARE_1:
        return rg_t[k, 0]
    if u < RG_SHARE_2:
        return rg_t[k, 1]
    return rg_t[k, 2]


@njit(cache=True)
def roughness_tilt(h, radius, u, max_tilt):
    """The tilt (rad) an obstacle of height h gives a block of radius R: uniform in
    [0, theta_max), theta_max = atan(h / R) (CRSP, Pfeiffer and Bowen 1989), at most max_tilt:
    a small block feels an obstacle that a large one rolls over."""
    return u * min(math.atan(h / radius), max_tilt)


#: A rolling sphere that hits the edge of a step of height h keeps 1 - (5/7) h / R of its speed
#: (its angular momentum about the edge is conserved: I_c = 2/5 m R^2), and climbs it only
#: with (7/10) v^2 >= g h (rotation about the edge, docs/model.md).
STEP_SPEED_LOSS = 5.0 / 7.0
STEP_CLIMB = 0.7


@njit(cache=True)
def rolling_over(v2a, v2b, rolled0, rolled1, spacing, rg_t, k, radius, base, g):
    """The obstacles a piece rolling from rolled0 to rolled1 (m along its contact path) meets
    on class k, one every `spacing` metres (the j-th at j * spacing, its height drawn at the
    address (impact 0, ROUGHNESS, j): rg70, rg20 or rg10 with the shares 0.7, 0.2, 0.1). An
    obstacle meets the speed where it stands: the squared speed is linear in the distance
    along the step (its energy balance), v2a at rolled0 and v2b at rolled1, less what the
    obstacles before it in the step took. Each takes the speed of a rolling sphere hitting a
    step (STEP_SPEED_LOSS); one it cannot climb (STEP_CLIMB) catches it. Returns (speed,
    lodged, at): the speed at rolled1; at, the distance rolled (m) where the piece is caught
    (rolled1 when it is not), or where it comes to rest when the obstacles took the squared
    speed the rest of the step needs (lodged too: at rest there)."""
    j = int(rolled0 / spacing) + 1
    last = int(rolled1 / spacing)
    length = rolled1 - rolled0
    lost = 0.0  # the squared speed the step's obstacles took
    while j <= last:
        h = obstacle_height(rg_t, k, uniform(base, 0, ROUGHNESS, j))
        if h > 0.0:
            at = j * spacing
            frac = (at - rolled0) / length if length > 0.0 else 1.0
            v2 = max(v2a + (v2b - v2a) * frac - lost, 0.0)
            factor = 1.0 - STEP_SPEED_LOSS * h / radius
            if factor <= 0.0:
                return 0.0, True, at
            after = factor * factor * v2
            if STEP_CLIMB * after < g * h:
                return 0.0, True, at
            lost += v2 - after
        j += 1
    if lost == 0.0:
        return math.sqrt(v2b), False, rolled1
    v2_end = v2b - lost
    if v2_end <= 0.0:
        # slowing down, it stops before the step's end: where the squared speed reaches 0
        frac = (v2a - lost) / (v2a - v2b) if v2a > v2b else 1.0
        return 0.0, True, rolled0 + min(1.0, max(0.0, frac)) * length
    return math.sqrt(v2_end), False, rolled1


@njit(cache=True)
def tilted_normal(nx, ny, nz, theta, phi):
    """The unit normal (nx, ny, nz) tilted by theta towards the azimuth phi (measured in the
    tangent plane from its horizontal direction)."""
    hx = -ny
    hy = nx
    hn = math.sqrt(hx * hx + hy * hy)
    if hn > 0.0:
        e1x = hx / hn
        e1y = hy / hn
    else:
        e1x = 1.0
        e1y = 0.0
    # e2 = n x e1 (e1 horizontal)
    e2x = -nz * e1y
    e2y = nz * e1x
    e2z = nx * e1y - ny * e1x
    c = math.cos(theta)
    sn = math.sin(theta)
    cp = math.cos(phi)
    sp = math.sin(phi)
    return (c * nx + sn * (cp * e1x + sp * e2x), c * ny + sn * (cp * e1y + sp * e2y),
            c * nz + sn * sp * e2z)


@njit(cache=True)
def rough_rebound(vx, vy, vz, nx, ny, nz, rn, rt, rg_t, k, radius, base, impacts, max_tilt):
    """Eq. 3 about the normal of the obstacle met (roughness): the patch's unit normal
    (nx, ny, nz) tilted by roughness_tilt towards a uniform azimuth. A tilt that would send
    the block back into the patch is not taken. Returns (vx, vy, vz, vn, tilted): vn the
    normal speed off the patch."""
    h = obstacle_height(rg_t, k, uniform(base, impacts, ROUGHNESS, 0))
    if h > 0.0:
        theta = roughness_tilt(h, radius, uniform(base, impacts, ROUGHNESS, 1), max_tilt)
        tnx, tny, tnz = tilted_normal(nx, ny, nz, theta,
                                      2.0 * math.pi * uniform(base, impacts, ROUGHNESS, 2))
        wx, wy, wz, _wn = rebound(vx, vy, vz, tnx, tny, tnz, rn, rt)
        wn = wx * nx + wy * ny + wz * nz
        if wn >= 0.0:
            return wx, wy, wz, wn, True
    return vx, vy, vz, 0.0, False


@njit(cache=True)
def rebound(vx, vy, vz, nx, ny, nz, rn, rt):
    """Eq. 3 in the frame of the unit normal (nx, ny, nz): V_n+ = -Rn V_n-, V_t+ = Rt V_t-.
    A grazing contact (velocity not into the ground) has no normal speed to reverse.
    Returns the velocity after the rebound and its normal speed (>= 0)."""
    vn = vx * nx + vy * ny + vz * nz
    if vn > 0.0:
        vn = 0.0  # grazing contact: no normal speed into the ground
    tx = vx - vn * nx
    ty = vy - vn * ny
    tz = vz - vn * nz
    return (-rn * vn * nx + rt * tx, -rn * vn * ny + rt * ty, -rn * vn * nz + rt * tz,
            -rn * vn)


@njit(cache=True)
def tree_depth(c, b, a, length, rate, left):
    """The trees met on a stretch of a flight (protection forest, rockfall.forest).

    The clearance minus the tree height is c + b s + a s^2 on [0, length] (s: time); trunks
    are met only where it is negative (the piece passes below the stems' height), at `rate`
    of the free-path measure per second there (stems per m2 times the summed diameters of
    piece and trunk, times the horizontal speed). `left`: the measure to the next tree (an
    exponential draw: the trunks are placed at random, Poisson). Returns (s, used): the time
    of the tree met (-1 when none) and the measure used up to it (or over the stretch)."""
    r_a = np.inf
    r_b = np.inf
    if a != 0.0:
        disc = b * b - 4.0 * a * c
        if disc > 0.0:
            sq = math.sqrt(disc)
            q = -0.5 * (b + (sq if b >= 0.0 else -sq))
            r1 = q / a
            r2 = c / q if q != 0.0 else r1
            r_a = min(r1, r2)
            r_b = max(r1, r2)
    elif b != 0.0:
        r_a = -c / b
    if r_a <= 0.0:
        r_a = r_b
        r_b = np.inf
    if r_a <= 0.0:
        r_a = np.inf
    used = 0.0
    p0 = 0.0
    for k in range(3):
        p1 = r_a if k == 0 else (r_b if k == 1 else length)
        if p1 > length:
            p1 = length
        if p1 > p0:
            mid = 0.5 * (p0 + p1)
            if c + (b + a * mid) * mid < 0.0:
                inc = rate * (p1 - p0)
                if used + inc >= left:
                    return p0 + (left - used) / rate, left
                used += inc
            p0 = p1
    return -1.0, used


@njit(cache=True)
def free_path(base, n_tree):
    """The free-path measure to the piece's next tree after its n_tree-th (exponential with
    mean 1: the trunks stand at random, a Poisson field; see tree_depth)."""
    return -math.log(uniform_open0(base, n_tree, VARIABILITY, TREE_PATH))


@njit(cache=True)
def rotated(vx, vy, vz, ax, ay, az, theta):
    """(vx, vy, vz) turned by theta (rad) about the unit axis (ax, ay, az) (Rodrigues)."""
    c = math.cos(theta)
    s = math.sin(theta)
    dot = (ax * vx + ay * vy + az * vz) * (1.0 - c)
    return (vx * c + (ay * vz - az * vy) * s + ax * dot,
            vy * c + (az * vx - ax * vz) * s + ay * dot,
            vz * c + (ax * vy - ay * vx) * s + az * dot)


@njit(cache=True)
def tree_impact(vx, vy, vz, ax, ay, az, mass, mean_dbh, std_dbh, base, n_tree, prm):
    """A piece meets its n_tree-th tree with velocity (vx, vy, vz) (rockfall.forest,
    docs/model.md "Protection forest").

    The trunk's diameter D is drawn from the stand's (normal, mean_dbh and std_dbh in m,
    held above 1 cm); where the trunk is met, from the offset e of its axis from the piece's
    path, a uniform share of the half sum of the diameters (-1 to 1: the trunks stand at
    random). The tree takes up to E_tree = A DBH^B (J, DBH in cm; Dorren and Berger 2006:
    A 38.7, B 2.31), all of it where |e| <= the central share, linearly less to none at a
    grazing impact (|e| = 1); a piece with no more energy stops at the tree. The rest keeps
    its direction turned by e times the largest deflection about the axis (the vertical in
    flight, the ground's normal on the ground), away from the trunk.

    Returns (vx, vy, vz, energy before (J), energy taken (J), D (m), deflection (rad),
    stopped)."""
    u1 = uniform_open0(base, n_tree, VARIABILITY, TREE_DBH)
    u2 = uniform(base, n_tree, VARIABILITY, TREE_DBH + 1)
    d = mean_dbh + std_dbh * math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)
    if d < 0.01:
        d = 0.01
    e = 2.0 * uniform(base, n_tree, VARIABILITY, TREE_OFFSET) - 1.0
    central = prm[P_TREE_CENTRAL]
    ae = abs(e)
    share = 1.0 if ae <= central else (1.0 - ae) / (1.0 - central)
    e_cap = prm[P_TREE_A] * (100.0 * d) ** prm[P_TREE_B] * share
    e_before = 0.5 * mass * (vx * vx + vy * vy + vz * vz)
    if e_before <= e_cap:
        return 0.0, 0.0, 0.0, e_before, e_before, d, 0.0, True
    scale = math.sqrt((e_before - e_cap) / e_before)
    theta = e * prm[P_TREE_DEFLECTION]
    wx, wy, wz = rotated(vx * scale, vy * scale, vz * scale, ax, ay, az, theta)
    return wx, wy, wz, e_before, e_cap, d, theta, False


@njit(cache=True)
def record_tree(xs, n_cross, x, y, z, hc, e_before, e_after, speed, dbh, theta, stopped,
                time):
    """A tree-impact record (TREE_RECORD, X_* columns) in the piece's slice, if there is
    room. Returns the piece's record count."""
    xrec, xstart, xcap = xs
    if n_cross < xcap:
        r = xstart + n_cross
        xrec[r, X_LINE] = TREE_RECORD
        xrec[r, X_X] = x
        xrec[r, X_Y] = y
        xrec[r, X_Z] = z
        xrec[r, X_HEIGHT] = hc
        xrec[r, X_SPEED] = speed
        xrec[r, X_ENERGY] = J_TO_KJ * e_before
        xrec[r, X_RESIDUAL] = J_TO_KJ * e_after
        xrec[r, X_ANGLE] = math.degrees(theta)
        xrec[r, X_OUTCOME] = X_STOPPED if stopped else X_BROKE
        xrec[r, X_DIR] = 100.0 * dbh
        xrec[r, X_TIME] = time
    return n_cross + 1


@njit(cache=True)
def write_stop(stops, k, x, y, z, vol, piece, parent, gen, runout, e_max_j, impacts, status,
               bx, by, birth_e_j, speed):
    """The stop record of a final piece in row k of the stop buffers (energies in J here,
    kJ in the record: the one place the kernel converts them)."""
    (_off, o_x, o_y, o_z, o_vol, o_piece, o_parent, o_gen, o_runout, o_emax, o_imp,
     o_status, o_bx, o_by, o_be, o_speed) = stops
    o_x[k] = x
    o_y[k] = y
    o_z[k] = z
    o_vol[k] = vol
    o_piece[k] = piece
    o_parent[k] = parent
    o_gen[k] = gen
    o_runout[k] = runout
    o_emax[k] = J_TO_KJ * e_max_j
    o_imp[k] = impacts
    o_status[k] = status
    o_bx[k] = bx
    o_by[k] = by
    o_be[k] = J_TO_KJ * birth_e_j
    o_speed[k] = speed


@njit(cache=True)
def simulate_piece(t, seed, tasks, roots, ground, fences, forest, prm, stops, cells, verts,
                   crosses, spawn, counts):
    """Propagate the piece of task t (tasks[t]: its state, S_* columns) until it stops or
    breaks.

    roots: the released blocks (root_key, x, y: the keys of their random streams, their
    release points); ground: the terrain and its classes (dem, nodata, cls, rn_t, rt_t, mu_t,
    rg_t, geo); fences: the barriers and evaluation lines (seg, seg_line, capacity (J),
    height (m), kind, near; see run_pieces); forest: the stand of every cell (see
    run_pieces) or None; prm: the parameter vector (P_* indices); stops,
    cells, verts, crosses, spawn: the output buffers (see run_pieces).
    counts[t, :] (C_* columns) = final piece (1) or not (0), cell records, vertices,
    fragments made, broken (1), breakages refused by the piece cap, flights of no length (0
    by design), crossing records.

    A piece goes through phases until it is done: a flight (fly: the exact parabola to the
    first contact), the contact phase (sliding and rolling, walked patch by patch where the
    class does not change, else half cell by half cell, see contact_phase), and at every
    impact the rebound (rebound, Eq. 3) and the breakage test (breakage, Eqs. 1-8), which may
    end it in fragments (new tasks).
    A barrier met in the air or on the ground holds it or takes energy from it (the flight or
    the contact step ends on the line: flight_crossings, step_crossings). A tree met below
    the stems' height (fly, contact_phase: the flight or step ends at it) takes energy and
    turns the piece (tree_impact, a record in its crossing slice) and is an impact for
    breakage (Eq. 4 with the energy before it).
    A final piece's stop is written by write_stop.
    """
    root_key, rx, ry = roots
    dem, nodata, cls, rn_t, rt_t, mu_t, rg_t, geo = ground
    p_off = stops[0]
    c_off, c_cap, rec_cell, rec_piece, rec_e, rec_h = cells
    v_off, v_cap, vx_out, vy_out, vz_out, v_piece = verts
    s_off, s_cap = spawn[0], spawn[1]
    if fences is not None:
        # the lines crossed so far, per direction (crossed once per direction at most)
        crossed = np.zeros(2 * fences[2].size, np.uint8)
    else:
        # a run without lines: None (numba compiles a variant without their code)
        crossed = None
    if crosses is not None:
        # the piece's slice of crossing records (and tree-impact records)
        xs = (crosses[2], crosses[0][t], crosses[1][t])
    else:
        xs = None
    n_cross = 0
    x_min, y_max, cw, ch, r0, c0 = window(geo)
    rows, cols = dem.shape
    g = prm[P_G]
    density = prm[P_DENSITY]
    variation = prm[P_VARIATION]
    vstop = prm[P_VSTOP]
    rolling = prm[P_ROLLING] > 0.5
    fragmentation = prm[P_FRAGMENTATION] > 0.5
    e_threshold = prm[P_ETHRESHOLD_J]
    p_br = prm[P_PBR]
    max_impacts = int(prm[P_MAX_IMPACTS])
    max_time, max_path, _max_contact_steps, max_passes = safety_limits(prm)
    tol = prm[P_TOL]
    roll_vn = prm[P_ROLL_VN]
    contact_impact_vn = prm[P_CONTACT_IMPACT_VN]
    record_vertices = prm[P_RECORD_VERTICES] > 0.5
    vertex_spacing = prm[P_VERTEX_SPACING]
    takeoff_eps = prm[P_TAKEOFF_ANGLE]
    zero_flights_max = int(prm[P_ZERO_FLIGHTS_MAX])
    rough = prm[P_ROUGHNESS] > 0.5
    max_tilt = prm[P_MAX_TILT]
    friction_variation = prm[P_FRICTION_VARIATION]

    n_zero = 0
    n_cells = 0
    n_verts = 0
    n_spawn = 0
    n_capped = 0
    last_cell = -1
    cstart = c_off[t]
    ccap = c_cap[t]
    vstart = v_off[t]
    vcap = v_cap[t]

    r = int(tasks[t, S_ROOT])
    x_rel = rx[r]
    y_rel = ry[r]
    x = tasks[t, S_X]
    y = tasks[t, S_Y]
    z = tasks[t, S_Z]
    vx = tasks[t, S_VX]
    vy = tasks[t, S_VY]
    vz = tasks[t, S_VZ]
    vol = tasks[t, S_VOL]
    time = tasks[t, S_TIME]
    path = tasks[t, S_PATH]
    impacts = int(tasks[t, S_IMPACTS])
    piece = int(tasks[t, S_PIECE])
    parent = int(tasks[t, S_PARENT])
    gen = int(tasks[t, S_GEN])
    birth_e = tasks[t, S_BIRTH_E]
    budget = int(tasks[t, S_BUDGET])
    frozen = tasks[t, S_FROZEN] > 0.5
    bx = x
    by = y
    mass = vol * density
    size_fac = size_factor(vol, prm)
    base = piece_key(seed, root_key[r], piece)
    # block-to-block variability: the piece's own friction factor (1 when off)
    mu_fac = (1.0 + friction_variation * (2.0 * uniform(base, 0, VARIABILITY, 0) - 1.0)
              if friction_variation > 0.0 else 1.0)
    radius = (0.75 * vol / math.pi) ** (1.0 / 3.0) if rough else 0.0
    # protection forest: the piece's diameter, the stems' height, the free path to its
    # first tree (tree_depth) and its trees so far
    d_piece = 0.0
    tree_left = np.inf
    if forest is not None:
        d_piece = 2.0 * (0.75 * vol / math.pi) ** (1.0 / 3.0)
        tree_left = free_path(base, 0)
    h_tree = prm[P_TREE_HEIGHT]
    n_tree = 0
    tree_now = False  # a tree met at the current position (by the flight or the step)
    e_max = 0.5 * mass * (vx * vx + vy * vy + vz * vz)
    status = STOPPED
    last_cell = -1
    since_vertex = 0.0

    h, gx, gy, ok = surface(dem, nodata, x_min, y_max, cw, ch, r0, c0, x, y)
    t_fin = 0.0
    pending = False  # an impact at the start (a piece thrown into the ground)
    if ok <= 0:
        # released (or born) off the usable terrain: nothing to propagate
        mode = DONE
        status = NODATA if ok == -2 else LEFT_DEM
    elif frozen:
        # a fragment set left with no energy after breakage stops at the impact point
        mode = DONE
        status = STOPPED
    else:
        if z < h:
            z = h
        if record_vertices:
            n_verts = record_vertex(x, y, z, piece, vx_out, vy_out, vz_out, v_piece,
                                    vstart, vcap, n_verts)
        mode = FLY
        if z - h <= tol:
            z = h
            nx, ny, nz = unit_normal(gx, gy)
            vn = vx * nx + vy * ny + vz * nz
            speed = math.sqrt(vx * vx + vy * vy + vz * vz)
            if speed < vstop:
                # at rest only where the slope is within the friction angle (D4)
                cidx = cell_index(x_min, y_max, cw, ch, r0, c0, rows, cols, x, y)
                mu = mu_t[cls[cidx // cols, cidx % cols]] * mu_fac
                if within_friction(nz, mu):
                    mode = DONE
                else:
                    mode = CONTACT
            elif rolling and vn < roll_vn:
                mode = CONTACT
            elif vn < -takeoff_eps * speed:
                pending = True  # thrown into the ground: an impact on the spot
            elif vn <= takeoff_eps * speed:
                mode = CONTACT  # along the ground: sliding, not a flight of no length
        n_cells, last_cell = record_segment(
            x, y, x, y, J_TO_KJ * e_max, z - h, piece, x_min, y_max, cw, ch, r0, c0, rows,
            cols, rec_cell, rec_piece, rec_e, rec_h, cstart, ccap, n_cells, last_cell)

    broken = False
    contact_steps = 0
    given = False  # the next flight is a take-off: it starts in half cell (kw, kq)
    lift = False
    from_contact = False  # the current flight is a take-off from the contact phase
    kw = 0
    kq = 0
    launch = False  # the contact phase is entered to launch a rebound's flight
    crease = 0  # the next contact step follows a crease along w (1) or q (2)
    zero_run = 0  # contact steps in a row that left their half cell at once
    zero_side = 0  # the side the last of them left by
    loops = 0
    rolled = 0.0  # distance rolled or slid (m): where the obstacles are (roughness)
    while mode != DONE:
        # every pass is a flight, a contact step, an impact or a change of half cell; the
        # ones that do not advance time come in short runs (each bounded below), so this
        # bound is never reached by design: it guarantees that the loop ends
        loops += 1
        if loops > max_passes:
            status = LIMIT
            mode = DONE
            break
        impact = False
        if pending:
            pending = False
            impact = True
        elif mode == FLY:
            # ---- flight: the exact parabola to the first contact (see fly) ----------
            (t_fin, hit, hole, cut, acted, e_after, n_cross, n_cells, last_cell,
             since_vertex, n_verts, tree_left) = fly(
                x, y, z, vx, vy, vz, mass, piece, dem, nodata, x_min, y_max, cw, ch, r0,
                c0, g, rec_cell, rec_piece, rec_e, rec_h, cstart, ccap, n_cells,
                last_cell, record_vertices, vertex_spacing, since_vertex, vx_out, vy_out,
                vz_out, v_piece, vstart, vcap, n_verts, given, kw, kq, lift, fences, crossed,
                xs, n_cross, time, prm[P_BARRIER_SHARE], forest, d_piece, h_tree, tree_left)
            given = False
            lift = False

            if hit and t_fin <= 0.0:
                n_zero += 1  # a flight of no length (bench figure: must stay 0)
                if n_zero > zero_flights_max:
                    # never reached by design; a guard that the loop always ends
                    status = LIMIT
                    mode = DONE
                    break
            path += parabola_length(math.sqrt(vx * vx + vy * vy), vz, t_fin, g)
            x = x + vx * t_fin
            y = y + vy * t_fin
            z = z + vz * t_fin - 0.5 * g * t_fin * t_fin
            vz = vz - g * t_fin
            time += t_fin
            # the speed along a parabola is largest at one of its ends
            e_end = 0.5 * mass * (vx * vx + vy * vy + vz * vz)
            if e_end > e_max:
                e_max = e_end
            h, gx, gy, ok = surface(dem, nodata, x_min, y_max, cw, ch, r0, c0, x, y)
            if cut and acted == TREE_MET:
                # at a tree in the air: its impact is below
                tree_now = True
                if record_vertices:
                    n_verts = record_vertex(x, y, z, piece, vx_out, vy_out, vz_out,
                                            v_piece, vstart, vcap, n_verts)
                    since_vertex = 0.0
            elif cut:
                # at a barrier in the air (flight_crossings)
                if record_vertices:
                    n_verts = record_vertex(x, y, z, piece, vx_out, vy_out, vz_out,
                                            v_piece, vstart, vcap, n_verts)
                    since_vertex = 0.0
                if acted != X_STOPPED:
                    # through it with the energy left, in the same direction: flies on
                    if acted == X_BROKE:
                        scale = math.sqrt(e_after / e_end) if e_end > 0.0 else 0.0
                        vx *= scale
                        vy *= scale
                        vz *= scale
                    continue
                # held: it drops to the foot of the barrier
                z = h if ok > 0 else z
                vx = 0.0
                vy = 0.0
                vz = 0.0
                status = BARRIER
                mode = DONE
                break
            elif hit and ok > 0:
                z = h  # onto the surface: the root is exact to rounding
                if record_vertices:
                    n_verts = record_vertex(x, y, z, piece, vx_out, vy_out, vz_out,
                                            v_piece, vstart, vcap, n_verts)
                    since_vertex = 0.0
                if time > max_time or path > max_path:
                    status = LIMIT
                    mode = DONE
                    break
                landed = from_contact
                from_contact = False
                if landed:
                    nrm = math.sqrt(gx * gx + gy * gy + 1.0)
                    vn = (vz - vx * gx - vy * gy) / nrm
                    if vn >= -contact_impact_vn:
                        # back on the ground after a take-off, as gently as a gentle
                        # concave break: the contact phase goes on (without the normal
                        # speed, see there)
                        mode = CONTACT
                        continue
                impact = True
            else:
                # left the usable terrain (domain edge or nodata) at the last position on it
                if ok > 0 and z < h:
                    z = h
                status = NODATA if (hole if not hit else ok == -2) else LEFT_DEM
                mode = DONE
                break
        else:
            # ---- contact phase: sliding / rolling, to its next event ------------------
            texture = (mu_fac, radius, base)
            (mode, status, impact, given, lift, from_contact, x, y, z, vx, vy, vz, gx, gy,
             time, path, e_max, kw, kq, crease, zero_run, zero_side, contact_steps, loops,
             n_cells, last_cell, n_verts, since_vertex, rolled, n_cross, tree_left,
             tree_now) = contact_phase(
                x, y, z, vx, vy, vz, gx, gy, time, path, e_max, status, crease, zero_run,
                zero_side, contact_steps, launch, loops, mass, piece, ground, texture, rolled,
                prm, cells, verts, cstart, ccap, n_cells, last_cell, vstart, vcap, n_verts,
                since_vertex, fences, crossed, xs, n_cross, forest, d_piece, tree_left)
            launch = False
            if mode == DONE:
                break
            if not impact and not tree_now:
                continue  # a take-off: the flight is next

        if forest is not None:
            # (a run without trees passes None: numba compiles that variant without this)
            if tree_now:
                # ---- a tree (protection forest): energy taken, deflected, Eq. 4 -------------
                tree_now = False
                impacts += 1
                if impacts > max_impacts:
                    status = LIMIT
                    mode = DONE
                    break
                cidx = cell_index(x_min, y_max, cw, ch, r0, c0, rows, cols, x, y)
                h, gx, gy, ok = surface(dem, nodata, x_min, y_max, cw, ch, r0, c0, x, y)
                nx, ny, nz = unit_normal(gx, gy)
                n_tree += 1
                # in the air the piece turns about the vertical, on the ground about its normal
                ax, ay, az = (0.0, 0.0, 1.0) if mode == FLY else (nx, ny, nz)
                vx, vy, vz, e_before, e_taken, dbh, theta, stopped = tree_impact(
                    vx, vy, vz, ax, ay, az, mass, forest[cidx // cols, cidx % cols, 1],
                    forest[cidx // cols, cidx % cols, 2], base, n_tree, prm)
                speed = math.sqrt(vx * vx + vy * vy + vz * vz)
                n_cross = record_tree(xs, n_cross, x, y, z, z - h, e_before, e_before - e_taken,
                                      math.sqrt(2.0 * e_before / mass), dbh, theta, stopped, time)
                tree_left = free_path(base, n_tree)
                if (fragmentation and e_before > e_threshold
                        and p_br < uniform(base, impacts, BREAK_CRITERION, 0)):
                    # a tree impact is an impact for breakage too (Eq. 4, the energy before it)
                    outcome, n_spawn = breakage(
                        spawn[2], s_off[t], s_cap[t], budget, base, impacts, piece, r, gen, x, y,
                        z, time, path, vol, mass, vx, vy, vz, speed, nx, ny, nz, e_before, prm)
                    if outcome == BREAK_CAPPED:
                        n_capped += 1
                    elif outcome == BREAK_DONE:
                        broken = True
                        mode = DONE
                        break
                if stopped:
                    # the tree took all its energy: at rest at the foot of the tree
                    z = h
                    status = TREE
                    mode = DONE
                    break
                continue

        # ---- impact: rebound (Eq. 3), then fragmentation (Eqs. 1-8) -------------------
        impacts += 1
        if impacts > max_impacts:
            status = LIMIT
            mode = DONE
            break
        nx, ny, nz = unit_normal(gx, gy)
        e_before = 0.5 * mass * (vx * vx + vy * vy + vz * vz)  # E_k^bi (J)
        if e_before > e_max:
            e_max = e_before
        cidx = cell_index(x_min, y_max, cw, ch, r0, c0, rows, cols, x, y)
        k_cls = cls[cidx // cols, cidx % cols]
        # perturbed at every impact (paper 4.2), then held under the ceiling (D3)
        u_n = uniform(base, impacts, REBOUND_N, 0) if variation > 0.0 else 0.5
        u_t = uniform(base, impacts, REBOUND_T, 0) if variation > 0.0 else 0.5
        rn = restitution(rn_t[k_cls], size_fac, variation, u_n, prm)
        rt = restitution(rt_t[k_cls], size_fac, variation, u_t, prm)
        tilted = False
        if rough:
            # terrain roughness: the rebound about the normal of the obstacle met
            vx, vy, vz, vn_out, tilted = rough_rebound(vx, vy, vz, nx, ny, nz, rn, rt,
                                                       rg_t, k_cls, radius, base,
                                                       impacts, max_tilt)
        if not tilted:
            vx, vy, vz, vn_out = rebound(vx, vy, vz, nx, ny, nz, rn, rt)
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)

        if (fragmentation and e_before > e_threshold
                and p_br < uniform(base, impacts, BREAK_CRITERION, 0)):
            # Eq. 4 met: the piece breaks into fragments unless Eq. 6 makes it whole or
            # the cap on fragments refuses (see breakage)
            outcome, n_spawn = breakage(
                spawn[2], s_off[t], s_cap[t], budget, base, impacts, piece, r, gen, x, y, z,
                time, path, vol, mass, vx, vy, vz, speed, nx, ny, nz, e_before, prm)
            if outcome == BREAK_CAPPED:
                n_capped += 1  # the cap refuses this breakage: the block goes on whole
            elif outcome == BREAK_DONE:
                broken = True
                mode = DONE
                break
        # ---- after the rebound: fly on, slide, or stop --------------------------------
        if speed < vstop:
            # at rest only where the slope is within the friction angle of the ground
            # (in both modes); elsewhere the slow piece slides on
            mu = mu_t[k_cls] * mu_fac
            if within_friction(nz, mu):
                mode = DONE
                status = STOPPED
                break
            contact_now = True
        else:
            # a rebound that does not leave the ground (no normal speed) slides on
            # rather than fly for no time; with rolling, so does one too low to fly
            contact_now = vn_out <= takeoff_eps * speed or (rolling and vn_out < roll_vn)
        if contact_now:
            vx -= vn_out * nx
            vy -= vn_out * ny
            vz -= vn_out * nz
            mode = CONTACT
        else:
            # a flight, from the patch the rebound moves into (the one ahead where the
            # impact lies on a patch boundary): the contact phase's test of the ground
            # ahead launches it (see there), so that it never ends where it starts. The
            # usual case, a take-off from the half cell it is in, is taken here, without
            # the contact phase (the same test, the same result, less work per rebound)
            go, kw1, kq1, h1, gx1, gy1 = takes_off_at_once(x, y, vx, vy, vz, gx, gy, dem,
                                                           nodata, geo, prm)
            if go:
                kw = kw1
                kq = kq1
                z = h1
                gx = gx1
                gy = gy1
                loops += 1  # the pass the contact phase would have made
                mode = FLY
                given = True
                from_contact = False
            else:
                mode = CONTACT
                launch = True

    if record_vertices:
        n_verts = record_vertex(x, y, z, piece, vx_out, vy_out, vz_out, v_piece,
                                vstart, vcap, n_verts)
        # a separator so that pieces' vertex runs never join
        n_verts = record_vertex(np.nan, np.nan, np.nan, piece, vx_out, vy_out, vz_out,
                                v_piece, vstart, vcap, n_verts)
    if not broken:
        # ---- a final piece: its stop record --------------------------------------------
        write_stop(stops, p_off[t], x, y, z, vol, piece, parent, gen,
                   math.sqrt((x - x_rel) ** 2 + (y - y_rel) ** 2), e_max, impacts, status,
                   bx, by, birth_e,
                   math.sqrt(vx * vx + vy * vy + vz * vz) if status != STOPPED else 0.0)
    counts[t, C_FINAL] = 0 if broken else 1
    counts[t, C_CELLS] = n_cells
    counts[t, C_VERTS] = n_verts
    counts[t, C_SPAWN] = n_spawn
    counts[t, C_BROKEN] = 1 if broken else 0
    counts[t, C_CAPPED] = n_capped
    counts[t, C_ZERO] = n_zero
    counts[t, C_CROSS] = n_cross


@njit(parallel=True, nogil=True, cache=True)
def run_pieces(todo, seed, tasks, roots, ground_a, ground_b, fences, forest, prm, stops_a,
               stops_b, stops_c, stops_d, cells_a, cells_b, verts_a, verts_b, crosses, spawn,
               counts):
    """Propagate the pieces of the tasks listed in `todo` (rows of `tasks`), in parallel;
    every task writes only into its own slices and row of `counts` (C_* columns).

    The tuples of more than four arrays come in parts of at most four (ground = ground_a +
    ground_b, stops = stops_a + ... + stops_d, cells = cells_a + cells_b, verts = verts_a +
    verts_b; see split_tuple): numba's dispatcher finds the type of a tuple argument in its
    cache only when the tuple's fingerprint is short (four arrays); it types a longer one in
    Python at every call (0.35 ms a call for these four, a tenth of a small run's time).

    tasks: one row per piece (S_* columns: its state at release or birth, its released
    block, its budget of final pieces);
    roots = (root_key, x, y) of all released blocks (root_key keys the random streams; x, y:
    where runouts are measured from);
    ground = (dem, nodata, cls, rn_t, rt_t, mu_t, rg_t, geo): the DEM window, its nodata
    codes, the class index of every cell, the per-class coefficients (rg_t: the obstacle
    heights rg70, rg20, rg10 of each class, one row a class), the window's geometry;
    fences = (seg, seg_line, capacity (J), height (m), kind, near): the barriers' and
    evaluation lines' segments (x0, y0, x1, y1), their lines (rockfall.barriers.kernel_arrays)
    and the cells a line passes near (rockfall.barriers.cells_near: the window's grid), or
    None without lines (numba compiles that variant without the code of the lines);
    forest: the stand of every cell of the window, (rows, cols, 3): stems per m2, mean and
    standard deviation of the trunks' diameter (m) (rockfall.forest.stand_grid), or None
    without trees (a variant without their code);
    stops = (p_off, x, y, z, volume, piece, parent, generation, runout, max energy,
    impacts, status, birth x, birth y, birth energy, final speed): row p_off[t] for the stop
    of task t if its piece does not break;
    cells = (c_off, c_cap, cell, piece, energy, height): its slice of raster cell records;
    verts = (v_off, v_cap, x, y, z, piece): its slice of trajectory vertices;
    crosses = (x_off, x_cap, rows): its slice of crossing records (X_* columns) and of its
    tree-impact records (X_LINE TREE_RECORD); None without lines and trees;
    spawn = (s_off, s_cap, rows): its slice of rows (S_* columns) for the fragments it breaks
    into."""
    ground = ground_a + ground_b
    stops = stops_a + stops_b + stops_c + stops_d
    cells = cells_a + cells_b
    verts = verts_a + verts_b
    for k in prange(todo.size):
        simulate_piece(todo[k], seed, tasks, roots, ground, fences, forest, prm, stops, cells,
                       verts, crosses, spawn, counts)


def split_tuple(items, parts):
    """``items`` (a tuple) as ``parts`` tuples of at most four items each, in order (the
    arguments of run_pieces)."""
    if len(items) > 4 * parts:
        raise ValueError("split_tuple: {} items do not fit {} tuples of 4".format(
            len(items), parts))
    return tuple(tuple(items[4 * k:4 * k + 4]) for k in range(parts))
