#!/usr/bin/env python3
"""A held-out-like 10,000 m3 event, both ways: ``simulate()`` in Python and
``rockgis:simulaterockfall`` through ``qgis_process`` (issue 22). Figures, never assertions.

The site is synthetic and made anew in a temporary folder (:func:`make_site`): a 1 m DEM of
``--size`` x ``--size`` cells (default 1,600) in EPSG:25831 falling to the south: a cliff
(about 60 deg) under a plateau, a talus (about 35 deg), a slope that flattens to a run-out of
a few degrees, with a seeded roughness of bumps; a coverage raster of the example site's
three classes (bare rock on the cliff, rn 0.52 and rt 0.70; talus; forest) and its table;
40 release points along the cliff's top; the example site's IBSD (3,000 blocks, 10,000 m3).
Parameters: the paper's Table 1 values with fragmentation (rockfall.params.paper_values),
seed 1; cases: rolling on and off, 1 and 2 threads.

* Python: a fresh child process per run (``--child``) loads the inputs, warms the kernel up on
  two blocks, then times ``simulate()`` alone; its peak memory (ru_maxrss) is its own.
* qgis_process: the whole command (start-up, reading, simulation, the six outputs, exit),
  with NUMBA_NUM_THREADS setting its threads (the algorithm uses all numba threads); peak
  memory from os.wait4 of that child.

Each side is the fastest of ``--repeats`` runs, the sides and the cases in turns (every
round runs every case once). Memory per cell and per piece from two more Python runs: the
same event on a grid of half the side, and every other IBSD block on the full grid (peak
memory = base + a cells + b pieces, solved for the three runs).

    /usr/bin/python3 tests/bench/held_out.py [--size 1600] [--repeats 3] [--quick]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EXAMPLE = os.path.join(ROOT, "resources", "example", "vilanova_like")
EPSG = 25831
X0, Y0 = 380000.0, 4700000.0

#: (rolling, threads) of the cases, in the order they are run.
CASES = ((True, 2), (True, 1), (False, 2), (False, 1))


def _register():
    import runpy
    return runpy.run_path(os.path.join(ROOT, "tests", "support", "bootstrap.py"))["register"]()


# --- the site ---------------------------------------------------------------------------

def terrain(size, seed=22):
    """Heights (size x size, row 0 to the north) and coverage classes of the synthetic site.

    Down-slope distance s (m) from the northern edge, on a grid of ``size`` 1 m cells scaled
    from the 1,600 m layout: plateau (8 %), cliff (60 deg) over 10 % of the side, talus
    (35 deg) over 15 %, then a slope from 25 deg flattening to 3 deg."""
    from scipy import ndimage

    scale = size / 1600.0
    s = np.arange(size) + 0.5
    nodes = np.array([0.0, 120.0, 280.0, 520.0, 900.0, 1600.0]) * scale
    slopes = np.radians([8.0, 60.0, 35.0, 25.0, 3.0])
    drop = np.concatenate([[0.0], np.cumsum(np.tan(slopes) * np.diff(nodes))])
    profile = 2000.0 - np.interp(s, nodes, drop)
    rng = np.random.default_rng(seed)
    dem = np.repeat(profile[:, None], size, axis=1)
    x = np.arange(size) + 0.5
    dem += 30.0 * ((x - size / 2.0) / (size / 2.0)) ** 2           # a broad valley
    coarse = ndimage.gaussian_filter(rng.normal(0.0, 1.0, (size, size)), 12.0)
    fine = ndimage.gaussian_filter(rng.normal(0.0, 1.0, (size, size)), 2.5)
    dem += 1.5 * coarse / coarse.std() + 0.3 * fine / fine.std()   # bumps
    classes = np.full((size, size), 1, dtype=np.uint8)             # forest
    classes[s < nodes[3]] = 2                                      # talus
    classes[s < nodes[2]] = 3                                      # bare rock (the cliff)
    return dem, classes, nodes


def write_raster(path, array, dtype):
    from osgeo import gdal, osr

    rows, cols = array.shape
    ds = gdal.GetDriverByName("GTiff").Create(path, cols, rows, 1, dtype,
                                              ["COMPRESS=DEFLATE", "TILED=YES"])
    ds.SetGeoTransform((X0, 1.0, 0.0, Y0, 0.0, -1.0))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(EPSG)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(array)
    ds = None


def write_points(path, xs, ys):
    from osgeo import ogr, osr

    srs = osr.SpatialReference()
    srs.ImportFromEPSG(EPSG)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    layer = ds.CreateLayer("release_points", srs, ogr.wkbPoint)
    for x, y in zip(xs, ys):
        feature = ogr.Feature(layer.GetLayerDefn())
        point = ogr.Geometry(ogr.wkbPoint)
        point.AddPoint_2D(float(x), float(y))
        feature.SetGeometry(point)
        layer.CreateFeature(feature)
    ds = None


def make_site(folder, size=1600, every=1):
    """Write the site into ``folder``; a dict of its files and the release points.
    ``every``: keep every so many IBSD blocks (2: half the blocks, large and small alike)."""
    from osgeo import gdal

    os.makedirs(folder, exist_ok=True)
    dem, classes, nodes = terrain(size)
    site = {"DEM": os.path.join(folder, "dem.tif"),
            "COVERAGE": os.path.join(folder, "coverage.tif"),
            "COVERAGE_TABLE": os.path.join(folder, "coverage_table.csv"),
            "SOURCES": os.path.join(folder, "release_points.gpkg"),
            "IBSD": os.path.join(folder, "ibsd.csv"), "size": size}
    write_raster(site["DEM"], dem.astype(np.float32), gdal.GDT_Float32)
    write_raster(site["COVERAGE"], classes, gdal.GDT_Byte)
    shutil.copyfile(os.path.join(EXAMPLE, "coverage_table.csv"), site["COVERAGE_TABLE"])
    # 40 release points along the top of the cliff, over a tenth of the width
    row = int(nodes[1]) + 2
    xs = X0 + size / 2.0 + np.linspace(-0.05, 0.05, 40) * size
    ys = np.full(40, Y0 - row - 0.5)
    write_points(site["SOURCES"], xs, ys)
    site["xs"], site["ys"] = xs.tolist(), ys.tolist()
    # the example site's IBSD: 3,000 blocks, 10,000 m3 (a one-column file: rockgis reads it)
    vols = np.loadtxt(os.path.join(EXAMPLE, "ibsd.csv"), delimiter=",", skiprows=1,
                      usecols=1)
    vols = vols[::every]
    with open(site["IBSD"], "w", encoding="utf-8") as handle:
        handle.write("volume\n" + "".join("{!r}\n".format(float(v)) for v in vols))
    site["released_m3"] = float(vols.sum())
    site["blocks"] = int(vols.size)
    return site


# --- Python side (a child process per run) -----------------------------------------------

def child(case):
    """Run in a fresh process: load the site, warm the kernel, time simulate(); print JSON."""
    import resource

    from osgeo import gdal

    _register()
    import rockgis.rockfall as rf
    from rockgis.rockfall.params import paper_values

    site = case["site"]
    ds = gdal.Open(site["DEM"])
    dem = ds.GetRasterBand(1).ReadAsArray().astype(np.float64)
    terr = rf.Terrain.from_geotransform(dem, ds.GetGeoTransform())
    cov = gdal.Open(site["COVERAGE"]).ReadAsArray()
    table = rf.CoverageTable.from_csv(site["COVERAGE_TABLE"])
    vols = np.loadtxt(site["IBSD"], skiprows=1, ndmin=1)
    xs, ys = site["xs"], site["ys"]
    # the qgis_process run's parameters: the paper's values by Processing key, the rest
    # their defaults (rockfall.params.PARAMETERS maps each key to its Params field)
    from rockgis.rockfall.params import MODEL_PARAMETERS
    fields = {spec.key: spec.field for spec in MODEL_PARAMETERS}
    values = {fields[k]: v for k, v in paper_values().items() if k in fields}
    params = rf.Params(**dict(values, rolling=case["rolling"]))
    height = 20.0
    # the algorithm's first run: seed derive_seed(SEED, 0), so both sides make the same pieces
    from rockgis.rockfall.streams import derive_seed
    seed = derive_seed(1, 0)
    rel = rf.Releases.from_ibsd(vols, xs, ys, height, seed)
    rf.simulate(terr, rf.Releases(xs[:2], ys[:2], height, 1.0), params, coverage=cov,
                table=table, threads=case["threads"])   # load (or compile) the kernels
    t = time.perf_counter()
    res = rf.simulate(terr, rel, params, coverage=cov, table=table, seed=seed,
                      threads=case["threads"])
    wall = time.perf_counter() - t
    return {"wall_s": round(wall, 3), "final_pieces": int(res.stops["x"].size),
            "breakages": int(res.summary["breakages"]),
            "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
                                 1)}


def run_python(site, rolling, threads):
    case = {"site": site, "rolling": rolling, "threads": threads}
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--child",
                          json.dumps(case)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


# --- qgis_process side -----------------------------------------------------------------------

class QgisProcessSide:
    """qgis_process.bin in the private environment of the tests' runner, with the plugin
    link in the clone's fixed folder (the kernel cache is found again)."""

    def __init__(self, work):
        _register()
        from rockgis_dev.qgis_process_runner import QgisProcess, stable_plugins_dir
        self.qp = QgisProcess(os.path.join(work, "qgis_process"), plugin_source=ROOT,
                              plugins_dir=stable_plugins_dir(ROOT, os.path.join(work, "p")))
        self.qp.enable()
        self.work = work

    def run(self, site, rolling, threads, tag, **extra):
        """One run; wall time, peak memory of the child, the algorithm's own figures."""
        from rockgis.rockfall.params import paper_values
        from rockgis_dev.qgis_process_runner import QGIS_PROCESS, parameter_args, parse_json

        out = os.path.join(self.work, "out_" + tag)
        os.makedirs(out, exist_ok=True)
        params = {k: site[k] for k in ("DEM", "COVERAGE", "COVERAGE_TABLE", "SOURCES",
                                       "IBSD")}
        params.update(paper_values())
        params.update(ROLLING=rolling, STOP_POINTS=os.path.join(out, "stop_points.gpkg"),
                      PASSAGE_FREQUENCY=os.path.join(out, "passage_frequency.tif"),
                      DENSITY_POLYGONS=os.path.join(out, "density_polygons.gpkg"),
                      KINETIC_ENERGY=os.path.join(out, "kinetic_energy.tif"),
                      PASSING_HEIGHT=os.path.join(out, "passing_height.tif"),
                      REACH_PROBABILITY=os.path.join(out, "reach_probability.tif"))
        params.update(extra)
        env = dict(self.qp.env, NUMBA_NUM_THREADS=str(threads), ROCKGIS_PROCESS_CLOCK="1")
        args = [QGIS_PROCESS, "--json", "run", "rockgis:simulaterockfall", "--"]
        args += parameter_args(params)
        with tempfile.TemporaryFile("w+") as so, tempfile.TemporaryFile("w+") as se:
            t0 = time.time()
            proc = subprocess.Popen(args, env=env, cwd=self.work, stdout=so, stderr=se,
                                    text=True)
            _pid, status, usage = os.wait4(proc.pid, 0)
            t1 = time.time()
            proc.returncode = os.waitstatus_to_exitcode(status)
            so.seek(0)
            se.seek(0)
            stdout, stderr = so.read(), se.read()
        shutil.rmtree(out, ignore_errors=True)
        if proc.returncode != 0:
            raise RuntimeError("qgis_process failed ({}):\n{}\n{}".format(
                proc.returncode, stdout[-3000:], stderr[-3000:]))
        doc = parse_json(stdout)
        info = doc.get("log", {}).get("info", [])
        from kernel import qgis_process_profile  # tests/bench/kernel.py, beside this file
        run = qgis_process_profile(info, t0, t1)
        run.update(peak_rss_mb=round(usage.ru_maxrss / 1024.0, 1),
                   final_pieces=int(doc["results"]["FINAL_BLOCKS"]))
        return run


