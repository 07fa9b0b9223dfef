"""Distributed runs on dask.distributed LocalClusters: the same result as the local run, for
1, 2 and 3 workers, on DEM windows read from a GeoTIFF and written by tiles, and when a
worker process is killed mid-run."""
import os
import signal

import numpy as np
import pytest
from osgeo import gdal

from rockgis_dev.kernel_cases import run, slope_run

distributed = pytest.importorskip("distributed")

from rockgis.rockfall.distributed import simulate_distributed  # noqa: E402
from rockgis.rockgis_plugin.gdal_window import GdalWindowReader  # noqa: E402

RASTERS = ("passage", "reach", "reach_probability", "energy_max", "energy_mean", "energy_p95",
           "height_max", "height_mean", "height_p95")
SUMMARY = ("released_blocks", "final_blocks", "released_volume", "deposited_volume",
           "left_dem_volume", "limit_volume", "breakages", "capped_breakages", "max_fragments")


@pytest.fixture(scope="module")
def case():
    """Blocks that break (a low threshold) and some that leave the DEM's south edge."""
    terr, rel, params = slope_run(n=24, fragmentation=True, energy_threshold_kj=40.0,
                                  survival_probability=0.5, max_fragments=40)
    return terr, rel, params, run(terr, rel, params, seed=7)


def assert_same(local, other, summed=False):
    """Every stop, raster value and summary figure equal; ``summed``: the volumes of a run
    whose stops stayed with the tasks are sums of the tasks' sums (equal to rounding)."""
    assert set(local.stops) <= set(other.stops)
    for key in local.stops:
        np.testing.assert_array_equal(other.stops[key], local.stops[key], err_msg=key)
    for name in RASTERS:
        np.testing.assert_array_equal(getattr(other, name), getattr(local, name), err_msg=name)
    for key in SUMMARY:
        if summed and key.endswith("_volume"):
            assert other.summary[key] == pytest.approx(local.summary[key], rel=1e-12), key
        else:
            assert other.summary[key] == local.summary[key], key


@pytest.fixture(scope="module")
def clusters():
    """One LocalCluster per worker count, closed at the end of the module."""
    made = {}

    def get(n):
        if n not in made:
            cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1,
                                               processes=True, dashboard_address=":0")
            made[n] = (cluster, distributed.Client(cluster))
        return made[n][1]

    yield get
    for cluster, client in made.values():
        client.close()
        cluster.close()


@pytest.mark.parametrize("workers, tasks", [(1, 1), (2, 5), (3, 7)])
def test_dask_equals_local(case, clusters, workers, tasks):
    terr, rel, params, local = case
    res = simulate_distributed(terr, rel, params, seed=7, client=clusters(workers), tasks=tasks)
    assert res.summary["workers"] == workers and res.summary["tasks"] == tasks
    assert_same(local, res)


def test_dask_equals_local_with_roughness_and_variability(clusters):
    """Every draw of the roughness and the block-to-block variability has its address: the
    distributed run equals the local one with both on (and the table reaches the workers
    with its roughness columns)."""
    from rockgis.rockfall import CoverageTable, Params
    terr, rel, params = slope_run(n=24, fragmentation=True, energy_threshold_kj=40.0,
                                  survival_probability=0.5, max_fragments=40)
    params = Params(**{**params.__dict__, "friction_variation": 0.3})
    table = CoverageTable([2], ["rough talus"], [0.37], [0.5], [0.4], rg70=[0.1], rg20=[0.2],
                          rg10=[0.4])
    local = run(terr, rel, params, table, seed=7, default_class=2)
    plain = run(terr, rel, params, seed=7)
    assert not np.array_equal(local.stops["x"], plain.stops["x"])
    res = simulate_distributed(terr, rel, params, table=table, seed=7, client=clusters(2),
                               tasks=5, default_class=2)
    assert_same(local, res)


