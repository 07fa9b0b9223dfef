"""rockgis:simulaterockfall through the registry and through qgis_process.bin (issue 5)."""

import gc
import math
import os

import numpy as np
import pytest
from osgeo import gdal, ogr
from qgis.core import (
    QgsGeometry,
    QgsPointXY,
    QgsProcessingContext,
    QgsProcessingFeedback,
    QgsProcessingException,
    QgsProcessingOutputLayerDefinition,
    QgsProject,
)

from rockgis_dev import simulate_data as data

STOP_FIELDS = ["block_id", "root_id", "parent_id", "generation", "source_id", "run",
               "volume_m3", "mass_kg", "runout_m", "max_energy_kj", "impacts", "status"]

#: Every impact above 1 kJ breaks the block, at most 30 pieces per released block; with the
#: plain release points (no fields) 3 x 5 blocks of 3 m3.
FRAGMENTING = dict(FRAGMENTATION=True, ENERGY_THRESHOLD=1.0, SURVIVAL_PROBABILITY=0.0,
                   BLOCK_VOLUME=3.0, N_BLOCKS=5, MAX_FRAGMENTS=30)


@pytest.fixture
def site(tmp_path):
    """DEM, coverage on another grid, release points with fields of mixed case."""
    return {
        "DEM": data.write_dem(tmp_path),
        "COVERAGE": data.write_coverage(tmp_path),
        "SOURCES": data.write_points(tmp_path, fields={
            "N_Blocks": (ogr.OFTInteger, [40, 30, 50]),
            "Volume": (ogr.OFTReal, [1.0, 2.0, None]),
            "height": (ogr.OFTReal, [10.0, 15.0, 5.0]),
        }),
    }


def base_params(site, folder, prefix="out", **extra):
    params = dict(site)
    params.update(FRAGMENTATION=False, SEED=7, BLOCK_VOLUME=0.5)
    params.update(data.outputs(folder, prefix))
    params.update(extra)
    return params


def release_cells(x, y):
    col = int(math.floor((x - data.X0) / data.CELL))
    row = int(math.floor((data.Y0 - y) / data.CELL))
    return row, col


def check_density(density_path, stops):
    """Nested polygons, each holding close to its share of the stopped blocks."""
    _names, rows = data.read_features(density_path)
    assert rows, "no density polygons"
    polys = sorted(((r[2]["percent"], QgsGeometry.fromWkt(r[1]), r[2]["area_m2"])
                    for r in rows), key=lambda t: t[0])
    assert [p for p, _g, _a in polys] == [50.0, 80.0, 90.0, 96.0, 99.0]
    stopped = [QgsPointXY(*map(float, r[1].split("(")[1].split(")")[0].split()[:2]))
               for r in stops if r[2]["status"] == "stopped"]
    assert stopped
    for (p_small, g_small, a_small), (p_big, g_big, a_big) in zip(polys, polys[1:]):
        assert a_small <= a_big + 1e-6
        assert g_big.buffer(1e-6, 4).contains(g_small), (p_small, p_big)
    # A region is made of whole density cells (the DEM's 2 m), so it overshoots its share by
    # at most the blocks of one cell (plus a little where smoothing ties cells).
    cells = {}
    for pt in stopped:
        key = (math.floor(pt.x() / data.CELL), math.floor(pt.y() / data.CELL))
        cells[key] = cells.get(key, 0) + 1
    tolerance = 100.0 * max(cells.values()) / len(stopped) + 2.0
    # the site spreads the blocks enough for the check (pieces rest only where the slope is
    # within the friction angle, so they gather a little: 13 % of them in one cell)
    assert tolerance < 20.0
    for percent, geom, area in polys:
        assert geom.area() == pytest.approx(area, rel=1e-9)
        inside = sum(1 for pt in stopped if geom.contains(QgsGeometry.fromPointXY(pt)))
        share = 100.0 * inside / len(stopped)
        assert percent - 1e-9 <= share <= percent + tolerance, (percent, share, tolerance)


