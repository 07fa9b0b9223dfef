"""The house rules that a test can enforce: the model stays QGIS-free, algorithms are complete.

The checkers are functions so that each one is also tested against a deliberately bad
example: a rule that cannot fail protects nothing.
"""

import ast
import importlib
import pathlib
import subprocess
import sys
import textwrap

import pytest
from qgis.core import QgsApplication, QgsProcessingParameterNumber

REPO_ROOT = pathlib.Path(__file__).resolve().parent.parent
MODEL_DIR = REPO_ROOT / "rockfall"

#: Top-level modules the model must never import.
FORBIDDEN_IN_MODEL = {"qgis", "PyQt4", "PyQt5", "PyQt6", "PyQt", "sip", "processing", "osgeo"}

#: Modules imported at plugin load (classFactory + provider); numba must not be among them.
HEAVY_AT_LOAD = {"numba", "scipy"}


def forbidden_imports(source, filename, package_depth):
    """Problems in ``source``: imports of FORBIDDEN_IN_MODEL, relative imports leaving the model.

    ``package_depth``: how many packages deep the file sits inside ``rockfall`` (1 for
    ``rockfall/x.py``), so ``from .. import y`` in it would leave the model.
    """
    problems = []
    for node in ast.walk(ast.parse(source, filename)):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if node.level > package_depth:
                    problems.append("{}:{}: relative import leaves rockfall/".format(
                        filename, node.lineno))
                continue
            names = [node.module or ""]
        else:
            continue
        for name in names:
            if name.split(".")[0] in FORBIDDEN_IN_MODEL:
                problems.append("{}:{}: imports {}".format(filename, node.lineno, name))
    return problems


def model_files():
    return sorted(MODEL_DIR.rglob("*.py"))


def test_model_package_exists():
    assert (MODEL_DIR / "__init__.py").is_file()


def test_model_never_imports_qgis():
    problems = []
    for path in model_files():
        depth = len(path.relative_to(MODEL_DIR).parts)
        problems += forbidden_imports(path.read_text(encoding="utf-8"),
                                      str(path.relative_to(REPO_ROOT)), depth)
    assert problems == []


@pytest.mark.parametrize("line", [
    "import qgis",
    "from qgis.core import QgsRasterLayer",
    "from qgis.PyQt.QtCore import QVariant",
    "import PyQt5.QtCore",
    "from processing.core.Processing import Processing",
    "from osgeo import gdal",
    "def f():\n    import osgeo.gdal",
    "from ..rockgis_plugin import raster_io",
])
def test_import_checker_catches(line):
    assert forbidden_imports(line, "rockfall/bad.py", 1)


@pytest.mark.parametrize("line", [
    "import numpy as np",
    "from scipy import ndimage",
    "from . import kernel",
    "from .kernel import flight",
    "def f():\n    import numba",
])
def test_import_checker_allows(line):
    assert forbidden_imports(line, "rockfall/good.py", 1) == []


def test_import_checker_depth():
    assert forbidden_imports("from .. import params", "rockfall/kernel/k.py", 2) == []
    assert forbidden_imports("from ... import x", "rockfall/kernel/k.py", 2)


ALGORITHMS_DIR = REPO_ROOT / "algorithms"
ADAPTER_DIRS = (REPO_ROOT / "rockgis_plugin", ALGORITHMS_DIR)


def _imported_modules(source, filename, package):
    """(line, absolute dotted name) of every import in ``source``, a module of the package
    ``package`` (dotted, relative to the repository root: "algorithms"); the names are those
    below the repository root ("rockfall.kernel.propagate", "algorithms.base")."""
    out = []
    for node in ast.walk(ast.parse(source, filename)):
        if isinstance(node, ast.Import):
            out += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                # level 1: the package itself; each further dot one package up
                parts = package.split(".")
                keep = len(parts) - (node.level - 1)
                if keep < 0:
                    continue
                base = ".".join(parts[:keep])
                module = ".".join(p for p in (base, node.module or "") if p)
            else:
                module = node.module or ""
            out.append((node.lineno, module))
            # "from .. import rockfall" / "from ..rockfall import kernel": the names too
            out += [(node.lineno, module + "." + alias.name) for alias in node.names]
    return out


