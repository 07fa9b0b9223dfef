"""Runs in a subprocess of tests/test_kernel_warmup.py: a GUI QgsApplication (offscreen) with
the plugin loaded through classFactory and an iface whose message bar is a real QgsMessageBar.

    python3 kernel_warmup_session.py SCENARIO REPO_ROOT OUT_JSON

Scenarios (numba's cache folder is the test's, through NUMBA_CACHE_DIR):
    cold   the cache is cold: the plugin starts the warm-up; a GUI timer counts its ticks while
           it compiles; a simulation started meanwhile as a background task (as the dialog
           runs it) waits for it; then the plugin is loaded again on the warm cache.
    kill   the cache is cold: the plugin starts the warm-up and is unloaded 2 s later.
    fake   KernelWarmup with stand-in commands (no compilation): success after a pause waited
           for from the GUI thread, a failing process, a program that does not exist.
It records what it saw in OUT_JSON; the test judges it.
"""

import json
import os
import runpy
import sys
import tempfile
import time

from qgis.core import (
    QgsApplication,
    QgsProcessingAlgRunnerTask,
    QgsProcessingContext,
    QgsProcessingFeedback,
    QgsProject,
)
from qgis.gui import QgsMessageBar
from qgis.PyQt.QtCore import QTimer
from qgis.PyQt.QtWidgets import QMainWindow, QProgressBar

SCENARIO, ROOT, OUT = sys.argv[1], sys.argv[2], sys.argv[3]
SITE = os.path.join(ROOT, "resources", "example", "vilanova_like")

app = QgsApplication([b"warmup"], True, tempfile.mkdtemp())
QgsApplication.setPrefixPath("/usr", True)
app.initQgis()
package = runpy.run_path(os.path.join(ROOT, "tests", "support", "bootstrap.py"))["register"]()
# QGIS desktop puts its bundled Python plugins (processing) on the path at start-up
sys.path.append(os.path.join(QgsApplication.pkgDataPath(), "python", "plugins"))
from processing.core.Processing import Processing  # noqa: E402  (needs the application)

Processing.initialize()
from rockgis.rockfall.warmup import DONE_LINE  # noqa: E402
from rockgis.rockgis_plugin import kernel_warmup  # noqa: E402

record = {"errors": []}


class Iface:
    """What the plugin uses of QgisInterface, with a real main window and message bar."""

    def __init__(self):
        self.window = QMainWindow()
        self.bar = QgsMessageBar(self.window)
        self.menu, self.toolbar = [], []

    def mainWindow(self):
        return self.window

    def messageBar(self):
        return self.bar

    def addPluginToMenu(self, name, action):
        self.menu.append(action)

    def removePluginMenu(self, name, action):
        self.menu.remove(action)

    def addToolBarIcon(self, action):
        self.toolbar.append(action)

    def removeToolBarIcon(self, action):
        self.toolbar.remove(action)


def bar_items(bar):
    return [{"text": item.text(), "level": int(item.level()),
             "busy": [(p.minimum(), p.maximum()) for p in item.findChildren(QProgressBar)]}
            for item in bar.items()]


def spin(condition, limit_s):
    """Run the event loop until condition() or limit_s."""
    end = time.monotonic() + limit_s
    while not condition() and time.monotonic() < end:
        app.processEvents()
        time.sleep(0.01)
    return condition()


def pid_alive(pid):
    if not pid:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    # a zombie (ended, not yet reaped) is not running
    try:
        with open("/proc/{}/stat".format(pid)) as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return True


def run_task(alg_id, params):
    """Run the algorithm as QGIS's dialog does: a QgsProcessingAlgRunnerTask in the task
    manager; returns (task, feedback, results dict once done, objects to keep alive)."""
    alg = QgsApplication.processingRegistry().createAlgorithmById(alg_id)
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    feedback = RecordingFeedback()
    task = QgsProcessingAlgRunnerTask(alg, params, context, feedback)
    done = {}
    task.executed.connect(lambda ok, results: done.update(ok=ok, results=dict(results)))
    QgsApplication.taskManager().addTask(task)
    return task, feedback, done, (alg, context)


class RecordingFeedback(QgsProcessingFeedback):
    def __init__(self):
        super().__init__()
        self.messages = []

    def pushInfo(self, text):
        self.messages.append(text)
        super().pushInfo(text)

    def reportError(self, text, fatalError=False):
        self.messages.append("ERROR: " + text)
        super().reportError(text, fatalError)


def load_plugin():
    """The plugin loaded into a fake iface on the cache as it is: (iface, plugin, warm-up or
    None), recording whether the cache was warm and whether a warm-up started."""
    iface = Iface()
    record["warm_before"] = kernel_warmup.cache_is_warm()
    plugin = package.classFactory(iface)
    plugin.initGui()
    warmup = plugin.warmup
    record["started"] = warmup is not None and warmup.is_running()
    return iface, plugin, warmup


