#!/usr/bin/env python3
"""A regional run through ``qgis_process``, the way users run it: figures, never assertions.

What it measures, on a synthetic region (default 10,000 x 10,000 cells of 2 m, 20 x 20 km,
EPSG:32632):

1. The DEM and a ground-cover raster (1 forest, 2 talus, 3 bare rock) are written strip by
   strip (never the whole grid in memory) as tiled GeoTIFFs from one analytic description of
   the terrain (:class:`Terrain`): rolling hills (sums of sinusoids whose valley floors
   flatten) and escarpments, each a band of one to three cliffs (smooth steps of 30-80 m over
   10-20 m) along a curved line, with a concave talus and runout below; also a few mesas.
   The files are kept in ``--folder`` and made again only when the size, cell or terrain
   changes.
2. ``rockgis:sourceareas`` (SLOPE_THRESHOLD 45, ``--spacing``, ``--n-blocks``): wall time,
   points, source area, peak memory.
3. ``rockgis:simulaterockfall`` with ENGINE 1 (dask, a LocalCluster of one single-threaded
   worker process per core inside qgis_process), TILE_SIZE 1024 (``--tile-size``),
   TILE_MEMORY the algorithm's default (``--tile-memory`` MB), MAX_RUNOUT 500 m, SEED 1,
   fragmentation off (``--fragmentation``: on), every output into the folder. psutil samples
   every 0.25 s the resident memory of qgis_process (the client, which also hosts the dask
   scheduler and the nannies) and of each of its descendant processes (the workers), and
   places the client's samples in the algorithm's phases (its process clock and "Time by
   phase" line). A small regional run on a corner of the DEM first loads (or compiles) the
   workers' kernel cache; it is not counted (``--no-warmup`` skips it).
4. Printed: grid cells, released blocks, final pieces, wall times, blocks per second per core
   (on the wall time and on the "simulation" phase of the algorithm's "Time by phase" line),
   peak memory of the client and of every worker, output file sizes, runouts, the log lines.
5. A map (PNG, default ``<folder>/regional_run.png``, ``--map PATH``): hillshade, reach
   probability, release points.
6. An estimate for 10,000 km2 at 2 m scaled from these figures, with its assumptions.

    /usr/bin/python3 tests/bench/regional.py [--small] [--size 10000] [--cell 2.0]
        [--folder DIR] [--n-blocks N] [--spacing M] [--fragmentation] [--map PATH]
        [--tile-size CELLS] [--tile-memory MB]

``--small`` (2,000 x 2,000 cells, about 50,000 blocks) takes one to two minutes (``make
bench``); the default size (about 1,150,000 blocks) takes 10-30 minutes on 2 cores (4 of
them making the DEM, once) and about 1 GB of disk in the folder (default
``/tmp/rockgis_regional_bench_<size>``). The figures of every run are kept there
(results.json): a later run on another size also prints how time and memory grow with the
grid. The printout starts with the commit of the plugin code that ran (and its files changed
since) and the machine's load average: other work on the machine slows every figure.
"""
import argparse
import json
import math
import os
import shutil
import sqlite3
import subprocess
import tempfile
import threading
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EPSG = 32632
X0, Y0 = 400000.0, 5200000.0
CORES = os.cpu_count() or 1

#: Bump when the terrain changes: the kept DEM is then made again.
TERRAIN_VERSION = 1
#: Rows of a strip of the DEM and ground cover (the whole grid is never in memory): two rows
#: of GDAL's 256 x 256 tiles, flushed to the file after every strip.
STRIP_ROWS = 512
#: Released blocks the default run and --small aim at (points x N_BLOCKS).
TARGET_BLOCKS = 1000000
SMALL_TARGET_BLOCKS = 50000
SAMPLE_S = 0.25
#: Release points sourceareas makes per steep cell at SPACING 10 m on 2 m cells, to choose
#: N_BLOCKS before its run (measured on this terrain; a miss by more than 2x runs it again).
POINTS_PER_STEEP_CELL = 0.024

#: The simulation's raster and vector outputs: key -> file name.
OUTPUTS = (("STOP_POINTS", "stop_points.gpkg"), ("DENSITY_POLYGONS", "density_polygons.gpkg"),
           ("PASSAGE_FREQUENCY", "passage_frequency.tif"),
           ("KINETIC_ENERGY", "kinetic_energy.tif"), ("PASSING_HEIGHT", "passing_height.tif"),
           ("REACH_PROBABILITY", "reach_probability.tif"))


def _register():
    import runpy
    return runpy.run_path(os.path.join(ROOT, "tests", "support", "bootstrap.py"))["register"]()


# --- the terrain ---------------------------------------------------------------------------

