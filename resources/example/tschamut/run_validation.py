"""RockGIS validation on the Tschamut 2014 experiments: calibration, rerun, figures, report.

Run from any clone of the repository (about two minutes on two cores)::

    QT_QPA_PLATFORM=offscreen /usr/bin/python3 resources/example/tschamut/run_validation.py

Steps, all through ``qgis_process`` as a user would run them (the private environment of
``tests/support/qgis_process_runner.py``, the code the tests and the demo use):

1. ``rockgis:calibrate`` on the 18 runs (``release_points.gpkg``: one block each with its own
   volume, release height and velocity) against the observed stops (``observed_stops.gpkg``,
   volumes known): one coverage class (1, the meadow; no coverage raster) whose rn, rt and
   rolling friction are swept (:data:`SWEEP`), fragmentation off (40-79 kg blocks do not
   break), :data:`REPETITIONS` runs per set, seed :data:`SEED`. Its BEST_PARAMETERS output is
   written as ``calibrated.json`` with ``calibrated_coverage.csv`` beside it;
2. ``rockgis:simulaterockfall`` with the values of ``calibrated.json`` (the same seed and
   repetitions, so the stops are those the calibration scored), with density polygons of
   50, 80 and 95 %;
3. the comparison: runout distributions (each block's runout from its own release point,
   observed against simulated), the share of observed stops inside the 50/80/95 % polygons
   and the distance between the volume-weighted centres of gravity;
4. ``docs/validation.md`` and ``docs/images/tschamut_*.png`` (map, runouts, run by run, scores).

A check ties steps 1 and 2 together: the shares inside the 80 and 95 % polygons of the rerun
must equal the calibration table's row of the best set (same seeds, same density code).
"""

import argparse
import json
import math
import pathlib
import runpy
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO_ROOT = HERE.parent.parent.parent

#: The swept parameters of the meadow (class 1): 3 x 7 x 6 = 126 sets.
SWEEP = "rn[1]:0.1:0.5:0.2; rt[1]:0.65:0.95:0.05; friction[1]:0.2:0.45:0.05"
REPETITIONS = 20
SEED = 1

#: The meadow's start values (all three are swept; the CSV only declares the class).
START_ROW = (1, "meadow", 0.3, 0.7, 0.4)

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


def inside_share(wkb, x, y):
    from osgeo import ogr

    geom = ogr.CreateGeometryFromWkb(wkb)
    inside = 0
    for px, py in zip(x, y):
        point = ogr.Geometry(ogr.wkbPoint)
        point.AddPoint_2D(float(px), float(py))
        inside += bool(geom.Contains(point))
    return inside / len(x)


def read_table(path):
    """The calibration table (gpkg, no geometry) as a list of dicts."""
    from osgeo import ogr

    ds = ogr.Open(str(path))
    rows = [f.items() for f in ds.GetLayer(0)]
    ds = None
    return sorted(rows, key=lambda r: r["set"])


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


