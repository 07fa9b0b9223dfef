"""The QGIS fixtures of the plugin tier (tests/*.py); tests/conftest.py imports them when
the QGIS bindings are there. The model tier (tests/model) needs none of them.

Fixtures:
    qgis_app         (session, autouse) the QgsApplication, offscreen, temporary profile
    registry         (session) QgsApplication.processingRegistry(), Processing initialised
                     and the RockGIS provider registered (through the plugin's initProcessing)
    provider         (session) the registered RockGISProvider
    processing_context  a fresh QgsProcessingContext (with QgsProject.instance())
    feedback         a RecordingFeedback: QgsProcessingFeedback that keeps its messages
    run_alg          run_alg(alg_id, params, context=None, feedback=None) -> results dict;
                     checkParameterValues first, exceptions propagate
    qgis_process     (session) a rockgis_dev.qgis_process_runner.QgisProcess with the
                     repository linked as plugin ``rockgis`` and the plugin enabled
    good             valid simulaterockfall parameters, outputs in tmp_path
"""
import os
import sys

import pytest
from qgis.core import (
    QgsApplication,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingFeedback,
    QgsProject,
)

from . import simulate_data
from .bootstrap import PACKAGE_NAME, REPO_ROOT
from .qgis_process_runner import QgisProcess, stable_plugins_dir

__all__ = ["RecordingFeedback", "qgis_app", "registry", "provider", "processing_context",
           "feedback", "run_alg", "qgis_process", "good"]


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
    work = tmp_path_factory.mktemp("qgis_process")
    # the same plugin folder for every session of this clone: the kernel compiles once
    harness = QgisProcess(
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
