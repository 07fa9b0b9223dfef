"""Test set-up: the plugin as package ``rockgis``, one headless QGIS per session, Processing.

Run with ``/usr/bin/python3 -m pytest --import-mode=importlib`` (``make test`` does): that
interpreter has the QGIS bindings.

Fixtures:
    qgis_app         (session, autouse) the QgsApplication, offscreen, temporary profile
    registry         (session) QgsApplication.processingRegistry(), Processing initialised
                     and the RockGIS provider registered (through the plugin's initProcessing)
    provider         (session) the registered RockGISProvider
    processing_context  a fresh QgsProcessingContext (with QgsProject.instance())
    feedback         a RecordingFeedback: QgsProcessingFeedback that keeps its messages
    run_alg          run_alg(alg_id, params, context=None, feedback=None) -> results dict;
                     checkParameterValues first, exceptions propagate
    qgis_process     (session) a tests/qgis_process_harness.QgisProcess with the repository
                     linked as plugin ``rockgis`` and the plugin enabled
    repo_root        (session) pathlib.Path of the repository root
"""

import importlib.util
import os
import pathlib
import runpy
import sys

# numba before QGIS: the order a test run can rely on (see ARCHITECTURE.md, qgis/QGIS#63594);
# one test checks the other order in a subprocess.
import numba
import numpy
import pytest
import scipy
from osgeo import gdal
from qgis.core import (
    Qgis,
    QgsApplication,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingFeedback,
    QgsProject,
)

REPO_ROOT = pathlib.Path(__file__).resolve().parent.parent
TESTS_DIR = REPO_ROOT / "tests"
PACKAGE_NAME = "rockgis"


# The repository as package ``rockgis`` whatever its folder is called (CI clones into any
# folder), and tests/support as ``rockgis_dev``: tests/support/bootstrap.py, the one place
# that does it, before any test imports either.
runpy.run_path(str(TESTS_DIR / "support" / "bootstrap.py"))["register"]()


def _load_helper(name):
    """Load a helper module that sits next to this file by path (tests/ is not a package)."""
    spec = importlib.util.spec_from_file_location(name, TESTS_DIR / (name + ".py"))
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


qgis_process_harness = _load_helper("qgis_process_harness")
kernel_cases = _load_helper("kernel_cases")
oracle = _load_helper("oracle")
simulate_data = _load_helper("simulate_data")


def pytest_report_header(config):
    return [
        "RockGIS test environment: QGIS {} | GDAL {} | numpy {} | numba {} | scipy {} | "
        "Python {}".format(Qgis.QGIS_VERSION, gdal.__version__, numpy.__version__,
                           numba.__version__, scipy.__version__, sys.version.split()[0]),
        "repository root: {}".format(REPO_ROOT),
    ]


class RecordingFeedback(QgsProcessingFeedback):
    """A QgsProcessingFeedback that keeps what the algorithm reports, for assertions."""

    def __init__(self):
        super().__init__()
        self.infos = []
        self.warnings = []
        self.errors = []
        self.progress_values = []
        self.progressChanged.connect(self.progress_values.append)

    def pushInfo(self, info):
        self.infos.append(info)
        super().pushInfo(info)

    def pushWarning(self, warning):
        self.warnings.append(warning)
        super().pushWarning(warning)

    def reportError(self, error, fatalError=False):
        self.errors.append(error)
        super().reportError(error, fatalError)

    def text(self):
        """Everything pushed as info, warning or error, one message a line."""
        return "\n".join(self.infos + self.warnings + self.errors)


@pytest.fixture(scope="session")
def repo_root():
    return REPO_ROOT