def test_dask_equals_local_with_barriers_and_fragments(case, clusters):
    """The same crossings (and stops, rasters) on the workers as in the local run: a net and
    an evaluation line, pieces held, breaking through, fragments counted at the lines."""
    from rockgis.rockfall.barriers import Barriers
    terr, rel, params, _local = case
    lines = Barriers()
    lines.add_barrier(np.array([[0.0, 150.0], [160.0, 150.0]]), 300.0, 3.0, name="net")
    lines.add_evaluation_line(np.array([[0.0, 170.0], [160.0, 172.0]]), name="above")
    local = run(terr, rel, params, seed=7, barriers=lines)
    assert (local.stops["status"] == 4).any()
    assert local.crossings["line"].size > 0
    res = simulate_distributed(terr, rel, params, seed=7, client=clusters(2), tasks=5,
                               barriers=lines)
    assert_same(local, res)
    assert set(res.crossings) == set(local.crossings)
    for key in local.crossings:
        np.testing.assert_array_equal(res.crossings[key], local.crossings[key], err_msg=key)


def test_dask_equals_local_with_a_forest(case, clusters):
    """Trees met on the workers as in the local run: the table's stand and a raster that
    overrides it on part of the grid (each task takes its window of it)."""
    from rockgis.rockfall import CoverageTable
    from rockgis.rockfall.forest import ForestRasters
    terr, rel, params, _local = case
    table = CoverageTable([1], ["forest"], [0.35], [0.6], [0.4], stems_per_ha=[300.0],
                          dbh_cm=[25.0], dbh_std_cm=[8.0])
    stems = np.full(terr.shape, np.nan)
    stems[terr.rows // 2:, :] = 900.0
    forest = ForestRasters(stem_density=stems)
    local = run(terr, rel, params, tbl=table, seed=7, forest=forest)
    assert (local.stops["status"] == 5).any()
    assert local.tree_impacts["x"].size > 0
    res = simulate_distributed(terr, rel, params, table=table, seed=7, client=clusters(2),
                               tasks=5, max_runout_m=60.0, forest=forest)
    assert_same(local, res)
    assert set(res.tree_impacts) == set(local.tree_impacts)
    for key in local.tree_impacts:
        np.testing.assert_array_equal(res.tree_impacts[key], local.tree_impacts[key],
                                      err_msg=key)


def test_a_different_seed_differs(case, clusters):
    """The comparison can fail: another seed gives other stops."""
    terr, rel, params, local = case
    res = simulate_distributed(terr, rel, params, seed=8, client=clusters(2), tasks=3)
    assert not np.array_equal(res.stops["x"], local.stops["x"])


def _joined(tiles, name, shape, dtype=np.float64):
    """Raster ``name`` of the whole grid of ``shape`` from the tiles a tile_writer got
    ({(row0, col0): rasters})."""
    whole = np.zeros(shape, dtype)
    for (r0, c0), rasters in tiles.items():
        block = rasters[name]
        whole[r0:r0 + block.shape[0], c0:c0 + block.shape[1]] = block
    return whole


def _geotiff(path, terr):
    ds = gdal.GetDriverByName("GTiff").Create(str(path), terr.cols, terr.rows, 1,
                                              gdal.GDT_Float64)
    ds.SetGeoTransform(terr.geotransform)
    ds.GetRasterBand(1).WriteArray(terr.dem)
    ds.FlushCache()
    ds = None


def test_windows_from_a_geotiff_and_tiles_reproduce_the_untiled_run(case, clusters, tmp_path):
    """Tasks read windows (release extent + a halo too small for some blocks, so windows
    grow) from a GeoTIFF; rasters come back tile by tile; together they are the local run."""
    terr, rel, params, local = case
    path = tmp_path / "dem.tif"
    _geotiff(path, terr)
    tiles = {}

    def writer(row0, col0, rasters):
        assert (row0, col0) not in tiles
        tiles[(row0, col0)] = rasters

    res = simulate_distributed(GdalWindowReader(path), rel, params, seed=7, client=clusters(2),
                               tasks=6, max_runout_m=6.0, max_halo_m=480.0, tile_size=32,
                               tile_writer=writer)
    for key in local.stops:
        np.testing.assert_array_equal(res.stops[key], local.stops[key], err_msg=key)
    assert res.summary["window_edge_blocks"] == 0
    assert res.summary["window_reruns"] > 0      # some windows were too small and grew
    assert res.passage is None                   # rasters went to the writer only
    assert len(tiles) == 4 * 3                   # 120 x 80 cells in tiles of 32
    for name in RASTERS:
        np.testing.assert_array_equal(_joined(tiles, name, local.passage.shape),
                                      getattr(local, name), err_msg=name)


def test_windows_that_may_not_grow_report_the_cut_blocks(case, clusters):
    terr, rel, params, local = case
    res = simulate_distributed(terr, rel, params, seed=7, client=clusters(2), tasks=4,
                               max_runout_m=4.0, max_halo_m=4.0)
    assert res.summary["window_edge_blocks"] > 0
    assert res.summary["window_edge_blocks"] == res.window_edge_roots.size
    cut = np.isin(local.stops["root_id"], res.window_edge_roots)
    # the blocks that were not cut are exactly the local run's
    keep = ~np.isin(res.stops["root_id"], res.window_edge_roots)
    np.testing.assert_array_equal(res.stops["x"][keep], local.stops["x"][~cut])


@pytest.mark.parametrize("per_task", [False, True, "regional"])
def test_a_worker_killed_mid_run_changes_nothing(per_task, tmp_path):
    """Also with the stops written per task: a task run again rewrites its whole file; and
    on the regional path (blocks held by point, windows, tiles moved to disk and back)."""
    # enough work (40 tasks of 1000 blocks) that the run is still going when a task is done
    terr, rel, params = slope_run(n=40000, fragmentation=False)
    local = run(terr, rel, params, seed=7)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0")
    client = distributed.Client(cluster)
    killed = []

    def progress(fraction):
        if fraction > 0 and not killed:
            # one finished task: kill a worker process while the others are queued
            nanny = next(iter(cluster.workers.values()))
            pid = nanny.process.pid
            os.kill(pid, signal.SIGKILL)
            killed.append((pid, fraction))
        return False

    tiles = {}
    extra = {"tasks": 40}
    if per_task == "regional":
        from rockgis.rockfall.releases import PointReleases

        def writer(row0, col0, rasters):
            tiles[(row0, col0)] = rasters

        rel = PointReleases(rel.x, rel.y, rel.height, rel.volume, 1)
        extra = {"blocks_per_task": 1000, "max_runout_m": 6.0, "max_halo_m": 480.0,
                 "tile_size": 32, "tile_writer": writer, "tile_memory_mb": 1e-6}
    try:
        res = simulate_distributed(terr, rel, params, seed=7, client=client,
                                   progress=progress,
                                   stop_folder=tmp_path / "stops" if per_task else None,
                                   **extra)
    finally:
        client.close()
        cluster.close()
    assert killed and killed[0][1] < 1.0
    if per_task == "regional":
        assert res.summary["tiles_moved_to_disk"] > 0 and res.summary["tasks"] >= 40
        for name in RASTERS:
            setattr(res, name, _joined(tiles, name, local.passage.shape))
    if per_task:
        # one whole file per task (a write cut by the kill leaves only a .tmp beside it)
        assert len([n for n in os.listdir(tmp_path / "stops")
                    if n.endswith(".npz")]) == res.summary["tasks"]
        res.stops = _gathered(res.stops)
    assert_same(local, res, summed=per_task)


def test_cancel_through_progress(case, clusters):
    from rockgis.rockfall import Cancelled
    terr, rel, params, _local = case
    with pytest.raises(Cancelled):
        simulate_distributed(terr, rel, params, seed=7, client=clusters(1), tasks=4,
                             progress=lambda fraction: True)


def test_missing_dask_is_a_clear_message(monkeypatch):
    import sys

    from rockgis.rockfall import distributed as dist
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ImportError, match="python3-distributed"):
        dist.import_distributed()


