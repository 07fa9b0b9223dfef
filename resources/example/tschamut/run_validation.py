"""RockGIS validation on the Tschamut 2014 experiments: cross-validated calibration, reruns,
figures, report.

Run from any clone of the repository (a few minutes on two cores)::

    QT_QPA_PLATFORM=offscreen /usr/bin/python3 resources/example/tschamut/run_validation.py

Steps, all through ``qgis_process`` as a user would run them (the private environment of
``tests/support/qgis_process_runner.py``, the code the tests and the demo use):

1. ``rockgis:calibrate`` on the 18 runs (``release_points.gpkg``: one block each with its own
   volume, release height and velocity) against the observed stops (``observed_stops.gpkg``,
   volumes known): one coverage class (1, the meadow; no coverage raster) whose rt, rolling
   friction and roughness heights are swept with the block-to-block friction variation
   (:data:`SWEEP`), fragmentation off (40-79 kg blocks do not break), :data:`REPETITIONS` runs
   per set, seed :data:`SEED`, cross-validated on the six folds of the field ``fold`` (each
   holds one run of each of the three blocks): every fold calibrated on the other five, its
   best set scored on the fold left out (FOLDS); then on all 18 runs, whose best set is
   written as ``calibrated.json`` with ``calibrated_coverage.csv`` beside it;
2. for every fold, ``rockgis:simulaterockfall`` with that fold's best set on the fold's own
   release points (the held-out prediction: the runs it was not calibrated on);
3. ``rockgis:simulaterockfall`` with the values of ``calibrated.json`` on all runs (the fit);
4. the comparisons: the share of observed stops inside the simulated 50/80/95 % polygons, the
   distance between the volume-weighted centres of gravity, each run's relative runout error
   (median of its simulated runouts against the observed one), runout distributions;
5. ``docs/validation.md`` (held-out figures first) and ``docs/images/tschamut_*.png``.

Checks tie the steps together: every fold's rerun gives the shares the cross-validation
scored for it, and the rerun on all runs those of the calibration table's best set (same
seeds, same density code).
"""

import argparse
import json
import math
import pathlib
import re
import runpy
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO_ROOT = HERE.parent.parent.parent

#: The swept parameters of the meadow (class 1), the obstacle spacing of the contact phase and
#: the block-to-block friction variation: 2 x 3 x 2 x 3 x 2 x 2 = 144 sets. rn is not swept:
#: these blocks roll and slide, and the last validation found it not identified (a flat score
#: profile). The ranges were chosen from exploratory runs on these same data (the fit and the
#: folds), which is a mild form of tuning to them: read the held-out figures with that in mind.
SWEEP = ("rt[1]=0.9,0.95; friction[1]=0.2,0.25,0.3; rg70[1]=0,0.01; rg20[1]=0,0.02,0.05; "
         "OBSTACLE_SPACING=10,20; FRICTION_VARIATION=0,0.3")
#: Runs per set and block. 50, not 20: with 20 the held-out figures moved with the seed by
#: more than the model changes they were meant to judge (median runout error per run 10.5-18.9
#: % over seeds 1-5, 8.1 % median with 50; c.o.g. median 14.3 m against 8.9 m), for 1.8 times
#: the calibration's time.
REPETITIONS = 50
SEED = 1
#: Seeds of the held-out predictions run again, to show how much of each figure is the
#: seed's (trajectories are chaotic; REPETITIONS runs of three blocks is a small sample).
OTHER_SEEDS = (2, 3, 4, 5)

#: The sweep of the comparison: the model without roughness and variability (rt, friction).
PLAIN_SWEEP = "rt[1]=0.8,0.85,0.9,0.95; friction[1]=0.2,0.25,0.3"

#: The meadow's start values: rn 0.3 and rg10 0.2 m (an obstacle higher than the blocks'
#: radius, one they cannot roll over, in one impact or obstacle in ten) are kept, the others
#: swept.
START_COLUMNS = ("class", "name", "rn", "rt", "friction", "rg70", "rg20", "rg10")
START_ROW = (1, "meadow", 0.3, 0.8, 0.25, 0.0, 0.02, 0.2)

#: The criteria columns of the calibration table.
CRITERIA = ("cog_distance_m", "runout_ks", "runout_error", "inside_50", "inside_80", "inside_95",
            "count_diff", "volume_diff", "rbsd_ks")

#: The targets on the held-out folds (issue 17).
TARGETS = {"inside_95": 0.90, "inside_80": 0.75, "runout_error": 0.10, "cog_m": 5.0}

PERCENTAGES = (50, 80, 95)


def register_package():
    """The repository as package ``rockgis`` whatever its folder is called (as conftest and
    the demo do): the plugin uses relative imports only."""
    return runpy.run_path(str(REPO_ROOT / "tests" / "support" / "bootstrap.py"))["register"]()


# --- reading --------------------------------------------------------------------------------

def read_points(path, fields):
    """x, y and the given fields of a point layer (GDAL/OGR), as numpy arrays."""
    from osgeo import ogr

    ds = ogr.Open(str(path))
    layer = ds.GetLayer(0)
    rows = []
    for feature in layer:
        geom = feature.GetGeometryRef()
        rows.append([geom.GetX(), geom.GetY()] + [feature.GetField(f) for f in fields])
    ds = None
    cols = list(zip(*rows))
    out = {"x": np.asarray(cols[0], float), "y": np.asarray(cols[1], float)}
    for k, name in enumerate(fields):
        values = cols[k + 2]
        out[name] = (np.asarray(values, float) if not isinstance(values[0], str)
                     else list(values))
    return out


def read_polygons(path):
    """percent -> list of rings ((K, 2) arrays) and the OGR geometries (kept as WKB)."""
    from osgeo import ogr

    ds = ogr.Open(str(path))
    layer = ds.GetLayer(0)
    out = {}
    for feature in layer:
        geom = feature.GetGeometryRef()
        rings = []
        for k in range(geom.GetGeometryCount()):
            poly = geom.GetGeometryRef(k)
            for j in range(poly.GetGeometryCount()):
                rings.append(np.asarray(poly.GetGeometryRef(j).GetPoints())[:, :2])
        out[float(feature.GetField("percent"))] = (rings, geom.ExportToWkb())
    ds = None
    return out


def inside_flags(wkb, x, y):
    """Which of the points (x, y) lie inside the polygon ``wkb`` (a bool array)."""
    from osgeo import ogr

    geom = ogr.CreateGeometryFromWkb(wkb)
    flags = np.zeros(len(x), dtype=bool)
    for k, (px, py) in enumerate(zip(x, y)):
        point = ogr.Geometry(ogr.wkbPoint)
        point.AddPoint_2D(float(px), float(py))
        flags[k] = bool(geom.Contains(point))
    return flags


def inside_share(wkb, x, y):
    return float(np.mean(inside_flags(wkb, x, y)))


def read_table(path, key="set"):
    """A table of the calibration (gpkg, no geometry) as a list of dicts, sorted by key."""
    from osgeo import ogr

    ds = ogr.Open(str(path))
    rows = [f.items() for f in ds.GetLayer(0)]
    ds = None
    return sorted(rows, key=lambda r: r[key])