def adapter_import_problems(source, filename, package):
    """Problems of an adapter module (``package``: "algorithms" or "rockgis_plugin"):
    imports of the private ``rockfall.kernel`` (the model's public entry points serve the
    adapters), and, in algorithms/, imports of another algorithm file (algorithms share
    code through rockgis_plugin/, never sideways; ``base`` is the common base class, and
    ``algorithms/__init__.py`` lists them all)."""
    problems = []
    for line, name in _imported_modules(source, filename, package):
        bare = name[len("rockgis."):] if name.startswith("rockgis.") else name
        if bare == "rockfall.kernel" or bare.startswith("rockfall.kernel."):
            problems.append("{}:{}: imports the private {}".format(filename, line, bare))
        if (package == "algorithms" and bare.startswith("algorithms.")
                and pathlib.Path(filename).name != "__init__.py"):  # the list of algorithms
            other = bare.split(".")[1]
            if other not in ("base", pathlib.Path(filename).stem):
                problems.append("{}:{}: imports the algorithm file {}".format(
                    filename, line, other))
    return problems


def test_adapters_keep_to_their_lane():
    problems = []
    for folder in ADAPTER_DIRS:
        for path in sorted(folder.glob("*.py")):
            problems += adapter_import_problems(path.read_text(encoding="utf-8"),
                                                str(path.relative_to(REPO_ROOT)), folder.name)
    assert problems == []


@pytest.mark.parametrize("package, line", [
    ("rockgis_plugin", "from ..rockfall import kernel"),
    ("rockgis_plugin", "from ..rockfall.kernel import propagate"),
    ("rockgis_plugin", "def f():\n    from ..rockfall.kernel.rasters import merge_parallel"),
    ("algorithms", "import rockgis.rockfall.kernel"),
    ("algorithms", "from .simulate_rockfall import SimulateRockfallAlgorithm"),
    ("algorithms", "from . import density_polygons"),
    ("algorithms", "from ..algorithms.fit_power_law import fit"),
])
def test_adapter_import_checker_catches(package, line):
    assert adapter_import_problems(line, package + "/bad.py", package)


@pytest.mark.parametrize("package, line", [
    ("rockgis_plugin", "from ..rockfall.warmup import load_kernels"),
    ("rockgis_plugin", "from ..rockfall import config"),
    ("algorithms", "from .base import RockGISAlgorithm"),
    ("algorithms", "from ..rockgis_plugin.simulation_inputs import read_inputs"),
    ("algorithms", "from ..rockfall.params import MODEL_KEYS"),
])
def test_adapter_import_checker_allows(package, line):
    assert adapter_import_problems(line, package + "/good.py", package) == []


def tr_problems(source, filename):
    """Calls of ``tr`` / ``self.tr`` whose argument is not one string literal (a variable, a
    formatted string): Qt's translation tools find only literals. Strings written elsewhere
    are marked QT_TRANSLATE_NOOP there and translated with QCoreApplication.translate."""
    problems = []
    for node in ast.walk(ast.parse(source, filename)):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
        if name != "tr":
            continue
        if (len(node.args) != 1 or node.keywords or not isinstance(node.args[0], ast.Constant)
                or not isinstance(node.args[0].value, str)):
            problems.append("{}:{}: tr() of something else than a string literal".format(
                filename, node.lineno))
    return problems


def test_tr_only_on_string_literals():
    problems = []
    for folder in ADAPTER_DIRS + (REPO_ROOT / "processing_provider",):
        for path in sorted(folder.glob("*.py")):
            problems += tr_problems(path.read_text(encoding="utf-8"),
                                    str(path.relative_to(REPO_ROOT)))
    assert problems == []


@pytest.mark.parametrize("line, bad", [
    ("self.tr(title)", True),
    ("self.tr('Run {}'.format(n))", True),
    ("tr(f'{n} blocks')", True),
    ("self.tr('a' + b)", True),
    ("self.tr('Blocks per release point')", False),
    ("self.tr('Run {}').format(n)", False),
    ("self.tr('one line '\n        'and another')", False),
])
def test_tr_checker(line, bad):
    assert bool(tr_problems(line, "x.py")) == bad


