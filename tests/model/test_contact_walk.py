"""The contact phase's walk (docs/model.md, "Numerics", "Contact phase"): whole patches where
the four cells of a patch have one class, half cells where the class changes, trees met along
each step's chord cell by cell; against closed forms."""
import math

import numpy as np
import pytest

from rockgis.rockfall import CoverageTable, Releases, config, simulate
from rockgis.rockfall.kernel import propagate as kp
from rockgis_dev.kernel_cases import exact, plane

G = config.GRAVITY
pytestmark = pytest.mark.kernel


def slide(phi_deg, walk_patches, monkeypatch, boundary_row=None, mu=(0.1, 0.6)):
    """A block sliding down a 12 deg plane whose fall line makes phi with the grid's x axis,
    from (x0, 150.7) at 6 m/s (x0 60.3, or 170.3 for an oblique fall line); below the raster
    row `boundary_row` (a cell boundary) the ground is of a second class. Returns (stops,
    the plane's geometry)."""
    monkeypatch.setattr(config, "CONTACT_WALK_PATCHES", walk_patches)
    theta, phi = math.radians(12.0), math.radians(phi_deg)
    slope = math.tan(theta)
    terr = plane(rows=200, cols=200, slope_x=slope * math.cos(phi) if phi_deg != 90 else 0.0,
                 slope_y=slope * math.sin(phi), z0=0.0)
    ex, ey = (-math.cos(phi) if phi_deg != 90 else 0.0), -math.sin(phi)
    v0 = 6.0
    vh, vz = v0 * math.cos(theta), -v0 * math.sin(theta)
    x0 = 60.3 if phi_deg == 90 else 170.3
    rel = Releases([x0], [150.7], 0.0, 1.0, vx=vh * ex, vy=vh * ey, vz=vz)
    coverage = np.ones(terr.shape, np.int32)
    if boundary_row is not None:
        coverage[boundary_row:, :] = 2
    tbl = CoverageTable([1, 2], ["smooth", "rough"], [0.3, 0.3], [0.5, 0.5], list(mu))
    res = simulate(terr, rel, exact(rolling=True, stop_velocity=1e-3), table=tbl,
                   coverage=coverage)
    return res.stops, (theta, ex, ey, v0, x0, terr)


@pytest.mark.parametrize("phi_deg", [90, 30])
@pytest.mark.parametrize("walk_patches", [True, False])
def test_friction_changes_exactly_where_the_class_changes(phi_deg, walk_patches, monkeypatch):
    """Sliding on a smooth class (mu 0.1, faster) onto a rough one (mu 0.6, to rest) across a
    cell boundary that lies inside patches: the stop is where the energy balance with the
    change of friction at that boundary puts it, v_b^2 = v0^2 + 2 g L1 (sin a - mu1 cos a),
    L2 = v_b^2 / (2 g (mu2 cos a - sin a)), to 1e-5 m (the stop speed of 1e-3 m/s leaves
    1e-7 m)."""
    row = 80
    s, (theta, ex, ey, v0, x0, terr) = slide(phi_deg, walk_patches, monkeypatch, boundary_row=row)
    y_b = terr.y_max - row * terr.cell_h
    dh1 = (150.7 - y_b) / -ey  # horizontal distance along the track to the boundary
    vb2 = v0 * v0 + 2.0 * G * dh1 / math.cos(theta) * (math.sin(theta) - 0.1 * math.cos(theta))
    l2 = vb2 / (2.0 * G * (0.6 * math.cos(theta) - math.sin(theta)))
    expect = dh1 + l2 * math.cos(theta)
    assert s["status"][0] == 0
    assert s["runout_m"][0] == pytest.approx(expect, abs=1e-5)
    assert s["x"][0] == pytest.approx(x0 + expect * ex, abs=1e-5)
    assert s["y"][0] == pytest.approx(150.7 + expect * ey, abs=1e-5)


