#!/usr/bin/env python3
"""Kernel benchmark: figures, never assertions.

1. The yardstick: ../shared/bench/minimal_loop.py (fixed 5 ms Euler steps, pure bouncing
   about the normal of its bilinear surface) and the RockGIS kernel on the same slope, same
   blocks, same threads, in this one run; the kernel in the minimal loop's physics (pure
   bouncing, Rn 0.52, Rt 0.85, 15 % perturbation) and with rolling on, both with their
   rasters; time per trajectory, runouts, impacts per block and flights of no length.
   Then the contact phase's own cost per half cell crossed, on a 3 km plane, smooth (its
   steps alone) and with 2 cm of height noise (with the take-offs and landings at the slope
   breaks between the steps), walking whole patches (the default) and half cells.
2. The paper's 10,000 m3 event: about 3,000 IBSD blocks on the 1 m example site with the
   paper's Table 1 parameters and fragmentation, in a child process so that its peak
   memory is its own; then the same blocks without fragmentation (impacts per block,
   flights of no length, c.o.g. runout); the same event through qgis_process, with where its
   wall time goes, beside QGIS's own floor (native:buffer on one point through qgis_process).

    /usr/bin/python3 tests/bench/kernel.py [--blocks 20000] [--threads 2] [--shared DIR]

Reported as ratios measured in this run; absolute figures depend on the machine and on
what else runs on it.
"""
import argparse
import importlib.util
import json
import os
import pathlib
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]  # tests/bench/ -> the repository


def load_model():
    """The model package under the name the tests use, wherever the checkout is."""
    if "rockgis" not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            "rockgis", ROOT / "__init__.py", submodule_search_locations=[str(ROOT)])
        module = importlib.util.module_from_spec(spec)
        sys.modules["rockgis"] = module
        spec.loader.exec_module(module)
    import rockgis.rockfall as rf
    return rf


#: Both sides of the yardstick are timed this many times, in turns (loop, kernel, kernel
#: with rolling, again), and the fastest run of each is reported: on a shared machine single
#: runs vary by up to 50 %, and in turns a slow spell of the machine hits both sides.
REPEATS = 5