def runs_figure(path, obs, sim):
    fig = _figure((10.0, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    ids = obs["source_id"].astype(int)
    keep = sim["status"] == "stopped"
    data = [sim["runout_m"][keep & (sim["source_id"] == s)] for s in ids]
    ax.boxplot(data, positions=np.arange(ids.size), widths=0.6, showfliers=True,
               flierprops={"markersize": 3})
    ax.plot(np.arange(ids.size), obs["observed_runout_m"], "o", color="black",
            markerfacecolor="yellow", label="observed")
    ax.set_xticks(np.arange(ids.size))
    ax.set_xticklabels([str(s) for s in ids])
    ax.set_xlabel("Run (source_id)")
    ax.set_ylabel("Runout (m)")
    ax.set_title("Run by run: observed runout and the {} simulated runs of the calibrated "
                 "model".format(REPETITIONS), fontsize="medium")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3, axis="y")
    _save(fig, path)


def scores_figure(path, table):
    fig = _figure((10.0, 3.8))
    score = np.array([r["score"] for r in table])
    best = int(np.argmin(score))
    for k, (column, label) in enumerate((("rn_1", "rn (meadow)"), ("rt_1", "rt (meadow)"),
                                         ("friction_1", "rolling friction (meadow)"))):
        ax = fig.add_subplot(1, 3, k + 1)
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


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--docs", default=str(REPO_ROOT / "docs"),
                        help="folder of validation.md and images/ (default: %(default)s)")
    args = parser.parse_args(argv)
    register_package()
    from rockgis_dev.qgis_process_runner import QgisProcess

    docs = pathlib.Path(args.docs)
    images = docs / "images"
    images.mkdir(parents=True, exist_ok=True)
    work = pathlib.Path(tempfile.mkdtemp(prefix="rockgis_tschamut_"))
    start_table = work / "meadow.csv"
    from rockgis.rockfall.coverage import COLUMNS
    start_table.write_text(",".join(COLUMNS) + "\n" + ",".join(map(str, START_ROW)) + "\n",
                           encoding="utf-8")
    qp = QgisProcess(str(work / "qgis_process"), plugin_source=REPO_ROOT)
    qp.enable()

    common = {"DEM": str(HERE / "dem.tif"), "SOURCES": str(HERE / "release_points.gpkg"),
              "DEFAULT_CLASS": 1, "FRAGMENTATION": False}
    t0 = time.perf_counter()
    cal = qp.run("calibrate", **common, COVERAGE_TABLE=str(start_table),
                 INVENTORY=str(HERE / "observed_stops.gpkg"), INVENTORY_VOLUME_FIELD="volume",
                 SWEEP=SWEEP, REPETITIONS=REPETITIONS, SEED=SEED,
                 TABLE=str(work / "table.gpkg"), BEST_PARAMETERS=str(HERE / "calibrated.json"),
                 REPORT=str(work / "report.html"))
    t_cal = time.perf_counter() - t0
    table = read_table(cal["results"]["TABLE"].split("|")[0])
    best = min(table, key=lambda r: (r["score"], r["set"]))

    calibrated = json.loads((HERE / "calibrated.json").read_text(encoding="utf-8"))
    rerun = dict(calibrated)
    rerun["COVERAGE_TABLE"] = str(HERE / calibrated["COVERAGE_TABLE"])
    t0 = time.perf_counter()
    sim = qp.run("simulaterockfall", DEM=common["DEM"], SOURCES=common["SOURCES"], **rerun,
                 DENSITY_PERCENTAGES=",".join(str(p) for p in PERCENTAGES),
                 STOP_POINTS=str(work / "stops.gpkg"),
                 DENSITY_POLYGONS=str(work / "polygons.gpkg"),
                 PASSAGE_FREQUENCY=str(work / "passage.tif"),
                 KINETIC_ENERGY=str(work / "energy.tif"), PASSING_HEIGHT=str(work / "h.tif"),
                 REACH_PROBABILITY=str(work / "reach.tif"))
    t_sim = time.perf_counter() - t0

    obs = read_points(HERE / "observed_stops.gpkg", ["source_id", "volume",
                                                     "observed_runout_m"])
    rel = read_points(HERE / "release_points.gpkg", ["source_id", "volume"])
    stops = read_points(sim["results"]["STOP_POINTS"].split("|")[0],
                        ["source_id", "run", "volume_m3", "runout_m", "status"])
    stops["status"] = np.asarray(stops["status"])
    polygons = read_polygons(sim["results"]["DENSITY_POLYGONS"].split("|")[0])
    keep = stops["status"] == "stopped"
    left = int(np.sum(stops["status"] == "left_dem"))
    shares = {p: inside_share(polygons[float(p)][1], obs["x"], obs["y"]) for p in PERCENTAGES}
    cog_obs = weighted_cog(obs["x"], obs["y"], obs["volume"])
    cog_sim = weighted_cog(stops["x"][keep], stops["y"][keep], stops["volume_m3"][keep])
    cog_dist = math.hypot(cog_obs[0] - cog_sim[0], cog_obs[1] - cog_sim[1])
    sim_runout = stops["runout_m"][keep]
    obs_runout = obs["observed_runout_m"]
    ks_own = ks(sim_runout, obs_runout)
    from rockgis.rockfall.statistics import lateral_dispersion

    rc = weighted_cog(rel["x"], rel["y"], rel["volume"])
    lat_obs = lateral_dispersion(obs["x"], obs["y"], *rc, weights=obs["volume"])
    lat_sim = lateral_dispersion(stops["x"][keep], stops["y"][keep], *rc,
                                 weights=stops["volume_m3"][keep])
    far = stops["runout_m"][stops["status"] == "left_dem"]
    # the rerun reproduces the scored set (same seeds, same density regions)
    consistent = (abs(shares[80] - best["inside_80"]) < 1e-9
                  and abs(shares[95] - best["inside_95"]) < 1e-9
                  and abs(cog_dist - best["cog_distance_m"]) < 1e-6)

    dem = read_dem(HERE / "dem.tif")
    map_figure(images / "tschamut_map.png", dem, dem[1], obs, stops, polygons,
               {"observed": cog_obs, "simulated": cog_sim}, rel)
    runout_figure(images / "tschamut_runout.png", obs_runout, sim_runout)
    runs_figure(images / "tschamut_runs.png", obs, stops)
    scores_figure(images / "tschamut_scores.png", table)

    summary = {
        "best": best, "sets": len(table), "calibration_s": t_cal, "rerun_s": t_sim,
        "shares": shares, "cog_distance_m": cog_dist, "cog_obs": cog_obs, "cog_sim": cog_sim,
        "ks_own": ks_own, "left": left, "lat_obs": lat_obs, "lat_sim": lat_sim,
        "far": ((float(far.min()), float(far.max())) if far.size
                else (float("nan"), float("nan"))), "stopped": int(keep.sum()),
        "pieces": int(stops["x"].size), "consistent": consistent,
        "obs_q": np.percentile(obs_runout, [0, 10, 25, 50, 75, 90, 100]),
        "sim_q": np.percentile(sim_runout, [0, 10, 25, 50, 75, 90, 100]),
        "calibrated": calibrated,
        "table_csv": (HERE / calibrated["COVERAGE_TABLE"]).read_text(encoding="utf-8"),
        "top": sorted(table, key=lambda r: (r["score"], r["set"]))[:8],
        "per_run": per_run(obs, stops),
    }
    (docs / "validation.md").write_text(render_markdown(summary), encoding="utf-8")
    sys.stdout.write("calibration {:.0f} s ({} sets x {} runs), rerun {:.0f} s; best set {}: "
                     "rn {:g}, rt {:g}, friction {:g}, score {:.3f}; inside 50/80/95 % "
                     "{:.2f}/{:.2f}/{:.2f}; c.o.g. {:.1f} m; consistent {}\n".format(
                         t_cal, len(table), REPETITIONS, t_sim, best["set"], best["rn_1"],
                         best["rt_1"], best["friction_1"], best["score"], shares[50],
                         shares[80], shares[95], cog_dist, consistent))
    return 0 if consistent else 1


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


