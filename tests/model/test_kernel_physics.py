"""The trajectory kernel against closed-form expectations (docs/model.md, "Numerics"; Eq. 3)."""
import math

import numpy as np
import pytest

from rockgis.rockfall import CoverageTable, Params, Releases, config
from rockgis_dev.kernel_cases import assert_same_run as _same
from rockgis_dev.kernel_cases import bumpy_slope, exact, plane, run, slope_run, table

G = config.GRAVITY
pytestmark = pytest.mark.kernel


def test_horizontal_throw_lands_on_the_parabola():
    # rn = rt = 0: the block stays where it first touches the ground
    terr = plane(rows=100, cols=100)
    h, vx, vy = 20.0, 10.0, -3.0
    rel = Releases([30.0], [80.0], h, 1.0, vx=vx, vy=vy)
    res = run(terr, rel, exact(rolling=False), table(0.0, 0.0))
    t = math.sqrt(2.0 * h / G)
    x_exp, y_exp = 30.0 + vx * t, 80.0 + vy * t
    dist = math.hypot(vx * t, vy * t)
    s = res.stops
    assert s["status"][0] == 0
    assert abs(math.hypot(s["x"][0] - x_exp, s["y"][0] - y_exp)) / dist < 1e-6
    assert s["runout_m"][0] == pytest.approx(dist, rel=1e-6)


def _first_contact(terr, x0, y0, z0, vx, vy, vz, dx=1e-3):
    """The first root of the clearance along a flight, independently of the kernel: the
    oracle's bilinear surface sampled every dx metres of ground track, then brentq."""
    from rockgis_dev import oracle
    from scipy.optimize import brentq

    def f(t):
        return z0 + vz * t - 0.5 * G * t * t - oracle.bilinear(terr, x0 + vx * t, y0 + vy * t)[0]
    dt = dx / math.hypot(vx, vy)
    t = 0.0
    while f(t + dt) > 0.0:
        t += dt
    return brentq(f, t, t + dt, xtol=1e-15, rtol=1e-15)


def test_landing_is_the_exact_root_of_the_clearance():
    # rn = rt = 0 and friction 1 (45 deg, steeper than the slope): the block stays where it
    # first touches the ground. The kernel solves the clearance in closed form on every half
    # cell: no time step, no tolerance to converge.
    terr = bumpy_slope()
    for x0, back, h, vx, vy in [(60.0, 10.0, 15.0, 2.0, -8.0), (100.0, 30.0, 3.0, -6.0, -1.0),
                                (40.0, 60.0, 8.0, 5.0, 5.0)]:
        y0 = terr.y_max - back
        rel = Releases([x0], [y0], h, 1.0, vx=vx, vy=vy)
        res = run(terr, rel, exact(rolling=False), table(0.0, 0.0, 1.0))
        t = _first_contact(terr, x0, y0, terr.height(x0, y0) + h, vx, vy, 0.0)
        s = res.stops
        assert math.hypot(s["x"][0] - (x0 + vx * t), s["y"][0] - (y0 + vy * t)) < 1e-9


def test_a_graze_over_a_bump_is_not_stepped_over():
    # a flat plane with one node raised by 1 m: a tent of four bilinear patches. A block
    # skims over its top 0.1 mm too low (in and out of the ground within 0.2 mm): a search
    # stepping along the parabola would step over it; the exact contact does not.
    terr = plane(rows=40, cols=40)
    dem = terr.dem.copy()
    dem[20, 20] += 1.0
    from rockgis.rockfall import Terrain
    tent = Terrain(dem, terr.x_min, terr.y_max, 1.0, 1.0)
    xn, yn = 20.5, tent.y_max - 20.5  # the raised node (cell centre)
    vx = 10.0
    x0 = xn - 3.0
    t_node = (xn - x0) / vx
    z0 = 101.0 - 1e-4 + 0.5 * G * t_node * t_node  # at the apex, 0.1 mm under the top there
    rel = Releases([x0], [yn], z0 - 100.0, 1.0, vx=vx)
    res = run(tent, rel, exact(rolling=False), table(0.0, 0.0, 2.0))  # rests on the tent
    s = res.stops
    t = _first_contact(tent, x0, yn, z0, vx, 0.0, 0.0, dx=1e-5)
    assert abs(s["x"][0] - (x0 + vx * t)) < 1e-9
    assert abs(s["x"][0] - xn) < 2e-4


def _second_impact(slope, v0, rn, rt):
    """Drop on the plane z = slope * y: the analytic second contact after Eq. 3."""
    n = np.array([0.0, -slope, 1.0]) / math.sqrt(1.0 + slope * slope)
    vn = v0 @ n
    vt = v0 - vn * n
    v1 = -rn * vn * n + rt * vt
    # z(t) = z1 + v1z t - g t^2 / 2 = slope * (y1 + v1y t), with z1 = slope * y1
    a, b = -0.5 * G, v1[2] - slope * v1[1]
    t = -b / a
    return v1, t