class Terrain:
    """Heights (m) and ground-cover classes as analytic functions of (x, y) (m, projected):
    any strip of the grid computed alone joins its neighbours without a seam.

    The layout is drawn once (seeded) for the region ``(x0, y0, side_m)`` with a density of
    features per km that does not depend on the region's size, so a small region is a
    sample of the same kind of country:

    * hills: six plane waves of 4-12 km wavelength and 25-50 m amplitude, summed to s and
      bent as s + 0.35 s^2 / A (A the sum of the amplitudes) so that the valley floors
      flatten (slope factor 0.3 at the bottom of the valleys, 1.7 on the ridges);
    * escarpments (one per 2.5 km of side), alternately running about east-west and about
      north-south, along a meandering line (two sinusoids across the line's frame), with
      one to three tiers 80-140 m apart; each tier a smooth step of H = 30-80 m over
      w = 10-20 m (H/2 (1 + tanh(2 d / w)), d the distance across the line, positive
      uphill) plus a talus apron of 0.35 H over an e-folding length of 20-35 m below the
      cliff (exp(d / L), concave: about 30 degrees at the cliff's foot, a few degrees
      60 m out) and a rounded edge of the same above it;
    * mesas (one per 8 km of side, at least one): the same tiers along a wavy ring of
      400-900 m radius, the plateau inside.

    Ground cover: 3 (bare rock) within 0.75 w of a cliff's middle, 2 (talus) from there to
    2.5 L below it, else 1 (forest)."""

    def __init__(self, x0, y0, side_m, seed=20240):
        rng = np.random.default_rng(seed)
        self.xc, self.yc = x0 + side_m / 2.0, y0 - side_m / 2.0
        side_km = side_m / 1000.0
        self.waves = []
        for _ in range(6):
            length = rng.uniform(4000.0, 12000.0)
            angle = rng.uniform(0.0, math.pi)
            k = 2.0 * math.pi / length
            self.waves.append((rng.uniform(25.0, 50.0), k * math.cos(angle), k * math.sin(angle),
                               rng.uniform(0.0, 2.0 * math.pi)))
        self.amplitude = sum(w[0] for w in self.waves)
        self.lines = []
        n_lines = max(1, int(round(side_km / 2.5)))
        offsets = (np.arange(n_lines) + 0.5) / n_lines - 0.5
        for i in range(n_lines):
            family = (i % 2) * (math.pi / 2.0)     # about east-west, then about north-south
            self.lines.append(dict(
                angle=family + rng.uniform(-0.35, 0.35),
                offset=(offsets[i] + rng.uniform(-0.3, 0.3) / n_lines) * side_m * 0.9,
                sign=rng.choice((-1.0, 1.0)),
                meanders=[(rng.uniform(300.0, 700.0), 2 * math.pi / rng.uniform(4000, 8000),
                           rng.uniform(0, 2 * math.pi)),
                          (rng.uniform(40.0, 100.0), 2 * math.pi / rng.uniform(1200, 2500),
                           rng.uniform(0, 2 * math.pi))],
                tiers=self._tiers(rng)))
        self.mesas = []
        for _ in range(max(1, int(round(side_km / 8.0)))):
            self.mesas.append(dict(
                x=self.xc + rng.uniform(-0.35, 0.35) * side_m,
                y=self.yc + rng.uniform(-0.35, 0.35) * side_m,
                radius=rng.uniform(400.0, 900.0),
                lobes=[(0.12, 3, rng.uniform(0, 2 * math.pi)),
                       (0.06, 5, rng.uniform(0, 2 * math.pi))],
                tiers=self._tiers(rng, most=2)))

    @staticmethod
    def _tiers(rng, most=3):
        tiers = []
        gap = 0.0
        for _ in range(int(rng.integers(1, most + 1))):
            height = rng.uniform(30.0, 80.0)
            tiers.append(dict(at=gap, height=height, width=rng.uniform(10.0, 20.0),
                              talus=0.35 * height, talus_length=rng.uniform(20.0, 35.0)))
            gap += rng.uniform(80.0, 140.0)
        return tiers

    def _line_distance(self, line, x, y):
        """Signed distance (m) across a meandering line, positive on its uphill side."""
        ca, sa = math.cos(line["angle"]), math.sin(line["angle"])
        dx, dy = x - self.xc, y - self.yc
        u = dx * ca + dy * sa
        v = -dx * sa + dy * ca
        centre = np.full_like(u, line["offset"])
        slope = np.zeros_like(u)
        for amp, k, phase in line["meanders"]:
            centre += amp * np.sin(k * u + phase)
            slope += amp * k * np.cos(k * u + phase)
        return line["sign"] * (v - centre) / np.sqrt(1.0 + slope * slope)

    @staticmethod
    def _mesa_distance(mesa, x, y):
        """Signed distance (m) to a wavy ring, positive inside (the plateau)."""
        dx, dy = x - mesa["x"], y - mesa["y"]
        r = np.hypot(dx, dy)
        phi = np.arctan2(dy, dx)
        radius = np.full_like(r, mesa["radius"])
        for share, lobes, phase in mesa["lobes"]:
            radius += share * mesa["radius"] * np.sin(lobes * phi + phase)
        return radius - r

    def _features(self, x, y):
        for line in self.lines:
            yield line["tiers"], self._line_distance(line, x, y)
        for mesa in self.mesas:
            yield mesa["tiers"], self._mesa_distance(mesa, x, y)

    def sample(self, x, y):
        """(heights in m as float64, ground-cover classes as uint8) at (x, y), arrays that
        broadcast; each feature's distance is computed once for both."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=np.float64),
                                   np.asarray(y, dtype=np.float64))
        s = np.zeros(x.shape)
        for amp, kx, ky, phase in self.waves:
            s += amp * np.sin(kx * (x - self.xc) + ky * (y - self.yc) + phase)
        z = 600.0 + s + 0.35 * s * s / self.amplitude
        classes = np.ones(x.shape, dtype=np.uint8)
        for tiers, dist in self._features(x, y):
            for tier in tiers:
                d = dist - tier["at"]
                z += 0.5 * tier["height"] * (1.0 + np.tanh(2.0 * d / tier["width"]))
                # the apron: exp(d / L) below the cliff, 2 - exp(-d / L) above (smooth)
                e = np.exp(-np.abs(d) / tier["talus_length"])
                z += tier["talus"] * (1.0 + np.sign(d) * (1.0 - e))
                edge = 0.75 * tier["width"]
                classes[(d <= -edge) & (d > -edge - 2.5 * tier["talus_length"])
                        & (classes < 2)] = 2
                classes[np.abs(d) < edge] = 3
        return z, classes

    def describe(self):
        tiers = [t for line in self.lines for t in line["tiers"]]
        mesa_tiers = [t for m in self.mesas for t in m["tiers"]]
        return ("{} escarpments ({} cliff tiers) and {} mesa(s) ({} tiers), cliffs {:.0f}-{:.0f}"
                " m high over {:.0f}-{:.0f} m, hills of {} waves (sum of amplitudes {:.0f} m)"
                .format(len(self.lines), len(tiers), len(self.mesas), len(mesa_tiers),
                        min(t["height"] for t in tiers + mesa_tiers),
                        max(t["height"] for t in tiers + mesa_tiers),
                        min(t["width"] for t in tiers + mesa_tiers),
                        max(t["width"] for t in tiers + mesa_tiers),
                        len(self.waves), self.amplitude))


def _create(path, size, cell, dtype, options):
    from osgeo import gdal, osr

    ds = gdal.GetDriverByName("GTiff").Create(path, size, size, 1, dtype, options)
    ds.SetGeoTransform((X0, cell, 0.0, Y0, 0.0, -cell))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(EPSG)
    ds.SetProjection(srs.ExportToWkt())
    return ds


def make_region(folder, size, cell, out=print):
    """Write dem.tif and coverage.tif (and terrain.json) into ``folder`` strip by strip,
    unless the kept ones were made for the same size, cell and terrain; the terrain.json."""
    from osgeo import gdal

    meta_path = os.path.join(folder, "terrain.json")
    want = {"version": TERRAIN_VERSION, "size": size, "cell": cell, "x0": X0, "y0": Y0,
            "epsg": EPSG}
    dem_path = os.path.join(folder, "dem.tif")
    cover_path = os.path.join(folder, "coverage.tif")
    if os.path.exists(meta_path) and os.path.exists(dem_path) and os.path.exists(cover_path):
        with open(meta_path, encoding="utf-8") as handle:
            meta = json.load(handle)
        if all(meta.get(k) == v for k, v in want.items()):
            out("DEM and ground cover kept from an earlier run in {} (made in {:.0f} s)".format(
                folder, meta["generation_s"]))
            return meta
    os.makedirs(folder, exist_ok=True)
    for path in (meta_path, dem_path, cover_path):
        if os.path.exists(path):
            os.remove(path)
    terrain = Terrain(X0, Y0, size * cell)
    out("Making the DEM and ground cover ({0:,} x {0:,} cells of {1:g} m, {2:.1f} million cells) "
        "in strips of {3} rows: {4}".format(size, cell, size * size / 1e6, STRIP_ROWS,
                                            terrain.describe()))
    t0 = time.perf_counter()
    tiles = ["TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256", "COMPRESS=DEFLATE"]
    dem = _create(dem_path, size, cell, gdal.GDT_Float32, tiles + ["BIGTIFF=YES"])
    cover = _create(cover_path, size, cell, gdal.GDT_Byte, tiles + ["BIGTIFF=IF_SAFER"])
    dem_band, cover_band = dem.GetRasterBand(1), cover.GetRasterBand(1)
    # one cell more on every side: the slope check's central differences at the strip's edges
    x = X0 + (np.arange(-1, size + 1) + 0.5) * cell
    steep = 0
    counts = np.zeros(4, dtype=np.int64)
    z_min, z_max = np.inf, -np.inf
    for r0 in range(0, size, STRIP_ROWS):
        rows = min(STRIP_ROWS, size - r0)
        y = Y0 - (np.arange(r0 - 1, r0 + rows + 1) + 0.5) * cell
        z, classes = terrain.sample(x[None, :], y[:, None])
        gy, gx = np.gradient(z, cell)
        inner = (slice(1, -1), slice(1, -1))
        steep += int((np.hypot(gx[inner], gy[inner]) > 1.0).sum())   # tan 45 deg = 1
        counts += np.bincount(classes[inner].ravel(), minlength=4)[:4]
        z_min, z_max = min(z_min, float(z[inner].min())), max(z_max, float(z[inner].max()))
        dem_band.WriteArray(z[inner].astype(np.float32), 0, r0)
        cover_band.WriteArray(classes[inner], 0, r0)
        dem.FlushCache()     # whole tiles: nothing of the strip waits in GDAL's cache
        cover.FlushCache()
    dem = cover = dem_band = cover_band = None   # closes (and flushes) both files
    cells = size * size
    meta = dict(want, generation_s=round(time.perf_counter() - t0, 1),
                steep_share=steep / cells, z_min=z_min, z_max=z_max,
                class_shares={str(c): int(counts[c]) / cells for c in (1, 2, 3)},
                terrain=terrain.describe())
    with open(meta_path, "w", encoding="utf-8") as handle:
        json.dump(meta, handle, indent=1)
    out("  made in {:.0f} s".format(meta["generation_s"]))
    return meta


# --- qgis_process, sampled -------------------------------------------------------------------

def _label(cmdline):
    text = " ".join(cmdline)
    if "resource_tracker" in text:
        return "multiprocessing resource tracker"
    if "spawn_main" in text or "distributed" in text:
        return "dask worker"
    return os.path.basename(cmdline[0]) if cmdline else "?"


class MemorySampler(threading.Thread):
    """Every SAMPLE_S seconds: the resident memory of a process (the client) and of each of
    its descendants; the peak of each, of the client and of all together."""

    def __init__(self, pid):
        super().__init__(daemon=True)
        import psutil

        self.psutil = psutil
        self.root = psutil.Process(pid)
        self.done = threading.Event()
        self.client_peak = 0
        self.total_peak = 0
        self.children = {}   # pid -> [label, peak rss, first seen (s), cmdline]
        self.t0 = time.time()
        self.series = []     # (time.time(), client rss)

    def sample(self):
        ps = self.psutil
        try:
            total = rss = self.root.memory_info().rss
            kids = self.root.children(recursive=True)
        except (ps.NoSuchProcess, ps.AccessDenied):
            return
        self.client_peak = max(self.client_peak, rss)
        self.series.append((time.time(), rss))
        for kid in kids:
            try:
                kid_rss = kid.memory_info().rss
                if kid.pid not in self.children:
                    cmd = kid.cmdline()
                    self.children[kid.pid] = [_label(cmd), 0, time.time() - self.t0,
                                              " ".join(cmd)[:160]]
            except (ps.NoSuchProcess, ps.AccessDenied):
                continue
            entry = self.children[kid.pid]
            entry[1] = max(entry[1], kid_rss)
            total += kid_rss
        self.total_peak = max(self.total_peak, total)

    def run(self):
        while not self.done.is_set():
            self.sample()
            self.done.wait(SAMPLE_S)

    def stop(self):
        self.done.set()
        self.join()

    def workers(self):
        """[(pid, peak bytes, first seen in s after the start)] of the dask workers, in the
        order they were seen."""
        return [(pid, e[1], e[2]) for pid, e in sorted(self.children.items(),
                                                       key=lambda i: i[1][2])
                if e[0] == "dask worker"]

    def others(self):
        return [(pid, e[0], e[1]) for pid, e in self.children.items() if e[0] != "dask worker"]


class Harness:
    """qgis_process.bin in the private environment of the tests' runner (QgisProcess), the
    plugin linked in the clone's fixed folder (the kernel cache is found again)."""

    def __init__(self, folder):
        _register()
        from rockgis_dev.qgis_process_runner import QgisProcess, stable_plugins_dir

        work = os.path.join(folder, "qgis_process")
        shutil.rmtree(work, ignore_errors=True)   # a fresh profile: "plugins enable" again
        self.qp = QgisProcess(work, plugin_source=ROOT,
                              plugins_dir=stable_plugins_dir(ROOT, os.path.join(work, "p")))
        self.qp.enable()
        self.logs = os.path.join(folder, "logs")
        os.makedirs(self.logs, exist_ok=True)

    def run(self, alg, tag, **params):
        """Run rockgis:<alg> sampling memory: dict with doc (the JSON), info (log lines),
        wall_s, t0, t1, sampler. Raises RuntimeError naming the command on failure."""
        from rockgis.rockgis_plugin.phase_times import CLOCK_ENV
        from rockgis_dev.qgis_process_runner import QGIS_PROCESS, parameter_args, parse_json

        args = [QGIS_PROCESS, "--json", "run", "rockgis:" + alg, "--"] + parameter_args(params)
        env = dict(self.qp.env, **{CLOCK_ENV: "1"})
        so_path = os.path.join(self.logs, tag + ".stdout")
        se_path = os.path.join(self.logs, tag + ".stderr")
        with open(so_path, "w") as so, open(se_path, "w") as se:
            t0 = time.time()
            proc = subprocess.Popen(args, env=env, cwd=self.qp.workdir, stdout=so, stderr=se)
            sampler = MemorySampler(proc.pid)
            sampler.start()
            proc.wait()
            t1 = time.time()
            sampler.stop()
        with open(so_path) as so, open(se_path) as se:
            stdout, stderr = so.read(), se.read()
        if proc.returncode != 0:
            raise RuntimeError("qgis_process failed (exit {}): {}\n--- stdout (end) ---\n{}\n"
                               "--- stderr (end) ---\n{}".format(
                                   proc.returncode, " ".join(args), stdout[-4000:],
                                   stderr[-4000:]))
        doc = parse_json(stdout)
        info = doc.get("log", {}).get("info", [])
        if isinstance(info, str):
            info = info.splitlines()
        return {"doc": doc, "results": doc.get("results", {}), "info": info,
                "wall_s": t1 - t0, "t0": t0, "t1": t1, "sampler": sampler,
                "command": " ".join(args)}