def render_markdown(s):
    b = s["best"]
    q = ", ".join("{:.0f}".format(v) for v in s["obs_q"])
    qs = ", ".join("{:.0f}".format(v) for v in s["sim_q"])
    top = "\n".join("| {set} | {rn_1:.2f} | {rt_1:.2f} | {friction_1:.2f} | {cog_distance_m:.1f} "
                    "| {runout_ks:.2f} | {inside_50:.2f} | {inside_80:.2f} | {inside_95:.2f} | "
                    "{count_diff:+.2f} | {score:.3f} |".format(**r) for r in s["top"])
    runs = "\n".join("| {} | {:.1f} | {:.1f} | {:.0f} % |".format(sid, o, m, 100 * below)
                     for sid, o, m, below, _w in s["per_run"])
    spread = float(np.median([w for _sid, _o, _m, _b, w in s["per_run"]]))
    within = sum(1 for _sid, _o, _m, below, _w in s["per_run"] if 0.05 <= below <= 0.95)
    cal_json = json.dumps(s["calibrated"], indent=2, sort_keys=True)
    return VALIDATION_MD.format(
        n_sim=s["sets"] * REPETITIONS,
        per_sim=1000.0 * s["calibration_s"] / (s["sets"] * REPETITIONS),
        sweep=SWEEP, sets=s["sets"], reps=REPETITIONS, seed=SEED, t_cal=s["calibration_s"],
        t_sim=s["rerun_s"], rn=b["rn_1"], rt=b["rt_1"], mu=b["friction_1"],
        score=b["score"], set=b["set"], ks=b["runout_ks"], ks_own=s["ks_own"],
        cog=s["cog_distance_m"], s50=s["shares"][50], s80=s["shares"][80],
        s95=s["shares"][95], left=s["left"], pieces=s["pieces"],
        left_pct=100.0 * s["left"] / s["pieces"], count=b["count_diff"], obs_q=q, sim_q=qs,
        sim_q_min="{:.0f} m".format(s["sim_q"][0]), top=top, runs=runs, within=within,
        spread=spread, cal_json=cal_json, table_csv=s["table_csv"].strip(),
        consistent="yes" if s["consistent"] else "NO",
        dx=s["cog_sim"][0] - s["cog_obs"][0], dy=s["cog_sim"][1] - s["cog_obs"][1],
        lat_obs=s["lat_obs"].lateral_std_m, lat_sim=s["lat_sim"].lateral_std_m,
        lon_obs=s["lat_obs"].longitudinal_std_m, lon_sim=s["lat_sim"].longitudinal_std_m,
        med_obs=s["obs_q"][3], med_sim=s["sim_q"][3], p75_obs=s["obs_q"][4],
        p90_sim=s["sim_q"][5], p25_obs=s["obs_q"][2], p25_sim=s["sim_q"][2],
        p90_obs=s["obs_q"][5], far_lo=s["far"][0], far_hi=s["far"][1],
        n50=int(round(18 * s["shares"][50])), n80=int(round(18 * s["shares"][80])),
        n95=int(round(18 * s["shares"][95])))


