"""Terrain roughness (coverage columns rg70, rg20, rg10) and block-to-block variability
(FRICTION_VARIATION): off, today's results to the bit; on, the effects the model claims
(docs/model.md, "Terrain roughness and block-to-block variability"), and one seed still
fixes a run."""
import math

import numpy as np
import pytest

from rockgis.rockfall import CoverageTable, Params, Releases, config
from rockgis_dev.kernel_cases import assert_same_run as _same, bumpy_slope, plane, run

pytestmark = pytest.mark.kernel


def rough_table(rg70, friction=0.35, rn=0.3, rt=0.8):
    """One class whose obstacles are rg70, 2 rg70 and 4 rg70 high (70, 20, 10 % of impacts)."""
    return CoverageTable([1], ["rough"], [rn], [rt], [friction], rg70=[rg70], rg20=[2 * rg70],
                         rg10=[4 * rg70])


def slope_releases(n, volume, seed=11):
    terr = bumpy_slope()
    rng = np.random.default_rng(seed)
    x = rng.uniform(60.0, 100.0, n)
    y = terr.y_max - rng.uniform(6.0, 10.0, n)
    return terr, Releases(x, y, 2.0, np.full(n, float(volume)))


@pytest.mark.parametrize("rolling", [True, False])
def test_roughness_columns_at_zero_and_variability_at_zero_give_todays_results(rolling):
    terr, rel = slope_releases(12, 0.5)
    params = Params(rolling=rolling, energy_threshold_kj=5.0, survival_probability=0.3)
    plain = CoverageTable([1], ["rough"], [0.3], [0.8], [0.35])
    ref = run(terr, rel, params, plain, seed=4)
    assert ref.summary["breakages"] > 0
    zeros = CoverageTable([1], ["rough"], [0.3], [0.8], [0.35], rg70=[0.0], rg20=[0.0],
                          rg10=[0.0])
    assert not zeros.has_roughness
    _same(ref, run(terr, rel, params, zeros, seed=4))
    _same(ref, run(terr, rel, Params(**{**params.__dict__, "friction_variation": 0.0}), plain,
                   seed=4))
    # and either one switched on changes them
    rough = run(terr, rel, params, rough_table(0.02), seed=4)
    varied = run(terr, rel, Params(**{**params.__dict__, "friction_variation": 0.3}), plain,
                 seed=4)
    for other in (rough, varied):
        assert not np.array_equal(other.stops["x"][:5], ref.stops["x"][:5])


def test_a_rougher_class_shortens_small_blocks_more_than_large_ones():
    means = {}
    for volume in (0.01, 10.0):
        terr, rel = slope_releases(200, volume)
        for rg in (0.0, 0.05):
            s = run(terr, rel, Params(fragmentation=False), rough_table(rg), seed=3).stops
            assert np.all(s["status"] == 0)
            means[volume, rg] = s["runout_m"].mean()
    small = means[0.01, 0.05] / means[0.01, 0.0]
    large = means[10.0, 0.05] / means[10.0, 0.0]
    # a 0.01 m3 block (R = 0.13 m) meets obstacles of its own size; a 10 m3 block (R = 1.3 m)
    # rolls over them
    assert small < 0.75
    assert large > 0.8
    assert small < large - 0.2


@pytest.mark.parametrize("rolling", [True, False])
def test_on_a_plane_the_lateral_spread_grows_with_roughness(rolling):
    # an incline falling to the south; every block thrown from one point, straight down it
    terr = plane(rows=300, cols=200, slope_y=0.5)
    n = 120
    rel = Releases(np.full(n, 100.0), np.full(n, 290.0), 5.0, np.full(n, 0.05))
    spreads = []
    for rg in (0.0, 0.02, 0.05, 0.1):
        s = run(terr, rel, Params(fragmentation=False, rolling=rolling), rough_table(rg),
                seed=3).stops
        spreads.append(float(np.std(s["x"])))
    assert spreads[0] < 1e-9  # a smooth plane: all down the fall line
    assert spreads[1] > 0.1
    assert np.all(np.diff(spreads) > 0.0), spreads