@pytest.mark.parametrize("rn,rt", [(1.0, 1.0), (0.6, 0.8)])
def test_rebound_on_a_plane_follows_eq3(rn, rt):
    slope = 0.3
    terr = plane(rows=400, cols=100, slope_y=slope, z0=0.0)
    h = 5.0
    x0, y0 = 50.0, 300.0
    rel = Releases([x0], [y0], h, 1.0)
    # max_impacts = 1: the piece stops (status limit) at its second contact
    res = run(terr, rel, exact(rolling=False, max_impacts=1), table(rn, rt))
    v_imp = math.sqrt(2.0 * G * h)
    v1, t = _second_impact(slope, np.array([0.0, 0.0, -v_imp]), rn, rt)
    s = res.stops
    assert s["status"][0] == 2
    assert s["x"][0] == pytest.approx(x0, abs=1e-9)
    assert s["y"][0] == pytest.approx(y0 + v1[1] * t, rel=1e-5)
    # energy at the second contact: speed after Eq. 3 plus the drop along the plane
    speed2 = math.sqrt(v1 @ v1 + 2.0 * G * (-slope * v1[1] * t))
    assert s["final_speed"][0] == pytest.approx(speed2, rel=1e-5)
    if rn == rt == 1.0:
        # reflection conserves the speed at the impact
        assert math.sqrt(v1 @ v1) == pytest.approx(v_imp, rel=1e-12)


def test_energy_never_increases_from_impact_to_impact():
    terr = bumpy_slope()
    rel = Releases([70.0], [225.0], 12.0, 2.0, vx=1.0, vy=-4.0)
    energies = []
    for k in range(1, 25):
        res = run(terr, rel, exact(rolling=False, max_impacts=k), table(0.7, 0.85))
        s = res.stops
        if s["status"][0] != 2:
            break
        energies.append(0.5 * s["final_speed"][0] ** 2 + G * s["z"][0])
    assert len(energies) > 5
    assert np.all(np.diff(energies) <= 1e-6 * np.abs(energies[:-1]))


@pytest.mark.parametrize("rolling", [True, False])
def test_block_at_rest_on_a_flat_plane_stays_put(rolling):
    terr = plane(rows=50, cols=50)
    rel = Releases([20.3, 31.7], [12.2, 40.9], 0.0, 1.0)
    res = run(terr, rel, exact(rolling=rolling), table(0.5, 0.5))
    s = res.stops
    assert np.all(s["status"] == 0)
    assert np.allclose(s["x"], [20.3, 31.7], atol=1e-12)
    assert np.allclose(s["y"], [12.2, 40.9], atol=1e-12)
    assert np.all(s["runout_m"] < 1e-9)
    assert np.all(s["impacts"] == 0)


@pytest.mark.parametrize("direction", ["down", "up"])
def test_sliding_distance_on_an_incline(direction):
    theta = math.radians(12.0)
    mu, v0 = 0.6, 12.0
    slope = math.tan(theta)
    terr = plane(rows=400, cols=60, cell=1.0, slope_y=slope, z0=0.0)
    # downhill is -y (the plane rises to the north)
    sign = -1.0 if direction == "down" else 1.0
    vy = sign * v0 * math.cos(theta)
    vz = sign * v0 * math.sin(theta) * 1.0
    rel = Releases([30.0], [200.0], 0.0, 1.0, vy=vy, vz=vz)
    res = run(terr, rel, exact(rolling=True, stop_velocity=0.01), table(0.3, 0.5, mu))
    if direction == "down":
        d = v0 ** 2 / (2.0 * G * (mu * math.cos(theta) - math.sin(theta)))
    else:
        d = v0 ** 2 / (2.0 * G * (mu * math.cos(theta) + math.sin(theta)))
    s = res.stops
    assert s["status"][0] == 0
    assert s["runout_m"][0] == pytest.approx(d * math.cos(theta), rel=0.01)
    assert s["x"][0] == pytest.approx(30.0, abs=1e-9)


def test_mirror_and_translation():
    terr, rel, params = slope_run(n=12, fragmentation=False)
    base = run(terr, rel, params)
    # translate by powers of two: the arithmetic stays exact
    from rockgis.rockfall import Releases as R, Terrain as T
    dx, dy = 1024.0, -2048.0
    t2 = T(terr.dem, terr.x_min + dx, terr.y_max + dy, terr.cell_w, terr.cell_h)
    r2 = R(rel.x + dx, rel.y + dy, rel.height, rel.volume)
    moved = run(t2, r2, params)
    np.testing.assert_allclose(moved.stops["x"], base.stops["x"] + dx, atol=1e-6)
    np.testing.assert_allclose(moved.stops["y"], base.stops["y"] + dy, atol=1e-6)
    np.testing.assert_array_equal(moved.passage, base.passage)
    # mirror west-east
    width = terr.cols * terr.cell_w
    t3 = T(terr.dem[:, ::-1].copy(), terr.x_min, terr.y_max, terr.cell_w, terr.cell_h)
    r3 = R(2 * terr.x_min + width - rel.x, rel.y, rel.height, rel.volume)
    mirrored = run(t3, r3, params)
    np.testing.assert_allclose(mirrored.stops["x"], 2 * terr.x_min + width - base.stops["x"],
                               atol=1e-4)
    np.testing.assert_allclose(mirrored.stops["y"], base.stops["y"], atol=1e-4)
    np.testing.assert_allclose(mirrored.stops["runout_m"], base.stops["runout_m"], atol=1e-4)