def _gathered(streamed):
    """Every record of a StreamedStops, in block id order (the local run's order)."""
    parts = list(streamed)
    out = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    order = np.argsort(out["block_id"], kind="stable")
    return {key: value[order] for key, value in out.items()}


def _local_counts(local, grid_shape, terr):
    status = local.stops["status"]
    kept = np.isin(status, (0, 4, 5))
    x0, cw, _r, y0, _r2, ch = terr.geotransform
    col = np.floor((local.stops["x"][kept] - x0) / cw).astype(int)
    row = np.floor((y0 - local.stops["y"][kept]) / -ch).astype(int)
    counts = np.zeros(grid_shape, np.int32)
    np.add.at(counts, (row, col), 1)
    return counts


def test_stops_written_per_task_are_the_local_runs(case, clusters, tmp_path):
    """With stop_folder every task writes its stops to a file and the client keeps only
    their sums and counts per cell: read back, they are the local run's records."""
    terr, rel, params, local = case
    res = simulate_distributed(terr, rel, params, seed=7, client=clusters(2), tasks=5,
                               stop_folder=tmp_path / "stops")
    assert len(res.stops) == 5 and res.stops.count == local.stops["x"].size
    got = _gathered(res.stops)
    assert set(got) == set(local.stops)
    for key in local.stops:
        np.testing.assert_array_equal(got[key], local.stops[key], err_msg=key)
    for name in RASTERS:
        np.testing.assert_array_equal(getattr(res, name), getattr(local, name), err_msg=name)
    np.testing.assert_array_equal(res.stop_count, _local_counts(local, local.passage.shape,
                                                                terr))
    for key in ("final_blocks", "breakages", "released_blocks"):
        assert res.summary[key] == local.summary[key], key
    for key in ("deposited_volume", "left_dem_volume", "limit_volume"):
        assert res.summary[key] == pytest.approx(local.summary[key], rel=1e-12, abs=1e-12)
    stopped = local.stops["status"] == 0
    m = local.stops["mass_kg"][stopped]
    assert res.summary["deposit_cog"] == pytest.approx(
        (m.sum(), (m * local.stops["x"][stopped]).sum(), (m * local.stops["y"][stopped]).sum()),
        rel=1e-12)
    res.stops.remove()
    assert not list((tmp_path / "stops").iterdir())