# --- the comparison ----------------------------------------------------------------------------

def fastest(runs):
    return min(runs, key=lambda run: run["wall_s"])


def compare(size=1600, repeats=3, cases=CASES, memory=True, out=print):
    """Run the cases both ways; print a line per case and the memory figures; the results."""
    work = tempfile.mkdtemp(prefix="rockgis_held_out_")
    try:
        site = make_site(os.path.join(work, "site"), size)
        qgis = QgisProcessSide(work)
        # a first qgis_process run loads (or compiles) the plugin's kernel: not timed
        qgis.run(site, True, 2, "warm", IBSD="", N_BLOCKS=1)
        out("held-out-like event: {0} x {0} cells (1 m), 40 release points, {1} IBSD blocks "
            "({2:,.0f} m3), paper Table 1 with fragmentation, seed 1; each side the fastest "
            "of {3} run(s), the sides and the cases in turns".format(
                size, site["blocks"], site["released_m3"], repeats))
        # every round runs every case once, both sides: a slow spell of the machine then
        # hits all the cases, not the repeats of one (the 1- and 2-thread ratio compares
        # runs taken minutes apart otherwise)
        runs = {case: ([], []) for case in cases}
        for k in range(repeats):
            for rolling, threads in cases:
                py_runs, qp_runs = runs[(rolling, threads)]
                py_runs.append(run_python(site, rolling, threads))
                qp_runs.append(qgis.run(site, rolling, threads, "{}{}{}".format(
                    int(rolling), threads, k)))
        results = []
        for rolling, threads in cases:
            py_runs, qp_runs = runs[(rolling, threads)]
            py, qp = fastest(py_runs), fastest(qp_runs)
            results.append({"rolling": rolling, "threads": threads, "python": py,
                            "qgis_process": qp})
            out("  rolling {:3}, {} thread(s): simulate() {:.2f} s, {:,} pieces, peak {:.0f} MB"
                " | qgis_process {:.2f} s end to end (algorithm {:.2f} s, simulation {:.2f} s"
                "), {:,} pieces, peak {:.0f} MB | qgis_process - simulate() = {:.2f} s".format(
                    "on" if rolling else "off", threads, py["wall_s"], py["final_pieces"],
                    py["peak_rss_mb"], qp["wall_s"], qp["algorithm_s"] or float("nan"),
                    qp["phases"].get("simulation", float("nan")), qp["final_pieces"],
                    qp["peak_rss_mb"], qp["wall_s"] - py["wall_s"]))
            out("    qgis_process profile: " + qp["profile_text"])
        for rolling in sorted({r for r, _t in cases}, reverse=True):
            by_threads = {r["threads"]: r for r in results if r["rolling"] == rolling}
            if 1 in by_threads and 2 in by_threads:
                out("  rolling {}: 2 threads {:.2f} x as fast as 1 (simulate()), {:.2f} x "
                    "(qgis_process)".format(
                        "on" if rolling else "off",
                        by_threads[1]["python"]["wall_s"] / by_threads[2]["python"]["wall_s"],
                        by_threads[1]["qgis_process"]["wall_s"]
                        / by_threads[2]["qgis_process"]["wall_s"]))
        if memory:
            results.append({"memory": memory_scaling(work, site, out)})
        return results
    finally:
        shutil.rmtree(work, ignore_errors=True)