def client_peaks_by_phase(run):
    """[(phase, peak client bytes)] of a run: the samples placed in the algorithm's phases
    by its process clock ("algorithm start") and its "Time by phase" line, in order."""
    from rockgis.rockgis_plugin import phase_times as pt

    clock = [line for line in run["info"] if line.startswith(pt.CLOCK_PREFIX)]
    phase = [line for line in run["info"] if line.startswith(pt.PREFIX)]
    if not clock or not phase:
        return []
    marks = pt.parse_clock_line(clock[0])
    start = marks.get("algorithm start")
    if start is None:
        return []
    bounds = [("start-up", run["t0"])]
    at = start
    for name, seconds in pt.parse_text(phase[0])[0].items():
        bounds.append((name, at))
        at += seconds
    bounds.append(("end of the algorithm, exit", at))
    peaks = []
    for k, (name, begin) in enumerate(bounds):
        end = bounds[k + 1][1] if k + 1 < len(bounds) else float("inf")
        inside = [rss for t, rss in run["sampler"].series if begin <= t < end]
        peaks.append((name, max(inside) if inside else None))
    return peaks


def _mb(n_bytes):
    return n_bytes / 2.0 ** 20


def _file_size(path):
    """Bytes of a file, or of a GeoPackage with its -wal/-shm side files."""
    total = 0
    for p in (path, path + "-wal", path + "-shm"):
        if os.path.exists(p):
            total += os.path.getsize(p)
    return total