@pytest.mark.parametrize("budget", [None, "tiny", "tiny, tile order"])
def test_stops_per_task_with_windows_and_tiles(case, clusters, tmp_path, budget):
    """The regional path: windows from a GeoTIFF, rasters and stop counts by tiles, stops
    per task; together the local run. With a tiny memory budget for the open tiles, every
    tile a task is not adding to goes to disk and is read back (the values unchanged); with
    blocks_per_task the tasks go tile by tile."""
    terr, rel, params, local = case
    path = tmp_path / "dem.tif"
    _geotiff(path, terr)
    tiles = {}

    def writer(row0, col0, rasters):
        assert (row0, col0) not in tiles
        tiles[(row0, col0)] = rasters

    split = {"blocks_per_task": 40} if budget == "tiny, tile order" else {"tasks": 6}
    res = simulate_distributed(GdalWindowReader(path), rel, params, seed=7, client=clusters(2),
                               max_runout_m=6.0, max_halo_m=480.0, tile_size=32,
                               tile_writer=writer, stop_folder=tmp_path / "stops",
                               tile_memory_mb=None if budget is None else 1e-6,
                               tile_folder=tmp_path / "open", **split)
    if budget is None:
        assert res.summary["tiles_moved_to_disk"] == 0
    else:
        assert res.summary["tiles_moved_to_disk"] > 0
        assert res.summary["tiles_read_back"] > 0
        assert not list((tmp_path / "open").iterdir())
    for name in RASTERS:
        np.testing.assert_array_equal(_joined(tiles, name, local.passage.shape),
                                      getattr(local, name), err_msg=name)
    got = _gathered(res.stops)
    for key in local.stops:
        np.testing.assert_array_equal(got[key], local.stops[key], err_msg=key)
    counts = _joined(tiles, "stop_count", local.passage.shape, np.int32)
    np.testing.assert_array_equal(counts, _local_counts(local, local.passage.shape, terr))
    assert res.stop_count is None