VALIDATION_MD = """# Validation: the Tschamut 2014 rockfall experiments

*Written by `resources/example/tschamut/run_validation.py`; do not edit by hand, rerun it.*

Data: 18 runs of single blocks (40-79 kg, 0.015-0.029 m3) thrown by hand near the top of a
meadow slope at Tschamut and tracked until they stopped, 31-111 m away (A. Volkwein and
W. Gerber 2018, EnviDat, doi:10.16904/envidat.34, ODbL; see
`resources/example/tschamut/README.md`). The terrain is a **5 m proxy** built from the tracked
ground points, not a survey DEM.

## What was run

1. `rockgis:calibrate` on the 18 release points (each with its measured volume, release height
   of 0.16-0.20 m and release velocity) against the 18 observed stops (with volumes): one
   coverage class, the meadow (class 1, no coverage raster), fragmentation off, rolling on,
   every other parameter at its default; sweep `{sweep}` ({sets} sets), {reps} runs per set,
   seed {seed}. Time: **{t_cal:.0f} s** on this 2-core machine (through `qgis_process`,
   including its start-up).
2. `rockgis:simulaterockfall` with the values saved in
   `resources/example/tschamut/calibrated.json` (same seed and repetitions), density polygons
   50/80/95 %: {t_sim:.0f} s. Its stops are those the calibration scored for the best set
   (check: shares inside the polygons and c.o.g. distance equal to the table's: {consistent}).

The combined score is documented in `rockfall/calibration.py` (weighted mean of normalised
criteria: c.o.g. distance / field mean runout, runout KS statistic, |share inside the 80 and
95 % polygons - 0.80 / 0.95|, stop count and stopped volume per run, block volume KS).

## Calibrated parameters

Best set {set} of {sets}: **rn = {rn:.2f}, rt = {rt:.2f}, rolling friction = {mu:.2f}**
(combined score {score:.3f}).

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

The best sets (the table has all {sets}):

| set | rn | rt | friction | c.o.g. (m) | runout KS | in 50 % | in 80 % | in 95 % | count | score |
|---|---|---|---|---|---|---|---|---|---|---|
{top}

![Score against each parameter](images/tschamut_scores.png)

*Combined score of every set against each swept parameter (line: the best score reached at
each value; star: the best set).*

## Observed against simulated

| | observed | simulated ({reps} runs x 18 blocks) |
|---|---|---|
| runout (m) min, p10, p25, median, p75, p90, max | {obs_q} | {sim_q} |

- Runout distributions (each block's horizontal runout from its own release point):
  Kolmogorov-Smirnov statistic **{ks_own:.2f}** (the calibration's criterion, runout from the
  release centroid: {ks:.2f}).
- Share of observed stops inside the simulated polygons: **50 %: {s50:.2f}, 80 %: {s80:.2f},
  95 %: {s95:.2f}**.
- Centre of gravity (volume-weighted): the simulated one lies **{cog:.1f} m** from the observed
  one ({dx:+.1f} m east, {dy:+.1f} m north).
- {left} of {pieces} simulated blocks ({left_pct:.0f} %) left the DEM; the stop count per run
  differs from the field's by {count:+.0%}.

![Map](images/tschamut_map.png)

*Observed stops (yellow), simulated stops of the calibrated model (blue, all {reps} runs), its
50/80/95 % density polygons and both centres of gravity on a hillshade of the 5 m proxy.*

![Runout distributions](images/tschamut_runout.png)

*Runout from each block's release point: histograms (left) and cumulative distributions
(right).*

![Run by run](images/tschamut_runs.png)

*Each run's observed runout against the {reps} simulated runs of the same block with the same
release velocity.*

| run | observed runout (m) | simulated median (m) | simulated runs shorter than observed |
|---|---|---|---|
{runs}

In {within} of 18 runs the observed runout lies between the 5 % and 95 % of its simulated
runs.

## What the lumped-mass model gets right and wrong here

Right:

- **Where the deposit is.** The blocks follow the fall line of the proxy terrain to its flatter
  foot, where the observed blocks stopped: the simulated centre of gravity lies {cog:.1f} m
  from the observed one, on runouts of about 100 m.
- **The bulk of the runouts.** Median runout {med_sim:.0f} m simulated against {med_obs:.0f} m
  observed; from the 25th to the 90th percentile both distributions cover about the same band
  (observed {p25_obs:.0f}-{p90_obs:.0f} m, simulated {p25_sim:.0f}-{p90_sim:.0f} m; the
  simulated one sits a few metres short: the score trades the bulk against the tails, see
  below).
- **The parameters that matter.** For these small, low-energy blocks that bounce little and
  mostly roll and slide, the runout is set by the tangential restitution rt and the rolling
  friction: the score has a clear minimum in friction (0.25-0.30) and a shallow one in rt
  (0.80-0.90). rt and friction are not independent: the best sets lie along a ridge where a
  higher rt goes with a higher friction (see the table of the best sets), since both set how
  fast a rolling block loses speed. The normal restitution rn hardly changes the score (flat
  profile): **rn is not identified** by these data, and its calibrated value is no better
  than its neighbours.

Wrong:

- **The spread is too small and the tails are wrong at both ends.** The model's variability
  comes only from the 15 % random variation of rn and rt at each impact and from the measured
  release velocities; the 5-95 % range of a run's {reps} simulated runouts is
  {spread:.0f} m wide (median over the runs; see the run-by-run plot), while the observed
  runs range from 31 to 111 m. Three observed blocks stopped after 31-77 m, caught by
  something on the slope (a hollow, a tussock, a stone) that a smooth 5 m proxy does not
  have; the model produces no early stop at all (shortest simulated runout:
  {sim_q_min}). At the other end, {left_pct:.0f} % of the simulated blocks run
  {far_lo:.0f}-{far_hi:.0f} m and leave the DEM, farther than any observed block (111 m).
  These two tails make most of the KS statistic of {ks_own:.2f}.
- **The deposit is too compact.** Only {n50} of the 18 observed stops lie inside the
  simulated 50 % polygon, {n80} inside the 80 % and {n95} inside the 95 % one. Across the
  direction of travel the simulated stops spread with a standard deviation of {lat_sim:.1f} m
  against {lat_obs:.1f} m observed, along it {lon_sim:.1f} m against {lon_obs:.1f} m.
  Many simulated blocks stop in lines along rows and columns of the 5 m proxy (the grey bands
  of the hillshade): the proxy, a trend plane plus inverse-distance residuals, has grid-aligned
  steps that act as small ridges and troughs for blocks of 0.3-0.4 m.
- **Run by run.** In only {within} of 18 runs does the observed runout fall inside its
  simulated 5-95 % range: with one block per run, the observed runouts are one sample each of
  a much more variable process than the model's. The model is judged on the distribution, as
  the data's README advises, and even there it is too narrow.
- **What the numbers mean.** 40-79 kg blocks (plates and compact stones, equivalent-sphere
  diameters 0.3-0.4 m) on a meadow interact with ground roughness of their own size; a
  lumped-mass model with per-class rn,
  rt and a Coulomb friction folds all of it into three numbers. The calibrated values are
  effective values for this slope, this proxy DEM and this block size, not material
  constants: they do not transfer to large blocks, another cover or a better DEM.
- **A small inventory.** 18 stops make every criterion coarse (one stop is 5.6 % of a share
  inside a polygon), and several sets score within 0.01 of the best: the calibrated set is one
  good set among its neighbours, not a sharp optimum.

What would help: calibrating the restitution variation too (the model's only source of
spread), a survey DEM at 1 m with the roughness the blocks feel, and more runs.

## Running time and parallelism

The calibration ran {sets} sets x {reps} runs = {n_sim} simulations of 18 blocks in
{t_cal:.0f} s (about {per_sim:.0f} ms per simulation with its scoring, plus the start-up of
`qgis_process`); the first run on a machine adds 20-40 s to compile the kernel.
The sets run one after another; every simulation uses both cores through numba's threads (one
released block per thread), so a thread pool over the sets would only make the sets compete
for the same two cores. `rockfall.calibration.calibrate` takes a `runner` argument, the hook
for a distributed (Dask) engine that evaluates the sets on other machines.
"""


if __name__ == "__main__":
    sys.exit(main())