def _remove(path):
    for p in (path, path + "-wal", path + "-shm", path + ".aux.xml"):
        if os.path.exists(p):
            os.remove(p)


def source_areas(h, folder, dem, spacing, n_blocks, tag="sourceareas"):
    path = os.path.join(folder, "release_points.gpkg")
    _remove(path)
    return h.run("sourceareas", tag, DEM=dem, SLOPE_THRESHOLD=45.0, SPACING=spacing,
                 N_BLOCKS=n_blocks, OUTPUT=path), path


def usable_points(sources, dem, folder):
    """(path, points kept, points left out): the release points simulaterockfall accepts.

    rockgis:sourceareas made points at the centres of steep cells of the DEM's last column
    and row too (before 5e99d7b), and a regional simulaterockfall refuses those (its
    check_points wants the cells east and south of a point on the DEM): such points are
    left out here, with a line in the printout."""
    from osgeo import gdal, ogr

    ds = gdal.Open(dem)
    gt, width, height = ds.GetGeoTransform(), ds.RasterXSize, ds.RasterYSize
    # the rule of regional_io.check_points: floor((x - x0) / cell - 0.5) in [0, width - 2]
    x_lo, x_hi = gt[0] + 0.5 * gt[1], gt[0] + (width - 0.5) * gt[1]
    y_hi, y_lo = gt[3] + 0.5 * gt[5], gt[3] + (height - 0.5) * gt[5]
    src = ogr.Open(sources)
    layer = src.GetLayer(0)
    total = layer.GetFeatureCount()
    name, geom = layer.GetName(), layer.GetGeometryColumn()
    layer = src = None
    where = ("ST_MinX({0}) >= {1!r} AND ST_MinX({0}) < {2!r} AND ST_MinY({0}) > {3!r} AND "
             "ST_MinY({0}) <= {4!r}".format(geom, x_lo, x_hi, y_lo, y_hi))
    path = os.path.join(folder, "release_points_on_dem.gpkg")
    _remove(path)
    gdal.VectorTranslate(path, sources, format="GPKG", where=where, layers=[name])
    out_ds = ogr.Open(path)   # kept while its layer is used
    kept = out_ds.GetLayer(0).GetFeatureCount()
    out_ds = None
    return path, kept, total - kept


def simulation_params(folder, dem, cover, sources, fragmentation, out_folder, tile=1024,
                      tile_memory=None):
    os.makedirs(out_folder, exist_ok=True)
    params = dict(DEM=dem, COVERAGE=cover, SOURCES=sources, ENGINE=1, TILE_SIZE=tile,
                  MAX_RUNOUT=500.0, FRAGMENTATION=fragmentation, SEED=1,
                  WORK_FOLDER=folder)
    if tile_memory is not None:
        params["TILE_MEMORY"] = tile_memory
    for key, name in OUTPUTS:
        params[key] = os.path.join(out_folder, name)
        _remove(params[key])
    return params