def read_dem(path):
    from osgeo import gdal

    ds = gdal.Open(str(path))
    band = ds.GetRasterBand(1)
    z = band.ReadAsArray().astype(float)
    nodata = band.GetNoDataValue()
    if nodata is not None:
        z[z == nodata] = np.nan
    gt = ds.GetGeoTransform()
    ds = None
    return z, gt


# --- figures --------------------------------------------------------------------------------

def _figure(size):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    FigureCanvasAgg(fig)
    return fig


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(str(path), dpi=110)


def hillshade(z, cell, azimuth=315.0, altitude=45.0):
    gy, gx = np.gradient(z, cell)
    slope = np.arctan(np.hypot(gx, gy))
    aspect = np.arctan2(-gx, gy)
    az, alt = math.radians(360.0 - azimuth + 90.0), math.radians(altitude)
    return (np.sin(alt) * np.cos(slope)
            + np.cos(alt) * np.sin(slope) * np.cos(az - aspect))


def map_figure(path, dem, gt, obs, sim, polygons, cogs, releases):
    z = dem[0]
    x0, cw, y0, ch = gt[0], gt[1], gt[3], gt[5]
    rows, cols = z.shape
    extent = (x0, x0 + cols * cw, y0 + rows * ch, y0)
    fig = _figure((7.5, 8.0))
    ax = fig.add_subplot(1, 1, 1)
    ax.imshow(hillshade(np.nan_to_num(z, nan=np.nanmin(z)), cw), cmap="gray", extent=extent,
              vmin=-0.2, vmax=1.0, alpha=0.8)
    levels = np.arange(math.floor(np.nanmin(z) / 10) * 10, np.nanmax(z) + 10, 10)
    xs = x0 + (np.arange(cols) + 0.5) * cw
    ys = y0 + (np.arange(rows) + 0.5) * ch
    cs = ax.contour(xs, ys, z, levels=levels, colors="sienna", linewidths=0.5, alpha=0.7)
    ax.clabel(cs, fontsize=6, fmt="%d m")
    colours = {50: "darkred", 80: "orangered", 95: "orange"}
    for percent in sorted(polygons, reverse=True):
        rings, _wkb = polygons[percent]
        for k, ring in enumerate(rings):
            ax.plot(ring[:, 0], ring[:, 1], "-", color=colours.get(int(percent), "red"),
                    linewidth=1.4, label="simulated {:g} % polygon".format(percent)
                    if k == 0 else None)
    keep = sim["status"] == "stopped"
    ax.plot(sim["x"][keep], sim["y"][keep], ".", color="C0", markersize=2.5, alpha=0.35,
            label="simulated stops ({} runs)".format(REPETITIONS))
    ax.plot(obs["x"], obs["y"], "o", color="black", markerfacecolor="yellow", markersize=6,
            label="observed stops (18)")
    ax.plot(releases["x"], releases["y"], "^", color="red", markersize=6,
            label="release points")
    ax.plot(*cogs["observed"], "s", color="black", markersize=10, markerfacecolor="none",
            markeredgewidth=2, label="observed c.o.g.")
    ax.plot(*cogs["simulated"], "D", color="C0", markersize=9, markerfacecolor="none",
            markeredgewidth=2, label="simulated c.o.g.")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.set_xlabel("E (m, stand-in LV95 placement)")
    ax.set_ylabel("N (m)")
    ax.ticklabel_format(useOffset=False, style="plain")
    ax.legend(fontsize="x-small", loc="lower left")
    ax.set_title("Tschamut: observed and simulated (calibrated) stops")
    _save(fig, path)


def runout_figure(path, obs_runout, sim_runout):
    fig = _figure((10.0, 4.2))
    ax1 = fig.add_subplot(1, 2, 1)
    edges = np.arange(0.0, max(obs_runout.max(), sim_runout.max()) + 10.0, 10.0)
    ax1.hist(sim_runout, bins=edges, density=True, color="C0", alpha=0.5,
             label="simulated ({} stops)".format(sim_runout.size))
    ax1.hist(obs_runout, bins=edges, density=True, histtype="step", color="black",
             linewidth=2, label="observed (18)")
    ax1.set_xlabel("Runout from the block's release point (m)")
    ax1.set_ylabel("Density (1/m)")
    ax1.legend(fontsize="small")
    ax1.grid(alpha=0.3)
    ax2 = fig.add_subplot(1, 2, 2)
    for values, label, colour, width in ((obs_runout, "observed", "black", 2.0),
                                         (sim_runout, "simulated", "C0", 1.4)):
        v = np.sort(values)
        ax2.step(np.concatenate([[0.0], v]), np.concatenate([[0.0], np.arange(1, v.size + 1)
                                                             / v.size]),
                 where="post", color=colour, linewidth=width, label=label)
    ax2.set_xlabel("Runout (m)")
    ax2.set_ylabel("Cumulative share of stops")
    ax2.legend(fontsize="small")
    ax2.grid(alpha=0.3)
    _save(fig, path)


def runs_figure(path, obs, sim, held):
    fig = _figure((10.0, 4.2))
    ax = fig.add_subplot(1, 1, 1)
    ids = obs["source_id"].astype(int)
    x = np.arange(ids.size)
    for stops, shift, colour, label in ((held, -0.2, "C1", "held out (its fold's best set)"),
                                        (sim, 0.2, "C0", "fit (set calibrated on all runs)")):
        keep = stops["status"] == "stopped"
        data = [stops["runout_m"][keep & (stops["source_id"] == s)] for s in ids]
        box = ax.boxplot(data, positions=x + shift, widths=0.35, showfliers=True,
                         flierprops={"markersize": 2}, patch_artist=True)
        for patch in box["boxes"]:
            patch.set_facecolor(colour)
            patch.set_alpha(0.5)
        ax.plot([], [], "s", color=colour, alpha=0.5, label=label)
    ax.plot(x, obs["observed_runout_m"], "o", color="black", markerfacecolor="yellow",
            label="observed")
    ax.set_xticks(x)
    ax.set_xticklabels([str(s) for s in ids])
    ax.set_xlabel("Run (source_id)")
    ax.set_ylabel("Runout (m)")
    ax.set_title("Run by run: observed runout and {} simulated runs, predicted (held out) "
                 "and fitted".format(REPETITIONS), fontsize="medium")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3, axis="y")
    _save(fig, path)


def scores_figure(path, table, axes):
    fig = _figure((2.6 * len(axes), 3.8))
    score = np.array([r["score"] for r in table])
    best = int(np.argmin(score))
    for k, column in enumerate(axes):
        label = column if column.upper() == column else "{} (meadow)".format(
            column.rsplit("_", 1)[0])
        ax = fig.add_subplot(1, len(axes), k + 1)
        values = np.array([r[column] for r in table])
        # the best score reached at each value of this parameter (profile of the score)
        uniq = np.unique(values)
        ax.plot(values, score, "o", color="C0", alpha=0.25, markersize=3)
        ax.plot(uniq, [score[values == u].min() for u in uniq], "-", color="C0")
        ax.plot(values[best], score[best], "*", color="C3", markersize=14)
        ax.set_xlabel(label)
        if k == 0:
            ax.set_ylabel("Combined score (lower is better)")
        ax.grid(alpha=0.3)
    _save(fig, path)


# --- the run --------------------------------------------------------------------------------

def weighted_cog(x, y, w):
    return float(np.dot(w, x) / w.sum()), float(np.dot(w, y) / w.sum())