def test_roughness_acts_only_where_there_are_obstacles():
    # an incline of two classes side by side, the eastern one rough: blocks thrown down the
    # western one (which they never leave) are the same to the bit whether the other class
    # is rough or not (its roughness switches the draws on, but a class without obstacles
    # rebounds and rolls as before)
    terr = plane(rows=150, cols=100, slope_y=0.3)
    coverage = np.where(np.arange(100)[None, :] < 50, 1, 2) * np.ones((150, 1), dtype=np.int64)
    n = 50
    rel = Releases(np.linspace(20.0, 30.0, n), np.full(n, 140.0), 3.0, np.full(n, 0.05))

    def two(rg):
        return CoverageTable([1, 2], ["smooth", "rough"], [0.3, 0.3], [0.8, 0.8], [0.35, 0.35],
                             rg70=[0.0, rg], rg20=[0.0, rg], rg10=[0.0, rg])
    for rolling in (True, False):
        params = Params(fragmentation=False, rolling=rolling)
        ref = run(terr, rel, params, two(0.0), coverage=coverage, seed=2)
        assert np.all(ref.stops["x"] < 50.0)
        _same(ref, run(terr, rel, params, two(0.1), coverage=coverage, seed=2))


def test_every_piece_slides_with_its_own_friction_factor_uniform_within_its_bounds():
    # on a flat plane a block launched along the ground slides d = v0^2 / (2 g mu f): its
    # friction factor f is uniform in [1 - v, 1 + v), one draw a block
    from scipy import stats
    terr = plane(rows=100, cols=200)
    n, v0, mu, v = 300, 10.0, 0.35, 0.4
    rel = Releases(np.full(n, 20.0), np.linspace(30.0, 70.0, n), 0.0, np.full(n, 0.5), vx=v0)
    table = CoverageTable([1], ["meadow"], [0.3], [0.8], [mu])
    params = Params(fragmentation=False, friction_variation=v, stop_velocity=1e-3)
    s = run(terr, rel, params, table, seed=3).stops
    assert np.all(s["status"] == 0)
    f = v0 ** 2 / (2.0 * config.GRAVITY * mu * (s["x"] - 20.0))
    assert f.min() >= 1.0 - v - 1e-3 and f.max() <= 1.0 + v + 1e-3
    assert stats.kstest((f - (1.0 - v)) / (2.0 * v), "uniform").pvalue > 0.01
    # and without it, every block slides the same distance
    same = run(terr, rel, Params(fragmentation=False, stop_velocity=1e-3), table, seed=3).stops
    np.testing.assert_allclose(same["x"] - 20.0, v0 ** 2 / (2.0 * config.GRAVITY * mu),
                               rtol=1e-3)


@pytest.mark.jit_only  # threads: numba's, so nothing to compare without the JIT
def test_same_seed_same_result_for_any_threads_and_chunks_with_every_new_draw_on():
    terr, rel = slope_releases(30, 2.0)
    params = Params(friction_variation=0.3, energy_threshold_kj=20.0, survival_probability=0.3)
    table = rough_table(0.05)
    ref = run(terr, rel, params, table, seed=7, threads=1, chunk_size=30)
    assert ref.summary["breakages"] > 0
    _same(ref, run(terr, rel, params, table, seed=7, threads=2, chunk_size=30))
    _same(ref, run(terr, rel, params, table, seed=7, threads=2, chunk_size=1))
    _same(ref, run(terr, rel, params, table, seed=7, threads=2, chunk_size=7))
    assert not np.array_equal(run(terr, rel, params, table, seed=8).stops["x"][:5],
                              ref.stops["x"][:5])


def test_the_tilt_law_and_the_tilted_normal():
    from rockgis.rockfall.kernel.propagate import (obstacle_height, roughness_tilt,
                                                   tilted_normal)
    rg = np.array([[0.1, 0.2, 0.4]])
    assert obstacle_height(rg, 0, 0.0) == 0.1
    assert obstacle_height(rg, 0, 0.69) == 0.1
    assert obstacle_height(rg, 0, 0.7) == 0.2
    assert obstacle_height(rg, 0, 0.89) == 0.2
    assert obstacle_height(rg, 0, 0.95) == 0.4
    max_tilt = math.radians(config.ROUGHNESS_MAX_TILT_DEG)
    # theta_max = atan(h / R), for a small block as for a large one, never beyond the cap
    assert roughness_tilt(0.1, 1.0, 0.5, max_tilt) == pytest.approx(0.5 * math.atan(0.1))
    assert roughness_tilt(0.1, 0.05, 0.999, max_tilt) < max_tilt
    assert roughness_tilt(0.1, 0.1, 1.0, max_tilt) == pytest.approx(max_tilt)
    # the tilted normal: unit, at theta from the normal, all azimuths
    gx, gy = 0.3, -0.5
    n = np.array([-gx, -gy, 1.0]) / math.sqrt(1 + gx * gx + gy * gy)
    for phi in np.linspace(0.0, 2 * math.pi, 13):
        t = np.array(tilted_normal(n[0], n[1], n[2], 0.2, phi))
        assert np.linalg.norm(t) == pytest.approx(1.0, abs=1e-12)
        assert math.acos(min(1.0, float(t @ n))) == pytest.approx(0.2, abs=1e-12)
    t = np.array(tilted_normal(0.0, 0.0, 1.0, 0.3, 0.0))
    assert t @ np.array([0.0, 0.0, 1.0]) == pytest.approx(math.cos(0.3))