def test_blocks_held_by_release_point_give_the_local_run(case, clusters, tmp_path):
    """A PointReleases (the regional run's blocks, held per point) split into tasks that cut
    points apart, windows, tiles within a tiny memory budget, stops per task: every stop
    (numbered from the broken blocks only) and raster value of the local run of the same
    blocks as Releases.from_sources."""
    from rockgis.rockfall import Releases
    from rockgis.rockfall.releases import PointReleases

    terr, _rel, params, _local = case
    pts = dict(x=[50.0, 75.0, 90.0, 118.0],
               y=[terr.y_max - 8.0, terr.y_max - 15.0, terr.y_max - 11.0, terr.y_max - 19.0],
               height=10.0, volume=[3.0, 12.0, 0.8, 25.0], n_blocks=[5, 9, 3, 7])
    local = run(terr, Releases.from_sources(**pts), params, seed=7)
    assert local.summary["breakages"] > 0
    path = tmp_path / "dem.tif"
    _geotiff(path, terr)
    tiles = {}

    def writer(row0, col0, rasters):
        tiles[(row0, col0)] = rasters

    res = simulate_distributed(GdalWindowReader(path), PointReleases(**pts), params, seed=7,
                               client=clusters(2), blocks_per_task=4, max_runout_m=6.0,
                               max_halo_m=480.0, tile_size=32, tile_writer=writer,
                               stop_folder=tmp_path / "stops", tile_memory_mb=1e-6)
    assert res.summary["tasks"] >= 24 // 4 and res.pieces_per_root is None
    got = _gathered(res.stops)
    for key in local.stops:
        np.testing.assert_array_equal(got[key], local.stops[key], err_msg=key)
    for name in RASTERS:
        np.testing.assert_array_equal(_joined(tiles, name, local.passage.shape),
                                      getattr(local, name), err_msg=name)
    for key in SUMMARY:
        if key.endswith("_volume"):
            assert res.summary[key] == pytest.approx(local.summary[key], rel=1e-12), key
        else:
            assert res.summary[key] == local.summary[key], key


def test_blocks_held_by_release_point_need_stops_per_task(case):
    from rockgis.rockfall.releases import PointReleases
    terr, _rel, params, _local = case
    with pytest.raises(ValueError, match="stop_folder"):
        simulate_distributed(terr, PointReleases([50.0], [terr.y_max - 8.0], 10.0, 1.0, 3),
                             params, client=object())


def test_stops_per_task_refuse_what_goes_with_the_stops(case, tmp_path):
    terr, rel, params, _local = case
    with pytest.raises(ValueError, match="stop_folder.*trajectories"):
        simulate_distributed(terr, rel, params, seed=7, client=object(), trajectories=True,
                             stop_folder=tmp_path)


def test_tasks_of_a_regional_run_stay_within_a_few_bins():
    """plan_tasks with blocks_per_task: every block in exactly one task, no task over its
    count, and each task's blocks within MAX_BINS_PER_TASK bins of one row (so its window is
    bounded by the halo, not by the region's width)."""
    from types import SimpleNamespace

    from rockgis.rockfall.distributed import MAX_BINS_PER_TASK, plan_tasks

    class Blocks(SimpleNamespace):
        def __len__(self):
            return self.x.size

    rng = np.random.default_rng(1)
    blocks = Blocks(x=rng.uniform(0.0, 20000.0, 10000), y=rng.uniform(-20000.0, 0.0, 10000))
    plan = plan_tasks(blocks, (10000, 10000, 0.0, 0.0, 2.0, 2.0), 4, 500.0, 300)
    np.testing.assert_array_equal(np.sort(np.concatenate(plan)), np.arange(10000))
    assert max(p.size for p in plan) <= 300
    for p in plan:
        assert np.ptp(np.floor(blocks.x[p] / 500.0)) < MAX_BINS_PER_TASK
        assert np.ptp(np.floor(-blocks.y[p] / 500.0)) == 0
