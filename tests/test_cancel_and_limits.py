"""Cancellation, fragment caps and safety limits (issue 9); the matrix of all the bad-input
cases and the file each lives in is the docstring of tests/test_bad_input.py.

Cancel: the user cancels during the kernel (from a timer thread), during the density polygons
and during the writing (from the progress reports of that stage); the run fails with
"Cancelled by the user" (so qgis_process exits non-zero: a script can tell it from a finished
run), and no file exists at any output path afterwards. The time from cancel() to the return
is recorded as the test property ``cancel_latency_s`` (see ``--junitxml``), not asserted: no
timed assertions.
Caps: a per-block MAX_FRAGMENTS cap and the run-wide guard (config.MAX_PIECES_TOTAL) are
reported with a warning and a count; the peak memory of a run with huge fragmentation is
measured in a child process. Limits: impacts, simulated time and path length stop a piece with
status `limit`, so a block that would bounce for ever still ends.
"""

import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from osgeo import ogr
from qgis.core import QgsProcessingException, QgsProcessingFeedback

from rockgis.rockfall import STATUS_NAMES, CoverageTable, Params, Releases, config, simulate
from rockgis.rockfall.terrain import Terrain

from rockgis_dev import simulate_data as data

#: Huge fragmentation: every impact breaks (threshold 0, P_br 0) 1000 m3 blocks into pieces
#: of at least c = 0.01 m3.
SHATTER = dict(FRAGMENTATION=True, ENERGY_THRESHOLD=0.0, SURVIVAL_PROBABILITY=0.0,
               POWER_LAW_C=0.01, POWER_LAW_B=1.0, BLOCK_VOLUME=1000.0, N_BLOCKS=1)


sim_params = data.sim_params


def leftovers(folder):
    return sorted(p for p in os.listdir(str(folder)) if p.startswith("out") or p.startswith("."))


class CancelFeedback(QgsProcessingFeedback):
    """Cancels at the first progress report for which ``when(percent)`` is true, and notes
    the time of the cancel."""

    def __init__(self, when):
        super().__init__()
        self.when = when
        self.cancelled_at = None
        self.cancel_percent = None
        self.progressChanged.connect(self._progress)

    def _progress(self, percent):
        if self.cancelled_at is None and self.when(percent):
            self.cancel_percent = percent
            self.cancelled_at = time.perf_counter()
            self.cancel()


def run_and_time(registry, context, alg_id, params, feedback):
    alg = registry.createAlgorithmById("rockgis:" + alg_id)
    ok, message = alg.checkParameterValues(params, context)
    assert ok, message
    with pytest.raises(QgsProcessingException, match="Cancelled by the user") as err:
        alg.run(params, context, feedback, catchExceptions=False)
    returned = time.perf_counter()
    assert feedback.cancelled_at is not None, "the run ended before the cancel"
    return str(err.value), returned - feedback.cancelled_at


# --- cancel -------------------------------------------------------------------------------------

def test_cancel_during_kernel_from_a_timer(registry, processing_context, tmp_path,
                                           record_property):
    """cancel() from another thread 0.2 s after the kernel's first progress report."""
    # 180,000 blocks: many chunks and about 3 s of kernel after its first progress report, so
    # that the cancel lands inside the run (9,000 blocks left only 0.25-0.30 s: it came late)
    params = sim_params(tmp_path, n_blocks=60000)
    feedback = CancelFeedback(lambda p: False)
    started = threading.Event()
    feedback.progressChanged.connect(lambda p: p > 0 and started.set())

    def cancel_later():
        if started.wait(120):
            time.sleep(0.2)
            feedback.cancelled_at = time.perf_counter()
            feedback.cancel()

    thread = threading.Thread(target=cancel_later, daemon=True)
    thread.start()
    message, latency = run_and_time(registry, processing_context, "simulaterockfall", params,
                                    feedback)
    thread.join(5)
    record_property("cancel_latency_s", round(latency, 3))
    assert "nothing was written" in message
    assert leftovers(tmp_path) == []


def test_cancel_during_density_polygons(registry, processing_context, tmp_path,
                                        record_property):
    from rockgis.algorithms import simulate_rockfall as sr

    lo, hi = sr.SIMULATION_SHARE, sr.SIMULATION_SHARE + sr.DENSITY_SHARE
    feedback = CancelFeedback(lambda p: lo < p < hi)
    message, latency = run_and_time(registry, processing_context, "simulaterockfall",
                                    sim_params(tmp_path, n_blocks=20), feedback)
    record_property("cancel_latency_s", round(latency, 3))
    assert lo < feedback.cancel_percent < hi
    assert "nothing was written" in message
    assert leftovers(tmp_path) == []