def memory_scaling(work, site, out=print):
    """Bytes per cell and per piece of simulate(), from peak memory of fresh processes: the
    full event, the same event on a grid of half the side, and every other block."""
    size = site["size"]
    small = make_site(os.path.join(work, "small"), size // 2)
    half = make_site(os.path.join(work, "half"), size, every=2)
    full = run_python(site, True, 2)
    on_small = run_python(small, True, 2)
    fewer = run_python(half, True, 2)
    # peak = base + per_cell * cells + per_piece * pieces, through the three runs
    runs = ((full, size * size), (on_small, (size // 2) ** 2), (fewer, size * size))
    lhs = np.array([[1.0, cells, run["final_pieces"]] for run, cells in runs])
    rhs = np.array([run["peak_rss_mb"] * 2 ** 20 for run, _cells in runs])
    try:
        base, per_cell, per_piece = np.linalg.solve(lhs, rhs)
    except np.linalg.LinAlgError:
        base = per_cell = per_piece = float("nan")
    base /= 2 ** 20
    fig = {"grid_cells": size * size, "peak_rss_mb": full["peak_rss_mb"],
           "small_grid_cells": (size // 2) ** 2, "small_grid_peak_rss_mb":
           on_small["peak_rss_mb"], "half_blocks_pieces": fewer["final_pieces"],
           "half_blocks_peak_rss_mb": fewer["peak_rss_mb"], "pieces": full["final_pieces"],
           "bytes_per_cell": round(per_cell, 1), "bytes_per_piece": round(per_piece, 1)}
    out("  peak memory of simulate() (rolling on, 2 threads): {:.0f} MB on {:,} cells with "
        "{:,} pieces; {:.0f} MB on {:,} cells ({:,} pieces); {:.0f} MB with {:,} pieces: "
        "{:.0f} bytes per cell and {:.0f} bytes per piece over a base of {:.0f} MB (Python, "
        "numpy, numba and the kernels)".format(
            full["peak_rss_mb"], size * size, full["final_pieces"], on_small["peak_rss_mb"],
            (size // 2) ** 2, on_small["final_pieces"], fewer["peak_rss_mb"],
            fewer["final_pieces"], per_cell, per_piece, base))
    return fig


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, default=1600)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--quick", action="store_true",
                   help="one run per side, rolling on only, no memory scaling")
    p.add_argument("--child", help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.child:
        print(json.dumps(child(json.loads(a.child))))
        return
    if a.quick:
        compare(a.size, 1, ((True, 2), (True, 1)), memory=False)
    else:
        compare(a.size, a.repeats)


if __name__ == "__main__":
    main()
