"""The breakage model (docs/model.md, "Equations of the paper"; Eqs. 1-8) inside the kernel."""
import math

import numpy as np
import pytest
from scipy import stats

from rockgis.rockfall import Params, Releases, config
from rockgis_dev.kernel_cases import assert_same_run, plane, run, slope_run, table

G = config.GRAVITY
pytestmark = pytest.mark.kernel


def shatter(n_blocks=400, volume=10.0, c=0.02, b=1.0, height=30.0, rn=0.0, rt=0.0,
            seed=1, **kw):
    """Blocks dropped on a flat plane that break at their first impact.

    With rn = rt = 0 nothing is left after the rebound, so the fragments are born with no
    energy and stay at the impact point (one breakage per block, nothing else)."""
    terr = plane(rows=120, cols=120, cell=1.0)
    rng = np.random.default_rng(2)
    rel = Releases(rng.uniform(40, 80, n_blocks), rng.uniform(40, 80, n_blocks), height,
                   volume)
    params = Params(restitution_variation=0.0, size_effect=0.0, rolling=False,
                    energy_threshold_kj=0.0, survival_probability=0.0, power_law_c=c,
                    power_law_b=b, **kw)
    return run(terr, rel, params, table(rn, rt), seed=seed), rel


def test_first_fragment_follows_the_truncated_power_law_of_eq6():
    c, b, v0 = 0.02, 1.0, 10.0
    res, rel = shatter(n_blocks=1500, volume=v0, c=c, b=b)
    s = res.stops
    # a block whose first draw is not below V0 does not break: P = c V0^-b
    assert len(rel) - res.summary["breakages"] < 0.01 * len(rel)
    # piece 1 is the first fragment drawn at the root's breakage: V = (c / R)^(1/b),
    # R uniform in (0, 1], conditioned on V < V0 (else the block does not break)
    first = s["volume_m3"][s["piece"] == 1]
    assert first.size == res.summary["breakages"]
    vmin = c ** (1.0 / b)

    def cdf(v):
        return (1.0 - c * v ** -b) / (1.0 - c * v0 ** -b)

    result = stats.kstest(first, cdf)
    assert result.pvalue > 0.01, result
    assert first.min() >= vmin


def test_no_fragment_below_the_minimum_except_remainders():
    c, b = 0.05, 1.2
    res, rel = shatter(n_blocks=200, volume=4.0, c=c, b=b)
    s = res.stops
    vmin = c ** (1.0 / b)
    for root in range(len(rel)):
        pieces = s["piece"][s["root_id"] == root]
        vols = s["volume_m3"][s["root_id"] == root]
        last = pieces.max()  # Eq. 7: the last one drawn takes the remainder
        assert np.all(vols[pieces != last] >= vmin)
        assert vols.sum() == pytest.approx(4.0, rel=1e-12)


def test_eq8_same_speed_for_all_fragments_and_energy_left_after_eq2():
    # one vertical impact on flat ground with rn = 0.6: E_after = rn^2 E_bi (Eq. 3),
    # the fragments share E_after - C_b E_bi (Eq. 2) in proportion to mass (Eq. 8)
    rn, cb, h, v0 = 0.6, 0.1, 20.0, 5.0
    terr = plane(rows=200, cols=200)
    rel = Releases([100.0], [100.0], h, v0)
    e_bi = 0.5 * v0 * 2700.0 * 2.0 * G * h / 1e3  # kJ
    params = Params(restitution_variation=0.0, size_effect=0.0, rolling=False,
                    energy_threshold_kj=0.5 * e_bi, survival_probability=0.0,
                    breakage_energy_loss=cb, cone_angle_deg=10.0)
    res = run(terr, rel, params, table(rn, 0.8))
    s = res.stops
    assert res.summary["breakages"] == 1
    born = s["generation"] == 1
    assert born.sum() == s["volume_m3"].size >= 2
    speed2 = 2.0 * s["birth_energy_kj"] / s["mass_kg"]
    np.testing.assert_allclose(speed2, speed2[0], rtol=1e-9)
    assert s["birth_energy_kj"].sum() == pytest.approx((rn * rn - cb) * e_bi, rel=1e-5)
    # born at the impact point, under the release point
    np.testing.assert_allclose(s["birth_x"], 100.0, atol=1e-9)
    np.testing.assert_allclose(s["birth_y"], 100.0, atol=1e-9)


