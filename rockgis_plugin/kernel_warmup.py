"""The first run on a computer: compile the numba kernels in a process of their own.

numba compiles the kernels at their first call and keeps the machine code in an on-disk cache
(rockfall/kernel/__init__.py). Compiling them inside QGIS holds Python's GIL for about a minute
(rockfall.warmup.COMPILE_TIME): QGIS stutters and the Processing progress bar sits at 0 %.
So when QGIS desktop loads the plugin and the cache is cold, :class:`KernelWarmup` starts a
separate Python process (the interpreter QGIS runs on, :func:`python_interpreter`) that
imports the plugin's copy of rockfall under the same package name and runs
``rockfall.warmup.main``: a tiny simulation, which fills the cache. A message bar with a busy
indicator says so while it runs, and a message says when it is done (or why it failed: then
the first simulation compiles the kernels in its own task, as before).

A simulation started meanwhile waits for it (:func:`wait_for_warmup`, called by
simulation_io.prepare_terrain) instead of compiling the same code a second time in parallel.

Whether the cache is cold is decided without importing numba (the plugin loads without it):
:func:`kernel_cache_folder` mirrors rockfall.kernel.cache_dir and numba's cache locator for a
user-given cache folder (``<base>/pkg-<package>_rockfall/kernel_<sha1 of the kernel folder>``)
and :func:`cache_is_warm` looks for the index files of the main kernels there, newer than
their sources. tests/test_kernel_warmup.py checks that folder against numba's own.
"""

import glob
import hashlib
import importlib
import os
import shutil
import sys
import threading
import time

from qgis.core import Qgis
from qgis.PyQt.QtCore import QCoreApplication, QObject, QProcess, QProcessEnvironment, QTimer
from qgis.PyQt.QtCore import pyqtSignal
from qgis.PyQt.QtWidgets import QProgressBar

from ..rockfall.warmup import COMPILE_TIME, DONE_LINE

#: (kernel module, function) whose cache index files tell a warm cache: the trajectory kernel
#: and the raster merge, the two that take nearly all of the compile time.
MAIN_KERNELS = (("propagate", "run_pieces"), ("rasters", "merge_parallel"))

#: A simulation waits at most this long for the warm-up, then compiles in its own task (numba
#: 0.61 took 6.5 minutes for it beside other work on 2 cores: rockfall.warmup.COMPILE_TIME).
WAIT_LIMIT_S = 1200

#: Characters of the warm-up's error output shown in the failure message.
ERROR_TAIL = 1500

#: The running warm-up of this QGIS (at most one), for wait_for_warmup.
_ACTIVE = None

#: The code the warm-up process runs: the plugin folder imported under its package name (the
#: cache is kept per package name and source folder), then rockfall.warmup.main.
CHILD_SCRIPT = (
    "import importlib, importlib.util, os, sys\n"
    "package, folder = sys.argv[1], sys.argv[2]\n"
    "spec = importlib.util.spec_from_file_location(\n"
    "    package, os.path.join(folder, '__init__.py'), submodule_search_locations=[folder])\n"
    "module = importlib.util.module_from_spec(spec)\n"
    "sys.modules[package] = module\n"
    "spec.loader.exec_module(module)\n"
    "sys.exit(importlib.import_module(package + '.rockfall.warmup').main(sys.argv[3:]))\n"
)


def tr(text):
    return QCoreApplication.translate("RockGIS", text)