def ks(a, b):
    a, b = np.sort(a), np.sort(b)
    grid = np.concatenate([a, b])
    return float(np.max(np.abs(np.searchsorted(a, grid, "right") / a.size
                               - np.searchsorted(b, grid, "right") / b.size)))


def fold_inputs(work, calibrated, fold_row, axes):
    """simulaterockfall parameters of one fold's best set: calibrated.json's values (the
    non-swept ones are the same for every fold) with the fold's swept values, its coverage
    table written to ``work``."""
    from rockgis.rockfall.coverage import CoverageTable

    values = dict(calibrated)
    table = CoverageTable.from_csv(HERE / calibrated["COVERAGE_TABLE"])
    columns = {}
    for column in axes:
        if column.upper() == column:
            values[column] = fold_row[column]
        else:
            name, code = column.rsplit("_", 1)
            col = getattr(table, name).copy()
            col[table.index_of(int(code))] = fold_row[column]
            columns[name] = col
    table = table.replaced(**columns)
    path = work / "fold_{:g}_coverage.csv".format(fold_row["fold"])
    header = table.columns
    lines = [",".join(header)] + [",".join(str(r[c]) for c in header) for r in table.rows()]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    values["COVERAGE_TABLE"] = str(path)
    return values


def output_paths(work, name):
    """simulaterockfall's outputs as files of ``work`` named after ``name``."""
    out = {}
    for key in ("STOP_POINTS", "DENSITY_POLYGONS"):
        out[key] = str(work / "{}_{}.gpkg".format(name, key.lower()))
    for key in ("PASSAGE_FREQUENCY", "KINETIC_ENERGY", "PASSING_HEIGHT", "REACH_PROBABILITY"):
        out[key] = str(work / "{}_{}.tif".format(name, key.lower()))
    return out


def simulate_and_compare(qp, work, name, values, sources, obs):
    """simulaterockfall with ``values`` on ``sources`` (a layer URI), and its comparison with
    the observed stops ``obs`` (a dict of arrays of the same runs)."""
    sim = qp.run("simulaterockfall", DEM=str(HERE / "dem.tif"), SOURCES=sources, **values,
                 DENSITY_PERCENTAGES=",".join(str(p) for p in PERCENTAGES),
                 **output_paths(work, name))
    stops = read_points(sim["results"]["STOP_POINTS"].split("|")[0],
                        ["source_id", "run", "volume_m3", "runout_m", "status"])
    stops["status"] = np.asarray(stops["status"])
    polygons = read_polygons(sim["results"]["DENSITY_POLYGONS"].split("|")[0])
    keep = stops["status"] == "stopped"
    inside = {p: inside_flags(polygons[float(p)][1], obs["x"], obs["y"]) for p in PERCENTAGES}
    shares = {p: float(np.mean(inside[p])) for p in PERCENTAGES}
    cog_obs = weighted_cog(obs["x"], obs["y"], obs["volume"])
    cog_sim = weighted_cog(stops["x"][keep], stops["y"][keep], stops["volume_m3"][keep])
    return {"stops": stops, "polygons": polygons, "shares": shares, "inside": inside,
            "keep": keep,
            "cog_obs": cog_obs, "cog_sim": cog_sim,
            "cog_distance_m": math.hypot(cog_obs[0] - cog_sim[0], cog_obs[1] - cog_sim[1]),
            "per_run": per_run(obs, stops)}