def algorithm_problems(alg, groups):
    """Problems of the algorithm ``alg`` (an instance) against the house rules."""
    problems = []
    alg_id = alg.name()
    if not alg_id or alg_id != alg_id.lower() or not alg_id.isidentifier():
        problems.append("id {!r} is not a lowercase identifier".format(alg_id))
    if not alg.displayName():
        problems.append("{}: empty display name".format(alg_id))
    if alg.groupId() not in groups:
        problems.append("{}: group id {!r} is not one of {}".format(
            alg_id, alg.groupId(), sorted(groups)))
    if not alg.group():
        problems.append("{}: empty group name".format(alg_id))
    if not (alg.shortHelpString() or "").strip():
        problems.append("{}: empty help string".format(alg_id))
    if alg.helpUrl() and not alg.helpUrl().startswith("https://"):
        problems.append("{}: help URL {!r} is not a web page".format(alg_id, alg.helpUrl()))
    instance = alg.createInstance()
    if type(instance) is not type(alg):
        problems.append("{}: createInstance returns {}".format(alg_id, type(instance)))
    instance.initAlgorithm({})
    if not instance.parameterDefinitions():
        problems.append("{}: no parameters".format(alg_id))
    for param in instance.parameterDefinitions():
        key = param.name()
        if key != key.upper():
            problems.append("{}: parameter key {!r} is not UPPER_SNAKE".format(alg_id, key))
        if not (param.description() or "").strip():
            problems.append("{}: parameter {} has no description".format(alg_id, key))
        if not (param.help() or "").strip():
            problems.append("{}: parameter {} has no help text".format(alg_id, key))
    return problems


def test_provider_identity(provider):
    assert provider.id() == "rockgis"
    assert provider.name() == "RockGIS"
    assert pathlib.Path(provider.svgIconPath()).is_file()
    assert not provider.icon().isNull()


def test_provider_lists_exactly_the_algorithms(provider):
    from rockgis.algorithms import ALGORITHMS

    assert sorted(a.name() for a in provider.algorithms()) == sorted(c.ALG_ID for c in ALGORITHMS)


def test_every_algorithm_follows_the_house_rules(provider):
    from rockgis.algorithms.base import GROUPS

    problems = []
    for alg in provider.algorithms():
        problems += algorithm_problems(alg, GROUPS)
    assert problems == []


def _dummy_algorithms():
    from rockgis.algorithms.base import RockGISAlgorithm

    class GoodDummy(RockGISAlgorithm):
        ALG_ID = "gooddummy"
        ALG_NAME = "Good dummy"
        GROUP_ID = "analysis"
        HELP = "Does nothing, with documentation."

        def initAlgorithm(self, config=None):
            self.add_parameter(
                QgsProcessingParameterNumber(
                    "HEIGHT", "Height (m)", QgsProcessingParameterNumber.Type.Double, 2.0),
                "Release height above the ground, in metres.")
            self.add_parameter(
                QgsProcessingParameterNumber(
                    "SEED", "Random seed", QgsProcessingParameterNumber.Type.Integer, 1),
                "Seed of the random streams.", advanced=True)

        def processAlgorithm(self, parameters, context, feedback):
            return {}

    class BadDummy(GoodDummy):
        ALG_ID = "BadDummy"
        GROUP_ID = "misc"
        HELP = ""

        def initAlgorithm(self, config=None):
            super().initAlgorithm(config)
            # Added without help text: what the layout test exists to catch.
            self.addParameter(QgsProcessingParameterNumber(
                "WIDTH", "Width (m)", QgsProcessingParameterNumber.Type.Double, 1.0))

    return GoodDummy, BadDummy


def test_checker_passes_a_complete_algorithm(registry):
    from rockgis.algorithms.base import GROUPS

    good, _ = _dummy_algorithms()
    assert algorithm_problems(good(), GROUPS) == []


def test_checker_catches_a_bad_algorithm(registry):
    from rockgis.algorithms.base import GROUPS

    _, bad = _dummy_algorithms()
    problems = algorithm_problems(bad(), GROUPS)
    text = "\n".join(problems)
    assert "parameter WIDTH has no help text" in text
    assert "not a lowercase identifier" in text
    assert "group id 'misc'" in text
    assert "empty help string" in text
    assert "empty group name" in text
    assert len(problems) == 5


def test_base_class_contract(registry):
    from rockgis.algorithms.base import GROUPS
    from rockgis.rockgis_plugin.compat import FLAG_ADVANCED

    good, _ = _dummy_algorithms()
    alg = good()
    alg.initAlgorithm({})
    assert alg.name() == "gooddummy"
    assert alg.displayName() == "Good dummy"
    assert alg.group() == GROUPS["analysis"] == "Analysis"
    assert alg.groupId() == "analysis"
    assert alg.helpUrl() == ""          # no public page that would exist (HELP_BASE_URL)
    assert alg.tr("x") == "x"
    assert not alg.icon().isNull()
    seed = alg.parameterDefinition("SEED")
    assert seed.help() == "Seed of the random streams."
    assert seed.flags() & FLAG_ADVANCED
    assert not alg.parameterDefinition("HEIGHT").flags() & FLAG_ADVANCED