def plugin_package():
    """(package name, folder) of the plugin as Python imported it."""
    package = __name__.rsplit(".", 2)[0]
    module = sys.modules.get(package)
    folder = (os.path.dirname(module.__file__) if getattr(module, "__file__", None)
              else os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return package, folder


def kernel_cache_folder(package=None, folder=None):
    """numba's cache folder of the plugin's kernels, found without importing numba.

    rockfall.kernel sets numba's CACHE_DIR to ``<base>/pkg-<package>_rockfall`` (base:
    NUMBA_CACHE_DIR, else the kernel's __pycache__); numba then keeps each source folder's
    cache in ``kernel_<sha1 of the folder's absolute path>`` under it.
    """
    if package is None or folder is None:
        package, folder = plugin_package()
    kernel_dir = os.path.abspath(os.path.join(folder, "rockfall", "kernel"))
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(kernel_dir, "__pycache__")
    sub = "kernel_" + hashlib.sha1(kernel_dir.encode()).hexdigest()
    return os.path.join(base, "pkg-" + (package + ".rockfall").replace(".", "_"), sub)


def cache_is_warm(package=None, folder=None):
    """True when the cache holds the main kernels, compiled for this Python, after their
    sources were last changed (numba itself also checks the sources' time stamp)."""
    if package is None or folder is None:
        package, folder = plugin_package()
    cache = kernel_cache_folder(package, folder)
    tag = "py{}{}".format(*sys.version_info[:2])
    for module, function in MAIN_KERNELS:
        source = os.path.join(folder, "rockfall", "kernel", module + ".py")
        pattern = os.path.join(glob.escape(cache), "{}.{}-*.{}*.nbi".format(module, function,
                                                                            tag))
        try:
            source_time = os.path.getmtime(source)
            if not any(os.path.getmtime(index) >= source_time for index in glob.glob(pattern)):
                return False
        except OSError:
            return False
    return True


def jit_disabled():
    """True when the user switched numba's compiler off (nothing to warm up)."""
    return os.environ.get("NUMBA_DISABLE_JIT", "0").strip() not in ("", "0")


def python_interpreter():
    """The Python interpreter QGIS runs on, as a program to start, or None.

    Inside QGIS ``sys.executable`` is not to be trusted: it is QGIS's own binary (qgis,
    qgis-bin.exe), or whatever "python3" comes first on PATH (Python embedded in a program
    looks its name up there), which may be another installation of the same version with
    other packages. The interpreter is looked up in Python's own prefix first (Windows
    installers ship python.exe / python3.exe in it; on Linux and macOS bin/python3.X), then
    ``sys.executable`` if it is a Python of that prefix, then PATH.
    """
    major, minor = sys.version_info[:2]
    prefixes = []
    for prefix in (sys.exec_prefix, sys.base_exec_prefix):
        if prefix and prefix not in prefixes:
            prefixes.append(prefix)
    if os.name == "nt":
        names = ["python.exe", "python3.exe", "python{}.exe".format(major)]
        folders = prefixes + [os.path.join(p, "bin") for p in prefixes]
    else:
        names = ["python{}.{}".format(major, minor), "python{}".format(major)]
        folders = [os.path.join(p, "bin") for p in prefixes]
    for folder in folders:
        for candidate in names:
            path = os.path.join(folder, candidate)
            if os.path.isfile(path) and os.access(path, os.X_OK):
                return path
    exe = sys.executable or ""
    if (os.path.basename(exe).lower().startswith("python") and os.path.isfile(exe)
            and os.path.dirname(os.path.abspath(exe)) in [os.path.abspath(f) for f in folders]):
        return exe
    return shutil.which("python{}.{}".format(major, minor))


def _numba_version():
    """numba's version as installed for this Python, read without importing numba."""
    try:
        return importlib.import_module("importlib.metadata").version("numba")
    except Exception:  # noqa: B902 - any failure to read metadata only skips a check
        return ""


def active():
    """The running warm-up of this QGIS, or None."""
    warmup = _ACTIVE
    return warmup if warmup is not None and not warmup.done() else None


class KernelWarmup(QObject):
    """The warm-up process and its message bar item.

    ``start()`` starts it (only when the cache is cold); ``cancel()`` kills it (the plugin's
    unload). ``finished(ok, message)`` is emitted when it ends by itself. ``program`` and
    ``arguments`` replace the process's command line (tests).
    """

    finished = pyqtSignal(bool, str)

    def __init__(self, message_bar=None, parent=None, program=None, arguments=None):
        super().__init__(parent)
        self.message_bar = message_bar
        self.program = program
        self.arguments = arguments
        self.process = None
        self.item = None
        self.progress = None
        self.ok = None
        self.message = ""
        self.error_output = ""
        self.started_at = None
        self.ended_at = None
        self._cancelled = False
        self._done = threading.Event()
        self._timer = QTimer(self)
        self._timer.setInterval(1000)
        self._timer.timeout.connect(self._tick)

    # --- state, from any thread ---------------------------------------------------------
    def done(self):
        return self._done.is_set()

    def is_running(self):
        return self.started_at is not None and not self._done.is_set()

    def elapsed(self):
        if self.started_at is None:
            return 0.0
        return (self.ended_at or time.monotonic()) - self.started_at

    def wait(self, seconds):
        """Wait up to ``seconds`` for the end; True when it has ended. In the thread that
        owns the process (the GUI thread) its events are not handled while it waits, so the
        process is waited for directly there."""
        if self._done.is_set():
            return True
        if threading.current_thread() is threading.main_thread() and self.process is not None:
            self.process.waitForFinished(max(1, int(seconds * 1000)))
        else:
            self._done.wait(seconds)
        return self._done.is_set()

    # --- GUI thread -----------------------------------------------------------------------
    def start(self):
        """Start the warm-up process; False (and nothing started) when the cache is warm, the
        JIT is off, or it ran already."""
        global _ACTIVE
        if self.started_at is not None or jit_disabled() or (
                self.program is None and cache_is_warm()):
            return False
        package, folder = plugin_package()
        program = self.program or python_interpreter()
        if program is None:
            self._finish(False, tr(
                "no Python interpreter of version {}.{} was found beside QGIS ({})").format(
                    sys.version_info[0], sys.version_info[1], sys.exec_prefix), notify=True)
            return False
        # -s: not the user's site-packages of that Python (QGIS's own folders are passed)
        arguments = self.arguments if self.arguments is not None else [
            "-s", "-c", CHILD_SCRIPT, package, folder,
            "{}.{}".format(*sys.version_info[:2]), _numba_version()]
        process = QProcess(self)
        env = QProcessEnvironment.systemEnvironment()
        # the modules QGIS's Python sees (numba, numpy), for the same numba in the child
        paths = [p for p in sys.path if p and os.path.exists(p)]
        env.insert("PYTHONPATH", os.pathsep.join(paths))
        process.setProcessEnvironment(env)
        process.finished.connect(self._on_finished)
        process.errorOccurred.connect(self._on_error)
        self.process = process
        self.started_at = time.monotonic()
        _ACTIVE = self
        self._show_progress()
        process.start(program, arguments)
        self._timer.start()
        return True

    def cancel(self):
        """Kill the process if it runs (no message); waiters stop waiting."""
        self._cancelled = True
        self._timer.stop()
        if self.process is not None and self.process.state() != QProcess.ProcessState.NotRunning:
            self.process.kill()
            self.process.waitForFinished(5000)
        self._finish(False, tr("cancelled"), notify=False)

    def _text(self):
        return tr("RockGIS: preparing the simulation kernel (first run on this computer, {})"
                  "... {:.0f} s").format(COMPILE_TIME, self.elapsed())

    def _show_progress(self):
        if self.message_bar is None:
            return
        from qgis.gui import QgsMessageBarItem

        self.progress = QProgressBar()
        self.progress.setRange(0, 0)  # busy: numba tells nothing of its progress
        self.progress.setMaximumWidth(200)
        self.progress.setObjectName("rockgisKernelWarmupProgress")
        self.item = QgsMessageBarItem("RockGIS", self._text(), self.progress,
                                      Qgis.MessageLevel.Info, 0)
        self.item.setObjectName("rockgisKernelWarmup")
        self.message_bar.pushItem(self.item)

    def _tick(self):
        if self.item is not None:
            self.item.setText(self._text())

    def _on_error(self, error):
        if error == QProcess.ProcessError.FailedToStart:
            self._finish(False, tr("the process {} could not be started: {}").format(
                self.process.program(), self.process.errorString()), notify=True)

    def _on_finished(self, exit_code, exit_status):
        if self._done.is_set():
            return
        out = bytes(self.process.readAllStandardOutput()).decode("utf-8", "replace")
        err = bytes(self.process.readAllStandardError()).decode("utf-8", "replace").strip()
        self.error_output = err
        if self._cancelled:
            self._finish(False, tr("cancelled"), notify=False)
        elif (exit_status == QProcess.ExitStatus.NormalExit and exit_code == 0
              and DONE_LINE in out):
            self._finish(True, tr("the simulation kernel is ready ({:.0f} s); simulations now "
                                  "start at once.").format(self.elapsed()), notify=True)
        else:
            how = (tr("exit code {}").format(exit_code)
                   if exit_status == QProcess.ExitStatus.NormalExit else tr("it crashed"))
            tail = err[-ERROR_TAIL:] if err else tr("no error output")
            what = tr("the background compilation of the simulation kernel failed")
            self._finish(False, "{} ({}): {}".format(what, how, tail), notify=True)

    def _finish(self, ok, message, notify):
        global _ACTIVE
        if self._done.is_set():
            return
        self.ok = ok
        self.message = message
        self.ended_at = time.monotonic() if self.started_at is not None else None
        self._timer.stop()
        self._done.set()
        if _ACTIVE is self:
            _ACTIVE = None
        if self.item is not None and self.message_bar is not None:
            self.message_bar.popWidget(self.item)
        self.item = None
        if notify and self.message_bar is not None:
            text = message[:1].upper() + message[1:]
            if ok:
                self.message_bar.pushMessage("RockGIS", text, Qgis.MessageLevel.Success, 10)
            else:
                self.message_bar.pushMessage(
                    "RockGIS", "{}. {}".format(text.rstrip(". "), tr(
                        "The first simulation will compile the kernel in its task instead "
                        "({}).").format(COMPILE_TIME)), Qgis.MessageLevel.Warning, 0)
        if notify:
            self.finished.emit(ok, message)


def wait_for_warmup(feedback, limit_s=WAIT_LIMIT_S, step_s=0.25):
    """In a simulation: if the plugin's warm-up is compiling the kernels, wait for it (saying
    so in the log) rather than compile them a second time. Returns None when none runs,
    True when it filled the cache, False when it failed, the wait was cancelled or lasted
    longer than ``limit_s`` (the run then compiles the kernels itself)."""
    warmup = active()
    if warmup is None:
        return None
    feedback.pushInfo(
        "The simulation kernel is being compiled in the background since QGIS loaded RockGIS "
        "(first run on this computer, {}; {:.0f} s so far): waiting for it.".format(
            COMPILE_TIME, warmup.elapsed()))
    deadline = time.monotonic() + limit_s
    while not warmup.wait(step_s):
        if feedback.isCanceled():
            return False
        if time.monotonic() > deadline:
            feedback.pushInfo("The background compilation still runs after {:.0f} s; this run "
                              "compiles the kernel itself.".format(limit_s))
            return False
    if warmup.ok:
        feedback.pushInfo("The simulation kernel is ready ({:.0f} s).".format(
            warmup.elapsed()))
        return True
    feedback.pushInfo("The background compilation ended without a kernel ({}); this run "
                      "compiles it itself ({}).".format(warmup.message, COMPILE_TIME))
    return False