def minimal_loop(path, blocks, threads):
    out = subprocess.run([sys.executable, str(path), "--blocks", str(blocks), "--threads",
                          str(threads)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def fastest(runs):
    return min(runs, key=lambda run: run["wall_s"])


def yardstick_slope(path):
    spec = importlib.util.spec_from_file_location("minimal_loop", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.slope()


def kernel_on_slope(rf, dem, blocks, threads, seed=1, rolling=False):
    """One timed run of the kernel on the yardstick's slope (main() takes the fastest of
    REPEATS, in turns with the loop)."""
    # the minimal loop puts heights at nodes (j, i) = (x, y), y growing downhill; here
    # heights sit at cell centres, row 0 to the north: centre (i, j) at (j, -i)
    terr = rf.Terrain(dem, -0.5, 0.5, 1.0, 1.0)
    rng = np.random.default_rng(seed)
    x0 = rng.uniform(100.0, 200.0, blocks)
    y0 = rng.uniform(10.0, 30.0, blocks)
    rel = rf.Releases(x0, -y0, 20.0, 1.0)
    table = rf.CoverageTable([1], ["yardstick"], [0.52], [0.85], [0.4])
    params = rf.Params(fragmentation=False, rolling=rolling, size_effect=0.0)
    rf.simulate(terr, rf.Releases(x0[:4], -y0[:4], 20.0, 1.0), params, table=table,
                threads=threads)  # compile / load the cache
    t = time.perf_counter()
    res = rf.simulate(terr, rel, params, table=table, seed=seed, threads=threads)
    wall = time.perf_counter() - t
    s = res.stops
    return {"blocks": blocks, "threads": threads, "rolling": rolling, "wall_s": round(wall, 4),
            "trajectories_per_s": round(blocks / wall, 1),
            "impacts_per_s": round(float(s["impacts"].sum()) / wall, 1),
            "impacts_per_block": round(float(s["impacts"].mean()), 2),
            "zero_length_flights": int(res.summary["zero_length_flights"]),
            "mean_runout_m": round(float((-s["y"] - y0).mean()), 2),
            "left_dem": round(float((s["status"] == 1).mean()), 3),
            # where the time goes: trajectories, raster merge, the rest (set-up, assembly)
            "split_s": {k: round(res.summary[k + "_time_s"], 3) for k in ("kernel", "raster")}}


def contact_cost(rf, noise, blocks=2000, threads=1, repeats=3, seed=1, walk_patches=True):
    """The contact phase's cost per half cell crossed, on a 0.3 slope (16.7 deg) of 1 m cells,
    3 km long, rolling on: smooth (noise 0: one contact step per patch, or with walk_patches
    False per half cell, and no flight) and with normal height noise of `noise` m (slope
    breaks at every patch: take-offs, short flights and landings between the steps). Blocks
    of 1 m3 released 0.5 m above the ground, mu 0.25; the fastest of `repeats` runs after one
    that loads the kernels."""
    config = importlib.import_module(rf.__name__ + ".config")
    walk = config.CONTACT_WALK_PATCHES
    config.CONTACT_WALK_PATCHES = walk_patches
    try:
        return _contact_cost(rf, noise, blocks, threads, repeats, seed, walk_patches)
    finally:
        config.CONTACT_WALK_PATCHES = walk


def _contact_cost(rf, noise, blocks, threads, repeats, seed, walk_patches):
    rows, cols = 3000, 100
    dem = 3000.0 - 0.3 * np.arange(rows, dtype=float)[:, None] + np.zeros((1, cols))
    dem = dem + np.random.default_rng(3).normal(0.0, noise, dem.shape) if noise else dem
    terr = rf.Terrain(dem, 0.0, float(rows), 1.0, 1.0)
    rng = np.random.default_rng(seed)
    x0 = rng.uniform(40.0, 60.0, blocks)
    y0 = rows - rng.uniform(10.0, 20.0, blocks)
    table = rf.CoverageTable([1], ["plane"], [0.3], [0.8], [0.25])
    params = rf.Params(fragmentation=False, rolling=True, size_effect=0.0)
    rf.simulate(terr, rf.Releases(x0[:3], y0[:3], 0.5, 1.0), params, table=table,
                threads=threads)
    best = None
    for _ in range(repeats):
        res = rf.simulate(terr, rf.Releases(x0, y0, 0.5, 1.0), params, table=table,
                          seed=seed, threads=threads)
        t = res.summary["kernel_time_s"]
        best = t if best is None else min(best, t)
    run = float((y0 - res.stops["y"]).sum())
    return {"noise_m": noise, "walk": "patches" if walk_patches else "half cells",
            "kernel_s": round(best, 3), "mean_run_m": round(run / blocks, 1),
            "impacts_per_km": round(1000.0 * float(res.stops["impacts"].sum()) / run, 1),
            "ns_per_half_cell": round(1e9 * best * threads / (2.0 * run), 1)}


def _demo():
    """resources/demo/run_demo.py as a module, with the repository registered as ``rockgis``
    and the development code as ``rockgis_dev`` (its register_package)."""
    spec = importlib.util.spec_from_file_location("run_demo",
                                                  ROOT / "resources" / "demo" / "run_demo.py")
    demo = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(demo)
    demo.register_package()
    return demo


def qgis_process_floor(repeats=3):
    """QGIS's own fixed cost where users run: ``qgis_process run native:buffer`` on a layer of
    one point (start-up, all providers, one trivial algorithm, exit), the fastest of
    `repeats` runs after one; the plugin loaded as in the event's runs."""
    _demo()
    from rockgis_dev.qgis_process_runner import QgisProcess
    work = tempfile.mkdtemp(prefix="rockgis_floor_")
    try:
        qp = QgisProcess(os.path.join(work, "qgis_process"), plugin_source=str(ROOT))
        qp.enable()
        point = os.path.join(work, "point.geojson")
        with open(point, "w", encoding="utf-8") as out:
            out.write('{"type": "FeatureCollection", "features": [{"type": "Feature", '
                      '"properties": {}, "geometry": {"type": "Point", '
                      '"coordinates": [0, 0]}}]}')
        best = None
        for k in range(repeats + 1):
            started = time.perf_counter()
            qp.run("native:buffer", INPUT=point, DISTANCE=1.0,
                   OUTPUT=os.path.join(work, "buffer{}.gpkg".format(k)))
            wall = time.perf_counter() - started
            if k > 0:
                best = wall if best is None else min(best, wall)
        return round(best, 2)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def example_site():
    """The example site's DEM, coverage, release points, IBSD and table."""
    from osgeo import gdal, ogr
    rf = load_model()
    site = ROOT / "resources" / "example" / "vilanova_like"
    ds = gdal.Open(str(site / "dem.tif"))
    band = ds.GetRasterBand(1)
    dem = band.ReadAsArray().astype(float)
    nodata = band.GetNoDataValue()
    mask = None if nodata is None else dem == nodata
    terr = rf.Terrain.from_geotransform(dem, ds.GetGeoTransform(), mask)
    cov = gdal.Open(str(site / "coverage.tif")).ReadAsArray()
    src = ogr.Open(str(site / "release_points.gpkg"))
    xs, ys = zip(*[(f.GetGeometryRef().GetX(), f.GetGeometryRef().GetY())
                   for f in src.GetLayer(0)])
    vols = np.loadtxt(site / "ibsd.csv", delimiter=",", skiprows=1, usecols=1)
    table = rf.CoverageTable.from_csv(site / "coverage_table.csv")
    return rf, terr, cov, xs, ys, vols, table


def event(threads):
    """The 10,000 m3 event on the example site (run in a child process), and the same
    blocks without fragmentation (impacts per block, flights of no length)."""
    rf, terr, cov, xs, ys, vols, table = example_site()
    rel = rf.Releases.from_ibsd(vols, xs, ys, 20.0, seed=1)
    params = rf.Params()  # the paper's Table 1: 8000 kJ, P_br 0.7, c 0.02, b 1, 10 deg
    rf.simulate(terr, rf.Releases(xs[:2], ys[:2], 20.0, 1.0), params, coverage=cov,
                table=table, threads=threads)  # compile / load the cache
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = time.perf_counter()
    res = rf.simulate(terr, rel, params, coverage=cov, table=table, seed=1, threads=threads)
    wall = time.perf_counter() - t
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    s = res.stops
    w = s["volume_m3"]
    whole = rf.simulate(terr, rel, rf.Params(fragmentation=False), coverage=cov, table=table,
                        seed=1, threads=threads)
    sw = whole.stops
    ww = sw["volume_m3"]
    return {"ibsd_blocks": int(vols.size), "released_m3": round(float(vols.sum()), 3),
            "final_pieces": int(w.size), "breakages": res.summary["breakages"],
            "kernel_wall_s": round(wall, 3), "pieces_per_s": round(w.size / wall, 1),
            "cog_runout_m": round(float((s["runout_m"] * w).sum() / w.sum()), 1),
            "largest_piece_m3": round(float(w.max()), 2),
            "zero_length_flights": int(res.summary["zero_length_flights"]),
            "peak_rss_mb": round(rss1 / 1024.0, 1),
            "rss_growth_during_run_mb": round((rss1 - rss0) / 1024.0, 1),
            "threads": threads,
            "no_fragmentation": {
                "impacts_per_block": round(float(sw["impacts"].mean()), 2),
                "zero_length_flights": int(whole.summary["zero_length_flights"]),
                "cog_runout_m": round(float((sw["runout_m"] * ww).sum() / ww.sum()), 1),
                "stopped_share": round(float((sw["status"] == 0).mean()), 3)}}


def kernel_cache_load():
    """In a fresh process (the child of ``--cache-load-only``): numba's import, then the
    kernels' load from numba's cache at their first call (rockfall.warmup.compile_kernels, a
    tiny run: its first call less its second). In a qgis_process run that load falls inside
    "simulation", at the first call of each kernel."""
    t0 = time.perf_counter()
    import numba  # noqa: F401
    t1 = time.perf_counter()
    load_model()
    from rockgis.rockfall import warmup
    warmup.load_kernels()
    t2 = time.perf_counter()
    warmup.compile_kernels()
    t3 = time.perf_counter()
    warmup.compile_kernels()
    t4 = time.perf_counter()
    return {"numba_import_s": round(t1 - t0, 3), "kernel_import_s": round(t2 - t1, 3),
            "first_call_load_s": round((t3 - t2) - (t4 - t3), 3)}


def qgis_process_profile(info, started, ended):
    """Where the wall time of one qgis_process run of rockgis:simulaterockfall went, from its
    log (``info``: the "Time by phase" and "Process clock" lines, the latter logged when
    ROCKGIS_PROCESS_CLOCK is set) and the parent's clock (time.time()) when it started the
    process and saw it end. A dict: wall_s, algorithm_s, phases (the algorithm's, by name),
    profile (name -> seconds, in the order they happen, adding up to the wall time) and
    profile_text (one line)."""
    load_model()
    from rockgis.rockgis_plugin import phase_times as pt  # no QGIS: os and time only

    done = [float(m.group(1)) for m in (re.search(r"Done in (\d+\.\d+) s", line)
                                        for line in info) if m]
    phase_lines = [line for line in info if line.startswith(pt.PREFIX)]
    clock_lines = [line for line in info if line.startswith(pt.CLOCK_PREFIX)]
    phases, details = (pt.parse_text(phase_lines[0])[:2] if phase_lines else ({}, {}))
    marks = pt.parse_clock_line(clock_lines[0]) if clock_lines else {}
    profile = {}
    if {"plugin load", "provider registered", "algorithm start", "algorithm end"} <= set(marks):
        check = marks.get("parameter check", marks["algorithm start"])
        profile["start-up (QGIS, Python, Processing)"] = marks["plugin load"] - started
        profile["plugin load"] = marks["provider registered"] - marks["plugin load"]
        profile["other providers, parameters"] = check - marks["provider registered"]
        profile["parameter check"] = marks["algorithm start"] - check
        for name, seconds in phases.items():
            parts = details.get(name) if name == "terrain and kernel load" else None
            if parts:
                profile.update(parts)   # numba import, kernel load, terrain
            else:
                profile[name] = seconds
        inside = marks["algorithm end"] - marks["algorithm start"]
        profile["rest of the algorithm (summary)"] = max(0.0, inside - sum(phases.values()))
        profile["exit"] = ended - marks["algorithm end"]
    text = "; ".join("{} {:.2f} s".format(k, v) for k, v in profile.items())
    return {"wall_s": round(ended - started, 2), "algorithm_s": done[0] if done else None,
            "phases": phases, "profile": profile,
            "profile_text": text or "(no process clock in the log)",
            "phase_line": phase_lines[0] if phase_lines else "(no phase line in the log)"}


def event_through_qgis_process(repeats=2):
    """The same 10,000 m3 event where users run it: rockgis:simulaterockfall through
    qgis_process, with the demo's inputs and outputs (resources/demo/run_demo.py), the
    fastest of `repeats` runs after one that may load or compile the kernel. Returns
    qgis_process_profile of that run: wall time, the algorithm's own time ("Done in"), its
    phases and where the whole wall time went."""
    demo = _demo()
    from rockgis_dev.qgis_process_runner import QgisProcess
    from rockgis.rockgis_plugin.phase_times import CLOCK_ENV
    work = tempfile.mkdtemp(prefix="rockgis_bench_")
    try:
        qp = QgisProcess(os.path.join(work, "qgis_process"), plugin_source=str(ROOT),
                         plugins_dir=demo.plugin_path(work))
        qp.enable()
        qp.env[CLOCK_ENV] = "1"
        best = None
        for k in range(repeats + 1):
            out = {name: os.path.join(work, "{}{}{}".format(name, k, ext)) for name, ext in (
                ("stop_points", ".gpkg"), ("density_polygons", ".gpkg"),
                ("passage_frequency", ".tif"), ("kinetic_energy", ".tif"),
                ("passing_height", ".tif"), ("reach_probability", ".tif"))}
            out["ibsd_limit"] = None
            started = time.time()
            _results, log, _wall = demo.simulate(qp, out)
            run = qgis_process_profile(log, started, time.time())
            if k > 0 and (best is None or run["wall_s"] < best["wall_s"]):
                best = run
        return best
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--blocks", type=int, default=20000)
    p.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    p.add_argument("--shared", default=str(ROOT.parent / "shared"))
    p.add_argument("--quick", action="store_true",
                   help="a few minutes: 5,000 yardstick blocks, 2 runs of each side, one "
                        "qgis_process run of the event, the held-out-like event once per side"
                        " with rolling on only and no memory scaling")
    p.add_argument("--held-out-size", type=int, default=1600,
                   help="cells per side of the held-out-like event's grid (1 m cells)")
    p.add_argument("--event-only", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--cache-load-only", action="store_true", help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.event_only:
        print(json.dumps(event(a.threads)))
        return
    if a.cache_load_only:
        print(json.dumps(kernel_cache_load()))
        return
    global REPEATS
    if a.quick:
        REPEATS = 2
        a.blocks = min(a.blocks, 5000)
    rf = load_model()
    loop = pathlib.Path(a.shared) / "bench" / "minimal_loop.py"
    print(f"RockGIS kernel benchmark ({a.blocks} blocks, {a.threads} threads)")
    if loop.exists():
        dem = yardstick_slope(loop)
        refs, ourss, fulls = [], [], []
        for _ in range(REPEATS):
            refs.append(minimal_loop(loop, a.blocks, a.threads))
            ourss.append(kernel_on_slope(rf, dem, a.blocks, a.threads))
            fulls.append(kernel_on_slope(rf, dem, a.blocks, a.threads, rolling=True))
        ref, ours, full = fastest(refs), fastest(ourss), fastest(fulls)
        print(f"(each the fastest of {REPEATS} runs, taken in turns)")
        print("minimal loop (5 ms Euler, yardstick):", json.dumps(ref))
        print("RockGIS kernel, same physics:         ", json.dumps(ours))
        print("RockGIS kernel, rolling on:           ", json.dumps(full))
        same = ours["wall_s"] / ref["wall_s"]
        rolled = full["wall_s"] / ref["wall_s"]
        print(f"time per trajectory, kernel (with its rasters) / minimal loop: {same:.2f} "
              f"(same physics: pure bouncing; target <= 0.5), {rolled:.2f} (rolling on; "
              f"target <= 1)")
        print(f"mean runouts: minimal loop {ref['mean_runout_m']} m, kernel "
              f"{ours['mean_runout_m']} m (same physics), {full['mean_runout_m']} m "
              f"(rolling on)")
        print(f"kernel impacts per block {ours['impacts_per_block']} (same physics), "
              f"{full['impacts_per_block']} (rolling on); flights of no length "
              f"{ours['zero_length_flights']} and {full['zero_length_flights']} (must be 0)")
    else:
        print(f"(no {loop}: the yardstick comparison is skipped; pass --shared DIR)")
    # where the contact phase's time goes: its steps (smooth plane) and the take-offs and
    # landings at slope breaks between them (the same plane with 2 cm of height noise); the
    # walk over whole patches (the default) beside the walk over half cells
    for noise in (0.0, 0.02):
        for walk_patches in (True, False):
            c = contact_cost(rf, noise, blocks=500 if a.quick else 2000,
                             repeats=2 if a.quick else 3, walk_patches=walk_patches)
            print(f"contact phase on a 3 km plane (1 thread, rolling on), height noise {noise} "
                  f"m, walking {c['walk']}: {c['ns_per_half_cell']} ns per half cell crossed, "
                  f"{c['impacts_per_km']} impacts per km ({json.dumps(c)})")
    out = subprocess.run([sys.executable, __file__, "--event-only", "--threads",
                          str(a.threads)], capture_output=True, text=True, check=True)
    ev = json.loads(out.stdout.strip().splitlines()[-1])
    print("10,000 m3 event, paper Table 1, fragmentation on:", json.dumps(ev))
    print(f"event kernel time {ev['kernel_wall_s']} s on {a.threads} threads "
          f"(target < 5 s; the paper: 30-40 min)")
    qp_repeats = 1 if a.quick else 3
    qp = event_through_qgis_process(qp_repeats)
    startup = (qp["wall_s"] - qp["algorithm_s"]) if qp["algorithm_s"] is not None else None
    extra = qp["wall_s"] - ev["kernel_wall_s"]
    print(f"the same event through qgis_process (the demo's inputs and six outputs, fastest "
          f"of {qp_repeats} run(s)): {qp['wall_s']} s end to end, {qp['algorithm_s']} s in "
          f"the algorithm, so {startup:.1f} s of start-up, plugin load and exit; "
          f"{extra:.1f} s more than simulate() in Python")
    print(qp["phase_line"])
    print("qgis_process profile of that run (s): " + qp["profile_text"])
    floor = qgis_process_floor(qp_repeats)
    print(f"QGIS's own floor: qgis_process run native:buffer on one point takes {floor} s "
          f"(fastest of {qp_repeats}); the event's {extra:.1f} s over simulate() is that "
          f"floor plus {extra - floor:.1f} s of the plugin's own fixed costs")
    load = json.loads(subprocess.run(
        [sys.executable, __file__, "--cache-load-only"], capture_output=True, text=True,
        check=True).stdout.strip().splitlines()[-1])
    print(f"kernel load from numba's cache, measured apart in a fresh Python: numba import "
          f"{load['numba_import_s']} s, kernel modules {load['kernel_import_s']} s, the "
          f"kernels' first calls {load['first_call_load_s']} s (inside \"simulation\" in "
          f"qgis_process, not in the simulate() time above, which is timed after a warm-up)")
    nf = ev["no_fragmentation"]
    print(f"example site, {ev['ibsd_blocks']} blocks without fragmentation: "
          f"{nf['impacts_per_block']} impacts per block, {nf['zero_length_flights']} flights "
          f"of no length (must be 0), c.o.g. runout {nf['cog_runout_m']} m; with "
          f"fragmentation: {ev['zero_length_flights']} flights of no length")
    import held_out  # tests/bench/held_out.py, beside this script
    if a.quick:
        held_out.compare(a.held_out_size, 1, ((True, 2), (True, 1)), memory=False)
    else:
        held_out.compare(a.held_out_size, 3)


if __name__ == "__main__":
    main()