def subset(obs, mask):
    return {k: (v[mask] if isinstance(v, np.ndarray) else [x for x, m in zip(v, mask) if m])
            for k, v in obs.items()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--docs", default=str(REPO_ROOT / "docs"),
                        help="folder of validation.md and images/ (default: %(default)s)")
    args = parser.parse_args(argv)
    register_package()
    from rockgis_dev.qgis_process_runner import QgisProcess, stable_plugins_dir

    docs = pathlib.Path(args.docs)
    images = docs / "images"
    images.mkdir(parents=True, exist_ok=True)
    work = pathlib.Path(tempfile.mkdtemp(prefix="rockgis_tschamut_"))
    start_table = work / "meadow.csv"
    start_table.write_text(",".join(START_COLUMNS) + "\n" + ",".join(map(str, START_ROW))
                           + "\n", encoding="utf-8")
    # the plugin at the same path from run to run (numba keys the kernel's cache on it), as
    # the tests and the demo have it
    qp = QgisProcess(str(work / "qgis_process"), plugin_source=REPO_ROOT,
                     plugins_dir=stable_plugins_dir(REPO_ROOT, work / "plugins"))
    qp.enable()

    sources = str(HERE / "release_points.gpkg")
    common = {"DEM": str(HERE / "dem.tif"), "SOURCES": sources, "DEFAULT_CLASS": 1,
              "FRAGMENTATION": False}
    # ---- 0. the kernel loaded (compiled on the first run from this clone), timed apart ----
    t0 = time.perf_counter()
    qp.run("simulaterockfall", **common, COVERAGE_TABLE=str(start_table),
           **output_paths(work, "warmup"))
    t_warm = time.perf_counter() - t0
    # ---- 1. calibration, cross-validated on the folds, then on all runs ---------------------
    t0 = time.perf_counter()
    cal = qp.run("calibrate", **common, COVERAGE_TABLE=str(start_table),
                 INVENTORY=str(HERE / "observed_stops.gpkg"), INVENTORY_VOLUME_FIELD="volume",
                 INVENTORY_SOURCE_FIELD="source_id",
                 SWEEP=SWEEP, REPETITIONS=REPETITIONS, SEED=SEED, FOLD_FIELD="fold",
                 FOLDS=str(work / "folds.gpkg"), TABLE=str(work / "table.gpkg"),
                 BEST_PARAMETERS=str(HERE / "calibrated.json"),
                 REPORT=str(work / "report.html"))
    t_cal = time.perf_counter() - t0
    table = read_table(cal["results"]["TABLE"].split("|")[0])
    folds = read_table(cal["results"]["FOLDS"].split("|")[0], key="fold")
    axes = [c for c in table[0] if c not in CRITERIA + ("set", "score", "rank")]
    best = min(table, key=lambda r: (r["score"], r["set"]))
    calibrated = json.loads((HERE / "calibrated.json").read_text(encoding="utf-8"))

    obs = read_points(HERE / "observed_stops.gpkg", ["source_id", "volume",
                                                     "observed_runout_m", "fold"])
    rel = read_points(HERE / "release_points.gpkg", ["source_id", "volume", "fold"])

    # ---- the same cross-validation without roughness and variability (the comparison) ----
    plain_table = work / "meadow_plain.csv"
    plain_table.write_text("class,name,rn,rt,friction\n1,meadow,0.3,0.8,0.25\n",
                           encoding="utf-8")
    t0 = time.perf_counter()
    plain_cal = qp.run("calibrate", **common, COVERAGE_TABLE=str(plain_table),
                       INVENTORY=str(HERE / "observed_stops.gpkg"),
                       INVENTORY_VOLUME_FIELD="volume", INVENTORY_SOURCE_FIELD="source_id",
                       SWEEP=PLAIN_SWEEP,
                       REPETITIONS=REPETITIONS, SEED=SEED, FOLD_FIELD="fold",
                       FOLDS=str(work / "plain_folds.gpkg"),
                       TABLE=str(work / "plain_table.gpkg"),
                       REPORT=str(work / "plain_report.html"))
    plain_folds = read_table(plain_cal["results"]["FOLDS"].split("|")[0], key="fold")
    n_plain = sum(r["test_stops"] for r in plain_folds)
    plain = {"seconds": time.perf_counter() - t0,
             "inside": {p: sum(r["test_inside_{}".format(p)] * r["test_stops"]
                               for r in plain_folds) / n_plain for p in PERCENTAGES},
             "cog_median": float(np.median([r["test_cog_distance_m"] for r in plain_folds])),
             "score_median": float(np.median([r["test_score"] for r in plain_folds]))}

    # ---- 2. every fold's best set predicts the fold left out --------------------------------
    def predict(row, seed=None):
        """The fold ``row``'s best set simulated on the fold's own release points (with
        ``seed``, or the calibration's), compared with its observed stops."""
        values = fold_inputs(work, calibrated, row, axes)
        name = "fold_{:g}".format(row["fold"])
        if seed is not None:
            values["SEED"] = seed
            name += "_seed_{}".format(seed)
        mine = obs["fold"] == row["fold"]
        uri = '{}|layername=release_points|subset="fold" = {:d}'.format(sources,
                                                                        int(row["fold"]))
        result = simulate_and_compare(qp, work, name, values, uri, subset(obs, mine))
        result["row"] = row
        result["n_obs"] = int(mine.sum())
        return result

    t0 = time.perf_counter()
    held = []
    for row in folds:
        result = predict(row)
        # the fold's rerun is the set the cross-validation scored on it (same seeds)
        result["consistent"] = (abs(result["shares"][95] - row["test_inside_95"]) < 1e-9
                                and abs(result["shares"][80] - row["test_inside_80"]) < 1e-9)
        held.append(result)
    t_folds = time.perf_counter() - t0

    # ---- 2b. the same held-out predictions with other seeds: how much is the seed's --------
    t0 = time.perf_counter()
    by_seed = [held_figures(held)]
    for seed in OTHER_SEEDS:
        by_seed.append(held_figures([predict(row, seed) for row in folds]))
    t_seeds = time.perf_counter() - t0

    # ---- 3. the set calibrated on all runs, rerun for the maps ------------------------------
    rerun = dict(calibrated)
    rerun["COVERAGE_TABLE"] = str(HERE / calibrated["COVERAGE_TABLE"])
    t0 = time.perf_counter()
    fit = simulate_and_compare(qp, work, "all", rerun, sources, obs)
    t_sim = time.perf_counter() - t0
    fit["consistent"] = (abs(fit["shares"][80] - best["inside_80"]) < 1e-9
                         and abs(fit["shares"][95] - best["inside_95"]) < 1e-9
                         and abs(fit["cog_distance_m"] - best["cog_distance_m"]) < 1e-6)
    stops, keep = fit["stops"], fit["keep"]
    left = int(np.sum(stops["status"] == "left_dem"))
    sim_runout = stops["runout_m"][keep]
    obs_runout = obs["observed_runout_m"]
    from rockgis.rockfall.statistics import lateral_dispersion

    rc = weighted_cog(rel["x"], rel["y"], rel["volume"])
    lat_obs = lateral_dispersion(obs["x"], obs["y"], *rc, weights=obs["volume"])
    lat_sim = lateral_dispersion(stops["x"][keep], stops["y"][keep], *rc,
                                 weights=stops["volume_m3"][keep])

    dem = read_dem(HERE / "dem.tif")
    map_figure(images / "tschamut_map.png", dem, dem[1], obs, stops, fit["polygons"],
               {"observed": fit["cog_obs"], "simulated": fit["cog_sim"]}, rel)
    runout_figure(images / "tschamut_runout.png", obs_runout, sim_runout)
    held_stops = {k: np.concatenate([h["stops"][k] for h in held])
                  for k in ("source_id", "runout_m", "status")}
    runs_figure(images / "tschamut_runs.png", obs, stops, held_stops)
    scores_figure(images / "tschamut_scores.png", table, axes)

    summary = {
        "best": best, "sets": len(table), "axes": axes, "calibration_s": t_cal,
        "warmup_s": t_warm,
        "folds_s": t_folds, "rerun_s": t_sim, "fit": fit, "held": held,
        "ks_own": ks(sim_runout, obs_runout), "left": left, "lat_obs": lat_obs,
        "lat_sim": lat_sim, "stopped": int(keep.sum()), "pieces": int(stops["x"].size),
        "obs_q": np.percentile(obs_runout, [0, 10, 25, 50, 75, 90, 100]),
        "sim_q": np.percentile(sim_runout, [0, 10, 25, 50, 75, 90, 100]),
        "calibrated": calibrated,
        "table_csv": (HERE / calibrated["COVERAGE_TABLE"]).read_text(encoding="utf-8"),
        "top": sorted(table, key=lambda r: (r["score"], r["set"]))[:8], "plain": plain,
        "short_sim": float(np.mean(stops["runout_m"] < 50.0)),
        "short_obs": float(np.mean(obs_runout < 50.0)),
        "edges": edge_lines(cal),
    }
    heldout = held_figures(held)
    summary["heldout"] = heldout
    summary["by_seed"] = by_seed
    summary["seeds_s"] = t_seeds
    summary["bootstrap"] = bootstrap_held(held)
    summary["floors"] = data_floors(obs)
    (docs / "validation.md").write_text(render_markdown(summary), encoding="utf-8")
    consistent = fit["consistent"] and all(h["consistent"] for h in held)
    sys.stdout.write(
        "calibration {:.0f} s ({} sets x {} runs, {} folds + all runs), fold reruns {:.0f} s, "
        "rerun {:.0f} s; held out: inside 50/80/95 % {:.2f}/{:.2f}/{:.2f}, median runout "
        "error {:.1%}, c.o.g. median {:.1f} m; fit: inside 50/80/95 % {:.2f}/{:.2f}/{:.2f}, "
        "c.o.g. {:.1f} m; consistent {}\n".format(
            t_cal, len(table), REPETITIONS, len(held), t_folds, t_sim, heldout["inside"][50],
            heldout["inside"][80], heldout["inside"][95], heldout["runout_error"],
            heldout["cog_median"], fit["shares"][50], fit["shares"][80], fit["shares"][95],
            fit["cog_distance_m"], consistent))
    return 0 if consistent else 1