@pytest.mark.parametrize("phi_deg", [90, 30])
def test_whole_patches_and_half_cells_give_the_same_slide(phi_deg, monkeypatch):
    """On one class the walk over whole patches takes about half the steps of the walk over
    half cells, and on a plane both are exact: the same stop to 1e-9 m."""
    a, _ = slide(phi_deg, True, monkeypatch, mu=(0.6, 0.6))
    b, _ = slide(phi_deg, False, monkeypatch, mu=(0.6, 0.6))
    assert a["runout_m"][0] > 4.0
    assert a["x"][0] == pytest.approx(b["x"][0], abs=1e-9)
    assert a["y"][0] == pytest.approx(b["y"][0], abs=1e-9)


def stand(cells):
    """A stand grid (rows, cols, 3) of 4 x 4 cells: stems per m2 and trunk diameter (m) per
    cell from {(row, col): (n, D)}, none elsewhere."""
    forest = np.zeros((4, 4, 3))
    for (i, j), (n, dbh) in cells.items():
        forest[i, j, 0] = n
        forest[i, j, 1] = dbh
    return forest


def need(x0, y0, x1, y1, kw, kq, whole, forest, left, d=0.4):
    # a 4 x 4 grid of 1 m cells, origin (0, 4), no window offset
    return kp.stand_need(x0, y0, x1, y1, kw, kq, whole, forest, d, left, 0.0, 4.0, 1.0, 1.0,
                         0, 0)


def test_a_step_across_a_patch_meets_the_trees_of_each_cell_it_crosses():
    """A chord across patch (1, 1) (cells 1-2 by 1-2) from cell (1, 1) into cell (1, 2):
    the free-path measure is n1 (d + D1) L1 + n2 (d + D2) L2, and a next tree within the
    second cell is met at L1 + (left - n1 (d + D1) L1) / (n2 (d + D2)) along it."""
    forest = stand({(1, 1): (0.02, 0.3), (1, 2): (0.05, 0.2), (2, 1): (0.5, 0.5)})
    # from (1.6, 2.5) to (2.9, 2.5): 0.4 m in cell column 1, 0.9 m in column 2 (row 1)
    x0, y0, x1, y1 = 1.6, 2.5, 2.9, 2.5
    kw, kq = 3, 3  # the half cell of (1.6, 2.5): w = 3.2, q = 3.0
    r1, r2 = 0.02 * (0.4 + 0.3), 0.05 * (0.4 + 0.2)
    total, frac = need(x0, y0, x1, y1, kw, kq, True, forest, np.inf)
    assert frac == -1.0
    assert total == pytest.approx(r1 * 0.4 + r2 * 0.9, rel=1e-12)
    left = r1 * 0.4 + 0.5 * r2 * 0.9
    got, frac = need(x0, y0, x1, y1, kw, kq, True, forest, left)
    assert got == left
    assert frac * 1.3 == pytest.approx(0.4 + 0.45, rel=1e-12)
    # the same chord in the half-cell walk reads its own cell's stand alone
    total, frac = need(x0, y0, 1.9, 2.5, kw, kq, False, forest, np.inf)
    assert total == pytest.approx(r1 * 0.3, rel=1e-12) and frac == -1.0


def test_a_diagonal_step_takes_each_cells_share_of_its_chord():
    """From cell (1, 1) across the corner region into cells (2, 1) and (2, 2): each cell's
    rate times the chord's length inside it."""
    forest = stand({(1, 1): (0.02, 0.3), (2, 1): (0.04, 0.1), (2, 2): (0.08, 0.2),
                    (1, 2): (1.0, 1.0)})
    # from (1.8, 2.1) to (2.4, 1.5): crosses y = 2 (row 1 -> 2) at x = 1.9, then x = 2 at
    # y = 1.9 (column 1 -> 2)
    x0, y0, x1, y1 = 1.8, 2.1, 2.4, 1.5
    length = math.hypot(0.6, 0.6)
    kw, kq = 3, 3  # w = 3.6, q = 3.8
    rates = [0.02 * 0.7, 0.04 * 0.5, 0.08 * 0.6]
    shares = [0.1 / 0.6, 0.1 / 0.6, 0.4 / 0.6]
    total, frac = need(x0, y0, x1, y1, kw, kq, True, forest, np.inf)
    assert frac == -1.0
    assert total == pytest.approx(sum(r * f * length for r, f in zip(rates, shares)),
                                  rel=1e-12)