def test_cancel_during_writing(registry, processing_context, tmp_path, record_property):
    """Cancelled after the first batch of stop points is in the file: that file is removed."""
    from rockgis.algorithms import simulate_rockfall as sr

    start = sr.SIMULATION_SHARE + sr.DENSITY_SHARE
    feedback = CancelFeedback(lambda p: p > start)
    message, latency = run_and_time(registry, processing_context, "simulaterockfall",
                                    sim_params(tmp_path, n_blocks=200), feedback)
    record_property("cancel_latency_s", round(latency, 3))
    assert feedback.cancel_percent > start
    assert "written so far were removed" in message
    assert leftovers(tmp_path) == []
    assert not processing_context.layersToLoadOnCompletion()


def test_qgis_process_interrupted_exits_non_zero(qgis_process, tmp_path):
    """SIGINT to qgis_process while the kernel runs: it cancels, writes nothing and exits with
    a non-zero status (a script can tell a cancelled run from a finished one)."""
    import signal

    from rockgis_dev.qgis_process_runner import QGIS_PROCESS, parameter_args

    # 180,000 blocks: many chunks, and several seconds of simulation (60,000 took 1.3 s)
    params = sim_params(tmp_path, n_blocks=60000)
    args = [QGIS_PROCESS, "run", "rockgis:simulaterockfall", "--"] + [
        str(a) for a in parameter_args(params)]
    proc = subprocess.Popen(args, env=qgis_process.env, cwd=qgis_process.workdir,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seen = []
    try:
        for line in proc.stdout:
            seen.append(line)
            if "release point(s)" in line:        # inputs read: the simulation starts now
                time.sleep(0.5)
                proc.send_signal(signal.SIGINT)
                break
        seen.append(proc.communicate(timeout=300)[0])
    finally:
        if proc.poll() is None:
            proc.kill()
    out = "".join(seen)
    assert proc.returncode != 0, out[-3000:]
    assert "Cancelled by the user" in out, out[-3000:]
    assert leftovers(tmp_path) == []


def write_cloud(path, n=400, groups=None):
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(str(path))
    layer = ds.CreateLayer("pts", data.srs(), ogr.wkbPoint)
    layer.CreateField(ogr.FieldDefn("volume_m3", ogr.OFTReal))
    layer.CreateField(ogr.FieldDefn("run", ogr.OFTInteger))
    rng = np.random.default_rng(5)
    for i, (x, y) in enumerate(rng.normal([data.X0, data.Y0], 15.0, (n, 2))):
        feature = ogr.Feature(layer.GetLayerDefn())
        feature.SetGeometry(ogr.CreateGeometryFromWkt("POINT ({} {})".format(x, y)))
        feature.SetField("volume_m3", float(0.05 / (1.0 - rng.random())))
        feature.SetField("run", i % (groups or 1))
        layer.CreateFeature(feature)
    ds = None
    return "{}|layername=pts".format(path)


@pytest.mark.parametrize("alg_id, outputs", [
    ("densitypolygons", {"PERCENTAGES": "20,40,60,80,95", "OUTPUT": "out_poly.gpkg"}),
    ("fitpowerlaw", {"GROUP_FIELD": "run", "OUTPUT": "out_fit.gpkg",
                     "REPORT": "out_fit.html"}),
    ("depositstatistics", {"COG": "out_cog.gpkg", "SUMMARY": "out_summary.gpkg",
                           "REPORT": "out_report.html"}),
])
def test_cancel_analysis(registry, processing_context, tmp_path, record_property, alg_id,
                         outputs):
    points = write_cloud(tmp_path / "pts.gpkg", groups=6)
    params = {("STOP_POINTS" if alg_id == "depositstatistics" else "INPUT"): points}
    params.update({k: (str(tmp_path / v) if v.startswith("out") else v)
                   for k, v in outputs.items()})
    feedback = CancelFeedback(lambda p: p > 0)
    message, latency = run_and_time(registry, processing_context, alg_id, params, feedback)
    record_property("cancel_latency_s", round(latency, 3))
    assert "nothing was written" in message
    assert leftovers(tmp_path) == []


# --- fragment caps ------------------------------------------------------------------------------

def test_fragment_cap_per_block(run_alg, tmp_path, feedback):
    params = sim_params(tmp_path, **dict(SHATTER, MAX_FRAGMENTS=300))
    res = run_alg("simulaterockfall", params)
    _names, stops = data.read_features(res["STOP_POINTS"])
    per_root = np.bincount([a["root_id"] for _f, _w, a in stops])
    assert per_root.max() <= 300
    warnings = [w for w in feedback.warnings if "MAX_FRAGMENTS (300 pieces)" in w]
    assert warnings, feedback.warnings
    count = int(warnings[0].split(": ")[1].split()[0])
    assert count > 0
    assert sum(a["volume_m3"] for _f, _w, a in stops) == pytest.approx(3000.0, rel=1e-9)


def test_fragment_cap_run_wide_is_reported(run_alg, tmp_path, feedback, monkeypatch):
    """The run-wide guard lowers MAX_FRAGMENTS with a warning (budget lowered here so that the
    guard acts on a small run)."""
    monkeypatch.setattr(config, "MAX_PIECES_TOTAL", 600)
    res = run_alg("simulaterockfall", sim_params(tmp_path, **dict(SHATTER, MAX_FRAGMENTS=5000)))
    text = "\n".join(feedback.warnings)
    assert "max_fragments lowered to 200" in text, text
    _names, stops = data.read_features(res["STOP_POINTS"])
    assert np.bincount([a["root_id"] for _f, _w, a in stops]).max() <= 200


_MEASURE = """
import resource, subprocess, sys
proc = subprocess.run(sys.argv[1:], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
sys.stdout.write(proc.stdout)
sys.stderr.write(proc.stderr)
sys.stderr.write("\\nPEAK_RSS_KB %d\\n" % resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
sys.exit(proc.returncode)
"""


def test_fragment_cap_peak_memory(qgis_process, tmp_path, record_property):
    """MAX_FRAGMENTS far beyond memory: the run-wide guard lowers it (warning and count), and
    the whole qgis_process run stays far below an out-of-memory kill (peak RSS < 3 GB)."""
    from rockgis_dev.qgis_process_runner import (
        QGIS_PROCESS,
        parameter_args,
        parse_json,
    )

    # c = 0.02 keeps the run short (about 10^4 pieces); the guard acts on MAX_FRAGMENTS alone
    params = sim_params(tmp_path, **dict(SHATTER, MAX_FRAGMENTS=10_000_000, POWER_LAW_C=0.02))
    args = [QGIS_PROCESS, "--json", "run", "rockgis:simulaterockfall", "--"] + [
        str(a) for a in parameter_args(params)]
    proc = subprocess.run([sys.executable, "-c", _MEASURE] + args, env=qgis_process.env,
                          cwd=qgis_process.workdir, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=600, check=False)
    assert proc.returncode == 0, proc.stderr[-3000:]
    peak_kb = int(proc.stderr.rsplit("PEAK_RSS_KB", 1)[1].split()[0])
    record_property("peak_rss_mb", peak_kb // 1024)
    assert peak_kb < 3 * 1024 * 1024
    out = proc.stdout + proc.stderr
    lowered = 10_000_000 * 3 > config.MAX_PIECES_TOTAL
    assert lowered and "max_fragments lowered to {}".format(config.MAX_PIECES_TOTAL // 3) in out
    results = parse_json(proc.stdout)["results"]
    _names, stops = data.read_features(params["STOP_POINTS"])
    assert len(stops) > 1000                                  # it did shatter
    assert int(results["FINAL_BLOCKS"]) == len(stops)


# --- safety limits ------------------------------------------------------------------------------

def bouncing_terrain():
    """A flat 400 m x 400 m plane of a perfectly elastic ground (rn = rt = 1, no friction, no
    perturbation): a block dropped on it would bounce for ever."""
    terrain = Terrain(np.zeros((200, 200)), 0.0, 400.0, 2.0, 2.0)
    table = CoverageTable([1], ["elastic"], [1.0], [1.0], [0.0])
    return terrain, table


@pytest.mark.parametrize("limits, vx", [
    ({"max_impacts": 20}, 0.0),
    ({"max_time_s": 60.0}, 0.0),
    ({"max_path_m": 150.0}, 1.0),
    ({}, 0.0),                                   # the default limits end it too
])
def test_safety_limit_stops_an_endless_bounce(limits, vx):
    terrain, table = bouncing_terrain()
    releases = Releases(np.array([200.0]), np.array([200.0]), np.array([10.0]),
                        np.array([1.0]), vx=np.array([vx]))
    params = Params(restitution_variation=0.0, size_effect=0.0, rolling=False,
                    fragmentation=False, **limits)
    result = simulate(terrain, releases, params, table=table, default_class=1)
    stops = result.stops
    assert STATUS_NAMES[int(stops["status"][0])] == "limit"
    if "max_impacts" in limits:
        assert int(stops["impacts"][0]) == limits["max_impacts"] + 1 \
            or int(stops["impacts"][0]) == limits["max_impacts"]
    if "max_path_m" in limits:
        assert stops["runout_m"][0] <= limits["max_path_m"] + 2.0


def test_safety_limit_reported_by_the_algorithm(run_alg, tmp_path, feedback):
    """A limit hit in a real run: status `limit` in the stop points and a volume in the run's
    summary (MAX_IMPACTS, an Advanced parameter)."""
    res = run_alg("simulaterockfall", dict(sim_params(tmp_path, n_blocks=5), MAX_IMPACTS=2))
    _names, stops = data.read_features(res["STOP_POINTS"])
    assert "limit" in {a["status"] for _f, _w, a in stops}
    assert any("stopped by a safety limit" in m for m in feedback.infos), feedback.infos
