"""Calibration criteria on arrays (rockfall.statistics), QGIS-free."""

import numpy as np
import pytest

from rockgis.rockfall import statistics as st


def ring(n, radius, cx=0.0, cy=0.0):
    a = 2 * np.pi * np.arange(n) / n
    return cx + radius * np.cos(a), cy + radius * np.sin(a)


def test_cog_of_symmetric_set_is_its_centre():
    x, y = ring(12, 5.0, 100.0, -40.0)
    cx, cy = st.centre_of_gravity(x, y, np.full(12, 3.0))
    assert (cx, cy) == pytest.approx((100.0, -40.0), abs=1e-9)


def test_cog_is_mass_weighted():
    # One 3 m3 block at x=0 and one 1 m3 block at x=4: the c.o.g. is at x=1, not at the mean 2.
    cx, cy = st.centre_of_gravity([0.0, 4.0], [0.0, 0.0], [3.0, 1.0])
    assert cx == pytest.approx(1.0) and cy == pytest.approx(0.0)
    with pytest.raises(ValueError):
        st.centre_of_gravity([0.0], [0.0], [0.0])
    with pytest.raises(ValueError):
        st.centre_of_gravity([], [])


def test_dispersion_of_symmetric_pairs_across_travel():
    # Released at the origin, blocks travel along +x to x = 100 and stop at y = +/- d: the
    # lateral dispersion is d, there is no longitudinal spread, the direction is +x.
    d = 7.5
    x = np.full(10, 100.0)
    y = np.tile([d, -d], 5)
    disp = st.lateral_dispersion(x, y, 0.0, 0.0)
    assert disp.direction == pytest.approx((1.0, 0.0))
    assert disp.lateral_std_m == pytest.approx(d)
    assert disp.longitudinal_std_m == pytest.approx(0.0, abs=1e-12)
    assert disp.lateral_width_m == pytest.approx(2 * d)


def test_dispersion_is_invariant_under_rotation():
    rng = np.random.default_rng(4)
    along = rng.normal(200.0, 30.0, 500)
    across = rng.normal(0.0, 12.0, 500)
    w = rng.uniform(0.1, 5.0, 500)
    ref = st.lateral_dispersion(along, across, 0.0, 0.0, w)
    ang = np.deg2rad(37.0)
    x = along * np.cos(ang) - across * np.sin(ang) + 1000.0
    y = along * np.sin(ang) + across * np.cos(ang) + 2000.0
    rot = st.lateral_dispersion(x, y, 1000.0, 2000.0, w)
    assert rot.lateral_std_m == pytest.approx(ref.lateral_std_m, rel=1e-9)
    assert rot.longitudinal_std_m == pytest.approx(ref.longitudinal_std_m, rel=1e-9)
    assert rot.direction == pytest.approx((np.cos(ang), np.sin(ang)), abs=0.02)
    assert 10.0 < rot.lateral_std_m < 14.0


def test_dispersion_without_travel_is_nan():
    x, y = ring(8, 3.0)
    assert np.isnan(st.lateral_dispersion(x, y, 0.0, 0.0).lateral_std_m)


def test_runout_and_histogram():
    r = st.runout([3.0, 0.0, 10.0], [4.0, 2.0, 0.0], 0.0, 0.0)
    assert r.tolist() == pytest.approx([5.0, 2.0, 10.0])
    edges = st.histogram_edges(r, 5.0)
    assert edges.tolist() == [0.0, 5.0, 10.0, 15.0]
    assert st.runout_histogram(r, edges).tolist() == [1.0, 1.0, 1.0]
    assert st.runout_histogram(r, edges, [1.0, 2.0, 4.0]).tolist() == [2.0, 1.0, 4.0]


ROAD = [np.array([[-50.0, 50.0], [0.0, 50.0], [50.0, 50.0]])]