def scenario_cold():
    record["cache_folder"] = kernel_warmup.kernel_cache_folder()
    iface, plugin, warmup = load_plugin()
    if warmup is None:
        return
    record["pid"] = int(warmup.process.processId()) if spin(
        lambda: warmup.process.processId() or warmup.done(), 10) else 0
    record["items_at_start"] = bar_items(iface.bar)
    finished = []
    warmup.finished.connect(lambda ok, message: finished.append([ok, message]))

    ticks = []
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(time.monotonic()))
    timer.start(100)
    t0 = time.monotonic()
    spin(lambda: time.monotonic() - t0 > 3.0 or warmup.done(), 10)
    # a simulation started while the warm-up compiles, as a background task
    out = tempfile.mkdtemp()
    params = {"DEM": os.path.join(SITE, "dem.tif"), "COVERAGE": os.path.join(SITE, "coverage.tif"),
              "SOURCES": os.path.join(SITE, "release_points.gpkg"),
              "COVERAGE_TABLE": os.path.join(SITE, "coverage_table.csv"), "N_BLOCKS": 1,
              "STOP_POINTS": os.path.join(out, "stops.gpkg"),
              "PASSAGE_FREQUENCY": os.path.join(out, "passage.tif"),
              "DENSITY_POLYGONS": os.path.join(out, "density.gpkg"),
              "KINETIC_ENERGY": os.path.join(out, "energy.tif"),
              "PASSING_HEIGHT": os.path.join(out, "height.tif"),
              "REACH_PROBABILITY": os.path.join(out, "reach.tif")}
    record["task_started_while_running"] = warmup.is_running()
    task, feedback, done, keep = run_task("rockgis:simulaterockfall", params)
    spin(lambda: warmup.done(), 400)
    warm_end = time.monotonic()
    record["items_at_end"] = bar_items(iface.bar)
    spin(lambda: bool(done), 300)
    timer.stop()
    during = [t for t in ticks if t <= warm_end]
    record["warmup"] = {"ok": warmup.ok, "message": warmup.message, "seconds": warmup.elapsed(),
                        "error_output": warmup.error_output[-3000:], "finished": finished}
    record["ticks_during"] = len(during)
    record["max_tick_gap_s"] = max((b - a for a, b in zip(during, during[1:])), default=None)
    record["task"] = {"done": done.get("ok"), "messages": feedback.messages}
    record["warm_after"] = kernel_warmup.cache_is_warm()
    record["pid_alive_after"] = pid_alive(record["pid"])
    plugin.unload()

    # loaded again, on the warm cache: nothing starts
    iface2 = Iface()
    plugin2 = package.classFactory(iface2)
    plugin2.initGui()
    app.processEvents()
    record["second_load"] = {"warmup": plugin2.warmup is not None,
                             "items": bar_items(iface2.bar)}
    plugin2.unload()


def scenario_kill():
    iface, plugin, warmup = load_plugin()
    if warmup is None:
        return
    spin(lambda: warmup.process.processId() or warmup.done(), 10)
    record["pid"] = int(warmup.process.processId())
    t0 = time.monotonic()
    spin(lambda: time.monotonic() - t0 > 2.0, 3)
    record["alive_before_unload"] = pid_alive(record["pid"])
    t1 = time.monotonic()
    plugin.unload()
    record["unload_s"] = time.monotonic() - t1
    record["alive_after_unload"] = pid_alive(record["pid"])
    record["done_after_unload"] = warmup.done()
    record["active_after_unload"] = kernel_warmup.active() is not None
    spin(lambda: False, 0.5)
    record["items_after_unload"] = bar_items(iface.bar)
    record["warm_after"] = kernel_warmup.cache_is_warm()


class Feedback:
    def __init__(self):
        self.messages = []

    def pushInfo(self, text):
        self.messages.append(text)

    def isCanceled(self):
        return False


def scenario_fake():
    python = sys.executable
    cases = {
        "success": [python, ["-c", "import time; time.sleep(2); print({!r})".format(DONE_LINE)]],
        "failure": [python, ["-c", "import sys; sys.stderr.write('numba exploded'); "
                             "sys.exit(1)"]],
        "missing": [os.path.join(tempfile.mkdtemp(), "no-such-python"), []],
    }
    for name, (program, arguments) in cases.items():
        bar = QgsMessageBar()
        warmup = kernel_warmup.KernelWarmup(bar, program=program, arguments=arguments)
        started = warmup.start()
        items_start = bar_items(bar)
        feedback = Feedback()
        t0 = time.monotonic()
        # from the GUI thread, as processing.run in the Python console would
        waited = kernel_warmup.wait_for_warmup(feedback, limit_s=30)
        spin(lambda: warmup.done(), 10)
        record[name] = {"started": started, "items_at_start": items_start, "waited": waited,
                        "wait_s": time.monotonic() - t0, "ok": warmup.ok,
                        "message": warmup.message, "feedback": feedback.messages,
                        "items_at_end": bar_items(bar), "active": kernel_warmup.active()
                        is not None}
    # nothing to wait for when no warm-up runs
    feedback = Feedback()
    record["no_warmup_wait"] = [kernel_warmup.wait_for_warmup(feedback), feedback.messages]


try:
    {"cold": scenario_cold, "kill": scenario_kill, "fake": scenario_fake}[SCENARIO]()
except Exception:  # noqa: B902 - the test shows the traceback
    import traceback

    record["errors"].append(traceback.format_exc())
with open(OUT, "w", encoding="utf-8") as f:
    json.dump(record, f, indent=1, default=str)
app.exitQgis()
