"""Regional runs of rockgis:simulaterockfall (ENGINE dask with TILE_SIZE): the workers read
windows of the DEM and ground-cover files, the rasters are written tile by tile, every task
writes its stop points and the client gathers them; the outputs equal an ordinary local run's
(every stop, every raster value, the density polygons), and the client's memory does not grow
with the stops."""
import math
import os
import tracemalloc

import numpy as np
import pytest
from osgeo import gdal
from qgis.core import QgsGeometry, QgsProcessingException, QgsProcessingFeedback

from rockgis_dev import simulate_data as data

distributed = pytest.importorskip("distributed")

#: A 2 m grid of 480 x 640 cells (307,200 cells), its corner on multiples of the cell.
ROWS, COLS, CELL = 480, 640, 2.0
X0, Y0 = 600000.0, 5200000.0


def write_site(folder):
    s = (np.arange(ROWS) + 0.5)[:, None] * CELL
    x = (np.arange(COLS) + 0.5)[None, :] * CELL
    # a 35 degree slope over the northern 300 m, then a gentle runout
    z = np.where(s < 300.0, 900.0 - 0.70 * s, 690.0 - 0.05 * (s - 300.0))
    z = z + 1.5 * np.sin(x / 9.0 + s / 13.0) + 0.7 * np.cos(x / 4.0 - s / 7.0)
    gt = (X0, CELL, 0.0, Y0, 0.0, -CELL)
    dem = data.write_raster(os.path.join(str(folder), "dem.tif"), z.astype(np.float32),
                            geotransform=gt)
    classes = np.where(s < 300.0, 3, 2) + 0 * x
    classes[:, :120] = 1
    cover = data.write_raster(os.path.join(str(folder), "cover.tif"), classes.astype(np.uint8),
                              geotransform=gt, dtype=gdal.GDT_Byte)
    points = [(X0 + 200.0 + 150.0 * k, Y0 - 30.0 - 4.0 * k) for k in range(6)]
    sources = data.write_points(folder, "sources.gpkg", points=points)
    return {"DEM": dem, "COVERAGE": cover, "SOURCES": sources}


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    return write_site(tmp_path_factory.mktemp("regional"))


def params(site, folder, prefix, **extra):
    p = dict(site, SEED=11, N_BLOCKS=60, BLOCK_VOLUME=2.0, FRAGMENTATION=True,
             ENERGY_THRESHOLD=400.0, SURVIVAL_PROBABILITY=0.3, MAX_FRAGMENTS=30)
    p.update(data.outputs(folder, prefix))
    p.update(extra)
    return p


REGIONAL = dict(ENGINE=1, TILE_SIZE=256, MAX_RUNOUT=300.0)


def by_block(path):
    _names, rows = data.read_features(path)
    return sorted(((r[2]["block_id"], r[1], tuple(sorted(r[2].items()))) for r in rows))