@pytest.mark.jit_only  # threads: numba's, so nothing to compare without the JIT
@pytest.mark.parametrize("fragmentation", [False, True])
def test_same_seed_same_result_for_any_threads_and_chunks(fragmentation):
    terr, rel, params = slope_run(n=30, fragmentation=fragmentation, energy_threshold_kj=50.0,
                                  survival_probability=0.3)
    ref = run(terr, rel, params, seed=7, threads=1, chunk_size=30)
    if fragmentation:
        assert ref.summary["breakages"] > 0
    _same(ref, run(terr, rel, params, seed=7, threads=2, chunk_size=30))
    _same(ref, run(terr, rel, params, seed=7, threads=2, chunk_size=1))
    _same(ref, run(terr, rel, params, seed=7, threads=2, chunk_size=7))
    _same(ref, run(terr, rel, params, seed=7))
    other = run(terr, rel, params, seed=8)
    assert not np.array_equal(other.stops["x"][:5], ref.stops["x"][:5])


def test_rasters_count_every_crossed_cell_once_per_block():
    terr = plane(rows=60, cols=60)
    # a block thrown diagonally with rn = rt = 0 lands after crossing a known set of cells
    rel = Releases([10.2], [50.3], 5.0, 1.0, vx=8.0, vy=-6.0)
    res = run(terr, rel, exact(rolling=False), table(0.0, 0.0))
    s = res.stops
    # cells of the straight ground track from release to landing (dense sampling)
    t = np.linspace(0.0, 1.0, 200001)
    xs = 10.2 + (s["x"][0] - 10.2) * t
    ys = 50.3 + (s["y"][0] - 50.3) * t
    rows, cols = terr.cell_of(xs, ys)
    expected = np.zeros(terr.shape, np.int32)
    expected[rows, cols] = 1
    np.testing.assert_array_equal(res.passage, expected)
    assert res.reach_probability.max() == 1.0
    # the release cell holds the largest passing height
    r0, c0 = terr.cell_of(10.2, 50.3)
    assert res.height_max[r0, c0] == pytest.approx(5.0, abs=0.01)
    assert res.height_max.max() == res.height_max[r0, c0]


def test_energy_and_height_summaries_are_consistent():
    terr, rel, params = slope_run(n=40, fragmentation=False)
    res = run(terr, rel, params)
    passed = res.passage > 0
    assert passed.sum() > 100
    for stat in ("energy", "height"):
        mx = getattr(res, stat + "_max")
        mean = getattr(res, stat + "_mean")
        p95 = getattr(res, stat + "_p95")
        assert np.all(mean[passed] <= mx[passed] * (1 + 1e-6) + 1e-6)
        assert np.all(p95[passed] <= mx[passed] + 1e-9)
        assert np.all(p95[passed] >= 0)
        assert np.all(mx[~passed] == 0)
    # one block per cell: mean == max
    single = res.passage == 1
    np.testing.assert_allclose(res.energy_mean[single], res.energy_max[single], rtol=1e-5,
                               atol=1e-5)


def test_leaving_the_dem_and_nodata_end_with_left_dem():
    terr = plane(rows=40, cols=40, slope_y=1.0, z0=0.0)  # steep: everything runs south
    rel = Releases([20.0, 10.0], [35.0, 35.0], 1.0, 1.0)
    res = run(terr, rel, exact(rolling=True), table(0.5, 0.9, 0.1))
    assert np.all(res.stops["status"] == 1)
    assert np.all(np.isfinite(terr.height(res.stops["x"], res.stops["y"])))
    # a nodata hole across the path
    dem = terr.dem.copy()
    mask = np.zeros(dem.shape, bool)
    mask[20:23, :] = True
    from rockgis.rockfall import Terrain
    holed = Terrain(dem, terr.x_min, terr.y_max, 1.0, 1.0, nodata_mask=mask)
    res = run(holed, rel, exact(rolling=True), table(0.5, 0.9, 0.1))
    assert np.all(res.stops["status"] == 1)
    assert np.all(res.stops["y"] > holed.y_max - 23.0)


@pytest.mark.parametrize("rolling", [True, False])
def test_a_hole_inside_the_dem_ends_with_nodata(rolling):
    """Nodata not connected to the raster's border is a hole: pieces that reach it end with
    status nodata (code 3) before it, in flight and in contact; their volume is counted."""
    from rockgis.rockfall import STATUS_NAMES, Terrain

    terr = plane(rows=40, cols=40, slope_y=1.0, z0=0.0)
    # without rolling: thrown south, so that the flight itself enters the hole
    rel = (Releases([20.0, 15.0], [35.0, 35.0], 1.0, 1.0) if rolling
           else Releases([20.0, 15.0], [30.0, 30.0], 5.0, 1.0, vy=-6.0))
    mask = np.zeros(terr.dem.shape, bool)
    mask[20:23, 3:37] = True                      # across the path, not touching the border
    holed = Terrain(terr.dem.copy(), terr.x_min, terr.y_max, 1.0, 1.0, nodata_mask=mask)
    assert holed.nodata[21, 20] == 2
    res = run(holed, rel, exact(rolling=rolling), table(0.5, 0.9, 0.1))
    assert [STATUS_NAMES[k] for k in res.stops["status"]] == ["nodata", "nodata"]
    assert np.all(res.stops["y"] > holed.y_max - 23.0)
    assert res.summary["nodata_volume"] == pytest.approx(2.0)
    assert res.summary["left_dem_volume"] == 0.0
    holes = holed.holes()
    assert holes["cells"] == 3 * 34 and holes["patches"] == 1
    assert holes["bbox"] == (3.0, 40.0 - 23.0, 37.0, 40.0 - 20.0)