def test_metadata():
    import configparser

    meta = configparser.ConfigParser(interpolation=None)
    meta.read(REPO_ROOT / "metadata.txt", encoding="utf-8")
    general = meta["general"]
    assert general["name"] == "RockGIS"
    assert general["hasProcessingProvider"] == "yes"
    assert general["qgisMinimumVersion"] == "3.22"
    # The claimed range is the tested one: the suite runs on QGIS 3.22 (Debian 12) and 3.40
    # (Debian 13, make test-other-debian), and on no Qt6 build, so Qt6 is not claimed.
    assert general["qgisMaximumVersion"] == "3.40"
    assert general.get("supportsQt6", "False") == "False"
    from qgis.core import Qgis

    running = tuple(int(p) for p in Qgis.QGIS_VERSION.split("-")[0].split(".")[:2])
    lowest = tuple(int(p) for p in general["qgisMinimumVersion"].split("."))
    highest = tuple(int(p) for p in general["qgisMaximumVersion"].split("."))
    assert lowest <= running <= highest, Qgis.QGIS_VERSION
    # email, homepage, tracker, repository: only when true (tests/test_package.py)
    for key in ("description", "about", "version", "author", "tags"):
        assert general.get(key, "").strip(), key
    assert (REPO_ROOT / general["icon"]).is_file()


#: The parts of QgisInterface the plugin uses, recording what it does (for the GUI subprocess).
FAKE_IFACE = """
from qgis.PyQt.QtWidgets import QMainWindow


class FakeIface:
    def __init__(self):
        self.window = QMainWindow()
        self.menu = []
        self.toolbar = []
        self.messages = []

    def mainWindow(self):
        return self.window

    def addPluginToMenu(self, name, action):
        self.menu.append((name, action))

    def removePluginMenu(self, name, action):
        self.menu.remove((name, action))

    def addToolBarIcon(self, action):
        self.toolbar.append(action)

    def removeToolBarIcon(self, action):
        self.toolbar.remove(action)

    def messageBar(self):
        return self

    def pushMessage(self, title, text, level=None, duration=None):
        self.messages.append((title, text))

    def pushItem(self, item):  # the kernel warm-up's busy item (on a cold numba cache)
        self.messages.append((item.title(), item.text()))

    def popWidget(self, item):
        pass
"""


def test_plugin_gui_cycle():
    """initGui adds the menu entry, toolbar button and provider; unload removes all of it.

    Run in a subprocess with a GUI-enabled (offscreen) QgsApplication, which the session's
    GUI-less one is not.
    """
    script = textwrap.dedent("""
        import runpy, sys, tempfile
        from qgis.core import QgsApplication
        root = sys.argv[1]
        app = QgsApplication([b"t"], True, tempfile.mkdtemp())
        QgsApplication.setPrefixPath("/usr", True)
        app.initQgis()
        mod = runpy.run_path(root + "/tests/support/bootstrap.py")["register"](root)
        exec(sys.argv[2])
        iface = FakeIface()
        plugin = mod.classFactory(iface)
        reg = QgsApplication.processingRegistry()
        assert reg.providerById("rockgis") is None
        plugin.initGui()
        assert reg.providerById("rockgis") is not None
        assert [n for n, _ in iface.menu] == ["&RockGIS"]
        assert len(iface.toolbar) == 1 and iface.toolbar[0] is iface.menu[0][1]
        assert not iface.toolbar[0].icon().isNull()
        # The main algorithm is not there yet: the action says so instead of failing.
        if reg.algorithmById("rockgis:simulaterockfall") is None:
            iface.toolbar[0].trigger()
            assert "not available" in iface.messages[-1][1]
        plugin.unload()
        assert reg.providerById("rockgis") is None
        assert iface.menu == [] and iface.toolbar == []
        assert plugin.provider is None and plugin.action is None
        app.exitQgis()
        sys.stdout.write("GUI-CYCLE-OK\\n")
    """)
    proc = subprocess.run([sys.executable, "-c", script, str(REPO_ROOT), FAKE_IFACE],
                          capture_output=True, text=True, timeout=300, env=_offscreen_env())
    assert proc.returncode == 0, proc.stderr
    assert "GUI-CYCLE-OK" in proc.stdout


def _offscreen_env():
    import os

    env = dict(os.environ)
    env["QT_QPA_PLATFORM"] = "offscreen"
    return env