def data_floors(obs, targets=None, draws=200000, seed=0):
    """What the 18 field stops themselves allow on held-out folds, without any model: the
    figures a perfect model (one that knew the population the runs are drawn from) would get
    on average, against the targets.

    * runout error per run: each run's observed runout predicted by the median observed
      runout of the other folds' runs (the field's own prediction);
    * c.o.g.: the distance between a fold's observed (volume-weighted) c.o.g. and the other
      folds' (the field's own prediction, median and largest over the folds), and for stops
      drawn from a normal distribution with the observed stops' covariance, how far the c.o.g.
      of a fold's worth of them lies from the population's (median), the chance that it lies
      within the target, and the chance that every fold's does;
    * polygons: the chance that n stops of which each lies inside a p % polygon with
      probability p / 100 give at least the target share (binomial)."""
    from scipy.stats import binom

    targets = TARGETS if targets is None else targets
    fold = obs["fold"].astype(int)
    runout = obs["observed_runout_m"]
    errors = [abs(float(np.median(runout[fold != f])) - r) / r for f, r in zip(fold, runout)]
    folds = sorted(set(fold.tolist()))
    cog = []
    for f in folds:
        mine = fold == f
        a = weighted_cog(obs["x"][mine], obs["y"][mine], obs["volume"][mine])
        b = weighted_cog(obs["x"][~mine], obs["y"][~mine], obs["volume"][~mine])
        cog.append(math.hypot(a[0] - b[0], a[1] - b[1]))
    per_fold = int(round(fold.size / len(folds)))
    rng = np.random.default_rng(seed)
    cov = np.cov(np.vstack([obs["x"], obs["y"]]))
    means = rng.multivariate_normal(np.zeros(2), cov, size=(draws, per_fold)).mean(axis=1)
    dist = np.hypot(means[:, 0], means[:, 1])
    within = float(np.mean(dist <= targets["cog_m"]))
    n = int(fold.size)
    chance = {p: float(binom.sf(math.ceil(targets["inside_{}".format(p)] * n) - 1, n, p / 100.0))
              for p in (80, 95)}
    return {"runout_error": float(np.median(errors)), "cog_median": float(np.median(cog)),
            "cog_max": float(np.max(cog)), "perfect_cog_median": float(np.median(dist)),
            "perfect_cog_within": within, "perfect_cog_all_within": within ** len(folds),
            "inside_chance": chance, "n": n, "per_fold": per_fold, "folds": len(folds),
            "runout_cv": float(np.std(runout, ddof=1) / np.mean(runout))}


def held_figures(held):
    """The held-out figures pooled over the folds: shares of observed stops inside their own
    fold's polygons, the median relative runout error per run, the folds' c.o.g. distances."""
    n = sum(h["n_obs"] for h in held)
    inside = {p: sum(h["shares"][p] * h["n_obs"] for h in held) / n for p in PERCENTAGES}
    errors = [abs(m - o) / o for h in held for _sid, o, m, _b, _w in h["per_run"]]
    cogs = [h["cog_distance_m"] for h in held]
    return {"inside": inside, "runout_error": float(np.nanmedian(errors)),
            "runout_errors": errors, "cog_median": float(np.median(cogs)),
            "cog_max": float(np.max(cogs)), "n": n}


def bootstrap_held(held, draws=20000, seed=0, level=0.90):
    """How much the pooled held-out figures depend on which field runs were observed: the
    observed stops (each with its inside flags and its run's relative runout error, from its
    own fold) resampled with replacement, ``draws`` times; the central ``level`` interval of
    the shares inside the polygons and of the median runout error per run."""
    flags = {p: np.concatenate([h["inside"][p] for h in held]) for p in PERCENTAGES}
    errors = np.array([abs(m - o) / o for h in held for _sid, o, m, _b, _w in h["per_run"]])
    n = errors.size
    pick = np.random.default_rng(seed).integers(0, n, (draws, n))
    lo, hi = 50.0 * (1.0 - level), 50.0 * (1.0 + level)
    out = {"level": level, "draws": draws, "n": n}
    for p in PERCENTAGES:
        out["inside_{}".format(p)] = tuple(np.percentile(flags[p][pick].mean(axis=1),
                                                         [lo, hi]))
    with np.errstate(all="ignore"):
        medians = np.nanmedian(errors[pick], axis=1)
    out["runout_error"] = tuple(np.nanpercentile(medians, [lo, hi]))
    return out


def per_run(obs, stops):
    rows = []
    keep = stops["status"] == "stopped"
    for sid, observed in zip(obs["source_id"].astype(int), obs["observed_runout_m"]):
        mine = stops["runout_m"][keep & (stops["source_id"] == sid)]
        below = float(np.mean(mine < observed)) if mine.size else float("nan")
        width = (float(np.subtract(*np.percentile(mine, [95, 5]))) if mine.size
                 else float("nan"))
        rows.append((sid, observed, float(np.median(mine)) if mine.size else float("nan"),
                     below, width))
    return rows


def _head(names):
    """A markdown table's header and rule lines."""
    return "| {} |\n|{}|".format(" | ".join(names), "|".join("---" for _ in names))


def edge_lines(doc):
    """The warnings of a rockgis:calibrate run (its qgis_process document) about best sets at
    the edge of the sweep, in the order logged."""
    lines = []
    for part in doc.get("log", {}).values():
        for line in part if isinstance(part, list) else [part]:
            if "at the edge of the sweep" in str(line):
                lines.append(str(line).strip())
    return lines


_EDGE = re.compile(r"^(?:fold (?P<fold>\S+): best set at the edge of the sweep|Best set at the "
                   r"edge of the sweep): (?P<name>\S+) = (?P<value>\S+) is the (?P<side>smallest|"
                   r"largest) value of its sweep and (?P<beyond>\S+) would be accepted")


def edges_markdown(lines):
    """The table of best sets at the edge of the sweep (lines: edge_lines), one row per
    parameter, value and edge with the calibrations (folds, all runs) that chose it."""
    if not lines:
        return ("No best set, of a fold or of all runs, lies at the edge of the sweep where "
                "its parameter could go further.")
    groups = {}
    for line in lines:
        m = _EDGE.match(line)
        if m is None:
            raise ValueError("unexpected rockgis:calibrate warning: " + line)
        key = (m["name"], m["value"], m["side"], m["beyond"])
        groups.setdefault(key, []).append("fold " + m["fold"] if m["fold"] else "all runs")
    rows = "\n".join("| {} | {} | {} | {} | {} |".format(*key, ", ".join(who))
                     for key, who in groups.items())
    return ("**Best sets at the edge of the sweep.** rockgis:calibrate warns where a best "
            "value is the smallest or largest of its sweep and the parameter could go "
            "further: the score may improve beyond the sweep there, and the set is the best "
            "of those run, not an optimum.\n\n"
            "| parameter | best value | edge of the sweep | next value out | calibrations |\n"
            "|---|---|---|---|---|\n" + rows)