def test_nodata_codes_tell_holes_from_the_outline():
    from rockgis.rockfall.terrain import nodata_codes

    mask = np.zeros((8, 8), bool)
    mask[0, :] = True                  # outline along the northern edge
    mask[1, 3] = mask[2, 4] = True     # joined to it diagonally: outline too
    mask[5, 5] = True                  # a hole
    mask[4:6, 1] = True                # another hole
    codes = nodata_codes(mask)
    assert codes[0].tolist() == [1] * 8 and codes[1, 3] == 1 and codes[2, 4] == 1
    assert codes[5, 5] == 2 and codes[4, 1] == 2 and codes[5, 1] == 2
    assert int((codes == 0).sum()) == int((~mask).sum())
    assert not nodata_codes(np.zeros((3, 3), bool)).any()


def test_windows_of_an_array_reader_keep_the_holes():
    """A window alone cannot tell a hole from the outline: ArrayReader classifies the whole
    grid once, so a distributed task sees the same holes as the local run."""
    from rockgis.rockfall import Terrain
    from rockgis.rockfall.distributed import ArrayReader

    dem = np.zeros((30, 30))
    mask = np.zeros(dem.shape, bool)
    mask[10:12, 10:20] = True
    reader = ArrayReader(dem, (0.0, 1.0, 0.0, 30.0, 0.0, -1.0), mask)
    win_dem, win_nodata, _c, _v = reader.read(0, 12, 20, 10)   # cuts the hole at its edge
    win = Terrain(win_dem, 12.0, 30.0, 1.0, 1.0, win_nodata, window=(0, 12, 0.0, 30.0))
    assert win.nodata[10, 0] == 2 and win.nodata[11, 7] == 2
    whole = Terrain(dem, 0.0, 30.0, 1.0, 1.0, mask)
    assert ArrayReader.from_terrain(whole).nodata[10, 10] == 2


def test_safety_limits_end_with_limit():
    terr = plane(rows=100, cols=100)
    rel = Releases([50.0], [50.0], 10.0, 1.0)
    # rn = rt = 1 on a flat plane: it bounces for ever but for the impact limit
    res = run(terr, rel, exact(rolling=False, max_impacts=50), table(1.0, 1.0))
    assert res.stops["status"][0] == 2
    # it rebounds max_impacts times and stops at the next contact
    assert res.stops["impacts"][0] == 51
    res = run(terr, rel, exact(rolling=False, max_time_s=5.0), table(1.0, 1.0))
    assert res.stops["status"][0] == 2


def test_size_law_is_monotone_bounded_and_exact_at_1m3():
    from rockgis.rockfall.kernel.propagate import size_law
    from rockgis.rockfall.simulate import _param_vector
    terr = plane(rows=4, cols=4)
    from rockgis.rockfall import Params
    prm = _param_vector(Params(), terr)
    vols = np.logspace(-4, 5, 200)
    for r0 in (0.2, 0.52, 0.7, 0.97, 1.0):
        r = np.array([size_law(r0, v, prm) for v in vols])
        assert size_law(r0, 1.0, prm) == pytest.approx(r0, abs=1e-15)
        assert np.all(np.diff(r) >= -1e-15)
        assert r.max() <= max(r0, config.RESTITUTION_CEILING) + 1e-15
        assert r.min() >= r0 * (1 - config.SIZE_EFFECT) - 1e-15
        assert r[-1] > r0 or r0 >= config.RESTITUTION_CEILING


def test_validation_names_the_culprit():
    from rockgis.rockfall import Params
    terr = plane(rows=20, cols=20)
    with pytest.raises(ValueError, match="outside the DEM"):
        run(terr, Releases([500.0], [5.0], 1.0, 1.0), Params())
    with pytest.raises(ValueError, match="survival_probability"):
        run(terr, Releases([5.0], [5.0], 1.0, 1.0), Params(survival_probability=1.5))
    with pytest.raises(ValueError, match="volume"):
        Releases([5.0], [5.0], 1.0, -1.0)
    with pytest.raises(ValueError, match="class"):
        run(terr, Releases([5.0], [5.0], 1.0, 1.0), Params(),
            coverage=np.full(terr.shape, 9))


def test_kernel_agrees_with_the_plain_python_oracle(monkeypatch):
    from rockgis_dev import oracle
    # the oracle finds its contacts near machine precision, as the kernel does (closed form)
    monkeypatch.setattr(config, "CONTACT_TOLERANCE_M", 1e-11)
    terr = bumpy_slope()
    rng = np.random.default_rng(5)
    n = 6
    x = rng.uniform(50.0, 110.0, n)
    y = terr.y_max - rng.uniform(8.0, 16.0, n)
    rel = Releases(x, y, 6.0, 1.0)
    params = exact(rolling=False, restitution_variation=0.15)
    # friction 1 (45 deg): every stop of the bouncing oracle is also a place to rest
    res = run(terr, rel, params, table(0.45, 0.6, 1.0), seed=3)
    for k in range(n):
        z0 = terr.height(x[k], y[k]) + 6.0
        ox, oy, oz, imp, status = oracle.bounce(terr, x[k], y[k], z0, 0.0, 0.0, 0.0, 0.45,
                                                0.6, 0.15, params.stop_velocity, 3, k)
        s = res.stops
        assert s["status"][k] == status
        assert s["impacts"][k] == imp
        # the last bounces are centimetres high: rounding differences grow there
        assert math.hypot(s["x"][k] - ox, s["y"][k] - oy) < 1e-2
    # the first rebounds agree to a micrometre
    early = run(terr, rel, exact(rolling=False, restitution_variation=0.15, max_impacts=2),
                table(0.45, 0.6, 1.0), seed=3)
    for k in range(n):
        z0 = terr.height(x[k], y[k]) + 6.0
        ox, oy, oz, imp, status = oracle.bounce(terr, x[k], y[k], z0, 0.0, 0.0, 0.0, 0.45,
                                                0.6, 0.15, params.stop_velocity, 3, k,
                                                max_impacts=3)
        if early.stops["status"][k] == 2:
            assert math.hypot(early.stops["x"][k] - ox, early.stops["y"][k] - oy) < 1e-6