def test_no_fragmentation_registry(run_alg, site, tmp_path, feedback):
    params = base_params(site, tmp_path)
    res = run_alg("simulaterockfall", params)
    names, stops = data.read_features(res["STOP_POINTS"])
    assert names == STOP_FIELDS
    released = 40 + 30 + 50
    assert res["RELEASED_BLOCKS"] == released == len(stops) == res["FINAL_BLOCKS"]
    assert res["BREAKAGES"] == 0
    volumes = sorted(r[2]["volume_m3"] for r in stops)
    assert volumes == sorted([1.0] * 40 + [2.0] * 30 + [0.5] * 50)   # NULL volume -> default
    assert res["RELEASED_VOLUME"] == pytest.approx(40 + 60 + 25)
    assert res["DEPOSITED_VOLUME"] + res["LEFT_DEM_VOLUME"] <= res["RELEASED_VOLUME"] + 1e-9
    for _fid, wkt, attrs in stops:
        assert wkt.startswith("POINT Z")
        assert attrs["status"] in ("stopped", "left_dem", "limit", "nodata")
        assert attrs["run"] == 1 and attrs["generation"] == 0 and attrs["parent_id"] == -1
        assert attrs["mass_kg"] == pytest.approx(attrs["volume_m3"] * 2700.0)
        assert attrs["runout_m"] > 0
    assert {r[2]["source_id"] for r in stops} == {1, 2, 3}      # GeoPackage fids
    passage, pnames, gt = data.read_bands(res["PASSAGE_FREQUENCY"])
    assert pnames == ["Passage frequency (blocks)"] and passage[0].shape == (data.ROWS, data.COLS)
    for x, y in data.RELEASES:
        row, col = release_cells(x, y)
        assert passage[0][row, col] >= 1
    for key in ("KINETIC_ENERGY", "PASSING_HEIGHT"):
        bands, bnames, _gt = data.read_bands(res[key])
        assert bnames == ["max", "mean", "p95"]
        mx, mean, p95 = (b.astype(float) for b in bands)
        assert (mx >= mean - 1e-3).all() and (mx >= p95 - 1e-3).all()
        assert mx.max() > 0
    reach, _n, _gt = data.read_bands(res["REACH_PROBABILITY"])
    assert 0.0 <= reach[0].min() and reach[0].max() <= 1.0 + 1e-6
    check_density(res["DENSITY_POLYGONS"], stops)
    # the coverage grid misses the southern DEM rows: warned with its share
    assert any("DEFAULT_CLASS" in w and "%" in w for w in feedback.warnings)
    assert any("Run 1/1" in i and "c.o.g." in i for i in feedback.infos)
    check_phase_times(feedback)


def check_phase_times(feedback):
    """The log's "Time by phase" line: every phase in the order it happens, each output
    written, the simulation split, and the phases adding up to no more than the total."""
    import re

    from rockgis.rockgis_plugin.phase_times import PREFIX
    lines = [i for i in feedback.infos if i.startswith(PREFIX)]
    assert len(lines) == 1, feedback.infos
    line = lines[0]
    names = ["reading and checking inputs", "terrain and kernel load", "simulation",
             "density polygons", "writing STOP_POINTS", "raster summaries",
             "writing PASSAGE_FREQUENCY", "writing KINETIC_ENERGY", "writing PASSING_HEIGHT",
             "writing REACH_PROBABILITY", "writing DENSITY_POLYGONS", "styles"]
    where = [line.index(name + " ") for name in names]
    assert where == sorted(where)
    assert "trajectories" in line and "raster merge" in line
    body = "; " + line[len(PREFIX):].split("; total")[0].strip()
    phases = [float(sec) for _name, sec in re.findall(r"; ([a-zA-Z_ ]+?) (\d+\.\d+) s", body)]
    total = float(re.search(r"total (\d+\.\d+) s", line).group(1))
    assert len(phases) >= len(names) - 1 and all(v >= 0.0 for v in phases)
    assert sum(phases) <= total + 0.01 * len(phases)


def test_fragmentation_mass_balance(run_alg, site, tmp_path):
    params = base_params(site, tmp_path, **FRAGMENTING)
    params["SOURCES"] = data.write_points(tmp_path, "plain.gpkg")
    res = run_alg("simulaterockfall", params)
    _names, stops = data.read_features(res["STOP_POINTS"])
    assert res["BREAKAGES"] > 0
    assert len(stops) == res["FINAL_BLOCKS"] > res["RELEASED_BLOCKS"]
    total = sum(r[2]["volume_m3"] for r in stops)
    assert total == pytest.approx(res["RELEASED_VOLUME"], rel=1e-9)
    assert any(r[2]["generation"] > 0 and r[2]["parent_id"] >= 0 for r in stops)