def warm_up(h, folder, dem, cover, sources, fragmentation, out=print):
    """A small regional run on a 400 x 400 corner of the DEM around the first release
    points: the workers load (or compile) the kernel's cache. Its wall time."""
    from osgeo import gdal, ogr

    warm = os.path.join(folder, "warmup")
    shutil.rmtree(warm, ignore_errors=True)
    os.makedirs(warm)
    ds = gdal.Open(dem)
    gt, size = ds.GetGeoTransform(), ds.RasterXSize
    src = ogr.Open(sources)
    layer = src.GetLayer(0)
    feature = layer.GetNextFeature()   # kept: its geometry belongs to it
    first = feature.GetGeometryRef()
    n = min(400, size)
    col = int(min(max((first.GetX() - gt[0]) / gt[1] - n / 2, 0), size - n))
    row = int(min(max((gt[3] - first.GetY()) / -gt[5] - n / 2, 0), size - n))
    win = [col, row, n, n]
    small_dem = os.path.join(warm, "dem.tif")
    small_cover = os.path.join(warm, "coverage.tif")
    gdal.Translate(small_dem, ds, srcWin=win, creationOptions=["TILED=YES"])
    gdal.Translate(small_cover, gdal.Open(cover), srcWin=win, creationOptions=["TILED=YES"])
    x0, y0 = gt[0] + (col + 5) * gt[1], gt[3] + (row + 5) * gt[5]
    x1, y1 = gt[0] + (col + n - 5) * gt[1], gt[3] + (row + n - 5) * gt[5]
    first = feature = layer = src = None
    points = os.path.join(warm, "points.gpkg")
    gdal.VectorTranslate(points, sources, format="GPKG", spatFilter=[x0, y1, x1, y0],
                         options=["-limit", "20"])
    params = simulation_params(warm, small_dem, small_cover, points, fragmentation,
                               os.path.join(warm, "out"))
    run = h.run("simulaterockfall", "warmup", **params)
    shutil.rmtree(warm, ignore_errors=True)
    out("Warm-up (not counted): a regional run on a {0} x {0} corner of the DEM, {1} released "
        "blocks, {2:.1f} s (the workers load or compile the kernel's cache)".format(
            n, run["results"].get("RELEASED_BLOCKS"), run["wall_s"]))
    return run["wall_s"]


def runouts(gpkg):
    """(runout percentiles 50/90/99/max in m of the stopped pieces, {status: count}) read
    from the stop-point GeoPackage with sqlite3."""
    con = sqlite3.connect(gpkg)
    try:
        table = con.execute("SELECT table_name FROM gpkg_contents WHERE data_type = 'features'"
                            ).fetchone()[0]
        status = dict(con.execute('SELECT status, COUNT(*) FROM "{}" GROUP BY status'
                                  .format(table)).fetchall())
        values = np.array([r[0] for r in con.execute(
            'SELECT runout_m FROM "{}" WHERE status = ?'.format(table),
            ("stopped",))], dtype=np.float64)
    finally:
        con.close()
    if values.size == 0:
        return None, status
    return np.percentile(values, [50, 90, 99, 100]), status


# --- the map ---------------------------------------------------------------------------------

def draw_map(path, dem, reach, sources, title, width_px=2000):
    """Hillshade of a downsampled DEM, the reach probability (the largest value under each
    map cell, log scale) and the release points, axes in km (UTM 32N); PNG under ~500 kB."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from osgeo import gdal, ogr

    src = gdal.Open(dem)
    size = src.RasterXSize
    width = min(width_px, size)
    height = int(round(width * src.RasterYSize / float(size)))
    small = gdal.Translate("", src, format="MEM", width=width, height=height,
                           resampleAlg="average")
    shade = gdal.DEMProcessing("", small, "hillshade", format="MEM", computeEdges=True,
                               azimuth=315, altitude=45, zFactor=1.5)
    hill = shade.GetRasterBand(1).ReadAsArray().astype(np.float32)
    gt = small.GetGeoTransform()
    extent = [gt[0] / 1e3, (gt[0] + width * gt[1]) / 1e3, (gt[3] + height * gt[5]) / 1e3,
              gt[3] / 1e3]
    warped = gdal.Warp("", reach, format="MEM", width=width, height=height,
                       outputBounds=(gt[0], gt[3] + height * gt[5], gt[0] + width * gt[1],
                                     gt[3]), resampleAlg="max")
    band = warped.GetRasterBand(1)
    prob = band.ReadAsArray().astype(np.float64)
    nodata = band.GetNoDataValue()
    bad = ~np.isfinite(prob) | (prob <= 0)
    if nodata is not None:
        bad |= prob == nodata
    prob = np.ma.masked_array(prob, bad)
    vec = ogr.Open(sources)   # kept while its layer is read: OGR frees layers with it
    xy = np.array([(f.GetGeometryRef().GetX(), f.GetGeometryRef().GetY())
                   for f in vec.GetLayer(0)])
    vec = None
    if len(xy) > 20000:   # enough to show where they are; keeps the file small
        xy = xy[np.random.default_rng(1).choice(len(xy), 20000, replace=False)]
    fig, ax = plt.subplots(figsize=(8.6, 8.0), dpi=110)
    ax.imshow(hill, cmap="gray", extent=extent, interpolation="antialiased", vmin=0, vmax=255)
    if prob.count():
        lo = max(float(prob.min()), 1e-9)
        hi = max(float(prob.max()), lo * 10.0)
        im = ax.imshow(prob, cmap="inferno_r", norm=LogNorm(lo, hi), extent=extent,
                       interpolation="nearest", alpha=0.75)
        cb = fig.colorbar(im, ax=ax, shrink=0.75, pad=0.02)
        cb.set_label("reach probability (share of all released blocks; max per map cell)")
    ax.plot(xy[:, 0] / 1e3, xy[:, 1] / 1e3, "o", ms=0.6, mew=0, color="#00b4ff",
            label="release points" + (" (a sample of 20,000)" if len(xy) == 20000 else ""))
    ax.set_xlabel("easting (km, UTM 32N)")
    ax.set_ylabel("northing (km, UTM 32N)")
    ax.ticklabel_format(useOffset=False, style="plain")
    ax.legend(loc="lower left", markerscale=8, fontsize=8, framealpha=0.8)
    ax.set_title(title, fontsize=8.5)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    if os.path.getsize(path) > 450 * 1024:   # to 256 colours: a third of the size or less
        from PIL import Image
        with Image.open(path) as img:
            img.convert("RGB").quantize(colors=256).save(path, optimize=True)
    return path


# --- the figures -----------------------------------------------------------------------------

def _linear(fig, other, key, cells):
    """(value at ``cells``, per cell) of ``key`` on the line through two runs' figures."""
    per_cell = (fig[key] - other[key]) / float(fig["cells"] - other["cells"])
    return fig[key] + per_cell * (cells - fig["cells"]), per_cell