def test_a_window_of_the_dem_computes_what_the_whole_dem_computes():
    from rockgis.rockfall import Terrain
    terr, rel, params = slope_run(n=20, fragmentation=True, energy_threshold_kj=20.0,
                                  survival_probability=0.3)
    full = run(terr, rel, params, seed=4)
    r0, c0 = 2, 3
    sub = terr.dem[r0:, c0:-2]
    win = Terrain(sub, terr.x_min + c0 * terr.cell_w, terr.y_max - r0 * terr.cell_h,
                  terr.cell_w, terr.cell_h, window=(r0, c0, terr.x_min, terr.y_max))
    part = run(win, rel, params, seed=4)
    assert np.all(part.stops["status"] == full.stops["status"])
    for k in full.stops:
        np.testing.assert_array_equal(part.stops[k], full.stops[k], err_msg=k)
    for name in full.RASTERS:
        np.testing.assert_array_equal(getattr(part, name),
                                      getattr(full, name)[r0:, c0:-2], err_msg=name)


# ---- the contact phase (rolling / sliding): slope breaks, take-off, closed forms ----------

def _profile(slopes, breaks, rows=300, cols=12, cell=1.0, z0=1000.0):
    """A DEM constant along x that falls to the south with slope slopes[k] (tan) between
    the distances breaks[k - 1] and breaks[k] from the northern edge. Breaks at cell centres
    are sharp: two bilinear patches meet there with the two slopes."""
    d = (np.arange(rows) + 0.5) * cell
    z = np.empty(rows)
    z[0] = z0
    for k in range(1, rows):
        z[k] = z[k - 1] - slopes[int(np.searchsorted(breaks, d[k - 1], side="right"))] * cell
    from rockgis.rockfall import Terrain
    return Terrain(z[:, None] + np.zeros((1, cols)), 0.0, rows * cell, cell, cell)


def _slide(terr, d0, v0, slope, **kw):
    """A block on the ground at distance d0 from the northern edge, sliding south at v0
    along the ground of the given slope."""
    a = math.atan(slope)
    return Releases([5.3], [terr.y_max - d0], 0.0, 1.0, vy=-v0 * math.cos(a),
                    vz=-v0 * math.sin(a), **kw)


def test_sliding_over_convex_breaks_is_never_caught():
    # rt = 1, no perturbation: before, the take-off test looked ahead and the flight started
    # on the patch behind the break: impacts of no length on the spot, for ever (status limit)
    breaks = [40.5, 80.5, 120.5, 160.5]
    terr = _profile([0.1, 0.2, 0.35, 0.5, 0.7], breaks)
    for v0 in (0.6, 3.0, 8.0):
        res = run(terr, _slide(terr, 10.5, v0, 0.1), exact(rolling=True),
                  table(0.3, 1.0, 0.1))
        s = res.stops
        assert s["status"][0] == 1  # slid off the DEM's southern edge
        assert s["impacts"][0] <= 2 * len(breaks)
        assert res.summary["zero_length_flights"] == 0


def test_take_off_at_the_break_and_landing_on_the_parabola():
    # frictionless: the speed at the break is known; the block takes off exactly there and
    # lands where the parabola meets the plane below
    s1, s2, d_break, d0, v0 = 0.2, 0.5, 50.5, 20.5, 8.0
    terr = _profile([s1, s2], [d_break])
    res = run(terr, _slide(terr, d0, v0, s1), exact(rolling=True), table(0.3, 1.0, 0.0),
              trajectories=True)
    xyz = res.trajectories[0][2]
    y_b = terr.y_max - d_break
    z_b = terr.height(5.3, y_b)
    v_b = math.sqrt(v0 * v0 + 2.0 * G * s1 * (d_break - d0))
    # a vertex at every take-off (and landing): the last one near the break is the take-off
    near = np.hypot(xyz[:, 1] - y_b, xyz[:, 2] - z_b)
    k = int(np.nonzero(near < 1e-3)[0][-1])
    assert near[k] < 1e-6 and xyz[k, 0] == 5.3
    # the parabola from the break, v_b along the upper slope, meets z = z_b - s2 (y_b - y)
    vh = v_b / math.sqrt(1.0 + s1 * s1)
    t = 2.0 * vh * (s2 - s1) / G
    d_land = vh * t
    after = xyz[k + 1:]
    ground = np.abs(after[:, 2] - terr.height(after[:, 0], after[:, 1])) < 1e-9
    land = after[int(np.argmax(ground))]
    assert ground.any()
    assert abs(land[1] - (y_b - d_land)) < 1e-6
    assert abs(land[2] - (z_b - s2 * d_land)) < 1e-6
    # in flight in between: above the ground
    between = after[:int(np.argmax(ground))]
    assert between.size and np.all(between[:, 2] > terr.height(between[:, 0], between[:, 1]))