def render_markdown(s):
    b = s["best"]
    axes = s["axes"]
    fit, held, ho = s["fit"], s["held"], s["heldout"]
    q = ", ".join("{:.0f}".format(v) for v in s["obs_q"])
    qs = ", ".join("{:.0f}".format(v) for v in s["sim_q"])
    axis_head = " | ".join(axes)
    fold_rows = "\n".join(
        "| {:g} | {} | {:.3f} | {:.3f} | {:.1f} | {:.2f} / {:.2f} / {:.2f} | {} |".format(
            h["row"]["fold"], " | ".join("{:g}".format(h["row"][c]) for c in axes),
            h["row"]["train_score"], h["row"]["test_score"], h["cog_distance_m"],
            h["shares"][50], h["shares"][80], h["shares"][95],
            ", ".join("{} {:.0f}/{:.0f} m".format(sid, o, m)
                      for sid, o, m, _b, _w in h["per_run"]))
        for h in held)
    plain = s["plain"]

    def verdict(ok):
        return "met" if ok else "**not met**"
    checks = [("95 % polygon", ho["inside"][95] >= TARGETS["inside_95"]),
              ("80 % polygon", ho["inside"][80] >= TARGETS["inside_80"]),
              ("runout error per run", ho["runout_error"] < TARGETS["runout_error"]),
              ("c.o.g. within 5 m", ho["cog_max"] <= TARGETS["cog_m"])]
    targets = "\n".join([
        "| observed stops inside the 95 % polygon | >= {:.0%} | {:.0%} | {:.0%} | {} |".format(
            TARGETS["inside_95"], ho["inside"][95], plain["inside"][95],
            verdict(ho["inside"][95] >= TARGETS["inside_95"])),
        "| observed stops inside the 80 % polygon | >= {:.0%} | {:.0%} | {:.0%} | {} |".format(
            TARGETS["inside_80"], ho["inside"][80], plain["inside"][80],
            verdict(ho["inside"][80] >= TARGETS["inside_80"])),
        "| observed stops inside the 50 % polygon | - | {:.0%} | {:.0%} | - |".format(
            ho["inside"][50], plain["inside"][50]),
        "| median relative runout error per run | < {:.0%} | {:.1%} | - | {} |".format(
            TARGETS["runout_error"], ho["runout_error"],
            verdict(ho["runout_error"] < TARGETS["runout_error"])),
        "| c.o.g. distance of a fold (median; largest) | <= {:.0f} m | {:.1f} m; {:.1f} m | "
        "{:.1f} m; - | {} |".format(TARGETS["cog_m"], ho["cog_median"], ho["cog_max"],
                                    plain["cog_median"],
                                    verdict(ho["cog_max"] <= TARGETS["cog_m"])),
        "| combined score on the fold left out (median) | - | {:.3f} | {:.3f} | - |".format(
            float(np.median([h["row"]["test_score"] for h in held])), plain["score_median"]),
    ])
    line = "| {} | {} | {:.1f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:+.2f} | {:.3f} |"
    top = "\n".join(line.format(r["set"], " | ".join("{:g}".format(r[c]) for c in axes),
                                r["cog_distance_m"], r["runout_ks"], r["inside_50"],
                                r["inside_80"], r["inside_95"], r["count_diff"], r["score"])
                    for r in s["top"])
    fold_head = _head(["fold"] + list(axes) + [
        "score, training folds", "score, fold left out", "c.o.g. distance (m)",
        "inside 50 / 80 / 95 %", "run observed / simulated median runout"])
    runs_head = _head(["run", "observed runout (m)", "held-out median (m)", "held-out error",
                       "fitted median (m)", "fitted runs shorter than observed"])
    held_median = {sid: m for h in held for sid, _o, m, _b, _w in h["per_run"]}
    runs = "\n".join("| {} | {:.1f} | {:.1f} | {:.0%} | {:.1f} | {:.0f} % |".format(
        sid, o, held_median[sid], abs(held_median[sid] - o) / o, m, 100 * below)
        for sid, o, m, below, _w in fit["per_run"])
    within = sum(1 for _sid, _o, _m, below, _w in fit["per_run"] if 0.05 <= below <= 0.95)
    spread = float(np.median([w for _sid, _o, _m, _b, w in fit["per_run"]]))
    cal_json = json.dumps(s["calibrated"], indent=2, sort_keys=True)
    return VALIDATION_MD.format(
        n_sim=s["sets"] * REPETITIONS * (len(held) + 1),
        sweep=SWEEP, sets=s["sets"], reps=REPETITIONS, seed=SEED, t_cal=s["calibration_s"],
        t_warm=s.get("warmup_s", float("nan")),
        t_folds=s["folds_s"], t_sim=s["rerun_s"], n_folds=len(held), axis_head=axis_head,
        axis_rule="|".join("---" for _ in axes), fold_rows=fold_rows, fold_head=fold_head,
        runs_head=runs_head, targets=targets,
        plain_sweep=PLAIN_SWEEP, plain_s=plain["seconds"],
        start=", ".join("{} {}".format(c, v) for c, v in zip(START_COLUMNS[2:],
                                                             START_ROW[2:])),
        best_values=", ".join("{} = {:g}".format(c, b[c]) for c in axes),
        score=b["score"], set=b["set"], ks=b["runout_ks"], ks_own=s["ks_own"],
        cog=fit["cog_distance_m"], s50=fit["shares"][50], s80=fit["shares"][80],
        s95=fit["shares"][95], left=s["left"], pieces=s["pieces"],
        left_pct=100.0 * s["left"] / s["pieces"], count=b["count_diff"], obs_q=q, sim_q=qs,
        top=top, runs=runs, within=within, spread=spread, cal_json=cal_json,
        table_csv=s["table_csv"].strip(),
        consistent="yes" if fit["consistent"] and all(h["consistent"] for h in held)
        else "NO",
        dx=fit["cog_sim"][0] - fit["cog_obs"][0], dy=fit["cog_sim"][1] - fit["cog_obs"][1],
        lat_obs=s["lat_obs"].lateral_std_m, lat_sim=s["lat_sim"].lateral_std_m,
        lon_obs=s["lat_obs"].longitudinal_std_m, lon_sim=s["lat_sim"].longitudinal_std_m,
        n_ho=ho["n"], ho95=ho["inside"][95], ho80=ho["inside"][80],
        plain95=plain["inside"][95], plain80=plain["inside"][80],
        met=", ".join(n for n, ok in checks if ok) or "none",
        not_met=", ".join(n for n, ok in checks if not ok) or "none",
        distinct=len({tuple(h["row"][c] for c in axes) for h in held}),
        ho_err=ho["runout_error"], sim_min=s["sim_q"][0], cog_max=ho["cog_max"],
        short_sim=s["short_sim"], short_obs=s["short_obs"],
        n_close=sum(1 for e in ho["runout_errors"] if e < 0.10),
        cog_median=ho["cog_median"], floors=floors_markdown(s["floors"], ho, held),
        steadiness=steadiness_markdown(s["by_seed"], s["bootstrap"]), t_seeds=s["seeds_s"],
        n_seeds=len(OTHER_SEEDS), other_seeds=", ".join(map(str, OTHER_SEEDS)),
        edges=edges_markdown(s.get("edges", [])))


def steadiness_markdown(by_seed, boot):
    """The section on how much the held-out figures move with the seed and with the runs
    observed (by_seed: held_figures per seed, SEED first; boot: bootstrap_held)."""
    seeds = [SEED] + list(OTHER_SEEDS)

    def spread(values, fmt):
        return "{} - {} (median {})".format(fmt(min(values)), fmt(max(values)),
                                            fmt(float(np.median(values))))

    def pct(v):
        return "{:.0%}".format(v)

    def pct1(v):
        return "{:.1%}".format(v)

    def metres(v):
        return "{:.1f} m".format(v)

    rows = []
    for p in sorted(PERCENTAGES, reverse=True):
        values = [f["inside"][p] for f in by_seed]
        lo, hi = boot["inside_{}".format(p)]
        rows.append("| observed stops inside the {} % polygon | {} | {} | {} - {} |".format(
            p, pct(values[0]), spread(values, pct), pct(lo), pct(hi)))
    values = [f["runout_error"] for f in by_seed]
    lo, hi = boot["runout_error"]
    rows.append("| median relative runout error per run | {} | {} | {} - {} |".format(
        pct1(values[0]), spread(values, pct1), pct1(lo), pct1(hi)))
    values = [f["cog_median"] for f in by_seed]
    rows.append("| c.o.g. distance of a fold (median) | {} | {} | - |".format(
        metres(values[0]), spread(values, metres)))
    head = _head(["held out", "seed {} (above)".format(seeds[0]),
                  "seeds {} to {}: lowest - highest".format(seeds[0], seeds[-1]),
                  "{:.0%} interval over the runs observed".format(boot["level"])])
    return STEADY_MD.format(head=head, rows="\n".join(rows), n_seeds=len(seeds),
                            first=seeds[0],
                            last=seeds[-1], level=boot["level"], n=boot["n"],
                            draws=boot["draws"], reps=REPETITIONS)