def test_fragments_left_without_energy_stop_at_the_impact_point():
    res, rel = shatter(n_blocks=20, volume=3.0, breakage_energy_loss=0.5, rn=0.3, rt=0.3)
    s = res.stops
    assert np.all(s["status"] == 0)
    np.testing.assert_allclose(s["x"], s["birth_x"], atol=0)
    np.testing.assert_allclose(s["y"], s["birth_y"], atol=0)
    assert np.all(s["birth_energy_kj"] == 0.0)


def test_cone_directions_are_uniform_in_solid_angle_and_above_ground():
    from rockgis.rockfall.kernel.propagate import cone_direction
    rng = np.random.default_rng(4)
    theta = math.radians(40.0)  # full apex angle
    cos_half = math.cos(theta / 2.0)
    axis = np.array([0.6, 0.0, 0.8])
    n_ground = np.array([0.0, 0.0, 1.0])
    u = rng.random((20000, 2))
    d = np.array([cone_direction(*axis, cos_half, *n_ground, a, b) for a, b in u])
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, rtol=1e-12)
    cosang = d @ axis
    assert cosang.min() >= cos_half - 1e-12
    # uniform in solid angle: cos of the polar angle uniform on [cos_half, 1]
    res = stats.kstest((cosang - cos_half) / (1.0 - cos_half), "uniform")
    assert res.pvalue > 0.01
    # azimuth uniform
    e1 = np.cross(axis, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    az = np.arctan2(d @ e2, d @ e1)
    assert stats.kstest((az + np.pi) / (2 * np.pi), "uniform").pvalue > 0.01
    # a cone that reaches below the ground is folded back above it
    grazing = np.array([1.0, 0.0, 0.05]) / math.hypot(1.0, 0.05)
    d = np.array([cone_direction(*grazing, math.cos(math.radians(30)), *n_ground, a, b)
                  for a, b in u[:5000]])
    assert d[:, 2].min() >= 0.0


@pytest.mark.parametrize("override", [dict(energy_threshold_kj=float("inf")),
                                      dict(survival_probability=1.0)])
def test_no_breakage_gives_exactly_the_unbroken_run(override):
    terr, rel, p = slope_run(n=25, fragmentation=True, energy_threshold_kj=20.0,
                             survival_probability=0.2)
    broken = run(terr, rel, p, seed=5)
    assert broken.summary["breakages"] > 0
    off = run(terr, rel, Params(**{**p.__dict__, "fragmentation": False}), seed=5)
    never = run(terr, rel, Params(**{**p.__dict__, **override}), seed=5)
    assert never.summary["breakages"] == 0
    for k in off.stops:
        np.testing.assert_array_equal(never.stops[k], off.stops[k], err_msg=k)
    for name in off.RASTERS:
        np.testing.assert_array_equal(getattr(never, name), getattr(off, name))


def _expected_pieces(v0, c, b, trials=20000, seed=9):
    """Mean number of pieces of one breakage by Eqs. 6-7, drawn with numpy (an oracle
    independent of the kernel), over the breakages that happen (first draw below V0)."""
    rng = np.random.default_rng(seed)
    counts = []
    for _ in range(trials):
        total, n = 0.0, 0
        while total < v0:
            total += (c / (1.0 - rng.random())) ** (1.0 / b)
            n += 1
        if n > 1:
            counts.append(n)
    return float(np.mean(counts))


@pytest.mark.parametrize("b", [0.5, 1.0, 1.5])
def test_pieces_per_breakage_match_eq6(b):
    v0, c = 10.0, 0.02
    res, rel = shatter(n_blocks=400, volume=v0, c=c, b=b)
    per_block = res.summary["final_blocks"] - (len(rel) - res.summary["breakages"])
    per_block /= res.summary["breakages"]
    assert per_block == pytest.approx(_expected_pieces(v0, c, b, trials=4000), rel=0.08)


def test_larger_b_more_fragments_where_eq6_says_so():
    # With c fixed, Eq. 6 gives more fragments per breakage as b grows from 0.25 to 0.5
    # (and fewer again past about b = 0.6 for V0 = 10 m3, c = 0.02: see the notes; the
    # paper's own Fig. 15 numbers, 125,167 blocks at b = 0.75 against about 84,000 at 1.0,
    # show the same decrease).
    counts = [shatter(n_blocks=200, volume=10.0, b=b)[0].summary["final_blocks"]
              for b in (0.25, 0.4, 0.5)]
    assert counts[0] < counts[1] < counts[2]


def test_mass_balance_whatever_the_end():
    terr, rel, p = slope_run(n=40, fragmentation=True, energy_threshold_kj=5.0,
                             survival_probability=0.1, cone_angle_deg=60.0)
    res = run(terr, rel, p, seed=2)
    s = res.stops
    assert res.summary["breakages"] > 10
    assert len(set(s["status"].tolist())) >= 1
    assert s["volume_m3"].sum() == pytest.approx(rel.volume.sum(), rel=1e-9)
    for root in range(len(rel)):
        mine = s["volume_m3"][s["root_id"] == root]
        assert mine.sum() == pytest.approx(rel.volume[root], rel=1e-9)
    # lineage: every fragment's parent is a piece of the same released block
    frag = s["generation"] > 0
    assert np.all(s["parent_id"][frag] >= 0)
    assert np.all(s["parent_id"][~frag] == -1)
    assert len(np.unique(s["block_id"])) == s["block_id"].size


def test_fragment_cap_refuses_breakage_and_is_counted():
    res, rel = shatter(n_blocks=10, volume=10.0, max_fragments=20)
    s = res.stops
    assert res.summary["capped_breakages"] > 0
    counts = np.bincount(s["root_id"], minlength=len(rel))
    assert counts.max() <= 20
    assert s["volume_m3"].sum() == pytest.approx(100.0, rel=1e-12)


def _shattering_slope(**kw):
    """Blocks on the bumpy slope that break again and again (generations of fragments)."""
    terr, rel, p = slope_run(n=30, fragmentation=True, energy_threshold_kj=2.0,
                             survival_probability=0.0, cone_angle_deg=40.0, **kw)
    return terr, rel, p


def test_fragments_are_numbered_wave_by_wave_within_their_block():
    """Pieces of a block are numbered in the order the block alone fixes: the block 0, then
    the fragments of each wave (docs/model.md, "Randomness and determinism"): a parent is
    numbered before its fragments, and generations never decrease with the number."""
    terr, rel, p = _shattering_slope()
    res = run(terr, rel, p, seed=4)
    s = res.stops
    assert s["generation"].max() >= 3  # several waves
    frag = s["generation"] > 0
    assert np.all(s["parent_id"][frag] < s["block_id"][frag])
    for root in range(len(rel)):
        mine = s["root_id"] == root
        order = np.argsort(s["block_id"][mine])
        assert np.all(np.diff(s["generation"][mine][order]) >= 0)
    # every number of a block is used once, broken pieces included
    assert res.pieces_per_root.sum() == res.summary["breakages"] + s["block_id"].size


@pytest.mark.parametrize("cap", [1, 3, 25])
def test_fragment_cap_holds_over_generations(cap):
    """The cap is shared down the generations (each fragment: 1 plus its share, by volume,
    of what its parent had left), so no block ends as more than MAX_FRAGMENTS pieces."""
    terr, rel, p = _shattering_slope(max_fragments=cap)
    res = run(terr, rel, p, seed=4)
    s = res.stops
    counts = np.bincount(s["root_id"], minlength=len(rel))
    assert counts.max() <= cap
    assert res.summary["capped_breakages"] > 0
    assert s["volume_m3"].sum() == pytest.approx(rel.volume.sum(), rel=1e-9)
    if cap == 1:
        assert res.summary["breakages"] == 0 and np.all(counts == 1)


@pytest.mark.jit_only  # threads: numba's, so nothing to compare without the JIT
def test_shattering_blocks_spread_over_threads_with_the_same_result():
    """One block that shatters into many pieces: its fragments run on all threads (waves of
    tasks), and the run is the same to the bit for 1 and 2 threads and any chunk size."""
    terr, rel, p = _shattering_slope()
    one = run(terr, rel, p, seed=9, threads=1)
    assert one.stops["x"].size > 10 * len(rel)
    assert_same_run(one, run(terr, rel, p, seed=9, threads=2))
    assert_same_run(one, run(terr, rel, p, seed=9, threads=2, chunk_size=1))