def test_a_concave_break_is_one_impact_with_the_normal_speed_of_the_geometry():
    # frictionless slide down 0.7 onto 0.2; rn = 0, rt = 1: the impact takes exactly the
    # normal speed v sin(delta) away, once; the rest of the slide keeps the energy
    s1, s2, d_break, d0, v0 = 0.7, 0.2, 60.5, 20.5, 5.0
    terr = _profile([s1, s2], [d_break], rows=120)
    res = run(terr, _slide(terr, d0, v0, s1), exact(rolling=True), table(0.0, 1.0, 0.0))
    s = res.stops
    assert s["status"][0] == 1 and s["impacts"][0] == 1
    v_b = math.sqrt(v0 * v0 + 2.0 * G * s1 * (d_break - d0))
    delta = math.atan(s1) - math.atan(s2)
    z_b = terr.height(5.3, terr.y_max - d_break)
    v_after2 = s["final_speed"][0] ** 2 - 2.0 * G * (z_b - s["z"][0])
    vn = math.sqrt(v_b * v_b - v_after2)
    assert vn == pytest.approx(v_b * math.sin(delta), rel=1e-6)


@pytest.mark.parametrize("mu,v0", [(0.3, 3.0), (0.9, 16.0)])
def test_oblique_sliding_across_many_cells_follows_the_energy_balance(mu, v0):
    # a plane whose fall line crosses the grid at 30 deg: the block slides down it, straight
    # across cell and patch boundaries, v^2 = v0^2 + 2 g L (sin a - mu cos a)
    phi, slope = math.radians(30.0), 0.6
    terr = plane(rows=160, cols=160, slope_x=slope * math.cos(phi),
                 slope_y=slope * math.sin(phi), z0=0.0)
    a = math.atan(slope)
    ex, ey = -math.cos(phi), -math.sin(phi)  # downhill, horizontal
    vh, vz = v0 * math.cos(a), -v0 * math.sin(a)
    x0, y0 = 120.2, 130.7
    rel = Releases([x0], [y0], 0.0, 1.0, vx=vh * ex, vy=vh * ey, vz=vz)
    res = run(terr, rel, exact(rolling=True, stop_velocity=0.01), table(0.3, 0.5, mu))
    s = res.stops
    dist = s["runout_m"][0]
    assert dist > 40.0  # across many cells
    # on the fall line through the start
    assert abs((s["x"][0] - x0) * ey - (s["y"][0] - y0) * ex) < 1e-6
    ell = dist / math.cos(a)
    expect = v0 * v0 + 2.0 * G * ell * (math.sin(a) - mu * math.cos(a))
    if s["status"][0] == 0:
        assert expect == pytest.approx(0.0, abs=1e-6 * v0 * v0)
    else:
        assert s["final_speed"][0] ** 2 == pytest.approx(expect, rel=1e-6)


def test_a_limit_in_the_contact_phase_reports_speed_and_position_of_one_instant():
    # sliding up an incline, stopped by max_time_s: the reported speed is the one at the
    # reported position (closed form), not the one at the start of the last step
    theta, mu, v0 = math.radians(12.0), 0.6, 12.0
    slope = math.tan(theta)
    terr = plane(rows=400, cols=60, slope_y=slope, z0=0.0)
    rel = Releases([30.2], [200.0], 0.0, 1.0, vy=v0 * math.cos(theta), vz=v0 * math.sin(theta))
    for t_max in (0.3, 0.77, 1.4):
        res = run(terr, rel, exact(rolling=True, max_time_s=t_max), table(0.3, 0.5, mu))
        s = res.stops
        assert s["status"][0] == 2
        ell = s["runout_m"][0] / math.cos(theta)
        expect = v0 * v0 - 2.0 * G * ell * (math.sin(theta) + mu * math.cos(theta))
        assert s["final_speed"][0] ** 2 == pytest.approx(expect, rel=1e-6)


def test_energy_never_increases_over_any_event_with_rolling():
    # rolling on, perturbation and size effect on: stopped by max_time_s at ever later
    # times, the piece's energy (per unit mass) at the stop never grows
    terr = bumpy_slope()
    from rockgis.rockfall import Params
    params = dict(restitution_variation=0.15, size_effect=0.1, fragmentation=False,
                  rolling=True)
    for x0, vol in ((70.0, 30.0), (95.0, 0.2)):
        rel = Releases([x0], [225.0], 12.0, vol, vx=1.0, vy=-4.0)
        energies = []
        for t in np.arange(0.05, 40.0, 0.05):
            res = run(terr, rel, Params(max_time_s=t, **params), table(0.9, 0.95, 0.5),
                      seed=2)
            s = res.stops
            if s["status"][0] != 2:
                break
            energies.append(0.5 * s["final_speed"][0] ** 2 + G * s["z"][0])
        assert len(energies) > 100
        assert np.all(np.diff(energies) <= 1e-9 * np.abs(energies[:-1]))