def estimate(fig, out=print, others=()):
    """Scale the measured figures to 10,000 km2 at the same cell size; print them.
    ``others``: the figures of runs of this bench on other grid sizes (same cell size), for
    the growth of time and memory with the grid (base + per cell) instead of a ratio."""
    area_km2 = fig["area_km2"]
    scale = 10000.0 / area_km2
    cells = 1e10 / fig["cell"] ** 2
    blocks = fig["released"] * scale
    out("Estimate for 10,000 km2 at {:g} m ({:.2g} cells), from this run's figures:".format(
        fig["cell"], cells))
    out("  assumptions: the same share of source cells ({:.2f} % of the area steeper than "
        "45 deg) and the same release density (SPACING {:g} m, {} blocks per point: {:,.0f} "
        "released blocks per km2), so {:.3g} released blocks; runouts like these (MAX_RUNOUT "
        "500 m); throughput per core as measured here, scaling linearly with cores (dask "
        "workers of one thread); I/O (rasters, stop points) growing with the region as here"
        .format(100.0 * fig["source_area_m2"] / (area_km2 * 1e6), fig["spacing"],
                fig["n_blocks"], fig["released"] / area_km2, blocks))
    for basis, rate in (("wall time of the whole qgis_process run", fig["bps_core_wall"]),
                        ("simulation phase", fig["bps_core_sim"])):
        if not rate:
            continue
        core_h = blocks / rate / 3600.0
        out("  on the {} ({:,.0f} blocks/s per core): {:,.1f} core-hours; {:,.1f} h on 2 "
            "cores, {:,.1f} h on 16, {:,.2f} h on 64".format(
                basis, rate, core_h, core_h / 2, core_h / 16, core_h / 64))
    other = max((o for o in others if o["cells"] != fig["cells"] and o["cell"] == fig["cell"]),
                key=lambda o: abs(o["cells"] - fig["cells"]), default=None)
    if other is None:
        sa_s = fig["sourceareas_s"] * scale
        how = "in proportion to the cells (one grid size measured)"
    else:
        sa_s = _linear(fig, other, "sourceareas_s", cells)[0]
        how = "on the line through this run and the one of {:,} cells".format(other["cells"])
    # sourceareas holds a strip of the DEM (STRIP_CELLS) and GDAL's cache (capped), and per
    # thinning block with a source cell its candidate: this run's peak plus the candidates
    sa_peak = fig["sourceareas_peak"] + (fig["points"] * scale - fig["points"]) \
        * SOURCEAREAS_BYTES_PER_POINT
    out("  sourceareas: {:,.0f} s ({:.0f} min), {}; a peak memory of {:.1f} GB (a strip of "
        "the DEM and GDAL's capped cache, as here, plus {} bytes per further release point "
        "for the candidates of the thinning): {}".format(
            sa_s, sa_s / 60.0, how, sa_peak / 2 ** 30, SOURCEAREAS_BYTES_PER_POINT,
            "within this machine's 24 GB" if sa_peak < 20 * 2 ** 30
            else "more than this machine's 24 GB: split the region"))
    # the client holds the open tiles within TILE_MEMORY, nothing per released block, and
    # per release point its record and its range in the task plan
    points_there = fig["points"] * scale
    client = fig["client_peak"] + (points_there - fig["points"]) * CLIENT_BYTES_PER_POINT
    out("  simulaterockfall's client peak: {:.1f} GB, this run's {:.0f} MB (its open tiles "
        "held within TILE_MEMORY, {:.0f} MB at most here; nothing held per released block) "
        "plus {} bytes per further release point ({:.3g} points): {}".format(
            client / 2 ** 30, _mb(fig["client_peak"]), fig.get("tile_peak_mb") or 0,
            CLIENT_BYTES_PER_POINT, points_there,
            "within this machine's 24 GB" if client < 20 * 2 ** 30
            else "more than this machine's 24 GB: split the region"))
    out("  outputs: {:.1f} GB of files ({:.1f} GB of stop points for {:.3g} pieces)".format(
        fig["output_bytes"] * scale / 2 ** 30, fig["stop_bytes"] * scale / 2 ** 30,
        fig["final"] * scale))
    out("  memory: client peak {:.0f} MB and worker peak {:.0f} MB here; the workers' "
        "windows do not grow with the region, the release points do ({:,.0f} points x "
        "{:.0f}: {:.3g} points)".format(
            _mb(fig["client_peak"]), _mb(max(fig["worker_peaks"] or [0])), fig["points"],
            scale, fig["points"] * scale))


#: What the client of a regional run holds per release point (bytes): the point's record
#: (rockfall.releases.PointReleases, 10 numbers) and its range in the task plan (3), with
#: numpy's and the plan's overhead rounded up.
CLIENT_BYTES_PER_POINT = 150

#: What rockgis:sourceareas holds per release point it makes (bytes): the candidates of the
#: thinning blocks (row, col, slope: 24 bytes each, a few per point kept) and the point.
SOURCEAREAS_BYTES_PER_POINT = 150


def _tile_peak_mb(info):
    """The open tiles' peak (MB) from the run's "Open tiles:" log line, or None."""
    for line in info:
        if line.startswith("Open tiles: at most "):
            return float(line.split("at most ")[1].split(" MB")[0])
    return None


