"""Barriers and evaluation lines against closed forms (rockfall.barriers, kernel crossings)."""
import math

import numpy as np
import pytest

from rockgis.rockfall import Params, Releases, STATUS_NAMES
from rockgis.rockfall.barriers import (BROKE_THROUGH, CROSSED, PASSED_OVER, STOPPED, Barriers,
                                       design_curves, exceedance, summary_rows)
from rockgis_dev.kernel_cases import assert_same_run, exact, plane, run, slope_run, table

G = 9.81
DENSITY = Params().rock_density
BARRIER = STATUS_NAMES.index("barrier")


def _fence(x0, y0, x1, y1, capacity_kj, height_m, share=None):
    b = Barriers()
    b.add_barrier(np.array([[x0, y0], [x1, y1]]), capacity_kj, height_m, name="net")
    return b


def _throw(barriers, vx=10.0, h0=20.0, x0=20.0, **kw):
    """A block thrown horizontally (vx, m/s) from h0 m over a flat plane, west to east."""
    terr = plane(rows=60, cols=300, cell=1.0, z0=100.0)
    rel = Releases([x0], [30.0], h0, 1.0, vx=vx)
    return run(terr, rel, exact(rolling=True, **kw), table(0.3, 0.5, 0.6), barriers=barriers)


def _flight_at(xb, vx=10.0, h0=20.0, x0=20.0):
    """(passing height, kinetic energy kJ, speed) of the throw at x = xb (closed form)."""
    t = (xb - x0) / vx
    v2 = vx ** 2 + (G * t) ** 2
    return h0 - 0.5 * G * t * t, 0.5 * DENSITY * v2 / 1000.0, math.sqrt(v2)


def test_a_flight_crossing_a_barrier_meets_it_on_the_parabola():
    xb = 33.7
    hc, e, speed = _flight_at(xb)
    res = _throw(_fence(xb, 0.0, xb, 60.0, 10.0 * e, 50.0))
    c = res.crossings
    assert c["line"].tolist() == [0]
    assert c["outcome"][0] == STOPPED
    assert c["x"][0] == pytest.approx(xb, abs=1e-6)
    assert c["y"][0] == pytest.approx(30.0, abs=1e-9)
    assert c["passing_height_m"][0] == pytest.approx(hc, abs=1e-6)
    assert c["z"][0] == pytest.approx(100.0 + hc, abs=1e-6)
    assert c["energy_kj"][0] == pytest.approx(e, rel=1e-9)
    assert c["speed_m_s"][0] == pytest.approx(speed, rel=1e-9)
    assert c["residual_energy_kj"][0] == 0.0
    assert c["angle_deg"][0] == pytest.approx(90.0)
    assert c["direction"][0] == 1  # eastwards across a line drawn northwards: from its left
    assert c["time_s"][0] == pytest.approx((xb - 20.0) / 10.0, rel=1e-12)
    s = res.stops
    # held: it drops to the foot of the barrier
    assert s["status"].tolist() == [BARRIER]
    assert s["x"][0] == pytest.approx(xb, abs=1e-6)
    assert s["z"][0] == pytest.approx(100.0, abs=1e-9)
    assert s["final_speed"][0] == 0.0
    assert res.summary["barrier_volume"] == pytest.approx(1.0)
    # nothing passes the barrier's cells beyond it
    assert not res.passage[:, int(xb) + 1:].any()


def test_a_flight_breaks_through_with_the_documented_energy():
    xb = 33.7
    hc, e, speed = _flight_at(xb)
    cap = 0.4 * e
    for share in (0.8, 0.5):
        res = _throw(_fence(xb, 0.0, xb, 60.0, cap, 50.0), barrier_residual_share=share)
        c = res.crossings
        assert c["outcome"].tolist() == [BROKE_THROUGH]
        assert c["residual_energy_kj"][0] == pytest.approx(share * (e - cap), rel=1e-9)
        # it flies on, slower, in the same direction: lands beyond the line
        free = _throw(None)
        assert res.stops["status"][0] != BARRIER
        assert xb < res.stops["x"][0] < free.stops["x"][0]


def test_a_flight_over_a_lower_barrier_passes_unchanged():
    xb = 33.7
    hc, e, _speed = _flight_at(xb)
    fence = _fence(xb, 0.0, xb, 60.0, 1e-3, 0.99 * hc)
    res = _throw(fence)
    assert res.crossings["outcome"].tolist() == [PASSED_OVER]
    assert res.crossings["residual_energy_kj"][0] == pytest.approx(e, rel=1e-9)
    assert_same_run(res, _throw(None))
    # just above the passing height it acts
    held = _throw(_fence(xb, 0.0, xb, 60.0, 1e-3, 1.01 * hc))
    assert held.crossings["outcome"].tolist() == [BROKE_THROUGH]