def _all_outputs(res):
    vectors = {k: data.read_features(res[k]) for k in ("STOP_POINTS", "DENSITY_POLYGONS")}
    rasters = {k: data.read_bands(res[k]) for k in
               ("PASSAGE_FREQUENCY", "KINETIC_ENERGY", "PASSING_HEIGHT", "REACH_PROBABILITY")}
    return vectors, rasters


def assert_same_outputs(res_a, res_b):
    va, ra = _all_outputs(res_a)
    vb, rb = _all_outputs(res_b)
    for key in va:
        assert va[key][0] == vb[key][0]
        assert len(va[key][1]) == len(vb[key][1]) > 0
        for fa, fb in zip(va[key][1], vb[key][1]):
            assert fa == fb, key       # fid, geometry and every attribute
    for key in ra:
        arrays_a, names_a, gt_a = ra[key]
        arrays_b, names_b, gt_b = rb[key]
        assert names_a == names_b and gt_a == gt_b
        for a, b in zip(arrays_a, arrays_b):
            np.testing.assert_array_equal(a, b, err_msg=key)


def test_same_seed_same_outputs_with_ibsd_and_repetitions(run_alg, site, tmp_path):
    ibsd = data.write_table(tmp_path, "ibsd.gpkg", "VOLUME",
                            [0.5, 1.0, 4.0, 2.5, 0.8, 1.2, 3.3, 0.6, 9.0, 1.1])
    extra = dict(IBSD=ibsd, REPETITIONS=3, FRAGMENTATION=True, ENERGY_THRESHOLD=50.0,
                 SURVIVAL_PROBABILITY=0.3, MAX_FRAGMENTS=40)
    res_a = run_alg("simulaterockfall", base_params(site, tmp_path, "a", **extra))
    res_b = run_alg("simulaterockfall", base_params(site, tmp_path, "b", **extra))
    assert_same_outputs(res_a, res_b)
    _names, stops = data.read_features(res_a["STOP_POINTS"])
    assert res_a["RELEASED_BLOCKS"] == 30
    runs = sorted({r[2]["run"] for r in stops})
    assert runs == [1, 2, 3]
    for run in runs:
        vol = sum(r[2]["volume_m3"] for r in stops if r[2]["run"] == run)
        assert vol == pytest.approx(24.0, rel=1e-9)          # the IBSD's total, every run
    # the IBSD blocks are assigned anew in every run
    assign = [tuple(sorted((r[2]["root_id"], r[2]["source_id"]) for r in stops
                           if r[2]["run"] == run and r[2]["generation"] == 0))
              for run in runs]
    assert len(set(assign)) > 1
    # another seed gives other results
    res_c = run_alg("simulaterockfall", base_params(site, tmp_path, "c", **dict(extra, SEED=8)))
    _n, stops_c = data.read_features(res_c["STOP_POINTS"])
    assert [r[1] for r in stops_c] != [r[1] for r in stops]
    passage, _names, _gt = data.read_bands(res_a["PASSAGE_FREQUENCY"])
    for x, y in data.RELEASES:
        row, col = release_cells(x, y)
        assert passage[0][row, col] >= 1


def test_trajectories(run_alg, site, tmp_path):
    path = str(tmp_path / "traj.gpkg")
    res = run_alg("simulaterockfall", base_params(site, tmp_path, TRAJECTORIES=path))
    names, lines = data.read_features(res["TRAJECTORIES"])
    assert names == ["block_id", "root_id", "source_id", "run"]
    assert len(lines) >= res["FINAL_BLOCKS"]
    assert all(wkt.startswith("LINESTRING Z") for _f, wkt, _a in lines)


class CancelAtFirstProgress(QgsProcessingFeedback):
    def __init__(self):
        super().__init__()
        self.progressChanged.connect(self._maybe_cancel)

    def _maybe_cancel(self, value):
        if value > 0:
            self.cancel()


def test_cancel_leaves_no_output(registry, processing_context, site, tmp_path):
    params = base_params(site, tmp_path, N_BLOCKS=200)
    params["SOURCES"] = data.write_points(tmp_path, "many.gpkg")   # 3 x 200 blocks
    alg = registry.createAlgorithmById("rockgis:simulaterockfall")
    feedback = CancelAtFirstProgress()
    with pytest.raises(QgsProcessingException, match="Cancelled by the user"):
        alg.run(params, processing_context, feedback, catchExceptions=False)
    for key, path in data.outputs(tmp_path).items():
        assert not os.path.exists(path), key
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".")]