def test_the_ceiling_holds_after_the_perturbation():
    from rockgis.rockfall.kernel.propagate import restitution, size_factor
    from rockgis.rockfall.simulate import _param_vector
    from rockgis.rockfall import Params
    prm = _param_vector(Params(), plane(rows=4, cols=4))
    f = size_factor(1e4, prm)
    assert f > 1.09
    for r0 in (0.8, 0.87, 0.9, 0.97):
        top = restitution(r0, f, 0.15, 1.0 - 2.0 ** -53, prm)
        assert top <= config.RESTITUTION_CEILING < 1.0
    # below the ceiling: the law and the perturbation as they are
    assert restitution(0.5, f, 0.15, 0.75, prm) == pytest.approx(0.5 * f * 1.075, rel=1e-15)
    # a table value of 1 (asked for: no loss) is kept, never exceeded
    assert restitution(1.0, f, 0.15, 0.99, prm) == 1.0
    assert restitution(1.0, 1.0, 0.0, 0.5, prm) == 1.0


@pytest.mark.parametrize("rolling", [False, True])
def test_nothing_comes_to_rest_on_a_face_steeper_than_friction(rolling):
    # a 60 deg cliff over a 30 deg talus; friction 0.7 (35 deg): blocks may rest on the
    # talus, never on the face (before, with rolling off, a quarter stopped on the face)
    from rockgis_dev import oracle
    terr = _profile([math.tan(math.radians(60.0)), math.tan(math.radians(30.0))], [60.5],
                    rows=400, cols=40)
    rng = np.random.default_rng(4)
    n = 200
    rel = Releases(rng.uniform(5.0, 35.0, n), terr.y_max - rng.uniform(2.0, 8.0, n), 2.0,
                   rng.uniform(0.1, 10.0, n))
    from rockgis.rockfall import Params
    res = run(terr, rel, Params(fragmentation=False, rolling=rolling),
              table(0.52, 0.70, 0.7), seed=3)
    s = res.stops
    stopped = s["status"] == 0
    assert stopped.sum() > n // 2
    for x, y in zip(s["x"][stopped], s["y"][stopped]):
        # the gentler of the patches on either side of the point (a stop on a break)
        grads = [oracle.bilinear(terr, x, y + e)[1:] for e in (-1e-7, 1e-7)]
        assert min(math.hypot(gx, gy) for gx, gy in grads) <= 0.7 + 1e-9
    assert np.all(terr.y_max - s["y"][stopped] > 60.5)


def test_the_momentum_of_the_fragments_is_bounded_by_the_cone():
    # Eq. 8 gives every fragment the same speed v; the directions spread in the cone, so
    # the fragments' momentum is M v times the mass-weighted mean direction: within
    # 1 - cos(theta/2) of M v along the axis and sin(theta/2) across it (directions folded
    # back above the ground are closer to the axis, not farther). Exact conservation is out
    # of reach: the same speed for all and any spread cannot give |P| = M v.
    from rockgis.rockfall.kernel.propagate import cone_direction
    rng = np.random.default_rng(1)
    for theta in (10.0, 40.0):
        half = math.radians(theta) / 2.0
        for _ in range(200):
            n = np.array([0.0, -0.4, 1.0]) / math.sqrt(1.16)
            ax = rng.normal(size=3)
            ax -= min(0.0, ax @ n) * n * rng.uniform(1.0, 2.0)  # above the ground or on it
            ax /= np.linalg.norm(ax)
            m = rng.uniform(0.01, 5.0, 12)
            d = np.array([cone_direction(*ax, math.cos(half), *n, rng.random(), rng.random())
                          for _ in m])
            assert np.all(d @ ax >= math.cos(half) - 1e-12)
            assert np.all(d @ n >= -1e-12)
            p = (m[:, None] * d).sum(axis=0) / m.sum()
            along = p @ ax
            assert 1.0 - along <= 1.0 - math.cos(half) + 1e-12
            assert np.linalg.norm(p - along * ax) <= math.sin(half) + 1e-12


def test_a_block_follows_a_crease_along_its_line():
    # a V-shaped gully: two planes meet along a patch boundary that falls to the south with
    # slope s; a block sliding down the gully line stays on it and keeps the line's energy
    # balance v^2 = v0^2 + 2 g L (sin a - mu cos a) (friction of the line's inclination)
    from rockgis.rockfall import Terrain
    s, k, mu, v0 = 0.5, 0.3, 0.2, 2.0
    rows, cols = 200, 41
    xc = np.arange(cols) + 0.5
    yc = rows - (np.arange(rows) + 0.5)
    x_line = xc[20]
    dem = s * yc[:, None] + k * np.abs(xc[None, :] - x_line)
    terr = Terrain(dem, 0.0, float(rows), 1.0, 1.0)
    a = math.atan(s)
    rel = Releases([x_line], [180.2], 0.0, 1.0, vy=-v0 * math.cos(a), vz=-v0 * math.sin(a))
    res = run(terr, rel, exact(rolling=True), table(0.3, 0.5, mu))
    st = res.stops
    assert st["status"][0] == 1 and st["impacts"][0] == 0
    assert st["x"][0] == pytest.approx(x_line, abs=1e-9)
    ell = st["runout_m"][0] / math.cos(a)
    expect = v0 * v0 + 2.0 * G * ell * (math.sin(a) - mu * math.cos(a))
    assert st["final_speed"][0] ** 2 == pytest.approx(expect, rel=1e-6)