def _slide(barriers, length=40.0, v0=12.0, mu=0.35, theta_deg=15.0, **kw):
    """A block sliding down an incline (rises to the north) from y = 250 m with speed v0; the
    line is `length` m down the slope (horizontally)."""
    theta = math.radians(theta_deg)
    terr = plane(rows=400, cols=60, cell=1.0, slope_y=math.tan(theta), z0=0.0)
    rel = Releases([30.0], [250.0], 0.0, 1.0, vy=-v0 * math.cos(theta),
                   vz=-v0 * math.sin(theta))
    res = run(terr, rel, exact(rolling=True, stop_velocity=0.01, **kw), table(0.3, 0.5, mu),
              barriers=barriers)
    # closed form: v^2 = v0^2 + 2 g (sin - mu cos) s along the slope
    v2 = v0 ** 2 + 2.0 * G * (math.sin(theta) - mu * math.cos(theta)) * length / math.cos(theta)
    return res, 0.5 * DENSITY * v2 / 1000.0


def test_a_sliding_block_stops_below_capacity_and_breaks_through_above_it():
    yb = 250.0 - 40.0
    line = (10.0, yb, 50.0, yb)
    free, e = _slide(None)
    res, _e = _slide(_fence(*line, 1.001 * e, 2.0))
    c = res.crossings
    assert c["outcome"].tolist() == [STOPPED]
    assert c["energy_kj"][0] == pytest.approx(e, rel=1e-6)
    assert c["y"][0] == pytest.approx(yb, abs=1e-9)
    assert c["passing_height_m"][0] == 0.0
    assert res.stops["status"].tolist() == [BARRIER]
    assert res.stops["y"][0] == pytest.approx(yb, abs=1e-9)
    res, _e = _slide(_fence(*line, 0.999 * e, 2.0))
    c = res.crossings
    assert c["outcome"].tolist() == [BROKE_THROUGH]
    assert c["residual_energy_kj"][0] == pytest.approx(0.8 * 0.001 * e, rel=1e-3)
    assert c["direction"][0] == 1  # southwards across a line drawn eastwards: from its left
    # it slides on beyond the line, far less than without the barrier
    assert free.stops["y"][0] < res.stops["y"][0] < yb


def test_an_evaluation_line_changes_no_result():
    terr, rel, params = slope_run(n=40, seed=1)
    lines = Barriers()
    for y in (190.0, 150.0, 110.0):
        lines.add_evaluation_line(np.array([[0.0, y], [80.0, y + 3.0], [160.0, y]]))
    free = run(terr, rel, params)
    res = run(terr, rel, params, barriers=lines)
    assert_same_run(free, res)
    c = res.crossings
    assert c["line"].size > 40
    assert set(c["outcome"].tolist()) == {CROSSED}
    # once per direction at most
    keys = set(zip(c["block_id"].tolist(), c["line"].tolist(), c["direction"].tolist()))
    assert len(keys) == c["line"].size
    # every crossing of a line lies on it
    for k in range(c["line"].size):
        y_line = (190.0, 150.0, 110.0)[c["line"][k]]
        x = c["x"][k]
        expected = y_line + 3.0 * (x / 80.0 if x <= 80.0 else (160.0 - x) / 80.0)
        assert c["y"][k] == pytest.approx(expected, abs=1e-6)


def _fenced_slope():
    b = Barriers()
    b.add_barrier(np.array([[0.0, 150.0], [160.0, 150.0]]), 300.0, 3.0, name="net")
    b.add_evaluation_line(np.array([[0.0, 170.0], [160.0, 170.0]]), name="above")
    return b