def test_plugin_load_is_light():
    """classFactory and the provider import neither numba nor scipy (QGIS starts fast)."""
    script = textwrap.dedent("""
        import runpy, sys
        root = sys.argv[1]
        mod = runpy.run_path(root + "/tests/support/bootstrap.py")["register"](root)
        import rockgis.rockgis_plugin.plugin
        import rockgis.processing_provider.provider
        sys.stdout.write(" ".join(sorted(m for m in sys.modules if "." not in m)))
    """)
    proc = subprocess.run([sys.executable, "-c", script, str(REPO_ROOT)],
                          capture_output=True, text=True, timeout=300, env=_offscreen_env())
    assert proc.returncode == 0, proc.stderr
    loaded = set(proc.stdout.split())
    assert "qgis" in loaded  # the check looks at the right output
    assert loaded & HEAVY_AT_LOAD == set()


def test_numba_after_qgis_started(tmp_path):
    """numba imported after QgsApplication.initQgis(), as a plugin does in real use, works.

    (qgis/QGIS#63594 reports a crash in that order on some systems; the test suite itself
    imports numba first.)
    """
    script = textwrap.dedent("""
        import sys
        from qgis.core import QgsApplication
        app = QgsApplication([b"t"], False, sys.argv[1])
        QgsApplication.setPrefixPath("/usr", True)
        app.initQgis()
        assert "numba" not in sys.modules
        import numba
        import numpy as np

        @numba.njit(cache=False)
        def total(a):
            s = 0.0
            for v in a:
                s += v
            return s

        assert total(np.arange(10.0)) == 45.0
        app.exitQgis()
        sys.stdout.write("NUMBA-AFTER-QGIS-OK\\n")
    """)
    proc = subprocess.run([sys.executable, "-c", script, str(tmp_path)],
                          capture_output=True, text=True, timeout=600, env=_offscreen_env())
    assert proc.returncode == 0, proc.stderr
    assert "NUMBA-AFTER-QGIS-OK" in proc.stdout


def test_dependency_check_names_install_commands():
    from rockgis.rockgis_plugin import compat
    from qgis.core import QgsProcessingException

    assert compat.missing_dependencies(["numpy", "scipy", "numba"]) == []
    compat.check_dependencies()
    missing = compat.missing_dependencies(["numba", "no_such_module_rockgis"])
    assert missing == ["no_such_module_rockgis"]
    message = compat.dependency_message(["numba", "scipy"])
    assert "apt install python3-numba python3-scipy" in message
    assert "pip install numba scipy" in message
    with pytest.raises(QgsProcessingException, match="no_such_module_rockgis"):
        compat.check_dependencies(["no_such_module_rockgis"])


def test_registered_via_plugin_class(registry):
    """The session registry got the provider through the plugin's initProcessing."""
    assert registry.providerById("rockgis") is not None
    assert QgsApplication.processingRegistry() is registry
    mod = importlib.import_module("rockgis.rockgis_plugin.plugin")
    assert mod.MAIN_ALGORITHM_ID == "rockgis:simulaterockfall"


def _model_tier_run(tmp_path, source=None):
    """tests/support/without_qgis.py on tmp_path, with one test file of ``source`` there
    (None: no test file)."""
    probe = tmp_path / "test_probe.py"
    if source is None:
        probe.unlink(missing_ok=True)
    else:
        probe.write_text(textwrap.dedent(source))
    return subprocess.run(
        [sys.executable, str(REPO_ROOT / "tests" / "support" / "without_qgis.py"), "-q",
         "-p", "no:cacheprovider", str(tmp_path)],
        cwd=str(tmp_path), capture_output=True, text=True, timeout=300)


def test_the_model_tier_runner_blocks_qgis_and_gdal(tmp_path):
    # make test runs tests/model through this runner: a model test that needs QGIS or GDAL
    # must fail there, and a tier that collects nothing must not pass
    ok = _model_tier_run(tmp_path, """
        import numpy
        def test_numpy_is_there():
            assert numpy.zeros(2).sum() == 0
    """)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    for module in ("qgis.core", "osgeo.gdal", "PyQt5.QtCore"):
        bad = _model_tier_run(tmp_path, """
            def test_needs_it():
                import {}
        """.format(module))
        assert bad.returncode == 1 and "is blocked" in bad.stdout, bad.stdout + bad.stderr
    empty = _model_tier_run(tmp_path)
    assert empty.returncode == 1 and "no tests collected" in empty.stderr


def test_the_model_tier_imports_no_qgis():
    # the tier's own files, read statically (the runner checks what they import when run)
    for path in sorted((REPO_ROOT / "tests" / "model").glob("*.py")):
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for name in names:
                assert name.split(".")[0] not in FORBIDDEN_IN_MODEL, (path.name, name)