def test_styles_applied_on_load(registry, site, tmp_path):
    project = QgsProject()
    context = QgsProcessingContext()
    context.setProject(project)
    params = base_params(site, tmp_path)
    for key in ("STOP_POINTS", "PASSAGE_FREQUENCY", "DENSITY_POLYGONS"):
        params[key] = QgsProcessingOutputLayerDefinition(params[key], project)
    alg = registry.createAlgorithmById("rockgis:simulaterockfall")
    results, ok = alg.run(params, context, QgsProcessingFeedback(), catchExceptions=False)
    assert ok
    for key in ("STOP_POINTS", "PASSAGE_FREQUENCY", "DENSITY_POLYGONS"):
        assert context.willLoadLayerOnCompletion(results[key]), key
        details = context.layerToLoadOnCompletionDetails(results[key])
        assert details.postProcessor() is not None, key
    # the post-processors outlive the algorithm (run() deletes its copy before QGIS loads the
    # layers), and style the layers they are given
    del alg
    gc.collect()
    from qgis.core import QgsRasterLayer, QgsVectorLayer
    for key, layer, renderer in (
            ("STOP_POINTS", QgsVectorLayer(results["STOP_POINTS"], "stops", "ogr"),
             "categorizedSymbol"),
            ("PASSAGE_FREQUENCY", QgsRasterLayer(results["PASSAGE_FREQUENCY"], "passage",
                                                 "gdal"), "singlebandpseudocolor")):
        processor = context.layerToLoadOnCompletionDetails(results[key]).postProcessor()
        processor.postProcessLayer(layer, context, QgsProcessingFeedback())
        assert layer.renderer().type() == renderer, key


def test_qgis_process_run(qgis_process, run_alg, site, tmp_path):
    """The issue's checks through qgis_process.bin --json, and the same outputs as the
    registry gives for the same seed."""
    params = base_params(site, tmp_path, "qp")
    out = qgis_process.run("simulaterockfall", **params)
    res = out["results"]
    _names, stops = data.read_features(res["STOP_POINTS"])
    assert int(res["RELEASED_BLOCKS"]) == len(stops) == 120
    passage, _n, _gt = data.read_bands(res["PASSAGE_FREQUENCY"])
    for x, y in data.RELEASES:
        row, col = release_cells(x, y)
        assert passage[0][row, col] >= 1
    check_density(res["DENSITY_POLYGONS"], stops)
    same = run_alg("simulaterockfall", base_params(site, tmp_path, "reg"))
    assert_same_outputs(res, same)

    frag_params = base_params(site, tmp_path, "qpf", **FRAGMENTING)
    frag_params["SOURCES"] = data.write_points(tmp_path, "plain.gpkg")
    frag = qgis_process.run("simulaterockfall", **frag_params)["results"]
    _names, fstops = data.read_features(frag["STOP_POINTS"])
    assert int(frag["BREAKAGES"]) > 0
    assert sum(r[2]["volume_m3"] for r in fstops) == pytest.approx(
        float(frag["RELEASED_VOLUME"]), rel=1e-9)


def test_model_chain_runs(qgis_process, site, tmp_path, repo_root):
    """resources/models/simulate_and_analyse.model3 through qgis_process.bin."""
    model = repo_root / "resources" / "models" / "simulate_and_analyse.model3"
    assert model.exists()
    args = ["--json", "run", str(model), "--",
            "dem={}".format(site["DEM"]), "sources={}".format(site["SOURCES"]),
            "coverage={}".format(site["COVERAGE"]), "volume_cut=0.8", "seed=2",
            "simulate:stop_points={}".format(tmp_path / "m_stops.gpkg"),
            "large_block_density:large_block_density={}".format(tmp_path / "m_density.gpkg"),
            "statistics:summary={}".format(tmp_path / "m_summary.gpkg"),
            "statistics:report={}".format(tmp_path / "m_report.html")]
    result = qgis_process.call(*args)
    assert result.returncode == 0, result.stderr + result.stdout
    _names, stops = data.read_features(tmp_path / "m_stops.gpkg")
    _names, dens = data.read_features(tmp_path / "m_density.gpkg")
    _names, summary = data.read_features(tmp_path / "m_summary.gpkg")
    assert len(stops) == 120 and dens and summary
    assert os.path.exists(tmp_path / "m_report.html")