def test_crossings_of_a_known_line():
    # Released at the origin; the road runs along y = 50 from x = -50 to 50.
    ex = np.array([0.0, 10.0, 0.0, 200.0, -20.0, 0.0, 0.0])
    ey = np.array([100.0, 60.0, 40.0, 100.0, 80.0, 50.0, -80.0])
    n = st.segment_crossings(0.0, 0.0, ex, ey, ROAD)
    # through a shared vertex (0, 50) counts once; the 200,100 path passes beside the road's
    # end (x = 100 at y = 50); stopping exactly on the road counts; going away does not.
    assert n.tolist() == [1, 1, 0, 0, 1, 1, 0]


def test_any_and_beyond_rules():
    # A U-shaped line crossed twice by a straight path: passes over it, but stops on the near
    # side.
    u_line = [np.array([[-10.0, 20.0], [10.0, 20.0], [10.0, 40.0], [-10.0, 40.0]])]
    ex, ey = np.array([0.0, 0.0]), np.array([60.0, 30.0])
    assert st.segment_crossings(0.0, 0.0, ex, ey, u_line).tolist() == [2, 1]
    assert st.crossing_mask(0.0, 0.0, ex, ey, u_line, "any").tolist() == [True, True]
    assert st.crossing_mask(0.0, 0.0, ex, ey, u_line, "beyond").tolist() == [False, True]
    with pytest.raises(ValueError):
        st.crossing_mask(0.0, 0.0, ex, ey, u_line, "sometimes")


def test_crossings_chunking_matches_single_pass(monkeypatch):
    rng = np.random.default_rng(2)
    ex, ey = rng.uniform(-100, 100, 3000), rng.uniform(-100, 100, 3000)
    line = [np.column_stack([np.linspace(-80, 80, 30), 20 + 10 * np.sin(np.arange(30))])]
    full = st.segment_crossings(0.0, -90.0, ex, ey, line)
    monkeypatch.setattr(st, "CROSSING_CHUNK_CELLS", 100)
    assert np.array_equal(st.segment_crossings(0.0, -90.0, ex, ey, line), full)
    assert 0 < full.sum()


def test_crossing_summary_table2():
    vol = np.array([0.2, 0.6, 1.0, 3.0, 0.4, 0.5])
    crossed = np.array([True, True, False, True, True, True])
    field = st.crossing_summary(np.array([0.7, 2.0, 5.0]), np.array([True, True, False]))
    row = st.crossing_summary(vol, crossed, 0.5, field=field)
    assert row["total_crossing"] == 5
    assert row["crossing_above_cut"] == 2          # 0.6 and 3.0; 0.5 is not above the cut
    assert row["total_blocks"] == 6
    assert row["crossing_pct_above_cut"] == pytest.approx(100 * 2 / 6)
    assert row["crossing_volume_m3"] == pytest.approx(4.7)
    assert row["crossing_volume_above_cut_m3"] == pytest.approx(3.6)
    assert field["crossing_volume_above_cut_m3"] == pytest.approx(2.7)
    assert row["volume_variation_pct"] == pytest.approx(100 * (3.6 - 2.7) / 2.7)
    assert np.isnan(field["volume_variation_pct"])


def test_paper_table2_sim1_row():
    # Sim#1 of Table 2: 46 of 83416 blocks above 0.5 m3 cross; 71.1 m3 against 64.9 m3 -> 9.6 %.
    vol = np.concatenate([np.full(46, 71.1 / 46), np.full(83416 - 46, 0.01)])
    crossed = np.zeros(83416, bool)
    crossed[:46] = True
    field = {"crossing_volume_above_cut_m3": 64.9}
    row = st.crossing_summary(vol, crossed, 0.5, field)
    assert row["volume_variation_pct"] == pytest.approx(9.6, abs=0.05)
    # The paper prints 0.55 in its "%" column: that is per mille.
    assert 10 * row["crossing_pct_above_cut"] == pytest.approx(0.55, abs=0.005)


def test_volume_distribution_cumulative_at_least_v():
    v, n_ge, p = st.volume_distribution([4.0, 1.0, 2.0, 2.0, 8.0])
    assert v.tolist() == [1.0, 2.0, 4.0, 8.0]
    assert n_ge.tolist() == [5, 4, 2, 1]
    assert p.tolist() == pytest.approx([1.0, 0.8, 0.4, 0.2])