def _phase(info, name):
    from kernel import qgis_process_profile  # tests/bench/kernel.py, beside this file

    return qgis_process_profile(info, 0.0, 0.0)["phases"].get(name)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, default=None,
                   help="cells per side (default 10000; 2000 with --small)")
    p.add_argument("--cell", type=float, default=2.0, help="cell size (m), default 2")
    p.add_argument("--folder", default=None,
                   help="where the DEM, the inputs and the outputs go (kept between runs; "
                        "default /tmp/rockgis_regional_bench_<size>)")
    p.add_argument("--n-blocks", type=int, default=None,
                   help="blocks per release point (default: enough for 1,000,000 blocks, "
                        "50,000 with --small)")
    p.add_argument("--spacing", type=float, default=10.0,
                   help="SPACING of sourceareas (m), default 10")
    p.add_argument("--fragmentation", action="store_true", help="FRAGMENTATION on")
    p.add_argument("--tile-size", type=int, default=1024,
                   help="TILE_SIZE of the regional run (cells), default 1024")
    p.add_argument("--tile-memory", type=int, default=None,
                   help="TILE_MEMORY of the regional run (MB), default the algorithm's")
    p.add_argument("--small", action="store_true",
                   help="2,000 x 2,000 cells and about 50,000 blocks (make bench)")
    p.add_argument("--map", default=None,
                   help="PNG of the map (default <folder>/regional_run.png)")
    p.add_argument("--no-warmup", action="store_true",
                   help="skip the small run that loads the workers' kernel cache first")
    a = p.parse_args()
    size = a.size or (2000 if a.small else 10000)
    target = SMALL_TARGET_BLOCKS if a.small else TARGET_BLOCKS
    folder = os.path.abspath(a.folder or os.path.join(
        tempfile.gettempdir(), "rockgis_regional_bench_{}".format(size)))
    out = _printer()
    cells = size * size
    area_km2 = cells * a.cell ** 2 / 1e6
    out("RockGIS regional benchmark: {0:,} x {0:,} = {1:,} cells of {2:g} m ({3:.0f} km2, "
        "EPSG:{4}), {5} cores; folder {6}".format(
            size, cells, a.cell, area_km2, EPSG, CORES, folder))
    out("  code: " + _provenance())
    out("  load average of the machine (1, 5, 15 min) at the start: {:.2f}, {:.2f}, {:.2f} "
        "(other work on it slows every figure below)".format(*os.getloadavg()))
    meta = make_region(folder, size, a.cell, out)
    shares = meta["class_shares"]
    out("  terrain: {}; heights {:.0f}-{:.0f} m; cells steeper than 45 deg: {:.2f} % (central "
        "differences); ground cover: forest {:.1f} %, talus {:.1f} %, bare rock {:.1f} %".format(
            meta["terrain"], meta["z_min"], meta["z_max"], 100 * meta["steep_share"],
            100 * shares["1"], 100 * shares["2"], 100 * shares["3"]))
    dem = os.path.join(folder, "dem.tif")
    cover = os.path.join(folder, "coverage.tif")
    h = Harness(folder)

    # 2. source areas
    steep_cells = meta["steep_share"] * cells
    guess = max(1.0, steep_cells * POINTS_PER_STEEP_CELL * (10.0 / a.spacing) ** 2
                * (a.cell / 2.0) ** 2)
    n_blocks = a.n_blocks or max(1, int(math.ceil(target / guess)))
    sa, sources = source_areas(h, folder, dem, a.spacing, n_blocks)
    points = int(sa["results"]["N_POINTS"])
    if a.n_blocks is None and not target <= points * n_blocks <= 2 * target:
        better = max(1, int(math.ceil(target / float(points))))
        out("sourceareas: {:,} points x {} blocks = {:,} blocks, not {:,} to {:,}: run again "
            "with N_BLOCKS {} (the first run took {:.1f} s)".format(
                points, n_blocks, points * n_blocks, target, 2 * target, better,
                sa["wall_s"]))
        n_blocks = better
        sa, sources = source_areas(h, folder, dem, a.spacing, n_blocks, "sourceareas2")
        points = int(sa["results"]["N_POINTS"])
    source_m2 = float(sa["results"]["SOURCE_AREA_M2"])
    out("sourceareas (SLOPE_THRESHOLD 45, SPACING {:g} m, N_BLOCKS {}): {:.1f} s, {:,} points, "
        "source area {:,.0f} m2 ({:.2f} % of the region), peak memory {:.0f} MB".format(
            a.spacing, n_blocks, sa["wall_s"], points, source_m2,
            100 * source_m2 / (area_km2 * 1e6), _mb(sa["sampler"].client_peak)))
    for line in sa["info"]:
        if line.startswith("Source areas:"):
            out("  log: " + line)
    sources, kept, dropped = usable_points(sources, dem, folder)
    if dropped:
        out("  PLUGIN ISSUE: {:,} of the {:,} points lie at cell centres of the DEM's last "
            "column or row, which simulaterockfall refuses ('SOURCES: release point(s) ... lie"
            " outside the DEM or on its nodata cells'); left out, {:,} points released".format(
                dropped, points, kept))
    points = kept

    # 3. the simulation
    if not a.no_warmup:
        warm_up(h, folder, dem, cover, sources, a.fragmentation, out)
    params = simulation_params(folder, dem, cover, sources, a.fragmentation,
                               os.path.join(folder, "outputs"), a.tile_size, a.tile_memory)
    out("simulaterockfall: ENGINE 1 (dask, LocalCluster), TILE_SIZE {}, TILE_MEMORY {}, "
        "MAX_RUNOUT 500 m, FRAGMENTATION {}, SEED 1 ... (memory sampled every {:g} s)".format(
            a.tile_size, "default" if a.tile_memory is None else "{} MB".format(a.tile_memory),
            "on" if a.fragmentation else "off", SAMPLE_S))
    sim = h.run("simulaterockfall", "simulaterockfall", **params)
    out("  load average after it: {:.2f}, {:.2f}, {:.2f}".format(*os.getloadavg()))
    res = sim["results"]
    released, final = int(res["RELEASED_BLOCKS"]), int(res["FINAL_BLOCKS"])
    sim_s = _phase(sim["info"], "simulation")
    from kernel import qgis_process_profile
    profile = qgis_process_profile(sim["info"], sim["t0"], sim["t1"])
    smp = sim["sampler"]
    workers = smp.workers()
    bps_wall = released / sim["wall_s"] / CORES
    bps_sim = released / sim_s / CORES if sim_s else None
    out("  {:,} released blocks, {:,} final pieces, {:.1f} s wall time (the algorithm: {} s; its"
        " simulation phase: {} s)".format(
            released, final, sim["wall_s"], profile["algorithm_s"],
            "{:.1f}".format(sim_s) if sim_s else "n/a"))
    out("  blocks per second per core: {:,.0f} on the wall time, {} on the simulation phase "
        "({} cores)".format(bps_wall, "{:,.0f}".format(bps_sim) if bps_sim else "n/a", CORES))
    out("  peak resident memory (psutil every {:g} s): client (qgis_process: QGIS, the "
        "algorithm, the dask scheduler and nannies) {:.0f} MB; {}; all processes together "
        "{:.0f} MB".format(SAMPLE_S, _mb(smp.client_peak), "; ".join(
            "worker {} (pid {}, from {:.0f} s) {:.0f} MB".format(i + 1, pid, seen, _mb(peak))
            for i, (pid, peak, seen) in enumerate(workers)) or "no worker process seen",
            _mb(smp.total_peak)))
    for pid, label, peak in smp.others():
        out("    other descendant: {} (pid {}) {:.0f} MB".format(label, pid, _mb(peak)))
    by_phase = client_peaks_by_phase(sim)
    if by_phase:
        out("  client peak by phase: " + "; ".join(
            "{} {}".format(name, "{:.0f} MB".format(_mb(peak)) if peak else "-")
            for name, peak in by_phase))
    sizes = {key: _file_size(params[key]) for key, _name in OUTPUTS}
    out("  outputs: " + ", ".join("{} {:.1f} MB".format(os.path.basename(params[k]), _mb(v))
                                  for k, v in sizes.items()))
    pct, status = runouts(params["STOP_POINTS"])
    out("  pieces by status: {}; runout of the stopped ones (m): median {:.0f}, 90 % {:.0f}, "
        "99 % {:.0f}, largest {:.0f}".format(
            ", ".join("{} {:,}".format(k, v) for k, v in sorted(status.items())),
            *(pct if pct is not None else [float("nan")] * 4)))
    out("  log lines of the run:")
    keep = ("Regional run:", "Dask:", "Run 1/1", "Open tiles:", "Time by phase:", "Done in")
    for line in sim["info"]:
        if line.startswith(keep):
            out("    " + line)
    for key, lines in sim["doc"].get("log", {}).items():
        if key != "info" and lines:
            for line in (lines.splitlines() if isinstance(lines, str) else lines):
                out("    [{}] {}".format(key, line))
    out("  where the wall time went: " + profile["profile_text"])

    # 5. the map
    title = ("RockGIS regional run: {:,.0f} M cells ({:.0f} x {:.0f} km, {:g} m), {:,} blocks "
             "from {:,} points, {:,} pieces\nsourceareas {:.0f} s, simulaterockfall {:.0f} s on "
             "{} cores ({:,.0f} blocks/s per core), peak client {:.0f} MB, worker {:.0f} MB"
             .format(cells / 1e6, size * a.cell / 1e3, size * a.cell / 1e3, a.cell, released,
                     points, final, sa["wall_s"], sim["wall_s"], CORES, bps_wall,
                     _mb(smp.client_peak), _mb(max([w for _p, w, _s in workers] or [0]))))
    map_path = a.map or os.path.join(folder, "regional_run.png")
    t = time.perf_counter()
    draw_map(map_path, dem, params["REACH_PROBABILITY"], sources, title)
    out("map: {} ({:.0f} kB, drawn in {:.1f} s)".format(
        map_path, os.path.getsize(map_path) / 1024.0, time.perf_counter() - t))

    # 6. the estimate
    fig = dict(area_km2=area_km2, cell=a.cell, cells=cells, released=released, final=final,
               points=points, n_blocks=n_blocks, spacing=a.spacing, source_area_m2=source_m2,
               bps_core_wall=bps_wall, bps_core_sim=bps_sim, sourceareas_s=sa["wall_s"],
               sourceareas_peak=sa["sampler"].client_peak, simulation_s=sim["wall_s"],
               simulation_phase_s=sim_s, client_peak=smp.client_peak,
               worker_peaks=[w for _p, w, _s in workers], total_peak=smp.total_peak,
               output_bytes=sum(sizes.values()), stop_bytes=sizes["STOP_POINTS"],
               fragmentation=a.fragmentation, size=size, tile_memory_mb=a.tile_memory,
               tile_peak_mb=_tile_peak_mb(sim["info"]))
    with open(os.path.join(folder, "results.json"), "w", encoding="utf-8") as handle:
        json.dump(fig, handle, indent=1)
    rows = _kept_runs(folder)
    estimate(fig, out, rows)
    _compare_runs(rows, out)