@pytest.mark.slow
@pytest.mark.parametrize("memory", [None, 1])
def test_regional_run_equals_the_local_run(run_alg, site, tmp_path, feedback, memory,
                                           monkeypatch):
    """With the default TILE_MEMORY every open tile stays in memory; with 1 MB, the open
    tiles a task is not adding to go to the work folder and come back: the same values
    (tasks of 40 blocks here, so that the run has several)."""
    from rockgis.rockgis_plugin import regional_io
    monkeypatch.setattr(regional_io, "BLOCKS_PER_TASK", 40)
    local = run_alg("simulaterockfall", params(site, tmp_path, "local"))
    extra = dict(REGIONAL) if memory is None else dict(REGIONAL, TILE_MEMORY=memory)
    if memory is not None:
        # two of the rasters as VRTs of GeoTIFF tiles
        for key, name in (("KINETIC_ENERGY", "energy"), ("REACH_PROBABILITY", "reach")):
            extra[key] = str(tmp_path / "regional_{}.vrt".format(name))
    regional = run_alg("simulaterockfall", params(site, tmp_path, "regional", **extra),
                       feedback=feedback)
    if memory is not None:
        tiles = sorted(os.listdir(tmp_path / "regional_energy_tiles"))
        assert len(tiles) == math.ceil(ROWS / 256) * math.ceil(COLS / 256), tiles
        assert all(n.startswith("tile_") and n.endswith(".tif") for n in tiles)
        assert regional["KINETIC_ENERGY"].endswith(".vrt")
    assert any("Regional run" in line for line in feedback.infos)
    moved = [line for line in feedback.infos if line.startswith("Open tiles:")]
    assert len(moved) == 1
    if memory is None:
        assert "; 0 moved to the work folder and 0 read back" in moved[0]
    else:
        assert "; 0 moved" not in moved[0] and " 0 read back" not in moved[0]
    assert regional["BREAKAGES"] == local["BREAKAGES"] > 0
    for key in ("RELEASED_BLOCKS", "FINAL_BLOCKS", "BREAKAGES"):
        assert regional[key] == local[key], key
    for key in ("RELEASED_VOLUME", "DEPOSITED_VOLUME", "LEFT_DEM_VOLUME"):
        assert regional[key] == pytest.approx(local[key], rel=1e-12), key
    # every stop: the same records (the order of the features follows the tasks)
    a, b = by_block(local["STOP_POINTS"]), by_block(regional["STOP_POINTS"])
    assert len(a) == local["FINAL_BLOCKS"] and a == b
    # every raster value, band names, nodata and grid
    for key in ("PASSAGE_FREQUENCY", "KINETIC_ENERGY", "PASSING_HEIGHT", "REACH_PROBABILITY"):
        arrays_a, names_a, gt_a = data.read_bands(local[key])
        arrays_b, names_b, gt_b = data.read_bands(regional[key])
        assert names_a == names_b and gt_a == gt_b, key
        assert (gdal.Open(local[key]).GetRasterBand(1).GetNoDataValue()
                == gdal.Open(regional[key]).GetRasterBand(1).GetNoDataValue())
        for x, y in zip(arrays_a, arrays_b):
            np.testing.assert_array_equal(x, y, err_msg=key)
    # the density polygons from the merged stop grid are the local ones
    _n, pa = data.read_features(local["DENSITY_POLYGONS"])
    _n, pb = data.read_features(regional["DENSITY_POLYGONS"])
    assert [r[2]["percent"] for r in pa] == [r[2]["percent"] for r in pb]
    assert len(pa) == 5
    for ra, rb in zip(pa, pb):
        assert rb[2]["area_m2"] == pytest.approx(ra[2]["area_m2"], rel=1e-9)
        ga, gb = QgsGeometry.fromWkt(ra[1]), QgsGeometry.fromWkt(rb[1])
        assert ga.symDifference(gb).area() < 1e-6
    # nothing left behind in the work folder
    assert not [n for n in os.listdir(tmp_path) if n.startswith(".")]


def _gather_memory(run_alg, site, folder, n_blocks, monkeypatch):
    """(held, extra, ours) of the client's Python memory (tracemalloc): what it holds when
    the simulation ends (the release points, what Dask keeps of each finished task), the
    most the rest of the run (gathering the stops, the density polygons, the rasters) adds
    to it, and of what it holds, what was allocated by RockGIS's own code."""
    from rockgis.rockfall import distributed as dist
    simulate = dist.simulate_distributed
    held, ours = [], []

    def simulated(*args, **kwargs):
        result = simulate(*args, **kwargs)
        tracemalloc.reset_peak()
        held.append(tracemalloc.get_traced_memory()[0])
        ours.append(sum(stat.size for stat in tracemalloc.take_snapshot().filter_traces(
            [tracemalloc.Filter(True, "*{}rockfall{}*".format(os.sep, os.sep)),
             tracemalloc.Filter(True, "*{}rockgis_plugin{}*".format(os.sep, os.sep))])
            .statistics("filename")))
        return result

    monkeypatch.setattr(dist, "simulate_distributed", simulated)
    tracemalloc.start()
    try:
        run_alg("simulaterockfall", params(site, folder, "n{}".format(n_blocks),
                                           N_BLOCKS=n_blocks, FRAGMENTATION=False,
                                           **REGIONAL))
        return held[0], tracemalloc.get_traced_memory()[1] - held[0], ours[0]
    finally:
        tracemalloc.stop()
        monkeypatch.setattr(dist, "simulate_distributed", simulate)