def test_the_coverage_table_reads_roughness_columns_and_names_a_bad_one(tmp_path):
    path = tmp_path / "rough.csv"
    path.write_text("class,name,rn,rt,friction,rg70,rg20,rg10\n"
                    "1,meadow,0.3,0.8,0.3,0.02,0.05,0.1\n2,scree,0.37,0.5,0.4,,,\n",
                    encoding="utf-8")
    table = CoverageTable.from_csv(path)
    assert table.has_roughness
    np.testing.assert_array_equal(table.roughness(), [[0.02, 0.05, 0.1], [0.0, 0.0, 0.0]])
    assert table.columns[-3:] == ("rg70", "rg20", "rg10")
    assert table.rows()[0]["rg10"] == 0.1
    assert not CoverageTable.default().has_roughness
    assert "rg70" not in CoverageTable.default().rows()[0]
    path.write_text("class,name,rn,rt,rg70,rg20,rg10\n1,meadow,0.3,0.8,0.02,-0.05,0.1\n",
                    encoding="utf-8")
    with pytest.raises(ValueError, match=r"line 2, column 'rg20': -0.05 must be a height"):
        CoverageTable.from_csv(path)
    with pytest.raises(ValueError, match=r"class 1 \(m\): rg10 = nan"):
        CoverageTable([1], ["m"], [0.3], [0.8], [0.3], rg10=[float("nan")])


def test_a_rolling_block_meets_its_obstacles_as_a_sphere_meets_a_step():
    from rockgis.rockfall.kernel.propagate import rolling_over
    from rockgis.rockfall.kernel.rng import piece_key
    g = config.GRAVITY
    base = piece_key(1, 0, 0)
    one = np.array([[0.1, 0.1, 0.1]])  # every obstacle 0.1 m high
    f = 1.0 - 5.0 / 7.0 * 0.1  # the speed a sphere of radius 1 m keeps at each
    # one obstacle every metre: from 0.5 to 3.5 m rolled at 10 m/s, three of them (at 1, 2
    # and 3 m)
    speed, lodged, at = rolling_over(100.0, 100.0, 0.5, 3.5, 1.0, one, 0, 1.0, base, g)
    assert not lodged and at == 3.5
    assert speed == pytest.approx(10.0 * f ** 3, rel=1e-12)
    # none between two of them
    assert rolling_over(100.0, 100.0, 1.01, 1.99, 1.0, one, 0, 1.0, base, g) == (10.0, False,
                                                                                 1.99)
    # too slow to climb it: (7/10) v'^2 < g h; caught where the obstacle stands (1 m)
    v2_min = (g * 0.1 / 0.7) / f ** 2
    assert rolling_over(0.98 * v2_min, 0.98 * v2_min, 0.5, 1.5, 1.0, one, 0, 1.0, base,
                        g)[1:] == (True, 1.0)
    assert not rolling_over(1.02 * v2_min, 1.02 * v2_min, 0.5, 1.5, 1.0, one, 0, 1.0, base,
                            g)[1]
    # an obstacle of 1.4 radii or more stops any speed (at the first one, 2 m: 1.5 to 2.5
    # rolled); none at all changes nothing
    assert rolling_over(1e4, 1e4, 1.5, 2.5, 1.0, one, 0, 0.07, base, g) == (0.0, True, 2.0)
    none = rolling_over(9.0, 9.0, 0.0, 50.0, 1.0, np.zeros((1, 3)), 0, 0.1, base, g)
    assert none == (3.0, False, 50.0)