def _kept_runs(folder):
    """The figures (results.json) of this run and of the runs kept in this bench's default
    folders (other sizes)."""
    import glob

    pattern = os.path.join(tempfile.gettempdir(), "rockgis_regional_bench_*", "results.json")
    rows = []
    for path in sorted(set(glob.glob(pattern)) | {os.path.join(folder, "results.json")}):
        try:
            with open(path, encoding="utf-8") as handle:
                rows.append(json.load(handle))
        except (OSError, ValueError):
            continue
    return rows


def _compare_runs(rows, out):
    """One line per kept run: how the client's and the workers' peaks grow with the region."""
    if len(rows) < 2:
        return
    out("runs of this bench kept in {}:".format(tempfile.gettempdir()))
    for r in sorted(rows, key=lambda r: r["cells"]):
        out("  {:,} cells, {:,} blocks: simulaterockfall {:.0f} s, client peak {:.0f} MB, "
            "workers {} MB, sourceareas {:.0f} s, peak {:.0f} MB".format(
                r["cells"], r["released"], r["simulation_s"], _mb(r["client_peak"]),
                "/".join("{:.0f}".format(_mb(w)) for w in r["worker_peaks"]),
                r["sourceareas_s"], _mb(r["sourceareas_peak"])))


def _provenance():
    """The commit of the plugin code that runs, and its files changed since (other work)."""
    def git(*args):
        return subprocess.run(["git", "-C", ROOT] + list(args), capture_output=True,
                              text=True, check=False).stdout
    dirty = [line[3:] for line in git("status", "--porcelain", "--untracked-files=no")
             .splitlines() if line.strip()]
    return "commit {}{}".format(git("rev-parse", "--short", "HEAD").strip() or "?",
                                ", changed since: " + ", ".join(dirty) if dirty else "")


def _printer():
    def out(text=""):
        print(text, flush=True)
    return out


if __name__ == "__main__":
    main()