@pytest.mark.slow
def test_client_memory_does_not_grow_with_the_stops(run_alg, site, tmp_path, monkeypatch):
    """Four times the blocks (and stops), in tasks of at most 500 blocks:
    - what RockGIS's code holds in the client when the simulation ends grows by nothing per
      block, at most a kilobyte or two per task (its stop file's name, its tiles; 0-1.2 kB
      measured on Debian 12 and 13): the blocks are held by release point (PointReleases),
      the pieces only of the blocks that broke; before, the release records alone took 64
      bytes per block (15 times this bound here);
    - what gathering the stops into STOP_POINTS adds does not grow (the stop records would
      take about 150 bytes each as arrays, several times that as the writer's columns);
    - all the client holds grows only by what Dask's scheduler (in this process) keeps of
      each finished task (here one per 500 blocks; a regional run has one per 20,000)."""
    from rockgis.rockgis_plugin import regional_io
    monkeypatch.setattr(regional_io, "BLOCKS_PER_TASK", 500)
    _gather_memory(run_alg, site, tmp_path, 50, monkeypatch)     # imports, first allocations
    small = _gather_memory(run_alg, site, tmp_path, 500, monkeypatch)
    large = _gather_memory(run_alg, site, tmp_path, 2000, monkeypatch)
    more = 4 * 6 * 500 - 6 * 500
    more_tasks = more // 500
    assert large[2] - small[2] < 2048 * more_tasks, (small, large)
    assert large[1] - small[1] < 20 * more, (small, large)
    assert large[0] - small[0] < 600 * more, (small, large)


@pytest.mark.parametrize("extra, message", [
    ({"TILE_SIZE": 256, "MAX_RUNOUT": 0.0}, "needs MAX_RUNOUT"),
    ({"TILE_SIZE": 100, "MAX_RUNOUT": 300.0}, "at least 256"),
    ({"REPETITIONS": 2}, "REPETITIONS"),
    ({"CONVERGENCE_BATCHES": 4}, "CONVERGENCE_BATCHES"),
    ({"PASSAGE_FREQUENCY": "passage.asc"}, "GeoTIFF"),
])
def test_regional_refusals(run_alg, site, tmp_path, extra, message):
    p = params(site, tmp_path, "bad", **dict(REGIONAL, **extra))
    for key, value in extra.items():
        if key == "PASSAGE_FREQUENCY":
            p[key] = str(tmp_path / value)
    with pytest.raises(QgsProcessingException, match=message):
        run_alg("simulaterockfall", p)


def test_a_vrt_whose_tiles_folder_holds_other_files_is_refused(run_alg, site, tmp_path):
    """The tiles of a .vrt destination go into <name>_tiles, replaced at the end: a folder
    of that name holding anything but tiles is refused before any work."""
    (tmp_path / "energy_tiles").mkdir()
    (tmp_path / "energy_tiles" / "notes.txt").write_text("mine")
    p = params(site, tmp_path, "bad", **REGIONAL)
    p["KINETIC_ENERGY"] = str(tmp_path / "energy.vrt")
    with pytest.raises(QgsProcessingException, match="KINETIC_ENERGY: the tiles of .*notes.txt"):
        run_alg("simulaterockfall", p)
    assert (tmp_path / "energy_tiles" / "notes.txt").exists()
    assert not (tmp_path / "energy.vrt").exists()


def test_max_runout_needs_the_dask_engine(run_alg, site, tmp_path):
    with pytest.raises(QgsProcessingException, match="MAX_RUNOUT: applies to the dask engine"):
        run_alg("simulaterockfall", params(site, tmp_path, "x", MAX_RUNOUT=100.0))