@pytest.fixture(scope="session", autouse=True)
def qgis_app(tmp_path_factory):
    """The one QgsApplication of the session: offscreen, with a throw-away profile."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    profile = tmp_path_factory.mktemp("qgis_profile")
    os.environ["QGIS_CUSTOM_CONFIG_PATH"] = str(profile)
    app = QgsApplication([b"rockgis-tests"], False, str(profile))
    # Debian installs QGIS under /usr; elsewhere set QGIS_PREFIX_PATH.
    QgsApplication.setPrefixPath(os.environ.get("QGIS_PREFIX_PATH", "/usr"), True)
    app.initQgis()
    # QGIS desktop puts its bundled Python plugins (``processing``) on the path at start-up;
    # the bare QgsApplication of a test does not, so do what QGIS does.
    plugins_dir = os.path.join(QgsApplication.pkgDataPath(), "python", "plugins")
    if plugins_dir not in sys.path:
        sys.path.append(plugins_dir)
    yield app
    # No app.exitQgis() here: tearing QGIS down while Python still holds layers and
    # contexts of the tests crashes at random on 3.22 ("double free or corruption"), which
    # would turn a green run red. The process ends in pytest_unconfigure instead.


_EXIT_STATUS = {}


def pytest_sessionfinish(session, exitstatus):
    _EXIT_STATUS["status"] = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    """End the process with pytest's own exit status once everything is reported, before
    Qt and QGIS objects are destroyed in an order that can crash the interpreter."""
    if "status" in _EXIT_STATUS and "qgis.core" in sys.modules:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_EXIT_STATUS["status"])


@pytest.fixture(scope="session")
def registry(qgis_app):
    """The Processing registry with Processing initialised and the RockGIS provider added."""
    from processing.core.Processing import Processing

    Processing.initialize()
    plugin = sys.modules[PACKAGE_NAME].classFactory(None)
    plugin.initProcessing()
    reg = QgsApplication.processingRegistry()
    assert reg.providerById("rockgis") is not None
    yield reg
    plugin.unload()


@pytest.fixture(scope="session")
def provider(registry):
    return registry.providerById("rockgis")


@pytest.fixture
def processing_context(qgis_app):
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    return context


@pytest.fixture
def feedback():
    return RecordingFeedback()


@pytest.fixture
def run_alg(registry, processing_context, feedback):
    """run_alg(alg_id, params, context=None, feedback=None) -> the algorithm's results dict.

    ``alg_id`` with or without the ``rockgis:`` prefix. The parameters are checked with
    checkParameterValues first (a failure raises QgsProcessingException with its message);
    exceptions of the algorithm propagate, as they do to a user.
    """

    default_feedback = feedback

    def run(alg_id, params, context=None, feedback=None):
        full_id = alg_id if ":" in alg_id else "rockgis:" + alg_id
        alg = registry.createAlgorithmById(full_id)
        if alg is None:
            raise LookupError("no algorithm {}".format(full_id))
        ctx = context if context is not None else processing_context
        fb = feedback if feedback is not None else default_feedback
        ok, message = alg.checkParameterValues(params, ctx)
        if not ok:
            raise QgsProcessingException(message)
        results, ok = alg.run(params, ctx, fb, catchExceptions=False)
        if not ok:
            raise QgsProcessingException("{} failed: {}".format(full_id, fb.text()))
        return results

    return run


@pytest.fixture(scope="session")
def qgis_process(tmp_path_factory):
    """qgis_process.bin with the repository as plugin ``rockgis``, enabled, own profile."""
    from rockgis_dev.qgis_process_runner import stable_plugins_dir

    work = tmp_path_factory.mktemp("qgis_process")
    # the same plugin folder for every session of this clone: the kernel compiles once
    harness = qgis_process_harness.QgisProcess(
        work, plugin_source=REPO_ROOT, plugins_dir=stable_plugins_dir(REPO_ROOT, work / "plugins"))
    harness.enable()
    return harness


@pytest.fixture
def good(tmp_path):
    """Valid simulaterockfall parameters (3 x 2 blocks, no fragmentation), every output in
    tmp_path: the starting point of the bad-input tests, which spoil one thing at a time."""
    params = {"DEM": simulate_data.write_dem(tmp_path),
              "SOURCES": simulate_data.write_points(tmp_path),
              "N_BLOCKS": 2, "FRAGMENTATION": False}
    params.update(simulate_data.outputs(tmp_path))
    return params