@pytest.mark.parametrize("fragmentation", [False, True])
def test_mass_balance_and_determinism_with_barriers(fragmentation):
    terr, rel, params = slope_run(n=40, seed=1, fragmentation=fragmentation,
                                  energy_threshold_kj=50.0, survival_probability=0.3)
    res = run(terr, rel, params, barriers=_fenced_slope(), threads=1)
    s = res.stops
    assert s["volume_m3"].sum() == pytest.approx(rel.volume.sum(), rel=1e-12)
    held = s["status"] == BARRIER
    assert held.any()
    c = res.crossings
    stopped = c["outcome"] == STOPPED
    # a piece held by the net is one held crossing, at its stop
    assert sorted(c["block_id"][stopped].tolist()) == sorted(s["block_id"][held].tolist())
    assert np.all(np.abs(s["y"][held] - 150.0) < 1e-6)
    if fragmentation:
        assert res.summary["breakages"] > 0
        assert (c["generation"] > 0).any()
    for kw in ({"threads": 2}, {"threads": 2, "chunk_size": 3}, {"threads": 1, "chunk_size": 1}):
        other = run(terr, rel, params, barriers=_fenced_slope(), **kw)
        assert_same_run(res, other)
        for name in res.crossings:
            np.testing.assert_array_equal(res.crossings[name], other.crossings[name],
                                          err_msg=name)


def test_pieces_that_need_more_crossing_room_are_run_again(monkeypatch):
    from rockgis.rockfall import config
    terr, rel, params = slope_run(n=12, seed=1)
    lines = Barriers()
    for y in np.arange(120.0, 200.0, 4.0):
        lines.add_evaluation_line(np.array([[0.0, y], [160.0, y]]))
    res = run(terr, rel, params, barriers=lines)
    monkeypatch.setattr(config, "CROSSINGS_PER_PIECE_FIRST", 1)
    tight = run(terr, rel, params, barriers=lines)
    assert res.crossings["line"].size > 3 * 12
    for name in res.crossings:
        np.testing.assert_array_equal(res.crossings[name], tight.crossings[name], err_msg=name)


def test_summary_and_design_curves():
    terr, rel, params = slope_run(n=40, seed=1)
    lines = _fenced_slope()
    res = run(terr, rel, params, barriers=lines)
    rows = summary_rows(res.crossings, lines)
    assert [r["line"] for r in rows] == [0, 1]
    net, above = rows
    assert net["reaching"] == net["stopped"] + net["broke_through"] + net["passed_over"]
    assert above["reaching"] == above["crossed"]
    assert net["energy_p50"] <= net["energy_p95"] <= net["energy_p99"] <= net["energy_max"]
    curves = design_curves(res.crossings, 0)
    v, p = curves["energy_kj"]["all"]
    assert v.size == net["reaching"] and p[0] == 1.0 and np.all(np.diff(p) < 0)
    v, p = exceedance([3.0, 1.0, 2.0])
    assert v.tolist() == [1.0, 2.0, 3.0] and p.tolist() == [1.0, 2.0 / 3.0, 1.0 / 3.0]
    # runs: a row per run and one over all
    two = {k: np.concatenate([v, v]) for k, v in res.crossings.items()}
    two["run"] = np.repeat([1, 2], res.crossings["line"].size)
    rows = summary_rows(two, lines, runs=[1, 2])
    expected = [(0, 1), (0, 2), (0, 0), (1, 1), (1, 2), (1, 0)]
    assert [(r["line"], r["run"]) for r in rows] == expected
    assert rows[2]["reaching"] == 2 * rows[0]["reaching"]


def test_bad_lines_are_named():
    b = Barriers()
    with pytest.raises(ValueError, match="BARRIERS feature 7 .'top net'.: field capacity_kj"):
        b.add_barrier(np.array([[0.0, 0.0], [1.0, 0.0]]), 0.0, 3.0, name="top net", fid=7)
    with pytest.raises(ValueError, match="field height_m"):
        b.add_barrier(np.array([[0.0, 0.0], [1.0, 0.0]]), 100.0, -1.0)
    with pytest.raises(ValueError, match="crosses itself near \\(5.00, 0.00\\)"):
        b.add_barrier(np.array([[0.0, 0.0], [10.0, 0.0], [5.0, 5.0], [5.0, -5.0]]), 100.0, 3.0)
    with pytest.raises(ValueError, match="no length"):
        b.add_evaluation_line(np.array([[2.0, 2.0], [2.0, 2.0]]))
    # a closed ring is no self-crossing
    b.add_evaluation_line(np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 0.0]]))
    terr, rel, params = slope_run(n=2)
    b.add_barrier(np.array([[10.0, 100.0], [500.0, 100.0]]), 100.0, 3.0, fid=3)
    with pytest.raises(ValueError, match="BARRIERS feature 3: vertex \\(500.00, 100.00\\) is "
                                         "outside the DEM"):
        run(terr, rel, params, barriers=b)