def test_an_obstacle_meets_the_speed_where_it_stands():
    """The squared speed is linear along a contact step (its energy balance): an obstacle
    halfway along a step from v^2 = 100 to 36 meets v^2 = 68, keeps f^2 of it, and the step
    ends with 36 less what it took; when that is more than the rest of the step has, the
    piece comes to rest where the squared speed reaches 0."""
    from rockgis.rockfall.kernel.propagate import rolling_over
    from rockgis.rockfall.kernel.rng import piece_key
    g = config.GRAVITY
    base = piece_key(1, 0, 0)
    one = np.array([[0.1, 0.1, 0.1]])
    f2 = (1.0 - 5.0 / 7.0 * 0.1) ** 2
    speed, lodged, at = rolling_over(100.0, 36.0, 0.5, 1.5, 1.0, one, 0, 1.0, base, g)
    assert not lodged and at == 1.5
    assert speed ** 2 == pytest.approx(36.0 - 68.0 * (1.0 - f2), rel=1e-12)
    # from 10 to 0.5 with the obstacle at the middle: 5.25 at it, 10 - 9.5 s - 5.25 (1 - f2)
    # reaches 0 at s = (10 - 5.25 (1 - f2)) / 9.5 of the step
    speed, lodged, at = rolling_over(10.0, 0.5, 0.5, 1.5, 1.0, one, 0, 1.0, base, g)
    assert lodged and speed == 0.0
    assert at == pytest.approx(0.5 + (10.0 - 5.25 * (1.0 - f2)) / 9.5, rel=1e-12)


def test_sliding_over_obstacles_follows_the_energy_balance_between_them():
    """A block sliding up to rest on a 12 deg incline (mu 0.6) over obstacles of 2 cm, one
    every 0.7 m of its path: between two obstacles v^2 falls by 2 g (mu cos a - sin a) per
    metre, at each it keeps (1 - (5/7) h / R)^2 of it, and it stops where v^2 reaches 0 or at
    the obstacle it cannot climb ((7/10) v'^2 < g h): the stop to 1e-6 m, whatever the contact
    steps are (whole patches or half cells)."""
    g = config.GRAVITY
    theta, mu, v0, spacing, h, volume = math.radians(12.0), 0.6, 8.0, 0.7, 0.02, 1.0
    radius = (0.75 * volume / math.pi) ** (1.0 / 3.0)
    f2 = (1.0 - 5.0 / 7.0 * h / radius) ** 2
    k = 2.0 * g * (mu * math.cos(theta) - math.sin(theta))
    path, v2, j = 0.0, v0 * v0, 1
    while True:
        at = j * spacing
        v2_at = v2 - k * (at - path)
        if v2_at <= 0.0:
            path += v2 / k
            break
        v2, path = f2 * v2_at, at
        if 0.7 * v2 < g * h:
            break
        j += 1
    terr = plane(rows=200, cols=60, slope_y=math.tan(theta), z0=0.0)
    rel = Releases([30.3], [150.2], 0.0, volume, vy=-v0 * math.cos(theta),
                   vz=-v0 * math.sin(theta))
    table = CoverageTable([1], ["rough"], [0.3], [0.8], [mu], rg70=[h], rg20=[h], rg10=[h])
    params = Params(fragmentation=False, rolling=True, obstacle_spacing_m=spacing,
                    friction_variation=0.0, restitution_variation=0.0, size_effect=0.0,
                    stop_velocity=1e-4)
    s = run(terr, rel, params, table, seed=3).stops
    assert s["status"][0] == 0
    assert s["runout_m"][0] == pytest.approx(path * math.cos(theta), abs=1e-6)
    assert j > 5  # over several obstacles


@pytest.mark.parametrize("spacing", [0.37, 1.0, 2.6])
def test_a_block_caught_by_an_obstacle_stops_where_the_obstacle_stands(spacing):
    # a plane falling to the south at 0.5 (26.6 deg, steeper than friction 0.2), every
    # obstacle 1 m high: higher than 1.4 radii of a 0.001 m3 block (0.06 m), it catches the
    # block at any speed. Released on the ground at rest, the block slides straight down from
    # there: the first obstacle stands `spacing` metres along its path, and that is where it
    # stops (not at the end of the contact step it falls in)
    terr = plane(rows=60, cols=20, slope_y=0.5)
    rel = Releases([10.3, 9.71, 10.05], [50.2, 49.9, 50.6], 0.0, 0.001)
    table = CoverageTable([1], ["wall"], [0.3], [0.8], [0.2], rg70=[1.0], rg20=[1.0],
                          rg10=[1.0])
    params = Params(fragmentation=False, rolling=True, obstacle_spacing_m=spacing,
                    friction_variation=0.0)
    res = run(terr, rel, params, table, seed=3)
    s = res.stops
    assert np.all(s["status"] == 0)
    z0 = np.asarray(terr.height(rel.x, rel.y), dtype=float)
    travelled = np.sqrt((s["x"] - rel.x) ** 2 + (s["y"] - rel.y) ** 2 + (s["z"] - z0) ** 2)
    np.testing.assert_allclose(travelled, spacing, rtol=1e-9)
    np.testing.assert_allclose(s["x"], rel.x, atol=1e-9)  # straight down the fall line