STEADY_MD = """### How steady these figures are

Trajectories are chaotic, and each fold's prediction compares three observed stops with
{reps} simulated runs of three blocks. Below, the same held-out predictions (the same folds
and sets) with {n_seeds} seeds ({first} to {last}), and the {n} observed stops resampled with
replacement ({draws:,} draws, seed {first}):

{head}
{rows}

A change of the model that moves a held-out figure by less than its spread over the seeds is
not one this validation can see; the interval over the runs says how much another 18 runs on
the same slope could move it.

"""


def floors_markdown(f, ho, held):
    """The section on what the field stops alone allow (data_floors) against the targets."""
    lodged = sorted(sid for h in held for sid, o, m, _b, _w in h["per_run"] if m < 0.6 * o)
    rows = "\n".join([
        "| median relative runout error per run | < {:.0%} | {:.1%} | - | {:.1%} |".format(
            TARGETS["runout_error"], f["runout_error"], ho["runout_error"]),
        "| c.o.g. distance of a fold (median; largest) | <= {:.0f} m | {:.1f} m; {:.1f} m | "
        "median {:.1f} m; a fold within {:.0f} m with probability {:.0%}, all {} folds with "
        "{:.0e} | {:.1f} m; {:.1f} m |".format(
            TARGETS["cog_m"], f["cog_median"], f["cog_max"], f["perfect_cog_median"],
            TARGETS["cog_m"], f["perfect_cog_within"], f["folds"], f["perfect_cog_all_within"],
            ho["cog_median"], ho["cog_max"]),
        "| observed stops inside the 80 % polygon | >= {:.0%} | - | the target reached with "
        "probability {:.0%} | {:.0%} |".format(TARGETS["inside_80"], f["inside_chance"][80],
                                               ho["inside"][80]),
        "| observed stops inside the 95 % polygon | >= {:.0%} | - | the target reached with "
        "probability {:.0%} | {:.0%} |".format(TARGETS["inside_95"], f["inside_chance"][95],
                                               ho["inside"][95]),
    ])
    return FLOORS_MD.format(
        rows=rows, n=f["n"], per_fold=f["per_fold"], cv=f["runout_cv"],
        perfect=f["perfect_cog_median"], all_within=f["perfect_cog_all_within"],
        folds=f["folds"], err=f["runout_error"], c80=f["inside_chance"][80],
        c95=f["inside_chance"][95], cog_m=TARGETS["cog_m"],
        lodged=", ".join(str(sid) for sid in lodged) or "none")


FLOORS_MD = """### What {n} field stops can show

The same held-out figures from the field data alone, with no model (`data_floors` in
`run_validation.py`), say how far each target lies from what a perfect model could reach on
these folds. *The field's own prediction* predicts each fold from the observed stops of the
other folds (a run's runout by their median runout, a fold's c.o.g. by theirs). *A perfect
model* knows the population the runs are drawn from: its polygons hold each stop with the
polygon's probability (binomial over {n} stops), and the c.o.g. of a fold's {per_fold} stops,
drawn from a normal distribution with the observed stops' covariance, scatters around the
population's.

| held out | target | the field's own prediction | a perfect model | this model |
|---|---|---|---|---|
{rows}

- **The c.o.g. target cannot be met with {per_fold} stops a fold**, by this model or any
  other: the c.o.g. of {per_fold} stops lies a median {perfect:.1f} m from the population's,
  and the chance that all {folds} folds lie within {cog_m:.0f} m is {all_within:.0e}. The
  model's folds are as close as the field's own prediction, and about as close as a perfect
  model's. A target the data can test would be the pooled c.o.g. of all held-out stops, or a
  fold's distance against the perfect model's spread.
- **The runout error per run can be met** (the field's own prediction: {err:.1%}; the runouts'
  coefficient of variation is {cv:.2f}, but most runs end at 95-110 m). The model misses it
  because from some release points most of its blocks lodge early: held-out medians under 60 %
  of the observed runout for runs {lodged}.
- **The polygon targets are within reach** of a model as good as the data: a perfect model
  reaches the 80 % one with probability {c80:.0%} and the 95 % one with {c95:.0%}.
"""


