"""Blocks held per release point (rockfall.releases.PointReleases), their tasks and the
numbering of their pieces from the broken blocks only (rockfall.distributed.SparseBases):
the same blocks, ids and numbers as the per-block arrays of Releases.from_sources."""
import numpy as np
import pytest

from rockgis.rockfall import Releases
from rockgis.rockfall.accumulate import piece_bases
from rockgis.rockfall.distributed import MAX_BINS_PER_TASK, SparseBases, plan_tasks
from rockgis.rockfall.releases import PointReleases


def points(rng, n=300):
    return dict(x=rng.uniform(0.0, 20000.0, n), y=rng.uniform(-20000.0, 0.0, n),
                height=rng.uniform(0.0, 5.0, n), volume=rng.uniform(0.1, 9.0, n),
                n_blocks=rng.integers(1, 60, n), vx=rng.normal(0, 1, n), vy=rng.normal(0, 1, n),
                vz=np.zeros(n), source_id=rng.permutation(n) + 1000)


def test_the_blocks_of_points_are_those_of_from_sources():
    rng = np.random.default_rng(2)
    p = points(rng)
    whole = Releases.from_sources(**p)
    lazy = PointReleases(**p)
    assert len(lazy) == len(whole) == p["n_blocks"].sum()
    assert lazy.total_volume == pytest.approx(whole.total_volume, rel=1e-12)
    ids = np.sort(rng.choice(len(whole), 500, replace=False))
    part, want = lazy.subset(ids), whole.subset(ids)
    for name in Releases.FIELDS:
        np.testing.assert_array_equal(getattr(part, name), getattr(want, name), err_msg=name)
    np.testing.assert_array_equal(lazy.source_id[ids], whole.source_id[ids])
    # the first and last block of every point
    last = lazy.first + p["n_blocks"] - 1
    np.testing.assert_array_equal(lazy.point_of(lazy.first), np.arange(300))
    np.testing.assert_array_equal(lazy.point_of(last), np.arange(300))


def test_bad_points_are_named_as_points():
    rng = np.random.default_rng(3)
    p = points(rng, 5)
    p["volume"][3] = -1.0
    with pytest.raises(ValueError, match=r"release point\(s\) 3"):
        PointReleases(**p)
    p = points(rng, 5)
    p["n_blocks"][2] = 0
    with pytest.raises(ValueError, match=r"release point\(s\) 2"):
        PointReleases(**p)


@pytest.mark.parametrize("tile_size", [None, 1024])
def test_tasks_of_points_hold_every_block_once_within_a_few_bins(tile_size):
    rng = np.random.default_rng(4)
    p = points(rng, 2000)
    p["n_blocks"][::97] = 700           # points with more blocks than a task holds
    lazy = PointReleases(**p)
    grid = (10000, 10000, 0.0, 0.0, 2.0, 2.0)
    plan = plan_tasks(lazy, grid, 4, 500.0, 300, tile_size)
    ids = np.concatenate([t.ids() for t in plan])
    np.testing.assert_array_equal(np.sort(ids), np.arange(len(lazy)))
    assert max(t.size for t in plan) <= 300
    for t in plan:
        got = t.ids()
        assert got.size == t.size and np.all(np.diff(got) > 0)
        x, y = lazy.points.x[t.points], lazy.points.y[t.points]
        assert np.ptp(np.floor(x / 500.0)) < MAX_BINS_PER_TASK
        assert np.ptp(np.floor(-y / 500.0)) == 0
        np.testing.assert_array_equal(lazy.point_of(got), np.repeat(t.points, t.counts))
    # without a halo: tasks of about equal size
    plain = plan_tasks(lazy, grid, 7, None)
    assert len(plain) == 7
    np.testing.assert_array_equal(np.sort(np.concatenate([t.ids() for t in plain])),
                                  np.arange(len(lazy)))


def test_piece_numbers_from_the_broken_blocks_only():
    rng = np.random.default_rng(5)
    pieces = np.ones(5000, np.int64)
    broken = rng.choice(5000, 300, replace=False)
    pieces[broken] = rng.integers(2, 40, 300)
    want = piece_bases(pieces)
    # given in any order, in parts
    order = rng.permutation(300)
    bases = SparseBases((broken[order], pieces[broken][order]))
    np.testing.assert_array_equal(bases[np.arange(5000)], want)
    np.testing.assert_array_equal(SparseBases(None)[np.arange(10)], np.arange(10))