def test_regional_release_point_on_nodata_is_named(run_alg, tmp_path):
    site = write_site(tmp_path)
    ds = gdal.Open(site["DEM"], gdal.GA_Update)
    band = ds.GetRasterBand(1)
    band.SetNoDataValue(-9999.0)
    hole = np.full((4, 4), -9999.0, np.float32)
    band.WriteArray(hole, 99, 13)        # under the first release point (x0 + 200, y0 - 30)
    ds = None
    with pytest.raises(QgsProcessingException, match=r"SOURCES: .*feature\(s\) 1\b"):
        run_alg("simulaterockfall", params(site, tmp_path, "hole", **REGIONAL))


def test_regional_coverage_class_missing_from_the_table(run_alg, site, tmp_path):
    table = tmp_path / "table.csv"
    table.write_text("class,name,rn,rt,friction\n2,talus,0.37,0.5,0.4\n3,rock,0.52,0.7,0.35\n")
    with pytest.raises(QgsProcessingException, match="COVERAGE: class.*1.*not in the coverage"):
        run_alg("simulaterockfall", params(site, tmp_path, "cls", COVERAGE_TABLE=str(table),
                                           **REGIONAL))


class _Cancel(QgsProcessingFeedback):
    """Cancels at the first progress report for which ``when(percent)`` is true."""

    def __init__(self, when):
        super().__init__()
        self.when = when
        self.percent = None
        self.progressChanged.connect(self._progress)

    def _progress(self, percent):
        if self.percent is None and self.when(percent):
            self.percent = percent
            self.cancel()


@pytest.mark.slow
@pytest.mark.parametrize("when, words", [
    (lambda p: 0.0 < p < 80.0, "nothing was written"),
    (lambda p: p > 85.0, "written so far were removed"),
])
def test_a_cancelled_regional_run_leaves_no_output(registry, processing_context, site,
                                                   tmp_path, when, words, monkeypatch):
    from rockgis.rockgis_plugin import regional_io
    monkeypatch.setattr(regional_io, "BLOCKS_PER_TASK", 500)     # 36 tasks: progress
    p = params(site, tmp_path, "out", N_BLOCKS=3000, FRAGMENTATION=False, **REGIONAL)
    alg = registry.createAlgorithmById("rockgis:simulaterockfall")
    feedback = _Cancel(when)
    with pytest.raises(QgsProcessingException, match="Cancelled by the user") as err:
        alg.run(p, processing_context, feedback, catchExceptions=False)
    assert feedback.percent is not None and words in str(err.value)
    assert not [n for n in os.listdir(tmp_path) if n.startswith("out") or n.startswith(".")]


def test_release_points_on_the_last_cell_centres_are_accepted(tmp_path):
    """The usable area of a regional run's check is the ordinary run's (rockfall.Terrain):
    up to the centres of the first and last rows and columns, not beyond."""
    from rockgis.rockfall import Terrain
    from rockgis.rockgis_plugin.regional_io import FileGrid, check_points
    site = write_site(tmp_path)
    grid = FileGrid(site["DEM"])
    xs = np.array([X0 + CELL / 2, X0 + (COLS - 0.5) * CELL, X0 + 100.0])
    ys = np.array([Y0 - CELL / 2, Y0 - (ROWS - 0.5) * CELL, Y0 - (ROWS - 0.5) * CELL])
    check_points(grid, xs, ys, np.arange(3))
    z = gdal.Open(site["DEM"]).ReadAsArray().astype(float)
    terrain = Terrain.from_geotransform(z, (X0, CELL, 0.0, Y0, 0.0, -CELL))
    assert np.isfinite(terrain.height(xs, ys)).all()
    for x, y in ((X0 + CELL / 2 - 0.01, Y0 - 10.0), (X0 + 100.0, Y0 - (ROWS - 0.5) * CELL - 0.01)):
        with pytest.raises(QgsProcessingException, match="feature"):
            check_points(grid, np.array([x]), np.array([y]), np.array([7]))
        assert not np.isfinite(terrain.height(np.array([x]), np.array([y]))).all()