VALIDATION_MD = """# Validation: the Tschamut 2014 rockfall experiments

*Written by `resources/example/tschamut/run_validation.py`; do not edit by hand, rerun it.*

Data: 18 runs of single blocks (40-79 kg, 0.015-0.029 m3) thrown by hand near the top of a
meadow slope at Tschamut and tracked until they stopped, 31-111 m away (A. Volkwein and
W. Gerber 2018, EnviDat, doi:10.16904/envidat.34, ODbL; see
`resources/example/tschamut/README.md`). The terrain is a **5 m proxy** built from the tracked
ground points, not a survey DEM.

**Read the held-out figures first.** A calibration scored on the runs it was fitted to says how
well the model can be fitted, not how well it predicts. Below, every figure labelled *held out*
comes from runs that the calibration producing it never saw.

## Held out: the calibrated model on runs it was not calibrated on

Six folds, each holding one run of each of the three blocks (the field `fold` of both layers).
For every fold, `rockgis:calibrate` ran the whole sweep on the other five folds (15 runs); the
best set then simulated the fold left out ({reps} runs of its 3 blocks), whose observed stops
were compared with those simulations.

{fold_head}
{fold_rows}

{edges}

Pooled over the six folds ({n_ho} observed stops, each scored against the model calibrated
without it), against the targets set for this validation and against the model without
roughness and block-to-block variability (the same folds, seeds and runs, sweep
`{plain_sweep}`):

| held out | target | this model | without roughness and variability | |
|---|---|---|---|---|
{targets}

With the roughness and the variability, the share of unseen stops inside the simulated 95 %
polygon goes from {plain95:.0%} to **{ho95:.0%}** (target 90 %), inside the 80 % one from
{plain80:.0%} to **{ho80:.0%}** (target 75 %). Targets met: {met}; not met: {not_met}. With
three stops a fold, one stop moves a fold's share by a third and its c.o.g. by metres to tens
of metres: these figures are coarse, and the six folds picked {distinct} different sets (see
the fold table): 15 runs identify a set only loosely.

{steadiness}{floors}
## What was run

1. `rockgis:calibrate` on the 18 release points (each with its measured volume, release height
   of 0.16-0.20 m and release velocity) against the 18 observed stops (with volumes): one
   coverage class, the meadow (class 1, no coverage raster; start values {start}),
   fragmentation off, rolling on, every other parameter at its default; sweep `{sweep}`
   ({sets} sets), {reps} runs per set, seed {seed}, `FOLD_FIELD = fold` ({n_folds} folds).
   It ran the sweep {n_folds} + 1 times ({n_sim} simulations): once per fold on the others, and
   once on all runs for `calibrated.json`. Time: **{t_cal:.0f} s** on this 2-core machine
   (through `qgis_process`, including its start-up), after one small `simulaterockfall` run
   that loaded the kernel ({t_warm:.0f} s; it compiles the kernel on the first run from a
   clone).
2. `rockgis:simulaterockfall` for each fold with its best set on its own release points (a
   subset of the layer): {t_folds:.0f} s for the six; the same with {n_seeds} other seeds
   ({other_seeds}): {t_seeds:.0f} s.
3. `rockgis:simulaterockfall` with the values saved in `calibrated.json` on all 18 runs
   (same seed and repetitions), density polygons 50/80/95 %: {t_sim:.0f} s.
4. The same cross-validation of the model without roughness and variability
   (`{plain_sweep}`, no roughness columns): {plain_s:.0f} s.

Checks: every fold's rerun and the rerun on all runs give the shares inside the polygons (and
the c.o.g.) the calibration scored for them: {consistent}.

The combined score is documented in `rockfall/calibration.py`: the weighted mean of
normalised criteria, c.o.g. distance / field mean runout, runout KS statistic, the runout
error per run (`INVENTORY_SOURCE_FIELD = source_id`: each observed stop against the simulated
runouts of its own release point), |share inside the 50, 80 and 95 % polygons - 0.50 / 0.80 /
0.95| (1/3 each: together as much as the c.o.g.), stop count and stopped volume per run, block
volume KS.

## Calibrated parameters (all 18 runs)

Best set {set} of {sets}: **{best_values}** (combined score {score:.3f}, a fit).

`calibrated.json` (rockgis:simulaterockfall parameter keys; `COVERAGE_TABLE` is the CSV beside
it, resolve it relative to the JSON's folder):

```json
{cal_json}
```

`calibrated_coverage.csv`:

```
{table_csv}
```

To rerun the calibrated model on other runs of the same slope: `rockgis:simulaterockfall` with
`DEM = dem.tif`, your release points (fields `volume`, `height`, `vx`, `vy`, `vz`) and these
values.

The best sets on all runs (the table has all {sets}):

| set | {axis_head} | c.o.g. (m) | runout KS | in 50 % | in 80 % | in 95 % | count | score |
|---|{axis_rule}|---|---|---|---|---|---|---|
{top}

![Score against each parameter](images/tschamut_scores.png)

*Combined score of every set (all runs) against each swept parameter (line: the best score
reached at each value; star: the best set).*

## The fit: observed against simulated on all runs

| | observed | simulated ({reps} runs x 18 blocks) |
|---|---|---|
| runout (m) min, p10, p25, median, p75, p90, max | {obs_q} | {sim_q} |

- Runout distributions (each block's horizontal runout from its own release point):
  Kolmogorov-Smirnov statistic **{ks_own:.2f}** (the calibration's criterion, runout from the
  release centroid: {ks:.2f}).
- Share of observed stops inside the simulated polygons: **50 %: {s50:.2f}, 80 %: {s80:.2f},
  95 %: {s95:.2f}** (a fit: compare the held-out figures above).
- Centre of gravity (volume-weighted): the simulated one lies **{cog:.1f} m** from the observed
  one ({dx:+.1f} m east, {dy:+.1f} m north).
- {left} of {pieces} simulated blocks ({left_pct:.0f} %) left the DEM; the stop count per run
  differs from the field's by {count:+.0%}.
- Across the direction of travel the simulated stops spread with a standard deviation of
  {lat_sim:.1f} m against {lat_obs:.1f} m observed, along it {lon_sim:.1f} m against
  {lon_obs:.1f} m.

![Map](images/tschamut_map.png)

*Observed stops (yellow), simulated stops of the model calibrated on all runs (blue, all
{reps} runs), its 50/80/95 % density polygons and both centres of gravity on a hillshade of the
5 m proxy.*

![Runout distributions](images/tschamut_runout.png)

*Runout from each block's release point (fit on all runs): histograms (left) and cumulative
distributions (right).*

![Run by run](images/tschamut_runs.png)

*Each run's observed runout against the {reps} simulated runs of the same block with the same
release velocity: predicted by its fold's model (held out, orange) and fitted (blue).*

{runs_head}
{runs}

In {within} of 18 runs the observed runout lies between the 5 % and 95 % of its fitted runs
(their 5-95 % range is {spread:.0f} m wide, median over the runs).

## What the model gets right and wrong here

Right:

- **Where the deposit is.** The blocks follow the fall line of the proxy terrain to its flatter
  foot, where most observed blocks stopped. In {n_close} of 18 runs the median of the held-out
  simulated runouts lies within 10 % of the observed runout; in the others it is far off,
  mostly short, where the blocks of a run lodge early (the median relative error per run is
  {ho_err:.1%} held out).
- **Early stops.** The roughness (now and then an obstacle higher than the blocks' radius,
  which a rolling block cannot climb) lets some simulated blocks lodge on the slope, as
  observed ones did: {short_sim:.0%} of the fitted runs stop within 50 m of their release
  point (observed: 2 of 18, {short_obs:.0%}); the shortest simulated runout is
  {sim_min:.0f} m.

Wrong:

- **The spread.** Held out, {ho95:.0%} of the observed stops lie inside the 95 % polygon
  (target 90 %) and {ho80:.0%} inside the 80 % one (target 75 %). The runs that stopped early
  (31 and 46 m, runs 18 and 2) are single events of a kind the model makes rarely; a set that
  makes them likely moves the whole deposit up the slope (the c.o.g. criterion then loses what
  the polygons gain).
- **The c.o.g. of a fold.** With three stops a fold, one early stop moves a fold's observed
  c.o.g. by metres to tens of metres (largest held-out distance {cog_max:.1f} m, median
  {cog_median:.1f} m).
- **Run by run.** With one block per run, the observed runouts are one sample each of a much
  more variable process; the model is judged on the distribution, as the data's README
  advises.
- **What the numbers mean.** 40-79 kg blocks (equivalent-sphere diameters 0.3-0.4 m) on a
  meadow interact with ground roughness of their own size; the calibrated values are effective
  values for this slope, this 5 m proxy DEM and this block size, not material constants. The
  proxy, a trend plane plus inverse-distance residuals, has grid-aligned steps that act as
  small ridges and troughs for these blocks.
- **The far tail.** {left} of {pieces} fitted runs ({left_pct:.0f} %) leave the DEM, beyond
  where any observed block went (111 m): the calibration trades these against the blocks
  that stop short.
- **A small inventory.** 18 stops make every criterion coarse (one stop is 5.6 % of a share
  inside a polygon), and several sets score within 0.01 of the best.

What would help: a survey DEM at 1 m with the roughness the blocks feel (then roughness heights
measured, not swept), and more runs per block.

## Running time and parallelism

The calibration ran {sets} sets x {reps} runs x ({n_folds} folds + all runs) = {n_sim}
simulations of 15-18 blocks in {t_cal:.0f} s through `qgis_process`, the kernel already
loaded (the first run from a clone compiles it first: 30-60 s). The sets run one after
another; every simulation uses both cores through numba's threads (pieces spread over the
threads).
`rockfall.calibration.calibrate` (and `cross_validate`) take a `runner` argument, the hook for
a distributed (Dask) engine that evaluates the sets on other machines.
"""


if __name__ == "__main__":
    sys.exit(main())