def test_sources_and_coverage_in_other_crs(run_alg, site, tmp_path, feedback):
    """SOURCES in WGS 84 are transformed to the DEM's CRS; a coverage in Web Mercator is
    resampled onto the DEM grid; the stops equal those of the inputs in the DEM's CRS."""
    from osgeo import osr

    to_wgs84 = osr.CoordinateTransformation(data.srs(), data.srs(4326))
    wgs84 = [to_wgs84.TransformPoint(x, y)[:2] for x, y in data.RELEASES]
    coverage = str(tmp_path / "coverage_3857.tif")
    gdal.Warp(coverage, site["COVERAGE"], dstSRS="EPSG:3857", resampleAlg="near", dstNodata=255)
    here = base_params(site, tmp_path, "here", N_BLOCKS=3)
    here["SOURCES"] = data.write_points(tmp_path, "plain.gpkg")
    there = dict(base_params(site, tmp_path, "there", N_BLOCKS=3), COVERAGE=coverage)
    there["SOURCES"] = data.write_points(tmp_path, "wgs84.gpkg", points=wgs84, epsg=4326)
    res_here = run_alg("simulaterockfall", here)
    res_there = run_alg("simulaterockfall", there)
    _n, stops_here = data.read_features(res_here["STOP_POINTS"])
    _n, stops_there = data.read_features(res_there["STOP_POINTS"])
    assert len(stops_there) == len(stops_here) == 9
    assert {r[2]["source_id"] for r in stops_there} == {1, 2, 3}
    runout_here = np.array([r[2]["runout_m"] for r in stops_here])
    runout_there = np.array([r[2]["runout_m"] for r in stops_there])
    assert np.all(runout_there > 0)
    # the reprojected coverage differs from the original only along class edges
    assert abs(runout_there.mean() - runout_here.mean()) < 0.5 * runout_here.mean()


@pytest.mark.slow
def test_dask_engine_through_qgis_process_equals_the_local_run(
        qgis_process, run_alg, site, tmp_path):
    """ENGINE=1 (a LocalCluster started inside qgis_process, whose workers must get the
    Python with the bindings, not the first python3 on PATH) gives the local outputs."""
    params = base_params(site, tmp_path, "dask", **FRAGMENTING)
    params["SOURCES"] = data.write_points(tmp_path, "plain_dask.gpkg")
    out = qgis_process.run("simulaterockfall", ENGINE=1, **params)["results"]
    local = base_params(site, tmp_path, "local", **FRAGMENTING)
    local["SOURCES"] = params["SOURCES"]
    same = run_alg("simulaterockfall", local)
    assert int(out["BREAKAGES"]) > 0
    assert_same_outputs(out, same)


def test_temporary_outputs_are_the_layers_loaded(run_alg, site, tmp_path):
    """Temporary outputs (what the dialog uses by default): the layers registered for
    loading are exactly the ones written, so the dialog loads them all (checking the output
    paths before the run must not make up other temporary names)."""
    from qgis.core import QgsProcessingContext, QgsProcessingOutputLayerDefinition, QgsProject

    params = base_params(site, tmp_path)
    for key in ("STOP_POINTS", "PASSAGE_FREQUENCY", "DENSITY_POLYGONS", "KINETIC_ENERGY",
                "PASSING_HEIGHT", "REACH_PROBABILITY"):
        # as the dialog passes them: temporary, to be loaded into the project
        params[key] = QgsProcessingOutputLayerDefinition("TEMPORARY_OUTPUT",
                                                         QgsProject.instance())
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    res = run_alg("simulaterockfall", params, context=context)
    loads = set(context.layersToLoadOnCompletion().keys())
    written = {res[k] for k in ("STOP_POINTS", "PASSAGE_FREQUENCY", "DENSITY_POLYGONS",
                                "KINETIC_ENERGY", "PASSING_HEIGHT", "REACH_PROBABILITY")}
    assert loads == written


def test_the_coverage_is_mapped_to_the_table_once_for_all_repetitions(
        run_alg, site, tmp_path, monkeypatch):
    # checked (every class in the table) and mapped to table rows once, when it is read: the
    # runs take that mapping (rockfall.CoverageIndex), none maps the raster again
    from rockgis.rockfall.coverage import CoverageTable
    from rockgis_dev.kernel_cases import count_calls

    calls = count_calls(monkeypatch, CoverageTable, "index_raster")
    res = run_alg("simulaterockfall", base_params(site, tmp_path, "once", REPETITIONS=3,
                                                  N_BLOCKS=2))
    assert len(calls) == 1
    _names, stops = data.read_features(res["STOP_POINTS"])
    assert sorted({r[2]["run"] for r in stops}) == [1, 2, 3]