@pytest.mark.parametrize("rolling", [True, False])
def test_a_block_in_a_bowl_comes_to_rest_in_it(rolling):
    # a bowl steeper than friction everywhere but near its bottom: the block swings and
    # comes to rest inside it (stopped, not caught by a safety limit)
    from rockgis.rockfall import Terrain
    n = 61
    c = (np.arange(n) + 0.5) - n / 2.0
    dem = 0.02 * (c[None, :] ** 2 + c[:, None] ** 2) + 0.3 * np.sin(c[None, :]) * np.cos(
        c[:, None])
    terr = Terrain(dem, 0.0, float(n), 1.0, 1.0)
    rel = Releases([15.3, 44.1, 30.7], [20.2, 40.9, 12.0], 0.0, 1.0, vx=[1.0, -2.0, 0.5],
                   vy=[3.0, 0.0, 2.0])
    res = run(terr, rel, exact(rolling=rolling), table(0.3, 0.6, 0.05))
    st = res.stops
    assert np.all(st["status"] == 0)
    assert np.all(np.hypot(st["x"] - n / 2.0, st["y"] - n / 2.0) < 20.0)


def test_rebounds_that_keep_no_speed_make_no_flights_of_no_length():
    # Rn = Rt = 5e-324 (the smallest double): after a rebound the velocity's squares underflow
    # to 0, so "speed" is 0 while the normal part is a positive denormal. Before, the contact
    # phase read that as a take-off at a convex break; the flight had no length, landed at
    # once, and the two took turns for ever (a hang found by the property test). A speed
    # under the kernel's floor is rest: the ground alone decides whether the piece slides on.
    from rockgis.rockfall import Terrain
    rng = np.random.default_rng(7)
    terr = Terrain(100.0 + rng.normal(0.0, 5.0, (30, 21)), 1000.0, 5000.0, 2.0, 2.0)
    x0, y0, x1, y1 = terr.extent()
    n = 200
    rel = Releases(rng.uniform(x0 + 2.0, x1 - 2.0, n), rng.uniform(y0 + 2.0, y1 - 2.0, n),
                   rng.uniform(0.0, 30.0, n), 10.0, vx=rng.normal(0.0, 3.0, n),
                   vy=rng.normal(0.0, 3.0, n))
    tbl = CoverageTable([1], ["any"], [5e-324], [5e-324], [1.0])
    res = run(terr, rel, Params(rolling=True, fragmentation=False), tbl, seed=3)
    assert res.summary["zero_length_flights"] == 0
    assert not np.any(res.stops["status"] == 2)  # none caught by a safety limit


def test_a_stop_on_the_edge_of_a_nodata_patch_is_on_the_terrain():
    # the contact phase ends its steps on patch edges; a piece stopped on the edge between a
    # patch on data and one with a nodata corner is on the terrain (the edge's height is the
    # same from both sides), whichever patch a point on the edge is assigned to
    from rockgis.rockfall import Terrain
    dem = np.full((6, 6), 50.0)
    mask = np.zeros((6, 6), bool)
    mask[4, 2] = True
    terr = Terrain(dem, 0.0, 6.0, 1.0, 1.0, nodata_mask=mask)
    # cell centres at x, y = 0.5 ... 5.5; the nodata cell (row 4, column 2) is the corner of
    # patches (3, 1), (3, 2), (4, 1), (4, 2). y = 2.5 is the edge between patch rows 2 (on
    # data) and 3; x = 1.5 the edge between patch columns 0 (on data) and 1
    assert terr.height(2.2, 2.5) == pytest.approx(50.0)
    assert terr.height(1.5, 1.7) == pytest.approx(50.0)
    assert math.isnan(terr.height(2.2, 2.4))  # inside patch (3, 1)
    assert math.isnan(terr.height(2.5, 2.0))  # on the edge between (3, 1) and (3, 2)
    assert terr.height(1.4, 1.7) == pytest.approx(50.0)  # inside patch (3, 0)


@pytest.mark.parametrize("vh, vz0, t", [
    (5.0, 3.0, 0.2),      # rising the whole flight
    (5.0, 3.0, 1.5),      # through the apex
    (5.0, -2.0, 0.7),     # falling the whole flight
    (0.01, 8.0, 1.7),     # nearly vertical, through the apex
    (30.0, 0.5, 1e-4),    # a hop: short, nearly straight
    (2.0, 0.0, 3.0),      # from the apex
])
def test_the_path_of_a_flight_is_the_arc_length_of_its_parabola(vh, vz0, t):
    """parabola_length (the path counted against MAX_PATH and handed to fragments) against
    the integral of the speed, sqrt(vh^2 + (vz0 - g s)^2) over [0, t]."""
    from scipy.integrate import quad

    from rockgis.rockfall.kernel.propagate import parabola_length

    g = 9.81
    apex = vz0 / g
    points = [apex] if 0.0 < apex < t else None
    exact_length, _err = quad(lambda s: math.hypot(vh, vz0 - g * s), 0.0, t, points=points,
                              epsabs=0.0, epsrel=1e-13, limit=200)
    assert parabola_length(vh, vz0, t, g) == pytest.approx(exact_length, rel=1e-9)
    # a vertical flight: the distance travelled, up and down
    up = vz0 * vz0 / (2.0 * g) if 0.0 < apex < t else 0.0
    if up:
        down = 0.5 * g * (t - apex) ** 2
        assert parabola_length(0.0, vz0, t, g) == pytest.approx(up + down, rel=1e-12)
